"""The steady state of the rotating blade on its root: the resultants of the centrifugal load
and, on a hinged or sprung root, the blade's steady state there (SI units; angles in degrees at
the interface, radians inside).

Resultants (``resultants``): the six cutting forces per Omega^2 of the undeformed blade, from
the generated kernel of the SymPy equilibrium (symblade.theory.element.element_cutting_forces;
exact for a uniform blade) or its Gauss quadrature along a section table.  They are statically
determinate: at a cut they depend only on the blade outboard of it, held as it is, whatever
holds its root.

Root on hinges or springs (``root_steady_state``): a root free or sprung in some direction
(``Root.hinge``, ``Root.springs``) cannot carry the cantilever's root load there.  The blade
moves rigidly on its root until the root's loads are the springs' forces, as the cantilever's
pre-stress neglects the elastic steady deflection (the undeformed linearisation):

* the root's directions: the axial displacement of the root's N, the lag and flap ones of its
  S, the twist about S, the flap and lag rotations; with the axial displacement of N and the
  transverse ones of S fixed, the flap and lag hinge axes (blade-frame y and z) pass through the
  root's N, so the hinge moments are the root's cutting moments about N, ``flap_moment`` and
  ``lag_moment`` (the torsion about S, ``torsion_moment``);
* the steady motion, in this order: the twist phi about the span through the root's S (the
  sections' pitch grows by phi, their points turn about S); the lag angle zeta about the rotor
  axis and the flap angle beta (positive tip up, toward the rotor axis) added to the precone b,
  about the root's N, ``R = Z(zeta) C(b + beta)`` in the rotor frame (C(a): the coned frame of
  Blade.precone_deg, Z: the turn about the rotor axis); the translation t (turned-frame
  components).  Read in the turned frame the blade is the straight, coned blade of the theory:
  precone b + beta, the root's axis point at ``D = R^T P - N0 + t`` (P the pivot N0 in the rotor
  frame), whose component along the rotor axis does not change the centrifugal field, so that
  the hub radius is ``D_x - D_z tan(b + beta)``, and whose lag component ``D_y`` (with the
  twist's turn about S) moves every section point (and the tip body) in the section plane.  The
  hinge's own second-order twist (of order beta zeta) is not modelled;
* the equilibrium: the root's loads per Omega^2 (N, Q_y, Q_z, M_x about S, M_y and M_z about N)
  are the springs' forces k q / Omega^2, q the spring's deflection (t, phi, -beta, zeta: the flap
  angle turns about -y; symblade.theory.root: the spring's energy 1/2 k q^2), solved by Newton's
  method; a free direction carries nothing.  A free hinge keeps at rest the angles it has when
  turning (they do not depend on the speed); a spring at rest holds its direction at zero.

The linearisation about this state (the pre-stress, the centrifugal and Coriolis matrices) is
the theory's about the steady blade (``steady_blade``): its cutting forces are in equilibrium
with the centrifugal load and with the root springs, so the first-order terms of the energy
vanish, as for the cantilever.  The springs carry their steady load k q; their stiffness is
linear, their matrices unchanged.  A MatrixSection cannot be moved in its plane: a steady state
that would move it (a lag angle, a twist about an S off the pitch axis) is refused by name.
"""
from __future__ import annotations

import dataclasses
import math
import numbers
from dataclasses import dataclass

import numpy as np

from . import kernels, quadrature, sections
from .assembly import check_straight, element_parameter_table, tip_resultants
from .blade import Blade, SectionTable, TipMass, with_pitch
from .matrix_section import MatrixSection
from ..errors import InputError

# The section points (section frame, from the pitch axis) that move with a sideways shift.
POINTS = ("center_of_gravity", "neutral_axis", "shear_center")
# Newton's method on the root's motion: the central-difference step, the tolerance on the step
# and the largest step [rad, or blade lengths for a translation], the iteration limit.
DIFFERENCE_STEP = 1e-6
STEP_TOLERANCE = 1e-13
MAX_ITERATIONS = 50
MAX_STEP = 0.2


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


def held_by_springs(blade: Blade) -> bool:
    """Whether any direction of the root is free or on a spring (a hinge or Root.springs)."""
    return bool(blade.root.free)


@dataclass(frozen=True)
class RootSteadyState:
    """The steady state of a blade on its root at a rotor speed [Hz]: the root's rigid motion
    (``root_displacement`` (axial, lag, flap) [m] of the root's N and S, ``torsion_angle_deg``
    about S, ``flap_angle_deg`` (tip up) and ``lag_angle_deg`` about the hinge; zero in a
    clamped direction), the steady blade it gives (``blade``: the same blade read in the turned
    frame; module docstring) and the hinge moments there [N m] (``flap_moment``, ``lag_moment``
    of the root, about N: zero at a free hinge, the spring's otherwise)."""

    rotor_speed_hz: float
    root_displacement: tuple
    torsion_angle_deg: float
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


def _about_span(angle) -> np.ndarray:
    """Q_x: the turn of the (y, z) components about the span axis."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s], [s, c]])


def _moved_section(section, torsion: float, shift: np.ndarray, where: str):
    """The section turned by ``torsion`` [rad] more pitch, its points moved by ``shift`` (y, z)
    [m] in the blade frame."""
    if not shift.any():
        return section if torsion == 0.0 else with_pitch(
            section, section.pitch_deg + math.degrees(torsion))
    if isinstance(section, MatrixSection):
        # (no distance named: the first motion met may be a Newton probe's, not the state's)
        raise InputError(f"{where}: the steady state of the root (its lag or torsion free) "
                         "moves the blade's points in its turned frame, and a "
                         "MatrixSection cannot be moved (its 6x6 matrices refer to the pitch "
                         "axis); give classic sections (symblade.Section) or clamp the root's "
                         "lag and torsion (Root.hinge(lag=False))")
    pitch = math.radians(section.pitch_deg) + torsion
    delta = _about_span(pitch).T @ shift  # in the section frame
    return dataclasses.replace(section, pitch_deg=math.degrees(pitch), **{
        name: tuple(p + d for p, d in zip(getattr(section, name), delta)) for name in POINTS})


def _moved_blade(blade: Blade, motion: np.ndarray, shear_center: np.ndarray,
                 neutral_axis: np.ndarray) -> Blade:
    """The blade after the root's rigid motion (t_axial, t_lag, t_flap [m], torsion, flap, lag
    [rad]), read in the turned frame: the turn about the span through the root's S, then the
    flap and lag turn about the root's N (module docstring), then the translation (components
    in the turned frame).  ``shear_center``, ``neutral_axis``: the root's S and N, blade frame."""
    if not motion.any():
        return blade
    translation, torsion, flap, lag = motion[:3], *map(float, motion[3:])
    cone = math.radians(blade.precone_deg) + flap
    if not abs(cone) < 0.5 * math.pi - 1e-6:
        raise InputError(f"the steady flap angle {math.degrees(flap):.6g} deg with "
                         f"Blade.precone_deg = {blade.precone_deg!r} turns the blade onto the "
                         "rotor axis: no steady state of the hinged blade")
    # the turn about S: every point p -> Q p + shift, S fixed
    shift = np.zeros(3)
    shift[1:] = shear_center[1:] - _about_span(torsion) @ shear_center[1:]
    pivot = neutral_axis.copy()
    pivot[1:] = _about_span(torsion) @ neutral_axis[1:] + shift[1:]
    unturned = _coned(math.radians(blade.precone_deg))
    turned = _about_rotor_axis(lag) @ _coned(cone)
    in_rotor_frame = unturned @ (np.array([blade.hub_radius, 0.0, 0.0]) + pivot)
    offset = turned.T @ in_rotor_frame - pivot + translation
    hub_radius = float(offset[0] - offset[2] * math.tan(cone))
    shift[1] += offset[1]
    if blade.uniform:
        section = _moved_section(blade.section, torsion, shift[1:], "Blade.section")
    else:
        section = SectionTable(blade.section.stations, tuple(
            _moved_section(s, torsion, shift[1:], f"Blade.section.sections[{k}]")
            for k, s in enumerate(blade.section.sections)))
    tip = blade.tip_mass
    if tip is not None and shift.any():
        delta = _about_span(math.radians(blade.tip_section.pitch_deg) + torsion).T @ shift[1:]
        tip = TipMass(tip.mass, (tip.center[0], tip.center[1] + delta[0],
                                 tip.center[2] + delta[1]), tip.inertia, physical=tip.physical)
    steady = dataclasses.replace(blade, section=section, hub_radius=max(hub_radius, 0.0),
                                 precone_deg=math.degrees(cone), tip_mass=tip)
    # turned about a pivot off the axis point, a blade at the rotor axis reaches slightly
    # behind it (a negative hub radius, which the theory takes and Blade refuses as input)
    object.__setattr__(steady, "hub_radius", hub_radius)
    return steady


def _root_resultants(blade: Blade) -> np.ndarray:
    """(N, Q_y, Q_z, M_x about S, M_y, M_z about N) per Omega^2 at the root of the blade as it
    is: the loads on the root's six directions."""
    about_shear_center, points = resultants(blade, np.zeros(1))
    return np.concatenate([about_shear_center[0, :4],
                           moments_about_neutral_axis(about_shear_center, points)[0, 1:]])


# The root's six directions in the order of the motion (t_axial, t_lag, t_flap, torsion, flap,
# lag), the Root fields of their springs, and the signs taking the motion to the spring's
# deflection (the flap angle turns about -y).
DIRECTIONS = ("axial", "lag", "flap", "torsion", "flap_rotation", "lag_rotation")
DEFLECTION_SIGNS = np.array([1.0, 1.0, 1.0, 1.0, -1.0, 1.0])


def root_steady_state(blade: Blade, rotor_speed_hz: float) -> RootSteadyState:
    """The steady state of ``blade`` on its root at ``rotor_speed_hz`` [Hz] and its steady
    blade (module docstring); a clamped blade is its own steady blade, with no motion."""
    if not isinstance(blade, Blade):
        raise InputError(f"blade must be a symblade.Blade, got {type(blade).__name__}")
    if isinstance(rotor_speed_hz, bool) or not isinstance(rotor_speed_hz, numbers.Real) or \
            not abs(rotor_speed_hz) <= 1e150:
        raise InputError(f"rotor_speed_hz must be a finite number [Hz] of at most 1e150, got "
                         f"{rotor_speed_hz!r}")
    speed = float(rotor_speed_hz)
    omega_squared = (2.0 * math.pi * speed) ** 2
    springs = np.array([getattr(blade.root, name) for name in DIRECTIONS])
    # the unknown directions: free ones always, sprung ones when turning; a spring at rest
    # holds its direction at zero, a clamp always
    unknown = np.flatnonzero(np.isfinite(springs) & ((springs == 0.0) | (omega_squared > 0.0)))
    motion = np.zeros(6)
    if unknown.size:
        motion = _solve_motion(blade, speed, springs, unknown)
    steady = _moved_blade(blade, motion, *_root_points(blade))
    loads = _root_resultants(steady) * omega_squared
    return RootSteadyState(speed, tuple(float(t) for t in motion[:3]),
                           math.degrees(motion[3]), math.degrees(motion[4]),
                           math.degrees(motion[5]), steady, float(loads[4]), float(loads[5]))


def _root_points(blade: Blade) -> tuple:
    """The root's S and N in the blade frame (x = 0)."""
    _, points = resultants(blade, np.zeros(1))
    pitch = float(points["pitch"][0])
    return (in_blade_frame(float(points["eta_S"][0]), float(points["zeta_S"][0]), pitch),
            in_blade_frame(float(points["eta_N"][0]), float(points["zeta_N"][0]), pitch))


def _solve_motion(blade: Blade, speed: float, springs: np.ndarray,
                  unknown: np.ndarray) -> np.ndarray:
    """Newton's method on the root's loads minus its springs' forces (per Omega^2), the
    Jacobian by central differences, rows scaled to their largest entry; a direction the load
    does not move (a lag hinge on the rotor axis) is neutral and keeps its zero."""
    omega_squared = (2.0 * math.pi * speed) ** 2
    shear_center, neutral_axis = _root_points(blade)
    compliance = np.where(springs > 0.0, springs, 0.0) / max(omega_squared, 1e-300)
    compliance[~np.isfinite(springs)] = 0.0
    units = np.array([blade.length] * 3 + [1.0] * 3)  # a length for translations, 1 rad

    def residual(motion):
        moved = _moved_blade(blade, motion, shear_center, neutral_axis)
        return (_root_resultants(moved) - compliance * DEFLECTION_SIGNS * motion)[unknown]

    force = abs(float(_root_resultants(blade)[0])) + 1e-300
    scale = np.where(np.arange(6) < 3, force, force * blade.length)[unknown]
    motion = np.zeros(6)
    for _ in range(MAX_ITERATIONS):
        value = residual(motion)
        jacobian = np.empty((unknown.size, unknown.size))
        for j, k in enumerate(unknown):
            step = np.zeros(6)
            step[k] = DIFFERENCE_STEP * units[k]
            jacobian[:, j] = (residual(motion + step) - residual(motion - step)) / (2 * step[k])
        rows = np.abs(jacobian).max(axis=1)
        rows[rows == 0.0] = 1.0
        change = np.linalg.lstsq(jacobian / rows[:, None], -value / rows, rcond=1e-10)[0]
        # at most MAX_STEP rad (or blade lengths) a step: far from the state, the trigonometry
        # of a full step can throw the angles around the circle
        change *= min(1.0, MAX_STEP / max(float(np.max(np.abs(change) / units[unknown])), 1e-300))
        motion[unknown] += change
        if np.all(np.abs(change) <= STEP_TOLERANCE * units[unknown]) or \
                np.all(np.abs(value) <= 1e-15 * scale):
            break
    remaining = residual(motion)
    if np.any(np.abs(remaining) > 1e-9 * scale):
        names = [DIRECTIONS[k] for k in unknown]
        raise InputError(f"the blade on its root (Blade.root free or sprung in {names}) has no "
                         f"steady state at rotor_speed_hz={speed!r}: Newton's method on the "
                         f"root's loads ends at loads per Omega^2 {remaining.tolist()} (motion "
                         f"{motion.round(12).tolist()}, m and rad)")
    return motion


def steady_blade(blade: Blade, rotor_speed_hz: float) -> Blade:
    """The blade to linearise at ``rotor_speed_hz`` [Hz]: moved to its steady state on its
    root (root_steady_state) if the root is free or sprung in any direction, else the blade
    itself."""
    return root_steady_state(blade, rotor_speed_hz).blade if held_by_springs(blade) else blade
