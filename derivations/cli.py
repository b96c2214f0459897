"""Command line: python -m derivations table [options]
(also: predict [options], fly TRACK [options])

Prints the specification (Tables 1 and 2 of the paper, re-derived) for a
parameter file, with some values overridden on the command line. Values are
quantities: one number and one unit, e.g. "2 nmi", "10 min", "30 deg".

The parameter file is, in this order: --params FILE; else the file named by
$DERIVATIONS_PARAMETERS; else ./parameters.yml in the current directory if
there is one; else the repository's parameters.yml. Every output names the
file it read (Markdown: a "Parameters:" line; CSV: the column parameters_file;
JSON: parameters.source).

Bad input gets one line on stderr naming the field and the allowed range,
and exit status 2; a failure inside the computation gets one line and exit
status 1. Never a traceback.
"""
from __future__ import annotations

import argparse
import csv
import io
import json
import math
import os
import sys
import textwrap
import warnings
from pathlib import Path

from .common import progress
from .specification import params as P
from .specification import spec

#: the file used when neither --params nor $DERIVATIONS_PARAMETERS is given
LOCAL_FILE = "parameters.yml"


class _Parser(argparse.ArgumentParser):
    def error(self, message):          # one line, exit 2, no usage block
        raise _UsageError(message)


class _UsageError(Exception):
    pass


class _Failure(Exception):
    """The computation failed or gave a non-finite number (exit 1)."""


class _Once(argparse.Action):
    """An option that may be given once: a repeated option is an error, not 'last wins'."""

    def __call__(self, parser, namespace, values, option_string=None):
        if getattr(namespace, self.dest, None) is not None:
            raise _UsageError(f"{option_string}: given twice")
        setattr(namespace, self.dest, values)


def limits_text() -> str:
    from .specification import limits
    return f"{limits.MAX_SECONDS:.0f} s or {limits.MAX_BYTES / 2 ** 30:.0f} GiB"


def _epilog() -> str:
    rows = P.range_rows()
    w = max(len(r["field"]) for r in rows)
    lines = ["allowed values (the parameter file and the options; SI inside):"]
    for r in rows:
        lines.append(f"  {r['field']:<{w}}  {r['allowed']}")
        lines += textwrap.wrap(r["why"], 76, initial_indent=" " * (w + 6),
                               subsequent_indent=" " * (w + 6))
    lines += ["", "together: the 180 deg turn must be flyable at the bank, roll rate and speed;",
              "each manoeuvre lasts at most T_S/10 (about 8.4 min); the speed after the",
              "speed change stays in the speed range; --format json (which runs the",
              f"strapdown simulation) is refused if estimated beyond {limits_text()}."]
    return "\n".join(lines)


def _add_parameter_options(t) -> None:
    """The options every command reads the parameters from (one front end: table and
    predict take the same ones, each at most once)."""
    opt = dict(action=_Once, default=None)
    t.add_argument("--params", help="parameter file (default: $DERIVATIONS_PARAMETERS, "
                   "else ./parameters.yml, else the repository's parameters.yml)", **opt)
    t.add_argument("--delta-r", help='allowed horizontal error, e.g. "2 nmi"', **opt)
    t.add_argument("--outage", help='GNSS outage time, e.g. "10 min"', **opt)
    t.add_argument("--bank", help='bank angle of the turn, e.g. "30 deg"', **opt)
    t.add_argument("--delta-v", help='speed change, e.g. "200 m/s"', **opt)
    t.add_argument("--turn-angle", help='largest heading change of one turn, e.g. "180 deg"', **opt)
    t.add_argument("--speed", help='largest airspeed of the envelope, e.g. "400 m/s"', **opt)
    t.add_argument("--speed-min", help='smallest airspeed of the envelope, e.g. "200 m/s"', **opt)
    t.add_argument("--horizon", help="worst | outage", **opt)
    t.add_argument("--allocation", help="equal | weighted: error-budget allocation of the "
                   "allocated limits (default: the parameter file's allocation.method, else equal)",
                   **opt)


def _parameters(args, formats=("md", "csv", "json")):
    """The parameter set of ``args``, every rule of the front end applied: the
    choices, the file, the overrides (grammar, dimension, range), the envelope,
    the flight limits and the small-error model, and the verification's size.
    Returns ``(p, format)``."""
    from .specification import limits
    fmt = args.format or "md"
    if fmt not in formats:
        raise _UsageError(f"--format: {fmt!r} is not allowed; use {', '.join(formats[:-1])} or {formats[-1]}")
    if args.horizon is not None and args.horizon not in P.HORIZONS:
        raise _UsageError(f"--horizon: {args.horizon!r} is not allowed; use worst or outage")
    if args.allocation is not None and args.allocation not in P.ALLOCATION_METHODS:
        raise _UsageError(f"--allocation: {args.allocation!r} is not allowed; use equal or weighted")
    p = P.load(parameter_file(args.params))
    p = p.with_overrides(delta_r=args.delta_r, outage=args.outage, bank=args.bank,
                         turn_angle=args.turn_angle, delta_v=args.delta_v, speed=args.speed,
                         speed_min=args.speed_min, horizon=args.horizon,
                         allocation_method=args.allocation)
    P.check_envelope(p)
    limits.check_flight(p)
    return p, fmt


def _check_model(p) -> None:
    """The small-error model and the verification's size: a parameter set whose
    limits table cannot publish (and verify) is refused by every command."""
    from .specification import limits
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        _entries(p)
        limits.check_model(p)
        limits.check_simulation(p)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="python -m derivations", description=__doc__,
                     formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    t = sub.add_parser("table", help="print Tables 1 and 2 as a specification",
                       description=__doc__, epilog=_epilog(),
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    opt = dict(action=_Once, default=None)
    _add_parameter_options(t)
    t.add_argument("--format", help="md | csv | json (default md; json also runs the "
                   "strapdown verification)", **opt)
    t.add_argument("--diff", metavar="FILE", help="print what changed since an earlier "
                   "specification (an edition of editions/, or a saved --format json): each "
                   "added, removed or changed requirement, old and new value, ratio, cause "
                   "(--format md or json)", **opt)
    _add_predict(sub)
    _add_fly(sub)
    return parser


def parameter_file(given=None) -> Path:
    """The file the command line reads (see the module docstring for the order)."""
    if given is not None:
        return Path(given) if given != "" else ""
    env = os.environ.get(P.ENV_VAR)
    if env:
        return Path(env)
    local = Path(LOCAL_FILE)
    if local.is_file():
        return local.resolve()
    return P.DEFAULT_FILE


# --------------------------------------------------------------------------
# output
# --------------------------------------------------------------------------

#: ASCII stand-ins for the few non-ASCII characters of the output
_ASCII = {"δ": "d", "Δ": "D", "ω": "w", "ϖ": "varpi", "α": "alpha", "γ": "gamma",
          "°": " deg", "″": " arcsec", "′": " arcmin", "µ": "u", "μ": "u", "²": "^2",
          "³": "^3", "·": "*", "−": "-", "≤": "<=", "≥": ">=", "≈": "~", "→": "->",
          "—": "-", "–": "-", "√": "sqrt", "σ": "sigma", "ρ": "rho", "±": "+/-",
          "×": "x", "ψ": "psi"}


def _ascii(text: str) -> str:
    out = "".join(_ASCII.get(c, c) for c in text)
    while "  " in out:
        out = out.replace("  ", " ")
    return out.encode("ascii", "replace").decode("ascii")


def _encodable(text: str, stream) -> bool:
    try:
        text.encode(getattr(stream, "encoding", None) or "utf-8")
        return True
    except (UnicodeEncodeError, LookupError):
        return False


def _write(text: str, stream) -> None:
    """Write one text block: UTF-8 where the terminal takes it, else ASCII labels."""
    if not _encodable(text, stream):
        text = _ascii(text)
    stream.write(text + "\n")
    stream.flush()


def _num(x: float, unit: str = "") -> str:
    return f"{x:.4g}{(' ' + unit) if unit else ''}"


def _header(p) -> str:
    deg = 180 / math.pi
    reading = {"outage": "every error within the outage",
               "worst": "the paper's: manoeuvre rows at their Schuler peak"}[p.horizon]
    return (f"Specification for δr = {_num(p.delta_r, 'm')}, outage {_num(p.outage / 60, 'min')}, "
            f"bank up to {_num(p.bank * deg)}°, turns up to {_num(abs(p.turn_angle) * deg)}° "
            f"(at most {p.turns}, reversals {'allowed' if p.reversals else 'not allowed'}), "
            f"dV = {_num(abs(p.delta_v), 'm/s')} ({p.delta_v_sign}, at most {p.speed_changes}), "
            f"V from {_num(p.speed_min)} to {_num(p.speed, 'm/s')}, reading {p.horizon} ({reading}), "
            f"margin {_num(100 * p.margin)} %, random errors read as {p.random_reading}")


def _markdown(p, entries, result) -> str:
    from .specification import random_rows as RR
    b, c = result["allocated"], result["conservative"]
    lines = [_header(p), "", f"Parameters: {p.source}", "",
             "Every limit below holds with every other error of the unit at its limit at "
             "once (the joint budget, method " + p.allocation_method + "); "
             "the single-error bound is what the error could reach by itself (context).", "",
             "| sensor | error | shall not exceed | single-error bound | paper's value | single-error / paper "
             "| governing flight (single error) |",
             "|---|---|---|---|---|---|---|"]
    for e in entries:
        ratio = f"{e.ratio:.3f}" if math.isfinite(e.ratio) else "—"
        lines.append(f"| {e.sensor} | {e.error} | {spec.display(e.key, b[e.key])} | "
                     f"{spec.display(e.key, e.spec)} | {spec.display(e.key, e.paper)} | "
                     f"{ratio} | {e.manoeuvre} |")
    lines += ["", f"Random errors (one sigma of each process, each axis; δr read as {p.random_reading}, "
              f"k = {RR.k_factor(p.random_reading):.4g}):", "",
              "| sensor | error | shall not exceed | single-error bound |", "|---|---|---|---|"]
    for r in RR.rows(p):
        lines.append(f"| {r['sensor']} | {r['error']} | {RR.display(r['key'], b[r['key']])} | {r['display']} |")
    lines += ["", "Errors the aided solution leaves at the loss of GNSS (requirements on the aided "
              "solution; the outage starts with them):", "",
              "| at the loss | error | shall not exceed | single-error bound | governing flight (single error) |",
              "|---|---|---|---|---|"]
    for k, r in result["budget"]["initial"].items():
        sensor, error = spec.LABEL[k]
        lines.append(f"| {sensor} | {error} | {r['allocated_display']} | {r['display']} | "
                     f"{r['governing_flight']} |")
    bud, sim = result["budget"], result["budget"]["simulated"]
    lines += ["", f"Budget: the deterministic errors take {bud['deterministic_share']:.3f} δr and the "
              f"random ones {bud['random_share']:.3f} δr at their worst times; together "
              f"{bud['joint_peak_ratio']:.3f} δr at the worst time of the joint governing flight "
              f"({bud['governing_flight']}). The conservative (triangle-inequality) limits would be "
              f"{_range_text([b[k] / c[k] for k in b if math.isfinite(b[k])])} times tighter.",
              "",
              f"Verified in the strapdown simulation (pyins): every error at once at its limit, "
              f"{sim['peak_ratio']:.3f} δr on that flight; each error alone at its single-error "
              f"bound, at most {max(v for v in result['alone'].values() if v is not None):.3f} δr "
              "on its governing flight."]
    return "\n".join(lines)


def _range_text(values) -> str:
    """"1.27", or "1.10 to 2.90" when the values differ in the shown digits."""
    lo, hi = f"{min(values):.2f}", f"{max(values):.2f}"
    return lo if lo == hi else f"{lo} to {hi}"


def _si(x: float) -> str:
    """An SI value for the CSV: empty where the envelope sets no limit."""
    return "" if x is None or x == math.inf else repr(float(x))


def _csv(p, entries, result) -> str:
    from .specification import random_rows as RR
    b, c = result["allocated"], result["conservative"]
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["key", "sensor", "error", "si_unit", "allocated", "statistic", "spec", "paper",
                "allocated_conservative", "allocated_display", "display", "governing_flight",
                "simulated_peak_ratio", "parameters_file"])
    for e in entries:
        w.writerow([e.key, e.sensor, e.error, e.si_unit, _si(b[e.key]), _statistic("deterministic"),
                    _si(e.spec), repr(float(e.paper)), _si(c[e.key]), spec.display(e.key, b[e.key]),
                    spec.display(e.key, e.spec), e.manoeuvre, _si(result["alone"][e.key]), p.source])
    for r in RR.rows(p):
        k = r["key"]
        w.writerow([k, r["sensor"], r["error"], r["si_unit"], _si(b[k]), _statistic("random"),
                    _si(r["spec"]), "", _si(c[k]), RR.display(k, b[k]), r["display"], "", "", p.source])
    for k, r in result["budget"]["initial"].items():
        sensor, error = spec.LABEL[k]
        w.writerow([k, sensor, error, r["si_unit"], _si(r["allocated"]), _statistic("deterministic"),
                    _si(r["spec"]), "", _si(c[k]), r["allocated_display"], r["display"],
                    r["governing_flight"], _si(r["simulated_peak_ratio"]), p.source])
    return buf.getvalue().rstrip("\n")


def _finite(data, where=""):
    """Raise :class:`_Failure` at the first non-finite number of a JSON-like tree."""
    if isinstance(data, bool):
        return
    if isinstance(data, float) and not math.isfinite(data):
        raise _Failure(f"{where or 'result'}: the computation gave {data!r}, not a finite number; "
                       "nothing printed")
    if isinstance(data, dict):
        for k, v in data.items():
            _finite(v, f"{where}.{k}" if where else str(k))
    elif isinstance(data, (list, tuple)):
        for i, v in enumerate(data):
            _finite(v, f"{where}[{i}]")


def _entries(p):
    entries = spec.table(p)
    # a row that no envelope flight excites has no bound ("not limited": null
    # in the JSON, empty in the CSV); every other number must be finite
    def bounded(x):
        return None if x == math.inf else x
    _finite({e.key: {"paper": e.paper, "spec": bounded(e.spec), "ratio": bounded(e.ratio)}
             for e in entries}, "bounds")
    return entries


def _statistic(kind: str) -> str:
    from .specification import budget
    return budget.STATISTIC[kind]


def _specification(p) -> dict:
    """Everything every format prints (:func:`derivations.verification.report.compute`):
    a failure inside is one line (exit 1), a failed verification too."""
    from .verification import report
    try:
        return report.compute(p)
    except report.VerificationFailed as exc:
        raise _Failure(str(exc)) from None
    except P.ParameterError:
        raise
    except MemoryError:
        raise _Failure("simulation: out of memory") from None
    except Exception as exc:                       # noqa: BLE001 - reported in one line
        raise _Failure(f"computation failed ({type(exc).__name__}: {exc})") from None


def _requirements(p, data) -> list:
    """The requirement objects of the book (``requirements`` of the JSON):
    the system requirement and one per row, as :mod:`derivations.book.editions`
    records them (IDs, statement, value, unit, SI value, statistic, parent,
    verification method, verification objects and their tests)."""
    from .book import editions
    from .book import requirements as RQ
    return editions.records(RQ.rows(p, data), p, data)


# --- predict: does my IMU meet it? -------------------------------------------------

#: every row a figure can be typed for: the deterministic rows and the random ones
_FIGURE_FLAGS = {k: "--" + k.replace(".", "-").replace("_", "-") for k in (
    "gyro.drift", "gyro.scale_factor", "gyro.misalignment", "accel.bias", "accel.scale_factor",
    "accel.misalignment", "gyro.arw", "gyro.bias_instability", "accel.vrw",
    "accel.bias_instability")}
_EXAMPLE = {"gyro.drift": '"0.01 deg/h"', "accel.bias": '"50 ug0"', "gyro.misalignment": '"0.1 mrad"',
            "accel.misalignment": '"0.1 mrad"', "gyro.arw": '"0.002 deg/hour**0.5"',
            "gyro.bias_instability": '"0.01 deg/h"', "accel.vrw": '"60 ug0/Hz**0.5"',
            "accel.bias_instability": '"20 ug0"'}


def _add_predict(sub):
    q = sub.add_parser("predict", help="does an IMU meet the unit requirement? its verdict over "
                       "the envelope, in the specification's joint model",
                       epilog=_epilog(), formatter_class=argparse.RawDescriptionHelpFormatter)
    opt = dict(action=_Once, default=None)
    q.add_argument("--product", help="a product of the products file, e.g. HG9900", **opt)
    q.add_argument("--products", help="products file (default: the repository's products.yml)", **opt)
    _add_parameter_options(q)
    q.add_argument("--format", help="md | csv | json (default md)", **opt)
    q.add_argument("--log", help="a static IMU log (CSV: time, gyro_x/y/z, accel_x/y/z; SI or a unit "
                   "in brackets): fit ARW, bias instability and rate random walk (Allan deviation) "
                   "and show what they give; not with --product or figures", **opt)
    for key, flag in _FIGURE_FLAGS.items():
        q.add_argument(flag, dest=key.replace(".", "__"), metavar="FIGURE",
                       help=f"{key} figure with a unit (overrides the product's), e.g. "
                       + _EXAMPLE.get(key, '"100 ppm"'), **opt)


def _predict(args) -> int:
    from .specification import products as PD
    from .specification import verdict as V
    typed = {k: getattr(args, k.replace(".", "__")) for k in _FIGURE_FLAGS}
    typed = {k: v for k, v in typed.items() if v is not None}
    if args.log is not None:
        if args.product is not None or typed:
            raise _UsageError("--log: give either --log FILE or --product/figures, not both")
        return _predict_log(args)
    if args.product is None and not typed:
        raise _UsageError("predict: give --product NAME or at least one figure, e.g. --gyro-drift \"0.01 deg/h\"")
    p, fmt = _parameters(args)
    try:
        figures = {k: PD.convert(k, text, _FIGURE_FLAGS[k]) for k, text in typed.items()}
        product = None
        if args.product is not None:
            product = PD.find(args.product, args.products)
        elif args.products is not None:
            PD.load(args.products)                   # a bad file is refused even when unused
    except PD.ProductError as exc:
        raise _UsageError(str(exc)) from None
    _check_model(p)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            v = (V.for_product(product, p, figures) if product is not None
                 else V.for_figures(figures, p))
        except P.ParameterError:
            raise
        except Exception as exc:                   # noqa: BLE001 - reported in one line
            raise _Failure(f"computation failed ({type(exc).__name__}: {exc})") from None
    if fmt == "json":
        data = {"parameters": spec.as_json(p)["parameters"],
                "product": v.name, **V.as_json(v)}
        _finite(data)
        text = json.dumps(data, indent=2, ensure_ascii=False, allow_nan=False)
        if not _encodable(text, sys.stdout):
            text = json.dumps(data, indent=2, ensure_ascii=True, allow_nan=False)
    elif fmt == "csv":
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(["key", "figure", "si_unit", "value", "allocated", "status", "used", "note",
                    "verdict", "peak_ratio", "parameters_file"])
        js = V.as_json(v)
        ratio = js["verdict"]["peak_ratio"]
        for k, f in js["figures"].items():
            w.writerow([k, f["display"], f["si_unit"], _si(f["value"]), _si(f["allocated"]),
                        f["status"], str(f["used"]).lower(), f["note"] or "", v.word,
                        "" if ratio is None else repr(ratio), p.source])
        text = buf.getvalue().rstrip("\n")
    else:
        text = _predict_markdown(v, p)
    progress.clear()
    _write(text, sys.stdout)
    return 0


def _predict_log(args) -> int:
    """predict --log FILE: the Allan fit of a static log and what its figures give."""
    from .specification import imu_log
    p, fmt = _parameters(args)               # the same front end as table and predict
    try:
        data = imu_log.assess(args.log, p)
    except imu_log.LogError as exc:
        raise _UsageError(str(exc)) from None
    # the requirements a static log tests, at their limits in the declared statistic
    from .specification import budget, datasheet, probability
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        limits = dict(budget.bounds(p)) if p.statistic == "bound" else probability.sigmas(p)
    tests = {k: datasheet.test_method(k, p, limits) for k in imu_log.ROWS}
    data["requirements"] = imu_log.judge(data, limits, tests)
    if fmt == "json":
        data["parameters"] = {"source": p.source, "delta_r_m": p.delta_r, "outage_s": p.outage,
                              "probability_reading": p.random_reading, "statistic": p.statistic}
        _finite(data)
        text = json.dumps(data, indent=2, ensure_ascii=False, allow_nan=False)
        if not _encodable(text, sys.stdout):
            text = json.dumps(data, indent=2, ensure_ascii=True, allow_nan=False)
        _write(text, sys.stdout)
        return 0
    ci = f"{100 * data['log']['confidence']:.0f} %"
    if fmt == "csv":
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(["channel", "coefficient", "value_si", "lo_si", "hi_si", "resolved"])
        for c, co in data["channels"].items():
            for nm, d in co.items():
                w.writerow([c, nm, repr(d["value"]), repr(d["interval"][0]), repr(d["interval"][1]),
                            d["resolved"]])
        _write(buf.getvalue().rstrip("\n"), sys.stdout)
        return 0
    lg = data["log"]
    lines = [f"Allan fit of {lg['source']} ({lg['samples']} samples at {lg['rate_hz']:.4g} Hz, "
             f"{lg['duration_s'] / 3600:.3g} h); {ci} intervals", "",
             "| channel | random walk N | bias instability B | rate random walk K |", "|---|---|---|---|"]
    for c, co in data["channels"].items():
        cells = []
        for nm in ("N", "B", "K"):
            d = co[nm]
            lo, hi = d["interval_display"]
            cells.append(f"{d['display']} ({lo} to {hi})" if d["resolved"]
                         else f"not resolved (below {hi})")
        lines.append(f"| {c} | " + " | ".join(cells) + " |")
    lines += ["", f"What they give (worst axis; δr read as {p.random_reading}, outage "
              f"{p.outage / 60:.4g} min; bias instability as the filter sees it, "
              "a Gauss–Markov σ):", "",
              "| row | fitted | in the filter | bound (alone) | k·σ of δp at the outage |",
              "|---|---|---|---|---|"]
    for row, d in data["rows"].items():
        lines.append(f"| {row} ({d['axis']}) | {d['display']} | {d['model_display']} | "
                     f"{d['bound_display']} | {d['k_sigma_m']:.0f} m = {d['share_of_delta_r']:.3f} δr |")
    from .specification import random_rows as RR
    lines += ["", f"Against the requirements it tests (the {p.statistic} statistic's limits; a "
              "unit meets one when the upper confidence limit of every axis is within the limit, "
              "on a log at least as long as the test method asks; bias instability as a "
              "Gauss–Markov σ):", "",
              "| requirement | limit | worst axis: fitted (interval) | log / needed | verdict |",
              "|---|---|---|---|---|"]
    for row, d in data["requirements"].items():
        # the axis that decides the verdict (the worst; among equals the widest upward)
        c, a = min(d["axes"].items(), key=lambda kv: (imu_log.VERDICTS.index(kv[1]["verdict"]),
                                                      -kv[1]["interval"][1]))
        lo, hi = (RR.display(row, x) for x in a["interval"])
        lines.append(f"| {row} | {RR.display(row, d['limit'])} | {c}: {RR.display(row, a['value'])} "
                     f"({lo} to {hi}) | {d['duration_s'] / 3600:.3g} h / {d['needed_s'] / 3600:.3g} h | "
                     f"{d['verdict']}: {d['why']} |")
    _write("\n".join(lines), sys.stdout)
    return 0


def _predict_markdown(v, p) -> str:
    from tabulate import tabulate

    from .specification import verdict as V
    lines = [f"Verdict for {v.name}: {v.word.upper()}", "",
             V.sentence(v), "",
             f"Parameters: {p.source}; reading {V.reading_text(p)}; margin "
             f"{_num(100 * p.margin)} %; {v.main.joint.flights} flights of the envelope searched, "
             "the deterministic errors at their jointly worst signs plus k·σ of the random ones.",
             ""]
    rows = V.figure_rows(v)
    lines.append(tabulate([list(r.values()) for r in rows], headers=list(rows[0]), tablefmt="pipe"))
    lines.append("")
    rows = V.scenario_rows(v)
    lines.append(tabulate([list(r.values()) for r in rows], headers=list(rows[0]), tablefmt="pipe"))
    if len(v.scenarios) > 1:
        lines += ["", "Neither line is a prediction of the unit: the datasheet does not give the "
                  "figures the verdict needs; the two lines bracket what they could do."]
    return "\n".join(lines)


def _add_fly(sub):
    f = sub.add_parser("fly", help="a recorded flight (ADS-B track): every loss of GNSS against "
                       "the envelope, and the error of the unit (or a product) along it",
                       formatter_class=argparse.RawDescriptionHelpFormatter,
                       description="TRACK: CSV, JSON or Parquet, gzipped or not, in the traffic "
                       "library's columns (timestamp, latitude, longitude, altitude [ft], "
                       "groundspeed [kt], track [deg], vertical_rate [ft/min]; a column may name "
                       "its unit, e.g. 'altitude [m]').")
    opt = dict(action=_Once, default=None)
    f.add_argument("track", metavar="TRACK", help="the track file, or a folder of track files "
                   "(each flown on one of the local cores)")
    f.add_argument("--product", help="a product of the products file, e.g. HG9900 (default: the "
                   "unit at its allocated limits)", **opt)
    f.add_argument("--scheduler", metavar="ADDRESS", help="for a folder: fly its tracks on the Dask "
                   "cluster whose scheduler is at ADDRESS (e.g. tcp://host:8786; default: the "
                   "local cores)", **opt)
    _add_parameter_options(f)
    f.add_argument("--format", help="md | json (default md)", **opt)


def _fly(args) -> int:
    from .flights import fly as FL
    from .flights import tracks as TRK
    from .specification import products as PD
    p, fmt = _parameters(args, formats=("md", "json"))
    if Path(args.track).is_dir():
        return _fly_folder(args, p, fmt)
    if args.scheduler is not None:
        raise _UsageError(f"--scheduler: {args.track} is one track; allowed only with a folder of "
                          "tracks")
    try:
        tr = TRK.read(args.track)
        FL.prepare(tr, p)
        if args.product is not None:
            PD.find(args.product)
    except (TRK.TrackError, PD.ProductError) as exc:
        raise _UsageError(str(exc)) from None
    _check_model(p)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            flown = FL.fly(tr, p, args.product)
            FL.finite_check(flown)
        except TRK.TrackError as exc:
            raise _UsageError(str(exc)) from None
        except P.ParameterError:
            raise
        except Exception as exc:                   # noqa: BLE001 - reported in one line
            raise _Failure(f"computation failed ({type(exc).__name__}: {exc})") from None
    return _fly_output(p, fmt, FL.as_json(flown), FL.markdown(flown) if fmt != "json" else "")


def _fly_output(p, fmt, data: dict, markdown: str) -> int:
    """Write fly's result: JSON (the parameters and ``data``; ASCII where the stream
    cannot take the text) or Markdown."""
    if fmt == "json":
        data = {"parameters": spec.as_json(p)["parameters"], **data}
        _finite(data)
        text = json.dumps(data, indent=2, ensure_ascii=False, allow_nan=False)
        if not _encodable(text, sys.stdout):
            text = json.dumps(data, indent=2, ensure_ascii=True, allow_nan=False)
    else:
        text = f"Parameters: {p.source}\n\n" + markdown
    progress.clear()
    _write(text, sys.stdout)
    return 0


def _fly_folder(args, p, fmt) -> int:
    """fly FOLDER: every track of the folder, on every local core or on a Dask cluster
    (``--scheduler``)."""
    from .flights import fly as FL
    from .flights import tracks as TRK
    from .specification import products as PD
    if not FL.track_files(args.track):
        raise _UsageError(f"{args.track}: no track file in the folder (allowed: "
                          f"{', '.join(s + '[.gz]' for s in TRK.SUFFIXES)})")
    if args.product is not None:
        try:
            PD.find(args.product)
        except PD.ProductError as exc:
            raise _UsageError(str(exc)) from None
    _check_model(p)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            res = FL.fly_folder(args.track, p, args.product, scheduler=args.scheduler)
        except FL.SchedulerError as exc:
            raise _UsageError(str(exc)) from None
        except P.ParameterError:
            raise
        except Exception as exc:                   # noqa: BLE001 - reported in one line
            raise _Failure(f"computation failed ({type(exc).__name__}: {exc})") from None
    return _fly_output(p, fmt, res, FL.folder_markdown(res) if fmt != "json" else "")


def run(argv=None) -> int:
    args = build_parser().parse_args(argv)
    if args.command == "predict":
        return _predict(args)
    if args.command == "fly":
        return _fly(args)
    p, fmt = _parameters(args)
    if args.diff is not None:
        if fmt not in ("md", "json"):
            raise _UsageError(f"--format: {fmt!r} is not allowed with --diff; use md or json")
        from .book import editions
        try:
            old = editions.load(args.diff)
        except editions.EditionError as exc:
            raise _UsageError(f"--diff: {exc}") from None
    from .verification import report
    with warnings.catch_warnings(), report.beside(p):
        warnings.simplefilter("ignore")
        entries = _entries(p)
        _check_model(p)
        result = _specification(p)
        if fmt == "json" or args.diff is not None:
            from .verification import report
            data = report.as_json(p, result)
            data["requirements"] = _requirements(p, data)     # the requirement objects (issue 23)
            _finite(data)
        if args.diff is not None:
            changes = editions.diff(old, data)
            if fmt == "json":
                out = editions.as_json(changes, old, data)
                text = json.dumps(out, indent=2, ensure_ascii=False, allow_nan=False)
                if not _encodable(text, sys.stdout):
                    text = json.dumps(out, indent=2, ensure_ascii=True, allow_nan=False)
            else:
                text = (f"Changes since {editions.describe(old)} ({args.diff})\n"
                        f"Parameters: {p.source}\n\n" + editions.markdown(changes))
        elif fmt == "json":
            text = json.dumps(data, indent=2, ensure_ascii=False, allow_nan=False)
            if not _encodable(text, sys.stdout):
                text = json.dumps(data, indent=2, ensure_ascii=True, allow_nan=False)
        elif fmt == "csv":
            text = _csv(p, entries, result)
        else:
            text = _markdown(p, entries, result)
    progress.clear()
    _write(text, sys.stdout)
    return 0


def _error(message: str, code: int) -> int:
    progress.clear()
    _write("error: " + " ".join(str(message).split()), sys.stderr)
    return code


def main(argv=None) -> int:
    # a cold call says what it computes on one self-rewriting line, on a terminal only
    progress.enable(sys.stderr)
    try:
        return run(argv)
    except SystemExit as exc:                      # --help
        return exc.code if isinstance(exc.code, int) else 0
    except (_UsageError, P.ParameterError) as exc:
        return _error(str(exc), 2)
    except _Failure as exc:
        return _error(str(exc), 1)
    except BrokenPipeError:
        try:
            sys.stdout = open(os.devnull, "w")     # no second error at exit
        except OSError:
            pass
        return 0
    except KeyboardInterrupt:
        return _error("interrupted", 130)
    except MemoryError:
        return _error("out of memory", 1)
    except Exception as exc:                       # noqa: BLE001 - never a traceback
        return _error(f"internal error ({type(exc).__name__}: {exc})", 1)
    finally:
        progress.disable()
