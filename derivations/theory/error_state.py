"""The error state of the integrated navigator: F and G derived from the book's model.

The aided filter of the chapter *The aided phase* is an error-state Kalman
filter over the book's own error model, extended to both horizontal channels
and the heading. This module derives its dynamics, dx/dt = F·x + G·w, with
SymPy; nothing of F or G is typed.

Frames and conventions
----------------------
* Level frame (N1, U, E1) of :mod:`derivations.theory.turn` (right-handed: E1 =
  N1 × U); the body (X forward, Y up, Z right) is turned from it by the heading
  about U and the bank about X, C = C_nb(heading, bank) (body → level).
* The attitude error ψ: the navigator's body-to-level matrix is
  Ĉ = (I − [ψ×])·C. Its vertical component ψ_U is the heading error (computed
  minus true, positive to the right); ψ_N, ψ_E are the tilts. The computed
  specific force is then f − ψ×f: the coupling −ψ×f of the envelope
  (:mod:`derivations.specification.envelope`).
* Errors are computed minus true; sensor errors δω_b, δf_b (body axes) as in
  eqs. (1)-(2).
* ψ-angle formulation: true and computed quantities are both referred to the
  navigator's computed level frame, which turns at ω_in (Earth rate + transport
  rate); the velocity equation carries the Coriolis-and-transport rate
  ω_c = 2Ω + ρ. With ω_in = ω_c = 0 (the book's model, ``earth=False``) the
  equations reduce to the ψ-form (3)-(4) in both channels,
  δr̈ = −ν²·δr − g·ψ + δa, ψ̇ = δω (:func:`book_channel_check`).

What is derived
---------------
* :func:`attitude_rate`: ψ̇ from the two Poisson equations, the true
  Ċ = C[ω_b×] − [ω_in×]C and the computed one with ω_b + δω_b, linearised;
* :func:`velocity_rate`: δv̇ from the true and computed specific-force
  integration, Ĉ(f_b + δf_b) − C f_b, the gravity of the true position seen
  from the computed one (a sphere of radius R: −(g/R)·δr), and the Coriolis
  term −ω_c × δv; the vertical channel is held (altitude known, as in the
  strapdown runs: pyins ``with_altitude=False``);
* the position rate δṙ = δv (the channel's δr = ∫δv, transport-rate rotation
  of δr dropped as in pyins' model);
* the sensor errors as states: turn-on biases b (random constants, optionally
  random-walking: ḃ = w), in-run Gauss–Markov biases m (ṁ = −m/τ + w), white
  noise n (ARW, VRW) on the readings. Scale factors and misalignments are not
  states of this filter (they stay the book's deterministic rows at their full
  value); their coupling, the Jacobians of eqs. (1)-(2), is
  :func:`sensor_coupling`.

F and G are the Jacobians of the derived rates with respect to the state and
the noise; :func:`numeric_model` lambdifies them for the covariance analysis
(:mod:`derivations.specification.aided`).
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from ..common.cache import disk_cache
from . import symbols as S
from .sensor_models import error_lines, linearise
from .turn import _c_nb, phi, psi

#: the navigation part of the state, in order
NAV_STATES = (S.err_r["N"], S.err_r["E"], S.err_v["N"], S.err_v["E"],
              S.err_psi["N"], S.err_psi["U"], S.err_psi["E"])
#: the sensor part: turn-on biases (gyro, accel) and in-run Gauss–Markov biases
SENSOR_STATES = (tuple(S.gyro_bias_state.values()) + tuple(S.accel_bias_state.values())
                 + tuple(S.gyro_gm_state.values()) + tuple(S.accel_gm_state.values()))
STATES = NAV_STATES + SENSOR_STATES
#: names of the states, for tables and arrays (same order as STATES)
STATE_NAMES = ("dr_N", "dr_E", "dv_N", "dv_E", "psi_N", "psi_U", "psi_E",
               "b_gyro_X", "b_gyro_Y", "b_gyro_Z", "b_accel_X", "b_accel_Y", "b_accel_Z",
               "m_gyro_X", "m_gyro_Y", "m_gyro_Z", "m_accel_X", "m_accel_Y", "m_accel_Z")

#: white noises: readings (ARW, VRW), bias random walks, Gauss–Markov drives
_W = {kind: {i: sp.Symbol(f"w_{kind}_{i}", real=True) for i in S.AXES}
      for kind in ("walk_omega", "walk_a", "gm_omega", "gm_a")}
NOISES = (tuple(S.gyro_noise.values()) + tuple(S.accel_noise.values())
          + tuple(_W["walk_omega"].values()) + tuple(_W["walk_a"].values())
          + tuple(_W["gm_omega"].values()) + tuple(_W["gm_a"].values()))
#: the noise groups (three axes each), in the order of NOISES
NOISE_GROUPS = ("gyro.white", "accel.white", "gyro.walk", "accel.walk", "gyro.gm", "accel.gm")

_LEVEL = ("N", "U", "E")


def skew(v) -> sp.Matrix:
    """[v×]: the matrix with [v×]·u = v × u."""
    v = sp.Matrix(v)
    return sp.Matrix([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


def vee(M) -> sp.Matrix:
    """The vector of a skew-symmetric matrix (inverse of :func:`skew`)."""
    return sp.Matrix([M[2, 1], M[0, 2], M[1, 0]])


def _vec(d, axes) -> sp.Matrix:
    return sp.Matrix([d[i] for i in axes])


@lru_cache(maxsize=None)
def attitude_rate():
    """ψ̇ derived from the true and the computed Poisson equations
    (:func:`_attitude_rate_disk`, derived once per change of the package's sources).

    C = C_nb(heading, bank); true Ċ = C[ω_b×] − [ω_in×]C, computed
    Ĉ̇ = Ĉ[(ω_b + δω_b)×] − [ω_in×]Ĉ with Ĉ = (I − [ψ×])C, and by the product
    rule Ĉ̇ = −[ψ̇×]C + (I − [ψ×])Ċ. The difference, to first order in ψ and
    δω_b and multiplied by Cᵀ, is −[ψ̇×]; the body rate ω_b cancels. Returns
    the 3-vector ψ̇ (N1, U, E1) in ψ, δω_b (symbols ``delta_omega_X`` ...) and ω_in.
    """
    return _attitude_rate_disk()


@disk_cache
def _attitude_rate_disk():
    C = _c_nb(psi, phi)
    w_b = sp.Matrix(sp.symbols("w_bX w_bY w_bZ", real=True))
    dw = sp.Matrix([sp.Symbol(f"delta_omega_{i}", real=True) for i in S.AXES])
    w_in = _vec(S.w_in, _LEVEL)
    ps = _vec(S.err_psi, _LEVEL)
    I3 = sp.eye(3)
    C_dot = C * skew(w_b) - skew(w_in) * C
    C_hat = (I3 - skew(ps)) * C
    C_hat_dot = C_hat * skew(w_b + dw) - skew(w_in) * C_hat
    # −[ψ̇×]C = Ĉ̇ − (I − [ψ×])Ċ, to first order
    rhs = linearise(C_hat_dot - (I3 - skew(ps)) * C_dot, list(ps) + list(dw))
    M = (rhs * C.T).applyfunc(lambda e: sp.simplify(sp.trigsimp(sp.expand(e))))
    # M must be skew-symmetric: the check that the linearisation is consistent
    assert (M + M.T).applyfunc(sp.simplify) == sp.zeros(3, 3)
    return (-vee(M)).applyfunc(sp.expand), dw


@lru_cache(maxsize=None)
def velocity_rate():
    """δv̇ (horizontal) derived from the true and the computed velocity equations
    (:func:`_velocity_rate_disk`, derived once per change of the package's sources).

    v̇ = C f_b + g(r) − ω_c × v, the same with Ĉ, f_b + δf_b, the computed
    position and v̂; gravity of a sphere of radius R, g(r) = −g·r/|r|, seen in
    the computed level frame (the computed position straight above the Earth's
    centre, the true one displaced by −δr). f_b is written C ᵀf_n with the
    level-frame specific force f_n. Returns ``(δv̇_N, δv̇_E)`` and the symbols of
    δf_b (``delta_a_X`` ...).
    """
    return _velocity_rate_disk()


@disk_cache
def _velocity_rate_disk():
    C = _c_nb(psi, phi)
    df = sp.Matrix([sp.Symbol(f"delta_a_{i}", real=True) for i in S.AXES])
    ps = _vec(S.err_psi, _LEVEL)
    f_n = _vec(S.f_lvl, _LEVEL)
    w_c = _vec(S.w_cor, _LEVEL)
    dv = sp.Matrix([S.err_v["N"], 0, S.err_v["E"]])      # vertical channel held
    dr = sp.Matrix([S.err_r["N"], 0, S.err_r["E"]])
    U = sp.Matrix([0, 1, 0])
    f_b = C.T * f_n
    # gravity: computed position R·U, true position R·U − δr
    r_true = S.R * U - dr
    g_true = -S.g * r_true / sp.sqrt(r_true.dot(r_true))
    g_hat = -S.g * U
    # computed minus true; the Coriolis term is linear in v, so its difference is −ω_c×δv
    rate = ((sp.eye(3) - skew(ps)) * C * (f_b + df) - C * f_b) + (g_hat - g_true) - w_c.cross(dv)
    small = list(ps) + list(df) + [S.err_r["N"], S.err_r["E"], S.err_v["N"], S.err_v["E"]]
    rate = linearise(rate, small).applyfunc(lambda e: sp.simplify(sp.trigsimp(e)))
    return (sp.expand(rate[0]), sp.expand(rate[2])), df


def sensor_coupling(kind: str = "gyro") -> sp.Matrix:
    """∂(sensor error)/∂(scale factors, misalignments): the Jacobian of eq. (1) or (2).

    Rows: body axes X, Y, Z; columns: δk_i (3) then the misalignments (6), as
    :data:`derivations.theory.symbols`; entries in the body rate ω (gyro) or the
    specific force a (accel). The aided filter does not carry these as states
    (see the module docstring); the chapter uses this to state what it leaves out.
    """
    lines = error_lines(kind)
    errs = (list(S.gyro_scale.values()) + list(S.gyro_mis.values()) if kind == "gyro"
            else list(S.accel_scale.values()) + list(S.accel_mis.values()))
    return sp.Matrix([[sp.diff(lines[i], e) for e in errs] for i in S.AXES])


@lru_cache(maxsize=None)
def rates():
    """The right-hand side d/dt x of every state, as a SymPy column (order :data:`STATES`).

    δω_b = b_ω + m_ω + n_ω and δf_b = b_a + m_a + n_a (turn-on bias, in-run
    Gauss–Markov bias, white noise: the bias-and-noise part of eqs. (1)-(2)).
    """
    att, dw = attitude_rate()
    (vn, ve), df = velocity_rate()
    sub = {}
    for k, i in enumerate(S.AXES):
        sub[dw[k]] = S.gyro_bias_state[i] + S.gyro_gm_state[i] + S.gyro_noise[i]
        sub[df[k]] = S.accel_bias_state[i] + S.accel_gm_state[i] + S.accel_noise[i]
    nav = [S.err_v["N"], S.err_v["E"], vn.subs(sub), ve.subs(sub),
           att[0].subs(sub), att[1].subs(sub), att[2].subs(sub)]
    sens = ([_W["walk_omega"][i] for i in S.AXES] + [_W["walk_a"][i] for i in S.AXES]
            + [-S.gyro_gm_state[i] / S.tau_gyro + _W["gm_omega"][i] for i in S.AXES]
            + [-S.accel_gm_state[i] / S.tau_accel + _W["gm_a"][i] for i in S.AXES])
    return sp.Matrix([sp.expand(e) for e in nav + sens])


@lru_cache(maxsize=None)
def matrices():
    """(F, G): the Jacobians of :func:`rates` with respect to the state and the noise
    (derived once per change of the package's sources: :mod:`derivations.common.cache`)."""
    return _matrices_disk()


@disk_cache
def _matrices_disk():
    x = rates()
    F = x.jacobian(STATES)
    G = x.jacobian(NOISES)
    # the model is linear: nothing of the state or the noise is left in F or G
    assert not (F.free_symbols | G.free_symbols) & (set(STATES) | set(NOISES))
    return F, G


#: the arguments of the numeric F and G, in order
ARGS = (psi, phi, S.f_lvl["N"], S.f_lvl["U"], S.f_lvl["E"],
        S.w_in["N"], S.w_in["U"], S.w_in["E"], S.w_cor["N"], S.w_cor["U"], S.w_cor["E"],
        S.g, S.R, S.tau_gyro, S.tau_accel)


@lru_cache(maxsize=None)
def numeric_model():
    """``(F(*args), G(*args))``: lambdified, vectorised over arrays of the :data:`ARGS`.

    Each returns an array (n_steps, rows, cols) for arrays of length n_steps (a
    scalar broadcasts).
    """
    F, G = matrices()
    return compile_matrix(F), compile_matrix(G)


def compile_matrix(M: sp.Matrix):
    """``f(*ARGS) -> (..., rows, cols)``: the matrix ``M`` of :data:`ARGS` evaluated
    entry by entry (lambdified, NumPy; the arguments broadcast, zero entries left
    zero)."""
    import numpy as np
    entries = [(r, c, sp.lambdify(ARGS, M[r, c], "numpy"))
               for r in range(M.rows) for c in range(M.cols) if M[r, c] != 0]

    def f(*args):
        n = np.broadcast(*[np.asarray(a, dtype=float) for a in args]).shape
        out = np.zeros(n + (M.rows, M.cols))
        for r, c, fn in entries:
            out[..., r, c] = fn(*args)
        return out
    return f


@disk_cache
def book_channel_check() -> bool:
    """With ω_in = ω_c = 0, level flight f_n = (0, g, 0), heading 0, no bank: the
    north channel is the book's ψ-form (3)-(4), δr̈_N = −(g/R)·δr_N − g·ψ₁ + δa_N,
    ψ̇₁ = δω₁, with ψ₁ = −ψ_E and δω₁ = b_ωZ (the gyro about E1 is body Z); the
    east channel the same with ψ₂ = ψ_N and δω₂ = −b_ωX. Compared with
    :func:`derivations.theory.channel.kinematic_model` through its ψ-form
    (:func:`derivations.specification.envelope.psi_form_check` substitutes it).
    Cached on disk."""
    x = rates()
    zero = {**{S.w_in[i]: 0 for i in _LEVEL}, **{S.w_cor[i]: 0 for i in _LEVEL},
            S.f_lvl["N"]: 0, S.f_lvl["U"]: S.g, S.f_lvl["E"]: 0, psi: 0, phi: 0}
    x = x.subs(zero)
    i = {s: k for k, s in enumerate(STATES)}
    bias = {S.gyro_gm_state[a]: 0 for a in S.AXES} | {S.gyro_noise[a]: 0 for a in S.AXES} \
        | {S.accel_gm_state[a]: 0 for a in S.AXES} | {S.accel_noise[a]: 0 for a in S.AXES}
    x = x.subs(bias)
    nu2 = S.g / S.R
    north_acc = x[i[S.err_v["N"]]]
    east_acc = x[i[S.err_v["E"]]]
    ok = [sp.simplify(north_acc - (-nu2 * S.err_r["N"] - S.g * (-S.err_psi["E"])
                                   + S.accel_bias_state["X"])) == 0,
          sp.simplify(east_acc - (-nu2 * S.err_r["E"] - S.g * S.err_psi["N"]
                                  + S.accel_bias_state["Z"])) == 0,
          sp.simplify(-x[i[S.err_psi["E"]]] - S.gyro_bias_state["Z"]) == 0,
          sp.simplify(x[i[S.err_psi["N"]]] - (-S.gyro_bias_state["X"])) == 0,
          x[i[S.err_r["N"]]] == S.err_v["N"], x[i[S.err_r["E"]]] == S.err_v["E"]]
    return all(ok)


@disk_cache
def display_rates():
    """The derived rates of the velocity and attitude errors in the level frame, for display.

    The body-axis sensor errors are written through their level-frame
    projections, δω_b = Cᵀ·(δω_N, δω_U, δω_E) and δa_b = Cᵀ·(δa_N, δa_U, δa_E),
    and the trigonometry of C cancels (simplified by SymPy): the rates then read
    componentwise as −ψ×f + δa − ω_c×δv − (g/R)·δr and −ω_in×ψ − δω.
    Returns ``[(lhs LaTeX, rhs), ...]`` for δv̇_N, δv̇_E, ψ̇_N, ψ̇_U, ψ̇_E.
    Cached on disk (the simplification takes seconds).
    """
    att, dw = attitude_rate()
    (vn, ve), df = velocity_rate()
    C = _c_nb(psi, phi)
    w_n = sp.Matrix([sp.Symbol(f"delta_omega_{i}", real=True) for i in _LEVEL])
    a_n = sp.Matrix([sp.Symbol(f"delta_a_{i}", real=True) for i in _LEVEL])
    sub = {**dict(zip(dw, C.T * w_n)), **dict(zip(df, C.T * a_n))}

    def tidy(e):
        return sp.expand(sp.trigsimp(sp.expand(e.subs(sub, simultaneous=True))))
    names = [r"\dot{\delta v}_{N}", r"\dot{\delta v}_{E}", r"\dot\psi_{N}", r"\dot\psi_{U}",
             r"\dot\psi_{E}"]
    out = [tidy(vn), tidy(ve)] + [tidy(att[k]) for k in range(3)]
    # the projection must have removed the attitude angles entirely
    assert not any(e.has(psi) or e.has(phi) for e in out)
    return list(zip(names, out))


def heading_forcing():
    """The horizontal forcing of a heading error, ∂(δv̇_N, δv̇_E)/∂ψ_U of the derived
    velocity equation (:func:`velocity_rate`): (−f_E, f_N) per radian — the
    coupling −ψ×f through the flight's accelerations (zero in unaccelerated
    flight: a heading error alone acts only when the velocity changes)."""
    (vn, ve), _ = velocity_rate()
    return sp.diff(vn, S.err_psi["U"]), sp.diff(ve, S.err_psi["U"])


def nav_block():
    """The 7×7 navigation part of F (position, velocity, attitude) with no sensor states:
    the model of a loss with perfect sensors, for the initial-error responses."""
    F, _ = matrices()
    k = len(NAV_STATES)
    return F[:k, :k]
