"""The aided phase's covariance analysis checked by Monte Carlo runs of pyins' Kalman filter.

:func:`monte_carlo` runs pyins' feedback filter (its error model, sensor models, Kalman
correction and strapdown integrator, run lean: without the per-step tables) many times on
simulated data of the ``aided`` section's pattern and the outage after it, and returns an
:class:`AidedMonteCarlo`: the sampled σ of each residual the filter leaves (:data:`QUANTITIES`:
heading, tilts, velocity errors, gyro and accelerometer biases) every ``check_every`` s of the
aided phase and at the loss, and of the position error (N, E) every ``outage_every`` s of the
outage, with their chi-square band, against the σ :func:`derivations.specification.aided.analyse`
predicts. :func:`pyins_feedback_agreement` sets the lean loop against pyins' own
``run_feedback_filter`` on the same data.

Key facts: all data are drawn by pyins (turn-on biases, white noise, bias random walk,
initial error, GNSS fixes), the vertical channel held (7 states), IMU samples every
:data:`IMU_DT` s; the covariance is propagated along the true trajectory, so the gains are
the same in every run. The band: n·s²/σ² ~ χ²(n) of the zero-mean sample variance, every
checked quantity and time covered together at ``confidence`` (Bonferroni); the book's build
asserts it at :data:`BUILD_CONFIDENCE`. The pyins filter has no Gauss–Markov state: the IMU
must have ``gm_sigma = 0``. Times [s], angles [rad], velocities [m/s], positions [m],
biases [rad/s], [m/s²]; the paper's body axes X, Y, Z are pyins' x, −z, y. Results are
cached on disk by the values (not the file name).

The method in detail: docs/modules/verification_aided_mc.md.
"""
from __future__ import annotations

import dataclasses
import math
import warnings
from dataclasses import dataclass

import numpy as np

from ..common.cache import disk_cache
from ..specification import aided as AD
from ..specification.params import Parameters, require_aided

#: the IMU sample interval of the runs [s]
IMU_DT = 0.1
#: the simultaneous level at which the book's build asserts the band: wider than the
#: band it draws and reports (``confidence``, 95 %). The runs are drawn from fixed
#: seeds, so for a correct covariance a 95 % band (Bonferroni, conservative) is
#: missed by chance on up to one parameter file in twenty (the default file with a
#: 6 min outage is one), and a build that a correct model can fail is no check; at
#: 99.9 %, on up to one file in a thousand.
BUILD_CONFIDENCE = 0.999
#: the quantities compared while aided: label -> the covariance analysis's state name
QUANTITIES = {"heading": "psi_U", "tilt N1": "psi_N", "tilt E1": "psi_E",
              "velocity N1": "dv_N", "velocity E1": "dv_E",
              "gyro bias X": "b_gyro_X", "gyro bias Y": "b_gyro_Y", "gyro bias Z": "b_gyro_Z",
              "accel bias X": "b_accel_X", "accel bias Y": "b_accel_Y",
              "accel bias Z": "b_accel_Z"}
#: paper body axis -> pyins body axis (X = x, Y = −z, Z = y)
_PYINS_AXIS = {"X": 0, "Y": 2, "Z": 1}


def _models(imu: AD.IMUModel):
    from pyins.inertial_sensor import EstimationModel
    if imu.gyro.gm_sigma or imu.accel.gm_sigma:
        raise ValueError("the pyins filter has no Gauss–Markov bias state: the Monte Carlo "
                         "takes an IMU with gm_sigma = 0")

    def one(s):
        return EstimationModel(bias_sd=s.bias or None, noise=s.noise or None,
                               bias_walk=(s.walk or None) if s.bias else None)
    return one(imu.gyro), one(imu.accel)


@dataclass
class _Scenario:
    truth: object                # pyins trajectory (DataFrame indexed by time)
    imu: object                  # ideal pyins IMU readings (increments)
    epochs: np.ndarray           # GNSS times [s]
    epoch_index: np.ndarray      # index of each epoch in truth
    priors: list                 # P⁻ at each epoch
    H: list                      # (H_pos, H_vel) at each epoch
    gains: list                  # (K_pos, K_vel) at each epoch: pyins' gains (see _gain)
    loss_index: int
    loss_time: float


def _gain(P, H, R):
    """The Kalman gain K of :func:`pyins.kalman.correct` for (P, H, R), taken from
    pyins itself: the correction of a unit innovation from x = 0 is K's column
    (K @ e_i and 0 + K @ e_i are exact). The gain does not depend on the data, so
    each run applies pyins' update x + K (z − H x) with it instead of calling
    ``correct``, which refactors the same S = H P Hᵀ + R in every run: the same
    numbers to the bit (tests/test_aided.py)."""
    from pyins import kalman
    x0 = np.zeros(len(P))
    return np.column_stack([kalman.correct(x0, P, e, H, R)[0] for e in np.eye(len(R))])


def _scenario(imu: AD.IMUModel, p: Parameters, outage: float, loss_time: float) -> _Scenario:
    from pyins import filters
    from pyins.error_model import InsErrorModel

    from ..simulation import strapdown as sd
    from ..simulation import trajectories as tr
    a = p.aided
    segs, _ = AD.pattern(p, a)
    segs = segs + [tr.straight(outage + 10.0)]
    traj = tr.concatenate(segs, p.speed, p.altitude, p.latitude, IMU_DT)
    truth, ideal = sd.ideal_imu(traj)
    em = InsErrorModel(with_altitude=False)
    gm, am = _models(imu)
    interval = 1.0 / a.update_rate
    epochs = np.arange(1, int(math.floor(loss_time / interval + 1e-9)) + 1) * interval
    tindex = np.asarray(truth.index)
    idx = np.searchsorted(tindex, epochs - 1e-9)
    pva0 = truth.iloc[0]
    deg = 180 / math.pi
    P = filters._initialize_covariance(pva0, a.position_accuracy, a.velocity_accuracy,
                                       a.initial_tilt_accuracy * deg, a.initial_heading_accuracy * deg,
                                       em, gm, am)
    priors, Hs, gains = [], [], []
    n_ins = em.n_states
    prev = 0
    Rp = a.position_accuracy ** 2 * np.eye(2)
    Rv = a.velocity_accuracy ** 2 * np.eye(2)
    for j, k in enumerate(idx):
        avg = filters._interpolate_pva(truth.iloc[prev], truth.iloc[k], 0.5)
        Phi, Qd = filters._compute_error_propagation_matrices(
            avg, None, None, float(tindex[k] - tindex[prev]), em, gm, am)
        P = Phi @ P @ Phi.T + Qd
        priors.append(P.copy())
        pva = truth.iloc[k]
        Hp = np.zeros((2, len(P)))
        Hp[:, :n_ins] = em.position_error_jacobian(pva)
        Hv = np.zeros((2, len(P)))
        Hv[:, :n_ins] = em.ned_velocity_error_jacobian(pva)
        Hs.append((Hp, Hv))
        # the posterior (data-independent): the same sequential corrections as a run,
        # and the gains a run applies
        from pyins import kalman
        x = np.zeros(len(P))
        Kp = _gain(P, Hp, Rp)
        x, P, _ = kalman.correct(x, P, np.zeros(2), Hp, Rp)
        Kv = _gain(P, Hv, Rv)
        x, P, _ = kalman.correct(x, P, np.zeros(2), Hv, Rv)
        gains.append((Kp, Kv))
        prev = k
    li = int(np.searchsorted(tindex, loss_time - 1e-9))
    return _Scenario(truth, ideal, epochs, idx, priors, Hs, gains, li, float(tindex[li]))


def _correct(em, lla, vel, mat, x_ins):
    """pyins' ``InsErrorModel.correct_pva`` on arrays (7-state model, vertical held)."""
    from pyins import transform
    from scipy.spatial.transform import Rotation
    x = em._transform_3d_2d(vel[0], vel[1]) @ x_ins
    mat_tp = Rotation.from_rotvec(x[em.PHI]).as_matrix()
    lla_new = transform.perturb_lla(lla, -x[em.DR])
    vel_new = mat_tp @ (vel - x[em.DV])
    vel_new[2] = vel[2]
    return lla_new, vel_new, mat_tp @ mat


def _attitude_errors(mat_est, mat_true):
    """ψ (N1, U, E1) from the computed and true body-to-NED matrices (heading north at start).

    Ĉ·Cᵀ = exp([φ×]) in NED; the book's ψ (computed = (I − [ψ×])·C in N1, U, E1 = N, −D, E)
    is ψ = −φ resolved in (N, U, E): ψ_N = −φ_N, ψ_U = φ_D, ψ_E = −φ_E.
    """
    from scipy.spatial.transform import Rotation
    phi = Rotation.from_matrix(mat_est @ np.transpose(mat_true, (0, 2, 1))).as_rotvec()
    return np.stack([-phi[:, 0], phi[:, 2], -phi[:, 1]], axis=1)


def _true_bias(params, n):
    """The bias pyins applied at each sample (turn-on plus random walk), (n, 3)."""
    out = np.zeros((n, 3))
    for j, c in enumerate("xyz"):
        col = f"bias_{c}"
        if col in params.data_frame:
            out[:, j] = params.data_frame[col].values
    return out


def _draw(sc: _Scenario, imu: AD.IMUModel, p: Parameters, seed: int) -> dict:
    """One run's random data, all drawn by pyins: the IMU errors and the errored
    increments, the initial error, the GNSS fixes."""
    from pyins import sim
    from pyins.inertial_sensor import Parameters as SensorParameters
    from pyins.inertial_sensor import apply_imu_parameters
    from pyins.strapdown import compute_increments_from_imu
    from pyins.util import LLA_COLS, VEL_COLS
    a = p.aided
    rng = np.random.RandomState(seed)
    gm, am = _models(imu)
    gp = SensorParameters.from_EstimationModel(gm, rng)
    ap = SensorParameters.from_EstimationModel(am, rng)
    imu_err = apply_imu_parameters(sc.imu, "increment", gp, ap)
    inc = compute_increments_from_imu(imu_err, "increment")
    deg = 180 / math.pi
    err0 = sim.generate_pva_error(a.position_accuracy, a.velocity_accuracy,
                                  a.initial_tilt_accuracy * deg, a.initial_heading_accuracy * deg, rng)
    err0[["down", "VD"]] = 0.0                  # the vertical channel is held
    pva0 = sim.perturb_pva(sc.truth.iloc[0], err0)
    gnss_truth = sc.truth.iloc[sc.epoch_index]
    pos = sim.generate_position_measurements(gnss_truth, a.position_accuracy, rng)
    vel = sim.generate_ned_velocity_measurements(gnss_truth, a.velocity_accuracy, rng)
    return {"increments": inc, "pva0": pva0, "position": pos, "velocity": vel,
            "pos_meas": pos[LLA_COLS].values, "vel_meas": vel[VEL_COLS].values,
            "true_gyro_bias": _true_bias(gp, len(sc.truth)),
            "true_accel_bias": _true_bias(ap, len(sc.truth))}


def _filter(sc: _Scenario, imu: AD.IMUModel, p: Parameters, d: dict) -> dict:
    """The lean feedback filter over one run's data: the navigation solution at
    every sample (lla, NED velocity, body-to-NED matrix) and the bias estimates
    (pyins body axes); GNSS is used up to the loss, then the INS runs free."""
    from pyins import transform
    from pyins.error_model import InsErrorModel

    from ..simulation.pyins_jit import use_cached_integrate
    integrate = use_cached_integrate()         # pyins' strapdown loop, compiled once per machine
    from pyins.util import LLA_COLS, RPH_COLS, VEL_COLS
    a = p.aided
    em = InsErrorModel(with_altitude=False)
    gm, _ = _models(imu)
    inc = d["increments"]
    dt = inc["dt"].values
    theta = inc[["theta_x", "theta_y", "theta_z"]].values
    dvel = inc[["dv_x", "dv_y", "dv_z"]].values
    n = len(sc.truth)
    lla = np.empty((n, 3))
    vel = np.empty((n, 3))
    mat = np.empty((n, 3, 3))
    pva0 = d["pva0"]
    lla[0] = pva0[LLA_COLS].values
    vel[0] = pva0[VEL_COLS].values
    vel[0, 2] = 0.0
    mat[0] = transform.mat_from_rph(pva0[RPH_COLS].values)
    bg = np.zeros(3)
    ba = np.zeros(3)
    est_gb = np.zeros((n, 3))
    est_ab = np.zeros((n, 3))
    Rp = a.position_accuracy ** 2 * np.eye(2)
    Rv = a.velocity_accuracy ** 2 * np.eye(2)
    ng = gm.n_states
    prev = 0
    stops = list(sc.epoch_index) + [n - 1]
    for j, k in enumerate(stops):
        if k > prev:
            s = slice(prev, k)           # increment i ends at truth index i + 1
            # pyins' EstimationModel.correct_increments with T = I: θ − b̂·dt
            th = theta[s] - bg * dt[s, None]
            dv = dvel[s] - ba * dt[s, None]
            integrate(dt[s], lla, vel, mat, np.ascontiguousarray(th), np.ascontiguousarray(dv),
                      prev, False)
            est_gb[prev + 1:k + 1] = bg
            est_ab[prev + 1:k + 1] = ba
        if j >= len(sc.epoch_index) or k > sc.loss_index:
            prev = k
            continue
        # GNSS at this epoch: pyins' sequential corrections from x = 0 (feedback form),
        # with the epoch's gains (pyins' kalman.correct: x + K (z − H x))
        Hp, Hv = sc.H[j]
        Kp, Kv = sc.gains[j]
        x = np.zeros(Kp.shape[0])
        zp = transform.compute_lla_difference(lla[k], d["pos_meas"][j])[:2]
        x = x + Kp @ (zp - Hp @ x)
        zv = vel[k, :2] - d["vel_meas"][j, :2]
        x = x + Kv @ (zv - Hv @ x)
        if not np.all(np.isfinite(x)):
            raise FloatingPointError("the filter diverged")
        lla[k], vel[k], mat[k] = _correct(em, lla[k], vel[k], mat[k], x[:em.n_states])
        bg = bg + x[em.n_states:em.n_states + ng]
        ba = ba + x[em.n_states + ng:]
        est_gb[k] = bg
        est_ab[k] = ba
        prev = k
    return {"lla": lla, "vel": vel, "mat": mat, "gyro_bias": est_gb, "accel_bias": est_ab}


def _run(sc: _Scenario, imu: AD.IMUModel, p: Parameters, seed: int, check_idx, outage_idx):
    """One Monte Carlo run: the errors at the check indices (aided) and δr at the outage ones."""
    from pyins import transform
    from pyins.util import LLA_COLS, RPH_COLS, VEL_COLS
    d = _draw(sc, imu, p, seed)
    nav = _filter(sc, imu, p, d)
    truth = sc.truth
    tv = truth[VEL_COLS].values
    ci = np.asarray(check_idx)
    tm = transform.mat_from_rph(truth[RPH_COLS].values[ci])
    psi = _attitude_errors(nav["mat"][ci], tm)
    vel = nav["vel"]
    out = {"heading": psi[:, 1], "tilt N1": psi[:, 0], "tilt E1": psi[:, 2],
           "velocity N1": vel[ci, 0] - tv[ci, 0], "velocity E1": vel[ci, 1] - tv[ci, 1]}
    for ax, j in _PYINS_AXIS.items():
        out[f"gyro bias {ax}"] = nav["gyro_bias"][ci, j] - d["true_gyro_bias"][ci, j]
        out[f"accel bias {ax}"] = nav["accel_bias"][ci, j] - d["true_accel_bias"][ci, j]
    oi = np.asarray(outage_idx)
    dr = transform.compute_lla_difference(nav["lla"][oi], truth[LLA_COLS].values[oi])[:, :2]
    return out, dr


@dataclass
class AidedMonteCarlo:
    """The Monte Carlo runs against the covariance analysis.

    ``check_times`` [s from the start of aiding]; ``sample`` {quantity: sampled σ
    at the check times}, ``lower``/``upper`` its simultaneous interval,
    ``predicted`` the covariance analysis's σ there; ``outage_times`` [s since
    the loss], ``outage_sample`` (m, 2) σ of δp (N, E), its interval, and the
    predicted σ (m, 2).
    """

    name: str
    runs: int
    confidence: float
    loss_time: float
    check_times: np.ndarray
    sample: dict
    lower: dict
    upper: dict
    predicted: dict
    outage_times: np.ndarray
    outage_sample: np.ndarray
    outage_lower: np.ndarray
    outage_upper: np.ndarray
    outage_predicted: np.ndarray

    @property
    def inside(self) -> bool:
        return self._within(self.lower, self.upper, self.outage_lower, self.outage_upper)

    def _within(self, lower: dict, upper: dict, olo: np.ndarray, ohi: np.ndarray) -> bool:
        ok = all(np.all((lower[q] <= self.predicted[q]) & (self.predicted[q] <= upper[q]))
                 for q in self.sample)
        return ok and bool(np.all((olo <= self.outage_predicted) & (self.outage_predicted <= ohi)))

    def bands_at(self, confidence: float) -> tuple[dict, dict, np.ndarray, np.ndarray]:
        """The simultaneous intervals of the same runs at another ``confidence``:
        ({quantity: lower}, {quantity: upper}, outage lower, outage upper)."""
        level = _bonferroni(confidence, self.checks)
        lower, upper = {}, {}
        for q, s in self.sample.items():
            lower[q], upper[q] = _interval(s ** 2, self.runs, level)
        olo, ohi = _interval(self.outage_sample ** 2, self.runs, level)
        return lower, upper, olo, ohi

    def inside_at(self, confidence: float) -> bool:
        """Every prediction within the simultaneous band at ``confidence`` (the
        book's build asks :data:`BUILD_CONFIDENCE`)."""
        return self._within(*self.bands_at(confidence))

    @property
    def checks(self) -> int:
        """How many intervals the band covers together (Bonferroni)."""
        return _family(len(self.sample), len(self.check_times), len(self.outage_times))

    def outside(self) -> list:
        """(quantity, time) of every check whose prediction falls outside its interval."""
        bad = [(q, float(t)) for q in self.sample for t, lo, pr, hi in
               zip(self.check_times, self.lower[q], self.predicted[q], self.upper[q])
               if not lo <= pr <= hi]
        bad += [(f"outage δr {'NE'[c]}", float(t)) for c in range(2) for t, lo, pr, hi in
                zip(self.outage_times, self.outage_lower[:, c], self.outage_predicted[:, c],
                    self.outage_upper[:, c]) if not lo <= pr <= hi]
        return bad


def _family(quantities: int, times: int, outage_times: int) -> int:
    """How many intervals are covered together: each quantity at each check time,
    and the two position errors at each time of the outage."""
    return quantities * times + 2 * outage_times


def _bonferroni(confidence: float, m: int) -> float:
    """The level of each of ``m`` intervals that cover together at ``confidence``."""
    return 1 - (1 - confidence) / m


def _interval(s2, n, level):
    from scipy.stats import chi2
    al = 1 - level
    return np.sqrt(n * s2 / chi2.ppf(1 - al / 2, n)), np.sqrt(n * s2 / chi2.ppf(al / 2, n))


def monte_carlo(imu: AD.IMUModel, p: Parameters, aided=None, runs: int = 100, seed: int = 24,
                confidence: float = 0.95, outage: float | None = None,
                check_every: float = 120.0, outage_every: float = 60.0) -> AidedMonteCarlo:
    """``runs`` pyins filter runs against :func:`derivations.specification.aided.analyse`.

    The loss is the analysis's (its worst point of the loss window, on a GNSS
    epoch); the outage is flown straight after it (the turn completed).
    Cached on disk by the values (not the file name).

    Parameters
    ----------
    imu : derivations.specification.aided.IMUModel
        The IMU as the filter models it (SI: turn-on bias σ, white-noise density, bias
        random walk per triad); ``gm_sigma`` must be 0 on both triads.
    p : Parameters
        The frozen parameter set (SI units): the flight (``speed`` [m/s], ``altitude`` [m],
        ``latitude`` [rad], ``roll_rate`` [rad/s]), the ``outage`` [s] and the ``aided``
        section (pattern, GNSS accuracies [m], [m/s] and ``update_rate`` [Hz], the initial
        heading and tilt accuracies [rad], 1σ).
    aided : Aided or None
        An aided phase to fly instead of ``p.aided`` (e.g. through
        :meth:`Aided.with_overrides`); None: the parameter file's.
    runs : int
        The number of Monte Carlo runs (each seeded from ``seed``'s spawned sequence).
    seed : int
        The root seed of :class:`numpy.random.SeedSequence`.
    confidence : float
        The simultaneous level of the band over every quantity and time [1] (Bonferroni),
        0 < confidence < 1.
    outage : float or None
        The length of the outage flown and analysed [s]; None (or 0): ``p.outage``.
    check_every : float
        The interval of the aided-phase check times [s from the start of aiding]; the loss
        is checked as well.
    outage_every : float
        The interval of the outage check times [s since the loss], up to ``outage``.

    Returns
    -------
    AidedMonteCarlo
        ``name`` (the IMU's), ``runs``, ``confidence``, ``loss_time`` [s from the start of
        aiding]; ``check_times`` [s from the start of aiding]; ``sample`` {quantity
        (:data:`QUANTITIES`): sampled σ (root mean square over the runs) at the check times},
        ``lower``, ``upper`` its simultaneous χ² interval and ``predicted`` the covariance
        analysis's σ there (SI: [rad], [m/s], [rad/s], [m/s²]); ``outage_times`` [s since the
        loss]; ``outage_sample`` (m, 2) σ of δp (N, E) [m], ``outage_lower``,
        ``outage_upper`` its interval and ``outage_predicted`` the predicted σ (m, 2) [m];
        ``inside``, ``inside_at(confidence)``, ``bands_at(confidence)`` and ``outside()``
        read them.

    Raises
    ------
    ParameterError
        When ``aided`` is None and the parameter set has no ``aided`` section.
    ValueError
        When ``imu`` has a Gauss–Markov bias (``gm_sigma`` not 0): the pyins filter has no
        such state.
    FloatingPointError
        When the filter diverges (a non-finite correction).
    """
    a = aided or require_aided(p)
    q = dataclasses.replace(p, source="", aided=a)
    return _mc_disk(imu, q, int(runs), int(seed), float(confidence), float(outage or p.outage),
                    float(check_every), float(outage_every))


@disk_cache
def _mc_disk(imu, p, runs, seed, confidence, outage, check_every, outage_every):
    from threadpoolctl import threadpool_limits
    with threadpool_limits(1), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return _mc(imu, p, runs, seed, confidence, outage, check_every, outage_every)


def _mc(imu, p, runs, seed, confidence, outage, check_every, outage_every):
    a = p.aided
    an = AD.analyse(imu, p, a, earth=True, outage=outage)
    interval = 1.0 / a.update_rate
    loss = round(an.loss / interval) * interval
    sc = _scenario(imu, p, outage, loss)
    tindex = np.asarray(sc.truth.index)
    checks = np.unique(np.concatenate([np.arange(check_every, loss - 1e-9, check_every), [loss]]))
    check_idx = np.searchsorted(tindex, checks - 1e-9)
    out_t = np.arange(outage_every, outage + 1e-9, outage_every)
    outage_idx = np.searchsorted(tindex, sc.loss_time + out_t - 1e-9)
    samples = {q: np.empty((runs, len(checks))) for q in QUANTITIES}
    dr = np.empty((runs, len(out_t), 2))
    rng = np.random.SeedSequence(seed)
    for i, child in enumerate(rng.spawn(runs)):
        out, d = _run(sc, imu, p, int(child.generate_state(1)[0] % (2 ** 31)), check_idx, outage_idx)
        for q in QUANTITIES:
            samples[q][i] = out[q]
        dr[i] = d
    level = _bonferroni(confidence, _family(len(QUANTITIES), len(checks), len(out_t)))
    sample, lower, upper, predicted = {}, {}, {}, {}
    k_an = np.searchsorted(an.time, checks - 1e-9)
    for q, state in QUANTITIES.items():
        s2 = np.mean(samples[q] ** 2, axis=0)
        sample[q] = np.sqrt(s2)
        lower[q], upper[q] = _interval(s2, runs, level)
        predicted[q] = an.sigma[state][k_an]
    s2 = np.mean(dr ** 2, axis=0)
    olo, ohi = _interval(s2, runs, level)
    # the analysis's outage starts at its own worst loss: the same time, on the GNSS grid
    k_out = np.searchsorted(an.outage_time, out_t - 1e-9)
    pred_out = an.outage_sigma[k_out]
    return AidedMonteCarlo(imu.name, runs, confidence, sc.loss_time, checks, sample, lower, upper,
                           predicted, out_t, np.sqrt(s2), olo, ohi, pred_out)


# --------------------------------------------------------------------------
# the lean loop against pyins' own run_feedback_filter
# --------------------------------------------------------------------------

def pyins_feedback_agreement(imu: AD.IMUModel, p: Parameters, seconds: float = 120.0,
                             seed: int = 5) -> dict:
    """pyins' own ``run_feedback_filter`` and the lean loop on the same run's data.

    Over the first ``seconds`` of the aided phase (GNSS throughout), returns the
    largest difference of the two navigation solutions at the GNSS epochs, each
    divided by the covariance analysis's σ there: ``{"heading", "velocity",
    "position"}`` (dimensionless), and the two filters' heading σ at the end
    ``{"heading_sigma_pyins", "heading_sigma_lean"}`` [rad]. Cached on disk by
    the values (not the file name).

    Parameters
    ----------
    imu : derivations.specification.aided.IMUModel
        The IMU as the filter models it (SI); ``gm_sigma`` must be 0 on both triads.
    p : Parameters
        The frozen parameter set (SI units), with an ``aided`` section.
    seconds : float
        How long the two filters run from the start of aiding [s]; taken down to a whole
        number of GNSS intervals.
    seed : int
        The seed of the run's data (pyins' draws, :class:`numpy.random.RandomState`).

    Returns
    -------
    dict
        ``heading``: max over the epochs of |ψ_U(pyins) − ψ_U(lean)| / σ_ψU; ``velocity``
        and ``position``: the largest difference of the N and E components divided by the
        analysis's σ of the N1 component (``dv_N``, ``dr_N``) [1]; ``heading_sigma_pyins``
        (pyins' heading σ at its last output) and ``heading_sigma_lean`` (the lean loop's
        prior σ of the heading state at the last GNSS epoch) [rad].

    Raises
    ------
    ParameterError
        When the parameter set has no ``aided`` section.
    ValueError
        When ``imu`` has a Gauss–Markov bias (``gm_sigma`` not 0).
    """
    a = require_aided(p)
    return _agreement_disk(imu, dataclasses.replace(p, source="", aided=a), float(seconds), int(seed))


@disk_cache
def _agreement_disk(imu: AD.IMUModel, q: Parameters, seconds: float, seed: int) -> dict:
    from pyins import filters, measurements, transform
    from pyins.util import LLA_COLS, RPH_COLS, VEL_COLS

    from ..simulation import pyins_jit  # noqa: F401  (pyins' strapdown loop compiled once per machine)
    a = q.aided
    interval = 1.0 / a.update_rate
    loss = math.floor(seconds / interval + 1e-9) * interval
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        sc = _scenario(imu, q, 30.0, loss)
        d = _draw(sc, imu, q, seed)
        nav = _filter(sc, imu, q, d)
        gm, am = _models(imu)
        inc = d["increments"].loc[:loss]
        deg = 180 / math.pi
        res = filters.run_feedback_filter(
            d["pva0"], a.position_accuracy, a.velocity_accuracy, a.initial_tilt_accuracy * deg,
            a.initial_heading_accuracy * deg, inc, gm, am,
            [measurements.Position(d["position"], a.position_accuracy),
             measurements.NedVelocity(d["velocity"], a.velocity_accuracy)],
            time_step=interval, with_altitude=False)
    traj = res.trajectory.loc[sc.epochs]
    k = sc.epoch_index
    an = AD.analyse(imu, q, a)
    ka = np.searchsorted(an.time, sc.epochs - 1e-9)
    psi = _attitude_errors(transform.mat_from_rph(traj[RPH_COLS].values), nav["mat"][k])
    dv = traj[VEL_COLS].values[:, :2] - nav["vel"][k, :2]
    dr = transform.compute_lla_difference(traj[LLA_COLS].values, nav["lla"][k])[:, :2]
    return {"heading": float(np.max(np.abs(psi[:, 1]) / an.sigma["psi_U"][ka])),
            "velocity": float(np.max(np.abs(dv) / an.sigma["dv_N"][ka, None])),
            "position": float(np.max(np.abs(dr) / an.sigma["dr_N"][ka, None])),
            "heading_sigma_pyins": float(res.trajectory_sd["heading"].iloc[-1] / deg),
            "heading_sigma_lean": float(math.sqrt(sc.priors[-1][6, 6]))}
