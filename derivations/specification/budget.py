"""The unit's joint budget in the bound statistic: every error at once, within δr.

The limits that hold *together* (each single-error bound, :func:`spec.bound`, spends all of
δr alone): :func:`allocate` (a :class:`JointAllocation`: the fraction xᵢ of each deterministic
row's single-error bound, z of each random row's), :func:`bounds` (the allocated limits),
:func:`conservative` and :func:`conservative_bounds` (the triangle inequality's), the
trade-off (:func:`tradeoff`, :func:`plot_tradeoff`), the tables (:func:`table`,
:func:`signable_table`), the CLI JSON (:func:`json_section`, :func:`json_extra`,
:func:`initial_json`); below them the exact worst direction (:func:`support`) and the
constraint terms of a flight (:func:`terms`, :func:`terms_of`, :func:`envelope_terms`).

Key facts: the bound statistic. The deterministic rows (:data:`KEYS`: the six sensor rows,
then the two errors left at the loss) are limits "maximum, each axis, either sign", taken at
their worst signs; the four random rows (:data:`RANDOM_KEYS`) are 1σ per axis, read at k·σ of
``random.probability_reading``; all of them together stay within (1 − margin)·δr at every
time of every flight of the envelope (the margin covers the total). The reserve is not spent
here (the bound statistic's maxima hold over the declared conditions). Values SI (m, s, rad,
m/s, m/s²); a reading h is "outage" or "worst". Nothing here prints.

The method in detail: docs/modules/specification_budget.md.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import lru_cache

import numba
import numpy as np

from ..common.cache import disk_cache
from . import envelope as E
from . import initial_errors as IE
from . import random_rows as RR
from . import spec
from .params import ParameterError, Parameters

ROW_KEYS = spec.ROW_KEYS
#: every deterministic row of the joint budget: the six sensor rows, then the errors
#: left at the loss (:mod:`derivations.specification.initial_errors`)
KEYS = spec.BUDGET_KEYS
RANDOM_KEYS = RR.ROW_KEYS
METHODS = ("equal", "weighted")
#: row key -> (pyins sensor, pyins error kind)
KIND = {"gyro.drift": ("gyro", "bias"), "gyro.scale_factor": ("gyro", "scale"),
        "gyro.misalignment": ("gyro", "misalignment"), "accel.bias": ("accel", "bias"),
        "accel.scale_factor": ("accel", "scale"), "accel.misalignment": ("accel", "misalignment")}
#: a cut counts as violated above 1 + this (what is left is covered by the pull-back below)
TOL = 1e-6
#: the refinement of the governing joint flight stops when the refined flight
#: exceeds the limit by less than this; the allocation is then pulled back
#: towards the conservative one (which holds on every flight) to cover it
REFINE_TOL = 1e-4
#: most cuts added per flight and round (the most violated times)
CUTS_PER_FLIGHT = 3
MAX_ROUNDS = 60
#: the flights refined in each round of the refinement: the governing joint flight and
#: the next largest of the enumerated ones (a flight second on the grid can be first
#: between its grid points: at a random envelope, refining the governing flight alone
#: left the allocation 0.1 % to 0.7 % over (1 − m)·δr on a neighbour's refinement)
REFINE_FLIGHTS = 8
#: the refinement of the joint flights compares loads to this many significant digits
#: (envelope.refine_flight): the joint load sums every axis, in another order in the
#: page (allocation.js), and differs from it in the twelfth digit; at ten, the
#: searches of a worst-reading envelope parted there and refined to loads 1e-5 apart
JOINT_COMPARE_DIGITS = 8
#: the first cut of each row is at the first column within this of its largest
#: (mirror flights tie but for rounding: the first, not the last bit, chooses)
CUT_TIE = 1e-9


# --------------------------------------------------------------------------
# the exact worst direction: the support function of a sum of ± vectors
# --------------------------------------------------------------------------

def _first_arc(C: np.ndarray):
    """The order in which the directions cross the normals of the vectors ``C``
    (n, T, 2), and the signs sₐ = sign(Cₐ·u) on the first arc: ``(order (n, T),
    s0 (n, T))`` (a zero sign counts as +1)."""
    # the normals' angles, folded into [0, π), in the order the directions cross them
    breaks = np.mod(np.arctan2(C[..., 1], C[..., 0]) + 0.5 * math.pi, math.pi)
    order = np.argsort(breaks, axis=0)
    b = np.take_along_axis(breaks, order, axis=0)
    # the first arc: from the last normal (one half turn back) to the first
    mid = 0.5 * (b[-1] - math.pi + b[0])
    u0 = np.stack([np.cos(mid), np.sin(mid)], axis=-1)                     # (T, 2)
    s0 = np.sign(np.einsum("atc,tc->at", C, u0))
    s0[s0 == 0] = 1.0
    return order, s0


#: the worst direction is the first arc (in crossing order) within this of the
#: longest: two arcs can tie but for rounding (the velocity row's two axes, each the
#: other turned by a right angle), and the direction of a cut must not hang on the
#: last bit; the value is the longest's
ARC_TIE = 1e-9


def _best_arc(V: np.ndarray):
    """The longest of the arcs' sums ``V`` (n, T, 2) at every time: ``(value (T,),
    its direction u (T, 2), the arc's index k (T,))``; u = (1, 0) where it is zero.
    The direction and k are the first arc's within :data:`ARC_TIE` of the longest.
    The array form of the rule: the package runs the compiled :func:`_arc_sums`,
    which tests/test_budget.py holds equal to it."""
    norm = np.hypot(V[..., 0], V[..., 1])
    value = norm.max(axis=0)
    k = np.argmax(norm >= (1 - ARC_TIE) * value[None, :], axis=0)
    idx = np.arange(V.shape[1])
    v = V[k, idx]
    chosen = norm[k, idx]
    with np.errstate(invalid="ignore", divide="ignore"):
        u = np.where(chosen[:, None] > 0, v / chosen[:, None], np.array([1.0, 0.0]))
    return value, u, k


def support(C: np.ndarray):
    """max over unit u of Σₐ |Cₐ(t)·u|, exactly, at every time.

    On the half circle of directions (u and −u give the same sum) the sign pattern
    sₐ = sign(Cₐ·u) changes only where u crosses the normal of some Cₐ, once per
    axis: n arcs. On each arc the sum is v·u with v = Σₐ sₐ Cₐ, and the largest
    |Σ ± Cₐ| over all 2ⁿ sign patterns is reached by the pattern of the arc that
    contains its own direction (flipping any sign of it would lengthen it
    otherwise), so the maximum is the largest |v| over the arcs. Walking the arcs
    in order flips one axis at a time, so the n vectors v are one cumulative sum
    (one compiled pass, :func:`_arc_sums`).

    Parameters
    ----------
    C : np.ndarray
        (n, T, 2) vectors: n axes at T times, their horizontal (N1, E1) components of the
        level frame, in any one unit (per-unit responses [m per SI unit], normalised ones [1]).

    Returns
    -------
    tuple
        ``(value, u, signs)``: ``value`` (T,) the largest length |Σₐ sₐ Cₐ(t)|, in the unit of
        ``C``; ``u`` (T, 2) the worst unit direction in (N1, E1) ((1, 0) where the value is
        zero); ``signs`` (n, T) the worst signs sₐ = ±1 of the axes.
    """
    C = np.asarray(C, dtype=float)
    n, T, _ = C.shape
    order, s0 = _first_arc(C)
    Cs = np.take_along_axis(C, order[..., None], axis=0)                  # axes in crossing order
    ss = np.take_along_axis(s0, order, axis=0)
    steps = -2.0 * ss[..., None] * Cs                                     # crossing flips that axis
    # the arcs' sums V₀ = Σ s0ₐ Cₐ, Vₖ = V₀ + Σ_{j<k} stepsⱼ and the longest (_best_arc),
    # in one compiled pass (_arc_sums, unit scales)
    value, u, k = _arc_sums(C, s0, order, steps, np.ones(n), ARC_TIE)
    # the signs of the winning arc: s0 with the first k axes (in crossing order) flipped
    flipped = np.arange(n)[:, None] < k[None, :]                          # (n, T), crossing order
    sorted_signs = np.where(flipped, -ss, ss)
    signs = np.empty_like(sorted_signs)
    np.put_along_axis(signs, order, sorted_signs, axis=0)
    return value, u, signs


@numba.njit(cache=True, nogil=True)
def _arc_sums(C, s0, order, steps, x, tie):
    """:meth:`SortedSupport.value`'s loop: ``C`` (n, T, 2), ``s0`` (n, T) the
    first arc's signs, ``order`` (n, T) the crossing order, ``steps`` (n, T, 2)
    the flips in crossing order per unit scale, ``x`` (n,) the scales, ``tie``
    :data:`ARC_TIE`. Returns (value (T,), u (T, 2), k (T,)), as :func:`_best_arc` of the
    arcs' sums V₀ = Σₐ s0ₐ xₐ Cₐ, Vₖ = V₀ + Σ_{j<k} x_{order j} stepsⱼ."""
    n, T, _ = C.shape
    value = np.empty(T)
    u = np.empty((T, 2))
    arc = np.empty(T, dtype=np.int64)
    vx = np.empty(n)
    vy = np.empty(n)
    norm = np.empty(n)
    for t in range(T):
        bx = 0.0
        by = 0.0
        for a in range(n):
            bx += s0[a, t] * (C[a, t, 0] * x[a])
            by += s0[a, t] * (C[a, t, 1] * x[a])
        cx = 0.0
        cy = 0.0
        top = 0.0
        for k in range(n):
            if k > 0:
                j = order[k - 1, t]
                cx += steps[k - 1, t, 0] * x[j]
                cy += steps[k - 1, t, 1] * x[j]
            vx[k] = bx + cx
            vy[k] = by + cy
            norm[k] = vx[k] * vx[k] + vy[k] * vy[k]
            if norm[k] > top:
                top = norm[k]
        # the lengths (hypot, as _best_arc) of the arcs near the longest only: an arc
        # whose square is under (1 − 4·tie) of the largest is shorter than (1 − tie)
        # of the longest by far more than rounding
        best = 0.0
        for k in range(n):
            if norm[k] >= (1 - 4 * tie) * top:
                norm[k] = math.hypot(vx[k], vy[k])
                if norm[k] > best:
                    best = norm[k]
            else:
                norm[k] = -1.0
        k = 0
        while norm[k] < (1 - tie) * best:
            k += 1
        value[t] = best
        arc[t] = k
        if norm[k] > 0:
            u[t, 0] = vx[k] / norm[k]
            u[t, 1] = vy[k] / norm[k]
        else:
            u[t, 0] = 1.0
            u[t, 1] = 0.0
    return value, u, arc


class SortedSupport:
    """:func:`support` of ``C`` scaled per axis, for many scalings of the same ``C``.

    A positive scale xₐ of each vector does not move its normal, so the order in
    which the directions cross the normals, the first arc's signs and the sorted
    vectors are the same for every scaling: they are computed once here, and each
    :meth:`value` call does only the scaled sums (a multiply, one einsum, one
    cumulative sum). :meth:`value` equals ``support(C * x[:, None, None])``
    (value and direction u) for every x ≥ 0, to rounding (tested on the book's
    flights: equal to the last bit in all but about one column in 10⁵, and
    there within 2e-16 relative). Where it is not bit-equal, the normals of
    two axes lie within an ulp of each other, and scaling an axis moves its
    normal's computed angle by an ulp, so :func:`support` crosses the two in
    the other order and sums the same vectors in another order. An axis scaled
    to zero moves the first arc itself, so :class:`Batch` hands such a scaling
    (the first cuts) to :func:`support`.
    """

    def __init__(self, C: np.ndarray):
        C = np.asarray(C, dtype=float)
        order, s0 = _first_arc(C)
        self.C = C
        self.order = order.astype(np.int16)                                   # (n, T)
        self.s0 = s0.astype(np.int8)                                          # (n, T)
        # the crossing flips each axis: −2·sₐ·Cₐ, in crossing order, per unit scale
        self.steps = -2.0 * np.take_along_axis(s0, order, axis=0)[..., None] * \
            np.take_along_axis(C, order[..., None], axis=0)                   # (n, T, 2)

    def value(self, x: np.ndarray):
        """``support(C · x)``'s value (T,) and direction u (T, 2), for x (n,) ≥ 0 per axis.

        One pass of :func:`_arc_sums` over the columns (compiled): the arcs' sums
        as :func:`support` forms them (the first arc's sum, then that sum plus the
        cumulative flips), the longest and the first within :data:`ARC_TIE` of it,
        without the (n, T, 2) temporaries of the array form, which took 0.35 s a
        call on the envelope's 2·10⁵ columns (benchmarks/bench_stages.py)."""
        return _arc_sums(self.C, self.s0, self.order, self.steps, np.ascontiguousarray(x, dtype=float),
                         ARC_TIE)[:2]


# --------------------------------------------------------------------------
# the terms of the constraint along one flight
# --------------------------------------------------------------------------

def _held(series: np.ndarray, t: np.ndarray, t_hold: float) -> np.ndarray:
    """series(min(t, t_hold)) along the time axis (-2)."""
    k = int(np.searchsorted(t, t_hold - 1e-9))
    k = min(k, len(t) - 1)
    out = np.array(series, copy=True)
    out[..., k:, :] = series[..., k:k + 1, :]
    return out


@dataclass
class Terms:
    """The normalised constraint terms of one flight over its window."""

    flight: object
    time: np.ndarray            # (T,) [s], the window's times
    E: np.ndarray               # (27, T, 2) Êₐ: per-unit response / the row's peak
    rows: np.ndarray            # (27,) index of each axis' row in KEYS
    r: np.ndarray               # (T,) random term per unit z: ρ(t)/(1 − m)

    def w(self, t_index, u) -> np.ndarray:
        """wᵢ(f, t, u) for every row at one time and direction: (8,), KEYS order."""
        proj = np.abs(self.E[:, t_index, :] @ u)
        return np.bincount(self.rows, weights=proj, minlength=len(KEYS))

    def load(self, x: np.ndarray, z: float):
        """Σᵢ xᵢ wᵢ(t, u*) + z r(t) at every time, with the worst u*: (g, u, signs)."""
        value, u, signs = support(self.E * x[self.rows][:, None, None])
        return value + z * self.r, u, signs

    def peak(self, x: np.ndarray, z: float):
        """(g, u) of :meth:`load` without the signs: the cutting planes ask this of
        the same flight every round, so its normals are sorted once
        (:class:`SortedSupport`; a row at zero goes to :func:`support`)."""
        scale = np.abs(np.asarray(x, dtype=float))[self.rows]
        if not np.all(scale > 0):
            return self.load(x, z)[:2]
        if getattr(self, "_sorted", None) is None:
            self._sorted = SortedSupport(self.E)
        value, u = self._sorted.value(scale)
        return value + z * self.r, u


class Batch:
    """The terms of many flights side by side (time columns concatenated), so the
    exact oracle runs over all of them in a few array operations."""

    #: time columns per chunk of :func:`support` (bounds the temporary arrays)
    CHUNK = 8192

    def __init__(self, items: list):
        self.items = list(items)
        self.E = np.concatenate([tm.E for tm in self.items], axis=1)
        self.r = np.concatenate([tm.r for tm in self.items])
        self.rows = self.items[0].rows
        sizes = [len(tm.time) for tm in self.items]
        self.starts = np.concatenate([[0], np.cumsum(sizes)[:-1]]).astype(int)
        self.sizes = np.array(sizes)
        N = self.E.shape[1]
        # the sign structure of every column, once (the cutting planes call load many times)
        self.chunks = [(a, min(N, a + self.CHUNK), SortedSupport(self.E[:, a:min(N, a + self.CHUNK)]))
                       for a in range(0, N, self.CHUNK)]

    def load(self, x: np.ndarray, z: float):
        """Σᵢ xᵢ wᵢ(t, u*) + z·r(t) at every column, with the worst u*: (g, u)."""
        # |xₐ Cₐ·u| = |xₐ|·|Cₐ·u|: the support of C scaled by x is that of C scaled by |x|
        scale = np.abs(np.asarray(x, dtype=float))[self.rows]
        N = self.E.shape[1]
        g = np.empty(N)
        u = np.empty((N, 2))
        if np.all(scale > 0):
            for a, b, sup in self.chunks:
                g[a:b], u[a:b] = sup.value(scale)
        else:       # a row at zero (the first cuts): its normals are not C's
            # an axis scaled to zero adds nothing to any sum (|0·Cₐ·u| = 0): the
            # support is that of the other axes alone (all zero: 0, with u = (1, 0))
            live = scale > 0
            if not live.any():
                g[:], u[:] = 0.0, (1.0, 0.0)
            else:
                for a, b, _ in self.chunks:
                    g[a:b], u[a:b], _ = support(self.E[live, a:b] * scale[live][:, None, None])
        return g + z * self.r, u

    def worst(self, x: np.ndarray, z: float, k: int = 1):
        """Per flight: (its largest load, the column indices of its k largest, u)."""
        g, u = self.load(x, z)
        peaks = np.maximum.reduceat(g, self.starts)
        tops = []
        for i, (s, n) in enumerate(zip(self.starts, self.sizes)):
            seg = g[s:s + n]
            order = np.argsort(seg)[::-1][:k] if k > 1 else [int(np.argmax(seg))]
            tops.append([s + int(j) for j in order])
        return peaks, tops, u

    def cut(self, col: int, u) -> tuple[np.ndarray, float]:
        """The cut (wᵢ at column ``col`` and direction ``u``, r there)."""
        proj = np.abs(self.E[:, col, :] @ u)
        return np.bincount(self.rows, weights=proj, minlength=len(KEYS)), float(self.r[col])


def _peaks_per_unit(p: Parameters, h: str) -> np.ndarray:
    """Each row's largest peak alone over the envelope, per unit error: KEYS order."""
    eb = E.envelope_bounds(p)
    ib = IE.envelope_bounds(p)
    return np.array([eb[(k, h)].peak_per_unit for k in ROW_KEYS]
                    + [ib[(k, h)].peak_per_unit for k in IE.ROW_KEYS])


#: the step [s] at which ρ(t) is evaluated, then interpolated (it is smooth:
#: linear interpolation is good to about 1e-5 relative where it matters)
RHO_STEP = 5.0


@lru_cache(maxsize=32)
def _rho_table(p: Parameters) -> tuple:
    """ρ on [0, t_out] every :data:`RHO_STEP` s (and at t_out): (times, values)."""
    coarse = np.unique(np.append(np.arange(0.0, p.outage, RHO_STEP), p.outage))
    k = RR.k_factor(p.random_reading)
    var = sum((RR.bound(key, p) * RR.unit_sigma(key, p, coarse)) ** 2 for key in RANDOM_KEYS)
    return coarse, k * np.sqrt(var) / p.delta_r


def random_shape(p: Parameters, times: np.ndarray) -> np.ndarray:
    """ρ(t): k·σ(t)/δr of the four random rows together, each at its single bound.

    Held at t_out beyond the outage (the random errors are read within it).
    At t_out it is √(Σⱼ 1) = 2 when every row peaks there. Each row's single bound
    is δr/(k·max σ_r), so ρ depends on neither δr nor k. Evaluated every
    :data:`RHO_STEP` s over [0, t_out] (and at t_out), interpolated linearly.

    Parameters
    ----------
    p : Parameters
        The frozen parameter set (SI units): the outage t_out, the Earth (R, g) and the
        random rows' correlation times are read.
    times : array_like
        Times after the loss of GNSS [s]; beyond t_out the value at t_out.

    Returns
    -------
    np.ndarray
        ρ at ``times`` (their shape), a ratio to δr [1].
    """
    coarse, values = _rho_table(replace(p, source=""))
    return np.interp(np.minimum(np.asarray(times, dtype=float), p.outage), coarse, values)


@lru_cache(maxsize=32)
def _rho_grid(p: Parameters, dt: float, n: int) -> np.ndarray:
    """ρ(k·dt) for k < n: every flight of the envelope is sampled on this grid."""
    return random_shape(p, np.arange(n) * dt)


def terms(f, p: Parameters, h: str, dt: float = E.DT) -> Terms:
    """The constraint terms of flight ``f`` in reading ``h``.

    The normalised per-unit responses Êₐ of the 27 axes and the random term r(t) of the
    constraint Σᵢ xᵢ·wᵢ(f, t, u) + z·r(t) ≤ 1 (docs/modules/specification_budget.md),
    over the reading's window: :func:`terms_of` of one flight.

    Parameters
    ----------
    f : envelope.Flight
        The flight: its manoeuvres from ``start`` [s after the loss of GNSS] at the initial
        speed [m/s].
    p : Parameters
        The frozen parameter set (SI units).
    h : str
        The reading of "within δr": "outage" (the window [0, t_out]) or "worst" (the paper's:
        up to the end of the last manoeuvre + T_S/2 + 120 s, the drift row held at t_out).
    dt : float
        The time step [s] (default :data:`envelope.DT`, 2 s).

    Returns
    -------
    Terms
        ``flight`` ``f``; ``time`` (T,) the window's times [s]; ``E`` (27, T, 2) the per-unit
        responses in (N1, E1), each divided by its row's peak per unit over the envelope [1];
        ``rows`` (27,) each axis' row (index in :data:`KEYS`); ``r`` (T,) the random term per
        unit z, ρ(t)/(1 − margin) [1].

    Raises
    ------
    RuntimeError
        When the reading's window is not the start of the flight.
    """
    return terms_of([f], p, h, dt)[0]


#: flights whose responses :func:`terms_of` computes in one array (about 30 MB of
#: forcing and spectra for 64 flights of the default outage)
TERMS_CHUNK = 64


def terms_of(flights, p: Parameters, h: str, dt: float = E.DT) -> list:
    """:func:`terms` of every flight of ``flights``, their responses computed together.

    Each flight is sampled up to the end of the reading's window only (δr
    there depends on the motion before it: the rest of the flight is not needed),
    the flights of a chunk (:data:`TERMS_CHUNK`) stacked (a shorter one continued by its own
    last sample, straight flight) and their forcing convolved in one FFT
    (:func:`envelope.sampled_rows`). Equal to :func:`envelope.response` cut to the
    window, to rounding (another transform length).

    Parameters
    ----------
    flights : iterable of envelope.Flight
        The flights.
    p : Parameters
        The frozen parameter set (SI units).
    h : str
        The reading of "within δr": "outage" (the window [0, t_out]) or "worst" (the paper's:
        up to the end of the last manoeuvre + T_S/2 + 120 s, the drift row held at t_out).
    dt : float
        The time step [s] (default :data:`envelope.DT`, 2 s).

    Returns
    -------
    list of Terms
        One per flight, in their order (fields as :func:`terms`'s: ``time`` [s], ``E`` [1],
        ``rows``, ``r`` [1]).

    Raises
    ------
    RuntimeError
        When a reading's window is not the start of its flight.
    """
    P = _peaks_per_unit(p, h)
    drift = KEYS.index("gyro.drift")
    prepared = []
    for f in flights:
        t, V, hd, roll, events = E._sample(f, p, dt)
        mask = E.Response(f, t, {}, events).masks(p)[h][1]
        n = int(np.count_nonzero(mask))
        if not np.all(mask[:n]):
            raise RuntimeError("the reading's window must be the start of the flight")
        prepared.append((f, t[:n], V[:n], hd[:n], roll[:n]))
    out = []
    for lo in range(0, len(prepared), TERMS_CHUNK):
        part = prepared[lo:lo + TERMS_CHUNK]
        width = max(len(t) for _, t, *_ in part)
        V, hd, roll = (np.stack([np.pad(item[k], (0, width - len(item[k])), mode="edge") for item in part])
                       for k in (2, 3, 4))
        rows = E.sampled_rows(V, hd, roll, p, dt, E.ROW_ERRORS)           # {key: (m, flights, width, 2)}
        for i, (f, t, *_) in enumerate(part):
            n = len(t)
            responses = {key: rows[key][:, i, :n] for key in E.ROW_KEYS}
            responses.update({key: e[:, :n] for key, e in IE.rows(f, p, dt).items()})
            blocks, index = [], []
            for j, key in enumerate(KEYS):
                e = responses[key]
                if j == drift and h == "worst":
                    e = _held(e, t, p.outage)
                blocks.append(e / P[j] if P[j] > 0 else np.zeros_like(e))
                index += [j] * e.shape[0]
            rho = _rho_grid(replace(p, source=""), float(dt), _grid_length(n))[:n]
            out.append(Terms(f, t, np.concatenate(blocks), np.array(index), rho / (1 - p.margin)))
    return out


def envelope_terms(p: Parameters, h: str, dt: float = E.DT) -> tuple:
    """:func:`terms_of` every flight of :func:`envelope.flights`, kept in the process.

    The allocations of both statistics, their Monte Carlos and the verdicts each ask
    them. The responses depend on the envelope's fields only (computed once for
    any δr, margin or random rows); the random term is ``p``'s. Shared: read them,
    do not write them.

    Parameters
    ----------
    p : Parameters
        The frozen parameter set (SI units).
    h : str
        The reading of "within δr": "outage" (the window [0, t_out]) or "worst" (the paper's:
        up to the end of the last manoeuvre + T_S/2 + 120 s, the drift row held at t_out).
    dt : float
        The time step [s] (default :data:`envelope.DT`, 2 s).

    Returns
    -------
    tuple of Terms
        One per flight of :func:`envelope.flights`, in its order (fields as :func:`terms`'s:
        ``time`` [s], ``E`` [1], ``rows``, ``r`` = ρ(t)/(1 − margin) with ``p``'s margin [1]).
    """
    unit = replace(E.without_unread(p), delta_r=1.0, margin=0.0, source="")
    q = replace(p, source="")
    return tuple(replace(tm, r=_rho_grid(q, float(dt), _grid_length(len(tm.time)))[:len(tm.time)]
                         / (1 - p.margin))
                 for tm in _envelope_terms(unit, h, float(dt)))


@lru_cache(maxsize=2)
def _envelope_terms(unit: Parameters, h: str, dt: float) -> tuple:
    return tuple(terms_of(E.flights(unit), unit, h, dt))


def _grid_length(n: int) -> int:
    """The next power of two: few distinct grids, each computed once."""
    return 1 << max(6, int(math.ceil(math.log2(n))))


# --------------------------------------------------------------------------
# the allocation
# --------------------------------------------------------------------------

def weights(p: Parameters, method: str | None = None) -> tuple[np.ndarray, float]:
    """The shape (equal: all 1) or the costs (weighted) of an allocation.

    Parameters
    ----------
    p : Parameters
        The frozen parameter set (SI units).
    method : str or None
        "equal" or "weighted"; None: ``p.allocation_method``.

    Returns
    -------
    tuple
        ``(a, a_r)``: ``a`` (8,) np.ndarray, one per deterministic row in :data:`KEYS` order
        (the six sensor rows, then ``initial.heading`` and ``initial.velocity``), and ``a_r``
        (float) for the random rows together: all 1 for "equal"; for "weighted" the relative
        costs of ``allocation.weights`` [1].

    Raises
    ------
    ParameterError
        When ``method`` is neither "equal" nor "weighted", or it is "weighted" and the
        parameter set has no ``allocation.weights``.
    """
    method = method or p.allocation_method
    if method not in METHODS:
        raise ParameterError(f"allocation.method: {method!r} is not allowed; use one of "
                             f"{', '.join(METHODS)}")
    if method == "equal":
        return np.ones(len(KEYS)), 1.0
    if not p.allocation_weights:
        raise ParameterError("allocation.weights: missing (the weighted allocation needs a weight "
                             "per row and one for the random rows)")
    w = dict(p.allocation_weights)
    return np.array([w[k] for k in KEYS]), float(w["random"])


def _rho_max(p: Parameters) -> float:
    """max over the outage of ρ(t) (the random rows' worst time)."""
    return float(np.max(_rho_table(replace(p, source=""))[1]))


def conservative(p: Parameters, method: str | None = None) -> tuple[np.ndarray, float]:
    """The triangle-inequality allocation of the method's shape.

    Each row alone at xᵢ stays within xᵢ·(1 − m)·δr on every flight at every
    time, the random rows at z within z·ρmax·δr, so Σᵢ xᵢ + z·ρmax/(1 − m) ≤ 1
    holds on every flight and every time whatever the signs: a proof that
    needs no search of joint flights, and leaves room. The fractions are λ times the
    method's shape (:func:`weights`), λ the largest for which the sum is 1.

    Parameters
    ----------
    p : Parameters
        The frozen parameter set (SI units).
    method : str or None
        "equal" or "weighted"; None: ``p.allocation_method``.

    Returns
    -------
    tuple
        ``(x, z)``: ``x`` (8,) np.ndarray, the fraction of each deterministic row's
        single-error bound in :data:`KEYS` order [1]; ``z`` (float) the fraction of each
        random row's single bound [1].

    Raises
    ------
    ParameterError
        As :func:`weights` (a bad method, or "weighted" without weights).
    """
    a, a_r = weights(p, method)
    lam = 1.0 / (a.sum() + a_r * _rho_max(p) / (1 - p.margin))
    return lam * a, lam * a_r


@dataclass(frozen=True)
class JointAllocation:
    """The unit's allocation and its governing joint flight (docs/modules/specification_budget.md)."""

    method: str
    horizon: str
    x: tuple                    # fraction of each single-error bound, KEYS order
    z: float                    # fraction of each random row's single bound
    x_conservative: tuple
    z_conservative: float
    peak: float                 # max over the searched flights of Σ xᵢwᵢ + z r (≤ 1)
    deterministic_peak: float   # max over flights and times of the deterministic part, / (1 − m)δr
    random_peak: float          # max over the window of z·r(t) (the random part, same unit)
    governing: object           # envelope.Flight of the joint worst case
    governing_time: float       # [s] after the loss of GNSS
    signs: tuple                # the worst joint signs of the 27 axes there
    direction: tuple            # the worst direction u there
    flights: int                # flights searched
    cuts: int                   # cutting planes used
    rounds: int                 # linear programmes solved
    rho: tuple                  # (times, ρ(t)) on the tradeoff grid
    tradeoff_det: tuple         # max over flights of the deterministic load at x = 1, per time

    def fraction(self, key: str) -> float:
        return self.x[KEYS.index(key)] if key in KEYS else self.z


def allocate(p: Parameters, method: str | None = None, horizon: str | None = None,
             dt: float = E.DT) -> JointAllocation:
    """The joint allocation (cached in the process and on disk).

    It depends on the envelope, the margin, the random rows' correlation times,
    the reading and the method, not on δr or k: the fractions scale every
    bound, which is proportional to δr. Cutting planes on the linear programme over
    every enumerated flight (HiGHS), then the governing joint flight and the next largest
    (:data:`REFINE_FLIGHTS` in all) refined and evaluated at :data:`envelope.FINE_DT`, the
    allocation pulled back towards the conservative one to cover the largest peak found.

    Parameters
    ----------
    p : Parameters
        The frozen parameter set (SI units).
    method : str or None
        "equal" or "weighted"; None: ``p.allocation_method``.
    horizon : str or None
        The reading of "within δr": "outage" or "worst"; None: ``p.horizon``.
    dt : float
        The time step of the search [s] (default :data:`envelope.DT`, 2 s).

    Returns
    -------
    JointAllocation
        ``method``, ``horizon``; ``x`` (8 floats, :data:`KEYS` order) and ``z``: the fractions
        of the deterministic rows' single-error bounds and of the random rows' single bounds
        [1]; ``x_conservative``, ``z_conservative`` (:func:`conservative`) [1]; ``peak``, the
        largest Σᵢ xᵢwᵢ + z·r over the searched flights (≤ 1), ``deterministic_peak`` and
        ``random_peak`` (max of z·r(t)) of its two parts, all per (1 − margin)·δr [1];
        ``governing`` (envelope.Flight) and ``governing_time`` [s after the loss of GNSS] of the
        joint worst case, ``signs`` (27 values ±1) and ``direction`` (unit vector in (N1, E1))
        there; ``flights`` (searched), ``cuts``, ``rounds`` (linear programmes solved);
        ``rho`` = (times [s], ρ(t) [1]) and ``tradeoff_det`` = (times [s], the largest
        deterministic load at x = 1 [1]) on the trade-off grid.

    Raises
    ------
    ParameterError
        As :func:`weights` (a bad method, or "weighted" without weights).
    RuntimeError
        When a linear programme fails or the cutting planes or the refinement do not converge.
    """
    method = method or p.allocation_method
    weights(p, method)                               # refuse a bad method early
    h = horizon or p.horizon
    keep = {"margin", "random_tau_gyro", "random_tau_accel", "allocation_weights"}
    norm = replace(p, **{name: getattr(Parameters, name) for name in E._NOT_IN_SEARCH
                         if name not in keep and hasattr(Parameters, name)}, delta_r=1.0)
    norm = replace(norm, allocation_weights=p.allocation_weights if method == "weighted" else ())
    # of the aided phase, the envelope reads the turn in which GNSS may be lost
    # (its flights that start in that turn): kept, as the single-error bounds keep it
    norm = replace(norm, aided=E.without_unread(p).aided)
    return _allocate_cached(norm, method, h, float(dt))


@lru_cache(maxsize=16)
def _allocate_cached(p, method, h, dt):
    return _allocate_disk(p, method, h, dt)


@disk_cache
def _allocate_disk(p: Parameters, method: str, h: str, dt: float) -> JointAllocation:
    return _allocate(p, method, h, dt)


def _solve(cuts_w, cuts_r, method, costs, x_lo, z_lo, active):
    """One linear programme on the cuts found so far: (x, z). A row no flight
    excites (``active`` False) is held at its conservative fraction (its bound
    is not limited by the envelope either way)."""
    from scipy.optimize import linprog
    n = len(KEYS)
    A = np.column_stack([np.asarray(cuts_w), np.asarray(cuts_r)])
    b = np.ones(len(cuts_r))
    if method == "equal":
        # x_i = z for every row: maximise z
        c = np.zeros(n + 1)
        c[-1] = -1.0
        A_eq = np.zeros((n, n + 1))
        A_eq[np.arange(n), np.arange(n)] = 1.0
        A_eq[:, -1] = -1.0
        res = linprog(c, A_ub=A, b_ub=b, A_eq=A_eq, b_eq=np.zeros(n),
                      bounds=[(0, None)] * (n + 1), method="highs")
    else:
        a, a_r = costs
        c = -np.concatenate([a, [a_r]])
        res = linprog(c, A_ub=A, b_ub=b,
                      bounds=[(lo, None if on else lo) for lo, on in zip(x_lo, active)] + [(z_lo, None)],
                      method="highs")
    if res.status != 0:
        raise RuntimeError(f"joint allocation: linprog failed ({res.message})")
    return res.x[:n], float(res.x[n])


def _allocate(p: Parameters, method: str, h: str, dt: float) -> JointAllocation:
    fl = E.flights(p)
    T = list(envelope_terms(p, h, dt))
    batch = Batch(T)
    x_lo, z_lo = conservative(p, method)
    costs = weights(p, method)
    active = _peaks_per_unit(p, h) > 0
    n = len(KEYS)
    cuts_w, cuts_r = [], []
    rounds = 0

    def add(tm, j, u):
        cuts_w.append(tm.w(j, u))
        cuts_r.append(float(tm.r[j]))

    def add_col(col, u):
        w, r = batch.cut(col, u)
        cuts_w.append(w)
        cuts_r.append(r)

    def worst(x, z, tm):
        g, u = tm.peak(x, z)
        order = np.argsort(g)[::-1][:CUTS_PER_FLIGHT]
        return float(g[order[0]]), order, u

    def converge():
        """Cutting planes over every flight until none is violated."""
        nonlocal rounds
        for _ in range(MAX_ROUNDS):
            rounds += 1
            x, z = _solve(cuts_w, cuts_r, method, costs, x_lo, z_lo, active)
            peaks, tops, u = batch.worst(x, z, CUTS_PER_FLIGHT)
            extra = [worst(x, z, tm) + (tm,) for tm in T[len(batch.items):]]
            violated = False
            for pk, cols in zip(peaks, tops):
                if pk > 1 + TOL:
                    violated = True
                    for c in cols:
                        add_col(c, u[c])
            for g, order, uu, tm in extra:
                if g > 1 + TOL:
                    violated = True
                    for j in order:
                        add(tm, int(j), uu[j])
            if not violated:
                return x, z
        raise RuntimeError("joint allocation: the cutting planes did not converge")

    # the first cuts: every row alone at its single-error bound, the random rows alone
    for i in range(n + 1):
        x0, z0 = np.zeros(n), 0.0
        if i < n:
            x0[i] = 1.0
        else:
            z0 = 1.0
        g, u = batch.load(x0, z0)
        c = int(np.flatnonzero(g >= (1 - CUT_TIE) * g.max())[0])
        if g[c] > 0:
            add_col(c, u[c])
    x, z = converge()

    def peak_all(x, z):
        return max([float(batch.worst(x, z)[0].max())] + [worst(x, z, tm)[0] for tm in T[len(batch.items):]])

    def start_top(g):
        return max(0.0, p.outage - E.duration(g, p)) if h == "outage" else max(0.0, p.outage - 1.0)

    def leaders(x, z):
        """The governing joint flight (the largest of the enumerated flights, or a
        refined one above it), then the largest others of the enumerated flights
        (REFINE_FLIGHTS in all, largest first, the first among equals): one pass of
        the oracle over the enumerated flights serves both."""
        peaks = batch.worst(x, z)[0]
        first = T[int(np.argmax(peaks))]
        best = worst(x, z, first)[0]
        for tm in T[len(batch.items):]:
            g = worst(x, z, tm)[0]
            if g > best:
                first, best = tm, g
        rest = [T[int(i)] for i in np.argsort(-peaks, kind="stable") if T[int(i)] is not first]
        return [first] + rest[:REFINE_FLIGHTS - 1]

    # the governing joint flight and the next largest, each refined as the published
    # bounds are (a cut on every refined flight above the limit), then at the fine
    # time step; the governing one's is the allocation's governing flight
    for _ in range(5):
        added = False
        for rank, tm0 in enumerate(leaders(x, z)):
            g0 = worst(x, z, tm0)[0]
            g_ref, f_ref = E.refine_flight(tm0.flight, p,
                                           lambda v: float(terms(v, p, h, dt).load(x, z)[0].max()),
                                           g0, start_top, JOINT_COMPARE_DIGITS)
            fine_ref = terms(f_ref, p, h, E.FINE_DT)
            if rank == 0:
                f, fine = f_ref, fine_ref
            candidates = [fine_ref] + ([terms(f_ref, p, h, dt)] if f_ref is not tm0.flight else [])
            for tm in candidates:
                g, order, u = worst(x, z, tm)
                if g > 1 + REFINE_TOL:
                    add(tm, int(order[0]), u[order[0]])
                    added = True
                T.append(tm)
        if not added:
            break
        x, z = converge()
    else:
        raise RuntimeError("joint allocation: the refined flights did not converge")
    # cover the largest peak found: pull back towards the conservative allocation
    # (the load is convex in the fractions, and the conservative one holds on
    # every flight), so every figure stays at least its conservative value
    peak = peak_all(x, z)
    if peak > 1.0:
        c_lo = peak_all(x_lo, z_lo)
        theta = (1.0 - c_lo) / (peak - c_lo)
        x, z = x_lo + theta * (x - x_lo), z_lo + theta * (z - z_lo)
        peak = peak_all(x, z)
    gf, uf, sf = fine.load(x, z)
    j = int(np.argmax(gf))
    extra = T[len(batch.items):] + [fine]
    det = max([float(batch.load(x, 0.0)[0].max())]
              + [float(support(tm.E * x[tm.rows][:, None, None])[0].max()) for tm in extra])
    t_end = p.outage if h == "outage" else max(float(tm.time[-1]) for tm in T)
    grid = np.linspace(0.0, t_end, 601)
    return JointAllocation(
        method, h, tuple(float(v) for v in x), float(z), tuple(float(v) for v in x_lo),
        float(z_lo), peak, det, float(z * np.max(fine.r)), f, float(fine.time[j]),
        tuple(float(s) for s in sf[:, j]), tuple(float(v) for v in uf[j]), len(fl),
        len(cuts_r), rounds, (tuple(grid), tuple(float(v) for v in random_shape(p, grid))),
        (tuple(grid), tuple(float(v) for v in _deterministic_envelope(batch, grid))))


def _deterministic_envelope(batch: Batch, grid):
    """max over the flights of the deterministic load at x = 1 (every row at its
    single-error bound), per time of ``grid`` (the trade-off curve's input)."""
    g = batch.load(np.ones(len(KEYS)), 0.0)[0]
    out = np.zeros(len(grid))
    for tm, s in zip(batch.items, batch.starts):
        seg = g[s:s + len(tm.time)]
        out = np.maximum(out, np.interp(grid, tm.time, seg, left=0.0, right=0.0))
    return out


def tradeoff(a: JointAllocation, p: Parameters, n: int = 41) -> pd.DataFrame:
    """The trade-off between the deterministic and the random part.

    For a fraction z of their single bounds given to the random rows, the
    largest uniform fraction λ of the single-error bounds the deterministic rows
    can take on the searched flights: λ(z) = minₜ (1 − z·r(t)) / D(t), D(t) the
    largest deterministic load at every single-error bound (all flights),
    r(t) = ρ(t)/(1 − margin).

    Parameters
    ----------
    a : JointAllocation
        An allocation of :func:`allocate` (its ``rho`` and ``tradeoff_det`` are read).
    p : Parameters
        The frozen parameter set (SI units) of the allocation (its margin is read).
    n : int
        The number of values of z, from 0 to 1/max r (default 41).

    Returns
    -------
    pandas.DataFrame
        Indexed by z [1]; columns ``lambda`` (λ [1], at least 0), ``deterministic share``
        ((1 − margin)·λ·max D) and ``random share`` (z·max ρ), the parts' peaks as ratios to δr.
    """
    import pandas as pd
    t, rho = (np.asarray(v) for v in a.rho)
    _, D = (np.asarray(v) for v in a.tradeoff_det)
    r = rho / (1 - p.margin)
    zmax = 1.0 / r.max()
    rows = []
    for zz in np.linspace(0.0, zmax, n):
        with np.errstate(divide="ignore"):
            lam = float(np.min(np.where(D > 0, (1 - zz * r) / np.where(D > 0, D, 1.0), np.inf)))
        lam = max(lam, 0.0)
        rows.append({"z": zz, "lambda": lam,
                     "deterministic share": (1 - p.margin) * lam * D.max(),
                     "random share": zz * rho.max()})
    return pd.DataFrame(rows).set_index("z")


def every_error_alone_peak(a: JointAllocation, p: Parameters) -> float:
    """The peak of a unit with every error at its single-error bound, per δr.

    (|deterministic| + k·σ)/δr, at the worst time, of a unit with every error at
    its *single-error* bound (each of which spends all of δr alone), on the searched
    flights: what signing the single-error bounds would allow.

    Parameters
    ----------
    a : JointAllocation
        An allocation of :func:`allocate` (its ``rho`` and ``tradeoff_det`` are read).
    p : Parameters
        The frozen parameter set (SI units) of the allocation (its margin is read).

    Returns
    -------
    float
        max over t of (1 − margin)·D(t) + ρ(t), a ratio to δr [1].
    """
    _, rho = (np.asarray(v) for v in a.rho)
    _, D = (np.asarray(v) for v in a.tradeoff_det)
    return float(np.max((1 - p.margin) * D + rho))


def plot_tradeoff(a: JointAllocation, p: Parameters):
    """λ (deterministic) against z (random): the trade-off of :func:`tradeoff`.

    The joint optimum over the searched flights, the published point (equal
    fractions), the conservative line and its point.

    Parameters
    ----------
    a : JointAllocation
        An allocation of :func:`allocate` (its ``rho`` and ``tradeoff_det`` are read).
    p : Parameters
        The frozen parameter set (SI units) of the allocation (its margin is read).

    Returns
    -------
    matplotlib.figure.Figure
        The figure (one axes: z [1] across, λ [1] up).
    """
    import matplotlib.pyplot as plt
    df = tradeoff(a, p)
    fig, ax = plt.subplots(figsize=(6.4, 3.8))
    ax.plot(df.index, df["lambda"], color="tab:blue", lw=2,
            label="joint optimum (every flight searched)")
    rmax = max(a.rho[1]) / (1 - p.margin)
    z = np.asarray(df.index)
    ax.plot(z, np.clip((1 - z * rmax) / len(KEYS), 0, None), color="0.4", ls="--",
            label="conservative (triangle inequality)")
    lam_eq = float(np.mean(a.x)) if a.method == "equal" else None
    if lam_eq is not None:
        ax.plot([a.z], [lam_eq], "o", color="tab:red", ms=7, label="published: equal fractions")
    ax.plot([a.z_conservative], [float(np.mean(a.x_conservative))], "s", color="0.4", ms=6,
            label="conservative point")
    ax.set_xlabel("random rows: fraction z of their single-error bounds")
    ax.set_ylabel("deterministic rows: fraction λ")
    ax.set_xlim(0, z.max())
    ax.set_ylim(0, None)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


# --------------------------------------------------------------------------
# the numbers a reader sees
# --------------------------------------------------------------------------

def bounds(p: Parameters, method: str | None = None, horizon: str | None = None) -> dict:
    """The allocated (jointly sufficient) limits, SI: every deterministic and random row.

    Each is its fraction of :func:`allocate` times its single-error bound
    (:func:`spec.bound` in the reading, :func:`random_rows.bound`).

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
        ``{key: limit}`` for every deterministic row (:data:`KEYS`: ``gyro.drift`` [rad/s],
        ``gyro.scale_factor`` and ``accel.scale_factor`` [1], ``gyro.misalignment`` and
        ``accel.misalignment`` [rad], ``accel.bias`` [m/s²], ``initial.heading`` [rad],
        ``initial.velocity`` [m/s]: maxima, each axis, either sign; inf where the envelope
        does not excite the row) and every random row (:data:`RANDOM_KEYS`: ``gyro.arw``
        [rad/√s], ``gyro.bias_instability`` [rad/s], ``accel.vrw`` [m/s/√s],
        ``accel.bias_instability`` [m/s²]: 1σ of the process, each axis).

    Raises
    ------
    ParameterError
        As :func:`weights` (a bad method, or "weighted" without weights).
    """
    a = allocate(p, method, horizon)
    h = horizon or p.horizon
    out = {k: a.x[i] * spec.bound(k, p, h) for i, k in enumerate(KEYS)}
    out.update({k: a.z * RR.bound(k, p) for k in RANDOM_KEYS})
    return out


def conservative_bounds(p: Parameters, method: str | None = None, horizon: str | None = None) -> dict:
    """The triangle-inequality limits of the same shape, SI.

    :func:`conservative`'s fractions times the single-error bounds.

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
        ``{key: limit}`` for every deterministic row (:data:`KEYS`: ``gyro.drift`` [rad/s],
        ``gyro.scale_factor`` and ``accel.scale_factor`` [1], ``gyro.misalignment`` and
        ``accel.misalignment`` [rad], ``accel.bias`` [m/s²], ``initial.heading`` [rad],
        ``initial.velocity`` [m/s]: maxima, each axis, either sign; inf where the envelope
        does not excite the row) and every random row (:data:`RANDOM_KEYS`: ``gyro.arw``
        [rad/√s], ``gyro.bias_instability`` [rad/s], ``accel.vrw`` [m/s/√s],
        ``accel.bias_instability`` [m/s²]: 1σ of the process, each axis).

    Raises
    ------
    ParameterError
        As :func:`weights` (a bad method, or "weighted" without weights).
    """
    x, z = conservative(p, method)
    h = horizon or p.horizon
    out = {k: x[i] * spec.bound(k, p, h) for i, k in enumerate(KEYS)}
    out.update({k: z * RR.bound(k, p) for k in RANDOM_KEYS})
    return out


def json_section(p: Parameters, method: str | None = None) -> dict:
    """The CLI JSON's top-level ``budget``.

    Parameters
    ----------
    p : Parameters
        The frozen parameter set (SI units).
    method : str or None
        "equal" or "weighted"; None: ``p.allocation_method``.

    Returns
    -------
    dict
        ``method``, ``reading`` (the horizon); ``deterministic_share``, ``random_share`` and
        ``joint_peak_ratio`` (the peaks of the two parts and of their sum, ratios to δr [1]);
        ``equal_fraction`` (z for "equal", else None), ``random_fraction`` (z) and
        ``random_fraction_conservative`` [1]; ``governing_flight`` (words) and
        ``governing_time_s`` [s after the loss of GNSS]; ``flights``, ``cuts`` (counts);
        ``initial`` (:func:`initial_json`); ``rule`` (the constraint in words).

    Raises
    ------
    ParameterError
        As :func:`weights` (a bad method, or "weighted" without weights).
    """
    a = allocate(p, method)
    return {"method": a.method, "reading": a.horizon,
            "deterministic_share": (1 - p.margin) * a.deterministic_peak,
            "random_share": (1 - p.margin) * a.random_peak,
            "joint_peak_ratio": (1 - p.margin) * a.peak,
            "equal_fraction": a.z if a.method == "equal" else None,
            "random_fraction": a.z, "random_fraction_conservative": a.z_conservative,
            "governing_flight": a.governing.describe(), "governing_time_s": a.governing_time,
            "flights": a.flights, "cuts": a.cuts,
            "initial": initial_json(p, method),
            "rule": "sum over rows of x_i * w_i(f, t, u) + z * rho(t) / (1 - margin) <= 1 "
                    "for every flight f, time t and direction u"}


def json_extra(p: Parameters, method: str | None = None) -> dict:
    """Per-row additions to the CLI JSON.

    ``allocated``, ``allocated_conservative``, the fraction of the single-error
    bound and the statistic, for the six sensor rows (:data:`ROW_KEYS`).

    Parameters
    ----------
    p : Parameters
        The frozen parameter set (SI units).
    method : str or None
        "equal" or "weighted"; None: ``p.allocation_method``.

    Returns
    -------
    dict
        ``{key: {"allocated", "allocated_display", "allocated_conservative",
        "allocated_fraction", "allocation_method", "statistic"}}``: the limits SI (as
        :func:`bounds`; None where the envelope does not limit the row), the display string,
        the fraction [1], the method, the limit's statistic.

    Raises
    ------
    ParameterError
        As :func:`weights` (a bad method, or "weighted" without weights).
    """
    a = allocate(p, method)
    b, c = bounds(p, method), conservative_bounds(p, method)
    out = {}
    for i, k in enumerate(ROW_KEYS):
        fin = math.isfinite(b[k])
        out[k] = {"allocated": b[k] if fin else None,
                  "allocated_display": spec.display(k, b[k]),
                  "allocated_conservative": c[k] if fin else None,
                  "allocated_fraction": a.x[i],
                  "allocation_method": a.method,
                  "statistic": STATISTIC["deterministic"]}
    return out


def initial_json(p: Parameters, method: str | None = None) -> dict:
    """The errors at the loss as rows of the budget (SI).

    Their allocated values are requirements on the aided solution.

    Parameters
    ----------
    p : Parameters
        The frozen parameter set (SI units).
    method : str or None
        "equal" or "weighted"; None: ``p.allocation_method``.

    Returns
    -------
    dict
        ``{key: {"si_unit", "spec", "allocated", "allocated_fraction", "display",
        "allocated_display", "governing_flight", "model", "statistic"}}`` for
        ``initial.heading`` [rad] and ``initial.velocity`` [m/s]: the SI unit, the
        single-error bound and the allocated limit SI (in ``p.horizon``), the fraction [1],
        their display strings, the single error's governing flight (words), the model ("Earth
        and transport rates" or "the book's channel"), the limit's statistic.

    Raises
    ------
    ParameterError
        As :func:`weights` (a bad method, or "weighted" without weights).
    """
    a = allocate(p, method)
    b = bounds(p, method)
    out = {}
    for k in IE.ROW_KEYS:
        ib = IE.envelope_bounds(p)[(k, p.horizon)]
        out[k] = {"si_unit": IE.SI_UNIT[k], "spec": ib.bound, "allocated": b[k],
                  "allocated_fraction": a.x[KEYS.index(k)],
                  "display": spec.display(k, ib.bound), "allocated_display": spec.display(k, b[k]),
                  "governing_flight": ib.governing.describe(),
                  "model": "Earth and transport rates" if IE.EARTH[k] else "the book's channel",
                  "statistic": STATISTIC_OF.get(k, STATISTIC["deterministic"])}
    return out


#: what a limit of each kind of row means
STATISTIC = {"deterministic": "maximum, each axis, either sign",
             "random": "one sigma of the process, each axis"}
#: the rows whose limit is not one per axis: the heading at the loss is one angle
STATISTIC_OF = {"initial.heading": "maximum, either sign",
                "initial.velocity": "maximum, each horizontal axis, either sign"}


def statistic_of(key: str) -> str:
    """The statistic of row ``key``'s limit (one definition for every table).

    Parameters
    ----------
    key : str
        A row: a deterministic one (:data:`KEYS`) or a random one (:data:`RANDOM_KEYS`).

    Returns
    -------
    str
        "maximum, each axis, either sign" (a deterministic row; the heading at the loss:
        "maximum, either sign"; the velocity: "maximum, each horizontal axis, either sign") or
        "one sigma of the process, each axis" (a random row).
    """
    if key in STATISTIC_OF:
        return STATISTIC_OF[key]
    return STATISTIC["random" if key in RANDOM_KEYS else "deterministic"]


def table(p: Parameters, method: str | None = None) -> pd.DataFrame:
    """Per row: the single-error bound, the allocated limit, the conservative limit, their ratio.

    Display units (°/h, ppm, ″, m/s² and µg, °, m/s; the random rows in their datasheet units).

    Parameters
    ----------
    p : Parameters
        The frozen parameter set (SI units).
    method : str or None
        "equal" or "weighted"; None: ``p.allocation_method``.

    Returns
    -------
    pandas.DataFrame
        Indexed by ``requirement`` (sensor and error), one row per deterministic row
        (:data:`KEYS`) then per random row; columns ``single-error bound``, ``allocated
        limit``, ``conservative limit`` (display strings) and ``allocated / conservative``
        (the ratio [1], two decimals).

    Raises
    ------
    ParameterError
        As :func:`weights` (a bad method, or "weighted" without weights).
    """
    import pandas as pd
    a = allocate(p, method)
    b, c = bounds(p, method), conservative_bounds(p, method)
    rows = []
    for k in KEYS:
        sensor, error = spec.LABEL[k]
        rows.append({"requirement": f"{sensor} {error}",
                     "single-error bound": spec.display(k, spec.bound(k, p)),
                     "allocated limit": spec.display(k, b[k]),
                     "conservative limit": spec.display(k, c[k]),
                     "allocated / conservative": f"{b[k] / c[k]:.2f}"})
    for k in RANDOM_KEYS:
        rows.append({"requirement": f"{RR.ROWS[k][0]} {RR.ROWS[k][4]}",
                     "single-error bound": RR.display(k, RR.bound(k, p)),
                     "allocated limit": RR.display(k, b[k]),
                     "conservative limit": RR.display(k, c[k]),
                     "allocated / conservative": f"{b[k] / c[k]:.2f}"})
    del a
    return pd.DataFrame(rows).set_index("requirement")


def signable_table(p: Parameters) -> pd.DataFrame:
    """The table a reviewer signs.

    Per row the shall-value (the allocated limit, ``p.allocation_method``),
    its unit and statistic, the single-error bound (context), the paper's value
    in that unit, and the governing flight of the error alone (display strings).

    Parameters
    ----------
    p : Parameters
        The frozen parameter set (SI units).

    Returns
    -------
    pandas.DataFrame
        Indexed by ``requirement``: the six sensor rows, the two errors at the loss, the four
        random rows; columns ``shall not exceed`` (number in the display unit), ``unit``,
        ``statistic``, ``single-error bound``, ``paper's value`` (numbers in that unit, "—"
        where none), ``single-error bound / paper's value`` and ``governing flight (single
        error)``.
    """
    import pandas as pd
    b = bounds(p)
    rows = []
    for e in spec.table(p):
        rows.append({"requirement": f"{e.sensor} {e.error}",
                     "shall not exceed": spec._num(e.key, b[e.key]),
                     "unit": spec.in_unit(e.key, 1.0)[1],
                     "statistic": statistic_of(e.key),
                     "single-error bound": spec._num(e.key, e.spec),
                     "paper's value": spec._num(e.key, e.paper),
                     "single-error bound / paper's value": f"{e.ratio:.2f}" if math.isfinite(e.ratio) else "—",
                     "governing flight (single error)": e.manoeuvre})
    for k in IE.ROW_KEYS:
        ib = IE.envelope_bounds(p)[(k, p.horizon)]
        rows.append({"requirement": f"{spec.LABEL[k][0]} {spec.LABEL[k][1]}",
                     "shall not exceed": spec._num(k, b[k]),
                     "unit": spec.in_unit(k, 1.0)[1], "statistic": statistic_of(k),
                     "single-error bound": spec._num(k, ib.bound),
                     "paper's value": "—", "single-error bound / paper's value": "—",
                     "governing flight (single error)": ib.governing.describe()})
    for k in RANDOM_KEYS:
        value, unit = RR.display(k, b[k]).rsplit(" ", 1)
        rows.append({"requirement": f"{RR.ROWS[k][0]} {RR.ROWS[k][4]}",
                     "shall not exceed": value, "unit": unit, "statistic": statistic_of(k),
                     "single-error bound": RR.display(k, RR.bound(k, p)).rsplit(" ", 1)[0],
                     "paper's value": "—", "single-error bound / paper's value": "—",
                     "governing flight (single error)": "any (the random error does not depend on the flight)"})
    return pd.DataFrame(rows).set_index("requirement")


# --------------------------------------------------------------------------
# sensitivity (generated module only)
# --------------------------------------------------------------------------

def sensitivity(p: Parameters, field: str, values) -> pd.DataFrame:
    """Each row's closed-form single-manoeuvre bound (display unit) against one parameter.

    By ``spec.single_bound`` (the generated module: fast enough for
    a sweep; the envelope bound moves with it, see the specification chapter).

    Parameters
    ----------
    p : Parameters
        The frozen parameter set (SI units).
    field : str
        The parameter swept: a quantity field of :class:`Parameters` (``outage``,
        ``delta_r``, ``bank`` ...).
    values : array_like
        The values of ``field``, SI floats (outage [s], delta_r [m], bank [rad]), each
        checked against the field's range.

    Returns
    -------
    pandas.DataFrame
        Indexed by ``values`` (named ``field``, SI); one column per sensor row
        (:data:`ROW_KEYS`), its bound in the row's display unit (°/h, ppm, ″, µg).

    Raises
    ------
    ParameterError
        When ``field`` is unknown or a value is out of its range.
    """
    import pandas as pd
    data = {k: [spec.in_unit(k, spec.single_bound(k, p.with_overrides(**{field: float(v)})))[0]
                for v in values] for k in ROW_KEYS}
    return pd.DataFrame(data, index=pd.Index(np.asarray(values, dtype=float), name=field))


def plot_sensitivity(p: Parameters, field: str, values, xscale: float, xlabel: str):
    """Six panels, one per row, bound (display unit) against ``field``.

    The data of :func:`sensitivity`, on a logarithmic scale, the parameter set's
    value marked.

    Parameters
    ----------
    p : Parameters
        The frozen parameter set (SI units).
    field : str
        The parameter swept (as :func:`sensitivity`).
    values : array_like
        Its values, SI floats (outage [s], delta_r [m], bank [rad]).
    xscale : float
        The SI value of one unit of the x axis (60 for an outage in minutes): x = value / xscale.
    xlabel : str
        The x axis' label.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (2 × 3 panels).

    Raises
    ------
    ParameterError
        When ``field`` is unknown or a value is out of its range.
    """
    import matplotlib.pyplot as plt
    df = sensitivity(p, field, values)
    fig, axes = plt.subplots(2, 3, figsize=(10, 5.2), sharex=True)
    for ax, k in zip(axes.flat, ROW_KEYS):
        ax.plot(df.index / xscale, df[k], color="tab:blue")
        ax.axvline(getattr(p, field) / xscale, color="grey", ls="--", lw=1)
        sensor, error = spec.LABEL[k]
        ax.set_title(f"{sensor} {error}", fontsize=9)
        ax.set_ylabel(f"bound [{spec.in_unit(k, 1.0)[1]}]")     # e.g. bound [″], not a lone ″
        ax.set_yscale("log")
        ax.grid(True, which="both", alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel(xlabel)
    fig.tight_layout()
    return fig
