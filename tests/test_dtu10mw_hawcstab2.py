"""The curved DTU 10 MW blade (symblade.read_hawc2_htc) against HAWCStab2's standstill modes:
frequencies (reference_blade_frequencies.csv) and mode shapes (HAWCStab2_blade_standstill.amp)
by their MAC (symblade.analysis.compare); the MAC itself on shapes with known answers."""
import dataclasses

import numpy as np
import pytest

import symblade
from symblade.analysis.compare import compare_modes, mac_matrix
from symblade.reports.real_blades import reference_frequencies

HTC = symblade.data_path("DTU_10MW_RWT.htc")
AMP = symblade.data_path("HAWCStab2_blade_standstill.amp")


def test_the_mac_ignores_the_complex_factor_and_sees_orthogonality():
    x = np.linspace(0.0, 1.0, 11)
    a = np.vstack([x**2, np.sin(np.pi * x)])
    b = np.vstack([(2.0 - 3.0j) * x**2, np.cos(np.pi * x) * x**0])
    mac = mac_matrix(a, b)
    assert mac[0, 0] == pytest.approx(1.0, rel=1e-14)
    # sin and cos of pi x on 11 equally spaced points of [0, 1]: orthogonal
    assert mac[1, 1] == pytest.approx(0.0, abs=1e-14)
    expected = np.dot(x**2, np.cos(np.pi * x))**2 / (np.dot(x**2, x**2) * np.dot(np.cos(np.pi * x),
                                                                             np.cos(np.pi * x)))
    assert mac[0, 1] == pytest.approx(expected, rel=1e-12)


@pytest.fixture(scope="module")
def comparison():
    # the undamped structure (the htc's damping_posdef and HAWCStab2's damping ratios:
    # tests/test_damping.py)
    blade = dataclasses.replace(symblade.read_hawc2_htc(HTC).blade(), damping=None)
    result = symblade.solve(blade, 0.0, 64, 12)
    modes = symblade.read_hawc2_amp(AMP)
    return result, compare_modes(result, modes.radii, modes.shapes)


def test_every_mode_pairs_with_hawcstab2s_mode_of_the_same_index(comparison):
    result, compared = comparison
    assert list(compared.pairing) == list(range(10))
    # measured at 64 elements: with the twist (weighted by the radius of gyration) 0.983 (3rd
    # edge, 4th flap) to 1.000; displacements alone the same but the torsion mode's 0.909
    with_twist = compared.diagonal()
    displacements = compared.diagonal(with_twist=False)
    assert np.all(with_twist > 0.98)
    assert np.all(np.delete(displacements, 7) > 0.98) and displacements[7] > 0.90
    assert list(result.labels[:10]) == ["1. Flap", "1. Lag", "2. Flap", "2. Lag", "3. Flap",
                                        "3. Lag", "4. Flap", "1. Tors", "5. Flap", "4. Lag"]


def test_the_frequencies_lie_near_hawcstab2s(comparison):
    result, _ = comparison
    reference = reference_frequencies("dtu10mw")
    error = result.frequencies_hz[:10] / reference - 1
    # measured at 64 elements: +0.68, +0.61, +0.66, +0.69, +0.30, +0.08, -0.18, +0.07, -1.10,
    # -0.31 %; the 5th flap's -1.1 % is explained in docs/validation-blades.md
    assert np.all(np.abs(np.delete(error, 8)) < 0.0075)
    assert abs(error[8]) < 0.0115
