"""The errors left at the loss of GNSS as responses: heading and velocity at the loss.

The aided filter (:mod:`derivations.specification.aided`) hands the outage a heading error
δψ₀ and a horizontal velocity error δv₀. This module gives their per-unit responses along any
flight of the envelope, in the envelope's form, so that they join the joint budget as rows
``initial.heading`` (one axis, per rad) and ``initial.velocity`` (axes N1, E1, per m/s):
:func:`response` (the book's model, or with the Earth rates), :func:`rows` (in the budget's
model, :data:`EARTH`; cached), :func:`envelope_bounds` and :func:`bound` (the single-error
bounds over the envelope, :class:`InitialBound`), :func:`disc_peak` (a velocity error in any
direction); and the tools :func:`sample` (a flight on the envelope's grid),
:func:`step_matrices` (the navigation block's transition matrices along any motion) and
:func:`expm_batched` (the exponentials of a stack of matrices).

Key facts: SI units; a response is δr (N1, E1) [m per rad, m per m/s], shape (n_axes, T, 2),
on the envelope's grid t = k·dt from the loss (default dt :data:`envelope.DT`). The book's
model (``earth=False``): δr = δv₀·sin νt/ν in each channel, and the heading's forcing
δψ₀·(−f_E, f_N) convolved with it (zero in straight flight). ``earth=True``: the derived
navigation block with the Earth and transport rates and the Coriolis term, heading north at
``p.latitude``; the budget takes it for both rows (:data:`EARTH`). Signs: errors computed
minus true, ψ_U > 0 a computed heading to the right of the true one; a row's worst case is
over its axes' signs (a box for ``initial.velocity``; :func:`disc_peak` gives the disc).

The method in detail: docs/modules/specification_initial_errors.md.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numba
import numpy as np
import sympy as sp

from ..common.cache import disk_cache
from ..common.constants import EARTH_RATE
from ..theory import symbols as S
from .envelope import DT, MARGIN_AFTER, Flight, segments
from .params import Parameters

ROW_KEYS = ("initial.heading", "initial.velocity")
#: SI unit of each row's error
SI_UNIT = {"initial.heading": "rad", "initial.velocity": "m/s"}
#: what each axis of a row is
AXES = {"initial.heading": ("heading",), "initial.velocity": ("N1", "E1")}


@dataclass
class Response:
    """Per-unit responses of the initial errors along one flight (like the envelope's)."""

    flight: Flight
    time: np.ndarray             # [s] since the loss
    rows: dict                   # key -> (n_axes, T, 2) δr (N1, E1) per unit error [m]
    events: dict
    earth: bool = False


@lru_cache(maxsize=None)
def _derived():
    h, fN, fE = _derived_disk()
    args = (S.f_lvl["N"], S.f_lvl["U"], S.f_lvl["E"])
    forcing = (sp.lambdify(args, fN, "numpy"), sp.lambdify(args, fE, "numpy"))
    return sp.lambdify((S.t, S.R, S.g), h, "numpy"), forcing


@disk_cache
def _derived_disk():
    """The velocity step response per unit step and the heading error's forcing
    (SymPy; derived once per change of the package's sources)."""
    from ..theory.channel import velocity_step_response
    from ..theory.error_state import heading_forcing
    fN, fE = heading_forcing()
    return sp.simplify(velocity_step_response() / S.dv0), fN, fE


def sample(flight: Flight, p: Parameters, dt: float = DT):
    """The flight on the envelope's grid: ``(t, V, heading, roll, events)`` (the same
    segments and tail as :func:`derivations.specification.envelope.response`).

    Parameters
    ----------
    flight : Flight
        The envelope's flight (:class:`derivations.specification.envelope.Flight`): its
        manoeuvres after ``flight.start`` [s] of straight flight, from ``flight.speed``
        [m/s]; GNSS is lost at t = 0.
    p : Parameters
        The parameter set: the manoeuvre limits (``roll_rate`` [rad/s], ``acceleration``
        [m/s²]), ``gravity`` [m/s²] (the turns' coordination), ``radius`` [m] (the Schuler
        period) and ``outage`` [s].
    dt : float
        Time step [s] (default :data:`envelope.DT`, 2 s).

    Returns
    -------
    tuple
        ``(t, V, heading, roll, events)``: the samples t = k·dt [s] of the flight and the
        straight flight after it (at least T_S/2 + ``MARGIN_AFTER`` + dt past the last
        manoeuvre, and past ``p.outage``); speed V [m/s]; heading [rad] from N1 towards
        E1, 0 at the loss; roll (bank) [rad], positive in a right turn; ``events`` times
        [s] (``manoeuvre_start``, ``manoeuvre_end`` when there are manoeuvres, ``end``).

    Raises
    ------
    ValueError
        A manoeuvre that cannot be flown (:func:`derivations.specification.envelope.segments`).
    """
    from ..simulation import trajectories as tr
    segs = segments(flight, p, p.gravity)
    tail = p.schuler_period / 2 + MARGIN_AFTER + dt
    d = sum(s.duration for s in segs)
    segs = segs + [tr.straight(max(tail, p.outage - d + dt))]
    return tr.sample(segs, flight.speed, dt)


def response(flight: Flight, p: Parameters, dt: float = DT, earth: bool = False) -> Response:
    """δr(t) per unit initial heading error [m/rad] and per unit velocity error [m per m/s].

    Parameters
    ----------
    flight : Flight
        The envelope's flight (:class:`derivations.specification.envelope.Flight`): its
        manoeuvres after ``flight.start`` [s] of straight flight, from ``flight.speed``
        [m/s]; GNSS is lost at t = 0.
    p : Parameters
        The parameter set: as :func:`sample`; with ``earth`` also ``latitude`` [rad].
    dt : float
        Time step [s] (default :data:`envelope.DT`, 2 s).
    earth : bool
        The derived navigation model with the Earth and transport rates and the Coriolis
        term, heading north at ``p.latitude`` (default False: the book's model).

    Returns
    -------
    Response
        ``time`` the samples of :func:`sample` [s since the loss]; ``rows``
        ``{"initial.heading": (1, T, 2), "initial.velocity": (2, T, 2)}``: δr (N1, E1)
        [m per rad] for δψ₀ = 1 rad (computed heading to the right), and [m per m/s] for
        δv₀ = 1 m/s along N1 (first axis) and along E1 (second); ``events`` as
        :func:`sample`'s; ``earth``; ``flight``.

    Raises
    ------
    ValueError
        A manoeuvre that cannot be flown (:func:`derivations.specification.envelope.segments`).
    """
    t, V, hd, roll, events = sample(flight, p, dt)
    if earth:
        return _earth_response(flight, p, dt, t, V, hd, roll, events)
    from scipy.signal import fftconvolve
    h, (fN, fE) = _derived()
    n = len(t)
    vn, ve = V * np.cos(hd), V * np.sin(hd)
    an, ae = np.diff(vn) / dt, np.diff(ve) / dt
    f = (an, np.full(n - 1, p.gravity), ae)
    F = np.stack([np.broadcast_to(fN(*f), (n - 1,)), np.broadcast_to(fE(*f), (n - 1,))]) * dt
    kernel = np.asarray(h(np.arange(n) * dt + 0.5 * dt, p.radius, p.gravity), dtype=float)[: n - 1]
    heading = np.zeros((1, n, 2))
    for c in range(2):
        heading[0, 1:, c] = fftconvolve(F[c], kernel)[: n - 1]
    hv = np.asarray(h(t, p.radius, p.gravity), dtype=float)
    velocity = np.zeros((2, n, 2))
    velocity[0, :, 0] = hv
    velocity[1, :, 1] = hv
    return Response(flight, t, {"initial.heading": heading, "initial.velocity": velocity}, events)


#: Higham's (2005) degree-13 Padé coefficients b_0 … b_13 and its θ_13 (the 1-norm
#: up to which the approximant is accurate to double precision without scaling)
PADE13 = (64764752532480000., 32382376266240000., 7771770303897600., 1187353796428800.,
          129060195264000., 10559470521600., 670442572800., 33522128640., 1323241920.,
          40840800., 960960., 16380., 182., 1.)
THETA13 = 5.371920351148152


def expm_batched(A: np.ndarray) -> np.ndarray:
    """e^A of every matrix of a stack ``A`` (k, n, n): Higham's scaling and squaring
    with the degree-13 Padé approximant (the algorithm of ``scipy.linalg.expm``, and
    of the page's ``joint_model.js``), in NumPy's batched products and solves.

    ``scipy.linalg.expm`` takes a stack too, but loops over it matrix by matrix:
    for the errors at the loss, thousands of 7×7 steps a flight, that loop was the
    largest part of a changed file's ``table`` (benchmarks/bench_initial.py). Within
    2e-15 of scipy's on the book's steps (tests/test_initial_errors.py).

    Parameters
    ----------
    A : ndarray
        ``(k, n, n)``: k square matrices (any k, zero included).

    Returns
    -------
    ndarray
        ``(k, n, n)``: e^A of each matrix, in float.

    Raises
    ------
    ValueError
        ``A`` is not a stack of square matrices (three axes, the last two equal).
    """
    A = np.asarray(A, dtype=float)
    if A.ndim != 3 or A.shape[1] != A.shape[2]:
        raise ValueError(f"expm_batched: a stack of square matrices, not shape {A.shape}")
    if len(A) == 0:
        return A.copy()
    norm = np.abs(A).sum(axis=1).max(axis=1)                      # the 1-norm of each
    s = np.maximum(0, np.ceil(np.log2(np.maximum(norm, 1e-300) / THETA13))).astype(int)
    A = A / np.exp2(s)[:, None, None]
    b, eye = PADE13, np.eye(A.shape[1])
    A2 = A @ A
    A4 = A2 @ A2
    A6 = A4 @ A2
    U = A @ (A6 @ (b[13] * A6 + b[11] * A4 + b[9] * A2) + b[7] * A6 + b[5] * A4 + b[3] * A2 + b[1] * eye)
    V = A6 @ (b[12] * A6 + b[10] * A4 + b[8] * A2) + b[6] * A6 + b[4] * A4 + b[2] * A2 + b[0] * eye
    R = np.linalg.solve(V - U, V + U)
    for k in range(int(s.max())):                                # squaring, each its s times
        more = s > k
        R[more] = R[more] @ R[more]
    return R


def _earth_response(flight, p, dt, t, V, hd, roll, events):
    Phi, inv = step_matrices(V, hd, roll, p, dt)
    n = len(t)
    x = np.zeros((n, 7, 3))
    x[0, 5, 0] = 1.0                        # ψ_U
    x[0, 2, 1] = 1.0                        # δv_N
    x[0, 3, 2] = 1.0                        # δv_E
    _step(Phi, inv.reshape(-1), x)
    dr = x[:, :2, :]                        # (n, 2 pos, 3 cases)
    heading = dr[:, :, 0][None]                                # (1, n, 2)
    velocity = np.stack([dr[:, :, 1], dr[:, :, 2]])            # (2, n, 2)
    return Response(flight, t, {"initial.heading": heading, "initial.velocity": velocity},
                    events, earth=True)


@numba.njit(cache=True, nogil=True)
def _step(phi, J, x):
    """x[k + 1] = phi[J[k]] @ x[k] for every step k, in place: ``phi`` (m, 7, 7)
    the step matrices, ``J`` (steps,) their indices, ``x`` (steps + 1, 7, 3) with
    x[0] the initial states; each product summed in index order (compiled: a
    Python loop of one 7×7 product a step was 7 s of a changed file's ``table``;
    benchmarks/bench_stages.py times the two)."""
    for k in range(J.shape[0]):
        P = phi[J[k]]
        for r in range(7):
            for c in range(3):
                acc = 0.0
                for m in range(7):
                    acc += P[r, m] * x[k, m, c]
                x[k + 1, r, c] = acc


def step_matrices(V, hd, roll, p: Parameters, dt: float, expm=None):
    """The transition matrices of the derived navigation model with the Earth and
    transport rates along a sampled motion (speed, heading, bank on t = k·dt, one
    flight): ``(Phi, inv)``, step k's matrix ``Phi[inv[k]]`` (the distinct steps'
    exponentials, by ``expm``: :func:`expm_batched` unless given). Any motion: an
    envelope flight's or a real track's.

    F is taken at each step's midpoint: heading and bank averaged, the level specific force
    (a_N1, g, a_E1) from the velocity differences, ω_in = Ω + ρ and ω_c = 2Ω + ρ at the
    constant latitude ``p.latitude``. One exponential is computed per run of consecutive
    equal steps (a straight leg's steps repeat), so ``Phi`` holds one matrix per run.

    Parameters
    ----------
    V : ndarray
        ``(n,)``: speed [m/s] at t = k·dt.
    hd : ndarray
        ``(n,)``: heading [rad] from N1 towards E1 at the same times.
    roll : ndarray
        ``(n,)``: bank [rad] at the same times (positive in a right turn).
    p : Parameters
        The parameter set: ``latitude`` [rad], ``radius`` [m], ``gravity`` [m/s²].
    dt : float
        Time step of the samples [s].
    expm : callable or None
        ``expm(stack (m, 7, 7)) -> (m, 7, 7)``, the matrix exponential of a stack (e.g.
        ``scipy.linalg.expm``); None (default): :func:`expm_batched`.

    Returns
    -------
    tuple
        ``(Phi, inv)``: ``Phi`` (m, 7, 7) the one-step transition matrices of the
        navigation states (δr_N, δr_E, δv_N, δv_E, ψ_N, ψ_U, ψ_E; SI), one per run of
        equal steps; ``inv`` (n − 1,) int, step k (from t_k to t_k+1) taking ``Phi[inv[k]]``.
    """
    if expm is None:
        expm = expm_batched
    fn = _nav_block_numeric()
    lat, R = p.latitude, p.radius
    hm = 0.5 * (hd[1:] + hd[:-1])
    rm = 0.5 * (roll[1:] + roll[:-1])
    vn, ve = V * np.cos(hd), V * np.sin(hd)
    an, ae = np.diff(vn) / dt, np.diff(ve) / dt
    vmn, vme = 0.5 * (vn[1:] + vn[:-1]), 0.5 * (ve[1:] + ve[:-1])
    Om = np.array([EARTH_RATE * math.cos(lat), EARTH_RATE * math.sin(lat), 0.0])[:, None]
    rho = np.stack([vme / R, vme * math.tan(lat) / R, -vmn / R])
    w_in, w_c = Om + rho, 2 * Om + rho
    n = len(hd)
    args = np.stack([hm, rm, an, np.full(n - 1, p.gravity), ae, *w_in, *w_c])
    # one matrix exponential per run of equal steps (a straight leg's steps
    # repeat; in a turn the heading moves every step), all at once: a run starts
    # where a step differs from the one before it (a linear pass: sorting the
    # rows to find the distinct ones cost more than the exponentials). The
    # exponentials are those of the distinct rows, the same to the bit.
    key = np.round(args.T, 12)
    new = np.concatenate([[True], np.any(key[1:] != key[:-1], axis=1)])
    uniq, inv = key[new], np.cumsum(new) - 1
    F = fn(*uniq.T, p.gravity, p.radius, 1.0, 1.0)
    return expm(F * dt), inv


@lru_cache(maxsize=None)
def _nav_block_numeric():
    """The derived navigation block of F, vectorised: ``f(*ARGS) -> (steps, 7, 7)``."""
    from ..theory.error_state import compile_matrix, nav_block
    return compile_matrix(nav_block())


def disc_peak(E: np.ndarray, mask: np.ndarray | None = None):
    """max over times of the largest singular value of a (2, T, 2) velocity response:
    the peak |δr| for an initial velocity error of magnitude 1 in any direction.
    Returns ``(peak, time index)``.

    Parameters
    ----------
    E : ndarray
        ``(2, T, 2)``: δr (N1, E1) [m per m/s] for a unit velocity error along N1 (first
        axis) and along E1 (second), e.g. ``rows(flight, p)["initial.velocity"]``.
    mask : ndarray of bool or None
        ``(T,)``: the times searched; None (default): every time.

    Returns
    -------
    tuple
        ``(peak, k)``: the largest horizontal |δr| [m per m/s of error magnitude] over the
        directions of the error and the masked times, and the index k of its time
        (``(-inf, 0)`` when the mask selects no time).
    """
    M = np.transpose(E, (1, 2, 0))                          # (T, 2 out, 2 in)
    s = np.linalg.svd(M, compute_uv=False)[:, 0]
    if mask is not None:
        s = np.where(mask, s, -np.inf)
    k = int(np.argmax(s))
    return float(s[k]), k


# --------------------------------------------------------------------------
# the rows of the joint budget: which model, and the single-error bounds
# --------------------------------------------------------------------------

#: the model of each row in the budget (the envelope's search, the allocation, the
#: verdict). The heading row takes the Earth and transport rates: in the book's model
#: a heading error gives nothing in straight flight, and within the outage it is
#: 18 % under to 10 % over pyins' strapdown integrator started with the error
#: (:mod:`derivations.verification.initial_strapdown`), where the derived model with the
#: rates follows it within a few percent, inside the stated margin. The velocity row
#: takes the same run (its Earth-rate response is the book's δv₀·sin νt/ν plus the
#: Coriolis coupling, within a percent of it over the outage, and it is the one
#: computed with the heading's).
EARTH = {"initial.heading": True, "initial.velocity": True}


def rows(flight: Flight, p: Parameters, dt: float = DT) -> dict:
    """``{key: (n_axes, T, 2)}``: the rows' responses per unit error in the budget's
    model (:data:`EARTH`), on the envelope's grid.

    The Earth-rate model steps a matrix exponential along the flight (about 0.15 s
    a flight here), and the single-error bounds, the joint allocation and every
    verdict each ask it of all the envelope's flights: the responses of
    :func:`envelope.flights` are computed once per parameter set and kept in the
    process and on disk (the derivation cache), keyed by what they depend on (the
    envelope's fields, not δr or the margin); any other flight (a refinement's), or
    a flight on another step (:data:`envelope.FINE_DT`, asked of the governing
    flights only), is computed alone and kept in the process. The arrays are
    shared: read them, do not write them.

    Parameters
    ----------
    flight : Flight
        The envelope's flight (:class:`derivations.specification.envelope.Flight`): its
        manoeuvres after ``flight.start`` [s] of straight flight, from ``flight.speed``
        [m/s]; GNSS is lost at t = 0.
    p : Parameters
        The parameter set (the envelope's fields, ``gravity`` [m/s²], ``radius`` [m],
        ``latitude`` [rad], ``outage`` [s]; δr and the margin are not read).
    dt : float
        Time step [s] (default :data:`envelope.DT`, 2 s).

    Returns
    -------
    dict
        ``{"initial.heading": (1, T, 2), "initial.velocity": (2, T, 2)}``: δr (N1, E1) [m
        per rad] and [m per m/s] (unit error along N1, then E1) on the grid of
        :func:`sample`, in the model of :data:`EARTH`.

    Raises
    ------
    ValueError
        A manoeuvre that cannot be flown (:func:`derivations.specification.envelope.segments`).
    """
    import dataclasses

    from . import envelope as E
    unit = dataclasses.replace(E.without_unread(p), delta_r=1.0, margin=0.0, source="")
    if float(dt) == E.DT:           # the envelope's grid: every flight is asked
        bundle = _envelope_rows(unit, float(dt))
        if flight in bundle:
            return bundle[flight]
    # another step (FINE_DT: a governing flight's last look) is asked of a few flights
    return _rows(flight, unit, float(dt))


@lru_cache(maxsize=4)
def _envelope_rows(p: Parameters, dt: float) -> dict:
    return _envelope_rows_disk(p, dt)


@disk_cache
def _envelope_rows_disk(p: Parameters, dt: float) -> dict:
    from . import envelope as E
    return {f: _rows(f, p, dt) for f in E.flights(p)}


@lru_cache(maxsize=2048)
def _rows(flight: Flight, p: Parameters, dt: float) -> dict:
    out, cache = {}, {}
    for key in ROW_KEYS:
        earth = EARTH[key]
        if earth not in cache:
            cache[earth] = response(flight, p, dt, earth=earth)
        out[key] = cache[earth].rows[key]
    return out


@dataclass(frozen=True)
class InitialBound:
    """A row's single-error bound over the envelope (as :class:`envelope.RowBound`)."""

    key: str
    horizon: str
    bound: float                 # (1 − m)·δr / peak per unit [SI]
    linear_bound: float          # δr / peak per unit (no margin) [SI]
    peak_per_unit: float         # [m per SI unit]
    governing: object            # envelope.Flight
    signs: tuple
    peak_time: float             # [s] from the loss
    flights: int


def _row_peaks(f: Flight, p: Parameters, dt: float) -> dict:
    """{(key, horizon): (peak, signs, time)} of both rows on one flight, worst signs."""
    from . import envelope as E
    t, V, hd, roll, events = sample(f, p, dt)
    r = rows(f, p, dt)
    masks = E.Response(f, t, r, events).masks(p)
    out = {}
    for key in ROW_KEYS:
        for h, (peak, signs, k) in E._peaks(r[key], {h: masks[h][1] for h in E.HORIZONS}).items():
            out[(key, h)] = (peak, signs, float(t[k]))
    return out


def envelope_bounds(p: Parameters, dt: float = DT) -> dict:
    """``{(key, horizon): InitialBound}`` over every flight of :func:`envelope.flights`,
    the governing flight refined (:func:`envelope.refine_flight`) and evaluated again at
    :data:`envelope.FINE_DT`; cached in the process and on disk, per metre of δr.

    Parameters
    ----------
    p : Parameters
        The parameter set: the envelope, the Earth, ``delta_r`` [m] and ``margin`` (a
        fraction).
    dt : float
        Time step of the search [s] (default :data:`envelope.DT`, 2 s).

    Returns
    -------
    dict
        ``{(key, horizon): InitialBound}`` for each key of :data:`ROW_KEYS` and horizon of
        :data:`envelope.HORIZONS` (``"worst"``, ``"outage"``): ``bound`` (1 − margin)·δr /
        peak per unit and ``linear_bound`` δr / peak per unit (margin 0), [rad] for the
        heading, [m/s] for the velocity; ``peak_per_unit`` [m per rad | m per m/s] (each
        axis at its worst sign: the box, not the disc); ``governing`` the refined flight;
        ``signs`` the worst signs of the row's axes (±1.0, the first +1); ``peak_time`` [s
        after the loss]; ``flights`` how many flights were searched.
    """
    import dataclasses

    from . import envelope as E
    norm = dataclasses.replace(E.without_unread(p), delta_r=1.0, margin=0.0)
    unit = _bounds_cached(norm, float(dt))
    return {kh: dataclasses.replace(b, bound=(1 - p.margin) * p.delta_r * b.bound,
                                    linear_bound=p.delta_r * b.linear_bound)
            for kh, b in unit.items()}


@lru_cache(maxsize=8)
def _bounds_cached(p: Parameters, dt: float) -> dict:
    return _bounds_disk(p, dt)


@disk_cache
def _bounds_disk(p: Parameters, dt: float) -> dict:
    return _bounds_compute(p, dt)


def _bounds_compute(p: Parameters, dt: float) -> dict:
    from . import envelope as E
    fl = E.flights(p)
    peaks = [_row_peaks(f, p, dt) for f in fl]
    out = {}
    for key in ROW_KEYS:
        for h in E.HORIZONS:
            cs = [pk[(key, h)][0] for pk in peaks]
            top = max(cs)
            i = min((i for i, c in enumerate(cs) if c >= (1 - E.TIE) * top),
                    key=lambda i: (len(fl[i].manoeuvres), fl[i].start, -cs[i]))
            f, best = fl[i], cs[i]

            def start_top(g):
                return max(0.0, p.outage - E.duration(g, p)) if h == "outage" else max(0.0, p.outage - 1.0)

            if f.manoeuvres:
                best, f = E.refine_flight(f, p, lambda v: _row_peaks(v, p, dt)[(key, h)][0], best,
                                          start_top)
            peak, signs, tk = _row_peaks(f, p, E.FINE_DT)[(key, h)]
            peak = max(peak, top * peak / best) if best > 0 else peak
            out[(key, h)] = InitialBound(key, h, float(1.0 / peak), float(1.0 / peak), float(peak), f,
                                         tuple(float(s) for s in signs), float(tk), len(fl))
    return out


def bound(key: str, p: Parameters, horizon: str | None = None) -> float:
    """The single-error bound of an initial-error row over the envelope, SI.

    Parameters
    ----------
    key : str
        The row: ``"initial.heading"`` or ``"initial.velocity"`` (:data:`ROW_KEYS`).
    p : Parameters
        The parameter set (the envelope, ``delta_r`` [m], ``margin``, ``horizon``).
    horizon : str or None
        ``"outage"`` or ``"worst"``; None (default): ``p.horizon``.

    Returns
    -------
    float
        (1 − margin)·δr over the largest peak per unit error: the heading error [rad] or
        each axis's velocity error [m/s] (maximum, either sign) that alone keeps δr.

    Raises
    ------
    KeyError
        ``key`` not in :data:`ROW_KEYS`, or ``horizon`` not one of :data:`envelope.HORIZONS`.
    """
    return envelope_bounds(p)[(key, horizon or p.horizon)].bound
