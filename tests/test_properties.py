"""Property-based checks of the element kernels over random sections (hypothesis)."""
import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from symblade.fem import assembly, kernels, sections

offset = st.floats(-0.3, 0.3)
positive = lambda lo, hi: st.floats(lo, hi)


@settings(max_examples=40, deadline=None)
@given(length=positive(0.01, 2.0), radius=positive(0.0, 20.0), mass=positive(1.0, 200.0),
       stiffness=st.lists(positive(1e3, 1e9), min_size=4, max_size=4),
       inertia=st.lists(positive(1e-4, 1.0), min_size=2, max_size=2),
       points=st.lists(offset, min_size=6, max_size=6), pitch=st.floats(-1.6, 1.6),
       precone=st.floats(-0.3, 0.3),
       outboard=st.lists(st.floats(-1e5, 1e5), min_size=6, max_size=6),
       order=st.sampled_from([1, 2, 3]))
def test_element_matrices_are_symmetric_skew_and_definite(length, radius, mass, stiffness, inertia,
                                                          points, pitch, precone, outboard, order):
    names = ("mass_per_length", "EA", "EI_flap", "EI_lag", "GJ", "mass_inertia_flap",
             "mass_inertia_lag", "eta_M", "zeta_M", "eta_N", "zeta_N", "eta_S", "zeta_S", "pitch")
    classic = dict(zip(names, [mass, *stiffness, *inertia, *points, pitch]))
    classic.update({name: 0.0 for name in kernels.declarations().SECTION_PARAMETERS
                    if name not in classic})  # third and fourth moments
    classic.update(GA_flap=0.4 * stiffness[0], GA_lag=0.3 * stiffness[0])  # flexible in shear
    values = dict(sections.kernel_values_of_classic(classic), length=length, radius_start=radius,
                  precone=precone, **dict(zip(("outboard_N_x", "outboard_Q_y", "outboard_Q_z",
                                               "outboard_M_x", "outboard_M_y", "outboard_M_z"),
                                              outboard)))
    values.update({name: 0.0 for name in assembly.steady_strain_columns()})
    table = kernels.table(kernels.declarations().ELEMENT_PARAMETERS, values, 1)
    assembly.fill_steady_strains(table, values)
    outputs = kernels.element_matrices(order, table)[0]
    ks, kf, kg, dg, ms, mr = (outputs[kernels.declarations().OUTPUTS.index(n)]
                              for n in ("Ks", "Kf", "Kg", "Dg", "Ms", "Mr"))
    ms = ms + mr
    for a in (ks, kf, kg, ms):
        assert np.allclose(a, a.T, rtol=0, atol=1e-11 * np.abs(a).max())
    assert np.allclose(dg, -dg.T, rtol=0, atol=1e-11 * np.abs(dg).max())
    # the mass matrix of a free element is positive definite; Ks is positive semi-definite and
    # strains nothing in the six rigid motions (u, v, w, phi constant; v and w lines turned)
    assert np.linalg.eigvalsh(ms).min() > 0
    assert np.linalg.eigvalsh(ks).min() > -1e-10 * np.abs(ks).max()
    names = kernels.element_module(order).DOF_NAMES
    rigid = []
    for name in ("u", "v", "w", "phi"):
        rigid.append([1.0 if n in (f"{name}_a", f"{name}_b") else 0.0 for n in names])
    for name in ("v", "w"):
        rigid.append([{f"d{name}_a": 1.0, f"d{name}_b": 1.0, f"{name}_b": length}.get(n, 0.0)
                      for n in names])
    for motion in np.array(rigid):
        assert np.abs(ks @ motion).max() <= 1e-9 * np.abs(ks).max() * np.abs(motion).max()
