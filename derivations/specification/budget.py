"""The unit's joint budget: every error at once, within δr, in one reading.

The system requirement is one sentence: the horizontal position error stays
within δr at every time of the outage, on every flight of the envelope, for
the whole unit with every error present — the six deterministic errors at
their limits with the worst signs, the four random ones at the probability
reading. Each single-error bound (:func:`derivations.specification.spec.bound`)
spends all of δr on one error alone; this module finds the limits that hold
*together*.

The constraint is linear in the limits
--------------------------------------
Row i at the limit bᵢ = xᵢ·specᵢ (a fraction xᵢ of its single-error bound) gives,
with every axis at ±bᵢ, the position error Σₐ sₐ·bᵢ·Eₐ(f, t) on flight f at time
t (the envelope's linear model, per unit error, :func:`envelope.response`;
sₐ = ±1 per axis). The worst signs of all 27 axes together, for one flight and
time, give the largest |Σ sₐ cₐ| over sign patterns, which equals the largest
projection max over unit vectors u of Σₐ |cₐ·u| (the support function of the
sum of ± vectors). The random errors, independent of the deterministic ones,
add k·σ(t) to the radius at the reading's probability (|d + n| ≤ |d| + |n|).
So, with Êₐ = Eₐ/Pᵢ normalised by the row's own peak Pᵢ (at xᵢ = 1 each row
alone reaches (1 − m)·δr), the unit's constraint is

    Σᵢ xᵢ·wᵢ(f, t, u) + z·r(t) ≤ 1   for every flight f, time t, direction u,

wᵢ(f, t, u) = Σ_{a ∈ i} |Êₐ(f, t)·u|, with the four random rows at the common
fraction z of their single bounds (k·σ(t) = z·δr·ρ(t)) and r(t) = ρ(t)/(1 − m).
The margin m covers the total, as it does each single-error bound.

The errors left at the loss are rows too
----------------------------------------
Besides the six sensor rows (24 axes), the outage starts from the state the aided
filter leaves: ``initial.heading`` (one axis, rad) and ``initial.velocity`` (the
N1 and E1 axes, m/s), their per-unit responses along every flight from
:mod:`derivations.specification.initial_errors` (derived with SymPy there), their
single-error bounds from the same envelope search (:func:`initial_errors.envelope_bounds`).
The heading row flies the model with the Earth and transport rates
(``initial_errors.EARTH``): the book's one-channel model gives a heading error
nothing in straight flight and is 18 % under to 10 % over pyins within the
outage, the Earth-rate model follows pyins within the margin. Their allocated
values are requirements on the aided solution (KEYS order: the six, then these two).

Solved by a real optimiser
--------------------------
The constraints are infinitely many (every direction, every time, every flight
of a continuous envelope); :func:`allocate` solves the linear programme with
:func:`scipy.optimize.linprog` (HiGHS) by **cutting planes**: solve on the cuts
found so far, ask the exact oracle (:func:`support`: the worst direction and
signs at every time of every enumerated flight, by the arcs of the sign
pattern, no grid) for the most violated (f, t, u), add its cut, repeat until no
cut is violated; then the governing joint flight is refined over its turn
angles and start time (:func:`envelope.refine_flight`, as the single-error bounds
are), and with it the next largest of the enumerated flights
(:data:`REFINE_FLIGHTS` in all: one second on the grid can be first between its grid
points), evaluated again at the fine time step, and the allocation scaled to
cover the largest peak found. Two shapes:

* ``equal`` — the largest uniform scale λ of the single-error bounds' shape:
  every figure, deterministic and random, at the same fraction λ of what it
  could have alone (xᵢ = z = λ). The split between the deterministic and the
  random part follows from it; it is not a number of the parameter file.
* ``weighted`` — the parameter file's ``allocation.weights`` are the relative
  cost cᵢ of tightening each figure (and ``random`` for the random rows):
  the optimiser maximises Σ cᵢ·xᵢ + c_r·z, each figure at least its
  conservative value, and so chooses the shape and the split.

The **conservative** alternative is kept beside it: the triangle inequality
across flights and times, Σᵢ xᵢ + z·max r ≤ 1 for the same shape, which holds on
every flight whatever the search found (:func:`conservative`).

Readings. In the ``outage`` reading (the default) every row, deterministic and
random, is taken within [0, t_out]. In the paper's ``worst`` reading the
manoeuvre rows are taken up to their Schuler peak after the manoeuvres, the
drift and the random errors held at their values at t_out (the paper's own
mixture; kept for the comparison with the paper).

Nothing here prints.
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

    ``C``: (n, T, 2) vectors. On the half circle of directions (u and −u give
    the same sum) the sign pattern sₐ = sign(Cₐ·u) changes only where u crosses
    the normal of some Cₐ, once per axis: n arcs. On each arc the sum is v·u
    with v = Σₐ sₐ Cₐ, and the largest |Σ ± Cₐ| over all 2ⁿ sign patterns is
    reached by the pattern of the arc that contains its own direction (flipping
    any sign of it would lengthen it otherwise), so the maximum is the largest
    |v| over the arcs. Walking the arcs in order flips one axis at a time, so
    the n vectors v are one cumulative sum. Returns
    ``(value (T,), u (T, 2), signs (n, T))``.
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
    At t_out it is √(Σⱼ 1) = 2 when every row peaks there.
    """
    coarse, values = _rho_table(replace(p, source=""))
    return np.interp(np.minimum(np.asarray(times, dtype=float), p.outage), coarse, values)


@lru_cache(maxsize=32)
def _rho_grid(p: Parameters, dt: float, n: int) -> np.ndarray:
    """ρ(k·dt) for k < n: every flight of the envelope is sampled on this grid."""
    return random_shape(p, np.arange(n) * dt)


def terms(f, p: Parameters, h: str, dt: float = E.DT) -> Terms:
    """The constraint terms of flight ``f`` in reading ``h`` (see the module docstring)."""
    return terms_of([f], p, h, dt)[0]


#: flights whose responses :func:`terms_of` computes in one array (about 30 MB of
#: forcing and spectra for 64 flights of the default outage)
TERMS_CHUNK = 64


def terms_of(flights, p: Parameters, h: str, dt: float = E.DT) -> list:
    """:func:`terms` of every flight of ``flights``, their responses computed
    together: each flight sampled up to the end of the reading's window only (δr
    there depends on the motion before it: the rest of the flight is not needed),
    the flights of a chunk stacked (a shorter one continued by its own last sample,
    straight flight) and their forcing convolved in one FFT
    (:func:`envelope.sampled_rows`). Equal to :func:`envelope.response` cut to the
    window, to rounding (another transform length)."""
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
    """:func:`terms_of` every flight of :func:`envelope.flights`, kept in the process:
    the allocations of both statistics, their Monte Carlos and the verdicts each ask
    them. The responses depend on the envelope's fields only (computed once for
    any δr, margin or random rows); the random term is ``p``'s. Shared: read them,
    do not write them."""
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
    """The shape (equal: all 1) or the costs (weighted): (6 deterministic, random)."""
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
    """The triangle-inequality allocation of the method's shape: (x (6,), z).

    Each row alone at xᵢ stays within xᵢ·(1 − m)·δr on every flight at every
    time, the random rows at z within z·ρmax·δr, so Σᵢ xᵢ + z·ρmax/(1 − m) ≤ 1
    holds on every flight and every time whatever the signs: a proof that
    needs no search of joint flights, and leaves room.
    """
    a, a_r = weights(p, method)
    lam = 1.0 / (a.sum() + a_r * _rho_max(p) / (1 - p.margin))
    return lam * a, lam * a_r


@dataclass(frozen=True)
class JointAllocation:
    """The unit's allocation and its governing joint flight (see the module docstring)."""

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
    bound, which is proportional to δr.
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
    largest deterministic load at every single-error bound (all flights).
    Returns a DataFrame indexed by z with λ and the two parts' shares of δr.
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
    """(|deterministic| + k·σ)/δr, at the worst time, of a unit with every error at
    its *single-error* bound (each of which spends all of δr alone), on the searched
    flights: what signing the single-error bounds would allow."""
    _, rho = (np.asarray(v) for v in a.rho)
    _, D = (np.asarray(v) for v in a.tradeoff_det)
    return float(np.max((1 - p.margin) * D + rho))


def plot_tradeoff(a: JointAllocation, p: Parameters):
    """λ (deterministic) against z (random): the optimum, the chosen point and the
    conservative line."""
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
    """The allocated (jointly sufficient) limits, SI: every deterministic and random row."""
    a = allocate(p, method, horizon)
    h = horizon or p.horizon
    out = {k: a.x[i] * spec.bound(k, p, h) for i, k in enumerate(KEYS)}
    out.update({k: a.z * RR.bound(k, p) for k in RANDOM_KEYS})
    return out


def conservative_bounds(p: Parameters, method: str | None = None, horizon: str | None = None) -> dict:
    """The triangle-inequality limits of the same shape, SI."""
    x, z = conservative(p, method)
    h = horizon or p.horizon
    out = {k: x[i] * spec.bound(k, p, h) for i, k in enumerate(KEYS)}
    out.update({k: z * RR.bound(k, p) for k in RANDOM_KEYS})
    return out


def json_section(p: Parameters, method: str | None = None) -> dict:
    """The CLI JSON's top-level ``budget``."""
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
    """Per-row additions to the CLI JSON: ``allocated``, ``allocated_conservative``,
    the fraction of the single-error bound and the statistic."""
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
    """The errors at the loss as rows of the budget (SI): ``{key: {"si_unit", "spec",
    "allocated", "allocated_fraction", "display", "allocated_display", "governing_flight",
    "model", "statistic"}}``; their allocated values are requirements on the aided solution."""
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
    """The statistic of row ``key``'s limit (one definition for every table)."""
    if key in STATISTIC_OF:
        return STATISTIC_OF[key]
    return STATISTIC["random" if key in RANDOM_KEYS else "deterministic"]


def table(p: Parameters, method: str | None = None) -> pd.DataFrame:
    """Per row: the single-error bound, the allocated limit, the conservative limit,
    their ratio; display units."""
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
    """The table a reviewer signs: per row the shall-value (the allocated limit),
    its unit and statistic, the single-error bound (context), the paper's value
    in that unit, and the governing flight of the error alone (display strings)."""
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
    """Each row's closed-form single-manoeuvre bound (display unit) against one
    parameter, by ``spec.single_bound`` (the generated module: fast enough for
    a sweep; the envelope bound moves with it, see the specification chapter).

    ``values`` are SI floats of ``field`` (outage [s], delta_r [m], bank [rad]).
    """
    import pandas as pd
    data = {k: [spec.in_unit(k, spec.single_bound(k, p.with_overrides(**{field: float(v)})))[0]
                for v in values] for k in ROW_KEYS}
    return pd.DataFrame(data, index=pd.Index(np.asarray(values, dtype=float), name=field))


def plot_sensitivity(p: Parameters, field: str, values, xscale: float, xlabel: str):
    """Six panels, one per row, bound (display unit) against ``field``."""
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
