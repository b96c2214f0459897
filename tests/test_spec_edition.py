"""The specification edition's PDF (tools/build_spec_edition.sh, in make test after
the book's PDF): 10–15 pages, no overfull box, and every requirement of the
command line's JSON in it with its limit, statistic and test method.

The expected values are read from the JSON of ``python -m derivations table
--format json`` (in-process: the book's build leaves it in the derivation
cache), not from the generator; the PDF's text from pdftotext.
"""
import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from derivations.book import requirements as RQ
from derivations.book import spec_edition

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "_build" / "spec_edition"
PDF, LOG = OUT / "specification.pdf", OUT / "specification.log"


def _need_pdf():
    if not PDF.exists():
        pytest.skip("no specification edition: run tools/build_spec_edition.sh (make test "
                    "builds it after make pdf)")
    if shutil.which("pdftotext") is None:
        pytest.skip("pdftotext missing: tools/install_system_deps.sh --pdf-only")


@pytest.fixture(scope="module")
def data():
    """The command line's JSON, as a user gets it (a few seconds on the build's cache)."""
    r = subprocess.run([sys.executable, "-m", "derivations", "table", "--format", "json"],
                       capture_output=True, text=True, cwd=ROOT, timeout=1200, check=True)
    return json.loads(r.stdout)


@pytest.fixture(scope="module")
def text():
    _need_pdf()
    return subprocess.run(["pdftotext", "-enc", "UTF-8", str(PDF), "-"], capture_output=True,
                          text=True, check=True).stdout


def flat(s: str) -> str:
    """Text without whitespace and hyphens (a line may break anywhere, after a hyphen too)."""
    return re.sub(r"[\s\-‐−]+", "", s).lower()


def test_ten_to_fifteen_pages():
    _need_pdf()
    info = subprocess.run(["pdfinfo", str(PDF)], capture_output=True, text=True, check=True).stdout
    pages = int(re.search(r"^Pages:\s+(\d+)", info, re.M).group(1))
    assert 10 <= pages <= 15, pages


def test_no_overfull_box_and_no_missing_glyph():
    _need_pdf()
    log = LOG.read_text(encoding="utf-8", errors="replace")
    assert "Output written on" in log
    assert re.findall(r"^Overfull \\[hv]box.*", log, re.M) == []
    assert "Missing character" not in log


def _row_records(data):
    rows = spec_edition.row_data(data)
    return [(rec, rows.get(rec.get("row"))) for rec in data["requirements"]]


def test_every_requirement_is_in_the_pdf_with_its_limit_statistic_and_test_method(data, text):
    """For each requirement, some stretch of the PDF's text from its ID to the next
    requirement's ID holds its limit, its statistic and its test method."""
    recs = _row_records(data)
    ids = [rec["id"] for rec, _ in recs]
    assert len(ids) == len(set(ids)) and RQ.UNIT_ID in ids
    body = flat(text)
    # an ID as a whole word: REQ-ACC-BI not inside REQ-ACC-BIAS
    starts = {i: [m.start() for m in re.finditer(re.escape(flat(i)) + r"(?![A-Z])", body)] for i in ids}
    cuts = sorted(x for v in starts.values() for x in v)
    missing = []
    for rec, row in recs:
        limit = spec_edition.limit_text(rec)
        want = [flat(limit + rec["unit"]) if rec["unit"] != "°" else flat(limit)]
        if row is None:          # the unit's requirement: its statistic from the JSON record
            want.append(flat(rec["statistic"]))
        else:
            want += [flat(row["limit_statistic"]), flat(row["test_method"]["method"])]
        ok = False
        for s in starts[rec["id"]]:
            end = next((c for c in cuts if c > s), len(body))
            if all(w in body[s:end] for w in want):
                ok = True
                break
        if not ok:
            missing.append(rec["id"])
    assert not missing, f"not found with limit, statistic and test method: {missing}"


def test_every_limit_is_in_the_procurement_table(data):
    """The table's rows (pdftotext -layout: one line per row) hold each ID with its
    limit and unit, in the order of the JSON."""
    _need_pdf()
    layout = subprocess.run(["pdftotext", "-layout", "-enc", "UTF-8", str(PDF), "-"],
                            capture_output=True, text=True, check=True).stdout
    table = layout[layout.index("The procurement table"):layout.index("The model margin and the reserve")]
    found = [line.split() for line in table.splitlines() if line.split()[:1]
             and line.split()[0].startswith("REQ-")]
    want = [[rec["id"], spec_edition.limit_text(rec), *rec["unit"].split()] for rec, _ in _row_records(data)]
    rows = []
    for f in found:
        # ID, then the parameter's words, then the limit and its unit
        rid = f[0]
        rec = next((w for w in want if w[0] == rid), None)
        assert rec is not None, f"a row the JSON does not hold: {rid}"
        k = f.index(rec[1]) if rec[1] in f else -1
        assert k > 0 and f[k + 1:k + 1 + len(rec) - 2] == rec[2:], (rid, f)
        rows.append(rid)
    assert rows == [w[0] for w in want]


def test_a_bad_json_is_one_line_and_exit_2(tmp_path):
    bad = tmp_path / "table.json"
    bad.write_text('{"parameters": {}}', encoding="utf-8")
    r = subprocess.run([sys.executable, "-m", "derivations.book.spec_edition", "--out",
                        str(tmp_path), "--json", str(bad)], capture_output=True, text=True,
                       cwd=ROOT, timeout=120)
    assert r.returncode == 2
    assert r.stderr.count("\n") == 1 and "--json" in r.stderr and "Traceback" not in r.stderr
    assert not (tmp_path / "specification.tex").exists()


def test_the_html_book_links_the_edition_beside_it():
    """The landing page and Part I's opening link the edition, and the file the
    link names is the one built (tools/build_spec_edition.sh copies it)."""
    _need_pdf()
    html = ROOT / "_build" / "html"
    if not (html / "book" / "intro.html").exists():
        pytest.skip("no HTML book: make book")
    copy = html / "_static" / "specification.pdf"
    assert copy.read_bytes() == PDF.read_bytes()
    for page in ("book/intro.html", "book/part_specification.html"):
        hrefs = re.findall(r'href="([^"#?]*specification\.pdf)"', (html / page).read_text(encoding="utf-8"))
        assert hrefs, f"{page} does not link the specification edition"
        assert all(((html / page).parent / h).resolve() == copy.resolve() for h in hrefs)
