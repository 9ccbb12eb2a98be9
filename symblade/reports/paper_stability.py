"""The paper's question: is the offset blade aeroelastically stable, and where does it flutter?

The paper's 8 m blade (symblade.princeton_blade, cases I-IV) given a simple aerodynamic
section: a thin airfoil of the blade's own chord (0.20 m, the rectangle's width), lift slope
2 pi, a profile drag coefficient of 0.01 (``PROFILE_DRAG``: without it the lag modes have no
aerodynamic damping but the lift's, which can be slightly negative) and no moment about A, the
aerodynamic centre A a quarter chord ahead of the pitch axis B (the mid-chord of the
rectangle); linearised about the undeformed blade (symblade.aeroelastic_solve with
``steady_state=None``), in two axial flows (``FLOWS``): hover without inflow and a climb of
5 m/s (the rotor's axial flow ``flow_speed = -5 m/s``).  The flow is incompressible: the tip
Mach number (``SPEED_OF_SOUND``) is listed beside each crossing.

* ``case_boundaries``: per case and flow the tracked branches against rotor speed (the
  aeroelastic Campbell diagram: damped frequency and damping ratio) with the first flutter
  crossing (symblade.flutter_boundary with ``rotor_speeds_hz``) and the first divergence
  (symblade.divergence_boundary, on the same solves);
* ``mass_balance``: case I's section (B = S = N at the mid-chord) with its centre of gravity
  moved along the chord from ahead of A to aft of B, and the flutter rotor speed of each in
  hover: the classic mass-balance result, the boundary falling as the centre of gravity moves
  aft and no flutter in the range with it well ahead of A.

``symblade stability`` (symblade.cli) writes the markdown, the CSV of every sweep and the
figures.
"""
from __future__ import annotations

import dataclasses
import time
from pathlib import Path

import numpy as np

CASES = ("I", "II", "III", "IV")
# the rotor's axial flow [m/s] (symblade.aeroelastic_solve's flow_speed: negative is a climb)
CLIMB_SPEED = 5.0
FLOWS = {"hover": 0.0, f"climb {CLIMB_SPEED:g} m/s": -CLIMB_SPEED}
FIRST_SPEED_HZ, LAST_SPEED_HZ, N_SPEEDS = 1.0, 16.0, 16
ROTOR_SPEEDS_HZ = tuple(float(v) for v in np.linspace(FIRST_SPEED_HZ, LAST_SPEED_HZ, N_SPEEDS))
PROFILE_DRAG = 0.01
SPEED_OF_SOUND = 340.3  # m/s, the standard atmosphere at sea level (15 deg C)
# centre-of-gravity offsets of the mass-balance sweep, in chords toward the leading edge from
# B (A at +0.25)
GRAVITY_OFFSETS_CHORD = (0.375, 0.25, 0.125, 0.0, -0.125, -0.25)
N_ELEMENTS = 16
N_MODES = 8
TOLERANCE_HZ = 0.01


def paper_aerodynamics():
    """The thin airfoil of the paper blade's chord, A a quarter chord ahead of B, the drag
    coefficient PROFILE_DRAG."""
    from ..aero.sections import Aerodynamics
    from ..fem.blade import PRINCETON

    chord = PRINCETON["chord"]
    return Aerodynamics.thin_airfoil(chord, aerodynamic_center=(chord / 4.0, 0.0),
                                     drag=PROFILE_DRAG)


def _memoised(solver):
    """The solver with its results kept by (rotor speed, flow speed, air density): the
    divergence search of a blade reuses the flutter search's sweep."""
    if solver is None:
        from ..analysis.aeroelastic import aeroelastic_solve as solver
    kept = {}

    def solve(blade, aerodynamics, rotor_speed_hz=0.0, flow_speed=0.0, air_density=1.225,
              **options):
        key = (float(rotor_speed_hz), float(flow_speed), float(air_density))
        if key not in kept:
            kept[key] = solver(blade, aerodynamics, rotor_speed_hz=rotor_speed_hz,
                               flow_speed=flow_speed, air_density=air_density, **options)
        return kept[key]

    return solve


def _sweep_options(rotor_speeds_hz, air_density, n_elements, n_modes, unsteady, tolerance):
    return dict(rotor_speeds_hz=np.asarray(rotor_speeds_hz, dtype=float),
                air_density=air_density, n_elements=n_elements, n_modes=n_modes,
                unsteady=unsteady, tolerance=tolerance)


def case_boundaries(cases=CASES, rotor_speeds_hz=ROTOR_SPEEDS_HZ, flows=None,
                    n_elements: int = N_ELEMENTS, n_modes: int = N_MODES,
                    unsteady: str = "finite-state", air_density=1.225, tolerance=TOLERANCE_HZ,
                    solver=None, progress=None) -> dict:
    """(case, flow name) -> (flutter, divergence) symblade.StabilityBoundary against rotor
    speed [Hz]; ``flows``: name -> the rotor's axial flow [m/s] (default ``FLOWS``);
    ``solver``: the eigen-solve (default symblade.aeroelastic_solve); ``progress``: an object
    with ``update()``, called once per case and flow."""
    from ..analysis.flutter import divergence_boundary, flutter_boundary
    from ..fem.blade import princeton_blade

    aerodynamics = paper_aerodynamics()
    options = _sweep_options(rotor_speeds_hz, air_density, n_elements, n_modes, unsteady,
                             tolerance)
    found = {}
    for case in cases:
        blade = princeton_blade(case)
        for name, flow_speed in (FLOWS if flows is None else flows).items():
            solve = _memoised(solver)
            found[case, name] = tuple(
                search(blade, aerodynamics, flow_speed=flow_speed, solver=solve, **options)
                for search in (flutter_boundary, divergence_boundary))
            if progress is not None:
                progress.update()
    return found


def mass_balance(gravity_offsets=None, rotor_speeds_hz=ROTOR_SPEEDS_HZ, flow_speed=0.0,
                 n_elements: int = N_ELEMENTS, n_modes: int = N_MODES,
                 unsteady: str = "finite-state", air_density=1.225, tolerance=TOLERANCE_HZ,
                 solver=None, progress=None) -> list:
    """[(eta_M [m], flutter StabilityBoundary)]: case I's section with its centre of gravity at
    eta_M (toward the leading edge positive, from B; A at +c/4; default
    ``GRAVITY_OFFSETS_CHORD`` chords), the flutter crossing against rotor speed [Hz] at the
    axial flow ``flow_speed`` [m/s]."""
    from ..analysis.flutter import flutter_boundary
    from ..fem.blade import PRINCETON, princeton_blade

    if gravity_offsets is None:
        gravity_offsets = np.asarray(GRAVITY_OFFSETS_CHORD) * PRINCETON["chord"]
    aerodynamics = paper_aerodynamics()
    blade = princeton_blade("I")
    options = _sweep_options(rotor_speeds_hz, air_density, n_elements, n_modes, unsteady,
                             tolerance)
    rows = []
    for offset in gravity_offsets:
        section = dataclasses.replace(blade.section, center_of_gravity=(float(offset), 0.0))
        moved = dataclasses.replace(blade, section=section)
        rows.append((float(offset), flutter_boundary(moved, aerodynamics, flow_speed=flow_speed,
                                                     solver=_memoised(solver), **options)))
        if progress is not None:
            progress.update()
    return rows


def tip_mach(rotor_speed_hz: float) -> float:
    """The paper blade's tip speed 2 pi n L over SPEED_OF_SOUND."""
    from ..fem.blade import PRINCETON

    return 2 * np.pi * rotor_speed_hz * PRINCETON["length"] / SPEED_OF_SOUND


def _crossing(boundary) -> str:
    if not boundary.found:
        return f"none ({boundary.reason})"
    text = (f"{boundary.rotor_speed_hz:.4g} Hz ({60 * boundary.rotor_speed_hz:.0f} rpm, tip "
            f"Mach {tip_mach(boundary.rotor_speed_hz):.2f})")
    if boundary.kind == "flutter":
        text += f", {boundary.frequency_hz:.4g} Hz, {boundary.label}"
        if boundary.branch is not None:  # (a tracked branch)
            lowest = np.nanmin(boundary.damping_ratios[:, boundary.branch])
            text += f", its damping down to {100 * lowest:+.3g} % over the sweep"
        return text + (f" ({boundary.reason})" if boundary.reason else "")
    return f"{text}, {boundary.label}"


def _least_damped(boundary) -> str:
    """The branches' smallest damping ratio over the sweep, the least damped three."""
    ratios = np.where(np.isfinite(boundary.damping_ratios), boundary.damping_ratios, np.inf)
    lowest = ratios.min(axis=0)
    where = boundary.parameter[ratios.argmin(axis=0)]
    order = np.argsort(lowest, kind="stable")[:3]
    return "; ".join(f"{boundary.labels[j]} {100 * lowest[j]:+.2f} % at {where[j]:.3g} Hz"
                     for j in order)


def file_name(case: str, flow: str) -> str:
    """The stem of a case's sweep files: ``campbell-I-hover``, ``campbell-III-climb-10-m-s``."""
    return f"campbell-{case}-" + "-".join(flow.replace("/", " ").split())


def stability_markdown(boundaries: dict, balance: list, settings: str = "",
                       figures=()) -> str:
    """The report: the boundaries of ``case_boundaries`` and ``mass_balance``, the run's
    ``settings`` (a sentence) and the ``figures`` (paths relative to the page)."""
    from ..fem.blade import PRINCETON

    chord = PRINCETON["chord"]
    lines = ["# The paper's blade: aeroelastic stability in hover and axial flow", "",
             "Written by `symblade stability` (symblade.reports.paper_stability); do not edit "
             f"by hand.  Thin airfoil of the blade's {chord} m chord, lift slope 2 pi, drag "
             f"coefficient {PROFILE_DRAG}, no moment about A, A a quarter chord ahead of B (the "
             "mid-chord); incompressible strips (the tip Mach number, at "
             f"{SPEED_OF_SOUND} m/s, beside each crossing), no induced velocity; linearised "
             "about the undeformed, centrifugally pre-stressed blade, without structural "
             "damping (the paper's blade has none).", ""]
    if settings:
        lines += [settings, ""]
    lines += ["## Cases I-IV against rotor speed", "",
              "The first crossing of zero damping (flutter: its damped frequency and the "
              "branch, named at the sweep's first speed) and the first real eigenvalue through "
              "zero (divergence); the least damped branches over the sweep.", "",
              "| case | flow | flutter (rotor speed, frequency, branch, its least damping) | "
              "divergence | "
              "least damped branches |", "|---|---|---|---|---|"]
    for (case, flow), (flutter, divergence) in boundaries.items():
        lines.append(f"| {case} | {flow} | {_crossing(flutter)} | {_crossing(divergence)} | "
                     f"{_least_damped(flutter)} |")
    lines += ["", "## Mass balance: case I with the centre of gravity moved along the chord", "",
              f"Case I's section (shear centre, neutral axis and B at the mid-chord) with its "
              f"centre of gravity at eta_M (toward the leading edge; A at eta = {chord / 4:.3f} "
              "m), in hover.", "",
              "| eta_M [m] | (eta_M - eta_A) / c | flutter (rotor speed, frequency, branch, its "
              "least damping) |",
              "|---:|---:|---|"]
    for offset, boundary in balance:
        lines.append(f"| {offset:.4f} | {(offset - chord / 4) / chord:+.3f} | "
                     f"{_crossing(boundary)} |")
    if figures:
        lines += ["", "## Figures", ""]
        lines += [f"![{Path(figure).stem}]({figure})" for figure in figures]
    return "\n".join(lines) + "\n"


def plot_mass_balance(balance, rotor_speeds_hz):
    """The flutter rotor speed [Hz] against (eta_M - eta_A) / c; an offset without flutter in
    the range drawn as an open marker at the range's end."""
    import matplotlib.pyplot as plt

    from ..fem.blade import PRINCETON

    chord = PRINCETON["chord"]
    figure, axes = plt.subplots(figsize=(6.5, 4.2))
    found = [((o - chord / 4) / chord, b.rotor_speed_hz) for o, b in balance if b.found]
    missing = [(o - chord / 4) / chord for o, b in balance if not b.found]
    if found:
        axes.plot(*zip(*found), "o-", color="C0", label="flutter boundary")
    if missing:
        top = float(np.max(rotor_speeds_hz))
        axes.plot(missing, [top] * len(missing), "^", color="C2", markerfacecolor="none",
                  markersize=9, label=f"no flutter up to {top:.3g} Hz")
    axes.axvline(0.0, color="black", linewidth=0.8, linestyle="--")
    axes.annotate("CG at A", (0.0, 0.0), xycoords=("data", "axes fraction"),
                  xytext=(4, 6), textcoords="offset points", fontsize=8)
    axes.set_xlabel("centre of gravity ahead of A, (eta_M - eta_A) / c")
    axes.set_ylabel("flutter rotor speed [Hz]")
    axes.set_title("case I in hover: mass balance")
    axes.grid(alpha=0.3)
    axes.legend(fontsize=8)
    return figure


def write(out, cases=CASES, rotor_speeds_hz=ROTOR_SPEEDS_HZ, flows=None, gravity_offsets=None,
          n_elements: int = N_ELEMENTS, n_modes: int = N_MODES, unsteady: str = "finite-state",
          tolerance=TOLERANCE_HZ, figures: bool = True, progress=None, solver=None) -> tuple:
    """Solve, and write into the directory ``out``: ``paper-stability.md``, one CSV per case
    and flow (``StabilityBoundary.to_csv``) and the figures; ``tolerance`` [Hz] the width each
    crossing's bracket is refined to.  Returns (markdown, seconds)."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    boundaries = case_boundaries(cases, rotor_speeds_hz, flows, n_elements, n_modes, unsteady,
                                 tolerance=tolerance, solver=solver, progress=progress)
    balance = mass_balance(gravity_offsets, rotor_speeds_hz, n_elements=n_elements,
                           n_modes=n_modes, unsteady=unsteady, tolerance=tolerance,
                           solver=solver, progress=progress)
    seconds = time.perf_counter() - start
    written = []
    for (case, flow), (flutter, _) in boundaries.items():
        flutter.to_csv(out / f"{file_name(case, flow)}.csv")
    if figures:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        for (case, flow), (flutter, _) in boundaries.items():
            figure = flutter.plot(title=f"case {case}, {flow}: aeroelastic Campbell diagram")
            name = f"{file_name(case, flow)}.png"
            figure.savefig(out / name, dpi=110)
            plt.close(figure)
            written.append(name)
        figure = plot_mass_balance(balance, rotor_speeds_hz)
        figure.savefig(out / "mass-balance.png", dpi=110)
        plt.close(figure)
        written.append("mass-balance.png")
    speeds = np.asarray(rotor_speeds_hz, dtype=float)
    settings = (f"Settings: {n_elements} elements, {n_modes} tracked branches, the {unsteady} "
                f"aerodynamics, rotor speeds {speeds[0]:.4g} to {speeds[-1]:.4g} Hz in "
                f"{speeds.size} steps, each crossing refined to {tolerance:g} Hz; air density "
                f"1.225 kg/m^3.  Solved in {seconds:.0f} s.")
    markdown = stability_markdown(boundaries, balance, settings, written)
    (out / "paper-stability.md").write_text(markdown)
    return markdown, seconds
