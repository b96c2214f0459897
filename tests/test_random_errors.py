"""Random errors: derivation checked by independent routes, Monte Carlo in pyins, rules."""
import contextlib
import dataclasses
import io
import json
import math

import numpy as np
import pytest
import sympy as sp
from scipy import integrate, stats

from derivations import cli
from derivations.specification import params
from derivations.specification import random_rows as RR
from derivations.theory import channel
from derivations.theory import random_errors as RE
from derivations.theory import symbols as S
from derivations.verification import monte_carlo as MC

P = params.load()


def _h(sensor):
    """Impulse response, numeric, at the file's R and g."""
    return sp.lambdify(S.t, RE.impulse_response(sensor).subs({S.R: P.radius, S.g: P.gravity}))


def _ode_impulse(sensor, t_end):
    """Independent route: integrate the two-state loop numerically from x(0) = b."""
    nu2 = P.gravity / P.radius
    x0 = [1.0, 0.0] if sensor == "accel" else [0.0, 1.0]       # δa enters δv̇, δω enters α̇
    A = np.array([[0.0, -P.gravity], [1.0 / P.radius, 0.0]])

    def f(_, y):
        return [*(A @ y[:2]), y[0]]
    sol = integrate.solve_ivp(f, (0, t_end), [*x0, 0.0], rtol=1e-11, atol=1e-12, dense_output=True)
    return sol, nu2


@pytest.mark.parametrize("sensor", ["gyro", "accel"])
def test_impulse_response_matches_an_independent_integration(sensor):
    # the model's input vectors: δa drives δv̇ with gain 1, δω drives α̇ with gain 1
    b = RE.input_vector(sensor)
    assert list(b) == ([0, 1] if sensor == "gyro" else [1, 0])
    sol, _ = _ode_impulse(sensor, 3000.0)
    h = _h(sensor)
    for tt in (60.0, 600.0, 2500.0):
        assert h(tt) == pytest.approx(sol.sol(tt)[2], rel=1e-7)
    # h(0) = 0: an impulse moves velocity or tilt, not position
    assert h(0.0) == 0


@pytest.mark.parametrize("sensor", ["gyro", "accel"])
def test_white_variance_against_quadrature(sensor):
    h = _h(sensor)
    key = "gyro.arw" if sensor == "gyro" else "accel.vrw"
    for T in (100.0, 600.0, 3000.0):
        num = integrate.quad(lambda s: h(s) ** 2, 0, T, epsrel=1e-11, limit=200)[0]
        assert RR.unit_sigma(key, P, [T])[0] ** 2 == pytest.approx(num, rel=1e-8)


@pytest.mark.parametrize("sensor", ["gyro", "accel"])
def test_gauss_markov_variance_against_double_quadrature_and_limits(sensor):
    key = sensor + ".bias_instability"
    h = _h(sensor)
    f = RR._lambdified(key)
    T = 600.0
    for tc in (120.0, 3600.0):
        num = integrate.dblquad(lambda a, b: h(a) * h(b) * math.exp(-abs(a - b) / tc), 0, T, 0, T,
                                epsrel=1e-8)[0]
        assert f(T, P.radius, P.gravity, tc) == pytest.approx(num, rel=1e-6)
    # τ_c → ∞: a random constant bias, whose response is the constant-drift solution (dsolve)
    const = channel.solve_channel(0, 0, S.da, 0)["dr"] if sensor == "accel" else \
        channel.solve_channel(0, 0, 0, S.dw)["dr"]
    const = float(const.subs({S.da: 1, S.dw: 1, S.R: P.radius, S.g: P.gravity, S.t: T}))
    assert f(T, P.radius, P.gravity, 1e9) == pytest.approx(const ** 2, rel=1e-5)
    # τ_c → 0 with σ² = q/(2τ_c): white noise of PSD q
    white = RR._lambdified("gyro.arw" if sensor == "gyro" else "accel.vrw")(T, P.radius, P.gravity, 1.0)
    tc = 0.05
    assert f(T, P.radius, P.gravity, tc) / (2 * tc) == pytest.approx(white, rel=1e-3)


def test_rayleigh_factor_against_scipy():
    assert RE.k_factor("R95") == pytest.approx(stats.rayleigh.ppf(0.95), rel=1e-12)
    assert RE.k_factor("CEP") == pytest.approx(stats.rayleigh.ppf(0.5), rel=1e-12)
    assert RE.k_factor("1sigma-per-axis") == 1.0
    cdf, _ = RE.rayleigh()
    # the derived CDF is the chi distribution with two degrees of freedom
    assert float(cdf.subs({RE.rho: 1.7, RE.sigma_r: 1})) == pytest.approx(stats.chi.cdf(1.7, 2), rel=1e-12)


def test_bound_spends_delta_r_and_scales():
    for key in RE.ROW_KEYS:
        b = RR.bound(key, P)
        # k·σ at the bound, at the outage time (σ grows over the outage), is δr
        assert RE.k_factor(P.random_reading) * b * RR.unit_sigma(key, P, [P.outage])[0] == \
            pytest.approx(P.delta_r, rel=1e-9)
        s = RR.unit_sigma(key, P, np.linspace(0, P.outage, 50))
        assert np.all(np.diff(s) >= 0)
        assert RR.bound(key, P.with_overrides(delta_r="4 nmi")) == pytest.approx(2 * b, rel=1e-12)
        cep = RR.bound(key, dataclasses.replace(P, random_reading="CEP"))
        assert cep / b == pytest.approx(stats.rayleigh.ppf(0.95) / stats.rayleigh.ppf(0.5), rel=1e-9)


def test_datasheet_units():
    # 1 °/√h = (π/180)/60 rad/√s; 1 m/s/√h = 1/60 m/s/√s; 1 µg = 9.80665e-6 m/s²
    assert RR.from_datasheet("gyro.arw", 1.0) == pytest.approx(math.pi / 180 / 60, rel=1e-12)
    assert RR.from_datasheet("accel.vrw", 1.0) == pytest.approx(1 / 60, rel=1e-12)
    assert RR.from_datasheet("gyro.bias_instability", 1.0) == pytest.approx(math.pi / 180 / 3600, rel=1e-12)
    assert RR.from_datasheet("accel.bias_instability", 1.0) == pytest.approx(9.80665e-6, rel=1e-12)
    for r in RR.rows(P):
        assert "e-" not in r["display"] and "e+" not in r["display"] and "nan" not in r["display"]


def test_rss_of_the_four_rows_at_their_single_bounds():
    # each row alone at its bound has k·σ = δr at the end of the outage, where every row
    # peaks: four independent ones together reach √4 = 2 δr (the joint budget's ρ)
    values = {k: RR.bound(k, P) for k in RE.ROW_KEYS}
    k = RR.k_factor(P.random_reading)
    assert k * RR.sigma_total(P, values) / P.delta_r == pytest.approx(2.0, rel=1e-9)
    half = {key: 0.5 * v for key, v in values.items()}
    assert RR.sigma_total(P, half) == pytest.approx(0.5 * RR.sigma_total(P, values), rel=1e-12)


@pytest.mark.parametrize("key", RE.ROW_KEYS)
def test_monte_carlo_in_pyins_brackets_the_derived_sigma(key):
    mc = MC.monte_carlo(key, P, runs=80, seed=3)
    assert mc.inside, (mc.lower, mc.derived_at_checks, mc.upper)
    # the check can fail: 1.5 times the parameter is outside the interval at the outage time
    big = MC.monte_carlo(key, P, runs=80, seed=3, value=1.5 * RR.bound(key, P))
    assert np.all(big.lower[-1] > RR.bound(key, P) * RR.unit_sigma(key, P, [P.outage])[0])


@pytest.mark.parametrize("mutate, field", [
    (lambda d: d["random"].update(probability_reading="R99"), "random.probability_reading"),
    (lambda d: d["random"].update(gyro_correlation_time="1 m"), "random.gyro_correlation_time"),
    (lambda d: d["random"].update(accel_correlation_time="0 s"), "random.accel_correlation_time"),
    (lambda d: d["random"].update(accel_correlation_time=60), "random.accel_correlation_time"),
    (lambda d: d["random"].update(deterministic_share=0.8), "random.deterministic_share"),
    (lambda d: d["random"].update(gyro_correlation_time="1e-300 s"), "random.gyro_correlation_time"),
    (lambda d: d["random"].update(accel_correlation_time="1000 hour"), "random.accel_correlation_time"),
    (lambda d: d["random"].update(sigma="1"), "random.sigma"),
])
def test_random_section_errors_name_the_field(write_params, mutate, field):
    with pytest.raises(params.ParameterError) as exc:
        params.load(write_params(mutate))
    assert str(exc.value).startswith(field + ":") and "\n" not in str(exc.value)


def test_random_section_is_read(write_params):
    p = params.load(write_params(lambda d: d["random"].update(probability_reading="CEP",
                                                               gyro_correlation_time="10 min")))
    assert p.random_reading == "CEP" and p.random_tau_gyro == pytest.approx(600.0)


def test_cli_outputs_carry_the_random_rows():
    for fmt in ("md", "csv"):
        buf = io.StringIO()
        with contextlib.redirect_stdout(buf):
            assert cli.main(["table", "--format", fmt]) == 0
        out = buf.getvalue()
        for r in RR.rows(P):
            assert r["display"] in out
    js = json.loads(json.dumps(RR.json_section(P)))
    assert set(js["rows"]) == set(RE.ROW_KEYS) and js["k"] == pytest.approx(stats.rayleigh.ppf(0.95))


def test_the_unit_by_monte_carlo_within_delta_r():
    """The verification object of the random rows (VER-UNIT-MC), run as a test: at
    the book's parameter file, 400 strapdown runs of the unit at its limits (every
    random process on every axis, the deterministic errors with the worst joint
    signs): the reading's quantile, and its upper confidence limit, within δr at
    every check time, and below the rule |d| + k·σ it was allocated by."""
    import numpy as np
    from derivations.verification import monte_carlo
    p = params.load()
    mc = monte_carlo.joint(p)
    assert mc.runs >= 400 and mc.probability == pytest.approx(0.95)
    assert mc.passed and mc.quantile_ratio <= 1.0
    assert np.all(mc.quantile <= mc.linear * 1.05)
    # the interval brackets the estimate
    assert np.all(mc.lower <= mc.quantile) and np.all(mc.quantile <= mc.upper)
    # issue 36: the runs start with the errors at the loss (heading, velocity), as the
    # joint check does, so the rule |d| + k·σ reaches the joint check's peak, and the
    # population's quantile is above the deterministic part alone at its worst time
    from derivations.verification import checks
    jc = checks.joint_check(p, horizon="outage")
    assert mc.linear.max() / p.delta_r == pytest.approx(jc.ratio, rel=0.03)
    assert mc.quantile[mc.worst] > mc.deterministic[mc.worst]


def test_a_population_at_the_probability_limits_within_delta_r():
    """The probability statistic verified (issue 36): 400 units drawn from the
    population at the probability allocation's 1σ (every source, the errors at
    the loss included), flown in the strapdown simulation on the governing flight
    and the next worst: the quantile's upper confidence limit within δr at every
    check time; the linear model's radius peaks at (1 − margin − reserve)·δr and
    the simulation is nowhere above it by more than the model margin (at the
    quantile's lower confidence limit); the sources the runs
    draw are the ones asked for (with the noise rows alone the error at the end is
    smaller than with every source)."""
    import numpy as np
    from derivations.verification import monte_carlo as MC
    p = params.load()
    flights = MC.population_flights(p, "equal")
    assert len(flights) == 2 and flights[0] != flights[1]
    for f in flights:
        mc = MC.population(p, f)
        assert mc.runs == 400 and mc.passed and mc.upper_ratio < 1.0
        assert mc.linear_ratio == pytest.approx(1 - p.margin - p.reserve, abs=2e-3)
        # nowhere above the linear model by more than the margin, but for the sampling
        assert np.all(mc.lower <= mc.linear * (1 + p.margin))
        assert np.all(mc.lower <= mc.quantile) and np.all(mc.quantile <= mc.upper)
    every = MC.population(p, flights[0])
    noise = MC.population(p, flights[0], sources="noise")
    assert noise.quantile[-1] < every.quantile[-1] and noise.linear[-1] < every.linear[-1]
    with pytest.raises(ValueError, match="sources"):
        MC.population(p, flights[0], sources="turn-on")
