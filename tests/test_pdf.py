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
LOG = ROOT / "_build" / "latex" / "book.log"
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


def _overfull_checker() -> str:
    """The overfull-box check embedded in tools/build_pdf.sh (its Python part)."""
    script = (ROOT / "tools" / "build_pdf.sh").read_text(encoding="utf-8")
    m = re.search(r'"\$OVERFULL_ALLOWED" <<\'PY\' \|\| exit 1\n(.*?)\nPY\n', script, re.S)
    assert m, "the overfull check is no longer where this test reads it"
    return m.group(1)


def _run_checker(tmp_path, tex, log, allowed=""):
    import subprocess
    import sys
    (tmp_path / "book.tex").write_text(tex, encoding="utf-8")
    (tmp_path / "book.log").write_text(log, encoding="utf-8")
    return subprocess.run([sys.executable, "-", str(tmp_path / "book.tex"), str(tmp_path / "book.log"), "5",
                           allowed], input=_overfull_checker(), text=True, capture_output=True)


TWO_PAGES = "\n".join(["\\label{\\detokenize{notebooks/a::doc}}", "x", "y",
                 "\\label{\\detokenize{notebooks/b::doc}}", "z", "w"])


def test_overfull_check_names_the_page_of_a_wide_and_of_a_tall_box(tmp_path):
    log = ("[1] [2]\nOverfull \\hbox (12.5pt too wide) in alignment at lines 5--6\n"
           "Overfull \\hbox (3.0pt too wide) in paragraph at lines 2--2\n"
           "[3]\nOverfull \\vbox (313.5pt too high) has occurred while \\output is active []\n"
           "Overfull \\vbox (6.5pt too high) detected at line 2\n")
    run = _run_checker(tmp_path, TWO_PAGES, log)
    assert run.returncode == 1
    assert "1 overfull box(es) > 5 pt in notebooks/b" in run.stdout       # the 12.5 pt table
    assert "1 overfull box(es) > 5 pt in notebooks/a" in run.stdout       # the 6.5 pt box (3 pt is fine)
    assert "printed page 4 (a box taller than the page)" in run.stdout
    # a tolerated page is reported, not failed on; the others still fail
    assert _run_checker(tmp_path, TWO_PAGES, log, "notebooks/a notebooks/b").returncode == 1
    assert _run_checker(tmp_path, TWO_PAGES, "Overfull \\hbox (9pt too wide) in paragraph at lines 5--5\n",
                        "notebooks/b").returncode == 0
    assert _run_checker(tmp_path, TWO_PAGES, "Overfull \\hbox (4.9pt too wide) in paragraph at lines 5--5\n"
                        ).returncode == 0


@pytest.mark.skipif(not LOG.is_file(), reason="no _build/latex/book.log: run `make pdf` (make test does)")
def test_the_built_pdf_has_no_overfull_box(tmp_path):
    run = _run_checker(tmp_path, _tex_text(), LOG.read_text(encoding="utf-8", errors="replace"))
    assert run.returncode == 0 and "no overfull box" in run.stdout, run.stdout + run.stderr


# --------------------------------------------------------------------------
# what a reader of the PDF saw cut or doubled (issue 37's table, last row)
# --------------------------------------------------------------------------

PDF = ROOT / "_build" / "latex" / "book.pdf"
#: a symbol (one letter, then an underscore) at the end of a line: "N_" | "ω"
SPLIT_SYMBOL = re.compile(r"(?:^|\s)[A-Za-zΑ-Ωα-ωϖ]_$", re.M)
#: a requirement's title cut short where a page refers to it (sphinx-needs' default)
CUT_TITLE = re.compile(r"\w\.\.\. \((?:REQ|VER)-[A-Z0-9-]+\)")


def _pdf_text() -> str:
    import shutil
    import subprocess
    if shutil.which("pdftotext") is None:
        pytest.skip("no pdftotext (poppler-utils: tools/install_system_deps.sh)")
    return subprocess.run(["pdftotext", "-layout", str(PDF), "-"], capture_output=True, text=True,
                          check=True).stdout


def test_the_pdf_readers_checks_find_what_they_look_for():
    assert SPLIT_SYMBOL.search("Gyro angle random walk N_\n ω")
    assert SPLIT_SYMBOL.search("misalignment a_\nmax")
    assert not SPLIT_SYMBOL.search("tests/test_\nverification.py") and not SPLIT_SYMBOL.search("a_max\n")
    assert CUT_TITLE.search("The unit: horizontal positi... (REQ-UNIT)")
    assert not CUT_TITLE.search("The unit: horizontal position error within δr (REQ-UNIT)")


@pytest.mark.skipif(not PDF.is_file(), reason="no _build/latex/book.pdf: run `make pdf` (make test does)")
def test_no_symbol_split_no_title_cut_no_doubled_unit_in_the_pdf():
    text = _pdf_text()
    splits = [text[max(0, m.start() - 40):m.end() + 5] for m in SPLIT_SYMBOL.finditer(text)]
    assert not splits, splits[:5]
    assert not CUT_TITLE.findall(text)
    assert not re.findall(r"\bkm\s+km\b", text)


@pytest.mark.skipif(not (HTML / "notebooks").is_dir(), reason="no _build/html: run `make book`")
def test_no_requirement_title_is_cut_in_the_html():
    cut = {p.name: CUT_TITLE.findall(re.sub(r"<[^>]+>", "", p.read_text(encoding="utf-8")))
           for p in HTML.rglob("*.html")}
    assert not {k: v for k, v in cut.items() if v}


@pytest.mark.skipif(not (HTML / "notebooks").is_dir(), reason="no _build/html: run `make book`")
def test_every_image_of_a_page_is_a_numbered_figure_with_a_caption():
    """Issue 39: my_imu showed six plots without a caption or a number."""
    from bs4 import BeautifulSoup
    bare = {}
    for page in sorted(HTML.rglob("*.html")):
        soup = BeautifulSoup(page.read_text(encoding="utf-8"), "html.parser")
        article = soup.find("article")
        if article is None:
            continue
        for img in article.find_all("img"):
            fig = img.find_parent("figure")
            caption = fig.find("figcaption") if fig else None
            if caption is None or caption.find(class_="caption-number") is None:
                bare.setdefault(str(page.relative_to(HTML)), []).append(img.get("src", "")[-24:])
    assert not bare, bare


#: a table of limits: a header names the shall-value or the allocated limit
LIMIT_HEADER = re.compile(r"\bshall not exceed\b|\ballocated limit\b")


@pytest.mark.skipif(not (HTML / "notebooks").is_dir(), reason="no _build/html: run `make book`")
def test_every_table_of_limits_states_the_statistic():
    """Issue 37: "the statistic in every table of limits". A table whose header
    names the shall-value or the allocated limit has a statistic column."""
    from bs4 import BeautifulSoup
    missing, seen = [], 0
    for page in sorted(HTML.rglob("*.html")):
        soup = BeautifulSoup(page.read_text(encoding="utf-8"), "html.parser")
        article = soup.find("article")
        for table in (article.find_all("table") if article else []):
            heads = " | ".join(th.get_text(" ", strip=True).lower() for th in table.find_all("th"))
            if LIMIT_HEADER.search(heads):
                seen += 1
                if "statistic" not in heads:
                    missing.append(f"{page.relative_to(HTML)}: {heads[:80]}")
    assert seen >= 10 and not missing, missing
