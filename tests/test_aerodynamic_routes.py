"""The strip loads declared once, two routes to the aerodynamic matrices: about an undeformed
straight section, the undeformed path's densities (the generated density_matrices: the
declaration's loads with the undeformed kinematics substituted, linearised and projected by the
virtual work (A8), symblade.theory.aerodynamics) equal the deformed (operating) path's, which
differentiates the generated loads of the general section (symblade.aero.section_motion) and
projects them on the section's displacement and rotation, to rounding.

The deformed path's generalised forces of a section are its force F at the pitch axis B and its
moment M about B: ``Q_i = F . dX_B/dg_i + M . dtheta/dg_i`` with, about the undeformed section
(B = S = N), dX_B/d(u, v, w) the unit vectors and theta = (phi, -dw, dv); the densities are
``Q = -(K g + C g' + M g'')``.  The damping and apparent mass (rates and accelerations) carry no
steady load, so any loaded section serves; the stiffness holds the steady loads' work on the
second-order kinematics, which the operating path adds as its follower-load stiffness: it is
compared on an unloaded section (an unpitched section in the rotor plane, no axial flow, a
symmetric airfoil: no lift, drag or moment), where both are the loads' derivatives alone.
"""
import numpy as np
import pytest

from symblade.fem import kernels
from symblade.theory import kinematics as kin
from test_section_motion_theory import (FIELDS, ROTATION_AXES, STEP, _held, _motion_loads,
                                        _sample)
from symblade.fem.axis import pitch_rotations

# (rows of the 6 loads F, M) -> generalised forces of FIELDS: Q = PROJECTION @ (F, M)
PROJECTION = np.zeros((6, 6))
PROJECTION[:3, :3] = np.eye(3)
for row, field in enumerate(FIELDS[3:], start=3):
    PROJECTION[row, 3:] = ROTATION_AXES[field]
INDICES = [kin.FIELDS.index(f) for f in FIELDS]


def _routes(sample):
    """(undeformed, deformed): {role: 6x6 density over FIELDS} of the two routes."""
    frame = pitch_rotations(np.array([sample["pitch"]]))[0]
    held = _held(sample, frame)
    _, loads = _motion_loads(held, sample, None, None)
    alpha = loads.angle_of_attack.real
    lift = held.sections.coefficients(alpha)[0][0]
    slope = held.sections.coefficients(alpha + 1j * STEP)[0].imag[0] / STEP
    module = kernels.aerodynamics_module()
    values = dict(pitch=sample["pitch"], eta_S=0.0, zeta_S=0.0, eta_N=0.0, zeta_N=0.0,
                  precone=sample["precone"], radius=sample["hub"] + sample["x"],
                  rotor_speed=sample["rotor_speed"], axial_flow=sample["wind"] + sample["induced"],
                  freestream=0.0, air_density=sample["density"], chord=sample["chord"],
                  eta_A=sample["offsets"][0], zeta_A=sample["offsets"][1], lift_slope=slope,
                  zero_lift_angle=alpha[0] - lift / slope, drag_coefficient=sample["drag"],
                  moment_coefficient=sample["moment"])
    densities = np.empty((len(module.OUTPUTS), module.N_FIELDS, module.N_FIELDS))
    module.density_matrices(*(values[name] for name in module.AERO_PARAMETERS), densities)
    by_name = dict(zip(module.OUTPUTS, densities))
    undeformed = {"stiffness": by_name["Ka"] + by_name["Kn"],
                  "damping": by_name["Da"] + by_name["Dn"], "mass": by_name["Mn"]}
    for role, density in undeformed.items():
        rest = density.copy()
        rest[np.ix_(INDICES, INDICES)] = 0.0
        assert not rest.any(), role  # only the section's displacement and rotation are loaded
        undeformed[role] = density[np.ix_(INDICES, INDICES)]
    deformed = {}
    for role, kind in (("stiffness", "field"), ("damping", "rate"), ("mass", "acceleration")):
        derivatives = np.column_stack([_motion_loads(held, sample, field, kind)[0].imag / STEP
                                       for field in FIELDS])
        deformed[role] = -PROJECTION @ derivatives
    return undeformed, deformed, loads


@pytest.mark.parametrize("seed", range(3))
def test_the_damping_and_apparent_mass_of_the_two_routes_agree(seed):
    undeformed, deformed, _ = _routes(_sample(np.random.default_rng(seed)))
    for role in ("damping", "mass"):
        scale = np.abs(undeformed[role]).max()
        assert scale > 0.0
        np.testing.assert_allclose(deformed[role], undeformed[role], rtol=0, atol=1e-12 * scale)


def test_the_stiffness_of_the_two_routes_agrees_on_an_unloaded_section():
    sample = dict(_sample(np.random.default_rng(7)), pitch=0.0, precone=0.0, wind=0.0,
                  induced=0.0, drag=0.0, moment=0.0)
    sample["offsets"] = (sample["offsets"][0], 0.0)
    undeformed, deformed, loads = _routes(sample)
    assert abs(loads.angle_of_attack.real[0]) < 1e-15  # no lift, no load
    scale = np.abs(undeformed["stiffness"]).max()
    assert scale > 0.0  # the lift's slope: a pitch or a flap motion loads the section
    for role in ("stiffness", "damping", "mass"):
        np.testing.assert_allclose(deformed[role], undeformed[role], rtol=0,
                                   atol=1e-12 * np.abs(undeformed[role]).max())
