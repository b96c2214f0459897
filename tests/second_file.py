"""The second parameter file of the runs that build the specification from another
file (tests/test_book.py, benchmarks/bench_blas_threads.py): the default file with
δr 4 nmi and bank 45° (the envelope's bank and the aided pattern's, which the
file also writes "30 deg"), made by text edits so that every other field and
comment stays the file's. A module of its own, not conftest.py (see
needs_support.py)."""
from pathlib import Path

EDITS = (('delta_r: "2 nmi"', 'delta_r: "4 nmi"'), ('bank: "30 deg"', 'bank: "45 deg"'))


def text(root: Path) -> str:
    """parameters.yml at ``root`` with :data:`EDITS` made; a ValueError when the
    file no longer holds one of them (the second file would be the first)."""
    s = (Path(root) / "parameters.yml").read_text(encoding="utf-8")
    for old, new in EDITS:
        if old not in s:
            raise ValueError(f"parameters.yml no longer holds {old!r}: tests/second_file.py needs new edits")
        s = s.replace(old, new)
    return s
