"""The aerodynamic element matrices and the wake states' coupling (symblade.fem.aerodynamics)
against the quadrature written out here point by point: L sum_q w_q B_q^T D(x_q) B_q with the
dense product of the generated densities D and the shape functions B, and the wake's
H, A_g, A_r point by point, on a rotor in hover (every term present) and a wing."""
import numpy as np
import pytest

import symblade
from symblade.analysis import aeroelastic
from symblade.fem import aerodynamics, kernels, quadrature
from symblade.fem.assembly import element_dof_map, element_dof_names
from symblade.fem.blade import PRINCETON
from symblade.linalg.banded import BandMatrix
from symblade.reports import flutter as report

N_ELEMENTS = 4


def _hover():
    blade = symblade.princeton_blade("IV")
    aero = symblade.Aerodynamics.thin_airfoil(PRINCETON["chord"], (PRINCETON["chord"] / 4, 0.0))
    return blade, aero, 6.0, 0.0, 1.225


def _wing():
    blade, aero = report.goland_wing()
    return blade, aero, 0.0, 140.0, report.GOLAND["air_density"]


@pytest.fixture(scope="module", params=["hover", "wing"])
def case(request):
    blade, aero, speed_hz, flow_speed, density = {"hover": _hover, "wing": _wing}[request.param]()
    system = aeroelastic.aeroelastic_system(blade, aero, speed_hz, flow_speed, density,
                                            N_ELEMENTS, 4)
    matrices = system.matrices
    flows = aeroelastic.flows(speed_hz, flow_speed)
    arguments = (matrices.order, 2 * np.pi * speed_hz, *flows, density)
    return system.blade, aero, matrices, arguments


def _shape_values(order, points, h, n):
    station = kernels.station_module()
    values = np.zeros((len(points), station.N_FIELDS, kernels.element_module(order).N_DOFS))
    for q, xi in enumerate(points):
        getattr(station, f"shape_functions_order{order}")(xi, h, values[q])
    return values[:, :, :n]


def test_element_matrices_are_the_dense_quadrature(case):
    blade, aero, matrices, (order, omega, axial, freestream, density) = case
    module = kernels.aerodynamics_module()
    h = blade.length / N_ELEMENTS
    n = len(element_dof_names(order, matrices.shear_flexible))
    shapes = _shape_values(order, quadrature.POINTS, h, n)
    expected = np.zeros((N_ELEMENTS, len(module.OUTPUTS), n, n))
    density_out = np.empty((len(module.OUTPUTS), module.N_FIELDS, module.N_FIELDS))
    for e in range(N_ELEMENTS):
        for q, (xi, weight) in enumerate(zip(quadrature.POINTS, quadrature.WEIGHTS)):
            x = np.array([(e + xi) * h])
            values = aerodynamics.point_parameters(blade, aero, x, omega, axial, freestream,
                                                   density)
            module.density_matrices(*kernels.table(module.AERO_PARAMETERS, values, 1)[0],
                                    density_out)
            expected[e] += weight * h * np.einsum("ai,kac,cj->kij", shapes[q], density_out,
                                                  shapes[q])
    element = aerodynamics.element_matrices(blade, aero, N_ELEMENTS, order, omega, axial,
                                            freestream, density, matrices.shear_flexible)
    for k, name in enumerate(module.OUTPUTS):
        scale = max(np.abs(expected[:, k]).max(), 1e-300)
        assert np.abs(element[name] - expected[:, k]).max() <= 1e-13 * scale, name
    assert any(np.abs(element[name]).max() > 0 for name in ("Ka", "Da", "Mn"))
    # the roles' sums are the sums of the global matrices of each role
    roles = aerodynamics.role_matrices(blade, aero, N_ELEMENTS, order, matrices.root_free,
                                       matrices.shear_flexible, omega, axial, freestream,
                                       density)
    parts = aerodynamics.global_matrices(blade, aero, N_ELEMENTS, order, matrices.root_free,
                                         matrices.shear_flexible, omega, axial, freestream,
                                         density)
    for role, matrix in roles.items():
        total = sum(parts[t["name"]] for t in aerodynamics.terms() if t["role"] == role)
        assert abs(matrix - total).max() <= 1e-14 * abs(total).max()


def test_the_wake_coupling_is_the_point_by_point_one(case):
    blade, aero, matrices, (order, omega, axial, freestream, density) = case
    module = kernels.aerodynamics_module()
    h = blade.length / N_ELEMENTS
    n = len(element_dof_names(order, matrices.shear_flexible))
    points, weights = aerodynamics.wake_rule(3)
    shapes = _shape_values(order, points, h, n)
    dof_map = element_dof_map(N_ELEMENTS, order, matrices.root_free, matrices.shear_flexible)
    n_global = int(dof_map.max()) + 1
    size = N_ELEMENTS * points.size
    H, Ag, Ar, S = (np.zeros((n_global, size)), np.zeros((size, n_global)),
                    np.zeros((size, n_global)), np.zeros(size))
    vectors = np.zeros((len(module.WAKE_VECTORS), module.N_FIELDS))
    for e in range(N_ELEMENTS):
        kept = dof_map[e] >= 0
        for q in range(points.size):
            p = e * points.size + q
            values = aerodynamics.point_parameters(blade, aero, np.array([(e + points[q]) * h]),
                                                   omega, axial, freestream, density)
            S[p] = module.wake_coupling(*kernels.table(module.AERO_PARAMETERS, values, 1)[0],
                                        vectors)
            H[dof_map[e][kept], p] = (weights[q] * h * shapes[q].T @ vectors[0])[kept]
            Ag[p, dof_map[e][kept]] = (vectors[1] @ shapes[q])[kept]
            Ar[p, dof_map[e][kept]] = (vectors[2] @ shapes[q])[kept]
    forces, angles, angle_rates, rates = aerodynamics.wake_matrices(
        blade, aero, N_ELEMENTS, order, matrices.root_free, matrices.shear_flexible, omega,
        axial, freestream, density)
    for got, expected in ((forces, H), (angles, Ag), (angle_rates, Ar)):
        assert np.abs(got.toarray() - expected).max() <= 1e-14 * np.abs(expected).max()
    assert rates == pytest.approx(S, rel=1e-15)


@pytest.mark.parametrize("skew", [False, True])
def test_a_band_matrix_to_sparse_is_its_dense_matrix(skew):
    upper = np.random.default_rng(3).standard_normal((9, 4))
    upper[2, 1] = 0.0
    if skew:
        upper[:, 0] = 0.0
    sign = -1.0 if skew else 1.0
    dense = np.zeros((9, 9))
    for i in range(9):
        for d in range(4):
            if i + d < 9:
                dense[i, i + d], dense[i + d, i] = upper[i, d], sign * upper[i, d]
    sparse = BandMatrix(upper, skew).to_sparse()
    assert np.array_equal(sparse.toarray(), dense)
    assert sparse.nnz == np.count_nonzero(dense)
