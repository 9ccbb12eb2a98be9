"""Aeroelastic modes of the blade in strip theory: the structure with its aerodynamic matrices.

About the undeformed blade (the linear element, pre-stressed by the centrifugal field) the
small motion obeys

    (M + M_n) q'' + (G + C + D_a + D_n) q' + (K + K_a + K_n) q = 0                     (E1)

with M, G, K (and the structural damping C) the structure's matrices as symblade.solve builds
them and K_a, D_a (circulatory, quasi-steady), M_n, D_n, K_n (non-circulatory, the apparent mass)
the aerodynamic matrices of symblade.theory.aerodynamics (symblade.fem.aerodynamics), not
symmetric; the sparse state-space solver (symblade.linalg.state_space) finds the eigenvalues
nearest zero.

About the aeroelastic steady state of symblade.rotor_steady_state (the BEM-loaded,
geometrically exact blade) the small motion obeys

    (M + M_a) q'' + (G + C + D_a) q' + (K_T + K_a) q = 0                                 (E2)

on the values of the statics' nodes (position of B, Gibbs parameters): M, G, C, K_T the mass,
Coriolis, structural damping and tangent matrices of the deformed configuration with the
converged loads dead (symblade.analysis.aeroelastic_modes.system_about, load model "dead"),
and K_a, D_a, M_a = -dQ/dq, -dQ/dq', -dQ/dq'' of the sections' loads as functions of each
node's motion (symblade.aero.section_motion, (M1), (M2): the strip theory of (A2)-(A7) on the
deformed section, with the steady induced velocities held), by complex steps, assembled as the
statics distribute loads ((L1), symblade.fem.load_stiffness.load_matrix).  K_a is the whole
change of the loads with the section's position and rotation: the steady loads' turning with
the section (the follower load stiffness K_load of ``solve(..., steady_state=)``) and the
change of the angle of attack and the dynamic pressure; so K_load is not added beside it.  The
wake states (A9), (A10) sit at the loaded nodes, lagging the lift's change with the angle of
attack at T.
"""
from __future__ import annotations

import dataclasses
import math
import numbers
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg
import scipy.sparse as sps
import scipy.sparse.linalg as spla

from . import aeroelastic_modes, deformed_modes, guards, modes
from .modal import (ModalResult, _damping, _VelocityMatrix, check_arguments, frequencies_of,
                    system_matrices, DEFAULT_ORDER)
from .rotor import RotorSteadyState
from ..aero.sections import Aerodynamics
from ..errors import InputError, NotConverged, NotPositiveDefinite
from ..fem import aerodynamics as fem_aerodynamics
from ..fem import steady_state as root_steady
from ..fem.kind_stiffness import kind_stiffness_matrices
from ..linalg import gyroscopic, rational_kernels, state_space, threads
from ..linalg.options import resolve

UNSTEADY_MODELS = ("finite-state", "quasi-steady")
FINITE_STATE_LIMIT = 6000  # states of the dense finite-state eigen-solve
NEWTON_STEPS = 20  # the most Newton steps of a mode of the rational eigenproblem (R1)
ROUNDING_BOUND = 1e-8  # the largest relative residual of a certified mode of (R1)
SEED_DISTANCE = 0.5  # how far, relative to |lambda|, a mode of (R1) may lie from its start
SEED_TOLERANCE = 1e-2  # the quasi-steady starts' Ritz pairs: residuals at most its square
SEED_GROWTH = 0.5  # the starts' Arnoldi process: extended by half its steps a check
LAG_STEPS = (0.25, 0.5, 0.75, 1.0)  # the wake's lag by fractions, a mode followed from its start


def _number(name: str, value, minimum=None) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or \
            not math.isfinite(value):
        raise InputError(f"{name} must be a finite number, got {value!r}")
    if minimum is not None and value < minimum:
        raise InputError(f"{name} must be at least {minimum}, got {value!r}")
    return float(value)


def flows(rotor_speed_hz: float, flow_speed: float) -> tuple:
    """(axial flow V, freestream U) [m/s] of (A2): ``flow_speed`` is the freestream of a fixed
    wing (rotor speed 0), else the axial wind of the rotor."""
    return (0.0, flow_speed) if rotor_speed_hz == 0.0 else (flow_speed, 0.0)


def aerodynamic_matrices(blade, aerodynamics, matrices, rotor_speed_hz, flow_speed,
                         air_density, apparent_mass=True) -> dict:
    """role ("stiffness", "damping", "mass") -> scipy.sparse sum of the aerodynamic matrices of
    that role on the structure's degrees of freedom (``matrices``: its BladeMatrices)."""
    return fem_aerodynamics.role_matrices(
        blade, aerodynamics, matrices.n_elements, matrices.order, matrices.root_free,
        matrices.shear_flexible, 2.0 * math.pi * rotor_speed_hz,
        *flows(rotor_speed_hz, flow_speed), air_density, apparent_mass)


def aeroelastic_solve(blade, aerodynamics, rotor_speed_hz: float = 0.0, flow_speed: float = 0.0,
                      air_density: float = 1.225, n_elements: int = 64, n_modes: int = 10,
                      unsteady: str = "finite-state", steady_state=None,
                      order: int = DEFAULT_ORDER, apparent_mass: bool = True,
                      options=None,
                      wake_points: int = fem_aerodynamics.WAKE_POINTS_PER_ELEMENT,
                      wake_roots: bool = False) -> ModalResult:
    """The ``n_modes`` aeroelastic modes of lowest natural frequency of (E1).

    ``aerodynamics``: the sections (symblade.Aerodynamics; the chord along each section's eta
    axis, A at its offset from B); ``rotor_speed_hz`` [Hz]; ``flow_speed`` [m/s]: with the rotor
    at rest the freestream of a fixed wing, along -y (toward the trailing edge of a section at
    zero pitch: the sections' pitch is their angle of attack), else the axial wind of the rotor
    along its axis (negative: climb; 0 with no inflow: hover); ``air_density`` [kg/m^3];
    ``unsteady``: the aerodynamic model, "quasi-steady" (thin-airfoil theory with the angle of
    attack at the three-quarter chord, symblade.theory.aerodynamics) or "finite-state" (the
    default: its circulatory lift through Wagner's function in Jones' approximation, two wake
    states per point, (A9), (A10); ``finite_state_modes``); ``apparent_mass``: the
    non-circulatory loads (M_n, D_n, K_n), True by default.  The pitch is the sections'
    (``Section.pitch_deg``, degrees).  ``steady_state``: None (the undeformed blade, (E1)),
    or a symblade.rotor_steady_state: the modes about that deformed, loaded state, (E2), on
    its mesh and at its rotor speed (``n_elements`` and ``rotor_speed_hz`` must be the
    state's, ``aerodynamics`` the state's own, ``flow_speed`` 0 or the state's wind speed,
    ``air_density`` the state's); the blade solved is the state's pitched blade.
    ``wake_points``: the finite-state model's points per element carrying the wake states (a
    Gauss rule, 3 by default; symblade.fem.aerodynamics.wake_matrices); about a steady state
    the states sit at the loaded nodes and ``wake_points`` must be left at its default.
    ``wake_roots``: False (the default) solves the finite-state model with its wake states
    eliminated (``rational_modes``; method "rational-finite-state", no wake roots); True
    solves the first-order system with the states by its Arnoldi process
    (``finite_state_modes``; "sparse-finite-state"), which also returns the wake's roots
    nearer zero than the modes (about a steady state either way the rational eigenproblem
    where it vouches for its modes, else the Arnoldi process).

    Returns a symblade.ModalResult: ``eigenvalues`` lambda [1/s], ``frequencies_hz`` the damped
    frequencies Im(lambda) / 2 pi, ``natural_frequencies_hz`` |lambda| / 2 pi (the order),
    ``damping_ratios`` -Re(lambda) / |lambda| (negative: unstable, kept), ``labels`` by the
    structural energy shares; ``state_eigenvalues`` (an attribute, empty for the quasi-steady
    model and without ``wake_roots``) the eigenvalues of the wake states (Im >= 0) met by the
    Arnoldi process, apart from the modes.
    """
    if not isinstance(wake_roots, (bool, np.bool_)):
        raise InputError(f"wake_roots must be True or False, got {wake_roots!r}")
    system = aeroelastic_system(blade, aerodynamics, rotor_speed_hz, flow_speed, air_density,
                                n_elements, n_modes, unsteady, steady_state, order, apparent_mass,
                                wake_points)
    if isinstance(system, StateSystem):
        return system.modes(n_modes, options)
    return system.modes(n_modes, options, wake_roots=wake_roots)


@dataclass(frozen=True)
class AeroelasticSystem:
    """The matrices of (E1) at one operating point, apart by origin: the structure's (``mass``,
    ``stiffness`` scipy.sparse, ``velocity`` the operator of G + C, ``structural_stiffness`` the
    BandMatrix K of the energy shares), the aerodynamic ones by role (``aerodynamic``, as
    ``aerodynamic_matrices``) and the wake states' coupling (``wake``, as
    symblade.fem.aerodynamics.wake_matrices; None for the quasi-steady model, without air or in
    still air)."""

    blade: object
    matrices: object
    rotor_speed_hz: float
    flow_speed: float
    mass: object
    stiffness: object
    velocity: object
    structural_stiffness: object
    aerodynamic: dict
    wake: tuple | None
    # shared by the systems at_flow_speed makes of one wing: the first-order matrix by powers
    # of the flow speed (``_first_order_powers``), built on the first scaling
    scaled_parts: dict = field(default_factory=dict, compare=False, repr=False)

    @property
    def rigid(self) -> bool:
        """A rigid mode is possible: at rotor speed 0 a root direction free without a spring
        (a hinge) has no stiffness, centrifugal or elastic."""
        root = self.blade.root
        return self.rotor_speed_hz == 0.0 and any(getattr(root, name) == 0.0
                                                  for name in root.free)

    def at_flow_speed(self, flow_speed: float) -> "AeroelasticSystem":
        """The same wing at another freestream ``flow_speed`` [m/s], without assembling again:
        with the rotor at rest the freestream U is the only speed of the strips, and the steady
        angle of attack (A3) is its direction alone, so that by dimensions every aerodynamic
        matrix of role stiffness is rho U^2 times one of U, damping rho U, mass rho (U^0); of the
        wake's coupling, the forces H scale as U^2, the angle of attack of q as U^0, of q' as
        1/U and the wake rates 2 U / c as U.  A rotor (its speed a second velocity) is refused,
        and so are negative speeds (the freestream's direction is the steady angle of attack's).
        """
        if self.rotor_speed_hz != 0.0:
            raise InputError("at_flow_speed: only a fixed wing (rotor speed 0) scales with the "
                             f"flow speed, the rotor speed is {self.rotor_speed_hz!r} Hz")
        # the steady angle of attack is the freestream's direction: a speed of the other sign
        # is another wing
        flow_speed = _number("flow_speed", flow_speed, 0.0)
        if self.flow_speed <= 0.0:
            raise InputError("at_flow_speed: scaling needs the system built at a positive flow "
                             f"speed, this one is at {self.flow_speed!r} m/s")
        ratio = flow_speed / self.flow_speed
        powers = {"stiffness": 2, "damping": 1, "mass": 0}
        aerodynamic = {role: matrix * ratio ** powers[role]
                       for role, matrix in self.aerodynamic.items()}
        wake = None
        if self.wake is not None and flow_speed != 0.0:
            forces, angles, angle_rates, rates = self.wake
            wake = (forces * ratio**2, angles, angle_rates / ratio, rates * ratio)
        elif self.wake is not None:  # still air: the states have no rate, the model none
            aerodynamic = {"mass": aerodynamic["mass"]} if "mass" in aerodynamic else {}
        if self.wake is not None and not self.scaled_parts:
            self.scaled_parts.update(_first_order_powers(self))
        return dataclasses.replace(self, flow_speed=flow_speed, aerodynamic=aerodynamic,
                                   wake=wake)

    def modes(self, n_modes: int, options=None, start=None,
              wake_roots: bool = False) -> ModalResult:
        """The ``n_modes`` modes of lowest natural frequency (symblade.aeroelastic_solve).
        ``start``: with the wake states, the Arnoldi start vector (``finite_state_modes``; from
        a neighbouring point's ``first_order_vectors``, ``krylov_start``).  With the wake
        states the result carries ``first_order_vectors``, the modes' vectors x of the
        first-order system (``finite_state_system``), else None.  With the wake states the
        modes come from the rational eigenproblem (``rational_modes``, the wake eliminated;
        its ``state_eigenvalues`` empty) where it vouches for them, else (and with
        ``wake_roots``, or a wing scaled to its flow speed) from the Arnoldi process of
        ``finite_state_modes``, whose wake roots met on the way are ``state_eigenvalues``."""
        options = resolve(options)
        matrices, blade = self.matrices, self.blade
        guards.check_mode_count(blade, matrices.n_elements, n_modes, matrices.order)
        mass = self.mass + self.aerodynamic.get("mass", 0.0 * self.mass)
        stiffness = (self.stiffness + self.aerodynamic.get("stiffness", 0.0 * self.mass)).tocsc()
        velocity, aero_damping = self.velocity, self.aerodynamic.get("damping")
        n = stiffness.shape[0]
        state_eigenvalues, first_order = np.zeros(0, dtype=complex), None

        def dense_velocity():
            return velocity.toarray() + (0.0 if aero_damping is None else aero_damping.toarray())

        with threads.budget(options.threads):
            if self.wake is not None:
                first_order_system = None
                if self.scaled_parts:  # a scaled wing: A = sum_p (U / U_0)^p A_p
                    parts = self.scaled_parts
                    ratio = self.flow_speed / parts["flow_speed"]
                    data = sum(ratio**power * values for power, values in parts["data"].items())
                    pattern = parts["pattern"]
                    first_order_system = (sps.csc_matrix((data, pattern.indices, pattern.indptr),
                                                         shape=pattern.shape), parts["B"])
                velocity_matrix = None if first_order_system else \
                    _sparse_velocity(velocity, aero_damping)
                rational = None
                if first_order_system is None and not wake_roots:
                    rational = rational_modes(mass, velocity_matrix, stiffness, self.wake,
                                              n_modes, options)
                if rational is not None:
                    (eigenvalues, vectors, first_order), method = rational, \
                        "rational-finite-state"
                    vectors = state_space.normalised(vectors, mass)
                else:
                    eigenvalues, vectors, state_eigenvalues, method, first_order = \
                        finite_state_modes(mass, velocity_matrix, stiffness, self.wake,
                                           n_modes, options, start=start,
                                           system=first_order_system)
            elif 2 * n <= 4 * n_modes + 20 or self.rigid:
                reason = ("a root hinge without a spring at rotor speed 0 leaves a rigid mode "
                          "(a singular stiffness), which the dense companion form solves"
                          if self.rigid else "a small aeroelastic system is solved by the dense "
                          "companion form")
                pairs = gyroscopic.solve_general(mass.toarray(), dense_velocity(),
                                                 stiffness.toarray(), n_modes, options,
                                                 reason=reason,
                                                 rigid_possible=self.rigid or None)
                eigenvalues, vectors, method = pairs.eigenvalues, pairs.vectors, pairs.method
            else:
                if velocity.strain:  # the strain damping is full: its own product
                    def product(x):
                        total = velocity @ x
                        return total if aero_damping is None else total + aero_damping @ x

                    operator = _Operator(product, n)
                else:  # on one band with the mass: the solver's fused product
                    operator = _sparse_velocity(velocity, aero_damping)
                pairs = state_space.solve_state_space(mass.tocsr(), operator, stiffness, n_modes,
                                                      None, options)
                eigenvalues, vectors, method = pairs.eigenvalues, pairs.vectors, pairs.method
        frequencies, natural, ratios = frequencies_of(eigenvalues)
        order_ = np.argsort(natural, kind="stable")
        eigenvalues, vectors = eigenvalues[order_], vectors[:, order_]
        first_order = None if first_order is None else first_order[:, order_]
        frequencies, natural, ratios = frequencies[order_], natural[order_], ratios[order_]
        index = matrices.nodal_indices
        padded = np.vstack([vectors, np.zeros((1, vectors.shape[1]))])
        shapes = padded[index].transpose(2, 0, 1)
        shares = modes.participation(vectors, self.structural_stiffness, matrices.dof_components,
                                     kind_stiffness_matrices(matrices))
        labels, sources = modes.label_modes(shares, shapes, matrices.node_positions,
                                            not matrices.shear_flexible)
        result = ModalResult(blade=blade, rotor_speed_hz=self.rotor_speed_hz,
                             n_elements=matrices.n_elements, order=matrices.order,
                             frequencies_hz=frequencies, mode_shapes=shapes,
                             node_positions=matrices.node_positions, method=method,
                             vectors=vectors, participation=shares, labels=tuple(labels),
                             label_sources=tuple(sources), natural_frequencies_hz=natural,
                             damping_ratios=ratios, eigenvalues=eigenvalues)
        object.__setattr__(result, "state_eigenvalues", state_eigenvalues)
        object.__setattr__(result, "first_order_vectors", first_order)
        return result


def aeroelastic_system(blade, aerodynamics, rotor_speed_hz: float = 0.0, flow_speed: float = 0.0,
                       air_density: float = 1.225, n_elements: int = 64, n_modes: int = 10,
                       unsteady: str = "finite-state", steady_state=None,
                       order: int = DEFAULT_ORDER, apparent_mass: bool = True,
                       wake_points: int = fem_aerodynamics.WAKE_POINTS_PER_ELEMENT
                       ) -> AeroelasticSystem:
    """The matrices of (E1) (an AeroelasticSystem; its ``modes`` solve them), arguments as
    symblade.aeroelastic_solve (each checked here)."""
    speed = check_arguments(blade, rotor_speed_hz, n_elements, n_modes, order, "auto", True)
    if speed < 0.0:  # (the sections' lift and drag take the sense of rotation as given)
        raise InputError(f"rotor_speed_hz must not be negative with aerodynamics (the blade "
                         f"moves leading edge first), got {rotor_speed_hz!r}")
    if not isinstance(aerodynamics, Aerodynamics):
        raise InputError(f"aerodynamics must be a symblade.Aerodynamics, got "
                         f"{type(aerodynamics).__name__}")
    aerodynamics.check_covers(blade.length)
    flow_speed = _number("flow_speed", flow_speed)
    air_density = _number("air_density", air_density, 0.0)
    if unsteady not in UNSTEADY_MODELS:
        raise InputError(f"unsteady must be one of {', '.join(UNSTEADY_MODELS)}, got "
                         f"{unsteady!r}")
    if not isinstance(apparent_mass, (bool, np.bool_)):
        raise InputError(f"apparent_mass must be True or False, got {apparent_mass!r}")
    fem_aerodynamics.wake_rule(wake_points)  # refused here, before the assembly
    if steady_state is not None:
        check_state_flow(steady_state, aerodynamics, flow_speed, air_density)
        aeroelastic_modes.check_state(steady_state, speed, n_elements, blade)
        if wake_points != fem_aerodynamics.WAKE_POINTS_PER_ELEMENT:
            raise InputError(f"wake_points={wake_points!r}: about a steady state the wake states "
                             "sit at the loaded nodes; leave wake_points at its default")
        return StateSystem(steady_state, unsteady, apparent_mass)
    guards.check_speed(speed)
    omega = 2.0 * math.pi * speed
    steady = root_steady.steady_blade(blade, speed)
    matrices = guards.checked_assemble(steady, n_elements, order)
    M, G, K = system_matrices(matrices, speed, declared_damping=False)
    aero = aerodynamic_matrices(steady, aerodynamics, matrices, speed, flow_speed, air_density,
                                apparent_mass)
    velocity = _VelocityMatrix([G, *(_damping(matrices, blade, omega) or [])])
    still = speed == 0.0 and flow_speed == 0.0
    wake = None
    if unsteady == "finite-state" and not still and air_density > 0.0:
        wake = fem_aerodynamics.wake_matrices(
            steady, aerodynamics, matrices.n_elements, matrices.order, matrices.root_free,
            matrices.shear_flexible, omega, *flows(speed, flow_speed), air_density, wake_points)
    parts = [*aero.values(), *([] if wake is None else wake[:3])]
    if not all(np.all(np.isfinite(part.data if sps.issparse(part) else np.asarray(part)))
               for part in parts):
        raise InputError(f"the aerodynamic loads overflow: air_density={air_density!r} kg/m^3 "
                         f"with flow_speed={flow_speed!r} m/s and rotor_speed_hz="
                         f"{rotor_speed_hz!r} give dynamic pressures beyond floating point")
    return AeroelasticSystem(blade=blade, matrices=matrices, rotor_speed_hz=speed,
                             flow_speed=flow_speed, mass=M.to_sparse(), stiffness=K.to_sparse(),
                             velocity=velocity, structural_stiffness=K, aerodynamic=aero,
                             wake=wake)


def check_state_flow(state, aerodynamics, flow_speed: float, air_density: float) -> None:
    """The flow of a solve about ``state`` is the state's: its aerodynamics, its wind
    (``flow_speed`` 0, the default, or the state's wind speed) and its air density."""
    if not isinstance(state, RotorSteadyState):
        raise InputError(f"steady_state must be a symblade RotorSteadyState "
                         f"(symblade.rotor_steady_state), got {type(state).__name__}")
    if aerodynamics is not state.aerodynamics:
        raise InputError("aerodynamics: the solve about a steady state takes the state's own "
                         "aerodynamics (steady_state.aerodynamics), got another")
    if flow_speed not in (0.0, state.wind_speed):
        raise InputError(f"flow_speed={flow_speed!r} differs from the steady state's wind speed "
                         f"{state.wind_speed!r} m/s (give 0 or the state's)")
    if not math.isclose(air_density, state.air_density, rel_tol=1e-12):
        raise InputError(f"air_density={air_density!r} differs from the steady state's "
                         f"{state.air_density!r} kg/m^3")


def system_about_state(state, apparent_mass: bool = True):
    """(system, mass, velocity parts, aerodynamic damping, stiffness, wake) of (E2) about the
    steady state: ``system`` deformed_modes' (M, G, K_T, equilibrium, model, nodes) of
    aeroelastic_modes.system_about with the loads dead (no K_load: the aerodynamic stiffness
    holds the loads' turning), mass M + M_a (scipy.sparse), the velocity parts (G and the
    structural damping, band terms), D_a (scipy.sparse), the stiffness K_T + K_a and the wake
    coupling (aeroelastic_modes.aerodynamic_system_about)."""
    system, stiffness = aeroelastic_modes.system_about(state, load_model="dead")
    M, G, K, equilibrium, model, nodes = system
    aero, wake = aeroelastic_modes.aerodynamic_system_about(state, model.statics, nodes,
                                                            apparent_mass)
    damping = deformed_modes.damping_matrices(state.blade, model, nodes, M) or []
    return (system, (M.to_sparse() + aero["mass"]).tocsr(), [G, *damping], aero["damping"],
            (stiffness + aero["stiffness"]).tocsc(), wake)


@dataclass(frozen=True)
class StateSystem:
    """The aeroelastic system (E2) about a steady state (``system_about_state``)."""

    state: object
    unsteady: str
    apparent_mass: bool

    def modes(self, n_modes: int, options=None, start=None) -> ModalResult:
        """The ``n_modes`` modes of lowest natural frequency (``solve_about_state``)."""
        return solve_about_state(self.state, n_modes, self.unsteady, self.apparent_mass,
                                 resolve(options))


def solve_about_state(state, n_modes: int, unsteady: str, apparent_mass: bool,
                      options) -> ModalResult:
    """The aeroelastic modes of (E2) about the steady state (aeroelastic_solve): with the
    wake states the rational eigenproblem (``rational_modes``) where it vouches for its modes,
    else the Arnoldi process of the first-order system (``finite_state_modes``)."""
    system, mass, velocity_parts, aero_damping, stiffness, wake = system_about_state(
        state, apparent_mass)
    velocity = _VelocityMatrix(velocity_parts)
    n = stiffness.shape[0]
    if n_modes > n:
        raise InputError(f"n_modes must be between 1 and {n} (the free nodal values of the "
                         f"steady state's {state.equilibrium.n_elements} elements), got "
                         f"{n_modes!r}")
    state_eigenvalues = np.zeros(0, dtype=complex)
    with threads.budget(options.threads):
        if unsteady == "finite-state" and wake[3].size:
            damping = sps.csr_matrix(velocity.toarray()) + aero_damping
            rational = rational_modes(mass, damping, stiffness, wake, n_modes, options)
            if rational is not None:
                eigenvalues, vectors, _ = rational
                vectors, method = state_space.normalised(vectors, mass), "rational-finite-state"
            else:
                eigenvalues, vectors, state_eigenvalues, method, _ = finite_state_modes(
                    mass, damping, stiffness, wake, n_modes, options)
        elif 2 * n <= 4 * n_modes + 20:
            pairs = gyroscopic.solve_general(mass.toarray(), velocity.toarray()
                                             + aero_damping.toarray(), stiffness.toarray(),
                                             n_modes, options, reason="a small aeroelastic "
                                             "system is solved by the dense companion form",
                                             rigid_possible=False)  # (a clamped root)
            eigenvalues, vectors, method = pairs.eigenvalues, pairs.vectors, pairs.method
        else:
            operator = _Operator(lambda x: velocity @ x + aero_damping @ x, n)
            pairs = state_space.solve_state_space(mass, operator, stiffness, n_modes, None,
                                                  options)
            eigenvalues, vectors, method = pairs.eigenvalues, pairs.vectors, pairs.method
    _, natural, _ = frequencies_of(eigenvalues)
    order_ = np.argsort(natural, kind="stable")
    pairs = gyroscopic.Eigenpairs(natural[order_] * 2.0 * math.pi, vectors[:, order_], method,
                                  eigenvalues[order_])
    result = deformed_modes.result_of_pairs(state.blade, state.rotor_speed_hz, system, pairs,
                                            True)
    object.__setattr__(result, "state_eigenvalues", state_eigenvalues)
    return result


def finite_state_system(M, D, K, wake) -> tuple:
    """(A, B) scipy.sparse of the structure with two wake states per point (symblade.theory.
    aerodynamics (A9), (A10)) as the first-order system A x = lambda B x, x = (q, v, z_1, z_2):

        q' = v,
        M v' = -K q - D v + H (-(A_1 + A_2) alpha + S sum_k A_k beta_k z_k),
        z_k' = -beta_k S z_k + alpha,      alpha = A_g q + A_r v,

    (K, D the quasi-steady matrices, whose circulatory lift is H alpha; S the points' wake rates
    2 |W| / c), B = diag(I, M, I, I).  The states couple only locally (H, A_g, A_r hold one
    element's degrees of freedom per point), so A keeps the band of the structure plus the
    points' rows and columns."""
    forces, angles, angle_rates, rates = wake
    (a1, b1), (a2, b2) = fem_aerodynamics.wagner_jones()
    M, D, K = (sps.csr_matrix(X) for X in (M, D, K))
    H, Ag, Ar = (sps.csr_matrix(X) for X in (forces, angles, angle_rates))
    n, p = K.shape[0], rates.size
    identity, states = sps.identity(n, format="csr"), sps.identity(p, format="csr")
    A = sps.bmat([
        [None, identity, None, None],
        [-K - (a1 + a2) * (H @ Ag), -D - (a1 + a2) * (H @ Ar), H @ sps.diags(a1 * b1 * rates),
         H @ sps.diags(a2 * b2 * rates)],
        [Ag, Ar, sps.diags(-b1 * rates), None],
        [Ag, Ar, None, sps.diags(-b2 * rates)]], format="csc")
    B = sps.block_diag([identity, M, states, states], format="csr")
    return A, B


def _first_order_powers(system) -> dict:
    """The first-order matrix A of ``finite_state_system`` for a fixed wing at the flow speed U
    as sum_p (U / U_0)^p A_p (U_0 the system's speed; the powers of AeroelasticSystem.
    at_flow_speed): "data" power -> A_p's values on the common CSC "pattern", "B", "flow_speed"
    U_0.  In the rows of q'' the structure is power 0, the circulatory damping and
    H A_r 1, the aerodynamic stiffness and H A_g 2, the states' lift H S 3; in the states' rows
    A_g is power 0, A_r -1, the rates S 1."""
    forces, angles, angle_rates, rates = system.wake
    (a1, b1), (a2, b2) = fem_aerodynamics.wagner_jones()
    n, p = system.stiffness.shape[0], rates.size
    H, Ag, Ar = (sps.csr_matrix(X) for X in (forces, angles, angle_rates))
    zero = {(n, n): sps.csr_matrix((n, n)), (n, p): sps.csr_matrix((n, p)),
            (p, n): sps.csr_matrix((p, n)), (p, p): sps.csr_matrix((p, p))}
    aero = {role: system.aerodynamic.get(role, zero[n, n]) for role in ("stiffness", "damping")}

    def blocks(vq=None, vv=None, vz1=None, vz2=None, zq=None, zv=None, z1=None, z2=None,
               qv=None):
        rows = [[zero[n, n], qv, zero[n, p], zero[n, p]], [vq, vv, vz1, vz2],
                [zq, zv, z1, zero[p, p]], [zq, zv, zero[p, p], z2]]
        shapes = ((n, n), (n, n), (n, p), (n, p))
        heights = (n, n, p, p)
        return sps.bmat([[block if block is not None else zero[heights[i], shapes[j][1]]
                          for j, block in enumerate(row)] for i, row in enumerate(rows)],
                        format="csc")

    velocity = sps.csr_matrix(system.velocity.toarray())
    parts = {
        0: blocks(qv=sps.identity(n, format="csr"), vq=-system.stiffness, vv=-velocity, zq=Ag),
        1: blocks(vv=-aero["damping"] - (a1 + a2) * (H @ Ar), z1=sps.diags(-b1 * rates),
                  z2=sps.diags(-b2 * rates)),
        2: blocks(vq=-aero["stiffness"] - (a1 + a2) * (H @ Ag)),
        3: blocks(vz1=H @ sps.diags(a1 * b1 * rates), vz2=H @ sps.diags(a2 * b2 * rates)),
        -1: blocks(zv=Ar),
    }
    pattern = sum(abs(part) for part in parts.values()).tocsc()
    pattern.eliminate_zeros()
    pattern.sort_indices()
    rows, columns = pattern.nonzero()
    data = {power: np.asarray(part.tocsr()[rows, columns]).ravel()
            for power, part in parts.items()}
    # nonzero() walks CSR order; the values are wanted in the pattern's CSC order
    order = np.lexsort((rows, columns))
    mass = system.mass + system.aerodynamic.get("mass", 0.0 * system.mass)
    identity = sps.identity(n, format="csr")
    states = sps.identity(p, format="csr")
    return dict(data={power: values[order] for power, values in data.items()},
                pattern=pattern, flow_speed=system.flow_speed,
                B=sps.block_diag([identity, mass, states, states], format="csr"))


def _wake_roots(values, x, wake, n, complete) -> np.ndarray:
    """The eigenvalues of the first-order system (columns x, as finite_state_system orders them)
    that are the wake's: those whose states' lift, |S sum_k A_k beta_k z_k|, exceeds twice their
    angle of attack's |alpha| (a structural mode drives the states: there the ratio is
    |sum_k A_k beta_k S / (lambda + beta_k S)|, at most A_1 + A_2 = 0.5 for Re lambda >= 0), or
    that are real and lie between the wake's poles -beta_2 S and -beta_1 S.  The coupling can
    push a wake root out of its poles' interval toward zero; nearer zero than -beta_1 S / 2 it
    is kept as the static mode, the one that diverges.  ``complete`` (every eigenvalue at hand):
    the wake has 2 P roots (P points), and while fewer are found the real roots below
    -beta_1 S / 2, the largest ratio first, are the wake's; else (a part of the spectrum) every
    real root below -beta_1 S / 2 is."""
    forces, angles, angle_rates, rates = wake
    (a1, b1), (a2, b2) = fem_aerodynamics.wagner_jones()
    p = rates.size
    q, z1, z2 = x[:n], x[2 * n:2 * n + p], x[2 * n + p:]
    alpha = angles @ q + angle_rates @ (q * values[None, :])
    lift = rates[:, None] * (a1 * b1 * z1 + a2 * b2 * z2)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.linalg.norm(lift, axis=0) / np.linalg.norm(alpha, axis=0)
    ratio = np.nan_to_num(ratio, nan=0.0)  # no angle of attack and no states' lift: structural
    # a mode whose angle of attack cancels to rounding (a pure lag mode in hover at zero pitch)
    # and whose states' lift is as small does not drive the wake: its ratio is rounding over
    # rounding, and the mode stays structural
    rounding = 1e-9 * np.linalg.norm(q, axis=0) * (
        float(abs(angles).sum(axis=1).max()) + float(abs(angle_rates).sum(axis=1).max())
        * np.abs(values))
    ratio[(np.linalg.norm(alpha, axis=0) <= rounding) &
          (np.linalg.norm(lift, axis=0) <= rounding * rates.max())] = 0.0
    roots = ratio > 2.0
    # a real root among the wake's poles is the wake's, however strongly the structure joins in
    real = np.abs(values.imag) <= 1e-9 * np.abs(values)
    roots |= real & (values.real >= -b2 * rates.max()) & (values.real <= -b1 * rates.min())
    pushed = real & ~roots & (values.real < -0.5 * b1 * rates.min())
    if not complete:
        return roots | pushed
    # a real one the structure has pushed out of the poles' interval toward zero is taken,
    # largest ratio first, while the wake holds fewer than its 2 P roots
    missing = 2 * p - int(np.count_nonzero(roots))
    candidates = np.flatnonzero(pushed)
    roots[candidates[np.argsort(-ratio[candidates], kind="stable")][:max(missing, 0)]] = True
    return roots


def finite_state_modes(M, D, K, wake, n_modes: int, options=None, dense: bool = False,
                       start=None, system=None) -> tuple:
    """(eigenvalues, q vectors (n, n_modes), wake eigenvalues, method, x vectors (the first-order
    system's, (size, n_modes))) of the first-order system of ``finite_state_system``: the
    ``n_modes`` structural modes of smallest |lambda| (Im >= 0), the wake's roots
    (``_wake_roots``) apart.  By shift-invert about zero (x -> A^-1 B x, one
    sparse LU factor of A, symblade.linalg.state_space.arnoldi) extended until the wanted
    structural Ritz pairs have converged: the wake's roots, real and nearer zero than the
    structure's, come first and are skipped, and only those found are returned.  Where the wake
    rates are one (a uniform wing) its roots crowd at the two poles and cost a few steps; where
    they spread (a rotor: 2 |W| / c grows with the radius) every root nearer zero than the
    wanted modes is found on the way, up to 2 P + 4 n_modes + 40 steps.  ``dense``: all
    eigenvalues by the dense eigen-solver (the reference; at most FINITE_STATE_LIMIT states),
    where every wake root is among them.  ``start``: the Arnoldi process's first vector (default
    a fixed random one), e.g. ``krylov_start`` of the modes of a neighbouring operating point.
    ``system``: (A, B) of ``finite_state_system`` already built (D then unused)."""
    A, B = finite_state_system(M, D, K, wake) if system is None else system
    n, size, rates = K.shape[0], A.shape[0], wake[3]
    mass = sps.csr_matrix(M)
    if dense:
        if size > FINITE_STATE_LIMIT:
            raise InputError(f"the finite-state aeroelastic system has {size} states, the dense "
                             f"solver takes at most {FINITE_STATE_LIMIT}: use fewer n_elements")
        full = A.toarray()
        # B = diag(I, M, I, I): the standard eigenproblem of B^-1 A (M not singular; about a
        # steady state the apparent mass M_a leaves it unsymmetric: an LU solve, not Cholesky's)
        full[n:2 * n] = scipy.linalg.lu_solve(scipy.linalg.lu_factor(mass.toarray()),
                                              full[n:2 * n])
        values, vectors = np.linalg.eig(full)
        finite = np.isfinite(values)
        values, vectors = values[finite], vectors[:, finite]
        wake_roots = _wake_roots(values, vectors, wake, n, complete=True)
        upper = values.imag >= -1e-9 * np.abs(values)
        structural = np.flatnonzero(~wake_roots & upper)
        structural = structural[np.argsort(np.abs(values[structural]), kind="stable")][:n_modes]
        states = values[wake_roots & upper]
        method = "dense-finite-state"
    else:
        # rows, then columns, equilibrated (K's scale against the identity's): the plain LU
        # solve would leave the eigenvalues a few digits short
        A = sps.csc_matrix(A)
        A.sum_duplicates()
        largest = np.zeros(size)
        np.maximum.at(largest, A.indices, np.abs(A.data))
        rows = 1.0 / largest
        scaled = A.data * rows[A.indices]
        # A is not singular: no column is empty
        columns = 1.0 / np.maximum.reduceat(np.abs(scaled), A.indptr[:-1])
        scaled *= np.repeat(columns, np.diff(A.indptr))
        try:
            factor = spla.splu(sps.csc_matrix((scaled, A.indices, A.indptr), shape=A.shape))
        except RuntimeError as error:  # "Factor is exactly singular"
            raise NotPositiveDefinite(f"the finite-state system is singular ({error})") from None
        tolerance = resolve(options).tol**2
        found = {}

        def choose(theta, ritz, residual):
            # Ritz values mu = 1 / lambda; one of each conjugate pair (Im lambda >= 0)
            upper = np.flatnonzero(theta.imag <= 1e-9 * np.abs(theta))
            values = 1.0 / theta[upper]
            roots = _wake_roots(values, ritz(upper), wake, n, complete=False)
            converged = residual[upper] <= tolerance * np.abs(theta[upper])
            found["states"] = values[roots & converged]
            structural = upper[~roots]
            return structural[np.argsort(-np.abs(theta[structural]), kind="stable")][:n_modes]

        def step(x):
            return columns * factor.solve(rows * (B @ x))

        theta, vectors = state_space.arnoldi(step, size, n_modes,
                                             resolve(options), choose=choose,
                                             limit=min(size, max(8 * n_modes + 120, 300,
                                                                 2 * rates.size + 4 * n_modes
                                                                 + 40)),
                                             start=start)
        values = 1.0 / theta
        structural = np.arange(values.size)
        states = found.get("states", np.zeros(0, dtype=complex))
        method = "sparse-finite-state"
    if structural.size < n_modes:
        raise InputError(f"the finite-state system has {structural.size} structural modes, "
                         f"n_modes={n_modes} were asked for")
    return (values[structural], state_space.normalised(vectors[:n][:, structural], mass),
            states[np.argsort(np.abs(states), kind="stable")], method, vectors[:, structural])


class RationalProblem:
    """The finite-state eigenproblem with the wake states eliminated point by point: for an
    eigenvalue lambda each point's states are z_k = alpha / (lambda + beta_k S) ((A10) with
    z_k' = lambda z_k), and the first-order system of ``finite_state_system`` is the rational
    eigenproblem T(lambda) q = 0 on the structure's degrees of freedom,

        T(lambda) = lambda^2 M + lambda D + K + H diag(phi(lambda)) (A_g + lambda A_r),      (R1)
        phi_p(lambda) = sum_k A_k lambda / (lambda + beta_k S_p),

    (the lift's lag behind its quasi-steady value H alpha, Wagner's function in Jones'
    approximation), T'(lambda) = 2 lambda M + D + H diag(phi') (A_g + lambda A_r)
    + H diag(phi) A_r, phi_p' = sum_k A_k beta_k S_p / (lambda + beta_k S_p)^2.  H, A_g, A_r
    hold one element's degrees of freedom per point, so T keeps the structure's band; its
    values at a lambda are one compiled pass over the band entries of M, D, K and the points'
    entries of H A_g and H A_r (symblade.linalg.rational_kernels), factorised as a band, and
    its products with q one compiled sparse product of the rows of M, D, K, A_g, A_r."""

    def __init__(self, M, D, K, wake):
        forces, angles, angle_rates, rates = wake
        (self.a1, self.b1), (self.a2, self.b2) = fem_aerodynamics.wagner_jones()
        self.rates = np.asarray(rates, dtype=float)
        self.lag = 1.0
        self.n = n = K.shape[0]
        # on the coordinates q = S u, S = diag(K)^-1/2: the displacements' and the rotations'
        # stiffnesses (orders of magnitude apart on a fine mesh) brought to one, so that the
        # LU solves and the residuals keep their digits
        self.scaling = scaling = 1.0 / np.sqrt(np.abs(sps.csr_matrix(K).diagonal()))
        # each matrix's entries once, scaled (no scipy.sparse matrix built per scaling), its
        # explicit zeros left out (a band by diagonals holds them; they would widen T's band)
        entries = []
        for X in (M, D, K):
            X = sps.coo_matrix(X)
            kept = X.data != 0.0
            rows, columns = X.row[kept], X.col[kept]
            entries.append((rows, columns, X.data[kept] * scaling[rows] * scaling[columns]))
        forces = sps.csc_matrix(forces, copy=True)
        forces.sum_duplicates()
        forces.data = forces.data * scaling[forces.indices]
        # A_g and A_r on one pattern (the real and imaginary parts of A_g + i A_r)
        angles = sps.csr_matrix(angles + 1j * angle_rates)
        angles.sum_duplicates()
        angles.data = angles.data * scaling[angles.indices]
        points = self.rates.size
        angle_rows = np.repeat(np.arange(points), np.diff(angles.indptr))
        # the rows of M, D, K, A_g, A_r as one matrix and H's as another: one compiled
        # product each per evaluation (rational_kernels)
        self.rows = rational_kernels.RealRows(sps.csr_matrix(
            (np.concatenate([*(values for _, _, values in entries), angles.data.real,
                             angles.data.imag]),
             (np.concatenate([*(rows + k * n for k, (rows, _, _) in enumerate(entries)),
                              angle_rows + 3 * n, angle_rows + 3 * n + points]),
              np.concatenate([*(columns for _, columns, _ in entries), angles.indices,
                              angles.indices]))), shape=(3 * n + 2 * points, n)))
        self.force_rows = rational_kernels.RealRows(forces)
        self.force_columns = rational_kernels.RealRows(forces.T)
        # the outer products H[:, p] A[p, :] of every point: each entry of H's column p with
        # each entry of A_g's and A_r's row p
        force_points = np.repeat(np.arange(points), np.diff(forces.indptr))
        repeats = np.diff(angles.indptr)[force_points]
        force_entry = np.repeat(np.arange(forces.nnz), repeats)
        within = np.arange(force_entry.size) - np.repeat(np.cumsum(repeats) - repeats, repeats)
        angle_entry = angles.indptr[force_points[force_entry]] + within
        # an explicit zero of H or A (an element's degree of freedom that a point's lift or
        # angle does not reach) adds nothing to T: left out, so that it does not widen the band
        products = forces.data[force_entry] * angles.data[angle_entry]
        kept = products != 0.0
        force_entry, angle_entry, products = force_entry[kept], angle_entry[kept], products[kept]
        wake_rows, wake_columns = forces.indices[force_entry], angles.indices[angle_entry]
        # T's band (LAPACK's storage of a band LU: kl extra rows for the pivots' fill), its
        # entry (i, j) at row kl + ku + i - j, column j, in Fortran order (zgbtrf's own, no
        # copy on the call)
        offsets = np.concatenate([*(rows - columns for rows, columns, _ in entries),
                                  wake_rows - wake_columns])
        self.lower, self.upper = state_space.offset_limits(offsets)
        height = 2 * self.lower + self.upper + 1
        self.band_shape = (height, n)

        def flat(rows, columns):
            return (self.lower + self.upper + rows - columns) + height * columns

        # M, D, K's values at their band positions (each once) and the wake term's entries
        # H[i, p] A_g[p, j], H[i, p] A_r[p, j] at theirs with their point p
        values = np.array([np.bincount(flat(rows, columns), weights=data, minlength=height * n)
                           for rows, columns, data in entries])
        self.positions = np.flatnonzero(np.any(values != 0.0, axis=0))
        self.structure = np.ascontiguousarray(values[:, self.positions])
        self.wake_positions = flat(wake_rows, wake_columns).astype(np.int64)
        self.wake_points = force_points[force_entry].astype(np.int64)
        self.wake_angles = np.ascontiguousarray(products.real)
        self.wake_angle_rates = np.ascontiguousarray(products.imag)
        self.jones = np.array([self.a1, self.b1, self.a2, self.b2])

    def factor(self, value, storage=None):
        """A solver of T(lambda) X = B (a function of B, by columns; its ``storage`` the band
        array it holds): the band LU factor of T with partial pivoting (LAPACK zgbtrf,
        zgbtrs), overwriting ``storage`` (a solver's, no longer used; else a new array);
        NotPositiveDefinite where T(lambda) is exactly singular."""
        factor, solve = scipy.linalg.lapack.get_lapack_funcs(("gbtrf", "gbtrs"),
                                                             dtype=complex)
        band = self.band(value, storage)
        lu, pivots, info = factor(band, self.lower, self.upper, overwrite_ab=True)
        if info > 0:
            raise NotPositiveDefinite(f"T(lambda) of the rational eigenproblem is singular at "
                                      f"lambda = {value:.6g}")

        def solver(loads):
            return solve(lu, self.lower, self.upper, np.asfortranarray(loads), pivots,
                         overwrite_b=True)[0]

        solver.storage = band
        return solver

    def weights(self, value):
        """(phi, phi') of (R1) at the points, times ``lag`` (1: the finite-state model; 0 the
        quasi-steady one, whose modes start ``rational_modes``); for an array of m values
        (points, m) arrays."""
        rates = self.rates if np.ndim(value) == 0 else self.rates[:, None]
        poles = (self.b1 * rates, self.b2 * rates)
        # one division per pole and point (complex divisions dominate the cost)
        first, second = 1.0 / (value + poles[0]), 1.0 / (value + poles[1])
        phi = value * (self.a1 * first + self.a2 * second)
        slope = self.a1 * poles[0] * first**2 + self.a2 * poles[1] * second**2
        return self.lag * phi, self.lag * slope

    def band(self, value, storage=None) -> np.ndarray:
        """T(``value``) on LAPACK's band storage of a band LU (``band_shape``, Fortran order),
        in ``storage`` if given (overwritten; a new array is a page-faulting allocation of
        some 0.5 MB a factor): one compiled pass (rational_kernels.rational_band)."""
        out = np.empty(self.band_shape[::-1], dtype=complex).T if storage is None else storage
        rational_kernels.rational_band(complex(value), float(self.lag), self.jones, self.rates,
                                       self.positions, *self.structure, self.wake_positions,
                                       self.wake_points, self.wake_angles,
                                       self.wake_angle_rates, out.T.reshape(-1))
        return out

    def evaluate(self, value, q) -> tuple:
        """(the terms lambda^2 M q, lambda D q, K q, H phi alpha of T(lambda) q as the rows of
        an array, T'(lambda) q) of (R1), alpha = A_g q + lambda A_r q (one sparse product for
        the structure's and the angles' rows, one for the forces).  For m pairs at once
        (``value`` (m,), ``q`` (n, m)) the terms are (4, n, m), T' q (n, m): the same two
        products, with m columns."""
        n, p = self.n, self.rates.size
        products = self.rows @ q
        mass, velocity, stiffness = products[:n], products[n:2 * n], products[2 * n:3 * n]
        angles, angle_rates = products[3 * n:3 * n + p], products[3 * n + p:]
        alpha = angles + value * angle_rates
        phi, slope = self.weights(value)
        loads = np.stack([phi * alpha, slope * alpha + phi * angle_rates], axis=-1)
        forces = (self.force_rows @ loads.reshape(p, -1)).reshape((n,) + loads.shape[1:])
        terms = np.array([value**2 * mass, value * velocity, stiffness, forces[..., 0]])
        return terms, 2.0 * value * mass + velocity + forces[..., 1]

    def residual(self, value, q, terms=None):
        """|T(lambda) q| / (|lambda^2 M q| + |lambda D q| + |K q| + |H phi alpha|): the pair's
        residual against the size of its terms (their balance, K q ~ -lambda^2 M q, makes
        the ratio the pair's relative error at the eigenvalue's conditioning); for m pairs
        (``evaluate``'s) an (m,) array."""
        terms = self.evaluate(value, q)[0] if terms is None else terms
        ratio = np.linalg.norm(terms.sum(axis=0), axis=0) / \
            np.linalg.norm(terms, axis=1).sum(axis=0)
        return float(ratio) if np.ndim(ratio) == 0 else ratio

    def rayleigh_start(self, value, q, c) -> complex:
        """A start for Newton's method on (R1) from the quasi-steady pair (``value``, ``q``):
        the root near ``value`` of the scalar c^H T(lambda) q = lambda^2 c^H M q + lambda
        c^H D q + c^H K q + sum_p (c^H H)_p phi_p(lambda) (A_g q + lambda A_r q)_p (zero at
        the quasi-steady eigenvalue but for the lag), by Newton's method on it (products with
        q once; each step a sum over the points); ``value`` itself where that root is not
        found within SEED_DISTANCE |value|."""
        return self.rayleigh_starts(np.array([value]), q[:, None], c[None, :])[0]

    def rayleigh_starts(self, values, q, c) -> np.ndarray:
        """``rayleigh_start`` of m pairs at once (``values`` (m,), ``q`` (n, m), the rows of
        ``c`` (m, n) their normalisations): the products with q as one of m columns, the
        scalar Newton iterations side by side (each pair's own, stopped where it converges or
        leaves SEED_DISTANCE |value|)."""
        n, p = self.n, self.rates.size
        values = np.array(values, dtype=complex)
        products = self.rows @ q
        forces = (self.force_columns @ c.T).T  # c^H H, (m, points)
        mass, velocity, stiffness = (np.einsum("ij,ji->i", c, products[k * n:(k + 1) * n])
                                     for k in range(3))
        angles, angle_rates = products[3 * n:3 * n + p], products[3 * n + p:]
        roots, found = values.copy(), np.zeros(values.size, dtype=bool)
        active = np.arange(values.size)
        for _ in range(NEWTON_STEPS):
            root = roots[active]
            phi, slope = self.weights(root)
            alpha = angles[:, active] + root * angle_rates[:, active]
            function = root**2 * mass[active] + root * velocity[active] + stiffness[active] + \
                np.einsum("ip,pi->i", forces[active], phi * alpha)
            derivative = 2.0 * root * mass[active] + velocity[active] + np.einsum(
                "ip,pi->i", forces[active], slope * alpha + phi * angle_rates[:, active])
            step = -function / derivative
            root = root + step
            roots[active] = root
            far = ~np.isfinite(root) | (np.abs(root - values[active])
                                        > SEED_DISTANCE * np.abs(values[active]))
            close = ~far & (np.abs(step) <= 1e-10 * np.abs(root))
            found[active[close]] = True
            active = active[~(far | close)]
            if not active.size:
                break
        return np.where(found, roots, values)

    def states(self, values, q) -> np.ndarray:
        """The first-order vectors x = (q, lambda q, z_1, z_2) of ``finite_state_system`` of
        the pairs (``values`` (m,), the columns of ``q`` (n, m)): z_k = alpha / (lambda +
        beta_k S)."""
        scaled = q / self.scaling[:, None]
        products = self.rows @ scaled
        n, p = self.n, self.rates.size
        alpha = products[3 * n:3 * n + p] + values * products[3 * n + p:]
        rates = self.rates[:, None]
        return np.concatenate([q, values * q, alpha / (values + self.b1 * rates),
                               alpha / (values + self.b2 * rates)])


def rational_modes(M, D, K, wake, n_modes: int, options=None):
    """The ``n_modes`` structural modes of smallest |lambda| of the finite-state system as the
    rational eigenproblem (R1) (``RationalProblem``), or None where it cannot vouch for them
    (``finite_state_modes`` then runs its Arnoldi process).  From the quasi-steady modes (the
    same M, D, K without the wake's lag, symblade.linalg.state_space to SEED_TOLERANCE, one
    more than wanted), each mode by Newton's method on T(lambda) q = 0 (``_newton``) with the
    normalisation c^H q = 1 (c the quasi-steady mode), from the root of the scalar
    c^H T(lambda) q (``RationalProblem.rayleigh_start``): with F a band LU factor of T at an
    earlier eigenvalue estimate,
    r = F^-1 T(lambda) q, u = F^-1 T'(lambda) q, delta = -c^H r / c^H u, q <- q - r - delta u,
    lambda <- lambda + delta (with F at lambda itself Ruhe's nonlinear inverse iteration,
    quadratic); F is renewed wherever a step did not shrink tenfold, until the step is below
    tol |lambda| and the residual at rounding.  Each pair is certified by its relative residual
    on the full T (``RationalProblem.residual``, at most ROUNDING_BOUND), within
    SEED_DISTANCE |lambda| of its start (else followed from the start as the lag grows,
    ``_continued``) and in the upper half plane; the modes must be distinct and none of them a
    wake root (_wake_roots): else None.  Returns (eigenvalues, q vectors,
    first-order vectors) in ascending |lambda|."""
    options = resolve(options)
    extra = 1  # one more: a mode that the wake's lag moves past the last wanted one
    # the starts need not be at the solve's tolerance (Newton's method refines them and every
    # pair is certified on the full T): a looser one and a shorter first Krylov space
    seed_options = dataclasses.replace(options, tol=max(options.tol, SEED_TOLERANCE))
    try:
        seeds = state_space.solve_state_space(sps.csr_matrix(M), sps.csr_matrix(D),
                                              sps.csc_matrix(K), n_modes + extra, None,
                                              seed_options,
                                              first_steps=2 * (n_modes + extra) + 12,
                                              growth=SEED_GROWTH)
    except (NotConverged, NotPositiveDefinite):
        return None
    problem = RationalProblem(M, D, K, wake)
    starts = seeds.vectors / problem.scaling[:, None]
    normalisations = (starts / np.einsum("ij,ij->j", starts.conj(), starts)).conj().T
    # every mode's Newton's method at once: its products with the other modes' (one sparse
    # product of m columns per step), each with its own factor
    pairs = _newton(problem, problem.rayleigh_starts(seeds.eigenvalues, starts, normalisations),
                    starts, normalisations, options.tol)
    values, vectors = [], []
    for seed, start, c, pair in zip(seeds.eigenvalues, starts.T, normalisations, pairs):
        if pair is not None and abs(pair[0] - seed) > SEED_DISTANCE * abs(seed):
            # the wake's lag moved the mode far from its quasi-steady start: followed from it
            # as the lag grows, each step's mode near the one before
            pair = _continued(problem, complex(seed), start, c, options.tol)
        if pair is None:
            return None
        value, q, residual = pair
        if residual > ROUNDING_BOUND or value.imag < -1e-9 * abs(value):
            return None  # not converged, or the other of a pair
        values.append(value)
        vectors.append(q)
    values, q = np.array(values), np.array(vectors).T * problem.scaling[:, None]
    gaps = np.abs(values[:, None] - values[None, :]) + np.diag(np.full(values.size, np.inf))
    if np.any(gaps <= 1e-6 * np.abs(values)[:, None]):
        return None  # two quasi-steady modes led to one mode
    x = problem.states(values, q)
    if np.any(_wake_roots(values, x, wake, problem.n, complete=False)):
        return None
    order = np.argsort(np.abs(values), kind="stable")[:n_modes]
    return values[order], q[:, order], x[:, order]


def _newton(problem, values, q, c, tol) -> list:
    """Per pair (lambda, q, relative residual) of (R1) by Newton's method from (``values``
    (m,), the columns of ``q`` (n, m)) with the normalisations c_k^H q_k = 1 (the rows of
    ``c`` (m, n); ``rational_modes``), or None where T(lambda) was singular or NEWTON_STEPS
    did not reach tol |lambda|.  The pairs are independent; their products with T and T'
    are taken together (``RationalProblem.evaluate`` of m columns), their solves each with
    its own factor."""
    values, q = np.array(values, dtype=complex), np.array(q, dtype=complex)
    m = values.size
    residual, previous_step = np.full(m, np.inf), np.full(m, np.inf)
    solves, pairs, active = [None] * m, [None] * m, np.arange(m)
    spare = [None] * m  # the band array of a mode's factor renewed, for its next one
    terms, derivative = problem.evaluate(values, q)
    functions = terms.sum(axis=0)
    for _ in range(NEWTON_STEPS):
        steps, failed = np.zeros(active.size, dtype=complex), np.zeros(active.size, dtype=bool)
        for j, k in enumerate(active):
            try:
                if solves[k] is None:
                    solves[k] = problem.factor(values[k], spare[k])
                u, r = solves[k](np.array([derivative[:, j], functions[:, j]]).T).T
            except NotPositiveDefinite:  # no step to certify the pair by
                failed[j] = True
                continue
            # Newton's step on (T(lambda) q = 0, c^H q = 1) with T's factor at an earlier
            # lambda: r = T^-1 T(lambda) q, u = T^-1 T'(lambda) q
            steps[j] = step = -(c[k] @ r) / (c[k] @ u)
            q[:, k] -= r + step * u
            values[k] += step
            # a step that did not shrink tenfold: the factor is renewed at the new lambda
            if abs(step) > 0.1 * previous_step[k]:
                spare[k], solves[k] = solves[k].storage, None
            previous_step[k] = abs(step)
        active, steps = active[~failed], steps[~failed]
        if not active.size:
            break
        # once the steps are below tol |lambda|, on until the residual is at rounding or
        # stops falling (the rounding of the solves)
        terms, derivative = problem.evaluate(values[active], q[:, active])
        functions = terms.sum(axis=0)
        previous, residual[active] = residual[active], \
            problem.residual(values[active], q[:, active], terms)
        done = (np.abs(steps) <= tol * np.abs(values[active])) & (
            (residual[active] <= 1e-3 * ROUNDING_BOUND) | (residual[active] > 0.1 * previous))
        for j in np.flatnonzero(done):
            k = active[j]
            pairs[k] = values[k], q[:, k].copy(), float(residual[k])
        active, derivative, functions = active[~done], derivative[:, ~done], functions[:, ~done]
        if not active.size:
            break
    return pairs


def _continued(problem, value, q, c, tol):
    """(lambda, q, relative residual) of (R1) followed from the quasi-steady mode (``value``,
    ``q``; the lag phi of (R1) at 0) as the lag grows to phi in LAG_STEPS (phi scaled by
    each), every step's mode within SEED_DISTANCE |lambda| of the step's start; None where a
    step fails or jumps."""
    try:
        for lag in LAG_STEPS:
            problem.lag = lag
            pair = _newton(problem, [value], q[:, None], c[None, :], tol)[0]
            if pair is None or abs(pair[0] - value) > SEED_DISTANCE * abs(value):
                return None
            value, q = pair[0], pair[1]
    finally:
        problem.lag = 1.0
    return pair


def krylov_start(vectors) -> np.ndarray:
    """A real start vector for the Arnoldi process from complex eigenvectors (columns): the sum
    of their real and imaginary parts, each column at unit norm, so that every mode is in it."""
    vectors = np.asarray(vectors)
    vectors = vectors / np.linalg.norm(vectors, axis=0)[None, :]
    return np.ascontiguousarray((vectors.real + vectors.imag).sum(axis=1))


def _sparse_velocity(velocity, aero_damping):
    """G + C + D_a as scipy.sparse CSR: the band parts of ``velocity`` (a _VelocityMatrix) by
    their diagonals, the strain damping (full in the nodal coordinates) dense."""
    bands = velocity.bands
    n = bands.shape[0]
    width = bands.upper.shape[1]
    offsets = [d for d in range(width)] + [-d for d in range(1, width)]
    diagonals = [bands.upper[:n - d, d] for d in range(width)] + \
        [bands.lower[:n - d, d] for d in range(1, width)]
    total = sps.diags(diagonals, offsets, shape=(n, n), format="csr")
    if velocity.strain:
        total = total + sps.csr_matrix(sum(part.strain.toarray() for part in velocity.strain))
    return total if aero_damping is None else (total + aero_damping).tocsr()


class _Operator:
    """x -> f(x) with a shape, for the state-space solver's velocity products."""

    def __init__(self, function, n):
        self.function, self.shape = function, (n, n)

    def __matmul__(self, x):
        return self.function(x)
