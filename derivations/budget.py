"""The error budget: all six errors at once, and sharing δr between them.

Each row of Tables 1-2 spends the whole budget δr on one error alone. This
module puts all six together over one **composite flight** and allocates the
budget.

Composite flight
----------------
straight (60 s) → coordinated 180° heading turn at the bank γ → longitudinal
speed change dV → straight for T_S/2 + 120 s + 30 s (T_S of pyins' Earth),
with the parameter file's speed, altitude, latitude, roll rate and
acceleration. GNSS is lost at t = 0; every error is present from t = 0.

Window and the drift
--------------------
The peak is searched over [0, end of the manoeuvres + T_S/2 + 120 s] (the
``worst`` horizon of the five manoeuvre rows). The drift row is different: its
bound is the error *at the outage time* t_out, and a constant drift's error
grows without bound (over this ~49 min flight the drift alone at its table
bound reaches tens of δr). No table states a drift bound for that. The budget
therefore counts the drift as the table does: its contribution to the sum is
**held at its value at t_out** for t > t_out (``hold_drift=True``, the
default: "table reading"). The unheld, physical sum is reported as well
(``hold_drift=False``), to show why.

Worst case
----------
The runs are linear in the error magnitudes, so one single-component run per
component (3 gyro drifts, 3 gyro scale factors, 6 gyro misalignments, the same
for the accelerometers: 24 runs at the spec bounds) gives every combination by
superposition. The **linear worst case** is the maximum over time and over
the 2²⁴ sign combinations of |Σ sᵢ·cᵢ(t)|, found exactly per time step as the
largest vertex of the zonotope Σ ±cᵢ(t): max over unit u of Σ|cᵢ·u| (a fine
grid of u, then the signs sign(cᵢ·u) evaluated exactly). One **all-at-once
run** injects all 24 components with those signs and checks the
superposition (the drift hold is applied to it through a drift-only run with
the same signs).

Allocation
----------
Each row's response is linear in its error magnitude (every row's
``bounds.rows()[key].response`` is b times a function of t), so a bound
``sᵢ·specᵢ`` spends the share sᵢ·δr of the budget. Equal RSS shares
sᵢ = 1/√6 (Σsᵢ² = 1: the RSS of the six contributions is δr), or shares
∝ weights normalised to Σsᵢ² = 1. The RSS allocation holds for independent,
uncorrelated errors. Its *linear* worst case over the composite flight is not
δr: it is simulated, and the allocation is then **scaled by one calibrated
factor** k = 0.95·δr / (its simulated linear worst case) — "calibrated", not
derived — so that the recommended specification's simulated worst case lands
at 0.95·δr, inside [0.9, 1.0]·δr.

Nothing here prints; pyins' pandas warnings are silenced inside.
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import pandas as pd

from . import spec
from .params import ALLOCATION_METHODS, ParameterError, Parameters

ROW_KEYS = spec.ROW_KEYS
#: row key -> (pyins sensor, pyins error kind)
KIND = {"gyro.drift": ("gyro", "bias"), "gyro.scale_factor": ("gyro", "scale"),
        "gyro.misalignment": ("gyro", "misalignment"), "accel.bias": ("accel", "bias"),
        "accel.scale_factor": ("accel", "scale"), "accel.misalignment": ("accel", "misalignment")}
T_BEFORE = 60.0
MARGIN = 120.0
DEFAULT_DT = 0.5
#: where the calibrated allocation puts the simulated linear worst case, × δr
TARGET = 0.95
_ANGLES = 720


# --------------------------------------------------------------------------
# allocation (no simulation)
# --------------------------------------------------------------------------

def shares(p: Parameters, method: str | None = None) -> dict:
    """RSS shares sᵢ of the budget (Σ sᵢ² = 1) for ``method`` (default: the file's)."""
    method = method or p.allocation_method
    if method not in ALLOCATION_METHODS:
        raise ParameterError(f"allocation.method: {method!r} is not allowed; use one of "
                             f"{', '.join(ALLOCATION_METHODS)}")
    if method == "equal":
        return {k: 1 / math.sqrt(len(ROW_KEYS)) for k in ROW_KEYS}
    if not p.allocation_weights:
        raise ParameterError("allocation.weights: missing (the weighted allocation needs a weight per row)")
    w = dict(p.allocation_weights)
    norm = math.sqrt(sum(v * v for v in w.values()))
    return {k: w[k] / norm for k in ROW_KEYS}


def rss_allocation(p: Parameters, method: str | None = None) -> dict:
    """Bounds with RSS shares: sᵢ·specᵢ (SI). Equal: specᵢ/√6."""
    s = shares(p, method)
    return {k: s[k] * spec.bound(k, p) for k in ROW_KEYS}


# --------------------------------------------------------------------------
# the composite flight
# --------------------------------------------------------------------------

@lru_cache(maxsize=4)
def composite_trajectory(p: Parameters, dt: float = DEFAULT_DT):
    """Straight → 180° turn → speed change dV → straight ≥ T_S/2 (pyins input)."""
    from . import trajectories as tr
    g = tr._gravity(p.latitude, p.altitude)
    ts = max(tr.schuler_period(p.latitude, p.altitude, d) for d in ("north", "east"))
    segs = [tr.straight(T_BEFORE), tr.turn(math.pi, p.bank, p.roll_rate, p.speed, g),
            tr.speed_change(p.delta_v, p.acceleration), tr.straight(ts / 2 + MARGIN + 30.0)]
    return tr.concatenate(segs, p.speed, p.altitude, p.latitude, dt)


def window(p: Parameters, dt: float = DEFAULT_DT) -> tuple:
    from . import strapdown as sd
    return sd.window_for(composite_trajectory(p, dt), "schuler", p.outage, MARGIN)


def components():
    """All 24 (row key, pyins axis or pair) components."""
    from . import strapdown as sd
    return [(k, ax) for k in ROW_KEYS for ax in sd.axes_for(KIND[k][1])]


@lru_cache(maxsize=4)
def unit_runs(p: Parameters, dt: float = DEFAULT_DT) -> np.ndarray:
    """North/east error of each component run at its row's spec bound: (24, T, 2) [m]."""
    from . import strapdown as sd
    traj = composite_trajectory(p, dt)
    out = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for key, ax in components():
            sensor, kind = KIND[key]
            out.append(sd.simulate_error(traj, sensor, kind, ax, spec.bound(key, p)).values)
    arr = np.stack(out)
    arr.setflags(write=False)
    return arr


def _held(series: np.ndarray, t: np.ndarray, t_hold: float) -> np.ndarray:
    """series(min(t, t_hold)) along the time axis (-2)."""
    k = int(np.searchsorted(t, t_hold - 1e-9))
    k = min(k, len(t) - 1)
    out = np.array(series, copy=True)
    out[..., k:, :] = series[..., k:k + 1, :]
    return out


def _scaled(p, dt, magnitudes, hold_drift):
    """Component series at ``magnitudes`` {row: SI} (linearity), drift optionally held."""
    E = unit_runs(p, dt)
    t = composite_trajectory(p, dt).time
    scale = np.array([magnitudes[k] / spec.bound(k, p) for k, _ in components()])
    C = E * scale[:, None, None]
    if hold_drift:
        idx = [i for i, (k, _) in enumerate(components()) if k == "gyro.drift"]
        C[idx] = _held(C[idx], t, p.outage)
    return C


def _worst_signs(C: np.ndarray, mask: np.ndarray):
    """Signs maximising max_t |Σ sᵢ cᵢ(t)| over the masked times; exact per vertex."""
    th = np.linspace(0.0, math.pi, _ANGLES, endpoint=False)
    U = np.stack([np.cos(th), np.sin(th)])                 # (2, A)
    Cm = C[:, mask]
    best = (-1.0, 0, 0)
    for j in range(0, Cm.shape[1], 500):
        blk = np.abs(np.einsum("ntc,ca->nta", Cm[:, j:j + 500], U)).sum(0)
        k = np.unravel_index(int(np.argmax(blk)), blk.shape)
        if blk[k] > best[0]:
            best = (float(blk[k]), j + int(k[0]), int(k[1]))
    _, ti, ai = best
    s = np.sign(Cm[:, ti] @ U[:, ai])
    s[s == 0] = 1.0
    return s


@dataclass
class Combined:
    """The six errors together over the composite flight (one magnitude set)."""
    magnitudes: dict            # row -> SI magnitude on every axis
    hold_drift: bool
    signs: tuple                # one per component (order of :func:`components`)
    linear_peak: float          # [m] worst sign combination, superposed
    linear_time: float          # [s]
    row_peaks: dict             # row -> [m] each row alone (its worst signs), same window
    all_at_once_peak: float     # [m] the all-at-once run (drift hold applied)
    all_at_once_time: float
    linearity_error: float      # max |all-at-once − superposed| / linear_peak
    window: tuple
    delta_r: float
    series: pd.DataFrame        # time -> superposed, all_at_once |δr| [m]

    @property
    def ratio(self) -> float:
        """Linear worst case / δr."""
        return self.linear_peak / self.delta_r

    @property
    def all_at_once_ratio(self) -> float:
        return self.all_at_once_peak / self.delta_r

    @property
    def sum_of_rows(self) -> float:
        """Σ of the rows' own peaks / δr (the table arithmetic's linear sum)."""
        return sum(self.row_peaks.values()) / self.delta_r

    @property
    def rss_of_rows(self) -> float:
        """RSS of the rows' own peaks / δr (independent errors)."""
        return math.sqrt(sum(v * v for v in self.row_peaks.values())) / self.delta_r


def _run_all(p, dt, comps_mags):
    from . import strapdown as sd
    traj = composite_trajectory(p, dt)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return sd.simulate_errors(traj, comps_mags).values


@lru_cache(maxsize=16)
def _combined(p, dt, mags, hold_drift, check):
    magnitudes = dict(mags)
    t = composite_trajectory(p, dt).time
    t0, t1 = window(p, dt)
    mask = (t >= t0 - 1e-9) & (t <= t1 + 1e-9)
    C = _scaled(p, dt, magnitudes, hold_drift)
    s = _worst_signs(C, mask)
    sup = np.tensordot(s, C, axes=1)
    norm = np.hypot(*sup.T)
    k = int(np.argmax(norm[mask]))
    comps = components()
    row_peaks = {}
    for key in ROW_KEYS:
        idx = [i for i, (kk, _) in enumerate(comps) if kk == key]
        rs = _worst_signs(C[idx], mask)
        row_peaks[key] = float(np.max(np.hypot(*np.tensordot(rs, C[idx], axes=1)[mask].T)))
    aao, aao_t, lin = float("nan"), float("nan"), float("nan")
    aao_norm = np.full_like(norm, np.nan)
    if check:
        inj = [(KIND[key][0], KIND[key][1], ax, si * magnitudes[key])
               for (key, ax), si in zip(comps, s)]
        A = _run_all(p, dt, inj)
        if hold_drift:
            D = _run_all(p, dt, [c for c, (key, _) in zip(inj, comps) if key == "gyro.drift"])
            A = A - D + _held(D, t, p.outage)
        aao_norm = np.hypot(*A.T)
        j = int(np.argmax(aao_norm[mask]))
        aao, aao_t = float(aao_norm[mask][j]), float(t[mask][j])
        lin = float(np.max(np.abs(A[mask] - sup[mask])) / norm[mask][k])
    series = pd.DataFrame({"superposed": norm, "all_at_once": aao_norm},
                          index=pd.Index(t, name="time"))
    return Combined(magnitudes, hold_drift, tuple(float(x) for x in s), float(norm[mask][k]),
                    float(t[mask][k]), row_peaks, aao, aao_t, lin, (float(t0), float(t1)),
                    p.delta_r, series)


def combined(p: Parameters, magnitudes: dict | None = None, dt: float = DEFAULT_DT,
             hold_drift: bool = True, check: bool = True) -> Combined:
    """All six errors at ``magnitudes`` (default: the spec bounds) at worst-case signs."""
    mags = magnitudes or {k: spec.bound(k, p) for k in ROW_KEYS}
    key = tuple((k, float(mags[k])) for k in ROW_KEYS)
    return _combined(p, float(dt), key, bool(hold_drift), bool(check))


# --------------------------------------------------------------------------
# the recommended specification: calibrated allocation
# --------------------------------------------------------------------------

@dataclass
class Allocation:
    method: str
    shares: dict                # row -> RSS share sᵢ (Σ sᵢ² = 1)
    rss: dict                   # row -> sᵢ·specᵢ [SI]
    rss_ratio: float            # simulated linear worst case of ``rss`` / δr
    scale: float                # calibrated k = TARGET / rss_ratio
    bounds: dict                # row -> k·sᵢ·specᵢ [SI]: the recommended specification
    dt: float


@lru_cache(maxsize=16)
def _allocation(p, method, dt):
    s = shares(p, method)
    rss = rss_allocation(p, method)
    r = combined(p, rss, dt, check=False).ratio
    k = TARGET / r
    return Allocation(method, s, rss, r, k, {key: k * v for key, v in rss.items()}, dt)


def allocation(p: Parameters, method: str | None = None, dt: float = DEFAULT_DT) -> Allocation:
    """The recommended (calibrated) allocation for ``method`` (default: the file's)."""
    method = method or p.allocation_method
    shares(p, method)                       # validates the method / weights
    return _allocation(p, method, float(dt))


def json_extra(p: Parameters, method: str | None = None, dt: float = DEFAULT_DT) -> dict:
    """Per-row additions to the CLI JSON: ``allocated`` (SI) and how it was made."""
    a = allocation(p, method, dt)
    return {k: {"allocated": a.bounds[k], "allocated_display": spec.display(k, a.bounds[k]),
                "allocation_method": a.method, "allocation_share": a.shares[k],
                "allocation_rss": a.rss[k], "allocation_scale": a.scale} for k in ROW_KEYS}


def table(p: Parameters, a: Allocation) -> pd.DataFrame:
    """Spec, RSS share and recommended (allocated) bound per row, display units."""
    rows = []
    for k in ROW_KEYS:
        sensor, error = spec.LABEL[k]
        rows.append({"sensor": sensor, "error": error,
                     "separate bound (spec)": spec.display(k, spec.bound(k, p)),
                     "RSS share": f"{a.shares[k]:.3f}",
                     "RSS allocation": spec.display(k, a.rss[k]),
                     "recommended (allocated)": spec.display(k, a.bounds[k]),
                     "allocated/spec": f"{a.bounds[k] / spec.bound(k, p):.3f}"})
    return pd.DataFrame(rows).set_index(["sensor", "error"])


# --------------------------------------------------------------------------
# sensitivity (generated module only)
# --------------------------------------------------------------------------

def sensitivity(p: Parameters, field: str, values) -> pd.DataFrame:
    """Each spec bound (display unit) against one parameter, by ``spec.bound``.

    ``values`` are SI floats of ``field`` (outage [s], delta_r [m], bank [rad]).
    """
    data = {k: [spec.in_unit(k, spec.bound(k, p.with_overrides(**{field: float(v)})))[0]
                for v in values] for k in ROW_KEYS}
    return pd.DataFrame(data, index=pd.Index(np.asarray(values, dtype=float), name=field))


def plot_sensitivity(p: Parameters, field: str, values, xscale: float, xlabel: str):
    """Six panels, one per row, bound (display unit) against ``field``."""
    import matplotlib.pyplot as plt
    df = sensitivity(p, field, values)
    fig, axes = plt.subplots(2, 3, figsize=(10, 5.2), sharex=True)
    for ax, k in zip(axes.flat, ROW_KEYS):
        ax.plot(df.index / xscale, df[k], color="tab:blue")
        ax.axvline(getattr(p, field) / xscale, color="grey", ls="--", lw=1)
        sensor, error = spec.LABEL[k]
        ax.set_title(f"{sensor} {error}", fontsize=9)
        ax.set_ylabel(spec.in_unit(k, 1.0)[1])
        ax.set_yscale("log")
        ax.grid(True, which="both", alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel(xlabel)
    fig.tight_layout()
    return fig


def plot_combined(c_spec: Combined, c_alloc: Combined, p: Parameters):
    """|δr|(t)/δr over the composite flight: at the separate bounds and allocated."""
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
    for ax, c, title in ((axes[0], c_spec, "all at the separate bounds"),
                         (axes[1], c_alloc, "all at the recommended (allocated) bounds")):
        t = c.series.index.values / 60
        ax.plot(t, c.series["superposed"] / p.delta_r, color="tab:blue", lw=2,
                label="superposition, worst signs")
        ax.plot(t, c.series["all_at_once"] / p.delta_r, color="tab:orange", lw=1, ls="--",
                label="all-at-once run")
        ax.axhline(1.0, color="k", ls=":", lw=1)
        ax.axvline(c.window[1] / 60, color="grey", lw=0.8)
        ax.set_xlabel("time from the loss of GNSS [min]")
        ax.set_ylabel("|δr| / δr")
        ax.set_title(title, fontsize=10)
        ax.grid(True, alpha=0.3)
    axes[1].legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    return fig
