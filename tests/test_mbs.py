"""The multibody chain: hand-derived oracles, a SymPy two-body chain, SIMPACK's Tables 1-6."""
import dataclasses
import math
import warnings

import numpy as np
import pytest
import scipy.linalg
import sympy as sp

import jet_oracle
import symblade
from symblade import mbs

import mbs_loop_oracle


def column(rows, table, name):
    return np.array([r[name] for r in rows if r["table"] == table])


def test_single_body_against_hand_derived_matrices():
    """One joint at L/2 carrying the half-length tip body: lag-elongation pendulum with springs."""
    blade = symblade.princeton_blade("I")
    s, L = blade.section, blade.length
    omega = 2 * math.pi * 6.0
    chain = mbs.build_chain(blade, 1)
    lin = mbs.linearise(chain, np.zeros(4), omega)
    m, e, d, l_body = s.mass_per_length * L / 2, L / 2, L / 4, L / 2
    j_zz = s.mass_inertia_lag * l_body + m * l_body**2 / 12
    j_yy = s.mass_inertia_flap * l_body + m * l_body**2 / 12
    j_xx = (s.mass_inertia_lag + s.mass_inertia_flap) * l_body
    s_, x_, y_, z_ = (mbs.SEQUENCE.index(c) for c in "sxyz")
    # elongation s and lag rotation z: T0 = 1/2 W^2 m ((e + s + d cos z)^2 + (d sin z)^2)
    assert np.isclose(lin.M[s_, s_], m) and np.isclose(lin.M[z_, z_], m * d * d + j_zz)
    assert np.isclose(lin.K[s_, s_], s.EA / L - m * omega**2)
    assert np.isclose(lin.K[z_, z_], s.EI_lag / L + omega**2 * m * e * d)
    assert np.isclose(lin.G[z_, s_], 2 * m * omega * d) and np.isclose(lin.G[s_, z_], -2 * m * omega * d)
    # flap rotation y: T0 = 1/2 W^2 (m (e + d cos y)^2 + J_zz cos^2 y + J_xx sin^2 y)
    assert np.isclose(lin.M[y_, y_], m * d * d + j_yy)
    assert np.isclose(lin.K[y_, y_], s.EI_flap / L + omega**2 * (m * d * (e + d) + j_zz - j_xx))
    # torsion x: T0 = 1/2 W^2 (J_zz cos^2 x + J_yy sin^2 x) (the propeller moment)
    assert np.isclose(lin.M[x_, x_], j_xx)
    assert np.isclose(lin.K[x_, x_], s.GJ / L + omega**2 * (j_zz - j_yy))


def _symbolic_chain_matrices(blade, n_bodies, omega, q_value):
    """M, G, K of the chain from a Lagrangian written out in SymPy (independent of symblade.mbs),
    its second derivatives at the point taken by jets (tests/jet_oracle.py)."""
    chain = mbs.build_chain(blade, n_bodies)
    n = 4 * n_bodies
    q = sp.symbols(f"q0:{n}")
    qd = sp.symbols(f"qd0:{n}")
    rot = {"x": sp.rot_axis1, "y": sp.rot_axis2, "z": sp.rot_axis3}
    e1 = sp.Matrix([1, 0, 0])
    N, S, C = (sp.Matrix(v) for v in (chain.neutral_axis, chain.shear_center, chain.center_of_gravity))
    R, origin, previous = sp.eye(3), sp.Matrix([blade.hub_radius, 0, 0]), 0.0
    T, V = 0, 0
    for k in range(n_bodies):
        origin = origin + R * ((chain.joint_stations[k] - previous) * e1)
        for j, letter in enumerate(chain.sequence):
            value = q[4 * k + j]
            if letter == "s":
                origin = origin + R * e1 * value
                continue
            marker = S if letter == "x" else N
            point = origin + R * marker
            R = R * rot[letter](-value)  # sympy's rot_axis is the transposed (passive) rotation
            origin = point - R * marker
        c = origin + R * (0.5 * chain.body_lengths[k] * e1 + C)
        c_dot = c.jacobian(q) * sp.Matrix(qd)
        R_dot = sum((sp.diff(R, qi) * qdi for qi, qdi in zip(q, qd)), sp.zeros(3, 3))
        w_skew = R_dot * R.T
        w = sp.Matrix([w_skew[2, 1], w_skew[0, 2], w_skew[1, 0]]) + sp.Matrix([0, 0, omega])
        I = R * sp.Matrix(chain.body_inertias[k]) * R.T
        v = c_dot + sp.Matrix([0, 0, omega]).cross(c)
        T += chain.body_masses[k] * v.dot(v) / 2 + (w.T * I * w)[0] / 2
        previous = chain.joint_stations[k]
    V = (sp.Matrix(q).T * sp.Matrix(chain.springs) * sp.Matrix(q))[0] / 2
    # the Hessian of L = T - V in (q, qd) at (q_value, 0), by second-order jets: M = T_qd,qd,
    # J = T_qd,q (the gyroscopic matrix its skew part), K = V_qq - T_qq (T_qq at qd = 0 is that
    # of T at rest)
    lagrangian = sp.lambdify((*q, *qd), T - V, jet_oracle.MODULES)
    hessian = jet_oracle.derivatives(lagrangian, [*q_value, *np.zeros(n)]).hessian
    M, J, K = hessian[n:, n:], hessian[n:, :n], -hessian[:n, :n]
    return M, J - J.T, K


def test_two_body_chain_against_a_sympy_lagrangian():
    blade = symblade.princeton_blade("IV")  # offsets and pitch: every coupling
    omega = 2 * math.pi * 5.0
    q_value = np.random.default_rng(1).normal(size=8) * 0.03
    M, G, K = _symbolic_chain_matrices(blade, 2, omega, q_value)
    lin = mbs.linearise(mbs.build_chain(blade, 2), q_value, omega)
    for ours, oracle in ((lin.M, M), (lin.G, G), (lin.K, K)):
        assert np.allclose(ours, oracle, rtol=1e-9, atol=1e-9 * np.abs(oracle).max())


@pytest.mark.parametrize("reference", mbs.REFERENCES)
@pytest.mark.parametrize("case", ["II", "IV"])
def test_equilibrium_residual_and_matrix_symmetry(case, reference):
    chain = mbs.build_chain(symblade.princeton_blade(case), 16)
    omega = 2 * math.pi * 6.0
    state = mbs.equilibrium(chain, omega, reference=reference)
    assert state.residual < 1e-12
    lin = mbs.linearise(chain, state.q, omega)
    assert np.allclose(lin.gradient + state.nominal_forces, 0.0, atol=1e-9 * np.abs(state.nominal_forces).max() + 1e-9)
    for a in (lin.M, lin.K):
        assert np.allclose(a, a.T, rtol=0, atol=1e-10 * np.abs(a).max())
    assert np.allclose(lin.G, -lin.G.T, rtol=0, atol=1e-12 * np.abs(lin.G).max())
    assert np.all(np.linalg.eigvalsh(lin.M) > 0)


@pytest.mark.parametrize("case", ["I", "IV"])
def test_stacked_assembly_equals_the_body_by_body_sum(case):
    """linearise's matrix products against the bodies' terms added one at a time
    (tests/mbs_loop_oracle.py), away from the reference state, with a hub: the same sums, so
    equal to rounding."""
    chain = mbs.build_chain(symblade.princeton_blade(case), 12)
    q = np.random.default_rng(3).normal(size=48) * 0.02
    lin = mbs.linearise(chain, q, 2 * math.pi * 6.0, hub_radius=0.4)
    for ours, oracle in zip((lin.M, lin.G, lin.K, lin.gradient),
                            mbs_loop_oracle.linearise(chain, q, 2 * math.pi * 6.0, 0.4)):
        assert np.allclose(ours, oracle, rtol=0, atol=1e-13 * np.abs(oracle).max())


def _inverse_hermitian_frequencies(M, G, K, n_modes):
    """The lowest frequencies [rad/s] of M q'' + G q' + K q = 0 from the Hermitian form of the
    inverse problem: with x = (q, lambda q), ``lambda A x = B x``, A = diag(K, M) = L L^T
    (L = diag(Lk, Lm)), B = [[0, K], [-K, -G]], the matrix ``H = i L^-1 B L^-T`` has the
    eigenvalues -omega and omega; its inverse ``-i L^T B^-1 L`` with ``B^-1 = [[-K^-1 G K^-1,
    -K^-1], [K^-1, 0]]`` is ``-i [[-Lk^-1 G Lk^-T, -Lk^-1 Lm], [Lm^T Lk^-T, 0]]``, whose
    eigenvalues -1/omega the lowest modes dominate, so that its rounding (eps times its norm,
    1/omega_1) leaves them correct to a few eps relative: the dense reduction of H itself
    carries eps times the chain's highest frequency, up to 1e-10 of the lowest."""
    scale = 1.0 / np.sqrt(np.diag(K))
    Ms, Gs, Ks = (scale[:, None] * a * scale[None, :] for a in (M, G, K))
    lk, lm = np.linalg.cholesky(Ks), np.linalg.cholesky(Ms)
    coupling = scipy.linalg.solve_triangular(lk, lm, lower=True)  # Lk^-1 Lm
    gyro = scipy.linalg.solve_triangular(lk, scipy.linalg.solve_triangular(lk, Gs, lower=True).T,
                                         lower=True).T  # Lk^-1 G Lk^-T
    inverse = np.block([[-gyro, -coupling], [coupling.T, np.zeros_like(coupling)]])
    values = scipy.linalg.eigvalsh(-1j * inverse)
    return np.sort(-1.0 / values[values < 0.0])[:n_modes]


@pytest.mark.parametrize("case,speed", [("III", 0.0), ("IV", 6.0)])
def test_chain_modes_against_the_inverse_hermitian_problem(case, speed):
    """The chain's frequencies (on 32 bodies the shift-invert Lanczos path) to 1e-12 of the
    inverted Hermitian problem above (tighter than the dense reduction of the problem itself,
    whose rounding grows with the chain's highest frequency)."""
    blade = symblade.princeton_blade(case)
    result = mbs.solve(blade, speed, 32, 18)
    lin = mbs.linearise(mbs.build_chain(blade, 32), np.zeros(128), 2 * math.pi * speed)
    oracle = _inverse_hermitian_frequencies(lin.M, lin.G, lin.K, 18) / (2 * math.pi)
    assert np.abs(result.frequencies_hz / oracle - 1).max() < 1e-12


def test_extrapolate_reproduces_the_papers_column(paper_rows):
    checked = 0
    for row in paper_rows:
        if row["simpack_extrap"] is None:
            continue
        f = symblade.extrapolate(row["simpack_32"], row["simpack_64"], row["simpack_128"])
        d1, d2 = row["simpack_64"] - row["simpack_32"], row["simpack_128"] - row["simpack_64"]
        # well posed: monotone convergence with a ratio well away from 1 (2 printed digits)
        if d1 * d2 > 0 and abs(d2) < 0.8 * abs(d1) and abs(d2) > 2e-4:
            assert abs(f - row["simpack_extrap"]) <= 1.5e-4 + 2e-4 * abs(d2 / (d2 - d1)) * 4, row
            checked += 1
    assert checked > 40


def test_extrapolate_flags_the_ill_posed_case():
    assert math.isnan(symblade.extrapolate(1.0, 2.0, 3.0))
    assert symblade.extrapolate(1.0, 1.5, 1.75) == pytest.approx(2.0)


@pytest.fixture(scope="module")
def mbs_results():
    cache = {}

    def get(case, speed, n_bodies):
        key = case, speed, n_bodies
        if key not in cache:
            blade = symblade.princeton_blade(case)
            # the trapeze term's warning: test_the_chain_says_it_lacks_the_trapeze_term_...
            with warnings.catch_warnings():
                warnings.filterwarnings("ignore", "symblade.mbs.solve does not carry the "
                                        "helical fibres", symblade.SymbladeWarning)
                cache[key] = mbs.solve(blade, speed, n_bodies, 18)
        return cache[key]

    return get


def test_the_chain_says_it_lacks_the_trapeze_term_under_rotation():
    """Only where the term acts: a section with stiffness moments (blade I), rotating."""
    with pytest.warns(symblade.SymbladeWarning, match="trapeze term"):
        mbs.solve(symblade.princeton_blade("I"), 6.0, 8, 4)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        mbs.solve(symblade.princeton_blade("I"), 0.0, 8, 4)
        mbs.solve(symblade.princeton_blade("III"), 6.0, 8, 4)


@pytest.fixture(scope="module")
def mbs_frequencies(mbs_results):
    return lambda case, speed, n_bodies: mbs_results(case, speed, n_bodies).frequencies_hz


MBS_TABLES = {1: ("I", 0.0), 2: ("I", 6.0), 3: ("II", 6.0), 4: ("III", 0.0), 5: ("III", 6.0),
              6: ("IV", 6.0)}


@pytest.mark.parametrize("table", [1, 2, 3, 4])
@pytest.mark.parametrize("n_bodies", [32, 64, 128])
def test_simpack_tables(table, n_bodies, paper_rows, mbs_frequencies):
    ours = mbs_frequencies(*MBS_TABLES[table], n_bodies)
    difference = np.abs(ours / column(paper_rows, table, f"simpack_{n_bodies}") - 1)
    tolerance = 1e-3 if (n_bodies == 32 or table == 4) else 5e-4
    assert difference.max() < tolerance


@pytest.mark.parametrize("table", [5, 6])
def test_rotating_offset_tables_reproduce_simpacks_first_lag_convergence(table, paper_rows, mbs_frequencies):
    for n_bodies in (32, 64, 128):
        ours = mbs_frequencies(*MBS_TABLES[table], n_bodies)
        difference = np.abs(ours / column(paper_rows, table, f"simpack_{n_bodies}") - 1)
        assert difference.max() < 1e-3, (n_bodies, np.round(100 * difference, 3))


@pytest.mark.parametrize("case,speed", [("I", 0.0), ("I", 6.0), ("II", 6.0)])
def test_mbs_and_fem_converge_to_the_same_limit(case, speed, mbs_results):
    """The chain carries no trapeze term (the tension's work on the helical fibres, like
    SIMPACK; it warns under rotation): the FEM without the sections' stiffness moments."""
    from symblade.reports.paper import same_mode

    blade = symblade.princeton_blade(case)
    blade = dataclasses.replace(blade, section=dataclasses.replace(
        blade.section, stiffness_third_moments=(0.0,) * 4, stiffness_fourth_moments=(0.0,) * 5))
    fem = symblade.solve(blade, speed, 256, 18)
    chains = [mbs_results(case, speed, n) for n in (32, 64, 128)]
    for index, label in enumerate(chains[-1].labels):
        limit = symblade.extrapolate(*same_mode(chains, index))
        reference = fem.frequencies_hz[fem.labels.index(label)]
        assert abs(limit / reference - 1) < 1e-3, (label, limit, reference)


def test_a_section_constant_a_path_does_not_carry_is_refused_by_name():
    """The chain's list of carried constants holds every declared one (a constant declared
    later for an energy of its own is refused unless at its default: tests/test_theory_changes.py
    runs that with a foundation); the refusal names the constant, its value and the path."""
    from symblade.fem import kernels
    from symblade.fem.sections import uncarried_constants
    from symblade.mbs import chain

    names = {c["name"] for c in kernels.declarations().SECTION_CONSTANTS}
    assert names <= set(chain.CARRIED_CONSTANTS)
    section = symblade.Section(mass_per_length=1.0, EA=1e6, EI_flap=1.0, EI_lag=2.0, GJ=1.0,
                               mass_inertia_flap=0.0, mass_inertia_lag=0.0)
    uncarried_constants(section, names - {"pitch_deg"}, "a path")  # at its default: no obstacle
    with pytest.raises(symblade.InputError, match=r"a path does not carry .*pitch_deg=15\.0"):
        uncarried_constants(dataclasses.replace(section, pitch_deg=15.0), names - {"pitch_deg"},
                            "a path")
