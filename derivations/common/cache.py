"""The derivation computed once per change of its sources: an on-disk cache.

:func:`disk_cache` wraps a heavy, deterministic function (``bounds.rows``, the envelope
search, the strapdown verification): its result
is pickled under ``.cache/derivations/`` at the repository root (or the
folder named by ``DERIVATIONS_CACHE``; ``DERIVATIONS_CACHE=off`` disables the
cache), in a file whose name is a hash of

* the function's name and arguments (``sympy.srepr``),
* the code of the source files the function can depend on: its module and
  every module of the package it imports, directly or through another, at the
  top of a file or inside a function (read from the sources,
  :func:`dependencies`), with the packages' ``__init__`` files on the way (a
  generated module it imports included: that is the code it runs); the code is
  the file's syntax tree without its docstrings (:func:`code_of`), so prose,
  comments and layout are not part of the key,
* SymPy's, NumPy's, pyins' and Python's versions.

So an edit of the code of a module the result depends on (or a SymPy upgrade)
gives a new key and the next call re-derives, while an edit elsewhere (any
line of ``book/display.py`` for the envelope search), or of a docstring or a
comment anywhere, keeps it (a notebook's stored outputs are keyed on the bytes:
:mod:`derivations.book.book_inputs`, as a page may print a function's source); the notebooks, the
command line and the tests share the same files. A missing, unreadable or corrupt file is recomputed and rewritten
(written to a temporary name, then renamed, so a reader never sees half a
file). A function of the parameters takes them as an argument (a frozen
:class:`~derivations.specification.params.Parameters`, with its ``source`` file name blanked
by the caller, so the key is the values, not the file).
"""
from __future__ import annotations

import ast
import contextlib
import functools
import hashlib
import os
import pickle
import sys
import tempfile
from pathlib import Path

import sympy as sp

PACKAGE = Path(__file__).resolve().parents[1]
ROOT = PACKAGE.parent
ENV_VAR = "DERIVATIONS_CACHE"
#: outputs of the derivation, not inputs: editing them cannot change a result
#: (paths relative to the package; ``codegen --check`` keeps them equal to the derivation)
NOT_SOURCES = frozenset({"generated/table_bounds.py", "generated/linear_model.py",
                         "generated/random_variance.py"})


def cache_dir() -> Path | None:
    """Where the pickles go; None when the cache is switched off."""
    value = os.environ.get(ENV_VAR, "").strip()
    if value.lower() in ("off", "0", "no", "false"):
        return None
    return Path(value) if value else ROOT / ".cache" / "derivations"


def source_files(package: Path = PACKAGE) -> list[Path]:
    """The package's sources that feed the key (every subpackage), sorted."""
    package = Path(package)
    return sorted(p for p in package.rglob("*.py")
                  if p.relative_to(package).as_posix() not in NOT_SOURCES)


@functools.lru_cache(maxsize=1024)
def _code(source: bytes, filename: str) -> bytes:
    tree = ast.parse(source, filename=filename)
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            body = node.body
            if (body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant)
                    and isinstance(body[0].value.value, str)):
                node.body = body[1:] or [ast.Pass()]
    return ast.dump(tree, include_attributes=False).encode()


def code_of(path: Path) -> bytes:
    """The code of the source file ``path`` as a key holds it: its syntax tree
    (no comments, no layout, no line numbers) with every module, class and
    function docstring dropped. Two files that differ only in prose have the
    same code; a changed statement, name or literal changes it. A file that
    does not parse keys on its bytes (it cannot run either)."""
    source = Path(path).read_bytes()
    try:
        return _code(source, str(path))
    except (SyntaxError, ValueError):
        return source


def source_hash(package: Path = PACKAGE) -> str:
    """sha256 of the sources (names and code, :func:`code_of`), SymPy's and
    Python's versions."""
    h = hashlib.sha256(_versions())
    for path in source_files(package):
        name = path.relative_to(package).as_posix()
        h.update(name.encode() + b"\0" + code_of(path) + b"\0")
    return h.hexdigest()


@functools.lru_cache(maxsize=None)
def _package_hash() -> str:
    return source_hash(PACKAGE)


def _module_file(name: str, package: Path = PACKAGE) -> Path | None:
    """The file of the package's module ``name`` (dotted, from ``derivations``), or None."""
    parts = name.split(".")
    if parts[0] != package.name:
        return None
    base = package.joinpath(*parts[1:])
    for path in (base.with_suffix(".py"), base / "__init__.py"):
        if path.is_file():
            return path
    return None


def _imported(path: Path, name: str, package: Path = PACKAGE) -> set:
    """The package's modules that ``path`` (module ``name``) imports anywhere in it."""
    here = name if path.name == "__init__.py" else name.rpartition(".")[0]
    return {m for m in _imports(path.read_bytes(), str(path), here)
            if _module_file(m, package) is not None}


@functools.lru_cache(maxsize=512)
def _imports(source: bytes, filename: str, here: str) -> frozenset:
    """Every module name an import of ``source`` names (``here``: its package, for
    the relative ones). Keyed on the source itself: each file of a process's
    dependency hashes is parsed once (every cached function of a module asks
    its module's dependencies; they share most files)."""
    out = set()
    for node in ast.walk(ast.parse(source, filename=filename)):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = here.split(".")
                base = base[:len(base) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            out.add(mod)
            out.update(f"{mod}.{a.name}" for a in node.names)    # a submodule, or a name in mod
    return frozenset(out)


def dependencies(names, package: Path = PACKAGE) -> list:
    """The source files of the modules ``names`` and of every package module they
    import, transitively, with each module's packages (their ``__init__``), sorted.
    A generated module a function imports is one of its sources (it is the numeric
    code the function runs; the derivation that printed it is not imported)."""
    seen, todo = set(), [n for n in names if _module_file(n, package) is not None]
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        seen.add(name)
        parts = name.split(".")
        todo.extend(".".join(parts[:i]) for i in range(1, len(parts)))
        if name != package.name:    # the root's one import is the book build's read
            # recorder (book.reads, when DERIVATIONS_READS_LOG is set): no result depends on it
            todo.extend(_imported(_module_file(name, package), name, package) - seen)
    return sorted({_module_file(n, package) for n in seen})


def _versions() -> bytes:
    import numpy
    try:
        from importlib.metadata import version
        pyins = version("python-ins")
    except Exception:                     # pragma: no cover - pyins not installed
        pyins = "?"
    return (f"sympy {sp.__version__}; numpy {numpy.__version__}; pyins {pyins}; "
            f"python {sys.version_info[:2]}\0").encode()


def dependency_hash(names, package: Path = PACKAGE, exact: bool = False) -> str:
    """sha256 of :func:`dependencies` (names and code, :func:`code_of`; with ``exact``
    their bytes: a page that shows a function's source shows its docstring too) and
    the libraries' versions."""
    h = hashlib.sha256(_versions())
    for path in dependencies(tuple(names), package):
        body = path.read_bytes() if exact else code_of(path)
        h.update(path.relative_to(package).as_posix().encode() + b"\0" + body + b"\0")
    return h.hexdigest()


@functools.lru_cache(maxsize=None)
def _module_hash(name: str) -> str:
    """The sources key of a function of module ``name``: its dependencies' hash, or
    the whole package's for a function defined outside it."""
    if _module_file(name) is None:
        return _package_hash()
    return dependency_hash((name,))


def _key(fn, args, kwargs, sources: str) -> str:
    def show(v):
        return sp.srepr(v) if isinstance(v, sp.Basic) else repr(v)
    text = "\0".join([fn.__module__, fn.__qualname__, sources,
                      *map(show, args), *(f"{k}={show(v)}" for k, v in sorted(kwargs.items()))])
    return hashlib.sha256(text.encode()).hexdigest()[:32]


def disk_cache(fn):
    """Decorator: the result of ``fn(*args)`` from disk when the sources are unchanged."""
    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        folder = cache_dir()
        if folder is None:
            return fn(*args, **kwargs)
        sources = _module_hash(fn.__module__)
        path = folder / f"{fn.__module__}.{fn.__qualname__}-{_key(fn, args, kwargs, sources)}.pickle"
        found, value = _load(path)
        if found:
            return value
        # another process computing the same result (the book's notebooks and the
        # tests run side by side in make test): wait for it and read its result
        with _computing(folder, path):
            found, value = _load(path)
            if found:
                return value
            value = fn(*args, **kwargs)
            try:
                fd, tmp = tempfile.mkstemp(dir=folder, suffix=".tmp")
                with os.fdopen(fd, "wb") as f:
                    pickle.dump(value, f, protocol=pickle.HIGHEST_PROTOCOL)
                os.replace(tmp, path)
            except OSError:    # a read-only checkout still works, uncached
                pass
        return value

    wrapper.uncached = fn
    return wrapper


def _load(path: Path):
    """(True, value) from the pickle at ``path``; (False, None) when it is missing,
    unreadable, corrupt, or from another SymPy."""
    try:
        with open(path, "rb") as f:
            return True, pickle.load(f)
    except Exception:
        return False, None


@contextlib.contextmanager
def _computing(folder: Path, path: Path):
    """An exclusive lock on ``path``'s result while this process computes it
    (``fcntl.flock`` on a ``.lock`` file beside it; released when the process
    ends, however it ends). A nested cached call locks its own result, and the
    results form a DAG (a computation never needs itself), so two processes
    cannot wait for each other. Without a writable folder, no lock."""
    try:
        import fcntl
        folder.mkdir(parents=True, exist_ok=True)
        handle = open(path.with_suffix(".lock"), "a")
    except (ImportError, OSError):
        yield
        return
    with handle:
        fcntl.flock(handle, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)
