"""How a number is printed for people: the one rule every report and every analysis's text
uses (the JSON keeps full digits).

* :func:`significant` rounds a value to ``digits`` significant digits (a whole number of
  ``10 ** (digits - 1)`` or more becomes an int, so it prints as digits, not 1.28e+04);
* :func:`printed` writes it as a book does: ``digits`` significant digits, no exponent for
  a large number below 10⁹ (its digits are the rounded ones), a small one as 1.2×10⁻⁵, and
  a minus sign, not a hyphen;
* :func:`book_form` turns a ``%g`` text already written (``1e-09``) into that form.

>>> printed(0.1 + 0.2, 4), printed(1e-12, 4), printed(12825.0, 3), printed(-3.5e-12, 3)
('0.3', '10⁻¹²', '12800', '−3.5×10⁻¹²')
>>> significant(1.7955, 3), significant(12825.0, 3), significant(0.23333, 3)
(1.8, 12800, 0.233)
"""

from __future__ import annotations

import math

_SUPERSCRIPT = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")


def significant(x, digits: int):
    """``x`` rounded to ``digits`` significant digits (NaN, infinities and 0 as they are).

    >>> significant(float("nan"), 3) != significant(float("nan"), 3), significant(-0.0, 3)
    (True, -0.0)
    """
    x = float(x)
    if not math.isfinite(x) or x == 0:
        return x
    v = float(f"{x:.{digits}g}")
    return int(v) if v.is_integer() and abs(v) >= 10 ** (digits - 1) else v


def printed(x: float, digits: int) -> str:
    """A finite float as printed: :func:`book_form` of its ``%.{digits}g`` text."""
    return book_form(f"{float(x):.{digits}g}")


def book_form(text: str) -> str:
    """``%g`` text as a book prints it: ``1e-09`` as 10⁻⁹, ``2.452e+04`` as 24520, and
    ``-`` as a minus sign.

    >>> book_form("1e-09"), book_form("-3.5e-12"), book_form("2.452e+04"), book_form("1.5e+12")
    ('10⁻⁹', '−3.5×10⁻¹²', '24520', '1.5×10¹²')
    """
    if "e" in text:
        mantissa, exponent = text.split("e")
        power = int(exponent)
        if 0 < power < 9:  # a large number reads whole: its digits are the rounded ones
            return book_form(f"{float(text):.0f}")
        scale = "10" + str(power).translate(_SUPERSCRIPT)
        text = scale if mantissa == "1" else ("-" + scale if mantissa == "-1" else f"{mantissa}×{scale}")
    return text.replace("-", "−")
