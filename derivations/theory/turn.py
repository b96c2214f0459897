"""Levelling, the heading turn, and the tilt a manoeuvre leaves behind.

Frames: body X forward, Y up, Z right (paper's БСК). The local-level frame
used here has axes N1 (the initial heading), U (up) and E1 (to the right of
the initial heading); the body is turned from it by the heading ψ about U,
then by the bank φ about body X. Pitch is zero in the manoeuvres.

Sign conventions: heading ψ turns N1 toward E1 (a right turn is ψ̇ > 0); a
positive bank is a rotation about +X; tilt vectors are small rotations of the
computed level frame, resolved in (N1, E1). Worst cases are taken over the
signs of independent sensor errors, so the direction conventions do not
change any bound.
"""
from __future__ import annotations

import itertools
from functools import lru_cache

import sympy as sp

from ..common.cache import disk_cache
from . import symbols as S
from .channel import solve_channel
from .sensor_models import active_rotation, error_lines, linearise

t = S.t
psi = sp.Symbol("psi", real=True)
phi = sp.Symbol("phi", real=True)
#: sin γ and cos γ as positive symbols: valid for a bank in (0°, 90°), they
#: let SymPy decide the sign of |…| terms in worst cases.
s_gam = sp.Symbol("s_gamma", positive=True)
c_gam = sp.Symbol("c_gamma", positive=True)


# --- levelling ----------------------------------------------------------------

@lru_cache(maxsize=None)
@disk_cache
def levelling_errors():
    """Pitch and roll errors left by levelling with erroneous accelerometers.

    Levelling at rest computes θ̂ = asin(f̃_X/g), γ̂ = atan2(−f̃_Z, f̃_Y) from
    the readings f̃ = f + δa(f) of eq. (2) at the true attitude (θ, γ_r) and
    linearises at a level attitude. Returns ``(dtheta0, dgamma0)``.
    """
    f_level = sp.Matrix([0, S.g, 0])
    C_bn = (active_rotation("Z", S.theta) * active_rotation("X", S.roll)).T
    f_b = C_bn * f_level
    lines = error_lines("accel")
    subs = {S.a[i]: f_b[k] for k, i in enumerate(S.AXES)}
    f_meas = [f_b[k] + lines[i].subs(subs) for k, i in enumerate(S.AXES)]
    theta_hat = sp.asin(f_meas[0] / S.g)
    roll_hat = sp.atan2(-f_meas[2], f_meas[1])
    small = list(S.accel_bias.values()) + list(S.accel_scale.values()) + list(S.accel_mis.values())
    level = {S.theta: 0, S.roll: 0}
    d_theta = linearise(theta_hat - S.theta, small).subs(level)
    d_roll = linearise(roll_hat - S.roll, small).subs(level)
    # the true attitude was taken level: the linearisation is exact to first order
    return sp.simplify(d_theta), sp.simplify(d_roll)


@lru_cache(maxsize=None)
@disk_cache
def residual_after_heading_change(dpsi=S.dpsi):
    """Horizontal specific-force error (N1, E1) after levelling, then a heading change.

    Levelling leaves the computed frame turned by E = Rot_Z(δθ0)·Rot_X(δγ0)
    (the levelling errors, resolved in the level frame at the initial
    heading). With perfect gyros E stays fixed in the level frame while the
    body, and with it the body-fixed accelerometer error, turns by ``dpsi``
    about the vertical. The computed horizontal specific force is then
    E·C_nb·(f_b + δf_b) minus the true one, to first order. For ``dpsi`` = 0 it
    is zero: the levelled errors are invisible in straight flight.
    Returns ``(residual_vector, |residual|²)``.
    """
    d_theta, d_roll = levelling_errors()
    lines = error_lines("accel")
    level = {S.a["X"]: 0, S.a["Y"]: S.g, S.a["Z"]: 0}
    err_b = sp.Matrix([lines[i].subs(level) for i in S.AXES])
    E = active_rotation("Z", d_theta) * active_rotation("X", d_roll)
    C_nb = active_rotation("Y", -dpsi)
    f_b = C_nb.T * sp.Matrix([0, S.g, 0])
    f_hat = E * C_nb * (f_b + err_b)
    small = list(S.accel_bias.values()) + list(S.accel_scale.values()) + list(S.accel_mis.values())
    res = linearise(f_hat - C_nb * f_b, small)
    vec = sp.Matrix([sp.simplify(res[0]), sp.simplify(res[2])])
    return vec, sp.factor(sp.trigsimp(sp.expand(vec.dot(vec))))


# --- the paper's heading-turn model ------------------------------------------------

@lru_cache(maxsize=None)
@disk_cache
def pitch_roll_solution():
    """Solve dδθ/dt = Ω·δγ, dδγ/dt = −Ω·δθ (paper's turn model), Ω = ω_Y·cos γ.

    Returns ``(dtheta(t), dgamma(t), |α|²(t))``.
    """
    from . import paper
    eqs = [sp.Eq(S.dtheta(t).diff(t), paper.TURN_DTHETA_RATE),
           sp.Eq(S.dgamma(t).diff(t), paper.TURN_DGAMMA_RATE)]
    sol = sp.dsolve(eqs, [S.dtheta(t), S.dgamma(t)],
                    ics={S.dtheta(0): S.dtheta0, S.dgamma(0): S.dgamma0})
    res = {s.lhs: sp.simplify(s.rhs) for s in sol}
    th, ga = res[S.dtheta(t)], res[S.dgamma(t)]
    mag2 = sp.simplify(sp.expand(th ** 2 + ga ** 2))
    return th, ga, mag2


def euler_error_rotation_rate():
    """Rate at which body pitch/roll errors rotate when the tilt is fixed in N1-E1.

    With (δθ, δγ) = Rot(ψ)ᵀ·φ for a constant nav-frame tilt φ, the pair turns
    at ψ̇. In a coordinated turn at bank γ the body rates are ω_Y = ψ̇·cos γ,
    ω_Z = ψ̇·sin γ. Returns ``(true_rate, paper_rate)`` in terms of ψ̇:
    ψ̇ and the paper's ω_Y·cos γ = ψ̇·cos²γ.
    """
    psi_dot = sp.Symbol("psi_dot", real=True)
    phi_n = sp.Matrix(sp.symbols("phi_N phi_E", real=True))
    psi_t = sp.Function("psi", real=True)(t)
    rot = sp.Matrix([[sp.cos(psi_t), -sp.sin(psi_t)], [sp.sin(psi_t), sp.cos(psi_t)]])
    pair = rot.T * phi_n
    d_pair = pair.diff(t).subs(sp.Derivative(psi_t, t), psi_dot)
    # d_pair = rate · J · pair with J = [[0, 1], [−1, 0]]
    J = sp.Matrix([[0, 1], [-1, 0]])
    rate = sp.simplify((d_pair[0] / (J * pair)[0]))
    body = active_rotation("X", S.gamma).T * sp.Matrix([0, psi_dot, 0])
    omega_Y = sp.simplify(body[1])
    return rate, sp.simplify(omega_Y * sp.cos(S.gamma)), body


def rot2(angle):
    """Rotation of a (N1, E1) or (X, Z)-horizontal pair by ``angle``."""
    return sp.Matrix([[sp.cos(angle), -sp.sin(angle)], [sp.sin(angle), sp.cos(angle)]])


@lru_cache(maxsize=None)
@disk_cache
def eq8_after_turn():
    """δr(t) after a heading turn of Δψ with levelling-balanced accelerometer errors.

    Before the turn, α0 = δa/g componentwise (levelling). The turn rotates the
    pitch/roll pair by Δψ against the body-fixed δa (the paper's model with a
    rotation angle Δψ). Each horizontal component is a Schuler channel (6)-(7)
    started at the turn's end. Returns ``(dr_vector(t), |dr|(t))``.
    """
    da_x, da_z = sp.symbols("delta_a_X delta_a_Z", real=True)
    da = sp.Matrix([da_x, da_z])
    alpha_after = rot2(S.dpsi) * da / S.g
    comps = []
    for k in range(2):
        sol = solve_channel(0, S.alpha0, S.da, 0)
        comps.append(sol["dr"].subs({S.alpha0: alpha_after[k], S.da: da[k]}, simultaneous=True))
    vec = sp.Matrix(comps)
    mag2 = sp.factor(sp.trigsimp(sp.expand(vec.dot(vec))))
    mag = sp.sqrt(mag2)
    return vec, sp.simplify(mag), (da_x, da_z)


# --- tilt accumulated by gyro errors during a coordinated turn ------------------------

def _c_nb(heading, bank):
    return active_rotation("Y", -heading) * active_rotation("X", bank)


@lru_cache(maxsize=None)
@disk_cache
def manoeuvre_tilt(kind="scale_factor", dpsi=sp.pi):
    """Horizontal tilt (N1, E1) left by gyro errors over roll-in, turn, roll-out.

    Segments: roll from 0 to γ at heading 0; turn through ``dpsi`` at bank γ;
    roll from γ to 0 at heading ``dpsi``. Body rates: ω = (φ̇, 0, 0) in the
    rolls, ω = C_bn·(0, ψ̇, 0) in the turn; the tilt rate is C_nb·δω(ω). Each
    integral is taken in the segment's own angle (dφ or dψ), so the result
    does not depend on the roll rate or the turn rate. The Schuler coupling
    during the turn (a few per cent of T_S) is left out. Returns
    ``{error_symbol: (tilt_N1, tilt_E1)}`` per unit error.
    """
    lines = error_lines("gyro")
    if kind == "scale_factor":
        errs = list(S.gyro_scale.values())
    elif kind == "misalignment":
        errs = list(S.gyro_mis.values())
    else:
        raise ValueError("kind is 'scale_factor' or 'misalignment'")
    others = [e for e in list(S.gyro_drift.values()) + list(S.gyro_scale.values())
              + list(S.gyro_mis.values()) if e not in errs]
    lines = {i: lines[i].subs({e: 0 for e in others}) for i in S.AXES}

    def tilt_rate(rates_b, heading, bank):
        subs = {S.w[i]: rates_b[k] for k, i in enumerate(S.AXES)}
        dw_b = sp.Matrix([lines[i].subs(subs) for i in S.AXES])
        return _c_nb(heading, bank) * dw_b

    # roll-in: dφ from 0 to γ (rate per unit dφ is e_X)
    roll_in = tilt_rate([1, 0, 0], 0, phi).applyfunc(lambda e: sp.integrate(e, (phi, 0, S.gamma)))
    # turn: per unit dψ, body rate C_bn·e_U
    C_nb = _c_nb(psi, S.gamma)
    w_b = C_nb.T * sp.Matrix([0, 1, 0])
    turn = tilt_rate(list(w_b), psi, S.gamma).applyfunc(lambda e: sp.integrate(e, (psi, 0, dpsi)))
    # roll-out: dφ from γ to 0 at heading dpsi
    roll_out = tilt_rate([1, 0, 0], dpsi, phi).applyfunc(lambda e: sp.integrate(e, (phi, S.gamma, 0)))
    total = (roll_in + turn + roll_out).applyfunc(lambda e: sp.expand(sp.simplify(e)))
    horizontal = sp.Matrix([total[0], total[2]])   # N1, E1 (U is heading)
    return {e: tuple(sp.simplify(horizontal[k].diff(e)) for k in range(2)) for e in errs}


def worst_case_norm(coeffs):
    """max over signs s_k = ±1 of |Σ s_k c_k| for 2-vectors c_k (symbolic).

    If every c_k lies on one of the two axes (true for a 180° turn), the worst
    case is sqrt((Σ|c_kN|)² + (Σ|c_kE|)²); sin γ and cos γ are replaced by
    positive symbols so the absolute values resolve for a bank in (0°, 90°).
    Otherwise the maximum over the 2ⁿ sign patterns is returned as ``Max``.
    """
    trig = {sp.sin(S.gamma): s_gam, sp.cos(S.gamma): c_gam}
    vecs = [tuple(sp.simplify(sp.sympify(c).subs(trig)) for c in v) for v in coeffs]
    vecs = [v for v in vecs if v != (0, 0)]
    axis_aligned = all(v[0] == 0 or v[1] == 0 for v in vecs)
    back = {s_gam: sp.sin(S.gamma), c_gam: sp.cos(S.gamma)}
    if axis_aligned:
        n = sum(sp.Abs(v[0]) for v in vecs)
        e = sum(sp.Abs(v[1]) for v in vecs)
        out = sp.sqrt(sp.simplify(n) ** 2 + sp.simplify(e) ** 2).subs(back)
        return sp.simplify(resolve_abs_on_bank(out))
    cands = []
    for signs in itertools.product((1, -1), repeat=len(vecs) - 1):
        sx = vecs[0][0] + sum(s * v[0] for s, v in zip(signs, vecs[1:]))
        sy = vecs[0][1] + sum(s * v[1] for s, v in zip(signs, vecs[1:]))
        cands.append(sp.sqrt(sx ** 2 + sy ** 2).subs(back))
    return sp.Max(*cands)


def resolve_abs_on_bank(expr):
    """Replace each |f(γ)| by ±f(γ) where f keeps one sign for γ in (0, π/2).

    The sign is proved, not sampled: ``solveset`` shows f has no zero in the
    open interval, so f's sign there is its sign at γ = π/4.
    """
    bank = sp.Interval.open(0, sp.pi / 2)

    def fix(arg):
        zeros = sp.solveset(arg, S.gamma, bank)
        if zeros != sp.S.EmptySet:
            return sp.Abs(arg)
        return arg if arg.subs(S.gamma, sp.pi / 4) > 0 else -arg

    return expr.replace(lambda e: isinstance(e, sp.Abs) and e.args[0].free_symbols <= {S.gamma},
                        lambda e: fix(e.args[0]))


@lru_cache(maxsize=None)
def turn_velocity_step(dpsi=sp.pi):
    """Velocity error left by accelerometer scale factors over a coordinated turn.

    In a coordinated turn at bank γ the specific force is along body Y,
    f_b = (0, g/cos γ, 0); the scale-factor errors of eq. (2) give
    δf_b = −diag(δk_a)·f_b, resolved in the level frame by C_nb(ψ, γ). Time
    runs as dt = V·dψ/(g·tan γ) (turn rate g·tan γ/V), so the horizontal
    velocity error is the integral over ψ from 0 to ``dpsi``. Returns
    ``{error_symbol: (δv_N1, δv_E1)}`` per unit error; only δk_aY survives,
    with magnitude 2V·sin(Δψ/2): the chord of the velocity vector.
    """
    lines = error_lines("accel")
    keep = set(S.accel_scale.values())
    others = {e: 0 for e in list(S.accel_bias.values()) + list(S.accel_mis.values())}
    f_b = [0, S.g / sp.cos(S.gamma), 0]
    subs = {S.a[i]: f_b[k] for k, i in enumerate(S.AXES)}
    df_b = sp.Matrix([lines[i].subs(others).subs(subs) for i in S.AXES])
    df_n = _c_nb(psi, S.gamma) * df_b
    dt_dpsi = S.V / (S.g * sp.tan(S.gamma))
    dv = (df_n * dt_dpsi).applyfunc(lambda e: sp.simplify(sp.integrate(sp.expand(e), (psi, 0, dpsi))))
    horizontal = sp.Matrix([dv[0], dv[2]])
    return {e: tuple(sp.simplify(horizontal[k].diff(e)) for k in range(2)) for e in keep}
