"""The motion of a recorded track: a regular grid, smoothed, and what it flies.

:func:`motion` puts a :class:`derivations.flights.tracks.Track` on the grid
t = k·:data:`DT` (the envelope's linear-model step) and derives, per
:class:`Segment` (a stretch without gaps or flagged samples), the ground speed,
the ground track and its rate, the coordinated bank φ = atan(V·ω/g), the
along-track acceleration and the vertical rate, smoothed by a Savitzky–Golay
filter (window: :func:`smoothing_window`). A sample no aircraft flies is listed
as a :class:`Flag` with its reason (never dropped silently) and splits the
flight, as a gap longer than :data:`GAP_S` does. :func:`bank_effect` shows the
bank for other windows of the filter.

Conventions: SI, but positions in [deg]; times [s] since the track's first
sample; the ground track [rad] from north, clockwise (towards east), unwrapped;
a right turn has a positive track rate and bank. ADS-B carries no wind and no
attitude: the ground velocity stands for the airspeed, the ground track for the
heading.

The method in detail: docs/modules/flights_motion.md.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.interpolate import make_interp_spline
from scipy.signal import savgol_filter

from ..specification import envelope as E
from .tracks import Track

#: the grid step [s]: the envelope's linear model's
DT = E.DT
#: the Savitzky–Golay window [s] (quadratic)
SMOOTH_S = 30.0
#: ... and at least this many of the track's median sampling steps
SMOOTH_SAMPLES = 12
SMOOTH_ORDER = 2
#: a step between used samples longer than this splits the flight [s]
GAP_S = 30.0
#: position-jump test: allowed distance = JUMP_FACTOR·max(V)·Δt + JUMP_SLACK_M
JUMP_FACTOR = 1.5
JUMP_SLACK_M = 300.0
#: consecutive rejected positions after which the flight restarts from the current one
REANCHOR = 10
#: a repeated position while moving faster than this is frozen [m/s]
FROZEN_SPEED = 30.0
#: no aircraft of the corpus flies faster [m/s] (Mach 1.3 at altitude)
MAX_SPEED = 400.0
#: the reported ground velocity and the positions' velocity may differ by this [m/s]
VELOCITY_TOL = 25.0
#: a coordinated bank beyond this is not flown by the aircraft of ADS-B's corpus [deg]
MAX_BANK_DEG = 60.0
#: a vertical rate beyond this is a corrupted altitude or rate, not a climb [m/s] (10,000 ft/min)
MAX_VERTICAL_RATE = 10000 * 0.3048 / 60
#: the shortest segment kept: the smoothing window [s]
MIN_SEGMENT_S = SMOOTH_S
EARTH_RADIUS = 6371e3            # local flat projection of the positions [m]
G = 9.81                         # the coordinated bank's g (the parameter file's: see Motion)


@dataclass
class Flag:
    """A sample (``row`` of the file) or a grid time (``t``, row 0) not used, and why."""

    row: int
    t: float
    reason: str
    detail: str

    def text(self) -> str:
        where = f"row {self.row}" if self.row else f"t = {self.t:.0f} s"
        return f"{where}: {self.reason} ({self.detail})"


@dataclass
class Segment:
    """A stretch of the flight on the grid, without gaps or flagged samples."""

    t: np.ndarray                # [s] since the track's first sample, step DT
    latitude: np.ndarray         # [deg]
    longitude: np.ndarray        # [deg], unwrapped (may leave [-180, 180])
    altitude: np.ndarray         # [m]
    speed: np.ndarray            # ground speed [m/s]
    heading: np.ndarray          # ground track [rad] from north, clockwise, unwrapped
    rate: np.ndarray             # track rate [rad/s] (right turn > 0)
    bank: np.ndarray             # coordinated bank [rad] (right turn > 0)
    accel: np.ndarray            # along-track acceleration [m/s²]
    vertical_rate: np.ndarray    # [m/s]
    reported_miss: np.ndarray = None  # |reported ground velocity − the positions'| [m/s]

    @property
    def duration(self) -> float:
        return float(self.t[-1] - self.t[0])


@dataclass
class Motion:
    """The motion of a track: its segments on the grid, the flags, the filter's window
    [s] and the g [m/s²] of the coordinated bank (:func:`motion`)."""

    track: Track
    segments: list
    flags: list = field(default_factory=list)
    smooth_s: float = SMOOTH_S      # the filter's window used [s]
    g: float = G

    @property
    def flagged_reasons(self) -> dict:
        out = {}
        for f in self.flags:
            out[f.reason] = out.get(f.reason, 0) + 1
        return out


def _enu(lat, lon, lat0, lon0):
    """Local north/east [m] of positions [deg] about (lat0, lon0)."""
    n = np.radians(lat - lat0) * EARTH_RADIUS
    e = np.radians(((lon - lon0 + 180.0) % 360.0) - 180.0) * EARTH_RADIUS * math.cos(math.radians(lat0))
    return n, e


def _screen(tr: Track) -> tuple[np.ndarray, list, list]:
    """The samples used (a mask), the flags, and the indices where the flight restarts."""
    n = len(tr)
    flags = []
    use = np.ones(n, dtype=bool)
    for r in tr.incomplete:
        use[r - 1] = False
        flags.append(Flag(r, float(tr.t[r - 1]), "missing value", "a position, altitude, speed or track"))
    fast = use & (tr.groundspeed > MAX_SPEED)
    for i in np.nonzero(fast)[0]:
        use[i] = False
        flags.append(Flag(int(tr.rows[i]), float(tr.t[i]), "speed",
                          f"{tr.groundspeed[i]:.0f} m/s beyond {MAX_SPEED:.0f} m/s"))
    idx = np.nonzero(use)[0]
    if idx.size == 0:
        return use, flags, []
    lat0, lon0 = float(tr.latitude[idx[0]]), float(tr.longitude[idx[0]])
    N, Ea = _enu(tr.latitude, tr.longitude, lat0, lon0)
    restarts, last, rejected = [], int(idx[0]), 0
    for i in idx[1:]:
        i = int(i)
        dt = tr.t[i] - tr.t[last]
        d = math.hypot(N[i] - N[last], Ea[i] - Ea[last])
        vmax = max(tr.groundspeed[i], tr.groundspeed[last])
        if d == 0.0 and vmax > FROZEN_SPEED and dt > 0:
            use[i] = False
            flags.append(Flag(int(tr.rows[i]), float(tr.t[i]), "frozen position",
                              f"the position of row {tr.rows[last]} again at {vmax:.0f} m/s"))
            continue
        if dt > GAP_S:              # a gap: no test across it, the flight is split there
            last, rejected = i, 0
            continue
        if d > JUMP_FACTOR * vmax * dt + JUMP_SLACK_M:
            rejected += 1
            if rejected >= REANCHOR:    # the earlier positions were the wrong ones: restart here
                restarts.append(i)
                last, rejected = i, 0
                continue
            use[i] = False
            flags.append(Flag(int(tr.rows[i]), float(tr.t[i]), "position jump",
                              f"{d / 1000:.1f} km in {dt:.0f} s at {vmax:.0f} m/s"))
            continue
        last, rejected = i, 0
    return use, flags, restarts


def _runs(t: np.ndarray, use: np.ndarray, restarts) -> list:
    """Index runs of used samples without a gap longer than GAP_S or a restart."""
    idx = np.nonzero(use)[0]
    if idx.size == 0:
        return []
    cut = set(restarts)
    runs, cur = [], [int(idx[0])]
    for i in idx[1:]:
        i = int(i)
        if t[i] - t[cur[-1]] > GAP_S or i in cut:
            runs.append(cur)
            cur = []
        cur.append(i)
    runs.append(cur)
    return [np.array(r) for r in runs]


def _smooth(x: np.ndarray, dt: float, window_s: float, deriv: int = 0) -> np.ndarray:
    w = int(round(window_s / dt)) | 1               # odd number of points
    if w <= SMOOTH_ORDER + 1:           # no smoothing: finite differences
        out = np.array(x, dtype=float)
        for _ in range(deriv):
            out = np.gradient(out, dt)
        return out
    return savgol_filter(x, w, SMOOTH_ORDER, deriv=deriv, delta=dt, mode="interp")


def _segment(tr: Track, run: np.ndarray, dt: float, window_s: float, g: float):
    """The grid of one run of samples, smoothed; None if shorter than the window."""
    t = tr.t[run]
    t0 = math.ceil(t[0] / dt) * dt
    grid = np.arange(t0, t[-1] + 1e-9, dt)
    if grid.size < 2 or grid[-1] - grid[0] < max(MIN_SEGMENT_S, window_s):
        return None

    def lin(y):
        return make_interp_spline(t, y, k=1)(grid)

    lat, lon = lin(tr.latitude[run]), lin(np.unwrap(tr.longitude[run], period=360.0))
    alt = lin(tr.altitude[run])
    la, lo = np.radians(lat), np.radians(lon)
    r = EARTH_RADIUS + alt
    # the ground velocity and acceleration of the positions (north, east), smoothed
    dla, dlo = _smooth(la, dt, window_s, 1), _smooth(lo, dt, window_s, 1)
    d2la, d2lo = _smooth(la, dt, window_s, 2), _smooth(lo, dt, window_s, 2)
    c = np.cos(la)
    vn, ve = r * dla, r * c * dlo
    an, ae = r * d2la, r * (c * d2lo - np.sin(la) * dla * dlo)
    Vp = np.maximum(np.hypot(vn, ve), 1e-6)
    hd = np.unwrap(np.arctan2(ve, vn))
    rate = (vn * ae - ve * an) / Vp ** 2
    # the speed and its rate: the reported ground speed's (the positions' along-track
    # timing jitters by up to a second: their acceleration is noise of 1 m/s²)
    gs = lin(tr.groundspeed[run])
    V = _smooth(gs, dt, window_s)
    accel = _smooth(gs, dt, window_s, 1)
    bank = np.arctan(V * rate / g)
    vr_raw = tr.vertical_rate[run]
    ok = np.isfinite(vr_raw)
    vr = _smooth(make_interp_spline(t[ok], vr_raw[ok], k=1)(grid), dt, window_s) if ok.sum() >= 2 \
        else _smooth(alt, dt, window_s, 1)
    seg = Segment(grid, lat, lon, alt, V, hd, rate, bank, accel, vr)
    # the reported ground velocity, for the check against the positions'
    rep_n = lin(tr.groundspeed[run] * np.cos(tr.track[run]))
    rep_e = lin(tr.groundspeed[run] * np.sin(tr.track[run]))
    seg.reported_miss = np.hypot(_smooth(rep_n, dt, window_s) - vn, _smooth(rep_e, dt, window_s) - ve)
    return seg


def _grid_flags(seg: Segment) -> tuple[np.ndarray, list]:
    """Grid points whose bank is beyond :data:`MAX_BANK_DEG` or whose vertical rate is
    beyond :data:`MAX_VERTICAL_RATE` (a mask of them, and their flags: the segment is
    split there), and the runs where the reported ground velocity disagrees with the
    positions' (flags only: the motion is the positions')."""
    miss = seg.reported_miss
    bad_v = miss > VELOCITY_TOL
    bad_b = np.abs(np.degrees(seg.bank)) > MAX_BANK_DEG
    bad_z = np.abs(seg.vertical_rate) > MAX_VERTICAL_RATE
    flags = []
    for k in np.nonzero(bad_b | bad_z)[0]:
        if bad_b[k]:
            flags.append(Flag(0, float(seg.t[k]), "bank",
                              f"coordinated bank {abs(np.degrees(seg.bank[k])):.0f}° beyond "
                              f"{MAX_BANK_DEG:.0f}°"))
        else:
            flags.append(Flag(0, float(seg.t[k]), "vertical rate",
                              f"{abs(seg.vertical_rate[k]) * 60 / 0.3048:.0f} ft/min beyond "
                              f"{MAX_VERTICAL_RATE * 60 / 0.3048:.0f} ft/min"))
    k = np.nonzero(bad_v)[0]
    if k.size:
        breaks = np.nonzero(np.diff(k) > 1)[0]
        for a, b in zip(np.r_[0, breaks + 1], np.r_[breaks, k.size - 1]):
            i, j = int(k[a]), int(k[b])
            flags.append(Flag(0, float(seg.t[i]), "reported velocity",
                              f"for {seg.t[j] - seg.t[i] + DT:.0f} s the reported ground speed and "
                              f"track are up to {miss[i:j + 1].max():.0f} m/s off the positions' "
                              "(not used: the motion is the positions')"))
    return bad_b | bad_z, flags


def _cut(seg: Segment, keep: np.ndarray) -> list:
    """The runs of ``keep`` of a segment, each a segment of its own (short ones dropped:
    the caller counts what they cover)."""
    out, k = [], np.nonzero(keep)[0]
    if k.size == 0:
        return out
    breaks = np.nonzero(np.diff(k) > 1)[0]
    for a, b in zip(np.r_[0, breaks + 1], np.r_[breaks, k.size - 1]):
        sl = slice(int(k[a]), int(k[b]) + 1)
        part = Segment(*(getattr(seg, f)[sl] for f in Segment.__dataclass_fields__))
        if part.duration >= MIN_SEGMENT_S:
            out.append(part)
    return out


def smoothing_window(tr: Track) -> float:
    """The Savitzky–Golay window of a track: :data:`SMOOTH_SAMPLES` median sampling
    steps, at least :data:`SMOOTH_S`.

    So that every quadratic fit sees about as many samples whatever the receiver's
    rate.

    Parameters
    ----------
    tr : Track
        The track; its sample times ``tr.t`` [s] give the median sampling step.

    Returns
    -------
    float
        The filter's window [s]: max(:data:`SMOOTH_S`, :data:`SMOOTH_SAMPLES` × the
        median step between samples); :data:`SMOOTH_S` for a track of one sample.
    """
    steps = np.diff(tr.t)
    return max(SMOOTH_S, SMOOTH_SAMPLES * float(np.median(steps))) if steps.size else SMOOTH_S


def motion(tr: Track, dt: float = DT, smooth_s: float | None = None, g: float = G) -> Motion:
    """The motion of a track on the grid, smoothed, its unflyable samples flagged.

    The samples are screened (missing value, speed, position jump, frozen position),
    the used ones split at gaps longer than :data:`GAP_S`, each run interpolated on
    the grid and smoothed, and the grid points of a bank beyond :data:`MAX_BANK_DEG`
    or a vertical rate beyond :data:`MAX_VERTICAL_RATE` cut out (the method:
    docs/modules/flights_motion.md).

    Parameters
    ----------
    tr : Track
        The track (SI: times [s], positions [deg], altitude [m], ground speed [m/s],
        track [rad], vertical rate [m/s]).
    dt : float
        The grid step [s]; default :data:`DT`, the envelope's linear-model step
        (the windows and the error model assume it).
    smooth_s : float or None
        The Savitzky–Golay window [s]; None: :func:`smoothing_window` of the track.
        A window of at most 3 grid points (``round(smooth_s / dt)`` made odd) is
        no smoothing: finite differences.
    g : float
        The gravity of the coordinated bank φ = atan(V·ω/g) [m/s²]; default
        :data:`G` (:func:`derivations.flights.fly.prepare` passes the parameter
        file's).

    Returns
    -------
    Motion
        ``track`` (``tr``); ``segments``: the :class:`Segment` list, in time order,
        each on t = k·``dt`` [s] since the track's first sample, lasting at least
        :data:`MIN_SEGMENT_S` and the window (shorter stretches are not kept);
        ``flags``: every :class:`Flag` (a file row, or a grid time [s]) sorted by
        time; ``smooth_s``: the window used [s]; ``g`` [m/s²].
    """
    if smooth_s is None:
        smooth_s = smoothing_window(tr)
    use, flags, restarts = _screen(tr)
    segs = []
    for run in _runs(tr.t, use, restarts):
        seg = _segment(tr, run, dt, smooth_s, g)
        if seg is None:
            continue
        bad, more = _grid_flags(seg)
        flags += more
        segs += _cut(seg, ~bad) if bad.any() else [seg]
    flags.sort(key=lambda f: (f.t, f.row))
    return Motion(tr, segs, flags, smooth_s, g)


def bank_effect(tr: Track, windows_s=(0.0, 10.0, 30.0, 60.0), dt: float = DT, g: float = G) -> dict:
    """The coordinated bank over the whole track for several smoothing windows: what
    the filter does to the derived bank.

    Parameters
    ----------
    tr : Track
        The track.
    windows_s : sequence of float
        The Savitzky–Golay windows [s] to compare; 0: no smoothing (finite
        differences).
    dt : float
        The grid step [s] (default :data:`DT`).
    g : float
        The gravity of the coordinated bank [m/s²] (default :data:`G`).

    Returns
    -------
    dict
        ``{window [s]: (t, bank)}``: the grid times [s] since the track's first
        sample and the coordinated bank [rad] (right turn > 0) of every segment of
        :func:`motion` with that window, one NaN point half a step after each
        segment's end (a break in a plotted line); two empty arrays when no segment
        is kept.
    """
    out = {}
    for w in windows_s:
        m = motion(tr, dt, max(w, 1e-9), g)
        ts, bs = [], []
        for seg in m.segments:
            ts += [seg.t, [seg.t[-1] + dt / 2]]
            bs += [seg.bank, [np.nan]]
        out[w] = (np.concatenate(ts), np.concatenate(bs)) if ts else (np.array([]), np.array([]))
    return out
