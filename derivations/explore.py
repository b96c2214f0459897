"""Explore the specification: sliders for δr, outage, bank and dV.

One computation, two faces:

* :func:`static_view` evaluates the specification table (``spec.table``) and a
  figure at slider values (default: the parameter file's). Its outputs are
  deterministic, so a notebook cell that glues them reproduces exactly under
  nbval and renders in the static HTML.
* :func:`interactive` shows the sliders, in a live Jupyter frontend only. Each
  slider change calls :meth:`Explorer.update`, which recomputes the same
  :func:`static_view` and redraws the table and the figure.

Why the live part is gated: a displayed widget leaves a cell output that
carries the widget's model id, a random uuid that changes on every run (strict
nbval could not reproduce it), and the built book loads no widget JavaScript
(``nb_ipywidgets_js: {}``: nothing from a CDN), so the widget could not render
there anyway. Headless executors — nbclient (``tools/execute_notebooks.py``,
the myst-nb book build) and nbval — send their ``execute_request`` with
``allow_stdin = False``; Jupyter frontends (JupyterLab, Notebook 7, VS Code)
send ``True``. :func:`live` reads that flag; the environment variable
``DERIVATIONS_EXPLORE=live`` or ``=static`` overrides it. When not live,
:func:`interactive` creates no widget at all and displays a fixed note.

Slider values are in display units (km, min, deg, m/s) and are named with
their unit: ``delta_r_km``, ``outage_min``, ``bank_deg``, ``delta_v_m_s``.
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from . import spec
from .params import Parameters

ENV_VAR = "DERIVATIONS_EXPLORE"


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
    "outage_min": Slider("outage", "outage", "min", 1.0, 60.0, 0.5, 60.0),
    "bank_deg": Slider("bank", "bank γ", "deg", 5.0, 75.0, 1.0, math.pi / 180),
    "delta_v_m_s": Slider("delta_v", "dV", "m/s", 10.0, 400.0, 5.0, 1.0),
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
    return f"{number:.3g} {unit}"


def table_frame(entries) -> pd.DataFrame:
    """The specification rows as a display table (3 significant digits)."""
    return pd.DataFrame([{
        "sensor": e.sensor, "error": e.error,
        "paper's formula": _num(e.key, e.paper),
        "book, worst": _num(e.key, e.worst),
        "book, outage": _num(e.key, e.outage),
        "book/paper": f"{e.ratio:.2f}"} for e in entries])


def figure(p: Parameters, outages_min=None):
    """Each bound against the outage time at ``p``'s δr, bank and dV.

    Solid: the book's bound, horizon *worst*; dashed: horizon *outage*;
    dotted: the paper's formula. The vertical line marks ``p.outage``.
    """
    cur = p.outage / 60
    if outages_min is None:
        outages_min = np.linspace(1.0, max(60.0, 1.25 * cur), 60)
    grid = [p.with_overrides(outage=m * 60) for m in outages_min]
    fig, axes = plt.subplots(2, 3, figsize=(9, 5.2), sharex=True)
    for ax, key in zip(axes.flat, spec.ROW_KEYS):
        unit = spec.in_unit(key, 1.0)[1]
        for fn, style, label in ((lambda q: spec.bound(key, q, "worst"), "-", "book, worst"),
                                 (lambda q: spec.bound(key, q, "outage"), "--", "book, outage"),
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
        """The published bound (``spec`` at the horizon in force), SI."""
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
    entries = spec.table(q)
    return View(q, vals, entries, table_frame(entries), figure(q))


class Explorer:
    """The sliders, an output area, and the callback that recomputes.

    Build it with :func:`explorer`. ``update(**values)`` is the callback: it
    recomputes :func:`static_view` at the values and, once the explorer is
    shown in a frontend, redraws the output area.
    """

    def __init__(self, p: Parameters):
        import ipywidgets as W

        self.p = p
        start = defaults(p)
        self.sliders = {}
        for name, s in SLIDERS.items():
            v = start[name]
            self.sliders[name] = W.FloatSlider(
                value=v, min=min(s.lo, v), max=max(s.hi, v), step=s.step,
                description=f"{s.label} [{s.unit}]", continuous_update=False,
                readout_format=".4g", style={"description_width": "7em"},
                layout=W.Layout(width="28em"))
            self.sliders[name].observe(self._on_change, names="value")
        self.output = W.Output()
        self.widget = W.VBox([W.HBox([W.VBox(list(self.sliders.values())[:2]),
                                      W.VBox(list(self.sliders.values())[2:])]),
                              self.output])
        self.shown = False
        self.view: View | None = None
        self.error: str | None = None

    def values(self) -> dict:
        """The sliders' current values (display units)."""
        return {name: s.value for name, s in self.sliders.items()}

    def update(self, **values) -> View | None:
        """Recompute at these slider values (missing ones: the sliders' current)."""
        vals = self.values()
        vals.update(values)
        try:
            view = static_view(self.p, **vals)
        except ValueError as exc:          # e.g. ParameterError: keep the last view
            self.error = str(exc)
            self._render(None)
            return None
        self.error = None
        if self.view is not None:
            plt.close(self.view.figure)
        self.view = view
        self._render(view)
        return view

    def _on_change(self, _change):
        self.update()

    def _render(self, view):
        if not self.shown:
            return
        from IPython.display import Markdown, display
        with self.output:
            self.output.clear_output(wait=True)
            if view is None:
                display(Markdown(f"**Not computed:** {self.error}"))
                return
            display(view.table)
            display(view.figure)
        # drawn into the output area: close it, or the inline backend would show
        # the figure a second time below the widget at the end of the cell
        plt.close(view.figure)

    def show(self, display_fn=None):
        """Display the widget (``display_fn``: IPython's ``display``) and draw."""
        if display_fn is None:
            from IPython.display import display as display_fn
        self.shown = True
        display_fn(self.widget)
        self.update()


def explorer(p: Parameters, display=False) -> Explorer:
    """Build the sliders; with ``display=True`` also show them in the frontend."""
    ex = Explorer(p)
    if display:
        ex.show()
    else:
        ex.update()
    return ex


def live() -> bool:
    """True in a Jupyter frontend, False in headless execution (see module doc)."""
    forced = os.environ.get(ENV_VAR, "").strip().lower()
    if forced in ("live", "static"):
        return forced == "live"
    try:
        from IPython import get_ipython
    except ImportError:  # pragma: no cover - IPython is a dependency of the book
        return False
    kernel = getattr(get_ipython(), "kernel", None)
    return bool(getattr(kernel, "_allow_stdin", False))


STATIC_NOTE = ("*Static page: the sliders appear in this place only when the notebook "
               "runs in a live Jupyter session. The table and the figure above are "
               "the parameter file's defaults.*")


def interactive(p: Parameters) -> None:
    """Show the sliders in a live frontend; elsewhere display a fixed note.

    Returns None, so a cell ending with this call leaves no widget repr. In
    headless execution no widget is created, so the stored output (the note)
    is the same on every run and no widget state enters the notebook.
    """
    from IPython.display import Markdown, display
    if live():
        explorer(p, display=True)
    else:
        display(Markdown(STATIC_NOTE))
    return None
