"""The blade in operation over wind speeds: per operating point the aeroelastic steady state
(symblade.rotor_steady_state) and the modes with their structural damping about it
(symblade.solve(..., steady_state=), symblade.analysis.aeroelastic_modes), as HAWCStab2's
operating-point analyses give them.

Pitch and rotor speed at a wind speed come from the operation table (HAWC2's operation.dat:
wind speed [m/s], pitch [deg], rotor speed [rpm]), linear between its points, unless given.
The modes are ordered by their natural frequency at every point (no tracking across wind
speeds); their labels say which is which.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from .aeroelastic_modes import solve_about_steady_state
from .rotor import rotor_steady_state


@dataclass(frozen=True)
class OperatingPoint:
    """One wind speed [m/s], pitch [deg] (toward feather positive) and rotor speed [rpm]; its
    ``state`` (RotorSteadyState) and ``modes`` (ModalResult)."""

    wind_speed: float
    pitch_deg: float
    rotor_speed_rpm: float
    state: object
    modes: object


def operating_schedule(wind_speeds, operation=None, rpm=None, pitch_deg=None) -> np.ndarray:
    """(n, 3): wind speed [m/s], pitch [deg], rotor speed [rpm] per wind speed; pitch and rotor
    speed ``pitch_deg``, ``rpm`` if given, else from the ``operation`` table (n, 3), linear
    between its wind speeds (refused outside them)."""
    winds = np.atleast_1d(np.asarray(wind_speeds, dtype=float))
    if winds.size == 0 or not np.all(np.isfinite(winds)):
        raise InputError(f"wind speeds must be finite numbers, got {wind_speeds!r}")
    columns = []
    for name, value, column in (("pitch", pitch_deg, 1), ("rotor speed", rpm, 2)):
        if value is not None:
            columns.append(np.full(winds.size, float(value)))
            continue
        if operation is None:
            raise InputError(f"no operation table to take the {name} from: give it "
                             f"({'--pitch' if column == 1 else '--rpm'})")
        table = np.asarray(operation, dtype=float)
        outside = (winds < table[0, 0] - 1e-9) | (winds > table[-1, 0] + 1e-9)
        if np.any(outside):
            raise InputError(f"wind speed {winds[outside][0]:g} m/s is outside the operation "
                             f"table's {table[0, 0]:g} .. {table[-1, 0]:g} m/s: give the "
                             f"{name} ({'--pitch' if column == 1 else '--rpm'})")
        columns.append(np.interp(winds, table[:, 0], table[:, column]))
    return np.column_stack([winds, *columns])


def operating_sweep(blade, aerodynamics, schedule, n_elements: int = 64, n_modes: int = 10,
                    progress=None, **steady) -> list:
    """OperatingPoint per row of ``schedule`` (operating_schedule); each steady state starts
    afresh (they are independent).  ``progress``: an object with ``update()`` (one call per
    point) and ``close()``; ``steady``: further arguments of rotor_steady_state."""
    for name, value in (("n_elements", n_elements), ("n_modes", n_modes)):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
            raise InputError(f"{name} must be a positive integer, got {value!r}")
    if n_modes > 12 * n_elements:
        raise InputError(f"n_modes={n_modes!r} is more than the {12 * n_elements} free values "
                         f"of n_elements={n_elements!r}")
    points = []
    try:
        for wind, pitch, rpm in np.asarray(schedule, dtype=float):
            if not rpm > 0.0:
                raise InputError(f"rotor speed {rpm:g} rpm at {wind:g} m/s: the operating "
                                 f"analysis needs a turning rotor")
            state = rotor_steady_state(blade, aerodynamics, rpm / 60.0, wind_speed=wind,
                                       pitch_deg=pitch, n_elements=n_elements, **steady)
            modes = solve_about_steady_state(state, rpm / 60.0, n_elements, n_modes, "auto",
                                             True)
            points.append(OperatingPoint(float(wind), float(pitch), float(rpm), state, modes))
            if progress is not None:
                progress.update()
    finally:
        if progress is not None:
            progress.close()
    return points


def operating_table(points):
    """A pandas DataFrame, one row per point: wind speed, pitch, rotor speed, power [W], thrust
    [N], torque [N m], the tip's displacement (blade frame) [m], and per mode k (1-based) its
    damped frequency f_k [Hz], natural frequency fn_k [Hz], damping ratio zeta_k (a fraction),
    logarithmic decrement logdec_k and label_k."""
    import pandas as pd

    rows = []
    for point in points:
        state, modes = point.state, point.modes
        row = dict(wind_speed=point.wind_speed, pitch_deg=point.pitch_deg,
                   rotor_speed_rpm=point.rotor_speed_rpm, power_w=state.power_w,
                   thrust_n=state.thrust_n, torque_nm=state.torque_nm,
                   tip_x=state.tip_displacement[0], tip_y=state.tip_displacement[1],
                   tip_z=state.tip_displacement[2])
        for k, (f, fn, zeta, decrement, label) in enumerate(zip(
                modes.frequencies_hz, modes.natural_frequencies_hz, modes.damping_ratios,
                modes.log_decrements, modes.labels), 1):
            row.update({f"f_{k}": f, f"fn_{k}": fn, f"zeta_{k}": zeta,
                        f"logdec_{k}": decrement, f"label_{k}": label})
        rows.append(row)
    return pd.DataFrame(rows)


def parse_wind_speeds(text: str) -> np.ndarray:
    """Wind speeds [m/s] from ``start:stop[:step]`` (stop included, step 1 by default) or a
    comma-separated list."""
    try:
        if ":" in text:
            parts = [float(p) for p in text.split(":")]
            if len(parts) not in (2, 3):
                raise ValueError
            start, stop = parts[:2]
            step = parts[2] if len(parts) == 3 else 1.0
            if not (math.isfinite(start) and math.isfinite(stop) and step > 0.0
                    and stop >= start and math.isfinite(step)):
                raise ValueError
            count = int(math.floor((stop - start) / step + 1e-9)) + 1
            return start + step * np.arange(count)
        values = np.array([float(p) for p in text.split(",")])
        if not np.all(np.isfinite(values)):
            raise ValueError
        return values
    except ValueError:
        raise InputError(f"--wind must be start:stop[:step] (stop >= start, step > 0) or a "
                         f"comma-separated list of wind speeds [m/s], got {text!r}") from None
