"""The one family of errors and warnings symblade raises: catch ``SymbladeError`` for any of them,
filter ``SymbladeWarning`` to silence or escalate its warnings."""
from __future__ import annotations

import numpy as np


class SymbladeError(Exception):
    """Base of every error symblade raises on purpose."""


class InputError(SymbladeError, ValueError):
    """An argument or a blade description with a value symblade cannot use; the message names
    the field and the value."""


class InputFileError(InputError):
    """A file that cannot be read as the format it claims; the message names file, line or key."""


class NotPositiveDefinite(SymbladeError, np.linalg.LinAlgError):
    """A matrix that must be positive definite is not (a stiffness past a divergence, a mass
    matrix without mass in some direction)."""


class NotConverged(SymbladeError, RuntimeError):
    """An iteration stopped before reaching its tolerance."""


class StaticsNotConverged(NotConverged):
    """No static equilibrium found: Newton's method failed even with the load step halved to its
    limit.  ``load_factor``: the share of the load carried by the last equilibrium found;
    ``history``: the load steps tried (symblade.fem.statics.NewtonStep)."""

    def __init__(self, message: str, load_factor: float = 0.0, history=()):
        super().__init__(message)
        self.load_factor = load_factor
        self.history = tuple(history)


class TheoryError(SymbladeError):
    """The theory and its generated kernels do not fit together (an undeclared symbol, stale or
    edited kernels)."""


class SymbladeWarning(RuntimeWarning):
    """Something the user should know about a result (a fallback taken, an accuracy limit)."""
