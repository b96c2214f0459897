"""A loss of GNSS during a banked turn is in the envelope (issue 24, stage 3).

* the flights: present exactly when the parameter file says GNSS may be lost in
  a turn (``aided.loss = turn``), each banked at the aided turn's bank at t = 0,
  at the aided speed, with the heading change still to come within the turn;
* the search reads the aided turn (its key keeps it), and with the loss in
  straight flight the bounds are those of a file without an aided section;
* the linear model levels at the loss in the turn's specific force: in the held
  part of the turn the accelerometer rows' forcing is only the heading's turn of
  the error vector, not the step a straight-flight levelling would leave;
* pyins levels as the filter does in a turn: the horizontal specific force the
  navigator computes equals the true one, which in level flight is the
  direction levelling of the other flights, and in a turn sees a scale-factor
  error that the direction levelling cannot.

The published bound on a flight that starts in a turn is flown in pyins by the
governing checks of test_verification (accel.scale_factor's governing flight of
the default file starts in a turn: asserted here).
"""
import contextlib
import dataclasses
import math

import numpy as np
import pytest

from derivations.simulation import strapdown as sd
from derivations.specification import envelope as E
from derivations.specification import params

P = params.load()


def _straight_loss(p):
    return dataclasses.replace(p, aided=dataclasses.replace(p.aided, loss="straight"))


def test_the_flights_that_start_in_a_turn():
    bank, angle = E.loss_turn(P)
    assert (bank, angle) == (P.aided.bank, abs(P.aided.turn_angle))
    fl = [f for f in E.flights(P) if f.in_turn]
    assert fl and fl == E.loss_in_turn_flights(P)
    lo, hi = E._remaining_limits(P, bank, angle)
    assert 0 < lo < hi < angle
    for f in fl:
        first = f.manoeuvres[0]
        assert f.start == 0.0 and f.speed == P.speed and first.bank == bank
        assert lo - 1e-12 <= abs(first.angle) <= hi + 1e-12
        assert not any(m.in_progress for m in f.manoeuvres[1:])
        t, V, hd, roll, _ = E._sample(f, P, E.DT)
        assert roll[0] == pytest.approx(math.copysign(bank, first.angle), abs=1e-15)
        assert "GNSS lost in the turn" in f.describe()
    # both directions, each alone and followed by a manoeuvre
    assert {math.copysign(1, f.manoeuvres[0].angle) for f in fl} == {1.0, -1.0}
    assert {len(f.manoeuvres) for f in fl} == {1, 2}
    # a turn that follows the turn in progress takes every angle of the single
    # turns' grid, either way (on the largest angle alone, the verdict's enumerated
    # flights missed the unit's refined worst case, a turn back of about 150°, by 1.3 %)
    follow = {abs(f.manoeuvres[1].angle) for f in fl if len(f.manoeuvres) == 2
              and f.manoeuvres[1].kind == "turn"}
    assert follow == set(E._turn_angles(P))
    assert {math.copysign(1, f.manoeuvres[0].angle * f.manoeuvres[1].angle) for f in fl
            if len(f.manoeuvres) == 2 and f.manoeuvres[1].kind == "turn"} == {1.0, -1.0}


def test_no_flight_starts_in_a_turn_when_the_loss_is_in_straight_flight():
    for p in (_straight_loss(P), dataclasses.replace(P, aided=None)):
        assert E.loss_turn(p) is None
        assert not any(f.in_turn for f in E.flights(p))
        assert len(E.flights(p)) == len(E.flights(P)) - len(E.loss_in_turn_flights(P))


def test_the_search_key_keeps_the_turn_of_the_loss():
    key = E.without_unread(P)
    assert E.loss_turn(key) == E.loss_turn(P)
    # what else of the aided phase is not read by the search
    other = dataclasses.replace(P, aided=dataclasses.replace(P.aided, duration=2 * P.aided.duration,
                                                            position_accuracy=9.0))
    assert E.without_unread(other) == key
    assert E.without_unread(_straight_loss(P)) == E.without_unread(dataclasses.replace(P, aided=None))


def test_the_refinement_keeps_the_turn_in_progress_within_the_aided_turn():
    eb = E.envelope_bounds(P)
    banked = [rb for rb in eb.values() if rb.governing is not None and rb.governing.in_turn]
    assert banked, "no row is governed by a loss in a turn"
    lo, hi = E._remaining_limits(P, *E.loss_turn(P))
    for rb in banked:
        m = rb.governing.manoeuvres[0]
        assert m.in_progress and lo - 1e-12 <= abs(m.angle) <= hi + 1e-12
        assert rb.governing.start == 0.0


def test_the_default_files_accel_scale_factor_is_governed_by_a_loss_in_a_turn():
    # the finding of the loss in a turn: a tilt levelled in the turn's specific
    # force g/cos φ carries δk·g·tan φ into the straight flight after it
    assert E.governing_flight("accel.scale_factor", P).in_turn
    straight = E.bound("accel.scale_factor", _straight_loss(P))
    assert E.bound("accel.scale_factor", P) < 0.5 * straight


def test_the_shortest_turn_in_progress_is_flown_in_pyins_gravity():
    """The envelope lets the turn in progress be as short as its roll-out in the
    file's gravity; pyins' runs coordinate the turns in WGS 84 gravity, where a
    larger g makes that ramp longer. Such a turn is flown as its roll-out alone
    there (a property test's file, g = 9.6 m/s², met "turn angle too small" in
    the command line), and a turn the gravity allows is flown as the envelope
    says."""
    from derivations.simulation import trajectories as tr
    p = P.with_overrides(gravity="9.6 m/s^2")
    bank, angle = E.loss_turn(p)
    lo, hi = E._remaining_limits(p, bank, angle)
    g = p.gravity * 1.02                      # pyins' gravity, larger than the file's
    for x, flown in ((lo, 0.5 * tr.turn_ramps(bank, p.roll_rate, p.speed, g)), (hi, hi)):
        f = E.Flight((E.Manoeuvre("turn", angle=-x, bank=bank, in_progress=True),), p.speed)
        with pytest.raises(ValueError, match="too small") if x == lo else contextlib.nullcontext():
            tr.turn(-x, bank, p.roll_rate, p.speed, g, in_progress=True)
        (seg,) = E.segments(f, p, g)
        assert seg.end(p.speed, 0.0)[1] == pytest.approx(-flown, rel=1e-12)
        # in the file's own gravity, the turn is the envelope's
        (seg,) = E.segments(f, p, p.gravity)
        assert seg.end(p.speed, 0.0)[1] == pytest.approx(-x, rel=1e-12)
    assert 0.5 * tr.turn_ramps(bank, p.roll_rate, p.speed, g) == pytest.approx(lo * 1.02, rel=1e-12)


def _accel_forcing(f, p, roll0):
    t, V, hd, roll, _ = E._sample(f, p, E.DT)
    kin = E._kinematics(V, hd, roll, hd[0], E.DT, p, False, roll0)
    return t, E._forcing(("accel.bias", "accel.scale_factor", "accel.misalignment"), kin,
                         E.DT, p.gravity) / E.DT


def test_the_linear_model_levels_in_the_turns_specific_force():
    lo, hi = E._remaining_limits(P, *E.loss_turn(P))
    f = E.Flight((E.Manoeuvre("turn", angle=hi, bank=P.aided.bank, in_progress=True),), P.speed)
    t, F = _accel_forcing(f, P, P.aided.bank)
    # first step: the error vector (per unit error at most |f| = g/cos φ: the scale
    # factor and the misalignments act on f) has turned by the heading of its midpoint only
    rate = P.gravity * math.tan(P.aided.bank) / P.speed
    f_turn = P.gravity / math.cos(P.aided.bank)
    assert np.abs(F[..., 0]).max() <= 1.001 * rate * 0.5 * E.DT * f_turn
    # levelled as if wings level, the same flight starts with the bank's full step
    _, G = _accel_forcing(f, P, 0.0)
    assert np.abs(G[..., 0]).max() > 20 * np.abs(F[..., 0]).max()


def _turn_start(phi_deg=30.0, heading_deg=20.0):
    rph = np.array([phi_deg, 0.0, heading_deg])
    g0 = 9.80
    C = sd.transform.mat_from_rph(rph)
    f_true = C.T @ sd.level_specific_force(rph, g0)
    return rph, C, f_true


def test_pyins_levels_the_horizontal_specific_force_in_a_turn():
    rph, C, f_true = _turn_start()
    # the true specific force of the coordinated turn lies along the body's vertical
    assert abs(f_true[0]) < 1e-12 and abs(f_true[1]) < 1e-12
    T = np.eye(3) + np.diag([3e-4, -2e-4, 5e-4]) + np.array([[0, 1e-4, -2e-4], [3e-4, 0, 1e-4],
                                                            [-1e-4, 2e-4, 0]])
    f_meas = T @ f_true + np.array([2e-3, -1e-3, 3e-3])
    out = sd.levelled_in_turn_rph(rph, f_true, f_meas)
    u = sd.transform.mat_from_rph(out) @ f_meas
    assert np.abs(u[:2] - (C @ f_true)[:2]).max() < 1e-12
    assert out[2] == pytest.approx(rph[2], abs=1e-3)          # heading: unchanged to first order


def test_a_scale_factor_is_levelled_in_a_turn_and_not_by_direction():
    rph, C, f_true = _turn_start(heading_deg=0.0)
    dk = 1e-3
    f_meas = (1 + dk) * f_true               # along f: the direction is unchanged
    assert np.allclose(sd.levelled_rph(rph, f_true, f_meas), rph, atol=1e-12)
    out = sd.levelled_in_turn_rph(rph, f_true, f_meas)
    # the tilt that removes δk·a, a = g·tan φ horizontal: δk·tan φ rad about the velocity
    assert abs(math.radians(out[0] - rph[0])) == pytest.approx(dk * math.tan(math.radians(30.0)),
                                                               rel=0.02)


def test_in_level_flight_it_is_the_direction_levelling():
    rph = np.array([0.0, 0.0, 35.0])
    f_true = sd.transform.mat_from_rph(rph).T @ np.array([0.0, 0.0, -9.8])
    f_meas = (np.eye(3) + np.array([[4e-4, 1e-4, -3e-4], [2e-4, -1e-4, 2e-4], [1e-4, -2e-4, 3e-4]])) \
        @ f_true + np.array([1e-3, -2e-3, 0.5e-3])
    assert np.allclose(sd.levelled_in_turn_rph(rph, f_true, f_meas),
                       sd.levelled_rph(rph, f_true, f_meas), atol=1e-9)


def test_the_joint_allocation_holds_on_the_flights_that_start_in_a_turn():
    # the allocation searches the envelope the published bounds search (its key
    # keeps the aided turn), and its limits hold, in the linear model, on every
    # flight that starts in a turn
    from derivations.specification import budget
    a = budget.allocate(P)
    assert a.flights == len(E.flights(P))
    x, z = np.asarray(a.x), a.z
    for f in E.loss_in_turn_flights(P):
        assert budget.terms(f, P, P.horizon).load(x, z)[0].max() <= 1 + 1e-6, f.describe()
