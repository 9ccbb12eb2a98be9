"""Models kept by value: what a blade's solves share, built once per blade, mesh and options.

The key is a digest of the pickled arguments (the blade with its sections, axis, tip body and
root, the mesh, the options), so that an equal blade built anew finds the model and a changed
one (another section, a moved axis point, even an array of the axis changed in place) cannot
reuse a stale one.  Arguments that do not pickle are not cached (built every time).  A few
models are kept (at most ``size``, and with ``weight`` at most ``max_bytes`` of them), the
least recently used dropped first; the cache is shared by threads.
"""
from __future__ import annotations

import hashlib
import pickle
import threading
from collections import OrderedDict


def digest(arguments) -> bytes | None:
    """The key of ``arguments`` (a tuple), None if they do not pickle."""
    try:
        data = pickle.dumps(arguments, protocol=pickle.HIGHEST_PROTOCOL)
    except (pickle.PicklingError, TypeError, AttributeError):
        return None
    return hashlib.sha256(data).digest()  # hardware-accelerated on x86 and ARM: the cheapest


def digest_key(parts: tuple) -> tuple:
    """``parts`` as a short key for a ValueCache's arguments: (their digest,), or the parts
    themselves where they do not pickle (the cache then builds every time).  For what many keys
    share and that does not change (a model's arrays): taken once, it spares each lookup their
    pickling."""
    key = digest(parts)
    return parts if key is None else (key,)


class ValueCache:
    """At most ``size`` values by the digest of their arguments; with ``weight`` (a value's
    size in bytes) also at most ``max_bytes`` of them, a value heavier than that not kept."""

    def __init__(self, size: int, max_bytes: int | None = None, weight=None):
        self.size = size
        self.max_bytes = max_bytes
        self._weight = weight
        self._values: OrderedDict = OrderedDict()
        self._weights: dict = {}
        self._lock = threading.Lock()

    def get(self, arguments: tuple, build):
        """The value built by ``build()`` for these arguments, built now unless kept."""
        key = digest(arguments)
        if key is None:
            return build()
        with self._lock:
            if key in self._values:
                self._values.move_to_end(key)
                return self._values[key]
        value = build()
        weight = 0 if self._weight is None else int(self._weight(value))
        if self.max_bytes is not None and weight > self.max_bytes:
            return value
        with self._lock:
            self._values[key] = value
            self._weights[key] = weight
            while len(self._values) > self.size or (
                    self.max_bytes is not None and sum(self._weights.values()) > self.max_bytes):
                dropped, _ = self._values.popitem(last=False)
                del self._weights[dropped]
        return value

    def clear(self) -> None:
        with self._lock:
            self._values.clear()
            self._weights.clear()
