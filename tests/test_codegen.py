"""The generated module: not stale, equal to the SymPy expressions, accurate."""
import math

import mpmath
import numpy as np
import sympy as sp

from derivations import codegen, generated_bounds as G, symbols as S


def test_committed_module_is_up_to_date():
    assert codegen.TARGET.read_text(encoding="utf-8") == codegen.render(), \
        "generated_bounds.py is stale: run python -m derivations.codegen"


def test_generated_matches_symbolic_at_random_points():
    rng = np.random.default_rng(42)
    exprs = codegen.expressions()
    n = 200
    pts = {
        "delta_r": rng.uniform(100, 2e4, n), "t_out": rng.uniform(1, 2e4, n),
        "gamma": rng.uniform(0.05, 1.5, n), "dV": rng.uniform(1, 500, n), "V": rng.uniform(50, 300, n),
        "R": rng.uniform(6.3e6, 6.4e6, n), "g": rng.uniform(9.7, 9.9, n),
    }
    for name, (expr, _doc) in exprs.items():
        plain = expr.replace(lambda e: isinstance(e, (codegen.XMinusSin, codegen.OneMinusCos)),
                             lambda e: e.rewrite(sp.sin))
        f = sp.lambdify(codegen.ARGS, plain, "mpmath")
        got = G.FUNCTIONS[name](**pts)
        for k in range(0, n, 10):
            with mpmath.workdps(40):
                ref = float(f(*[mpmath.mpf(pts[a][k]) for a in codegen.ARG_NAMES]))
            assert abs(got[k] - ref) <= 1e-12 * abs(ref), (name, k, got[k], ref)


def test_drift_bound_accurate_from_1ms_to_many_schuler_periods():
    R, g, dr = 6.371e6, 9.81, 3704.0
    TS = 2 * math.pi * math.sqrt(R / g)
    ts = np.concatenate([np.geomspace(1e-3, 50 * TS, 400), [0.5, 1.0, 600.0]])
    got = G.gyro_drift_worst(dr, ts, 0.5, 200.0, 200.0, R, g)
    with mpmath.workdps(60):
        nu = mpmath.sqrt(mpmath.mpf(g) / R)
        for t, v in zip(ts, got):
            x = nu * mpmath.mpf(t)
            ref = mpmath.mpf(dr) / (mpmath.sqrt(2) * R * (mpmath.mpf(t) - mpmath.sin(x) / nu))
            assert abs(v - float(ref)) <= 1e-12 * float(ref), (t, v, float(ref))


def test_naive_formula_would_fail_the_accuracy_requirement():
    """The reason for the rewrite: the plain formula loses digits for small t."""
    R, g, dr, t = 6.371e6, 9.81, 3704.0, 1e-3
    TS = 2 * math.pi * math.sqrt(R / g)
    naive = dr / (math.sqrt(2) * R * (t - TS / (2 * math.pi) * math.sin(2 * math.pi * t / TS)))
    good = G.gyro_drift_worst(dr, t, 0.5, 200.0, 200.0, R, g)
    assert abs(naive / good - 1) > 1e-6
