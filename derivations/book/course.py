"""The course taught from the book: the plan of ``book/course.yml``, its key
results from the derivation, and their rendering for pages and slides.

``book/course.yml`` holds the text a lecturer writes (weeks, sessions,
objectives, prerequisites, instructor notes) and no number or formula: a key
result names a function of :data:`RESULTS`, which computes the equation from
the derivation (or, for a vector statement, typed once and *checked* by the
derivation before it is shown). Three readers:

* the syllabus page (``book/course.md``, the ``course-syllabus`` directive of
  :mod:`derivations.book.course_ext`);
* the guide box at the top of every chapter of the plan (same extension);
* the slides of every chapter of the plan (:func:`slides_html`, written by
  :func:`derivations.book.course_ext.write_slides` into every HTML build): its
  objectives, key results, the figures of its built page with their captions
  (:func:`page_figures`), its problems and the instructor's misconceptions.

:func:`load` validates the file (every chapter in the table of contents,
every result known, the week and session structure) and raises
:class:`CourseError` with one line naming the place otherwise.
"""
from __future__ import annotations

import html
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

import sympy as sp
import yaml

from ..theory import symbols as S
from .display import latex, rows_with_cr, textbook

ROOT = Path(__file__).resolve().parents[2]
COURSE_FILE = ROOT / "book" / "course.yml"
TOC_FILE = ROOT / "_toc.yml"

__all__ = ["CourseError", "Chapter", "Course", "RESULTS", "load", "result", "chapter_titles",
           "slides_html", "Figure", "page_figures", "slide_chapters", "slide_name"]


class CourseError(ValueError):
    """book/course.yml does not describe a course the book can show."""


# --------------------------------------------------------------------------
# key results, from the derivation
# --------------------------------------------------------------------------

class Equation(tuple):
    """One equation of a key result, ``(lhs LaTeX, rhs LaTeX)``, keeping the
    right-hand side's SymPy expression (``expr``) for the check that a key result
    does not answer a problem before the attempt (tests/test_course.py)."""

    expr = None


def _pairs(*pairs):
    out = []
    for lhs, rhs in pairs:
        eq = Equation((latex(lhs), latex(rhs)))
        eq.expr = rhs
        out.append(eq)
    return out


def _schuler_period():
    from ..theory import channel
    return _pairs(("T_S", channel.schuler_period()))


def _bias_response():
    from ..theory import channel
    return _pairs((r"\delta p_{\delta a}(t)", textbook(channel.solve_channel(0, 0, S.da, 0)["dr"])))


def _drift_response():
    from ..theory import channel
    return _pairs((r"\delta p_{\delta\omega}(t)", textbook(channel.solve_channel(0, 0, 0, S.dw)["dr"])))


def _gyro_line_x():
    from ..theory import sensor_models
    return _pairs((r"\delta\omega_X", sensor_models.error_lines("gyro")["X"]))


def _level_flight_misalignment():
    from ..theory import sensor_models
    lf = sensor_models.level_flight("accel")
    only = {s: 0 for s in [*S.accel_bias.values(), *S.accel_scale.values()]}
    return _pairs((r"|\delta a|", sp.simplify(sp.sqrt(sum(lf[i].subs(only) ** 2 for i in ("X", "Z"))))))


def _channel_model():
    from ..theory import channel
    dv_rate, alpha_rate = channel.kinematic_model()
    return _pairs((sp.Derivative(S.dv(S.t), S.t), dv_rate), (sp.Derivative(S.alpha(S.t), S.t), alpha_rate))


def _characteristic_polynomial():
    from ..theory import channel
    poly, roots = channel.characteristic_roots()
    return _pairs((r"\det(\lambda I - A)", poly), (r"\lambda", roots))


def _position_error():
    from ..theory import channel
    return _pairs((S.dr(S.t), textbook(channel.solve_channel()["dr"])))


def _velocity_step():
    from ..theory import channel
    return _pairs((r"\delta p(t)", textbook(channel.velocity_step_response())))


def _levelling_errors():
    from ..theory import turn
    th, ga = turn.levelling_errors()
    return _pairs((S.dtheta0, th), (S.dgamma0, ga))


def _heading_residual():
    from ..theory import turn
    vec, mag2 = turn.residual_after_heading_change()
    only_x = {s: 0 for s in [*S.accel_bias.values(), *S.accel_scale.values(), *S.accel_mis.values()]
              if s != S.accel_bias["X"]}
    return _pairs((r"|\delta f_h|^2_{\Delta a_X}", sp.factor(sp.trigsimp(mag2.subs(only_x)))))


def _eq8():
    from ..theory import turn
    vec, mag, _ = turn.eq8_after_turn()
    return _pairs((r"|\delta p|(t)", mag))


def _alpha_max():
    from ..theory import bounds
    return _pairs((r"a_{\max}", bounds.rows()["accel.misalignment"].bound["worst"]))


def _tilt_step_peak():
    from ..theory import bounds, channel
    dalpha, step = channel.tilt_step_response()
    t_star = bounds.rows()["accel.misalignment"].peak_time["worst"]
    return _pairs((r"t^*", t_star), (r"\delta p(t^*)", sp.simplify(step.subs(S.t, t_star))))


def _coning():
    from ..theory import coning_sculling as CS
    k, exact, _ = CS.coning()
    return [(r"\phi_k - \Delta\theta_k", rf"{latex(k)}\,\Delta\theta_{{k-1}} \times \Delta\theta_k")]


def _sculling():
    from ..theory import coning_sculling as CS
    (k1, k2), _ = CS.sculling()
    r, _ = CS.rotation_compensation()
    return [(r"\Delta v'_k - \Delta v_k",
             rf"{latex(r)}\,\Delta\theta_k \times \Delta v_k + {latex(k1)}\left(\Delta\theta_{{k-1}}"
             rf" \times \Delta v_k + \Delta v_{{k-1}} \times \Delta\theta_k\right)")]


def _psi_rate():
    from ..theory import psi_model as PM
    # the vector form, typed once, shown only when the derivation agrees
    if not PM.attitude_error_rate_is_psi_form() or not PM.velocity_error_rate_is_psi_form():
        raise CourseError("the derived ψ-angle rates are not the vector forms the course shows")
    return [(r"\dot{\boldsymbol\psi}", r"-\boldsymbol\omega_{in} \times \boldsymbol\psi - C\,\delta\boldsymbol\omega"),
            (r"\dot{\delta\mathbf v}", r"\mathbf f_n \times \boldsymbol\psi + C\,\delta\mathbf f"
             r" - (2\boldsymbol\omega_{ie} + \boldsymbol\omega_{en}) \times \delta\mathbf v - \frac{g}{R}\,\delta\mathbf p_h")]


def _north_tilt():
    from ..theory import psi_model as PM
    red = PM.one_channel_reduction()
    alpha, ok = red["north"]
    if not ok:
        raise CourseError("the ψ-angle model does not reduce to eqs. (3)-(4)")
    return _pairs((S.alpha(S.t), alpha))


def foucault_frequencies() -> list:
    """|Im λ| of the Earth-rate-split Schuler roots: the two frequencies, each
    written so that it reads positive (√(ν² + Ω_U²) ± Ω_U), slower first."""
    from ..theory import psi_model as PM
    poly, roots, W = PM.foucault_roots()
    probe = {S.R: 6.4e6, S.g: 9.8, W: 5e-5}
    out = set()
    for r in roots:
        f = sp.simplify(sp.im(r))
        out.add(sp.simplify(-f) if float(f.subs(probe)) < 0 else f)
    return sorted(out, key=lambda f: float(f.subs(probe)))


def _foucault():
    # in the book's ν = √(g/R): √(ν² + Ω_U²) ∓ Ω_U
    shown = [sp.simplify(f.subs(S.g, S.nu ** 2 * S.R)) for f in foucault_frequencies()]
    return [(r"|\mathrm{Im}\,\lambda|", ",\\quad ".join(latex(f) for f in shown))]


def _drift_bound():
    from ..theory import bounds
    return _pairs((r"\Delta\omega_{\max}", textbook(bounds.rows()["gyro.drift"].bound["worst"])))


def _impulse_responses():
    from ..theory import random_errors as RE
    nu = {sp.sqrt(S.g) * S.t / sp.sqrt(S.R): S.nu * S.t}
    return _pairs((r"h_{\omega}(t)", textbook(RE.impulse_response("gyro"))),
                  (r"h_{a}(t)", textbook(RE.impulse_response("accel"))))


def _rayleigh_k():
    from ..theory import random_errors as RE
    cdf, k = RE.rayleigh()
    return _pairs((r"k(p)", k))


def _heading_forcing():
    from ..theory import error_state as ES
    north, east = ES.heading_forcing()
    return _pairs((r"\partial\dot{\delta v}_{N} / \partial\psi_U", north),
                  (r"\partial\dot{\delta v}_{E} / \partial\psi_U", east))


def _kf_transition():
    from ..theory import kalman_channel as TK
    Phi, _ = TK.discrete_model()
    return _matrix_rows(_pairs((r"\Phi(h) = e^{F h}", TK.in_nu(Phi))))


def _matrix_rows(pairs):
    return [(l, rows_with_cr(r)) for l, r in pairs]


def _kf_process_noise():
    from ..theory import kalman_channel as TK
    return _matrix_rows(_pairs((r"Q(h) \approx G Q_c G^{T} h", TK.first_order_Q())))


#: key result name -> function returning [(lhs LaTeX, rhs LaTeX), ...]
RESULTS = {
    "schuler_period": _schuler_period, "bias_response": _bias_response,
    "drift_response": _drift_response, "gyro_line_x": _gyro_line_x,
    "level_flight_misalignment": _level_flight_misalignment, "channel_model": _channel_model,
    "characteristic_polynomial": _characteristic_polynomial, "position_error": _position_error,
    "velocity_step": _velocity_step, "levelling_errors": _levelling_errors,
    "heading_residual": _heading_residual, "eq8": _eq8, "alpha_max": _alpha_max,
    "tilt_step_peak": _tilt_step_peak, "coning": _coning, "sculling": _sculling,
    "psi_rate": _psi_rate, "north_tilt": _north_tilt, "foucault": _foucault,
    "drift_bound": _drift_bound, "impulse_responses": _impulse_responses,
    "rayleigh_k": _rayleigh_k, "heading_forcing": _heading_forcing,
    "kf_transition": _kf_transition, "kf_process_noise": _kf_process_noise,
}


@lru_cache(maxsize=None)
def result(name: str) -> tuple:
    """The equations of one key result, as ((lhs, rhs) LaTeX pairs)."""
    if name not in RESULTS:
        raise CourseError(f"course.yml: unknown result {name!r}; known: {', '.join(sorted(RESULTS))}")
    return tuple(RESULTS[name]())


# --------------------------------------------------------------------------
# the plan
# --------------------------------------------------------------------------

@dataclass(frozen=True)
class Chapter:
    docname: str
    objectives: tuple
    chapters_before: tuple
    skills: tuple
    results: tuple                      # ((text, result name), ...)
    timing: str
    misconceptions: tuple
    demonstrate: tuple
    week: int = 0
    session: int = 0                    # 1-based, over the whole module
    #: result name -> the problems it answers (course.yml's ``answers``): the student
    #: edition leaves such a result out (its problem comes first)
    answers: dict = field(default_factory=dict)

    def shown_results(self, edition: str = "reader") -> tuple:
        """The key results an edition shows: the student's leaves out those that
        answer a problem."""
        return tuple(r for r in self.results if edition != "student" or not self.answers.get(r[1]))


@dataclass(frozen=True)
class Course:
    module: dict
    weeks: tuple                        # ({title, goal, sessions: ({title, chapters}, ...)}, ...)
    chapters: dict = field(default_factory=dict)     # docname -> Chapter

    def chapter(self, docname: str) -> Chapter | None:
        return self.chapters.get(docname)


def toc_docnames(path: Path = TOC_FILE) -> list:
    """Every docname of the table of contents, in order."""
    toc = yaml.safe_load(path.read_text(encoding="utf-8"))
    out = [toc["root"]]
    for part in toc.get("parts", []):
        out += [c["file"] for c in part.get("chapters", [])]
    return out


def _strings(value, where) -> tuple:
    if value is None:
        return ()
    if not isinstance(value, list) or not all(isinstance(v, str) and v.strip() for v in value):
        raise CourseError(f"course.yml: {where} must be a list of texts")
    return tuple(value)


def _no_numbers(text: str, where: str) -> None:
    import re
    # structure (week, session, eq. (3), a paper's table number) is allowed;
    # a measured or computed value is not
    stripped = re.sub(r"\b(?:eqs?\.|Tables?|chapters?|weeks?|sessions?|sections?)\s*"
                      r"(?:\(?\d+\)?(?:\s*(?:-|–|,|and)\s*)?)+", "", text)
    stripped = re.sub(r"\b\d+\s*%|\b\d+\s*min\b|\b\d+°|\b[23]-D\b|2×2|√\d|\bR95\b|\b1σ|\b[A-Za-z][A-Za-z_]*\d\w*|\bδr\b", "", stripped)
    if re.search(r"\d", stripped):
        raise CourseError(f"course.yml: {where} holds a number ({text!r}); a number changes with "
                          "parameters.yml, so it belongs in the chapter, glued")


@lru_cache(maxsize=None)
def load(path: Path = COURSE_FILE, toc: Path = TOC_FILE) -> Course:
    """Read and check book/course.yml."""
    data = yaml.safe_load(Path(path).read_text(encoding="utf-8"))
    known = set(toc_docnames(toc))
    weeks = []
    placed = {}
    session_no = 0
    for w, week in enumerate(data.get("weeks") or [], 1):
        sessions = []
        for s in week.get("sessions") or []:
            session_no += 1
            chapters = tuple(s.get("chapters") or ())
            for doc in chapters:
                if doc not in known:
                    raise CourseError(f"course.yml: week {w}: {doc!r} is not in _toc.yml")
                placed.setdefault(doc, (w, session_no))
            sessions.append({"title": s["title"], "chapters": chapters, "number": session_no})
        weeks.append({"title": week["title"], "goal": week.get("goal", ""), "sessions": tuple(sessions)})
    if len(weeks) != 4:
        raise CourseError(f"course.yml: the module has {len(weeks)} weeks, not four")
    chapters = {}
    for doc, body in (data.get("chapters") or {}).items():
        if doc not in known:
            raise CourseError(f"course.yml: chapters: {doc!r} is not in _toc.yml")
        if doc not in placed:
            raise CourseError(f"course.yml: chapter {doc!r} is in no session")
        pre = body.get("prerequisites") or {}
        before = _strings(pre.get("chapters"), f"{doc}: prerequisites.chapters")
        for b in before:
            if b not in known:
                raise CourseError(f"course.yml: {doc}: prerequisite {b!r} is not in _toc.yml")
            if placed.get(b, (99, 99))[1] > placed[doc][1]:
                raise CourseError(f"course.yml: {doc}: prerequisite {b!r} comes later in the plan")
        from . import problems
        results, answers = [], {}
        for r in body.get("results") or []:
            if r.get("result") not in RESULTS:
                raise CourseError(f"course.yml: {doc}: unknown result {r.get('result')!r}")
            results.append((r["text"], r["result"]))
            labels = _strings(r.get("answers"), f"{doc}: {r['result']}: answers")
            for label in labels:
                if label not in problems.PROBLEMS:
                    raise CourseError(f"course.yml: {doc}: {r['result']}: answers {label!r}, "
                                      "which is not a problem of the book")
            if labels:
                answers[r["result"]] = labels
        ins = body.get("instructor") or {}
        ch = Chapter(doc, _strings(body.get("objectives"), f"{doc}: objectives"), before,
                     _strings(pre.get("skills"), f"{doc}: prerequisites.skills"), tuple(results),
                     str(ins.get("timing", "")), _strings(ins.get("misconceptions"), f"{doc}: misconceptions"),
                     _strings(ins.get("demonstrate"), f"{doc}: demonstrate"), *placed[doc],
                     answers=answers)
        for where, texts in (("objectives", ch.objectives), ("skills", ch.skills),
                             ("misconceptions", ch.misconceptions), ("demonstrate", ch.demonstrate)):
            for text in texts:
                _no_numbers(text, f"{doc}: {where}")
        if not ch.objectives:
            raise CourseError(f"course.yml: {doc}: no objectives")
        chapters[doc] = ch
    missing = [doc for doc in placed if doc not in chapters]
    if missing:
        raise CourseError(f"course.yml: no objectives for {', '.join(missing)}")
    return Course(data.get("module") or {}, tuple(weeks), chapters)


def chapter_titles(srcdir: Path = ROOT) -> dict:
    """docname -> the page's first heading (from the notebook or the Markdown file)."""
    import json
    out = {}
    for doc in toc_docnames():
        for suffix in (".ipynb", ".md"):
            path = srcdir / f"{doc}{suffix}"
            if not path.exists():
                continue
            if suffix == ".ipynb":
                cells = json.loads(path.read_text(encoding="utf-8"))["cells"]
                text = "".join(cells[0]["source"]) if cells else ""
            else:
                text = path.read_text(encoding="utf-8")
            for line in text.splitlines():
                if line.startswith("# "):
                    out[doc] = line[2:].strip()
                    break
    return out


# --------------------------------------------------------------------------
# slides (reveal.js, bundled under _vendor/revealjs)
# --------------------------------------------------------------------------

SLIDE_PAGE = """<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>{title}</title>
<meta name="viewport" content="width=device-width, initial-scale=1.0">
<link rel="stylesheet" href="{static}revealjs/dist/reset.css">
<link rel="stylesheet" href="{static}revealjs/dist/reveal.css">
<link rel="stylesheet" href="{static}revealjs/dist/theme/white.css">
<style>
.reveal h1 {{ font-size: 1.6em; }} .reveal h2 {{ font-size: 1.2em; }}
.reveal .eq {{ font-size: 0.8em; }} .reveal ul {{ font-size: 0.75em; }}
.reveal .note {{ font-size: 0.55em; color: #555; }}
.reveal img.figure {{ max-height: 62vh; max-width: 92%; margin: 0 auto; border: 0; box-shadow: none; }}
.reveal .caption {{ font-size: 0.45em; text-align: left; max-width: 90%; margin: 0.4em auto 0; }}
</style>
<script>
window.MathJax = {{tex: {{inlineMath: [["\\\\(", "\\\\)"]], displayMath: [["\\\\[", "\\\\]"]]}},
                  loader: {{load: []}}, startup: {{typeset: false}},
                  options: {{menuOptions: {{settings: {{assistiveMml: false}}}}}}}};
</script>
<script src="{static}mathjax/tex-chtml.js"></script>
</head>
<body>
<div class="reveal"><div class="slides">
{slides}
</div></div>
<script src="{static}revealjs/dist/reveal.js"></script>
<script src="{static}revealjs/plugin/notes/notes.js"></script>
<script>
// typeset once reveal.js has laid the slides out (MathJax's own start-up
// typesetting is off: the two rearranging the same nodes raced)
Reveal.initialize({{hash: true, plugins: [RevealNotes]}}).then(function () {{
  return MathJax.startup.promise;
}}).then(function () {{
  return MathJax.typesetPromise();
}});
</script>
</body>
</html>
"""


@dataclass(frozen=True)
class Figure:
    """One figure of a built chapter page, as its slide shows it: ``src`` the
    image's path from the slides' folder, ``alt`` its alternative text, and
    ``caption`` the caption's HTML as the page renders it (its number, its
    text and math; links reduced to their text)."""
    src: str
    alt: str
    caption: str


def page_figures(page_html: str, page_dir: Path, slides_dir: Path) -> tuple:
    """The figures of a built page (``page_html``, the HTML of the page in
    ``page_dir``), in their order, with each image's path rewritten from
    ``slides_dir``. A figure is a ``<figure>`` with an ``<img>``; its caption is
    its ``<figcaption>``."""
    import os

    from bs4 import BeautifulSoup

    from .sphinx_ext import placeholder_alt
    soup = BeautifulSoup(page_html, "html.parser")
    out = []
    for fig in soup.find_all("figure"):
        img = fig.find("img")
        if img is None or not img.get("src"):
            continue
        cap = fig.find("figcaption")
        if cap is not None:
            for a in cap.find_all("a", class_="headerlink"):
                a.decompose()
            for a in cap.find_all("a"):
                a.unwrap()
            inner = cap.find("p") or cap
            caption = "".join(str(c) for c in inner.contents).strip()
            text = " ".join(inner.get_text().split())
        else:
            caption = text = ""
        target = os.path.normpath(os.path.join(page_dir, img["src"]))
        src = Path(os.path.relpath(target, slides_dir)).as_posix()
        alt = (img.get("alt") or "").strip()
        if placeholder_alt(alt, img["src"]):
            alt = text                  # a page built without FigureAltText: the caption says more
        out.append(Figure(src, alt, caption))
    return tuple(out)


def slide_chapters(course: Course | None = None) -> tuple:
    """Every chapter of the plan, in the order of its sessions: each gets slides."""
    course = course or load()
    seen = []
    for week in course.weeks:
        for s in week["sessions"]:
            seen += [d for d in s["chapters"] if d not in seen and course.chapter(d) is not None]
    return tuple(seen)


def slide_name(docname: str) -> str:
    """The slides' file name (no suffix) of a chapter."""
    return docname.split("/", 1)[1]


def _equation_html(lhs: str, rhs: str) -> str:
    return f'<div class="eq">\\[{html.escape(lhs)} = {html.escape(rhs)}\\]</div>'


def slides_html(docname: str, course: Course | None = None, static: str = "../_static/",
                page: str | None = None, edition: str = "reader", figures: tuple = ()) -> str:
    """The reveal.js slides of one chapter: its title, objectives, each key
    result derived (one slide each; the student edition's without the results
    that answer a problem), each figure of ``figures`` (:class:`Figure`, from the
    chapter's built page: one slide each, with its caption), its problems (title
    and level, no answer) and the instructor's misconceptions, with the timing
    as speaker notes. ``static`` is the path to the book's ``_static/`` from the
    slide."""
    course = course or load()
    ch = course.chapter(docname)
    if ch is None:
        raise CourseError(f"no course entry for {docname!r}")
    title = chapter_titles().get(docname, docname)
    page = page or f"../{docname}.html"
    parts = [f'<section><h1>{html.escape(title)}</h1>'
             f'<p class="note">Week {ch.week}, session {ch.session}. '
             f'<a href="{html.escape(page)}">The chapter</a></p>'
             f'<aside class="notes">{html.escape(ch.timing)}</aside></section>',
             "<section><h2>Objectives</h2><ul>"
             + "".join(f"<li>{html.escape(o)}</li>" for o in ch.objectives) + "</ul></section>"]
    for text, name in ch.shown_results(edition):
        eqs = "".join(_equation_html(l, r) for l, r in result(name))
        parts.append(f"<section><h2>{html.escape(text[:1].upper() + text[1:])}</h2>{eqs}</section>")
    for f in figures:
        parts.append(f'<section><img class="figure" src="{html.escape(f.src)}" alt="{html.escape(f.alt)}">'
                     f'<div class="caption">{f.caption}</div></section>')
    from . import problems
    mine = problems.by_chapter().get(docname, [])
    if mine:
        parts.append("<section><h2>Problems</h2><ul>"
                     + "".join(f"<li>{problems.LEVELS[q.level]} {html.escape(q.title[:1].upper() + q.title[1:])}"
                               f" <span class=\"note\">({html.escape(q.kind)})</span></li>" for q in mine)
                     + "</ul></section>")
    if ch.misconceptions:
        parts.append("<section><h2>Watch out</h2><ul>"
                     + "".join(f"<li>{html.escape(m)}</li>" for m in ch.misconceptions)
                     + "</ul></section>")
    return SLIDE_PAGE.format(title=html.escape(title), static=static, slides="\n".join(parts))


def warm() -> None:
    """Compute every key result of :data:`RESULTS` once, in this process: the
    derivations under them (the ψ-angle rates, the discrete Kalman model, the
    Rayleigh factor) go to the derivation cache (:mod:`derivations.common.cache`),
    where the book's Sphinx process reads them. ``make book`` runs this before the
    build (``python -m derivations.book.course --warm``): in two fresh-clone
    builds the Sphinx process spent minutes in SymPy's factorisation (Wang's
    algorithm) inside :func:`derivations.theory.kalman_channel.discrete_model`, which takes
    4-5 s in a process of its own (not understood; see the closing note of that
    stop)."""
    for name in RESULTS:
        result(name)


def main(argv=None) -> int:
    import sys
    argv = sys.argv[1:] if argv is None else argv
    if argv != ["--warm"]:
        print("usage: python -m derivations.book.course --warm", file=sys.stderr)
        return 2
    warm()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
