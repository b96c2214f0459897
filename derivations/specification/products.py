"""Real IMUs against the specification: load ``products.yml``, convert, judge.

Every figure in the file carries its source: the document (number, revision,
date), the page or table, the figure's **kind** and statistic, the found text
it was read from (``quote``) and ``checked: true``. A figure no found source
gives is not in the file; the book shows *not published* for it.

Like with like. A figure is filed under the table row it is compared with, and
its kind must be one that row limits (:data:`KINDS`): a deterministic row (a
constant error over the outage: drift, bias, scale factor, misalignment)
against a bias, repeatability, tolerance or scale-factor figure; a random row
(:mod:`derivations.specification.random_rows`) against an angle or velocity random walk (or
a noise density, which is the same quantity) or an in-run bias instability.
An in-run instability filed under the drift row is refused with a one-line
error that names the row to use.

The bounds: the single-error bounds (``spec.bound`` and
``random_rows.bound``: each error alone spending δr) and the allocated
bounds (the joint budget's, :func:`budget.bounds`, every row), both from
:func:`bounds`. A figure at or below the bound *meets* it, above it *fails*.
A bad file raises :class:`ProductError`, one line naming the product and field.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

import pint
import yaml

from ..theory import random_errors as RE
from . import random_rows as RR
from . import spec
from .params import ROOT, ParameterError, _to_unit, read_quantity, read_text, read_yaml

DEFAULT_FILE = ROOT / "products.yml"
BIB_FILE = ROOT / "book" / "references.bib"
GRADES = ("navigation", "tactical", "industrial", "consumer")
DETERMINISTIC_KEYS = spec.ROW_KEYS
RANDOM_KEYS = RE.ROW_KEYS
ROW_KEYS = DETERMINISTIC_KEYS + RANDOM_KEYS
NOT_PUBLISHED = "not published"
MEETS, FAILS = "meets", "fails"
NOT_STATED = "not stated in the found source"

_BIAS = ("bias, 1 sigma", "bias repeatability, turn-on to turn-on", "initial tolerance")
_SCALE = ("scale factor, 1 sigma", "scale factor accuracy", "initial tolerance")
_MIS = ("axis misalignment", "cross-axis sensitivity")
_INSTAB = ("in-run bias instability (Allan minimum)",)
_WALK = ("random walk", "noise density")
#: row -> the kinds of datasheet figure that are the quantity the row's bound limits
KINDS = {"gyro.drift": _BIAS, "accel.bias": _BIAS,
         "gyro.scale_factor": _SCALE, "accel.scale_factor": _SCALE,
         "gyro.misalignment": _MIS, "accel.misalignment": _MIS,
         "gyro.bias_instability": _INSTAB, "accel.bias_instability": _INSTAB,
         "gyro.arw": _WALK, "accel.vrw": _WALK}
STATISTICS = ("1 sigma", "typical", "maximum", "limit", "not stated")
SI_UNIT = {**spec.SI_UNIT, **{k: RE.ROWS[k][2] for k in RANDOM_KEYS}}
PRODUCT_FIELDS = {"name", "manufacturer", "grade", "grade_basis", "source", "document", "found_at",
                  "primary", "figures", "note"}
FIGURE_FIELDS = {"value", "kind", "statistic", "page", "quote", "checked", "note"}
DOCUMENT_FIELDS = ("number", "revision", "date", "title")


class ProductError(ValueError):
    """The products file is malformed; the message names product and field."""


@dataclass(frozen=True)
class Figure:
    key: str                    # table row
    value: float                # SI
    text: str                   # as written in the file
    kind: str                   # which datasheet figure this is
    statistic: str
    page: str
    quote: str
    note: str
    source: str                 # bibliography key

    @property
    def figure(self) -> str:    # the older name of ``kind``
        return self.kind


@dataclass(frozen=True)
class Product:
    name: str
    manufacturer: str
    grade: str
    grade_basis: str
    source: str
    document: dict
    found_at: str
    primary: bool
    figures: dict               # row key -> Figure (published rows only)


def _bib_keys(path=BIB_FILE) -> set:
    text = Path(path).read_text(encoding="utf-8")
    return set(re.findall(r"@\w+\{([^,\s]+),", text))


def convert(key: str, text: str, where: str) -> float:
    """A datasheet figure ``text`` for table row ``key``, in the row's SI unit.

    The parameter file's grammar and dimension rules (:func:`params.read_quantity`,
    ``params._to_unit``): an angle row needs an angle unit (``"0.1 Hz"`` is not a
    drift), a ratio row a ratio (``"30 deg"`` is not a scale factor).

    Parameters
    ----------
    key : str
        A table row, a key of :data:`SI_UNIT` (e.g. ``"gyro.drift"``, ``"accel.vrw"``).
    text : str
        The figure as the file writes it, in pint's spelling (e.g. ``"0.5 deg/hour"``,
        ``"60 ug0/Hz**0.5"``).
    where : str
        The place the error names, e.g. ``"<product>.figures.gyro.drift"``.

    Returns
    -------
    float
        The figure in the row's SI unit (:data:`SI_UNIT`: [rad/s] drift and gyro bias
        instability, [1] scale factors, [rad] misalignments, [m/s²] accel bias and bias
        instability, [rad/√s] angle random walk, [m/s/√s] velocity random walk), finite and
        non-negative.

    Raises
    ------
    ProductError
        One line naming ``where``: not a string, not one number and one unit, a unit of the
        wrong dimension, not finite, or negative.
    KeyError
        When ``key`` is not a key of :data:`SI_UNIT`.
    """
    unit = SI_UNIT[key]
    if not isinstance(text, str):
        raise ProductError(f"{where}: needs a value with a unit, e.g. \"1 {unit}\"; got {text!r}")
    q = read_quantity(text, where, unit, ProductError)
    target = "1" if unit == "1" else unit
    try:
        value = _to_unit(q, target, where, text)
    except ParameterError as exc:
        raise ProductError(str(exc)) from None
    if not math.isfinite(value) or value < 0:
        raise ProductError(f"{where}: {text!r} must be a finite, non-negative figure")
    return value


def _text(entry, field, where):
    v = entry.get(field)
    if not isinstance(v, str) or not v.strip():
        raise ProductError(f"{where}.{field}: missing (every figure needs its {field})")
    return v


def _figure(name, key, f, src):
    where = f"{name}.figures.{key}"
    if not isinstance(f, dict):
        raise ProductError(f"{where}: must be a mapping with value, kind, statistic, page, quote, checked")
    unknown = set(f) - FIGURE_FIELDS
    if unknown:
        raise ProductError(f"{where}.{sorted(unknown)[0]}: unknown field (allowed: {', '.join(sorted(FIGURE_FIELDS))})")
    if f.get("value") is None:
        raise ProductError(f"{where}.value: missing; a figure no source gives is left out of the file")
    kind = _text(f, "kind", where)
    if kind not in KINDS[key]:
        other = [k for k, kinds in KINDS.items() if kind in kinds]
        hint = f"; a {kind!r} figure belongs under {' or '.join(other)}" if other else ""
        raise ProductError(f"{where}.kind: {kind!r} is not the quantity the {key} bound limits "
                           f"(allowed: {'; '.join(KINDS[key])}){hint}")
    statistic = _text(f, "statistic", where)
    if statistic not in STATISTICS:
        raise ProductError(f"{where}.statistic: {statistic!r} is not allowed; use one of {', '.join(STATISTICS)}")
    page, quote = _text(f, "page", where), _text(f, "quote", where)
    if f.get("checked") is not True:
        raise ProductError(f"{where}.checked: must be true (a figure not read in its found source is left out)")
    note = f.get("note") or ""
    return Figure(key, convert(key, f["value"], where), f["value"], kind, statistic, page, quote, note, src)


def load(path=None, bib=BIB_FILE) -> list[Product]:
    """Read and validate the products file.

    Every product needs ``name``, ``manufacturer``, ``grade`` (:data:`GRADES`),
    ``grade_basis``, ``source`` (a key of the bibliography), ``document``
    (:data:`DOCUMENT_FIELDS`), ``found_at`` (an http(s) address), ``primary`` and
    ``figures``; every figure needs ``value``, ``kind`` (one the row limits,
    :data:`KINDS`), ``statistic`` (:data:`STATISTICS`), ``page``, ``quote`` and
    ``checked: true``. The file is read by the parameter file's strict reader.

    Parameters
    ----------
    path : str or os.PathLike or None
        The products file; None: ``products.yml`` at the repository root.
    bib : str or os.PathLike
        The BibTeX file whose keys a product's ``source`` must be (default
        ``book/references.bib``).

    Returns
    -------
    list of Product
        The products in file order; each ``figures`` maps a table row (in :data:`ROW_KEYS`
        order, published rows only) to its :class:`Figure`, ``value`` in the row's SI unit
        (:func:`convert`).

    Raises
    ------
    ProductError
        One line naming the product and field (or the file): unreadable, not valid YAML, a key
        given twice, no list ``products``, a product listed twice, a missing or unknown field, a
        grade not allowed, a source not in ``bib``, an unknown row, a figure of the wrong kind
        or statistic, not checked, or whose value cannot be read (:func:`convert`).
    OSError
        When ``bib`` cannot be read (not turned into a ProductError).
    """
    path = Path(path) if path is not None else DEFAULT_FILE
    # the parameter file's reader: a directory, a binary or unreadable file, duplicate
    # keys, aliases are one line each (a second ``value:`` must not win silently)
    text = read_text(path, "products file", ProductError)
    try:
        raw = read_yaml(text, f"products file {path}")
    except ParameterError as exc:
        raise ProductError(f"products file {path}: {exc}") from None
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
        for field in ("manufacturer", "grade", "grade_basis", "source", "document", "found_at",
                      "primary", "figures"):
            if field not in entry:
                raise ProductError(f"{name}.{field}: missing")
        unknown = set(entry) - PRODUCT_FIELDS
        if unknown:
            raise ProductError(f"{name}.{sorted(unknown)[0]}: unknown field")
        if entry["grade"] not in GRADES:
            raise ProductError(f"{name}.grade: {entry['grade']!r} is not allowed; use one of {', '.join(GRADES)}")
        if entry["source"] not in keys:
            raise ProductError(f"{name}.source: {entry['source']!r} is not a key of {Path(bib).name}")
        doc = entry["document"]
        if not isinstance(doc, dict):
            raise ProductError(f"{name}.document: must be a mapping with {', '.join(DOCUMENT_FIELDS)}")
        for field in DOCUMENT_FIELDS:
            if not isinstance(doc.get(field), str) or not doc[field].strip():
                raise ProductError(f"{name}.document.{field}: missing (write \"{NOT_STATED}\" if the source is silent)")
        if not isinstance(entry["found_at"], str) or not entry["found_at"].startswith(("http://", "https://")):
            raise ProductError(f"{name}.found_at: needs the address of the found source")
        if not isinstance(entry["primary"], bool):
            raise ProductError(f"{name}.primary: must be true or false")
        figs = entry["figures"]
        if not isinstance(figs, dict) or not figs:
            raise ProductError(f"{name}.figures: must be a mapping of table rows to figures")
        for k in figs:
            if k not in ROW_KEYS:
                raise ProductError(f"{name}.figures.{k}: unknown row (allowed: {', '.join(ROW_KEYS)})")
        figures = {k: _figure(name, k, figs[k], entry["source"]) for k in ROW_KEYS if k in figs}
        out.append(Product(name, entry["manufacturer"], entry["grade"], entry["grade_basis"], entry["source"],
                           dict(doc), entry["found_at"], entry["primary"], figures))
    return out


def bounds(p, method: str | None = None) -> tuple[dict, dict]:
    """The separate and the allocated bounds, SI, for every row a product is judged on.

    The one place the budget chapter's allocation is called: the lead may change
    its internals, its per-row ``bounds`` stay the allocated deterministic bounds.

    Parameters
    ----------
    p : Parameters
        The frozen parameter set (SI units).
    method : str or None
        The allocation, "equal" or "weighted"; None: ``p.allocation_method``.

    Returns
    -------
    tuple of (dict, dict)
        ``(separate, allocated)``, each ``{row: bound}``. ``separate``: the single-error
        bounds (each error alone spending δr) of the six deterministic rows
        (:data:`DETERMINISTIC_KEYS`, :func:`spec.bound` at ``p.horizon``: ``gyro.drift``
        [rad/s], scale factors [1], misalignments [rad], ``accel.bias`` [m/s²]; maxima, each
        axis, inf where the envelope does not excite the row) and of the four random rows
        (:data:`RANDOM_KEYS`, :func:`random_rows.bound` over the outage: ``gyro.arw`` [rad/√s],
        ``gyro.bias_instability`` [rad/s], ``accel.vrw`` [m/s/√s], ``accel.bias_instability``
        [m/s²]; 1σ of the process). ``allocated``: :func:`budget.bounds` (jointly sufficient),
        the same rows plus ``initial.heading`` [rad] and ``initial.velocity`` [m/s].

    Raises
    ------
    ParameterError
        As :func:`budget.bounds` (a bad method, or "weighted" without weights).
    """
    from . import budget
    separate = {k: spec.bound(k, p) for k in DETERMINISTIC_KEYS}
    separate.update({k: RR.bound(k, p) for k in RANDOM_KEYS})
    allocated = budget.bounds(p, method)
    return separate, allocated


def in_unit(key: str, value: float) -> tuple[float, str]:
    """An SI value of any row in its display (datasheet) unit.

    Parameters
    ----------
    key : str
        A row: deterministic (the keys of :data:`spec.SI_UNIT`, ``initial.*`` included) or
        random (:data:`RANDOM_KEYS`).
    value : float
        The value in the row's SI unit (:data:`SI_UNIT`).

    Returns
    -------
    tuple of (float, str)
        The number in the display unit and the unit's label: ``°/h`` (gyro drift, gyro bias
        instability), ``ppm`` (scale factors), ``″`` (misalignments), ``µg`` (accel bias,
        accel bias instability), ``°/√h`` (angle random walk), ``m/s/√h`` (velocity random
        walk), ``°`` (initial heading), ``m/s`` (initial velocity).

    Raises
    ------
    KeyError
        When ``key`` is not a row.
    """
    if key in RANDOM_KEYS:
        return RR.to_datasheet(key, value), RE.UNIT_LABEL[RE.ROWS[key][3]]
    return spec.in_unit(key, value)


def show(key: str, value: float | None) -> str:
    """A value in the row's display unit, three significant figures, no e-notation.

    Parameters
    ----------
    key : str
        A row (as :func:`in_unit`).
    value : float or None
        The value in the row's SI unit; None or NaN: not published. Must not be infinite.

    Returns
    -------
    str
        The number and the unit's label (e.g. ``"0.5 °/h"``; whole numbers from 1000 on), or
        :data:`NOT_PUBLISHED` for None or NaN.
    """
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return NOT_PUBLISHED
    v, u = in_unit(key, value)
    return f"{RR._fmt(v)} {u}"


def label(key: str) -> str:
    """The row's printed name: sensor, error and symbol.

    Parameters
    ----------
    key : str
        A row: deterministic (the keys of :data:`spec.LABEL`) or random (:data:`RANDOM_KEYS`).

    Returns
    -------
    str
        E.g. ``"gyro drift Δω"``, ``"accel velocity random walk N_a"``.

    Raises
    ------
    KeyError
        When ``key`` is not a row.
    """
    if key in RANDOM_KEYS:
        return f"{RE.ROWS[key][0]} {RE.ROWS[key][4]}"
    sensor, error = spec.LABEL[key]
    return f"{sensor} {error}"


def verdict(value: float | None, bound: float) -> str:
    """'meets' (value ≤ bound), 'fails', or 'not published' (value None).

    The figure is compared as published, whatever its statistic.

    Parameters
    ----------
    value : float or None
        The product's figure in the row's SI unit; None or NaN: not published.
    bound : float
        The row's bound in the same SI unit (inf: every figure meets it).

    Returns
    -------
    str
        :data:`MEETS`, :data:`FAILS` or :data:`NOT_PUBLISHED`.
    """
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return NOT_PUBLISHED
    return MEETS if value <= bound else FAILS


def assess(products, separate: dict, allocated: dict) -> pd.DataFrame:
    """One row per (product, table row): figure, bounds, verdicts (SI inside).

    Parameters
    ----------
    products : list of Product
        As :func:`load` returns them.
    separate : dict
        The single-error bounds by row, SI (the first dict of :func:`bounds`); every key of
        :data:`ROW_KEYS`.
    allocated : dict
        The allocated bounds by row, SI (the second dict of :func:`bounds`); every key of
        :data:`ROW_KEYS`.

    Returns
    -------
    pandas.DataFrame
        One row per product and table row (:data:`ROW_KEYS` order), columns ``product``
        ("manufacturer name"), ``grade``, ``row`` (the row key), ``value_si`` (the figure in the
        row's SI unit; None if not published), ``kind`` (:data:`NOT_PUBLISHED` if none),
        ``statistic``, ``note``, ``source`` (bibliography key), and ``separate`` and
        ``allocated``, the verdicts of :func:`verdict` against each bound.
    """
    import pandas as pd  # (imported here: a command that reads products needs none of it)
    rows = []
    for p in products:
        for k in ROW_KEYS:
            f = p.figures.get(k)
            value = f.value if f else None
            rows.append({"product": f"{p.manufacturer} {p.name}", "grade": p.grade, "row": k,
                         "value_si": value, "kind": f.kind if f else NOT_PUBLISHED,
                         "statistic": f.statistic if f else "", "note": f.note if f else "",
                         "source": p.source,
                         "separate": verdict(value, separate[k]),
                         "allocated": verdict(value, allocated[k])})
    return pd.DataFrame(rows)


def summary(df: pd.DataFrame, which: str, keys=ROW_KEYS) -> pd.DataFrame:
    """Product × row table of verdicts ('separate' or 'allocated'), with display values.

    Parameters
    ----------
    df : pandas.DataFrame
        The table of :func:`assess`.
    which : str
        The verdict column: ``"separate"`` or ``"allocated"``.
    keys : sequence of str
        The rows shown, as columns in this order; default every row, :data:`ROW_KEYS`.

    Returns
    -------
    pandas.DataFrame
        Indexed by product (in ``df`` order), columns ``keys``; each cell the figure in the
        row's display unit and its verdict (``"0.5 °/h: meets"``), or :data:`NOT_PUBLISHED`.
    """
    def cell(r):
        if r[which] == NOT_PUBLISHED:
            return NOT_PUBLISHED
        return f"{show(r['row'], r['value_si'])}: {r[which]}"
    d = df.assign(cell=df.apply(cell, axis=1))
    t = d.pivot(index="product", columns="row", values="cell")
    order = list(dict.fromkeys(df["product"]))
    return t.loc[order, list(keys)]


def overall(df: pd.DataFrame, which: str) -> pd.Series:
    """Per product: 'meets all published', 'fails N', with the count not published.

    Parameters
    ----------
    df : pandas.DataFrame
        The table of :func:`assess`.
    which : str
        The verdict column: ``"separate"`` or ``"allocated"``.

    Returns
    -------
    pandas.Series
        Named ``which``, indexed by product (in ``df`` order): ``"meets all published"`` or
        ``"fails N"`` (N rows fail), followed by ``" (M not published)"`` when M rows are not
        published.
    """
    import pandas as pd  # (imported here: a command that reads products needs none of it)
    out = {}
    for name, g in df.groupby("product", sort=False):
        n_fail = int((g[which] == FAILS).sum())
        n_np = int((g[which] == NOT_PUBLISHED).sum())
        verdict_ = f"fails {n_fail}" if n_fail else "meets all published"
        out[name] = f"{verdict_} ({n_np} not published)" if n_np else verdict_
    return pd.Series(out, name=which)


# pint's spelling of a datasheet unit -> the datasheet's own
_PRINTED = ((r"\*\*0\.5", "^0.5"), (r"\bug0\b", "µg"), (r"\bmg0\b", "mg"))


def printed(text: str) -> str:
    """A figure as the datasheet prints it, from the file's pint spelling.

    Parameters
    ----------
    text : str
        The figure as the products file writes it (e.g. ``"60 ug0/Hz**0.5"``).

    Returns
    -------
    str
        The same figure with ``X**0.5`` as ``√X`` (``^0.5`` after anything but a name),
        ``ug0`` as ``µg`` and ``mg0`` as ``mg``.

    Examples
    --------
    >>> printed("60 ug0/Hz**0.5"), printed("0.002 deg/hour**0.5")
    ('60 µg/√Hz', '0.002 deg/√hour')
    """
    text = re.sub(r"([A-Za-z]+)\*\*0\.5", r"√\1", text)
    for pattern, repl in _PRINTED:
        text = re.sub(pattern, repl, text)
    return text


def _document(p) -> str:
    doc = p.document
    said = [doc[k] for k in ("number", "revision", "date") if doc[k] != NOT_STATED]
    silent = [k for k in ("revision", "date") if doc[k] == NOT_STATED]
    return (f"{doc['title']}, {', '.join(said)}"
            + (f" ({' and '.join(silent)} not stated)" if silent else ""))


def products_table(products) -> pd.DataFrame:
    """Per product: grade and who assigns it, the document, and what the found text is.

    Parameters
    ----------
    products : list of Product
        As :func:`load` returns them.

    Returns
    -------
    pandas.DataFrame
        Indexed by product ("manufacturer name"), columns ``grade``, ``grade from`` (the
        file's ``grade_basis``), ``document`` (the title, then the number, revision and date
        the source states, naming those it does not) and ``found text`` (``"the document"``
        itself, or ``"a page quoting it"``).
    """
    import pandas as pd  # (imported here: a command that reads products needs none of it)
    return pd.DataFrame([{
        "product": f"{p.manufacturer} {p.name}", "grade": p.grade, "grade from": p.grade_basis,
        "document": _document(p),
        "found text": "the document" if p.primary else "a page quoting it",
    } for p in products]).set_index("product")


def figures_table(products) -> pd.DataFrame:
    """Every figure of every product, with its source details.

    Parameters
    ----------
    products : list of Product
        As :func:`load` returns them.

    Returns
    -------
    pandas.DataFrame
        Indexed by product ("manufacturer name"), one row per figure, columns ``row``
        (:func:`label`), ``value`` (in the row's display unit, :func:`show`), ``as printed``
        (:func:`printed`), ``kind (statistic)`` (the kind, with its statistic unless the kind
        names it), ``page`` and ``note`` (the file's note, ``"–"`` when none).
    """
    import pandas as pd  # (imported here: a command that reads products needs none of it)
    rows = []
    for p in products:
        for k, f in p.figures.items():
            kind = f.kind if f.statistic in f.kind else (
                f"{f.kind} (statistic not stated)" if f.statistic == "not stated"
                else f"{f.kind} ({f.statistic})")
            rows.append({"product": f"{p.manufacturer} {p.name}", "row": label(k), "value": show(k, f.value),
                         "as printed": printed(f.text), "kind (statistic)": kind,
                         "page": f.page, "note": f.note or "–"})
    return pd.DataFrame(rows).set_index("product")


def find(name: str, path=None) -> Product:
    """The product ``name`` of the products file.

    Parameters
    ----------
    name : str
        The product's name, or "manufacturer name".
    path : str or os.PathLike or None
        The products file; None: ``products.yml``.

    Returns
    -------
    Product
        The first product of that name (figures in SI units).

    Raises
    ------
    ProductError
        ``--product: ...`` naming the allowed products when none has that name; or as
        :func:`load`.
    """
    items = load(path)
    for prod in items:
        if name in (prod.name, f"{prod.manufacturer} {prod.name}"):
            return prod
    allowed = ", ".join(pr.name for pr in items)
    raise ProductError(f"--product: {name!r} is not in the products file; use one of {allowed}")
