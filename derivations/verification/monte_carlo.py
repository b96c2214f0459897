"""The random rows verified by Monte Carlo runs of the pyins strapdown integrator.

For one random row at a value (default its bound), :func:`monte_carlo` samples
σ(t) of the horizontal error over many runs of the full nonlinear integrator
and puts a chi-square interval on it, against the derived σ_r(t) of
:mod:`derivations.specification.random_rows`.
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..common.cache import disk_cache
from ..specification.params import Parameters
from ..specification.random_rows import ROWS, bound, correlation_time, display, unit_sigma

# --------------------------------------------------------------------------
# Monte Carlo in pyins
# --------------------------------------------------------------------------

@dataclass
class MonteCarlo:
    key: str
    value: float                 # injected parameter, SI
    runs: int
    time: np.ndarray             # [s]
    sigma: np.ndarray            # sampled σ of (north, east) [m], shape (n, 2)
    derived: np.ndarray          # derived σ_r(t) [m]
    confidence: float            # simultaneous level over the check times and both axes
    check_times: np.ndarray
    lower: np.ndarray            # interval on σ at the check times, (m, 2)
    upper: np.ndarray
    band_lower: np.ndarray       # pointwise 95 % interval over all times, (n, 2)
    band_upper: np.ndarray

    @property
    def derived_at_checks(self) -> np.ndarray:
        return np.interp(self.check_times, self.time, self.derived)

    @property
    def inside(self) -> bool:
        d = self.derived_at_checks[:, None]
        return bool(np.all((self.lower <= d) & (d <= self.upper)))


def _sigma_interval(s2, n, level):
    """Chi-square interval on σ from a zero-mean sample variance s2 of n runs."""
    from scipy.stats import chi2
    a = 1 - level
    return np.sqrt(n * s2 / chi2.ppf(1 - a / 2, n)), np.sqrt(n * s2 / chi2.ppf(a / 2, n))


@lru_cache(maxsize=4)
def _flight(p: Parameters, dt: float):
    from pyins.strapdown import compute_increments_from_imu

    from ..simulation import strapdown as sd
    from ..simulation import trajectories as tr
    traj = tr.straight_level_flight(p.outage, p.speed, p.altitude, p.latitude, dt)
    truth, imu = sd.ideal_imu(traj)
    ref = sd._reference(traj, "increment")
    return traj, truth, imu, ref, compute_increments_from_imu


def monte_carlo(key: str, p: Parameters, runs: int = 400, value: float | None = None,
                dt: float = 0.5, seed: int = 12, confidence: float = 0.95,
                check_every: float = 60.0) -> MonteCarlo:
    """Sample σ(t) of the pyins horizontal error for one random row, against σ_r(t).

    Straight level flight over the outage, heading north, every axis of the row's sensor
    carrying an independent process of parameter ``value``, each run integrated by pyins
    and taken relative to the error-free run (:func:`_monte_carlo` states the method).
    Cached on disk (:mod:`derivations.common.cache`): the runs are drawn from ``seed``, so
    the result is a function of the arguments, and the book's build, nbval and the tests
    sample it once.

    Parameters
    ----------
    key : str
        A random row of :data:`derivations.specification.random_rows.ROWS`: "gyro.arw",
        "gyro.bias_instability", "accel.vrw" or "accel.bias_instability".
    p : Parameters
        The frozen parameter set (SI units): the flight's ``speed`` [m/s], ``altitude`` [m],
        ``latitude`` [rad], the ``outage`` [s], the Earth (R, g) and the Gauss–Markov
        correlation times ``random_tau_gyro``, ``random_tau_accel`` [s] are read.
    runs : int
        The number of Monte Carlo runs.
    value : float or None
        The row's parameter on every axis, SI: the white-noise density (ARW [rad/√s], VRW
        [m/s/√s]) or the Gauss–Markov bias's stationary 1σ ([rad/s], [m/s²]); None: the
        row's single bound (:func:`derivations.specification.random_rows.bound`, over the
        outage).
    dt : float
        The IMU sample interval of the runs [s].
    seed : int
        The seed of the random generator every run is drawn from.
    confidence : float
        The simultaneous level of the intervals at the check times over both axes [1]
        (Bonferroni), 0 < confidence < 1.
    check_every : float
        The interval of the check times [s]: ``check_every``, 2·``check_every``, ... up to
        the outage.

    Returns
    -------
    MonteCarlo
        ``key``, ``value`` (SI, as injected), ``runs``; ``time`` [s since the loss of GNSS];
        ``sigma`` (n, 2): the sampled σ (root mean square over the runs) of the error along
        north and east [m]; ``derived``: the derived per-axis σ_r(t) at ``value`` [m];
        ``confidence``; ``check_times`` [s]; ``lower``, ``upper`` (m, 2): the simultaneous
        χ² interval on σ there [m]; ``band_lower``, ``band_upper`` (n, 2): the pointwise
        95 % interval at every time [m]; ``derived_at_checks`` [m] and ``inside`` (the
        derived σ within every interval).
    """
    from dataclasses import replace
    return _monte_carlo(key, replace(p, source=""), int(runs), None if value is None else float(value),
                        float(dt), int(seed), float(confidence), float(check_every))


@disk_cache
def _monte_carlo(key: str, p: Parameters, runs: int = 400, value: float | None = None,
                 dt: float = 0.5, seed: int = 12, confidence: float = 0.95,
                 check_every: float = 60.0) -> MonteCarlo:
    """Sample σ(t) of the pyins horizontal error for one random row.

    Straight level flight over the outage (parameter file's speed, altitude,
    latitude; heading north), every axis of the sensor carrying an independent
    process of parameter ``value`` (default the row's bound). White noise:
    pyins' own ``inertial_sensor.Parameters(noise=...)``. Gauss–Markov: a
    stationary sequence generated here with the exact discretisation
    b_{k+1} = e^{−dt/τ_c}·b_k + σ·√(1 − e^{−2dt/τ_c})·ξ_k, added to the
    increments as b·dt. Each run is integrated by pyins (``with_altitude=False``)
    and taken relative to the error-free reference run.

    The interval: zero-mean sample variance, n·s²/σ² ~ χ²(n); the check times
    (every ``check_every`` s) and both axes are covered simultaneously at
    ``confidence`` by Bonferroni (each interval at 1 − (1 − confidence)/m).
    """
    from pyins import transform
    from pyins.inertial_sensor import Parameters as SensorParameters
    from pyins.inertial_sensor import apply_imu_parameters
    from pyins.strapdown import Integrator
    from pyins.util import ACCEL_COLS, GYRO_COLS, LLA_COLS

    sensor, process = ROWS[key][:2]
    value = bound(key, p) if value is None else float(value)
    traj, truth, imu, ref, increments = _flight(p, float(dt))
    rng = np.random.default_rng(seed)
    time = traj.time
    n = len(time)
    cols = GYRO_COLS if sensor == "gyro" else ACCEL_COLS
    pva0 = truth.iloc[0].copy()
    err = np.empty((runs, n, 2))
    if process == "gauss_markov":
        tc = correlation_time(key, p)
        phi = math.exp(-dt / tc)
        drive = value * math.sqrt(1 - phi * phi)
    def one_run():
        if process == "white":
            noisy = SensorParameters(noise=value, rng=int(rng.integers(2 ** 31)))
            none = SensorParameters()
            gp, ap = (noisy, none) if sensor == "gyro" else (none, noisy)
            imu_err = apply_imu_parameters(imu, "increment", gp, ap)
        else:
            b = np.empty((n, 3))
            b[0] = value * rng.standard_normal(3)
            xi = rng.standard_normal((n - 1, 3))
            for j in range(1, n):
                b[j] = phi * b[j - 1] + drive * xi[j - 1]
            imu_err = imu.copy()
            imu_err[cols] = imu[cols].values + b * dt
        res = Integrator(pva0, with_altitude=False).integrate(increments(imu_err, "increment"))
        return transform.compute_lla_difference(res[LLA_COLS].values, ref)[:, :2]

    with warnings.catch_warnings():               # pyins' pandas deprecation notes
        warnings.simplefilter("ignore")
        for i in range(runs):
            err[i] = one_run()
    s2 = np.mean(err ** 2, axis=0)                 # zero-mean sample variance, (n, 2)
    sigma = np.sqrt(s2)
    checks = np.arange(check_every, p.outage + 1e-9, check_every)
    idx = np.searchsorted(time, checks)
    m = 2 * len(checks)
    lo, hi = _sigma_interval(s2[idx], runs, 1 - (1 - confidence) / m)
    blo, bhi = _sigma_interval(s2, runs, 0.95)
    derived = value * unit_sigma(key, p, time)
    return MonteCarlo(key, value, runs, np.asarray(time), sigma, derived, confidence,
                      np.asarray(time)[idx], lo, hi, blo, bhi)


def plot_monte_carlo(results):
    """Sampled σ(t) (both axes, pointwise 95 % band) against the derived σ_r(t).

    Parameters
    ----------
    results : sequence of MonteCarlo
        Up to four results of :func:`monte_carlo`, one panel each (a 2×2 grid; the check
        times' interval drawn for the north axis).

    Returns
    -------
    matplotlib.figure.Figure
        σ of δp [m] against the time since the outage began [min].
    """
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(2, 2, figsize=(9, 6), sharex=True)
    for ax, mc in zip(axes.flat, results):
        tm = mc.time / 60
        for j, (name, c) in enumerate((("north", "C0"), ("east", "C1"))):
            ax.fill_between(tm, mc.band_lower[:, j], mc.band_upper[:, j], color=c, alpha=0.2)
            ax.plot(tm, mc.sigma[:, j], color=c, lw=1, label=f"pyins, {name} ({mc.runs} runs)")
        ax.plot(tm, mc.derived, "k--", lw=1.5, label="derived σ_r(t)")
        ax.errorbar(mc.check_times / 60, 0.5 * (mc.lower[:, 0] + mc.upper[:, 0]),
                    yerr=0.5 * (mc.upper[:, 0] - mc.lower[:, 0]), fmt="none", ecolor="0.4",
                    capsize=2, lw=0.8)
        ax.set_title(f"{ROWS[mc.key][4]} at {display(mc.key, mc.value)}", fontsize=9)
        ax.set_ylabel("σ of δp [m]")
    for ax in axes[-1]:
        ax.set_xlabel("time since the outage began [min]")
    axes[0, 0].legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    return fig


# --------------------------------------------------------------------------
# the unit at its limits: random and deterministic errors together
# --------------------------------------------------------------------------

class _Quantiles:
    """What a result with the reading's quantile of |δp| over runs, its confidence
    interval (``quantile``, ``lower``, ``upper`` at ``check_times``) and ``delta_r``
    is read as."""

    @property
    def worst(self) -> int:
        return int(np.argmax(self.quantile))

    @property
    def quantile_ratio(self) -> float:
        return float(self.quantile[self.worst] / self.delta_r)

    @property
    def lower_ratio(self) -> float:
        return float(self.lower[self.worst] / self.delta_r)

    @property
    def upper_ratio(self) -> float:
        return float(self.upper[self.worst] / self.delta_r)

    @property
    def passed(self) -> bool:
        """The quantile's upper confidence limit stays within δr at every check time."""
        return bool(np.all(self.upper <= self.delta_r))


@dataclass(frozen=True)
class JointMonteCarlo(_Quantiles):
    """The reading's quantile of the horizontal error over Monte Carlo runs."""

    runs: int
    probability: float           # the reading's probability (0.95 for R95)
    confidence: float            # of the order-statistic interval
    flight: object               # envelope.Flight flown (the joint governing flight)
    check_times: np.ndarray      # [s]
    quantile: np.ndarray         # [m] the reading's quantile of |δp| at each check time
    lower: np.ndarray            # [m] its confidence interval (order statistics)
    upper: np.ndarray
    linear: np.ndarray           # [m] the linear rule |d(t)| + k·σ(t) at the check times
    delta_r: float
    deterministic: np.ndarray = None   # [m] |d(t)|: one run without noise, at the check times


def _quantile_interval(samples: np.ndarray, q: float, confidence: float):
    """The q-quantile of ``samples`` (runs, m) per column and its distribution-free
    confidence interval from order statistics (binomial ranks)."""
    from scipy.stats import binom
    n = samples.shape[0]
    s = np.sort(samples, axis=0)
    a = 1 - confidence
    lo = int(binom.ppf(a / 2, n, q))
    hi = min(int(binom.ppf(1 - a / 2, n, q)), n - 1)
    return np.quantile(samples, q, axis=0), s[max(lo - 1, 0)], s[hi]


def _gauss_markov(rng, sigma: float, tau: float, dt: float, n: int) -> np.ndarray:
    """A stationary first-order Gauss–Markov sequence (n, 3), exact discretisation
    b_{k+1} = e^{−dt/τ}·b_k + σ·√(1 − e^{−2dt/τ})·ξ_k, b_0 ~ N(0, σ²)."""
    from scipy.signal import lfilter
    phi = math.exp(-dt / tau)
    xi = rng.standard_normal((n, 3))
    xi[0] *= sigma
    xi[1:] *= sigma * math.sqrt(1 - phi * phi)
    return lfilter([1.0], [1.0, -phi], xi, axis=0)


def _outage_trajectory(flight, p: Parameters, dt: float):
    """The strapdown trajectory of ``flight`` from the loss of GNSS to the end of the
    outage (and two steps more): its manoeuvres, then straight flight."""
    from ..simulation import trajectories as tr
    from ..specification import envelope as E
    g = tr.gravity(p.latitude, p.altitude)
    segs = E.segments(flight, p, g)
    d = sum(s.duration for s in segs)
    segs = segs + [tr.straight(max(0.0, p.outage - d) + 2 * dt)]
    return tr.concatenate(segs, flight.speed, p.altitude, p.latitude, dt)


def _radial_runs(traj, runs: int, rng, draw, noise, gauss_markov, taus, dt: float) -> np.ndarray:
    """|δp|(t) of ``runs`` strapdown runs on ``traj`` (runs, n): ``draw(rng)`` gives
    each run's ``(components, start keywords)``; white noise ``noise`` (gyro,
    accel: pyins draws it) and Gauss–Markov biases of σ ``gauss_markov`` and
    correlation times ``taus`` (gyro, accel) on every axis."""
    from ..simulation import strapdown as sd
    n = len(traj.time)
    radial = np.empty((runs, n))
    with warnings.catch_warnings():               # pyins' pandas deprecation notes
        warnings.simplefilter("ignore")
        for i in range(runs):
            inj, start = draw(rng)
            extra = tuple(_gauss_markov(rng, s, tau, dt, n) * dt for s, tau in zip(gauss_markov, taus))
            r = sd.simulate_errors(traj, inj, noise=noise, extra=extra,
                                   rng=int(rng.integers(2 ** 31 - 2)), **start).values
            radial[i] = np.hypot(r[:, 0], r[:, 1])
    return radial


def joint(p: Parameters, runs: int = 400, dt: float = 0.5, seed: int = 20,
          confidence: float = 0.95, check_every: float = 30.0) -> JointMonteCarlo:
    """Monte Carlo runs of the unit at its allocated limits (cached on disk).

    On the joint governing flight, over the outage (the outage reading), every
    run flies the pyins strapdown integrator with every deterministic error at its
    allocated limit and the worst joint signs (those of the joint strapdown
    check, :func:`derivations.verification.checks.joint_check`), levelled at the
    loss of GNSS as in every run of the book, the outage started with the
    heading and velocity errors at the loss at their allocated values, plus independent random
    processes on every axis at the random rows' allocated limits: white noise
    (ARW, VRW; pyins draws it) and Gauss–Markov biases (:func:`_gauss_markov`).
    The reading's quantile of the radial error at each check time, with its
    order-statistic interval, is compared with δr; the linear rule
    (|d| + k·σ) at the same times is kept beside it.

    Parameters
    ----------
    p : Parameters
        The frozen parameter set (SI units): the envelope, δr [m], the margin, the
        allocation method, the random rows' reading and correlation times [s].
    runs : int
        The number of Monte Carlo runs.
    dt : float
        The IMU sample interval of the runs [s] (also the Gauss–Markov discretisation step).
    seed : int
        The seed of the random generator (the Gauss–Markov sequences and pyins' noise seeds).
    confidence : float
        The level of the order-statistic interval of the quantile at each check time [1],
        0 < confidence < 1 (pointwise, not simultaneous).
    check_every : float
        The interval of the check times [s after the loss of GNSS]: ``check_every``,
        2·``check_every``, ... up to the outage.

    Returns
    -------
    JointMonteCarlo
        ``runs``; ``probability``: the reading's (0.95 for R95, 0.5 for CEP; for
        "1sigma-per-axis" 1 − e^(−1/2) ≈ 0.393, P(ρ ≤ σ) of a circular 2-D Gaussian) [1];
        ``confidence``; ``flight`` (envelope.Flight, the joint governing flight of the
        outage reading); ``check_times`` [s after the loss]; ``quantile`` of the radial
        error |δp| over the runs, its interval ``lower``, ``upper``, the linear rule
        ``linear`` (|d| + k·σ) and ``deterministic`` (|d|, one run without noise), all [m]
        at the check times; ``delta_r`` [m]; ``worst`` (index of the largest quantile),
        ``quantile_ratio``, ``lower_ratio``, ``upper_ratio`` (there, per δr [1]) and
        ``passed`` (the upper limit within δr at every check time).
    """
    from dataclasses import replace
    return _joint_disk(replace(p, source=""), int(runs), float(dt), int(seed), float(confidence),
                       float(check_every))


def _joint_disk_impl(p, runs, dt, seed, confidence, check_every):
    from ..simulation import strapdown as sd
    from ..specification import budget
    from ..specification import initial_errors as IE
    from ..specification import random_rows as RR
    from . import checks

    a = budget.allocate(p, horizon="outage")
    lim = budget.bounds(p, horizon="outage")
    jc = checks.joint_check(p, horizon="outage")
    f = a.governing
    traj = _outage_trajectory(f, p, dt)
    comps = [(key, ax) for key in budget.ROW_KEYS for ax in sd.axes_for(budget.KIND[key][1])]
    inj = [(budget.KIND[k][0], budget.KIND[k][1], ax, s * (lim[k] if math.isfinite(lim[k]) else 0.0))
           for (k, ax), s in zip(comps, jc.signs)]
    # the outage starts with the errors left at the loss (heading, velocity) at their
    # allocated values, with the joint check's signs, as in checks._joint
    init = [(key, a) for key in IE.ROW_KEYS for a in range(len(IE.AXES[key]))]
    start = checks._initial_start([(k, a, s * (lim[k] if math.isfinite(lim[k]) else 0.0))
                                   for (k, a), s in zip(init, jc.signs[len(comps):])])
    rng = np.random.default_rng(seed)
    radial = _radial_runs(traj, runs, rng, lambda _: (inj, start),
                          (lim["gyro.arw"], lim["accel.vrw"]),
                          (lim["gyro.bias_instability"], lim["accel.bias_instability"]),
                          (p.random_tau_gyro, p.random_tau_accel), dt)
    checks_t = np.arange(check_every, p.outage + 1e-9, check_every)
    idx = np.searchsorted(traj.time, checks_t - 1e-9)
    prob = RR.probability(p.random_reading) or 0.3934693402873666   # 1σ per axis: P(ρ ≤ σ), 2-D
    q, lo, hi = _quantile_interval(radial[:, idx], prob, confidence)
    # the linear rule at the same times: the deterministic part (one run without noise) + k·σ
    det = np.hypot(*sd.simulate_errors(traj, inj, **start).values.T)[idx]
    lin = det + a.z * p.delta_r * budget.random_shape(p, traj.time[idx])
    return JointMonteCarlo(runs, float(prob), confidence, f, traj.time[idx], q, lo, hi, lin, p.delta_r,
                           det)


_joint_disk = disk_cache(_joint_disk_impl)


def _draw_quantiles(ax, mc, interval: str, quantile: str, linear: str) -> None:
    """A quantile over runs against time on ``ax``: its interval, the quantile, the
    linear model's counterpart (dashed) and δr (dotted), with these labels."""
    tm = mc.check_times / 60
    ax.fill_between(tm, mc.lower / 1e3, mc.upper / 1e3, color="tab:blue", alpha=0.25, label=interval)
    ax.plot(tm, mc.quantile / 1e3, color="tab:blue", lw=1.8, label=quantile)
    ax.plot(tm, mc.linear / 1e3, color="k", ls="--", lw=1.2, label=linear)
    ax.axhline(mc.delta_r / 1e3, color="tab:red", ls=":", lw=1.2, label="δr")
    ax.set_xlabel("time since the loss of GNSS [min]")


def plot_joint(mc: JointMonteCarlo):
    """The reading's quantile of |δp| over the runs, its interval, and the linear rule.

    Parameters
    ----------
    mc : JointMonteCarlo
        A result of :func:`joint`.

    Returns
    -------
    matplotlib.figure.Figure
        The horizontal error [km] against the time since the loss of GNSS [min], with δr.
    """
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.8, 3.6))
    _draw_quantiles(ax, mc, f"{100 * mc.confidence:.0f} % interval of the quantile",
                    f"{100 * mc.probability:.0f} % quantile of |δp| ({mc.runs} runs)",
                    "rule: |deterministic| + k·σ")
    ax.set_ylabel("horizontal error [km]")
    ax.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    return fig


# --------------------------------------------------------------------------
# the probability statistic: a population of units
# --------------------------------------------------------------------------

@dataclass(frozen=True)
class PopulationMonteCarlo(_Quantiles):
    """Units drawn from the population at the probability statistic's limits,
    flown in the strapdown simulation on one flight: the reading's quantile of
    |δp| against the covariance's radius of the same probability."""

    runs: int
    probability: float           # the reading's probability (0.95 for R95)
    confidence: float            # of the order-statistic interval
    flight: object               # envelope.Flight flown
    check_times: np.ndarray      # [s] from the loss of GNSS
    quantile: np.ndarray         # [m] the reading's quantile of |δp| at each check time
    lower: np.ndarray            # [m] its confidence interval (order statistics)
    upper: np.ndarray
    linear: np.ndarray           # [m] the linear model's radius (2-D Gaussian, unequal axes)
    delta_r: float

    @property
    def linear_ratio(self) -> float:
        return float(self.linear.max() / self.delta_r)

    @property
    def agreement(self) -> float:
        """The largest quantile over the largest radius of the linear model."""
        return float(self.quantile.max() / self.linear.max())


def population_flights(p: Parameters, method: str | None = None) -> tuple:
    """The probability allocation's governing flight and the next worst of the
    enumerated flights (not its mirror image: a flight whose worst radius ties
    the governing one's to 1e-9 is the same flight turned the other way).

    Parameters
    ----------
    p : Parameters
        The frozen parameter set (SI units).
    method : str or None
        The allocation method, "equal" or "weighted"; None: ``p.allocation_method``.

    Returns
    -------
    tuple
        ``(governing, next)`` of envelope.Flight (the governing one refined, the next the
        enumerated flight of the next largest worst radius at the allocation's σ); only
        ``(governing,)`` when every enumerated flight ties with the first.

    Raises
    ------
    ParameterError
        As :func:`derivations.specification.probability.allocate` (a bad method, or
        "weighted" without weights).
    """
    from ..specification import probability as PS
    a = PS.allocate(p, method)
    norm = PS._norm(p)
    cols = PS._all_columns(norm, p.horizon)
    items = cols.flights
    R = PS.radius(cols.cov(np.asarray(a.y)), a.reading)
    peaks = np.maximum.reduceat(R, cols.starts)
    order = np.argsort(-peaks, kind="stable")
    top = float(peaks[order[0]])
    nxt = next((items[int(i)].flight for i in order if abs(peaks[int(i)] / top - 1) > 1e-9), None)
    return (a.governing, nxt) if nxt is not None else (a.governing,)


#: which sources a population run draws: every one, the systematic rows and the
#: errors at the loss only, or the four noise rows only
POPULATION_SOURCES = ("all", "systematic", "noise")


def population(p: Parameters, flight=None, runs: int = 400, dt: float = 0.5, seed: int = 36,
               confidence: float = 0.95, check_every: float = 30.0,
               method: str | None = None, sources: str = "all",
               sigma: tuple | None = None) -> PopulationMonteCarlo:
    """Monte Carlo over a population of units at the probability statistic's limits
    (cached on disk).

    Every run draws a unit: each sensor row's error on every axis a random
    constant N(0, σ²) (turn-on bias, scale factor, misalignment), the heading
    and velocity errors at the loss N(0, σ²) per axis, white noise at the ARW
    and VRW limits (pyins draws it) and Gauss–Markov biases at theirs
    (:func:`_gauss_markov`), with σ the probability allocation's
    (:func:`derivations.specification.probability.sigmas`). The unit is levelled
    at the loss of GNSS, as in every run of the book, and flown in pyins'
    strapdown integrator on ``flight`` (default the allocation's governing one).
    The reading's quantile of the radial error at each check time, with its
    order-statistic interval, is set against the radius of the same
    probability of the linear model's 2-D Gaussian along the same flight.
    ``sources`` (:data:`POPULATION_SOURCES`) keeps only some sources at their
    limits (the others at zero, in the runs and in the linear model), to see
    which part of the error the two differ in. ``sigma`` ((source, 1σ SI) pairs,
    :func:`derivations.specification.probability.product_sigmas`) draws a product's
    population instead of the allocation's.

    Parameters
    ----------
    p : Parameters
        The frozen parameter set (SI units): the envelope, δr [m], the margin and reserve,
        the reading and the correlation times [s].
    flight : envelope.Flight or None
        The flight flown; None: the allocation's governing one (:func:`population_flights`).
    runs : int
        The number of units drawn (one strapdown run each).
    dt : float
        The IMU sample interval of the runs [s] (also the Gauss–Markov discretisation step).
    seed : int
        The seed of the random generator (the units, the Gauss–Markov sequences, pyins'
        noise seeds).
    confidence : float
        The level of the order-statistic interval of the quantile at each check time [1],
        0 < confidence < 1 (pointwise).
    check_every : float
        The interval of the check times [s after the loss of GNSS], up to the outage.
    method : str or None
        The probability allocation's method, "equal" or "weighted"; None:
        ``p.allocation_method``.
    sources : str
        Which sources keep their σ: "all", "systematic" (the sensor rows and the errors at
        the loss) or "noise" (the four random rows); the others are zero.
    sigma : tuple or None
        ((source key, 1σ SI), ...) to draw instead of the allocation's σ (a source not
        named: zero); units as :func:`derivations.specification.probability.sigmas`.

    Returns
    -------
    PopulationMonteCarlo
        ``runs``; ``probability`` (the reading's, as :func:`joint`) [1]; ``confidence``;
        ``flight``; ``check_times`` [s after the loss]; ``quantile`` of |δp| over the units,
        its interval ``lower``, ``upper`` and ``linear`` (the linear model's radius of the
        same probability; for "1sigma-per-axis" the larger axis' σ), all [m] at the check
        times; ``delta_r`` [m]; ``linear_ratio`` (largest radius per δr) and ``agreement``
        (largest quantile over largest radius) [1]; ``quantile_ratio``, ``upper_ratio``,
        ``passed`` as :func:`joint`'s.

    Raises
    ------
    ValueError
        When ``sources`` is not one of :data:`POPULATION_SOURCES`.
    ParameterError
        As :func:`derivations.specification.probability.allocate` (a bad method, or
        "weighted" without weights).
    """
    from dataclasses import replace
    if sources not in POPULATION_SOURCES:
        raise ValueError(f"sources: {sources!r} is not one of {', '.join(POPULATION_SOURCES)}")
    p = replace(p, source="")
    method = method or p.allocation_method
    flight = population_flights(p, method)[0] if flight is None else flight
    sigma = None if sigma is None else tuple((k, float(v)) for k, v in sigma)
    return _population_disk(p, flight, int(runs), float(dt), int(seed), float(confidence),
                            float(check_every), method, sources, sigma)


def _population_impl(p, flight, runs, dt, seed, confidence, check_every, method, sources="all",
                     sigma=None):
    from ..simulation import strapdown as sd
    from ..specification import budget
    from ..specification import initial_errors as IE
    from ..specification import probability as PS
    from . import checks

    a = PS.allocate(p, method)
    kept = [sources == "all" or (k in budget.RANDOM_KEYS) == (sources == "noise") for k in PS.SOURCES]
    given = PS.sigmas(p, method) if sigma is None else {k: dict(sigma).get(k, 0.0) for k in PS.SOURCES}
    sig = {k: (given[k] if keep and math.isfinite(given[k]) else 0.0)
           for k, keep in zip(PS.SOURCES, kept)}
    # each source's normalised variance (the allocation's y for its own σ)
    y = np.array([(sig[k] * pk / p.delta_r) ** 2 for k, pk in zip(PS.SOURCES, a.peak_unit)])
    traj = _outage_trajectory(flight, p, dt)
    comps = [(key, ax) for key in budget.ROW_KEYS for ax in sd.axes_for(budget.KIND[key][1])]
    init = [(key, ax) for key in IE.ROW_KEYS for ax in range(len(IE.AXES[key]))]

    def unit(rng):
        """One unit drawn from the population: its components and its state at the loss."""
        x = rng.standard_normal(len(comps) + len(init))
        inj = [(budget.KIND[k][0], budget.KIND[k][1], ax, v * sig[k]) for (k, ax), v in zip(comps, x)]
        start = checks._initial_start([(k, ax, v * sig[k]) for (k, ax), v in zip(init, x[len(comps):])])
        return inj, start
    rng = np.random.default_rng(seed)
    radial = _radial_runs(traj, runs, rng, unit, (sig["gyro.arw"], sig["accel.vrw"]),
                          (sig["gyro.bias_instability"], sig["accel.bias_instability"]),
                          (p.random_tau_gyro, p.random_tau_accel), dt)
    checks_t = np.arange(check_every, p.outage + 1e-9, check_every)
    idx = np.searchsorted(traj.time, checks_t - 1e-9)
    prob = PS.PROBABILITY[a.reading] or 0.3934693402873666   # 1σ per axis: P(ρ ≤ σ), 2-D
    q, lo, hi = _quantile_interval(radial[:, idx], prob, confidence)
    # the linear model along the same flight: the radius of the 2-D Gaussian
    norm = PS._norm(p)
    tm = budget.terms(flight, norm, p.horizon)
    R = PS.radius(PS.columns([tm], norm).cov(y), a.reading) * p.delta_r
    lin = np.interp(traj.time[idx], tm.time, R)
    return PopulationMonteCarlo(runs, float(prob), confidence, flight, traj.time[idx], q, lo, hi,
                                lin, p.delta_r)


_population_disk = disk_cache(_population_impl)


def plot_population(results: list):
    """The reading's quantile of |δp| over the population with its interval, and the
    linear model's radius, on each flight of ``results`` (PopulationMonteCarlo).

    Parameters
    ----------
    results : list
        Of :class:`PopulationMonteCarlo` (:func:`population`), one panel each, titled in
        order "governing flight", "next worst flight" (the panels after the second are
        not drawn).

    Returns
    -------
    matplotlib.figure.Figure
        The horizontal error [km] against the time since the loss of GNSS [min], with δr.
    """
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, len(results), figsize=(4.2 * len(results), 3.6), sharey=True,
                             squeeze=False)
    for ax, mc, title in zip(axes[0], results, ("governing flight", "next worst flight")):
        _draw_quantiles(ax, mc, f"{100 * mc.confidence:.0f} % interval",
                        f"{100 * mc.probability:.0f} % quantile, {mc.runs} units",
                        "linear model's radius")
        ax.set_title(title, fontsize=9)
    axes[0][0].set_ylabel("horizontal error [km]")
    axes[0][0].legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    return fig
