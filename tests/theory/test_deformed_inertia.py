"""The kinetic energy of the deformed section (symblade.theory.deformed_inertia) against the
statics' centrifugal potential and against the velocity integrated point by point."""
import random

import numpy as np
import sympy as sp

from symblade.theory import deformed_inertia as inertia
from symblade.theory import kinematics as kin
from symblade.theory import statics


def _values(seed):
    generator = random.Random(seed)
    symbols = (*inertia.CONFIGURATION, *inertia.RATES, *inertia.INERTIA_PARAMETERS)
    values = {s: generator.uniform(-0.7, 0.7) for s in symbols}
    for name in (kin.mass_per_length, kin.mass_inertia_flap, kin.mass_inertia_lag,
                 statics.hub_radius):
        values[name] = abs(values[name]) + 0.1
    return values


def test_the_rate_free_part_is_minus_the_centrifugal_potential():
    """Omega^2 T_0 = 1/2 Omega^2 int rho |n x X|^2 dA = -(S4)."""
    rate_free = inertia.centrifugal_part().subs(inertia.rotor_speed, 1)
    potential = statics.centrifugal_potential_density().subs(statics.rotor_speed_squared, 1)
    for seed in range(3):  # (xreplace: every key a symbol; subs' matching cost the most)
        values = _values(seed)
        assert abs(float(rate_free.xreplace(values) + potential.xreplace(values))) < 1e-12


def test_the_section_integral_equals_four_lumped_points():
    """(D2) by the mass moments against 1/2 sum m_k |V(r_k)|^2 over four point masses m/4 with
    the section's mass, centre of gravity and second moments J about M, their product included:
    at M +- sqrt(2 lambda_k / m) q_k in (eta, zeta), lambda_k and q_k the eigenpairs of J."""
    energy = inertia.kinetic_energy_density().subs(inertia.rotor_speed, 1.3)
    velocity = inertia.point_velocity().subs(inertia.rotor_speed, 1.3)
    eta, zeta = sp.symbols("eta_r zeta_r", real=True)
    for seed in range(2):
        values = _values(seed)
        m = values[kin.mass_per_length]
        lag, flap = values[kin.mass_inertia_lag], values[kin.mass_inertia_flap]
        values[kin.mass_product_of_inertia] = 0.6 * (lag * flap) ** 0.5 * (-1) ** seed
        moments = np.array([[lag, values[kin.mass_product_of_inertia]],
                            [values[kin.mass_product_of_inertia], flap]])
        center = np.array([values[kin.center_of_gravity[0]], values[kin.center_of_gravity[1]]])
        principal, axes = np.linalg.eigh(moments)
        points = [center + sign * (2 * principal[k] / m) ** 0.5 * axes[:, k]
                  for k in range(2) for sign in (1.0, -1.0)]
        lumped = 0.0
        for p in points:
            v = velocity.xreplace({**values, eta: p[0], zeta: p[1]})
            lumped += 0.5 * (m / 4) * float(v.dot(v))
        assert abs(float(energy.xreplace(values)) - lumped) < 1e-10 * abs(lumped)
