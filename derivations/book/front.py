"""The landing page's first screen: the signed values and the products' verdicts.

:func:`signed_table` is one compact Markdown table of every requirement of
the command line's JSON (the unit's, then each row's allocated limit with its
unit and statistic), :func:`verdict_line` one line of the products' unit
verdicts, :func:`statistics` the statistic every other table of limits shows; all from the same objects as the requirements page
(:mod:`derivations.book.requirements`), so the landing page and the
specification cannot differ.
"""
from __future__ import annotations

from . import requirements as RQ
from . import vocabulary as VOC

#: the short statistic shown on the landing page, by the full one's start
_SHORT = (("maximum, each horizontal axis", "max, each horizontal axis"),
          ("maximum, each axis", "max, each axis"), ("maximum, either sign", "max"),
          ("one sigma", "1σ, each axis"))


def short_statistic(text: str) -> str:
    for start, short in _SHORT:
        if text.startswith(start):
            return short
    return text


def statistics(p, data: dict | None = None) -> dict:
    """{row key: its short statistic} of every requirement, as the requirement objects
    state it (the column every table of limits carries, issue 37)."""
    data = RQ.cli_json(p) if data is None else data
    return {r.key: short_statistic(r.statistic) for r in RQ.rows(p, data)}


def signed_table(p, data: dict) -> str:
    """Markdown: requirement, shall not exceed, statistic (every row of ``data``)."""
    top = RQ.unit(p, data)
    lines = ["| requirement | shall not exceed | statistic |", "|---|---|---|",
             f"| {RQ.UNIT_ID}: horizontal position error, {top.reading} | "
             f"δr = {p.delta_r / 1e3:.4g} km | worst signs; random part at {p.random_reading} |"]
    for r in RQ.rows(p, data):
        title = VOC.math_symbols(r.title[0].lower() + r.title[1:])
        lines.append(f"| {r.id}: {title} | {RQ.with_unit(r.value, r.unit)} | "
                     f"{short_statistic(r.statistic)} |")
    return "\n".join(lines)


def verdict_line(p, verdicts: dict) -> str:
    """One line: each product's verdict on the unit requirement."""
    from ..specification import verdict as V
    return "; ".join(f"**{name}** {V.unit_word(v)}" for name, v in verdicts.items()) + "."


def threshold_line(p) -> str:
    return f"Pass threshold: {VOC.pass_threshold(p)}."
