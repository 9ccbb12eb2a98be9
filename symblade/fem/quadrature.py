"""Element matrices of span-varying blades by Gauss quadrature of the generated station kernels.

``L sum_q w_q B(xi_q)^T D(xi_q) B(xi_q)`` with the section linearly interpolated between the
blade's stations at every quadrature point (symblade.theory.element.station_density_matrices,
generated as ``density_matrices``; the generated ``element_quadrature`` loops over the elements
and points).  The pre-stress at each point comes from the centrifugal load integrated from the
tip: over the outboard elements and, by a nested Gauss rule, over the rest of the own element.
Six points integrate a uniform element exactly (polynomial degree 11 >= 8), so a uniform blade
gives the closed-form kernels' matrices to round-off (tested).
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np

from ..kernel_cache import njit
from . import kernels, sections
from .span_table import SpanTable

POINTS, WEIGHTS = np.polynomial.legendre.leggauss(6)
POINTS, WEIGHTS = 0.5 * (POINTS + 1.0), 0.5 * WEIGHTS  # on [0, 1]


def interpolate_sections(stations: np.ndarray, values, x: np.ndarray) -> dict:
    """{kernel argument: values at span positions x}: the table's values (a SpanTable, or a
    dict of columns at ``stations``) linear between the stations, as kernel constants
    (symblade.fem.sections.to_kernel)."""
    return sections.to_kernel(span_table(stations, values).at(x))


def span_table(stations: np.ndarray, values) -> SpanTable:
    """``values`` as a SpanTable (itself if it is one)."""
    return values if isinstance(values, SpanTable) else SpanTable(stations, values)


def _shear_centers(sections: dict) -> np.ndarray:
    """(n, 3) position offsets (0, y_S, z_S) of the shear centre in the blade frame."""
    c, s = np.cos(sections["pitch"]), np.sin(sections["pitch"])
    eta, zeta = sections["eta_S"], sections["zeta_S"]
    return np.column_stack([np.zeros(len(eta)), eta * c - zeta * s, eta * s + zeta * c])


def element_shape_values(order: int, points: np.ndarray, length: float) -> np.ndarray:
    """(points, fields, element dofs): the field vector g = B q of an element of ``length`` at
    its local points xi in [0, 1], by the generated ``shape_functions_order{order}`` run as
    Python: a few polynomials at a handful of points, which would cost a first solve more to
    compile (about a second) than to evaluate (half a millisecond; kept per element size, so a
    repeated solve pays a copy).  Python's ``xi**3`` rounds once where the compiled product
    rounds twice: the values agree with the compiled kernel's to rounding."""
    station = kernels.station_module()
    shape_functions = getattr(station, f"shape_functions_order{order}")
    return _shape_values(getattr(shape_functions, "py_func", shape_functions), station.N_FIELDS,
                         kernels.element_module(order).N_DOFS, tuple(map(float, points)),
                         float(length)).copy()


@lru_cache(maxsize=64)
def _shape_values(shape_functions, n_fields: int, n_dofs: int, points: tuple,
                  length: float) -> np.ndarray:
    values = np.zeros((len(points), n_fields, n_dofs))
    for q, xi in enumerate(points):
        shape_functions(xi, length, values[q])
    return values


def cutting_forces_at(stations, values, hub_radius, length, x_points, tip=None) -> np.ndarray:
    """(len(x), 6) resultants per Omega^2 at span positions x, moments about S(x); ``values``:
    the sections' kernel arguments at the stations (by name); ``tip``: the resultants at the
    tip (a tip body's load), zero by default.

    Carried from the free tip inwards between consecutive evaluation points and station
    breakpoints (where the sections' slopes jump), each interval by six-point Gauss:
    ``F(a) = F(b) + int_a^b f`` and ``M(a) = M(b) + (P(b) - P(a)) x F(b) + int_a^b ((P(s) - P(a))
    x f + m) ds``, with P the shear-centre point and m the load's moment density about it.
    """
    inner = stations[(stations > 0.0) & (stations < length)]
    knots = np.unique(np.concatenate([x_points, inner, [0.0, length]]))[::-1]  # tip first
    b, a = knots[:-1, None], knots[1:, None]
    s = a + POINTS * (b - a)  # (intervals, points): the Gauss points of each interval [a, b]
    sections = interpolate_sections(stations, values, np.concatenate([knots, s.ravel()]))
    shear = _shear_centers(sections)
    points = {name: column[knots.size:] for name, column in sections.items()}
    points["radius"] = hub_radius + s.ravel()
    columns = kernels.declarations().LOAD_PARAMETERS
    loads = np.empty((s.size, 6))
    kernels.station_module().centrifugal_load_batch(kernels.table(columns, points, s.size), loads)
    tip = np.zeros(6) if tip is None else np.ascontiguousarray(tip, dtype=float)
    resultants = np.empty((knots.size, 6))
    _carry_from_tip(knots, shear[:knots.size], s, shear[knots.size:].reshape(*s.shape, 3),
                    loads.reshape(*s.shape, 6), WEIGHTS, tip, resultants)
    return resultants[::-1][np.searchsorted(knots[::-1], x_points)]


@njit(cache=True)
def _carry_from_tip(knots, knot_shear, points, point_shear, loads, weights, tip, out):
    """out[i] = resultants at knots[i] (descending) by the recursion of cutting_forces_at, with
    the shear-centre offsets (0, y_S, z_S) and centrifugal loads at the knots and Gauss points.
    A compiled loop that calls no generated kernel, so Numba's cache cannot keep a stale one;
    written in scalar loops (no array expressions), which compile several times faster."""
    force, moment, arm, cross = np.empty(3), np.empty(3), np.empty(3), np.empty(3)
    for c in range(3):
        force[c], moment[c] = tip[c], tip[3 + c]
    for c in range(6):
        out[0, c] = tip[c]
    for i in range(knots.size - 1):
        b, a = knots[i], knots[i + 1]
        for c in range(3):  # P(b) - P(a)
            arm[c] = knot_shear[i, c] - knot_shear[i + 1, c]
        arm[0] = b - a
        _cross(arm, force, cross)
        for c in range(3):
            moment[c] += cross[c]
        for r in range(weights.size):
            weight = weights[r] * (b - a)
            load = loads[i, r]
            for c in range(3):  # P(s) - P(a)
                arm[c] = point_shear[i, r, c] - knot_shear[i + 1, c]
            arm[0] = points[i, r] - a
            _cross(arm, load, cross)
            for c in range(3):
                moment[c] += (cross[c] + load[3 + c]) * weight
                force[c] += load[c] * weight
        for c in range(3):
            out[i + 1, c], out[i + 1, 3 + c] = force[c], moment[c]


@njit(cache=True)
def _cross(a, b, out):
    """out = a x b of the first three entries, term for term as numpy.cross (so bit-identical to
    it)."""
    out[0] = a[1] * b[2] - a[2] * b[1]
    out[1] = a[2] * b[0] - a[0] * b[2]
    out[2] = a[0] * b[1] - a[1] * b[0]


def twist_rate(stations, values, x) -> np.ndarray:
    """The pre-twist rate d pitch / dx [rad/m] at span positions x (constant between stations,
    where the pitch is linear).  It enters the helical-fibre terms only, through the pre-twist
    moments (zero where the sections do not give them: symblade.fem.sections)."""
    return span_table(stations, values).slopes("pitch", x)


def element_matrices(stations, values, hub_radius, length, n_elements, order, tip=None,
                     transform=None, size=None, outputs=None) -> np.ndarray:
    """(n_elements, outputs, n, n) element matrices of a span-varying blade; ``values``: the
    sections' values at the stations, by name (symblade.fem.sections.table_values);
    ``transform``: a function of the kernel constants at the quadrature points (by name)
    returning the ones to integrate (the damping's scaled stiffness, symblade.fem.damping);
    ``size``, ``outputs``: only the leading size x size block of each, of the outputs named
    (kernels.leading_blocks)."""
    module = kernels.station_module()
    n_dofs = kernels.element_module(order).N_DOFS
    h = length / n_elements
    shape_values = element_shape_values(order, POINTS, h)
    x = ((np.arange(n_elements)[:, None] + POINTS[None, :]) * h).ravel()
    forces = cutting_forces_at(stations, values, hub_radius, length, x, tip)
    points = interpolate_sections(stations, values, x)
    points.update(radius=hub_radius + x, twist_rate=twist_rate(stations, values, x),
                  **dict(zip(RESULTANTS, forces.T)))
    points.update(sections.steady_strain_values(points, forces))
    if transform is not None:
        points = transform(points)
    columns = kernels.declarations().STATION_PARAMETERS
    parameters = kernels.table(columns, points, x.size).reshape(n_elements, POINTS.size, -1)
    return kernels.leading_blocks(lambda first, stop, out: module.element_quadrature(
        parameters[first:stop], WEIGHTS, shape_values, h, out), n_elements, n_dofs, size,
        outputs)


# the cutting forces at a station, per Omega^2, as the station kernels name them
RESULTANTS = ("N_x", "Q_y", "Q_z", "M_x", "M_y", "M_z")
