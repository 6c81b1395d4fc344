"""A number read back from JSON the editor wrote earlier (its settings, a recovery file), which anyone
may have spoiled since (no Qt)."""
from __future__ import annotations

import math


def finite_number(value) -> float | None:
    """``value`` as a finite float; None for anything else: not a number (text, a bool, null), NaN, an
    infinity, or an integer past a float's range (JSON's integers have no limit: a 1 and 400 zeros, where
    ``math.isfinite`` raises OverflowError)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    try:
        number = float(value)
    except OverflowError:
        return None
    return number if math.isfinite(number) else None
