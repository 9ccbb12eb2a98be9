"""Flutter and divergence boundaries: the first crossing of zero damping along a sweep.

A sweep solves the aeroelastic eigenproblem (symblade.aeroelastic_solve, or any ``solver`` with
its signature and result) at each of the given flow speeds [m/s], or rotor speeds [Hz] at a fixed
flow speed, and tracks the structural branches from speed to speed by an optimal assignment
(scipy.optimize.linear_sum_assignment) of the cost

    cost_ij = (1 - MAC_ij) + |lambda_i - lambda_j| / (|lambda_i| + |lambda_j|),

MAC_ij = |a_i^H b_j|^2 / (|a_i|^2 |b_j|^2) between the complex mode shapes of branch i at the
previous speed and mode j at the current one (symblade.analysis.fan.modal_assurance), the second
term the eigenvalues' continuity: near a flutter coalescence the two modes' shapes grow alike
and the eigenvalues tell them apart.  An assignment of MAC below ``LOST_MAC`` is no match: the
branch's mode has left the n_modes solved (a mode of another shape entered them in its place)
and the branch is NaN at that speed until a mode of its last shape returns, so that no
crossing is read from one mode's damping to another's.  Each branch is named by its label at
the first speed.  A fixed wing's flow-speed sweep assembles its matrices once and scales them
(the aerodynamic matrices as rho U^2, rho U, rho:
symblade.analysis.aeroelastic.AeroelasticSystem.at_flow_speed).

Crossings, between two neighbouring speeds of the sweep:

* flutter: a tracked branch with a complex eigenvalue (damped frequency above
  ``FREQUENCY_FLOOR`` of its natural frequency at both ends) whose damping ratio
  zeta = -Re(lambda)/|lambda| goes from at least -``NEUTRAL_DAMPING`` to below it (rounding
  leaves an undamped structure's roots real parts of either sign); where no branch crosses
  in the interval, the modes that the assignment gives no branch (a branch's mode whose shape
  the step changed beyond LOST_MAC, or a mode new to the solved ones) going from all damped to
  one unstable.  Such an untracked bracket is kept only if, refined, its unstable mode
  continues a damped one across the narrow bracket (the joint assignment of all modes, at a
  MAC of at least CONTINUITY_MAC); else (a mode that entered the solved ones unstable) the
  search goes on, and the result's reason says where;
* divergence: the margin d(V) = max over the modes of [Re(lambda) for a real eigenvalue,
  -|lambda| for a complex one] goes from negative to non-negative: a frequency collapsing to
  zero and a real eigenvalue leaving through the origin.  d is continuous through a static
  divergence (-omega -> 0, then sigma from 0).

The bracketing interval is refined by the Illinois variant of regula falsi (Dowell and Jarratt,
BIT 11, 1971, 168-174), with a solve at each new point, until the bracket is narrower than
``tolerance``: on d (divergence), or (flutter) on the largest -zeta - NEUTRAL_DAMPING among the
modes of the branches still damped at the bracket's lower end (past a coalescence the two
merged branches share frequency and shape, and either may carry the unstable root; that
largest value crosses zero where the first of them does), for an untracked bracket among those
modes no branch takes.  The reported point is one more
solve at the last secant point, so that its frequency belongs to its speed; the mode reported
there is the one that goes unstable: the mode followed (by the assignment's cost) from the
unstable mode at the bracket's upper end, not the least damped one at the point, which on a
rotor may be a neutral lag mode.  The branch named for a divergence is the tracked branch
whose shape below the crossing is nearest (MAC) the real mode through zero above it.  A
refinement solve that does not converge (the shift-invert solve about zero meets a stiffness
within rounding of singular at the divergence itself) is repeated once halfway to the
bracket's middle, then NotConverged names the bracket reached.  A branch already unstable at
the first speed is no crossing, and a found crossing's reason names every such branch with its
damping ratio; a sweep without a crossing gives ``found=False`` with the reason, never the end
of the range.
"""
from __future__ import annotations

import csv
import inspect
import math
import numbers
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import linear_sum_assignment

from ..errors import InputError, NotConverged
from .brackets import illinois_step
from .fan import modal_assurance

# a complex branch: damped frequency above this share of the natural frequency
FREQUENCY_FLOOR = 1e-6
# a damping ratio within this of zero is neutral, not unstable: an undamped structure's roots
# carry real parts of rounding size, of either sign
NEUTRAL_DAMPING = 1e-9
DEFAULT_RELATIVE_TOLERANCE = 1e-4
MAX_REFINEMENTS = 100
# a branch whose assigned mode shares less than this MAC with its shape at the speed before has
# left the solved modes (another mode entered the n_modes of smallest |lambda| in its place):
# it is lost there (NaN), not followed onto that mode, and found again where its shape returns
LOST_MAC = 0.1
# a mode outside the tracked branches continues a damped one across a refined bracket only at
# least this alike (a mode entering the solved ones keeps nothing of the one it replaces)
CONTINUITY_MAC = 0.9


@dataclass
class StabilityBoundary:
    """The first crossing of zero damping found along a sweep, and the sweep itself.

    ``kind``: "flutter" or "divergence".  ``swept``: "flow_speed" (``parameter`` in m/s) or
    "rotor_speed_hz" (``parameter`` in Hz).  When ``found``: ``speed`` the flow speed [m/s] and
    ``rotor_speed_hz`` the rotor speed [Hz] at the crossing (one of them the fixed one),
    ``frequency_hz`` the branch's damped frequency there (0 for a divergence), ``label`` the
    branch that goes unstable (for a mode no tracked branch leads to, its own label at the
    crossing, marked so), and ``reason`` what the crossing leaves out (branches already
    unstable at the first value; untracked brackets found to be no crossing), empty if
    nothing; else these are None and ``reason`` says why.  The sweep, one
    row per requested value of the parameter: ``frequencies_hz``, ``natural_frequencies_hz``,
    ``damping_ratios``, ``eigenvalues`` (n_values, n_branches) per tracked branch named
    ``labels``, NaN where the branch is lost (module docstring); ``unstable`` marks the points
    of negative damping (kept, not dropped); ``mac`` (n_values - 1, n_branches) the tracking's
    MAC between neighbouring values.
    ``refinements``: the (parameter, eigenvalue or margin) of each solve of the refinement;
    ``branch``: the column of the branch that goes unstable (of the collapsing one for a
    divergence; None for a mode none of the tracked branches leads to).
    """

    kind: str
    swept: str
    found: bool
    reason: str
    speed: float | None
    rotor_speed_hz: float | None
    frequency_hz: float | None
    label: str | None
    tolerance: float
    parameter: np.ndarray
    labels: list
    eigenvalues: np.ndarray
    mac: np.ndarray
    refinements: list = field(default_factory=list)
    branch: int | None = None

    @property
    def frequencies_hz(self) -> np.ndarray:
        """Damped frequencies [Hz]: Im(lambda) / 2 pi."""
        return np.abs(self.eigenvalues.imag) / (2 * math.pi)

    @property
    def natural_frequencies_hz(self) -> np.ndarray:
        """Undamped natural frequencies [Hz]: |lambda| / 2 pi."""
        return np.abs(self.eigenvalues) / (2 * math.pi)

    @property
    def damping_ratios(self) -> np.ndarray:
        """-Re(lambda) / |lambda| (a fraction; negative: unstable)."""
        with np.errstate(invalid="ignore", divide="ignore"):
            return -self.eigenvalues.real / np.abs(self.eigenvalues)

    @property
    def unstable(self) -> np.ndarray:
        """Points whose damping ratio is below -NEUTRAL_DAMPING (marked, never dropped)."""
        with np.errstate(invalid="ignore"):
            return self.damping_ratios < -NEUTRAL_DAMPING

    @property
    def crossing(self) -> float | None:
        """The swept parameter's value at the crossing (m/s or Hz), None if not found."""
        if not self.found:
            return None
        return self.speed if self.swept == "flow_speed" else self.rotor_speed_hz

    def to_csv(self, path) -> None:
        """One row per (value, branch): the swept value, branch, damped and natural frequency
        [Hz], damping ratio, real and imaginary part of the eigenvalue [1/s], unstable; numbers
        as ``repr`` writes them."""
        with open(path, "w", newline="") as handle:
            writer = csv.writer(handle)
            writer.writerow(["flow_speed_m_per_s" if self.swept == "flow_speed" else
                             "rotor_speed_hz", "branch", "frequency_hz", "natural_frequency_hz",
                             "damping_ratio", "eigenvalue_real", "eigenvalue_imag", "unstable"])
            for k, value in enumerate(self.parameter):
                for j, label in enumerate(self.labels):
                    eigenvalue = self.eigenvalues[k, j]
                    writer.writerow([repr(float(value)), label,
                                     repr(float(self.frequencies_hz[k, j])),
                                     repr(float(self.natural_frequencies_hz[k, j])),
                                     repr(float(self.damping_ratios[k, j])),
                                     repr(float(eigenvalue.real)), repr(float(eigenvalue.imag)),
                                     bool(self.unstable[k, j])])

    def plot(self, title: str = ""):
        """The V-g / V-omega figure (symblade.reports.flutter_figures.plot_stability)."""
        from ..reports.flutter_figures import plot_stability

        return plot_stability(self, title=title)


def flutter_boundary(blade, aerodynamics, speeds=None, rotor_speed_hz=0.0, air_density=1.225,
                     *, rotor_speeds_hz=None, flow_speed=0.0, tolerance=None, solver=None,
                     **solve_options) -> StabilityBoundary:
    """The first flutter crossing along a sweep (module docstring): a complex branch whose
    damping ratio passes through zero.

    Sweep the flow speed: ``speeds`` [m/s] increasing, at ``rotor_speed_hz`` [Hz].  Sweep the
    rotor speed instead: ``speeds=None``, ``rotor_speeds_hz`` [Hz] increasing, at ``flow_speed``
    [m/s].  ``air_density`` [kg/m^3].  ``tolerance``: the width the bracketing interval is
    refined to, in the swept parameter's unit (default 1e-4 of the interval's upper end).
    ``solver``: called as solver(blade, aerodynamics, rotor_speed_hz=, flow_speed=,
    air_density=, **solve_options) and returning ``eigenvalues`` (complex, 1/s), ``mode_shapes``
    (complex, (n_modes, ...)) and ``labels``; default symblade.aeroelastic_solve, to which
    ``solve_options`` (n_elements, n_modes, unsteady, ...) pass on: for a fixed wing swept in
    the flow speed (rotor speed 0) assembled once and scaled to each speed, each solve started
    from the modes of the one before (``_fixed_wing_solver``; the same modes).
    """
    return _boundary("flutter", blade, aerodynamics, speeds, rotor_speed_hz, air_density,
                     rotor_speeds_hz, flow_speed, tolerance, solver, solve_options)


def divergence_boundary(blade, aerodynamics, speeds=None, rotor_speed_hz=0.0, air_density=1.225,
                        *, rotor_speeds_hz=None, flow_speed=0.0, tolerance=None, solver=None,
                        **solve_options) -> StabilityBoundary:
    """The first divergence along a sweep (module docstring): a frequency collapsing to zero and
    a real eigenvalue passing through the origin.  Arguments as symblade.flutter_boundary."""
    return _boundary("divergence", blade, aerodynamics, speeds, rotor_speed_hz, air_density,
                     rotor_speeds_hz, flow_speed, tolerance, solver, solve_options)


def check_sweep_size(blade, n_values: int, solve_options: dict) -> None:
    """InputError where the modes a sweep of ``n_values`` aeroelastic solves keeps (their
    shapes at every value, as a fan's: guards.check_fan_resources) do not fit the memory limit;
    options of symblade.aeroelastic_solve that are not valid counts are left to it to name."""
    from ..fem.blade import Blade
    from . import guards
    from .aeroelastic import aeroelastic_solve

    defaults = inspect.signature(aeroelastic_solve).parameters
    counts = [solve_options.get(name, defaults[name].default)
              for name in ("n_elements", "n_modes", "order")]
    if not isinstance(blade, Blade) or not all(
            isinstance(c, numbers.Integral) and not isinstance(c, bool) and c >= 1
            for c in counts):
        return
    n_elements, n_modes, order = counts
    guards.check_fan_resources(n_values, guards.n_dofs(blade, n_elements, order), n_modes,
                               "a stability sweep of {} values")


def _sweep_values(name, values) -> np.ndarray:
    try:
        array = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be numbers, got {values!r}") from None
    if array.ndim != 1 or array.size < 2 or not np.all(np.isfinite(array)):
        raise InputError(f"{name} must be at least two finite values, got {values!r}")
    if np.any(array < 0):
        raise InputError(f"{name} must not be negative, got {array.min()!r}")
    if np.any(np.diff(array) <= 0):
        raise InputError(f"{name} must be strictly increasing, got {values!r}")
    return array


def _number(name, value) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(value):
        raise InputError(f"{name} must be a finite number, got {value!r}")
    return float(value)


def _boundary(kind, blade, aerodynamics, speeds, rotor_speed_hz, air_density, rotor_speeds_hz,
              flow_speed, tolerance, solver, solve_options) -> StabilityBoundary:
    if (speeds is None) == (rotor_speeds_hz is None):
        raise InputError("give either speeds (a flow-speed sweep, m/s) or rotor_speeds_hz (a "
                         f"rotor-speed sweep, Hz), not {'both' if speeds is not None else 'neither'}")
    if speeds is not None:
        swept, values = "flow_speed", _sweep_values("speeds", speeds)
        fixed = {"rotor_speed_hz": _number("rotor_speed_hz", rotor_speed_hz)}
    else:
        swept, values = "rotor_speed_hz", _sweep_values("rotor_speeds_hz", rotor_speeds_hz)
        fixed = {"flow_speed": _number("flow_speed", flow_speed)}
    density = _number("air_density", air_density)
    if density <= 0:
        raise InputError(f"air_density must be positive [kg/m^3], got {air_density!r}")
    if tolerance is not None:
        tolerance = _number("tolerance", tolerance)
        if tolerance <= 0:
            raise InputError(f"tolerance must be positive, got {tolerance!r}")
    if solver is None:  # the options pass on to symblade.aeroelastic_solve: named there
        from .aeroelastic import aeroelastic_solve

        taken = set(inspect.signature(aeroelastic_solve).parameters) - {
            "blade", "aerodynamics", "rotor_speed_hz", "flow_speed", "air_density"}
        unknown = sorted(set(solve_options) - taken)
        if unknown:
            raise InputError(f"unknown option(s) {', '.join(map(repr, unknown))}: "
                             f"symblade.aeroelastic_solve takes {', '.join(sorted(taken))}")
    if solver is None:
        check_sweep_size(blade, values.size, solve_options)
    if solver is None and swept == "flow_speed" and fixed["rotor_speed_hz"] == 0.0:
        solver = _fixed_wing_solver(blade, aerodynamics, density, values[-1], solve_options)
    elif solver is None:  # the aeroelastic solve, loaded when a sweep needs it
        from .aeroelastic import aeroelastic_solve as solver

    def solve(value):
        result = solver(blade, aerodynamics, air_density=density, **fixed, **{swept: float(value)},
                        **solve_options)
        eigenvalues = np.asarray(result.eigenvalues, dtype=complex)
        shapes = np.asarray(result.mode_shapes, dtype=complex).reshape(len(eigenvalues), -1)
        return eigenvalues, shapes.T, list(result.labels)

    first = solve(values[0])
    labels = first[2]
    n_branches = len(first[0])
    history = [first]
    columns = [np.arange(n_branches)]
    macs = []
    for value in values[1:]:
        current = solve(value)
        reference = _reference(history, columns)
        column, mac = _match(reference, current)
        history.append(current)
        columns.append(column)
        macs.append(mac)
    eigenvalues = np.array([_pick(h[0], c) for h, c in zip(history, columns)])
    mac = np.array(macs)

    boundary = dict(kind=kind, swept=swept, parameter=values, labels=labels,
                    eigenvalues=eigenvalues, mac=mac, tolerance=math.nan)
    brackets = _flutter_brackets(eigenvalues, history, columns) if kind == "flutter" else \
        ((k, True) for k in _divergence_brackets([h[0] for h in history]))
    refuted = []  # untracked flutter brackets whose refined crossing was no continuation
    for k, tracked in brackets:
        found = _refined(kind, k, tracked, values, history, columns, labels, fixed, swept,
                         tolerance, solve, boundary)
        if found is not None:
            found.reason = "; ".join(filter(None, [_unstable_at_start(found, swept),
                                                   refuted and _refuted_text(refuted, swept)]))
            return found
        refuted.append((values[k], values[k + 1]))
    reason = _no_crossing_reason(kind, values, swept, eigenvalues, history)
    if refuted:
        reason += "; " + _refuted_text(refuted, swept)
    return StabilityBoundary(found=False, reason=reason, speed=None, rotor_speed_hz=None,
                             frequency_hz=None, label=None, **boundary)


def _unstable_at_start(found, swept) -> str:
    """What a found crossing leaves out: the branches already unstable at the sweep's first
    value (no crossing of theirs is sought there), with their damping ratios."""
    if found.kind != "flutter":
        return ""
    unit = "m/s" if swept == "flow_speed" else "Hz"
    already = [f"{found.labels[j]} (zeta {found.damping_ratios[0, j]:.3g})"
               for j in _unstable_at_first(found.eigenvalues)]
    if not already:
        return ""
    return (f"already unstable at the first value, {found.parameter[0]:.6g} {unit}: "
            f"{', '.join(already)}; the crossing found is the first of a mode damped below it")


def _unstable_at_first(eigenvalues) -> list:
    """The tracked branches (columns of ``eigenvalues``, values x branches) complex and
    unstable at the first value."""
    return [j for j, value in enumerate(eigenvalues[0])
            if not np.isnan(value) and _complex(value) and _flutter_margin(value) >= 0]


def _refuted_text(refuted, swept) -> str:
    unit = "m/s" if swept == "flow_speed" else "Hz"
    return ("between " + ", ".join(f"{a:.6g} and {b:.6g} {unit}" for a, b in refuted)
            + " a mode outside the tracked branches is unstable above; refined, it continues "
            f"no damped mode (MAC below {CONTINUITY_MAC:g} across the bracket): no crossing "
            "found there")


def _refined(kind, k, tracked, values, history, columns, labels, fixed, swept, tolerance,
             solve, boundary):
    """The StabilityBoundary of the crossing bracketed by the sweep's values k and k + 1,
    refined (module docstring); None where an untracked flutter bracket (``tracked`` False)
    refines to no continuation of a damped mode."""
    low, high = values[k], values[k + 1]
    width = tolerance if tolerance is not None else DEFAULT_RELATIVE_TOLERANCE * max(high, 1e-300)
    if width >= high - low:
        # unrefined, the bracket's upper end may hold more unstable branches than the one
        # that crosses first, and the mode named would be any of them
        raise InputError(f"tolerance={tolerance!r} is not below the width of the bracket "
                         f"[{low:.6g}, {high:.6g}] of the first crossing ({high - low:.6g}): "
                         "give a smaller tolerance")
    boundary = dict(boundary, tolerance=width)
    refinements = []
    reference = _reference(history[:k + 1], columns[:k + 1])
    if kind == "flutter":
        # past a coalescence the two merged branches share frequency and shape: the margin is
        # the largest over the modes of the branches still damped at the bracket's lower end,
        # whichever of the two the assignment gives the unstable root; for an untracked
        # bracket over the modes no branch takes as well
        damped = np.array([_flutter_margin(e) < 0 for e in reference[0]])

        def margin(end):
            return end[2][0]

        def end_at(point, state):
            # (point, state, (margin, its mode's column in state, its branch or None))
            column, _ = _match(reference, state)
            best = (-math.inf, None, None)
            for j in np.flatnonzero(damped & (column >= 0)):
                value = state[0][column[j]]
                if _complex(value) and _flutter_margin(value) > best[0]:
                    best = (_flutter_margin(value), column[j], int(j))
            if not tracked:  # (a branch's mode may come back within LOST_MAC inside)
                free = _untracked_margin(reference, state)
                if free[0] > best[0]:
                    best = (*free, None)
            return (point, state, best)

        def evaluate(point):
            end = end_at(point, solve(point))
            column = end[2][1]
            refinements.append((float(point), complex(np.nan, np.nan) if column is None
                                else complex(end[1][0][column])))
            return end

        ends = [end_at(low, history[k]), end_at(high, history[k + 1])]
    else:
        def margin(end):
            return _divergence_margin(end[1][0])

        def evaluate(point):
            state = solve(point)
            refinements.append((float(point), _divergence_margin(state[0])))
            return (point, state, None)

        ends = [(low, history[k], None), (high, history[k + 1], None)]

    crossing, unstable, damped_end = _illinois(ends, margin, evaluate, width)
    point, state, _ = crossing
    if kind == "flutter":
        # the mode that goes unstable, at the upper end (its margin non-negative) and followed
        # to the reported point
        _, column, branch = unstable[2]
        if branch is None and not _continues_damped(unstable[1], column, damped_end[1]):
            return None
        mode = _followed(unstable[1], column, state)
        if mode < 0:  # no mode of its shape at the reported point: the upper end reported
            point, state, mode = unstable[0], unstable[1], column
        frequency = abs(state[0][mode].imag) / (2 * math.pi)
        label = labels[branch] if branch is not None else \
            f"{state[2][mode]} (its label there; no tracked branch)"
    else:
        frequency = 0.0
        branch = _collapsing_branch(reference, unstable[1])
        label = labels[branch]
    at = {"speed": float(point), "rotor_speed_hz": fixed.get("rotor_speed_hz")} \
        if swept == "flow_speed" else {"speed": fixed["flow_speed"], "rotor_speed_hz": float(point)}
    return StabilityBoundary(found=True, reason="", frequency_hz=float(frequency), label=label,
                             refinements=refinements, branch=branch, **at, **boundary)


def _fixed_wing_solver(blade, aerodynamics, density, reference, solve_options):
    """symblade.aeroelastic_solve for a fixed wing swept in the flow speed, assembled once: the
    structure and its aerodynamic matrices at the ``reference`` speed [m/s], scaled to each
    speed (AeroelasticSystem.at_flow_speed: the aerodynamic matrices as rho U^2, rho U, rho)."""
    import inspect

    from .aeroelastic import aeroelastic_solve, aeroelastic_system, krylov_start

    options = dict(solve_options)
    n_modes = options.pop("n_modes",
                          inspect.signature(aeroelastic_solve).parameters["n_modes"].default)
    solver_options = options.pop("options", None)
    system = aeroelastic_system(blade, aerodynamics, 0.0, float(reference), density,
                                n_modes=n_modes, **options)

    previous = {}

    def solve(blade_, aerodynamics_, air_density, rotor_speed_hz, flow_speed, **_):
        # the Arnoldi process starts from the modes of the speed solved last
        result = system.at_flow_speed(flow_speed).modes(n_modes, solver_options,
                                                        start=previous.get("start"))
        if result.first_order_vectors is not None:
            previous["start"] = krylov_start(result.first_order_vectors)
        return result

    return solve


def _pick(eigenvalues, column):
    """The tracked branches' eigenvalues, NaN where a branch found no mode."""
    out = np.full(len(column), complex(np.nan, np.nan))
    valid = column >= 0
    out[valid] = eigenvalues[column[valid]]
    return out


def _reference(history, columns):
    """Per branch its eigenvalue and mode shape at the last speed where it had a mode."""
    n = len(columns[0])
    eigenvalues = np.empty(n, dtype=complex)
    shapes = np.empty((history[0][1].shape[0], n), dtype=complex)
    for j in range(n):
        for (values, vectors, _), column in zip(reversed(history), reversed(columns)):
            if column[j] >= 0:
                eigenvalues[j], shapes[:, j] = values[column[j]], vectors[:, column[j]]
                break
    return eigenvalues, shapes


def _match(reference, current):
    """The column of each reference branch among the current modes (-1 if none is left) and
    its MAC (module docstring: the cost of the assignment)."""
    ref_values, ref_shapes = reference
    values, shapes = current[0], current[1]
    mac = modal_assurance(ref_shapes, shapes)
    with np.errstate(invalid="ignore", divide="ignore"):
        distance = np.abs(ref_values[:, None] - values[None, :]) / \
            (np.abs(ref_values)[:, None] + np.abs(values)[None, :])
    cost = (1.0 - np.nan_to_num(mac)) + np.nan_to_num(distance, nan=1.0)
    rows, cols = linear_sum_assignment(cost)
    kept = mac[rows, cols] >= LOST_MAC
    rows, cols = rows[kept], cols[kept]
    column = np.full(len(ref_values), -1)
    column[rows] = cols
    matched = np.full(len(ref_values), np.nan)
    matched[rows] = mac[rows, cols]
    return column, matched


def _complex(eigenvalue) -> bool:
    return abs(eigenvalue.imag) > FREQUENCY_FLOOR * abs(eigenvalue)


def _flutter_brackets(eigenvalues, history, columns):
    """(k, tracked) in order: the intervals [k, k + 1] where a complex branch's real part goes
    from negative to non-negative (tracked), else where the modes that no branch takes
    (``_untracked_margin``: a branch's mode whose shape the step changed beyond LOST_MAC, or a
    mode new to the solved ones) go from all damped to one unstable (untracked)."""
    for k in range(len(eigenvalues) - 1):
        if any(not (np.isnan(a) or np.isnan(b)) and _complex(a) and _complex(b)
               and _flutter_margin(a) < 0 <= _flutter_margin(b)
               for a, b in zip(eigenvalues[k], eigenvalues[k + 1])):
            yield k, True
            continue
        reference = _reference(history[:k + 1], columns[:k + 1])
        if _untracked_margin(reference, history[k])[0] < 0 <= \
                _untracked_margin(reference, history[k + 1])[0]:
            yield k, False


def _untracked_margin(reference, state):
    """(margin, column): the largest flutter margin among the complex modes of ``state`` that
    the tracking's assignment (_match) gives no branch of ``reference``, and that mode's
    column; (-inf, None) where there is none."""
    column, _ = _match(reference, state)
    taken = set(column[column >= 0].tolist())
    best = (-math.inf, None)
    for m, value in enumerate(state[0]):
        if m not in taken and _complex(value) and _flutter_margin(value) > best[0]:
            best = (_flutter_margin(value), m)
    return best


def _continues_damped(state, column, lower) -> bool:
    """Whether mode ``column`` of ``state`` continues a damped mode of ``lower`` (a speed just
    below it): by the joint assignment of all of ``state``'s modes to ``lower``'s, at a MAC of
    at least CONTINUITY_MAC."""
    mapped, mac = _match(state[:2], lower)
    return bool(mapped[column] >= 0 and mac[column] >= CONTINUITY_MAC
                and _flutter_margin(lower[0][mapped[column]]) < 0)


def _flutter_margin(eigenvalue) -> float:
    """-zeta - NEUTRAL_DAMPING: non-negative for an unstable oscillation."""
    return float(eigenvalue.real / abs(eigenvalue)) - NEUTRAL_DAMPING


def _divergence_margin(eigenvalues) -> float:
    """d = max over the modes of Re(lambda) (real) or -|lambda| (complex) [1/s]."""
    return float(max(-abs(e) if _complex(e) else e.real for e in eigenvalues))


def _divergence_brackets(solved):
    """The first interval k ([k, k + 1]) where the divergence margin goes from negative to
    non-negative (one at most: past it the blade has diverged)."""
    margins = [_divergence_margin(e) for e in solved]
    for k in range(len(margins) - 1):
        if margins[k] < 0 <= margins[k + 1]:
            yield k
            return


def _no_crossing_reason(kind, values, swept, eigenvalues, history) -> str:
    unit = "m/s" if swept == "flow_speed" else "Hz"
    span = f"{values[0]:.6g} to {values[-1]:.6g} {unit}"
    if kind == "flutter":
        if _unstable_at_first(eigenvalues):
            return (f"no flutter crossing from {span}: already unstable at the first value, "
                    f"{values[0]:.6g} {unit} (a boundary below the range)")
        later = [f"{value:.6g}" for value, state in zip(values, history)
                 if any(_complex(e) and _flutter_margin(e) >= 0 for e in state[0])]
        if later:  # (_flutter_brackets found none of them following a damped mode)
            return (f"no flutter crossing from {span}: modes are unstable at "
                    f"{', '.join(later)} {unit}, but none continues a damped mode (each "
                    "continues one unstable below it or entered the solved modes unstable: "
                    "more n_modes would show where it crossed)")
        return f"no flutter crossing from {span}: every complex branch stays damped"
    if _divergence_margin(history[0][0]) >= 0:
        return (f"no divergence crossing from {span}: already diverged at the first value, "
                f"{values[0]:.6g} {unit} (a boundary below the range)")
    return f"no divergence crossing from {span}: no frequency reaches zero"


def _illinois(ends, margin, evaluate, width):
    """Shrink the bracket [a, b] (margin(a) < 0 <= margin(b)) to ``width`` by the Illinois
    method: (the crossing, one more solve inside the last bracket (_interpolated), or b where
    its margin is zero; b, the last bracket's end with the non-negative margin; a, its end
    with the negative one)."""
    ends = list(ends)
    values = [margin(ends[0]), margin(ends[1])]
    if values[1] == 0.0:
        return ends[1], ends[1], ends[0]
    kept = None
    for _ in range(MAX_REFINEMENTS):
        (a, b), (fa, fb) = ends, values
        if b[0] - a[0] <= width:
            return _interpolated(a, b, fa, fb, evaluate), b, a
        with np.errstate(invalid="ignore"):  # (-inf: no mode free for an untracked margin)
            point = (a[0] * fb - b[0] * fa) / (fb - fa)
        # keep the new point inside, off the ends: a secant sliding to one end is bisected
        # (as is the NaN of an infinite margin)
        lo, hi = a[0] + 0.05 * (b[0] - a[0]), b[0] - 0.05 * (b[0] - a[0])
        if not lo <= point <= hi:
            point = 0.5 * (a[0] + b[0])
        c = _inside(evaluate, point, a[0], b[0])
        kept = illinois_step(ends, values, c, margin(c), kept)
    raise NotConverged(f"stability boundary: the bracket [{ends[0][0]:.9g}, {ends[1][0]:.9g}] did "
                       f"not shrink to {width:.3g} in {MAX_REFINEMENTS} solves")


def _interpolated(a, b, fa, fb, evaluate):
    """The crossing inside a bracket already narrower than the tolerance: one more solve at the
    secant point, so that the reported frequency belongs to the reported speed."""
    if fb == 0.0:
        return b
    with np.errstate(invalid="ignore"):  # (an untracked margin is -inf where no mode is free)
        point = (a[0] * fb - b[0] * fa) / (fb - fa) if fb != fa else math.nan
    if not math.isfinite(point):
        point = 0.5 * (a[0] + b[0])
    return _inside(evaluate, min(max(point, a[0]), b[0]), a[0], b[0])


def _inside(evaluate, point, low, high):
    """evaluate(point) inside the bracket [low, high]; a solve that does not converge there is
    repeated once halfway to the bracket's middle (module docstring)."""
    try:
        return evaluate(point)
    except NotConverged as first:
        moved = 0.5 * (point + 0.5 * (low + high))
        try:
            return evaluate(moved)
        except NotConverged:
            raise NotConverged(
                f"stability boundary: the solves at {point:.9g} and {moved:.9g}, inside the "
                f"bracket [{low:.9g}, {high:.9g}] (width {high - low:.3g}), did not converge "
                f"({first}); the crossing is bracketed that far: ask for a tolerance above "
                f"{high - low:.3g}") from first


def _followed(state, column, other) -> int:
    """The column among ``other``'s modes of mode ``column`` of ``state`` (each state:
    eigenvalues, shapes as columns, labels), by the tracking's cost (_match); -1 if none shares
    LOST_MAC with it."""
    reference = (state[0][[column]], state[1][:, [column]])
    return int(_match(reference, other)[0][0])


def _collapsing_branch(reference, diverged) -> int:
    """The branch whose ``reference`` shape (per branch: eigenvalue, shape, below the crossing)
    is nearest (MAC) the mode of ``diverged`` (a state past it) with the largest divergence
    margin: the real eigenvalue through zero."""
    values, shapes = diverged[0], diverged[1]
    mode = int(np.argmax([-abs(e) if _complex(e) else e.real for e in values]))
    mac = modal_assurance(reference[1], shapes[:, [mode]])[:, 0]
    return int(np.nanargmax(mac))
