/* Does my IMU meet it? The unit's verdict, for the in-browser check of an IMU, as
 * derivations/specification/verdict.py gives it (read its module docstring
 * first): the same rule, scenarios and words, on the page's own joint model
 * (joint_model.js) and aided filter (aided_filter.js).
 *
 *  - a figure is read as the verdict reads it: a product's figures classified in
 *    Python (verdict.classify, carried in the page: like with like), a typed
 *    figure used as typed; a turn-on bias the aided filter estimates enters as
 *    its residual at the loss (verdict._estimated);
 *  - the outage starts from the state the filter leaves (verdict.achieved);
 *  - a figure beyond the small-error model is flown at the model's edge and the
 *    peak is said to be beyond the linear model (verdict._clip);
 *  - the unit meets when max (D + kσ)/δr ≤ 1 − m; figures missing: evaluated at
 *    zero (fails if it already fails) and at their allocated values (cannot
 *    say, or meets on condition);
 *  - the sentence, the figures' rows and the scenarios' rows in the words of
 *    verdict.sentence, figure_rows and scenario_rows.
 *
 * Only the Python file is the specification: tests/test_joint_js.py runs this
 * file under Node for products and typed figures and holds the verdict, its
 * sentence, every status and every scenario's peak (1e-6) to predict's JSON.
 *
 * A classic script: VerdictModule(root) sets root.Verdict (module.exports under
 * Node). It needs the modules of joint_model.js and aided_filter.js first.
 *
 * D: explore.check_data's (labels and display units, the model's limits, the
 * turn-on kinds, σ/B, the products); P: explore.joint_parameters'; allocated:
 * {key: SI shall-value} (Infinity: not limited; an error at the loss at null: the
 * page has no limit for it, the conservative allocation at another envelope not
 * covering them).
 */
function VerdictModule(root) {
  "use strict";
  const req = (name) => (typeof require === "function" ? require(name) : null);
  const ES = root.EnvelopeSearch || req("./envelope_search.js");
  const JM = root.JointModel || req("./joint_model.js");
  const AF = root.AidedFilter || req("./aided_filter.js");

  const DET_KEYS = ES.ROW_KEYS, RAND_KEYS = JM.RANDOM_KEYS, INITIAL_KEYS = JM.INITIAL_KEYS;
  const ALL_KEYS = DET_KEYS.concat(RAND_KEYS);
  const MEETS = "meets", FAILS = "fails", CANNOT_SAY = "cannot say";
  const MET = "met", NOT_MET = "not met", NOT_PUBLISHED = "not published", NOT_COMPARABLE = "not comparable";
  const NOT_CHECKED = "no limit in the page";

  /* ------------------------------------------------------------ the words */

  /* verdict.number: three significant digits, never in e-notation */
  function number(v) {
    if (v === 0) return "0";
    const e = Math.floor(Math.log10(Math.abs(v)));
    if (e >= 7) return `${ES.pyFixed(v / 10 ** e, 2)} × 10^${e}`;
    const digits = Math.max(0, 2 - e);
    let text = ES.pyFixed(v, digits);
    const [whole, frac] = text.split(".");
    text = whole.replace(/\B(?=(\d{3})+(?!\d))/g, ",") + (frac !== undefined ? "." + frac : "");
    return text.includes(".") ? text.replace(/0+$/, "").replace(/\.$/, "") : text;
  }
  const length = (m) => (m < 1e3 ? `${number(m)} m` : `${number(m / 1e3)} km`);
  const label = (D, key) => D.display[key].label;
  function show(D, key, value) {
    if (value === null || value === undefined) return NOT_PUBLISHED;
    const d = D.display[key];
    return `${number(value * d.factor)} ${d.unit}`;
  }
  const peakText = (D, s) => (s.exact ? length(s.joint.peak) : `beyond the linear model (> ${length(s.joint.peak)})`);
  const ratioText = (s) => (s.exact ? `${ES.pyFixed(s.ratio, 2)} δr` : `more than ${number(s.ratio)} δr`);
  const bothText = (s) => (s.exact ? `${length(s.joint.peak)} (${ratioText(s)})` :
    `beyond the linear model (> ${length(s.joint.peak)}, ${ratioText(s)})`);

  /* ------------------------------------------------------- the figures read */

  function notPublished(key) {
    return {key: key, value: null, kind: "", statistic: "", used: false, why: NOT_PUBLISHED, model_value: null};
  }
  /* verdict.classify of a typed figure (no kind, no statistic): used as typed */
  function typed(key, value) {
    if (value === null || value === undefined) return notPublished(key);
    return {key: key, value: value, kind: "", statistic: "", used: true, why: "", model_value: null};
  }
  const usedValue = (j) => (j.used ? (j.model_value !== null && j.model_value !== undefined ? j.model_value : j.value) : null);

  /* verdict._estimated: a turn-on bias read as its residual at the loss */
  function estimated(D, j, ach) {
    if (!ach || !D.bias_rows.includes(j.key) || !D.turn_on.includes(j.kind) || j.value === null) return j;
    const v = ach.values[j.key];
    return Object.assign({}, j, {used: true, model_value: v,
      why: `a turn-on bias (${j.kind}): the aided filter estimates it before the loss; the verdict ` +
        `uses its residual at the loss, k·σ = ${show(D, j.key, v)}`});
  }

  /* verdict.model_edge: the largest figure the linear model holds for */
  function modelEdge(D, key, P) {
    const a = D.max_small_angle, r = D.max_small_ratio;
    const edge = {"gyro.drift": a / P.outage, "gyro.misalignment": a, "accel.misalignment": a,
      "accel.bias": a * P.gravity, "gyro.scale_factor": r, "accel.scale_factor": r,
      "gyro.arw": a / Math.sqrt(P.outage), "gyro.bias_instability": a / P.outage,
      "accel.bias_instability": a * P.gravity}[key];
    return edge === undefined ? Infinity : edge;
  }

  /* the IMU as the filter models typed figures (verdict.TYPED_KINDS through
     filter_figures.convert): white noise as typed, a bias instability as the
     row's own Gauss–Markov σ, with the file's correlation time */
  function typedIMU(D, figures, P) {
    const s = () => ({bias: 0.0, noise: 0.0, walk: 0.0, gm_sigma: 0.0, gm_tau: 3600.0});
    const imu = {gyro: s(), accel: s()};
    if (figures["gyro.arw"]) imu.gyro.noise = figures["gyro.arw"];
    if (figures["accel.vrw"]) imu.accel.noise = figures["accel.vrw"];
    if (figures["gyro.bias_instability"]) {
      imu.gyro.gm_sigma = figures["gyro.bias_instability"]; imu.gyro.gm_tau = P.tau_gyro;
    }
    if (figures["accel.bias_instability"]) {
      imu.accel.gm_sigma = figures["accel.bias_instability"]; imu.accel.gm_tau = P.tau_accel;
    }
    return imu;
  }

  /* ------------------------------------------------------------ the verdict */

  /* verdict.judge: judged {key: figure as read}, the state at the loss ``ach``
     (null: none declared, a perfect start) */
  function judge(D, judged, P, name, allocated, h, ach, progress) {
    const lim = (k) => (allocated[k] === null || allocated[k] === undefined ? Infinity : allocated[k]);
    const J = {};
    for (const k of ALL_KEYS) J[k] = estimated(D, judged[k] || notPublished(k), ach);
    const used = {};
    for (const k of ALL_KEYS) used[k] = usedValue(J[k]);
    const missing = ALL_KEYS.filter((k) => used[k] === null && Number.isFinite(lim(k)));
    const status = {};
    for (const k of ALL_KEYS) {
      status[k] = J[k].value === null ? NOT_PUBLISHED : !J[k].used ? NOT_COMPARABLE :
        usedValue(J[k]) <= lim(k) ? MET : NOT_MET;
    }
    const start = {};
    for (const k of INITIAL_KEYS) {
      start[k] = ach ? ach.values[k] : 0.0;
      // (the page has no limit on the errors at the loss at another envelope: null)
      status[k] = !ach ? NOT_PUBLISHED : allocated[k] === null ? NOT_CHECKED :
        start[k] <= lim(k) ? MET : NOT_MET;
    }
    const scenario = (title, figs) => {
      const flown = {}, beyond = [];
      for (const k of ALL_KEYS) {
        const v = figs[k], edge = modelEdge(D, k, P);
        if (v !== null && v > edge) { flown[k] = edge; beyond.push(k); } else flown[k] = v === null ? 0.0 : v;
      }
      Object.assign(flown, start);
      const joint = JM.joint(P, flown, h, progress);
      const ratio = joint.peak / P.delta_r;
      return {name: title, figures: flown, joint: joint, beyond: beyond, ratio: ratio,
        meets: ratio <= 1.0 - P.margin + 1e-9, exact: beyond.length === 0};
    };
    const v = {name: name, judged: J, allocated: allocated, status: status, missing: missing, achieved: ach, P: P};
    if (!missing.length) {
      const s = scenario("published", used);
      v.scenarios = [s];
      v.meets = s.exact || !s.meets ? s.meets : null;
    } else {
      const zero = scenario("missing at zero", used);
      if (!zero.meets) { v.scenarios = [zero]; v.meets = false; } else {
        const at = {};
        for (const k of ALL_KEYS) at[k] = missing.includes(k) ? lim(k) : used[k];
        v.scenarios = [zero, scenario("missing at the allocated values", at)];
        v.meets = null;
      }
    }
    v.word = v.meets === true ? MEETS : v.meets === false ? FAILS : CANNOT_SAY;
    v.conditional = v.meets === null && v.scenarios.every((s) => s.meets && s.exact);
    v.sentence = sentence(D, v);
    return v;
  }

  /* verdict.for_figures: typed figures ({key: SI}); the state at the loss the
     filter's for their random figures */
  function forFigures(D, figures, P, allocated, h, progress) {
    const rand = {};
    for (const k of ALL_KEYS) if (figures[k]) rand[k] = figures[k];
    const ach = P.aided ? AF.achieved(typedIMU(D, rand, P), P) : null;
    const judged = {};
    for (const k of ALL_KEYS) judged[k] = typed(k, figures[k] === undefined ? null : figures[k]);
    return judge(D, judged, P, "typed figures", allocated, h, ach, progress);
  }

  /* verdict.for_product: a product of D.products as published */
  function forProduct(D, product, P, allocated, h, progress) {
    const ach = P.aided ? AF.achieved(product.imu, P) : null;
    const judged = {};
    for (const k of ALL_KEYS) judged[k] = Object.assign({key: k, model_value: null}, product.judged[k]);
    return judge(D, judged, P, product.name, allocated, h, ach, progress);
  }

  /* verdict.threshold and verdict.sentence */
  function sentence(D, v) {
    const P = v.P, s = v.scenarios[0];
    const limit = `(1 − m)·δr = ${length((1 - P.margin) * P.delta_r)} (δr = ${length(P.delta_r)} less ` +
      `the model margin m = ${(100 * P.margin).toFixed(0)} %)`;
    if (!v.missing.length) {
      if (v.meets === null) {
        return `${v.name}: cannot say. Its figures leave the linear model ` +
          `(${s.beyond.map((k) => label(D, k)).join(", ")}), and at the model's edge the unit ` +
          `stays within ${limit}.`;
      }
      return `${v.name} ${v.meets ? "meets" : "fails"} the unit requirement: ${bothText(s)} at worst, against ${limit}.`;
    }
    const names = v.missing.map((k) => label(D, k) + (v.judged[k].value !== null ?
      " (published only as a figure of another kind)" : "")).join(", ");
    if (v.meets === false) {
      return `${v.name} fails the unit requirement even with the figures it does not give ` +
        `(${names}) at zero: ${bothText(s)} against ${limit}.`;
    }
    const at = v.scenarios[1];
    if (!s.exact) {
      return `${v.name}: cannot say. The datasheet does not give ${names}, and its figures ` +
        `leave the linear model; at the model's edge, with them at zero, ${bothText(s)}, against ${limit}.`;
    }
    if (v.conditional) {
      return `${v.name}: cannot say. It meets on the condition that the figures it does not ` +
        `give (${names}) meet their requirements: with them at zero ${bothText(s)}, ` +
        `at their allocated values ${bothText(at)}, against ${limit}.`;
    }
    return `${v.name}: cannot say. The datasheet does not give ${names}: with them at zero ` +
      `${bothText(s)}, meets; at their allocated values ${bothText(at)}, fails, against ${limit}.`;
  }

  /* the dominant contributor of a scenario (Joint.dominant): the largest share */
  function dominant(s) {
    if (!(s.joint.peak > 0)) return null;
    let best = null;          // Python's order: the first of equal shares
    for (const k of ALL_KEYS.concat(INITIAL_KEYS)) if (best === null || s.joint.shares[k] > s.joint.shares[best]) best = k;
    return best;
  }

  /* verdict.scenario_rows: per scenario, the display strings */
  function scenarioRows(D, v) {
    return v.scenarios.map((s) => {
      const j = s.joint, d = dominant(s);
      return {"figures": s.name, "peak |δp|": peakText(D, s), "peak / δr": ratioText(s),
        "governing flight": j.flight ? j.flight.describe : "none",
        "at": `${ES.pyFixed(j.time / 60, 1)} min`,
        "δr first reached": j.first_reach === null ? "never" : `after ${ES.pyFixed(j.first_reach / 60, 1)} min`,
        "dominant": d ? `${label(D, d)} (${ES.pyFixed(100 * j.shares[d], 0)} %)` : "none",
        "meets": s.meets ? "yes" : "no"};
    });
  }

  /* verdict.figure_rows: per row, the figure, its limit, the status, the note */
  function figureRows(D, v) {
    const lim = (k) => (v.allocated[k] === null || v.allocated[k] === undefined ? Infinity : v.allocated[k]);
    const rows = ALL_KEYS.map((k) => {
      const j = v.judged[k];
      let note = j.value === null ? (v.missing.includes(k) ? "the verdict needs it" : "–") : (j.why || "–");
      if (v.scenarios[0].beyond.includes(k)) note = note !== "–" ? `beyond the linear model; ${note}` : "beyond the linear model";
      return {"requirement": label(D, k), "figure": show(D, k, j.value),
        "shall not exceed": Number.isFinite(lim(k)) ? show(D, k, lim(k)) : "not limited",
        "status": v.status[k], "note": note};
    });
    for (const k of INITIAL_KEYS) {
      const a = v.achieved;
      rows.push({"requirement": label(D, k), "figure": a ? show(D, k, a.values[k]) : NOT_PUBLISHED,
        "shall not exceed": v.allocated[k] === null ? "not computed in the page at this envelope" :
          show(D, k, lim(k)), "status": v.status[k],
        "note": a ? `the aided solution at the loss: k·σ, σ = ${show(D, k, a.sigma[k])}` :
          "no aided phase declared: a perfect state at the loss"});
    }
    return rows;
  }

  const api = {forFigures: forFigures, forProduct: forProduct, judge: judge, sentence: sentence,
    scenarioRows: scenarioRows, figureRows: figureRows, dominant: dominant, number: number,
    show: show, typedIMU: typedIMU, ALL_KEYS: ALL_KEYS};
  root.Verdict = api;
  if (typeof module !== "undefined" && module.exports) module.exports = api;
}
VerdictModule(typeof globalThis !== "undefined" ? globalThis : this);
