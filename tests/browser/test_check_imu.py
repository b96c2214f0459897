"""The calculator's check of an IMU, in headless Chromium, against ``predict``.

The explore page is opened from disk (every request outside the book aborted).
A reader types figures in their datasheet units (or chooses a product) and
asks for the verdict; the page computes it in a Web Worker (verdict.js on the
page's joint model and aided filter). It must be Python's (``verdict.for_figures``
and ``for_product``, the model of ``python -m derivations predict``) at the
same values: the word, the sentence, every figure's status and the figure
rows, the peak ratio within 1e-6. At an envelope typed in, the limits are the
page's own optimiser's allocation there (``budget.bounds`` at those values),
which the page says, and the verdict the same as Python's with those limits. A
bad figure is named in one line; nothing typed is named; inputs above that do
not compute give no verdict (not one at their last good values). The address
holds the product or the typed figures, and opening it restores them (an
unknown product is named).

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


def test_at_a_typed_envelope_the_limits_are_the_pages_own_allocation(page):
    page.locator("div.spec-calculator input[data-field='bank']").fill("45")
    q = P.with_overrides(bank="45 deg")
    si = _type(page, {k: v for k, v in TYPED.items() if k != "accel.vrw"})     # one figure missing
    # Python's verdict while the page computes its allocation (Chromium is another process)
    typed = {k: si.get(k) for k in V.ALL_KEYS}
    ach = V.achieved(si, q)
    v = V.judge({k: V.classify(k, typed[k]) for k in V.ALL_KEYS}, q, "typed figures",
                allocated=budget.bounds(q), ach=ach)
    # the page's optimiser's allocation over the typed envelope (the conservative one until then)
    page.wait_for_function("document.querySelector('table.calc-envelope').dataset.allocation === 'page'",
                           timeout=300_000)
    got = _check(page)
    # every limit, the errors at the loss too, is Python's allocation at the typed envelope
    _same(got, v)
    assert "computed in this page" in got["caption"]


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


def test_the_address_holds_the_imu_and_opening_it_restores_it(page):
    from urllib.parse import parse_qs, urlsplit

    def query():
        return {k: v[0] for k, v in parse_qs(urlsplit(page.url).query).items()}
    page.locator("section.calc-check select").select_option("STIM300")
    assert query().get("imu") == "STIM300"
    si = _type(page, {"gyro.drift": 1e-7, "accel.bias": 2e-4})
    typed = {k: page.locator(f"section.calc-check input[data-key='{k}']").input_value() for k in si}
    got = query()
    assert "imu" not in got and {k[4:]: v for k, v in got.items() if k.startswith("imu.")} == typed, got
    # opened again: the figures in their fields, and the check gives their verdict
    page.goto(page.url, wait_until="load")
    page.wait_for_selector("div.spec-calculator[data-state='ok'] section.calc-check")
    for k, text in typed.items():
        assert page.locator(f"section.calc-check input[data-key='{k}']").input_value() == text
    _same(_check(page), V.for_figures(si, P))
    # a product the book does not list is named
    page.goto(page.url.split("?")[0] + "?imu=NOPE", wait_until="load")
    page.wait_for_selector("div.spec-calculator[data-state='ok'] section.calc-check[data-state='error']")
    message = page.locator(".calc-check-message").text_content()
    assert message.startswith('Not checked: imu: the address\'s "NOPE" is not one of the products'), message
