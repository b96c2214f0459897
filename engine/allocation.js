/* The unit's joint allocation over the envelope, for the in-browser calculator:
 * the limits that hold together, every error of one unit at once, as
 * derivations/specification/budget.py's allocate() finds them (read its module
 * docstring first), and the single-error bounds of the errors left at the loss
 * that the allocation scales (initial_errors.envelope_bounds):
 *
 *  1. initialBounds: each error at the loss alone (the heading, the velocity),
 *     its largest peak per unit over every flight of the envelope in the
 *     Earth-rate model (joint_model.js: initialRows), the worst signs, the
 *     simplest flight among the ties refined over its turn angles and start
 *     (envelope_search.js: refineFlight) and flown again at FINE_DT;
 *  2. allocate: the constraint Σᵢ xᵢ·wᵢ(f, t, u) + z·r(t) ≤ 1 for every flight,
 *     time and direction, by cutting planes: the linear programme on the cuts
 *     found so far, then the exact oracle (the support function of the axes'
 *     vectors, budget.support's arc walk, with the crossing order of every column
 *     sorted once as budget.SortedSupport does) for the most violated columns of
 *     every flight (CUTS_PER_FLIGHT), until none is violated (computed only at the
 *     columns whose triangle-inequality bound can reach the largest loads: screened,
 *     firstCut; the same columns and numbers as the full oracle); the governing joint
 *     flight and the next largest (REFINE_FLIGHTS in all) refined and flown at
 *     FINE_DT, their cuts added, solved again; the
 *     allocation then pulled back towards the conservative one to cover the
 *     largest peak found.
 *
 * The linear programme: for the equal method (xᵢ = z for every row) it is one
 * variable, max z with z·(Σᵢ wᵢ + r) ≤ 1 on every cut, whose optimum is the
 * smallest 1/(Σᵢ wᵢ + r) over the cuts (what HiGHS returns there); for the
 * weighted method it is a real linear programme, handed to ``lp`` (HiGHS,
 * highs.js: the same solver as scipy's linprog, compiled to WebAssembly).
 *
 * Only the Python files are the specification: tests/test_allocation_js.py runs
 * this file under Node and holds the fractions, the peak and the governing flight
 * within 1e-6 of budget.allocate at the file's envelope and at random ones.
 *
 * A classic script: AllocationModule(root) sets root.Allocation (module.exports
 * under Node). It needs GeneratedLinearModel, EnvelopeSearch and JointModel first.
 */
function AllocationModule(root) {
  "use strict";
  const req = (name) => (typeof require === "function" ? require(name) : null);
  const ES = root.EnvelopeSearch || req("./envelope_search.js");
  const JM = root.JointModel || req("./joint_model.js");

  const KEYS = JM.KEYS, INITIAL_KEYS = JM.INITIAL_KEYS, HORIZONS = ES.HORIZONS;
  const AXES = Object.assign({}, ES.AXES, {"initial.heading": 1, "initial.velocity": 2});
  const DT = ES.DT, FINE_DT = ES.FINE_DT;
  /* budget.py's tolerances, cut counts and round limits (generated/settings.js,
     printed from Python) */
  const SET = (root.GeneratedSettings || req("./generated/settings.js")).budget;
  const TOL = SET.TOL, REFINE_TOL = SET.REFINE_TOL, CUTS_PER_FLIGHT = SET.CUTS_PER_FLIGHT,
    MAX_ROUNDS = SET.MAX_ROUNDS;
  const REFINE_FLIGHTS = SET.REFINE_FLIGHTS, CUT_TIE = SET.CUT_TIE;
  const JOINT_COMPARE_DIGITS = SET.JOINT_COMPARE_DIGITS;
  const ARC_TIE = SET.ARC_TIE;
  const AX = new Float64Array(64), AY = new Float64Array(64);
  const METHODS = ["equal", "weighted"];

  /* ------------------------------- the errors at the loss, each alone */

  const flightKey = (f, dt) => `${dt} ${ES.flightKey(f)}`;

  /* initial_errors._row_peaks: both rows' peaks per unit in both readings on
     flight f: {key: {h: {peak, signs, time}}, rows (their responses, both readings'
     samples: what the allocation's terms read again)} */
  function initialPeaks(f, P, dt, cache) {
    const ck = cache ? flightKey(f, dt) : null;
    if (ck && cache.has(ck)) return cache.get(ck);
    const s = ES.sample(f, P, dt);
    const rows = JM.initialRows(s, P, dt, s.n);
    const out = {rows: rows};
    for (const key of INITIAL_KEYS) {
      const b = ES.peaks(rows[key], {outage: s.nOut, worst: s.nWorst});
      out[key] = {};
      for (const h of HORIZONS) {
        out[key][h] = {peak: Math.sqrt(b[h][0]), signs: ES.signs(rows[key].m, b[h][1]), time: b[h][2] * dt};
      }
    }
    if (ck) cache.set(ck, out);
    return out;
  }

  /* initial_errors.envelope_bounds: {key: {h: {bound, linear_bound, peak_per_unit,
     governing, signs, peak_time, flights}}} (SI; δr and the margin of P). ``cache``
     (a Map, optional) keeps every flight's responses for allocate's A.cache */
  function initialBounds(P, progress, cache) {
    const tell = progress || (() => {});
    const fl = ES.flights(P);
    cache = cache || new Map();
    const peaks = fl.map((f, i) => {
      if (i % 16 === 0) tell(i, fl.length, "initial");
      return initialPeaks(f, P, DT, cache);
    });
    const out = {};
    for (const key of INITIAL_KEYS) {
      out[key] = {};
      for (const h of HORIZONS) {
        const cs = peaks.map((pk) => pk[key][h].peak);
        const top = Math.max(...cs);
        const i = ES.simplest(fl, cs, top);
        let best = cs[i], f = fl[i];
        if (f.manoeuvres.length) {
          const startTop = (g) => h === "outage" ? Math.max(0.0, P.outage - ES.duration(g, P))
            : Math.max(0.0, P.outage - 1.0);
          [best, f] = ES.refineFlight(f, P, (v) => initialPeaks(v, P, DT, cache)[key][h].peak, best, startTop);
        }
        const fine = initialPeaks(f, P, FINE_DT, null)[key][h];
        const peak = best > 0 ? Math.max(fine.peak, top * fine.peak / best) : fine.peak;
        out[key][h] = {bound: (1 - P.margin) * P.delta_r / peak, linear_bound: P.delta_r / peak,
          peak_per_unit: peak, governing: ES.describeFlight(f), signs: fine.signs, peak_time: fine.time,
          flights: fl.length};
      }
    }
    return out;
  }

  /* ------------------------------------------------- the terms of a flight */

  const N_AXES = KEYS.reduce((s, k) => s + AXES[k], 0);
  const ROWS = new Int32Array(N_AXES);
  {
    let q = 0;
    KEYS.forEach((k, i) => { for (let a = 0; a < AXES[k]; a++) ROWS[q++] = i; });
  }

  /* budget.terms: the normalised vectors Êₐ = Eₐ/Pᵢ of every axis (KEYS order) at
     every column of flight f's window, C[(k·N_AXES + a)·2 + c], and r(t) = ρ(t)/(1 − m) */
  function terms(f, P, h, dt, A) {
    const known = A.cache ? A.cache.get(flightKey(f, dt)) : undefined;
    const tm = JM.terms(f, P, h, dt, known ? known.rows : undefined);
    const n = tm.n, C = new Float64Array(n * N_AXES * 2), r = new Float64Array(n);
    let q = 0;
    KEYS.forEach((key, i) => {
      const resp = tm.rows[key], m = resp.m, P_i = A.peaks[i];
      for (let a = 0; a < m; a++) {
        for (let k = 0; k < n; k++) {
          const o = (k * N_AXES + q + a) * 2, src = (k * m + a) * 2;
          // Eₐ/Pᵢ as numpy divides (the reciprocal would round differently)
          C[o] = P_i > 0 ? resp.dr[src] / P_i : 0.0;
          C[o + 1] = P_i > 0 ? resp.dr[src + 1] / P_i : 0.0;
        }
      }
      q += m;
    });
    const times = A.rho.times, values = A.rho.values;
    for (let k = 0; k < n; k++) r[k] = JM.interp(Math.min(k * dt, P.outage), times, values) / (1 - A.margin);
    return {flight: f, n: n, dt: dt, C: C, r: r, sorted: null};
  }

  /* ------------------------------------------------------ the exact oracle */

  /* budget.SortedSupport of a flight's columns: the crossing order of the normals
     and the first arc's signs, once (a positive scale of an axis moves neither) */
  function sortColumns(tm) {
    const n = tm.n, C = tm.C, order = new Uint8Array(n * N_AXES), s0 = new Int8Array(n * N_AXES);
    const cx = new Float64Array(N_AXES), cy = new Float64Array(N_AXES);
    const work = {br: new Float64Array(N_AXES), order: new Int32Array(N_AXES), s0: new Float64Array(N_AXES)};
    for (let k = 0; k < n; k++) {
      const o = k * N_AXES;
      for (let a = 0; a < N_AXES; a++) { cx[a] = C[(o + a) * 2]; cy[a] = C[(o + a) * 2 + 1]; }
      JM.firstArc(cx, cy, N_AXES, work);
      for (let a = 0; a < N_AXES; a++) { order[o + a] = work.order[a]; s0[o + a] = work.s0[a]; }
    }
    tm.sorted = {order: order, s0: s0};
  }

  /* the support of column k of tm, its axes scaled by ``scale`` (every one positive):
     its value, and its direction written to u[2k], u[2k + 1] (budget.SortedSupport.value
     of one column) */
  function column(tm, k, scale, u) {
    const C = tm.C, order = tm.sorted.order, s0 = tm.sorted.s0, o = k * N_AXES;
    let vx = 0.0, vy = 0.0;
    for (let a = 0; a < N_AXES; a++) {
      const s = s0[o + a] * scale[a];
      vx += s * C[(o + a) * 2]; vy += s * C[(o + a) * 2 + 1];
    }
    // the arcs' sums; the longest by its squared length (Math.hypot is slow), then
    // the direction of the first arc within ARC_TIE of it (budget._best_arc)
    AX[0] = vx; AY[0] = vy;
    let sq = vx * vx + vy * vy;
    for (let j = 0; j + 1 < N_AXES; j++) {
      const a = order[o + j], s = 2.0 * s0[o + a] * scale[a];
      vx -= s * C[(o + a) * 2]; vy -= s * C[(o + a) * 2 + 1];
      AX[j + 1] = vx; AY[j + 1] = vy;
      const len = vx * vx + vy * vy;
      if (len > sq) sq = len;
    }
    let best = 0.0;
    u[2 * k] = 1.0; u[2 * k + 1] = 0.0;
    if (sq > 0) {
      const tie = (1 - ARC_TIE) * (1 - ARC_TIE) * sq;
      let first = -1;
      for (let j = 0; j < N_AXES; j++) {
        const len = AX[j] * AX[j] + AY[j] * AY[j];
        if (len === sq) best = Math.hypot(AX[j], AY[j]);
        if (first < 0 && len >= tie) first = j;
      }
      const len = Math.hypot(AX[first], AY[first]);
      u[2 * k] = AX[first] / len; u[2 * k + 1] = AY[first] / len;
    }
    return best;
  }

  /* |x| of every axis (its row's fraction), and whether every one is positive */
  function axisScale(x) {
    const scale = new Float64Array(N_AXES);
    let positive = true;
    for (let a = 0; a < N_AXES; a++) { scale[a] = Math.abs(x[ROWS[a]]); if (!(scale[a] > 0)) positive = false; }
    return [scale, positive];
  }

  /* Σᵢ xᵢ wᵢ(t, u*) + z·r(t) at every column of tm with the worst u*: {g, u}
     (budget.Terms.peak / Batch.load) */
  function load(tm, x, z) {
    const n = tm.n, C = tm.C, g = new Float64Array(n), u = new Float64Array(2 * n);
    const [scale, positive] = axisScale(x);
    if (positive) {
      if (!tm.sorted) sortColumns(tm);
      for (let k = 0; k < n; k++) g[k] = column(tm, k, scale, u) + z * tm.r[k];
      return {g: g, u: u};
    }
    // a row at zero (the first cuts): the support of the other axes alone
    const live = liveSupport();
    for (let k = 0; k < n; k++) g[k] = live(tm, k, scale, u) + z * tm.r[k];
    return {g: g, u: u};
  }

  /* the support of column k of tm over the axes scaled above zero alone (a row at
     zero moves the first arc: JointModel.support sorts the live axes' normals),
     its direction written to u[2k], u[2k + 1]; a function with its own work arrays */
  function liveSupport() {
    const cx = new Float64Array(N_AXES), cy = new Float64Array(N_AXES);
    const work = {br: new Float64Array(N_AXES), order: new Int32Array(N_AXES), s0: new Float64Array(N_AXES)};
    return (tm, k, scale, u) => {
      const C = tm.C;
      let q = 0;
      for (let a = 0; a < N_AXES; a++) {
        if (!(scale[a] > 0)) continue;
        cx[q] = C[(k * N_AXES + a) * 2] * scale[a]; cy[q] = C[(k * N_AXES + a) * 2 + 1] * scale[a]; q++;
      }
      const [v, ux, uy] = JM.support(cx, cy, q, work);
      u[2 * k] = ux; u[2 * k + 1] = uy;
      return v;
    };
  }

  /* the cut at column k of tm and direction (ux, uy): (wᵢ, r) (budget.Terms.w) */
  function cut(tm, k, ux, uy) {
    const w = new Float64Array(KEYS.length);
    for (let a = 0; a < N_AXES; a++) {
      const o = (k * N_AXES + a) * 2;
      w[ROWS[a]] += Math.abs(tm.C[o] * ux + tm.C[o + 1] * uy);
    }
    return {w: w, r: tm.r[k]};
  }

  /* the largest load of tm and its CUTS_PER_FLIGHT largest columns: {top, cols, u} */
  function worst(tm, x, z, many) {
    const {g, u} = load(tm, x, z);
    let top = -Infinity, at = 0;
    for (let k = 0; k < tm.n; k++) if (g[k] > top) { top = g[k]; at = k; }
    let cols = [at];
    if (many) {
      const idx = Array.from({length: tm.n}, (_, k) => k);
      idx.sort((a, b) => g[b] - g[a] || b - a);
      cols = idx.slice(0, CUTS_PER_FLIGHT);
    }
    return {top: top, cols: cols, u: u, g: g};
  }

  /* the lengths of each row's vectors at every column of tm: N[k·R + i] = Σ |Êₐ(k)|
     over the axes a of row i (R rows), once a flight */
  function rowNorms(tm) {
    const R = KEYS.length, N = new Float64Array(tm.n * R), C = tm.C;
    for (let k = 0; k < tm.n; k++) {
      for (let a = 0; a < N_AXES; a++) {
        const o = (k * N_AXES + a) * 2;
        N[k * R + ROWS[a]] += Math.sqrt(C[o] * C[o] + C[o + 1] * C[o + 1]);
      }
    }
    tm.norms = N;
  }

  /* worst(tm, x, z, count > 1), computing the support only where it can matter:
     a column's load is at most its bound Σᵢ |xᵢ|·Nᵢ(k) + z·r(k) (the triangle
     inequality, rowNorms; widened by 1e-12 for rounding), so a column whose bound
     is under the count-th largest load found cannot be among the count largest.
     The columns of the largest bounds are computed first, then every other one
     whose bound reaches the count-th largest so far. With ``above``: null when no
     column's bound exceeds it (none can be violated). The same loads, columns (in
     worst's order: the largest first, among equal loads the last column first for
     count > 1, the first for count = 1) and directions at those columns as worst;
     tested equal under Node (tests/test_allocation_js.py). {top, cols, u}. */
  function screened(tm, x, z, count, above) {
    const [scale, positive] = axisScale(x);
    if (!positive) {
      const w = worst(tm, x, z, count > 1);
      return above !== undefined && !(w.top > above) ? null : w;
    }
    if (!tm.sorted) sortColumns(tm);
    if (!tm.norms) rowNorms(tm);
    const n = tm.n, R = KEYS.length, N = tm.norms, r = tm.r;
    const ax = new Float64Array(R);
    for (let i = 0; i < R; i++) ax[i] = Math.abs(x[i]);
    const ub = new Float64Array(n);
    let ubMax = -Infinity;
    for (let k = 0; k < n; k++) {
      let s = 0.0;
      for (let i = 0; i < R; i++) s += ax[i] * N[k * R + i];
      ub[k] = (s + z * r[k]) * (1 + 1e-12);
      if (ub[k] > ubMax) ubMax = ub[k];
    }
    if (above !== undefined && !(ubMax > above)) return null;
    const u = new Float64Array(2 * n), done = new Uint8Array(n);
    const topG = [], topK = [];
    const later = count > 1;             // among equal loads: the last column first
    const ahead = (g, k, j) => g > topG[j] || (g === topG[j] && (later ? k > topK[j] : k < topK[j]));
    const take = (k) => {
      done[k] = 1;
      const g = column(tm, k, scale, u) + z * r[k];
      let j = topG.length;
      while (j > 0 && ahead(g, k, j - 1)) j--;
      if (j < count) {
        topG.splice(j, 0, g); topK.splice(j, 0, k);
        if (topG.length > count) { topG.pop(); topK.pop(); }
      }
    };
    const floor = () => (topG.length < count ? -Infinity : topG[count - 1]);
    // the columns of the count largest bounds first: the floor rises at once
    for (let c = 0; c < Math.min(count, n); c++) {
      let m = -1;
      for (let k = 0; k < n; k++) if (!done[k] && (m < 0 || ub[k] > ub[m])) m = k;
      take(m);
    }
    for (let k = 0; k < n; k++) if (!done[k] && !(ub[k] < floor())) take(k);
    const top = topG[0];
    if (above !== undefined && !(top > above)) return null;
    return {top: top, cols: topK.slice(), u: u};
  }

  /* the first cut of row i alone (x = eᵢ, z = 0): the first column, in flight order,
     whose load is within CUT_TIE of the largest over every flight, [tm, k, u], or
     null when the largest is zero. The loads are the support of row i's axes alone
     (liveSupport), computed only where the column's bound Nᵢ(k) (rowNorms) can reach:
     first the largest, over the flights in the order of their largest bounds, then
     the first column within CUT_TIE of it. The same column and direction as
     worst(tm, eᵢ, 0) over every flight and column. */
  function firstCut(T, i) {
    const R = KEYS.length, x = new Float64Array(R);
    x[i] = 1.0;
    const [scale] = axisScale(x);
    const live = liveSupport();
    const bound = T.map((tm) => {
      if (!tm.norms) rowNorms(tm);
      let b = 0.0;
      for (let k = 0; k < tm.n; k++) b = Math.max(b, tm.norms[k * R + i]);
      return b * (1 + 1e-12);
    });
    const byBound = T.map((_, t) => t).sort((a, b) => bound[b] - bound[a] || a - b);
    const scratch = T.map(() => null);
    const loadAt = (t, k) => {
      if (scratch[t] === null) scratch[t] = {g: new Float64Array(T[t].n).fill(NaN), u: new Float64Array(2 * T[t].n)};
      const s = scratch[t];
      if (Number.isNaN(s.g[k])) s.g[k] = live(T[t], k, scale, s.u);
      return s.g[k];
    };
    let largest = 0.0;
    for (const t of byBound) {
      if (bound[t] < largest) break;
      const N = T[t].norms;
      for (let k = 0; k < T[t].n; k++) {
        if (N[k * R + i] * (1 + 1e-12) < largest) continue;
        largest = Math.max(largest, loadAt(t, k));
      }
    }
    if (!(largest > 0)) return null;
    const floor = (1 - CUT_TIE) * largest;
    for (let t = 0; t < T.length; t++) {
      if (bound[t] < floor) continue;
      const N = T[t].norms;
      for (let k = 0; k < T[t].n; k++) {
        if (N[k * R + i] * (1 + 1e-12) < floor) continue;
        if (loadAt(t, k) >= floor) return [T[t], k, scratch[t].u];
      }
    }
    return null;
  }

  /* ----------------------------------------------------------- the shape */

  /* budget.weights: (aᵢ for KEYS, a_r); {weights} of the parameter file for weighted */
  function weights(method, W) {
    if (!METHODS.includes(method)) throw new RangeError(`allocation.method: ${method} is not one of ${METHODS.join(", ")}`);
    if (method === "equal") return [KEYS.map(() => 1.0), 1.0];
    return [KEYS.map((k) => Number(W[k])), Number(W.random)];
  }

  /* budget.conservative: λ·(a, a_r), λ = 1 / (Σ a + a_r·ρmax/(1 − m)) */
  function conservative(method, W, rhoMax, margin) {
    const [a, ar] = weights(method, W);
    const lam = 1.0 / (a.reduce((s, v) => s + v, 0.0) + ar * rhoMax / (1 - margin));
    return [a.map((v) => lam * v), lam * ar];
  }

  /* one linear programme on the cuts: [x (KEYS), z] (budget._solve) */
  function solve(cuts, method, costs, xLo, zLo, active, lp) {
    const n = KEYS.length;
    if (method === "equal") {
      // max z with z·(Σᵢ wᵢ + r) ≤ 1 on every cut: the smallest 1/(Σᵢ wᵢ + r)
      let z = Infinity;
      for (const c of cuts) {
        let s = c.r;
        for (let i = 0; i < n; i++) s += c.w[i];
        if (s > 0) z = Math.min(z, 1.0 / s);
      }
      if (!Number.isFinite(z)) throw new Error("joint allocation: the linear programme is unbounded");
      return [KEYS.map(() => z), z];
    }
    if (!lp) throw new Error("joint allocation: the weighted method needs the linear programme solver (HiGHS)");
    const [a, ar] = costs;
    const bounds = KEYS.map((_, i) => [xLo[i], active[i] ? Infinity : xLo[i]]).concat([[zLo, Infinity]]);
    const got = lp(a.concat([ar]), cuts.map((c) => Array.from(c.w).concat([c.r])), bounds);
    return [got.slice(0, n), got[n]];
  }

  /* ------------------------------------------------------ the allocation */

  /* budget._allocate: the joint allocation of method ``method`` in reading ``h``.
     P: the envelope search's parameters at δr = 1 (joint_model.js's, with the
     latitude and the Earth rate); A: {peaks: [each KEYS row's largest peak alone
     per unit in reading h], margin, rho: {times, values} (random_rows.rhoTable),
     weights (the parameter file's allocation.weights, weighted only)};
     lp(costs, rows, bounds) -> the solution maximising costs·v with rows·v ≤ 1
     (HiGHS; weighted only); A.cache: initialBounds' cache of the same P, when the
     caller has it (the errors at the loss are not stepped twice). Returns {method, horizon, x, z, x_conservative,
     z_conservative, peak, deterministic_peak, random_peak, governing, governing_time,
     direction, flights, cuts, rounds} */
  function allocate(P, method, h, A, lp, progress) {
    const tell = progress || (() => {});
    const fl = ES.flights(P);
    const T = fl.map((f, i) => {
      if (i % 16 === 0) tell(i, fl.length, "flights");
      return terms(f, P, h, DT, A);
    });
    const nBatch = T.length;
    tell(fl.length, fl.length, "flights");
    const rhoMax = Math.max(...A.rho.values);
    const [xLo, zLo] = conservative(method, A.weights, rhoMax, A.margin);
    const costs = weights(method, A.weights);
    const active = A.peaks.map((p) => p > 0);
    const n = KEYS.length;
    const cuts = [];
    let rounds = 0;
    const add = (tm, k, u) => cuts.push(cut(tm, k, u[2 * k], u[2 * k + 1]));

    function converge() {
      for (let it = 0; it < MAX_ROUNDS; it++) {
        rounds++;
        tell(rounds, 0, "rounds");
        const [x, z] = solve(cuts, method, costs, xLo, zLo, active, lp);
        let violated = false;
        for (const tm of T) {
          const w = screened(tm, x, z, CUTS_PER_FLIGHT, 1 + TOL);
          if (w !== null) {
            violated = true;
            for (const k of w.cols) add(tm, k, w.u);
          }
        }
        if (!violated) return [x, z];
      }
      throw new Error("joint allocation: the cutting planes did not converge");
    }

    // the first cuts: every row alone at its published bound, the random rows alone
    for (let i = 0; i < n; i++) {
      const first = firstCut(T, i);
      if (first !== null) add(first[0], first[1], first[2]);
    }
    {   // the random rows alone: their load is r(t), the first column of the largest
      const x0 = new Float64Array(n);
      const loads = T.map((tm) => worst(tm, x0, 1.0, false));
      const largest = Math.max(...loads.map((w) => w.top));
      const i0 = loads.findIndex((w) => w.top >= (1 - CUT_TIE) * largest);
      const g = loads[i0].g;
      let k0 = 0;
      while (!(g[k0] >= (1 - CUT_TIE) * largest)) k0++;
      if (largest > 0) add(T[i0], k0, loads[i0].u);
    }
    let [x, z] = converge();

    const top = (tm, x, z) => screened(tm, x, z, 1).top;
    const peakAll = (x, z) => Math.max(...T.map((tm) => top(tm, x, z)));
    const startTop = (g) => h === "outage" ? Math.max(0.0, P.outage - ES.duration(g, P)) : Math.max(0.0, P.outage - 1.0);

    /* the governing joint flight (the largest of the enumerated flights, or a refined
       one above it), then the largest others of the enumerated flights (REFINE_FLIGHTS
       in all, largest first, the first among equals): [[terms, load]], one pass of
       the oracle over every flight */
    function leaders(x, z) {
      const loads = T.map((tm) => top(tm, x, z));
      let first = 0;
      for (let i = 1; i < T.length; i++) if (loads[i] > loads[first]) first = i;
      const order = loads.slice(0, nBatch).map((_, i) => i).sort((a, b) => loads[b] - loads[a] || a - b);
      return [first].concat(order.filter((i) => i !== first).slice(0, REFINE_FLIGHTS - 1)).map((i) => [T[i], loads[i]]);
    }

    // the governing joint flight and the next largest, each refined as the published
    // bounds are, then at FINE_DT; the governing one's is the allocation's
    let f = null, fine = null, done = false;
    for (let it = 0; it < 5; it++) {
      tell(it, 5, "refining");
      let added = false;
      const xs = x, zs = z;
      leaders(x, z).forEach(([tm0, g0], rank) => {
        const [, fRef] = ES.refineFlight(tm0.flight, P, (v) => top(terms(v, P, h, DT, A), xs, zs), g0, startTop,
          JOINT_COMPARE_DIGITS);
        const fineRef = terms(fRef, P, h, FINE_DT, A);
        if (rank === 0) { f = fRef; fine = fineRef; }
        const candidates = [fineRef].concat(fRef !== tm0.flight ? [terms(fRef, P, h, DT, A)] : []);
        for (const tm of candidates) {
          const w = screened(tm, xs, zs, CUTS_PER_FLIGHT, 1 + REFINE_TOL);
          if (w !== null) { add(tm, w.cols[0], w.u); added = true; }
          T.push(tm);
        }
      });
      if (!added) { done = true; break; }
      [x, z] = converge();
    }
    if (!done) throw new Error("joint allocation: the refined flights did not converge");
    // cover the largest peak found: pull back towards the conservative allocation
    let peak = peakAll(x, z);
    if (peak > 1.0) {
      const cLo = peakAll(xLo, zLo);
      const theta = (1.0 - cLo) / (peak - cLo);
      x = x.map((v, i) => xLo[i] + theta * (v - xLo[i]));
      z = zLo + theta * (z - zLo);
      peak = peakAll(x, z);
    }
    const wf = screened(fine, x, z, 1), j = wf.cols[0];
    const det = Math.max(...T.map((tm) => top(tm, x, 0.0)));
    let rMax = 0.0;
    for (let k = 0; k < fine.n; k++) rMax = Math.max(rMax, fine.r[k]);
    return {method: method, horizon: h, x: Array.from(x), z: z, x_conservative: xLo, z_conservative: zLo,
      peak: peak, deterministic_peak: det, random_peak: z * rMax, governing: ES.describeFlight(f),
      governing_time: j * fine.dt, direction: [wf.u[2 * j], wf.u[2 * j + 1]], flights: fl.length,
      cuts: cuts.length, rounds: rounds};
  }

  const api = {allocate: allocate, initialBounds: initialBounds, conservative: conservative, weights: weights,
    support: load, worst: worst, screened: screened, N_AXES: N_AXES, KEYS: KEYS, METHODS: METHODS};
  root.Allocation = api;
  if (typeof module !== "undefined" && module.exports) module.exports = api;
}
AllocationModule(typeof globalThis !== "undefined" ? globalThis : this);
