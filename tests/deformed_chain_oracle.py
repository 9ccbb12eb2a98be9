"""Independent oracle: the spinning offset blade as a geometrically exact chain of rigid bodies,
linearised about its own deformed equilibrium, every derivative taken numerically.

Written from the physics alone (no symblade kernel, no symblade.mbs): the paper's multibody
discretisation (section 2) of a straight uniform blade of length L, n joints at the stations
``x_k = (k - 1/2) l``, ``l = L / n``, the last body the half-length tip piece.  Each joint turns
or moves everything outboard of it, in this order: an elongation s along the parent's span axis,
the torsion phi about the span axis through the shear centre S, then the flap and lag rotations
about the parent's y and z axes through the neutral axis N, each by an exact rotation matrix.
Body k carries its mass m l at its centre of gravity M (section offset r_M) and the inertia
tensor of the section's mass moments about M times its length plus ``m l^3 / 12`` about y and z.
Springs EA/l, GJ/l, EI_flap/l, EI_lag/l on the joint coordinates.

In the rotating frame (rotor speed Omega about +z, hub radius 0) the Lagrangian of the chain is

    T = sum_b 1/2 m_b |c_b' + Omega e3 x c_b|^2 + 1/2 (w_b + Omega e3) . I_b (w_b + Omega e3),

    V = 1/2 q . K_s q,

c_b the centre of gravity, w_b the angular velocity and I_b the inertia tensor of body b in the
rotating frame.  Split T = T2 + T1 + T0 by powers of the rates: T0 = 1/2 Omega^2 (m |P c|^2 +
e3 . I e3) (P drops z) acts as the potential -T0 of the centrifugal field, evaluated at the
deformed configuration (so the load follows the deformation exactly); T1 = g(q) . q' gives the
gyroscopic matrix G = dg/dq - (dg/dq)^T; T2 = 1/2 q' . M(q) q'.  The steady state solves
grad(V - T0) = 0 (Newton's method, load stepping in Omega^2), and the modes are those of
``M q'' + G q' + K q = 0`` with K the Hessian of V - T0 there.

Derivatives: the kinematic Jacobians dc/dq and w = axial(dR/dq R^T) by complex steps (exact to
round-off); the gradient of T0 from them in closed form (``d(1/2 e3 . R I0 R^T e3) = dtheta .
(I e3 x e3)``); K and dg/dq by central differences of those.  The chain converges to the beam
as the bodies shrink (the rotation order inside a joint errs by O(l)); the FEM is compared with
the Richardson extrapolation of two chains.

beam_kinetic_energies: the kinetic energy of the rigid section on the quadratic element of the
geometrically exact beam (positions and Gibbs parameters interpolated), at any configuration,
for checking the elements' mass and gyroscopic matrices about a deformed state.
"""
from __future__ import annotations

import numpy as np
import scipy.linalg

E3 = np.array([0.0, 0.0, 1.0])


def _rotations(axis: int, angles: np.ndarray) -> np.ndarray:
    """(B, 3, 3) rotation matrices about the coordinate axis by ``angles`` (B,), complex allowed."""
    c, s = np.cos(angles), np.sin(angles)
    out = np.zeros(angles.shape + (3, 3), dtype=angles.dtype)
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    out[..., axis, axis] = 1.0
    out[..., i, i] = c
    out[..., j, j] = c
    out[..., i, j] = -s
    out[..., j, i] = s
    return out


class OffsetChain:
    """The chain of a uniform straight section at 0 deg pitch.

    ``section``: dict with mass_per_length, EA, EI_flap (about y), EI_lag (about z), GJ, the
    mass moments about M ``j_lag`` = int rho eta^2 and ``j_flap`` = int rho zeta^2, and the
    offsets ``r_M``, ``r_N``, ``r_S`` (eta, zeta) [m] of the centre of gravity, neutral axis
    and shear centre from the pitch axis B."""

    def __init__(self, section: dict, length: float, n_bodies: int):
        self.n = n_bodies
        l = length / n_bodies
        self.stations = (np.arange(n_bodies) + 0.5) * l
        self.lengths = np.full(n_bodies, l)
        self.lengths[-1] = 0.5 * l
        self.masses = section["mass_per_length"] * self.lengths
        self.r_m, self.r_n, self.r_s = (np.array([0.0, *section[name]])
                                        for name in ("r_M", "r_N", "r_S"))
        self.body_inertias = np.zeros((n_bodies, 3, 3))
        j_lag, j_flap = section["j_lag"], section["j_flap"]
        self.body_inertias[:, 0, 0] = (j_lag + j_flap) * self.lengths
        self.body_inertias[:, 1, 1] = j_flap * self.lengths + self.masses * self.lengths**2 / 12
        self.body_inertias[:, 2, 2] = j_lag * self.lengths + self.masses * self.lengths**2 / 12
        per_joint = np.array([section["EA"], section["GJ"], section["EI_flap"], section["EI_lag"]])
        self.springs = np.diag(np.tile(per_joint, n_bodies) / l)

    # -- kinematics ---------------------------------------------------------------------------
    def kinematics(self, q: np.ndarray):
        """Batched forward kinematics: q (B, 4n) -> centres of gravity (B, n, 3), body
        rotations (B, n, 3, 3) and the tip's pitch axis point (B, 3)."""
        batch = q.shape[0]
        rotation = np.broadcast_to(np.eye(3, dtype=q.dtype), (batch, 3, 3)).copy()
        origin = np.zeros((batch, 3), dtype=q.dtype)
        centres = np.zeros((batch, self.n, 3), dtype=q.dtype)
        rotations = np.zeros((batch, self.n, 3, 3), dtype=q.dtype)
        previous = 0.0
        for k in range(self.n):
            origin = origin + rotation[:, :, 0] * (self.stations[k] - previous)
            s, phi, flap, lag = (q[:, 4 * k + j] for j in range(4))
            origin = origin + rotation[:, :, 0] * s[:, None]
            for axis, angle, pivot in ((0, phi, self.r_s), (1, flap, self.r_n),
                                       (2, lag, self.r_n)):
                # turn about the axis through the pivot (section offset): the pivot stays put
                point = origin + rotation @ pivot
                rotation = rotation @ _rotations(axis, angle)
                origin = point - rotation @ pivot
            centres[:, k] = origin + rotation @ (0.5 * self.lengths[k] * np.eye(3)[0] + self.r_m)
            rotations[:, k] = rotation
            previous = self.stations[k]
        tip = origin + rotation[:, :, 0] * self.lengths[-1]
        return centres, rotations, tip

    def jacobians(self, q: np.ndarray, step: float = 1e-30):
        """Complex-step Jacobians at each of q (B, 4n): dc/dq (B, n, 3, 4n) and the angular
        velocity map (B, n, 3, 4n), plus the centres and rotations at q."""
        batch, dofs = q.shape
        perturbed = q[:, None, :] + 1j * step * np.eye(dofs)[None]
        centres, rotations, _ = self.kinematics(perturbed.reshape(batch * dofs, dofs))
        centres = centres.reshape(batch, dofs, self.n, 3)
        rotations = rotations.reshape(batch, dofs, self.n, 3, 3)
        d_centres = np.moveaxis(centres.imag / step, 1, -1)
        d_rotations = rotations.imag / step
        base = rotations.real[:, 0]  # (B, n, 3, 3)
        spin = d_rotations @ np.swapaxes(base, -1, -2)[:, None]  # skew(w) per dof
        angular = np.stack([spin[..., 2, 1], spin[..., 0, 2], spin[..., 1, 0]], axis=-1)
        return d_centres, np.moveaxis(angular, 1, -1), centres.real[:, 0], base

    # -- energies -----------------------------------------------------------------------------
    def gradient(self, q: np.ndarray, omega: float) -> np.ndarray:
        """grad(V - T0) at each of q (B, 4n)."""
        d_centres, angular, centres, rotations = self.jacobians(q)
        inertias = rotations @ self.body_inertias @ np.swapaxes(rotations, -1, -2)
        plane = centres * np.array([1.0, 1.0, 0.0])
        force = self.masses[None, :, None] * plane  # d(1/2 m |P c|^2)/dc
        torque = np.cross(inertias[..., :, 2], E3)  # d(1/2 e3.I e3)/dtheta
        centrifugal = (np.einsum("bnxj,bnx->bj", d_centres, force)
                       + np.einsum("bnxj,bnx->bj", angular, torque))
        return q @ self.springs - omega**2 * centrifugal

    def gyroscopic_vector(self, q: np.ndarray, omega: float) -> np.ndarray:
        """g(q) of T1 = g . q' at each of q (B, 4n)."""
        d_centres, angular, centres, rotations = self.jacobians(q)
        inertias = rotations @ self.body_inertias @ np.swapaxes(rotations, -1, -2)
        carried = self.masses[None, :, None] * np.cross(omega * E3, centres)
        spin = omega * inertias[..., :, 2]
        return (np.einsum("bnxj,bnx->bj", d_centres, carried)
                + np.einsum("bnxj,bnx->bj", angular, spin))

    def mass(self, q: np.ndarray) -> np.ndarray:
        d_centres, angular, _, rotations = self.jacobians(q[None])
        inertias = rotations @ self.body_inertias @ np.swapaxes(rotations, -1, -2)
        return (np.einsum("n,nxi,nxj->ij", self.masses, d_centres[0], d_centres[0])
                + np.einsum("nxi,nxy,nyj->ij", angular[0], inertias[0], angular[0]))

    def _central_jacobian(self, function, q: np.ndarray, step: float) -> np.ndarray:
        dofs = q.size
        points = np.concatenate([q + step * np.eye(dofs), q - step * np.eye(dofs)])
        values = function(points)
        return ((values[:dofs] - values[dofs:]) / (2 * step)).T  # [i, j] = d f_i / d q_j

    def stiffness(self, q: np.ndarray, omega: float, step: float = 1e-6) -> np.ndarray:
        hessian = self._central_jacobian(lambda p: self.gradient(p, omega), q, step)
        return 0.5 * (hessian + hessian.T)

    def gyroscopic(self, q: np.ndarray, omega: float, step: float = 1e-6) -> np.ndarray:
        dg = self._central_jacobian(lambda p: self.gyroscopic_vector(p, omega), q, step)
        return dg - dg.T

    # -- steady state and modes ---------------------------------------------------------------
    def equilibrium(self, omega: float, steps: int = 2, tolerance: float = 1e-10,
                    max_iterations: int = 40) -> np.ndarray:
        """grad(V - T0) = 0 by Newton's method, Omega^2 raised in ``steps`` equal steps."""
        q = np.zeros(4 * self.n)
        for load in np.linspace(1.0 / steps, 1.0, steps):
            speed = omega * np.sqrt(load)
            scale = np.linalg.norm(self.gradient(np.zeros((1, q.size)), speed)[0])
            for _ in range(max_iterations):
                residual = self.gradient(q[None], speed)[0]
                if np.linalg.norm(residual) < tolerance * scale:
                    break
                q = q - np.linalg.solve(self.stiffness(q, speed), residual)
            else:
                raise RuntimeError(f"chain equilibrium not converged at Omega = {speed}")
        return q

    def frequencies_hz(self, q: np.ndarray, omega: float, n_modes: int) -> np.ndarray:
        """The lowest undamped frequencies [Hz] of the chain linearised about q."""
        return gyroscopic_frequencies_hz(self.mass(q), self.gyroscopic(q, omega),
                                         self.stiffness(q, omega), n_modes)


def gyroscopic_frequencies_hz(mass, gyroscopic, stiffness, n_modes: int) -> np.ndarray:
    """The lowest n_modes frequencies [Hz] of M q'' + G q' + K q = 0, dense, in first-order
    form (the positive imaginary parts of the eigenvalues of the pencil)."""
    dofs = mass.shape[0]
    zero, unit = np.zeros((dofs, dofs)), np.eye(dofs)
    eigenvalues = scipy.linalg.eigvals(np.block([[zero, unit], [-stiffness, -gyroscopic]]),
                                       np.block([[unit, zero], [zero, mass]]))
    return np.sort(eigenvalues.imag[eigenvalues.imag > 0])[:n_modes] / (2 * np.pi)


# -- the kinetic energy of the quadratic beam element, at any configuration -------------------
def _skew(a):
    zero = np.zeros_like(a[..., 0])
    return np.stack([np.stack([zero, -a[..., 2], a[..., 1]], -1),
                     np.stack([a[..., 2], zero, -a[..., 0]], -1),
                     np.stack([-a[..., 1], a[..., 0], zero], -1)], -2)


def gibbs_rotation(c):
    """R(c) = I + 4 / (4 + c.c) (skew c + skew(c)^2 / 2), Gibbs parameters c (..., 3)."""
    skew = _skew(c)
    factor = 4.0 / (4.0 + np.sum(c * c, axis=-1))[..., None, None]
    return np.eye(3) + factor * (skew + 0.5 * skew @ skew)


def beam_kinetic_energies(nodes, rates, section: dict, lengths, omega: float, points, weights,
                          step: float = 1e-30):
    """(T2, T1) of the geometrically exact beam in the rotating frame, hub radius 0, at nodal
    values ``nodes`` (n_nodes, 6: position of the pitch axis B and Gibbs parameters; three
    nodes per element at xi = 0, 1/2, 1, quadratic Lagrange interpolation) moving at ``rates``
    (same shape): ``T = 1/2 int rho |X' + Omega e3 x X|^2 dA``, ``X = x + R r`` over the rigid
    section (unpitched), split into T2 (quadratic in the rates) and T1 (linear), integrated by
    the rule (points, weights) on [0, 1].  R' by a complex step along the rates."""
    shape = np.stack([2 * (points - 0.5) * (points - 1), -4 * points * (points - 1),
                      2 * points * (points - 0.5)], axis=1)  # (n_points, 3)
    m = section["mass_per_length"]
    r_m = np.array([0.0, *section["r_M"]])
    second = m * np.outer(r_m, r_m) + np.diag([0.0, section["j_lag"], section["j_flap"]])
    spin = _skew(omega * E3)
    t2 = t1 = 0.0
    for e, length in enumerate(lengths):
        values = shape @ nodes[2 * e:2 * e + 3]
        velocities = shape @ rates[2 * e:2 * e + 3]
        x, c, x_t, c_t = values[:, :3], values[:, 3:], velocities[:, :3], velocities[:, 3:]
        rotation = gibbs_rotation(c)
        rotation_t = gibbs_rotation(c + 1j * step * c_t).imag / step
        density2 = 0.5 * (m * np.sum(x_t * x_t, 1)
                          + 2 * m * np.einsum("pi,pij,j->p", x_t, rotation_t, r_m)
                          + np.einsum("pij,jk,pik->p", rotation_t, second, rotation_t))
        carried_x = x @ spin.T  # Omega e3 x x
        density1 = (m * np.sum(x_t * carried_x, 1)
                    + m * np.einsum("pi,ij,pjk,k->p", x_t, spin, rotation, r_m)
                    + m * np.einsum("pij,j,pi->p", rotation_t, r_m, carried_x)
                    + np.einsum("pij,jk,pik->p", rotation_t, second,
                                np.einsum("ij,pjk->pik", spin, rotation)))
        t2 = t2 + length * weights @ density2
        t1 = t1 + length * weights @ density1
    return t2, t1
