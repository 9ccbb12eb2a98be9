"""Compile every kernel up front (``symblade warm-up``): small solves that together take each
path a user's solve can take, so that the first real solve after an install loads its kernels
from the cache (symblade.kernel_cache) instead of compiling them.

Without it each kernel compiles on first use, the first solve paying for the kernels it uses
only; this is for installers and shared machines that want to pay it once, up front."""
from __future__ import annotations

import time
from dataclasses import replace


def _span_varying():
    from .analysis.modal import solve
    from .io.formats import read_blade_file
    from .io.shipped import data_path

    solve(read_blade_file(data_path("Test01_nonunif_blade.bmi")).blade, 1.0, 16, 6)


def _uniform_orders():
    from .analysis.modal import solve
    from .fem.blade import princeton_blade
    from .fem.kernels import orders

    for order in orders():
        solve(princeton_blade("IV"), 1.0, 8, 6, order=order)


def _tip_body_and_root():
    from .analysis.modal import solve
    from .fem.blade import Root, TipMass, princeton_blade

    blade = replace(princeton_blade("I"), tip_mass=TipMass(5.0, (0.1, 0.02, 0.01),
                                                             (0.2, 0.1, 0.1, 0.0, 0.0, 0.0)))
    solve(blade, 1.0, 8, 6)
    solve(replace(princeton_blade("I"), root=Root.hinge(flap_spring=1e4)), 1.0, 8, 6)


def _large_meshes():
    from .analysis.modal import solve
    from .fem.blade import princeton_blade

    solve(princeton_blade("IV"), 1.0, 4096, 18)


def _deformed_state():
    from .analysis.modal import solve
    from .analysis.statics import static_equilibrium
    from .fem.blade import TipMass, princeton_blade

    blade = princeton_blade("IV")
    static_equilibrium(blade, 2.0, 16)
    solve(blade, 2.0, 16, 6, equilibrium="deformed")
    solve(replace(blade, tip_mass=TipMass(5.0, (0.1, 0.02, 0.01))), 2.0, 16, 6,
          equilibrium="deformed")


def _curved_axis():
    from .analysis.modal import solve
    from .io.formats import read_blade_file
    from .io.shipped import data_path

    solve(read_blade_file(data_path("IEA-15-240-RWT.yaml")).blade, 0.1, 16, 6)


def _fan():
    from .analysis.fan import fan_diagram
    from .fem.blade import princeton_blade

    fan_diagram(princeton_blade("I"), [0.0, 1.0, 2.0], 8, 4, threads=1, progress=False)


def _aeroelastic():
    from .aero.sections import Aerodynamics
    from .analysis.aeroelastic import aeroelastic_solve
    from .fem.blade import princeton_blade

    aerodynamics = Aerodynamics.thin_airfoil(chord=0.5, aerodynamic_center=(0.125, 0.0))
    for unsteady in ("quasi-steady", "finite-state"):
        aeroelastic_solve(princeton_blade("I"), aerodynamics, flow_speed=20.0, n_elements=4,
                          n_modes=4, unsteady=unsteady)


STEPS = (("a span-varying blade file (BModes Test01)", _span_varying),
         ("uniform sections, every axial/twist order", _uniform_orders),
         ("a tip body, a hinged root", _tip_body_and_root),
         ("large meshes (block Krylov, nested iteration)", _large_meshes),
         ("statics and the deformed steady state", _deformed_state),
         ("a curved reference axis (WindIO IEA 15 MW)", _curved_axis),
         ("a fan diagram", _fan),
         ("aeroelastic modes (quasi-steady and finite-state strips)", _aeroelastic))


def warm_up(report=print) -> float:
    """Run STEPS, calling ``report(line)`` after each with its time; the total time [s]."""
    import warnings

    from .analysis.parallel_compile import compile_every_solve
    from .kernel_cache import cache_directory

    compile_every_solve()  # (no solve runs uncompiled: the point is to compile them)
    report(f"kernel cache: {cache_directory()}")  # (a warning here if it cannot be written)
    start = time.perf_counter()
    for k, (what, step) in enumerate(STEPS, 1):
        began = time.perf_counter()
        with warnings.catch_warnings():  # the steps' own warnings are no news to an installer
            warnings.simplefilter("ignore")
            step()
        report(f"[{k}/{len(STEPS)}] {what}: {time.perf_counter() - began:.1f} s")
    return time.perf_counter() - start
