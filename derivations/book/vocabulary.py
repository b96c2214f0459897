"""One name per idea: the kinds of limit, the pass threshold, the statistic.

The notation page (``book/notation.md``, section *The limits and their
names*) defines each :data:`TERMS` entry once, in these words;
``tests/test_vocabulary.py`` holds the page to this module and finds any page
(a notebook's sources or its stored output, the book's Markdown, the course
plan) that uses one of the :data:`SYNONYMS` instead.

The pass threshold (:func:`pass_threshold`) and the statistic of a row
(:func:`statistic`) are written by one function each, which every table of
limits, requirement object and export calls.
"""
from __future__ import annotations

import re

#: the kinds of limit, each with its one name and its definition
TERMS = {
    "single-error bound": (
        "the largest value of one error if it were the unit's only error: on every flight of "
        "the envelope its position error stays within (1 − m)·δr. Context, never a "
        "requirement: a unit with every error at its single-error bound exceeds δr"),
    "allocated limit": (
        "the limit of one error in a unit that has every error at once: the joint budget's "
        "fraction of the single-error bound, the largest for which the whole unit stays within "
        "(1 − m)·δr on every flight of the envelope. The number to sign"),
    "conservative limit": (
        "the allocated limit the triangle inequality gives (each row's worst load added as if "
        "every row peaked on the same flight at the same time): it always holds, and is smaller"),
    "paper's value": (
        "the paper's printed formula for one error alone, evaluated at the parameter file's "
        "values; what the derivation is checked against"),
}

#: other names seen for the same ideas, with the one name to use instead
SYNONYMS = {
    "published bound": "single-error bound",
    "recommended bound": "allocated limit",
    "recommended one": "allocated limit",
    "alone (published)": "single-error bound",
    "separate bound": "single-error bound",
    "jointly sufficient limit": "allocated limit",
    "joint limit": "allocated limit",
    "paper's bound": "paper's value",
}


def simulation_threshold(p) -> str:
    """The pass threshold of a strapdown verification: within δr."""
    from ..specification import verdict as V
    return f"within δr = {V.length(p.delta_r)} in the strapdown simulation"


def pass_threshold(p) -> str:
    """The one pass threshold, with its margin: what the strapdown simulation
    and the linear model are each held to."""
    from ..specification import verdict as V
    return f"{simulation_threshold(p)}; the linear model within {V.threshold(p)}"


#: the statistic of a limit, by the kind of row (what the book declares now)
_STATISTIC = {
    "deterministic": "maximum, each axis, either sign",
    "random": "one sigma of the process, each axis",
}


def statistic(key: str, kind: str, row: dict | None = None) -> str:
    """The statistic of row ``key`` (``kind``: "deterministic" or "random"):
    the one its JSON row declares, else the book's for that kind of row."""
    if row and row.get("statistic"):
        return " ".join(str(row["statistic"]).split())
    return _STATISTIC[kind]


#: fields a requirement row may carry (issue 36's datasheet figure, conditions,
#: test method): rendered when present, left out when not
OPTIONAL_FIELDS = ("datasheet_figure", "conditions", "test_method", "reserve")


def _shown(x):
    """A value as a reader reads it: a float to four significant digits (a raw float
    repr is no figure of a specification), anything else as it is."""
    if not isinstance(x, float):
        return x
    return f"{x:.0f}" if abs(x) >= 1e4 else f"{x:.4g}"


def optional(row: dict | None) -> dict:
    """The optional fields of a JSON row, as plain strings (empty ones left out)."""
    out = {}
    for f in OPTIONAL_FIELDS:
        v = (row or {}).get(f)
        if v in (None, "", [], {}):
            continue
        if isinstance(v, dict) and "method" in v:
            # a test method as a supplier reads it: the test, its procedure (which
            # states the count and the durations) and the acceptance; the JSON's
            # machine fields (count, averaging_time_s, ...) are not a reader's
            v = f"{v['method']}: {v.get('procedure', '')}; acceptance: {v.get('acceptance', '')}"
        elif isinstance(v, dict):
            v = "; ".join(f"{k}: {_shown(x)}" for k, x in v.items())
        elif isinstance(v, (list, tuple)):
            v = "; ".join(map(str, v))
        out[f] = " ".join(str(v).split())
    return out


_GREEK = {"α": r"\alpha", "γ": r"\gamma", "δ": r"\delta", "Δ": r"\Delta", "ν": r"\nu",
          "σ": r"\sigma", "ψ": r"\psi", "ω": r"\omega", "ϖ": r"\varpi", "τ": r"\tau"}
_SUBSCRIPTED = re.compile(r"(?<![\w$])([A-Za-zΑ-Ωα-ωϖ])_([A-Za-zα-ω0-9]+)(?![\w$])")


def _tex(word: str) -> str:
    if word == "max":
        return r"\max"
    return "".join(_GREEK.get(c, c) + (" " if c in _GREEK else "") for c in word).strip()


def math_symbols(text: str) -> str:
    r"""A label for a page (MyST): each symbol written with an underscore, ``a_max``,
    ``N_ω``, as inline math with its subscript ($a_{\max}$, $N_{\omega}$), so a page
    shows no plain-text underscore."""
    return _SUBSCRIPTED.sub(lambda m: f"${_tex(m.group(1))}_{{{_tex(m.group(2))}}}$", text)
