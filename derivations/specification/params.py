"""The parameter file: load, convert to SI with pint, validate.

One YAML file (``parameters.yml`` at the repository root, or the file named by
the environment variable ``DERIVATIONS_PARAMETERS``) feeds every number of the
book. Each value is a string with a unit; inside the code everything is SI
(m, s, rad, m/s, m/s²). A bad file raises :class:`ParameterError`, whose
message is one line naming the field and its allowed range.

The reader is strict on purpose:

* a quantity is **one number and one unit** (``"2 nmi"``, ``"1.5e-3 deg/s"``):
  the number is read by a regular expression (bounded digits and exponent),
  only the unit text goes to pint, and nothing is evaluated — ``"10**400 m"``,
  ``"2,5 nmi"`` and ``"2 3 nmi"`` are errors, not numbers;
* the YAML is read with a safe loader that refuses duplicate keys, repeated
  sections, aliases (an anchor used again) and YAML 1.1 number surprises (``1:30`` is not 90,
  ``0x10`` is not 16);
* every field has a physical range (:data:`SPEC`, one :class:`Field` line per
  quantity field with its reason; :data:`CHOICES`, one :class:`Choice` line per
  field of a few allowed values; :func:`range_rows` gives the table the book
  and ``--help`` print);
* every field of ``requirement``, ``manoeuvres``, ``flight``, ``earth`` and
  ``tests`` is required, ``requirement.horizon`` included, and every field of
  ``aided`` when that section is given: nothing is filled in silently; only
  the optional ``allocation`` and ``random`` sections have defaults (method
  ``equal``; reading ``R95``, correlation times of 1 h).

The main entry points: :func:`load` (the file to a frozen :class:`Parameters`),
:func:`parse_quantity` and :func:`read_quantity` (one quantity), :func:`in_range`,
:func:`input_range` and :func:`range_rows` (the ranges), :func:`aided_layout`
(the aided pattern).
"""
from __future__ import annotations

import math
import os
import re
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import NamedTuple

import pint
import yaml

UREG = pint.UnitRegistry()
UREG.define("ppm = 1e-6 = _ = ppm")
#: standard gravity, for µg ("ug0"): 1 g0 = 9.80665 m/s² by definition
UREG.define("g0 = standard_gravity")
Q_ = UREG.Quantity

ROOT = Path(__file__).resolve().parents[2]
DEFAULT_FILE = ROOT / "parameters.yml"
ENV_VAR = "DERIVATIONS_PARAMETERS"
#: a parameter file larger than this is not a parameter file
MAX_FILE_BYTES = 1 << 20


class ParameterError(ValueError):
    """A parameter is missing, unknown, without a unit, or out of range."""

    def __init__(self, message):
        # one line, always: a value shown in a message cannot break it
        super().__init__(" ".join(str(message).split()))


# --------------------------------------------------------------------------
# the quantity grammar
# --------------------------------------------------------------------------

#: one decimal number: at most 30 digits, an exponent of at most 3 digits
_NUMBER = r"[-+]?(?:\d{1,30}(?:\.\d{0,30})?|\.\d{1,30})(?:[eE][-+]?\d{1,3})?"
#: one unit name (pint's names and symbols: nmi, deg, °, %, ug0, m/s^2 ...)
_NAME = r"[A-Za-z_µμ°%′″][A-Za-z0-9_µμ°%′″]*[²³]?"
_FACTOR = rf"{_NAME}(?:\s*(?:\^|\*\*)\s*[-+]?\d{{1,2}}(?:\.\d{{1,3}})?)?"
_UNIT = rf"{_FACTOR}(?:\s*[*/·]\s*{_FACTOR}|\s+{_FACTOR})*"
_QUANTITY = re.compile(rf"\s*(?P<number>{_NUMBER})\s*(?P<unit>{_UNIT})?\s*")
MAX_QUANTITY_CHARS = 80


def _shown(text, limit=40) -> str:
    """``text`` for a one-line message: repr, shortened."""
    s = repr(text)
    return s if len(s) <= limit else s[:limit - 4] + "...'"


def read_quantity(text: str, where: str, hint: str, error=None):
    """Read ``"2 nmi"``-style text as a pint quantity that carries a unit.

    The grammar is one decimal number (optional sign, decimal point and
    exponent; at most 30 digits before and after the point, an exponent of at
    most 3 digits) and one unit expression of pint unit names joined by ``*``,
    ``/``, ``·`` or a space, with small integer or decimal powers (``^2``,
    ``**2``). The number is parsed here; only the unit text is handed to pint
    (as a unit, never as an expression), so nothing is evaluated. Shared by the
    parameter file and the products file. The quantity is neither converted nor
    range-checked here (:func:`parse_quantity`, ``_to_unit``).

    Parameters
    ----------
    text : str
        The quantity as written, e.g. ``"2 nmi"``, ``"1.5e-3 deg/s"``; at most 80
        characters (:data:`MAX_QUANTITY_CHARS`).
    where : str
        The field named at the head of the one-line error, e.g. ``"requirement.delta_r"``.
    hint : str
        The unit the error suggests (e.g. ``"m"``, ``"deg or rad"``); its first word makes
        the example ``e.g. "1 m"``.
    error : type or None
        The exception class raised with the one-line message; None: :class:`ParameterError`
        (the products file passes its ``ProductError``).

    Returns
    -------
    pint.Quantity
        The number (finite) in the unit as written: not converted to SI.

    Raises
    ------
    ParameterError
        (or ``error``) When ``text`` is not a string, is longer than 80 characters, is not one
        number and one unit (a comma, two numbers, an expression), is not finite, has no unit,
        or has a unit pint does not know.
    """
    error = error or ParameterError
    example = f'e.g. "1 {hint.split()[0]}"'
    if not isinstance(text, str):
        raise error(f"{where}: needs a value with a unit, {example}; got {_shown(text)}")
    if len(text) > MAX_QUANTITY_CHARS:
        raise error(f"{where}: {_shown(text)} is too long for a quantity "
                    f"(at most {MAX_QUANTITY_CHARS} characters)")
    m = _QUANTITY.fullmatch(text)
    if m is None:
        why = ("; use a decimal point, not a comma" if "," in text else
               "; write one number and one unit, nothing else")
        raise error(f"{where}: cannot read {_shown(text)} as a quantity{why} ({example})")
    number = float(m["number"])
    if not math.isfinite(number):
        raise error(f"{where}: {_shown(text)} is not a finite number")
    if m["unit"] is None:
        raise error(f"{where}: {_shown(text)} has no unit; give it in {hint}")
    try:
        units = UREG.parse_units(m["unit"].strip())
    except Exception:
        raise error(f"{where}: {_shown(m['unit'].strip())} is not a unit pint knows "
                    f"(in {_shown(text)}); give it in {hint}") from None
    return Q_(number, units)


def _angle_power(units) -> float:
    """The net power of angle in a pint unit: 1 for deg/s, 2 for deg**2, 0 for m."""
    total = 0.0
    for name, power in units._units.items():
        base = Q_(1.0, name).to_base_units().units
        total += power * dict(base._units).get("radian", 0.0)
    return total


# --------------------------------------------------------------------------
# the fields and their physical ranges: one line per field
# --------------------------------------------------------------------------

class Field(NamedTuple):
    """One parameter: where it lives, its SI unit and its physical range.

    ``lo`` and ``hi`` are quantity strings (the range as a reader sees it;
    :func:`bounds_si` converts them with the same reader as the file);
    ``lo_incl``/``hi_incl`` say whether the ends are allowed; ``signed``
    fields may take either sign (the range is of the magnitude, zero is
    excluded); ``reason`` is the one-line why.
    """

    section: str
    unit: str
    lo: str
    hi: str
    reason: str
    lo_incl: bool = True
    hi_incl: bool = True
    signed: bool = False
    #: a range text of its own (legacy entries); empty: made from lo, hi
    text: str = ""

    @property
    def range_text(self) -> str:
        if self.text:
            return self.text
        lo = self.lo + ("" if self.lo_incl else " (excluded)")
        hi = self.hi + ("" if self.hi_incl else " (excluded)")
        text = f"{lo} to {hi}"
        return text + " in magnitude, either sign" if self.signed else text


SPEC = {
    "delta_r": Field("requirement", "m", "1 m", "100 km",
                     "a positive length; up to 100 km, dr/R stays small and the linear "
                     "small-error model holds"),
    "outage": Field("requirement", "s", "10 s", "45 min",
                    "shorter gaps need no inertial requirement (the drift bound grows as "
                    "1/t^3); beyond 45 min the one-channel model leaves out enough (the "
                    "Earth rate turning the attitude error) that the strapdown simulation "
                    "exceeds the drift bound by more than the 3 % margin"),
    "bank": Field("manoeuvres", "rad", "1 deg", "80 deg",
                  "a coordinated level turn up to a fighter's load factor 1/cos(bank); "
                  "below 1 deg a 180 deg turn lasts hours"),
    "turn_angle": Field("manoeuvres", "rad", "1 deg", "360 deg",
                        "a heading change of at most one full turn; the sign gives the side",
                        signed=True),
    "delta_v": Field("manoeuvres", "m/s", "1 m/s", "700 m/s",
                     "a speed change within the speed range; the sign gives speed-up or slow-down",
                     signed=True),
    "roll_rate": Field("manoeuvres", "rad/s", "1 deg/s", "60 deg/s",
                       "from a gentle airliner roll to an aerobatic one; at least 1 deg/s keeps "
                       "the roll-in short"),
    "acceleration": Field("manoeuvres", "m/s^2", "0.1 m/s^2", "30 m/s^2",
                          "a longitudinal acceleration up to 3 g; at least 0.1 m/s^2 keeps the "
                          "speed change short"),
    "speed": Field("flight", "m/s", "30 m/s", "700 m/s",
                   "the largest true airspeed of the envelope, from a light aircraft's "
                   "approach to supersonic flight"),
    "speed_min": Field("flight", "m/s", "30 m/s", "700 m/s",
                       "the smallest true airspeed of the envelope; at most flight.speed"),
    "margin": Field("requirement", "1", "3 %", "50 %",
                    "the stated margin between the linear model and the single-error bound: "
                    "what the linear model leaves out reaches a few per cent of the allowed error in "
                    "the strapdown simulation within these ranges, so a smaller margin "
                    "would publish bounds the simulation refuses (in the paper's worst "
                    "reading, at the Schuler peak long after a short outage, it can "
                    "exceed 3 %: the command then refuses to print and names the row)"),
    "altitude": Field("flight", "m", "-500 m", "30 km",
                      "from the Dead Sea shore to the ceiling of high-altitude aircraft"),
    "latitude": Field("flight", "rad", "-80 deg", "80 deg",
                      "the simulation's north-east-down mechanisation degenerates at the poles "
                      "(longitude rate ~ 1/cos(latitude))"),
    "radius": Field("earth", "m", "6300 km", "6400 km",
                    "an Earth radius, around WGS84's radii of curvature: the simulation "
                    "flies the WGS84 Earth"),
    "gravity": Field("earth", "m/s^2", "9.6 m/s^2", "9.9 m/s^2",
                     "Earth's gravity from the equator to the poles, sea level to 30 km: the "
                     "simulation flies the WGS84 Earth"),
}
HORIZONS = ("worst", "outage")


class Choice(NamedTuple):
    """A field that takes one of a few values (not a quantity); required too."""

    section: str
    values: tuple
    reason: str


#: the non-quantity fields: one line per field (a new one also needs its
#: attribute in :class:`Parameters`)
CHOICES = {
    "horizon": Choice("requirement", HORIZONS,
                      "which time the manoeuvre bounds are taken at: the Schuler peak after "
                      "the manoeuvre, or the outage time"),
    "turns": Choice("manoeuvres", (1, 2, 3),
                    "how many turns one outage may contain (the envelope search grows with it)"),
    "reversals": Choice("manoeuvres", (True, False),
                        "whether a turn may be followed by one in the opposite direction (an S-turn)"),
    "speed_changes": Choice("manoeuvres", (0, 1, 2), "how many speed changes one outage may contain"),
    "delta_v_sign": Choice("manoeuvres", ("both", "increase", "decrease"),
                           "which signs a speed change may take"),
}
SECTIONS = {"requirement", "manoeuvres", "flight", "earth"}
#: the optional ``allocation`` section (error-budget allocation, chapter 9)
OPTIONAL_SECTIONS = {"allocation", "random", "aided", "tests"}
ALLOCATION_METHODS = ("equal", "weighted")
#: the weights of ``allocation.weights``: the relative cost of tightening each
#: deterministic figure, the errors left at the loss (requirements on the aided
#: solution), and the four random rows together ("random")
ALLOCATION_KEYS = ("gyro.drift", "gyro.scale_factor", "gyro.misalignment",
                   "accel.bias", "accel.scale_factor", "accel.misalignment",
                   "initial.heading", "initial.velocity", "random")


def _field(name) -> Field:
    """SPEC[name] as a :class:`Field` (a legacy 4-tuple entry is wrapped)."""
    entry = SPEC[name]
    if isinstance(entry, Field):
        return entry
    section, unit, _ok, rng = entry          # (section, unit, check, range text)
    return Field(section, unit, "", "", "", text=rng)


_BOUNDS_CACHE: dict = {}


def bounds_si(name) -> tuple[float, float]:
    """The field's physical range (lo, hi) in its SI unit, read from the :data:`SPEC` strings.

    The ends are read by the file's own reader (:func:`read_quantity`, ``_to_unit``)
    and cached. Whether each end is allowed is the field's ``lo_incl``/``hi_incl``;
    a signed field's range is of the magnitude (:func:`in_range`).

    Parameters
    ----------
    name : str
        A key of :data:`SPEC` (the field's name without its section, e.g. ``"delta_r"``).

    Returns
    -------
    tuple of float
        ``(lo, hi)`` in the field's SI unit (:attr:`Field.unit`: [m], [s], [rad], [m/s],
        [rad/s], [m/s²], or [1] for a ratio).

    Raises
    ------
    KeyError
        When ``name`` is not a key of :data:`SPEC`.
    """
    f = _field(name)
    if name not in _BOUNDS_CACHE:
        _BOUNDS_CACHE[name] = tuple(
            _to_unit(read_quantity(t, f"SPEC[{name!r}]", f.unit), f.unit, name, t)
            for t in (f.lo, f.hi))
    return _BOUNDS_CACHE[name]


def in_range(name, value: float) -> bool:
    """Whether an SI ``value`` lies inside the field's physical range.

    A signed field (:attr:`Field.signed`) is judged by its magnitude and refuses
    zero; an excluded end (``lo_incl``/``hi_incl`` False) is outside; a value that
    is not finite is outside. A legacy 4-tuple entry of :data:`SPEC` uses its own check.

    Parameters
    ----------
    name : str
        A key of :data:`SPEC`.
    value : float
        The value in the field's SI unit ([m], [s], [rad], [m/s], [rad/s], [m/s²], or [1]
        for a ratio); either sign for a signed field.

    Returns
    -------
    bool
        True when the value is inside the range.
    """
    entry = SPEC[name]
    if not isinstance(entry, Field):        # legacy entry: its own check
        return bool(entry[2](value))
    f = entry
    if not math.isfinite(value):
        return False
    lo, hi = bounds_si(name)
    x = abs(value) if f.signed else value
    if f.signed and value == 0:
        return False
    above = x >= lo if f.lo_incl else x > lo
    below = x <= hi if f.hi_incl else x < hi
    return above and below


def input_range(field: str) -> dict:
    """The allowed range of a parameter, SI, from :data:`SPEC` (what the calculator checks).

    Parameters
    ----------
    field : str
        A key of :data:`SPEC` (e.g. ``"outage"``).

    Returns
    -------
    dict
        ``lo``, ``hi`` (float): the range's ends in the field's SI unit, converted by the
        parameter reader itself (:func:`bounds_si`); ``lo_open``, ``hi_open`` (bool): whether
        each end is excluded; ``magnitude`` (bool): whether the range is of the magnitude (a
        signed field, either sign); ``nonzero`` (bool): whether zero is excluded (a signed
        field); ``text`` (str): the range as the parameter file's error states it.

    Raises
    ------
    KeyError
        When ``field`` is not a key of :data:`SPEC`.
    """
    f = SPEC[field]
    lo, hi = bounds_si(field)
    return {"lo": float(lo), "hi": float(hi), "lo_open": not f.lo_incl, "hi_open": not f.hi_incl,
            "magnitude": bool(f.signed), "nonzero": bool(f.signed), "text": f.range_text}


def range_rows() -> list[dict]:
    """One row per field of the parameter file: field, SI unit, allowed range, reason (for tables).

    In this order: the quantity fields of :data:`SPEC`, the choices of
    :data:`CHOICES`, the ``random`` correlation times (:data:`RANDOM_SPEC`),
    ``requirement.statistic`` and ``requirement.reserve``, the ``tests`` fields
    (:data:`TESTS_SPEC`) and the ``aided`` fields (:func:`aided_range_rows`). The
    book's range table and ``--help`` (:func:`range_text`) print them.

    Returns
    -------
    list of dict
        Each ``{"field", "SI unit", "allowed", "why"}``, all str: ``section.name``; the SI unit
        the code holds the field in (``"m"``, ``"rad/s"``, ``"1"`` for a ratio, ``"K"`` for a
        temperature, ``"-"`` for a choice); the allowed range or values as the file writes
        them; the one-line reason.
    """
    rows = []
    for name in SPEC:
        f = _field(name)
        rows.append({"field": f"{f.section}.{name}", "SI unit": f.unit,
                     "allowed": f.range_text, "why": f.reason})
    for name, c in CHOICES.items():
        rows.append({"field": f"{c.section}.{name}", "SI unit": "-",
                     "allowed": " or ".join(_choice_text(v) for v in c.values), "why": c.reason})
    for name, f in RANDOM_SPEC.items():
        rows.append({"field": f"{f.section}.{name}", "SI unit": f.unit, "allowed": f.range_text,
                     "why": f.reason})
    rows.append({"field": "requirement.statistic", "SI unit": "-",
                 "allowed": " or ".join(STATISTICS), "why": STATISTIC_REASON})
    rows.append({"field": "requirement.reserve", "SI unit": "1", "allowed": RESERVE_TEXT,
                 "why": RESERVE_REASON})
    for name, f in TESTS_SPEC.items():
        rows.append({"field": f"tests.{name}", "SI unit": f.unit, "allowed": f.range_text,
                     "why": f.reason})
    return rows + aided_range_rows()


def range_text(width: int = 100) -> str:
    """The range table of :func:`range_rows` as plain text (``--help``).

    Two lines per field: the field and its allowed range in aligned columns, then
    its reason, indented.

    Parameters
    ----------
    width : int
        The intended line width [characters]; not used (the lines are not wrapped).

    Returns
    -------
    str
        The table, lines joined by newlines (no final newline).
    """
    rows = range_rows()
    w1 = max(len(r["field"]) for r in rows)
    w2 = max(len(r["allowed"]) for r in rows)
    lines = []
    for r in rows:
        lines.append(f"  {r['field']:<{w1}}  {r['allowed']:<{w2}}")
        lines.append(f"  {'':<{w1}}    {r['why']}")
    return "\n".join(lines)


@dataclass(frozen=True)
class Parameters:
    """All parameters in SI units (m, s, rad, m/s, m/s²)."""

    delta_r: float
    outage: float
    bank: float
    turn_angle: float
    delta_v: float
    roll_rate: float
    acceleration: float
    speed: float
    altitude: float
    latitude: float
    radius: float
    gravity: float
    speed_min: float
    margin: float
    turns: int
    speed_changes: int
    reversals: bool
    delta_v_sign: str
    horizon: str = "worst"
    source: str = ""
    #: error-budget allocation: "equal" or "weighted" (optional section)
    allocation_method: str = "equal"
    #: ((row key, weight), ...) in ALLOCATION_KEYS order; () if not given
    allocation_weights: tuple = ()
    #: random errors (optional section ``random``, chapter "Random errors")
    random_reading: str = "R95"
    random_tau_gyro: float = 3600.0
    random_tau_accel: float = 3600.0
    #: the aided phase before the loss (optional section ``aided``): an :class:`Aided`
    aided: "Aided | None" = None
    #: the unit's statistic (``requirement.statistic``, required in the file):
    #: "bound" (the paper's reading) or "probability" (every error a random variable)
    statistic: str = "bound"
    #: the reserve (``requirement.reserve``, required in the file): the part of δr
    #: kept for what the model does not hold, besides the model margin
    reserve: float = 0.0
    #: the conditions and test parameters (section ``tests``, required in the file):
    #: ((field, SI value), ...) in TESTS_SPEC order; () only for a Parameters built in code
    tests: tuple = ()

    @property
    def schuler_period(self) -> float:
        """T_S = 2π·sqrt(R/g) in seconds."""
        return 2 * math.pi * math.sqrt(self.radius / self.gravity)

    def with_overrides(self, **values) -> "Parameters":
        """A copy with some fields replaced; values are quantity strings or SI floats.

        Each value is checked like the file's: unit, finite, inside the
        field's range (:data:`SPEC`).
        """
        new = {}
        for key, value in values.items():
            if value is None:
                continue
            if key in CHOICES:
                new[key] = _choice(key, value)
                continue
            if key == "allocation_method":
                new[key] = _allocation_method(value, "allocation.method")
                if new[key] == "weighted" and not self.allocation_weights:
                    raise ParameterError("allocation.weights: missing (the weighted allocation needs "
                                         f"a weight for each of {', '.join(ALLOCATION_KEYS)})")
                continue
            if key == "allocation_weights":
                new[key] = _allocation_weights(value)
                continue
            if key in STATISTIC_FIELDS:
                new[key] = _statistic_field(key, value)
                continue
            if key not in SPEC:
                raise ParameterError(f"{key}: unknown parameter (allowed: {', '.join(SPEC)})")
            if isinstance(value, str):
                si = parse_quantity(key, value)
            elif isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ParameterError(f"{_where(key)}: {_shown(value)} is neither a quantity "
                                     f"string nor a number in {_field(key).unit}")
            else:
                si = float(value)
            _check(key, si, value)
            new[key] = si
        return replace(self, **new)

    def as_dict(self) -> dict:
        return asdict(self)


def _where(field) -> str:
    return f"{_field(field).section}.{field}"


def _to_unit(q, unit, field, text) -> float:
    """A pint quantity in ``unit`` (SI), refusing ratios for angles and the like."""
    where = _where(field) if field in SPEC else field
    hint = "deg or rad" if unit == "rad" else unit
    # pint counts rad as dimensionless: a bare ratio (%, ppm) would pass as an
    # angle, an angle as a ratio; an angle must carry an angle unit and only
    # angle-bearing fields may have one
    wants_angle = 1.0 if "rad" in unit else 0.0
    if unit == "1":
        # a ratio (%, ppm): dimensionless and no angle in it
        if not q.dimensionless or _angle_power(q.units) != 0.0:
            raise ParameterError(f"{where}: {_shown(text)} is not a ratio; give it in % or ppm")
        return float(q.to("dimensionless").magnitude)
    if (q.dimensionless and unit != "rad") or (unit == "rad" and q.unitless) \
            or _angle_power(q.units) != wants_angle:
        if unit == "rad" and q.unitless and str(q.units) != "dimensionless":
            raise ParameterError(f"{where}: {_shown(text)} is a ratio, not an angle; give it in {hint}")
        if q.unitless or (q.dimensionless and unit != "rad"):
            raise ParameterError(f"{where}: {_shown(text)} has no unit; give it in {hint}")
        raise ParameterError(f"{where}: {_shown(text)} is not convertible to {unit}")
    try:
        value = float(q.to(unit).magnitude)
    except pint.DimensionalityError:
        raise ParameterError(f"{where}: {_shown(text)} is not convertible to {unit}") from None
    if not math.isfinite(value):
        raise ParameterError(f"{where}: {_shown(text)} is not a finite number")
    return value


def parse_quantity(field: str, text) -> float:
    """Parse ``"2 nmi"``-style text for ``field`` and return its SI magnitude.

    The text is read by :func:`read_quantity` and converted to the field's SI unit:
    an angle field needs an angle unit, a ratio field a ratio (% or ppm), and no
    other field may carry an angle. The range is not checked here (:func:`in_range`;
    :func:`load` and :meth:`Parameters.with_overrides` check it).

    Parameters
    ----------
    field : str
        A key of :data:`SPEC` (e.g. ``"delta_r"``); the error names it with its section.
    text : str
        The quantity as written, e.g. ``"2 nmi"``; a YAML 1.1 number (``1:30``, ``0x10``, as
        :func:`read_yaml` returns it) is refused.

    Returns
    -------
    float
        The value in the field's SI unit ([m], [s], [rad], [m/s], [rad/s], [m/s²], or [1] for
        a ratio), finite.

    Raises
    ------
    ParameterError
        One line naming ``section.field``: a YAML 1.1 number, not one number and one unit, no
        unit, or a unit not convertible to the field's.
    KeyError
        When ``field`` is not a key of :data:`SPEC`.
    """
    f = _field(field)
    where = _where(field)
    if isinstance(text, _YamlNumber):
        raise ParameterError(f"{where}: {text!s} is read by YAML 1.1 as the number "
                             f"{text.value:g} ({text.kind}), not a quantity; "
                             f"write a quoted value with a unit, e.g. \"1 {f.unit}\"")
    q = read_quantity(text, where, "deg or rad" if f.unit == "rad" else f.unit)
    return _to_unit(q, f.unit, field, text)


def _check(field, value, text=None):
    if not in_range(field, value):
        f = _field(field)
        shown = (_shown(text) if isinstance(text, str) else f"{100 * value:g} %" if f.unit == "1"
                 else f"{value:g} {f.unit}")
        raise ParameterError(f"{_where(field)}: {shown} is out of range; allowed {f.range_text}"
                             + (f" ({f.reason})" if f.reason else ""))


def _choice_text(v) -> str:
    return str(v).lower() if isinstance(v, bool) else str(v)


def _choice(name, value):
    """A :data:`CHOICES` field's value, checked (no coercion: True is not "true")."""
    c = CHOICES[name]
    for v in c.values:
        if type(value) is type(v) and value == v:
            return v
    raise ParameterError(f"{c.section}.{name}: {_shown(value)} is not allowed; use one of "
                         f"{', '.join(_choice_text(v) for v in c.values)}")


def _horizon(value, where):
    if isinstance(value, str) and value in HORIZONS:
        return value
    raise ParameterError(f"{where}: {_shown(value)} is not allowed; use one of {', '.join(HORIZONS)}")


def _allocation_method(value, where):
    if isinstance(value, str) and value in ALLOCATION_METHODS:
        return value
    raise ParameterError(f"{where}: {_shown(value)} is not allowed; use one of "
                         f"{', '.join(ALLOCATION_METHODS)}")


def _allocation_weights(body) -> tuple:
    """Validate ``allocation.weights``: every key of ALLOCATION_KEYS, positive finite numbers."""
    where = "allocation.weights"
    if not isinstance(body, dict):
        raise ParameterError(f"{where}: must be a mapping of {', '.join(ALLOCATION_KEYS)} to weights")
    for key in body:
        if key not in ALLOCATION_KEYS:
            raise ParameterError(f"{where}.{key}: unknown row (allowed: {', '.join(ALLOCATION_KEYS)})")
    out = []
    for key in ALLOCATION_KEYS:
        if key not in body:
            raise ParameterError(f"{where}.{key}: missing (weights need every one of "
                                 f"{', '.join(ALLOCATION_KEYS)})")
        w = body[key]
        if isinstance(w, (bool, str)) or not isinstance(w, (int, float)) \
                or not math.isfinite(w) or not 0 < w <= 1e6:
            raise ParameterError(f"{where}.{key}: {_shown(w)} is not allowed; a weight is a "
                                 "positive number up to 1e6")
        out.append((key, float(w)))
    return tuple(out)


def _allocation(body) -> dict:
    if not isinstance(body, dict):
        raise ParameterError("allocation: must be a mapping with method and weights")
    for key in body:
        if key not in ("method", "weights"):
            raise ParameterError(f"allocation.{key}: unknown field (allowed: method, weights)")
    method = _allocation_method(body.get("method", "equal"), "allocation.method")
    weights = _allocation_weights(body["weights"]) if body.get("weights") is not None else ()
    if method == "weighted" and not weights:
        raise ParameterError("allocation.weights: missing (the weighted allocation needs "
                             f"a weight for each of {', '.join(ALLOCATION_KEYS)})")
    return {"allocation_method": method, "allocation_weights": weights}


# --------------------------------------------------------------------------
# the YAML reader
# --------------------------------------------------------------------------

class _YamlNumber(str):
    """A plain scalar YAML 1.1 would read as a surprising number (1:30, 0x10)."""

    def __new__(cls, text, value, kind):
        obj = super().__new__(cls, text)
        obj.value, obj.kind = value, kind
        return obj


_PLAIN_INT = re.compile(r"[-+]?(?:0|[1-9][0-9]*)")
_PLAIN_FLOAT = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")
_INT_TAG = "tag:yaml.org,2002:int"
_FLOAT_TAG = "tag:yaml.org,2002:float"


class StrictLoader(yaml.SafeLoader):
    """PyYAML's safe loader, stricter: see :func:`read_yaml`."""


def _construct_number(loader, node):
    text = node.value
    plain = _PLAIN_INT if node.tag == _INT_TAG else _PLAIN_FLOAT
    base = (yaml.SafeLoader.construct_yaml_int if node.tag == _INT_TAG
            else yaml.SafeLoader.construct_yaml_float)
    value = base(loader, node)
    if plain.fullmatch(text):
        return value
    if ":" in text:
        kind = "sexagesimal"
    elif re.match(r"[-+]?0x", text, re.I):
        kind = "hexadecimal"
    elif re.match(r"[-+]?0b", text, re.I):
        kind = "binary"
    elif re.match(r"[-+]?0o?[0-7]", text, re.I):
        kind = "octal"
    elif "_" in text:
        kind = "digits with underscores"
    else:
        kind = "special float"
    return _YamlNumber(text, float(value), kind)


StrictLoader.add_constructor(_INT_TAG, _construct_number)
StrictLoader.add_constructor(_FLOAT_TAG, _construct_number)


def _walk(node, path, seen, where):
    """Refuse duplicate keys, non-name keys and aliases in a composed YAML tree."""
    if id(node) in seen:
        raise ParameterError(f"{'.'.join(path) or where}: anchors and aliases are not "
                             "allowed in a parameter file")
    seen.add(id(node))
    if isinstance(node, yaml.MappingNode):
        lines = {}
        for key_node, value_node in node.value:
            if not isinstance(key_node, yaml.ScalarNode) or key_node.tag != "tag:yaml.org,2002:str":
                raise ParameterError(f"{where}: line {key_node.start_mark.line + 1}: a key must "
                                     "be a plain name")
            key = key_node.value
            name = ".".join(path + (key,))
            if key in lines:
                raise ParameterError(f"{name}: given twice (lines {lines[key]} and "
                                     f"{key_node.start_mark.line + 1} of {where})")
            lines[key] = key_node.start_mark.line + 1
            _walk(value_node, path + (key,), seen, where)
    elif isinstance(node, yaml.SequenceNode):
        for i, item in enumerate(node.value):
            _walk(item, path + (str(i),), seen, where)


def read_yaml(text: str, where: str = "parameter file"):
    """Parse YAML text strictly (PyYAML's safe loader, stricter).

    Duplicate keys, repeated sections, aliases (a node reached twice) and keys that
    are not plain names are :class:`ParameterError`; YAML 1.1 sexagesimal, hex,
    octal, binary and underscored numbers and special floats come back as strings
    that :func:`parse_quantity` refuses naming the field. Shared by the parameter
    file and the products file.

    Parameters
    ----------
    text : str
        The YAML text (a single document).
    where : str
        The file named in the errors, e.g. ``"parameter file parameters.yml"``.

    Returns
    -------
    object
        The document as Python objects (a dict for a parameter file); None for an empty one.

    Raises
    ------
    ParameterError
        On a key given twice (naming both lines), an alias, or a key that is not a plain name
        (naming its line).
    yaml.YAMLError
        When the text is not valid YAML or holds more than one document (:func:`load` turns it
        into a ParameterError).
    """
    loader = StrictLoader(text)
    try:
        node = loader.get_single_node()
        if node is None:
            return None
        _walk(node, (), set(), where)
        return loader.construct_document(node)
    finally:
        loader.dispose()
# --- the optional ``random`` section (random errors, issue 12) --------------
RANDOM_READINGS = ("R95", "CEP", "1sigma-per-axis")
RANDOM_FIELDS = ("probability_reading", "gyro_correlation_time", "accel_correlation_time")
#: the correlation times' range (the optional ``random`` section; listed with SPEC's)
RANDOM_SPEC = {
    name: Field("random", "s", "10 s", "100 hour",
                "a Gauss-Markov bias that decorrelates faster than 10 s is white noise over an "
                "outage (the angle or velocity random walk row); one that lasts longer than "
                "100 h is a constant bias over any outage (the drift or bias row)")
    for name in ("gyro_correlation_time", "accel_correlation_time")}


def _random(body) -> dict:
    """Parse ``random``: the 2-D probability reading and the Gauss–Markov τ_c."""
    if not isinstance(body, dict):
        raise ParameterError(f"random: must be a mapping of fields ({', '.join(RANDOM_FIELDS)})")
    for key in body:
        if key == "deterministic_share":
            raise ParameterError("random.deterministic_share: no longer a parameter; the split of δr "
                                 "between the deterministic and the random errors is chosen by the "
                                 "joint allocation (chapter \"Error budget\"); remove the line")
        if key not in RANDOM_FIELDS:
            raise ParameterError(f"random.{key}: unknown field (allowed: {', '.join(RANDOM_FIELDS)})")
    out = {}
    if "probability_reading" in body:
        r = body["probability_reading"]
        if r not in RANDOM_READINGS:
            raise ParameterError(f"random.probability_reading: {r!r} is not allowed; use one of "
                                 f"{', '.join(RANDOM_READINGS)}")
        out["random_reading"] = r
    for key, field in (("gyro_correlation_time", "random_tau_gyro"),
                       ("accel_correlation_time", "random_tau_accel")):
        if key in body:
            text, where = body[key], f"random.{key}"
            if not isinstance(text, str):
                raise ParameterError(f"{where}: needs a value with a unit, e.g. \"1 hour\", got {text!r}")
            q = read_quantity(text, where, "s")
            try:
                v = float(q.to("s").magnitude)
            except pint.DimensionalityError:
                raise ParameterError(f"{where}: {text!r} is not convertible to s") from None
            f = RANDOM_SPEC[key]
            lo, hi = (float(read_quantity(x, where, "s").to("s").magnitude) for x in (f.lo, f.hi))
            if not (math.isfinite(v) and lo <= v <= hi):
                raise ParameterError(f"{where}: {_shown(text)} is out of range; allowed "
                                     f"{f.range_text} ({f.reason})")
            out[field] = v
    return out


def parameter_file() -> Path:
    """The parameter file in force: ``$DERIVATIONS_PARAMETERS`` or ``parameters.yml``.

    Returns
    -------
    pathlib.Path
        The environment variable's path when it is set and not empty, else
        ``parameters.yml`` at the repository root; not checked to exist (:func:`load` does).
    """
    return Path(os.environ.get(ENV_VAR) or DEFAULT_FILE)


def read_text(path, what: str = "parameter file", error=None) -> str:
    """The UTF-8 text of a small regular file; every failure is one line.

    Parameters
    ----------
    path : str or os.PathLike
        The file; an empty path is refused.
    what : str
        What the file is, at the head of the error (``"parameter file"``, ``"products file"``).
    error : type or None
        The exception class raised with the one-line message; None: :class:`ParameterError`.

    Returns
    -------
    str
        The file's text, decoded as UTF-8.

    Raises
    ------
    ParameterError
        (or ``error``) When the path is empty or not valid, is a directory, does not exist, is
        not a regular file, is larger than 1 MiB (:data:`MAX_FILE_BYTES`), cannot be read,
        holds a NUL byte (a binary file) or is not UTF-8.
    """
    error = error or ParameterError
    if str(path) == "":
        raise error(f"{what}: the path is empty")
    path = Path(path)
    shown = str(path)
    try:
        if path.is_dir():
            raise error(f"{what} {shown}: is a directory, not a file")
        if not path.exists():
            raise error(f"{what} {shown}: not found")
        if not path.is_file():
            raise error(f"{what} {shown}: not a regular file")
        if path.stat().st_size > MAX_FILE_BYTES:
            raise error(f"{what} {shown}: larger than {MAX_FILE_BYTES // 1024} KiB, "
                        "not a parameter file")
        data = path.read_bytes()
    except PermissionError:
        raise error(f"{what} {shown}: cannot be read (permission denied)") from None
    except OSError as exc:
        raise error(f"{what} {shown}: cannot be read ({exc.strerror or type(exc).__name__})") from None
    except ValueError as exc:          # e.g. an embedded NUL in the path
        if isinstance(exc, error):
            raise
        raise error(f"{what} {shown!r}: not a valid path") from None
    if b"\x00" in data:
        raise error(f"{what} {shown}: a binary file, not YAML text")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise error(f"{what} {shown}: not UTF-8 text (byte {exc.start})") from None


def load(path=None) -> Parameters:
    """Load and validate a parameter file.

    Every field of the sections ``requirement``, ``manoeuvres``, ``flight``,
    ``earth`` and ``tests`` is required and checked against its range or values
    (:data:`SPEC`, :data:`CHOICES`, ``requirement.statistic`` and
    ``requirement.reserve``, :data:`TESTS_SPEC`); the optional sections are parsed
    when given (``aided``: every field required; ``allocation`` and ``random``:
    what is left out takes its default, method ``equal``, reading ``R95``,
    correlation times 1 h). Then the envelope's relations (:func:`check_envelope`)
    and, with an ``aided`` section, the aided pattern (:func:`aided_layout`) are checked.

    Parameters
    ----------
    path : str or os.PathLike or None
        The file; None: :func:`parameter_file` (``$DERIVATIONS_PARAMETERS`` or
        ``parameters.yml``); an empty string is refused.

    Returns
    -------
    Parameters
        The frozen parameter set in SI units ([m], [s], [rad], [m/s], [rad/s], [m/s²]; ratios
        as fractions; the ``tests`` temperatures in [K]), ``source`` the path read.

    Raises
    ------
    ParameterError
        One line naming the file or ``section.field``: the file cannot be read
        (:func:`read_text`), is not valid YAML or is nested too deeply, is empty or not a
        mapping; an unknown section or field, a missing field, a value without a unit, of the
        wrong dimension or out of range; fields that contradict each other
        (:func:`check_envelope`, :func:`aided_layout`).
    """
    path = Path(path) if path not in (None, "") else (parameter_file() if path is None else "")
    text = read_text(path)
    try:
        raw = read_yaml(text, f"parameter file {path}")
    except yaml.YAMLError as exc:
        line = getattr(getattr(exc, "problem_mark", None), "line", None)
        where = f" (line {line + 1})" if line is not None else ""
        raise ParameterError(f"parameter file {path}: not valid YAML{where}") from None
    except RecursionError:
        raise ParameterError(f"parameter file {path}: nested too deeply") from None
    if raw is None:
        raise ParameterError(f"parameter file {path}: is empty")
    if not isinstance(raw, dict):
        raise ParameterError(f"parameter file {path}: must be a mapping of sections "
                             f"{', '.join(sorted(SECTIONS))}")
    for section in raw:
        if section not in SECTIONS | OPTIONAL_SECTIONS:
            raise ParameterError(f"{section}: unknown section (allowed: "
                                 f"{', '.join(sorted(SECTIONS | OPTIONAL_SECTIONS))})")
    values, choices = {}, {}
    allocation = _allocation(raw["allocation"]) if "allocation" in raw else {}
    random_ = _random(raw["random"]) if "random" in raw else {}
    aided_ = _aided(raw["aided"]) if "aided" in raw else {}
    if "tests" not in raw:
        raise ParameterError(f"tests: missing section (the conditions of the limits and the test "
                             f"methods' parameters: {', '.join(TESTS_SPEC)})")
    tests_ = {"tests": _tests(raw["tests"])}
    for section, body in raw.items():
        if section in OPTIONAL_SECTIONS:
            continue
        if not isinstance(body, dict):
            raise ParameterError(f"{section}: must be a mapping of fields")
        for key, text in body.items():
            if section == "requirement" and key in STATISTIC_FIELDS:
                choices[STATISTIC_FIELDS[key]] = _statistic_field(key, text)
                continue
            if key in CHOICES and CHOICES[key].section == section:
                choices[key] = _choice(key, text)
                continue
            if key not in SPEC or _field(key).section != section:
                allowed = [k for k in SPEC if _field(k).section == section]
                allowed += [k for k, c in CHOICES.items() if c.section == section]
                allowed += list(STATISTIC_FIELDS) if section == "requirement" else []
                raise ParameterError(f"{section}.{key}: unknown field (allowed: {', '.join(allowed)})")
            values[key] = parse_quantity(key, text)
            _check(key, values[key], text)
    missing = [_where(k) for k in SPEC if k not in values]
    if missing:
        raise ParameterError(f"{missing[0]}: missing (every field of {', '.join(sorted(SECTIONS))} "
                             "is required)")
    for name, c in CHOICES.items():
        if name not in choices:
            raise ParameterError(f"{c.section}.{name}: missing (required: "
                                 f"{' or '.join(_choice_text(v) for v in c.values)}; "
                                 "no default is assumed)")
    for key in STATISTIC_FIELDS:
        if STATISTIC_FIELDS[key] not in choices:
            allowed = " or ".join(STATISTICS) if key == "statistic" else RESERVE_TEXT
            raise ParameterError(f"requirement.{key}: missing (required: {allowed}; "
                                 "no default is assumed)")
    p = Parameters(**values, **choices, source=str(path), **allocation, **random_, **aided_, **tests_)
    check_envelope(p)
    if p.aided is not None:
        aided_layout(p)                  # the aided pattern must be flyable
    return p


# --- the unit's statistic and the reserve (issue 36) -------------------------------
#: ``requirement.statistic``: how the unit's requirement is read (chapter "Error budget")
STATISTICS = ("probability", "bound")
STATISTIC_REASON = ("probability: the horizontal error of a unit drawn from the population is "
                    "within delta_r with the probability of random.probability_reading (every error "
                    "a random variable, combined by covariance); bound: every systematic error at "
                    "its limit with the worst signs, the random ones at that probability (the "
                    "paper's reading)")
#: ``requirement.reserve``: a ratio, 0 % to 30 % (with the margin's 50 % at most, 20 % of δr is left)
RESERVE_RANGE = (0.0, 0.30)
RESERVE_TEXT = "0 % to 30 %"
RESERVE_REASON = ("the part of delta_r kept for what the model does not hold (temperature, "
                  "ageing, unmodelled terms), besides the model margin; above 30 % the "
                  "specification spends more on what it does not know than on a sensor error")
#: file key -> Parameters attribute
STATISTIC_FIELDS = {"statistic": "statistic", "reserve": "reserve"}


def _statistic_field(key, value):
    """``requirement.statistic`` or ``requirement.reserve``, checked (one-line errors)."""
    where = f"requirement.{key}"
    if key == "statistic":
        if isinstance(value, str) and value in STATISTICS:
            return value
        raise ParameterError(f"{where}: {_shown(value)} is not allowed; use one of "
                             f"{', '.join(STATISTICS)}")
    if isinstance(value, _YamlNumber):
        raise ParameterError(f"{where}: {value!s} is read by YAML 1.1 as the number "
                             f"{value.value:g} ({value.kind}); write a ratio, e.g. \"10 %\"")
    if isinstance(value, str):
        q = read_quantity(value, where, "% or ppm")
        si = _to_unit(q, "1", where, value)
        shown = _shown(value)
    elif isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ParameterError(f"{where}: needs a ratio with a unit, e.g. \"10 %\"; got {_shown(value)}")
    else:
        si = float(value)
        shown = f"{100 * si:g} %"
    if not (math.isfinite(si) and RESERVE_RANGE[0] <= si <= RESERVE_RANGE[1]):
        raise ParameterError(f"{where}: {shown} is out of range; allowed {RESERVE_TEXT}")
    return si


# --- the section ``tests``: the limits' conditions and the test methods (issue 36) ----
TESTS_SPEC = {
    "temperature_low": Field("tests", "K", "-60 degC", "25 degC",
                             "the lowest operating temperature over which every limit holds "
                             "(a maximum is over it; a 1 sigma figure is tested at its ends)"),
    "temperature_high": Field("tests", "K", "25 degC", "125 degC",
                              "the highest operating temperature over which every limit holds"),
    "lifetime": Field("tests", "s", "1 year", "40 year",
                      "the service life over which a maximum holds (ageing)"),
    "confidence": Field("tests", "1", "50 %", "99.9 %",
                        "the confidence of an acceptance: a tested sigma or Allan deviation is "
                        "judged by its upper confidence limit at this level"),
    "resolution": Field("tests", "1", "5 %", "100 %",
                        "how far above the measured value that upper confidence limit may lie: "
                        "sets the number of turn-ons and the length of an Allan log"),
    "noise_share": Field("tests", "1", "1 %", "50 %",
                         "the part of a limit the sensor noise may leave in a static average: "
                         "sets the averaging time of each position of a static test"),
}


def _tests(body) -> tuple:
    """Parse ``tests``: every field required, each a quantity inside its range."""
    if not isinstance(body, dict):
        raise ParameterError(f"tests: must be a mapping of fields ({', '.join(TESTS_SPEC)})")
    for key in body:
        if key not in TESTS_SPEC:
            raise ParameterError(f"tests.{key}: unknown field (allowed: {', '.join(TESTS_SPEC)})")
    out = []
    for key, f in TESTS_SPEC.items():
        where = f"tests.{key}"
        if key not in body:
            raise ParameterError(f"{where}: missing (every field of the tests section is required; "
                                 "no default is assumed)")
        text = body[key]
        if not isinstance(text, str) or isinstance(text, _YamlNumber):
            raise ParameterError(f"{where}: needs a value with a unit, e.g. \"{f.lo}\"; got "
                                 f"{_shown(text)}")
        q = read_quantity(text, where, f.unit if f.unit != "K" else "degC")
        if f.unit == "1":
            si = _to_unit(q, "1", where, text)
        else:
            try:
                si = float(q.to(f.unit).magnitude)
            except pint.DimensionalityError:
                raise ParameterError(f"{where}: {_shown(text)} is not convertible to "
                                     f"{'degC' if f.unit == 'K' else f.unit}") from None
        lo, hi = (float(read_quantity(t, where, f.unit).to(f.unit).magnitude) if f.unit != "1"
                  else _to_unit(read_quantity(t, where, "%"), "1", where, t) for t in (f.lo, f.hi))
        if not (math.isfinite(si) and lo <= si <= hi):
            raise ParameterError(f"{where}: {_shown(text)} is out of range; allowed {f.range_text} "
                                 f"({f.reason})")
        out.append((key, si))
    d = dict(out)
    if d["temperature_low"] >= d["temperature_high"]:
        raise ParameterError("tests.temperature_low: must be below tests.temperature_high")
    return tuple(out)


def check_envelope(p: Parameters) -> None:
    """Check the relations between the envelope's fields (one line each).

    The largest turn must be flyable at the largest bank from the smallest speed
    (its roll-in and roll-out alone must not turn further), the smallest speed must
    not exceed the largest, and with speed changes the speed range must hold the
    speed change; otherwise the turn and speed fields would be silently ignored.

    Parameters
    ----------
    p : Parameters
        The frozen parameter set (SI units): ``turn_angle`` [rad] (its magnitude), ``bank``
        [rad], ``roll_rate`` [rad/s], ``speed_min`` and ``speed`` [m/s], ``delta_v`` [m/s] (its
        magnitude), ``gravity`` [m/s²], ``turns`` and ``speed_changes``.

    Raises
    ------
    ParameterError
        ``manoeuvres.turn_angle`` when |turn_angle| is below the heading change of the roll-in
        and roll-out at ``bank`` and ``roll_rate`` from ``speed_min``; ``flight.speed_min`` when
        it is above ``flight.speed``; ``manoeuvres.delta_v`` when ``speed_changes`` is not 0 and
        speed_min + |delta_v| exceeds speed (by more than 1e-9 m/s).
    """
    if p.turns:
        from ..simulation.trajectories import least_turn
        ramps = least_turn(p.bank, p.roll_rate, p.speed_min, p.gravity)   # a whole turn: both ramps
        if abs(p.turn_angle) < ramps:
            raise ParameterError(
                f"manoeuvres.turn_angle: a {math.degrees(abs(p.turn_angle)):g} deg turn cannot be flown at "
                f"bank {math.degrees(p.bank):g} deg and roll rate {math.degrees(p.roll_rate):g} deg/s from "
                f"{p.speed_min:g} m/s (roll-in and roll-out alone turn {math.degrees(ramps):.3g} deg); allowed "
                f"at least {math.degrees(ramps):.3g} deg, or a smaller bank, a faster roll or a higher flight.speed_min")
    if p.speed_min > p.speed:
        raise ParameterError(f"flight.speed_min: {p.speed_min:g} m/s is above flight.speed "
                             f"({p.speed:g} m/s, the largest airspeed); allowed up to flight.speed")
    if p.speed_changes and p.speed_min + abs(p.delta_v) > p.speed + 1e-9:
        raise ParameterError(f"manoeuvres.delta_v: a speed change of {abs(p.delta_v):g} m/s does not fit "
                             f"the speed range {p.speed_min:g} to {p.speed:g} m/s; allowed up to "
                             f"{p.speed - p.speed_min:g} m/s (or manoeuvres.speed_changes: 0)")


# --- the optional ``aided`` section: the aided phase before the loss (issue 24) ------
#: the quantity fields of ``aided``: one line per field, as :data:`SPEC`
AIDED_SPEC = {
    "duration": Field("aided", "s", "1 min", "4 hour",
                      "how long GNSS aids the navigator before the loss; the covariance "
                      "reaches its steady state within minutes to an hour"),
    "position_accuracy": Field("aided", "m", "0.01 m", "100 m",
                               "1 sigma per horizontal axis of a GNSS position fix, from RTK to a "
                               "degraded stand-alone fix"),
    "velocity_accuracy": Field("aided", "m/s", "0.001 m/s", "10 m/s",
                               "1 sigma per horizontal axis of a GNSS velocity, from carrier-phase "
                               "Doppler to a degraded receiver"),
    "update_rate": Field("aided", "1/s", "0.1 Hz", "10 Hz",
                         "how often GNSS fixes come (white, independent fixes); up to 10 Hz keeps "
                         "the covariance analysis and its Monte Carlo within minutes"),
    "turn_angle": Field("aided", "rad", "10 deg", "360 deg",
                        "heading change of each turn of the aided pattern (turns alternate in "
                        "direction); used when flown is turns"),
    "bank": Field("aided", "rad", "5 deg", "80 deg",
                  "bank of the aided pattern's coordinated turns; the turn must be flyable at "
                  "manoeuvres.roll_rate and flight.speed"),
    "turn_interval": Field("aided", "s", "10 s", "1 hour",
                           "straight flight before each turn of the aided pattern (and after the "
                           "last one)"),
    "initial_heading_accuracy": Field("aided", "rad", "0.01 deg", "30 deg",
                                      "1 sigma of the heading when aiding starts (a coarse "
                                      "alignment or a magnetic heading)"),
    "initial_tilt_accuracy": Field("aided", "rad", "0.001 deg", "10 deg",
                                   "1 sigma per axis of the tilt when aiding starts"),
}
AIDED_FLOWN = ("straight", "turns")
AIDED_LOSS = ("straight", "turn")
#: the non-quantity fields of ``aided``
AIDED_CHOICES = {
    "flown": Choice("aided", AIDED_FLOWN,
                    "what is flown while aided: straight level flight, or straight legs of "
                    "aided.turn_interval joined by turns of aided.turn_angle"),
    "loss": Choice("aided", AIDED_LOSS,
                   "where in a manoeuvre GNSS may be lost: in straight flight at the end of the "
                   "aided phase, or anywhere in its last turn (the worst point is taken; the "
                   "envelope then holds outages that start in that turn)"),
}


@dataclass(frozen=True)
class Aided:
    """The aided phase before the loss of GNSS (section ``aided``), SI units.

    The pattern flown (``flown = turns``): ``turn_interval`` of straight flight,
    a coordinated turn of ``turn_angle`` at ``bank`` (turns alternate in
    direction), and so on for ``duration``, ending with straight flight
    (``loss = straight``) or in a turn (``loss = turn``); see
    :func:`derivations.specification.aided.pattern`.
    """

    duration: float
    position_accuracy: float
    velocity_accuracy: float
    update_rate: float
    turn_angle: float
    bank: float
    turn_interval: float
    initial_heading_accuracy: float
    initial_tilt_accuracy: float
    flown: str
    loss: str

    def with_overrides(self, **values) -> "Aided":
        """A copy with some fields replaced (quantity strings, SI floats, or choices), checked."""
        new = {}
        for key, value in values.items():
            if value is None:
                continue
            if key in AIDED_CHOICES:
                new[key] = _aided_choice(key, value)
            elif key in AIDED_SPEC:
                new[key] = _aided_quantity(key, value)
            else:
                raise ParameterError(f"aided.{key}: unknown field (allowed: "
                                     f"{', '.join(list(AIDED_SPEC) + list(AIDED_CHOICES))})")
        return replace(self, **new)


def _aided_bounds(name) -> tuple[float, float]:
    f = AIDED_SPEC[name]
    return tuple(_to_unit(read_quantity(t, f"AIDED_SPEC[{name!r}]", f.unit), f.unit,
                          f"aided.{name}", t) for t in (f.lo, f.hi))


def _aided_quantity(name, value) -> float:
    """An ``aided`` quantity field: text with a unit (or an SI float), inside its range."""
    f = AIDED_SPEC[name]
    where = f"aided.{name}"
    if isinstance(value, _YamlNumber):
        raise ParameterError(f"{where}: {value!s} is read by YAML 1.1 as the number "
                             f"{value.value:g} ({value.kind}), not a quantity; write a quoted "
                             f"value with a unit, e.g. \"1 {f.unit}\"")
    if isinstance(value, str):
        hint = "deg or rad" if f.unit == "rad" else ("Hz" if f.unit == "1/s" else f.unit)
        si = _to_unit(read_quantity(value, where, hint), f.unit, where, value)
        shown = _shown(value)
    elif isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ParameterError(f"{where}: needs a value with a unit, e.g. \"1 {f.unit}\"; "
                             f"got {_shown(value)}")
    else:
        si = float(value)
        shown = f"{si:g} {f.unit}"
    lo, hi = _aided_bounds(name)
    if not (math.isfinite(si) and lo <= si <= hi):
        raise ParameterError(f"{where}: {shown} is out of range; allowed {f.range_text} ({f.reason})")
    return si


def _aided_choice(name, value):
    c = AIDED_CHOICES[name]
    if isinstance(value, str) and value in c.values:
        return value
    raise ParameterError(f"aided.{name}: {_shown(value)} is not allowed; use one of "
                         f"{', '.join(c.values)}")


def _aided(body) -> dict:
    """Parse the ``aided`` section: every field required when the section is given."""
    names = list(AIDED_SPEC) + list(AIDED_CHOICES)
    if not isinstance(body, dict):
        raise ParameterError(f"aided: must be a mapping of fields ({', '.join(names)})")
    for key in body:
        if key not in names:
            raise ParameterError(f"aided.{key}: unknown field (allowed: {', '.join(names)})")
    for key in names:
        if key not in body:
            raise ParameterError(f"aided.{key}: missing (every field of the aided section is "
                                 "required when the section is given; no default is assumed)")
    values = {k: _aided_quantity(k, body[k]) for k in AIDED_SPEC}
    values.update({k: _aided_choice(k, body[k]) for k in AIDED_CHOICES})
    return {"aided": Aided(**values)}


def aided_range_rows() -> list[dict]:
    """The ``aided`` fields as rows of :func:`range_rows`.

    Returns
    -------
    list of dict
        Each ``{"field", "SI unit", "allowed", "why"}`` (str): ``aided.name``; the SI unit of a
        quantity field (:data:`AIDED_SPEC`: ``"s"``, ``"m"``, ``"m/s"``, ``"1/s"``, ``"rad"``)
        or ``"-"`` for a choice (:data:`AIDED_CHOICES`); the allowed range or values; the reason.
    """
    rows = [{"field": f"aided.{n}", "SI unit": f.unit, "allowed": f.range_text, "why": f.reason}
            for n, f in AIDED_SPEC.items()]
    rows += [{"field": f"aided.{n}", "SI unit": "-", "allowed": " or ".join(c.values),
              "why": c.reason} for n, c in AIDED_CHOICES.items()]
    return rows


def require_aided(p: "Parameters") -> Aided:
    """The aided phase of ``p``; a one-line error when the file has no ``aided`` section.

    Parameters
    ----------
    p : Parameters
        The frozen parameter set (SI units).

    Returns
    -------
    Aided
        ``p.aided``, SI: ``duration`` and ``turn_interval`` [s]; ``position_accuracy`` [m] and
        ``velocity_accuracy`` [m/s], 1σ per horizontal axis; ``update_rate`` [1/s];
        ``turn_angle`` and ``bank`` [rad]; ``initial_heading_accuracy`` and
        ``initial_tilt_accuracy`` [rad], 1σ; ``flown`` and ``loss`` (str).

    Raises
    ------
    ParameterError
        When ``p`` has no ``aided`` section (naming ``p.source`` and the section's fields).
    """
    if getattr(p, "aided", None) is None:
        raise ParameterError(f"aided: missing section in {p.source or 'the parameter file'} (the "
                             "aided-phase analysis needs it; fields: "
                             f"{', '.join(list(AIDED_SPEC) + list(AIDED_CHOICES))})")
    return p.aided


def aided_layout(p: "Parameters") -> tuple[float, int, float]:
    """The aided pattern's layout: first straight leg, number of turns, turn duration.

    ``flown = straight``: one straight leg of ``duration`` (no turn). ``flown =
    turns``: straight legs of ``turn_interval`` joined by turns of ``turn_angle`` at
    ``bank`` (flown at ``manoeuvres.roll_rate`` and ``flight.speed``), the first leg
    taking what is left of ``duration`` (at least ``turn_interval``); the phase ends
    with a straight leg of ``turn_interval`` after the last turn (``loss = straight``)
    or with the last turn (``loss = turn``).

    Parameters
    ----------
    p : Parameters
        The frozen parameter set (SI units), with an ``aided`` section.

    Returns
    -------
    tuple of (float, int, float)
        ``(first, k, t_turn)``: the first straight leg [s]; the number of turns (0 for
        ``flown = straight``, else at least 1); the duration of one turn [s] (roll-in, held
        bank and roll-out; 0.0 without turns).

    Raises
    ------
    ParameterError
        One line: no ``aided`` section (:func:`require_aided`); ``aided.loss: turn`` with
        ``aided.flown: straight``; an ``aided.turn_angle`` below the heading change of the
        roll-in and roll-out; an ``aided.duration`` that holds no turn of the pattern.
    """
    a = require_aided(p)
    if a.flown == "straight":
        if a.loss == "turn":
            raise ParameterError("aided.loss: turn needs aided.flown: turns (a straight aided "
                                 "phase has no turn to lose GNSS in)")
        return a.duration, 0, 0.0
    from ..simulation.trajectories import least_turn, turn
    ramps = least_turn(a.bank, p.roll_rate, p.speed, p.gravity)        # a whole turn: both ramps
    if a.turn_angle < ramps:
        raise ParameterError(
            f"aided.turn_angle: a {math.degrees(a.turn_angle):g} deg turn cannot be flown at bank "
            f"{math.degrees(a.bank):g} deg and roll rate {math.degrees(p.roll_rate):g} deg/s from "
            f"{p.speed:g} m/s; allowed at least {math.degrees(ramps):.3g} deg")
    t_turn = float(turn(a.turn_angle, a.bank, p.roll_rate, p.speed, p.gravity).duration)
    cycle = a.turn_interval + t_turn
    if a.loss == "straight":
        k = int(math.floor((a.duration - a.turn_interval) / cycle + 1e-9))
        first = a.duration - k * cycle
    else:
        k = int(math.floor(a.duration / cycle + 1e-9))
        first = a.duration - k * t_turn - (k - 1) * a.turn_interval
    if k < 1:
        need = cycle + (a.turn_interval if a.loss == "straight" else 0.0)
        raise ParameterError(f"aided.duration: {a.duration / 60:g} min holds no turn of the pattern "
                             f"(a {a.turn_interval:g} s leg and a {t_turn:.0f} s turn"
                             f"{', then a leg' if a.loss == 'straight' else ''}); allowed at least "
                             f"{need / 60:.3g} min, or aided.flown: straight")
    return float(first), k, t_turn
