"""The classic section's 6x6 stiffness (symblade.theory.classic) against the conventions'
entries, written out by hand."""
import sympy as sp

from symblade.theory import classic, parameters
from symblade.theory import kinematics as kin


def test_the_classic_section_stiffness_is_that_of_the_conventions():
    ea, ei_f, ei_l, gj = classic.EA, classic.EI_flap, classic.EI_lag, classic.GJ
    (eta_n, zeta_n), (eta_s, zeta_s) = kin.neutral_axis, kin.shear_center
    ga_l, ga_f = classic.GA_lag, classic.GA_flap
    expected = sp.zeros(6, 6)
    expected[0, 0] = ea
    expected[4, 4] = ei_f + ea * zeta_n**2
    expected[5, 5] = ei_l + ea * eta_n**2
    expected[0, 4] = expected[4, 0] = ea * zeta_n
    expected[0, 5] = expected[5, 0] = -ea * eta_n
    expected[4, 5] = expected[5, 4] = -ea * eta_n * zeta_n
    expected[1, 1], expected[2, 2] = ga_l, ga_f
    expected[1, 3] = expected[3, 1] = -ga_l * zeta_s
    expected[2, 3] = expected[3, 2] = ga_f * eta_s
    expected[3, 3] = gj + ga_l * zeta_s**2 + ga_f * eta_s**2
    mapping = classic.kernel_constants()
    entries = dict(zip(parameters.STIFFNESS_MATRIX_ENTRIES, parameters.symbol("stiffness_matrix")))
    stiffness = sp.Matrix(6, 6, lambda i, j: mapping[entries[f"C{min(i, j) + 1}{max(i, j) + 1}"]])
    assert (stiffness - expected).applyfunc(sp.expand) == sp.zeros(6, 6)
