"""The Allan-variance derivation, the IMU-log reader and its fit, predict --log (issue 24)."""
import json
import math
import subprocess
import sys

import numpy as np
import pytest
import sympy as sp
from conftest import ROOT

from derivations.specification import imu_log as LOG
from derivations.theory import allan as AL


# --------------------------------------------------------------------------
# the derivation against allantools' own table of Allan-variance coefficients
# --------------------------------------------------------------------------

@pytest.mark.parametrize("term, b", [("white", -2), ("flicker", -3), ("rate_walk", -4)])
def test_the_derived_allan_variance_is_allantools_table(term, b):
    """σ²(τ) from the IEEE 952 PSD integral against allantools' (Dawkins 2007) prefactors,
    with the one-sided frequency PSD h_a = 2·S of the two-sided rate PSD."""
    import allantools
    tau0, tau = 0.01, 3.7
    av = AL.psd_allan_variance()[term].subs({AL.N: 1, AL.B: 1, AL.K: 1, AL.tau: tau})
    noise = allantools.Noise(nr=2, qd=1.0, b=b)
    # allantools' prediction for a unit qd, and the series' own one-sided PSD coefficient
    h = noise.frequency_psd_from_qd(tau0)
    a = b + 2
    S = AL.PSD[term].subs({AL.N: 1, AL.B: 1, AL.K: 1})
    scale = float(2 * S / AL.f ** a) / h            # qd that gives our unit coefficient
    predicted = noise.adev(tau0, tau) ** 2 * scale
    assert float(av) == pytest.approx(predicted, rel=1e-9)


def test_the_ieee_bias_instability_factor():
    c = AL.bias_instability_factor()
    assert sp.simplify(c ** 2 - 2 * sp.log(2) / sp.pi) == 0
    assert float(c) == pytest.approx(0.664, abs=5e-4)
    assert AL.reading_times() == {"white": 1, "rate_walk": 3}


def test_the_gauss_markov_allan_variance_has_its_limits():
    lim = AL.gauss_markov_limits()
    assert lim == {"short": sp.Rational(2, 3), "long": 2}
    x_star, peak = AL.gauss_markov_peak()
    av = AL.gauss_markov_allan_variance()
    for dx in (-0.05, 0.05):                        # a maximum
        assert float(sp.sqrt(av.subs(AL.x, x_star + dx))) < peak


# --------------------------------------------------------------------------
# the reader
# --------------------------------------------------------------------------

def _write(path, n=LOG.MIN_SAMPLES, rate=10.0, **change):
    t = np.arange(n) / rate
    data = {c: np.full(n, 0.01) for c in LOG.CHANNELS}
    LOG.write_log(path, t, data)
    return path


@pytest.mark.parametrize("make, needle", [
    (lambda p: p.mkdir(), r"is a directory"),
    (lambda p: None, r"not found"),
    (lambda p: p.write_bytes(b"time,gyro_x\x00\x01\x02"), r"a binary file"),
    (lambda p: p.write_bytes("time,gyro_x\n".encode() + b"\xff\xfe\n"), r"not UTF-8"),
    (lambda p: p.write_text(""), r"empty"),
    (lambda p: p.write_text("time,gyro_x,gyro_y,gyro_z,accel_x,accel_y\n1,2,3,4,5,6\n"),
     r"missing column 'accel_z'"),
    (lambda p: p.write_text("time,gyro_x,gyro_y,gyro_z,accel_x,accel_y,accel_q\n"), r"'accel_q' is not one of"),
    (lambda p: p.write_text("time,gyro_x [blorb],gyro_y,gyro_z,accel_x,accel_y,accel_z\n"),
     r"'blorb' is not a unit pint knows"),
    (lambda p: p.write_text("time,gyro_x [m],gyro_y,gyro_z,accel_x,accel_y,accel_z\n"),
     r"'m' is not convertible to rad/s"),
    (lambda p: p.write_text("time,gyro_x,gyro_y,gyro_z,accel_x,accel_y,accel_z\n0,1,1,1,1,1,1\n"), r"too short"),
])
def test_a_bad_log_is_one_line(tmp_path, make, needle):
    path = tmp_path / "log.csv"
    make(path)
    with pytest.raises(LOG.LogError, match=needle) as exc:
        LOG.read_log(path)
    assert "\n" not in str(exc.value) and str(path) in str(exc.value)


def test_a_non_numeric_value_names_its_row_and_column(tmp_path):
    path = _write(tmp_path / "log.csv")
    lines = path.read_text().splitlines()
    cells = lines[5].split(",")
    cells[3] = "abc"
    lines[5] = ",".join(cells)
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(LOG.LogError, match=r"row 6, column 'gyro_z': 'abc' is not a finite number"):
        LOG.read_log(path)


def test_a_log_must_be_uniformly_sampled(tmp_path):
    t = np.arange(LOG.MIN_SAMPLES) / 10.0
    t[100:] += 0.05
    LOG.write_log(tmp_path / "log.csv", t, {c: np.zeros(len(t)) for c in LOG.CHANNELS})
    with pytest.raises(LOG.LogError, match=r"uniformly sampled"):
        LOG.read_log(tmp_path / "log.csv")


def test_units_in_the_header_are_converted(tmp_path):
    n = LOG.MIN_SAMPLES
    data = {c: np.full(n, 1.0) for c in LOG.CHANNELS}
    LOG.write_log(tmp_path / "log.csv", np.arange(n) * 0.01, data,
                units={"gyro_x": (180 / math.pi, "deg/s"), "accel_y": (1 / 9.80665, "g0")})
    log = LOG.read_log(tmp_path / "log.csv")
    assert log.rate == pytest.approx(100.0)
    assert np.allclose(log.data["gyro_x"], 1.0) and np.allclose(log.data["accel_y"], 1.0)


# --------------------------------------------------------------------------
# the fit recovers known parameters within its intervals
# --------------------------------------------------------------------------

#: each term dominates several octaves of a 1.8 h log at 10 Hz
GYRO = (1e-3, 2.75e-4, 1.83e-5)
ACCEL = (2e-3, 5.5e-4, 3.66e-5)


def test_the_fit_recovers_known_parameters_within_its_intervals():
    n, rate = 2 ** 16, 10.0
    inside = {nm: 0 for nm in "NBK"}
    total = 0
    widths = []
    for seed in range(5):
        t, data = LOG.simulate(n, rate, GYRO, ACCEL, seed=seed)
        for c in LOG.CHANNELS:
            f = LOG.fit_channel(data[c], rate, c)
            true = GYRO if c.startswith("gyro") else ACCEL
            for nm, v in zip("NBK", true):
                lo, hi = f.interval[nm]
                inside[nm] += lo <= v <= hi
                if f.resolved[nm] and lo > 0:
                    widths.append((nm, hi / lo))
            total += 1
    # 95 % intervals over 30 independent fits: at least 25 cover (binomial, 1 % tail)
    assert all(k >= 25 for k in inside.values()), inside
    # and they are not vacuous: N within a few %, B within tens of % (where resolved)
    assert max(w for nm, w in widths if nm == "N") < 1.15
    assert max(w for nm, w in widths if nm == "B") < 2.0


def test_a_term_the_log_does_not_reach_gets_an_upper_bound():
    n, rate = 2 ** 14, 10.0
    t, data = LOG.simulate(n, rate, (1e-3, 2.75e-4, 1e-9), ACCEL, seed=7)
    f = LOG.fit_channel(data["gyro_x"], rate, "gyro_x")
    assert not f.resolved["K"] and f.interval["K"][0] == 0.0 and f.interval["K"][1] > 1e-9
    assert f.resolved["N"] and f.resolved["B"]


# --------------------------------------------------------------------------
# predict --log
# --------------------------------------------------------------------------

def _cli(*args):
    return subprocess.run([sys.executable, "-m", "derivations", *args], capture_output=True,
                          text=True, cwd=ROOT)


@pytest.fixture(scope="module")
def good_log(tmp_path_factory):
    path = tmp_path_factory.mktemp("log") / "imu.csv"
    t, data = LOG.simulate(2 ** 14, 10.0, GYRO, ACCEL, seed=2)
    LOG.write_log(path, t, data)
    return path


def test_predict_log_shows_the_fitted_figures(good_log):
    r = _cli("predict", "--log", str(good_log))
    assert r.returncode == 0, r.stderr
    for c in LOG.CHANNELS:
        assert f"| {c} |" in r.stdout
    assert "gyro.arw" in r.stdout and "k·σ of δp" in r.stdout and "e-0" not in r.stdout
    assert "Against the requirements it tests" in r.stdout and "| gyro.arw | " in r.stdout
    assert "does not meet" in r.stdout


def test_predict_log_json(good_log):
    r = _cli("predict", "--log", str(good_log), "--format", "json")
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    assert set(d) == {"log", "channels", "rows", "parameters", "requirements"}
    g = d["channels"]["gyro_x"]["N"]
    assert g["interval"][0] <= g["value"] <= g["interval"][1]
    assert d["rows"]["gyro.bias_instability"]["model"] > d["rows"]["gyro.bias_instability"]["fitted"]


def test_predict_log_judges_the_requirements_a_log_tests(good_log):
    """Each random row at its limit in the declared statistic (the one the table
    prints), judged by its test method: the upper confidence limit within the limit,
    on a long enough log. This log (simulated, about half an hour) is far too noisy
    for the gyro limits and too short to show the accelerometer ones."""
    from derivations.specification import budget, datasheet, params
    p = params.load()
    assert p.statistic == "bound"
    d = json.loads(_cli("predict", "--log", str(good_log), "--format", "json").stdout)
    req = d["requirements"]
    assert set(req) == set(LOG.ROWS) and d["parameters"]["statistic"] == p.statistic
    limits = budget.bounds(p)
    for row, r in req.items():
        assert r["limit"] == pytest.approx(limits[row], rel=1e-12)
        assert r["needed_s"] == pytest.approx(datasheet.test_method(row, p, limits)["duration_s"])
        assert r["verdict"] in LOG.VERDICTS and len(r["axes"]) == 3
    assert req["gyro.arw"]["verdict"] == "does not meet"
    assert req["accel.vrw"]["verdict"] == "not shown" and "the log lasts" in req["accel.vrw"]["why"]


def _channels(sensor_value, lo, hi):
    return {c: {"N": {"value": sensor_value, "interval": [lo, hi]},
                "B": {"value": sensor_value, "interval": [lo, hi]}} for c in LOG.CHANNELS}


@pytest.mark.parametrize("limit, hours, verdict, why", [
    (2.0, 10.0, "meets", "within the limit"),
    (0.5, 10.0, "does not meet", "lower confidence limit exceeds"),
    (0.5, 0.1, "does not meet", "lower confidence limit exceeds"),     # a short log still fails
    (1.1, 10.0, "not shown", "straddles"),
    (2.0, 0.1, "not shown", "the log lasts 0.1 h"),
])
def test_a_log_meets_a_limit_only_by_its_upper_confidence_limit(limit, hours, verdict, why):
    data = {"log": {"duration_s": hours * 3600.0}, "channels": _channels(1.0, 0.9, 1.2)}
    tests = {k: {"duration_s": 3600.0} for k in LOG.ROWS}
    got = LOG.judge(data, {"gyro.arw": limit, "accel.vrw": limit, "gyro.bias_instability": 1e9,
                           "accel.bias_instability": 1e9}, tests)
    assert got["gyro.arw"]["verdict"] == verdict and why in got["gyro.arw"]["why"]
    assert got["accel.vrw"]["verdict"] == verdict


def test_a_bias_instability_is_judged_as_the_filter_sees_it():
    from derivations.specification.filter_figures import gauss_markov_factors
    per_B = gauss_markov_factors()["sigma_per_B"]
    assert per_B > 1.05                           # the conversion matters at this limit
    data = {"log": {"duration_s": 1e6}, "channels": _channels(1.0, 0.9, 1.0)}
    tests = {k: {"duration_s": 3600.0} for k in LOG.ROWS}
    got = LOG.judge(data, {k: 1.01 for k in LOG.ROWS}, tests)
    assert got["gyro.arw"]["verdict"] == "meets"                  # N as fitted: 1.0 ≤ 1.01
    assert got["gyro.bias_instability"]["verdict"] != "meets"     # σ = (c/p)·B > 1.01
    assert got["gyro.bias_instability"]["axes"]["gyro_x"]["interval"][1] == pytest.approx(per_B)


def _file(d, content):
    path = d / "f.csv"
    path.write_bytes(content)
    return path


@pytest.mark.parametrize("make, needle", [
    (lambda d: d, "is a directory"),
    (lambda d: _file(d, b"\x00\x01"), "a binary file"),
    (lambda d: _file(d, b"time,gyro_x\n"), "missing column"),
    (lambda d: _file(d, (",".join(LOG.COLUMNS) + "\n1,2,3,4,5,6,7\n").encode()), "too short"),
    (lambda d: _file(d, (",".join(LOG.COLUMNS) + "\n1,2,x,4,5,6,7\n").encode()), "not a finite number"),
])
def test_predict_log_bad_file_is_one_line_exit_2(tmp_path, make, needle):
    path = make(tmp_path)
    r = _cli("predict", "--log", str(path))
    assert r.returncode == 2 and needle in r.stderr and r.stderr.count("\n") == 1
    assert "Traceback" not in r.stderr


def test_predict_log_is_not_mixed_with_a_product(good_log):
    r = _cli("predict", "--log", str(good_log), "--product", "HG1700")
    assert r.returncode == 2 and "--log: give either" in r.stderr


def test_predict_log_on_an_ascii_terminal(good_log):
    import os
    env = dict(os.environ, PYTHONIOENCODING="ascii")
    for fmt in ("md", "json"):
        r = subprocess.run([sys.executable, "-m", "derivations", "predict", "--log", str(good_log),
                            "--format", fmt], capture_output=True, text=True, cwd=ROOT, env=env)
        assert r.returncode == 0 and r.stderr == "", r.stderr
        r.stdout.encode("ascii")
