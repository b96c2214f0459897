"""The unit's requirement in the probability statistic (``requirement.statistic``).

In the probability reading every error of the unit is a random variable: a
turn-on bias, scale factor or misalignment is a random constant over the
supplier's population (independent per axis, zero mean, its 1σ the figure);
the four noise rows are processes (their per-axis σ_r(t) from
:mod:`derivations.specification.random_rows`); the errors the aided filter
leaves at the loss (heading, velocity) are random with their 1σ. They are
independent, so the horizontal position error δr(f, t) of a unit drawn from
the population, on flight f at time t of the outage, is a zero-mean 2-D
Gaussian whose covariance is linear in each source's variance:

    C(f, t) = Σᵢ σᵢ² · Σ_{a ∈ i} Eₐ(f, t) Eₐ(f, t)ᵀ  +  Σₖ σₖ² · uₖ(t)² · I

with Eₐ the envelope's per-unit response of axis a (the rows
:func:`derivations.specification.budget.terms` reads) and uₖ the noise rows'
per-axis σ per unit figure. The requirement is that the probability of
|δr| ≤ δr is at least that of ``random.probability_reading`` (R95: 0.95, CEP:
0.5) at every time of every flight; ``1sigma-per-axis`` reads it as the
largest axis' σ within δr. The radius of that probability for a Gaussian of
unequal axes σ₁ ≥ σ₂ is R = σ₁·g(σ₂/σ₁), g computed here exactly (quadrature
and root finding, :func:`radius_factor_exact`), tabulated for speed
(:func:`radius_factor`, within 1e-7 of the exact value, tested) — no circular
approximation.

The allocation is over the variances (the covariance is linear in each σᵢ²).
The single-error σ of a source is the one at which it alone reaches
L = (1 − margin − reserve)·δr at its worst flight and time:

* ``equal``: every source at the same fraction λ of its single-error
  *variance*, λ the largest for which the worst radius over the envelope is L
  (exact: R scales as √λ);
* ``weighted``: the declared cost model — tightening figure i by one decade
  costs wᵢ (``allocation.weights``, relative costs; ``random`` for each of the
  four noise rows) — minimised, i.e. Σ wᵢ·log σᵢ maximised, subject to the
  radius ≤ L at every time of every flight (scipy's SLSQP on the worst
  columns found so far, cutting planes as the bound statistic's linear
  programme), then scaled so the worst radius is L exactly.

Both end on the searched flights (the enumerated envelope) and the governing
flight refined as the published bounds are.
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
    """g: the radius of probability ``prob`` of N(0, diag(1, ratio²)) (0 ≤ ratio ≤ 1),
    by root finding on :func:`probability_within`."""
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
    """g(ratio) from the table (vectorised)."""
    return _table(float(prob))(np.clip(np.asarray(ratio, dtype=float), 0.0, 1.0))


def radius(cov: np.ndarray, reading: str) -> np.ndarray:
    """The radius of the reading's probability for covariances ``cov`` (..., 3) =
    (C_xx, C_xy, C_yy): σ₁·g(σ₂/σ₁), σ₁ ≥ σ₂ the axes' σ."""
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
    """:func:`radius` of one covariance by quadrature and root finding (no table)."""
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
    """The sources' covariances along the flights' terms (``budget.terms``)."""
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
    """The probability allocation (cached in the process and on disk)."""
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
    """The allocated 1σ of every source, SI (the probability statistic's limits)."""
    a = allocate(p, method, horizon)
    out = {}
    for i, k in enumerate(SOURCES):
        pk = a.peak_unit[i]
        out[k] = math.sqrt(a.y[i]) * p.delta_r / pk if pk > 0 else math.inf
    return out


def single_sigmas(p: Parameters, horizon: str | None = None) -> dict:
    """Each source's single-error 1σ (alone at (1 − m − reserve)·δr), SI."""
    a = allocate(p, "equal", horizon)
    return {k: (math.sqrt(a.y_single[i]) * p.delta_r / a.peak_unit[i] if a.peak_unit[i] > 0
                else math.inf) for i, k in enumerate(SOURCES)}


def display(key: str, value: float) -> str:
    return RR.display(key, value) if key in BU.RANDOM_KEYS else spec.display(key, value)


def comparison(p: Parameters):
    """The limits in both statistics side by side (display strings): the bound
    statistic's equal allocation (the current one), the probability statistic's
    equal and cost-weighted ones, per source."""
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
    """The CLI JSON's ``budget.probability``: both allocations in the probability statistic."""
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
    """The 1σ of every source of a bound verdict's figures (``verdict.Verdict``):
    ``({key: σ SI}, {key: how}, beyond)``. A turn-on bias and the errors at the loss
    are the aided filter's residual 1σ; a Gauss–Markov row its σ = 1.076·B; any other
    figure its value, read by its statistic (:data:`AS_SIGMA`)."""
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
    """The worst radius of the reading's probability over the searched flights for the
    1σ ``sig`` ({source: SI}): ``(ratio to δr, flight, time [s], shares)``, the shares
    each source's part of the covariance's trace there, largest first."""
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
    """A bound verdict's product (``verdict.Verdict``) in the probability statistic."""
    sig, how, beyond = product_sigmas(v, p)
    ratio, flight, t, shares = radius_of(sig, p)
    return ProductReading(v.name, tuple(sig.items()), tuple(how.items()), tuple(v.missing), beyond,
                          ratio, flight, t, 1.0 - p.margin - p.reserve, p.random_reading, shares)
