"""A cross-section given by its 6x6 stiffness and mass matrices (SI units, angles in degrees).

Both matrices are per unit span, at the section's reference point, the pitch axis B (origin of the
section coordinates), in the unpitched section frame (x along the span, eta chordwise, zeta
flapwise; ``pitch_deg`` turns the section about x as for ``symblade.Section``).

Stiffness ``C`` (symblade.theory.kinematics.beam_strains): the strain energy per span is
``1/2 e^T C e`` with the strains of B

    e = (Gamma_x, gamma_eta, gamma_zeta, kappa_x, kappa_eta, kappa_zeta),

``Gamma = U' - th x e1`` (axial strain, then the two transverse shear strains) and
``kappa = th'`` (twist rate, then the curvatures about eta and zeta), th the section's rotation
vector; a fibre at (eta, zeta) stretches by ``Gamma_x + kappa_eta zeta - kappa_zeta eta``.  The
generalised forces ``(N, Q_eta, Q_zeta, M_x, M_eta, M_zeta) = C e``.  Units: N (the force-strain
block), N m (the coupling blocks), N m^2 (the moment-curvature block).

Mass ``M``: the kinetic energy per span is ``1/2 [V; w]^T M [V; w]`` with V the velocity of B and
w the angular velocity, order (x, eta, zeta).  A thin rigid slice has exactly the form

    M = [[m I, -m skew(c)], [m skew(c), J_B]],   c = (0, eta_M, zeta_M),

J_B its inertia tensor about B, whose polar entry is the sum of the other two diagonal ones; the
theory uses m, the centre of gravity M and the second moments about M that M holds.
"""
from __future__ import annotations

import math
import numbers
import warnings

import numpy as np

from ..errors import InputError, SymbladeWarning
from .angles import check_angles

STRAINS = ("axial", "shear_eta", "shear_zeta", "twist", "curvature_eta", "curvature_zeta")
MOTIONS = ("translation_x", "translation_eta", "translation_zeta",
           "rotation_x", "rotation_eta", "rotation_zeta")
SYMMETRY_TOLERANCE = 1e-9
POLAR_TOLERANCE = 1e-6


def _matrix(name: str, value) -> np.ndarray:
    if isinstance(value, (str, bytes, bool)):
        raise InputError(f"MatrixSection.{name} must be a 6x6 array of numbers, got {value!r}")
    try:
        matrix = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"MatrixSection.{name} must be a 6x6 array of numbers, got "
                         f"{value!r}") from None
    except OverflowError:
        raise InputError(f"MatrixSection.{name} must be finite: it holds an integer past the "
                         "range of double precision") from None
    if matrix.shape != (6, 6):
        raise InputError(f"MatrixSection.{name} must be 6x6, got shape {matrix.shape}")
    bad = np.argwhere(~np.isfinite(matrix))
    if bad.size:
        i, j = bad[0]
        raise InputError(f"MatrixSection.{name}[{i}, {j}] must be finite, got {matrix[i, j]!r}")
    scale = np.abs(matrix).max()
    for i, j in zip(*np.triu_indices(6, 1)):
        if abs(matrix[i, j] - matrix[j, i]) > SYMMETRY_TOLERANCE * max(scale, 1e-300):
            raise InputError(f"MatrixSection.{name} must be symmetric: [{i}, {j}] = "
                             f"{matrix[i, j]!r} but [{j}, {i}] = {matrix[j, i]!r}")
    matrix = (matrix + matrix.T) / 2
    _positive_definite(name, matrix)
    matrix.setflags(write=False)
    return matrix


def _positive_definite(name: str, matrix: np.ndarray) -> None:
    """Refuse a matrix with a non-positive pivot, naming the first diagonal entry it reaches
    (scaled by the diagonal, so that the check is independent of the units of the blocks)."""
    diagonal = np.diag(matrix)
    for i, d in enumerate(diagonal):
        if d <= 0:
            raise InputError(f"MatrixSection.{name}[{i}, {i}] must be positive, got {d!r}")
    # (by the square roots one at a time: their outer product under- or overflows for entries
    # near 1e-200 or 1e200)
    root = 1.0 / np.sqrt(diagonal)
    scaled = root[:, None] * matrix * root[None, :]
    eigenvalues, vectors = np.linalg.eigh(scaled)
    if eigenvalues[0] <= 1e-12:
        worst = int(np.argmax(np.abs(vectors[:, 0])))
        raise InputError(f"MatrixSection.{name} is not positive definite (smallest eigenvalue "
                         f"{eigenvalues[0]:.3g} of the diagonally scaled matrix, mostly "
                         f"{(STRAINS if name == 'stiffness' else MOTIONS)[worst]})")


def rigid_slice_mass(mass_per_length: float, center_of_gravity, inertia) -> np.ndarray:
    """The 6x6 mass matrix of a thin rigid slice at its reference point (this module's order):
    centre of gravity (eta, zeta) and inertia tensor ``inertia`` (3x3, about the reference
    point, axes x, eta, zeta)."""
    m = mass_per_length
    eta, zeta = center_of_gravity
    coupling = m * np.array([[0.0, -zeta, eta], [zeta, 0.0, 0.0], [-eta, 0.0, 0.0]])
    matrix = np.zeros((6, 6))
    matrix[:3, :3] = m * np.eye(3)
    matrix[:3, 3:] = -coupling
    matrix[3:, :3] = coupling
    matrix[3:, 3:] = inertia
    return matrix


def centring(tension_center, shear_center) -> np.ndarray:
    """S with e_c = S e: the strains of the pitch axis -> the centred strains (the axial strain
    of the tension centre N, the shear strains of the shear centre S, the same curvatures),
    ``Gamma_x(N) = Gamma_x + kappa_eta zeta_N - kappa_zeta eta_N``,
    ``gamma_eta(S) = gamma_eta - zeta_S kappa_x``, ``gamma_zeta(S) = gamma_zeta + eta_S kappa_x``
    (symblade.theory.classic).  A classic section's centred stiffness is
    diag(EA, GA_lag, GA_flap, GJ, EI_flap, EI_lag).  The centres may be arrays: S is then
    (..., 6, 6)."""
    (eta_n, zeta_n), (eta_s, zeta_s) = (np.broadcast_arrays(*tension_center, *shear_center)[:2],
                                        np.broadcast_arrays(*tension_center, *shear_center)[2:])
    s = np.zeros((*np.shape(eta_n), 6, 6))
    s[..., range(6), range(6)] = 1.0
    s[..., 0, 4], s[..., 0, 5] = zeta_n, -eta_n
    s[..., 1, 3], s[..., 2, 3] = -zeta_s, eta_s
    return s


def centred_stiffness(stiffness, tension_center, shear_center) -> np.ndarray:
    """The stiffness in the centred strains: S^-T C S^-1."""
    inverse = np.linalg.inv(centring(tension_center, shear_center))
    return inverse.T @ stiffness @ inverse


def stiffness_at_pitch_axis(centred, tension_center, shear_center) -> np.ndarray:
    """The inverse of centred_stiffness: C = S^T C_c S."""
    s = centring(tension_center, shear_center)
    return s.T @ centred @ s


class MatrixSection:
    """A cross-section given by 6x6 ``stiffness`` and ``mass`` matrices per unit span at the
    pitch axis, in the unpitched section frame (order and signs in this module's docstring), and
    the pitch angle ``pitch_deg`` [deg]."""

    __slots__ = ("stiffness", "mass", "pitch_deg", "mass_per_length", "center_of_gravity",
                 "mass_inertia_flap", "mass_inertia_lag", "mass_product_of_inertia")

    def __init__(self, stiffness, mass, pitch_deg: float = 0.0):
        try:
            finite = not isinstance(pitch_deg, bool) and isinstance(pitch_deg, numbers.Real) \
                and math.isfinite(pitch_deg)
        except OverflowError:  # an integer past the range of double precision
            finite = False
        if not finite:
            raise InputError(f"MatrixSection.pitch_deg must be a finite number, got {pitch_deg!r}")
        check_angles("MatrixSection.pitch_deg", pitch_deg)
        set_ = object.__setattr__
        set_(self, "stiffness", _matrix("stiffness", stiffness))
        mass = _matrix("mass", mass)
        set_(self, "mass", mass)
        set_(self, "pitch_deg", float(pitch_deg))
        m = mass[0, 0]
        scale = max(abs(mass).max(), 1e-300)
        # the entries a rigid slice fixes: equal translational masses, no axial offset of the
        # centre of gravity, and the coupling block -m skew(c)
        eta_m, zeta_m = mass[2, 3] / m, -mass[1, 3] / m
        expected = {(1, 1): m, (2, 2): m, (0, 1): 0.0, (0, 2): 0.0, (1, 2): 0.0, (0, 3): 0.0,
                    (1, 4): 0.0, (1, 5): 0.0, (2, 4): 0.0, (2, 5): 0.0,
                    (0, 4): m * zeta_m, (0, 5): -m * eta_m}
        for (i, j), value in expected.items():
            if abs(mass[i, j] - value) > SYMMETRY_TOLERANCE * scale:
                raise InputError(f"MatrixSection.mass[{i}, {j}] = {mass[i, j]!r} is not that of "
                                 f"a rigid section slice (expected {value!r} from the mass "
                                 f"{m!r} and centre of gravity ({eta_m!r}, {zeta_m!r}))")
        # second moments about M from those about B (parallel axes)
        flap = mass[4, 4] - m * zeta_m**2
        lag = mass[5, 5] - m * eta_m**2
        product = -mass[4, 5] - m * eta_m * zeta_m
        polar = mass[3, 3] - m * (eta_m**2 + zeta_m**2)
        if abs(polar - (flap + lag)) > POLAR_TOLERANCE * max(abs(polar), 1e-300):
            warnings.warn(f"MatrixSection.mass: the polar inertia about the centre of gravity "
                          f"({polar!r}) is not the sum of the flap and lag ones ({flap!r} + "
                          f"{lag!r}) as for a thin slice; they are scaled to sum to the polar "
                          "one, which sets the torsional inertia", SymbladeWarning, stacklevel=2)
            ratio = polar / (flap + lag)
            flap, lag, product = flap * ratio, lag * ratio, product * ratio
        set_(self, "mass_per_length", float(m))
        set_(self, "center_of_gravity", (float(eta_m), float(zeta_m)))
        set_(self, "mass_inertia_flap", float(flap))
        set_(self, "mass_inertia_lag", float(lag))
        set_(self, "mass_product_of_inertia", float(product))

    def __setattr__(self, name, value):
        raise AttributeError("MatrixSection is immutable")

    def __repr__(self) -> str:
        return (f"MatrixSection(stiffness={self.stiffness.tolist()!r}, "
                f"mass={self.mass.tolist()!r}, pitch_deg={self.pitch_deg!r})")

    def __eq__(self, other) -> bool:
        return isinstance(other, MatrixSection) and self.pitch_deg == other.pitch_deg and \
            np.array_equal(self.stiffness, other.stiffness) and \
            np.array_equal(self.mass, other.mass)

    __hash__ = None

    @property
    def neutral_axis(self) -> tuple:
        """The tension centre, under the name of the classic section's field."""
        return self.tension_center

    @property
    def tension_center(self) -> tuple:
        """(eta, zeta) [m] of the point where an axial strain loads no bending moment."""
        c = self.stiffness
        return (float(-c[0, 5] / c[0, 0]), float(c[0, 4] / c[0, 0]))

    @property
    def shear_center(self) -> tuple:
        """(eta, zeta) [m] of the point where the transverse shear strains load no twisting
        moment: the strains moved there, ``gamma_eta(B) = gamma_eta(S) + zeta_S kappa_x`` and
        ``gamma_zeta(B) = gamma_zeta(S) - eta_S kappa_x``, leave C no shear-twist entry."""
        c = self.stiffness
        zeta_s, eta_s = np.linalg.solve([[c[1, 1], -c[1, 2]], [c[2, 1], -c[2, 2]]],
                                        [-c[1, 3], -c[2, 3]])
        return (float(eta_s), float(zeta_s))

    @classmethod
    def from_constants(cls, stiffness, mass_per_length, center_of_gravity, mass_inertia_flap,
                       mass_inertia_lag, mass_product_of_inertia=0.0, pitch_deg=0.0):
        """The section of a 6x6 stiffness and the mass constants of a thin slice: mass per
        length [kg/m], centre of gravity (eta, zeta) [m], second moments int rho zeta^2,
        int rho eta^2 and int rho eta zeta about it [kg m]."""
        m = mass_per_length
        eta, zeta = center_of_gravity
        flap = mass_inertia_flap + m * zeta**2
        lag = mass_inertia_lag + m * eta**2
        product = mass_product_of_inertia + m * eta * zeta
        inertia = [[flap + lag, 0.0, 0.0], [0.0, flap, -product], [0.0, -product, lag]]
        return cls(stiffness, rigid_slice_mass(m, (eta, zeta), inertia), pitch_deg)

    def interpolated(self, other: "MatrixSection", t: float) -> "MatrixSection":
        """The section a fraction t of the way to ``other``, as the span interpolation of
        symblade.fem.sections: the centred stiffness (``centred_stiffness``), the tension and
        shear centres, the mass constants (mass, centre of gravity, second moments about it)
        and the pitch linear in t."""
        def between(a, b):
            return (1 - t) * np.asarray(a) + t * np.asarray(b)

        tension = tuple(between(self.tension_center, other.tension_center))
        shear = tuple(between(self.shear_center, other.shear_center))
        centred = between(centred_stiffness(self.stiffness, self.tension_center,
                                            self.shear_center),
                          centred_stiffness(other.stiffness, other.tension_center,
                                            other.shear_center))
        return MatrixSection.from_constants(
            stiffness_at_pitch_axis(centred, tension, shear),
            float(between(self.mass_per_length, other.mass_per_length)),
            tuple(between(self.center_of_gravity, other.center_of_gravity)),
            float(between(self.mass_inertia_flap, other.mass_inertia_flap)),
            float(between(self.mass_inertia_lag, other.mass_inertia_lag)),
            float(between(self.mass_product_of_inertia, other.mass_product_of_inertia)),
            float(between(self.pitch_deg, other.pitch_deg)))
