"""The classic section (EA, EI, GJ, GA and the offsets of M, N, S) as one way to fill the kernels'
constants (SymPy only).

The energies (symblade.theory.energies) contain a general 6x6 section stiffness C at the pitch
axis B.  A classic section's strain energy per span, written in the strains e of B
(kinematics.section_strains, section frame),

    U = 1/2 int E eps^2 dA + 1/2 GJ kappa_x^2 + 1/2 GA_lag gamma_eta(S)^2
        + 1/2 GA_flap gamma_zeta(S)^2,

``eps = Gamma_x + kappa_eta zeta - kappa_zeta eta`` the fibre strain (E-weighted moments about
N), the shear strains taken at S, ``gamma_eta(S) = gamma_eta - zeta_S kappa_x`` and
``gamma_zeta(S) = gamma_zeta + eta_S kappa_x``, is ``1/2 e^T C e`` with ``C = hessian(U, e)``.
Rigid in shear (GA None), the shear strains vanish and the GA entries are not used.  The
pre-twist moments are the section integrals of |p|^2 and |p|^4 (p the fibre's offset from S)
over the E-weighted moments about N, and the section has no mass product of inertia in its own
axes (its centre-of-gravity offsets are given separately).
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from . import kinematics as kin
from . import parameters

EA = parameters.symbol("EA")
EI_flap = parameters.symbol("EI_flap")  # integral of E zeta^2 about N
EI_lag = parameters.symbol("EI_lag")  # integral of E eta^2 about N
GJ = parameters.symbol("GJ")
GA_flap = parameters.symbol("GA_flap")
GA_lag = parameters.symbol("GA_lag")
# E3_eez = int E eta^2 zeta dA, ... (e: eta, z: zeta), about N in the section's own axes
stiffness_third_moments = parameters.symbol("stiffness_third_moments")
stiffness_fourth_moments = parameters.symbol("stiffness_fourth_moments")

STIFFNESS_MOMENTS = {(0, 0): EA, (1, 0): 0, (0, 1): 0,
                     (2, 0): EI_lag, (0, 2): EI_flap, (1, 1): 0,
                     **dict(zip([(3, 0), (2, 1), (1, 2), (0, 3)], stiffness_third_moments)),
                     **dict(zip([(4, 0), (3, 1), (2, 2), (1, 3), (0, 4)], stiffness_fourth_moments))}

# The strains of B as symbols of their own, in the order of parameters.STRAINS.
strains = sp.Matrix(sp.symbols("e_axial e_shear_eta e_shear_zeta e_twist e_curvature_eta "
                               "e_curvature_zeta", real=True))


def strain_energy() -> sp.Expr:
    """U of the module docstring in the strains of B."""
    axial, shear_eta, shear_zeta, twist, curvature_eta, curvature_zeta = strains
    (eta_n, zeta_n), (eta_s, zeta_s) = kin.neutral_axis, kin.shear_center
    eta, zeta = eta_n + kin.local_eta, zeta_n + kin.local_zeta
    fibre = axial + curvature_eta * zeta - curvature_zeta * eta
    bending = kin.section_integral(fibre**2, STIFFNESS_MOMENTS) / 2
    shear = (GA_lag * (shear_eta - zeta_s * twist) ** 2
             + GA_flap * (shear_zeta + eta_s * twist) ** 2) / 2
    return sp.expand(bending + GJ * twist**2 / 2 + shear)


def pretwist_moments() -> tuple:
    """(int E |p|^2, int E |p|^2 p_eta, int E |p|^2 p_zeta, int E |p|^4) dA, p = fibre - S."""
    (eta_n, zeta_n), (eta_s, zeta_s) = kin.neutral_axis, kin.shear_center
    p_eta, p_zeta = eta_n - eta_s + kin.local_eta, zeta_n - zeta_s + kin.local_zeta
    square = p_eta**2 + p_zeta**2
    return tuple(sp.expand(kin.section_integral(f, STIFFNESS_MOMENTS))
                 for f in (square, square * p_eta, square * p_zeta, square**2))


@lru_cache(maxsize=None)
def _mapping() -> dict:
    hessian = sp.hessian(strain_energy(), list(strains))
    values = {}
    for name, symbol in zip(parameters.STIFFNESS_MATRIX_ENTRIES,
                            parameters.symbol("stiffness_matrix")):
        i, j = int(name[1]) - 1, int(name[2]) - 1
        values[symbol] = sp.expand(hessian[i, j])
    values.update(zip(parameters.symbol("pretwist_moments"), pretwist_moments()))
    values[kin.mass_product_of_inertia] = sp.S.Zero
    return values


@lru_cache(maxsize=None)
def passthrough() -> tuple:
    """The classic constants the mapping does not consume and KERNEL does not hold: constants
    an energy uses directly (a Winkler foundation, say).  They reach the kernels as they are,
    and a matrix section gives them their defaults."""
    consumed = set().union(*(e.free_symbols for e in _mapping().values()))
    kernel = set(parameters.kernel_symbols())
    return tuple(c for c in parameters.SECTION
                 if not (set(c.symbols) & consumed) and not (set(c.symbols) & kernel))


def kernel_constant_symbols() -> tuple:
    """The kernels' section constants: KERNEL's, then the passed-through classic ones."""
    return (*parameters.kernel_symbols(), *(s for c in passthrough() for s in c.symbols))


@lru_cache(maxsize=None)
def kernel_constants() -> dict:
    """{kernel constant symbol: its expression in the classic section's constants}, for every
    symbol of kernel_constant_symbols()."""
    values = dict(_mapping())
    for symbol in kernel_constant_symbols():
        values.setdefault(symbol, symbol)  # mass, offsets, pitch and passed-through constants
    return values
