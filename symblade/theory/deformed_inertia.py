"""Inertia of the geometrically exact blade about a deformed configuration (SymPy only).

The configuration of a span station is that of symblade.theory.statics: the position ``x`` of
the pitch axis point B and the Gibbs parameters ``c`` of the section rotation R, blade frame.  A
section point r = (0, eta, zeta) (section frame, from B) sits at

    X = hub_radius e1 + x + R(c) Lambda0 r                                                     (D1)

from the rotor centre.  In the blade frame, turning with Omega about the rotor axis n (tilted by
the precone), its absolute velocity is ``V = X_t + Omega n x X``; with the rates (x_t, c_t) of
the station's values, ``X_t = x_t + (sum_k dR/dc_k c_t,k) Lambda0 r``.  V is linear in r,
``V = a + B r``, so the kinetic energy per unit span is

    T = 1/2 int rho |V|^2 dA = 1/2 (m |a|^2 + 2 m a . B r_M + trace(B S B^T)),           (D2)

with the section's mass moments about B: ``S = int rho r r^T dA = m r_M r_M^T + J``, J the
second moments about the centre of gravity M (symblade.theory.beam_energies.SectionMass: the
lag and flap inertias and their product).  T is the declared kinetic energy
(symblade.theory.beam_energies.kinetic_energy, (B2)) evaluated on this station's motion
(``moving_beam``): the term a model adds to it reaches these kernels as it reaches the linear
element.  T = T_2 + Omega T_1 + Omega^2 T_0 in powers of the rates:

* mass density ``M = d2 T / d(rates)^2``, at the configuration (x, c);                      (D3)
* T_1 = g(x, c) . rates: Lagrange's equations give ``d/dt dT_1/d rates - dT_1/dq = (J -
  J^T) rates`` with ``J = dg/dq``: the gyroscopic (Coriolis) density per unit rotor speed
  ``G = J - J^T``, skew;                                                                    (D4)
* Omega^2 T_0 = 1/2 Omega^2 int rho |n x X|^2 dA: the negative of the statics' centrifugal
  potential (S4), already in the tangent stiffness there.

Linearised about an equilibrium (x0, c0), the small motion obeys ``M q'' + Omega G q' + K_T q =
0`` with K_T the Hessian of the statics' total potential and M, G of (D3), (D4) at (x0, c0).
The fields at a point are linear in the element's nodal values (quadratic Lagrange functions,
the statics' element), so the element matrices are ``sum_q w_q L N_q^T M N_q`` and ``sum_q w_q
L N_q^T G N_q``.  Their quadrature is the three-point Gauss rule: exact for N^T N of the
quadratic shape functions (degree 4) on a uniform element, i.e. the consistent mass; the
statics' reduced two-point rule would integrate the mass inexactly.
"""
from __future__ import annotations

import dataclasses
from functools import lru_cache

import sympy as sp

from . import beam_energies
from . import kinematics as kin
from . import parameters
from . import statics

# ---- variables at a station ------------------------------------------------------------------
CONFIGURATION = (*statics.position, *statics.gibbs)  # (x, c), blade frame
position_rate = sp.Matrix(sp.symbols("xt_B yt_B zt_B", real=True))  # dx/dt [m/s]
gibbs_rate = sp.Matrix(sp.symbols("ct_x ct_y ct_z", real=True))  # dc/dt [1/s]
RATES = (*position_rate, *gibbs_rate)
rotor_speed = beam_energies.rotor_speed  # Omega [rad/s]; the kernels take Omega = 1
_INERTIA = (*statics.reference_frame, kin.precone, statics.hub_radius, *statics.MASS_CONSTANTS)
# ... and the section constants the declared kinetic energy adds (an added mass)
INERTIA_PARAMETERS = (*_INERTIA, *(s for s in beam_energies.declared_constants(
    beam_energies.kinetic_energy) if s not in _INERTIA))

# section point (eta, zeta) in the section frame, from B
_section_point = sp.Matrix([0, *sp.symbols("eta_r zeta_r", real=True)])


def mass_gauss_rule() -> tuple:
    """The three-point Gauss rule on [0, 1]: (points, weights), exact for quintics."""
    xi = statics.xi
    roots = sp.Poly(sp.legendre(3, 2 * xi - 1), xi).all_roots()
    points = tuple(sp.nsimplify(r) for r in roots)
    weights = tuple(sp.Rational(5, 18) if p != sp.Rational(1, 2) else sp.Rational(4, 9)
                    for p in points)
    return points, weights


def mass_interpolation() -> tuple:
    """The shape functions at the three-point rule's points: a tuple per point of a tuple per
    node."""
    points, _ = mass_gauss_rule()
    functions = statics.shape_functions()
    return tuple(tuple(sp.nsimplify(f.subs(statics.xi, p)) for f in functions) for p in points)


def point_velocity() -> sp.Matrix:
    """V = X_t + Omega n x X of the section point of (D1) (blade frame)."""
    rotation = statics.gibbs_rotation()
    rate_of_rotation = sum((rotation.diff(statics.gibbs[k]) * gibbs_rate[k] for k in range(3)),
                           sp.zeros(3, 3))
    frame = statics.reference_frame
    location = statics.hub_radius * kin.e1 + statics.position + rotation * frame * _section_point
    rate = position_rate + rate_of_rotation * frame * _section_point
    return rate + rotor_speed * kin.rotor_axis().cross(location)


def moving_beam() -> beam_energies.Beam:
    """The station of (D1) as the declared energies take it: the statics' exact beam with its
    position from the rotor centre, section axes ``R Lambda0``, their rates and the mass."""
    rotation = statics.gibbs_rotation()
    rate_of_rotation = sum((rotation.diff(statics.gibbs[k]) * gibbs_rate[k] for k in range(3)),
                           sp.zeros(3, 3))
    return dataclasses.replace(statics.exact_beam(), velocity=position_rate,
                               axes_rate=rate_of_rotation * statics.reference_frame)


@lru_cache(maxsize=None)
def kinetic_energy_density() -> sp.Expr:
    """(D2): the declared kinetic energy (beam_energies (B2)) of ``moving_beam``."""
    return parameters.declared_as(beam_energies.kinetic_energy(moving_beam()))


@lru_cache(maxsize=None)
def inertia_densities():
    """(mass, gyroscopic): the 6x6 densities of (D3) and (D4) in (x, c), the gyroscopic one per
    unit rotor speed, as functions of the configuration (x, c) and the section constants."""
    return mass_and_gyroscopic(kinetic_energy_density())


def mass_and_gyroscopic(energy: sp.Expr):
    """(mass, gyroscopic) of a kinetic energy in the RATES of (x, c), per (D3) and (D4)."""
    at_rest = {r: 0 for r in RATES}
    mass = sp.hessian(energy, RATES).subs(rotor_speed, 0)
    linear = sp.Matrix([sp.diff(energy, r) for r in RATES]).subs(at_rest)
    per_speed = linear.diff(rotor_speed).subs(rotor_speed, 0)
    jacobian = per_speed.jacobian(CONFIGURATION)
    gyroscopic = jacobian - jacobian.T
    return mass, gyroscopic


def centrifugal_part() -> sp.Expr:
    """Omega^2 T_0: the kinetic energy density at rest in the rotating frame (rates zero)."""
    return kinetic_energy_density().subs({r: 0 for r in RATES})
