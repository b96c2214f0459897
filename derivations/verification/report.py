"""The specification document: every number ``table`` prints, verified.

:func:`compute` gathers, for one parameter set, the joint budget's allocated
limits (deterministic and random), their conservative alternative, the
single-error bounds, and the strapdown verification of both (each error alone
on its governing flight; every error at once on the joint governing flight).
A failed verification is :class:`VerificationFailed` (one line): no format of
the command line prints a bound the simulation refuses. :func:`as_json` is the
stable JSON interface (``python -m derivations table --format json``), which
the requirement objects of the book are generated from as well.
"""
from __future__ import annotations

import contextlib
import math

from ..specification import budget
from ..specification import random_rows as RR
from ..specification import spec
from ..specification.params import Parameters
from . import checks


class VerificationFailed(RuntimeError):
    """The strapdown simulation exceeds δr for a published limit (one line)."""


@contextlib.contextmanager
def beside(p: Parameters):
    """The single-error checks computed on the other core while the block runs.

    A forked child computes the errors at the loss' single bounds, then
    :func:`checks.json_extra` and :func:`checks.initial_json_extra` (every row
    alone on its governing flight in the strapdown simulation: about 5 s of a
    changed file's ``table``) into the derivation cache, while this process
    searches the envelope and allocates; this process's own calls then read
    them from the cache, or wait on the cache's lock for a result the child is
    still computing (:func:`derivations.common.cache.disk_cache`), so the numbers
    are the same with or without it. Only from a process with one thread (a
    command line: not a notebook's kernel or a test worker, whose other threads a
    fork would not carry), on Linux (a fork after macOS's frameworks are loaded
    is not safe), with the cache on and two cores; otherwise
    the block runs alone. The child is waited for at the end of the block, and
    ended first (SIGTERM) if the block raised. The child prints nothing, and a failure
    in it is ignored (this process then computes what is missing).

    Parameters
    ----------
    p : Parameters
        The frozen parameter set (SI units) whose single-error checks the child computes.

    Yields
    ------
    None
        Control to the block (``with beside(p): ...``); the result is the cache's.
    """
    import os
    import signal
    import sys
    import threading

    from ..common import cache
    pid = None
    if (sys.platform.startswith("linux") and cache.cache_dir() is not None
            and threading.active_count() == 1 and (os.cpu_count() or 1) >= 2):
        pid = os.fork()
        if pid == 0:
            try:                           # the child: fill the cache, print nothing, leave
                from ..common import progress
                from ..specification import initial_errors as IE
                progress.disable()
                IE.envelope_bounds(p)
                checks.json_extra(p)
                checks.initial_json_extra(p)
            except BaseException:          # noqa: BLE001 - the parent computes what is missing
                pass
            finally:
                os._exit(0)
    try:
        yield
    except BaseException:
        if pid is not None:
            os.kill(pid, signal.SIGTERM)
        raise
    finally:
        if pid is not None:
            try:
                os.waitpid(pid, 0)
            except ChildProcessError:
                pass


def compute(p: Parameters) -> dict:
    """Every number ``table`` prints, verified: the budget and its strapdown checks.

    Parameters
    ----------
    p : Parameters
        The frozen parameter set (SI units).

    Returns
    -------
    dict
        ``allocated``: the joint budget's limits (:func:`budget.bounds`: ``{key: limit}``, SI,
        every deterministic row a maximum per axis, either sign, every random row a 1σ per
        axis; inf where the envelope does not excite the row); ``conservative``: the
        triangle inequality's (:func:`budget.conservative_bounds`, the same keys and units);
        ``rows``: per sensor row, :func:`budget.json_extra` with the strapdown check of
        :func:`checks.json_extra` (``simulated_peak_ratio`` [1] or None, ``verified``);
        ``budget``: :func:`budget.json_section`, with ``simulated``
        (:func:`checks.joint_json`) and each ``initial`` row completed by
        :func:`checks.initial_json_extra`; ``alone``: ``{key: simulated_peak_ratio}`` of the
        six sensor rows (each alone at its single-error bound, peak/δr [1]).

    Raises
    ------
    VerificationFailed
        When a row alone at its single-error bound, or every error at once at its allocated
        limit, reaches more than δr in the strapdown simulation (one line naming them; the
        command line prints it and exits 1).
    ParameterError
        As :func:`budget.json_section` (a bad allocation method, or "weighted" without
        weights).
    """
    allocated = budget.bounds(p)
    conservative = budget.conservative_bounds(p)
    rows = budget.json_extra(p)
    for key, more in checks.json_extra(p).items():
        rows[key].update(more)
    bud = budget.json_section(p)
    bud["simulated"] = checks.joint_json(p)
    for key, more in checks.initial_json_extra(p).items():
        bud["initial"][key].update(more)
    failed = [f"{k} alone at its single-error bound reaches {v['simulated_peak_ratio']:.3f} δr "
              "on its governing flight" for k, v in list(rows.items()) + list(bud["initial"].items())
              if not v["verified"]]
    if not bud["simulated"]["verified"]:
        failed.append(f"every error at once at its limit reaches {bud['simulated']['peak_ratio']:.3f} δr "
                      f"({bud['simulated']['flight']})")
    if failed:
        raise VerificationFailed("verification failed: the strapdown simulation exceeds δr: "
                                 + "; ".join(failed)
                                 + "; nothing printed (a larger requirement.margin, or a shorter outage)")
    return {"allocated": allocated, "conservative": conservative, "rows": rows, "budget": bud,
            "alone": {k: v["simulated_peak_ratio"] for k, v in rows.items()}}


def as_json(p: Parameters, result: dict | None = None) -> dict:
    """The stable JSON of ``table --format json`` (a dict; SI units).

    Parameters
    ----------
    p : Parameters
        The frozen parameter set (SI units).
    result : dict or None
        What :func:`compute` returned for ``p``; None: computed here.

    Returns
    -------
    dict
        :func:`derivations.specification.spec.as_json` with the rows of ``result``
        (``parameters``, with ``source``, ``statistic`` and ``reserve`` added; ``bounds``,
        per sensor row, with ``simulated_peak_ratio`` and ``verified``); ``random``
        (:func:`random_rows.json_section`, each row with ``allocated`` and
        ``allocated_conservative`` [SI], ``allocated_display``, ``allocated_fraction`` (z)
        [1] and ``statistic``); ``budget`` (``result["budget"]``, with ``statistic``, the
        declared one, and ``probability``, :func:`probability.json_section`); ``tests``
        (``{field: SI value}``). Every row of ``bounds``, ``random.rows`` and
        ``budget.initial`` gets ``definition`` (:func:`datasheet.definition`),
        ``limit_statistic``, ``limit`` (in the declared statistic: the bound allocation's
        limit, or the probability allocation's 1σ, SI; None when not finite),
        ``conditions`` and ``test_method``.

    Raises
    ------
    VerificationFailed
        As :func:`compute`, when ``result`` is None.
    ParameterError
        As :func:`compute`, and from :func:`probability.sigmas` (the probability statistic).
    """
    result = compute(p) if result is None else result
    data = spec.as_json(p, result["rows"])
    data["parameters"]["source"] = p.source
    data["random"] = RR.json_section(p)
    for k, row in data["random"]["rows"].items():
        row.update({"allocated": result["allocated"][k],
                    "allocated_display": RR.display(k, result["allocated"][k]),
                    "allocated_conservative": result["conservative"][k],
                    "allocated_fraction": result["budget"]["random_fraction"],
                    "statistic": budget.STATISTIC["random"]})
    data["budget"] = result["budget"]
    # the declared statistic and what every limit means (issue 36): one place,
    # derivations.specification.datasheet, for the JSON and the requirement objects
    from ..specification import datasheet, probability
    data["parameters"].update({"statistic": p.statistic, "reserve": p.reserve})
    data["tests"] = {k: v for k, v in p.tests}
    # the limits in the declared statistic: the bound allocation's (``allocated``, what
    # the strapdown verification checks), or the probability allocation's 1 sigma
    limits = (dict(result["allocated"]) if p.statistic == "bound" else
              probability.sigmas(p))
    for k, row in list(data["bounds"].items()) + list(data["random"]["rows"].items()) \
            + list(data["budget"]["initial"].items()):
        d = datasheet.definition(k, p, limits)
        row["definition"] = d
        # ``statistic`` stays the short kind the requirement objects print; the
        # definition's is the full one (over what population, temperature, lifetime)
        row["limit_statistic"] = d["statistic"]
        row["limit"] = limits[k] if math.isfinite(limits[k]) else None
        row["conditions"] = d["conditions"]
        row["test_method"] = d["test"]
    # the other statistic beside the declared one
    data["budget"]["statistic"] = p.statistic
    data["budget"]["probability"] = probability.json_section(p)
    return data
