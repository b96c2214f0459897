"""The linear model along a real window, checked in the pyins strapdown simulation.

The window's motion (ground speed, track, coordinated bank, level at the
window's mean altitude) is sampled at :data:`DT` and flown by pyins with an
ideal IMU (:mod:`derivations.simulation.strapdown`, the path every strapdown
check of the book takes): each axis of each row of the unit alone, at the
unit's figure (the errors at the loss as the integrator's start), gives the
superposed response; the worst direction and signs at the worst time
(:func:`derivations.specification.budget.support`, as the joint check of
:mod:`derivations.verification.checks` takes them), then one run with every
component injected at once with those signs. Its peak with the unit's k·σ,
over δr, is compared with the linear model's ``peak_ratio`` of the window.
"""
from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from ..common.cache import disk_cache
from ..specification import budget as BU
from ..specification.params import Parameters
from ..verification import checks as VC
from .error import Unit
from .motion import DT as GRID_DT
from .windows import Window, samples_per_window

#: the strapdown simulation's step [s]
DT = 0.5


@dataclass(frozen=True)
class StrapdownWindow:
    """One window's peak error over δr in the linear model and in pyins."""

    start_s: float            # the loss, seconds since the track's first sample
    linear: float             # the linear model's peak / δr
    strapdown: float          # pyins' peak / δr (all components at once, with k·σ)
    at_s: float               # the strapdown peak's time after the loss [s]

    @property
    def agreement(self) -> float:
        """strapdown / linear − 1."""
        return self.strapdown / self.linear - 1.0


def trajectory(seg, a: int, n: int, dt: float = DT):
    """The window's motion as a pyins trajectory (level, at its mean altitude).

    Parameters
    ----------
    seg : Segment
        The segment (or any object with the arrays ``speed`` [m/s], ``heading`` and
        ``bank`` [rad], ``altitude`` [m], ``latitude``, ``longitude`` [deg]) on the
        motion's grid (:data:`derivations.flights.motion.DT`).
    a : int
        The grid index of the loss.
    n : int
        The window's grid points (:func:`derivations.flights.windows.samples_per_window`).
    dt : float
        The simulation's step [s] (default :data:`DT`); speed, track and bank are
        interpolated linearly on it.

    Returns
    -------
    derivations.simulation.trajectories.Trajectory
        ``time`` [s] from the loss, step ``dt``; ``lla``: latitude, longitude [deg]
        integrated from the position at the loss, altitude the window's mean [m];
        ``rph``: roll = the coordinated bank, pitch 0, heading = the ground track
        [deg]; ``velocity_n``: north, east, down [m/s] (down 0).
    """
    from ..simulation import trajectories as tr
    t_grid = np.arange(n) * GRID_DT
    time = np.arange(0.0, t_grid[-1] + 1e-9, dt)
    sl = slice(a, a + n)
    V = np.interp(time, t_grid, seg.speed[sl])
    hd = np.interp(time, t_grid, seg.heading[sl])
    roll = np.interp(time, t_grid, seg.bank[sl])
    alt = float(np.mean(seg.altitude[sl]))
    vel = np.zeros((len(time), 3))
    vel[:, 0], vel[:, 1] = V * np.cos(hd), V * np.sin(hd)
    rph = np.zeros((len(time), 3))
    rph[:, 0], rph[:, 2] = np.degrees(roll), np.degrees(hd)
    lla = tr._integrate_lla(time, vel, float(seg.latitude[a]), float(seg.longitude[a]), alt)
    return tr.Trajectory(time, lla, rph, vel, {"end": float(time[-1])}, ["real window"])


def check(seg, w: Window, p: Parameters, unit: Unit) -> StrapdownWindow:
    """One window in pyins (cached on disk by the window's motion and the unit).

    Parameters
    ----------
    seg : Segment
        The segment the window lies in.
    w : Window
        The window, flown by :func:`derivations.flights.error.fly` (its
        ``peak_ratio`` is the linear model's).
    p : Parameters
        The parameter set (``outage`` [s], ``delta_r`` [m], the random reading).
    unit : Unit
        The figures flown: the same as the linear model's, for a comparison.

    Returns
    -------
    StrapdownWindow
        ``start_s``: the loss [s] since the track's first sample; ``linear``: the
        linear model's peak over δr [1]; ``strapdown``: pyins' peak (every component
        at once, with the worst signs, plus k·σ) over δr [1]; ``at_s``: its time
        after the loss [s].
    """
    n = samples_per_window(p)
    sl = slice(w.index, w.index + n)
    motion = (tuple(np.round(seg.speed[sl], 9)), tuple(np.round(seg.heading[sl], 12)),
              tuple(np.round(seg.bank[sl], 12)), float(np.mean(seg.altitude[sl])),
              float(seg.latitude[w.index]), float(seg.longitude[w.index]))
    from dataclasses import replace
    return _check_disk(motion, w.start_s, float(w.peak_ratio), replace(p, source=""), unit)


@disk_cache
def _check_disk(motion, start_s: float, linear: float, p: Parameters, unit: Unit) -> StrapdownWindow:
    from ..simulation import strapdown as sd

    class _Seg:
        speed, heading, bank = (np.array(x) for x in motion[:3])
        altitude = np.full(len(motion[0]), motion[3])
        latitude = np.full(len(motion[0]), motion[4])
        longitude = np.full(len(motion[0]), motion[5])

    n = len(motion[0])
    traj = trajectory(_Seg, 0, n)
    scale = dict(unit.scale)
    comps = [(k, ax) for k in BU.ROW_KEYS if scale[k] for ax in sd.axes_for(BU.KIND[k][1])]
    init = [(k, a) for k in ("initial.heading", "initial.velocity") if scale[k]
            for a in range(1 if k == "initial.heading" else 2)]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        runs = [sd.simulate_error(traj, *BU.KIND[k], ax, scale[k]).values for k, ax in comps]
        runs += [sd.simulate_errors(traj, [], **VC._initial_kwargs(k, a, scale[k])).values
                 for k, a in init]
        C = np.stack(runs)                                  # (axes, T, 2) [m]
        ksig = unit.random_radius(p, traj.time)
        g, _, s = BU.support(C)
        j = int(np.argmax(g + ksig))
        signs = s[:, j]
        inj = [(*BU.KIND[k], ax, si * scale[k]) for (k, ax), si in zip(comps, signs)]
        start = VC._initial_start([(k, a, si * scale[k]) for (k, a), si in zip(init, signs[len(comps):])])
        A = sd.simulate_errors(traj, inj, **start).values
    total = (np.hypot(*A.T) + ksig) / p.delta_r
    k = int(np.argmax(total))
    return StrapdownWindow(start_s, linear, float(total[k]), float(traj.time[k]))
