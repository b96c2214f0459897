"""Fixtures for the browser tests: one headless Chromium for the whole
session, every page of the built book checked once.

The tests skip (with the reason) when the HTML book has not been built, when
Playwright is not installed or when /usr/bin/chromium is missing
(tools/install_system_deps.sh installs it). They never download a browser.
"""

from __future__ import annotations

import importlib.util
import os
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
# BOOK_HTML / BOOK_SCREENSHOTS override where the built book is / where the
# screenshots go
HTML = Path(os.environ.get("BOOK_HTML", ROOT / "_build" / "html"))
SCREENSHOTS = Path(os.environ.get("BOOK_SCREENSHOTS", ROOT / "_build" / "screenshots"))
sys.path.insert(0, str(ROOT / "tools"))


def _skip_reason() -> str | None:
    if not (HTML / "index.html").exists():
        return f"{HTML} not built (run `make book` first)"
    if importlib.util.find_spec("playwright") is None:
        return "playwright is not installed (pip install -r requirements.txt)"
    chromium = os.environ.get("CHROMIUM", "/usr/bin/chromium")
    if not os.access(chromium, os.X_OK):
        return f"{chromium} missing (run tools/install_system_deps.sh)"
    return None


@pytest.fixture(scope="session")
def browser_check():
    reason = _skip_reason()
    if reason:
        pytest.skip(reason)
    import browser_check as bc

    return bc


@pytest.fixture(scope="session")
def book_results(browser_check):
    """PageResult of every page of _toc.yml, by page, with the screenshots
    written to _build/screenshots/."""
    pages = browser_check.pages_from_toc(HTML)
    for old in SCREENSHOTS.glob("*.png"):  # none left from an earlier book
        old.unlink()
    results = browser_check.check_book(HTML, pages, SCREENSHOTS)
    return {r.page: r for r in results}


@pytest.fixture(scope="session")
def book_browser(browser_check):
    with browser_check.BookBrowser() as bb:
        yield bb
