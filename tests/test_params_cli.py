"""Parameter validation and the command line: one clear line, exit 2, no traceback."""
import json
import math
import subprocess
import sys
import time
from pathlib import Path

import pytest

from derivations.specification import params, spec

ROOT = Path(__file__).resolve().parent.parent


def test_default_file_loads_in_si():
    p = params.load(ROOT / "parameters.yml")
    assert p.delta_r == pytest.approx(3704.0)
    assert p.outage == pytest.approx(600.0)
    assert p.bank == pytest.approx(math.radians(30))
    assert 84 < p.schuler_period / 60 < 85


@pytest.mark.parametrize("mutate, field", [
    (lambda d: d["requirement"].update(delta_r="-1 m"), "requirement.delta_r"),
    (lambda d: d["requirement"].update(delta_r="0 km"), "requirement.delta_r"),
    (lambda d: d["requirement"].update(delta_r="3704"), "requirement.delta_r"),
    (lambda d: d["requirement"].update(outage="0 s"), "requirement.outage"),
    (lambda d: d["manoeuvres"].update(bank="90 deg"), "manoeuvres.bank"),
    (lambda d: d["manoeuvres"].update(bank="0 deg"), "manoeuvres.bank"),
    (lambda d: d["manoeuvres"].update(bank="30"), "manoeuvres.bank"),
    (lambda d: d["manoeuvres"].update(bank="30 percent"), "manoeuvres.bank"),
    (lambda d: d["manoeuvres"].update(delta_v="0 m/s"), "manoeuvres.delta_v"),
    (lambda d: d["manoeuvres"].update(delta_v="200 m"), "manoeuvres.delta_v"),
    (lambda d: d["manoeuvres"].update(dellta_v="200 m/s"), "manoeuvres.dellta_v"),
    (lambda d: d["requirement"].pop("outage"), "requirement.outage"),
    (lambda d: d["requirement"].update(horizon="sometimes"), "requirement.horizon"),
    (lambda d: d.update(extra={"x": 1}), "extra"),
])
def test_bad_file_names_the_field(write_params, mutate, field):
    path = write_params(mutate)
    with pytest.raises(params.ParameterError) as exc:
        params.load(path)
    msg = str(exc.value)
    assert msg.startswith(field + ":") and "\n" not in msg


def _cli(*args, env=None):
    return subprocess.run([sys.executable, "-m", "derivations", *args], capture_output=True,
                          text=True, cwd=ROOT, env=env, timeout=300)


@pytest.mark.slow          # a cold strapdown verification of another δr
def test_the_checks_computed_beside_are_the_checks_computed_alone():
    """``table`` forks the single-error strapdown checks to the other core
    (verification.report.beside): what it prints for them is what the check
    computes alone, in this process, without the cache."""
    from derivations.specification import envelope as E
    from derivations.verification import checks
    nmi = 2.0 + (time.time_ns() // 1000 % 100000) / 1e7        # a δr not asked before
    r = _cli("table", "--format", "json", "--delta-r", f"{nmi:.7f} nmi")
    assert r.returncode == 0, r.stderr
    data = json.loads(r.stdout)
    p = params.load(ROOT / "parameters.yml").with_overrides(delta_r=nmi * 1852.0)
    for key in ("gyro.drift", "accel.bias"):
        alone = checks._governing_disk.uncached(key, E.without_unread(p), p.horizon, checks.DEFAULT_DT)
        assert data["bounds"][key]["simulated_peak_ratio"] == pytest.approx(alone.ratio, rel=1e-12)


@pytest.mark.parametrize("args, needle", [
    (["table", "--bank", "95 deg"], "bank"),
    (["table", "--delta-r", "-2 nmi"], "delta_r"),
    (["table", "--delta-r", "2"], "delta_r"),
    (["table", "--outage", "0 min"], "outage"),
    (["table", "--delta-v", "0 m/s"], "delta_v"),
    (["table", "--horizon", "never"], "horizon"),
    (["table", "--format", "xml"], "format"),
    (["table", "--params", "/nonexistent.yml"], "not found"),
    (["tabel"], "command"),
])
def test_cli_bad_input_one_line_exit_2(args, needle):
    r = _cli(*args)
    assert r.returncode == 2
    assert r.stdout == ""
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0] and "Traceback" not in r.stderr


def test_cli_json_interface():
    # every override at the file's own value: the interface is read, the results
    # are the file's (a cold table of another envelope costs minutes; the
    # property tests draw those)
    r = _cli("table", "--format", "json", "--delta-r", "2 nmi", "--outage", "10 min",
             "--bank", "30 deg", "--delta-v", "200 m/s", "--horizon", "outage")
    assert r.returncode == 0, r.stderr
    data = json.loads(r.stdout)
    assert set(data) == {"parameters", "bounds", "random", "budget", "tests", "requirements"}
    assert set(data["parameters"]) >= {"delta_r_m", "outage_s", "bank_rad", "delta_v_m_s",
                                       "earth_radius_m", "gravity_m_s2", "horizon"}
    assert data["parameters"]["delta_r_m"] == pytest.approx(3704.0)
    assert set(data["bounds"]) == set(spec.ROW_KEYS)
    units = {"gyro.drift": "rad/s", "gyro.scale_factor": "1", "gyro.misalignment": "rad",
             "accel.bias": "m/s^2", "accel.scale_factor": "1", "accel.misalignment": "rad"}
    for key, row in data["bounds"].items():
        assert row["si_unit"] == units[key]
        assert row["paper"] > 0 and row["spec"] > 0 and isinstance(row["display"], str)
    # the paper's drift at 10 min: about 1.6 deg/h, as printed
    assert 1.5 < data["bounds"]["gyro.drift"]["paper"] * 180 / math.pi * 3600 < 1.65


@pytest.mark.slow          # a cold strapdown verification of another parameter set
def test_cli_overrides_scale_the_bounds():
    a = json.loads(_cli("table", "--format", "json", "--delta-r", "2 nmi").stdout)
    b = json.loads(_cli("table", "--format", "json", "--delta-r", "4 nmi").stdout)
    for key in spec.ROW_KEYS:
        assert b["bounds"][key]["spec"] == pytest.approx(2 * a["bounds"][key]["spec"], rel=1e-12)


def test_cli_md_and_csv():
    md = _cli("table")
    assert md.returncode == 0 and md.stdout.count("\n|") >= 7
    csv = _cli("table", "--format", "csv", "--horizon", "outage")
    # header + six deterministic rows + four random rows (issue 12)
    assert csv.returncode == 0 and len(csv.stdout.strip().splitlines()) == 1 + 6 + 4 + 2


# --------------------------------------------------------------------------
# regression tests: one for each failure of issue 11
# --------------------------------------------------------------------------

from derivations import cli
from derivations.specification import limits  # noqa: E402


def _main(capsys, *args):
    code = cli.main(["table", *args])
    out, err = capsys.readouterr()
    return code, out, err


def _refused(capsys, needle, *args, code=2):
    rc, out, err = _main(capsys, *args)
    lines = err.strip().splitlines()
    assert rc == code, err
    assert out == ""
    assert len(lines) == 1 and lines[0].startswith("error: ") and needle in lines[0], err
    return lines[0]


@pytest.mark.parametrize("args, needle", [
    (["--format", "json", "--outage", "7 h"], "requirement.outage"),        # beyond the model (1.05 δr at 2 h)
    (["--format", "json", "--speed", "1 m/s"], "flight.speed"),
    (["--format", "json", "--bank", "1e-6 deg"], "manoeuvres.bank"),
    (["--speed", "3e8 m/s"], "flight.speed"),
    (["--bank", "1e-12 deg"], "manoeuvres.bank"),
    (["--outage", "1e-110 s"], "requirement.outage"),                     # printed inf and nan
    (["--outage", "1e300 s"], "requirement.outage"),                      # leaked RuntimeWarnings
])
def test_out_of_physical_range_refused(capsys, args, needle):
    line = _refused(capsys, needle, *args)
    f = params.SPEC[needle.split(".")[1]]
    assert f"allowed {f.lo} to {f.hi}" in line


@pytest.mark.parametrize("field, value", [
    ("roll_rate", "0.01 deg/s"), ("acceleration", "1e-4 m/s^2"), ("latitude", "89.9 deg"),
    ("latitude", "-90 deg"),
])
def test_file_fields_out_of_range_refused(capsys, write_params, field, value):
    section = params.SPEC[field].section
    path = write_params(lambda d: d[section].update({field: value}))
    _refused(capsys, f"{section}.{field}: {value!r} is out of range", "--params", str(path))


def test_slow_manoeuvres_refused(capsys, write_params):
    # in range alone, but the 180 deg turn at 1 deg bank lasts about an hour
    _refused(capsys, "manoeuvres.bank: the 180 deg turn", "--bank", "1 deg")
    # a roll rate too slow for the turn at this bank and speed: cannot be flown
    path = write_params(lambda d: d["manoeuvres"].update(roll_rate="1 deg/s", bank="80 deg"))
    # (the envelope check of the file names the turn it cannot fly, and the roll rate)
    _refused(capsys, "manoeuvres.turn_angle: a 180 deg turn cannot be flown at bank 80 deg and roll rate 1",
             "--params", str(path), "--speed", "30 m/s", "--speed-min", "30 m/s")
    path = write_params(lambda d: d["manoeuvres"].update(acceleration="0.1 m/s^2"))
    _refused(capsys, "manoeuvres.acceleration", "--params", str(path))
    # a speed change wider than the speed range of the envelope (200 to 400 m/s)
    _refused(capsys, "manoeuvres.delta_v: a speed change of 250 m/s does not fit", "--delta-v", "250 m/s")


def test_simulation_estimate_grows_with_the_outage_and_is_refused_beyond_the_limit(
        capsys, monkeypatch):
    p = params.load(ROOT / "parameters.yml")
    short, long = limits.estimate(p), limits.estimate(p.with_overrides(outage="45 min"))
    assert long.longest_samples > short.longest_samples + (2700 - 600) / limits.SIMULATION_DT - 1
    assert long.seconds <= limits.MAX_SECONDS and long.bytes <= limits.MAX_BYTES
    monkeypatch.setattr(limits, "MAX_SECONDS", short.seconds / 2)
    line = _refused(capsys, "strapdown verification would need", "--format", "json")
    assert "samples" in line
    # every format verifies, so every format is refused alike
    _refused(capsys, "strapdown verification would need", "--format", "md")


def test_params_file_errors(capsys, tmp_path, monkeypatch):
    _refused(capsys, "is a directory", "--params", str(tmp_path))
    _refused(capsys, "the path is empty", "--params", "")
    (tmp_path / "bin.yml").write_bytes(b"\x00\x01\x02\xff binary")
    _refused(capsys, "binary", "--params", str(tmp_path / "bin.yml"))
    (tmp_path / "latin.yml").write_bytes("requirement:\n  delta_r: \"2 nmi\" # é\n".encode("latin-1"))
    _refused(capsys, "not UTF-8", "--params", str(tmp_path / "latin.yml"))
    (tmp_path / "empty.yml").write_text("")
    _refused(capsys, "is empty", "--params", str(tmp_path / "empty.yml"))
    _refused(capsys, "not found", "--params", str(tmp_path / "missing.yml"))
    # unreadable: the tests run as root, for whom chmod 000 does not stop a read
    locked = tmp_path / "locked.yml"
    locked.write_text((ROOT / "parameters.yml").read_text())

    def denied(self):
        raise PermissionError(13, "Permission denied", str(self))
    monkeypatch.setattr(Path, "read_bytes", denied)
    _refused(capsys, "permission denied", "--params", str(locked))


@pytest.mark.parametrize("text, needle", [
    ("10**400 m", "cannot read"),           # raised OverflowError
    ("9**9**9 m", "cannot read"),           # hung
    ("2,5 nmi", "decimal point, not a comma"),   # was read as 25 nmi
    ("2 3 nmi", "cannot read"),             # was read as 6 nmi
    ("1e999 m", "not a finite number"),
    ("nan m", "cannot read"),
    ("2 nmi + 1 m", "cannot read"),
    ("(2) nmi", "cannot read"),
])
def test_quantity_grammar_evaluates_nothing(capsys, text, needle):
    _refused(capsys, f"requirement.delta_r: ", "--delta-r", text)
    with pytest.raises(params.ParameterError, match=needle):
        params.parse_quantity("delta_r", text)


@pytest.mark.parametrize("text, metres", [
    ("2 nmi", 3704.0), ("2.5 nmi", 4630.0), ("+1.5e3 m", 1500.0), ("3.704km", 3704.0),
    ("  12000 ft ", 3657.6), (".5 km", 500.0), ("5e-1 km", 500.0),
])
def test_quantity_grammar_reads_plain_quantities(text, metres):
    assert params.parse_quantity("delta_r", text) == pytest.approx(metres, rel=1e-12)


def test_huge_exponent_returns_quickly():
    r = _cli("table", "--delta-r", "9**9**9 m")        # a subprocess: a hang would time out
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1


def _yaml_variant(tmp_path, old, new, name="p.yml"):
    text = (ROOT / "parameters.yml").read_text()
    assert old in text
    path = tmp_path / name
    path.write_text(text.replace(old, new, 1))
    return path


@pytest.mark.parametrize("old, new, needle", [
    ('outage: "10 min"', 'outage: "10 min"\n  outage: "20 min"', "requirement.outage: given twice"),
    ("earth:\n", "requirement:\n  delta_r: \"3 nmi\"\nearth:\n", "requirement: given twice"),
    ("  horizon: outage\n", "", "requirement.horizon: missing"),
    ("horizon: outage", "horizon: yes", "requirement.horizon: True is not allowed; use one of worst, outage"),
    ('outage: "10 min"', "outage: 1:30", "requirement.outage: 1:30 is read by YAML 1.1 as the number 90"),
    ('outage: "10 min"', "outage: 0x10", "requirement.outage: 0x10 is read by YAML 1.1 as the number 16"),
    ('outage: "10 min"', "outage: 017", "requirement.outage: 017 is read by YAML 1.1 as the number 15 (octal)"),
    ('outage: "10 min"', "outage: 0o17", "requirement.outage: 'o17' is not a unit"),
    ('outage: "10 min"', "outage: 600", "requirement.outage: needs a value with a unit"),
    ("gyro.drift: 2", "gyro.drift: 0x10", "allocation.weights.gyro.drift"),
    ('delta_r: "2 nmi"', 'delta_r: &a "2 nmi"\n  outage2: *a', "aliases are not allowed"),
])
def test_yaml_surprises_refused(capsys, tmp_path, old, new, needle):
    path = _yaml_variant(tmp_path, old, new)
    _refused(capsys, needle, "--params", str(path))


@pytest.mark.slow          # a cold strapdown verification of another parameter set
def test_default_file_is_the_current_directorys_and_every_format_names_it(
        capsys, tmp_path, monkeypatch):
    monkeypatch.delenv(params.ENV_VAR, raising=False)
    local = _yaml_variant(tmp_path, 'delta_r: "2 nmi"', 'delta_r: "4 nmi"', "parameters.yml")
    monkeypatch.chdir(tmp_path)
    rc, out, _ = _main(capsys)
    assert rc == 0 and f"Parameters: {local}" in out and "δr = 7408 m" in out
    rc, out, _ = _main(capsys, "--format", "csv")
    rows = list(__import__("csv").DictReader(out.splitlines()))
    assert rc == 0 and len(rows) == 6 + 4 + 2 and {r["parameters_file"] for r in rows} == {str(local)}
    # no file here: the repository's, and it says so
    local.unlink()
    rc, out, _ = _main(capsys)
    assert rc == 0 and f"Parameters: {params.DEFAULT_FILE}" in out


#: the one non-default parameter set of the two cold calls below (the header's
#: bank in radians, the top of the outage range), computed once: the derivation
#: cache keeps it for the second
BANK_RAD_LONG_OUTAGE = ("--bank", "0.5 rad", "--outage", "45 min")


@pytest.mark.slow          # a cold strapdown verification of another parameter set
def test_markdown_header_prints_the_bank_in_degrees(capsys):
    rc, out, _ = _main(capsys, *BANK_RAD_LONG_OUTAGE)
    header = out.splitlines()[0]
    assert rc == 0
    assert f"bank up to {math.degrees(0.5):.4g}°" in header and "rad" not in header
    assert "outage 45 min" in header


@pytest.mark.slow          # a cold strapdown verification of another parameter set
def test_json_names_the_file_and_every_number_is_finite():
    r = _cli("table", "--format", "json", *BANK_RAD_LONG_OUTAGE)     # the top of the outage range
    assert r.returncode == 0, r.stderr
    data = json.loads(r.stdout)
    assert data["parameters"]["source"] == str(ROOT / "parameters.yml")
    for row in data["bounds"].values():
        for key in ("paper", "spec", "simulated_peak_ratio", "allocated"):
            assert math.isfinite(row[key]) and row[key] > 0


def test_simulation_failure_is_one_line_exit_1(capsys, monkeypatch):
    from derivations.verification import checks as VC

    def boom(p, dt=0.1):
        raise ValueError("`y` must contain only finite values.\nsecond line")
    monkeypatch.setattr(VC, "json_extra", boom)
    _refused(capsys, "computation failed (ValueError", "--format", "json", code=1)


def test_non_finite_result_is_refused_not_printed(capsys, monkeypatch):
    from derivations.specification import budget
    from derivations.verification import checks as VC
    monkeypatch.setattr(VC, "json_extra",
                        lambda p, dt=0.1: {k: {"simulated_peak_ratio": float("nan"), "verified": True}
                                           for k in spec.ROW_KEYS})
    _refused(capsys, "not a finite number", "--format", "json", code=1)


@pytest.mark.parametrize("fmt", ["md", "csv", "json"])
@pytest.mark.parametrize("what", ["alone", "joint"])
def test_a_failed_verification_is_one_line_exit_1_in_every_format(capsys, monkeypatch, fmt, what):
    from derivations.verification import checks as VC
    if what == "alone":
        real = VC.json_extra
        def over(p, dt=0.1):
            out = real(p, dt)
            out["gyro.drift"].update(simulated_peak_ratio=1.008, verified=False)
            return out
        monkeypatch.setattr(VC, "json_extra", over)
    else:
        real_joint = VC.joint_json
        monkeypatch.setattr(VC, "joint_json",
                            lambda p, dt=0.1: {**real_joint(p, dt), "peak_ratio": 1.02, "verified": False})
    line = _refused(capsys, "verification failed", "--format", fmt, code=1)
    assert ("gyro.drift alone" if what == "alone" else "every error at once") in line


@pytest.mark.parametrize("args, needle", [
    # each in range, together beyond the small-error model: a drift of millions of deg/h
    (["--delta-r", "100 km", "--outage", "10 s"], "requirement.delta_r and requirement.outage"),
    (["--delta-r", "100 km"], "requirement.delta_r"),
    # the simulated flight would cross the pole
    (["--outage", "45 min", "--speed", "700 m/s", "--speed-min", "500 m/s"], "flight.latitude"),
])
def test_in_range_but_together_beyond_the_model_refused(capsys, args, needle):
    line = _refused(capsys, needle, *args)
    assert "allowed" in line


@pytest.mark.parametrize("env", [{"PYTHONIOENCODING": "ascii"}, {"LANG": "C", "LC_ALL": "C",
                                                                 "PYTHONUTF8": "0"}])
def test_ascii_terminal_gets_ascii_labels_not_a_traceback(env):
    import os
    full = {k: v for k, v in os.environ.items() if k not in ("PYTHONIOENCODING", "LC_ALL", "LANG")}
    full.update(env)
    if "LANG" in env:
        full["PYTHONIOENCODING"] = "ascii"   # C locale: Python 3.11 would coerce to UTF-8
    md = _cli("table", env=full)
    assert md.returncode == 0 and "Traceback" not in md.stderr, md.stderr
    md.stdout.encode("ascii")
    assert "bank up to 30 deg" in md.stdout and "deg/h" in md.stdout and "arcsec" in md.stdout
    bad = _cli("table", "--bank", "95 °", env=full)
    assert bad.returncode == 2 and len(bad.stderr.strip().splitlines()) == 1
    assert "Traceback" not in bad.stderr


def test_help_is_plain_text_with_the_range_table():
    r = _cli("table", "--help")
    assert r.returncode == 0
    assert "``" not in r.stdout and ":func:" not in r.stdout and ".. " not in r.stdout
    for name, f in params.SPEC.items():
        assert f"{f.section}.{name}" in r.stdout and f"{f.lo} to {f.hi}" in r.stdout
    assert "./parameters.yml" in r.stdout


def test_repeated_option_is_an_error(capsys):
    _refused(capsys, "--delta-r: given twice", "--delta-r", "2 nmi", "--delta-r", "3 nmi")


def test_spec_range_ends_are_accepted_and_just_outside_refused():
    p = params.load(ROOT / "parameters.yml")
    for name in params.SPEC:
        lo, hi = params.bounds_si(name)
        p.with_overrides(**{name: lo})
        p.with_overrides(**{name: hi})
        for outside in (lo - abs(lo) * 1e-6 - 1e-12, hi + abs(hi) * 1e-6 + 1e-12):
            if params.SPEC[name].signed and outside < 0:
                outside = 0.0
            with pytest.raises(params.ParameterError, match=rf"^{params.SPEC[name].section}\.{name}: "):
                p.with_overrides(**{name: outside})


def test_a_legacy_spec_entry_still_checks_its_range(monkeypatch):
    # (section, unit, check, range text): the form SPEC entries had before Field
    monkeypatch.setitem(params.SPEC, "bank", ("manoeuvres", "rad", lambda v: 0 < v < 0.6,
                                              "in (0 deg, 34 deg)"))
    p = params.load(ROOT / "parameters.yml")
    with pytest.raises(params.ParameterError, match=r"^manoeuvres\.bank: .*allowed in \(0 deg, 34 deg\)"):
        p.with_overrides(bank="40 deg")
    assert {"field": "manoeuvres.bank", "SI unit": "rad", "allowed": "in (0 deg, 34 deg)",
            "why": ""} in params.range_rows()


def test_help_on_an_ascii_terminal():
    import os
    env = dict(os.environ, PYTHONIOENCODING="ascii")
    for args in (["--help"], ["table", "--help"]):
        r = _cli(*args, env=env)
        assert r.returncode == 0 and r.stderr == "" and "usage:" in r.stdout


def test_earth_ranges_hold_the_simulated_wgs84_earth():
    # the reasons of SPEC's earth ranges: pyins' WGS84 radii of curvature and
    # gravity, equator to pole and sea level to the altitude ceiling, lie inside
    from pyins import earth
    r_lo, r_hi = params.bounds_si("radius")
    g_lo, g_hi = params.bounds_si("gravity")
    _, h_hi = params.bounds_si("altitude")
    for lat in (0.0, 45.0, 90.0):
        rn, re, _ = earth.principal_radii(lat, 0.0)
        assert r_lo <= rn <= r_hi and r_lo <= re <= r_hi
        for h in (0.0, h_hi):
            assert g_lo <= float(earth.gravity(lat, h)) <= g_hi


@pytest.mark.parametrize("field, text", [
    ("bank", "30 deg**2"), ("bank", "3437arcmin**2"), ("roll_rate", "10 deg**2/s"),
    ("delta_r", "3 deg m"), ("speed", "200 deg m/s"),
])
def test_angle_power_must_match(field, text):
    # found by the property tests: pint counts rad as dimensionless, so
    # "deg**2" converted to rad silently
    with pytest.raises(params.ParameterError, match="is not convertible"):
        params.parse_quantity(field, text)
