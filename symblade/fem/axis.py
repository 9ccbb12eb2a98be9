"""The blade's reference axis: a space curve with a twist distribution (SI units, angles in
degrees at the interface, radians inside).

``ReferenceAxis(points, twist_deg=None)``: the undeformed pitch axis B through ``points`` (n, 3)
[m] in the blade frame (x radial, y lag, z flap; the first point is the root), interpolated by
Akima splines of each coordinate in the cumulative chord length between the points (no
overshoot where the curve changes its bending; straight runs stay straight; a kink is rounded
within the two intervals beside it).  ``s`` is the arc length along the spline from the root
(8-point Gauss-Legendre per interval, inverted by Newton's method); the blade's span stations
(``Blade.length``, a SectionTable's stations) are arc lengths along this axis.

Frames (the convention of HAWC2's c2_def, as the open CASEToolBox translator of HAWC2 models
computes it): at s the axis frame ``A(s)`` has its first axis along the unit tangent t, its
third (flap) axis the unit vector normal to t with no lag (y) component, ``(-t_z, 0, t_x) /
sqrt(t_x^2 + t_z^2)``, and its second (lag) axis ``flap x t``; the straight axis along x has
``A = I``.  The twist [deg] (linear in s between the points) turns the sections about t, right
handed as the sections' pitch: the undeformed section frame of symblade.theory.statics (S1) is
``Lambda0(s) = A(s) Q_x(twist(s) + pitch(s))`` with the section's own pitch.

Precone is ``Blade.precone_deg`` (the whole axis tilted toward the rotor axis); pre-bend, sweep
and a swept tip are curves in the (x, z), (x, y) planes and beyond.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from ..errors import InputError
from .angles import check_angles

_GAUSS_POINTS, _GAUSS_WEIGHTS = np.polynomial.legendre.leggauss(8)


def _spline(parameter: np.ndarray, values: np.ndarray):
    """Akima spline of values(parameter); two points: the straight line (Akima needs three)."""
    if parameter.size == 2:
        slope = (values[1] - values[0]) / (parameter[1] - parameter[0])

        class _Line:
            def __call__(self, u, nu=0):
                u = np.asarray(u, dtype=float)
                if nu == 0:
                    # one row per parameter, like Akima1DInterpolator with axis=0
                    return values[0] + (u - parameter[0])[..., None] * slope
                return np.full(u.shape + values.shape[1:], slope) if nu == 1 else \
                    np.zeros(u.shape + values.shape[1:])
        return _Line()
    # here, not at import: scipy.interpolate would double the time of importing the blade
    from scipy.interpolate import Akima1DInterpolator

    return Akima1DInterpolator(parameter, values, axis=0)


@dataclass(frozen=True, eq=False)  # equality by value: __eq__ below (arrays)
class ReferenceAxis:
    """The undeformed pitch axis as a space curve through ``points`` (n >= 2, rows x, y, z [m],
    blade frame, the first the root, consecutive points distinct) with the sections' twist
    ``twist_deg`` (n,) [deg] about the tangent, added to their pitch (None: no twist).  See the
    module for the interpolation and the frames."""

    points: np.ndarray
    twist_deg: np.ndarray | None = None

    def __post_init__(self):
        try:
            points = np.array(self.points, dtype=float)
        except (TypeError, ValueError):
            raise InputError(f"ReferenceAxis.points must be an (n, 3) array of numbers, got "
                             f"{self.points!r}") from None
        except OverflowError:
            raise InputError("ReferenceAxis.points must be finite: they hold an integer past the "
                             "range of double precision") from None
        if points.ndim != 2 or points.shape[1] != 3 or points.shape[0] < 2:
            raise InputError(f"ReferenceAxis.points must be an (n, 3) array with n >= 2 (x, y, z "
                             f"per row), got shape {points.shape}")
        bad = np.flatnonzero(~np.all(np.isfinite(points), axis=1))
        if bad.size:
            raise InputError(f"ReferenceAxis.points must be finite: row {bad[0]} is "
                             f"{points[bad[0]].tolist()!r}")
        points = points - points[0]
        chords = np.linalg.norm(np.diff(points, axis=0), axis=1)
        scale = float(chords.sum())
        close = np.flatnonzero(chords <= 1e-9 * max(scale, 1e-300))
        if close.size:
            raise InputError(f"ReferenceAxis.points: rows {close[0]} and {close[0] + 1} coincide "
                             f"({points[close[0] + 1].tolist()!r}); consecutive points must be "
                             "distinct")
        # a turn through a right angle or more between neighbouring chords folds the axis back
        # on itself (rows out of order): its arc length would count a span twice
        segments = np.diff(points, axis=0) / chords[:, None]
        turns = np.degrees(np.arccos(np.clip(np.einsum("ij,ij->i", segments[:-1], segments[1:]),
                                             -1.0, 1.0)))
        folded = np.flatnonzero(turns >= 90.0)
        if folded.size:
            k = folded[0] + 1
            raise InputError(f"ReferenceAxis.points: the axis turns by {turns[k - 1]:.1f} deg "
                             f"(90 or more folds it back) at row {k} ({points[k].tolist()!r} "
                             f"between {points[k - 1].tolist()!r} and "
                             f"{points[k + 1].tolist()!r}): the points must run from the root to "
                             "the tip")
        if self.twist_deg is None:
            twist = np.zeros(points.shape[0])
        else:
            try:
                twist = np.array(self.twist_deg, dtype=float).reshape(-1)
            except (TypeError, ValueError):
                raise InputError(f"ReferenceAxis.twist_deg must be numbers, got "
                                 f"{self.twist_deg!r}") from None
            except OverflowError:
                raise InputError("ReferenceAxis.twist_deg must be finite: it holds an integer "
                                 "past the range of double precision") from None
            if twist.size != points.shape[0]:
                raise InputError(f"ReferenceAxis.twist_deg must have one value per point "
                                 f"({points.shape[0]}), got {twist.size}")
            if not np.all(np.isfinite(twist)):
                raise InputError(f"ReferenceAxis.twist_deg must be finite, got "
                                 f"{twist.tolist()!r}")
            check_angles("ReferenceAxis.twist_deg", twist)
        parameter = np.concatenate([[0.0], np.cumsum(chords)])
        object.__setattr__(self, "points", points)
        object.__setattr__(self, "twist_deg", twist)
        object.__setattr__(self, "_parameter", parameter)
        object.__setattr__(self, "_curve", _spline(parameter, points))
        # a line's chord parameter is its arc length: exact, not the quadrature's round-off
        knots = parameter if parameter.size == 2 else np.concatenate(
            [[0.0], np.cumsum(self._arc(parameter[:-1], parameter[1:]))])
        object.__setattr__(self, "_knot_arc", knots)

    def __eq__(self, other):
        if not isinstance(other, ReferenceAxis):
            return NotImplemented
        return bool(np.array_equal(self.points, other.points)
                    and np.array_equal(self.twist_deg, other.twist_deg))

    def __hash__(self):
        return hash((self.points.tobytes(), self.twist_deg.tobytes()))

    # ---- the curve -----------------------------------------------------------------------
    def _speed(self, u) -> np.ndarray:
        return np.linalg.norm(self._curve(u, 1), axis=-1)

    def _arc(self, a, b) -> np.ndarray:
        """Arc lengths from parameters a to b (arrays alike), 8-point Gauss-Legendre."""
        a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
        u = 0.5 * (b - a)[..., None] * _GAUSS_POINTS + 0.5 * (a + b)[..., None]
        return 0.5 * (b - a) * (self._speed(u.reshape(-1)).reshape(u.shape) @ _GAUSS_WEIGHTS)

    @property
    def length(self) -> float:
        """Arc length of the axis [m]."""
        return float(self._knot_arc[-1])

    @property
    def arc_length(self) -> np.ndarray:
        """(n,): the arc length [m] of every point from the root."""
        return self._knot_arc.copy()

    @property
    def straight(self) -> bool:
        """Whether the axis is the straight line along x without twist."""
        return bool(np.all(np.abs(self.points[:, 1:]) <= 1e-12 * self.length)
                    and np.all(np.diff(self.points[:, 0]) > 0) and not np.any(self.twist_deg))

    def _parameter_of(self, s: np.ndarray) -> np.ndarray:
        """The spline parameter u at arc lengths s (Newton on s(u) - s = 0 from the interval's
        linear guess)."""
        s = np.clip(np.asarray(s, dtype=float), 0.0, self.length)
        interval = np.clip(np.searchsorted(self._knot_arc, s, side="right") - 1, 0,
                           self._parameter.size - 2)
        start, end = self._parameter[interval], self._parameter[interval + 1]
        fraction = (s - self._knot_arc[interval]) / (self._knot_arc[interval + 1]
                                                     - self._knot_arc[interval])
        u = start + fraction * (end - start)
        for _ in range(50):
            arc = self._knot_arc[interval] + self._arc(start, u)
            step = (arc - s) / self._speed(u)
            u = np.clip(u - step, start, end)
            if np.all(np.abs(step) <= 1e-15 * self._parameter[-1]):
                break
        return u

    def positions(self, s) -> np.ndarray:
        """(m, 3): points of the axis [m] at arc lengths s [m] from the root."""
        return np.atleast_2d(self._curve(self._parameter_of(np.atleast_1d(s))))

    def tangents(self, s) -> np.ndarray:
        """(m, 3): unit tangents at arc lengths s [m]."""
        slope = np.atleast_2d(self._curve(self._parameter_of(np.atleast_1d(s)), 1))
        return slope / np.linalg.norm(slope, axis=1)[:, None]

    def twist_at(self, s) -> np.ndarray:
        """(m,): the twist [deg] at arc lengths s [m], linear between the points."""
        return np.interp(np.atleast_1d(s), self._knot_arc, self.twist_deg)

    def frames(self, s) -> np.ndarray:
        """(m, 3, 3): the untwisted axis frame A at arc lengths s [m] (columns: tangent, lag,
        flap axes in blade-frame components; see the module)."""
        s = np.atleast_1d(np.asarray(s, dtype=float))
        tangents = self.tangents(s)
        along_lag = np.hypot(tangents[:, 0], tangents[:, 2]) <= 1e-8
        if np.any(along_lag):
            where = float(s[along_lag][0])
            raise InputError(f"ReferenceAxis: at arc length {where:.6g} m (point "
                             f"{self.positions([where])[0].round(6).tolist()}) the axis runs "
                             "along the lag direction y, where its flap axis (normal to the "
                             "tangent and to y) is undefined")
        return axis_frames(tangents)


def axis_frames(tangents: np.ndarray) -> np.ndarray:
    """(m, 3, 3): the axis frames of unit tangents (m, 3): columns t, flap x t, flap with the
    flap axis normal to t and to y (the convention of HAWC2's c2_def)."""
    t = np.asarray(tangents, dtype=float)
    plane = np.hypot(t[:, 0], t[:, 2])
    if np.any(plane <= 1e-8):
        raise InputError("ReferenceAxis: the axis runs along the lag direction y, where its flap "
                         "axis (normal to the tangent and to y) is undefined")
    flap = np.column_stack([-t[:, 2], np.zeros(t.shape[0]), t[:, 0]]) / plane[:, None]
    lag = np.cross(flap, t)
    return np.stack([t, lag, flap], axis=2)


def pitch_rotations(angles_rad) -> np.ndarray:
    """(m, 3, 3): Q_x of the angles [rad], the pitch rotation of the section axes about x."""
    angles = np.atleast_1d(np.asarray(angles_rad, dtype=float))
    c, s = np.cos(angles), np.sin(angles)
    out = np.zeros(angles.shape + (3, 3))
    out[..., 0, 0] = 1.0
    out[..., 1, 1], out[..., 1, 2] = c, -s
    out[..., 2, 1], out[..., 2, 2] = s, c
    return out


def section_frames(axis: ReferenceAxis | None, s, pitch_rad) -> np.ndarray:
    """(m, 3, 3): the undeformed section frames Lambda0 = A(s) Q_x(twist + pitch) at arc lengths
    s [m] with the sections' pitch [rad] there (symblade.theory.statics, S1); without an axis
    the straight blade's Q_x(pitch)."""
    s = np.atleast_1d(np.asarray(s, dtype=float))
    pitch = np.broadcast_to(np.asarray(pitch_rad, dtype=float), s.shape)
    if axis is None:
        return pitch_rotations(pitch)
    turn = pitch_rotations(pitch + np.radians(axis.twist_at(s)))
    return np.einsum("mij,mjk->mik", axis.frames(s), turn)
