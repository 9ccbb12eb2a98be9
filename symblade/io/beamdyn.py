"""Reader of OpenFAST BeamDyn blade input files: 6x6 stiffness and mass matrices per station.

The blade input file (OpenFAST documentation, "BeamDyn Users Guide", Input Files: Blade Input
File; docs/source/user/beamdyn/input_files.rst): ``station_total`` and ``damp_type`` lines, six
damping coefficients, then, after the ``DISTRIBUTED PROPERTIES`` line, per station its
non-dimensional position eta along the blade reference axis (0 at the root, 1 at the tip), the
6x6 stiffness matrix and the 6x6 mass matrix.

Frames and signs mapped (same source):

* the matrices are in the local frame of the blade reference axis, the IEC blade frame: x_3 along
  the axis toward the tip, x_1 normal to the chord toward the suction side, x_2 toward the trailing
  edge, turned with the structural twist of the primary file;
* the stiffness order is the strains (shear along x_1 "flap shear", shear along x_2 "edge shear",
  extension, curvature about x_1 "edge bending", about x_2 "flap bending", twist): the decoupled
  example is diag(K_ShrFlp, K_ShrEdg, EA, EI_Edg, EI_Flp, GJ); the mass matrix has the rigid-slice
  form with (X_cm, Y_cm) the centre of mass and i_Edg, i_Flp, i_plr, i_cp;
* so symblade's (x, eta, zeta) are (x_3, -x_2, x_1): eta toward the leading edge, zeta toward the
  suction side, right-handed like BeamDyn's frame, and symblade's strains (Gamma_x, gamma_eta,
  gamma_zeta, kappa_x, kappa_eta, kappa_zeta) are BeamDyn's (e_3, -e_2, e_1, kappa_3, -kappa_2,
  kappa_1).  The IEA 15 MW BeamDyn and HAWC2 FPM files of one blade confirm it: the principal
  bending angle, the shear centre and the centre of gravity relative to the tension centre agree
  at every station (tests/test_matrix_readers.py), and the reference points differ by
  (0.5 - pitch_axis) chord along the chord: BeamDyn's is the pitch axis, HAWC2's the half chord;
* the reference point of the matrices, the blade reference axis, is symblade's pitch axis.

Span and twist: the blade file holds neither the blade length nor the twist.  The BeamDyn
primary input file ``primary`` (or one beside the blade file whose ``BldFile`` names it) gives
the length of the reference axis, the straight blade's span, as the length of the polyline
through its key points (kp_xr, kp_yr, kp_zr), unless ``length`` [m] is given, and gives the
twist: ``initial_twist`` [deg] at the key points, a rotation about -x_3 (IEC), so symblade's
pitch_deg = -initial_twist, linear in the arc length between key points.  Without a primary file,
pitch_deg is 0: the sections keep their own frames.  The straight-blade solver measures the
stations along the axis: station = eta * length (pre-bend and sweep of the key points are not
modelled).
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..errors import InputFileError
from .section_matrices import (StationSections, asymmetric_entry, matrix_section,
                               not_positive_definite, relabelled, signed_permutation)
from .text import fortran_number, quoted_field, read_text_lines

# BeamDyn's strains and velocities in its order, as (index, sign) of symblade's
BEAMDYN_FROM_SYMBLADE = signed_permutation([(2, 1), (1, -1), (0, 1), (5, 1), (4, -1), (3, 1)])
MARKER = "DISTRIBUTED PROPERTIES"


class BeamDynFileError(InputFileError):
    """A BeamDyn blade or primary input file symblade cannot read."""


def _labelled(lines) -> dict:
    """{label: (line number, value token)} of the 'value label - comment' lines."""
    found = {}
    for number, line in enumerate(lines, 1):
        tokens = line.split()
        if len(tokens) >= 2:
            found.setdefault(tokens[1], (number, tokens[0]))
    return found


def looks_like_beamdyn_blade(text: str) -> bool:
    """True if the text reads like a BeamDyn blade input file (its station count and properties)."""
    return "station_total" in text and MARKER in text.upper()


def _number(path, line, name, token) -> float:
    return fortran_number(path, line, name, token, BeamDynFileError)


def _matrix(path, rows, name, eta) -> np.ndarray:
    """A 6x6 matrix from six (line number, tokens) rows, checked symmetric and positive definite."""
    matrix = np.zeros((6, 6))
    for i, (number, tokens) in enumerate(rows):
        if len(tokens) != 6:
            raise BeamDynFileError(f"{path}:{number}: row {i + 1} of the {name} matrix of station "
                                   f"eta = {eta!r} must hold 6 numbers, got {len(tokens)}")
        for j, token in enumerate(tokens):
            matrix[i, j] = _number(path, number, f"{name} matrix entry [{i + 1},{j + 1}]", token)
    bad = asymmetric_entry(matrix)
    if bad:
        i, j = bad
        raise BeamDynFileError(f"{path}:{rows[i][0]}: the {name} matrix of station eta = {eta!r} "
                               f"must be symmetric: [{i + 1},{j + 1}] = {float(matrix[i, j])!r} but "
                               f"[{j + 1},{i + 1}] = {float(matrix[j, i])!r} (line {rows[j][0]})")
    reason = not_positive_definite((matrix + matrix.T) / 2)
    if reason:
        raise BeamDynFileError(f"{path}:{rows[0][0]}: the {name} matrix of station eta = {eta!r} "
                               f"must be positive definite: {reason}")
    return matrix


def read_beamdyn_stations(path) -> list:
    """[(line number, eta, stiffness, mass), ...] of a blade input file, the matrices as the file
    gives them (BeamDyn's frame and order; checked symmetric within 1e-9 of their largest entry
    and positive definite; symblade.MatrixSection takes their symmetric part)."""
    path = Path(path)
    lines = read_text_lines(path, BeamDynFileError, "BeamDyn blade input file")
    labelled = _labelled(lines)
    if "station_total" not in labelled:
        raise BeamDynFileError(f"{path}: no station_total line (number of blade input stations); "
                               "not a BeamDyn blade input file?")
    line, token = labelled["station_total"]
    count = _number(path, line, "station_total", token)
    if count != int(count) or count < 2:
        raise BeamDynFileError(f"{path}:{line}: station_total must be an integer >= 2, got {token!r}")
    start = next((n for n, text in enumerate(lines, 1) if MARKER in text.upper()), None)
    if start is None:
        raise BeamDynFileError(f"{path}: no '{MARKER}' line before the stations")
    rows = [(n, text.split()) for n, text in enumerate(lines[start:], start + 1) if text.split()]
    stations, index = [], 0
    for station in range(int(count)):
        if index + 13 > len(rows):
            raise BeamDynFileError(f"{path}: station_total = {int(count)} stations announced (line "
                                   f"{line}), the file ends in station {station + 1}")
        number, tokens = rows[index]
        if len(tokens) != 1:
            raise BeamDynFileError(f"{path}:{number}: station {station + 1} must start with its "
                                   f"eta alone on a line, got {' '.join(tokens)!r}")
        eta = _number(path, number, "eta", tokens[0])
        stiffness = _matrix(path, rows[index + 1:index + 7], "stiffness", eta)
        mass = _matrix(path, rows[index + 7:index + 13], "mass", eta)
        stations.append((number, eta, stiffness, mass))
        index += 13
    if index < len(rows):
        number, tokens = rows[index]
        raise BeamDynFileError(f"{path}:{number}: more data after the {int(count)} stations of "
                               f"station_total (line {line}): {' '.join(tokens)!r}")
    first, last = stations[0], stations[-1]
    if first[1] != 0.0:
        raise BeamDynFileError(f"{path}:{first[0]}: the first station's eta must be 0 (the root), "
                               f"got {first[1]!r}")
    if last[1] != 1.0:
        raise BeamDynFileError(f"{path}:{last[0]}: the last station's eta must be 1 (the tip), got "
                               f"{last[1]!r}")
    for previous, station in zip(stations, stations[1:]):
        if station[1] <= previous[1]:
            raise BeamDynFileError(f"{path}:{station[0]}: eta must increase, got {station[1]!r} "
                                   f"after {previous[1]!r}")
    return stations


def read_primary_axis(path) -> tuple:
    """(arc length [m] at each key point, initial_twist [deg] at each key point) of a BeamDyn
    primary input file's key-point table (kp_total rows of kp_xr, kp_yr, kp_zr, initial_twist
    after two header lines)."""
    path = Path(path)
    lines = read_text_lines(path, BeamDynFileError, "BeamDyn primary input file")
    labelled = _labelled(lines)
    if "kp_total" not in labelled:
        raise BeamDynFileError(f"{path}: no kp_total line (number of key points); not a BeamDyn "
                               "primary input file?")
    line, token = labelled["kp_total"]
    count = _number(path, line, "kp_total", token)
    if count != int(count) or count < 2:
        raise BeamDynFileError(f"{path}:{line}: kp_total must be an integer >= 2, got {token!r}")
    header = next((n for n, text in enumerate(lines, 1) if text.split()[:1] == ["kp_xr"]), None)
    if header is None:
        raise BeamDynFileError(f"{path}: no key-point table (a header line starting with kp_xr)")
    points, twists = [], []
    for number in range(header + 2, header + 2 + int(count)):
        if number > len(lines):
            raise BeamDynFileError(f"{path}: kp_total = {int(count)} key points announced, the "
                                   f"file ends after {len(points)}")
        tokens = lines[number - 1].split()
        if len(tokens) < 4:
            raise BeamDynFileError(f"{path}:{number}: a key point reads kp_xr kp_yr kp_zr "
                                   f"initial_twist, got {lines[number - 1].strip()!r}")
        names = ("kp_xr", "kp_yr", "kp_zr", "initial_twist")
        values = [_number(path, number, name, t) for name, t in zip(names, tokens)]
        points.append(values[:3])
        twists.append(values[3])
    steps = np.linalg.norm(np.diff(np.array(points), axis=0), axis=1)
    if np.any(steps <= 0):
        raise BeamDynFileError(f"{path}:{header + 2}: the key points must be distinct, one after "
                               "the other from root to tip")
    return np.concatenate([[0.0], np.cumsum(steps)]), np.array(twists)


def _primary_beside(path: Path):
    """A BeamDyn primary input file in the blade file's folder whose BldFile names it, else None."""
    for candidate in sorted(path.parent.iterdir()):
        if candidate == path or not candidate.is_file() or candidate.suffix.lower() not in (
                ".dat", ".inp", ".txt"):
            continue
        try:
            text = candidate.read_text(errors="replace")
        except OSError:
            continue
        if "kp_total" not in text or "BldFile" not in text:
            continue
        for line in text.splitlines():
            if "BldFile" in line and Path(quoted_field(line, "BldFile")).name == path.name:
                return candidate
    return None


def read_beamdyn_sections(path, length: float | None = None, primary=None) -> StationSections:
    """The stations [m along the axis] and symblade.MatrixSections of a BeamDyn blade input file
    (mapping, length and twist in the module docstring)."""
    path = Path(path)
    stations = read_beamdyn_stations(path)
    if primary is None:
        primary = _primary_beside(path)
    arc = twist = None
    if primary is not None:
        arc, twist = read_primary_axis(primary)
    if length is None:
        if arc is None:
            raise BeamDynFileError(f"{path}: a BeamDyn blade input file does not hold the blade "
                                   "length; give it (length=..., the length of the reference "
                                   "axis) or the BeamDyn primary input file (primary=...)")
        length = float(arc[-1])
    if isinstance(length, bool) or not isinstance(length, (int, float)) or \
            not math.isfinite(length) or length <= 0:
        raise BeamDynFileError(f"{path}: the blade length must be a positive number of metres, "
                               f"got {length!r}")
    positions, sections, sources = [], [], []
    for number, eta, stiffness, mass in stations:
        pitch = 0.0
        if arc is not None:
            pitch = -float(np.interp(eta * arc[-1], arc, twist))
        where = f"{path}:{number}"
        sections.append(matrix_section(relabelled(stiffness, BEAMDYN_FROM_SYMBLADE),
                                       relabelled(mass, BEAMDYN_FROM_SYMBLADE), pitch, where,
                                       BeamDynFileError))
        positions.append(eta * float(length))
        sources.append(where)
    positions[-1] = float(length)
    return StationSections(tuple(positions), tuple(sections), tuple(sources))


def read_beamdyn(path, length: float | None = None, primary=None, hub_radius: float = 0.0):
    """The straight symblade.Blade of a BeamDyn blade input file: ``length`` [m] of the reference
    axis, or the BeamDyn primary input file ``primary`` that gives it and the twist (module
    docstring); ``hub_radius`` [m]."""
    table = read_beamdyn_sections(path, length=length, primary=primary)
    return table.blade(BeamDynFileError, str(path), hub_radius=float(hub_radius))
