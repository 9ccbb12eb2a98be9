"""The integrated-by-parts form of the centrifugal and pre-stress potential printed in
docs/theory.md (symblade.theory.document.integrated_potential) against the energies.

Two span densities have the same integral for every motion (up to boundary terms) exactly when
their difference is a null Lagrangian: its Euler-Lagrange expression in every field vanishes
identically.  The fields, the mass per length and the cutting forces are functions of the span
coordinate x; the cutting forces' derivatives are replaced by the equilibrium of the steady
rotating blade, F' = -f and M' = -e1 x F - m_S, with f and m_S the centrifugal load of
symblade.theory.energies.centrifugal_load.
"""
import pytest
import sympy as sp

from symblade.theory import document, energies
from symblade.theory import kinematics as kin

from exact_integral import polynomial_integral

x = sp.Symbol("x", real=True)
FIELDS = {name: sp.Function(name)(x) for name in ("u", "v", "w", "phi")}
MASS = sp.Function("m")(x)
CUTTING = dict(zip((*energies.cutting_force, *energies.cutting_moment),
                   (sp.Function(n)(x) for n in ("N", "Q_y", "Q_z", "M_x", "M_y", "M_z"))))


def _on_span(expr):
    """A density at a station as a function of x: Euler-Bernoulli (rotations = slopes, no shear
    strain), no precone, the offsets written in the section constants of kinematics."""
    u, v, w, phi = FIELDS.values()
    fields = {kin.u: u, kin.du: u.diff(x), kin.v: v, kin.dv: v.diff(x), kin.ddv: v.diff(x, 2),
              kin.w: w, kin.dw: w.diff(x), kin.ddw: w.diff(x, 2), kin.phi: phi,
              kin.dphi: phi.diff(x), kin.gamma_y: 0, kin.dgamma_y: 0, kin.gamma_z: 0,
              kin.dgamma_z: 0}
    expr = sp.sympify(expr).xreplace(document.pitched_rotary_inertias()).xreplace(document.DEFINITIONS)
    return sp.expand(expr.xreplace({**fields, **CUTTING, energies.radius: x,
                                    kin.mass_per_length: MASS, kin.precone: 0}))


def _loads():
    """(f, m_S): the centrifugal load per Omega^2 on the span."""
    force, moment = energies.centrifugal_load()
    return [_on_span(c) for c in force], [_on_span(c) for c in moment]


def _equilibrium():
    f, m_s = _loads()
    n, q_y, q_z, m_x, m_y, m_z = CUTTING.values()
    # F' + f = 0; M' + e1 x F + m_S = 0 with e1 x F = (0, -Q_z, Q_y)
    return {n: -f[0], q_y: -f[1], q_z: -f[2], m_x: -m_s[0], m_y: q_z - m_s[1], m_z: -q_y - m_s[2]}


def _with_equilibrium(expr, slopes):
    """Every span derivative of a cutting force replaced through the equilibrium."""
    while True:
        derivatives = [d for d in expr.atoms(sp.Derivative) if d.expr in slopes]
        if not derivatives:
            return sp.expand(expr)
        expr = expr.xreplace({d: sp.diff(slopes[d.expr], x, d.derivative_count - 1)
                              for d in derivatives})


def _euler_lagrange(density, field):
    """sum_k (-d/dx)^k d(density)/d(field^(k)), k up to 2 (the densities are second order)."""
    return sp.expand(sum((-1)**k * sp.diff(sp.diff(density, field.diff(x, k) if k else field), x, k)
                         for k in range(3)))


def _is_null_lagrangian(density, slopes) -> bool:
    return all(document.trig_zero(_with_equilibrium(_euler_lagrange(density, field), slopes))
               for field in FIELDS.values())


@pytest.fixture(scope="module")
def potential():
    """(U_prestress - T_centrifugal on the span, the equilibrium slopes)."""
    density = _on_span(document._energy("prestress") - document._energy("centrifugal"))
    return density, _equilibrium()


@pytest.fixture(scope="module")
def printed():
    return {name: _on_span(expr) for name, expr in document.integrated_potential()}


def test_the_printed_form_integrates_by_parts_into_the_energies(potential, printed):
    density, slopes = potential
    assert _is_null_lagrangian(density - sum(printed.values()), slopes)


def test_a_wrong_term_is_caught(potential, printed):
    """The check is not vacuous: the centre-of-gravity torque halved (T_cf's share alone), or
    the bending-moment terms left out, no longer match the energies."""
    density, slopes = potential
    total = sum(printed.values())
    torque = printed["torque of the centrifugal force on the offset centre of gravity"]
    moments = printed["the steady bending moments on the curvature, turned by the twist"]
    assert not _is_null_lagrangian(density - (total - torque / 2), slopes)
    assert not _is_null_lagrangian(density - (total - moments), slopes)


def test_the_split_between_centrifugal_and_prestress_terms(potential, printed):
    """T_cf carries half the classical torque m x (y_MS w' - z_MS v') phi and all of
    m z_MS v phi; U_pre's shear and moment terms integrate into the other half and
    phi (M_y v'' + M_z w'')."""
    _, slopes = potential
    y_MS, z_MS = (_on_span(s) for s in document.MS_PITCHED)
    _, v, w, phi = FIELDS.values()
    classical = MASS * phi * x * (y_MS * w.diff(x) - z_MS * v.diff(x))
    moments = printed["the steady bending moments on the curvature, turned by the twist"]

    def bending_torsion(expr):
        """The terms of a density linear in the twist (without precone each also holds a
        bending field)."""
        twist, rate = sp.symbols("twist rate")
        linear = sp.expand(expr.subs(phi.diff(x), twist * rate).subs(phi, twist)).coeff(twist, 1)
        return sp.expand(linear.coeff(rate, 1) * phi.diff(x) + linear.coeff(rate, 0) * phi)

    centrifugal = bending_torsion(-_on_span(document._energy("centrifugal")))
    # the trapeze terms (the strain energy's Hessian about the steady strains) are no part of
    # the cutting forces' work that the split is about
    prestress = bending_torsion(_on_span(document._energy("prestress"))
                                - printed[document.TRAPEZE_ROW])
    assert _is_null_lagrangian(centrifugal - (classical / 2 + MASS * z_MS * v * phi), slopes)
    assert _is_null_lagrangian(prestress - (classical / 2 + moments), slopes)


def test_the_document_prints_the_integrated_form():
    text = document._integrated_section()
    assert text.startswith("### The potential integrated by parts: the classical form")
    for name, _ in document.integrated_potential():
        assert f"- {name}: $" in text
    assert "mass_{product" not in text
    assert document._latex(kin.mass_product_of_inertia) == r"I_{m,\eta\zeta}"


def test_the_boundary_terms_vanish_on_a_clamped_uniform_blade(potential, printed):
    """The span integrals themselves agree for a uniform blade clamped at the hub radius,
    free at the tip, with the cutting forces integrated from the free tip and polynomial fields
    that satisfy the clamped root's conditions (exact rational section constants, a pitch with
    cos = 3/5, to keep the integration cheap; the polynomials integrated term by term, exactly)."""
    density, _ = potential
    R = sp.Rational
    hub, tip = R(1, 2), R(3)
    section = {kin.mass_per_length: 2, kin.mass_inertia_lag: R(3, 2), kin.mass_inertia_flap: R(1, 3),
               kin.mass_product_of_inertia: R(1, 10),
               **dict(zip((*kin.center_of_gravity, *kin.neutral_axis, *kin.shear_center),
                          (R(1, 7), R(-2, 9), R(3, 11), R(1, 13), R(-1, 5), R(2, 17))))}
    pitch = {sp.cos(kin.pitch): R(3, 5), sp.sin(kin.pitch): R(4, 5)}

    def numeric(expr):
        expr = sp.expand_trig(expr.xreplace({MASS: kin.mass_per_length}).xreplace(section))
        return expr.xreplace(pitch)

    a = sp.symbols("a0:8", real=True)
    root = x - hub
    u, v, w, phi = FIELDS.values()
    fields = {u: root * (a[0] + a[1] * x), v: root**2 * (a[2] + a[3] * x),
              w: root**2 * (a[4] + a[5] * x), phi: root * (a[6] + a[7] * x)}
    s = sp.Symbol("s", real=True)
    f, m_s = ([numeric(c) for c in load] for load in _loads())
    force = [polynomial_integral(c.subs(x, s), s, x, tip) for c in f]
    e1_cross_force = [0, -force[2], force[1]]
    moment = [polynomial_integral((e1_cross_force[i] + m_s[i]).subs(x, s), s, x, tip)
              for i in range(3)]
    cutting = dict(zip(CUTTING.values(), (*force, *moment)))

    def span_integral(expr):
        expr = numeric(expr).subs(cutting).subs(fields).doit()
        return polynomial_integral(expr, x, hub, tip)

    assert sp.expand(span_integral(density) - span_integral(sum(printed.values()))) == 0
    # and a boundary claim that could fail: without the clamped root's slope conditions the
    # integrals differ (the boundary terms no longer vanish)
    fields[v] = root * (a[2] + a[3] * x)
    assert sp.expand(span_integral(density) - span_integral(sum(printed.values()))) != 0
