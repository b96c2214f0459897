"""pyins' strapdown loop, compiled once per machine instead of once per process.

pyins integrates the strapdown equations in one Numba function,
``pyins._numba_integrate.integrate``, decorated ``@numba.njit`` without
``cache=True``: every new Python process (a notebook's kernel, a command-line
call, a test worker) compiles it again on its first strapdown run, about 2.5 s
of CPU here. :func:`use_cached_integrate` recompiles the same Python function,
``integrate.py_func``, with ``numba.njit(cache=True)``, and puts the result
where pyins looks it up (``pyins._numba_integrate.integrate`` and
``pyins.strapdown.integrate``). The machine code is Numba's compilation of
the same source with the same options, so every result is bit-for-bit the one
pyins' own decorator gives (tested: tests/test_strapdown.py). Numba keeps the
compiled code in pyins' ``__pycache__`` (or ``NUMBA_CACHE_DIR``), keyed by the
source file and the CPU; a changed pyins recompiles.

Import this module before the first strapdown run (every module here that
runs pyins does, next to its pyins import).
"""
from __future__ import annotations

import numba
import pyins._numba_integrate as _ni
import pyins.strapdown as _sd

__all__ = ["use_cached_integrate", "pyins_integrate"]

#: pyins' own dispatcher (``@numba.njit``, no cache), kept for the equality test
pyins_integrate = getattr(_ni.integrate, "__wrapped_pyins__", _ni.integrate)


def use_cached_integrate():
    """Replace pyins' strapdown dispatcher by the cached compilation of the same
    function (idempotent). Returns the dispatcher now in use."""
    current = _ni.integrate
    if getattr(current, "__wrapped_pyins__", None) is None:
        cached = numba.njit(cache=True)(pyins_integrate.py_func)
        cached.__wrapped_pyins__ = pyins_integrate
        _ni.integrate = cached
        _sd.integrate = cached
        current = cached
    return current


use_cached_integrate()
