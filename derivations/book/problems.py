"""The problem sets of the book: every problem's level, kind, data and answer key.

A chapter's notebook states each problem (its prose glues the numbers of
:data:`DATA`), and under it an **answer cell** a student fills in::

    answer = ""        # your answer
    check_answer("pr-primer-moon", answer)

:func:`check_answer` shows nothing while the answer is empty, and a one-line
verdict (:class:`derivations.book.exercises.Verdict`) for the student's own
answer. The key is computed here, from the derivation, the parameter file or
a simulation of the package, at build time (``derivations/generated/answer_keys.json``,
:mod:`derivations.book.answer_keys`, so a first check answers at once): never
typed, never on a page. The worked solution and the model answer live in the chapter's
solution and in a cell tagged ``remove-cell`` (the answer key), which no
edition shows (:mod:`derivations.book.course_ext`).

Every problem has

* a **level**: 1 (★, apply a result), 2 (★★, derive or compute in several
  steps), 3 (★★★, extend the book to a case it does not treat);
* a **kind**: ``derivation`` (a formula), ``numeric`` (a number with its unit),
  ``conceptual`` (one option, with feedback on each), ``simulation`` (a number
  from the student's own run of a model of the package, judged within a
  tolerance that says what it allows for);
* a **key**: :class:`Formula`, :class:`Number` or :class:`Choice`, from a
  function of the package.

``tests/test_problems.py`` checks that every chapter of the course has a set
at three levels mixing the four kinds, that no two problems share a key, that
every model answer is judged correct and the listed wrong ones are not.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Callable

import sympy as sp

from ..common.constants import MICRO_G
from ..theory import symbols as S
from . import exercises as EX

__all__ = ["Formula", "Number", "Choice", "Problem", "PROBLEMS", "DATA", "check_answer", "key", "compute_key",
           "data", "value", "LEVELS", "KINDS", "by_chapter"]

LEVELS = {1: "★", 2: "★★", 3: "★★★"}
KINDS = ("derivation", "numeric", "conceptual", "simulation")


@dataclass(frozen=True)
class Formula:
    """A formula answer: the expected expression, and what the checker needs."""

    expected: sp.Expr
    units: dict = field(default_factory=dict)           # SI unit of a symbol the book does not declare
    definitions: dict = field(default_factory=dict)      # substituted before comparing
    symbols: dict = field(default_factory=dict)          # extra names a student may type


@dataclass(frozen=True)
class Number:
    """A number answer: the value in ``unit``, and the tolerance with its reason."""

    value: float
    unit: str
    rel_tol: float
    why: str = ""
    abs_tol: float = 0.0


@dataclass(frozen=True)
class Choice:
    """One right option of several, with the feedback a student reads for each."""

    options: dict          # letter -> feedback
    correct: str


@dataclass(frozen=True)
class Problem:
    label: str
    chapter: str           # docname
    level: int
    kind: str
    title: str
    key: Callable          # () -> Formula | Number | Choice


#: the given data of the problems (typed once: they are the problems' inputs,
#: not results), glued into the statements by the chapters
DATA: dict = {}
PROBLEMS: dict = {}


def _problem(label, chapter, level, kind, title, data=None):
    def register(fn):
        if label in PROBLEMS:
            raise ValueError(f"problem {label!r} defined twice")
        PROBLEMS[label] = Problem(label, f"notebooks/{chapter}", level, kind, title, fn)
        DATA[label] = dict(data or {})
        return fn
    return register


def data(label: str) -> dict:
    """The given data of one problem (for its statement's glue)."""
    return DATA[label]


@lru_cache(maxsize=None)
def key(label: str):
    """The answer key of one problem: the shipped one, computed at build time
    (:mod:`derivations.book.answer_keys`), or computed now if the problem's
    data changed since (once per session)."""
    if label not in PROBLEMS:
        raise KeyError(f"no problem {label!r}")
    found = shipped().get(label)
    if found is not None:
        return decode(found)
    return compute_key(label)


def compute_key(label: str):
    """The answer key of one problem, computed from the derivation now."""
    return PROBLEMS[label].key()


def value(label: str) -> float:
    """The numeric key of a Number problem, in its unit (for a solution's glue)."""
    k = key(label)
    if not isinstance(k, Number):
        raise TypeError(f"{label} has no numeric key")
    return k.value


def by_chapter() -> dict:
    out = {}
    for p in PROBLEMS.values():
        out.setdefault(p.chapter, []).append(p)
    return out


def check_answer(label: str, answer):
    """The verdict on ``answer`` to problem ``label``; nothing while it is empty."""
    if answer is None or (isinstance(answer, str) and not answer.strip()):
        return None
    p = PROBLEMS[label]
    k = key(label)
    name = f"{p.title}"
    if isinstance(k, Formula):
        return EX.check(answer, k.expected, symbols=k.symbols, name=name,
                       definitions=k.definitions, units=k.units)
    if isinstance(k, Number):
        return EX.check_number(answer, k.value, k.unit, k.rel_tol, name=name, abs_tol=k.abs_tol, why=k.why)
    return EX.check_choice(answer, k.options, k.correct, name=name)


# --------------------------------------------------------------------------
# helpers
# --------------------------------------------------------------------------

ARCSEC = math.pi / 180 / 3600
DEG_PER_H = math.pi / 180 / 3600


def _params():
    from ..specification import params
    return params.load()


def _earth(expr, p=None):
    p = p or _params()
    return float(expr.subs({S.R: p.radius, S.g: p.gravity}))


def _mag(x):
    return sp.Symbol(x, positive=True)


# ==========================================================================
# the problems, chapter by chapter (the chapters state them)
# ==========================================================================

# --- 00 the Schuler primer ---------------------------------------------------

@_problem("pr-primer-moon", "00_schuler_primer", 1, "numeric", "the Schuler period on the Moon",
          {"R_km": 1737.4, "g_m_s2": 1.62})
def _primer_moon():
    from ..theory import channel
    d = DATA["pr-primer-moon"]
    T = float(channel.schuler_period().subs({S.R: d["R_km"] * 1e3, S.g: d["g_m_s2"]}))
    return Number(T / 60, "min", 0.005, "the data's three significant figures")


@_problem("pr-primer-bounded", "00_schuler_primer", 1, "conceptual", "bounded or growing")
def _primer_bounded():
    return Choice({
        "a": "No. A constant drift keeps turning the computed frame; the loop can only balance it "
             "with a steady velocity error −R·δω, which integrates into a position error that grows "
             "with t.",
        "b": "Yes. The bias moves the pendulum's rest position to α = δa/g; the tilt swings about it, "
             "the velocity error averages zero, and δp(t) stays between 0 and 2R·δa/g.",
        "c": "Only one of them is bounded: which one can the loop balance with a constant tilt?",
        "d": "One of them is bounded: the loop balances a constant push on the pendulum by a "
             "constant tilt.",
    }, "b")


@_problem("pr-primer-drift", "00_schuler_primer", 2, "derivation", "the position error of a drift")
def _primer_drift():
    from ..theory import channel
    return Formula(channel.solve_channel(0, 0, 0, S.dw)["dr"])


@_problem("pr-primer-run", "00_schuler_primer", 2, "simulation",
          "a bias in a numerical integration", {"bias_ug": 70.0, "hours": 3.0})
def _primer_run():
    from ..theory import channel
    d = DATA["pr-primer-run"]
    da = d["bias_ug"] * MICRO_G
    sol = channel.solve_channel(0, 0, S.da, 0)["dr"].subs(S.da, da)
    # the largest |δp| over the run's time span, from the closed form on a fine grid
    import numpy as np
    p = _params()
    ts = np.linspace(0.0, d["hours"] * 3600.0, 20001)
    f = sp.lambdify(S.t, sol.subs({S.R: p.radius, S.g: p.gravity}), "numpy")
    return Number(float(np.max(np.abs(f(ts)))) / 1e3, "km", 0.005,
                  "the step and tolerances of your solver")


@_problem("pr-primer-bound", "00_schuler_primer", 3, "numeric",
          "turn the primer around: a bias bound", {"delta_r_km": 2.5})
def _primer_bound():
    # its own requirement: at the file's δr the answer is the specification's paper
    # column, which the book prints (issue 39: no answer before the attempt)
    from ..specification import spec
    p = _params().with_overrides(delta_r=DATA["pr-primer-bound"]["delta_r_km"] * 1e3)
    b = spec.single_bound("accel.bias", p, "worst")
    return Number(b / MICRO_G, "ug0", 0.01, "rounding to three figures")

# --- 01 the sensor error models --------------------------------------------------

@_problem("pr-models-level-x", "01_error_models", 1, "derivation", "the X accelerometer in level flight")
def _models_level_x():
    from ..theory import sensor_models
    return Formula(sensor_models.level_flight("accel")["X"])


@_problem("pr-models-coupling", "01_error_models", 1, "conceptual", "what a misalignment couples")
def _models_coupling():
    return Choice({
        "a": "No: the rate about the sensor's own axis enters through the scale factor δk_ωX.",
        "b": "Yes: ω_XZ turns the X sensitive axis about body Z, towards Y, so the X gyro reads a "
             "part ω_XZ·ω_Y of the rate about Y (the third axis).",
        "c": "No: a rotation about Z does not tilt the axis towards Z. The subscript j is the "
             "rotation axis; the coupled rate is the third one.",
        "d": "It couples a rate even in level flight: the Earth's and the transport rates, and "
             "every turn's yaw rate about Y.",
    }, "b")


@_problem("pr-models-turn-x", "01_error_models", 2, "derivation",
          "the X accelerometer in a coordinated turn")
def _models_turn_x():
    from ..theory import sensor_models
    line = sensor_models.error_lines("accel")["X"]
    return Formula(line.subs({S.a["X"]: 0, S.a["Y"]: S.g / sp.cos(S.gamma), S.a["Z"]: 0}))


@_problem("pr-models-equivalent", "01_error_models", 2, "numeric",
          "a misalignment that looks like a bias", {"arcsec": 20.0})
def _models_equivalent():
    from ..theory import sensor_models
    lf = sensor_models.level_flight("accel")["X"]
    coef = sp.diff(lf, S.accel_mis["X", "Z"])            # δa_X per unit a_XZ in level flight
    a = DATA["pr-models-equivalent"]["arcsec"] * ARCSEC
    return Number(abs(_earth(coef)) * a / MICRO_G, "ug0", 0.005, "rounding")


@_problem("pr-models-run", "01_error_models", 3, "simulation",
          "a misalignment in the strapdown simulation", {"arcsec": 20.0, "minutes": 20.0})
def _models_run():
    from ..simulation import strapdown as sd, trajectories as tr
    d = DATA["pr-models-run"]
    p = _params()
    traj = tr.straight_level_flight(d["minutes"] * 60, p.speed, p.altitude, p.latitude, dt=0.5)
    (i, j), sign = sd.paper_to_pyins_pair("X", "Y")
    err = sd.simulate_error(traj, "accel", "misalignment", (i, j), sign * d["arcsec"] * ARCSEC,
                            level_at_start=False)
    return Number(float(abs(__import__("numpy").hypot(*err.values[-1]))) / 1e3, "km", 0.02,
                  "your time step and flight details")

# --- 02 the channel model ------------------------------------------------------------

@_problem("pr-channel-leak", "02_channel_model", 1, "derivation", "the gravity leak")
def _channel_leak():
    from ..theory import channel
    dv_rate, _ = channel.kinematic_model()
    return Formula(sp.diff(dv_rate, S.alpha(S.t)))


@_problem("pr-channel-loop", "02_channel_model", 1, "conceptual", "what closes the loop")
def _channel_loop():
    return Choice({
        "a": "The gravity leak alone only turns a tilt into a velocity error; nothing brings the "
             "velocity error back to the tilt.",
        "b": "The transport-rate term alone only turns a velocity error into a tilt; without the "
             "gravity leak the tilt does not act on the velocity.",
        "c": "Yes: a velocity error tilts the computed vertical (δv/R in eq. (4)) and the tilt leaks "
             "gravity into the velocity (−g·α in eq. (3)); the two together are the pendulum.",
        "d": "No: the gyro error drives the loop, it does not close it; the loop oscillates with "
             "perfect gyros too.",
    }, "c")


@_problem("pr-channel-balance", "02_channel_model", 1, "numeric", "the balancing tilt",
          {"bias_ug": 80.0})
def _channel_balance():
    from ..theory import channel
    dv_rate, _ = channel.kinematic_model()
    (alpha_rest,) = sp.solve(dv_rate, S.alpha(S.t))
    da = DATA["pr-channel-balance"]["bias_ug"] * MICRO_G
    return Number(_earth(alpha_rest.subs(S.da, da)) / ARCSEC, "arcsec", 0.005, "rounding")


@_problem("pr-channel-period", "02_channel_model", 2, "derivation", "the Schuler period from A")
def _channel_period():
    from ..theory import channel
    return Formula(channel.schuler_period())


@_problem("pr-channel-box", "02_channel_model", 2, "derivation", "two sensors at one bound")
def _channel_box():
    from ..theory import bounds
    amp, box = bounds.horizontal_amplitude()
    return Formula(box)


@_problem("pr-channel-run", "02_channel_model", 3, "simulation", "a drift in a numerical integration",
          {"drift_deg_h": 0.05})
def _channel_run():
    from ..theory import channel
    p = _params()
    dw = DATA["pr-channel-run"]["drift_deg_h"] * DEG_PER_H
    dr = channel.solve_channel(0, 0, 0, S.dw)["dr"].subs({S.dw: dw, S.t: p.outage})
    return Number(abs(_earth(dr, p)), "m", 0.005, "the step and tolerances of your solver")

# --- 03 the solution -----------------------------------------------------------------

@_problem("pr-solution-vstep", "03_solution", 1, "derivation", "a velocity step")
def _solution_vstep():
    from ..theory import channel
    return Formula(channel.velocity_step_response())


@_problem("pr-solution-invisible", "03_solution", 1, "conceptual", "an error that never shows")
def _solution_invisible():
    return Choice({
        "a": "An initial tilt of zero does not make (7) vanish: a bias alone still swings the loop.",
        "b": "Yes: the bracket (δa − g·α₀) of (7) multiplies the whole solution; when the tilt's "
             "gravity leak cancels the bias from the start, nothing moves.",
        "c": "No bias with a tilt still gives an oscillation of amplitude R·α₀.",
        "d": "It happens exactly when the bracket of (7) vanishes: levelling does that.",
    }, "b")


@_problem("pr-solution-vpeak", "03_solution", 2, "numeric", "the peak of a velocity step",
          {"dv0_m_s": 0.5})
def _solution_vpeak():
    from ..theory import bounds, channel
    vstep = channel.velocity_step_response().subs(S.dv0, DATA["pr-solution-vpeak"]["dv0_m_s"])
    peak, when = bounds.maximise(bounds.oriented(vstep))
    return Number(_earth(peak["worst"]), "m", 0.005, "rounding")


@_problem("pr-solution-drift", "03_solution", 2, "derivation", "a drift at first")
def _solution_drift():
    from ..theory import channel
    drift = channel.solve_channel()["dr"].subs({S.alpha0: 0, S.da: 0})
    return Formula(sp.series(drift, S.t, 0, 5).removeO())


@_problem("pr-solution-expm", "03_solution", 3, "simulation", "the matrix exponential, numerically",
          {"tilt_arcsec": 10.0})
def _solution_expm():
    from ..theory import channel
    p = _params()
    sol = channel.solve_channel()["dv"].subs({S.alpha0: DATA["pr-solution-expm"]["tilt_arcsec"] * ARCSEC,
                                             S.da: 0, S.dw: 0, S.t: p.schuler_period / 4})
    return Number(_earth(sol, p), "m/s", 0.002, "the accuracy of a numerical matrix exponential")

# --- 04 levelling ---------------------------------------------------------------------

def _only_accel(*keep):
    errors = [*S.accel_bias.values(), *S.accel_scale.values(), *S.accel_mis.values()]
    return {e: 0 for e in errors if e not in keep}


@_problem("pr-level-why", "04_levelling", 1, "conceptual", "why straight flight hides a bias")
def _level_why():
    return Choice({
        "a": "Levelling cannot measure the bias: it reads the accelerometers, and the bias is in "
             "their readings.",
        "b": "Yes: levelling tilts the computed frame until the horizontal readings vanish, so the "
             "tilt's gravity leak cancels the bias exactly, δa = g·α₀, and (7) is zero.",
        "c": "The Schuler loop does not remove a bias: without levelling a bias swings the loop "
             "between 0 and 2R·δa/g.",
        "d": "A bias in straight flight is not zero: it is balanced, and it shows as soon as the "
             "heading changes.",
    }, "b")


@_problem("pr-level-roll", "04_levelling", 1, "derivation", "the roll error levelling leaves")
def _level_roll():
    from ..theory import turn
    th, ga = turn.levelling_errors()
    return Formula(ga.subs(_only_accel(S.accel_bias["Z"])))


@_problem("pr-level-hidden", "04_levelling", 2, "derivation", "the residual after a heading change")
def _level_hidden():
    from ..theory import turn
    vec, mag2 = turn.residual_after_heading_change()
    return Formula(mag2.subs(_only_accel(S.accel_bias["X"])))


@_problem("pr-level-residual", "04_levelling", 2, "numeric", "the residual after a given turn",
          {"bias_ug": 80.0, "turn_deg": 120.0})
def _level_residual():
    from ..theory import turn
    d = DATA["pr-level-residual"]
    vec, mag2 = turn.residual_after_heading_change(sp.rad(sp.Rational(str(d["turn_deg"]))))
    val = sp.sqrt(mag2.subs(_only_accel(S.accel_bias["X"])).subs(S.accel_bias["X"], d["bias_ug"] * MICRO_G))
    return Number(_earth(val) / MICRO_G, "ug0", 0.005, "rounding")


@_problem("pr-level-mis", "04_levelling", 3, "derivation", "a misalignment after a half turn")
def _level_mis():
    from ..theory import turn
    vec, mag2 = turn.residual_after_heading_change(sp.pi)
    return Formula(mag2.subs(_only_accel(S.accel_mis["X", "Z"])))


@_problem("pr-level-run", "04_levelling", 3, "simulation", "a levelled bias in straight flight",
          {"bias_ug": 300.0, "minutes": 45.0})
def _level_run():
    import numpy as np
    from ..simulation import strapdown as sd, trajectories as tr
    d = DATA["pr-level-run"]
    p = _params()
    traj = tr.straight_level_flight(d["minutes"] * 60, p.speed, p.altitude, p.latitude, dt=0.5)
    err = sd.simulate_error(traj, "accel", "bias", 0, d["bias_ug"] * MICRO_G, level_at_start=True)
    peak = float(np.max(np.hypot(*err.values.T)))
    return Number(peak, "m", 0.05, "your time step and flight details")

# --- 05 the heading turn ---------------------------------------------------------------

@_problem("pr-turn-rate-y", "05_heading_turn", 1, "derivation", "the body yaw rate in a turn")
def _turn_rate_y():
    from ..theory import turn
    true_rate, paper_rate, body = turn.euler_error_rotation_rate()
    return Formula(body[1], units={"psi_dot": "rad/s"})


@_problem("pr-turn-duration", "05_heading_turn", 1, "numeric", "how long a half turn takes",
          {"bank_deg": 40.0})
def _turn_duration():
    # its own bank: the parameter file's turn's duration is printed on the ranges page
    from ..simulation import strapdown as sd
    p = _params()
    bank = math.radians(DATA["pr-turn-duration"]["bank_deg"])
    traj = sd.row_trajectory(2, speed=p.speed, bank=bank, roll_rate=p.roll_rate, dt=0.5,
                             altitude=p.altitude, latitude=p.latitude)
    dur = traj.events["manoeuvre_end"] - traj.events["manoeuvre_start"]
    return Number(float(dur), "s", 0.01, "rounding, and the sampling of the flight")


@_problem("pr-turn-full", "05_heading_turn", 2, "conceptual", "the turn that reveals the most")
def _turn_full():
    return Choice({
        "a": "A quarter turn reveals √2 times the levelled error, not the most: the mismatch is "
             "2·|sin(Δψ/2)| times it.",
        "b": "Yes: the mismatch between the body-fixed error and the levelled tilt is "
             "2·|sin(Δψ/2)| times the levelled error, largest (twice) after a half turn.",
        "c": "No: a full turn brings the body, and its error, back to where they were levelled; "
             "the mismatch is zero again.",
        "d": "The heading change matters through 2·|sin(Δψ/2)|: no turn reveals nothing, a half "
             "turn the most.",
    }, "b")


@_problem("pr-turn-ratio", "05_heading_turn", 2, "derivation", "a gentler turn")
def _turn_ratio():
    from ..theory import turn
    vec, mag, _ = turn.eq8_after_turn()
    return Formula(sp.simplify(mag.subs(S.dpsi, sp.pi / 3) / mag.subs(S.dpsi, sp.pi)))


@_problem("pr-turn-general", "05_heading_turn", 3, "derivation", "eq. (8) for any turn")
def _turn_general():
    from ..theory import channel, turn
    vec, mag, (dax, daz) = turn.eq8_after_turn()
    da = _mag("delta_a")
    at_peak = mag.subs({daz: 0, dax: da}).subs(S.t, channel.schuler_period() / 2)
    return Formula(sp.simplify(at_peak), symbols={"delta_a": da, "δa": da},
                   units={"delta_a": "m/s^2"})


@_problem("pr-turn-rotation", "05_heading_turn", 3, "simulation", "the paper's turn, integrated",
          {"turn_deg": 90.0, "bank_deg": 45.0})
def _turn_rotation():
    from ..theory import turn
    d = DATA["pr-turn-rotation"]
    true_rate, paper_rate, body = turn.euler_error_rotation_rate()
    ratio = sp.simplify(paper_rate / true_rate).subs(S.gamma, sp.rad(sp.Rational(str(d["bank_deg"]))))
    return Number(float(ratio) * d["turn_deg"], "deg", 0.005, "the tolerance of your integration")

# --- 06 the maximum -------------------------------------------------------------------

@_problem("pr-max-time", "06_maximum", 1, "derivation", "when a tilt step peaks")
def _max_time():
    from ..theory import bounds
    return Formula(bounds.rows()["accel.misalignment"].peak_time["worst"])


@_problem("pr-max-peak", "06_maximum", 2, "derivation", "how large a tilt step's peak is")
def _max_peak():
    from ..theory import bounds, channel
    dalpha, step = channel.tilt_step_response()
    da = _mag("Delta_alpha")
    peak = sp.Abs(step.subs(S.t, bounds.rows()["accel.misalignment"].peak_time["worst"])).subs(dalpha, da)
    return Formula(sp.simplify(peak), symbols={"Delta_alpha": da}, units={"Delta_alpha": "rad"})


@_problem("pr-max-corner", "06_maximum", 2, "conceptual", "where the worst misalignment sits")
def _max_corner():
    return Choice({
        "a": "The amplitude g·√(a_XZ² + a_ZX²) has no interior maximum: it grows with each |a_ij|.",
        "b": "Opposite signs do not cancel here: the two misalignments act on different horizontal "
             "axes and add as the sides of a right triangle.",
        "c": "Yes: δa = g·√(a_XZ² + a_ZX²) grows with each |a_ij|, so over the box |a_ij| ≤ b its "
             "largest value is at a corner, √2·g·b.",
        "d": "Only a_XZ and a_ZX act in level flight, and both do: the worst case uses both.",
    }, "c")


@_problem("pr-max-paper-dr", "06_maximum", 2, "numeric", "the δr behind the paper's twenty arcseconds")
def _max_paper_dr():
    from ..specification import spec
    from ..specification.params import Q_
    from ..theory import paper
    p = _params()
    printed = Q_(*paper.TABLE_VALUES["accel.misalignment"]).to("rad").magnitude
    derived = spec.single_bound("accel.misalignment", p, "worst")
    return Number(p.delta_r * printed / derived / 1e3, "km", 0.005, "rounding")


@_problem("pr-max-row90", "06_maximum", 3, "derivation", "a row of Table 2 for a quarter turn")
def _max_row90():
    from ..theory import turn
    b = S.bound
    vec90, mag2_90 = turn.residual_after_heading_change(sp.pi / 2)
    keep = set(S.accel_bias.values())
    bias_only = {e: 0 for e in mag2_90.free_symbols if e not in keep and e not in (S.g, S.dpsi)}
    worst = sp.sqrt(mag2_90.subs(bias_only).subs({e: b for e in keep}))
    peak90 = 2 * S.R * sp.simplify(worst / S.g)           # the tilt step's peak 2R·Δα (pr-max-peak)
    (b90,) = sp.solve(sp.Eq(peak90, S.delta_r), b)
    return Formula(b90)


@_problem("pr-max-bank", "06_maximum", 3, "simulation", "the steepest bank for the gyro scale factor")
def _max_bank():
    from ..theory import bounds
    bnd = bounds.rows()["gyro.scale_factor"].bound["worst"]
    (gam,) = [r for r in sp.solve(sp.diff(bnd, S.gamma), S.gamma) if 0 < float(r) < float(sp.pi / 2)]
    return Number(float(sp.deg(gam)), "deg", 0.005, "the grid of your scan")

# --- 06a the strapdown update and the ψ-angle model --------------------------------------

@_problem("pr-mech-frames", "06a_mechanisation", 1, "conceptual", "the paper's axes in pyins")
def _mech_frames():
    return Choice({
        "a": "No: pyins' x is forward, which is the paper's X.",
        "b": "Yes: the paper's Z points to the right, and so does pyins' y (FRD: forward, right, "
             "down); X = x, Y = −z, Z = y.",
        "c": "No: pyins' z points down; the paper's Y (up) is −z.",
        "d": "The paper's Y is −z (up against down); its Z is to the right, pyins' y.",
    }, "b")


@_problem("pr-mech-gravity", "06a_mechanisation", 1, "derivation", "the vertical gravity error")
def _mech_gravity():
    h = sp.Symbol("delta_h", real=True)
    g_up = -S.g * S.R ** 2 / (S.R + h) ** 2             # gravity along U at height δh
    dg = sp.series(g_up, h, 0, 2).removeO() - g_up.subs(h, 0)
    return Formula(sp.simplify(dg), symbols={"delta_h": h, "δh": h}, units={"delta_h": "m"})


@_problem("pr-mech-foucault", "06a_mechanisation", 2, "numeric", "two Schuler periods")
def _mech_foucault():
    from ..specification.envelope import EARTH_RATE
    from ..theory import psi_model as PM
    poly, roots, W = PM.foucault_roots()
    p = _params()
    Om = EARTH_RATE * math.sin(p.latitude)
    freqs = sorted({abs(float(sp.im(r).subs({W: Om, S.R: p.radius, S.g: p.gravity}))) for r in roots})
    periods = [2 * math.pi / f / 60 for f in freqs]
    return Number(max(periods) - min(periods), "min", 0.01, "rounding")


@_problem("pr-mech-sculling", "06a_mechanisation", 2, "conceptual", "why sculling is small here")
def _mech_sculling():
    return Choice({
        "a": "The IMU's rate is not small in a turn: the sculling term is small for another reason.",
        "b": "The sculling term is not a sensor error: it corrects the algorithm, whatever the sensor.",
        "c": "Yes: sculling corrects for a rotation and a specific force that change together within "
             "a sample interval (as in a vibration); in a smooth coordinated turn both change slowly, "
             "so the term is tiny.",
        "d": "pyins applies it too, and the comparison flies the same flight through both: "
             "switching it off does change the error, only little.",
    }, "c")


@_problem("pr-mech-east", "06a_mechanisation", 2, "derivation", "the east channel's tilt")
def _mech_east():
    from ..theory import psi_model as PM
    alpha, ok = PM.one_channel_reduction()["east"]
    assert ok
    f = {sp.Function("psi_N", real=True)(S.t): sp.Symbol("psi_N", real=True),
         sp.Function("delta_p_E", real=True)(S.t): sp.Symbol("delta_p_E", real=True)}
    syms = {"psi_N": sp.Symbol("psi_N", real=True), "delta_p_E": sp.Symbol("delta_p_E", real=True)}
    return Formula(alpha.subs(f), symbols=syms, units={"psi_N": "rad", "delta_p_E": "m"})


@_problem("pr-mech-no-coning", "06a_mechanisation", 3, "simulation", "a navigator without coning",
          {"dt_s": 0.5})
def _mech_no_coning():
    import numpy as np
    from pyins import transform
    from pyins.util import LLA_COLS
    from ..simulation import mechanisation as M, strapdown as sd
    p = _params()
    traj = sd.row_trajectory(2, speed=p.speed, bank=p.bank, roll_rate=p.roll_rate, altitude=p.altitude,
                             latitude=p.latitude, dt=DATA["pr-mech-no-coning"]["dt_s"])
    T, imu = sd.ideal_imu(traj)
    saved = M.CONING
    try:
        M.CONING = 0.0
        run = M.integrate(imu, T.iloc[0])
    finally:
        M.CONING = saved
    err = transform.compute_lla_difference(run[LLA_COLS].to_numpy(), T[LLA_COLS].to_numpy())[:, :2]
    return Number(float(np.max(np.hypot(*err.T))), "m", 0.05, "your flight's details")

# --- the lab ---------------------------------------------------------------------------

@_problem("pr-lab-predict", "lab_strapdown", 1, "numeric", "predict the bias's peak",
          {"figure": "100 ug0", "turn_deg": 90})
def _lab_predict():
    # its own flight: the lab's turns by 180°, so the lab's reveal is not this answer
    from ..specification import predict as PR
    from ..theory import bounds, channel, turn
    p = _params()
    d = DATA["pr-lab-predict"]
    b = PR.read_figure("accel.bias", d["figure"])
    dalpha, step = channel.tilt_step_response()
    tilt = sp.Symbol("tilt", positive=True)
    peak, _ = bounds.maximise(-step.subs(dalpha, tilt))          # |δp| of a tilt step
    _, mag2 = turn.residual_after_heading_change(sp.rad(d["turn_deg"]))
    worst = {s: 0 for s in S.accel_mis.values()}
    worst.update({S.accel_bias["X"]: S.bound, S.accel_bias["Z"]: S.bound})
    left = sp.sqrt(sp.simplify(mag2.subs(worst))) / S.g          # the tilt step the turn leaves
    km = _earth(peak["worst"].subs(tilt, left).subs(S.bound, b), p) / 1e3
    return Number(km, "km", 0.01, "rounding")


@_problem("pr-lab-run", "lab_strapdown", 2, "simulation", "simulate a gyro misalignment",
          {"figure": "10 arcsec", "turn_deg": 90})
def _lab_run():
    from ..specification import predict as PR
    from . import lab
    d = DATA["pr-lab-run"]
    b = PR.read_figure("gyro.misalignment", d["figure"])
    sim = lab.simulate("gyro.misalignment", b, _params(), delta_psi=math.radians(d["turn_deg"]))
    return Number(sim.peak / 1e3, "km", 0.02, "your time step")


@_problem("pr-lab-timing", "lab_strapdown", 2, "conceptual", "why the peaks move")
def _lab_timing():
    return Choice({
        "a": "pyins integrates accurately at this step; the shift does not shrink with a smaller step.",
        "b": "Yes: pyins' Schuler period is that of its WGS84 Earth at the flight's latitude and "
             "altitude, not 2π√(R/g) of the parameter file, and the turn's tilt builds up over the "
             "whole manoeuvre, whose 'moment' is only defined to within its duration.",
        "c": "The error is linear in its magnitude (the lab measures it): larger figures do not "
             "move the peak.",
        "d": "The drift row has no peak after the manoeuvre; the tilt-step rows do, and they move "
             "for the reasons of (b).",
    }, "b")


@_problem("pr-lab-chord", "lab_strapdown", 3, "derivation", "the velocity chord of a turn")
def _lab_chord():
    from ..theory import bounds
    return Formula(bounds.rows()["accel.scale_factor"].peak["worst"], units={"b": "1"})


@_problem("pr-lab-schuler-pyins", "lab_strapdown", 3, "numeric", "pyins' Schuler period",
          {"latitude_deg": 80.0, "altitude_km": 15.0})
def _lab_schuler_pyins():
    # its own place: the flight's period is printed on the ranges page
    from ..simulation import trajectories as tr
    d = DATA["pr-lab-schuler-pyins"]
    return Number(tr.schuler_period(math.radians(d["latitude_deg"]), d["altitude_km"] * 1e3) / 60,
                  "min", 0.001, "rounding")

# --- 07 the specification (the chapter's own cells are the lead's; these are appended) ---

@_problem("pr-spec-sign", "07_specification", 1, "conceptual", "the number to sign")
def _spec_sign():
    return Choice({
        "a": "The single-error bound holds when this error alone takes the whole of δr; a real unit "
             "has all six at once.",
        "b": "Yes: the allocated limit holds with all the errors present at once, whatever their "
             "signs, on every flight of the envelope.",
        "c": "The paper's formula is one manoeuvre's closed form without the envelope or the margin; "
             "the book shows where it is too loose (errata).",
        "d": "The one-manoeuvre bound is context: another flight of the envelope may be worse.",
    }, "b")


@_problem("pr-spec-halve", "07_specification", 1, "numeric", "half the allowed error")
def _spec_halve():
    from ..specification import spec
    p = _params()
    half = spec.bound("gyro.drift", p.with_overrides(delta_r=p.delta_r / 2))
    return Number(half / DEG_PER_H, "deg/h", 0.01, "rounding")


@_problem("pr-spec-short-outage", "07_specification", 2, "derivation", "a short outage")
def _spec_short_outage():
    from ..theory import bounds
    bnd = bounds.rows()["gyro.drift"].bound["worst"]
    # the bound grows like t_out⁻³ for a short outage (the drift's error like t³):
    # its leading term, by the limit of bound·t_out³
    c = sp.limit(bnd * S.t_out ** 3, S.t_out, 0)
    assert c.is_positive and c.is_finite
    return Formula(sp.simplify(c / S.t_out ** 3))


@_problem("pr-spec-sequences", "07_specification", 2, "conceptual", "why the envelope is tighter")
def _spec_sequences():
    return Choice({
        "a": "The model margin is the same few per cent for every row; it does not explain a large "
             "factor for one row.",
        "b": "The closed form is exact for its one manoeuvre; the envelope's bound is tighter because "
             "other flights are worse.",
        "c": "Yes: two opposite heading reversals (an S-turn) add their roll-in and roll-out tilts, "
             "so a sequence excites the gyro scale factor more than one turn.",
        "d": "The drift and the scale factor are different rows: the gyro scale factor does not leave "
             "a steady drift.",
    }, "c")


@_problem("pr-spec-straight", "07_specification", 3, "simulation",
          "the published drift bound on straight flight", {"dt_s": 0.5, "outage_min": 7.0})
def _spec_straight():
    import warnings
    from ..simulation import strapdown as sd
    from ..specification import spec
    p = _params()
    b = spec.bound("gyro.drift", p)
    # a shorter outage than the file's: the file's straight flight is in the
    # verification's table (issue 39: no answer before the attempt)
    t_out = DATA["pr-spec-straight"]["outage_min"] * 60.0
    traj = sd.row_trajectory(1, speed=p.speed, outage=t_out, altitude=p.altitude,
                             latitude=p.latitude, dt=DATA["pr-spec-straight"]["dt_s"])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        wc = sd.worst_case_peak(traj, "gyro", "bias", b, "outage", t_out, check_linearity=False)
    return Number(wc.peak / p.delta_r, "1", 0.02, "your time step")


# --- 08 the verification ---------------------------------------------------------------

@_problem("pr-verif-band", "08_verification", 1, "conceptual", "why a band, not only a ceiling")
def _verif_band():
    return Choice({
        "a": "A simulated peak below δr is required, but a bound whose peak is far below δr throws "
             "away allowed error: the band also proves the bound is not needlessly tight.",
        "b": "The simulation is independent of the derivation; its noise is far below a per cent.",
        "c": "The margin is stated: the linear model's peak is (1 − m)·δr by construction, and the "
             "band checks that the strapdown run agrees with it.",
        "d": "Both (a) and (c): the band checks the bound is tight and that the simulation "
             "confirms the stated margin.",
    }, "d")


@_problem("pr-verif-drift", "08_verification", 2, "derivation", "the drift row from its flight")
def _verif_drift():
    from ..theory import bounds
    return Formula(bounds.rows()["gyro.drift"].bound["worst"])


@_problem("pr-verif-signs", "08_verification", 2, "numeric", "how many sign patterns")
def _verif_signs():
    from ..simulation import strapdown as sd
    n = len(sd.axes_for("misalignment"))
    return Formula(sp.Integer(2) ** (n - 1))


@_problem("pr-verif-speed", "08_verification", 3, "simulation", "a scale factor in a speed change",
          {"ppm": 300.0, "dt_s": 0.5})
def _verif_speed():
    import numpy as np
    from ..simulation import strapdown as sd
    p = _params()
    traj = sd.row_trajectory(5, speed=p.speed_min, delta_v=abs(p.delta_v), altitude=p.altitude,
                             latitude=p.latitude, dt=DATA["pr-verif-speed"]["dt_s"])
    err = sd.simulate_error(traj, "accel", "scale", 0, DATA["pr-verif-speed"]["ppm"] * 1e-6)
    return Number(float(np.max(np.hypot(*err.values.T))), "m", 0.02, "your time step")


# --- 09 the budget ----------------------------------------------------------------------

@_problem("pr-budget-rss", "09_budget", 1, "conceptual", "linear sums, not RSS")
def _budget_rss():
    return Choice({
        "a": "Yes: the triangle inequality bounds the sum of the six deterministic errors for any "
             "signs, flight and time; a root sum of squares holds for independent errors on average only.",
        "b": "The deterministic errors are not independent random variables: all of them may have their "
             "worst signs at once, and a requirement may not assume otherwise.",
        "c": "The root sum of squares of six contributions is smaller than their sum, so an RSS budget "
             "would give looser limits, not tighter ones.",
        "d": "The triangle inequality holds for vectors whatever their signs: that is what makes the "
             "linear sum a proof.",
    }, "a")


@_problem("pr-budget-fraction", "09_budget", 2, "numeric", "the equal allocation's scale",
          {"loads": {"A": [1.0, 0.4], "B": [0.3, 1.0], "C": [1.0, 0.5]}})
def _budget_fraction():
    # a unit of three figures on two flights: the load of each figure at its single-error
    # bound, in units of the pass threshold (each row's largest is 1: that is what its
    # single-error bound means). The book's own λ is printed on many pages, so the
    # problem has its own data (issue 39: no answer before the attempt). The equal
    # allocation is the linear programme max λ s.t. λ·Σᵢ aᵢ(f) ≤ 1 on every flight f
    # (budget.allocate's, with one time per flight), solved by scipy as the book's is.
    import numpy as np
    from scipy.optimize import linprog
    loads = np.array(list(DATA["pr-budget-fraction"]["loads"].values()), dtype=float)
    res = linprog(c=[-1.0], A_ub=loads.sum(axis=0)[:, None], b_ub=np.ones(loads.shape[1]),
                  bounds=[(0, None)], method="highs")
    return Number(float(res.x[0]), "1", 0.01, "rounding")


@_problem("pr-budget-random", "09_budget", 2, "derivation", "four random rows together")
def _budget_random():
    z = sp.Symbol("z", positive=True)                 # the common fraction of the random rows
    k_sigma_each = z * S.delta_r                      # each alone at its single bound spends δr
    total = sp.simplify(sp.sqrt(4 * k_sigma_each ** 2))
    return Formula(total, symbols={"z": z}, units={"z": "1"})


@_problem("pr-budget-joint-run", "09_budget", 3, "simulation",
          "all six errors at once in the simulation", {"dt_s": 0.5})
def _budget_joint_run():
    import numpy as np
    from ..simulation import strapdown as sd
    from ..specification import budget
    p = _params()
    traj = sd.row_trajectory(2, speed=p.speed, bank=p.bank, roll_rate=p.roll_rate,
                             altitude=p.altitude, latitude=p.latitude,
                             dt=DATA["pr-budget-joint-run"]["dt_s"])
    lim = budget.bounds(p)
    comps = []
    for key, (sensor, kind) in {"gyro.drift": ("gyro", "bias"), "gyro.scale_factor": ("gyro", "scale"),
                                "gyro.misalignment": ("gyro", "misalignment"),
                                "accel.bias": ("accel", "bias"), "accel.scale_factor": ("accel", "scale"),
                                "accel.misalignment": ("accel", "misalignment")}.items():
        comps += [(sensor, kind, ax, lim[key]) for ax in sd.axes_for(kind)]
    err = sd.simulate_errors(traj, comps)
    inside = err.index.to_numpy() <= p.outage + 1e-9            # the outage reading
    peak = float(np.max(np.hypot(*err.values[inside].T)))
    return Number(peak / p.delta_r, "1", 0.02, "your time step")

# --- 09a the random errors -------------------------------------------------------------

@_problem("pr-random-impulse", "09a_random_errors", 1, "conceptual", "a bounded response, a growing σ")
def _random_impulse():
    return Choice({
        "a": "The response sin νt/ν of one impulse is bounded: it swings and never grows.",
        "b": "The loop is undamped: one impulse's response does not decay, but it does not grow either.",
        "c": "Yes: each impulse's response is bounded, but white noise keeps adding independent "
             "impulses whose responses do not decay, so the variance ∫h² grows with t.",
        "d": "The variance does grow: ∫₀ᵗ h(u)² du of a response that does not decay increases "
             "without limit.",
    }, "c")


@_problem("pr-random-short", "09a_random_errors", 2, "derivation", "white accelerometer noise at first")
def _random_short():
    from ..theory import random_errors as RE
    var = RE.white_variance("accel")
    c = sp.limit(var / S.t ** 3, S.t, 0)
    return Formula(sp.simplify(c * S.t ** 3), units={})


@_problem("pr-random-k99", "09a_random_errors", 2, "numeric", "a stricter reading",
          {"probability": 0.99})
def _random_k99():
    from ..theory import random_errors as RE
    cdf, k = RE.rayleigh()
    p = sp.Rational(str(DATA["pr-random-k99"]["probability"]))
    return Number(float(k.subs(RE.prob, p)), "1", 0.002, "rounding")


@_problem("pr-random-mc", "09a_random_errors", 3, "simulation", "a Monte Carlo run of your own",
          {"runs": 100, "fraction": 0.5})
def _random_mc():
    from ..specification import random_rows as RR
    p = _params()
    d = DATA["pr-random-mc"]
    value = d["fraction"] * RR.bound("accel.vrw", p)
    sigma = float(value * RR.unit_sigma("accel.vrw", p, [p.outage])[0])
    # 100 zero-mean samples: s/σ lies within ±20 % with a probability above 95 %
    return Number(sigma, "m", 0.20, "the sampling error of your runs")


# --- 10 real sensors ---------------------------------------------------------------------

@_problem("pr-products-kind", "10_products", 1, "conceptual", "like with like")
def _products_kind():
    return Choice({
        "a": "An in-run instability is the floor of an Allan curve, a wandering bias, not the "
             "constant drift the drift row bounds over the outage.",
        "b": "Yes: it is compared with the Gauss–Markov bias-instability row, where the Allan floor "
             "(which never exceeds σ) is the weaker figure.",
        "c": "The angle random walk is white noise, another process: it has a row of its own.",
        "d": "It is compared, with the row that limits a wandering bias.",
    }, "b")


@_problem("pr-products-factor", "10_products", 2, "numeric", "how far a tactical unit is off")
def _products_factor():
    from ..specification import products as PD
    p = _params()
    prods = {x.name: x for x in PD.load()}
    sep, _ = PD.bounds(p)
    fig = prods["HG1700"].figures["accel.bias"].value
    return Number(fig / sep["accel.bias"], "1", 0.01, "rounding")


@_problem("pr-products-average", "10_products", 3, "derivation", "the average of a wandering bias")
def _products_average():
    T, tau, s, u = sp.symbols("T tau_c s u", positive=True)
    # Var of (1/T)∫₀ᵀ b dt for the autocorrelation σ²·e^{−|s−u|/τ_c}, per unit σ²:
    # twice the integral over s > u
    var = 2 * sp.integrate(sp.integrate(sp.exp(-(s - u) / tau), (u, 0, s)), (s, 0, T)) / T ** 2
    return Formula(sp.simplify(var), symbols={"T": T, "tau_c": tau, "τ_c": tau},
                   units={"T": "s", "tau_c": "s"})


# --- my IMU ------------------------------------------------------------------------------

@_problem("pr-imu-dominant", "my_imu", 1, "conceptual", "what to improve first")
def _imu_dominant():
    return Choice({
        "a": "The largest figure in its own unit says nothing: °/h, ppm and µg cannot be compared.",
        "b": "The figure nearest its bound matters only on the flight that excites it.",
        "c": "Yes: the dominant error is the one with the largest share of the predicted error on "
             "the flight, figure times its per-unit response there.",
        "d": "The shares add to the whole (the worst-case linear sum); the largest share is the one "
             "to improve first.",
    }, "c")


@_problem("pr-imu-own", "my_imu", 2, "simulation", "your own figures",
          {"gyro.drift": "0.5 deg/h", "accel.bias": "300 ug0"})
def _imu_own():
    from ..specification import predict as PR
    p = _params()
    d = DATA["pr-imu-own"]
    figs = {k: PR.read_figure(k, v) for k, v in d.items()}
    pred = PR.predict(figs, p, flights=["turn"])
    fl = pred.flights["turn"]
    m = (fl.time >= fl.window[0]) & (fl.time <= fl.window[1])
    return Number(float(fl.total[m].max()) / 1e3, "km", 0.02, "your time step")


@_problem("pr-imu-time", "my_imu", 3, "derivation", "when a bias reaches δr")
def _imu_time():
    from ..theory import channel
    da = _mag("delta_a")
    dr = channel.solve_channel(0, 0, S.da, 0)["dr"].subs(S.da, da)
    sols = [s for s in sp.solve(sp.Eq(dr, S.delta_r), S.t)]
    # the first crossing: the smaller root within the first period
    probe = {S.R: 1, S.g: 1, da: 1, S.delta_r: sp.Rational(1, 2)}
    first = min((s for s in sols if s.subs(probe).is_real and s.subs(probe) > 0), key=lambda s: float(s.subs(probe)))
    return Formula(sp.simplify(first), symbols={"delta_a": da}, units={"delta_a": "m/s^2"})


# --- 11 the explorer --------------------------------------------------------------------------

@_problem("pr-explore-follow", "11_explore", 1, "conceptual", "what follows δr exactly")
def _explore_follow():
    return Choice({
        "a": "Yes: the envelope search does not depend on δr, so every single-error bound is "
             "(1 − m)·δr over a worst per-unit peak that does not change with δr.",
        "b": "The drift row also follows the outage, but with a fixed outage it is proportional to "
             "δr like the others.",
        "c": "The flight inputs change the flights themselves: the search must run again.",
        "d": "Every row is linear in its error, so its bound is proportional to δr.",
    }, "a")


@_problem("pr-explore-outage", "11_explore", 2, "numeric", "a longer outage", {"outage_min": 20.0})
def _explore_outage():
    from ..specification import spec
    p = _params().with_overrides(outage=DATA["pr-explore-outage"]["outage_min"] * 60)
    return Number(spec.single_bound("gyro.drift", p, "worst") / DEG_PER_H, "deg/h", 0.01, "rounding")


@_problem("pr-explore-long", "11_explore", 3, "derivation", "a very long outage")
def _explore_long():
    from ..theory import bounds
    bnd = bounds.rows()["gyro.drift"].bound["worst"]
    c = sp.limit(bnd * S.t_out, S.t_out, sp.oo)
    return Formula(sp.simplify(c / S.t_out))


@_problem("pr-explore-scan", "11_explore", 3, "simulation", "the outage that a gyro allows",
          {"drift_deg_h": 0.5})
def _explore_scan():
    from scipy.optimize import brentq
    from ..specification import spec
    p = _params()
    target = DATA["pr-explore-scan"]["drift_deg_h"] * DEG_PER_H
    f = lambda m: spec.single_bound("gyro.drift", p.with_overrides(outage=m * 60), "worst") - target  # noqa: E731
    from ..specification import params
    lo, hi = (x / 60 for x in params.bounds_si("outage"))     # the parameter file's range [min]
    return Number(brentq(f, lo, hi, xtol=1e-6), "min", 0.01, "the resolution of your scan")


# --- 09b the aided phase ------------------------------------------------------------------

@_problem("pr-aided-straight", "09b_aided_phase", 1, "conceptual", "a heading the fixes cannot see")
def _aided_straight():
    return Choice({
        "a": "The gyros drift between fixes in every flight; the turns' drops in the figure show that "
             "something else lets the filter measure the heading.",
        "b": "Yes: a heading error turns the computed specific force by −ψ × f, which has a horizontal "
             "part only when f has one; in straight flight f is vertical, so the velocity fixes see "
             "nothing of ψ_U.",
        "c": "The fixes are as good in straight flight as in a turn: what changes is what the heading "
             "error does to the velocity.",
        "d": "The filter does carry the heading as a state (ψ_U); it is the model's coupling, not the "
             "state list, that decides what a fix can see.",
    }, "b")


@_problem("pr-aided-gm-sigma", "09b_aided_phase", 1, "numeric", "a datasheet's bias instability in the filter",
          {"B_deg_h": 2.0})
def _aided_gm_sigma():
    from ..specification import filter_figures as FF
    GM = FF.gauss_markov_factors()
    return Number(GM["sigma_per_B"] * DATA["pr-aided-gm-sigma"]["B_deg_h"], "deg/h", 0.005, "rounding")


@_problem("pr-aided-forcing", "09b_aided_phase", 2, "derivation", "how a heading error pushes north")
def _aided_forcing():
    from ..theory import error_state as ES
    north, _ = ES.heading_forcing()
    f = {f"f_{i}": S.f_lvl[i] for i in S.LEVEL_AXES}
    return Formula(north, symbols=f, units={k: "m/s^2" for k in f})


@_problem("pr-aided-vel-fixes", "09b_aided_phase", 2, "simulation", "coarser velocity fixes",
          {"velocity_m_s": 0.3})
def _aided_vel_fixes():
    from ..specification import aided as AD, filter_figures as FF
    p = _params()
    imu, _ = FF.for_product("HG1700", p)
    a = p.aided.with_overrides(velocity_accuracy=DATA["pr-aided-vel-fixes"]["velocity_m_s"])
    an = AD.analyse(imu, p, a)
    return Number(an.residuals()["heading"] * 180 / math.pi, "deg", 0.02,
                  "the step of your propagation")


@_problem("pr-aided-allan-long", "09b_aided_phase", 3, "derivation",
          "a Gauss–Markov bias averaged for long")
def _aided_allan_long():
    from ..theory import allan as AL
    av = AL.gauss_markov_allan_variance()
    x = AL.x
    c = sp.limit(av * x, x, sp.oo)
    assert c.is_positive and c.is_finite
    return Formula(sp.simplify(c / x), symbols={"x": x}, units={"x": "1"})


# --- 09c the Kalman filter as a lesson ------------------------------------------------------

def _lesson_symbols():
    from ..theory import kalman_channel as TK
    return {"h": TK.h, "N_a": TK.N_a, "N_omega": TK.N_w, "N_ω": TK.N_w}


_LESSON_UNITS = {"h": "s", "N_a": "m/s^(3/2)", "N_omega": "1/s^(1/2)"}


@_problem("pr-kf-tilt-step", "09c_kalman_lesson", 1, "derivation", "a tilt carried one short step")
def _kf_tilt_step():
    from ..theory import kalman_channel as TK
    Phi, _ = TK.discrete_model()
    lead = sp.series(Phi[0, 2], TK.h, 0, 3).removeO()        # δp per unit α, leading order in h
    return Formula(sp.simplify(lead), symbols=_lesson_symbols(), units=_LESSON_UNITS)


@_problem("pr-kf-bias-straight", "09c_kalman_lesson", 1, "conceptual", "a bias the fixes never learn")
def _kf_bias_straight():
    return Choice({
        "a": "More fixes do not help: the observability matrix has the same rank however often the "
             "fixes come.",
        "b": "The bias is a state of the filter and enters the velocity rate; what matters is whether "
             "another state can mimic it.",
        "c": "Yes: a tilt α leaks −g·α into the velocity rate, exactly what a bias b = g·α adds, so "
             "position and velocity fixes see only b − g·α; the direction (α, b) = (1, g) is "
             "unobservable, and only a change of attitude (a turn) separates them.",
        "d": "The fixes are white and unbiased; the filter's trouble is not their noise but what the "
             "model lets them see.",
    }, "c")


@_problem("pr-kf-first-fix", "09c_kalman_lesson", 2, "numeric", "the position after the first fix",
          {"prior_m": 10.0, "prior_v_m_s": 0.5, "fix_m": 5.0, "fix_v_m_s": 0.05, "h_s": 1.0})
def _kf_first_fix():
    import numpy as np
    from ..specification import kalman_steps as KF
    from ..theory import kalman_channel as TK
    d = DATA["pr-kf-first-fix"]
    p = _params()
    Phi_f, _ = TK.numeric_discrete()
    Phi = np.array(Phi_f(d["h_s"], p.gravity, p.radius), dtype=float)
    P0 = np.diag([d["prior_m"] ** 2, d["prior_v_m_s"] ** 2, 0.0, 0.0])
    x, P = KF.predict(np.zeros(4), P0, Phi, np.zeros((4, 4)))
    H = np.array(TK.measurement(), dtype=float)
    _, P, _ = KF.update(x, P, np.zeros(2), H, np.diag([d["fix_m"] ** 2, d["fix_v_m_s"] ** 2]))
    return Number(float(np.sqrt(P[0, 0])), "m", 0.005, "rounding")


@_problem("pr-kf-mc", "09c_kalman_lesson", 2, "simulation", "the lesson's filter, run by you",
          {"runs": 200, "minutes": 10.0, "fix_m": 3.0, "fix_v_m_s": 0.05, "p0_m": 5.0,
           "v0_m_s": 0.1, "tilt0_deg": 0.02, "bias0_ug": 50.0, "N_a": 2e-4, "N_w": 3e-6})
def _kf_mc():
    from ..specification import kalman_steps as KF
    d = DATA["pr-kf-mc"]
    run = KF.one_channel(_params(), d["minutes"] * 60, 1.0, d["fix_m"], d["fix_v_m_s"],
                         (d["p0_m"], d["v0_m_s"], math.radians(d["tilt0_deg"]), d["bias0_ug"] * MICRO_G),
                         N_a=d["N_a"], N_w=d["N_w"])
    # a sample σ of 200 zero-mean errors lies within ±15 % of σ with a probability above 99 %
    return Number(float(run.sigma[-1, 1]), "m/s", 0.15, "the sampling error of your runs")


@_problem("pr-kf-q-gyro", "09c_kalman_lesson", 3, "derivation", "the gyro noise in one step's position")
def _kf_q_gyro():
    from ..theory import kalman_channel as TK
    _, Q = TK.discrete_model()
    series = sp.expand(sp.series(Q[0, 0], TK.h, 0, 6).removeO())
    gyro = series.coeff(TK.N_w, 2) * TK.N_w ** 2                # the part N_ω adds, leading order
    assert gyro != 0 and sp.degree(gyro, TK.h) == 5
    return Formula(sp.simplify(gyro), symbols=_lesson_symbols(), units=_LESSON_UNITS)


@_problem("pr-kf-steady", "09c_kalman_lesson", 3, "conceptual", "what a steady acceleration hides")
def _kf_steady():
    return Choice({
        "a": "The heading is seen as soon as the specific force has a horizontal part, but one "
             "direction of ψ stays hidden while f is constant.",
        "b": "Yes: the fixes see ψ only through −ψ × f, which is zero for ψ along f; in a steady "
             "acceleration f is tilted from the vertical, so the hidden direction is the rotation "
             "about that tilted f, and only a change of direction of f (a turn after a straight leg) "
             "reveals everything.",
        "c": "The tilts are seen through −g·ψ in every flight; the question is about the one "
             "direction of ψ that −ψ × f cannot see.",
        "d": "The rank of the observability matrix is one short in a steady acceleration too: "
             "something stays hidden.",
    }, "b")


# ---------------------------------------------------------------- the shipped keys
# (derivations/generated/answer_keys.json, written by derivations.book.answer_keys;
# read here, so that problems does not import the module that imports it)

#: the shipped answer keys
TARGET = Path(__file__).resolve().parents[1] / "generated" / "answer_keys.json"

_NAMESPACE = None


def _eval(text: str):
    """The expression of our own ``srepr`` text (SymPy's constructors only)."""
    global _NAMESPACE
    if _NAMESPACE is None:
        _NAMESPACE = {name: getattr(sp, name) for name in dir(sp) if not name.startswith("_")}
        _NAMESPACE["__builtins__"] = {}
    return eval(text, _NAMESPACE)   # noqa: S307  (our generated file, SymPy names only)


def decode(d: dict):
    """The key of :func:`encode`'s data."""
    if d["type"] == "formula":
        return Formula(_eval(d["expected"]), dict(d["units"]),
                         {_eval(a): _eval(b) for a, b in d["definitions"]},
                         {n: _eval(s) for n, s in d["symbols"].items()})
    if d["type"] == "number":
        return Number(d["value"], d["unit"], d["rel_tol"], d["why"], d["abs_tol"])
    return Choice(dict(d["options"]), d["correct"])


def _data_text(label) -> str:
    return json.dumps(DATA[label], sort_keys=True)


def inputs_hash() -> str:
    """sha256 of the files a key may read: the parameter file in force and the products file."""
    import hashlib
    from ..specification import params, products
    h = hashlib.sha256()
    for path in (params.parameter_file(), products.DEFAULT_FILE):
        try:
            h.update(Path(path).read_bytes())
        except OSError:
            h.update(b"missing")
        h.update(b"\0")
    return h.hexdigest()


_SHIPPED = None


def shipped() -> dict:
    """``{label: key}`` of the committed file, for the entries whose data are current."""
    global _SHIPPED
    if _SHIPPED is None:
        try:
            raw = json.loads(TARGET.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            raw = {}
        if raw.get("_inputs") != inputs_hash():        # another parameter or products file
            raw = {}
        _SHIPPED = {label: e["key"] for label, e in raw.items()
                    if label in PROBLEMS and e.get("data") == _data_text(label)}
    return _SHIPPED
