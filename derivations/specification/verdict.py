"""Does my IMU meet it? The unit's verdict in the budget's own joint model.

The specification's system requirement (:mod:`derivations.specification.budget`)
is one inequality: on every flight of the envelope, at every time of the
reading's window, the deterministic errors with their jointly worst signs plus
k·σ of the random errors at the reading's probability stay within (1 − m)·δr.
This module flies a product's figures (or typed ones) through exactly that
inequality, with nothing of its own:

* the deterministic part: the figures vᵢ (SI, every axis at ±vᵢ) scale the
  budget's normalised terms, cₐ(f, t) = Êₐ(f, t)·Pᵢ·vᵢ = Eₐ(f, t)·vᵢ [m]
  (:func:`budget.terms`, the reading's window), and the worst joint signs give
  D(f, t) = max over u of Σₐ |cₐ·u| (:func:`budget.support`, exact), over every
  flight of :func:`envelope.flights` at once (:class:`budget.Batch`);
* the random part: k·σ(t), σ(t) = √(Σⱼ (vⱼ·σ_j,unit(t))²) (random_rows'
  derived variances, the reading's k), held at t_out beyond the outage as the
  budget holds it; |d + n| ≤ |d| + |n| adds it to the radius;
* the peak ratio max (D + kσ)/δr, the governing flight and time, the earliest
  time δr is reached on any flight, and each contributor's share at the peak
  (a deterministic row: Σ over its axes of |cₐ·u*| at the worst direction u*;
  the random rows: kσ split by their variance fractions).

The verdict (:func:`judge`). A unit **meets** when its peak ratio is at most
1 − m, the rule the specification's own limits are held to; it **fails**
above. Every part of the sum grows with every figure (the support function and
the RSS are monotone), so:

* nothing missing: meets or fails;
* figures missing (not published, or published as a quantity the requirement
  does not limit): with them at zero the unit already fails → *fails*; else
  the verdict is *cannot say* (``meets`` None), and it is given twice, with the
  missing figures at zero and at their allocated (shall-) values, neither called
  the prediction. "Meets on condition" when both meet: the unit meets if its
  unpublished figures meet their requirements.

Like with like (:func:`classify`). A turn-on-to-turn-on repeatability or an
initial tolerance of a bias is estimated by the aided filter before the loss of
GNSS: it is not the bias left during the outage the drift and bias rows limit,
and counts as missing (*not comparable*). A figure of another statistic than
the requirement's (a 1σ or typical figure against a maximum; a typical figure
against a one-sigma process) is used as published, and said so.

Beyond the small-error model (:data:`limits.MAX_SMALL_ANGLE`,
:data:`limits.MAX_SMALL_RATIO`): a figure that alone leaves the linear model
(a drift turning the attitude by more than the small angle within the outage,
a misalignment, a tilt or a scale factor beyond it) has no linear prediction;
the peak is then evaluated with those figures at the model's edge, and shown as
"beyond the linear model (> N km)": the linear model's largest answer, not a
distance.

Nothing here prints; every number is finite.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from functools import lru_cache

import numpy as np

from ..common.cache import disk_cache
from . import budget as BU
from . import envelope as E
from . import limits
from . import random_rows as RR
from . import spec
from .params import Parameters

#: peaks within this fraction of the largest are ties: the first of them governs
JOINT_TIE = 1e-9
DET_KEYS = spec.ROW_KEYS
RAND_KEYS = RR.ROW_KEYS
#: the random rows that limit a Gauss–Markov σ (a datasheet gives their Allan minimum B)
GM_ROWS = ("gyro.bias_instability", "accel.bias_instability")
ALL_KEYS = DET_KEYS + RAND_KEYS
#: the errors the aided solution leaves at the loss: rows of the joint model whose
#: value is not a datasheet figure but the covariance analysis' achieved state
INITIAL_KEYS = spec.INITIAL_KEYS
MEETS, FAILS, CANNOT_SAY = "meets", "fails", "cannot say"
#: a figure against its allocated limit
MET, NOT_MET, NOT_PUBLISHED, NOT_COMPARABLE = "met", "not met", "not published", "not comparable"
#: what each kind of requirement limits (the statistic of its shall-value)
REQUIRED_STATISTIC = {"deterministic": "maximum", "random": "1 sigma"}
#: bias figures an aided filter estimates before the loss: not the in-run bias the row limits
TURN_ON_KINDS = ("bias repeatability, turn-on to turn-on", "initial tolerance")
BIAS_ROWS = ("gyro.drift", "accel.bias")


# --------------------------------------------------------------------------
# like with like
# --------------------------------------------------------------------------

@dataclass(frozen=True)
class Judged:
    """One figure as the verdict reads it."""

    key: str
    value: float | None          # SI, as published (None: not published)
    kind: str                    # the datasheet's kind ("" for a typed figure)
    statistic: str               # the datasheet's statistic ("" for a typed figure)
    used: bool                   # enters the verdict as the row's figure
    why: str                     # plain words: why not comparable, or the statistic caveat
    model_value: float | None = None  # the value the verdict uses when it is not the
                                      # figure (a turn-on bias: its residual at the loss)
    model_note: str = ""             # how model_value follows from the figure (plain words)

    @property
    def used_value(self) -> float | None:
        return (self.model_value if self.model_value is not None else self.value) if self.used else None


def classify(key: str, value: float | None, kind: str = "", statistic: str = "") -> Judged:
    """Whether a figure is the quantity its row limits, and in which statistic."""
    if value is None:
        return Judged(key, None, "", "", False, "not published")
    if key in BIAS_ROWS and kind in TURN_ON_KINDS:
        what = "a turn-on-to-turn-on repeatability" if "repeat" in kind else "an initial tolerance"
        return Judged(key, value, kind, statistic, False,
                      f"{what}: the aided filter estimates it before the loss; the requirement "
                      "limits the bias left during the outage")
    want = REQUIRED_STATISTIC["random" if key in RAND_KEYS else "deterministic"]
    why = ""
    if statistic and statistic not in ("maximum", "limit") and want == "maximum":
        why = {"1 sigma": "a 1σ figure compared with a maximum limit (a unit at 2σ has twice it)",
               "typical": "a typical figure compared with a maximum limit",
               "not stated": "a figure whose statistic the datasheet does not state, compared "
                             "with a maximum limit"}[statistic]
    elif statistic in ("typical", "not stated") and want == "1 sigma":
        why = ("a typical figure compared with a one-sigma limit" if statistic == "typical" else
               "a figure whose statistic the datasheet does not state, compared with a "
               "one-sigma limit")
    from . import filter_figures as FF
    if key in GM_ROWS and kind in FF.IN_RUN:
        # like with like (issue 36): the datasheet's Allan minimum B is not the row's
        # Gauss–Markov σ; the outage sees σ = (c/p)·B, as the aided filter does
        factor = FF.gauss_markov_factors()["sigma_per_B"]
        note = (f"an Allan-minimum bias instability B: the row limits a Gauss–Markov σ, "
                f"σ = {factor:.3f}·B = {show(key, factor * value)}")
        return Judged(key, value, kind, statistic, True, f"{why}; {note}" if why else note,
                      model_value=factor * value, model_note=note)
    return Judged(key, value, kind, statistic, True, why)


# --------------------------------------------------------------------------
# the state the aided solution achieves at the loss
# --------------------------------------------------------------------------

@dataclass(frozen=True)
class Achieved:
    """What the aided filter leaves at the loss for one unit's figures (SI): the
    covariance analysis of :mod:`derivations.specification.aided` over the parameter
    file's ``aided`` phase, the figures entered as :mod:`filter_figures` states them.
    Each value is k·σ of the residual (k of the probability reading, as the random
    rows are read): the heading, the larger horizontal velocity axis, the largest
    axis of each turn-on bias's estimate."""

    values: dict                 # initial.heading, initial.velocity, gyro.drift, accel.bias [SI]
    sigma: dict                  # the residuals' σ, the same keys [SI]
    k: float
    loss: float                  # [s] from the start of aiding
    typed: tuple = ()            # initial rows typed, not computed


#: the product figures of a typed unit as the filter reads them (kind, statistic)
#: (a typed bias instability is the row's own figure, the Gauss–Markov σ, as its label says)
TYPED_KINDS = {"gyro.arw": ("random walk", "1 sigma"), "accel.vrw": ("random walk", "1 sigma"),
               "gyro.bias_instability": ("Gauss–Markov bias, 1 sigma", "1 sigma"),
               "accel.bias_instability": ("Gauss–Markov bias, 1 sigma", "1 sigma")}


def achieved(figures: dict, p: Parameters, name: str = "IMU") -> Achieved | None:
    """The :class:`Achieved` state of ``figures`` ({row: products.Figure} of a product,
    or {row: SI} typed: then only the random figures enter the filter, a typed bias
    being the in-run bias the row limits); None when the file declares no aided phase."""
    if p.aided is None:
        return None
    from . import aided as AD
    from . import filter_figures as FF
    if all(not hasattr(f, "kind") for f in figures.values()):
        figures = {k: (v,) + TYPED_KINDS[k] for k, v in figures.items() if k in TYPED_KINDS and v}
    imu, _ = FF.convert(figures, p, name)
    # the filter does not read the requirement's δr, margin, reading or allocation:
    # one analysis per unit whatever they are (cached on disk)
    import dataclasses
    unread = ("horizon", "margin", "random_reading", "allocation_method", "allocation_weights")
    q = replace(p, delta_r=1.0, **{f.name: f.default for f in dataclasses.fields(p)
                                   if f.name in unread and f.default is not dataclasses.MISSING})
    an = AD.analyse(imu, q)
    res = an.residuals()
    sig = {"initial.heading": res["heading"],
           "initial.velocity": max(res["velocity N1"], res["velocity E1"]),
           "gyro.drift": max(res[f"gyro bias {a}"] for a in "XYZ"),
           "accel.bias": max(res[f"accel bias {a}"] for a in "XYZ")}
    k = RR.k_factor(p.random_reading)
    return Achieved({key: k * v for key, v in sig.items()}, sig, k, float(an.loss))


def _estimated(judged: Judged, ach: Achieved | None) -> Judged:
    """A turn-on bias figure (filter_figures.TURN_ON) read as the filter sees it: its
    residual at the loss, k·σ, is the bias the outage sees."""
    from . import filter_figures as FF
    if ach is None or judged.key not in BIAS_ROWS or judged.kind not in FF.TURN_ON \
            or judged.value is None:
        return judged
    v = ach.values[judged.key]
    return replace(judged, used=True, model_value=v,
                   model_note=f"its residual at the loss, k·σ = {show(judged.key, v)}",
                   why=(f"a turn-on bias ({judged.kind}): the aided filter estimates it before the "
                        f"loss; the verdict uses its residual at the loss, k·σ = {show(judged.key, v)}"))


# --------------------------------------------------------------------------
# the small-error model
# --------------------------------------------------------------------------

def model_edge(key: str, p: Parameters) -> float:
    """The largest figure of row ``key`` (SI) the linear model holds for (inf: no limit)."""
    a, r = limits.MAX_SMALL_ANGLE, limits.MAX_SMALL_RATIO
    return {"gyro.drift": a / p.outage, "gyro.misalignment": a, "accel.misalignment": a,
            "accel.bias": a * p.gravity, "gyro.scale_factor": r, "accel.scale_factor": r,
            "gyro.arw": a / math.sqrt(p.outage), "gyro.bias_instability": a / p.outage,
            "accel.bias_instability": a * p.gravity}.get(key, math.inf)


# --------------------------------------------------------------------------
# the joint model over the envelope
# --------------------------------------------------------------------------

@dataclass(frozen=True)
class Joint:
    """The unit's joint worst case over the envelope for one set of figures (SI)."""

    figures: tuple               # (key, SI) of every row, ALL_KEYS order (0: absent)
    peak: float                  # max over flights and times of D + kσ [m]
    deterministic: float         # D at the peak [m]
    random: float                # kσ at the peak [m]
    flight: object               # envelope.Flight of the peak (None: no error at all)
    time: float                  # [s] of the peak
    shares: tuple                # (key, share of the peak) for every row
    first_reach: float | None    # earliest time [s] D + kσ ≥ δr on any flight
    first_flight: object         # the flight where δr is reached first
    series: tuple                # governing flight: (t, D, kσ, {key: contribution}) as tuples
    flights: int                 # flights searched

    def share(self, key: str) -> float:
        return dict(self.shares)[key]

    @property
    def dominant(self) -> str | None:
        s = dict(self.shares)
        return max(s, key=s.get) if self.peak > 0 else None


def _norm(p: Parameters) -> Parameters:
    return replace(p, source="")


@lru_cache(maxsize=8)
def _batch(p: Parameters, h: str, dt: float):
    return BU.Batch(list(BU.envelope_terms(p, h, dt)))


def _random_radius(p: Parameters, rand: dict, times: np.ndarray) -> np.ndarray:
    """k·σ(t) [m] of the random figures ``rand`` (SI), held at t_out beyond it."""
    if not any(rand.values()):
        return np.zeros(len(times))
    coarse = np.unique(np.append(np.arange(0.0, p.outage, BU.RHO_STEP), p.outage))
    var = sum((v * RR.unit_sigma(k, p, coarse)) ** 2 for k, v in rand.items() if v)
    radius = RR.k_factor(p.random_reading) * np.sqrt(var)
    return np.interp(np.minimum(times, p.outage), coarse, radius)


def joint(p: Parameters, figures: dict, horizon: str | None = None, dt: float = E.DT) -> Joint:
    """The joint worst case of ``figures`` ({key: SI or None/0}) over the envelope
    (cached in the process and on disk per parameter set and figures). The errors
    left at the loss (``initial.heading`` [rad], ``initial.velocity`` [m/s]) are
    figures too: zero when not given (a perfect state at the loss)."""
    h = horizon or p.horizon
    figs = tuple((k, float(figures.get(k) or 0.0)) for k in ALL_KEYS + INITIAL_KEYS)
    return _joint_disk(_norm(p), figs, h, float(dt))


@disk_cache
def _joint_disk(p: Parameters, figs: tuple, h: str, dt: float) -> Joint:
    return _joint(p, figs, h, dt)


def _joint(p: Parameters, figs: tuple, h: str, dt: float) -> Joint:
    v = dict(figs)
    batch = _batch(p, h, dt)
    P = BU._peaks_per_unit(p, h)
    scale = np.array([P[i] * v[k] for i, k in enumerate(BU.KEYS)])       # metres per normalised unit
    rand = {k: v[k] for k in RAND_KEYS}
    times = np.concatenate([tm.time for tm in batch.items])
    g, u = batch.load(scale, 0.0)                                        # D(f, t) [m], worst u
    n = _random_radius(p, rand, times)
    total = g + n
    # the governing column: the first (in flight order) within JOINT_TIE of the
    # largest (mirror flights tie but for rounding; the page's model picks the same)
    top = float(total.max())
    col = int(np.argmax(total >= top * (1.0 - JOINT_TIE)))
    fi = int(np.searchsorted(batch.starts, col, side="right") - 1)
    tm = batch.items[fi]
    # the earliest time δr is reached on any flight
    hit = np.nonzero(total >= p.delta_r)[0]
    first, first_f = None, None
    if hit.size:
        t_hit = times[hit]
        j = int(hit[int(np.argmin(t_hit))])
        first = float(times[j])
        first_f = batch.items[int(np.searchsorted(batch.starts, j, side="right") - 1)].flight
    # the governing flight's series and the contributions along it (at its worst u(t))
    s, m = int(batch.starts[fi]), int(batch.sizes[fi])
    Ec = tm.E * scale[tm.rows][:, None, None]                           # (27, T, 2) [m]
    uu = u[s:s + m]
    proj = np.abs(np.einsum("atc,tc->at", Ec, uu))
    contrib = {k: proj[tm.rows == i].sum(axis=0) for i, k in enumerate(BU.KEYS)}
    sig = {k: (v[k] * RR.unit_sigma(k, p, np.minimum(tm.time, p.outage))) if v[k] else
           np.zeros(m) for k in RAND_KEYS}
    var = sum(x ** 2 for x in sig.values())
    nr = n[s:s + m]
    with np.errstate(invalid="ignore", divide="ignore"):
        for k in RAND_KEYS:
            contrib[k] = np.where(var > 0, nr * sig[k] ** 2 / np.where(var > 0, var, 1.0), 0.0)
    jj = col - s
    peak = top
    keys = ALL_KEYS + INITIAL_KEYS
    shares = tuple((k, float(contrib[k][jj] / peak) if peak > 0 else 0.0) for k in keys)
    series = (tuple(float(x) for x in tm.time), tuple(float(x) for x in g[s:s + m]),
              tuple(float(x) for x in nr),
              {k: tuple(float(x) for x in contrib[k]) for k in keys})
    return Joint(figs, peak, float(g[col]), float(n[col]), tm.flight if peak > 0 else None,
                 float(times[col]), shares, first, first_f, series, len(batch.items))


# --------------------------------------------------------------------------
# the verdict
# --------------------------------------------------------------------------

@dataclass(frozen=True)
class Scenario:
    """One evaluation of the joint model: which figures, and what they give."""

    name: str                    # "published" | "missing at zero" | "missing at the allocated values"
    figures: dict                # key -> SI (the figures flown; the clipped ones at the model edge)
    joint: Joint
    beyond: tuple                # rows whose figure is beyond the linear model (clipped)
    p: Parameters = field(repr=False, default=None)

    @property
    def ratio(self) -> float:
        return self.joint.peak / self.p.delta_r

    @property
    def meets(self) -> bool:
        return self.ratio <= 1.0 - self.p.margin + 1e-9

    @property
    def exact(self) -> bool:
        """The linear model holds for every figure (no figure at its edge)."""
        return not self.beyond


@dataclass(frozen=True)
class Verdict:
    name: str
    judged: dict                 # key -> Judged
    allocated: dict              # key -> SI shall-value
    status: dict                 # key -> met | not met | not published | not comparable
    missing: tuple               # rows the verdict needs and the datasheet does not give
    scenarios: tuple             # Scenario (one: nothing missing; else zero and allocated)
    meets: bool | None           # None: cannot say
    p: Parameters = field(repr=False, default=None)
    achieved: Achieved | None = None  # the state at the loss (None: no aided phase declared)

    @property
    def word(self) -> str:
        return MEETS if self.meets is True else FAILS if self.meets is False else CANNOT_SAY

    @property
    def main(self) -> Scenario:
        """The scenario the verdict reads first (published, or missing at zero)."""
        return self.scenarios[0]

    @property
    def conditional(self) -> bool:
        """Cannot say, and meets with the missing figures at their allocated values."""
        return self.meets is None and all(s.meets and s.exact for s in self.scenarios)

    @property
    def caveats(self) -> list:
        return [(k, j.why) for k, j in self.judged.items() if j.used and j.why]

    @property
    def not_comparable(self) -> list:
        return [(k, j.why) for k, j in self.judged.items() if j.value is not None and not j.used]


def _clip(p, figures: dict) -> tuple[dict, tuple]:
    out, beyond = {}, []
    for k, v in figures.items():
        edge = model_edge(k, p)
        if v is not None and v > edge:
            out[k] = edge
            beyond.append(k)
        else:
            out[k] = v
    return out, tuple(beyond)


def judge(judged: dict, p: Parameters, name: str = "figures", allocated: dict | None = None,
          horizon: str | None = None, ach: Achieved | None = None) -> Verdict:
    """The verdict of the figures ``judged`` ({key: :class:`Judged`}, every row), the
    outage started from the achieved state ``ach`` (the errors at the loss at
    their k·σ; a turn-on bias at its residual), or from a perfect one (None)."""
    h = horizon or p.horizon
    if allocated is None:
        allocated = BU.bounds(p, None, h)
    judged = {k: _estimated(judged.get(k) or classify(k, None), ach) for k in ALL_KEYS}
    used = {k: j.used_value for k, j in judged.items()}
    missing = tuple(k for k in ALL_KEYS if used[k] is None and _needed(k, allocated))
    status = {}
    for k, j in judged.items():
        if j.value is None:
            status[k] = NOT_PUBLISHED
        elif not j.used:
            status[k] = NOT_COMPARABLE
        else:
            status[k] = MET if j.used_value <= allocated[k] else NOT_MET
    start = {k: (ach.values[k] if ach else 0.0) for k in INITIAL_KEYS}
    for k in INITIAL_KEYS:
        status[k] = (MET if start[k] <= allocated[k] else NOT_MET) if ach else NOT_PUBLISHED

    def scenario(label, figs):
        clipped, beyond = _clip(p, figs)
        return Scenario(label, {**clipped, **start}, joint(p, {**clipped, **start}, h), beyond, p)

    if not missing:
        s = scenario("published", used)
        meets = s.meets if s.exact or not s.meets else None
        return Verdict(name, judged, allocated, status, (), (s,), meets, p, ach)
    zero = scenario("missing at zero", used)
    if not zero.meets:
        return Verdict(name, judged, allocated, status, missing, (zero,), False, p, ach)
    at = scenario("missing at the allocated values",
                  {k: (allocated[k] if k in missing else v) for k, v in used.items()})
    return Verdict(name, judged, allocated, status, missing, (zero, at), None, p, ach)


def _needed(key: str, allocated: dict) -> bool:
    """A row the envelope limits (an unlimited row needs no figure)."""
    return math.isfinite(allocated[key])


def for_product(product, p: Parameters, overrides: dict | None = None,
                horizon: str | None = None) -> Verdict:
    """The verdict of a :class:`derivations.specification.products.Product`,
    figures optionally overridden by typed ones ({key: SI})."""
    judged = {}
    overrides = dict(overrides or {})
    typed_start = {k: overrides.pop(k) for k in INITIAL_KEYS if overrides.get(k) is not None}
    for k in ALL_KEYS:
        f = product.figures.get(k)
        judged[k] = classify(k, f.value, f.kind, f.statistic) if f else classify(k, None)
    for k, v in overrides.items():
        judged[k] = classify(k, v)
    figs = {k: f for k, f in product.figures.items() if k not in overrides}
    figs.update({k: (v,) + TYPED_KINDS[k] for k, v in overrides.items() if k in TYPED_KINDS and v})
    ach = _with_typed(achieved(figs, p, product.name), typed_start)
    return judge(judged, p, product.name, horizon=horizon, ach=ach)


def _with_typed(ach: Achieved | None, typed: dict) -> Achieved | None:
    """The achieved state with the errors at the loss the user typed ({key: SI})."""
    if not typed:
        return ach
    values = dict(ach.values) if ach else {}
    values.update(typed)
    sigma = dict(ach.sigma) if ach else {}
    return Achieved(values, sigma, ach.k if ach else 0.0, ach.loss if ach else 0.0, tuple(typed))


def for_figures(figures: dict, p: Parameters, name: str = "typed figures",
                horizon: str | None = None) -> Verdict:
    """The verdict of typed figures ({key: SI}); rows not typed are not published. The
    errors at the loss are the covariance analysis' for the typed random figures,
    unless typed too (``initial.heading`` [rad], ``initial.velocity`` [m/s])."""
    typed = {k: figures[k] for k in INITIAL_KEYS if figures.get(k) is not None}
    ach = _with_typed(achieved({k: v for k, v in figures.items() if k in ALL_KEYS}, p, name), typed)
    return judge({k: classify(k, figures.get(k)) for k in ALL_KEYS}, p, name, horizon=horizon, ach=ach)


# --------------------------------------------------------------------------
# the numbers a reader sees
# --------------------------------------------------------------------------

def number(v: float) -> str:
    """Three significant digits, never in e-notation (72,000; 0.0314)."""
    if v == 0:
        return "0"
    e = int(math.floor(math.log10(abs(v))))
    if e >= 7:                      # a typed figure far beyond any unit: 1.00 × 10^12
        return f"{v / 10 ** e:.2f} × 10^{e}"
    digits = max(0, 2 - e)
    text = f"{round(v, digits):,.{digits}f}"
    return text.rstrip("0").rstrip(".") if "." in text else text


def length(metres: float) -> str:
    """A distance: metres below 1 km, else km, three significant digits."""
    return f"{number(metres)} m" if metres < 1e3 else f"{number(metres / 1e3)} km"


def peak_text(s: Scenario) -> str:
    """The peak of a scenario for a reader: a distance, or beyond the linear model."""
    if s.exact:
        return length(s.joint.peak)
    return f"beyond the linear model (> {length(s.joint.peak)})"


def ratio_text(s: Scenario) -> str:
    return f"{s.ratio:.2f} δr" if s.exact else f"more than {number(s.ratio)} δr"


def both_text(s: Scenario) -> str:
    """"168 m (0.05 δr)", or "beyond the linear model (> 42.9 km, more than 11.6 δr)"."""
    if s.exact:
        return f"{length(s.joint.peak)} ({ratio_text(s)})"
    return f"beyond the linear model (> {length(s.joint.peak)}, {ratio_text(s)})"


def label(key: str) -> str:
    if key in RAND_KEYS:
        return f"{RR.ROWS[key][0]} {RR.ROWS[key][4]}"
    return " ".join(spec.LABEL[key])


def show(key: str, value: float | None) -> str:
    """A value in the row's display unit, or 'not published'."""
    if value is None:
        return NOT_PUBLISHED
    if key in RAND_KEYS:
        return f"{number(RR.to_datasheet(key, value))} {RR.UNIT_LABEL[RR.ROWS[key][3]]}"
    x, unit = spec.in_unit(key, value)
    return f"{number(x)} {unit}"


def reading_text(p: Parameters) -> str:
    what = ("every error within the outage" if p.horizon == "outage"
            else "the paper's: manoeuvre rows up to their Schuler peak")
    return f"{p.horizon} ({what}); random errors as {p.random_reading}"


def threshold(p: Parameters) -> str:
    """The linear model's pass threshold with its margin, in one wording (the
    verdicts, the compliance matrix, the requirement objects)."""
    return (f"(1 − m)·δr = {length((1 - p.margin) * p.delta_r)} (δr = {length(p.delta_r)} less "
            f"the model margin m = {100 * p.margin:.0f} %)")


def sentence(v: Verdict) -> str:
    """The verdict in one sentence."""
    p = v.p
    s = v.main
    limit = threshold(p)
    if not v.missing:
        if v.meets is None:
            return (f"{v.name}: cannot say. Its figures leave the linear model "
                    f"({', '.join(label(k) for k in s.beyond)}), and at the model's edge the unit "
                    f"stays within {limit}.")
        return (f"{v.name} {'meets' if v.meets else 'fails'} the unit requirement: "
                f"{both_text(s)} at worst, against {limit}.")
    names = ", ".join(label(k) + (" (published only as a figure of another kind)"
                                  if v.judged[k].value is not None else "") for k in v.missing)
    if v.meets is False:
        return (f"{v.name} fails the unit requirement even with the figures it does not give "
                f"({names}) at zero: {both_text(s)} against {limit}.")
    at = v.scenarios[1]
    if not s.exact:
        return (f"{v.name}: cannot say. The datasheet does not give {names}, and its figures "
                f"leave the linear model; at the model's edge, with them at zero, "
                f"{both_text(s)}, against {limit}.")
    if v.conditional:
        return (f"{v.name}: cannot say. It meets on the condition that the figures it does not "
                f"give ({names}) meet their requirements: with them at zero {both_text(s)}, "
                f"at their allocated values {both_text(at)}, against {limit}.")
    return (f"{v.name}: cannot say. The datasheet does not give {names}: with them at zero "
            f"{both_text(s)}, meets; at their allocated values {both_text(at)}, "
            f"fails, against {limit}.")


def scenario_rows(v: Verdict) -> list:
    """Per scenario: peak, ratio, governing flight and time, first time δr is reached,
    dominant contributor (display strings)."""
    rows = []
    for s in v.scenarios:
        j = s.joint
        rows.append({
            "figures": s.name,
            "peak |δp|": peak_text(s),
            "peak / δr": ratio_text(s),
            "governing flight": j.flight.describe() if j.flight is not None else "none",
            "at": f"{j.time / 60:.1f} min",
            "δr first reached": ("never" if j.first_reach is None
                                 else f"after {j.first_reach / 60:.1f} min"),
            "dominant": (f"{label(j.dominant)} ({100 * j.share(j.dominant):.0f} %)"
                         if j.dominant else "none"),
            "meets": "yes" if s.meets else "no"})
    return rows


def figure_rows(v: Verdict) -> list:
    """Per row: the figure, the allocated limit, the status and the reason (display)."""
    rows = []
    for k in ALL_KEYS:
        j = v.judged[k]
        if j.value is None:
            note = "the verdict needs it" if k in v.missing else "–"
        else:
            note = j.why or "–"
        if k in v.main.beyond:
            note = f"beyond the linear model; {note}" if note != "–" else "beyond the linear model"
        rows.append({"requirement": label(k), "figure": show(k, j.value),
                     "shall not exceed": show(k, v.allocated[k]) if math.isfinite(v.allocated[k])
                     else "not limited",
                     "status": v.status[k], "note": note})
    for k in INITIAL_KEYS:
        a = v.achieved
        rows.append({"requirement": label(k),
                     "figure": show(k, a.values[k]) if a else NOT_PUBLISHED,
                     "shall not exceed": show(k, v.allocated[k]),
                     "status": v.status[k],
                     "note": ("typed" if a and k in a.typed else
                              f"the aided solution at the loss: k·σ, σ = {show(k, a.sigma[k])}" if a
                              else "no aided phase declared: a perfect state at the loss")})
    return rows


def _scenario_json(s: Scenario) -> dict:
    j = s.joint
    return {"figures": s.name, "linear_model_holds": s.exact,
            "peak_m": j.peak if s.exact else None,
            "peak_at_least_m": None if s.exact else j.peak,
            "peak_ratio": s.ratio if s.exact else None,
            "deterministic_m": j.deterministic, "random_m": j.random,
            "governing_flight": j.flight.describe() if j.flight is not None else None,
            "governing_time_s": j.time,
            "time_to_delta_r_s": j.first_reach,
            "first_reach_flight": j.first_flight.describe() if j.first_flight is not None else None,
            "shares": dict(j.shares), "dominant": j.dominant,
            "beyond_linear_model": list(s.beyond), "meets": s.meets, "flights": j.flights}


def as_json(v: Verdict) -> dict:
    """The ``verdict`` section of ``predict --format json`` and the scenarios (SI)."""
    p, s = v.p, v.main
    return {
        "verdict": {"meets": v.meets, "word": v.word,
                    "reading": {"horizon": p.horizon, "probability_reading": p.random_reading,
                                "k": RR.k_factor(p.random_reading), "margin": p.margin},
                    "peak_ratio": s.ratio if s.exact else None,
                    "peak_ratio_at_least": None if s.exact else s.ratio,
                    "missing": list(v.missing), "dominant": s.joint.dominant,
                    "conditional": v.conditional, "sentence": sentence(v),
                    "rule": "max over the envelope's flights and the reading's window of "
                            "(worst-sign deterministic + k * sigma) <= (1 - margin) * delta_r"},
        "scenarios": [_scenario_json(x) for x in v.scenarios],
        "figures": {k: {"si_unit": (spec.SI_UNIT.get(k) or RR.ROWS[k][2]),
                        "value": v.judged[k].value, "display": show(k, v.judged[k].value),
                        "kind": v.judged[k].kind or None,
                        "statistic": v.judged[k].statistic or None,
                        "used": v.judged[k].used, "note": v.judged[k].why or None,
                        "allocated": v.allocated[k] if math.isfinite(v.allocated[k]) else None,
                        "status": v.status[k]} for k in ALL_KEYS},
        "achieved": ({k: {"si_unit": spec.SI_UNIT[k], "value": v.achieved.values[k],
                          "sigma": v.achieved.sigma.get(k), "k": v.achieved.k,
                          "typed": k in v.achieved.typed,
                          "allocated": v.allocated[k], "status": v.status[k]}
                      for k in INITIAL_KEYS + BIAS_ROWS if k in v.achieved.values}
                     if v.achieved else None)}


def plot(v: Verdict):
    """The horizontal position error |δp|(t) on the governing flight of each scenario:
    the total, the deterministic part, k·σ and each contributor, with the
    requirement δr and (1 − m)·δr dotted."""
    import matplotlib.pyplot as plt
    p = v.p
    n = len(v.scenarios)
    # one colour per contributor on every panel (no grey: the total is black)
    colours = dict(zip(ALL_KEYS + INITIAL_KEYS,
                       [c for i, c in enumerate(plt.get_cmap("tab10").colors) if i != 7]
                       + ["navy", "darkgoldenrod", "teal", "indigo"]))
    fig, axes = plt.subplots(1, n, figsize=(7.2 if n == 1 else 9.6, 3.6), squeeze=False)
    for ax, s in zip(axes.flat, v.scenarios):
        t, D, R, parts = s.joint.series
        t = np.asarray(t) / 60
        for k in ALL_KEYS + INITIAL_KEYS:
            c = np.asarray(parts[k])
            if c.size and c.max() > 0.01 * max(s.joint.peak, 1e-300):
                ax.plot(t, c / 1e3, lw=0.9, color=colours[k], label=label(k))
        ax.plot(t, (np.asarray(D) + np.asarray(R)) / 1e3, color="k", lw=1.8,
                label="all together (worst joint signs + k·σ)")
        ax.axhline(p.delta_r / 1e3, color="0.3", ls=":", lw=1.2, label="δr")
        ax.axhline((1 - p.margin) * p.delta_r / 1e3, color="0.6", ls="--", lw=0.9, label="(1 − m)·δr")
        title = s.name if n > 1 else "governing flight"
        if not s.exact:
            title += " (beyond the linear model: figures at its edge)"
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("time after the loss of GNSS [min]")
        ax.set_ylabel("horizontal error |δp| [km]")
    handles, labels = [], []
    for ax in axes.flat:
        for hd, lb in zip(*ax.get_legend_handles_labels()):
            if lb not in labels:
                handles.append(hd)
                labels.append(lb)
    fig.legend(handles, labels, loc="lower center", ncol=3, fontsize=7.5, frameon=False)
    fig.suptitle(v.name, fontsize=10)
    rows = math.ceil(len(labels) / 3)
    fig.tight_layout(rect=(0, 0.045 * rows + 0.03, 1, 1))
    return fig


# --------------------------------------------------------------------------
# the compliance matrix: every product against every requirement
# --------------------------------------------------------------------------

def every_product(p: Parameters, path=None) -> dict:
    """{product name: :class:`Verdict`} of every product of the products file."""
    from . import products
    return {pr.name: for_product(pr, p) for pr in products.load(path)}


def unit_word(v: Verdict) -> str:
    """The unit verdict for a table cell."""
    if v.meets is None and v.conditional:
        return "cannot say (meets on condition)"
    return v.word


def matrix(verdicts: dict) -> "pd.DataFrame":
    """Requirement × product: each figure met, not met, not published or not comparable
    against its allocated limit, and the unit verdict in the last row (``unit``)."""
    import pandas as pd
    keys = list(ALL_KEYS + INITIAL_KEYS)
    data = {name: {**{k: v.status[k] for k in keys}, "unit": unit_word(v)}
            for name, v in verdicts.items()}
    return pd.DataFrame(data).loc[keys + ["unit"]]
