"""The drift check of the in-browser joint allocation against the Python one.

``engine/allocation.js`` is a second implementation of
:func:`derivations.specification.budget.allocate` (the unit's jointly sufficient
fractions by cutting planes, the governing joint flight refined, the pull-back)
and of :func:`derivations.specification.initial_errors.envelope_bounds` (the
single-error bounds of the errors left at the loss, which the allocation
scales), for the page's table at any envelope. Run under Node through the whole
chain the page runs (the envelope search, the errors at the loss, the random rows'
ρ(t), the allocation; the weighted method's linear programmes in HiGHS compiled
to WebAssembly, ``linear_programme.js``, as scipy's ``linprog`` solves them with
HiGHS), it must give every fraction, the peak and the deterministic peak within
1e-6 of Python's, on the same governing flight at the same time, with the same
number of linear programmes and cuts, at the parameter file's envelope (both
methods; the paper's reading too) and at a random envelope (the weighted method,
where the path through the cutting planes is longest; the equal method at random
envelopes is checked through the page, tests/browser/test_calculator.py).

Skips when Node is missing (tools/install_system_deps.sh installs it).
"""
from __future__ import annotations

import dataclasses
import hashlib
import json
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from derivations.book import explore
from derivations.specification import budget as BU
from derivations.specification import initial_errors as IE
from derivations.specification import params

from test_envelope_js import random_envelope

ROOT = Path(__file__).resolve().parents[1]
RUNNER = ROOT / "tests" / "allocation_js_runner.js"
NODE = shutil.which("node")
needs_node = pytest.mark.skipif(NODE is None, reason="node is not installed (tools/install_system_deps.sh)")
#: every weight of the weighted method (the parameter file's, when it has them)
WEIGHTS = {k: 1.0 for k in BU.KEYS} | {"random": 1.0}


def _run(cases) -> list:
    r = subprocess.run([NODE, str(RUNNER)], input=json.dumps(cases), capture_output=True,
                       text=True, cwd=ROOT, timeout=1200)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


def _compare(q: params.Parameters, runs):
    """``runs``: (method, reading) pairs at the parameter set ``q``."""
    unit = dataclasses.replace(q, delta_r=1.0, margin=0.0)
    weights = dict(q.allocation_weights) or WEIGHTS
    q = dataclasses.replace(q, allocation_weights=tuple(weights.items()))
    cases = [{"P": explore.joint_parameters(unit), "method": m, "horizon": h, "margin": q.margin,
              "weights": weights} for m, h in runs]
    ib = IE.envelope_bounds(unit)
    for case, got in zip(cases, _run(cases)):
        m, h = case["method"], case["horizon"]
        py, js = BU.allocate(q, m, h), got["allocation"]
        where = (m, h, q)
        for key in IE.ROW_KEYS:
            row = got["initial"][key][h]
            assert abs(row["peak_per_unit"] / ib[(key, h)].peak_per_unit - 1) <= 1e-6, (where, key)
            assert row["governing"]["describe"] == ib[(key, h)].governing.describe(), (where, key)
        assert (js["rounds"], js["cuts"], js["flights"]) == (py.rounds, py.cuts, py.flights), where
        assert abs(js["z"] / py.z - 1) <= 1e-6, where
        assert np.allclose(js["x"], py.x, rtol=1e-6, atol=0), where
        assert np.allclose(js["x_conservative"], py.x_conservative, rtol=1e-9, atol=0), where
        assert abs(js["peak"] - py.peak) <= 1e-6 and js["peak"] <= 1 + 1e-12, where
        assert abs(js["deterministic_peak"] - py.deterministic_peak) <= 1e-6, where
        assert abs(js["random_peak"] - py.random_peak) <= 1e-6, where
        assert js["governing"]["describe"] == py.governing.describe(), where
        assert js["governing_time"] == py.governing_time, where


@needs_node
def test_the_javascript_allocation_is_the_pythons_at_the_parameter_files_envelope():
    _compare(params.load(), [("equal", "outage"), ("weighted", "outage"), ("equal", "worst")])


@needs_node
def test_the_javascript_allocation_is_the_pythons_at_a_random_envelope():
    # (the equal method at random envelopes: tests/browser/test_calculator.py, through the page)
    q = random_envelope(np.random.default_rng(2412), params.load())
    _compare(q, [("weighted", "outage")])


def test_the_vendored_solver_is_highs_js_as_published():
    """highs_wasm.js carries the package's WebAssembly binary, byte for byte (the
    sha256 it names is the one tools/vendor_highs.sh read from npm's tarball)."""
    text = (ROOT / "_vendor" / "highs" / "highs_wasm.js").read_text()
    named = re.search(r"sha256 ([0-9a-f]{64})", text).group(1)
    data = re.search(r'HIGHS_WASM = "([A-Za-z0-9+/=]+)"', text).group(1)
    import base64
    assert hashlib.sha256(base64.b64decode(data)).hexdigest() == named
    assert named == "f13134e3e335e7bad984ff12abeb41e86e0eeeb1752ae8a85322cc6839df8acd"


#: the screened oracle against the full one: random flights (columns of random
#: vectors, a few with equal loads), random fractions, both counts, with and
#: without a level to exceed; every case must give the same top, columns and
#: directions at those columns
SCREENED = r"""
const AL = require("./engine/allocation.js");
let seed = 7;
const rand = () => { seed = (seed * 16807) % 2147483647; return seed / 2147483647; };
const R = AL.KEYS.length, A = AL.N_AXES;
let cases = 0, bad = [];
for (let f = 0; f < 40; f++) {
  const n = 1 + Math.floor(rand() * 300);
  const C = new Float64Array(n * A * 2), r = new Float64Array(n);
  for (let k = 0; k < n; k++) {
    const grow = (k + 1) / n;
    for (let q = 0; q < 2 * A; q++) C[k * A * 2 + q] = (rand() - 0.5) * grow;
    r[k] = rand() * grow;
  }
  if (n > 4) {      // a tie among the largest: the last column again two columns before it
    for (let q = 0; q < 2 * A; q++) C[(n - 3) * A * 2 + q] = C[(n - 1) * A * 2 + q];
    r[n - 3] = r[n - 1];
  }
  for (let trial = 0; trial < 6; trial++) {
    const tm = {n: n, C: C, r: r, sorted: null};
    const x = Array.from({length: R}, () => 0.05 + rand());
    const z = rand();
    for (const count of [1, 3]) {
      const full = AL.worst(tm, x, z, count > 1);
      for (const above of [undefined, 0.5 * full.top, full.top, 2 * full.top]) {
        cases++;
        const s = AL.screened(tm, x, z, count, above);
        const want = above !== undefined && !(full.top > above) ? null : full;
        if (want === null || s === null) { if (want !== s) bad.push([f, trial, count, above, "null"]); continue; }
        const same = s.top === want.top && s.cols.length === want.cols.length &&
          s.cols.every((k, j) => k === want.cols[j] && s.u[2 * k] === want.u[2 * k] && s.u[2 * k + 1] === want.u[2 * k + 1]);
        if (!same) bad.push([f, trial, count, above, s.top, want.top, s.cols, want.cols]);
      }
    }
  }
}
process.stdout.write(JSON.stringify({cases: cases, bad: bad.slice(0, 5)}));
"""


@needs_node
def test_the_screened_oracle_is_the_full_one():
    """allocation.js's screened (the support computed only at columns whose bound
    can reach the largest loads) returns what worst returns: the same largest
    load, the same columns in the same order (ties included) and directions."""
    r = subprocess.run([NODE, "-e", SCREENED], capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert out["cases"] > 1000 and out["bad"] == [], out
