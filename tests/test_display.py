"""The display helpers print what the notation page (book/notation.md) writes.

Every symbol and function of derivations.theory.symbols, printed by
display.latex, carries no SymPy-style name (δ or Δ subscripted with the rest
of the name, a word as a subscript); textbook() rewrites with ν = √(g/R)
without changing the value; tables never print Python tuples.
"""
import math
import re

import pandas as pd
import pytest
import sympy as sp

from derivations.book import display as D
from derivations.theory import channel as C
from derivations.theory import symbols as S

SYMPY_NAME = re.compile(r"\\(delta|Delta)_|_\{(dot|out|max|min)\}")


def _all_symbols():
    for name in S.__all__:
        obj = getattr(S, name)
        items = obj.values() if isinstance(obj, dict) else [obj]
        for x in items:
            if isinstance(x, sp.Symbol):
                yield x
            elif isinstance(x, sp.FunctionClass):
                yield x(S.t)


def test_every_symbol_prints_in_the_notation_of_the_notation_page():
    bad = {str(x): D.latex(x) for x in _all_symbols() if SYMPY_NAME.search(D.latex(x))}
    assert not bad
    # powers and subscripts bind to the whole name
    assert D.latex(S.da ** 2).startswith("{")
    assert SYMPY_NAME.search(sp.latex(S.dr(S.t)))          # what plain SymPy would print


def test_textbook_form_keeps_the_value():
    sol = C.solve_channel()
    vals = {S.R: 6.371e6, S.g: 9.81, S.alpha0: 1e-4, S.da: 2e-3, S.dw: 3e-7, S.t: 1234.0}
    nu = math.sqrt(vals[S.g] / vals[S.R])
    for key in ("dv", "alpha", "dr"):
        tb = D.textbook(sol[key])
        assert S.g not in tb.free_symbols and S.nu in tb.free_symbols
        assert float(tb.subs(vals).subs(S.nu, nu)) == \
            pytest.approx(float(sol[key].subs(vals)), rel=1e-9)


def test_tables_and_verdicts_print_no_python_repr():
    frame = pd.DataFrame([{"sensor": "gyro", "error": "drift Δω", "bound": "1.57 °/h"}]
                         ).set_index(["sensor", "error"])
    md = D.Table(frame)._repr_markdown_()
    assert "('" not in md and "| gyro" in md.replace("  ", " ")
    c = D.compare("x", S.da, S.da)
    text = D.verdicts([c, D.compare("y", S.da, 2 * S.da)]).data
    assert "[" not in text and "PASS" not in text and "FAIL" not in text
    assert c.agreement == "matches" and c.verdict == "PASS"


def test_markdown_table_escapes_pipes_so_it_stays_a_table():
    from markdown_it import MarkdownIt
    frame = pd.DataFrame({"peak |δp|": ["8.38 m", "a | b"], "at": ["10.0 min", "49.0 min"]},
                         index=pd.Index(["straight", "turn"], name="flight"))
    html = MarkdownIt("commonmark").enable("table").render(D.Table(frame)._repr_markdown_())
    assert html.count("<tr>") == 3                       # header + two rows: a table
    assert "<th" in html and ">peak |δp|</th>" in html
    assert ">a | b</td>" in html


def test_tables_leave_out_pandas_row_numbers():
    numbered = D.Table(pd.DataFrame({"sensor": ["gyro", "accel"], "bound": ["1 °/h", "2 µg"]}))
    assert "| 0 " not in numbered._repr_markdown_() and "<th>0</th>" not in numbered._repr_html_()
    assert numbered._repr_markdown_().splitlines()[0].startswith("| sensor")
    labelled = D.Table(pd.DataFrame({"bound": ["1 °/h"]}, index=["gyro drift"]))
    assert "gyro drift" in labelled._repr_markdown_() and "gyro drift" in labelled._repr_html_()
