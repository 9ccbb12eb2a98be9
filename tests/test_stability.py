"""Unstable states stated, not silent: the inertia of the statics' tangent (buckled equilibria),
growing modes about the deformed state in sweeps, and rounding near zero (rigid modes, the
general solver's neutral modes) not taken for growth."""
import dataclasses
import math
import re
import warnings

import numpy as np
import pytest
import scipy.linalg as sla

import symblade
from symblade import SymbladeWarning
from symblade.analysis import deformed_modes
from symblade.fem.statics import band_to_dense
from symblade.linalg.gyroscopic import _dense


def _caught(call):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        value = call()
    return value, [str(w.message) for w in caught if issubclass(w.category, SymbladeWarning)]


# --- the tangent's inertia at a static equilibrium ---------------------------------------------

def _euler_count(force, blade):
    """Buckling loads (2k - 1)^2 pi^2 EI / (4 L^2) of the clamped-free column below ``force``,
    flapwise and lagwise."""
    count = 0
    for bending in (blade.section.EI_flap, blade.section.EI_lag):
        first = math.pi**2 * bending / (4.0 * blade.length**2)
        count += sum(1 for k in range(1, 50) if (2 * k - 1) ** 2 * first < force)
    return count


@pytest.mark.parametrize("ratio", [0.99, 1.01, 8.9, 9.1, 15.8, 16.2])
def test_the_tangent_counts_the_buckling_loads_below_an_axial_compression(ratio):
    """The straight column under a dead compression P is an equilibrium at any P; its tangent has
    one negative eigenvalue per Euler load below P (blade I: the lag load is 16 flap loads)."""
    blade = symblade.princeton_blade("I")
    euler = math.pi**2 * blade.section.EI_flap / (4.0 * blade.length**2)
    force = ratio * euler
    state, messages = _caught(lambda: symblade.static_equilibrium(blade, 0.0, 16,
                                                                 tip_force=(-force, 0.0, 0.0)))
    expected = _euler_count(force, blade)
    assert state.negative_tangent_eigenvalues == expected
    assert state.stable is (expected == 0)
    dense = band_to_dense(state.tangent)
    values = np.linalg.eigvalsh(0.5 * (dense + dense.T))
    # both eigen-solves round to about eps times the largest entry (1e14 with the shear penalty)
    rounding = 10.0 * np.finfo(float).eps * np.abs(np.diag(dense)).max()
    assert state.smallest_tangent_eigenvalue == pytest.approx(values[0], abs=rounding)
    assert (values < 0).sum() == expected
    unstable = [m for m in messages if m.startswith("unstable equilibrium")]
    assert bool(unstable) is (expected > 0)
    if unstable:
        assert f"tip_force=({-force:.6g}, 0, 0)" in unstable[0]
        assert f"{expected} negative eigenvalue" in unstable[0]


@pytest.mark.parametrize("loads, name", [
    (dict(tip_force=(-1e4, 0.0, 10.0)), "tip_force=(-10000, 0, 10)"),
    (dict(gravity=(-200.0, 0.0, 0.0)), "gravity=(-200, 0, 0)")])
def test_buckled_equilibria_are_reported(loads, name):
    """Past the Euler load (5.76 kN) with a small side force, and under its own weight at 20 g
    toward the root, Newton's method follows the straight path to a state of falling energy."""
    blade = symblade.princeton_blade("I")
    state, messages = _caught(lambda: symblade.static_equilibrium(blade, 0.0, 32, **loads))
    assert not state.stable and state.negative_tangent_eigenvalues == 1
    dense = band_to_dense(state.tangent)
    smallest = np.linalg.eigvalsh(0.5 * (dense + dense.T))[0]
    assert smallest < 0
    rounding = 10.0 * np.finfo(float).eps * np.abs(np.diag(dense)).max()
    assert state.smallest_tangent_eigenvalue == pytest.approx(smallest, abs=rounding)
    assert any(m.startswith("unstable equilibrium") and name in m and "rotor_speed_hz=0" in m
               for m in messages), messages


def test_under_a_dead_tip_moment_the_energy_does_not_decide():
    """A fixed-axis moment turning the tip by 135 deg: the tangent is not symmetric (the load is
    not conservative in three dimensions), its symmetric part indefinite while every eigenvalue
    of the tangent itself has a positive real part; no verdict, no warning."""
    bending, length = 3.0, 2.0  # the slender round bar of test_statics
    section = symblade.Section(mass_per_length=1.5, EA=1e8 * bending / length**2,
                               EI_flap=bending, EI_lag=bending, GJ=2.0, mass_inertia_flap=0.0,
                               mass_inertia_lag=0.0)
    blade = symblade.Blade(length=length, section=section)
    state, messages = _caught(lambda: symblade.static_equilibrium(
        blade, 0.0, 64, tip_moment=(0.0, -0.75 * math.pi * bending / length, 0.0)))
    assert state.stable is None and not [m for m in messages if "unstable" in m]
    dense = band_to_dense(state.tangent)
    assert np.linalg.eigvalsh(0.5 * (dense + dense.T))[0] < 0  # the energy test would alarm
    assert state.negative_tangent_eigenvalues >= 1
    assert np.linalg.eigvals(dense).real.min() > 0  # no divergence


def test_a_spinning_blade_is_stable_without_a_warning():
    state, messages = _caught(lambda: symblade.static_equilibrium(symblade.princeton_blade("IV"),
                                                                 6.0, 8))
    assert state.stable and state.negative_tangent_eigenvalues == 0
    assert state.smallest_tangent_eigenvalue > 0
    assert not messages


# --- growing modes about the deformed state ----------------------------------------------------

@pytest.fixture(scope="module")
def diverging():
    """A 1e6 kg tip mass on blade I's sections, 8 m, 6 Hz: the steady state diverges."""
    blade = symblade.Blade(8.0, symblade.princeton_blade("I").section,
                           tip_mass=symblade.TipMass(1e6))
    frame, messages = _caught(lambda: symblade.sweep(blade, [6.0], n_elements=16, n_modes=4,
                                                     equilibrium="deformed"))
    return blade, frame, messages


def test_a_deformed_sweep_past_a_divergence_is_unstable_with_growth_rates(diverging):
    blade, frame, messages = diverging
    assert (frame["status"] == "unstable").all() and (frame["error"] == "").all()
    assert (frame["equilibrium_kind"] == "deformed").all()
    growth = frame["growth_rate_per_s"].to_numpy()
    assert growth.max() > 0 and growth.min() == pytest.approx(-growth.max(), rel=1e-8)
    assert any(m.startswith("unstable equilibrium") and "rotor_speed_hz=6" in m for m in messages)
    # the independent check: the growth rate s makes K + s^2 M + s G singular (M, G, K about
    # the steady state), scaled symmetrically so that the smallest singular value is meaningful
    (M, G, K, equilibrium, *_), _ = _caught(lambda: deformed_modes.system_matrices(blade, 6.0,
                                                                                   16))
    assert not equilibrium.stable
    M, G, K = (_dense(m) for m in (M, G, K))
    scale = 1.0 / np.sqrt(np.abs(np.diag(K)))

    def smallest_singular(s):
        matrix = K + s * s * M + s * G
        return sla.svdvals(scale[:, None] * matrix * scale[None, :])[-1]

    rate = growth.max()
    assert smallest_singular(rate) < 1e-6 * smallest_singular(1.01 * rate)
    moving = growth != 0.0
    assert moving.sum() == 2 and np.all(frame["frequency_hz"].to_numpy()[moving] == 0.0)


def test_the_general_solver_on_the_deformed_state_agrees_with_the_dense_one():
    """Blade IV at 6 Hz: no growth where the Hermitian reduction finds every mode neutral."""
    blade = symblade.princeton_blade("IV")
    general, messages = _caught(lambda: symblade.solve(blade, 6.0, 8, 4, method="general",
                                                       equilibrium="deformed"))
    dense = symblade.solve(blade, 6.0, 8, 4, method="dense", equilibrium="deformed")
    assert not [m for m in messages if "unstable" in m], messages
    assert np.allclose(general.frequencies_hz, dense.frequencies_hz, rtol=1e-6)
    assert np.all(general.eigenvalues.real == 0.0)
    frame = symblade.sweep(blade, [6.0], n_elements=8, n_modes=4, equilibrium="deformed",
                           method="general")
    assert (frame["status"] == "ok").all() and (frame["growth_rate_per_s"] == 0.0).all()
    assert np.allclose(frame["frequency_hz"], dense.frequencies_hz, rtol=1e-6)


# --- rigid modes ------------------------------------------------------------------------------

def test_a_hinged_blade_at_rest_has_a_neutral_rigid_mode():
    """The flap hinge's rigid rotation at 0 Hz: frequency 0, neutral, one mode (not the two
    roundings of the double zero eigenvalue); spinning, the hinged rigid blade flaps at about
    1/rev (exactly Omega for a rigid uniform blade hinged on the axis)."""
    blade = dataclasses.replace(symblade.princeton_blade("I"), root=symblade.Root.hinge())
    frame, messages = _caught(lambda: symblade.sweep(blade, [0.0, 3.0], n_elements=16,
                                                     n_modes=4))
    assert (frame["status"] == "ok").all(), frame
    assert (frame["growth_rate_per_s"] == 0.0).all()
    assert not [m for m in messages if "unstable" in m], messages
    at_rest = frame[frame["rotor_speed_hz"] == 0.0]["frequency_hz"].to_numpy()
    assert at_rest[0] == 0.0 and np.all(at_rest[1:] > 1.0)
    # the clamped blade's modes are no hinged blade's; the hinged one's above the rigid mode
    # agree with the companion pencil's eigenvalues away from zero
    from symblade.analysis.modal import system_matrices
    from symblade.fem.assembly import assemble

    M, G, K = (_dense(m) for m in system_matrices(assemble(blade, 16, 3), 0.0))
    n = K.shape[0]
    values = sla.eigvals(np.block([[np.zeros((n, n)), np.eye(n)], [-K, -G]]),
                         np.block([[np.eye(n), np.zeros((n, n))], [np.zeros((n, n)), M]]))
    flexible = np.sort(np.abs(values.imag[np.abs(values) > 1.0]))[::2] / (2 * math.pi)
    assert np.allclose(at_rest[1:], flexible[:3], rtol=1e-7)
    spinning = frame[frame["rotor_speed_hz"] == 3.0]
    flap = spinning[spinning["label"] == "1. Flap"]["frequency_hz"].to_numpy()
    assert flap.size == 1 and flap[0] == pytest.approx(3.0, rel=1e-3)


def test_rounding_of_a_growth_rate_is_relative_to_the_problem_not_to_lambda():
    """classify_eigenvalues on a diagonal pencil (eigenvalues the diagonal, |a| about 9, the
    rounding bound 10 eps (|a| + |lambda| |b|) about 4e-14): a modulus within the bound is a
    rigid mode, a real part within it neutral, a real part above it kept, however small
    lambda is."""
    from symblade.linalg.gyroscopic import classify_eigenvalues

    values = np.array([1e-15 + 1e-16j, 1e-16 + 5.0j, 1e-6 + 5.0j, 1e-10 + 0.0j, -7.0 + 0.0j])
    eye = np.eye(values.size)
    out = classify_eigenvalues(values, eye, eye, np.diag(values), eye)
    assert out[0] == 0.0  # rigid: 1e-15 is rounding next to |a|, though Re is 10 |Im|
    assert out[1] == 5.0j  # neutral
    assert out[2] == values[2] and out[3] == values[3] and out[4] == values[4]
    # a system that is not conservative (damped, aerodynamic) has no neutral rounding: its
    # real parts are its motion's
    kept = classify_eigenvalues(values, eye, eye, np.diag(values), eye, neutral_possible=False)
    assert kept[0] == 0.0 and np.array_equal(kept[1:], values[1:])


def test_growth_warning_names_the_rate():
    """The general solver still warns of a real divergence (the rotating shaft, precone 90 deg)."""
    blade = dataclasses.replace(symblade.princeton_blade("I"), precone_deg=90.0)
    at_rest = symblade.solve(blade, 0.0, 16, 4).frequencies_hz
    result, messages = _caught(lambda: symblade.solve(blade, 0.5 * (at_rest[0] + at_rest[1]),
                                                      16, 4))
    message = next(m for m in messages if m.startswith("unstable"))
    rate = float(re.search(r"Re\(lambda\) = ([0-9.e+-]+)", message).group(1))
    assert result.eigenvalues.real.max() == pytest.approx(rate, rel=1e-3)
