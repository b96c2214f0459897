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
ERROR_AS_DR = re.compile(r"\|δr\||δr\(t\)|δr_i|δrᵢ|σ of δr|Var δr|\\delta r\(|\\delta r_\{")


@pytest.mark.parametrize("nb", sorted(p.stem for p in (ROOT / "notebooks").glob("*.ipynb")))
def test_the_position_error_is_never_written_delta_r(nb):
    cells = nbformat.read(ROOT / "notebooks" / f"{nb}.ipynb", as_version=4).cells
    text = "\n".join(c.source for c in cells)
    # what the paper writes is quoted as the paper's
    hits = [m.group() for m in ERROR_AS_DR.finditer(text)
            if "paper writes" not in text[max(0, m.start() - 80):m.start()]]
    assert not hits, f"{nb}: {hits[:5]}"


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
