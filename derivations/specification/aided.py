"""The aided phase: what the Kalman filter leaves at the loss of GNSS (covariance analysis).

The covariance analysis of the 19-state error-state Kalman filter of the aided phase (F and G
derived in :mod:`derivations.theory.error_state`), propagated through the parameter file's
``aided`` section with GNSS fixes, then through the outage without, each error source's
contribution apart. It holds :func:`analyse` (an :class:`Analysis`: σ of every state over the
aided phase, the covariance at the loss and its budget per source of :data:`SOURCES`, σ of
the position error over the outage), :func:`pattern` (the aided flight and the window where
GNSS may be lost), :func:`free_sigma` (an outage alone, no GNSS), :func:`residual_table`
(the σ at the loss of :data:`RESIDUALS`), and the IMU as the filter sees it
(:class:`SensorModel`, :class:`IMUModel`).

Key facts: SI units throughout (m, s, rad, m/s, m/s²; the sensor figures as in
:class:`SensorModel`); the level frame (N1, U, E1) and the state names of
``error_state.STATE_NAMES`` (ψ_U the heading error; errors computed minus true); every σ is
1σ per axis. GNSS: loosely coupled position and velocity fixes (N1, E1), white, 1σ per axis
from ``aided``, at its update rate. Steps h ≤ :data:`MAX_STEP` (1 s), an integer fraction of
the GNSS interval; Van Loan discretisation, Joseph-form updates. ``earth=True`` (the default
of :func:`analyse`) keeps the Earth and transport rates and the Coriolis term; ``earth=False``
is the book's model. Scale factors and misalignments are not states (they stay the book's
deterministic rows). The flight heads north at ``flight.speed``; after the loss it completes
the turn it is in and flies straight. With the full filter's gains, the sources' covariances
add up to the filter's.

The method in detail: docs/modules/specification_aided.md.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from ..common.cache import disk_cache
from ..common.constants import EARTH_RATE
from ..theory import error_state as ES
from .params import Aided, Parameters, aided_layout, require_aided

N_STATES = len(ES.STATES)
IDX = {name: k for k, name in enumerate(ES.STATE_NAMES)}
#: the largest propagation step [s]
MAX_STEP = 1.0


# --------------------------------------------------------------------------
# the IMU as the filter sees it
# --------------------------------------------------------------------------

@dataclass(frozen=True)
class SensorModel:
    """One sensor triad as the filter models it, SI units, every axis alike.

    ``bias``: σ of the turn-on bias (a random constant) [rad/s | m/s²];
    ``noise``: white-noise density N (ARW [rad/√s], VRW [m/s/√s]);
    ``walk``: bias random walk K (rate random walk) [rad/s/√s | m/s²/√s];
    ``gm_sigma``, ``gm_tau``: the in-run instability as a first-order
    Gauss–Markov process of stationary σ [rad/s | m/s²] and correlation time [s].
    """

    bias: float = 0.0
    noise: float = 0.0
    walk: float = 0.0
    gm_sigma: float = 0.0
    gm_tau: float = 3600.0


@dataclass(frozen=True)
class IMUModel:
    """Gyros and accelerometers as the filter models them, with a name for tables."""

    gyro: SensorModel
    accel: SensorModel
    name: str = "IMU"


# --------------------------------------------------------------------------
# the aided flight
# --------------------------------------------------------------------------

def pattern(p: Parameters, a: Aided | None = None):
    """The aided flight: ``(segments, loss window (t0, t1) [s])``.

    Segments of :mod:`derivations.simulation.trajectories` (straight legs and
    coordinated level turns alternating in direction, the first to the right, see
    :func:`derivations.specification.params.aided_layout`), flown at ``p.speed``
    from heading north; the loss window is the end of the phase (``loss =
    straight``: t0 = t1 = duration) or the last turn (``loss = turn``).

    Parameters
    ----------
    p : Parameters
        The parameter set: reads ``p.speed`` [m/s], ``p.roll_rate`` [rad/s] and
        ``p.gravity`` [m/s²] (the turns' coordination), and ``p.aided`` unless ``a`` is given.
    a : Aided or None
        The aided phase (SI: ``duration`` [s], ``turn_angle`` and ``bank`` [rad],
        ``turn_interval`` [s], ``flown``, ``loss``); None (default): ``p.aided``.

    Returns
    -------
    tuple
        ``(segments, (t0, t1))``: the list of
        :class:`derivations.simulation.trajectories.Segment` of the aided phase, which
        lasts ``duration`` [s] (one straight leg when ``flown = straight``; with ``loss =
        turn`` it ends with the last turn); and the loss window [s from the start of
        aiding]: ``(duration, duration)``, or ``(duration − turn time, duration)`` for
        ``loss = turn``.

    Raises
    ------
    ParameterError
        No ``aided`` section (and no ``a``); ``loss = turn`` with ``flown = straight``; a
        turn that cannot be flown at the bank, roll rate and speed; a duration that holds
        no turn of the pattern (:func:`derivations.specification.params.aided_layout`;
        one line).
    """
    from ..simulation import trajectories as tr
    a = a or require_aided(p)
    q = dataclasses.replace(p, aided=a)
    first, k, t_turn = aided_layout(q)
    if k == 0:
        return [tr.straight(a.duration)], (a.duration, a.duration)
    segs = [tr.straight(first)]
    for j in range(k):
        sign = 1.0 if j % 2 == 0 else -1.0
        segs.append(tr.turn(sign * a.turn_angle, a.bank, p.roll_rate, p.speed, p.gravity))
        if a.loss == "straight" or j < k - 1:
            segs.append(tr.straight(a.turn_interval))
    window = (a.duration - t_turn, a.duration) if a.loss == "turn" else (a.duration, a.duration)
    return segs, window


def _grid_step(a: Aided) -> tuple[float, int]:
    """Propagation step h and the number of steps per GNSS interval (h ≤ MAX_STEP)."""
    interval = 1.0 / a.update_rate
    m = max(1, int(math.ceil(interval / MAX_STEP - 1e-9)))
    return interval / m, m


def _flight_inputs(segs, p: Parameters, h: float, earth: bool):
    """Per step (midpoints): heading, bank, f_n (N, U, E), ω_in, ω_c; and the grid times."""
    from ..simulation import trajectories as tr
    t, V, hd, roll, events = tr.sample(segs, p.speed, h)
    hm, rm = 0.5 * (hd[1:] + hd[:-1]), 0.5 * (roll[1:] + roll[:-1])
    vn, ve = V * np.cos(hd), V * np.sin(hd)
    an, ae = np.diff(vn) / h, np.diff(ve) / h
    n = len(t) - 1
    f_n = np.stack([an, np.full(n, p.gravity), ae])
    if earth:
        lat, R = p.latitude, p.radius
        vmn, vme = 0.5 * (vn[1:] + vn[:-1]), 0.5 * (ve[1:] + ve[:-1])
        Om = np.array([EARTH_RATE * math.cos(lat), EARTH_RATE * math.sin(lat), 0.0])[:, None]
        rho = np.stack([vme / R, vme * math.tan(lat) / R, -vmn / R])
        w_in, w_c = Om + rho, 2 * Om + rho
    else:
        w_in = w_c = np.zeros((3, n))
    return t, hm, rm, f_n, w_in, w_c, events


def _noise_psd(imu: IMUModel) -> dict:
    """Two-sided PSD of each noise group of :data:`ES.NOISE_GROUPS` (per axis)."""
    g, a = imu.gyro, imu.accel
    return {"gyro.white": g.noise ** 2, "accel.white": a.noise ** 2,
            "gyro.walk": g.walk ** 2, "accel.walk": a.walk ** 2,
            "gyro.gm": 2 * g.gm_sigma ** 2 / g.gm_tau if g.gm_sigma else 0.0,
            "accel.gm": 2 * a.gm_sigma ** 2 / a.gm_tau if a.gm_sigma else 0.0}


def _transition(F, G, q, h):
    """Φ and Q_d of one step (Van Loan): F (k, n, n), G (k, n, m), q (m,) two-sided PSD."""
    from scipy.linalg import expm
    k, n = F.shape[0], F.shape[1]
    GQG = np.einsum("kij,j,klj->kil", G, q, G)
    M = np.zeros((k, 2 * n, 2 * n))
    M[:, :n, :n] = -F
    M[:, :n, n:] = GQG
    M[:, n:, n:] = np.transpose(F, (0, 2, 1))
    E = expm(M * h)
    Phi = np.transpose(E[:, n:, n:], (0, 2, 1))
    Qd = Phi @ E[:, :n, n:]
    return Phi, 0.5 * (Qd + np.transpose(Qd, (0, 2, 1)))


#: the error sources of the budget, in table order: key -> label
SOURCES = {
    "initial.position": "initial position",
    "initial.velocity": "initial velocity",
    "initial.tilt": "initial tilt",
    "initial.heading": "initial heading",
    "gyro.bias": "gyro turn-on bias",
    "gyro.gm": "gyro in-run instability (Gauss–Markov)",
    "gyro.walk": "gyro rate random walk",
    "gyro.white": "gyro angle random walk",
    "accel.bias": "accelerometer turn-on bias",
    "accel.gm": "accelerometer in-run instability (Gauss–Markov)",
    "accel.walk": "accelerometer bias random walk",
    "accel.white": "accelerometer velocity random walk",
    "gnss.position": "GNSS position noise",
    "gnss.velocity": "GNSS velocity noise",
}


def _initial(imu: IMUModel, a: Aided) -> dict:
    """Each source's share of the initial covariance (diagonal), as vectors."""
    out = {k: np.zeros(N_STATES) for k in SOURCES}
    out["initial.position"][[IDX["dr_N"], IDX["dr_E"]]] = a.position_accuracy ** 2
    out["initial.velocity"][[IDX["dv_N"], IDX["dv_E"]]] = a.velocity_accuracy ** 2
    out["initial.tilt"][[IDX["psi_N"], IDX["psi_E"]]] = a.initial_tilt_accuracy ** 2
    out["initial.heading"][IDX["psi_U"]] = a.initial_heading_accuracy ** 2
    for ax in "XYZ":
        out["gyro.bias"][IDX[f"b_gyro_{ax}"]] = imu.gyro.bias ** 2
        out["accel.bias"][IDX[f"b_accel_{ax}"]] = imu.accel.bias ** 2
        out["gyro.gm"][IDX[f"m_gyro_{ax}"]] = imu.gyro.gm_sigma ** 2
        out["accel.gm"][IDX[f"m_accel_{ax}"]] = imu.accel.gm_sigma ** 2
    return out


# --------------------------------------------------------------------------
# the analysis
# --------------------------------------------------------------------------

@dataclass
class Analysis:
    """The covariance analysis of one IMU over the aided phase and the outage.

    ``time`` [s] from the start of aiding; ``sigma`` {state name: σ(t)} over the
    aided phase (the filter's posterior); ``loss_times`` the candidate losses
    (one, or every step of the last turn); ``loss`` the one taken (the
    candidate whose outage gives the largest horizontal σ); ``P_loss`` the
    covariance there; ``budget_loss`` {source: covariance} at the loss (they
    add up to ``P_loss``); ``outage_time`` [s since the loss] and
    ``outage_sigma`` (T, 2) σ of δp (N1, E1) after the worst loss,
    ``outage_budget`` {source: (T, 2)} the same per source (variances add).
    """

    imu: IMUModel
    aided: Aided
    earth: bool
    time: np.ndarray
    sigma: dict
    loss_times: np.ndarray
    loss: float
    P_loss: np.ndarray
    budget_loss: dict
    outage_time: np.ndarray
    outage_sigma: np.ndarray
    outage_budget: dict
    loss_sigma_all: dict = field(default_factory=dict)
    events: dict = field(default_factory=dict)

    def residuals(self) -> dict:
        """σ at the loss (SI): heading, tilt N/E, velocity N/E, gyro and accel biases.

        With ``loss = turn`` each is the largest over the candidate losses of
        the last turn (the loss may fall anywhere in it).
        """
        return residual_table(self.loss_sigma_all)

    def budget(self, quantity: str) -> dict:
        """σ of ``quantity`` (a state name) at the loss from each source alone [SI]."""
        k = IDX[quantity]
        return {s: float(math.sqrt(max(P[k, k], 0.0))) for s, P in self.budget_loss.items()}

    def outage_peak(self) -> float:
        """max over the outage of the per-axis σ of δp [m] (the larger axis)."""
        return float(self.outage_sigma.max())


#: the residuals reported at the loss: label -> state name
RESIDUALS = {"heading": "psi_U", "tilt N1": "psi_N", "tilt E1": "psi_E",
             "velocity N1": "dv_N", "velocity E1": "dv_E",
             "gyro bias X": "b_gyro_X", "gyro bias Y": "b_gyro_Y", "gyro bias Z": "b_gyro_Z",
             "accel bias X": "b_accel_X", "accel bias Y": "b_accel_Y", "accel bias Z": "b_accel_Z",
             "gyro in-run X": "m_gyro_X", "gyro in-run Y": "m_gyro_Y", "gyro in-run Z": "m_gyro_Z",
             "accel in-run X": "m_accel_X", "accel in-run Y": "m_accel_Y",
             "accel in-run Z": "m_accel_Z"}


def residual_table(loss_sigma_all: dict) -> dict:
    """σ at the loss of each residual of :data:`RESIDUALS`, the largest over the candidate losses.

    Parameters
    ----------
    loss_sigma_all : dict
        ``{state name: σ at each candidate loss}`` (:attr:`Analysis.loss_sigma_all`): the
        filter's 1σ of every state of ``error_state.STATE_NAMES`` in SI (δr [m], δv [m/s],
        ψ [rad], gyro biases [rad/s], accelerometer biases [m/s²]), an array over the
        candidate losses (one, or every step of the last turn).

    Returns
    -------
    dict
        ``{label: σ}`` in :data:`RESIDUALS` order (heading, tilt N1/E1, velocity N1/E1,
        gyro and accelerometer turn-on and in-run biases per axis X, Y, Z): the largest σ
        over the candidates [SI unit of the state].

    Raises
    ------
    KeyError
        A state of :data:`RESIDUALS` missing from ``loss_sigma_all``.
    """
    return {label: float(np.max(loss_sigma_all[name])) for label, name in RESIDUALS.items()}


def analyse(imu: IMUModel, p: Parameters, aided: Aided | None = None, earth: bool = True,
            outage: float | None = None) -> Analysis:
    """The covariance analysis of ``imu`` over the aided phase and the outage.

    ``aided`` overrides the parameter file's section (e.g. ``flown='straight'``
    through :meth:`Aided.with_overrides`); ``outage`` [s] the length of the
    outage analysed (default ``requirement.outage``). Cached on disk (keyed by
    the values, not the file name).

    Parameters
    ----------
    imu : IMUModel
        The gyros and accelerometers as the filter models them (SI; :class:`SensorModel`).
    p : Parameters
        The parameter set: the flight (``speed`` [m/s], ``latitude`` [rad], ``radius`` [m],
        ``gravity`` [m/s²], ``roll_rate`` [rad/s]), ``outage`` [s] and the ``aided`` section.
    aided : Aided or None
        The aided phase to analyse instead of ``p.aided`` (SI); None (default): ``p.aided``.
    earth : bool
        Keep the Earth rate, transport rate and Coriolis term in F (default True);
        False: the book's model.
    outage : float or None
        Length of the outage analysed after the loss [s]; None or 0 (default):
        ``p.outage``.

    Returns
    -------
    Analysis
        ``time`` [s from the start of aiding]; ``sigma`` ``{state: σ(t)}``, the filter's
        1σ (after the update at a fix) over the aided phase, SI; ``loss_times`` [s] the
        candidate losses and ``loss`` [s] the one taken (the candidate whose outage reaches
        the largest per-axis σ of δr); ``P_loss`` (19, 19) the covariance there (SI, state order
        ``error_state.STATE_NAMES``); ``budget_loss`` ``{source: (19, 19)}`` per key of
        :data:`SOURCES`, adding up to ``P_loss``; ``outage_time`` [s since the loss];
        ``outage_sigma`` (T, 2) the 1σ of δr (N1, E1) [m] after that loss;
        ``outage_budget`` ``{source: (T, 2)}`` the same per source [m] (their squares
        add); ``loss_sigma_all`` ``{state: σ at each candidate}``; ``events`` the flight's
        event times [s].

    Raises
    ------
    ParameterError
        No ``aided`` section and no ``aided`` given, or a pattern that cannot be flown
        (:func:`pattern`; one line).
    """
    a = aided or require_aided(p)
    q = dataclasses.replace(p, source="", aided=a)
    return _analyse_disk(imu, q, bool(earth), float(outage or p.outage))


@disk_cache
def _analyse_disk(imu, p, earth, outage):
    from threadpoolctl import threadpool_limits
    with threadpool_limits(1):           # small matrices: BLAS threads only contend
        return _analyse(imu, p, earth, outage)


def _analyse(imu: IMUModel, p: Parameters, earth: bool, outage: float) -> Analysis:
    from ..simulation import trajectories as tr
    a = p.aided
    h, m = _grid_step(a)
    segs, window = pattern(p, a)
    # the flight after the loss: the last turn is completed (it is in segs), then straight
    segs = segs + [tr.straight(outage + 2 * h)]
    t, hm, rm, f_n, w_in, w_c, events = _flight_inputs(segs, p, h, earth)
    n_steps = len(t) - 1
    Ffn, Gfn = ES.numeric_model()
    args = (hm, rm, f_n[0], f_n[1], f_n[2], w_in[0], w_in[1], w_in[2], w_c[0], w_c[1], w_c[2],
            p.gravity, p.radius, imu.gyro.gm_tau, imu.accel.gm_tau)
    # distinct steps only (straight legs repeat): Φ and the Q_d of each noise group
    key = np.round(np.stack([np.broadcast_to(np.asarray(x, float), (n_steps,)) for x in args[:11]]).T, 12)
    uniq, inv = np.unique(key, axis=0, return_inverse=True)
    inv = inv.reshape(-1)
    first = np.zeros(len(uniq), dtype=int)
    first[inv[::-1]] = np.arange(n_steps)[::-1]
    F = Ffn(*[np.asarray(x)[first] if np.ndim(x) else x for x in args])
    G = Gfn(*[np.asarray(x)[first] if np.ndim(x) else x for x in args])
    psd = _noise_psd(imu)
    groups = ES.NOISE_GROUPS
    Phi = None
    Qd = {}
    for gi, grp in enumerate(groups):
        qv = np.zeros(G.shape[-1])
        qv[3 * gi: 3 * gi + 3] = psd[grp]
        Ph, Q = _transition(F, G, qv, h)
        Phi = Ph if Phi is None else Phi
        Qd[grp] = Q
    # the sources' initial covariances and their process noise
    init = _initial(imu, a)
    src = list(SOURCES)
    S = len(src)
    P = np.zeros((S, N_STATES, N_STATES))
    for i, s in enumerate(src):
        P[i] = np.diag(init[s])
    Qsrc = np.zeros((len(uniq), S, N_STATES, N_STATES))
    for i, s in enumerate(src):
        if s in Qd:
            Qsrc[:, i] = Qd[s]
    # GNSS: position and velocity fixes
    H = np.zeros((4, N_STATES))
    for r, name in enumerate(("dr_N", "dr_E", "dv_N", "dv_E")):
        H[r, IDX[name]] = 1.0
    Rsrc = np.zeros((S, 4, 4))
    Rsrc[src.index("gnss.position")] = np.diag([a.position_accuracy ** 2] * 2 + [0.0, 0.0])
    Rsrc[src.index("gnss.velocity")] = np.diag([0.0, 0.0] + [a.velocity_accuracy ** 2] * 2)
    Rfull = Rsrc.sum(axis=0)
    n_aided = int(round(a.duration / h))
    cand = np.flatnonzero((t >= window[0] - 1e-9) & (t <= window[1] + 1e-9))
    cand = cand[cand <= n_aided]
    sig = np.zeros((n_aided + 1, N_STATES))
    stored = {}
    want = set(int(c) for c in cand)
    I = np.eye(N_STATES)
    sig[0] = np.sqrt(np.diag(P.sum(axis=0)))
    for k in range(n_aided):
        j = inv[k]
        Ph = Phi[j]
        P = Ph @ P @ Ph.T + Qsrc[j]
        if (k + 1) % m == 0:                       # a GNSS fix at t_{k+1}
            Pt = P.sum(axis=0)
            Sm = H @ Pt @ H.T + Rfull
            K = np.linalg.solve(Sm, H @ Pt).T
            A = I - K @ H
            P = A @ P @ A.T + K @ Rsrc @ K.T
            P = 0.5 * (P + np.transpose(P, (0, 2, 1)))
        sig[k + 1] = np.sqrt(np.clip(np.diag(P.sum(axis=0)), 0, None))
        if k + 1 in want:
            stored[k + 1] = P.copy()
    # the outage from each candidate loss: no updates
    n_out = int(round(outage / h))
    out_t = np.arange(n_out + 1) * h
    best = None
    for c in cand:
        Pc = stored[int(c)]
        r = np.zeros((n_out + 1, S, 2))
        Pk = Pc
        r[0] = Pk[:, [IDX["dr_N"], IDX["dr_E"]], [IDX["dr_N"], IDX["dr_E"]]]
        for k in range(n_out):
            j = inv[c + k]
            Pk = Phi[j] @ Pk @ Phi[j].T + Qsrc[j]
            r[k + 1] = Pk[:, [IDX["dr_N"], IDX["dr_E"]], [IDX["dr_N"], IDX["dr_E"]]]
        tot = np.sqrt(np.clip(r.sum(axis=1), 0, None))
        peak = float(tot.max())
        if best is None or peak > best[0]:
            best = (peak, int(c), tot, r)
    _, c, tot, r = best
    loss_all = {name: np.sqrt(np.clip([stored[int(cc)].sum(axis=0)[k, k] for cc in cand], 0, None))
                for name, k in IDX.items()}
    Pl = stored[c]
    return Analysis(imu=imu, aided=a, earth=earth, time=t[:n_aided + 1],
                    sigma={name: sig[:, k] for name, k in IDX.items()},
                    loss_times=t[cand], loss=float(t[c]), P_loss=Pl.sum(axis=0),
                    budget_loss={s: Pl[i] for i, s in enumerate(src)},
                    outage_time=out_t, outage_sigma=tot,
                    outage_budget={s: np.sqrt(np.clip(r[:, i], 0, None)) for i, s in enumerate(src)},
                    loss_sigma_all=loss_all, events=events)


def free_sigma(imu: IMUModel, p: Parameters, duration: float, P0=None, earth: bool = False,
               segments=None, h: float = 1.0):
    """σ of the position error (N1, E1) with no GNSS, from covariance ``P0``, along
    ``segments`` for ``duration`` [s]: ``(t, σ (T, 2))``.

    The outage of :func:`analyse` in isolation: with the default ``P0`` and one noise
    source it is the random rows' σ_r(t) of :mod:`derivations.specification.random_rows`
    (tested), computed here by Van Loan steps instead of closed forms.

    Parameters
    ----------
    imu : IMUModel
        The gyros and accelerometers as the filter models them (SI; :class:`SensorModel`).
    p : Parameters
        The parameter set: ``speed`` [m/s], ``gravity`` [m/s²], ``radius`` [m] and, with
        ``earth``, ``latitude`` [rad].
    duration : float
        Time propagated [s].
    P0 : ndarray or None
        Initial covariance (19, 19), SI, state order ``error_state.STATE_NAMES``, used as
        given; None (default): zero but for the bias states, each at its σ² of ``imu``
        (turn-on ``bias``, in-run ``gm_sigma``), so that only the IMU's noises and biases
        act.
    earth : bool
        Keep the Earth rate, transport rate and Coriolis term (default False: the book's
        model).
    segments : list of Segment or None
        The flight (:mod:`derivations.simulation.trajectories` segments, flown at
        ``p.speed`` from heading north), lasting at least ``duration`` + ``h``; None
        (default): straight flight.
    h : float
        Propagation step [s] (default 1 s).

    Returns
    -------
    tuple
        ``(t, sigma)``: ``t`` (T,) the times k·h [s], T = round(duration/h) + 1;
        ``sigma`` (T, 2) the 1σ of δr along N1 and E1 [m].
    """
    from threadpoolctl import threadpool_limits

    from ..simulation import trajectories as tr
    segs = list(segments) if segments else [tr.straight(duration + 2 * h)]
    t, hm, rm, f_n, w_in, w_c, _ = _flight_inputs(segs, p, h, earth)
    n = int(round(duration / h))
    Ffn, Gfn = ES.numeric_model()
    args = (hm[:n], rm[:n], f_n[0, :n], f_n[1, :n], f_n[2, :n], w_in[0, :n], w_in[1, :n], w_in[2, :n],
            w_c[0, :n], w_c[1, :n], w_c[2, :n], p.gravity, p.radius, imu.gyro.gm_tau, imu.accel.gm_tau)
    F, G = Ffn(*args), Gfn(*args)
    psd = _noise_psd(imu)
    q = np.concatenate([[psd[g]] * 3 for g in ES.NOISE_GROUPS])
    P = np.zeros((N_STATES, N_STATES)) if P0 is None else np.array(P0, dtype=float)
    if P0 is None:
        for ax in "XYZ":
            P[IDX[f"b_gyro_{ax}"], IDX[f"b_gyro_{ax}"]] = imu.gyro.bias ** 2
            P[IDX[f"b_accel_{ax}"], IDX[f"b_accel_{ax}"]] = imu.accel.bias ** 2
            P[IDX[f"m_gyro_{ax}"], IDX[f"m_gyro_{ax}"]] = imu.gyro.gm_sigma ** 2
            P[IDX[f"m_accel_{ax}"], IDX[f"m_accel_{ax}"]] = imu.accel.gm_sigma ** 2
    with threadpool_limits(1):
        Phi, Qd = _transition(F, G, q, h)
        out = np.zeros((n + 1, 2))
        out[0] = np.sqrt(np.clip([P[0, 0], P[1, 1]], 0, None))
        for k in range(n):
            P = Phi[k] @ P @ Phi[k].T + Qd[k]
            out[k + 1] = np.sqrt(np.clip([P[0, 0], P[1, 1]], 0, None))
    return np.arange(n + 1) * h, out
