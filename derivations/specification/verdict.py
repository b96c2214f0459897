"""Does my IMU meet it? The unit's verdict in the budget's own joint model.

:func:`for_product` (a product of the products file) and :func:`for_figures` (typed figures)
return a :class:`Verdict`: :func:`judge` flies the figures through the specification's one
inequality (:mod:`derivations.specification.budget`): on every flight of the envelope, at
every time of the reading's window, the deterministic errors at their jointly worst signs plus
k·σ of the random errors stay within (1 − m)·δr. :func:`joint` gives the peak, governing flight
and shares (:class:`Joint`), :func:`classify` reads a figure (:class:`Judged`), :func:`achieved`
the aided filter's state at the loss (:class:`Achieved`); :func:`sentence`, :func:`figure_rows`,
:func:`scenario_rows`, :func:`as_json`, :func:`plot`, :func:`matrix` show the verdicts.

Figures are SI; a deterministic figure is a maximum (every axis at ±v), a random one a 1σ read
at the k of ``random_reading``. Like with like: a figure is compared with the limit of its
kind: a turn-on bias is not the in-run bias the rows limit (*not comparable*, or its residual
at the loss when an aided phase is declared), an Allan minimum B enters as its Gauss–Markov σ,
and a figure of another statistic is used as published, with a caveat. A unit meets when its
peak ratio is at most 1 − m; with figures missing it fails if it fails with them at zero, else
the verdict is *cannot say*. Nothing here prints; every number is finite.

The method in detail: docs/modules/specification_verdict.md.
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
        """The value the verdict uses [SI]: ``model_value``, else the figure (None: not used)."""
        return (self.model_value if self.model_value is not None else self.value) if self.used else None


def classify(key: str, value: float | None, kind: str = "", statistic: str = "") -> Judged:
    """Whether a figure is the quantity its row limits, and in which statistic.

    Like with like: a turn-on-to-turn-on repeatability or an initial tolerance
    (:data:`TURN_ON_KINDS`) on a bias row is not the in-run bias the row limits: it is
    returned not used (*not comparable*). A figure of another statistic than the requirement's
    (:data:`REQUIRED_STATISTIC`: a maximum for a deterministic row, 1σ for a random one) is used
    as published, the caveat in ``why``. An Allan-minimum bias instability B
    (``filter_figures.IN_RUN``) on a bias-instability row is used as the Gauss–Markov σ = (c/p)·B
    the row limits (``model_value``, issue 36).

    Parameters
    ----------
    key : str
        The row, one of :data:`ALL_KEYS` (deterministic ``spec.ROW_KEYS`` or random
        ``random_rows.ROW_KEYS``).
    value : float or None
        The figure as published, in the row's SI unit (``gyro.drift`` [rad/s], ``accel.bias``
        [m/s²], scale factors [1], misalignments [rad], ``gyro.arw`` [rad/√s], ``accel.vrw``
        [m/s/√s], bias instabilities [rad/s] or [m/s²]); None: not published.
    kind : str, optional
        The datasheet's kind of figure (``products.KINDS``); "" for a typed figure.
    statistic : str, optional
        The datasheet's statistic, one of ``products.STATISTICS`` ("1 sigma", "typical",
        "maximum", "limit", "not stated"); "" for a typed figure (no caveat).

    Returns
    -------
    Judged
        ``key``; ``value`` [SI] as published (None: not published); ``kind`` and ``statistic``
        as given ("" when not published); ``used``: whether it enters the verdict as the row's
        figure; ``why``: plain words ("not published", why not comparable, or the statistic
        caveat; "" when none); ``model_value`` [SI]: the Gauss–Markov σ (1σ) of an Allan minimum,
        else None; ``model_note``: how it follows from the figure.

    Raises
    ------
    KeyError
        A ``statistic`` outside ``products.STATISTICS`` on a deterministic row.
    """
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
    """The state the aided filter leaves at the loss of GNSS for one unit's figures.

    The covariance analysis of :mod:`derivations.specification.aided` over the parameter file's
    ``aided`` phase, the figures entered as :mod:`filter_figures` states them
    (``filter_figures.convert``); cached on disk per unit.

    Parameters
    ----------
    figures : dict
        {row: ``products.Figure``} of a product (SI values with their kind and statistic; with
        at least one ``Figure``, (SI, kind, statistic) tuples may stand beside them, as
        :func:`for_product` passes), or {row: SI value} typed: then only the random rows of
        :data:`TYPED_KINDS` enter the filter (a typed bias instability as the Gauss–Markov σ,
        1σ; a zero or None figure left out), a typed bias being the in-run bias the row limits.
    p : Parameters
        The parameter set: its ``aided`` phase is flown, its ``random_reading`` gives k.
    name : str, optional
        The unit's name in the filter's IMU model.

    Returns
    -------
    Achieved or None
        None when the file declares no aided phase. Else ``values``: k·σ of the residual at the
        loss of ``initial.heading`` [rad], ``initial.velocity`` [m/s] (the larger horizontal axis,
        N or E), ``gyro.drift`` [rad/s] and ``accel.bias`` [m/s²] (the largest axis of each
        turn-on bias's estimate); ``sigma``: the residuals' 1σ, same keys and units; ``k``: the
        reading's factor (``random_rows.k_factor``); ``loss`` [s] from the start of aiding;
        ``typed`` = ().
    """
    if p.aided is None:
        return None
    from . import aided as AD
    from . import filter_figures as FF
    # typed figures are plain numbers; a product's are Figures or, where a typed one
    # overrides a published one, (SI, kind, statistic) tuples (for_product): kept as they are
    if all(f is None or isinstance(f, (int, float)) for f in figures.values()):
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
    """The largest figure of row ``key`` the linear (small-error) model holds for.

    With a = ``limits.MAX_SMALL_ANGLE`` [rad] and r = ``limits.MAX_SMALL_RATIO`` [1]: a drift or
    a gyro Gauss–Markov σ turning the attitude by a within the outage (a/t_out), a misalignment
    a, an accelerometer bias or Gauss–Markov σ tilting by a (a·g), a scale factor r, an angle
    random walk whose 1σ attitude at the outage time is a (a/√t_out).

    Parameters
    ----------
    key : str
        The row (:data:`ALL_KEYS` or :data:`INITIAL_KEYS`).
    p : Parameters
        The parameter set: its ``outage`` t_out [s] and ``gravity`` g [m/s²] are read.

    Returns
    -------
    float
        The edge in the row's SI unit ([rad/s], [rad], [m/s²], [1], [rad/√s]); inf for a row the
        model puts no such limit on (``accel.vrw``, ``initial.heading``, ``initial.velocity``,
        any other key).
    """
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

    figures: tuple               # (key, SI) of every row, ALL_KEYS + INITIAL_KEYS order (0: absent)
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
        """Row ``key``'s share of the peak (a fraction, 0 to 1)."""
        return dict(self.shares)[key]

    @property
    def dominant(self) -> str | None:
        """The row of the largest share (None: no error at all)."""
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
    """The joint worst case of a unit's figures over the envelope.

    On every flight of :func:`envelope.flights` at once (:class:`budget.Batch`), at every time
    of the reading's window: the deterministic figures at their jointly worst signs, D(f, t)
    (exact, :func:`budget.support`), plus k·σ(t) of the random figures (their RSS, held at
    t_out beyond the outage); the peak, where it is, and each row's share there. Cached in the
    process and on disk per parameter set and figures.

    Parameters
    ----------
    p : Parameters
        The parameter set (δr [m], outage, envelope, ``random_reading`` for k).
    figures : dict
        {key: SI value or None/0} of the rows of :data:`ALL_KEYS` and :data:`INITIAL_KEYS`:
        deterministic rows a maximum per axis (every axis at ±v): ``gyro.drift`` [rad/s],
        ``accel.bias`` [m/s²], scale factors [1], misalignments [rad]; random rows 1σ:
        ``gyro.arw`` [rad/√s], ``accel.vrw`` [m/s/√s], ``gyro.bias_instability`` [rad/s] and
        ``accel.bias_instability`` [m/s²] (Gauss–Markov σ); the errors left at the loss,
        ``initial.heading`` [rad] and ``initial.velocity`` [m/s]. A row not given, None or 0 is
        absent (the initial rows: a perfect state at the loss); other keys are ignored.
    horizon : str or None, optional
        The reading's window: "worst" (the paper's: manoeuvre rows up to their Schuler peak) or
        "outage" (every error within the outage); None: ``p.horizon``.
    dt : float, optional
        The flights' sampling step [s] (default ``envelope.DT``, 2 s).

    Returns
    -------
    Joint
        ``figures``: ((key, SI), ...) flown, :data:`ALL_KEYS` + :data:`INITIAL_KEYS` order (0:
        absent); ``peak`` [m]: max over flights and times of D + kσ; ``deterministic`` D [m] and
        ``random`` kσ [m] at the peak; ``flight``: the ``envelope.Flight`` of the peak (the first
        of ties; None when there is no error at all) and ``time`` [s] after the loss; ``shares``:
        ((key, fraction of the peak), ...) of every row (a deterministic row: Σ over its axes of
        |cₐ·u*| at the worst direction u*; the random rows: kσ split by their variance fractions;
        together 1); ``first_reach`` [s]: the earliest time D + kσ ≥ δr on any flight (None:
        never) and ``first_flight`` its flight; ``series``: the governing flight's (t [s], D [m],
        kσ [m], {key: contribution [m]}); ``flights``: the number of flights searched.
    """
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
        """The peak over δr [1]."""
        return self.joint.peak / self.p.delta_r

    @property
    def meets(self) -> bool:
        """The peak ratio is at most 1 − m (to 1e-9)."""
        return self.ratio <= 1.0 - self.p.margin + 1e-9

    @property
    def exact(self) -> bool:
        """The linear model holds for every figure (no figure at its edge)."""
        return not self.beyond


@dataclass(frozen=True)
class Verdict:
    """The verdict of one unit (:func:`judge`): its figures judged, their limits and statuses,
    the scenarios flown and meets (True, False, or None: cannot say).
    """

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
        """The verdict's word: "meets", "fails" or "cannot say"."""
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
        """[(key, why)] of the figures used with a caveat (their statistic, a conversion)."""
        return [(k, j.why) for k, j in self.judged.items() if j.used and j.why]

    @property
    def not_comparable(self) -> list:
        """[(key, why)] of the figures published but not used (not comparable)."""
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
    """The verdict of a unit's judged figures in the joint model.

    A unit meets when its peak ratio max (D + kσ)/δr is at most 1 − m (to 1e-9), and fails
    above. With figures missing it fails if it fails with them at zero, else the verdict is
    *cannot say*, given with them at zero and at their allocated values. A figure beyond the
    linear model (:func:`model_edge`) is flown at the model's edge: the unit then fails if it
    fails there, else cannot say. A turn-on bias figure is read at its residual at the loss
    when ``ach`` gives one.

    Parameters
    ----------
    judged : dict
        {key: :class:`Judged`} of the rows of :data:`ALL_KEYS` (:func:`classify`); a row not in
        it is not published.
    p : Parameters
        The parameter set (δr [m], margin m [1], reading, envelope).
    name : str, optional
        The unit's name in the verdict.
    allocated : dict or None, optional
        {key: SI shall-value} of every row of :data:`ALL_KEYS` and :data:`INITIAL_KEYS` (a
        deterministic row's limit a maximum, a random row's a 1σ; inf: not limited, no figure
        needed); None: the joint allocation :func:`budget.bounds` of ``p``'s method at
        ``horizon``.
    horizon : str or None, optional
        The reading's window, "worst" or "outage" (see :func:`joint`); None: ``p.horizon``.
    ach : Achieved or None, optional
        The state the aided filter leaves at the loss (:func:`achieved`): the outage starts from
        its errors at k·σ (``initial.heading`` [rad], ``initial.velocity`` [m/s]; both keys
        needed), a turn-on bias at its residual; None: a perfect state at the loss.

    Returns
    -------
    Verdict
        ``name``; ``judged`` {key: Judged} of every row (a turn-on bias as the filter sees it);
        ``allocated`` {key: SI}; ``status`` {key: "met", "not met", "not published" or "not
        comparable"}: each figure used [SI] against its allocated limit, the initial rows
        included ("not published" without ``ach``); ``missing``: the rows the envelope limits
        whose figure is not used; ``scenarios``: (published,), (missing at zero,) or (missing at
        zero, missing at the allocated values), each a :class:`Scenario`; ``meets``: True, False
        or None (cannot say); ``p``; ``achieved`` (``ach``).
    """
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
    """The verdict of a product of the products file, figures optionally overridden.

    Each published figure is read like with like (:func:`classify`); a typed override
    replaces the product's figure of its row and is used as given. The aided filter
    (:func:`achieved`, when the file declares an aided phase) reads the product's figures and the
    typed random ones; typed errors at the loss replace its state there.

    Parameters
    ----------
    product : products.Product
        A product of :func:`derivations.specification.products.load`: ``figures`` {row:
        ``products.Figure``}, SI values as published with their kind and statistic.
    p : Parameters
        The parameter set.
    overrides : dict or None, optional
        {key: SI value} typed figures, in the units of :func:`joint`'s ``figures`` (a typed bias
        instability is the Gauss–Markov σ, 1σ); ``initial.heading`` [rad] and
        ``initial.velocity`` [m/s] set the errors at the loss (without an aided phase, type
        both). A row of :data:`ALL_KEYS` typed None is not published.
    horizon : str or None, optional
        The reading's window, "worst" or "outage" (see :func:`joint`); None: ``p.horizon``.

    Returns
    -------
    Verdict
        The :func:`judge` verdict, named after the product.
    """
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
    """The verdict of typed figures; rows not typed are not published.

    The figures are used as given (no kind, no statistic caveat). The errors at the loss are
    the covariance analysis' (:func:`achieved`) for the typed random figures, unless typed too.

    Parameters
    ----------
    figures : dict
        {key: SI value or None} of rows of :data:`ALL_KEYS`, in the units of :func:`joint`'s
        ``figures`` (deterministic rows a maximum, random rows 1σ, a bias instability the
        Gauss–Markov σ); ``initial.heading`` [rad] and ``initial.velocity`` [m/s] typed set the
        errors at the loss (without an aided phase, type both). Other keys are ignored.
    p : Parameters
        The parameter set.
    name : str, optional
        The unit's name in the verdict.
    horizon : str or None, optional
        The reading's window, "worst" or "outage" (see :func:`joint`); None: ``p.horizon``.

    Returns
    -------
    Verdict
        The :func:`judge` verdict.
    """
    typed = {k: figures[k] for k in INITIAL_KEYS if figures.get(k) is not None}
    ach = _with_typed(achieved({k: v for k, v in figures.items() if k in ALL_KEYS}, p, name), typed)
    return judge({k: classify(k, figures.get(k)) for k in ALL_KEYS}, p, name, horizon=horizon, ach=ach)


# --------------------------------------------------------------------------
# the numbers a reader sees
# --------------------------------------------------------------------------

def number(v: float) -> str:
    """A number for a reader, never in e-notation (72,000; 0.0314).

    Three significant digits below 1000 (trailing zeros dropped: 0.03); from 1000 to below
    10^7 the whole number, rounded, with thousands separators (72,345); from 10^7 three
    significant digits as "1.00 × 10^12" (a typed figure far beyond any unit).

    Parameters
    ----------
    v : float
        The number, finite, of either sign.

    Returns
    -------
    str
        The number as text ("0" for zero).
    """
    if v == 0:
        return "0"
    e = int(math.floor(math.log10(abs(v))))
    if e >= 7:                      # a typed figure far beyond any unit: 1.00 × 10^12
        return f"{v / 10 ** e:.2f} × 10^{e}"
    digits = max(0, 2 - e)
    text = f"{round(v, digits):,.{digits}f}"
    return text.rstrip("0").rstrip(".") if "." in text else text


def length(metres: float) -> str:
    """A distance for a reader: metres below 1 km, else km (digits of :func:`number`).

    Parameters
    ----------
    metres : float
        The distance [m], finite.

    Returns
    -------
    str
        For example "168 m" or "42.9 km".
    """
    return f"{number(metres)} m" if metres < 1e3 else f"{number(metres / 1e3)} km"


def peak_text(s: Scenario) -> str:
    """The peak of a scenario for a reader: a distance, or beyond the linear model.

    Parameters
    ----------
    s : Scenario
        One evaluation of the joint model.

    Returns
    -------
    str
        The peak |δp| as a distance (:func:`length`), or, when a figure is at the model's edge,
        "beyond the linear model (> 42.9 km)": the linear model's largest answer, not a
        distance.
    """
    if s.exact:
        return length(s.joint.peak)
    return f"beyond the linear model (> {length(s.joint.peak)})"


def ratio_text(s: Scenario) -> str:
    """The peak ratio of a scenario for a reader.

    Parameters
    ----------
    s : Scenario
        One evaluation of the joint model.

    Returns
    -------
    str
        The peak over δr to two decimals ("0.05 δr"), or, beyond the linear model, "more than
        11.6 δr".
    """
    return f"{s.ratio:.2f} δr" if s.exact else f"more than {number(s.ratio)} δr"


def both_text(s: Scenario) -> str:
    """The peak of a scenario as a distance and as a ratio of δr.

    Parameters
    ----------
    s : Scenario
        One evaluation of the joint model.

    Returns
    -------
    str
        "168 m (0.05 δr)", or "beyond the linear model (> 42.9 km, more than 11.6 δr)".
    """
    if s.exact:
        return f"{length(s.joint.peak)} ({ratio_text(s)})"
    return f"beyond the linear model (> {length(s.joint.peak)}, {ratio_text(s)})"


def label(key: str) -> str:
    """The name of a row for a reader: its sensor, its error and the error's symbol.

    Parameters
    ----------
    key : str
        The row (:data:`ALL_KEYS` or :data:`INITIAL_KEYS`).

    Returns
    -------
    str
        For example "gyro drift Δω", "gyro angle random walk N_ω", "initial heading error δψ₀".

    Raises
    ------
    KeyError
        ``key`` is not a row.
    """
    if key in RAND_KEYS:
        return f"{RR.ROWS[key][0]} {RR.ROWS[key][4]}"
    return " ".join(spec.LABEL[key])


def show(key: str, value: float | None) -> str:
    """A value in the row's display unit, or 'not published'.

    Parameters
    ----------
    key : str
        The row (:data:`ALL_KEYS` or :data:`INITIAL_KEYS`).
    value : float or None
        The value in the row's SI unit; None: not published.

    Returns
    -------
    str
        The value (:func:`number`) and its unit: °/h (gyro drift, gyro bias instability), ppm
        (scale factors), ″ (misalignments), µg (accelerometer bias and bias instability), °/√h
        (angle random walk), m/s/√h (velocity random walk), ° (initial heading), m/s (initial
        velocity); "not published" for None.

    Raises
    ------
    KeyError
        ``key`` is not a row.
    """
    if value is None:
        return NOT_PUBLISHED
    if key in RAND_KEYS:
        return f"{number(RR.to_datasheet(key, value))} {RR.UNIT_LABEL[RR.ROWS[key][3]]}"
    x, unit = spec.in_unit(key, value)
    return f"{number(x)} {unit}"


def reading_text(p: Parameters) -> str:
    """The reading in words: its window and the random errors' probability reading.

    Parameters
    ----------
    p : Parameters
        The parameter set: its ``horizon`` and ``random_reading`` are read.

    Returns
    -------
    str
        For example "worst (the paper's: manoeuvre rows up to their Schuler peak); random
        errors as R95".
    """
    what = ("every error within the outage" if p.horizon == "outage"
            else "the paper's: manoeuvre rows up to their Schuler peak")
    return f"{p.horizon} ({what}); random errors as {p.random_reading}"


def threshold(p: Parameters) -> str:
    """The linear model's pass threshold with its margin, in one wording.

    The one wording of the verdicts, the compliance matrix and the requirement objects.

    Parameters
    ----------
    p : Parameters
        The parameter set: its δr [m] and model margin m [1] are read.

    Returns
    -------
    str
        "(1 − m)·δr = <distance> (δr = <distance> less the model margin m = <m> %)", the
        distances by :func:`length`, m in whole percent.
    """
    return (f"(1 − m)·δr = {length((1 - p.margin) * p.delta_r)} (δr = {length(p.delta_r)} less "
            f"the model margin m = {100 * p.margin:.0f} %)")


def sentence(v: Verdict) -> str:
    """The verdict in one sentence.

    Parameters
    ----------
    v : Verdict
        A verdict of :func:`judge`.

    Returns
    -------
    str
        The unit meets, fails or "cannot say", with its peak and peak ratio (:func:`both_text`)
        against :func:`threshold`; with figures missing, their names and the peak with them at
        zero and at their allocated values; beyond the linear model, said so.
    """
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
    """One display row per scenario of a verdict.

    Parameters
    ----------
    v : Verdict
        A verdict of :func:`judge`.

    Returns
    -------
    list of dict
        Per scenario, display strings: "figures" (the scenario's name), "peak |δp|"
        (:func:`peak_text`), "peak / δr" (:func:`ratio_text`), "governing flight" (or "none"),
        "at" (the time of the peak after the loss [min]), "δr first reached" ("never" or "after
        N min"), "dominant" (the largest contributor and its share of the peak [%], or "none")
        and "meets" ("yes" or "no").
    """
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
    """One display row per requirement row: the figure, its allocated limit, status, reason.

    Parameters
    ----------
    v : Verdict
        A verdict of :func:`judge`.

    Returns
    -------
    list of dict
        Per row of :data:`ALL_KEYS`, then :data:`INITIAL_KEYS`, display strings:
        "requirement" (:func:`label`), "figure" (as published, :func:`show`; an initial row:
        the achieved k·σ at the loss, or "not published"), "shall not exceed" (the allocated
        limit, or "not limited"), "status" (met, not met, not published, not comparable) and
        "note" (why, the statistic caveat, beyond the linear model, or where an initial row's
        value comes from; "–" for nothing).
    """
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
    """The ``verdict`` section of ``predict --format json`` and the scenarios (SI).

    Parameters
    ----------
    v : Verdict
        A verdict of :func:`judge`.

    Returns
    -------
    dict
        ``verdict``: ``meets`` (True, False, None), ``word``, ``reading`` (``horizon``,
        ``probability_reading``, ``k``, ``margin`` [1]), ``peak_ratio`` (None beyond the linear
        model) or ``peak_ratio_at_least``, ``missing``, ``dominant``, ``conditional``,
        ``sentence`` and the ``rule``; ``scenarios``: per scenario ``peak_m`` [m] (None beyond
        the linear model) or ``peak_at_least_m`` [m], ``peak_ratio``, ``deterministic_m`` and
        ``random_m`` [m] at the peak, ``governing_flight``, ``governing_time_s`` [s],
        ``time_to_delta_r_s`` [s] (None: never), ``first_reach_flight``, ``shares`` (fractions
        of the peak), ``dominant``, ``beyond_linear_model``, ``meets``, ``flights``;
        ``figures``: per row of :data:`ALL_KEYS` its ``si_unit``, ``value`` [SI], ``display``,
        ``kind``, ``statistic``, ``used``, ``note``, ``allocated`` [SI] (None: not limited) and
        ``status``; ``achieved``: per initial and bias row its ``value`` (k·σ) and ``sigma``
        (1σ) [SI], ``k``, ``typed``, ``allocated`` [SI] and ``status``, or None without an
        achieved state.
    """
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
    """The horizontal position error |δp|(t) on the governing flight of each scenario.

    The total, the deterministic part, k·σ and each contributor (above 1 % of the peak), with
    the requirement δr and (1 − m)·δr dotted; one panel per scenario.

    Parameters
    ----------
    v : Verdict
        A verdict of :func:`judge`.

    Returns
    -------
    matplotlib.figure.Figure
        |δp| [km] against the time after the loss of GNSS [min].
    """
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
    """The verdict of every product of the products file.

    Parameters
    ----------
    p : Parameters
        The parameter set.
    path : str or pathlib.Path or None, optional
        The products file; None: the default ``products.yml``.

    Returns
    -------
    dict
        {product name: :class:`Verdict`} (:func:`for_product`), in the file's order.

    Raises
    ------
    products.ProductError
        The products file is malformed (one line naming the product and field).
    """
    from . import products
    return {pr.name: for_product(pr, p) for pr in products.load(path)}


def unit_word(v: Verdict) -> str:
    """The unit verdict for a table cell.

    Parameters
    ----------
    v : Verdict
        A verdict of :func:`judge`.

    Returns
    -------
    str
        "meets", "fails", "cannot say", or "cannot say (meets on condition)" when the unit
        meets with its missing figures at their allocated values.
    """
    if v.meets is None and v.conditional:
        return "cannot say (meets on condition)"
    return v.word


def matrix(verdicts: dict) -> "pd.DataFrame":
    """The compliance matrix: requirement × product.

    Parameters
    ----------
    verdicts : dict
        {product name: :class:`Verdict`}, as :func:`every_product` gives.

    Returns
    -------
    pandas.DataFrame
        Rows :data:`ALL_KEYS` + :data:`INITIAL_KEYS`: each figure met, not met, not published or
        not comparable against its allocated limit; last row ``unit``: the unit verdict
        (:func:`unit_word`); one column per product.
    """
    import pandas as pd
    keys = list(ALL_KEYS + INITIAL_KEYS)
    data = {name: {**{k: v.status[k] for k in keys}, "unit": unit_word(v)}
            for name, v in verdicts.items()}
    return pd.DataFrame(data).loc[keys + ["unit"]]
