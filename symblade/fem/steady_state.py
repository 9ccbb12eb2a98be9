"""The steady state of the rotating blade on its root: the resultants of the centrifugal load
and, on a hinged root, the steady hinge angles (SI units; angles in degrees at the interface,
radians inside).

Resultants (``resultants``): the six cutting forces per Omega^2 of the undeformed blade, from
the generated kernel of the SymPy equilibrium (symblade.theory.element.element_cutting_forces;
exact for a uniform blade) or its Gauss quadrature along a section table.  They are statically
determinate: at a cut they depend only on the blade outboard of it, held as it is, whatever
holds its root.

Hinged root (``root_steady_state``): a root whose flap or lag rotation is free or on a spring
(``Root.hinge``, or ``Root.springs`` with finite ``flap_rotation`` / ``lag_rotation``) cannot
carry the cantilever's root moment.  The blade turns rigidly about the hinge until the hinge
moment is the spring's, as the cantilever's pre-stress neglects the elastic steady deflection
(the undeformed linearisation):

* the hinge: the root's free rotations leave the axial displacement of N and the transverse
  ones of S fixed, so the flap and lag hinge axes (blade-frame y and z) pass through the root's
  neutral-axis point N0 at x = 0; the hinge moments are the root's cutting moments about N,
  ``flap_moment`` and ``lag_moment``;
* the steady orientation: the lag angle zeta turns the blade about the rotor axis, then the flap
  angle beta (positive tip up, toward the rotor axis) adds to the precone b about the lagged lag
  axis, ``R = Z(zeta) C(b + beta)`` in the rotor frame (C(a): the coned frame of Blade.precone_deg,
  Z: the turn about the rotor axis).  Read in the turned blade frame the blade is the straight,
  coned blade of the theory: precone b + beta, its pivot at ``D = R^T P - N0`` from the root's
  axis point (P the pivot in the rotor frame), whose component along the rotor axis does not
  change the centrifugal field, so that the hub radius is ``D_x - D_z tan(b + beta)``, and whose
  lag component ``D_y`` moves every section point (and the tip body) sideways.  The sections'
  pitch stays (the hinge's own second-order twist, of order beta zeta, is not modelled);
* the equilibrium: with the rotation vector ``(-beta, zeta)`` about (y, z) and the springs k,
  the hinge moments of the steady blade are ``Omega^2 (M_y, M_z) = (k_flap (-beta), k_lag zeta)``
  (symblade.theory.root: the spring's energy 1/2 k theta^2 balances the moment's work), solved by
  Newton's method; a free hinge's moment vanishes.  A free hinge keeps at rest the angles it has
  when turning (they do not depend on the speed); a spring at rest holds its hinge at zero.

The linearisation about this state (the pre-stress, the centrifugal and Coriolis matrices) is
the theory's about the steady blade (``steady_blade``): its cutting forces are in equilibrium
with the centrifugal load and with the hinge springs, so the first-order terms of the energy
vanish, as for the cantilever.  The hinge springs carry their steady moment k theta; their
stiffness is linear, their matrices unchanged.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from . import kernels, quadrature, sections
from .assembly import check_straight, element_parameter_table, tip_resultants
from .blade import Blade, Section, SectionTable, TipMass
from .matrix_section import MatrixSection
from ..errors import InputError, NotConverged

# The section points (section frame, from the pitch axis) that move with a sideways shift.
POINTS = ("center_of_gravity", "neutral_axis", "shear_center")
# Newton's method on the hinge angles: the central-difference step [rad], the tolerance on the
# step [rad] and the iteration limit.
ANGLE_STEP = 1e-6
ANGLE_TOLERANCE = 1e-13
MAX_ITERATIONS = 50


def resultants(blade: Blade, stations: np.ndarray) -> tuple:
    """(about_shear_center (n, 6), points): the cutting forces per Omega^2 at the stations
    [m from the root] of the blade held as it is (forces, then moments about S(x), rotating-frame
    components) and the section points there (kernel names: eta_S, zeta_S, eta_N, zeta_N,
    pitch)."""
    check_straight(blade, "cutting_forces (the straight blade's pre-stress)")
    stations = np.asarray(stations, dtype=float)
    if blade.uniform:
        element = element_parameter_table(blade, 1)[0]  # one element: exact for a uniform blade
        about_shear_center = np.array([kernels.element_cutting_forces(x / blade.length, element)
                                       for x in stations]).reshape(-1, 6)
        points = {name: np.full(stations.size, value)
                  for name, value in sections.kernel_values(blade.section).items()}
    else:
        table_stations, table = sections.table_values(blade.section, blade.precone_deg)
        about_shear_center = quadrature.cutting_forces_at(table_stations, table, blade.hub_radius,
                                                          blade.length, stations,
                                                          tip_resultants(blade))
        points = quadrature.interpolate_sections(table_stations, table, stations)
    return about_shear_center, points


def in_blade_frame(eta, zeta, pitch_rad) -> np.ndarray:
    """(0, y, z) of a section-frame point (eta, zeta) turned by the pitch."""
    c, s = math.cos(pitch_rad), math.sin(pitch_rad)
    return np.array([0.0, eta * c - zeta * s, eta * s + zeta * c])


def moments_about_neutral_axis(about_shear_center: np.ndarray, points: dict) -> np.ndarray:
    """(n, 3) moments about N(x) of resultants about S(x): M_N = M_S + (S - N) x F."""
    arm = np.array([in_blade_frame(eta_s - eta_n, zeta_s - zeta_n, pitch)
                    for eta_s, zeta_s, eta_n, zeta_n, pitch in zip(
                        points["eta_S"], points["zeta_S"], points["eta_N"], points["zeta_N"],
                        points["pitch"])]).reshape(-1, 3)
    return about_shear_center[:, 3:] + np.cross(arm, about_shear_center[:, :3])


def hinged(blade: Blade) -> bool:
    """Whether the root's flap or lag rotation is free or on a spring (a hinge)."""
    return any(name in blade.root.free for name in ("flap_rotation", "lag_rotation"))


@dataclass(frozen=True)
class RootSteadyState:
    """The steady hinge angles [deg] of a blade at a rotor speed [Hz] (zero for a clamped
    direction), the steady blade they give (``blade``: the same blade read in the turned frame;
    module docstring) and the hinge moments there [N m] (flap_moment, lag_moment of the root,
    about N: zero at a free hinge, the spring's otherwise)."""

    rotor_speed_hz: float
    flap_angle_deg: float
    lag_angle_deg: float
    blade: Blade
    flap_moment: float
    lag_moment: float


def _coned(angle) -> np.ndarray:
    """C(a): columns the coned blade axes x = (cos a, 0, sin a), y, z = (-sin a, 0, cos a)."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])


def _about_rotor_axis(angle) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _shifted_section(section, lag_shift: float, where: str):
    """The section with its points moved by ``lag_shift`` [m] along the blade's y."""
    if lag_shift == 0.0:
        return section
    if isinstance(section, MatrixSection):
        raise InputError(f"{where}: the steady lag angle of the hinged root moves the blade "
                         f"sideways by {lag_shift:.6g} m in its turned frame, and a MatrixSection "
                         "cannot be moved (its 6x6 matrices refer to the pitch axis); give "
                         "classic sections (symblade.Section) or hold the lag (Root.hinge(lag="
                         "False))")
    pitch = math.radians(section.pitch_deg)
    delta = (lag_shift * math.cos(pitch), -lag_shift * math.sin(pitch))  # R_pitch^T (dy, 0)
    return dataclasses.replace(section, **{
        name: tuple(p + d for p, d in zip(getattr(section, name), delta)) for name in POINTS})


def _turned_blade(blade: Blade, flap: float, lag: float, pivot: np.ndarray) -> Blade:
    """The blade turned by the hinge angles [rad] about the pivot N0 (blade frame, from the
    root's axis point), read in the turned frame (module docstring)."""
    if flap == 0.0 and lag == 0.0:
        return blade
    cone = math.radians(blade.precone_deg) + flap
    if not abs(cone) < 0.5 * math.pi - 1e-6:
        raise InputError(f"the steady flap angle {math.degrees(flap):.6g} deg with "
                         f"Blade.precone_deg = {blade.precone_deg!r} turns the blade onto the "
                         "rotor axis: no steady state of the hinged blade")
    unturned = _coned(math.radians(blade.precone_deg))
    turned = _about_rotor_axis(lag) @ _coned(cone)
    in_rotor_frame = unturned @ (np.array([blade.hub_radius, 0.0, 0.0]) + pivot)
    offset = turned.T @ in_rotor_frame - pivot
    hub_radius = float(offset[0] - offset[2] * math.tan(cone))
    lag_shift = float(offset[1])
    if blade.uniform:
        section = _shifted_section(blade.section, lag_shift, "Blade.section")
    else:
        section = SectionTable(blade.section.stations, tuple(
            _shifted_section(s, lag_shift, f"Blade.section.sections[{k}]")
            for k, s in enumerate(blade.section.sections)))
    tip = blade.tip_mass
    if tip is not None and lag_shift != 0.0:
        pitch = math.radians(blade.tip_section.pitch_deg)
        center = (tip.center[0], tip.center[1] + lag_shift * math.cos(pitch),
                  tip.center[2] - lag_shift * math.sin(pitch))
        tip = TipMass(tip.mass, center, tip.inertia, physical=tip.physical)
    steady = dataclasses.replace(blade, section=section, hub_radius=max(hub_radius, 0.0),
                                 precone_deg=math.degrees(cone), tip_mass=tip)
    # turned about a pivot off the axis point, a blade at the rotor axis reaches slightly
    # behind it (a negative hub radius, which the theory takes and Blade refuses as input)
    object.__setattr__(steady, "hub_radius", hub_radius)
    return steady


def _hinge_moments(blade: Blade) -> np.ndarray:
    """(M_y, M_z) per Omega^2 at the root about N: the hinge moments of the blade as it is."""
    about_shear_center, points = resultants(blade, np.zeros(1))
    return moments_about_neutral_axis(about_shear_center, points)[0, 1:]


def root_steady_state(blade: Blade, rotor_speed_hz: float) -> RootSteadyState:
    """The steady hinge angles of ``blade`` at ``rotor_speed_hz`` [Hz] and its steady blade
    (module docstring); a blade without a hinge is its own steady blade, with zero angles."""
    if not isinstance(blade, Blade):
        raise InputError(f"blade must be a symblade.Blade, got {type(blade).__name__}")
    speed = float(rotor_speed_hz)
    if not hinged(blade):
        moments = _hinge_moments(blade) * (2.0 * math.pi * speed) ** 2
        return RootSteadyState(speed, 0.0, 0.0, blade, float(moments[0]), float(moments[1]))
    omega_squared = (2.0 * math.pi * speed) ** 2
    springs = np.array([blade.root.flap_rotation, blade.root.lag_rotation])
    # the directions whose angle is unknown: a hinge, turning or free; a spring at rest holds
    # its hinge at zero, a clamp always
    unknown = np.isfinite(springs) & ((springs == 0.0) | (omega_squared > 0.0))
    compliance = np.where(unknown & (springs > 0.0), springs / max(omega_squared, 1e-300), 0.0)
    _, points = resultants(blade, np.zeros(1))
    pivot = in_blade_frame(float(points["eta_N"][0]), float(points["zeta_N"][0]),
                           float(points["pitch"][0]))
    sign = np.array([-1.0, 1.0])  # the rotation vector's (y, z) parts: (-beta, zeta)

    def residual(angles):
        turned = _turned_blade(blade, float(angles[0]), float(angles[1]), pivot)
        return _hinge_moments(turned) - compliance * sign * angles

    angles = np.zeros(2)
    scale = _moment_scale(blade)
    free = np.flatnonzero(unknown)
    for _ in range(MAX_ITERATIONS):
        value = residual(angles)[free]
        jacobian = np.empty((free.size, free.size))
        for j, k in enumerate(free):
            step = np.zeros(2)
            step[k] = ANGLE_STEP
            jacobian[:, j] = (residual(angles + step)[free] - residual(angles - step)[free]) / (
                2.0 * ANGLE_STEP)
        # a direction without a moment (a lag hinge on the rotor axis) is neutral: no step in it
        change = np.linalg.lstsq(jacobian, -value, rcond=1e-10)[0]
        angles[free] += change
        if np.all(np.abs(change) <= ANGLE_TOLERANCE) or \
                np.all(np.abs(value) <= 1e-15 * scale):
            break
    else:
        raise NotConverged(f"no steady hinge angles of the hinged blade at rotor_speed_hz="
                           f"{rotor_speed_hz!r}: Newton's method on the hinge moments did not "
                           f"converge in {MAX_ITERATIONS} steps (last angles "
                           f"{np.degrees(angles).round(9).tolist()} deg)")
    remaining = residual(angles)[free]
    if np.any(np.abs(remaining) > 1e-9 * scale):
        raise InputError(f"the hinged blade has no steady state at rotor_speed_hz="
                         f"{rotor_speed_hz!r}: the hinge moments per Omega^2 stay at "
                         f"{remaining.tolist()} at the angles {np.degrees(angles).tolist()} deg")
    steady = _turned_blade(blade, float(angles[0]), float(angles[1]), pivot)
    moments = _hinge_moments(steady) * omega_squared
    return RootSteadyState(speed, math.degrees(angles[0]), math.degrees(angles[1]), steady,
                           float(moments[0]), float(moments[1]))


def _moment_scale(blade: Blade) -> float:
    """A root moment per Omega^2 of the blade's size [kg m^2]: the root's normal force times L."""
    about_shear_center, _ = resultants(blade, np.zeros(1))
    return abs(float(about_shear_center[0, 0])) * blade.length + 1e-300


def steady_blade(blade: Blade, rotor_speed_hz: float) -> Blade:
    """The blade to linearise at ``rotor_speed_hz`` [Hz]: turned to its steady hinge angles if
    its root is hinged (root_steady_state), else the blade itself."""
    return root_steady_state(blade, rotor_speed_hz).blade if hinged(blade) else blade
