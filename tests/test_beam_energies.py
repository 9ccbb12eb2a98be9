"""The linear element's energies are the second-order expansion of the geometrically exact beam's.

The exact beam (symblade.theory.statics, deformed_inertia: position x of the pitch axis B, Gibbs
rotation c, strains (S1)) is evaluated on the small motion of the straight, pitched, precone'd
reference written in the linear element's fields: ``x = x0 + U_S + (R - I)(r_B - r_S)``,
``x' = e1 + U_S' + R' (r_B - r_S)``, ``c = theta``, ``c' = theta'`` (the Gibbs vector is
``theta + O(theta^3)``, so this is exact to second order).  The part quadratic in the fields (and
rates) of each exact density is compared, coefficient by coefficient, with the linear element's
density (symblade.theory.energies) at random station constants: strain, pre-stress,
centrifugal, kinetic (mass and rotary inertia) and Coriolis.  The strain, kinetic and
centrifugal energies are declared once (symblade.theory.beam_energies) and evaluated on the two
beams' own kinematics: the comparison checks the linear element's Beam (rotation to second
order, B carried from S, rates) against the Gibbs rotation of the exact one.  The linear
element's pre-stress work and centrifugal load, derived from the declarations, are compared
exactly with the forms written out in the linear element's fields (the oracles here).
"""
import dataclasses
import math

import numpy as np
import pytest
import sympy as sp

import jet_oracle
from symblade.theory import beam_energies, deformed_inertia, energies, parameters, statics
from symblade.theory import kinematics as kin

EPSILON = sp.Symbol("epsilon")
RATES = dict(zip(kin.FIELDS, kin.FIELD_RATES))


def _constants(seed: int) -> dict:
    """Random station constants, shared by the two theories' symbols of the same quantity."""
    rng = np.random.default_rng(seed)
    root = rng.normal(size=(6, 6))
    stiffness = root @ root.T + 6 * np.eye(6)
    values = {}
    for i in range(6):
        for j in range(i, 6):
            values[kin.stiffness_matrix[i, j]] = stiffness[i, j]
            values[statics.section_stiffness[i, j]] = stiffness[i, j]
    pitch, precone = math.radians(rng.uniform(-40, 40)), math.radians(rng.uniform(-8, 8))
    radius, hub = rng.uniform(2.0, 9.0), rng.uniform(0.0, 1.5)
    points = rng.uniform(-0.4, 0.4, size=6)
    values.update({kin.pitch: pitch, kin.precone: precone, energies.radius: radius,
                   statics.hub_radius: hub, kin.twist_rate: rng.uniform(-0.3, 0.3),
                   kin.mass_per_length: rng.uniform(5, 50),
                   kin.mass_inertia_flap: rng.uniform(0.1, 2), kin.mass_inertia_lag: rng.uniform(1, 5),
                   kin.mass_product_of_inertia: rng.uniform(-0.5, 0.5)})
    values.update(dict(zip([*kin.center_of_gravity, *kin.neutral_axis, *kin.shear_center], points)))
    values.update(dict(zip(kin.pretwist_moments, (rng.uniform(1, 5), *rng.normal(size=2),
                                                  rng.uniform(5, 20)))))
    values.update(dict(zip([*energies.cutting_force, *energies.cutting_moment],
                           rng.normal(size=6) * 1e3)))
    frame = sp.Matrix([[1, 0, 0], [0, math.cos(pitch), -math.sin(pitch)],
                       [0, math.sin(pitch), math.cos(pitch)]])
    values.update(dict(zip(statics.reference_frame, frame)))  # Lambda0: the pitch rotation
    values.update(dict(zip(statics.reference_tangent, (1.0, 0.0, 0.0))))
    values.update(dict(zip(statics.reference_position, (radius - hub, 0.0, 0.0))))
    return {k: sp.Float(v, 30) for k, v in values.items()}


def _small_motion() -> dict:
    """The exact beam's variables as functions of the linear element's fields (scaled by
    EPSILON) and rates."""
    th, dth = kin.rotation_vector(), kin.rotation_vector_derivative()
    rotation = kin.rotation_matrix(th)
    rotation_slope = kin.skew(dth) + (kin.skew(dth) * kin.skew(th) + kin.skew(th) * kin.skew(dth)) / 2
    arm = -kin.shear_center_position()
    displacement = kin.shear_center_displacement() + (rotation - sp.eye(3)) * arm
    slope = kin.e1 + kin.shear_center_displacement_derivative() + rotation_slope * arm
    motion = {}
    motion.update(dict(zip(statics.position, statics.reference_position + displacement)))
    motion.update(dict(zip(statics.position_slope, slope)))
    motion.update(dict(zip(statics.gibbs, th)))
    motion.update(dict(zip(statics.gibbs_slope, dth)))
    motion.update(dict(zip(deformed_inertia.position_rate, kin.as_rates(displacement))))
    motion.update(dict(zip(deformed_inertia.gibbs_rate, kin.as_rates(th))))
    return motion


def _second_order(expr, constants):
    """The part of an exact density quadratic in the fields and rates, at the constants.

    With the exact variables y (position, slopes, Gibbs parameters, rates) of the small motion
    ``y = y0 + y1 + y2`` (parts of first and second order in the fields), it is
    ``1/2 y1^T H y1 + g . y2`` with the gradient g and Hessian H of the density at y0, taken by
    evaluating the density (lambdified, its arithmetic only) on second-order jets seeded at y0:
    exact derivatives up to float64 rounding, far below 1e-12."""
    scale = {f: EPSILON * f for f in (*kin.FIELDS, *kin.FIELD_RATES)}
    density = sp.sympify(expr).xreplace(constants)
    motion = {k: v for k, v in _small_motion().items() if k in density.free_symbols}
    variables = list(motion)
    parts = []
    for v in variables:
        scaled = sp.expand(sp.sympify(motion[v]).xreplace(constants).xreplace(scale))
        parts.append([scaled.coeff(EPSILON, k) for k in range(3)])
    function = sp.lambdify(variables, density, jet_oracle.MODULES, cse=True)
    at = jet_oracle.derivatives(function, [float(p[0]) for p in parts])
    n = len(variables)
    total = sum(sp.Float(at.gradient[a], 17) * parts[a][2] for a in range(n))
    for a in range(n):
        for b in range(a, n):
            weight = sp.Rational(1, 2) if a == b else 1
            total += weight * sp.Float(at.hessian[a, b], 17) * parts[a][1] * parts[b][1]
    return sp.expand(total)


def _coefficients(expr) -> dict:
    return sp.Poly(sp.expand(expr), *kin.FIELDS, *kin.FIELD_RATES).as_dict()


def assert_same_quadratic_form(exact, linear, tolerance=1e-12):
    ours, theirs = _coefficients(exact), _coefficients(linear)
    scale = max(abs(float(c)) for c in theirs.values())
    for monomial in set(ours) | set(theirs):
        a, b = float(ours.get(monomial, 0)), float(theirs.get(monomial, 0))
        assert abs(a - b) <= tolerance * scale, (monomial, a, b)


SEEDS = (1,)


@pytest.mark.parametrize("seed", SEEDS)
def test_strain_energy(seed):
    """1/2 e^T C e of the Gibbs strains (S1) and the helical fibres' energy (B2) -> the linear
    element's 1/2 e1^T C e1 + U_pretwist, at a non-zero twist rate and pre-twist moments."""
    constants = _constants(seed)
    exact = _second_order(exact_strain_energy_density(), constants)
    assert_same_quadratic_form(exact, energies.strain_energy().xreplace(constants))


def exact_strain_energy_density():
    """statics.strain_energy_density() (S2), composed as statics.potential_derivatives composes
    it: the declared strain energy of the exact beam with its strains as symbols, then the
    strains (S1) of the exact beam substituted.  The same function of the exact variables;
    built directly, the helical fibres' section integral expands its integrand in the Gibbs
    strains themselves, minutes of SymPy work."""
    beam = statics.exact_beam()
    strains = sp.Matrix(sp.symbols("exact_strain1:7", real=True))
    energy = beam_energies.strain_energy(dataclasses.replace(beam, strains=strains))
    return parameters.declared_as(energy).xreplace(dict(zip(strains, beam.strains)))


def _pretwist_energy_as_written():
    """The linear element's pre-twist energy written out in its own fields (the oracle):
    ``k phi' (Gamma_x(S) Ep2 + kappa_eta Ep2_zeta - kappa_zeta Ep2_eta) + k^2 phi'^2 Ep4 / 2``,
    a fibre at |p| from S a helix inclined by k |p| that a twist rate phi' stretches by
    k phi' |p|^2, times the fibre strain and squared, integrated over the section."""
    strains = kin.section_strains()
    gamma1, _, _, _ = kin.beam_strains()
    twist, curvature_eta, curvature_zeta = strains[3:]
    ep2, ep2_eta, ep2_zeta, ep4 = kin.pretwist_moments
    k = kin.twist_rate
    return (k * twist * (gamma1[0] * ep2 + curvature_eta * ep2_zeta - curvature_zeta * ep2_eta)
            + k**2 * twist**2 * ep4 / 2)


@pytest.mark.parametrize("seed", SEEDS)
def test_helical_fibre_energy_is_the_pretwist_energy_to_second_order(seed):
    """The declared helical fibres' energy (B2) has the second-order part U_pretwist on the
    linear element's beam, the energy the linear element carried before it was declared: its
    kernels do not change."""
    constants = _constants(seed)
    declared = beam_energies.linear_density(beam_energies.helical_fibre_energy)
    assert_same_quadratic_form(declared.xreplace(constants),
                               _pretwist_energy_as_written().xreplace(constants))
    assert sp.expand(declared - _pretwist_energy_as_written()) == 0


def test_helical_fibre_energy_holds_the_trapeze_term():
    """About a state of axial strain Gamma_x0 (at S), the Hessian of the declared strain energy
    in the twist gains Gamma_x0 Ep2 (the tension's work on the fibres' helices, N k_A^2 with
    N = EA Gamma_x0 and k_A^2 = Ep2 / EA) beyond C_44 + k^2 Ep4: a fibre at |p| from S, slope
    kappa_x |p| under a twist rate, is lengthened by |p|^2 kappa_x^2 / 2."""
    strains = sp.Matrix(sp.symbols("e1:7", real=True))
    stiffness = sp.Matrix(6, 6, lambda i, j: sp.Symbol(f"C{min(i, j) + 1}{max(i, j) + 1}"))
    beam = beam_energies.Beam(sp.zeros(3, 1), sp.eye(3), strains, stiffness)
    energy = beam_energies.strain_energy(beam)
    ep2, _, _, ep4 = kin.pretwist_moments
    axial = sp.Symbol("Gamma_x0", real=True)
    at_state = {strains[0]: axial, **{e: 0 for e in strains[1:]}}
    twist_stiffness = sp.diff(energy, strains[3], 2).xreplace(at_state)
    expected = stiffness[3, 3] + kin.twist_rate**2 * ep4 + axial * ep2
    assert sp.expand(twist_stiffness - expected) == 0


@pytest.mark.parametrize("seed", SEEDS)
def test_prestress_energy(seed):
    """The pre-stressed reference's strain energy 1/2 (e0 + e)^T C (e0 + e) has the second-order
    part 1/2 e1^T C e1 + sigma0 . e2: sigma0 (the cutting force and the moment about B,
    ``M_B = M_S + r_S x F``, section frame) times the exact strains' second-order part is the
    linear element's F . Gamma2 + M_S . kappa2."""
    constants = _constants(seed)
    force = energies.cutting_force.xreplace(constants)
    moment = (energies.cutting_moment + kin.shear_center_position().cross(energies.cutting_force))
    frame = statics.reference_frame.xreplace(constants)
    resultants = sp.Matrix([*(frame.T * force), *(frame.T * moment.xreplace(constants))])
    work = (resultants.T * statics.section_strains())[0, 0]
    exact = _second_order(work, constants)
    assert_same_quadratic_form(exact, energies.prestress_energy().xreplace(constants))


def _prestress_work_as_written():
    """The oracle: the steady cutting force F and moment M_S about S (blade frame) times the
    second-order strains of the rigid section at S, ``F . Gamma_2 + M_S . kappa_2`` with
    ``Gamma_2 = 1/2 th x (th x e1) - th x U_S'`` and ``kappa_2 = -1/2 th x th'``
    (kinematics.beam_strains)."""
    _, gamma2, _, kappa2 = kin.beam_strains()
    return energies.cutting_force.dot(gamma2) + energies.cutting_moment.dot(kappa2)


def test_prestress_energy_is_the_work_on_the_second_order_strains():
    """sigma0 . e_2 of the declared strains at B (section frame) is F . Gamma_2 + M_S . kappa_2
    at S (blade frame), identically: the kernels' Kg does not change."""
    assert sp.expand(energies.prestress_energy() - _prestress_work_as_written()) == 0


def _centrifugal_load_as_written():
    """The oracle: ``f = int rho P X dA`` and ``m_S = int rho (r - r_S) x P X dA`` of the straight
    reference, X = radius e1 + r, integrated over the section with its mass moments about M."""
    point = kin.MASS_POINT.position
    field = kin.normal_to_rotor_axis(energies.radius * kin.e1 + point)
    moment = (point - kin.shear_center_position()).cross(field)
    integral = lambda v: v.applyfunc(lambda e: sp.expand(kin.section_integral(e, kin.MASS_MOMENTS)))
    return integral(field), integral(moment)


def test_centrifugal_load_is_the_first_variation_of_the_potential():
    """The load derived from the declared centrifugal potential (B3) is int rho P X and
    int rho (r - r_S) x P X, identically (precone and pitch symbolic)."""
    force, moment = energies.centrifugal_load()
    written_force, written_moment = _centrifugal_load_as_written()
    assert (force - written_force).applyfunc(sp.expand) == sp.zeros(3, 1)
    assert (moment - written_moment).applyfunc(sp.expand) == sp.zeros(3, 1)


@pytest.mark.parametrize("seed", SEEDS)
def test_centrifugal_energy(seed):
    """The declared centrifugal potential (B3) on the exact beam (S4), per Omega^2 -> its
    second-order part on the linear Beam, -T_centrifugal."""
    constants = {**_constants(seed), statics.rotor_speed_squared: sp.Float(1)}
    exact = _second_order(-statics.centrifugal_potential_density(), constants)
    assert_same_quadratic_form(exact, energies.centrifugal_energy().xreplace(constants))


@pytest.fixture(scope="module")
def kinetic():
    """The exact kinetic energy (D2) by powers of the rotor speed, second order, seed 1."""
    constants = _constants(SEEDS[0])
    density, speed = deformed_inertia.kinetic_energy_density(), deformed_inertia.rotor_speed
    at = {omega: density.xreplace({speed: omega}) for omega in (-1, 0, 1)}  # quadratic in Omega
    powers = (at[0], (at[1] - at[-1]) / 2, (at[1] + at[-1]) / 2 - at[0])
    parts = {k: _second_order(power, constants) for k, power in enumerate(powers)}
    return constants, parts


def test_kinetic_energy(kinetic):
    """1/2 int rho |X_t|^2 -> T_mass + T_rotary (translational, torsional and rotary inertia)."""
    constants, parts = kinetic
    linear = energies.kinetic_energy_mass() + energies.kinetic_energy_rotary()
    assert_same_quadratic_form(parts[0], linear.xreplace(constants))


def test_coriolis_coupling(kinetic):
    """int rho X_t . (n x X), per Omega: its skew part between rates and fields is the linear
    element's Dg (the exact density differs by the total time derivative d/dt (d2 . n x X0))."""
    constants, parts = kinetic

    def skew(energy):
        coupling = energies.quadratic_form(energy, kin.FIELD_RATES, kin.FIELDS)
        return (coupling - coupling.T) / 2

    exact = skew(parts[1])
    linear = skew(energies.kinetic_energy_gyroscopic().xreplace(constants))
    difference = np.array((exact - linear).tolist(), dtype=float)
    assert np.abs(difference).max() <= 1e-12 * np.abs(np.array(linear.tolist(), dtype=float)).max()


def test_centrifugal_part_of_the_kinetic_energy(kinetic):
    """Omega^2/2 int rho |n x X|^2 of (D2) -> T_centrifugal, as the statics' (S4)."""
    constants, parts = kinetic
    assert_same_quadratic_form(parts[2], energies.centrifugal_energy().xreplace(constants))
