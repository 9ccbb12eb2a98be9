"""The energy shares about the undeformed blade split the strain energy by the section's own
strains (symblade.fem.kind_stiffness), as the modes about the deformed state do: pitched and
twisted sections give both paths the same shares, where the blade frame's diagonal blocks of K
counted a pitched section's bending in both bending blocks."""
import dataclasses

import numpy as np
import pytest

import symblade
from symblade.analysis import guards, modal, modes
from symblade.fem.blade import with_pitch
from symblade.fem.kind_stiffness import kind_stiffness_matrices


def _twisted(case: str, root_deg: float, tip_deg: float):
    """The paper's blade with its pitch linear from ``root_deg`` to ``tip_deg``."""
    blade = symblade.princeton_blade(case)
    stations = np.linspace(0.0, blade.length, 5)
    return dataclasses.replace(blade, section=symblade.SectionTable(
        tuple(stations), tuple(with_pitch(blade.section, p)
                               for p in np.linspace(root_deg, tip_deg, stations.size))))


def test_the_kinds_sum_to_the_strain_energy():
    """sum_k K_k = Ks without the helical fibres' moments (blade IV: offsets, 15 deg pitch)."""
    blade = symblade.princeton_blade("IV")
    matrices = guards.checked_assemble(blade, 16, modal.DEFAULT_ORDER)
    kinds = kind_stiffness_matrices(matrices)
    total = sum(part.upper for part in kinds)
    np.testing.assert_allclose(total, matrices.Ks.upper, rtol=0.0,
                               atol=1e-12 * np.abs(matrices.Ks.upper).max())
    for part in kinds:  # each a symmetric positive semi-definite strain energy
        assert np.linalg.eigvalsh(part.toarray()).min() > -1e-9 * np.abs(part.upper).max()


@pytest.mark.parametrize("blade, speed, atol", [
    (symblade.princeton_blade("II"), 0.0, 1e-6),   # 15 deg, no offsets (measured 5.3e-7)
    (symblade.princeton_blade("II"), 6.0, 2e-3),   # the rest split alike (measured 1.6e-3)
    (_twisted("II", 15.0, 0.0), 0.0, 1e-6),        # twisted (measured 5.1e-7)
    (symblade.princeton_blade("IV"), 0.0, 1e-5),   # offsets and pitch (measured 2.9e-6)
    (symblade.read_bmodes(symblade.data_path("Test01_nonunif_blade.bmi")).blade, 0.0, 3e-3),
])
def test_the_shares_about_the_undeformed_blade_are_those_about_the_deformed_state(blade, speed,
                                                                                     atol):
    """The two elements (the straight cubic one, the geometrically exact quadratic one) differ
    by their discretisation: Test01 (twisted 11 to 0 deg, offsets) within 1.9e-3 (measured);
    at 6 Hz blade II's steady state deflects, which the undeformed linearisation leaves out."""
    straight = symblade.solve(blade, speed, 32, 4)
    deformed = symblade.solve(blade, speed, 32, 4, equilibrium="deformed")
    assert straight.labels == deformed.labels
    np.testing.assert_allclose(straight.participation, deformed.participation, atol=atol)


def test_a_pitched_sections_pure_flap_mode_is_all_flap():
    """Blade II at rest: bending about the section's flapwise axis only, 1.0 flap (the blade
    frame's blocks of K: 0.65 flap, 0.35 lag)."""
    result = symblade.solve(symblade.princeton_blade("II"), 0.0, 32, 2)
    assert result.labels == ("1. Flap", "1. Lag")
    np.testing.assert_allclose(result.participation, [[1, 0, 0, 0], [0, 1, 0, 0]], atol=1e-9)
    matrices = guards.checked_assemble(symblade.princeton_blade("II"), 32, modal.DEFAULT_ORDER)
    blocks = modes.participation(result.vectors, matrices.stiffness(0.0), matrices.dof_components)
    assert blocks[0, 0] == pytest.approx(0.65, abs=0.01)
