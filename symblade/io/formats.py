"""One entry point for every blade file format symblade reads, the format told from the file.

* ``.toml``: symblade's blade file (symblade.io.blade_toml);
* ``.bmi``: a BModes main input (symblade.io.bmodes; its rotor speed comes with it);
* ``.htc``: a HAWC2 model file (symblade.io.hawc2_htc; the blade ``blade1`` along its c2_def
  axis with its st file, classic or FPM);
* ``.st``, or a ``.dat``/``.txt`` whose data lines follow HAWC2's ``#n`` main-set and ``$k rows``
  sub-set markers: a HAWC2 structural file (symblade.io.hawc2; one main/sub set);
* a ``.dat`` with ElastoDyn's ``NBlInpSt`` line and ``BlFract`` table: an ElastoDyn blade file
  (symblade.io.elastodyn; the blade length is given or found in the main ElastoDyn file);
* a main ElastoDyn input file (``TipRad``, ``HubRad`` and ``BldFile`` lines): its first
  blade's file, read with TipRad - HubRad as the length, HubRad, PreCone(1) and the rotor speed
  RotSpeed (symblade.io.elastodyn.read_elastodyn_main);
* a file with BeamDyn's ``station_total`` line and ``DISTRIBUTED PROPERTIES`` section: a BeamDyn
  blade input file (symblade.io.beamdyn; along the curved reference axis of the BeamDyn primary
  file given as ``primary`` or found beside it, else straight with the length given);
* a BeamDyn primary input file (``kp_total`` and ``BldFile`` lines): the blade file it names,
  along its key points;
* ``.yaml``, ``.yml``: a WindIO turbine file (symblade.io.windio; its blade's 6x6 matrices along
  its curved reference axis).

The HAWC2 reader tells a classic from a fully populated (FPM) st file by its columns.

Anything else is refused with one error that lists the formats.
"""
from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, replace
from pathlib import Path

from ..errors import InputError, InputFileError
from ..fem.blade import Blade
from .beamdyn import looks_like_beamdyn_blade, looks_like_beamdyn_primary
from .elastodyn import looks_like_elastodyn_main
from .text import given_numbers

FORMATS = ("toml", "bmodes", "htc", "hawc2", "elastodyn", "elastodyn_main", "beamdyn",
           "beamdyn_primary", "windio")
# Each format as a sentence names it.
FORMAT_NAMES = {"toml": "symblade TOML", "bmodes": "BModes main input", "htc": "HAWC2 model",
                "hawc2": "HAWC2 structural (st)", "elastodyn": "ElastoDyn blade",
                "elastodyn_main": "main ElastoDyn", "beamdyn": "BeamDyn blade",
                "beamdyn_primary": "BeamDyn primary input", "windio": "WindIO turbine"}
# The options of read_blade_file each format takes (the others are refused, not dropped).
FORMAT_OPTIONS = {"toml": (), "bmodes": (), "htc": ("hub_radius",), "hawc2": ("hawc2_set",),
                  "elastodyn": ("length", "hub_radius"),
                  "elastodyn_main": ("length", "hub_radius"),
                  "beamdyn": ("length", "hub_radius"), "beamdyn_primary": ("length", "hub_radius"),
                  "windio": ("hub_radius",)}
DESCRIPTION = ("symblade TOML (.toml), BModes main input (.bmi), HAWC2 model file (.htc), HAWC2 "
               "structural file, classic or FPM (.st, or .dat with #n/$k sets), ElastoDyn blade "
               "file (.dat with NBlInpSt and BlFract), main ElastoDyn file (TipRad, HubRad, "
               "BldFile), BeamDyn blade file (station_total and DISTRIBUTED PROPERTIES), BeamDyn "
               "primary file (kp_total, BldFile), "
               "WindIO turbine file (.yaml, .yml)")


class UnknownFormatError(InputFileError):
    """A file none of the readers recognises."""


@dataclass(frozen=True)
class BladeFile:
    """A blade read from a file: its format, and the rotor speed [Hz] the file gives (BModes)."""

    blade: Blade
    format: str
    rotor_speed_hz: float | None = None


def _head(path: Path) -> str:
    try:
        with open(path, errors="replace") as handle:
            return handle.read(20000)
    except OSError as error:
        raise InputFileError(f"{path}: cannot read ({error.strerror})") from None


def _looks_like_hawc2(text: str) -> bool:
    lines = [line.split() for line in text.splitlines()]
    mains = any(t and t[0].startswith("#") and t[0][1:].isdigit() for t in lines)
    subs = any(t and t[0].startswith("$") and t[0][1:].isdigit() for t in lines)
    return mains and subs


def detect_format(path) -> str:
    """One of FORMATS, from the extension and then the content."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix == ".toml":
        return "toml"
    if suffix == ".bmi":
        return "bmodes"
    if suffix in (".yaml", ".yml"):
        return "windio"
    if suffix == ".htc":
        return "htc"
    text = _head(path)
    if suffix == ".st" or (suffix in (".dat", ".txt", "") and _looks_like_hawc2(text)):
        return "hawc2"
    if "NBlInpSt" in text and "BlFract" in text:
        return "elastodyn"
    if looks_like_elastodyn_main(text):
        return "elastodyn_main"
    if looks_like_beamdyn_blade(text):
        return "beamdyn"
    if looks_like_beamdyn_primary(text):
        return "beamdyn_primary"
    if "[blade]" in text and "[section" in text:
        return "toml"
    if "beam_type" in text and "sec_props_file" in text:
        return "bmodes"
    raise UnknownFormatError(f"{path}: unknown blade file format; symblade reads {DESCRIPTION}")


def read_blade_file(path, hawc2_set=(1, 1), length=None, hub_radius=None,
                    primary=None) -> BladeFile:
    """The blade in ``path``, whatever its format (module docstring).  ``hawc2_set``: (main set,
    sub set) of a HAWC2 file; ``length``, ``hub_radius`` [m]: of an ElastoDyn or BeamDyn blade
    (see symblade.io.elastodyn.read_elastodyn, symblade.io.beamdyn.read_beamdyn; a main
    ElastoDyn file gives both, and they override it), ``hub_radius`` of a WindIO blade or a HAWC2
    model file (default: the file's hub); ``primary``: the BeamDyn primary input file of a
    BeamDyn blade file (default: one beside it that names it)."""
    kind = detect_format(path)
    if primary is not None and kind != "beamdyn":
        raise InputError(f"{path}: primary={str(primary)!r} is the primary input file of a "
                         f"BeamDyn blade file; this is a {FORMAT_NAMES[kind]} file")
    if not (isinstance(hawc2_set, (tuple, list)) and len(hawc2_set) == 2 and all(
            isinstance(k, numbers.Integral) and not isinstance(k, bool) and k >= 1
            for k in hawc2_set)):
        raise InputError(f"{path}: hawc2_set must be (main set, sub set), two positive integers, "
                         f"got {hawc2_set!r}")
    given = {"hawc2_set": None if tuple(hawc2_set) == (1, 1) else tuple(hawc2_set),
             "length": length, "hub_radius": hub_radius}
    unused = [f"{name}={value!r}" for name, value in given.items()
              if value is not None and name not in FORMAT_OPTIONS[kind]]
    if unused:  # (not to be dropped in silence: the file's own values would be used)
        raise InputError(f"{path}: {' and '.join(unused)} "
                         f"{'does' if len(unused) == 1 else 'do'} not apply to a "
                         f"{FORMAT_NAMES[kind]} file (it gives its own)")
    given_numbers(path, length=length, hub_radius=hub_radius)
    if length is not None and not (math.isfinite(length) and length > 0.0):
        raise InputError(f"{path}: length must be a finite length > 0 [m], got {length!r}")
    if hub_radius is not None and not (math.isfinite(hub_radius) and hub_radius >= 0.0):
        raise InputError(f"{path}: hub_radius must be a finite length >= 0 [m], got "
                         f"{hub_radius!r}")
    if kind == "toml":
        from .blade_toml import read_blade

        return BladeFile(read_blade(path), kind)
    if kind == "bmodes":
        from .bmodes import read_bmodes

        case = read_bmodes(path)
        return BladeFile(case.blade, kind, case.rotor_speed_hz)
    if kind == "htc":
        from .hawc2_htc import read_hawc2_htc

        blade = read_hawc2_htc(path).blade()
        if hub_radius is not None:
            blade = replace(blade, hub_radius=hub_radius)
        return BladeFile(blade, kind)
    if kind == "hawc2":
        from .hawc2 import read_hawc2_st

        return BladeFile(read_hawc2_st(path, *hawc2_set), kind)
    if kind == "beamdyn":
        from .beamdyn import read_beamdyn

        return BladeFile(read_beamdyn(path, length=length, primary=primary,
                                      hub_radius=hub_radius or 0.0), kind)
    if kind == "beamdyn_primary":
        from .beamdyn import primary_blade_file, read_beamdyn

        return BladeFile(read_beamdyn(primary_blade_file(path), length=length, primary=path,
                                      hub_radius=hub_radius or 0.0), kind)
    if kind == "elastodyn_main":
        from .elastodyn import read_elastodyn, read_elastodyn_main

        deck = read_elastodyn_main(path)
        blade = read_elastodyn(deck.blade_file, length=deck.length if length is None else length,
                               hub_radius=deck.hub_radius if hub_radius is None else hub_radius,
                               precone_deg=deck.precone_deg)
        speed = None if deck.rotor_speed_rpm is None else deck.rotor_speed_rpm / 60.0
        return BladeFile(blade, kind, speed)
    if kind == "windio":
        from .windio import read_windio

        return BladeFile(read_windio(path, hub_radius=hub_radius).blade, kind)
    from .elastodyn import read_elastodyn

    return BladeFile(read_elastodyn(path, length=length, hub_radius=hub_radius), kind)
