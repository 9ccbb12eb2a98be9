"""An independent answer for the trapeze term: the torsion of a rotating, clamped-free uniform
bar whose section is symmetric about its centre (S = N = M), by Rayleigh-Ritz (nothing here uses
symblade's elements or energies).

Tension of the centrifugal field (closed form, linear in the load: the steady stretch neglected)
``T(x) = m Omega^2 int_x^L (R + s) ds = m Omega^2 (R (L - x) + (L^2 - x^2) / 2)``; the twist's
energy per span ``1/2 (GJ + T k_A^2) phi'^2 + 1/2 Omega^2 (I_lag - I_flap) cos(2 theta) phi^2``
(the fibres at |p| from the axis, slope phi' |p|, lengthened by |p|^2 phi'^2 / 2 under the fibre
stress T E / EA: T int E |p|^2 dA / EA = T k_A^2 with int E |p|^2 dA = EI_flap + EI_lag about
the centre; the propeller moment of a section at pitch theta turned by phi in the centrifugal
field), kinetic ``1/2 I_p phi_t^2``.  Basis sin((2j - 1) pi x / 2L), which meets phi(0) = 0 and
the free end's phi'(L) = 0; 48 terms converge to far below the tests' tolerances.
"""
from __future__ import annotations

import math

import numpy as np


def torsion_with_trapeze(section, length, hub_radius, rotor_speed, n_modes=1, n_terms=48):
    """(with, without): the lowest ``n_modes`` torsional angular frequencies [rad/s] of the bar
    of ``section`` (its EA, EI_flap, EI_lag, GJ, mass per length and mass inertias, pitch_deg)
    at ``rotor_speed`` [rad/s], with and without the trapeze term T k_A^2."""
    nodes, weights = np.polynomial.legendre.leggauss(200)
    x = (nodes + 1) * length / 2
    w = weights * length / 2
    tension = section.mass_per_length * rotor_speed**2 * (
        hub_radius * (length - x) + (length**2 - x**2) / 2)
    radius_of_gyration = (section.EI_flap + section.EI_lag) / section.EA
    waves = (2 * np.arange(1, n_terms + 1) - 1) * math.pi / (2 * length)
    shapes, slopes = np.sin(np.outer(x, waves)), waves * np.cos(np.outer(x, waves))
    polar = section.mass_inertia_flap + section.mass_inertia_lag
    propeller = rotor_speed**2 * (section.mass_inertia_lag - section.mass_inertia_flap) * math.cos(
        2 * math.radians(section.pitch_deg))
    mass = polar * shapes.T @ (w[:, None] * shapes)
    results = []
    for factor in (1.0, 0.0):
        twist = section.GJ + factor * tension * radius_of_gyration
        stiffness = slopes.T @ ((w * twist)[:, None] * slopes) + propeller * shapes.T @ (
            w[:, None] * shapes)
        eigenvalues = np.sort(np.linalg.eigvalsh(np.linalg.solve(mass, stiffness)).real)
        results.append(np.sqrt(eigenvalues[:n_modes]))
    return tuple(results)
