"""Reduced-basis solves of ``M q'' + G(p) q' + K(p) q = 0`` over a parameter p, certified.

The matrices are polynomials in the parameter (for a rotating blade p = Omega: K = Ks + Omega^2
(Kg - Kf), G = 2 Omega Dg), given as band matrices per power.  Each is projected once on a real,
mass-orthonormal basis V (V^T M V = I) built from full solves' modes at a few anchor values of p
(their real and imaginary parts, merged and deflated: ``mass_orthonormal``), so that at any p the
projected system is the combination ``sum p^k V^T A_k V`` of small matrices: symmetric
stiffness and mass, a skew gyroscopic matrix, the structure that makes every projected
frequency real.  Its modes y give the Ritz pairs (theta, q = V y) of the full system.

Certificate.  With mu = 1/lambda and x = mu q, the pair v = (K x, Um q) (M = Um^T Um) evolves
under the operator C of symblade.linalg.lanczos, skew-adjoint in <v, w> = p_v^H K^-1 p_w +
z_v^H z_w; its eigenvalues are -i nu with nu = 1/omega (and +i nu).  For a Ritz pair of the
projected problem the Rayleigh quotient <v, C v> / <v, v> is exactly -i/theta (the projected
equation y^H P(i theta) y = 0), and the residual is

    C v + (i/theta) v = (-mu^2 P(i theta) q, 0),   P(lambda) = K + lambda G + lambda^2 M,

so its relative residual, the quantity the Lanczos solver's convergence test bounds by ``tol``,

    rho = |mu|^2 ||P(i theta) q||_{K^-1} / (nu sqrt(|mu|^2 q^H K q + q^H M q)),  nu = 1/theta,

is computed on the full system (one solve with K per mode).  Because iC is self-adjoint in that
inner product:

- (Krylov-Bogoliubov) an eigenvalue nu* lies within rho nu of nu;
- (Kato-Temple, Parlett, The Symmetric Eigenvalue Problem, Thm. 10.5.1) if (alpha, beta) holds nu
  and exactly one eigenvalue nu*, then nu - (rho nu)^2 / (beta - nu) <= nu* <= nu +
  (rho nu)^2 / (nu - alpha).

The Rayleigh quotient is exact only in exact arithmetic: theta comes from the projected
matrices, whose rounding is about eps times their largest entry (the energy of the basis's
stiffest direction, up to 1e9 times the lowest mode's on the paper's fan), so for the lowest
modes y^H P(i theta) y = 0 may hold only to far more than eps relative.  The defect is measured
on the full system, d = q^H P(i theta) q (from the residual), and its distance from the
quotient of C, s = |<v, C v + (i/theta) v>| / <v, v> = nu^3 |d| / (nu^2 q^H K q + q^H M q), is
added to every radius; where s is not negligible against the tolerance, one Newton step on
the quotient, theta + d / (g_y + 2 theta m_y), and the residual again.

Sylvester's inertia of ``K - sigma^2 M + i sigma G`` (symblade.linalg.gyroscopic.
frequencies_below) counts the frequencies below sigma; when it counts exactly the k Ritz
values below sigma and their intervals [nu_j - r_j, nu_j + r_j], r_j = rho_j nu_j + s_j, are
disjoint and above 1/sigma, each interval holds exactly one eigenvalue and no mode is
missing.  The neighbouring intervals then give alpha and beta, and the frequency bound of each
mode is

    |omega* - theta| <= theta delta / (nu - delta),
    delta = min(r, s + (rho nu)^2 / min(beta - nu - s, nu - s - alpha)),

rigorous up to the rounding of the residual (about machine precision relative to ||K q||; the
elastic stiffness's products come in deformation coordinates, symblade.analysis.reduced_fan,
so that this rounding does not grow as n^4 with the mesh).  A pair is *certified* when the
count confirms completeness and its bound is at most a given fraction of its frequency.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from . import banded
from .banded import BandMatrix
from ..errors import NotPositiveDefinite
from .gyroscopic import StiffnessSolver, normalised_eigenpairs, frequencies_below

# The Rayleigh quotient's defect measured on the full system is corrected by a Newton step
# where its share of the certificate's tolerance is above this
DEFECT_SHARE = 1e-3
# A candidate direction is dropped when its part outside the others is below this fraction of
# the largest candidate's mass norm: a mode is then represented to 1e-10 (its frequency to about
# 1e-20), and a kept direction is orthonormalised to about eps / DEFLATION.
DEFLATION = 1e-10


def mass_orthonormal(mass: BandMatrix, candidates: np.ndarray) -> np.ndarray:
    """A real basis V (n, m), V^T M V = I, of the span of the real ``candidates`` (n, c), every
    direction whose part outside the others is below DEFLATION of the largest column's mass norm
    dropped (modes of neighbouring anchors nearly coincide: their differences are what is kept).
    With M = Um^T Um (band Cholesky), a QR factorisation with column pivoting of Um X = Q R
    orders the directions by what they add; the leading r columns give V = X_r R_r^-1, and the
    deflation is read off R's diagonal to rounding, without squaring the condition number as a
    Gram matrix would."""
    candidates = np.ascontiguousarray(candidates, dtype=float)
    factor, failed = banded.cholesky_upper(mass.upper)
    if failed >= 0:
        raise NotPositiveDefinite(f"mass matrix is not positive definite (pivot {failed})")
    weighted = np.empty_like(candidates)
    banded.upper_product_columns(factor, candidates, weighted)
    triangle, pivots = sla.qr(weighted, mode="r", pivoting=True)  # R alone: Q is not needed
    diagonal = np.abs(np.diag(triangle))
    rank = int(np.count_nonzero(diagonal > DEFLATION * diagonal[0]))
    basis = sla.solve_triangular(triangle[:rank, :rank], candidates[:, pivots[:rank]].T,
                                 trans="T", lower=False).T  # X_r R_r^-1
    # one Cholesky QR pass in the mass inner product: orthonormal to rounding
    gram = basis.T @ (mass @ basis)
    lower = np.linalg.cholesky(0.5 * (gram + gram.T))
    return sla.solve_triangular(lower, basis.T, lower=True).T


@dataclass
class ProjectedSystem:
    """The band matrices of each role per power of the parameter (``stiffness``,
    ``gyroscopic``: {power: BandMatrix}; ``mass``: a BandMatrix), projected on the
    mass-orthonormal ``basis`` V: ``products[role][k] = A_k V`` (n, m) for the residuals and
    ``projected[role][k] = V^T A_k V`` (m, m); ``stacked_products`` holds the A_k V of all
    ``terms`` (role, k) side by side.  ``stiffness_products``: {power: callable(V) ->
    (A_k V, V^T A_k V)} for stiffness parts whose band products lose digits (the transport-
    invariant elastic stiffness, whose nodal entries are n^4 times its lowest eigenvalue: the
    caller computes them in deformation coordinates)."""

    basis: np.ndarray
    stiffness: dict
    gyroscopic: dict
    mass: BandMatrix
    stiffness_products: dict | None = None

    def __post_init__(self):
        self.products, self.projected = {}, {}
        self._bands_at = self._projected_at = (None, None)  # the last parameter's matrices
        accurate = self.stiffness_products or {}
        for role, parts in (("stiffness", self.stiffness), ("gyroscopic", self.gyroscopic),
                            ("mass", {0: self.mass})):
            self.products[role], self.projected[role] = {}, {}
            for k, part in parts.items():
                if role == "stiffness" and k in accurate:
                    product, projected = accurate[k](self.basis)
                else:
                    product = part @ self.basis
                    projected = self.basis.T @ product
                self.products[role][k], self.projected[role][k] = product, projected
        # every term's full product side by side: the residuals of all Ritz pairs at any
        # parameter are one product with it (a new term of K(p) is one more block)
        self.terms = [(role, k) for role in ("stiffness", "gyroscopic", "mass")
                      for k in self.products[role]]
        self.stacked_products = np.hstack([self.products[role][k] for role, k in self.terms])
        m = self.basis.shape[1]
        for slot, (role, k) in enumerate(self.terms):  # views of it, not copies
            self.products[role][k] = self.stacked_products[:, slot * m:(slot + 1) * m]

    def term_coefficients(self, parameter: float, theta: np.ndarray) -> list:
        """The factor of each term of ``stacked_products`` in P(i theta) = K + i theta G -
        theta^2 M at the parameter: parameter^k times 1, i theta, -theta^2 by role ((k,) per
        Ritz value theta)."""
        factors = {"stiffness": np.ones_like(theta), "gyroscopic": 1j * theta,
                   "mass": -theta**2}
        return [parameter**k * factors[role] for role, k in self.terms]

    @property
    def size(self) -> int:
        return self.basis.shape[1]

    def _combined(self, table, role, parameter):
        return sum(parameter**k * value for k, value in table[role].items())

    def projected_matrices(self, parameter: float) -> tuple:
        """(Mr, Gr, Kr) at the parameter: symmetric Mr, Kr and skew Gr (m, m) (the last
        parameter's kept)."""
        kept, matrices = self._projected_at  # one read: the speeds of a pool share the system
        if kept == parameter:
            return matrices
        stiffness = self._combined(self.projected, "stiffness", parameter)
        gyroscopic = self._combined(self.projected, "gyroscopic", parameter) \
            if self.gyroscopic else np.zeros((self.size, self.size))
        mass = self.projected["mass"][0]
        matrices = (0.5 * (mass + mass.T), 0.5 * (gyroscopic - gyroscopic.T),
                    0.5 * (stiffness + stiffness.T))
        self._projected_at = (parameter, matrices)
        return matrices

    def band_matrices(self, parameter: float) -> tuple:
        """The full (M, G, K) at the parameter as band matrices (the last parameter's kept)."""
        kept, matrices = self._bands_at  # one read: the speeds of a pool share the system
        if kept == parameter:
            return matrices

        def combined(parts, skew):
            return BandMatrix(sum(parameter**k * part.upper for k, part in parts.items()), skew)

        n = self.basis.shape[0]
        gyroscopic = combined(self.gyroscopic, True) if self.gyroscopic else \
            BandMatrix(np.zeros((n, 1)), skew=True)
        matrices = (self.mass, gyroscopic, combined(self.stiffness, False))
        self._bands_at = (parameter, matrices)
        return matrices


@dataclass(frozen=True)
class RitzModes:
    """Ritz pairs of the projected system: ``omega`` [rad/s] ascending, ``vectors`` q = V y
    (n, k) mass-normalised (the largest component real and positive, as the full solvers give
    them); ``residuals`` rho (relative, see the module),
    ``bounds`` the frequency bound [rad/s] (inf where the certificate fails), ``complete``
    whether the inertia count confirmed that no mode below the highest is missing,
    ``certified`` per mode."""

    omega: np.ndarray
    vectors: np.ndarray
    residuals: np.ndarray
    bounds: np.ndarray
    complete: bool
    certified: np.ndarray


def projected_modes(system: ProjectedSystem, parameter: float, n_modes: int) -> tuple:
    """(theta (n_modes + 1,), y (m, n_modes + 1)): the lowest Ritz frequencies [rad/s] and their
    reduced vectors (one more than wanted: it places the frequency count).  The Hermitian
    reduction of symblade.linalg.gyroscopic.solve_dense on the small matrices: with Kr = L L^T
    and x = (L^T y, lambda y), lambda x = S x with the real skew S = [[0, L^T], [-L, -Gr]] of
    size 2m, taking Mr = I (it is, to rounding: certify recomputes each frequency with the
    exact Mr).  Raises numpy.linalg.LinAlgError if Kr is not positive definite."""
    _, gyroscopic, stiffness = system.projected_matrices(parameter)
    m = system.size
    wanted = min(n_modes + 1, m)
    lower = np.linalg.cholesky(0.5 * (stiffness + stiffness.T))
    skew = np.block([[np.zeros((m, m)), lower.T], [-lower, -gyroscopic]])
    # S^T S = -S^2 is symmetric with the eigenvalues omega^2, each twice: its lowest 2 wanted
    # eigenvectors span the invariant subspace of S of the wanted +-i omega (a real symmetric
    # problem, cheaper than the Hermitian iS); the Hermitian problem on that subspace then
    # separates the modes, to rounding however close their frequencies.  S^T S by blocks:
    # [[L^T L, L^T G], [G^T L, L L^T + G^T G]]
    coupling = lower.T @ gyroscopic
    squared = np.block([[lower.T @ lower, coupling],
                        [coupling.T, lower @ lower.T + gyroscopic.T @ gyroscopic]])
    # all of its eigenpairs by divide and conquer: cheaper than a subset by LAPACK's
    # relatively robust representations or bisection and inverse iteration, which the
    # doubled eigenvalues slow down
    _, subspace = np.linalg.eigh(squared)
    subspace = subspace[:, :2 * wanted]
    values, small = np.linalg.eigh(1j * (subspace.T @ skew @ subspace))
    # i S x = -omega x: the positive omega are the negative eigenvalues, nearest zero last
    omega, vectors = -values[:wanted][::-1], subspace @ small[:, :wanted][:, ::-1]
    # y = L^-T x_1: the projected vector in the coordinates of the basis
    return omega, sla.solve_triangular(lower.T, vectors[:m], lower=False)


def _times(parts: dict, parameter: float, y: np.ndarray) -> np.ndarray:
    """sum_k parameter^k parts[k] @ y for real parts and complex y (real products: no complex
    copy of the (n, m) parts)."""
    real = sum(parameter**k * (part @ y.real) for k, part in parts.items())
    imaginary = sum(parameter**k * (part @ y.imag) for k, part in parts.items())
    return real + 1j * imaginary


def _residuals(system: ProjectedSystem, parameter: float, theta, y) -> np.ndarray:
    """r_j = P(i theta_j) q_j = sum over the terms A_t of c_t(theta_j) (A_t V) y_j (n, k): all
    terms of all modes as one real product, the real parts then the imaginary ones."""
    coefficients = np.vstack([factor * y for factor in system.term_coefficients(parameter,
                                                                                  theta)])
    stacked = system.stacked_products @ np.hstack([coefficients.real, coefficients.imag])
    k = y.shape[1]
    return stacked[:, :k] + 1j * stacked[:, k:]


def certify(system: ProjectedSystem, parameter: float, omega, reduced, n_modes: int,
            stiffness_solver: StiffnessSolver, tolerance: float, count_margin: float,
            inertia_options=None) -> RitzModes:
    """The Ritz pairs' residuals on the full system, their frequency bounds and the count that
    confirms none is missing (module docstring); ``omega``, ``reduced`` from projected_modes
    (n_modes + 1 of them where the basis has that many), ``stiffness_solver`` solves with the
    full K at the parameter.  A pair is certified when its frequency bound is at most
    ``tolerance`` times its frequency and the count (at sigma halfway to the next Ritz
    frequency, which leaves the highest mode a gap for its bound; theta_k (1 + count_margin)
    without one) finds exactly the n_modes frequencies."""
    k = min(n_modes, omega.size)
    y = reduced[:, :k]
    mass, gyroscopic, stiffness = system.projected_matrices(parameter)
    # theta: the positive root of y^H P(i theta) y = k_y - theta g_y - theta^2 m_y = 0 (y^H Gr y
    # = i g_y), whatever the rounding of the small eigen-solve: the Rayleigh quotient the bound
    # needs
    stiffness_energy = np.real(np.einsum("ij,ij->j", y.conj(), _times({0: stiffness}, 1.0, y)))
    mass_energy = np.real(np.einsum("ij,ij->j", y.conj(), _times({0: mass}, 1.0, y)))
    coupling = np.imag(np.einsum("ij,ij->j", y.conj(), _times({0: gyroscopic}, 1.0, y)))
    theta = 2.0 * stiffness_energy / (coupling + np.sqrt(coupling**2 + 4.0 * mass_energy *
                                                         stiffness_energy))
    if np.any(np.diff(theta) < 0.0):
        order = np.argsort(theta, kind="stable")
        theta, y = theta[order], y[:, order]
        stiffness_energy, mass_energy = stiffness_energy[order], mass_energy[order]
        coupling = coupling[order]
    vectors = _times({0: system.basis}, 1.0, y)  # q = V y
    coupling_slope = coupling + 2.0 * theta * mass_energy  # -d/dtheta of y^H P(i theta) y
    for correction in range(2):
        residuals = _residuals(system, parameter, theta, y)
        # the Rayleigh quotient's defect on the full system, q^H P(i theta) q (zero at the
        # quotient): the projected matrices' rounding, eps times their largest entry, may be
        # far above it for the lowest modes
        defect = np.real(np.einsum("ij,ij->j", vectors.conj(), residuals))
        nu = 1.0 / theta
        # its distance from the quotient of C, |<v, w>| / <v, v> = nu^3 |d| / (nu^2 k + m)
        shift = nu**3 * np.abs(defect) / (nu**2 * stiffness_energy + mass_energy)
        if correction or np.all(shift <= DEFECT_SHARE * tolerance * nu):
            break
        theta = theta + defect / coupling_slope  # a Newton step to the quotient
    stacked = np.hstack([residuals.real, residuals.imag])
    solved = np.empty_like(stacked)
    stiffness_solver.columns(stacked, solved)
    residual_energy = np.einsum("ij,ij->j", stacked, solved)
    residual_energy = residual_energy[:k] + residual_energy[k:]  # r^H K^-1 r
    rho = nu * np.sqrt(np.maximum(residual_energy, 0.0)) / np.sqrt(
        nu**2 * stiffness_energy + mass_energy)  # |mu|^2 ||r|| / (nu ||v||)
    # Krylov-Bogoliubov: an eigenvalue 1/omega within rho nu of the quotient, so within this
    # of nu
    radius = rho * nu + shift

    # the count: below sigma exactly the k frequencies, their intervals disjoint and above
    # 1/sigma
    sigma = 0.5 * (theta[-1] + omega[k]) if omega.size > k else theta[-1] * (1.0 + count_margin)
    lower_ends, upper_ends = nu - radius, nu + radius
    separated = bool(np.all(lower_ends[:-1] > upper_ends[1:])) and lower_ends[-1] > 1.0 / sigma
    complete = False
    if separated and np.all(rho < 1.0):
        M, G, K = system.band_matrices(parameter)
        complete = frequencies_below(M, G, K, sigma, inertia_options) == k
    if complete:
        beta = np.concatenate([[math.inf], lower_ends[:-1]])  # the next larger eigenvalue's floor
        alpha = np.concatenate([upper_ends[1:], [1.0 / sigma]])
        # Kato-Temple about the quotient, which lies within ``shift`` of nu
        with np.errstate(divide="ignore"):
            temple = (rho * nu)**2 / np.minimum(beta - nu - shift, nu - shift - alpha)
        delta = np.minimum(radius, temple + shift)
        bounds = theta * delta / (nu - delta)
    else:
        bounds = np.full(k, math.inf)
    # their mass norm y^H (V^T M V) y from the projected mass
    finished = normalised_eigenpairs(theta, vectors, system.mass, "reduced-basis",
                                     mass_norms=np.sqrt(mass_energy))
    return RitzModes(omega=finished.omega, vectors=finished.vectors, residuals=rho,
                     bounds=bounds, complete=complete,
                     certified=complete & (bounds <= tolerance * theta))
