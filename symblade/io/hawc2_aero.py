"""Readers of HAWC2's aerodynamic input: the ae file (blade layout), the pc file (polars) and the
operation file of HAWCStab2 (operating points).

ae file (HAWC2 manual, "ae file"; DTU's Wind Energy Toolbox, wetb/hawc2/ae_file.py): the number
of sets, then per set a line ``set_number n_rows`` and n_rows lines ``r chord thickness
pc_set`` (radius [m] from the blade root, chord [m], relative thickness [%], the pc file's set),
anything after them (``;`` and text) a comment.

pc file (wetb/hawc2/pc_file.py): the number of sets (the rest of the line a comment), then per
set the number of tables, per table a line ``table_number n_rows thickness [comment]`` and
n_rows lines ``alpha cl cd cm`` (angle of attack [deg] from -180 to 180, the coefficients about
the quarter chord).

operation file (HAWCStab2's ``operational_data_filename``): the number of rows (the rest of the
line a header), then rows ``wind speed [m/s], pitch [deg], rotor speed [rpm]``.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..errors import InputFileError
from .text import read_text_lines


class AeroFileError(InputFileError):
    """A HAWC2 ae, pc or operation file symblade cannot read; the message names file, line and
    field."""


class _Lines:
    """The file's non-blank lines with their numbers, read in order."""

    def __init__(self, path: Path, kind: str):
        self.path, self.kind = path, kind
        self.rows = [(k, text.split()) for k, text in
                     enumerate(read_text_lines(path, AeroFileError, kind), 1) if text.strip()]
        self.position = 0

    def next(self, what: str):
        if self.position >= len(self.rows):
            last = self.rows[-1][0] if self.rows else 0
            raise AeroFileError(f"{self.path}:{last}: the {self.kind} ends before {what}")
        row = self.rows[self.position]
        self.position += 1
        return row

    def numbers(self, what: str, names: tuple, integers: tuple = ()):
        line, tokens = self.next(what)
        values = []
        for k, name in enumerate(names):
            if k >= len(tokens):
                raise AeroFileError(f"{self.path}:{line}: {what}: missing field {name!r} "
                                    f"(expected {', '.join(names)})")
            try:
                value = float(tokens[k])
            except ValueError:
                raise AeroFileError(f"{self.path}:{line}: {what}: field {name!r} must be a "
                                    f"number, got {tokens[k]!r}") from None
            if not math.isfinite(value):
                raise AeroFileError(f"{self.path}:{line}: {what}: field {name!r} must be "
                                    f"finite, got {tokens[k]!r}")
            if name in integers and (value != int(value) or value < 1):
                raise AeroFileError(f"{self.path}:{line}: {what}: field {name!r} must be a "
                                    f"positive integer, got {tokens[k]!r}")
            values.append(value)
        return line, values


def read_ae(path, set_number: int = 1):
    """(r, chord, thickness, pc_set, lines) of set ``set_number`` of an ae file: radius [m],
    chord [m], relative thickness [%], pc set (arrays), and each row's line number."""
    path = Path(path)
    lines = _Lines(path, "HAWC2 ae file")
    _, (n_sets,) = lines.numbers("the number of sets", ("number of sets",), ("number of sets",))
    for _ in range(int(n_sets)):
        line, (number, n_rows) = lines.numbers("a set header", ("set number", "rows"),
                                               ("set number", "rows"))
        rows, where = [], []
        for k in range(int(n_rows)):
            row_line, values = lines.numbers(f"row {k + 1} of set {int(number)}",
                                             ("r", "chord", "thickness", "pc set"),
                                             ("pc set",))
            if rows and values[0] <= rows[-1][0]:
                raise AeroFileError(f"{path}:{row_line}: field 'r' must increase, got "
                                    f"{values[0]!r} after {rows[-1][0]!r}")
            if values[1] <= 0.0:
                raise AeroFileError(f"{path}:{row_line}: field 'chord' must be positive, got "
                                    f"{values[1]!r}")
            rows.append(values)
            where.append(row_line)
        if int(number) == set_number:
            table = np.array(rows)
            return (table[:, 0], table[:, 1], table[:, 2], table[:, 3].astype(int),
                    tuple(where))
    raise AeroFileError(f"{path}:{line}: no ae set number {set_number} (the file has "
                        f"{int(n_sets)})")


def read_pc(path, set_number: int = 1):
    """(thickness (k,), angles (m,), lift, drag, moment (k, m)) of set ``set_number`` of a pc
    file: every table on the union of the tables' angles (linear in the angle, so that the
    tables are unchanged), the tables sorted by thickness; each table must span -180 .. 180 deg
    with increasing angles."""
    path = Path(path)
    lines = _Lines(path, "HAWC2 pc file")
    _, (n_sets,) = lines.numbers("the number of sets", ("number of sets",), ("number of sets",))
    for set_index in range(1, int(n_sets) + 1):
        _, (n_tables,) = lines.numbers(f"the number of tables of set {set_index}",
                                       ("number of tables",), ("number of tables",))
        tables = []
        for _ in range(int(n_tables)):
            header, (number, n_rows, thickness) = lines.numbers(
                f"a table header of set {set_index}", ("table number", "rows", "thickness"),
                ("table number", "rows"))
            rows, first = [], None
            for k in range(int(n_rows)):
                row_line, values = lines.numbers(
                    f"row {k + 1} of table {int(number)} (thickness {thickness:g} %)",
                    ("alpha", "cl", "cd", "cm"))
                first = first or row_line
                if rows and values[0] <= rows[-1][0]:
                    raise AeroFileError(f"{path}:{row_line}: field 'alpha' must increase, got "
                                        f"{values[0]!r} after {rows[-1][0]!r} (table "
                                        f"{int(number)})")
                rows.append(values)
            table = np.array(rows)
            if table.shape[0] < 2 or abs(table[0, 0] + 180.0) > 1e-6 or \
                    abs(table[-1, 0] - 180.0) > 1e-6:
                raise AeroFileError(f"{path}:{header}: field 'alpha' of table {int(number)} "
                                    f"(thickness {thickness:g} %) must span -180 .. 180 deg, "
                                    f"got {table[0, 0]:g} .. {table[-1, 0]:g} deg")
            tables.append((thickness, table, header))
        if set_index != set_number:
            continue
        tables.sort(key=lambda item: item[0])
        for (a, _, line_a), (b, _, line_b) in zip(tables, tables[1:]):
            if a == b:
                raise AeroFileError(f"{path}:{line_b}: field 'thickness' {b:g} % repeats the "
                                    f"table at line {line_a}")
        angles = np.unique(np.concatenate([t[:, 0] for _, t, _ in tables]))
        columns = [np.array([np.interp(angles, t[:, 0], t[:, c]) for _, t, _ in tables])
                   for c in (1, 2, 3)]
        return (np.array([th for th, _, _ in tables]), angles, *columns)
    raise AeroFileError(f"{path}: no pc set number {set_number} (the file has {int(n_sets)})")


def read_operation(path) -> np.ndarray:
    """(n, 3): wind speed [m/s], pitch [deg], rotor speed [rpm] of an operation file."""
    path = Path(path)
    lines = _Lines(path, "operation file")
    _, (n_rows,) = lines.numbers("the number of operating points", ("number of rows",),
                                 ("number of rows",))
    rows = [lines.numbers(f"operating point {k + 1}",
                          ("wind speed", "pitch", "rotor speed"))[1] for k in range(int(n_rows))]
    return np.array(rows)
