"""The initial-error responses checked by the pyins strapdown integrator.

:mod:`derivations.specification.initial_errors` gives δr(t) per unit heading
error and per unit velocity error at the loss of GNSS, in the book's model
(``earth=False``) and with the Earth and transport rates (``earth=True``).
Here pyins' own strapdown integrator (:mod:`derivations.simulation.strapdown`,
vertical channel held, an ideal IMU, the error taken against the error-free
run) flies the same flight started with that heading or velocity error, and
the responses are compared over the whole window of the envelope (the outage
and the Schuler peak after the last manoeuvre).
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

from ..common.cache import disk_cache
from ..specification import envelope as E
from ..specification import initial_errors as IE
from ..specification.params import Parameters

#: the errors injected: 0.1° of heading and 0.1 m/s of velocity (small, linear)
HEADING = math.radians(0.1)
VELOCITY = 0.1
#: IMU sample interval of the runs [s]
DT = 0.2


@dataclass(frozen=True)
class Check:
    flight: str
    error: str                   # "heading", "velocity N1", "velocity E1"
    magnitude: float             # injected [rad | m/s]
    pyins_peak: float            # max |δr| of the strapdown run over the window [m]
    book_peak: float             # the book's model's [m]
    earth_peak: float            # the derived model with Earth and transport rates [m]
    book_error: float            # max |book − pyins| / pyins peak
    earth_error: float           # max |earth − pyins| / pyins peak
    at_outage: tuple             # |δr| at the outage time: (pyins, book, earth) [m]


def flights(p: Parameters) -> dict:
    """The flights checked: straight, the largest turn at the largest speed, an S-turn,
    a speed change, and a turn flown from the middle of the outage.

    Parameters
    ----------
    p : Parameters
        The frozen parameter set (SI units): the largest heading change ``turn_angle`` (taken
        in magnitude, [rad]) at the largest ``bank`` [rad], ``delta_v`` (in magnitude, a
        speed-up [m/s]), the speed range ``speed`` and ``speed_min`` [m/s] and the ``outage``
        [s] are read.

    Returns
    -------
    dict
        ``{label: envelope.Flight}``: "straight" and "turn at the loss" (one right turn of
        |turn_angle| at ``bank`` from the loss of GNSS) at ``speed``; "turn from
        mid-outage" (the same turn started at outage/2 [s after the loss], rounded to 1 ms)
        at ``speed``; "S-turn" (that turn, then the same turn back) and "speed change" (+|dV|)
        at ``speed_min``.
    """
    top = abs(p.turn_angle)
    turn = E.Manoeuvre("turn", angle=top, bank=p.bank)
    back = E.Manoeuvre("turn", angle=-top, bank=p.bank)
    speed = E.Manoeuvre("speed", dv=abs(p.delta_v))
    return {"straight": E.Flight((), p.speed),
            "turn at the loss": E.Flight((turn,), p.speed),
            "turn from mid-outage": E.Flight((turn,), p.speed, round(p.outage / 2, 3)),
            "S-turn": E.Flight((turn, back), p.speed_min),
            "speed change": E.Flight((speed,), p.speed_min)}


def check(p: Parameters) -> list:
    """Every flight of :func:`flights`, every initial error: a :class:`Check`.

    Each flight is flown by pyins' strapdown integrator with an ideal IMU, the vertical
    channel held, started with the true attitude (not levelled), once per initial error (a heading error of
    :data:`HEADING`, 0.1°, computed minus true, positive to the right; a velocity error of
    :data:`VELOCITY`, 0.1 m/s, along N1 or E1: the flights start heading north), taken
    against the error-free run, at the IMU interval :data:`DT` (0.2 s), over the window of
    the book's response (the outage and the Schuler peak after the last manoeuvre). The
    per-unit responses of :func:`derivations.specification.initial_errors.response`
    (the book's model, and with the Earth and transport rates) are scaled to the same error
    and interpolated onto the run's times. Cached on disk by the values (not the file name);
    pyins' warnings are silenced.

    Parameters
    ----------
    p : Parameters
        The frozen parameter set (SI units): the envelope (:func:`flights`), the flight's
        altitude [m] and latitude [rad], gravity and Earth radius, and the ``outage`` [s].

    Returns
    -------
    list
        Of :class:`Check`, flight by flight in :func:`flights` order, each with the three
        errors "heading", "velocity N1", "velocity E1": ``magnitude`` injected [rad | m/s];
        ``pyins_peak``, ``book_peak``, ``earth_peak``, the largest horizontal |δr| of the
        strapdown run, the book's model and the Earth-rate model over the window [m];
        ``book_error`` and ``earth_error``, the largest |model − pyins| (horizontal vector
        difference) over the window divided by ``pyins_peak`` [1]; ``at_outage``, |δr| at
        the outage time (pyins, book, earth) [m].
    """
    import dataclasses
    return _check_disk(dataclasses.replace(p, source=""))


@disk_cache
def _check_disk(p):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return _check(p)


def _check(p):
    from ..simulation import strapdown as sd
    from ..simulation import trajectories as tr
    out = []
    g = tr.gravity(p.latitude, p.altitude)
    for name, f in flights(p).items():
        book = IE.response(f, p)
        earth = IE.response(f, p, earth=True)
        t_end = float(book.time[-1])
        segs = E.segments(f, p, g)
        d = sum(s.duration for s in segs)
        segs = segs + [tr.straight(t_end - d)]
        traj = tr.concatenate(segs, f.speed, p.altitude, p.latitude, DT)
        cases = (("heading", HEADING, dict(initial_heading_error=HEADING), ("initial.heading", 0)),
                 ("velocity N1", VELOCITY, dict(initial_velocity_error=(VELOCITY, 0.0)),
                  ("initial.velocity", 0)),
                 ("velocity E1", VELOCITY, dict(initial_velocity_error=(0.0, VELOCITY)),
                  ("initial.velocity", 1)))
        for label, mag, kw, (row, axis) in cases:
            run = sd.simulate_errors(traj, [], level_at_start=False, **kw)
            tt = run.index.values
            xy = run[["north", "east"]].values
            lin = {}
            for key, r in (("book", book), ("earth", earth)):
                lin[key] = np.stack([np.interp(tt, r.time, r.rows[row][axis, :, c]) for c in range(2)],
                                    axis=1) * mag
            peak = float(np.max(np.hypot(*xy.T)))
            k_out = int(np.searchsorted(tt, p.outage - 1e-9))
            out.append(Check(name, label, mag, peak,
                             float(np.max(np.hypot(*lin["book"].T))),
                             float(np.max(np.hypot(*lin["earth"].T))),
                             float(np.max(np.hypot(*(lin["book"] - xy).T)) / peak),
                             float(np.max(np.hypot(*(lin["earth"] - xy).T)) / peak),
                             (float(np.hypot(*xy[k_out])), float(np.hypot(*lin["book"][k_out])),
                              float(np.hypot(*lin["earth"][k_out])))))
    return out
