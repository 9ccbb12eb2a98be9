"""Reader of WindIO turbine ontology files (YAML): the blade's 6x6 section matrices, its reference
axis and twist.

Two layouts, told from the file's content:

* windIO 1.x, ``components.blade.elastic_properties_mb.six_x_six`` (windIO's
  IEAontology_schema.yaml, definitions/beam/six_x_six): ``reference_axis`` (x, y, z, each a
  grid/values pair), ``twist`` (grid, values [rad]), ``stiff_matrix`` and ``inertia_matrix``
  (grid, values: per grid point the 21 upper-triangle entries of the 6x6 matrix row by row);
* windIO 2.x, ``components.blade.structure.elastic_properties``: ``stiffness_matrix`` (grid and one
  list per entry K11, K12, ..., K66) and ``inertia_matrix`` (grid, mass, cm_x, cm_y, i_edge,
  i_flap, i_plr, i_cp), with the axis at ``components.blade.reference_axis`` and the twist
  [deg] at ``components.blade.outer_shape.twist`` (windIO's converter v1p0_v2p0.py: K_ij from the
  21 values, mass = M11, cm_x = M26 / m, cm_y = -M16 / m, i_edge = M44, i_flap = M55,
  i_plr = M66, i_cp = -M45, the mass matrix being BeamDyn's rigid-slice form).

Numbers are YAML numbers; a string that YAML 1.2 reads as a number (``1e9``, which PyYAML's
YAML 1.1 leaves a string) is read as that number.

Frames and signs: the axis coordinates are in the blade root frame "with z aligned with the
pitch axis, x pointing towards the suction sides of the airfoils (standard prebend will be
negative) and y pointing to the trailing edge (standard sweep will be positive)" (schema:
axis_coordinates), and the matrices are given at the reference axis in the same, twisted, local
frame and order as BeamDyn's (shear x, shear y, extension, bending about x, about y, torsion):
the IEA 15 MW WindIO six_x_six values are its BeamDyn blade file's matrices digit for digit
(tests/test_matrix_readers.py).  They are mapped as in symblade.io.beamdyn: symblade's
(x, eta, zeta) = (z, -y, x), and the axis points likewise (symblade.io.section_matrices,
iec_reference_axis).  The twist is a rotation about -z (IEC), so symblade's twist is -twist: the
IEA 15 MW c2_def of HAWC2 has the opposite sign of the WindIO twist, and its half-chord points
lie (0.5 - pitch_axis) chord from the WindIO axis along the chord turned by symblade's twist
(tests/test_curved_readers.py).

The blade: a symblade.ReferenceAxis through every point of the reference axis (the union of the
x, y, z grids), with the twist there; the sections at the stations grid * the axis' arc length,
taking the grid as the non-dimensional arc length as BeamDyn takes its eta (the BeamDyn file
WISDEM writes from the same ontology has eta = grid, tests/test_matrix_readers.py; windIO 1.x
defines a grid only as "along a beam expressed non-dimensional from 0 to 1", grid_nd).  The IEA
15 MW file's axis has z = 117 m * grid exactly, so its points' own arc lengths differ from
grid * length by up to 7.6 cm at mid-span (0.07 % of the length).  The sections' twist moves from
their pitch onto the axis (``StationSections.on_axis``): at every station the section frame is
the one the straight reading gives, turned with the axis' tangent.  ``WindIOBlade.sections`` keeps the sections as the straight
reading gives them.

hub_radius defaults to half of ``components.hub.diameter``, precone_deg to the cone of
``components.hub.cone_angle`` (rad in 1.x, deg in 2.x; "defined positive for both upwind and
downwind rotors", schema): it tilts the blades away from the tower, upwind (symblade's -z, as z
is the suction side, downwind) for ``assembly.rotor_orientation`` Upwind (the schema's default),
so precone_deg = -cone_angle there and +cone_angle for a downwind rotor.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import InputError, InputFileError
from .beamdyn import BEAMDYN_FROM_SYMBLADE
from .section_matrices import (StationSections, UPPER_NAMES, from_upper_triangle,
                               iec_reference_axis, matrix_section, not_positive_definite,
                               relabelled)
from .text import given_numbers, read_text

V1 = ("components", "blade", "elastic_properties_mb", "six_x_six")
V2 = ("components", "blade", "structure", "elastic_properties")
INERTIA_FIELDS = ("mass", "cm_x", "cm_y", "i_edge", "i_flap", "i_plr", "i_cp")
YAML12_FLOAT = re.compile(r"[-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?\Z")

# what a 6 x 6 section matrix of a station holds
TRIANGLE = "the upper triangle of a 6 x 6 matrix, row by row: K11, K12, ..., K16, K22, ..., K66"



def _finite(value) -> bool:
    """A finite YAML number: an int or a float, not a bool, not an integer past the range of
    double precision."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return False
    try:
        return math.isfinite(value)
    except OverflowError:
        return False

class WindIOFileError(InputFileError):
    """A WindIO file symblade cannot read."""


@dataclass(frozen=True)
class WindIOBlade:
    """The blade of a WindIO file: ``blade`` (symblade.Blade along the curved reference axis,
    ``blade.axis``), its ``sections`` as the file gives them
    (symblade.io.section_matrices.StationSections: in their twisted frames, pitch_deg = -twist),
    the ``reference_axis`` as written at the stations (n x 3 array of x, y, z [m], WindIO's blade
    root frame) and the ``twist_deg`` at the stations; ``version`` "1" or "2" (the layout
    read); ``path`` the file."""

    blade: object
    sections: StationSections
    reference_axis: np.ndarray
    twist_deg: tuple
    version: str
    path: str | None = None

    def aerodynamics(self):
        """The blade's symblade.Aerodynamics from the same file
        (symblade.io.windio_aero.read_windio_aerodynamics)."""
        from .windio_aero import read_windio_aerodynamics

        if self.path is None:
            raise InputError("WindIOBlade.aerodynamics: the blade was not read from a file")
        return read_windio_aerodynamics(self.path)


def _dotted(keys) -> str:
    return ".".join(f"[{k}]" if isinstance(k, int) else str(k) for k in keys).replace(".[", "[")


class _Document:
    """A loaded YAML document that names file, yaml path and line in its errors."""

    def __init__(self, path: Path):
        import yaml

        self.path = path
        text = read_text(path, WindIOFileError, "WindIO file")
        loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
        try:
            self.data = yaml.load(text, Loader=loader)
        except yaml.YAMLError as error:
            mark = getattr(error, "problem_mark", None)
            where = f"{path}:{mark.line + 1}" if mark is not None else str(path)
            raise WindIOFileError(f"{where}: not valid YAML ({getattr(error, 'problem', error)})") \
                from None
        self.text = text
        self._root = None

    def _line(self, keys):
        """The line of the yaml node at ``keys`` (or of its nearest existing parent)."""
        import yaml

        if self._root is None:
            try:
                self._root = yaml.compose(self.text,
                                          Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))
            except yaml.YAMLError:
                return None
        node = self._root
        for key in keys:
            if isinstance(node, yaml.MappingNode):
                found = [v for k, v in node.value if getattr(k, "value", None) == key]
                if not found:
                    break
                node = found[0]
            elif isinstance(node, yaml.SequenceNode) and isinstance(key, int) and \
                    key < len(node.value):
                node = node.value[key]
            else:
                break
        return node.start_mark.line + 1

    def error(self, keys, message) -> WindIOFileError:
        line = self._line(keys)
        where = f"{self.path}:{line}" if line else str(self.path)
        return WindIOFileError(f"{where}: {_dotted(keys)} {message}")

    def has(self, keys) -> bool:
        node = self.data
        for key in keys:
            if not isinstance(node, dict) or key not in node:
                return False
            node = node[key]
        return True

    def get(self, keys):
        node = self.data
        for depth, key in enumerate(keys):
            if isinstance(key, int):
                if not isinstance(node, list) or key >= len(node):
                    raise self.error(keys[:depth], f"must be a list of at least {key + 1} items")
            elif not isinstance(node, dict):
                raise self.error(keys[:depth], "must be a mapping")
            elif key not in node:
                raise self.error(keys, "is missing")
            node = node[key]
        return node

    def numbers(self, keys, length=None, what="one per grid point") -> np.ndarray:
        values = self.get(keys)
        if not isinstance(values, list):
            raise self.error(keys, f"must be a list of numbers, got {values!r}")
        if length is not None and len(values) != length:
            raise self.error(keys, f"must hold {length} numbers ({what}), got {len(values)}")
        out = np.zeros(len(values))
        for i, value in enumerate(values):
            if isinstance(value, str) and YAML12_FLOAT.match(value.strip()):
                value = float(value)  # YAML 1.2 reads 1e9 as a number, PyYAML (YAML 1.1) not
            if not _finite(value):
                raise self.error((*keys, i), f"must be a finite number, got {value!r}")
            out[i] = value
        return out

    def grid(self, keys) -> np.ndarray:
        grid = self.numbers(keys)
        if len(grid) < 2:
            raise self.error(keys, f"needs at least two points, got {len(grid)}")
        if grid[0] != 0.0 or grid[-1] != 1.0:
            raise self.error(keys, f"must run from 0 (root) to 1 (tip), got {grid[0]!r} .. "
                                   f"{grid[-1]!r}")
        step = np.flatnonzero(np.diff(grid) <= 0)
        if step.size:
            raise self.error((*keys, int(step[0]) + 1), f"must increase, got "
                                                        f"{grid[step[0] + 1]!r} after {grid[step[0]]!r}")
        return grid

    def curve(self, keys) -> tuple:
        """(grid, values) of a grid/values pair."""
        grid = self.numbers((*keys, "grid"))
        values = self.numbers((*keys, "values"), len(grid))
        if len(grid) < 1 or np.any(np.diff(grid) <= 0):
            raise self.error((*keys, "grid"), "must increase")
        return grid, values


def _matrices_v1(doc: _Document, base) -> tuple:
    grid = doc.grid((*base, "stiff_matrix", "grid"))
    inertia_grid = doc.grid((*base, "inertia_matrix", "grid"))
    if len(inertia_grid) != len(grid) or np.any(inertia_grid != grid):
        raise doc.error((*base, "inertia_matrix", "grid"), "must be the grid of stiff_matrix")
    out = []
    for name in ("stiff_matrix", "inertia_matrix"):
        keys = (*base, name, "values")
        rows = doc.get(keys)
        if not isinstance(rows, list) or len(rows) != len(grid):
            raise doc.error(keys, f"must hold one list of 21 numbers per grid point "
                                  f"({len(grid)}), got {len(rows) if isinstance(rows, list) else rows!r}")
        out.append([from_upper_triangle(doc.numbers((*keys, i), 21, TRIANGLE))
                    for i in range(len(grid))])
    keys = [((*base, "stiff_matrix", "values", i), (*base, "inertia_matrix", "values", i))
            for i in range(len(grid))]
    return grid, out[0], out[1], keys


def _matrices_v2(doc: _Document, base) -> tuple:
    grid = doc.grid((*base, "stiffness_matrix", "grid"))
    inertia_grid = doc.grid((*base, "inertia_matrix", "grid"))
    if len(inertia_grid) != len(grid) or np.any(inertia_grid != grid):
        raise doc.error((*base, "inertia_matrix", "grid"), "must be the grid of stiffness_matrix")
    entries = np.array([doc.numbers((*base, "stiffness_matrix", name), len(grid))
                        for name in UPPER_NAMES])
    fields = {name: doc.numbers((*base, "inertia_matrix", name), len(grid))
              for name in INERTIA_FIELDS}
    stiffness, mass = [], []
    for i in range(len(grid)):
        stiffness.append(from_upper_triangle(entries[:, i]))
        m, x, y = fields["mass"][i], fields["cm_x"][i], fields["cm_y"][i]
        # BeamDyn's mass matrix (its Users Guide, blade input file; windIO's converter)
        matrix = np.diag([m, m, m, fields["i_edge"][i], fields["i_flap"][i], fields["i_plr"][i]])
        matrix[0, 5] = matrix[5, 0] = -m * y
        matrix[1, 5] = matrix[5, 1] = m * x
        matrix[2, 3] = matrix[3, 2] = m * y
        matrix[2, 4] = matrix[4, 2] = -m * x
        matrix[3, 4] = matrix[4, 3] = -fields["i_cp"][i]
        mass.append(matrix)
    keys = [((*base, "stiffness_matrix"), (*base, "inertia_matrix")) for _ in range(len(grid))]
    return grid, stiffness, mass, keys


def _axis(doc: _Document, keys, grid, twist_grid, twist_deg) -> tuple:
    """(x, y, z at the grid points (n x 3) [m], the symblade.ReferenceAxis through every point
    the file gives (the union of the x, y, z grids; each coordinate linear between its own
    points) with the twist interpolated there)."""
    curves = [doc.curve((*keys, name)) for name in ("x", "y", "z")]
    fine = np.unique(np.concatenate([c[0] for c in curves]))
    fine = fine[(fine >= 0.0) & (fine <= 1.0)]
    points = np.column_stack([np.interp(fine, g, v) for g, v in curves])
    if not np.any(np.linalg.norm(np.diff(points, axis=0), axis=1) > 0):
        raise doc.error(keys, "must have a positive length (its points all coincide)")
    try:
        axis = iec_reference_axis(points, np.interp(fine, twist_grid, twist_deg))
    except InputError as error:
        raise doc.error(keys, f"is not a reference axis: {error}") from None
    at_grid = np.column_stack([np.interp(grid, g, v) for g, v in curves])
    return at_grid, axis


def read_windio_sections(path) -> tuple:
    """(StationSections, reference axis at the stations (n x 3) [m], twist [deg] at the
    stations, version) of a WindIO file (module docstring): the sections in their twisted frames
    (pitch_deg = -twist) at grid * the axis' arc length."""
    table, axis, reference_axis, twist, version = _sections(_Document(Path(path)))
    return table, axis, twist, version


def _sections(doc: _Document) -> tuple:
    """(StationSections, the grid points' x, y, z, the symblade.ReferenceAxis, twist [deg] at the
    grid, version)."""
    path = doc.path
    if doc.has(V2):
        version, base = "2", V2
        grid, stiffness, mass, keys = _matrices_v2(doc, base)
        axis_keys = ("components", "blade", "reference_axis")
        twist_grid, twist = doc.curve(("components", "blade", "outer_shape", "twist"))
    elif doc.has(V1):
        version, base = "1", V1
        grid, stiffness, mass, keys = _matrices_v1(doc, base)
        axis_keys = (*base, "reference_axis")
        twist_grid, twist = doc.curve((*base, "twist"))
        twist = np.degrees(twist)
    else:
        raise WindIOFileError(f"{path}: no blade section matrices: neither {_dotted(V1)} "
                              f"(windIO 1.x) nor {_dotted(V2)} (windIO 2.x)")
    at_grid, reference_axis = _axis(doc, axis_keys, grid, twist_grid, twist)
    twist_deg = np.interp(grid, twist_grid, twist)
    sections, sources = [], []
    for i, (k, m) in enumerate(zip(stiffness, mass)):
        for name, matrix, where in (("stiffness", k, keys[i][0]), ("inertia", m, keys[i][1])):
            point = f"at grid point {i} ({float(grid[i])!r})"
            # symmetric by construction (WindIO lists upper triangles)
            reason = not_positive_definite(matrix)
            if reason:
                raise doc.error(where, f"must give a positive definite {name} matrix {point}: "
                                       f"{reason}")
        line = doc._line(keys[i][0])
        source = f"{path}:{line}: {_dotted(keys[i][0])}" if line else \
            f"{path}: {_dotted(keys[i][0])}"
        sections.append(matrix_section(relabelled(k, BEAMDYN_FROM_SYMBLADE),
                                       relabelled(m, BEAMDYN_FROM_SYMBLADE), -twist_deg[i],
                                       source, WindIOFileError))
        sources.append(source)
    length = reference_axis.length
    stations = tuple(float(g * length) for g in grid[:-1]) + (length,)
    return (StationSections(stations, tuple(sections), tuple(sources)), at_grid, reference_axis,
            tuple(float(t) for t in twist_deg), version)


def _hub(doc: _Document, version: str, hub_radius, precone_deg):
    hub = ("components", "hub")
    if hub_radius is None:
        hub_radius = 0.0
        if doc.has((*hub, "diameter")):
            diameter = doc.get((*hub, "diameter"))
            if not _finite(diameter) or not diameter >= 0:
                raise doc.error((*hub, "diameter"), f"must be a non-negative number, got "
                                                    f"{diameter!r}")
            hub_radius = diameter / 2
    if precone_deg is None:
        precone_deg = 0.0
        if doc.has((*hub, "cone_angle")):
            cone = doc.get((*hub, "cone_angle"))
            if not _finite(cone):
                raise doc.error((*hub, "cone_angle"), f"must be a number, got {cone!r}")
            cone = math.degrees(cone) if version == "1" else cone
            if not abs(cone) <= 90.0:  # (named here: the blade's precone_deg is derived)
                raise doc.error((*hub, "cone_angle"), f"must lie within +-90 deg, got "
                                                      f"{cone!r} deg")
            orientation = doc.get(("assembly", "rotor_orientation")) \
                if doc.has(("assembly", "rotor_orientation")) else "Upwind"
            if str(orientation).lower() not in ("upwind", "downwind"):
                raise doc.error(("assembly", "rotor_orientation"), f"must be Upwind or Downwind, "
                                                                  f"got {orientation!r}")
            precone_deg = -cone if str(orientation).lower() == "upwind" else cone
    return float(hub_radius), float(precone_deg)


def read_windio(path, hub_radius: float | None = None,
                precone_deg: float | None = None) -> WindIOBlade:
    """The blade of a WindIO file along its curved reference axis, with the twist on the axis
    (module docstring); ``hub_radius`` [m] and ``precone_deg`` [deg] default to the file's hub."""
    given_numbers(path, hub_radius=hub_radius, precone_deg=precone_deg)
    doc = _Document(Path(path))
    table, at_grid, axis, twist, version = _sections(doc)
    hub, cone = _hub(doc, version, hub_radius, precone_deg)
    curved = table.on_axis(axis)
    blade = curved.blade(WindIOFileError, str(doc.path), axis=axis, hub_radius=hub,
                         precone_deg=cone)
    return WindIOBlade(blade, table, at_grid, twist, version, str(doc.path))
