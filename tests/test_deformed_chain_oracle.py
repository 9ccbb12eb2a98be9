"""The modes about the deformed steady state of the paper's offset blade III at 6 Hz (a 1.9 m lag
deflection of the 8 m blade) against an independent geometrically exact model: the chain of
rigid bodies of tests/deformed_chain_oracle.py (exact rotations, the centrifugal field and the
inertia evaluated at the deformed configuration, every derivative numerical).

The oracle is the paper's multibody discretisation, so it equals symblade.mbs's chain (whose
Jacobians and Hessians are hand-derived screw calculus) body for body; the long chains that
converge to the beam are solved with symblade.mbs, and their extrapolation is compared with
the geometrically exact finite elements (symblade.solve(..., equilibrium="deformed")).  The
elements' mass and gyroscopic matrices at the deformed state are checked against the kinetic
energy of the section written out in the oracle (same interpolation and three-point rule).
"""
import math

import numpy as np
import pytest

import symblade
from symblade.analysis import deformed_modes
from symblade.mbs import chain as mbs_chain

from deformed_chain_oracle import OffsetChain, beam_kinetic_energies, gyroscopic_frequencies_hz

ROTOR_SPEED_HZ = 6.0
OMEGA = 2 * math.pi * ROTOR_SPEED_HZ
N_MODES = 10


def case_iii_section() -> dict:
    """The paper's 0.2 m x 0.05 m aluminium rectangle (chord along eta) with case III's offsets,
    from its dimensions (not from symblade.Section)."""
    chord, thickness, young, shear, density, prandtl = 0.2, 0.05, 71.73e9, 26.9e9, 2796.0, 0.843
    return dict(mass_per_length=density * chord * thickness, EA=young * chord * thickness,
                EI_flap=young * chord * thickness**3 / 12, EI_lag=young * thickness * chord**3 / 12,
                GJ=shear * prandtl * chord * thickness**3 / 3,
                j_lag=density * thickness * chord**3 / 12,
                j_flap=density * chord * thickness**3 / 12,
                r_M=(0.2, 0.1), r_N=(-0.2, -0.1), r_S=(0.1, -0.2))


@pytest.fixture(scope="module")
def blade():
    return symblade.princeton_blade("III")


@pytest.fixture(scope="module")
def finite_elements(blade):
    return symblade.solve(blade, ROTOR_SPEED_HZ, 16, N_MODES, equilibrium="deformed")


@pytest.fixture(scope="module")
def long_chains(blade):
    """symblade.mbs's chain of 32 and 64 bodies about its deformed equilibrium: (frequencies,
    tip of the pitch axis) per body count."""
    out = {}
    for n_bodies in (32, 64):
        chain = mbs_chain.build_chain(blade, n_bodies)
        state = mbs_chain.equilibrium(chain, OMEGA, reference="deformed")
        linear = mbs_chain.linearise(chain, state.q, OMEGA)
        oracle = OffsetChain(case_iii_section(), blade.length, n_bodies)
        tip = oracle.kinematics(state.q[None])[2][0]
        out[n_bodies] = (gyroscopic_frequencies_hz(linear.M, linear.G, linear.K, N_MODES),
                         tip - [blade.length, 0.0, 0.0])
    return out


def test_oracle_chain_is_the_multibody_chain(blade):
    """Two independent codings of the same chain: the oracle's energies with numerical
    derivatives and symblade.mbs's screw calculus agree to round-off (8 bodies)."""
    oracle = OffsetChain(case_iii_section(), blade.length, 8)
    q = oracle.equilibrium(OMEGA)
    chain = mbs_chain.build_chain(blade, 8)
    state = mbs_chain.equilibrium(chain, OMEGA, reference="deformed")
    assert np.abs(q - state.q).max() < 1e-9
    ours = oracle.frequencies_hz(q, OMEGA, N_MODES)
    theirs = symblade.mbs.solve(blade, ROTOR_SPEED_HZ, 8, N_MODES, reference="deformed")
    assert np.abs(ours / theirs.frequencies_hz - 1).max() < 1e-7


def test_deformed_steady_state_against_the_chain(finite_elements, long_chains):
    """The tip of the pitch axis: the chain's 32/64 extrapolation (error O(1/n)) within 3e-3 m
    of the elements' (-0.199, -1.910, -0.294) m; the 128/256 extrapolation came within 2e-4 m."""
    extrapolated = 2 * long_chains[64][1] - long_chains[32][1]
    tip = finite_elements.equilibrium.displacements[-1]
    assert tip[1] < -1.8  # the offset mass swings the blade back by metres
    assert np.abs(tip - extrapolated).max() < 3e-3


def test_deformed_modes_against_the_chain(blade, finite_elements, long_chains):
    """The 10 lowest frequencies about the deformed state, the 9.06 Hz torsion-dominated mode
    among them, within 3e-3 of the chain's 32/64 extrapolation (the 1/n extrapolation's own
    error: it differs by up to 2e-3 from the 128/256 one, which agrees with the elements to
    2e-4).  The straight pre-stressed linearisation (2.52 Hz) is 23 % below on the first mode:
    it is not the linearisation about this equilibrium."""
    extrapolated = 2 * long_chains[64][0] - long_chains[32][0]
    ours = finite_elements.frequencies_hz
    assert np.abs(ours / extrapolated - 1).max() < 3e-3
    assert 8.5 < ours[2] < 9.5  # no such mode about the straight blade (Table 5)
    undeformed = symblade.solve(blade, ROTOR_SPEED_HZ, 16, 2)
    assert undeformed.frequencies_hz[0] / extrapolated[0] - 1 < -0.2


def test_simpack_is_not_the_deformed_chain(paper_rows, long_chains):
    """SIMPACK's 32-body column of Table 5 is the chain held straight by nominal forces
    (tests/test_mbs.py, to 1e-3), not the chain about its deformed equilibrium: that one's
    first lag is 37 % higher and it has a mode near 9 Hz."""
    simpack = np.array([r["simpack_32"] for r in paper_rows if r["table"] == 5])
    deformed = long_chains[32][0]
    assert deformed[0] / simpack[0] - 1 > 0.3
    assert np.abs(simpack / deformed[2] - 1).min() > 0.25


@pytest.fixture(scope="module")
def deformed_system(blade):
    """(M, G, nodes, element lengths) of 8 elements about the steady state at 6 Hz."""
    mass, gyroscopic, _, _, model, nodes = deformed_modes.system_matrices(blade, ROTOR_SPEED_HZ, 8)
    return mass.toarray(), gyroscopic.toarray(), nodes, model.statics.lengths


def test_inertia_about_the_deformed_state(deformed_system):
    """a^T M a = 2 T2(a) and a^T G b = b . grad(g . a) - a . grad(g . b) (T1 = g(q) . q') for
    random rates of the free nodal values, at the equilibrium of the swept and twisted blade:
    M to round-off, G to the central differences' 1e-7."""
    mass, gyroscopic, nodes, lengths = deformed_system
    rule = (np.array([0.5 - math.sqrt(0.15), 0.5, 0.5 + math.sqrt(0.15)]), np.array([5, 8, 5]) / 18)
    section = case_iii_section()

    def values(free):  # free values -> all nodal values, the clamped root node at rest
        out = np.zeros_like(nodes)
        out[1:] = free.reshape(-1, 6)
        return out

    def energies(state, rates):
        return beam_kinetic_energies(state, values(rates), section, lengths, OMEGA, *rule)

    step = 1e-6
    rng = np.random.default_rng(3)
    for _ in range(3):
        a, b = rng.standard_normal((2, mass.shape[0]))
        assert 2 * energies(nodes, a)[0] == pytest.approx(a @ mass @ a, rel=1e-12)
        along_b = (energies(nodes + step * values(b), a)[1]
                   - energies(nodes - step * values(b), a)[1]) / (2 * step)
        along_a = (energies(nodes + step * values(a), b)[1]
                   - energies(nodes - step * values(a), b)[1]) / (2 * step)
        scale = max(abs(along_a), abs(along_b))
        assert abs(along_b - along_a - a @ gyroscopic @ b) < 1e-7 * scale
