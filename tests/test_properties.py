"""Property-based tests of the inputs (Hypothesis): generated quantity strings
and parameter files, valid and invalid.

Properties:

* a valid quantity string reads as its number times the unit's factor (the
  factors below are the units' definitions, not the code's);
* any text either reads as a finite quantity or is refused with one
  :class:`ParameterError` line naming the field; never another exception;
* a valid parameter file gives finite, positive bounds, linear in δr, through
  the library and through the command line (Markdown, CSV; JSON parses);
* a parameter file with one field made invalid exits 2 with exactly one
  stderr line naming that field, and prints nothing on stdout.

Bounded for CI: derandomized (reproducible), a fixed number of examples, no
deadline; the strapdown simulation (JSON) runs for two examples only.
"""
import csv
import json
import math
import re
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st

from derivations import cli
from derivations.specification import params, spec

ROOT = Path(__file__).resolve().parent.parent
BOUNDED = settings(max_examples=60, deadline=None, derandomize=True, database=None,
                   suppress_health_check=[HealthCheck.function_scoped_fixture,
                                          HealthCheck.too_slow])

#: unit text -> SI factor, by definition (1 nmi = 1852 m, 1 ft = 0.3048 m, ...)
UNITS = {
    "delta_r": {"m": 1.0, "km": 1e3, "nmi": 1852.0, "ft": 0.3048},
    "outage": {"s": 1.0, "min": 60.0, "h": 3600.0, "hour": 3600.0},
    "bank": {"deg": math.pi / 180, "°": math.pi / 180, "rad": 1.0, "arcmin": math.pi / 10800},
    "speed": {"m/s": 1.0, "km/h": 1 / 3.6, "knot": 1852 / 3600},
    "acceleration": {"m/s^2": 1.0, "m/s**2": 1.0, "g0": 9.80665},
}


def _number_text(x: float, style: int) -> str:
    return [repr(x), f"{x:.6e}", f"{x:.3f}", f"+{x!r}", f"{x:.4E}"][style]


@st.composite
def valid_quantity(draw):
    field = draw(st.sampled_from(sorted(UNITS)))
    unit, factor = draw(st.sampled_from(sorted(UNITS[field].items())))
    lo, hi = params.bounds_si(field)
    si = draw(st.floats(min_value=lo, max_value=hi, allow_nan=False, allow_infinity=False))
    style = draw(st.integers(0, 4))
    text = _number_text(si / factor, style)
    space = draw(st.sampled_from(["", " ", "  "]))
    return field, f"{text}{space}{unit}", float(text) * factor


@BOUNDED
@given(valid_quantity())
def test_valid_quantity_reads_as_number_times_unit(case):
    field, text, expected = case
    assert params.parse_quantity(field, text) == pytest.approx(expected, rel=1e-9)


ALPHABET = "0123456789 .,+-eE*/^()_xom nmikgdeg°%sh:\t"


@BOUNDED
@given(st.text(ALPHABET, max_size=24))
def test_any_text_is_a_finite_quantity_or_one_line_naming_the_field(text):
    try:
        value = params.parse_quantity("delta_r", text)
    except params.ParameterError as exc:
        msg = str(exc)
        assert msg.startswith("requirement.delta_r: ") and "\n" not in msg
    else:
        assert math.isfinite(value)


@BOUNDED
@given(valid_quantity(), st.sampled_from([",", " 3", "**2", "*10", " 2 ", "e", ":"]),
       st.integers(0, 1))
def test_a_valid_quantity_spoiled_is_refused(case, junk, where):
    field, text, _ = case
    number = re.match(r"[-+]?[0-9.]+(?:[eE][-+]?[0-9]+)?", text)[0]
    spoiled = (text.replace(number, number + junk, 1) if where else junk.strip() + " " + text)
    if junk == "e" and where:          # "2e m" is not a number with an exponent
        spoiled = text.replace(number, number + "e", 1) if "e" not in number.lower() else spoiled
    with pytest.raises(params.ParameterError, match=rf"^{params.SPEC[field].section}\.{field}: "):
        params.parse_quantity(field, spoiled)


# --------------------------------------------------------------------------
# parameter files
# --------------------------------------------------------------------------

#: one display unit per field (SI unit text: the file's values written in SI)
SI_TEXT = {name: ("%" if f.unit == "1" else f.unit.replace("rad/s", "deg/s").replace("rad", "deg"))
           for name, f in params.SPEC.items()}
TO_SI = {name: (math.pi / 180 if "deg" in SI_TEXT[name] else 0.01 if SI_TEXT[name] == "%" else 1.0)
         for name in params.SPEC}


def _value(name, draw, margin=0.0):
    lo, hi = params.bounds_si(name)
    width = hi - lo
    x = draw(st.floats(min_value=lo + margin * width, max_value=hi - margin * width,
                       allow_nan=False, allow_infinity=False))
    return x


@st.composite
def valid_file(draw):
    """A parameter file inside every range, whose flight can be flown (short manoeuvres)."""
    data = yaml.safe_load((ROOT / "parameters.yml").read_text())
    values = {name: _value(name, draw) for name in params.SPEC}
    # the flight limits (derivations.specification.limits): a brisk turn and speed change
    values["bank"] = draw(st.floats(math.radians(20), math.radians(80)))
    values["speed"] = draw(st.floats(60.0, 350.0))
    values["roll_rate"] = draw(st.floats(math.radians(8), math.radians(60)))
    values["acceleration"] = draw(st.floats(1.0, 30.0))
    values["delta_v"] = draw(st.floats(5.0, 300.0)) * draw(st.sampled_from([1.0, -1.0]))
    if values["speed"] + values["delta_v"] < 30.0:
        values["delta_v"] = abs(values["delta_v"])
    # the envelope's speed range holds the speed change, and its largest turn can
    # be flown from the smallest speed (derivations.specification.params.check_envelope)
    values["speed_min"] = draw(st.floats(30.0, values["speed"]))
    values["turn_angle"] = draw(st.floats(math.pi, 2 * math.pi)) * draw(st.sampled_from([1.0, -1.0]))
    if data["manoeuvres"]["speed_changes"]:
        values["delta_v"] = math.copysign(
            min(abs(values["delta_v"]), max(1.0, values["speed"] - values["speed_min"])), values["delta_v"])
        values["speed_min"] = min(values["speed_min"], values["speed"] - abs(values["delta_v"]))
    g = values["gravity"]
    ramps = 2 * g / (values["speed_min"] * values["roll_rate"]) * -math.log(math.cos(values["bank"]))
    if ramps > abs(values["turn_angle"]):         # raise the smallest speed until it can be flown
        values["speed_min"] = min(values["speed"], values["speed_min"] * ramps / abs(values["turn_angle"]))
        if data["manoeuvres"]["speed_changes"]:
            values["delta_v"] = math.copysign(
                min(abs(values["delta_v"]), max(1.0, values["speed"] - values["speed_min"])), values["delta_v"])
            values["speed_min"] = min(values["speed_min"], values["speed"] - abs(values["delta_v"]))
    values["delta_r"] = draw(st.floats(10.0, 50e3))       # 2·δr stays in range
    for name, si in values.items():
        section = params.SPEC[name].section
        data[section][name] = f"{si / TO_SI[name]!r} {SI_TEXT[name]}"
    # the default reading first: the simplest example (every field at its smallest) is read
    # as the book reads it
    data["requirement"]["horizon"] = draw(st.sampled_from(sorted(params.HORIZONS, key=lambda h: h != "outage")))
    return data, values


def _write(tmp_path_factory, data, text=None):
    path = tmp_path_factory.mktemp("p") / "p.yml"
    path.write_text(text if text is not None else yaml.safe_dump(data, allow_unicode=True),
                    encoding="utf-8")
    return path


# each example runs the envelope search (a few seconds): few examples
@settings(BOUNDED, max_examples=8)
@given(valid_file())
def test_valid_file_gives_finite_positive_bounds_linear_in_delta_r(tmp_path_factory, case):
    data, values = case
    p = params.load(_write(tmp_path_factory, data))
    for name, si in values.items():
        assert getattr(p, name) == pytest.approx(si, rel=1e-12)
    q = p.with_overrides(delta_r=2 * p.delta_r)
    for a, b in zip(spec.table(p), spec.table(q)):
        for x in (a.paper, a.spec, a.worst, a.outage):
            assert math.isfinite(x) and x > 0
        assert b.spec == pytest.approx(2 * a.spec, rel=1e-9)
        assert b.paper == pytest.approx(2 * a.paper, rel=1e-9)


def _refused_unverified(data, path, out, err):
    """Exit 1 is the command refusing a bound the strapdown simulation does not
    confirm: one line naming the row, nothing printed. It is allowed where the
    book's linear model and pyins fly different Earths by more than the margin
    covers:

    * the paper's reading (the manoeuvre rows taken at their Schuler peak long
      after the outage, where the linear model, without the Earth's rate and on
      the file's Earth rather than pyins' WGS 84 one, can differ from the strapdown
      simulation by more than a 3 % margin: first drawn example, δr 10 m, 10 s
      outage, gyro scale factor 1.004 δr);
    * in the outage reading, a row governed by a loss of GNSS in a turn on a file
      whose gravity is more than 1 % from pyins' at its latitude and altitude
      (drawn: g = 9.6 m/s² at the equator, where pyins' is 9.78; 10 s outage,
      accelerometer misalignment 1.007 δr on the turn in progress then a speed
      change; with g = 9.78 m/s² the same file verifies).

    Otherwise, in the outage reading, an in-range parameter set always verifies."""
    assert out == "" and len(err.strip().splitlines()) == 1, err
    assert err.startswith("error: verification failed: the strapdown simulation exceeds δr: "), err
    if data["requirement"]["horizon"] == "worst":
        return
    from derivations.simulation import trajectories as tr
    from derivations.specification import envelope as E
    p = params.load(path)
    key = err.split("exceeds δr: ", 1)[1].split(" ", 1)[0]
    assert key in spec.ROW_KEYS, err
    assert E.governing_flight(key, p).in_turn, err
    assert abs(p.gravity / tr.gravity(p.latitude, p.altitude) - 1) > 0.01, err


# each example runs the envelope search, the joint budget and the strapdown
# verification (every format verifies): few examples
@settings(BOUNDED, max_examples=3)
@given(valid_file())
def test_valid_file_through_the_command_line(tmp_path_factory, capsys, case):
    data, values = case
    path = _write(tmp_path_factory, data)
    code = cli.main(["table", "--params", str(path), "--format", "csv"])
    out, err = capsys.readouterr()
    if code == 2:       # each field in range, together beyond the model: one line, nothing printed
        assert out == "" and len(err.strip().splitlines()) == 1 and "allowed" in err
        return
    if code == 1:
        _refused_unverified(data, path, out, err)
        return
    assert code == 0, err
    assert err == ""
    rows = list(csv.DictReader(out.splitlines()))
    # the six deterministic rows, then the random ones (issue 12)
    assert [r["key"] for r in rows][:6] == list(spec.ROW_KEYS)
    for r in rows:
        assert r["parameters_file"] == str(path)
        assert math.isfinite(float(r["spec"])) and float(r["spec"]) > 0
    assert cli.main(["table", "--params", str(path)]) == 0
    out, err = capsys.readouterr()
    assert err == "" and f"Parameters: {path}" in out and "nan" not in out and "inf" not in out


# one example, not shrunk: the JSON form runs the strapdown verification
# (about a minute), so a failure is reported as drawn
@settings(BOUNDED, max_examples=1, phases=[Phase.generate])
@given(valid_file())
def test_json_parses_and_is_finite(tmp_path_factory, capsys, case):
    data, _ = case
    path = _write(tmp_path_factory, data)
    code = cli.main(["table", "--params", str(path), "--format", "json"])
    out, err = capsys.readouterr()
    if code == 2:                       # refused before simulating: one line, nothing printed
        assert out == "" and len(err.strip().splitlines()) == 1
        return
    if code == 1:
        _refused_unverified(data, path, out, err)
        return
    assert code == 0, err
    doc = json.loads(out)
    assert doc["parameters"]["source"] == str(path)
    for row in doc["bounds"].values():
        assert all(math.isfinite(row[k]) for k in ("paper", "spec", "simulated_peak_ratio", "allocated"))
    assert doc["budget"]["simulated"]["verified"] is True


@st.composite
def invalid_file(draw):
    """The repository's file with one field made invalid: out of range, unitless,
    wrong unit, garbage, a YAML number surprise, or missing."""
    data = yaml.safe_load((ROOT / "parameters.yml").read_text())
    name = draw(st.sampled_from(sorted(params.SPEC)))
    f = params.SPEC[name]
    lo, hi = params.bounds_si(name)
    kind = draw(st.sampled_from(["below", "above", "unitless", "unit", "garbage", "missing",
                                 "sexagesimal"]))
    text = None
    if kind == "below":
        x = (lo * draw(st.floats(0.0, 0.999)) if lo > 0 else
             lo - draw(st.floats(1e-3, 1e6)) * max(1.0, abs(lo)))
        if f.signed:
            x = x * draw(st.sampled_from([1.0, -1.0]))
        value = f"{x / TO_SI[name]!r} {SI_TEXT[name]}"
    elif kind == "above":
        x = hi * draw(st.floats(1.001, 1e6)) if hi > 0 else hi + draw(st.floats(1e-3, 1e6))
        if f.signed:
            x = x * draw(st.sampled_from([1.0, -1.0]))
        value = f"{x / TO_SI[name]!r} {SI_TEXT[name]}"
    elif kind == "unitless":
        value = draw(st.sampled_from(["3704", 12, 1.5, True, None, [1, 2]]))
    elif kind == "unit":
        value = draw(st.sampled_from(["3 kg", "2 A", "5 percent", "1 lux"]))
    elif kind == "garbage":
        value = draw(st.sampled_from(["2,5 nmi", "2 3 nmi", "10**400 m", "9**9**9 m", "", "nmi",
                                      "1e999 m", "--1 m", "2 nmi 3"]))
    elif kind == "sexagesimal":
        value = None
        token = draw(st.sampled_from(["1:30", "0x10", "017", "1_000"]))
        text = yaml.safe_dump(data).replace(f"{name}: ", f"{name}: {token} #", 1)
    if kind == "missing":
        del data[f.section][name]
    elif text is None:
        data[f.section][name] = value
    return data, text, f"{f.section}.{name}"


@settings(BOUNDED, max_examples=80)
@given(invalid_file())
def test_invalid_file_exits_2_with_one_line_naming_the_field(tmp_path_factory, capsys, case):
    data, text, field = case
    path = _write(tmp_path_factory, data, text)
    code = cli.main(["table", "--params", str(path)])
    out, err = capsys.readouterr()
    lines = err.strip().splitlines()
    assert code == 2 and out == ""
    assert len(lines) == 1 and lines[0].startswith(f"error: {field}"), err


def test_invalid_input_in_real_processes():
    """A few of the properties in real subprocesses: exit status, stdout empty."""
    import subprocess
    import sys
    for args, field in ((["--delta-r", "2,5 nmi"], "requirement.delta_r"),
                        (["--bank", "0 deg"], "manoeuvres.bank"),
                        (["--speed", "1e9 m/s"], "flight.speed")):
        r = subprocess.run([sys.executable, "-m", "derivations", "table", *args],
                           capture_output=True, text=True, cwd=ROOT, timeout=120)
        assert r.returncode == 2 and r.stdout == ""
        assert r.stderr.count("\n") == 1 and r.stderr.startswith(f"error: {field}")
