"""Parameterised flight trajectories for the strapdown verification.

Small, plain-numpy generators of the "characteristic manoeuvres" of the paper:
straight level flight, a coordinated heading turn with roll-in / roll-out at a
finite roll rate, and a longitudinal speed change, plus the concatenation of
such segments.  The output is exactly what :func:`pyins.sim.generate_imu`
needs (time, lla, rph, velocity_n); the IMU readings themselves are produced
by pyins from it (see :mod:`derivations.simulation.strapdown`).

Frames, units and sign conventions
----------------------------------
* **Inputs** are SI with angles in **radians**: speed [m/s], altitude [m],
  latitude / longitude / heading / bank / turn angle [rad], roll rate [rad/s],
  longitudinal acceleration [m/s^2], time step and durations [s].
* **Outputs** follow pyins: ``lla`` = (latitude [deg], longitude [deg],
  altitude [m]); ``rph`` = (roll, pitch, heading) in **degrees**;
  ``velocity_n`` in the local **NED** frame [m/s].
* pyins body frame: x forward, y right wing, z down.  The paper's body frame
  is X forward, Y up, Z right, i.e. ``X = x``, ``Y = -z``, ``Z = y``.
* Heading ψ is measured from north towards east (NED, right-handed about
  down).  Roll φ is positive right wing down.  A positive heading change is
  a right turn (clockwise seen from above) and is flown with positive roll.
* Coordinated turn: the turn rate is ψ̇ = g·tan(φ)/V with g the pyins (WGS84
  Somigliana) gravity at the initial latitude and the flight altitude.  Pitch
  is held at zero, the velocity is along the heading (no sideslip, no angle
  of attack modelled), altitude is constant (vertical velocity 0).

The attitude / speed profiles are evaluated analytically at every sample
(e.g. heading during a constant-rate roll-in is ψ0 + g/(V·p)·(−ln cos(p·τ))),
so segment boundaries need not fall on the sampling grid and heading, roll
and speed are continuous everywhere.  Position is obtained by integrating the
NED velocity with the same cubic-spline scheme pyins uses internally.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Callable, Sequence

import numpy as np

from ..common.cache import disk_cache

# pyins (and SciPy's interpolation) are imported where they are used: importing
# pyins takes seconds, and the command line needs only the Earth model's numbers
# at one point (:func:`_earth_at`, cached on disk)

__all__ = [
    "Trajectory", "Segment", "gravity", "straight", "turn", "turn_ramps", "least_turn", "speed_change",
    "concatenate", "sample", "grid_size", "straight_level_flight", "heading_turn_flight",
    "speed_change_flight", "schuler_period",
]


@dataclass
class Trajectory:
    """Sampled trajectory in the form pyins wants.

    Attributes
    ----------
    time : ndarray, shape (n,)
        Time [s], starting at 0 with constant step.
    lla : ndarray, shape (n, 3)
        Latitude [deg], longitude [deg], altitude [m].
    rph : ndarray, shape (n, 3)
        Roll, pitch, heading [deg] (pyins convention, body x-fwd/y-right/z-down
        relative to NED).
    velocity_n : ndarray, shape (n, 3)
        NED velocity [m/s].
    events : dict
        Named event times [s], e.g. ``'manoeuvre_start'``, ``'manoeuvre_end'``.
    segments : list of str
        Human-readable description of the segments.
    cache : dict
        Scratch space used by :mod:`derivations.simulation.strapdown` (ideal IMU, reference
        run).  Not part of the physical description.
    """
    time: np.ndarray
    lla: np.ndarray
    rph: np.ndarray
    velocity_n: np.ndarray
    events: dict = field(default_factory=dict)
    segments: list = field(default_factory=list)
    cache: dict = field(default_factory=dict, repr=False, compare=False)

    @property
    def dt(self) -> float:
        return float(self.time[1] - self.time[0])

    @property
    def duration(self) -> float:
        return float(self.time[-1] - self.time[0])


@dataclass
class Segment:
    """One flight segment with an analytic profile.

    ``profile(tau, V0, psi0)`` returns (V, psi, roll) arrays [m/s, rad, rad] for
    local times ``0 <= tau <= duration`` given the speed and heading at the
    segment start.  ``V_end`` / ``psi_end`` give the end state.
    """
    duration: float
    profile: Callable
    end: Callable
    name: str
    is_manoeuvre: bool = False


@lru_cache(maxsize=64)
def _earth_at(latitude: float, altitude: float) -> tuple:
    """pyins' WGS84 model at one point: (gravity [m/s²], R_N, R_E [m]) at ``latitude``
    [rad] and ``altitude`` [m].

    Cached in the process and on disk (:mod:`derivations.common.cache`): the numbers
    are pyins' own, and a command that needs only them does not import pyins.
    """
    return _earth_disk(float(latitude), float(altitude))


@disk_cache
def _earth_disk(latitude: float, altitude: float) -> tuple:
    from ..common import progress
    progress.show("loading the Earth model (pyins)")
    from pyins import earth
    g = float(earth.gravity(np.rad2deg(latitude), altitude))
    rn, re, _ = earth.principal_radii(np.rad2deg(latitude), altitude)
    return g, float(rn), float(re)


def gravity(latitude: float, altitude: float) -> float:
    """pyins' WGS 84 gravity [m/s²] at ``latitude`` [rad] and ``altitude`` [m]: the
    strapdown simulation's (the linear model takes the parameter file's g)."""
    return _earth_at(latitude, altitude)[0]


def straight(duration: float) -> Segment:
    """Straight level flight at constant speed and heading for ``duration`` s."""
    if duration < 0:
        raise ValueError("duration must be non-negative")

    def profile(tau, V0, psi0):
        return np.full_like(tau, V0), np.full_like(tau, psi0), np.zeros_like(tau)

    return Segment(duration, profile, lambda V0, psi0: (V0, psi0),
                   f"straight {duration:g} s")


def turn_ramps(bank: float, roll_rate: float, speed: float, g: float) -> float:
    """Heading change [rad] of the roll-in and roll-out ramps of a coordinated
    turn (:func:`turn`) at ``bank`` [rad], ``roll_rate`` [rad/s], ``speed``
    [m/s] and gravity ``g`` [m/s²]: the smallest heading change a turn at this
    bank can fly (two ramps of (g/(V·p))·(−ln cos γ) each)."""
    k = g / (speed * roll_rate)
    return 2 * k * (-math.log(math.cos(bank)))


def least_turn(bank: float, roll_rate: float, speed: float, g: float,
               in_progress: bool = False) -> float:
    """The smallest heading change [rad] :func:`turn` can fly with these
    arguments: both ramps (:func:`turn_ramps`), or the roll-out alone for a
    turn ``in_progress`` (already at the bank at τ = 0). The envelope's turn
    grid, its loss-in-a-turn limits and the strapdown segments all ask this."""
    return turn_ramps(bank, roll_rate, speed, g) * (0.5 if in_progress else 1.0)


def turn(delta_psi: float, bank: float, roll_rate: float, speed: float,
         g: float, in_progress: bool = False) -> Segment:
    """Coordinated level heading turn.

    Roll goes linearly from 0 to ±``bank`` at ``roll_rate`` (roll-in), is held,
    and goes back linearly to 0 at the same rate (roll-out).  During the whole
    segment ψ̇ = g·tan(φ)/V (so heading keeps changing during roll-in/out),
    and the held-bank duration is chosen so that the total heading change is
    exactly ``delta_psi``.

    ``in_progress``: the turn is already at ±``bank`` at τ = 0 (its roll-in was
    flown before the segment: the loss of GNSS in a turn); the segment holds the
    bank and rolls out, and ``delta_psi`` is the heading change still to come
    (at least one ramp's).

    Parameters
    ----------
    delta_psi : float
        Heading change [rad]; positive = right turn (positive roll).
    bank : float
        Bank angle magnitude during the steady part [rad], 0 < bank < π/2.
    roll_rate : float
        Roll rate magnitude during roll-in/out [rad/s].
    speed : float
        True airspeed = ground speed [m/s] (constant in the turn).
    g : float
        Gravity magnitude used for the coordinated-turn condition [m/s^2].
    """
    if not 0 < bank < np.pi / 2:
        raise ValueError("bank must be in (0, pi/2) rad")
    if roll_rate <= 0 or speed <= 0:
        raise ValueError("roll_rate and speed must be positive")
    sgn = 1.0 if delta_psi >= 0 else -1.0
    t_roll = bank / roll_rate
    k = g / (speed * roll_rate)
    dpsi_roll = k * (-np.log(np.cos(bank)))          # heading change of one ramp
    turn_rate = g * np.tan(bank) / speed
    ramps = 1 if in_progress else 2
    t_hold = (abs(delta_psi) - ramps * dpsi_roll) / turn_rate
    if t_hold < 0:
        raise ValueError("turn angle too small for this bank / roll rate; "
                         "reduce the bank angle")
    # the roll-in: none when the turn is in progress (flown before the segment)
    t_in, psi_in = (0.0, 0.0) if in_progress else (t_roll, dpsi_roll)
    duration = t_hold + t_roll if in_progress else 2 * t_roll + t_hold

    def profile(tau, V0, psi0):
        tau = np.asarray(tau, dtype=float)
        roll = np.empty_like(tau)
        dpsi = np.empty_like(tau)
        a = tau <= t_in if t_in > 0 else np.zeros(tau.shape, dtype=bool)
        b = ~a & (tau <= t_in + t_hold)
        c = ~a & ~b
        roll[a] = roll_rate * tau[a]
        dpsi[a] = k * (-np.log(np.cos(roll[a])))
        roll[b] = bank
        dpsi[b] = psi_in + turn_rate * (tau[b] - t_in)
        s = np.clip(duration - tau[c], 0.0, t_roll)   # time left to wings level
        roll[c] = roll_rate * s
        dpsi[c] = abs(delta_psi) - k * (-np.log(np.cos(roll[c])))
        return np.full_like(tau, V0), psi0 + sgn * dpsi, sgn * roll

    if in_progress:
        name = (f"the rest of a turn at bank {np.rad2deg(bank):g} deg: "
                f"{np.rad2deg(delta_psi):g} deg more, then roll-out at "
                f"{np.rad2deg(roll_rate):g} deg/s ({duration:.1f} s)")
    else:
        name = (f"turn {np.rad2deg(delta_psi):g} deg at bank "
                f"{np.rad2deg(bank):g} deg, roll rate "
                f"{np.rad2deg(roll_rate):g} deg/s ({duration:.1f} s)")
    return Segment(duration, profile, lambda V0, psi0: (V0, psi0 + delta_psi), name,
                   is_manoeuvre=True)


def speed_change(delta_v: float, acceleration: float) -> Segment:
    """Longitudinal speed change ``delta_v`` [m/s] at constant ``acceleration``.

    ``acceleration`` [m/s^2] is a magnitude; the sign is taken from
    ``delta_v``.  Heading constant, wings level, pitch zero.
    """
    if acceleration <= 0:
        raise ValueError("acceleration must be positive")
    duration = abs(delta_v) / acceleration
    a = np.sign(delta_v) * acceleration

    def profile(tau, V0, psi0):
        tau = np.asarray(tau, dtype=float)
        return V0 + a * tau, np.full_like(tau, psi0), np.zeros_like(tau)

    return Segment(duration, profile, lambda V0, psi0: (V0 + delta_v, psi0),
                   f"speed change {delta_v:+g} m/s at {acceleration:g} m/s^2 "
                   f"({duration:.1f} s)", is_manoeuvre=True)


def _integrate_lla(time, velocity_n, lat0_deg, lon0_deg, alt):
    """Integrate NED velocity to lla the same way pyins.sim.generate_imu does."""
    from pyins import earth
    from scipy.interpolate import CubicSpline
    lat0 = np.deg2rad(lat0_deg)
    lat = np.full_like(time, lat0)
    for _ in range(3):
        rn, _, _ = earth.principal_radii(np.rad2deg(lat), alt)
        lat = lat0 + CubicSpline(time, velocity_n[:, 0] / rn).antiderivative()(time)
    lat_deg = np.rad2deg(lat)
    _, _, rp = earth.principal_radii(lat_deg, alt)
    lon = lon0_deg + np.rad2deg(
        CubicSpline(time, velocity_n[:, 1] / rp).antiderivative()(time))
    lla = np.empty((len(time), 3))
    lla[:, 0] = lat_deg
    lla[:, 1] = lon
    lla[:, 2] = alt
    return lla


def grid_size(segments: Sequence[Segment], dt: float) -> int:
    """How many samples t = k·dt :func:`sample` gives a segment sequence (t ≤ its duration)."""
    total = np.cumsum([0.0] + [s.duration for s in segments])[-1]
    return int(np.floor(total / dt + 1e-9)) + 1


def sample(segments: Sequence[Segment], speed: float, dt: float,
           heading: float = 0.0, samples: int | None = None):
    """Speed, heading and roll of a segment sequence on the grid ``t = k·dt``.

    The one sampling of the flight profiles, shared by :func:`concatenate`
    (the pyins input) and the linear envelope model of
    :mod:`derivations.specification.envelope`, so both fly exactly the same manoeuvres.
    Returns ``(time [s], V [m/s], psi [rad], roll [rad], events)``; events as
    in :func:`concatenate`. ``samples``: only the first ``samples`` samples of
    the grid (the same values; the events are those of the whole sequence).
    """
    starts = np.cumsum([0.0] + [s.duration for s in segments])
    n_all = grid_size(segments, dt)
    n = n_all if samples is None else max(1, min(n_all, int(samples)))
    time = np.arange(n) * dt
    V = np.empty(n)
    psi = np.empty(n)
    roll = np.empty(n)
    V0, psi0 = speed, heading
    events = {}
    for i, seg in enumerate(segments):
        t0, t1 = starts[i], starts[i + 1]
        last = i == len(segments) - 1
        # the samples t0 <= t < t1 (t <= t1 for the last segment): a slice, time is sorted
        k = slice(int(np.searchsorted(time, t0, "left")),
                  int(np.searchsorted(time, t1, "right" if last else "left")))
        V[k], psi[k], roll[k] = seg.profile(time[k] - t0, V0, psi0)
        if seg.is_manoeuvre:
            events.setdefault("manoeuvre_start", t0)
            events["manoeuvre_end"] = t1
        V0, psi0 = seg.end(V0, psi0)
    events["end"] = np.arange(n_all)[-1] * dt
    return time, V, psi, roll, events


def concatenate(segments: Sequence[Segment], speed: float, altitude: float,
                latitude: float, dt: float, longitude: float = 0.0,
                heading: float = 0.0) -> Trajectory:
    """Sample a sequence of segments on a uniform grid ``t = k·dt``.

    Parameters
    ----------
    segments : sequence of Segment
        Flown in order; each starts from the end speed/heading of the previous.
    speed : float
        Initial speed [m/s].
    altitude : float
        Constant altitude [m].
    latitude, longitude : float
        Initial position [rad].
    dt : float
        Sampling step [s] (the IMU rate is 1/dt).
    heading : float
        Initial heading [rad] from north towards east.

    Returns
    -------
    Trajectory
        With ``events['manoeuvre_start']`` / ``['manoeuvre_end']`` set to the
        start of the first and the end of the last manoeuvre segment (turn or
        speed change), and ``events['end']``.
    """
    time, V, psi, roll, events = sample(segments, speed, dt, heading)
    n = len(time)
    velocity_n = np.zeros((n, 3))
    velocity_n[:, 0] = V * np.cos(psi)
    velocity_n[:, 1] = V * np.sin(psi)
    rph = np.zeros((n, 3))
    rph[:, 0] = np.rad2deg(roll)
    rph[:, 2] = np.rad2deg(psi)
    lla = _integrate_lla(time, velocity_n, np.rad2deg(latitude),
                         np.rad2deg(longitude), altitude)
    return Trajectory(time, lla, rph, velocity_n, events,
                      [s.name for s in segments])


def straight_level_flight(duration: float, speed: float = 200.0,
                          altitude: float = 10e3,
                          latitude: float = np.deg2rad(50.0),
                          dt: float = 0.1, heading: float = 0.0,
                          longitude: float = 0.0) -> Trajectory:
    """Straight level flight at constant speed and heading (SI, radians)."""
    return concatenate([straight(duration)], speed, altitude, latitude, dt,
                       longitude, heading)


def heading_turn_flight(delta_psi: float = np.pi, bank: float = np.deg2rad(30.0),
                        speed: float = 200.0, altitude: float = 10e3,
                        latitude: float = np.deg2rad(50.0),
                        roll_rate: float = np.deg2rad(10.0), dt: float = 0.1,
                        t_before: float = 60.0, t_after: float = 2700.0,
                        heading: float = 0.0, longitude: float = 0.0
                        ) -> Trajectory:
    """Straight → coordinated heading turn ``delta_psi`` → straight.

    ``t_before`` / ``t_after`` [s] are the straight-flight durations before and
    after the turn (the default 45 min after covers the Schuler peak at T_S/2).
    Turn rate uses the pyins gravity at the initial latitude and altitude.
    """
    g = gravity(latitude, altitude)
    segs = [straight(t_before), turn(delta_psi, bank, roll_rate, speed, g),
            straight(t_after)]
    return concatenate(segs, speed, altitude, latitude, dt, longitude, heading)


def speed_change_flight(delta_v: float = 200.0, acceleration: float = 2.0,
                        speed: float = 200.0, altitude: float = 10e3,
                        latitude: float = np.deg2rad(50.0), dt: float = 0.1,
                        t_before: float = 60.0, t_after: float = 2700.0,
                        heading: float = 0.0, longitude: float = 0.0
                        ) -> Trajectory:
    """Straight → longitudinal speed change ``delta_v`` → straight.

    ``speed`` is the initial speed; the final one is ``speed + delta_v``.
    """
    segs = [straight(t_before), speed_change(delta_v, acceleration),
            straight(t_after)]
    return concatenate(segs, speed, altitude, latitude, dt, longitude, heading)


def schuler_period(latitude: float, altitude: float, direction: str = "mean"
                   ) -> float:
    """Schuler period 2π·sqrt(R/g) [s] with the pyins Earth model.

    ``latitude`` in rad.  ``direction`` 'north' uses the meridian radius
    R_N + h, 'east' the prime-vertical radius R_E + h, 'mean' their geometric
    mean.  g is the WGS84 (Somigliana, free-air corrected) gravity; at 50° and
    10 km T_S ≈ 84.6 min, at the equator and sea level ≈ 84.4 min.
    """
    _, rn, re = _earth_at(latitude, altitude)
    R = {"north": rn, "east": re, "mean": np.sqrt(rn * re)}[direction]
    return float(2 * np.pi * np.sqrt(R / gravity(latitude, altitude)))
