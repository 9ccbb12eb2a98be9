"""Derivation products kept between processes, by the content they are derived from (SymPy only).

Off unless ``$SYMBLADE_DERIVATION_CACHE`` names a directory: then ``remembered(kind, inputs,
derive)`` looks for a product of ``derive()`` stored under a hash of ``kind``, the SymPy
version, the text of the module that defines ``derive`` and the ``srepr`` of every input
expression, and stores what it derives.  Several processes deriving theories that share a part
(copies of the package that each change one energy) then derive that part once: a product is
keyed by the expressions it is computed from and the code that computes it, so an edit of the
theory that does not reach those expressions leaves its key as it was, and one that does (or
an edit of the deriving module) gives a new key.  What is read back is the pickled expression
itself (the same tree, so the same printed code); a file that cannot be read back is derived
again.  The products are pickles, loaded as code is: name a directory that only you write.
"""
from __future__ import annotations

import hashlib
import os
import pickle
import tempfile
from pathlib import Path
from typing import Callable

import sympy as sp

ENVIRONMENT_VARIABLE = "SYMBLADE_DERIVATION_CACHE"


def _key(kind: str, inputs, derive: Callable) -> str:
    """The hash of the kind, the SymPy version, the module that defines ``derive`` (its text: an
    edit of the derivation is a new key) and the inputs."""
    digest = hashlib.sha256("\0".join([kind, sp.__version__]).encode())
    digest.update(Path(derive.__code__.co_filename).read_bytes())
    for item in inputs:
        digest.update(b"\0" + sp.srepr(item).encode())
    return digest.hexdigest()


def remembered(kind: str, inputs, derive: Callable):
    """``derive()`` (a function defined in the module that derives the product), or the
    product stored for the same ``kind``, module and ``inputs`` (a sequence of SymPy objects
    that determine it) when the cache directory is set."""
    directory = os.environ.get(ENVIRONMENT_VARIABLE)
    if not directory:
        return derive()
    path = Path(directory) / f"{kind}-{_key(kind, inputs, derive)}.pickle"
    try:
        return pickle.loads(path.read_bytes())
    except Exception:  # noqa: BLE001 - absent, or not a whole product: derived again
        pass
    product = derive()
    part = None
    try:  # written whole under another name, then renamed: a reader gets all of it or nothing
        path.parent.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=path.parent, delete=False, suffix=".part") as part:
            part.write(pickle.dumps(product, protocol=pickle.HIGHEST_PROTOCOL))
        os.replace(part.name, path)
    except OSError:  # (a full or read-only disk: the product stands, unremembered)
        if part is not None:
            Path(part.name).unlink(missing_ok=True)
    return product
