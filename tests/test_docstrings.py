"""The public interface documents itself: every public function of the layers a
user calls (the specification, its verification, the real flights) states its parameters with
their units and what it returns (numpydoc sections), and those modules open
with a short docstring, the long explanations standing in the chapters and
the developer notes.

Read from the sources (no import): a function is public when its name has no
leading underscore and it is defined at the top of its module.
"""
import ast
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
#: the modules whose public functions are the interface a reader calls
MODULES = sorted(p for layer in ("specification", "verification", "flights")
                 for p in (ROOT / "derivations" / layer).glob("*.py") if p.name != "__init__.py")
#: a module docstring longer than this is an essay (it belongs in a chapter)
MODULE_DOC_LINES = 40


def _functions(path: Path):
    tree = ast.parse(path.read_text(encoding="utf-8"))
    return [n for n in tree.body if isinstance(n, ast.FunctionDef) and not n.name.startswith("_")]


def _returns_value(fn: ast.FunctionDef) -> bool:
    """A ``return x`` in the function itself (not in a nested function)."""
    todo = list(fn.body)
    while todo:
        node = todo.pop()
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda, ast.ClassDef)):
            continue
        if isinstance(node, ast.Return) and node.value is not None:
            return True
        todo.extend(ast.iter_child_nodes(node))
    return False


def _yields(fn: ast.FunctionDef) -> bool:
    return any(isinstance(n, (ast.Yield, ast.YieldFrom)) for n in ast.walk(fn))


def _parameters(fn: ast.FunctionDef) -> list:
    a = fn.args
    names = [x.arg for x in a.posonlyargs + a.args + a.kwonlyargs]
    names += [f"*{a.vararg.arg}"] if a.vararg else []
    names += [f"**{a.kwarg.arg}"] if a.kwarg else []
    return names


def _section(doc: str, title: str) -> str | None:
    """The body of a numpydoc section (``title`` underlined by dashes), or None."""
    m = re.search(rf"^{title}\n-{{{len(title)}}}\n(.*?)(?=^\S[^\n]*\n-{{3,}}\n|\Z)", doc, re.M | re.S)
    return m.group(1) if m else None


def problems_of(fn: ast.FunctionDef) -> list:
    """What a public function's docstring lacks (empty: nothing)."""
    doc = ast.get_docstring(fn) or ""
    out = []
    if not doc:
        return ["no docstring"]
    params = _parameters(fn)
    if params:
        body = _section(doc, "Parameters")
        if body is None:
            out.append("no Parameters section")
        else:
            for name in params:
                bare = name.lstrip("*")
                if not re.search(rf"^\*{{0,2}}{re.escape(bare)}\b[^\n]*:", body, re.M) and \
                        not re.search(rf"^(\w+, )*\*{{0,2}}{re.escape(bare)}(, \w+)* :", body, re.M):
                    out.append(f"parameter {name} not described")
    if _yields(fn):
        if _section(doc, "Yields") is None:
            out.append("no Yields section")
    elif _returns_value(fn) and _section(doc, "Returns") is None:
        out.append("no Returns section")
    return out


@pytest.mark.parametrize("path", MODULES, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_every_public_function_states_its_parameters_and_returns(path):
    missing = {fn.name: p for fn in _functions(path) if (p := problems_of(fn))}
    assert not missing, missing


@pytest.mark.parametrize("path", MODULES, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_the_module_docstring_is_short(path):
    doc = ast.get_docstring(ast.parse(path.read_text(encoding="utf-8"))) or ""
    assert doc, "no module docstring"
    assert len(doc.splitlines()) <= MODULE_DOC_LINES, len(doc.splitlines())


def test_the_check_finds_what_is_missing():
    bare = ast.parse('def f(p, key, *, dt=1.0):\n    """One line."""\n    return 1\n').body[0]
    assert problems_of(bare) == ["no Parameters section", "no Returns section"]
    half = ast.parse('def f(p, key):\n    """One line.\n\n    Parameters\n    ----------\n'
                     '    p : Parameters\n        The set.\n    """\n    return 1\n').body[0]
    assert problems_of(half) == ["parameter key not described", "no Returns section"]
    whole = ast.parse('def f(p, key):\n    """One line.\n\n    Parameters\n    ----------\n'
                      '    p : Parameters\n        The set.\n    key : str\n        A row.\n\n'
                      '    Returns\n    -------\n    float\n        The bound [m].\n    """\n'
                      '    return 1\n').body[0]
    assert problems_of(whole) == []
    quiet = ast.parse('def f():\n    """Prints."""\n    print(1)\n').body[0]
    assert problems_of(quiet) == []
