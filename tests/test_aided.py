"""The aided phase (issue 24): the parameter section, the derived error state, the
covariance analysis, its Monte Carlo cross-check with pyins' filter, the figures as the
filter sees them, and the initial-error responses."""
import math
import subprocess
import sys

import numpy as np
import pytest
import sympy as sp

from derivations.specification import aided as AD
from derivations.specification import envelope as E
from derivations.specification import filter_figures as FF
from derivations.specification import initial_errors as IE
from derivations.specification import params
from derivations.specification import random_rows as RR
from derivations.theory import error_state as ES
from derivations.theory import symbols as S

from conftest import ROOT

P = params.load(ROOT / "parameters.yml")
DEG = math.pi / 180


def _imu(name="HG1700"):
    return FF.for_product(name, P)[0]


# --------------------------------------------------------------------------
# the parameter section
# --------------------------------------------------------------------------

def test_the_default_file_declares_the_aided_phase_in_si():
    a = P.aided
    assert a.duration == 1200.0 and a.update_rate == 1.0
    assert a.flown in params.AIDED_FLOWN and a.loss in params.AIDED_LOSS
    assert a.turn_angle == pytest.approx(math.pi / 2) and a.position_accuracy == 2.0


@pytest.mark.parametrize("mutate, needle", [
    (lambda a: a.pop("duration"), r"^aided\.duration: missing"),
    (lambda a: a.update({"extra": "1 s"}), r"^aided\.extra: unknown field"),
    (lambda a: a.update({"duration": "10 h"}), r"^aided\.duration: '10 h' is out of range; allowed 1 min to 4 hour"),
    (lambda a: a.update({"update_rate": "100 Hz"}), r"^aided\.update_rate: .*allowed 0\.1 Hz to 10 Hz"),
    (lambda a: a.update({"velocity_accuracy": "0.05"}), r"^aided\.velocity_accuracy: .*no unit"),
    (lambda a: a.update({"bank": "0.5"}), r"^aided\.bank: "),
    (lambda a: a.update({"flown": "loops"}), r"^aided\.flown: 'loops' is not allowed; use one of straight, turns"),
    (lambda a: a.update({"loss": True}), r"^aided\.loss: True is not allowed"),
    (lambda a: a.update({"flown": "straight", "loss": "turn"}), r"^aided\.loss: turn needs aided\.flown: turns"),
    (lambda a: a.update({"duration": "2 min"}), r"^aided\.duration: 2 min holds no turn"),
    (lambda a: a.update({"turn_angle": "10 deg", "bank": "60 deg"}), r"^aided\.turn_angle: a 10 deg turn cannot be flown"),
])
def test_a_bad_aided_field_is_one_line_naming_it(write_params, mutate, needle):
    path = write_params(lambda d: mutate(d["aided"]))
    with pytest.raises(params.ParameterError, match=needle) as exc:
        params.load(path)
    assert "\n" not in str(exc.value)


def test_the_aided_section_is_optional_but_the_analysis_says_when_it_is_missing(write_params):
    p = params.load(write_params(lambda d: d.pop("aided")))
    assert p.aided is None
    with pytest.raises(params.ParameterError, match=r"^aided: missing section"):
        AD.analyse(_imu(), p)


def test_the_range_table_and_help_list_the_aided_fields():
    rows = {r["field"]: r for r in params.range_rows()}
    for name, f in params.AIDED_SPEC.items():
        assert rows[f"aided.{name}"]["allowed"] == f.range_text and f.reason
    assert rows["aided.flown"]["allowed"] == "straight or turns"
    r = subprocess.run([sys.executable, "-m", "derivations", "table", "--help"],
                       capture_output=True, text=True, cwd=ROOT)
    assert "aided.duration" in r.stdout and "aided.loss" in r.stdout


def test_aided_overrides_are_checked():
    assert P.aided.with_overrides(flown="straight", loss="straight").flown == "straight"
    with pytest.raises(params.ParameterError, match=r"^aided\.duration: .*out of range"):
        P.aided.with_overrides(duration=1.0)


def test_the_pattern_ends_where_the_loss_may_fall():
    from derivations.simulation import trajectories as tr
    segs, window = AD.pattern(P)
    total = sum(s.duration for s in segs)
    assert total == pytest.approx(P.aided.duration)
    assert segs[-1].is_manoeuvre and window[1] == pytest.approx(total)
    assert window[1] - window[0] == pytest.approx(segs[-1].duration)
    a = P.aided.with_overrides(loss="straight")
    segs, window = AD.pattern(P, a)
    assert not segs[-1].is_manoeuvre and segs[-1].duration == a.turn_interval
    assert window == (a.duration, a.duration)
    # turns alternate in direction
    _, V, hd, _, _ = tr.sample(AD.pattern(P)[0], P.speed, 1.0)
    assert hd.max() == pytest.approx(P.aided.turn_angle, abs=1e-6) and hd.min() > -1e-6


# --------------------------------------------------------------------------
# the error state, derived
# --------------------------------------------------------------------------

def test_the_derived_model_is_the_books_psi_form_without_the_earth():
    assert ES.book_channel_check()


def test_the_derived_attitude_rate_matches_integrated_rotations():
    """ψ̇ against the true and computed attitudes integrated over a short step (scipy)."""
    from scipy.spatial.transform import Rotation
    rng = np.random.default_rng(3)
    heading, bank = 0.7, 0.4
    C = np.array(sp.lambdify((ES.psi, ES.phi), ES._c_nb(ES.psi, ES.phi))(heading, bank), dtype=float)
    # a body rate that turns C little over the step (the rate uses C at its start)
    w_b, w_in, dw = rng.normal(size=3) * 0.01, rng.normal(size=3) * 1e-3, rng.normal(size=3) * 1e-5
    psi0 = rng.normal(size=3) * 1e-4
    dt, n = 1e-4, 100

    def step(Cm, wb):
        return Rotation.from_rotvec(-w_in * dt).as_matrix() @ Cm @ Rotation.from_rotvec(wb * dt).as_matrix()

    Ct = C.copy()
    Cc = (np.eye(3) - ES_skew(psi0)) @ C
    for _ in range(n):
        Ct, Cc = step(Ct, w_b), step(Cc, w_b + dw)
    # Ĉ = (I − [ψ×])C: ψ from Ĉ·Cᵀ
    M = Cc @ Ct.T
    psi1 = -np.array([M[2, 1], M[0, 2], M[1, 0]])
    rate, dws = ES.attitude_rate()
    subs = {**{S.err_psi[i]: psi0[k] for k, i in enumerate("NUE")},
            **{S.w_in[i]: w_in[k] for k, i in enumerate("NUE")},
            **{d: dw[k] for k, d in enumerate(dws)}, ES.psi: heading, ES.phi: bank}
    predicted = np.array([float(e.subs(subs)) for e in rate])
    assert np.allclose((psi1 - psi0) / (n * dt), predicted, rtol=1e-2, atol=1e-9)


def ES_skew(v):
    return np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


def test_the_derived_velocity_rate_matches_a_finite_difference():
    """δv̇ against the nonlinear difference of the computed and true specific-force
    integration (sphere gravity, Coriolis), at small random errors."""
    rng = np.random.default_rng(4)
    heading, bank, g, R = 1.1, 0.3, 9.81, 6.371e6
    C = np.array(sp.lambdify((ES.psi, ES.phi), ES._c_nb(ES.psi, ES.phi))(heading, bank), dtype=float)
    f_n = np.array([1.5, g, -2.0])
    w_c = rng.normal(size=3) * 1e-4
    eps = 1e-6
    psi = rng.normal(size=3) * eps
    df = rng.normal(size=3) * eps
    dr = np.array([rng.normal() * 100 * eps * R, 0.0, rng.normal() * 100 * eps * R])
    dv = np.array([rng.normal() * 10 * eps, 0.0, rng.normal() * 10 * eps])
    U = np.array([0.0, 1.0, 0.0])
    f_b = C.T @ f_n
    Chat = (np.eye(3) - ES_skew(psi)) @ C
    r_true = R * U - dr
    diff = (Chat @ (f_b + df) - C @ f_b) + (-g * U + g * r_true / np.linalg.norm(r_true)) - np.cross(w_c, dv)
    (vn, ve), dfs = ES.velocity_rate()
    subs = {**{S.err_psi[i]: psi[k] for k, i in enumerate("NUE")},
            **{S.f_lvl[i]: f_n[k] for k, i in enumerate("NUE")},
            **{S.w_cor[i]: w_c[k] for k, i in enumerate("NUE")},
            **{d: df[k] for k, d in enumerate(dfs)}, ES.psi: heading, ES.phi: bank, S.g: g, S.R: R,
            S.err_r["N"]: dr[0], S.err_r["E"]: dr[2], S.err_v["N"]: dv[0], S.err_v["E"]: dv[2]}
    assert float(vn.subs(subs)) == pytest.approx(diff[0], rel=1e-4)
    assert float(ve.subs(subs)) == pytest.approx(diff[2], rel=1e-4)


def test_a_gyro_bias_through_the_derived_model_is_the_envelopes_response():
    """Without the Earth the derived F carries a unit gyro bias along a turn flight as
    the envelope's linear model does (the same |δr|, every axis)."""
    from scipy.linalg import expm
    f = E.Flight((E.Manoeuvre("turn", angle=math.pi, bank=P.bank),), P.speed, 60.0)
    env = E.response(f, P, dt=1.0)
    segs = E.segments(f, P, P.gravity)
    from derivations.simulation import trajectories as tr
    segs = segs + [tr.straight(env.time[-1] - sum(s.duration for s in segs) + 2)]
    t, hm, rm, f_n, w_in, w_c, _ = AD._flight_inputs(segs, P, 1.0, earth=False)
    n = len(env.time) - 1
    Ffn, _ = ES.numeric_model()
    F = Ffn(hm[:n], rm[:n], f_n[0, :n], f_n[1, :n], f_n[2, :n], 0, 0, 0, 0, 0, 0,
            P.gravity, P.radius, 3600.0, 3600.0)
    for k, ax in enumerate("XYZ"):
        x = np.zeros(len(ES.STATES))
        x[AD.IDX[f"b_gyro_{ax}"]] = 1.0
        out = [x[:2].copy()]
        for j in range(n):
            x = expm(F[j]) @ x
            out.append(x[:2].copy())
        mine = np.hypot(*np.array(out).T)
        theirs = np.hypot(*env.rows["gyro.drift"][k].T)
        assert np.max(np.abs(mine - theirs)) < 2e-3 * theirs.max()


# --------------------------------------------------------------------------
# the covariance analysis
# --------------------------------------------------------------------------

def test_the_outage_propagation_is_the_random_rows_closed_forms():
    """No GNSS, one noise source, straight flight, the book's model: σ of δr by Van Loan
    steps equals the SymPy closed forms of the random rows."""
    t = np.array([60.0, 300.0, 600.0])
    cases = {"gyro.arw": AD.IMUModel(AD.SensorModel(noise=1.0), AD.SensorModel()),
             "accel.vrw": AD.IMUModel(AD.SensorModel(), AD.SensorModel(noise=1.0)),
             "gyro.bias_instability": AD.IMUModel(AD.SensorModel(gm_sigma=1.0, gm_tau=P.random_tau_gyro),
                                                  AD.SensorModel()),
             "accel.bias_instability": AD.IMUModel(AD.SensorModel(),
                                                   AD.SensorModel(gm_sigma=1.0, gm_tau=P.random_tau_accel))}
    for key, imu in cases.items():
        tt, s = AD.free_sigma(imu, P, 600.0)
        ref = RR.unit_sigma(key, P, t)
        idx = np.searchsorted(tt, t)
        assert np.allclose(s[idx, 0], ref, rtol=1e-6) and np.allclose(s[idx, 1], ref, rtol=1e-6), key


def test_the_sources_add_up_to_the_filters_covariance():
    an = AD.analyse(_imu(), P)
    total = sum(an.budget_loss.values())
    assert np.allclose(total, an.P_loss, rtol=1e-9, atol=1e-18)
    assert set(an.budget_loss) == set(AD.SOURCES)


def test_heading_is_observable_only_through_what_was_flown():
    imu = _imu()
    turns = AD.analyse(imu, P).residuals()
    straight = AD.analyse(imu, P, P.aided.with_overrides(flown="straight", loss="straight")).residuals()
    # straight: the heading stays near its initial σ; turns: the accelerations reveal it
    assert straight["heading"] > 0.8 * P.aided.initial_heading_accuracy
    assert turns["heading"] < 0.2 * straight["heading"]
    # in straight flight a horizontal accelerometer bias is inseparable from the tilt
    assert straight["accel bias X"] > 0.9 * imu.accel.bias
    assert turns["accel bias X"] < 0.5 * imu.accel.bias


def test_a_loss_anywhere_in_the_turn_takes_the_worst_point():
    an = AD.analyse(_imu(), P)
    assert len(an.loss_times) > 10
    assert an.loss_times[0] >= AD.pattern(P)[1][0] - 1e-9
    r = an.residuals()
    assert r["heading"] == pytest.approx(float(np.max(an.loss_sigma_all["psi_U"])))
    k = int(np.searchsorted(an.loss_times, an.loss))
    assert r["heading"] >= an.loss_sigma_all["psi_U"][k]


# --------------------------------------------------------------------------
# the cross-check with pyins' filter
# --------------------------------------------------------------------------

def test_the_lean_loop_is_pyins_feedback_filter():
    from derivations.verification import aided_mc as AMC
    d = AMC.pyins_feedback_agreement(_imu(), P, 240.0)
    # the two solutions differ by less than the error they estimate
    assert d["heading"] < 0.5 and d["velocity"] < 1.0 and d["position"] < 1.0
    assert d["heading_sigma_pyins"] == pytest.approx(d["heading_sigma_lean"], rel=0.02)


def test_the_attitude_errors_from_matrices_recover_a_known_rotation():
    from pyins import transform

    from derivations.verification import aided_mc as AMC
    true = transform.mat_from_rph(np.array([[10.0, 2.0, 30.0]]))
    est = transform.mat_from_rph(np.array([[10.0, 2.0, 30.1]]))
    psi = AMC._attitude_errors(est, true)
    assert psi[0, 1] == pytest.approx(0.1 * DEG, rel=1e-3)
    assert abs(psi[0, 0]) < 1e-4 * DEG and abs(psi[0, 2]) < 1e-4 * DEG


def test_the_runs_update_is_pyins_kalman_correct_to_the_bit():
    """A run applies each epoch's gain, taken once from pyins' kalman.correct, as
    x + K (z − H x): the state pyins' correct returns, bit for bit, for any x and z."""
    from pyins import kalman

    from derivations.verification import aided_mc as AMC
    rng = np.random.default_rng(7)
    for n, m in ((15, 2), (15, 3), (9, 2)):
        A = rng.normal(size=(n, n))
        P = A @ A.T + n * np.eye(n)
        H = rng.normal(size=(m, n))
        R = np.diag(rng.uniform(0.5, 4.0, m))
        K = AMC._gain(P, H, R)
        for _ in range(5):
            x, z = rng.normal(size=n), rng.normal(size=m) * 10
            assert np.array_equal(x + K @ (z - H @ x), kalman.correct(x, P, z, H, R)[0])
    # and the gain is not vacuous: a different covariance gives another one
    assert not np.array_equal(AMC._gain(2 * P, H, R), K)


def test_the_array_correction_is_pyins_correct_pva():
    import pandas as pd
    from pyins import transform
    from pyins.error_model import InsErrorModel
    from pyins.util import LLA_COLS, RPH_COLS, VEL_COLS

    from derivations.verification import aided_mc as AMC
    em = InsErrorModel(with_altitude=False)
    pva = pd.Series([50.0, 3.0, 1e4, 200.0, 120.0, 0.0, 5.0, -2.0, 40.0],
                    index=LLA_COLS + VEL_COLS + RPH_COLS)
    x = np.array([3.0, -2.0, 0.1, -0.05, 1e-3, -2e-3, 5e-3])
    ref = em.correct_pva(pva, x)
    lla, vel, mat = AMC._correct(em, pva[LLA_COLS].values, pva[VEL_COLS].values,
                                transform.mat_from_rph(pva[RPH_COLS].values), x)
    assert np.allclose(lla, ref[LLA_COLS].values, rtol=1e-12)
    assert np.allclose(vel, ref[VEL_COLS].values, rtol=1e-12)
    assert np.allclose(transform.mat_to_rph(mat), ref[RPH_COLS].values, atol=1e-9)


@pytest.mark.parametrize("flown", ["turns", "straight"])
def test_monte_carlo_of_pyins_filter_sits_in_the_covariance_band(flown):
    from derivations.verification import aided_mc as AMC
    a = P.aided.with_overrides(flown=flown, loss="turn" if flown == "turns" else "straight")
    mc = AMC.monte_carlo(_imu(), P, a, runs=100)
    assert mc.runs == 100 and mc.inside, mc.outside()
    # the band is not vacuous: the heading interval at the loss is within ±40 %
    assert mc.upper["heading"][-1] / mc.lower["heading"][-1] < 1.9


def test_the_build_asserts_a_wider_band_than_it_draws():
    """The band drawn is the runs' 95 % one; the build asks the 99.9 % one of the same
    runs, so a prediction between the two passes the build and is reported outside."""
    import dataclasses

    from derivations.verification import aided_mc as AMC
    a = P.aided.with_overrides(flown="turns", loss="turn")
    mc = AMC.monte_carlo(_imu(), P, a, runs=100)             # the test above's runs (cached)
    assert AMC.BUILD_CONFIDENCE > mc.confidence
    lo, hi, olo, ohi = mc.bands_at(mc.confidence)
    assert all(np.allclose(lo[q], mc.lower[q], rtol=1e-12) and np.allclose(hi[q], mc.upper[q], rtol=1e-12)
               for q in mc.sample)
    assert np.allclose(olo, mc.outage_lower, rtol=1e-12) and np.allclose(ohi, mc.outage_upper, rtol=1e-12)
    assert mc.inside_at(mc.confidence) == mc.inside
    _, wide_hi, _, _ = mc.bands_at(AMC.BUILD_CONFIDENCE)
    assert wide_hi["heading"][-1] > mc.upper["heading"][-1]
    # a covariance above the 95 % band, below the 99.9 % one
    between = dict(mc.predicted, heading=mc.predicted["heading"].copy())
    between["heading"][-1] = (mc.upper["heading"][-1] + wide_hi["heading"][-1]) / 2
    odd = dataclasses.replace(mc, predicted=between)
    assert not odd.inside and ("heading", float(mc.check_times[-1])) in odd.outside()
    assert odd.inside_at(AMC.BUILD_CONFIDENCE)
    # and beyond the wide band the build fails too
    beyond = dict(between, heading=between["heading"].copy())
    beyond["heading"][-1] = 1.01 * wide_hi["heading"][-1]
    assert not dataclasses.replace(mc, predicted=beyond).inside_at(AMC.BUILD_CONFIDENCE)


# --------------------------------------------------------------------------
# figures as the filter sees them
# --------------------------------------------------------------------------

def test_a_turn_on_bias_enters_as_its_sigma_and_a_maximum_is_taken_as_one_sigma():
    imu, conv = FF.convert({"gyro.drift": (1e-5, "bias, 1 sigma", "1 sigma"),
                            "accel.bias": (1e-3, "initial tolerance", "maximum")}, P)
    assert imu.gyro.bias == 1e-5 and imu.accel.bias == 1e-3
    rows = {c.row: c for c in conv}
    assert "conservative" in rows["accel.bias"].rule
    assert rows["gyro.scale_factor"].field == "not a state"


def test_a_scale_factor_tolerance_is_not_a_turn_on_bias():
    """A scale factor or misalignment published as an "initial tolerance" (the
    MPU-6050's 3 %) stays a deterministic row: it must not overwrite the sensor's
    turn-on bias, which the scale-factor rows, converted last, used to do."""
    imu, conv = FF.convert({"gyro.drift": (0.349, "initial tolerance", "maximum"),
                            "gyro.scale_factor": (0.03, "initial tolerance", "maximum"),
                            "accel.misalignment": (0.02, "initial tolerance", "maximum")}, P)
    assert imu.gyro.bias == 0.349 and imu.accel.bias == 0.0
    rows = {c.row: c for c in conv}
    assert rows["gyro.scale_factor"].field == "not a state" and rows["gyro.scale_factor"].value is None
    assert rows["accel.misalignment"].field == "not a state"
    imu, _ = FF.for_product("MPU-6050", P)
    from derivations.specification import products
    mpu = {pr.name: pr for pr in products.load()}["MPU-6050"].figures
    assert imu.gyro.bias == pytest.approx(mpu["gyro.drift"].value)
    assert imu.accel.bias == pytest.approx(mpu["accel.bias"].value)


def test_an_in_run_instability_becomes_a_gauss_markov_sigma_by_the_derived_factor():
    f = FF.gauss_markov_factors()
    # the factors are the derivation's, and the ones the issue quotes roughly
    assert f["c"] == pytest.approx(math.sqrt(2 * math.log(2) / math.pi), rel=1e-12)
    assert 0.60 < f["peak"] < 0.64 and 1.8 < f["x_star"] < 2.0
    imu, conv = FF.convert({"gyro.bias_instability": (2e-6, "in-run bias instability (Allan minimum)",
                                                      "typical")}, P, tau_min={"gyro": 100.0})
    assert imu.gyro.gm_sigma == pytest.approx(2e-6 * f["c"] / f["peak"])
    assert imu.gyro.gm_tau == pytest.approx(100.0 / f["x_star"])
    imu, _ = FF.convert({"accel.bias_instability": (1e-4, "in-run bias instability (Allan minimum)",
                                                    "typical")}, P)
    assert imu.accel.gm_tau == P.random_tau_accel


def test_the_gauss_markov_allan_peak_is_what_allantools_measures():
    """A simulated Gauss–Markov bias (exact AR(1) discretisation): allantools' Allan
    deviation peaks where and how high the derivation says."""
    import allantools
    from scipy.signal import lfilter
    rng = np.random.default_rng(11)
    tc, dt, n = 20.0, 0.5, 2 ** 19
    phi = math.exp(-dt / tc)
    y = lfilter([math.sqrt(1 - phi ** 2)], [1, -phi], rng.standard_normal(n))
    f = FF.gauss_markov_factors()
    taus = tc * np.array([0.5, f["x_star"], 5.0])
    t, ad, _, _ = allantools.oadev(y, rate=1 / dt, data_type="freq", taus=taus)
    assert ad[1] == pytest.approx(f["peak"], rel=0.03)
    assert ad[1] > ad[0] and ad[1] > ad[2]


def test_products_become_filter_models():
    imu, conv = FF.for_product("HG1700", P)
    assert imu.gyro.bias > 0 and imu.gyro.noise > 0 and imu.gyro.gm_sigma == 0
    assert any(c.kind == "not published" for c in conv)
    imu, _ = FF.for_product("STIM300", P)
    assert imu.gyro.gm_sigma > 0 and imu.gyro.noise > 0


# --------------------------------------------------------------------------
# the errors left at the loss, as responses
# --------------------------------------------------------------------------

def test_initial_error_rows_have_the_envelopes_shape_and_grid():
    f = E.Flight((E.Manoeuvre("turn", angle=math.pi, bank=P.bank),), P.speed, 30.0)
    r = IE.response(f, P)
    env = E.response(f, P)
    assert np.array_equal(r.time, env.time)
    assert r.rows["initial.heading"].shape == (1, len(r.time), 2)
    assert r.rows["initial.velocity"].shape == (2, len(r.time), 2)


def test_a_velocity_error_runs_the_schuler_loop():
    """δr of a unit δv_N against an independent integration of the channel (solve_ivp)."""
    from scipy.integrate import solve_ivp
    r = IE.response(E.Flight((), P.speed), P)
    nu2 = P.gravity / P.radius
    sol = solve_ivp(lambda t, y: [y[1], -nu2 * y[0]], (0, r.time[-1]), [0.0, 1.0], t_eval=r.time,
                    rtol=1e-10, atol=1e-12)
    assert np.allclose(r.rows["initial.velocity"][0, :, 0], sol.y[0], atol=1e-6 * np.abs(sol.y[0]).max())
    assert np.all(r.rows["initial.velocity"][0, :, 1] == 0)


def test_a_heading_error_acts_only_when_the_velocity_changes():
    straight = IE.response(E.Flight((), P.speed), P)
    assert np.all(straight.rows["initial.heading"] == 0)
    f = E.Flight((E.Manoeuvre("speed", dv=abs(P.delta_v)),), P.speed_min)
    r = IE.response(f, P)
    # a speed change along N1 with a heading error pushes the error along E1
    assert np.abs(r.rows["initial.heading"][0, :, 1]).max() > 100 * np.abs(r.rows["initial.heading"][0, :, 0]).max()


def test_the_disc_reading_of_a_velocity_error_is_not_the_box():
    r = IE.response(E.Flight((), P.speed), P)
    peak, _ = IE.disc_peak(r.rows["initial.velocity"])
    box, _, _ = E.worst_signs_peak(r.rows["initial.velocity"], np.ones(len(r.time), bool))
    assert box == pytest.approx(math.sqrt(2) * peak, rel=1e-6)


def test_initial_errors_against_pyins():
    from derivations.verification import initial_strapdown as VI
    checks = VI.check(P)
    assert len(checks) == 15
    for c in checks:
        # the derived model with the Earth and transport rates follows pyins within 10 %
        assert c.earth_error < 0.10, c
        if c.error.startswith("velocity"):
            assert c.book_error < 0.15, c
            assert c.at_outage[1] == pytest.approx(c.at_outage[0], rel=0.01)
    by = {(c.flight, c.error): c for c in checks}
    # the book's model misses the heading error's coupling with the Earth and transport rates
    assert by[("straight", "heading")].book_peak == 0 and by[("straight", "heading")].pyins_peak > 1000
    # ... but within the outage after a turn at the loss it holds
    c = by[("turn at the loss", "heading")]
    assert c.at_outage[1] == pytest.approx(c.at_outage[0], rel=0.03)
