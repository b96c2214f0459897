"""No answer before the attempt: the student edition (HTML, PDF, notebooks) holds no
solution, no model answer and no verdict; the instructor edition holds them all.

Reads the built editions (`make student`, `make instructor`; `make test` builds
them) and skips with the reason otherwise. The same search run on the reader's
book must find the solutions: that shows the search can fail.
"""
import functools
import json
import re
import subprocess
from pathlib import Path

import nbformat
import pytest
from bs4 import BeautifulSoup

from derivations.book import course_ext, problems

ROOT = Path(__file__).resolve().parent.parent
READER = ROOT / "_build" / "html"
STUDENT = ROOT / "_build" / "student" / "_build" / "html"
STUDENT_PDF = ROOT / "_build" / "student" / "_build" / "latex" / "book.pdf"
INSTRUCTOR_PDF = ROOT / "_build" / "instructor" / "_build" / "latex" / "book.pdf"

needs_student = pytest.mark.skipif(not (STUDENT / "index.html").is_file(),
                                   reason="run `make student` first (make test does)")


def _plain(md: str) -> str:
    """Markdown of a solution as a reader sees it: no roles, no math, no markup."""
    md = re.sub(r"\{glue:[a-z]*\}`[^`]*`", " ", md)
    md = re.sub(r"\{doc\}`([^`<]*)(<[^>]*>)?`", r"\1", md)
    md = re.sub(r"\$\$.*?\$\$|\$[^$]*\$", " ", md, flags=re.S)
    md = re.sub(r"[*_`]", "", md)
    return " ".join(md.split())


def _public() -> str:
    """What the book says outside its solutions and answer keys (raw text)."""
    parts = [p.read_text(encoding="utf-8") for p in (ROOT / "book").glob("*.md")]
    for nb in (ROOT / "notebooks").glob("*.ipynb"):
        for c in nbformat.read(nb, as_version=4).cells:
            if c.cell_type == "markdown" and not c.source.startswith("````{solution}"):
                parts.append(c.source)
    return "\n".join(parts)


def _answers():
    """Per problem: distinctive phrases of its solution, and its model answers
    (those the book does not print anyway: the Schuler period is public)."""
    public = _public()
    out = {}
    for doc in {p.chapter for p in problems.PROBLEMS.values()}:
        cells = nbformat.read(ROOT / f"{doc}.ipynb", as_version=4).cells
        # what the chapter says outside its solutions is not an answer
        prose = " ".join(
            " ".join(_plain(c.source).split()) for c in cells
            if c.cell_type == "markdown" and not c.source.startswith("````{solution}"))
        for i, c in enumerate(cells):
            m = re.match(r"````\{solution\} (\S+)\n:class: dropdown\n\n(.*)````\s*$", c.source, re.S)
            if not m:
                continue
            label, body = m.group(1), m.group(2)
            body = re.sub(r"```\{only\}.*?```", "", body, flags=re.S)
            words = _plain(body).split()
            # phrases of eight words from the solution's prose
            phrases = [" ".join(words[k:k + 8]) for k in range(0, max(1, len(words) - 8), 12)]
            key = cells[i - 3].source
            models = re.findall(rf'check_answer\("{label}", f?"([^"]+)"\)\.ok', key)
            out[label] = ([p for p in phrases if len(p) > 30 and p not in prose],
                          [m for m in models if "{" not in m and len(m) >= 6 and m not in public])
    return out


ANSWERS = _answers()


def _page_texts(html_dir: Path):
    out = {}
    for page in html_dir.rglob("*.html"):
        if "_static" in page.parts or "slides" in page.parts:
            continue
        raw = page.read_text(encoding="utf-8")
        soup = BeautifulSoup(raw, "html.parser")
        for tag in soup(["script", "style"]):
            tag.decompose()
        out[page.relative_to(html_dir).as_posix()] = (raw, " ".join(soup.get_text(" ").split()))
    return out


def _found(texts, answers):
    hits = []
    for label, (phrases, models) in answers.items():
        for page, (raw, text) in texts.items():
            for p in phrases:
                if p in text:
                    hits.append((label, page, p))
            for mdl in models:
                if mdl in raw:
                    hits.append((label, page, mdl))
    return hits


def test_every_problem_has_phrases_to_look_for():
    assert set(ANSWERS) == set(problems.PROBLEMS)
    assert all(phrases for phrases, _ in ANSWERS.values())


@pytest.mark.skipif(not (READER / "index.html").is_file(), reason="run `make book` first")
def test_the_search_finds_the_solutions_in_the_readers_book():
    hits = _found(_page_texts(READER), ANSWERS)
    found = {label for label, _, _ in hits}
    assert len(found) >= 0.9 * len(ANSWERS), sorted(set(ANSWERS) - found)[:10]


@needs_student
def test_the_student_html_holds_no_solution_and_no_model_answer():
    hits = _found(_page_texts(STUDENT), ANSWERS)
    assert not hits, hits[:5]


@needs_student
def test_the_student_html_holds_no_verdict_no_source_and_no_answer_key():
    texts = _page_texts(STUDENT)
    for page, (raw, text) in texts.items():
        assert "✔" not in text and "correct." not in text, page
        assert "answer key of" not in raw, page
        assert 'class="solution' not in raw, page
    assert not (STUDENT / "_sources").exists()
    # every chapter's notebook, stripped, for the student to work in
    nbs = {p.stem for p in (STUDENT / course_ext.STUDENT_NOTEBOOKS).glob("*.ipynb")}
    want = {d.split("/", 1)[1] for d in problems.by_chapter()}
    assert want <= nbs


@needs_student
def test_the_student_notebooks_hold_no_answer():
    answers = _answers()
    for path in (STUDENT / course_ext.STUDENT_NOTEBOOKS).glob("*.ipynb"):
        nb = json.loads(path.read_text(encoding="utf-8"))
        text = "\n".join("".join(c["source"]) for c in nb["cells"])
        assert "{solution}" not in text and "answer key of" not in text, path.name
        assert all(not c.get("outputs") for c in nb["cells"] if c["cell_type"] == "code")
        plain = " ".join(_plain(text).split())
        for label, (phrases, models) in answers.items():
            for p in phrases:
                assert p not in plain, (path.name, label, p)
            for m in models:
                assert m not in text, (path.name, label, m)
        # the answer cells are there, empty
        if any(p.chapter.endswith(path.stem) for p in problems.PROBLEMS.values()):
            assert 'answer = ""' in text


@functools.lru_cache(maxsize=4)
def _pdf_layout(path: Path) -> str:
    """pdftotext's layout text of a PDF (read once per test session)."""
    return subprocess.run(["pdftotext", "-layout", str(path), "-"], capture_output=True, text=True,
                          check=True).stdout


def _pdf_text(path: Path) -> str:
    return " ".join(_pdf_layout(path).split())


@pytest.mark.skipif(not STUDENT_PDF.is_file(), reason="run `make student` first")
def test_the_student_pdf_holds_no_solution():
    text = _pdf_text(STUDENT_PDF)
    assert "Student edition" in text
    assert "Solutions to the exercises" not in text
    assert "Instructor's notes" not in text
    # phrases are searched with the PDF's line breaks removed
    hits = [(label, p) for label, (phrases, _) in ANSWERS.items() for p in phrases if p in text]
    assert not hits, hits[:5]


@pytest.mark.skipif(not INSTRUCTOR_PDF.is_file(), reason="run `make instructor` first")
def test_the_instructor_pdf_holds_the_solutions_and_the_notes():
    text = _pdf_text(INSTRUCTOR_PDF)
    assert "Instructor edition" in text and "Solutions to the exercises" in text
    assert "Instructor's notes" in text and "Misconception:" in text
    found = {label for label, (phrases, _) in ANSWERS.items() if any(p in text for p in phrases)}
    assert len(found) >= 0.8 * len(ANSWERS), sorted(set(ANSWERS) - found)[:10]


def test_the_stripped_notebook_keeps_the_answer_cells_and_drops_the_rest():
    nb = json.loads((ROOT / "notebooks" / "03_solution.ipynb").read_text(encoding="utf-8"))
    out = course_ext.strip_notebook(nb)
    srcs = ["".join(c["source"]) if isinstance(c["source"], list) else c["source"] for c in out["cells"]]
    assert not any(s.startswith("````{solution}") for s in srcs)
    assert not any("answer key of" in s for s in srcs)
    assert sum(s.startswith('answer = ""') for s in srcs) == len(problems.by_chapter()["notebooks/03_solution"])
    assert all(not c.get("outputs") for c in out["cells"] if c["cell_type"] == "code")


@needs_student
def test_every_pdf_the_student_edition_links_is_there():
    # issue 39: the student HTML linked _static/book.pdf, which its build (make test's
    # --html-only) never writes, and which in the reader's book holds every solution
    missing = []
    for page in STUDENT.rglob("*.html"):
        soup = BeautifulSoup(page.read_text(encoding="utf-8"), "html.parser")
        for a in soup.find_all("a", href=True):
            href = a["href"].split("#", 1)[0]
            if href.endswith(".pdf") and not href.startswith(("http:", "https:")):
                if not (page.parent / href).resolve().is_file():
                    missing.append(f"{page.relative_to(STUDENT)}: {href}")
    assert not missing, missing[:5]
    intro = (STUDENT / "book" / "intro.html").read_text(encoding="utf-8")
    # the command is markup (<code><span>make</span> <span>student</span></code>): read the text
    text = " ".join(BeautifulSoup(intro, "html.parser").get_text().split())
    assert "make student writes it to" in text and 'download="book.pdf"' not in intro


# --- the numbers of the answer keys (issue 39: no answer before the attempt) ---------

#: a number of a student page equal, to its printed figures, to a problem's answer but
#: another quantity; each says what it is. Any other hit fails the test.
_STEP = "60.0 s, a time step in the page's code, not the steepest bank (60.0°)"
_HEADING = "1.16°, a heading change still to come in the banked turn, not the HG1700's factor"
COINCIDENCES = {
    ("pr-max-bank", "notebooks/09_budget.html"): _STEP,
    ("pr-max-bank", "notebooks/09c_kalman_lesson.html"): _STEP,
    ("pr-max-bank", "notebooks/parameter_ranges.html"): _STEP,
    ("pr-max-bank", f"{course_ext.STUDENT_NOTEBOOKS}/09_budget.ipynb"): _STEP,
    ("pr-max-bank", f"{course_ext.STUDENT_NOTEBOOKS}/09c_kalman_lesson.ipynb"): _STEP,
    ("pr-products-factor", "notebooks/09b_aided_phase.html"): _HEADING,
    ("pr-products-factor", f"{course_ext.STUDENT_NOTEBOOKS}/09b_aided_phase.ipynb"): _HEADING,
    ("pr-products-factor", "notebooks/errata.html"):
        "1.16, the ratio of two gyro-misalignment columns of an errata table",
}


def _numeric_keys() -> dict:
    """Per numeric problem, its answer key's value in the problem's unit."""
    keys = json.loads(problems.TARGET.read_text(encoding="utf-8"))
    return {label: e["key"]["value"] for label, e in keys.items()
            if not label.startswith("_") and e["key"].get("type") == "number" and e["key"]["value"]}


_TOKEN = re.compile(r"(?<![\w.])\d+(?:\.\d+)?(?![\w])")


def _tokens(text: str) -> set:
    """The numbers a text prints with three significant figures or more, as
    (value, decimals): a key printed to fewer figures is not distinctive."""
    out = set()
    for t in _TOKEN.findall(text.replace("\u2212", "-")):
        digits = t.replace(".", "").lstrip("0")
        if len(digits) >= 3:
            out.add((float(t), len(t.split(".")[1]) if "." in t else 0))
    return out


def _number_hits(texts: dict, keys: dict) -> set:
    """(label, page) where a page prints a key's value to the figures it prints."""
    hits = set()
    for page, text in texts.items():
        for x, dec in _tokens(text):
            for label, v in keys.items():
                if abs(x - abs(v)) <= 0.5 * 10.0 ** -dec * (1 + 1e-9):
                    hits.add((label, page))
    return hits


def test_the_number_search_finds_a_printed_key():
    keys = {"pr-x": 0.12089550958705388, "pr-y": 226.4}
    assert _number_hits({"a": "λ = 0.121 in the unit"}, keys) == {("pr-x", "a")}
    assert _number_hits({"a": "λ = 0.1209"}, keys) == {("pr-x", "a")}
    assert _number_hits({"a": "λ = 0.12, 226 s"}, keys) == {("pr-y", "a")}     # 0.12: two figures
    assert _number_hits({"a": "0.122 and 227 s and x0.121"}, keys) == set()


def _student_texts() -> dict:
    texts = {page: text for page, (_, text) in _page_texts(STUDENT).items()}
    for path in (STUDENT / course_ext.STUDENT_NOTEBOOKS).glob("*.ipynb"):
        nb = json.loads(path.read_text(encoding="utf-8"))
        texts[f"{course_ext.STUDENT_NOTEBOOKS}/{path.name}"] = "\n".join(
            "".join(c["source"]) for c in nb["cells"])
    if STUDENT_PDF.is_file():
        # without its page numbers (footers, the contents): an integer up to the page
        # count is a page's number there, not a value; the HTML pages hold the same text
        pages = _pdf_layout(STUDENT_PDF).count("\f") + 1
        texts["book.pdf"] = re.sub(r"(?<![\w.])\d{1,4}(?![\w.])",
                                   lambda m: "" if int(m.group()) <= pages else m.group(), _pdf_text(STUDENT_PDF))
    return texts


@needs_student
def test_no_answer_key_is_printed_in_the_student_edition():
    """Every numeric answer key, searched in every student page, the stripped
    notebooks and the student PDF (when built): a problem whose answer the book
    prints elsewhere has its own data (problems.DATA)."""
    hits = _number_hits(_student_texts(), _numeric_keys())
    # the PDF holds the same pages: a coincidence of a page is one of the PDF's too
    allowed = set(COINCIDENCES) | {(label, "book.pdf") for label, _ in COINCIDENCES}
    assert not hits - allowed, sorted(hits - allowed)
    assert not set(COINCIDENCES) - hits, f"no longer printed: {sorted(set(COINCIDENCES) - hits)}"


@pytest.mark.skipif(not (READER / "index.html").is_file(), reason="run `make book` first")
def test_the_number_search_finds_the_keys_in_the_readers_solutions():
    """The same search on the reader's book (its solutions print the answers)
    finds most keys: the search can fail."""
    keys = _numeric_keys()
    found = {label for label, _ in _number_hits({p: t for p, (_, t) in _page_texts(READER).items()}, keys)}
    assert len(found) >= 0.8 * len(keys), sorted(set(keys) - found)


def _math_shown(html_text: str, lhs: str, rhs: str) -> bool:
    import html as H
    return H.escape(f"{lhs} = {rhs}", quote=False)[:60] in html_text


@needs_student
def test_the_student_pages_leave_out_the_key_results_that_answer_a_problem():
    """A key result that answers a problem (course.yml ``answers``) is on the
    reader's course page and chapter guide, and on neither in the student edition."""
    from derivations.book import course as CO
    c = CO.load()
    checked = 0
    def guide(root, page):
        # the course page whole; of a chapter, its guide box (the chapter's own text
        # may derive what a later chapter's problem asks, as the primer does T_S)
        raw = (root / page).read_text(encoding="utf-8")
        if page == "book/course.html":
            return raw
        return "".join(str(b) for b in BeautifulSoup(raw, "html.parser").select(".course-guide"))

    for ch in c.chapters.values():
        for name in ch.answers:
            for page in ("book/course.html", f"{ch.docname}.html"):
                reader, student = guide(READER, page), guide(STUDENT, page)
                for lhs, rhs in CO.result(name):
                    assert _math_shown(reader, lhs, rhs), (page, name)
                    assert not _math_shown(student, lhs, rhs), (page, name)
                    checked += 1
    assert checked
