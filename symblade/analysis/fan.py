"""Fan (Campbell) diagrams: frequency branches tracked over rotor speed.

The matrices are polynomials in Omega (equation 3), so a sweep assembles the blade's matrices once.
Branches are tracked by the modal assurance criterion between consecutive speeds (mass-weighted,
complex modes) and an optimal assignment (scipy.optimize.linear_sum_assignment).  Where the best
assignment has a MAC below ``mac_threshold`` the speed step is halved, recursively, so a veering
zone is resolved rather than guessed: branches never swap silently.  Refined speeds are part of
the result.  With ``equilibrium="deformed"`` each speed is linearised about its own steady state
(symblade.analysis.deformed_modes), Newton's method warm-started from a neighbouring speed's
equilibrium; the MAC then weights with the deformed mass matrix.  Each branch is named by the label of its mode at the reference speed, the lowest
speed of the fan (``FanDiagram.label_speed_hz``): "1. Flap", "2. Lag", "1. Tors", "1. Long" as
in symblade.analysis.modes, the ordinal from the shape where unambiguous
(``FanDiagram.label_sources``).  The paper's Figs. 7-10 write the same branches "1.ZZ" (flap,
displacement along z), "1.YY" (lag, along y), "1.TT" (torsion), "1.XX" (elongation, along x):
``figure_label`` translates, for captions that quote the paper.
"""
from __future__ import annotations

import csv
import math
import numbers
import warnings
from concurrent.futures import Future
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import linear_sum_assignment

from ..errors import InputError, NotPositiveDefinite, SymbladeWarning
from ..fem import steady_state
from ..fem.blade import Blade
from ..linalg import threads as thread_budget
from ..linalg.gyroscopic import not_positive_definite_reason
from ..linalg.options import SolverOptions, resolve
from . import guards
from . import reduced_fan
from .modal import (DEFAULT_ORDER, ModalResult, _damping, check_arguments,
                    check_deformed_arguments, resolve_equilibrium, solve_matrices)
from .modes import COMPONENTS, kind_of
from .progress import progress_bar

FIGURE_LETTERS = {"flap": "ZZ", "lag": "YY", "torsion": "TT", "elongation": "XX"}
# Extra modes solved beyond the tracked ones, so that a branch can be followed when an
# untracked one passes below it.
SPARE_MODES = 4
FAN_METHODS = ("full", "reduced")
# The certified reduced basis accepts a speed when every mode's frequency bound is at most this
# fraction of its frequency: the agreement of the full sparse solve with the dense reference
# (docs/performance.md, item (c)), so that a reduced branch is as exact as a full one.
REDUCED_TOLERANCE = 1e-10


def figure_label(label: str) -> str:
    """'1. Flap' -> '1.ZZ': a symblade label in the notation of the paper's Figs. 7-10 (ZZ flap,
    YY lag, TT torsion, XX elongation)."""
    return f"{label.split('. ')[0]}.{FIGURE_LETTERS[kind_of(label)]}"


def modal_assurance(a: np.ndarray, b: np.ndarray, weight=None, weighted_a=None,
                    weighted_b=None) -> np.ndarray:
    """MAC_ij = |a_i^H W b_j|^2 / (a_i^H W a_i  b_j^H W b_j) for complex mode columns (W the
    identity if ``weight`` is None); ``weighted_a``, ``weighted_b``: W a, W b where the caller
    has them."""
    if weight is None:
        wa, wb = a, b
    else:
        wa = weight @ a if weighted_a is None else weighted_a
        wb = weight @ b if weighted_b is None else weighted_b
    cross = np.abs(a.conj().T @ wb) ** 2
    norm_a = np.real(np.einsum("ij,ij->j", a.conj(), wa))
    norm_b = np.real(np.einsum("ij,ij->j", b.conj(), wb))
    return cross / np.outer(norm_a, norm_b)


@dataclass
class FanDiagram:
    """Tracked branches: column j of ``frequencies_hz`` is branch ``labels[j]``, the label of
    its mode at the lowest speed of the fan (``label_speed_hz``), with ``label_sources[j]``
    ("shape" or "order", see symblade.analysis.modes).

    ``rotor_speeds_hz`` includes speeds inserted by the refinement (``requested`` marks the
    ones asked for); ``mac[k, j]`` is the MAC of branch j between speed k and k + 1, the
    evidence of the tracking (values near 1: unambiguous).  ``equilibrium_kind``: the state
    every speed is linearised about, "undeformed" or "deformed" (then each of ``results``
    carries its steady state as ``equilibrium``).
    """

    blade: Blade
    rotor_speeds_hz: np.ndarray
    frequencies_hz: np.ndarray
    labels: list
    mac: np.ndarray
    requested: np.ndarray
    participation: np.ndarray  # (speeds, branches, 4) shares flap, lag, torsion, elongation
    mac_threshold: float
    results: list = field(repr=False, default_factory=list)
    label_sources: list = field(default_factory=list)
    equilibrium_kind: str = "undeformed"
    # (speeds, branches): each branch's damping ratio (a fraction; symblade.ModalResult), zeros
    # for an undamped blade; frequencies_hz are then the damped frequencies
    damping_ratios: np.ndarray | None = None
    # how the speeds were solved: "full" (a full solve each) or "reduced" (the certified reduced
    # basis between full solves at ``anchor_speeds_hz``); ``frequency_bounds_hz`` (speeds,
    # branches): the certified bound on each reduced frequency's error [Hz], NaN at a speed
    # solved in full
    method: str = "full"
    # column of each branch in each of ``results``
    columns: list = field(default_factory=list, repr=False)
    anchor_speeds_hz: np.ndarray | None = None
    frequency_bounds_hz: np.ndarray | None = None

    def __post_init__(self):
        if self.damping_ratios is None:
            self.damping_ratios = np.zeros_like(np.asarray(self.frequencies_hz, dtype=float))

    @property
    def damped(self) -> bool:
        """Whether any branch has a damping ratio that is not zero."""
        return bool(np.any(self.damping_ratios != 0.0))

    @property
    def label_speed_hz(self) -> float:
        """The rotor speed [Hz] at which the branches are labelled: the lowest of the fan."""
        return float(self.rotor_speeds_hz[0])

    @property
    def minimum_mac(self) -> float:
        return float(self.mac.min()) if self.mac.size else 1.0

    def to_csv(self, path) -> None:
        """One row per (speed, branch): speed, branch, frequency, damping ratio, MAC to the next
        speed, shares, the equilibrium kind; numbers as ``repr`` writes them, which reads back
        exactly."""
        with open(path, "w", newline="") as handle:
            writer = csv.writer(handle)
            writer.writerow(["rotor_speed_hz", "branch", "frequency_hz", "damping_ratio",
                             "mac_to_next", "requested",
                             *(f"share_{c}" for c in COMPONENTS), "equilibrium_kind"])
            for k, speed in enumerate(self.rotor_speeds_hz):
                for j, label in enumerate(self.labels):
                    mac = self.mac[k, j] if k < len(self.mac) else ""
                    writer.writerow([repr(float(speed)), label,
                                     repr(float(self.frequencies_hz[k, j])),
                                     repr(float(self.damping_ratios[k, j])),
                                     mac if mac == "" else repr(float(mac)),
                                     bool(self.requested[k]),
                                     *(repr(float(s)) for s in self.participation[k, j]),
                                     self.equilibrium_kind])

    def plot(self, ax=None, per_rev=(1, 2, 3, 4, 5, 6), title=None):
        from ..reports.plots import plot_fan

        return plot_fan(self, ax=ax, per_rev=per_rev, title=title)


def fan_diagram(blade: Blade, rotor_speeds_hz, n_elements: int = 64, n_modes: int = 13,
                order: int = DEFAULT_ORDER, mac_threshold: float = 0.9, max_halvings: int = 6,
                progress=None, threads: int | None = None,
                options: SolverOptions | None = None,
                equilibrium: str | None = None, method: str = "full") -> FanDiagram:
    """Track the lowest ``n_modes`` branches of the blade over ``rotor_speeds_hz`` [Hz].

    ``mac_threshold``: the least acceptable MAC of an assignment between neighbouring speeds;
    below it the step is halved up to ``max_halvings`` times (a warning names the speed if the
    MAC is still below the threshold then).  ``progress``: show progress (a bar on a terminal,
    a line per speed elsewhere; default: only on a terminal).  ``threads``: the requested speeds
    are solved on this many threads (default ``options.threads``; the compiled solver releases
    the GIL; each solve is deterministic, so the result does not depend on the count); the
    tracking, and the solves of a halved step, follow on this one.  About the straight blade, a
    speed whose stiffness is not positive definite (a divergence) ends the fan at the speed
    before it, with a SymbladeWarning naming both (InputError when that leaves one speed).
    ``options``: the solvers' tolerances, limits and thread budget (symblade.SolverOptions), for
    every speed.

    ``equilibrium``: the state each speed is linearised about, as in symblade.solve (None:
    "undeformed" for a straight blade, "deformed" for one with a reference axis).
    "undeformed": the straight pre-stressed blade, its matrices assembled once (polynomials in
    Omega).  "deformed": each speed's own steady state (the statics model built once); Newton's
    method starts from the secant extrapolation in Omega^2 of the two previous requested speeds'
    equilibria (from the previous one's alone at the second speed; the load steps, should it
    fail, from the previous equilibrium), a speed inserted by the refinement from the nearer of
    the two it halves (the lower on a tie), so the result does not depend on ``threads``
    either; with several threads the steady states follow one another
    while the eigen-solves of solved ones run beside them.  The MAC between two speeds then
    weights with the deformed mass matrix of the lower one (the mode vectors are the nodal
    values (x, c) of the one mesh at every speed); ``order`` does not apply (symblade.solve).

    ``method``: "full" (the default) solves every speed; "reduced" solves in full only at anchor
    speeds (the ends and the middle to start with) and every other speed on the span of its
    neighbouring anchors' modes, each certified by its residual on the full system, a rigorous
    frequency bound and a count of the frequencies below (symblade.linalg.reduced_basis,
    docs/campbell.md); where a bound exceeds REDUCED_TOLERANCE of its frequency an anchor is
    added and the interval solved again (``FanDiagram.anchor_speeds_hz``,
    ``frequency_bounds_hz``); the speeds of an interval run on the ``threads``.  The reduced path carries the
    undamped, undeformed blade with a clamped root; damping, the deformed state and a root with
    springs or hinges are solved in full, with a SymbladeWarning saying why.  "full" stays the
    default because on the paper's fan (64 elements, 17 modes) a reduced speed, whose projected
    problem has 51 to 93 basis vectors (fewer do not certify 17 modes to REDUCED_TOLERANCE),
    costs about 80 % of a full Lanczos solve (docs/performance.md, items (n), (n')).
    """
    options = resolve(options)
    if threads is None:
        threads = options.threads
    check_arguments(blade, 0.0, n_elements, n_modes, order, "auto", True)
    deformed = resolve_equilibrium(blade, equilibrium) == "deformed"
    try:
        speeds = np.asarray(rotor_speeds_hz, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"rotor_speeds_hz must be numbers [Hz], got {rotor_speeds_hz!r}") from None
    except OverflowError:  # an integer past the range of double precision
        speeds = np.array([math.inf, math.inf])
    if speeds.ndim != 1 or speeds.size < 2 or not np.all(np.isfinite(speeds)):
        raise InputError(f"rotor_speeds_hz must be at least two finite speeds, got {rotor_speeds_hz!r}")
    if np.any(np.diff(speeds) <= 0):
        raise InputError("rotor_speeds_hz must be strictly increasing")
    if isinstance(mac_threshold, bool) or not isinstance(mac_threshold, numbers.Real) or \
            not 0 < mac_threshold < 1:
        raise InputError(f"mac_threshold must be a number in (0, 1), got {mac_threshold!r}")
    if isinstance(max_halvings, bool) or not isinstance(max_halvings, numbers.Integral) or \
            max_halvings < 0:
        raise InputError(f"max_halvings must be a non-negative integer, got {max_halvings!r}")
    if isinstance(threads, bool) or not isinstance(threads, (int, np.integer)) or threads < 1:
        raise InputError(f"threads must be a positive integer, got {threads!r}")
    if not isinstance(method, str) or method not in FAN_METHODS:
        raise InputError(f"method must be one of {', '.join(FAN_METHODS)}, got {method!r}")
    n_solve = check_fan_size(blade, speeds.size, n_elements, n_modes, order, deformed)
    guards.check_speed(float(np.max(np.abs(speeds))))
    pool = thread_budget.executor(threads) if threads > 1 else None
    reduced = None
    try:
        if deformed:
            solve_at, weight_of = _deformed_solves(blade, speeds, n_elements, n_solve, options,
                                                   pool)
        else:
            solve_at, weight_of, reduced = _undeformed_solves(
                blade, speeds, n_elements, n_solve, order, options, pool, method)
        fan = _track(blade, speeds, solve_at, weight_of, n_modes, mac_threshold, max_halvings,
                     progress)
    finally:
        if pool is not None:  # after an error: drop the solves not yet started
            pool.shutdown(cancel_futures=True)
    fan.equilibrium_kind = "deformed" if deformed else "undeformed"
    if deformed and method == "reduced":
        warnings.warn("fan diagram: the reduced basis carries the undeformed blade only; the "
                      "deformed state is solved in full at every speed", SymbladeWarning,
                      stacklevel=2)
    if not deformed and reduced is not None:
        fan.method = "reduced"
        fan.anchor_speeds_hz = np.array(sorted(reduced.anchors))
        fan.frequency_bounds_hz = np.array([
            reduced.bounds[float(s)][columns] if float(s) in reduced.bounds else
            np.full(len(columns), np.nan) for s, columns in zip(fan.rotor_speeds_hz,
                                                                fan.columns)])
    return fan


def check_fan_size(blade: Blade, n_speeds: int, n_elements: int, n_modes: int, order: int,
                   deformed: bool) -> int:
    """The modes solved at each speed (``n_modes`` and SPARE_MODES), once the mesh holds them
    and a speed's solve and the fan's ``n_speeds`` results fit the memory limit
    (symblade.analysis.guards); an InputError otherwise, before anything is solved."""
    if deformed:
        n_free = check_deformed_arguments(blade, n_elements, n_modes)
    else:
        n_free = guards.check_mode_count(blade, n_elements, n_modes, order)
    n_solve = min(n_modes + SPARE_MODES, n_free)
    if not deformed:
        guards.check_resources(blade, n_elements, n_solve, order, "auto")
    guards.check_fan_resources(n_speeds, n_free, n_solve)
    return n_solve


def _undeformed_solves(blade, speeds, n_elements, n_solve, order, options, pool, method):
    """(solve_at(speed) -> ModalResult, weight_of(result) -> the MAC's mass matrix, the
    ReducedSolves or None) about the straight blade: the matrices assembled once (per speed
    where root springs make the root's steady state depend on it); the requested speeds on the
    pool, if any, unless the reduced basis solves them (``method``, see fan_diagram)."""
    per_speed = any(0.0 < getattr(blade.root, name) < math.inf
                    for name in steady_state.DIRECTIONS)
    # free hinges keep their angles at every speed: the fan's fastest speed gives them
    matrices = None if per_speed else guards.checked_assemble(
        steady_state.steady_blade(blade, float(np.max(np.abs(speeds)))), n_elements, order)

    def solve_one(speed) -> ModalResult:
        at_speed = matrices if matrices is not None else guards.checked_assemble(
            steady_state.steady_blade(blade, float(speed)), n_elements, order)
        return solve_matrices(at_speed, blade, float(speed), n_solve, options=options,
                              indefinite="raise")

    # the MAC's weight: the mass matrix, which the hinge angles leave as it is (they turn the
    # blade and move its section points together)
    mass = (matrices if matrices is not None else guards.checked_assemble(
        steady_state.steady_blade(blade, 0.0), n_elements, order)).mass()
    if method == "reduced":
        reason = reduced_fan.reduced_reason(
            blade, matrices, matrices is not None and _damping(
                matrices, blade, 2.0 * math.pi * float(np.max(np.abs(speeds)))) is not None)
        if reason is None:
            reduced = reduced_fan.ReducedSolves(blade, matrices, speeds, n_solve, options,
                                                REDUCED_TOLERANCE, solve_one, pool)
            return reduced, lambda result: mass, reduced
        warnings.warn(f"fan diagram: every speed is solved in full: {reason}", SymbladeWarning,
                      stacklevel=4)

    # the requested speeds in order, on threads > 1: the tracking waits for each in turn
    requested = {speed: pool.submit(solve_one, speed) for speed in speeds} if pool else {}
    solved = {}  # on this thread: the halved steps' speeds, and all with threads=1

    def solve_at(speed) -> ModalResult:
        if speed in requested:
            return requested[speed].result()
        if speed not in solved:
            solved[speed] = solve_one(speed)
        return solved[speed]

    return solve_at, lambda result: mass, None


def _deformed_solves(blade, speeds, n_elements, n_solve, options, pool):
    """(solve_at, weight_of) as _undeformed_solves, about each speed's steady state
    (fan_diagram: the warm starts).  On a pool, the task of a requested speed waits for the
    previous one's equilibrium (a Future set as soon as it is found), not for its modes."""
    from . import deformed_modes

    model = deformed_modes.modal_model(blade, n_elements)
    masses = {}  # speed -> the deformed mass matrix, the MAC's weight

    def steady_state(speed, initial, before=None):
        return deformed_modes.system_matrices(blade, float(speed), n_elements, initial=initial,
                                              model=model, before=before)

    def modes_about(speed, system) -> ModalResult:
        masses[float(speed)] = system[0]
        return deformed_modes.modal_result(blade, float(speed), n_solve, "auto", system, options)

    def chained(speed, previous: Future | None, before: Future | None,
                found: Future) -> ModalResult:
        try:  # the next speed's task waits for ``found``: it must be set, whatever happens
            system = steady_state(speed, None if previous is None else previous.result(),
                                  None if before is None else before.result())
        except BaseException as error:
            found.set_exception(error)
            raise
        found.set_result(system[3])
        return modes_about(speed, system)

    requested = {}
    if pool is not None:
        previous = before = None
        for speed in speeds:
            found = Future()
            requested[speed] = pool.submit(chained, speed, previous, before, found)
            previous, before = found, previous
    requested_speeds = list(speeds)
    solved = {}

    def starts_of(speed):
        """The warm starts (initial, before): the previous two requested speeds' equilibria
        (None where there are none), for an inserted speed the nearer (the lower on a tie) of
        the solved speeds it lies between alone."""
        if speed in requested_speeds:
            k = requested_speeds.index(speed)
            return tuple(solve_at(requested_speeds[k - j]).equilibrium if k >= j else None
                         for j in (1, 2))
        known = solved.keys() | set(requested_speeds)
        lower = max(s for s in known if s < speed)
        upper = min(s for s in known if s > speed)
        nearest = lower if speed - lower <= upper - speed else upper
        return solve_at(nearest).equilibrium, None

    def solve_at(speed) -> ModalResult:
        if speed in requested:
            return requested[speed].result()
        if speed not in solved:
            solved[speed] = modes_about(speed, steady_state(speed, *starts_of(speed)))
        return solved[speed]

    return solve_at, lambda result: masses[float(result.rotor_speed_hz)]


def _track(blade, speeds, solve_at, weight_of, n_modes, mac_threshold, max_halvings,
           progress) -> FanDiagram:
    """Follow the branches from speed to speed, halving a step where the MAC is too low; the
    MAC between two results weights with ``weight_of`` the lower speed's."""

    weighted = {}  # id of a result -> (the result, its weight, W times its vectors)

    def weighted_vectors(result, weight):
        kept = weighted.get(id(result))
        if kept is None or kept[0] is not result or kept[1] is not weight:
            kept = weighted[id(result)] = (result, weight, weight @ result.vectors)
            if len(weighted) > 3:  # the tracking goes on from the latest results
                del weighted[next(iter(weighted))]
        return kept[2]

    def match(previous: ModalResult, current: ModalResult, tracked: np.ndarray):
        # the current vectors weighted with the MAC's weight of the previous speed are the next
        # step's previous ones where the weight is the same (undeformed: the one mass matrix)
        weight = weight_of(previous)
        mac = modal_assurance(previous.vectors[:, tracked], current.vectors, weight,
                              weighted_vectors(previous, weight)[:, tracked],
                              weighted_vectors(current, weight))
        rows, cols = linear_sum_assignment(-mac)
        order_ = np.argsort(rows)
        return cols[order_], mac[rows[order_], cols[order_]]

    bar = progress_bar(len(speeds), "fan diagram", progress, unit="speed")  # the requested ones
    try:  # (the bar is closed however the tracking ends)
        try:
            first = solve_at(speeds[0])
        except NotPositiveDefinite as error:
            raise InputError(f"the blade is past a divergence at the lowest rotor speed, "
                             f"{speeds[0]:.6g} Hz: {not_positive_definite_reason(error)}") from None
        bar.update(1)
        tracked = np.arange(n_modes)  # column of each branch in the current result
        history = [(speeds[0], first, tracked.copy(), True)]
        macs = []
        for target in speeds[1:]:
            stack = [(target, 0)]
            while stack:
                speed, depth = stack[-1]
                previous_speed, previous, previous_tracked, _ = history[-1]
                try:
                    current = solve_at(speed)
                except NotPositiveDefinite:
                    # past a divergence the modes are no vibration about a stable state: say
                    # so and stop, rather than following the branches on the general solver
                    warnings.warn(f"fan diagram: the stiffness is not positive definite at "
                                  f"{speed:.6g} Hz (a divergence between {previous_speed:.6g} and "
                                  f"{speed:.6g} Hz): the fan stops at {previous_speed:.6g} Hz",
                                  SymbladeWarning, stacklevel=3)
                    stack = None
                    break
                columns, mac = match(previous, current, previous_tracked)
                if mac.min() < mac_threshold and depth < max_halvings:
                    stack.append((0.5 * (previous_speed + speed), depth + 1))
                    continue
                if mac.min() < mac_threshold:
                    warnings.warn(f"fan diagram: branch tracking uncertain between "
                                  f"{previous_speed:.6g} and {speed:.6g} Hz (MAC "
                                  f"{mac.min():.3f} < {mac_threshold})",
                                  SymbladeWarning, stacklevel=3)
                stack.pop()
                history.append((speed, current, columns, speed == target))
                macs.append(mac)
            if stack is None:
                break
            bar.update(1)
    finally:
        bar.close()
    if len(history) < 2:
        raise InputError(f"the blade diverges between the first two rotor speeds, "
                         f"{speeds[0]:.6g} and {speeds[1]:.6g} Hz: no fan to track")

    rotor_speeds = np.array([h[0] for h in history])
    frequencies = np.array([h[1].frequencies_hz[h[2]] for h in history])
    shares = np.array([h[1].participation[h[2]] for h in history])
    ratios = np.array([h[1].damping_ratios[h[2]] for h in history])
    return FanDiagram(blade=blade, rotor_speeds_hz=rotor_speeds, frequencies_hz=frequencies,
                      damping_ratios=ratios,
                      labels=list(first.labels[:n_modes]), mac=np.array(macs),
                      requested=np.array([h[3] for h in history]), participation=shares,
                      mac_threshold=mac_threshold, results=[h[1] for h in history],
                      label_sources=list(first.label_sources[:n_modes]),
                      columns=[h[2] for h in history])
