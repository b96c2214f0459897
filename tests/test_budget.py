"""The unit's joint budget: the exact worst direction, the linear programme, the
conservative alternative, weights validation, the CLI's budget fields."""
import itertools
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from derivations.specification import budget as BU
from derivations.specification import envelope as E
from derivations.specification import params, spec
from derivations.specification import random_rows as RR

ROOT = Path(__file__).resolve().parent.parent
P = params.load(ROOT / "parameters.yml")
#: a smaller envelope (one turn, no speed change): few flights, for brute force
SMALL = P.with_overrides(turns=1, speed_changes=0)


def _brute(C):
    """max over all 2^n sign patterns of |Σ sₐ Cₐ(t)|, per time (the definition)."""
    best = np.zeros(C.shape[1])
    for s in itertools.product((1.0, -1.0), repeat=C.shape[0]):
        v = np.tensordot(np.array(s), C, axes=1)
        best = np.maximum(best, np.hypot(v[:, 0], v[:, 1]))
    return best


@pytest.mark.parametrize("seed", range(6))
def test_support_is_the_worst_sign_pattern_exactly(seed):
    rng = np.random.default_rng(seed)
    C = rng.normal(size=(7, 40, 2)) * rng.uniform(0.1, 3.0, size=(7, 1, 1))
    C[2, 5] = 0.0                                   # a zero vector is allowed
    value, u, signs = BU.support(C)
    assert value == pytest.approx(_brute(C), rel=1e-12)
    # the direction and signs it returns realise the maximum
    got = np.abs(np.einsum("atc,tc->at", C, u)).sum(0)
    assert got == pytest.approx(value, rel=1e-12)
    v = np.einsum("at,atc->tc", signs, C)
    assert np.hypot(v[:, 0], v[:, 1]) == pytest.approx(value, rel=1e-12)


@pytest.mark.parametrize("seed", range(4))
def test_the_sorted_support_of_many_scalings_is_support_of_the_scaled_vectors(seed):
    """SortedSupport sorts the normals once; for every scaling x ≥ 0 (zeros and
    a negative one included: |x| is what counts) it gives support(C·x) exactly."""
    rng = np.random.default_rng(10 + seed)
    C = rng.normal(size=(7, 300, 2)) * rng.uniform(0.1, 3.0, size=(7, 1, 1))
    C[2, 5] = 0.0
    sup = BU.SortedSupport(C)
    for x in (rng.uniform(0.0, 2.0, 7), np.array([0, 1, 0, 0.5, 2, 0, 1.0]), np.ones(7)):
        value, u = sup.value(x)
        ref, uref, _ = BU.support(C * x[:, None, None])
        assert value == pytest.approx(ref, rel=1e-13, abs=1e-300) and value.max() > 0
        assert value == pytest.approx(_brute(C * x[:, None, None]), rel=1e-12)
        got = np.abs(np.einsum("atc,tc->at", C * x[:, None, None], u)).sum(0)
        assert got == pytest.approx(value, rel=1e-12)
    x = rng.uniform(0.0, 2.0, 7)
    assert sup.value(-x)[0] == pytest.approx(sup.value(x)[0], rel=1e-15)


@pytest.mark.parametrize("seed", range(3))
def test_the_compiled_arc_sums_are_the_array_form(seed):
    """budget._arc_sums (one compiled pass a column) gives _best_arc's value,
    direction and arc of the arcs' sums formed as arrays, ties included: axes
    in pairs, each the other turned by a right angle (the velocity row's two
    axes), whose arcs tie but for rounding and must give the first arc."""
    rng = np.random.default_rng(20 + seed)
    half = rng.normal(size=(4, 500, 2))
    C = np.concatenate([half, np.stack([-half[..., 1], half[..., 0]], axis=-1)])
    C[1, 7] = 0.0
    n, T, _ = C.shape
    x = rng.uniform(0.1, 2.0, n)
    order, s0 = BU._first_arc(C)
    steps = -2.0 * np.take_along_axis(s0, order, axis=0)[..., None] * \
        np.take_along_axis(C, order[..., None], axis=0)
    V = np.einsum("at,atc->tc", s0, C * x[:, None, None])[None] + np.concatenate(
        [np.zeros((1, T, 2)), np.cumsum(steps * x[order][..., None], axis=0)[:-1]], axis=0)
    value, u, k = BU._best_arc(V)
    got_value, got_u, got_k = BU._arc_sums(C, s0, order, steps, x, BU.ARC_TIE)
    assert got_value == pytest.approx(value, rel=1e-15)
    assert np.array_equal(got_k, k)
    assert got_u == pytest.approx(u, abs=1e-15)
    zero = BU._arc_sums(np.zeros((3, 2, 2)), np.ones((3, 2)), np.zeros((3, 2), dtype=np.int64),
                        np.zeros((3, 2, 2)), np.ones(3), BU.ARC_TIE)
    assert np.array_equal(zero[0], [0.0, 0.0]) and np.array_equal(zero[1], [[1.0, 0.0]] * 2)


def test_the_batch_load_is_the_support_of_each_flight(small_terms):
    """The batch's load (the sorted support of every column, once) is the support
    of each flight's own scaled terms, on the book's flights, with every row
    scaled and with a row at zero: to rounding (two normals within an ulp of
    each other can be crossed in the other order once an axis is scaled), and
    bit for bit on all but a few columns; the worst direction up to its sign."""
    batch = BU.Batch(small_terms)
    n = len(BU.KEYS)                                # the eight rows of the unit's budget
    for x in (np.linspace(0.2, 1.1, n), np.where(np.arange(n) == 2, 0.0, np.linspace(0.2, 1.1, n))):
        g, u = batch.load(x, 0.25)
        exact = total = 0
        for tm, s in zip(small_terms, batch.starts):
            ref, uref, _ = tm.load(x, 0.25)
            got = g[s:s + len(tm.time)]
            assert got == pytest.approx(ref, rel=1e-14, abs=1e-300)
            # the direction up to its sign (u and −u give the same sum; with a row at
            # zero the batch sums the other axes alone and may land on −u)
            du = np.minimum(np.abs(u[s:s + len(tm.time)] - uref).max(1),
                            np.abs(u[s:s + len(tm.time)] + uref).max(1))
            assert du.max() <= 1e-12
            exact += int(np.sum(got == ref))
            total += len(ref)
        # with a row at zero the batch sums the other axes alone (its support is
        # theirs), a grouping of the same sums that differs in the last bit more often
        assert exact >= (total - 5 if np.all(x > 0) else total - total // 1000)


@pytest.fixture(scope="module")
def small():
    return BU.allocate(SMALL)


@pytest.fixture(scope="module")
def small_terms():
    return [BU.terms(f, SMALL, SMALL.horizon) for f in E.flights(SMALL)]


def _dense_peak(terms, x, z, dirs=1024):
    """The unit's load on every enumerated flight over a grid of directions (not
    the programme's oracle): max over flights, times and directions. The grid
    is within 1 − cos(π/2048) ≈ 1.2e-6 of the exact maximum."""
    th = np.linspace(0.0, math.pi, dirs, endpoint=False)
    U = np.stack([np.cos(th), np.sin(th)])
    best = 0.0
    for tm in terms:
        C = tm.E * np.asarray(x)[tm.rows][:, None, None]
        g = np.abs(np.einsum("atc,cd->atd", C, U)).sum(0).max(axis=1) + z * tm.r
        best = max(best, float(g.max()))
    return best


def test_the_equal_allocation_holds_on_every_flight_and_uses_the_room(small, small_terms):
    peak = _dense_peak(small_terms, small.x, small.z)
    assert peak <= 1.0 + 1e-9
    assert peak >= 0.995                             # the limits are not needlessly tight
    assert all(math.isclose(x, small.z, rel_tol=1e-12) for x in small.x)


def test_joint_is_at_least_the_conservative_and_the_conservative_holds(small, small_terms):
    assert small.z >= small.z_conservative
    assert all(x >= c for x, c in zip(small.x, small.x_conservative))
    # the conservative allocation holds by the triangle inequality alone
    assert _dense_peak(small_terms, small.x_conservative, small.z_conservative) <= 1.0 + 1e-12


def test_weighted_with_equal_weights_beats_equal_fractions_in_the_sum(small, small_terms):
    q = SMALL.with_overrides(allocation_weights={k: 1.0 for k in params.ALLOCATION_KEYS})
    w = BU.allocate(q, "weighted")
    # equal fractions are feasible and above the floors, so the programme's sum is at least theirs
    assert sum(w.x) + w.z >= (len(BU.KEYS) + 1) * small.z * (1 - 1e-6)
    assert all(x >= c * (1 - 1e-9) for x, c in zip(w.x, w.x_conservative))
    assert _dense_peak(small_terms, w.x, w.z) <= 1.0 + 1e-9


def test_single_error_bounds_together_exceed_delta_r():
    a = BU.allocate(P)
    assert BU.every_error_alone_peak(a, P) > 2.0
    # and the published fractions are the same for every figure
    b = BU.bounds(P)
    for k in spec.ROW_KEYS:
        assert b[k] / spec.bound(k, P) == pytest.approx(a.z, rel=1e-12)
    for k in RR.ROW_KEYS:
        assert b[k] / RR.bound(k, P) == pytest.approx(a.z, rel=1e-12)


def test_the_allocation_does_not_depend_on_delta_r():
    q = P.with_overrides(delta_r=2.5 * P.delta_r)
    assert BU.allocate(q).x == pytest.approx(BU.allocate(P).x, rel=1e-12)
    for k, v in BU.bounds(q).items():
        assert v == pytest.approx(2.5 * BU.bounds(P)[k], rel=1e-9)


def test_tradeoff_curve_is_monotone_and_passes_the_published_point():
    a = BU.allocate(P)
    c = BU.tradeoff(a, P)
    assert c["lambda"].is_monotonic_decreasing
    lam = np.interp(a.z, c.index, c["lambda"])
    assert lam >= a.z * (1 - 2e-2)                  # the curve's envelope of the searched flights
    assert c["lambda"].iloc[-1] == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize("mutate, field", [
    (lambda d: d["allocation"]["weights"].update({"gyro.drift": -1}), "allocation.weights.gyro.drift"),
    (lambda d: d["allocation"]["weights"].update({"gyro.drift": 0}), "allocation.weights.gyro.drift"),
    (lambda d: d["allocation"]["weights"].update({"accel.bias": float("inf")}), "allocation.weights.accel.bias"),
    (lambda d: d["allocation"]["weights"].update({"accel.bias": "1"}), "allocation.weights.accel.bias"),
    (lambda d: d["allocation"]["weights"].update({"accel.bias": True}), "allocation.weights.accel.bias"),
    (lambda d: d["allocation"]["weights"].pop("gyro.misalignment"), "allocation.weights.gyro.misalignment"),
    (lambda d: d["allocation"]["weights"].pop("random"), "allocation.weights.random"),
    (lambda d: d["allocation"]["weights"].update({"gyro.bias": 1}), "allocation.weights.gyro.bias"),
    (lambda d: d["allocation"].update(method="proportional"), "allocation.method"),
    (lambda d: d["allocation"].update(method="weighted", weights=None), "allocation.weights"),
    (lambda d: d["allocation"].update(extra=1), "allocation.extra"),
    (lambda d: d["random"].update(deterministic_share=0.8), "random.deterministic_share"),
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
        BU.weights(p, "weighted")


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "derivations", *args], capture_output=True,
                          text=True, cwd=ROOT, timeout=900)


def test_cli_json_carries_the_joint_budget():
    r = _cli("table", "--format", "json")
    assert r.returncode == 0 and r.stderr == ""
    data = json.loads(r.stdout)
    b, c = BU.bounds(P), BU.conservative_bounds(P)
    for k, row in data["bounds"].items():
        assert row["allocated"] == pytest.approx(b[k], rel=1e-9)
        assert row["allocated_conservative"] == pytest.approx(c[k], rel=1e-9)
        assert row["allocated"] < row["spec"] and row["allocated"] >= row["allocated_conservative"]
        assert row["statistic"].startswith("maximum")
        assert 0.9 <= row["simulated_peak_ratio"] <= 1.0 and row["verified"] is True
    for k, row in data["random"]["rows"].items():
        assert row["allocated"] == pytest.approx(b[k], rel=1e-9) and row["allocated"] < row["spec"]
        assert row["statistic"].startswith("one sigma")
    bud = data["budget"]
    assert bud["method"] == "equal" and bud["reading"] == P.horizon == "outage"
    assert bud["joint_peak_ratio"] == pytest.approx(1 - P.margin, rel=1e-6)
    assert bud["deterministic_share"] + bud["random_share"] >= bud["joint_peak_ratio"] * (1 - 1e-9)
    sim = bud["simulated"]
    assert sim["verified"] is True and 0.9 <= sim["deterministic_ratio"] <= 1.0 and sim["peak_ratio"] <= 1.0


def test_cli_bad_allocation_exit_2():
    r = _cli("table", "--allocation", "fair")
    assert r.returncode == 2
    assert r.stdout == "" and len(r.stderr.strip().splitlines()) == 1 and "--allocation" in r.stderr


# --------------------------------------------------------------------------
# the errors left at the loss as rows of the budget
# --------------------------------------------------------------------------

def test_the_initial_rows_are_rows_of_the_budget():
    """initial.heading and initial.velocity are allocated like every row: the same
    fraction of their single-error bounds, and they take room: without them the
    unit's joint peak falls below the ceiling the allocation is made for."""
    a = BU.allocate(P)
    b = BU.bounds(P)
    assert BU.KEYS[-2:] == spec.INITIAL_KEYS
    for k in spec.INITIAL_KEYS:
        assert 0 < b[k] < spec.bound(k, P)
        assert b[k] / spec.bound(k, P) == pytest.approx(a.z, rel=1e-12)
    # the verdict's evaluation of the joint model (metres, every enumerated flight)
    from derivations.specification import verdict as V
    full = V.joint(P, b).peak / P.delta_r
    without = V.joint(P, {k: v for k, v in b.items() if k not in spec.INITIAL_KEYS}).peak / P.delta_r
    assert full <= (1 - P.margin) * (1 + 1e-9)
    assert full == pytest.approx(1 - P.margin, rel=5e-3)     # the enumerated flights, unrefined
    assert without < full * 0.99


def test_velocity_row_bound_is_the_schuler_step_response():
    """Independently of the search: a horizontal velocity error δv₀ gives each channel
    δv₀·sin νt/ν; with both axes at ±b (a box) the peak within the outage is
    √2·b·sin(ν t_out)/ν in straight flight (ν t_out < π/2), so the single-error bound
    is (1 − m)·δr·ν / (√2·sin ν t_out). The row's model (the Earth and transport
    rates, Coriolis) is within 2 % of it."""
    nu = math.sqrt(P.gravity / P.radius)
    assert nu * P.outage < math.pi / 2
    closed = (1 - P.margin) * P.delta_r * nu / (math.sqrt(2) * math.sin(nu * P.outage))
    assert spec.bound("initial.velocity", P.with_overrides(horizon="outage")) == pytest.approx(closed, rel=0.02)


def test_heading_row_model_follows_pyins_started_with_the_error():
    """The heading row uses the Earth and transport rates (initial_errors.EARTH): on
    every checked flight that response is within 10 % of pyins' strapdown integrator
    (an ideal IMU started with 0.1° of heading error) over the window, where the
    book's model, which gives nothing in straight flight, is not."""
    from derivations.specification import initial_errors as IE
    from derivations.verification import initial_strapdown as VI
    assert IE.EARTH["initial.heading"] is True
    checks = [c for c in VI.check(P) if c.error == "heading"]
    assert len(checks) == 5
    assert max(c.earth_error for c in checks) < 0.10
    straight = next(c for c in checks if c.flight == "straight")
    assert straight.book_peak == 0.0 and straight.pyins_peak > 0.5 * straight.earth_peak > 0


def test_cli_json_carries_the_initial_rows():
    r = _cli("table", "--format", "json")
    assert r.returncode == 0 and r.stderr == ""
    ini = json.loads(r.stdout)["budget"]["initial"]
    b = BU.bounds(P)
    assert set(ini) == set(spec.INITIAL_KEYS)
    for k, row in ini.items():
        assert row["allocated"] == pytest.approx(b[k], rel=1e-9) and row["allocated"] < row["spec"]
        assert row["verified"] is True and 0.9 <= row["simulated_peak_ratio"] <= 1.0


@pytest.mark.parametrize("method", ["equal", "weighted"])
def test_the_allocation_holds_between_the_grid_points_of_its_neighbours(method):
    """At an envelope where the governing flight alone was not enough (found by the
    page's allocation, whose path through the cutting planes crossed the flight):
    each of the twelve flights with the largest load at the allocation, refined over
    its turn angles and start as the allocation refines (envelope.refine_flight) and
    flown at the fine step, stays within the allocation's limit. Refining the
    governing flight alone left 1.001 (equal) and 1.007 (weighted) there."""
    sys.path.insert(0, str(ROOT / "tests"))
    from test_envelope_js import random_envelope
    q = random_envelope(np.random.default_rng(2412), P)
    a = BU.allocate(q, method, "outage")
    x, z = np.asarray(a.x), a.z
    fl = E.flights(q)
    loads = [float(BU.terms(f, q, "outage").peak(x, z)[0].max()) for f in fl]

    def start_top(g):
        return max(0.0, q.outage - E.duration(g, q))
    worst = 0.0
    for i in np.argsort(loads)[::-1][:12]:
        _, f = E.refine_flight(fl[i], q, lambda v: float(BU.terms(v, q, "outage").load(x, z)[0].max()),
                               loads[i], start_top)
        worst = max(worst, float(BU.terms(f, q, "outage", E.FINE_DT).load(x, z)[0].max()))
    assert worst <= 1 + BU.REFINE_TOL, (method, worst)
