"""Fresh virtual environments with cogexplore installed one way or another: ``wheel_venv`` (a wheel
built from this repository) and :func:`borrowing_venv` (a wheel, or an editable install in
setuptools' default or ``compat`` mode). Third-party dependencies are borrowed from the running
environment through a .pth file (which, unlike a site-packages directory, does not activate the
running environment's own editable install), so that building one takes seconds rather than a
full dependency install."""

from __future__ import annotations

import subprocess
import sys
import sysconfig
import venv
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


def run_in(py: Path, code: str, cwd: Path) -> str:
    """Run ``code`` with interpreter ``py`` in ``cwd``; fail the test with its stderr if it fails."""
    out = subprocess.run([str(py), "-c", code], cwd=cwd, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    return out.stdout


def pip_into(py: Path, *args: str) -> None:
    subprocess.run([sys.executable, "-m", "pip", "--python", str(py), "install", "--no-deps",
                    "--no-build-isolation", "-q", *args], check=True)


#: How :func:`borrowing_venv` can install cogexplore.
INSTALL_MODES = ("wheel", "editable", "compat")


def borrowing_venv(tmp: Path, mode: str = "wheel") -> Path:
    """A venv in ``tmp/venv`` with cogexplore from this repository installed as ``mode`` (one of
    :data:`INSTALL_MODES`: a built wheel, ``pip install -e`` as ``scripts/install.sh`` does, or
    ``pip install -e`` with ``editable_mode=compat``); returns its interpreter."""
    if mode not in INSTALL_MODES:
        raise ValueError(f"install mode '{mode}': expected one of {', '.join(INSTALL_MODES)}")
    env_dir = tmp / "venv"
    venv.EnvBuilder(with_pip=False).create(env_dir)
    py = env_dir / "bin" / "python"
    site = Path(subprocess.check_output([str(py), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"], text=True).strip())
    (site / "borrowed_deps.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    if mode == "wheel":
        dist = tmp / "dist"
        subprocess.run(
            [sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q", "-w", str(dist), str(REPO)],
            check=True,
        )
        wheels = list(dist.glob("cogexplore-*.whl"))
        assert len(wheels) == 1
        pip_into(py, str(wheels[0]))
    elif mode == "editable":
        pip_into(py, "-e", str(REPO))
    else:
        pip_into(py, "-e", str(REPO), "--config-settings", "editable_mode=compat")
    return py


@pytest.fixture(scope="session")
def wheel_venv(tmp_path_factory) -> Path:
    return borrowing_venv(tmp_path_factory.mktemp("wheel"), "wheel")
