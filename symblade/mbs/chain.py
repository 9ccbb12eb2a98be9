"""The "pure" multibody model of the paper (section 2): a chain of rigid bodies with springs.

Discretisation (the one whose convergence matches SIMPACK's Tables 1-3): n joints at the span
stations ``x_k = (k - 1/2) l``, ``l = L / n``; body k (k < n) spans ``x_k .. x_k + l``, the last
body is the half-length tip piece; the root piece ``0 .. l/2`` belongs to the clamped hub.  Each
joint carries four degrees of freedom, in this order (SEQUENCE): elongation ``s`` along the
parent's x axis at the neutral axis N, the torsion ``phi`` about x at the shear centre S, then --
behind a massless "pseudo" body -- the two bending rotations about y (flap) and z (lag) at N
(Figs. 3-4).  The lateral translations are blocked.  The mass of each body sits at its
centre of gravity M with the section's mass moments times the body length plus the body's own
length inertia m l^3 / 12.  Equivalent stiffnesses: EA/l, EI/l (the bending pair rotated with
the pitch, product term included), GJ/l (eqs. 1-2).

Equations of motion in the rotating frame: Lagrange's equations for
``T = sum_b 1/2 m_b |c_b' + Omega e3 x c_b|^2 + 1/2 (w_b + Omega e3)^T I_b (w_b + Omega e3)`` and
the spring potential V.  The steady equilibrium solves grad(V - T0) = 0 by Newton's method (T0
the part of T without velocities); the linearisation about it gives ``M q'' + G q' + K q = 0``
with ``M = sum J^T m J``, the gyroscopic ``G = sum 2 m Omega J_c^T [e3 x] J_c + Omega J_w^T ([e3 x] I
+ I [e3 x] - [(I e3) x]) J_w`` and ``K`` the exact Hessian of V - T0.  The Jacobians and Hessians
of the chain kinematics are exact (screw calculus: a joint axis w through a point a moves a
downstream point p by w x (p - a); two rotations compose to second order with the bracket
1/2 w_j x w_i), not finite differences.
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

from ..analysis import modes
from ..errors import InputError, SymbladeWarning
from ..fem.blade import Blade, Section
from ..fem.sections import uncarried_constants
from ..linalg import gyroscopic
from ..linalg.banded import BandMatrix

# Letters of the joint coordinates: s elongation (at N), x torsion (at S), y flap and z lag
# rotation (at N).  SEQUENCE is their order along the chain inside each joint: torsion before
# bending reproduces SIMPACK's rotating offset tables (5-6) at 32/64/128 bodies; the reverse
# order converges to the same limit from the other side (docs/validation.md).
LETTER_COMPONENTS = {"s": "elongation", "x": "torsion", "y": "flap", "z": "lag"}
SEQUENCE = "sxyz"
E1, E2, E3 = np.eye(3)


def _skew(a):
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])


def _rotation(axis: int, angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    if axis == 0:
        return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    if axis == 1:
        return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


# The section constants the chain's bodies and springs are made of; the stiffness moments'
# pre-twist couplings act only where the pitch varies along the span, never on the uniform
# blades the chain takes, their trapeze term under rotation is not carried (solve warns), and
# the shear stiffnesses are refused on their own.  Any other
# declared constant (one an energy uses directly) is refused when not at its default.
CARRIED_CONSTANTS = ("mass_per_length", "EA", "EI_flap", "EI_lag", "GJ", "mass_inertia_flap",
                     "mass_inertia_lag", "center_of_gravity", "neutral_axis", "shear_center",
                     "pitch_deg", "stiffness_third_moments", "stiffness_fourth_moments",
                     "GA_flap", "GA_lag")

# The joint coordinates of MultibodyResult.mode_shapes, in this order.
JOINT_COMPONENTS = ("elongation", "lag_rotation", "flap_rotation", "torsion")


@dataclass(frozen=True)
class MultibodyResult:
    """Lowest modes of the multibody chain.

    ``frequencies_hz``: ascending [Hz].  ``mode_shapes``: complex array (n_modes, n_bodies, 4)
    with the joint coordinates JOINT_COMPONENTS of each joint (elongation [m], lag rotation, flap
    rotation, torsion [rad]), mass-normalised (q^H M q = 1).  ``joint_stations``: span
    coordinate of every joint [m]; ``participation`` and ``labels`` as for the finite elements
    (symblade.analysis.modes); ``equilibrium_residual``: the Newton residual of the steady
    rotating equilibrium the chain is linearised about.
    """

    blade: Blade
    rotor_speed_hz: float
    n_bodies: int
    frequencies_hz: np.ndarray
    mode_shapes: np.ndarray
    joint_stations: np.ndarray
    method: str
    vectors: np.ndarray  # all joint coordinates (4 n_bodies, n_modes), in the chain's sequence
    participation: np.ndarray  # (n_modes, 4) shares (flap, lag, torsion, elongation)
    labels: tuple  # "1. Flap", "1. Lag", ... per mode
    equilibrium_residual: float


@dataclass(frozen=True)
class Chain:
    """Geometry, masses and springs of the discretised blade (SI, blade frame, pitch applied)."""

    n_bodies: int
    joint_stations: np.ndarray  # x_k of each joint [m]
    body_lengths: np.ndarray
    neutral_axis: np.ndarray  # (0, y, z) in the pitched blade frame
    shear_center: np.ndarray
    center_of_gravity: np.ndarray
    body_masses: np.ndarray
    body_inertias: np.ndarray  # (n, 3, 3) about the body's centre of gravity, body axes
    springs: np.ndarray  # (4n, 4n) constant spring stiffness in the joint coordinates
    sequence: str = SEQUENCE  # order of the joint coordinates along the chain


def _pitched(point, pitch_rad):
    c, s = math.cos(pitch_rad), math.sin(pitch_rad)
    return np.array([0.0, point[0] * c - point[1] * s, point[0] * s + point[1] * c])


def build_chain(blade: Blade, n_bodies: int, sequence: str = SEQUENCE) -> Chain:
    if not isinstance(n_bodies, (int, np.integer)) or n_bodies < 1:
        raise InputError(f"n_bodies must be a positive integer, got {n_bodies!r}")
    if not blade.uniform or blade.tip_mass is not None or blade.precone_deg != 0.0 or \
            blade.root.free or blade.axis is not None:
        raise InputError("the multibody chain takes straight uniform blades without tip mass or "
                         "precone, clamped at the root; span-varying sections, tip masses, "
                         "precone, root springs or hinges and a reference axis (Blade.axis) "
                         "are FEM-only")
    if not isinstance(blade.section, Section) or blade.section.GA_flap is not None:
        raise InputError("the multibody chain takes classic sections rigid in shear (its "
                         "springs are EA, EI and GJ); matrix sections and transverse shear are "
                         "FEM-only")
    if sorted(sequence) != sorted("sxyz"):
        raise InputError(f"sequence must order the letters s, x, y, z, got {sequence!r}")
    uncarried_constants(blade.section, CARRIED_CONSTANTS, "the multibody chain (symblade.mbs)")
    s = blade.section
    theta = math.radians(s.pitch_deg)
    c, si = math.cos(theta), math.sin(theta)
    l = blade.length / n_bodies
    stations = (np.arange(n_bodies) + 0.5) * l
    lengths = np.full(n_bodies, l)
    lengths[-1] = 0.5 * l
    masses = s.mass_per_length * lengths
    # section mass moments about M in the pitched frame
    j_yy = c * c * s.mass_inertia_lag + si * si * s.mass_inertia_flap  # int rho (y - y_M)^2
    j_zz = si * si * s.mass_inertia_lag + c * c * s.mass_inertia_flap  # int rho (z - z_M)^2
    j_yz = c * si * (s.mass_inertia_lag - s.mass_inertia_flap)  # int rho (y - y_M)(z - z_M)
    inertias = np.zeros((n_bodies, 3, 3))
    inertias[:, 0, 0] = (j_yy + j_zz) * lengths
    inertias[:, 1, 1] = j_zz * lengths + masses * lengths**2 / 12
    inertias[:, 2, 2] = j_yy * lengths + masses * lengths**2 / 12
    inertias[:, 1, 2] = inertias[:, 2, 1] = -j_yz * lengths
    # bending stiffness about N in the pitched frame, for the rotation vector (about y, about z)
    ei_zz = c * c * s.EI_lag + si * si * s.EI_flap  # int E (y - y_N)^2: bending about z
    ei_yy = si * si * s.EI_lag + c * c * s.EI_flap  # int E (z - z_N)^2: bending about y
    ei_yz = -c * si * (s.EI_lag - s.EI_flap)
    springs = np.zeros((4 * n_bodies, 4 * n_bodies))
    at = {letter: sequence.index(letter) for letter in sequence}
    for k in range(n_bodies):
        i = 4 * k
        springs[i + at["s"], i + at["s"]] = s.EA / l
        springs[i + at["z"], i + at["z"]] = ei_zz / l
        springs[i + at["y"], i + at["y"]] = ei_yy / l
        springs[i + at["y"], i + at["z"]] = springs[i + at["z"], i + at["y"]] = ei_yz / l
        springs[i + at["x"], i + at["x"]] = s.GJ / l
    return Chain(n_bodies, stations, lengths, _pitched(s.neutral_axis, theta),
                 _pitched(s.shear_center, theta), _pitched(s.center_of_gravity, theta), masses,
                 inertias, springs, sequence)


@dataclass(frozen=True)
class Kinematics:
    """World quantities of every joint axis and body at one configuration."""

    axes: np.ndarray  # (4n, 3): unit axis of each coordinate (translation or rotation)
    points: np.ndarray  # (4n, 3): a point on each rotation axis
    revolute: np.ndarray  # (4n,) bool
    centers: np.ndarray  # (n, 3) centres of gravity
    inertias: np.ndarray  # (n, 3, 3) world inertia tensors about the centres


_AXES = {"s": 0, "x": 0, "y": 1, "z": 2}


def kinematics(chain: Chain, q: np.ndarray, hub_radius: float = 0.0) -> Kinematics:
    """Forward kinematics; ``q`` holds the joint coordinates in ``chain.sequence`` order."""
    n = chain.n_bodies
    axes, points = np.zeros((4 * n, 3)), np.zeros((4 * n, 3))
    revolute = np.tile([letter != "s" for letter in chain.sequence], n)
    centers, inertias = np.zeros((n, 3)), np.zeros((n, 3, 3))
    rotation, origin, previous_station = np.eye(3), np.array([hub_radius, 0.0, 0.0]), 0.0
    for k in range(n):
        x_k = chain.joint_stations[k]
        origin = origin + rotation @ ((x_k - previous_station) * E1)
        for j, letter in enumerate(chain.sequence):
            i, value = 4 * k + j, q[4 * k + j]
            axis = np.eye(3)[_AXES[letter]]
            axes[i] = rotation @ axis
            if letter == "s":  # elongation at N: a translation along the parent's span axis
                points[i] = origin + rotation @ chain.neutral_axis
                origin = origin + axes[i] * value
                continue
            marker = chain.shear_center if letter == "x" else chain.neutral_axis
            points[i] = origin + rotation @ marker
            rotation = rotation @ _rotation(_AXES[letter], value)
            origin = points[i] - rotation @ marker
        centers[k] = origin + rotation @ (0.5 * chain.body_lengths[k] * E1 + chain.center_of_gravity)
        inertias[k] = rotation @ chain.body_inertias[k] @ rotation.T
        previous_station = x_k
    return Kinematics(axes, points, revolute, centers, inertias)


@dataclass(frozen=True)
class LinearisedChain:
    q: np.ndarray
    M: np.ndarray
    G: np.ndarray
    K: np.ndarray
    gradient: np.ndarray  # grad(V - T0) at q (zero at equilibrium)


def linearise(chain: Chain, q: np.ndarray, omega: float, hub_radius: float = 0.0) -> LinearisedChain:
    """Gradient and exact Hessian of V - T0, mass and gyroscopic matrices at configuration q.

    Every body's terms are ``J_b^T D_b J_b`` with a body's 3x3 (or 3x1) weight D_b and its
    Jacobians J_b, zero beyond the body's upstream coordinates; the sums over the bodies are
    products of the Jacobians of all bodies stacked ((3 n_bodies, 4 n_bodies) each), so the
    assembly is a few matrix products, not a loop over the bodies.
    """
    kin = kinematics(chain, q, hub_radius)
    n_bodies, n_dofs = chain.n_bodies, 4 * chain.n_bodies
    w2 = omega * omega
    masses, centers, inertias = chain.body_masses, kin.centers, kin.inertias
    # body b moves with the coordinates of joints 0..b (its upstream ones)
    upstream = np.arange(n_dofs)[None, :] < 4 * (np.arange(n_bodies)[:, None] + 1)
    revolute = kin.revolute[None, :] & upstream  # (n_bodies, n_dofs)
    axes = kin.axes[None, :, :]  # (1, n_dofs, 3)
    # point Jacobians d c_b / d q_j: w_j x (c_b - a_j) for a rotation, w_j for a translation
    arms = centers[:, None, :] - kin.points[None, :, :]
    jc = np.ascontiguousarray(np.where(revolute[:, :, None], np.cross(axes, arms), np.where(
        upstream[:, :, None], axes, 0.0)).transpose(0, 2, 1))  # (n_bodies, 3, n_dofs)
    jw = np.ascontiguousarray(np.where(revolute[:, :, None], axes, 0.0).transpose(0, 2, 1))
    e3_cross = _skew(E3)
    inertia_e3 = inertias[:, :, 2]  # I_b e3
    inertia_e3_cross = np.cross(inertia_e3[:, None, :], np.eye(3)).transpose(0, 2, 1)
    spin = e3_cross @ inertias + inertias @ e3_cross - inertia_e3_cross
    # T0 = 1/2 Omega^2 (m |P c|^2 + e3^T I e3): its force on c and torque on the rotation vector
    force = masses[:, None] * w2 * centers * np.array([1.0, 1.0, 0.0])
    torque = -w2 * np.cross(E3, inertia_e3)
    quadratic_rotation = w2 * (e3_cross.T @ inertias @ e3_cross
                               + 0.5 * (inertia_e3[:, :, None] * E3[None, None, :]
                                        + E3[None, :, None] * inertia_e3[:, None, :])
                               - inertias[:, 2, 2][:, None, None] * np.eye(3))

    def stacked(a):
        return a.reshape(3 * n_bodies, n_dofs)

    def weighted(weights, jacobian):  # D_b J_b for every body, stacked
        return stacked(np.einsum("bxy,byj->bxj", weights, jacobian))

    jc_all, jw_all = stacked(jc), stacked(jw)
    m_jc = masses[:, None, None] * jc
    M = jc_all.T @ stacked(m_jc) + jw_all.T @ weighted(inertias, jw)
    G = 2.0 * omega * (jc_all.T @ stacked(e3_cross @ m_jc)) + omega * (jw_all.T @ weighted(spin, jw))
    gradient = chain.springs @ q - np.einsum("bxj,bx->j", jc, force) \
        - np.einsum("bxj,bx->j", jw, torque)
    m_plane_jc = m_jc.copy()  # P m J_c, P the projection on the plane of rotation
    m_plane_jc[:, 2, :] = 0.0
    hessian = w2 * (jc_all.T @ stacked(m_plane_jc)) \
        + jw_all.T @ weighted(quadratic_rotation, jw)
    # second-order kinematics: translation (force . w_j x (w_i x (c - a_i)), j <= i) ...
    translation = np.where(revolute[:, :, None], np.cross(force[:, None, :], axes), 0.0)
    product = stacked(translation.transpose(0, 2, 1)).T @ jc_all
    hessian += np.triu(product) + np.triu(product, 1).T
    # ... and rotation composition 1/2 w_j x w_i for j < i
    composition = np.where(revolute[:, :, None], np.cross(torque[:, None, :], axes), 0.0)
    bracket = 0.5 * np.triu(stacked(composition.transpose(0, 2, 1)).T @ jw_all, 1)
    hessian += bracket + bracket.T
    return LinearisedChain(q, M, G, chain.springs - hessian, gradient)


@dataclass(frozen=True)
class Equilibrium:
    q: np.ndarray
    nominal_forces: np.ndarray  # joint preloads (generalised forces), zero for "deformed"
    residual: float  # |grad(V - T0) + nominal forces| / |centrifugal generalised forces at q = 0|
    iterations: int


REFERENCES = ("nominal-forces", "deformed")


def equilibrium(chain: Chain, omega: float, hub_radius: float = 0.0,
                reference: str = "nominal-forces", tolerance: float = 1e-12,
                max_iterations: int = 100) -> Equilibrium:
    """The steady rotating state by Newton's method with a backtracking line search.

    ``reference="nominal-forces"``: as SIMPACK (paper section 5), the force elements carry the
    preloads ("nominal forces") that hold the undeformed chain in equilibrium; Newton confirms
    q = 0.  ``reference="deformed"``: unloaded springs; Newton finds the deformed equilibrium
    (elongated, and with offsets bent and twisted), about which the chain is linearised.
    """
    return _steady_state(chain, omega, hub_radius, reference, tolerance, max_iterations)[0]


def _steady_state(chain, omega, hub_radius, reference, tolerance=1e-12, max_iterations=100):
    """equilibrium's state and the chain linearised about it (Newton's last linearisation)."""
    if reference not in REFERENCES:
        raise InputError(f"reference must be one of {REFERENCES}, got {reference!r}")
    n_dofs = 4 * chain.n_bodies
    start = linearise(chain, np.zeros(n_dofs), omega, hub_radius)
    nominal = -start.gradient if reference == "nominal-forces" else np.zeros(n_dofs)
    scale = np.linalg.norm(start.gradient)
    if scale == 0.0:
        return Equilibrium(np.zeros(n_dofs), nominal, 0.0, 0), start
    q, lin = np.zeros(n_dofs), start
    for iteration in range(max_iterations + 1):
        residual = np.linalg.norm(lin.gradient + nominal) / scale
        if residual < tolerance:
            return Equilibrium(q, nominal, float(residual), iteration), lin
        step = np.linalg.solve(lin.K, -(lin.gradient + nominal))
        length = 1.0
        while length > 1e-6:  # backtrack until the residual decreases
            trial = linearise(chain, q + length * step, omega, hub_radius)
            if np.linalg.norm(trial.gradient + nominal) / scale < residual:
                break
            length *= 0.5
        q, lin = q + length * step, trial
    raise RuntimeError(f"multibody equilibrium ({reference}): Newton did not converge in "
                       f"{max_iterations} iterations (residual {residual:.3e})")


def solve(blade: Blade, rotor_speed_hz: float = 0.0, n_bodies: int = 64, n_modes: int = 18,
          reference: str = "nominal-forces", method: str = "auto") -> MultibodyResult:
    """Lowest modes of the multibody chain linearised about its steady rotating equilibrium.

    ``reference``: "nominal-forces" (default, SIMPACK's way: preloaded joints, undeformed
    reference) or "deformed" (Newton's deformed equilibrium); see ``equilibrium``.
    ``method``: as symblade.linalg.gyroscopic.solve_gyroscopic ("auto": the dense Hermitian
    reduction for short chains, shift-invert Lanczos for long ones).
    """
    if not isinstance(blade, Blade):
        raise InputError(f"blade must be a symblade.Blade, got {type(blade).__name__}")
    try:
        finite = math.isfinite(float(rotor_speed_hz))
    except (TypeError, ValueError, OverflowError):  # not a number, or past double precision
        finite = False
    if not finite:
        raise InputError(f"rotor_speed_hz must be a finite number, got {rotor_speed_hz!r}")
    if blade.damping is not None and not blade.damping.zero:
        raise InputError(f"symblade.mbs.solve does not carry Blade.damping ({blade.damping!r}): "
                         "solve a damped blade with symblade.solve")
    chain = build_chain(blade, n_bodies)
    omega = 2.0 * math.pi * float(rotor_speed_hz)
    if omega != 0.0 and any(blade.section.stiffness_fourth_moments):
        warnings.warn("symblade.mbs.solve does not carry the helical fibres' trapeze term "
                      "(the tension's work N k_A^2 phi'^2 / 2 on a section with "
                      "stiffness_fourth_moments): the chain's torsion under rotation lacks it, as "
                      "SIMPACK's does; symblade.solve carries it", SymbladeWarning, stacklevel=2)
    state, lin = _steady_state(chain, omega, blade.hub_radius, reference)
    # the chain's matrices are full (a joint moves every body outboard of it), yet in band
    # storage "auto" takes the sparse path for long chains: shift-invert Lanczos, O(n^2) a
    # step, against the O(n^3) dense Hermitian reduction of twice their size
    M, G, K = (BandMatrix.from_matrix(matrix, skew) for matrix, skew in
               ((lin.M, False), (lin.G, True), (lin.K, False)))
    pairs = gyroscopic.solve_gyroscopic(M, G, K, n_modes, method)
    components = np.tile([modes.COMPONENTS.index(LETTER_COMPONENTS[c]) for c in chain.sequence],
                         chain.n_bodies)
    shares = modes.participation(pairs.vectors, K, components)
    order = [chain.sequence.index(c) for c in "szyx"]
    shapes = pairs.vectors.T.reshape(len(pairs.omega), n_bodies, 4)[:, :, order]
    return MultibodyResult(blade=blade, rotor_speed_hz=float(rotor_speed_hz), n_bodies=n_bodies,
                           frequencies_hz=pairs.omega / (2 * math.pi), mode_shapes=shapes,
                           joint_stations=chain.joint_stations, method=pairs.method,
                           vectors=pairs.vectors, participation=shares,
                           labels=tuple(modes.labels(shares)),
                           equilibrium_residual=state.residual)
