"""The specification: one signable number per row, at a parameter set.

Per row, each number with its role:

* ``spec`` — the **single-error bound**: the largest error magnitude that keeps
  |δr| ≤ δr on every flight of the declared envelope when that error alone
  takes the whole budget (:mod:`derivations.specification.envelope`, with the
  stated model margin); context for the requirement, never its shall-value;
* ``single`` — the closed-form bound of the one characteristic manoeuvre
  flown alone (Tables 1-2 as derived, :mod:`derivations.generated.table_bounds`),
  and ``paper`` — the paper's printed formula at these parameters.

The shall-value, the **allocated** limit that holds with every error of the
unit present at once, is the joint budget's
(:mod:`derivations.specification.budget`).

Display units are the ones engineers use: °/h, ppm (both scale factors), arcsec, m/s² and µg.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from ..generated import table_bounds as G
from .params import Q_, Parameters

ROW_KEYS = ("gyro.drift", "gyro.scale_factor", "gyro.misalignment",
            "accel.bias", "accel.scale_factor", "accel.misalignment")

#: the errors left at the loss of GNSS by the aided solution: rows of the joint budget
#: (:mod:`derivations.specification.initial_errors`), requirements on the aided solution
INITIAL_KEYS = ("initial.heading", "initial.velocity")
#: every deterministic row of the unit's joint budget
BUDGET_KEYS = ROW_KEYS + INITIAL_KEYS

SI_UNIT = {"initial.heading": "rad", "initial.velocity": "m/s", "gyro.drift": "rad/s", "gyro.scale_factor": "1", "gyro.misalignment": "rad",
           "accel.bias": "m/s^2", "accel.scale_factor": "1", "accel.misalignment": "rad"}

LABEL = {
    "gyro.drift": ("gyro", "drift Δω"),
    "gyro.scale_factor": ("gyro", "scale factor δkω"),
    "gyro.misalignment": ("gyro", "misalignment ϖ"),
    "accel.bias": ("accel", "bias Δa"),
    "accel.scale_factor": ("accel", "scale factor δka"),
    "accel.misalignment": ("accel", "misalignment a_max"),
    "initial.heading": ("initial", "heading error δψ₀"),
    "initial.velocity": ("initial", "horizontal velocity error δv₀"),
}

#: the characteristic manoeuvre of each row of the paper (single-manoeuvre bounds)
MANOEUVRE = {
    "gyro.drift": "straight level flight on the initial heading (bound at the outage time)",
    "gyro.scale_factor": "straight flight after a coordinated 180° heading turn at bank γ",
    "gyro.misalignment": "straight flight after a coordinated 180° heading turn at bank γ",
    "accel.bias": "straight flight after a 180° heading turn",
    "accel.scale_factor": ("straight flight after a longitudinal speed change dV or a 180° "
                           "heading turn at speed V, whichever changes the velocity more"),
    "accel.misalignment": "straight flight after a 180° heading turn",
}


#: the envelope's horizons (see :mod:`derivations.specification.envelope`)
HORIZONS = ("worst", "outage")


def _args(p: Parameters):
    return dict(delta_r=p.delta_r, t_out=p.outage, gamma=p.bank, dV=abs(p.delta_v),
                V=p.speed, R=p.radius, g=p.gravity)


def bound(key: str, p: Parameters, horizon: str | None = None) -> float:
    """The single-error bound of a row over the envelope, SI (inf: not excited).

    The largest error that keeps |δr| ≤ (1 − margin)·δr on every flight of the
    declared envelope with that error alone: :func:`derivations.specification.envelope.bound`
    for the six sensor rows, :func:`derivations.specification.initial_errors.bound`
    for the two initial-error rows (cached; a cold call runs the envelope search).

    Parameters
    ----------
    key : str
        A row of :data:`BUDGET_KEYS`: one of :data:`ROW_KEYS` or :data:`INITIAL_KEYS`.
    p : Parameters
        The parameter set: the envelope, the Earth, ``delta_r`` [m], ``margin`` (a
        fraction).
    horizon : str, optional
        ``"worst"`` (the Schuler peak after the manoeuvres) or ``"outage"`` (within the
        outage); None (default): ``p.horizon``.

    Returns
    -------
    float
        The bound in the row's SI unit (:data:`SI_UNIT`): gyro drift [rad/s], scale
        factors [1], misalignments [rad], accelerometer bias [m/s²], initial heading
        error [rad], initial horizontal velocity error [m/s]; inf when no flight of the
        envelope excites the row.

    Raises
    ------
    KeyError
        ``key`` is not a row of :data:`BUDGET_KEYS`, or ``horizon`` not one of
        :data:`HORIZONS`.
    """
    if key in INITIAL_KEYS:
        from . import initial_errors
        return initial_errors.bound(key, p, horizon or p.horizon)
    from . import envelope
    return envelope.bound(key, p, horizon or p.horizon)


def single_bound(key: str, p: Parameters, horizon: str | None = None) -> float:
    """The closed-form bound of the row's one characteristic manoeuvre, SI.

    Tables 1-2 as derived (a 180° turn at the bank γ, the speed change dV or
    the turn at the speed V, whichever changes the velocity more), from the
    generated module (:mod:`derivations.generated.table_bounds`): the whole δr,
    no model margin.

    Parameters
    ----------
    key : str
        A sensor row, one of :data:`ROW_KEYS`.
    p : Parameters
        The parameter set: ``delta_r`` [m], ``outage`` [s], ``bank`` γ [rad], ``delta_v``
        (its magnitude dV) [m/s], ``speed`` V [m/s], ``radius`` R [m], ``gravity`` g [m/s²].
    horizon : str, optional
        ``"worst"`` or ``"outage"``; None (default): ``p.horizon``.

    Returns
    -------
    float
        The bound in the row's SI unit: gyro drift [rad/s], scale factors [1],
        misalignments [rad], accelerometer bias [m/s²].

    Raises
    ------
    KeyError
        ``key`` is not one of :data:`ROW_KEYS`, or ``horizon`` not one of :data:`HORIZONS`.
    """
    h = horizon or p.horizon
    return float(G.FUNCTIONS[f"{key.replace('.', '_')}_{h}"](**_args(p)))


def paper_bound(key: str, p: Parameters) -> float:
    """The paper's printed formula for a row at these parameters, SI.

    Parameters
    ----------
    key : str
        A sensor row, one of :data:`ROW_KEYS`.
    p : Parameters
        The parameter set (as :func:`single_bound` reads it).

    Returns
    -------
    float
        The paper's bound in the row's SI unit: gyro drift [rad/s], scale factors [1],
        misalignments [rad], accelerometer bias [m/s²].

    Raises
    ------
    KeyError
        ``key`` is not one of :data:`ROW_KEYS`.
    """
    return float(G.FUNCTIONS[f"{key.replace('.', '_')}_paper"](**_args(p)))


NOT_LIMITED = "not limited by the envelope"


def sig3(x: float) -> str:
    """Three significant figures, never in e-notation (1580, 0.000978).

    Parameters
    ----------
    x : float
        The number, in any unit.

    Returns
    -------
    str
        ``x`` rounded to three significant figures in positional notation (trailing
        zeros and a trailing point trimmed); ``"0"`` for zero.
    """
    import numpy as np
    if x == 0:
        return "0"
    return np.format_float_positional(float(x), precision=3, unique=False, fractional=False,
                                      trim="-")


def display(key: str, value: float) -> str:
    """Format an SI bound in the units engineers use.

    Parameters
    ----------
    key : str
        A row of :data:`BUDGET_KEYS`.
    value : float
        The bound in the row's SI unit (:data:`SI_UNIT`); inf: not limited.

    Returns
    -------
    str
        Three significant figures (:func:`sig3`) with the unit: gyro drift [°/h];
        scale factors [ppm] with [%] in brackets; misalignments [″] (arcsec);
        accelerometer bias [m/s²] with [µg] in brackets (g0 = 9.80665 m/s²);
        initial heading [°]; initial velocity [m/s]. :data:`NOT_LIMITED` for an
        infinite value.

    Raises
    ------
    KeyError
        ``key`` is not a row of :data:`BUDGET_KEYS` (and ``value`` is finite).
    """
    import math
    if not math.isfinite(value):
        return NOT_LIMITED
    if key == "gyro.drift":
        return f"{sig3(Q_(value, 'rad/s').to('deg/hour').magnitude)} °/h"
    if key == "gyro.scale_factor":
        return f"{sig3(value * 1e6)} ppm ({sig3(value * 100)} %)"
    if key in ("gyro.misalignment", "accel.misalignment"):
        return f"{sig3(Q_(value, 'rad').to('arcsec').magnitude)}″"
    if key == "accel.bias":
        return f"{sig3(value)} m/s² ({sig3(Q_(value, 'm/s^2').to('ug0').magnitude)} µg)"
    if key == "accel.scale_factor":
        return f"{sig3(value * 1e6)} ppm ({sig3(value * 100)} %)"
    if key == "initial.heading":
        return f"{sig3(math.degrees(value))}°"
    if key == "initial.velocity":
        return f"{sig3(value)} m/s"
    raise KeyError(key)


def in_unit(key: str, value: float) -> tuple[float, str]:
    """An SI bound converted to the row's display unit: (number, unit label).

    Parameters
    ----------
    key : str
        A row of :data:`BUDGET_KEYS`.
    value : float
        The bound in the row's SI unit (:data:`SI_UNIT`).

    Returns
    -------
    tuple of (float, str)
        The number in the display unit and the unit's label: gyro drift ``"°/h"``,
        both scale factors ``"ppm"``, misalignments ``"″"`` (arcsec), accelerometer
        bias ``"µg"`` (g0 = 9.80665 m/s²), initial heading ``"°"``, initial velocity
        ``"m/s"``.

    Raises
    ------
    KeyError
        ``key`` is not a row of :data:`BUDGET_KEYS`.
    """
    if key == "gyro.drift":
        return Q_(value, "rad/s").to("deg/hour").magnitude, "°/h"
    if key == "gyro.scale_factor":
        return value * 1e6, "ppm"
    if key in ("gyro.misalignment", "accel.misalignment"):
        return Q_(value, "rad").to("arcsec").magnitude, "″"
    if key == "accel.bias":
        return Q_(value, "m/s^2").to("ug0").magnitude, "µg"
    if key == "accel.scale_factor":
        # the unit of the gyro scale factor: one unit for one kind of figure
        return value * 1e6, "ppm"
    if key == "initial.heading":
        return math.degrees(value), "°"
    if key == "initial.velocity":
        return value, "m/s"
    raise KeyError(key)


@dataclass
class Entry:
    key: str
    sensor: str
    error: str
    manoeuvre: str              # the governing flight of the envelope
    si_unit: str
    paper: float
    spec: float                 # published envelope bound at p.horizon
    worst: float                # envelope bound, horizon "worst"
    outage: float               # envelope bound, horizon "outage"
    single: float               # closed-form single-manoeuvre bound at p.horizon
    linear: float               # the linear model's bound (no margin)
    governing: object = None    # envelope.Flight

    @property
    def ratio(self) -> float:
        """spec / paper (inf where the envelope sets no limit)."""
        return self.spec / self.paper


def table(p: Parameters) -> list[Entry]:
    """All six rows at parameters ``p`` (``spec`` at ``p.horizon``).

    Runs the envelope search (:func:`derivations.specification.envelope.envelope_bounds`,
    cached in the process and on disk).

    Parameters
    ----------
    p : Parameters
        The parameter set: the envelope, the Earth, ``delta_r`` [m], ``margin``,
        ``horizon``.

    Returns
    -------
    list of Entry
        One :class:`Entry` per row of :data:`ROW_KEYS`, in that order: ``key``,
        ``sensor``, ``error`` (labels); ``manoeuvre`` (the governing flight in words,
        ``"none"`` if no flight excites the row); ``si_unit``; ``paper``
        (:func:`paper_bound`); ``spec`` (the envelope bound at ``p.horizon``, with the
        margin); ``worst`` and ``outage`` (the envelope bound at each horizon); ``single``
        (:func:`single_bound` at ``p.horizon``); ``linear`` (the envelope bound without
        margin); ``governing`` (the :class:`~derivations.specification.envelope.Flight`
        or None). Bounds in the row's SI unit: gyro drift [rad/s], scale factors [1],
        misalignments [rad], accelerometer bias [m/s²]; inf where no flight excites the row.
    """
    from . import envelope
    eb = envelope.envelope_bounds(p)
    out = []
    for key in ROW_KEYS:
        sensor, error = LABEL[key]
        rb = eb[(key, p.horizon)]
        flight = rb.governing.describe() if rb.governing is not None else "none"
        out.append(Entry(key, sensor, error, flight, SI_UNIT[key], paper_bound(key, p),
                         rb.bound, eb[(key, "worst")].bound, eb[(key, "outage")].bound,
                         single_bound(key, p), rb.linear_bound, rb.governing))
    return out


def _finite(x):
    import math
    return x if math.isfinite(x) else None


def as_json(p: Parameters, extra: dict | None = None) -> dict:
    """The stable JSON interface of ``python -m derivations table``.

    Per row: ``spec`` (the single-error envelope bound), ``paper``, ``single``
    (the closed-form single-manoeuvre bound), ``linear`` (the envelope bound
    without margin), ``governing_flight`` and the display string; SI. A row no
    envelope flight excites has ``spec`` null (and ``single``, ``linear`` where
    infinite). ``extra`` adds per-row fields: the joint budget's ``allocated``
    (:func:`derivations.specification.budget.json_extra`) and the verification's
    ``simulated_peak_ratio`` (:func:`derivations.verification.checks.json_extra`).

    Parameters
    ----------
    p : Parameters
        The parameter set.
    extra : dict, optional
        ``{row key: {field: value}}`` merged into each row's entry (rows not in
        :data:`ROW_KEYS` are ignored); None: nothing added.

    Returns
    -------
    dict
        ``parameters``: ``delta_r_m`` [m], ``outage_s`` [s], ``bank_rad`` [rad],
        ``turn_angle_rad`` [rad] (signed: > 0 right), ``turns``, ``reversals``,
        ``speed_changes``, ``delta_v_m_s`` [m/s] (signed), ``delta_v_sign``, ``speed_m_s``
        and ``speed_min_m_s`` [m/s], ``earth_radius_m`` [m], ``gravity_m_s2`` [m/s²],
        ``horizon``, ``margin`` (a fraction), ``allocation_method``; ``bounds``:
        ``{row key: {si_unit, paper, spec, display, single, linear, governing_flight,
        ...extra}}``, bounds in the row's SI unit (gyro drift [rad/s], scale factors [1],
        misalignments [rad], accelerometer bias [m/s²]).
    """
    bounds = {}
    for e in table(p):
        bounds[e.key] = {"si_unit": e.si_unit, "paper": e.paper, "spec": _finite(e.spec),
                         "display": display(e.key, e.spec),
                         "single": _finite(e.single), "linear": _finite(e.linear),
                         "governing_flight": e.manoeuvre}
        if extra and e.key in extra:
            bounds[e.key].update(extra[e.key])
    return {
        "parameters": {"delta_r_m": p.delta_r, "outage_s": p.outage, "bank_rad": p.bank,
                       "turn_angle_rad": p.turn_angle, "turns": p.turns,
                       "reversals": p.reversals, "speed_changes": p.speed_changes,
                       "delta_v_m_s": p.delta_v, "delta_v_sign": p.delta_v_sign,
                       "speed_m_s": p.speed, "speed_min_m_s": p.speed_min,
                       "earth_radius_m": p.radius, "gravity_m_s2": p.gravity,
                       "horizon": p.horizon, "margin": p.margin,
                       "allocation_method": p.allocation_method},
        "bounds": bounds,
    }


def _num(key: str, value: float, digits: int = 3) -> str:
    """A bound in the row's display unit, number only ("not limited" if infinite)."""
    import math
    if not math.isfinite(value):
        return NOT_LIMITED
    v, _ = in_unit(key, value)
    return sig3(v) if digits == 3 else f"{v:.{digits}g}"


def envelope_table(p: Parameters):
    """The declared envelope in words and units (a pandas DataFrame).

    Parameters
    ----------
    p : Parameters
        The parameter set (its envelope fields, ``horizon`` and ``margin``).

    Returns
    -------
    pandas.DataFrame
        Indexed by ``envelope`` (the field in words), one column ``value`` (text in
        display units: δr [m], outage [min], bank and heading change [°], speeds [m/s],
        roll rate [°/s], longitudinal acceleration [m/s²], margin [%]).
    """
    import math

    import pandas as pd
    sign = {"both": "either sign", "increase": "increase only", "decrease": "decrease only"}
    rows = [
        ("allowed horizontal error δr", f"{p.delta_r:.0f} m"),
        ("GNSS outage t_out", f"{p.outage / 60:.3g} min"),
        ("reading of the manoeuvre rows", {"worst": "the Schuler peak after the manoeuvres",
                                           "outage": "within the outage"}[p.horizon]),
        ("largest bank of a turn", f"{math.degrees(p.bank):.3g}°"),
        ("largest heading change of one turn", f"{math.degrees(abs(p.turn_angle)):.3g}°, either direction"),
        ("turns in one outage", f"up to {p.turns}" + (", reversals allowed" if p.reversals and p.turns > 1
                                                    else ", no reversal" if p.turns > 1 else "")),
        ("speed changes in one outage", f"up to {p.speed_changes}, dV of {abs(p.delta_v):.0f} m/s, "
                                        f"{sign[p.delta_v_sign]}" if p.speed_changes else "none"),
        ("airspeed range", f"{p.speed_min:.0f} m/s to {p.speed:.0f} m/s"),
        ("order and timing of the manoeuvres", "free: any order, starting anywhere in the outage"),
        ("roll rate, longitudinal acceleration", f"{math.degrees(p.roll_rate):.3g}°/s, {p.acceleration:.3g} m/s²"),
        ("model margin", f"{100 * p.margin:.3g} %"),
    ]
    return pd.DataFrame(rows, columns=["envelope", "value"]).set_index("envelope")


@dataclass
class SingleEntry:
    """One row of the closed-form, one-manoeuvre table (no envelope search)."""

    key: str
    sensor: str
    error: str
    paper: float
    worst: float
    outage: float
    spec: float                 # at p.horizon

    @property
    def ratio(self) -> float:
        return self.spec / self.paper


def single_table(p: Parameters) -> list[SingleEntry]:
    """Tables 1-2 as derived, for the one characteristic manoeuvre of each row.

    The closed forms of the generated module (what the in-browser calculator
    computes), fast enough for a sweep; no envelope search, no model margin.

    Parameters
    ----------
    p : Parameters
        The parameter set (as :func:`single_bound` reads it, and ``horizon``).

    Returns
    -------
    list of SingleEntry
        One :class:`SingleEntry` per row of :data:`ROW_KEYS`, in that order: ``key``,
        ``sensor``, ``error``; ``paper`` (:func:`paper_bound`), ``worst`` and ``outage``
        (:func:`single_bound` at each horizon), ``spec`` (at ``p.horizon``). Bounds in
        the row's SI unit: gyro drift [rad/s], scale factors [1], misalignments [rad],
        accelerometer bias [m/s²].
    """
    out = []
    for key in ROW_KEYS:
        sensor, error = LABEL[key]
        out.append(SingleEntry(key, sensor, error, paper_bound(key, p), single_bound(key, p, "worst"),
                               single_bound(key, p, "outage"), single_bound(key, p)))
    return out
