"""symblade benchmarks: ``python benchmarks/run.py`` (not part of the test suite; several minutes).

Every number printed and written to docs/performance.md is measured in this run; each item is
compared with a baseline measured in the same run: pybmodes (a Python BModes-like code, optional:
``pip install -e ".[bench]"``), a dense ``scipy.linalg.eig`` of the same state-space pencil, or
symblade itself at another size.  Options: ``--quick`` (fewer repeats, for trying the script),
``--out PATH`` (default docs/performance.md beside this folder), ``--items NAME ...`` (run only
these items, see ``--help``; the report is then written only with an explicit ``--out``).
"""
from __future__ import annotations

import os
import sys

BLAS_ENV = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def _blas_threads_from_argv(argv) -> str:
    for k, arg in enumerate(argv):
        if arg == "--blas-threads" and k + 1 < len(argv):
            return argv[k + 1]
        if arg.startswith("--blas-threads="):
            return arg.split("=", 1)[1]
    return "1"


# Must happen before numpy is imported; subprocesses inherit it.  symblade's solves are chains of
# small BLAS-2 operations (Lanczos reorthogonalisation, band solves) that gain little from BLAS threads and, on a
# machine whose cores are busy with other work, can lose a large factor to BLAS threads waiting
# on each other; item (a') measures both settings in the same run.  ``--blas-threads default``
# leaves the environment as it is.
BLAS_THREADS = _blas_threads_from_argv(sys.argv[1:])
if BLAS_THREADS != "default":
    for _name in BLAS_ENV:
        os.environ[_name] = BLAS_THREADS

# A benchmark times compiled kernels: a solve on a cold kernel cache compiles them in this
# process (the first, untimed call of every item) instead of running uncompiled while a background
# process compiles them, which would time the Python stand-ins.
os.environ.setdefault("SYMBLADE_BACKGROUND_COMPILE", "0")

import argparse  # noqa: E402
import cProfile
import dataclasses
import json
import datetime
import logging
import math
import pathlib
import platform
import pstats
import shutil
import statistics
import subprocess
import tempfile
import time
import warnings

import numpy as np
import scipy
import scipy.linalg as sla

import symblade
from symblade.analysis.fan import fan_diagram
from symblade.analysis.modal import system_matrices
from symblade.fem.assembly import assemble
from symblade.fem.blade import PRINCETON, RECTANGLE_SHEAR_COEFFICIENT
from symblade.fem.stiffness import deformation_solver
from symblade.linalg.gyroscopic import solve_gyroscopic
from symblade.linalg.threads import THREADS

ROOT = pathlib.Path(__file__).resolve().parent.parent
BLADE_CASE = "IV"
SPEED_HZ = 6.0
N_ELEMENTS = 64
N_MODES = 18
FAN_SPEEDS = np.linspace(0.0, 7.0, 71)
FAN_MODES = 13
SCALING_SIZES = (256, 1024, 4096, 16384)
TEN_THOUSAND = 10000
PEAK_MEMORY_ELEMENTS = 16384
GIB = 1024**3


def timed(function, repeats: int, warmup: int = 1):
    """(median, all times) of ``repeats`` calls after ``warmup`` untimed ones; last result too."""
    result = None
    for _ in range(warmup):
        result = function()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        result = function()
        times.append(time.perf_counter() - start)
    return statistics.median(times), times, result


def timed_interleaved(first, second, repeats: int, warmup: int = 1):
    """Like timed() for two functions, calls alternating, so that a change of the machine's load
    during the measurement affects both alike."""
    for _ in range(warmup):
        first(), second()
    times_a, times_b, result_a, result_b = [], [], None, None
    for _ in range(repeats):
        start = time.perf_counter()
        result_a = first()
        times_a.append(time.perf_counter() - start)
        start = time.perf_counter()
        result_b = second()
        times_b.append(time.perf_counter() - start)
    return ((statistics.median(times_a), times_a, result_a),
            (statistics.median(times_b), times_b, result_b))


def afresh(function):
    """``function`` with the kept steady states and their mass matrices dropped before each call
    (symblade.fem.statics.EQUILIBRIA, symblade.analysis.deformed_modes.INERTIA): Newton's
    method runs every time, as on a first solve."""
    from symblade.analysis import deformed_modes
    from symblade.fem import statics as fem_statics

    def call():
        fem_statics.EQUILIBRIA.clear()
        deformed_modes.INERTIA.clear()
        return function()

    return call


def load_average() -> str:
    return " ".join(f"{x:.2f}" for x in os.getloadavg())


def fmt_time(seconds) -> str:
    if seconds is None or not math.isfinite(seconds):
        return "n/a"
    if seconds < 1e-3:
        return f"{seconds * 1e6:.0f} us"
    if seconds < 1.0:
        return f"{seconds * 1e3:.1f} ms"
    return f"{seconds:.2f} s"


def say(text=""):
    print(text, flush=True)


# --------------------------------------------------------------------------------------------
# pybmodes: the same uniform blade written as a BModes deck (.bmi + section table)

BMI_TEMPLATE = """==========================   Main Input File   ==========================
{title}

--------- General parameters ---------------------------------------------------------------------
false     Echo        Echo input file contents to *.echo file if true.
1         beam_type   1: blade, 2: tower (-)
{rpm!r}   rot_rpm:    rotor speed (rpm)
1.0       rpm_mult:   rotor speed multiplicative factor (-)
{radius!r}    radius:     blade tip radius measured along blade axis (m)
0.0       hub_rad:    hub radius (m)
0.        precone:    built-in precone angle (deg)
0.        bl_thp:     blade pitch setting (deg)
1         hub_conn:   1 = cantilevered root
20        modepr:     number of modes to be printed (-)
t         TabDelim    (true: tab-delimited output tables)
f         mid_node_tw  (false: no mid-node twist outputs)

--------- Blade-tip or tower-top mass properties --------------------------------------------
0.        tip_mass    blade-tip mass (kg)
0.        cm_loc      tip-mass c.m. transverse offset (m)
0.        cm_axial    tip-mass c.m. axial offset (m)
0.        ixx_tip     (kg-m^2)
0.        iyy_tip     (kg-m^2)
0.        izz_tip     (kg-m^2)
0.        ixy_tip     (kg-m^2)
0.        izx_tip     (kg-m^2)
0.        iyz_tip     (kg-m^2)

--------- Distributed-property identifiers --------------------------------------------------------
1         id_mat:     material_type [1: isotropic]
'sec_props.dat' sec_props_file   name of beam section properties file (-)

Property scaling factors..............................
1.0       sec_mass_mult:   mass density multiplier (-)
1.0       flp_iner_mult:   blade flap inertia multiplier (-)
1.0       lag_iner_mult:   blade lag inertia multiplier (-)
1.0       flp_stff_mult:   blade flap bending stiffness multiplier (-)
1.0       edge_stff_mult:  blade lag bending stiffness multiplier (-)
1.0       tor_stff_mult:   torsion stiffness multiplier (-)
1.0       axial_stff_mult: axial stiffness multiplier (-)
1.0       cg_offst_mult:   cg offset multiplier (-)
1.0       sc_offst_mult:   shear center multiplier (-)
1.0       tc_offst_mult:   tension center multiplier (-)

--------- Finite element discretization --------------------------------------------------
{n_elements}        nselt:     number of beam elements (-)
Distance of element boundary nodes from blade root (normalized wrt blade length), el_loc()
{el_loc}

END of Main Input File Data *********************************************************************
"""

PYBMODES_MAPPING = (
    "BModes' section has chordwise offsets only: cg_offst, sc_offst, tc_offst = the eta "
    "components of M, S, N (the flapwise zeta components are left out); str_tw = tw_iner = the "
    "pitch; its element takes the rotary inertias and bending stiffness about the reference "
    "axis, so flp_iner = I_flap(M) + m zeta_M^2, edge_iner = I_lag(M) + m eta_M^2 and "
    "edge_stff = EI_lag + EA (eta_N - eta_S)^2 (without that shift its stiffness matrix is "
    "indefinite for this section and it returns zeros).  No Coriolis terms in pybmodes.")


def write_pybmodes_deck(blade: symblade.Blade, rpm: float, n_elements: int, folder: pathlib.Path):
    s = blade.section
    m = s.mass_per_length
    eta_m, zeta_m = s.center_of_gravity
    row = [s.pitch_deg, s.pitch_deg, m, s.mass_inertia_flap + m * zeta_m**2,
           s.mass_inertia_lag + m * eta_m**2, s.EI_flap,
           s.EI_lag + s.EA * (s.neutral_axis[0] - s.shear_center[0]) ** 2, s.GJ, s.EA,
           eta_m, s.shear_center[0], s.neutral_axis[0]]
    lines = ["uniform blade from symblade", "2   n_secs", "",
             "sec_loc str_tw tw_iner mass_den flp_iner edge_iner flp_stff edge_stff tor_stff "
             "axial_stff cg_offst sc_offst tc_offst",
             "(-) (deg) (deg) (kg/m) (kg-m) (kg-m) (Nm^2) (Nm^2) (Nm^2) (N) (m) (m) (m)"]
    lines += [" ".join(repr(float(v)) for v in (loc, *row)) for loc in (0.0, 1.0)]
    (folder / "sec_props.dat").write_text("\n".join(lines) + "\n")
    el_loc = " ".join(f"{x:.12g}" for x in np.linspace(0.0, 1.0, n_elements + 1))
    path = folder / "blade.bmi"
    path.write_text(BMI_TEMPLATE.format(title="uniform blade from symblade", rpm=float(rpm),
                                        radius=float(blade.length), n_elements=n_elements,
                                        el_loc=el_loc))
    return path


def pybmodes_model(blade, rpm, n_elements, folder):
    from pybmodes.models import RotatingBlade

    return RotatingBlade(write_pybmodes_deck(blade, rpm, n_elements, folder))


# --------------------------------------------------------------------------------------------


def machine_info() -> dict:
    cpu = "unknown"
    try:
        for line in pathlib.Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    import numba

    try:
        usable = len(os.sched_getaffinity(0))
    except AttributeError:
        usable = os.cpu_count()
    info = {"date": datetime.datetime.now().astimezone().isoformat(timespec="seconds"),
            "cpu": cpu, "cores": f"{os.cpu_count()} (usable by this process: {usable})",
            "platform": platform.platform(), "python": platform.python_version(),
            "numpy": np.__version__, "scipy": scipy.__version__, "numba": numba.__version__,
            "symblade threads (block kernels, symblade.linalg.threads)": str(THREADS),
            "BLAS threads": (f"{BLAS_THREADS} ({', '.join(BLAS_ENV)} set by the script)"
                             if BLAS_THREADS != "default" else "the library's default"),
            "load average (1, 5, 15 min) at start": load_average()}
    try:
        import pybmodes

        info["pybmodes"] = pybmodes.__version__
    except Exception as error:  # noqa: BLE001
        info["pybmodes"] = f"not available ({type(error).__name__}: {error})"
    return info


def profile_rows(function, wanted, repeats: int) -> list:
    """(title, calls, seconds) per call of ``function`` for the (file, function, title) of
    ``wanted`` (cProfile, cumulative)."""
    profiler = cProfile.Profile()
    profiler.enable()
    for _ in range(repeats):
        function()
    profiler.disable()
    stats = pstats.Stats(profiler).stats
    rows = []
    for file_part, name_wanted, title in wanted:
        for (file, _, name), (_, calls, _, cumulative, _) in stats.items():
            if file.endswith(file_part) and name == name_wanted:
                rows.append((title, calls / repeats, cumulative / repeats))
                break
    return rows


def profile_one_solve(blade, repeats: int) -> list:
    """Where the time of a 64-element solve goes (cProfile over ``repeats`` solves)."""
    wanted = [("modal.py", "solve", "symblade.solve (total)"),
              ("guards.py", "checked_assemble",
               "assembly (kept by value: warm, a digest of the blade)"),
              ("gyroscopic.py", "solve_sparse", "gyroscopic.solve_sparse"),
              ("assembly.py", "deformation_factors", "  K in deformation coordinates (deformation.factor)"),
              ("gyroscopic.py", "_band_cholesky", "  band Cholesky of M (kept with the matrices)"),
              ("lanczos.py", "lanczos_steps",
               "  Lanczos steps (Numba: K solves, band products, reorthogonalisation)"),
              ("lanczos.py", "_may_have_converged",
               "  convergence screens (the highest wanted pair: bisection, Rayleigh quotients)"),
              ("lanczos.py", "_largest_eigenpairs",
               "  projected problem (compiled pairs; the SVD where values are close)"),
              ("gyroscopic.py", "frequencies_below",
               "  count of the frequencies below the highest found (Sylvester's inertia)"),
              ("modes.py", "participation", "modes.participation (energy shares)"),
              ("modes.py", "label_modes", "modes.label_modes (labels from the shapes)")]
    return profile_rows(lambda: symblade.solve(blade, SPEED_HZ, N_ELEMENTS, N_MODES), wanted,
                        repeats)


def lanczos_floor(blade) -> dict:
    """What the Lanczos run of one (a) solve costs at least: its operator applications (counted)
    times the measured cost of the kernels one application needs (a solve with K, the pass of
    three band products, a reorthogonalisation against a basis of half the final size)."""
    from symblade.fem import deformation
    from symblade.linalg import banded, lanczos

    built = []
    original = lanczos.lanczos_steps

    def counting(*arguments):
        result = original(*arguments)
        built.append(result - arguments[-2])  # vectors added by this call
        return result

    lanczos.lanczos_steps = counting
    try:
        symblade.solve(blade, SPEED_HZ, N_ELEMENTS, N_MODES)
    finally:
        lanczos.lanczos_steps = original
    matrices = assemble(blade, N_ELEMENTS)
    mass, gyroscopic, _ = system_matrices(matrices, SPEED_HZ)
    factors = matrices.deformation_factors(2 * math.pi * SPEED_HZ)
    mass_factor, _ = banded.cholesky_upper(mass.upper)
    n, steps = mass.shape[0], sum(built)
    x, out = np.random.default_rng(0).standard_normal(n), np.empty(n)
    basis = np.random.default_rng(1).standard_normal((steps // 2, n))

    def kernel_time(function, *arguments, repeats=2000):
        function(*arguments)
        start = time.perf_counter()
        for _ in range(repeats):
            function(*arguments)
        return (time.perf_counter() - start) / repeats

    solve_time = kernel_time(deformation.solve, *factors, x, out)
    product_time = kernel_time(lanczos._apply, lanczos.by_diagonals(mass_factor),
                               lanczos.by_diagonals(gyroscopic.upper), x, x.copy(), out,
                               np.empty(n))
    # one classical Gram-Schmidt pass over the (p, z) pair: two inner products, two updates
    coefficients = basis @ x
    orthogonalise_time = 2 * (kernel_time(np.dot, basis, x) + kernel_time(np.dot, basis.T, coefficients))
    step = solve_time + product_time + orthogonalise_time
    return {"steps": steps, "runs": len(built), "solve": solve_time, "products": product_time,
            "orthogonalise": orthogonalise_time, "step": step, "floor": steps * step}


def run_subprocess_timed(code: str):
    start = time.perf_counter()
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT)
    return time.perf_counter() - start, done


@dataclasses.dataclass
class Run:
    """What the items of one benchmark run share: the options, the blade, the report's rows
    (item, symblade, baseline name, baseline, ratio text, target, met) and notes, and whether
    pybmodes is there (found out by item (a))."""
    args: argparse.Namespace
    repeats: int
    blade: symblade.Blade
    rows: list = dataclasses.field(default_factory=list)
    notes: list = dataclasses.field(default_factory=list)
    pybmodes_available: bool = False
    pybmodes_reason: str = "not tried"


def bench_one_solve(run: Run):
    """(a) one solve against pybmodes, and the Lanczos kernels' floor (a'')."""
    blade, repeats, rows, notes = run.blade, run.repeats, run.rows, run.notes
    say(f"\n(a) symblade.solve(princeton_blade('{BLADE_CASE}'), {SPEED_HZ}, {N_ELEMENTS}, "
        f"{N_MODES}), warm, median of {repeats}")
    def solve_once():
        return symblade.solve(blade, SPEED_HZ, N_ELEMENTS, N_MODES)

    pyb_available, pyb_reason = True, ""
    t_pyb = t_pyb_checked = None
    try:
        import pybmodes  # noqa: F401
    except Exception as error:  # noqa: BLE001
        pyb_available, pyb_reason = False, f"{type(error).__name__}: {error}"
    t_solve = None
    if pyb_available:
        try:
            with tempfile.TemporaryDirectory() as folder, warnings.catch_warnings():
                warnings.simplefilter("ignore")
                model = pybmodes_model(blade, SPEED_HZ * 60.0, N_ELEMENTS, pathlib.Path(folder))
                (t_solve, times, result), (t_pyb, ptimes, pres) = timed_interleaved(
                    solve_once, lambda: model.run(n_modes=N_MODES, check_model=False), repeats)
                say(f"    symblade: {fmt_time(t_solve)} (min {fmt_time(min(times))}, "
                    f"max {fmt_time(max(times))})")
                t_pyb_checked, _, _ = timed(lambda: model.run(n_modes=N_MODES), max(3, repeats // 3))
                path = pres.diagnostics.path if pres.diagnostics is not None else "?"
                # the same deck for case I (no offsets, no pitch): where both models coincide
                model_i = pybmodes_model(symblade.princeton_blade("I"), SPEED_HZ * 60.0, N_ELEMENTS,
                                         pathlib.Path(folder))
                freq_i = model_i.run(n_modes=8, check_model=False).frequencies[:8]
            own_i = symblade.solve(symblade.princeton_blade("I"), SPEED_HZ, N_ELEMENTS, 8)
            say(f"    pybmodes RotatingBlade.run(n_modes={N_MODES}, check_model=False): "
                f"{fmt_time(t_pyb)} (min {fmt_time(min(ptimes))}; solver path {path}); "
                f"with its default pre-solve checks: {fmt_time(t_pyb_checked)}")
            say(f"    time ratio pybmodes / symblade: {t_pyb / t_solve:.2f} "
                f"(against pybmodes with checks: {t_pyb_checked / t_solve:.2f})")
            say("    NOTE: pybmodes leaves out the Coriolis terms (real symmetric K - w^2 M "
                "problem); symblade solves the gyroscopic one.  Mapping of the section: "
                + PYBMODES_MAPPING)
            say(f"    frequencies [Hz], case {BLADE_CASE}  symblade: "
                f"{np.array2string(result.frequencies_hz[:6], precision=3)}")
            say(f"                             pybmodes: "
                f"{np.array2string(np.asarray(pres.frequencies[:6]), precision=3)}")
            say(f"    frequencies [Hz], case I (no offsets) symblade: "
                f"{np.array2string(own_i.frequencies_hz, precision=4)}")
            say(f"                                        pybmodes: "
                f"{np.array2string(np.asarray(freq_i), precision=4)}")
            rel_i = np.asarray(freq_i) / own_i.frequencies_hz - 1.0
            per_mode = ", ".join(f"{label} {d:+.2%}" for label, d in zip(own_i.labels, rel_i))
            notes.append(f"pybmodes model check, case I (no offsets, no pitch) at {SPEED_HZ} Hz, "
                         f"64 elements: the lowest 8 frequencies agree to "
                         f"{np.max(np.abs(rel_i)):.2%} (pybmodes / symblade - 1 per mode: "
                         f"{per_mode}; pybmodes has no Coriolis coupling of lag and elongation).  "
                         "For case IV the models differ (see the mapping), "
                         "the comparison is one of cost for a problem of the same size "
                         f"(pybmodes: {9 * N_ELEMENTS} DOFs, symblade: {10 * N_ELEMENTS}).")
            notes.append("pybmodes deck mapping: " + PYBMODES_MAPPING)
        except Exception as error:  # noqa: BLE001
            pyb_available, pyb_reason = False, f"{type(error).__name__}: {error}"
            t_pyb = None
    if t_solve is None:
        t_solve, times, result = timed(solve_once, repeats)
        say(f"    symblade: {fmt_time(t_solve)} (min {fmt_time(min(times))}, "
            f"max {fmt_time(max(times))})")
    if not pyb_available:
        say(f"    pybmodes: not available ({pyb_reason})")
    rows.append(("(a) one solve, 64 el., 18 modes, warm", fmt_time(t_solve),
                 "pybmodes RotatingBlade.run (no Coriolis)",
                 fmt_time(t_pyb) if t_pyb else f"not available ({pyb_reason})",
                 f"pybmodes / symblade = {t_pyb / t_solve:.2f}" if t_pyb else "n/a", "pybmodes / symblade >= 5",
                 (t_pyb / t_solve >= 5) if t_pyb else None))
    floor = lanczos_floor(blade)
    budget = f"{fmt_time(t_pyb / 5)} (pybmodes / 5)" if t_pyb else "n/a"
    say(f"    Lanczos operator applications in (a): {floor['steps']} in {floor['runs']} calls; "
        f"one costs at least {fmt_time(floor['step'])} (K solve {fmt_time(floor['solve'])}, "
        f"band products {fmt_time(floor['products'])}, one Gram-Schmidt pass at half the final "
        f"basis {fmt_time(floor['orthogonalise'])}): {fmt_time(floor['floor'])} of kernels alone; "
        f"the 5x budget is {budget}")
    rows.append(("(a'') the Lanczos kernels of (a) alone (a lower bound of its time)",
                 fmt_time(floor["floor"]), "5x budget of (a)", budget,
                 f"{floor['steps']} operator applications x {fmt_time(floor['step'])} (K solve "
                 f"{fmt_time(floor['solve'])}, band products {fmt_time(floor['products'])}, "
                 f"Gram-Schmidt {fmt_time(floor['orthogonalise'])})", "-", None))
    run.pybmodes_available, run.pybmodes_reason = pyb_available, pyb_reason


def bench_blas_threads(run: Run):
    """(a') the solve of (a) in fresh processes, BLAS on one thread vs the library's default."""
    repeats, rows, args = run.repeats, run.rows, run.args
    say("\n(a') the solve of (a) in fresh processes: BLAS limited to 1 thread vs the library's "
        "default, alternating")
    thread_code = ("import statistics, time, symblade\n"
                   "b = symblade.princeton_blade('IV'); symblade.solve(b, 6.0, 64, 18)\n"
                   "t = []\n"
                   "for _ in range({n}):\n"
                   "    s = time.perf_counter(); symblade.solve(b, 6.0, 64, 18)\n"
                   "    t.append(time.perf_counter() - s)\n"
                   "print(statistics.median(t))")
    single_env = {**os.environ, **{name: "1" for name in BLAS_ENV}}
    default_env = {k: v for k, v in os.environ.items() if k not in BLAS_ENV}
    medians = {"1": [], "default": []}
    for _ in range(2 if args.quick else 3):
        for key, env in (("1", single_env), ("default", default_env)):
            done = subprocess.run([sys.executable, "-c", thread_code.format(n=repeats)],
                                  capture_output=True, text=True, cwd=ROOT, env=env)
            if done.returncode == 0:
                medians[key].append(float(done.stdout.split()[-1]))
    if medians["1"] and medians["default"]:
        t_one, t_default = statistics.median(medians["1"]), statistics.median(medians["default"])
        say(f"    1 BLAS thread: {fmt_time(t_one)} (runs: {', '.join(map(fmt_time, medians['1']))}); "
            f"default threads: {fmt_time(t_default)} "
            f"(runs: {', '.join(map(fmt_time, medians['default']))}); load average now "
            f"{load_average()}")
        rows.append(("(a') the solve of (a), fresh process, BLAS 1 thread", fmt_time(t_one),
                     "same, BLAS library's default threads", fmt_time(t_default),
                     f"default / 1 thread = {t_default / t_one:.2f}; per-run medians: "
                     f"{', '.join(map(fmt_time, medians['1']))} vs "
                     f"{', '.join(map(fmt_time, medians['default']))}", "-", None))
    else:
        say("    failed to run the subprocesses")


def bench_fan(run: Run):
    """(b) the fan diagram against pybmodes' campbell_sweep, and on one thread (b')."""
    blade, rows, args = run.blade, run.rows, run.args
    pyb_available, pyb_reason = run.pybmodes_available, run.pybmodes_reason
    say(f"\n(b) fan_diagram(blade, linspace(0, 7, 71), {N_ELEMENTS}, {FAN_MODES}) per speed point")
    fan_repeats = 1 if args.quick else 3

    def fan_once():
        return fan_diagram(blade, FAN_SPEEDS, N_ELEMENTS, FAN_MODES, progress=False)

    t_fan = per_pyb_fan = None
    if pyb_available:
        try:
            from pybmodes.campbell import campbell_sweep

            with tempfile.TemporaryDirectory() as folder, warnings.catch_warnings():
                warnings.simplefilter("ignore")
                model = pybmodes_model(blade, 0.0, N_ELEMENTS, pathlib.Path(folder))
                (t_fan, _, fan), (t_pyb_fan, _, _) = timed_interleaved(
                    fan_once, lambda: campbell_sweep(model, FAN_SPEEDS * 60.0,
                                                     n_blade_modes=FAN_MODES),
                    fan_repeats, warmup=0)
            per_pyb_fan = t_pyb_fan / len(FAN_SPEEDS)
            say(f"    pybmodes campbell_sweep(model, 71 rpm values, n_blade_modes={FAN_MODES}): "
                f"{fmt_time(t_pyb_fan)}, {fmt_time(per_pyb_fan)} per point")
        except Exception as error:  # noqa: BLE001
            say(f"    pybmodes: not available ({type(error).__name__}: {error})")
    else:
        say(f"    pybmodes: not available ({pyb_reason})")
    if t_fan is None:
        t_fan, _, fan = timed(fan_once, fan_repeats, warmup=0)
    per_fan = t_fan / len(FAN_SPEEDS)
    say(f"    symblade: {fmt_time(t_fan)} for {len(FAN_SPEEDS)} requested speeds "
        f"({len(fan.rotor_speeds_hz)} solved incl. refinement, {FAN_MODES}+4 modes each): "
        f"{fmt_time(per_fan)} per requested point")
    if per_pyb_fan:
        say(f"    time ratio pybmodes / symblade per point: {per_pyb_fan / per_fan:.2f} "
            "(pybmodes without Coriolis terms)")
    t_fan_one, _, fan_one = timed(lambda: fan_diagram(blade, FAN_SPEEDS, N_ELEMENTS, FAN_MODES,
                                                      progress=False, threads=1),
                                  fan_repeats, warmup=0)
    identical = np.array_equal(fan_one.frequencies_hz, fan.frequencies_hz)
    say(f"    symblade on one thread: {fmt_time(t_fan_one / len(FAN_SPEEDS))} per point; "
        f"identical branches: {identical}")
    rows.append(("(b) fan diagram, 71 speeds, 13 branches, per point "
                 f"(fan_diagram's default {THREADS} threads)", fmt_time(per_fan),
                 "pybmodes campbell_sweep per point (no Coriolis)",
                 fmt_time(per_pyb_fan) if per_pyb_fan else "not available",
                 f"pybmodes / symblade = {per_pyb_fan / per_fan:.2f}" if per_pyb_fan else "n/a", "pybmodes / symblade >= 20",
                 (per_pyb_fan / per_fan >= 20) if per_pyb_fan else None))
    rows.append(("(b') the fan of (b) on one thread (threads=1), per point",
                 fmt_time(t_fan_one / len(FAN_SPEEDS)), f"(b), {THREADS} threads", fmt_time(per_fan),
                 f"one / {THREADS} threads = {t_fan_one / t_fan:.2f}; identical branches: {identical}"
                 + (f"; pybmodes / symblade = {per_pyb_fan * len(FAN_SPEEDS) / t_fan_one:.2f}"
                    if per_pyb_fan else ""), "-", None))


def bench_reduced_fan(run: Run):
    """(n) the fan of (b) by the certified reduced basis against full solves at every speed and
    pybmodes' campbell_sweep, taken alternately."""
    blade, args = run.blade, run.args
    say(f"\n(n) fan_diagram(blade {BLADE_CASE}, linspace(0, 7, 71), {N_ELEMENTS}, {FAN_MODES}, "
        "method='reduced' | 'full') per speed point")
    repeats = 1 if args.quick else 5
    say(f"    load average at the start of the item: {load_average()}")

    def fan_of(method, threads=None):
        return lambda: fan_diagram(blade, FAN_SPEEDS, N_ELEMENTS, FAN_MODES, progress=False,
                                   method=method, threads=threads)

    contenders = {"reduced": fan_of("reduced"), "reduced, one thread": fan_of("reduced", 1),
                  "full": fan_of("full"), "full, one thread": fan_of("full", 1)}
    folder = tempfile.TemporaryDirectory()
    try:  # here whether or not item (a) ran first
        from pybmodes.campbell import campbell_sweep

        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            model = pybmodes_model(blade, 0.0, N_ELEMENTS, pathlib.Path(folder.name))
        contenders["pybmodes"] = lambda: campbell_sweep(model, FAN_SPEEDS * 60.0,
                                                        n_blade_modes=FAN_MODES)
    except Exception as error:  # noqa: BLE001
        say(f"    pybmodes: not available ({type(error).__name__}: {error})")
    times = {name: [] for name in contenders}
    results = {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for name, function in contenders.items():  # warm-up
            results[name] = function()
        for _ in range(repeats):  # alternately, so that a change of load affects all
            for name, function in contenders.items():
                start = time.perf_counter()
                function()
                times[name].append(time.perf_counter() - start)
    folder.cleanup()
    per_point = {name: float(np.median(t)) / len(FAN_SPEEDS) for name, t in times.items()}
    reduced, full = results["reduced"], results["full"]
    same_speeds = np.array_equal(reduced.rotor_speeds_hz, full.rotor_speeds_hz)
    difference = float(np.max(np.abs(reduced.frequencies_hz - full.frequencies_hz)
                               / full.frequencies_hz)) if same_speeds else math.nan
    bounds = reduced.frequency_bounds_hz / reduced.frequencies_hz
    detail = (f"{len(reduced.anchor_speeds_hz)} anchors (full solves) of "
              f"{len(reduced.rotor_speeds_hz)} speeds; same speeds and labels: "
              f"{same_speeds and reduced.labels == full.labels}; max rel. difference to the "
              f"full fan {difference:.1e}, largest certified bound {np.nanmax(bounds):.1e}")
    for name, seconds in per_point.items():
        say(f"    {name}: {fmt_time(seconds)} per point")
    say(f"    {detail}; load average at the end: {load_average()}")
    pyb = per_point.get("pybmodes")
    run.rows.append((f"(n) reduced-basis fan, 71 speeds, 13 branches, per point ({THREADS} "
                     "threads)", fmt_time(per_point["reduced"]),
                     "pybmodes campbell_sweep per point (no Coriolis)",
                     fmt_time(pyb) if pyb else "not available",
                     (f"pybmodes / symblade = {pyb / per_point['reduced']:.2f}; " if pyb else "")
                     + detail, "pybmodes / symblade >= 20",
                     (pyb / per_point["reduced"] >= 20) if pyb else None))
    run.rows.append(("(n') the fans of (n), reduced vs full, per point",
                     fmt_time(per_point["reduced"]), f"method='full' ({THREADS} threads)",
                     fmt_time(per_point["full"]),
                     f"full / reduced = {per_point['full'] / per_point['reduced']:.2f}; on one "
                     f"thread {fmt_time(per_point['reduced, one thread'])} vs "
                     f"{fmt_time(per_point['full, one thread'])} (full / reduced = "
                     f"{per_point['full, one thread'] / per_point['reduced, one thread']:.2f})",
                     "-", None))


def bench_sparse_vs_dense(run: Run):
    """(c) the sparse eigen-solver against a dense eig of the 2N pencil."""
    blade, repeats, rows, args = run.blade, run.repeats, run.rows, run.args
    say(f"\n(c) solve_gyroscopic(method='sparse') vs dense scipy.linalg.eig of the 2N pencil, "
        f"{N_ELEMENTS} elements")
    matrices = assemble(blade, N_ELEMENTS)
    M, G, K = system_matrices(matrices, SPEED_HZ)
    n = K.shape[0]
    omega = 2 * math.pi * SPEED_HZ
    t_sparse, _, pairs = timed(lambda: solve_gyroscopic(
        M, G, K, N_MODES, method="sparse",
        stiffness_solver=lambda: deformation_solver(matrices, omega)),
        repeats)
    Md, Gd, Kd = (x.toarray() for x in (M, G, K))
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-Kd, -Gd]])
    b = np.block([[np.eye(n), np.zeros((n, n))], [np.zeros((n, n)), Md]])

    def dense():
        values = sla.eig(a, b, right=False)
        upper = values[np.isfinite(values) & (values.imag > 0)]
        return np.sort(np.abs(upper))[:N_MODES]

    t_dense, _, omega_dense = timed(dense, 1 if args.quick else 3, warmup=0)
    rel = np.max(np.abs(pairs.omega / omega_dense - 1.0))
    hermitian = solve_gyroscopic(M, G, K, N_MODES, method="dense").omega
    rel_hermitian = np.max(np.abs(pairs.omega / hermitian - 1.0))
    say(f"    sparse: {fmt_time(t_sparse)}; dense eig ({2 * n}x{2 * n} pencil): {fmt_time(t_dense)}; "
        f"dense / sparse = {t_dense / t_sparse:.1f}; max relative frequency difference {rel:.2e} "
        f"(the unscaled pencil's own rounding), {rel_hermitian:.2e} against symblade's dense "
        "Hermitian reduction")
    rows.append((f"(c) eigen-solver only, 64 el. (2N = {2 * n})", fmt_time(t_sparse),
                 "dense scipy.linalg.eig of the 2N pencil (eigenvalues only)", fmt_time(t_dense),
                 f"dense / sparse = {t_dense / t_sparse:.1f}; max rel. freq. diff. {rel:.1e} "
                 f"(scipy eig, unscaled pencil), {rel_hermitian:.1e} (dense Hermitian reduction)",
                 "1e-8 vs a dense reference", rel_hermitian < 1e-8))


def bench_scaling(run: Run):
    """(d) solve time and first frequency over mesh sizes, each in a fresh process."""
    rows, notes, args = run.rows, run.notes, run.args
    say("\n(d) scaling: symblade.solve time (assembly + eigen-solver + shares), 18 modes")
    # each size in a fresh process (one warm-up solve, then the timed ones), so that no item
    # before it -- the dense eig's large arrays, pybmodes -- shares its heap or caches
    scaling_code = ("import json, statistics, time, symblade\n"
                    "blade = symblade.princeton_blade({case!r})\n"
                    "symblade.solve(blade, {speed}, {n}, {modes})\n"
                    "times = []\n"
                    "for _ in range({reps}):\n"
                    "    start = time.perf_counter()\n"
                    "    res = symblade.solve(blade, {speed}, {n}, {modes})\n"
                    "    times.append(time.perf_counter() - start)\n"
                    "print(json.dumps([statistics.median(times), times, res.frequencies_hz[0], "
                    "res.frequencies_hz[-1], res.method]))")
    scaling = {}
    for size in sorted((*SCALING_SIZES, TEN_THOUSAND)):
        if size <= 1024:
            reps = 3 if args.quick else 7
        else:
            reps = 1 if args.quick else 5
        _, done = run_subprocess_timed(scaling_code.format(case=BLADE_CASE, speed=SPEED_HZ, n=size,
                                                           modes=N_MODES, reps=reps))
        if done.returncode:
            raise RuntimeError(f"(d) at {size} elements failed: {done.stderr[-500:]}")
        t_size, times, f1, f18, solver = json.loads(done.stdout.strip().splitlines()[-1])
        scaling[size] = (t_size, f1, f18, solver)
        say(f"    {size:6d} elements ({10 * size:7d} DOFs): {fmt_time(t_size)} ({solver}; runs "
            f"{', '.join(fmt_time(t) for t in times)}); f1 = {f1:.10f} Hz, f18 = {f18:.8f} Hz")
    f1_ref, f18_ref = scaling[256][1], scaling[256][2]
    for size, (_, f1, f18, _) in scaling.items():
        say(f"    {size:6d}: f1 / f1(256) - 1 = {f1 / f1_ref - 1:+.2e}, "
            f"f18 / f18(256) - 1 = {f18 / f18_ref - 1:+.2e}")
    growth = scaling[16384][0] / scaling[1024][0]
    say(f"    time(16384) / time(1024) = {growth:.1f} (16x the elements)")
    for size in SCALING_SIZES:
        t_size, f1, _, solver = scaling[size]
        rows.append((f"(d) solve at {size} elements", fmt_time(t_size),
                     "symblade at 1024 elements" if size != 1024 else "-",
                     fmt_time(scaling[1024][0]) if size != 1024 else "-",
                     f"{t_size / scaling[1024][0]:.2f}x the time; f1 = {f1:.9f} Hz "
                     f"({f1 / f1_ref - 1:+.1e} vs 256 el.); {solver}",
                     "time(16384)/time(1024) <= 20" if size == 16384 else "-",
                     (growth <= 20) if size == 16384 else None))
    t10k = scaling[TEN_THOUSAND][0]
    rows.append(("(d) solve at 10000 elements, 18 modes", fmt_time(t10k), "-", "-",
                 f"f1 = {scaling[TEN_THOUSAND][1]:.9f} Hz "
                 f"({scaling[TEN_THOUSAND][1] / f1_ref - 1:+.1e} vs 256 el.); "
                 f"{scaling[TEN_THOUSAND][3]}", "< 1 s", t10k < 1.0))
    drift = ", ".join(f"{size}: {scaling[size][1] / f1_ref - 1:+.1e}" for size in scaling
                      if size != 256)
    notes.append("(d) accuracy: the first frequency relative to its 256-element value on finer "
                 f"meshes: {drift}.  The solves with K run in deformation coordinates "
                 "(symblade.fem.deformation), so the n^4 condition number of the nodal stiffness costs no "
                 "digits (a nodal-coordinate factorisation loses them: docs/performance-notes.md).  From 4096 elements on, symblade.solve "
                 "starts from a 1024-element mesh's modes (symblade.fem.prolongation) and refines them with "
                 "block Krylov steps (symblade.linalg.block_krylov, method sparse-block-krylov); each "
                 "time includes the coarse solve.  Each size runs in a fresh process: one warm-up solve, then the "
                 "median of the timed ones (all runs are printed by the script).")


def bench_cold_start(run: Run):
    """(e) a fresh interpreter importing symblade and solving once."""
    rows = run.rows
    say("\n(e) cold start: fresh interpreter, import symblade + one 64-element solve "
        "(Numba cache warm)")
    code = ("import symblade; symblade.solve(symblade.princeton_blade('IV'), 6.0, 64, 18)")
    t_first, first = run_subprocess_timed(code)
    t_cold, second = run_subprocess_timed(code)
    if first.returncode or second.returncode:
        say(f"    failed: {(first.stderr or second.stderr)[-500:]}")
    import_only, _ = run_subprocess_timed("import symblade")
    bare, _ = run_subprocess_timed("pass")
    say(f"    first run (cache fill if cold): {fmt_time(t_first)}; second run: {fmt_time(t_cold)} "
        f"(of which bare interpreter {fmt_time(bare)}, import symblade alone {fmt_time(import_only)})")
    rows.append(("(e) cold start: python -c 'import symblade; solve(...)', kernels cached",
                 fmt_time(t_cold), "bare `python -c pass`", fmt_time(bare), f"import symblade alone: "
                 f"{fmt_time(import_only)}", "< 3 s", t_cold < 3.0 and second.returncode == 0))


# the example of docs/extending.md: a Winkler foundation in the strain energy, declared
GENERATE_EDITS = (
    ("theory/energies.py",
     "return sp.expand((strains.T * kin.stiffness_matrix * strains)[0, 0] / 2 + pretwist)",
     "return sp.expand((strains.T * kin.stiffness_matrix * strains)[0, 0] / 2 + pretwist\n"
     "                     + parameters.symbol('foundation_stiffness') * kin.w**2 / 2)"),
    ("theory/energies.py", "from . import kinematics as kin",
     "from . import kinematics as kin\nfrom . import parameters"),
    ("theory/parameters.py", '    Constant("mass_inertia_flap",',
     '    Constant("foundation_stiffness", ("foundation_stiffness",), "N/m^2", "nonnegative",\n'
     '             "Winkler foundation under the flap displacement", (0.0,)),\n'
     '    Constant("mass_inertia_flap",'),
)


def bench_generate_check(run: Run):
    """(f) symblade generate: --check on the repository (clean), then on a copy of the package
    with docs/extending.md's foundation example (stale), `generate` there (only what the change
    reaches), and `generate --full` (everything)."""
    rows = run.rows

    def timed(arguments, cwd):
        start = time.perf_counter()
        done = subprocess.run([sys.executable, "-m", "symblade", "generate", *arguments],
                              capture_output=True, text=True, cwd=cwd,
                              env=dict(os.environ, PYTHONPATH=str(cwd)))
        return time.perf_counter() - start, done

    say("\n(f) symblade generate: --check clean and stale, after a change, everything")
    t_clean, clean = timed(["--check"], ROOT)
    say(f"    --check, clean: {fmt_time(t_clean)} (exit {clean.returncode})")
    rows.append(("(f) symblade generate --check, up to date", fmt_time(t_clean), "-", "-",
                 f"exit {clean.returncode}", "< 5 s", t_clean < 5.0 and clean.returncode == 0))
    with tempfile.TemporaryDirectory() as folder:
        copy = pathlib.Path(folder)
        for name in ("symblade", "generated", "docs"):
            shutil.copytree(ROOT / name, copy / name)
        shutil.copy2(ROOT / "pyproject.toml", copy / "pyproject.toml")
        for relative, old, new in GENERATE_EDITS:
            path = copy / "symblade" / relative
            path.write_text(path.read_text().replace(old, new, 1))
        t_stale, stale = timed(["--check"], copy)
        n_stale = sum(line.startswith("  ") for line in stale.stdout.splitlines())
        say(f"    --check, stale: {fmt_time(t_stale)} (exit {stale.returncode}, {n_stale} files)")
        rows.append(("(f) symblade generate --check, after docs/extending.md's foundation edit",
                     fmt_time(t_stale), "-", "-",
                     f"exit {stale.returncode}: {n_stale} stale files named with the reason",
                     "< 5 s", t_stale < 5.0 and stale.returncode == 1))
        t_some, some = timed([], copy)
        n_written = sum(line.startswith("wrote ") for line in some.stdout.splitlines())
        say(f"    generate after the edit: {fmt_time(t_some)} (exit {some.returncode}, "
            f"{n_written} files written)")
        rows.append(("(f) symblade generate after that edit (the modules it reaches, the docs)",
                     fmt_time(t_some), "-", "-",
                     f"exit {some.returncode}: {n_written} of {len(list((copy / 'generated').glob('*.py'))) + 2} "
                     "files written", "-", None))
        t_full, full = timed(["--full"], copy)
        say(f"    generate --full: {fmt_time(t_full)} (exit {full.returncode})")
        rows.append(("(f) symblade generate --full (every module and the docs)", fmt_time(t_full),
                     "-", "-", f"exit {full.returncode}; {os.cpu_count()} cores, two processes",
                     "-", None))


def bench_peak_memory(run: Run):
    """(m) peak memory of a fresh process doing one fine-mesh solve."""
    rows = run.rows
    say(f"\n(m) peak memory (ru_maxrss) of a fresh process doing one {PEAK_MEMORY_ELEMENTS}-element "
        "solve")
    # Linux keeps the RSS high-water mark of the process image an exec replaces (and a child
    # started with vfork shares its parent's), so a child of this (large) process would report
    # this process's peak: the measuring process is started by a small intermediate one.
    memory_code = ("import resource, warnings, symblade\n"
                   "warnings.simplefilter('ignore')\n"
                   "symblade.solve(symblade.princeton_blade('IV'), 6.0, {n}, 18)\n"
                   "hwm = [l.split()[1] for l in open('/proc/self/status') if l.startswith('VmHWM')]\n"
                   "print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss, *hwm)")

    def peak_rss(n_elements):
        launcher = ("import subprocess, sys; "
                    f"sys.exit(subprocess.run([sys.executable, '-c', {memory_code.format(n=n_elements)!r}])"
                    ".returncode)")
        _, done = run_subprocess_timed(launcher)
        if done.returncode != 0:
            say(f"    failed: {done.stderr[-300:]}")
            return None, None
        values = [int(v) * 1024 for v in done.stdout.split()]  # KiB on Linux
        return values[0], (values[1] if len(values) > 1 else None)

    peak, peak_hwm = peak_rss(PEAK_MEMORY_ELEMENTS)
    base, _ = peak_rss(N_ELEMENTS)
    say(f"    {PEAK_MEMORY_ELEMENTS} elements: ru_maxrss {peak / 2**20:.0f} MiB (VmHWM "
        f"{peak_hwm / 2**20:.0f} MiB); same process with a 64-element solve: "
        f"{base / 2**20:.0f} MiB (interpreter, numpy, scipy, numba, kernels)")
    rows.append((f"peak memory, {PEAK_MEMORY_ELEMENTS}-element solve (ru_maxrss)",
                 f"{peak / 2**20:.0f} MiB", "same process, 64-element solve",
                 f"{base / 2**20:.0f} MiB", f"{(peak - base) / 2**20:.0f} MiB for the big solve",
                 "< 1 GiB", peak < GIB))


def bench_sweep(run: Run):
    """(g) symblade.sweep serial and on a process pool."""
    blade, rows = run.blade, run.rows
    say("\n(g) symblade.sweep: 4 pitch settings x 10 speeds, 64 elements, 18 modes")
    from concurrent.futures import ProcessPoolExecutor

    sets = [({"pitch_deg": p}, symblade.Blade(8.0, dataclasses.replace(blade.section, pitch_deg=p)))
            for p in (0.0, 5.0, 10.0, 15.0)]
    speeds = np.linspace(0.0, 7.0, 10)
    t_serial, _, frame = timed(lambda: symblade.sweep(sets, speeds), 1, warmup=0)
    workers = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    with ProcessPoolExecutor(max_workers=workers) as pool:
        symblade.sweep(sets[:1], speeds[:workers], executor=pool)  # start and warm the workers
        t_pool, _, frame_pool = timed(lambda: symblade.sweep(sets, speeds, executor=pool), 1,
                                      warmup=0)
    same = frame.equals(frame_pool)
    say(f"    serial {fmt_time(t_serial)}, ProcessPoolExecutor({workers}) {fmt_time(t_pool)} "
        f"(serial / pool = {t_serial / t_pool:.2f}), identical frames: {same}")
    rows.append(("(g) sweep, 40 points, serial", fmt_time(t_serial),
                 f"ProcessPoolExecutor({workers})", fmt_time(t_pool),
                 f"serial / pool = {t_serial / t_pool:.2f}; identical frames: {same}", "-", None))


def bench_profile(run: Run):
    """(p) cProfile of one solve; returns its rows."""
    blade, args = run.blade, run.args
    say(f"\n(p) profile of one {N_ELEMENTS}-element solve (cProfile, cumulative per solve; "
        "profiling overhead included)")
    profile = profile_one_solve(blade, 5 if args.quick else 20)
    for title, calls, seconds in profile:
        calls_text = f"{calls:7.1f} calls" if math.isfinite(calls) else " " * 13
        say(f"    {title:62s} {calls_text}  {fmt_time(seconds)}")
    return profile


def bench_shear(run: Run):
    """(e) the Timoshenko element (GA given) against the same blade rigid in shear."""
    say(f"\n(e) shear-flexible blade vs rigid in shear, {N_ELEMENTS} elements, {N_MODES} modes")
    shear_stiffness = (RECTANGLE_SHEAR_COEFFICIENT * PRINCETON["shear"] * PRINCETON["chord"]
                       * PRINCETON["thickness"])
    flexible = dataclasses.replace(run.blade, section=dataclasses.replace(
        run.blade.section, GA_flap=shear_stiffness, GA_lag=shear_stiffness))
    (t_rigid, _, rigid), (t_shear, _, shear) = timed_interleaved(
        lambda: symblade.solve(run.blade, SPEED_HZ, N_ELEMENTS, N_MODES),
        lambda: symblade.solve(flexible, SPEED_HZ, N_ELEMENTS, N_MODES), run.repeats)
    change = np.max(np.abs(shear.frequencies_hz / rigid.frequencies_hz - 1.0))
    say(f"    rigid {fmt_time(t_rigid)}, shear {fmt_time(t_shear)}: {t_shear / t_rigid:.2f}x; "
        f"frequencies change by up to {100 * change:.2f} % (k = 5/6)")
    run.rows.append((f"(e) shear-flexible solve, {N_ELEMENTS} el., {N_MODES} modes",
                     fmt_time(t_shear), "the same blade rigid in shear", fmt_time(t_rigid),
                     f"shear / rigid = {t_shear / t_rigid:.2f}", "<= 1.5",
                     t_shear / t_rigid <= 1.5))


def bench_aeroelastic(run: Run):
    """(e') the aeroelastic solve in hover (quasi-steady; finite-state: two wake states per
    Gauss point, the sparse first-order solve) against the structural one."""
    aerodynamics = symblade.Aerodynamics.thin_airfoil(PRINCETON["chord"],
                                                      (PRINCETON["chord"] / 4, 0.0))
    for unsteady in ("quasi-steady", "finite-state"):
        say(f"\n(e') aeroelastic_solve ({unsteady}, hover) vs solve, {N_ELEMENTS} elements, "
            f"{N_MODES} modes; load average {load_average()}")
        (t_structural, _, _), (t_aeroelastic, _, result) = timed_interleaved(
            lambda: symblade.solve(run.blade, SPEED_HZ, N_ELEMENTS, N_MODES),
            lambda: symblade.aeroelastic_solve(run.blade, aerodynamics, SPEED_HZ,
                                               n_elements=N_ELEMENTS, n_modes=N_MODES,
                                               unsteady=unsteady), run.repeats)
        ratio = t_aeroelastic / t_structural
        say(f"    structural {fmt_time(t_structural)}, aeroelastic {fmt_time(t_aeroelastic)} "
            f"({result.method}): {ratio:.2f}x")
        run.rows.append((f"(e') aeroelastic solve, {unsteady}, hover, {N_ELEMENTS} el., "
                         f"{N_MODES} modes", fmt_time(t_aeroelastic), "the structural solve",
                         fmt_time(t_structural), f"aeroelastic / structural = {ratio:.2f}",
                         "<= 5", ratio <= 5.0))


def bench_wing_aeroelastic(run: Run):
    """(e'2) the Goland wing's finite-state solve near flutter against its structural one."""
    from symblade.reports.flutter import GOLAND, goland_wing

    blade, aerodynamics = goland_wing()
    say(f"\n(e'2) aeroelastic_solve (finite-state, the Goland wing at 140 m/s) vs solve, "
        f"{N_ELEMENTS} elements, {FLUTTER_MODES} modes; load average {load_average()}")
    (t_structural, _, _), (t_aeroelastic, _, result) = timed_interleaved(
        lambda: symblade.solve(blade, 0.0, N_ELEMENTS, FLUTTER_MODES),
        lambda: symblade.aeroelastic_solve(blade, aerodynamics, flow_speed=140.0,
                                           air_density=GOLAND["air_density"],
                                           n_elements=N_ELEMENTS, n_modes=FLUTTER_MODES),
        run.repeats)
    ratio = t_aeroelastic / t_structural
    say(f"    structural {fmt_time(t_structural)}, aeroelastic {fmt_time(t_aeroelastic)} "
        f"({result.method}): {ratio:.2f}x")
    run.rows.append((f"(e'2) aeroelastic solve, finite-state, the Goland wing at 140 m/s, "
                     f"{N_ELEMENTS} el., {FLUTTER_MODES} modes", fmt_time(t_aeroelastic),
                     "the structural solve", fmt_time(t_structural),
                     f"aeroelastic / structural = {ratio:.2f}", "<= 5", ratio <= 5.0))


FLUTTER_SPEEDS = np.linspace(100.0, 180.0, 50)  # m/s, the Goland wing's sweep
FLUTTER_ELEMENTS, FLUTTER_MODES = 16, 4


def bench_flutter_sweep(run: Run):
    """(e'') a 50-point flutter sweep of the Goland wing (finite-state, with the refinement of
    the crossing): assembled once and scaled to each speed, warm-started, against the same
    search assembling and solving each speed afresh (symblade.aeroelastic_solve as solver)."""
    from symblade.reports.flutter import GOLAND, goland_wing

    blade, aerodynamics = goland_wing()
    density = GOLAND["air_density"]
    say(f"\n(e'') flutter_boundary of the Goland wing, {FLUTTER_SPEEDS.size} speeds, "
        f"{FLUTTER_ELEMENTS} elements, {FLUTTER_MODES} modes, finite-state; load average "
        f"{load_average()}")

    def sweep(solver=None):
        return symblade.flutter_boundary(blade, aerodynamics, FLUTTER_SPEEDS,
                                         air_density=density, n_elements=FLUTTER_ELEMENTS,
                                         n_modes=FLUTTER_MODES, solver=solver)

    repeats = 1 if run.args.quick else 3
    t_warm, _, warm = timed(sweep, repeats)
    t_cold, _, cold = timed(lambda: sweep(symblade.aeroelastic_solve), 1, warmup=0)
    solves = FLUTTER_SPEEDS.size + len(warm.refinements)
    say(f"    assembled once {fmt_time(t_warm)} ({solves} solves, {fmt_time(t_warm / solves)} "
        f"each), afresh {fmt_time(t_cold)}: flutter at {warm.speed:.3f} m/s "
        f"({cold.speed:.3f} afresh), {2 * math.pi * warm.frequency_hz:.2f} rad/s")
    run.rows.append((f"(e'') Goland flutter sweep, {FLUTTER_SPEEDS.size} speeds, "
                     f"{FLUTTER_ELEMENTS} el., finite-state", fmt_time(t_warm),
                     "the same search assembling each speed afresh", fmt_time(t_cold),
                     f"{solves} solves; afresh / once = {t_cold / t_warm:.2f}", "< 2 s",
                     t_warm < 2.0))
    run.rows.append((f"(e'') Goland flutter sweep, {FLUTTER_SPEEDS.size} speeds, "
                     f"{FLUTTER_ELEMENTS} el., finite-state, each speed afresh "
                     "(symblade.aeroelastic_solve)", fmt_time(t_cold),
                     "the sweep assembled once", fmt_time(t_warm),
                     f"{solves} solves, {fmt_time(t_cold / solves)} each", "< 2 s",
                     t_cold < 2.0))


DEFORMED_PARTS = (
    ("deformed_modes.py", "modal_model", "statics model and inertia tables (once)"),
    ("statics.py", "equilibrium_of", "steady state (Newton's method)"),
    ("deformed.py", "tangent_stiffness", "tangent stiffness K_T"),
    ("deformed.py", "inertia_matrices", "mass and Coriolis matrices"),
    ("gyroscopic.py", "solve_gyroscopic", "eigen-solve"),
    ("mixed_tangent.py", "__init__", "  its mixed tangent's build (K_0, band LU)"),
    ("deformed_modes.py", "result_of_pairs", "shapes, energy shares and labels (all)"),
    ("deformed.py", "local_transformations_and_inverses", "  labels' coordinates and inverses"),
    ("modes.py", "participation", "energy shares"),
    ("modes.py", "label_modes", "labels"),
    ("fan.py", "modal_assurance", "MAC"))


def say_profile(rows):
    for title, calls, seconds in rows:
        say(f"      {title:48s} {calls:7.1f} calls  {fmt_time(seconds)}")


def bench_deformed_solve(run: Run):
    """(h) modes about the deformed steady state against the undeformed linearisation."""
    from symblade.analysis import deformed_modes
    from symblade.analysis.statics import equilibrium_of
    from symblade.fem import statics as fem_statics

    say(f"\n(h) solve(..., equilibrium='deformed') vs 'undeformed', {N_ELEMENTS} elements, "
        f"{N_MODES} modes, {SPEED_HZ} Hz, interleaved, median of {run.repeats}")
    for case in ("I", "IV"):
        blade = symblade.princeton_blade(case)
        (t_straight, _, _), (t_deformed, _, deformed) = timed_interleaved(
            lambda: symblade.solve(blade, SPEED_HZ, N_ELEMENTS, N_MODES),
            afresh(lambda: symblade.solve(blade, SPEED_HZ, N_ELEMENTS, N_MODES,
                                          equilibrium="deformed")), run.repeats)
        steady = deformed.equilibrium
        ratio = t_deformed / t_straight
        say(f"    blade {case}: undeformed {fmt_time(t_straight)}, deformed {fmt_time(t_deformed)} "
            f"({ratio:.2f}x; steady state {len(steady.load_factors)} load steps, "
            f"{steady.iterations} Newton iterations)")
        run.rows.append((f"(h) deformed-state solve, blade {case} at {SPEED_HZ:g} Hz, "
                         f"{N_ELEMENTS} el., {N_MODES} modes", fmt_time(t_deformed),
                         "the undeformed solve", fmt_time(t_straight),
                         f"deformed / undeformed = {ratio:.2f}; {len(steady.load_factors)} load "
                         f"steps, {steady.iterations} iterations", "<= 3", ratio <= 3.0))
        if case != "IV":
            continue
        near_hz = SPEED_HZ - float(FAN_SPEEDS[1] - FAN_SPEEDS[0])  # one step of the fan below
        model = fem_statics.build_model(blade, N_ELEMENTS, deformed_modes.MODAL_SHEAR_PENALTY)
        near = equilibrium_of(model, fem_statics.StaticLoads(
            rotor_speed_squared=(2 * math.pi * near_hz) ** 2))
        (t_straight, _, _), (t_warm, _, warm) = timed_interleaved(
            lambda: symblade.solve(blade, SPEED_HZ, N_ELEMENTS, N_MODES),
            afresh(lambda: deformed_modes.solve_deformed(blade, SPEED_HZ, N_ELEMENTS, N_MODES,
                                                         "auto", True, initial=near)),
            run.repeats)
        ratio = t_warm / t_straight
        say(f"    blade IV warm-started from {near_hz:g} Hz: {fmt_time(t_warm)} ({ratio:.2f}x; "
            f"{warm.equilibrium.iterations} Newton iterations); undeformed {fmt_time(t_straight)}")
        run.rows.append((f"(h) deformed-state solve, blade IV at {SPEED_HZ:g} Hz warm-started "
                         f"from its {near_hz:g} Hz equilibrium", fmt_time(t_warm),
                         "the undeformed solve", fmt_time(t_straight),
                         f"deformed / undeformed = {ratio:.2f}; "
                         f"{warm.equilibrium.iterations} iterations", "<= 3", ratio <= 3.0))
        (t_straight, _, _), (t_kept, _, _) = timed_interleaved(
            lambda: symblade.solve(blade, SPEED_HZ, N_ELEMENTS, N_MODES),
            lambda: symblade.solve(blade, SPEED_HZ, N_ELEMENTS, N_MODES, equilibrium="deformed"),
            run.repeats)
        ratio = t_kept / t_straight
        say(f"    blade IV repeated (its steady state kept): {fmt_time(t_kept)} ({ratio:.2f}x); "
            f"undeformed {fmt_time(t_straight)}")
        run.rows.append((f"(h) deformed-state solve, blade IV at {SPEED_HZ:g} Hz repeated (the "
                         "steady state kept by value)", fmt_time(t_kept), "the undeformed solve",
                         fmt_time(t_straight), f"deformed / undeformed = {ratio:.2f}; no Newton "
                         "iteration", "-", None))
    blade = symblade.princeton_blade("IV")
    say("    where the time of the cold deformed solve of blade IV goes (cProfile, per solve):")
    say_profile(profile_rows(afresh(lambda: symblade.solve(blade, SPEED_HZ, N_ELEMENTS, N_MODES,
                                                           equilibrium="deformed")),
                             DEFORMED_PARTS, 3 if run.args.quick else 10))


def bench_deformed_fan(run: Run):
    """(i) the fan of (b) about each speed's steady state, warm-started, against (b)'s."""
    blade, args = run.blade, run.args
    say(f"\n(i) fan_diagram(blade {BLADE_CASE}, linspace(0, 7, 71), {N_ELEMENTS}, {FAN_MODES}, "
        f"equilibrium='deformed') vs 'undeformed', interleaved ({THREADS} threads)")

    def fan_of(kind, threads=None):
        return afresh(lambda: fan_diagram(blade, FAN_SPEEDS, N_ELEMENTS, FAN_MODES,
                                          progress=False, equilibrium=kind, threads=threads))

    (t_straight, _, straight), (t_deformed, _, deformed) = timed_interleaved(
        fan_of("undeformed"), fan_of("deformed"), 1 if args.quick else 3, warmup=0)
    ratio = t_deformed / t_straight
    t_kept, _, _ = timed(lambda: fan_diagram(blade, FAN_SPEEDS, N_ELEMENTS, FAN_MODES,
                                             progress=False, equilibrium="deformed"), 1)
    iterations = [r.equilibrium.iterations for r in deformed.results]
    cold = sum(not r.equilibrium.converged_steps[0] for r in deformed.results[1:])
    say(f"    undeformed {fmt_time(t_straight)} ({len(straight.rotor_speeds_hz)} speeds solved), "
        f"deformed {fmt_time(t_deformed)} ({len(deformed.rotor_speeds_hz)} speeds): {ratio:.2f}x; "
        f"Newton iterations per speed: median {statistics.median(iterations):g}, largest "
        f"{max(iterations)}, {sum(iterations)} in all; warm starts that fell back to load "
        f"steps: {cold}; least MAC {deformed.minimum_mac:.3f}")
    say(f"    the deformed fan repeated (its steady states kept): {fmt_time(t_kept)} "
        f"({t_kept / t_straight:.2f}x the undeformed fan)")
    run.rows.append((f"(i) fan diagram about the deformed state, blade {BLADE_CASE}, 71 speeds, "
                     f"{FAN_MODES} branches, warm starts", fmt_time(t_deformed),
                     "the same fan, undeformed", fmt_time(t_straight),
                     f"deformed / undeformed = {ratio:.2f}; {len(deformed.rotor_speeds_hz)} vs "
                     f"{len(straight.rotor_speeds_hz)} speeds solved; {sum(iterations)} Newton "
                     f"iterations; repeated (steady states kept) {fmt_time(t_kept)}, "
                     f"{t_kept / t_straight:.2f}x", "<= 2", ratio <= 2.0))
    say("    where the time of the deformed fan goes (cProfile sees one thread: one fan with "
        "threads=1):")
    say_profile(profile_rows(fan_of("deformed", threads=1), DEFORMED_PARTS, 1))


def bench_rotor_steady_state(run: Run):
    """(j) the DTU 10 MW rotor's aeroelastic steady state (BEM coupled to the statics) at
    11 m/s, warm, and across the 21 operating points of its operation file."""
    from symblade.reports.operating import HTC

    say("\n(j) rotor_steady_state of the DTU 10 MW blade (64 elements), 11 m/s and the 21 "
        "operating points of operation.dat")
    axis = symblade.read_hawc2_htc(symblade.data_path(HTC))
    blade, aerodynamics, points = axis.blade(), axis.aerodynamics(), axis.operation()

    def one():
        return symblade.rotor_steady_state(blade, aerodynamics, 9.6 / 60.0, wind_speed=11.0)

    def sweep():
        return [symblade.rotor_steady_state(blade, aerodynamics, rpm / 60.0, wind_speed=wind,
                                            pitch_deg=pitch) for wind, pitch, rpm in points]

    t_one, _, state = timed(one, max(3, run.repeats // 3))
    t_sweep, _, _ = timed(sweep, 1, warmup=0)
    say(f"    one operating point {fmt_time(t_one)} ({state.coupling_iterations} coupling "
        f"iterations), 21 points {fmt_time(t_sweep)}")
    run.rows.append(("(j) DTU 10 MW aeroelastic steady state at 11 m/s, 64 elements, warm",
                     fmt_time(t_one), "-", "-", f"{state.coupling_iterations} coupling "
                     "iterations", "< 0.5 s", t_one < 0.5))
    run.rows.append(("(j) the same across the 21 operating points of operation.dat",
                     fmt_time(t_sweep), "-", "-", "each point from the undeformed blade",
                     "< 10 s", t_sweep < 10.0))


def bench_operating(run: Run):
    """(j'') the operating analysis of the DTU 10 MW blade (symblade operating's work): per
    point the steady state and the 10 damped modes about it, at 11 m/s warm and across the 21
    points of its operation file."""
    from symblade.analysis.operating import operating_sweep
    from symblade.reports.operating import HTC

    say("\n(j'') operating_sweep of the DTU 10 MW blade (64 elements, 10 modes about each "
        "steady state), 11 m/s and the 21 operating points of operation.dat")
    axis = symblade.read_hawc2_htc(symblade.data_path(HTC))
    blade, aerodynamics, points = axis.blade(), axis.aerodynamics(), axis.operation()
    rated = points[points[:, 0] == 11.0]
    t_one, _, _ = timed(lambda: operating_sweep(blade, aerodynamics, rated, 64, 10),
                        max(3, run.repeats // 3))
    t_sweep, _, _ = timed(lambda: operating_sweep(blade, aerodynamics, points, 64, 10), 1,
                          warmup=0)
    say(f"    one operating point with its modes {fmt_time(t_one)}, 21 points "
        f"{fmt_time(t_sweep)}")
    run.rows.append(("(j'') DTU 10 MW steady state + 10 damped modes at 11 m/s, 64 el., warm",
                     fmt_time(t_one), "-", "-", "follower-load stiffness, state-space solver",
                     "-", None))
    run.rows.append(("(j'') the same across the 21 operating points (symblade operating)",
                     fmt_time(t_sweep), "-", "-", "each point from the undeformed blade",
                     "< 10 s", t_sweep < 10.0))


DAMPING = symblade.Damping.hawc2(mass=(0.5, 0.5, 0.5), stiffness=(4e-4, 1e-4, 2e-5))


def bench_damping_zero(run: Run):
    """(j) a blade with damping whose coefficients are all zero against the same blade without
    damping: the same gyroscopic path, bit-identical."""
    say(f"\n(j) zero damping vs none, {N_ELEMENTS} elements, {N_MODES} modes")
    zero = dataclasses.replace(run.blade, damping=symblade.Damping.rayleigh())
    (t_none, _, plain), (t_zero, _, zeroed) = timed_interleaved(
        lambda: symblade.solve(run.blade, SPEED_HZ, N_ELEMENTS, N_MODES),
        lambda: symblade.solve(zero, SPEED_HZ, N_ELEMENTS, N_MODES), run.repeats)
    identical = np.array_equal(plain.frequencies_hz, zeroed.frequencies_hz)
    say(f"    none {fmt_time(t_none)}, zero {fmt_time(t_zero)}: {t_zero / t_none:.2f}x; "
        f"bit-identical frequencies: {identical}")
    run.rows.append((f"(j) zero damping, {N_ELEMENTS} el., {N_MODES} modes", fmt_time(t_zero),
                     "the same blade without damping", fmt_time(t_none),
                     f"zero / none = {t_zero / t_none:.2f}, bit-identical: {identical}",
                     "<= 1.1", t_zero / t_none <= 1.1 and identical))


def bench_damping(run: Run):
    """(k) a damped solve (sparse state-space solver) against the undamped one (Lanczos), and a
    damped 4096-element solve."""
    say(f"\n(k) damped vs undamped, {N_ELEMENTS} elements, {N_MODES} modes")
    damped = dataclasses.replace(run.blade, damping=DAMPING)
    (t_undamped, _, _), (t_damped, _, result) = timed_interleaved(
        lambda: symblade.solve(run.blade, SPEED_HZ, N_ELEMENTS, N_MODES),
        lambda: symblade.solve(damped, SPEED_HZ, N_ELEMENTS, N_MODES), run.repeats)
    say(f"    undamped {fmt_time(t_undamped)}, damped {fmt_time(t_damped)} ({result.method}): "
        f"{t_damped / t_undamped:.2f}x; damping ratios {100 * result.damping_ratios.min():.3f} "
        f"... {100 * result.damping_ratios.max():.3f} %")
    run.rows.append((f"(k) damped solve, {N_ELEMENTS} el., {N_MODES} modes", fmt_time(t_damped),
                     "the same blade undamped", fmt_time(t_undamped),
                     f"damped / undamped = {t_damped / t_undamped:.2f}", "<= 3",
                     t_damped / t_undamped <= 3.0))
    t_fine, _, fine = timed(lambda: symblade.solve(damped, SPEED_HZ, 4096, 6), 1)
    say(f"    4096 elements, 6 modes, damped: {fmt_time(t_fine)} ({fine.method})")
    run.rows.append(("(k') damped solve, 4096 el., 6 modes", fmt_time(t_fine), "-", "-",
                     fine.method, "-", None))
    # the htc's damping puts a cluster of overdamped roots just above the 42nd mode: the
    # state-space Arnoldi process converges there only once restarted
    dtu = symblade.read_hawc2_htc(symblade.data_path("DTU_10MW_RWT.htc")).blade()
    t_many, _, many = timed(lambda: symblade.solve(dtu, 0.0, 128, 42), 1, warmup=0)
    say(f"    DTU 10 MW (htc damping) at rest, 128 elements, 42 modes: {fmt_time(t_many)} "
        f"({many.method})")
    run.rows.append(("(k'') DTU 10 MW htc damping at rest, 128 el., 42 modes", fmt_time(t_many),
                     "-", "-", "beside the cluster of overdamped roots", "-", None))


# The users' blades: DTU 10 MW from its htc (curved c2_def axis), IEA 15 MW from WindIO (curved
# reference axis), both solved about their deformed steady state (the default for a curved
# blade), undamped (the htc's damping_posdef is left out: the Lanczos path of the paper blade).
USER_ELEMENTS = 64
USER_MODES = 10
DTU_RPM = 10.0
IEA_RPM = 7.0
CAMPBELL_SPEEDS = 13


def user_blades() -> dict:
    """{name: (blade, rotor speed [rpm])} of the users' blades, read from the shipped files."""
    dtu = symblade.read_hawc2_htc(symblade.data_path("DTU_10MW_RWT.htc")).blade()
    iea = symblade.read_windio(symblade.data_path("IEA-15-240-RWT.yaml")).blade
    return {"DTU 10 MW (htc, curved)": (dataclasses.replace(dtu, damping=None), DTU_RPM),
            "IEA 15 MW (WindIO, curved)": (iea, IEA_RPM)}


def bench_user_blades(run: Run):
    """(l) the users' blades: one warm solve each (64 elements, 10 modes) against the paper
    blade's 10-mode solve, and pybmodes' RotatingBlade.from_windio on the same IEA file."""
    say(f"\n(l) the users' blades, {USER_ELEMENTS} elements, {USER_MODES} modes, warm, median of "
        f"{run.repeats}; load average {load_average()}")
    paper = symblade.princeton_blade(BLADE_CASE)
    t_paper, _, _ = timed(lambda: symblade.solve(paper, SPEED_HZ, USER_ELEMENTS, USER_MODES),
                          run.repeats)
    say(f"    the paper blade {BLADE_CASE} at {SPEED_HZ:g} Hz, {USER_MODES} modes: "
        f"{fmt_time(t_paper)}")
    # the targets: DTU at most 20 ms; IEA at most 30 ms and 3.5x the paper blade's solve
    targets = {"DTU": (20e-3, None), "IEA": (30e-3, 3.5)}
    times = {}
    for name, (blade, rpm) in user_blades().items():
        t_solve, runs, result = timed(lambda: symblade.solve(blade, rpm / 60.0, USER_ELEMENTS,
                                                             USER_MODES), run.repeats)
        times[name] = t_solve
        steady = result.equilibrium
        target, ratio_limit = targets[name.split()[0]]
        ratio = t_solve / t_paper
        say(f"    {name} at {rpm:g} rpm: {fmt_time(t_solve)} (min {fmt_time(min(runs))}; "
            f"{t_solve / t_paper:.2f}x the paper blade; steady state "
            f"{len(steady.load_factors)} load steps, {steady.iterations} Newton iterations); "
            f"f = {np.array2string(result.frequencies_hz[:4], precision=4)} Hz ...")
        run.rows.append((f"(l) {name}, {rpm:g} rpm, {USER_ELEMENTS} el., {USER_MODES} modes, "
                         "warm", fmt_time(t_solve), f"the paper blade {BLADE_CASE}, "
                         f"{USER_MODES} modes", fmt_time(t_paper),
                         f"{ratio:.2f}x the paper blade; the steady state kept "
                         f"by value ({steady.iterations} Newton iterations on the first solve)",
                         f"<= {fmt_time(target)}" + (f" and <= {ratio_limit:g}x the paper blade"
                                                     if ratio_limit else ""),
                         t_solve <= target and (ratio_limit is None or ratio <= ratio_limit)))
        t_fresh, runs, _ = timed(afresh(lambda: symblade.solve(blade, rpm / 60.0, USER_ELEMENTS,
                                                                USER_MODES)), run.repeats)
        say(f"    {name}, the steady state solved afresh each time: {fmt_time(t_fresh)} (min "
            f"{fmt_time(min(runs))}; {t_fresh / t_paper:.2f}x the paper blade)")
        fresh_ratio = t_fresh / t_paper
        run.rows.append((f"(l) the same, its steady state solved afresh (Newton's method from "
                         "the straight blade)", fmt_time(t_fresh), f"the paper blade "
                         f"{BLADE_CASE}, {USER_MODES} modes", fmt_time(t_paper),
                         f"{fresh_ratio:.2f}x the paper blade; {steady.iterations} Newton "
                         "iterations", f"<= {fmt_time(target)}" + (
                             f" and <= {ratio_limit:g}x the paper blade" if ratio_limit else ""),
                         t_fresh <= target and (ratio_limit is None
                                                or fresh_ratio <= ratio_limit)))
    iea_name = next(name for name in times if name.startswith("IEA"))
    try:
        from pybmodes.models import RotatingBlade

        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            model = RotatingBlade.from_windio(symblade.data_path("IEA-15-240-RWT.yaml"),
                                              n_span=USER_ELEMENTS + 1, rot_rpm=IEA_RPM)
            t_pyb, _, _ = timed(lambda: model.run(n_modes=USER_MODES, check_model=False),
                                run.repeats)
    except Exception as error:  # noqa: BLE001
        say(f"    pybmodes RotatingBlade.from_windio: not available ({type(error).__name__}: "
            f"{error})")
        return
    ratio = t_pyb / times[iea_name]
    say(f"    pybmodes RotatingBlade.from_windio(n_span={USER_ELEMENTS + 1}, rot_rpm={IEA_RPM:g}) "
        f".run(n_modes={USER_MODES}, check_model=False), {USER_ELEMENTS} elements: "
        f"{fmt_time(t_pyb)}; pybmodes / symblade = {ratio:.2f} (pybmodes: a BModes-type "
        "Euler-Bernoulli beam on the straight axis, no Coriolis terms, about the undeformed "
        "blade)")
    run.rows.append((f"(l) {iea_name} against pybmodes on the same file", fmt_time(times[iea_name]),
                     "pybmodes RotatingBlade.from_windio (straight, no Coriolis)",
                     fmt_time(t_pyb), f"pybmodes / symblade = {ratio:.2f}",
                     "pybmodes / symblade >= 1.5", ratio >= 1.5))


def bench_user_campbell(run: Run):
    """(m) 13-speed Campbell diagrams of the users' blades (fan_diagram about each speed's
    deformed steady state, warm-started from the speed before)."""
    say(f"\n(m) {CAMPBELL_SPEEDS}-speed Campbell diagrams of the users' blades, "
        f"{USER_ELEMENTS} elements, {USER_MODES} branches; load average {load_average()}")
    for name, (blade, rpm) in user_blades().items():
        speeds = np.linspace(0.0, 12.0, CAMPBELL_SPEEDS) / 60.0

        def fan():
            return fan_diagram(blade, speeds, USER_ELEMENTS, USER_MODES, progress=False)

        t_fan, runs, result = timed(fan, 1 if run.args.quick else 3)
        t_fresh, fresh_runs, _ = timed(afresh(fan), 1 if run.args.quick else 3)
        iterations = sum(r.equilibrium.iterations for r in result.results)
        say(f"    {name}, 0 .. 12 rpm: {fmt_time(t_fan)} (min {fmt_time(min(runs))}; "
            f"{fmt_time(t_fan / len(result.rotor_speeds_hz))} a speed, "
            f"{len(result.rotor_speeds_hz)} speeds solved, {iterations} Newton iterations)")
        say(f"    the same, its steady states solved afresh: {fmt_time(t_fresh)} (min "
            f"{fmt_time(min(fresh_runs))})")
        judged = name.startswith("DTU")  # (the 0.2 s target is the DTU blade's)
        run.rows.append((f"(m) {name}, {CAMPBELL_SPEEDS}-speed Campbell diagram (0-12 rpm), "
                         f"{USER_ELEMENTS} el., {USER_MODES} branches, repeated", fmt_time(t_fan),
                         "-", "-", f"{fmt_time(t_fan / len(result.rotor_speeds_hz))} a speed; "
                         f"steady states kept ({iterations} Newton iterations on the first)",
                         "< 0.2 s" if judged else "-", t_fan < 0.2 if judged else None))
        run.rows.append(("(m) the same, its steady states solved afresh", fmt_time(t_fresh),
                         "-", "-", f"{fmt_time(t_fresh / len(result.rotor_speeds_hz))} a speed; "
                         f"{iterations} Newton iterations", "< 0.2 s" if judged else "-",
                         t_fresh < 0.2 if judged else None))


# every item by name, in the order of a full run (bench_profile closes it)
ITEMS = ("one_solve", "blas_threads", "fan", "sparse_vs_dense", "scaling", "cold_start",
         "generate_check", "peak_memory", "sweep", "shear", "deformed_solve", "deformed_fan",
         "rotor_steady_state", "operating", "damping_zero", "damping", "user_blades",
         "user_campbell", "reduced_fan", "aeroelastic", "wing_aeroelastic",
         "flutter_sweep")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer repeats (a trial run)")
    parser.add_argument("--out", default=None,
                        help="the report to write (default docs/performance.md; with --items "
                             "none unless given)")
    parser.add_argument("--items", nargs="+", choices=ITEMS, default=None, metavar="ITEM",
                        help="run only these items (pybmodes is then not a baseline unless "
                             "one_solve runs first)")
    parser.add_argument("--blas-threads", default="1",
                        help="BLAS threads for all measurements (default 1; 'default': leave the "
                             "environment unchanged); item (a') compares with the default")
    args = parser.parse_args(argv)
    repeats = 3 if args.quick else 15
    logging.getLogger("pybmodes").setLevel(logging.ERROR)

    info = machine_info()
    say("symblade benchmarks")
    for key, value in info.items():
        say(f"  {key}: {value}")
    run = Run(args, repeats, symblade.princeton_blade(BLADE_CASE))
    for name in args.items or ITEMS:
        globals()[f"bench_{name}"](run)
    if args.items and args.out is None:  # a partial run: the rows printed, no report
        for row in run.rows:
            say(" | ".join(str(v) for v in row))
        return 0
    profile = bench_profile(run)

    info["load average (1, 5, 15 min) at the end"] = load_average()
    run.notes.append("The machine is shared (another engineer's jobs may run at the same time); "
                     "the load averages at start and end are in the machine section.  Timings of "
                     "symblade and of its baseline were taken alternately in (a) and (b), so a "
                     "change of load affects both.")
    if BLAS_THREADS != "default":
        run.notes.append(f"All items ran with {', '.join(BLAS_ENV)}={BLAS_THREADS}; (a') "
                         "compares with the BLAS library's default thread count.  The dense eig "
                         "baseline of (c) could use more than one core with more BLAS threads.")
    out = args.out or str(ROOT / "docs" / "performance.md")
    write_report(pathlib.Path(out), info, run.rows, run.notes, profile, repeats)
    say(f"\nwrote {out}")
    return 0


# The sections this script writes; every other section of docs/performance.md (measured by
# hand, or by a run of some ``--items`` alone, as each says) is kept as it is.
WRITTEN_SECTIONS = ("## Machine", "## Results", "## Targets", "## Notes",
                    "## Where the time of one ")


def _kept_sections(path: pathlib.Path) -> tuple:
    """The headings and lines of the sections of the report at ``path`` this script does not
    write (each up to the next section), if any."""
    if not path.exists():
        return (), []
    lines = path.read_text().splitlines()
    starts = [k for k, line in enumerate(lines) if line.startswith("## ")] + [len(lines)]
    headings, kept = [], []
    for start, end in zip(starts, starts[1:]):
        if not lines[start].startswith(WRITTEN_SECTIONS):
            headings.append(lines[start])
            section = lines[start:end]
            while not section[-1].strip():  # (one blank line between sections, not one more a run)
                section.pop()
            kept += [""] + section
    return tuple(headings), kept


def write_report(path: pathlib.Path, info, rows, notes, profile, repeats):
    def met(value):
        return "n/a" if value is None else ("**met**" if value else "**not met**")

    headings, kept = _kept_sections(path)
    lines = ["# Performance", "",
             "Written by `python benchmarks/run.py`; every number below was measured in that run "
             "on this machine (nothing is copied from elsewhere), except the sections "
             + ", ".join(f'"{heading[3:]}"' for heading in headings)
             + ", measured as each says.  Times are medians of "
             f"repeated warm calls ({repeats} for single solves, fewer for large meshes and "
             "sweeps) unless stated; ratios compare with a baseline measured in the same run.",
             "", "## Machine", ""]
    lines += [f"- {key}: {value}" for key, value in info.items()]
    lines += ["", "## Results", "",
              "| item | symblade | baseline | baseline time | ratio / detail | target | status |",
              "|---|---|---|---|---|---|---|"]
    for item, ours, base_name, base, ratio, target, ok in rows:
        lines.append(f"| {item} | {ours} | {base_name} | {base} | {ratio} | {target} | "
                     f"{met(ok) if target != '-' else ''} |")
    targets = [(r[0], r[5], r[6]) for r in rows if r[5] != "-"]
    lines += ["", "## Targets", ""]
    lines += [f"- {item}: target {target}: {met(ok)}" for item, target, ok in targets]
    lines += ["", "## Notes", ""]
    lines += [f"- {note}" for note in notes]
    lines += ["", f"## Where the time of one {N_ELEMENTS}-element solve goes", "",
              "cProfile, per solve (profiling overhead included, so the total is above the "
              "warm median of (a)):", "", "| part | calls per solve | time per solve |",
              "|---|---|---|"]
    for title, calls, seconds in profile:
        calls_text = f"{calls:.1f}" if math.isfinite(calls) else ""
        indent = "&nbsp;" * 2 * (len(title) - len(title.lstrip()))
        lines.append(f"| {indent}{title.strip()} | {calls_text} | {fmt_time(seconds)} |")
    lines += [line.rstrip() for line in kept]
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    sys.exit(main())
