"""Blade files in TOML (SI units, angles in degrees).

```toml
[blade]
length = 8.0          # m
hub_radius = 0.0      # m, the root's distance from the rotor axis
precone_deg = 0.0     # optional

[blade.axis]          # optional: a curved, twisted reference axis (symblade.ReferenceAxis)
points = [[0, 0, 0], [4, 0, -0.05], [8, 0, -0.2]]   # (x, y, z) [m], the first the root
twist_deg = [10, 4, 0]                               # optional, about the tangent
                      # blade.length may then be left out: the axis' arc length

[section]             # the constants of symblade.Section (every declared one) ...
mass_per_length = 27.96
EA = 7.173e8
# ... EI_flap, EI_lag, GJ, mass_inertia_flap, mass_inertia_lag
center_of_gravity = [0.2, 0.1]   # (eta, zeta) from the pitch axis, m; optional
neutral_axis = [-0.2, -0.1]
shear_center = [0.1, -0.2]
pitch_deg = 15.0

[section.rectangle]   # ... or a solid rectangle instead of the constants it computes
chord = 0.20
thickness = 0.05
young = 71.73e9
shear = 26.90e9
density = 2796.0
torsion_coefficient = 0.843

[root]                # optional: clamped (the default), a hinge or springs (symblade.Root)
kind = "hinge"        # "clamped" | "hinge" | "springs"
flap = true           # hinge: flap, lag (booleans), flap_spring, lag_spring [N m/rad]
flap_spring = 0.0     # springs: axial, lag, flap [N/m], torsion, lag_rotation, flap_rotation
                      # [N m/rad]; a direction left out is clamped

[damping]             # optional: structural damping (symblade.Damping, HAWC2's order)
mass = [0.0, 0.0, 0.0]                # Mx My Mz [1/s] (equal: alpha M)
stiffness = [1.53e-3, 2.55e-3, 3.3e-4]  # Kx Ky Kz [s]: chordwise, flapwise bending, torsion

[tip_mass]            # optional: symblade.TipMass
mass = 5.0            # kg
center = [0.0, 0.05, 0.0]             # (axial, eta, zeta) from the tip's pitch axis, m
inertia = [0, 0, 0, 0, 0, 0]          # Ixx, Iyy, Izz, Ixy, Ixz, Iyz about its centre, kg m^2
physical = true       # optional; false: independent nodal inertias (as BModes takes them)
```
A span-varying blade (a ``symblade.SectionTable``, every constant linear between stations) gives
its sections as an array of tables, one ``[[section.stations]]`` per station, root to tip, each
with ``x`` [m from the root] and the section keys (or its own ``[section.stations.rectangle]``):

```toml
[blade]
length = 8.0

[section]                 # keys here hold at every station (here: the offsets)
center_of_gravity = [0.2, 0.1]

[[section.stations]]
x = 0.0                   # m from the root: the first station is the root (0) ...
mass_per_length = 30.0
EA = 7.5e8
EI_flap = 1.6e5
EI_lag = 2.5e6
GJ = 1.4e5
mass_inertia_flap = 0.0012
mass_inertia_lag = 0.021
pitch_deg = 12.0

[[section.stations]]
x = 8.0                   # ... the last the tip (blade.length); x increases
mass_per_length = 25.0
EA = 6.9e8
EI_flap = 1.4e5
EI_lag = 2.3e6
GJ = 1.2e5
mass_inertia_flap = 0.0010
mass_inertia_lag = 0.019
pitch_deg = 0.0
```

A key given in ``[section]`` beside the stations holds at every station and may not be repeated
at one; a ``[section.rectangle]`` there gives every station the same rectangle (a pre-twisted
strip when only ``pitch_deg`` varies).  An optional constant left out at a station takes its
default there; one whose default is None (not modelled) must be given at every station or at
none.

The section keys are the declared section constants (symblade/theory/parameters.py): a constant
added to the theory is a key here too.  Values must be numbers (or arrays of numbers), not
strings or booleans.  Errors name the file, the key (``section.stations[2].EA``) and the value.
``blade_toml(blade)`` writes a blade as such a file; reading it back gives the same blade.
"""
from __future__ import annotations

import math
import numbers
import sys
from importlib import resources
from pathlib import Path

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib

from ..errors import InputError, InputFileError
from .text import read_text
from ..fem import kernels
from dataclasses import fields

from ..fem.axis import ReferenceAxis
from ..fem.damping import Damping
from ..fem.blade import RECTANGLE_FIELDS, Blade, Root, Section, SectionTable, TipMass

# The largest finite double: a TOML number beyond it (an integer of 309 digits or more) is none.
_LARGEST = sys.float_info.max
RECTANGLE = ("chord", "thickness", "young", "shear", "density", "torsion_coefficient")
ROOT_KINDS = {"clamped": (), "hinge": ("flap", "lag", "flap_spring", "lag_spring"),
              "springs": ("axial", "lag", "flap", "torsion", "lag_rotation", "flap_rotation")}


def section_keys() -> tuple:
    """(required, optional) keys of [section]: the declared section constants."""
    constants = kernels.declarations().SECTION_CONSTANTS
    return (tuple(c["name"] for c in constants if c["default"] is None),
            tuple(c["name"] for c in constants if c["default"] is not None))


class BladeFileError(InputFileError):
    """A blade TOML file symblade cannot read."""


def _table(data: dict, key: str, path) -> dict:
    value = data.get(key)
    if not isinstance(value, dict):
        raise BladeFileError(f"{path}: missing table [{key}]")
    return value


def _unknown(table: dict, allowed, where: str, path):
    extra = sorted(set(table) - set(allowed))
    if extra:
        raise BladeFileError(f"{path}: unknown key {where}.{extra[0]} (allowed: {', '.join(allowed)})")


def _section(table: dict, path, where: str = "section") -> Section:
    """The Section of a table of section keys (or a ``rectangle`` sub-table and the others)."""
    required, optional = section_keys()
    table = dict(table)
    rectangle = table.pop("rectangle", None)
    _unknown(table, required + optional, where, path)
    try:
        if rectangle is None:
            missing = [k for k in required if k not in table]
            if missing:
                raise BladeFileError(f"{path}: missing key {where}.{missing[0]} "
                                     f"(or give [{where}.rectangle])")
            return Section(**table)
        if not isinstance(rectangle, dict):
            raise BladeFileError(f"{path}: {where}.rectangle must be a table")
        _unknown(rectangle, RECTANGLE, f"{where}.rectangle", path)
        given = [k for k in RECTANGLE_FIELDS if k in table]
        if given:
            raise BladeFileError(f"{path}: {where}.{given[0]} and [{where}.rectangle] are "
                                 "exclusive")
        missing = [k for k in RECTANGLE if k not in rectangle]
        if missing:
            raise BladeFileError(f"{path}: missing key {where}.rectangle.{missing[0]}")
        return Section.rectangle(**{k: rectangle[k] for k in RECTANGLE}, **table)
    except InputFileError:
        raise
    except (InputError, ValueError, TypeError) as error:  # the validation names the field
        raise BladeFileError(f"{path}: {where}: {error}") from None


def _none_default(constant: dict) -> bool:
    """An optional constant whose default, None, means 'not modelled'."""
    default = constant["default"]
    return default is not None and all(v is None for v in default)


def _section_table(table: dict, length, path) -> SectionTable:
    """The SectionTable of ``[[section.stations]]`` (and the keys common to every station)."""
    common = dict(table)
    stations = common.pop("stations")
    if not isinstance(stations, list) or not all(isinstance(t, dict) for t in stations):
        raise BladeFileError(f"{path}: section.stations must be an array of tables, one "
                             "[[section.stations]] per station")
    if len(stations) < 2:
        raise BladeFileError(f"{path}: section.stations needs at least two stations (root and "
                             f"tip), got {len(stations)}")
    positions, sections = [], []
    for k, station in enumerate(stations):
        where = f"section.stations[{k}]"
        station = dict(station)
        if "x" not in station:
            raise BladeFileError(f"{path}: missing key {where}.x (m from the root)")
        x = station.pop("x")
        if isinstance(x, bool) or not isinstance(x, numbers.Real) or not abs(x) <= _LARGEST:
            raise BladeFileError(f"{path}: {where}.x must be a number [m from the root], got "
                                 f"{x!r}")
        if positions and not x > positions[-1]:
            raise BladeFileError(f"{path}: {where}.x must increase along the span: {x!r} after "
                                 f"section.stations[{k - 1}].x = {positions[-1]!r}")
        twice = sorted(set(station) & set(common))
        if twice:
            raise BladeFileError(f"{path}: {where}.{twice[0]} is also given in [section] for "
                                 "every station; give it in one place")
        if "rectangle" in common and any(key in station for key in RECTANGLE_FIELDS):
            key = next(key for key in RECTANGLE_FIELDS if key in station)
            raise BladeFileError(f"{path}: {where}.{key} and [section.rectangle] are exclusive")
        positions.append(float(x))
        sections.append(_section({**common, **station}, path, where))
    if positions[0] != 0.0:
        raise BladeFileError(f"{path}: section.stations[0].x must be 0 (the root), got "
                             f"{positions[0]!r}")
    if isinstance(length, numbers.Real) and not isinstance(length, bool) and \
            abs(length) <= _LARGEST and abs(positions[-1] - length) > 1e-9 * abs(length):
        raise BladeFileError(f"{path}: section.stations[{len(positions) - 1}].x = "
                             f"{positions[-1]!r} must be the tip, blade.length = {length!r}")
    for constant in kernels.declarations().SECTION_CONSTANTS:
        if _none_default(constant) and constant["name"] not in common:
            given = [k for k, t in enumerate(stations) if constant["name"] in t]
            if given and len(given) != len(stations):
                missing = next(k for k in range(len(stations)) if k not in given)
                raise BladeFileError(
                    f"{path}: section.stations[{missing}].{constant['name']} is missing but "
                    f"given at section.stations[{given[0]}]; give it at every station or at "
                    f"none (left out: {constant['description']})")
    return SectionTable(tuple(positions), tuple(sections))


def _root(table: dict, path) -> Root:
    kind = table.get("kind")
    if kind not in ROOT_KINDS:
        raise BladeFileError(f"{path}: root.kind must be one of {', '.join(ROOT_KINDS)}, got "
                             f"{kind!r}")
    values = {k: v for k, v in table.items() if k != "kind"}
    _unknown(values, ROOT_KINDS[kind], "root", path)
    if kind == "clamped":
        return Root.clamped()
    if kind == "hinge":
        return Root.hinge(**values)
    return Root.springs(**{k: values.get(k, math.inf) for k in ROOT_KINDS["springs"]})


def blade_from_mapping(data: dict, path="<blade>") -> Blade:
    _unknown(data, ("blade", "section", "root", "tip_mass", "damping"), "", path)
    geometry = _table(data, "blade", path)
    _unknown(geometry, ("length", "hub_radius", "precone_deg", "axis"), "blade", path)
    if "length" not in geometry and "axis" not in geometry:
        raise BladeFileError(f"{path}: missing key blade.length")
    try:
        axis = None
        if "axis" in geometry:
            axis_table = _table(geometry, "axis", path)
            _unknown(axis_table, ("points", "twist_deg"), "blade.axis", path)
            if "points" not in axis_table:
                raise BladeFileError(f"{path}: missing key blade.axis.points")
            axis = ReferenceAxis(axis_table["points"], axis_table.get("twist_deg"))
        length = geometry["length"] if "length" in geometry else axis.length
        section_table = _table(data, "section", path)
        section = (_section_table(section_table, length, path)
                   if "stations" in section_table else _section(section_table, path))
        root = _root(_table(data, "root", path), path) if "root" in data else Root.clamped()
        tip = None
        if "tip_mass" in data:
            tip_table = _table(data, "tip_mass", path)
            _unknown(tip_table, ("mass", "center", "inertia", "physical"), "tip_mass", path)
            tip = TipMass(**tip_table)
        damping = None
        if "damping" in data:
            damping_table = _table(data, "damping", path)
            _unknown(damping_table, ("mass", "stiffness"), "damping", path)
            damping = Damping.hawc2(**damping_table)
        return Blade(length=length, section=section,
                     hub_radius=geometry.get("hub_radius", 0.0),
                     precone_deg=geometry.get("precone_deg", 0.0), root=root, tip_mass=tip,
                     axis=axis, damping=damping)
    except InputFileError:
        raise
    except (InputError, ValueError, TypeError) as error:  # the validation names the field
        raise BladeFileError(f"{path}: {error}") from None


def read_blade(path) -> Blade:
    """Read a blade file; errors name the file, the key and the problem."""
    path = Path(path)
    text = read_text(path, BladeFileError, "blade file (TOML)")
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise BladeFileError(f"{path}: not valid TOML ({error})") from None
    return blade_from_mapping(data, path)


def _toml_value(value) -> str:
    """A number or a tuple of numbers as TOML, exactly (repr is the shortest exact decimal)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, tuple):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    number = float(value)
    if math.isinf(number):
        return "inf" if number > 0 else "-inf"
    return repr(number)


def _section_lines(section: Section) -> list:
    return [f"{f.name} = {_toml_value(getattr(section, f.name))}" for f in fields(Section)
            if getattr(section, f.name) is not None]


def blade_toml(blade: Blade) -> str:
    """The blade as a blade file (TOML): ``read_blade`` of the text gives the same blade.  Blade
    files hold classic sections (symblade.Section); a section given by its 6x6 matrices
    (symblade.MatrixSection) has no keys here and is refused."""
    sections = (blade.section,) if blade.uniform else blade.section.sections
    for k, section in enumerate(sections):
        if not isinstance(section, Section):
            where = "Blade.section" if blade.uniform else f"Blade.section.sections[{k}]"
            raise InputError(f"blade_toml: {where} is a {type(section).__name__}; blade files "
                             "hold classic sections (symblade.Section) only")
    lines = ["[blade]", f"length = {_toml_value(blade.length)}",
             f"hub_radius = {_toml_value(blade.hub_radius)}",
             f"precone_deg = {_toml_value(blade.precone_deg)}", ""]
    if blade.axis is not None:
        points = ", ".join(_toml_value(tuple(p)) for p in blade.axis.points)
        lines += ["[blade.axis]", f"points = [{points}]",
                  f"twist_deg = {_toml_value(tuple(blade.axis.twist_deg))}", ""]
    if blade.uniform:
        lines += ["[section]", *_section_lines(blade.section), ""]
    else:
        for x, section in zip(blade.section.stations, blade.section.sections):
            lines += ["[[section.stations]]", f"x = {_toml_value(x)}", *_section_lines(section),
                      ""]
    if blade.root != Root.clamped():
        lines += ["[root]", 'kind = "springs"']
        lines += [f"{f.name} = {_toml_value(getattr(blade.root, f.name))}"
                  for f in fields(Root) if f.name in blade.root.free]
        lines.append("")
    tip = blade.tip_mass
    if tip is not None:
        lines += ["[tip_mass]", f"mass = {_toml_value(tip.mass)}",
                  f"center = {_toml_value(tip.center)}", f"inertia = {_toml_value(tip.inertia)}",
                  f"physical = {_toml_value(tip.physical)}", ""]
    if blade.damping is not None:
        lines += ["[damping]", f"mass = {_toml_value(blade.damping.mass)}",
                  f"stiffness = {_toml_value(blade.damping.stiffness)}", ""]
    return "\n".join(lines)


def example_blade_path(case: str = "I") -> Path:
    """Path of the shipped blade file of the paper's case I ... IV."""
    return Path(str(resources.files("symblade") / "data" / f"princeton_{case}.toml"))
