"""The rotation's stiffening of the DTU 10 MW blade against HAWCStab2's blade-only modes at 0 and
10 rpm (``blade.cmb``): the coefficient (f^2(Omega) - f^2(0)) / (Omega / 2 pi)^2 per mode, with
the couplings of the blade switched off one at a time (docs/validation-blades.md).

The blades of the experiments, each from the htc file's blade (``read_hawc2_htc(...).blade()``):
the curved blade (geometrically exact element, linearised about the steady state), the same
without its cone, the straightened blade (linear element, twist in the pitch), and from it
``uncoupled(...)``: the sections rigid in shear, without offsets, without pitch; the last row
drops the rotary inertia and Coriolis as well, the uncoupled Euler-Bernoulli beam that
tests/rotating_beam_oracle.py computes independently.
"""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from ..analysis.modal import solve
from ..fem.blade import SectionTable, interpolated_section
from ..io.hawc2_htc import read_hawc2_htc
from ..io.shipped import data_path
from .dtu_hawcstab2 import HAWCSTAB2_NAMES, HTC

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


def tension_twist_quotient(result, mode: int) -> float:
    """The stiffening coefficient [-] that the tension's work on the fibres' helices would add
    to ``mode`` of the straight blade's ``result`` at rest: the Rayleigh quotient

        int N k_A^2 phi'^2 dx / int (I_m,flap + I_m,lag + m |e_MS|^2) phi^2 dx,

    N the centrifugal tension per Omega^2 (hub radius and cone included), k_A^2 =
    (EI_flap + EI_lag) / EA + |e_NS|^2 the E-weighted polar radius of gyration about the shear
    centre, phi the mode's twist (the term of Hodges and Dowell's torsion equation written
    T k_A^2 phi'; symblade's energies leave it out).  The denominator counts only the torsional
    inertia, so the quotient is an upper estimate for a mode that also bends."""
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
    blade = read_hawc2_htc(data_path(HTC)).blade()
    straight = blade.straightened()
    cases = [("curved (the htc blade)", blade, {}),
             ("curved, no cone", replace(blade, precone_deg=0.0), {}),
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
             "label (`symblade.reports.dtu_stiffening`: the rows switch one coupling off after "
             "the other; the last row is the uncoupled Euler-Bernoulli beam, which "
             "tests/rotating_beam_oracle.py reproduces independently). Last column: the first "
             "torsion's change of frequency from 0 to 10 rpm [%].", "",
             f"| blade | {header} | 1T change % |", "|---|" + "---:|" * (len(HAWCSTAB2_NAMES) + 1),
             f"| HAWCStab2 | " + " | ".join(f"{c:.2f}" for c in reference) + " | "
             f"{100 * (rotating_reference[torsion] / at_rest_reference[torsion] - 1):+.2f} |"]
    for name, at_rest, rotating in runs:
        coefficients = stiffening_coefficients(at_rest.frequencies_hz, rotating.frequencies_hz,
                                               ROTOR_SPEED_HZ)
        cells = [f"{coefficients[k]:.2f}" if k is not None else "-" for k in _by_name(at_rest)]
        k = _by_name(at_rest)[torsion]
        change = (f"{100 * (rotating.frequencies_hz[k] / at_rest.frequencies_hz[k] - 1):+.2f}"
                  if k is not None else "-")
        lines.append(f"| {name} | " + " | ".join(cells) + f" | {change} |")
    straight = runs[2][1]
    trapeze = tension_twist_quotient(straight, _by_name(straight)[torsion])
    lines += ["", f"- **The tension's work on the fibres' helices (trapeze term), about "
                  f"+{trapeze:.1f} on the first torsion.** A twist rate phi' stretches a fibre "
                  "at distance |p| from the twist axis by |p|^2 phi'^2 / 2; the centrifugal "
                  "tension working on it stiffens the torsion by N k_A^2 phi'^2 / 2 (k_A the "
                  "E-weighted polar radius of gyration about the shear centre; Hodges and "
                  "Dowell's T k_A^2 phi'). symblade's energies leave it out "
                  "(symblade.theory.energies.strain_energy); its Rayleigh quotient on the "
                  "straightened blade's torsion mode "
                  "(`dtu_stiffening.tension_twist_quotient`, an upper estimate) is "
                  f"{trapeze:+.2f}, HAWCStab2's coefficient less symblade's straightened one "
                  f"{reference[torsion] - _coefficient(runs[2], torsion):+.2f}.",
              "- **Not the cause of the flap modes' gap:** the mesh, the hub radius and cone "
              "(in the oracle and in symblade alike), and the curved axis (curved and "
              "straightened rows within a few percent). The uncoupled row is the oracle's "
              "beam: symblade's linear element reproduces it. From it, the pitch couples the "
              "3rd lag and 4th flap (6.1 and 5.7 Hz) and moves stiffening from one to the "
              "other; transverse shear lowers the higher modes' coefficients. HAWCStab2's "
              "coefficients lie above the uncoupled beam's from the 2nd flap on; that excess "
              "is not explained here.", ""]
    return lines


def _coefficient(run, mode_name_index):
    _, at_rest, rotating = run
    k = _by_name(at_rest)[mode_name_index]
    return float(stiffening_coefficients(at_rest.frequencies_hz[k], rotating.frequencies_hz[k],
                                         ROTOR_SPEED_HZ))
