"""Benchmark (not a test): wall time of a clean book build and of a no-change rebuild.

Usage: .venv/bin/python benchmarks/bench_build.py
The two builds run in this process, one after the other, so the ratio
rebuild/clean is comparable across machines; later chapters are held to it.
"""
import shutil
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
JB = Path(sys.executable).parent / "jupyter-book"


def build() -> float:
    t0 = time.perf_counter()
    subprocess.run([str(JB), "build", str(ROOT), "--builder", "html", "-W", "-n", "--keep-going"],
                   check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - t0


def main():
    shutil.rmtree(ROOT / "_build", ignore_errors=True)
    clean = build()
    again = build()
    print(f"clean build      {clean:8.1f} s")
    print(f"no-change build  {again:8.1f} s")
    print(f"ratio            {again / clean:8.2f}  (notebooks re-execute on every build: execute_notebooks=force)")


if __name__ == "__main__":
    main()
