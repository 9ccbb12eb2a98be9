"""The DTU 10 MW rotor's aeroelastic steady state at the operating points of its operation file
against HAWCStab2's (hs2.pwr), the paper's blade in hover, and the modes about those steady
states: the tables of docs/aerodynamics.md.

``python -m symblade.reports.operating [docs/aerodynamics.md]`` rewrites the tables between the
markers OPERATING_BEGIN and OPERATING_END, HOVER_BEGIN and HOVER_END, MODES_BEGIN and MODES_END,
HOVER_MODES_BEGIN and HOVER_MODES_END of that file (prints them without an argument).
"""
from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

from ..analysis.rotor import rotor_steady_state
from ..io.hawc2_htc import read_hawc2_htc
from ..io.shipped import data_path

HTC = "DTU_10MW_RWT.htc"
HAWCSTAB2 = "HAWCStab2_hs2.pwr"
OPERATING_BEGIN = "<!-- operating table: python -m symblade.reports.operating -->"
OPERATING_END = "<!-- end of the operating table -->"
HOVER_BEGIN = "<!-- hover table: python -m symblade.reports.operating -->"
HOVER_END = "<!-- end of the hover table -->"
MODES_BEGIN = "<!-- operating modes table: python -m symblade.reports.operating -->"
MODES_END = "<!-- end of the operating modes table -->"
HOVER_MODES_BEGIN = "<!-- hover modes table: python -m symblade.reports.operating -->"
HOVER_MODES_END = "<!-- end of the hover modes table -->"
SWEEP_MODES_BEGIN = "<!-- modes across operation.dat: python -m symblade.reports.operating -->"
SWEEP_MODES_END = "<!-- end of the modes across operation.dat -->"
RATED_WIND = 11.0  # the operating point of the modes table [m/s]
# the paper's blade in hover: 4 blades at 3 Hz (150 m/s at the tip), every section at 8 deg
# collective (its own pitch plus the blade's: cases II and IV are then I and III), a thin
# airfoil of the blade's chord with A a quarter chord ahead of B
HOVER_BLADES, HOVER_SPEED_HZ, HOVER_COLLECTIVE_DEG = 4, 3.0, 8.0


def hawcstab2_power_curve() -> np.ndarray:
    """(n, 13): the first 13 columns of HAWCStab2's hs2.pwr: wind speed [m/s], power [kW],
    thrust [kN], Cp, Ct, pitch torque [N m], flap and edge moments [kN m], pitch [deg], rotor
    speed [rpm], tip x, y, z [m]."""
    return np.loadtxt(data_path(HAWCSTAB2), comments="#")[:, :13]


def undeformed_tip_y(axis) -> float:
    """The undeformed tip's HAWC2 y (flapwise, downwind) in the coned hub frame [m]: the
    c2_def tip (pre-bend) and the hub's length turned by the cone about the hub's x."""
    cone = math.radians(axis.cone_deg or 0.0)
    y, z = axis.sections[-1, 1], axis.sections[-1, 2] + (axis.hub_radius or 0.0)
    return float(y * math.cos(cone) - z * math.sin(cone))


def operating_points(n_elements: int = 64):
    """A pandas DataFrame per operating point of operation.dat: symblade's power, thrust, tip
    displacement and iterations next to HAWCStab2's power, thrust and flapwise tip deflection
    (its tip y less the undeformed tip's, ``undeformed_tip_y``)."""
    import pandas as pd

    axis = read_hawc2_htc(data_path(HTC))
    blade, aerodynamics = axis.blade(), axis.aerodynamics()
    reference = {round(row[0], 6): row for row in hawcstab2_power_curve()}
    tip_y0 = undeformed_tip_y(axis)
    rows = []
    for wind, pitch, rpm in axis.operation():
        state = rotor_steady_state(blade, aerodynamics, rpm / 60.0, wind_speed=wind,
                                   pitch_deg=pitch, n_elements=n_elements)
        hs2 = reference.get(round(wind, 6))
        rows.append(dict(
            wind_speed=wind, pitch_deg=pitch, rotor_speed_rpm=rpm,
            power_kw=state.power_w / 1e3, thrust_kn=state.thrust_n / 1e3,
            tip_flap_m=state.tip_displacement[2], tip_lag_m=state.tip_displacement[1],
            tip_twist_deg=math.degrees(state.equilibrium.rotations[-1, 0]),
            coupling_iterations=state.coupling_iterations,
            hawcstab2_power_kw=np.nan if hs2 is None else hs2[1],
            hawcstab2_thrust_kn=np.nan if hs2 is None else hs2[2],
            hawcstab2_tip_flap_m=np.nan if hs2 is None else hs2[11] - tip_y0))
    return pd.DataFrame(rows)


def operating_markdown(table) -> list:
    """The table's lines (markdown)."""
    def pct(a, b):
        return f"{100.0 * (a - b) / b:+.1f} %"

    lines = ["| wind [m/s] | pitch [deg] | rotor [rpm] | power [kW] | HAWCStab2 | diff. | "
             "thrust [kN] | HAWCStab2 | diff. | tip flap [m] | HAWCStab2 | tip lag [m] | "
             "tip twist [deg] | iterations |",
             "|" + "---|" * 14]
    for row in table.itertuples():
        lines.append(
            f"| {row.wind_speed:g} | {row.pitch_deg:.2f} | {row.rotor_speed_rpm:.2f} | "
            f"{row.power_kw:.0f} | {row.hawcstab2_power_kw:.0f} | "
            f"{pct(row.power_kw, row.hawcstab2_power_kw)} | {row.thrust_kn:.1f} | "
            f"{row.hawcstab2_thrust_kn:.1f} | {pct(row.thrust_kn, row.hawcstab2_thrust_kn)} | "
            f"{row.tip_flap_m:.3f} | {row.hawcstab2_tip_flap_m:.3f} | {row.tip_lag_m:.3f} | "
            f"{row.tip_twist_deg:.2f} | {row.coupling_iterations} |")
    return lines


def hover_markdown(n_elements: int = 64) -> list:
    """The paper's blades I (symmetric) and III (offsets) in hover (HOVER_*): thrust, power,
    the tip's displacement and twist against the same blade's static deflection in vacuum at
    the same rotor speed."""
    from ..aero.sections import Aerodynamics
    from ..analysis.statics import static_equilibrium
    from ..fem.blade import PRINCETON, princeton_blade

    chord = PRINCETON["chord"]
    aerodynamics = Aerodynamics.thin_airfoil(chord, aerodynamic_center=(chord / 4.0, 0.0),
                                             n_blades=HOVER_BLADES)
    lines = ["| case | thrust [N] | power [kW] | tip x, y, z in hover [mm] | in vacuum [mm] | "
             "tip twist in hover [deg] | in vacuum [deg] |", "|" + "---|" * 7]
    for case in ("I", "III"):
        blade = princeton_blade(case)
        pitch = blade.section.pitch_deg - HOVER_COLLECTIVE_DEG  # toward feather positive
        hover = rotor_steady_state(blade, aerodynamics, HOVER_SPEED_HZ, pitch_deg=pitch,
                                   n_elements=n_elements)
        vacuum = static_equilibrium(hover.blade, HOVER_SPEED_HZ, n_elements=n_elements)

        def tip(displacement):
            return ", ".join(f"{1e3 * v:.1f}" for v in displacement)

        lines.append(f"| {case} | {hover.thrust_n:.0f} | {-hover.power_w / 1e3:.1f} | "
                     f"{tip(hover.tip_displacement)} | {tip(vacuum.displacements[-1])} | "
                     f"{math.degrees(hover.equilibrium.rotations[-1, 0]):.3f} | "
                     f"{math.degrees(vacuum.rotations[-1, 0]):.3f} |")
    return lines


def _pct(a, b) -> str:
    return f"{100.0 * (a - b) / b:+.2f} %"


def rated_modes_markdown(n_elements: int = 64, n_modes: int = 10) -> list:
    """The DTU 10 MW blade's modes at RATED_WIND: at standstill (0 rpm, no loads), in vacuum
    at the rotor speed, and about the aeroelastic steady state with the loads dead, following
    the sections (symblade.solve's) and quasi-steady (symblade.analysis.aeroelastic_modes
    .LOAD_MODELS); the changes of the follower model against standstill and vacuum; the
    damping ratios at standstill and in operation.  Labels: the vacuum solve's."""
    from ..analysis import aeroelastic_modes, deformed_modes
    from ..analysis.modal import solve

    axis = read_hawc2_htc(data_path(HTC))
    blade, aerodynamics = axis.blade(), axis.aerodynamics()
    wind, pitch, rpm = next(row for row in axis.operation() if row[0] == RATED_WIND)
    state = rotor_steady_state(blade, aerodynamics, rpm / 60.0, wind_speed=wind,
                               pitch_deg=pitch, n_elements=n_elements)
    standstill = solve(blade, 0.0, n_elements, n_modes, equilibrium="deformed")
    vacuum = solve(state.blade, rpm / 60.0, n_elements, n_modes, equilibrium="deformed")
    loaded = {}
    for model in aeroelastic_modes.LOAD_MODELS:
        system, stiffness = aeroelastic_modes.system_about(state, load_model=model)
        loaded[model] = deformed_modes.modal_result(state.blade, rpm / 60.0, n_modes, "auto",
                                                    system, stiffness=stiffness)
    lines = ["| mode | standstill [Hz] | vacuum [Hz] | dead loads [Hz] | follower [Hz] | "
             "quasi-steady [Hz] | follower vs standstill | follower vs vacuum | "
             "zeta standstill | zeta operating |", "|" + "---|" * 10]
    for k in range(n_modes):
        follower = loaded["follower"].frequencies_hz[k]
        lines.append(
            f"| {vacuum.labels[k]} | {standstill.frequencies_hz[k]:.4f} | "
            f"{vacuum.frequencies_hz[k]:.4f} | {loaded['dead'].frequencies_hz[k]:.4f} | "
            f"{follower:.4f} | {loaded['quasi-steady'].frequencies_hz[k]:.4f} | "
            f"{_pct(follower, standstill.frequencies_hz[k])} | "
            f"{_pct(follower, vacuum.frequencies_hz[k])} | "
            f"{100 * standstill.damping_ratios[k]:.3f} % | "
            f"{100 * loaded['follower'].damping_ratios[k]:.3f} % |")
    return lines


def hover_modes_markdown(n_elements: int = 64, n_modes: int = 18) -> list:
    """The paper's blades I and III: the 18 frequencies about the hover steady state (HOVER_*,
    symblade.solve(..., steady_state=)) against the same pitched blade in vacuum at the same
    speed."""
    from ..aero.sections import Aerodynamics
    from ..analysis.modal import solve
    from ..fem.blade import PRINCETON, princeton_blade

    chord = PRINCETON["chord"]
    aerodynamics = Aerodynamics.thin_airfoil(chord, aerodynamic_center=(chord / 4.0, 0.0),
                                             n_blades=HOVER_BLADES)
    results = {}
    for case in ("I", "III"):
        blade = princeton_blade(case)
        pitch = blade.section.pitch_deg - HOVER_COLLECTIVE_DEG
        hover = rotor_steady_state(blade, aerodynamics, HOVER_SPEED_HZ, pitch_deg=pitch,
                                   n_elements=n_elements)
        results[case] = (
            solve(hover.blade, HOVER_SPEED_HZ, n_elements, n_modes, equilibrium="deformed"),
            solve(blade, HOVER_SPEED_HZ, n_elements, n_modes, steady_state=hover))
    lines = ["| mode | I: vacuum [Hz] | I: hover [Hz] | change | III: vacuum [Hz] | "
             "III: hover [Hz] | change |", "|" + "---|" * 7]
    for k in range(n_modes):
        cells = []
        for case in ("I", "III"):
            vacuum, hover = results[case]
            cells += [f"{vacuum.frequencies_hz[k]:.3f} ({vacuum.labels[k]})",
                      f"{hover.frequencies_hz[k]:.3f}",
                      _pct(hover.frequencies_hz[k], vacuum.frequencies_hz[k])]
        lines.append(f"| {k + 1} | " + " | ".join(cells) + " |")
    return lines


def operating_modes_markdown(n_elements: int = 64, n_modes: int = 10) -> list:
    """The DTU 10 MW blade's modes about the aeroelastic steady state at every point of
    operation.dat (symblade.analysis.operating.operating_sweep): per wind speed each mode's
    damped frequency [Hz] and damping ratio [%] (structural damping from the htc's
    damping_posdef; no aerodynamic damping yet), the label that of the first point."""
    from ..analysis.operating import operating_sweep

    axis = read_hawc2_htc(data_path(HTC))
    points = operating_sweep(axis.blade(), axis.aerodynamics(), axis.operation(),
                             n_elements, n_modes)
    labels = points[0].modes.labels
    lines = ["| wind [m/s] | " + " | ".join(labels) + " |", "|" + "---|" * (n_modes + 1)]
    for point in points:
        cells = [f"{f:.4f} ({100 * zeta:.2f})" for f, zeta in
                 zip(point.modes.frequencies_hz, point.modes.damping_ratios)]
        lines.append(f"| {point.wind_speed:g} | " + " | ".join(cells) + " |")
    return lines


def rewritten(text: str, begin: str, end: str, lines: list) -> str:
    """``text`` with what lies between the markers ``begin`` and ``end`` replaced by ``lines``."""
    start, stop = text.index(begin) + len(begin), text.index(end)
    return text[:start] + "\n" + "\n".join(lines) + "\n" + text[stop:]


def rewrite(path: Path, begin: str, end: str, lines: list) -> None:
    """Replace the text between the markers ``begin`` and ``end`` of ``path`` by ``lines``."""
    path.write_text(rewritten(path.read_text(), begin, end, lines))


def tables() -> tuple:
    """((begin marker, end marker, the table's lines), ...) of docs/aerodynamics.md."""
    return ((OPERATING_BEGIN, OPERATING_END, operating_markdown(operating_points())),
            (HOVER_BEGIN, HOVER_END, hover_markdown()),
            (MODES_BEGIN, MODES_END, rated_modes_markdown()),
            (HOVER_MODES_BEGIN, HOVER_MODES_END, hover_modes_markdown()),
            (SWEEP_MODES_BEGIN, SWEEP_MODES_END, operating_modes_markdown()))


def main(argv=None) -> None:
    argv = sys.argv[1:] if argv is None else argv
    for begin, end, lines in tables():
        if argv:
            rewrite(Path(argv[0]), begin, end, lines)
        else:
            print("\n".join(lines))


if __name__ == "__main__":
    main()
