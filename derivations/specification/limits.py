"""What the flight and the simulation can honour, checked before anything runs.

The field ranges of :data:`derivations.specification.params.SPEC` bound each value alone.
Some limits need several fields at once; they are checked here and refused
with one line (a :class:`LimitError`, a :class:`~derivations.specification.params.ParameterError`,
so the command line exits with status 2):

* **the turn can be flown**: the 180° coordinated heading turn of the tables,
  flown at the file's bank, roll rate and speed, must turn less than 180°
  during its roll-in and roll-out alone (:func:`derivations.simulation.trajectories.turn`
  decides; nothing is retyped here);
* **the manoeuvres are short**: the bounds treat the manoeuvre as short
  against the Schuler period T_S (about 84 min), so the turn and the speed
  change must each last at most ``T_S / 10`` (:data:`MAX_MANOEUVRE_FRACTION`);
  a 180° turn at 1° bank and 200 m/s lasts about an hour, and the strapdown
  run then shows peaks of several δr;
* **the speed after the speed change** stays inside the speed range;
* **the simulated flight stays away from the poles**: the verification flies
  north from ``flight.latitude`` for the whole outage and the Schuler peak after
  it, and pyins' north-east-down mechanisation degenerates at the poles, so the
  latitude reached stays within :data:`MAX_LATITUDE_DEG`;
* **the bounds stay small errors** (:func:`check_model`): the one-channel model
  is linear in small angles and small scale factors; a parameter set each of
  whose fields is in range can still ask for a drift of millions of °/h (δr =
  100 km in a 10 s outage), and is refused, naming the fields;
* **the strapdown verification fits** (every format verifies): the number of
  samples, the time and the memory are estimated from the parameters
  (:func:`estimate`) and refused beyond :data:`MAX_SECONDS` and
  :data:`MAX_BYTES`.

The estimate counts the pyins runs of :mod:`derivations.verification.checks` on the
rows' governing envelope flights (every single-axis run, the combined run and
the error-free reference of each); its cost per sample and memory per sample
were measured on the book's 2-core build machine (December 2026: the default
file, 1.5 million run-samples, 3.5 s and 0.53 GB; a 4 h outage, 5.4 million,
13 s and 0.94 GB) and carry a factor 2 of headroom.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from .params import SPEC, ParameterError, Parameters, bounds_si

#: a manoeuvre may last at most this fraction of the Schuler period
MAX_MANOEUVRE_FRACTION = 0.1
#: the simulated flight may reach at most this latitude [deg] (either hemisphere)
MAX_LATITUDE_DEG = 85.0
#: the small-error model: attitude errors [rad] and scale factors [ratio] a
#: single-error bound may imply at most. At 0.05 rad (2.9°) the small-angle
#: forms the linear model uses are good to ψ²/2 ≈ 0.1 %, far inside the model
#: margin; a scale factor of 5 % couples into the other errors at 5 % of their
#: size, the order of the margin, where the strapdown check takes over.
MAX_SMALL_ANGLE = 0.05
MAX_SMALL_RATIO = 0.05
#: refuse a strapdown verification estimated to take longer than this [s]
MAX_SECONDS = 300.0
#: ... or to need more memory than this [bytes]
MAX_BYTES = 3 * 2 ** 30
#: the time step of the strapdown verification [s] (derivations.verification.checks flies it)
SIMULATION_DT = 0.1
#: measured cost of one sample of one pyins run [s], with headroom
SECONDS_PER_RUN_SAMPLE = 2 * 2.3e-6
#: measured memory per sample of the longest flight [bytes], and the base
BYTES_PER_SAMPLE = 2 * 3.5e3
BASE_BYTES = 0.5e9
#: the verification's flight lengths (as derivations.verification.checks flies them)
T_BEFORE, MARGIN, TAIL = 60.0, 120.0, 30.0
#: single-axis runs per row (3 axes, or 6 misalignment pairs), + combined + reference
_AXES = {"gyro.drift": 3, "gyro.scale_factor": 3, "gyro.misalignment": 6,
         "accel.bias": 3, "accel.scale_factor": 3, "accel.misalignment": 6}


class LimitError(ParameterError):
    """The parameters are each in range but together exceed what can be flown
    or simulated."""


@dataclass(frozen=True)
class Estimate:
    """Resources of ``table --format json`` at a parameter set."""

    dt: float                 # sampling step [s]
    longest_samples: int      # samples of the longest flight
    run_samples: int          # samples summed over every pyins run
    seconds: float            # estimated run time [s]
    bytes: float              # estimated peak memory [bytes]

    def text(self) -> str:
        return (f"{self.longest_samples} samples in the longest flight, "
                f"{self.run_samples / 1e6:.1f} million run-samples, about "
                f"{self.seconds:.0f} s and {self.bytes / 2 ** 30:.1f} GiB")


def flight_durations(p: Parameters):
    """(180° turn, speed change, Schuler period) durations [s] as pyins flies them.

    The turn is the coordinated 180° heading turn of
    :func:`derivations.simulation.trajectories.turn` (roll-in and roll-out
    included) and the speed change that of
    :func:`derivations.simulation.trajectories.speed_change`, both with pyins' WGS 84
    gravity at ``p.latitude`` and ``p.altitude`` (not ``p.gravity``).

    Parameters
    ----------
    p : Parameters
        The parameter set: ``bank`` [rad], ``roll_rate`` [rad/s], ``speed`` [m/s],
        ``delta_v`` [m/s], ``acceleration`` [m/s²], ``latitude`` [rad], ``altitude`` [m].

    Returns
    -------
    tuple of (float or None, float, float)
        The turn's duration [s] (None if the turn cannot be flown at this bank, roll
        rate and speed: its roll-in and roll-out alone turn more than 180°), the speed
        change's duration |dV|/acceleration [s], and the longer of the north and east
        Schuler periods T_S [s] with the WGS 84 Earth.
    """
    from ..simulation import trajectories as tr
    g = tr.gravity(p.latitude, p.altitude)
    try:
        turn = tr.turn(math.pi, p.bank, p.roll_rate, p.speed, g).duration
    except ValueError:
        turn = None
    change = tr.speed_change(p.delta_v, p.acceleration).duration
    ts = max(tr.schuler_period(p.latitude, p.altitude, d) for d in ("north", "east"))
    return turn, change, ts


def check_flight(p: Parameters) -> None:
    """Refuse a parameter set whose manoeuvres cannot be flown as the tables assume.

    Checks, in this order: the 180° turn can be flown; the turn and the speed
    change each last at most :data:`MAX_MANOEUVRE_FRACTION` of T_S (both
    checked whatever ``turns`` and ``speed_changes``); the simulated flight
    north from ``flight.latitude`` (the outage, 2 × the 180° turn per turn, the speed
    changes, T_S/2, :data:`MARGIN` and :data:`TAIL`, at ``p.speed``) stays within
    :data:`MAX_LATITUDE_DEG`; ``p.speed + p.delta_v`` is inside the range of
    ``flight.speed`` (:data:`~derivations.specification.params.SPEC`, 30 to 700 m/s).

    Parameters
    ----------
    p : Parameters
        The parameter set (the manoeuvres, the flight, the outage, the Earth radius).

    Raises
    ------
    LimitError
        The first check that fails, in one line naming the field
        (``manoeuvres.roll_rate``, ``manoeuvres.bank``, ``manoeuvres.acceleration``,
        ``flight.latitude`` or ``manoeuvres.delta_v``) and what to change; a
        :class:`~derivations.specification.params.ParameterError` (exit 2 at the command line).
    """
    turn, change, ts = flight_durations(p)
    deg = 180 / math.pi
    if turn is None:
        raise LimitError(
            f"manoeuvres.roll_rate: {p.roll_rate * deg:g} deg/s is too slow for a coordinated "
            f"180 deg turn at bank {p.bank * deg:g} deg and speed {p.speed:g} m/s (the roll-in "
            "and roll-out alone turn more than 180 deg); raise the roll rate or the speed, "
            "or lower the bank")
    limit = MAX_MANOEUVRE_FRACTION * ts
    if turn > limit:
        raise LimitError(
            f"manoeuvres.bank: the 180 deg turn at bank {p.bank * deg:g} deg and speed "
            f"{p.speed:g} m/s lasts {turn:.0f} s, longer than T_S/10 = {limit:.0f} s "
            "(the bounds assume a manoeuvre short against the Schuler period); "
            "raise the bank or lower the speed")
    if change > limit:
        raise LimitError(
            f"manoeuvres.acceleration: the speed change of {p.delta_v:g} m/s at "
            f"{p.acceleration:g} m/s^2 lasts {change:.0f} s, longer than T_S/10 = "
            f"{limit:.0f} s (the bounds assume a short manoeuvre); raise the acceleration")
    longest = p.outage + 2 * p.turns * turn + p.speed_changes * change + ts / 2 + MARGIN + TAIL
    reach = math.degrees(abs(p.latitude)) + math.degrees(p.speed * longest / p.radius)
    if reach > MAX_LATITUDE_DEG:
        raise LimitError(
            f"flight.latitude: from {math.degrees(p.latitude):g} deg at {p.speed:g} m/s, the simulated "
            f"flight ({longest / 60:.0f} min: the outage, the manoeuvres and the Schuler peak after "
            f"them) reaches {reach:.0f} deg of latitude, where the simulation's north-east-down "
            f"mechanisation degenerates; allowed up to {MAX_LATITUDE_DEG:g} deg reached: a lower "
            "flight.latitude, a lower flight.speed or a shorter requirement.outage")
    lo, hi = bounds_si("speed")
    final = p.speed + p.delta_v
    if not lo <= final <= hi:
        raise LimitError(
            f"manoeuvres.delta_v: {p.delta_v:g} m/s from {p.speed:g} m/s ends at "
            f"{final:g} m/s, outside the speed range {SPEC['speed'].range_text}")


def check_model(p: Parameters) -> None:
    """Refuse parameters whose single-error bounds leave the small-error model.

    Each single-error bound (each error alone at the whole of δr) must imply a
    small attitude error (the drift over the outage, a misalignment, the tilt
    Δa/g of an accelerometer bias) and a small scale factor; otherwise the
    one-channel model's linearisation, and so the bound, does not apply.
    Attitude errors and tilts are held to :data:`MAX_SMALL_ANGLE` [rad], scale
    factors to :data:`MAX_SMALL_RATIO`. The random rows are held to the same
    angle with their 1σ within the outage: angle random walk N·√t_out, gyro
    bias instability σ·t_out, accelerometer bias instability σ/g. Computes the
    envelope bounds (:func:`derivations.specification.spec.bound`, cached).

    Parameters
    ----------
    p : Parameters
        The parameter set (``delta_r`` [m], ``outage`` [s], ``gravity`` [m/s²], the
        envelope).

    Raises
    ------
    LimitError
        The first bound beyond the small-error model, in one line naming the fields
        to change (``requirement.delta_r``, ``requirement.outage``); a
        :class:`~derivations.specification.params.ParameterError` (exit 2 at the command line).
    """
    from . import random_rows as RR
    from . import spec
    deg = 180 / math.pi
    rad_per_deg_h = math.pi / 180 / 3600

    def fail(field, what, value, limit):
        raise LimitError(
            f"{field}: together with the rest of the parameters this gives {what} of {value}, beyond "
            f"the small-error model of the one-channel loop (at most {limit}); allowed: a smaller "
            "requirement.delta_r, a longer requirement.outage or a narrower envelope")

    b = {k: spec.bound(k, p) for k in spec.ROW_KEYS}
    drift = b["gyro.drift"]
    if math.isfinite(drift) and drift * p.outage > MAX_SMALL_ANGLE:
        fail("requirement.delta_r and requirement.outage",
             f"a gyro drift bound of {spec.sig3(drift / rad_per_deg_h)} deg/h, an attitude error",
             f"{spec.sig3(drift * p.outage * deg)} deg within the outage",
             f"{spec.sig3(MAX_SMALL_ANGLE * deg)} deg")
    for key, what in (("gyro.misalignment", "a gyro misalignment bound"),
                      ("accel.misalignment", "an accelerometer misalignment bound")):
        if math.isfinite(b[key]) and b[key] > MAX_SMALL_ANGLE:
            fail("requirement.delta_r", what, f"{spec.sig3(b[key] * deg)} deg",
                 f"{spec.sig3(MAX_SMALL_ANGLE * deg)} deg")
    if math.isfinite(b["accel.bias"]) and b["accel.bias"] / p.gravity > MAX_SMALL_ANGLE:
        fail("requirement.delta_r", "an accelerometer bias bound (as a tilt)",
             f"{spec.sig3(b['accel.bias'] / p.gravity * deg)} deg", f"{spec.sig3(MAX_SMALL_ANGLE * deg)} deg")
    for key, what in (("gyro.scale_factor", "a gyro scale-factor bound"),
                      ("accel.scale_factor", "an accelerometer scale-factor bound")):
        if math.isfinite(b[key]) and b[key] > MAX_SMALL_RATIO:
            fail("requirement.delta_r", what, f"{spec.sig3(100 * b[key])} %",
                 f"{spec.sig3(100 * MAX_SMALL_RATIO)} %")
    # the random rows: the attitude and tilt errors they leave within the outage (1 sigma)
    arw = RR.bound("gyro.arw", p) * math.sqrt(p.outage)
    gm = RR.bound("gyro.bias_instability", p) * p.outage
    tilt = RR.bound("accel.bias_instability", p) / p.gravity
    for what, value in (("a gyro angle-random-walk bound, an attitude error", arw),
                        ("a gyro bias-instability bound, an attitude error", gm),
                        ("an accelerometer bias-instability bound, a tilt", tilt)):
        if value > MAX_SMALL_ANGLE:
            fail("requirement.delta_r and requirement.outage", what,
                 f"{spec.sig3(value * deg)} deg (one sigma) within the outage",
                 f"{spec.sig3(MAX_SMALL_ANGLE * deg)} deg")


def estimate(p: Parameters, dt: float | None = None) -> Estimate:
    """Samples, time and memory of the strapdown verification (JSON output).

    The JSON verifies each row on its governing envelope flight
    (:func:`derivations.verification.checks.governing_check`): the count takes
    seven flights (the six rows' governing flights and the joint governing
    flight), each with 24 single-axis runs, a reference and one all-axes run,
    every one as long as the longest flight. The longest flight is the outage,
    2 × the 180° turn's duration per allowed turn and one speed change per allowed
    speed change, then T_S/2 + :data:`MARGIN` + :data:`TAIL` after them
    (:func:`flight_durations`; a turn that cannot be flown counts 0 s).

    Parameters
    ----------
    p : Parameters
        The parameter set (the outage, the manoeuvres, the flight).
    dt : float, optional
        Sampling step of the simulation [s]; None (default): :data:`SIMULATION_DT`
        (0.1 s).

    Returns
    -------
    Estimate
        ``dt`` [s]; ``longest_samples`` (samples of the longest flight);
        ``run_samples`` (summed over every pyins run); ``seconds`` (estimated run time
        [s], :data:`SECONDS_PER_RUN_SAMPLE` per run-sample); ``bytes`` (estimated peak
        memory [bytes], :data:`BASE_BYTES` + :data:`BYTES_PER_SAMPLE` per sample of the
        longest flight).
    """
    if dt is None:
        dt = SIMULATION_DT
    turn, change, ts = flight_durations(p)
    turn = turn or 0.0
    longest_flight = max(p.outage + p.turns * turn * 2 + p.speed_changes * change
                         + ts / 2 + MARGIN + TAIL, p.outage + TAIL)
    samples = int(longest_flight / dt) + 1
    # six governing flights of the rows alone and the joint governing flight,
    # each with 24 single-axis runs, the reference and one all-axes run
    run_samples = samples * 7 * (24 + 2)
    return Estimate(float(dt), samples, run_samples, run_samples * SECONDS_PER_RUN_SAMPLE,
                    BASE_BYTES + samples * BYTES_PER_SAMPLE)


def check_simulation(p: Parameters, dt: float | None = None) -> Estimate:
    """Refuse a strapdown verification beyond :data:`MAX_SECONDS` or :data:`MAX_BYTES`.

    Parameters
    ----------
    p : Parameters
        The parameter set (as :func:`estimate` reads it).
    dt : float, optional
        Sampling step of the simulation [s]; None (default): :data:`SIMULATION_DT`.

    Returns
    -------
    Estimate
        The estimate of :func:`estimate` (within both limits).

    Raises
    ------
    LimitError
        The estimated time exceeds :data:`MAX_SECONDS` (300 s) or the memory
        :data:`MAX_BYTES` (3 GiB); one line naming ``requirement.outage`` (a
        :class:`~derivations.specification.params.ParameterError`: exit 2).
    """
    e = estimate(p, dt)
    if e.seconds > MAX_SECONDS or e.bytes > MAX_BYTES:
        raise LimitError(
            f"requirement.outage: the strapdown verification would need {e.text()}; the limit "
            f"is {MAX_SECONDS:.0f} s and {MAX_BYTES / 2 ** 30:.0f} GiB (shorten the outage, "
            "or use --format md or csv, which do not simulate)")
    return e
