"""Reader of a WindIO turbine file's aerodynamic sections (windIO 1.x, YAML): the blade's
``components.blade.outer_shape_bem`` (chord, pitch_axis, airfoil_position) and the top-level
``airfoils`` (relative_thickness, aerodynamic_center, polars[0].c_l / c_d / c_m against the
angle of attack [rad]), as a symblade.Aerodynamics.

Stations: the union of the chord, pitch_axis and airfoil_position grids, at grid * the arc
length of the axis the structural reader (symblade.io.windio) puts the blade on (the
``elastic_properties_mb.six_x_six`` reference axis, or the outer shape's where the file has no
matrices), so that the aerodynamic and structural stations are the same non-dimensional arc
lengths.

Frames: the pitch axis B is WindIO's reference axis, ``pitch_axis`` its chordwise position as a
fraction of the chord from the leading edge, ``aerodynamic_center`` the airfoil's, likewise.
WindIO's y points to the trailing edge and symblade's eta is -y (symblade.io.windio), so the
aerodynamic centre A lies eta_A = (pitch_axis - aerodynamic_center) * chord toward the leading
edge from B, zeta_A = 0 (positive: A ahead of the pitch axis).  The chord follows the
sections' own frames (``Aerodynamics.twist_deg`` None): the structural reader turns them by the
elastic properties' twist, which a file with a different ``outer_shape_bem.twist`` is warned
about.

Thickness and polars: the relative thickness [%] at the stations is linear in the grid between
the airfoil_position points (each label's airfoil's ``relative_thickness`` [-] times 100), as
is the aerodynamic_center.  The polars are one table per airfoil the labels name, sorted by
thickness (symblade.aero.sections interpolates between them in thickness as HAWC2 does: with
the thickness linear between two airfoil positions this is the blend linear in position
between the two airfoils).  Each coefficient's grid must increase and reach -pi and pi to
within ``POLAR_END_GAP_DEG`` (files write +-3.14); the table is closed periodically, the value
at +-180 deg linear across the wrap between its last and first points.  All tables are given on
the union of their angles [deg] (linear between each table's own points).
"""
from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np

from ..errors import SymbladeWarning
from .windio import V1, V2, WindIOFileError, _axis, _Document, _dotted, _finite

SHAPE = ("components", "blade", "outer_shape_bem")
POLAR_END_GAP_DEG = 1.0  # how far a polar's grid may stop short of -180 / 180 deg
COEFFICIENTS = ("c_l", "c_d", "c_m")
TWIST_AGREEMENT_DEG = 1e-6


def _positive_fraction(doc: _Document, keys) -> float:
    value = doc.get(keys)
    if not _finite(value) or not value > 0.0:
        raise doc.error(keys, f"must be a positive number, got {value!r}")
    return float(value)


def _fraction(doc: _Document, keys) -> float:
    value = doc.get(keys)
    if not _finite(value):
        raise doc.error(keys, f"must be a number, got {value!r}")
    return float(value)


def _coefficient(doc: _Document, keys) -> tuple:
    """(angles [deg] strictly inside -180 .. 180, values, value at -180, value at 180) of one
    coefficient's grid/values pair (closed periodically, module docstring)."""
    grid, values = doc.curve(keys)
    if len(grid) < 2:
        raise doc.error((*keys, "grid"), f"needs at least two angles, got {len(grid)}")
    gap = math.radians(POLAR_END_GAP_DEG)
    if grid[0] < -math.pi - 1e-12 or grid[-1] > math.pi + 1e-12 or \
            grid[0] > -math.pi + gap or grid[-1] < math.pi - gap:
        raise doc.error((*keys, "grid"), f"must span -pi .. pi rad (-180 .. 180 deg, to within "
                                         f"{POLAR_END_GAP_DEG:g} deg), got {grid[0]!r} .. "
                                         f"{grid[-1]!r} rad")
    wrapped = np.concatenate([[grid[-1] - 2.0 * math.pi], grid, [grid[0] + 2.0 * math.pi]])
    closed = np.concatenate([[values[-1]], values, [values[0]]])
    low, high = np.interp([-math.pi, math.pi], wrapped, closed)
    inside = (grid > -math.pi) & (grid < math.pi)
    return np.degrees(grid[inside]), values[inside], low, high


def _airfoils(doc: _Document) -> dict:
    """name -> (index in ``airfoils``, the airfoil's mapping)."""
    airfoils = doc.get(("airfoils",))
    if not isinstance(airfoils, list) or not airfoils:
        raise doc.error(("airfoils",), "must be a list of airfoils")
    found = {}
    for k, airfoil in enumerate(airfoils):
        name = doc.get(("airfoils", k, "name"))
        if name in found:
            raise doc.error(("airfoils", k, "name"), f"{name!r} repeats airfoils"
                                                     f"[{found[name][0]}]")
        found[name] = (k, airfoil)
    return found


def _n_blades(doc: _Document):
    keys = ("assembly", "number_of_blades")
    if not doc.has(keys):
        return None
    value = doc.get(keys)
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise doc.error(keys, f"must be a positive integer, got {value!r}")
    return value


def _structural_axis(doc: _Document):
    """The symblade.ReferenceAxis the structural reader uses (module docstring) and the twist
    [deg] (grid, values) it carries."""
    if doc.has(V1):
        keys, grid_keys = (*V1, "reference_axis"), (*V1, "stiff_matrix", "grid")
        twist_grid, twist = doc.curve((*V1, "twist"))
        grid = doc.grid(grid_keys)
    else:
        keys = (*SHAPE, "reference_axis")
        twist_grid, twist = doc.curve((*SHAPE, "twist"))
        grid = twist_grid
    twist = np.degrees(twist)
    return _axis(doc, keys, grid, twist_grid, twist)[1], twist_grid, twist


def read_windio_aerodynamics(path):
    """The symblade.Aerodynamics of a WindIO (1.x) file's blade (module docstring): chord [m],
    aerodynamic centre offsets [m] from the pitch axis, relative thickness [%] at the stations
    along the arc length [m], the airfoils' polars against the angle of attack [deg], the
    number of blades from ``assembly.number_of_blades``.  Missing or malformed fields, a polar
    that does not span -180 .. 180 deg, an airfoil label naming no airfoil are refused with the
    file, line and field."""
    from ..aero.sections import Aerodynamics

    doc = _Document(Path(path))
    if not doc.has(SHAPE):
        hint = " (a windIO 2.x file: its outer_shape is not read)" if doc.has(V2) else ""
        raise WindIOFileError(f"{doc.path}: {_dotted(SHAPE)} is missing{hint}")
    chord_grid = doc.grid((*SHAPE, "chord", "grid"))
    chord_values = doc.numbers((*SHAPE, "chord", "values"), len(chord_grid))
    pitch_grid = doc.grid((*SHAPE, "pitch_axis", "grid"))
    pitch_values = doc.numbers((*SHAPE, "pitch_axis", "values"), len(pitch_grid))
    position_keys = (*SHAPE, "airfoil_position")
    position = doc.grid((*position_keys, "grid"))
    labels = doc.get((*position_keys, "labels"))
    if not isinstance(labels, list) or len(labels) != len(position):
        raise doc.error((*position_keys, "labels"), f"must hold one airfoil name per grid point "
                                                    f"({len(position)}), got {labels!r}")
    airfoils = _airfoils(doc)
    used = {}
    for k, label in enumerate(labels):
        if label not in airfoils:
            raise doc.error((*position_keys, "labels", k), f"{label!r} names no airfoil of "
                                                           f"'airfoils'")
        index = airfoils[label][0]
        if label not in used:
            base = ("airfoils", index)
            used[label] = {
                "thickness": 100.0 * _positive_fraction(doc, (*base, "relative_thickness")),
                "center": _fraction(doc, (*base, "aerodynamic_center")),
                "polar": [_coefficient(doc, (*base, "polars", 0, name))
                          for name in COEFFICIENTS],
                "keys": base,
            }
    tables = sorted(used.items(), key=lambda item: item[1]["thickness"])
    for (name_a, a), (name_b, b) in zip(tables, tables[1:]):
        if a["thickness"] == b["thickness"]:
            raise doc.error((*b["keys"], "relative_thickness"),
                            f"{b['thickness'] / 100:g} of airfoil {name_b!r} repeats airfoil "
                            f"{name_a!r}'s: one polar per thickness")
    angles = np.unique(np.concatenate(
        [[-180.0, 180.0], *[c[0] for _, table in tables for c in table["polar"]]]))

    def on_angles(coefficient):
        inside, values, low, high = coefficient
        return np.interp(angles, np.concatenate([[-180.0], inside, [180.0]]),
                         np.concatenate([[low], values, [high]]))

    lift, drag, moment = (np.array([on_angles(table["polar"][c]) for _, table in tables])
                          for c in range(3))

    axis, twist_grid, twist = _structural_axis(doc)
    if doc.has((*SHAPE, "twist")):
        shape_grid, shape_twist = doc.curve((*SHAPE, "twist"))
        difference = np.max(np.abs(np.degrees(shape_twist)
                                   - np.interp(shape_grid, twist_grid, twist)))
        if difference > TWIST_AGREEMENT_DEG:
            warnings.warn(f"{doc.path}: {_dotted((*SHAPE, 'twist'))} differs from the elastic "
                          f"properties' twist by up to {difference:.3g} deg: the chord follows "
                          f"the sections' frames (the elastic properties' twist)",
                          SymbladeWarning, stacklevel=2)
    grid = np.unique(np.concatenate([chord_grid, pitch_grid, position]))
    chord = np.interp(grid, chord_grid, chord_values)
    pitch_axis = np.interp(grid, pitch_grid, pitch_values)
    thickness = np.interp(grid, position, [used[label]["thickness"] for label in labels])
    center = np.interp(grid, position, [used[label]["center"] for label in labels])
    length = axis.length
    span = np.append(grid[:-1] * length, length)
    offsets = np.column_stack([(pitch_axis - center) * chord, np.zeros_like(chord)])
    bad = np.flatnonzero(chord <= 0.0)
    if bad.size:
        raise doc.error((*SHAPE, "chord", "values"), f"must be positive, got {chord[bad[0]]!r} "
                                                     f"at grid {grid[bad[0]]!r}")
    return Aerodynamics(span=span, chord=chord, aerodynamic_center=offsets,
                        relative_thickness=thickness, angle_deg=angles,
                        polar_thickness=np.array([table["thickness"] for _, table in tables]),
                        lift=lift, drag=drag, moment=moment, n_blades=_n_blades(doc),
                        source=str(doc.path))
