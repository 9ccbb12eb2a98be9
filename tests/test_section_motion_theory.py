"""The two paths of the one strip theory (symblade.theory.aerodynamics) agree: the deformed
section's loads (symblade.aero.section_motion, the kernels generated from the general section's
declaration, section_loads) at random undeformed sections, flows and airfoils, their steady
values and first derivatives by the section's displacement, rotation, velocity, angular
velocity, acceleration and angular acceleration, equal to 1e-12 the undeformed path's SymPy
expressions (A4)-(A7) (the same declaration with the undeformed kinematics substituted and
linearised) that its density matrices come from; so do the wake states' coupling (A9) and
section_motion's angle of attack and lift response.  A change to the declaration reaches both
(the last test).  Against an independent statement, at deformed sections:
tests/test_section_loads_generated.py.

The undeformed path is written about the undeformed section, so the samples are undeformed
sections (random pitch, precone, radius, offsets of A, chord, flow, polar).  The induced
velocities: the axial one adds to the axial flow (the theory's V is their sum); the swirl,
which the undeformed path does not carry, is zero here.  The theory's loads act
at A (circulatory) and Q (non-circulatory) with the moments about the turned span direction R e1;
section_motion's are the force at B and the moment about B, so the test moves the theory's to B
to first order, arm R r = r + theta x r and span direction e1 + theta x e1 (theta = (phi, -dw,
dv), S = N = B).  The polar: the thin airfoil's table is linear between its angles, so the
theory's c_l = a (alpha - alpha_0) is given the slope of the table's segment at the steady angle
of attack and its zero there; drag and moment coefficients are constant.
"""
import math

import numpy as np
import pytest
import sympy as sp

import symblade
from symblade.aero import section_motion
from symblade.aero.section_loads import HeldInflow
from symblade.fem.axis import pitch_rotations
from symblade.fem.load_stiffness import gibbs_rotations
from symblade.theory import aerodynamics as theory
from symblade.theory import energies
from symblade.theory import kinematics as kin

FIELDS = (kin.u, kin.v, kin.w, kin.phi, kin.dw, kin.dv)
RATES = tuple(kin.FIELD_RATES[kin.FIELDS.index(f)] for f in FIELDS)
ACCELERATIONS = tuple(theory.FIELD_ACCELERATIONS[kin.FIELDS.index(f)] for f in FIELDS)
# the rotation vector theta = (phi, -dw, dv) per field: the axis a unit of each turns about
ROTATION_AXES = {kin.phi: np.array([1.0, 0.0, 0.0]), kin.dw: np.array([0.0, -1.0, 0.0]),
                 kin.dv: np.array([0.0, 0.0, 1.0])}
PARAMETERS = (kin.pitch, kin.precone, energies.radius, theory.rotor_speed, theory.axial_flow,
              theory.air_density, theory.chord, *theory.aerodynamic_center, theory.lift_slope,
              theory.zero_lift_angle, theory.drag_coefficient, theory.moment_coefficient)
STEP = 1e-30  # complex step


def _first_order_cross(a, b):
    """(zeroth, first) orders of a x b for (zeroth, first) pairs of 3-vectors."""
    return a[0].cross(b[0]), a[0].cross(b[1]) + a[1].cross(b[0])


@pytest.fixture(scope="module")
def theory_loads():
    """(steady, jacobian, coupling, frame): numeric functions of PARAMETERS giving the force at B
    and the moment about B (6,) of (A4)-(A7) at rest, their derivatives (6, 18) by the fields,
    rates and accelerations of FIELDS, the wake coupling (4, 6) of (A9) (rows: the angle of
    attack by the fields, by the rates, the lift response, the wake rate in the first entry),
    and (a function of the pitch) the chord frame (3, 3) (columns e1, t, k)."""
    (force_c, moment_c), (force_n, moment_n) = theory.loads()
    # B = S = N; no freestream (a rotor); the steady velocity (A3) stays as its two symbols,
    # evaluated apart (smaller expressions)
    at_offsets = {s: 0 for s in (*kin.shear_center, *kin.neutral_axis, theory.freestream)}
    velocity = sp.Matrix([theory.steady_chordwise, theory.steady_normal]).xreplace(
        theory.steady_velocity()).xreplace(at_offsets)
    eta_A, zeta_A = theory.aerodynamic_center
    theta = kin.rotation_vector()
    e1 = kin.e1

    def turned(vector):
        return vector, theta.cross(vector)

    def moment_about_B(force, point):
        return _first_order_cross(turned(kin.in_blade_frame(point)), force)

    arm_c = moment_about_B(force_c, (eta_A, zeta_A))
    arm_n = moment_about_B(force_n, (eta_A - theory.chord / 4, zeta_A))
    span = turned(e1)
    moment0 = (arm_c[0] + arm_n[0] + (moment_c[0] + moment_n[0]) * span[0])
    moment1 = (arm_c[1] + arm_n[1] + (moment_c[1] + moment_n[1]) * span[0]
               + (moment_c[0] + moment_n[0]) * span[1])
    steady = sp.Matrix([*(force_c[0] + force_n[0]), *moment0])
    first = sp.Matrix([*(force_c[1] + force_n[1]), *moment1])
    variables = (*FIELDS, *RATES, *ACCELERATIONS)
    frame = sp.Matrix.hstack(e1, kin.in_blade_frame((1, 0)), kin.in_blade_frame((0, 1)))
    # the wake states' coupling (A9): the angle of attack per field and per rate, the lift's
    # generalised forces per radian as the force at B and the moment about B (Q_phi, -Q_dw,
    # Q_dv: theta = (phi, -dw, dv)), the wake rate 2 |W| / c
    wake = theory.wake_coupling()
    rows = [kin.FIELDS.index(f) for f in FIELDS]
    response = wake["lift_response"]
    coupling = sp.Matrix([[wake["angle_fields"][i] for i in rows],
                          [wake["angle_rates"][i] for i in rows],
                          [*(response[i] for i in rows[:3]), response[rows[3]], -response[rows[4]],
                           response[rows[5]]],
                          [wake["wake_rate"], 0, 0, 0, 0, 0]])
    steady_velocity = sp.lambdify(PARAMETERS, velocity, "numpy")
    arguments = (*PARAMETERS, theory.steady_chordwise, theory.steady_normal)
    steady_of, coupling_of = (sp.lambdify(arguments, expression.xreplace(at_offsets), "numpy",
                                          cse=True) for expression in (steady, coupling))
    first_of = sp.lambdify((*arguments, *variables), first.xreplace(at_offsets), "numpy",
                           cse=True)
    # the first-order parts are linear in the variables: a column of their Jacobian is their
    # value at a unit of its variable, the others zero (no symbolic differentiation, and no
    # symbolic substitution per column: the same values, evaluated)
    units = np.eye(len(variables))

    def jacobian_of(*values):
        return np.column_stack([np.ravel(first_of(*values, *unit)) for unit in units])

    def evaluated(function):
        def at(*parameters):
            w = np.ravel(steady_velocity(*parameters))
            return np.array(function(*parameters, *w), dtype=float)
        return at

    return (*map(evaluated, (steady_of, jacobian_of, coupling_of)),
            sp.lambdify(kin.pitch, frame, "numpy"))


def _sample(rng):
    chord = rng.uniform(0.1, 1.0)
    return dict(pitch=math.radians(rng.uniform(-20.0, 20.0)),
                precone=math.radians(rng.uniform(-6.0, 6.0)), hub=rng.uniform(0.0, 2.0),
                x=rng.uniform(1.0, 10.0), rotor_speed=rng.uniform(3.0, 30.0),
                wind=rng.uniform(-3.0, 10.0), induced=rng.uniform(-2.0, 2.0),
                density=rng.uniform(0.8, 1.3), chord=chord,
                offsets=(rng.uniform(-0.3, 0.3) * chord, rng.uniform(-0.1, 0.1) * chord),
                lift_slope=rng.uniform(5.0, 7.0), drag=rng.uniform(0.0, 0.03),
                moment=rng.uniform(-0.1, 0.1))


def _held(sample, frame):
    aerodynamics = symblade.Aerodynamics.thin_airfoil(
        sample["chord"], sample["offsets"], lift_slope=sample["lift_slope"], drag=sample["drag"],
        moment=sample["moment"])
    b = sample["precone"]
    return HeldInflow(sections=aerodynamics.at(np.array([sample["x"]])),
                      chord_frames=frame[None], axial_induced=np.array([sample["induced"]]),
                      tangential_induced=np.zeros(1), unloaded=np.zeros(1, dtype=bool),
                      rotor_axis=np.array([math.sin(b), 0.0, math.cos(b)]),
                      rotor_speed=sample["rotor_speed"], wind_speed=sample["wind"],
                      density=sample["density"], hub=np.array([sample["hub"], 0.0, 0.0]))


def _motion_loads(held, sample, field, role):
    """section_motion's (force, moment) at B (6,), complex, for a complex step of one of
    FIELDS in the role "field", "rate" or "acceleration" (None: at rest)."""
    position = np.array([[sample["x"], 0.0, 0.0]], dtype=complex)
    gibbs = np.zeros((1, 3), dtype=complex)
    motion = {}
    if field is not None:
        linear = np.zeros((1, 3), dtype=complex)
        angular = np.zeros((1, 3), dtype=complex)
        if field in ROTATION_AXES:
            angular[0] = 1j * STEP * ROTATION_AXES[field]
        else:
            linear[0, (kin.u, kin.v, kin.w).index(field)] = 1j * STEP
        if role == "field":
            position, gibbs = position + linear, angular  # Gibbs parameters: theta to first order
        elif role == "rate":
            motion = {"velocity": linear, "angular_velocity": angular}
        else:
            motion = {"acceleration": linear, "angular_acceleration": angular}
    loads = section_motion.section_loads(held, position, gibbs_rotations(gibbs), **motion)
    return np.concatenate([loads.force[0], loads.moment[0]]), loads


@pytest.mark.parametrize("seed", range(4))
def test_section_motion_loads_are_the_theory_s(theory_loads, seed):
    steady_of, jacobian_of, coupling_of, frame_of = theory_loads
    sample = _sample(np.random.default_rng(seed))
    frame = np.array(frame_of(sample["pitch"]), dtype=float)
    # the chord frames the rotor's state hands section_motion are the theory's
    np.testing.assert_allclose(pitch_rotations(np.array([sample["pitch"]]))[0], frame,
                               atol=1e-15)
    held = _held(sample, frame)
    at_rest, loads = _motion_loads(held, sample, None, None)
    alpha = loads.angle_of_attack.real
    lift = held.sections.coefficients(alpha)[0][0]
    slope = held.sections.coefficients(alpha + 1j * STEP)[0].imag[0] / STEP
    arguments = (sample["pitch"], sample["precone"], sample["hub"] + sample["x"],
                 sample["rotor_speed"], sample["wind"] + sample["induced"], sample["density"],
                 sample["chord"], *sample["offsets"], slope, alpha[0] - lift / slope,
                 sample["drag"], sample["moment"])
    steady, jacobian = steady_of(*arguments).ravel(), jacobian_of(*arguments)
    coupling = coupling_of(*arguments)
    assert np.abs(steady[:3]).max() > 1.0  # a loaded section
    np.testing.assert_allclose(at_rest.real, steady, rtol=0, atol=1e-12 * np.abs(steady).max())
    derivatives = np.column_stack([_motion_loads(held, sample, field, role)[0].imag / STEP
                                   for role in ("field", "rate", "acceleration")
                                   for field in FIELDS])
    for block in range(3):  # stiffness, damping, apparent mass: each at its own scale
        columns = slice(6 * block, 6 * block + 6)
        scale = np.abs(jacobian[:, columns]).max()
        assert scale > 0.0
        np.testing.assert_allclose(derivatives[:, columns], jacobian[:, columns], rtol=0,
                                   atol=1e-12 * scale)
    # the wake states about a state: the angle of attack's derivatives, the lift per radian and
    # the wake rate (symblade.analysis.aeroelastic_modes.aerodynamic_system_about)
    angles = np.array([[_motion_loads(held, sample, field, role)[1].angle_of_attack[0].imag / STEP
                        for field in FIELDS] for role in ("field", "rate")])
    for row in range(2):
        np.testing.assert_allclose(angles[row], coupling[row], rtol=0,
                                   atol=1e-12 * np.abs(coupling[row]).max())
    np.testing.assert_allclose(loads.lift_response[0], coupling[2], rtol=0,
                               atol=1e-12 * np.abs(coupling[2]).max())
    assert 2.0 * loads.speed[0].real / sample["chord"] == pytest.approx(coupling[3, 0], rel=1e-12)


def test_a_change_to_the_loads_reaches_both_paths(theory_loads, monkeypatch):
    """The strip loads are declared once (theory.circulatory_loads and its neighbours, in the
    general section's kinematics): a factor on the circulatory moment edited there reaches the
    undeformed path's loads (A5), whence its density matrices, and the deformed section's
    loads, whence the kernel `generate` prints for symblade.aero.section_motion, and nothing
    else in either.  (The undecorated theory.loads: the module's cached loads stay the
    theory's.)"""
    from symblade import codegen

    law = theory.circulatory_loads
    factor = sp.Rational(7, 5)

    def edited(*arguments):
        force, moment = law(*arguments)
        return force, factor * moment

    (force_c, moment_c), non_circulatory = theory.loads()
    general = theory.section_loads()
    printed = codegen._section_loads_lines()
    monkeypatch.setattr(theory, "circulatory_loads", edited)
    (force_edited, moment_edited), non_circulatory_edited = theory.loads.__wrapped__()
    general_edited = theory.section_loads()
    assert all(sp.expand(a - factor * b) == 0 for a, b in zip(moment_edited, moment_c))
    assert moment_c[0] != 0 and moment_c[1] != 0
    assert force_edited == force_c and non_circulatory_edited == non_circulatory
    # the deformed section: the moment about B is the moment about A along the span plus
    # arm_A x F; only the first part scales
    force, moment = general["circulatory"]
    lever = theory.section_quantities()["arm_A"].cross(force)
    edited_force, edited_moment = general_edited["circulatory"]
    assert edited_force == force
    assert (edited_moment - lever - factor * (moment - lever)).applyfunc(sp.expand) == \
        sp.zeros(3, 1)
    assert (moment - lever) != sp.zeros(3, 1)
    assert general_edited["non_circulatory"] == general["non_circulatory"]
    assert codegen._section_loads_lines() != printed
