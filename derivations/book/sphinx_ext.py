"""The book's own Sphinx extension (listed in _config.yml).

Plumbing code cells carry the tag ``hide-input``: in HTML myst-nb folds their
source behind a toggle, but a printed page cannot unfold, and the LaTeX writer
would print it in full. For the LaTeX (PDF) builder this post-transform drops
the source of every hidden-input cell (``hide-input``, ``hide-cell``; myst-nb
itself drops ``remove-input``), keeping the outputs: the PDF shows what the
reader needs, the narrative, equations, tables and figures.

For the same builder, :class:`SolutionsAtTheEnd` collects the exercise
solutions into one chapter before the bibliography, and :class:`TablesFit`
gives every table that wraps column widths from its longest words (so no
table runs into the margin). For HTML,
:func:`drop_duplicate_inline_scripts` keeps sphinx-thebe's inline script from
being declared twice on every page, :class:`FigureAltText` gives every figure's
image its caption as alternative text (a glued figure would otherwise be
announced by its file name), and :func:`copy_engine` copies the page's
engine (``engine/``, the project's own JavaScript) to ``_static/engine/``, beside
the third-party code that ``html_static_path`` copies from ``_vendor/``.
"""
from __future__ import annotations

import math
import re
from pathlib import Path

from docutils import nodes
from sphinx.transforms.post_transforms import SphinxPostTransform
from sphinx.util import logging

logger = logging.getLogger(__name__)

#: the page's engine: the project's own JavaScript and its generated modules
ENGINE = Path(__file__).resolve().parents[2] / "engine"

HIDDEN_INPUT = {"input", "input+output", "all"}


def plumbing_sources(doctree: nodes.Node) -> list[nodes.Element]:
    """The source containers of the cells whose input is hidden."""
    out = []
    for cell in doctree.findall(nodes.container):
        if cell.get("nb_element") != "cell_code" or cell.get("hide_mode") not in HIDDEN_INPUT:
            continue
        out += [c for c in cell.children
                if isinstance(c, nodes.container) and c.get("nb_element") == "cell_code_source"]
    return out


class DropHiddenInput(SphinxPostTransform):
    """Remove hidden cell sources from the LaTeX doctree."""

    default_priority = 5          # before myst-nb's own post-transforms
    builders = ("latex",)

    def run(self, **kwargs) -> None:
        for source in plumbing_sources(self.document):
            source.parent.remove(source)


# --- tables that fit the page ------------------------------------------------
# The PDF's text width (a4paper, 10pt, Sphinx's default geometry: 452.97 pt)
# and what each column loses to its padding (2 \tabcolsep = 12 pt).
TEXT_WIDTH_PT = 452.97
COLUMN_PAD_PT = 12.0
# Tables are set in \footnotesize (8 pt; \booktablesize in _config.yml's
# preamble). Conservative advance widths per character at that size
# (FreeSerif body text averages 3.6 pt, its digits 4 pt; FreeSans Bold
# headers and FreeMono literals 4.8 pt), so an estimate errs towards a wider
# column.
CHAR_PT = {"body": 4.0, "head": 4.8, "literal": 4.8}
# the sizes a table may be set in: \footnotesize, or \scriptsize (7 pt) when
# its words do not fit at 8 pt
SIZES = ((1.0, None), (7 / 8, r"\scriptsize"))
# a table estimated taller than this is set as a longtable (it may break
# across pages; the text height is 700.5 pt): the baseline skip of
# \footnotesize and what a row adds (its rule and padding)
TALL_PT = 450.0
LINE_PT = 9.5
ROW_PAD_PT = 4.0
# where a line may break between words (not at a no-break space)
BLANK = re.compile(r"[ \t\n]")
# a number and its unit ("0.0035 °/h", "6.7 min") stay on one line
NUMBER_UNIT = re.compile(r"(?<=\d) (?=[^\s\d(–-][^\s]{0,8}(?:[\s,;:)]|$))")


def _pieces(entry: nodes.Element, head: bool):
    """(text, pt per character) of each text run of a table cell (the text
    of an inline literal is its only child)."""
    for text in entry.findall(nodes.Text):
        style = ("literal" if isinstance(text.parent, nodes.literal)
                 else "head" if head else "body")
        yield str(text), CHAR_PT[style]


def cell_widths(entry: nodes.Element, head: bool) -> tuple[float, float]:
    """(longest unbreakable word, whole text on one line) of a cell, in pt.

    A word is what lies between blanks (a no-break space joins); it is not
    hyphenated in the estimate (numbers, units and literals never are), so
    the minimum errs wide.
    """
    word = line = current = 0.0
    for text, pt in _pieces(entry, head):
        for i, part in enumerate(BLANK.split(text)):
            if i:                       # a blank: the word before it ends
                word, current = max(word, current), 0.0
                line += pt
            current += len(part) * pt
            line += len(part) * pt
    return max(word, current), line


def fit_columns(minimum: list[float], natural: list[float],
                width: float = TEXT_WIDTH_PT, pad: float = COLUMN_PAD_PT):
    """Column widths (pt, padding included) and a font scale for a table.

    Every column gets at least its longest word; what is left of the text
    width goes to the columns by how much more than that their longest
    cell needs. When the words alone do not fit at 8 pt, the
    smaller size of :data:`SIZES` is taken. Returns
    ``(widths, scale, size_command)``; ``size_command`` is None at the
    tables' own size.
    Raises ValueError when not even the smallest size fits (the build's
    overfull check would fail on it anyway; this says which table).
    """
    room = width - pad * len(minimum)
    for scale, command in SIZES:
        lo = [scale * m for m in minimum]
        hi = [max(scale * n, l) for n, l in zip(natural, lo)]
        if sum(lo) <= room:
            break
    else:
        raise ValueError(f"the longest words of the columns need {sum(minimum):.0f} pt at 8 pt,"
                         f" more than the {room:.0f} pt of the text width even at {scale:g} of the size")
    spare = room - sum(lo)
    want = [h - l for h, l in zip(hi, lo)]
    if sum(want) <= spare:              # every cell fits on one line: no wrapping
        extra = [w + (spare - sum(want)) / len(want) for w in want]
    else:
        extra = [spare * w / sum(want) for w in want]
    return [l + e + pad for l, e in zip(lo, extra)], scale, command


def table_height(cells, widths, scale: float = 1.0) -> float:
    """Estimated height (pt) of a table whose cells' (word, line) widths are
    ``cells`` (rows of :func:`cell_widths`), set in columns ``widths`` (pt,
    padding included) at ``scale`` of the tables' size."""
    height = 0.0
    for row in cells:
        lines = max(math.ceil(scale * line / max(w - COLUMN_PAD_PT, 1.0)) or 1
                    for (_, line), w in zip(row, widths))
        height += lines * LINE_PT * scale + ROW_PAD_PT
    return height


def join_number_units(table: nodes.Element) -> None:
    """A number and the unit after it are joined by a no-break space in
    every cell (not in literals), so "0.0035 °/h" never breaks in two."""
    for text in list(table.findall(nodes.Text)):
        if isinstance(text.parent, nodes.literal):
            continue
        joined = NUMBER_UNIT.sub("\u00a0", str(text))
        if joined != str(text):
            text.parent.replace(text, nodes.Text(joined))


#: a symbol with a subscript as a label writes it (a_max, N_ω, σ_a): vocabulary's pattern
SYMBOL = re.compile(r"(?<![\w$])([A-Za-zΑ-Ωα-ωϖ])_([A-Za-zα-ω0-9]+)(?![\w$])")


def join_symbols(table: nodes.Element) -> None:
    """A symbol written with an underscore (``N_ω``) stays on one line in every
    cell (not in literals): the tables let an identifier_with_underscores
    break after an underscore (``\\_`` in the preamble), which split "N_ω"
    into "N_" and "ω" at a line's end. Each symbol becomes a LaTeX box."""
    for text in list(table.findall(nodes.Text)):
        if text.parent is None or isinstance(text.parent, (nodes.literal, nodes.raw)):
            continue
        value = str(text)
        pieces, at = [], 0
        for m in SYMBOL.finditer(value):
            pieces.append(nodes.Text(value[at:m.start()]))
            pieces.append(nodes.raw("", "\\mbox{%s\\textunderscore{}%s}" % m.groups(), format="latex"))
            at = m.end()
        if not pieces:
            continue
        pieces.append(nodes.Text(value[at:]))
        text.parent.replace(text, [n for n in pieces if not (isinstance(n, nodes.Text) and not str(n))])


def fits_one_line(natural: list[float], width: float = TEXT_WIDTH_PT,
                  pad: float = COLUMN_PAD_PT) -> bool:
    """Does every cell fit on one line (``natural``: each column's longest
    cell, header included)? Then tabulary sets the table at its natural
    widths and nothing wraps."""
    return sum(natural) <= width - pad * len(natural)


class TablesFit(SphinxPostTransform):
    """Tables of the PDF whose cells wrap get column widths.

    Sphinx sets a table without widths with ``tabulary``, which shares the
    text width by the length of each column's longest cell and never looks
    at its longest *word*: a narrow column of numbers under a long header,
    or a column of code literals, then runs over its neighbour (or, where
    it can, is hyphenated: "sen-sor"). A long table (more than 30 rows:
    ``longtable``) gets ``l`` columns, which never wrap. Every table whose
    cells do not all fit on one line (:func:`fits_one_line`) and every long
    table get their widths here: each column its longest word, the rest
    shared by what the cells need beyond it (:func:`fit_columns`), in a
    smaller size when the words alone are wider than the page; a table
    estimated taller than :data:`TALL_PT` becomes a ``longtable`` that may
    break across pages (:func:`table_height`). A number and its unit are
    joined first (:func:`join_number_units`). The estimate is conservative;
    the PDF build still counts overfull boxes and fails on any wider or
    taller than 5 pt (``tools/build_pdf.sh``).
    """

    default_priority = 910
    builders = ("latex",)

    def run(self, **kwargs) -> None:
        for table in list(self.document.findall(nodes.table)):
            join_number_units(table)
            self._fit(table)
            join_symbols(table)

    def _fit(self, table: nodes.table) -> None:
        """One table's column widths (see the class)."""
        if "colwidths-given" in table["classes"]:
            return
        groups = [g for g in table.children if isinstance(g, nodes.tgroup)]
        if len(groups) != 1:
            return
        group = groups[0]
        specs = [c for c in group.children if isinstance(c, nodes.colspec)]
        rows = [(row, isinstance(row.parent, nodes.thead)) for row in group.findall(nodes.row)]
        if not specs or any(len(row.children) != len(specs) for row, _ in rows):
            return                  # spanned cells: leave them to Sphinx
        # a header may wrap: its words count towards a column's minimum,
        # its length not towards the share of the width
        minimum = [0.0] * len(specs)
        natural = [0.0] * len(specs)
        whole = [0.0] * len(specs)
        cells = []
        for row, head in rows:
            cells.append([cell_widths(entry, head) for entry in row.children])
            for i, (word, line) in enumerate(cells[-1]):
                minimum[i] = max(minimum[i], word)
                whole[i] = max(whole[i], line)
                if not head:
                    natural[i] = max(natural[i], line)
        long = len(rows) > 30 or "longtable" in table["classes"]
        if not long and fits_one_line(whole):
            return
        try:
            widths, scale, command = fit_columns(minimum, natural)
        except ValueError as err:
            logger.warning("table does not fit the PDF's page: %s", err, location=table)
            return
        if not long and table_height(cells, widths, scale) > TALL_PT:
            table["classes"].append("longtable")    # may break across pages
        for spec, w in zip(specs, widths):
            spec["colwidth"] = max(1, round(10 * w))
        table["classes"].append("colwidths-given")
        if command:
            parent = table.parent
            at = parent.index(table)
            parent.insert(at + 1, nodes.raw("", "\\endgroup\n", format="latex"))
            parent.insert(at, nodes.raw(
                "", "\\begingroup\\renewcommand{\\booktablesize}{%s}\n" % command, format="latex"))


class SolutionsAtTheEnd(SphinxPostTransform):
    """The PDF prints the exercise solutions in a chapter of their own.

    The LaTeX builder resolves the whole book as one doctree, so this
    post-transform (after sphinx-exercise's own, which title each solution
    "Solution to Exercise N") moves every solution out of its chapter into a
    chapter "Solutions to the exercises" placed before the bibliography, in
    the order of the book, each on one page (a minipage). The HTML keeps
    them under their exercises (folded).
    """

    default_priority = 900
    builders = ("latex",)

    def run(self, **kwargs) -> None:
        from sphinx_exercise.nodes import solution_node

        solutions = list(self.document.findall(solution_node))
        if not solutions:
            return
        chapter = nodes.section(ids=["solutions-to-the-exercises"],
                                names=["solutions to the exercises"])
        chapter += nodes.title("", "Solutions to the exercises")
        for sol in solutions:
            sol.parent.remove(sol)
            # each solution is short: kept on one page (a framed box split
            # after a displayed equation ran into the footer)
            chapter += nodes.raw("", "\\par\\noindent\\begin{minipage}{\\linewidth}\n", format="latex")
            chapter += sol
            chapter += nodes.raw("", "\\end{minipage}\\par\\medskip\n", format="latex")
        top = [n for n in self.document.findall(nodes.section)
               if not isinstance(n.parent, nodes.section)]
        bib = [n for n in top if n.children and isinstance(n[0], nodes.title)
               and n[0].astext().strip() == "Bibliography"]
        if bib:
            bib[0].parent.insert(bib[0].parent.index(bib[0]), chapter)
        elif top:
            top[-1].parent.append(chapter)
        else:
            self.document.append(chapter)


def drop_duplicate_inline_scripts(app, env, docnames) -> None:
    """Declare sphinx-thebe's inline configuration script once per page.

    sphinx-thebe 0.3.1 adds it with ``app.add_js_file(None, body=...)`` in
    ``env-before-read-docs``, after the HTML builder was initialised, so Sphinx
    7.4 puts it in the builder's list (filename ``None``) and in the registry,
    from which ``prepare_writing`` adds it again (filename ``''``: not equal to
    ``None``, so not de-duplicated). Every page then declared
    ``const THEBE_JS_URL`` twice, a console error. Every ``None`` entry of the
    builder's list is such a late addition and also in the registry, so
    dropping those leaves each inline script exactly once.
    """
    js = getattr(app.builder, "_js_files", None)
    if js is not None:
        js[:] = [a for a in js if a.filename is not None]


def copy_engine(static: Path) -> Path:
    """Copy ``engine/`` (its JavaScript and CSS, generated modules included) to
    ``static/engine``; return that folder. Used by the HTML build and by tests
    that lay out a page by hand."""
    from sphinx.util.fileutil import copy_asset
    dest = Path(static) / "engine"
    copy_asset(str(ENGINE), str(dest), excluded=lambda path: path.endswith(".md"))
    return dest


def _copy_engine(app, exception):
    if exception is None and app.builder.format == "html":
        copy_engine(Path(app.outdir) / "_static")


def _join_table_symbols(app, doctree, docname) -> None:
    """:func:`join_symbols` in every table of the PDF, sphinx-needs' included."""
    if app.builder.format != "latex":
        return
    for table in list(doctree.findall(nodes.table)):
        join_symbols(table)


def placeholder_alt(alt: str, uri: str) -> bool:
    """True when an image's alternative text says nothing: empty, or its file's
    name (what HTML writes for a glued figure)."""
    alt = (alt or "").strip()
    return not alt or alt == uri or alt.lower().endswith((".png", ".svg", ".jpg"))


def alt_text(figure: nodes.figure) -> str:
    """A figure's caption as one line of plain text ("" without a caption)."""
    cap = next(iter(figure.findall(nodes.caption)), None)
    return " ".join(cap.astext().split()) if cap is not None else ""


class FigureAltText(SphinxPostTransform):
    """Every image of a captioned figure without its own alternative text gets
    the caption as its ``alt`` (HTML writes the image's file name otherwise,
    which is what a screen reader would read out)."""

    default_priority = 920            # after myst-nb pastes the glued figures
    formats = ("html",)

    def run(self, **kwargs) -> None:
        for fig in self.document.findall(nodes.figure):
            text = alt_text(fig)
            if not text:
                continue
            for img in fig.findall(nodes.image):
                if placeholder_alt(img.get("alt", ""), img.get("uri")):
                    img["alt"] = text


def setup(app):
    app.connect("build-finished", _copy_engine)
    app.add_post_transform(FigureAltText)
    app.add_post_transform(DropHiddenInput)
    app.add_post_transform(SolutionsAtTheEnd)
    app.add_post_transform(TablesFit)
    # sphinx-needs writes its tables at doctree-resolved (priority 500), after the
    # post-transforms: their symbols are joined after it
    app.connect("doctree-resolved", _join_table_symbols, priority=900)
    # after sphinx-thebe's own handler (priority 500)
    app.connect("env-before-read-docs", drop_duplicate_inline_scripts, priority=900)
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True}
