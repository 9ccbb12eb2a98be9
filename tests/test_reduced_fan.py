"""The certified reduced-basis fan (fan_diagram(method="reduced"), symblade.linalg.reduced_basis)
against full solves at every speed and against a dense reference."""
import dataclasses
import functools
import math
import warnings

import numpy as np
import pytest

import symblade
from symblade.analysis import guards, reduced_fan
from symblade.analysis.fan import REDUCED_TOLERANCE, fan_diagram
from symblade.fem import steady_state
from symblade.fem.stiffness import deformation_solver
from symblade.linalg import reduced_basis
from symblade.linalg.gyroscopic import solve_dense

PAPER_SPEEDS = np.linspace(0.0, 7.0, 71)
ELEMENTS = 12


@functools.lru_cache(maxsize=None)
def paper_fan_pair(case):
    return both(symblade.princeton_blade(case))


def both(blade, speeds=PAPER_SPEEDS, n_modes=13, elements=ELEMENTS):
    return tuple(fan_diagram(blade, speeds, elements, n_modes, progress=False, threads=1,
                             method=method) for method in ("reduced", "full"))


def assert_same_branches(reduced, full):
    """The same speeds (refinement included), labels and branches: every frequency within its
    certified bound plus the full solve's own error, both below REDUCED_TOLERANCE."""
    assert reduced.method == "reduced" and full.method == "full"
    np.testing.assert_array_equal(reduced.rotor_speeds_hz, full.rotor_speeds_hz)
    assert reduced.labels == full.labels
    difference = np.abs(reduced.frequencies_hz - full.frequencies_hz)
    assert np.all(difference <= 2.0 * REDUCED_TOLERANCE * full.frequencies_hz), \
        float(np.max(difference / full.frequencies_hz))
    bounds = reduced.frequency_bounds_hz
    solved = ~np.isnan(bounds[:, 0])
    assert np.all(np.isnan(bounds[~solved]))  # the anchors, solved in full
    assert np.all(bounds[solved] <= REDUCED_TOLERANCE * reduced.frequencies_hz[solved])
    anchors = set(reduced.anchor_speeds_hz)
    assert all((not s) == (speed in anchors) for speed, s in zip(reduced.rotor_speeds_hz, solved))
    return solved


@pytest.mark.parametrize("case", ["I", "II", "III", "IV"])
def test_paper_blades_71_speeds_13_branches(case):
    reduced, full = paper_fan_pair(case)
    solved = assert_same_branches(reduced, full)
    assert solved.sum() > 0.8 * len(solved)  # most speeds on the reduced basis


def test_certificate_adds_anchors():
    """Blade IV on the paper's speeds: the first three anchors (ends and middle) do not certify
    the low speeds, where the offset modes turn most; the anchors added there do."""
    reduced, full = paper_fan_pair("IV")
    first = {0.0, float(PAPER_SPEEDS[35]), 7.0}
    assert first < set(reduced.anchor_speeds_hz)


def test_veering_refines_alike():
    """Blade III's branches veer (the MAC between steps of 0.5 Hz falls below 0.9): the step
    halvings are the same with the reduced basis, the inserted speeds solved on it (or in
    full where it does not certify them)."""
    speeds = np.linspace(0.0, 7.0, 15)
    reduced, full = both(symblade.princeton_blade("III"), speeds)
    assert len(full.rotor_speeds_hz) > len(speeds) + 5
    solved = assert_same_branches(reduced, full)
    assert np.any(solved & ~reduced.requested)
    # the speeds of an interval on two threads: the same fan, to rounding
    two = fan_diagram(symblade.princeton_blade("III"), speeds, ELEMENTS, 13, progress=False,
                      threads=2, method="reduced")
    np.testing.assert_array_equal(two.rotor_speeds_hz, reduced.rotor_speeds_hz)
    np.testing.assert_array_equal(two.anchor_speeds_hz, reduced.anchor_speeds_hz)
    np.testing.assert_allclose(two.frequencies_hz, reduced.frequencies_hz, rtol=1e-12)


def test_span_varying_blade_and_precone():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", symblade.SymbladeWarning)
        blade = symblade.read_bmodes(symblade.data_path("Test01_nonunif_blade.bmi")).blade
    top = blade_speed_scale(blade)  # where 1P meets the first branch
    assert_same_branches(*both(blade, np.linspace(0.0, top, 25), n_modes=8))
    # coned 5 deg, blade III diverges between 4.08 and 4.38 Hz on this mesh: both fans stop there
    coned = dataclasses.replace(symblade.princeton_blade("III"), precone_deg=5.0)
    with pytest.warns(symblade.SymbladeWarning, match="not positive definite"):
        reduced, full = both(coned, np.linspace(0.0, 7.0, 25), n_modes=8)
    assert reduced.rotor_speeds_hz[-1] < 7.0
    assert_same_branches(reduced, full)


def blade_speed_scale(blade):
    """The first frequency at rest [Hz]: a speed range that turns the branches noticeably."""
    return float(symblade.solve(blade, 0.0, n_elements=ELEMENTS, n_modes=1).frequencies_hz[0])


def _projected_system(n_solve: int, anchor_speeds: tuple):
    """Blade IV on 6 elements: its matrices and the system projected on the modes of full
    solves at ``anchor_speeds`` [Hz] (their real and imaginary parts, mass-orthonormal)."""
    blade = symblade.princeton_blade("IV")
    matrices = guards.checked_assemble(steady_state.steady_blade(blade, 7.0), 6, 3)
    stiffness, gyroscopic, mass = reduced_fan.matrices_by_power(matrices)
    anchors = [symblade.analysis.modal.solve_matrices(matrices, blade, s, n_solve)
               for s in anchor_speeds]
    vectors = np.hstack([a.vectors for a in anchors])
    return matrices, reduced_basis.ProjectedSystem(
        reduced_basis.mass_orthonormal(mass, np.hstack([vectors.real, vectors.imag])),
        stiffness, gyroscopic, mass, reduced_fan.deformation_products(matrices))


def test_bound_holds_against_dense_reference():
    """On 6 elements the dense Hermitian reduction of the full matrices is the reference: every
    reduced frequency lies within its certified bound of it (plus the dense solve's rounding,
    a few eps times the largest frequency of the mesh against each)."""
    n_solve = 10
    matrices, system = _projected_system(n_solve, (0.0, 7.0))
    checked = 0
    for speed in np.linspace(0.5, 6.5, 7):
        omega = 2.0 * math.pi * speed
        theta, reduced = reduced_basis.projected_modes(system, omega, n_solve)
        ritz = reduced_basis.certify(system, omega, theta, reduced, n_solve,
                                     deformation_solver(matrices, omega), REDUCED_TOLERANCE,
                                     1e-3)
        M, G, K = system.band_matrices(omega)
        dense = solve_dense(M, G, K, n_solve).omega
        rounding = 64 * np.finfo(float).eps * dense[-1]
        assert ritz.complete
        assert np.all(np.abs(ritz.omega - dense) <= ritz.bounds + rounding)
        checked += np.count_nonzero(np.abs(ritz.omega - dense) > rounding)
        # the residual is the eigen-equation's: without the certificate's count the bounds are
        # refused, with it the linear bound rho / (1/theta) always holds
        assert np.all(ritz.bounds <= ritz.omega * ritz.residuals / (1 - ritz.residuals))
    assert checked > 0  # the bound was tested where the error is above the dense rounding


def test_certificate_measures_the_quotient_on_the_full_system():
    """The projected stiffness carries rounding of about eps times its largest entry (the
    energy of the basis's stiffest direction), which for the lowest modes can be far above
    eps times their own energy: here a symmetric perturbation of 1e-6 of the lowest mode's
    energy (in the spectral norm) stands for it.  It moves the projected problem's lowest
    frequencies by more than the tolerance while their vectors stay close to the modes, so a
    certificate that took the projected Rayleigh quotient as exact would certify a wrong
    frequency; it measures the quotient on the full system (the defect q^H P(i theta) q) and
    corrects it, so every frequency stays within its bound of the dense reference."""
    n_solve = 10
    matrices, system = _projected_system(n_solve, (2.6, 3.4))
    projected = system.projected["stiffness"][0]
    noise = np.random.default_rng(7).standard_normal(projected.shape)
    noise += noise.T
    speed = 3.0
    omega = 2.0 * math.pi * speed
    blade = symblade.princeton_blade("IV")
    lowest = symblade.analysis.modal.solve_matrices(matrices, blade, speed, 1).frequencies_hz[0]
    projected += 1e-6 * (2.0 * math.pi * lowest)**2 * noise / np.linalg.norm(noise, 2)
    theta, reduced = reduced_basis.projected_modes(system, omega, n_solve)
    ritz = reduced_basis.certify(system, omega, theta, reduced, n_solve,
                                 deformation_solver(matrices, omega), REDUCED_TOLERANCE, 1e-3)
    M, G, K = system.band_matrices(omega)
    dense = solve_dense(M, G, K, n_solve).omega
    rounding = 64 * np.finfo(float).eps * dense[-1]
    # the perturbation moves the projected problem's lowest frequency well beyond the bound
    assert abs(theta[0] - dense[0]) > 10.0 * (REDUCED_TOLERANCE * dense[0] + rounding)
    assert ritz.complete
    assert np.all(np.abs(ritz.omega - dense) <= ritz.bounds + rounding)


def test_projection_in_deformation_coordinates():
    """The stiffness's products from element deformations (beside the nodal parts' bands)
    equal the band products, per power of the speed: the elastic stiffness at Omega^0 and, on
    a section with stiffness moments, the split Kg at Omega^2 (its deformation part the
    trapeze term) with Kf."""
    matrices = guards.checked_assemble(symblade.princeton_blade("II"), 5, 3)
    stiffness, _, _ = reduced_fan.matrices_by_power(matrices)
    basis = np.random.default_rng(3).standard_normal((matrices.n_dofs, 4))
    accurate = reduced_fan.deformation_products(matrices)
    assert set(accurate) == set(stiffness) == {0, 2}
    for power, products in accurate.items():
        product, projected = products(basis)
        exact = stiffness[power] @ basis
        np.testing.assert_allclose(product, exact, rtol=0, atol=1e-12 * np.abs(exact).max())
        np.testing.assert_allclose(projected, basis.T @ exact, rtol=1e-12,
                                   atol=1e-12 * np.abs(projected).max())


def test_mass_orthonormal_deflates():
    matrices = guards.checked_assemble(symblade.princeton_blade("I"), 4, 3)
    _, _, mass = reduced_fan.matrices_by_power(matrices)
    x = np.random.default_rng(5).standard_normal((matrices.n_dofs, 3))
    candidates = np.column_stack([x, x[:, 0] + 1e-13 * x[:, 1], x[:, 1] - x[:, 2]])
    basis = reduced_basis.mass_orthonormal(mass, candidates)
    assert basis.shape[1] == 3
    np.testing.assert_allclose(basis.T @ (mass @ basis), np.eye(3), atol=1e-13)


@pytest.mark.parametrize("change, reason", [
    (lambda b: dataclasses.replace(b, damping=symblade.Damping.rayleigh(0.5, 1e-4)), "damping"),
    (lambda b: dataclasses.replace(b, root=symblade.Root.hinge()), "root"),
])
def test_what_the_reduced_path_does_not_carry_is_solved_in_full(change, reason):
    blade = change(symblade.princeton_blade("I"))
    speeds = [1.0, 2.0, 4.0, 6.0]  # a hinge without a spring has no stiffness at rest
    with pytest.warns(symblade.SymbladeWarning, match=f"solved in full: .*{reason}"):
        asked = fan_diagram(blade, speeds, 6, 3, progress=False, method="reduced")
    full = fan_diagram(blade, speeds, 6, 3, progress=False)
    assert asked.method == full.method == "full"
    np.testing.assert_array_equal(asked.frequencies_hz, full.frequencies_hz)


def test_deformed_state_is_solved_in_full():
    blade = symblade.princeton_blade("I")
    with pytest.warns(symblade.SymbladeWarning, match="deformed state is solved in full"):
        fan = fan_diagram(blade, [0.0, 3.0], 6, 3, progress=False, equilibrium="deformed",
                          method="reduced")
    assert fan.method == "full" and fan.equilibrium_kind == "deformed"


def test_method_is_checked():
    with pytest.raises(symblade.InputError, match="method must be one of"):
        fan_diagram(symblade.princeton_blade("I"), [0.0, 1.0], 4, 2, method="fast")
