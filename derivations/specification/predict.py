"""The linear model along five named flights, checked against the strapdown simulation.

The verdict of a product (does it meet the unit requirement?) is
:mod:`derivations.specification.verdict`: the budget's joint model over every
flight of the envelope, worst joint signs plus k·σ of the random figures, in the
reading's window. This module keeps the part of the page *What does my IMU give
me?* that checks the linear model itself: along each flight of :data:`FLIGHTS`
(five named flights: the straight outage judged over the outage, the others up
to the end of their last manoeuvre + T_S/2 + margin), every axis of every
deterministic row at a unit error gives |δp|(t) by the envelope's derived error
lines (:mod:`derivations.specification.envelope`), with the gyros also reading
the Earth rate and the transport rate; a product's error is its figure times
that, each row at its worst signs at each time, and the rows together their
worst-case linear sum Σₖ figureₖ·|responseₖ(t)|. Units are SI throughout.
:func:`simulate` flies the same figures in pyins with every component at once.

It is not a verdict: it has no random rows and no reading; the command line's
``predict`` is the verdict.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..common.cache import disk_cache
from . import spec
from .params import Parameters

ROW_KEYS = spec.ROW_KEYS
#: time after the last manoeuvre over which the Schuler peak is searched, beyond T_S/2
MARGIN = 120.0
T_BEFORE = 60.0
DEFAULT_DT = 1.0
#: the agreement with the simulation is judged within 10 %, or within this
#: fraction of δr where the error itself is that small (what the linear model
#: leaves out, the attitude error's own rotation with the Earth, is then the
#: larger part)
AGREEMENT_FLOOR = 0.02


# --------------------------------------------------------------------------
# flights: one entry each
# --------------------------------------------------------------------------

@dataclass(frozen=True)
class Flight:
    """A flight after the loss of GNSS: a label and its envelope flight.

    ``flight(p)`` returns the :class:`derivations.specification.envelope.Flight` flown: its
    manoeuvres start after :data:`T_BEFORE` s of straight flight (none for the
    straight outage). A flight with manoeuvres is judged up to the end of the
    last manoeuvre + T_S/2 + margin (the ``worst`` horizon); a flight without
    over the outage.
    """
    name: str
    label: str
    flight: object


def _turn(p, sign=1.0):
    from .envelope import Manoeuvre
    return Manoeuvre("turn", angle=sign * abs(p.turn_angle), bank=p.bank)


def _speed(p):
    from .envelope import Manoeuvre
    return Manoeuvre("speed", dv=abs(p.delta_v))


def _flight(manoeuvres, speed="max"):
    from .envelope import Flight as EF
    return lambda p: EF(tuple(manoeuvres(p)), p.speed if speed == "max" else p.speed_min,
                        T_BEFORE if manoeuvres(p) else 0.0)


FLIGHTS = {f.name: f for f in (
    Flight("straight", "straight outage", _flight(lambda p: ())),
    Flight("turn", "heading turn", _flight(lambda p: (_turn(p),))),
    Flight("speed", "speed change", _flight(lambda p: (_speed(p),), "min")),
    Flight("turn+speed", "heading turn, then speed change",
           _flight(lambda p: (_turn(p), _speed(p)), "min")),
    Flight("s-turn", "S-turn", _flight(lambda p: (_turn(p), _turn(p, -1.0)))),
)}


@lru_cache(maxsize=32)
def trajectory(p: Parameters, flight: str, dt: float = DEFAULT_DT):
    """The flight as a :class:`derivations.simulation.trajectories.Trajectory` (pyins input).

    Flown in pyins' gravity (WGS 84 at ``p.latitude`` and ``p.altitude``), starting
    heading north at longitude 0: a flight with manoeuvres is followed by T_S/2 +
    :data:`MARGIN` + 30 s of straight flight (T_S the longer of pyins' north and east
    Schuler periods there); the straight outage is ``p.outage`` of straight flight.
    Cached in the process.

    Parameters
    ----------
    p : Parameters
        The parameter set (the envelope's manoeuvres, ``latitude`` [rad], ``altitude``
        [m], ``outage`` [s]).
    flight : str
        The name of a flight of :data:`FLIGHTS`: ``"straight"``, ``"turn"``, ``"speed"``,
        ``"turn+speed"`` or ``"s-turn"``.
    dt : float
        Sampling step [s] (the IMU rate is 1/dt; default :data:`DEFAULT_DT`, 1 s).

    Returns
    -------
    derivations.simulation.trajectories.Trajectory
        Time [s], position (latitude, longitude [deg], altitude [m]), roll, pitch,
        heading [deg] and NED velocity [m/s] on t = k·dt, with the events
        ``manoeuvre_start``, ``manoeuvre_end`` (with manoeuvres) and ``end`` [s].

    Raises
    ------
    KeyError
        ``flight`` not a name of :data:`FLIGHTS`.
    """
    from ..simulation import trajectories as tr
    from . import envelope as E
    f = FLIGHTS[flight].flight(p)
    g = tr.gravity(p.latitude, p.altitude)
    segs = E.segments(f, p, g)
    if f.manoeuvres:
        ts = max(tr.schuler_period(p.latitude, p.altitude, d) for d in ("north", "east"))
        segs.append(tr.straight(ts / 2 + MARGIN + 30.0))
    else:
        segs = [tr.straight(p.outage)]
    return tr.concatenate(segs, f.speed, p.altitude, p.latitude, dt)


def window(p: Parameters, flight: str, dt: float = DEFAULT_DT) -> tuple:
    """[t0, t1] of the flight: the outage, or the last manoeuvre + T_S/2 + margin.

    The window of :func:`trajectory` as ``strapdown.window_for(…, "schuler")``
    reads it (T_S of pyins' Earth at the trajectory's first point), from the
    sampled profile only: no pyins trajectory is integrated (tested equal).

    Parameters
    ----------
    p : Parameters
        The parameter set (``outage`` [s], ``latitude`` [rad], ``altitude`` [m], the
        manoeuvres).
    flight : str
        The name of a flight of :data:`FLIGHTS`: ``"straight"``, ``"turn"``, ``"speed"``,
        ``"turn+speed"`` or ``"s-turn"``.
    dt : float
        Sampling step [s] (default :data:`DEFAULT_DT`, 1 s).

    Returns
    -------
    tuple of float
        ``(t0, t1)`` [s after the loss of GNSS]: t0 = 0; t1 = min(``p.outage``, the last
        sample) for the straight outage, else min(end of the last manoeuvre + T_S/2 +
        :data:`MARGIN`, the end of the trajectory).

    Raises
    ------
    KeyError
        ``flight`` not a name of :data:`FLIGHTS`.
    """
    from ..simulation import trajectories as tr
    from . import envelope as E
    f = FLIGHTS[flight].flight(p)
    if not f.manoeuvres:
        return 0.0, min(p.outage, float(tr.grid_size([tr.straight(p.outage)], dt) - 1) * dt)
    g = tr.gravity(p.latitude, p.altitude)
    ts = max(tr.schuler_period(p.latitude, p.altitude, d) for d in ("north", "east"))
    segs = E.segments(f, p, g) + [tr.straight(ts / 2 + MARGIN + 30.0)]
    events = tr.sample(segs, f.speed, dt, samples=1)[4]
    # the latitude as the trajectory stores it and window_for reads it back (degrees and back)
    lat = np.deg2rad(np.rad2deg(np.deg2rad(np.rad2deg(p.latitude))))
    t1 = events["manoeuvre_end"] + tr.schuler_period(lat, p.altitude) / 2 + MARGIN
    return 0.0, min(t1, events["end"])


def per_unit(p: Parameters, flight: str, dt: float = DEFAULT_DT, earth: bool = True):
    """Per-unit-error |δp|(t) of each row over the flight: ``(t, {key: array})`` [m per SI unit].

    The linear model of :func:`derivations.specification.envelope.response` along the flight
    (in the file's gravity and radius), with ``earth`` the gyros reading the Earth rate
    and the transport rate, every axis of the row at the unit error, the worst signs at
    each time.

    Parameters
    ----------
    p : Parameters
        The parameter set (SI).
    flight : str
        The name of a flight of :data:`FLIGHTS`: ``"straight"``, ``"turn"``, ``"speed"``,
        ``"turn+speed"`` or ``"s-turn"``.
    dt : float
        Time step [s] (default :data:`DEFAULT_DT`, 1 s).
    earth : bool
        The gyros also read the Earth rate and the transport rate, the flight heading
        north at ``p.latitude`` (default True).

    Returns
    -------
    tuple
        ``(t, {key: ndarray})``: the times t [s] from the loss of GNSS and, for every
        key of :data:`ROW_KEYS`, the horizontal error |δp|(t) [m per SI unit of the
        row's error: per rad/s, per 1, per rad, per m/s²] at the worst signs of its axes
        at each time.

    Raises
    ------
    KeyError
        ``flight`` not a name of :data:`FLIGHTS`.
    """
    from . import envelope as E
    r = E.response(FLIGHTS[flight].flight(p), p, dt, earth=earth)
    out = {}
    for key in ROW_KEYS:
        xy = E._combinations(r.rows[key])
        out[key] = np.hypot(xy[..., 0], xy[..., 1]).max(axis=0)
    return r.time, out


# --------------------------------------------------------------------------
# a product's figures: the one place products are read
# --------------------------------------------------------------------------

def product_figures(name: str, path=None) -> dict:
    """``{row key: SI figure or None}`` of the product ``name`` in ``products.yml``.

    Matches the product's name or "manufacturer name". Raises
    :class:`derivations.specification.products.ProductError` naming the allowed products.

    Parameters
    ----------
    name : str
        The product's name, or its manufacturer and name separated by a space.
    path : str or pathlib.Path
        The products file (default None: ``products.yml`` at the repository root).

    Returns
    -------
    dict
        ``{key: figure}`` for every key of :data:`ROW_KEYS`: the product's figure in the
        row's SI unit (gyro drift [rad/s], scale factors [1], misalignments [rad],
        accelerometer bias [m/s²]), or None where it is not published.

    Raises
    ------
    derivations.specification.products.ProductError
        ``name`` is not in the products file (the message names the allowed products),
        or the products file is malformed.
    """
    from . import products
    prod = products.find(name, path)
    return {k: (prod.figures[k].value if k in prod.figures else None) for k in ROW_KEYS}


def product_names(path=None) -> list:
    """The names of the products of the products file, in the file's order.

    Parameters
    ----------
    path : str or pathlib.Path
        The products file (default None: ``products.yml`` at the repository root).

    Returns
    -------
    list of str
        The products' names.

    Raises
    ------
    derivations.specification.products.ProductError
        The products file is malformed.
    """
    from . import products
    return [pr.name for pr in products.load(path)]


def read_figure(key: str, text: str) -> float:
    """A figure typed by the reader (e.g. "0.01 deg/h") in the row's SI unit.

    Parameters
    ----------
    key : str
        The row (e.g. ``"gyro.drift"``), a key of
        :data:`derivations.specification.products.SI_UNIT`.
    text : str
        One number and one unit, of the row's dimension (an angle rate for a drift, a
        ratio for a scale factor, an angle for a misalignment, an acceleration for a
        bias).

    Returns
    -------
    float
        The figure in the row's SI unit (rad/s, 1, rad, m/s² ...), finite and not
        negative.

    Raises
    ------
    derivations.specification.products.ProductError
        ``text`` is not one number and one unit, has a unit of another dimension, or is
        negative or not finite; the message names the option (``--gyro-drift`` ...).
    """
    from . import products
    return products.convert(key, text, f"--{key.replace('.', '-').replace('_', '-')}")


# --------------------------------------------------------------------------
# the prediction
# --------------------------------------------------------------------------

@dataclass
class FlightPrediction:
    flight: str
    label: str
    time: np.ndarray                 # [s]
    contributions: dict              # key -> |δp| contribution [m] (figure × per-unit)
    total: np.ndarray                # worst-case linear sum [m]
    window: tuple
    delta_r: float

    @property
    def mask(self):
        t0, t1 = self.window
        return (self.time >= t0 - 1e-9) & (self.time <= t1 + 1e-9)

    @property
    def peak(self) -> float:
        return float(np.max(self.total[self.mask]))

    @property
    def peak_time(self) -> float:
        m = self.mask
        return float(self.time[m][int(np.argmax(self.total[m]))])

    @property
    def time_to_delta_r(self) -> float | None:
        """First time the predicted error reaches δr within the window (None: never)."""
        m = self.mask
        hit = np.nonzero(self.total[m] >= self.delta_r)[0]
        return float(self.time[m][hit[0]]) if hit.size else None

    @property
    def shares(self) -> dict:
        """Each error's share of the total at the time of the peak (they add up to 1)."""
        k = int(np.nonzero(self.mask)[0][int(np.argmax(self.total[self.mask]))])
        tot = self.total[k]
        return {key: (float(c[k] / tot) if tot > 0 else 0.0) for key, c in self.contributions.items()}

    @property
    def dominant(self) -> str:
        s = self.shares
        return max(s, key=s.get)


@dataclass
class Prediction:
    name: str
    figures: dict                    # key -> SI or None (not published)
    flights: dict                    # flight -> FlightPrediction


def predict(figures: dict, p: Parameters, flights=None, name: str = "figures",
            dt: float = DEFAULT_DT, earth: bool = True) -> Prediction:
    """Predicted |δp|(t) of the errors ``figures`` over the flights.

    Each row's contribution is its figure times :func:`per_unit` (the worst signs of
    its axes at each time); the total is their worst-case linear sum. With ``earth``
    the gyros read the Earth rate and the transport rate too.

    Parameters
    ----------
    figures : dict
        ``{key: figure}``: the figure of rows of :data:`ROW_KEYS` in the row's SI unit
        (gyro drift [rad/s], scale factors [1], misalignments [rad], accelerometer bias
        [m/s²]), or None (not published); a row absent or None counts 0.
    p : Parameters
        The parameter set (SI); ``p.delta_r`` [m] is the requirement compared with.
    flights : iterable of str
        Names of :data:`FLIGHTS` (default None: all five, in their order).
    name : str
        The name of the prediction (a product's name; default ``"figures"``).
    dt : float
        Time step [s] (default :data:`DEFAULT_DT`, 1 s).
    earth : bool
        The gyros also read the Earth rate and the transport rate (default True).

    Returns
    -------
    Prediction
        ``name``; ``figures`` (a copy of ``figures``); ``flights``: ``{flight name:
        FlightPrediction}``, each with ``time`` [s], ``contributions`` ``{key: |δp|(t)
        [m]}``, ``total`` [m] (the worst-case linear sum), ``window`` (t0, t1) [s],
        ``delta_r`` [m], and, within the window, ``peak`` [m], ``peak_time`` [s],
        ``time_to_delta_r`` [s] (None: never), ``shares`` (each row's fraction of the
        total at the peak) and ``dominant`` (the row of the largest share).

    Raises
    ------
    ValueError
        A name of ``flights`` is not one of :data:`FLIGHTS`.
    """
    flights = list(FLIGHTS) if flights is None else list(flights)
    out = {}
    for fl in flights:
        if fl not in FLIGHTS:
            raise ValueError(f"flight {fl!r}: use one of {', '.join(FLIGHTS)}")
        t, unit = per_unit(p, fl, dt, earth)
        contrib = {k: (figures.get(k) or 0.0) * unit[k] for k in ROW_KEYS}
        total = sum(contrib.values())
        out[fl] = FlightPrediction(fl, FLIGHTS[fl].label, t, contrib, total, window(p, fl, dt),
                                   p.delta_r)
    return Prediction(name, dict(figures), out)


def for_product(name: str, p: Parameters, flights=None, overrides: dict | None = None,
                dt: float = DEFAULT_DT, path=None) -> Prediction:
    """:func:`predict` for a product of the products file, figures optionally overridden.

    Parameters
    ----------
    name : str
        The product's name, or its manufacturer and name (:func:`product_figures`);
        also the prediction's name.
    p : Parameters
        The parameter set (SI).
    flights : iterable of str
        Names of :data:`FLIGHTS` (default None: all five).
    overrides : dict
        ``{key: figure}`` in the row's SI unit, replacing the product's figures; a None
        value keeps the product's (default None: no override).
    dt : float
        Time step [s] (default :data:`DEFAULT_DT`, 1 s).
    path : str or pathlib.Path
        The products file (default None: ``products.yml`` at the repository root).

    Returns
    -------
    Prediction
        As :func:`predict` (the gyros reading the Earth rate and the transport rate),
        named ``name``.

    Raises
    ------
    derivations.specification.products.ProductError
        ``name`` is not in the products file, or the file is malformed.
    ValueError
        A name of ``flights`` is not one of :data:`FLIGHTS`.
    """
    figs = product_figures(name, path)
    figs.update({k: v for k, v in (overrides or {}).items() if v is not None})
    return predict(figs, p, flights, name, dt)


# --------------------------------------------------------------------------
# verification: the strapdown simulation, all errors at once
# --------------------------------------------------------------------------

#: row -> (pyins sensor, pyins error kind): the one mapping, in derivations.specification.budget
from .budget import KIND as _KIND  # noqa: E402


@dataclass
class Simulated:
    flight: str
    peak: float                      # [m] all errors at once, worst-case signs
    peak_time: float
    superposed_peak: float           # [m] the same signs, superposed single runs
    series: np.ndarray               # |δp|(t) of the all-at-once run


def simulate(figures: dict, p: Parameters, flight: str, dt: float = DEFAULT_DT,
             angles: int = 360) -> Simulated:
    """The pyins strapdown simulation of the flight with every published error at once.

    Every axis of every row at the product's figure; the signs are those that
    maximise the peak of the superposed single-component runs (for each time,
    the largest vertex of the zonotope Σ ±cᵢ(t), found over a grid of
    directions); then one run with all components injected at once with those
    signs gives the reported peak. Cached on disk by the figures and the
    parameter values.

    Parameters
    ----------
    figures : dict
        ``{key: figure}`` of rows of :data:`ROW_KEYS` in the row's SI unit (gyro drift
        [rad/s], scale factors [1], misalignments [rad], accelerometer bias [m/s²]); a
        row absent, None or 0 is not injected.
    p : Parameters
        The parameter set (SI).
    flight : str
        The name of a flight of :data:`FLIGHTS`: ``"straight"``, ``"turn"``, ``"speed"``,
        ``"turn+speed"`` or ``"s-turn"``.
    dt : float
        IMU step of the trajectory [s] (default :data:`DEFAULT_DT`, 1 s).
    angles : int
        Number of directions of the grid, equally spaced over [0, π) (default 360).

    Returns
    -------
    Simulated
        ``flight`` (the name); ``peak`` [m], the largest horizontal position error of
        the all-at-once run within :func:`window`, and ``peak_time`` [s], its time;
        ``superposed_peak`` [m], the largest of the superposed single runs with the
        same signs, within the window; ``series``, |δp|(t) [m] of the all-at-once run
        on the whole trajectory's time grid.

    Raises
    ------
    KeyError
        ``flight`` not a name of :data:`FLIGHTS`.
    """
    figs = {k: figures[k] for k in sorted(figures)}
    return _simulate_disk(figs, dataclasses.replace(p, source=""), flight, float(dt), int(angles))


@disk_cache
def _simulate_disk(figures: dict, p: Parameters, flight: str, dt: float, angles: int) -> Simulated:
    import warnings

    from ..simulation import strapdown as sd
    traj = trajectory(p, flight, dt)
    t = traj.time
    comps = [(k, ax) for k in ROW_KEYS if figures.get(k) for ax in sd.axes_for(_KIND[k][1])]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        C = np.stack([sd.simulate_error(traj, *_KIND[k], ax, figures[k]).values for k, ax in comps])
        t0, t1 = window(p, flight, dt)
        m = (t >= t0 - 1e-9) & (t <= t1 + 1e-9)
        th = np.linspace(0.0, math.pi, angles, endpoint=False)
        U = np.stack([np.cos(th), np.sin(th)])
        proj = np.abs(np.einsum("ntc,ca->nta", C[:, m], U)).sum(0)
        ti, ai = np.unravel_index(int(np.argmax(proj)), proj.shape)
        s = np.sign(C[:, m][:, ti] @ U[:, ai])
        s[s == 0] = 1.0
        sup = np.hypot(*np.tensordot(s, C, axes=1).T)
        inj = [(*_KIND[k], ax, si * figures[k]) for (k, ax), si in zip(comps, s)]
        A = np.hypot(*sd.simulate_errors(traj, inj).values.T)
    j = int(np.argmax(A[m]))
    return Simulated(flight, float(A[m][j]), float(t[m][j]), float(np.max(sup[m])), A)


# --------------------------------------------------------------------------
# presentation
# --------------------------------------------------------------------------

NAMES = {k: " ".join(spec.LABEL[k]) for k in ROW_KEYS}


def number(v: float) -> str:
    """Three significant digits below 1,000, never in e-notation (72,000; 0.0000314).

    From 1,000 up in magnitude the number is rounded to the unit (72,345 stays
    "72,345"); thousands are separated by commas.

    Parameters
    ----------
    v : float
        Any number.

    Returns
    -------
    str
        The text: "0" for zero, "unbounded" for an infinite or NaN value.
    """
    if v == 0 or not math.isfinite(v):
        return "0" if v == 0 else "unbounded"
    digits = max(0, 2 - int(math.floor(math.log10(abs(v)))))
    text = f"{round(v, digits):,.{digits}f}"
    return text.rstrip("0").rstrip(".") if "." in text else text


def length(metres: float) -> str:
    """A distance for a reader: metres below 1 km, else km, three significant digits.

    Parameters
    ----------
    metres : float
        The distance [m].

    Returns
    -------
    str
        ``"<number> m"`` below 1,000 m, else ``"<number> km"`` (:func:`number`).
    """
    return f"{number(metres)} m" if metres < 1e3 else f"{number(metres / 1e3)} km"


def figure_text(key: str, value: float | None) -> str:
    """A figure in the table's display unit, or 'not published'.

    Parameters
    ----------
    key : str
        The row, a key of :data:`ROW_KEYS` (or ``initial.heading``, ``initial.velocity``).
    value : float
        The figure in the row's SI unit, or None (not published).

    Returns
    -------
    str
        Three significant digits (:func:`number`) and the display unit: °/h (gyro
        drift), ppm (scale factors), ″ (misalignments), µg (accelerometer bias); °
    and m/s for the initial errors.

    Raises
    ------
    KeyError
        ``key`` has no display unit.
    """
    if value is None:
        return "not published"
    v, unit = spec.in_unit(key, value)
    return f"{number(v)} {unit}"


def summary_rows(pred: Prediction) -> list:
    """One dict per flight: peak, its time, time to δr, dominant error and its share.

    Display strings; the first key, ``flight``, names the row.

    Parameters
    ----------
    pred : Prediction
        A prediction (:func:`predict`).

    Returns
    -------
    list of dict
        Per flight of ``pred``, in its order: ``"flight"`` (the label), ``"peak |δp|"``
        (:func:`length`), ``"at"`` (the peak's time [min]), ``"reaches δr"`` (``"never"``
        or ``"after <t> min"``), ``"dominant error"`` (the row's name and its share [%]).
    """
    rows = []
    for f in pred.flights.values():
        ttr = f.time_to_delta_r
        rows.append({"flight": f.label,
                     "peak |δp|": length(f.peak),
                     "at": f"{f.peak_time / 60:.1f} min",
                     "reaches δr": "never" if ttr is None else f"after {ttr / 60:.1f} min",
                     "dominant error": f"{NAMES[f.dominant]} ({100 * f.shares[f.dominant]:.0f} %)"})
    return rows


def summary(pred: Prediction) -> "pd.DataFrame":
    """:func:`summary_rows` as a table indexed by the flight (a pandas DataFrame).

    Parameters
    ----------
    pred : Prediction
        A prediction (:func:`predict`).

    Returns
    -------
    pandas.DataFrame
        Indexed by ``flight`` (the label); columns ``peak |δp|``, ``at``, ``reaches δr``,
        ``dominant error`` (display strings).
    """
    import pandas as pd
    return pd.DataFrame(summary_rows(pred)).set_index("flight")


def summary_markdown(pred: Prediction) -> str:
    """:func:`summary` as a Markdown table, as ``DataFrame.to_markdown`` writes it.

    tabulate's pipe format, without importing pandas.

    Parameters
    ----------
    pred : Prediction
        A prediction (:func:`predict`) of at least one flight.

    Returns
    -------
    str
        The table, one line per flight, headers those of :func:`summary_rows`.
    """
    from tabulate import tabulate
    rows = summary_rows(pred)
    return tabulate([list(r.values()) for r in rows], headers=list(rows[0]), tablefmt="pipe")


def figures_table(figures: dict) -> "pd.DataFrame":
    """The figures used, in display units ('not published' where None).

    Parameters
    ----------
    figures : dict
        ``{key: figure}`` in the row's SI unit or None; a row absent counts as not
        published.

    Returns
    -------
    pandas.DataFrame
        One column, ``figure`` (:func:`figure_text`), indexed by the rows' names
        (:data:`NAMES`), in the order of :data:`ROW_KEYS`.
    """
    import pandas as pd
    return pd.DataFrame({"figure": {NAMES[k]: figure_text(k, figures.get(k)) for k in ROW_KEYS}})


def as_json(pred: Prediction, p: Parameters) -> dict:
    """The stable JSON form of ``python -m derivations predict`` (SI units).

    Parameters
    ----------
    pred : Prediction
        A prediction (:func:`predict`).
    p : Parameters
        The parameter set written under ``parameters``.

    Returns
    -------
    dict
        ``parameters`` (the parameter set, SI); ``product`` (the prediction's name);
        ``figures``: ``{key: {"si_unit", "value" (SI or None), "display" (str or None)}}``;
        ``flights``: ``{flight name: {"label", "peak_m" [m], "peak_time_s" [s],
        "time_to_delta_r_s" [s] or None, "dominant" (a row key), "window_s" [t0, t1] [s],
        "contributions_m" (each row's |δp| at the peak [m]), "shares" (fractions)}}``.
    """
    flights = {}
    for name, f in pred.flights.items():
        k = int(np.nonzero(f.mask)[0][int(np.argmax(f.total[f.mask]))])
        flights[name] = {
            "label": f.label, "peak_m": f.peak, "peak_time_s": f.peak_time,
            "time_to_delta_r_s": f.time_to_delta_r, "dominant": f.dominant,
            "window_s": list(f.window),
            "contributions_m": {key: float(c[k]) for key, c in f.contributions.items()},
            "shares": f.shares}
    return {"parameters": spec.as_json(p)["parameters"],
            "product": pred.name,
            "figures": {k: {"si_unit": spec.SI_UNIT[k], "value": pred.figures.get(k),
                            "display": (None if pred.figures.get(k) is None
                                        else spec.display(k, pred.figures[k]))} for k in ROW_KEYS},
            "flights": flights}


def plot(pred: Prediction, p: Parameters):
    """|δp|(t) per flight: the total and each error's contribution, with δr dotted.

    Parameters
    ----------
    pred : Prediction
        A prediction (:func:`predict`).
    p : Parameters
        The parameter set (``p.delta_r`` [m], the dotted line).

    Returns
    -------
    matplotlib.figure.Figure
        One panel per flight, two columns: time after the loss of GNSS [min] against
        |δp| [km] within the flight's window, the rows that contribute and the
        worst-case total; one legend below.
    """
    import matplotlib.pyplot as plt
    n = len(pred.flights)
    cols = 2 if n > 1 else 1
    rows_ = math.ceil(n / cols)
    fig, axes = plt.subplots(rows_, cols, figsize=(7.2, 2.6 * rows_ + 0.6), squeeze=False)
    for ax, f in zip(axes.flat, pred.flights.values()):
        m = f.mask
        tm = f.time[m] / 60
        for key, c in f.contributions.items():
            if np.max(c[m]) > 0:
                ax.plot(tm, c[m] / 1e3, lw=1.0, label=NAMES[key])
        ax.plot(tm, f.total[m] / 1e3, color="k", lw=1.8, label="all together (worst case)")
        ax.axhline(p.delta_r / 1e3, color="0.4", ls=":", lw=1.2, label="δr")
        ax.set_title(f.label, fontsize=10)
        ax.set_xlabel("time after loss of GNSS [min]")
        ax.set_ylabel("|δp| [km]")
    for ax in list(axes.flat)[n:]:
        ax.axis("off")
    handles, labels = axes.flat[0].get_legend_handles_labels()
    for ax in list(axes.flat)[1:n]:
        for h, l in zip(*ax.get_legend_handles_labels()):
            if l not in labels:
                handles.append(h)
                labels.append(l)
    fig.legend(handles, labels, loc="lower center", ncol=3, fontsize=8, frameon=False)
    fig.suptitle(pred.name, fontsize=11)
    fig.tight_layout(rect=(0, 0.12 if rows_ > 1 else 0.2, 1, 1))
    return fig
