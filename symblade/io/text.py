"""Reading the text of input files: a file that is not text (binary, another encoding) or cannot
be read becomes the reader's InputFileError naming the file, and quoted fields are read whole."""
from __future__ import annotations

import math
import numbers
from pathlib import Path

from ..errors import InputError


def read_text(path: Path, error_type, kind: str) -> str:
    """The file's text (UTF-8, a leading byte-order mark dropped as editors on Windows write
    it, else Latin-1 for the legacy characters of old input files); a file holding NUL bytes or
    that cannot be read raises error_type naming it."""
    try:
        data = Path(path).read_bytes()
    except OSError as error:
        raise error_type(f"{path}: cannot read {kind} ({error.strerror or error})") from None
    if b"\0" in data:
        raise error_type(f"{path}: not a text file (it holds binary data); expected a {kind}")
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as error:
        position = error.start
    text = data.decode("latin-1")
    if any(ord(c) < 32 and c not in "\t\n\r\f\v" for c in text):
        line = data[:position].count(b"\n") + 1
        raise error_type(f"{path}:{line}: not a text file (undecodable bytes); expected a {kind}")
    return text


def read_text_lines(path: Path, error_type, kind: str) -> list:
    return read_text(path, error_type, kind).splitlines()


def quoted_field(line: str, label: str = "") -> str:
    """The value at the start of a line: the text between matching quotes if it starts with one
    (spaces included), else the text before the field's label if the line names it, else the
    first token."""
    text = line.strip()
    if text[:1] in ("'", '"'):
        end = text.find(text[0], 1)
        if end > 0:
            return text[1:end]
    if label:
        index = text.find(" " + label)
        if index > 0:
            return text[:index].strip()
    return text.split()[0] if text.split() else ""


def _fortran_float(token: str) -> float:
    """float() of a number as Fortran writes it (``1.5D+03`` included); ValueError else."""
    return float(token.replace("D", "E").replace("d", "e"))


def is_fortran_number(token: str) -> bool:
    """Whether ``token`` reads as a number as Fortran writes it (``1.5D+03``; inf and nan
    included: whether they may stand there is the reader's check, fortran_number's)."""
    try:
        _fortran_float(token)
    except ValueError:
        return False
    return True


def fortran_number(path, line, name: str, token: str, error_type) -> float:
    """A finite number written as Fortran input files write them (``1.5D+03`` included); else
    error_type naming file, line and field."""
    try:
        value = _fortran_float(token)
    except ValueError:
        raise error_type(f"{path}:{line}: {name} must be a number, got {token!r}") from None
    if not math.isfinite(value):
        raise error_type(f"{path}:{line}: {name} must be finite, got {token!r}")
    return value


def named_file(path: Path, line: int, label: str, name: str, error_type) -> Path:
    """The file a field ``label`` on ``line`` of the input file ``path`` names: as written,
    relative to the input file's folder (as OpenFAST resolves it), else by its bare name beside
    the input file (files copied out of their tree); else error_type naming both places."""
    path = Path(path)
    for candidate in (path.parent / name, path.parent / Path(name.replace("\\", "/")).name):
        if candidate.is_file():
            return candidate
    raise error_type(f"{path}:{line}: {label} names {name!r}, which is neither at "
                     f"{path.parent / name} nor beside {path.name}")


def given_numbers(path, **given) -> None:
    """Refuse a reader's numeric option (``name=value``, None: not given) that is not a number:
    a bool would read as 0 or 1 m (True as a length), a string as nothing."""
    for name, value in given.items():
        if value is not None and (isinstance(value, bool) or not isinstance(value, numbers.Real)):
            raise InputError(f"{path}: {name} must be a number, got {value!r}")
