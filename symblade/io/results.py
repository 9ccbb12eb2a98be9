"""Results files: modal results and fan diagrams as CSV (tidy rows) and NetCDF (xarray).

Both record the state the modes are linearised about, ``equilibrium_kind`` ("undeformed" or
"deformed"): an attribute of the NetCDF datasets, a field of the modes CSV's first line, a
column of the fan CSV.

NetCDF holds labelled dimensions -- ``mode``, ``speed``, ``station`` (span node), ``component``
(axial, lag, lag_rotation, flap, flap_rotation, twist) and ``share`` (flap, lag, torsion,
elongation) -- with complex mode shapes split into real and imaginary parts (NetCDF has no complex
type).  ``read_*`` gives back what ``write_*`` wrote, identical to the stored precision.

Every writer is atomic: it writes a temporary file in the target's directory and renames it into
place, so a write that fails midway leaves an existing file as it was and no partial file behind.
A writer refuses to replace an existing file (``ResultsFileExists``) unless ``overwrite=True``.
Every reader checks what it reads and raises ``InputFileError`` naming the file for a file that is
not what it claims: wrong columns, a malformed or missing row, fewer modes than the file declares,
a corrupted or truncated NetCDF file.
"""
from __future__ import annotations

import csv
import math

import numpy as np

from ..analysis.modal import NODAL_COMPONENTS
from ..analysis.modes import COMPONENTS
from ..errors import InputFileError
from ..files import ResultsFileExists, atomic_output  # noqa: F401  (part of this module's API)

# Joint coordinates of a multibody result (symblade.mbs.solve), in the order of its mode shapes.
JOINT_COMPONENTS = ("elongation", "lag_rotation", "flap_rotation", "torsion")
# Result kinds by their mode shapes' last dimension: finite elements (six nodal components per
# node) and the multibody chain (four joint coordinates per joint).
KIND_COMPONENTS = {"fem": NODAL_COMPONENTS, "multibody": JOINT_COMPONENTS}
MODES_CSV_MAGIC = "symblade modes"


def _result_kind(shapes) -> str:
    for kind, components in KIND_COMPONENTS.items():
        if shapes.ndim == 3 and shapes.shape[2] == len(components):
            return kind
    raise ValueError(f"mode shapes of shape {shapes.shape} are neither a finite-element result "
                     f"(n_modes, n_nodes, {len(NODAL_COMPONENTS)}) nor a multibody result "
                     f"(n_modes, n_joints, {len(JOINT_COMPONENTS)})")


def modes_dataset(result):
    """An xarray Dataset of a ModalResult (frequencies, labels, shares, complex shapes) of either
    kind: finite elements (components NODAL_COMPONENTS) or multibody (JOINT_COMPONENTS)."""
    import xarray as xr

    shapes = np.asarray(result.mode_shapes)
    kind = _result_kind(shapes)
    mode = np.arange(1, len(result.frequencies_hz) + 1)
    natural, ratios = _damping_of(result)
    return xr.Dataset(
        {"frequency_hz": ("mode", np.asarray(result.frequencies_hz)),
         "natural_frequency_hz": ("mode", natural),
         "damping_ratio": ("mode", ratios),
         "label": ("mode", np.array(result.labels, dtype=str)),
         "participation": (("mode", "share"), np.asarray(result.participation)),
         "shape_real": (("mode", "station", "component"), shapes.real),
         "shape_imag": (("mode", "station", "component"), shapes.imag)},
        coords={"mode": mode, "station": np.asarray(_stations(result)),
                "component": list(KIND_COMPONENTS[kind]), "share": list(COMPONENTS)},
        attrs={"symblade_kind": "modes", "result_kind": kind, "n_modes": len(mode),
               "rotor_speed_hz": float(result.rotor_speed_hz), **_mesh(result),
               "method": result.method, "equilibrium_kind": _equilibrium_kind(result),
               "description": "symblade modal result; station = span position of the node [m]"})


def fan_dataset(fan):
    """An xarray Dataset of a FanDiagram (frequencies per speed and branch, MAC, shares)."""
    import xarray as xr

    return xr.Dataset(
        {"frequency_hz": (("speed", "branch"), fan.frequencies_hz),
         "damping_ratio": (("speed", "branch"), fan.damping_ratios),
         "mac_to_next": (("step", "branch"), fan.mac),
         "requested": ("speed", fan.requested.astype(np.int8)),
         "participation": (("speed", "branch", "share"), fan.participation)},
        coords={"speed": fan.rotor_speeds_hz, "branch": np.array(fan.labels, dtype=str),
                "step": np.arange(len(fan.mac)), "share": list(COMPONENTS)},
        attrs={"symblade_kind": "fan", "mac_threshold": float(fan.mac_threshold),
               "equilibrium_kind": fan.equilibrium_kind,
               "description": "symblade fan diagram; speed = rotor speed [Hz]"})


def write_netcdf(dataset, path, overwrite: bool = False) -> None:
    """Write the dataset as NetCDF 3 (scipy engine), atomically (see atomic_output)."""
    with atomic_output(path, overwrite) as temporary:
        dataset.to_netcdf(temporary, engine="scipy")


# Variables and their dimensions a symblade dataset must have, by its kind.
_DATASET_LAYOUT = {
    "modes": {"frequency_hz": ("mode",), "label": ("mode",),
              "participation": ("mode", "share"),
              "shape_real": ("mode", "station", "component"),
              "shape_imag": ("mode", "station", "component")},
    "fan": {"frequency_hz": ("speed", "branch"), "mac_to_next": ("step", "branch"),
            "requested": ("speed",), "participation": ("speed", "branch", "share")},
}


def _dataset_kind(path, dataset) -> str:
    kind = dataset.attrs.get("symblade_kind")
    if kind is None:  # files written before the kind was recorded
        kind = "modes" if "shape_real" in dataset else "fan" if "mac_to_next" in dataset else None
    if kind not in _DATASET_LAYOUT:
        raise InputFileError(f"{path}: not a symblade modes or fan dataset (variables "
                             f"{', '.join(map(str, dataset.data_vars)) or 'none'})")
    return kind


def _check_dataset(path, dataset) -> None:
    kind = _dataset_kind(path, dataset)
    for name, dims in _DATASET_LAYOUT[kind].items():
        if name not in dataset:
            raise InputFileError(f"{path}: {kind} dataset without the variable {name!r}")
        if dataset[name].dims != dims:
            raise InputFileError(f"{path}: variable {name!r} has dimensions "
                                 f"{dataset[name].dims}, expected {dims}")
    if dataset.sizes.get("share") != len(COMPONENTS):
        raise InputFileError(f"{path}: {dataset.sizes.get('share')} participation shares, "
                             f"expected {len(COMPONENTS)}")
    if kind == "modes":
        declared = dataset.attrs.get("n_modes")
        if declared is not None and int(declared) != dataset.sizes["mode"]:
            raise InputFileError(f"{path}: holds {dataset.sizes['mode']} modes, its attributes "
                                 f"declare {int(declared)}")
        components = [str(c) for c in dataset["component"].values]
        if components not in [list(c) for c in KIND_COMPONENTS.values()]:
            raise InputFileError(f"{path}: unknown mode shape components {components}")
    elif dataset.sizes["step"] != max(dataset.sizes["speed"] - 1, 0):
        raise InputFileError(f"{path}: {dataset.sizes['step']} MAC steps for "
                             f"{dataset.sizes['speed']} speeds, expected one fewer")


def read_netcdf(path):
    """The dataset written by write_netcdf, loaded into memory, its layout checked.

    Raises InputFileError naming the file if it cannot be read (missing, corrupted, truncated)
    or is not a symblade modes or fan dataset with the variables and dimensions those have."""
    import xarray as xr

    try:
        with xr.open_dataset(path, engine="scipy") as stored:
            dataset = stored.load()
    except InputFileError:
        raise
    except Exception as error:  # noqa: BLE001 - scipy/xarray raise many types for a bad file
        reason = f"{type(error).__name__}: {error}" if str(error) else type(error).__name__
        raise InputFileError(f"{path}: not a readable NetCDF file ({reason})") from None
    _check_dataset(path, dataset)
    return dataset


def _stations(result) -> np.ndarray:
    """Span positions of the shapes' rows: the nodes of a finite-element result, the joints of a
    multibody one."""
    stations = getattr(result, "node_positions", None)
    return result.joint_stations if stations is None else stations


def _mesh(result) -> dict:
    """n_elements and order of a finite-element result; n_bodies (as n_elements) and order 0 of
    a multibody one."""
    if hasattr(result, "n_bodies"):
        return {"n_elements": int(result.n_bodies), "order": 0}
    return {"n_elements": int(result.n_elements), "order": int(result.order)}


def _equilibrium_kind(result) -> str:
    """The state the modes are linearised about: "undeformed" (the straight blade; a multibody
    result) or "deformed" (symblade.ModalResult.equilibrium_kind)."""
    return getattr(result, "equilibrium_kind", "undeformed")


def _damping_of(result) -> tuple:
    """(natural frequencies [Hz], damping ratios) of a result: its own where it has them (a
    symblade.ModalResult), else those of an undamped one (the frequencies, zeros)."""
    frequencies = np.asarray(result.frequencies_hz, dtype=float)
    natural = getattr(result, "natural_frequencies_hz", None)
    ratios = getattr(result, "damping_ratios", None)
    return (frequencies if natural is None else np.asarray(natural, dtype=float),
            np.zeros_like(frequencies) if ratios is None else np.asarray(ratios, dtype=float))


DAMPING_COLUMNS = ("natural_frequency_hz", "damping_ratio")


def _modes_header(kind: str, damping: bool = True) -> list:
    """The modes CSV's header; without ``damping`` the one of files written before the damped
    frequencies (read as undamped)."""
    return ["mode", "frequency_hz", *(DAMPING_COLUMNS if damping else ()), "label", "station_m",
            *(f"{c}_{part}" for c in KIND_COMPONENTS[kind] for part in ("real", "imag"))]


def _modes_csv_rows(result, kind):
    """The metadata line, the header and one row per (mode, station), as lists of strings."""
    shapes = np.asarray(result.mode_shapes)
    n_modes, n_stations = shapes.shape[:2]
    metadata = {"kind": kind, "n_modes": n_modes, "n_stations": n_stations,
                "rotor_speed_hz": repr(float(result.rotor_speed_hz)),
                **_mesh(result),
                "method": result.method, "equilibrium_kind": _equilibrium_kind(result)}
    yield [f"# {MODES_CSV_MAGIC}; " + "; ".join(f"{k}={v}" for k, v in metadata.items())]
    yield _modes_header(kind)
    natural, ratios = _damping_of(result)
    for k, (f, label) in enumerate(zip(result.frequencies_hz, result.labels)):
        for j, x in enumerate(_stations(result)):
            values = [v for z in shapes[k, j] for v in (z.real, z.imag)]
            yield [k + 1, repr(float(f)), repr(float(natural[k])), repr(float(ratios[k])), label,
                   repr(float(x)), *(repr(float(v)) for v in values)]


def write_modes_csv(result, path, overwrite: bool = False) -> None:
    """One row per (mode, station): mode, frequency (damped), natural frequency, damping ratio,
    label, station, the complex components.

    Finite-element results (symblade.solve) have the six NODAL_COMPONENTS per node, multibody
    results (symblade.mbs.solve) the four JOINT_COMPONENTS per joint; each kind has its own
    header.  A first line ``# symblade modes; kind=...; n_modes=...; n_stations=...; ...``
    records the kind and the counts, so that a reader detects a file cut short.  Atomic, and
    refuses to replace an existing file unless ``overwrite`` (see atomic_output).
    """
    kind = _result_kind(np.asarray(result.mode_shapes))
    with atomic_output(path, overwrite) as temporary:
        with open(temporary, "w", newline="") as handle:
            writer = csv.writer(handle)
            for k, row in enumerate(_modes_csv_rows(result, kind)):
                if k == 0:  # the metadata line is a comment, not a quoted CSV field
                    handle.write(row[0] + "\n")
                else:
                    writer.writerow(row)


def _read_metadata(path, line: str) -> dict:
    body = line[1:].strip()
    if not body.startswith(MODES_CSV_MAGIC):
        raise InputFileError(f"{path}: line 1: not a symblade modes file ({line.strip()!r})")
    metadata = {}
    for item in body[len(MODES_CSV_MAGIC):].split(";"):
        if item.strip():
            key, _, value = item.partition("=")
            metadata[key.strip()] = value.strip()
    kind = metadata.get("kind")
    if kind not in KIND_COMPONENTS:
        raise InputFileError(f"{path}: line 1: unknown result kind {kind!r} (expected "
                             f"{' or '.join(KIND_COMPONENTS)})")
    for key in ("n_modes", "n_stations"):
        try:
            metadata[key] = int(metadata[key])
        except (KeyError, ValueError):
            raise InputFileError(f"{path}: line 1: {key} missing or not an integer") from None
        if metadata[key] < 1:
            raise InputFileError(f"{path}: line 1: {key} must be positive, got {metadata[key]}")
    if "rotor_speed_hz" in metadata:
        try:
            speed = float(metadata["rotor_speed_hz"])
        except ValueError:
            speed = math.nan
        if not math.isfinite(speed):
            raise InputFileError(f"{path}: line 1: rotor_speed_hz must be a finite number, got "
                                 f"{metadata['rotor_speed_hz']!r}")
    return metadata


def read_modes_csv(path) -> dict:
    """What write_modes_csv wrote: {'kind' ("fem" or "multibody"), 'components',
    'frequency_hz', 'natural_frequency_hz', 'damping_ratio', 'label', 'station',
    'mode_shapes'} and 'metadata' (the first line's fields); a file without the damping
    columns (written before them) gives the frequencies as natural ones and zero ratios.

    Raises InputFileError naming the file (and the line) for anything but a complete file: an
    unknown header, a row with too few or too many fields or a value that is not a number, a
    repeated or missing (mode, station) row, a mode's frequency or label differing between its
    rows, fewer modes or stations than the first line declares.  A file without the first line
    (as written before it was added) is read as a finite-element result; its completeness is
    checked among the modes it holds.
    """
    try:
        with open(path, newline="", encoding="utf-8-sig") as handle:  # a BOM is no field
            text = handle.read()
    except (OSError, UnicodeDecodeError) as error:
        reason = error.strerror if isinstance(error, OSError) and error.strerror else str(error)
        raise InputFileError(f"{path}: cannot read ({reason})") from None
    if not text:
        raise InputFileError(f"{path}: empty file")
    lines = text.splitlines()
    if not text.endswith("\n"):  # every row ends with a line break: the last one was cut
        raise InputFileError(f"{path}: line {len(lines)}: incomplete last line (a truncated "
                             "file?)")
    metadata, first = {}, 0
    if lines[0].startswith("#"):
        metadata, first = _read_metadata(path, lines[0]), 1
    kind = metadata.get("kind", "fem")
    header = _modes_header(kind)
    if len(lines) <= first:
        raise InputFileError(f"{path}: no header line")
    found = next(csv.reader([lines[first]]), [])
    if found == _modes_header(kind, damping=False):
        header = found
    damping = len(header) == len(_modes_header(kind))
    if found != header:
        other = [k for k in KIND_COMPONENTS if k != kind and _modes_header(k) == found]
        hint = f" (the header of a {other[0]} result)" if other else ""
        raise InputFileError(f"{path}: line {first + 1}: header {found} does not match a "
                             f"{kind} modes file{hint}; expected {header}")
    components = KIND_COMPONENTS[kind]
    per_mode = {}  # mode -> (frequency, label, {station: values})
    for number, row in enumerate(csv.reader(lines[first + 1:]), first + 2):
        if not row:
            continue
        if len(row) != len(header):
            raise InputFileError(f"{path}: line {number}: {len(row)} fields, expected "
                                 f"{len(header)} (an incomplete row?)")
        if not damping:  # an undamped file: the natural frequency is the frequency
            row = [row[0], row[1], row[1], "0.0", *row[2:]]
        try:
            mode = int(row[0])
            frequency, station = float(row[1]), float(row[5])
            modal = (float(row[2]), float(row[3]))
            values = [float(v) for v in row[6:]]
        except ValueError as error:
            raise InputFileError(f"{path}: line {number}: {error}") from None
        if not all(math.isfinite(v) for v in (station, *values)):
            raise InputFileError(f"{path}: line {number}: the station and the mode shape's "
                                 f"values must be finite, got {row[5:]}")
        if mode < 1 or ("n_modes" in metadata and mode > metadata["n_modes"]):
            limit = f" (the file declares {metadata['n_modes']} modes)" if metadata else ""
            raise InputFileError(f"{path}: line {number}: mode {mode} out of range{limit}")
        entry = per_mode.setdefault(mode, (frequency, row[4], {}, modal))
        if entry[:2] != (frequency, row[4]) or entry[3] != modal:
            raise InputFileError(f"{path}: line {number}: mode {mode} has frequency "
                                 f"{frequency!r}, label {row[4]!r} and (natural frequency, "
                                 f"damping ratio) {modal!r}, its first row {entry[0]!r}, "
                                 f"{entry[1]!r} and {entry[3]!r}")
        if station in entry[2]:
            raise InputFileError(f"{path}: line {number}: mode {mode} at station {station!r} "
                                 "a second time")
        entry[2][station] = values
    if not per_mode:
        raise InputFileError(f"{path}: no rows after the header")
    n_modes = metadata.get("n_modes", max(per_mode))
    if len(per_mode) != n_modes:  # (every mode read lies in 1 .. n_modes: one is missing)
        first = next(k for k in range(1, n_modes + 1) if k not in per_mode)
        more = n_modes - len(per_mode) > 1
        raise InputFileError(f"{path}: holds {len(per_mode)} of the {n_modes} modes "
                             f"{'its first line declares' if metadata else 'numbered'} (missing "
                             f"mode {first}{' and more' if more else ''}; a truncated file?)")
    stations = sorted(set().union(*(entry[2] for entry in per_mode.values())))
    n_stations = metadata.get("n_stations", len(stations))
    if len(stations) != n_stations:
        raise InputFileError(f"{path}: {len(stations)} stations, its first line declares "
                             f"{n_stations}")
    for mode in sorted(per_mode):
        held = per_mode[mode][2]
        if len(held) != n_stations:
            absent = next(x for x in stations if x not in held)
            raise InputFileError(f"{path}: mode {mode} has {len(held)} of the {n_stations} "
                                 f"stations (no row at station {absent!r}; a deleted row?)")
    shapes = np.zeros((n_modes, n_stations, len(components)), dtype=complex)
    frequencies, labels = np.zeros(n_modes), [""] * n_modes
    natural, ratios = np.zeros(n_modes), np.zeros(n_modes)
    for mode, (frequency, label, held, modal) in per_mode.items():
        frequencies[mode - 1], labels[mode - 1] = frequency, label
        natural[mode - 1], ratios[mode - 1] = modal
        for j, x in enumerate(stations):
            values = held[x]
            shapes[mode - 1, j] = np.array(values[0::2]) + 1j * np.array(values[1::2])
    return {"kind": kind, "components": components, "frequency_hz": frequencies,
            "natural_frequency_hz": natural, "damping_ratio": ratios, "label": labels,
            "station": np.array(stations), "mode_shapes": shapes, "metadata": metadata}


def write_fan_csv(fan, path, overwrite: bool = False) -> None:
    """FanDiagram.to_csv's table, written atomically (see atomic_output)."""
    with atomic_output(path, overwrite) as temporary:
        fan.to_csv(temporary)


def read_modes_json(path) -> dict:
    """What ModalResult.save (ModalResult.to_json) wrote, with the keys of read_modes_csv --
    'kind' ("fem"), 'components', 'frequency_hz', 'natural_frequency_hz', 'damping_ratio',
    'label', 'station', 'mode_shapes',
    'metadata' (rotor speed, mesh, solver, equilibrium kind, the blade's length, hub radius
    and precone) -- and 'label_source', 'participation'.

    Raises InputFileError naming the file for a file that is not such a document: not JSON,
    another format, a missing field, modes of unequal shapes."""
    import json

    from ..analysis.modal import MODES_JSON_FORMAT

    try:
        with open(path) as handle:
            document = json.load(handle)
    except (OSError, UnicodeDecodeError) as error:
        reason = error.strerror if isinstance(error, OSError) and error.strerror else str(error)
        raise InputFileError(f"{path}: cannot read ({reason})") from None
    except json.JSONDecodeError as error:
        raise InputFileError(f"{path}: line {error.lineno}: not JSON ({error.msg})") from None
    if not isinstance(document, dict) or document.get("format") != MODES_JSON_FORMAT:
        found = document.get("format") if isinstance(document, dict) else type(document).__name__
        raise InputFileError(f"{path}: not a symblade modes JSON file (format {found!r}, "
                             f"expected {MODES_JSON_FORMAT!r})")
    try:
        modes = document["modes"]
        stations = np.array(document["node_positions_m"], dtype=float)
        shapes = np.array([np.array(m["shape_real"], dtype=float)
                           + 1j * np.array(m["shape_imag"], dtype=float) for m in modes])
        frequencies = np.array([m["frequency_hz"] for m in modes], dtype=float)
        natural = np.array([m["natural_frequency_hz"] for m in modes], dtype=float)
        ratios = np.array([m["damping_ratio"] for m in modes], dtype=float)
        participation = np.array([m["participation"] for m in modes], dtype=float)
        labels = [str(m["label"]) for m in modes]
        sources = [str(m["label_source"]) for m in modes]
        metadata = {key: document[key] for key in ("rotor_speed_hz", "n_elements", "order",
                                                   "method", "equilibrium_kind", "blade")}
    except KeyError as error:
        raise InputFileError(f"{path}: no field {error.args[0]!r}") from None
    except (TypeError, ValueError) as error:  # ragged or non-numeric arrays
        raise InputFileError(f"{path}: malformed modes ({error})") from None
    expected = (len(modes), len(stations), len(NODAL_COMPONENTS))
    if not modes or shapes.shape != expected or participation.shape != (len(modes),
                                                                           len(COMPONENTS)):
        raise InputFileError(f"{path}: mode shapes of shape {shapes.shape} and shares of shape "
                             f"{participation.shape}; expected {expected} and "
                             f"({len(modes)}, {len(COMPONENTS)})")
    return {"kind": "fem", "components": NODAL_COMPONENTS, "frequency_hz": frequencies,
            "natural_frequency_hz": natural, "damping_ratio": ratios,
            "label": labels, "label_source": sources, "station": stations,
            "mode_shapes": shapes, "participation": participation, "metadata": metadata}
