"""Small statistics over per-clip results."""
from __future__ import annotations


def mean(values) -> float | None:
    """The mean of the values that are not None, or None if there are none."""
    v = [x for x in values if x is not None]
    return sum(v) / len(v) if v else None
