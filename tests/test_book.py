"""The built book and the pipeline's guards.

The HTML checks read _build/html, which `make test` builds first. The guard
tests show that the pipeline fails when it should: a committed notebook output
that no longer matches the code, a notebook cell that raises, a page that loads
a CDN script, and a parameter file that changes.
"""
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

from derivations.book import book_inputs, sphinx_ext

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tools"))
import check_html  # noqa: E402
import second_file  # noqa: E402  (tests/second_file.py, beside this module)

ROOT = Path(__file__).resolve().parent.parent
HTML = ROOT / "_build" / "html"
BIN = Path(sys.executable).parent

needs_build = pytest.mark.skipif(not (HTML / "index.html").is_file(),
                                 reason="run `make book` first (make test does)")


@needs_build
def test_every_toc_page_built_and_nothing_loaded_from_outside():
    assert check_html.check(HTML, ROOT / "_toc.yml") == []


@needs_build
def test_pages_use_the_bundled_mathjax():
    page = (HTML / "notebooks" / "03_solution.html").read_text(encoding="utf-8")
    assert "_static/mathjax/tex-chtml.js" in page
    assert "cdn.jsdelivr" not in page and "\\tag{6}" in page


@needs_build
def test_every_figure_is_announced_by_its_caption_not_its_file_name():
    """A screen reader reads an image's alt: every <img> of the book's pages has a
    text, not its file's name (glued figures had their path as alt)."""
    from bs4 import BeautifulSoup
    images, bad = 0, []
    for page in HTML.rglob("*.html"):
        if {"_static", "slides", "_sources"} & set(page.relative_to(HTML).parts):
            continue
        for img in BeautifulSoup(page.read_text(encoding="utf-8"), "html.parser").find_all("img"):
            images += 1
            alt = (img.get("alt") or "").strip()
            if not alt or alt == img.get("src") or alt.lower().endswith((".png", ".svg", ".jpg")):
                bad.append(f"{page.relative_to(HTML)}: {img.get('src')}")
    assert images >= 30 and not bad, bad


def test_checker_catches_a_cdn_script(tmp_path):
    html = tmp_path / "html"
    shutil.copytree(ROOT / "_vendor", html / "_static")
    shutil.copytree(ROOT / "book" / "_static", html / "_static", dirs_exist_ok=True)
    sphinx_ext.copy_engine(html / "_static")
    (html / "book").mkdir()
    for page in check_html.toc_pages(ROOT / "_toc.yml"):
        (html / f"{page}.html").parent.mkdir(parents=True, exist_ok=True)
        (html / f"{page}.html").write_text("<html><body>ok</body></html>")
    (html / "index.html").write_text("<html></html>")
    assert check_html.check(html, ROOT / "_toc.yml") == []
    (html / "book" / "intro.html").write_text(
        '<html><head><script src="https://cdn.jsdelivr.net/npm/mathjax@3/es5/tex-chtml.js"></script>'
        '<link rel="stylesheet" href="//fonts.googleapis.com/css?family=Roboto"></head></html>')
    (html / "_static" / "x.css").write_text("@import 'https://example.org/a.css';")
    problems = check_html.check(html, ROOT / "_toc.yml")
    assert len(problems) == 3 and all("external resource" in p for p in problems)
    (html / "notebooks" / "errata.html").unlink()
    assert any("errata.html: missing" in p for p in check_html.check(html, ROOT / "_toc.yml"))


def _nbval(path):
    return subprocess.run([str(BIN / "python"), "-m", "pytest", "--nbval", str(path), "-q",
                           "-p", "no:cacheprovider", "--nbval-sanitize-with",
                           str(ROOT / "tests" / "nbval_sanitize.cfg")],
                          capture_output=True, text=True, cwd=path.parent, timeout=600)


def test_nbval_catches_a_stale_committed_output(tmp_path):
    """Change a stored output of a real notebook: strict nbval must fail."""
    src = ROOT / "notebooks" / "02_channel_model.ipynb"
    nb = nbformat.read(src, as_version=4)
    fresh = tmp_path / "fresh.ipynb"
    nbformat.write(nb, fresh)
    ok = _nbval(fresh)
    assert ok.returncode == 0, ok.stdout[-2000:]
    # the last output a reader sees as text (an answer key's glue has none)
    code = [c for c in nb.cells if c.cell_type == "code"
            and any("text/plain" in o.get("data", {}) for o in c.outputs)]
    out = [o for o in code[-1].outputs if "text/plain" in o.get("data", {})][-1]
    out["data"]["text/plain"] = out["data"]["text/plain"].replace("2", "3") + " "
    stale = tmp_path / "stale.ipynb"
    nbformat.write(nb, stale)
    bad = _nbval(stale)
    assert bad.returncode != 0 and "1 failed" in bad.stdout


def test_a_raising_cell_fails_the_book_build(tmp_path):
    """A minimal book with this project's execution settings and one failing cell."""
    book = tmp_path / "book"
    book.mkdir()
    cfg = (ROOT / "_config.yml").read_text(encoding="utf-8")
    (book / "_config.yml").write_text(cfg.replace("book/references.bib", "refs.bib"))
    (book / "refs.bib").write_text("@misc{x, title={x}, year={2026}, author={A}}\n")
    shutil.copytree(ROOT / "_vendor", book / "_vendor")
    shutil.copytree(ROOT / "book" / "_static", book / "book" / "_static")
    (book / "_toc.yml").write_text("format: jb-book\nroot: index\nchapters:\n  - file: bad\n")
    (book / "index.md").write_text("# Index\n\n```{bibliography}\n:all:\n```\n")
    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    nb.cells = [nbformat.v4.new_markdown_cell("# Bad"), nbformat.v4.new_code_cell("raise RuntimeError('boom')")]
    nbformat.write(nb, book / "bad.ipynb")
    r = subprocess.run([str(BIN / "jupyter-book"), "build", str(book), "-W", "-n", "--keep-going"],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode != 0
    assert "boom" in r.stdout + r.stderr


def test_the_build_takes_current_stored_outputs_and_executes_the_others(tmp_path):
    """A minimal book with two notebooks whose stored outputs say "stored" where
    executing them prints "executed"; notebooks/executed.json records one of them
    as current (its code and inputs key) and the other with an old code hash."""
    book = tmp_path / "book"
    (book / "notebooks").mkdir(parents=True)
    cfg = (ROOT / "_config.yml").read_text(encoding="utf-8")
    (book / "_config.yml").write_text(cfg.replace("book/references.bib", "refs.bib"))
    (book / "refs.bib").write_text("@misc{x, title={x}, year={2026}, author={A}}\n")
    shutil.copytree(ROOT / "_vendor", book / "_vendor")
    shutil.copytree(ROOT / "book" / "_static", book / "book" / "_static")
    (book / "_toc.yml").write_text("format: jb-book\nroot: index\nchapters:\n"
                                   "  - file: notebooks/taken\n  - file: notebooks/run\n")
    (book / "index.md").write_text("# Index\n\n```{bibliography}\n:all:\n```\n")
    records = {}
    for name in ("taken", "run"):
        nb = nbformat.v4.new_notebook()
        nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
        cell = nbformat.v4.new_code_cell(f"print('executed {name}')")
        cell.outputs = [nbformat.v4.new_output("stream", name="stdout", text=f"stored {name}\n")]
        nb.cells = [nbformat.v4.new_markdown_cell(f"# {name}"), cell]
        path = book / "notebooks" / f"{name}.ipynb"
        nbformat.write(nb, path)
        rec = book_inputs.record({"files": [], "fields": [], "modules": []}, path)
        if name == "run":
            rec["code"] = "0" * 64                      # recorded for other code: not current
        records[f"notebooks/{name}"] = rec
    (book / "notebooks" / "executed.json").write_text(json.dumps(records), encoding="utf-8")
    r = subprocess.run([str(BIN / "jupyter-book"), "build", str(book), "-n", "--keep-going"],
                       capture_output=True, text=True, timeout=1800)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    assert "notebooks/taken: its stored outputs are current" in r.stdout
    html = book / "_build" / "html" / "notebooks"
    assert "stored taken" in (html / "taken.html").read_text(encoding="utf-8")
    run = (html / "run.html").read_text(encoding="utf-8")
    assert "executed run" in run and "stored run" not in run


def _glued(nb, key):
    for cell in nb.cells:
        for out in cell.get("outputs", []):
            if out.get("metadata", {}).get("scrapbook", {}).get("name") == key:
                return next(v for k, v in out["data"].items() if k.endswith("text/plain"))
    raise KeyError(key)


def test_a_changed_parameter_file_changes_the_specification(tmp_path):
    """Execute the specification chapter with a second parameter file."""
    second = tmp_path / "second.yml"
    second.write_text(second_file.text(ROOT), encoding="utf-8")
    runs = {}
    for label, env_file in (("default", None), ("second", second)):
        nb = nbformat.read(ROOT / "notebooks" / "07_specification.ipynb", as_version=4)
        env = dict(os.environ)
        env.pop("DERIVATIONS_PARAMETERS", None)
        if env_file:
            env["DERIVATIONS_PARAMETERS"] = str(env_file)
        old = os.environ.copy()
        os.environ.clear()
        os.environ.update(env)
        try:
            # the second file's first cell searches its envelope and allocates its
            # budget cold, while the other worker and the early tests hold both cores
            # (stop 29's CI passed 600 s in that cell; 80 s here on an idle machine):
            # the limit catches a hang, not a slow machine
            NotebookClient(nb, timeout=1800, kernel_name="python3",
                           resources={"metadata": {"path": str(ROOT / "notebooks")}}).execute()
        finally:
            os.environ.clear()
            os.environ.update(old)
        runs[label] = nb
    assert _glued(runs["second"], "dr_m") == "7408.0" and _glued(runs["default"], "dr_m") == "3704.0"
    assert _glued(runs["second"], "bank_deg") != _glued(runs["default"], "bank_deg")
    # the drift bound does not depend on bank: it doubles with δr exactly
    assert _glued(runs["second"], "spec_gyro.drift") != _glued(runs["default"], "spec_gyro.drift")
    assert _glued(runs["second"], "ratio_gyro.scale_factor") != _glued(runs["default"], "ratio_gyro.scale_factor")
