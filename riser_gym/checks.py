"""The validation helpers for numbers and flags: a clear ``ValueError`` that names the parameter
and its allowed range (bools are refused as numbers, NaN and inf as finite ones)."""

from __future__ import annotations

import math
from numbers import Integral, Real

import numpy as np

__all__ = ["check_boolean", "check_integer", "check_number"]


def check_boolean(name: str, value) -> bool:
    """``value`` as a ``bool``, if it is one (numpy's included; not 0, 1 or a string)."""
    if not isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{name} must be True or False, got {value!r}")
    return bool(value)


def check_integer(name: str, value, minimum: int | None = None, maximum: int | None = None) -> int:
    """``value`` as an ``int``, if it is an integer in ``[minimum, maximum]`` (either end may be
    absent)."""
    ok = not isinstance(value, bool) and isinstance(value, Integral)
    if ok and minimum is not None:
        ok = value >= minimum
    if ok and maximum is not None:
        ok = value <= maximum
    if not ok:
        if minimum is not None and maximum is not None:
            allowed = f"an integer in [{minimum}, {maximum}]"
        elif minimum is not None:
            allowed = f"an integer >= {minimum}"
        elif maximum is not None:
            allowed = f"an integer <= {maximum}"
        else:
            allowed = "an integer"
        raise ValueError(f"{name} must be {allowed}, got {_short(value)}")
    return int(value)


def _short(value) -> str:
    """``repr(value)``, cut to a readable length (a 10**30 or a long list stays one short line)."""
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def check_number(
    name: str,
    value,
    low: float | None = None,
    high: float | None = None,
    *,
    low_open: bool = False,
    high_open: bool = False,
) -> float:
    """``value`` as a ``float``, if it is a finite real number in the range given: ``[low, high]``,
    with ``low_open`` / ``high_open`` excluding an end (either end may be absent)."""
    ok = not isinstance(value, bool) and isinstance(value, Real) and math.isfinite(value)
    if ok and low is not None:
        ok = value > low if low_open else value >= low
    if ok and high is not None:
        ok = value < high if high_open else value <= high
    if not ok:
        if low is not None and high is not None:
            allowed = f"a finite number in {'(' if low_open else '['}{low:g}, {high:g}{')' if high_open else ']'}"
        elif low is not None:
            allowed = f"a finite number {'>' if low_open else '>='} {low:g}"
        elif high is not None:
            allowed = f"a finite number {'<' if high_open else '<='} {high:g}"
        else:
            allowed = "a finite number"
        raise ValueError(f"{name} must be {allowed}, got {_short(value)}")
    return float(value)
