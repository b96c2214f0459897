"""Explore the specification: an in-browser calculator and its static face.

* :func:`calculator` is what the explore and specification pages show: an
  HTML block for the static book that loads the calculator (the page's
  engine, ``engine/``, copied to ``_static/engine/``). Its closed
  forms come from ``engine/generated/bounds.js``, which :mod:`derivations.codegen`
  prints from the same SymPy expressions as ``generated/table_bounds.py``; its
  envelope search is ``envelope_search.js`` (the algorithm of
  :func:`derivations.specification.envelope.envelope_bounds`, on the blocks of
  ``engine/generated/linear_model.js``, printed from the derivation as
  ``generated/linear_model.py`` is), run in a Web Worker whenever an input of
  the envelope changes. The hand-written ``calculator.js`` reads the inputs
  (the one-manoeuvre table's, :data:`CALCULATOR_INPUTS`, and the envelope's
  own, :data:`ENVELOPE_QUANTITIES` and :data:`ENVELOPE_CHOICES`), checks them
  against the file's ranges and relations, converts units with the generated
  factors, and draws the tables, the plot and the CSV. Its check of an IMU runs
  ``verdict.js`` on ``joint_model.js`` and ``aided_filter.js`` (the verdict of
  :mod:`derivations.specification.verdict`) in a second worker, with the
  products as :func:`check_live` carries them. Nothing runs in the
  notebook kernel: the kernel only writes the HTML (with the parameter file's
  values as the start values, its envelope search and allocated limits,
  :func:`live_envelope`, the check's data, and the static table as the
  fallback); the PDF gets the static table (the block's Markdown form).
* :func:`static_view` evaluates the one-manoeuvre table (``spec.single_table``) and a
  figure at given values (default: the parameter file's), deterministic, for
  the notebook's static cells.

Values are in display units (km, min, deg, m/s) and are named with their unit:
``delta_r_km``, ``outage_min``, ``bank_deg``, ``delta_v_m_s``.
"""
from __future__ import annotations

import html
import json
import math
from dataclasses import dataclass

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from ..specification import budget, spec
from ..specification.params import Parameters


@dataclass(frozen=True)
class Slider:
    """One slider: label, display unit, range, and the display-to-SI factor."""

    field: str      # Parameters field it overrides
    label: str
    unit: str
    lo: float
    hi: float
    step: float
    to_si: float    # SI value = display value · to_si


SLIDERS = {
    "delta_r_km": Slider("delta_r", "δr", "km", 0.5, 20.0, 0.1, 1000.0),
    # up to the end of the outage's range (45 min: derivations.specification.params.SPEC)
    "outage_min": Slider("outage", "outage", "min", 1.0, 45.0, 0.5, 60.0),
    "bank_deg": Slider("bank", "bank γ", "deg", 5.0, 75.0, 1.0, math.pi / 180),
    "delta_v_m_s": Slider("delta_v", "dV", "m/s", 10.0, 400.0, 5.0, 1.0),
}


#: the in-browser calculator's inputs: Parameters field -> (label, units as
#: (shown, pint unit), the first is the default). Their SI factors and ranges
#: are written into the generated script by :mod:`derivations.codegen`.
CALCULATOR_INPUTS = {
    "delta_r": ("allowed position error δr", (("km", "km"), ("m", "m"), ("nmi", "nmi"))),
    "outage": ("GNSS outage", (("min", "minute"), ("s", "s"), ("h", "hour"))),
    "bank": ("bank angle γ", (("deg", "degree"), ("rad", "rad"))),
    "turn_angle": ("heading change Δψ", (("deg", "degree"), ("rad", "rad"))),
    "delta_v": ("speed change dV", (("m/s", "m/s"), ("km/h", "km/h"), ("kn", "knot"))),
    "speed": ("speed V", (("m/s", "m/s"), ("km/h", "km/h"), ("kn", "knot"))),
}


def defaults(p: Parameters) -> dict:
    """Slider values (display units) of a parameter set: the sliders' start."""
    return {name: getattr(p, s.field) / s.to_si for name, s in SLIDERS.items()}


def overrides(**values) -> dict:
    """Slider values (display units) → SI keyword arguments of ``with_overrides``."""
    unknown = set(values) - set(SLIDERS)
    if unknown:
        raise TypeError(f"unknown slider(s) {sorted(unknown)}; allowed: {', '.join(SLIDERS)}")
    return {SLIDERS[k].field: float(v) * SLIDERS[k].to_si for k, v in values.items()
            if v is not None}


def parameters(p: Parameters, **values) -> Parameters:
    """``p`` with the given slider values (display units) applied."""
    return p.with_overrides(**overrides(**values))


def _num(key: str, value: float) -> str:
    number, unit = spec.in_unit(key, value)
    return f"{spec.sig3(number)} {unit}"


def table_frame(entries) -> pd.DataFrame:
    """The specification rows as a display table (3 significant digits)."""
    return pd.DataFrame([{
        "sensor": e.sensor, "error": e.error,
        "paper's formula": _num(e.key, e.paper),
        "one manoeuvre, worst": _num(e.key, e.worst),
        "one manoeuvre, outage": _num(e.key, e.outage),
        "derived/paper": f"{e.ratio:.2f}"} for e in entries])


def figure(p: Parameters, outages_min=None):
    """Each bound against the outage time at ``p``'s δr, bank and dV.

    Solid: the book's bound, horizon *worst*; dashed: horizon *outage*;
    dotted: the paper's formula. The vertical line marks ``p.outage``.
    """
    cur = p.outage / 60
    if outages_min is None:
        from ..specification.params import bounds_si
        outages_min = np.linspace(1.0, bounds_si("outage")[1] / 60, 60)
    grid = [p.with_overrides(outage=m * 60) for m in outages_min]
    fig, axes = plt.subplots(2, 3, figsize=(9, 5.2), sharex=True)
    for ax, key in zip(axes.flat, spec.ROW_KEYS):
        unit = spec.in_unit(key, 1.0)[1]
        for fn, style, label in ((lambda q: spec.single_bound(key, q, "worst"), "-", "one manoeuvre, worst"),
                                 (lambda q: spec.single_bound(key, q, "outage"), "--", "one manoeuvre, outage"),
                                 (lambda q: spec.paper_bound(key, q), ":", "paper's formula")):
            y = [spec.in_unit(key, fn(q))[0] for q in grid]
            ax.plot(outages_min, y, style, label=label)
        ax.axvline(cur, color="0.3", lw=0.8)
        ax.set_yscale("log")
        sensor, error = spec.LABEL[key]
        ax.set_title(f"{sensor}: {error}", fontsize=9)
        ax.set_ylabel(unit)
    for ax in axes[-1]:
        ax.set_xlabel("outage [min]")
    axes.flat[0].legend(fontsize=7)
    fig.suptitle(f"δr = {p.delta_r / 1000:.3g} km, bank = {math.degrees(p.bank):.3g}°, "
                 f"dV = {p.delta_v:.3g} m/s; vertical line: outage = {cur:.3g} min",
                 fontsize=10)
    fig.tight_layout()
    return fig


@dataclass
class View:
    """What the explorer shows at one set of slider values."""

    parameters: Parameters
    values: dict
    entries: list
    table: pd.DataFrame
    figure: object

    def bound(self, key: str) -> float:
        """The one-manoeuvre closed-form bound at the horizon in force, SI."""
        return next(e.spec for e in self.entries if e.key == key)


def static_view(p: Parameters, **values) -> View:
    """The table and the figure at slider values (defaults: ``p``'s own).

    Deterministic: the same inputs give the same table and the same figure.
    The caller closes the figure (``plt.close(view.figure)``).
    """
    given = {k: v for k, v in values.items() if v is not None}
    q = parameters(p, **given)      # only the given sliders: static_view(p) is p exactly
    vals = defaults(p)
    vals.update(given)
    entries = spec.single_table(q)
    return View(q, vals, entries, table_frame(entries), figure(q))


#: where the calculator's files are, seen from a page in notebooks/
STATIC_PREFIX = "../_static/"


def _si_defaults(p: Parameters) -> dict:
    from ..specification.params import SPEC
    return {f: getattr(p, f) for f in SPEC}


#: the envelope's own inputs of the calculator, beyond :data:`CALCULATOR_INPUTS`
#: (which feed the one-manoeuvre table too): quantities, as there, and choices
#: (label, the values offered; the parameter file's allowed ones)
ENVELOPE_QUANTITIES = {
    "speed_min": ("smallest speed V_min", (("m/s", "m/s"), ("km/h", "km/h"), ("kn", "knot"))),
    "margin": ("model margin m", (("%", "percent"), ("fraction", "dimensionless"))),
}
ENVELOPE_CHOICES = {
    "turns": "turns per outage",
    "reversals": "reversals (S-turns)",
    "speed_changes": "speed changes per outage",
    "delta_v_sign": "signs of dV",
}
#: the fields the envelope search reads (the JavaScript search's parameters;
#: ``loss_turn`` is added from the aided section, :func:`envelope.loss_turn`)
SEARCH_FIELDS = ("delta_r", "outage", "margin", "bank", "turn_angle", "turns", "reversals",
                 "speed_changes", "delta_v", "delta_v_sign", "roll_rate", "acceleration",
                 "speed", "speed_min", "radius", "gravity")


def search_parameters(p: Parameters) -> dict:
    """The parameters of the in-browser envelope search (``envelope_search.js``), SI:
    the fields it reads, and the turn GNSS may be lost in (``[bank, angle]`` or None)."""
    from ..specification import envelope
    out = {f: getattr(p, f) for f in SEARCH_FIELDS}
    lt = envelope.loss_turn(p)
    out["loss_turn"] = [float(lt[0]), float(lt[1])] if lt else None
    return out


def joint_parameters(p: Parameters) -> dict:
    """The parameters of the in-browser joint model (``joint_model.js``), SI: the
    envelope search's, and what the errors at the loss and the random rows read
    (the latitude and the Earth rate, the probability reading, the correlation
    times, the random rows' sensor and process, the step of their grid), and the
    aided section the filter flies (``aided_filter.js``; None when the file has none)."""
    import dataclasses

    from ..common.constants import EARTH_RATE
    from ..theory.random_errors import ROWS
    out = search_parameters(p)
    out.update(latitude=p.latitude, earth_rate=EARTH_RATE, reading=p.random_reading,
               tau_gyro=p.random_tau_gyro, tau_accel=p.random_tau_accel,
               random_rows=[{"key": k, "sensor": r[0], "process": r[1]} for k, r in ROWS.items()],
               rho_step=budget.RHO_STEP,
               aided=dataclasses.asdict(p.aided) if p.aided is not None else None)
    return out


def check_data(p: Parameters, path=None) -> dict:
    """What the page's check of an IMU (``verdict.js``) needs beside the joint model:
    each row's label and display unit with its SI factor (``verdict.show``), the
    small-error model's limits, the turn-on kinds the filter estimates, and every
    product of the products file as the verdict reads it (each figure classified,
    ``verdict.classify``, an Allan minimum with its Gauss–Markov σ) and as
    the filter models it (``filter_figures.convert``)."""
    import dataclasses

    from ..specification import filter_figures as FF
    from ..specification import limits, products
    from ..specification import random_rows as RR
    from ..specification import verdict as V
    display = {}
    for k in V.ALL_KEYS + V.INITIAL_KEYS:
        if k in V.RAND_KEYS:
            factor, unit = RR.to_datasheet(k, 1.0), RR.UNIT_LABEL[RR.ROWS[k][3]]
        else:
            factor, unit = spec.in_unit(k, 1.0)
        display[k] = {"label": V.label(k), "unit": unit, "factor": float(factor)}
    prods = []
    for pr in products.load(path):
        judged = {}
        for k in V.ALL_KEYS:
            f = pr.figures.get(k)
            j = V.classify(k, f.value, f.kind, f.statistic) if f else V.classify(k, None)
            judged[k] = {"value": j.value, "kind": j.kind, "statistic": j.statistic,
                         "used": j.used, "why": j.why, "model_value": j.model_value}
        imu, _ = FF.convert(pr.figures, p, pr.name)
        prods.append({"name": pr.name, "manufacturer": pr.manufacturer, "judged": judged,
                      "imu": {s: dataclasses.asdict(getattr(imu, s)) for s in ("gyro", "accel")}})
    return {"display": display, "max_small_angle": limits.MAX_SMALL_ANGLE,
            "max_small_ratio": limits.MAX_SMALL_RATIO, "turn_on": list(FF.TURN_ON),
            "bias_rows": list(V.BIAS_ROWS), "typed_random": {k: list(v) for k, v in V.TYPED_KINDS.items()},
            "products": prods}


def check_live(p: Parameters) -> dict:
    """What the calculator's check of an IMU carries: :func:`check_data`, the joint
    model's parameters beside the envelope search's (:func:`joint_parameters`), and
    the allocation's limits on the errors at the loss per metre of δr (at the
    parameter file's envelope, reading and margin: ``budget.bounds``)."""
    allocated = budget.bounds(p)
    joint = {k: v for k, v in joint_parameters(p).items() if k not in SEARCH_FIELDS + ("loss_turn",)}
    return {**check_data(p), "joint": joint,
            "initial": {k: float(f"{allocated[k] / p.delta_r:.12g}") for k in spec.INITIAL_KEYS}}


def input_meta(field: str, label: str, units) -> dict:
    """A number input of the calculator: its field, section, label, SI unit, the
    units offered with their SI factors (pint), and the file's range (the
    one-manoeuvre inputs in generated_bounds.js, the envelope's in the page)."""
    from ..specification.params import Q_, SPEC, input_range
    f = SPEC[field]
    return {"field": field, "section": f.section, "label": label, "si_unit": f.unit,
            "units": [[shown, float(Q_(1.0, pint_unit).to(f.unit).magnitude)] for shown, pint_unit in units],
            "range": input_range(field)}


def envelope_inputs(p: Parameters) -> dict:
    """The envelope inputs' metadata: ``{"quantities": [...], "choices": [...]}``,
    each quantity as the generated inputs are (units with SI factors, the
    file's range), each choice with the values the parameter file allows."""
    from ..specification.params import CHOICES, RANDOM_READINGS
    choices = []
    for field, label in ENVELOPE_CHOICES.items():
        c = CHOICES[field]
        choices.append({"field": field, "section": c.section, "label": label,
                        "values": list(c.values)})
    # the random rows' reading (k of the 2-D Gaussian): the parameter file's
    # random.probability_reading (the page's field random_reading)
    choices.append({"field": "random_reading", "name": "probability_reading", "section": "random",
                    "label": "random rows: probability reading", "values": list(RANDOM_READINGS)})
    # how δr is shared with every error at once (budget.METHODS; the weights: allocation_live)
    choices.append({"field": "allocation_method", "section": "allocation", "where": "allocation.method",
                    "label": "allocation with every error at once", "values": list(budget.METHODS)})
    return {"quantities": [input_meta(f, label, units) for f, (label, units) in ENVELOPE_QUANTITIES.items()],
            "choices": choices}


def random_live(p: Parameters) -> dict:
    """What the page needs for the random rows (``random_rows.js``): each row's
    sensor, process, label and datasheet unit (with the SI → datasheet factor),
    the correlation times, the file's reading and outage, and, at the parameter file's
    values, the single-error bounds per metre of δr and the joint fraction z of
    the allocation (every random row at z times its single bound)."""
    import dataclasses

    from ..specification import random_rows as RR
    from ..theory.random_errors import ROWS, UNIT_LABEL
    z = budget.allocate(p).z
    rows = []
    for key, (sensor, process, si, ds, label) in ROWS.items():
        rows.append({"key": key, "sensor": sensor, "process": process, "error": label,
                     "unit": UNIT_LABEL[ds], "factor": RR.to_datasheet(key, 1.0),
                     "single": float(f"{RR.bound(key, p) / p.delta_r:.12g}")})
    a, a_r = budget.weights(p)
    return {"rows": rows, "tau_gyro": p.random_tau_gyro, "tau_accel": p.random_tau_accel,
            "reading": p.random_reading, "joint_fraction": float(z), "outage": p.outage,
            # the conservative allocation's shape (budget.conservative): every row of the
            # budget (the errors at the loss too) and the random rows
            "shape": {"method": p.allocation_method, "rows": dict(zip(budget.KEYS, map(float, a))),
                      "sum": float(a.sum()), "random": float(a_r), "rho_step": budget.RHO_STEP,
                      "rho_max": budget._rho_max(p),
                      # ρ(t) on budget.RHO_STEP's grid at the file's outage (the optimiser's
                      # allocation in the page reads it there; random_rows.rhoTable elsewhere)
                      "rho_table": [list(map(float, v)) for v in budget._rho_table(
                          dataclasses.replace(p, source=""))]}}


def aided_checks(p: Parameters):
    """What the page needs to refuse the aided pattern the file's section cannot fly at
    another speed (:func:`params.aided_layout`), or None without an aided section."""
    a = getattr(p, "aided", None)
    if a is None:
        return None
    return {"flown": a.flown, "loss": a.loss, "bank": a.bank, "turn_angle": a.turn_angle,
            "turn_interval": a.turn_interval, "duration": a.duration}


def allocation_live(p: Parameters) -> dict:
    """The allocation's inputs in the page: the method (``budget.METHODS``, the file's
    first) and a weight per row of ``params.ALLOCATION_KEYS`` with its label and the
    file's range (0, 1e6] (the file's weights; 1 each when it has none)."""
    from ..specification.params import ALLOCATION_KEYS
    weights = dict(p.allocation_weights) or {k: 1.0 for k in ALLOCATION_KEYS}

    def label(k):
        return "random rows" if k == "random" else " ".join(spec.LABEL[k])
    return {"method": p.allocation_method, "methods": list(budget.METHODS),
            "weights": [{"key": k, "label": f"weight: {label(k)}", "value": float(weights[k])}
                        for k in ALLOCATION_KEYS],
            "weight_range": [0.0, 1e6]}


def initial_live(p: Parameters) -> dict:
    """The errors left at the loss as rows of the page's envelope table: label, display
    unit and SI factor, and at the parameter file's envelope the single-error bound of
    both readings per metre of δr (linear: without the margin), its governing flight,
    and the allocation's limit per metre (``budget.bounds``)."""
    from ..specification import envelope
    from ..specification import initial_errors as IE
    allocated = budget.bounds(p)
    ib = IE.envelope_bounds(p)
    out = {}
    for k in spec.INITIAL_KEYS:
        factor, shown_unit = spec.in_unit(k, 1.0)
        out[k] = {"sensor": spec.LABEL[k][0], "error": spec.LABEL[k][1], "unit": shown_unit,
                  "factor": float(factor), "recommended": float(f"{allocated[k] / p.delta_r:.12g}"),
                  "search": {h: {"linear": float(f"{ib[(k, h)].linear_bound / p.delta_r:.12g}"),
                                 "governing": ib[(k, h)].governing.describe()}
                             for h in envelope.HORIZONS}}
    return out


def live_envelope(p: Parameters) -> dict:
    """What the calculator needs for the single-error bounds and the allocated limits.

    The envelope search depends on the flights and the Earth, not on δr: a
    single-error bound is (1 − m)·δr divided by the worst per-unit peak, and an
    allocated one a fraction of that (the joint budget's fractions do not
    depend on δr either: ``budget.bounds``), both exactly proportional to δr.
    So the page carries, for the parameter file's envelope, each row's bounds
    per metre of δr (SI; None for a row the envelope does not limit), the
    linear bound of both readings (scaled by 1 − m for the margin typed in)
    and the governing flights, and multiplies them by the δr typed in. For
    any other envelope the page searches it itself (``envelope_search.js``,
    from :func:`search_parameters`); the allocated limits are the Python
    allocation's, carried for the file's envelope, reading, margin and method,
    and elsewhere the page's own (``allocation.js``, which reads the errors at
    the loss, :func:`initial_live`, the file's ρ(t), ``random_live``, and the
    allocation's inputs, :func:`allocation_live`).
    The envelope inputs' units and ranges (:func:`envelope_inputs`) and what
    the aided pattern needs to be flyable at another speed
    (:func:`aided_checks`) are carried too. (The per-metre values carry 12
    significant digits.)
    """
    from ..specification import envelope
    allocated = budget.bounds(p)
    eb = envelope.envelope_bounds(p)

    def per_metre(value):
        # 12 digits: the page's numbers do not hang on the last bits of a float
        return float(f"{value / p.delta_r:.12g}") if math.isfinite(value) else None

    def searched(rb):
        return {"linear": per_metre(rb.linear_bound),
                "governing": rb.governing.describe() if rb.governing is not None else None}
    return {
        "horizon": p.horizon,
        "margin": p.margin,
        "rows": {k: {"published": per_metre(spec.bound(k, p)),
                     "recommended": per_metre(allocated[k]),
                     "search": {h: searched(eb[(k, h)]) for h in envelope.HORIZONS}}
                 for k in spec.ROW_KEYS},
        "flight": {f: getattr(p, f) for f in CALCULATOR_INPUTS if f != "delta_r"},
        "search": search_parameters(p),
        "inputs": envelope_inputs(p),
        "aided": aided_checks(p),
        "random": random_live(p),
        "initial": initial_live(p),
        "allocation": allocation_live(p),
    }


class Calculator:
    """The calculator block: HTML for the web book, a Markdown table elsewhere.

    myst-nb renders ``text/html`` in the HTML build and ``text/markdown`` (the
    static specification table at ``p``) in the LaTeX/PDF build.
    """

    def __init__(self, p: Parameters, static_prefix: str = STATIC_PREFIX):
        self.p = p
        self.prefix = static_prefix
        self.frame = table_frame(spec.single_table(p))

    def html(self) -> str:
        defaults = json.dumps(_si_defaults(self.p), sort_keys=True)
        envelope = json.dumps(live_envelope(self.p), sort_keys=True, allow_nan=False)
        check = json.dumps(check_live(self.p), sort_keys=True, allow_nan=False)
        fallback = self.frame.to_html(index=False, border=0)
        return (
            f'<link rel="stylesheet" href="{self.prefix}engine/calculator.css">\n'
            f'<div class="spec-calculator" data-defaults="{html.escape(defaults)}" '
            f'data-envelope="{html.escape(envelope)}" data-check="{html.escape(check)}" '
            f'data-horizon="{html.escape(self.p.horizon)}">\n'
            '<p class="calc-static-note">The specification at the parameter file\'s values '
            '(the live calculator needs JavaScript):</p>\n'
            f"{fallback}\n</div>\n"
            f'<script src="{self.prefix}engine/generated/bounds.js"></script>\n'
            f'<script src="{self.prefix}engine/generated/settings.js"></script>\n'
            f'<script src="{self.prefix}engine/generated/linear_model.js"></script>\n'
            f'<script src="{self.prefix}engine/envelope_search.js"></script>\n'
            f'<script src="{self.prefix}decimal/decimal.js"></script>\n'
            f'<script src="{self.prefix}engine/generated/random_variance.js"></script>\n'
            f'<script src="{self.prefix}engine/random_rows.js"></script>\n'
            f'<script src="{self.prefix}engine/joint_model.js"></script>\n'
            f'<script src="{self.prefix}engine/aided_filter.js"></script>\n'
            f'<script src="{self.prefix}engine/verdict.js"></script>\n'
            f'<script src="{self.prefix}engine/allocation.js"></script>\n'
            f'<script src="{self.prefix}highs/highs_module.js"></script>\n'
            f'<script src="{self.prefix}engine/linear_programme.js"></script>\n'
            f'<script src="{self.prefix}engine/page.js"></script>\n'
            f'<script src="{self.prefix}engine/calculator.js"></script>\n')

    def _repr_mimebundle_(self, include=None, exclude=None):
        return {"text/html": self.html(),
                "text/markdown": self.frame.to_markdown(index=False),
                "text/plain": "The specification calculator (in the HTML book)."}


def calculator(p: Parameters, static_prefix: str = STATIC_PREFIX) -> Calculator:
    """The calculator block for a page (display it as a cell's last value)."""
    return Calculator(p, static_prefix)
