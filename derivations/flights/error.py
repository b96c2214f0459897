"""The error along a real flight: the envelope's linear model, forced by the real motion.

For each window (:mod:`derivations.flights.windows`) GNSS is lost at its
start, the navigator levelled in the motion at that instant (straight or
turning: :func:`derivations.specification.envelope.sampled_rows` levels in the
specific force of the coordinated bank at the loss), and the errors grow over
the outage along the real ground speed, track and bank:

* the six sensor rows: :func:`envelope.sampled_rows`, the model the envelope
  search and the allocation fly, per unit error of every axis;
* the errors left at the loss (heading, velocity): the derived navigation model
  with the Earth and transport rates (:func:`initial_errors.step_matrices`), at
  the segment's mean latitude;
* the random rows: k·σ(t) of the probability reading, which depends on the
  time since the loss only.

The unit is either **at its allocated limits** (:func:`derivations.specification.budget.bounds`:
every row at the limit the joint budget allocates it, the random rows at
their fraction of their single bounds) or **a product** of ``products.yml``
(the figures the verdict flies: :func:`derivations.specification.verdict.for_product`,
missing figures at zero, the errors at the loss as the aided filter leaves them
for that unit). The deterministic part at each time is the worst case over
every axis' sign together (:func:`budget.support`, exact), the random part
adds k·σ; the window's error is the peak of their sum within the outage, as
a ratio to δr, read every :data:`EVAL_EVERY` steps (the outage reading:
whatever the parameter file's reading, the error is read within the outage,
where GNSS returns).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ..specification import budget as BU
from ..specification import envelope as E
from ..specification import initial_errors as IE
from ..specification.params import Parameters
from .motion import DT, Motion
from .windows import Window, samples_per_window

#: the worst case is read every EVAL_EVERY grid points of the window (every 10 s)
#: and at its end: the error moves on the Schuler period (84 min), the responses are
#: integrated on every grid point
EVAL_EVERY = 5
#: windows computed together (bounds the arrays: 27 axes × BATCH × samples × 2)
BATCH = 48


@dataclass(frozen=True)
class Unit:
    """The figures flown: ``scale`` {row: SI} of the deterministic and initial rows,
    and ``random`` (times -> k·σ [m])."""

    name: str
    scale: tuple                   # ((key, SI), ...) in budget.KEYS order
    random_kind: str               # "allocated" | "product"
    random_figures: tuple = ()     # ((key, SI), ...) of a product's random rows
    z: float = 0.0                 # the allocated random rows' fraction

    def random_radius(self, p: Parameters, times: np.ndarray) -> np.ndarray:
        """k·σ(t) [m] of the unit's random rows at ``times`` [s] after the loss (held at
        the outage beyond it)."""
        if self.random_kind == "allocated":
            if self.z == 0:
                return np.zeros(len(times))
            return self.z * p.delta_r * BU.random_shape(p, times)
        from ..specification import verdict as V
        return V._random_radius(p, dict(self.random_figures), np.asarray(times, dtype=float))


def allocated_unit(p: Parameters) -> Unit:
    """The unit at its allocated limits (an unlimited row at zero: no flight of the
    envelope needs it bounded).

    Parameters
    ----------
    p : Parameters
        The parameter set whose joint budget allocates the limits
        (:func:`derivations.specification.budget.bounds`).

    Returns
    -------
    Unit
        ``name`` ``"the unit at its allocated limits"``; ``scale``: ((row, limit), ...)
        in ``budget.KEYS`` order, SI (``gyro.drift`` [rad/s], scale factors [1],
        misalignments [rad], ``accel.bias`` [m/s²], ``initial.heading`` [rad],
        ``initial.velocity`` [m/s]); ``random_kind`` ``"allocated"``; ``z``: the
        random rows' allocated fraction of their single bounds [1].
    """
    b = BU.bounds(p)
    scale = tuple((k, float(b[k]) if math.isfinite(b[k]) else 0.0) for k in BU.KEYS)
    return Unit("the unit at its allocated limits", scale, "allocated", (), float(BU.allocate(p).z))


def product_unit(name: str, p: Parameters) -> Unit:
    """A product's figures as its verdict flies them (ProductError for an unknown name).

    Parameters
    ----------
    name : str
        The product, by its name or "manufacturer name", in ``products.yml``.
    p : Parameters
        The parameter set of the verdict
        (:func:`derivations.specification.verdict.for_product`).

    Returns
    -------
    Unit
        ``name``: the product's; ``scale``: ((row, figure), ...) in ``budget.KEYS``
        order, SI as in :func:`allocated_unit`, from the verdict's main scenario
        (a missing figure at zero, the errors at the loss as the aided filter leaves
        them for that unit); ``random_kind`` ``"product"``; ``random_figures``:
        ((row, figure), ...) of the random rows, SI.

    Raises
    ------
    derivations.specification.products.ProductError
        ``name`` is not in the products file (one line naming the allowed products;
        the command line's exit 2).
    """
    from ..specification import products as PD
    from ..specification import verdict as V
    prod = PD.find(name)
    v = V.for_product(prod, p)
    figs = v.main.figures
    scale = tuple((k, float(figs.get(k) or 0.0)) for k in BU.KEYS)
    rand = tuple((k, float(figs.get(k) or 0.0)) for k in V.RAND_KEYS)
    return Unit(prod.name, scale, "product", rand)


def _initial_rows(seg, starts: np.ndarray, n: int, p: Parameters, Phi, inv) -> dict:
    """The heading and velocity rows (per unit) of the windows starting at ``starts``."""
    W = len(starts)
    x = np.zeros((W, 7, 3))
    x[:, 5, 0] = 1.0
    x[:, 2, 1] = 1.0
    x[:, 3, 2] = 1.0
    dr = np.zeros((W, n, 2, 3))
    for k in range(n - 1):
        x = Phi[inv[starts + k]] @ x
        dr[:, k + 1] = x[:, :2, :]
    return {"initial.heading": dr[..., 0][None],                       # (1, W, n, 2)
            "initial.velocity": np.stack([dr[..., 1], dr[..., 2]])}    # (2, W, n, 2)


def fly(m: Motion, wins: list, p: Parameters, unit: Unit) -> list:
    """Fill ``peak_ratio``, ``at_s`` and ``parts`` of every window (in place; returned).

    Each window's sensor rows (:func:`derivations.specification.envelope.sampled_rows`)
    and errors at the loss are flown along its segment's speed, track and bank; the
    window's error is the peak of their worst case over every axis' sign together
    (:func:`budget.support`) plus the random rows' k·σ, read every
    :data:`EVAL_EVERY` grid points and at the end of the outage.

    Parameters
    ----------
    m : Motion
        The motion the windows were cut from.
    wins : list of Window
        Windows of ``m`` (:func:`derivations.flights.windows.windows`).
    p : Parameters
        The parameter set: ``outage`` [s], ``delta_r`` [m], the gravity, the Earth's
        radius and the random reading (its ``latitude`` replaced by each segment's
        mean latitude for the errors at the loss).
    unit : Unit
        The figures flown (:func:`allocated_unit` or :func:`product_unit`).

    Returns
    -------
    list of Window
        ``wins``, each with ``peak_ratio``: the peak of deterministic + random
        error within the outage over δr [1]; ``at_s``: its time after the loss [s];
        ``parts``: ``{"deterministic": [m], "random": [m]}`` at that time.
    """
    n = samples_per_window(p)
    t = np.arange(n) * DT
    rand = unit.random_radius(p, t)
    cols = np.unique(np.r_[np.arange(0, n, EVAL_EVERY), n - 1])
    scale = dict(unit.scale)
    by_seg = {}
    for w in wins:
        by_seg.setdefault(w.segment, []).append(w)
    for si, ws in by_seg.items():
        seg = m.segments[si]
        q = replace(p, latitude=math.radians(float(np.mean(seg.latitude))))
        Phi, inv = IE.step_matrices(seg.speed, seg.heading, seg.bank, q, DT)
        for c in range(0, len(ws), BATCH):
            chunk = ws[c:c + BATCH]
            starts = np.array([w.index for w in chunk])
            idx = starts[:, None] + np.arange(n)
            rows = E.sampled_rows(seg.speed[idx], seg.heading[idx], seg.bank[idx], p, DT, E.ROW_KEYS)
            rows.update(_initial_rows(seg, starts, n, p, Phi, inv))
            C = np.concatenate([rows[k][:, :, cols] * scale[k] for k in BU.KEYS])  # (27, W, c, 2) [m]
            W = len(chunk)
            d = BU.support(C.reshape(C.shape[0], W * len(cols), 2))[0].reshape(W, len(cols))
            total = d + rand[None, cols]
            j = np.argmax(total, axis=1)
            for i, w in enumerate(chunk):
                w.peak_ratio = float(total[i, j[i]] / p.delta_r)
                w.at_s = float(t[cols[j[i]]])
                w.parts = {"deterministic": float(d[i, j[i]]), "random": float(rand[cols[j[i]]])}
    return wins
