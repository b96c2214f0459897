"""Error budget: allocation arithmetic, weights validation, the simulated combined check, CLI."""
import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

from derivations import budget as BU, params, spec

ROOT = Path(__file__).resolve().parent.parent
P = params.load(ROOT / "parameters.yml")


def test_equal_allocation_is_spec_over_sqrt6():
    a = BU.rss_allocation(P, "equal")
    for k in spec.ROW_KEYS:
        assert a[k] == pytest.approx(spec.bound(k, P) / math.sqrt(6), rel=1e-12)


def test_weighted_with_equal_weights_is_equal():
    q = P.with_overrides(allocation_weights={k: 3.5 for k in spec.ROW_KEYS})
    assert BU.rss_allocation(q, "weighted") == pytest.approx(BU.rss_allocation(q, "equal"), rel=1e-12)


def test_weighted_shares_normalised_and_proportional():
    s = BU.shares(P, "weighted")
    assert sum(v * v for v in s.values()) == pytest.approx(1.0)
    w = dict(P.allocation_weights)
    assert s["gyro.drift"] / s["accel.bias"] == pytest.approx(w["gyro.drift"] / w["accel.bias"])


@pytest.mark.parametrize("mutate, field", [
    (lambda d: d["allocation"]["weights"].update({"gyro.drift": -1}), "allocation.weights.gyro.drift"),
    (lambda d: d["allocation"]["weights"].update({"gyro.drift": 0}), "allocation.weights.gyro.drift"),
    (lambda d: d["allocation"]["weights"].update({"accel.bias": float("inf")}), "allocation.weights.accel.bias"),
    (lambda d: d["allocation"]["weights"].update({"accel.bias": "1"}), "allocation.weights.accel.bias"),
    (lambda d: d["allocation"]["weights"].update({"accel.bias": True}), "allocation.weights.accel.bias"),
    (lambda d: d["allocation"]["weights"].pop("gyro.misalignment"), "allocation.weights.gyro.misalignment"),
    (lambda d: d["allocation"]["weights"].update({"gyro.bias": 1}), "allocation.weights.gyro.bias"),
    (lambda d: d["allocation"].update(method="proportional"), "allocation.method"),
    (lambda d: d["allocation"].update(method="weighted", weights=None), "allocation.weights"),
    (lambda d: d["allocation"].update(extra=1), "allocation.extra"),
])
def test_bad_allocation_names_the_field(write_params, mutate, field):
    with pytest.raises(params.ParameterError) as exc:
        params.load(write_params(mutate))
    msg = str(exc.value)
    assert msg.startswith(field + ":") and "\n" not in msg


def test_allocation_section_is_optional(write_params):
    p = params.load(write_params(lambda d: d.pop("allocation")))
    assert p.allocation_method == "equal" and p.allocation_weights == ()
    with pytest.raises(params.ParameterError, match="^allocation.weights:"):
        BU.shares(p, "weighted")


def test_allocated_bounds_meet_delta_r_in_simulation():
    # reduced step (0.5 s), all 24 components, worst signs, composite flight
    a = BU.allocation(P, "equal", dt=0.5)
    c = BU.combined(P, a.bounds, dt=0.5)
    assert 0.9 <= c.ratio <= 1.0
    assert 0.9 <= c.all_at_once_ratio <= 1.0      # the physical all-at-once run
    # the separate bounds together exceed δr, and the worst case ≤ the linear sum of rows
    s = BU.combined(P, dt=0.5, check=False)
    assert s.ratio > 1.5
    assert s.ratio <= s.sum_of_rows * (1 + 1e-9)
    # scaling the magnitudes scales the superposed worst case (linearity used by the calibration)
    half = BU.combined(P, {k: 0.5 * v for k, v in a.bounds.items()}, dt=0.5, check=False)
    assert half.ratio == pytest.approx(0.5 * c.ratio, rel=1e-9)


def test_worst_signs_are_the_maximum_on_a_small_case():
    import itertools
    import numpy as np
    rng = np.random.default_rng(1)
    C = rng.normal(size=(5, 7, 2))
    s = BU._worst_signs(C, np.ones(7, bool))
    got = np.max(np.hypot(*np.tensordot(s, C, axes=1).T))
    brute = max(np.max(np.hypot(*np.tensordot(np.array(x), C, axes=1).T))
                for x in itertools.product((1.0, -1.0), repeat=5))
    assert got == pytest.approx(brute, rel=1e-12)


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "derivations", *args], capture_output=True,
                          text=True, cwd=ROOT, timeout=300)


def test_cli_allocation_json_field():
    r = _cli("table", "--format", "json", "--allocation", "weighted")
    assert r.returncode == 0 and r.stderr == ""
    data = json.loads(r.stdout)
    a = BU.allocation(P, "weighted")
    for k, row in data["bounds"].items():
        assert {"si_unit", "paper", "spec", "display", "simulated_peak_ratio", "allocated"} <= set(row)
        assert row["allocated"] == pytest.approx(a.bounds[k], rel=1e-9)
        assert row["allocation_method"] == "weighted"
        assert row["allocated"] < row["spec"]


def test_cli_bad_allocation_exit_2():
    r = _cli("table", "--allocation", "fair")
    assert r.returncode == 2
    assert r.stdout == "" and len(r.stderr.strip().splitlines()) == 1 and "--allocation" in r.stderr
