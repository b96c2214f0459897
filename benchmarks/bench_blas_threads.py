"""Benchmark (not a test): one BLAS thread against OpenBLAS's own count, on a shared machine.

`make test` runs the book's build, the early tests and the late tests' two
workers side by side on this machine's two cores, and the Makefile sets
``OPENBLAS_NUM_THREADS=1`` (and OMP's, MKL's) for all of them. This times the
late tier's heaviest cold computation in a notebook, the envelope search and
the joint allocation of a changed parameter file (tests/test_book.py's second
file: δr 4 nmi, bank 45°), in a fresh process with an empty derivation cache,
beside ``--busy`` CPU-bound processes (default 2: about what runs beside it in
`make test`):

* with OpenBLAS's own thread count (the thread variables removed: one thread
  per core);
* with one thread;

and prints both wall times and their ratio, then whether the two results are
the same to the bit (their pickles compared). State the machine's load with
the numbers (the CPU is shared): it is printed.

Usage: .venv/bin/python benchmarks/bench_blas_threads.py [--busy 2]
"""
import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))
import second_file  # noqa: E402  (tests/second_file.py: test_book's second parameter file)
from bench_ci import load  # noqa: E402  (the load average, as bench_ci prints it)
THREAD_VARS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")
CHILD = """
import pickle, sys
from derivations.specification import budget, params, spec
P = params.load()
out = (spec.table(P), budget.allocate(P), budget.bounds(P))
with open(sys.argv[1], "wb") as f:
    pickle.dump(out, f)
"""


def timed(env, out: Path, busy: int) -> float:
    spin = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(busy)]
    try:
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-c", CHILD, str(out)], env=env, cwd=ROOT, check=True)
        return time.perf_counter() - t0
    finally:
        for p in spin:
            p.kill()
            p.wait()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--busy", type=int, default=2, help="CPU-bound processes beside the run")
    args = ap.parse_args()
    second = second_file.text(ROOT)
    print(f"load before: {load()} (cores: {os.cpu_count()})")
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        (tmp / "second.yml").write_text(second, encoding="utf-8")
        times = {}
        for name, threads in (("OpenBLAS's own thread count", None), ("one BLAS thread", "1")):
            env = {k: v for k, v in os.environ.items() if k not in THREAD_VARS}
            if threads:
                env.update({k: threads for k in THREAD_VARS})
            env["DERIVATIONS_PARAMETERS"] = str(tmp / "second.yml")
            env["DERIVATIONS_CACHE"] = str(tmp / f"cache-{len(times)}")   # empty: a cold run
            times[name] = timed(env, tmp / f"out-{len(times)}.pickle", args.busy)
            print(f"{name:>28}: {times[name]:7.1f} s beside {args.busy} busy processes")
        own, one = times.values()
        print(f"{'ratio (own / one)':>28}: {own / one:7.2f}")
        same = (tmp / "out-0.pickle").read_bytes() == (tmp / "out-1.pickle").read_bytes()
        print(f"{'results the same to the bit':>28}: {'yes' if same else 'NO'}")
    print(f"load after: {load()}")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
