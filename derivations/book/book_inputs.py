"""Sphinx extension: re-execute a notebook exactly when something it read changed.

The book executes notebooks with myst-nb's ``cache`` mode (jupyter-cache in
``_build/.jupyter_cache``), which keys a notebook on its code cells only, and
Sphinx re-reads a page only when its source file changed. Neither sees the
inputs outside the notebook. This extension adds them:

* while a notebook executes, the kernel records what it read
  (:mod:`derivations.book.reads`: files under the repository, and the fields of
  the parameter set it used);
* a notebook's *inputs key* is a hash of the package's sources it depends on
  (the modules it imported and every module they import,
  :func:`derivations.common.cache.dependencies`; all of ``derivations/`` for a
  record made before modules were recorded), the contents of the files it
  read, and the values (in the parameter file in force now:
  ``DERIVATIONS_PARAMETERS`` or ``parameters.yml``) of the parameter fields it
  read: a comment fixed in ``book/display.py`` re-executes only the pages that
  import it;
* ``_build/.jupyter_cache/book_inputs.json`` keeps, per notebook, what it read
  and the key its cached execution was made with; before Sphinx reads a
  notebook whose key changed (or is unknown), its jupyter-cache record is
  removed, so myst-nb executes it again;
* the Sphinx environment keeps the key each page's doctree was made with;
  ``env-get-outdated`` marks a page outdated when its key changed, so a build
  without ``--all`` re-reads exactly those pages.

A page never shows a number from an old parameter file: a parameter the
notebook read that has a new value changes its key. A notebook whose reads are
unknown (first build, lost manifest) is executed, unless its stored outputs are
current: ``notebooks/executed.json`` (written by ``tools/execute_notebooks.py``,
``make notebooks``, when it executes a notebook in place) records what each
notebook read then, its key and its code. When a notebook's code and key now
are the ones recorded, its stored outputs are what executing it would give,
and the build takes them into jupyter-cache instead of executing it again
(nbval, strict, checks those same outputs against a fresh execution in
``make test``). Paths are kept relative to the repository, so a clone elsewhere
has the same keys.
"""
from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

from sphinx.util import logging

from . import reads

LOG = logging.getLogger(__name__)
MANIFEST = "book_inputs.json"
ROOT = Path(reads.ROOT)
PACKAGE = ROOT / "derivations"
#: the stored outputs' record: per page, what it read when executed in place, its key, its code
EXECUTED = ROOT / "notebooks" / "executed.json"


def _full(path: str) -> Path:
    p = Path(path)
    return p if p.is_absolute() else ROOT / p


def relative(path: str) -> str:
    """``path`` relative to the repository when it is inside it (so keys travel)."""
    full = Path(os.path.realpath(_full(path)))
    try:
        return full.relative_to(ROOT.resolve()).as_posix()
    except ValueError:
        return str(full)


def code_hash(notebook: Path) -> str:
    """sha256 of a notebook's code cells and kernel: what jupyter-cache keys it on."""
    import nbformat
    nb = nbformat.read(str(notebook), as_version=4)
    code = [c.source for c in nb.cells if c.cell_type == "code"]
    kernel = nb.metadata.get("kernelspec", {}).get("name")
    return hashlib.sha256(json.dumps([kernel, code]).encode()).hexdigest()


def package_hash() -> str:
    """sha256 of every source of the package (names and bytes: a page may print a
    function's source, docstring included, so a notebook's outputs key on the bytes
    where the derivation's results key on the code)."""
    h = hashlib.sha256()
    for path in sorted(PACKAGE.rglob("*.py")):
        name = path.relative_to(PACKAGE).as_posix()
        h.update(name.encode() + b"\0" + path.read_bytes() + b"\0")
    return h.hexdigest()


def parameter_files() -> set:
    """The parameter file in force (and the default), real paths: a notebook's
    key counts it by the values read, not by its bytes."""
    from ..specification import params
    files = {os.path.realpath(params.DEFAULT_FILE)}
    if os.environ.get(params.ENV_VAR):
        files.add(os.path.realpath(os.environ[params.ENV_VAR]))
    return files


def _portable(field: str, value):
    """A parameter value as a key holds it: the parameter file's name (``source``)
    relative to the repository, so that a clone elsewhere has the same key."""
    return relative(str(value)) if field == "source" and value else value


def inputs_key(entry: dict, sources: str, parameters, parameters_files: set) -> str:
    """The inputs key of a notebook that read ``entry``'s files, fields and modules:
    ``sources`` the hash of the package's sources it depends on, ``parameters``
    the parameter set in force (or the text of its load error)."""
    h = hashlib.sha256(sources.encode())
    for path in entry["files"]:
        full = _full(path)
        if os.path.realpath(full) not in parameters_files:
            h.update(f"\0{relative(path)}\0{_file_hash(full)}".encode())
    if entry["fields"]:
        values = parameters if isinstance(parameters, str) else [(f, repr(_portable(f, getattr(parameters, f, None))))
                                                                 for f in entry["fields"]]
        h.update(repr(values).encode())
    return h.hexdigest()


def record(entry: dict, notebook: Path) -> dict:
    """The record of a notebook just executed in place (``notebooks/executed.json``):
    what it read (paths relative to the repository), its key now, its code."""
    from ..common import cache
    from ..specification import params
    entry = {"files": sorted(relative(f) for f in entry["files"]), "fields": sorted(entry["fields"]),
             "modules": sorted(entry["modules"])}
    try:
        parameters = params.load()
    except Exception as exc:              # the key then holds the error, as the build's does
        parameters = str(exc)
    sources = cache.dependency_hash(entry["modules"], exact=True) if entry["modules"] else package_hash()
    entry["key"] = inputs_key(entry, sources, parameters, parameter_files())
    entry["code"] = code_hash(notebook)
    return entry


def stored_current(notebook: Path) -> bool:
    """True if ``notebook``'s stored outputs are current: ``notebooks/executed.json``
    holds its record, and its code and inputs key now are the recorded ones (the
    test the book build makes before it takes them instead of executing)."""
    from ..common import cache
    from ..specification import params
    notebook = Path(notebook).resolve()
    try:
        rec = json.loads(EXECUTED.read_text(encoding="utf-8")).get(
            notebook.relative_to(ROOT).with_suffix("").as_posix())
    except (OSError, ValueError):
        return False
    if rec is None or rec.get("code") != code_hash(notebook):
        return False
    try:
        parameters = params.load()
    except Exception as exc:
        parameters = str(exc)
    sources = cache.dependency_hash(rec["modules"], exact=True) if rec.get("modules") else package_hash()
    return inputs_key(rec, sources, parameters, parameter_files()) == rec.get("key")


def _is_notebook(env, docname) -> bool:
    return str(env.doc2path(docname)).endswith(".ipynb")


def _file_hash(path: str) -> str:
    try:
        return hashlib.sha256(Path(path).read_bytes()).hexdigest()
    except OSError:
        return "missing"


class Inputs:
    """The build's view of every notebook's inputs."""

    def __init__(self, app):
        self.app = app
        cache = Path(app.env.mystnb_config.execution_cache_path)
        self.cache_path = cache
        self.manifest_path = cache / MANIFEST
        try:
            self.manifest = json.loads(self.manifest_path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            self.manifest = {}
        self.logs = Path(app.doctreedir) / "book_inputs_reads"
        self.logs.mkdir(parents=True, exist_ok=True)
        self.package_hash = package_hash()
        self._params = None
        self._sources = {}

    def parameters(self):
        """The parameter set in force, or the error text if it does not load."""
        if self._params is None:
            from ..specification import params
            try:
                self._params = params.load()
            except Exception as exc:      # a bad file: every key changes, the page fails clearly
                self._params = f"error: {exc}"
        return self._params

    def key(self, entry: dict | None) -> str | None:
        """The inputs key of a notebook that read ``entry``'s files, fields and modules."""
        if entry is None:
            return None
        modules = entry.get("modules")
        sources = self.sources(tuple(modules)) if modules else self.package_hash
        return inputs_key(entry, sources, self.parameters(), parameter_files())

    def committed(self) -> dict:
        """``notebooks/executed.json``: the stored outputs' records (empty if none)."""
        if getattr(self, "_committed", None) is None:
            try:     # the book's own (the repository's: EXECUTED)
                path = Path(self.app.srcdir) / EXECUTED.relative_to(ROOT)
                self._committed = json.loads(path.read_text(encoding="utf-8"))
            except (OSError, ValueError):
                self._committed = {}
        return self._committed

    def take_stored_outputs(self, docname) -> bool:
        """Put the notebook's stored outputs into jupyter-cache when they are current
        (its code and key now are the ones ``notebooks/executed.json`` recorded); True if so."""
        rec = self.committed().get(docname)
        path = Path(self.app.env.doc2path(docname))
        if rec is None or rec.get("code") != code_hash(path) or self.key(rec) != rec.get("key"):
            return False
        from jupyter_cache import get_cache
        get_cache(str(self.cache_path)).cache_notebook_file(str(path), check_validity=False, overwrite=True)
        self.manifest[docname] = {k: rec[k] for k in ("files", "fields", "modules", "key")}
        LOG.info(f"[book_inputs] {docname}: its stored outputs are current, taken, not executed")
        return True

    def sources(self, modules: tuple) -> str:
        """The hash of the package's sources that ``modules`` depend on (once per build)."""
        if modules not in self._sources:
            from ..common import cache
            self._sources[modules] = cache.dependency_hash(modules, exact=True)
        return self._sources[modules]

    def current(self, docname) -> str | None:
        entry = self.manifest.get(docname)
        return self.key(entry)

    def log_path(self, docname) -> Path:
        return self.logs / (docname.replace("/", "__") + ".reads")

    def forget_execution(self, docname) -> None:
        """Remove the notebook's jupyter-cache record, so myst-nb executes it."""
        import nbformat
        from jupyter_cache import get_cache

        cache = get_cache(str(self.cache_path))
        try:
            nb = nbformat.read(str(self.app.env.doc2path(docname)), as_version=4)
            record = cache.match_cache_notebook(nb)
        except (KeyError, OSError):
            return
        cache.remove_cache(record.pk)
        LOG.info(f"[book_inputs] {docname}: inputs changed, re-executing")

    def save(self) -> None:
        tmp = self.manifest_path.with_suffix(".tmp")
        self.manifest_path.parent.mkdir(parents=True, exist_ok=True)
        tmp.write_text(json.dumps(self.manifest, indent=1, sort_keys=True), encoding="utf-8")
        os.replace(tmp, self.manifest_path)


def _inputs(app) -> Inputs:
    if getattr(app, "_book_inputs", None) is None:
        app._book_inputs = Inputs(app)
    return app._book_inputs


def _env_keys(env) -> dict:
    if not hasattr(env, "book_inputs_keys"):
        env.book_inputs_keys = {}
    return env.book_inputs_keys


def env_get_outdated(app, env, added, changed, removed):
    inputs = _inputs(app)
    keys = _env_keys(env)
    out = []
    for doc in sorted(env.found_docs - added - changed):
        if _is_notebook(env, doc) and keys.get(doc) != inputs.current(doc):
            out.append(doc)
    if out:
        LOG.info(f"[book_inputs] inputs changed: {', '.join(out)}")
    return out


def env_before_read_docs(app, env, docnames):
    inputs = _inputs(app)
    for doc in docnames:
        if not _is_notebook(env, doc):
            continue
        entry = inputs.manifest.get(doc)
        if entry is None or entry.get("key") is None or entry["key"] != inputs.current(doc):
            inputs.forget_execution(doc)
            inputs.take_stored_outputs(doc)


def source_read(app, docname, source):
    if not _is_notebook(app.env, docname):
        os.environ.pop(reads.ENV_VAR, None)
        return
    log = _inputs(app).log_path(docname)
    log.unlink(missing_ok=True)
    os.environ[reads.ENV_VAR] = str(log)    # the kernel myst-nb starts inherits it


def doctree_read(app, doctree):
    env = app.env
    docname = env.docname
    os.environ.pop(reads.ENV_VAR, None)
    if not _is_notebook(env, docname):
        return
    inputs = _inputs(app)
    log = inputs.log_path(docname)
    entry = inputs.manifest.get(docname)
    if log.exists():                         # executed now: what it read
        got = reads.parse(log.read_text(encoding="utf-8"))
        entry = {"files": [relative(f) for f in got["files"]], "fields": got["fields"],
                 "modules": got["modules"]}
    elif entry is None or entry.get("key") != inputs.current(docname):
        # executed without importing derivations (read nothing we track)
        entry = {"files": [], "fields": [], "modules": []}
    entry["key"] = inputs.key(entry)
    inputs.manifest[docname] = entry
    _env_keys(env)[docname] = entry["key"]


def env_purge_doc(app, env, docname):
    _env_keys(env).pop(docname, None)


def build_finished(app, exception):
    inputs = getattr(app, "_book_inputs", None)
    if inputs is not None:
        inputs.save()


def setup(app):
    app.connect("env-get-outdated", env_get_outdated)
    app.connect("env-before-read-docs", env_before_read_docs)
    app.connect("source-read", source_read)
    app.connect("doctree-read", doctree_read)
    app.connect("env-purge-doc", env_purge_doc)
    app.connect("build-finished", build_finished)
    # the kernel's environment variable is per page: read pages one at a time
    return {"version": "1", "parallel_read_safe": False, "parallel_write_safe": True,
            "env_version": 1}
