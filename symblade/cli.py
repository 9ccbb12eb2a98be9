"""Command line: ``symblade generate | modes | fan | elastodyn | paper | blades`` (``python -m
symblade ...`` too)."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .linalg.threads import THREADS


def _generate(args) -> int:
    from . import codegen
    from .errors import TheoryError
    from .fingerprint import theory_source_hash

    docs = None if args.no_docs else (Path(args.docs) if args.docs else codegen.default_docs_directory())
    try:
        stale = codegen.generate(check=args.check, docs=docs, full=args.full)
    except TheoryError as error:
        print(f"symblade generate: {error}", file=sys.stderr)
        return 2
    if args.check:
        if stale:
            print("generated files differ from what the theory produces now:")
            for path, why in stale.items():
                print(f"  {path}: {why}")
            print("run `symblade generate` and commit the result")
            return 1
        print(f"generated/ is up to date (theory hash {theory_source_hash()})")
        return 0
    for path, why in stale.items():
        print(f"wrote {path} ({why})")
    if not stale:
        print(f"nothing to do: generated/ is up to date (theory hash {theory_source_hash()})")
    return 0


# Python argument names in error messages, and the options the command line has for them
OPTION_NAMES = {"rotor_speeds_hz": "--start/--to/--steps", "rotor_speed_hz": "--rotor-speed",
                "n_elements": "--elements", "n_modes": "--modes", "mac_threshold": "--mac-threshold",
                "threads": "--threads", "order": "--order", "length": "--length",
                "main_set": "--set MAIN", "sub_set": "--set SUB"}


def _error(command, error) -> int:
    """One line on stderr, naming the command line's options rather than Python arguments."""
    import re

    message = re.sub(r"\b(" + "|".join(OPTION_NAMES) + r")\b(?=( must|=| =|\)))",
                     lambda m: OPTION_NAMES[m.group(1)], str(error))
    print(f"symblade {command}: {message}", file=sys.stderr)
    return 2


def _read(args):
    """The blade file of ``args.blade`` in any format (symblade.io.formats)."""
    from .io.formats import read_blade_file

    return read_blade_file(args.blade, hawc2_set=tuple(args.set), length=args.length,
                           hub_radius=args.hub_radius)


def _modes(args) -> int:
    from .analysis.modal import solve

    try:
        read = _read(args)
        blade = read.blade
        if args.rotor_speed is None:
            args.rotor_speed = read.rotor_speed_hz or 0.0
        result = solve(blade, args.rotor_speed, args.elements, args.modes, order=args.order,
                       equilibrium=args.equilibrium)
    except ValueError as error:
        return _error("modes", error)
    # the results first: a file that cannot be written must not cost the user the answer
    print(f"{args.blade}: n = {args.rotor_speed:g} Hz, {args.elements} elements, solver "
          f"{result.method}, {EQUILIBRIUM_TEXT[result.equilibrium_kind]}")
    print(f"{'mode':>4} {'frequency [Hz]':>15}  {'label':<9} {'k from':<6} {'flap':>6} {'lag':>6} "
          f"{'tors':>6} {'long':>6}")
    for k, (f, label, source, shares) in enumerate(zip(result.frequencies_hz, result.labels,
                                                       result.label_sources,
                                                       result.participation), 1):
        print(f"{k:>4} {f:15.4f}  {label:<9} {source:<6} " + " ".join(f"{s:6.3f}" for s in shares))
    print("label 'k. Kind': the kind by the largest energy share; k from the mode's shape (zero "
          "crossings + 1) or, where that is ambiguous for the kind, its rank in frequency (order)")
    from .io import results

    outputs = []
    if args.csv:
        outputs.append((args.csv, lambda: results.write_modes_csv(result, args.csv, args.force)))
    if args.netcdf:
        outputs.append((args.netcdf, lambda: results.write_netcdf(results.modes_dataset(result),
                                                                  args.netcdf, args.force)))
    return _write_outputs("modes", outputs)


def _output_error(command, path, error) -> str:
    """One line for a file that could not be written."""
    from .io.results import ResultsFileExists

    if isinstance(error, ResultsFileExists):
        return f"symblade {command}: {path} exists (use --force to replace it)"
    if isinstance(error, OSError) and error.strerror:
        return f"symblade {command}: cannot write {path}: {error.strerror}"
    return f"symblade {command}: cannot write {path}: {error}"


def _write_outputs(command, outputs) -> int:
    """Run each (path, write); a failure is one line on stderr and exit code 2, the other files
    are still written."""
    status = 0
    for path, write in outputs:
        try:
            write()
        except (OSError, ValueError) as error:  # ValueError: e.g. an image format unknown
            print(_output_error(command, path, error), file=sys.stderr)
            status = 2
        else:
            print(f"wrote {path}")
    return status


def _fan(args) -> int:
    import numpy as np

    from .analysis.fan import fan_diagram
    from .analysis.campbell import campbell_crossings, write_crossings_csv

    scale = 60.0 if args.rpm else 1.0  # speeds given in rpm or Hz
    unit = "rpm" if args.rpm else "Hz"
    try:
        if args.steps < 2 or not args.to > args.start:
            raise ValueError(f"--steps must be at least 2 and --to above --start, got --start "
                             f"{args.start:g} --to {args.to:g} --steps {args.steps}")
        blade = _read(args).blade
        speeds = np.linspace(args.start, args.to, args.steps) / scale
        fan = fan_diagram(blade, speeds, args.elements, args.modes, order=args.order,
                          mac_threshold=args.mac_threshold, threads=args.threads,
                          equilibrium=args.equilibrium)
        crossings = campbell_crossings(fan, args.orders)
    except ValueError as error:
        return _error("fan", error)
    refined = int((~fan.requested).sum())
    print(f"{len(fan.labels)} branches over {len(fan.rotor_speeds_hz)} speeds ({refined} inserted "
          f"by refinement), {EQUILIBRIUM_TEXT[fan.equilibrium_kind]}; least MAC between steps "
          f"{fan.minimum_mac:.3f}")
    print(f"{'branch':>7} " + " ".join(f"{n * scale:>9.3g}" for n in speeds[:: max(1, len(speeds) // 6)])
          + f"  [{unit}]")
    shown = [np.argmin(np.abs(fan.rotor_speeds_hz - n)) for n in speeds[:: max(1, len(speeds) // 6)]]
    for j, label in enumerate(fan.labels):
        print(f"{label:>7} " + " ".join(f"{fan.frequencies_hz[k, j]:9.4f}" for k in shown))
    if crossings:
        print("crossings: " + ", ".join(f"{c.branch} x {c.order}P at {c.rotor_speed_hz * scale:.4g} "
                                       f"{unit}" for c in crossings))
    from .io import results

    def plot():
        import matplotlib

        matplotlib.use("Agg")
        from .reports.campbell_plot import plot_campbell
        from .reports.plots import save

        figure = plot_campbell(fan, "per-rev" if args.per_rev else ("rpm" if args.rpm else "hz"),
                               args.orders, rated=args.rated / scale if args.per_rev and
                               args.rated else args.rated,
                               title=f"{Path(args.blade).name}: Campbell diagram")
        try:
            with results.atomic_output(args.plot, args.force) as temporary:
                save(figure, temporary)
        finally:
            import matplotlib.pyplot as plt

            plt.close(figure)

    outputs = []
    if args.csv:
        outputs.append((args.csv, lambda: results.write_fan_csv(fan, args.csv, args.force)))
    if args.netcdf:
        outputs.append((args.netcdf, lambda: results.write_netcdf(results.fan_dataset(fan),
                                                                  args.netcdf, args.force)))
    if args.plot:
        outputs.append((args.plot, plot))
    if args.crossings:
        def write_crossings():
            with results.atomic_output(args.crossings, args.force) as temporary:
                write_crossings_csv(crossings, temporary)

        outputs.append((args.crossings, write_crossings))
    return _write_outputs("fan", outputs)


def _elastodyn(args) -> int:
    from .analysis.elastodyn_shapes import elastodyn_fits
    from .io import results
    from .reports import elastodyn_report

    try:
        fits = elastodyn_fits(_read(args).blade, args.rpm / 60.0, args.elements, args.modes)
    except ValueError as error:
        return _error("elastodyn", error)
    section = elastodyn_report.mode_shapes_section(fits)
    print(f"{args.blade}: {args.rpm:g} rpm, {args.elements} elements")
    print("\n".join(elastodyn_report.quality_lines(fits)))
    outputs = []
    if args.out:
        def write():
            with results.atomic_output(args.out, args.force) as temporary:
                Path(temporary).write_text(section)

        outputs.append((args.out, write))
    else:
        print(section, end="")
    if args.tables:
        Path(args.tables).mkdir(parents=True, exist_ok=True)
        for name, path in elastodyn_report.shape_table_paths(fits, args.tables).items():
            def write_table(fit=fits[name], path=path):
                with results.atomic_output(path, args.force) as temporary:
                    elastodyn_report.write_shape_table(fit, temporary)

            outputs.append((path, write_table))
    return _write_outputs("elastodyn", outputs)


EQUILIBRIUM_TEXT = {"undeformed": "about the straight blade",
                    "deformed": "about the deformed steady state"}
EQUILIBRIUM_HELP = ("the state the modes are linearised about: undeformed (the straight blade, "
                    "pre-stressed, as the paper's tables; the default for straight blades) or "
                    "deformed (the geometrically exact blade about its steady state at each "
                    "rotor speed; the default for blades with a curved reference axis; --order "
                    "does not apply; blades with offsets of the centre of gravity deflect and "
                    "differ)")


def _equilibrium_option(parser) -> None:
    from .analysis.modal import EQUILIBRIA

    parser.add_argument("--equilibrium", choices=EQUILIBRIA, default=None,
                        help=EQUILIBRIUM_HELP)


def _file_options(parser) -> None:
    """The options of the commands that read a blade file of any format."""
    parser.add_argument("--set", type=int, nargs=2, default=(1, 1), metavar=("MAIN", "SUB"),
                        help="HAWC2 st file: the main set and sub set to read (default 1 1)")
    parser.add_argument("--length", type=float, default=None,
                        help="ElastoDyn or BeamDyn blade file: the blade length [m] (ElastoDyn: "
                             "TipRad - HubRad; default: from a main ElastoDyn or BeamDyn primary "
                             "file beside it)")
    parser.add_argument("--hub-radius", type=float, default=None,
                        help="ElastoDyn, BeamDyn or WindIO blade: the hub radius [m] (ElastoDyn: "
                             "HubRad; WindIO: default half the hub diameter)")


FILE_HELP = ("blade file: TOML (.toml), BModes (.bmi), HAWC2 model (.htc: blade1 along its "
             "c2_def), HAWC2 st, classic or FPM (.st, .dat; see --set), ElastoDyn or BeamDyn "
             "blade (.dat; see --length; BeamDyn along the axis of its primary file) or WindIO "
             "(.yaml, along its reference axis), the format told from the file")


def _paper(args) -> int:
    try:
        return _paper_files(args)
    except OSError as error:
        print(_output_error("paper", error.filename or args.out, error), file=sys.stderr)
        return 2


def _paper_files(args) -> int:
    from .reports import paper

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    rows = paper.seed_tables()
    if args.tables:
        unknown = sorted(set(args.tables) - {r["table"] for r in rows})
        if unknown:
            print(f"symblade paper: no table {unknown[0]} in the paper (1-12)", file=sys.stderr)
            return 2
        rows = [r for r in rows if r["table"] in args.tables]
    rows = paper.reproduce(rows=rows)
    paper.write_csv(rows, out / "tables.csv")
    markdown = paper.validation_markdown(rows)
    if args.validation_doc:
        Path(args.validation_doc).write_text(markdown)
        print(f"wrote {args.validation_doc}")
    markdown += "\n" + paper.columns_markdown(rows)
    if not args.no_figures:
        figures = paper.write_figures(out, rows, fan_steps=args.fan_steps)
        markdown += "\n" + paper.figures_markdown(figures)
        print(f"wrote {len(figures)} figures to {out}")
    (out / "report.md").write_text(markdown)
    print(f"wrote {out / 'tables.csv'} and {out / 'report.md'}")
    for table in sorted({r["table"] for r in rows if r["gyrblad_64"] is not None}):
        worst = max(abs(r["symblade_64_vs_gyrblad_64_pct"]) for r in rows if r["table"] == table)
        print(f"Table {table}: largest |symblade-64 / GYRBLAD-64 - 1| = {worst:.3f} %")
    return 0


def _blades(args) -> int:
    from .reports.real_blades import blades_markdown

    from .io.results import atomic_output

    markdown = blades_markdown()

    def write():  # a regenerated document: replacing the previous one is the point
        with atomic_output(args.out, overwrite=True) as temporary:
            Path(temporary).write_text(markdown)

    return _write_outputs("blades", [(args.out, write)])


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="symblade",
        description="Coupled eigenbehaviour of rotating elastic blades with cross-section offsets.")
    from . import __version__

    parser.add_argument("--version", action="version", version=f"symblade {__version__}")
    commands = parser.add_subparsers(dest="command", required=True)

    generate = commands.add_parser(
        "generate", help="derive the element matrices in SymPy and write the Numba kernels",
        description="Run the SymPy derivation and write generated/ (and docs/theory.md).")
    generate.add_argument("--check", action="store_true",
                          help="write nothing; exit 1 if generated/ differs from the theory")
    generate.add_argument("--docs", default=None,
                          help="directory for theory.md (default: the repository's docs/ when run "
                               "from a source tree)")
    generate.add_argument("--no-docs", action="store_true", help="do not write or check theory.md")
    generate.add_argument("--full", action="store_true",
                          help="derive every module, even those whose recorded inputs say "
                          "nothing changed (with --check: derive and compare, write nothing)")
    generate.set_defaults(run=_generate)

    modes = commands.add_parser("modes", help="eigenfrequencies and labels of one blade",
                                description="Solve one blade file at one rotor speed.")
    modes.add_argument("blade", help=FILE_HELP)
    modes.add_argument("--rotor-speed", type=float, default=None,
                       help="rotor speed n [Hz] (default: a BModes file's, else 0)")
    _file_options(modes)
    modes.add_argument("--elements", type=int, default=64, help="number of elements (default 64)")
    modes.add_argument("--modes", type=int, default=18, help="number of modes (default 18)")
    modes.add_argument("--order", type=int, default=3,
                       help="polynomial degree of the axial and twist fields: 1 (GYRBLAD), 2 or 3")
    _equilibrium_option(modes)
    modes.add_argument("--csv", default=None, help="write frequencies, labels and mode shapes (CSV)")
    modes.add_argument("--netcdf", default=None, help="write the result as NetCDF (xarray)")
    modes.add_argument("--force", action="store_true", help="replace existing output files")
    modes.set_defaults(run=_modes)

    fan = commands.add_parser(
        "fan", help="fan (Campbell) diagram with mode tracking",
        description="Track the lowest branches of a blade over rotor speed (MAC + optimal "
                    "assignment, steps halved where the MAC drops). A progress bar shows on a "
                    "terminal.")
    fan.add_argument("blade", help=FILE_HELP)
    _file_options(fan)
    fan.add_argument("--rpm", action="store_true",
                     help="rotor speeds (--start, --to, --rated) and the plot's axis in rpm, not Hz")
    fan.add_argument("--per-rev", action="store_true",
                     help="plot frequency per rev f/n against the speed (rotorcraft form)")
    fan.add_argument("--orders", type=int, nargs="+", default=[3, 6],
                     help="excitation orders nP drawn and crossed (default 3 6)")
    fan.add_argument("--rated", type=float, default=None,
                     help="rated rotor speed, drawn as a line (rpm with --rpm, else Hz)")
    fan.add_argument("--crossings", default=None,
                     help="write the crossings of branches and orders to this CSV file")
    fan.add_argument("--start", type=float, default=0.0, help="lowest rotor speed [Hz; rpm with --rpm] (default 0)")
    fan.add_argument("--to", type=float, default=7.0, help="highest rotor speed [Hz; rpm with --rpm] (default 7)")
    fan.add_argument("--steps", type=int, default=71, help="number of requested speeds (default 71)")
    fan.add_argument("--modes", type=int, default=13, help="number of tracked branches (default 13)")
    fan.add_argument("--elements", type=int, default=64, help="number of elements (default 64)")
    fan.add_argument("--order", type=int, default=3, help="axial/twist polynomial degree (1-3)")
    fan.add_argument("--mac-threshold", type=float, default=0.9,
                     help="least MAC accepted between steps before the step is halved (default 0.9)")
    _equilibrium_option(fan)
    fan.add_argument("--threads", type=int, default=THREADS,
                     help=f"threads solving the requested speeds (default {THREADS})")
    fan.add_argument("--plot", default=None, help="write the fan diagram to this PNG file")
    fan.add_argument("--csv", default=None, help="write the tracked branches to this CSV file")
    fan.add_argument("--netcdf", default=None, help="write the tracked branches as NetCDF (xarray)")
    fan.add_argument("--force", action="store_true", help="replace existing output files")
    fan.set_defaults(run=_fan)

    paper = commands.add_parser("paper", help="reproduce the paper's tables",
                                description="Solve the paper's four cases and write the tables "
                                            "next to the paper's (tables.csv, report.md).")
    paper.add_argument("--out", default="paper-out", help="output directory (default paper-out)")
    paper.add_argument("--validation-doc", default=None,
                       help="also write the report to this path (the project's docs/validation.md)")
    paper.add_argument("--no-figures", action="store_true", help="tables only, no PNG figures")
    paper.add_argument("--fan-steps", type=int, default=71,
                       help="requested rotor speeds of the fan diagrams, 0 to 7 Hz (default 71)")
    paper.add_argument("--tables", type=int, nargs="+", default=None,
                       help="reproduce only these tables (default: all 12)")
    paper.set_defaults(run=_paper)
    elastodyn = commands.add_parser(
        "elastodyn", help="ElastoDyn mode-shape coefficients of a blade",
        description="Fit ElastoDyn's BldFl1Sh, BldFl2Sh and BldEdgSh polynomials (x^2..x^6, "
                    "summing to 1) to the blade's first two flap modes and first edge mode.")
    elastodyn.add_argument("blade", help=FILE_HELP)
    _file_options(elastodyn)
    elastodyn.add_argument("--rpm", type=float, default=0.0, help="rotor speed [rpm] (default 0)")
    elastodyn.add_argument("--elements", type=int, default=96, help="number of elements (default 96)")
    elastodyn.add_argument("--modes", type=int, default=10, help="modes solved (default 10)")
    elastodyn.add_argument("--out", default=None,
                           help="write the BLADE MODE SHAPES section here (default: print it)")
    elastodyn.add_argument("--tables", default=None,
                           help="directory for the tip-normalised shape of each mode (CSV)")
    elastodyn.add_argument("--force", action="store_true", help="replace existing output files")
    elastodyn.set_defaults(run=_elastodyn)

    blades = commands.add_parser("blades", help="solve the shipped real blades next to BModes/HAWCStab2",
                                 description="The BModes sample blade and the DTU 10 MW st file, "
                                             "with the other tools' own frequencies, and the "
                                             "IEA 15 MW blade from its four formats.")
    blades.add_argument("--out", default="validation-blades.md", help="markdown file to write")
    blades.set_defaults(run=_blades)
    return parser


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.run(args)
    except BrokenPipeError:  # output piped into `head` and the like: stop quietly
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
