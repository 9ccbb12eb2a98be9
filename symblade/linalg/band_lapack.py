"""LAPACK's band factorisations called from compiled code, so that they run without the GIL.

SciPy's wrappers of LAPACK (scipy.linalg.lapack) hold the GIL while the routine runs; on two
threads (a fan diagram's speeds, the steady states beside the eigen-solves) the other thread's
Python waits for every band LU of a mixed tangent and every band Cholesky of a Newton increment.
Here the same routines of the same library (SciPy's ``cython_lapack``, whose addresses are given
to the compiler by name) are called from Numba kernels that release the GIL: the factors and
solutions are SciPy's bit for bit.  Each routine has a Python twin through SciPy's wrapper,
which an uncompiled call runs (symblade.kernel_cache.interpreted) and which stands for it in the
kernels' own Python functions.

Both the compiled and the Python callers live in this module: Numba's cache checks only the
source file of the function it caches (tests/test_compiled_calls.py).
"""
from __future__ import annotations

import llvmlite.binding as llvm
import numpy as np
from numba import types
from numba.extending import get_cython_function_address, overload
from scipy.linalg import lapack

from ..kernel_cache import njit

# the compiled code names the routines by these symbols: bound in every process that imports
# this module, before any cached kernel calling them is loaded
for _name in ("dgbtrf", "dpbsv"):
    llvm.add_symbol(f"symblade_{_name}",
                    get_cython_function_address("scipy.linalg.cython_lapack", _name))

_INT, _DOUBLE = types.CPointer(types.int32), types.CPointer(types.float64)
_CHAR = types.CPointer(types.uint8)
_DGBTRF = types.ExternalFunction("symblade_dgbtrf", types.void(
    _INT, _INT, _INT, _INT, _DOUBLE, _INT, _INT, _INT))  # m, n, kl, ku, ab, ldab, ipiv, info
_DPBSV = types.ExternalFunction("symblade_dpbsv", types.void(
    _CHAR, _INT, _INT, _INT, _DOUBLE, _INT, _DOUBLE, _INT, _INT))  # uplo, n, kd, nrhs, ab, ldab,
#                                                                    b, ldb, info


def _dgbtrf(band, lower, upper, pivots):
    """dgbtrf of the Fortran-ordered ``band`` (2 lower + upper + 1 rows) in place, its row
    interchanges 0-based into ``pivots`` (int32); returns LAPACK's info.  (Python: SciPy's
    wrapper.)"""
    factor, found, info = lapack.dgbtrf(band, lower, upper, overwrite_ab=True)
    if factor is not band:
        band[...] = factor
    pivots[:] = found
    return info


@overload(_dgbtrf)
def _dgbtrf_compiled(band, lower, upper, pivots):
    def call(band, lower, upper, pivots):
        values = np.empty(6, dtype=np.int32)  # m, n, kl, ku, ldab, info
        values[0] = values[1] = band.shape[1]
        values[2], values[3], values[4], values[5] = lower, upper, band.shape[0], 0
        _DGBTRF(values[0:].ctypes, values[1:].ctypes, values[2:].ctypes, values[3:].ctypes,
                band.ctypes, values[4:].ctypes, pivots.ctypes, values[5:].ctypes)
        for i in range(pivots.size):
            pivots[i] -= 1
        return values[5]
    return call


def _dpbsv(band, right):
    """dpbsv (uplo 'U') of ``band``, the upper band by columns (n, kd + 1: row j holds column j
    from kd above the diagonal down to it), and the vector ``right``, both in place; returns
    LAPACK's info.  (Python: SciPy's wrapper.)"""
    factor, solution, info = lapack.dpbsv(band.T, right, overwrite_ab=True, overwrite_b=True)
    band[...] = factor.T
    right[:] = solution
    return info


@overload(_dpbsv)
def _dpbsv_compiled(band, right):
    def call(band, right):
        uplo = np.full(1, ord("U"), dtype=np.uint8)
        values = np.empty(6, dtype=np.int32)  # n, kd, nrhs, ldab, ldb, info
        values[0], values[1], values[2] = band.shape[0], band.shape[1] - 1, 1
        values[3], values[4], values[5] = band.shape[1], band.shape[0], 0
        _DPBSV(uplo.ctypes, values[0:].ctypes, values[1:].ctypes, values[2:].ctypes,
               band.ctypes, values[3:].ctypes, right.ctypes, values[4:].ctypes,
               values[5:].ctypes)
        return values[5]
    return call


@njit(cache=True, nogil=True)
def band_lu_factor(band, lower, upper):
    """LAPACK's band LU with partial pivoting (dgbtrf) of ``band``, Fortran-ordered in its layout
    (2 lower + upper + 1 rows, the matrix from row ``lower`` on), in place: (pivots, info), the
    pivots 0-based as SciPy's wrapper gives them."""
    pivots = np.empty(band.shape[1], dtype=np.int32)
    info = _dgbtrf(band, lower, upper, pivots)
    return pivots, info


@njit(cache=True, nogil=True)
def band_cholesky_solve(upper_rows, right):
    """A^-1 ``right`` by LAPACK's band Cholesky (dpbsv, uplo 'U'), A symmetric with its upper
    band in ``upper_rows`` (kd + 1, n), LAPACK's layout by rows (row kd + i - j, column j holds
    A[i, j], i <= j); neither argument is changed: (solution, info), info > 0 where A is not
    positive definite."""
    band = np.ascontiguousarray(upper_rows.T)  # by columns, as LAPACK reads it
    solution = right.copy()
    info = _dpbsv(band, solution)
    return solution, info
