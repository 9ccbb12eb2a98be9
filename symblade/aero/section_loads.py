"""The sections' steady loads at given induced velocities, as a function of the deformed state.

The same relations (B1), (B2) as symblade.aero.bem, with the induced velocities w, u_t held
(the momentum balance (B3), (B4) not solved again): the load function whose derivative is the
load stiffness of the steady loads (symblade.fem.load_stiffness).  Written in operations that
carry a complex argument (a complex-step derivative): the square roots of v . v rather than
norms, and the angle of attack's atan2 with its derivative carried in the imaginary part.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def _dot(a, b):
    return np.einsum("ij,ij->i", a, b)


def _angle(y, x):
    """atan2(y, x); for complex y, x (a complex step) the value at the real parts plus i times
    its derivative along the imaginary parts."""
    value = np.arctan2(np.real(y), np.real(x))
    if not (np.iscomplexobj(y) or np.iscomplexobj(x)):
        return value
    x_, y_ = np.real(x), np.real(y)
    return value + 1j * (x_ * np.imag(y) - y_ * np.imag(x)) / (x_**2 + y_**2)


@dataclass(frozen=True)
class HeldInflow:
    """What the loads of a deformed state need besides the state (per station): the sections
    (symblade.aero.sections.StationAerodynamics), the undeformed chord frames (n, 3, 3) (columns
    e1, e_eta, e_zeta), the induced velocities w, u_t [m/s], the stations without load (the
    Prandtl factor zero there, or on the rotor axis); the rotor axis (3,), rotor speed [rad/s],
    axial flow [m/s], air density [kg/m^3] and the hub's position (3,) [m] in the blade frame."""

    sections: object
    chord_frames: np.ndarray
    axial_induced: np.ndarray
    tangential_induced: np.ndarray
    unloaded: np.ndarray
    rotor_axis: np.ndarray
    rotor_speed: float
    wind_speed: float
    density: float
    hub: np.ndarray

    def loads(self, positions_B, rotations):
        """(force per unit span at B (n, 3) [N/m], moment about B per unit span (n, 3)
        [N m/m]) of the sections whose pitch axis is at ``positions_B`` (n, 3) [m, from the
        undeformed root] and turned by ``rotations`` (n, 3, 3) from their undeformed frames,
        (B1), (B2) with m_B = m_A + (r_A - r_B) x f."""
        a = self.rotor_axis
        frames = np.einsum("mij,mjk->mik", rotations, self.chord_frames)
        offsets = self.sections.aerodynamic_center
        arm = frames[:, :, 1] * offsets[:, :1] + frames[:, :, 2] * offsets[:, 1:]
        position = self.hub + positions_B + arm
        perpendicular = position - (position @ a)[:, None] * a
        radius = np.sqrt(_dot(perpendicular, perpendicular))
        safe = np.where(self.unloaded, 1.0, radius)
        tangential = np.cross(a, perpendicular / safe[:, None])
        e1, e_eta, e_zeta = frames[:, :, 0], frames[:, :, 1], frames[:, :, 2]
        W = (self.wind_speed + self.axial_induced)[:, None] * a \
            + (self.tangential_induced - self.rotor_speed * radius)[:, None] * tangential
        W_n = W - _dot(W, e1)[:, None] * e1
        speed = np.sqrt(_dot(W_n, W_n))
        alpha = _angle(_dot(W_n, e_zeta), -_dot(W_n, e_eta))
        cl, cd, cm = self.sections.coefficients(alpha)
        drag_direction = W_n / np.where(self.unloaded, 1.0, speed)[:, None]
        lift_direction = np.cross(drag_direction, e1)
        q = np.where(self.unloaded, 0.0, 0.5 * self.density * speed**2 * self.sections.chord)
        force = q[:, None] * (cl[:, None] * lift_direction + cd[:, None] * drag_direction)
        moment_A = (q * self.sections.chord * cm)[:, None] * e1
        return force, moment_A + np.cross(arm, force)
