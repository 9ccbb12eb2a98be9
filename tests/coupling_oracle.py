"""Exact free vibration of a uniform clamped-free beam whose flap bending and twist are coupled
through the curvatures, by the transfer matrix of its first-order equations.

Per unit span (w the flap displacement, phi the twist, x from the clamp):

    U = 1/2 EI w''^2 + 1/2 GJ phi'^2 + c w'' phi',
    T = 1/2 m w_t^2 + 1/2 i w'_t^2 + 1/2 I_p phi_t^2

(i the sections' flap rotary inertia, I_p their polar inertia; EI GJ > c^2).  In harmonic
motion of circular frequency omega, w = W e^(i omega t), phi = Phi e^(i omega t), the variations
of int (T - U) dx give the field equations

    EI W'''' + c Phi''' + omega^2 i W'' - omega^2 m W = 0,
    GJ Phi'' + c W''' + omega^2 I_p Phi = 0,

and, at the free end x = L, the natural conditions

    bending moment    M = EI W'' + c Phi' = 0,
    shear force       Q = M' + omega^2 i W' = 0,
    torque            T = GJ Phi' + c W'' = 0,

the clamp holding W = W' = Phi = 0.  Eliminating Phi''' = (-omega^2 I_p Phi' - c W'''') / GJ
(the derivative of the second equation) from the first,

    (EI - c^2 / GJ) W'''' = omega^2 (m W - i W'' + c I_p Phi' / GJ),
    Phi'' = -(omega^2 I_p Phi + c W''') / GJ,

a constant first-order system y' = A(omega) y in y = (W, W', W'', W''', Phi, Phi').  The clamped
end leaves y(0) = (0, 0, a, b, 0, d); y(L) = expm(A L) y(0) must meet the three free-end
conditions, a 3x3 linear system B(omega) (a, b, d) = 0: the natural frequencies are the roots
of det B(omega), bracketed on a fine grid and refined by Brent's method.  The state is written
in the beam's length and stiffness scales (x / L, the moments over EI / L), which leaves the
roots as they are and keeps expm's entries of one order.
"""
from __future__ import annotations

import math

import numpy as np
from scipy.linalg import expm
from scipy.optimize import brentq


def boundary_determinant(omega, EI, GJ, c, m, i, polar, length) -> float:
    """det B(omega) of the module docstring."""
    L = length
    # scaled state: (W, L W', L^2 W'', L^3 W''', Phi, L Phi'), derivative by s = x / L
    reduced = EI - c * c / GJ
    w2 = omega * omega
    A = np.zeros((6, 6))
    A[0, 1] = A[1, 2] = A[2, 3] = A[4, 5] = 1.0
    # L^4 W'''' = L^4 omega^2 (m W - i W'' + c I_p Phi' / GJ) / reduced
    A[3, 0] = L**4 * w2 * m / reduced
    A[3, 2] = -L**2 * w2 * i / reduced
    A[3, 5] = L**3 * w2 * c * polar / (GJ * reduced)
    # L^2 Phi'' = -(L^2 omega^2 I_p Phi + c L^2 W''') / GJ
    A[5, 4] = -L**2 * w2 * polar / GJ
    A[5, 3] = -c / (GJ * L)
    end = expm(A)[:, [2, 3, 5]]  # the clamp's free values a, b, d
    W1, W2, W3, P0, P1 = end[1] / L, end[2] / L**2, end[3] / L**3, end[4], end[5] / L
    P2 = -(w2 * polar * P0 + c * W3) / GJ
    bending = EI * W2 + c * P1
    shear = EI * W3 + c * P2 + w2 * i * W1
    torque = GJ * P1 + c * W2
    # each row in its own scale (moment, force times L, moment): the roots do not change
    rows = np.array([bending / EI * L**2, shear / EI * L**3, torque / GJ * L])
    return float(np.linalg.det(rows))


def natural_frequencies_hz(count: int, EI, GJ, c, m, i, polar, length,
                           upper_hz: float | None = None, points: int = 4000) -> np.ndarray:
    """The ``count`` lowest natural frequencies [Hz]: det B's sign changes on a grid up to
    ``upper_hz`` (default: beyond the count-th uncoupled frequency), each refined to rounding."""
    if upper_hz is None:
        flap = [(2 * k - 1) * math.pi / 2 for k in range(1, count + 1)]  # beta L, roughly
        bending = max(b * b / length**2 * math.sqrt(EI / m) for b in flap)
        torsion = (2 * count - 1) * math.pi / (2 * length) * math.sqrt(GJ / polar)
        upper_hz = 1.5 * max(bending, torsion) / (2 * math.pi)
    grid = np.linspace(1e-6, 2 * math.pi * upper_hz, points)
    values = np.array([boundary_determinant(w, EI, GJ, c, m, i, polar, length) for w in grid])
    roots = []
    for k in np.nonzero(np.sign(values[:-1]) * np.sign(values[1:]) < 0)[0]:
        roots.append(brentq(boundary_determinant, grid[k], grid[k + 1],
                            args=(EI, GJ, c, m, i, polar, length), xtol=1e-300, rtol=1e-15,
                            maxiter=400))
        if len(roots) == count:
            break
    if len(roots) < count:
        raise ValueError(f"{len(roots)} roots below {upper_hz} Hz, {count} wanted")
    return np.array(roots) / (2 * math.pi)
