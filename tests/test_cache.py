"""The on-disk derivation cache (derivations/common/cache.py)."""
import os
import shutil

import pytest
import sympy as sp

from derivations.common import cache
from derivations.theory import bounds


def _copy_package(tmp_path):
    dst = tmp_path / "derivations"
    dst.mkdir()
    for src in cache.PACKAGE.rglob("*.py"):
        target = dst / src.relative_to(cache.PACKAGE)
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(src, target)
    return dst


def test_a_changed_source_changes_the_key_and_an_output_does_not(tmp_path):
    pkg = _copy_package(tmp_path)
    base = cache.source_hash(pkg)
    assert base == cache.source_hash(cache.PACKAGE)       # the copy hashes as the package
    turn = pkg / "theory" / "turn.py"
    turn.write_text(turn.read_text() + "\nAN_EDIT = 1\n")
    edited = cache.source_hash(pkg)
    assert edited != base
    (pkg / "generated" / "table_bounds.py").write_text("# regenerated\n")
    assert cache.source_hash(pkg) == edited              # the generated module is an output
    (pkg / "simulation" / "new_module.py").write_text("X = 1\n")
    assert cache.source_hash(pkg) != edited              # a new source is a source


def _edit(path, text="\nAN_EDIT = 1\n"):
    path.write_text(path.read_text() + text)


def test_prose_is_not_part_of_the_key_and_code_is(tmp_path):
    """A docstring, a comment or a blank line edited keeps the key of every result
    that depends on the module; a changed literal does not."""
    pkg = _copy_package(tmp_path)

    def key():
        return cache.dependency_hash(("derivations.specification.envelope",), pkg)
    base = key()
    env = pkg / "specification" / "envelope.py"
    text = env.read_text()
    doc_end = text.index('"""', 3)
    env.write_text(text[:doc_end] + "A typo fixed in the essay.\n" + text[doc_end:] + "\n\n# a comment\n")
    assert key() == base
    env.write_text(env.read_text() + "def _later():\n    \"\"\"Says what it does.\"\"\"\n    return 1\n")
    prose = key()
    assert prose != base                                  # a new function is code
    exact = cache.dependency_hash(("derivations.specification.envelope",), pkg, exact=True)
    env.write_text(env.read_text().replace('"""Says what it does."""', '"""Says it better."""'))
    assert key() == prose
    # a notebook's outputs key on the bytes: a page may print the function's source
    assert cache.dependency_hash(("derivations.specification.envelope",), pkg, exact=True) != exact
    env.write_text(env.read_text().replace("return 1\n", "return 2\n"))
    assert key() != prose
    env.write_text(text)
    assert key() == base
    (pkg / "theory" / "turn.py").write_text((pkg / "theory" / "turn.py").read_text() + "\n# a note\n")
    assert key() == base and cache.source_hash(pkg) == cache.source_hash(cache.PACKAGE)
    (pkg / "theory" / "broken.py").write_text("def (:\n")          # keyed on its bytes
    assert cache.source_hash(pkg) != cache.source_hash(cache.PACKAGE)


def test_a_result_is_keyed_on_the_sources_it_depends_on(tmp_path):
    """An edit of a module the result imports (directly, through another module,
    or inside a function) is a new key; an edit elsewhere keeps it."""
    pkg = _copy_package(tmp_path)

    def key(module):
        return cache.dependency_hash((f"derivations.{module}",), pkg)
    envelope, bounds_, budget = key("specification.envelope"), key("theory.bounds"), key("specification.budget")
    assert envelope == cache.dependency_hash(("derivations.specification.envelope",))   # the copy hashes alike
    _edit(pkg / "book" / "display.py")                   # the page's display: no result depends on it
    assert (key("specification.envelope"), key("theory.bounds")) == (envelope, bounds_)
    _edit(pkg / "theory" / "turn.py")                    # bounds imports turn; envelope does not
    assert key("theory.bounds") != bounds_ and key("specification.envelope") == envelope
    _edit(pkg / "simulation" / "trajectories.py")        # imported inside envelope's functions
    assert key("specification.envelope") != envelope
    envelope = key("specification.envelope")
    _edit(pkg / "generated" / "linear_model.py")         # the numeric code the search runs
    assert key("specification.envelope") != envelope
    _edit(pkg / "specification" / "initial_errors.py")   # budget -> initial_errors
    assert key("specification.budget") != budget
    names = [p.relative_to(pkg).as_posix() for p in cache.dependencies(("derivations.specification.envelope",), pkg)]
    assert "specification/params.py" in names and "book/display.py" not in names and "__init__.py" in names


def test_computed_once_then_read_back_recomputed_when_stale_or_corrupt(tmp_path, monkeypatch):
    monkeypatch.setenv(cache.ENV_VAR, str(tmp_path / "c"))
    calls = []

    def derive(n=2):
        calls.append(n)
        return {"expr": sp.Symbol("x") ** n}

    cached = cache.disk_cache(derive)
    first = cached(3)
    assert calls == [3] and first == {"expr": sp.Symbol("x") ** 3}
    files = list((tmp_path / "c").glob("*.pickle"))
    assert len(files) == 1
    assert cached(3) == first and calls == [3]           # from disk, not recomputed
    assert cache.disk_cache(derive)(3) == first and calls == [3]   # a new process would see the same
    cached(4)
    assert calls == [3, 4]                               # other arguments, other entry
    files[0].write_bytes(b"not a pickle")
    assert cached(3) == first and calls == [3, 4, 3]     # corrupt: recomputed and rewritten
    assert cached(3) == first and calls == [3, 4, 3]
    # a change of the sources (the function's dependencies' hash) is a new key
    monkeypatch.setattr(cache, "_module_hash", lambda name: "other sources")
    assert cached(3) == first and calls == [3, 4, 3, 3]
    monkeypatch.setenv(cache.ENV_VAR, "off")
    cached(3)
    assert calls == [3, 4, 3, 3, 3]                      # switched off: always computed


def test_cached_rows_equal_a_fresh_derivation(tmp_path, monkeypatch):
    fresh = bounds.rows.__wrapped__.uncached()           # past lru_cache and the disk
    assert bounds.rows() == fresh
    monkeypatch.setenv(cache.ENV_VAR, str(tmp_path))
    written = bounds.rows.__wrapped__()                  # computes and writes into tmp_path
    assert written == fresh
    assert bounds.rows.__wrapped__() == fresh            # read back from tmp_path
    assert len(list(tmp_path.glob("derivations.theory.bounds.rows-*.pickle"))) == 1
    for key, row in fresh.items():
        assert sp.simplify(written[key].bound["worst"] - row.bound["worst"]) == 0


def test_two_processes_compute_a_result_once(tmp_path):
    """The book's notebooks and the tests run side by side in make test: a
    process that finds another computing the same result waits for it and
    reads it (the function body runs once), and both get the same value."""
    import subprocess
    import sys
    (tmp_path / "slow_result.py").write_text(
        "import os, time\n"
        "from derivations.common.cache import disk_cache\n"
        "@disk_cache\n"
        "def slow(x):\n"
        "    with open(os.environ['COUNTER'], 'a') as f:\n"
        "        f.write('ran\\n')\n"
        "    time.sleep(3)\n"
        "    return [x, os.getpid()]\n", encoding="utf-8")
    env = dict(os.environ, DERIVATIONS_CACHE=str(tmp_path / "c"), COUNTER=str(tmp_path / "ran.txt"),
               PYTHONPATH=os.pathsep.join([str(tmp_path), str(cache.ROOT)]))
    code = "import slow_result; print(slow_result.slow(7))"
    procs = [subprocess.Popen([sys.executable, "-c", code], env=env, stdout=subprocess.PIPE, text=True)
             for _ in range(2)]
    outs = [p.communicate(timeout=120)[0] for p in procs]
    assert [p.returncode for p in procs] == [0, 0]
    assert outs[0] == outs[1]                       # the same pid: one computed, the other read it
    assert (tmp_path / "ran.txt").read_text().splitlines() == ["ran"]
