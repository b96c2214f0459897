"""Shared infrastructure, below every layer.

cache     the on-disk cache of heavy, deterministic results (the derivation, the
          envelope search, the strapdown verification), keyed by the package's
          sources and the libraries' versions
constants the physical constants (standard gravity and µg, the Earth's rotation rate)
progress  the one progress line a command shows on a terminal while a cold call
          computes (nothing when stderr is piped, in notebooks or tests)

May import: the standard library and SymPy only; no other part of the package.
"""
