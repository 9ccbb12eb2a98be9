"""``rotor_steady_state``: the aeroelastic steady state of a rotor blade in axial flow.

Blade element momentum theory (symblade.aero.bem) on the deformed blade, coupled to the
geometrically exact statics (symblade.static_equilibrium's solver) to convergence:

1. the blade, pitched by ``pitch_deg``, in its equilibrium (at first the undeformed blade):
   at every node of the statics mesh (3-node elements, 2 n_elements + 1 nodes) the deformed
   pitch-axis point B, the deformed chord frame R Lambda_chord and from them the position of
   the aerodynamic centre A;
2. the BEM there gives per unit span the force f at A and the moment m_A about it; at B they
   are f and m_B = m_A + (r_A - r_B) x f;
3. the statics take f as a distributed force and m_B as nodal moments (the consistent nodal
   values of a distributed moment, symblade.fem.statics.consistent_nodal_moments), both at B,
   with the centrifugal field of the rotor speed, and find the new equilibrium (Newton's
   method, warm-started from the last one).

The statics carry dead loads (fixed in the blade frame, not follower loads), so steps 1-3 are
repeated with the loads recomputed on the last deformed state until the largest change of the
nodal positions is below ``tolerance`` times the blade length and of the rotation parameters
below ``tolerance``: then loads and deflection are consistent (the loads those of the deformed
blade).  A coupling that does not converge in ``max_iterations`` raises symblade.NotConverged
with its last change; so does a BEM that does not converge (with its residual).

Pitch (``pitch_deg``, HAWC2's and HAWCStab2's sign: positive toward feather, the leading edge
turned upwind, lowering the angle of attack) turns the whole blade about its root's x axis: the
sections' pitch, or the reference axis with its twist, by -pitch_deg in symblade's sign
(symblade.Section: positive pitch turns the leading edge toward +z, downwind).
"""
from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, replace

import numpy as np

from ..aero.bem import BEMSolution, StationGeometry, solve_bem
from ..aero.sections import Aerodynamics
from ..errors import InputError, NotConverged
from ..fem import statics as fem_statics
from ..fem.angles import check_angles
from ..fem.axis import ReferenceAxis, pitch_rotations, section_frames
from ..fem.blade import Blade, SectionTable, with_pitch
from . import guards
from .statics import StaticEquilibrium, _distributed, equilibrium_of

COUPLING_TOLERANCE = 1e-8
MAX_COUPLING_ITERATIONS = 60


@dataclass(frozen=True)
class RotorSteadyState:
    """The steady state of the rotor (all blades alike) at one operating point.

    ``power_w`` [W]: the power the air delivers to the rotor, torque times rotor speed
    (negative for a helicopter: the power the rotor needs); ``thrust_n`` [N] the rotor's force
    along the rotor axis (+z tilted by the precone: downwind for a wind turbine, up for a
    helicopter); ``torque_nm`` [N m] about it, in the sense of the rotation; ``tip_displacement``
    (3,) [m] of the tip's pitch axis in the blade frame (x radial, y lag, z flap), from the
    undeformed, pitched blade; ``stations``: a pandas DataFrame, one row per node of the statics
    mesh (columns in ``STATION_COLUMNS``); ``equilibrium``: the symblade.StaticEquilibrium of
    the blade under the converged loads and the centrifugal field; ``bem``: the
    symblade.aero.bem.BEMSolution at the nodes.  ``coupling_changes``: per coupling iteration
    the largest change of the deformed state (relative: positions over the blade length,
    rotation parameters); ``blade``: the pitched blade solved; ``aerodynamics`` and
    ``air_density`` [kg/m^3] as given (the modes about the state evaluate its loads again,
    symblade.analysis.aeroelastic_modes)."""

    power_w: float
    thrust_n: float
    torque_nm: float
    tip_displacement: np.ndarray
    stations: object
    equilibrium: StaticEquilibrium
    bem: BEMSolution
    rotor_speed_hz: float
    wind_speed: float
    pitch_deg: float
    n_blades: int
    coupling_changes: tuple
    blade: Blade
    aerodynamics: Aerodynamics | None = None
    air_density: float = 1.225

    @property
    def coupling_iterations(self) -> int:
        return len(self.coupling_changes)


STATION_COLUMNS = {
    "span": "arc length of the node along the undeformed axis [m]",
    "radius": "distance of A from the rotor axis, deformed [m]",
    "axial_induction": "a = -w / V (wind turbine); for V <= 0 the induced inflow ratio -w / "
                       "(Omega R_tip)",
    "tangential_induction": "a' = -u_t / (Omega r)",
    "axial_induced_velocity": "w [m/s] along the rotor axis",
    "tangential_induced_velocity": "u_t [m/s] along the blade's motion",
    "inflow_angle_deg": "phi, the flow's angle to the rotor plane [deg]",
    "angle_of_attack_deg": "alpha [deg]",
    "relative_speed": "|W_n| [m/s]",
    "tip_loss": "the Prandtl factor F (tip and hub losses as chosen)",
    "lift_coefficient": "cl", "drag_coefficient": "cd", "moment_coefficient": "cm about A",
    "lift": "lift per unit span [N/m]", "drag": "drag per unit span [N/m]",
    "moment": "pitching moment about A per unit span [N m/m], nose-up positive",
    "force_x": "force per unit span at B, blade frame [N/m]", "force_y": "", "force_z": "",
    "moment_x": "moment about B per unit span, blade frame [N m/m]", "moment_y": "",
    "moment_z": "",
}


def pitched_blade(blade: Blade, pitch_deg: float) -> Blade:
    """The blade turned about its root's x axis by -pitch_deg (pitch_deg toward feather, see
    the module)."""
    if pitch_deg == 0.0:
        return blade
    turn = -float(pitch_deg)
    if blade.axis is not None:
        rotation = pitch_rotations(math.radians(turn))[0]
        axis = ReferenceAxis(blade.axis.points @ rotation.T, blade.axis.twist_deg + turn)
        # the splines of the turned coordinates differ from the turned spline by round-off
        # (arc length 3e-9 relative on the DTU 10 MW axis): the stations follow the new length,
        # a station at the tip exactly (a mesh node there must not fall past it by round-off)
        stretch = axis.length / blade.length
        section = blade.section
        if isinstance(section, SectionTable):
            section = SectionTable(tuple(axis.length if s == blade.length else s * stretch
                                         for s in section.stations), section.sections)
        return replace(blade, axis=axis, length=axis.length, section=section)
    if isinstance(blade.section, SectionTable):
        section = SectionTable(blade.section.stations,
                               tuple(with_pitch(s, s.pitch_deg + turn)
                                     for s in blade.section.sections))
    else:
        section = with_pitch(blade.section, blade.section.pitch_deg + turn)
    return replace(blade, section=section)


def chord_frames(blade: Blade, aerodynamics: Aerodynamics, span: np.ndarray,
                 pitch_deg: float) -> np.ndarray:
    """(n, 3, 3): the undeformed chord frames of the pitched ``blade`` at ``span`` [m]: the
    sections' own frames, or (``aerodynamics.twist_deg`` given) the axis frame turned by that
    twist and the pitch about the tangent (symblade.aero.sections)."""
    if aerodynamics.twist_deg is None:
        pitch = fem_statics.gauss_point_sections(blade, span)["pitch"]
        return section_frames(blade.axis, span, pitch)
    twist = aerodynamics.at(span).twist_deg
    turn = pitch_rotations(np.radians(twist - pitch_deg))
    if blade.axis is None:
        return turn
    return np.einsum("mij,mjk->mik", blade.axis.frames(span), turn)


def _number(name, value, positive=False):
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(value):
        raise InputError(f"rotor_steady_state: {name} must be a finite number, got {value!r}")
    if positive and value <= 0.0:
        raise InputError(f"rotor_steady_state: {name} must be positive, got {value!r}")
    return float(value)


def _simpson(lengths: np.ndarray, values: np.ndarray) -> np.ndarray:
    """The integral over the span of nodal values quadratic in each element."""
    return (lengths[:, None] / 6.0 * (values[0:-1:2] + 4.0 * values[1::2] + values[2::2])).sum(0)


def rotor_steady_state(blade: Blade, aerodynamics: Aerodynamics, rotor_speed_hz: float,
                       wind_speed: float = 0.0, pitch_deg: float = 0.0,
                       air_density: float = 1.225, n_elements: int = 64,
                       n_blades: int | None = None, tip_loss: bool = True,
                       hub_loss: bool = False, high_induction: bool = True,
                       tolerance: float = COUPLING_TOLERANCE,
                       max_iterations: int = MAX_COUPLING_ITERATIONS) -> RotorSteadyState:
    """The aeroelastic steady state of the rotor at ``rotor_speed_hz`` [Hz] in the axial flow
    ``wind_speed`` [m/s] (a wind turbine's wind; for a helicopter the negative of the climb
    speed, 0 in hover) with the blades pitched by ``pitch_deg`` [deg] (toward feather
    positive, as HAWC2's operation files) in air of ``air_density`` [kg/m^3], the blade on
    ``n_elements`` geometrically exact elements, loads at their 2 n_elements + 1 nodes.

    ``n_blades``: the number of blades (default ``aerodynamics.n_blades``); ``tip_loss``,
    ``hub_loss``: Prandtl's factors; ``high_induction``: Buhl's correction of a wind turbine's
    thrust above an axial induction of 0.4 (symblade.aero.bem).  See the module for the
    coupling; raises symblade.NotConverged when the BEM or the coupling does not converge.
    """
    if not isinstance(blade, Blade):
        raise InputError(f"rotor_steady_state: blade must be a symblade.Blade, got "
                         f"{type(blade).__name__}")
    if not isinstance(aerodynamics, Aerodynamics):
        raise InputError(f"rotor_steady_state: aerodynamics must be a symblade.Aerodynamics, "
                         f"got {type(aerodynamics).__name__}")
    speed_hz = _number("rotor_speed_hz", rotor_speed_hz)
    wind = _number("wind_speed", wind_speed)
    pitch = _number("pitch_deg", pitch_deg)
    check_angles("rotor_steady_state: pitch_deg", pitch)
    density = _number("air_density", air_density, positive=True)
    if speed_hz <= 0.0:
        raise InputError(f"rotor_steady_state: rotor_speed_hz must be positive (the BEM of a "
                         f"turning rotor), got {rotor_speed_hz!r}")
    blades = aerodynamics.n_blades if n_blades is None else n_blades
    if blades is None:
        raise InputError("rotor_steady_state: the number of blades is not known: give "
                         "n_blades= (or Aerodynamics.n_blades)")
    if isinstance(blades, bool) or not isinstance(blades, numbers.Integral) or blades < 1:
        raise InputError(f"rotor_steady_state: n_blades must be a positive integer, got "
                         f"{blades!r}")
    if isinstance(n_elements, bool) or not isinstance(n_elements, numbers.Integral) or \
            n_elements < 1:
        raise InputError(f"rotor_steady_state: n_elements must be a positive integer, got "
                         f"{n_elements!r}")
    for name, value in (("tip_loss", tip_loss), ("hub_loss", hub_loss),
                        ("high_induction", high_induction)):
        if not isinstance(value, (bool, np.bool_)):
            raise InputError(f"rotor_steady_state: {name} must be True or False, got {value!r}")
    if isinstance(max_iterations, bool) or not isinstance(max_iterations, numbers.Integral) or \
            max_iterations < 1:
        raise InputError(f"rotor_steady_state: max_iterations must be a positive integer, got "
                         f"{max_iterations!r}")
    _number("tolerance", tolerance, positive=True)
    guards.check_statics_resources(int(n_elements), caller="rotor_steady_state")
    aerodynamics.check_covers(blade.length)
    fem_statics.check_blade(blade)
    solved = pitched_blade(blade, pitch)
    model = fem_statics.build_model(solved, int(n_elements))
    sections = aerodynamics.at(model.span)
    frames0 = chord_frames(solved, aerodynamics, model.span, pitch)
    omega = 2.0 * math.pi * speed_hz
    precone = math.radians(solved.precone_deg)
    axis = np.array([math.sin(precone), 0.0, math.cos(precone)])
    hub = solved.hub_radius * np.array([1.0, 0.0, 0.0])
    offsets = sections.aerodynamic_center

    def loads_on(positions, rotations, initial):
        frames = np.einsum("mij,mjk->mik", rotations, frames0)
        arm = frames[:, :, 1] * offsets[:, :1] + frames[:, :, 2] * offsets[:, 1:]
        position = hub + positions + arm
        radii = np.linalg.norm(position - (position @ axis)[:, None] * axis, axis=1)
        geometry = StationGeometry(position, frames, sections.chord, axis,
                                   tip_radius=float(radii[-1]), hub_radius=float(radii[0]))
        bem = solve_bem(geometry, sections, omega, wind, density, int(blades), tip_loss,
                        hub_loss, high_induction, initial)
        moment_B = bem.moment_A + np.cross(arm, bem.force)
        return bem, moment_B, position

    positions = model.reference_positions
    rotations = np.broadcast_to(np.eye(3), (model.n_nodes, 3, 3))
    equilibrium, induced, changes = None, None, []
    for _ in range(max_iterations):
        bem, moment_B, position = loads_on(positions, rotations, induced)
        induced = (bem.axial_induced, bem.tangential_induced)
        loads = fem_statics.StaticLoads(
            rotor_speed_squared=omega**2, distributed=_distributed(bem.force, model),
            nodal_moments=fem_statics.consistent_nodal_moments(model.lengths, moment_B))
        new = equilibrium_of(model, loads, initial=equilibrium)
        change = max(float(np.abs(new.node_positions - positions).max()) / solved.length,
                     float(np.abs(new.gibbs - (0.0 if equilibrium is None else
                                               equilibrium.gibbs)).max()))
        changes.append(change)
        equilibrium, positions = new, new.node_positions
        rotations = new.rotation_matrices()
        if change <= tolerance:
            break
    else:
        raise NotConverged(f"rotor_steady_state: loads and deflection not consistent after "
                           f"{max_iterations} coupling iterations: the last change of the "
                           f"deformed state {changes[-1]:.3g} (tolerance {tolerance:g})")
    thrust = blades * _simpson(model.lengths, bem.force @ axis[:, None])[0]
    arm_B = hub + equilibrium.node_positions
    torque_density = np.cross(arm_B, bem.force) @ axis + moment_B @ axis
    torque = blades * _simpson(model.lengths, torque_density[:, None])[0]
    import pandas as pd

    flow_scale = wind if wind > 0.0 else omega * bem.radius[-1]
    stations = pd.DataFrame({
        "span": model.span, "radius": bem.radius,
        "axial_induction": -bem.axial_induced / flow_scale,
        "tangential_induction": -bem.tangential_induced / (omega * np.where(
            bem.radius > 0.0, bem.radius, np.inf)),
        "axial_induced_velocity": bem.axial_induced,
        "tangential_induced_velocity": bem.tangential_induced,
        "inflow_angle_deg": np.degrees(bem.inflow_angle),
        "angle_of_attack_deg": np.degrees(bem.angle_of_attack),
        "relative_speed": bem.relative_speed, "tip_loss": bem.loss_factor,
        "lift_coefficient": bem.lift_coefficient, "drag_coefficient": bem.drag_coefficient,
        "moment_coefficient": bem.moment_coefficient, "lift": bem.lift, "drag": bem.drag,
        "moment": bem.moment,
        **{f"force_{c}": bem.force[:, k] for k, c in enumerate("xyz")},
        **{f"moment_{c}": moment_B[:, k] for k, c in enumerate("xyz")}},
        columns=list(STATION_COLUMNS))
    return RotorSteadyState(
        power_w=float(torque * omega), thrust_n=float(thrust), torque_nm=float(torque),
        tip_displacement=equilibrium.displacements[-1].copy(), stations=stations,
        equilibrium=equilibrium, bem=bem, rotor_speed_hz=speed_hz, wind_speed=wind,
        pitch_deg=pitch, n_blades=int(blades), coupling_changes=tuple(changes), blade=solved,
        aerodynamics=aerodynamics, air_density=density)
