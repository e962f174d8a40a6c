"""The HTML decision replay in a real headless Chromium: it loads, the step control changes the
shown decision, and a screenshot is produced."""

from __future__ import annotations

import shutil

import pytest

from cogexplore.core.replay import write_replay
from cogexplore.core.report import load_records

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
pytestmark = pytest.mark.skipif(CHROMIUM is None, reason="Debian's chromium is not installed")

# Chromium as root in a sandbox-less container, with nothing that reaches for the network.
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"]


def test_replay_steps_through_decisions_in_chromium(sweep, tmp_path):
    sync_api = pytest.importorskip("playwright.sync_api")
    record = max(load_records(sweep), key=lambda r: r["decisions"])
    assert record["decisions"] >= 3
    page_path = write_replay(record, tmp_path / "replay.html")
    with sync_api.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=FLAGS, headless=True)
        page = browser.new_page(viewport={"width": 1200, "height": 700})
        errors: list[str] = []
        page.on("pageerror", lambda e: errors.append(str(e)))
        page.goto(page_path.as_uri())
        assert page.text_content("#shown-step") == "1"
        first = page.text_content("#chosen")
        page.click("#next")
        assert page.text_content("#shown-step") == "2"
        assert page.text_content("#chosen") != first or page.text_content("#time") != "0.0"
        page.eval_on_selector(
            "#step", "(el, v) => { el.value = v; el.dispatchEvent(new Event('input')); }", str(record["decisions"] - 1))
        assert page.text_content("#shown-step") == str(record["decisions"])
        page.click("#prev")
        assert page.text_content("#shown-step") == str(record["decisions"] - 1)
        assert page.locator("#map circle").count() > 0
        shot = tmp_path / "replay.png"
        page.screenshot(path=str(shot))
        browser.close()
    assert not errors, errors
    assert shot.read_bytes()[:4] == b"\x89PNG" and shot.stat().st_size > 5000
