"""The random rows of the specification: numbers at a parameter set.

The derivation (the impulse responses, the variances Var δr(t) of white noise
and of a Gauss–Markov bias, the 2-D reading k) is in
:mod:`derivations.theory.random_errors`; this module evaluates it at the
parameter file's values: σ_r(t) per unit parameter, the bound of each random
row (k·max σ_r over the outage = δr), the datasheet units, the rows of the
specification, and σ of several random rows together (their RSS), which the
joint budget (:mod:`derivations.specification.budget`) adds to the
deterministic worst case.
"""
from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from ..common.cache import disk_cache
from ..generated import random_variance as RV
from ..theory.random_errors import READINGS, ROW_KEYS, ROWS, UNIT_LABEL, probability
from .params import Q_, Parameters

# --------------------------------------------------------------------------
# numbers
# --------------------------------------------------------------------------

def correlation_time(key: str, p: Parameters) -> float | None:
    """τ_c of a Gauss–Markov row from the parameter file, None for white rows.

    Parameters
    ----------
    key : str
        A random row, a key of :data:`derivations.theory.random_errors.ROWS`
        (``"gyro.arw"``, ``"gyro.bias_instability"``, ``"accel.vrw"``,
        ``"accel.bias_instability"``).
    p : Parameters
        The parameter set; its ``random_tau_gyro`` and ``random_tau_accel`` (the file's
        ``random.*_correlation_time``, 10 s to 100 h) are read.

    Returns
    -------
    float or None
        The correlation time τ_c [s] of the row's sensor, None for a white-noise row.

    Raises
    ------
    KeyError
        ``key`` is not a random row.
    """
    sensor, process = ROWS[key][:2]
    if process == "white":
        return None
    return p.random_tau_gyro if sensor == "gyro" else p.random_tau_accel


@lru_cache(maxsize=None)
def _compiled(key):
    # the derived variances (derivations.theory.random_errors.unit_variance), printed
    # by derivations.codegen into derivations.generated.random_variance: nothing is
    # derived or lambdified per call
    sensor, process = ROWS[key][:2]
    if process == "white":
        return getattr(RV, f"white_variance_{sensor}")
    def gm(times, R, g, tc):
        times = np.atleast_1d(np.asarray(times, dtype=float))
        return np.array(_gauss_markov(sensor, tuple(times.tolist()), float(R), float(g), float(tc)))
    return gm


@lru_cache(maxsize=64)
@disk_cache
def _gauss_markov(sensor: str, times: tuple, R: float, g: float, tc: float) -> list:
    """Var δr of the Gauss–Markov row of ``sensor`` at ``times`` (cached on disk: the
    multiple-precision evaluation takes a tenth of a second per row and grid)."""
    # the closed form cancels terms of order (ν·τ_c)² and more for a long τ_c:
    # evaluate it in multiple precision, with digits to spare
    import mpmath
    f = getattr(RV, f"gauss_markov_variance_{sensor}")
    digits = 30 + int(6 * max(0.0, math.log10(max(1.0, tc * math.sqrt(g / R)))))
    with mpmath.workdps(digits):
        return [float(v) for v in f(np.array(times), R, g, tc)]


def k_factor(reading: str) -> float:
    """k of the reading (R95 → k(0.95), CEP → k(0.5), 1sigma-per-axis → 1).

    From the generated radius factor (:func:`derivations.theory.random_errors.rayleigh`,
    printed by derivations.codegen), evaluated in 50 digits: k(P) = √(−2 ln(1 − P)),
    the radius of the circular 2-D Gaussian that holds the probability P, per
    per-axis σ_r.

    Parameters
    ----------
    reading : str
        The probability reading (``random.probability_reading``): ``"R95"``, ``"CEP"``
        or ``"1sigma-per-axis"``.

    Returns
    -------
    float
        k [1]: the ratio of the radius read to the per-axis 1σ of δr (≈ 2.448 for R95,
        ≈ 1.177 for CEP, 1 for 1sigma-per-axis).

    Raises
    ------
    ValueError
        ``reading`` is not one of the three.
    """
    if reading not in READINGS:
        raise ValueError(f"probability reading {reading!r}: use one of {', '.join(READINGS)}")
    pr = READINGS[reading]
    if pr is None:
        return 1.0
    import mpmath
    with mpmath.workdps(50):
        return float(RV.radius_factor(mpmath.mpf(int(pr.p)) / int(pr.q)))


def _lambdified(key):
    """Var δr(t, R, g, τ_c) of row ``key`` at unit parameter, numeric."""
    return _compiled(key)


def unit_sigma(key: str, p: Parameters, times) -> np.ndarray:
    """σ_r(t) per axis at unit parameter, at ``times`` (numpy).

    The 1σ of δr in one horizontal channel (north or east) t seconds after the
    loss of GNSS, for the row's parameter at 1 in SI (N = 1 rad/√s or 1 m/s/√s for a
    white row, σ = 1 rad/s or 1 m/s² for a Gauss–Markov row, whose τ_c is the
    parameter file's). It scales linearly with the parameter.

    Parameters
    ----------
    key : str
        A random row, a key of :data:`derivations.theory.random_errors.ROWS`.
    p : Parameters
        The parameter set: Earth radius ``radius`` [m], gravity ``gravity`` [m/s²] and,
        for a Gauss–Markov row, its correlation time (:func:`correlation_time`).
    times : array_like
        Times since the loss of GNSS [s], ≥ 0. A Gauss–Markov row needs a 1-D array
        (a scalar fails in the broadcast); a white row takes a scalar too.

    Returns
    -------
    numpy.ndarray
        σ_r(t) per axis, 1σ [m per SI unit of the row's parameter], shaped as ``times``.

    Raises
    ------
    KeyError
        ``key`` is not a random row.
    """
    times = np.asarray(times, dtype=float)
    tc = correlation_time(key, p) or 1.0
    var = np.asarray(_lambdified(key)(times, p.radius, p.gravity, tc), dtype=float)
    return np.sqrt(np.clip(np.broadcast_to(var.reshape(-1) if times.ndim else var, times.shape), 0.0, None))


#: points of the grid on which a random row's peak σ is read over the outage
GRID_POINTS = 601


def _grid(horizon: float, n: int = GRID_POINTS) -> np.ndarray:
    return np.linspace(0.0, horizon, n)


@lru_cache(maxsize=256)
def peak_unit_sigma(key: str, p: Parameters, horizon: float | None = None) -> float:
    """max over [0, horizon] (default the outage) of σ_r(t) at unit parameter.

    Read on a grid of :data:`GRID_POINTS` points (:func:`unit_sigma`); cached per
    arguments.

    Parameters
    ----------
    key : str
        A random row, a key of :data:`derivations.theory.random_errors.ROWS`.
    p : Parameters
        The parameter set (the outage ``outage`` [s], the Earth, the correlation times).
    horizon : float, optional
        End of the time window [s] after the loss of GNSS; None (or 0): ``p.outage``.

    Returns
    -------
    float
        The peak per-axis 1σ of δr [m per SI unit of the row's parameter].
    """
    return float(unit_sigma(key, p, _grid(horizon or p.outage)).max())


def bound(key: str, p: Parameters, horizon: float | None = None) -> float:
    """The single-error bound of a random row, SI: k·max σ_r = δr over [0, horizon].

    ``horizon`` defaults to the outage (the book's reading); pass the end of
    the budget's window to bound the random part up to the Schuler peak after
    the manoeuvres. The whole of δr is given to the row (no model margin, no
    reserve).

    Parameters
    ----------
    key : str
        A random row, a key of :data:`derivations.theory.random_errors.ROWS`.
    p : Parameters
        The parameter set: the allowed error ``delta_r`` [m], the probability reading
        ``random_reading`` (k of :func:`k_factor`), the outage, the Earth and the
        correlation times.
    horizon : float, optional
        End of the time window [s] after the loss of GNSS; None (or 0): ``p.outage``.

    Returns
    -------
    float
        δr / (k·max σ_r per unit), in the row's SI unit: angle random walk [rad/√s],
        gyro bias instability σ [rad/s], velocity random walk [m/s/√s] (``m/s**1.5``),
        accelerometer bias instability σ [m/s²]; the Gauss–Markov σ is the process's
        stationary 1σ.

    Raises
    ------
    ValueError
        ``p.random_reading`` is not a reading of :func:`k_factor`.
    KeyError
        ``key`` is not a random row.
    """
    return p.delta_r / (k_factor(p.random_reading) * peak_unit_sigma(key, p, horizon))


def to_datasheet(key: str, value: float) -> float:
    """An SI value of row ``key`` in its datasheet unit.

    Parameters
    ----------
    key : str
        A random row, a key of :data:`derivations.theory.random_errors.ROWS`.
    value : float
        The value in the row's SI unit ([rad/√s], [rad/s], [m/s/√s] or [m/s²]).

    Returns
    -------
    float
        The value in the row's datasheet unit: [°/√h] (angle random walk), [°/h] (gyro
        bias instability), [m/s/√h] (velocity random walk) or [µg] (accelerometer bias
        instability, g0 = 9.80665 m/s²).

    Raises
    ------
    KeyError
        ``key`` is not a random row.
    """
    return float(Q_(value, ROWS[key][2]).to(ROWS[key][3]).magnitude)


def from_datasheet(key: str, value: float) -> float:
    """A datasheet value of row ``key`` (in its datasheet unit) in SI.

    The inverse of :func:`to_datasheet`.

    Parameters
    ----------
    key : str
        A random row, a key of :data:`derivations.theory.random_errors.ROWS`.
    value : float
        The value in the row's datasheet unit ([°/√h], [°/h], [m/s/√h] or [µg]).

    Returns
    -------
    float
        The value in the row's SI unit ([rad/√s], [rad/s], [m/s/√s] or [m/s²]).

    Raises
    ------
    KeyError
        ``key`` is not a random row.
    """
    return float(Q_(value, ROWS[key][3]).to(ROWS[key][2]).magnitude)


def display(key: str, value: float) -> str:
    """A value in the datasheet unit, three significant figures, no e-notation.

    Values of 1000 and more are rounded to a whole number (all their integer
    digits shown).

    Parameters
    ----------
    key : str
        A random row, a key of :data:`derivations.theory.random_errors.ROWS`.
    value : float
        The value in the row's SI unit (as :func:`bound` returns it).

    Returns
    -------
    str
        The number and the datasheet unit's label, e.g. ``"0.0123 °/√h"`` (labels
        ``°/√h``, ``°/h``, ``m/s/√h``, ``µg``).

    Raises
    ------
    KeyError
        ``key`` is not a random row.
    """
    v = to_datasheet(key, value)
    return f"{_fmt(v)} {UNIT_LABEL[ROWS[key][3]]}"


def _fmt(v: float) -> str:
    if v == 0:
        return "0"
    digits = max(0, 2 - int(math.floor(math.log10(abs(v)))))
    text = f"{round(v, digits):.{digits}f}"
    return text.rstrip("0").rstrip(".") if "." in text else text


def rows(p: Parameters) -> list[dict]:
    """The specification's random rows at parameters ``p``.

    Parameters
    ----------
    p : Parameters
        The parameter set (as :func:`bound` reads it; the window is the outage).

    Returns
    -------
    list of dict
        One dict per random row, in :data:`derivations.theory.random_errors.ROWS`
        order: ``key``; ``sensor`` (``"gyro"``, ``"accel"``); ``error`` (the label);
        ``process`` (``"white"``, ``"gauss_markov"``); ``correlation_time_s`` (τ_c [s],
        None for white); ``si_unit`` (text, e.g. ``"rad/s^0.5"``); ``spec`` (the bound
        of :func:`bound`, SI); ``datasheet`` (the bound in the datasheet unit);
        ``unit`` (the datasheet unit's label); ``display`` (:func:`display`).
    """
    out = []
    for key, (sensor, process, si, ds, label) in ROWS.items():
        b = bound(key, p)
        out.append({"key": key, "sensor": sensor, "error": label, "process": process,
                    "correlation_time_s": correlation_time(key, p), "si_unit": si.replace("**", "^"),
                    "spec": b, "datasheet": to_datasheet(key, b), "unit": UNIT_LABEL[ds],
                    "display": display(key, b)})
    return out


def json_section(p: Parameters) -> dict:
    """The CLI JSON's top-level ``random`` key.

    Parameters
    ----------
    p : Parameters
        The parameter set (as :func:`rows` reads it).

    Returns
    -------
    dict
        ``probability_reading`` (``p.random_reading``); ``probability`` (its probability,
        0.95 or 0.5; None for 1sigma-per-axis); ``k`` (:func:`k_factor`, [1]);
        ``time_s`` (the outage [s], the window of the bound); ``rule`` (the rule in
        words); ``rows``: ``{key: {si_unit, spec (SI), datasheet, unit, display, process,
        correlation_time_s ([s] or None)}}`` (the fields of :func:`rows`).

    Raises
    ------
    ValueError
        ``p.random_reading`` is not a reading of :func:`k_factor`.
    """
    return {"probability_reading": p.random_reading, "probability": probability(p.random_reading),
            "k": k_factor(p.random_reading), "time_s": p.outage,
            "rule": "k * max over the outage of the per-axis sigma of delta_r <= delta_r",
            "rows": {r["key"]: {k: r[k] for k in ("si_unit", "spec", "datasheet", "unit", "display",
                                                    "process", "correlation_time_s")}
                     for r in rows(p)}}


# --------------------------------------------------------------------------
# combination with the deterministic budget (derivations.specification.budget)
# --------------------------------------------------------------------------

def sigma_total(p: Parameters, values: dict, horizon: float | None = None) -> float:
    """max over [0, horizon] of √(Σ σ_r,i(t)²) for random parameters ``values`` (SI) [m].

    The per-axis σ of δr of several random rows together: the rows are
    independent, so their variances add at each time; the peak is read on a grid
    of :data:`GRID_POINTS` points.

    Parameters
    ----------
    p : Parameters
        The parameter set (the outage, the Earth, the correlation times).
    values : dict
        ``{random row key: parameter value}`` in the row's SI unit ([rad/√s], [rad/s],
        [m/s/√s], [m/s²]; Gauss–Markov rows: the stationary 1σ).
    horizon : float, optional
        End of the time window [s] after the loss of GNSS; None (or 0): ``p.outage``.

    Returns
    -------
    float
        The peak over the window of the combined per-axis 1σ of δr [m].

    Raises
    ------
    KeyError
        A key of ``values`` is not a random row.
    """
    times = _grid(horizon or p.outage)
    var = sum((values[k] * unit_sigma(k, p, times)) ** 2 for k in values)
    return float(np.sqrt(np.max(var)))
