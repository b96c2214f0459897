"""One flight flown: its windows against the envelope, and the error along it.

:func:`fly` reads a track, derives its motion, judges every window and flies
the unit (at its allocated limits, or a product) along each; :func:`as_json`
and :func:`markdown` are the command line's outputs (``python -m derivations
fly TRACK``).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..specification.params import Parameters
from . import error as ER
from . import motion as MO
from . import tracks as TRK
from . import windows as WI

#: the worst windows the Markdown lists
WORST_SHOWN = 5


class TooShort(TRK.TrackError):
    """The track has no window: no segment as long as the outage."""


@dataclass
class Flown:
    """One flight flown (:func:`fly`): the track, its motion, its windows (each with its
    error), the unit flown and the parameter set."""

    track: TRK.Track
    motion: MO.Motion
    windows: list
    unit: ER.Unit
    p: Parameters
    step: float = WI.STEP       # [s] between two losses of GNSS

    @property
    def inside(self) -> list:
        return [w for w in self.windows if w.inside]

    @property
    def inside_share(self) -> float:
        return len(self.inside) / len(self.windows)

    @property
    def worst(self) -> WI.Window:
        return max(self.windows, key=lambda w: w.peak_ratio)

    def worst_inside(self) -> WI.Window | None:
        return max(self.inside, key=lambda w: w.peak_ratio, default=None)


def prepare(tr: TRK.Track, p: Parameters, step: float = WI.STEP) -> tuple:
    """The motion and the judged windows of a track (:class:`TooShort` if it has none).

    Parameters
    ----------
    tr : Track
        The track, in SI (:func:`derivations.flights.tracks.read`).
    p : Parameters
        The parameter set: the envelope, the ``outage`` [s] and the ``gravity``
        [m/s²] of the coordinated bank.
    step : float
        The time between two losses of GNSS [s] (default
        :data:`derivations.flights.windows.STEP`).

    Returns
    -------
    tuple of (Motion, list of Window)
        The motion (:func:`derivations.flights.motion.motion`) and its windows,
        judged against the envelope, not yet flown (``peak_ratio`` None).

    Raises
    ------
    TooShort
        No segment is as long as the outage (a :class:`TrackError`, one line with
        the longest stretch [min]; the command line's exit 2).
    """
    m = MO.motion(tr, g=p.gravity)
    wins = WI.windows(m, p, step)
    if not wins:
        longest = max((s.duration for s in m.segments), default=0.0)
        raise TooShort(f"{tr.source}: too short for one window: its longest stretch without a gap "
                       f"or a flagged sample is {longest / 60:.1f} min, the outage "
                       f"{p.outage / 60:.0f} min")
    return m, wins


def fly(source, p: Parameters, product: str | None = None, step: float = WI.STEP,
        name: str | None = None, kind: str = "", unit: ER.Unit | None = None) -> Flown:
    """The flight ``source`` (a file or a ``traffic`` Flight) flown (see the module docstring).

    Parameters
    ----------
    source : Track, str, os.PathLike or object
        A :class:`Track` already read, a track file, or an object with a ``.data``
        DataFrame (:func:`derivations.flights.tracks.read`).
    p : Parameters
        The parameter set (envelope, outage [s], δr [m], ...).
    product : str or None
        A product of ``products.yml`` to fly; None: the unit at its allocated
        limits. Not used when ``unit`` is given.
    step : float
        The time between two losses of GNSS [s] (default
        :data:`derivations.flights.windows.STEP`).
    name : str or None
        The track's name (for a file or a Flight; None: from the source).
    kind : str
        The sample's kind (for a file or a Flight; ``""``: from its folder, if any).
    unit : Unit or None
        The figures to fly; None: from ``product``.

    Returns
    -------
    Flown
        ``track``, ``motion``, ``windows`` (each with ``peak_ratio`` [1], ``at_s`` [s]
        and ``parts`` [m]), ``unit`` and ``p``.

    Raises
    ------
    TrackError
        The source is not a track, or it is too short for one window
        (:class:`TooShort`); one line, the command line's exit 2.
    derivations.specification.products.ProductError
        ``product`` is not in the products file (exit 2).
    """
    tr = source if isinstance(source, TRK.Track) else TRK.read(source, name, kind)
    m, wins = prepare(tr, p, step)
    if unit is None:
        unit = ER.product_unit(product, p) if product else ER.allocated_unit(p)
    ER.fly(m, wins, p, unit)
    return Flown(tr, m, wins, unit, p, step)


def window_json(w: WI.Window) -> dict:
    """A flown window as the JSON output gives it.

    Parameters
    ----------
    w : Window
        A window flown by :func:`derivations.flights.error.fly` (``peak_ratio`` and
        ``at_s`` set).

    Returns
    -------
    dict
        ``start_s``: the loss [s] since the track's first sample (to the ms);
        ``inside``: bool; ``reasons``: list of str; ``peak_ratio``: the error's peak
        over δr [1] (6 decimals); ``at_s``: its time after the loss [s] (to the ms).
    """
    return {"start_s": round(w.start_s, 3), "inside": w.inside, "reasons": list(w.reasons),
            "peak_ratio": round(w.peak_ratio, 6), "at_s": round(w.at_s, 3)}


def as_json(f: Flown) -> dict:
    """One flight flown as the command line's JSON output (``fly TRACK --format json``).

    Parameters
    ----------
    f : Flown
        The flight flown (:func:`fly`).

    Returns
    -------
    dict
        ``track``: ``source``, ``name``, ``start`` (UTC, ISO), ``samples``,
        ``duration_s`` [s], ``notes``; ``unit``: its name; ``outage_s`` [s];
        ``step_s``: the step between two losses the flight was flown at [s]; ``delta_r_m`` [m];
        ``windows``: every window (:func:`window_json`); ``worst``: the window of
        the largest error, with ``latitude`` and ``longitude`` [deg] at the loss and
        ``deterministic_m``, ``random_m`` [m] at the peak; ``worst_inside``: the worst
        window inside the envelope (None if none); ``inside_share``: the share of
        windows inside [0, 1]; ``segments``: their count; ``flagged``: every flag
        (``row``, ``t_s`` [s], ``reason``, ``detail``).
    """
    w = f.worst
    wi = f.worst_inside()
    return {
        "track": {"source": f.track.source, "name": f.track.name, "start": f.track.start,
                  "samples": len(f.track), "duration_s": round(float(f.track.t[-1]), 3),
                  "notes": list(f.track.notes)},
        "unit": f.unit.name,
        "outage_s": f.p.outage, "step_s": f.step, "delta_r_m": f.p.delta_r,
        "windows": [window_json(x) for x in f.windows],
        "worst": {**window_json(w), "latitude": round(w.latitude, 6), "longitude": round(w.longitude, 6),
                  "deterministic_m": round(w.parts["deterministic"], 3),
                  "random_m": round(w.parts["random"], 3)},
        "worst_inside": window_json(wi) if wi else None,
        "inside_share": round(f.inside_share, 6),
        "segments": len(f.motion.segments),
        "flagged": [{"row": x.row, "t_s": round(x.t, 3), "reason": x.reason, "detail": x.detail}
                    for x in f.motion.flags],
    }


def _pct(x: float) -> str:
    return f"{100 * x:.1f} %"


def markdown(f: Flown) -> str:
    """One flight flown as the command line's Markdown output (``fly TRACK``).

    Parameters
    ----------
    f : Flown
        The flight flown (:func:`fly`).

    Returns
    -------
    str
        A title, the track and the unit, the share of windows inside the envelope,
        the worst window and the worst inside (loss [s], error over δr, time after
        the loss [s]), the flags per reason, the segments and the reader's notes, and
        a table of the :data:`WORST_SHOWN` worst windows; ends with a newline.
    """
    p = f.p
    worst = f.worst
    wi = f.worst_inside()
    lines = [f"# {f.track.name}: {len(f.windows)} losses of GNSS every {f.step:.0f} s, "
             f"each {p.outage / 60:.0f} min", "",
             f"Track: {f.track.source} ({len(f.track)} samples, {f.track.t[-1] / 3600:.2f} h"
             + (f", from {f.track.start}" if f.track.start else "") + ")",
             f"Unit: {f.unit.name}; δr = {p.delta_r:.0f} m", "",
             f"- windows inside the envelope: {len(f.inside)} of {len(f.windows)} ({_pct(f.inside_share)})",
             f"- worst window: loss at {worst.start_s:.0f} s, error {worst.peak_ratio:.3f} δr at "
             f"{worst.at_s:.0f} s after the loss ({'inside' if worst.inside else 'outside'})",
             ("- worst window inside the envelope: " + (f"loss at {wi.start_s:.0f} s, "
              f"{wi.peak_ratio:.3f} δr" if wi else "none"))]
    if f.motion.flags:
        reasons = ", ".join(f"{k} {v}" for k, v in sorted(f.motion.flagged_reasons.items()))
        lines.append(f"- flagged samples: {len(f.motion.flags)} ({reasons})")
    lines += [f"- segments (split at gaps and flagged samples): {len(f.motion.segments)}"]
    for note in f.track.notes:
        lines.append(f"- note: {note}")
    lines += ["", "| loss [s] | inside | error / δr | at [s] | reasons |", "|---|---|---|---|---|"]
    for w in sorted(f.windows, key=lambda w: -w.peak_ratio)[:WORST_SHOWN]:
        lines.append(f"| {w.start_s:.0f} | {'yes' if w.inside else 'no'} | {w.peak_ratio:.3f} | "
                     f"{w.at_s:.0f} | {'; '.join(w.reasons) or '—'} |")
    return "\n".join(lines) + "\n"


def finite_check(f: Flown) -> None:
    """Refuse a flight whose error is not a finite number at some window.

    Parameters
    ----------
    f : Flown
        The flight flown (:func:`fly`).

    Raises
    ------
    ArithmeticError
        A window's ``peak_ratio`` or ``at_s`` is not finite (one line naming the
        window's loss [s]; the command line's exit 1).
    """
    for w in f.windows:
        if not (math.isfinite(w.peak_ratio) and np.isfinite(w.at_s)):
            raise ArithmeticError(f"window at {w.start_s:.0f} s: the error is not finite")


# --------------------------------------------------------------------------
# a folder of tracks, on every local core
# --------------------------------------------------------------------------

def track_files(folder) -> list:
    """The track files of a folder (and its subfolders), sorted by path.

    Parameters
    ----------
    folder : str or os.PathLike
        The folder searched, recursively.

    Returns
    -------
    list of pathlib.Path
        Every file whose name has a track suffix (:data:`tracks.SUFFIXES`, with or
        without ``.gz``), sorted by path; empty for an empty or missing folder.
    """
    from pathlib import Path
    out = []
    for path in sorted(Path(folder).rglob("*")):
        if path.is_file():
            try:
                TRK._kind_of(path)
            except TRK.TrackError:
                continue
            out.append(path)
    return out


def _fly_one(args):
    path, p, unit, step = args
    try:
        return {"file": str(path), **as_json(fly(path, p, step=step, unit=unit))}
    except TRK.TrackError as exc:
        return {"file": str(path), "refused": str(exc)}


def fly_folder(folder, p: Parameters, product: str | None = None, step: float = WI.STEP,
               workers: int | None = None, unit: ER.Unit | None = None,
               scheduler=None) -> dict:
    """Every track of ``folder`` flown, each as :func:`as_json` or refused with its
    one line, in path order, with a progress line.

    On this machine: ``workers`` processes (default every core; 1: in this
    process). On a Dask cluster: ``scheduler``, a ``distributed.Client`` or the
    address of a running scheduler (``tcp://host:8786``), one task per track.
    The same results however the tracks are shared out (tested, a ``LocalCluster``
    among them).

    Parameters
    ----------
    folder : str or os.PathLike
        The folder of track files (:func:`track_files`).
    p : Parameters
        The parameter set.
    product : str or None
        A product of ``products.yml`` to fly; None: the unit at its allocated
        limits. Not used when ``unit`` is given.
    step : float
        The time between two losses of GNSS [s] (default
        :data:`derivations.flights.windows.STEP`).
    workers : int or None
        Local processes; None: every core (``os.cpu_count()``); 1: in this process.
        Not used with ``scheduler``.
    unit : Unit or None
        The figures to fly; None: from ``product``.
    scheduler : distributed.Client, str or None
        A Dask client, or the address of a running scheduler; None: the local cores.

    Returns
    -------
    dict
        ``flights``: per file in path order, ``{"file": path, **as_json(...)}`` or
        ``{"file": path, "refused": one line}`` (a :class:`TrackError`);
        ``windows``: their total count; ``inside_share``: the share inside the
        envelope [0, 1] (None without windows); ``worst``: the worst window of all,
        with its ``file`` (None when no track is flown).

    Raises
    ------
    TrackError
        No track file in the folder (exit 2).
    derivations.specification.products.ProductError
        ``product`` is not in the products file (exit 2).
    SchedulerError
        No Dask scheduler answers at the address within :data:`CONNECT_TIMEOUT`
        (exit 2).
    """
    import os
    from concurrent.futures import ProcessPoolExecutor

    from ..common import progress
    files = track_files(folder)
    if not files:
        raise TRK.TrackError(f"{folder}: no track file in the folder (allowed: "
                             f"{', '.join(s + '[.gz]' for s in TRK.SUFFIXES)})")
    if unit is None:
        unit = ER.product_unit(product, p) if product else ER.allocated_unit(p)
    jobs = [(path, p, unit, step) for path in files]
    workers = workers or os.cpu_count() or 1
    results = []
    if scheduler is not None:
        results = _on_cluster(scheduler, jobs)
    elif workers == 1:
        for i, job in enumerate(jobs):
            progress.show(f"flying {i + 1}/{len(jobs)}: {job[0].name}")
            results.append(_fly_one(job))
    else:
        with ProcessPoolExecutor(max_workers=workers) as pool:
            for i, res in enumerate(pool.map(_fly_one, jobs)):
                progress.show(f"flown {i + 1}/{len(jobs)}")
                results.append(res)
    progress.clear()
    flown = [r for r in results if "refused" not in r]
    windows = sum(len(r["windows"]) for r in flown)
    inside = sum(sum(w["inside"] for w in r["windows"]) for r in flown)
    worst = max(flown, key=lambda r: r["worst"]["peak_ratio"], default=None)
    return {"flights": results, "windows": windows,
            "inside_share": round(inside / windows, 6) if windows else None,
            "worst": {"file": worst["file"], **worst["worst"]} if worst else None}


#: how long a scheduler named by its address may take to answer [s]
CONNECT_TIMEOUT = 10


class SchedulerError(RuntimeError):
    """A Dask scheduler that cannot be reached (one line, naming the address)."""


def _on_cluster(scheduler, jobs: list) -> list:
    """``_fly_one`` of every job on a Dask cluster, in the jobs' order."""
    from distributed import Client, as_completed

    from ..common import progress
    own = not isinstance(scheduler, Client)
    if own:
        try:
            client = Client(scheduler, timeout=CONNECT_TIMEOUT, set_as_default=False)
        except (OSError, TimeoutError, ValueError, TypeError) as exc:
            raise SchedulerError(f"--scheduler: no Dask scheduler answers at {scheduler!r} "
                                 f"within {CONNECT_TIMEOUT} s ({type(exc).__name__}); allowed: the "
                                 "address of a running scheduler, e.g. tcp://host:8786") from None
    else:
        client = scheduler
    try:
        futures = client.map(_fly_one, jobs, pure=False)
        for i, _ in enumerate(as_completed(futures, loop=client.loop)):
            progress.show(f"flown {i + 1}/{len(jobs)} on the cluster")
        return client.gather(futures)
    finally:
        if own:
            client.close()


def folder_markdown(res: dict) -> str:
    """A folder flown as the command line's Markdown output (``fly FOLDER``).

    Parameters
    ----------
    res : dict
        The result of :func:`fly_folder`.

    Returns
    -------
    str
        A title (tracks and losses), the share of windows inside the envelope and the
        worst window (file, loss [s], error over δr), and one table row per track
        (its windows, share inside, worst error over δr, or why it was refused); ends
        with a newline.
    """
    n = len(res["flights"])
    lines = [f"# {n} track{'s' if n != 1 else ''}, {res['windows']} losses of GNSS", ""]
    if res["worst"]:
        w = res["worst"]
        lines += [f"- windows inside the envelope: {_pct(res['inside_share'])}",
                  f"- worst window: {w['file']}, loss at {w['start_s']:.0f} s, "
                  f"{w['peak_ratio']:.3f} δr", ""]
    lines += ["| track | windows | inside | worst error / δr |", "|---|---|---|---|"]
    for r in res["flights"]:
        if "refused" in r:
            lines.append(f"| {r['file']} | refused: {r['refused']} | | |")
        else:
            lines.append(f"| {r['file']} | {len(r['windows'])} | {_pct(r['inside_share'])} | "
                         f"{r['worst']['peak_ratio']:.3f} |")
    return "\n".join(lines) + "\n"
