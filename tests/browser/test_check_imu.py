"""The calculator's check of an IMU, in headless Chromium, against ``predict``.

The explore page is opened from disk (every request outside the book aborted).
A reader types figures in their datasheet units (or chooses a product) and
asks for the verdict; the page computes it in a Web Worker (verdict.js on the
page's joint model and aided filter). It must be Python's (``verdict.for_figures``
and ``for_product``, the model of ``python -m derivations predict``) at the
same values: the word, the sentence, every figure's status and the figure
rows, the peak ratio within 1e-6. At an envelope typed in, the limits are the
conservative allocation's (``budget.conservative_bounds``), which the page says,
and the verdict the same as Python's with those limits. A bad figure is named
in one line; nothing typed is named; inputs above that do not compute give no
verdict (not one at their last good values).

Skips, with the reason, when the book is not built or Playwright/Chromium is
missing (tests/browser/conftest.py).
"""

from __future__ import annotations

import pytest

from derivations.book import explore
from derivations.specification import budget, params
from derivations.specification import products as PD
from derivations.specification import verdict as V

PAGE = "notebooks/11_explore.html"
P = params.load()
D = explore.check_data(P)
#: typed figures in SI: a tactical-grade unit, every row given
TYPED = {"gyro.drift": 5e-8, "gyro.scale_factor": 3e-5, "gyro.misalignment": 1e-4,
         "accel.bias": 5e-4, "accel.scale_factor": 1e-4, "accel.misalignment": 1e-4,
         "gyro.arw": 1e-6, "gyro.bias_instability": 3e-8, "accel.vrw": 1e-4,
         "accel.bias_instability": 2e-4}


@pytest.fixture
def page(open_book_page):
    return open_book_page(PAGE, "div.spec-calculator[data-state='ok'] section.calc-check")


def _type(pg, figures: dict) -> dict:
    """Type ``figures`` (SI) in the datasheet units shown, 6 significant digits;
    returns the SI values the text stands for."""
    pg.locator("section.calc-check select").select_option("")
    out = {}
    for k in V.ALL_KEYS:
        box = pg.locator(f"section.calc-check input[data-key='{k}']")
        if k in figures:
            text = f"{figures[k] * D['display'][k]['factor']:.6g}"
            box.fill(text)
            out[k] = float(text) / D["display"][k]["factor"]
        else:
            box.fill("")
    return out


def _check(pg) -> dict:
    pg.locator("section.calc-check button").click()
    pg.wait_for_function("['ok', 'error'].includes(document.querySelector('section.calc-check').dataset.state)",
                         timeout=300_000)
    return pg.evaluate("""() => {
      const sec = document.querySelector('section.calc-check');
      const rows = {};
      for (const tr of sec.querySelectorAll('table.calc-check-figures tbody tr')) {
        const r = {};
        for (const td of tr.querySelectorAll('td')) r[td.dataset.col] = td.textContent;
        rows[tr.dataset.key] = r;
      }
      return {state: sec.dataset.state, word: sec.dataset.word, ratio: Number(sec.dataset.ratio),
              sentence: (sec.querySelector('.calc-verdict') || {}).textContent,
              message: sec.querySelector('.calc-check-message').textContent, rows: rows,
              caption: (sec.querySelector('table.calc-check-figures caption') || {}).textContent,
              curves: sec.querySelectorAll('svg.calc-check-svg polyline').length};
    }""")


def _same(got, v, initial=True):
    assert got["state"] == "ok", got["message"]
    assert got["word"] == v.word
    assert got["sentence"] == V.sentence(v)
    assert abs(got["ratio"] / v.main.ratio - 1) <= 1e-6
    for row in V.figure_rows(v):
        if not initial and row["requirement"] in (V.label(k) for k in V.INITIAL_KEYS):
            continue
        assert got["rows"][row["requirement"]] == row, row["requirement"]
    assert got["curves"] == 3 * len(v.scenarios)


def test_typed_figures_get_predicts_verdict_at_the_files_values(page):
    si = _type(page, TYPED)
    _same(_check(page), V.for_figures(si, P))


def test_a_product_gets_predicts_verdict(page):
    page.locator("section.calc-check select").select_option("STIM300")
    got = _check(page)
    _same(got, V.for_product(PD.find("STIM300"), P))
    assert "optimiser's allocation" in got["caption"]


def test_at_a_typed_envelope_the_limits_are_the_conservative_allocations(page):
    page.locator("div.spec-calculator input[data-field='bank']").fill("45")
    page.wait_for_function("document.querySelector('table.calc-envelope').dataset.state === 'ok'",
                           timeout=120_000)
    q = P.with_overrides(bank="45 deg")
    si = _type(page, {k: v for k, v in TYPED.items() if k != "accel.vrw"})     # one figure missing
    got = _check(page)
    allocated = budget.conservative_bounds(q)
    typed = {k: si.get(k) for k in V.ALL_KEYS}
    ach = V.achieved(si, q)
    v = V.judge({k: V.classify(k, typed[k]) for k in V.ALL_KEYS}, q, "typed figures",
                allocated=allocated, ach=ach)
    # the errors at the loss have no limit in the page at another envelope
    _same(got, v, initial=False)
    for k in V.INITIAL_KEYS:
        assert got["rows"][V.label(k)]["status"] == "no limit in the page"
    assert "conservative allocation" in got["caption"]


def test_a_bad_figure_is_named_and_nothing_typed_too(page):
    _type(page, {"gyro.drift": 1e-7})
    box = page.locator("section.calc-check input[data-key='gyro.drift']")
    for text, why in (("abc", "is not a number"), ("-3", "is out of range")):
        box.fill(text)
        got = _check(page)
        assert got["state"] == "error"
        assert got["message"].startswith(f"Not checked: gyro.drift: {text} {why}; allowed a figure ≥ 0 °/h")
        assert box.get_attribute("aria-invalid") == "true"
    _type(page, {})
    got = _check(page)
    assert got["state"] == "error" and "type at least one figure" in got["message"]
    # inputs above that do not compute: no verdict at their last good values
    _type(page, {"gyro.drift": 1e-7})
    page.locator("div.spec-calculator input[data-field='bank']").fill("abc")
    got = _check(page)
    assert got["state"] == "error" and "the inputs above do not compute" in got["message"]
