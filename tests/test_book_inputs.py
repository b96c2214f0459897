"""When the book build takes a notebook's stored outputs instead of executing it.

``notebooks/executed.json`` records, per notebook executed in place, what it
read, its inputs key and its code (derivations/book/book_inputs.py). The build
takes the stored outputs only when the code and the key now are the recorded
ones; these tests change each in turn.
"""
from __future__ import annotations

import json

import nbformat

from derivations.book import book_inputs as BI
from derivations.specification import params


def _notebook(tmp_path, code="x = 1", text="# A page"):
    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    nb.cells = [nbformat.v4.new_markdown_cell(text), nbformat.v4.new_code_cell(code)]
    path = tmp_path / "page.ipynb"
    nbformat.write(nb, path)
    return path


def test_the_code_hash_follows_the_code_not_the_prose(tmp_path):
    base = BI.code_hash(_notebook(tmp_path))
    assert BI.code_hash(_notebook(tmp_path, text="# Another title")) == base
    assert BI.code_hash(_notebook(tmp_path, code="x = 2")) != base


def test_a_record_travels_and_its_key_follows_what_was_read(tmp_path, monkeypatch):
    path = _notebook(tmp_path)
    read = {"files": [str(BI.ROOT / "products.yml")], "fields": ["outage"],
            "modules": ["derivations.specification.spec"]}
    rec = BI.record(read, path)
    assert rec["files"] == ["products.yml"]                 # relative: a clone elsewhere has the same key
    assert rec["code"] == BI.code_hash(path)
    again = BI.record(read, path)
    assert again["key"] == rec["key"]
    p = params.load()
    from derivations.common import cache
    sources = cache.dependency_hash(rec["modules"], exact=True)
    files = BI.parameter_files()
    assert BI.inputs_key(rec, sources, p, files) == rec["key"]
    # a field it read with another value is another key; a field it did not read is not
    assert BI.inputs_key(rec, sources, p.with_overrides(outage=p.outage + 60), files) != rec["key"]
    assert BI.inputs_key(rec, sources, p.with_overrides(bank=p.bank / 2), files) == rec["key"]
    # another source of a module it depends on is another key
    assert BI.inputs_key(rec, sources + "x", p, files) != rec["key"]


def test_every_stored_record_names_a_notebook_of_the_book():
    if not BI.EXECUTED.exists():
        return
    records = json.loads(BI.EXECUTED.read_text(encoding="utf-8"))
    for doc, rec in records.items():
        assert (BI.ROOT / f"{doc}.ipynb").exists(), doc
        assert set(rec) == {"files", "fields", "modules", "key", "code"}
        assert not any(f.startswith("/") for f in rec["files"]), (doc, rec["files"])


def test_the_key_does_not_hold_where_the_clone_is(tmp_path, monkeypatch):
    """The parameter set's file name (its ``source`` field, which repr(P) reads) is
    held relative to the repository: a clone in another folder has the same key."""
    import dataclasses
    rec = {"files": [], "fields": ["outage", "source"], "modules": []}
    p = params.load()
    here = BI.inputs_key(rec, "s", p, set())
    clone = tmp_path / "clone"
    clone.mkdir()
    monkeypatch.setattr(BI, "ROOT", clone)
    there = dataclasses.replace(p, source=str(clone / "parameters.yml"))
    assert BI.inputs_key(rec, "s", there, set()) == here
    other = dataclasses.replace(p, source=str(clone / "other.yml"))
    assert BI.inputs_key(rec, "s", other, set()) != here


def test_stored_current_is_false_after_a_change_of_code_or_of_a_field_read(tmp_path, monkeypatch):
    """``make stale-notebooks`` executes what stored_current calls stale: a notebook
    with no record, one whose code changed, one whose field read now has another value."""
    monkeypatch.setattr(BI, "ROOT", tmp_path)
    monkeypatch.setattr(BI, "EXECUTED", tmp_path / "executed.json")
    path = _notebook(tmp_path)
    assert not BI.stored_current(path)                       # no record
    read = {"files": [], "fields": ["outage"], "modules": ["derivations.specification.spec"]}
    BI.EXECUTED.write_text(json.dumps({"page": BI.record(read, path)}), encoding="utf-8")
    assert BI.stored_current(path)
    p = params.load()
    monkeypatch.setattr(params, "load", lambda *a, **k: p.with_overrides(outage=p.outage + 60))
    assert not BI.stored_current(path)                       # the field it read changed
    monkeypatch.undo()
    monkeypatch.setattr(BI, "ROOT", tmp_path)
    monkeypatch.setattr(BI, "EXECUTED", tmp_path / "executed.json")
    assert BI.stored_current(path)
    _notebook(tmp_path, code="x = 2")
    assert not BI.stored_current(path)                       # its code changed
