"""The reference state is an equilibrium: the first-order energy vanishes for every motion."""
import sympy as sp

from symblade.theory import classic, energies
from symblade.theory import interpolation as interp
from symblade.theory import kinematics as kin
from symblade.theory.element import element_cutting_forces, outboard_force, outboard_moment, radius_start

from exact_integral import polynomial_integral


# a general section (offsets, pitch, precone) with exact rational constants keeps the integral
# exact and fast; the motion stays symbolic
SECTION = {kin.mass_per_length: sp.Rational(28), classic.EA: sp.Rational(7, 10) * 10**9,
           classic.EI_flap: 10**5, classic.EI_lag: 3 * 10**6, classic.GJ: 2 * 10**5,
           kin.mass_inertia_flap: sp.Rational(1, 100), kin.mass_inertia_lag: sp.Rational(9, 100),
           kin.mass_product_of_inertia: sp.Rational(1, 200),
           **dict(zip(kin.center_of_gravity, (sp.Rational(1, 5), sp.Rational(1, 10)))),
           **dict(zip(kin.neutral_axis, (-sp.Rational(1, 5), -sp.Rational(1, 10)))),
           **dict(zip(kin.shear_center, (sp.Rational(1, 10), -sp.Rational(1, 5)))),
           kin.pitch: sp.Rational(1, 4), kin.precone: sp.Rational(1, 10)}


def test_first_order_energy_vanishes_with_the_derived_cutting_forces():
    # the whole blade as one element: x = xi L, clamped at the hub radius, free tip
    xi, length = interp.xi, interp.length
    cutting = element_cutting_forces().xreplace({s: 0 for s in (*outboard_force, *outboard_moment)})
    a = sp.symbols("a0:10")
    # admissible motions: vanish (with the section rotations) at the root; shear strains too
    u = a[0] * xi + a[1] * xi**2
    v = a[2] * xi**2 + a[3] * xi**3
    w = a[4] * xi**2 + a[5] * xi**3
    phi = a[6] * xi + a[7] * xi**3
    gamma_y, gamma_z = a[8] * xi, a[9] * xi**2
    d = lambda f: sp.diff(f, xi) / length
    lag, flap = d(v) - gamma_y, d(w) - gamma_z  # the section rotations
    fields = dict(zip(kin.FIELDS, (u, d(u), v, lag, d(lag), w, flap, d(flap), phi, d(phi),
                                   gamma_y, d(gamma_y), gamma_z, d(gamma_z))))
    station = {energies.radius: radius_start + xi * length}
    station.update(zip([*energies.cutting_force, *energies.cutting_moment], cutting))
    station = {k: v.xreplace(SECTION) if hasattr(v, "xreplace") else v for k, v in station.items()}
    density = energies.first_order_residual().xreplace(station).xreplace(fields).xreplace(SECTION)
    total = sp.expand(polynomial_integral(density * length, xi, 0, 1))  # a polynomial in xi
    at = {length: sp.Rational(8), radius_start: sp.Rational(13, 10)}
    for coefficient in (total.coeff(ai) for ai in a):  # each motion separately
        terms = sp.Add.make_args(sp.expand(coefficient.xreplace(at)))
        scale = sum(abs(t.evalf(40)) for t in terms)
        assert abs(sum(terms).evalf(40)) <= 1e-30 * max(scale, 1)


def test_cutting_forces_vanish_at_a_free_tip():
    free = {s: 0 for s in (*outboard_force, *outboard_moment)}
    at_tip = element_cutting_forces().xreplace(free).xreplace({interp.xi: 1})
    assert at_tip.applyfunc(sp.simplify) == sp.zeros(6, 1)
