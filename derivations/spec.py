"""The specification: Tables 1 and 2 evaluated at a parameter set.

Evaluation uses the generated module (:mod:`derivations.generated_bounds`),
never the SymPy expressions, so the book, the command line and the tests read
the same numbers. Display units are the ones engineers use: °/h, ppm and %,
arcsec, m/s² and µg.
"""
from __future__ import annotations

from dataclasses import dataclass

from . import generated_bounds as G
from .params import Q_, Parameters

ROW_KEYS = ("gyro.drift", "gyro.scale_factor", "gyro.misalignment",
            "accel.bias", "accel.scale_factor", "accel.misalignment")

SI_UNIT = {"gyro.drift": "rad/s", "gyro.scale_factor": "1", "gyro.misalignment": "rad",
           "accel.bias": "m/s^2", "accel.scale_factor": "1", "accel.misalignment": "rad"}

LABEL = {
    "gyro.drift": ("gyro", "drift Δω"),
    "gyro.scale_factor": ("gyro", "scale factor δkω"),
    "gyro.misalignment": ("gyro", "misalignment ϖ"),
    "accel.bias": ("accel", "bias Δa"),
    "accel.scale_factor": ("accel", "scale factor δka"),
    "accel.misalignment": ("accel", "misalignment α"),
}

MANOEUVRE = {
    "gyro.drift": "straight level flight on the initial heading (bound at the outage time)",
    "gyro.scale_factor": "straight flight after a coordinated 180° heading turn at bank γ",
    "gyro.misalignment": "straight flight after a coordinated 180° heading turn at bank γ",
    "accel.bias": "straight flight after a 180° heading turn",
    "accel.scale_factor": ("straight flight after a longitudinal speed change dV or a 180° "
                           "heading turn at speed V, whichever changes the velocity more"),
    "accel.misalignment": "straight flight after a 180° heading turn",
}


def _args(p: Parameters):
    return dict(delta_r=p.delta_r, t_out=p.outage, gamma=p.bank, dV=abs(p.delta_v),
                V=p.speed, R=p.radius, g=p.gravity)


def bound(key: str, p: Parameters, horizon: str | None = None) -> float:
    """The book's derived bound for a row, SI."""
    h = horizon or p.horizon
    return float(G.FUNCTIONS[f"{key.replace('.', '_')}_{h}"](**_args(p)))


def paper_bound(key: str, p: Parameters) -> float:
    """The paper's printed formula for a row at these parameters, SI."""
    return float(G.FUNCTIONS[f"{key.replace('.', '_')}_paper"](**_args(p)))


def display(key: str, value: float) -> str:
    """Format an SI bound in the units engineers use."""
    if key == "gyro.drift":
        return f"{Q_(value, 'rad/s').to('deg/hour').magnitude:.3g} °/h"
    if key == "gyro.scale_factor":
        return f"{value * 1e6:.3g} ppm ({value * 100:.3g} %)"
    if key in ("gyro.misalignment", "accel.misalignment"):
        return f"{Q_(value, 'rad').to('arcsec').magnitude:.3g}″"
    if key == "accel.bias":
        return f"{value:.3g} m/s² ({Q_(value, 'm/s^2').to('ug0').magnitude:.3g} µg)"
    if key == "accel.scale_factor":
        return f"{value * 100:.3g} %"
    raise KeyError(key)


def in_unit(key: str, value: float) -> tuple[float, str]:
    """An SI bound converted to the row's display unit: (number, unit label)."""
    if key == "gyro.drift":
        return Q_(value, "rad/s").to("deg/hour").magnitude, "°/h"
    if key == "gyro.scale_factor":
        return value * 1e6, "ppm"
    if key in ("gyro.misalignment", "accel.misalignment"):
        return Q_(value, "rad").to("arcsec").magnitude, "″"
    if key == "accel.bias":
        return Q_(value, "m/s^2").to("ug0").magnitude, "µg"
    if key == "accel.scale_factor":
        return value * 100, "%"
    raise KeyError(key)


@dataclass
class Entry:
    key: str
    sensor: str
    error: str
    manoeuvre: str
    si_unit: str
    paper: float
    spec: float
    worst: float
    outage: float

    @property
    def ratio(self) -> float:
        """spec / paper."""
        return self.spec / self.paper


def table(p: Parameters) -> list[Entry]:
    """All six rows at parameters ``p`` (``spec`` at ``p.horizon``)."""
    out = []
    for key in ROW_KEYS:
        sensor, error = LABEL[key]
        out.append(Entry(key, sensor, error, MANOEUVRE[key], SI_UNIT[key], paper_bound(key, p),
                         bound(key, p), bound(key, p, "worst"), bound(key, p, "outage")))
    return out


def as_json(p: Parameters, extra: dict | None = None) -> dict:
    """The stable JSON interface of ``python -m derivations table``.

    ``extra`` adds per-row fields, e.g. ``"simulated_peak_ratio"``
    (:func:`derivations.verification.json_extra`) and ``"allocated"``, the
    recommended bound of the error-budget allocation, SI
    (:func:`derivations.budget.json_extra`).
    """
    bounds = {}
    for e in table(p):
        bounds[e.key] = {"si_unit": e.si_unit, "paper": e.paper, "spec": e.spec,
                         "display": display(e.key, e.spec)}
        if extra and e.key in extra:
            bounds[e.key].update(extra[e.key])
    return {
        "parameters": {"delta_r_m": p.delta_r, "outage_s": p.outage, "bank_rad": p.bank,
                       "delta_v_m_s": p.delta_v, "speed_m_s": p.speed,
                       "earth_radius_m": p.radius,
                       "gravity_m_s2": p.gravity, "horizon": p.horizon},
        "bounds": bounds,
    }
