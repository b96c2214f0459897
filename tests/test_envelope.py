"""The envelope: its fields, its linear model and the bounds it gives.

The properties asserted here could each fail: the envelope bound must not be
looser than the bound of any flight it contains; the linear model must
reproduce the SymPy-derived single-manoeuvre rows; turn angle, bank, speeds
and dV must move the bounds the way the theory says; bad envelope fields
must be rejected with one line naming the field.
"""
import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from derivations.specification import envelope as E
from derivations.specification import params, spec

ROOT = Path(__file__).resolve().parent.parent
P = params.load(ROOT / "parameters.yml")
#: the loss of GNSS in straight flight: the envelope's own manoeuvres govern every
#: row (with the loss in a turn, flights that start in the aided turn govern the
#: accelerometer bias and scale factor: tests/test_loss_in_turn.py)
PS = dataclasses.replace(P, aided=P.aided.with_overrides(loss="straight"))
#: the paper's single manoeuvre: one 180° turn at 200 m/s, no speed change
SINGLE = P.with_overrides(speed=200.0, speed_min=200.0)


def _peak(flight, key, p, horizon="worst", dt=E.FINE_DT):
    r = E.response(flight, p, dt)
    mask = r.masks(p)[horizon][0 if key == "gyro.drift" else 1]
    return E.worst_signs_peak(r.rows[key], mask)[0]


@pytest.mark.parametrize("key", [k for k in spec.ROW_KEYS if k != "gyro.drift"])
def test_linear_model_reproduces_the_derived_rows(key):
    """One 180° turn (or the speed change): the time-domain linear model with
    real roll-in/turn/roll-out durations gives the closed form of
    derivations.theory.bounds within 0.2 % (worst horizon)."""
    turn = E.Flight((E.Manoeuvre("turn", angle=math.pi, bank=SINGLE.bank),), 200.0)
    speed = E.Flight((E.Manoeuvre("speed", dv=200.0),), 200.0)
    linear = min(SINGLE.delta_r / _peak(f, key, SINGLE) for f in (turn, speed)
                 if _peak(f, key, SINGLE) > 0)
    assert linear == pytest.approx(spec.single_bound(key, SINGLE, "worst"), rel=2e-3)


def test_straight_flight_gives_the_drift_row():
    f = E.Flight((), 200.0)
    assert SINGLE.delta_r / _peak(f, "gyro.drift", SINGLE) == pytest.approx(
        spec.single_bound("gyro.drift", SINGLE), rel=1e-3)


def test_psi_form_is_the_channel_model():
    assert E.psi_form_check()


def test_zero_speed_change_reduces_a_sequence_to_the_turn():
    turn = E.Manoeuvre("turn", angle=2.0, bank=0.4)
    a = E.response(E.Flight((turn,), 250.0), P)
    b = E.response(E.Flight((turn, E.Manoeuvre("speed", dv=0.0)), 250.0), P)
    for key in spec.ROW_KEYS:
        n = min(a.rows[key].shape[1], b.rows[key].shape[1])
        assert np.allclose(a.rows[key][:, :n], b.rows[key][:, :n], rtol=1e-12, atol=1e-9)


def test_envelope_bound_is_never_looser_than_any_flight():
    eb = E.envelope_bounds(P)
    for f in E.flights(P)[::7]:
        r = E.response(f, P, E.FINE_DT)
        for h in E.HORIZONS:
            masks = r.masks(P)[h]
            for key in spec.ROW_KEYS:
                peak = E.worst_signs_peak(r.rows[key], masks[0 if key == "gyro.drift" else 1])[0]
                if peak > 0:
                    assert eb[(key, h)].linear_bound <= P.delta_r / peak * (1 + 2e-3), (key, h, f)


def test_published_bound_carries_the_stated_margin():
    eb = E.envelope_bounds(P)
    for (key, h), rb in eb.items():
        assert rb.bound == pytest.approx((1 - P.margin) * rb.linear_bound, rel=1e-12)
        assert rb.bound == spec.bound(key, P, h)


def test_envelope_contains_the_required_families():
    fams = {f.family for f in E.flights(P)}
    assert {"straight", "single turn", "S-turn", "turn + speed change",
            "speed change + turn", "loss in a turn", "loss in a turn, then turn",
            "loss in a turn, then speed change"} <= fams
    angles = {round(abs(m.angle), 9) for f in E.flights(P) for m in f.manoeuvres if m.kind == "turn"}
    assert round(abs(P.turn_angle), 9) in angles and min(angles) < abs(P.turn_angle) / 2


def test_s_turn_tightens_the_gyro_scale_factor_bound():
    one = P.with_overrides(turns=1)
    assert spec.bound("gyro.scale_factor", P) < 0.6 * spec.bound("gyro.scale_factor", one)


def test_turn_angle_changes_the_bounds():
    # one turn per outage: a 90° largest turn changes the velocity and rotates
    # the levelled errors along a chord √2 instead of 2
    one = PS.with_overrides(turns=1, horizon="worst")      # at the Schuler peak: the chord's full amplitude
    small = one.with_overrides(turn_angle="90 deg")
    for key in ("gyro.scale_factor", "accel.bias", "accel.scale_factor"):
        assert spec.bound(key, small) > spec.bound(key, one) * 1.05, key
    assert spec.bound("accel.bias", small) == pytest.approx(
        spec.bound("accel.bias", one) * math.sqrt(2), rel=0.03)
    # with two turns, two 90° turns make the 180° reversal again
    two = P.with_overrides(horizon="worst")
    assert spec.bound("accel.bias", two.with_overrides(turn_angle="90 deg")) == pytest.approx(
        spec.bound("accel.bias", two), rel=0.01)


def test_bank_changes_the_gyro_scale_factor_bound():
    # γ + sin 2γ grows from 30° to 60°: a steeper largest bank tightens the bound
    steep = P.with_overrides(bank="60 deg")
    assert spec.bound("gyro.scale_factor", steep) < spec.bound("gyro.scale_factor", P)


def test_speed_and_dv_change_the_accelerometer_scale_factor_bound():
    slow = PS.with_overrides(speed="300 m/s", delta_v="100 m/s")
    assert spec.bound("accel.scale_factor", slow) > spec.bound("accel.scale_factor", PS) * 1.2
    no_speed_change = PS.with_overrides(speed_changes=0)
    assert spec.bound("accel.scale_factor", no_speed_change) > spec.bound("accel.scale_factor", PS)


def test_full_turn_is_handled():
    full = P.with_overrides(turn_angle="360 deg", turns=1, speed_changes=0)
    for key in spec.ROW_KEYS:
        b = spec.bound(key, full)
        assert b > 0 and (math.isfinite(b) or key != "gyro.drift")


def test_json_carries_the_single_error_bound_per_row():
    data = spec.as_json(P)
    for key, row in data["bounds"].items():
        assert row["governing_flight"] and row["spec"] > 0
        assert row["spec"] <= row["linear"]
        assert "allocated" not in row        # the joint budget adds it (tests/test_budget.py)


@pytest.mark.parametrize("mutate, field", [
    (lambda d: d["manoeuvres"].update(turns=0), "manoeuvres.turns"),
    (lambda d: d["manoeuvres"].update(turns=7), "manoeuvres.turns"),
    (lambda d: d["manoeuvres"].update(turns="two"), "manoeuvres.turns"),
    (lambda d: d["manoeuvres"].update(turns=True), "manoeuvres.turns"),
    (lambda d: d["manoeuvres"].update(reversals="yes"), "manoeuvres.reversals"),
    (lambda d: d["manoeuvres"].update(reversals=1), "manoeuvres.reversals"),
    (lambda d: d["manoeuvres"].update(delta_v_sign="up"), "manoeuvres.delta_v_sign"),
    (lambda d: d["manoeuvres"].update(speed_changes=5), "manoeuvres.speed_changes"),
    (lambda d: d["manoeuvres"].update(turn_angle="400 deg"), "manoeuvres.turn_angle"),
    # roll-in and roll-out alone turn further: the turn field would be ignored
    (lambda d: d["manoeuvres"].update(turn_angle="2 deg"), "manoeuvres.turn_angle"),
    (lambda d: d["manoeuvres"].pop("turns"), "manoeuvres.turns"),
    (lambda d: d["flight"].update(speed_min="500 m/s"), "flight.speed_min"),
    (lambda d: d["manoeuvres"].update(delta_v="300 m/s"), "manoeuvres.delta_v"),
    (lambda d: d["requirement"].update(margin="60 %"), "requirement.margin"),
    (lambda d: d["requirement"].update(margin="3 m"), "requirement.margin"),
])
def test_bad_envelope_fields_are_rejected(write_params, mutate, field):
    with pytest.raises(params.ParameterError) as exc:
        params.load(write_params(mutate))
    msg = str(exc.value)
    assert msg.startswith(field + ":") and "\n" not in msg
