"""The flutter validation: the Goland wing as a symblade blade, its flutter boundary for each
reading of the sources' pitch inertia, and the markdown of docs/validation-flutter.md.

The Goland wing (Goland, "The flutter of a uniform cantilever wing", J. Appl. Mech. 12(4),
A197-A208, 1945; the data as Bisplinghoff, Ashley and Halfman, Aeroelasticity, 1955, sect. 9.3
give them): a uniform cantilever, 6.096 m span, 1.8288 m chord, elastic axis at 33 % chord,
centre of gravity at 43 %, EI = 9.77e6 N m^2, GJ = 0.987e6 N m^2, 35.71 kg/m and a pitch inertia
of 8.64 kg m; thin-airfoil strips, lift slope 2 pi, the aerodynamic centre at the quarter chord.
As a blade: the pitch axis B on the elastic axis (shear and neutral axes there), the centre of
gravity 0.10 c aft of it (eta_M = -0.18288 m, eta toward the leading edge), A 0.08 c ahead
(eta_A = +0.146304 m).  Rotary inertia of the flap bending is left out (the section's flap mass
moment negligible), as in Goland's and the assumed-modes calculations; the chordwise bending
and the extension are made stiff (100 and 1e4 times the flap bending stiffness per c^2) so that
their modes lie above the ones that flutter.

The 8.64 kg m is read about the elastic axis (INERTIA_READINGS[0]), about the centre of gravity
or about the mid-chord; the parallel-axis theorem gives the inertia about the elastic axis
(``pitch_inertia_about_elastic_axis``).
"""
from __future__ import annotations

import math

import numpy as np

from ..errors import InputError

GOLAND = dict(span=6.096, chord=1.8288, elastic_axis_chord=0.33, gravity_chord=0.43,
              bending_stiffness=9.77e6, torsion_stiffness=0.987e6, mass=35.71, inertia=8.64,
              air_density=1.02)
INERTIA_READINGS = ("elastic axis", "centre of gravity", "mid-chord")
# the flap mass moment standing for "no rotary inertia of the flap bending" [kg m]
NEGLIGIBLE_MASS_MOMENT = 1e-9
GOLAND_SPEEDS = tuple(float(v) for v in np.linspace(100.0, 180.0, 17))  # m/s

# Published values, each with where it comes from and what it was computed with.
PUBLISHED = (
    dict(source="Goland 1945 (J. Appl. Mech. 12(4) A197), exact modes, Theodorsen strips",
         speed=137.2, omega=70.7,
         note="as the literature quotes it; the data in Bisplinghoff-Ashley-Halfman's units "
              "(as transcribed in a public MATLAB k-method script: I_y = 1.943 slug ft^2/ft "
              "'about elastic axis' = 8.64 kg m, density 0.002378 slug/ft^3 = 1.225 kg/m^3)"),
    dict(source="Patil, Hodges and Cesnik 2001, intrinsic beam, finite-state strips",
         speed=(135.4, 137.0), omega=70.0,
         note="rho = 1.02 kg/m^3; the range as quoted, not re-read here"),
    dict(source="Palacios and Epureanu 2011, lifting line (as quoted by Aeroelasticity.jl)",
         speed=141.0, omega=69.8, note="lift slope 0.85 x 2 pi, GJ = 0.99e6 N m^2"),
    dict(source="byuflowlab/Aeroelasticity.jl docs/src/literate/goland.jl (GXBeam + Peters "
                "6 states)", speed=140.0, omega=69.7,
         note="i11 = 8.64 kg m 'moment of inertia about elastic axis', rho = 1.02 kg/m^3, "
              "lift slope 0.85 x 2 pi, GJ = 0.99e6 N m^2 (an older version: 69.0 rad/s)"),
)


SOURCES = (
    "Sources read for this page: github.com/byuflowlab/Aeroelasticity.jl, "
    "docs/src/literate/goland.jl (the Goland example of the GXBeam family; GXBeam.jl's own "
    "docs/src hold no Goland example in the copy searched): `i11 = 8.64 # kg*m (moment of "
    "inertia about elastic axis)`, GJ = 0.99e6 N m^2, lift slope 0.85 x 2 pi, 1.02 kg/m^3, "
    "flutter at 140 m/s and 69.0 or 69.7 rad/s by version, against Palacios and Epureanu's "
    "141 m/s and 69.8 rad/s.  github.com/luizpancini/AeroBeams.jl, "
    "test/examples/GolandWingFlutter.jl: the parameters of Palacios and Epureanu (AIAA "
    "2011-1917), `rhoIs = 8.64` with the centre-of-gravity offset e2 given beside it, the "
    "standard atmosphere at 1867 m (about 1.02 kg/m^3), Peters' 6 inflow states.  A public "
    "MATLAB k-method script after Bisplinghoff-Ashley-Halfman (citing Goland 1945 and Allen and "
    "Camberos, AIAA SDM 2009) with the data in slug-ft units: m = 0.746 slug/ft (35.7 kg/m), "
    "S_y = 0.447 slug (6.52 kg = m x 0.10 c), `Iy = 1.943 % Inertia of wing about elastic "
    "axis` (8.64 kg m), 0.002378 slug/ft^3 (sea level).  Goland 1945 and Patil, Hodges and "
    "Cesnik 2001 were not read here; their values are the ones the literature quotes.")


def pitch_inertia_about_elastic_axis(reading: str, wing=GOLAND) -> float:
    """The pitch inertia about the elastic axis [kg m] when ``wing['inertia']`` is taken about
    ``reading`` (one of INERTIA_READINGS), by the parallel-axis theorem."""
    c, m, given = wing["chord"], wing["mass"], wing["inertia"]
    to_gravity = (wing["gravity_chord"] - wing["elastic_axis_chord"]) * c
    if reading == "elastic axis":
        return given
    if reading == "centre of gravity":
        return given + m * to_gravity ** 2
    if reading == "mid-chord":
        return given - m * ((wing["gravity_chord"] - 0.5) * c) ** 2 + m * to_gravity ** 2
    raise InputError(f"inertia reading must be one of {INERTIA_READINGS}, got {reading!r}")


def goland_wing(reading: str = "elastic axis", wing=GOLAND, lift_slope: float = 2 * math.pi):
    """(blade, aerodynamics): the Goland wing (module docstring) with its pitch inertia read
    about ``reading``."""
    from ..aero.sections import Aerodynamics
    from ..fem.blade import Blade, Section

    c, m = wing["chord"], wing["mass"]
    to_gravity = (wing["gravity_chord"] - wing["elastic_axis_chord"]) * c
    about_gravity = pitch_inertia_about_elastic_axis(reading, wing) - m * to_gravity ** 2
    bending = wing["bending_stiffness"]
    section = Section(mass_per_length=m, EA=1e4 * bending / c ** 2, EI_flap=bending,
                      EI_lag=100.0 * bending, GJ=wing["torsion_stiffness"],
                      mass_inertia_flap=NEGLIGIBLE_MASS_MOMENT,
                      mass_inertia_lag=about_gravity - NEGLIGIBLE_MASS_MOMENT,
                      center_of_gravity=(-to_gravity, 0.0))
    blade = Blade(length=wing["span"], section=section)
    ahead = (wing["elastic_axis_chord"] - 0.25) * c
    aerodynamics = Aerodynamics.thin_airfoil(chord=c, aerodynamic_center=(ahead, 0.0),
                                             lift_slope=lift_slope)
    return blade, aerodynamics


def goland_flutter(reading: str = "elastic axis", air_density: float = GOLAND["air_density"],
                   speeds=GOLAND_SPEEDS, n_elements: int = 32, n_modes: int = 4,
                   unsteady: str = "finite-state", **solve_options):
    """symblade.flutter_boundary of the Goland wing read about ``reading``."""
    from ..analysis.flutter import flutter_boundary

    blade, aerodynamics = goland_wing(reading)
    return flutter_boundary(blade, aerodynamics, np.asarray(speeds), air_density=air_density,
                            n_elements=n_elements, n_modes=n_modes, unsteady=unsteady,
                            **solve_options)


SWEEP_FIGURE_SPEEDS = tuple(float(v) for v in np.arange(50.0, 201.0, 10.0))  # m/s
SWEEP_FIGURE_NOTE = ("8.64 kg m about the elastic axis, 1.02 kg/m^3, finite-state, 16 "
                     "elements, 4 branches, 50 to 200 m/s in steps of 10 m/s")


def sweep_figure(path) -> None:
    """The V-g and V-f figure of the Goland wing's flutter sweep (SWEEP_FIGURE_NOTE), as PNG."""
    import matplotlib

    matplotlib.use("Agg")
    found = goland_flutter("elastic axis", GOLAND["air_density"], SWEEP_FIGURE_SPEEDS,
                           n_elements=16)
    found.plot(title="Goland wing").savefig(path, dpi=110)


def symblade_rows(densities=(GOLAND["air_density"], 1.225), n_elements: int = 32,
                  unsteady: str = "finite-state") -> list:
    """One row per (reading, density): symblade's flutter speed [m/s] and frequency [rad/s]."""
    rows = []
    for reading in INERTIA_READINGS:
        for density in densities:
            found = goland_flutter(reading, density, n_elements=n_elements, unsteady=unsteady)
            rows.append(dict(reading=reading, air_density=density,
                             speed=found.speed if found.found else None,
                             omega=2 * math.pi * found.frequency_hz if found.found else None,
                             label=found.label, reason=found.reason))
    return rows


CONVERGENCE_ELEMENTS = (4, 8, 16, 32, 64)
CONVERGENCE_WAKE_POINTS = (1, 2, 3, 4)  # the wake states' Gauss points per element
CONVERGENCE_TOLERANCE = 1e-7  # m/s: the crossing refined below the changes it shows


def convergence_rows(reading: str = "elastic axis", air_density: float = GOLAND["air_density"],
                     elements=CONVERGENCE_ELEMENTS, wake_points=CONVERGENCE_WAKE_POINTS,
                     wake_elements: int = 16, speeds=GOLAND_SPEEDS) -> dict:
    """The finite-state flutter speed [m/s] and frequency [rad/s] of the Goland wing read about
    ``reading``: "mesh", one row per number of elements (3 wake points per element), and
    "wake", one row per number of wake points per element on ``wake_elements`` elements; each
    crossing searched along ``speeds`` [m/s] and refined to CONVERGENCE_TOLERANCE."""
    def row(n_elements, points):
        found = goland_flutter(reading, air_density, speeds, n_elements=n_elements,
                               wake_points=points, tolerance=CONVERGENCE_TOLERANCE)
        if not found.found:
            raise InputError(f"the Goland wing on {n_elements} elements, {points} wake points: "
                             f"{found.reason}")
        return dict(n_elements=n_elements, wake_points=points, speed=found.speed,
                    omega=2 * math.pi * found.frequency_hz)

    return dict(mesh=[row(n, 3) for n in elements],
                wake=[row(wake_elements, k) for k in wake_points])


def observed_orders(values) -> list:
    """log2 of the ratio of successive changes of a sequence on meshes halved each step: the
    order p of an error C h^p (None where a change is zero)."""
    changes = np.abs(np.diff(np.asarray(values, dtype=float)))
    return [None if b == 0.0 or a == 0.0 else float(math.log2(a / b))
            for a, b in zip(changes[:-1], changes[1:])]


def convergence_markdown(rows: dict) -> list:
    """The lines of the convergence section of docs/validation-flutter.md."""
    mesh, wake = rows["mesh"], rows["wake"]
    orders = [None, None] + observed_orders([r["speed"] for r in mesh])
    lines = ["## Convergence of symblade's flutter speed", "",
             "The Goland wing, 8.64 kg m about the elastic axis, 1.02 kg/m^3, finite-state "
             "(Jones' two states at each wake point), the crossing refined to "
             f"{CONVERGENCE_TOLERANCE:g} m/s (`symblade.reports.flutter.convergence_rows`).  In "
             "the mesh (3 wake points per element; the order p from three successive meshes, "
             "log2 of the ratio of their changes; expected 4, the bending's Hermite cubics "
             "giving eigenvalue errors O(h^4), the twist's cubics O(h^6)):", "",
             "| elements | flutter speed [m/s] | flutter frequency [rad/s] | change [m/s] | "
             "order p |", "|---:|---:|---:|---:|---:|"]
    for k, row in enumerate(mesh):
        change = "" if k == 0 else f"{row['speed'] - mesh[k - 1]['speed']:+.3e}"
        order = "" if orders[k] is None else f"{orders[k]:.2f}"
        lines.append(f"| {row['n_elements']} | {row['speed']:.6f} | {row['omega']:.5f} | "
                     f"{change} | {order} |")
    lines += ["", f"In the wake states' Gauss points per element ({wake[0]['n_elements']} "
              "elements; two states at each):", "",
              "| points per element | wake states | flutter speed [m/s] | flutter frequency "
              "[rad/s] | change [m/s] |", "|---:|---:|---:|---:|---:|"]
    for k, row in enumerate(wake):
        change = "" if k == 0 else f"{row['speed'] - wake[k - 1]['speed']:+.3e}"
        lines.append(f"| {row['wake_points']} | {2 * row['wake_points'] * row['n_elements']} | "
                     f"{row['speed']:.6f} | {row['omega']:.5f} | {change} |")
    return lines


def _number(value, digits=2):
    return "n/a" if value is None or not math.isfinite(value) else f"{value:.{digits}f}"


def validation_markdown(oracle_rows: list, symblade_rows_=None, sources_note: str = "",
                        convergence=None, figure: str | None = None) -> str:
    """docs/validation-flutter.md: the published values, the independent assumed-modes oracle
    (``oracle_rows``: dicts with reading, air_density, inertia, theodorsen_speed,
    theodorsen_omega, jones_speed, jones_omega, quasi_steady_speed) and symblade's (rows of
    ``symblade_rows``; None: not computed, said in the table), given ``convergence`` (as
    ``convergence_rows``) the flutter speed's convergence, and given ``figure`` (its path
    relative to the page) the figure of ``sweep_figure``."""
    lines = ["# Validation: flutter of the Goland wing", "",
             "Written by `PYTHONPATH=. python tests/aeroelastic_oracle.py docs/validation-flutter.md` "
             "(the oracle's numbers from tests/aeroelastic_oracle.py, symblade's from "
             "`symblade.reports.flutter.symblade_rows`); do not edit by hand.", "",
             "The wing: " + ", ".join(f"{k} {v}" for k, v in GOLAND.items()) +
             " (SI units; chord positions as fractions of the chord from the leading edge).", "",
             "## Published values", "",
             "| source | flutter speed [m/s] | flutter frequency [rad/s] | what it used |",
             "|---|---:|---:|---|"]
    for row in PUBLISHED:
        speed = row["speed"]
        speed = f"{speed[0]:.1f}-{speed[1]:.1f}" if isinstance(speed, tuple) else f"{speed:.1f}"
        omega = f"about {row['omega']:.0f}" if isinstance(row["speed"], tuple) else \
            f"{row['omega']:.1f}"
        lines.append(f"| {row['source']} | {speed} | {omega} | {row['note']} |")
    lines += ["", "## The pitch inertia: three readings of 8.64 kg m", "",
              "The inertia about the elastic axis when 8.64 kg m is taken about the elastic "
              "axis, the centre of gravity (0.10 c aft of it) or the mid-chord (0.07 c ahead of "
              "the centre of gravity), by the parallel-axis theorem.  The independent oracle: "
              "assumed modes (3 clamped-free bending modes, 3 torsion modes sin((2j-1) pi y / 2L), "
              "Gauss strips), Theodorsen's C(k) by the k-method, Jones' two-state Wagner "
              "approximation and quasi-steady strips (C = 1) as state-space eigenproblems.", "",
              "| reading | rho [kg/m^3] | I about EA [kg m] | Theodorsen speed [m/s] | "
              "Theodorsen omega [rad/s] | Jones speed [m/s] | Jones omega [rad/s] | "
              "quasi-steady speed [m/s] | symblade speed [m/s] | symblade omega [rad/s] |",
              "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    ours = {(r["reading"], r["air_density"]): r for r in (symblade_rows_ or [])}
    for row in oracle_rows:
        mine = ours.get((row["reading"], row["air_density"]))
        speed = _number(mine["speed"]) if mine else "not computed"
        omega = _number(mine["omega"]) if mine else "not computed"
        lines.append(f"| {row['reading']} | {row['air_density']:.3f} | {row['inertia']:.4f} | "
                     f"{_number(row['theodorsen_speed'])} | {_number(row['theodorsen_omega'])} | "
                     f"{_number(row['jones_speed'])} | {_number(row['jones_omega'])} | "
                     f"{_number(row['quasi_steady_speed'])} | {speed} | {omega} |")
    if sources_note:
        lines += ["", sources_note]
    if convergence is not None:
        lines += [""] + convergence_markdown(convergence)
    if figure:
        lines += ["", "## Damping and frequency against the flight speed", "",
                  f"symblade's sweep of the Goland wing ({SWEEP_FIGURE_NOTE}); unstable points in "
                  "red, the refined crossing dashed (`StabilityBoundary.plot`):", "",
                  f"![goland-flutter]({figure})"]
    lines += ["", SOURCES]
    return "\n".join(lines) + "\n"
