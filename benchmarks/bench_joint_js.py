"""Benchmark: the unit's joint model and the aided filter in JavaScript (not a test).

Run:  python benchmarks/bench_joint_js.py [--repeat 3]

For the parameter file's envelope and one typed IMU (every figure present),
prints the time of, under Node (the drift check's engine), in the same run as
the Python they port (the on-disk cache off, each Python call cold in the
process):

* ``joint_model.js``'s joint() in both readings (every flight of the envelope,
  the errors at the loss in the Earth-rate model, the worst joint signs exactly,
  the random part), against ``verdict.joint``;
* ``aided_filter.js``'s achieved() (the aided phase's covariance analysis and the
  outage from every candidate loss), against ``verdict.achieved``;

the ratios, and whether the results agree within 1e-6. State the machine's load
with the numbers (the CPU is shared): it is printed.
"""
import argparse
import dataclasses
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

os.environ["DERIVATIONS_CACHE"] = "off"
ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from derivations.book import explore  # noqa: E402
from derivations.specification import filter_figures as FF  # noqa: E402
from derivations.specification import params  # noqa: E402
from derivations.specification import verdict as V  # noqa: E402

FIGURES = {"gyro.drift": 5e-8, "gyro.scale_factor": 3e-5, "gyro.misalignment": 1e-4,
           "accel.bias": 5e-4, "accel.scale_factor": 1e-4, "accel.misalignment": 1e-4,
           "initial.heading": 5e-5, "initial.velocity": 0.02, "gyro.arw": 1e-6,
           "gyro.bias_instability": 3e-8, "accel.vrw": 1e-4, "accel.bias_instability": 2e-4}


def _node(runner, cases):
    r = subprocess.run(["node", str(ROOT / "tests" / runner)], input=json.dumps(cases),
                       capture_output=True, text=True, cwd=ROOT, check=True)
    return json.loads(r.stdout)


def _clear():
    """Every in-process cache of the joint model, the filter and the budget: each call cold."""
    from derivations.specification import aided, budget, envelope, initial_errors, random_rows
    for mod in (V, budget, envelope, initial_errors, aided, random_rows):
        for name in dir(mod):
            f = getattr(mod, name)
            if hasattr(f, "cache_clear"):
                f.cache_clear()


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args(argv)
    p = params.load()
    P = explore.joint_parameters(p)
    rand = {k: v for k, v in FIGURES.items() if k in V.TYPED_KINDS}
    imu, _ = FF.convert({k: (v,) + V.TYPED_KINDS[k] for k, v in rand.items()}, p)
    print(f"load average {os.getloadavg()[0]:.2f}; repeat {args.repeat} (median)")
    ok = True
    for h in ("outage", "worst"):
        js = [_node("joint_js_runner.js", [{"P": P, "figures": FIGURES, "horizon": h}])[0]
              for _ in range(args.repeat)]
        tp = []
        for _ in range(args.repeat):
            _clear()
            t0 = time.perf_counter()
            py = V._joint(V._norm(p), tuple((k, FIGURES.get(k, 0.0)) for k in V.ALL_KEYS + V.INITIAL_KEYS), h, 2.0)
            tp.append(time.perf_counter() - t0)
        tj = statistics.median(j["ms"] for j in js) / 1e3
        t = statistics.median(tp)
        agree = abs(js[0]["peak"] / py.peak - 1) <= 1e-6
        ok &= agree
        print(f"joint, {h:6s} reading: Node {tj:6.2f} s, Python {t:6.2f} s, ratio {tj / t:5.2f}; "
              f"peaks agree within 1e-6: {agree}")
    js = [_node("aided_js_runner.js", [{"P": P, "imu": dataclasses.asdict(imu)}])[0]
          for _ in range(args.repeat)]
    tp = []
    for _ in range(args.repeat):
        _clear()
        t0 = time.perf_counter()
        ach = V.achieved(rand, p)
        tp.append(time.perf_counter() - t0)
    tj, t = statistics.median(j["ms"] for j in js) / 1e3, statistics.median(tp)
    agree = abs(js[0]["values"]["initial.heading"] / ach.values["initial.heading"] - 1) <= 1e-6
    ok &= agree
    print(f"aided filter:          Node {tj:6.2f} s, Python {t:6.2f} s, ratio {tj / t:5.2f}; "
          f"state at the loss agrees within 1e-6: {agree}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
