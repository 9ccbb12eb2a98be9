"""Reader for NREL BModes v3 blade inputs: the main .bmi file and its section-property table.

Conventions mapped (sources: BModes v3.00 src/BModes.f90, src/Struct.f90, the .bmi labels):

* span: ``sec_loc`` is normalised over the flexible length from the hub, x = sec_loc (radius -
  hub_rad); ``hub_rad`` becomes Blade.hub_radius, ``rot_rpm * rpm_mult`` the rotor speed;
* stiffnesses ``flp_stff``/``edge_stff`` are principal (flap = bending out of the chord plane,
  our EI_flap; edge = our EI_lag), rotated with the structural twist; ``tor_stff`` GJ,
  ``axial_stff`` EA; all with their multipliers;
* mass moments ``flp_iner``/``edge_iner`` per unit length [kg m] are taken about the blade
  reference axis (BModes sums them for the torsional inertia); symblade's are about the centre of
  gravity, so the chordwise offset comes off the edge inertia: mass_inertia_lag = edge_iner -
  mass_den cg_offst^2.  (Read about M instead, the torsion frequencies of the BModes sample fall
  11-16 % below BModes'; about the axis they agree to 0.3 %, docs/validation-blades.md.)
* the section angle is ``bl_thp + str_tw`` [deg] (our pitch_deg, varying along the span);
* ``cg_offst``, ``sc_offst``, ``tc_offst`` are chordwise offsets of M, S and N, positive toward
  the trailing edge; they become eta = -offset (our eta points to the leading edge).  With
  chordwise offsets only, flipping the sign of the offsets or of the twist leaves the frequencies
  unchanged (mirror symmetries of the rotating blade), so neither sign convention can bias a
  comparison.
* the tip mass becomes a TipMass (inertias moved from the tip-section axes to its centre of
  gravity).  BModes takes the three inertias as independent nodal values, which need not make a
  rigid body: the certification case Test02 has a lag inertia (ixx_tip 10 kg m^2, 9.9 about the
  centre of gravity) above torsion + flap (2.4 + 1.75 kg m^2 there), which breaks the triangle
  inequality of principal moments.  ``read_bmodes`` reads such a file as BModes does
  (``TipMass(physical=False)``: the tensor is still positive semi-definite, so the mass matrix
  stays positive definite) and says so with a SymbladeWarning naming the inequality and its
  values; ``strict=True`` refuses it;
* ``precone`` [deg] becomes Blade.precone_deg (hub radius and span along the coned axis, as in
  BModes);
* not supported yet (a clear error): products of inertia of the tip mass, inertia axes
  that differ from the stiffness axes (tw_iner != str_tw), towers and other boundary conditions.
"""
from __future__ import annotations

import warnings
from dataclasses import dataclass
from pathlib import Path

from ..fem.blade import Blade, Section, SectionTable, TipMass
from ..errors import InputError, InputFileError, SymbladeWarning
from .text import fortran_number, is_fortran_number, quoted_field, read_text_lines

SECTION_COLUMNS = ("sec_loc", "str_tw", "tw_iner", "mass_den", "flp_iner", "edge_iner",
                   "flp_stff", "edge_stff", "tor_stff", "axial_stff", "cg_offst", "sc_offst",
                   "tc_offst")
MULTIPLIERS = ("sec_mass_mult", "flp_iner_mult", "lag_iner_mult", "flp_stff_mult",
               "edge_stff_mult", "tor_stff_mult", "axial_stff_mult", "cg_offst_mult",
               "sc_offst_mult", "tc_offst_mult")
# The main file's values in reading order (one per line, the first token).
MAIN_FIELDS = ("echo", "beam_type", "rot_rpm", "rpm_mult", "radius", "hub_rad", "precone", "bl_thp",
               "hub_conn", "modepr", "tab_delim", "mid_node_tw", "tip_mass", "cm_loc", "cm_axial",
               "ixx_tip", "iyy_tip", "izz_tip", "ixy_tip", "izx_tip", "iyz_tip", "id_mat",
               "sec_props_file", *MULTIPLIERS, "nselt")


# Comment lines between the values of a main file.
COMMENT_STARTS = ("-", "=", "*", "Property", "Distance", "END")


def _is_comment(token: str) -> bool:
    """Whether a line starting with ``token`` is a comment: it starts as one (a divider of
    dashes, a heading) and is not a number (a negative value starts with "-" too)."""
    return token.startswith(COMMENT_STARTS) and not is_fortran_number(token)


class BModesFileError(InputFileError):
    """A BModes input or section file symblade cannot read."""


@dataclass(frozen=True)
class BModesInput:
    """A BModes case: the blade, its rotor speed [Hz], and the file's raw values."""

    blade: Blade
    rotor_speed_hz: float
    title: str
    values: dict
    element_locations: tuple  # BModes' own mesh (el_loc) [m from the root]


def _number(path, line, name, token) -> float:
    return fortran_number(path, line, name, token, BModesFileError)


def _read_lines(path: Path) -> list:
    return read_text_lines(path, BModesFileError, "BModes file")


def read_section_properties(path) -> list:
    """Rows of the section table as dicts of SECTION_COLUMNS (units as in the file)."""
    path = Path(path)
    lines = _read_lines(path)
    if len(lines) < 3:
        raise BModesFileError(f"{path}: too short for a BModes section-property file")
    count = _number(path, 2, "n_secs", lines[1].split()[0] if lines[1].split() else "")
    if count != int(count) or count < 2:
        raise BModesFileError(f"{path}:2: n_secs must be a whole number of at least 2 sections "
                              f"(root and tip), got {lines[1].split()[0]!r}")
    header = next((i for i, line in enumerate(lines) if line.split()[:1] == ["sec_loc"]), None)
    if header is None:
        raise BModesFileError(f"{path}: no column header line starting with 'sec_loc'")
    names = lines[header].split()
    missing = [c for c in SECTION_COLUMNS if c not in names]
    if missing:
        raise BModesFileError(f"{path}:{header + 1}: missing column {missing[0]!r}")
    rows = []
    for number, line in enumerate(lines[header + 2:], start=header + 3):
        tokens = line.split()
        if len(rows) == int(count):
            break
        if not tokens:
            continue
        if len(tokens) != len(names):
            # a value too many or too few would shift every later column of the row
            raise BModesFileError(f"{path}:{number}: expected {len(names)} values (the columns of "
                                  f"the header on line {header + 1}), found {len(tokens)}")
        rows.append({name: _number(path, number, name, token) for name, token in zip(names, tokens)})
    if len(rows) != int(count):
        raise BModesFileError(f"{path}: n_secs = {int(count)} but {len(rows)} rows found")
    for k in range(1, len(rows)):
        if rows[k]["sec_loc"] <= rows[k - 1]["sec_loc"]:
            raise BModesFileError(f"{path}: sec_loc must increase, row {k + 1} has "
                                  f"{rows[k]['sec_loc']} after {rows[k - 1]['sec_loc']}")
    if rows[0]["sec_loc"] != 0.0 or rows[-1]["sec_loc"] != 1.0:
        raise BModesFileError(f"{path}: sec_loc must run from 0 to 1, got {rows[0]['sec_loc']} "
                              f"to {rows[-1]['sec_loc']}")
    return rows


def read_bmodes(bmi_path, strict: bool = False) -> BModesInput:
    """Read a BModes main file (and the section file it names) into a symblade blade.

    The blade's properties are linear between the section file's stations; BModes' own
    piecewise-constant discretisation of them is ``bmodes_discretisation(case)``.  BModes takes
    the tip mass's three inertias as independent values: inertias that no rigid body has (one
    principal moment above the sum of the other two) are read as they are with a
    SymbladeWarning naming the inequality, or refused with ``strict=True``."""
    if not isinstance(strict, bool):
        raise InputError(f"read_bmodes strict must be True or False, got {strict!r}")
    path = Path(bmi_path)
    lines = _read_lines(path)
    values, line_of, number = _main_fields(path, lines)
    numeric = {k: _number(path, line_of[k], k, v) for k, v in values.items()
               if k not in ("echo", "tab_delim", "mid_node_tw", "sec_props_file")}
    _check_supported(path, values, numeric, line_of)
    flexible = numeric["radius"] - numeric["hub_rad"]
    section_file = path.parent / values["sec_props_file"].strip("'\"")
    multipliers = {k: numeric[k] for k in MULTIPLIERS}
    stations, sections = [], []
    for k, row in enumerate(read_section_properties(section_file), start=1):
        stations.append(row["sec_loc"] * flexible)
        sections.append(_section(section_file, k, row, multipliers, numeric["bl_thp"]))
    blade = Blade(length=flexible, section=SectionTable(tuple(stations), tuple(sections)),
                  hub_radius=numeric["hub_rad"], tip_mass=_tip_mass(path, numeric, line_of, strict),
                  precone_deg=numeric["precone"])
    rpm = numeric["rot_rpm"] * numeric["rpm_mult"]
    title = lines[1].strip() if len(lines) > 1 else ""
    if numeric["nselt"] != int(numeric["nselt"]) or numeric["nselt"] < 1:
        raise BModesFileError(f"{path}:{line_of['nselt']}: nselt must be a positive integer, got "
                              f"{values['nselt']}")
    locations = _element_locations(path, lines, number, int(numeric["nselt"]))
    return BModesInput(blade=blade, rotor_speed_hz=rpm / 60.0, title=title, values=values,
                       element_locations=tuple(x * flexible for x in locations))


def _main_fields(path, lines):
    """(values, line_of, next line index): the first token of each MAIN_FIELDS line, in order,
    skipping blank and comment lines, and its 1-based line number."""
    values, line_of = {}, {}
    number = 4  # header, title, blank, section comment
    fields = iter(MAIN_FIELDS)
    name = next(fields)
    while number < len(lines):
        tokens = lines[number].split()
        number += 1
        if not tokens or _is_comment(tokens[0]):
            continue
        values[name], line_of[name] = (quoted_field(lines[number - 1], name)
                                       if name == "sec_props_file" else tokens[0]), number
        try:
            name = next(fields)
        except StopIteration:
            break
    else:
        raise BModesFileError(f"{path}: ends before {name}")
    return values, line_of, number


def _check_supported(path, values, numeric, line_of):
    """Refuse the inputs symblade does not model, naming the line."""
    if numeric["beam_type"] != 1:
        raise BModesFileError(f"{path}:{line_of['beam_type']}: beam_type {values['beam_type']} "
                              "(tower) is not supported; symblade reads blades (beam_type 1)")
    if numeric["hub_conn"] != 1:
        raise BModesFileError(f"{path}:{line_of['hub_conn']}: hub_conn {values['hub_conn']} is not "
                              "supported; symblade's blades are cantilevered (hub_conn 1)")
    for key in ("ixy_tip", "izx_tip", "iyz_tip"):
        if numeric[key] != 0.0:
            raise BModesFileError(f"{path}:{line_of[key]}: {key} = {values[key]}: products of "
                                  "inertia of the tip mass are not supported (their BModes sign "
                                  "convention is not documented)")
    if numeric["radius"] - numeric["hub_rad"] <= 0:
        raise BModesFileError(f"{path}:{line_of['radius']}: radius {numeric['radius']} must exceed "
                              f"hub_rad {numeric['hub_rad']}")


def _section(section_file, k, row, m, pitch_deg):
    """The Section of row ``k`` of the section file, its multipliers ``m`` applied; the edge
    inertia is BModes' about the reference axis, symblade's about the centre of gravity."""
    if abs(row["tw_iner"] - row["str_tw"]) > 1e-9:
        raise BModesFileError(f"{section_file}: row {k}: tw_iner {row['tw_iner']} differs from "
                              f"str_tw {row['str_tw']}; inertia axes apart from the stiffness "
                              "axes are not supported")
    mass = row["mass_den"] * m["sec_mass_mult"]
    cg = row["cg_offst"] * m["cg_offst_mult"]
    edge_inertia = row["edge_iner"] * m["lag_iner_mult"] - mass * cg * cg
    if edge_inertia < 0:
        raise BModesFileError(f"{section_file}: row {k}: edge_iner {row['edge_iner']} is below "
                              f"the offset mass's own mass_den cg_offst^2 = {mass * cg * cg:.6g}")
    try:
        return Section(
            mass_per_length=mass,
            EA=row["axial_stff"] * m["axial_stff_mult"],
            EI_flap=row["flp_stff"] * m["flp_stff_mult"],
            EI_lag=row["edge_stff"] * m["edge_stff_mult"],
            GJ=row["tor_stff"] * m["tor_stff_mult"],
            mass_inertia_flap=row["flp_iner"] * m["flp_iner_mult"],
            mass_inertia_lag=edge_inertia,
            center_of_gravity=(-cg, 0.0),
            shear_center=(-row["sc_offst"] * m["sc_offst_mult"], 0.0),
            neutral_axis=(-row["tc_offst"] * m["tc_offst_mult"], 0.0),
            pitch_deg=pitch_deg + row["str_tw"])
    except ValueError as error:
        raise BModesFileError(f"{section_file}: row {k}: {error}") from None


def _tip_mass(path, numeric, line_of, strict):
    """BModes' tip mass: inertias about the tip-section reference axes (izz torsion about the
    span, iyy flap about the chordwise axis, ixx lag about the flapwise axis), moved to the body's
    centre of gravity (offset cm_loc chordwise toward the trailing edge, cm_axial along the span).
    Inertias that make no rigid body are BModes' independent nodal values: a warning, or with
    ``strict`` the error."""
    mass = numeric["tip_mass"]
    if mass == 0.0 and not any(numeric[k] for k in ("ixx_tip", "iyy_tip", "izz_tip")):
        return None
    chord, axial = -numeric["cm_loc"], numeric["cm_axial"]
    inertia = (numeric["izz_tip"] - mass * chord * chord,  # about the span: chordwise offset
               numeric["iyy_tip"] - mass * axial * axial,  # about the chordwise axis
               numeric["ixx_tip"] - mass * (chord * chord + axial * axial),  # the flapwise axis
               0.0, 0.0, 0.0)
    where = f"{path}:{line_of['tip_mass']}"
    violation = TipMass.triangle_violation(inertia)
    try:
        tip = TipMass(mass, center=(axial, chord, 0.0), inertia=inertia,
                      physical=strict or violation is None)
    except ValueError as error:
        raise BModesFileError(f"{where}: the tip mass and its inertias (ixx_tip, iyy_tip, "
                              f"izz_tip) do not make a rigid body: {error}") from None
    if violation is not None:
        named = violation.replace("Ixx", "torsion").replace("Iyy", "flap").replace("Izz", "lag")
        warnings.warn(f"{where}: the tip inertias ixx_tip = {numeric['ixx_tip']:g}, iyy_tip = "
                      f"{numeric['iyy_tip']:g}, izz_tip = {numeric['izz_tip']:g} kg m^2 (about "
                      f"the centre of gravity: torsion {inertia[0]:.6g}, flap {inertia[1]:.6g}, "
                      f"lag {inertia[2]:.6g}) break the triangle inequality of principal "
                      f"moments, {named} kg m^2, so no rigid body has them; read as BModes' "
                      "independent nodal inertias (read_bmodes(..., strict=True) refuses them)",
                      SymbladeWarning, stacklevel=3)
    return tip


def bmodes_discretisation(case: BModesInput) -> Blade:
    """The blade as BModes discretises it: every property constant over each of its elements
    (el_loc) at the element-midpoint value, the structural twist still linear (BModes
    interpolates it at its Gauss points).  ``case.blade``, what ``read_bmodes`` returns, is
    instead linear between the section file's stations.  Solve this one with a mesh whose nodes
    include el_loc (e.g. 100 elements for the sample's multiples of 0.08 and 0.1) and
    ``coriolis=False`` to reproduce BModes' own numbers; the difference to ``case.blade`` is
    BModes' discretisation error (on the sample blade the linear properties put the bending
    frequencies 1.6 to 7 % higher: docs/validation-blades.md)."""
    from dataclasses import replace

    from ..fem.blade import interpolated_section

    table = case.blade.section
    stations, sections = [], []
    edges = case.element_locations
    for a, b in zip(edges[:-1], edges[1:]):
        middle = interpolated_section(table, 0.5 * (a + b))
        gap = 1e-9 * case.blade.length  # a step between elements, resolved at a shared node
        for x in ((a + gap) if stations else a, b):
            stations.append(x)
            sections.append(replace(middle, pitch_deg=interpolated_section(table, x).pitch_deg))
    return Blade(case.blade.length, SectionTable(tuple(stations), tuple(sections)),
                 case.blade.hub_radius, case.blade.tip_mass, case.blade.precone_deg)


def _element_locations(path, lines, start, count):
    """The nselt + 1 normalised element boundaries following nselt (over one or more lines)."""
    tokens = []
    for number in range(start, len(lines)):
        words = lines[number].split()
        if words and not _is_comment(words[0]):
            tokens += [(number + 1, w) for w in words]
        if len(tokens) >= count + 1:
            break
    if len(tokens) < count + 1:
        raise BModesFileError(f"{path}: el_loc needs {count + 1} values, found {len(tokens)}")
    tokens = tokens[:count + 1]
    locations = [_number(path, n, "el_loc", w) for n, w in tokens]
    # the element boundaries as fractions of the flexible length, from the root to the tip
    for end, (index, expected) in (("first", (0, 0.0)), ("last", (-1, 1.0))):
        if locations[index] != expected:
            raise BModesFileError(f"{path}:{tokens[index][0]}: the {end} el_loc must be "
                                  f"{expected:g}, got {tokens[index][1]}")
    for k in range(1, len(locations)):
        if not locations[k] > locations[k - 1]:
            raise BModesFileError(f"{path}:{tokens[k][0]}: el_loc must increase, got "
                                  f"{tokens[k][1]} after {tokens[k - 1][1]}")
    return locations
