"""A corpus of recorded flights flown: the sample flights of ``traffic``'s wheel.

:func:`fly_samples` flies every named sample (read with
:mod:`derivations.flights.tracks`, no ``traffic`` import) and keeps, per
flight, what the chapter shows: every window's loss time and position, its
verdict against the envelope and its reasons, the error of the unit along it;
a sample the reader refuses is kept with its reason (never skipped silently).
Cached on disk (:mod:`derivations.common.cache`) by the names, the parameter
values, the step and the unit.

:func:`smallest_cover` is the smallest change of the envelope's fields that
would hold a window: each limit it passes, moved to the window's value.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ..common.cache import disk_cache
from ..specification.params import Parameters
from . import error as ER
from . import fly as FL
from . import tracks as TRK
from . import windows as WI


@dataclass(frozen=True)
class FlightSummary:
    """What the chapter shows of one sample flight flown: per window (arrays in window
    order) its loss [s], position [deg], verdict, error over δr and reasons."""

    name: str
    kind: str
    hours: float                 # the track's duration [h]
    flown_hours: float           # the segments' (without gaps and flagged stretches) [h]
    flags: tuple                 # (reason, count)
    start_s: np.ndarray
    latitude: np.ndarray
    longitude: np.ndarray
    inside: np.ndarray
    peak_ratio: np.ndarray
    reasons: tuple               # per window: tuple of reason texts
    worst: object                # windows.Window of the largest error
    track: tuple                 # (latitude, longitude) of the grid, for the map


def _summary(f: FL.Flown, kind: str) -> FlightSummary:
    ws = f.windows
    arr = lambda attr: np.array([getattr(w, attr) for w in ws])   # noqa: E731
    lat = np.concatenate([s.latitude for s in f.motion.segments])
    lon = np.concatenate([s.longitude for s in f.motion.segments])
    return FlightSummary(f.track.name, kind, float(f.track.t[-1]) / 3600,
                         sum(s.duration for s in f.motion.segments) / 3600,
                         tuple(sorted(f.motion.flagged_reasons.items())),
                         arr("start_s"), arr("latitude"), arr("longitude"), arr("inside"),
                         arr("peak_ratio"), tuple(tuple(w.reasons) for w in ws), f.worst,
                         (lat[::15], lon[::15]))


def fly_samples(names, p: Parameters, step: float, unit: ER.Unit) -> tuple[list, list]:
    """``(summaries, refused)`` of the sample flights ``names`` (cached on disk).

    Parameters
    ----------
    names : iterable of str
        Sample flights of ``traffic``'s wheel, by name
        (:func:`derivations.flights.tracks.samples`).
    p : Parameters
        The parameter set (its ``source`` file name is not part of the cache key).
    step : float
        The time between two losses of GNSS [s].
    unit : Unit
        The figures flown (:func:`derivations.flights.error.allocated_unit` or
        :func:`~derivations.flights.error.product_unit`).

    Returns
    -------
    tuple of (list of FlightSummary, list of Refused)
        The flights flown, in the order of ``names``: ``hours`` the track's duration
        [h], ``flown_hours`` its segments' [h], ``flags`` ((reason, count), ...),
        per window ``start_s`` [s] since the first sample, ``latitude`` and
        ``longitude`` [deg] at the loss, ``inside`` (bool), ``peak_ratio`` [1],
        ``reasons``; ``worst`` the worst window; ``track`` every 15th grid point's
        (latitude, longitude) [deg]. And the samples refused, each with its reason
        (not installed, or a :class:`~derivations.flights.tracks.TrackError`
        without the file's path).
    """
    return _fly_disk(tuple(names), replace(p, source=""), float(step), unit)


@disk_cache
def _fly_disk(names: tuple, p: Parameters, step: float, unit: ER.Unit):
    from ..common import progress
    found = TRK.samples()
    out, refused = [], []
    for name in names:
        if name not in found:
            refused.append(TRK.Refused(name, "", "not among the installed sample flights"))
            continue
        kind, path = found[name]
        progress.show(f"flying the sample flight {name}")
        try:
            out.append(_summary(FL.fly(path, p, step=step, kind=kind, unit=unit), kind))
        except TRK.TrackError as exc:
            refused.append(TRK.Refused(name, kind, str(exc).split(": ", 1)[-1]))
    return out, refused


#: the envelope's field each reason of :mod:`derivations.flights.windows` moves
FIELDS = {"speed": ("flight.speed_min", "flight.speed"), "bank": ("manoeuvres.bank",),
          "turns": ("manoeuvres.turns",), "heading change": ("manoeuvres.turn_angle",),
          "reversal": ("manoeuvres.reversals",),
          "speed change": ("manoeuvres.delta_v", "manoeuvres.speed_changes"),
          "climb": (), "loss in a turn": ("aided.bank",)}


def smallest_cover(w: WI.Window, p: Parameters) -> list:
    """``[(field, now, needed)]``: each envelope field the window passes, and the value that
    would hold it (climbs: out of the model's scope, its field is none).

    Parameters
    ----------
    w : Window
        A judged window (:func:`derivations.flights.windows.judge`: its reasons and
        facts).
    p : Parameters
        The envelope the window was judged against.

    Returns
    -------
    list of tuple of (str, str, str)
        Per passed limit: the parameter file's field (e.g. ``"manoeuvres.bank"``),
        its value now and the value that would hold the window, as text with their
        unit ([m/s], [deg] as ``°``, counts, ``true``/``false``, a sign); the speed
        limits rounded outwards to whole m/s, the angles up to whole degrees.
    """
    out = []
    kinds = {WI.reason_kind(r) for r in w.reasons}
    if "speed" in kinds:
        if w.speed[0] < p.speed_min:
            out.append(("flight.speed_min", f"{p.speed_min:.0f} m/s", f"{math.floor(w.speed[0]):.0f} m/s"))
        if w.speed[1] > p.speed:
            out.append(("flight.speed", f"{p.speed:.0f} m/s", f"{math.ceil(w.speed[1]):.0f} m/s"))
    if "bank" in kinds:
        out.append(("manoeuvres.bank", f"{math.degrees(p.bank):.0f}°", f"{math.ceil(w.bank_deg):.0f}°"))
    if "turns" in kinds:
        out.append(("manoeuvres.turns", str(p.turns), str(len(w.turns))))
    if "heading change" in kinds:
        top = max(abs(t.angle_deg) for t in w.turns)
        out.append(("manoeuvres.turn_angle", f"{math.degrees(abs(p.turn_angle)):.0f}°",
                    f"{math.ceil(top):.0f}°"))
    if "reversal" in kinds:
        out.append(("manoeuvres.reversals", "false", "true"))
    if "speed change" in kinds:
        span = w.speed[1] - w.speed[0]
        if span > abs(p.delta_v):
            out.append(("manoeuvres.delta_v", f"{abs(p.delta_v):.0f} m/s", f"{math.ceil(span):.0f} m/s"))
        if w.speed_changes > p.speed_changes:
            out.append(("manoeuvres.speed_changes", str(p.speed_changes), str(w.speed_changes)))
        if any("allows" in r and r.startswith("speed change") for r in w.reasons):
            out.append(("manoeuvres.delta_v_sign", p.delta_v_sign, "both"))
    if "loss in a turn" in kinds:
        out.append(("aided.loss / aided.bank", "the aided turn's", "a loss at the window's bank"))
    if "climb" in kinds:
        out.append(("(none: level flight)", "level", "a climb: outside the model"))
    return out


def per_kind(summaries) -> dict:
    """``{kind: dict(flights, windows, inside_share, inside (ratios), outside (ratios))}``.

    Parameters
    ----------
    summaries : iterable of FlightSummary
        The flights flown (:func:`fly_samples`).

    Returns
    -------
    dict
        Per kind (the sample folder): ``flights`` (count), ``hours`` (the flown
        hours of the segments [h]), ``inside`` and ``outside`` (the windows' errors
        over δr [1], arrays), ``windows`` (count) and ``inside_share`` (the share of
        windows inside the envelope [0, 1]; 0 without windows).
    """
    out = {}
    for s in summaries:
        d = out.setdefault(s.kind, {"flights": 0, "hours": 0.0, "inside": [], "outside": []})
        d["flights"] += 1
        d["hours"] += s.flown_hours
        d["inside"].append(s.peak_ratio[s.inside])
        d["outside"].append(s.peak_ratio[~s.inside])
    for d in out.values():
        d["inside"] = np.concatenate(d["inside"])
        d["outside"] = np.concatenate(d["outside"])
        d["windows"] = len(d["inside"]) + len(d["outside"])
        d["inside_share"] = len(d["inside"]) / d["windows"] if d["windows"] else 0.0
    return out
