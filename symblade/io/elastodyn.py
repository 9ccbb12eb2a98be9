"""Reader of OpenFAST ElastoDyn blade files, and the writer of their mode-shape section.

The distributed blade properties table of an ElastoDyn blade file (OpenFAST documentation,
"ElastoDyn Users Guide and Theory Manual", blade input file: columns BlFract, PitchAxis,
StrcTwst, BMassDen, FlpStff, EdgStff, optionally more) maps to a symblade SectionTable:

* span: ``BlFract`` is the fraction of the flexible blade length, x = BlFract * length; the
  length (TipRad - HubRad of the main ElastoDyn file) is not in the blade file: it is given as
  ``length``, or read from a main ElastoDyn file beside the blade file that names it as a
  ``BldFile`` (``TipRad``, ``HubRad``, ``PreCone(1)``);
* ``BMassDen`` [kg/m] is mass_per_length (times ``AdjBlMs``);
* ``FlpStff``, ``EdgStff`` [N m^2] are the principal bending stiffnesses EI_flap, EI_lag (times
  ``AdjFlSt``, ``AdjEdSt``), about axes rotated by the structural twist ``StrcTwst`` [deg], which
  becomes the section's pitch_deg;
* ElastoDyn's blade is rigid in torsion and extension and has no section offsets or rotary
  inertia: symblade needs a torsional and an axial stiffness and a torsional inertia, so the
  reader uses stiff defaults that keep those motions far above the bending modes:
  GJ = TORSION_FACTOR * max(FlpStff, EdgStff), EA = AXIAL_FACTOR * max(FlpStff, EdgStff) / (1 m)^2,
  and section mass moments (flap and lag alike) mass_per_length * GYRATION_RADIUS^2; all offsets
  zero.  Without offsets torsion and extension do not couple to bending: the bending
  frequencies of the IEA 15 MW blade do not change (1e-15 relative) when GJ and EA are made ten
  times stiffer or softer; the rotary inertia moves them by 1.3e-5 against a ten times smaller
  GYRATION_RADIUS (tests/test_elastodyn.py checks the first);
* ``PitchAxis`` (the chordwise position of the pitch axis, for the aerodynamics) is read and
  checked but not used.

The mode-shape section (BldFl1Sh(2..6), BldFl2Sh(2..6), BldEdgSh(2..6)) holds the coefficients of
x^2 .. x^6 of the polynomial mode shapes; ``read_mode_shapes`` returns them,
``format_mode_shapes`` writes new ones in the same layout and ``patch_mode_shapes`` puts new ones
into the file's own lines, every other byte kept.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from ..errors import InputFileError
from ..fem.blade import Blade, Section, SectionTable
from .text import fortran_number, given_numbers, named_file, quoted_field, read_text_lines

COLUMNS = ("BlFract", "PitchAxis", "StrcTwst", "BMassDen", "FlpStff", "EdgStff")
ADJUSTMENTS = ("AdjBlMs", "AdjFlSt", "AdjEdSt")
MODE_SHAPES = ("BldFl1Sh", "BldFl2Sh", "BldEdgSh")
MODE_TITLES = {"BldFl1Sh": "Flap mode 1", "BldFl2Sh": "Flap mode 2", "BldEdgSh": "Edge mode 1"}
TORSION_FACTOR = 100.0
AXIAL_FACTOR = 1.0e4
GYRATION_RADIUS = 0.05  # m


class ElastoDynFileError(InputFileError):
    """An ElastoDyn blade file symblade cannot read."""


def _read_lines(path: Path) -> list:
    # UTF-8, else Latin-1 (the degree signs and accents of older files); binary data refused
    return read_text_lines(path, ElastoDynFileError, "blade file (ElastoDyn)")


def _number(path, line, name, token) -> float:
    return fortran_number(path, line, name, token, ElastoDynFileError)


def _labelled(lines) -> dict:
    """{label: (line number, value token)} of the 'value label - comment' lines."""
    found = {}
    for number, line in enumerate(lines, 1):
        tokens = line.split()
        if len(tokens) >= 2 and not tokens[0].startswith("--"):
            found.setdefault(tokens[1], (number, tokens[0]))
    return found


def looks_like_elastodyn_blade(path) -> bool:
    """True if the file reads like an ElastoDyn blade file (its properties header)."""
    try:
        with open(path, errors="replace") as handle:
            head = handle.read(20000)
    except OSError:
        return False
    return "NBlInpSt" in head and "BlFract" in head


def _header_row(path, lines):
    for number, line in enumerate(lines, 1):
        tokens = line.split()
        if tokens[:1] == ["BlFract"]:
            if tuple(tokens[:len(COLUMNS)]) != COLUMNS:
                raise ElastoDynFileError(f"{path}:{number}: the distributed blade properties "
                                         f"must start with the columns {', '.join(COLUMNS)}, got "
                                         f"{', '.join(tokens[:len(COLUMNS)])}")
            return number
    raise ElastoDynFileError(f"{path}: no distributed blade properties table (a header line "
                             "starting with BlFract)")


def read_properties(path) -> list:
    """[(line number, {column: value}), ...] of the distributed blade properties table."""
    path = Path(path)
    lines = _read_lines(path)
    labelled = _labelled(lines)
    if "NBlInpSt" not in labelled:
        raise ElastoDynFileError(f"{path}: no NBlInpSt line (number of blade input stations); "
                                 "not an ElastoDyn blade file?")
    line, token = labelled["NBlInpSt"]
    count = _number(path, line, "NBlInpSt", token)
    if count != int(count) or count < 2:
        raise ElastoDynFileError(f"{path}:{line}: NBlInpSt must be an integer >= 2, got {token!r}")
    header = _header_row(path, lines)
    columns = len(lines[header - 1].split())
    rows, number = [], header + 1  # the units line follows the header
    for _ in range(int(count)):
        number += 1
        if number > len(lines):
            raise ElastoDynFileError(f"{path}: NBlInpSt = {int(count)} stations announced, the "
                                     f"file ends after {len(rows)}")
        values = lines[number - 1].split()
        if len(values) != columns:
            # a value too many or too few would shift every later column of the row
            raise ElastoDynFileError(f"{path}:{number}: {columns} columns expected (the header "
                                     f"on line {header}: {' '.join(lines[header - 1].split())}), "
                                     f"found {len(values)}")
        rows.append((number, {name: _number(path, number, name, token)
                              for name, token in zip(COLUMNS, values)}))
    return rows


def read_mode_shapes(path) -> dict:
    """{"BldFl1Sh": (c2, ..., c6), "BldFl2Sh": ..., "BldEdgSh": ...} of an ElastoDyn blade file."""
    path = Path(path)
    labelled = _labelled(_read_lines(path))
    shapes = {}
    for name in MODE_SHAPES:
        coefficients = []
        for power in range(2, 7):
            label = f"{name}({power})"
            if label not in labelled:
                raise ElastoDynFileError(f"{path}: no {label} line")
            line, token = labelled[label]
            coefficients.append(_number(path, line, label, token))
        shapes[name] = tuple(coefficients)
    return shapes


def _main_file_geometry(path: Path):
    """(TipRad - HubRad, HubRad, PreCone(1)) from a main ElastoDyn file in the blade file's
    folder whose BldFile names it, else None."""
    for candidate in sorted(path.parent.glob("*.dat")):
        if candidate == path:
            continue
        try:
            text = candidate.read_text(errors="replace")
        except OSError:
            continue
        if "TipRad" not in text or path.name not in text:
            continue
        labelled = _labelled(text.splitlines())
        try:
            tip = _number(candidate, labelled["TipRad"][0], "TipRad", labelled["TipRad"][1])
            hub = _number(candidate, labelled["HubRad"][0], "HubRad", labelled["HubRad"][1])
        except KeyError:
            continue
        return tip - hub, hub, _precone(candidate, labelled)
    return None


def _precone(path, labelled) -> float:
    """PreCone(1) [deg] of a main ElastoDyn file's labelled lines (0 where it has none)."""
    if "PreCone(1)" not in labelled:
        return 0.0
    line, token = labelled["PreCone(1)"]
    cone = _number(path, line, "PreCone(1)", token)
    if not abs(cone) <= 90.0:  # (named here: the blade's precone_deg is derived)
        raise ElastoDynFileError(f"{path}:{line}: PreCone(1) must lie within +-90 deg, got "
                                 f"{cone!r}")
    return cone


MAIN_FIELDS = ("TipRad", "HubRad")


@dataclass(frozen=True)
class ElastoDynMain:
    """What a main ElastoDyn input file says about its first blade: the blade file it names
    (``BldFile1`` or ``BldFile(1)``, resolved beside the main file), ``TipRad``, ``HubRad`` [m],
    ``PreCone(1)`` [deg] and the initial or fixed rotor speed ``RotSpeed`` [rpm] (None where the
    file has no RotSpeed line)."""

    path: Path
    blade_file: Path
    tip_radius: float
    hub_radius: float
    precone_deg: float
    rotor_speed_rpm: float | None

    @property
    def length(self) -> float:
        """The flexible blade length TipRad - HubRad [m]."""
        return self.tip_radius - self.hub_radius


def looks_like_elastodyn_main(text: str) -> bool:
    """True if the text reads like a main ElastoDyn input file (rotor radii and a blade file)."""
    return all(name in text for name in MAIN_FIELDS) and "BldFile" in text


def _blade_file_of(path: Path, lines) -> Path:
    """The first blade's file named by a main ElastoDyn file: as written (relative to the main
    file's folder), else by its bare name beside the main file (a file copied out of its tree)."""
    for number, line in enumerate(lines, 1):
        labels = [t for t in line.split() if t.startswith("BldFile")]
        if labels and labels[0] in ("BldFile1", "BldFile(1)", "BldFile"):
            return named_file(path, number, labels[0], quoted_field(line, labels[0]),
                              ElastoDynFileError)
    raise ElastoDynFileError(f"{path}: no BldFile1 line (the first blade's file); not a main "
                             "ElastoDyn input file?")


def read_elastodyn_main(path) -> ElastoDynMain:
    """The first blade's file and geometry of a main ElastoDyn input file (ElastoDynMain)."""
    path = Path(path)
    lines = _read_lines(path)
    labelled = _labelled(lines)
    values = {}
    for name in (*MAIN_FIELDS, "RotSpeed"):
        if name in labelled:
            line, token = labelled[name]
            values[name] = _number(path, line, name, token)
        elif name in MAIN_FIELDS:
            raise ElastoDynFileError(f"{path}: no {name} line; not a main ElastoDyn input file?")
    if not values["HubRad"] >= 0:
        raise ElastoDynFileError(f"{path}:{labelled['HubRad'][0]}: HubRad must be >= 0, got "
                                 f"{values['HubRad']!r}")
    if not values["TipRad"] > values["HubRad"]:
        raise ElastoDynFileError(f"{path}:{labelled['TipRad'][0]}: TipRad must exceed HubRad "
                                 f"(the blade length is TipRad - HubRad), got TipRad "
                                 f"{values['TipRad']!r}, HubRad {values['HubRad']!r}")
    precone = _precone(path, labelled)
    return ElastoDynMain(path, _blade_file_of(path, lines), values["TipRad"], values["HubRad"],
                         precone, values.get("RotSpeed"))


def read_elastodyn(path, length: float | None = None, hub_radius: float | None = None,
                   precone_deg: float | None = None) -> Blade:
    """The blade of an ElastoDyn blade file (mapping in the module docstring).

    ``length`` [m]: the flexible blade length (TipRad - HubRad); ``hub_radius`` [m] (HubRad) and
    ``precone_deg`` [deg] (PreCone).  Those not given come from a main ElastoDyn file beside the
    blade file that names it; without one, ``length`` is required (hub radius and precone 0).
    """
    path = Path(path)
    given_numbers(path, length=length, hub_radius=hub_radius, precone_deg=precone_deg)
    rows = read_properties(path)
    lines = _read_lines(path)
    labelled = _labelled(lines)
    factors = {}
    for name in ADJUSTMENTS:
        if name in labelled:
            line, token = labelled[name]
            factors[name] = _number(path, line, name, token)
            if factors[name] <= 0:
                raise ElastoDynFileError(f"{path}:{line}: {name} must be positive, got {token!r}")
        else:
            factors[name] = 1.0
    geometry = None
    if length is None or hub_radius is None or precone_deg is None:
        geometry = _main_file_geometry(path)
    if length is None:
        if geometry is None:
            raise ElastoDynFileError(f"{path}: an ElastoDyn blade file does not hold the blade "
                                     "length; give it (length=..., TipRad - HubRad of the main "
                                     "ElastoDyn file)")
        length = geometry[0]
    hub_radius = hub_radius if hub_radius is not None else (geometry[1] if geometry else 0.0)
    precone_deg = precone_deg if precone_deg is not None else (geometry[2] if geometry else 0.0)
    if not (isinstance(length, (int, float)) and math.isfinite(length) and length > 0):
        raise ElastoDynFileError(f"{path}: the blade length must be a positive number of metres, "
                                 f"got {length!r}")
    first_line, first = rows[0]
    if first["BlFract"] != 0.0:
        raise ElastoDynFileError(f"{path}:{first_line}: BlFract must start at 0 (the root), got "
                                 f"{first['BlFract']!r}")
    last_line, last = rows[-1]
    if last["BlFract"] != 1.0:
        raise ElastoDynFileError(f"{path}:{last_line}: BlFract must end at 1 (the tip), got "
                                 f"{last['BlFract']!r}")
    stations, sections = [], []
    for number, row in rows:
        if stations and row["BlFract"] * length <= stations[-1]:
            raise ElastoDynFileError(f"{path}:{number}: BlFract must increase, got "
                                     f"{row['BlFract']!r} after {stations[-1] / length!r}")
        for name in ("BMassDen", "FlpStff", "EdgStff"):
            if row[name] <= 0:
                raise ElastoDynFileError(f"{path}:{number}: {name} must be positive, got "
                                         f"{row[name]!r}")
        mass = row["BMassDen"] * factors["AdjBlMs"]
        flap = row["FlpStff"] * factors["AdjFlSt"]
        edge = row["EdgStff"] * factors["AdjEdSt"]
        stiffest = max(flap, edge)
        rotary = mass * GYRATION_RADIUS**2
        try:
            section = Section(mass_per_length=mass, EA=AXIAL_FACTOR * stiffest, EI_flap=flap,
                              EI_lag=edge, GJ=TORSION_FACTOR * stiffest, mass_inertia_flap=rotary,
                              mass_inertia_lag=rotary, pitch_deg=row["StrcTwst"])
        except ValueError as error:
            raise ElastoDynFileError(f"{path}:{number}: {error}") from None
        stations.append(row["BlFract"] * length)
        sections.append(section)
    stations[-1] = float(length)
    try:
        return Blade(length=float(length), section=SectionTable(tuple(stations), tuple(sections)),
                     hub_radius=float(hub_radius), precone_deg=float(precone_deg))
    except ValueError as error:
        raise ElastoDynFileError(f"{path}: {error}") from None


def format_mode_shapes(coefficients: dict) -> str:
    """The BLADE MODE SHAPES section of an ElastoDyn blade file for {name: (c2, ..., c6)}."""
    lines = ["---------------------- BLADE MODE SHAPES ---------------------------------------"]
    for name in MODE_SHAPES:
        for power, value in zip(range(2, 7), coefficients[name]):
            title = MODE_TITLES[name] + "," if power == 2 else " " * (len(MODE_TITLES[name]) + 1)
            lines.append(f"{value!r:<22} {name}({power}) - {title} coeff of x^{power}")
    return "\n".join(lines) + "\n"


def mode_shapes_file(path) -> Path:
    """The file holding a deck's blade mode shapes: the blade file a main ElastoDyn file names
    (BldFile1), or ``path`` itself for a blade file."""
    path = Path(path)
    text = "\n".join(_read_lines(path))
    return read_elastodyn_main(path).blade_file if looks_like_elastodyn_main(text) else path


def patch_mode_shapes(path, coefficients: dict) -> bytes:
    """The bytes of the ElastoDyn blade file ``path`` with the values of its BldFl1Sh(2..6),
    BldFl2Sh(2..6) and BldEdgSh(2..6) lines replaced by ``coefficients`` ({name: (c2, ..., c6)},
    written as Python's shortest exact repr), every other byte unchanged: the value token is
    padded with blanks to its old width where the new one is shorter, so the labels stay in
    their columns."""
    path = Path(path)
    _read_lines(path)  # refuses what is not a text file, with the reader's message
    lines = path.read_bytes().splitlines(keepends=True)
    wanted = {f"{name}({power})".encode(): repr(float(value)).encode()
              for name in MODE_SHAPES for power, value in zip(range(2, 7), coefficients[name])}
    for number, line in enumerate(lines):
        tokens = line.split()
        if len(tokens) < 2 or tokens[1] not in wanted:
            continue
        old = tokens[0]
        start = line.index(old)
        gap_end = line.index(tokens[1], start + len(old))
        new = wanted.pop(tokens[1])
        # the label where it was where the value fits, else one blank after the value
        end = max(start + len(new) + 1, gap_end)
        lines[number] = line[:start] + new.ljust(end - start) + line[gap_end:]
    if wanted:
        raise ElastoDynFileError(f"{path}: no {next(iter(wanted)).decode()} line (the BLADE MODE "
                                 "SHAPES section)")
    return b"".join(lines)
