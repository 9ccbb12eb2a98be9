"""Results files of the rotor's steady state (symblade.rotor_steady_state) as CSV.

A first line ``# symblade steady state; rotor_speed_hz=...; wind_speed=...; pitch_deg=...;
n_blades=...; power_w=...; thrust_n=...; torque_nm=...; tip_x=...; tip_y=...; tip_z=...;
n_stations=...`` (the totals and the tip displacement [m, blade frame]), then the stations'
table (symblade.analysis.rotor.STATION_COLUMNS), one row per node, every number written with
repr (read back identical).  Atomic; refuses to replace an existing file unless ``overwrite``
(symblade.files.atomic_output).  The reader checks what it reads and raises InputFileError naming
the file and line.
"""
from __future__ import annotations

import csv
import math

from ..errors import InputFileError
from ..files import atomic_output

STEADY_STATE_MAGIC = "symblade steady state"
_TOTALS = ("rotor_speed_hz", "wind_speed", "pitch_deg", "n_blades", "power_w", "thrust_n",
           "torque_nm", "tip_x", "tip_y", "tip_z", "n_stations")


def write_steady_state_csv(state, path, overwrite: bool = False) -> None:
    """The RotorSteadyState ``state`` as CSV at ``path`` (module docstring)."""
    stations = state.stations
    totals = dict(zip(_TOTALS, (float(state.rotor_speed_hz), float(state.wind_speed),
                                float(state.pitch_deg), int(state.n_blades),
                                float(state.power_w), float(state.thrust_n),
                                float(state.torque_nm), *map(float, state.tip_displacement),
                                len(stations))))
    header = "; ".join(f"{key}={value!r}" for key, value in totals.items())
    with atomic_output(path, overwrite) as temporary:
        with open(temporary, "w", newline="") as handle:
            handle.write(f"# {STEADY_STATE_MAGIC}; {header}\n")
            writer = csv.writer(handle)
            writer.writerow(list(stations.columns))
            for row in stations.itertuples(index=False):
                writer.writerow([repr(float(v)) for v in row])


def read_steady_state_csv(path) -> dict:
    """What write_steady_state_csv wrote: the first line's totals by name (floats; n_blades and
    n_stations integers) and ``stations``, a pandas DataFrame."""
    import pandas as pd

    from ..analysis.rotor import STATION_COLUMNS

    try:
        with open(path, newline="", encoding="utf-8-sig") as handle:  # a BOM is no field
            lines = handle.read().splitlines()
    except (OSError, UnicodeDecodeError) as error:
        raise InputFileError(f"{path}: cannot read ({error})") from None
    if not lines or not lines[0].startswith(f"# {STEADY_STATE_MAGIC}"):
        raise InputFileError(f"{path}: line 1: not a symblade steady-state file")
    totals = {}
    for item in lines[0][len(f"# {STEADY_STATE_MAGIC}"):].split(";"):
        if item.strip():
            key, _, value = item.partition("=")
            totals[key.strip()] = value.strip()
    for key in _TOTALS:
        if key not in totals:
            raise InputFileError(f"{path}: line 1: field {key!r} missing")
        try:
            totals[key] = int(totals[key]) if key in ("n_blades", "n_stations") else \
                float(totals[key])
        except ValueError:
            raise InputFileError(f"{path}: line 1: field {key!r} must be a number, got "
                                 f"{totals[key]!r}") from None
    rows = list(csv.reader(lines[1:]))
    if not rows or rows[0] != list(STATION_COLUMNS):
        raise InputFileError(f"{path}: line 2: the header must be the station columns "
                             f"{', '.join(STATION_COLUMNS)}")
    table = []
    for number, row in enumerate(rows[1:], 3):
        if len(row) != len(STATION_COLUMNS):
            raise InputFileError(f"{path}:{number}: {len(row)} fields, expected "
                                 f"{len(STATION_COLUMNS)}")
        try:
            values = [float(v) for v in row]
        except ValueError:
            raise InputFileError(f"{path}:{number}: every field must be a number") from None
        if not all(math.isfinite(v) for v in values):
            raise InputFileError(f"{path}:{number}: every field must be finite")
        if table and not values[0] > table[-1][0]:  # (STATION_COLUMNS starts with the span)
            raise InputFileError(f"{path}:{number}: span {row[0]} after {table[-1][0]!r}: the "
                                 "stations must increase from the root (rows swapped or "
                                 "repeated?)")
        table.append(values)
    if len(table) != totals["n_stations"]:
        raise InputFileError(f"{path}: {len(table)} station rows, line 1 declares "
                             f"{totals['n_stations']} (a file cut short?)")
    return {**totals, "stations": pd.DataFrame(table, columns=list(STATION_COLUMNS))}
