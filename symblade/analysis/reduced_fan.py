"""The blade's side of the reduced-basis fan (symblade.linalg.reduced_basis): its matrices by
power of the rotor speed, the elastic stiffness's products in deformation coordinates, and which
blades the reduced path carries."""
from __future__ import annotations

import math

import numpy as np
import scipy.sparse as sps

from ..errors import NotPositiveDefinite
from ..fem.assembly import BladeMatrices, NODE_DOFS, element_dof_map
from ..fem.deformation import transport
from ..fem.kind_stiffness import kind_stiffness_matrices
from ..fem.stiffness import deformation_solver
from ..linalg.banded import BandMatrix, scatter_elements
from ..linalg.reduced_basis import ProjectedSystem, certify, mass_orthonormal, projected_modes
from . import modes
from .modal import ModalResult


def matrices_by_power(matrices: BladeMatrices) -> tuple:
    """({power: K_k}, {power: G_k}, M) as band matrices: K(Omega) = sum Omega^k K_k and
    G(Omega) = sum Omega^k G_k (Omega [rad/s]), each with its factor (equation (3))."""
    stiffness = {k: BandMatrix(v) for k, v in matrices.by_power("stiffness").items()}
    gyroscopic = {k: BandMatrix(v, skew=True) for k, v in matrices.by_power("gyroscopic").items()}
    mass = matrices.mass()
    return stiffness, gyroscopic, mass


def nodal_bands(matrices: BladeMatrices) -> dict:
    """{power: the upper band of the stiffness's nodal part} for each power of Omega that has a
    deformation part: the nodal parts of the elements (split matrices, e.g. Kg beside the
    strain energy's Hessian about the steady strain), of the tip body and of the root,
    assembled (None where the power's stiffness is all deformation)."""
    dof_map = element_dof_map(matrices.n_elements, matrices.order, matrices.root_free,
                              matrices.shear_flexible)
    nodes = matrices.nodal_indices
    width = next(iter(matrices.matrices.values())).upper.shape[1]
    bands = {}
    for power in matrices.deformation_stiffness:
        band, parts = np.zeros((matrices.n_dofs, width)), 0
        if power in matrices.nodal_stiffness:
            parts += 1
            scatter_elements(np.ascontiguousarray(matrices.nodal_stiffness[power]), dof_map,
                             1.0, band)
        for points, index in ((matrices.tip_stiffness, nodes[-1]),
                              (matrices.root_stiffness, nodes[0])):
            if power in points:
                parts += 1
                scatter_elements(np.ascontiguousarray(points[power][None]), index[None, :],
                                 1.0, band)
        bands[power] = BandMatrix(band) if parts else None
    return bands


def deformation_products(matrices: BladeMatrices) -> dict:
    """{power: callable(V) -> (K_k V, V^T K_k V)} for each power of Omega whose stiffness has a
    deformation part: that part from each element's deformation x_e = (q_outboard - P
    q_inboard, bubbles) and its clamped stiffness D_e (symblade.fem.deformation), V^T D V =
    sum_e X_e^T D_e X_e without the cancellation of the nodal entries, D V the element forces
    D_e X_e assembled (the outboard node and bubbles get them, the inboard node -P^T times
    them), plus the power's nodal part by its band (``nodal_bands``).  Each power is projected
    with its own speed dependence: the elastic stiffness at Omega^0, the strain energy's
    Hessian about the steady strain (the trapeze term, deformation part of Kg) at Omega^2
    beside Kg's and Kf's nodal parts."""
    dof_map = element_dof_map(matrices.n_elements, matrices.order, matrices.root_free,
                              matrices.shear_flexible)
    lengths = np.diff(matrices.node_positions)
    transports = np.array([transport(h) for h in lengths])  # (e, 6, 6)
    inboard, outboard = dof_map[:, :NODE_DOFS], dof_map[:, NODE_DOFS:]
    n = matrices.n_dofs
    nodal = nodal_bands(matrices)
    # the assembly of the element forces as one sparse product (rows: the DOFs, the clamped
    # root's index -1 dropped; columns: each element's outboard entries, then its inboard ones)
    rows = np.concatenate([outboard.ravel(), inboard.ravel()])
    rows = np.where(rows < 0, n, rows)
    columns = np.arange(rows.size)
    scatter = sps.csr_matrix((np.ones(rows.size), (rows, columns)),
                             shape=(n + 1, rows.size))[:n]

    def products_of(clamped, nodal_band):
        def products(basis):
            m = basis.shape[1]
            padded = np.vstack([basis, np.zeros((1, m))])  # index -1: the clamped root
            x = padded[outboard]  # (e, s, m): outboard node then bubbles
            x[:, :NODE_DOFS] -= transports @ padded[inboard]
            forces = clamped @ x
            projected = x.reshape(-1, m).T @ forces.reshape(-1, m)
            inboard_forces = -(transports.transpose(0, 2, 1) @ forces[:, :NODE_DOFS])
            product = scatter @ np.vstack([forces.reshape(-1, m), inboard_forces.reshape(-1, m)])
            if nodal_band is not None:
                nodal_product = nodal_band @ basis
                product = product + nodal_product
                projected = projected + basis.T @ nodal_product
            return product, 0.5 * (projected + projected.T)
        return products

    return {k: products_of(v, nodal[k]) for k, v in matrices.deformation_stiffness.items()}


def reduced_reason(blade, matrices: BladeMatrices, damped: bool) -> str | None:
    """Why the reduced path cannot carry this fan (None: it can): it projects matrices that are
    polynomials in Omega about the straight, undeformed blade, with no damping."""
    if damped:
        return "the blade has damping (the reduced path projects the undamped gyroscopic system)"
    if blade.root.free:
        return ("the root has springs or hinges (their steady state depends on the speed and a "
                "hinge's rigid mode is not certified)")
    return None


# Anchors outside an interval whose modes join its basis, on either side
NEIGHBOURS = 1


class ReducedSolves:
    """solve_at(speed) -> ModalResult for fan_diagram by the certified reduced basis: anchors
    (full solves, ``full_solve(speed)``) at the ends and the middle of the requested speeds,
    each interval between neighbouring anchors projected on the span of the modes of its two
    anchors and of the NEIGHBOURS nearest ones outside it on either side (their real and
    imaginary parts: the conjugate modes belong to the basis as much as the modes), every
    requested speed inside solved on it and certified
    (symblade.linalg.reduced_basis.certify).  Where a speed's bound exceeds ``tolerance``
    (relative) the interval gets an anchor at its middle requested speed and both halves are
    solved again, until every speed is certified or an anchor.  A speed the reduced path cannot
    certify otherwise (an inserted one, a stiffness that is not positive definite) is solved in
    full and kept with the anchors.  ``bounds[speed]`` holds each reduced speed's frequency
    bounds [Hz].  ``pool``: an executor for the speeds of an interval (their results do not
    depend on it)."""

    def __init__(self, blade, matrices: BladeMatrices, speeds, n_solve: int, options,
                 tolerance: float, full_solve, pool=None):
        self.blade, self.matrices, self.n_solve, self.pool = blade, matrices, n_solve, pool
        self.options, self.tolerance, self.full_solve = options, tolerance, full_solve
        self.stiffness, self.gyroscopic, self.mass = matrices_by_power(matrices)
        self.accurate = deformation_products(matrices)
        self.requested = [float(s) for s in speeds]
        self.anchors = {}  # speed -> full ModalResult
        self.results, self.bounds = {}, {}
        self.intervals = []  # (low, high) of the certified intervals, ascending
        self.failed = False  # an anchor could not be solved: full solves from there on
        middle = self.requested[len(self.requested) // 2]
        self.pending = sorted({self.requested[0], middle, self.requested[-1]})

    def anchor(self, speed) -> ModalResult:
        if speed not in self.anchors:
            self.anchors[speed] = self.full_solve(speed)
        return self.anchors[speed]

    def __call__(self, speed) -> ModalResult:
        speed = float(speed)
        if speed in self.anchors:
            return self.anchors[speed]
        if speed in self.results:
            return self.results[speed]
        if speed in self.requested and not self.failed:
            self._certify_up_to(speed)
            if speed in self.anchors or speed in self.results:
                return self(speed)
        # an inserted speed: on the basis of its interval if certified there, else in full
        interval = next(((low, high) for low, high in self.intervals if low < speed < high), None)
        if interval is not None:
            result = self._reduced(self._system(*interval), speed)
            if result is not None:
                self.results[speed] = result
                return result
        return self.anchor(speed)

    def _certify_up_to(self, speed):
        """Certify the intervals between the pending anchors up to the one holding speed."""
        while len(self.pending) >= 2 and self.pending[0] < speed:
            low, high = self.pending[0], self.pending[1]
            try:
                self.anchor(low), self.anchor(high)
            except NotPositiveDefinite:
                # past a divergence: the full solves from here on say where (fan_diagram)
                self.failed = True
                return
            inside = [s for s in self.requested if low < s < high]
            split = self._solve_interval(low, high, inside)
            if split is None:
                self.intervals.append((low, high))
                self.pending.pop(0)
            else:
                self.pending.insert(1, split)

    def _solve_interval(self, low, high, inside):
        """None when every speed of ``inside`` is certified on the interval's basis (results
        stored), else the speed of the new anchor (the middle one of ``inside``), the middle
        speed tried first."""
        if not inside:
            return None
        system = self._system(low, high)
        middle = inside[len(inside) // 2]
        first = self._reduced(system, middle)
        if first is None:
            return middle
        others = [s for s in inside if s != middle]
        # each speed's solve is independent of the others: on the pool, if any (the compiled
        # kernels and LAPACK release the GIL), with the same results
        found = list(self.pool.map(lambda s: self._reduced(system, s), others)) \
            if self.pool is not None else [self._reduced(system, s) for s in others]
        if any(result is None for result in found):
            return middle
        self.results.update(zip(others, found))
        self.results[middle] = first
        return None

    def _system(self, low, high) -> ProjectedSystem:
        key = (low, high)
        cache = self.__dict__.setdefault("_systems", {})
        if key not in cache:
            # the interval's anchors and the nearest solved one outside it on either side
            solved = sorted(self.anchors)
            below = [a for a in solved if a < low][::-1][:NEIGHBOURS][::-1]
            above = [a for a in solved if a > high][:NEIGHBOURS]
            vectors = np.hstack([self.anchors[a].vectors for a in below + [low, high] + above])
            candidates = np.hstack([vectors.real, vectors.imag])
            cache.clear()  # the fan goes up in speed: one interval's system at a time
            cache[key] = ProjectedSystem(mass_orthonormal(self.mass, candidates),
                                         self.stiffness, self.gyroscopic, self.mass,
                                         self.accurate)
        return cache[key]

    def _reduced(self, system: ProjectedSystem, speed) -> ModalResult | None:
        """The certified reduced modes at the speed as a ModalResult, None where the
        certificate fails (or the stiffness is not positive definite)."""
        omega = 2.0 * math.pi * speed
        try:
            theta, reduced = projected_modes(system, omega, self.n_solve)
            solver = deformation_solver(self.matrices, omega)
        except (np.linalg.LinAlgError, NotPositiveDefinite):
            return None
        if theta.size < self.n_solve or not np.all(theta > 0.0):
            return None
        ritz = certify(system, omega, theta, reduced, self.n_solve, solver, self.tolerance,
                       self.options.count_margin, self.options)
        if not np.all(ritz.certified):
            return None
        self.bounds[speed] = ritz.bounds / (2.0 * math.pi)
        _, _, stiffness = system.band_matrices(omega)
        return modal_result(self.matrices, self.blade, speed, ritz.omega, ritz.vectors,
                            stiffness, "reduced-basis")


def modal_result(matrices: BladeMatrices, blade, speed, omega, vectors, stiffness,
                 method: str) -> ModalResult:
    """A ModalResult of undamped modes (omega [rad/s], vectors q) as symblade.solve builds it:
    shapes at the nodes, energy shares in ``stiffness`` and labels."""
    index = matrices.nodal_indices
    padded = np.vstack([vectors, np.zeros((1, vectors.shape[1]))])
    shapes = padded[index].transpose(2, 0, 1)  # root row index -1 -> zeros
    shares = modes.participation(vectors, stiffness, matrices.dof_components,
                                 kind_stiffness_matrices(matrices))
    labels, sources = modes.label_modes(shares, shapes, matrices.node_positions,
                                        not matrices.shear_flexible)
    return ModalResult(blade=blade, rotor_speed_hz=float(speed), n_elements=matrices.n_elements,
                       order=matrices.order, frequencies_hz=omega / (2.0 * math.pi),
                       mode_shapes=shapes, node_positions=matrices.node_positions,
                       method=method, vectors=vectors, participation=shares,
                       labels=tuple(labels), label_sources=tuple(sources))
