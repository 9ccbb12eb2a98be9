"""Modes of the blade linearised about its aeroelastic steady state (symblade.rotor_steady_state).

About the steady state the small motion obeys

    M q'' + (Omega G + C) q' + (K_T + K_load) q = 0:

M, G, C the mass, Coriolis and structural damping matrices of the deformed configuration and
K_T the tangent of the statics under the centrifugal field and the converged aerodynamic loads
as dead loads (symblade.analysis.deformed_modes; K_T holds the Jacobian of the dead nodal
moments, so it is not symmetric), re-solved on the modes' mesh with their shear penalty.
K_load is the load stiffness (symblade.fem.load_stiffness, (L1)), the complex-step derivative
of a load function of the deformed state, one of LOAD_MODELS:

* "follower" (the default): the steady loads follow the sections, f_b = R_b R0_b^T f0_b and
  m_b = R_b R0_b^T m0_b at each node (R the section's rotation, R0 its steady value, f0, m0
  the steady force and moment about B per unit span): the lift and drag turn with the
  deformed section frame, the pitching moment and the lever of A about B with the section;
* "quasi-steady": the sections' loads (symblade.aero.section_loads) as functions of the
  deformed state with the steady induced velocities held: besides the turning, the angle of
  attack changes with the section's rotation (the lift slope) and the relative velocity with
  its position (at A; the aeroelastic solve takes the angle at the three-quarter chord and
  adds the damping and the apparent mass that belong with it);
* "dead": no K_load, the loads fixed in the blade frame as the statics take them (for
  comparison: what the modes about the loaded blade give without the follower terms).

K_load is not symmetric (a follower load is not conservative), and the modes come from the
sparse state-space solver (symblade.linalg.state_space), structural damping carried.

The aerodynamic damping, apparent mass and wake states about the state (with the loads'
whole stiffness in place of K_load) are the aeroelastic solve's (symblade.aeroelastic_solve
with ``steady_state``, ``aerodynamic_system_about`` here); not in either: the induced
velocities' response (dynamic inflow).
"""
from __future__ import annotations

import math

import numpy as np
import scipy.sparse as sps

from . import deformed_modes
from .rotor import RotorSteadyState, chord_frames, pitched_blade
from .statics import _distributed, equilibrium_nodes, equilibrium_of

from ..aero import section_motion
from ..aero.section_loads import HeldInflow
from ..errors import InputError
from ..fem import deformed as fem_deformed
from ..fem import statics as fem_statics
from ..fem import value_cache
from ..fem.load_stiffness import (COMPLEX_STEP, band_to_sparse, gibbs_rotations, load_matrix,
                                  load_stiffness)
from ..linalg.banded import BandMatrix

LOAD_MODELS = ("follower", "quasi-steady", "dead")


def held_inflow(state: RotorSteadyState, span: np.ndarray) -> HeldInflow:
    """The load function's data of the steady state at its stations ``span`` [m]."""
    blade, aerodynamics = state.blade, state.aerodynamics
    precone = math.radians(blade.precone_deg)
    bem = state.bem
    return HeldInflow(
        sections=aerodynamics.at(span),
        chord_frames=chord_frames(blade, aerodynamics, span, state.pitch_deg),
        axial_induced=bem.axial_induced, tangential_induced=bem.tangential_induced,
        unloaded=(bem.loss_factor == 0.0) | (bem.radius == 0.0),
        rotor_axis=np.array([math.sin(precone), 0.0, math.cos(precone)]),
        rotor_speed=2.0 * math.pi * state.rotor_speed_hz, wind_speed=state.wind_speed,
        density=state.air_density, hub=blade.hub_radius * np.array([1.0, 0.0, 0.0]))


def check_state(state, rotor_speed_hz: float, n_elements: int, blade=None) -> None:
    """The steady state ``state`` given to a solve of ``blade`` at the rotor speed [Hz] on
    ``n_elements``: refused (InputError, naming what differs) unless it is a RotorSteadyState
    of that speed and mesh, and of that blade (by value: steady_state.blade itself, or the blade
    it was pitched from)."""
    if not isinstance(state, RotorSteadyState):
        raise InputError(f"steady_state must be a symblade RotorSteadyState "
                         f"(symblade.rotor_steady_state), got {type(state).__name__}")
    if state.aerodynamics is None:
        raise InputError("steady_state: the state does not hold its aerodynamics (made by "
                         "symblade.rotor_steady_state, it does)")
    if not math.isclose(rotor_speed_hz, state.rotor_speed_hz, rel_tol=1e-12, abs_tol=0.0):
        raise InputError(f"rotor_speed_hz={rotor_speed_hz!r} differs from the steady state's "
                         f"rotor speed {state.rotor_speed_hz!r} Hz")
    if n_elements != state.equilibrium.n_elements:
        raise InputError(f"n_elements={n_elements!r}: the modes about a steady state use its "
                         f"mesh, {state.equilibrium.n_elements} elements")
    if blade is not None and value_cache.digest((state.blade,)) not in (
            value_cache.digest((blade,)),
            value_cache.digest((pitched_blade(blade, state.pitch_deg),))):
        before = (f" nor that blade before its pitch of {state.pitch_deg:g} deg"
                  if state.pitch_deg else "")
        raise InputError(f"blade is not the blade steady_state was solved for "
                         f"(steady_state.blade){before}: solve the steady state of this blade")


def follower_loads(rotations0: np.ndarray, force: np.ndarray, moment: np.ndarray):
    """The load function of the "follower" model (module docstring): the steady ``force`` and
    ``moment`` (n, 3) per unit span at the sections turned by ``rotations0`` (n, 3, 3), turned
    on with the sections."""
    def loads(positions_B, rotations):
        turn = np.einsum("nij,nkj->nik", rotations, rotations0)
        return np.einsum("nij,nj->ni", turn, force), np.einsum("nij,nj->ni", turn, moment)

    return loads


def system_about(state: RotorSteadyState, coriolis: bool = True, load_model: str = "follower"):
    """((M, G, K_T, equilibrium, model, nodes), K) about the steady state: the system of
    deformed_modes.system_matrices (K_T's symmetric upper band, for the labels' energy shares)
    and K = K_T + K_load (``load_model``, one of LOAD_MODELS), the whole stiffness
    (scipy.sparse) of the eigen-solve.  The aerodynamic damping and mass are
    aerodynamic_system_about's."""
    if load_model not in LOAD_MODELS:
        raise InputError(f"load_model must be one of {', '.join(LOAD_MODELS)}, got "
                         f"{load_model!r}")
    blade = state.blade
    model = deformed_modes.modal_model(blade, state.equilibrium.n_elements)
    statics = model.statics
    omega = 2.0 * math.pi * state.rotor_speed_hz
    stations = state.stations
    force = stations[["force_x", "force_y", "force_z"]].to_numpy()
    moment = stations[["moment_x", "moment_y", "moment_z"]].to_numpy()
    loads = fem_statics.StaticLoads(
        rotor_speed_squared=omega**2, distributed=_distributed(force, statics),
        nodal_moments=fem_statics.consistent_nodal_moments(statics.lengths, moment))
    equilibrium = equilibrium_of(statics, loads, initial=state.equilibrium)
    nodes = equilibrium_nodes(equilibrium)
    tangent = fem_statics.linearise(statics, nodes, statics.loaded_table(loads, 1.0), loads,
                                    1.0).band
    stiffness = band_to_sparse(tangent)
    if load_model == "follower":
        stiffness += load_stiffness(statics, nodes, follower_loads(
            equilibrium.rotation_matrices(), force, moment))
    elif load_model == "quasi-steady":
        stiffness += load_stiffness(statics, nodes, held_inflow(state, statics.span).loads)
    mass, per_speed = fem_deformed.inertia_matrices(statics, nodes, model.inertia)
    coriolis_matrix = BandMatrix(per_speed.upper * (omega if coriolis else 0.0), skew=True)
    system = (mass, coriolis_matrix, BandMatrix(fem_deformed.general_to_upper(tangent)),
              equilibrium, model, nodes)
    return system, stiffness.tocsc()


def solve_about_steady_state(state: RotorSteadyState, rotor_speed_hz: float, n_elements: int,
                             n_modes: int, method: str, coriolis: bool, options=None,
                             memory_limit=None, load_model: str = "follower"):
    """The ModalResult about the steady state (module docstring): ``equilibrium_kind``
    "deformed", ``equilibrium`` the StaticEquilibrium on the modes' mesh, ``blade`` the
    pitched blade of the state; damped frequencies, natural frequencies and damping ratios
    (structural damping only) from the eigenvalues."""
    check_state(state, rotor_speed_hz, n_elements)
    if method == "dense":
        raise InputError("method='dense' is the Hermitian reduction of a symmetric problem; "
                         "the modes about an aeroelastic steady state (a non-symmetric load "
                         "stiffness) need method='auto', 'sparse' or 'general'")
    system, stiffness = system_about(state, coriolis, load_model)
    return deformed_modes.modal_result(state.blade, rotor_speed_hz, n_modes, method, system,
                                       options, memory_limit, stiffness=stiffness)


def rotation_rates(gibbs: np.ndarray) -> np.ndarray:
    """(n, 3, 3): the angular velocity of each node per rate of its Gibbs parameters, omega =
    Theta c' with Theta[:, k] the axial vector of (dR/dc_k) R^T (complex steps of
    gibbs_rotations, the statics' rotation matrices)."""
    rotations = gibbs_rotations(gibbs)
    out = np.empty(gibbs.shape[:1] + (3, 3))
    for k in range(3):
        perturbed = gibbs.astype(complex)
        perturbed[:, k] += 1j * COMPLEX_STEP
        skew = np.einsum("nij,nkj->nik", np.imag(gibbs_rotations(perturbed)) / COMPLEX_STEP,
                         rotations)
        out[:, :, k] = np.stack([skew[:, 2, 1], skew[:, 0, 2], skew[:, 1, 0]], axis=1)
    return out


def motion_jacobians(held: HeldInflow, nodes: np.ndarray, apparent_mass: bool = True) -> dict:
    """Per node b the derivatives of its section loads (symblade.aero.section_motion) by its
    own six values y_b (position of B, Gibbs parameters), their rates and their accelerations
    at the state ``nodes`` (n, 6) at rest: "stiffness", "damping", "mass" -> (df/dy (n, 3, 6),
    dm/dy (n, 3, 6)); "angle_fields", "angle_rates" (n, 6) the circulatory angle of attack's;
    and the state's SectionLoads ("state").  Complex steps: exact to round-off."""
    positions, gibbs = nodes[:, :3], nodes[:, 3:]
    rotations = gibbs_rotations(gibbs)
    theta = rotation_rates(gibbs)
    n = nodes.shape[0]
    out = {}
    for role in ("stiffness", "damping", "mass"):
        force, moment, angle = np.zeros((n, 3, 6)), np.zeros((n, 3, 6)), np.zeros((n, 6))
        for k in range(6):
            step = np.zeros((n, 6), dtype=complex)
            step[:, k] = 1j * COMPLEX_STEP
            if role == "stiffness":
                perturbed = nodes + step
                loads = section_motion.section_loads(held, perturbed[:, :3],
                                                     gibbs_rotations(perturbed[:, 3:]),
                                                     apparent_mass=apparent_mass)
            else:
                linear = step[:, :3]
                angular = np.einsum("nij,nj->ni", theta, step[:, 3:])
                motion = ({"velocity": linear, "angular_velocity": angular} if role == "damping"
                          else {"acceleration": linear, "angular_acceleration": angular})
                loads = section_motion.section_loads(held, positions.astype(complex), rotations,
                                                     apparent_mass=apparent_mass, **motion)
            force[:, :, k] = np.imag(loads.force) / COMPLEX_STEP
            moment[:, :, k] = np.imag(loads.moment) / COMPLEX_STEP
            angle[:, k] = np.imag(loads.angle_of_attack) / COMPLEX_STEP
        out[role] = (force, moment)
        if role != "mass":
            out["angle_fields" if role == "stiffness" else "angle_rates"] = angle
    out["state"] = section_motion.section_loads(held, positions, rotations,
                                                apparent_mass=apparent_mass)
    return out


def aerodynamic_system_about(state: RotorSteadyState, statics, nodes: np.ndarray,
                             apparent_mass: bool = True) -> tuple:
    """(matrices, wake) of the sections' loads about the steady state on the statics' free
    values (module docstring of symblade.analysis.aeroelastic): ``matrices`` role
    ("stiffness", "damping", "mass") -> scipy.sparse -dQ/dq, -dQ/dq', -dQ/dq'' (L1);
    ``wake`` = (H (n_dofs, P), A_g, A_r (P, n_dofs), rates (P,)) of the wake states at the P
    loaded nodes (symblade.analysis.aeroelastic.finite_state_modes): H the generalised forces
    of a radian of circulatory angle of attack at the node, A_g, A_r its angle of attack per
    value and rate of the node's own values, the rates 2 |W| / c."""
    held = held_inflow(state, statics.span)
    jacobians = motion_jacobians(held, nodes, apparent_mass)
    matrices = {role: load_matrix(statics, nodes, *jacobians[role])
                for role in ("stiffness", "damping", "mass")}
    loads = jacobians["state"]
    response = loads.lift_response
    forces = -load_matrix(statics, nodes, response[:, :3, None], response[:, 3:, None])
    points = np.flatnonzero(~held.unloaded & (np.arange(nodes.shape[0]) > 0))
    n_free = forces.shape[0]

    def per_point(values):
        rows = np.repeat(np.arange(points.size), 6)
        columns = (6 * (points[:, None] - 1) + np.arange(6)[None, :]).ravel()
        return sps.csr_matrix((values[points].ravel(), (rows, columns)),
                              shape=(points.size, n_free))

    wake = (forces[:, points - 1].tocsr(), per_point(jacobians["angle_fields"]),
            per_point(jacobians["angle_rates"]),
            2.0 * loads.speed[points] / held.sections.chord[points])
    return matrices, wake
