"""The ``wheel_venv`` fixture: a fresh virtual environment whose only cogexplore is a wheel
built from this repository; third-party dependencies are borrowed from the running environment
through a .pth file (which, unlike a site-packages directory, does not activate the editable
install), so that building it takes seconds rather than a full dependency install."""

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


@pytest.fixture(scope="session")
def wheel_venv(tmp_path_factory) -> Path:
    tmp = tmp_path_factory.mktemp("wheel")
    dist = tmp / "dist"
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q", "-w", str(dist), str(REPO)],
        check=True,
    )
    wheels = list(dist.glob("cogexplore-*.whl"))
    assert len(wheels) == 1
    env_dir = tmp / "venv"
    venv.EnvBuilder(with_pip=False).create(env_dir)
    py = env_dir / "bin" / "python"
    site = Path(subprocess.check_output([str(py), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"], text=True).strip())
    (site / "borrowed_deps.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    pip_into(py, str(wheels[0]))
    return py
