"""The strains of the rigid section against their closed forms."""
import sympy as sp

from symblade.theory import kinematics as kin


def test_second_order_strains_match_the_closed_forms():
    gamma1, gamma2, kappa1, kappa2 = kin.beam_strains()
    th = kin.rotation_vector()
    dth = kin.rotation_vector_derivative()
    du = kin.shear_center_displacement_derivative()
    expected_gamma2 = th.cross(th.cross(kin.e1)) / 2 - th.cross(du)
    expected_kappa2 = -th.cross(dth) / 2
    assert (gamma2 - expected_gamma2).applyfunc(sp.expand) == sp.zeros(3, 1)
    assert (kappa2 - expected_kappa2).applyfunc(sp.expand) == sp.zeros(3, 1)
    # the transverse shear strains at S are the shear fields (zero where rigid in shear)
    assert gamma1[1] == kin.gamma_y and gamma1[2] == kin.gamma_z
    assert kappa1 == dth


def test_axial_strain_at_the_neutral_axis_is_u_prime():
    gamma1, _, kappa1, _ = kin.beam_strains()
    neutral = kin.in_blade_frame(kin.neutral_axis)
    strain = gamma1[0] + kappa1.cross(neutral - kin.shear_center_position())[0]
    assert sp.simplify(strain - kin.du) == 0


def test_section_integral_uses_the_moments_about_the_origin_point():
    point = kin.MASS_POINT.position
    first_moment = kin.section_integral(point[1], kin.MASS_MOMENTS)
    expected = kin.mass_per_length * kin.in_blade_frame(kin.center_of_gravity)[1]
    assert sp.simplify(first_moment - expected) == 0
    polar = kin.section_integral((point[1] - kin.in_blade_frame(kin.center_of_gravity)[1]) ** 2
                                 + (point[2] - kin.in_blade_frame(kin.center_of_gravity)[2]) ** 2,
                                 kin.MASS_MOMENTS)
    assert sp.simplify(polar - kin.mass_inertia_flap - kin.mass_inertia_lag) == 0
