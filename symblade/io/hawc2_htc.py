"""Reader for the blade axis of a HAWC2 model file (.htc): c2_def, st file, hub radius, cone.

The htc syntax: blocks ``begin NAME; ... end NAME;``, one command per line terminated by ``;``,
everything after the ``;`` (and every line starting with one) a comment.  Read here:

* ``main_body`` with ``name BODY``: its ``timoschenko_input`` (``filename``, ``set main sub``,
  ``fpm``), its structural damping ``damping_posdef Mx My Mz Kx Ky Kz`` or ``damping_aniso``
  (the same six numbers, HAWC2's form for fully populated sections; symblade.Damping.hawc2
  says what they mean) and its ``c2_def`` (``nsec n`` and n lines ``sec i x y z twist``); a body that is
  ``copy_main_body OTHER`` is OTHER's;
* ``orientation``: the ``relative`` block whose ``body2`` (or ``mbdy2``, the later HAWC2
  spelling, as in the IEA 15 MW model) is the blade names the hub body (``body1 HUB last``); the
  hub radius is the length of the hub's c2_def; the cone is the rotation about x of the trailing
  ``body2_eulerang`` (``mbdy2_eulerang``) lines of the hub's own relative block (each with no y
  or z angle), plus those of the blade's.

HAWC2's conventions, as the open CASEToolBox translator of HAWC2 models
(casestab/HAWC2_blade_translator.py: chord_coordinate_system_in_HAWC2) and DTU's Wind Energy
Toolbox (wetb, "twist ... negative when leading edge is twisted towards wind") use them, and as
the DTU 10 MW model confirms (pre-bend and cone both move the tip upwind, -y):

* body coordinates: z along the blade from root to tip, y flapwise (downwind in the rotor), x
  chordwise toward the leading edge; c2_def gives the half-chord point (x, y, z) [m] and the twist
  [deg], a right-handed rotation about z (from x toward y: a positive twist turns the leading edge
  downwind);
* symblade's blade frame is the cyclic relabelling (x, y, z)_symblade = (z, x, y)_HAWC2 of the
  st reader (symblade.io.hawc2): span, lag toward the leading edge (the direction the blade moves
  for a rotor turning right-handed about the downwind axis), flap downwind; a HAWC2 twist is
  then a positive symblade twist (symblade.ReferenceAxis), and the section's total angle about
  the axis' tangent is twist + the st file's structural pitch (CASEToolBox: angle_ref = twist +
  pitch);
* the cone angle rotates the hub's frame about its x: +2.5 deg turns the blade's z toward -y
  (upwind); in symblade's frame, whose z is HAWC2's downwind y, that is precone_deg = -cone.

The ``begin aero`` block (``nblades``, ``link``, ``ae_filename``, ``pc_filename``, ``ae_sets``)
gives ``HAWC2Axis.aerodynamics()`` (symblade.io.hawc2_aero reads the ae and pc files), the
operation file beside the htc (or a ``hawcstab2`` block's ``operational_data_filename``)
``HAWC2Axis.operation()``.

The axis' section frames follow HAWC2's c2_def convention (symblade.fem.axis: the flap axis
normal to the tangent with no chordwise component).

The st file's radius r: HAWC2 defines it as the "curved length distance from main_body node 1"
(the st table of the HAWC2 manual, as DTU's Wind Energy Toolbox, wetb/hawc2/st_file.py,
transcribes it), the arc length along the c2_def curve (``st_radius="arc_length"``).  Files
differ: the IEA 15 MW st files end at r = 117.179 m, the arc length of their c2_def (117.181 m;
its tip z is 117.0 m), while the DTU 10 MW st file ends at r = 86.366 m, the c2_def tip's z
(86.3655 m; arc length 86.498 m); HAWC2 12.8 itself stretches the set's radius range over the
body's length (its element properties of that model, symblade.io.hawc2_elements), within 5 cm
of the c2_def z on that blade (docs/reference-axis.md).  ``st_radius="z"`` takes r as the
c2_def z, each station at the arc length where the axis reaches it (as CASEToolBox
interpolates it).  The
default ``st_radius="auto"`` takes the one of the two that the set's last r reaches (the arc
length if neither).  An st set that ends short of the axis' arc length has its last
section held to the tip, with a warning that names the gap.  A body with ``fpm 1`` reads its
fully populated st file (30 columns) through symblade.io.hawc2, which tells the layouts apart by
their columns; a layout other than the one ``fpm`` names is refused.
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import InputError, InputFileError, SymbladeWarning
from ..fem.axis import ReferenceAxis
from ..fem.blade import Blade, SectionTable
from ..fem.damping import Damping
from ..fem.matrix_section import MatrixSection
from .hawc2 import read_hawc2_sections
from .text import read_text_lines

ST_RADII = ("auto", "arc_length", "z")
ST_RADIUS_DIGITS = 1e-4  # relative: beyond the printed digits of an st file and a c2_def


class HTCFileError(InputFileError):
    """A HAWC2 model file (.htc) symblade cannot read; the message names file, line and block."""


@dataclass
class _Block:
    name: str
    line: int
    commands: list  # (keyword, values (tuple of str), line)
    blocks: list

    def first(self, keyword):
        for command in self.commands:
            if command[0] == keyword:
                return command
        return None

    def children(self, name):
        return [b for b in self.blocks if b.name == name]


def _parse(path: Path) -> _Block:
    """The htc file as a tree of blocks."""
    root = _Block("(file)", 0, [], [])
    stack = [root]
    for number, text in enumerate(read_text_lines(path, HTCFileError, "HAWC2 htc file"), 1):
        stripped = text.strip()
        if not stripped or stripped.startswith(";"):
            continue
        command, separator, _ = stripped.partition(";")
        where = f"{path}:{number} (in block {stack[-1].name!r})"
        if not separator:
            first = len(stack) == 1 and not root.commands and not root.blocks
            raise HTCFileError(f"{where}: "
                               + ("not a HAWC2 htc file? its first " if first else "a ")
                               + f"command must end with ';', got {stripped!r}")
        tokens = command.split()
        if not tokens:
            continue
        keyword = tokens[0].lower()
        if keyword == "begin":
            if len(tokens) < 2:
                raise HTCFileError(f"{where}: 'begin' without a block name")
            block = _Block(tokens[1].lower(), number, [], [])
            stack[-1].blocks.append(block)
            stack.append(block)
        elif keyword == "end":
            name = tokens[1].lower() if len(tokens) > 1 else ""
            if len(stack) == 1:
                raise HTCFileError(f"{path}:{number}: 'end {name}' without an open block")
            if name != stack[-1].name:
                raise HTCFileError(f"{path}:{number}: 'end {name}' closes block "
                                   f"{stack[-1].name!r} opened at line {stack[-1].line}")
            stack.pop()
        elif keyword == "exit":
            break
        else:
            stack[-1].commands.append((keyword, tuple(tokens[1:]), number))
    if len(stack) > 1:
        raise HTCFileError(f"{path}: block {stack[-1].name!r} opened at line {stack[-1].line} "
                           "is never closed ('end ...;' missing)")
    return root


def _walk(block: _Block):
    yield block
    for child in block.blocks:
        yield from _walk(child)


def _numbers(path, command, count, what, block_name, exact=False):
    """The first ``count`` values of a command as floats; ``exact``: a table row, where a value
    too many would shift the others, must hold exactly ``count``."""
    keyword, values, line = command
    where = f"{path}:{line} (block {block_name!r})"
    if exact and len(values) != count:
        raise HTCFileError(f"{where}: {keyword} needs exactly {count} values ({what}), found "
                           f"{len(values)}: {' '.join(values)!r}")
    if len(values) < count:
        raise HTCFileError(f"{where}: {keyword} needs {count} values ({what}), got "
                           f"{' '.join(values)!r}")
    out = []
    for token in values[:count]:
        try:
            value = float(token)
        except ValueError:
            raise HTCFileError(f"{where}: {keyword} values ({what}) must be numbers, got "
                               f"{token!r}") from None
        if not math.isfinite(value):
            raise HTCFileError(f"{where}: {keyword} values must be finite, got {token!r}")
        out.append(value)
    return out


def _main_bodies(root: _Block) -> dict:
    bodies = {}
    for block in _walk(root):
        if block.name == "main_body":
            name = block.first("name")
            if name and name[1]:
                bodies[name[1][0]] = block
    return bodies


def _resolve(bodies: dict, name: str, path: Path) -> _Block:
    seen = []
    while True:
        if name not in bodies:
            raise HTCFileError(f"{path}: no main_body named {name!r} (bodies: "
                               f"{', '.join(bodies) or 'none'})")
        block = bodies[name]
        copy = block.first("copy_main_body")
        if copy is None:
            return block
        seen.append(name)
        name = copy[1][0] if copy[1] else ""
        if name in seen:
            raise HTCFileError(f"{path}:{copy[2]}: copy_main_body loops through {seen}")


def _c2_def(path: Path, body: _Block, body_name: str) -> np.ndarray:
    """(n, 4): x, y, z, twist of the body's c2_def, checked."""
    blocks = body.children("c2_def")
    label = f"c2_def of main_body {body_name}"
    if not blocks:
        raise HTCFileError(f"{path}:{body.line}: main_body {body_name} has no c2_def block")
    block = blocks[0]
    count = block.first("nsec")
    if count is None:
        raise HTCFileError(f"{path}:{block.line} ({label}): no 'nsec n;' line")
    n = _numbers(path, count, 1, "number of sections", label)[0]
    if n != int(n) or n < 2:
        raise HTCFileError(f"{path}:{count[2]} ({label}): nsec must be an integer >= 2, got "
                           f"{count[1][0]!r}")
    rows = []
    for command in block.commands:
        if command[0] != "sec":
            continue
        values = _numbers(path, command, 5, "number, x, y, z, twist", label, exact=True)
        if values[0] != len(rows) + 1:
            raise HTCFileError(f"{path}:{command[2]} ({label}): section number "
                               f"{command[1][0]} out of order, expected {len(rows) + 1}")
        if rows and values[3] <= rows[-1][2]:
            raise HTCFileError(f"{path}:{command[2]} ({label}): z must increase along the body, "
                               f"got {values[3]!r} after {rows[-1][2]!r}")
        rows.append(values[1:])
    if len(rows) != int(n):
        raise HTCFileError(f"{path}:{block.line} ({label}): nsec {int(n)} announces {int(n)} "
                           f"sections, the block has {len(rows)}")
    return np.array(rows)


def _orientation(path: Path, root: _Block, blade: str):
    """(hub body name or None, cone [deg] or None, blade-block rotations not read as cone)."""
    relatives = [b for block in _walk(root) if block.name == "orientation"
                 for b in block.children("relative")]

    def body_of(block, key):
        # the later spelling mbdy1, mbdy2, mbdy2_eulerang (the IEA 15 MW model's) of body1, ...
        command = block.first(key) or block.first(key.replace("body", "mbdy"))
        return command[1][0] if command and command[1] else None

    def rotations(block):
        return [(_numbers(path, c, 3, "rotations about x, y, z [deg]", "relative"), c[2])
                for c in block.commands if c[0] in ("body2_eulerang", "mbdy2_eulerang")]

    to_blade = [b for b in relatives if body_of(b, "body2") == blade]
    if not to_blade:
        return None, None, []
    hub = body_of(to_blade[0], "body1")
    to_hub = [b for b in relatives if body_of(b, "body2") == hub]
    cone, ignored = 0.0, []
    if to_hub:
        for (x, y, z), _ in reversed(rotations(to_hub[0])):
            if y or z:
                break
            cone += x
    for (x, y, z), line in rotations(to_blade[0]):
        if y or z:
            ignored.append(f"line {line}: {x:g} {y:g} {z:g}")
        else:
            cone += x
    return hub, (cone if to_hub else None), ignored


@dataclass(frozen=True)
class HAWC2Axis:
    """A HAWC2 body's axis and structural input, read from an htc file.

    ``sections`` (n, 4): c2_def's x, y, z [m], twist [deg] as written (HAWC2 body coordinates);
    ``positions`` (n, 3): the half-chord points in symblade's blade frame, (z, x, y) of HAWC2
    (span, lag toward the leading edge, flap downwind) from the body's first node; ``arc_length``
    (n,): distance along the axis [m]; ``twist_deg`` (n,): HAWC2's twist, the axis' twist about its tangent.
    ``hub_radius`` [m] and ``cone_deg`` (HAWC2's sign: positive moves the tip upwind) or None
    where the file has no orientation; ``st_file``: the st file found (None if not found),
    ``st_filename`` as written, ``st_set`` (main set, sub-set), ``fpm`` (fully populated 6x6
    st file); ``damping``: the body's ``damping_posdef`` or ``damping_aniso`` as a
    symblade.Damping (None where it has neither).  ``aero``: the ``begin aero`` block's
    commands (None without one), ``operation_filename`` the hawcstab2 block's operation file
    (None without one).
    """

    htc_path: Path
    body: str
    sections: np.ndarray
    positions: np.ndarray
    arc_length: np.ndarray
    twist_deg: np.ndarray
    hub_radius: float | None
    cone_deg: float | None
    st_file: Path | None
    st_filename: str
    st_set: tuple
    fpm: bool
    # the ``begin aero`` block's commands by keyword: (values, line); None without the block
    aero: dict | None = None
    # the ``operational_data_filename`` of a ``begin hawcstab2`` block, None without one
    operation_filename: str | None = None
    damping: Damping | None = None

    @property
    def length(self) -> float:
        """The axis' arc length [m]."""
        return float(self.arc_length[-1])

    @property
    def prebend(self) -> float:
        """Flapwise offset of the tip's half-chord point [m] (symblade z, HAWC2 y)."""
        return float(self.positions[-1, 2] - self.positions[0, 2])

    @property
    def sweep(self) -> float:
        """Chordwise (lag) offset of the tip's half-chord point [m] (symblade y, HAWC2 x)."""
        return float(self.positions[-1, 1] - self.positions[0, 1])

    def reference_axis(self) -> ReferenceAxis:
        """The c2_def curve (``positions``) with its twist as a symblade ReferenceAxis."""
        return ReferenceAxis(self.positions, self.twist_deg)

    def blade(self, st_file=None, st_radius: str = "auto") -> Blade:
        """The symblade Blade of this body: its reference axis the c2_def curve with the twist
        (``reference_axis``), its sections the st file's set read by symblade.read_hawc2_st,
        classic or fully populated as the body's ``fpm`` says (their pitch the structural pitch,
        about the axis' tangent); hub radius and cone (as precone_deg = -cone_deg) from the htc
        where given.  ``st_radius`` says what the st file's r is (module docstring):
        "arc_length", HAWC2's definition, the distance along the c2_def curve from the body's
        first node; "z", the c2_def z coordinate (the DTU 10 MW files: r reaches the tip's z,
        not the arc length); "auto" (the default): the one of the two the set's last r reaches
        (arc length if neither)."""
        path = Path(st_file) if st_file is not None else self.st_file
        if path is None:
            raise HTCFileError(f"{self.htc_path}: the st file {self.st_filename!r} of main_body "
                               f"{self.body} was not found beside the htc file or its parent "
                               "folder: give st_file=")
        if st_radius not in ST_RADII:
            raise HTCFileError(f"{self.htc_path}: st_radius must be one of "
                               f"{', '.join(map(repr, ST_RADII))}, got {st_radius!r}")
        table = read_hawc2_sections(path, main_set=self.st_set[0], sub_set=self.st_set[1])
        self._check_layout(path, table)
        axis = self.reference_axis()
        if st_radius == "auto":
            st_radius = self._st_radius_of(table, axis)
        if st_radius == "z":
            stations, sections = self._stations_at_z(path, axis, table)
        else:
            stations, sections = self._stations_along(path, axis, table)
        return Blade(length=axis.length,
                     section=SectionTable(tuple(float(s) for s in stations), tuple(sections)),
                     hub_radius=self.hub_radius or 0.0,
                     precone_deg=-(self.cone_deg or 0.0), axis=axis, damping=self.damping)

    def _aero_file(self, keyword: str, given) -> Path:
        """The file the aero block's ``keyword`` names (beside the htc file, in its parent
        folder or by its bare name beside it), or ``given``."""
        if given is not None:
            return Path(given)
        if self.aero is None:
            raise HTCFileError(f"{self.htc_path}: no 'begin aero' block: give the files")
        if keyword not in self.aero or not self.aero[keyword][0]:
            raise HTCFileError(f"{self.htc_path}: the aero block has no '{keyword} ...;' line")
        values, line = self.aero[keyword]
        found = next((p for p in _st_candidates(self.htc_path, values[0]) if p.is_file()), None)
        if found is None:
            raise HTCFileError(f"{self.htc_path}:{line}: {keyword} {values[0]!r} was not found "
                               "beside the htc file or its parent folder")
        return found

    def _aero_number(self, keyword: str, count: int = 1):
        if self.aero is None or keyword not in self.aero:
            return None
        values, line = self.aero[keyword]
        return _numbers(self.htc_path, (keyword, values, line), count, keyword, "aero")

    def aerodynamics(self, ae_file=None, pc_file=None, ae_radius: str = "auto"):
        """The symblade.Aerodynamics of this blade from the htc's ``begin aero`` block: the
        ``ae_filename``'s set for this blade (``ae_sets``, by the blade's ``link``; the first
        set otherwise), the ``pc_filename``'s set its rows name, ``nblades``.  The ae radius r
        is read as the st file's r is (``ae_radius``: "auto", "arc_length" or "z", see
        ``blade``); the chord is turned by the c2_def twist (``twist_deg``); A lies a quarter
        chord toward the leading edge from the c2_def half-chord point, (c / 4, 0) (HAWC2
        computes the forces at the quarter chord).  An ae set that does not reach the blade's
        tip, a pc set whose tables do not span -180 .. 180 deg, a thickness outside the pc
        set's are refused with file, line and field."""
        from ..aero.sections import Aerodynamics
        from .hawc2_aero import AeroFileError, read_ae, read_pc

        ae_path, pc_path = self._aero_file("ae_filename", ae_file), \
            self._aero_file("pc_filename", pc_file)
        if ae_radius not in ST_RADII:
            raise HTCFileError(f"{self.htc_path}: ae_radius must be one of "
                               f"{', '.join(map(repr, ST_RADII))}, got {ae_radius!r}")
        set_number = 1
        sets = self.aero.get("ae_sets") if self.aero else None
        if sets is not None:
            link = next((int(v[0]) for k, (v, _) in self.aero.items()
                         if k.startswith("link") and len(v) >= 3 and v[2] == self.body), 1)
            numbers = self._aero_number("ae_sets", len(sets[0]))
            set_number = int(numbers[min(link, len(numbers)) - 1])
        radius, chord, thickness, pc_sets, lines = read_ae(ae_path, set_number)
        if np.any(pc_sets != pc_sets[0]):
            k = int(np.flatnonzero(pc_sets != pc_sets[0])[0])
            raise AeroFileError(f"{ae_path}:{lines[k]}: field 'pc set' {pc_sets[k]} differs "
                                f"from the first row's {pc_sets[0]}: one pc set per blade")
        tables, angles, lift, drag, moment = read_pc(pc_path, int(pc_sets[0]))
        axis = self.reference_axis()
        z_tip = self.sections[-1, 2] - self.sections[0, 2]
        if ae_radius == "auto":
            on_arc = abs(radius[-1] - axis.length) <= ST_RADIUS_DIGITS * axis.length
            on_z = abs(radius[-1] - z_tip) <= ST_RADIUS_DIGITS * z_tip
            ae_radius = "z" if on_z and not on_arc else "arc_length"
        end = z_tip if ae_radius == "z" else axis.length
        reach = "the c2_def tip's z" if ae_radius == "z" else "its arc length"
        if radius[-1] < end * (1 - ST_RADIUS_DIGITS):
            raise AeroFileError(f"{ae_path}:{lines[-1]}: field 'r' ends at {radius[-1]:g} m, "
                                f"short of the blade ({reach} {end:g} m, main_body {self.body} "
                                f"in {self.htc_path})")
        if radius[-1] > end * (1 + ST_RADIUS_DIGITS):
            raise AeroFileError(f"{ae_path}:{lines[-1]}: field 'r' reaches {radius[-1]:g} m, "
                                f"beyond the blade ({end:g} m, main_body {self.body})")
        if ae_radius == "z":
            span = _arc_length_at_span(axis, np.minimum(radius, z_tip))
        else:
            span = np.minimum(radius, axis.length)
        span[0] = max(span[0], 0.0)
        outside = (thickness < tables[0] * (1 - 1e-9)) | (thickness > tables[-1] * (1 + 1e-9))
        if np.any(outside):
            k = int(np.flatnonzero(outside)[0])
            raise AeroFileError(f"{ae_path}:{lines[k]}: field 'thickness' {thickness[k]:g} % "
                                f"lies outside the thicknesses of pc set {pc_sets[0]} in "
                                f"{pc_path} ({tables[0]:g} .. {tables[-1]:g} %)")
        blades = self._aero_number("nblades")
        return Aerodynamics(span=span, chord=chord,
                            aerodynamic_center=np.column_stack([chord / 4.0, np.zeros_like(chord)]),
                            relative_thickness=thickness, angle_deg=angles,
                            polar_thickness=tables, lift=lift, drag=drag, moment=moment,
                            twist_deg=axis.twist_at(span),
                            n_blades=None if blades is None else int(blades[0]),
                            source=f"{ae_path} (with {pc_path.name})")

    def operation(self, path=None) -> np.ndarray:
        """(n, 3): the operating points wind speed [m/s], pitch [deg], rotor speed [rpm] of
        the HAWCStab2 operation file: ``path``, else the ``operational_data_filename`` of the
        htc's hawcstab2 block, else ``operation.dat`` beside the htc file."""
        from .hawc2_aero import read_operation

        if path is None:
            name = self.operation_filename or "operation.dat"
            path = next((p for p in _st_candidates(self.htc_path, name) if p.is_file()), None)
            if path is None:
                raise HTCFileError(f"{self.htc_path}: the operation file {name!r} was not found "
                                   "beside the htc file or its parent folder: give path=")
        return read_operation(path)

    def _check_layout(self, path: Path, table) -> None:
        """The st set's layout (classic: 19 columns, FPM: 30) must be the one ``fpm`` names."""
        fpm_rows = isinstance(table.sections[0], MatrixSection)
        if fpm_rows != self.fpm:
            layout = "fully populated (FPM, 30 columns)" if fpm_rows else "classic (19 columns)"
            raise HTCFileError(f"{path}: set #{self.st_set[0]} ${self.st_set[1]} is {layout}, "
                               f"but main_body {self.body} in {self.htc_path} says fpm "
                               f"{int(self.fpm)}")

    def _st_radius_of(self, table, axis: ReferenceAxis) -> str:
        """"z" where the set's last r is the c2_def tip's z and not the arc length, else
        "arc_length" (HAWC2's definition)."""
        last = float(table.stations[-1])
        z_tip = self.sections[-1, 2] - self.sections[0, 2]
        on_arc = abs(last - axis.length) <= ST_RADIUS_DIGITS * axis.length
        on_z = abs(last - z_tip) <= ST_RADIUS_DIGITS * z_tip
        return "z" if on_z and not on_arc else "arc_length"

    def _set_name(self, path: Path) -> str:
        return f"{path}: the st set #{self.st_set[0]} ${self.st_set[1]}"

    def _stations_at_z(self, path: Path, axis: ReferenceAxis, table) -> tuple:
        """(stations, sections): the arc lengths where the axis reaches each station's r as its
        span coordinate; a set that ends short of the tip's z has its last section held to the
        tip, with a warning (as ``_stations_along``)."""
        z_axis = self.sections[:, 2] - self.sections[0, 2]
        radii, sections = np.asarray(table.stations), list(table.sections)
        if radii[-1] > z_axis[-1] * (1 + ST_RADIUS_DIGITS):
            raise HTCFileError(f"{self._set_name(path)} reaches r = {radii[-1]:g} m, beyond the "
                               f"c2_def of {self.body} in {self.htc_path} (z up to "
                               f"{z_axis[-1]:g} m)")
        span = _arc_length_at_span(axis, np.minimum(radii, z_axis[-1]))
        span[0] = 0.0  # the first r is the root (the st reader requires it)
        if radii[-1] >= z_axis[-1] * (1 - ST_RADIUS_DIGITS):
            span[-1] = axis.length
            return span, sections
        return _held_to_tip(span, sections, axis, f"{self._set_name(path)} ends at r = "
                            f"{radii[-1]:g} m, short of the c2_def tip's z {z_axis[-1]:g} m of "
                            f"{self.body}")

    def _stations_along(self, path: Path, axis: ReferenceAxis, table) -> tuple:
        """(stations, sections) with r the arc length; an st set that ends short of the tip
        has its last section held to it (as interpolating HAWC2's st data clamps), with a
        warning."""
        radii, sections = np.array(table.stations), list(table.sections)
        gap = axis.length - radii[-1]
        if gap < -ST_RADIUS_DIGITS * axis.length:
            raise HTCFileError(f"{self._set_name(path)} reaches r = {radii[-1]:g} m, beyond the "
                               f"arc length {axis.length:g} m of the c2_def of {self.body} in "
                               f"{self.htc_path}")
        if gap <= ST_RADIUS_DIGITS * axis.length:
            radii[-1] = axis.length
            return radii, sections
        z_tip = self.sections[-1, 2] - self.sections[0, 2]
        hint = (f" r ends at the c2_def tip's z ({z_tip:g} m): st_radius='z' reads it so"
                if abs(radii[-1] - z_tip) <= ST_RADIUS_DIGITS * z_tip else "")
        return _held_to_tip(radii, sections, axis, f"{self._set_name(path)} ends at r = "
                            f"{radii[-1]:g} m, {gap:.3g} m short of the arc length "
                            f"{axis.length:g} m of the c2_def of {self.body}", hint)


def _held_to_tip(stations, sections: list, axis: ReferenceAxis, what: str, hint: str = ""):
    """(stations, sections) with the last section held from the last station to the tip, and a
    SymbladeWarning saying so (``what``: where the set ends)."""
    warnings.warn(f"{what}: its last section is held to the tip.{hint}", SymbladeWarning,
                  stacklevel=4)
    return np.append(stations, axis.length), sections + [sections[-1]]


def _arc_length_at_span(axis: ReferenceAxis, x: np.ndarray) -> np.ndarray:
    """The arc lengths [m] where the axis' span coordinate (symblade x, HAWC2 z) is x: a dense
    table, then Newton steps on x(s) with the tangent's x component."""
    samples = np.linspace(0.0, axis.length, 4001)
    along = axis.positions(samples)[:, 0]
    if np.any(np.diff(along) <= 0.0):
        turn = float(samples[1:][np.diff(along) <= 0.0][0])
        raise HTCFileError(f"the c2_def axis turns back along its span coordinate z at arc "
                           f"length {turn:.4g} m: the st file's r (as z) cannot name a point "
                           "of it; give st_radius='arc_length'")
    s = np.interp(x, along, samples)
    for _ in range(3):
        s = np.clip(s - (axis.positions(s)[:, 0] - x) / axis.tangents(s)[:, 0], 0.0,
                    axis.length)
    return s


def _st_candidates(htc: Path, filename: str) -> list:
    name = Path(filename)
    return [htc.parent / name, htc.parent.parent / name, htc.parent / name.name]


def read_hawc2_htc(htc_path, body: str = "blade1", st_file=None) -> HAWC2Axis:
    """The axis of main_body ``body`` of a HAWC2 htc file (see the module's conventions), its st
    file and set, the hub radius and the cone.  ``st_file`` overrides the st file's path (HAWC2
    resolves it from its working directory, here tried beside the htc file, in its parent
    folder, and by its bare name beside the htc file)."""
    path = Path(htc_path)
    root = _parse(path)
    bodies = _main_bodies(root)
    block = _resolve(bodies, body, path)
    c2 = _c2_def(path, block, body)
    inputs = block.children("timoschenko_input")
    label = f"timoschenko_input of main_body {body}"
    if not inputs:
        raise HTCFileError(f"{path}:{block.line}: main_body {body} has no timoschenko_input")
    filename = inputs[0].first("filename")
    if filename is None or not filename[1]:
        raise HTCFileError(f"{path}:{inputs[0].line} ({label}): no 'filename ...;' line")
    st_set = inputs[0].first("set")
    if st_set is None:
        raise HTCFileError(f"{path}:{inputs[0].line} ({label}): no 'set main sub;' line")
    numbers = _numbers(path, st_set, 2, "main set, sub-set", label)
    if any(n != int(n) or n < 1 for n in numbers):
        raise HTCFileError(f"{path}:{st_set[2]} ({label}): set numbers must be positive "
                           f"integers, got {' '.join(st_set[1])!r}")
    fpm = inputs[0].first("fpm")
    fpm = bool(fpm and _numbers(path, fpm, 1, "0 or 1", label)[0])
    if st_file is not None:
        st_path = Path(st_file)
    else:
        st_path = next((p for p in _st_candidates(path, filename[1][0]) if p.is_file()), None)
    hub, cone, ignored = _orientation(path, root, body)
    hub_radius = None
    if hub is not None:
        hub_c2 = _c2_def(path, _resolve(bodies, hub, path), hub)
        hub_radius = float(np.linalg.norm(hub_c2[-1, :3] - hub_c2[0, :3]))
    if ignored:
        warnings.warn(f"{path}: rotations of {body} relative to its hub not read as cone: "
                      f"{'; '.join(ignored)}", SymbladeWarning, stacklevel=2)
    damping = _damping(path, block, body)
    origin = c2[0, :3]
    positions = np.column_stack([c2[:, 2] - origin[2], c2[:, 0] - origin[0],
                                 c2[:, 1] - origin[1]])
    return HAWC2Axis(htc_path=path, body=body, sections=c2, positions=positions,
                     arc_length=ReferenceAxis(positions).arc_length, twist_deg=c2[:, 3].copy(),
                     hub_radius=hub_radius, cone_deg=cone, st_file=st_path,
                     st_filename=filename[1][0], st_set=(int(numbers[0]), int(numbers[1])),
                     fpm=fpm, aero=_aero_block(root), operation_filename=_operation_name(root),
                     damping=damping)


def _aero_block(root: _Block) -> dict | None:
    """The commands of the ``begin aero`` block by keyword ((values, line)); ``link`` commands
    keyed ``link 1``, ``link 2``, ... by their number."""
    blocks = [b for b in root.blocks if b.name == "aero"]
    if not blocks:
        return None
    out = {}
    for keyword, values, line in blocks[0].commands:
        key = f"link {values[0]}" if keyword == "link" and values else keyword
        out.setdefault(key, (values, line))
    return out


def _operation_name(root: _Block) -> str | None:
    for block in _walk(root):
        if block.name == "hawcstab2":
            command = block.first("operational_data_filename")
            if command and command[1]:
                return command[1][0]
    return None



DAMPING_COMMANDS = ("damping_posdef", "damping_aniso")


def _damping(path: Path, body: _Block, body_name: str) -> Damping | None:
    """The body's ``damping_posdef`` or ``damping_aniso`` (Mx My Mz Kx Ky Kz), None without;
    both, or coefficients symblade.Damping refuses, are errors naming the line."""
    commands = [c for c in body.commands if c[0] in DAMPING_COMMANDS]
    if not commands:
        return None
    label = f"main_body {body_name}"
    if len(commands) > 1:
        raise HTCFileError(f"{path}:{commands[1][2]} ({label}): {commands[1][0]} after "
                           f"{commands[0][0]} at line {commands[0][2]}: give one damping")
    values = _numbers(path, commands[0], 6, "Mx My Mz Kx Ky Kz", label)
    try:
        return Damping.hawc2(mass=tuple(values[:3]), stiffness=tuple(values[3:]))
    except InputError as error:  # negative, or unequal mass coefficients
        raise HTCFileError(f"{path}:{commands[0][2]} ({label}): {commands[0][0]}: "
                           f"{error}") from None
