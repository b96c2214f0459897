/* The unit's joint model over the envelope, for the in-browser calculator:
 * every error of one unit at once, on every flight of the envelope, in one
 * reading's window, as derivations/specification/verdict.py's joint() computes
 * it from derivations/specification/budget.py (read their docstrings first):
 *
 *  1. the flights, their samples and the six sensor rows' per-unit responses
 *     from envelope_search.js (the same flights and grid as envelope.flights);
 *  2. the errors left at the loss (initial_errors.rows, the Earth-rate model):
 *     the heading and the two velocity axes stepped along the flight with
 *     Φ = e^{F·dt}, F the navigation block printed by SymPy from the derivation
 *     (generated/linear_model.js: nav_block), at each step's midpoint, with the
 *     Earth rate and the transport rate;
 *  3. the reading's window (the outage, or up to the Schuler peak after the
 *     manoeuvres), the drift held at t_out in the paper's reading;
 *  4. the worst joint signs of every axis at once, exactly: the support
 *     function max over u of Σₐ |cₐ·u| by the arcs of the sign pattern
 *     (budget.support, the same walk);
 *  5. k·σ(t) of the random figures (random_rows.js), on the grid of step
 *     budget.RHO_STEP (rho_step) and interpolated, held at t_out;
 *  6. the peak of D + kσ over every flight and time; its flight and time (the
 *     first column within verdict.JOINT_TIE of the peak: mirror flights tie but
 *     for rounding), the earliest time δr is reached, each row's share at the
 *     peak and the governing flight's series.
 *
 * The matrix exponential is Higham's scaling and squaring with the degree-13
 * Padé approximant (SIAM J. Matrix Anal. Appl. 26 (2005) 1179), the method of
 * scipy.linalg.expm for matrices of this norm; both are exact to rounding.
 *
 * Only the Python files are the specification: tests/test_joint_js.py runs this
 * file under Node and holds every figure of joint() within 1e-6 (relative) of
 * verdict.joint() on random figures, at the file's envelope and at random ones.
 *
 * A classic script: JointModelModule(root) sets root.JointModel (module.exports
 * under Node). It needs GeneratedLinearModel, EnvelopeSearch, Decimal,
 * GeneratedRandomVariance and RandomRows first.
 *
 * Parameters: the envelope search's (envelope_search.js), and latitude [rad],
 * earth_rate [rad/s], reading (the probability reading), tau_gyro, tau_accel [s],
 * random_rows ([{key, sensor, process}], random_rows.js's rows), rho_step [s].
 */
function JointModelModule(root) {
  "use strict";
  const req = (name) => (typeof require === "function" ? require(name) : null);
  const LM = root.GeneratedLinearModel || req("./generated/linear_model.js");
  const ES = root.EnvelopeSearch || req("./envelope_search.js");
  const RR = root.RandomRows || req("./random_rows.js");

  const ROW_KEYS = ES.ROW_KEYS;
  const INITIAL_KEYS = ["initial.heading", "initial.velocity"];
  const KEYS = ROW_KEYS.concat(INITIAL_KEYS);
  const RANDOM_KEYS = ["gyro.arw", "gyro.bias_instability", "accel.vrw", "accel.bias_instability"];
  const AXES = Object.assign({}, ES.AXES, {"initial.heading": 1, "initial.velocity": 2});
  const SET = (root.GeneratedSettings || req("./generated/settings.js"));   // printed from Python
  const DT = ES.DT, JOINT_TIE = SET.verdict.JOINT_TIE, ARC_TIE = SET.budget.ARC_TIE;

  /* ------------------------------------------------ the matrix exponential */

  const PADE13 = [64764752532480000, 32382376266240000, 7771770303897600, 1187353796428800,
    129060195264000, 10559470521600, 670442572800, 33522128640, 1323241920, 40840800,
    960960, 16380, 182, 1];
  const THETA13 = 5.371920351148152;

  function matmul(A, B, n) {
    const C = new Float64Array(n * n);
    for (let i = 0; i < n; i++) {
      for (let k = 0; k < n; k++) {
        const a = A[i * n + k];
        if (a === 0) continue;
        for (let j = 0; j < n; j++) C[i * n + j] += a * B[k * n + j];
      }
    }
    return C;
  }

  /* X solving A·X = B, A (m×m), B (m×n; n = m when not given): Gaussian
     elimination with partial pivoting */
  function solve(A, B, m, n) {
    if (n == null) n = m;
    A = Float64Array.from(A); B = Float64Array.from(B);
    for (let c = 0; c < m; c++) {
      let piv = c, best = Math.abs(A[c * m + c]);
      for (let r = c + 1; r < m; r++) { const v = Math.abs(A[r * m + c]); if (v > best) { best = v; piv = r; } }
      if (piv !== c) {
        for (let j = 0; j < m; j++) { const t = A[c * m + j]; A[c * m + j] = A[piv * m + j]; A[piv * m + j] = t; }
        for (let j = 0; j < n; j++) { const t = B[c * n + j]; B[c * n + j] = B[piv * n + j]; B[piv * n + j] = t; }
      }
      const d = A[c * m + c];
      for (let r = c + 1; r < m; r++) {
        const f = A[r * m + c] / d;
        if (f === 0) continue;
        for (let j = c; j < m; j++) A[r * m + j] -= f * A[c * m + j];
        for (let j = 0; j < n; j++) B[r * n + j] -= f * B[c * n + j];
      }
    }
    for (let c = m - 1; c >= 0; c--) {
      const d = A[c * m + c];
      for (let j = 0; j < n; j++) {
        let v = B[c * n + j];
        for (let k = c + 1; k < m; k++) v -= A[c * m + k] * B[k * n + j];
        B[c * n + j] = v / d;
      }
    }
    return B;
  }

  /* e^A of an n×n matrix (flat, row-major) */
  function expm(A, n) {
    let norm = 0.0;
    for (let j = 0; j < n; j++) {
      let s = 0.0;
      for (let i = 0; i < n; i++) s += Math.abs(A[i * n + j]);
      norm = Math.max(norm, s);
    }
    const sq = norm > THETA13 ? Math.ceil(Math.log2(norm / THETA13)) : 0;
    const X = Float64Array.from(A, (a) => a / 2 ** sq);
    const X2 = matmul(X, X, n), X4 = matmul(X2, X2, n), X6 = matmul(X4, X2, n);
    const b = PADE13, W1 = new Float64Array(n * n), W2 = new Float64Array(n * n);
    const Z1 = new Float64Array(n * n), Z2 = new Float64Array(n * n);
    for (let i = 0; i < n * n; i++) {
      W1[i] = b[13] * X6[i] + b[11] * X4[i] + b[9] * X2[i];
      Z1[i] = b[12] * X6[i] + b[10] * X4[i] + b[8] * X2[i];
    }
    const W6 = matmul(X6, W1, n), Z6 = matmul(X6, Z1, n);
    for (let i = 0; i < n * n; i++) {
      W2[i] = W6[i] + b[7] * X6[i] + b[5] * X4[i] + b[3] * X2[i];
      Z2[i] = Z6[i] + b[6] * X6[i] + b[4] * X4[i] + b[2] * X2[i];
    }
    for (let i = 0; i < n; i++) { W2[i * n + i] += b[1]; Z2[i * n + i] += b[0]; }
    const U = matmul(X, W2, n);
    const P = new Float64Array(n * n), Q = new Float64Array(n * n);
    for (let i = 0; i < n * n; i++) { P[i] = Z2[i] + U[i]; Q[i] = Z2[i] - U[i]; }
    let R = solve(Q, P, n);
    for (let k = 0; k < sq; k++) R = matmul(R, R, n);
    return R;
  }

  /* ------------------------------------------- the errors left at the loss */

  /* the error model's arguments at each step's midpoint of the sampled flight
     ``s`` (its first n samples): a function (k, out) writing step k's heading,
     roll, f (N, U, E), ω_in = Ω + ρ and ω_c = 2Ω + ρ (N, U, E), ρ the transport
     rate (error_state.ARGS, aided._flight_inputs with ``earth``) */
  function midpoints(s, P, dt, n) {
    const vn = new Float64Array(n), ve = new Float64Array(n);
    for (let k = 0; k < n; k++) { vn[k] = s.V[k] * Math.cos(s.hd[k]); ve[k] = s.V[k] * Math.sin(s.hd[k]); }
    const W = P.earth_rate, lat = P.latitude, R = P.radius;
    const OmN = W * Math.cos(lat), OmU = W * Math.sin(lat), tl = Math.tan(lat);
    return (k, out) => {
      const vmn = 0.5 * (vn[k] + vn[k + 1]), vme = 0.5 * (ve[k] + ve[k + 1]);
      out[0] = 0.5 * (s.hd[k + 1] + s.hd[k]); out[1] = 0.5 * (s.roll[k + 1] + s.roll[k]);
      out[2] = (vn[k + 1] - vn[k]) / dt; out[3] = P.gravity; out[4] = (ve[k + 1] - ve[k]) / dt;
      const rN = vme / R, rU = vme * tl / R, rE = -vmn / R;
      out[5] = OmN + rN; out[6] = OmU + rU; out[7] = rE;
      out[8] = 2 * OmN + rN; out[9] = 2 * OmU + rU; out[10] = rE;
    };
  }

  /* the step matrices computed so far, by a hash of the bits of their arguments
     (the step's 11 midpoint values, then g, R, latitude, Ω and dt): each entry
     [its arguments, Φ], an equal hash checked against the arguments themselves */
  const phiCache = new Map();
  let phiCount = 0;
  const KEY = new Float64Array(16), KEY_BITS = new Uint32Array(KEY.buffer);
  /* Φ = e^{F·dt} of the navigation block at one step's midpoint values */
  function navTransition(args, P, dt) {
    KEY.set(args);
    KEY[11] = P.gravity; KEY[12] = P.radius; KEY[13] = P.latitude; KEY[14] = P.earth_rate; KEY[15] = dt;
    let h = 0x811c9dc5;                 // FNV-1a over the 32-bit words
    for (let i = 0; i < KEY_BITS.length; i++) h = Math.imul(h ^ KEY_BITS[i], 0x01000193);
    const bucket = phiCache.get(h);
    if (bucket) {
      for (const [key, Phi] of bucket) {
        let same = true;
        for (let i = 0; i < 16; i++) if (!Object.is(key[i], KEY[i])) { same = false; break; }
        if (same) return Phi;
      }
    }
    const F = new Float64Array(49);
    LM.nav_block(F, ...args, P.gravity, P.radius, 1.0, 1.0);
    for (let i = 0; i < 49; i++) F[i] *= dt;
    const Phi = expm(F, 7);
    if (phiCount > 20000) { phiCache.clear(); phiCount = 0; }
    const entry = [Float64Array.from(KEY), Phi];
    if (phiCache.has(h)) phiCache.get(h).push(entry); else phiCache.set(h, [entry]);
    phiCount++;
    return Phi;
  }

  /* δr per unit initial heading error [m/rad] and per unit velocity error of each
     horizontal axis [m per m/s], Earth-rate model, on the first ``n`` samples of
     the sampled flight ``s``: {key: {m, samples, dr}} as envelope_search's responses */
  function initialRows(s, P, dt, n) {
    const x = new Float64Array(21), y = new Float64Array(21);
    x[5 * 3 + 0] = 1.0; x[2 * 3 + 1] = 1.0; x[3 * 3 + 2] = 1.0;        // ψ_U, δv_N, δv_E
    const heading = new Float64Array(n * 2), velocity = new Float64Array(n * 4);
    const store = (k) => {
      heading[2 * k] = x[0]; heading[2 * k + 1] = x[3];
      velocity[4 * k] = x[1]; velocity[4 * k + 1] = x[4];
      velocity[4 * k + 2] = x[2]; velocity[4 * k + 3] = x[5];
    };
    store(0);
    const args = new Float64Array(11), last = new Float64Array(11).fill(NaN);
    let Phi = null;
    const mid = midpoints(s, P, dt, n);
    for (let k = 0; k + 1 < n; k++) {
      mid(k, args);
      let same = true;
      for (let i = 0; i < 11; i++) if (args[i] !== last[i]) { same = false; break; }
      if (!same) { Phi = navTransition(args, P, dt); last.set(args); }
      for (let i = 0; i < 7; i++) {
        for (let c = 0; c < 3; c++) {
          let v = 0.0;
          for (let j = 0; j < 7; j++) v += Phi[i * 7 + j] * x[j * 3 + c];
          y[i * 3 + c] = v;
        }
      }
      x.set(y);
      store(k + 1);
    }
    return {"initial.heading": {m: 1, samples: n, dr: heading},
      "initial.velocity": {m: 2, samples: n, dr: velocity}};
  }

  /* ------------------------------------------------------------ the terms */

  /* the per-unit responses of every axis of every row (KEYS order) on flight f in
     reading h's window: {f, n (columns), dt, rows: {key: {m, dr}}}; the drift held at
     t_out in the paper's reading (budget._held). ``initial``: initialRows of the same
     flight and step over at least the window, when the caller has them */
  function terms(f, P, h, dt, initial) {
    dt = dt || DT;
    const s = ES.sample(f, P, dt);
    const n = h === "outage" ? s.nOut : s.nWorst;
    // the sample the drift is held at: the first with t ≥ t_out (searchsorted, left)
    let kh = 0;
    while (kh < s.n - 1 && kh * dt < P.outage - 1e-9) kh++;
    const resp = ES.responses(s, P, dt, ROW_KEYS, h === "worst" ? kh : null);
    Object.assign(resp, initial || initialRows(s, P, dt, n));
    if (h === "worst") {
      const d = resp["gyro.drift"], m = d.m, held = new Float64Array(n * m * 2);
      for (let k = 0; k < n; k++) {
        const src = Math.min(k, kh) * m * 2;
        for (let a = 0; a < 2 * m; a++) held[k * m * 2 + a] = d.dr[src + a];
      }
      resp["gyro.drift"] = {m: m, samples: n, dr: held};
    }
    return {flight: f, n: n, dt: dt, rows: resp};
  }

  /* the vectors cₐ = figureᵢ·Eₐ of the axes with a figure, at column k:
     writes cx, cy, and the row of each axis; returns their count */
  function vectors(tm, scale, k, cx, cy, row) {
    let q = 0;
    KEYS.forEach((key, i) => {
      const v = scale[i];
      if (!(v > 0)) return;
      const r = tm.rows[key], m = r.m, o = k * m * 2;
      for (let a = 0; a < m; a++) { cx[q] = v * r.dr[o + 2 * a]; cy[q] = v * r.dr[o + 2 * a + 1]; row[q] = i; q++; }
    });
    return q;
  }

  /* budget._first_arc at one time: the axes in the order the directions cross their
     normals (work.order) and the signs on the first arc (work.s0, a zero sign +1):
     the normals' angles folded into [0, π), an insertion sort (n ≤ 27), the arc
     from the last normal (a half turn back) to the first */
  function firstArc(cx, cy, n, work) {
    const br = work.br, ord = work.order, s0 = work.s0;
    for (let a = 0; a < n; a++) {
      let b = (Math.atan2(cy[a], cx[a]) + 0.5 * Math.PI) % Math.PI;
      if (b < 0) b += Math.PI;
      br[a] = b; ord[a] = a;
    }
    for (let i = 1; i < n; i++) {
      const a = ord[i], b = br[a];
      let j = i - 1;
      while (j >= 0 && br[ord[j]] > b) { ord[j + 1] = ord[j]; j--; }
      ord[j + 1] = a;
    }
    const mid = 0.5 * (br[ord[n - 1]] - Math.PI + br[ord[0]]);
    const ux = Math.cos(mid), uy = Math.sin(mid);
    for (let a = 0; a < n; a++) s0[a] = cx[a] * ux + cy[a] * uy < 0 ? -1.0 : 1.0;
  }

  /* budget.support at one time: max over unit u of Σₐ |cₐ·u| and its u, by the
     arcs of the sign pattern: the normals' angles folded into [0, π) in crossing
     order, the first arc's signs, then one flip per crossing */
  function support(cx, cy, n, work) {
    if (n === 0) return [0.0, 1.0, 0.0];
    firstArc(cx, cy, n, work);
    const ord = work.order, s0 = work.s0;
    let vx = 0.0, vy = 0.0;
    for (let a = 0; a < n; a++) { vx += s0[a] * cx[a]; vy += s0[a] * cy[a]; }
    // the arcs' sums, the longest's length, then the first arc within ARC_TIE of it
    // (budget._best_arc: the direction must not hang on the last bit)
    const ax = work.ax || (work.ax = new Float64Array(n)), ay = work.ay || (work.ay = new Float64Array(n));
    ax[0] = vx; ay[0] = vy;
    let best = Math.hypot(vx, vy);
    for (let k = 0; k + 1 < n; k++) {
      const a = ord[k];
      vx -= 2.0 * s0[a] * cx[a]; vy -= 2.0 * s0[a] * cy[a];
      ax[k + 1] = vx; ay[k + 1] = vy;
      const len = Math.hypot(vx, vy);
      if (len > best) best = len;
    }
    if (!(best > 0)) return [0.0, 1.0, 0.0];
    for (let k = 0; k < n; k++) {
      const len = Math.hypot(ax[k], ay[k]);
      if (len >= (1 - ARC_TIE) * best) return [best, ax[k] / len, ay[k] / len];
    }
    return [best, ax[0] / best, ay[0] / best];
  }

  /* ------------------------------------------------------ the random part */

  /* k·σ(t) of the random figures at the grid times k·dt, k < n, held at t_out
     (verdict._random_radius): a function of the column */
  function randomRadius(P, figures) {
    const rows = P.random_rows.filter((r) => figures[r.key] > 0);
    if (!rows.length) return () => 0.0;
    const coarse = RR.outageGrid(P.outage, P.rho_step);
    const k = RR.kFactor(P.reading);
    const var_ = new Float64Array(coarse.length);
    const RP = {radius: P.radius, gravity: P.gravity, tau_gyro: P.tau_gyro, tau_accel: P.tau_accel};
    for (const r of rows) {
      const v = RR.unitVariance(r, coarse, RP);
      v.forEach((x, i) => { const sg = figures[r.key] * Math.sqrt(Math.max(x, 0.0)); var_[i] += sg * sg; });
    }
    const radius = Array.from(var_, (x) => k * Math.sqrt(x));
    return (t) => interp(Math.min(t, P.outage), coarse, radius);
  }

  /* σ(t) of each random figure at ``times`` (held at t_out), exactly: {key: [σ]} */
  function randomSigmas(P, figures, times) {
    const RP = {radius: P.radius, gravity: P.gravity, tau_gyro: P.tau_gyro, tau_accel: P.tau_accel};
    const held = times.map((t) => Math.min(t, P.outage)), out = {};
    for (const r of P.random_rows) {
      const v = figures[r.key] > 0 ? RR.unitVariance(r, held, RP) : null;
      out[r.key] = v ? v.map((x) => figures[r.key] * Math.sqrt(Math.max(x, 0.0))) : held.map(() => 0.0);
    }
    return out;
  }

  /* numpy.interp on increasing xp */
  function interp(x, xp, fp) {
    const n = xp.length;
    if (x <= xp[0]) return fp[0];
    if (x >= xp[n - 1]) return fp[n - 1];
    let lo = 0, hi = n - 1;
    while (hi - lo > 1) { const mid = (lo + hi) >> 1; if (xp[mid] <= x) lo = mid; else hi = mid; }
    return fp[lo] + (x - xp[lo]) * (fp[hi] - fp[lo]) / (xp[hi] - xp[lo]);
  }

  /* ------------------------------------------------------------ the joint */

  /* verdict.joint: the unit's joint worst case of ``figures`` ({key: SI}; the six
     rows, the errors at the loss, the random rows; absent or 0: none) over every
     flight of the envelope in reading ``h``: {peak, deterministic, random, flight,
     time, shares {key: share}, first_reach, first_flight, series, flights} */
  function joint(P, figures, h, progress) {
    const scale = KEYS.map((k) => Number(figures[k]) || 0.0);
    const radius = randomRadius(P, figures);
    const fl = ES.flights(P);
    const nAx = KEYS.reduce((s, k) => s + AXES[k], 0);
    const cx = new Float64Array(nAx), cy = new Float64Array(nAx), row = new Int32Array(nAx);
    const work = {br: new Float64Array(nAx), order: new Int32Array(nAx), s0: new Float64Array(nAx)};
    // the governing column: the first (in flight order) within JOINT_TIE of the
    // largest (verdict.JOINT_TIE: mirror flights tie but for rounding)
    let top = -1.0, first = null;
    const near = [];
    fl.forEach((f, fi) => {
      const tm = terms(f, P, h, DT);
      let fTop = -1.0;
      for (let k = 0; k < tm.n; k++) {
        const q = vectors(tm, scale, k, cx, cy, row);
        const [g] = support(cx, cy, q, work);
        const t = k * DT, total = g + radius(t);
        if (total > fTop) fTop = total;
        if (total >= P.delta_r && (first === null || t < first.t)) first = {t: t, fi: fi};
      }
      top = Math.max(top, fTop);
      near.push({top: fTop, fi: fi});
      if (progress) progress(fi + 1, fl.length);
    });
    const peak = top, tie = top * (1.0 - JOINT_TIE);
    // the governing flight: the first with a column within the tie; its series
    const best = {fi: near.find((x) => x.top >= tie).fi, k: -1};
    const tm = terms(fl[best.fi], P, h, DT);
    const keys = KEYS.concat(RANDOM_KEYS);
    const series = {t: [], D: [], n: [], contrib: {}};
    keys.forEach((k) => { series.contrib[k] = []; });
    const times = [];
    for (let k = 0; k < tm.n; k++) times.push(k * DT);
    const sig = randomSigmas(P, figures, times);
    for (let k = 0; k < tm.n; k++) {
      const q = vectors(tm, scale, k, cx, cy, row);
      const [g, ux, uy] = support(cx, cy, q, work);
      const t = k * DT, nr = radius(t);
      series.t.push(t); series.D.push(g); series.n.push(nr);
      if (best.k < 0 && g + nr >= tie) best.k = k;
      const c = new Float64Array(KEYS.length);
      for (let a = 0; a < q; a++) c[row[a]] += Math.abs(cx[a] * ux + cy[a] * uy);
      KEYS.forEach((key, i) => series.contrib[key].push(c[i]));
      let v = 0.0;
      for (const key of RANDOM_KEYS) v += sig[key][k] * sig[key][k];
      for (const key of RANDOM_KEYS) series.contrib[key].push(v > 0 ? nr * sig[key][k] * sig[key][k] / v : 0.0);
    }
    const shares = {};
    keys.forEach((key) => { shares[key] = peak > 0 ? series.contrib[key][best.k] / peak : 0.0; });
    return {peak: peak, deterministic: series.D[best.k], random: series.n[best.k],
      flight: peak > 0 ? ES.describeFlight(fl[best.fi]) : null, time: best.k * DT, shares: shares,
      first_reach: first ? first.t : null, first_flight: first ? ES.describeFlight(fl[first.fi]) : null,
      series: series, flights: fl.length};
  }

  const api = {joint: joint, terms: terms, support: support, firstArc: firstArc, expm: expm, initialRows: initialRows,
    randomRadius: randomRadius, randomSigmas: randomSigmas, KEYS: KEYS, RANDOM_KEYS: RANDOM_KEYS, INITIAL_KEYS: INITIAL_KEYS,
    matmul: matmul, solve: solve, midpoints: midpoints, interp: interp};
  root.JointModel = api;
  if (typeof module !== "undefined" && module.exports) module.exports = api;
}
JointModelModule(typeof globalThis !== "undefined" ? globalThis : this);
