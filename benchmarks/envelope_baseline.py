"""Today's envelope search, frozen: the baseline of the vectorised one.

A copy of the search of ``derivations/specification/envelope.py`` as it was
before it was vectorised (commit 4c3abe0): one flight at a time, the derived
blocks lambdified from SymPy in the process, the channel response by FFT
convolution, the refinement by ``scipy.optimize.minimize_scalar`` on
whole-flight responses. Nothing here is cached.

``benchmarks/bench_envelope.py`` times it against the package's search in the
same run, and ``tests/test_envelope_fast.py`` checks that the package's search
gives the same flights, responses, governing flights and bounds. Do not edit
(except to follow a rename of the package's data classes or parameters): it is
the reference the fast search is measured and checked against.

Entry point: :func:`envelope_compute` (= ``_envelope_compute``), the unit
search of a normalised parameter set (δr = 1, margin 0).
"""
from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import sympy as sp

from derivations.specification.envelope import Flight, Manoeuvre, RowBound, comparable  # the data (and the comparison), not the algorithm
from derivations.specification.params import Parameters
from derivations.theory import symbols as S

ROW_KEYS = ("gyro.drift", "gyro.scale_factor", "gyro.misalignment",
            "accel.bias", "accel.scale_factor", "accel.misalignment")
#: row -> the error symbols of its axes (the order of the response arrays)
ROW_ERRORS = {
    "gyro.drift": tuple(S.gyro_drift.values()),
    "gyro.scale_factor": tuple(S.gyro_scale.values()),
    "gyro.misalignment": tuple(S.gyro_mis.values()),
    "accel.bias": tuple(S.accel_bias.values()),
    "accel.scale_factor": tuple(S.accel_scale.values()),
    "accel.misalignment": tuple(S.accel_mis.values()),
}
HORIZONS = ("worst", "outage")
#: seconds of straight flight after the last manoeuvre beyond T_S/2 (worst horizon)
MARGIN_AFTER = 120.0
#: time step of the linear model: the search, and the final evaluation of
#: each governing flight [s] (against the closed forms: 0.05 % and 0.01 %)
DT = 2.0
FINE_DT = 0.5
#: turn-angle grid: this many equal steps up to the largest heading change
ANGLE_STEPS = 8


# --------------------------------------------------------------------------
# the flights of the envelope
# --------------------------------------------------------------------------

def segments(flight: Flight, p: Parameters, g: float):
    """The trajectory segments of a flight (shared with the strapdown runs)."""
    from derivations.simulation import trajectories as tr
    segs = [tr.straight(flight.start)] if flight.start > 0 else []
    V = flight.speed
    for m in flight.manoeuvres:
        if m.kind == "turn":
            segs.append(tr.turn(m.angle, m.bank, p.roll_rate, V, g))
        else:
            segs.append(tr.speed_change(m.dv, p.acceleration))
            V += m.dv
    return segs


def duration(flight: Flight, p: Parameters) -> float:
    """Time from the loss of GNSS to the end of the last manoeuvre [s]."""
    return float(sum(s.duration for s in segments(flight, p, p.gravity)))


def _turn_angles(p: Parameters):
    top = abs(p.turn_angle)
    return sorted({top * k / ANGLE_STEPS for k in range(1, ANGLE_STEPS + 1)})


def _banks(p: Parameters):
    # the bank enters through the roll-in/roll-out tilt and the turn rate; the
    # instantaneous gyro scale-factor tilt ∝ γ + sin 2γ peaks at 60°
    return sorted({p.bank, min(p.bank, math.pi / 3)})


def _speeds(p: Parameters):
    return sorted({p.speed_min, p.speed})


def _dv_signs(p: Parameters):
    return {"both": (1.0, -1.0), "increase": (1.0,), "decrease": (-1.0,)}[p.delta_v_sign]


def _orders(p: Parameters):
    """Every order of up to ``turns`` turns and ``speed_changes`` speed changes."""
    out = set()
    for nt in range(p.turns + 1):
        for ns in range(p.speed_changes + 1):
            if nt + ns == 0:
                continue
            for perm in set(itertools.permutations("T" * nt + "S" * ns)):
                out.add(perm)
    return sorted(out, key=lambda o: (len(o), o))


def flights(p: Parameters, timing: bool = True) -> list[Flight]:
    """The enumerated flights of the envelope (docs/modules/specification_envelope.md).

    A sequence is kept only if every turn fits the roll rate and bank (the
    heading change of the roll-in and roll-out ramps alone must not exceed
    it) and the speed stays within [speed_min, speed]. Same-direction
    sequences are kept only up to a total heading change of 360°, and only
    when every turn takes the largest angle (smaller ones are covered by a
    single turn of their sum when that is within the largest heading change).
    """
    angles = _turn_angles(p)
    out = [Flight((), p.speed)]
    for order in _orders(p):
        nt = order.count("T")
        turn_sets = []
        if nt:
            # direction patterns: first turn right (a mirror flight is covered
            # by both directions of single turns, and the sign search)
            dirs = [(1.0,) + d for d in itertools.product((1.0, -1.0), repeat=nt - 1)]
            if not p.reversals:
                dirs = [d for d in dirs if all(x == d[0] for x in d)]
            grids = [angles] if nt == 1 else [[angles[len(angles) // 2 - 1], angles[-1]]] * nt
            for d in dirs:
                for mags in itertools.product(*grids):
                    if nt > 1 and all(x == d[0] for x in d) and sum(mags) > 2 * math.pi + 1e-9:
                        continue
                    turn_sets.append(tuple(s * a for s, a in zip(d, mags)))
            if nt == 1:
                turn_sets += [(-a,) for a in angles]
        else:
            turn_sets = [()]
        dv_sets = list(itertools.product(_dv_signs(p), repeat=order.count("S")))
        for v0 in _speeds(p):
            for bank in _banks(p):
                if nt == 0 and bank != p.bank:
                    continue
                for ts in turn_sets:
                    for dvs in dv_sets:
                        it_t, it_s = iter(ts), iter(dvs)
                        man, V, ok = [], v0, True
                        for k in order:
                            if k == "T":
                                a = next(it_t)
                                ok = _turn_fits(a, bank, p, V)
                                man.append(Manoeuvre("turn", angle=a, bank=bank))
                            else:
                                dv = next(it_s) * abs(p.delta_v)
                                V += dv
                                ok = p.speed_min - 1e-9 <= V <= p.speed + 1e-9
                                man.append(Manoeuvre("speed", dv=dv))
                            if not ok:
                                break
                        if ok:
                            out.append(Flight(tuple(man), v0))
    if timing:
        timed = []
        for f in out[1:]:
            d = duration(f, p)
            for start in sorted({0.0, max(0.0, 0.5 * (p.outage - d)), max(0.0, p.outage - d)}):
                if start > 0 and start + 1e-9 >= p.outage:
                    continue
                timed.append(Flight(f.manoeuvres, f.speed, round(start, 3)))
        out = out[:1] + timed
    # drop exact duplicates, keep order
    seen, uniq = set(), []
    for f in out:
        if f not in seen:
            seen.add(f)
            uniq.append(f)
    return uniq


def turn_ramps(bank: float, p: Parameters, V: float) -> float:
    """Heading change [rad] of the roll-in and roll-out ramps of a coordinated
    turn at ``bank``, roll rate ``p.roll_rate`` and speed ``V`` (the smallest
    turn that can be flown; :func:`derivations.simulation.trajectories.turn`)."""
    from derivations.simulation import trajectories as tr
    return tr.turn_ramps(bank, p.roll_rate, V, p.gravity)


def _turn_fits(angle, bank, p, V):
    return abs(angle) >= turn_ramps(bank, p, V) - 1e-12


# --------------------------------------------------------------------------
# the derived building blocks, lambdified once
# --------------------------------------------------------------------------

@lru_cache(maxsize=None)
def _blocks():
    from derivations.theory.channel import velocity_step_response
    from derivations.theory.sensor_models import error_lines
    from derivations.theory.turn import _c_nb, phi, psi
    C = _lambdify_matrix((psi, phi), _c_nb(psi, phi))
    h = sp.lambdify((S.t, S.R, S.g), sp.simplify(velocity_step_response() / S.dv0), "numpy")
    jac = {}
    for kind, x in (("gyro", S.w), ("accel", S.a)):
        lines = error_lines(kind)
        xs = [x[i] for i in S.AXES]
        for key, errs in ROW_ERRORS.items():
            if not key.startswith(kind):
                continue
            M = sp.Matrix([[sp.diff(lines[i], e) for e in errs] for i in S.AXES])
            jac[key] = _lambdify_matrix(xs, M)
    return C, h, jac


def _lambdify_matrix(args, M):
    """``f(*arrays) -> ndarray (rows, cols, n)``: a SymPy matrix, elementwise."""
    fns = [[sp.lambdify(args, e, "numpy") for e in row] for row in M.tolist()]

    def f(*xs):
        n = np.broadcast(*xs).shape
        return np.array([[np.broadcast_to(np.asarray(fn(*xs), dtype=float), n) for fn in row]
                         for row in fns])
    return f


@dataclass
class Response:
    """Per-unit-error responses of every row along one flight."""

    flight: Flight
    time: np.ndarray                 # [s]
    rows: dict                       # key -> (n_axes, T, 2) δr per unit error [m]
    events: dict

    def masks(self, p: Parameters) -> dict:
        """horizon -> (drift mask, manoeuvre-row mask) over ``time``."""
        t = self.time
        out_mask = t <= p.outage + 1e-9
        end = self.events.get("manoeuvre_end", 0.0)
        worst = t <= end + p.schuler_period / 2 + MARGIN_AFTER + 1e-9
        return {"outage": (out_mask, out_mask), "worst": (out_mask, worst)}


#: Earth's rotation rate [rad/s] (WGS84), for the gyros' reading of it
EARTH_RATE = 7.292115e-5


def response(flight: Flight, p: Parameters, dt: float = DT, earth: bool = False) -> Response:
    """δr(t) per unit error of every axis of every row, along ``flight``.

    With ``earth`` the gyros also read the Earth rate and the transport rate
    (the flight starts heading north at ``p.latitude``): their scale factors
    and misalignments then leak those rates too. The paper's model and the
    bounds leave them out (``earth=False``); the prediction of
    :mod:`derivations.specification.predict` includes them, since for an industrial unit
    with milliradian misalignments they are not small.
    """
    from derivations.simulation import trajectories as tr
    C_fn, h_fn, jac = _blocks()
    g, R = p.gravity, p.radius
    segs = segments(flight, p, g)
    tail = p.schuler_period / 2 + MARGIN_AFTER + dt
    d = sum(s.duration for s in segs)
    segs = segs + [tr.straight(max(tail, p.outage - d + dt))]
    t, V, hd, roll, events = tr.sample(segs, flight.speed, dt)
    n = len(t)
    # midpoint attitude and the body-rate increments of each step
    hm, rm = 0.5 * (hd[1:] + hd[:-1]), 0.5 * (roll[1:] + roll[:-1])
    C = C_fn(hm, rm)                    # (3, 3, n-1) body -> level
    dpsi, droll = np.diff(hd), np.diff(roll)
    # body rates: C_nbᵀ·(ψ̇ U) + φ̇ e_X ; U = level axis 1 (paper: N1, U, E1)
    w_b = C[1] * (dpsi / dt)                                 # (C_nbᵀ U)_i = C_nb[1, i]
    w_b[0] += droll / dt
    # level-frame velocity and acceleration (N1, E1), at the midpoints
    vn, ve = V * np.cos(hd), V * np.sin(hd)
    if earth:
        lat = p.latitude
        vm_n, vm_e = 0.5 * (vn[1:] + vn[:-1]), 0.5 * (ve[1:] + ve[:-1])
        # Earth rate + transport rate in (N1, U, E1), N1 = north at the start
        w_n = np.stack([EARTH_RATE * math.cos(lat) + vm_e / R,
                        EARTH_RATE * math.sin(lat) + vm_e * math.tan(lat) / R,
                        -vm_n / R])
        w_b = w_b + np.einsum("jin,jn->in", C, w_n)
    an, ae = np.diff(vn) / dt, np.diff(ve) / dt
    f_n = np.stack([an, np.full(n - 1, g), ae])            # (3, n-1)
    f_b = np.einsum("jin,jn->in", C, f_n)                  # C_nbᵀ·f_n
    # levelling: straight level flight on the initial heading, before anything
    C0 = C_fn(np.array([hd[0]]), np.array([0.0]))
    f_b0 = np.einsum("jin,jn->in", C0, np.array([[0.0], [g], [0.0]]))
    kernel = np.asarray(h_fn(np.arange(n) * dt + 0.5 * dt, R, g), dtype=float)
    forcing = {}
    for key, errs in ROW_ERRORS.items():
        m = len(errs)
        x = w_b if key.startswith("gyro") else f_b
        J = jac[key](*x)                                    # (3, m, n-1)
        d_n = np.einsum("ijn,jkn->ikn", C, J)               # level frame, per unit error
        if key.startswith("gyro"):
            inc = d_n * dt                                  # ψ increment of each step
            psi_n = np.cumsum(inc, axis=2) - 0.5 * inc      # (3, m, n-1) at the midpoints
            Fn = g * psi_n[2] - psi_n[1] * ae              # [−ψ×f]_N1
            Fe = -g * psi_n[0] + psi_n[1] * an             # [−ψ×f]_E1
        else:
            d0 = np.einsum("ijn,jkn->ikn", C0, jac[key](*f_b0))   # at levelling
            Fn = d_n[0] - d0[0]
            Fe = d_n[2] - d0[2]
        forcing[key] = np.stack([Fn, Fe], axis=-1) * dt   # (m, n-1, 2) impulses
    # δr = h * F for every axis at once (one FFT of the kernel per flight)
    allF = np.concatenate([forcing[k] for k in ROW_ERRORS], axis=0)   # (24, n-1, 2)
    conv = _causal_convolve(np.moveaxis(allF, 1, -1), kernel[: n - 1])  # (24, 2, n-1)
    full = np.zeros((allF.shape[0], n, 2))
    full[:, 1:, :] = np.moveaxis(conv, -1, 1)
    rows, i = {}, 0
    for key, errs in ROW_ERRORS.items():
        rows[key] = full[i:i + len(errs)]
        i += len(errs)
    return Response(flight, t, rows, events)


def _causal_convolve(f, k):
    """Causal convolution along the last axis: (f * k)[j] = Σ_{i≤j} f[i]·k[j−i]."""
    n = f.shape[-1]
    size = 1 << int(math.ceil(math.log2(2 * n)))
    out = np.fft.irfft(np.fft.rfft(f, size) * np.fft.rfft(k, size), size)
    return out[..., :n]


@lru_cache(maxsize=None)
def _sign_patterns(m: int) -> np.ndarray:
    """The 2^(m−1) sign patterns with a leading +1 (the global sign is free)."""
    return np.array([(1.0,) + r for r in itertools.product((1.0, -1.0), repeat=m - 1)])


def worst_signs_peak(E: np.ndarray, mask: np.ndarray):
    """max over sign patterns and masked times of |Σ sᵢ Eᵢ(t)|: (peak, signs, time index).

    Exact: every pattern is evaluated (n ≤ 6 axes: at most 32).
    """
    return _peaks(E, {"m": mask})["m"]


def _peaks(E: np.ndarray, masks: dict) -> dict:
    """:func:`worst_signs_peak` for several masks of one response, one product."""
    m = E.shape[0]
    Sg = _sign_patterns(m)
    xy = np.tensordot(Sg, E, axes=1)                       # (P, T, 2)
    norm = np.hypot(xy[..., 0], xy[..., 1])
    out = {}
    for name, mask in masks.items():
        idx = np.flatnonzero(mask)
        if not len(idx) or not np.any(norm[:, idx]):
            out[name] = (0.0, (1.0,) * m, 0)
            continue
        sub = norm[:, idx]
        j, k = np.unravel_index(int(np.argmax(sub)), sub.shape)
        out[name] = (float(sub[j, k]), tuple(Sg[j]), int(idx[k]))
    return out


# --------------------------------------------------------------------------
# the envelope bounds
# --------------------------------------------------------------------------

def _row_peak(f: Flight, p: Parameters, key: str, h: str, dt: float):
    r = response(f, p, dt)
    masks = r.masks(p)[h]
    peak, signs, k = worst_signs_peak(r.rows[key], masks[0] if key == "gyro.drift" else masks[1])
    return peak, signs, float(r.time[k])


def _refine(f: Flight, p: Parameters, key: str, h: str, dt: float, best):
    """Local search around a governing flight: each turn angle and the start
    time, coordinate-wise, by bounded scalar maximisation (scipy)."""
    from scipy.optimize import minimize_scalar
    step = abs(p.turn_angle) / ANGLE_STEPS

    def variant(i, x):
        if i == "start":
            return Flight(f.manoeuvres, f.speed, float(x))
        man = list(f.manoeuvres)
        m = man[i]
        man[i] = Manoeuvre("turn", angle=math.copysign(float(x), m.angle), bank=m.bank)
        return Flight(tuple(man), f.speed, f.start)

    def value(i, x):
        v = variant(i, x)
        try:
            if i != "start" and not _turn_fits(v.manoeuvres[i].angle, v.manoeuvres[i].bank, p, _speed_at(v, i)):
                return 0.0
            if v.start >= p.outage:
                return 0.0
            peak = _row_peak(v, p, key, h, dt)[0]
            exact[(i, float(x))] = peak
            return comparable(peak)
        except ValueError:
            return 0.0

    # the one change since it was frozen: the search compares peaks to 10 digits
    # (derivations.specification.envelope.COMPARE_DIGITS), and keeps the exact value
    exact = {}

    for i, m in enumerate(f.manoeuvres):
        if m.kind != "turn":
            continue
        a = abs(m.angle)
        lo, hi = max(step / 4, a - step), min(abs(p.turn_angle), a + step)
        res = minimize_scalar(lambda x: -value(i, x), bounds=(lo, hi), method="bounded",
                              options={"xatol": math.radians(0.5)})
        if -res.fun > comparable(best[0]):
            f = variant(i, res.x)
            best = (exact[(i, float(res.x))],) + _row_peak(f, p, key, h, dt)[1:] + (f,)
    if f.manoeuvres:
        d = duration(f, p)
        top = max(0.0, p.outage - d) if h == "outage" or key == "gyro.drift" else max(0.0, p.outage - 1.0)
        if top > 0:
            res = minimize_scalar(lambda x: -value("start", x), bounds=(0.0, top), method="bounded",
                                  options={"xatol": 5.0})
            if -res.fun > comparable(best[0]):
                f = variant("start", res.x)
                best = (exact[("start", float(res.x))],) + _row_peak(f, p, key, h, dt)[1:] + (f,)
    return best


def _speed_at(f: Flight, i: int) -> float:
    V = f.speed
    for m in f.manoeuvres[:i]:
        V += m.dv
    return V


#: flights whose peak is within this fraction of the largest count as ties;
#: the simplest of them is named as the governing flight
TIE = 1e-3


def _envelope_compute(p: Parameters, dt: float, refine: bool) -> dict:
    cands = {(k, h): [] for k in ROW_KEYS for h in HORIZONS}
    fl = flights(p)
    for f in fl:
        r = response(f, p, dt)
        masks = r.masks(p)
        for key in ROW_KEYS:
            col = 0 if key == "gyro.drift" else 1
            res = _peaks(r.rows[key], {h: masks[h][col] for h in HORIZONS})
            for h, (peak, signs, k) in res.items():
                cands[(key, h)].append((peak, signs, float(r.time[k]), f))
    out = {}
    for (key, h), cs in cands.items():
        top = max(c[0] for c in cs)
        if top <= 0:
            out[(key, h)] = RowBound(key, h, math.inf, math.inf, 0.0, None, (), 0.0, len(fl))
            continue
        # the simplest flight among the ties: fewest manoeuvres, earliest start
        best = min((c for c in cs if c[0] >= (1 - TIE) * top),
                   key=lambda c: (len(c[3].manoeuvres), c[3].start, -c[0]))
        if refine and best[3].manoeuvres:
            best = _refine(best[3], p, key, h, dt, best)
        f = best[3]
        peak, signs, tk = _row_peak(f, p, key, h, FINE_DT)
        # the bound must cover the largest peak found, not only the named flight's
        peak = max(peak, top * peak / best[0]) if best[0] > 0 else peak
        lin = p.delta_r / peak
        out[(key, h)] = RowBound(key, h, float((1 - p.margin) * lin), float(lin), float(peak), f,
                                 tuple(float(x) for x in signs), float(tk), len(fl))
    return out



envelope_compute = _envelope_compute
