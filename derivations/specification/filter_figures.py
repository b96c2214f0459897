"""Datasheet figures as the aided filter sees them.

A datasheet's figure and a Kalman filter's model parameter are not the same
number. This module maps each kind of figure that ``products.yml`` files
(:data:`derivations.specification.products.KINDS`) to the model of
:mod:`derivations.specification.aided`, states the rule, and computes every
factor from the derivation (:mod:`derivations.theory.allan`):

* **turn-on bias, bias repeatability, initial tolerance** (gyro drift,
  accelerometer bias): a random constant of σ = the figure, estimated by the
  filter in the aided phase; what the outage sees is the residual of that
  estimate at the loss (the analysis's posterior σ), not the figure. A
  "maximum" or "limit" is taken as 1σ (conservative: the σ is at most that);
* **in-run bias instability (Allan minimum)**: a first-order Gauss–Markov
  bias. The datasheet's figure B is the IEEE Std 952 reading, Allan minimum
  / c with c = √(2 ln 2/π); a Gauss–Markov process's Allan deviation peaks at
  p·σ at τ = x*·τ_c (p, x* from :func:`derivations.theory.allan.gauss_markov_peak`).
  Matching the peak to the Allan minimum gives σ = (c/p)·B and, when the
  averaging time τ_min of the minimum is known, τ_c = τ_min/x*; otherwise τ_c
  is the parameter file's ``random.*_correlation_time`` (stated);
* **random walk, noise density**: the white-noise density N of the readings
  (ARW, VRW), as the book's random rows read them;
* **scale factor, misalignment**: not states of this filter; they stay the
  book's deterministic rows at their full value (listed, not converted).

A figure the datasheet does not publish is zero in the model and listed as
such: the residuals are then those of the published figures only.

The verdict of a product (:mod:`derivations.specification.verdict`) reads the
analysis of these figures: the heading and velocity residuals at the loss are
its ``initial.heading`` and ``initial.velocity`` rows, and a turn-on bias enters
as its residual, each at k·σ (k of the probability reading, as the random rows).
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

from .aided import IMUModel, SensorModel
from .params import Parameters
from ..common.cache import disk_cache

#: the turn-on kinds, the in-run kind, the white-noise kinds (products.KINDS' spellings)
TURN_ON = ("bias, 1 sigma", "bias repeatability, turn-on to turn-on", "initial tolerance")
IN_RUN = ("in-run bias instability (Allan minimum)",)
#: a Gauss–Markov σ as the requirement states it (a typed figure of the page or predict):
#: the model's σ as given, no conversion
GM_SIGMA = ("Gauss–Markov bias, 1 sigma",)
WHITE = ("random walk", "noise density")
#: figure row -> (sensor, the model field it sets)
ROW_FIELD = {"gyro.drift": ("gyro", "bias"), "accel.bias": ("accel", "bias"),
             "gyro.bias_instability": ("gyro", "gm_sigma"),
             "accel.bias_instability": ("accel", "gm_sigma"),
             "gyro.arw": ("gyro", "noise"), "accel.vrw": ("accel", "noise")}
NOT_STATES = ("gyro.scale_factor", "gyro.misalignment", "accel.scale_factor", "accel.misalignment")


@dataclass(frozen=True)
class Conversion:
    """One figure's way into the model: ``factor`` × figure = ``value`` (SI)."""

    row: str
    kind: str
    statistic: str
    figure: float | None         # SI, None when not published
    field: str                   # "gyro.bias", "accel.gm_sigma", ... or "not a state"
    factor: float
    value: float | None
    rule: str


@lru_cache(maxsize=None)
@disk_cache
def gauss_markov_factors() -> dict:
    """c (IEEE floor factor), p and x* (the Gauss–Markov peak), σ/B = c/p.

    Derived by SymPy once per package version and kept in the derivation
    cache: a warm command-line call derives nothing.

    Returns
    -------
    dict
        ``c``: the IEEE Std 952 bias-instability factor √(2 ln 2/π) ≈ 0.664 [1]
        (:func:`derivations.theory.allan.bias_instability_factor`); ``peak``: p, the
        peak of a Gauss–Markov process's Allan deviation per σ [1]; ``x_star``: x*, the
        averaging time of that peak per correlation time, τ/τ_c [1]
        (:func:`derivations.theory.allan.gauss_markov_peak`); ``sigma_per_B``: c/p [1],
        the Gauss–Markov σ per datasheet bias instability B.
    """
    from ..theory import allan as AL
    c = float(AL.bias_instability_factor())
    x_star, peak = AL.gauss_markov_peak()
    return {"c": c, "peak": peak, "x_star": x_star, "sigma_per_B": c / peak}


def rule(kind: str, statistic: str = "1 sigma") -> tuple[str, str]:
    """(target, rule text) of a figure kind.

    Parameters
    ----------
    kind : str
        The datasheet figure's kind (a spelling of
        :data:`derivations.specification.products.KINDS`, or of :data:`GM_SIGMA`);
        any other text is not a state of the filter.
    statistic : str
        The figure's statistic (``"1 sigma"``, ``"typical"``, ``"maximum"``, ``"limit"``,
        ``"not stated"``); only a turn-on kind reads it (a maximum or limit is taken
        as 1σ, said in the rule).

    Returns
    -------
    tuple of (str, str)
        The target field of :class:`~derivations.specification.aided.SensorModel`
        (``"bias"`` for :data:`TURN_ON`, ``"gm_sigma"`` for :data:`IN_RUN` and
        :data:`GM_SIGMA`, ``"noise"`` for :data:`WHITE`) or ``"not a state"``, and the
        rule in words.
    """
    if kind in TURN_ON:
        extra = " (a maximum or limit is taken as 1σ: conservative)" \
            if statistic in ("maximum", "limit") else ""
        return "bias", ("turn-on random constant, σ = the figure; estimated while aided, "
                        "the outage sees its residual" + extra)
    if kind in IN_RUN:
        return "gm_sigma", ("Gauss–Markov bias: σ = (c/p)·B, c = √(2 ln 2/π) (IEEE 952 floor), "
                            "p = the Gauss–Markov Allan peak per σ")
    if kind in GM_SIGMA:
        return "gm_sigma", "Gauss–Markov bias: σ as given (the requirement's own figure)"
    if kind in WHITE:
        return "noise", "white-noise density N of the readings (ARW, VRW)"
    return "not a state", "not a state of the filter: stays the book's deterministic row at its full value"


def convert(figures: dict, p: Parameters, name: str = "IMU",
            tau_min: dict | None = None) -> tuple[IMUModel, list]:
    """The IMU model of a product's figures and how each figure entered it.

    A bias row's figure goes where its kind says (:func:`rule`), not by its row; a
    scale-factor or misalignment row is never a state, whatever its kind; an
    in-run bias instability B becomes σ = (c/p)·B (:func:`gauss_markov_factors`),
    every other figure enters as it is. A row not published is zero in the model.

    Parameters
    ----------
    figures : dict
        ``{row: products.Figure}`` (a product's ``figures``), or
        ``{row: (SI value, kind, statistic)}``; rows are keys of :data:`ROW_FIELD` or
        :data:`NOT_STATES`, values in the row's SI unit (bias [rad/s | m/s²], bias
        instability [rad/s | m/s²], ARW [rad/√s], VRW [m/s/√s], scale factor [1],
        misalignment [rad]).
    p : Parameters
        The parameter set: ``random_tau_gyro`` and ``random_tau_accel`` [s] give a
        Gauss–Markov row's τ_c where ``tau_min`` does not.
    name : str
        The model's name, for tables (default ``"IMU"``).
    tau_min : dict, optional
        Averaging time [s] of the Allan minimum per sensor (``{"gyro": ..., "accel":
        ...}``); a given one sets τ_c = τ_min/x*. None: the parameter file's τ_c.

    Returns
    -------
    tuple of (IMUModel, list of Conversion)
        The :class:`~derivations.specification.aided.IMUModel` (SI: ``bias`` 1σ
        [rad/s | m/s²], ``noise`` N [rad/√s | m/s/√s], ``gm_sigma`` stationary 1σ
        [rad/s | m/s²], ``gm_tau`` [s]), and one :class:`Conversion` per row of
        :data:`ROW_FIELD` then :data:`NOT_STATES` (``figure``, ``value`` SI, None where
        not published or not a state; ``factor`` [1]; ``field`` the model field set).
    """
    gm = gauss_markov_factors()
    fields = {"gyro": {}, "accel": {}}
    conv = []
    for row in list(ROW_FIELD) + list(NOT_STATES):
        f = figures.get(row)
        if f is None:
            target = ROW_FIELD.get(row, (row.split(".")[0], "not a state"))[1]
            conv.append(Conversion(row, "not published", "", None,
                                   f"{row.split('.')[0]}.{target}" if row in ROW_FIELD else "not a state",
                                   0.0, 0.0 if row in ROW_FIELD else None,
                                   "not published: zero in the model" if row in ROW_FIELD else
                                   rule("")[1]))
            continue
        value, kind, stat = (f.value, f.kind, f.statistic) if hasattr(f, "kind") else f
        # a scale factor or misalignment is never a state, whatever its kind says (a
        # scale factor's "initial tolerance" is not a turn-on bias)
        target, text = rule(kind, stat) if row in ROW_FIELD else rule("")
        sensor = row.split(".")[0]
        if target == "not a state":
            conv.append(Conversion(row, kind, stat, value, "not a state", 0.0, None, text))
            continue
        factor = gm["sigma_per_B"] if kind in IN_RUN else 1.0
        fields[sensor][target] = factor * value
        if target == "gm_sigma":
            tmin = (tau_min or {}).get(sensor)
            tau = tmin / gm["x_star"] if tmin else (p.random_tau_gyro if sensor == "gyro"
                                                    else p.random_tau_accel)
            fields[sensor]["gm_tau"] = tau
            text += (f"; τ_c = τ_min/x*" if tmin else
                     f"; τ_c from random.{sensor}_correlation_time")
        conv.append(Conversion(row, kind, stat, value, f"{sensor}.{target}", factor,
                               factor * value, text))
    imu = IMUModel(SensorModel(**fields["gyro"]), SensorModel(**fields["accel"]), name)
    return imu, conv


def for_product(name: str, p: Parameters, path=None) -> tuple[IMUModel, list]:
    """:func:`convert` for a product of ``products.yml`` (by name).

    Parameters
    ----------
    name : str
        The product's ``name``, or ``"manufacturer name"``.
    p : Parameters
        The parameter set (as :func:`convert` reads it; no ``tau_min`` is given).
    path : str or pathlib.Path, optional
        The products file; None (default): ``products.yml`` at the repository root.

    Returns
    -------
    tuple of (IMUModel, list of Conversion)
        As :func:`convert`, the model named ``"manufacturer name"``.

    Raises
    ------
    ProductError
        The product is not in the file, or the file is malformed
        (:func:`derivations.specification.products.load`).
    """
    from . import products
    for prod in products.load(path):
        if name in (prod.name, f"{prod.manufacturer} {prod.name}"):
            return convert(prod.figures, p, f"{prod.manufacturer} {prod.name}")
    raise products.ProductError(f"product {name!r} is not in the products file")
