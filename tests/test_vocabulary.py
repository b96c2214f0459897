"""One name per idea (issue 37): the notation page defines the single-error
bound, the allocated limit, the conservative limit and the paper's value once,
and no page calls any of them by another name.

A page is what a reader reads: a notebook's Markdown and code cells and its
stored outputs (the tables and text the cells print), the book's Markdown
pages, the course plan and the exercises' text (``derivations/book/problems.py``).
"""
import json
import re
from pathlib import Path

import pytest

from derivations.book import vocabulary as VOC

ROOT = Path(__file__).resolve().parent.parent


def _output_text(out: dict) -> str:
    parts = [out.get("text", "")]
    # a glued value is stored under application/papermill.record/<mime type>
    for kind, value in out.get("data", {}).items():
        if kind.endswith(("text/markdown", "text/plain", "text/html", "text/latex")):
            parts.append(value)
    return "".join("".join(p) if isinstance(p, list) else p for p in parts)


def pages():
    """(where, text) of every page's sources and outputs."""
    for nb in sorted((ROOT / "notebooks").glob("*.ipynb")):
        cells = json.loads(nb.read_text(encoding="utf-8"))["cells"]
        for i, c in enumerate(cells):
            yield f"{nb.name} cell {i} ({c['cell_type']})", "".join(c["source"])
            for out in c.get("outputs", []):
                yield f"{nb.name} cell {i} (output)", _output_text(out)
    for md in sorted((ROOT / "book").glob("*.md")):
        yield md.name, md.read_text(encoding="utf-8")
    yield "book/course.yml", (ROOT / "book" / "course.yml").read_text(encoding="utf-8")
    yield "derivations/book/problems.py", (ROOT / "derivations" / "book" / "problems.py").read_text(
        encoding="utf-8")


def _pattern(word: str) -> re.Pattern:
    # across a line break, any case
    return re.compile(r"\s+".join(map(re.escape, word.split())), re.I)


def test_no_page_uses_another_name():
    found = []
    for where, text in pages():
        for other, name in VOC.SYNONYMS.items():
            for m in _pattern(other).finditer(text):
                ctx = " ".join(text[max(0, m.start() - 40):m.end() + 40].split())
                found.append(f"{where}: {other!r} (say {name!r}): …{ctx}…")
    assert not found, "\n".join(found[:40])


def test_the_notation_page_defines_each_name_once():
    page = (ROOT / "book" / "notation.md").read_text(encoding="utf-8")
    flat = " ".join(page.split())
    for name, definition in VOC.TERMS.items():
        head = f"**{name[0].upper() + name[1:]}**:"
        assert flat.count(head) == 1, name
        assert " ".join(definition.split()) in flat, name
    assert flat.count("**The pass threshold**") == 1 and "(1 − m)·δr" in flat
    assert flat.count("**The statistic**") == 1


@pytest.mark.parametrize("other", sorted(VOC.SYNONYMS))
def test_the_check_finds_another_name(other):
    # the same scan on a page that uses the other name, broken across a line
    text = "The row's " + other.replace(" ", "\n", 1) + " is 1.44 °/h."
    assert _pattern(other).search(text)
    assert VOC.SYNONYMS[other] in VOC.TERMS


def test_the_statistic_is_the_rows_own_when_it_declares_one():
    assert VOC.statistic("gyro.drift", "deterministic", {}) == "maximum, each axis, either sign"
    assert VOC.statistic("gyro.arw", "random", None).startswith("one sigma")
    assert VOC.statistic("gyro.arw", "random", {"statistic": "R95 over\nthe population"}) == \
        "R95 over the population"
    assert VOC.optional({"test_method": "rate table,\n 12 positions", "conditions": "",
                         "datasheet_figure": {"figure": "bias", "statistic": "1σ"}}) == \
        {"test_method": "rate table, 12 positions", "datasheet_figure": "figure: bias; statistic: 1σ"}


def test_a_symbol_with_an_underscore_is_shown_as_math():
    from derivations.book import vocabulary as VOC
    assert VOC.math_symbols("accelerometer misalignment a_max") == r"accelerometer misalignment $a_{\max}$"
    assert VOC.math_symbols("gyro angle random walk N_ω") == r"gyro angle random walk $N_{\omega}$"
    assert VOC.math_symbols("bias instability σ_a (Gauss–Markov)") == r"bias instability $\sigma_{a}$ (Gauss–Markov)"
    # a code name and math already written are left alone
    assert VOC.math_symbols("the field delta_r") == "the field delta_r"
    assert VOC.math_symbols("$N_\\omega$") == "$N_\\omega$"


def test_a_test_method_reads_as_a_procedure_not_as_the_jsons_fields():
    method = {"method": "static log for the Allan variance", "procedure": "a static log of at least 9.5 h",
              "duration_s": 34200.0, "tau_s": 3600.0, "acceptance": "the fit's upper limit within the limit"}
    text = VOC.optional({"test_method": method})["test_method"]
    assert text == ("static log for the Allan variance: a static log of at least 9.5 h; "
                    "acceptance: the fit's upper limit within the limit")
    assert "_s" not in text and "34200" not in text
