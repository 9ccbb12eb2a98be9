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

Span, axis and twist: the blade file holds neither the blade length nor the axis.  The BeamDyn
primary input file ``primary`` (or one beside the blade file whose ``BldFile`` names it) holds
both: the key points (kp_xr, kp_yr, kp_zr) [m] of the blade reference axis in the blade frame of
the matrices' IEC convention (x_r toward the suction side: the upwind pre-bend is negative, y_r
toward the trailing edge, z_r along the pitch axis; BeamDyn Users Guide, blade coordinate
system, and the IEA 15 MW key points, which are the WindIO reference axis of the same blade),
and ``initial_twist`` [deg] at the key points, a rotation about -z_r (IEC).  symblade's axis is
the ReferenceAxis through ``(kp_zr, -kp_yr, kp_xr)`` (Akima splines, as BeamDyn fits a spline
through its key points) with the twist ``-initial_twist`` (symblade.io.section_matrices,
iec_reference_axis); eta is the non-dimensional arc length along it (station = eta * the axis'
arc length).  ``read_beamdyn`` returns that curved blade, the twist on the axis (each section's
frame ``A(s) Q_x(-initial_twist)``, the frame BeamDyn turns its matrices into).  Without a primary file
the blade is straight, ``length`` [m] long, the sections in their own frames (pitch_deg 0).
``read_beamdyn_sections`` gives the sections as a straight blade takes them: pitch_deg =
-initial_twist at the station.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..errors import InputError, InputFileError
from ..fem.axis import ReferenceAxis
from .section_matrices import (StationSections, asymmetric_entry, iec_reference_axis,
                               matrix_section, not_positive_definite, relabelled,
                               signed_permutation)
from .text import (fortran_number, given_numbers, is_fortran_number, named_file, quoted_field,
                   read_text_lines)

# BeamDyn's strains and velocities in its order, as (index, sign) of symblade's
BEAMDYN_FROM_SYMBLADE = signed_permutation([(2, 1), (1, -1), (0, 1), (5, 1), (4, -1), (3, 1)])
MARKER = "DISTRIBUTED PROPERTIES"


def _has_marker(text: str) -> bool:
    """Whether ``text`` holds MARKER, in any case and with any white space between its words."""
    return MARKER in " ".join(text.upper().split())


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
    return "station_total" in text and _has_marker(text)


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
    start = next((n for n, text in enumerate(lines, 1) if _has_marker(text)), None)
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


def read_primary_axis(path) -> ReferenceAxis:
    """The blade reference axis of a BeamDyn primary input file: its key-point table (kp_total
    rows of kp_xr, kp_yr, kp_zr, initial_twist after two header lines) as a symblade
    ReferenceAxis (module docstring: points (kp_zr, -kp_yr, kp_xr), twist -initial_twist)."""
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
        if len(tokens) != 4:
            raise BeamDynFileError(f"{path}:{number}: a key point reads the 4 values kp_xr kp_yr "
                                   f"kp_zr initial_twist, found {len(tokens)}: "
                                   f"{lines[number - 1].strip()!r}")
        names = ("kp_xr", "kp_yr", "kp_zr", "initial_twist")
        values = [_number(path, number, name, t) for name, t in zip(names, tokens)]
        points.append(values[:3])
        twists.append(values[3])
    after = header + 2 + int(count)
    if after <= len(lines) and _numeric_row(lines[after - 1], 4):
        raise BeamDynFileError(f"{path}:{after}: kp_total = {int(count)} key points announced "
                               f"(line {line}), but the table goes on with another one: "
                               f"{lines[after - 1].strip()!r}")
    try:
        return iec_reference_axis(points, twists)
    except InputError as error:
        raise BeamDynFileError(f"{path}:{header + 2}: the key points (kp_xr, kp_yr, kp_zr) are "
                               f"no reference axis: {error}") from None


def _numeric_row(text: str, count: int) -> bool:
    """Whether ``text`` is ``count`` numbers (Fortran's 1.0D+03 form included) and nothing else."""
    tokens = text.split()
    return len(tokens) == count and all(is_fortran_number(t) for t in tokens)


def looks_like_beamdyn_primary(text: str) -> bool:
    """True if the text reads like a BeamDyn primary input file (key points and a blade file)."""
    return "kp_total" in text and "BldFile" in text


def primary_blade_file(path) -> Path:
    """The blade input file a BeamDyn primary input file names (``BldFile``): as written,
    relative to the primary file's folder, else by its bare name beside the primary file."""
    path = Path(path)
    for number, line in enumerate(read_text_lines(path, BeamDynFileError,
                                                  "BeamDyn primary input file"), 1):
        if "BldFile" in line.split():
            return named_file(path, number, "BldFile", quoted_field(line, "BldFile"),
                              BeamDynFileError)
    raise BeamDynFileError(f"{path}: no BldFile line (the blade input file); not a BeamDyn "
                           "primary input file?")


def _primary_beside(path: Path):
    """A BeamDyn primary input file in the blade file's folder whose BldFile names it, else None."""
    try:
        candidates = sorted(path.parent.iterdir())
    except OSError as error:  # (a folder that does not exist, or cannot be listed)
        raise BeamDynFileError(f"{path}: cannot read ({error.strerror or error})") from None
    for candidate in candidates:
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


def _primary_of(path: Path, primary):
    """The reference axis of the primary file given, or of one found beside the blade file, or
    None."""
    if primary is None:
        primary = _primary_beside(path)
    return None if primary is None else read_primary_axis(primary)


def _sections_along(path: Path, length: float, axis) -> StationSections:
    """The stations eta * length [m] and their MatrixSections in BeamDyn's twisted frames
    (pitch_deg: the axis' twist at the station, 0 without an axis)."""
    positions, sections, sources = [], [], []
    for number, eta, stiffness, mass in read_beamdyn_stations(path):
        pitch = 0.0 if axis is None else float(axis.twist_at(eta * axis.length)[0])
        where = f"{path}:{number}"
        sections.append(matrix_section(relabelled(stiffness, BEAMDYN_FROM_SYMBLADE),
                                       relabelled(mass, BEAMDYN_FROM_SYMBLADE), pitch, where,
                                       BeamDynFileError))
        positions.append(eta * float(length))
        sources.append(where)
    positions[-1] = float(length)
    return StationSections(tuple(positions), tuple(sections), tuple(sources))


def _checked_length(path: Path, length) -> float:
    if isinstance(length, bool) or not isinstance(length, (int, float)) or \
            not math.isfinite(length) or length <= 0:
        raise BeamDynFileError(f"{path}: the blade length must be a positive number of metres, "
                               f"got {length!r}")
    return float(length)


def read_beamdyn_sections(path, length: float | None = None, primary=None) -> StationSections:
    """The stations [m along the axis] and symblade.MatrixSections of a BeamDyn blade input file
    in their twisted frames, as a straight blade takes them (mapping, length and twist in the
    module docstring)."""
    path = Path(path)
    axis = _primary_of(path, primary)
    if length is None:
        if axis is None:
            raise BeamDynFileError(f"{path}: a BeamDyn blade input file does not hold the blade "
                                   "length; give it (length=..., the length of the reference "
                                   "axis) or the BeamDyn primary input file (primary=...)")
        length = axis.length
    return _sections_along(path, _checked_length(path, length), axis)


def read_beamdyn(path, length: float | None = None, primary=None, hub_radius: float = 0.0):
    """The symblade.Blade of a BeamDyn blade input file (module docstring): along the curved
    reference axis of the BeamDyn primary input file ``primary`` (or the one found beside the
    blade file), with the twist on the axis; without a primary file, straight, ``length`` [m]
    long.  With a primary file, ``length`` may be given only as the axis' arc length (within
    0.01 %, the digits of the key points); ``hub_radius`` [m]."""
    path = Path(path)
    given_numbers(path, length=length, hub_radius=hub_radius)
    axis = _primary_of(path, primary)
    if axis is None:
        table = read_beamdyn_sections(path, length=length)
        return table.blade(BeamDynFileError, str(path), hub_radius=float(hub_radius))
    if length is not None and abs(_checked_length(path, length) - axis.length) > \
            1e-4 * axis.length:
        raise BeamDynFileError(f"{path}: length={length!r} m, but the reference axis of the "
                               f"BeamDyn primary input file is {axis.length!r} m long (leave "
                               "length out)")
    curved = _sections_along(path, axis.length, axis).on_axis(axis)
    return curved.blade(BeamDynFileError, str(path), axis=axis, hub_radius=float(hub_radius))
