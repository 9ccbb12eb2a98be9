"""Atomic file output: a file is written whole under a temporary name and renamed into place, or
not at all (used by every writer of symblade)."""
from __future__ import annotations

import os
import re
import secrets
import stat
import time
from contextlib import contextmanager
from pathlib import Path

from .errors import InputError, SymbladeError

try:  # advisory locks: a temporary file is locked while its writer lives (POSIX)
    import fcntl
except ImportError:  # pragma: no cover - Windows
    fcntl = None

# Without advisory locks a temporary file is taken for a dead writer's after this age [s].
STALE_TEMPORARY_AGE_S = 3600.0


class ResultsFileExists(SymbladeError, FileExistsError):
    """A writer was asked to write a file that exists, without ``overwrite=True``."""


class NotARegularFile(InputError):
    """The target of a writer is a directory, a block device or a socket: nothing symblade
    writes can replace it or be written into it."""


def _fsync_directory(directory: Path) -> None:
    try:
        handle = os.open(directory, os.O_RDONLY)
    except OSError:  # not possible everywhere (Windows); the rename itself is still atomic
        return
    try:
        os.fsync(handle)
    except OSError:
        pass
    finally:
        os.close(handle)


def _target(path: Path) -> tuple[Path, str]:
    """(the path written, how): "new" or "replace" (a regular file, atomically) or "through" (a
    character device such as /dev/stdout or /dev/null, or a FIFO: opened and written as it is,
    never replaced).  A symbolic link is followed to its target (the link stays a link and its
    target receives the data); a directory, a block device or a socket is refused by name."""
    resolved = Path(os.path.realpath(path)) if os.path.islink(path) else path
    try:
        mode = os.stat(resolved).st_mode
    except FileNotFoundError:
        return resolved, "new"
    if stat.S_ISREG(mode):
        return resolved, "replace"
    if stat.S_ISCHR(mode) or stat.S_ISFIFO(mode):
        return resolved, "through"
    kind = ("a directory" if stat.S_ISDIR(mode) else "a block device" if stat.S_ISBLK(mode)
            else "a socket" if stat.S_ISSOCK(mode) else "not a regular file")
    via = f" (the target of the link {path})" if resolved != path else ""
    raise NotARegularFile(f"{resolved}{via} is {kind}: symblade writes regular files (or "
                          "through a character device or FIFO) and does not replace it")


def writes_through(path) -> bool:
    """Whether ``atomic_output(path, overwrite=True)`` writes into ``path`` as it is (a character
    device or a FIFO, also behind a link) rather than replacing a file."""
    try:
        return _target(Path(path))[1] == "through"
    except (OSError, SymbladeError):
        return False


def _temporary_pattern(path: Path):
    return re.compile(re.escape(f".{path.name}.") + r"[0-9a-f]{8}\.tmp" + re.escape(path.suffix)
                      + r"\Z")


def _unlocked(candidate: Path) -> bool:
    """Whether no living writer holds the temporary file (its lock is gone with its process);
    without advisory locks, whether it is older than STALE_TEMPORARY_AGE_S."""
    if fcntl is None:
        return time.time() - candidate.stat().st_mtime > STALE_TEMPORARY_AGE_S
    handle = os.open(candidate, os.O_RDONLY)
    try:
        fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        return False
    finally:
        os.close(handle)  # releases the lock just taken
    return True


def remove_stale_temporaries(path) -> list:
    """Remove the temporary files of earlier writes of ``path`` whose writer died (killed while
    writing): ``.name.xxxxxxxx.tmp.suffix`` beside it, no longer locked by a living writer.
    Returns the paths removed; one that cannot be examined or removed is left alone."""
    path = Path(path)
    pattern, removed = _temporary_pattern(path), []
    try:
        entries = [Path(entry.path) for entry in os.scandir(path.parent)
                   if pattern.match(entry.name) and entry.is_file(follow_symlinks=False)]
    except OSError:
        return removed
    for candidate in entries:
        try:
            if _unlocked(candidate):
                candidate.unlink()
                removed.append(candidate)
        except OSError:
            continue
    return removed


def _lock(handle: int):
    """Lock the new temporary file for as long as its writer lives; returns the descriptor to
    close at the end, or None where there are no advisory locks (closed at once: Windows cannot
    rename a file that is open)."""
    if fcntl is None:
        os.close(handle)
        return None
    try:
        fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:  # a file system without locks: nothing else to do, it stays unlocked
        pass
    return handle


@contextmanager
def atomic_output(path, overwrite: bool = False):
    """Yield a temporary path in ``path``'s directory to write to; when the block ends normally
    the temporary file replaces ``path`` in one rename, when it raises the temporary file is
    removed and ``path`` is untouched.

    The temporary name keeps ``path``'s suffix (writers such as matplotlib choose the format by
    it); it is locked while its writer lives, and the temporary files of earlier writes of
    ``path`` whose writers were killed are removed first.  Without ``overwrite`` (a bool) an
    existing ``path`` raises ``ResultsFileExists``, before the block runs and again at the
    rename (a file that appeared meanwhile is not replaced either).  With it, a regular file is
    replaced atomically; a symbolic link is followed (its target receives the data, the link
    stays); a character device (/dev/stdout, /dev/null, /dev/full) or a FIFO is written
    through, as it is, never replaced; a directory, block device or socket raises
    ``NotARegularFile`` naming it.  An unwritable directory raises the OSError naming ``path``,
    not the temporary file.
    """
    if not isinstance(overwrite, bool):
        raise InputError(f"overwrite must be True or False, got {overwrite!r}")
    path = Path(path)
    if not overwrite and os.path.lexists(path):
        raise ResultsFileExists(f"{path} exists; pass overwrite=True to replace it")
    target, how = _target(path) if overwrite else (path, "new")
    if how == "through":
        yield target
        return
    directory = target.parent
    remove_stale_temporaries(target)
    while True:
        temporary = directory / f".{target.name}.{secrets.token_hex(4)}.tmp{target.suffix}"
        try:
            # O_EXCL: never reuse someone else's file; mode 0o666 lets the umask decide the
            # permissions, as for a file opened directly
            lock = os.open(temporary, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
            break
        except FileExistsError:
            continue
        except OSError as error:
            raise type(error)(error.errno, error.strerror, str(path)) from None
    lock = _lock(lock)
    try:
        yield temporary
        with open(temporary, "rb+") as handle:  # the data on disk before the name points at it
            os.fsync(handle.fileno())
        if overwrite:
            if _target(path) != (target, "replace") and os.path.lexists(target):
                # what the name points at changed while writing: never rename over it
                raise NotARegularFile(f"{path} changed while it was written; not replaced")
            os.replace(temporary, target)
        else:
            _rename_no_replace(temporary, target)
        _fsync_directory(directory)
    finally:
        try:
            os.unlink(temporary)
        except FileNotFoundError:
            pass
        if lock is not None:
            os.close(lock)


def _rename_no_replace(temporary: Path, path: Path) -> None:
    # a hard link fails if the target exists, atomically; the temporary name is removed after
    try:
        os.link(temporary, path)
    except FileExistsError:
        raise ResultsFileExists(f"{path} exists; pass overwrite=True to replace it") from None
    except OSError:  # a file system without hard links: check, then rename
        if os.path.lexists(path):
            raise ResultsFileExists(f"{path} exists; pass overwrite=True to replace it") from None
        os.replace(temporary, path)
