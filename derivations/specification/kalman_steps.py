"""A small Kalman filter to be read: predict, update, and two runs of it.

The covariance analysis of :mod:`derivations.specification.aided` is written
for speed (every error source propagated apart, repeated steps computed once).
This module is the same filter written to be read, one step at a time, for the
chapter *The Kalman filter of the aided phase*:

* :func:`predict`: x⁻ = Φ·x, P⁻ = Φ·P·Φᵀ + Q;
* :func:`update`: the gain K = P⁻Hᵀ(HP⁻Hᵀ + R)⁻¹, x⁺ = x⁻ + K(z − Hx⁻), and the
  covariance in Joseph form P⁺ = (I − KH)P⁻(I − KH)ᵀ + KRKᵀ;
* :func:`discretise`: Φ and Q of one step from F, G and the noise densities,
  by one matrix exponential (Van Loan);
* :func:`one_channel`: the lesson's four-state filter (the book's channel with
  an accelerometer bias, :mod:`derivations.theory.kalman_channel`) on simulated fixes,
  with its covariance and, over Monte Carlo runs, its actual errors;
* :func:`aided_sigma`: the 19-state filter of the aided phase over the
  declared flight, step by step, which must give the σ of
  :func:`derivations.specification.aided.analyse` (a test and the chapter
  compare them).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..theory import error_state as ES
from ..theory import kalman_channel as TK
from .params import Parameters, require_aided

__all__ = ["predict", "update", "discretise", "OneChannel", "one_channel", "aided_sigma"]


def predict(x, P, Phi, Q):
    """The prediction over one step: x⁻ = Φx, P⁻ = ΦPΦ^T + Q (^T: the transpose).

    Parameters
    ----------
    x : ndarray
        ``(n,)``: the state estimate (SI, in the filter's state order).
    P : ndarray
        ``(n, n)``: its error covariance (SI).
    Phi : ndarray
        ``(n, n)``: the transition matrix Φ of the step.
    Q : ndarray
        ``(n, n)``: the process noise covariance of the step (SI).

    Returns
    -------
    tuple
        ``(x⁻, P⁻)``: the predicted state (n,) and covariance (n, n), in the units of
        ``x`` and ``P``.
    """
    return Phi @ x, Phi @ P @ Phi.T + Q


def update(x, P, z, H, R):
    """The update with a fix z = Hx + v (Cov v = R): returns ``(x⁺, P⁺, K)``.

    The covariance is written in Joseph form, which stays symmetric and
    positive whatever the rounding of K.

    Parameters
    ----------
    x : ndarray
        ``(n,)``: the predicted state x⁻ (SI).
    P : ndarray
        ``(n, n)``: its covariance P⁻ (SI).
    z : ndarray
        ``(m,)``: the fix (the measurement), in the units of H·x.
    H : ndarray
        ``(m, n)``: the measurement matrix.
    R : ndarray
        ``(m, m)``: the covariance of the fix's noise v (e.g. diag of 1σ² per axis).

    Returns
    -------
    tuple
        ``(x⁺, P⁺, K)``: the updated state (n,), its covariance (n, n) in Joseph form,
        symmetrised ((P + P^T)/2), and the gain K = P⁻H^T(HP⁻H^T + R)⁻¹ (n, m).

    Raises
    ------
    numpy.linalg.LinAlgError
        The innovation covariance HP⁻H^T + R is singular.
    """
    S = H @ P @ H.T + R                     # the innovation's covariance
    K = np.linalg.solve(S, H @ P).T         # K = P H^T S⁻¹ (S and P symmetric)
    x = x + K @ (z - H @ x)
    A = np.eye(len(x)) - K @ H
    P = A @ P @ A.T + K @ R @ K.T
    return x, 0.5 * (P + P.T), K


def discretise(F, G, q, h):
    """Φ = e^{Fh} and Q = ∫₀ʰ e^{Fs} G diag(q) Gᵀ e^{Fᵀs} ds of one step (Van Loan, 1978).

    ``q``: the two-sided power spectral density of each noise. F (n, n), G (n, m).

    Parameters
    ----------
    F : ndarray
        ``(n, n)``: the continuous dynamics, dx/dt = F·x + G·w (SI).
    G : ndarray
        ``(n, m)``: the noise input matrix.
    q : ndarray
        ``(m,)``: the two-sided power spectral density of each white noise of w [(its
        unit)²·s, e.g. N² in rad²/s for an ARW of density N rad/√s].
    h : float
        The step [s].

    Returns
    -------
    tuple
        ``(Phi, Q)``: the transition matrix e^{Fh} (n, n) and the process noise
        covariance of the step (n, n), symmetrised, SI.
    """
    from scipy.linalg import expm
    n = F.shape[0]
    M = np.zeros((2 * n, 2 * n))
    M[:n, :n] = -F
    M[:n, n:] = G @ np.diag(q) @ G.T
    M[n:, n:] = F.T
    E = expm(M * h)
    Phi = E[n:, n:].T
    Q = Phi @ E[:n, n:]
    return Phi, 0.5 * (Q + Q.T)


@dataclass
class OneChannel:
    """A run of the lesson's filter: ``time`` [s]; ``sigma`` (T, 4), the filter's σ of
    (δp, δv, α, b) after each step (after the update where there is a fix);
    ``errors`` (runs, T, 4), the estimate minus the truth of each Monte Carlo run."""

    time: np.ndarray
    sigma: np.ndarray
    errors: np.ndarray

    def sampled_sigma(self) -> np.ndarray:
        """The sample σ of the errors over the runs (T, 4): zero mean is known."""
        return np.sqrt(np.mean(self.errors ** 2, axis=0))


def one_channel(p: Parameters, duration: float, fix_interval: float, sigma_p: float, sigma_v: float,
                sigma0: tuple, N_a: float = 0.0, N_w: float = 0.0, runs: int = 0,
                seed: int = 1) -> OneChannel:
    """The lesson's filter over ``duration`` [s], a fix of position (σ ``sigma_p`` [m]) and
    velocity (``sigma_v`` [m/s]) every ``fix_interval`` [s], from the initial σ
    ``sigma0`` = (δp, δv, α, b) [m, m/s, rad, m/s²]; noise densities N_a [m/s/√s],
    N_ω [rad/√s]. ``runs`` Monte Carlo runs of the truth (drawn from the same model)
    give the filter's actual errors. Φ and Q come from the derived closed forms.

    The state is the book's north channel (:data:`derivations.theory.kalman_channel.STATE`):
    position and velocity errors, tilt α and the accelerometer bias (a random constant).
    One step per fix: the filter predicts over ``fix_interval`` and updates.

    Parameters
    ----------
    p : Parameters
        The parameter set: ``gravity`` [m/s²] and ``radius`` [m] (the Schuler loop).
    duration : float
        Time filtered [s]; round(duration / fix_interval) steps.
    fix_interval : float
        Time between fixes, the filter's step [s].
    sigma_p : float
        1σ of the position fix's white noise [m].
    sigma_v : float
        1σ of the velocity fix's white noise [m/s].
    sigma0 : tuple
        Initial 1σ of (δp, δv, α, b) [m, m/s, rad, m/s²] (a diagonal P₀; the Monte Carlo
        truth is drawn from it, the estimate starts at zero).
    N_a : float
        Accelerometer white-noise density (VRW) [m/s/√s] (default 0).
    N_w : float
        Gyro white-noise density (ARW) N_ω [rad/√s] (default 0).
    runs : int
        Number of Monte Carlo runs (default 0: the covariance only).
    seed : int
        Seed of the runs' random generator (``numpy.random.default_rng``; default 1).

    Returns
    -------
    OneChannel
        ``time`` (T,) [s], T = steps + 1; ``sigma`` (T, 4) the filter's 1σ of (δp, δv, α,
        b) [m, m/s, rad, m/s²] after each step's update; ``errors`` (runs, T, 4) the
        estimate minus the truth of each run, in the same units.
    """
    Phi_f, Q_f = TK.numeric_discrete()
    h = fix_interval
    Phi = np.array(Phi_f(h, p.gravity, p.radius), dtype=float)
    Q = np.array(Q_f(h, p.gravity, p.radius, N_a, N_w), dtype=float)
    H = np.array(TK.measurement(), dtype=float)
    R = np.diag([sigma_p ** 2, sigma_v ** 2])
    n = int(round(duration / h))
    P0 = np.diag(np.asarray(sigma0, dtype=float) ** 2)
    P = P0.copy()
    sig = np.zeros((n + 1, 4))
    sig[0] = np.sqrt(np.diag(P))
    rng = np.random.default_rng(seed)
    # Q may be singular (no noise on the bias): draw through its eigen-decomposition
    w, V = np.linalg.eigh(Q)
    Lq = V * np.sqrt(np.clip(w, 0, None))
    err = np.zeros((runs, n + 1, 4))
    truth = rng.standard_normal((runs, 4)) * np.sqrt(np.diag(P0))
    est = np.zeros((runs, 4))
    err[:, 0] = est - truth
    Pk = P
    for k in range(n):
        _, Pk_pred = predict(np.zeros(4), Pk, Phi, Q)
        # the gain does not depend on the data: one update of P for every run
        _, Pk, K = update(np.zeros(4), Pk_pred, np.zeros(2), H, R)
        truth = truth @ Phi.T + rng.standard_normal((runs, 4)) @ Lq.T
        z = truth @ H.T + rng.standard_normal((runs, 2)) * np.sqrt(np.diag(R))
        est = est @ Phi.T
        est = est + (z - est @ H.T) @ K.T
        err[:, k + 1] = est - truth
        sig[k + 1] = np.sqrt(np.clip(np.diag(Pk), 0, None))
    return OneChannel(np.arange(n + 1) * h, sig, err)


def aided_sigma(imu, p: Parameters, aided=None, earth: bool = True) -> tuple[np.ndarray, dict]:
    """The 19-state filter of the aided phase, one step at a time: ``(time, {state: σ(t)})``.

    The flight, its grid and the GNSS fixes are those of
    :func:`derivations.specification.aided.analyse`; F and G are the derived
    ones (:func:`derivations.theory.error_state.numeric_model`); every step is
    :func:`discretise`, :func:`predict` and, at a fix, :func:`update`.

    Parameters
    ----------
    imu : IMUModel
        The gyros and accelerometers as the filter models them
        (:class:`derivations.specification.aided.IMUModel`, SI).
    p : Parameters
        The parameter set: the flight (``speed`` [m/s], ``latitude`` [rad], ``radius`` [m],
        ``gravity`` [m/s²], ``roll_rate`` [rad/s]) and the ``aided`` section.
    aided : Aided or None
        The aided phase instead of ``p.aided`` (SI); None (default): ``p.aided``.
    earth : bool
        Keep the Earth rate, transport rate and Coriolis term in F (default True);
        False: the book's model.

    Returns
    -------
    tuple
        ``(time, sigma)``: ``time`` (T,) [s from the start of aiding], steps of at most
        :data:`derivations.specification.aided.MAX_STEP`; ``sigma`` ``{state name: (T,)}``,
        the filter's 1σ (after the update at a fix) of every state of
        ``error_state.STATE_NAMES``, SI (δr [m], δv [m/s], ψ [rad], gyro biases [rad/s],
        accelerometer biases [m/s²]).

    Raises
    ------
    ParameterError
        No ``aided`` section and no ``aided`` given, or a pattern that cannot be flown
        (:func:`derivations.specification.aided.pattern`; one line).
    """
    from ..simulation import trajectories as tr
    from . import aided as AD
    a = aided or require_aided(p)
    h = 1.0 / a.update_rate
    m = max(1, int(math.ceil(h / AD.MAX_STEP - 1e-9)))
    h = h / m                                               # steps of at most a second
    segs, _ = AD.pattern(p, a)
    t, heading, bank, f_n, w_in, w_c, _ = AD._flight_inputs(segs + [tr.straight(2 * h)], p, h, earth)
    Ffn, Gfn = ES.numeric_model()
    # the initial covariance: GNSS-quality position and velocity, the declared
    # heading and tilt, every bias at its figure
    var = {"dr_N": a.position_accuracy ** 2, "dr_E": a.position_accuracy ** 2,
           "dv_N": a.velocity_accuracy ** 2, "dv_E": a.velocity_accuracy ** 2,
           "psi_N": a.initial_tilt_accuracy ** 2, "psi_E": a.initial_tilt_accuracy ** 2,
           "psi_U": a.initial_heading_accuracy ** 2}
    for ax in "XYZ":
        var |= {f"b_gyro_{ax}": imu.gyro.bias ** 2, f"b_accel_{ax}": imu.accel.bias ** 2,
                f"m_gyro_{ax}": imu.gyro.gm_sigma ** 2, f"m_accel_{ax}": imu.accel.gm_sigma ** 2}
    P = np.diag([var.get(name, 0.0) for name in ES.STATE_NAMES])
    x = np.zeros(len(ES.STATE_NAMES))
    # noise densities per noise of error_state.NOISES (three axes per group)
    g, ac = imu.gyro, imu.accel
    psd = {"gyro.white": g.noise ** 2, "accel.white": ac.noise ** 2, "gyro.walk": g.walk ** 2,
           "accel.walk": ac.walk ** 2,
           "gyro.gm": 2 * g.gm_sigma ** 2 / g.gm_tau if g.gm_sigma else 0.0,
           "accel.gm": 2 * ac.gm_sigma ** 2 / ac.gm_tau if ac.gm_sigma else 0.0}
    q = np.repeat([psd[grp] for grp in ES.NOISE_GROUPS], 3)
    H = np.zeros((4, len(x)))
    for r, name in enumerate(("dr_N", "dr_E", "dv_N", "dv_E")):
        H[r, ES.STATE_NAMES.index(name)] = 1.0
    R = np.diag([a.position_accuracy ** 2] * 2 + [a.velocity_accuracy ** 2] * 2)
    n = int(round(a.duration / h))
    sig = np.zeros((n + 1, len(x)))
    sig[0] = np.sqrt(np.diag(P))
    done = {}
    args = (heading[:n], bank[:n], *f_n[:, :n], *w_in[:, :n], *w_c[:, :n], p.gravity, p.radius,
            g.gm_tau, ac.gm_tau)
    F, G = Ffn(*args), Gfn(*args)                            # (n, 19, 19), (n, 19, 18)
    for k in range(n):
        key = (F[k].tobytes(), G[k].tobytes())
        if key not in done:                                  # straight legs repeat one step
            done[key] = discretise(F[k], G[k], q, h)
        Phi, Q = done[key]
        x, P = predict(x, P, Phi, Q)
        if (k + 1) % m == 0:                                 # a GNSS fix at t_{k+1}
            x, P, _ = update(x, P, np.zeros(4), H, R)
        sig[k + 1] = np.sqrt(np.clip(np.diag(P), 0, None))
    return t[:n + 1], {name: sig[:, i] for i, name in enumerate(ES.STATE_NAMES)}
