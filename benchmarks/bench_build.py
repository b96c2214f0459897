"""Benchmark (not a test): wall time of a clean book build and of a no-change rebuild.

Both use the Makefile's flags (-W -n --keep-going --all). With --all a
no-change rebuild re-executes every notebook too, on purpose: the parameter
file is not a Sphinx source, so an incremental build would not notice that it
changed. The third line times an incremental build without --all, for
comparison (what the book would cost if that were safe).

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


def build(*extra) -> float:
    t0 = time.perf_counter()
    subprocess.run([str(JB), "build", str(ROOT), "--builder", "html", "-W", "-n", "--keep-going", *extra],
                   check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - t0


def main():
    shutil.rmtree(ROOT / "_build", ignore_errors=True)
    clean = build("--all")
    again = build("--all")
    incremental = build()
    print(f"clean build               {clean:8.1f} s")
    print(f"no-change rebuild (--all) {again:8.1f} s   ratio {again / clean:5.2f}")
    print(f"incremental, no --all     {incremental:8.1f} s   ratio {incremental / clean:5.2f}")


if __name__ == "__main__":
    main()
