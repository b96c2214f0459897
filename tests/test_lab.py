"""The lab: nothing of the simulation before a prediction; a verdict after; the
page's widget carries the generated closed forms and the simulated curves."""
import json
import math
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from derivations import codegen
from derivations.book import lab
from derivations.generated import table_bounds as G
from derivations.specification import params
from derivations.theory import bounds as B
from derivations.theory import symbols as S

P = params.load()


@pytest.mark.parametrize("peak, time", [("", ""), ("12 km", ""), ("", "40 min"), ("twelve", "40 min")])
def test_without_a_prediction_nothing_is_simulated(monkeypatch, peak, time):
    def forbidden(*a, **k):
        raise AssertionError("the simulation ran before a prediction")
    monkeypatch.setattr(lab, "simulate", forbidden)
    monkeypatch.setattr(lab, "closed_form", forbidden)
    r = lab.reveal("accel.bias", "100 ug0", peak, time, P)
    assert not r.shown
    md = r._repr_markdown_()
    assert md.startswith("**Not revealed.**") and "km" not in md.split("e.g.")[0].replace("12 km", "")


def test_a_prediction_gets_a_verdict_within_the_tolerance():
    b = 100 * 9.80665e-6
    cf = lab.closed_form("accel.bias", b, P)
    sim = lab.simulate("accel.bias", b, P)
    good = lab.reveal("accel.bias", "100 ug0", f"{sim.peak / 1e3:.3f} km", f"{sim.peak_time / 60:.2f} min", P)
    assert good.shown and good.verdict().startswith("✔")
    bad = lab.reveal("accel.bias", "100 ug0", f"{2 * sim.peak / 1e3:.3f} km", f"{sim.peak_time / 60:.2f} min", P)
    assert bad.verdict().startswith("✘")
    # the closed form predicts the simulation within the lab's tolerance
    assert abs(cf.peak / sim.peak - 1) < lab.TOLERANCE["peak"]
    assert abs(cf.peak_time - sim.peak_time) < lab.TOLERANCE["time_s"]


@pytest.mark.parametrize("key", B.ROW_KEYS)
def test_the_generated_responses_are_the_derived_ones(key):
    row = B.rows()[key]
    f = G.RESPONSES[f"{key.replace('.', '_')}_response"]
    args = dict(delta_r=P.delta_r, t_out=P.outage, gamma=P.bank, dV=abs(P.delta_v), V=P.speed,
                R=P.radius, g=P.gravity)
    ref = sp.lambdify((S.t, S.bound), row.response.subs({S.R: P.radius, S.g: P.gravity, S.gamma: P.bank,
                                                         S.dV: abs(P.delta_v), S.V: P.speed}), "numpy")
    for t in (0.0, 100.0, 1234.5, 2500.0):
        assert math.isclose(float(f(t, 1e-5, **args)), float(ref(t, 1e-5)), rel_tol=1e-10, abs_tol=1e-12)


def test_the_widget_carries_per_unit_curves_that_scale_to_the_simulation():
    data = lab.widget_data(P)
    assert [r["key"] for r in data["rows"]] == list(B.ROW_KEYS)
    row = next(r for r in data["rows"] if r["key"] == "accel.bias")
    b = 2 * row["reference_si"]
    sim = lab.simulate("accel.bias", b, P)
    assert math.isclose(max(row["per_unit"]) * b, sim.peak, rel_tol=0.01)
    assert row["linearity"] < 0.01
    assert set(data["args"]) == set(codegen.ARG_NAMES)


def test_what_the_page_reveals_is_not_the_answer_of_the_lab_problems():
    """The lab's problems fly their own turn: the page's reveal at any figure (its
    closed form and its simulated curve, linear in the figure) is the lab's 180°
    flight, whose peak at the problem's figure misses the problem's key."""
    from derivations.book import problems
    from derivations.specification import predict as PR
    data = lab.widget_data(P)
    rows = {r["key"]: r for r in data["rows"]}
    for label, key in (("pr-lab-predict", "accel.bias"), ("pr-lab-run", "gyro.misalignment")):
        d = problems.data(label)
        assert d["turn_deg"] != 180
        b = PR.read_figure(key, d["figure"])
        revealed = {"simulated": max(rows[key]["per_unit"]) * b,
                    "closed form": lab.closed_form(key, b, P).peak}
        for what, peak in revealed.items():
            assert not problems.check_answer(label, f"{peak / 1e3:.3f} km").ok, (label, what)
        assert problems.check_answer(label, f"{problems.value(label):.3f} km").ok
    # and on the lab's own flight the reveal would have been the answer
    b = PR.read_figure("gyro.misalignment", problems.data("pr-lab-run")["figure"])
    assert math.isclose(lab.simulate("gyro.misalignment", b, P).peak,
                        max(rows["gyro.misalignment"]["per_unit"]) * b, rel_tol=0.01)


def test_the_simulated_turn_is_checked():
    with pytest.raises(ValueError, match="delta_psi"):
        lab.simulate("gyro.misalignment", 1e-5, P, delta_psi=0.0)


LAB_JS = Path(__file__).resolve().parent.parent / "engine" / "lab.js"


def _node(expr: str):
    code = f"const L = require({json.dumps(str(LAB_JS))}); console.log(JSON.stringify({expr}));"
    out = subprocess.run(["node", "-e", code], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


@pytest.mark.skipif(shutil.which("node") is None, reason="needs Node (the system install brings it)")
def test_the_widget_refuses_figures_and_predictions_out_of_range():
    data = lab.widget_data(P)
    row = next(r for r in data["rows"] if r["key"] == "accel.bias")
    lim = _node(f"L.limits({json.dumps(row)})")
    # the figure up to a stated multiple of the row's one-manoeuvre bound, no further:
    # 10³⁰ µg and 1e308 (which overflowed to '– km' and a negative time) are refused
    assert math.isclose(lim["figure"], _node("L.FIGURE_LIMIT") * row["default"], rel_tol=5e-3)
    window_min = (row["time_s"][-1] - row["t_manoeuvre_s"]) / 60
    assert 0 < lim["time"] <= window_min
    typed = ["1e30", "1e308", "1e309", "-5", "0", "NaN", "Infinity", "1,5", "0x10", "", " 2 ",
             f"{lim['figure']}", f"{1.01 * lim['figure']}", "−3"]
    got = _node(f"{json.dumps(typed)}.map((t) => L.readValue(t, {lim['figure']}))")
    assert got == [None, None, None, None, None, None, None, None, None, None, 2.0,
                   lim["figure"], None, None]
    assert _node(f"L.readValue('40001', {lim['peak']})") is None
    assert _node(f"L.readValue('{lim['time'] + 1}', {lim['time']})") is None


def test_the_widget_says_after_the_manoeuvre_throughout():
    text = LAB_JS.read_text(encoding="utf-8")
    assert "after the loss" not in text
    assert text.count("after the manoeuvre") >= 3
