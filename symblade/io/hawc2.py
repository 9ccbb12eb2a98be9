"""Reader for HAWC2 structural ("st") files, classic and fully populated (FPM), as a straight-axis
symblade blade.

Layout (DTU Wind Energy Toolbox, wetb/hawc2/st_file.py: StOrigData, StFPMData; HAWC2's
timoschenko_input ``FPM 0|1``): ``#n`` starts main set n, ``$k rows`` sub-set k with that many
rows.  The layout of a sub-set is told from the file, never from its name: a row of 19 values is
classic, a row of 30 values is FPM, and a column header naming ``K11`` (or ``I_x``) must agree.

* classic: r, m, x_cg, y_cg, ri_x, ri_y, x_sh, y_sh, E, G, I_x, I_y, I_p, k_x, k_y, A, pitch,
  x_e, y_e -> a symblade.Section;
* FPM: r, m, x_cg, y_cg, ri_x, ri_y, pitch, x_e, y_e, K11, K12, ..., K16, K22, ..., K66 (the
  upper triangle of the 6x6 cross-section stiffness matrix K row by row) -> a
  symblade.MatrixSection.

Frames and signs mapped:

* the c2 frame (x_c2 chordwise toward the leading edge, y_c2 flapwise toward the suction side,
  z_c2 along the span) is symblade's (eta, zeta, x), a cyclic right-handed relabelling.  The
  directions are read from the files: the elastic centre, on the spar caps ahead of mid-chord,
  has x_e > 0 along the whole IEA 15 MW blade, and the IEA 15 MW c2_def
  (IEA_15MW_RWT_WTG_bodies_noFPM.htc) puts the tip 4.0 m to -y, the upwind pre-bend, toward the
  pressure side.  The blade axis (c2_def) lives in the .htc file and is taken straight;
* ``pitch`` [deg], a right-handed rotation about z_c2 from x_c2 to the principal bending axis
  x_e (wetb: "structural pitch about z_c2 axis"), is symblade's pitch_deg; the offsets (x_e, y_e)
  of the elastic centre N, (x_sh, y_sh) of S and (x_cg, y_cg) of M, in c2 coordinates from the
  half-chord point C1/2 (wetb), are rotated back by the pitch into the principal frame in which
  the sections are given; the reference point (symblade's pitch axis) is C1/2;
* classic: EI_flap = E I_x (bending about x_e), EI_lag = E I_y, GJ = G I_p, EA = E A, and the
  transverse shear stiffnesses at S from the shear factors for forces along the principal axes
  (wetb: "k_x: shear factor for force in principal bending xe direction"): GA_lag = k_x G A
  (along x_e, chordwise), GA_flap = k_y G A (Timoshenko, as HAWC2's element);
* FPM: K relates HAWC2's strains (gamma_x, gamma_y, eps_z, kappa_x, kappa_y, kappa_z) to (Fx, Fy,
  Fz, Mx, My, Mz) (the order BECAS writes: K33 = EA, K44 = E I_x, K66 = GJ; BECAS_Becas2Hawc2.m),
  at the elastic centre in the principal frame: in the IEA 15 MW FPM file K34, K35 (axial-bending)
  and K45 vanish to round-off at every station, and K44, K55 equal E I_x, E I_y of the classic
  file of the same blade.  symblade's (Gamma_x, gamma_eta, gamma_zeta, kappa_x, kappa_eta,
  kappa_zeta) are HAWC2's (eps_z, gamma_x, gamma_y, kappa_z, kappa_x, kappa_y); K is relabelled
  and moved from N to C1/2 (symblade.io.section_matrices).  The signs of the shear-torsion
  entries K16, K26 are checked by the shear centre they give: that of the classic file
  (x_sh, y_sh) to 1e-9 m on the IEA 15 MW blade (tests/test_matrix_readers.py);
* radii of gyration ri_x, ri_y are about the elastic centre, for rotation about x_e and y_e
  (wetb).  classic: moved to the centre of gravity, mass_inertia_flap = m (ri_x^2 - dz^2),
  mass_inertia_lag = m (ri_y^2 - dy^2) with (dy, dz) the principal-frame offset of M from the
  elastic centre, no product of inertia; FPM: the mass matrix of a rigid slice with mass m, centre
  of gravity M and inertia m ri_x^2, m ri_y^2 (polar: their sum) about the elastic centre's
  principal axes, no product of inertia about them (st files have none), moved to C1/2.  The two
  differ by the product of inertia m dy dz about M (up to 1.4 % of sqrt(flap lag) on the IEA 15 MW
  blade).  In the IEA 15 MW files m ri_y^2 is the lag inertia about the centre of gravity of the
  BeamDyn and WindIO files of the same blade (not about the elastic centre): read as HAWC2
  defines it, the st files' lag and polar inertias are m dy^2 smaller than those files' (the
  BeamDyn polar inertia is up to 15 % larger, at eta = 0.55).
"""
from __future__ import annotations

import math
import numbers
from pathlib import Path

import numpy as np

from ..errors import InputError, InputFileError
from ..fem.blade import Blade, Section
from .section_matrices import (StationSections, UPPER_NAMES, from_upper_triangle, matrix_section,
                               moved_to_pitch_axis, not_positive_definite, relabelled,
                               rigid_slice_mass, signed_permutation)
from .text import fortran_number, read_text_lines

COLUMNS = ("r", "m", "x_cg", "y_cg", "ri_x", "ri_y", "x_sh", "y_sh", "E", "G", "I_x", "I_y",
           "I_p", "k_x", "k_y", "A", "pitch", "x_e", "y_e")
FPM_COLUMNS = ("r", "m", "x_cg", "y_cg", "ri_x", "ri_y", "pitch", "x_e", "y_e", *UPPER_NAMES)
LAYOUTS = {len(COLUMNS): ("classic", COLUMNS), len(FPM_COLUMNS): ("FPM", FPM_COLUMNS)}

# HAWC2's strains in its order, as (index, sign) of symblade's: (eps_z, gamma_x, gamma_y, kappa_z,
# kappa_x, kappa_y) = symblade's (0, 1, 2, 3, 4, 5) with x_c2 = eta, y_c2 = zeta, z_c2 = x
HAWC2_FROM_SYMBLADE = signed_permutation([(1, 1), (2, 1), (0, 1), (4, 1), (5, 1), (3, 1)])


class HAWC2FileError(InputFileError):
    """An HAWC2 st file symblade cannot read."""


def _header_layout(tokens) -> str | None:
    """The layout a column-header line names (``K11`` for FPM, ``I_x`` for classic), else None."""
    names = {token.split("_[")[0].split("[")[0] for token in tokens}
    if "K11" in names:
        return "FPM"
    if "I_x" in names or "x_sh" in names:
        return "classic"
    return None


def read_st_sets(path) -> dict:
    """{(main_set, sub_set): [(line number, row dict), ...]} of an st file; a row dict holds the
    columns of its layout (COLUMNS or FPM_COLUMNS) and ``"layout"``: "classic" or "FPM"."""
    path = Path(path)
    lines = read_text_lines(path, HAWC2FileError, "HAWC2 st file")
    sets, main, number, header = {}, None, 0, None
    defined_at = {}  # (main, sub) -> the line of its '$sub rows' line
    while number < len(lines):
        tokens = lines[number].split(";")[0].split()
        number += 1
        if not tokens:
            continue
        if tokens[0].startswith("#"):
            try:
                main = int(tokens[0][1:])
            except ValueError:
                raise HAWC2FileError(f"{path}:{number}: bad main-set marker {tokens[0]!r}") from None
            header = None
        elif tokens[0].startswith("$"):
            if main is None:
                raise HAWC2FileError(f"{path}:{number}: sub-set {tokens[0]} before any main set '#n'")
            try:
                sub, count = int(tokens[0][1:]), int(tokens[1])
            except (ValueError, IndexError):
                raise HAWC2FileError(f"{path}:{number}: a sub-set line reads '$k rows', got "
                                     f"{lines[number - 1].strip()!r}") from None
            if (main, sub) in defined_at:
                raise HAWC2FileError(f"{path}:{number}: sub-set ${sub} of main set #{main} is "
                                     f"defined a second time (first at line "
                                     f"{defined_at[main, sub]}); which one is meant is unclear")
            defined_at[main, sub] = number
            rows, layout = [], None
            for _ in range(count):
                if number >= len(lines):
                    raise HAWC2FileError(f"{path}: sub-set ${sub} of #{main} announces {count} rows, "
                                         f"the file ends after {len(rows)}")
                values = lines[number].split(";")[0].split()
                number += 1
                if layout is None:
                    layout = _row_layout(path, number, values, header)
                kind, columns = layout
                if len(values) != len(columns):
                    raise HAWC2FileError(f"{path}:{number}: {len(columns)} columns expected "
                                         f"({kind}: {', '.join(columns)}), got {len(values)}")
                row = {"layout": kind}
                for name, token in zip(columns, values):  # (Fortran's 1.0D+03 included)
                    row[name] = fortran_number(path, number, f"column {name}", token,
                                               HAWC2FileError)
                rows.append((number, row))
            sets[main, sub] = rows
        elif main is not None and _header_layout(tokens):
            header = (number, _header_layout(tokens))
    return sets


def _row_layout(path, number, values, header):
    """(kind, columns) of a sub-set from its first row's length, checked against the column header
    of its main set if there is one."""
    if len(values) not in LAYOUTS:
        expected = " or ".join(f"{n} ({kind}: {', '.join(columns)})"
                               for n, (kind, columns) in LAYOUTS.items())
        if header is not None:
            kind = header[1]
            columns = COLUMNS if kind == "classic" else FPM_COLUMNS
            expected = f"{len(columns)} ({kind}: {', '.join(columns)}, as the header on line {header[0]} says)"
        raise HAWC2FileError(f"{path}:{number}: {expected} columns expected, got {len(values)}")
    layout = LAYOUTS[len(values)]
    if header is not None and header[1] != layout[0]:
        raise HAWC2FileError(f"{path}:{number}: the column header on line {header[0]} names the "
                             f"{header[1]} columns, but the row has the {len(values)} values of "
                             f"the {layout[0]} layout")
    return layout


def _principal(x, y, pitch_rad):
    """c2-frame offsets rotated back by the structural pitch (into the principal frame)."""
    c, s = math.cos(pitch_rad), math.sin(pitch_rad)
    return x * c + y * s, -x * s + y * c


def _classic_section(row) -> Section:
    pitch = math.radians(row["pitch"])
    gravity = _principal(row["x_cg"], row["y_cg"], pitch)
    shear = _principal(row["x_sh"], row["y_sh"], pitch)
    elastic = _principal(row["x_e"], row["y_e"], pitch)
    dy, dz = gravity[0] - elastic[0], gravity[1] - elastic[1]
    # the radii of gyration are about the elastic centre: at least the centre of gravity's
    # distance from it (named by the columns, not by the derived section inertias)
    for name, radius, distance in (("ri_x", row["ri_x"], dz), ("ri_y", row["ri_y"], dy)):
        if radius * radius < distance * distance:
            raise ValueError(f"column {name} = {radius!r} m, the radius of gyration about the "
                             f"elastic centre, is less than the centre of gravity's distance "
                             f"{abs(distance):.6g} m from it in that direction (columns x_cg, "
                             f"y_cg, x_e, y_e, pitch)")
    flap = row["m"] * (row["ri_x"] * row["ri_x"] - dz * dz)
    lag = row["m"] * (row["ri_y"] * row["ri_y"] - dy * dy)
    return Section(mass_per_length=row["m"], EA=row["E"] * row["A"],
                   EI_flap=row["E"] * row["I_x"], EI_lag=row["E"] * row["I_y"],
                   GJ=row["G"] * row["I_p"], mass_inertia_flap=flap,
                   mass_inertia_lag=lag, center_of_gravity=gravity,
                   neutral_axis=elastic, shear_center=shear, pitch_deg=row["pitch"],
                   GA_lag=row["k_x"] * row["G"] * row["A"], GA_flap=row["k_y"] * row["G"] * row["A"])


def fpm_matrices(row) -> tuple:
    """(stiffness, mass) of an FPM row in symblade's order and frame at C1/2, the principal frame
    (module docstring)."""
    pitch = math.radians(row["pitch"])
    elastic = _principal(row["x_e"], row["y_e"], pitch)
    gravity = _principal(row["x_cg"], row["y_cg"], pitch)
    stiffness = relabelled(from_upper_triangle([row[name] for name in UPPER_NAMES]),
                           HAWC2_FROM_SYMBLADE)
    m = row["m"]
    flap, lag = m * row["ri_x"] ** 2, m * row["ri_y"] ** 2
    offset = (gravity[0] - elastic[0], gravity[1] - elastic[1])
    mass = rigid_slice_mass(m, offset, np.diag([flap + lag, flap, lag]))
    return moved_to_pitch_axis(stiffness, *elastic), moved_to_pitch_axis(mass, *elastic)


def _fpm_section(path, number, row):
    where = f"{path}:{number}"
    if not row["m"] > 0:
        raise HAWC2FileError(f"{where}: column m must be positive, got {row['m']!r}")
    for name in ("ri_x", "ri_y"):
        if row[name] < 0:
            raise HAWC2FileError(f"{where}: column {name} must not be negative, got {row[name]!r}")
    reason = not_positive_definite(from_upper_triangle([row[name] for name in UPPER_NAMES]))
    if reason:
        raise HAWC2FileError(f"{where}: the stiffness matrix of columns K11..K66 must be positive "
                             f"definite: {reason}")
    stiffness, mass = fpm_matrices(row)
    return matrix_section(stiffness, mass, row["pitch"], where, HAWC2FileError)


def read_hawc2_sections(path, main_set: int = 1, sub_set: int = 1) -> StationSections:
    """The stations of one set of an st file [m from r of its first row] and their sections:
    symblade.Section for a classic set, symblade.MatrixSection for an FPM set."""
    path = Path(path)
    for name, number in (("main_set", main_set), ("sub_set", sub_set)):
        # a bool is an int to Python: True would read set 1
        if isinstance(number, bool) or not isinstance(number, numbers.Integral) or number < 1:
            raise InputError(f"{path}: {name} must be a positive integer, got {number!r}")
    sets = read_st_sets(path)
    if (main_set, sub_set) not in sets:
        available = ", ".join(f"#{m} ${s}" for m, s in sorted(sets))
        raise HAWC2FileError(f"{path}: no set #{main_set} ${sub_set} (available: {available})")
    rows = sets[main_set, sub_set]
    if len(rows) < 2:
        raise HAWC2FileError(f"{path}: set #{main_set} ${sub_set} needs at least two stations")
    root = rows[0][1]["r"]
    stations, sections, sources = [], [], []
    for number, row in rows:
        if stations and row["r"] - root <= stations[-1]:
            raise HAWC2FileError(f"{path}:{number}: r must increase, got {row['r']} after "
                                 f"{stations[-1] + root}")
        if row["layout"] == "FPM":
            section = _fpm_section(path, number, row)
        else:
            try:
                section = _classic_section(row)
            except (ValueError, ArithmeticError) as error:
                raise HAWC2FileError(f"{path}:{number}: {error}") from None
        stations.append(row["r"] - root)
        sections.append(section)
        sources.append(f"{path}:{number}")
    return StationSections(tuple(stations), tuple(sections), tuple(sources))


def read_hawc2_st(path, main_set: int = 1, sub_set: int = 1) -> Blade:
    """The blade of one set of a HAWC2 st file, classic or FPM (straight axis, clamped at r = 0
    of the set)."""
    return read_hawc2_sections(path, main_set, sub_set).blade(HAWC2FileError, str(path))
