"""The semantic selector's on-disk embedding cache: exact vectors, torch only for missing phrases,
corrupt entries recomputed with a warning, safe concurrent writers, a configurable location."""

from __future__ import annotations

import hashlib
import logging
import threading
from pathlib import Path

import numpy as np
import pytest

from cogexplore.plugins.selector import _similarity as sim
from cogexplore.plugins.selector._similarity import EmbeddingCache, Similarity


class FakeModel:
    """Deterministic stand-in for the sentence model: counts what it is asked to encode."""

    def __init__(self) -> None:
        self.encoded: list[str] = []

    def encode(self, texts, **_kw):
        self.encoded += list(texts)
        out = []
        for t in texts:
            rng = np.random.default_rng(int.from_bytes(hashlib.sha256(t.encode()).digest()[:8], "little"))
            v = rng.standard_normal(8).astype(np.float32)
            out.append(v / np.linalg.norm(v))
        return np.stack(out)


@pytest.fixture
def fresh(monkeypatch, tmp_path):
    """A private cache directory and empty in-process state; the model is the fake unless a test
    swaps in its own loader."""
    monkeypatch.setenv(sim.CACHE_ENV, str(tmp_path / "cache"))
    monkeypatch.setattr(sim, "_embeddings", {})
    monkeypatch.setattr(sim, "_caches", {})
    model = FakeModel()
    monkeypatch.setattr(sim, "_load_model", lambda: model)
    return model


def _no_model(monkeypatch):
    def refuse():
        raise AssertionError("the model was loaded although every phrase is cached")

    monkeypatch.setattr(sim, "_load_model", refuse)


def test_warm_cache_serves_identical_vectors_without_the_model(fresh, monkeypatch):
    phrases = ["fire extinguisher", "a desk in front", "It looks like a hallway"]
    cold = sim.embed(phrases)
    assert fresh.encoded == phrases  # each phrase encoded once, on its own
    monkeypatch.setattr(sim, "_embeddings", {})  # a new process: only the disk cache is left
    _no_model(monkeypatch)
    warm = sim.embed(phrases)
    assert warm.dtype == np.float32 and warm.tobytes() == cold.tobytes()


def test_only_missing_phrases_are_encoded(fresh, monkeypatch):
    sim.embed(["a", "b"])
    monkeypatch.setattr(sim, "_embeddings", {})
    fresh.encoded.clear()
    sim.embed(["b", "c", "a", "c"])
    assert fresh.encoded == ["c"]


@pytest.mark.parametrize(
    "damage",
    [
        lambda b: b[:-5],  # truncated
        lambda b: b[:20] + bytes([b[20] ^ 0xFF]) + b[21:],  # a flipped byte
        lambda b: b"not a cache entry",
        lambda b: b"",
    ],
    ids=["truncated", "flipped-byte", "garbage", "empty"],
)
def test_corrupt_entry_is_ignored_recomputed_and_rewritten(fresh, monkeypatch, caplog, damage):
    good = sim.embed(["office chair"])
    cache = sim._cache()
    path = cache._path("office chair")
    path.write_bytes(damage(path.read_bytes()))
    monkeypatch.setattr(sim, "_embeddings", {})
    fresh.encoded.clear()
    with caplog.at_level(logging.WARNING, logger=sim.__name__):
        again = sim.embed(["office chair"])
    assert fresh.encoded == ["office chair"]
    assert again.tobytes() == good.tobytes()
    assert any("corrupt entry" in r.getMessage() and str(path) in r.getMessage() for r in caplog.records)
    assert cache.get("office chair").tobytes() == good[0].tobytes()  # rewritten


def test_entry_of_another_phrase_is_not_served(tmp_path, caplog):
    cache = EmbeddingCache(tmp_path, "fp")
    cache.put("desk", np.ones(4, np.float32))
    cache._path("chair").parent.mkdir(parents=True, exist_ok=True)
    cache._path("chair").write_bytes(cache._path("desk").read_bytes())
    with caplog.at_level(logging.WARNING, logger=sim.__name__):
        assert cache.get("chair") is None
    assert "another phrase" in caplog.text


def test_concurrent_writers_and_readers_never_see_half_an_entry(tmp_path):
    cache = EmbeddingCache(tmp_path, "fp")
    vec = np.arange(384, dtype=np.float32) / 384
    cache.put("lobby", vec)
    bad: list[object] = []

    def writer():
        for _ in range(200):
            cache.put("lobby", vec)

    def reader():
        for _ in range(400):
            got = cache.get("lobby")
            if got is None or got.tobytes() != vec.tobytes():
                bad.append(got)

    threads = [threading.Thread(target=f) for f in (writer, writer, reader, reader)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert bad == []
    assert not [p for p in tmp_path.rglob("*") if p.name.startswith(".tmp-")]  # no temporary files left


def test_unwritable_cache_warns_once_and_still_embeds(fresh, monkeypatch, tmp_path, caplog):
    blocker = tmp_path / "a-file"
    blocker.write_text("x")
    monkeypatch.setenv(sim.CACHE_ENV, str(blocker / "cache"))  # a path under a file: cannot be created
    with caplog.at_level(logging.WARNING, logger=sim.__name__):
        e = sim.embed(["sink", "toilet", "mirror"])
    assert e.shape == (3, 8)
    assert sum("cannot write" in r.getMessage() for r in caplog.records) == 1


def test_cache_off_never_touches_the_disk(fresh, monkeypatch, tmp_path):
    monkeypatch.setenv(sim.CACHE_ENV, "off")
    sim.embed(["sofa"])
    assert sim._cache() is None and not (tmp_path / "cache").exists()


def test_cache_location(monkeypatch, tmp_path):
    monkeypatch.delenv(sim.CACHE_ENV, raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert sim.default_cache_dir() == tmp_path / "xdg" / "cogexplore" / "embeddings"
    monkeypatch.setenv("XDG_CACHE_HOME", "relative/ignored")  # the XDG spec: relative paths are invalid
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert sim.default_cache_dir() == tmp_path / "home" / ".cache" / "cogexplore" / "embeddings"
    monkeypatch.setenv(sim.CACHE_ENV, str(tmp_path / "mine"))
    assert sim.default_cache_dir() == tmp_path / "mine"
    monkeypatch.setenv(sim.CACHE_ENV, "off")
    assert sim.default_cache_dir() is None


def test_fingerprint_names_the_model_and_the_code_that_computes_it(monkeypatch):
    import importlib.metadata as md

    base = sim.model_fingerprint()
    assert base == sim.model_fingerprint()
    real = md.version

    def bumped(dist):
        return "9.9.9" if dist == "sentence-transformers" else real(dist)

    monkeypatch.setattr(md, "version", bumped)
    assert sim.model_fingerprint() != base


def test_resolving_the_backend_does_not_load_the_model(monkeypatch):
    _no_model(monkeypatch)
    monkeypatch.setattr(sim, "_model", None)
    monkeypatch.setattr(sim, "_model_error", None)
    assert Similarity("auto").backend == sim.MODEL_NAME


def test_a_model_that_fails_to_load_after_embeddings_were_used_is_an_error(fresh, monkeypatch):
    s = Similarity("auto")
    s.scores("fire extinguisher", ["exit sign"])
    monkeypatch.setattr(sim, "_load_model", lambda: None)
    monkeypatch.setattr(sim, "_model_error", "loading failed: OSError: broken")
    with pytest.raises(sim.ModelUnavailableError, match="broken"):
        s.scores("fire extinguisher", ["a phrase not cached"])


def test_a_model_that_fails_to_load_before_any_embedding_falls_back_under_auto(fresh, monkeypatch):
    monkeypatch.setattr(sim, "_load_model", lambda: None)
    monkeypatch.setattr(sim, "_model_error", "loading failed: OSError: broken")
    s = Similarity("auto")
    got = s.scores("fire extinguisher", ["fire extinguisher", "toilet"])
    assert s.backend == sim.LEXICAL and "broken" in s.fallback_reason
    assert got[0] > got[1]


def test_real_model_vectors_do_not_depend_on_batching_threads_or_the_cache(monkeypatch, tmp_path):
    """The vector of a phrase is the same bits whether it was computed alone or next to other
    phrases, by a process with one torch thread or two (a launcher worker or a single run), or read
    back from the cache (the real model; batching or threads would move vectors by ~1e-7)."""
    import torch

    monkeypatch.setenv(sim.CACHE_ENV, str(tmp_path / "cache"))
    monkeypatch.setattr(sim, "_embeddings", {})
    monkeypatch.setattr(sim, "_caches", {})
    phrases = ["fire extinguisher", "The most prominent features are 2 office chairs and a table in front",
               "a sink"]
    threads = torch.get_num_threads()
    torch.set_num_threads(2)
    try:
        together = sim.embed(phrases)
        assert torch.get_num_threads() == 2  # the process's setting is restored
        torch.set_num_threads(1)
        monkeypatch.setattr(sim, "_embeddings", {})
        monkeypatch.setenv(sim.CACHE_ENV, "off")
        alone = np.stack([sim.embed([p])[0] for p in reversed(phrases)][::-1])
    finally:
        torch.set_num_threads(threads)
    monkeypatch.setattr(sim, "_embeddings", {})
    monkeypatch.setenv(sim.CACHE_ENV, str(tmp_path / "cache"))
    cached = sim.embed(phrases)
    assert together.tobytes() == alone.tobytes() == cached.tobytes()
    assert np.allclose(np.linalg.norm(together, axis=1), 1.0, atol=1e-6)
    assert Path(tmp_path / "cache").is_dir()
