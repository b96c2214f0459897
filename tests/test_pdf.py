"""Plumbing code is hidden in the HTML and absent from the PDF; teaching code
stays visible in both; the PDF's structure (one Contents, solutions in their
own chapter, one Bibliography).

Reads the built book (_build/html, _build/latex/book.tex: `make book` and
`make pdf`, which `make test` runs first); skips with the reason otherwise.
"""
import re
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parent.parent
HTML = ROOT / "_build" / "html"
TEX = ROOT / "_build" / "latex" / "book.tex"
NOTEBOOKS = sorted((ROOT / "notebooks").glob("0[0-6]_*.ipynb"))


def _code_lines(cell):
    """Distinctive source lines of a code cell (not comments, not blank)."""
    return [l.strip() for l in cell.source.splitlines()
            if len(l.strip()) > 25 and not l.strip().startswith("#")]


def _tex_text():
    return TEX.read_text(encoding="utf-8")


_PYGZ = {"us": "_", "ob": "{", "cb": "}", "bs": "\\", "sq": "'", "dq": '"', "lb": "[", "rb": "]",
         "hy": "-", "ti": "~", "ca": "^", "am": "&", "lt": "<", "gt": ">", "sh": "#", "pc": "%",
         "dl": "$", "at": "@"}


def _flat(text):
    """Text without Pygments markup, braces and blanks, to compare code lines."""
    text = re.sub(r"\\PYGZ([a-z]+)\{\}", lambda m: _PYGZ.get(m.group(1), ""), text)
    text = re.sub(r"\\PYG\{[^}]*\}", "", text)
    return re.sub(r"[{}\s]", "", text)


def _segment(tex, docname):
    """The part of book.tex that one page wrote (from its label to the next page's)."""
    labels = [(m.start(), m.group(1)) for m in
              re.finditer(r"\\label\{\\detokenize\{([^}]*)::doc\}\}", tex)]
    for k, (start, name) in enumerate(labels):
        if name == docname:
            return tex[start:labels[k + 1][0] if k + 1 < len(labels) else len(tex)]
    raise AssertionError(f"{docname} not in book.tex")


@pytest.mark.skipif(not TEX.is_file(), reason="no _build/latex/book.tex: run `make pdf` (make test does)")
@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_plumbing_absent_from_the_pdf_teaching_code_present(path):
    seg = _flat(_segment(_tex_text(), f"notebooks/{path.stem}"))
    nb = nbformat.read(path, as_version=4)
    hidden = [c for c in nb.cells if c.cell_type == "code" and "hide-input" in c.metadata.get("tags", [])]
    shown = [c for c in nb.cells if c.cell_type == "code" and not set(c.metadata.get("tags", []))
             & {"hide-input", "remove-input", "hide-cell", "remove-cell"}]
    assert hidden, f"{path.name}: no plumbing cell tagged hide-input"
    for cell in hidden:
        for line in _code_lines(cell):
            assert _flat(line) not in seg, f"{path.name}: plumbing {line!r} printed in the PDF"
    for cell in shown:
        for line in _code_lines(cell):
            assert _flat(line) in seg, f"{path.name}: teaching code {line!r} missing from the PDF"


@pytest.mark.skipif(not (HTML / "index.html").is_file(), reason="run `make book` first")
@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_plumbing_folded_in_the_html(path):
    page = (HTML / "notebooks" / f"{path.stem}.html").read_text(encoding="utf-8")
    nb = nbformat.read(path, as_version=4)
    n_hidden = sum(1 for c in nb.cells if c.cell_type == "code"
                   and "hide-input" in c.metadata.get("tags", []))
    # myst-nb folds each hidden input behind a <details> toggle
    assert page.count('class="cell tag_hide-input') == n_hidden
    assert page.count('<details class="admonition hide above-input"') == n_hidden


@pytest.mark.skipif(not TEX.is_file(), reason="no _build/latex/book.tex: run `make pdf` (make test does)")
def test_pdf_structure():
    tex = _tex_text()
    assert "\\renewcommand{\\contentsname}{Contents}" in tex
    chapters = re.findall(r"\\chapter\{([^}]*)\}", tex)
    assert chapters.count("Bibliography") == 1
    assert "Solutions to the exercises" in chapters
    assert chapters.index("Solutions to the exercises") == chapters.index("Bibliography") - 1
    # no solution left under its exercise: every one is after the chapter
    sol = tex.index("\\chapter{Solutions to the exercises}")
    assert all(m.start() > sol for m in re.finditer(r"\\begin\{sphinxadmonition\}\{note\}\{Solution", tex)) \
        or "Solution to" not in tex[:sol]


def raw_tex_in_prose(tex: str) -> list[str]:
    """TeX that the LaTeX writer escaped into printed text (``\\$``,
    ``\\textbackslash{}times``): math or markup that reached a page as
    characters. Code (Verbatim blocks, inline literals) may show TeX."""
    text = re.sub(r"\\begin\{sphinxVerbatim\}.*?\\end\{sphinxVerbatim\}", "", tex, flags=re.S)
    text = re.sub(r"\\sphinxupquote\{(?:\\[{}]|\{\}|[^{}])*\}", "", text)
    return [text[max(0, m.start() - 50):m.end() + 20].replace("\n", " ")
            for m in re.finditer(r"\\textbackslash\{\}[A-Za-z]{2,}|\\\$", text)]


def test_raw_tex_detector_finds_escaped_math_not_code():
    assert raw_tex_in_prose(r"error is \$1.6 \textbackslash{}times 10\$ of") != []
    assert raw_tex_in_prose(r"read in \textbackslash{}texttt hg\_model docs") != []
    assert raw_tex_in_prose(r"type \sphinxcode{\sphinxupquote{\textbackslash{}delta\_r}} here") == []
    assert raw_tex_in_prose("\\begin{sphinxVerbatim}\n\\textbackslash{}frac \\$\n\\end{sphinxVerbatim}") == []


@pytest.mark.skipif(not TEX.is_file(), reason="no _build/latex/book.tex: run `make pdf` (make test does)")
def test_no_raw_tex_printed_in_the_pdf():
    assert raw_tex_in_prose(_tex_text()) == []
