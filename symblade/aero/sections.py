"""``Aerodynamics``: the blade's aerodynamic sections along the span, as arrays.

Per station (span s [m], arc length along the blade's reference axis from the root): the chord
c [m], the aerodynamic centre A as an offset (eta_A, zeta_A) [m] from the pitch axis B in the
chord's section axes (eta along the chord toward the leading edge, zeta normal to it toward the
suction side, the axes the sections' M, N and S offsets use), the relative thickness [%] and,
optionally, the chord's twist [deg].  The 2-D polars (lift, drag and moment coefficients about
A, nose-up positive) are tables against the angle of attack from -180 to 180 deg, one per
relative thickness of a thickness set; between two tables the coefficients are interpolated
linearly in the thickness at the same angle of attack, and within a table linearly in the angle,
as HAWC2 does it (DTU Wind Energy's Wind Energy Toolbox, wetb/hawc2/pc_file.py, ``PCFile._Cxxx``:
``np.interp`` in the angle of each of the two tables bracketing the thickness, then linear in
the thickness).  Chord, offsets, thickness and twist are linear in s between the stations.

The chord's orientation: without ``twist_deg`` the chord lies along the section's own eta axis
(the section's pitch and the reference axis' twist turn it, as they turn the structural
section); with ``twist_deg`` (a HAWC2 model: the c2_def twist) the chord is the reference axis'
frame turned by twist_deg about the tangent alone, the sections' structural pitch not turning it.

HAWC2's ae files give no offset: HAWC2 computes the aerodynamic forces at the quarter chord of
the chord line centred on the c2_def half-chord point, so in a HAWC2 model (B on the c2_def
axis) A lies a quarter chord toward the leading edge from B: (eta_A, zeta_A) = (c / 4, 0), as
``symblade.read_hawc2_htc(path).aerodynamics()`` sets it.
"""
from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

import numpy as np

from ..errors import InputError

# the polars must span the whole circle: -180 .. 180 deg within this [deg]
ANGLE_SPAN_DIGITS = 1e-6
THIN_AIRFOIL_ANGLES = 3601  # the thin airfoil's polar: every 0.1 deg


def _array(name: str, value, shape=None) -> np.ndarray:
    try:
        array = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"Aerodynamics: {name} must be numbers, got {value!r}") from None
    if shape is not None and array.shape != shape:
        raise InputError(f"Aerodynamics: {name} must have shape {shape}, got {array.shape}")
    bad = np.argwhere(~np.isfinite(array))
    if bad.size:
        raise InputError(f"Aerodynamics: {name} must be finite, got {array[tuple(bad[0])]!r} "
                         f"at index {tuple(int(i) for i in bad[0])}")
    return array


@dataclass(frozen=True, eq=False)
class Aerodynamics:
    """The aerodynamic sections of a blade (see the module for the conventions).

    Stations (n,): ``span`` [m] increasing from the root, ``chord`` [m] > 0,
    ``aerodynamic_center`` (n, 2) (eta_A, zeta_A) [m] from B, ``relative_thickness`` [%],
    ``twist_deg`` (n,) [deg] or None.  Polars: ``angle_deg`` (m,) increasing from -180 to 180,
    ``polar_thickness`` (k,) [%] increasing, ``lift``, ``drag``, ``moment`` (k, m): the
    coefficients of each thickness' table at the angles.  ``n_blades``: the rotor's number of
    blades where the source gives it (None otherwise).  ``source``: where the data came from
    (file names), for messages."""

    span: np.ndarray
    chord: np.ndarray
    aerodynamic_center: np.ndarray
    relative_thickness: np.ndarray
    angle_deg: np.ndarray
    polar_thickness: np.ndarray
    lift: np.ndarray
    drag: np.ndarray
    moment: np.ndarray
    twist_deg: np.ndarray | None = None
    n_blades: int | None = None
    source: str = "Aerodynamics"

    def __post_init__(self):
        span = _array("span", self.span)
        if span.ndim != 1 or span.size < 1:
            raise InputError(f"Aerodynamics: span must be a 1-D array of stations, got shape "
                             f"{span.shape}")
        n = span.size
        if np.any(np.diff(span) <= 0.0):
            k = int(np.flatnonzero(np.diff(span) <= 0.0)[0]) + 1
            raise InputError(f"Aerodynamics: span must increase, got span[{k}] = {span[k]!r} "
                             f"after {span[k - 1]!r}")
        if span[0] < 0.0:
            raise InputError(f"Aerodynamics: span must start at or beyond the root (0), got "
                             f"{span[0]!r}")
        chord = _array("chord", self.chord, (n,))
        if np.any(chord <= 0.0):
            k = int(np.flatnonzero(chord <= 0.0)[0])
            raise InputError(f"Aerodynamics: chord must be positive, got chord[{k}] = "
                             f"{chord[k]!r}")
        center = _array("aerodynamic_center", self.aerodynamic_center, (n, 2))
        # B lies within the section, so a point of the chord lies within a chord of it
        away = np.any(np.abs(center) > chord[:, None], axis=1)
        if np.any(away):
            k = int(np.flatnonzero(away)[0])
            raise InputError(f"{self.source}: aerodynamic_center[{k}] = ({center[k, 0]:g}, "
                             f"{center[k, 1]:g}) m lies more than a chord ({chord[k]:g} m) "
                             f"from the pitch axis at "
                             f"span {span[k]:g} m (a length in chords or per cent given as "
                             "metres?)")
        thickness = _array("relative_thickness", self.relative_thickness, (n,))
        angles = _array("angle_deg", self.angle_deg)
        if angles.ndim != 1 or angles.size < 2:
            raise InputError(f"Aerodynamics: angle_deg must be a 1-D array of at least two "
                             f"angles, got shape {angles.shape}")
        if np.any(np.diff(angles) <= 0.0):
            k = int(np.flatnonzero(np.diff(angles) <= 0.0)[0]) + 1
            raise InputError(f"Aerodynamics: angle_deg must increase, got {angles[k]!r} after "
                             f"{angles[k - 1]!r}")
        if abs(angles[0] + 180.0) > ANGLE_SPAN_DIGITS or abs(angles[-1] - 180.0) > \
                ANGLE_SPAN_DIGITS:
            raise InputError(f"Aerodynamics: the polars must span -180 .. 180 deg, got "
                             f"{angles[0]:g} .. {angles[-1]:g} deg")
        tables = _array("polar_thickness", self.polar_thickness)
        if tables.ndim != 1 or tables.size < 1 or np.any(np.diff(tables) <= 0.0):
            raise InputError(f"Aerodynamics: polar_thickness must be increasing thicknesses, "
                             f"got {tables.tolist()!r}")
        shape = (tables.size, angles.size)
        coefficients = {name: _array(name, getattr(self, name), shape)
                        for name in ("lift", "drag", "moment")}
        if np.any(coefficients["drag"] < 0.0):
            k, j = (int(i[0]) for i in np.nonzero(coefficients["drag"] < 0.0))
            raise InputError(f"{self.source}: drag must not be negative, got drag[{k}, {j}] = "
                             f"{coefficients['drag'][k, j]:g} at {angles[j]:g} deg (polar of "
                             f"{tables[k]:g} % thickness)")
        outside = (thickness < tables[0] * (1 - 1e-9)) | (thickness > tables[-1] * (1 + 1e-9))
        if np.any(outside):
            k = int(np.flatnonzero(outside)[0])
            raise InputError(f"{self.source}: relative thickness {thickness[k]:g} % at span "
                             f"{span[k]:g} m lies outside the polars' thicknesses "
                             f"{tables[0]:g} .. {tables[-1]:g} %")
        twist = None if self.twist_deg is None else _array("twist_deg", self.twist_deg, (n,))
        blades = self.n_blades
        if blades is not None:
            if isinstance(blades, bool) or not isinstance(blades, numbers.Integral) or blades < 1:
                raise InputError(f"Aerodynamics: n_blades must be a positive integer or None, "
                                 f"got {blades!r}")
            blades = int(blades)
        for name, value in (("span", span), ("chord", chord), ("aerodynamic_center", center),
                            ("relative_thickness", np.clip(thickness, tables[0], tables[-1])),
                            ("angle_deg", angles), ("polar_thickness", tables),
                            ("twist_deg", twist), ("n_blades", blades), *coefficients.items()):
            if isinstance(value, np.ndarray):
                value.setflags(write=False)
            object.__setattr__(self, name, value)

    @classmethod
    def thin_airfoil(cls, chord: float, aerodynamic_center=(0.0, 0.0),
                     lift_slope: float = 2.0 * math.pi, drag: float = 0.0, moment: float = 0.0,
                     zero_lift_angle_deg: float = 0.0, length: float | None = None,
                     n_blades: int | None = None) -> "Aerodynamics":
        """A uniform section: chord [m], A at ``aerodynamic_center`` (eta_A, zeta_A) [m] from
        B, lift coefficient ``lift_slope / 2 sin(2 (alpha - alpha_0))`` (slope ``lift_slope``
        per radian at the zero-lift angle alpha_0 = ``zero_lift_angle_deg``, the flat plate's
        form away from it, zero again at +-90 deg), constant drag and moment coefficients
        (about A).  ``length`` [m]: the span it covers (None: the whole blade, whatever its
        length)."""
        for name, value in (("chord", chord), ("lift_slope", lift_slope), ("drag", drag),
                            ("moment", moment), ("zero_lift_angle_deg", zero_lift_angle_deg)):
            if isinstance(value, bool) or not isinstance(value, numbers.Real) or \
                    not math.isfinite(value):
                raise InputError(f"Aerodynamics.thin_airfoil: {name} must be a finite number, "
                                 f"got {value!r}")
        if lift_slope <= 0:
            raise InputError("Aerodynamics.thin_airfoil: lift_slope must be positive [1/rad], "
                             f"got {lift_slope!r}")
        if drag < 0:
            raise InputError(f"Aerodynamics.thin_airfoil: drag must not be negative, got {drag!r}")
        angles = np.linspace(-180.0, 180.0, THIN_AIRFOIL_ANGLES)
        lift = 0.5 * lift_slope * np.sin(2.0 * np.radians(angles - zero_lift_angle_deg))
        span = np.array([0.0]) if length is None else np.array([0.0, float(length)])
        n = span.size
        return cls(span=span, chord=np.full(n, float(chord)),
                   aerodynamic_center=np.tile(_array("aerodynamic_center", aerodynamic_center,
                                                     (2,)), (n, 1)),
                   relative_thickness=np.zeros(n), angle_deg=angles,
                   polar_thickness=np.zeros(1), lift=lift[None, :],
                   drag=np.full((1, angles.size), float(drag)),
                   moment=np.full((1, angles.size), float(moment)), n_blades=n_blades,
                   source="Aerodynamics.thin_airfoil")

    @property
    def uniform(self) -> bool:
        """One station: the same section along the whole blade."""
        return self.span.size == 1

    def check_covers(self, length: float, what: str = "the blade") -> None:
        """Refuse a blade of ``length`` [m] that the stations do not reach (root to tip)."""
        if self.uniform:
            return
        tolerance = 1e-4 * length
        if self.span[0] > tolerance or self.span[-1] < length - tolerance:
            raise InputError(f"{self.source}: the aerodynamic stations cover span "
                             f"{self.span[0]:g} .. {self.span[-1]:g} m, {what} reaches "
                             f"{length:g} m")

    def at(self, span) -> "StationAerodynamics":
        """The sections at span positions ``span`` [m] (linear between the stations, held
        beyond the last), their polars interpolated in thickness (module docstring)."""
        s = np.atleast_1d(np.asarray(span, dtype=float))

        def along(values):
            if self.uniform:
                return np.broadcast_to(values[0], s.shape + values.shape[1:]).copy()
            if values.ndim == 1:
                return np.interp(s, self.span, values)
            return np.column_stack([np.interp(s, self.span, v) for v in values.T])

        thickness = along(self.relative_thickness)
        tables = self.polar_thickness
        if tables.size == 1:
            weight, upper = np.zeros(s.shape), np.zeros(s.shape, dtype=int)
        else:
            upper = np.clip(np.searchsorted(tables, thickness), 1, tables.size - 1)
            weight = (thickness - tables[upper - 1]) / (tables[upper] - tables[upper - 1])

        def blended(table):
            if tables.size == 1:
                # one polar for every station: a read-only view, not a copy per station (a
                # thin airfoil's polar holds thousands of angles)
                return np.broadcast_to(table[0], s.shape + table.shape[1:])
            return (1.0 - weight)[:, None] * table[upper - 1] + weight[:, None] * table[upper]

        return StationAerodynamics(
            span=s, chord=along(self.chord), aerodynamic_center=along(self.aerodynamic_center),
            relative_thickness=thickness,
            twist_deg=None if self.twist_deg is None else along(self.twist_deg),
            angle_rad=np.radians(self.angle_deg), lift=blended(self.lift),
            drag=blended(self.drag), moment=blended(self.moment))

    def coefficients(self, span, angle_of_attack_deg):
        """(lift, drag, moment) coefficients at span positions [m] and angles of attack [deg]
        (arrays alike)."""
        angle = np.radians(np.asarray(angle_of_attack_deg, dtype=float))
        return self.at(span).coefficients(np.broadcast_to(angle, np.shape(np.atleast_1d(span))))


@dataclass(frozen=True)
class StationAerodynamics:
    """The sections at given span positions, as arrays (Aerodynamics.at): chord, offsets of A,
    thickness, twist (or None) and the polars (stations, angles) already interpolated in
    thickness, against ``angle_rad`` [rad]."""

    span: np.ndarray
    chord: np.ndarray
    aerodynamic_center: np.ndarray
    relative_thickness: np.ndarray
    twist_deg: np.ndarray | None
    angle_rad: np.ndarray
    lift: np.ndarray
    drag: np.ndarray
    moment: np.ndarray

    def coefficients(self, angle_of_attack_rad: np.ndarray):
        """(lift, drag, moment) coefficients at one angle of attack [rad] per station, linear
        in the angle between the table's angles; angles are wrapped into -pi .. pi.  A complex
        angle (a complex-step derivative, symblade.fem.load_stiffness) gives complex
        coefficients: the value at its real part plus i times the segment's slope times its
        imaginary part."""
        angle = np.asarray(angle_of_attack_rad)
        alpha = np.mod(angle.real + math.pi, 2.0 * math.pi) - math.pi
        grid = self.angle_rad
        upper = np.clip(np.searchsorted(grid, alpha), 1, grid.size - 1)
        width = grid[upper] - grid[upper - 1]
        weight = (alpha - grid[upper - 1]) / width
        rows = np.arange(alpha.size)
        complex_step = np.iscomplexobj(angle)

        def value(table):
            low, high = table[rows, upper - 1], table[rows, upper]
            result = (1.0 - weight) * low + weight * high
            if complex_step:
                result = result + 1j * (high - low) / width * angle.imag
            return result

        return value(self.lift), value(self.drag), value(self.moment)
