"""The default run (selector semantic) with a warm embedding cache never imports torch, and its
output is the result lines and real warnings, not libraries' INFO logs."""

from __future__ import annotations

import logging
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from cogexplore.core.app import quiet_third_party_logs

PROBE = (
    "import sys\n"
    "from cogexplore.core.cli import main\n"
    "rc = main(sys.argv[1:])\n"
    "print('TORCH_IMPORTED', int('torch' in sys.modules))\n"
    "raise SystemExit(rc)\n"
)
ARGS = ["loop.max_decisions=2"]
LIBRARY_INFO = re.compile(r"^\[[^\]]*\]\[(?!cogexplore|hydra)[^\]]+\]\[INFO\]", re.MULTILINE)


def _run(tmp_path: Path, name: str, env: dict[str, str]) -> str:
    proc = subprocess.run([sys.executable, "-c", PROBE, *ARGS, f"hydra.run.dir={tmp_path / name}"],
                          cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return proc.stdout + proc.stderr


@pytest.mark.slow
def test_warm_default_run_skips_torch_and_library_info_logs(tmp_path):
    env = {**os.environ, "COGEXPLORE_EMBEDDING_CACHE": str(tmp_path / "cache"),
           "MPLCONFIGDIR": str(tmp_path / "mpl")}  # an empty matplotlib dir: its font cache is built
    env.pop("COGEXPLORE_DEBUG", None)
    cold = _run(tmp_path, "cold", env)
    assert "TORCH_IMPORTED 1" in cold  # the first run fills the cache
    assert not LIBRARY_INFO.search(cold), cold
    warm = _run(tmp_path, "warm", env)
    assert "TORCH_IMPORTED 0" in warm, warm
    assert not LIBRARY_INFO.search(warm), warm
    assert re.search(r"^fe1 \[semantic, seed 0\]: ", warm, re.MULTILINE), warm
    cold_log, warm_log = ((tmp_path / run / "decisions.jsonl").read_text() for run in ("cold", "warm"))
    assert cold_log == warm_log


def test_quiet_logs_keep_ours_and_warnings_drop_library_info(capsys):
    root = logging.getLogger()
    saved = (root.level, list(root.handlers), logging.getLogger("cogexplore").level,
             logging.getLogger("hydra").level)
    handler = logging.StreamHandler(sys.stdout)
    handler.setFormatter(logging.Formatter("[%(name)s][%(levelname)s] %(message)s"))
    root.handlers = [handler]
    root.setLevel(logging.INFO)  # what Hydra's job logging sets
    logging.getLogger("cogexplore").setLevel(logging.NOTSET)
    logging.getLogger("hydra").setLevel(logging.NOTSET)
    try:
        quiet_third_party_logs(False)
        logging.getLogger("sentence_transformers.base.model").info("Loading SentenceTransformer model")
        logging.getLogger("matplotlib.font_manager").info("generated new fontManager")
        font_log = logging.getLogger("matplotlib.font_manager")
        font_log.warning("Matplotlib is building the font cache; this may take a moment.")
        logging.getLogger("some.library").warning("a real warning")
        logging.getLogger("cogexplore.plugins.mapper.voxel").info("ours")
        logging.getLogger("hydra.core.utils").info("#1 : task=fe2")
    finally:
        root.setLevel(saved[0])
        root.handlers = saved[1]
        logging.getLogger("cogexplore").setLevel(saved[2])
        logging.getLogger("hydra").setLevel(saved[3])
    out = capsys.readouterr().out.splitlines()
    assert out == ["[some.library][WARNING] a real warning", "[cogexplore.plugins.mapper.voxel][INFO] ours",
                   "[hydra.core.utils][INFO] #1 : task=fe2"]


def test_hydra_verbose_keeps_library_info():
    root = logging.getLogger()
    saved = root.level
    root.setLevel(logging.INFO)
    try:
        quiet_third_party_logs(True)
        assert root.level == logging.INFO
    finally:
        root.setLevel(saved)
