"""The nbval sanitiser (tests/nbval_sanitize.cfg), read as nbval reads it.

Two stored outputs that differ only in the last digits of a float's repr (a
CPU's rounding) compare equal; a change a reader could see (within the first 7
significant digits, or in any number written with 9 digits or fewer) is still a
difference. The pairs of different CPUs are the ones strict nbval reported on an
AVX2 machine against outputs stored on another.
"""
import re
from pathlib import Path

import pytest
from nbval.plugin import get_sanitize_patterns

CFG = Path(__file__).resolve().parent / "nbval_sanitize.cfg"
PATTERNS = get_sanitize_patterns(CFG.read_text(encoding="utf-8"))


def sanitize(text: str) -> str:
    for regex, replace in dict(PATTERNS).items():      # as nbval applies them
        text = re.sub(regex, replace, text)
    return text


@pytest.mark.parametrize("a, b", [
    ("20.809198312001815", "20.809198311517182"),       # after a long strapdown run (06a)
    ("184.03700254712788", "184.03700254796263"),
    ("0.8916354079042104", "0.8916354079042098"),
    ("83.2667350845068", "83.26673508450676"),
    ('"sigma": 0.0564085222546103, "per_unit"', '"sigma": 0.0564085222553145, "per_unit"'),
    ("1.8272690155031837", "1.8272690155028026"),
    ("<0x7f3a2b1c9d80>", "<0x55d0e1f2a3b4>"),
])
def test_cpu_rounding_compares_equal(a, b):
    assert a != b and sanitize(a) == sanitize(b)


@pytest.mark.parametrize("a, b", [
    ("20.809198312001815", "20.809298312001815"),       # the 6th significant digit
    ("0.8916354079042104", "0.8916364079042104"),       # the 7th
    ("184.03700254712788", "184.03800254712788"),
    ("0.0438786, 0.35018, 1.1812", "0.0438787, 0.35018, 1.1812"),   # a table's 6 digits, whole
    ("14486.0 m", "14487.0 m"),
    ("3.14159265 rad", "3.14159266 rad"),                # 9 significant digits are compared whole
    ("1.2345678e-05", "1.2345679e-05"),
])
def test_a_visible_change_is_still_a_difference(a, b):
    assert sanitize(a) != sanitize(b)


def test_short_numbers_and_names_are_untouched():
    for text in ("0.0438786, 0.35018, 1.1812, 14486.0", "3.14e-05", "x1.2345678901", "v2.0.12345678901"):
        assert sanitize(text) == text
