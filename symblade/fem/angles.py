"""The angles a blade's input gives in degrees (a section's pitch, the axis' twist, a rotor's
pitch): at most ANGLE_LIMIT_DEG either way.  Beyond it (278 turns) the number is no angle a
section turns through but a unit mix-up or a damaged field, and far beyond it the angle itself
is lost (at 1e15 deg a double holds it only to a tenth of a degree)."""
from __future__ import annotations

import numpy as np

from ..errors import InputError

ANGLE_LIMIT_DEG = 1e5


def check_angles(name: str, values_deg) -> None:
    """InputError naming ``name`` and the first value beyond ANGLE_LIMIT_DEG [deg]; the
    values are finite numbers (checked before)."""
    values = np.asarray(values_deg, dtype=float).reshape(-1)
    beyond = np.flatnonzero(np.abs(values) > ANGLE_LIMIT_DEG)
    if beyond.size:
        raise InputError(f"{name} must lie within +-{ANGLE_LIMIT_DEG:g} deg, got "
                         f"{float(values[beyond[0]])!r} deg: an angle in degrees, a pitch or twist "
                         "within a few turns")
