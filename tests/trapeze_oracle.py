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


def steady_twist_trapeze_energies(section, length, hub_radius, twist_rate, n_points=200):
    """(tension, steady_twist, cross): the trapeze energies per Omega^2 of the strip of ``section`` (S = N = M
    at its centre, no precone, pitch ``section.pitch_deg`` at the root growing by
    ``twist_rate`` [rad/m] along the span) for the twist field phi = x and the axial field
    u = x: ``1/2 int K_phi phi'^2 dx`` in its steady stretch's and its steady twist's parts, and
    ``int K_u u' phi' dx`` (phi' = u' = 1).

    A fibre at p from the centre of the pre-twisted section (its helix inclined by k |p|) is
    stretched by ``eps = Gamma_x + |p|^2 (k kappa_x + kappa_x^2 / 2)`` (Gamma_x = u', kappa_x =
    phi'); 1/2 int E eps^2 dA + 1/2 GJ kappa_x^2 has the quadratic part
    ``1/2 EA Gamma_x^2 + k Ep2 Gamma_x kappa_x + 1/2 (GJ + k^2 Ep4) kappa_x^2`` and the cubic
    part ``Gamma_x Ep2 kappa_x^2 / 2 + k Ep4 kappa_x^3 / 2`` (Ep2 = int E |p|^2 = EI_flap +
    EI_lag, Ep4 = int E |p|^4 dA).  The cubic part's Hessian about the steady strains
    (Gamma_x0, kappa_x0), to first order in them:

        K_phi = Gamma_x0 Ep2 + 3 k Ep4 kappa_x0,   K_u = kappa_x0 Ep2.

    The steady strains per Omega^2 solve the quadratic part's Hessian for the steady tension and
    torque, ``[[EA, k Ep2], [k Ep2, GJ + k^2 Ep4]] (Gamma_x0, kappa_x0) = (T, M_x)`` (the
    bending strains stay apart: the strip's third moments vanish), T(x) the tension of
    ``torsion_with_trapeze`` per Omega^2 and M_x the centrifugal torque: a section at pitch psi
    has the centrifugal potential ``-Omega^2 / 2 (I_lag cos^2 psi + I_flap sin^2 psi)`` per span
    (its chord in the rotor plane at psi = 0), so the distributed torque
    ``m_x = -Omega^2 (I_lag - I_flap) sin psi cos psi`` and, the tip free,
    ``M_x(x) = int_x^L m_x ds``.  Without pre-twist, Gamma_x0 = T / EA and kappa_x0 = M_x / GJ."""
    nodes, weights = np.polynomial.legendre.leggauss(n_points)
    x = (nodes + 1) * length / 2
    w = weights * length / 2
    tension = section.mass_per_length * (hub_radius * (length - x) + (length**2 - x**2) / 2)
    spread = section.mass_inertia_lag - section.mass_inertia_flap
    root = math.radians(section.pitch_deg)
    pitch_tip, pitch = root + twist_rate * length, root + twist_rate * x
    if twist_rate == 0.0:
        torque = -spread * math.sin(pitch_tip) * math.cos(pitch_tip) * (length - x)
    else:  # int_x^L sin(2 psi(s)) / 2 ds, psi linear in s
        torque = -spread * (np.cos(2 * pitch) - math.cos(2 * pitch_tip)) / (4 * twist_rate)
    polar = section.EI_flap + section.EI_lag
    eta4, _, eta2zeta2, _, zeta4 = section.stiffness_fourth_moments
    fourth = eta4 + 2 * eta2zeta2 + zeta4
    pair = np.array([[section.EA, twist_rate * polar],
                     [twist_rate * polar, section.GJ + twist_rate**2 * fourth]])
    steady_stretch, steady_twist = np.linalg.solve(pair, np.array([tension, torque]))
    by_tension = 0.5 * np.sum(w * steady_stretch * polar)
    by_steady_twist = 0.5 * np.sum(w * 3 * twist_rate * fourth * steady_twist)
    cross = np.sum(w * steady_twist * polar)
    return float(by_tension), float(by_steady_twist), float(cross)
