"""Verification of every single-error bound by two independent checks, and of the envelope.

The closed-form bounds of Tables 1-2 (:func:`spec.single_bound`, at the parameter file's
horizon): :func:`linear_check` (the linear Schuler channel integrated by ``solve_ivp``
against the closed form; the forcing from :func:`forcing_per_unit`) and
:func:`strapdown_check` (pyins' nonlinear strapdown simulation, every axis of the row at
the bound with the worst signs, one combined run; the flight from :func:`trajectory_row`);
both for every row (:func:`verify_all`, :func:`summary_table`, :func:`plot_row`). The
envelope's bounds (:func:`spec.bound`) in the same simulation: a row on its governing
flight (:func:`governing_check`, :func:`initial_check`, :func:`governing_table`), every row
on each verification flight (:func:`check_flight`, :func:`verify_envelope`,
:func:`flights_table`, :func:`plot_envelope`), every error at once at its allocated limit
(:func:`joint_check`); the CLI JSON (:func:`json_extra`, :func:`initial_json_extra`,
:func:`joint_json`).

Key facts: bounds SI (rad/s, 1, rad, m/s², and rad, m/s for the errors at the loss);
results are ratios peak |δp| / δr [1], verified when at most 1, and times [s] from the loss
of GNSS. The table's checks always fly the **180° turn** the tables are derived for
(:data:`TABLE_TURN`), whatever ``turn_angle`` says. Windows: the gyro drift over the
outage; "worst" up to the end of the manoeuvre + T_S/2 + 120 s (:data:`MARGIN`); "outage"
up to the end of the manoeuvre + outage (the envelope's checks: up to the outage). The IMU
interval is :data:`DEFAULT_DT` s. Results are cached in the process and on disk by the
parameter values. Nothing here prints (but the progress line of :mod:`derivations.common.progress`
when it is on); pyins' pandas warnings are silenced.

The method in detail: docs/modules/verification_checks.md.
"""
from __future__ import annotations

import dataclasses
import warnings
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import sympy as sp

from ..common.cache import disk_cache
from ..specification import spec
from ..specification.limits import SIMULATION_DT
from ..specification.params import Parameters
from ..theory import symbols as S

ROW_KEYS = spec.ROW_KEYS
#: spec key -> row number of :data:`derivations.simulation.strapdown.ROWS`
STRAPDOWN_ROW = {"gyro.drift": 1, "gyro.scale_factor": 2, "gyro.misalignment": 3,
                 "accel.bias": 4, "accel.scale_factor": 5, "accel.misalignment": 6}
#: the turn the tables are derived for (and verified with)
TABLE_TURN = np.pi
MARGIN = 120.0
DEFAULT_DT = SIMULATION_DT
RTOL = 1e-10


# --------------------------------------------------------------------------
# 1. the linear model, numerically
# --------------------------------------------------------------------------

@dataclass
class LinearCheck:
    key: str
    bound: float                 # b [SI]
    forcing: dict                # v0 [m/s], alpha_0 [rad], Delta_alpha [rad], delta_a, delta_omega
    max_abs_diff: float          # max |δr_ode − δr_closed| [m] on the grid
    peak: float                  # max |δr_closed| on the grid [m]
    series: pd.DataFrame         # time [s] -> closed, ode [m] (|δr|)

    @property
    def relative_diff(self) -> float:
        return float(self.max_abs_diff / self.peak)


@lru_cache(maxsize=None)
def _rhs():
    """d/dt (δv, α, δr) as a numpy function, lambdified from the derived model."""
    from ..theory.channel import kinematic_model
    dv_rate, alpha_rate = kinematic_model()
    V, A = sp.symbols("V A", real=True)
    state = {S.dv(S.t): V, S.alpha(S.t): A}
    f = sp.lambdify((V, A, S.da, S.dw, S.R, S.g),
                    [dv_rate.subs(state), alpha_rate.subs(state), V], "numpy")
    return f


def forcing_per_unit(key: str):
    """The row's forcing of the channel per unit error magnitude, as SymPy.

    Taken from the derivation (``bounds.rows()[key].forcing``, built there from
    the manoeuvre models of :mod:`derivations.theory.turn` and
    :mod:`derivations.theory.sensor_models`), so the mathematics lives in one place:
    ``(kind, coefficient)`` with kind ``'drift'`` (δω = c·b), ``'tilt'``
    (Δα = c·b) or ``'velocity'`` (δv(0) = c·b). What this module checks
    independently is the channel's response to it: the ODE integration against
    the closed form. 180° turn.

    Parameters
    ----------
    key : str
        One of the six sensor rows (:data:`ROW_KEYS`): "gyro.drift", "gyro.scale_factor",
        "gyro.misalignment", "accel.bias", "accel.scale_factor", "accel.misalignment".

    Returns
    -------
    tuple
        ``(kind, coefficient)``: kind "drift", "tilt" or "velocity"; the coefficient c a
        SymPy expression in the symbols of :mod:`derivations.theory.symbols` (R, g, the bank
        γ, dV, V, t_out), δω [rad/s], Δα [rad] or δv(0) [m/s] per unit error b (SI).
    """
    from ..theory.bounds import rows
    return rows()[key].forcing


def _num(expr, p: Parameters, extra=None):
    vals = {S.R: p.radius, S.g: p.gravity, S.gamma: p.bank, S.dV: abs(p.delta_v),
            S.V: p.speed, S.t_out: p.outage}
    vals.update(extra or {})
    return sp.sympify(expr).subs(vals)


def linear_check(key: str, p: Parameters, bound: float | None = None,
                 points: int = 1201, alpha_0: float = 1e-4, rtol: float = RTOL
                 ) -> LinearCheck:
    """Integrate the linear channel with the row's forcing and compare.

    The ODE is integrated with ``solve_ivp`` (DOP853, ``rtol``) over one
    Schuler period (or the outage, if longer) from the manoeuvre (t = 0).
    Tilt-step rows start from a levelling-balanced state with an arbitrary
    initial tilt ``alpha_0`` (δa = g·α0), which the closed form must not
    depend on. Returns the maximum absolute difference of δr and both series
    (|δr|, metres).

    Parameters
    ----------
    key : str
        One of the six sensor rows (:data:`ROW_KEYS`): "gyro.drift", "gyro.scale_factor",
        "gyro.misalignment", "accel.bias", "accel.scale_factor", "accel.misalignment".
    p : Parameters
        The frozen parameter set (SI units).
    bound : float or None
        The error magnitude b, SI ([rad/s], [1], [rad], [m/s²]); None: the closed-form
        bound :func:`spec.single_bound` at ``p.horizon``.
    points : int
        The number of points of the comparison grid over [0, t_end].
    alpha_0 : float
        The initial tilt of the levelling-balanced state of a tilt-step row [rad].
    rtol : float
        The relative tolerance of ``solve_ivp`` (the absolute ones are fixed: 1e-14 m/s,
        1e-18 rad, 1e-12 m).

    Returns
    -------
    LinearCheck
        ``key``; ``bound`` b [SI]; ``forcing``: ``delta_omega`` [rad/s] (drift), or
        ``alpha_0``, ``Delta_alpha`` [rad] and ``delta_a`` [m/s²] (tilt), or ``v0`` [m/s]
        (velocity); ``max_abs_diff``: max |δr_ode − δr_closed| on the grid [m] (the ODE's
        sign matched to the closed form's); ``peak``: max |δr_closed| [m]; ``series``: a
        DataFrame indexed by time [s from the manoeuvre], columns "closed", "ode" (|δr|
        [m]); ``relative_diff`` = max_abs_diff / peak [1].

    Raises
    ------
    RuntimeError
        When ``solve_ivp`` fails.
    """
    from scipy.integrate import solve_ivp

    from ..theory.bounds import rows
    b = spec.single_bound(key, p) if bound is None else float(bound)
    kind, coef = forcing_per_unit(key)
    c = float(_num(coef, p))
    g, R = p.gravity, p.radius
    if kind == "drift":
        y0, da, dw = [0.0, 0.0, 0.0], 0.0, c * b
        forcing = {"delta_omega": c * b}
    elif kind == "tilt":
        y0, da, dw = [0.0, alpha_0 + c * b, 0.0], g * alpha_0, 0.0
        forcing = {"alpha_0": alpha_0, "Delta_alpha": c * b, "delta_a": g * alpha_0}
    else:
        y0, da, dw = [c * b, 0.0, 0.0], 0.0, 0.0
        forcing = {"v0": c * b}
    f = _rhs()
    t_end = max(p.schuler_period, p.outage)
    ts = np.linspace(0.0, t_end, points)
    sol = solve_ivp(lambda t, y: f(y[0], y[1], da, dw, R, g), (0.0, t_end), y0,
                    method="DOP853", t_eval=ts, rtol=rtol,
                    atol=[1e-14, 1e-18, 1e-12])
    if not sol.success:
        raise RuntimeError(f"{key}: solve_ivp failed: {sol.message}")
    dr_ode = sol.y[2]
    closed = sp.lambdify(S.t, _num(rows()[key].response, p, {S.bound: b}), "numpy")
    dr_closed = np.broadcast_to(np.asarray(closed(ts), dtype=float), ts.shape)
    # the closed form is oriented to grow positive; match the ODE's sign
    sign = 1.0 if np.dot(dr_ode, dr_closed) >= 0 else -1.0
    diff = float(np.max(np.abs(sign * dr_ode - dr_closed)))
    import pandas as pd
    series = pd.DataFrame({"closed": np.abs(dr_closed), "ode": np.abs(dr_ode)},
                          index=pd.Index(ts, name="time"))
    return LinearCheck(key, b, forcing, diff, float(np.max(np.abs(dr_closed))), series)


# --------------------------------------------------------------------------
# 2. the nonlinear strapdown simulation
# --------------------------------------------------------------------------

@dataclass
class StrapdownCheck:
    key: str
    bound: float                 # magnitude injected on every axis [SI]
    ratio: float                 # combined run: max |δr| in the window / δr
    ratio_superposed: float      # worst superposition of single-axis runs / δr
    peak_time: float             # [s] from the loss of GNSS (combined run)
    manoeuvre: tuple             # (start, end) [s]; (0, 0) for straight flight
    window: tuple                # [s]
    linearity_error: float       # max |combined − superposed| / peak
    signs: tuple
    turn_angle: float            # [rad] flown (180° for the table)
    series: pd.DataFrame         # time [s] -> combined, superposed |δr| [m]

    @property
    def peak_time_after_manoeuvre(self) -> float:
        return float(self.peak_time - self.manoeuvre[1])


def trajectory_row(key: str, p: Parameters) -> int:
    """Which characteristic trajectory verifies a row.

    The accelerometer scale factor is verified on the manoeuvre that governs
    its bound: the 180° heading turn when its velocity chord 2V exceeds the
    speed change |dV|, the speed change otherwise (as in the derivation).

    Parameters
    ----------
    key : str
        One of the six sensor rows (:data:`ROW_KEYS`): "gyro.drift", "gyro.scale_factor",
        "gyro.misalignment", "accel.bias", "accel.scale_factor", "accel.misalignment".
    p : Parameters
        The frozen parameter set (SI units): ``speed`` [m/s] and ``delta_v`` [m/s] are read.

    Returns
    -------
    int
        The row number of :data:`derivations.simulation.strapdown.ROWS` whose flight is
        flown: 1 straight flight (gyro drift), 2, 3, 4, 6 the heading turn, 5 the speed
        change; the accelerometer scale factor flies 4 (the turn) when 2V ≥ |dV|, else 5.
    """
    if key == "accel.scale_factor" and 2 * p.speed >= abs(p.delta_v):
        return STRAPDOWN_ROW["accel.bias"]          # the heading-turn flight
    return STRAPDOWN_ROW[key]


@lru_cache(maxsize=8)
def _trajectory(row: int, p: Parameters, dt: float, delta_psi: float):
    from ..simulation import strapdown as sd
    from ..simulation.trajectories import schuler_period
    # long enough for the Schuler peak of pyins' Earth, and for the outage
    ts = max(schuler_period(p.latitude, p.altitude, d) for d in ("north", "east"))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return sd.row_trajectory(
            row, speed=p.speed, altitude=p.altitude, latitude=p.latitude,
            roll_rate=p.roll_rate, acceleration=p.acceleration, bank=p.bank,
            delta_psi=delta_psi, delta_v=p.delta_v, outage=p.outage, dt=dt,
            t_before=60.0, t_after=max(ts / 2 + MARGIN, p.outage) + 30.0)


def _window(key, p, traj):
    from ..simulation import strapdown as sd
    if key == "gyro.drift":
        return "outage"
    if p.horizon == "outage":
        return (0.0, min(traj.events["manoeuvre_end"] + p.outage, traj.time[-1]))
    return sd.window_for(traj, "schuler", p.outage, MARGIN)


@lru_cache(maxsize=64)
@disk_cache
def _strapdown(key, p, dt, bound, delta_psi):
    from ..simulation import strapdown as sd
    row = STRAPDOWN_ROW[key]
    sensor, kind = sd.ROWS[row][:2]
    trow = trajectory_row(key, p)
    traj = _trajectory(trow, p, dt, delta_psi)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        wc = sd.worst_case_peak(traj, sensor, kind, bound, _window(key, p, traj),
                                p.outage, MARGIN, check_linearity=True)
    t0, t1 = wc.window
    t = traj.time
    m = (t >= t0 - 1e-9) & (t <= t1 + 1e-9)
    comb = np.hypot(*wc.combined.values.T)
    k = int(np.argmax(comb[m]))
    import pandas as pd
    series = pd.DataFrame({"combined": comb, "superposed": np.hypot(*wc.series.values.T)},
                          index=pd.Index(t, name="time"))
    ev = traj.events
    return StrapdownCheck(key, bound, float(comb[m][k] / p.delta_r), float(wc.peak / p.delta_r),
                          float(t[m][k]),
                          (float(ev.get("manoeuvre_start", 0.0)), float(ev.get("manoeuvre_end", 0.0))),
                          (float(t0), float(t1)), float(wc.linearity_error),
                          tuple(float(x) for x in wc.signs),
                          delta_psi if trow in (2, 3, 4, 6) else 0.0, series)


def strapdown_check(key: str, p: Parameters, dt: float = DEFAULT_DT,
                    bound: float | None = None, delta_psi: float = TABLE_TURN
                    ) -> StrapdownCheck:
    """Worst-case strapdown simulation of one row at ``bound`` (default: spec).

    All axes of the row at ``bound`` with the worst signs; trajectories use the
    parameter file's speed, altitude, latitude, roll rate, acceleration, bank,
    dV and outage, and the table's **180° turn** (``delta_psi``) regardless of
    ``p.turn_angle``. Returns :class:`StrapdownCheck` (``ratio`` = peak/δr of
    the combined run over the bound's window, its time and the series).
    Results are cached per (key, parameter values, dt, bound, turn) within the
    process and on disk.

    Parameters
    ----------
    key : str
        One of the six sensor rows (:data:`ROW_KEYS`): "gyro.drift", "gyro.scale_factor",
        "gyro.misalignment", "accel.bias", "accel.scale_factor", "accel.misalignment".
    p : Parameters
        The frozen parameter set (SI units): the flight, the manoeuvres, the outage [s],
        δr [m] and the horizon (the window) are read.
    dt : float
        The IMU sample interval of the strapdown runs [s] (default :data:`DEFAULT_DT`, 0.1 s).
    bound : float or None
        The magnitude injected on every axis, SI ([rad/s], [1], [rad], [m/s²]); None: the
        closed-form bound :func:`spec.single_bound` at ``p.horizon``.
    delta_psi : float
        The heading change of the turn flown [rad] (default :data:`TABLE_TURN`, π).

    Returns
    -------
    StrapdownCheck
        ``key``; ``bound`` [SI]; ``ratio``: the combined run's max horizontal |δr| over the
        window / δr [1]; ``ratio_superposed``: the worst superposition of the single-axis
        runs / δr [1]; ``peak_time`` of the combined run [s from the loss of GNSS, the start
        of the flight]; ``manoeuvre`` (start, end) [s] ((0, 0) for straight flight);
        ``window`` (t0, t1) [s]; ``linearity_error``: max |combined − superposed| / peak
        [1]; ``signs`` (±1 per axis); ``turn_angle`` flown [rad] (0 off the turn);
        ``series``: a DataFrame indexed by time [s], columns "combined", "superposed"
        (|δr| [m]); ``peak_time_after_manoeuvre`` [s].
    """
    b = spec.single_bound(key, p) if bound is None else float(bound)
    return _strapdown(key, dataclasses.replace(p, source=""), float(dt), b, float(delta_psi))


# --------------------------------------------------------------------------
# all rows
# --------------------------------------------------------------------------

@dataclass
class RowVerification:
    key: str
    paper_bound: float
    spec_bound: float
    linear: LinearCheck | None
    at_spec: StrapdownCheck
    at_paper: StrapdownCheck


def verify_all(p: Parameters, dt: float = DEFAULT_DT, linear: bool = True) -> dict:
    """Both checks for every row, at the spec bound and (strapdown) the paper's.

    The spec bound is the closed form of the row's characteristic manoeuvre
    (:func:`spec.single_bound` at ``p.horizon``); the paper's, its printed formula
    (:func:`spec.paper_bound`).

    Parameters
    ----------
    p : Parameters
        The frozen parameter set (SI units).
    dt : float
        The IMU sample interval of the strapdown runs [s] (default :data:`DEFAULT_DT`, 0.1 s).
    linear : bool
        Also run :func:`linear_check` at the spec bound.

    Returns
    -------
    dict
        ``{key: RowVerification}`` for the six rows: ``paper_bound`` and ``spec_bound``
        [SI]; ``linear`` (:class:`LinearCheck`, None without ``linear``); ``at_spec`` and
        ``at_paper`` (:class:`StrapdownCheck` at the two bounds).
    """
    out = {}
    for key in ROW_KEYS:
        out[key] = RowVerification(
            key, spec.paper_bound(key, p), spec.single_bound(key, p),
            linear_check(key, p) if linear else None,
            strapdown_check(key, p, dt),
            strapdown_check(key, p, dt, bound=spec.paper_bound(key, p)))
    return out


def summary_table(results: dict) -> pd.DataFrame:
    """Paper bound, book bound (display units), peak/δr at both, peak time.

    Parameters
    ----------
    results : dict
        ``{key: RowVerification}`` of :func:`verify_all`.

    Returns
    -------
    pandas.DataFrame
        Indexed by (sensor, error): "paper bound", "book bound" (display strings),
        "peak/δr at paper bound", "peak/δr at book bound" [1] (3 decimals), "peak time [min]"
        (from the loss of GNSS) and "after manoeuvre [min]" of the run at the book bound.
    """
    import pandas as pd
    rows = []
    for key, r in results.items():
        sensor, error = spec.LABEL[key]
        rows.append({
            "sensor": sensor, "error": error,
            "paper bound": spec.display(key, r.paper_bound),
            "book bound": spec.display(key, r.spec_bound),
            "peak/δr at paper bound": round(r.at_paper.ratio, 3),
            "peak/δr at book bound": round(r.at_spec.ratio, 3),
            "peak time [min]": round(r.at_spec.peak_time / 60, 1),
            "after manoeuvre [min]": round(r.at_spec.peak_time_after_manoeuvre / 60, 1),
        })
    return pd.DataFrame(rows).set_index(["sensor", "error"])


def json_extra(p: Parameters, dt: float = DEFAULT_DT) -> dict:
    """``{key: {"simulated_peak_ratio", "verified"}}`` (CLI JSON).

    The strapdown peak/δr of each row on its governing envelope flight at the
    single-error bound (the parameter file's horizon), every axis at the bound,
    worst signs; ``verified`` is peak/δr <= 1. Prints nothing.

    Parameters
    ----------
    p : Parameters
        The frozen parameter set (SI units).
    dt : float
        The IMU sample interval of the strapdown runs [s] (default :data:`DEFAULT_DT`, 0.1 s).

    Returns
    -------
    dict
        ``{key: {"simulated_peak_ratio", "verified"}}`` for the six sensor rows: the
        combined run's peak/δr [1] (:func:`governing_check`; None for a row no envelope
        flight excites, then ``verified`` True) and whether it is at most 1.
    """
    out = {}
    for key in ROW_KEYS:
        c = governing_check(key, p, dt=dt)
        out[key] = {"simulated_peak_ratio": c.ratio if c is not None else None,
                    "verified": bool(c is None or c.ratio <= 1.0)}
    return out


def initial_json_extra(p: Parameters, dt: float = DEFAULT_DT) -> dict:
    """Per initial-error row: the strapdown peak/δr of the row alone at its single-error
    bound on its governing flight (:func:`initial_check`), and ``verified`` (≤ 1).

    Parameters
    ----------
    p : Parameters
        The frozen parameter set (SI units).
    dt : float
        The IMU sample interval of the strapdown runs [s] (default :data:`DEFAULT_DT`, 0.1 s).

    Returns
    -------
    dict
        ``{key: {"simulated_peak_ratio", "verified"}}`` for "initial.heading" and
        "initial.velocity": peak/δr [1] in the parameter file's reading, and whether it is
        at most 1.
    """
    from ..specification import initial_errors as IE
    out = {}
    for key in IE.ROW_KEYS:
        c = initial_check(key, p, p.horizon, dt)
        out[key] = {"simulated_peak_ratio": c.ratio, "verified": bool(c.ratio <= 1.0)}
    return out


def joint_json(p: Parameters, dt: float = DEFAULT_DT) -> dict:
    """The CLI JSON's ``budget.simulated``: the unit at its allocated limits, every
    deterministic error at once with the worst joint signs, on the joint
    governing flight, in the strapdown simulation; ``verified`` when
    (|d| + k·σ) ≤ δr at every time of the window. Prints nothing.

    Parameters
    ----------
    p : Parameters
        The frozen parameter set (SI units).
    dt : float
        The IMU sample interval of the strapdown runs [s] (default :data:`DEFAULT_DT`, 0.1 s).

    Returns
    -------
    dict
        ``flight`` (words); ``peak_ratio``: max of (|d| + k·σ)/δr [1];
        ``deterministic_ratio``: max of |d|/(δr − k·σ) [1]; ``peak_time_s`` [s after the
        loss of GNSS]; ``linear_peak_ratio``: the linear model's (|d| + k·σ)/δr on the same
        flight [1]; ``verified``: ``peak_ratio`` ≤ 1 (:func:`joint_check`, the parameter
        file's reading).
    """
    j = joint_check(p, dt=dt)
    return {"flight": j.flight.describe(), "peak_ratio": j.ratio,
            "deterministic_ratio": j.deterministic_ratio, "peak_time_s": j.peak_time,
            "linear_peak_ratio": j.linear_ratio, "verified": bool(j.ratio <= 1.0)}


# --------------------------------------------------------------------------
# 3. the envelope: every single-error bound on every family of flights
# --------------------------------------------------------------------------

#: the allowed band of a single-error bound's simulated peak on its governing flight
GOVERNING_BAND = (0.90, 1.00)


@lru_cache(maxsize=64)
def _flight_trajectory(flight, p: Parameters, dt: float):
    from ..simulation import trajectories as tr
    from ..specification import envelope as E
    g = tr.gravity(p.latitude, p.altitude)
    ts = max(tr.schuler_period(p.latitude, p.altitude, d) for d in ("north", "east"))
    segs = E.segments(flight, p, g)
    d = sum(s.duration for s in segs)
    segs = segs + [tr.straight(max(ts / 2 + MARGIN + 30.0, p.outage - d + 30.0))]
    return tr.concatenate(segs, flight.speed, p.altitude, p.latitude, dt), ts


def _windows(traj, ts, p):
    t = traj.time
    end = traj.events.get("manoeuvre_end", 0.0)
    out_m = t <= p.outage + 1e-9
    return {"outage": (out_m, out_m), "worst": (out_m, t <= end + ts / 2 + MARGIN + 1e-9)}


def _reference_magnitude(key, p):
    b = spec.bound(key, p, "worst")
    return b if np.isfinite(b) else spec.single_bound(key, p, "worst")


def _component_runs(flight, p: Parameters, dt: float, keys=ROW_KEYS):
    """Every axis of each row of ``keys`` alone, at the row's reference magnitude:
    {key: (n, T, 2)} (a row's governing check flies its own axes only)."""
    return {key: _row_runs(flight, p, dt, key) for key in keys}


@lru_cache(maxsize=256)
def _row_runs(flight, p: Parameters, dt: float, key: str) -> np.ndarray:
    """Every axis of row ``key`` alone on ``flight``, one strapdown run each: (n, T, 2)."""
    from ..simulation import strapdown as sd
    from ..specification import budget
    traj, ts = _flight_trajectory(flight, p, dt)
    sensor, kind = budget.KIND[key]
    m = _reference_magnitude(key, p)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return np.stack([sd.simulate_error(traj, sensor, kind, ax, m).values
                         for ax in sd.axes_for(kind)])


#: the reference magnitudes of the initial-error runs (small: the linear regime);
#: the runs are scaled from them as the sensor rows' are
INITIAL_REFERENCE = {"initial.heading": np.radians(0.1), "initial.velocity": 0.1}


def _initial_kwargs(key: str, axis: int, value: float) -> dict:
    """pyins' start with the error of one axis of an initial-error row: the heading
    error, or the velocity error along N1 (north: the flights start north) or E1."""
    if key == "initial.heading":
        return {"initial_heading_error": value}
    return {"initial_velocity_error": (value, 0.0) if axis == 0 else (0.0, value)}


@lru_cache(maxsize=256)
def _initial_runs(flight, p: Parameters, dt: float, key: str) -> np.ndarray:
    """Every axis of an initial-error row alone on ``flight`` at its reference
    magnitude, one strapdown run each (an ideal IMU started with the error): (n, T, 2)."""
    from ..simulation import strapdown as sd
    from ..specification import initial_errors as IE
    traj, ts = _flight_trajectory(flight, p, dt)
    m = INITIAL_REFERENCE[key]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return np.stack([sd.simulate_errors(traj, [], **_initial_kwargs(key, a, m)).values
                         for a in range(len(IE.AXES[key]))])


def _initial_start(signed: list) -> dict:
    """simulate_errors' keywords for the initial errors ``signed`` ((key, axis, value))."""
    out, vel = {}, [0.0, 0.0]
    for key, axis, v in signed:
        if key == "initial.heading":
            out["initial_heading_error"] = v
        else:
            vel[axis] = v
    if any(vel):
        out["initial_velocity_error"] = tuple(vel)
    return out


@dataclass
class FlightCheck:
    flight: object               # envelope.Flight
    label: str
    ratio: dict                  # (key, horizon) -> simulated peak/δr at the single-error bound
    allocated_ratio: dict        # horizon -> every error at its allocated limit: (|d| + kσ)/δr
    linear_ratio: dict           # (key, horizon) -> the linear model's peak/δr on this flight
    deterministic_ratio: dict = None  # horizon -> |d| / (δr − kσ): the deterministic part's use


@dataclass(frozen=True)
class JointRun:
    """Every deterministic error at its allocated limit, at once, worst joint signs."""

    flight: object
    horizon: str
    ratio: float                 # max over the window of (|d(t)| + k·σ(t)) / δr
    deterministic_ratio: float   # max over the window of |d(t)| / (δr − k·σ(t))
    peak_time: float             # [s] of the joint ratio
    signs: tuple
    linear_ratio: float          # the linear model's (|d| + kσ)/δr on the same flight


def _random_radius(p: Parameters, times: np.ndarray, h: str) -> np.ndarray:
    """k·σ(t) [m] of the random rows at their allocated limits (each the fraction z
    of its single bound: z·δr·ρ(t)), held at t_out."""
    from ..specification import budget
    return budget.allocate(p, horizon=h).z * p.delta_r * budget.random_shape(p, times)


def _drift_increments(time: np.ndarray, t_out: float, drift) -> np.ndarray:
    """Gyro angle increments (n, 3) [rad] of the drift components ``drift``
    ((sensor, kind, axis, rad/s) tuples) acting up to ``t_out`` only: row i is the
    increment over (tᵢ₋₁, tᵢ], as pyins' increment IMU counts it."""
    from ..simulation import strapdown as sd
    dt = np.diff(time, prepend=time[0]) * (time <= t_out + 1e-9)
    inc = np.zeros((len(time), 3))
    for _, _, ax, value in drift:
        inc[:, sd._AX[ax]] += value * dt
    return inc


def _joint(flight, p: Parameters, h: str, dt: float) -> JointRun:
    """:class:`JointRun` of one flight: the signs from the superposed single-axis
    strapdown runs (the exact worst direction, :func:`budget.support`, at the
    worst time), then one run with every component injected at once."""
    from ..simulation import strapdown as sd
    from ..specification import budget
    from ..specification import envelope as E
    from ..specification import initial_errors as IE
    traj, ts = _flight_trajectory(flight, p, dt)
    runs = _component_runs(flight, p, dt)
    mask = _windows(traj, ts, p)[h][1]
    t = traj.time[mask]
    comps = [(key, ax) for key in ROW_KEYS for ax in sd.axes_for(budget.KIND[key][1])]
    init = [(key, a) for key in IE.ROW_KEYS for a in range(len(IE.AXES[key]))]
    mags = budget.bounds(p, horizon=h)
    mags = {k: (mags[k] if np.isfinite(mags[k]) else 0.0) for k in budget.KEYS}
    # the unit's errors, and the outage started with the errors left at the loss at
    # their allocated values (each axis one strapdown run, scaled)
    C = np.concatenate([runs[k] * (mags[k] / _reference_magnitude(k, p)) for k in ROW_KEYS]
                       + [_initial_runs(flight, p, dt, k) * (mags[k] / INITIAL_REFERENCE[k])
                          for k in IE.ROW_KEYS])
    drift = slice(0, runs["gyro.drift"].shape[0])
    if h == "worst":                  # the paper's reading: the drift is taken at t_out
        C[drift] = budget._held(C[drift], traj.time, p.outage)
    C = C[:, mask]
    ksig = _random_radius(p, t, h)
    g, u, s = budget.support(C)
    j = int(np.argmax(g + ksig))
    signs = s[:, j]
    inj = [(budget.KIND[k][0], budget.KIND[k][1], ax, si * mags[k]) for (k, ax), si in zip(comps, signs)]
    start = _initial_start([(k, a, si * mags[k]) for (k, a), si in zip(init, signs[len(comps):])])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        if h == "worst":
            # the paper's reading takes the drift's error at t_out: the drift acts
            # within the outage only (a constant drift left on until the Schuler
            # peak long after a short outage turns the attitude by radians, and
            # its coupling with the other errors is then no longer the linear
            # model's); its own contribution is held at its value at t_out
            inc = _drift_increments(traj.time, p.outage,
                                    [c for c, (k, _) in zip(inj, comps) if k == "gyro.drift"])
            rest = [c for c, (k, _) in zip(inj, comps) if k != "gyro.drift"]
            A = sd.simulate_errors(traj, rest, extra=(inc, None), **start).values
            D = sd.simulate_errors(traj, [], extra=(inc, None)).values
            A = A - D + budget._held(D, traj.time, p.outage)
        else:
            A = sd.simulate_errors(traj, inj, **start).values
    d = np.hypot(*A[mask].T)
    total = (d + ksig) / p.delta_r
    k = int(np.argmax(total))
    lin = budget.terms(flight, p, h)
    a = budget.allocate(p, horizon=h)
    lg = lin.load(np.asarray(a.x), a.z)[0].max() * (1 - p.margin)
    return JointRun(flight, h, float(total[k]), float(np.max(d / (p.delta_r - ksig))), float(t[k]),
                    tuple(float(x) for x in signs), float(lg))


def joint_check(p: Parameters, horizon: str | None = None, dt: float = DEFAULT_DT) -> JointRun:
    """The unit at its allocated limits on the joint governing flight (cached on disk).

    Every deterministic error (the six sensor rows, every axis, and the heading and
    velocity errors at the loss) at its allocated limit (:func:`budget.bounds`) with the
    worst joint signs (the superposed single-axis runs, :func:`budget.support`, at the
    worst time), in one all-at-once strapdown run, plus k·σ(t) of the random rows at their
    allocated limits. In the worst reading the drift acts within the outage only and its
    own part is held at its value at t_out.

    Parameters
    ----------
    p : Parameters
        The frozen parameter set (SI units).
    horizon : str or None
        The reading of "within δr": "outage" or "worst"; None: ``p.horizon``.
    dt : float
        The IMU sample interval of the strapdown runs [s] (default :data:`DEFAULT_DT`, 0.1 s).

    Returns
    -------
    JointRun
        ``flight`` (envelope.Flight, :func:`budget.allocate`'s governing one), ``horizon``;
        ``ratio``: max over the window of (|d(t)| + k·σ(t))/δr [1];
        ``deterministic_ratio``: max of |d(t)|/(δr − k·σ(t)) [1]; ``peak_time`` [s after
        the loss of GNSS]; ``signs`` (±1: the 24 sensor axes, then the heading and the N1,
        E1 velocity); ``linear_ratio``: the linear model's (|d| + k·σ)/δr [1].
    """
    from dataclasses import replace
    return _joint_disk(replace(p, source=""), horizon or p.horizon, float(dt))


@disk_cache
def _joint_disk(p: Parameters, h: str, dt: float) -> JointRun:
    from ..specification import budget
    return _joint(budget.allocate(p, horizon=h).governing, p, h, dt)


def check_flight(flight, label: str, p: Parameters, dt: float = DEFAULT_DT,
                 allocated: bool = True) -> FlightCheck:
    """Every row at its single-error bound on one flight, worst signs (superposition
    of the single-axis strapdown runs), both horizons; optionally every error at
    once at its allocated limit, in the parameter file's reading (:func:`_joint`,
    one all-at-once run).

    Parameters
    ----------
    flight : envelope.Flight
        The flight flown (from the loss of GNSS).
    label : str
        Why it is flown (kept in the result).
    p : Parameters
        The frozen parameter set (SI units).
    dt : float
        The IMU sample interval of the strapdown runs [s] (default :data:`DEFAULT_DT`, 0.1 s).
    allocated : bool
        Also fly every error at once at its allocated limit (:func:`_joint`).

    Returns
    -------
    FlightCheck
        ``flight``, ``label``; ``ratio`` {(key, horizon): simulated peak/δr of the row alone
        at its single-error bound :func:`spec.bound`, the worst superposition of its
        single-axis runs} [1] (rows the envelope does not excite left out); ``linear_ratio`` the same in the linear model [1]; ``allocated_ratio``
        {p.horizon: (|d| + k·σ)/δr} and ``deterministic_ratio`` {p.horizon:
        |d|/(δr − k·σ)} [1] (empty without ``allocated``).
    """
    from ..specification import envelope as E
    traj, ts = _flight_trajectory(flight, p, dt)
    runs = _component_runs(flight, p, dt)
    win = _windows(traj, ts, p)
    lin = E.response(flight, p)
    lmask = lin.masks(p)
    ratio, lratio, alloc, det = {}, {}, {}, {}
    for key in ROW_KEYS:
        col = 0 if key == "gyro.drift" else 1
        for h in E.HORIZONS:
            b = spec.bound(key, p, h)
            if not np.isfinite(b):
                continue
            scale = b / _reference_magnitude(key, p)
            ratio[(key, h)] = E._peaks(runs[key], {"m": win[h][col]})["m"][0] * scale / p.delta_r
            lratio[(key, h)] = E._peaks(lin.rows[key], {"m": lmask[h][col]})["m"][0] * b / p.delta_r
    if allocated:
        j = _joint(flight, p, p.horizon, dt)
        alloc[p.horizon], det[p.horizon] = j.ratio, j.deterministic_ratio
    return FlightCheck(flight, label, ratio, alloc, lratio, det)


@dataclass
class GoverningCheck:
    key: str
    horizon: str
    flight: object
    bound: float
    ratio: float                 # all axes injected at once, worst signs: peak/δr
    ratio_superposed: float
    linear_ratio: float          # the linear model on the same flight: (1 − margin) by construction

    @property
    def in_band(self) -> bool:
        lo, hi = GOVERNING_BAND
        return lo <= self.ratio <= hi


def governing_check(key: str, p: Parameters, horizon: str | None = None,
                    dt: float = DEFAULT_DT) -> GoverningCheck | None:
    """The single-error bound on its governing flight: all axes at once, worst signs.

    Cached in the process and on disk (:mod:`derivations.common.cache`), keyed by
    the values it depends on (not the file's name, the allocation or the random
    rows: :func:`derivations.specification.envelope.without_unread`).

    Parameters
    ----------
    key : str
        One of the six sensor rows (:data:`ROW_KEYS`): "gyro.drift", "gyro.scale_factor",
        "gyro.misalignment", "accel.bias", "accel.scale_factor", "accel.misalignment".
    p : Parameters
        The frozen parameter set (SI units).
    horizon : str or None
        The reading of "within δr": "outage" or "worst"; None: ``p.horizon``.
    dt : float
        The IMU sample interval of the strapdown runs [s] (default :data:`DEFAULT_DT`, 0.1 s).

    Returns
    -------
    GoverningCheck or None
        ``key``, ``horizon``, ``flight`` (envelope.Flight), ``bound`` (the envelope's
        single-error bound, SI); ``ratio``: the combined run's peak/δr [1];
        ``ratio_superposed``: the worst superposition's [1]; ``linear_ratio``: the linear
        model's, (1 − margin) by construction [1]; ``in_band``: ``ratio`` within
        :data:`GOVERNING_BAND`. None when no envelope flight excites the row.
    """
    from ..specification import envelope as E
    return _governing(key, E.without_unread(p), horizon or p.horizon, float(dt))


@lru_cache(maxsize=64)
def _governing(key, p, h, dt):
    return _governing_disk(key, p, h, dt)


@disk_cache
def _governing_disk(key: str, p: Parameters, h: str, dt: float) -> GoverningCheck | None:
    from ..common import progress
    from ..simulation import strapdown as sd
    progress.show(f"strapdown verification: {key} on its governing flight ({h} reading)")
    from ..specification import budget
    from ..specification import envelope as E
    rb = E.envelope_bounds(p)[(key, h)]
    if rb.governing is None:
        return None
    traj, ts = _flight_trajectory(rb.governing, p, dt)
    runs = _component_runs(rb.governing, p, dt, (key,))
    col = 0 if key == "gyro.drift" else 1
    mask = _windows(traj, ts, p)[h][col]
    scale = rb.bound / _reference_magnitude(key, p)
    sup, signs, _ = E._peaks(runs[key], {"m": mask})["m"]
    sensor, kind = budget.KIND[key]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        comb = sd.simulate_errors(traj, [(sensor, kind, ax, s * rb.bound)
                                         for ax, s in zip(sd.axes_for(kind), signs)]).values
    ratio = float(np.max(np.hypot(*comb[mask].T)) / p.delta_r)
    return GoverningCheck(key, h, rb.governing, rb.bound, ratio, sup * scale / p.delta_r,
                          rb.peak_per_unit * rb.bound / p.delta_r)


def initial_check(key: str, p: Parameters, horizon: str | None = None,
                  dt: float = DEFAULT_DT) -> GoverningCheck:
    """An initial-error row at its single-error bound on its governing flight, every
    axis at once with the worst signs, in pyins' strapdown integrator (cached).

    Parameters
    ----------
    key : str
        "initial.heading" (one axis [rad]) or "initial.velocity" (the N1 and E1 axes [m/s]).
    p : Parameters
        The frozen parameter set (SI units).
    horizon : str or None
        The reading of "within δr": "outage" or "worst"; None: ``p.horizon``.
    dt : float
        The IMU sample interval of the strapdown runs [s] (default :data:`DEFAULT_DT`, 0.1 s).

    Returns
    -------
    GoverningCheck
        As :func:`governing_check`'s, ``bound`` the row's envelope bound (heading [rad],
        velocity [m/s]).
    """
    from ..specification import envelope as E
    return _initial_disk(key, E.without_unread(p), horizon or p.horizon, float(dt))


@disk_cache
def _initial_disk(key: str, p: Parameters, h: str, dt: float) -> GoverningCheck:
    from ..common import progress
    from ..simulation import strapdown as sd
    from ..specification import initial_errors as IE
    progress.show(f"strapdown verification: {key} on its governing flight ({h} reading)")
    ib = IE.envelope_bounds(p)[(key, h)]
    traj, ts = _flight_trajectory(ib.governing, p, dt)
    runs = _initial_runs(ib.governing, p, dt, key)
    mask = _windows(traj, ts, p)[h][1]
    from ..specification import envelope as E
    sup, signs, _ = E._peaks(runs, {"m": mask})["m"]
    start = _initial_start([(key, a, s * ib.bound) for a, s in enumerate(signs)])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        comb = sd.simulate_errors(traj, [], **start).values
    ratio = float(np.max(np.hypot(*comb[mask].T)) / p.delta_r)
    return GoverningCheck(key, h, ib.governing, ib.bound, ratio,
                          sup * ib.bound / INITIAL_REFERENCE[key] / p.delta_r,
                          ib.peak_per_unit * ib.bound / p.delta_r)


def verify_envelope(p: Parameters, dt: float = DEFAULT_DT, allocated: bool = True) -> list:
    """:func:`check_flight` on every flight of
    :func:`derivations.specification.envelope.verification_flights`
    (cached on disk, :mod:`derivations.common.cache`, keyed by the parameter values).

    Parameters
    ----------
    p : Parameters
        The frozen parameter set (SI units).
    dt : float
        The IMU sample interval of the strapdown runs [s] (default :data:`DEFAULT_DT`, 0.1 s).
    allocated : bool
        Also fly every error at once at its allocated limit on each flight.

    Returns
    -------
    list
        Of :class:`FlightCheck`, one per verification flight, in their order.
    """
    from dataclasses import replace
    return _verify_envelope(replace(p, source=""), float(dt), bool(allocated))


@disk_cache
def _verify_envelope(p: Parameters, dt: float, allocated: bool) -> list:
    from ..specification import envelope as E
    return [check_flight(f, label, p, dt, allocated) for f, label in E.verification_flights(p)]


def governing_table(p: Parameters, dt: float = DEFAULT_DT) -> pd.DataFrame:
    """Each row's single-error bound on its governing flight, both horizons.

    Parameters
    ----------
    p : Parameters
        The frozen parameter set (SI units).
    dt : float
        The IMU sample interval of the strapdown runs [s] (default :data:`DEFAULT_DT`, 0.1 s).

    Returns
    -------
    pandas.DataFrame
        Indexed by (requirement, reading): "single-error bound" (display string),
        "governing flight" (words), "linear model / δr" and "strapdown / δr" [1] (strings,
        3 decimals), "in the band 0.90 to 1.00" ("yes" or "NO"); a row no flight excites
        in a reading is left out.
    """
    import pandas as pd
    from ..specification import envelope as E
    rows = []
    for key in ROW_KEYS:
        for h in E.HORIZONS:
            c = governing_check(key, p, h, dt)
            if c is None:
                continue
            sensor, error = spec.LABEL[key]
            rows.append({"requirement": f"{sensor} {error}", "reading": h,
                         "single-error bound": spec.display(key, c.bound),
                         "governing flight": c.flight.describe(),
                         "linear model / δr": f"{c.linear_ratio:.3f}",
                         "strapdown / δr": f"{c.ratio:.3f}",
                         "in the band 0.90 to 1.00": "yes" if c.in_band else "NO"})
    return pd.DataFrame(rows).set_index(["requirement", "reading"])


def flights_table(checks: list) -> pd.DataFrame:
    """Per verification flight: the largest row peak/δr and the allocated one, per horizon.

    Parameters
    ----------
    checks : list
        Of :class:`FlightCheck` (:func:`verify_envelope`).

    Returns
    -------
    pandas.DataFrame
        Indexed by the flight (words): "why" (its label), "largest row alone / δr (worst)"
        and "(outage)", and "every error at its limit / δr (h)" where computed [1] (strings,
        3 decimals).
    """
    import pandas as pd
    rows = []
    for c in checks:
        r = {"flight": c.flight.describe(), "why": c.label}
        for h in ("worst", "outage"):
            r[f"largest row alone / δr ({h})"] = f"{max(v for (k, hh), v in c.ratio.items() if hh == h):.3f}"
            if h in c.allocated_ratio:
                r[f"every error at its limit / δr ({h})"] = f"{c.allocated_ratio[h]:.3f}"
        rows.append(r)
    return pd.DataFrame(rows).set_index("flight")


def plot_envelope(checks: list, p: Parameters):
    """Simulated peak/δr of every row alone at its single-error bound on every
    verification flight (dots), both readings, and of the unit with every error
    at its allocated limit, (|d| + k·σ)/δr (crosses), in the file's reading.

    Parameters
    ----------
    checks : list
        Of :class:`FlightCheck` (:func:`verify_envelope`), one abscissa each.
    p : Parameters
        The frozen parameter set (SI units); not read.

    Returns
    -------
    matplotlib.figure.Figure
        One panel per reading: peak |δp| / δr [1] per flight, the line 1 and
        :data:`GOVERNING_BAND`.
    """
    import matplotlib.pyplot as plt

    from ..specification import envelope as E
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8), sharey=True)
    colors = dict(zip(ROW_KEYS, plt.rcParams["axes.prop_cycle"].by_key()["color"]))
    for ax, h in zip(axes, E.HORIZONS):
        for i, c in enumerate(checks):
            for key in ROW_KEYS:
                if (key, h) in c.ratio:
                    ax.plot(i, c.ratio[(key, h)], "o", ms=4, color=colors[key],
                            label=key if i == 0 else None)
            if h in c.allocated_ratio:
                ax.plot(i, c.allocated_ratio[h], "kx", ms=5, label="every error at its limit" if i == 0 else None)
        ax.axhline(1.0, color="tab:red", ls="--", lw=1)
        ax.axhspan(*GOVERNING_BAND, color="tab:green", alpha=0.08)
        ax.set_title(f"reading: {h}", fontsize=10)
        ax.set_xlabel("verification flight (see the table)")
        ax.grid(True, alpha=0.3)
    axes[0].set_ylabel("simulated peak |δp| / δr")
    axes[1].legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    return fig


def plot_row(r: RowVerification, p: Parameters):
    """|δr|(t): closed form, solve_ivp and the strapdown run at the book bound.

    The linear model's time is measured from the (instantaneous) manoeuvre;
    the strapdown run's from the middle of its manoeuvre (the loss of GNSS for
    the drift). δr is dashed.

    Parameters
    ----------
    r : RowVerification
        One row of :func:`verify_all`.
    p : Parameters
        The frozen parameter set (SI units): δr [m] is read.

    Returns
    -------
    matplotlib.figure.Figure
        |δp| [km] against the time since the manoeuvre (the loss of GNSS for the drift)
        [min].
    """
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 3.4))
    sd = r.at_spec
    t_ref = 0.5 * (sd.manoeuvre[0] + sd.manoeuvre[1])
    t1 = sd.window[1]
    m = (sd.series.index >= t_ref) & (sd.series.index <= t1)
    ax.plot((sd.series.index[m] - t_ref) / 60, sd.series["combined"].values[m] / 1e3,
            color="tab:orange", lw=2.5, label="strapdown simulation (pyins)")
    if r.linear is not None:
        lin = r.linear.series
        ml = lin.index <= t1 - t_ref
        ax.plot(lin.index[ml] / 60, lin["closed"].values[ml] / 1e3, color="tab:blue",
                lw=1.2, label="closed form")
        ax.plot(lin.index[ml][::25] / 60, lin["ode"].values[ml][::25] / 1e3, "k.", ms=4,
                label="solve_ivp")
    ax.axhline(p.delta_r / 1e3, color="tab:red", ls="--", lw=1, label="δr")
    if r.key == "gyro.drift":
        ax.set_xlabel("time since the loss of GNSS [min]")
    else:
        ax.set_xlabel("time since the manoeuvre [min]")
    ax.set_ylabel("|δp| [km]")
    ax.set_title(f"{r.key} at the book bound {spec.display(r.key, r.spec_bound)}")
    ax.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    return fig
