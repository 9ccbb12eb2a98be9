"""Text and tables of the fitted ElastoDyn mode shapes (symblade.analysis.elastodyn_shapes):
the BLADE MODE SHAPES section in ElastoDyn's layout, a fit-quality summary, and one CSV per mode
with the tip-normalised shape at the nodes."""
from __future__ import annotations

import csv
from pathlib import Path

from ..io.elastodyn import format_mode_shapes


def mode_shapes_section(fits: dict) -> str:
    """The ElastoDyn BLADE MODE SHAPES section of the fits."""
    return format_mode_shapes({name: fit.coefficients for name, fit in fits.items()})


def quality_lines(fits: dict) -> list:
    """One line per fitted mode: the mode, its frequency and the fit's residuals and MAC."""
    lines = [f"{'shape':<9} {'mode':<8} {'f [Hz]':>9} {'rms resid':>10} {'max resid':>10} "
             f"{'MAC fit':>10} {'other axis at tip':>18}"]
    for name, fit in fits.items():
        lines.append(f"{name:<9} {fit.label:<8} {fit.frequency_hz:9.4f} {fit.rms_residual:10.2e} "
                     f"{fit.max_residual:10.2e} {fit.mac:10.7f} {fit.other[-1]:18.4f}")
    return lines


def write_shape_table(fit, path) -> None:
    """x (span fraction), the tip-normalised shape, the polynomial, the other-axis shape."""
    with open(path, "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(["span_fraction", "shape", "polynomial", "other_axis"])
        for x, shape, poly, other in zip(fit.x, fit.shape, fit.evaluate(fit.x), fit.other):
            writer.writerow([f"{x:.8g}", f"{shape:.10g}", f"{poly:.10g}", f"{other:.10g}"])


def shape_table_paths(fits: dict, directory) -> dict:
    """{name: path of its CSV table in ``directory``} (e.g. BldFl1Sh.csv)."""
    return {name: Path(directory) / f"{name}.csv" for name in fits}


def validation_lines(checks: dict) -> list:
    """A deck's mode shapes against symblade's fit (symblade.analysis.elastodyn_validation): a
    line per shape (its RMS deviations and verdict), then each coefficient, the deck's, symblade's
    and their difference."""
    lines = [f"{'shape':<9} {'mode':<8} {'deck rms':>10} {'fit rms':>10}  verdict"]
    for name, check in checks.items():
        lines.append(f"{name:<9} {check.label:<8} {check.deck_rms:10.2e} {check.fit_rms:10.2e}  "
                     f"{check.verdict}")
    lines.append(f"{'coefficient':<12} {'deck':>14} {'symblade':>14} {'difference':>14}")
    for name, check in checks.items():
        for power, deck, fitted, difference in zip(range(2, 7), check.deck, check.fitted,
                                                   check.differences):
            lines.append(f"{name + f'({power})':<12} {deck:14.6g} {fitted:14.6g} "
                         f"{difference:14.6g}")
    return lines


VALIDATION_COLUMNS = ("deck", "shape", "power", "deck_coefficient", "symblade_coefficient",
                      "difference", "deck_rms", "fit_rms", "verdict")


def validation_rows(deck, checks: dict) -> list:
    """Rows (VALIDATION_COLUMNS) of one deck's checks, one per coefficient."""
    return [(str(deck), name, power, repr(d), repr(f), repr(d - f), f"{check.deck_rms:.6g}",
             f"{check.fit_rms:.6g}", check.verdict)
            for name, check in checks.items()
            for power, d, f in zip(range(2, 7), check.deck, check.fitted)]


def write_validation_csv(rows, path) -> None:
    """The rows of validation_rows of every deck checked, under VALIDATION_COLUMNS."""
    with open(path, "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(VALIDATION_COLUMNS)
        writer.writerows(rows)
