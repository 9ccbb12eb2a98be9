"""The homogeneous extrapolation of the paper's eqs. (4)-(5) (its "extrap." column)."""
from __future__ import annotations

import numpy as np

from ..errors import InputError


def extrapolate(f_coarse, f_medium, f_fine):
    """Limit f_inf of three discretisations with a common ratio a of successive errors.

    ``(f_inf - f_coarse) a = f_medium - f_coarse`` and ``(f_inf - f_medium) a = f_fine - f_medium``
    give ``f_inf = f_fine - d2^2 / (d2 - d1)`` with ``d1 = f_medium - f_coarse``,
    ``d2 = f_fine - f_medium`` (Aitken's delta-squared).  Where the errors do not shrink
    (|d2| >= |d1|: no convergence) or d2 - d1 is within the values' rounding, the scheme does
    not determine the limit: the result is NaN there (f_fine where d2 = 0).  Accepts scalars or
    arrays of finite real numbers (an InputError otherwise).
    """
    values = []
    for name, f in (("f_coarse", f_coarse), ("f_medium", f_medium), ("f_fine", f_fine)):
        try:
            raw = np.asarray(f)
        except (TypeError, ValueError):
            raw = np.asarray(None)
        if raw.dtype.kind not in "iuf":
            raise InputError(f"extrapolate takes real numbers or arrays of them, got {name}="
                             f"{f!r}")
        value = raw.astype(float)
        if not np.all(np.isfinite(value)):
            raise InputError(f"extrapolate: {name} must be finite, got {value!r}")
        values.append(value)
    coarse, medium, fine = values
    try:
        np.broadcast_shapes(coarse.shape, medium.shape, fine.shape)
    except ValueError:
        raise InputError(f"extrapolate: the shapes {coarse.shape}, {medium.shape} and "
                         f"{fine.shape} do not fit together") from None
    d1, d2 = medium - coarse, fine - medium
    rounding = 4.0 * np.finfo(float).eps * np.maximum(np.maximum(np.abs(coarse), np.abs(medium)),
                                                      np.abs(fine))
    undetermined = (d2 != 0.0) & ((np.abs(d2) >= np.abs(d1)) | (np.abs(d2 - d1) <= rounding))
    with np.errstate(divide="ignore", invalid="ignore"):
        limit = np.where(d2 == 0.0, fine, fine - d2 * d2 / (d2 - d1))
        limit = np.where(undetermined, np.nan, limit)
    return limit if limit.ndim else float(limit)
