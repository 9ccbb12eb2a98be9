"""The eigenvalues of a fixed set of solves, stored so that a change that moves them is seen.

Each case is a solve the benchmarks or the validation pages rest on: the paper's cases at 6 Hz
(the undeformed linearisation, and case IV about its deformed steady state), the curved users'
blades (DTU 10 MW from its htc file, IEA 15 MW from WindIO, about their steady states), and the
aeroelastic solves (the Goland wing in its freestream, the paper's case I in hover, both wake
models).  ``python tests/frozen_results.py`` rewrites tests/data/frozen_results.csv from the
code as it stands: only after a change whose effect on these numbers is understood and said
(in the commit message), never to make tests/test_frozen_results.py pass.
"""
import csv
import sys
from pathlib import Path

import numpy as np

PATH = Path(__file__).resolve().parent / "data" / "frozen_results.csv"


def _eigenvalues(result) -> np.ndarray:
    """lambda [1/s] of a ModalResult: its own, or i omega where the solver is Hermitian."""
    if result.eigenvalues is not None:
        return np.asarray(result.eigenvalues, dtype=complex)
    return 2j * np.pi * np.asarray(result.frequencies_hz)


def _paper(case, equilibrium="undeformed"):
    import symblade

    return _eigenvalues(symblade.solve(symblade.princeton_blade(case), 6.0, 64, 18,
                                       equilibrium=equilibrium))


def _dtu():
    import dataclasses

    import symblade

    blade = symblade.read_hawc2_htc(symblade.data_path("DTU_10MW_RWT.htc")).blade()
    return _eigenvalues(symblade.solve(dataclasses.replace(blade, damping=None), 10.0 / 60.0,
                                       64, 10))


def _iea():
    import symblade

    blade = symblade.read_windio(symblade.data_path("IEA-15-240-RWT.yaml")).blade
    return _eigenvalues(symblade.solve(blade, 7.0 / 60.0, 64, 10))


def _goland(unsteady):
    import symblade
    from symblade.reports.flutter import goland_wing

    blade, aerodynamics = goland_wing()
    return _eigenvalues(symblade.aeroelastic_solve(blade, aerodynamics, flow_speed=140.0,
                                                   air_density=1.02, n_elements=16, n_modes=4,
                                                   unsteady=unsteady))


def _hover(unsteady):
    import symblade
    from symblade.reports.paper_stability import paper_aerodynamics

    return _eigenvalues(symblade.aeroelastic_solve(symblade.princeton_blade("I"),
                                                   paper_aerodynamics(), rotor_speed_hz=6.0,
                                                   n_elements=16, n_modes=8, unsteady=unsteady))


# name -> (the solve giving its eigenvalues [1/s], the relative tolerance |d lambda| / |lambda|):
# the structural solves' eigenvalues to the 1e-10 the frequencies must keep; the aeroelastic
# ones to 1e-9, their solvers' certification (a relative residual of some 1e-10)
CASES = {
    "paper I, 6 Hz, 64 el.": (lambda: _paper("I"), 1e-10),
    "paper II, 6 Hz, 64 el.": (lambda: _paper("II"), 1e-10),
    "paper III, 6 Hz, 64 el.": (lambda: _paper("III"), 1e-10),
    "paper IV, 6 Hz, 64 el.": (lambda: _paper("IV"), 1e-10),
    "paper IV, 6 Hz, 64 el., deformed": (lambda: _paper("IV", "deformed"), 1e-10),
    "DTU 10 MW htc, 10 rpm, 64 el.": (_dtu, 1e-10),
    "IEA 15 MW WindIO, 7 rpm, 64 el.": (_iea, 1e-10),
    "Goland wing, 140 m/s, finite-state, 16 el.": (lambda: _goland("finite-state"), 1e-9),
    "Goland wing, 140 m/s, quasi-steady, 16 el.": (lambda: _goland("quasi-steady"), 1e-9),
    "paper I hover, 6 Hz, finite-state, 16 el.": (lambda: _hover("finite-state"), 1e-9),
    "paper I hover, 6 Hz, quasi-steady, 16 el.": (lambda: _hover("quasi-steady"), 1e-9),
}


def stored() -> dict:
    """name -> the stored eigenvalues (complex, 1/s), in the solve's order."""
    values = {}
    with open(PATH, newline="") as handle:
        for row in csv.DictReader(handle):
            values.setdefault(row["case"], []).append(
                complex(float(row["eigenvalue_real"]), float(row["eigenvalue_imag"])))
    return {name: np.array(v) for name, v in values.items()}


def write(path=PATH) -> None:
    with open(path, "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(["case", "mode", "eigenvalue_real", "eigenvalue_imag"])
        for name, (solve, _) in CASES.items():
            for k, value in enumerate(np.asarray(solve(), dtype=complex), start=1):
                writer.writerow([name, k, repr(float(value.real)), repr(float(value.imag))])


if __name__ == "__main__":
    write(Path(sys.argv[1]) if len(sys.argv) > 1 else PATH)
    print(f"wrote {PATH if len(sys.argv) == 1 else sys.argv[1]}")
