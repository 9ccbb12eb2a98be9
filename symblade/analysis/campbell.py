"""Campbell diagram crossings: where a tracked branch meets an excitation order nP.

A rotor turning at n [Hz] excites at the harmonics k n (k = 1, 2, ...: "1P", "2P", ...; 3P and 6P
for a three-bladed wind turbine).  A branch f_j(n) of a FanDiagram crosses order k where
g(n) = f_j(n) - k n changes sign (f, n >= 0: where h = f^2 - k^2 n^2 does); between two
neighbouring speeds of the tracked branch (the refined speeds included) f^2 is taken linear in
n^2, Southwell's form f^2 = f_0^2 + S n^2 of a branch stiffened by the rotation, so that h is
linear in x = n^2 and the crossing is

    x* = x_a + (x_b - x_a) h_a / (h_a - h_b),   n* = sqrt(x*),   f* = k n*

(the secant root of h on the bracketing interval): exact on a Southwell branch, second order in
the speed step on any other.  On the paper's blade IV (0 to 7 Hz, against 701 speeds) the
crossings are within 0.64 % on 8 speeds and 0.035 % on 71, where g linear in n would put the
first flap branch's, steepest from rest, 9 % to 20 % and 0.29 % late (docs/campbell.md).  A
speed where g is exactly zero is one crossing.  Speeds of zero frequency or the rest speed n = 0 never cross
an order k >= 1 there (f = k n = 0 would need a rigid mode).
"""
from __future__ import annotations

import csv
import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError

WIND_ORDERS = (3, 6)


@dataclass(frozen=True)
class Crossing:
    """Branch ``branch`` (its label) meets order ``order`` P at ``rotor_speed_hz`` [Hz], at the
    frequency ``frequency_hz`` [Hz] = order * rotor speed."""

    branch: str
    order: int
    rotor_speed_hz: float
    frequency_hz: float

    @property
    def rpm(self) -> float:
        return 60.0 * self.rotor_speed_hz


def _orders(orders) -> tuple:
    try:
        values = tuple(orders)
    except TypeError:
        raise InputError(f"orders must be a sequence of positive integers (e.g. (1, 2, 3)), "
                         f"got {orders!r}") from None
    for k in values:
        if isinstance(k, bool) or not isinstance(k, (int, np.integer)) or k < 1:
            raise InputError(f"excitation orders must be positive integers, got {k!r}")
    return values


def branch_crossings(speeds_hz, frequencies_hz, order: int, branch: str = "") -> list:
    """Crossings of one sampled branch f(n) with the line f = order * n (module docstring)."""
    speeds = np.asarray(speeds_hz, dtype=float)
    values = np.asarray(frequencies_hz, dtype=float)
    if speeds.shape != values.shape or speeds.ndim != 1:
        raise InputError("speeds_hz and frequencies_hz must be 1-D arrays of one shape")
    gap = values - order * speeds
    found = []
    for a in range(len(speeds) - 1):
        ga, gb = gap[a], gap[a + 1]
        if ga == 0.0 and speeds[a] > 0.0:
            found.append(Crossing(branch, int(order), float(speeds[a]), float(values[a])))
        elif ga * gb < 0.0:
            xa, xb = speeds[a] ** 2, speeds[a + 1] ** 2
            ha = values[a] ** 2 - order**2 * xa
            hb = values[a + 1] ** 2 - order**2 * xb
            n = math.sqrt(xa + (xb - xa) * ha / (ha - hb))
            found.append(Crossing(branch, int(order), float(n), float(order * n)))
    if len(speeds) and gap[-1] == 0.0 and speeds[-1] > 0.0:
        found.append(Crossing(branch, int(order), float(speeds[-1]), float(values[-1])))
    return found


def campbell_crossings(fan, orders=WIND_ORDERS) -> list:
    """Every crossing of the fan's tracked branches with the orders, sorted by rotor speed."""
    if not all(hasattr(fan, name) for name in ("labels", "rotor_speeds_hz", "frequencies_hz")):
        raise InputError(f"fan must be a symblade.FanDiagram (symblade.fan_diagram), got "
                         f"{type(fan).__name__}")
    found = []
    for k in _orders(orders):
        for j, label in enumerate(fan.labels):
            found += branch_crossings(fan.rotor_speeds_hz, fan.frequencies_hz[:, j], k, label)
    return sorted(found, key=lambda c: (c.rotor_speed_hz, c.order, c.branch))


def write_crossings_csv(crossings, path) -> None:
    """branch, order, rotor_speed_hz, rpm, frequency_hz per crossing (numbers as ``repr``
    writes them, which reads back exactly)."""
    with open(path, "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(["branch", "order", "rotor_speed_hz", "rpm", "frequency_hz"])
        for c in crossings:
            writer.writerow([c.branch, f"{c.order}P", repr(float(c.rotor_speed_hz)),
                             repr(float(c.rpm)), repr(float(c.frequency_hz))])


def crossings_markdown(crossings) -> str:
    """The crossings as a markdown table (rotor speed in rpm and Hz)."""
    lines = ["| branch | order | rotor speed [rpm] | rotor speed [Hz] | frequency [Hz] |",
             "|---|---|---:|---:|---:|"]
    for c in crossings:
        lines.append(f"| {c.branch} | {c.order}P | {c.rpm:.3f} | {c.rotor_speed_hz:.4f} | "
                     f"{c.frequency_hz:.4f} |")
    return "\n".join(lines)
