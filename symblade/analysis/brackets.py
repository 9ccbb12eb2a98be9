"""The Illinois method's bracket update, shared by the stability boundaries
(symblade.analysis.flutter) and the refined Campbell crossings (symblade.analysis.campbell).

The Illinois variant of regula falsi (Dowell and Jarratt 1971): each new point replaces the end
of the bracket whose function value has its sign, and an end kept twice in a row has its value
halved, so that the secant does not creep toward the root from one side only (superlinear
where plain regula falsi is linear).
"""
from __future__ import annotations


def illinois_step(ends: list, values: list, point, value: float, kept: int | None) -> int:
    """Put ``point`` with its function ``value`` in place of the end of the bracket ``ends``
    ([a, b], their ``values`` of opposite signs, both lists changed in place) whose value has
    the sign of ``value``; the other end's value is halved where it was kept at the step before
    too (``kept``: the index of the end kept then, None at the first step).  Returns the index
    of the end kept now."""
    replaced = 0 if (value < 0) == (values[0] < 0) else 1
    ends[replaced], values[replaced] = point, value
    kept_now = 1 - replaced
    if kept == kept_now:
        values[kept_now] *= 0.5
    return kept_now
