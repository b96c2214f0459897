"""The one-channel Schuler loop: model (3)-(4) from kinematics, solution (6)-(7).

Geometry (a vertical plane through the track): the aircraft flies along a great
circle of radius R; x is its true along-track position, the true local
vertical n turns (clockwise in the plane, seen with the cross-track axis z
toward the reader) by x/R. The navigator carries a computed level frame whose
angle it propagates with the transport rate of its *computed* velocity,
−v̂/R, plus the error of its gyros about z. Its accelerometers' readings,
resolved in that computed frame, are integrated to velocity.

α is the paper's angle between the true and the computed vertical, with the
sign that makes gravity leak in as −g·α; δω is the gyro error about
ξ = n × n̂ (= −z for a positive α), δa the accelerometer error along the
computed horizontal. Products of α with the aircraft's own acceleration are
dropped: the model is for unaccelerated flight between manoeuvres.
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from ..common.cache import disk_cache
from . import symbols as S
from .sensor_models import linearise

t, R, g = S.t, S.R, S.g


@lru_cache(maxsize=None)
def kinematic_model():
    """Derive the right-hand sides of (3) and (4) from the geometry above.

    Returns ``(dv_rate, alpha_rate)``: d(δv)/dt and dα/dt as expressions in
    δv(t), α(t), δa, δω.
    """
    x = sp.Function("x", real=True)(t)            # true along-track position
    v = sp.diff(x, t)
    a_h = sp.Symbol("a_h", real=True)              # true horizontal acceleration
    a_v = sp.Symbol("a_v", real=True)              # true vertical acceleration
    dw_z = sp.Symbol("delta_omega_z", real=True)   # gyro error about +z
    alpha_ccw = sp.Symbol("alpha_ccw", real=True)  # computed-frame tilt, ccw

    # attitude: true frame angle −x/R; computed frame driven by −v̂/R + δω_z
    v_hat = v + S.dv(t)
    computed_rate = -v_hat / R + dw_z
    true_rate = sp.diff(-x / R, t)
    alpha_ccw_rate = computed_rate - true_rate       # d/dt(Θ̂ − (−x/R))
    # the paper's α is −alpha_ccw; its δω is the gyro error about ξ = −z
    alpha_rate = sp.expand(-alpha_ccw_rate).subs(dw_z, -S.dw)

    # velocity: specific force (a_h, g + a_v) in the true frame, read along the
    # computed horizontal axis (cos α_ccw, sin α_ccw), plus the sensor error δa
    f_hat = a_h * sp.cos(alpha_ccw) + (g + a_v) * sp.sin(alpha_ccw) + S.da
    dv_rate = linearise(f_hat - a_h, [alpha_ccw])
    dv_rate = dv_rate.subs({a_h: 0, a_v: 0})           # unaccelerated flight
    dv_rate = dv_rate.subs(alpha_ccw, -S.alpha(t))
    return sp.expand(dv_rate), sp.expand(alpha_rate.subs(S.alpha(t), S.alpha(t)))


def odes():
    """The model (3)-(4) as SymPy equations."""
    dv_rate, alpha_rate = kinematic_model()
    return [sp.Eq(S.dv(t).diff(t), dv_rate), sp.Eq(S.alpha(t).diff(t), alpha_rate)]


def system_matrix():
    """A in d/dt [δv, α] = A·[δv, α] + b, read off the derived model."""
    rates = sp.Matrix(kinematic_model())
    return rates.jacobian([S.dv(t), S.alpha(t)])


def characteristic_roots():
    """Roots of det(λI − A): the loop's natural frequencies."""
    lam = sp.Symbol("lambda")
    poly = sp.factor((lam * sp.eye(2) - system_matrix()).det())
    return poly, sp.solve(poly, lam)


def schuler_period():
    """T_S = 2π/|Im λ| from the characteristic roots."""
    _, roots = characteristic_roots()
    omega = sp.simplify(sp.Abs(sp.im(roots[0])))
    return sp.simplify(2 * sp.pi / omega)


@lru_cache(maxsize=None)
@disk_cache
def solve_channel(v0=0, a0=S.alpha0, da=S.da, dw=S.dw):
    """Solve (3)-(4) with dsolve; δv(0) = v0, α(0) = a0; constant δa, δω.

    Returns ``dict(dv=…, alpha=…, dr=…)``, with δr(t) = ∫₀ᵗ δv and δr(0) = 0.
    """
    eqs = [e.subs({S.da: da, S.dw: dw}) for e in odes()]
    sol = sp.dsolve(eqs, [S.dv(t), S.alpha(t)],
                    ics={S.dv(0): v0, S.alpha(0): a0})
    out = {}
    for s in sol:
        key = "dv" if s.lhs == S.dv(t) else "alpha"
        out[key] = sp.simplify(sp.expand_complex(s.rhs))
    tau = sp.Symbol("tau", nonnegative=True)
    out["dr"] = sp.simplify(sp.integrate(out["dv"].subs(t, tau), (tau, 0, t)))
    return out


def residuals(solution, v0=0, a0=S.alpha0, da=S.da, dw=S.dw):
    """Substitute a solution back into the ODEs and initial conditions.

    Returns the list of residuals, each of which simplifies to zero for a
    correct solution.
    """
    dv_rate, alpha_rate = kinematic_model()
    subs = {S.dv(t): solution["dv"], S.alpha(t): solution["alpha"], S.da: da, S.dw: dw}
    res = [
        sp.diff(solution["dv"], t) - dv_rate.subs(subs),
        sp.diff(solution["alpha"], t) - alpha_rate.subs(subs),
        sp.diff(solution["dr"], t) - solution["dv"],
        solution["dv"].subs(t, 0) - v0,
        solution["alpha"].subs(t, 0) - a0,
        solution["dr"].subs(t, 0),
    ]
    return [sp.simplify(r) for r in res]


@lru_cache(maxsize=None)
@disk_cache
def matrix_exponential_solution(v0=0, a0=S.alpha0, da=S.da, dw=S.dw):
    """Independent check of :func:`solve_channel`: x(t) = e^{At}x0 + ∫ e^{A(t−s)} b ds."""
    A = system_matrix()
    b = sp.Matrix(kinematic_model()).subs({S.dv(t): 0, S.alpha(t): 0, S.da: da, S.dw: dw})
    s = sp.Symbol("s", nonnegative=True)
    phi = sp.simplify((A * t).exp())
    forced = (A * (t - s)).exp() * b
    x = phi * sp.Matrix([v0, a0]) + forced.applyfunc(lambda e: sp.integrate(e, (s, 0, t)))
    return {"dv": sp.simplify(x[0]), "alpha": sp.simplify(x[1])}


def schuler_form(expr):
    """Rewrite sqrt(g/R) phases with T_S = 2π·sqrt(R/g) for display only."""
    return sp.simplify(expr.subs(sp.sqrt(g) * t / sp.sqrt(R), 2 * sp.pi * t / S.T_S))


def tilt_step_response():
    """δr(t) after a tilt step Δα applied in balanced flight (δv = 0, δa = g·α0).

    This is the response every "after the manoeuvre" row of the tables uses:
    the manoeuvre leaves the loop balanced except for a tilt change Δα.
    """
    dalpha = sp.Symbol("Delta_alpha", real=True)
    sol = solve_channel(0, S.alpha0 + dalpha, S.g * S.alpha0, 0)
    return dalpha, sp.simplify(sol["dr"])


def velocity_step_response():
    """δr(t) after a velocity-error step δv0 in balanced flight (α0 = 0, δa = 0)."""
    sol = solve_channel(S.dv0, 0, 0, 0)
    return sp.simplify(sol["dr"])
