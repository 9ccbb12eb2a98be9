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
speed where g is exactly zero is one crossing.  Speeds of zero frequency or the rest speed n = 0
never cross an order k >= 1 there (f = k n = 0 would need a rigid mode).  Refined
(refined_crossing), a crossing is solved for: the secant steps go on with solves at each new
speed until the speed is found to a relative tolerance.
"""
from __future__ import annotations

import csv
import math
import warnings
from dataclasses import dataclass

import numpy as np

from ..errors import InputError, SymbladeWarning
from .brackets import illinois_step

WIND_ORDERS = (3, 6)
# refined_crossing: the speed's relative step at which the root is taken as found, and the most
# secant steps (each a solve at the new speed and one at the bracket's lower speed)
REFINE_TOLERANCE = 1e-9
REFINE_ITERATIONS = 30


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


def _h(frequency, x, order):
    """h = f^2 - k^2 x at x = n^2 (module docstring)."""
    return frequency**2 - order**2 * x


def _secant_root(xa, xb, ha, hb):
    """The root x* of h linear in x between (xa, ha) and (xb, hb) (module docstring)."""
    return xa + (xb - xa) * ha / (ha - hb)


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
            n = math.sqrt(_secant_root(xa, xb, _h(values[a], xa, order),
                                       _h(values[a + 1], xb, order)))
            found.append(Crossing(branch, int(order), float(n), float(order * n)))
    if len(speeds) and gap[-1] == 0.0 and speeds[-1] > 0.0:
        found.append(Crossing(branch, int(order), float(speeds[-1]), float(values[-1])))
    return found


def campbell_crossings(fan, orders=WIND_ORDERS, refine: bool = False,
                       tolerance: float = REFINE_TOLERANCE, options=None) -> list:
    """Every crossing of the fan's tracked branches with the orders, sorted by rotor speed.

    ``refine``: each crossing found between two speeds of the fan is then solved for
    (refined_crossing): the speed where the branch, followed from the lower of the two by the
    fan's own tracking, has the frequency order x speed, to ``tolerance`` of the speed, at a few
    solves each with the fan's mesh, modes and state (``options``: the solvers', as for
    symblade.fan_diagram)."""
    if not all(hasattr(fan, name) for name in ("labels", "rotor_speeds_hz", "frequencies_hz")):
        raise InputError(f"fan must be a symblade.FanDiagram (symblade.fan_diagram), got "
                         f"{type(fan).__name__}")
    if not isinstance(refine, bool):
        raise InputError(f"refine must be True or False, got {refine!r}")
    if refine and not all(hasattr(fan, name) for name in ("blade", "results", "columns")):
        raise InputError(f"refine=True solves the fan's blade again: fan must be a "
                         f"symblade.FanDiagram, got {type(fan).__name__}")
    if refine and not (isinstance(tolerance, (int, float)) and not isinstance(tolerance, bool)
                       and 1e-14 <= tolerance < 1e-2):
        raise InputError(f"tolerance must be a relative rotor speed in [1e-14, 1e-2), got "
                         f"{tolerance!r}")
    found = []
    for k in _orders(orders):
        for j, label in enumerate(fan.labels):
            crossings = branch_crossings(fan.rotor_speeds_hz, fan.frequencies_hz[:, j], k, label)
            if refine:
                crossings = [refined_crossing(fan, j, c, tolerance, options) for c in crossings]
            found += crossings
    return sorted(found, key=lambda c: (c.rotor_speed_hz, c.order, c.branch))


def refined_crossing(fan, branch: int, crossing: Crossing, tolerance: float = REFINE_TOLERANCE,
                     options=None) -> Crossing:
    """``crossing`` of the fan's branch (column) ``branch``, solved for: the root of
    h(x) = f(x)^2 - k^2 x (x = n^2, f the branch's frequency at the rotor speed n [Hz], k the
    order) between the two speeds of the fan that bracket it, by the Illinois variant of the
    secant on h in x (exact in one step on a branch of Southwell's form, superlinear on any
    other), until the step is below ``tolerance`` of the speed.  f(n) at a new speed is that of
    the branch followed from the bracket's lower speed by fan_diagram (the fan's mesh, number of
    branches, order, state and MAC threshold; a step with a low MAC halved as the fan would),
    the branch at that speed found as the mode whose shape is the fan's there (MAC, the same
    solve).  A crossing at one of the fan's speeds (g zero there) is returned as it is."""
    from .fan import fan_diagram, modal_assurance

    speeds, values = fan.rotor_speeds_hz, fan.frequencies_hz[:, branch]
    k = crossing.order
    above = np.flatnonzero(speeds > crossing.rotor_speed_hz)
    if not above.size or above[0] == 0 or speeds[above[0] - 1] == crossing.rotor_speed_hz:
        return crossing
    upper = int(above[0])
    lower = upper - 1
    first = fan.results[lower]
    reference = first.vectors[:, [fan.columns[lower][branch]]]
    settings = dict(n_elements=first.n_elements, n_modes=len(fan.labels), order=first.order,
                    mac_threshold=fan.mac_threshold, progress=False, threads=1,
                    options=options, equilibrium=fan.equilibrium_kind)

    x = [speeds[lower] ** 2, speeds[upper] ** 2]
    h = [_h(values[lower], x[0], k), _h(values[upper], x[1], k)]
    n_star = math.nan
    kept = None  # the end the last step kept (brackets.illinois_step)
    for _ in range(REFINE_ITERATIONS):
        x_star = _secant_root(x[0], x[1], h[0], h[1])
        previous, n_star = n_star, math.sqrt(x_star)
        if not speeds[lower] < n_star < speeds[upper]:  # (rounding at the bracket's end)
            n_star = previous
            break
        walk = fan_diagram(fan.blade, [speeds[lower], n_star], **settings)
        start = walk.results[0]
        mac = modal_assurance(reference, start.vectors[:, walk.columns[0]])[0]
        column = int(np.argmax(mac))
        if mac[column] < fan.mac_threshold or walk.rotor_speeds_hz[-1] != n_star:
            return crossing  # (the same solve at the start; a divergence before n_star)
        h_star = _h(float(walk.frequencies_hz[-1, column]), x_star, k)
        if h_star == 0.0 or abs(n_star - previous) <= tolerance * n_star:
            break
        kept = illinois_step(x, h, x_star, h_star, kept)
    else:
        warnings.warn(f"Campbell crossing of {crossing.branch} with {k}P: the speed's step "
                      f"was still above {tolerance:g} of it after {REFINE_ITERATIONS} steps; "
                      "the last speed solved is given", SymbladeWarning, stacklevel=3)
    if not math.isfinite(n_star):
        return crossing
    return Crossing(crossing.branch, k, float(n_star), float(k * n_star))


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
