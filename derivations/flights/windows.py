"""Every loss of GNSS along a real flight, against the declared envelope.

GNSS is lost at every :data:`STEP` seconds of each segment of the motion
(:mod:`derivations.flights.motion`) and stays lost for the parameter file's
outage; a window is every loss whose outage ends within its segment. A window
is **inside** the envelope (the parameter file's ``manoeuvres`` and ``flight``
sections) when none of these limits is passed; each passed limit is a reason,
named with the window's value (rounded away from the limit, so that a value
just beyond it never reads as the limit itself):

* ``speed``: the ground speed leaves [speed_min, speed];
* ``bank``: the coordinated bank exceeds the largest bank;
* ``turns``: more turns than allowed; a turn is a run of bank beyond
  :data:`TURN_BANK_DEG` (runs of one direction less than :data:`MERGE_S`
  apart are one turn) whose heading change exceeds :data:`TURN_MIN_DEG`
  (smaller ones are the track's corrections: not counted, but flown in the
  error model);
* ``heading change``: a turn turns more than the largest heading change;
* ``reversal``: a turn follows one in the other direction and the envelope
  allows none;
* ``speed change``: the speed varies by more than the speed change, or in
  more speed changes than allowed (a speed change: a monotone leg of the
  speed of at least :data:`DV_MIN` between reversals of at least as much,
  :func:`speed_changes`), or with a sign the envelope does not allow;
* ``climb``: the vertical rate exceeds :data:`CLIMB_MAX` (the envelope and its
  model are level flight);
* ``loss in a turn``: the bank at the loss exceeds :data:`TURN_BANK_DEG`, and the
  envelope holds no loss in a turn, or the bank is beyond its aided turn's.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..specification import envelope as E
from ..specification.params import Parameters
from .motion import DT, Motion, Segment

#: a loss of GNSS every STEP seconds [s]
STEP = 10.0
TURN_BANK_DEG = 5.0
TURN_MIN_DEG = 10.0
MERGE_S = 10.0
DV_MIN = 10.0             # m/s
#: the largest vertical rate of level flight [m/s] (500 ft/min)
CLIMB_MAX = 500 * 0.3048 / 60


@dataclass
class Turn:
    """A turn of a window: a run of bank beyond :data:`TURN_BANK_DEG` (:func:`turns`)."""

    start_s: float            # after the loss [s]
    end_s: float
    angle_deg: float          # signed heading change (right > 0)
    bank_deg: float           # its largest |bank|


@dataclass
class Window:
    """One loss of GNSS: its place on the flight and its verdict against the envelope."""

    segment: int
    index: int                # grid index of the loss in its segment
    start_s: float            # the loss, seconds since the track's first sample
    inside: bool
    reasons: list
    turns: list = field(default_factory=list)
    speed: tuple = (0.0, 0.0)     # (min, max) ground speed [m/s]
    bank_deg: float = 0.0         # largest |bank|
    climb: float = 0.0            # largest |vertical rate| [m/s]
    speed_changes: int = 0
    latitude: float = 0.0         # at the loss [deg]
    longitude: float = 0.0
    peak_ratio: float | None = None   # the error's peak / δr (the error model)
    at_s: float | None = None         # its time after the loss [s]
    parts: dict = field(default_factory=dict)  # deterministic, random at the peak [m]


def samples_per_window(p: Parameters) -> int:
    """The grid points of one window: the outage on the grid, both ends included.

    Parameters
    ----------
    p : Parameters
        The parameter set; its ``outage`` [s].

    Returns
    -------
    int
        The outage's grid points plus one: round(outage / :data:`DT`) + 1.
    """
    return int(round(p.outage / DT)) + 1


def _runs(mask: np.ndarray):
    k = np.nonzero(mask)[0]
    if k.size == 0:
        return []
    breaks = np.nonzero(np.diff(k) > 1)[0]
    return [(int(k[a]), int(k[b])) for a, b in zip(np.r_[0, breaks + 1], np.r_[breaks, k.size - 1])]


def turns(seg: Segment, a: int, b: int) -> list:
    """The turns of the grid points a..b of a segment (see the module docstring).

    A turn is a run of bank beyond :data:`TURN_BANK_DEG` in one direction (runs less
    than :data:`MERGE_S` apart are one turn) whose heading change reaches
    :data:`TURN_MIN_DEG`.

    Parameters
    ----------
    seg : Segment
        The segment of the motion (bank and ground track [rad], on the grid
        :data:`DT`).
    a : int
        The first grid index (the loss of GNSS), 0 <= a.
    b : int
        The last grid index, included (a <= b < len(seg.t)).

    Returns
    -------
    list of Turn
        Sorted by start: ``start_s`` and ``end_s`` [s] after grid point ``a`` (the
        first and last grid points of the run beyond :data:`TURN_BANK_DEG`),
        ``angle_deg`` the signed heading change [deg] (right > 0) from the grid point
        before the run to the one after it (within a..b), ``bank_deg`` its largest
        absolute bank [deg].
    """
    bank = np.degrees(seg.bank[a:b + 1])
    hd = np.degrees(seg.heading[a:b + 1])
    out = []
    for sign in (1.0, -1.0):
        runs = _runs(sign * bank > TURN_BANK_DEG)
        merged = []
        for r in runs:
            if merged and (r[0] - merged[-1][1]) * DT < MERGE_S:
                merged[-1] = (merged[-1][0], r[1])
            else:
                merged.append(r)
        for i, j in merged:
            ang = hd[min(j + 1, len(hd) - 1)] - hd[max(i - 1, 0)]
            if abs(ang) >= TURN_MIN_DEG:
                out.append(Turn(i * DT, j * DT, float(ang), float(np.max(np.abs(bank[i:j + 1])))))
    return sorted(out, key=lambda t: t.start_s)


def speed_changes(V: np.ndarray, dv_min: float = DV_MIN) -> list:
    """The signed speed changes [m/s] of a speed series: its monotone legs between
    reversals of at least ``dv_min`` (a hysteresis: a change smaller than ``dv_min``
    back from the running extreme is not a reversal), those of at least ``dv_min``.

    Parameters
    ----------
    V : numpy.ndarray
        The ground speed [m/s], in time order (at least one value).
    dv_min : float
        The least speed change and the least reversal [m/s] (default
        :data:`DV_MIN`).

    Returns
    -------
    list of float
        The speed changes in time order [m/s], increase > 0, each of magnitude at
        least ``dv_min``; empty when the speed stays within ``dv_min`` of its
        extremes.
    """
    legs, start, direction = [], float(V[0]), 0
    hi = lo = ext = start
    for v in map(float, V[1:]):
        if direction == 0:
            # no direction yet: the first leg runs from the start to the extreme the
            # speed then moves dv_min away from (both extremes watched)
            hi, lo = max(hi, v), min(lo, v)
            if hi - v >= dv_min:
                legs.append(hi - start)
                start, ext, direction = hi, v, -1
            elif v - lo >= dv_min:
                legs.append(lo - start)
                start, ext, direction = lo, v, 1
            continue
        if (v - ext) * direction > 0:
            ext = v
        elif (ext - v) * direction >= dv_min:
            legs.append(ext - start)
            start, ext, direction = ext, v, -direction
    legs.append(ext - start)
    return [d for d in legs if abs(d) >= dv_min]


def judge(seg: Segment, a: int, p: Parameters) -> tuple[bool, list, dict]:
    """Is the window of the loss at grid index ``a`` inside the envelope?

    The limits and their reasons: the module docstring.

    Parameters
    ----------
    seg : Segment
        The segment of the motion the window lies in.
    a : int
        The grid index of the loss in the segment; the window is the
        :func:`samples_per_window` grid points from it, which must lie in the
        segment (a shorter slice is judged as it is).
    p : Parameters
        The envelope: ``speed_min`` and ``speed`` [m/s], ``bank`` [rad], ``turns``,
        ``turn_angle`` [rad], ``reversals``, ``delta_v`` [m/s], ``speed_changes``,
        ``delta_v_sign``, the aided turn (:func:`derivations.specification.envelope.loss_turn`),
        and the ``outage`` [s].

    Returns
    -------
    tuple of (bool, list of str, dict)
        ``inside`` (no limit passed); ``reasons``, one text per passed limit,
        ``"<limit>: <the window's value> ..."`` (:func:`reason_kind` reads the
        limit); ``facts``: ``turns`` (list of :class:`Turn`), ``speed`` (min, max)
        ground speed [m/s], ``bank_deg`` the largest absolute bank [deg], ``climb``
        the largest absolute vertical rate [m/s], ``speed_changes`` their count.
    """
    n = samples_per_window(p)
    b = a + n - 1
    V = seg.speed[a:b + 1]
    bank = np.degrees(np.abs(seg.bank[a:b + 1]))
    reasons = []
    vmin, vmax = float(V.min()), float(V.max())
    if vmin < p.speed_min - 1e-9:
        reasons.append(f"speed: {math.floor(vmin):.0f} m/s below {p.speed_min:.0f} m/s")
    if vmax > p.speed + 1e-9:
        reasons.append(f"speed: {math.ceil(vmax):.0f} m/s above {p.speed:.0f} m/s")
    bmax = float(bank.max())
    if bmax > math.degrees(p.bank) + 1e-9:
        reasons.append(f"bank: {math.ceil(bmax):.0f}° beyond {math.degrees(p.bank):.0f}°")
    tl = turns(seg, a, b)
    if len(tl) > p.turns:
        reasons.append(f"turns: {len(tl)} turns, at most {p.turns}")
    top = max((abs(t.angle_deg) for t in tl), default=0.0)
    if top > math.degrees(abs(p.turn_angle)) + 1e-9:
        reasons.append(f"heading change: a turn of {math.ceil(top):.0f}°, at most {math.degrees(abs(p.turn_angle)):.0f}°")
    if not p.reversals and any(x.angle_deg * y.angle_deg < 0 for x, y in zip(tl, tl[1:])):
        reasons.append("reversal: a turn in the other direction, the envelope allows none")
    dvs = speed_changes(V)
    span = vmax - vmin
    if span > abs(p.delta_v) + 1e-9:
        reasons.append(f"speed change: {math.ceil(span):.0f} m/s, at most {abs(p.delta_v):.0f} m/s")
    if len(dvs) > p.speed_changes:
        reasons.append(f"speed change: {len(dvs)} speed changes, at most {p.speed_changes}")
    allowed = {"both": (1, -1), "increase": (1,), "decrease": (-1,)}[p.delta_v_sign]
    if any(int(math.copysign(1, dv)) not in allowed for dv in dvs):
        reasons.append(f"speed change: a {'decrease' if -1 not in allowed else 'increase'}, "
                       f"the envelope allows {p.delta_v_sign} only")
    climb = float(np.max(np.abs(seg.vertical_rate[a:b + 1])))
    if climb > CLIMB_MAX:
        reasons.append(f"climb: {math.ceil(climb * 60 / 0.3048):.0f} ft/min, level flight is within "
                       f"{CLIMB_MAX * 60 / 0.3048:.0f} ft/min")
    b0 = float(bank[0])
    if b0 > TURN_BANK_DEG:
        lt = E.loss_turn(p)
        if lt is None:
            reasons.append(f"loss in a turn: at {math.ceil(b0):.0f}° bank, the envelope loses GNSS in straight flight")
        elif b0 > math.degrees(lt[0]) + 1e-9:
            reasons.append(f"loss in a turn: at {math.ceil(b0):.0f}° bank, beyond the aided turn's "
                           f"{math.degrees(lt[0]):.0f}°")
    facts = dict(turns=tl, speed=(vmin, vmax), bank_deg=bmax, climb=climb, speed_changes=len(dvs))
    return not reasons, reasons, facts


def windows(m: Motion, p: Parameters, step: float = STEP) -> list:
    """Every window of the motion, judged (the error model fills ``peak_ratio``).

    GNSS is lost every ``step`` seconds of each segment; a window is every loss whose
    outage ends within its segment.

    Parameters
    ----------
    m : Motion
        The motion of the track (:func:`derivations.flights.motion.motion`, on the
        grid :data:`DT`).
    p : Parameters
        The envelope and the outage [s] (see :func:`judge`).
    step : float
        The time between two losses [s], rounded to a whole number of grid steps,
        at least one (default :data:`STEP`).

    Returns
    -------
    list of Window
        In segment order, then in time: ``segment`` and ``index`` (grid index of the
        loss), ``start_s`` [s] since the track's first sample, ``inside`` and
        ``reasons`` (:func:`judge`), ``latitude`` and ``longitude`` at the loss
        [deg], the facts of :func:`judge`; ``peak_ratio``, ``at_s`` and ``parts``
        unset (None, None, {}) until :func:`derivations.flights.error.fly`. Empty
        when no segment is as long as the outage.
    """
    n = samples_per_window(p)
    every = max(1, int(round(step / DT)))
    out = []
    for si, seg in enumerate(m.segments):
        for a in range(0, len(seg.t) - n + 1, every):
            inside, reasons, facts = judge(seg, a, p)
            out.append(Window(si, a, float(seg.t[a]), inside, reasons,
                              latitude=float(seg.latitude[a]), longitude=float(seg.longitude[a]),
                              **facts))
    return out


def reason_kind(reason: str) -> str:
    """The limit a reason names (its text before the colon).

    Parameters
    ----------
    reason : str
        A reason of :func:`judge`, e.g. ``"bank: 34° beyond 30°"``.

    Returns
    -------
    str
        The limit, e.g. ``"bank"`` (a key of
        :data:`derivations.flights.corpus.FIELDS`).
    """
    return reason.split(":", 1)[0]
