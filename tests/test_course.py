"""The course plan: four weeks, every chapter placed, key results from the derivation,
and a plan that refuses what it cannot show."""
from pathlib import Path

import pytest
import yaml

from derivations.book import course

ROOT = Path(__file__).resolve().parent.parent


def test_the_plan_has_four_weeks_and_places_every_chapter_once_in_order():
    c = course.load()
    assert len(c.weeks) == 4
    sessions = [s for w in c.weeks for s in w["sessions"]]
    assert [s["number"] for s in sessions] == list(range(1, len(sessions) + 1))
    placed = [d for s in sessions for d in s["chapters"]]
    assert len(placed) == len(set(placed))
    # the plan follows the book's order within each of its parts (the course walks the
    # paper's order across the parts: the specification, the analysis, the lessons)
    import yaml as _yaml
    parts = _yaml.safe_load(course.TOC_FILE.read_text(encoding="utf-8"))["parts"]
    assert set(placed) <= set(course.toc_docnames())
    for part in parts:
        docs = [ch["file"] for ch in part["chapters"]]
        assert [d for d in docs if d in placed] == [d for d in placed if d in docs], \
            f"the plan follows the order of the part {part['caption']!r}"
    for ch in c.chapters.values():
        assert ch.objectives and ch.timing and ch.misconceptions


@pytest.mark.parametrize("name", sorted(course.RESULTS))
def test_every_key_result_comes_from_the_derivation(name):
    eqs = course.result(name)
    assert eqs and all(l and r for l, r in eqs)
    assert "Traceback" not in str(eqs)


def _broken(tmp_path, mutate):
    data = yaml.safe_load(course.COURSE_FILE.read_text(encoding="utf-8"))
    mutate(data)
    path = tmp_path / "course.yml"
    path.write_text(yaml.safe_dump(data, allow_unicode=True), encoding="utf-8")
    course.load.cache_clear()
    try:
        with pytest.raises(course.CourseError) as err:
            course.load(path)
    finally:
        course.load.cache_clear()
    return str(err.value)


def test_a_typed_number_is_refused(tmp_path):
    def m(d):
        d["chapters"]["notebooks/03_solution"]["objectives"].append("show that the period is 84.4 min")
    assert "holds a number" in _broken(tmp_path, m)


def test_an_unknown_result_or_chapter_is_refused(tmp_path):
    assert "unknown result" in _broken(tmp_path, lambda d: d["chapters"]["notebooks/03_solution"]["results"]
                                       .append({"text": "x", "result": "no_such"}))
    assert "not in _toc.yml" in _broken(tmp_path, lambda d: d["weeks"][0]["sessions"][0]["chapters"]
                                        .append("notebooks/nowhere"))


def test_a_prerequisite_after_its_chapter_is_refused(tmp_path):
    def m(d):
        d["chapters"]["notebooks/02_channel_model"]["prerequisites"]["chapters"] = ["notebooks/09_budget"]
    assert "comes later" in _broken(tmp_path, m)


def test_three_weeks_are_not_a_four_week_module(tmp_path):
    assert "not four" in _broken(tmp_path, lambda d: d["weeks"].pop())


def test_slides_show_every_key_result():
    html = course.slides_html("notebooks/03_solution")
    assert "revealjs/dist/reveal.js" in html and "mathjax/tex-chtml.js" in html
    for name in ("position_error", "velocity_step"):
        for lhs, rhs in course.result(name):
            assert rhs.replace("&", "&amp;").replace("<", "&lt;")[:40] in html
    assert "http" not in html.replace("http-equiv", "")


def test_a_built_figure_becomes_a_slide_with_its_caption_and_an_alt_text():
    page = ('<figure class="align-default" id="fig-tilt"><img alt="../_images/a1.png" '
            'src="../_images/a1.png" /><figcaption><p><span class="caption-number">Fig. 3 </span>'
            '<span class="caption-text">Response to a tilt; see <a href="#eq-7">eq. (7)</a>.</span>'
            '<a class="headerlink" href="#fig-tilt" title="Link to this image">#</a></p>'
            '</figcaption></figure><figure><p>no image</p></figure>')
    built = Path("/b/html")
    (f,) = course.page_figures(page, built / "notebooks", built / "slides")
    assert f.src == "../_images/a1.png"
    assert f.alt == "Fig. 3 Response to a tilt; see eq. (7)."
    assert "<a" not in f.caption and "Fig. 3" in f.caption and "eq. (7)" in f.caption
    (g,) = course.page_figures(page, built / "book" / "deep", built / "slides")
    assert g.src == "../book/_images/a1.png"
    html = course.slides_html("notebooks/03_solution", figures=(f,))
    assert '<img class="figure" src="../_images/a1.png" alt="Fig. 3 Response to a tilt; see eq. (7)."' in html
    from derivations.book import problems
    for q in problems.by_chapter()["notebooks/03_solution"]:
        assert q.title[1:] in html


def test_every_session_of_the_plan_has_slides():
    c = course.load()
    docs = course.slide_chapters(c)
    assert len(set(map(course.slide_name, docs))) == len(docs)
    for w in c.weeks:
        for s in w["sessions"]:
            assert [d for d in s["chapters"] if d in docs], s["title"]


def test_the_earth_rate_split_frequencies_are_positive():
    # |Im λ| of the Schuler roots split by Ω_U: both must read positive, at every
    # latitude (issue 39: the course page showed Ω_U − √(Ω_U² + ν²), negative)
    import math

    from derivations.specification import params
    from derivations.theory import symbols as S
    p = params.load()
    freqs = course.foucault_frequencies()
    assert len(freqs) == 2
    (W,) = {s for f in freqs for s in f.free_symbols} - {S.R, S.g}
    nu = math.sqrt(p.gravity / p.radius)
    for lat in (0.0, 30.0, 60.0, 89.0):
        w = 7.292115e-5 * math.sin(math.radians(lat))
        got = sorted(float(f.subs({S.R: p.radius, S.g: p.gravity, W: w})) for f in freqs)
        want = sorted((math.sqrt(nu ** 2 + w ** 2) - w, math.sqrt(nu ** 2 + w ** 2) + w))
        assert all(x > 0 for x in got) and all(math.isclose(a, b, rel_tol=1e-12) for a, b in zip(got, want))
    (lhs, rhs), = course.result("foucault")
    assert not rhs.lstrip().startswith(r"{\Omega_U} -")


def test_the_course_page_has_the_project_brief_the_rubric_readings_and_the_level_rule():
    import re
    page = (ROOT / "book" / "course.md").read_text(encoding="utf-8")
    assert "## The project" in page and "**Deliverables.**" in page
    rubric = page.split("**Marking rubric**", 1)[1].split("\n\n", 2)[1]
    weights = [int(w) for w in re.findall(r"\|\s*(\d+) %\s*\|", rubric)]
    assert len(weights) >= 4 and sum(weights) == 100, weights
    readings = page.split("## Readings outside the book", 1)[1].split("\n## ", 1)[0]
    for week in range(1, len(course.load().weeks) + 1):
        item = readings.split(f"**Week {week}.**", 1)[1].split("\n- ", 1)[0]
        assert "Titterton & Weston" in item and "Groves" in item, week
    levels = page.split("## Difficulty levels", 1)[1].split("\n## ", 1)[0]
    assert all(star in levels for star in ("**★**", "**★★**", "**★★★**"))


def test_the_kalman_lesson_asks_for_a_prediction_before_each_result():
    import nbformat
    cells = nbformat.read(ROOT / "notebooks" / "09c_kalman_lesson.ipynb", as_version=4).cells
    md = [c.source for c in cells if c.cell_type == "markdown"]
    for result in ("## What the fixes can see", "```{glue:figure} fig_kf_run"):
        i = next(k for k, s in enumerate(md) if s.startswith(result))
        assert md[i - 1].startswith("```{admonition} Predict first"), result


# --- no key result answers a problem before the attempt (issue 39) ------------------

def _by_name(e):
    import sympy as sp
    from derivations.theory import symbols as S
    e = sp.sympify(e)
    e = e.doit().subs(S.nu, sp.sqrt(S.g / S.R))          # the book's ν = √(g/R)
    return e.xreplace({s: sp.Symbol(s.name) for s in e.free_symbols})


def _equal(a, b) -> bool:
    """The same function of the same symbols (by name): equal at random points."""
    import random
    a, b = _by_name(a), _by_name(b)
    if {s.name for s in a.free_symbols} != {s.name for s in b.free_symbols}:
        return False
    rnd = random.Random(7)
    for _ in range(4):
        pt = {s: rnd.uniform(0.3, 2.0) for s in a.free_symbols}
        va, vb = complex(a.evalf(subs=pt)), complex(b.evalf(subs=pt))
        if abs(va - vb) > 1e-9 * max(1.0, abs(vb)):
            return False
    return True


def test_the_equality_tells_a_result_from_another():
    import sympy as sp
    from derivations.theory import symbols as S
    assert _equal(2 * sp.pi / S.nu, 2 * sp.pi * sp.sqrt(S.R / S.g))
    assert not _equal(2 * sp.pi / S.nu, sp.pi * sp.sqrt(S.R / S.g))
    assert not _equal(S.R * S.t, S.R * S.g)


def _answering_pairs() -> set:
    """(result, problem) where a key result's equation is a derivation problem's answer."""
    import sympy as sp
    from derivations.book import problems
    keys = {label: sp.sympify(problems.key(label).expected) for label in problems.PROBLEMS
            if isinstance(problems.key(label), problems.Formula)}
    keys = {label: e for label, e in keys.items() if isinstance(e, sp.Expr)}
    out = set()
    for name in course.RESULTS:
        for eq in course.result(name):
            expr = getattr(eq, "expr", None)
            if expr is None or not isinstance(sp.sympify(expr), sp.Expr):
                continue
            out |= {(name, label) for label, e in keys.items() if _equal(expr, e)}
    return out


def test_every_key_result_that_answers_a_problem_says_so():
    """course.yml's ``answers`` lists exactly the problems a key result answers: the
    student edition leaves those results out of its pages and slides."""
    c = course.load()
    declared = {(name, label) for ch in c.chapters.values() for name, labels in ch.answers.items()
                for label in labels}
    found = _answering_pairs()
    assert found, "the search finds none: it cannot fail"
    assert found <= declared, sorted(found - declared)
    assert declared <= found, f"declared but not equal: {sorted(declared - found)}"


def test_the_student_slides_leave_out_the_results_that_answer_a_problem():
    c = course.load()
    ch = c.chapter("notebooks/03_solution")
    assert "velocity_step" in ch.answers
    reader = course.slides_html("notebooks/03_solution")
    student = course.slides_html("notebooks/03_solution", edition="student")
    (lhs, rhs), = course.result("velocity_step")
    shown = rhs.replace("&", "&amp;").replace("<", "&lt;")[:40]
    assert shown in reader and shown not in student
    (lhs, rhs), = course.result("position_error")
    assert rhs.replace("&", "&amp;").replace("<", "&lt;")[:40] in student


def test_an_answer_that_is_no_problem_is_refused(tmp_path):
    def m(d):
        d["chapters"]["notebooks/03_solution"]["results"][0]["answers"] = ["pr-no-such"]
    assert "not a problem of the book" in _broken(tmp_path, m)
