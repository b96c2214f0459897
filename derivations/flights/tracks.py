"""A recorded track, read: ADS-B in the ``traffic`` library's column convention.

:func:`read` gives a :class:`Track` from a file (CSV, JSON or JSON lines, each
gzipped or not; Parquet where pyarrow is installed) or from a ``traffic`` Flight
(any object with a ``.data`` DataFrame); :func:`from_frame` from a DataFrame;
:func:`samples` locates the OpenSky sample flights of ``traffic``'s wheel
without importing ``traffic``.

The columns: ``timestamp``, ``latitude`` [deg], ``longitude`` [deg],
``altitude`` [ft], ``groundspeed`` [kt], ``track`` [deg] and optionally
``vertical_rate`` [ft/min]; a column may name its own unit (``altitude [m]``,
``altitude (m)``: :data:`UNITS`). Timestamps are dates, or numbers: epoch
seconds, a JSON file's epoch milliseconds, or the unit the column names. A
:class:`Track` is SI: t [s] since its first sample, altitude [m], ground speed
[m/s], track [rad from north], vertical rate [m/s]; positions stay [deg]. Bad
input raises :class:`TrackError` (one line naming the file, column or row); a
sample with a missing value is kept and listed (:attr:`Track.incomplete`).

The method in detail: docs/modules/flights_tracks.md.
"""
from __future__ import annotations

import gzip
import io
import json
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

KT = 1852.0 / 3600.0                 # m/s per knot
FT = 0.3048                          # m per foot

#: the columns of the convention and their default unit
COLUMNS = {"timestamp": None, "latitude": "deg", "longitude": "deg", "altitude": "ft",
           "groundspeed": "kt", "track": "deg", "vertical_rate": "ft/min"}
REQUIRED = ("timestamp", "latitude", "longitude", "altitude", "groundspeed", "track")
#: the allowed units of each column: factor to SI (m, m/s, rad; timestamps: s)
UNITS = {
    "timestamp": {"s": 1.0, "ms": 1e-3, "us": 1e-6, "ns": 1e-9},
    "latitude": {"deg": 1.0},
    "longitude": {"deg": 1.0},
    "altitude": {"ft": FT, "m": 1.0, "km": 1000.0},
    "groundspeed": {"kt": KT, "m/s": 1.0, "km/h": 1 / 3.6},
    "track": {"deg": np.pi / 180, "rad": 1.0},
    "vertical_rate": {"ft/min": FT / 60, "m/s": 1.0},
}
SUFFIXES = (".csv", ".json", ".jsonl", ".parquet")


class TrackError(ValueError):
    """The input is not a track of the convention (one line: file, column or row)."""


@dataclass
class Track:
    """A track in SI: times [s] since its first sample, positions [deg], altitude [m],
    ground speed [m/s], track [rad from north], vertical rate [m/s]."""

    name: str
    source: str
    t: np.ndarray
    latitude: np.ndarray
    longitude: np.ndarray
    altitude: np.ndarray
    groundspeed: np.ndarray
    track: np.ndarray
    vertical_rate: np.ndarray
    rows: np.ndarray                     # the file's data row of each sample (1 = first)
    start: str = ""                      # the first sample's time (UTC, ISO; from dates or epoch numbers)
    incomplete: tuple = ()               # rows with a missing value (flagged by the motion)
    notes: tuple = ()                    # what the reader did (a derived vertical rate)
    kind: str = ""                       # the sample's kind (its folder), if any

    def __len__(self) -> int:
        return len(self.t)


def _split_name(col: str) -> tuple[str, str | None]:
    """``"altitude [m]"`` -> ``("altitude", "m")``; ``"altitude"`` -> ``("altitude", None)``."""
    m = re.fullmatch(r"\s*([A-Za-z_]+)\s*(?:[\[(]\s*([^\])]*?)\s*[\])])?\s*", str(col))
    if not m:
        return str(col).strip(), None
    return m.group(1).strip().lower(), m.group(2)


def _open_text(path: Path) -> str:
    raw = path.read_bytes()
    if raw[:2] == b"\x1f\x8b":
        try:
            raw = gzip.decompress(raw)
        except (OSError, EOFError) as exc:
            raise TrackError(f"{path}: not a readable gzip file ({exc})") from None
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError:
        raise TrackError(f"{path}: not a text track (CSV or JSON, UTF-8, gzipped or not)") from None


def _kind_of(path: Path) -> str:
    """The file's format from its name, a ``.gz`` taken off."""
    name = path.name.lower()
    if name.endswith(".gz"):
        name = name[:-3]
    for suf in SUFFIXES:
        if name.endswith(suf):
            return suf[1:]
    raise TrackError(f"{path}: not a track file (allowed: "
                     f"{', '.join(s + '[.gz]' for s in SUFFIXES)})")


def read_frame(path) -> tuple[pd.DataFrame, str]:
    """The file as a DataFrame (nothing converted yet) and its format.

    Parameters
    ----------
    path : str or os.PathLike
        The track file: ``.csv``, ``.json`` (records, a ``{"data": records}`` object,
        or one record a line), ``.jsonl`` or ``.parquet``, each optionally ``.gz``
        (a gzipped file is recognised by its content). Text must be UTF-8.

    Returns
    -------
    tuple of (pandas.DataFrame, str)
        The file's rows and columns as read (no column checked, no unit converted),
        and its format from the name: ``"csv"``, ``"json"``, ``"jsonl"`` or
        ``"parquet"`` (it decides the unit of numeric timestamps in
        :func:`from_frame`).

    Raises
    ------
    TrackError
        One line naming the file: no such file, a name without a track suffix,
        Parquet without pyarrow (or unreadable), a broken gzip, not UTF-8 text, or
        not readable as its format (the command line's exit 2).
    """
    path = Path(path)
    if not path.is_file():
        raise TrackError(f"{path}: no such file")
    kind = _kind_of(path)
    if kind == "parquet":
        try:
            import pyarrow  # noqa: F401
        except ImportError:
            raise TrackError(f"{path}: Parquet needs pyarrow, which this environment does not "
                             "install; give the track as CSV or JSON") from None
        try:
            return pd.read_parquet(path), kind
        except Exception as exc:       # pyarrow's own errors: one line
            raise TrackError(f"{path}: not a readable Parquet file ({type(exc).__name__})") from None
    text = _open_text(path)
    try:
        if kind == "csv":
            df = pd.read_csv(io.StringIO(text))
        elif kind == "jsonl" or (text.lstrip()[:1] == "{" and "\n{" in text.strip()):
            df = pd.DataFrame([json.loads(line) for line in text.splitlines() if line.strip()])
        else:
            data = json.loads(text)
            if isinstance(data, dict):
                data = data.get("data", data)
            df = pd.DataFrame(data)
    except (ValueError, pd.errors.ParserError, TypeError) as exc:
        first = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise TrackError(f"{path}: not a readable {kind.upper()} track ({first})") from None
    return df, kind


def _timestamps(col: pd.Series, unit: str | None, fmt: str, where: str) -> tuple[np.ndarray, str]:
    """Seconds since the epoch of every sample, and the first one as ISO text (UTC)."""
    if unit is not None and unit not in UNITS["timestamp"]:
        raise TrackError(f"{where}: unit {unit!r} of column timestamp is not allowed; use "
                         f"{', '.join(UNITS['timestamp'])}, or dates")
    if pd.api.types.is_datetime64_any_dtype(col):
        ts = pd.to_datetime(col, utc=True)
    elif pd.api.types.is_numeric_dtype(col):
        scale = UNITS["timestamp"][unit] if unit else (1e-3 if fmt in ("json", "jsonl") else 1.0)
        secs = col.to_numpy(dtype=float) * scale
        bad = np.nonzero(~np.isfinite(secs))[0]
        if bad.size:
            raise TrackError(f"{where}: row {bad[0] + 1}: timestamp is missing")
        ts = pd.to_datetime(secs, unit="s", utc=True)
    else:
        try:
            ts = pd.to_datetime(col, utc=True, format="mixed")
        except (ValueError, TypeError):
            for i, v in enumerate(col):
                try:
                    pd.to_datetime(v, utc=True)
                except (ValueError, TypeError):
                    raise TrackError(f"{where}: row {i + 1}: timestamp {str(v)[:40]!r} is not a date") from None
            raise TrackError(f"{where}: column timestamp is not dates") from None
    ts = pd.DatetimeIndex(ts)
    if ts.isna().any():
        i = int(np.argmax(ts.isna()))
        raise TrackError(f"{where}: row {i + 1}: timestamp is missing")
    secs = (ts - pd.Timestamp("1970-01-01", tz="UTC")) / pd.Timedelta(seconds=1)
    return np.asarray(secs, dtype=float), ts[0].isoformat()


def from_frame(df: pd.DataFrame, where: str, fmt: str = "csv", name: str | None = None,
               kind: str = "") -> Track:
    """A :class:`Track` from a DataFrame of the convention, checked and converted to SI.

    Parameters
    ----------
    df : pandas.DataFrame
        One row per sample; the columns of :data:`COLUMNS`, each named bare (its
        default unit: ``altitude`` [ft], ``groundspeed`` [kt], ``track`` [deg],
        ``vertical_rate`` [ft/min], ``latitude``/``longitude`` [deg]) or with its
        unit (``altitude [m]``, ``altitude (m)``; allowed: :data:`UNITS`). Other
        columns are ignored, but a ``flight_id`` or ``icao24`` column must hold one
        value. ``vertical_rate`` is optional; the others are required.
    where : str
        The source, for the messages and :attr:`Track.source` (a file's path, or a
        flight's label); the default name is its file name up to the first dot.
    fmt : str
        The format the frame came from (``"csv"``, ``"json"``, ``"jsonl"``,
        ``"parquet"``, ``"frame"``): numeric timestamps without a named unit are
        epoch milliseconds for ``"json"`` and ``"jsonl"``, epoch seconds otherwise.
    name : str or None
        The track's name; None: from ``where``.
    kind : str
        The sample's kind (its folder among ``traffic``'s samples), ``""`` if none.

    Returns
    -------
    Track
        ``t`` [s] since the first sample (increasing), ``latitude`` [deg] in
        [-90, 90], ``longitude`` [deg] in [-180, 360], ``altitude`` [m],
        ``groundspeed`` [m/s], ``track`` [rad from north], ``vertical_rate`` [m/s]
        (the altitude's derivative when the column is absent, said in ``notes``);
        NaN where a value is missing, those rows listed in ``incomplete`` (data row
        numbers, 1 = first); ``rows`` the data row of each sample; ``start`` the first
        sample's time (UTC, ISO).

    Raises
    ------
    TrackError
        One line naming ``where`` and the column or row: no columns, a required
        column missing or a column given twice, no rows, several aircraft, a unit
        not allowed, a timestamp missing, not a date, repeated or earlier than the
        one before, a value that is not a number, a latitude or longitude out of its
        range, or no row with every value (the command line's exit 2).
    """
    if not isinstance(df, pd.DataFrame) or df.shape[1] == 0:
        raise TrackError(f"{where}: not a track (no columns)")
    cols = {}
    for c in df.columns:
        base, unit = _split_name(c)
        if base in COLUMNS:
            if base in cols:
                raise TrackError(f"{where}: column {base} given twice ({cols[base][0]!r} and {c!r})")
            cols[base] = (c, unit)
    missing = [c for c in REQUIRED if c not in cols]
    if missing:
        raise TrackError(f"{where}: not a track: column {missing[0]} is missing (the convention: "
                         f"{', '.join(REQUIRED)}, and optionally vertical_rate)")
    if len(df) == 0:
        raise TrackError(f"{where}: the track has no rows")
    for ident in ("flight_id", "icao24"):
        if ident in df.columns:
            n = df[ident].nunique(dropna=True)
            if n > 1:
                raise TrackError(f"{where}: column {ident}: {n} aircraft in one track; give one "
                                 "flight per file")
    t_abs, start = _timestamps(df[cols["timestamp"][0]], cols["timestamp"][1], fmt, where)
    dt = np.diff(t_abs)
    bad = np.nonzero(dt <= 0)[0]
    if bad.size:
        i = int(bad[0])
        what = "repeats the timestamp of" if dt[i] == 0 else "is earlier than"
        raise TrackError(f"{where}: row {i + 2}: timestamp {what} row {i + 1} "
                         "(timestamps must increase)")
    out = {}
    for base in COLUMNS:
        if base == "timestamp" or base not in cols:
            continue
        col, unit = cols[base]
        unit = unit if unit is not None else COLUMNS[base]
        if unit not in UNITS[base]:
            raise TrackError(f"{where}: column {col!r}: unit {unit!r} is not allowed; use "
                             f"{', '.join(UNITS[base])}")
        values = pd.to_numeric(df[col], errors="coerce")
        text_bad = values.isna() & df[col].notna()
        if text_bad.any():
            i = int(np.argmax(text_bad.to_numpy()))
            raise TrackError(f"{where}: row {i + 1}: column {col!r}: {str(df[col].iloc[i])[:30]!r} "
                             "is not a number")
        out[base] = values.to_numpy(dtype=float) * UNITS[base][unit]
    notes = []
    if "vertical_rate" not in out:
        alt = out["altitude"]
        ok = np.isfinite(alt)
        vr = np.full(len(alt), np.nan)
        if ok.sum() >= 2:
            vr[ok] = np.gradient(alt[ok], t_abs[ok])
        out["vertical_rate"] = vr
        notes.append("no vertical_rate column: the vertical rate is the altitude's derivative")
    for base, lo, hi in (("latitude", -90.0, 90.0), ("longitude", -180.0, 360.0)):
        v = out[base]
        off = np.nonzero(np.isfinite(v) & ((v < lo) | (v > hi)))[0]
        if off.size:
            raise TrackError(f"{where}: row {off[0] + 1}: {base} {v[off[0]]:g} is outside "
                             f"[{lo:g}, {hi:g}] deg")
    need = ("latitude", "longitude", "altitude", "groundspeed", "track")
    finite = np.all([np.isfinite(out[k]) for k in need], axis=0)
    incomplete = tuple(int(i) + 1 for i in np.nonzero(~finite)[0])
    if finite.sum() == 0:
        raise TrackError(f"{where}: no row has every value of {', '.join(need)}")
    return Track(name or Path(where).name.split(".")[0], where, t_abs - t_abs[0],
                 out["latitude"], out["longitude"], out["altitude"], out["groundspeed"],
                 out["track"], out["vertical_rate"], np.arange(1, len(df) + 1), start,
                 incomplete, tuple(notes), kind)


def read(source, name: str | None = None, kind: str = "") -> Track:
    """A track from a file (:func:`read_frame`) or from an object with a ``.data``
    DataFrame (a ``traffic`` Flight), checked and in SI (:func:`from_frame`).

    Parameters
    ----------
    source : str, os.PathLike or object
        The track file (CSV, JSON, JSON lines, each gzipped or not; Parquet with
        pyarrow), or an object whose ``.data`` is a DataFrame of the convention.
    name : str or None
        The track's name; None: the file's name up to its first dot, or the object's
        ``flight_id``, else ``callsign``, else ``"flight"``.
    kind : str
        The sample's kind; ``""``: the file's folder when it lies in
        ``samples/<kind>/``, else none.

    Returns
    -------
    Track
        The track in SI (see :func:`from_frame`).

    Raises
    ------
    TrackError
        The file or the frame is not a track of the convention (one line naming the
        file and the column or row; the command line's exit 2).
    """
    data = getattr(source, "data", None)
    if isinstance(data, pd.DataFrame):
        label = name or str(getattr(source, "flight_id", None) or getattr(source, "callsign", None)
                            or "flight")
        return from_frame(data, label, "frame", label, kind)
    path = Path(source)
    df, fmt = read_frame(path)
    if not kind and path.parent.name and path.parent.parent.name == "samples":
        kind = path.parent.name
    return from_frame(df, str(path), fmt, name, kind)


# --------------------------------------------------------------------------
# traffic's sample flights, located without importing traffic
# --------------------------------------------------------------------------

#: the sample folders that are not flights of one aircraft (many aircraft, or on the ground)
NOT_FLIGHTS = ("collections", "onground", "airspaces", "dump1090", "readsb", "rs1090")


def samples_folder() -> Path | None:
    """``traffic/data/samples`` of the installed ``traffic`` distribution, found from its
    metadata: ``traffic`` itself is not imported.

    Returns
    -------
    pathlib.Path or None
        The samples folder; None when ``traffic`` is not installed or its wheel holds
        no such folder.
    """
    from importlib import metadata
    try:
        dist = metadata.distribution("traffic")
    except metadata.PackageNotFoundError:
        return None
    folder = Path(dist.locate_file("traffic/data/samples"))
    return folder if folder.is_dir() else None


def samples(kinds=None) -> dict:
    """The sample flights of ``traffic``'s wheel (one aircraft each), located without
    importing ``traffic``.

    The folders of :data:`NOT_FLIGHTS` (many aircraft, or on the ground) are left out.

    Parameters
    ----------
    kinds : collection of str or None
        The kinds (folder names, e.g. ``"calibration"``) to keep; None: every kind.

    Returns
    -------
    dict
        ``{name: (kind, path)}``: the file's name without ``.json.gz``, its folder,
        and its :class:`pathlib.Path`, sorted by kind and name; empty if ``traffic``'s
        wheel is not installed.
    """
    folder = samples_folder()
    if folder is None:
        return {}
    out = {}
    for path in sorted(folder.glob("*/*.json.gz")):
        kind = path.parent.name
        if kind in NOT_FLIGHTS or (kinds is not None and kind not in kinds):
            continue
        out[path.name[: -len(".json.gz")]] = (kind, path)
    return dict(sorted(out.items(), key=lambda kv: (kv[1][0], kv[0])))


@dataclass
class Refused:
    """A sample file the reader refused, and why (shown, never skipped silently)."""

    name: str
    kind: str
    reason: str
    extra: dict = field(default_factory=dict)
