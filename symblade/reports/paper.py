"""Reproduce the seed paper's Tables 1-12: symblade's values next to GYRBLAD's and SIMPACK's.

``reproduce()`` solves each distinct case once per discretisation and adds columns to every row
of the paper's tidy table (symblade/data/seed_tables.csv, a copy of the paper's numbers).
``validation_markdown()`` writes the side-by-side tables with the differences explained.
"""
from __future__ import annotations

import csv
import io
import math
from importlib import resources

import numpy as np

from .. import mbs
from ..analysis import modes
from ..analysis.extrapolation import extrapolate
from ..analysis.modal import solve
from ..analysis.progress import progress_bar
from ..fem.blade import princeton_blade

N_MODES = 18
# (column, n_elements, order): order 3 is symblade's element, order 1 GYRBLAD's linear one.
DISCRETISATIONS = (("symblade_32", 32, 3), ("symblade_64", 64, 3),
                   ("symblade_linear_32", 32, 1), ("symblade_linear_64", 64, 1),
                   ("symblade_256", 256, 3))
MBS_BODIES = (32, 64, 128)


def seed_tables() -> list:
    """The paper's rows as dicts (numbers as float, missing values as None)."""
    text = (resources.files("symblade") / "data" / "seed_tables.csv").read_text()
    rows = []
    for raw in csv.DictReader(io.StringIO(text)):
        row = dict(raw)
        for key in ("table", "mode"):
            row[key] = int(row[key])
        row["rotor_speed_hz"] = float(row["rotor_speed_hz"])
        row["pitch_deg"] = float(row["pitch_deg"])
        for key in raw:
            if key.startswith(("gyrblad", "simpack")):
                row[key] = float(raw[key]) if raw[key] != "" else None
        rows.append(row)
    return rows


def relative_difference_pct(value, reference):
    if value is None or reference is None:
        return None
    return 100.0 * (value / reference - 1.0)


def reproduce(discretisations=DISCRETISATIONS, rows=None, progress=None) -> list:
    """Every seed row with symblade's frequencies, labels and relative differences added.
    ``progress``: progress of the solves (a bar on a terminal, a line per solve elsewhere;
    default: only on a terminal)."""
    rows = [dict(r) for r in (rows if rows is not None else seed_tables())]
    cases = sorted({(r["case"], r["rotor_speed_hz"]) for r in rows})
    mbs_cases = sorted({(r["case"], r["rotor_speed_hz"]) for r in rows if r["table"] <= 6})
    bar = progress_bar(len(cases) * len(discretisations) + len(mbs_cases) * len(MBS_BODIES),
                       "paper tables", progress)
    results = {}
    for case, speed in cases:
        blade = princeton_blade(case)
        for column, n_elements, order in discretisations:
            results[case, speed, column] = solve(blade, speed, n_elements, N_MODES, order=order)
            bar.update(1)
    main = discretisations[1][0] if len(discretisations) > 1 else discretisations[0][0]
    mbs_results = {}
    for case, speed in mbs_cases:
        for n_bodies in MBS_BODIES:
            mbs_results[case, speed, n_bodies] = mbs.solve(princeton_blade(case), speed, n_bodies,
                                                           N_MODES)
            bar.update(1)
    bar.close()
    for row in rows:
        if row["table"] <= 6:
            chains = [mbs_results[row["case"], row["rotor_speed_hz"], n] for n in MBS_BODIES]
            values = [float(c.frequencies_hz[row["mode"] - 1]) for c in chains]
            values.append(float(extrapolate(*same_mode(chains, row["mode"] - 1))))
            for n, value in zip((*MBS_BODIES, "extrap"), values):
                row[f"mbs_{n}"] = value
                paper_value = row[f"simpack_{n}"]
                row[f"mbs_{n}_vs_simpack_{n}_pct"] = relative_difference_pct(value, paper_value)
        for column, _, _ in discretisations:
            result = results[row["case"], row["rotor_speed_hz"], column]
            value = float(result.frequencies_hz[row["mode"] - 1])
            row[column] = value
            row[f"{column}_vs_gyrblad_64_pct"] = relative_difference_pct(value, row["gyrblad_64"])
            row[f"{column}_vs_simpack_extrap_pct"] = relative_difference_pct(value, row["simpack_extrap"])
        result = results[row["case"], row["rotor_speed_hz"], main]
        row["symblade_label"] = result.labels[row["mode"] - 1]
        row["symblade_label_source"] = result.label_sources[row["mode"] - 1]
        row["symblade_label_by_order"] = modes.labels(result.participation)[row["mode"] - 1]
        shares = result.participation[row["mode"] - 1]
        for name, share in zip(("flap", "lag", "torsion", "elongation"), shares):
            row[f"share_{name}"] = float(share)
    return rows


def same_mode(results, index: int) -> list:
    """The frequency of one mode in each of several discretisations (coarse to fine).

    Sorted by frequency, two modes can swap places between discretisations (9. Flap and 1. Long
    near 158 Hz under rotation); extrapolating by position would then mix them.  Where the two
    finest results agree on the label at this position, the mode is looked up by that label in
    the coarser ones; otherwise (strongly coupled modes, whose labels change with the
    discretisation) by position.
    """
    label = results[-1].labels[index]
    if results[-2].labels[index] == label and all(label in r.labels for r in results):
        return [float(r.frequencies_hz[r.labels.index(label)]) for r in results]
    return [float(r.frequencies_hz[index]) for r in results]


# tables.csv, column by column: (unit, meaning); the model columns come from DISCRETISATIONS
# and MBS_BODIES (column_description).
FIXED_COLUMNS = {
    "table": ("-", "the paper's table, 1-12 (1-6: SIMPACK's multibody convergence; 7-12: "
                   "GYRBLAD's FEM next to SIMPACK; tables t and t + 6 are one case)"),
    "case": ("-", "the blade case, I-IV (symblade.princeton_blade: III and IV with offsets, "
                  "II and IV at 15 deg pitch)"),
    "rotor_speed_hz": ("Hz", "rotor speed n"),
    "pitch_deg": ("deg", "pitch angle of the blade"),
    "offsets": ("-", "True: centre of gravity, neutral axis and shear centre off the pitch axis"),
    "mode": ("-", "position of the mode in ascending frequency, 1-18"),
    "label": ("-", "the paper's label of the mode"),
    "symblade_label": ("-", "symblade's label of the mode on 64 elements, 'k. Kind' "
                            "(symblade.analysis.modes)"),
    "symblade_label_source": ("-", "how k of symblade_label was counted: 'shape' (zero "
                                   "crossings + 1) or 'order' (rank in frequency in its kind)"),
    "symblade_label_by_order": ("-", "the label k counted in frequency order only, for "
                                     "comparison"),
}
SHARES = ("flap", "lag", "torsion", "elongation")


def column_description(name: str):
    """(unit, meaning) of a column of tables.csv, or None for a column this does not know."""
    paper = {"gyrblad_32": "GYRBLAD, 32 elements", "gyrblad_64": "GYRBLAD, 64 elements",
             **{f"simpack_{n}": f"SIMPACK, {n} bodies" for n in MBS_BODIES},
             "simpack_extrap": "SIMPACK, extrapolated from 32, 64, 128 bodies (eqs. 4-5)"}
    ours = {**{f"mbs_{n}": f"symblade's multibody chain, {n} bodies" for n in MBS_BODIES},
            "mbs_extrap": "symblade's multibody chain, extrapolated from 32, 64, 128 bodies"}
    for column, n_elements, order in DISCRETISATIONS:
        element = "cubic axial and twist fields" if order == 3 else \
            ("GYRBLAD's linear axial and twist fields" if order == 1 else f"order {order}")
        ours[column] = f"symblade FEM, {n_elements} elements, {element}"
    if name in FIXED_COLUMNS:
        return FIXED_COLUMNS[name]
    if name in paper:
        return "Hz", f"paper: frequency, {paper[name]}"
    if name.endswith("_err_pct") and name[:-len("_err_pct")] in paper:
        return "%", (f"paper: difference of {name[:-len('_err_pct')]} as printed, to GYRBLAD's "
                     "64 elements of the same case (in Tables 1-6 those of Table t + 6)")
    if name in ours:
        return "Hz", f"frequency, {ours[name]}"
    if name.endswith("_pct") and "_vs_" in name:
        value, reference = name[:-len("_pct")].split("_vs_")
        if value in ours and reference in paper:
            return "%", f"100 ({value} / {reference} - 1)"
    if name.startswith("share_") and name[len("share_"):] in SHARES:
        return "-", (f"the {name[len('share_'):]} share of the mode's potential energy on 64 "
                     "elements (the four shares sum to 1)")
    return None


def columns_markdown(rows) -> str:
    """The column dictionary of tables.csv: unit and meaning of every column."""
    lines = ["# tables.csv: the columns", "",
             "One row per (table, mode); a column a table does not have is empty (GYRBLAD only in "
             "Tables 7-12, SIMPACK's 32 bodies and its extrapolation and symblade's multibody "
             "chain only in Tables 1-6).", "",
             "| column | unit | meaning |", "|---|---|---|"]
    for name in rows[0]:
        unit, meaning = column_description(name)
        lines.append(f"| `{name}` | {unit} | {meaning} |")
    return "\n".join(lines) + "\n"


def write_csv(rows, path) -> None:
    columns = list(rows[0])
    with open(path, "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=columns)
        writer.writeheader()
        for row in rows:
            writer.writerow({k: ("" if v is None else (f"{v:.6g}" if isinstance(v, float) else v))
                             for k, v in row.items()})


def _fmt(value, digits=4):
    """A table entry: empty where the table has no value, "n/c" where an extrapolation has no
    limit (symblade.extrapolate: the differences do not shrink)."""
    if value is None:
        return ""
    return "n/c" if math.isnan(value) else f"{value:.{digits}f}"


def _max_abs(rows, column, exclude=lambda r: False):
    values = [abs(r[column]) for r in rows if r.get(column) is not None and not exclude(r)
              and not math.isnan(r[column])]
    return max(values) if values else None


# The rotating torsion rows: the tension's work on the helical fibres, which GYRBLAD and SIMPACK
# leave out (numbers: tests/trapeze_oracle.py on the paper's bar, checked in
# tests/test_paper_tables.py).
TRAPEZE_NOTE = (
    "Under rotation the torsion rows lie above GYRBLAD's and SIMPACK's by the trapeze term: a "
    "twist rate phi' inclines the fibres at |p| from the shear centre by phi' |p| and lengthens "
    "them by |p|^2 phi'^2 / 2, so the centrifugal tension N, acting on them, stiffens the torsion "
    "by N k_A^2 (k_A^2 = int E |p|^2 dA / EA = 3.5e-3 m^2 for the paper's rectangle; the term "
    "N k_A^2 phi'' of the classical torsion equation of rotating blades, e.g. Hodges and Dowell "
    "1974). symblade derives it from the helical fibres' energy (docs/theory.md); GYRBLAD and "
    "SIMPACK do not carry it: an independent Rayleigh-Ritz solution of the bar's torsion "
    "(GJ + N(x) k_A^2, propeller moment) without the term gives SIMPACK's extrapolated 43.5359 "
    "and 129.6311 Hz at 6 Hz to the printed digits, with it 1.013 % and 0.815 % more, which is "
    "where symblade's 1st and 2nd torsion lie. Without the section's stiffness moments symblade "
    "reproduces GYRBLAD's rows as at rest.")

TABLE_NOTES = {
    "symmetric": (
        "Symmetric blade: GYRBLAD-64 is converged to a few 1e-4; symblade-64 agrees with it to the "
        "digits printed except where GYRBLAD's linear twist element is still stiff (2nd torsion). "
        "Under rotation the remaining 1e-4 is not a discretisation effect: symblade with GYRBLAD's "
        "own linear element (column `linear-64`) sits where symblade-64 and -256 do, on SIMPACK's "
        "extrapolated values. symblade integrates the cutting forces exactly inside each element; "
        "GYRBLAD holds them constant per element, which "
        "moves the rotating symmetric results by up to 2e-4. " + TRAPEZE_NOTE),
    "pitched": (
        "15 deg pitch: GYRBLAD prints the 0-deg torsion frequencies (43.5370 Hz in Tables 8 and 9). "
        "The propeller moment depends on pitch, f_T^2 = f_0^2 + n^2 (b^2 - h^2)/(b^2 + h^2) cos(2 theta) "
        "(tested in tests/test_symmetries.py); SIMPACK's extrapolated values follow it, and so does symblade "
        "after the trapeze term (Table 8's note: +1.015 % and +0.815 % at 15 deg)."),
    "offsets_rest": (
        "Offsets at rest: symblade agrees with SIMPACK's extrapolated values (Table 4) to about 1e-4 "
        "for all 18 modes, while GYRBLAD-64 differs from both by up to 0.7 % on lag- and "
        "torsion-dominated modes; GYRBLAD's own 32 -> 64 trend points away from the common limit. "
        "symblade's linear element (GYRBLAD's interpolation) converges slowly here: with linear "
        "axial and twist fields the coupling to the cubic bending field needs 128-256 elements."),
    "offsets_rotating": (
        "Offsets under rotation: the first lag mode is weak (omega^2 << Omega^2) under a large static "
        "lag deflection from the in-plane centrifugal load on the offset mass. symblade, like GYRBLAD, "
        "linearises about the pre-stressed undeformed state, and so does SIMPACK: its joints carry "
        "nominal forces, preloads that hold the undeformed chain in equilibrium (symblade.mbs with "
        "nominal forces reproduces its 32/64/128-body columns), and its bodies converge slowly there "
        "(Tables 5-6: -5.4 % to -0.8 % from 32 bodies to its extrapolation). The remaining "
        "differences to GYRBLAD-64 are of the size of GYRBLAD's own discretisation error in the "
        "offset cases (its 32 -> 64 change) plus its per-element constant cutting forces; "
        "symblade-64 is within 0.02 % of symblade-256. The offset sections carry no "
        "stiffness moments (Section.rectangle with N and S apart is no homogeneous rectangle), so "
        "neither the pre-twist couplings nor the trapeze term of Table 8's note act here, as in "
        "GYRBLAD's model."),
}


MBS_NOTES = {
    "symmetric": (
        "symblade's multibody chain (symblade.mbs: joints at (k - 1/2) l, a half-length tip body, "
        "springs EA/l, EI/l, GJ/l, linearised about the undeformed state held by nominal forces) "
        "reproduces SIMPACK's 32/64/128-body values to the printed digits. Its extrapolation "
        "(symblade.extrapolate, eqs. 4-5) pairs each mode across the three chains by its label: "
        "sorted by frequency, 9. Flap and 1. Long (158 Hz, rotating) swap places between 32 and 64 "
        "bodies, which is why SIMPACK's own extrapolation of mode 16 in Tables 2-3 is 0.22 % off. "
        "Near 129.5 Hz (9. Flap / 2. Tors at rest) the two modes cross between 64 and 128 bodies "
        "and the labels of the coarse chains cannot separate them: there the extrapolation mixes "
        "them by 0.02 %. Under rotation the chain, like SIMPACK's, carries no trapeze term "
        "(symblade.mbs.solve warns): its torsion lies 1.0 % and 0.8 % below the FEM's (Table 8's "
        "note)."),
    "pitched": (
        "As for the unpitched blade: the multibody chain with nominal forces reproduces SIMPACK's "
        "columns, including the pitch-dependent torsion, and as there without the trapeze term."),
    "offsets_rest": (
        "Offsets at rest: the chain with its pseudo bodies (elongation and bending at N, torsion at "
        "S, mass at M) reproduces SIMPACK's columns to the printed digits and converges to the FEM "
        "at O(1/n^2)."),
    "offsets_rotating": (
        "Offsets under rotation: with nominal forces the joints are preloaded with the cutting "
        "forces, which act on the joint coordinates linearly. The second-order work of the bending "
        "and torsion moments (the 1/2 th x th' of the beam theory) is then represented per joint by "
        "the order of the rotations, with an error of O(l) per unit length: the first lag mode, "
        "whose stiffness is mostly this pre-stress, converges as O(1/n) -- from below with torsion "
        "before bending in each joint (SIMPACK's order, reproduced here), from above with the "
        "reverse order -- towards the FEM value. The homogeneous extrapolation of eqs. (4)-(5) "
        "assumes a common error ratio and removes most of it. Linearising instead about the "
        "deformed equilibrium (symblade.mbs.solve(..., reference='deformed')) is a different, "
        "geometrically nonlinear answer: without the preloads the offset mass swings the 8 m blade "
        "back by 1.91 m at the tip at 6 Hz (case III), swept back 29 deg and twisted 30 deg there; "
        "about that state the first lag is 3.29 Hz and a torsion-dominated flap-torsion mode lies "
        "at 9.06 Hz, which no column of the paper has. The geometrically exact elements about "
        "the same state (symblade.solve(..., equilibrium='deformed')) agree with this chain's "
        "extrapolation to 2e-4 (docs/statics.md)."),
}


def _note_key(row):
    if row["offsets"] == "True":
        return "offsets_rotating" if row["rotor_speed_hz"] else "offsets_rest"
    return "pitched" if row["pitch_deg"] else "symmetric"


def validation_markdown(rows) -> str:
    """Side-by-side tables (paper's Tables 7-12 and 1-6) with statistics and explanations."""
    lines = ["# Validation: the paper's Tables 1-12 reproduced",
             "",
             "Written by `symblade paper` from `symblade.reports.paper.reproduce()`; do not edit by hand. "
             "symblade-N: N elements with cubic axial and twist fields (the default element); "
             "linear-N: GYRBLAD's linear axial/twist interpolation; 256: the mesh-converged reference. "
             "Differences in percent. Labels: symblade's (symblade.analysis.modes), next to the "
             "paper's: the kind from the dominant share of the mode's potential energy, the "
             "ordinal from the mode's shape (one plus the zero crossings of flap w, lag v, twist "
             "phi or axial u along the span) where the modes of that kind give distinct ordinals "
             "ascending with frequency from 1, else the rank in frequency among the modes of that kind; "
             "below each table: which, and any label the two ways of counting give differently.",
             ""]
    tables = sorted({r["table"] for r in rows})
    fem_tables = [t for t in tables if t >= 7] + [t for t in tables if t < 7]
    for table in fem_tables:
        table_rows = [r for r in rows if r["table"] == table]
        first = table_rows[0]
        title = (f"## Table {table}: case {first['case']}, n = {first['rotor_speed_hz']:g} Hz, "
                 f"pitch {first['pitch_deg']:g} deg, offsets {first['offsets'].lower()}")
        lines += [title, ""]
        if table >= 7:
            lines.append("| mode | paper label | symblade label | GYRBLAD-64 | symblade-64 | diff % "
                         "| linear-64 | diff % | symblade-256 | 64 vs 256 % |")
            lines.append("|---:|---|---|---:|---:|---:|---:|---:|---:|---:|")
            for r in table_rows:
                lines.append(
                    f"| {r['mode']} | {r['label']} | {r['symblade_label']} | {_fmt(r['gyrblad_64'])} | "
                    f"{_fmt(r['symblade_64'])} | {_fmt(r['symblade_64_vs_gyrblad_64_pct'], 3)} | "
                    f"{_fmt(r['symblade_linear_64'])} | {_fmt(r['symblade_linear_64_vs_gyrblad_64_pct'], 3)} | "
                    f"{_fmt(r['symblade_256'])} | "
                    f"{_fmt(relative_difference_pct(r['symblade_64'], r['symblade_256']), 4)} |")
            worst = _max_abs(table_rows, "symblade_64_vs_gyrblad_64_pct")
            median = float(np.median([abs(r["symblade_64_vs_gyrblad_64_pct"]) for r in table_rows]))
            lines += ["", f"Largest |symblade-64 - GYRBLAD-64|: {worst:.3f} %, median {median:.3f} %.", ""]
        else:
            lines.append("| mode | paper label | SIMPACK-32 | MBS-32 | SIMPACK-64 | MBS-64 | SIMPACK-128 "
                         "| MBS-128 | SIMPACK extrap. | MBS extrap. | FEM-256 | MBS extrap. vs FEM % |")
            lines.append("|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
            for r in table_rows:
                lines.append(
                    f"| {r['mode']} | {r['label']} | {_fmt(r['simpack_32'])} | {_fmt(r['mbs_32'])} | "
                    f"{_fmt(r['simpack_64'])} | {_fmt(r['mbs_64'])} | {_fmt(r['simpack_128'])} | "
                    f"{_fmt(r['mbs_128'])} | {_fmt(r['simpack_extrap'])} | {_fmt(r['mbs_extrap'])} | "
                    f"{_fmt(r['symblade_256'])} | "
                    f"{_fmt(relative_difference_pct(r['mbs_extrap'], r['symblade_256']), 3)} |")
            stats = ", ".join(f"{n} bodies {_max_abs(table_rows, f'mbs_{n}_vs_simpack_{n}_pct'):.3f} %"
                              for n in MBS_BODIES)
            extrapolated = [r for r in table_rows if not math.isnan(r["mbs_extrap"])]
            to_fem = max(abs(relative_difference_pct(r["mbs_extrap"], r["symblade_256"]))
                         for r in extrapolated)
            unconverged = ", ".join(f"{r['mode']} ({r['label']})" for r in table_rows
                                    if math.isnan(r["mbs_extrap"]))
            lines += ["", f"Largest |symblade MBS / SIMPACK - 1|: {stats}. Largest |MBS extrap. / "
                          f"FEM-256 - 1|: {to_fem:.3f} %. Largest |FEM-256 / SIMPACK extrap. - 1|: "
                          f"{_max_abs(table_rows, 'symblade_256_vs_simpack_extrap_pct'):.3f} %."
                          + (f" n/c (mode {unconverged}): the chain's differences from 32 to 64 "
                             "and 64 to 128 bodies do not shrink, so the homogeneous extrapolation "
                             "has no limit (symblade.extrapolate)." if unconverged else ""), ""]
        lines += [(TABLE_NOTES[_note_key(first)] if table >= 7 else MBS_NOTES[_note_key(first)]), ""]
        if table >= 7:
            lines += _label_notes(table_rows)
    return "\n".join(lines) + "\n"


LABEL_NOTE = (
    "Labels that differ from the paper's: the paper does not say how it classified the modes and "
    "calls the classification of the offset cases 'more difficult for the higher modes'. With the "
    "offsets every mode carries flap, lag and torsion together; symblade names a mode by the largest "
    "share of its potential energy, and the shares (flap, lag, torsion, elongation) are printed so "
    "that the reader sees how close the call is. Where symblade says 'Tors' and the paper 'Flap', the "
    "twist about the shear centre stores most of the energy although the flap displacement of the "
    "section may dominate the picture of the mode.")


def _ordinal_notes(table_rows) -> list:
    """Which labels count from the shape, which in frequency order, and where the two differ."""
    by_kind = {}
    for r in table_rows:
        kind = r["symblade_label"].split(". ")[1]
        by_kind.setdefault(kind, set()).add(r["symblade_label_source"])
    shape = sum(r["symblade_label_source"] == "shape" for r in table_rows)
    ordered = sorted(k for k, sources in by_kind.items() if "order" in sources)
    text = f"Ordinals from the shape: {shape} of {len(table_rows)} modes"
    if ordered:
        text += (f"; {', '.join(ordered)} in frequency order (the zero crossings of those "
                 "strongly coupled modes do not give distinct ordinals ascending from 1)")
    changed = [r for r in table_rows if r["symblade_label"] != r["symblade_label_by_order"]]
    if changed:
        text += ". Counted from the shape, these labels differ from the frequency order: " + \
            "; ".join(f"mode {r['mode']} {r['symblade_label']} (frequency order: "
                      f"{r['symblade_label_by_order']})" for r in changed) + \
            " -- a mode of the kind lies outside the 18 solved or is counted under another kind."
    else:
        text += ". Every label is the one the frequency order gives."
    return [text, ""]


def _label_notes(table_rows) -> list:
    differing = [r for r in table_rows if r["label"].split(". ")[1] != r["symblade_label"].split(". ")[1]]
    if not differing:
        return ["Mode kinds: the same sequence as the paper's label column.", "",
                *_ordinal_notes(table_rows)]
    lines = [*_ordinal_notes(table_rows), LABEL_NOTE, ""]
    for r in differing:
        shares = ", ".join(f"{r[f'share_{c}']:.2f}" for c in ("flap", "lag", "torsion", "elongation"))
        lines.append(f"- mode {r['mode']}: paper {r['label']}, symblade {r['symblade_label']} "
                     f"(shares {shares})")
    return lines + [""]


# The paper's figures: (file name, caption)
FIGURES = {
    "fig05_cutting_forces_III.png": "Fig. 5: cutting forces, case III (offsets, 0 deg pitch), n = 6 Hz",
    "fig06_cutting_forces_IV.png": "Fig. 6: cutting forces, case IV (offsets, 15 deg pitch), n = 6 Hz",
    "fig07_fan_I.png": "Fig. 7: first 10 branches, case I (symmetric blade, 0 deg pitch)",
    "fig08_fan_II.png": "Fig. 8: first 10 branches, case II (symmetric blade, 15 deg pitch)",
    "fig09_fan_III.png": "Fig. 9: first 13 branches, case III (offsets, 0 deg pitch)",
    "fig10_fan_IV.png": "Fig. 10: first 13 branches, case IV (offsets, 15 deg pitch)",
    "fig11_mode6_IV.png": "Fig. 11: 6th mode, case IV (offsets, 15 deg pitch), n = 6 Hz",
    "fig12_mode8_IV.png": "Fig. 12: 8th mode, case IV (offsets, 15 deg pitch), n = 6 Hz",
    "fig13_mode10_IV.png": "Fig. 13: 10th mode, case IV (offsets, 15 deg pitch), n = 6 Hz",
    "fig14_components_mode5_IV.png": "Fig. 14: components of the 5th mode, case IV (offsets, 15 deg pitch), n = 6 Hz",
    "fig15_components_mode6_IV.png": "Fig. 15: components of the 6th mode, case IV (offsets, 15 deg pitch), n = 6 Hz",
    "fig16_components_mode7_IV.png": "Fig. 16: components of the 7th mode, case IV (offsets, 15 deg pitch), n = 6 Hz",
    "fig17_components_mode8_IV.png": "Fig. 17: components of the 8th mode, case IV (offsets, 15 deg pitch), n = 6 Hz",
}
# The speed [Hz] of the paper's rotating tables (8, 9, 11, 12): the fan diagrams' legends add
# each branch's label there where it differs from its label at rest.
ROTATING_TABLE_SPEED_HZ = 6.0
# What the captions add in the report, by the kind of figure (the file name's second part).
FAN_CAPTION_NOTE = (
    "Lines: symblade's FEM branches (64 elements), each in its own colour, the line style "
    "telling the kind (flap solid, lag dashed, torsion dash-dot, elongation dotted), each named "
    "in the legend by the label of its mode at rest, n = 0 Hz, and, after an arrow, by its "
    f"label at n = {ROTATING_TABLE_SPEED_HZ:g} Hz (the speed of the paper's rotating tables) "
    "where that differs; x (black): symblade's multibody chain, 64 bodies; + (red, larger): the "
    "paper's SIMPACK 128 bodies where it tabulates them; grey: the n/rev lines. The paper's "
    "Figs. 7-10 write the same branches 1.ZZ (1. Flap), 1.YY (1. Lag), 1.TT (1. Tors), 1.XX "
    "(1. Long).")
CAPTION_NOTES = {
    "cutting": (
        "The pre-stress the rotating modes are linearised about: the cutting forces of the "
        "centrifugal field along the span (symblade.cutting_forces), above the normal force N "
        "and the lag and flap shear forces Q_y, Q_z [kN], below the torsion moment M_x about the "
        "shear centre S and the flap and lag bending moments M_y, M_z about the neutral axis N "
        "[kN m]."),
    "mode": (
        "The mode of Table 12 (64 elements, case IV at n = 6 Hz), its real part turned so that "
        "its largest displacement is real. Above: the blade's leading and trailing edges and "
        "chord lines, undeformed (grey) and deformed (blue), the displacements drawn with the "
        "largest one 0.08 x the length, the chord widened and the twist scaled as the legend "
        "states. Below: flap w, lag v and axial u divided by the largest displacement (left "
        "axis) and the twist phi in rad per metre of that displacement (right axis) along the "
        "span. The title gives symblade's label, how its ordinal k was found (from the shape: "
        "zero crossings + 1, or the rank in frequency among the modes of its kind), the "
        "paper's label of the mode and the energy shares whose largest names the kind."),
    "components": (
        "The mode of Table 12 (64 elements, case IV at n = 6 Hz) component by component along "
        "the span: flap w, lag v and elongation u divided by the mode's largest displacement, "
        "and the twist phi in rad per metre of that displacement; solid the real part, dashed "
        "the imaginary part (the Coriolis coupling; the mode is turned so that its largest "
        "displacement is real). The title gives symblade's label, how its ordinal k was found "
        "(from the shape: zero crossings + 1, or the rank in frequency among the modes of its "
        "kind), the paper's label of the mode and the energy shares whose largest names the "
        "kind."),
}
MBS_FAN_SPEEDS = (0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0)
# case: (figure, branches, paper table at n = 6 Hz, paper table at rest or None)
FAN_CASES = {"I": ("fig07_fan_I.png", 10, 8, 7), "II": ("fig08_fan_II.png", 10, 9, None),
             "III": ("fig09_fan_III.png", 13, 11, 10), "IV": ("fig10_fan_IV.png", 13, 12, None)}


def write_figures(out, rows, n_elements=64, fan_steps=71, progress=None) -> dict:
    """Write the PNG figures of Figs. 5-17 into ``out``; returns {file name: caption}.

    The fan diagrams carry symblade's multibody results as 'x' (the paper's convention) and the
    paper's SIMPACK 128-body frequencies as '+' where the paper tabulates them.
    """
    import matplotlib

    matplotlib.use("Agg")
    from . import plots
    from ..analysis.fan import fan_diagram
    from ..fem.prestress import cutting_forces

    by_table = {}
    for r in rows:
        by_table.setdefault(r["table"], []).append(r)
    for case, name in (("III", "fig05_cutting_forces_III.png"), ("IV", "fig06_cutting_forces_IV.png")):
        blade = princeton_blade(case)
        forces = cutting_forces(blade, 6.0, np.linspace(0.0, blade.length, 161))
        plots.save(plots.plot_cutting_forces(forces, FIGURES[name]), out / name)
    for case, (name, n_branches, table, rest_table) in FAN_CASES.items():
        fan = fan_diagram(princeton_blade(case), np.linspace(0.0, 7.0, fan_steps), n_elements,
                          n_branches, progress=progress)
        paper_points = {}
        for speed, t in ((6.0, table), (0.0, rest_table)):
            values = [r["simpack_128"] for r in by_table.get(t, []) if r["simpack_128"] is not None]
            if values:
                paper_points[speed] = values[:n_branches]
        mbs_points = {speed: mbs.solve(princeton_blade(case), speed, n_elements,
                                       n_branches).frequencies_hz for speed in MBS_FAN_SPEEDS}
        # the paper's "+" drawn larger, in red and above the "x" it often coincides with
        markers = {f"symblade MBS, {n_elements} bodies": ("x", mbs_points),
                   "paper: SIMPACK, 128 bodies": ("+", paper_points,
                                                  {"color": "tab:red", "markersize": 13,
                                                   "markeredgewidth": 1.3, "zorder": 6})}
        figure = plots.plot_fan(fan, title=FIGURES[name] + "\nFEM: lines, symblade's multibody "
                                "chain: x, the paper's SIMPACK-128: +", markers=markers,
                                paper_notation=True, label_speed_hz=ROTATING_TABLE_SPEED_HZ)
        plots.save(figure, out / name)
    result = solve(princeton_blade("IV"), 6.0, n_elements, N_MODES)
    paper_labels = {r["mode"]: r["label"] for r in paper_table(12)}
    for mode, name in ((6, "fig11_mode6_IV.png"), (8, "fig12_mode8_IV.png"), (10, "fig13_mode10_IV.png")):
        plots.save(plots.plot_deformed_mode(result, mode - 1, title=FIGURES[name],
                                            paper_label=paper_labels.get(mode)), out / name)
    for mode in (5, 6, 7, 8):
        name = f"fig{9 + mode}_components_mode{mode}_IV.png"
        plots.save(plots.plot_mode_components(result, mode - 1, title=FIGURES[name],
                                              paper_label=paper_labels.get(mode)), out / name)
    return dict(FIGURES)


def paper_table(table: int) -> list:
    """The paper's rows of one table (seed_tables), its labels as the paper prints them."""
    return [r for r in seed_tables() if r["table"] == table]


def caption_note(name: str) -> str:
    """What a figure's caption says it draws, beyond its title."""
    kind = name.split("_")[1].rstrip("0123456789")  # fig11_mode6_IV.png -> mode
    return FAN_CAPTION_NOTE if kind == "fan" else CAPTION_NOTES[kind]


def figures_markdown(figures: dict) -> str:
    lines = ["# Figures", ""]
    for name, caption in figures.items():
        lines += [f"## {caption}", "", f"![{caption}]({name})", "", caption_note(name), ""]
    return "\n".join(lines)
