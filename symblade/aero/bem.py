"""Blade element momentum theory of an axial-flow rotor, station by station, vectorised.

Geometry (rotating blade frame: x radial, y lag, z flap; the rotor axis a = (sin b, 0, cos b)
for the precone b, the rotor speed Omega about +a): per station the position r_A of the
aerodynamic centre A from the rotor centre and the chord's section frame (columns e1 the
section's spanwise normal, e_eta along the chord toward the leading edge, e_zeta toward the
suction side), deformed or not.  With r the distance of A from the rotor axis, e_r the radial
and e_t = a x e_r the tangential direction (the blade moves along +e_t), the air's velocity
relative to the section is

    W = (V + w) a + (u_t - Omega r) e_t,                                              (B1)

V the axial flow (the wind speed; for a helicopter the negative climb speed: the air flows
through the rotor along -a), w and u_t the axial and tangential induced velocities at the
rotor disc.  The section sees W_n, W without its component along e1 (the independence
principle); its angle of attack alpha = atan2(W_n . e_zeta, -W_n . e_eta), the force per unit
span f = q c (cl L + cd D) with q = rho |W_n|^2 / 2, D = W_n / |W_n|, L = D x e1, and the
moment about A per unit span m_A = q c^2 cm e1 (nose-up positive).                  (B2)

Momentum balance of the annulus the station sweeps (area 2 pi r dr, dr = (e1 . e_r) ds), per
unit span, B blades and the Prandtl factor F (tip: F = 2/pi acos exp(-B (R - r) / (2 r
sin phi)), hub: the same with (r - R_hub) / R_hub, phi = atan(|V + w| / |Omega r - u_t|)):

    B f . a   = -4 pi rho r (dr/ds) F |V + w| w,                                       (B3)
    B f . e_t = -4 pi rho r (dr/ds) F |V + w| u_t.                                     (B4)

At the tip (r = R, and at the hub radius with the hub loss) F vanishes, and a station that
sweeps no annulus (r dr/ds = 0: on the rotor axis, or a blade rooted on the axis whose A is off
its pitch axis, r then the offset and e1 . e_r = 0) has no momentum balance: the loads there
are their limit, zero, and the induced velocities reported are the neighbouring station's.

For a wind turbine (V > 0, axial induction a = -w / V) the thrust side of (B3), 4 F a (1 - a)
in thrust-coefficient form, is replaced above a = 0.4 by Buhl's high-induction correction
(Buhl 2005, NREL/TP-500-36834), C_T = 8/9 + (4 F - 40/9) a + (50/9 - 4 F) a^2, which meets it
with value and slope at 0.4.  A helicopter in hover or climb (V <= 0) uses (B3) as it stands
(momentum inflow; the vortex-ring state of descent is outside it).  The two equations per
station are solved by Newton's method on (w, u_t) with a finite-difference Jacobian and a
backtracking line search, all stations at once; a station whose residual does not fall below
the tolerance raises symblade.NotConverged with its residual.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import NotConverged

HIGH_INDUCTION = 0.4  # Buhl's correction above this axial induction
EDGE = 1e-12  # relative: a station this close to the tip (hub) radius is at the edge, F = 0
TOLERANCE = 1e-10  # residual of (B3), (B4) relative to B q c of the station's rotational speed
MAX_ITERATIONS = 100


@dataclass(frozen=True)
class StationGeometry:
    """Per station (n,): ``position`` (n, 3) of A from the rotor centre [m], ``frames`` (n, 3,
    3) the chord's section frames (columns e1, e_eta, e_zeta), ``chord`` [m], ``rotor_axis``
    (3,), ``tip_radius`` and ``hub_radius`` [m] (distances from the rotor axis)."""

    position: np.ndarray
    frames: np.ndarray
    chord: np.ndarray
    rotor_axis: np.ndarray
    tip_radius: float
    hub_radius: float


@dataclass(frozen=True)
class BEMSolution:
    """Per station: ``axial_induced`` w and ``tangential_induced`` u_t [m/s] (B1), the radius
    r [m], inflow angle phi and angle of attack [rad], the Prandtl factor, the relative speed
    |W_n| [m/s], the coefficients, the lift, drag [N/m] and moment about A [N m/m] (signed
    along e1), ``force`` (n, 3) [N/m] and ``moment_A`` (n, 3) [N m/m] in the blade frame;
    ``iterations``, ``residual`` (the largest relative residual)."""

    axial_induced: np.ndarray
    tangential_induced: np.ndarray
    radius: np.ndarray
    inflow_angle: np.ndarray
    angle_of_attack: np.ndarray
    loss_factor: np.ndarray
    relative_speed: np.ndarray
    lift_coefficient: np.ndarray
    drag_coefficient: np.ndarray
    moment_coefficient: np.ndarray
    lift: np.ndarray
    drag: np.ndarray
    moment: np.ndarray
    force: np.ndarray
    moment_A: np.ndarray
    iterations: int
    residual: float


class _Problem:
    """The station equations (B1)-(B4) at fixed geometry."""

    def __init__(self, geometry, sections, rotor_speed, wind_speed, density, n_blades,
                 tip_loss, hub_loss, high_induction):
        self.g, self.sections = geometry, sections
        self.omega, self.V, self.rho, self.B = rotor_speed, wind_speed, density, n_blades
        self.tip_loss, self.hub_loss, self.high_induction = tip_loss, hub_loss, high_induction
        a = geometry.rotor_axis
        along = geometry.position @ a
        perpendicular = geometry.position - along[:, None] * a
        self.r = np.linalg.norm(perpendicular, axis=1)
        on_axis = self.r <= EDGE * float(self.r.max())
        e_r = perpendicular / np.where(on_axis, 1.0, self.r)[:, None]
        e_r[on_axis] = geometry.frames[on_axis, :, 0]  # the blade's direction there
        self.e_t = np.cross(a, e_r)
        self.e1 = geometry.frames[:, :, 0]
        self.e_eta, self.e_zeta = geometry.frames[:, :, 1], geometry.frames[:, :, 2]
        self.dr_ds = np.einsum("ij,ij->i", self.e1, e_r)
        self.annulus = 4.0 * math.pi * density * self.r * self.dr_ds
        # a station that sweeps no annulus has no momentum balance (B3), (B4): its only
        # solutions are loads of zero, W = 0 with drag (the air turning with the blade)
        no_annulus = np.abs(self.annulus) <= EDGE * float(np.abs(self.annulus).max())
        speed = math.hypot(wind_speed, rotor_speed * float(self.r.max()))
        self.velocity_scale = max(speed, 1e-3)
        # the stations where Prandtl's factor vanishes whatever the flow: no equations there
        self.edge = on_axis | no_annulus  # no air met, or no annulus swept
        if tip_loss:
            self.edge |= self.r >= geometry.tip_radius * (1.0 - EDGE)
        if hub_loss and geometry.hub_radius > 0.0:
            self.edge |= self.r <= geometry.hub_radius * (1.0 + EDGE)
        if np.all(self.edge):
            raise NotConverged("BEM: every station lies at the tip or hub radius (where the "
                               "loss factor vanishes) or sweeps no annulus")
        self.force_scale = n_blades * 0.5 * density * (wind_speed**2 + (rotor_speed * self.r)**2
                                                      + 1e-6) * geometry.chord

    def state(self, w, u):
        g, a = self.g, self.g.rotor_axis
        W = (self.V + w)[:, None] * a + (u - self.omega * self.r)[:, None] * self.e_t
        W_n = W - np.einsum("ij,ij->i", W, self.e1)[:, None] * self.e1
        speed = np.linalg.norm(W_n, axis=1)
        alpha = np.arctan2(np.einsum("ij,ij->i", W_n, self.e_zeta),
                           -np.einsum("ij,ij->i", W_n, self.e_eta))
        cl, cd, cm = self.sections.coefficients(alpha)
        D = W_n / np.where(speed > 0.0, speed, 1.0)[:, None]
        L = np.cross(D, self.e1)
        q = 0.5 * self.rho * speed**2 * g.chord
        force = q[:, None] * (cl[:, None] * L + cd[:, None] * D)
        axial_flow = np.abs(self.V + w)
        phi = np.arctan2(axial_flow, np.abs(self.omega * self.r - u))
        sine = np.maximum(np.sin(phi), 1e-12)
        F = np.ones_like(w)
        radius = np.where(self.edge, 1.0, self.r)  # the edge's F is zero whatever this gives
        if self.tip_loss:
            F *= 2.0 / math.pi * np.arccos(np.exp(-self.B * np.maximum(g.tip_radius - self.r, 0.0)
                                                  / (2.0 * radius * sine)))
        if self.hub_loss and g.hub_radius > 0.0:
            F *= 2.0 / math.pi * np.arccos(np.exp(-self.B * np.maximum(self.r - g.hub_radius, 0.0)
                                                  / (2.0 * g.hub_radius * sine)))
        F = np.where(self.edge, 0.0, F)
        return dict(W_n=W_n, speed=speed, alpha=alpha, cl=cl, cd=cd, cm=cm, force=force, q=q,
                    phi=phi, F=F, axial_flow=axial_flow)

    def step_scale(self, w, u, step_w, step_u):
        """The share of the Newton steps (w, u_t) each station may take: at most a quarter of
        the station's speed sqrt(V^2 + (Omega r)^2), and at most half the way to where the
        section's tangential speed Omega r - u_t would vanish (the trivial root W = 0 of
        (B1)-(B4)) or the flow through the disc V + w would change its sign."""
        local = 0.25 * np.hypot(self.V, self.omega * self.r) + 1e-9 * self.velocity_scale
        size = np.maximum(np.abs(step_w), np.abs(step_u))
        scale = np.minimum(1.0, local / np.maximum(size, 1e-300))
        relative = self.omega * self.r - u
        toward = step_u > 0.0
        scale = np.where(toward, np.minimum(scale, 0.5 * relative / np.where(toward, step_u,
                                                                             1.0)), scale)
        flow = self.V + w
        crossing = flow * step_w < 0.0
        return np.where(crossing, np.minimum(scale, 0.5 * np.abs(flow) / np.where(
            crossing, np.abs(step_w), 1.0)), scale)

    def residual(self, w, u):
        s = self.state(w, u)
        F, flow = s["F"], s["axial_flow"]
        thrust = -self.annulus * F * flow * w
        if self.high_induction and self.V > 0.0:
            induction = -w / self.V
            high = induction > HIGH_INDUCTION
            if np.any(high):
                ct = 8.0 / 9.0 + (4.0 * F - 40.0 / 9.0) * induction \
                    + (50.0 / 9.0 - 4.0 * F) * induction**2
                thrust = np.where(high, 0.25 * self.annulus * self.V**2 * ct, thrust)
        r1 = self.B * (s["force"] @ self.g.rotor_axis) - thrust
        r2 = self.B * np.einsum("ij,ij->i", s["force"], self.e_t) \
            + self.annulus * F * flow * u
        residual = np.column_stack([r1, r2]) / self.force_scale[:, None]
        residual[self.edge] = 0.0
        return residual, s


def _thrustless_hover(problem, state, k) -> str:
    """The reason a hover station has no steady state where the flow through its annulus has
    all but vanished ('' elsewhere): (B4) balances the section's torque by the swirl that this
    flow carries, and in hover it vanishes with the thrust (B3)."""
    if problem.V != 0.0 or not state["axial_flow"][k] <= 1e-3 * problem.omega * problem.r[k]:
        return ""
    return ("; in hover this station makes no thrust: the swirl that balances its drag's "
            "torque in momentum theory (B4) is carried by the flow through the disc, which "
            "vanishes with the thrust (B3), so there is no steady state (a pitch that makes "
            "thrust, or a section without drag, has one)")


def solve_bem(geometry: StationGeometry, sections, rotor_speed: float, wind_speed: float,
              density: float, n_blades: int, tip_loss: bool = True, hub_loss: bool = False,
              high_induction: bool = True, initial=None,
              tolerance: float = TOLERANCE) -> BEMSolution:
    """The induced velocities and loads of every station (module docstring): ``sections`` the
    symblade.aero.sections.StationAerodynamics at the stations, ``rotor_speed`` [rad/s],
    ``wind_speed`` [m/s] (negative: a climbing helicopter), ``density`` [kg/m^3];
    ``initial``: (w, u_t) to start from (a neighbouring solution)."""
    problem = _Problem(geometry, sections, rotor_speed, wind_speed, density, n_blades,
                       tip_loss, hub_loss, high_induction)
    n = problem.r.size
    if initial is None:  # a third of the wind; in hover and climb a small inflow
        u = np.zeros(n)
        if wind_speed > 0.0:
            w = np.full(n, -wind_speed / 3.0)
        else:
            w = -0.05 * problem.omega * problem.r - 1e-3 * problem.velocity_scale
            if wind_speed == 0.0:
                # in hover along the thrust's reaction (B3): the steps may not take the flow
                # through the disc past zero, so a start of the wrong sign never gets there
                thrust = problem.state(np.zeros(n), u)["force"] @ geometry.rotor_axis
                w = np.where(thrust < 0.0, -w, w)
    else:
        w, u = (np.array(v, dtype=float) for v in initial)
    h = 1e-7 * problem.velocity_scale
    residual, state = problem.residual(w, u)
    norm = np.hypot(residual[:, 0], residual[:, 1])
    for iteration in range(MAX_ITERATIONS + 1):
        active = norm > tolerance
        if not np.any(active):
            break
        if iteration == MAX_ITERATIONS:
            k = int(np.argmax(norm))
            raise NotConverged(
                f"BEM not converged in {MAX_ITERATIONS} Newton iterations: relative residual "
                f"{norm[k]:.3g} (tolerance {tolerance:g}) at the station {k} of radius "
                f"{problem.r[k]:.4g} m (angle of attack {math.degrees(state['alpha'][k]):.2f} "
                f"deg, axial induced velocity {w[k]:.4g} m/s)")
        dw = (problem.residual(w + h, u)[0] - residual) / h
        du = (problem.residual(w, u + h)[0] - residual) / h
        det = dw[:, 0] * du[:, 1] - du[:, 0] * dw[:, 1]
        det = np.where(np.abs(det) > 0.0, det, 1e-300)
        step_w = -(du[:, 1] * residual[:, 0] - du[:, 0] * residual[:, 1]) / det
        step_u = -(-dw[:, 1] * residual[:, 0] + dw[:, 0] * residual[:, 1]) / det
        scale = problem.step_scale(w, u, step_w, step_u)
        scale = np.where(active, scale, 0.0)
        for _ in range(30):  # backtracking, station by station
            trial_w, trial_u = w + scale * step_w, u + scale * step_u
            trial, trial_state = problem.residual(trial_w, trial_u)
            trial_norm = np.hypot(trial[:, 0], trial[:, 1])
            worse = active & ~(trial_norm < norm)
            if not np.any(worse):
                break
            scale = np.where(worse, 0.5 * scale, scale)
        accept = active & (trial_norm < norm)
        w, u = np.where(accept, trial_w, w), np.where(accept, trial_u, u)
        residual, state = problem.residual(w, u)
        norm = np.hypot(residual[:, 0], residual[:, 1])
        if not np.any(accept):  # no station could improve: a stationary point, not a root
            k = int(np.argmax(norm))
            raise NotConverged(
                f"BEM not converged: Newton's method stalled with relative residual "
                f"{norm[k]:.3g} (tolerance {tolerance:g}) at the station {k} of radius "
                f"{problem.r[k]:.4g} m (angle of attack {math.degrees(state['alpha'][k]):.2f} "
                f"deg){_thrustless_hover(problem, state, k)}")
    if np.any(problem.edge):
        inner = np.flatnonzero(~problem.edge)
        # each station's nearest inner one, the lower on a tie
        above = np.minimum(np.searchsorted(inner, np.arange(n)), inner.size - 1)
        below = inner[np.maximum(above - 1, 0)]
        above = inner[above]
        nearest = np.where(np.abs(below - np.arange(n)) <= np.abs(above - np.arange(n)), below,
                           above)
        w, u = w[nearest], u[nearest]
        state = problem.residual(w, u)[1]
        for name in ("q", "force"):
            state[name][problem.edge] = 0.0
    s = state
    q_c = s["q"] * geometry.chord
    moment = q_c * s["cm"]
    return BEMSolution(
        axial_induced=w, tangential_induced=u, radius=problem.r, inflow_angle=s["phi"],
        angle_of_attack=s["alpha"], loss_factor=s["F"], relative_speed=s["speed"],
        lift_coefficient=s["cl"], drag_coefficient=s["cd"], moment_coefficient=s["cm"],
        lift=s["q"] * s["cl"], drag=s["q"] * s["cd"], moment=moment, force=s["force"],
        moment_A=moment[:, None] * problem.e1, iterations=iteration,
        residual=float(norm.max()))
