"""The rotary-inertia switch: solve(..., rotary_inertia=False) drops the bending rotations'
inertia (the matrix Mr) and keeps the torsional one."""
import math

import numpy as np
import pytest
from scipy.optimize import brentq

from symblade import Blade, InputError, Section, solve

SECTION = dict(mass_per_length=20.0, EA=1e9, EI_flap=2e5, EI_lag=4e6, GJ=1e5,
               mass_inertia_flap=0.05, mass_inertia_lag=0.2)
LENGTH = 6.0


def euler_bernoulli_hz(stiffness, n):
    """Clamped-free Euler-Bernoulli beam: roots of 1 + cos(bL) cosh(bL) = 0."""
    roots = [brentq(lambda x: 1 + math.cos(x) * math.cosh(x), (k + 0.5) * math.pi - 0.9,
                    (k + 0.5) * math.pi + 0.9) for k in range(n)]
    return np.array(roots) ** 2 / (2 * math.pi * LENGTH**2) * math.sqrt(
        stiffness / SECTION["mass_per_length"])


def test_without_rotary_inertia_the_bending_frequencies_are_euler_bernoulli():
    blade = Blade(LENGTH, Section(**SECTION))
    result = solve(blade, 0.0, 128, 14, rotary_inertia=False)
    for kind, stiffness in (("Flap", SECTION["EI_flap"]), ("Lag", SECTION["EI_lag"])):
        found = [f for f, label in zip(result.frequencies_hz, result.labels) if kind in label][:4]
        exact = euler_bernoulli_hz(stiffness, len(found))  # the mesh error grows as (k h)^4
        assert np.abs(np.array(found) / exact - 1).max() < 1e-7, kind
    # with it (Rayleigh beam) the same modes are lower; the torsion mode keeps its inertia
    rayleigh = solve(blade, 0.0, 128, 14)
    flap = [f for f, label in zip(rayleigh.frequencies_hz, rayleigh.labels) if "Flap" in label]
    assert flap[2] < euler_bernoulli_hz(SECTION["EI_flap"], 3)[2] * (1 - 1e-6)
    torsion = [f for f, label in zip(result.frequencies_hz, result.labels) if "Tors" in label]
    polar = SECTION["mass_inertia_flap"] + SECTION["mass_inertia_lag"]
    assert torsion[0] == pytest.approx(math.sqrt(SECTION["GJ"] / polar) / (4 * LENGTH), rel=1e-7)


def test_the_switch_is_checked():
    with pytest.raises(InputError, match="rotary_inertia must be True or False"):
        solve(Blade(LENGTH, Section(**SECTION)), 0.0, 8, 4, rotary_inertia="no")


def test_shear_flexible_sections_need_rotary_inertia():
    """Without rotary inertia a Timoshenko beam's rotations carry no mass: refused by name."""
    from symblade.fem.blade import RECTANGLE_SHEAR_COEFFICIENT

    section = Section.rectangle(0.2, 0.05, 7e10, 2.7e10, 2800.0, 0.8,
                                shear_coefficient=RECTANGLE_SHEAR_COEFFICIENT)
    with pytest.raises(InputError, match="rotary_inertia=False needs sections rigid in shear"):
        solve(Blade(LENGTH, section), 0.0, 8, 4, rotary_inertia=False)
