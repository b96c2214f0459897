"""Sphinx extension: the course in the book, and its three editions.

* The ``course-syllabus`` directive (``book/course.md``) renders the plan of
  ``book/course.yml`` (:mod:`derivations.book.course`): the module, the four
  weeks and their sessions, and per chapter its objectives, prerequisites and
  key results (equations from the derivation), and the instructor's notes.
* Every chapter of the plan gets a **guide** under its title: its place in the
  plan, objectives, prerequisites and key results (inserted when the page is
  read, so no notebook carries a copy; a change of ``course.yml`` re-reads the
  chapters).
* **Editions** (config value ``book_edition``, also a Sphinx tag for
  ``{only}`` blocks):

  - ``reader`` (the default, ``make book`` and ``make pdf``): the book as a
    reader gets it, problems with their solutions folded (HTML) or in a
    chapter of their own (PDF);
  - ``student`` (``make student``): every solution removed, the instructor's
    notes left out, no page source copied into the HTML (the notebooks a
    student works in are written, stripped the same way, to
    ``_static/student/``); an answer cell is empty and shows a verdict only
    when a student runs it with an answer (:mod:`derivations.book.problems`);
  - ``instructor`` (``make instructor``): the worked solutions and the
    instructor's notes (``{only} instructor`` blocks, timing, misconceptions,
    what to demonstrate).

  Cells that compute a problem's answer key carry the tag ``remove-cell``, so
  no edition shows their source.
"""
from __future__ import annotations

import hashlib
import json
import re
from pathlib import Path

from docutils import nodes
from docutils.parsers.rst import Directive
from sphinx import addnodes
from sphinx.transforms.post_transforms import SphinxPostTransform
from sphinx.util import logging

from . import course as CO

LOG = logging.getLogger(__name__)
EDITIONS = ("reader", "student", "instructor")
EDITION_TITLE = {"reader": "", "student": "Student edition", "instructor": "Instructor edition"}
#: where the student edition writes the chapters' stripped notebooks (under the HTML output)
STUDENT_NOTEBOOKS = "_static/student"
#: where every HTML build writes the slides (reveal.js from _static/revealjs)
SLIDES = "slides"


def edition(app) -> str:
    return app.config.book_edition


# --------------------------------------------------------------------------
# nodes from the plan
# --------------------------------------------------------------------------

def _para(text: str, cls: str | None = None) -> nodes.paragraph:
    p = nodes.paragraph(text=text)
    if cls:
        p["classes"].append(cls)
    return p


def _bullets(items) -> nodes.bullet_list:
    out = nodes.bullet_list()
    for item in items:
        li = nodes.list_item()
        li += item if isinstance(item, nodes.Node) else _para(item)
        out += li
    return out


def _doc_ref(docname: str, text: str, from_doc: str) -> addnodes.pending_xref:
    target = "/" + docname
    ref = addnodes.pending_xref("", refdomain="std", reftype="doc", reftarget=target,
                                refexplicit=True, refwarn=True, refdoc=from_doc)
    ref += nodes.inline(text, text)
    return ref


def _results(ch: CO.Chapter, ed: str = "reader") -> list:
    out = []
    for text, name in ch.shown_results(ed):
        block = nodes.container(classes=["course-result"])
        block += _para(text[:1].upper() + text[1:] + ":")
        for lhs, rhs in CO.result(name):
            block += nodes.math_block(f"{lhs} = {rhs}", f"{lhs} = {rhs}", nowrap=False, number=None)
        out.append(block)
    if len(ch.shown_results(ed)) < len(ch.results):
        out.append(_para("The key results that answer one of the chapter's problems are not in "
                         "this edition: they come after the attempt (the instructor edition)."))
    return out


def _instructor(ch: CO.Chapter) -> nodes.Element:
    box = nodes.container(classes=["course-instructor"])
    box += _para("Instructor's notes", "rubric")
    items = []
    if ch.timing:
        items.append(f"Timing: {ch.timing}")
    items += [f"Misconception: {m}" for m in ch.misconceptions]
    items += [f"Demonstrate: {d}" for d in ch.demonstrate]
    box += _bullets(items)
    return box


def _chapter_body(ch: CO.Chapter, docname: str, titles: dict, with_results: bool = True,
                  ed: str = "reader") -> list:
    out = [_para("Objectives. By the end you should be able to:", "course-heading"), _bullets(ch.objectives)]
    pre = []
    for d in ch.chapters_before:
        p = nodes.paragraph()
        p += _doc_ref(d, titles.get(d, d), docname)
        pre.append(p)
    pre += [f"Skill: {s}" for s in ch.skills]
    if pre:
        out += [_para("Prerequisites:", "course-heading"), _bullets(pre)]
    if with_results and ch.results:
        out += [_para("Key results of the chapter:", "course-heading"), *_results(ch, ed)]
    return out


class CourseSyllabus(Directive):
    """The whole plan: module, weeks, sessions, chapters, instructor notes."""

    has_content = False

    def run(self):
        env = self.state.document.settings.env
        app = env.app
        docname = env.docname
        env.note_dependency(str(CO.COURSE_FILE))
        course = CO.load()
        titles = CO.chapter_titles()
        out = []
        mod = course.module
        for key, label in (("audience", "Audience"), ("format", "Format"), ("assessment", "Assessment")):
            if mod.get(key):
                p = nodes.paragraph()
                p += nodes.strong(text=f"{label}. ")
                p += nodes.Text(mod[key])
                out.append(p)
        # the plan at a glance: one table, a row per session
        table = nodes.table(classes=["course-plan"])
        group = nodes.tgroup(cols=3)
        table += group
        for w in (12, 38, 50):
            group += nodes.colspec(colwidth=w)
        head = nodes.thead()
        row = nodes.row()
        for h in ("week", "session", "chapters"):
            e = nodes.entry()
            e += _para(h)
            row += e
        head += row
        group += head
        body = nodes.tbody()
        for w, week in enumerate(course.weeks, 1):
            for s in week["sessions"]:
                row = nodes.row()
                e = nodes.entry()
                e += _para(str(w))
                row += e
                e = nodes.entry()
                e += _para(f"{s['number']}. {s['title']}")
                row += e
                e = nodes.entry()
                p = nodes.paragraph()
                for i, d in enumerate(s["chapters"]):
                    if i:
                        p += nodes.Text("; ")
                    p += _doc_ref(d, titles.get(d, d), docname)
                e += p
                row += e
                body += row
        group += body
        out.append(table)
        for w, week in enumerate(course.weeks, 1):
            sec = nodes.section(ids=[f"course-week-{w}"], names=[f"course-week-{w}"])
            sec += nodes.title(text=week["title"])
            if week["goal"]:
                sec += _para(week["goal"])
            for s in week["sessions"]:
                sub = nodes.section(ids=[f"course-session-{s['number']}"])
                sub += nodes.title(text=f"Session {s['number']}: {s['title']}")
                for d in s["chapters"]:
                    ch = course.chapter(d)
                    p = nodes.paragraph()
                    p += nodes.strong(text="Chapter: ")
                    p += _doc_ref(d, titles.get(d, d), docname)
                    sub += p
                    sub += _slides_link(d, "../")
                    sub += _chapter_body(ch, docname, titles, ed=edition(app))
                    if edition(app) != "student":
                        sub += _instructor(ch)
                sec += sub
            out.append(sec)
        return out


# --------------------------------------------------------------------------
# the guide at the top of each chapter
# --------------------------------------------------------------------------

def _slides_link(docname: str, up: str) -> nodes.Element:
    """"Slides of the chapter", in the HTML only (they are HTML themselves)."""
    only = addnodes.only(expr="html")
    p = nodes.paragraph()
    p += nodes.reference("", "Slides of the chapter", refuri=f"{up}{SLIDES}/{CO.slide_name(docname)}.html")
    only += p
    return only


def _guide(app, docname: str):
    course = CO.load()
    ch = course.chapter(docname)
    if ch is None:
        return None
    titles = CO.chapter_titles()
    box = nodes.topic(classes=["course-guide"])
    box += nodes.title(text=f"In the course: week {ch.week}, session {ch.session}")
    p = nodes.paragraph()
    p += nodes.Text("The plan of the module is on the page ")
    p += _doc_ref("book/course", titles.get("book/course", "The course"), docname)
    p += nodes.Text(".")
    box += p
    for node in _chapter_body(ch, docname, titles, ed=edition(app)):
        box += node
    box += _slides_link(docname, "../")
    only = addnodes.only(expr="edition_instructor")
    only += _instructor(ch)
    box += only
    if docname.startswith("notebooks/"):
        only = addnodes.only(expr="edition_student and html")
        p = nodes.paragraph()
        name = docname.split("/", 1)[1] + ".ipynb"
        p += nodes.Text("Work the problems in your own copy of this chapter's notebook: ")
        p += nodes.reference("", name, refuri=f"../{STUDENT_NOTEBOOKS}/{name}")
        p += nodes.Text(" (the answer cells are empty; run one with your answer for a verdict).")
        only += p
        box += only
    return box


def insert_guide(app, doctree) -> None:
    docname = app.env.docname
    try:
        box = _guide(app, docname)
    except CO.CourseError as exc:
        LOG.warning(str(exc), location=docname)
        return
    if box is None:
        return
    app.env.note_dependency(str(CO.COURSE_FILE))
    for sec in doctree.findall(nodes.section):
        titles = [i for i, c in enumerate(sec.children) if isinstance(c, nodes.title)]
        if titles:
            if docname in signed_part():
                # a page of the specification opens with what is signed: the course's
                # guide goes to its end
                sec.append(box)
            else:
                sec.insert(titles[0] + 1, box)
            return


def signed_part() -> set:
    """The pages of the book's first part, the specification to sign (_toc.yml)."""
    import yaml
    toc = yaml.safe_load(CO.TOC_FILE.read_text(encoding="utf-8"))
    parts = toc.get("parts") or []
    return {ch["file"] for ch in parts[0]["chapters"]} if parts else set()


def _course_hash() -> str:
    return hashlib.sha256(CO.COURSE_FILE.read_bytes()).hexdigest()


def outdated_by_course(app, env, added, changed, removed):
    """Re-read every chapter of the plan when course.yml changed (the guide)."""
    h = _course_hash()
    if getattr(env, "course_hash", None) == h:
        return []
    env.course_hash = h
    try:
        docs = set(CO.load().chapters) | {"book/course"}
    except CO.CourseError:
        return []
    return sorted(docs & (env.found_docs - added - changed))


# --------------------------------------------------------------------------
# editions
# --------------------------------------------------------------------------

class StudentEdition(SphinxPostTransform):
    """The student edition holds no solution (before SolutionsAtTheEnd, 900)."""

    default_priority = 800

    def run(self, **kwargs) -> None:
        if self.app.config.book_edition != "student":
            return
        from sphinx_exercise.nodes import solution_node
        for sol in list(self.document.findall(solution_node)):
            sol.parent.remove(sol)
        for node in list(self.document.findall(nodes.Element)):
            if "answer-key" in node.get("classes", ()):
                node.parent.remove(node)


def configure_edition(app, config) -> None:
    ed = config.book_edition
    if ed not in EDITIONS:
        raise ValueError(f"book_edition must be one of {', '.join(EDITIONS)}, not {ed!r}")
    app.tags.add(f"edition_{ed}")
    if ed == "reader":
        return
    label = EDITION_TITLE[ed]
    config.html_title = f"{config.html_title or config.project} — {label}"
    if ed == "student":
        config.html_copy_source = False
        opts = dict(config.html_theme_options or {})
        opts["use_download_button"] = False
        config.html_theme_options = opts
    le = dict(config.latex_elements or {})
    if "maketitle" in le:
        le["maketitle"] = le["maketitle"].replace(
            r"{\Large A living requirements specification, re-derived from the paper\par}",
            r"{\Large A living requirements specification, re-derived from the paper\par}"
            rf"\vspace{{1em}}{{\LARGE\bfseries {label}\par}}")
    config.latex_elements = le


def _glue_values(nb: dict) -> dict:
    """name -> the plain text of each value the notebook glued (its stored outputs)."""
    out = {}
    for cell in nb["cells"]:
        for o in cell.get("outputs", []) if cell["cell_type"] == "code" else []:
            name = o.get("metadata", {}).get("scrapbook", {}).get("name")
            data = o.get("data", {})
            text = data.get("application/papermill.record/text/plain")
            if name and text is not None:
                out[name] = "".join(text) if isinstance(text, list) else text
    return out


def _readable(src: str, glued: dict) -> str:
    """MyST roles a plain notebook does not render, as text: glued values, links."""
    def value(m):
        name, _, fmt = m.group(2).partition(":")
        text = glued.get(name)
        if text is None:
            return m.group(0)
        text = text.strip()
        if m.group(1) == "text" and fmt:
            try:
                return format(float(text), fmt)
            except ValueError:
                pass
        return text.strip("'\"")
    src = re.sub(r"\{glue:?([a-z]*)\}`([^`]+)`", value, src)
    src = re.sub(r"\{doc\}`([^`<]+?)\s*<[^>]+>`", r"\1", src)
    src = re.sub(r"\{doc\}`([^`]+)`", lambda m: m.group(1).rsplit("/", 1)[-1], src)
    src = re.sub(r"\{cite:[a-z]*\}`([^`]+)`", r"[\1]", src)
    return src


def _only_blocks(src: str) -> str:
    """``{only}`` blocks as the student edition's HTML resolves them: kept
    (unwrapped) when their condition holds there, dropped otherwise."""
    from sphinx.util.tags import Tags
    tags = Tags(["edition_student", "html", "format_html"])

    def resolve(m):
        return m.group(3).strip("\n") + "\n" if tags.eval_condition(m.group(2).strip()) else ""
    return re.sub(r"(`{3,})\{only\}([^\n]*)\n(.*?)\1", resolve, src, flags=re.S)


def strip_notebook(nb: dict) -> dict:
    """A chapter's notebook as a student gets it: no answer-key cell, no
    solution, no instructor block, no output; glued values and links written
    out as text (a plain notebook does not render MyST's roles)."""
    glued = _glue_values(nb)
    cells = []
    for cell in nb["cells"]:
        tags = cell.get("metadata", {}).get("tags", [])
        src = "".join(cell["source"]) if isinstance(cell["source"], list) else cell["source"]
        if "remove-cell" in tags or "answer-key" in tags:
            continue
        if cell["cell_type"] == "markdown":
            if src.lstrip().startswith("````{solution}") or src.lstrip().startswith("```{solution}"):
                continue
            src = _only_blocks(src)
            src = _readable(src, glued)
        cell = dict(cell)
        cell["source"] = src
        if cell["cell_type"] == "code":
            cell["outputs"] = []
            cell["execution_count"] = None
        cells.append(cell)
    out = dict(nb)
    out["cells"] = cells
    return out


def write_student_notebooks(app, exception) -> None:
    if exception is not None or app.config.book_edition != "student" or app.builder.format != "html":
        return
    target = Path(app.outdir) / STUDENT_NOTEBOOKS
    target.mkdir(parents=True, exist_ok=True)
    for doc in CO.load().chapters:
        src = Path(app.srcdir) / f"{doc}.ipynb"
        if src.exists():
            nb = json.loads(src.read_text(encoding="utf-8"))
            (target / src.name).write_text(json.dumps(strip_notebook(nb), indent=1, ensure_ascii=False),
                                           encoding="utf-8")


def write_slides(app, exception) -> None:
    """The slides of every chapter of the plan, into the HTML output (every
    edition), each with the figures of the chapter's page as this build wrote it
    (so an edition's slides show what its pages show)."""
    if exception is not None or app.builder.format != "html":
        return
    out = Path(app.outdir)
    target = out / SLIDES
    target.mkdir(parents=True, exist_ok=True)
    course = CO.load()
    for doc in CO.slide_chapters(course):
        page = out / f"{doc}.html"
        figures = (CO.page_figures(page.read_text(encoding="utf-8"), page.parent, target)
                   if page.is_file() else ())
        (target / f"{CO.slide_name(doc)}.html").write_text(
            CO.slides_html(doc, course, static="../_static/", page=f"../{doc}.html",
                           edition=edition(app), figures=figures),
            encoding="utf-8")


def setup(app):
    app.add_config_value("book_edition", "reader", "env")
    app.connect("config-inited", configure_edition)
    app.add_directive("course-syllabus", CourseSyllabus)
    app.connect("doctree-read", insert_guide)
    app.connect("env-get-outdated", outdated_by_course)
    app.add_post_transform(StudentEdition)
    app.connect("build-finished", write_student_notebooks)
    app.connect("build-finished", write_slides)
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True}
