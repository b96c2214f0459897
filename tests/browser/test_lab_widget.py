"""The lab in the static page and the slides, in headless Chromium.

The lab page (notebooks/lab_strapdown.html) is opened from disk; every request
outside the book is aborted. The reveal button stays disabled until a
prediction is typed, and nothing of the result is in the page before it is
pressed; after it, the closed form drawn by the generated JavaScript equals the
Python closed form (derivations.book.lab.closed_form) and the simulated peak
the strapdown run scaled to the figure; a prediction at the simulated peak is
judged within the tolerance, one at twice it is not; changing the error hides
the result again. The slides of every chapter of the course load offline,
typeset their key results and show the chapter's figures.
"""

from __future__ import annotations

import pytest
from conftest import HTML  # tests/browser/conftest.py

from derivations.book import course, lab
from derivations.specification import params

PAGE = "notebooks/lab_strapdown.html"
P = params.load()


@pytest.fixture
def page(open_book_page):
    return open_book_page(PAGE, "div.lab-widget[data-state='predict']")


def _rows(pg):
    return pg.evaluate("""() => {
      const out = {};
      for (const tr of document.querySelectorAll('div.lab-widget table.lab-table tbody tr')) {
        const r = {};
        for (const td of tr.querySelectorAll('td[data-col]')) r[td.dataset.col] = Number(td.dataset.value);
        out[tr.dataset.row] = r;
      }
      return out;
    }""")


def test_nothing_is_revealed_before_a_prediction(page):
    button = page.locator("div.lab-widget button.lab-reveal")
    assert button.is_disabled()
    assert page.locator("div.lab-widget .lab-result *").count() == 0
    page.locator("div.lab-widget input[id$='-peak']").fill("3")
    assert button.is_disabled()                               # the time is missing
    page.locator("div.lab-widget input[id$='-time']").fill("40")
    assert not button.is_disabled()


@pytest.mark.parametrize("key", ["accel.bias", "gyro.misalignment", "accel.scale_factor"])
def test_the_revealed_curves_are_the_closed_form_and_the_simulation(page, key):
    data = lab.widget_data(P)
    row = next(r for r in data["rows"] if r["key"] == key)
    page.locator("div.lab-widget select").select_option(key)
    figure = 2 * row["default"]
    page.locator("div.lab-widget input[id$='-figure']").fill(f"{figure:g}")
    b = figure * row["to_si"]
    cf = lab.closed_form(key, b, P)
    sim_peak = max(row["per_unit"]) * b
    page.locator("div.lab-widget input[id$='-peak']").fill(f"{sim_peak / 1e3:.6f}")
    t_pred = (row["time_s"][max(range(len(row["per_unit"])), key=row["per_unit"].__getitem__)]
              - row["t_manoeuvre_s"]) / 60
    page.locator("div.lab-widget input[id$='-time']").fill(f"{t_pred:.4f}")
    page.locator("div.lab-widget button.lab-reveal").click()
    page.wait_for_selector("div.lab-widget[data-state='revealed'] svg.lab-svg path.lab-sim")
    rows = _rows(page)
    assert abs(rows["closed"]["peak"] / cf.peak - 1) < 0.01             # the page's grid is coarser
    assert abs(rows["simulated"]["peak"] / sim_peak - 1) < 1e-6
    assert page.locator("div.lab-widget p.lab-ok").count() == 1


def test_a_wrong_prediction_is_outside_and_a_change_hides_the_result(page):
    data = lab.widget_data(P)
    row = next(r for r in data["rows"] if r["key"] == "accel.bias")
    b = row["default"] * row["to_si"]
    page.locator("div.lab-widget input[id$='-peak']").fill(f"{2 * max(row['per_unit']) * b / 1e3:.4f}")
    page.locator("div.lab-widget input[id$='-time']").fill("40")
    page.locator("div.lab-widget button.lab-reveal").click()
    page.wait_for_selector("div.lab-widget[data-state='revealed']")
    assert page.locator("div.lab-widget p.lab-miss").count() == 1
    page.locator("div.lab-widget select").select_option("gyro.drift")
    assert page.locator("div.lab-widget").get_attribute("data-state") == "predict"
    assert page.locator("div.lab-widget .lab-result *").count() == 0


def _page_figures(doc: str) -> int:
    """The figures of the chapter's built page, counted apart from the slides' code."""
    from bs4 import BeautifulSoup
    soup = BeautifulSoup((HTML / f"{doc}.html").read_text(encoding="utf-8"), "html.parser")
    return len(soup.select("figure img"))


def test_the_slides_of_every_chapter_load_offline_typeset_and_show_its_figures(book_browser):
    """Every chapter of the course plan has slides (every session is covered); each
    deck shows its key results typeset, every figure of the chapter's page with a
    loaded image, and its problems."""
    from derivations.book import problems
    c = course.load()
    docs = course.slide_chapters(c)
    sessions = [s for w in c.weeks for s in w["sessions"]]
    assert all(any(d in docs for d in s["chapters"]) for s in sessions)
    pg = book_browser.context.new_page()
    errors: list[str] = []
    pg.on("pageerror", lambda e: errors.append(str(e)))
    start = len(book_browser.blocked)
    shown = 0
    for doc in docs:
        path = (HTML / "slides" / f"{course.slide_name(doc)}.html").resolve()
        assert path.is_file(), f"{path} not built"
        pg.goto(path.as_uri(), wait_until="load")
        pg.wait_for_selector(".reveal.ready")
        ch = c.chapter(doc)
        figures = _page_figures(doc)
        has_problems = bool(problems.by_chapter().get(doc))
        n = pg.locator(".reveal .slides > section").count()
        assert n == 2 + len(ch.results) + figures + has_problems + bool(ch.misconceptions), doc
        loaded = pg.evaluate("Array.from(document.querySelectorAll('.reveal img.figure'))"
                             ".map(i => i.complete && i.naturalWidth > 0)")
        assert loaded == [True] * figures, doc
        shown += figures
        if ch.results:
            pg.wait_for_function("document.querySelectorAll('.reveal mjx-container').length > 0",
                                 timeout=20000)
            assert pg.locator(".reveal mjx-container merror").count() == 0, doc
    pg.close()
    assert shown >= 20                       # the chapters' figures are on the slides
    assert not errors and book_browser.blocked[start:] == []
