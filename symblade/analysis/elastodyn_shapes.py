"""ElastoDyn's polynomial blade mode shapes fitted to symblade's modes.

ElastoDyn (OpenFAST) describes the blade by two flapwise and one edgewise mode shape, each a
polynomial phi(x) = C2 x^2 + C3 x^3 + C4 x^4 + C5 x^5 + C6 x^6 of the span fraction x (0 at the
root, 1 at the tip) whose coefficients sum to 1, i.e. phi(1) = 1 (OpenFAST ElastoDyn user
documentation, blade input file, BldFl1Sh / BldFl2Sh / BldEdgSh).  The mode shapes follow the
principal axes of bending, which turn with the local structural twist: they are the double
integrals of the bending curvature about those axes ("twisted shape functions", ElastoDyn theory
manual; J. Jonkman, NREL forum "OpenFAST blade mode shapes - coordinate system", 2023).  Here:

    kappa_flap(x) = w''(x) cos theta(x) - v''(x) sin theta(x)
    kappa_edge(x) = v''(x) cos theta(x) + w''(x) sin theta(x)
    phi(x) = int_0^x int_0^s kappa(t) dt ds, normalised by its tip value

with v, w the lag and flap displacements of the blade-frame mode (Hermite cubics on each element,
so v'', w'' are exact there) and theta the section pitch (symblade.Section: zeta, the flapwise
principal axis, is (-sin theta, cos theta) in the (y, z) = (lag, flap) plane).  The coefficients
are the least-squares fit of phi at the nodes under the constraint sum C_k = 1, solved by
eliminating C6 = 1 - C2 - ... - C5 (as BModes users and pyBModes' fitting.poly_fit do); C6 is
then corrected so that the sum is 1 to the last bit.

Modes are picked by their labels (symblade.analysis.modes): BldFl1Sh from "1. Flap",
BldFl2Sh from "2. Flap", BldEdgSh from "1. Lag".
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

from ..errors import InputError, SymbladeWarning
from ..fem.blade import Blade, interpolated_section
from .modal import ModalResult, solve

SHAPE_MODES = {"BldFl1Sh": ("1. Flap", "flap"), "BldFl2Sh": ("2. Flap", "flap"),
               "BldEdgSh": ("1. Lag", "edge")}
POWERS = (2, 3, 4, 5, 6)
SUBPOINTS = 8  # Gauss-Legendre points per element for the curvature integrals


@dataclass(frozen=True)
class ShapeFit:
    """One fitted ElastoDyn mode shape.

    ``coefficients``: (C2, ..., C6), summing to 1.  ``x``: span fractions of the nodes;
    ``shape``: the principal-axis shape there, tip-normalised; ``other``: the shape about the
    other principal axis, scaled by the same tip value (its size measures the coupling the
    polynomial leaves out).  ``rms_residual``, ``max_residual``: of polynomial minus shape at
    the nodes; ``mac``: between polynomial and shape at the nodes.
    """

    name: str
    mode: int  # 0-based index into the modal result
    label: str
    frequency_hz: float
    coefficients: tuple
    x: np.ndarray
    shape: np.ndarray
    other: np.ndarray
    rms_residual: float
    max_residual: float
    mac: float

    def evaluate(self, x) -> np.ndarray:
        return polynomial(self.coefficients, x)


def polynomial(coefficients, x) -> np.ndarray:
    """phi(x) = sum_k C_k x^k, k = 2..6."""
    x = np.asarray(x, dtype=float)
    return sum(c * x**k for c, k in zip(coefficients, POWERS))


def mac(a, b) -> float:
    """Modal assurance criterion of two real sampled shapes, (a.b)^2 / (a.a b.b)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return float(np.dot(a, b) ** 2 / (np.dot(a, a) * np.dot(b, b)))


def fit_polynomial(x, shape) -> tuple:
    """Least-squares (C2, ..., C6) of phi(x) to ``shape`` under sum C_k = 1 (phi(1) = 1)."""
    x, y = np.asarray(x, dtype=float), np.asarray(shape, dtype=float)
    design = np.column_stack([x**k - x**6 for k in POWERS[:-1]])
    reduced, *_ = np.linalg.lstsq(design, y - x**6, rcond=None)
    c = [float(v) for v in reduced]
    c.append(1.0 - math.fsum(c))
    c[-1] += 1.0 - math.fsum(c)  # the sum exact to rounding of the last addition
    return tuple(c)


def _pitch_rad(blade: Blade, x: float) -> float:
    if blade.uniform:
        return math.radians(blade.section.pitch_deg)
    return math.radians(interpolated_section(blade.section, x).pitch_deg)


def principal_shapes(result: ModalResult, mode: int) -> tuple:
    """(x, flap, edge): the double integrals of the principal curvatures of one mode at the
    nodes (x the span fraction), unnormalised, real (the mode's phase removed)."""
    shapes = result.mode_shapes[mode]
    largest = np.argmax(np.abs(shapes[:, [1, 3]]).max(axis=0))  # lag or flap dominates
    column = shapes[:, [1, 3][largest]]
    phase = column[np.argmax(np.abs(column))]
    real = np.real(shapes * (abs(phase) / phase)) if abs(phase) > 0 else np.real(shapes)
    v, dv, w, dw = real[:, 1], real[:, 2], real[:, 3], real[:, 4]
    nodes = np.asarray(result.node_positions, dtype=float)
    length = result.blade.length
    points, weights = np.polynomial.legendre.leggauss(SUBPOINTS)
    xi = 0.5 * (points + 1.0)
    flap, edge = [0.0], [0.0]
    slope_flap, slope_edge = 0.0, 0.0
    d2 = np.array([-6 + 12 * xi, -4 + 6 * xi, 6 - 12 * xi, -2 + 6 * xi])  # Hermite N''(xi)
    for e in range(len(nodes) - 1):
        h = nodes[e + 1] - nodes[e]
        vpp = (d2[0] * v[e] + d2[1] * h * dv[e] + d2[2] * v[e + 1] + d2[3] * h * dv[e + 1]) / h**2
        wpp = (d2[0] * w[e] + d2[1] * h * dw[e] + d2[2] * w[e + 1] + d2[3] * h * dw[e + 1]) / h**2
        theta = np.array([_pitch_rad(result.blade, nodes[e] + t * h) for t in xi])
        kf = wpp * np.cos(theta) - vpp * np.sin(theta)
        ke = vpp * np.cos(theta) + wpp * np.sin(theta)
        quad = 0.5 * h * weights
        # slope(x_e + h) = slope_e + int kappa; value = value_e + h slope_e + int (x_e+h - t) kappa
        flap.append(flap[-1] + h * slope_flap + np.sum(quad * (1 - xi) * h * kf))
        edge.append(edge[-1] + h * slope_edge + np.sum(quad * (1 - xi) * h * ke))
        slope_flap += np.sum(quad * kf)
        slope_edge += np.sum(quad * ke)
    return nodes / length, np.array(flap), np.array(edge)


def fit_mode(result: ModalResult, mode: int, direction: str, name: str = "") -> ShapeFit:
    """The ElastoDyn polynomial of one mode about its flap or edge principal axis."""
    x, flap, edge = principal_shapes(result, mode)
    free = len(POWERS) - 1  # the coefficients besides the one the sum fixes
    if x.size - 2 < free:  # the root holds no equation, the tip the sum's
        raise InputError(f"the fit of ElastoDyn's {len(POWERS)} shape coefficients ({free} free, "
                         f"their sum 1) needs at least {free} nodes between root and tip, the "
                         f"mesh has {x.size - 2} ({x.size - 1} elements): use more elements")
    main, other = (flap, edge) if direction == "flap" else (edge, flap)
    tip = main[-1]
    if abs(tip) <= 1e-12 * np.abs(main).max():
        raise InputError(f"mode {mode + 1} ({result.labels[mode]}) has no {direction} deflection "
                         "at the tip: it cannot be normalised as ElastoDyn requires")
    shape, other = main / tip, other / tip
    coefficients = fit_polynomial(x, shape)
    residual = polynomial(coefficients, x) - shape
    return ShapeFit(name=name, mode=mode, label=result.labels[mode],
                    frequency_hz=float(result.frequencies_hz[mode]), coefficients=coefficients,
                    x=x, shape=shape, other=other,
                    rms_residual=float(np.sqrt(np.mean(residual**2))),
                    max_residual=float(np.abs(residual).max()),
                    mac=mac(polynomial(coefficients, x), shape))


def elastodyn_fits(blade: Blade, rotor_speed_hz: float = 0.0, n_elements: int = 96,
                   n_modes: int = 10, result: ModalResult | None = None) -> dict:
    """{"BldFl1Sh": ShapeFit, "BldFl2Sh": ..., "BldEdgSh": ...} of the blade at one rotor speed
    [Hz] (or of ``result``, a ModalResult, when given).  ElastoDyn's shapes are those of a
    straight blade: a blade with a reference axis is fitted straightened (``Blade.straightened``:
    its twist kept in the sections' pitch, its pre-bend and sweep dropped, with a
    SymbladeWarning)."""
    if blade.axis is not None:
        if result is not None:
            raise InputError("elastodyn_fits: a result of a blade with a reference axis holds "
                             "the curved blade's shapes; give the blade.straightened() result")
        warnings.warn("elastodyn_fits: ElastoDyn's mode shapes are a straight blade's: the "
                      "blade's reference axis is straightened (its twist kept in the sections' "
                      "pitch, its pre-bend and sweep dropped)", SymbladeWarning, stacklevel=2)
        blade = blade.straightened()
    if result is None:
        result = solve(blade, rotor_speed_hz, n_elements, n_modes)
    fits = {}
    for name, (label, direction) in SHAPE_MODES.items():
        if label not in result.labels:
            raise InputError(f"no mode labelled {label!r} among the lowest {len(result.labels)} "
                             f"({', '.join(result.labels)}); solve more modes")
        fits[name] = fit_mode(result, result.labels.index(label), direction, name)
    return fits


def elastodyn_coefficients(blade: Blade, rotor_speed_hz: float = 0.0, n_elements: int = 96,
                           n_modes: int = 10) -> dict:
    """ElastoDyn's BldFl1Sh, BldFl2Sh, BldEdgSh for the blade at ``rotor_speed_hz`` [Hz].

    Returns {"BldFl1Sh": (C2, ..., C6), "BldFl2Sh": ..., "BldEdgSh": ..., "fit": {name:
    ShapeFit}}: each tuple the coefficients of x^2 .. x^6, summing to 1 (definitions in the
    module docstring); ``fit`` holds the fitted shapes, the residuals and the MAC of each fit.
    """
    fits = elastodyn_fits(blade, rotor_speed_hz, n_elements, n_modes)
    coefficients = {name: fit.coefficients for name, fit in fits.items()}
    coefficients["fit"] = fits
    return coefficients
