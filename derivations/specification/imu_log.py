"""A static IMU log read as the filter's figures: Allan deviation (allantools) and its fit.

It holds the log's reading and writing (:func:`read_log`, a :class:`Log`; :func:`write_log`;
:func:`simulate`, a log of known noise), the Allan deviation and its fit (:func:`allan`,
:func:`fit_channel` and :func:`fit_log`, a :class:`ChannelFit` per channel;
:func:`replicate_basis`, the bootstrap's replicates; :func:`factors`), what a log gives
(:func:`figures`, the worst axis of each sensor; :func:`assess`, the data of ``predict
--log``; :func:`shown`, a coefficient in its datasheet unit) and :func:`judge` (the log
against the requirements a static log tests).

Key facts: a log is CSV text (UTF-8, one header line) with the columns ``time`` [s],
``gyro_x/y/z`` [rad/s] and ``accel_x/y/z`` [m/s²] in any order, each optionally with its
unit in brackets (``gyro_x [deg/s]``, read by pint, of the column's dimension); uniformly
sampled (step within :data:`JITTER` of the median), at least :data:`MIN_SAMPLES` samples.
Anything else is refused with a one-line :class:`LogError` (the command line's exit 2). The
unit is static on a bench: each channel's mean (turn-on bias, Earth rate, gravity) is
removed. Each channel is fitted with σ²(τ) = N²/τ + (c·B)² + K²·τ/3, c = √(2 ln 2/π) (IEEE
Std 952), by weighted non-negative least squares at octave τ from :data:`FIRST_M` samples:
N [rad/√s | m/s/√s], B [rad/s | m/s²], K [rad/s/√s | m/s²/√s], each with a
:data:`CONFIDENCE` (95 %) interval from a parametric bootstrap of :data:`REPLICATES` logs; a
term that dominates fewer than two points is *not resolved* (interval [0, u]). A bias
instability B enters the filter as a Gauss–Markov σ = (c/p)·B
(:mod:`derivations.specification.filter_figures`).

The method in detail: docs/modules/specification_imu_log.md.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from ..common.cache import disk_cache
from ..common.constants import EARTH_RATE, STANDARD_GRAVITY

#: column -> SI unit
COLUMNS = {"time": "s", "gyro_x": "rad/s", "gyro_y": "rad/s", "gyro_z": "rad/s",
           "accel_x": "m/s^2", "accel_y": "m/s^2", "accel_z": "m/s^2"}
CHANNELS = tuple(c for c in COLUMNS if c != "time")
#: the shortest log the fit accepts (samples)
MIN_SAMPLES = 4096
#: the largest log file read [bytes]
MAX_FILE_BYTES = 2 << 30
#: the relative jitter of the time step allowed
JITTER = 0.01
#: averaging factors below this many samples are left out of the fit
FIRST_M = 16
#: replicate logs of the bootstrap
REPLICATES = 48
#: the coverage of the reported intervals
CONFIDENCE = 0.95
#: each term's noise type as allantools' frequency-noise exponent alpha
_ALPHA = {"N": 0, "B": -1, "K": -2}
#: allantools' Kasdin exponent b (phase-noise type) of each term read as frequency data
_KASDIN_B = {"N": 0, "B": -1, "K": -2}


class LogError(ValueError):
    """The log cannot be read; the message is one line naming the file and what is wrong."""

    def __init__(self, message):
        super().__init__(" ".join(str(message).split()))


@dataclass(frozen=True)
class Log:
    source: str
    time: np.ndarray            # [s]
    rate: float                 # sampling rate [Hz]
    data: dict                  # channel -> SI samples


_HEADER = re.compile(r"\s*(?P<name>[A-Za-z_]+)\s*(?:\[(?P<unit>[^\]]*)\])?\s*")


def _unit_factor(col: str, unit_text: str | None, where: str) -> float:
    """Factor from the column's stated unit to its SI unit (pint; dimension checked)."""
    if unit_text is None or not unit_text.strip():
        return 1.0
    from .params import UREG
    si = COLUMNS[col]
    try:
        q = UREG.Quantity(1.0, UREG.parse_units(unit_text.strip()))
    except Exception:
        raise LogError(f"{where}: column {col!r}: {unit_text.strip()!r} is not a unit pint knows; "
                       f"give it in {si} or a unit of the same kind") from None
    try:
        return float(q.to(si).magnitude)
    except Exception:
        raise LogError(f"{where}: column {col!r}: {unit_text.strip()!r} is not convertible to "
                       f"{si}") from None


def read_log(path) -> Log:
    """Read and check a static IMU log (format in the module docstring).

    Parameters
    ----------
    path : str or path-like
        The CSV file.

    Returns
    -------
    Log
        ``source`` the path as given (str); ``time`` (n,) the sample times [s]; ``rate``
        the sampling rate [Hz], 1 over the median step; ``data`` ``{channel: (n,)}`` the
        six channels of :data:`CHANNELS` in SI (gyros [rad/s], accelerometers [m/s²]), as
        read (the mean not removed).

    Raises
    ------
    LogError
        One line naming the file: it is missing, a directory, not a regular file, larger
        than :data:`MAX_FILE_BYTES` (2 GiB), unreadable, binary (a NUL byte in its first
        MiB), not UTF-8 or empty; a header column is not one of :data:`COLUMNS`, is given
        twice, or has a unit pint does not know or of another dimension; a column is
        missing; the rows are not a CSV table of the header's columns; a value is not a
        finite number; there are fewer than :data:`MIN_SAMPLES` samples; the time does not
        increase, or a step departs from the median by more than :data:`JITTER` (1 %).
    """
    import pandas as pd
    where = f"log {path}"
    p = Path(path)
    try:
        if p.is_dir():
            raise LogError(f"{where}: is a directory, not a file")
        if not p.exists():
            raise LogError(f"{where}: not found")
        if not p.is_file():
            raise LogError(f"{where}: not a regular file")
        if p.stat().st_size > MAX_FILE_BYTES:
            raise LogError(f"{where}: larger than {MAX_FILE_BYTES >> 30} GiB")
        raw = p.read_bytes()
    except PermissionError:
        raise LogError(f"{where}: cannot be read (permission denied)") from None
    except OSError as exc:
        raise LogError(f"{where}: cannot be read ({exc.strerror or type(exc).__name__})") from None
    if b"\x00" in raw[:1 << 20]:
        raise LogError(f"{where}: a binary file, not CSV text")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise LogError(f"{where}: not UTF-8 text (byte {exc.start})") from None
    lines = text.splitlines()
    if not lines or not lines[0].strip():
        raise LogError(f"{where}: empty; the first line must be the header "
                       f"({', '.join(COLUMNS)})")
    header = [h for h in lines[0].split(",")]
    cols, factors = [], []
    for h in header:
        m = _HEADER.fullmatch(h)
        name = m["name"] if m else h.strip()
        if m is None or name not in COLUMNS:
            raise LogError(f"{where}: header column {h.strip()!r} is not one of "
                           f"{', '.join(COLUMNS)} (optionally with a unit in brackets)")
        if name in cols:
            raise LogError(f"{where}: column {name!r} given twice")
        cols.append(name)
        factors.append(_unit_factor(name, m["unit"], where))
    missing = [c for c in COLUMNS if c not in cols]
    if missing:
        raise LogError(f"{where}: missing column {missing[0]!r} (needed: {', '.join(COLUMNS)})")
    import io
    try:
        frame = pd.read_csv(io.StringIO(text), header=0, names=cols, dtype=str,
                            skip_blank_lines=True, keep_default_na=False)
    except Exception as exc:          # ragged rows and the like
        raise LogError(f"{where}: not a CSV table of {len(cols)} columns ({type(exc).__name__})") from None
    data = {}
    for c, fac in zip(cols, factors):
        vals = pd.to_numeric(frame[c].str.strip(), errors="coerce")
        bad = np.flatnonzero(~np.isfinite(vals.to_numpy(dtype=float)))
        if bad.size:
            row = int(bad[0])
            raise LogError(f"{where}: row {row + 2}, column {c!r}: {frame[c].iloc[row]!r} is not a "
                           "finite number")
        data[c] = vals.to_numpy(dtype=float) * fac
    n = len(data["time"])
    if n < MIN_SAMPLES:
        raise LogError(f"{where}: {n} samples, too short; the fit needs at least {MIN_SAMPLES}")
    dt = np.diff(data["time"])
    step = float(np.median(dt))
    if not step > 0 or np.any(dt <= 0):
        k = int(np.flatnonzero(dt <= 0)[0]) if np.any(dt <= 0) else 0
        raise LogError(f"{where}: row {k + 3}: time does not increase")
    if np.max(np.abs(dt - step)) > JITTER * step:
        k = int(np.argmax(np.abs(dt - step)))
        raise LogError(f"{where}: row {k + 3}: the time step {dt[k]:.6g} s departs from the median "
                       f"{step:.6g} s by more than {100 * JITTER:g} %: the log must be uniformly sampled")
    t = data.pop("time")
    return Log(str(path), t, 1.0 / step, data)


def write_log(path, time, data: dict, units: dict | None = None) -> None:
    """Write a log in the format above (SI, or ``units`` per column: factor from SI, label).

    Parameters
    ----------
    path : str or path-like
        The file written (UTF-8 text, replaced if it exists).
    time : array_like
        ``(n,)``: the sample times [s], written as given.
    data : dict
        ``{channel: (n,)}`` for each channel of :data:`CHANNELS`, SI (gyros [rad/s],
        accelerometers [m/s²]).
    units : dict or None
        ``{column: (factor, label)}``: a channel is written as its SI value times
        ``factor``, its header as ``"name [label]"`` (e.g. ``{"gyro_x": (180 / math.pi,
        "deg/s")}``); a ``"time"`` entry labels the header only (its factor is not
        applied: the times are written as given). None (default): every column in SI.
    """
    cols = ["time"] + list(CHANNELS)
    units = units or {}
    heads = [c if c not in units else f"{c} [{units[c][1]}]" for c in cols]
    arr = np.column_stack([np.asarray(time)] + [np.asarray(data[c]) * (units[c][0] if c in units else 1.0)
                                                 for c in CHANNELS])
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(",".join(heads) + "\n")
        np.savetxt(fh, arr, delimiter=",", fmt="%.12g")


# --------------------------------------------------------------------------
# the Allan deviation and its fit
# --------------------------------------------------------------------------

def _factors():
    """(c, the white-term basis, the RRW basis) from the derivation: σ² = a/τ + c²B² + K²τ/3."""
    import sympy as sp

    from ..theory import allan as AL
    av = AL.psd_allan_variance()
    c = float(AL.bias_instability_factor())
    kw = float(sp.simplify(av["white"] * AL.tau / AL.N ** 2))        # 1
    kr = float(sp.simplify(av["rate_walk"] / (AL.K ** 2 * AL.tau)))   # 1/3
    return c, kw, kr


@lru_cache(maxsize=None)
def factors():
    """The factors of the fitted Allan variance σ²(τ) = kw·N²/τ + c²·B² + kr·K²·τ, derived.

    From the PSD integrals of :mod:`derivations.theory.allan` (SymPy), kept in the process.

    Returns
    -------
    tuple
        ``(c, kw, kr)`` (floats): c = √(2 ln 2/π) ≈ 0.664, the IEEE 952 bias-instability
        factor (σ/B of the flicker floor); kw = 1, the white term's σ²·τ/N²; kr = 1/3, the
        rate random walk's σ²/(K²·τ).
    """
    return _factors()


def allan(y: np.ndarray, rate: float):
    """Overlapping Allan deviation of a rate signal (allantools), octave τ from FIRST_M samples.

    Returns ``(taus [s], adev, m)``.

    Parameters
    ----------
    y : ndarray
        ``(n,)``: one channel's samples, a rate signal (frequency data) in SI (gyro
        [rad/s], accelerometer [m/s²]); its mean is removed.
    rate : float
        Sampling rate [Hz].

    Returns
    -------
    tuple
        ``(taus, adev, m)``: the averaging times [s] m/rate; the overlapping Allan
        deviation at each (``allantools.oadev``) [unit of ``y``]; the averaging factors m
        (int): the octaves 2^k from :data:`FIRST_M` (16) up to n/4 samples.
    """
    import allantools
    n = len(y)
    ms = 2 ** np.arange(int(math.log2(FIRST_M)), int(math.floor(math.log2(n / 4))) + 1)
    taus, ad, _, _ = allantools.oadev(np.asarray(y, dtype=float) - np.mean(y), rate=rate,
                                      data_type="freq", taus=ms / rate)
    m = np.round(taus * rate).astype(int)
    return taus, ad, m


def _design(taus):
    c, kw, kr = factors()
    return np.stack([kw / taus, np.full_like(taus, c ** 2), kr * taus], axis=1)


def _edf(terms, m, n):
    dom = np.argmax(terms, axis=1)
    alpha = np.array([_ALPHA["N"], _ALPHA["B"], _ALPHA["K"]])[dom]
    return np.array([_greenhall(int(a), int(mm), int(n)) for a, mm in zip(alpha, m)])


@lru_cache(maxsize=None)
def _greenhall(alpha: int, m: int, n: int) -> float:
    """allantools' Greenhall EDF of the overlapping Allan variance (d = 2) of noise
    exponent ``alpha`` at averaging factor ``m`` over ``n`` samples. It depends on
    those three integers only, and a fit asks it for the same few thousands of
    times (pure Python: 6.5 s of a ``predict --log``, kept here)."""
    import allantools
    return allantools.edf_greenhall(alpha=alpha, d=2, m=m, N=n, overlapping=True, modified=False)


def _fit(taus, avar, m, n, iterations: int = 4):
    """Weighted non-negative least squares of σ² = N²/τ + (cB)² + K²τ/3: (N, B, K), edf, terms."""
    from scipy.optimize import nnls
    A = _design(taus)
    w = 1.0 / avar ** 2
    for _ in range(iterations):
        th, _ = nnls(A * np.sqrt(w)[:, None], avar * np.sqrt(w))
        model = A @ th
        terms = A * th
        edf = _edf(terms, m, n)
        w = edf / (2 * np.maximum(model, 1e-300) ** 2)
    return np.sqrt(th), edf, terms


@disk_cache
def replicate_basis(n: int, rate: float, replicates: int = REPLICATES, seed: int = 952):
    """Allan variances of unit-coefficient replicate noises (allantools' Kasdin generator).

    For each replicate: the Allan variances of a white (N = 1), a flicker (B = 1)
    and a rate-random-walk (K = 1) series and their pairwise cross terms (from the
    Allan variances of their pairwise sums), so that the Allan variance of
    N·w + B·f + K·r is a quadratic form in (N, B, K).
    Returns ``(taus, m, array (replicates, 6, len(taus)))``. Cached on disk.

    Parameters
    ----------
    n : int
        Samples of each replicate series (the log's length).
    rate : float
        Sampling rate [Hz].
    replicates : int
        Number of replicates (default :data:`REPLICATES`, 48).
    seed : int
        Seed of NumPy's global generator, which allantools' ``Noise`` draws from (default
        952; the generator's state is restored afterwards).

    Returns
    -------
    tuple
        ``(taus, m, basis)``: ``taus`` [s] and ``m`` as :func:`allan`'s; ``basis``
        (replicates, 6, len(taus)): per replicate the Allan variances a_w, a_f, a_r of the
        unit white, flicker and rate-random-walk series (per unit SI coefficient squared),
        then the cross terms c_wf, c_wr, c_fr (e.g. c_wf = (AVAR(w + f) − a_w − a_f)/2), so
        that AVAR(N·w + B·f + K·r) = N²a_w + B²a_f + K²a_r + 2NB·c_wf + 2NK·c_wr + 2BK·c_fr.
    """
    import allantools
    tau0 = 1.0 / rate
    # the discrete variance of a unit-coefficient series: the one-sided PSD of the
    # IEEE term, 2·S(f), equals allantools' g_b·f^b for qd = 1 times qd
    from ..theory import allan as AL
    import sympy as sp
    qd = {}
    for key, term in (("N", "white"), ("B", "flicker"), ("K", "rate_walk")):
        b = _KASDIN_B[key]
        g_unit = allantools.Noise(nr=2, qd=1.0, b=b).phase_psd_from_qd(tau0)
        S = AL.PSD[term].subs({AL.N: 1, AL.B: 1, AL.K: 1})
        coef = float(sp.simplify(2 * S / AL.f ** b))
        qd[key] = coef / g_unit
    state = np.random.get_state()
    np.random.seed(seed)
    out = []
    try:
        for _ in range(replicates):
            series = {}
            for key in ("N", "B", "K"):
                g = allantools.Noise(nr=int(n), qd=qd[key], b=_KASDIN_B[key])
                g.generateNoise()
                series[key] = g.time_series
            w, f, r = series["N"], series["B"], series["K"]
            rows = []
            for y in (w, f, r, w + f, w + r, f + r):
                taus, ad, m = allan(y, rate)
                rows.append(ad ** 2)
            out.append(rows)
    finally:
        np.random.set_state(state)
    out = np.array(out)
    aw, af, ar = out[:, 0], out[:, 1], out[:, 2]
    cross = np.stack([(out[:, 3] - aw - af) / 2, (out[:, 4] - aw - ar) / 2, (out[:, 5] - af - ar) / 2], axis=1)
    return taus, m, np.concatenate([out[:, :3], cross], axis=1)


@dataclass(frozen=True)
class ChannelFit:
    """The fit of one channel: coefficients (SI), their intervals, the curve.

    ``N`` [rad/√s | m/s/√s], ``B`` [rad/s | m/s²], ``K`` [rad/s/√s | m/s²/√s];
    ``interval[name] = (lo, hi)``; ``resolved[name]`` whether the log resolves
    the term; ``taus``, ``adev``, ``adev_lo``/``adev_hi`` (the points' chi-square
    intervals at ``confidence``, 95 % by default), ``model`` the fitted deviation.
    """

    channel: str
    N: float
    B: float
    K: float
    interval: dict
    resolved: dict
    taus: np.ndarray
    adev: np.ndarray
    adev_lo: np.ndarray
    adev_hi: np.ndarray
    model: np.ndarray
    confidence: float


def fit_channel(y, rate: float, channel: str = "", confidence: float = CONFIDENCE,
                replicates: int = REPLICATES) -> ChannelFit:
    """Fit N, B, K to one channel with bootstrap intervals (module docstring).

    Parameters
    ----------
    y : ndarray
        ``(n,)``: one channel's samples in SI (gyro [rad/s], accelerometer [m/s²]).
    rate : float
        Sampling rate [Hz].
    channel : str
        The channel's name, kept in the result (e.g. ``"gyro_x"``; default ``""``).
    confidence : float
        Coverage of the intervals, in (0, 1) (default :data:`CONFIDENCE`, 0.95).
    replicates : int
        Replicate logs of the bootstrap (default :data:`REPLICATES`, 48).

    Returns
    -------
    ChannelFit
        ``N`` [rad/√s | m/s/√s], ``B`` [rad/s | m/s²], ``K`` [rad/s/√s | m/s²/√s], the
        fitted coefficients (≥ 0); ``interval`` ``{name: (lo, hi)}`` at ``confidence``, in
        the same units: for a resolved term with at least three positive replicate
        estimates the estimate times exp(±z·s) (lo 0 when fewer than ``confidence`` of the
        replicates are positive), else [0, u]; ``resolved`` ``{name: bool}`` (the term
        dominates at two or more points and is positive); ``taus`` [s]; ``adev`` the
        points and ``adev_lo``, ``adev_hi`` their chi-square interval at ``confidence``
        (Greenhall's edf), ``model`` the fitted deviation at ``taus`` [unit of ``y``];
        ``channel``; ``confidence``.

    Raises
    ------
    ValueError
        The replicates' τ grid differs from the log's (an internal inconsistency).
    """
    import allantools
    from scipy.stats import norm
    n = len(y)
    taus, ad, m = allan(y, rate)
    avar = ad ** 2
    th, edf, terms = _fit(taus, avar, m, n)
    lo_hi = [allantools.confidence_interval(d, e, ci=confidence) for d, e in zip(ad, edf)]
    adev_lo = np.array([x[0] for x in lo_hi])
    adev_hi = np.array([x[1] for x in lo_hi])
    names = ("N", "B", "K")
    dominant = np.argmax(terms, axis=1)
    resolved = {nm: bool(np.sum(dominant == k) >= 2 and th[k] > 0) for k, nm in enumerate(names)}
    btaus, bm, basis = replicate_basis(int(n), float(rate), int(replicates))
    if len(btaus) != len(taus) or not np.allclose(btaus, taus):
        raise ValueError("replicate grid differs from the log's")
    N_, B_, K_ = th
    coef = np.array([N_ ** 2, B_ ** 2, K_ ** 2, 2 * N_ * B_, 2 * N_ * K_, 2 * B_ * K_])
    reps = []
    for b in basis:
        av_r = np.tensordot(coef, b, axes=1)
        reps.append(_fit(taus, np.maximum(av_r, 1e-300), m, n)[0])
    reps = np.array(reps)
    z = float(norm.ppf(0.5 + confidence / 2))
    A = _design(taus)
    interval = {}
    for k, nm in enumerate(names):
        positive = reps[:, k] > 0
        if resolved[nm] and positive.sum() >= 3:
            s = float(np.std(np.log(reps[positive, k])))
            lo = th[k] * math.exp(-z * s) if positive.mean() >= confidence else 0.0
            interval[nm] = (float(lo), float(th[k] * math.exp(z * s)))
        else:
            # the term alone may not exceed any point's upper bound
            u = float(np.sqrt(np.min(adev_hi ** 2 / A[:, k])))
            interval[nm] = (0.0, u)
    model = np.sqrt(A @ (th ** 2))
    return ChannelFit(channel, float(N_), float(B_), float(K_), interval, resolved, taus, ad,
                      adev_lo, adev_hi, model, confidence)


def fit_log(log: Log, **kw) -> dict:
    """``{channel: ChannelFit}`` for the six channels of ``log``.

    Parameters
    ----------
    log : Log
        A log of :func:`read_log` (SI samples, rate [Hz]).
    **kw : dict
        ``confidence`` and ``replicates``, passed to :func:`fit_channel`.

    Returns
    -------
    dict
        ``{channel: ChannelFit}`` for each channel of :data:`CHANNELS` (SI, as
        :func:`fit_channel`'s).
    """
    return {c: fit_channel(log.data[c], log.rate, c, **kw) for c in CHANNELS}


#: the random rows of the specification the fits give: row -> (sensor, coefficient)
ROWS = {"gyro.arw": ("gyro", "N"), "gyro.bias_instability": ("gyro", "B"),
        "accel.vrw": ("accel", "N"), "accel.bias_instability": ("accel", "B")}


def figures(fits: dict) -> dict:
    """The worst axis of each sensor: ``{row: (value, (lo, hi), axis, resolved)}`` (SI), plus
    the rate random walks as ``gyro.rrw`` and ``accel.rrw``.

    Parameters
    ----------
    fits : dict
        ``{channel: ChannelFit}`` of every channel of :data:`CHANNELS` (:func:`fit_log`).

    Returns
    -------
    dict
        For each row of :data:`ROWS` (``gyro.arw`` and ``accel.vrw``: N;
        ``gyro.bias_instability`` and ``accel.bias_instability``: B) and for ``gyro.rrw``
        and ``accel.rrw`` (K): ``(value, (lo, hi), axis, resolved)``, the axis whose fitted
        coefficient is the largest of the sensor's three (its channel name), that
        coefficient and its interval in SI (N [rad/√s | m/s/√s], B [rad/s | m/s²], K
        [rad/s/√s | m/s²/√s]), and whether the log resolves it.
    """
    out = {}
    for row, (sensor, name) in list(ROWS.items()) + [("gyro.rrw", ("gyro", "K")),
                                                     ("accel.rrw", ("accel", "K"))]:
        chans = [c for c in CHANNELS if c.startswith(sensor)]
        best = max(chans, key=lambda c: getattr(fits[c], name))
        f = fits[best]
        out[row] = (getattr(f, name), f.interval[name], best, f.resolved[name])
    return out


# --------------------------------------------------------------------------
# simulated logs (known parameters), with allantools' noise generator
# --------------------------------------------------------------------------

def simulate(n: int, rate: float, gyro: tuple, accel: tuple, seed: int = 1,
             gravity: float = STANDARD_GRAVITY, earth_rate: float = EARTH_RATE):
    """A static log with known noise: ``gyro = (N, B, K)`` and ``accel = (N, B, K)`` (SI),
    every axis alike, on a bench: the z gyro also reads the Earth rate and the z
    accelerometer gravity (constants; the fit removes the mean).

    Returns ``(time, data)`` for :func:`write_log`.

    Parameters
    ----------
    n : int
        Number of samples.
    rate : float
        Sampling rate [Hz].
    gyro : tuple
        ``(N, B, K)`` of every gyro: N [rad/√s], B [rad/s], K [rad/s/√s]; a zero term is
        left out.
    accel : tuple
        ``(N, B, K)`` of every accelerometer: N [m/s/√s], B [m/s²], K [m/s²/√s].
    seed : int
        Seed of NumPy's global generator, which allantools' ``Noise`` draws from (default
        1; the generator's state is restored afterwards).
    gravity : float
        Gravity [m/s²] (default standard gravity), subtracted from ``accel_z``: the static
        specific force along a z axis pointing down.
    earth_rate : float
        Earth rate [rad/s] (default :data:`EARTH_RATE`), added to ``gyro_z``.

    Returns
    -------
    tuple
        ``(time, data)``: ``time`` (n,) the times k/rate [s]; ``data`` ``{channel: (n,)}``
        for each channel of :data:`CHANNELS`, SI (gyros [rad/s], accelerometers [m/s²]).
    """
    import allantools
    import sympy as sp

    from ..theory import allan as AL
    tau0 = 1.0 / rate
    state = np.random.get_state()
    np.random.seed(seed)
    try:
        data = {}
        for c in CHANNELS:
            coefs = gyro if c.startswith("gyro") else accel
            y = np.zeros(n)
            for key, term, value in zip(("N", "B", "K"), ("white", "flicker", "rate_walk"), coefs):
                if not value:
                    continue
                b = _KASDIN_B[key]
                g_unit = allantools.Noise(nr=2, qd=1.0, b=b).phase_psd_from_qd(tau0)
                S = AL.PSD[term].subs({AL.N: value, AL.B: value, AL.K: value})
                qd = float(sp.simplify(2 * S / AL.f ** b)) / g_unit
                g = allantools.Noise(nr=int(n), qd=qd, b=b)
                g.generateNoise()
                y += g.time_series
            data[c] = y
    finally:
        np.random.set_state(state)
    data["accel_z"] = data["accel_z"] - gravity
    data["gyro_z"] = data["gyro_z"] + earth_rate
    return np.arange(n) * tau0, data


# --------------------------------------------------------------------------
# what a log gives: the fitted figures against the random rows
# --------------------------------------------------------------------------

#: display units of the coefficients: (sensor, coefficient) -> (pint unit, label)
DISPLAY = {("gyro", "N"): ("deg/hour**0.5", "°/√h"), ("gyro", "B"): ("deg/hour", "°/h"),
           ("gyro", "K"): ("deg/hour**1.5", "°/h/√h"),
           ("accel", "N"): ("m/s/hour**0.5", "m/s/√h"), ("accel", "B"): ("ug0", "µg"),
           ("accel", "K"): ("ug0/hour**0.5", "µg/√h")}
_SI = {("gyro", "N"): "rad/s**0.5", ("gyro", "B"): "rad/s", ("gyro", "K"): "rad/s**1.5",
       ("accel", "N"): "m/s**1.5", ("accel", "B"): "m/s**2", ("accel", "K"): "m/s**2.5"}


def shown(sensor: str, coef: str, value: float) -> str:
    """A coefficient in its datasheet unit, three significant figures, no e-notation.

    Parameters
    ----------
    sensor : str
        ``"gyro"`` or ``"accel"``.
    coef : str
        ``"N"``, ``"B"`` or ``"K"``.
    value : float
        The coefficient in SI: gyro N [rad/√s], B [rad/s], K [rad/s/√s]; accelerometer N
        [m/s/√s], B [m/s²], K [m/s²/√s].

    Returns
    -------
    str
        The value and its label in the unit of :data:`DISPLAY`: gyro °/√h, °/h, °/h/√h;
        accelerometer m/s/√h, µg, µg/√h (e.g. ``"0.15 °/√h"``).

    Raises
    ------
    KeyError
        ``(sensor, coef)`` not one of the pairs above.
    """
    from .params import Q_
    from .random_rows import _fmt
    unit, label = DISPLAY[(sensor, coef)]
    return f"{_fmt(float(Q_(value, _SI[(sensor, coef)]).to(unit).magnitude))} {label}"


def assess(path, p) -> dict:
    """Read, fit, and compare with the random rows: the data of ``predict --log``.

    Returns ``{"log": {...}, "channels": {channel: {N, B, K: {value, interval,
    resolved, display}}}, "rows": {row: {...}}}`` (SI). Each random row takes the
    worst axis; the bias instability enters the row as the filter sees it
    (:mod:`derivations.specification.filter_figures`: σ = (c/p)·B).

    Parameters
    ----------
    path : str or path-like
        The log (CSV, the format of :func:`read_log`).
    p : Parameters
        The parameter set: ``random_reading`` (the factor k), ``outage`` [s], ``delta_r``
        [m], the random rows' correlation times [s], ``radius`` [m], ``gravity`` [m/s²].

    Returns
    -------
    dict
        ``"log"``: ``source``, ``samples``, ``rate_hz`` [Hz], ``duration_s`` [s] (last
        minus first time), ``confidence`` (:data:`CONFIDENCE`). ``"channels"``: per
        channel, for N, B, K: ``value`` and ``interval`` [lo, hi] (SI, as
        :class:`ChannelFit`), ``resolved``, ``display`` and ``interval_display`` (the
        datasheet unit, :func:`shown`). ``"rows"``: per row of :data:`ROWS`, at its worst
        axis (:func:`figures`): ``axis``, ``fitted``, ``interval`` and ``resolved`` (SI
        coefficient N or B); ``model`` the figure as the filter takes it (N, or σ = (c/p)·B
        [rad/s | m/s²] for a bias instability; a term the log does not resolve at its
        upper bound); ``bound`` the row's single-error bound
        (:func:`derivations.specification.random_rows.bound`, SI); ``k_sigma_m`` k·σ_r at
        t = outage [m] with that model figure; ``share_of_delta_r`` k·σ_r/δr;
        ``display``, ``model_display``, ``bound_display`` in the datasheet unit.

    Raises
    ------
    LogError
        The log cannot be read (:func:`read_log`; one line).
    """
    from . import random_rows as RR
    from .filter_figures import gauss_markov_factors
    log = read_log(path)
    fits = fit_log(log)
    channels = {}
    for c, f in fits.items():
        sensor = c.split("_")[0]
        channels[c] = {nm: {"value": getattr(f, nm), "interval": list(f.interval[nm]),
                            "resolved": f.resolved[nm], "display": shown(sensor, nm, getattr(f, nm)),
                            "interval_display": [shown(sensor, nm, x) for x in f.interval[nm]]}
                       for nm in ("N", "B", "K")}
    sigma_per_B = gauss_markov_factors()["sigma_per_B"]
    k = RR.k_factor(p.random_reading)
    rows = {}
    for row, (value, interval, axis, resolved) in figures(fits).items():
        if row not in ROWS:
            continue
        # a term the log does not resolve enters at its upper bound (conservative)
        used = value if resolved else interval[1]
        model = used * sigma_per_B if row.endswith("bias_instability") else used
        sigma_r = float(model * RR.unit_sigma(row, p, [p.outage])[0])
        rows[row] = {"axis": axis, "fitted": value, "interval": list(interval), "resolved": resolved,
                     "model": model, "bound": RR.bound(row, p), "k_sigma_m": k * sigma_r,
                     "share_of_delta_r": k * sigma_r / p.delta_r,
                     "display": (RR.display(row, value) if resolved
                                 else f"not resolved (below {RR.display(row, interval[1])})"),
                     "model_display": RR.display(row, model),
                     "bound_display": RR.display(row, RR.bound(row, p))}
    return {"log": {"source": log.source, "samples": int(len(log.time)), "rate_hz": log.rate,
                    "duration_s": float(log.time[-1] - log.time[0]), "confidence": CONFIDENCE},
            "channels": channels, "rows": rows}


# --------------------------------------------------------------------------
# the log against the requirements it can test
# --------------------------------------------------------------------------

#: the words of a judgement, worst first
VERDICTS = ("does not meet", "not shown", "meets")


def _axis_verdict(lo: float, hi: float, limit: float, long_enough: bool) -> str:
    if lo > limit:
        return "does not meet"            # even the lower confidence limit is over it
    if hi <= limit and long_enough:
        return "meets"                    # the acceptance criterion of the test method
    return "not shown"


def judge(data: dict, limits: dict, tests: dict) -> dict:
    """A static log against the requirements a static log tests: each random row's
    test method (:func:`derivations.specification.datasheet.test_method`, a static
    log for the Allan variance) accepts a unit when the upper confidence limit of
    its fitted figure does not exceed the limit, on a log at least as long as the
    method asks.

    Parameters
    ----------
    data : dict
        :func:`assess`'s result (SI): the log's length and each channel's fitted
        N, B, K with their confidence intervals.
    limits : dict
        Row -> its limit in the declared statistic (SI): the angle or velocity
        random walk N [rad/√s, m/s/√s], a bias instability's Gauss–Markov σ
        [rad/s, m/s²].
    tests : dict
        Row -> its test method (a dict with ``duration_s``, the least log length [s]).

    Returns
    -------
    dict
        Row (of :data:`ROWS`) -> ``{"limit", "needed_s", "duration_s", "axes",
        "verdict", "why"}``: ``axes`` per channel of the row's sensor its
        ``{"value", "interval", "verdict"}`` in the limit's terms (a bias
        instability's B times σ/B = c/p, the filter's Gauss–Markov σ [SI]);
        ``verdict`` the worst axis's (one of :data:`VERDICTS`), ``why`` in plain
        words.
    """
    from .filter_figures import gauss_markov_factors
    per_B = gauss_markov_factors()["sigma_per_B"]
    T = data["log"]["duration_s"]
    out = {}
    for row, (sensor, coef) in ROWS.items():
        limit, needed = limits[row], float(tests[row]["duration_s"])
        scale = per_B if coef == "B" else 1.0
        axes = {}
        for c in CHANNELS:
            if not c.startswith(sensor):
                continue
            d = data["channels"][c][coef]
            lo, hi = (scale * x for x in d["interval"])
            axes[c] = {"value": scale * d["value"], "interval": [lo, hi],
                       "verdict": _axis_verdict(lo, hi, limit, T >= needed)}
        verdict = min((a["verdict"] for a in axes.values()), key=VERDICTS.index)
        worst = [c for c, a in axes.items() if a["verdict"] == verdict]
        if verdict == "meets":
            why = "every axis's upper confidence limit is within the limit"
        elif verdict == "does not meet":
            why = f"{', '.join(worst)}: the lower confidence limit exceeds the limit"
        elif T < needed:
            why = (f"the log lasts {T / 3600:.3g} h; the test method asks for at least "
                   f"{needed / 3600:.3g} h")
        else:
            why = f"{', '.join(worst)}: the confidence interval straddles the limit (a longer log narrows it)"
        out[row] = {"limit": limit, "needed_s": needed, "duration_s": T, "axes": axes,
                    "verdict": verdict, "why": why}
    return out
