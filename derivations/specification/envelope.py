"""The flight envelope, and the single-error bounds that hold for every flight in it.

The paper bounds each error on one manoeuvre flown alone; this module declares the
flights an outage may contain (the *envelope*, from the parameter file: :func:`flights`,
with :func:`loss_in_turn_flights` when GNSS may be lost in a turn) and finds, for each
row of :data:`ROW_KEYS`, the largest error that keeps the horizontal position error
within δr on all of them.

* :func:`response`, :func:`sampled_rows`: the linear ψ-angle model, δr(t) per unit error
  of every axis of every row along one flight (or any sampled motion);
* :func:`envelope_bounds`: ``{(row, horizon): RowBound}``, each row's bound, governing
  flight, worst signs and peak time; :func:`bound`, :func:`governing_flight` read one row;
* :func:`verification_flights`: the flights the strapdown verification flies.

Units are SI (m, s, rad, m/s, m/s²; a bound in its row's SI unit). The horizons
(:data:`HORIZONS`): ``"outage"`` (within δr up to t_out) and ``"worst"`` (the paper's
reading: the peak up to the last manoeuvre's end + T_S/2 + 120 s; the drift row at
t ≤ t_out in both). A bound is (1 − m)·δr / (the largest peak per unit error), with the
model margin m (``requirement.margin``) for what the linear model leaves out.

The method in detail: docs/modules/specification_envelope.md.
"""
from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..common.cache import disk_cache
from ..common.constants import EARTH_RATE  # the gyros' reading of the Earth's rotation
from ..generated import linear_model as LM
from ..theory import symbols as S
from .params import Parameters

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

@dataclass(frozen=True)
class Manoeuvre:
    """One manoeuvre: a turn (signed heading change [rad], bank [rad]) or a
    speed change (signed dV [m/s]).

    ``in_progress``: a turn already at its bank when GNSS is lost (its roll-in
    flown while aided, :func:`derivations.simulation.trajectories.turn`);
    ``angle`` is then the heading change still to come. Only a flight's first
    manoeuvre, at the loss (``start`` 0), is in progress."""

    kind: str                 # "turn" | "speed"
    angle: float = 0.0
    bank: float = 0.0
    dv: float = 0.0
    in_progress: bool = False

    def describe(self) -> str:
        if self.kind == "turn":
            side = "right" if self.angle >= 0 else "left"
            if self.in_progress:
                return (f"the {side} turn at {math.degrees(self.bank):.0f}° bank in progress at the "
                        f"loss, {abs(math.degrees(self.angle)):.0f}° more")
            return f"{abs(math.degrees(self.angle)):.0f}° {side} turn at {math.degrees(self.bank):.0f}° bank"
        return f"speed change {self.dv:+.0f} m/s".replace("-", "\u2212")


@dataclass(frozen=True)
class Flight:
    """A flight of the envelope: manoeuvres flown back to back from ``start``
    [s after the loss of GNSS] at the initial speed ``speed`` [m/s]."""

    manoeuvres: tuple
    speed: float
    start: float = 0.0

    @property
    def in_turn(self) -> bool:
        """GNSS is lost in a turn: the first manoeuvre is in progress at t = 0."""
        return bool(self.manoeuvres) and self.manoeuvres[0].in_progress

    @property
    def family(self) -> str:
        kinds = [m.kind for m in self.manoeuvres]
        turns = [m for m in self.manoeuvres if m.kind == "turn"]
        if not kinds:
            return "straight"
        if self.in_turn:
            return "loss in a turn" + ("" if len(kinds) == 1 else
                                       ", then " + ("turn" if kinds[1] == "turn" else "speed change"))
        if kinds == ["turn"]:
            return "single turn"
        if kinds == ["speed"]:
            return "speed change"
        if all(k == "turn" for k in kinds):
            rev = any(a.angle * b.angle < 0 for a, b in zip(turns, turns[1:]))
            return "S-turn" if rev else "turns, same direction"
        return " + ".join("turn" if k == "turn" else "speed change" for k in kinds)

    def describe(self) -> str:
        if not self.manoeuvres:
            return f"straight level flight at {self.speed:.0f} m/s"
        body = ", then ".join(m.describe() for m in self.manoeuvres)
        if self.in_turn:
            return f"{body} (GNSS lost in the turn, speed {self.speed:.0f} m/s)"
        when = "at the loss of GNSS" if self.start == 0 else f"from t = {self.start / 60:.1f} min"
        return f"{body} ({when}, initial speed {self.speed:.0f} m/s)"


def segments(flight: Flight, p: Parameters, g: float):
    """The trajectory segments of a flight (shared with the strapdown runs).

    ``g`` is the gravity the turns are coordinated in: the file's for the linear
    model, pyins' (WGS 84 at the file's latitude and altitude) for the strapdown
    runs. The envelope lets a turn be as short as its ramps in the file's gravity
    (a turn in progress at the loss: its roll-out alone); where ``g`` is larger,
    such a turn is flown as its ramps alone in ``g``, a heading change larger by
    the ratio of the two gravities (rather than a turn that cannot be flown).

    Parameters
    ----------
    flight : Flight
        The flight: its manoeuvres (turns: signed heading change [rad], positive to
        the right, and bank [rad]; speed changes: signed dV [m/s]) flown back to back
        after ``flight.start`` [s] of straight flight, from the speed ``flight.speed`` [m/s].
    p : Parameters
        The parameter set; reads the roll rate ``p.roll_rate`` [rad/s], the longitudinal
        acceleration ``p.acceleration`` [m/s²] and the file's gravity ``p.gravity`` [m/s²].
    g : float
        Gravity the turns are coordinated in [m/s²].

    Returns
    -------
    list of derivations.simulation.trajectories.Segment
        A straight segment of ``flight.start`` [s] when it is positive, then one
        segment per manoeuvre: a coordinated level turn
        (:func:`derivations.simulation.trajectories.turn`) or a speed change at
        ``p.acceleration`` (:func:`derivations.simulation.trajectories.speed_change`).
        Empty for straight flight from t = 0.

    Raises
    ------
    ValueError
        A manoeuvre that cannot be flown: a turn whose heading change is smaller than
        its ramps' at ``g`` = ``p.gravity``, a bank outside (0, π/2), a roll rate, speed
        or acceleration that is not positive.
    """
    from ..simulation import trajectories as tr
    segs = [tr.straight(flight.start)] if flight.start > 0 else []
    V = flight.speed
    for m in flight.manoeuvres:
        if m.kind == "turn":
            angle = m.angle
            least = tr.least_turn(m.bank, p.roll_rate, V, g, m.in_progress)
            if g != p.gravity and abs(angle) < least:
                angle = math.copysign(least, angle)
            segs.append(tr.turn(angle, m.bank, p.roll_rate, V, g, m.in_progress))
        else:
            segs.append(tr.speed_change(m.dv, p.acceleration))
            V += m.dv
    return segs


def duration(flight: Flight, p: Parameters) -> float:
    """Time from the loss of GNSS to the end of the last manoeuvre [s].

    The sum of the durations of :func:`segments` in the file's gravity, the straight
    flight before the first manoeuvre (``flight.start``) included.

    Parameters
    ----------
    flight : Flight
        The flight.
    p : Parameters
        The parameter set (roll rate [rad/s], acceleration [m/s²], gravity [m/s²]).

    Returns
    -------
    float
        The duration [s]: ``flight.start`` plus the manoeuvres' durations (0 for
        straight flight from t = 0).

    Raises
    ------
    ValueError
        As :func:`segments`: a manoeuvre that cannot be flown.
    """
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
    """The enumerated flights of the envelope (the family: docs/modules/specification_envelope.md).

    Every order of up to ``p.turns`` turns and ``p.speed_changes`` speed changes is
    flown from both ends of the speed range (``p.speed_min``, ``p.speed``), at the
    largest bank ``p.bank`` and at min(``p.bank``, 60°) (speed changes alone at
    ``p.bank`` only), each speed change of magnitude ``|p.delta_v|`` with every sign
    ``p.delta_v_sign`` allows. A single turn takes every angle of the grid of
    :data:`ANGLE_STEPS` equal steps up to ``|p.turn_angle|``, right and left; in a
    sequence of two or more turns each turn is half the largest heading change or
    the largest, the first to the right (a mirror flight is covered by both
    directions of single turns, and the sign search), the others either way with
    ``p.reversals``, else the same way.

    A sequence is kept only if every turn fits the roll rate and bank (the
    heading change of the roll-in and roll-out ramps alone must not exceed it) and
    the speed stays within [speed_min, speed]. Same-direction sequences are kept
    only up to a total heading change of 360°.

    Parameters
    ----------
    p : Parameters
        The envelope: ``turns``, ``speed_changes``, ``reversals``, ``delta_v_sign``,
        ``turn_angle`` [rad], ``bank`` [rad], ``roll_rate`` [rad/s], ``delta_v`` [m/s],
        ``acceleration`` [m/s²], ``speed_min`` and ``speed`` [m/s], ``outage`` [s], and the
        ``aided`` section (:func:`loss_in_turn_flights`).
    timing : bool
        True (default): every sequence, of duration d [s] (:func:`duration`), starts at
        0, halfway, ½·(t_out − d), and at the end of the outage, t_out − d (a start
        below 0 is taken as 0; starts rounded to 1 ms; a positive start at or after
        t_out is dropped). False: every sequence starts at 0.

    Returns
    -------
    list of Flight
        The straight level flight at ``p.speed`` first, then the manoeuvre sequences
        at their starts, then :func:`loss_in_turn_flights`; exact duplicates dropped,
        the order kept.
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
    out += loss_in_turn_flights(p)
    # drop exact duplicates, keep order
    seen, uniq = set(), []
    for f in out:
        if f not in seen:
            seen.add(f)
            uniq.append(f)
    return uniq


#: the grid of the heading change still to come when GNSS is lost in a turn:
#: this many equal steps from one ramp's to the aided turn's less one ramp's
LOSS_STEPS = 4


def loss_turn(p: Parameters):
    """The turn in which GNSS may be lost (the aided pattern's), or None.

    Parameters
    ----------
    p : Parameters
        The parameter set; reads its ``aided`` section (``p.aided``, an
        :class:`derivations.specification.params.Aided` or None).

    Returns
    -------
    tuple of float, or None
        ``(bank, turn angle)``: the aided turn's bank [rad] and the magnitude of its
        heading change [rad], when ``aided.flown = turns`` and ``aided.loss = turn``;
        None for the loss in straight flight (no ``aided`` section, ``aided.loss =
        straight``, or an aided pattern without turns).
    """
    a = getattr(p, "aided", None)
    if a is None or a.loss != "turn" or a.flown != "turns":
        return None
    return a.bank, abs(a.turn_angle)


def _remaining_limits(p: Parameters, bank: float, angle: float) -> tuple[float, float]:
    """The heading change still to come in a turn in progress at the loss: from
    its roll-out alone (the loss at the end of the held bank) to the turn less
    its roll-in (the loss as the bank is reached)."""
    one = least_turn(bank, p, p.speed, in_progress=True)
    return one, angle - one


def loss_in_turn_flights(p: Parameters) -> list:
    """The flights in which GNSS is lost in a turn (:func:`loss_turn`).

    The aircraft is at the aided turn's bank at t = 0 (the filter levelled at
    that attitude: the tilt balances the accelerometer errors in the turn's
    specific force, see :func:`_kinematics`) and at the aided speed, the file's
    ``flight.speed`` (``p.speed``); the rest of the turn, right or left, on a grid of
    :data:`LOSS_STEPS` steps of the heading change still to come, is flown
    alone, or followed by one manoeuvre of the envelope: a turn of each angle
    of the single turns' grid, the same way or (with reversals) the other way
    (when the envelope allows two turns: the turn in progress is one of the
    outage's), or a speed change of each allowed sign. As in every sequence of
    the envelope, the manoeuvres follow each other without a straight leg.
    Empty when the loss is in straight flight.

    Parameters
    ----------
    p : Parameters
        The parameter set: the aided turn (``p.aided``: bank [rad], heading change
        [rad]), the envelope's ``turns``, ``reversals``, ``speed_changes``,
        ``delta_v_sign``, ``turn_angle`` [rad], ``bank`` [rad], ``roll_rate`` [rad/s],
        ``delta_v``, ``speed_min`` and ``speed`` [m/s].

    Returns
    -------
    list of Flight
        Each starting at t = 0 (``start`` 0) at ``p.speed`` [m/s] with the turn in
        progress (``in_progress``; angle: the signed heading change still to come
        [rad], from the roll-out alone to the aided turn less its roll-in, positive
        right), right ones first; empty when the loss is in straight flight or the
        aided turn is too short to be in progress.
    """
    lt = loss_turn(p)
    if lt is None:
        return []
    bank, angle = lt
    lo, hi = _remaining_limits(p, bank, angle)
    if hi < lo - 1e-12:
        return []
    rest = sorted({lo + (hi - lo) * k / LOSS_STEPS for k in range(LOSS_STEPS + 1)})
    out = []
    for d in (1.0, -1.0):
        follow = [()]
        if p.turns >= 2:        # the turn in progress is one of the outage's turns
            for e in ((1.0, -1.0) if p.reversals else (1.0,)):
                for a in _turn_angles(p):
                    if _turn_fits(e * d * a, p.bank, p, p.speed):
                        follow.append((Manoeuvre("turn", angle=e * d * a, bank=p.bank),))
        if p.speed_changes >= 1:
            for sgn in _dv_signs(p):
                dv = sgn * abs(p.delta_v)
                if p.speed_min - 1e-9 <= p.speed + dv <= p.speed + 1e-9:
                    follow.append((Manoeuvre("speed", dv=dv),))
        for x in rest:
            first = Manoeuvre("turn", angle=d * x, bank=bank, in_progress=True)
            out += [Flight((first,) + f, p.speed) for f in follow]
    return out


def least_turn(bank: float, p: Parameters, V: float, in_progress: bool = False) -> float:
    """The smallest heading change of a coordinated turn at ``bank``.

    At roll rate ``p.roll_rate``, speed ``V`` and the file's gravity: its roll-in and
    roll-out, or its roll-out alone ``in_progress``
    (:func:`derivations.simulation.trajectories.least_turn`).

    Parameters
    ----------
    bank : float
        Bank of the turn [rad] (its magnitude).
    p : Parameters
        The parameter set; reads ``p.roll_rate`` [rad/s] and ``p.gravity`` [m/s²].
    V : float
        Speed [m/s].
    in_progress : bool
        The turn is already at its bank at the start (GNSS lost in the turn): its
        roll-out alone counts (default False: both ramps).

    Returns
    -------
    float
        The heading change [rad]: 2·(g/(V·p))·(−ln cos φ) for both ramps, p the roll
        rate and φ the bank, half of it ``in_progress``.
    """
    from ..simulation import trajectories as tr
    return tr.least_turn(bank, p.roll_rate, V, p.gravity, in_progress)


def _turn_fits(angle, bank, p, V, in_progress=False):
    if in_progress:     # the roll-out alone, within the aided turn
        lt = loss_turn(p)
        lo, hi = _remaining_limits(p, bank, lt[1] if lt else 0.0)
        return lo - 1e-12 <= abs(angle) <= hi + 1e-12
    return abs(angle) >= least_turn(bank, p, V) - 1e-12


# --------------------------------------------------------------------------
# the linear model along one flight
# --------------------------------------------------------------------------
# Every formula is the derived one, printed by derivations.codegen into
# derivations/generated/linear_model.py: the attitude C_nb(ψ, φ), the error
# lines of every row in the level frame (C_nb·∂δ/∂e), the channel's
# velocity-step response h and its split h(a − s) = Σ_k u_k(a)·v_k(s). The
# steps below are the plain sums of docs/modules/specification_envelope.md; the
# search (further down) evaluates the same sums for many flights at once.

def psi_form_check() -> bool:
    """(3)-(4) with α = ψ + δr/R give ψ̇ = δω and δr̈ = −ν²δr − gψ + δa.

    Symbolic (SymPy): substitutes α = ψ + δr/R into the channel's kinematic model
    (:func:`derivations.theory.channel.kinematic_model`), with ν² = g/R.

    Returns
    -------
    bool
        True when both identities simplify to zero.
    """
    import sympy as sp

    from ..theory.channel import kinematic_model
    dv_rate, alpha_rate = kinematic_model()
    r = sp.Function("r", real=True)(S.t)
    ps = sp.Function("psi", real=True)(S.t)
    subs = {S.alpha(S.t): ps + r / S.R, S.dv(S.t): r.diff(S.t)}
    # ψ̇ = α̇ − δv/R
    psi_rate = sp.simplify(alpha_rate.subs(subs) - r.diff(S.t) / S.R)
    r_acc = sp.simplify(dv_rate.subs(subs))
    return (sp.simplify(psi_rate - S.dw) == 0
            and sp.simplify(r_acc - (-S.g / S.R * r - S.g * ps + S.da)) == 0)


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


def _segments(flight: Flight, p: Parameters, dt: float):
    """The flight's segments, followed by straight flight long enough for the worst
    horizon and the outage."""
    from ..simulation import trajectories as tr
    segs = segments(flight, p, p.gravity)
    tail = p.schuler_period / 2 + MARGIN_AFTER + dt
    d = sum(s.duration for s in segs)
    return segs + [tr.straight(max(tail, p.outage - d + dt))]


def _sample(flight: Flight, p: Parameters, dt: float):
    """The flight sampled on t = k·dt: ``(t, V, ψ, φ, events)``."""
    from ..simulation import trajectories as tr
    return tr.sample(_segments(flight, p, dt), flight.speed, dt)


def _kinematics(V, hd, roll, hd0, dt: float, p: Parameters, earth: bool = False, roll0=0.0):
    """What the error lines read at the midpoint of every step of a sampled flight.

    ``V``, ``hd``, ``roll``: speed [m/s], heading and bank [rad] at the samples
    (last axis; leading axes are flights); ``hd0``, ``roll0``: the heading and
    the bank at the loss of GNSS (levelling). Returns ``(C, w_b, f_b, an, ae,
    C0, f_b0)``: the attitude C_nb (3×3 first, body → level N1, U, E1) at the
    midpoints, the body rates w_b = C_nbᵀ·(ψ̇ U) + φ̇ X, the specific force
    f_b = C_nbᵀ·(a_N1, g, a_E1), the level accelerations, and C_nb and f_b of the
    flight at the loss, where the aided solution was levelled: straight level
    flight on ``hd0`` (``roll0`` = 0), or the coordinated turn at bank ``roll0``
    (a loss in a turn: the centripetal acceleration g·tan φ₀ to the turn's side,
    (−sin ψ₀, cos ψ₀)·g·tan φ₀ in (N1, E1); the tilt the filter leaves balances
    the accelerometer errors in that specific force).
    """
    g, R = p.gravity, p.radius
    # midpoint attitude and the body-rate increments of each step
    hm, rm = 0.5 * (hd[..., 1:] + hd[..., :-1]), 0.5 * (roll[..., 1:] + roll[..., :-1])
    C = _matrix(LM.c_nb(hm, rm), np.shape(hm))                # (3, 3, ..., n−1) body -> level
    dpsi, droll = np.diff(hd, axis=-1), np.diff(roll, axis=-1)
    # body rates: C_nbᵀ·(ψ̇ U) + φ̇ e_X ; U = level axis 1 (paper: N1, U, E1)
    w_b = C[1] * (dpsi / dt)                                  # (C_nbᵀ U)_i = C_nb[1, i]
    w_b[0] += droll / dt
    # level-frame velocity and acceleration (N1, E1), at the midpoints
    vn, ve = V * np.cos(hd), V * np.sin(hd)
    if earth:
        lat = p.latitude
        vm_n, vm_e = 0.5 * (vn[..., 1:] + vn[..., :-1]), 0.5 * (ve[..., 1:] + ve[..., :-1])
        # Earth rate + transport rate in (N1, U, E1), N1 = north at the start
        w_n = np.stack([EARTH_RATE * math.cos(lat) + vm_e / R,
                        EARTH_RATE * math.sin(lat) + vm_e * math.tan(lat) / R,
                        -vm_n / R])
        w_b = w_b + np.einsum("ji...,j...->i...", C, w_n)
    an, ae = np.diff(vn, axis=-1) / dt, np.diff(ve, axis=-1) / dt
    f_n = np.stack([an, np.full(np.shape(an), g), ae])
    f_b = np.einsum("ji...,j...->i...", C, f_n)               # C_nbᵀ·f_n
    # levelling: straight level flight on the initial heading, before anything
    hd0 = np.asarray(hd0, dtype=float)[..., None]
    roll0 = np.broadcast_to(np.asarray(roll0, dtype=float)[..., None], np.shape(hd0))
    C0 = _matrix(LM.c_nb(hd0, roll0), np.shape(hd0))
    a0 = g * np.tan(roll0)
    f_b0 = np.einsum("ji...,j...->i...", C0, np.stack([-a0 * np.sin(hd0), np.full_like(hd0, g),
                                                       a0 * np.cos(hd0)]))
    return C, w_b, f_b, an, ae, C0, f_b0


def _matrix(nested, shape) -> np.ndarray:
    """A generated matrix (nested rows of arrays or numbers) as one array ``(rows, cols, *shape)``."""
    out = np.empty((len(nested), len(nested[0])) + tuple(shape))
    for i, row in enumerate(nested):
        for k, e in enumerate(row):
            out[i, k] = e
    return out


def _forcing(keys, kin, dt: float, g: float) -> np.ndarray:
    """The horizontal forcing impulses of the rows ``keys`` per unit error of each
    axis, the rows' axes one after the other: ``(Σm, 2, ..., steps)`` (N1, E1), one
    impulse per step, at its midpoint.

    Gyro rows: ψ = ∫ C_nb·δω_b dt (the increments summed, at the midpoints), and
    F = [−ψ × f]_h = (g·ψ_E1 − ψ_U·a_E1, −g·ψ_N1 + ψ_U·a_N1). Accelerometer rows:
    F = [C_nb·δf_b]_h − [C_nb·δf_b]_h(levelling).
    """
    C, w_b, f_b, an, ae, C0, f_b0 = kin
    shape = np.shape(an)

    def level(key, c, x, shape=shape):
        """C_nb·∂δ/∂e of every axis of the row, level axis first: (3, m, ...) (generated)."""
        return _matrix(getattr(LM, key.replace(".", "_") + "_level")(c, *x), shape)

    out = []
    for key in keys:
        if key.startswith("gyro"):
            inc = level(key, C, w_b) * dt                           # ψ increment of each step
            psi = np.cumsum(inc, axis=-1) - 0.5 * inc              # (3, m, ...) at the midpoints
            out.append(np.stack([g * psi[2] - psi[1] * ae, -g * psi[0] + psi[1] * an], axis=1))
        else:
            D, D0 = level(key, C, f_b), level(key, C0, f_b0, np.shape(C0[0, 0]))
            out.append(np.stack([D[0] - D0[0], D[2] - D0[2]], axis=1))
    return np.concatenate(out) * dt


def _channel(F: np.ndarray, first, dt: float, p: Parameters):
    """δr of the channel after the impulses ``F`` (last axis: steps ``first``,
    ``first`` + 1, …, at the midpoints (i + ½)·dt): δr at the samples after
    each step, ``first`` + 1, ….

    δr(t_{j+1}) = Σ_{i ≤ j} F_i·h(t_j + dt/2 − t_i)
                = Σ_k u_k(t_j + dt/2)·Σ_{i ≤ j} v_k(t_i)·F_i,
    with h split into products (generated): a causal convolution by cumulative
    sums. ``first`` may be an array (one first step per flight, leading axis).
    Returns ``(δr, S)``: δr at those samples and the running sums S_k (the sums
    Σ_{i ≤ j} v_k(t_i)·F_i at every step j).
    """
    j = np.asarray(first)[..., None] + np.arange(F.shape[-1])
    u = LM.kernel_terms_a(j * dt + 0.5 * dt, p.radius, p.gravity)
    v = LM.kernel_terms_s(j * dt, p.radius, p.gravity)
    dr, sums = 0.0, []
    for uk, vk in zip(u, v):
        c = np.cumsum(F * vk, axis=-1)
        dr = dr + uk * c
        sums.append(c)
    return dr, sums


@lru_cache(maxsize=32)
def _kernel_spectrum(n: int, dt: float, R: float, g: float):
    """The FFT of the kernel h((j + ½)·dt), j < n − 1, for the causal convolution
    (f * h)[j] = Σ_{i≤j} f[i]·h[j−i] of n − 1 steps: ``(size, spectrum)``."""
    kernel = np.asarray(LM.velocity_step_response(np.arange(n) * dt + 0.5 * dt, R, g), dtype=float)
    size = 1 << int(math.ceil(math.log2(2 * (n - 1))))
    return size, np.fft.rfft(kernel[: n - 1], size)


def _row_responses(flight: Flight, p: Parameters, dt: float, keys, earth: bool = False):
    """``(t, {key: (m, T, 2)}, events)``: δr per unit error along ``flight``.

    δr = h * F for every axis at once, h(t) the channel's velocity-step response
    at t = (j + ½)·dt, by FFT (one transform of the kernel per flight).
    """
    t, V, hd, roll, events = _sample(flight, p, dt)
    return t, sampled_rows(V, hd, roll, p, dt, keys, earth), events


def sampled_rows(V, hd, roll, p: Parameters, dt: float, keys=ROW_KEYS, earth: bool = False) -> dict:
    """δr per unit error of every axis of the rows ``keys`` along sampled motions.

    The model of :func:`response` for any motion: an envelope flight's, or a real
    track's (:mod:`derivations.flights`). Each motion is levelled at its first
    sample (its attitude and specific force there, the loss of GNSS); δr = h * F
    by FFT.

    Parameters
    ----------
    V : array_like
        Speed [m/s] at the samples t = k·dt (last axis; leading axes are flights).
    hd : array_like
        Heading [rad] from N1 towards E1 (positive to the right), same shape as ``V``.
    roll : array_like
        Bank [rad] (positive in a right turn), same shape as ``V``.
    p : Parameters
        The parameter set; reads ``p.gravity`` [m/s²], ``p.radius`` [m] and, with
        ``earth``, ``p.latitude`` [rad].
    dt : float
        Sample step [s].
    keys : iterable of str
        Row keys of :data:`ROW_ERRORS` (default: all of :data:`ROW_KEYS`).
    earth : bool
        The gyros also read the Earth rate and the transport rate, N1 taken as north
        at ``p.latitude`` (default False: the paper's model).

    Returns
    -------
    dict
        ``{key: ndarray (m, ..., T, 2)}``: δr [m per SI unit of the row's error] of each
        of the row's m axes (in the order of :data:`ROW_ERRORS`), at the T samples,
        in the level frame (N1, E1); zero at the first sample.
    """
    V, hd, roll = (np.asarray(a, dtype=float) for a in (V, hd, roll))
    n = hd.shape[-1]
    kin = _kinematics(V, hd, roll, hd[..., 0], dt, p, earth, roll[..., 0])
    F = _forcing(keys, kin, dt, p.gravity)                               # (Σm, 2, ..., n−1) impulses
    size, spectrum = _kernel_spectrum(n, dt, p.radius, p.gravity)
    conv = np.fft.irfft(np.fft.rfft(F, size) * spectrum, size)[..., : n - 1]   # (Σm, 2, ..., n−1)
    full = np.zeros(F.shape[:-1] + (n,))
    full[..., 1:] = conv
    full = np.ascontiguousarray(np.moveaxis(full, 1, -1))                # (Σm, ..., n, 2)
    rows, i = {}, 0
    for key in keys:
        rows[key] = full[i:i + len(ROW_ERRORS[key])]
        i += len(ROW_ERRORS[key])
    return rows


def response(flight: Flight, p: Parameters, dt: float = DT, earth: bool = False) -> Response:
    """δr(t) per unit error of every axis of every row, along ``flight``.

    With ``earth`` the gyros also read the Earth rate and the transport rate
    (the flight starts heading north at ``p.latitude``): their scale factors
    and misalignments then leak those rates too. The paper's model and the
    bounds leave them out (``earth=False``); the prediction of
    :mod:`derivations.specification.predict` includes them, since for an industrial unit
    with milliradian misalignments they are not small.

    Parameters
    ----------
    flight : Flight
        The flight, from the loss of GNSS at t = 0.
    p : Parameters
        The parameter set (manoeuvre rates, gravity [m/s²], radius [m], outage [s];
        with ``earth`` the latitude [rad]).
    dt : float
        Time step [s] (default :data:`DT`, 2 s).
    earth : bool
        The gyros also read the Earth rate and the transport rate (default False).

    Returns
    -------
    Response
        ``time``: the samples t = k·dt [s] of the flight and the straight flight
        after it (long enough for both horizons); ``rows``: ``{key: ndarray (m, T, 2)}``,
        δr [m per SI unit of the row's error] of each axis of every row of
        :data:`ROW_KEYS` in (N1, E1); ``events``: event times [s] (``manoeuvre_start``,
        ``manoeuvre_end`` when it has manoeuvres, ``end``); ``flight``.

    Raises
    ------
    ValueError
        As :func:`segments`: a manoeuvre that cannot be flown.
    """
    t, rows, events = _row_responses(flight, p, dt, ROW_ERRORS, earth)
    return Response(flight, t, rows, events)


@lru_cache(maxsize=None)
def _sign_patterns(m: int) -> np.ndarray:
    """The 2^(m−1) sign patterns with a leading +1 (the global sign is free)."""
    return np.array([(1.0,) + r for r in itertools.product((1.0, -1.0), repeat=m - 1)])


def worst_signs_peak(E: np.ndarray, mask: np.ndarray):
    """max over sign patterns and masked times of |Σ sᵢ Eᵢ(t)|: (peak, signs, time index).

    Exact: every pattern is evaluated (n ≤ 6 axes: at most 32).

    Parameters
    ----------
    E : ndarray
        ``(m, T, 2)``: δr of each of m axes over T times in (N1, E1) [m, or m per unit
        error], e.g. a row of :attr:`Response.rows`.
    mask : ndarray of bool
        ``(T,)``: the times searched.

    Returns
    -------
    tuple
        ``(peak, signs, k)``: the largest horizontal length |Σ sᵢ Eᵢ(t)| [the unit of
        ``E``], the signs sᵢ (m values ±1.0, the first +1: the global sign is free) and
        the index k of its time; ``(0.0, (1.0, ...), 0)`` when the mask is empty or E
        is zero on it.
    """
    return _peaks(E, {"m": mask})["m"]


#: samples per product in :func:`_peaks`: a larger one makes BLAS start threads, which
#: on a shared machine costs ten times the product (the values are the same)
_PEAK_CHUNK = 2048


def _combinations(E: np.ndarray) -> np.ndarray:
    """Σ sᵢ Eᵢ for every sign pattern s: (m, T, 2) -> (P, T, 2) (by pieces of
    :data:`_PEAK_CHUNK` samples: the same numbers, without BLAS threads)."""
    Sg = _sign_patterns(E.shape[0])
    return np.concatenate([np.tensordot(Sg, E[:, i:i + _PEAK_CHUNK], axes=1)
                           for i in range(0, max(E.shape[1], 1), _PEAK_CHUNK)], axis=1)


def _peaks(E: np.ndarray, masks: dict) -> dict:
    """:func:`worst_signs_peak` for several masks of one response, one product."""
    m = E.shape[0]
    Sg = _sign_patterns(m)
    xy = _combinations(E)                                   # (P, T, 2)
    x, y = xy[..., 0], xy[..., 1]
    sq = x * x + y * y
    out = {}
    for name, mask in masks.items():
        idx = np.flatnonzero(mask)
        sub = sq[:, idx]
        top = sub.max() if sub.size else 0.0
        if top > 0:
            # the largest hypot(x, y), first in (pattern, time) order: hypot costs ten
            # times a square, so it is taken only where the squared length is within
            # rounding of the largest (equal hypots have squares within a few ulps)
            cand = np.flatnonzero(sub >= top * (1 - 1e-12))
            j, k = cand // len(idx), idx[cand % len(idx)]
            best = int(np.argmax(np.hypot(x[j, k], y[j, k])))
            out[name] = (float(np.hypot(x[j[best], k[best]], y[j[best], k[best]])), tuple(Sg[j[best]]),
                         int(k[best]))
            continue
        norm = np.hypot(x[:, idx], y[:, idx])                  # all zero, or squares underflow
        if not len(idx) or not np.any(norm):
            out[name] = (0.0, (1.0,) * m, 0)
            continue
        j, k = np.unravel_index(int(np.argmax(norm)), norm.shape)
        out[name] = (float(norm[j, k]), tuple(Sg[j]), int(idx[k]))
    return out


# --------------------------------------------------------------------------
# the search: the peak of every row on many flights at once
# --------------------------------------------------------------------------
# The same sums as response(), arranged so that the work is proportional to the
# manoeuvres, not to the whole flight (the straight flight after them is about
# nine tenths of the samples):
#
# * before the first manoeuvre a row other than the drift has no forcing (no
#   body rate, no acceleration: exactly zero), and after the last one its
#   forcing is constant, F_tail (the error lines read a constant body rate and
#   specific force). So the forcing is computed only over a window of steps
#   from just before the first manoeuvre to just after the last (padded, for a
#   batch of flights, with more steps of the straight flight that follows);
# * after the window, δr(t_{j+1}) = Σ_k u_k(t_j + dt/2)·S_k + F_tail·K_r with
#   S_k the window's sums (:func:`_channel`) and K_r = Σ_{l ≤ r} h(l·dt + dt/2),
#   r = j − (last step of the window) − 1, the response to a constant forcing;
# * for a sign pattern s the combination Σ_a s_a·δr_a after the window is then
#   Σ_k c_k·b_k(t) with three coefficient vectors c = (Σ s·S_1, Σ s·S_2, Σ s·F_tail)
#   and b = (u_1, u_2, K): its squared length is the quadratic form
#   Σ_{k,l} (c_k·c_l)·b_k·b_l, one product per pattern and sample;
# * the drift row is read within the outage only: it is computed from t = 0 to
#   the end of the outage, like response().
#
# Peaks are compared as squared lengths (the square root is taken of the largest).

#: flights evaluated together (arrays of a few hundred kB stay in the cache)
BATCH = 8


@dataclass
class _Sampled:
    """A flight on the search grid: samples, window, and the ends of the horizons."""

    flight: Flight
    t: np.ndarray
    V: np.ndarray
    hd: np.ndarray
    roll: np.ndarray
    first: int        # first step of the window (steps before it: no forcing, rows other than the drift)
    last: int         # first step after the manoeuvres whose forcing is the constant F_tail
    n_out: int        # samples within the outage: t ≤ t_out
    n_worst: int      # samples within the worst horizon: t ≤ end + T_S/2 + margin
    n_all: int        # samples of the whole sampled flight (``t`` holds the first ones only)


def _sampled(flight: Flight, p: Parameters, dt: float) -> _Sampled:
    from ..simulation import trajectories as tr
    segs = _segments(flight, p, dt)
    n_all = tr.grid_size(segs, dt)
    t_all = np.arange(n_all) * dt
    ends = np.cumsum([0.0] + [s.duration for s in segs])            # as tr.sample computes them
    man = [i for i, s in enumerate(segs) if s.is_manoeuvre]
    start, end = (ends[man[0]], ends[man[-1] + 1]) if man else (0.0, 0.0)
    # step i spans samples i and i + 1: steps ending at or before the first manoeuvre
    # are straight, steps starting at or after its end are straight
    first = max(0, int(math.floor(start / dt)) - 1)
    last = min(n_all - 2, int(math.ceil(end / dt)) + 1)
    n_out = int(np.count_nonzero(t_all <= p.outage + 1e-9))
    n_worst = int(np.count_nonzero(t_all <= end + p.schuler_period / 2 + MARGIN_AFTER + 1e-9))
    # the samples the search reads: the outage (drift) and the window; after the window
    # the flight is straight at constant speed and heading, so later samples repeat the last
    t, V, hd, roll, _ = tr.sample(segs, flight.speed, dt, samples=max(n_out, last + 2))
    return _Sampled(flight, t, V, hd, roll, first, last, n_out, n_worst, n_all)


def _window(a: np.ndarray, first: int, n: int) -> np.ndarray:
    """``a[first:first + n]``, continued with its last value (straight flight) past its end."""
    w = a[first:first + n]
    return w if len(w) == n else np.concatenate([w, np.full(n - len(w), a[-1])])


@lru_cache(maxsize=32)
def _grid_terms(n: int, dt: float, R: float, g: float):
    """u_k(t_j + dt/2) for j < n, and K_r = Σ_{l ≤ r} h(l·dt + dt/2) for r < n."""
    a = np.arange(n) * dt + 0.5 * dt
    return LM.kernel_terms_a(a, R, g), np.cumsum(LM.velocity_step_response(a, R, g))


def _drift_peaks(items, p: Parameters, dt: float):
    """Squared peaks of the drift row within the outage, per flight."""
    n = items[0].n_out
    V = np.array([s.V[:n] for s in items])
    hd = np.array([s.hd[:n] for s in items])
    roll = np.array([s.roll[:n] for s in items])
    kin = _kinematics(V, hd, roll, hd[:, 0], dt, p, roll0=roll[:, 0])
    dr, _ = _channel(_forcing(("gyro.drift",), kin, dt, p.gravity), 0, dt, p)   # (3, 2, B, n−1)
    Sg = _sign_patterns(dr.shape[0])
    X = np.einsum("pa,abt->bpt", Sg, dr[:, 0])
    Y = np.einsum("pa,abt->bpt", Sg, dr[:, 1])
    return (X * X + Y * Y).max(axis=(1, 2), initial=0.0)


@lru_cache(maxsize=None)
def _block_patterns(keys: tuple):
    """The sign patterns of several rows as one block-diagonal matrix (P, Σm), and
    the slice of the patterns of each row."""
    blocks = [_sign_patterns(len(ROW_ERRORS[k])) for k in keys]
    Sg = np.zeros((sum(b.shape[0] for b in blocks), sum(b.shape[1] for b in blocks)))
    rows, i, j = [], 0, 0
    for b in blocks:
        Sg[i:i + b.shape[0], j:j + b.shape[1]] = b
        rows.append(slice(i, i + b.shape[0]))
        i, j = i + b.shape[0], j + b.shape[1]
    return Sg, tuple(rows)


def _row_max(sq: np.ndarray, rows) -> np.ndarray:
    """(B, P, T) -> (B, rows, T): the largest value over each row's patterns."""
    return np.stack([sq[:, r].max(axis=1) for r in rows], axis=1)


def _window_peaks(items, p: Parameters, dt: float, keys, terms):
    """Squared peaks ``{key: (outage (B,), worst (B,))}`` of the rows other than the drift.

    Each flight's window ends at its own last step (the batch is padded past it,
    and the padding is read by no one): a flight's peaks do not depend on the
    flights it is batched with.
    """
    u_grid, K = terms
    B = len(items)
    first = np.array([s.first for s in items])
    width = np.array([s.last - s.first + 1 for s in items])          # steps in each window
    W = int(width.max())
    V = np.array([_window(s.V, s.first, W + 1) for s in items])
    hd = np.array([_window(s.hd, s.first, W + 1) for s in items])
    roll = np.array([_window(s.roll, s.first, W + 1) for s in items])
    kin = _kinematics(V, hd, roll, [s.hd[0] for s in items], dt, p, roll0=[s.roll[0] for s in items])
    F = _forcing(keys, kin, dt, p.gravity)                            # (A, 2, B, W)
    dr, sums = _channel(F, first, dt, p)
    Sg, rows = _block_patterns(tuple(keys))
    n_out = np.array([s.n_out for s in items])[:, None, None]
    n_worst = np.array([s.n_worst for s in items])[:, None, None]
    # in the window: step w < width, sample first + w + 1; row by row (its own patterns)
    sq, a = [], 0
    for key in keys:
        m = len(ROW_ERRORS[key])
        S = _sign_patterns(m)
        X = np.einsum("pa,abw->bpw", S, dr[a:a + m, 0])
        Y = np.einsum("pa,abw->bpw", S, dr[a:a + m, 1])
        sq.append((X * X + Y * Y).max(axis=1))
        a += m
    sq = np.stack(sq, axis=1)                                        # (B, rows, W)
    w = np.arange(W)
    own = w < width[:, None, None]
    sample = first[:, None, None] + 1 + w
    win = (np.where(own & (sample <= n_out - 1), sq, 0.0).max(axis=-1),
           np.where(own & (sample <= n_worst - 1), sq, 0.0).max(axis=-1))
    # after the window: step j = first + width + r, sample j + 1; every pattern is
    # c_1·u_1(a_j) + c_2·u_2(a_j) + c_3·K_r, its squared length a quadratic form in (u_1, u_2, K_r)
    b, cut = np.arange(B), width - 1
    S1, S2, Ft = sums[0][:, :, b, cut], sums[1][:, :, b, cut], F[:, :, b, cut]     # (A, 2, B)
    tail_len = max(0, int((n_worst[:, 0, 0] - first - width - 1).max()))
    j = np.minimum((first + width)[:, None] + np.arange(tail_len), len(u_grid[0]) - 1)
    u1, u2 = u_grid[0][j], u_grid[1][j]
    Kr = np.broadcast_to(K[:tail_len], j.shape)
    basis = np.stack([u1 * u1, u2 * u2, Kr * Kr, u1 * u2, u1 * Kr, u2 * Kr], axis=1)   # (B, 6, tail)
    c1, c2, c3 = (np.einsum("pa,acb->bpc", Sg, A) for A in (S1, S2, Ft))              # (B, P, 2)
    quad = np.stack([(c1 * c1).sum(-1), (c2 * c2).sum(-1), (c3 * c3).sum(-1), 2 * (c1 * c2).sum(-1),
                     2 * (c1 * c3).sum(-1), 2 * (c2 * c3).sum(-1)], axis=-1)           # (B, P, 6)
    sq = _row_max(np.matmul(quad, basis), rows)                                     # (B, rows, tail)
    sample = (first + width)[:, None, None] + 1 + np.arange(tail_len)
    tail = (np.where(sample <= n_out - 1, sq, 0.0).max(axis=-1, initial=0.0),
            np.where(sample <= n_worst - 1, sq, 0.0).max(axis=-1, initial=0.0))
    return {key: (np.maximum(win[0][:, i], tail[0][:, i]), np.maximum(win[1][:, i], tail[1][:, i]))
            for i, key in enumerate(keys)}


def _search_peaks(fl, p: Parameters, dt: float, keys=ROW_KEYS) -> dict:
    """``{(key, horizon): array of peaks}`` of every flight of ``fl`` (per unit error),
    in the order of ``fl``.

    The flights are evaluated in batches of :data:`BATCH`, grouped by when their
    manoeuvres start and how long they last (so that a batch's common window
    pads little); the order changes nothing but the speed.
    """
    from ..common import progress
    others = tuple(k for k in keys if k != "gyro.drift")
    sq = {(k, h): np.zeros(len(fl)) for k in keys for h in HORIZONS}
    items = [_sampled(f, p, dt) for f in fl]
    order = sorted(range(len(fl)), key=lambda i: (items[i].first, items[i].last - items[i].first))
    for b0 in range(0, len(fl), BATCH):
        if len(fl) > BATCH:
            progress.show(f"envelope search: {b0}/{len(fl)} flights", force=False)
        idx = order[b0:b0 + BATCH]
        batch = [items[i] for i in idx]
        if "gyro.drift" in keys:
            d = _drift_peaks(batch, p, dt)
            sq[("gyro.drift", "outage")][idx] = sq[("gyro.drift", "worst")][idx] = d
        if others:
            terms = _grid_terms(max(s.n_all for s in batch), dt, p.radius, p.gravity)
            for key, (o, w) in _window_peaks(batch, p, dt, others, terms).items():
                sq[(key, "outage")][idx], sq[(key, "worst")][idx] = o, w
    return {kh: np.sqrt(v) for kh, v in sq.items()}


# --------------------------------------------------------------------------
# the envelope bounds
# --------------------------------------------------------------------------

@dataclass(frozen=True)
class RowBound:
    key: str
    horizon: str
    bound: float                 # single-error bound (1 − margin)·δr / peak per unit [SI]
    linear_bound: float          # δr / peak per unit [SI] (margin 0)
    peak_per_unit: float         # [m per SI unit]
    governing: Flight | None
    signs: tuple
    peak_time: float             # [s] from the loss of GNSS
    flights: int                 # how many flights were searched


def _row_peak(f: Flight, p: Parameters, key: str, h: str, dt: float):
    """(peak, signs, time) of row ``key`` on flight ``f``, horizon ``h``: its full
    response (:func:`response`, this row only) and :func:`worst_signs_peak`."""
    return _row_peaks(f, p, key, dt)[h]


@lru_cache(maxsize=1024)
def _row_peaks(f: Flight, p: Parameters, key: str, dt: float) -> dict:
    """:func:`_row_peak` in both horizons, from one response (kept: the refinements of
    several rows and horizons evaluate some flights more than once)."""
    t, rows, events = _row_responses(f, p, dt, (key,))
    masks = Response(f, t, rows, events).masks(p)
    col = 0 if key == "gyro.drift" else 1
    out = {}
    for h, (peak, signs, k) in _peaks(rows[key], {h: masks[h][col] for h in HORIZONS}).items():
        out[h] = (peak, signs, float(t[k]))
    return out


#: the refinement compares peaks to this many significant digits. On the time grid
#: a peak is a slightly noisy function of a start or an angle (a start shifted by
#: whole steps flies the same samples): two such values can be equal but for the
#: last bits of the summation order, and which of them the search follows must not
#: hang on those bits (the in-browser search sums in another order and must follow
#: the same path, ``engine/envelope_search.js``). The value kept is the
#: exact one.
COMPARE_DIGITS = 10


def comparable(x: float) -> float:
    """``x`` to :data:`COMPARE_DIGITS` significant digits (what the refinement compares).

    Parameters
    ----------
    x : float
        A value (a peak [m per SI unit], or any other).

    Returns
    -------
    float
        ``x`` rounded to :data:`COMPARE_DIGITS` significant digits.
    """
    return float(f"{x:.{COMPARE_DIGITS}g}")


def refine_flight(f: Flight, p: Parameters, value, best_value: float, start_top,
                  digits: int = None) -> tuple:
    """Local search around a flight for the largest ``value(flight)``.

    Each turn angle, then the start time, coordinate-wise, by bounded scalar
    maximisation (scipy) of the value to ``digits`` (:data:`COMPARE_DIGITS`) digits;
    a variant that cannot be flown, or starts after the outage, counts 0. A turn's
    angle is searched within one grid step, |``p.turn_angle``|/:data:`ANGLE_STEPS`,
    of its own (no more than the largest heading change, no less than a quarter
    step; a turn in progress within the limits of the rest of the aided turn),
    to 0.5°; the start within [0, ``start_top``] to 5 s (not for a loss in a turn,
    which starts at the loss). Shared by the single-error bounds (one row's peak)
    and the joint allocation (all rows at once, at ``budget.JOINT_COMPARE_DIGITS``).

    Parameters
    ----------
    f : Flight
        The flight to start from (the governing flight of a search).
    p : Parameters
        The parameter set (``turn_angle`` [rad], ``outage`` [s], the manoeuvre limits).
    value : callable
        ``value(flight) -> float``: the quantity maximised (e.g. a row's peak per unit
        error [m per SI unit]); a ``ValueError`` it raises counts 0.
    best_value : float
        ``value(f)``, in the unit of ``value``.
    start_top : callable
        ``start_top(flight) -> float``: the latest start searched [s after the loss
        of GNSS]; no start search when it is not positive.
    digits : int
        Significant digits of the comparisons (default None: :data:`COMPARE_DIGITS`).

    Returns
    -------
    tuple
        ``(best value, flight)``: the largest value found (exact, not rounded; the unit
        of ``value``) and its flight (``f`` itself when no variant beats it to
        ``digits`` digits).
    """
    def comparable(x):                  # the module's, to ``digits``
        return float(f"{x:.{digits or COMPARE_DIGITS}g}")
    from scipy.optimize import minimize_scalar
    step = abs(p.turn_angle) / ANGLE_STEPS

    def variant(i, x):
        if i == "start":
            return Flight(f.manoeuvres, f.speed, float(x))
        man = list(f.manoeuvres)
        m = man[i]
        man[i] = Manoeuvre("turn", angle=math.copysign(float(x), m.angle), bank=m.bank,
                           in_progress=m.in_progress)
        return Flight(tuple(man), f.speed, f.start)

    exact = {}

    def val(i, x):
        v = variant(i, x)
        try:
            m = v.manoeuvres[i] if i != "start" else None
            if m is not None and not _turn_fits(m.angle, m.bank, p, _speed_at(v, i), m.in_progress):
                return 0.0
            if v.start >= p.outage:
                return 0.0
            exact[(i, float(x))] = got = value(v)
            return comparable(got)
        except ValueError:
            return 0.0

    for i, m in enumerate(f.manoeuvres):
        if m.kind != "turn":
            continue
        a = abs(m.angle)
        lo, hi = max(step / 4, a - step), min(abs(p.turn_angle), a + step)
        if m.in_progress:
            r_lo, r_hi = _remaining_limits(p, m.bank, loss_turn(p)[1])
            lo, hi = max(r_lo, a - step), min(r_hi, a + step)
        res = minimize_scalar(lambda x: -val(i, x), bounds=(lo, hi), method="bounded",
                              options={"xatol": math.radians(0.5)})
        if -res.fun > comparable(best_value):
            f = variant(i, res.x)
            best_value = exact[(i, float(res.x))]
    if f.manoeuvres and not f.in_turn:      # a loss in a turn starts at the loss
        top = start_top(f)
        if top > 0:
            res = minimize_scalar(lambda x: -val("start", x), bounds=(0.0, top), method="bounded",
                                  options={"xatol": 5.0})
            if -res.fun > comparable(best_value):
                f = variant("start", res.x)
                best_value = exact[("start", float(res.x))]
    return best_value, f


def _refine(f: Flight, p: Parameters, key: str, h: str, dt: float, best):
    """:func:`refine_flight` of one row's peak around its governing flight."""
    def top(g):
        if h == "outage" or key == "gyro.drift":
            return max(0.0, p.outage - duration(g, p))
        return max(0.0, p.outage - 1.0)
    value, g = refine_flight(f, p, lambda v: _row_peak(v, p, key, h, dt)[0], best[0], top)
    if g is f:
        return best
    return (value, None, None, g)


def _speed_at(f: Flight, i: int) -> float:
    V = f.speed
    for m in f.manoeuvres[:i]:
        V += m.dv
    return V


def envelope_bounds(p: Parameters, dt: float = DT, refine: bool = True) -> dict:
    """The single-error bound of every row and horizon over the flights of :func:`flights`.

    The governing flight of each is refined by :func:`_refine` and evaluated
    again at :data:`FINE_DT`. The search runs with δr = 1 and no margin (it
    depends on the flights and the Earth only); the result is scaled by δr and
    (1 − margin).

    Cached in the process and on disk (:mod:`derivations.common.cache`), keyed
    by the parameters (not the file name) and a hash of the package's
    sources, so the notebooks, the command line and the tests compute it once
    per change.

    Parameters
    ----------
    p : Parameters
        The parameter set: the envelope, the Earth, ``delta_r`` [m] and ``margin``
        (a fraction).
    dt : float
        Time step of the search [s] (default :data:`DT`, 2 s).
    refine : bool
        Refine each governing flight (default True).

    Returns
    -------
    dict
        ``{(key, horizon): RowBound}`` for every key of :data:`ROW_KEYS` and horizon of
        :data:`HORIZONS` (``"worst"``, ``"outage"``). A :class:`RowBound`: ``bound``,
        (1 − margin)·δr / peak per unit, and ``linear_bound``, δr / peak per unit (margin
        0), in the row's SI unit (gyro drift [rad/s], scale factors [1], misalignments
        [rad], accelerometer bias [m/s²]); ``peak_per_unit`` [m per SI unit];
        ``governing``, the flight (None when no flight excites the row: bounds inf,
        peak 0, signs ()); ``signs``, the worst signs of the row's axes (±1.0, the first +1);
        ``peak_time`` [s after the loss of GNSS]; ``flights``, how many were searched.
    """
    import dataclasses
    # the search depends on the flight and the Earth only: δr and the margin
    # scale its result, and nothing else of the file enters it
    norm = dataclasses.replace(without_unread(p), delta_r=1.0, margin=0.0)
    unit = _envelope_cached(norm, float(dt), bool(refine))
    return {kh: dataclasses.replace(rb, bound=(1 - p.margin) * p.delta_r * rb.bound,
                                    linear_bound=p.delta_r * rb.linear_bound)
            for kh, rb in unit.items()}


#: fields of Parameters that do not enter the envelope search (set to their defaults in its key;
#: of ``aided``, the turn of a loss in a turn is kept, :func:`loss_turn`)
_NOT_IN_SEARCH = ("source", "horizon", "allocation_method", "allocation_weights", "random_reading",
                  "random_tau_gyro", "random_tau_accel",
                  "aided", "statistic", "reserve", "tests")


def without_unread(p: Parameters) -> Parameters:
    """``p`` with the fields the search and the simulations of its flights do not read at their defaults.

    The fields of :data:`_NOT_IN_SEARCH` (the file's name, the horizon, the allocation,
    the random rows, the statistic, the reserve, the tests) take their defaults: the
    key under which their results are cached, so that a change of those fields finds
    them. Of the ``aided`` section, only the turn in which GNSS may be lost is kept
    (bank, turn angle, ``flown``, ``loss``; the other fields 0), when there is one
    (:func:`loss_turn`); else ``aided`` is None.

    Parameters
    ----------
    p : Parameters
        The parameter set.

    Returns
    -------
    Parameters
        The reduced copy (SI units, as ``p``).
    """
    import dataclasses
    q = dataclasses.replace(p, **{f.name: f.default for f in dataclasses.fields(p)
                                  if f.name in _NOT_IN_SEARCH})
    if loss_turn(p) is None:
        return q
    # of the aided phase, the search reads the turn in which GNSS may be lost
    a = p.aided
    return dataclasses.replace(q, aided=dataclasses.replace(
        a, duration=0.0, position_accuracy=0.0, velocity_accuracy=0.0, update_rate=0.0,
        turn_interval=0.0, initial_heading_accuracy=0.0, initial_tilt_accuracy=0.0))


@lru_cache(maxsize=16)
def _envelope_cached(p: Parameters, dt: float, refine: bool) -> dict:
    return _envelope_disk(p, dt, refine)


@disk_cache
def _envelope_disk(p: Parameters, dt: float, refine: bool) -> dict:
    return _envelope_compute(p, dt, refine)


#: flights whose peak is within this fraction of the largest count as ties;
#: the simplest of them is named as the governing flight
TIE = 1e-3


def _envelope_compute(p: Parameters, dt: float, refine: bool) -> dict:
    from ..common import progress
    fl = flights(p)
    peaks = _search_peaks(fl, p, dt)
    out = {}
    for n, (key, h) in enumerate((k, h) for k in ROW_KEYS for h in HORIZONS):
        cs = [float(x) for x in peaks[(key, h)]]
        largest = max(cs)            # once: asked of every flight below, it made the loop quadratic
        if largest <= 0:
            out[(key, h)] = RowBound(key, h, math.inf, math.inf, 0.0, None, (), 0.0, len(fl))
            continue
        # the simplest flight among the ties: fewest manoeuvres, earliest start
        # (the first in the order of flights() when the peaks are equal too)
        i = min((i for i, c in enumerate(cs) if c >= (1 - TIE) * largest),
                key=lambda i: (len(fl[i].manoeuvres), fl[i].start, -cs[i]))
        # the largest peak and the chosen one, from the full responses (the refinement
        # compares with them, and the bound covers the largest): the largest is among
        # the flights within rounding of the search's largest
        exact = {j: _row_peak(fl[j], p, key, h, dt)[0]
                 for j in sorted({i} | {j for j, c in enumerate(cs) if c >= (1 - 1e-9) * largest})}
        top = max(exact.values())
        best = (exact[i], None, None, fl[i])
        if refine and best[3].manoeuvres:
            progress.show(f"envelope search: refining the governing flights ({n + 1}/{2 * len(ROW_KEYS)})")
            best = _refine(best[3], p, key, h, dt, best)
        f = best[3]
        peak, signs, tk = _row_peak(f, p, key, h, FINE_DT)
        # the bound must cover the largest peak found, not only the named flight's
        peak = max(peak, top * peak / best[0]) if best[0] > 0 else peak
        lin = p.delta_r / peak
        out[(key, h)] = RowBound(key, h, float((1 - p.margin) * lin), float(lin), float(peak), f,
                                 tuple(float(x) for x in signs), float(tk), len(fl))
    progress.clear()
    return out


def verification_flights(p: Parameters) -> list:
    """The flights the strapdown verification flies, each with a label.

    Every row's governing flight in both horizons, and a grid of the envelope's
    families at its largest bank: single turns at 45°, 90°, 135° and the
    largest heading change, right and left, at both ends of the speed range;
    the S-turn of two opposite largest turns; a turn followed and preceded by
    the speed change; straight flight; and, when GNSS may be lost in a turn
    (:func:`loss_turn`), the loss halfway through the aided turn's held bank,
    right and left, and right followed by the largest turn back. Turns at
    45°-135° are flown right only, and only below the largest heading change;
    a flight already listed is not repeated.

    Parameters
    ----------
    p : Parameters
        The parameter set (reads :func:`envelope_bounds` of it).

    Returns
    -------
    list of tuple
        ``(Flight, label)`` pairs, the governing flights first (labels
        ``"governing: <key>, <horizon>"``, ``"single turn"``, ``"S-turn"``,
        ``"straight"``, ``"loss in a turn"``, ...).
    """
    eb = envelope_bounds(p)
    out = []

    def add(f, label):
        if f is not None and all(f != g for g, _ in out):
            out.append((f, label))

    for key in ROW_KEYS:
        for h in HORIZONS:
            add(eb[(key, h)].governing, f"governing: {key}, {h}")
    top = abs(p.turn_angle)
    angles = sorted({a for a in (math.pi / 4, math.pi / 2, 3 * math.pi / 4) if a < top} | {top})
    for v0 in sorted({p.speed_min, p.speed}):
        for a in angles:
            for d in ((1.0, -1.0) if a == top else (1.0,)):
                m = Manoeuvre("turn", angle=d * a, bank=p.bank)
                if _turn_fits(m.angle, m.bank, p, v0):
                    add(Flight((m,), v0), "single turn")
    turn = Manoeuvre("turn", angle=top, bank=p.bank)
    if p.turns >= 2 and p.reversals:
        add(Flight((turn, Manoeuvre("turn", angle=-top, bank=p.bank)), p.speed_min), "S-turn")
    if p.speed_changes:
        sign = 1.0 if p.delta_v_sign in ("both", "increase") else -1.0
        v0 = p.speed_min if sign > 0 else p.speed
        dv = Manoeuvre("speed", dv=sign * abs(p.delta_v))
        add(Flight((turn, dv), v0), "turn, then speed change")
        add(Flight((dv, turn), v0), "speed change, then turn")
    add(Flight((), p.speed), "straight")
    lt = loss_turn(p)
    if lt is not None:
        lo, hi = _remaining_limits(p, *lt)
        for d in (1.0, -1.0):
            first = Manoeuvre("turn", angle=d * 0.5 * (lo + hi), bank=lt[0], in_progress=True)
            add(Flight((first,), p.speed), "loss in a turn")
            if d > 0 and p.turns >= 2 and p.reversals:
                add(Flight((first, Manoeuvre("turn", angle=-top, bank=p.bank)), p.speed),
                    "loss in a turn, then a turn back")
    return out


def bound(key: str, p: Parameters, horizon: str | None = None) -> float:
    """The published envelope bound of a row, SI (inf: no flight excites it).

    Parameters
    ----------
    key : str
        The row, a key of :data:`ROW_KEYS` (e.g. ``"gyro.drift"``).
    p : Parameters
        The parameter set.
    horizon : str
        ``"outage"`` or ``"worst"``; None (default): ``p.horizon``.

    Returns
    -------
    float
        ``(1 − margin)·δr`` over the largest peak per unit error, in the row's SI unit
        (gyro drift [rad/s], scale factors [1], misalignments [rad], accelerometer bias
        [m/s²]); inf when no flight excites the row.

    Raises
    ------
    KeyError
        ``key`` not a row of :data:`ROW_KEYS`, or ``horizon`` not one of :data:`HORIZONS`.
    """
    return envelope_bounds(p)[(key, horizon or p.horizon)].bound


def governing_flight(key: str, p: Parameters, horizon: str | None = None) -> Flight | None:
    """The flight that sets a row's envelope bound (:func:`envelope_bounds`).

    Parameters
    ----------
    key : str
        The row, a key of :data:`ROW_KEYS`.
    p : Parameters
        The parameter set.
    horizon : str
        ``"outage"`` or ``"worst"``; None (default): ``p.horizon``.

    Returns
    -------
    Flight or None
        The refined governing flight (start [s], speed [m/s], manoeuvres); None when no
        flight excites the row.

    Raises
    ------
    KeyError
        ``key`` not a row of :data:`ROW_KEYS`, or ``horizon`` not one of :data:`HORIZONS`.
    """
    return envelope_bounds(p)[(key, horizon or p.horizon)].governing
