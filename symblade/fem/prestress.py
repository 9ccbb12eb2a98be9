"""Steady cutting forces of the rotating cantilever (paper section 5, Figs. 5-6), and of a blade
on a hinged or sprung root at its steady state there (symblade.fem.steady_state).

Signs: the resultants are those the outboard part of the blade exerts on the inboard part across
the cut at span station x, in rotating-frame components (x radial, y lag, z flap): the normal
force N is positive in tension; Q_y, Q_z are the lag and flap shear forces; M_x (torsion) is taken
about the shear centre S, M_y (flap bending) and M_z (lag bending) about the neutral axis N, as in
the paper's figures.  They come from the generated kernel of the SymPy equilibrium
(symblade.theory.element.element_cutting_forces), exact for a uniform blade.
"""
from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

import numpy as np

from . import steady_state
from .assembly import check_straight
from .blade import Blade
from ..errors import InputError

RESULTANTS = ("normal_force", "lag_shear", "flap_shear", "torsion_moment", "flap_moment",
              "lag_moment")
UNITS = {"normal_force": "N", "lag_shear": "N", "flap_shear": "N", "torsion_moment": "N m",
         "flap_moment": "N m", "lag_moment": "N m"}


@dataclass(frozen=True)
class CuttingForces:
    """Six resultants (arrays over the stations) at ``stations`` [m from the root]."""

    stations: np.ndarray
    rotor_speed_hz: float
    normal_force: np.ndarray
    lag_shear: np.ndarray
    flap_shear: np.ndarray
    torsion_moment: np.ndarray  # about S
    flap_moment: np.ndarray  # about N
    lag_moment: np.ndarray  # about N

    def as_array(self) -> np.ndarray:
        """(n_stations, 6) in the order of RESULTANTS."""
        return np.column_stack([getattr(self, name) for name in RESULTANTS])


def cutting_forces(blade: Blade, rotor_speed_hz: float, stations) -> CuttingForces:
    """The cutting forces at span stations [m, 0 = root, blade.length = tip] and rotor speed [Hz].

    On a hinged or sprung root (Root.hinge, Root.springs) they are the blade's at its steady
    state on the root (symblade.root_steady_state), in the components of the turned blade frame:
    the hinge moment (``flap_moment``, ``lag_moment`` at the root) is zero at a free hinge and
    spring x steady angle at a sprung one."""
    if not isinstance(blade, Blade):
        raise InputError(f"blade must be a symblade.Blade, got {type(blade).__name__}")
    check_straight(blade, "cutting_forces (the straight blade's pre-stress)")
    if isinstance(rotor_speed_hz, bool) or not isinstance(rotor_speed_hz, numbers.Real) or \
            not abs(rotor_speed_hz) <= 1e150:
        raise InputError(f"rotor_speed_hz must be a finite number [Hz] of at most 1e150, got "
                         f"{rotor_speed_hz!r}")
    try:
        stations = np.atleast_1d(np.asarray(stations, dtype=float))
    except (TypeError, ValueError):
        raise InputError(f"stations must be numbers [m], got {stations!r}") from None
    if stations.ndim != 1 or stations.size == 0:
        raise InputError(f"stations must be one or more span positions [m], got {stations!r}")
    if not np.all(np.isfinite(stations)) or np.any(stations < 0) or np.any(stations > blade.length):
        raise InputError(f"stations must lie in [0, {blade.length}] m, got {stations!r}")
    omega_squared = (2.0 * math.pi * float(rotor_speed_hz)) ** 2
    # a hinge carries no moment (a spring its own): the blade at its steady state on the root
    held = steady_state.steady_blade(blade, float(rotor_speed_hz))
    about_shear_center, points = steady_state.resultants(held, stations)
    about_shear_center = about_shear_center * omega_squared
    force = about_shear_center[:, :3]
    about_neutral_axis = steady_state.moments_about_neutral_axis(about_shear_center, points)
    return CuttingForces(stations, float(rotor_speed_hz), force[:, 0], force[:, 1], force[:, 2],
                         about_shear_center[:, 3], about_neutral_axis[:, 1],
                         about_neutral_axis[:, 2])
