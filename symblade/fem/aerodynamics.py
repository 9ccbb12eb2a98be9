"""The blade's aerodynamic matrices (strip theory, symblade.theory.aerodynamics) from the
generated kernels, on the linear element's degrees of freedom.

Each element's matrices are ``L sum_q w_q B_q^T D(x_q) B_q`` by the 6-point Gauss rule of the
span-varying structure (symblade.fem.quadrature), D the generated densities at the point's
section, station radius, flow and airfoil.  The airfoil's polar enters as the straight line
through its value at the steady angle of attack of the undeformed section (taken at the
three-quarter-chord point, (A3)) with the polar's slope there: ``c_l = a (alpha - alpha_0)``,
``a = dc_l/dalpha`` the slope of the tabulated polar's segment at alpha_s (its complex step: the
slope the loads about a steady state differentiate, symblade.aero.section_motion),
``alpha_0 = alpha_s - c_l(alpha_s) / a``; drag and moment coefficients are held at their steady
values.
"""
from __future__ import annotations

import functools
import math

import numpy as np
import scipy.sparse as sps

from . import kernels, quadrature, sections
from .assembly import element_dof_map, element_dof_names
from .blade import Blade
from ..errors import InputError

SLOPE_STEP = 1e-30  # the polar's slope: a complex step, the table segment's exact slope
WAKE_POINTS_PER_ELEMENT = 3  # the wake states' points per element, by default (Gauss)


def wake_rule(n_points: int) -> tuple:
    """(points, weights): the ``n_points``-point Gauss rule on [0, 1], the wake states' points
    in an element (read-only arrays, kept per rule)."""
    if isinstance(n_points, bool) or not isinstance(n_points, (int, np.integer)) or n_points < 1:
        raise InputError(f"wake_points must be a whole number of at least 1, got {n_points!r}")
    return _gauss_rule(int(n_points))


@functools.lru_cache(maxsize=16)
def _gauss_rule(n_points: int) -> tuple:
    points, weights = np.polynomial.legendre.leggauss(n_points)
    rule = 0.5 * (points + 1.0), 0.5 * weights
    for array in rule:
        array.flags.writeable = False
    return rule


def _module():
    return kernels.aerodynamics_module()


def _section_values(blade: Blade, x: np.ndarray) -> dict:
    """The kernels' section constants at span positions x (numbers for a uniform blade)."""
    if blade.uniform:
        return sections.kernel_values(blade.section, blade.precone_deg)
    stations, values = sections.table_values(blade.section, blade.precone_deg)
    return quadrature.interpolate_sections(stations, values, x)


def steady_angle_of_attack(pitch, precone, radius, eta_A, zeta_A, chord, rotor_speed, axial_flow,
                           freestream) -> np.ndarray:
    """alpha_s [rad] of (A3) on the undeformed section: the relative velocity (A2) at the
    three-quarter-chord point against the chord."""
    cos, sin = np.cos(pitch), np.sin(pitch)
    eta = eta_A - chord / 2
    point = np.stack([radius + 0.0 * eta, eta * cos - zeta_A * sin, eta * sin + zeta_A * cos])
    axis = np.stack(np.broadcast_arrays(np.sin(precone), 0.0 * eta, np.cos(precone)))
    velocity = (axial_flow * axis - freestream * np.array([0.0, 1.0, 0.0])[:, None]
                - rotor_speed * np.cross(axis, point, axis=0))
    chordwise = velocity[1] * cos + velocity[2] * sin
    normal = -velocity[1] * sin + velocity[2] * cos
    return np.arctan2(normal, -chordwise)


def point_parameters(blade: Blade, aerodynamics, x: np.ndarray, rotor_speed: float,
                     axial_flow: float, freestream: float, air_density: float) -> dict:
    """The aerodynamic kernels' arguments (AERO_PARAMETERS) by name at span positions x [m]."""
    wanted = _module().AERO_PARAMETERS
    values = {name: np.broadcast_to(np.asarray(value, dtype=float), x.shape)
              for name, value in _section_values(blade, x).items() if name in wanted}
    airfoil = aerodynamics.at(x)
    if airfoil.twist_deg is not None:
        raise InputError(f"{aerodynamics.source}: sections with their own twist (twist_deg, a "
                         "HAWC2 model on a reference axis) need the deformed blade's chord "
                         "frames; the aeroelastic solve takes the chord along the section's eta "
                         "axis (give the twist as the sections' pitch)")
    radius = blade.hub_radius + x
    eta_A, zeta_A = airfoil.aerodynamic_center[:, 0], airfoil.aerodynamic_center[:, 1]
    alpha = steady_angle_of_attack(values["pitch"], values["precone"], radius, eta_A, zeta_A,
                                   airfoil.chord, rotor_speed, axial_flow, freestream)
    lift, drag, moment = airfoil.coefficients(alpha)
    slope = np.imag(airfoil.coefficients(alpha + 1j * SLOPE_STEP)[0]) / SLOPE_STEP
    if np.any(slope == 0.0):
        k = int(np.argmax(slope == 0.0))
        raise InputError(f"{aerodynamics.source}: the lift polar is flat at the steady angle of "
                         f"attack {math.degrees(alpha[k]):.3g} deg (span {x[k]:.4g} m): the "
                         "linear lift c_l = a (alpha - alpha_0) needs a slope")
    values.update(radius=radius, rotor_speed=rotor_speed, axial_flow=axial_flow,
                  freestream=freestream, air_density=air_density, chord=airfoil.chord,
                  eta_A=eta_A, zeta_A=zeta_A, lift_slope=slope,
                  zero_lift_angle=alpha - lift / slope, drag_coefficient=drag,
                  moment_coefficient=moment)
    return values


def _densities(module, table: np.ndarray) -> np.ndarray:
    """(points, OUTPUTS, fields, fields): the generated densities D at each row of ``table``."""
    out = np.empty((table.shape[0], len(module.OUTPUTS), module.N_FIELDS, module.N_FIELDS))
    module.density_matrices_batch(np.ascontiguousarray(table), out)
    return out


def _projected(densities: np.ndarray, shape_values: np.ndarray, scales: np.ndarray) -> np.ndarray:
    """(elements, outputs, n, n): sum_q scales_q B_q^T D_eq B_q for densities (elements, points,
    outputs, fields, fields).  Only the field pairs (a, c) where some D is not zero and only
    the degrees of freedom a field holds enter: the products B_q[a, i] B_q[c, j] of those pairs
    form one sparse matrix ((point, pair) -> (i, j)), so that every element and output is one
    sparse product (the same sums as the dense B^T D B, the zeros left out)."""
    n_elements, n_points, n_outputs = densities.shape[:3]
    n = shape_values.shape[2]
    first, second = np.nonzero(np.any(densities != 0.0, axis=(0, 1, 2)))
    # (point, pair, i, j) -> B_q[a, i] B_q[c, j] scales_q
    products = scales[:, None, None, None] * shape_values[:, first, :, None] * \
        shape_values[:, second, None, :]
    pairs = sps.csr_matrix(products.reshape(n_points * first.size, n * n))
    values = densities[:, :, :, first, second]  # (elements, points, outputs, pairs)
    values = values.transpose(0, 2, 1, 3).reshape(n_elements * n_outputs, -1)
    return np.asarray(pairs.T @ values.T).T.reshape(n_elements, n_outputs, n, n)


def element_matrices(blade: Blade, aerodynamics, n_elements: int, order: int, rotor_speed: float,
                     axial_flow: float, freestream: float, air_density: float,
                     shear_flexible: bool) -> dict:
    """name (the kernels' OUTPUTS) -> (n_elements, n, n) element matrices."""
    module = _module()
    h = blade.length / n_elements
    points = quadrature.POINTS
    x = ((np.arange(n_elements)[:, None] + points[None, :]) * h).ravel()
    # In still air (no rotor speed, no flow) (A3) has no direction: every matrix but the
    # apparent mass is a positive power of the speed and vanishes, so the kernels are
    # evaluated in a unit freestream and only Mn kept.
    still = rotor_speed == 0.0 and axial_flow == 0.0 and freestream == 0.0
    values = point_parameters(blade, aerodynamics, x, rotor_speed, axial_flow,
                              1.0 if still else freestream, air_density)
    table = kernels.table(module.AERO_PARAMETERS, values, x.size)
    densities = _densities(module, table).reshape(n_elements, points.size,
                                                  len(module.OUTPUTS), module.N_FIELDS,
                                                  module.N_FIELDS)
    n = len(element_dof_names(order, shear_flexible))
    out = _projected(densities, quadrature.element_shape_values(order, points, h)[:, :, :n],
                     quadrature.WEIGHTS * h)
    return {name: out[:, k] * (0.0 if still and name != "Mn" else 1.0)
            for k, name in enumerate(module.OUTPUTS)}


@functools.lru_cache(maxsize=32)
def _global_pattern(n_elements: int, order: int, root_free: tuple, shear_flexible: bool) -> tuple:
    """The mesh's assembly pattern: (n_global, kept (elements, n, n) the element entries on
    free degrees of freedom, their positions in the CSR values, the CSR indices and indptr)."""
    dof_map = element_dof_map(n_elements, order, root_free, shear_flexible)
    n_global = int(dof_map.max()) + 1
    rows = np.broadcast_to(dof_map[:, :, None], (n_elements, *[dof_map.shape[1]] * 2))
    columns = np.broadcast_to(dof_map[:, None, :], rows.shape)
    kept = (rows >= 0) & (columns >= 0)
    # the distinct (row, column) in CSR order (by row, then column) and each entry's place
    keys, positions = np.unique(rows[kept].astype(np.int64) * n_global + columns[kept],
                                return_inverse=True)
    indptr = np.concatenate([[0], np.cumsum(np.bincount(keys // n_global,
                                                        minlength=n_global))])
    indices, indptr = (keys % n_global).astype(np.int32), indptr.astype(np.int32)
    for array in (kept, positions, indices, indptr):
        array.flags.writeable = False
    return n_global, kept, positions, indices, indptr


def _global(element: dict, n_elements: int, order: int, root_free: tuple,
            shear_flexible: bool) -> dict:
    """key -> scipy.sparse (n_dofs, n_dofs) of element matrices (n_elements, n, n) by key,
    assembled on the global degrees of freedom (the clamped root values left out): the element
    entries summed into the mesh's pattern (``_global_pattern``, shared by the solves)."""
    n_global, kept, positions, indices, indptr = _global_pattern(n_elements, order, root_free,
                                                                 shear_flexible)
    return {key: sps.csr_matrix((np.bincount(positions, weights=matrices[kept],
                                             minlength=indices.size), indices.copy(),
                                 indptr.copy()),
                                shape=(n_global, n_global))
            for key, matrices in element.items()}


def global_matrices(blade: Blade, aerodynamics, n_elements: int, order: int, root_free: tuple,
                    shear_flexible: bool, rotor_speed: float, axial_flow: float,
                    freestream: float, air_density: float) -> dict:
    """name -> scipy.sparse (n_dofs, n_dofs) on the global degrees of freedom of
    symblade.fem.assembly (the clamped root values left out)."""
    element = element_matrices(blade, aerodynamics, n_elements, order, rotor_speed, axial_flow,
                               freestream, air_density, shear_flexible)
    return _global(element, n_elements, order, root_free, shear_flexible)


def role_matrices(blade: Blade, aerodynamics, n_elements: int, order: int, root_free: tuple,
                  shear_flexible: bool, rotor_speed: float, axial_flow: float,
                  freestream: float, air_density: float, apparent_mass: bool = True) -> dict:
    """role ("stiffness", "damping", "mass") -> scipy.sparse: the sum of the global matrices
    (``global_matrices``) of that role, the non-circulatory ones only with ``apparent_mass``;
    summed element by element, so that each role is assembled once."""
    element = element_matrices(blade, aerodynamics, n_elements, order, rotor_speed, axial_flow,
                               freestream, air_density, shear_flexible)
    by_role = {}
    for term in terms():
        if term["part"] == "non-circulatory" and not apparent_mass:
            continue
        matrices, role = element[term["name"]], term["role"]
        by_role[role] = matrices if role not in by_role else by_role[role] + matrices
    return _global(by_role, n_elements, order, root_free, shear_flexible)


def terms() -> tuple:
    """The aerodynamic matrices' records (name, role, part, description)."""
    return _module().TERMS


def wake_matrices(blade: Blade, aerodynamics, n_elements: int, order: int, root_free: tuple,
                  shear_flexible: bool, rotor_speed: float, axial_flow: float, freestream: float,
                  air_density: float, wake_points: int = WAKE_POINTS_PER_ELEMENT) -> tuple:
    """The wake states' coupling at the Gauss points p (symblade.theory.aerodynamics, (A9),
    (A10)), on the global degrees of freedom: (H (n_dofs, P), the generalised forces of a
    radian of circulatory angle of attack at p, its quadrature weight in; A_g, A_r (P, n_dofs),
    the angle of attack at p of q and of q'; the wake rates 2 |W| / c at p (P,)).  The points
    are ``wake_points`` per element (Gauss, ``wake_rule``): the states' correction of the
    quasi-steady lift, -(A_1 + A_2) alpha + (2 U / c) sum A_k beta_k z_k, vanishes point by
    point in a steady motion, so the rule need not be the structure's."""
    module = _module()
    n = len(element_dof_names(order, shear_flexible))
    h = blade.length / n_elements
    points, weights = wake_rule(wake_points)
    shape_values = quadrature.element_shape_values(order, points, h)[:, :, :n]
    x = ((np.arange(n_elements)[:, None] + points[None, :]) * h).ravel()
    values = point_parameters(blade, aerodynamics, x, rotor_speed, axial_flow, freestream,
                              air_density)
    table = kernels.table(module.AERO_PARAMETERS, values, x.size)
    dof_map = element_dof_map(n_elements, order, root_free, shear_flexible)
    n_global = int(dof_map.max()) + 1
    vectors = np.zeros((x.size, len(module.WAKE_VECTORS), module.N_FIELDS))
    rates = np.empty(x.size)
    module.wake_coupling_batch(np.ascontiguousarray(table), vectors, rates)
    # the field vectors over g = B q at each point: (points per element, fields, dofs) by
    # element
    vectors = vectors.reshape(n_elements, points.size, len(module.WAKE_VECTORS), -1)
    by_dofs = np.einsum("epkf,pfd->epkd", vectors, shape_values).reshape(x.size, -1, n)
    forces = (np.tile(weights, n_elements) * h)[:, None] * by_dofs[:, 0]
    angles, angle_rates = by_dofs[:, 1], by_dofs[:, 2]
    columns = np.repeat(dof_map, points.size, axis=0)
    kept = columns >= 0
    # each point's row holds its element's free degrees of freedom, each once: the CSR
    # arrays directly
    indptr = np.concatenate([[0], np.cumsum(np.count_nonzero(kept, axis=1))]).astype(np.int32)
    indices = columns[kept].astype(np.int32)

    def sparse(values):  # each its own index arrays (scipy.sparse may sort them in place)
        return sps.csr_matrix((values[kept], indices.copy(), indptr.copy()),
                              shape=(x.size, n_global))

    return sparse(forces).T.tocsr(), sparse(angles), sparse(angle_rates), rates


def wagner_jones() -> tuple:
    """((A_1, beta_1), (A_2, beta_2)) of Wagner's function in Jones' approximation."""
    return _module().WAGNER_JONES
