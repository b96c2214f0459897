"""What each limit means on a datasheet, and how a supplier shows it (issue 36).

One place for the per-requirement definitions the requirement objects, the
JSON of ``table --format json`` and the signable document read
(:func:`definition`): for every row

* ``figure`` — the datasheet figure in the terms of IEEE Std 952-1997 (gyros)
  and IEEE Std 1293-1998 (accelerometers): turn-on bias repeatability,
  in-run bias stability with its correlation time, angle / velocity random
  walk, scale-factor error, misalignment of each input axis to the unit's
  reference frame; the errors at the loss are integration requirements;
* ``statistic`` — in the declared statistic (``requirement.statistic``): a
  maximum over the population, the temperature range and the lifetime
  (bound), or the 1σ over the population of units and turn-ons (probability);
  the noise rows are always the 1σ of the process;
* ``conditions`` — the declared temperature range and lifetime (section
  ``tests``), the reference frame, the aided phase for the errors at the loss;
* ``test`` — a test a supplier can run (multi-position static test, rate-table
  test, static log for the Allan variance, turn-on repeatability, aided
  flight or hardware-in-the-loop run), its computed count or duration, and
  the acceptance criterion in the requirement's statistic.

The counts and durations are computed from the section ``tests``:

* a 1σ from n samples is accepted by its upper confidence limit
  s·√((n − 1)/χ²_{1−c}(n − 1)) ≤ limit; n is the least count that keeps that
  limit within ``resolution`` of s;
* an Allan deviation at τ from a log of length T has the relative uncertainty
  1/√(2(T/τ − 1)) (IEEE Std 952, annex C); T is the least length that keeps it
  within ``resolution``; a Gauss–Markov bias is read at the peak of its Allan
  deviation, τ = x*·τ_c, where σ_A = a*·σ (:func:`derivations.theory.allan.gauss_markov_peak`);
* a static position is averaged long enough that the white noise leaves at
  most ``noise_share`` of the limit: T = (N / (share·limit))².
"""
from __future__ import annotations

import math

from . import random_rows as RR
from . import spec
from .params import Parameters

#: the standards a figure is defined in
STANDARD = {"gyro": "IEEE Std 952-1997", "accel": "IEEE Std 1293-1998"}
#: the unit's reference frame the misalignments are against
REFERENCE_FRAME = ("the unit's case reference frame, defined by its mounting surfaces and "
                   "alignment pins (the frame the navigator's mounting aligns to the airframe)")

FIGURE = {
    "gyro.drift": "bias repeatability (turn-on to turn-on), each axis",
    "gyro.scale_factor": "scale-factor error (deviation from the nominal scale factor), each axis",
    "gyro.misalignment": "input-axis misalignment to the reference frame, each axis, each of its two angles",
    "accel.bias": "bias repeatability (turn-on to turn-on), each axis",
    "accel.scale_factor": "scale-factor error (deviation from the nominal scale factor), each axis",
    "accel.misalignment": "input-axis misalignment to the reference frame, each axis, each of its two angles",
    "gyro.arw": "angle random walk N (Allan deviation's −1/2 slope, read at τ = 1 h)",
    "gyro.bias_instability": "in-run bias stability as a first-order Gauss–Markov bias: its σ at the "
                             "stated correlation time",
    "accel.vrw": "velocity random walk N (Allan deviation's −1/2 slope, read at τ = 1 h)",
    "accel.bias_instability": "in-run bias stability as a first-order Gauss–Markov bias: its σ at the "
                              "stated correlation time",
    "initial.heading": "heading error of the integrated (aided) solution at the loss of GNSS",
    "initial.velocity": "horizontal velocity error of the integrated (aided) solution at the loss of "
                        "GNSS, each axis",
}


def tests(p: Parameters) -> dict:
    """The section ``tests`` as a dict (SI).

    Parameters
    ----------
    p : Parameters
        The frozen parameter set (SI units).

    Returns
    -------
    dict
        ``temperature_low`` and ``temperature_high`` [K], ``lifetime`` [s], ``confidence``,
        ``resolution`` and ``noise_share`` [1] (fractions, e.g. 0.95).

    Raises
    ------
    ParameterError
        When ``p`` has no ``tests`` section (a Parameters built in code).
    """
    if not p.tests:
        from .params import ParameterError
        raise ParameterError("tests: missing section (the test methods need it)")
    return dict(p.tests)


def turn_on_count(confidence: float, resolution: float) -> int:
    """The least n whose upper confidence limit of a 1σ is within (1 + resolution)·s.

    The upper limit at confidence c of a standard deviation s from n samples is
    s·√((n − 1)/χ²_{1−c}(n − 1)), χ²_{1−c}(n − 1) the (1 − c) quantile of the χ²
    distribution of n − 1 degrees of freedom.

    Parameters
    ----------
    confidence : float
        The confidence level c [1], 0 < c < 1 (``tests.confidence``, 50 % to 99.9 % in the file).
    resolution : float
        How far above s the limit may lie [1], > 0 (``tests.resolution``, 5 % to 100 %).

    Returns
    -------
    int
        The count n (turn-ons or runs), at least 2.

    Raises
    ------
    ValueError
        When no n below 100000 reaches the resolution.
    """
    from scipy.stats import chi2
    for n in range(2, 100000):
        if math.sqrt((n - 1) / chi2.ppf(1 - confidence, n - 1)) <= 1 + resolution:
            return n
    raise ValueError("no count reaches the resolution")


def allan_length(tau: float, resolution: float) -> float:
    """The least log length [s] resolving an Allan deviation at ``tau`` to ``resolution``.

    An Allan deviation at τ from a log of length T has the relative uncertainty
    1/√(2(T/τ − 1)) (IEEE Std 952, annex C); T = τ·(1 + 1/(2·resolution²)) makes
    it ``resolution``.

    Parameters
    ----------
    tau : float
        The averaging time τ [s].
    resolution : float
        The allowed relative uncertainty [1], > 0 (``tests.resolution``).

    Returns
    -------
    float
        The log length T [s].
    """
    return tau * (1.0 + 1.0 / (2.0 * resolution ** 2))


def _deg(k):
    return k - 273.15


def conditions(key: str, p: Parameters) -> str:
    """The conditions over which row ``key``'s limit holds, in words.

    Sensor rows: the operating temperature range of ``tests`` [°C]; the
    deterministic rows (:data:`spec.ROW_KEYS`) also the service life (whole years)
    and every turn-on; the misalignments the reference frame (:data:`REFERENCE_FRAME`);
    the Gauss–Markov rows their correlation time τ_c [h]. The errors at the loss
    (``initial.*``): the declared aided phase (:func:`aided_conditions`).

    Parameters
    ----------
    key : str
        A row: deterministic (``gyro.drift``, ...), random (``gyro.arw``, ...) or ``initial.*``.
    p : Parameters
        The frozen parameter set (SI units), with its ``tests`` section.

    Returns
    -------
    str
        The conditions, one sentence fragment.

    Raises
    ------
    ParameterError
        When ``p`` has no ``tests`` section (:func:`tests`).
    """
    t = tests(p)
    if key.startswith("initial."):
        return aided_conditions(p)
    text = (f"over the operating temperature range {_deg(t['temperature_low']):.0f} °C to "
            f"{_deg(t['temperature_high']):.0f} °C")
    if key in spec.ROW_KEYS:
        text += f", over the {t['lifetime'] / 31557600:.0f}-year service life, every turn-on"
    if key.endswith("misalignment"):
        text += "; against " + REFERENCE_FRAME
    if key in RR.ROW_KEYS and RR.correlation_time(key, p):
        text += f"; correlation time τ_c = {RR.correlation_time(key, p) / 3600:.3g} h"
    return text


def aided_conditions(p: Parameters) -> str:
    """The declared aided phase, in words (the conditions of the integration requirements).

    Parameters
    ----------
    p : Parameters
        The frozen parameter set (SI units); ``p.aided`` may be None.

    Returns
    -------
    str
        The aided phase: its duration [min], the pattern flown (turn angle and bank [°],
        interval [min]), the GNSS fixes (position [m] and velocity [m/s] accuracy, 1σ per
        axis, white; rate [Hz]), no lever arm, where GNSS is lost, and the initial heading and
        tilt accuracy [°, 1σ]; or a sentence saying the aided phase is not declared.
    """
    a = p.aided
    if a is None:
        return "the aided phase is not declared (section aided missing)"
    deg = 180 / math.pi
    flown = ("straight level flight" if a.flown == "straight" else
             f"{a.turn_angle * deg:.0f}° turns at {a.bank * deg:.0f}° bank every "
             f"{a.turn_interval / 60:.3g} min, alternating")
    return (f"after {a.duration / 60:.3g} min of aiding ({flown}), GNSS fixes of {a.position_accuracy:g} m "
            f"and {a.velocity_accuracy:g} m/s (1σ per axis, white) at {a.update_rate:g} Hz, no lever "
            f"arm; GNSS lost {'in the last turn' if a.loss == 'turn' else 'in straight flight after the last turn'}; "
            f"initial heading {a.initial_heading_accuracy * deg:g}° and tilt "
            f"{a.initial_tilt_accuracy * deg:g}° (1σ)")


def statistic(key: str, p: Parameters) -> str:
    """The statistic a row's limit is stated in, in words.

    The noise rows (:data:`random_rows.ROW_KEYS`): always the 1σ of the process,
    each axis. The errors at the loss (``initial.*``): the 1σ
    (``requirement.statistic: probability``) or the maximum, either sign, over the
    runs of the declared aided phase. The other rows: the 1σ over the population of
    units and turn-ons, zero mean (probability), or the maximum, each axis, either
    sign, over every unit, the temperature range and the service life (bound).

    Parameters
    ----------
    key : str
        A row key.
    p : Parameters
        The frozen parameter set; its ``statistic`` (``"bound"`` or ``"probability"``) decides.

    Returns
    -------
    str
        The statistic, e.g. ``"1σ of the process, each axis"``.
    """
    if key in RR.ROW_KEYS:
        return "1σ of the process, each axis"
    if key.startswith("initial."):
        return ("1σ over the runs of the declared aided phase" if p.statistic == "probability" else
                "maximum over the runs of the declared aided phase" + (", each axis, either sign"
                                                                      if key.endswith("velocity") else ", either sign"))
    if p.statistic == "probability":
        return "1σ over the population of units and turn-ons, each axis, zero mean"
    return ("maximum, each axis, either sign: over every unit of the population, the temperature "
            "range and the service life")


def _accept(p: Parameters, what: str, n: int | None = None) -> str:
    t = tests(p)
    c = f"{100 * t['confidence']:.0f} %"
    if p.statistic == "probability" or n is None:
        return (f"the upper {c} confidence limit of the {what} (χ², from the samples) does not "
                "exceed the limit")
    return f"every tested value of the {what} is within the limit (a maximum: no sample over it)"


#: the noise row that a static average of each bias row averages down
NOISE_OF = {"gyro.drift": "gyro.arw", "accel.bias": "accel.vrw"}


def averaging_time(key: str, p: Parameters, limits: dict) -> float:
    """The averaging time [s] of one static position of a bias test.

    The noise row's white noise at its limit N (:data:`NOISE_OF`: ``gyro.arw`` for
    ``gyro.drift``, ``accel.vrw`` for ``accel.bias``) leaves N/√T in an average
    over T; T = (N / (share·b))² keeps that at ``noise_share`` of the bias limit b.

    Parameters
    ----------
    key : str
        ``"gyro.drift"`` or ``"accel.bias"``.
    p : Parameters
        The frozen parameter set, with its ``tests`` section (``noise_share`` [1]).
    limits : dict
        The limits in the declared statistic by row, SI; needs ``key`` (b [rad/s] or [m/s²])
        and its noise row (N [rad/√s] or [m/s/√s]).

    Returns
    -------
    float
        T [s] (0 when b is inf).

    Raises
    ------
    KeyError
        When ``key`` has no noise row, or ``limits`` lacks one of the two rows.
    ParameterError
        When ``p`` has no ``tests`` section.
    """
    N, b = limits[NOISE_OF[key]], limits[key]
    return (N / (tests(p)["noise_share"] * b)) ** 2


def test_method(key: str, p: Parameters, limits: dict) -> dict:
    """The test a supplier runs for row ``key``: method, procedure, count or duration, acceptance.

    Bias rows: turn-on repeatability in a multi-position static test; the gyro
    scale factor and misalignment: a rate-table test; the accelerometer's: a
    multi-position static test in gravity; the random walks: a static log for the
    Allan variance read at τ = 1 h; the bias instabilities: a static log resolving
    the Allan deviation's Gauss–Markov peak at τ = x*·τ_c; the errors at the loss:
    runs of the declared aided phase. The sensor tests are run at the lowest, 25 °C
    and the highest temperature of ``tests``.

    Parameters
    ----------
    key : str
        A row: deterministic, random or ``initial.*``.
    p : Parameters
        The frozen parameter set (SI units), with its ``tests`` section.
    limits : dict
        The limits in the declared statistic (maxima or 1σ) by row, SI (the allocated
        bounds of :func:`budget.bounds` or :func:`probability.sigmas`); read for the bias
        rows only, which also need their noise row (:func:`averaging_time`).

    Returns
    -------
    dict
        ``method``, ``procedure`` and ``acceptance`` (str; the acceptance in the requirement's
        statistic); with ``count`` (int: turn-ons or runs, :func:`turn_on_count`) for the
        static, rate-table and aided-phase tests, ``averaging_time_s`` [s] for the bias rows,
        and ``duration_s`` (the log length [s], :func:`allan_length`) and ``tau_s`` (the τ
        read [s]) for the Allan logs.

    Raises
    ------
    KeyError
        When ``key`` is not a row.
    ParameterError
        When ``p`` has no ``tests`` section.
    ValueError
        When no turn-on count reaches the resolution (:func:`turn_on_count`).
    """
    t = tests(p)
    n = turn_on_count(t["confidence"], t["resolution"])
    share = t["noise_share"]
    temps = f"at {_deg(t['temperature_low']):.0f} °C, 25 °C and {_deg(t['temperature_high']):.0f} °C"
    if key in ("gyro.drift", "accel.bias"):
        T = averaging_time(key, p, limits)
        return {"method": "turn-on repeatability in a multi-position static test",
                "procedure": (f"{n} turn-ons {temps}; each turn-on, a static test in the positions of "
                              "the standard (six positions, each axis up and down), each position "
                              f"averaged {_duration(T)}, the bias of each axis the average of its positions"),
                "count": n, "averaging_time_s": T,
                "acceptance": _accept(p, "bias over the turn-ons, each axis", n)}
    if key in ("gyro.scale_factor", "gyro.misalignment"):
        return {"method": "rate-table test",
                "procedure": (f"each axis on a rate table at ± rates over its range {temps}, on {n} "
                              "turn-ons; scale factor and misalignment fitted by least squares to the "
                              "table's rates"),
                "count": n,
                "acceptance": _accept(p, "fitted " + ("scale-factor error" if key.endswith("factor")
                                                      else "misalignment angles"), n)}
    if key in ("accel.scale_factor", "accel.misalignment"):
        return {"method": "multi-position static test (tumble in gravity)",
                "procedure": (f"each axis up and down and at the standard's intermediate positions on an "
                              f"indexing head {temps}, on {n} turn-ons; scale factor and misalignment "
                              "fitted to the known gravity components"),
                "count": n,
                "acceptance": _accept(p, "fitted " + ("scale-factor error" if key.endswith("factor")
                                                      else "misalignment angles"), n)}
    if key in ("gyro.arw", "accel.vrw"):
        tau = 3600.0
        T = allan_length(tau, t["resolution"])
        return {"method": "static log for the Allan variance",
                "procedure": (f"a static log of at least {T / 3600:.3g} h (the Allan deviation at τ = 1 h "
                              f"resolved to {100 * t['resolution']:.0f} %) {temps}"),
                "duration_s": T, "tau_s": tau,
                "acceptance": ("the upper confidence limit of the Allan deviation's −1/2-slope fit at τ = 1 h "
                               "does not exceed the limit (`predict --log` judges such a log)")}
    if key in ("gyro.bias_instability", "accel.bias_instability"):
        from ..theory.allan import gauss_markov_peak
        xs, peak = gauss_markov_peak()
        tau = xs * RR.correlation_time(key, p)
        T = allan_length(tau, t["resolution"])
        return {"method": "static log for the Allan variance",
                "procedure": (f"a static log of at least {T / 3600:.3g} h, the Allan deviation resolved to "
                              f"{100 * t['resolution']:.0f} % at its Gauss–Markov peak τ = "
                              f"{xs:.3f}·τ_c = {tau / 3600:.3g} h {temps}"),
                "duration_s": T, "tau_s": tau,
                "acceptance": (f"the upper confidence limit of the Allan deviation at its peak, divided by "
                               f"{peak:.4f} (the peak of a Gauss–Markov bias of σ = 1), does not exceed the limit")}
    if key.startswith("initial."):
        return {"method": "integration test: the aided phase flown (flight test or hardware in the loop)",
                "procedure": (f"{n} runs of the declared aided phase against a reference trajectory; the "
                              "error at the loss of GNSS read against the reference"),
                "count": n,
                "acceptance": _accept(p, "error at the loss over the runs", n)}
    raise KeyError(key)


def _duration(T: float) -> str:
    return f"{T:.0f} s" if T < 120 else (f"{T / 60:.3g} min" if T < 7200 else f"{T / 3600:.3g} h")


def definition(key: str, p: Parameters, limits: dict) -> dict:
    """Everything a supplier reads of row ``key``: figure, statistic, conditions, limit, test.

    See the module docstring for what each entry means.

    Parameters
    ----------
    key : str
        A row: deterministic, random or ``initial.*`` (a key of :data:`FIGURE`).
    p : Parameters
        The frozen parameter set (SI units), with its ``tests`` section.
    limits : dict
        The limits in the declared statistic by row, SI (as :func:`test_method`).

    Returns
    -------
    dict
        ``figure`` (:data:`FIGURE`); ``standard`` (IEEE Std 952-1997 for the gyros, IEEE Std
        1293-1998 for the accelerometers, else "integration requirement (not a sensor
        figure)"); ``kind`` (``"sensor"`` or ``"integration"``); ``statistic``
        (:func:`statistic`); ``conditions`` (:func:`conditions`); ``limit`` (``limits[key]``,
        in the row's SI unit); ``test`` (:func:`test_method`); and, for the misalignment rows,
        ``reference_frame`` (:data:`REFERENCE_FRAME`).

    Raises
    ------
    KeyError
        When ``key`` is not a key of :data:`FIGURE` or of ``limits``.
    ParameterError
        When ``p`` has no ``tests`` section.
    """
    sensor = key.split(".")[0]
    out = {"figure": FIGURE[key],
           "standard": STANDARD.get(sensor, "integration requirement (not a sensor figure)"),
           "kind": "integration" if key.startswith("initial.") else "sensor",
           "statistic": statistic(key, p),
           "conditions": conditions(key, p),
           "limit": limits[key],
           "test": test_method(key, p, limits)}
    if key.endswith("misalignment"):
        out["reference_frame"] = REFERENCE_FRAME
    return out
