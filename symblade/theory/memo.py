"""Derivation products kept between processes, by the content they are derived from (SymPy only).

Off unless ``$SYMBLADE_DERIVATION_CACHE`` names a directory: then ``remembered(kind, inputs,
derive)`` looks for a product of ``derive()`` stored under a hash of ``kind``, the SymPy version
and the ``srepr`` of every input expression, and stores what it derives.  Several processes
deriving theories that share a part (copies of the package that each change one energy) then
derive that part once: a product is keyed by the expressions it is computed from, not by the
file it comes from, so an edit elsewhere in the theory leaves its key as it was, and an edit
that reaches it gives a new key.  What is read back is the pickled expression itself (the same
tree, so the same printed code); a file that cannot be read back is derived again.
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


def _key(kind: str, inputs) -> str:
    text = "\0".join([kind, sp.__version__, *(sp.srepr(item) for item in inputs)])
    return hashlib.sha256(text.encode()).hexdigest()


def remembered(kind: str, inputs, derive: Callable):
    """``derive()``, or the product stored for the same ``kind`` and ``inputs`` (a sequence of
    SymPy objects that determine it) when the cache directory is set."""
    directory = os.environ.get(ENVIRONMENT_VARIABLE)
    if not directory:
        return derive()
    path = Path(directory) / f"{kind}-{_key(kind, inputs)}.pickle"
    try:
        return pickle.loads(path.read_bytes())
    except Exception:  # noqa: BLE001 - absent, or not a whole product: derived again
        pass
    product = derive()
    path.parent.mkdir(parents=True, exist_ok=True)
    # written whole under another name, then renamed: another process reads all of it or nothing
    with tempfile.NamedTemporaryFile(dir=path.parent, delete=False, suffix=".part") as part:
        part.write(pickle.dumps(product, protocol=pickle.HIGHEST_PROTOCOL))
    os.replace(part.name, path)
    return product
