"""The blade's matrices kept by value across solves (symblade.analysis.guards.ASSEMBLED): an
equal blade built anew reuses them, a changed one does not, and solves from kept matrices equal
solves from a fresh assembly."""
import dataclasses

import numpy as np

import symblade
from symblade.analysis import guards, modal
from symblade.fem import assembly


def test_an_equal_blade_reuses_the_matrices_and_a_changed_one_does_not():
    kept = guards.checked_assemble(symblade.princeton_blade("IV"), 6, 3)
    assert guards.checked_assemble(symblade.princeton_blade("IV"), 6, 3) is kept
    assert guards.checked_assemble(symblade.princeton_blade("IV"), 7, 3) is not kept
    blade = symblade.princeton_blade("IV")
    heavier = dataclasses.replace(blade, section=dataclasses.replace(
        blade.section, mass_per_length=2.0 * blade.section.mass_per_length))
    other = guards.checked_assemble(heavier, 6, 3)
    assert other is not kept and not np.allclose(other.mass().upper, kept.mass().upper)
    np.testing.assert_array_equal(other.mass().upper, assembly.assemble(heavier, 6, 3).mass().upper)


def test_solves_from_kept_matrices_equal_solves_from_a_fresh_assembly():
    """Two speeds from the kept matrices (the second reusing the first's), against each speed
    solved from matrices assembled for it alone: the same frequencies and labels."""
    blade = symblade.princeton_blade("III")
    for speed in (3.0, 6.0):
        kept = symblade.solve(blade, speed, 8, 6)
        fresh = modal.solve_matrices(assembly.assemble(blade, 8, 3), blade, speed, 6)
        np.testing.assert_allclose(kept.frequencies_hz, fresh.frequencies_hz, rtol=1e-12)
        assert kept.labels == fresh.labels
