"""The DTU 10 MW blade's aeroelastic modes about its steady states across operation.dat: the
frequencies and damping ratios of the quasi-steady and the finite-state models
(symblade.aeroelastic_solve(..., steady_state=)), tracked across wind speeds, as the table and
figure of docs/aerodynamics.md.

``python -m symblade.reports.aeroelastic_operating [docs/aerodynamics.md [figure.png]]``
rewrites the table between the markers BEGIN and END of that file and draws the figure
(prints the table without an argument).
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
from scipy.optimize import linear_sum_assignment

from ..analysis.aeroelastic import aeroelastic_solve
from ..analysis.fan import modal_assurance
from ..analysis.rotor import rotor_steady_state
from ..io.hawc2_htc import read_hawc2_htc
from ..io.shipped import data_path
from .operating import HTC, rewrite

BEGIN = "<!-- aeroelastic damping across operation.dat: " \
        "python -m symblade.reports.aeroelastic_operating -->"
END = "<!-- end of the aeroelastic damping across operation.dat -->"
MODELS = ("quasi-steady", "finite-state")
N_ELEMENTS, N_MODES = 64, 10
SPARE_MODES = 2
FIGURE = "docs/figures/aeroelastic_damping_dtu10mw.png"


def track(history: list, n: int) -> np.ndarray:
    """(points, n) the column of each branch at each point: the branches are the first
    point's n lowest modes, followed from point to point among all the point's modes by the
    assignment of least cost 1 - MAC + the eigenvalues' relative distance (the shapes: the
    modes' vectors on the same mesh)."""
    columns = [np.arange(n)]
    for (previous_values, previous_vectors), (values, vectors) in zip(history, history[1:]):
        reference = previous_values[columns[-1]], previous_vectors[:, columns[-1]]
        distance = np.abs(reference[0][:, None] - values[None, :]) / \
            (np.abs(reference[0])[:, None] + np.abs(values)[None, :])
        cost = 1.0 - modal_assurance(reference[1], vectors) + distance
        rows, cols = linear_sum_assignment(cost)
        column = np.empty(n, dtype=int)
        column[rows] = cols
        columns.append(column)
    return np.array(columns)


def aeroelastic_points(n_elements: int = N_ELEMENTS, n_modes: int = N_MODES) -> dict:
    """{"wind": (points,), "labels": the branches' labels at the first point, model:
    (frequencies [Hz], damping ratios) each (points, modes) tracked} for MODELS, at the
    operating points of operation.dat beside the DTU 10 MW htc."""
    axis = read_hawc2_htc(data_path(HTC))
    blade, aerodynamics = axis.blade(), axis.aerodynamics()
    winds, histories, results = [], {m: [] for m in MODELS}, {m: [] for m in MODELS}
    for wind, pitch, rpm in axis.operation():
        state = rotor_steady_state(blade, aerodynamics, rpm / 60.0, wind_speed=wind,
                                   pitch_deg=pitch, n_elements=n_elements)
        winds.append(wind)
        for model in MODELS:
            # spare modes: an overdamped flap mode is two real roots, which must not push a
            # branch out of the solve
            modes = aeroelastic_solve(state.blade, aerodynamics, rpm / 60.0,
                                      n_elements=n_elements, n_modes=n_modes + SPARE_MODES,
                                      unsteady=model, steady_state=state)
            histories[model].append((modes.eigenvalues, modes.vectors))
            results[model].append(modes)
    out = {"wind": np.array(winds), "labels": {}}
    for model in MODELS:
        columns = track(histories[model], n_modes)
        rows = np.arange(len(winds))[:, None]
        frequencies = np.array([m.frequencies_hz for m in results[model]])[rows, columns]
        ratios = np.array([m.damping_ratios for m in results[model]])[rows, columns]
        out[model] = (frequencies, ratios)
        out["labels"][model] = results[model][0].labels[:n_modes]
    return out


def markdown(points: dict) -> list:
    """Per wind speed and mode: damped frequency [Hz] and damping ratio [%], quasi-steady and
    finite-state (the finite-state branches' labels at the first point)."""
    labels = points["labels"]["finite-state"]
    order = [list(points["labels"]["quasi-steady"]).index(label)
             if label in points["labels"]["quasi-steady"] else None for label in labels]
    lines = ["| wind [m/s] | " + " | ".join(labels) + " |", "|" + "---|" * (len(labels) + 1)]
    f_fs, z_fs = points["finite-state"]
    f_qs, z_qs = points["quasi-steady"]
    for i, wind in enumerate(points["wind"]):
        cells = []
        for k, j in enumerate(order):
            cell = f"{f_fs[i, k]:.3f} ({100 * z_fs[i, k]:.1f})"
            if j is not None:
                cell += f" / {f_qs[i, j]:.3f} ({100 * z_qs[i, j]:.1f})"
            cells.append(cell)
        lines.append(f"| {wind:g} | " + " | ".join(cells) + " |")
    return lines


def figure(points: dict, path) -> None:
    """Damped frequency and damping ratio against wind speed, finite-state (lines) and
    quasi-steady (dashed)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 8), sharex=True)
    wind = points["wind"]
    for model, style in (("finite-state", "-o"), ("quasi-steady", "--")):
        frequencies, ratios = points[model]
        for k, label in enumerate(points["labels"][model]):
            colour = f"C{k % 10}"
            extra = {"label": label} if model == "finite-state" else {}
            top.plot(wind, frequencies[:, k], style, color=colour, markersize=3, **extra)
            bottom.plot(wind, 100 * ratios[:, k], style, color=colour, markersize=3)
    top.set_ylabel("damped frequency [Hz]")
    bottom.set_ylabel("damping ratio [%]")
    bottom.set_xlabel("wind speed [m/s]")
    bottom.axhline(0.0, color="k", linewidth=0.5)  # below: unstable
    top.legend(ncol=2, fontsize=8)
    top.set_title("DTU 10 MW blade about its steady states: finite-state (lines), "
                  "quasi-steady (dashed)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None) -> None:
    argv = sys.argv[1:] if argv is None else argv
    points = aeroelastic_points()
    lines = markdown(points)
    if argv:
        rewrite(Path(argv[0]), BEGIN, END, lines)
        figure(points, argv[1] if len(argv) > 1 else FIGURE)
    else:
        print("\n".join(lines))


if __name__ == "__main__":
    main()
