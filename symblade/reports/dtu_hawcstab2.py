"""The DTU 10 MW blade of its HAWC2 model (curved, twisted c2_def axis) against HAWCStab2's
standstill modes, and the experiments that explain the differences left (docs/validation-blades.md,
written by ``symblade blades``).

The blades of the experiments, each one change of the htc file's blade
(``read_hawc2_htc(...).blade()``):

* ``st_radius="arc_length"``: the st file's r taken as the arc length along the axis (HAWC2's
  manual calls r the curved length) instead of the c2_def z;
* ``Blade.straightened``: the axis dropped (no pre-bend, no sweep), the twist moved into the
  sections' pitch, as the straight reading of the st file with the htc's twist;
* ``hawc2_elements``: the properties held constant over each of HAWC2's elements (one between
  consecutive c2_def sections: 26 on this blade, ``node_distribution c2_def``), each element's
  section the mean of symblade's linear sections over it.
"""
from __future__ import annotations

import dataclasses
import warnings
from dataclasses import replace

import numpy as np

from ..analysis.compare import compare_modes
from ..errors import SymbladeWarning
from ..analysis.modal import solve
from ..fem.blade import SectionTable, interpolated_section
from ..io.hawc2 import read_hawc2_st
from ..io.hawc2_amp import read_hawc2_amp
from ..io.hawc2_htc import read_hawc2_htc
from ..io.shipped import data_path

HTC = "DTU_10MW_RWT.htc"
ST = "DTU_10MW_RWT_Blade_st.dat"
AMP = "HAWCStab2_blade_standstill.amp"
N_MODES = 10
# symblade's uniform mesh does not put nodes on the HAWC2 elements' property jumps: a fine mesh
# keeps the error of the jumps inside symblade's elements small
HAWC2_ELEMENTS_MESH = 512


def _mean_section(table, a, b, samples=41):
    """The section whose every field is the mean of the table's linear sections over [a, b]."""
    weights = np.full(samples, 1.0)
    weights[[0, -1]] = 0.5
    weights /= weights.sum()
    sections = [interpolated_section(table, float(x)) for x in np.linspace(a, b, samples)]
    values = {}
    for field in dataclasses.fields(sections[0]):
        first = getattr(sections[0], field.name)
        if first is None:
            values[field.name] = None
        elif isinstance(first, tuple):
            values[field.name] = tuple(float(sum(w * getattr(s, field.name)[j]
                                                 for w, s in zip(weights, sections)))
                                       for j in range(len(first)))
        else:
            values[field.name] = float(sum(w * getattr(s, field.name)
                                           for w, s in zip(weights, sections)))
    return type(sections[0])(**values)


def hawc2_elements(blade, edges):
    """The blade with its properties constant over each element between the arc lengths
    ``edges`` (HAWC2's nodes): the element's mean section, the jumps 1 micrometre wide."""
    gap = 1e-6
    stations, sections = [], []
    for k in range(len(edges) - 1):
        section = _mean_section(blade.section, edges[k], edges[k + 1])
        stations += [edges[k] + (gap if k else 0.0), edges[k + 1]]
        sections += [section, section]
    stations[-1] = blade.length
    return replace(blade, section=SectionTable(tuple(stations), tuple(sections)))


@dataclasses.dataclass(frozen=True)
class Run:
    """One solve of an experiment: its name, mesh, result and comparison with HAWCStab2."""

    name: str
    n_elements: int
    result: object
    comparison: object


def _run(name, blade, n_elements, modes):
    result = solve(blade, 0.0, n_elements, N_MODES + 2)
    return Run(name, n_elements, result, compare_modes(result, modes.radii, modes.shapes))


def experiments(reference_n_elements: int = 64) -> list:
    """The curved blade on 32, 64, 128 elements and the experiments' blades (module docstring)."""
    modes = read_hawc2_amp(data_path(AMP))
    axis = read_hawc2_htc(data_path(HTC))
    blade = replace(axis.blade(), damping=None)  # the structure alone (its damping: below)
    edges = axis.arc_length.copy()
    runs = [_run(f"curved, {n} elements", blade, n, modes) for n in (32, 128)]
    runs.insert(1, _run(f"curved, {reference_n_elements} elements", blade, reference_n_elements,
                        modes))
    with warnings.catch_warnings():  # the set ends short of the arc length: held, as it says
        warnings.simplefilter("ignore", SymbladeWarning)
        along = axis.blade(st_radius="arc_length")
    runs += [_run("st r as arc length", along, reference_n_elements, modes),
             _run("straightened, twist in the pitch", blade.straightened(), reference_n_elements,
                  modes),
             _run("straight st file alone, no twist", read_hawc2_st(data_path(ST)),
                  reference_n_elements, modes),
             _run("HAWC2's 26 elements, mean properties", hawc2_elements(blade, edges),
                  HAWC2_ELEMENTS_MESH, modes)]
    return runs


# HAWCStab2's names of its 10 modes (CASEToolBox's comparison script of these results)
HAWCSTAB2_NAMES = ("1F", "1E", "2F", "2E", "3F", "3E", "4F", "1T", "5F", "4E")


def pct(a, b) -> str:
    """The difference of a from b [%], signed, two decimals."""
    return f"{100 * (a / b - 1):+.2f}"


def dtu_markdown(reference: np.ndarray) -> list:
    """The DTU 10 MW part of docs/validation-blades.md (``reference``: HAWCStab2's frequencies
    [Hz], reference_blade_frequencies.csv)."""
    runs = experiments()
    main = runs[1]
    result, compared = main.result, main.comparison
    axis = read_hawc2_htc(data_path(HTC))
    blade = main.result.blade
    modes = read_hawc2_amp(data_path(AMP))
    from_arc = modes.radii - axis.arc_length[1:]
    lines = ["## DTU 10 MW blade (HAWC2 model: curved c2_def axis, st set 1 1) against HAWCStab2",
             "",
             f"`read_hawc2_htc(data_path(\"{HTC}\")).blade()`: the c2_def axis with its pre-bend "
             f"({axis.prebend:.2f} m at the tip) and twist ({axis.twist_deg[0]:g} to "
             f"{axis.twist_deg[-1]:.2f} deg), arc length {blade.length:.3f} m, "
             f"{len(blade.section.stations)} st stations at the arc lengths where the axis "
             f"reaches their r as its z, hub {blade.hub_radius:g} m, cone "
             f"{-blade.precone_deg:g} deg; clamped, at rest, the geometrically exact element "
             f"linearised about the curved reference, {main.n_elements} elements. HAWCStab2: "
             "its blade-only standstill frequencies (`blade.cmb`) and mode shapes "
             f"(`{AMP}`, read by `read_hawc2_amp`).", "",
             "MAC: `symblade.analysis.compare`, on the elastic centre's motion in the blade "
             "frame at HAWCStab2's 26 radii: *disp.* its lag and flap displacements, *twist* "
             "those and the torsion times the section's polar radius of gyration "
             f"({compared.gyration.min():.1f} to {compared.gyration.max():.1f} m along this "
             "blade); *pair*: HAWCStab2's mode's best match among symblade's "
             f"{N_MODES + 2} modes.", "",
             "| mode | HAWCStab2 | symblade label | HAWCStab2 [Hz] | symblade [Hz] | diff % | "
             "MAC disp. | MAC twist | pair |",
             "|---:|---|---|---:|---:|---:|---:|---:|---:|"]
    for k, ref in enumerate(reference):
        lines.append(f"| {k + 1} | {HAWCSTAB2_NAMES[k]} | {result.labels[k]} | {ref:.4f} | "
                     f"{result.frequencies_hz[k]:.4f} | {pct(result.frequencies_hz[k], ref)} | "
                     f"{compared.mac_displacements[k, k]:.3f} | "
                     f"{compared.mac_with_twist[k, k]:.3f} | {compared.pairing[k] + 1} |")
    lines += ["", "HAWCStab2's radius is the distance along HAWC2's nodes, which sit at the "
                  "sections' elastic centres: the radii are the running sums of the element "
                  "lengths in HAWC2's beam output of this model (3.00002, 6.00003, 7.00026 m, "
                  "...), and lie within "
                  f"{100 * np.abs(from_arc).max():.1f} cm of the c2_def axis' arc length "
                  f"(tip: {modes.radii[-1]:.4f} m, arc length {axis.length:.4f} m, z "
                  f"{axis.sections[-1, 2]:.4f} m); symblade's shapes are taken at those arc "
                  "lengths. The torsion mode moves little in lag and flap, so its displacement "
                  "MAC compares the small bending it drags along; with the twist it matches.", "",
              "### Where the differences come from", "",
              "Frequency differences to HAWCStab2 [%] of each experiment (one change of the "
              "blade above; MAC: the smallest with twist over the 10 modes):", "",
              "| blade | elements | " + " | ".join(HAWCSTAB2_NAMES) + " | min MAC |",
              "|---|---:|" + "---:|" * (N_MODES + 1)]
    for run in runs:
        cells = " | ".join(pct(f, r) for f, r in zip(run.result.frequencies_hz, reference))
        lines.append(f"| {run.name} | {run.n_elements} | {cells} | "
                     f"{run.comparison.diagonal().min():.3f} |")
    coarse, fine = runs[0].result.frequencies_hz[:N_MODES], runs[2].result.frequencies_hz[:N_MODES]
    mesh = 100 * np.abs(coarse / fine - 1).max()
    arc, straight_axis, straight_file, means = runs[3:7]
    first_four = 100 * (result.frequencies_hz[:4] / reference[:4] - 1)
    by_means = 100 * (means.result.frequencies_hz[:N_MODES] / result.frequencies_hz[:N_MODES] - 1)
    by_arc = 100 * (arc.result.frequencies_hz[:N_MODES] / result.frequencies_hz[:N_MODES] - 1)
    curved_shares, straight_shares = (run.result.participation[8] for run in (main, straight_axis))
    lines += ["", f"- **Mesh.** symblade is converged: 32 to 128 elements move no frequency by "
                  f"more than {mesh:.2f} %.",
              f"- **The first four modes, {first_four.min():+.1f} to {first_four.max():+.1f} %: "
              "HAWC2's discretisation of the properties.** HAWC2 (`node_distribution c2_def`) "
              f"makes one Timoshenko element between consecutive c2_def sections, "
              f"{len(axis.arc_length) - 1} here (up to "
              f"{np.diff(axis.arc_length).max():.1f} m long), each with constant properties; "
              f"symblade's properties are linear between the {len(blade.section.stations)} st "
              "stations. Holding symblade's properties at their mean over each HAWC2 element "
              f"moves the first four modes by {by_means[:4].min():+.1f} to "
              f"{by_means[:4].max():+.1f} %, more than their gap. HAWC2's own element properties (its beam output of this model, "
              "HAWC2 12.8, HAWC2_beam_dtu10mw.dat in the CASEToolBox test folder, not shipped) "
              "are not those means: their E I_flap lie 1.8 % below to 1.0 % above the st file's "
              "mean over the element, E I_lag -1.5 to +0.9 %, G J -0.8 to +0.9 %, the mass "
              "-0.25 to +0.26 %, the flap and lag mass inertias up to 4.5 % and 3.3 % below. "
              "Held over HAWC2's elements they bring the first five modes within 0.12 % of "
              "HAWCStab2 (a one-time measurement with that file, docs/reference-axis.md): the "
              "systematic gap of the first four modes is HAWC2's sampling of the st file, not "
              "a difference of the beam models.",
              "- **The st file's r.** HAWC2's element properties agree with the st file sampled "
              "at the c2_def z (the element means of the mass within 0.26 %), not at the arc "
              "length (up to 4.5 % off near the root, where the axis bends most): HAWC2 12.8 "
              "reads r as z, as symblade does. Read as arc lengths the frequencies move by "
              f"{by_arc.min():+.2f} to {by_arc.max():+.2f} % (the properties move up to "
              f"{100 * (blade.length - axis.sections[-1, 2] + axis.sections[0, 2]):.0f} cm "
              "outboard).",
              f"- **The 5th flap, {pct(result.frequencies_hz[8], reference[8])} %.** Its shape "
              f"agrees (MAC {compared.mac_with_twist[8, 8]:.3f}); its frequency falls with the "
              "couplings: the straight, untwisted st blade is "
              f"{pct(straight_file.result.frequencies_hz[8], reference[8])} %, with the twist "
              "(the straightened blade) "
              f"{pct(straight_axis.result.frequencies_hz[8], reference[8])} %, the pre-bend "
              "does the rest: on the curved blade the mode stores "
              f"{100 * curved_shares[3]:.0f} % of its strain energy in elongation and "
              f"{100 * curved_shares[1]:.0f} % in lag (straightened: "
              f"{100 * straight_shares[3]:.0f} % and {100 * straight_shares[1]:.0f} %): the "
              "pre-bend couples it with the axial stretching, as it does the 4th edge mode "
              f"({100 * result.participation[9, 3]:.0f} % elongation). HAWC2's own element "
              "properties take half of the gap.",
              "- **Left open: the torsion mode and the 5th flap, still -0.7 and -0.5 % with "
              "HAWC2's own element properties** (the torsion "
              f"{pct(result.frequencies_hz[7], reference[7])} % with symblade's linear ones). "
              "That emulation keeps symblade's offsets (elastic and shear centre, centre "
              "of gravity) and its smooth axis through the half-chord points, where HAWC2's "
              "elements run straight between nodes at the elastic centres; the torsion and the "
              "pre-bend's coupling are the most sensitive to both. Not tested here.", ""]
    return lines + damping_markdown()


# HAWCStab2's standstill damping ratios [%] of the same model's blade, in the order of
# HAWCSTAB2_NAMES: profhansen/CASEToolBox casetoolbox/casestab/tests/DTU10MW/HAWCStab2_results/
# blade.cmb, the row of rotor speed 0 (its last ten columns)
HAWCSTAB2_STANDSTILL_DAMPING_PERCENT = (0.485120, 0.472599, 1.35813, 1.39908, 2.76924, 3.31124,
                                        4.25579, 0.926866, 6.97389, 4.96726)


def damping_markdown(n_elements: int = 64) -> list:
    """The DTU blade's damping ratios at rest from its htc's damping_posdef against
    HAWCStab2's (docs/validation-blades.md)."""
    axis = read_hawc2_htc(data_path(HTC))
    result = solve(axis.blade(), 0.0, n_elements, len(HAWCSTAB2_NAMES))
    stiffness = axis.damping.stiffness
    lines = ["### Structural damping at rest", "",
             f"The htc's `damping_posdef {' '.join(f'{m:g}' for m in axis.damping.mass)} "
             f"{' '.join(f'{k:g}' for k in stiffness)}` (symblade.Damping.hawc2: Kx chordwise, "
             "Ky flapwise, Kz torsion), the same blade and element as above, solved with the "
             "damping by the sparse state-space solver; HAWCStab2: the damping ratios of its "
             "`blade.cmb` at rest. *beta_eff* = 2 zeta / omega_n, the stiffness-proportional "
             f"coefficient the mode sees (Kx = {stiffness[0]:g}, Ky = {stiffness[1]:g}, "
             f"Kz = {stiffness[2]:g} s).", "",
             "| mode | HAWCStab2 | symblade label | HAWCStab2 zeta [%] | symblade zeta [%] | "
             "diff % | beta_eff [s] | damped [Hz] | natural [Hz] |",
             "|---:|---|---|---:|---:|---:|---:|---:|---:|"]
    for k, name in enumerate(HAWCSTAB2_NAMES):
        zeta = 100 * result.damping_ratios[k]
        reference = HAWCSTAB2_STANDSTILL_DAMPING_PERCENT[k]
        beta = 2 * result.damping_ratios[k] / (2 * np.pi * result.natural_frequencies_hz[k])
        lines.append(f"| {k + 1} | {name} | {result.labels[k]} | {reference:.3f} | {zeta:.3f} | "
                     f"{pct(zeta, reference)} | {beta:.3e} | {result.frequencies_hz[k]:.4f} | "
                     f"{result.natural_frequencies_hz[k]:.4f} |")
    worst = max(range(len(HAWCSTAB2_NAMES)), key=lambda k: abs(
        100 * result.damping_ratios[k] / HAWCSTAB2_STANDSTILL_DAMPING_PERCENT[k] - 1))
    beta = 2 * result.damping_ratios[worst] / (2 * np.pi * result.natural_frequencies_hz[worst])
    lines += ["", "The flap modes see Ky, the edge modes Kx: the coefficients belong to the "
              "bending that deflects the section along the named axis (symblade.fem.damping). "
              "The ratios follow the frequencies' own differences (zeta = beta omega / 2) and "
              f"the couplings of the higher modes. The largest difference is the "
              f"{result.labels[worst]}'s ({pct(100 * result.damping_ratios[worst], HAWCSTAB2_STANDSTILL_DAMPING_PERCENT[worst])} %): "
              f"its beta_eff {beta:.2e} s is Kz's {stiffness[2]:g} s plus what its bending "
              "coupling adds, which HAWCStab2 finds larger; not investigated further.", ""]
    return lines
