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
        allowed = _range("an integer", minimum, maximum, str)
        raise ValueError(f"{name} must be {allowed}, got {_short(value)}")
    return int(value)


def _range(kind: str, low, high, show, low_open: bool = False, high_open: bool = False) -> str:
    """What a check allows, for its message: ``kind`` and the range ``[low, high]`` (either end may
    be absent; ``low_open`` / ``high_open`` exclude it), each end written by ``show``."""
    if low is not None and high is not None:
        return f"{kind} in {'(' if low_open else '['}{show(low)}, {show(high)}{')' if high_open else ']'}"
    if low is not None:
        return f"{kind} {'>' if low_open else '>='} {show(low)}"
    if high is not None:
        return f"{kind} {'<' if high_open else '<='} {show(high)}"
    return kind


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
        allowed = _range("a finite number", low, high, "{:g}".format, low_open, high_open)
        raise ValueError(f"{name} must be {allowed}, got {_short(value)}")
    return float(value)
