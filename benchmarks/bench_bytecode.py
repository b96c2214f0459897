"""Benchmark (not a test): a process's imports with the venv compiled to bytecode, and without.

`make env` installs the pins with ``uv pip install --compile-bytecode`` and
`make test` compiles the package's own modules (``make bytecode``). Where the
environment sets ``PYTHONDONTWRITEBYTECODE`` (this machine does), no import
writes bytecode, so without that every process of `make test` (each kernel, each
command-line call, each Sphinx build, each test worker) compiles its libraries
from source again.

This times, in fresh processes, the imports a notebook's first cell and the
command line stand on (SymPy, SciPy, Matplotlib, pandas, pyins and the
package's command line):

* with the venv's bytecode (what `make env` leaves);
* with none: ``-X pycache_prefix`` pointed at an empty folder, so Python finds
  no bytecode and compiles every module from source (and, with
  ``PYTHONDONTWRITEBYTECODE``, writes none: every run is the same cold one);

and prints the median of ``--repeat`` runs of each and their ratio. State the
machine's load with the numbers (the CPU is shared): it is printed.

Usage: .venv/bin/python benchmarks/bench_bytecode.py [--repeat 5]
"""
import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from bench_ci import load  # the load average, as bench_ci prints it

ROOT = Path(__file__).resolve().parent.parent
IMPORTS = "import sympy, scipy.integrate, matplotlib.pyplot, pandas, pyins, derivations.cli"


def timed(extra: list, env: dict) -> float:
    t0 = time.perf_counter()
    subprocess.run([sys.executable, *extra, "-c", IMPORTS], env=env, cwd=ROOT, check=True)
    return time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1")
    print(f"load before: {load()} (cores: {os.cpu_count()})")
    print(f"imports: {IMPORTS[len('import '):]}")
    with tempfile.TemporaryDirectory() as empty:
        runs = {"compiled (make env)": [], "from source (no bytecode)": []}
        timed([], env)                                   # the page cache warm for both
        for _ in range(args.repeat):
            runs["compiled (make env)"].append(timed([], env))
            runs["from source (no bytecode)"].append(timed(["-X", f"pycache_prefix={empty}"], env))
        med = {k: statistics.median(v) for k, v in runs.items()}
    for k, v in med.items():
        print(f"{k:>28}: {v:6.2f} s (median of {args.repeat})")
    compiled, source = med.values()
    print(f"{'ratio (source / compiled)':>28}: {source / compiled:6.2f}")


if __name__ == "__main__":
    main()
