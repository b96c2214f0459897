"""The notation is fixed and checked: the notation page and the package agree,
one symbol per quantity, the frames are stated against the cited textbooks,
the scale-factor convention is the derived one.
"""
import re
from pathlib import Path

import nbformat
import pytest
import sympy as sp

from derivations.book import display, exercises
from derivations.simulation import strapdown as sd
from derivations.specification import spec
from derivations.theory import sensor_models
from derivations.theory import symbols as S

ROOT = Path(__file__).resolve().parent.parent
PAGE = (ROOT / "book" / "notation.md").read_text(encoding="utf-8")


def _symbol_rows():
    table = PAGE.split("## Symbols", 1)[1].split("## Abbreviations", 1)[0]
    rows = []
    for line in table.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 5 and cells[0] not in ("symbol", "---"):
            rows.append(cells)
    return rows


ROWS = _symbol_rows()


def test_the_page_lists_the_symbols():
    assert len(ROWS) >= 30


@pytest.mark.parametrize("row", ROWS, ids=lambda r: r[0])
def test_each_typed_form_reads_as_its_code_name_with_its_unit(row):
    symbol, typed, code, meaning, unit = row
    names = re.findall(r"`([^`]+)`", typed)
    codes = re.findall(r"`([^`]+)`", code)
    if not names or "function" in code:
        return                                   # the paper's names, or a function of t
    units = [u.strip() for u in unit.split(",")]
    for k, name in enumerate(names):
        want = codes[min(k, len(codes) - 1)]
        got = exercises.parse(name, {"b": S.bound})
        assert isinstance(got, sp.Symbol), name
        assert got.name == want, (name, got.name, want)
        if want == "b":
            continue
        u = units[min(k, len(units) - 1)].replace("²", "^2").replace("–", "1")
        assert S.UNITS[want] == _code_unit(u), (name, S.UNITS[want], u)


def _code_unit(u):
    return {"m/s^2": "m/s^2", "1/s": "1/s", "rad/s": "rad/s", "rad": "rad", "s": "s", "m": "m",
            "m/s": "m/s", "1": "1"}[u]


def test_every_symbol_prints_differently():
    # one symbol per quantity: no two SymPy names print the same
    printed = {}
    for name, tex in S.LATEX_NAMES.items():
        assert tex not in printed, f"{name} and {printed[tex]} both print {tex}"
        printed[tex] = name


def test_the_error_and_its_allowed_value_are_two_symbols():
    assert display.latex(S.delta_r) != display.latex(S.dr(S.t)).split(r"\left")[0]
    assert "δp" in PAGE and "δr" in PAGE
    assert display.latex(S.dr(S.t)).startswith(r"{\delta p}")


def test_the_tilt_and_the_accelerometer_misalignment_bound_are_two_symbols():
    assert "α" not in spec.LABEL["accel.misalignment"][1]
    assert "a_max" in PAGE


def test_the_frames_are_stated_against_groves_and_titterton():
    assert "NED" in PAGE and "FRD" in PAGE and "Groves" in PAGE and "Titterton" in PAGE
    table = PAGE.split("**Against Groves and Titterton.**", 1)[1].split("**Errors**", 1)[0]
    for axis, (i, sign) in sd.PAPER_AXIS.items():
        want = ("" if sign > 0 else "−") + "xyz"[i]
        assert re.search(rf"\|\s*{axis}\s*\|[^|]*\|\s*{want}\s*\|", table), (axis, want)


def test_the_scale_factor_convention_is_the_derived_one():
    assert "(1 − δk)" in PAGE
    line = sensor_models.error_lines("gyro")["X"]
    # the derived reading error carries −δk·ω: a reading scaled by (1 − δk)
    assert sp.diff(line, S.gyro_scale["X"]) == -S.w["X"]


#: how the position error is written when it is the error, not its allowed value
#: (Unicode and LaTeX, as a page, a table header or an axis label writes it)
ERROR_AS_DR = re.compile(r"\|δr\||δr\(t\)|δr_i|δrᵢ|σ of δr|Var δr|constant-bias δr|\\delta r\(|\\delta r_\{"
                         r"|\|\\delta r\||\\operatorname\{Var\}\s*\\delta r|\\mathrm\{Var\}\s*\\delta r")
#: R as the fix-noise covariance of the Kalman filter (R is the Earth's radius; the
#: notation page writes that covariance Σ_z)
R_AS_COVARIANCE = re.compile(r"Cov\s*v\s*=\s*R\b|\+\s*R\s*\\right\)|\bK\s*R\s*K\b|K\s*\\,?R\s*K\^")
MIME_TEXT = ("text/plain", "text/html", "text/markdown", "text/latex")


def _page_text(nb):
    """A notebook as its reader sees it: sources and the stored outputs' text."""
    parts = []
    for c in nbformat.read(ROOT / "notebooks" / f"{nb}.ipynb", as_version=4).cells:
        parts.append(c.source)
        for o in c.get("outputs", []):
            parts += [v for k, v in o.get("data", {}).items()
                      if isinstance(v, str) and k.endswith(MIME_TEXT)]     # glued ones too
            if isinstance(o.get("text"), str):
                parts.append(o["text"])
    return "\n".join(parts)


def _second_meanings(text):
    # what the paper writes is quoted as the paper's
    hits = [m.group() for m in ERROR_AS_DR.finditer(text)
            if "paper writes" not in text[max(0, m.start() - 80):m.start()]]
    return hits + [m.group() for m in R_AS_COVARIANCE.finditer(text)]


#: pages whose second meaning is known and not yet renamed, with where it comes from:
#: the test fails when one is fixed (take it off the list) as when a new one appears
PENDING: dict = {}


@pytest.mark.parametrize("nb", sorted(p.stem for p in (ROOT / "notebooks").glob("*.ipynb")))
def test_the_position_error_is_never_written_delta_r_nor_a_covariance_r(nb):
    hits = _second_meanings(_page_text(nb))
    if nb in PENDING:
        assert hits and set(hits) <= PENDING[nb], f"{nb}: {sorted(set(hits))} (PENDING: {PENDING[nb]})"
        return
    assert not hits, f"{nb}: {hits[:5]}"


def test_the_second_meaning_search_finds_what_issue_39_found():
    # what the pages held before: 09a's variance and distribution, my_imu's column
    # and axis, 09c's gain and Joseph form
    for text in (r"\operatorname{Var}\delta r / N_{a}^{2}", r"P(|\delta r| \le \rho)", "peak |δr|",
                 "|δr| [km]", r"\left(H P^- H^{\mathsf T} + R\right)^{-1}", r"+ K R K^{\mathsf T}",
                 "(with Cov v = R)"):
        assert _second_meanings(text), text
    for text in (r"P(|\delta p| \le \rho)", "within δr", r"+ K \Sigma_z K^{\mathsf T}", r"\sqrt{R/g}",
                 "the paper writes δr(t) for it"):
        assert not _second_meanings(text), text


#: a display equation ``$$ ... $$``
DISPLAY = re.compile(r"\$\$(.+?)\$\$", re.S)


@pytest.mark.parametrize("nb", sorted(p.stem for p in (ROOT / "notebooks").glob("*.ipynb")))
def test_a_tagged_display_breaks_its_lines_with_cr(nb):
    # Sphinx wraps a display holding a line break \\ in a split environment,
    # where MathJax refuses \tag ("\tag not allowed in split environment"):
    # a tagged equation on several lines separates them with \cr (as chapter 04)
    cells = nbformat.read(ROOT / "notebooks" / f"{nb}.ipynb", as_version=4).cells
    bad = [m.group(1)[:60] for c in cells if c.cell_type == "markdown"
           for m in DISPLAY.finditer(c.source) if r"\tag" in m.group(1) and "\\\\" in m.group(1)]
    assert not bad, f"{nb}: {bad}"
