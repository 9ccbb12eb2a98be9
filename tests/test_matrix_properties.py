"""Structure of the assembled matrices: symmetry, skewness, and which couplings each offset makes."""
import dataclasses

import numpy as np
import pytest

import symblade
from symblade.analysis.modal import system_matrices
from symblade.analysis.modes import COMPONENTS
from symblade.fem import kernels
from symblade.fem.assembly import assemble, element_parameter_table

CASES = ["I", "II", "III", "IV"]


def dense(matrix):
    return matrix.toarray()


@pytest.mark.parametrize("case", CASES)
@pytest.mark.parametrize("order", [1, 3])
def test_symmetry_and_skewness(case, order):
    # the generated element matrices in full (assembly keeps only their upper band)
    table = element_parameter_table(symblade.princeton_blade(case), 8)
    element = kernels.element_matrices(order, table)
    for k, name in enumerate(kernels.declarations().OUTPUTS):
        a = element[:, k]
        sign = -1 if name == "Dg" else 1
        assert np.abs(a - sign * a.transpose(0, 2, 1)).max() <= 1e-12 * np.abs(a).max(), name
    m = assemble(symblade.princeton_blade(case), 8, order)
    assert np.all(np.linalg.eigvalsh(dense(m.Ms)) > 0)
    assert np.all(np.linalg.eigvalsh(dense(m.Mr)) >= -1e-12 * np.abs(dense(m.Mr)).max())
    assert np.all(np.linalg.eigvalsh(dense(m.Ks)) > 0)


def test_rotation_terms_vanish_at_rest():
    m = assemble(symblade.princeton_blade("IV"), 8)
    M, G, K = system_matrices(m, 0.0)
    assert np.array_equal(M.upper, m.Ms.upper + m.Mr.upper)
    assert not np.any(G.upper)
    assert np.array_equal(K.upper, m.Ks.upper)


def _coupled(matrix, components, a, b):
    block = dense(matrix)[np.ix_(components == COMPONENTS.index(a), components == COMPONENTS.index(b))]
    return np.abs(block).max() > 1e-12 * np.abs(dense(matrix)).max()


def _blade(**points):
    base = symblade.princeton_blade("I")
    return dataclasses.replace(base, section=dataclasses.replace(base.section, **points))


PAIRS = [("flap", "lag"), ("flap", "torsion"), ("lag", "torsion"), ("flap", "elongation"),
         ("lag", "elongation"), ("torsion", "elongation")]


def coupling_pattern(blade, name):
    m = assemble(blade, 6)
    components = m.dof_components
    return {pair for pair in PAIRS if _coupled(getattr(m, name), components, *pair)}


def test_symmetric_blade_couples_only_through_rotation():
    blade = _blade()
    for name in ("Ks", "Ms", "Kf", "Kg"):
        assert coupling_pattern(blade, name) == set(), name
    # Coriolis: lag-elongation; flap-torsion through the rotary inertia of the section
    assert coupling_pattern(blade, "Dg") == {("lag", "elongation"), ("flap", "torsion")}


def test_each_offset_alone_makes_the_couplings_the_theory_predicts():
    # the centre of gravity off the pitch axis: the mass couples bending with torsion (via S) and
    # with elongation (via N); the stiffness stays uncoupled (N and S on the axis)
    gravity = _blade(center_of_gravity=(0.2, 0.1))
    assert coupling_pattern(gravity, "Ks") == set()
    assert {("flap", "torsion"), ("lag", "torsion"), ("flap", "elongation"),
            ("lag", "elongation")} <= coupling_pattern(gravity, "Ms")
    # the neutral axis alone: u sits at N, so the mass at M = B moves axially by
    # u + v' y_N + w' z_N: bending-elongation, and flap-lag through (v' y_N + w' z_N)^2
    neutral = _blade(neutral_axis=(-0.2, -0.1))
    assert coupling_pattern(neutral, "Ks") == set()
    assert coupling_pattern(neutral, "Ms") == {("flap", "elongation"), ("lag", "elongation"),
                                               ("flap", "lag")}
    assert coupling_pattern(_blade(neutral_axis=(-0.2, 0.0)), "Ms") == {("lag", "elongation")}
    # the shear centre alone: twist about S moves the mass at B, bending-torsion only
    shear = _blade(shear_center=(0.1, -0.2))
    assert coupling_pattern(shear, "Ks") == set()
    assert coupling_pattern(shear, "Ms") == {("flap", "torsion"), ("lag", "torsion")}
    # pitch alone couples flap and lag in the stiffness (product term EI_yz), nothing else
    assert coupling_pattern(_blade(pitch_deg=15.0), "Ks") == {("flap", "lag")}


def test_zero_offsets_give_the_symmetric_matrices_exactly():
    """Blade IV with its offsets zeroed is blade II: with them its rectangle has no stiffness
    moments (Section.rectangle: N and S apart), zeroed it is the homogeneous rectangle again and
    takes II's (they carry the trapeze term of Kg)."""
    symmetric_blade = symblade.princeton_blade("II")
    symmetric = assemble(symmetric_blade, 8)
    zeroed = assemble(dataclasses.replace(symblade.princeton_blade("IV"), section=dataclasses.replace(
        symblade.princeton_blade("IV").section, center_of_gravity=(0, 0), neutral_axis=(0, 0),
        shear_center=(0, 0),
        stiffness_fourth_moments=symmetric_blade.section.stiffness_fourth_moments)), 8)
    for name in ("Ks", "Kf", "Kg", "Dg", "Ms"):
        assert np.array_equal(getattr(symmetric, name).upper, getattr(zeroed, name).upper), name


@pytest.mark.parametrize("uniform", [True, False])
def test_element_matrices_in_chunks_are_the_full_layouts_leading_blocks(uniform):
    """The rigid-in-shear element matrices, computed kernels.ELEMENT_CHUNK elements at a time
    (a mesh of several chunks, the last one partial), are the leading blocks of the full
    layout computed at once, bit for bit."""
    from symblade.fem import assembly, quadrature, sections

    n_elements = 2 * kernels.ELEMENT_CHUNK + 37
    blade = symblade.princeton_blade("IV")
    size = len(assembly.element_dof_names(3, False))
    if uniform:
        table = element_parameter_table(blade, n_elements)
        whole, chunked = (kernels.element_matrices(3, table, s) for s in (None, size))
    else:
        tip = dataclasses.replace(blade.section, EI_flap=0.5 * blade.section.EI_flap,
                                  mass_per_length=0.7 * blade.section.mass_per_length)
        table = symblade.SectionTable((0.0, blade.length), (blade.section, tip))
        stations, values = sections.table_values(table)
        whole, chunked = (quadrature.element_matrices(stations, values, 0.0, blade.length,
                                                      n_elements, 3, size=s)
                          for s in (None, size))
    assert whole.shape[-1] > size and chunked.shape[-1] == size
    assert np.array_equal(chunked, whole[..., :size, :size])


def test_assembled_matrices_hold_no_view_of_the_element_matrices():
    """The stiffness parts the matrices keep are arrays of their own: a view would keep the
    whole mesh's element matrices alive as long as the matrices."""
    m = assemble(symblade.princeton_blade("IV"), 16)
    for parts in (m.deformation_stiffness, m.nodal_stiffness):
        for value in parts.values():
            assert value.base is None
