"""Tests of the pyins strapdown verification (derivations.simulation.strapdown).

Expected values come from independent closed-form error theory (Schuler
loop, pyins Earth model), never from the code's own output.  Reduced step and
length keep the runtime well under a minute.
"""
import os
import sys

import numpy as np
import pytest

try:
    from derivations.simulation import strapdown as sd
    from derivations.simulation import trajectories as tr
except ImportError:  # running without the repo root on sys.path
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    from derivations.simulation import strapdown as sd
    from derivations.simulation import trajectories as tr

from pyins import earth

LAT = np.deg2rad(50.0)
ALT = 10e3
V = 200.0
BANK = np.deg2rad(30.0)


def _radii_g(lat=LAT, alt=ALT):
    rn, re, _ = earth.principal_radii(np.rad2deg(lat), alt)
    return rn, re, earth.gravity(np.rad2deg(lat), alt)


@pytest.fixture(scope="module")
def turn_traj():
    # 180 deg turn, then long enough for the Schuler peak (T_S/2 ~ 2540 s)
    return tr.heading_turn_flight(np.pi, BANK, V, ALT, LAT, np.deg2rad(10.0),
                                  dt=0.5, t_before=60.0, t_after=2650.0)


@pytest.fixture(scope="module")
def straight_traj():
    return tr.straight_level_flight(600.0, V, ALT, LAT, dt=0.2)


# ---------------------------------------------------------------- trajectory
def test_coordinated_turn_kinematics(turn_traj):
    T = turn_traj
    psi = np.unwrap(np.deg2rad(T.rph[:, 2]))
    assert psi[-1] - psi[0] == pytest.approx(np.pi, abs=1e-9)
    assert np.max(np.abs(np.diff(psi))) < 0.05           # heading continuous
    _, _, g = _radii_g()
    steady = np.abs(T.rph[:, 0] - 30.0) < 1e-9
    assert steady.sum() > 100
    rate = np.gradient(psi, T.time)[steady]
    assert np.median(rate) == pytest.approx(g * np.tan(BANK) / V, rel=1e-3)
    # roll-in at 10 deg/s: 3 s from wings level to 30 deg
    rolling = (T.rph[:, 0] > 1e-6) & (T.rph[:, 0] < 30.0 - 1e-6)
    assert rolling.sum() * T.dt == pytest.approx(2 * 3.0, abs=2 * T.dt + 1e-9)
    # pyins IMU: coordinated -> no extra lateral specific force in the turn
    _, imu = sd.ideal_imu(T, "rate")
    f = imu[["accel_y", "accel_z"]].values
    ts = T.time[steady]
    in_turn = steady & (T.time > ts[0] + 5) & (T.time < ts[-1] - 5)  # no kinks
    before = T.time < T.events["manoeuvre_start"] - 1
    assert np.max(np.abs(f[in_turn, 0] - np.median(f[before, 0]))) < 0.02
    # load factor 1/cos(bank); pyins adds Coriolis / transport-rate terms
    # (~0.02 m/s^2 at 200 m/s), hence 0.5 % tolerance
    assert np.median(f[in_turn, 1]) == pytest.approx(-g / np.cos(BANK), rel=5e-3)


def test_speed_change_profile():
    T = tr.speed_change_flight(200.0, 2.0, V, ALT, LAT, dt=0.5, t_before=10,
                               t_after=10)
    speed = np.hypot(T.velocity_n[:, 0], T.velocity_n[:, 1])
    assert speed[0] == pytest.approx(V) and speed[-1] == pytest.approx(V + 200)
    assert T.events["manoeuvre_end"] - T.events["manoeuvre_start"] == \
        pytest.approx(100.0)
    assert np.max(np.diff(speed)) == pytest.approx(2.0 * T.dt, rel=1e-9)


# ------------------------------------------------------------- error model
def test_no_error_gives_zero(turn_traj):
    e = sd.simulate_errors(turn_traj, [])
    assert np.max(np.abs(e.values)) < 1e-6
    # and the numerical floor relative to the true trajectory is small
    floor = sd.simulate_errors(turn_traj, [], level_at_start=False, relative=False)
    assert np.max(np.hypot(*floor.values.T)) < 100.0


def test_gyro_drift_straight_flight(straight_traj):
    """Drift about the forward (north) axis: east error = R·Δω·(t − sin νt/ν)."""
    dw = 1.0 * sd.DEG_PER_H
    e = sd.simulate_error(straight_traj, "gyro", "bias", "x", dw)
    _, re, g = _radii_g()
    nu = np.sqrt(g / re)
    t = straight_traj.time
    for tq in (300.0, 600.0):
        k = np.searchsorted(t, tq)
        expected = re * dw * (t[k] - np.sin(nu * t[k]) / nu)
        assert abs(e.east.values[k]) == pytest.approx(expected, rel=0.03)
        assert abs(e.north.values[k]) < 0.05 * expected


def test_accel_bias_levelling_hides_error_before_turn(turn_traj):
    b = 1e-3
    t = turn_traj.time
    before = t <= turn_traj.events["manoeuvre_start"]
    lev = sd.simulate_error(turn_traj, "accel", "bias", "x", b, level_at_start=True)
    raw = sd.simulate_error(turn_traj, "accel", "bias", "x", b, level_at_start=False)
    n_lev = np.hypot(*lev.values.T)
    n_raw = np.hypot(*raw.values.T)
    t_m = turn_traj.events["manoeuvre_start"]
    assert n_raw[before].max() == pytest.approx(0.5 * b * t_m ** 2, rel=0.05)
    assert n_lev[before].max() < 0.01 * n_raw[before].max()
    # after the 180 deg turn the absorbed tilt reverses: effective 2b,
    # Schuler peak 2·(2b/g)·R
    rn, _, g = _radii_g()
    assert n_lev.max() == pytest.approx(4 * b * rn / g, rel=0.05)


def test_schuler_period_of_initial_velocity_error():
    """Zero crossing of a north velocity error's position response at T_S/2.

    Flying east keeps the latitude (hence R_N and g) constant; T_S uses pyins'
    meridian radius R_N + h and Somigliana gravity at 50°, 10 km (T_S is
    latitude dependent through both).
    """
    T = tr.straight_level_flight(3000.0, V, ALT, LAT, dt=1.0, heading=np.pi / 2)
    e = sd.simulate_errors(T, [], initial_velocity_error=(1.0, 0.0))
    n, t = e.north.values, T.time
    k = np.where((n[:-1] > 0) & (n[1:] <= 0))[0][0]
    t_zero = t[k] + n[k] / (n[k] - n[k + 1]) * (t[k + 1] - t[k])
    rn, _, g = _radii_g()
    assert 2 * t_zero == pytest.approx(2 * np.pi * np.sqrt(rn / g), rel=5e-3)
    assert n.max() == pytest.approx(np.sqrt(rn / g), rel=0.02)   # δv/ν


def test_linearity(turn_traj):
    one = sd.simulate_error(turn_traj, "gyro", "scale", "x", 2e-4)
    two = sd.simulate_error(turn_traj, "gyro", "scale", "x", 4e-4)
    peak = np.max(np.hypot(*one.values.T))
    assert peak > 100
    assert np.max(np.abs(two.values - 2 * one.values)) < 0.01 * peak


def test_superposition_worst_case(turn_traj):
    wc = sd.worst_case_peak(turn_traj, "accel", "misalignment", 20 * sd.ARCSEC)
    assert len(wc.single_peaks) == 6
    for peak, _ in wc.single_peaks.values():
        assert wc.peak >= peak - 1e-9
    # one run with all six errors = the superposition (linear response)
    assert wc.linearity_error < 0.02
    # gravity-coupling elements x<-z and y<-z act like a bias of g·ϖ each
    rn, _, g = _radii_g()
    assert wc.peak == pytest.approx(np.sqrt(2) * 4 * 20 * sd.ARCSEC * rn, rel=0.05)


def test_gyro_misalignment_chord_not_arc():
    """Yaw rate leaking into the forward gyro: the error axis turns with the
    aircraft, so the nav-frame tilt is ϖ·cosγ·2·sin(Δψ/2) (chord), ~0 for 360°."""
    w = 20 * sd.ARCSEC
    rn, re, _ = _radii_g()
    peaks = {}
    for dpsi in (np.pi, 2 * np.pi):
        T = tr.heading_turn_flight(dpsi, BANK, V, ALT, LAT, np.deg2rad(10.0),
                                   dt=0.5, t_before=30.0, t_after=2600.0)
        e = sd.simulate_error(T, "gyro", "misalignment", ("x", "z"), w)
        peaks[dpsi] = np.max(np.hypot(*e.values.T))
    tilt = w * np.cos(BANK) * 2.0
    assert peaks[np.pi] == pytest.approx(2 * tilt * np.sqrt(rn * re), rel=0.05)
    assert peaks[2 * np.pi] < 0.1 * peaks[np.pi]


def test_calibrated_bound_reverifies(straight_traj):
    res = sd.verify_row(1, trajectory=straight_traj)
    assert res["ratio_calibrated"] == pytest.approx(1.0, abs=0.05)
    assert res["ratio_calibrated_combined"] == pytest.approx(1.0, abs=0.05)
    # row 1 has a closed form with the paper's constants: agrees within 5 %
    assert res["ratio"] == pytest.approx(1.0, abs=0.05)


def test_the_cached_compilation_of_pyins_strapdown_loop_gives_its_results_bit_for_bit(monkeypatch):
    """derivations.simulation.pyins_jit puts a cache=True compilation of pyins'
    own integrate function in pyins' place: the same errors to the last bit as
    pyins' own (uncached) dispatcher, on a turn with a gyro and an accelerometer error."""
    import pyins._numba_integrate as ni
    import pyins.strapdown as pstrap

    from derivations.simulation import pyins_jit
    assert pstrap.integrate is ni.integrate is pyins_jit.use_cached_integrate()
    assert pstrap.integrate is not pyins_jit.pyins_integrate
    traj = tr.heading_turn_flight(np.pi / 2, BANK, V, ALT, LAT, np.deg2rad(10.0),
                                  dt=0.5, t_before=30.0, t_after=300.0)
    errors = [("gyro", "scale", 2, 1e-4), ("accel", "bias", 0, 1e-3)]
    cached = sd.simulate_errors(traj, errors, relative=False)
    monkeypatch.setattr(pstrap, "integrate", pyins_jit.pyins_integrate)
    own = sd.simulate_errors(traj, errors, relative=False)
    assert np.array_equal(cached.values, own.values) and np.abs(own.values).max() > 1.0
