"""The strapdown lab: predict an error's position error, then reveal the simulation.

The lab page (``notebooks/lab_strapdown.ipynb``) asks a student to predict the
peak |δp| of one sensor error and its time from the closed form of the row
(:mod:`derivations.theory.bounds`) *before* the full strapdown simulation
(:mod:`derivations.simulation.strapdown`, pyins) is shown, and judges the
prediction within :data:`TOLERANCE`.

* :func:`reveal` is the notebook's step 3: without a prediction it shows
  nothing of the simulation (one line saying so); with one it runs the
  simulation and returns a :class:`Reveal` (the verdict, a table and a figure);
* :func:`widget` is the same task in the static page, with no kernel: the
  prediction is typed in the page, and only then the closed form (the row's
  generated JavaScript response, ``RESPONSES`` of ``engine/generated/bounds.js``,
  printed by :mod:`derivations.codegen` from the same SymPy expressions) and
  the simulated curve are drawn. The simulated curve is carried in the page per
  unit error (:func:`per_unit_curves`: each row's worst-case run at a reference
  magnitude, divided by it), which is exact while the error is linear in its
  magnitude; the page says so.

Every row flies its characteristic manoeuvre (the verification's
:func:`derivations.verification.checks.trajectory_row`), GNSS lost at the
start, with the worst combination of the axes' signs.
"""
from __future__ import annotations

import html
import json
import math
import warnings
from dataclasses import dataclass

import numpy as np
import pandas as pd
import sympy as sp

from ..common.cache import disk_cache
from ..simulation import strapdown as sd
from ..specification import predict as PR
from ..specification import spec
from ..specification.params import Parameters
from ..theory import bounds as B
from ..theory import symbols as S
from ..verification.checks import trajectory_row

__all__ = ["TOLERANCE", "Prediction", "Reveal", "closed_form", "simulate", "reveal", "widget",
           "per_unit_curves", "STATIC_PREFIX"]

#: a prediction is right when its peak is within this fraction of the simulated
#: peak and its time within this many seconds of the simulated peak's time
TOLERANCE = {"peak": 0.10, "time_s": 180.0}
#: time step of the lab's flights [s]
DT = 0.5
STATIC_PREFIX = "../_static/"


def _num(p: Parameters) -> dict:
    return {S.R: p.radius, S.g: p.gravity, S.gamma: p.bank, S.dV: abs(p.delta_v), S.V: p.speed,
            S.t_out: p.outage}


def _trajectory(key: str, p: Parameters, delta_psi: float = math.pi):
    flown = trajectory_row(key, p)
    return sd.row_trajectory(flown, speed=p.speed, bank=p.bank, delta_v=p.delta_v, outage=p.outage,
                             altitude=p.altitude, latitude=p.latitude, roll_rate=p.roll_rate, dt=DT,
                             delta_psi=delta_psi)


def _manoeuvre_middle(traj) -> float:
    if "manoeuvre_start" in traj.events:
        return 0.5 * (traj.events["manoeuvre_start"] + traj.events["manoeuvre_end"])
    return 0.0


@dataclass(frozen=True)
class ClosedForm:
    time: np.ndarray          # s, from the loss of GNSS
    curve: np.ndarray         # |δp| [m]
    t_manoeuvre: float        # s: the middle of the manoeuvre, where the closed form starts
    window: tuple             # (t0, t1) s: where the peak is read
    peak: float               # m
    peak_time: float          # s, after the manoeuvre's middle


def closed_form(key: str, b_si: float, p: Parameters) -> ClosedForm:
    """The row's closed form |δp|(t) at ``b_si`` on its flight, started at the
    middle of the manoeuvre (the forcing builds up while it lasts; to first
    order it acts at its middle)."""
    row = B.rows()[key]
    f = sp.lambdify(S.t, row.response.subs(_num(p)).subs(S.bound, b_si), "numpy")
    traj = _trajectory(key, p)
    t = traj.time
    t_m = _manoeuvre_middle(traj)
    window = sd.window_for(traj, sd.ROWS[sd_row(key)][3], p.outage)
    curve = np.abs(np.broadcast_to(f(np.clip(t - t_m, 0.0, None)), t.shape))
    m = (t >= window[0]) & (t <= window[1])
    k = int(np.argmax(curve[m]))
    return ClosedForm(t, curve, t_m, window, float(curve[m][k]), float(t[m][k] - t_m))


def sd_row(key: str) -> int:
    from ..verification.checks import STRAPDOWN_ROW
    return STRAPDOWN_ROW[key]


@dataclass(frozen=True)
class Simulated:
    time: np.ndarray
    curve: np.ndarray          # |δp| of the all-axes run [m]
    window: tuple
    peak: float
    peak_time: float           # s, after the manoeuvre's middle
    linearity: float           # all-at-once run against the superposition, fraction of the peak


def simulate(key: str, b_si: float, p: Parameters, delta_psi: float = math.pi) -> Simulated:
    """The strapdown simulation of the row at ``b_si`` (every axis, worst signs).

    ``delta_psi`` [rad, in (0, 2π]]: the heading change of the row's turn (the
    lab's flight turns by 180°; a problem may fly another); a row flown on a
    speed change or in straight flight ignores it."""
    if not 0.0 < delta_psi <= 2 * math.pi:
        raise ValueError(f"delta_psi: {delta_psi!r} rad is outside (0, 2π]")
    sensor, kind, _, window, _, _ = sd.ROWS[sd_row(key)]
    traj = _trajectory(key, p, delta_psi)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        wc = sd.worst_case_peak(traj, sensor, kind, b_si, window, p.outage)
    t = traj.time
    curve = np.hypot(*wc.combined.values.T)
    m = (t >= wc.window[0]) & (t <= wc.window[1])
    k = int(np.argmax(curve[m]))
    return Simulated(t, curve, wc.window, float(curve[m][k]), float(t[m][k] - _manoeuvre_middle(traj)),
                     float(wc.linearity_error))


@dataclass(frozen=True)
class Prediction:
    peak_m: float | None
    time_s: float | None
    message: str | None = None       # why it cannot be read


def read_prediction(peak: str, time: str) -> Prediction:
    """A prediction typed as text: a length ("12 km") and a time ("42 min")."""
    from .exercises import AnswerError, _quantity
    out = []
    for text, unit, what in ((peak, "m", "peak"), (time, "s", "time of the peak")):
        if not isinstance(text, str) or not text.strip():
            example = '"12 km"' if unit == "m" else '"40 min"'
            return Prediction(None, None, f"Type your prediction of the {what} first (e.g. {example}).")
        try:
            out.append(_quantity(text, unit, what))
        except AnswerError as exc:
            return Prediction(None, None, str(exc))
    return Prediction(out[0], out[1])


class Reveal:
    """The lab's step 3: the verdict on a prediction, the table and the figure."""

    def __init__(self, key, b_si, p, prediction: Prediction, closed=None, sim=None):
        self.key, self.b_si, self.p, self.prediction = key, b_si, p, prediction
        self.closed, self.sim = closed, sim

    @property
    def shown(self) -> bool:
        return self.sim is not None

    def verdict(self) -> str:
        if not self.shown:
            return (f"**Not revealed.** {self.prediction.message} The simulation is shown only "
                    "after your prediction.")
        pr, sim = self.prediction, self.sim
        dp = pr.peak_m / sim.peak - 1
        dt = (pr.time_s - sim.peak_time)
        ok = abs(dp) <= TOLERANCE["peak"] and abs(dt) <= TOLERANCE["time_s"]
        mark = "✔" if ok else "✘"
        word = "within the tolerance" if ok else "outside the tolerance"
        return (f"{mark} **Your prediction is {word}** (peak ±{100 * TOLERANCE['peak']:.0f} %, "
                f"time ±{TOLERANCE['time_s'] / 60:.0f} min): your peak is {100 * dp:+.1f} % of the "
                f"simulated {PR.length(sim.peak)}, your time {dt / 60:+.1f} min from the simulated "
                f"{sim.peak_time / 60:.1f} min after the manoeuvre.")

    def table(self):
        from .display import Table
        c, s = self.closed, self.sim
        frame = pd.DataFrame({
            "peak |δp|": [PR.length(self.prediction.peak_m), PR.length(c.peak), PR.length(s.peak)],
            "after the manoeuvre": [f"{self.prediction.time_s / 60:.1f} min", f"{c.peak_time / 60:.1f} min",
                                    f"{s.peak_time / 60:.1f} min"]},
            index=pd.Index(["your prediction", "closed form", "strapdown simulation"], name="source"))
        return Table(frame)

    def figure(self):
        import matplotlib.pyplot as plt
        c, s = self.closed, self.sim
        m = (s.time >= s.window[0]) & (s.time <= s.window[1])
        fig, ax = plt.subplots(figsize=(7, 3.4))
        ax.plot(s.time[m] / 60, s.curve[m] / 1e3, lw=2.2, color="0.6", label="strapdown simulation (pyins)")
        ax.plot(c.time[m] / 60, c.curve[m] / 1e3, lw=1.2, ls="--", color="tab:blue", label="closed form")
        ax.plot([(c.t_manoeuvre + self.prediction.time_s) / 60], [self.prediction.peak_m / 1e3], "o",
                color="tab:red", label="your prediction")
        ax.set_xlabel("time after the loss of GNSS [min]")
        ax.set_ylabel("|δp| [km]")
        ax.set_title(f"{PR.NAMES[self.key]} at {PR.figure_text(self.key, self.b_si)}", fontsize=10)
        ax.legend(fontsize=8)
        fig.tight_layout()
        return fig

    def _repr_markdown_(self):
        return self.verdict()


def reveal(key: str, figure: str, peak: str, time: str, p: Parameters) -> Reveal:
    """Step 3 of the lab: nothing of the simulation without a prediction."""
    b_si = PR.read_figure(key, figure)
    prediction = read_prediction(peak, time)
    if prediction.peak_m is None:
        return Reveal(key, b_si, p, prediction)
    return Reveal(key, b_si, p, prediction, closed_form(key, b_si, p), simulate(key, b_si, p))


# --------------------------------------------------------------------------
# the page's widget
# --------------------------------------------------------------------------

@disk_cache
def _per_unit(p: Parameters) -> dict:
    out = {}
    for key in spec.ROW_KEYS:
        ref = spec.single_bound(key, p, "worst")
        sim = simulate(key, ref, p)
        traj = _trajectory(key, p)
        m = (sim.time >= sim.window[0]) & (sim.time <= sim.window[1])
        t = sim.time[m]
        step = max(1, len(t) // 400)
        out[key] = {"time_s": [round(float(x), 1) for x in t[::step]],
                    "per_unit": [float(f"{x:.6g}") for x in (sim.curve[m][::step] / ref)],
                    "t_manoeuvre_s": _manoeuvre_middle(traj), "reference_si": ref,
                    "linearity": sim.linearity}
    return out


def per_unit_curves(p: Parameters) -> dict:
    """Each row's simulated |δp|(t) per unit error (m per SI unit) on its
    flight, from a worst-case run at the row's one-manoeuvre bound (cached on
    disk: the runs take a minute)."""
    from dataclasses import replace
    return _per_unit(replace(p, source=""))


def _units(key: str) -> list:
    """The figure units a student may type for a row: [shown, factor to SI]."""
    from ..specification.params import Q_
    choices = {"gyro.drift": ("deg/h", "°/h"), "gyro.scale_factor": ("ppm", "ppm"),
               "gyro.misalignment": ("arcsec", "″"), "accel.bias": ("ug0", "µg"),
               "accel.scale_factor": ("ppm", "ppm"), "accel.misalignment": ("arcsec", "″")}
    unit, shown = choices[key]
    si = spec.SI_UNIT[key]
    factor = Q_(1.0, unit).to(si if si != "1" else "dimensionless").magnitude
    return [shown, float(factor)]


def widget_data(p: Parameters) -> dict:
    curves = per_unit_curves(p)
    rows = []
    for key in spec.ROW_KEYS:
        shown, factor = _units(key)
        ref = curves[key]["reference_si"]
        rows.append({"key": key, "label": PR.NAMES[key], "unit": shown, "to_si": factor,
                     "response": f"{key.replace('.', '_')}_response",
                     "default": float(f"{ref / factor:.3g}"), **curves[key]})
    args = {"delta_r": p.delta_r, "t_out": p.outage, "gamma": p.bank, "dV": abs(p.delta_v),
            "V": p.speed, "R": p.radius, "g": p.gravity}
    return {"rows": rows, "args": args, "tolerance": TOLERANCE}


class Widget:
    """The lab in the static page (HTML); a short note elsewhere (PDF)."""

    def __init__(self, p: Parameters, static_prefix: str = STATIC_PREFIX):
        self.p, self.prefix = p, static_prefix

    def html(self) -> str:
        data = json.dumps(widget_data(self.p), sort_keys=True, allow_nan=False)
        return (f'<link rel="stylesheet" href="{self.prefix}engine/calculator.css">\n'
                f'<div class="lab-widget" data-lab="{html.escape(data)}">\n'
                '<p class="calc-static-note">The lab runs in the page with JavaScript.</p>\n</div>\n'
                f'<script src="{self.prefix}engine/generated/bounds.js"></script>\n'
                f'<script src="{self.prefix}engine/page.js"></script>\n'
                f'<script src="{self.prefix}engine/lab.js"></script>\n')

    def _repr_mimebundle_(self, include=None, exclude=None):
        note = ("In the HTML book this place holds the lab itself: choose the error and its "
                "figure, type your prediction, then reveal the simulation.")
        return {"text/html": self.html(), "text/markdown": note, "text/plain": note}


def widget(p: Parameters, static_prefix: str = STATIC_PREFIX) -> Widget:
    return Widget(p, static_prefix)
