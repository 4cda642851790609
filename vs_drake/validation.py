"""Argument checks shared by the LeafSystems: each raises ValueError naming the argument."""

from __future__ import annotations

import math

import numpy as np

__all__ = [
    "check_period",
    "check_positive",
    "check_count",
    "check_size",
    "check_axis_vector",
    "check_optional_positive",
]


def check_period(name: str, value) -> float:
    return check_positive(name, value)


def check_positive(name: str, value) -> float:
    """A finite number > 0 (a period, a standard deviation, a scale)."""
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise ValueError(f"{name} must be a finite number, got {value!r}")
    if value <= 0:
        raise ValueError(f"{name} must be > 0, got {value!r}")
    return float(value)


def check_count(name: str, value, *, minimum: int = 0) -> int:
    """An integer >= ``minimum`` (a number of samples)."""
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum}, got {value!r}")
    return int(value)


def check_size(value) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise ValueError(f"size must be an integer >= 1, got {value!r}")
    return value


def check_axis_vector(
    name: str, value, size: int, *, minimum: float | None = None, positive: bool = False
) -> np.ndarray:
    """A scalar (broadcast to every axis) or one finite number per axis."""
    array = np.atleast_1d(np.asarray(value, dtype=float)) if _is_numeric(value) else None
    if array is None or array.ndim != 1 or array.size not in (1, size):
        raise ValueError(f"{name} must be a number or {size} numbers, got {value!r}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be finite, got {value!r}")
    if minimum is not None and np.any(array < minimum):
        raise ValueError(f"{name} must be >= {minimum}, got {value!r}")
    if positive and np.any(array <= 0):
        raise ValueError(f"{name} must be > 0, got {value!r}")
    return np.broadcast_to(array, (size,)).copy()


def check_optional_positive(name: str, value) -> float | None:
    if value is None:
        return None
    return check_period(name, value)


def _is_numeric(value) -> bool:
    try:
        array = np.asarray(value)
    except (TypeError, ValueError):
        return False
    return array.dtype.kind in "iuf" and array.dtype != bool
