"""Fixtures shared by the whole suite."""

from venv_helpers import wheel_venv  # noqa: F401  (session fixture)
