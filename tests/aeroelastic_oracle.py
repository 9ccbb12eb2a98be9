"""Independent flutter answers (numpy and scipy only, no symblade): the typical section and the
Goland wing by assumed modes.

Conventions (Hodges and Pierce, Introduction to Structural Dynamics and Aeroelasticity, 2nd ed.,
ch. 5; Theodorsen, NACA Report 496, 1935): plunge h positive down, pitch theta nose up about the
elastic axis, semichord b, elastic axis a semichords aft of mid-chord, centre of gravity x_theta
semichords aft of the elastic axis, radius of gyration r semichords about the elastic axis,
sigma = omega_h / omega_theta, mass ratio mu = m / (pi rho b^2).  The loads per unit span,
lift L (up) and moment M about the elastic axis (nose up):

    L = pi rho b^2 (h'' + U theta' - b a theta'') + a0 rho U b C w,
    M = pi rho b^2 (b a h'' - U b (1/2 - a) theta' - b^2 (1/8 + a^2) theta'') + b (a + 1/2) a0 rho U b C w,

w = h' + U theta + b (1/2 - a) theta' the downwash at three-quarter chord, a0 the lift slope
(2 pi for the thin airfoil), C Theodorsen's lift deficiency
C(k) = H1(k) / (H1(k) + i H0(k)) (Hankel functions of the second kind, motion e^{i omega t}).
Equations of motion: m h'' + S theta'' + k_h h = -L and S h'' + I theta'' + k_theta theta = M,
S = m b x_theta, I = m b^2 r^2.

Three aerodynamic models, each an independent route:

* ``theodorsen``: harmonic motion, the k-method (V-g method): the structural stiffness times
  (1 + i g) makes harmonic motion possible at every reduced frequency k = omega b / U; flutter
  where the required g passes through zero (Bisplinghoff, Ashley and Halfman, Aeroelasticity,
  sect. 9.6);
* ``jones``: Wagner's function by Jones' two-pole approximation
  phi(s) = 1 - 0.165 e^{-0.0455 s} - 0.335 e^{-0.3 s} (s = U t / b), i.e.
  C(p) = 1 - sum A_i p b / (p b + b_i U), two lag states per strip, a linear state-space
  eigenproblem;
* ``quasi-steady``: C = 1 with the apparent mass kept; ``circulatory``: C = 1 without the
  apparent mass (for diagnosis); ``steady``: C = 1, only the circulatory lift of the angle of
  attack (no aerodynamic damping, no apparent mass).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.linalg import eig
from scipy.optimize import brentq
from scipy.special import hankel2

JONES_A = (0.165, 0.335)
JONES_B = (0.0455, 0.3)


def theodorsen(k):
    """C(k) = H1^(2)(k) / (H1^(2)(k) + i H0^(2)(k))."""
    h1, h0 = hankel2(1, k), hankel2(0, k)
    return h1 / (h1 + 1j * h0)


# ---------------------------------------------------------------------------------------------
# The section's aerodynamic operators per unit span, on the coordinates (h, theta)


def apparent_mass(rho, b, a):
    """M_a: the non-circulatory loads' acceleration terms, on the right-hand side moved left."""
    return math.pi * rho * b ** 2 * np.array([[1.0, -b * a], [-b * a, b ** 2 * (0.125 + a ** 2)]])


def apparent_damping(rho, b, a, speed):
    """C_a: the non-circulatory loads' rate terms (U theta' in L, U b (1/2 - a) theta' in M)."""
    return math.pi * rho * b ** 2 * speed * np.array([[0.0, 1.0], [0.0, b * (0.5 - a)]])


def circulation_arm(b, a):
    """f: the circulatory lift per unit downwash acts as (-L, M) = f a0 rho U b C w."""
    return np.array([-1.0, b * (a + 0.5)])


def downwash(b, a, speed):
    """(Kw, Cw): w = Kw . (h, theta) + Cw . (h', theta')."""
    return np.array([0.0, speed]), np.array([1.0, b * (0.5 - a)])


def harmonic_loads(rho, b, a, a0, k, omega, deficiency=None):
    """A(k) with (-L, M) = A (h, theta) for motion e^{i omega t} at reduced frequency k (the
    module's L and M; ``deficiency`` C(k), default Theodorsen's)."""
    speed = omega * b / k
    s = 1j * omega
    kw, cw = downwash(b, a, speed)
    circulatory = np.outer(circulation_arm(b, a), kw + s * cw) * a0 * rho * speed * b * \
        (theodorsen if deficiency is None else deficiency)(k)
    return -(s ** 2) * apparent_mass(rho, b, a) - s * apparent_damping(rho, b, a, speed) + circulatory


# ---------------------------------------------------------------------------------------------
# A structure with aerodynamic strips: generalised coordinates eta, each strip y_s of width
# w_s moving as (h, theta)(y_s) = T_s eta


@dataclass
class StripModel:
    """M, K generalised structural matrices (n, n); per strip the map T_s (2, n) and the weight
    w_s [m] (1 for a typical section); the section's b, a, a0."""

    mass: np.ndarray
    stiffness: np.ndarray
    maps: np.ndarray  # (strips, 2, n)
    weights: np.ndarray  # (strips,)
    semichord: float
    elastic_axis: float
    lift_slope: float = 2 * math.pi

    def project(self, section: np.ndarray) -> np.ndarray:
        """sum_s w_s T_s^T X T_s for a per-unit-span 2x2 operator X."""
        return np.einsum("s,sia,ij,sjb->ab", self.weights, self.maps, section, self.maps)

    def state_matrix(self, rho: float, speed: float, model: str) -> np.ndarray:
        """The first-order system matrix of y = (eta, eta', lag states) for ``model`` one of
        "jones", "quasi-steady", "circulatory", "steady"."""
        b, a, a0 = self.semichord, self.elastic_axis, self.lift_slope
        n = self.mass.shape[0]
        kw, cw = downwash(b, a, speed)
        arm = circulation_arm(b, a)
        factor = a0 * rho * speed * b
        if model == "steady":
            mass = self.mass
            damping = np.zeros((n, n))
            stiffness = self.stiffness - factor * self.project(np.outer(arm, kw))
            lags = ()
        elif model in ("quasi-steady", "jones", "circulatory"):
            lags = tuple(zip(JONES_A, JONES_B)) if model == "jones" else ()
            direct = 1.0 - sum(amplitude for amplitude, _ in lags)
            # "circulatory": the quasi-steady lift without the apparent mass terms
            apparent = 0.0 if model == "circulatory" else 1.0
            mass = self.mass + apparent * self.project(apparent_mass(rho, b, a))
            damping = apparent * self.project(apparent_damping(rho, b, a, speed)) - \
                direct * factor * self.project(np.outer(arm, cw))
            stiffness = self.stiffness - direct * factor * self.project(np.outer(arm, kw))
        else:
            raise ValueError(f"unknown model {model!r}")
        strips = len(self.weights)
        n_lag = len(lags) * strips
        size = 2 * n + n_lag
        system = np.zeros((size, size))
        inverse = np.linalg.inv(mass)
        system[:n, n:2 * n] = np.eye(n)
        system[n:2 * n, :n] = -inverse @ stiffness
        system[n:2 * n, n:2 * n] = -inverse @ damping
        for index, (amplitude, pole) in enumerate(lags):
            rate = pole * speed / b
            for s in range(strips):
                row = 2 * n + index * strips + s
                mode_map = self.maps[s]
                # the state's share of the generalised load: w_s T_s^T f a0 rho U b A_i b_i U/b z
                system[n:2 * n, row] = inverse @ (self.weights[s] * factor * amplitude * rate *
                                                  (mode_map.T @ arm))
                system[row, row] = -rate
                system[row, :n] = kw @ mode_map
                system[row, n:2 * n] = cw @ mode_map
        return system

    def structural_modes(self, rho, speed, model):
        """(eigenvalues, shapes (modes, n)): one of each complex pair (the positive imaginary
        part), sorted by |lambda|; without lag states ("quasi-steady", "steady") the real
        eigenvalues too (every root is structural there: a divergence's real pair).  With the
        Jones states the real roots are left out (the lag states' own roots are real)."""
        values, vectors = eig(self.state_matrix(rho, speed, model))
        n = self.mass.shape[0]
        keep = values.imag > 0 if model == "jones" else values.imag >= 0
        values, shapes = values[keep], vectors[:n, keep].T
        order = np.argsort(np.abs(values))
        return values[order], shapes[order]

    def k_method(self, rho, reduced_frequency, deficiency=None):
        """The k-method's eigenvalues Z = (1 + i g) / omega^2 [s^2] at the reduced frequency k:
        harmonic motion with the stiffness K (1 + i g) needs K (1 + i g) eta = omega^2 (M + A1)
        eta, the aerodynamic loads A(k) = omega^2 A1(k) at fixed k."""
        b, a, a0 = self.semichord, self.elastic_axis, self.lift_slope
        unit = self.project(harmonic_loads(rho, b, a, a0, reduced_frequency, 1.0, deficiency))
        return np.linalg.eigvals(np.linalg.solve(self.stiffness, self.mass + unit))

    def k_method_flutter(self, rho, k_grid=None, deficiency=None):
        """(speed [m/s], omega [rad/s], k): the lowest speed where a branch's required damping g
        passes from negative to positive, scanning k from high (slow) to low (fast), refined by
        Brent's method on g(k) of that branch (branches ordered by frequency)."""
        if k_grid is None:
            k_grid = np.geomspace(3.0, 0.01, 600)
        b = self.semichord

        def branches(k):
            z = self.k_method(rho, k, deficiency)
            # Z = (1 + i g) / omega^2: omega^2 = 1 / Re Z, g = Im Z / Re Z
            omega_squared = 1.0 / z.real
            g = z.imag / z.real
            order = np.argsort(omega_squared)
            return omega_squared[order], g[order]

        previous = branches(k_grid[0])
        found = []
        for k0, k1 in zip(k_grid[:-1], k_grid[1:]):
            current = branches(k1)
            for j in range(len(current[1])):
                if previous[1][j] < 0 <= current[1][j] and previous[0][j] > 0:
                    k_f = brentq(lambda k: branches(k)[1][j], k1, k0, xtol=1e-12)
                    omega = math.sqrt(branches(k_f)[0][j])
                    found.append((omega * b / k_f, omega, k_f))
            previous = current
        if not found:
            raise ValueError("no flutter in the k range")
        return min(found)


# ---------------------------------------------------------------------------------------------
# The typical section


def typical_section(mu, a, x_theta, r_squared, sigma, b=1.0, omega_theta=1.0, rho=1.0,
                    lift_slope=2 * math.pi) -> StripModel:
    """A one-strip model of the section: eta = (h, theta), weight 1 per unit span."""
    m = mu * math.pi * rho * b ** 2
    s = m * b * x_theta
    inertia = m * b ** 2 * r_squared
    mass = np.array([[m, s], [s, inertia]])
    stiffness = np.diag([m * (sigma * omega_theta) ** 2, inertia * omega_theta ** 2])
    return StripModel(mass=mass, stiffness=stiffness, maps=np.eye(2)[None], weights=np.ones(1),
                      semichord=b, elastic_axis=a, lift_slope=lift_slope)


def steady_closed_form(mu, a, x_theta, r_squared, sigma, b=1.0, omega_theta=1.0, rho=1.0,
                       lift_slope=2 * math.pi):
    """(flutter speed, divergence speed) [m/s] of the section with steady aerodynamics
    (lift a0 q 2b theta at the aerodynamic centre, a quarter chord), in closed form.

    det(K + q K_a - omega^2 M) = 0 with K_a = 2 b a0 [[0, 1], [0, -e]], e = b (a + 1/2) the
    aerodynamic centre ahead of the elastic axis, is A W^2 - B W + C = 0 in W = omega^2 with
    A = det M, B = m (k_theta - q l e) + I k_h - S q l, C = k_h (k_theta - q l e), l = 2 b a0; the two frequencies merge (flutter) where B^2 = 4 A C, a quadratic in
    q; divergence where C = 0: q_D = k_theta / (2 b a0 e)."""
    m = mu * math.pi * rho * b ** 2
    s = m * b * x_theta
    inertia = m * b ** 2 * r_squared
    k_h = m * (sigma * omega_theta) ** 2
    k_t = inertia * omega_theta ** 2
    e = b * (a + 0.5)
    lift = 2 * b * lift_slope  # dL/dtheta per dynamic pressure
    # rows: (m W - k_h) h + (s W - q lift) theta = 0 ; s W h + (I W - k_t + q lift e) theta = 0
    # det = (m W - k_h)(I W - k_t + q l e) - s W (s W - q l)
    #     = (m I - s^2) W^2 - [m (k_t - q l e) + I k_h - s q l] W + k_h (k_t - q l e)
    big_a = m * inertia - s ** 2
    # B(q) = b0 + b1 q, C(q) = c0 + c1 q
    b0, b1 = m * k_t + inertia * k_h, -lift * (m * e + s)
    c0, c1 = k_h * k_t, -k_h * lift * e
    # (b0 + b1 q)^2 - 4 A (c0 + c1 q) = 0
    roots = np.roots([b1 ** 2, 2 * b0 * b1 - 4 * big_a * c1, b0 ** 2 - 4 * big_a * c0])
    positive = sorted(q.real for q in roots if abs(q.imag) < 1e-9 * abs(q) and q.real > 0)
    q_flutter = positive[0] if positive else math.inf
    q_divergence = k_t / (lift * e) if e > 0 else math.inf
    return math.sqrt(2 * q_flutter / rho), math.sqrt(2 * q_divergence / rho)


def quasi_steady_hurwitz_flutter(model: StripModel, rho, speeds):
    """The quasi-steady section's flutter speed from the Hurwitz criterion of its characteristic
    polynomial det(M s^2 + C s + K) = a4 s^4 + a3 s^3 + a2 s^2 + a1 s + a0 (no eigen-solve):
    the real parts cross zero where the Hurwitz determinant a3 (a1 a2 - a0 a3) - a4 a1^2 (the
    third one, the others staying positive) does; scanned on ``speeds``, refined by Brent."""

    def hurwitz(speed):
        system = model.state_matrix(rho, speed, "quasi-steady")
        coefficients = np.poly(system)  # the monic characteristic polynomial, s^4 first
        a4, a3, a2, a1, a0 = coefficients
        return a3 * (a1 * a2 - a0 * a3) - a4 * a1 ** 2

    values = [hurwitz(v) for v in speeds]
    for v0, v1, h0, h1 in zip(speeds[:-1], speeds[1:], values[:-1], values[1:]):
        if h0 > 0 >= h1:
            return brentq(hurwitz, v0, v1, xtol=1e-12)
    return math.inf


# ---------------------------------------------------------------------------------------------
# The Goland wing by assumed modes


GOLAND = dict(span=6.096, chord=1.8288, elastic_axis_chord=0.33, gravity_chord=0.43,
              bending_stiffness=9.77e6, torsion_stiffness=0.987e6, mass=35.71, inertia=8.64,
              air_density=1.02)
INERTIA_READINGS = ("elastic axis", "centre of gravity", "mid-chord")


def goland_inertia_about_axis(reading: str, wing=GOLAND) -> float:
    """The pitch inertia about the elastic axis [kg m] when the 8.64 kg m of the sources is
    taken about ``reading`` (parallel axis theorem, the CG 0.10 c aft of the elastic axis and
    0.07 c aft of the mid-chord)."""
    c, m, given = wing["chord"], wing["mass"], wing["inertia"]
    to_gravity = (wing["gravity_chord"] - wing["elastic_axis_chord"]) * c
    if reading == "elastic axis":
        return given
    if reading == "centre of gravity":
        return given + m * to_gravity ** 2
    if reading == "mid-chord":
        about_gravity = given - m * ((wing["gravity_chord"] - 0.5) * c) ** 2
        return about_gravity + m * to_gravity ** 2
    raise ValueError(reading)


def cantilever_roots(n):
    """beta_i L of the clamped-free beam: 1 + cos(x) cosh(x) = 0."""
    return [brentq(lambda x: 1 + math.cos(x) * math.cosh(x), (i + 0.5) * math.pi - 1.0,
                   (i + 0.5) * math.pi + 1.0) for i in range(n)]


def cantilever_mode(beta_l, y, length):
    """The clamped-free bending mode with the sinh/cosh terms in their cancellation-free form."""
    x = beta_l * y / length
    ratio = (math.cosh(beta_l) + math.cos(beta_l)) / (math.sinh(beta_l) + math.sin(beta_l))
    # cosh x - ratio sinh x = ((1 - ratio) e^x + (1 + ratio) e^-x) / 2
    decaying = 0.5 * ((1 - ratio) * np.exp(x) + (1 + ratio) * np.exp(-x))
    return decaying - np.cos(x) + ratio * np.sin(x)


def goland_model(inertia_about_axis, n_bending=3, n_torsion=3, n_strips=24, wing=GOLAND,
                 lift_slope=2 * math.pi) -> StripModel:
    """Assumed modes: the clamped-free beam's bending modes, the clamped-free rod's torsion
    modes sin((2j - 1) pi y / 2L); strips at the Gauss-Legendre points of the span."""
    length, c = wing["span"], wing["chord"]
    b = c / 2
    a = (wing["elastic_axis_chord"] - 0.5) * 2
    m = wing["mass"]
    s = m * (wing["gravity_chord"] - wing["elastic_axis_chord"]) * c
    nodes, weights = np.polynomial.legendre.leggauss(n_strips)
    y = 0.5 * length * (nodes + 1)
    w = 0.5 * length * weights
    betas = cantilever_roots(n_bending)
    n = n_bending + n_torsion
    maps = np.zeros((n_strips, 2, n))
    for i, beta in enumerate(betas):
        maps[:, 0, i] = cantilever_mode(beta, y, length)
    for j in range(n_torsion):
        maps[:, 1, n_bending + j] = np.sin((2 * j + 1) * math.pi * y / (2 * length))
    section_mass = np.array([[m, s], [s, inertia_about_axis]])
    mass = np.einsum("s,sia,ij,sjb->ab", w, maps, section_mass, maps)
    stiffness = np.zeros((n, n))
    # bending: int EI phi_i''^2 = EI (beta_i/L)^4 int phi_i^2 (the modes are orthogonal)
    for i, beta in enumerate(betas):
        stiffness[i, i] = wing["bending_stiffness"] * (beta / length) ** 4 * \
            np.sum(w * maps[:, 0, i] ** 2)
    for j in range(n_torsion):
        wave = (2 * j + 1) * math.pi / (2 * length)
        stiffness[n_bending + j, n_bending + j] = wing["torsion_stiffness"] * wave ** 2 * length / 2
    return StripModel(mass=mass, stiffness=stiffness, maps=maps, weights=w, semichord=b,
                      elastic_axis=a, lift_slope=lift_slope)


def first_crossing(model: StripModel, rho, speeds, aerodynamics="jones"):
    """(speed, omega): the first speed where a structural eigenvalue's real part crosses zero
    (state-space models), scanned on ``speeds`` and refined by Brent on the largest real part of
    the complex structural eigenvalues."""

    def margin(speed):
        values, _ = model.structural_modes(rho, speed, aerodynamics)
        complex_ = values[np.abs(values.imag) > 1e-6 * np.abs(values)]
        # the damping ratio's sign, past a neutral band for the rounding of undamped roots
        return float(np.max(complex_.real / np.abs(complex_), initial=-1.0)) - 1e-9

    grid = [margin(v) for v in speeds]
    for v0, v1, m0, m1 in zip(speeds[:-1], speeds[1:], grid[:-1], grid[1:]):
        if m0 < 0 <= m1:
            speed = brentq(margin, v0, v1, xtol=1e-10)
            values, _ = model.structural_modes(rho, speed, aerodynamics)
            return speed, float(values[np.argmax(values.real)].imag)
    return math.inf, math.nan


def goland_rows(densities=(GOLAND["air_density"], 1.225), n_modes=3):
    """Per (reading, density) the oracle's flutter speeds [m/s] and frequencies [rad/s]."""
    rows = []
    for reading in INERTIA_READINGS:
        inertia = goland_inertia_about_axis(reading)
        model = goland_model(inertia, n_modes, n_modes, n_strips=16)
        for rho in densities:
            speed, omega, _ = model.k_method_flutter(rho)
            jones = first_crossing(model, rho, np.linspace(90.0, 200.0, 12), "jones")
            quasi = first_crossing(model, rho, np.linspace(20.0, 200.0, 19), "quasi-steady")
            rows.append(dict(reading=reading, air_density=rho, inertia=inertia,
                             theodorsen_speed=speed, theodorsen_omega=omega,
                             jones_speed=jones[0], jones_omega=jones[1],
                             quasi_steady_speed=quasi[0]))
    return rows


def aeroelasticity_jl_rows():
    """The inputs of Aeroelasticity.jl's Goland example (GJ = 0.99e6 N m^2, lift slope 0.85 x
    2 pi, 1.02 kg/m^3, 8.64 kg m about the elastic axis) with the elastic axis in the
    aerodynamics at a = -0.34 semichords (33 % chord) and at a = -0.17, the example's
    ``a = xref - 0.5`` (0.33 - 0.5, a fraction of the chord) taken as semichords (41.5 %
    chord): (a, speed [m/s], omega [rad/s]) by Theodorsen strips."""
    from dataclasses import replace

    wing = dict(GOLAND, torsion_stiffness=0.99e6)
    model = goland_model(wing["inertia"], 3, 3, n_strips=16, wing=wing,
                         lift_slope=0.85 * 2 * math.pi)
    rows = []
    for a in (model.elastic_axis, GOLAND["elastic_axis_chord"] - 0.5):
        speed, omega, _ = replace(model, elastic_axis=a).k_method_flutter(wing["air_density"])
        rows.append((a, speed, omega))
    return rows


def reading_note(rows) -> str:
    """Which reading reproduces which published pair, from the rows (no number typed)."""
    by = {(r["reading"], r["air_density"]): r for r in rows}
    sea = by.get(("elastic axis", 1.225))
    cg = by.get(("centre of gravity", GOLAND["air_density"]))
    ea = by.get(("elastic axis", GOLAND["air_density"]))
    parts = []
    if sea:
        parts.append(f"About the elastic axis at sea-level density (1.225 kg/m^3, the density of "
                     f"Bisplinghoff-Ashley-Halfman's data) Theodorsen strips give "
                     f"{sea['theodorsen_speed']:.1f} m/s and {sea['theodorsen_omega']:.1f} rad/s, "
                     f"{100 * (sea['theodorsen_speed'] / 137.2 - 1):+.1f} % and "
                     f"{100 * (sea['theodorsen_omega'] / 70.7 - 1):+.1f} % from Goland's "
                     f"137.2 m/s and 70.7 rad/s.")
    if ea and cg:
        parts.append(f"At 1.02 kg/m^3, the density the later papers quote, the elastic-axis "
                     f"reading gives {ea['theodorsen_speed']:.1f} m/s, "
                     f"{100 * (ea['theodorsen_speed'] / 137.2 - 1):+.1f} % from 137.2 m/s, while "
                     f"the centre-of-gravity reading gives {cg['theodorsen_speed']:.1f} m/s and "
                     f"{cg['theodorsen_omega']:.1f} rad/s: the published 135.4-137.2 m/s at "
                     f"1.02 kg/m^3 correspond, in strip theory, to about "
                     f"{cg['inertia']:.2f} kg m about the elastic axis, i.e. 8.64 kg m about the "
                     f"centre of gravity.  The two documented sources read here "
                     f"(Bisplinghoff-Ashley-Halfman's data, Aeroelasticity.jl's example) both "
                     f"state 8.64 kg m about the elastic axis.")
    (a_right, right, _), (a_slip, slip, slip_omega) = aeroelasticity_jl_rows()
    parts.append(f"Aeroelasticity.jl's inputs (GJ 0.99e6 N m^2, lift slope 0.85 x 2 pi, "
                 f"1.02 kg/m^3, 8.64 kg m about the elastic axis) give {right:.1f} m/s with the "
                 f"elastic axis at a = {a_right:.2f} semichords (33 % chord) in the strips, and "
                 f"{slip:.1f} m/s, {slip_omega:.1f} rad/s with a = {a_slip:.2f}, the example's "
                 f"`a = xref - 0.5` (a fraction of the chord) read as semichords: its 140 m/s "
                 f"matches the latter, an aerodynamic reference at 41.5 % chord, not a "
                 f"different reading of the inertia.")
    return " ".join(parts)


def main(argv=None) -> None:
    """Write docs/validation-flutter.md: the oracle's rows and, when symblade can solve the
    aeroelastic problem, symblade's beside them."""
    import sys

    from symblade.reports import flutter as report

    from pathlib import Path

    path = Path((argv if argv is not None else sys.argv[1:])[0])
    rows = goland_rows()
    figure = None
    try:
        import symblade

        symblade.aeroelastic_solve  # noqa: B018 - present only with the aerodynamic theory
        ours = report.symblade_rows()
        convergence = report.convergence_rows()
        figure = Path("figures") / "goland-flutter.png"
        (path.parent / figure).parent.mkdir(exist_ok=True)
        report.sweep_figure(path.parent / figure)
    except AttributeError:
        ours = convergence = None
    with open(path, "w") as handle:
        handle.write(report.validation_markdown(rows, ours, reading_note(rows), convergence,
                                                figure and figure.as_posix()))


if __name__ == "__main__":
    main()
