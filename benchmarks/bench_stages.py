"""Benchmark (not a test): a changed parameter file's ``table``, stage by stage.

Run:  python benchmarks/bench_stages.py [--bank DEG] [--profile]

The loop of a requirements engineer (issue 40): change a value of the file and
ask for the table. The theory is cached (SymPy's derivation, the generated
code); everything that depends on the file is cold. A bank not asked before
(``--bank``, default: drawn from the clock, between 25° and 29°) makes it so in
the repository's own derivation cache. In one process, in the order ``table``
needs them, each stage timed:

* the envelope search: the six rows' single-error bounds (``envelope.envelope_bounds``);
* the errors at the loss: their responses along every flight and their single bounds
  (``initial_errors.envelope_bounds``);
* the joint allocation (``budget.allocate``, the equal method): the terms of every
  flight, the cutting planes, the refinement of the governing flight;
* the probability statistic's allocation (``probability.allocate``);
* the rest of ``table`` in the same process: the strapdown verification (pyins,
  every row alone on its governing flight and every error at once) and the output.

Beside them, in the same run, the figures they replace: the errors at the loss'
recurrence stepped by a Python loop of one 7×7 product a step (the implementation
before the compiled one, :func:`_earth_rows_one_by_one`) and the allocation's terms one flight at a
time through ``envelope.response`` (:func:`_terms_one_by_one`), each on every
flight of the same envelope; and the libraries' import, the floor of any call.

Last, the command itself (``python -m derivations table``) for another new bank,
in its own process, where the single-error strapdown checks run on the other
core (``verification.report.beside``).

Measured 2026-12-25 on the two-core machine, idle (load under 1): the cold
``table`` for a changed bank took 36.6 s before this work (issue 40's figure,
56 s, was measured beside another job); now 12–15 s for the command, its
stages in one process: search 1.3–1.4 s, errors at the loss 1.6 s, joint
allocation 3.8–4.9 s (8.2 s before the compiled arc sums), probability
allocation 1.0 s, the rest (strapdown verification, output) 6–11 s. Goal 10 s:
not met. Where the time went, by cProfile of the cold ``table`` (``--profile``
prints it again), and what was done:

* the errors at the loss' Python loop of one 7×7 product a step
  (``initial_errors._earth_response``, 895 flights, 6.9 s of its own time):
  compiled (``initial_errors._step``, numba), 0.1–0.3 s for every flight;
* the allocation's terms per flight through the full-length FFT response
  (``envelope.sampled_rows``, 1225 calls, 6.1 s): each flight sampled to its
  window only, 64 flights to a transform (``budget.terms_of``), computed once a
  process for every statistic (``budget.envelope_terms``), 0.5–0.8 s;
* the cutting planes' support function (``budget.Batch.load``, 19 calls, 6.1 s;
  its arcs' sums as (27, 2·10⁵, 2) temporaries): one compiled pass a column
  (``budget._arc_sums``), 0.07 s a call against 0.35 s;
* the cache's dependency hashes parsed every source again for every cached
  function (``cache._imported``, 119 parses, about 1 s): once a process;
* the strapdown verification (72 pyins runs, 6–12 s; pyins' own integrator,
  trajectory splines and sensor model): left as is, but the single-error checks
  run on the other core while this process allocates (2–3 s off the command);
* the imports (about 3 s: SymPy, SciPy, pandas, pyins), the floor of any call.

State the machine's load with the numbers (the CPU is shared): it is printed.
"""
import argparse
import cProfile
import dataclasses
import os
import pstats
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def _earth_rows_one_by_one(flights, p):
    """The errors at the loss' responses as before: one Python step a sample, per flight."""
    import numpy as np

    from derivations.specification import envelope as E
    from derivations.specification import initial_errors as IE
    out = []
    for f in flights:
        t, V, hd, roll, events = IE.sample(f, p, E.DT)
        Phi, inv = IE.step_matrices(V, hd, roll, p, E.DT)
        x = np.zeros((len(t), 7, 3))
        x[0, 5, 0] = x[0, 2, 1] = x[0, 3, 2] = 1.0
        for k, j in enumerate(inv.reshape(-1)):
            x[k + 1] = Phi[j] @ x[k]
        out.append(x[:, :2, :])
    return out


def _terms_one_by_one(flights, p, h="outage"):
    """The allocation's responses as before: ``envelope.response`` over the whole
    flight (its tail to the worst reading's end), one flight at a time."""
    from derivations.specification import envelope as E
    return [E.response(f, p, E.DT) for f in flights]


def _timed(what, fn, rows):
    t0 = time.perf_counter()
    out = fn()
    rows.append((what, time.perf_counter() - t0))
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bank", type=float, default=None, help="the changed file's bank [deg]")
    ap.add_argument("--profile", action="store_true", help="cProfile of the cold table instead")
    args = ap.parse_args(argv)
    bank = args.bank if args.bank is not None else 25.0 + (time.time_ns() // 1000 % 40000) / 10000
    data = yaml.safe_load((ROOT / "parameters.yml").read_text(encoding="utf-8"))
    data["manoeuvres"]["bank"] = f"{bank:.4f} deg"
    if "aided" in data and "bank" in data["aided"]:
        data["aided"]["bank"] = f"{bank:.4f} deg"
    tmp = Path(tempfile.mkdtemp()) / "parameters.yml"
    tmp.write_text(yaml.safe_dump(data, allow_unicode=True), encoding="utf-8")
    py = sys.executable
    print(f"load average {os.getloadavg()[0]:.2f}; a changed file: bank {bank:.4f}° ({tmp})")
    t0 = time.perf_counter()
    subprocess.run([py, "-c", "import sympy, numpy, scipy.integrate, pint, yaml, pyins"], check=True)
    imports = time.perf_counter() - t0
    if args.profile:
        prof = tmp.with_suffix(".prof")
        subprocess.run([py, "-m", "cProfile", "-o", str(prof), "-m", "derivations", "table",
                        "--params", str(tmp)], check=True, stdout=subprocess.DEVNULL, cwd=ROOT)
        pstats.Stats(str(prof)).sort_stats("tottime").print_stats(20)
        return 0
    from derivations import cli
    from derivations.specification import budget as BU
    from derivations.specification import envelope as E
    from derivations.specification import initial_errors as IE
    from derivations.specification import params
    from derivations.specification import probability as PS
    p = params.load(tmp)
    rows = []
    t_all = time.perf_counter()
    _timed("envelope search (six single-error bounds)", lambda: E.envelope_bounds(p), rows)
    _timed("errors at the loss (responses, single bounds)", lambda: IE.envelope_bounds(p), rows)
    _timed("joint allocation (equal)", lambda: BU.allocate(p, "equal", "outage"), rows)
    _timed("probability allocation", lambda: PS.allocate(p), rows)
    with open(os.devnull, "w") as null:
        stdout, sys.stdout = sys.stdout, null
        try:
            _timed("the rest of table: strapdown verification, output",
                   lambda: cli.main(["table", "--params", str(tmp)]), rows)
        finally:
            sys.stdout = stdout
    total = time.perf_counter() - t_all
    # the command itself for another new bank: its own process, the single-error
    # checks forked to the other core (verification.report.beside)
    data["manoeuvres"]["bank"] = f"{bank + 0.0137:.4f} deg"
    if "aided" in data and "bank" in data["aided"]:
        data["aided"]["bank"] = f"{bank + 0.0137:.4f} deg"
    other = tmp.with_name("other.yml")
    other.write_text(yaml.safe_dump(data, allow_unicode=True), encoding="utf-8")
    t0 = time.perf_counter()
    subprocess.run([py, "-m", "derivations", "table", "--params", str(other)], check=True,
                   stdout=subprocess.DEVNULL, cwd=ROOT)
    command = time.perf_counter() - t0
    print(f"{'stage':<56} {'seconds':>8}")
    for what, dt in rows:
        print(f"{what:<56} {dt:8.2f}")
    print(f"{'cold table in one process (sum)':<56} {total:8.2f}")
    print(f"{'python -m derivations table, another bank (command)':<56} {command:8.2f}   goal ≤ 10 s")
    print(f"{'baseline: the libraries import':<56} {imports:8.2f}")
    # the figures replaced, on the same envelope, in the same run
    unit = dataclasses.replace(E.without_unread(p), delta_r=1.0, margin=0.0, source="")
    fl = E.flights(unit)
    t0 = time.perf_counter()
    _earth_rows_one_by_one(fl, unit)
    old_e = time.perf_counter() - t0
    t0 = time.perf_counter()
    for f in fl:
        IE.response(f, unit, E.DT, earth=True)
    new_e = time.perf_counter() - t0
    t0 = time.perf_counter()
    _terms_one_by_one(fl, unit)
    old_t = time.perf_counter() - t0
    t0 = time.perf_counter()
    BU.terms_of(fl, unit, "outage")
    new_t = time.perf_counter() - t0
    print(f"\non the {len(fl)} flights of this envelope, the implementation replaced against today's:")
    print(f"  errors at the loss, Earth-rate recurrence: one by one {old_e:6.2f} s, "
          f"compiled {new_e:6.2f} s  ({old_e / new_e:4.1f}x)")
    print(f"  allocation's responses: whole flight one by one {old_t:6.2f} s, window, "
          f"batched {new_t:6.2f} s  ({old_t / new_t:4.1f}x; batched includes the errors at "
          "the loss' cached rows)")
    print(f"load average {os.getloadavg()[0]:.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
