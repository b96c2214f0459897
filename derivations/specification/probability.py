"""The unit's requirement in the probability statistic (``requirement.statistic``).

Every error is a random variable (a deterministic figure a random constant over the
supplier's population, its 1σ the figure; the four noise rows processes; the errors left at
the loss the aided filter's 1σ), so the horizontal error is a zero-mean 2-D Gaussian whose
covariance is linear in each source's variance σᵢ². The requirement: its radius of the
reading's probability (``random.probability_reading``: R95 0.95, CEP 0.5;
``1sigma-per-axis``: the largest axis' σ) stays within L = (1 − margin − reserve)·δr at
every time of every flight of the envelope — the reserve is spent here, besides the margin.

:func:`radius` (σ₁·g(σ₂/σ₁) of covariances, g tabulated by :func:`radius_factor`; exact:
:func:`radius_exact`, :func:`radius_factor_exact`, :func:`probability_within`);
:func:`allocate` (a :class:`ProbabilityAllocation`, "equal" or "weighted", normalised to
δr = 1), :func:`sigmas` and :func:`single_sigmas` (the allocated and single-error 1σ);
:func:`comparison` and :func:`json_section` (beside the bound statistic, the CLI JSON); a
product in this statistic: :func:`product_sigmas`, :func:`radius_of`, :func:`for_verdict`
(a :class:`ProductReading`). Every limit is a 1σ over the population, SI (m, s, rad, m/s,
m/s²); the sources are :data:`SOURCES` (the bound budget's eight rows, then its four noise
rows).

The method in detail: docs/modules/specification_probability.md.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import lru_cache

import numpy as np

from ..common.cache import disk_cache
from . import budget as BU
from . import envelope as E
from . import random_rows as RR
from . import spec
from .params import Parameters

#: every source of the probability statistic: the eight rows of the bound budget
#: (six sensor rows, the two errors at the loss), then the four noise rows
SOURCES = BU.KEYS + BU.RANDOM_KEYS
#: the reading's probability (None: one sigma of the largest axis)
PROBABILITY = {"R95": 0.95, "CEP": 0.5, "1sigma-per-axis": None}
#: ratios of the table of g(σ₂/σ₁)
_TABLE_N = 201
#: SLSQP: columns added per round, rounds at most
CUTS_PER_ROUND = 12
MAX_ROUNDS = 40


# --------------------------------------------------------------------------
# the radius of a 2-D Gaussian of unequal axes
# --------------------------------------------------------------------------

def probability_within(R: float, s1: float, s2: float) -> float:
    """P(|x| ≤ R) for x ~ N(0, diag(s1², s2²)), by adaptive quadrature.

    With x = R·sin φ: P = ∫_{-π/2}^{π/2} φ_N(R sin φ / s1)/s1 · erf(R cos φ /(√2 s2))
    · R cos φ dφ (the inner integral over y in closed form); s2 = 0 is the 1-D case.

    Parameters
    ----------
    R : float
        The radius, ≥ 0, in the unit of ``s1`` and ``s2`` (m, or a ratio to δr).
    s1 : float
        The σ of the first axis (> 0), same unit.
    s2 : float
        The σ of the second axis, same unit; ≤ 0: the 1-D case, erf(R/(√2·s1)).

    Returns
    -------
    float
        The probability [1], in [0, 1].
    """
    from scipy.integrate import quad
    from scipy.special import erf
    if s2 <= 0:
        return float(erf(R / (math.sqrt(2) * s1)))

    def f(phi):
        x = R * math.sin(phi)
        return (math.exp(-0.5 * (x / s1) ** 2) / (math.sqrt(2 * math.pi) * s1)
                * float(erf(R * math.cos(phi) / (math.sqrt(2) * s2))) * R * math.cos(phi))
    return float(quad(f, -0.5 * math.pi, 0.5 * math.pi, epsabs=1e-14, epsrel=1e-13, limit=200)[0])


def radius_factor_exact(ratio: float, prob: float) -> float:
    """g: the radius of probability ``prob`` of N(0, diag(1, ratio²)), by root finding.

    Brent's method on :func:`probability_within`, between the 1-D radius √2·erfinv(prob)
    (ratio 0) and the circular one √(−2 ln(1 − prob)) (ratio 1).

    Parameters
    ----------
    ratio : float
        σ₂/σ₁ [1], 0 ≤ ratio ≤ 1 (≤ 0 gives the 1-D radius; not checked above 1, where the
        root is not bracketed and scipy raises ValueError).
    prob : float
        The probability [1], 0 < prob < 1.

    Returns
    -------
    float
        g(ratio): the radius per unit σ₁ [1].
    """
    from scipy.optimize import brentq
    from scipy.special import erfinv
    lo = math.sqrt(2) * float(erfinv(prob))                 # the 1-D radius: ratio = 0
    hi = math.sqrt(-2 * math.log(1 - prob)) * 1.0001 + 1e-9  # the circular one: ratio = 1
    if ratio <= 0:
        return lo
    return float(brentq(lambda R: probability_within(R, 1.0, ratio) - prob, lo * 0.999, hi,
                        xtol=1e-14, rtol=1e-13))


@lru_cache(maxsize=8)
def _table(prob: float):
    """g on :data:`_TABLE_N` ratios in [0, 1], then a cubic spline of it."""
    from scipy.interpolate import CubicSpline
    return CubicSpline(*_table_values(prob))


@disk_cache
def _table_values(prob: float):
    q = np.linspace(0.0, 1.0, _TABLE_N)
    return q, np.array([radius_factor_exact(float(r), prob) for r in q])


def radius_factor(ratio, prob: float) -> np.ndarray:
    """g(ratio) from the table (vectorised).

    A cubic spline of :func:`radius_factor_exact` on 201 ratios in [0, 1] (within 1e-7 of the
    exact value, tested), kept in the process and on disk per probability.

    Parameters
    ----------
    ratio : array_like
        σ₂/σ₁ [1], clipped to [0, 1].
    prob : float
        The probability [1], 0 < prob < 1.

    Returns
    -------
    np.ndarray
        g at ``ratio`` (its shape), the radius per unit σ₁ [1].
    """
    return _table(float(prob))(np.clip(np.asarray(ratio, dtype=float), 0.0, 1.0))


def radius(cov: np.ndarray, reading: str) -> np.ndarray:
    """The radius of the reading's probability for covariances ``cov``: σ₁·g(σ₂/σ₁).

    σ₁ ≥ σ₂ the axes' σ (the square roots of the covariance's eigenvalues), g from the
    table (:func:`radius_factor`).

    Parameters
    ----------
    cov : array_like
        (..., 3): horizontal covariances (C_xx, C_xy, C_yy) of the position error in the
        level frame (N1, E1), in m² or normalised (per δr²).
    reading : str
        The probability reading: "R95" (0.95), "CEP" (0.5) or "1sigma-per-axis" (the largest
        axis' σ); another raises KeyError.

    Returns
    -------
    np.ndarray
        (...) the radius, in the unit of √cov (m, or a ratio to δr); for "1sigma-per-axis" σ₁.
    """
    cov = np.asarray(cov, dtype=float)
    a, b, c = cov[..., 0], cov[..., 1], cov[..., 2]
    half = 0.5 * (a + c)
    d = np.sqrt(np.maximum((0.5 * (a - c)) ** 2 + b * b, 0.0))
    l1 = np.maximum(half + d, 0.0)
    l2 = np.clip(half - d, 0.0, None)
    s1 = np.sqrt(l1)
    prob = PROBABILITY[reading]
    if prob is None:
        return s1
    with np.errstate(invalid="ignore", divide="ignore"):
        q = np.where(l1 > 0, np.sqrt(l2 / np.where(l1 > 0, l1, 1.0)), 1.0)
    return s1 * radius_factor(q, prob)


def radius_exact(cov, reading: str) -> float:
    """:func:`radius` of one covariance by quadrature and root finding (no table).

    Parameters
    ----------
    cov : sequence of float
        One horizontal covariance (C_xx, C_xy, C_yy) of the position error in the level
        frame (N1, E1), in m² or normalised (per δr²).
    reading : str
        The probability reading: "R95" (0.95), "CEP" (0.5) or "1sigma-per-axis" (the largest
        axis' σ); another raises KeyError.

    Returns
    -------
    float
        The radius, in the unit of √cov (m, or a ratio to δr); for "1sigma-per-axis" σ₁.
    """
    a, b, c = (float(v) for v in cov)
    half, d = 0.5 * (a + c), math.hypot(0.5 * (a - c), b)
    s1, s2 = math.sqrt(max(half + d, 0.0)), math.sqrt(max(half - d, 0.0))
    prob = PROBABILITY[reading]
    if prob is None:
        return s1
    return s1 * radius_factor_exact(s2 / s1 if s1 > 0 else 1.0, prob)


# --------------------------------------------------------------------------
# the covariance per unit variance of each source, along every flight
# --------------------------------------------------------------------------

def _outer(E2: np.ndarray) -> np.ndarray:
    """Σ over axes of e eᵀ as (xx, xy, yy): E2 (n, T, 2) -> (T, 3)."""
    x, y = E2[..., 0], E2[..., 1]
    return np.stack([(x * x).sum(0), (x * y).sum(0), (y * y).sum(0)], axis=-1)


@dataclass
class Columns:
    """The per-source covariance per unit normalised variance, every time column of
    some flights: ``M`` (12, N, 3); ``starts`` of each flight's columns."""

    flights: list
    M: np.ndarray
    starts: np.ndarray
    times: np.ndarray

    def cov(self, y: np.ndarray) -> np.ndarray:
        return np.tensordot(np.asarray(y, dtype=float), self.M, axes=(0, 0))


def _noise_shape(p: Parameters, times: np.ndarray) -> np.ndarray:
    """(4, T): each noise row's per-axis σ(t) / its largest over the outage."""
    t = np.minimum(np.asarray(times, dtype=float), p.outage)
    return np.array([RR.unit_sigma(k, p, t) / RR.peak_unit_sigma(k, p) for k in BU.RANDOM_KEYS])


def columns(items: list, p: Parameters) -> Columns:
    """The sources' covariances along the flights' terms (``budget.terms``).

    Per source and time column, the covariance per unit normalised variance: a
    deterministic row's Σ over its axes of Êₐ Êₐᵀ, a noise row's n(t)²·I with n(t) its
    per-axis σ(t) over its largest over the outage (held at t_out beyond it).

    Parameters
    ----------
    items : list of budget.Terms
        The flights' terms (:func:`budget.terms`, :func:`budget.envelope_terms`).
    p : Parameters
        The frozen parameter set (SI units): the noise rows' σ(t) (outage, Earth, correlation
        times) are read.

    Returns
    -------
    Columns
        ``flights`` (the ``items``), ``M`` (12, N, 3): per source in :data:`SOURCES` order the
        (xx, xy, yy) covariance per unit normalised variance at each of the N columns [1];
        ``starts`` the first column of each item; ``times`` (N,) [s after the loss of GNSS].
    """
    blocks, starts, times, s = [], [], [], 0
    for tm in items:
        det = [_outer(tm.E[tm.rows == i]) for i in range(len(BU.KEYS))]
        noise = _noise_shape(p, tm.time)
        rnd = [np.stack([n * n, np.zeros_like(n), n * n], axis=-1) for n in noise]
        blocks.append(np.stack(det + rnd))
        starts.append(s)
        s += len(tm.time)
        times.append(tm.time)
    return Columns(list(items), np.concatenate(blocks, axis=1), np.array(starts),
                   np.concatenate(times))


# --------------------------------------------------------------------------
# the allocation
# --------------------------------------------------------------------------

@dataclass(frozen=True)
class ProbabilityAllocation:
    """The unit's allocation in the probability statistic (normalised to δr = 1)."""

    method: str
    reading: str
    limit: float               # L / δr = 1 − margin − reserve
    y: tuple                   # each source's variance, normalised (SOURCES order)
    y_single: tuple            # each source alone at L (its single-error variance)
    worst: float               # the worst radius over the searched flights / δr (= limit)
    governing: object          # the flight of the worst radius
    governing_time: float
    axes: tuple                # (σ₁, σ₂) / δr there
    flights: int
    rounds: int
    peak_unit: tuple           # each source's normaliser: σ_SI = √y · δr / peak_unit

    def fraction(self, key: str) -> float:
        """σ of the source over its single-error σ."""
        i = SOURCES.index(key)
        return math.sqrt(self.y[i] / self.y_single[i]) if self.y_single[i] > 0 else 1.0


def _peak_unit(p: Parameters, h: str) -> np.ndarray:
    """The normaliser of each source: the budget's peak per unit (deterministic rows),
    the largest per-axis σ per unit figure over the outage (noise rows)."""
    return np.concatenate([BU._peaks_per_unit(p, h),
                           [RR.peak_unit_sigma(k, p) for k in BU.RANDOM_KEYS]])


def _norm(p: Parameters) -> Parameters:
    """The parameters the allocation depends on (δr = 1, unread fields at defaults)."""
    keep = {"margin", "random_tau_gyro", "random_tau_accel", "allocation_weights", "random_reading",
            "reserve"}
    norm = replace(p, **{name: getattr(Parameters, name) for name in E._NOT_IN_SEARCH
                         if name not in keep and hasattr(Parameters, name)}, delta_r=1.0)
    return replace(norm, aided=E.without_unread(p).aided)


def allocate(p: Parameters, method: str | None = None, horizon: str | None = None) -> ProbabilityAllocation:
    """The probability allocation (cached in the process and on disk).

    It depends on the envelope, the margin and the reserve, the probability reading, the
    reading h, the noise rows' correlation times and the method, not on δr (normalised to
    δr = 1). The single-error
    variances on the enumerated flights, then the equal shape (or SLSQP's cost-weighted one),
    the governing flight refined (:func:`envelope.refine_flight`) and evaluated at
    :data:`envelope.FINE_DT`, the variances scaled so the worst radius is L.

    Parameters
    ----------
    p : Parameters
        The frozen parameter set (SI units).
    method : str or None
        "equal" or "weighted"; None: ``p.allocation_method``.
    horizon : str or None
        The reading of "within δr": "outage" or "worst"; None: ``p.horizon``.

    Returns
    -------
    ProbabilityAllocation
        ``method``, ``reading``; ``limit`` = L/δr = 1 − margin − reserve [1]; ``y`` and
        ``y_single`` (12 each, :data:`SOURCES` order): each source's normalised variance
        (σᵢ·``peak_unit``ᵢ/δr)² [1], allocated and alone at L; ``worst``, the worst radius over
        the searched flights per δr (= limit) [1]; ``governing`` (envelope.Flight) and
        ``governing_time`` [s after the loss of GNSS] of the worst radius; ``axes`` (σ₁, σ₂)
        there per δr [1]; ``flights`` (searched), ``rounds`` (SLSQP rounds; 1 for "equal");
        ``peak_unit`` (12) each source's normaliser [m per SI unit of the figure]:
        σ_SI = √y·δr/peak_unit.

    Raises
    ------
    ParameterError
        When ``method`` is neither "equal" nor "weighted", or it is "weighted" and the
        parameter set has no ``allocation.weights`` (:func:`budget.weights`).
    """
    method = method or p.allocation_method
    BU.weights(p, method)
    norm = _norm(p)
    if method != "weighted":
        norm = replace(norm, allocation_weights=())
    return _allocate_cached(norm, method, horizon or p.horizon)


@lru_cache(maxsize=16)
def _allocate_cached(p, method, h):
    return _allocate_disk(p, method, h)


@disk_cache
def _allocate_disk(p: Parameters, method: str, h: str) -> ProbabilityAllocation:
    return _allocate(p, method, h)


def _worst(cols: Columns, y, reading):
    R = radius(cols.cov(y), reading)
    return R, int(np.argmax(R))


def _allocate(p: Parameters, method: str, h: str) -> ProbabilityAllocation:
    L = 1.0 - p.margin - p.reserve
    reading = p.random_reading
    items = BU.envelope_terms(p, h)
    cols = columns(items, p)
    n = len(SOURCES)
    # each source alone: R scales as σ, so its single-error variance is (L / its worst R)²
    y_single = np.zeros(n)
    for i in range(n):
        r = float(radius(cols.M[i], reading).max())
        y_single[i] = (L / r) ** 2 if r > 0 else 0.0
    live = y_single > 0
    # equal: every source at λ of its single-error variance; R scales as √λ
    R, j = _worst(cols, y_single, reading)
    y = y_single * (L / R[j]) ** 2
    rounds = 1
    if method == "weighted":
        y, rounds = _weighted(cols, y, y_single, live, L, reading, BU.weights(p, method))
    # the governing flight, refined as the published bounds are, at the fine step
    R, j = _worst(cols, y, reading)
    k = int(np.searchsorted(cols.starts, j, side="right") - 1)
    f0 = items[k].flight

    def value(v):
        tm = BU.terms(v, p, h)
        return float(radius(columns([tm], p).cov(y), reading).max())

    def start_top(g):
        return max(0.0, p.outage - E.duration(g, p)) if h == "outage" else max(0.0, p.outage - 1.0)
    _, f_ref = E.refine_flight(f0, p, value, float(R[j]), start_top, BU.JOINT_COMPARE_DIGITS)
    fine = columns([BU.terms(f_ref, p, h, E.FINE_DT)], p)
    Rf, jf = _worst(fine, y, reading)
    worst = max(float(R[j]), float(Rf[jf]))
    y = y * (L / worst) ** 2                               # the worst radius is L exactly
    if Rf[jf] >= R[j]:
        gov, t_gov, C = f_ref, float(fine.times[jf]), fine.cov(y)[jf]
    else:
        gov, t_gov, C = f0, float(cols.times[j]), cols.cov(y)[j]
    half, d = 0.5 * (C[0] + C[2]), math.hypot(0.5 * (C[0] - C[2]), C[1])
    axes = (math.sqrt(max(half + d, 0.0)), math.sqrt(max(half - d, 0.0)))
    worst_now = max(float(radius(cols.cov(y), reading).max()), float(radius(fine.cov(y), reading).max()))
    return ProbabilityAllocation(method, reading, L, tuple(float(v) for v in y),
                                 tuple(float(v) for v in y_single), worst_now, gov, t_gov, axes,
                                 len(items), rounds, tuple(float(v) for v in _peak_unit(p, h)))


def _weighted(cols, y0, y_single, live, L, reading, costs):
    """Maximise Σ wᵢ log σᵢ subject to R ≤ L on the worst columns (cutting planes)."""
    from scipy.optimize import minimize
    a, a_r = costs
    w = np.concatenate([a, [a_r] * len(BU.RANDOM_KEYS)])[live]
    base = np.log(y_single[live])
    idx = np.flatnonzero(live)
    n = len(y0)

    def full(q):
        y = np.zeros(n)
        y[idx] = np.exp(base + q)
        return y
    q = np.log(y0[live]) - base
    active = list(np.argsort(-radius(cols.cov(y0), reading))[:CUTS_PER_ROUND])
    rounds = 0
    for _ in range(MAX_ROUNDS):
        rounds += 1
        Ms = cols.M[:, np.array(active), :]

        def cons(q):
            R = radius(np.tensordot(full(q), Ms, axes=(0, 0)), reading)
            return 1.0 - (R / L) ** 2
        res = minimize(lambda q: -0.5 * float(w @ q) / w.sum(), q, jac=lambda q: -0.5 * w / w.sum(),
                       constraints=[{"type": "ineq", "fun": cons}], method="SLSQP",
                       bounds=[(-30.0, 30.0)] * len(q), options={"maxiter": 300, "ftol": 1e-12})
        q = res.x
        R = radius(cols.cov(full(q)), reading)
        top = [int(c) for c in np.argsort(-R)[:CUTS_PER_ROUND] if R[c] > L * (1 + 1e-6)]
        top = [c for c in top if c not in active]
        if not top:
            break
        active += top
    y = full(q)
    R = radius(cols.cov(y), reading)
    return y * (L / float(R.max())) ** 2, rounds


# --------------------------------------------------------------------------
# the numbers a reader sees
# --------------------------------------------------------------------------

def sigmas(p: Parameters, method: str | None = None, horizon: str | None = None) -> dict:
    """The allocated 1σ of every source, SI (the probability statistic's limits).

    Parameters
    ----------
    p : Parameters
        The frozen parameter set (SI units).
    method : str or None
        "equal" or "weighted"; None: ``p.allocation_method``.
    horizon : str or None
        The reading of "within δr": "outage" or "worst"; None: ``p.horizon``.

    Returns
    -------
    dict
        ``{key: σ}`` for every source of :data:`SOURCES`, a 1σ over the population, SI:
        ``gyro.drift`` [rad/s], ``gyro.scale_factor`` and ``accel.scale_factor`` [1],
        ``gyro.misalignment`` and ``accel.misalignment`` [rad], ``accel.bias`` [m/s²],
        ``initial.heading`` [rad], ``initial.velocity`` [m/s], ``gyro.arw`` [rad/√s],
        ``gyro.bias_instability`` [rad/s], ``accel.vrw`` [m/s/√s], ``accel.bias_instability``
        [m/s²]; inf for a source no flight excites.

    Raises
    ------
    ParameterError
        When ``method`` is neither "equal" nor "weighted", or it is "weighted" and the
        parameter set has no ``allocation.weights`` (:func:`budget.weights`).
    """
    a = allocate(p, method, horizon)
    out = {}
    for i, k in enumerate(SOURCES):
        pk = a.peak_unit[i]
        out[k] = math.sqrt(a.y[i]) * p.delta_r / pk if pk > 0 else math.inf
    return out


def single_sigmas(p: Parameters, horizon: str | None = None) -> dict:
    """Each source's single-error 1σ (alone at (1 − m − reserve)·δr), SI.

    Parameters
    ----------
    p : Parameters
        The frozen parameter set (SI units).
    horizon : str or None
        The reading of "within δr": "outage" or "worst"; None: ``p.horizon``.

    Returns
    -------
    dict
        ``{key: σ}`` for every source of :data:`SOURCES`, a 1σ over the population, SI:
        ``gyro.drift`` [rad/s], ``gyro.scale_factor`` and ``accel.scale_factor`` [1],
        ``gyro.misalignment`` and ``accel.misalignment`` [rad], ``accel.bias`` [m/s²],
        ``initial.heading`` [rad], ``initial.velocity`` [m/s], ``gyro.arw`` [rad/√s],
        ``gyro.bias_instability`` [rad/s], ``accel.vrw`` [m/s/√s], ``accel.bias_instability``
        [m/s²]; inf for a source no flight excites.
    """
    a = allocate(p, "equal", horizon)
    return {k: (math.sqrt(a.y_single[i]) * p.delta_r / a.peak_unit[i] if a.peak_unit[i] > 0
                else math.inf) for i, k in enumerate(SOURCES)}


def display(key: str, value: float) -> str:
    """A source's SI value as a display string.

    Parameters
    ----------
    key : str
        A source of :data:`SOURCES`.
    value : float
        Its value, SI (units as :func:`sigmas`).

    Returns
    -------
    str
        A noise row in its datasheet unit (:func:`random_rows.display`: °/√h, °/h, m/s/√h,
        µg), another in its display unit (:func:`spec.display`: °/h, ppm, ″, m/s² and µg, °,
        m/s; "not limited by the envelope" when infinite).
    """
    return RR.display(key, value) if key in BU.RANDOM_KEYS else spec.display(key, value)


def comparison(p: Parameters):
    """The limits in both statistics side by side (display strings).

    The bound statistic's equal allocation (the current one), the probability
    statistic's equal and cost-weighted ones, per source.

    Parameters
    ----------
    p : Parameters
        The frozen parameter set (SI units).

    Returns
    -------
    pandas.DataFrame
        Indexed by ``figure`` (one row per source of :data:`SOURCES`); columns ``bound
        statistic (maximum / 1σ noise)`` (:func:`budget.bounds`, "equal"), ``probability, equal
        (1σ)`` and, when the parameter set has ``allocation.weights``, ``probability,
        cost-weighted (1σ)``.
    """
    import pandas as pd
    bound = BU.bounds(p, "equal")
    eq, wt = sigmas(p, "equal"), sigmas(p, "weighted") if p.allocation_weights else None
    rows = []
    for k in SOURCES:
        label = (" ".join(spec.LABEL[k]) if k in spec.LABEL else f"{RR.ROWS[k][0]} {RR.ROWS[k][4]}")
        row = {"figure": label,
               "bound statistic (maximum / 1σ noise)": display(k, bound[k]),
               "probability, equal (1σ)": display(k, eq[k])}
        if wt is not None:
            row["probability, cost-weighted (1σ)"] = display(k, wt[k])
        rows.append(row)
    return pd.DataFrame(rows).set_index("figure")


def json_section(p: Parameters) -> dict:
    """The CLI JSON's ``budget.probability``: both allocations in the probability statistic.

    Parameters
    ----------
    p : Parameters
        The frozen parameter set (SI units).

    Returns
    -------
    dict
        ``statistic`` ("probability"), ``reading``, ``probability`` (0.95, 0.5 or None),
        ``limit_ratio`` (1 − margin − reserve), ``margin``, ``reserve`` [1], ``rule`` (in
        words), ``allocations``: per method ("equal", and "weighted" when the parameter set has
        ``allocation.weights``) ``worst_ratio`` (the worst radius per δr) [1],
        ``governing_flight`` (words), ``governing_time_s`` [s], ``axes_ratio`` ([σ₁, σ₂] per
        δr) [1], ``flights``, ``rounds``, ``sigma`` ({key: 1σ SI or None}, units as
        :func:`sigmas`), ``sigma_display`` and ``sigma_fraction`` (σ over its single-error σ) [1].
    """
    out = {"statistic": "probability", "reading": p.random_reading,
           "probability": PROBABILITY[p.random_reading],
           "limit_ratio": 1.0 - p.margin - p.reserve, "margin": p.margin, "reserve": p.reserve,
           "rule": "radius of the reading's probability of the 2-D Gaussian of covariance "
                   "sum_i sigma_i^2 * M_i(f, t) <= (1 - margin - reserve) * delta_r for every flight f "
                   "and time t", "allocations": {}}
    for method in ("equal", "weighted") if p.allocation_weights else ("equal",):
        a = allocate(p, method)
        s = sigmas(p, method)
        out["allocations"][method] = {
            "worst_ratio": a.worst, "governing_flight": a.governing.describe(),
            "governing_time_s": a.governing_time, "axes_ratio": list(a.axes),
            "flights": a.flights, "rounds": a.rounds,
            "sigma": {k: (s[k] if math.isfinite(s[k]) else None) for k in SOURCES},
            "sigma_display": {k: display(k, s[k]) for k in SOURCES},
            "sigma_fraction": {k: a.fraction(k) for k in SOURCES}}
    return out


# --------------------------------------------------------------------------
# a product in the probability statistic
# --------------------------------------------------------------------------

#: how a datasheet figure of each statistic enters as a 1σ over the population
AS_SIGMA = {"1 sigma": "its 1σ", "typical": "a typical figure, taken as its 1σ",
            "maximum": "a maximum, taken as its 1σ (its distribution is not stated: on the safe side)",
            "limit": "a limit, taken as its 1σ (its distribution is not stated: on the safe side)",
            "not stated": "a figure of unstated statistic, taken as its 1σ",
            "": "the typed figure, as its 1σ"}


@dataclass(frozen=True)
class ProductReading:
    """One unit's figures in the probability statistic: every source a 1σ, the worst
    radius of the reading's probability over the searched flights of the envelope."""

    name: str
    sigmas: tuple              # (key, σ SI) of every source, SOURCES order (0: none)
    how: tuple                 # (key, how the σ was taken) of every source given
    missing: tuple             # rows the verdict needs and the datasheet does not give (at 0)
    beyond: tuple              # rows beyond the linear model (taken at its edge)
    ratio: float               # worst radius / δr
    governing: object          # the flight of the worst radius
    time: float                # [s] of the worst radius
    limit: float               # 1 − margin − reserve
    reading: str
    shares: tuple = ()         # (key, share of the covariance's trace there), largest first

    @property
    def meets(self) -> bool | None:
        """Within the limit with every figure given; fails above it; else cannot say."""
        if self.ratio > self.limit:
            return False
        return None if (self.missing or self.beyond) else True


@lru_cache(maxsize=4)
def _all_columns(norm: Parameters, h: str) -> Columns:
    return columns(BU.envelope_terms(norm, h), norm)


def product_sigmas(v, p: Parameters) -> tuple[dict, dict, tuple]:
    """The 1σ of every source of a bound verdict's figures (``verdict.Verdict``).

    A turn-on bias and the errors at the loss are the aided filter's residual 1σ;
    a Gauss–Markov row its σ = 1.076·B; any other figure its value, read by its
    statistic (:data:`AS_SIGMA`); a figure beyond the linear model
    (:func:`verdict.model_edge`) is taken at its edge.

    Parameters
    ----------
    v : verdict.Verdict
        A product's bound verdict: its ``judged`` figures and its ``achieved`` state at the
        loss (None: no aided phase, the errors at the loss zero).
    p : Parameters
        The frozen parameter set (SI units): the linear model's edges (outage, gravity).

    Returns
    -------
    tuple
        ``(sig, how, beyond)``: ``sig`` ``{key: σ}`` for every source of :data:`SOURCES`, SI
        (units as :func:`sigmas`; 0 for a figure not given or not used); ``how`` ``{key:
        words}``, how each σ given was taken; ``beyond`` the keys taken at the model's edge.
    """
    from . import filter_figures as FF
    from . import verdict as V
    ach = v.achieved
    sig, how, beyond = {}, {}, []
    for k in SOURCES:
        if k in V.INITIAL_KEYS:
            sig[k] = ach.sigma[k] if ach else 0.0
            how[k] = "the aided filter's 1σ at the loss" if ach else "no aided phase: zero"
            continue
        j = v.judged[k]
        if not j.used or j.value is None:
            sig[k] = 0.0
            continue
        if k in V.BIAS_ROWS and j.kind in FF.TURN_ON and ach:
            s, what = ach.sigma[k], f"a turn-on bias ({j.kind}): the aided filter's residual 1σ"
        elif j.model_value is not None:
            s, what = j.model_value, j.model_note
        else:
            s, what = j.value, AS_SIGMA.get(j.statistic, AS_SIGMA["not stated"])
        edge = V.model_edge(k, p)
        if s > edge:
            s, what = edge, what + "; beyond the linear model, taken at its edge"
            beyond.append(k)
        sig[k], how[k] = float(s), what
    return sig, how, tuple(beyond)


def radius_of(sig: dict, p: Parameters, horizon: str | None = None):
    """The worst radius of the reading's probability over the searched flights for the 1σ ``sig``.

    Over the enumerated flights of the envelope (:func:`budget.envelope_terms`, at the search
    step :data:`envelope.DT`; no refinement) and ``p.random_reading``.

    Parameters
    ----------
    sig : dict
        ``{source: 1σ}``, SI (units as :func:`sigmas`); a source left out, or not finite,
        counts as zero.
    p : Parameters
        The frozen parameter set (SI units).
    horizon : str or None
        The reading of "within δr": "outage" or "worst"; None: ``p.horizon``.

    Returns
    -------
    tuple
        ``(ratio, flight, time, shares)``: the worst radius per δr [1], the envelope.Flight and
        the time [s after the loss of GNSS] of it, and ``shares`` ((key, share [1]), ...), each
        source's part of the covariance's trace there, largest first.
    """
    h = horizon or p.horizon
    norm = _norm(p)
    peak = _peak_unit(norm, h)
    y = np.array([(sig.get(k, 0.0) * peak[i] / p.delta_r) ** 2 if math.isfinite(sig.get(k, 0.0))
                  else 0.0 for i, k in enumerate(SOURCES)])
    cols = _all_columns(norm, h)
    R = radius(cols.cov(y), p.random_reading)
    j = int(np.argmax(R))
    k = int(np.searchsorted(cols.starts, j, side="right") - 1)
    trace = y * (cols.M[:, j, 0] + cols.M[:, j, 2])
    shares = sorted(((key, float(v / trace.sum())) for key, v in zip(SOURCES, trace) if v > 0),
                    key=lambda kv: -kv[1]) if trace.sum() > 0 else []
    return float(R[j]), cols.flights[k].flight, float(cols.times[j]), tuple(shares)


def for_verdict(v, p: Parameters) -> ProductReading:
    """A bound verdict's product (``verdict.Verdict``) in the probability statistic.

    Parameters
    ----------
    v : verdict.Verdict
        A product's bound verdict (:func:`product_sigmas` reads its figures).
    p : Parameters
        The frozen parameter set (SI units).

    Returns
    -------
    ProductReading
        ``name``; ``sigmas`` ((key, σ SI), ...) of every source (units as :func:`sigmas`),
        ``how`` ((key, words), ...), ``missing`` (rows the verdict needs and the datasheet does
        not give, at 0) and ``beyond`` (rows taken at the model's edge); ``ratio`` the worst
        radius per δr [1], ``governing`` (envelope.Flight) and ``time`` [s] of it; ``limit``
        = 1 − margin − reserve [1]; ``reading``; ``shares`` ((key, share [1]), ..., largest
        first); ``meets`` True, False or None (cannot say).
    """
    sig, how, beyond = product_sigmas(v, p)
    ratio, flight, t, shares = radius_of(sig, p)
    return ProductReading(v.name, tuple(sig.items()), tuple(how.items()), tuple(v.missing), beyond,
                          ratio, flight, t, 1.0 - p.margin - p.reserve, p.random_reading, shares)
