"""Real IMUs against the specification: load ``products.yml``, convert, judge.

Each product's datasheet figures are read with pint, converted to the SI unit
of the matching table row (rad/s, plain ratio, rad, m/s², ratio, rad) and
compared with the book's bounds: the separate bounds (``spec.bound``, each
error alone spending δr) and the recommended allocated bounds
(:func:`derivations.budget.allocation`, all six together). A figure at or
below the bound *meets* it, above it *fails*, and a figure the datasheet does
not publish is *not published*. A bad file raises :class:`ProductError`, one
line naming the product and the field.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import pandas as pd
import pint
import yaml

from . import spec
from .params import ROOT, read_quantity

DEFAULT_FILE = ROOT / "products.yml"
BIB_FILE = ROOT / "book" / "references.bib"
GRADES = ("navigation", "tactical", "industrial", "consumer")
ROW_KEYS = spec.ROW_KEYS
NOT_PUBLISHED = "not published"
MEETS, FAILS = "meets", "fails"


class ProductError(ValueError):
    """The products file is malformed; the message names product and field."""


@dataclass(frozen=True)
class Figure:
    key: str                    # table row
    value: float | None         # SI, None = not published
    text: str | None            # as written in the file
    figure: str                 # which datasheet figure this is
    source: str                 # bibliography key


@dataclass(frozen=True)
class Product:
    name: str
    manufacturer: str
    grade: str
    source: str
    figures: dict               # row key -> Figure


def _bib_keys(path=BIB_FILE) -> set:
    import re
    text = Path(path).read_text(encoding="utf-8")
    return set(re.findall(r"@\w+\{([^,\s]+),", text))


def convert(key: str, text: str, where: str) -> float:
    """A datasheet figure ``text`` for table row ``key``, in the row's SI unit."""
    unit = spec.SI_UNIT[key]
    if not isinstance(text, str):
        raise ProductError(f"{where}: needs a value with a unit, e.g. \"1 {unit}\", or null; got {text!r}")
    q = read_quantity(text, where, unit, ProductError)
    target = "dimensionless" if unit in ("1", "rad") else unit
    try:
        value = float(q.to(target).magnitude)
    except pint.DimensionalityError:
        raise ProductError(f"{where}: {text!r} is not convertible to {unit}") from None
    if not math.isfinite(value) or value < 0:
        raise ProductError(f"{where}: {text!r} must be a finite, non-negative figure")
    return value


def load(path=None, bib=BIB_FILE) -> list[Product]:
    """Read and validate the products file (default ``products.yml``)."""
    path = Path(path) if path is not None else DEFAULT_FILE
    try:
        raw = yaml.safe_load(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ProductError(f"products file {path}: not found") from None
    except yaml.YAMLError:
        raise ProductError(f"products file {path}: not valid YAML") from None
    if not isinstance(raw, dict) or not isinstance(raw.get("products"), list):
        raise ProductError(f"products file {path}: needs a list 'products'")
    keys = _bib_keys(bib)
    out, names = [], set()
    for i, entry in enumerate(raw["products"]):
        if not isinstance(entry, dict):
            raise ProductError(f"products[{i}]: must be a mapping")
        name = entry.get("name")
        if not isinstance(name, str) or not name:
            raise ProductError(f"products[{i}].name: missing")
        if name in names:
            raise ProductError(f"{name}: listed twice")
        names.add(name)
        for field in ("manufacturer", "grade", "source", "figures"):
            if field not in entry:
                raise ProductError(f"{name}.{field}: missing")
        unknown = set(entry) - {"name", "manufacturer", "grade", "source", "figures", "note"}
        if unknown:
            raise ProductError(f"{name}.{sorted(unknown)[0]}: unknown field")
        if entry["grade"] not in GRADES:
            raise ProductError(f"{name}.grade: {entry['grade']!r} is not allowed; use one of {', '.join(GRADES)}")
        if entry["source"] not in keys:
            raise ProductError(f"{name}.source: {entry['source']!r} is not a key of {Path(bib).name}")
        figs = entry["figures"]
        if not isinstance(figs, dict):
            raise ProductError(f"{name}.figures: must be a mapping of the six table rows")
        for k in figs:
            if k not in ROW_KEYS:
                raise ProductError(f"{name}.figures.{k}: unknown row (allowed: {', '.join(ROW_KEYS)})")
        figures = {}
        for k in ROW_KEYS:
            where = f"{name}.figures.{k}"
            f = figs.get(k)
            if not isinstance(f, dict) or "value" not in f or not isinstance(f.get("figure"), str):
                raise ProductError(f"{where}: needs 'value' (with unit, or null) and 'figure' (which datasheet figure)")
            src = f.get("source", entry["source"])
            if src not in keys:
                raise ProductError(f"{where}.source: {src!r} is not a key of {Path(bib).name}")
            value = None if f["value"] is None else convert(k, f["value"], where)
            figures[k] = Figure(k, value, f["value"], f["figure"], src)
        out.append(Product(name, entry["manufacturer"], entry["grade"], entry["source"], figures))
    return out


def verdict(value: float | None, bound: float) -> str:
    """'meets' (value ≤ bound), 'fails', or 'not published' (value None)."""
    if value is None:
        return NOT_PUBLISHED
    return MEETS if value <= bound else FAILS


def assess(products, separate: dict, allocated: dict) -> pd.DataFrame:
    """One row per (product, table row): figure, bounds, verdicts (SI inside)."""
    rows = []
    for p in products:
        for k in ROW_KEYS:
            f = p.figures[k]
            rows.append({"product": f"{p.manufacturer} {p.name}", "grade": p.grade, "row": k,
                         "value_si": f.value, "figure": f.figure, "source": f.source,
                         "separate": verdict(f.value, separate[k]),
                         "allocated": verdict(f.value, allocated[k])})
    return pd.DataFrame(rows)


def summary(df: pd.DataFrame, which: str) -> pd.DataFrame:
    """Product × row table of verdicts ('separate' or 'allocated'), with display values."""
    def cell(r):
        if r["value_si"] is None or (isinstance(r["value_si"], float) and math.isnan(r["value_si"])):
            return NOT_PUBLISHED
        v, u = spec.in_unit(r["row"], r["value_si"])
        return f"{v:.3g} {u}: {r[which]}"
    d = df.assign(cell=df.apply(cell, axis=1))
    t = d.pivot(index="product", columns="row", values="cell")
    order = list(dict.fromkeys(df["product"]))
    return t.loc[order, list(ROW_KEYS)]


def overall(df: pd.DataFrame, which: str) -> pd.Series:
    """Per product: 'meets all published', 'fails N', with the count not published."""
    out = {}
    for name, g in df.groupby("product", sort=False):
        n_fail = int((g[which] == FAILS).sum())
        n_np = int((g[which] == NOT_PUBLISHED).sum())
        verdict_ = f"fails {n_fail}" if n_fail else "meets all published"
        out[name] = f"{verdict_} ({n_np} not published)" if n_np else verdict_
    return pd.Series(out, name=which)
