"""The rotation's stiffening of the DTU 10 MW blade against HAWCStab2's blade-only modes at 0 and
10 rpm (``blade.cmb``): the coefficient (f^2(Omega) - f^2(0)) / (Omega / 2 pi)^2 per mode, with
the couplings of the blade switched off one at a time (docs/validation-blades.md).

The blades of the experiments, each from the htc file's blade (``read_hawc2_htc(...).blade()``):
the curved blade (geometrically exact element, linearised about the steady state), the same
without its cone and with half its pre-bend (``prebend_scaled``), the straightened blade
(linear element, twist in the pitch), and from it ``uncoupled(...)``: the sections rigid in
shear, without offsets, without pitch; the last row drops the rotary inertia and Coriolis as
well, the uncoupled Euler-Bernoulli beam that tests/rotating_beam_oracle.py computes
independently.
"""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from ..analysis.modal import solve
from ..analysis.statics import static_equilibrium
from ..fem.axis import ReferenceAxis
from ..fem.blade import SectionTable, interpolated_section
from ..io.hawc2_htc import read_hawc2_htc
from ..io.shipped import data_path
from .dtu_hawcstab2 import (CASESTAB_HAWC2_ELEMENTS_HZ, CASESTAB_NO_CONE_TORSION_HZ,
                            HAWCSTAB2_NAMES, HTC)

ROTOR_SPEED_HZ = 10.0 / 60.0
N_ELEMENTS = 64
_KINDS = {"F": "Flap", "E": "Lag", "T": "Tors"}


def stiffening_coefficients(at_rest_hz, rotating_hz, rotor_speed_hz: float) -> np.ndarray:
    """(f^2(Omega) - f^2(0)) / (Omega / 2 pi)^2 per mode (frequencies and speed in Hz)."""
    at_rest_hz, rotating_hz = np.asarray(at_rest_hz), np.asarray(rotating_hz)
    return (rotating_hz**2 - at_rest_hz**2) / rotor_speed_hz**2


def uncoupled(blade, shear: bool = False, offsets: bool = False, pitch: bool = False):
    """The straight ``blade`` with what is False switched off in every section: ``shear``
    (GA_flap, GA_lag: rigid in shear), ``offsets`` (centre of gravity, neutral axis and shear
    centre on the pitch axis), ``pitch`` (0 deg)."""
    changes = {}
    if not shear:
        changes.update(GA_flap=None, GA_lag=None)
    if not offsets:
        changes.update(center_of_gravity=(0.0, 0.0), neutral_axis=(0.0, 0.0),
                       shear_center=(0.0, 0.0))
    if not pitch:
        changes["pitch_deg"] = 0.0
    table = blade.section
    sections = tuple(replace(s, **changes) for s in table.sections)
    return replace(blade, section=SectionTable(table.stations, sections))


def prebend_scaled(blade, factor: float):
    """The curved ``blade`` with its axis' lag and flap coordinates (pre-bend, sweep) times
    ``factor``, the sections at the same fractions of the new arc length."""
    points = np.array(blade.axis.points, dtype=float)
    points[:, 1:] *= factor
    axis = ReferenceAxis(points, blade.axis.twist_deg)
    scale = axis.length / blade.length
    table = blade.section
    stations = tuple(float(s) * scale for s in table.stations)
    return replace(blade, axis=axis, length=axis.length,
                   section=SectionTable(stations, table.sections))


def straightening(blade, rotor_speed_hz: float = ROTOR_SPEED_HZ,
                  n_elements: int = N_ELEMENTS) -> dict:
    """How much of the curved ``blade``'s first-torsion change with rotation the steady
    deflection's straightening of its pre-bend explains: ``share`` the tip's flap deflection at
    ``rotor_speed_hz`` [Hz] over the axis' tip pre-bend (flap coordinate), ``rotating`` the
    torsion's change [Hz] from 0 to that speed, ``straightened`` the change [Hz] at rest from
    the blade to the blade with its pre-bend times (1 - share)."""
    tip_prebend = float(blade.axis.points[-1, 2] - blade.axis.points[0, 2])
    deflection = static_equilibrium(blade, rotor_speed_hz, n_elements).displacements[-1, 2]
    share = float(-deflection / tip_prebend)

    def torsion_hz(case, speed):
        result = solve(case, speed, n_elements, 12)
        return float(result.frequencies_hz[list(result.labels).index("1. Tors")])

    at_rest = torsion_hz(blade, 0.0)
    return dict(share=share, rotating=torsion_hz(blade, rotor_speed_hz) - at_rest,
                straightened=torsion_hz(prebend_scaled(blade, 1.0 - share), 0.0) - at_rest)


def tension_twist_quotient(result, mode: int) -> float:
    """The stiffening coefficient [-] that the tension's work on the fibres' helices would add
    to ``mode`` of the straight blade's ``result`` at rest: the Rayleigh quotient

        int N k_A^2 phi'^2 dx / int (I_m,flap + I_m,lag + m |e_MS|^2) phi^2 dx,

    N the centrifugal tension per Omega^2 (hub radius and cone included), k_A^2 =
    (EI_flap + EI_lag) / EA + |e_NS|^2 the E-weighted polar radius of gyration about the shear
    centre, phi the mode's twist: the trapeze term of the helical fibres' energy
    (symblade.theory.beam_energies (B2), Gamma_x0 Ep2 phi'^2 / 2 about the steady axial strain
    Gamma_x0 = N / EA, Ep2 = EA k_A^2), which the geometrically exact paths carry where the
    sections give pre-twist moments (the DTU 10 MW's HAWC2 st gives none).  The denominator
    counts only the torsional inertia, so the quotient is an upper estimate for a mode that
    also bends."""
    blade = result.blade
    x = np.asarray(result.node_positions)
    phi = np.real(result.mode_shapes[mode][:, 5])
    sections = [blade.section if blade.uniform else interpolated_section(blade.section, float(s))
                for s in x]

    def offset2(a, b):
        return (a[0] - b[0])**2 + (a[1] - b[1])**2

    mass = np.array([s.mass_per_length for s in sections])
    polar_inertia = np.array([s.mass_inertia_flap + s.mass_inertia_lag + s.mass_per_length
                              * offset2(s.center_of_gravity, s.shear_center) for s in sections])
    gyration2 = np.array([(s.EI_flap + s.EI_lag) / s.EA + offset2(s.neutral_axis, s.shear_center)
                          for s in sections])
    cone = math.cos(math.radians(blade.precone_deg))
    load = mass * (blade.hub_radius + x) * cone**2
    from_root = np.concatenate([[0.0], np.cumsum(0.5 * (load[1:] + load[:-1]) * np.diff(x))])
    tension = from_root[-1] - from_root
    slope = np.gradient(phi, x)
    return float(np.trapezoid(tension * gyration2 * slope**2, x)
                 / np.trapezoid(polar_inertia * phi**2, x))


def _by_name(result):
    """symblade's mode index for each of HAWCStab2's names, by symblade's labels."""
    labels = list(result.labels)
    indices = []
    for name in HAWCSTAB2_NAMES:
        label = f"{name[:-1]}. {_KINDS[name[-1]]}"
        indices.append(labels.index(label) if label in labels else None)
    return indices


def experiments(n_elements: int = N_ELEMENTS) -> list:
    """[(name, result at rest, result at ROTOR_SPEED_HZ)] of the module docstring's blades."""
    blade = replace(read_hawc2_htc(data_path(HTC)).blade(), damping=None)  # the structure alone
    straight = blade.straightened()
    cases = [("curved", blade, {}),
             ("curved, no cone", replace(blade, precone_deg=0.0), {}),
             ("curved, half the pre-bend", prebend_scaled(blade, 0.5), {}),
             ("curved, half the pre-bend, no cone",
              replace(prebend_scaled(blade, 0.5), precone_deg=0.0), {}),
             ("straightened", straight, {}),
             ("straightened, rigid in shear", uncoupled(straight, offsets=True, pitch=True), {}),
             ("... and no offsets", uncoupled(straight, pitch=True), {}),
             ("... and no pitch", uncoupled(straight), {}),
             ("... no rotary inertia, no Coriolis", uncoupled(straight),
              dict(rotary_inertia=False, coriolis=False))]
    runs = []
    for name, case, options in cases:
        at_rest, rotating = (solve(case, speed, n_elements, 12, **options)
                             for speed in (0.0, ROTOR_SPEED_HZ))
        runs.append((name, at_rest, rotating))
    return runs


def stiffening_markdown(at_rest_reference, rotating_reference) -> list:
    """The rotational-stiffening part of docs/validation-blades.md (HAWCStab2's frequencies [Hz]
    at rest and at 10 rpm, reference_blade_frequencies.csv)."""
    reference = stiffening_coefficients(at_rest_reference, rotating_reference, ROTOR_SPEED_HZ)
    torsion = HAWCSTAB2_NAMES.index("1T")
    runs = experiments()
    header = " | ".join(HAWCSTAB2_NAMES)
    lines = ["### Rotational stiffening, 0 to 10 rpm", "",
             "The coefficient (f^2(10 rpm) - f^2(0)) / (10 rpm in Hz)^2 per mode, HAWCStab2's "
             "from its blade-only `blade.cmb` at 0 and 1.0472 rad/s, symblade's from "
             f"`symblade.solve` at 0 and 10 rpm on {N_ELEMENTS} elements, modes matched by "
             "label (`symblade.reports.dtu_stiffening`: the curved rows vary the cone and the "
             "pre-bend, the straightened rows switch one coupling off after the other; the "
             "last row is the uncoupled Euler-Bernoulli beam, which "
             "tests/rotating_beam_oracle.py reproduces independently). Last column: the first "
             "torsion's change of frequency from 0 to 10 rpm [%].", "",
             f"| blade | {header} | 1T change % |", "|---|" + "---:|" * (len(HAWCSTAB2_NAMES) + 1),
             "| HAWCStab2 | " + " | ".join(f"{c:.2f}" for c in reference) + " | "
             f"{100 * (rotating_reference[torsion] / at_rest_reference[torsion] - 1):+.2f} |"]
    for name, at_rest, rotating in runs:
        coefficients = stiffening_coefficients(at_rest.frequencies_hz, rotating.frequencies_hz,
                                               ROTOR_SPEED_HZ)
        cells = [f"{coefficients[k]:.2f}" if k is not None else "-" for k in _by_name(at_rest)]
        k = _by_name(at_rest)[torsion]
        change = (f"{100 * (rotating.frequencies_hz[k] / at_rest.frequencies_hz[k] - 1):+.2f}"
                  if k is not None else "-")
        lines.append(f"| {name} | " + " | ".join(cells) + f" | {change} |")
    by_name = {name: (at_rest, rotating) for name, at_rest, rotating in runs}
    casestab = stiffening_coefficients(*CASESTAB_HAWC2_ELEMENTS_HZ, ROTOR_SPEED_HZ)
    excess = np.array([100 * (reference[k] / _coefficient(by_name["curved"], k) - 1)
                       for k in (HAWCSTAB2_NAMES.index(f"{n}F") for n in range(2, 6))])
    straight = by_name["straightened"][0]
    trapeze = tension_twist_quotient(straight, _by_name(straight)[torsion])

    def torsion_of(name):
        return _coefficient(by_name[name], torsion)

    straight_torsion = torsion_of("straightened")
    flat = torsion_of("curved, no cone") - straight_torsion
    flat_half = torsion_of("curved, half the pre-bend, no cone") - straight_torsion
    coned = torsion_of("curved") - torsion_of("curved, no cone")
    coned_half = (torsion_of("curved, half the pre-bend")
                  - torsion_of("curved, half the pre-bend, no cone"))
    pitched = [_coefficient(by_name["... and no offsets"], k) for k in (5, 6)]
    unpitched = [_coefficient(by_name["... and no pitch"], k) for k in (5, 6)]
    coupled_hz = [by_name["... and no offsets"][0].frequencies_hz[k]
                  for k in _by_name(by_name["... and no offsets"][0])[5:7]]
    blade = by_name["curved"][0].blade
    unbent = {name: straightening(case) for name, case in
              (("cone", blade), ("no cone", replace(blade, precone_deg=0.0)))}
    lines += ["", "The centrifugal terms of symblade's energies (docs/theory.md, T_cf and U_pre) "
              "and where each is checked against an independent answer "
              "(tests/test_rotational_stiffening.py unless named):", "",
              "| term | density / Omega^2 (T_cf kinetic, U_pre potential) | check |",
              "|---|---|---|",
              "| tension on the bending slopes | U_pre: N_x theta (theta / 2 + gamma) per "
              "direction | "
              "uniform blade with hub radius and cone against the oracle and Southwell's "
              "quotient; the uncoupled DTU beam against the oracle |",
              "| spin softening (lag; flap through the cone) | T_cf: m v^2 / 2, m w^2 "
              "sin^2(beta) / 2 | the same tests (in the oracle's K_Omega) |",
              "| the steady flap shear and moment of the coned blade on lag and twist (the "
              "tension's moment arm about the deflected axis) | U_pre: -Q_z phi (theta_z / 2 + "
              "gamma_y) + M_y (theta_z' phi - phi' theta_z) / 2 | lag below the uncoupled "
              "beam with a soft torsion, not without cone "
              "(test_the_cones_flap_moment_couples_lag_with_a_soft_torsion); cutting forces: "
              "test_cutting_forces.py |",
              "| propeller moment, of each section at its own pitch (the twisted blade's "
              "tennis-racket term) | T_cf: (I_m,flap - I_m,lag) cos(2 theta) cos^2(beta) "
              "phi^2 / 2 + offset terms | twisted bar against the Rayleigh quotient of its "
              "pitch distribution; "
              "test_symmetries.py::test_propeller_moment_follows_the_pitch |",
              "| the tension's work on the fibres' helices (trapeze term) | U_strain: "
              "Gamma_x0 Ep2 phi'^2 / 2 = N k_A^2 phi'^2 / 2 (the helical fibres' energy about "
              "the steady state, on the deformed-state paths and in the linear element's "
              "pre-stress, sections with pre-twist moments only: **not for these "
              "sections**) | a rotating strip's torsion (test_pretwist.py); its Rayleigh "
              "quotient (below) against HAWCStab2 |", "",
              f"- **First torsion, straight: the tension's work on the fibres' helices "
                  f"(trapeze term) is missing, about {trapeze:+.1f}.** A twist rate phi' "
                  "stretches a fibre at distance |p| from the twist axis by |p|^2 phi'^2 / 2; "
                  "the centrifugal tension working on it stiffens the torsion by "
                  "N k_A^2 phi'^2 / 2 (k_A the E-weighted polar radius of gyration about the "
                  "shear centre): the cubic part of the helical fibres' energy "
                  "(symblade.theory.beam_energies (B2)), which the deformed-state paths and "
                  "the linear element's pre-stress carry where the sections give pre-twist "
                  "moments, and the DTU's HAWC2 st gives "
                  "none. Its Rayleigh quotient on the straightened blade's torsion mode "
                  f"(`dtu_stiffening.tension_twist_quotient`, an upper estimate) is "
                  f"{trapeze:+.2f}, HAWCStab2's coefficient less symblade's straightened one "
                  f"{reference[torsion] - straight_torsion:+.2f}: HAWCStab2 models the term, "
                  "symblade on these sections does not (+0.09 % of the torsion frequency at "
                  "10 rpm). The paper's symmetric blades I and II carry it (the rectangle's "
                  "stiffness moments; +1.0 % on the first torsion at 6 Hz, which GYRBLAD and "
                  "SIMPACK leave out: docs/validation.md, Table 8), its offset blades III and "
                  "IV do not (no stiffness moments, as in GYRBLAD's model).",
              "- **First torsion, curved: a fall with the pre-bend.** The straight blade on "
              "either path (linear element, or `equilibrium=\"deformed\"`) keeps its torsion "
              "within 0.01 % from 0 to 10 rpm; the curved blade loses "
              f"{flat:+.2f} (no cone) and {flat_half:+.2f} with half the pre-bend "
              f"(about a quarter: the pre-bend's own centrifugal moment times the axis' "
              f"curvature), and the cone adds {coned:+.2f}, with half the pre-bend "
              f"{coned_half:+.2f} (about half: the cone's "
              "flap moment times the curvature). HAWCStab2 shows no such fall beyond the "
              "trapeze term. Most of the fall is the steady deflection straightening the axis: "
              "at rest the pre-bend stiffens the torsion (the curvature couples twist and "
              "bending), and at 10 rpm the centrifugal load takes "
              f"{100 * unbent['cone']['share']:.0f} % of the tip's pre-bend away "
              f"({100 * unbent['no cone']['share']:.0f} % without cone); the blade at rest "
              "with its pre-bend scaled down by as much has its torsion "
              f"{unbent['cone']['straightened'] * 1000:+.1f} mHz "
              f"({unbent['no cone']['straightened'] * 1000:+.1f}) from the curved blade's, "
              f"against {unbent['cone']['rotating'] * 1000:+.1f} mHz "
              f"({unbent['no cone']['rotating'] * 1000:+.1f}) with rotation. HAWCStab2, "
              "linearised about its deflected blade as well and with the curved blade's "
              "torsion at rest (+0.07 %), would lose as much unless it straightens less or "
              "stiffens the torsion by a term symblade lacks beyond the trapeze term; which "
              "of the two "
              "is not settled here. The 2nd and 3rd lag modes carry the same pre-bend-dependent "
              f"part the other way: 2nd lag {_coefficient(by_name['curved'], 3):.2f} on the "
              f"curved blade, {_coefficient(by_name['curved, half the pre-bend, no cone'], 3):.2f}"
              f" with half its pre-bend and no cone, {_coefficient(by_name['straightened'], 3):.2f}"
              f" straightened, HAWCStab2 {reference[3]:.2f}.",
              "- **The flap modes' gap is not the cause of a symblade error:** the uncoupled "
              "row is the beam of tests/rotating_beam_oracle.py, which symblade's linear "
              "element reproduces (tests/test_rotational_stiffening.py, also on a uniform "
              "blade with hub radius and cone against Southwell's quotient); the mesh, hub "
              "radius and cone enter both alike. From the uncoupled row up: the pitch couples "
              f"the 3rd lag and the 4th flap ({coupled_hz[0]:.2f} and {coupled_hz[1]:.2f} Hz) "
              f"and moves stiffening from the flap to the lag mode ({unpitched[1]:.2f} -> "
              f"{pitched[1]:.2f} and {unpitched[0]:.2f} -> {pitched[0]:.2f}); the offsets "
              "change little; transverse shear lowers the higher modes' coefficients (5th "
              "flap by a few percent); the curved axis moves the flap modes' by a few percent "
              "either way. HAWCStab2's coefficients lie above the uncoupled beam's from the 2nd "
              "flap on. HAWC2's discretisation explains a small part: in the oracle "
              "(test_hawc2s_26_elements_move_the_uncoupled_coefficients_by_a_few_percent) "
              "its 26 elements with constant properties, one two-node element each and the "
              "element-mean axial force such an element carries, raise the 1st to 5th flap "
              "coefficients by +1.5 / +4.2 / +5.8 / +5.7 / +3.1 % (the element-mean tension "
              "alone +1.3 % on the 1st, +2 to +5 % on the others), against HAWCStab2's "
              f"{excess.min():+.0f} to {excess.max():+.0f} % over symblade's curved blade on "
              "the 2nd to 5th.",
              "- **An independent computation stiffens as symblade does.** CASEStab on HAWC2's "
              "own 26 elements of this model (the section above) has the flap coefficients "
              f"{' / '.join(f'{c:.2f}' for c in casestab[[0, 2, 4, 6, 8]])}, within 8 % of "
              "symblade's (test_the_curved_blade_stiffens_as_casestab_on_hawc2s_elements_"
              "not_as_hawcstab2), and its torsion falls with rotation too "
              f"({casestab[7]:.2f}; without the cone "
              f"{stiffening_coefficients(*CASESTAB_NO_CONE_TORSION_HZ, ROTOR_SPEED_HZ):.2f}, "
              f"against symblade's {_coefficient(by_name['curved'], torsion):.2f} and "
              f"{_coefficient(by_name['curved, no cone'], torsion):.2f}: the same fall with "
              "the pre-bend and the cone). What lifts "
              "HAWCStab2's flap coefficients and its torsion above both is in neither "
              "beam model nor in HAWC2's discretisation of the properties, the mesh or the "
              "tension; it is not identified here (HAWCStab2's source is not public).", ""]
    return lines


def _coefficient(run, mode_name_index):
    """The stiffening coefficient of HAWCStab2's mode ``mode_name_index`` in the run ``run``
    ((at rest, rotating) or (name, at rest, rotating))."""
    at_rest, rotating = run[-2:]
    k = _by_name(at_rest)[mode_name_index]
    return float(stiffening_coefficients(at_rest.frequencies_hz[k], rotating.frequencies_hz[k],
                                         ROTOR_SPEED_HZ))
