"""The verdict of a unit (issue 21): the budget's joint model, meets / fails /
cannot say, like with like, the linear model's edge, and predict's front end."""
import json
import math
import stat

import numpy as np
import pytest

from derivations.cli import main
from derivations.specification import budget as BU
from derivations.specification import envelope as E
from derivations.specification import params, products, spec
from derivations.specification import random_rows as RR
from derivations.specification import verdict as V

P = params.load()
ALLOCATED = BU.bounds(P)


def _products():
    return {pr.name: pr for pr in products.load()}


# --- the joint model is the budget's -----------------------------------------------

def test_the_allocated_limits_reach_exactly_the_budget_peak():
    # every row at its allocated (jointly sufficient) limit: the budget found them so
    # that the joint worst case over the flights is (1 - m)·δr; the verdict flies the
    # same model, so it must find that peak (the enumerated flights; the budget also
    # searched refined ones, which can only be higher)
    j = V.joint(P, ALLOCATED)
    assert j.peak / P.delta_r <= 1 - P.margin + 1e-9
    # (5e-3: the heading row at the loss peaks between the grid's turn angles, and the
    # budget's refined governing flight is not among the enumerated ones)
    assert j.peak / P.delta_r == pytest.approx((1 - P.margin) * BU.allocate(P).peak, rel=5e-3)
    assert j.flights == len(E.flights(P))


def test_a_single_row_alone_reaches_its_own_published_bound():
    # one deterministic row at its published (alone) bound spends (1 - m)·δr on its
    # governing flight (the published bound's search refined that flight beyond the
    # enumerated ones: on these the peak is at most that, and within a per cent)
    for key in ("gyro.drift", "accel.bias", "gyro.misalignment"):
        j = V.joint(P, {key: spec.bound(key, P)})
        assert (1 - P.margin) * 0.99 <= j.peak / P.delta_r <= 1 - P.margin + 1e-9, key
        assert j.dominant == key and j.share(key) == pytest.approx(1.0)


def test_the_random_part_is_k_sigma_of_the_rss():
    # one random row at its single bound: k·max σ = δr (held within the outage)
    j = V.joint(P, {"gyro.bias_instability": RR.bound("gyro.bias_instability", P)})
    assert j.peak == pytest.approx(P.delta_r, rel=1e-3)
    assert j.deterministic == 0.0 and j.random == pytest.approx(j.peak)
    both = V.joint(P, {k: RR.bound(k, P) for k in ("gyro.arw", "gyro.bias_instability")})
    sig = {k: RR.unit_sigma(k, P, np.array([j.time]))[0] * RR.bound(k, P)
           for k in ("gyro.arw", "gyro.bias_instability")}
    rss = RR.k_factor(P.random_reading) * math.sqrt(sum(v ** 2 for v in sig.values()))
    assert both.random >= rss * (1 - 1e-6)


def test_shares_add_up_and_the_joint_signs_are_worse_than_any_row_alone():
    pr = _products()["STIM300"]
    v = V.for_product(pr, P)
    j = v.main.joint
    assert sum(dict(j.shares).values()) == pytest.approx(1.0, rel=1e-9)
    alone = max(V.joint(P, {k: x}).peak for k, x in v.main.figures.items() if x)
    assert j.peak > alone


def test_time_to_delta_r_is_the_first_crossing():
    v = V.for_product(_products()["MTi-300"], P)
    j = v.main.joint
    assert j.first_reach is not None and j.first_reach < P.outage
    t, D, R, _ = j.series
    # on the governing flight δr is not reached before the earliest crossing
    tot = np.asarray(D) + np.asarray(R)
    assert np.all(tot[np.asarray(t) < j.first_reach - 1e-9] < P.delta_r)


# --- the verdicts the issue asks for -----------------------------------------------

def test_every_product_has_a_verdict_and_the_named_ones_are_right():
    prods = _products()
    out = {n: V.for_product(pr, P) for n, pr in prods.items()}
    assert set(out) == set(prods)
    hg = out["HG9900"]
    assert hg.meets is None and hg.conditional and hg.missing        # meets on condition
    assert [s.name for s in hg.scenarios] == ["missing at zero", "missing at the allocated values"]
    assert out["MPU-6050"].meets is False
    mti = out["MTi-300"]
    # judged with its random figures: never a silent 0 m
    assert mti.meets is False and mti.main.joint.peak > P.delta_r
    assert mti.main.joint.dominant in V.RAND_KEYS
    for v in out.values():
        assert v.word in (V.MEETS, V.FAILS, V.CANNOT_SAY)
        assert all(math.isfinite(s.joint.peak) for s in v.scenarios)


def test_a_turn_on_bias_enters_as_its_residual_at_the_loss():
    """A turn-on repeatability is estimated by the aided filter before the loss: the
    verdict uses k·σ of the covariance analysis' residual of that bias at the loss
    (the largest axis), not the figure, and says so."""
    from derivations.specification import aided as AD, filter_figures as FF
    pr = _products()["STIM300"]
    stim = V.for_product(pr, P)
    assert "accel.bias" not in stim.missing
    assert "residual at the loss" in dict(stim.caveats)["accel.bias"]
    imu, _ = FF.convert(pr.figures, P)
    res = AD.analyse(imu, P).residuals()
    k = RR.k_factor(P.random_reading)
    resid = k * max(res[f"accel bias {a}"] for a in "XYZ")
    assert stim.main.figures["accel.bias"] == pytest.approx(resid, rel=1e-12)
    assert resid / k < 0.5 * pr.figures["accel.bias"].value  # the filter did estimate it (σ against σ)
    assert stim.status["accel.bias"] == (V.MET if resid <= ALLOCATED["accel.bias"] else V.NOT_MET)


def test_the_outage_starts_from_the_state_the_filter_achieves():
    """The verdict's initial.* rows are k·σ of the covariance analysis' heading and
    velocity at the loss for the product's figures; with them the joint peak is larger
    than from a perfect state, and the initial rows are judged against their limits."""
    from derivations.specification import aided as AD, filter_figures as FF
    pr = _products()["HG1700"]
    v = V.for_product(pr, P)
    imu, _ = FF.convert(pr.figures, P)
    res = AD.analyse(imu, P).residuals()
    k = RR.k_factor(P.random_reading)
    assert v.achieved.values["initial.heading"] == pytest.approx(k * res["heading"], rel=1e-12)
    assert v.achieved.values["initial.velocity"] == pytest.approx(
        k * max(res["velocity N1"], res["velocity E1"]), rel=1e-12)
    s = v.main
    assert s.figures["initial.heading"] == v.achieved.values["initial.heading"] > 0
    perfect = V.joint(P, {**s.figures, "initial.heading": 0.0, "initial.velocity": 0.0})
    assert s.joint.peak > perfect.peak
    assert s.joint.share("initial.heading") > 0
    for key in V.INITIAL_KEYS:
        want = V.MET if v.achieved.values[key] <= ALLOCATED[key] else V.NOT_MET
        assert v.status[key] == want
    # typed, the errors at the loss replace the analysis'
    t = V.for_figures({**ALLOCATED, "initial.heading": 0.0, "initial.velocity": 0.0}, P)
    assert t.main.figures["initial.heading"] == 0.0 and t.achieved.typed


def test_cannot_say_gives_both_and_calls_neither_the_prediction(capsys):
    assert main(["predict", "--product", "HG9900"]) == 0
    out = capsys.readouterr().out
    assert "CANNOT SAY" in out and "missing at zero" in out and "missing at the allocated values" in out
    assert "Neither line is a prediction" in out


def test_monotone_fails_with_missing_at_zero():
    # a unit that fails with its missing figures at zero fails whatever they are
    v = V.for_figures({"gyro.misalignment": 10 * ALLOCATED["gyro.misalignment"]}, P)
    assert v.meets is False and len(v.scenarios) == 1


def test_every_figure_at_the_allocated_value_meets_and_a_tenth_above_fails():
    assert V.for_figures(ALLOCATED, P).meets is True
    assert V.for_figures({k: 1.1 * x for k, x in ALLOCATED.items()}, P).meets is False


# --- the linear model's edge, and nothing non-finite ----------------------------------

@pytest.mark.parametrize("drift", ["1e6 deg/h", "1e308 deg/h"])
def test_beyond_the_linear_model_never_prints_a_huge_or_non_finite_number(drift, capsys):
    assert main(["predict", "--gyro-drift", drift]) == 0
    out = capsys.readouterr()
    assert "beyond the linear model (> " in out.out
    assert "RuntimeWarning" not in out.err and out.err == ""
    assert not any(len(w.replace(",", "")) >= 9 and w.replace(",", "").isdigit()
                   for w in out.out.split())
    assert main(["predict", "--gyro-drift", drift, "--format", "json"]) == 0
    text = capsys.readouterr().out
    assert "Infinity" not in text and "NaN" not in text
    data = json.loads(text)
    assert data["verdict"]["meets"] is False and data["verdict"]["peak_ratio"] is None
    assert data["verdict"]["peak_ratio_at_least"] > 1


def test_mpu6050_prints_no_nine_digit_distance(capsys):
    assert main(["predict", "--product", "MPU-6050"]) == 0
    out = capsys.readouterr().out
    km = [float(w.replace(",", "")) for w, u in zip(out.split(), out.split()[1:]) if u.startswith("km")
          and w.replace(",", "").replace(".", "").isdigit()]
    assert km and max(km) < 1e4


def test_json_verdict_section(capsys):
    assert main(["predict", "--product", "MTi-300", "--format", "json"]) == 0
    data = json.loads(capsys.readouterr().out)
    v = data["verdict"]
    assert set(v) >= {"meets", "reading", "peak_ratio", "missing", "dominant"}
    assert v["meets"] is False and v["peak_ratio"] > 1 and v["dominant"] == "gyro.bias_instability"
    assert v["reading"]["horizon"] == P.horizon and v["reading"]["probability_reading"] == P.random_reading
    assert "gyro.drift" in v["missing"]
    assert data["figures"]["gyro.arw"]["status"] == "not met"


def test_the_reading_holds_the_drift_to_the_outage(capsys):
    # HG1700 (issue 21): 156 km at 49 min on the five fixed flights; within the outage
    # the joint model reads every row within [0, t_out]
    v = V.for_product(_products()["HG1700"], P)
    assert v.main.joint.time <= P.outage + 1e-9
    assert main(["predict", "--product", "HG1700", "--horizon", "worst", "--format", "json"]) == 0
    assert json.loads(capsys.readouterr().out)["verdict"]["reading"]["horizon"] == "worst"


# --- one input front end ----------------------------------------------------------

@pytest.mark.parametrize("argv, phrase", [
    (["predict", "--gyro-drift", "0.1 Hz"], "--gyro-drift: '0.1 Hz' is not convertible to rad/s"),
    (["predict", "--gyro-scale-factor", "30 deg"], "--gyro-scale-factor: '30 deg' is not a ratio"),
    (["predict", "--gyro-misalignment", "5 %"], "is a ratio, not an angle"),
    (["predict", "--gyro-arw", "1 deg/h"], "--gyro-arw"),
    (["predict", "--product", "HG9900", "--bank", "1 deg"], "manoeuvres.bank"),
    (["predict", "--product", "HG9900", "--speed", "100 m/s"], "flight.speed"),
    (["predict", "--product", "HG9900", "--delta-v", "700 m/s"], "manoeuvres.delta_v"),
    (["predict", "--product", "HG9900", "--product", "HG1700"], "--product: given twice"),
    (["predict", "--gyro-drift", "1 deg/h", "--gyro-drift", "2 deg/h"], "--gyro-drift: given twice"),
    (["predict", "--product", "HG9900", "--horizon", "later"], "--horizon"),
    (["predict", "--product", "HG9900", "--allocation", "fair"], "--allocation"),
    (["predict", "--product", "HG9900", "--turn-angle", "0.1 deg"], "turn_angle"),
    (["predict", "--product", "HG9900", "--speed-min", "10 m/s"], "speed_min"),
    (["predict", "--product", "nope"], "--product: 'nope' is not in the products file"),
    (["predict", "--gyro-drift", "fast"], "--gyro-drift"),
    (["predict", "--accel-bias", "1 m"], "not convertible to m/s^2"),
    (["predict"], "give --product NAME or at least one figure"),
    (["predict", "--product", "HG9900", "--format", "xml"], "--format"),
    (["predict", "--product", "HG9900", "--delta-r", "-1 m"], "delta_r"),
    (["predict", "--product", "HG9900", "--delta-r", "100 km", "--outage", "10 s"], "small-error model"),
])
def test_bad_input_is_one_line_and_exit_2(argv, phrase, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert phrase in err and err.count("\n") == 1 and "Traceback" not in err


@pytest.mark.parametrize("option, value", [
    ("--bank", "1 deg"), ("--speed", "100 m/s"), ("--delta-v", "700 m/s"),
    ("--delta-r", "100 km"), ("--turn-angle", "0.1 deg"), ("--horizon", "later")])
def test_predict_refuses_what_table_refuses(option, value, capsys):
    extra = ["--outage", "10 s"] if option == "--delta-r" else []
    assert main(["table", option, value] + extra) == 2
    t_err = capsys.readouterr().err
    assert main(["predict", "--product", "HG9900", option, value] + extra) == 2
    assert capsys.readouterr().err == t_err


def _write_products(tmp_path, text):
    path = tmp_path / "products.yml"
    path.write_text(text, encoding="utf-8")
    return path


def test_a_duplicate_key_in_the_products_file_is_refused(tmp_path, capsys):
    text = products.DEFAULT_FILE.read_text(encoding="utf-8").replace(
        '        value: "0.0035 deg/hour"\n',
        '        value: "0.0035 deg/hour"\n        value: "0 deg/hour"\n', 1)
    path = _write_products(tmp_path, text)
    assert main(["predict", "--product", "HG9900", "--products", str(path)]) == 2
    err = capsys.readouterr().err
    assert "given twice" in err and err.count("\n") == 1


def test_a_directory_binary_or_unreadable_products_file_is_exit_2(tmp_path, capsys):
    binary = tmp_path / "bin.yml"
    binary.write_bytes(b"\x00\x01products")
    locked = _write_products(tmp_path, "products: []\n")
    locked.chmod(0)
    cases = [(tmp_path, "is a directory"), (binary, "a binary file")]
    import os
    if os.geteuid() != 0:
        cases.append((locked, "cannot be read"))
    for path, phrase in cases:
        assert main(["predict", "--product", "HG9900", "--products", str(path)]) == 2, path
        err = capsys.readouterr().err
        assert phrase in err and err.count("\n") == 1 and "internal error" not in err
    locked.chmod(stat.S_IRUSR | stat.S_IWUSR)


def test_ascii_terminal_gets_ascii(monkeypatch, capsys):
    import io
    import sys
    buf = io.BytesIO()
    out = io.TextIOWrapper(buf, encoding="ascii", errors="strict")
    monkeypatch.setattr(sys, "stdout", out)
    assert main(["predict", "--product", "STIM300"]) == 0
    out.flush()
    text = buf.getvalue().decode("ascii")
    assert "Verdict for STIM300: FAILS" in text and "sigma" in text


# --- the compliance matrix and the requirement objects --------------------------------

def test_the_matrix_has_every_product_every_requirement_and_the_unit_last():
    verdicts = V.every_product(P)
    m = V.matrix(verdicts)
    assert list(m.columns) == [pr.name for pr in products.load()]
    assert list(m.index) == list(V.ALL_KEYS) + list(V.INITIAL_KEYS) + ["unit"]
    # a turn-on repeatability is judged as its residual at the loss, never "not comparable"
    stim = verdicts["STIM300"]
    assert m.loc["accel.bias", "STIM300"] == (V.MET if stim.main.figures["accel.bias"]
                                              <= ALLOCATED["accel.bias"] else V.NOT_MET)
    for key in V.INITIAL_KEYS:                 # the aided solution against its requirement
        assert m.loc[key, "HG1700"] == (V.MET if verdicts["HG1700"].achieved.values[key]
                                        <= ALLOCATED[key] else V.NOT_MET)
    assert m.loc["gyro.misalignment", "HG9900"] == V.NOT_PUBLISHED
    assert m.loc["unit", "MPU-6050"] == V.FAILS
    assert m.loc["unit", "HG9900"] == "cannot say (meets on condition)"
    # a figure's status is its value against the allocated limit
    hg = verdicts["HG1700"]
    assert (m.loc["gyro.drift", "HG1700"] == V.MET) == (hg.judged["gyro.drift"].value
                                                       <= ALLOCATED["gyro.drift"])


def test_each_requirement_object_carries_its_compliance_and_links_the_matrix():
    from derivations.book import requirements as RQ
    verdicts = V.every_product(P)
    data = RQ.cli_json(P)
    text = RQ.myst(RQ.rows(P, data), P, RQ.unit(P, data), compliance=verdicts)
    blocks = [b for b in text.split("```{req}")[1:]]
    assert len(blocks) == 1 + len(V.ALL_KEYS) + len(V.INITIAL_KEYS)
    for b in blocks:
        assert ":compliance: " in b and "{ref}`the compliance matrix <compliance>`" in b
    assert "fails: " in RQ.compliance_text(verdicts, "unit")
    # without verdicts (a test project without the page) nothing links to it
    assert ":compliance:" not in RQ.myst(RQ.rows(P, data), P, RQ.unit(P, data))


def test_csv_has_every_row_and_the_verdict(capsys):
    import csv
    import io
    assert main(["predict", "--product", "STIM300", "--format", "csv"]) == 0
    rows = list(csv.DictReader(io.StringIO(capsys.readouterr().out)))
    assert [r["key"] for r in rows] == list(V.ALL_KEYS)
    assert {r["verdict"] for r in rows} == {"fails"}
    by = {r["key"]: r for r in rows}
    # a turn-on repeatability enters as its residual at the loss (used, judged against the limit)
    assert by["accel.bias"]["status"] in ("met", "not met") and by["accel.bias"]["used"] == "true"
    assert by["gyro.drift"]["value"] == "" and float(by["gyro.drift"]["allocated"]) > 0
    assert not any("nan" in v.lower() or "inf" in v.lower() for r in rows for v in r.values()
                   if v and v[0].isdigit())


def test_a_huge_typed_figure_writes_no_warning_in_a_fresh_process():
    # in-process, pytest collects warnings itself; a fresh process shows what a reader sees
    import subprocess
    import sys
    from pathlib import Path
    root = Path(__file__).resolve().parent.parent
    r = subprocess.run([sys.executable, "-m", "derivations", "predict", "--gyro-drift", "1e308 deg/h",
                        "--format", "json"], capture_output=True, text=True, cwd=root, timeout=600)
    assert r.returncode == 0 and r.stderr == ""
    assert "Infinity" not in r.stdout and "NaN" not in r.stdout
    assert json.loads(r.stdout)["verdict"]["meets"] is False


def test_a_datasheets_allan_minimum_enters_as_the_rows_gauss_markov_sigma():
    """issue 36, like with like: the bias-instability rows limit a Gauss–Markov σ; a
    datasheet's Allan minimum B enters the outage as σ = (c/p)·B (the aided filter's
    conversion too), and a typed figure, the row's own σ, enters as typed."""
    from derivations.specification import filter_figures as FF
    factor = FF.gauss_markov_factors()["sigma_per_B"]
    assert 1.07 < factor < 1.08
    j = V.classify("gyro.bias_instability", 2e-6, "in-run bias instability (Allan minimum)", "1 sigma")
    assert j.used and j.used_value == pytest.approx(factor * 2e-6) and "Allan-minimum" in j.why
    assert V.classify("gyro.bias_instability", 2e-6).used_value == 2e-6
    imu, _ = FF.convert({"gyro.bias_instability": (2e-6,) + V.TYPED_KINDS["gyro.bias_instability"]}, P)
    assert imu.gyro.gm_sigma == pytest.approx(2e-6)
    imu, _ = FF.convert({"gyro.bias_instability": (2e-6, "in-run bias instability (Allan minimum)",
                                                   "1 sigma")}, P)
    assert imu.gyro.gm_sigma == pytest.approx(factor * 2e-6)


def test_each_product_in_the_probability_statistic_against_its_population():
    """Issue 36: every product read in the probability statistic (each figure a 1σ,
    the turn-on biases and the state at the loss the aided filter's residual 1σ, a
    Gauss–Markov row σ = 1.076·B), and a population of 400 of its units flown in the
    strapdown simulation on the verdict's governing flight: at the linear model's worst
    time the simulation is not above it by more than the model margin (at the quantile's
    lower confidence limit), and within 10 % of it but
    where a noise row leads a turning flight's covariance (there the linear model is
    the larger). The HG1700 is far inside δr in that statistic where the bound
    statistic fails it."""
    from derivations.specification import filter_figures as FF
    from derivations.specification import probability as PS
    from derivations.verification import monte_carlo as MC
    p = params.load()
    verdicts = V.every_product(p)
    for name, v in verdicts.items():
        r = PS.for_verdict(v, p)
        sig = dict(r.sigmas)
        for k, j in v.judged.items():
            if k in V.GM_ROWS and j.used and j.kind in FF.IN_RUN:
                assert sig[k] == pytest.approx(1.076 * j.value, rel=1e-3)
            if k in V.BIAS_ROWS and j.kind in FF.TURN_ON and v.achieved:
                assert sig[k] == v.achieved.sigma[k]
        m = MC.population(p, r.governing, sigma=r.sigmas)
        assert m.linear_ratio == pytest.approx(r.ratio, rel=1e-6)
        j = int(np.argmax(m.linear))
        assert m.lower[j] <= m.linear[j] * (1 + p.margin), name
        if abs(m.agreement - 1) > 0.10:
            assert r.shares[0][0] in V.RAND_KEYS and not r.governing.family == "straight", name
    hg = PS.for_verdict(verdicts["HG1700"], p)
    assert verdicts["HG1700"].meets is False and hg.ratio < 0.75 and hg.meets is None


def test_a_product_whose_published_figures_are_all_typed_over_gets_a_verdict():
    """Typed random figures override every figure a product publishes: the filter then
    reads (SI, kind, statistic) tuples only, and must read them as the product's, not
    wrap them again as typed numbers (that raised a TypeError)."""
    import dataclasses
    pr = _products()["STIM300"]
    arw = pr.figures["gyro.arw"]
    only_arw = dataclasses.replace(pr, figures={"gyro.arw": arw})
    typed = {"gyro.arw": 2 * arw.value}
    v = V.for_product(only_arw, P, overrides=typed)
    alone = V.for_figures(typed, P)
    assert v.main.figures["gyro.arw"] == pytest.approx(2 * arw.value)
    assert v.main.joint.peak == pytest.approx(alone.main.joint.peak, rel=1e-9)
