"""Blade description: uniform cross-section constants and the blade (SI units throughout).

Section values are given in the unpitched section frame (eta chordwise = y at zero pitch, zeta
flapwise = z at zero pitch), relative to the pitch axis B.  ``pitch_deg`` is in degrees at this
interface (radians inside) and rotates the section about the span axis x:
``y = eta cos(theta) - zeta sin(theta)``, ``z = eta sin(theta) + zeta cos(theta)``; +15 deg is the
paper's pitch of Tables 3, 6, 9 and 12.
"""
from __future__ import annotations

import dataclasses
import math
import numbers
from dataclasses import dataclass, field, fields, make_dataclass

import numpy as np

from . import kernels
from .axis import ReferenceAxis
from .damping import Damping
from .angles import check_angles
from .matrix_section import MatrixSection
from ..errors import InputError


def _finite(owner: str, name: str, value) -> float:
    """A real number: booleans, strings and None are not numbers here."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise InputError(f"{owner}.{name} must be a number, got {value!r}")
    try:
        number = float(value)
    except OverflowError:  # an integer past the range of double precision
        digits = str(abs(int(value))) if abs(value) < 10**4000 else ""
        shown = (f"an integer of {len(digits)} digits" if digits else
                 "an integer of over 4000 digits")
        raise InputError(f"{owner}.{name} must be finite, got {shown}, past the range of "
                         "double precision (1.8e308)") from None
    if not math.isfinite(number):
        raise InputError(f"{owner}.{name} must be finite, got {value!r}")
    return number


def _checked(owner: str, constant: dict, value):
    """A declared constant's value, validated by its rule: a float or a tuple of floats (or
    None for an optional constant)."""
    name, n, rule = constant["name"], len(constant["components"]), constant["rule"]
    if value is None and constant["default"] == (None,):
        return None
    if n == 1:
        values = (_finite(owner, name, value),)
    else:
        if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") or len(value) != n:
            what = "a pair" if n == 2 else f"a sequence of {n} numbers"
            raise InputError(f"{owner}.{name} must be {what} "
                             f"({', '.join(constant['components'])}), got {value!r}")
        values = tuple(_finite(owner, name, v) for v in value)
    if constant["degrees"]:
        check_angles(f"{owner}.{name}", values)
    if rule == "positive" and min(values) <= 0:
        raise InputError(f"{owner}.{name} must be positive, got {value!r}")
    if rule == "nonnegative" and min(values) < 0:
        raise InputError(f"{owner}.{name} must be non-negative, got {value!r}")
    return values[0] if n == 1 else values


def _section_post_init(self):
    for constant in kernels.declarations().SECTION_CONSTANTS:
        object.__setattr__(self, constant["name"],
                           _checked("Section", constant, getattr(self, constant["name"])))
    if (self.GA_flap is None) != (self.GA_lag is None):
        raise InputError(f"Section.GA_flap ({self.GA_flap!r}) and Section.GA_lag "
                         f"({self.GA_lag!r}) go together: give both shear stiffnesses or "
                         "neither (rigid in shear)")
    fourth = self.stiffness_fourth_moments
    if min(fourth[0::2]) < 0:
        raise InputError(f"Section.stiffness_fourth_moments: int E eta^4, int E eta^2 zeta^2 and "
                         f"int E zeta^4 must be non-negative, got {fourth!r}")
    if any(fourth):  # Cauchy-Schwarz: (int E eta^2)^2 <= EA int E eta^4
        for label, value, second in (("int E eta^4", fourth[0], self.EI_lag),
                                     ("int E zeta^4", fourth[4], self.EI_flap)):
            bound = second * (second / self.EA)  # no overflow error for huge moments
            if value < bound * (1 - 1e-9):
                raise InputError(f"Section.stiffness_fourth_moments: {label} = {value!r} is "
                                 f"below (second moment)^2 / EA = {bound!r}, "
                                 "impossible for any section")


def _section_fields():
    """Dataclass fields from the declarations: required constants positional, in declaration
    order; constants with a default keyword-only, so that a new one goes anywhere in the list."""
    required, optional = [], []
    for constant in kernels.declarations().SECTION_CONSTANTS:
        default = constant["default"]
        if default is None:
            required.append((constant["name"], float))
        elif default == (None,):
            optional.append((constant["name"], float | None, field(default=None, kw_only=True)))
        else:
            value = default[0] if len(default) == 1 else tuple(default)
            optional.append((constant["name"], float if len(default) == 1 else tuple,
                             field(default=value, kw_only=True)))
    return required + optional


def _section_doc() -> str:
    lines = ["Constants of a uniform blade cross-section, per unit span (declared in",
             "symblade/theory/parameters.py), in the unpitched section frame (eta chordwise, zeta",
             "flapwise), offsets from the pitch axis; angles in degrees.", ""]
    for constant in kernels.declarations().SECTION_CONSTANTS:
        value = constant["default"]
        default = "required" if value is None else \
            f"default {value[0] if len(value) == 1 else tuple(value)}"
        lines.append(f"``{constant['name']}`` [{constant['unit']}]: {constant['description']} "
                     f"({default})")
    return "\n".join(lines)


# The constants Section.rectangle computes from its dimensions and materials.
RECTANGLE_FIELDS = ("mass_per_length", "EA", "EI_flap", "EI_lag", "GJ", "mass_inertia_flap",
                    "mass_inertia_lag", "stiffness_fourth_moments")


# Timoshenko's shear coefficient of a solid rectangle (the value of Section.rectangle's
# ``shear_coefficient`` for a thick beam; Cowper's 10 (1 + nu) / (12 + 11 nu) is within 2 % of it).
RECTANGLE_SHEAR_COEFFICIENT = 5.0 / 6.0


class _SectionMethods:
    @classmethod
    def rectangle(cls, chord, thickness, young, shear, density, torsion_coefficient,
                  shear_coefficient=None, **others):
        """Solid rectangle, chord along eta and thickness along zeta, J = eta b h^3 / 3; its
        E-weighted moments are taken about its centre (third moments zero).  A homogeneous solid
        rectangle has its neutral axis and shear centre both at its centre: given apart (in
        ``others``), the section is an idealised offset section whose fibres are not those of a
        rectangle, and it gets no stiffness moments (so no helical-fibre terms).
        ``shear_coefficient`` k: None keeps the section rigid in shear (Euler-Bernoulli), a
        number gives GA_flap = GA_lag = k G b h (RECTANGLE_SHEAR_COEFFICIENT = 5/6 for a thick
        rectangle).  ``others``: the section's other constants (offsets, pitch_deg, ...)."""
        checked = [("chord", chord), ("thickness", thickness), ("young", young),
                   ("shear", shear), ("density", density),
                   ("torsion_coefficient", torsion_coefficient)]
        if shear_coefficient is not None:
            checked.append(("shear_coefficient", shear_coefficient))
        for name, value in checked:
            if _finite("Section.rectangle", name, value) <= 0:
                raise InputError(f"Section.rectangle.{name} must be positive, got {value!r}")
        b, h = float(chord), float(thickness)
        if shear_coefficient is not None:
            others = dict(others, GA_flap=shear_coefficient * shear * b * h,
                          GA_lag=shear_coefficient * shear * b * h)
        try:
            area = b * h
            homogeneous = (tuple(others.get("neutral_axis", (0.0, 0.0)))
                           == tuple(others.get("shear_center", (0.0, 0.0))))
            fourth = (young * h * b**5 / 80, 0.0, young * b**3 * h**3 / 144, 0.0,
                      young * b * h**5 / 80) if homogeneous else (0.0,) * 5
            constants = dict(mass_per_length=density * area, EA=young * area,
                             EI_flap=young * b * h**3 / 12, EI_lag=young * h * b**3 / 12,
                             GJ=shear * torsion_coefficient * b * h**3 / 3,
                             mass_inertia_flap=density * b * h**3 / 12,
                             mass_inertia_lag=density * h * b**3 / 12,
                             stiffness_fourth_moments=fourth)
        except OverflowError:
            constants = {}
        bad = [name for name, value in constants.items()
               if not all(math.isfinite(v) and (v > 0 or name == "stiffness_fourth_moments")
                          for v in (value if isinstance(value, tuple) else (value,)))]
        if not constants or bad:
            raise InputError(f"Section.rectangle(chord={chord!r}, thickness={thickness!r}, "
                             f"young={young!r}, shear={shear!r}, density={density!r}, "
                             f"torsion_coefficient={torsion_coefficient!r}): the section "
                             f"constants {', '.join(bad) or 'it computes'} leave the range of "
                             "double precision (overflow to inf or underflow to 0)")
        return cls(**constants, **others)

    def to_matrix_section(self):
        """The same section as a symblade.MatrixSection: its 6x6 stiffness at the pitch axis
        from the classic mapping (symblade.theory.classic), its rigid-slice mass matrix.  Needs
        the shear stiffnesses (a 6x6 stiffness is never rigid in shear).  The third and fourth
        stiffness moments (the helical fibres of a pre-twisted blade) have no place in a 6x6
        matrix and are not carried: the two sections agree on the linear element wherever the
        pitch does not vary along the span, and on the geometrically exact paths where the
        section is also free of tension and twist together (the helical fibres' trapeze term).  A constant that an energy uses directly (a foundation, say) has no
        place in a MatrixSection either: one that differs from its default is refused by name
        (InputError)."""
        from .sections import (classic_fields, kernel_values_of_classic,  # (cycle)
                               matrix_section_defaults, stiffness_of, uncarried_constants)

        if self.GA_flap is None:
            raise InputError("Section.to_matrix_section needs GA_flap and GA_lag: a 6x6 "
                             "section stiffness is flexible in shear")
        dropped = {c["name"] for c in matrix_section_defaults()}
        uncarried_constants(self, {c["name"] for c in kernels.declarations().SECTION_CONSTANTS
                                   if c["name"] not in dropped},
                            "Section.to_matrix_section (a symblade.MatrixSection)")
        values = kernel_values_of_classic(classic_fields(self))
        stiffness = stiffness_of(values)
        return MatrixSection.from_constants(
            stiffness, self.mass_per_length, self.center_of_gravity, self.mass_inertia_flap,
            self.mass_inertia_lag, 0.0, self.pitch_deg)


Section = make_dataclass("Section", _section_fields(), bases=(_SectionMethods,), frozen=True,
                         namespace={"__post_init__": _section_post_init, "__doc__": _section_doc()})
Section.__module__ = __name__


@dataclass(frozen=True)
class SectionTable:
    """Sections (``Section`` or ``MatrixSection``) at span stations [m from the clamped root],
    linear in between: every field of classic sections, offsets and pitch included; the
    stiffness entries, mass constants and pitch of matrix sections (symblade.fem.sections).
    The mesh of a solve is independent of the stations."""

    stations: tuple
    sections: tuple

    def __post_init__(self):
        stations = tuple(_finite("SectionTable", f"stations[{i}]", x)
                         for i, x in enumerate(self.stations))
        sections = tuple(self.sections)
        if len(stations) < 2 or len(stations) != len(sections):
            raise InputError("SectionTable needs at least two stations and one section per "
                             f"station, got {len(stations)} stations and {len(sections)} sections")
        for i, section in enumerate(sections):
            if not isinstance(section, (Section, MatrixSection)):
                raise InputError(f"SectionTable.sections[{i}] must be a symblade.Section or "
                                 f"MatrixSection, got {type(section).__name__}")
        if stations[0] != 0.0:
            raise InputError(f"SectionTable.stations[0] must be 0 (the root), got {stations[0]!r}")
        for i in range(1, len(stations)):
            if stations[i] <= stations[i - 1]:
                raise InputError(f"SectionTable.stations must increase: stations[{i}] = "
                                 f"{stations[i]!r} after {stations[i - 1]!r}")
        object.__setattr__(self, "stations", stations)
        object.__setattr__(self, "sections", sections)

    def __getstate__(self):
        """The fields alone: the memoised span arrays (symblade.fem.sections.table_values)
        are rebuilt where needed, never pickled or copied."""
        return {"stations": self.stations, "sections": self.sections}


@dataclass(frozen=True)
class TipMass:
    """A rigid body fixed to the tip section: mass [kg], centre of gravity (axial, eta, zeta) [m]
    from the tip's pitch axis in the section frame, inertia tensor about its centre of gravity
    (Ixx, Iyy, Izz, Ixy, Ixz, Iyz) [kg m^2] in the section frame (x along the span), rotated with
    the tip pitch.  Products of inertia are the tensor's off-diagonal integrals int rho x y.

    The tensor must be positive semi-definite (the body's rotational kinetic energy is then
    never negative, and the blade's mass matrix stays positive definite).  ``physical=True``
    also asks for the triangle inequality of the principal moments (each at most the sum of the
    other two), which every real body satisfies; ``physical=False`` waives only that, for the
    independent nodal inertias that BModes and similar codes accept (``triangle_violation``
    says which inequality a tensor breaks)."""

    mass: float
    center: tuple = (0.0, 0.0, 0.0)
    inertia: tuple = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    physical: bool = field(default=True, kw_only=True)

    def __post_init__(self):
        mass = _finite("TipMass", "mass", self.mass)
        if mass < 0:
            raise InputError(f"TipMass.mass must be non-negative, got {self.mass!r}")
        if not isinstance(self.physical, bool):
            raise InputError(f"TipMass.physical must be True or False, got {self.physical!r}")
        for name, size in (("center", 3), ("inertia", 6)):
            value = getattr(self, name)
            if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") or \
                    len(value) != size:
                raise InputError(f"TipMass.{name} must be a sequence of {size} numbers, got "
                                 f"{value!r}")
        center = tuple(_finite("TipMass", "center", c) for c in self.center)
        inertia = tuple(_finite("TipMass", "inertia", c) for c in self.inertia)
        ixx, iyy, izz, ixy, ixz, iyz = inertia
        tensor = [[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]]

        if np.linalg.eigvalsh(np.array(tensor)).min() < -1e-12 * max(1.0, abs(ixx) + abs(iyy) + abs(izz)):
            raise InputError(f"TipMass.inertia {inertia!r} is not a physical (positive "
                             "semi-definite) inertia tensor")
        violation = self.triangle_violation(inertia)
        if self.physical and violation:
            raise InputError(f"TipMass.inertia {inertia!r} violates the triangle inequality of "
                             f"principal moments: {violation} (physical=False accepts "
                             "independent nodal inertias)")
        object.__setattr__(self, "mass", mass)
        object.__setattr__(self, "center", center)
        object.__setattr__(self, "inertia", inertia)

    @staticmethod
    def triangle_violation(inertia) -> str | None:
        """Which triangle inequality of principal moments the tensor (Ixx, Iyy, Izz, Ixy, Ixz,
        Iyz) breaks, as text with its values (``"I3 = 9.9 > I1 + I2 = 4.15"``), or None."""

        ixx, iyy, izz, ixy, ixz, iyz = (float(c) for c in inertia)
        tensor = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
        diagonal = not (ixy or ixz or iyz)
        moments = (ixx, iyy, izz) if diagonal else tuple(np.linalg.eigvalsh(tensor))
        names = ("Ixx", "Iyy", "Izz") if diagonal else ("I1", "I2", "I3")
        tolerance = 1e-12 * max(1.0, 0.5 * sum(moments))
        for k in range(3):
            i, j = (m for m in range(3) if m != k)
            if moments[k] > moments[i] + moments[j] + tolerance:
                return (f"{names[k]} = {moments[k]:.6g} > {names[i]} + {names[j]} = "
                        f"{moments[i]:.6g} + {moments[j]:.6g} = {moments[i] + moments[j]:.6g}")
        return None


@dataclass(frozen=True)
class Root:
    """How the blade's inboard end (at ``Blade.hub_radius``) is held: per direction a spring
    (``axial``, ``lag``, ``flap`` in N/m; ``torsion`` and the rotations about the lag axis z,
    ``lag_rotation``, and about the flap axis y, ``flap_rotation``, in N m/rad), ``math.inf`` for
    a clamped direction, 0 for a free one (symblade.theory.root).  Build one with
    ``Root.clamped()``, ``Root.hinge(...)`` or ``Root.springs(...)``."""

    axial: float = math.inf
    lag: float = math.inf
    flap: float = math.inf
    torsion: float = math.inf
    lag_rotation: float = math.inf
    flap_rotation: float = math.inf

    def __post_init__(self):
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, bool) or not isinstance(value, numbers.Real) or \
                    value != value or value < 0:
                raise InputError(f"Root.{f.name} must be a non-negative number or math.inf "
                                 f"(clamped), got {value!r}")
            try:
                number = float(value)
            except OverflowError:  # an integer past the range of double precision
                raise InputError(f"Root.{f.name} must be a number within double precision or "
                                 f"math.inf (clamped), got {value!r}") from None
            object.__setattr__(self, f.name, number)

    @classmethod
    def clamped(cls) -> "Root":
        """A hingeless, rigidly clamped root (the default)."""
        return cls()

    @classmethod
    def hinge(cls, flap: bool = True, lag: bool = False, flap_spring: float = 0.0,
              lag_spring: float = 0.0) -> "Root":
        """An articulated root: a flap and/or lag hinge at the blade's inboard end, springs in
        N m/rad, every other direction clamped.  The hinge offset is ``Blade.hub_radius``."""
        for name, value in (("flap", flap), ("lag", lag)):
            if not isinstance(value, bool):
                raise InputError(f"Root.hinge {name} must be True or False, got {value!r}")
        if not (flap or lag):
            raise InputError("Root.hinge needs flap=True or lag=True; use Root.clamped() for "
                             "a hingeless root")
        return cls(flap_rotation=flap_spring if flap else math.inf,
                   lag_rotation=lag_spring if lag else math.inf)

    @classmethod
    def springs(cls, axial: float, lag: float, flap: float, torsion: float,
                lag_rotation: float, flap_rotation: float) -> "Root":
        """Springs in all six directions (N/m, N m/rad; math.inf clamps a direction)."""
        return cls(axial, lag, flap, torsion, lag_rotation, flap_rotation)

    @property
    def free(self) -> tuple:
        """The directions that are not clamped, in the order of the fields."""
        return tuple(f.name for f in fields(self) if math.isfinite(getattr(self, f.name)))


def interpolated_section(table: SectionTable, x: float):
    """The section at span position x [m], linear between the table's stations (a
    MatrixSection where either neighbour is one)."""
    stations = table.stations
    if not stations[0] <= x <= stations[-1]:
        raise InputError(f"x must lie in [{stations[0]}, {stations[-1]}] m, got {x!r}")
    k = max(i for i in range(len(stations) - 1) if stations[i] <= x) if x < stations[-1] else len(stations) - 2
    t = (x - stations[k]) / (stations[k + 1] - stations[k])
    a, b = table.sections[k], table.sections[k + 1]
    if isinstance(a, MatrixSection) or isinstance(b, MatrixSection):
        a, b = (s if isinstance(s, MatrixSection) else s.to_matrix_section() for s in (a, b))
        return a.interpolated(b, t)
    values = {}
    for f in fields(Section):
        left, right = getattr(a, f.name), getattr(b, f.name)
        if left is None:  # rigid in shear at both (the table is one or the other)
            values[f.name] = None
        elif isinstance(left, tuple):  # points and moments, component by component
            values[f.name] = tuple((1 - t) * p + t * q for p, q in zip(left, right))
        else:
            values[f.name] = (1 - t) * left + t * right
    return Section(**values)


@dataclass(frozen=True)
class Blade:
    """A blade whose inboard end is ``hub_radius`` [m] from the rotor axis, held there by
    ``root`` (clamped by default; see Root), straight along x unless ``axis`` is given.

    ``section`` is a uniform Section or MatrixSection, or a SectionTable of span-varying
    sections, which must reach
    from the root (0) to the tip (``length``); ``tip_mass`` an optional rigid TipMass;
    ``precone_deg`` [deg] tilts the blade axis out of the rotor plane toward the rotor axis
    (+z), the hub radius and the span being measured along the coned axis.

    ``axis``: a ReferenceAxis, the undeformed pitch axis as a curve with its twist (pre-bend,
    sweep); ``length`` is then its arc length and the span stations are arc lengths along it.
    A blade with an axis is solved by the geometrically exact element (symblade.solve with
    equilibrium="deformed", the default for it; symblade.static_equilibrium); the straight
    linear element refuses it.

    ``damping``: its structural damping, a symblade.Damping (Rayleigh or HAWC2's per-direction
    form, symblade.fem.damping), or None for none; damping whose coefficients are all zero is
    none.
    """

    length: float
    section: Section | SectionTable
    hub_radius: float = 0.0
    tip_mass: TipMass | None = None
    precone_deg: float = 0.0
    root: Root = Root()
    axis: ReferenceAxis | None = None
    damping: Damping | None = None

    def __post_init__(self):
        length = _finite("Blade", "length", self.length)
        if length <= 0:
            raise InputError(f"Blade.length must be positive, got {self.length!r}")
        hub = _finite("Blade", "hub_radius", self.hub_radius)
        if hub < 0:
            raise InputError(f"Blade.hub_radius must be non-negative, got {self.hub_radius!r}")
        if not isinstance(self.section, (Section, MatrixSection, SectionTable)):
            raise InputError("Blade.section must be a symblade.Section, MatrixSection or "
                             f"SectionTable, got {type(self.section).__name__}")
        if isinstance(self.section, SectionTable) and abs(self.section.stations[-1] - length) > 1e-9 * length:
            raise InputError(f"Blade.section: the last station ({self.section.stations[-1]!r}) must "
                             f"be the tip, Blade.length = {length!r}")
        precone = _finite("Blade", "precone_deg", self.precone_deg)
        if not -90.0 <= precone <= 90.0:
            raise InputError(f"Blade.precone_deg must lie in [-90, 90], got {self.precone_deg!r}")
        object.__setattr__(self, "precone_deg", precone)
        if self.tip_mass is not None and not isinstance(self.tip_mass, TipMass):
            raise InputError(f"Blade.tip_mass must be a symblade.TipMass or None, got "
                             f"{type(self.tip_mass).__name__}")
        if not isinstance(self.root, Root):
            raise InputError(f"Blade.root must be a symblade.Root, got {type(self.root).__name__}")
        if self.axis is not None:
            if not isinstance(self.axis, ReferenceAxis):
                raise InputError(f"Blade.axis must be a symblade.ReferenceAxis or None, got "
                                 f"{type(self.axis).__name__}")
            if abs(self.axis.length - length) > 1e-9 * length:
                raise InputError(f"Blade.length ({self.length!r}) must be the arc length of "
                                 f"Blade.axis ({self.axis.length!r} m)")
        if self.damping is not None and not isinstance(self.damping, Damping):
            raise InputError(f"Blade.damping must be a symblade.Damping or None, got "
                             f"{type(self.damping).__name__}")
        object.__setattr__(self, "length", length)
        object.__setattr__(self, "hub_radius", hub)

    def straightened(self) -> "Blade":
        """This blade without its reference axis: the axis' twist folded into the sections'
        pitch (at the sections' stations and the axis' points, so that both stay linear between
        them), the stations its arc lengths; the curvature (pre-bend, sweep) is dropped.  A
        straight blade is returned as it is."""
        if self.axis is None:
            return self
        knots = self.axis.arc_length
        if self.uniform:
            stations = knots
        else:
            stations = np.union1d(np.asarray(self.section.stations), knots)
        twist = self.axis.twist_at(stations)
        sections = []
        for s, t in zip(stations, twist):
            section = self.section if self.uniform else interpolated_section(self.section,
                                                                             float(s))
            sections.append(with_pitch(section, section.pitch_deg + float(t)))
        table = SectionTable(tuple(float(s) for s in stations), tuple(sections))
        return Blade(self.length, table, self.hub_radius, self.tip_mass, self.precone_deg,
                     self.root, damping=self.damping)

    @property
    def tip_section(self):
        return self.section if self.uniform else self.section.sections[-1]

    @property
    def uniform(self) -> bool:
        return not isinstance(self.section, SectionTable)


def with_pitch(section, pitch_deg: float):
    """The same section (symblade.Section or MatrixSection) with another pitch [deg]."""
    if isinstance(section, MatrixSection):
        return MatrixSection(section.stiffness, section.mass, pitch_deg=float(pitch_deg))
    return dataclasses.replace(section, pitch_deg=float(pitch_deg))


# The paper's generic blade, section 3 (also symblade/data/princeton_I.toml ... _IV.toml).
PRINCETON = dict(length=8.0, chord=0.20, thickness=0.05, density=2796.0, young=71.73e9,
                 shear=26.90e9, torsion_coefficient=0.843)
PRINCETON_OFFSETS = dict(center_of_gravity=(0.2, 0.1), neutral_axis=(-0.2, -0.1),
                         shear_center=(0.1, -0.2))
PRINCETON_CASES = {"I": (False, 0.0), "II": (False, 15.0), "III": (True, 0.0), "IV": (True, 15.0)}


def princeton_blade(case: str = "I") -> Blade:
    """The paper's 8 m test blade in case "I" ... "IV" (offsets: III, IV; 15 deg pitch: II, IV)."""
    if case not in PRINCETON_CASES:
        raise InputError(f"princeton_blade case must be one of {sorted(PRINCETON_CASES)}, got {case!r}")
    offsets, pitch_deg = PRINCETON_CASES[case]
    p = PRINCETON
    section = Section.rectangle(p["chord"], p["thickness"], p["young"], p["shear"], p["density"],
                                p["torsion_coefficient"], pitch_deg=pitch_deg,
                                **(PRINCETON_OFFSETS if offsets else {}))
    return Blade(length=p["length"], section=section)
