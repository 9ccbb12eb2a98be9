"""An independent answer for the rotation's stiffening of a straight, uncoupled blade: the
Euler-Bernoulli beam in flap or lag with span-varying mass and bending stiffness, clamped at the
hub radius h on an axis coned by beta, rotating at Omega about the rotor axis, on Hermite cubic
elements (nothing here uses symblade's elements or energies).

Energies per unit span s (0 at the root, L at the tip), r(s) = (h + s) cos(beta) the distance
from the rotor axis:

    strain     1/2 EI w''^2
    kinetic    1/2 m w_t^2                            (no rotary inertia)
    tension    1/2 N w'^2,  N(s) = Omega^2 cos(beta) int_s^L m(t) (h + t) cos(beta) dt
    softening  -1/2 Omega^2 m w^2 sin^2(beta)  (flap: the part of w that moves radially)
               -1/2 Omega^2 m v^2               (lag: the in-plane displacement)

N is the spanwise component of the centrifugal load m Omega^2 r integrated from the tip.
The frequencies are those of K - omega^2 M, Coriolis dropped.  The default 80 elements are
converged to 1e-5 on the coefficients of the lowest modes; finer meshes lose the small rotating
part of f^2 to the round-off of the ill-conditioned K.
"""
from __future__ import annotations

import numpy as np
from scipy.linalg import eigh

GAUSS_X, GAUSS_W = np.polynomial.legendre.leggauss(5)


def _hermite(xi, length):
    """The cubic Hermite functions on [0, length] at xi in [0, 1] and their first two
    derivatives with respect to s."""
    n = np.array([1 - 3 * xi**2 + 2 * xi**3, length * (xi - 2 * xi**2 + xi**3),
                  3 * xi**2 - 2 * xi**3, length * (-xi**2 + xi**3)])
    d1 = np.array([-6 * xi + 6 * xi**2, length * (1 - 4 * xi + 3 * xi**2),
                   6 * xi - 6 * xi**2, length * (-2 * xi + 3 * xi**2)]) / length
    d2 = np.array([-6 + 12 * xi, length * (-4 + 6 * xi), 6 - 12 * xi,
                   length * (-2 + 6 * xi)]) / length**2
    return n, d1, d2


def tension_per_omega2(s, stations, mass, hub_radius, cone_rad):
    """N(s) / Omega^2 [kg m] of the piecewise-linear mass ``mass`` at ``stations``: the
    spanwise centrifugal load integrated from the tip (fine trapezoidal rule)."""
    fine = np.linspace(0.0, stations[-1], 20001)
    load = np.interp(fine, stations, mass) * (hub_radius + fine) * np.cos(cone_rad)**2
    from_root = np.concatenate([[0.0], np.cumsum(0.5 * (load[1:] + load[:-1]) * np.diff(fine))])
    return np.interp(s, fine, from_root[-1] - from_root)


def matrices(stations, mass, stiffness, *, hub_radius=0.0, cone_deg=0.0, direction="flap",
             n_elements=80, constant_tension_between=None, nodes=None):
    """(K_0, K_Omega, M) of the clamped-free beam whose mass per length ``mass`` [kg/m] and
    bending stiffness ``stiffness`` [N m^2] are linear between the span ``stations`` [m]: the
    stiffness at rest, its rotating part per Omega^2 [rad^2/s^2] (tension and softening) and
    the mass (module docstring); ``cone_deg`` [deg], ``direction`` "flap" or "lag".
    ``constant_tension_between``: span positions [m] (root to tip) between which N is held at
    its mean, as a two-node element with a linear axial field carries it (the mesh gets nodes
    there too, a mesh node near an edge replaced by the edge); None: N exact.  ``nodes``: the mesh's nodes [m] from the root (0) to the tip
    instead of ``n_elements`` equal elements."""
    stations = np.asarray(stations, dtype=float)
    cone = np.radians(cone_deg)
    softening = np.sin(cone)**2 if direction == "flap" else 1.0
    if nodes is None:
        nodes = np.linspace(0.0, stations[-1], n_elements + 1)
    else:
        nodes = np.asarray(nodes, dtype=float)
        n_elements = len(nodes) - 1
    if constant_tension_between is not None:
        edges = np.asarray(constant_tension_between, dtype=float)
        # a mesh node within a third of an element of an edge would leave a sliver element
        # whose stiffness (h^-3) swamps the pencil's conditioning; the edge takes its place
        spacing = np.min(np.diff(nodes))
        far = np.min(np.abs(nodes[:, None] - edges[None, :]), axis=1) > spacing / 3
        nodes = np.union1d(nodes[far], edges)
        n_elements = len(nodes) - 1
    size = 2 * (n_elements + 1)
    K, K_omega, M = (np.zeros((size, size)) for _ in range(3))
    for e in range(n_elements):
        a, b = nodes[e], nodes[e + 1]
        h = b - a
        xi = 0.5 * (GAUSS_X + 1)
        s = a + h * xi
        w = 0.5 * h * GAUSS_W
        n, d1, d2 = _hermite(xi, h)
        m = np.interp(s, stations, mass)
        ei = np.interp(s, stations, stiffness)
        tension = tension_per_omega2(s, stations, mass, hub_radius, cone)
        if constant_tension_between is not None:
            j = np.searchsorted(edges, 0.5 * (a + b)) - 1
            inside = np.linspace(edges[j], edges[j + 1], 201)
            tension = np.full_like(s, tension_per_omega2(inside, stations, mass, hub_radius,
                                                         cone).mean())
        dofs = slice(2 * e, 2 * e + 4)
        K[dofs, dofs] += (d2 * (w * ei)) @ d2.T
        K_omega[dofs, dofs] += (d1 * (w * tension)) @ d1.T - softening * (n * (w * m)) @ n.T
        M[dofs, dofs] += (n * (w * m)) @ n.T
    clamped = slice(2, None)  # the root's deflection and slope held
    return K[clamped, clamped], K_omega[clamped, clamped], M[clamped, clamped]


def frequencies_hz(stations, mass, stiffness, rotor_speed_hz, n_modes=6, **options):
    """The lowest ``n_modes`` frequencies [Hz] at ``rotor_speed_hz`` [Hz] (options: see
    matrices)."""
    K, K_omega, M = matrices(stations, mass, stiffness, **options)
    values = eigh(K + (2 * np.pi * rotor_speed_hz)**2 * K_omega, M, eigvals_only=True,
                  subset_by_index=[0, n_modes - 1])
    return np.sqrt(values) / (2 * np.pi)


def first_order_coefficients(stations, mass, stiffness, n_modes=6, **options):
    """d(f^2) / d((Omega / 2 pi)^2) at rest: the Rayleigh quotient of K_Omega on the modes at
    rest, Southwell's coefficients without the round-off of a difference at a slow speed."""
    K, K_omega, M = matrices(stations, mass, stiffness, **options)
    _, shapes = eigh(K, M, subset_by_index=[0, n_modes - 1])
    return np.einsum("im,ij,jm->m", shapes, K_omega, shapes) / np.einsum("im,ij,jm->m", shapes,
                                                                          M, shapes)


def stiffening_coefficients(stations, mass, stiffness, rotor_speed_hz, n_modes=6, **options):
    """(f^2(Omega) - f^2(0)) / (Omega / 2 pi)^2 of the lowest modes at ``rotor_speed_hz`` [Hz]
    (options: see matrices)."""
    at_rest = frequencies_hz(stations, mass, stiffness, 0.0, n_modes, **options)
    rotating = frequencies_hz(stations, mass, stiffness, rotor_speed_hz, n_modes, **options)
    return (rotating**2 - at_rest**2) / rotor_speed_hz**2
