"""Command line: ``symblade generate | modes | fan | operating | elastodyn | paper | blades |
report | examples | warm-up`` (``python -m symblade ...`` too)."""
from __future__ import annotations

import argparse
import contextlib
import math
import sys
import warnings
from pathlib import Path

from .errors import InputError, SymbladeError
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
                "main_set": "--set MAIN", "sub_set": "--set SUB", "primary": "--primary",
                "hub_radius": "--hub-radius", "hawc2_set": "--set"}


def _error(command, error, names=None) -> int:
    """One line on stderr, naming the command line's options rather than Python arguments
    (``names``: a command's own options for some of them); a field of an object (``Blade.length``,
    ``blade.length`` of a file) keeps its name."""
    import re

    names = {**OPTION_NAMES, **(names or {})}
    message = re.sub(r"(?<!\.)\b(" + "|".join(names) + r")\b(?=( must|=| =|\)|\| must))",
                     lambda m: names[m.group(1)], str(error))
    print(f"symblade {command}: {message}", file=sys.stderr)
    return 2


def _read(args, path=None):
    """The blade file ``path`` (default ``args.blade``) in any format (symblade.io.formats)."""
    from .io.formats import read_blade_file

    return read_blade_file(args.blade if path is None else path, hawc2_set=tuple(args.set),
                           length=args.length, hub_radius=args.hub_radius, primary=args.primary)


def _modes(args) -> int:
    from .analysis.modal import solve

    try:
        if args.rpm is not None and not (math.isfinite(args.rpm) and args.rpm >= 0):
            raise ValueError(f"--rpm must be a finite rotor speed >= 0 [rpm], got {args.rpm!r}")
        read = _read(args)
        blade = read.blade
        if args.rpm is not None:
            args.rotor_speed = args.rpm / 60.0
        elif args.rotor_speed is None:
            args.rotor_speed = read.rotor_speed_hz or 0.0
        result = solve(blade, args.rotor_speed, args.elements, args.modes, order=args.order,
                       equilibrium=args.equilibrium)
    except (ValueError, SymbladeError) as error:  # bad input, or statics not converged
        return _error("modes", error)
    # the results first: a file that cannot be written must not cost the user the answer
    speed = (f"{args.rpm:g} rpm" if args.rpm is not None else
             f"{args.rotor_speed:g} Hz ({args.rotor_speed * 60.0:g} rpm)")
    print(f"{args.blade}: n = {speed}, {args.elements} elements, solver "
          f"{result.method}, {EQUILIBRIUM_TEXT[result.equilibrium_kind]}")
    damping = f" {'zeta [%]':>9}" if result.damped else ""  # damped: Im(lambda) / 2 pi
    print(f"{'mode':>4} {'frequency [Hz]':>15}  {'label':<9} {'k from':<6} {'flap':>6} {'lag':>6} "
          f"{'tors':>6} {'long':>6}{damping}")
    for k, (f, label, source, shares) in enumerate(zip(result.frequencies_hz, result.labels,
                                                       result.label_sources,
                                                       result.participation), 1):
        ratio = f" {100 * result.damping_ratios[k - 1]:9.4f}" if result.damped else ""
        print(f"{k:>4} {f:15.4f}  {label:<9} {source:<6} " + " ".join(f"{s:6.3f}" for s in shares)
              + ratio)
    print("label 'k. Kind': the kind by the largest energy share; k from the mode's shape (zero "
          "crossings + 1) or, where that is ambiguous for the kind, its rank in frequency (order)")
    from .io import results

    outputs = []
    if args.csv:
        outputs.append((args.csv, lambda: results.write_modes_csv(result, args.csv, args.force)))
    if args.netcdf:
        outputs.append((args.netcdf, lambda: results.write_netcdf(results.modes_dataset(result),
                                                                  args.netcdf, args.force)))
    return _write_outputs("modes", outputs, inputs=[args.blade])


def _output_error(command, path, error) -> str:
    """One line for a file that could not be written."""
    from .io.results import ResultsFileExists

    if isinstance(error, ResultsFileExists):
        return f"symblade {command}: {path} exists (use --force to replace it)"
    if isinstance(error, OSError) and error.strerror:
        return f"symblade {command}: cannot write {path}: {error.strerror}"
    return f"symblade {command}: cannot write {path}: {error}"


def _write_outputs(command, outputs, inputs=()) -> int:
    """Run each (path, write); a failure is one line on stderr and exit code 2, the other files
    are still written.  A path given twice, or naming one of the command's ``inputs`` (its blade
    file), is refused before anything is written (with --force the second output would replace
    the first, or the input)."""
    def same(a, b) -> bool:
        return Path(a).resolve() == Path(b).resolve()

    for k, (path, _) in enumerate(outputs):
        if any(same(path, given) for given in inputs):
            reason = "the input file"
        elif any(same(path, other) for other, _ in outputs[:k]):
            reason = "given for two outputs"
        else:
            continue
        print(f"symblade {command}: {path} is {reason}; nothing written", file=sys.stderr)
        return 2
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


def _default_top_speed(blade, args) -> float:
    """The fan's default highest rotor speed [Hz]: the blade's lowest frequency at rest, where
    the 1P line meets it (blades stiffen with speed, so no branch is lost below it); a fan that
    meets a divergence on the way stops there (symblade.fan_diagram)."""
    from .analysis.modal import solve

    return float(solve(blade, 0.0, args.elements, 1, order=args.order,
                       equilibrium=args.equilibrium).frequencies_hz[0])


def _rated_rpm(text) -> float:
    """fan's ``--rpm RATED``: a number; anything else (e.g. the blade file written after a bare
    --rpm) named as what --rpm takes."""
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"takes an optional rated speed [rpm], got {text!r}: write the blade file first "
            "(symblade fan FILE --rpm, or --rpm 9.6 for a rated speed)") from None


def _rotor_speed_rpm(text) -> float:
    """``--rpm SPEED`` of modes, elastodyn, report, blades and operating: a number (checked
    finite and >= 0 by each command); anything else (e.g. the blade file written after a bare
    --rpm) named as what --rpm takes."""
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"takes a rotor speed [rpm], e.g. --rpm 9.6; got {text!r}") from None


class _Parser(argparse.ArgumentParser):
    """argparse's parser, whose bare ``--rpm`` error says what to write (``rpm_hint``, set by
    _rpm_option) instead of "expected one argument"."""

    rpm_hint = None

    def error(self, message):
        if self.rpm_hint and message == "argument --rpm: expected one argument":
            message = self.rpm_hint
        super().error(message)


def _rpm_option(parser, container, example: str, default_text: str, help_text: str) -> None:
    """The ``--rpm SPEED`` option [rpm] of ``parser`` (added to ``container``: the parser or a
    group of it); a bare ``--rpm`` refused with an example command (``example``: the words
    between the command and --rpm) and the speed without it (``default_text``).  On ``fan``
    alone a bare ``--rpm`` means its speeds are given in rpm."""
    parser.rpm_hint = (f"argument --rpm: give the rotor speed [rpm] after it, e.g. `"
                       f"{parser.prog} {example}--rpm 9.6`; without --rpm: {default_text}")
    container.add_argument("--rpm", type=_rotor_speed_rpm, default=None, metavar="SPEED",
                           help=f"{help_text} (default: {default_text})")


def _fan(args) -> int:
    import numpy as np

    from .analysis.fan import check_fan_size, fan_diagram
    from .analysis.modal import resolve_equilibrium
    from .analysis.campbell import campbell_crossings, write_crossings_csv

    from .reports.blade_report import TOP_OVER_OPERATING

    in_rpm = args.rpm is not None  # `--rpm` alone, or `--rpm RATED`
    scale = 60.0 if in_rpm else 1.0  # speeds given in rpm or Hz
    unit = "rpm" if in_rpm else "Hz"
    try:
        if args.rpm is not None and args.rpm is not True:
            if not (math.isfinite(args.rpm) and args.rpm > 0):
                raise ValueError(f"--rpm must be a finite rated speed > 0 [rpm] (or no value: "
                                 f"the speeds in rpm), got {args.rpm!r}")
            if args.rated is not None and args.rated != args.rpm:
                raise ValueError(f"--rpm {args.rpm:g} and --rated {args.rated:g} are two rated "
                                 "speeds: give one")
            args.rated = args.rpm
        if args.rated is not None and not (math.isfinite(args.rated) and args.rated >= 0):
            raise ValueError(f"--rated must be a finite rotor speed >= 0 [{unit}], got "
                             f"{args.rated!r}")
        if args.steps < 2 or (args.to is not None and not args.to > args.start):
            to = "(default)" if args.to is None else f"{args.to:g}"
            raise ValueError(f"--steps must be at least 2 and --to above --start, got --start "
                             f"{args.start:g} --to {to} --steps {args.steps}")
        tower = parse_frequencies(args.tower, "--tower")
        if any(k < 1 for k in args.orders):  # (before the fan is solved)
            raise ValueError(f"--orders must be positive integers, got "
                             f"{' '.join(map(str, args.orders))}")
        if args.start < 0:
            raise ValueError(f"--start must be a rotor speed >= 0 [{unit}], got {args.start:g}")
        blade = _read(args).blade
        if args.to is None and args.rated:
            args.to = TOP_OVER_OPERATING * args.rated
            print(f"--to not given: up to {args.to:.4g} {unit}, {TOP_OVER_OPERATING:g} x the "
                  "rated speed")
        elif args.to is None:
            args.to = _default_top_speed(blade, args) * scale
            print(f"--to not given: up to {args.to:.4g} {unit}, where 1P meets the blade's "
                  "lowest frequency at rest")
            if not args.to > args.start:
                raise ValueError(f"--start {args.start:g} {unit} is above the default --to "
                                 f"{args.to:.4g} {unit}: give --to")
        # (before the speeds are allocated: --steps 1e9 would take 8 GB for them alone)
        check_fan_size(blade, args.steps, args.elements, args.modes, args.order,
                       resolve_equilibrium(blade, args.equilibrium) == "deformed")
        speeds = np.linspace(args.start, args.to, args.steps) / scale
        fan = fan_diagram(blade, speeds, args.elements, args.modes, order=args.order,
                          mac_threshold=args.mac_threshold, threads=args.threads,
                          equilibrium=args.equilibrium, progress=True)
        crossings = campbell_crossings(fan, args.orders, refine=args.refine_crossings)
    except (ValueError, SymbladeError) as error:
        # (a speed out of range is one of --start .. --to, in Hz)
        return _error("fan", error, {"rotor_speed_hz": "the rotor speed [Hz] of --start .. --to"})
    refined = int((~fan.requested).sum())
    print(f"{len(fan.labels)} branches over {len(fan.rotor_speeds_hz)} speeds ({refined} inserted "
          f"by refinement), {EQUILIBRIUM_TEXT[fan.equilibrium_kind]}; least MAC between steps "
          f"{fan.minimum_mac:.3f}")
    shown = _table_speeds(fan)
    print(f"{'branch':>7} " + " ".join(f"{fan.rotor_speeds_hz[k] * scale:>9.3g}" for k in shown)
          + f"  [{unit}]")
    for j, label in enumerate(fan.labels):
        print(f"{label:>7} " + " ".join(f"{fan.frequencies_hz[k, j]:9.4f}" for k in shown))
    requested = int(fan.requested.sum())
    if len(shown) < requested:
        print(f"({len(shown)} of the {requested} requested speeds shown, the first and the last "
              f"among them; --csv writes every speed)")
    if crossings:
        print("crossings: " + ", ".join(f"{c.branch} x {c.order}P at {c.rotor_speed_hz * scale:.4g} "
                                       f"{unit}" for c in crossings))
    from .io import results

    def plot():
        import matplotlib

        matplotlib.use("Agg")
        from .reports.campbell_plot import plot_campbell
        from .reports.plots import save

        figure = plot_campbell(fan, "per-rev" if args.per_rev else ("rpm" if in_rpm else "hz"),
                               args.orders, rated=args.rated / scale if args.per_rev and
                               args.rated else args.rated,
                               title=f"{Path(args.blade).name}: Campbell diagram",
                               label_speed_hz=None if args.rated is None else args.rated / scale,
                               tower_hz=tower, order_labels=args.order_labels)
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
    return _write_outputs("fan", outputs, inputs=[args.blade])


def parse_frequencies(text, option) -> list:
    """Frequencies [Hz] given as a comma-separated list ("0.2,1.5"), each positive and finite;
    an empty list for None."""
    if text is None:
        return []
    try:
        values = [float(item) for item in text.split(",") if item.strip()]
    except ValueError:
        raise InputError(f"{option} must be frequencies [Hz] separated by commas, e.g. 0.2,1.5; "
                         f"got {text!r}") from None
    if not values or not all(math.isfinite(v) and v > 0.0 for v in values):
        raise InputError(f"{option} must be positive finite frequencies [Hz], got {text!r}")
    return values


def _table_speeds(fan) -> list:
    """The fan's requested speeds the printed table shows: at most eight, from the first to the
    last (symblade.reports.blade_report.table_speed_indices)."""
    from .reports.blade_report import table_speed_indices

    return table_speed_indices(fan)


def _elastodyn(args) -> int:
    """Fit the mode shapes of one blade file, or validate / patch the decks of several."""
    checking = args.validate or args.patch
    several = len(args.blade) > 1 or any(Path(p).is_dir() for p in args.blade)
    try:
        decks = _decks(args.blade) if checking else args.blade
    except InputError as error:
        return _error("elastodyn", error)
    if several and not checking:
        return _error("elastodyn", f"several files ({len(decks)}) or a directory need "
                                   "--validate or --patch")
    if args.patch and not args.out:
        return _error("elastodyn", "--patch needs --out: the patched blade file (a directory "
                                   "for several decks); the deck itself is not overwritten")
    if args.csv and not args.validate:
        return _error("elastodyn", "--csv is the table of --validate: give --validate")
    if args.validate and args.out and not args.patch:
        return _error("elastodyn", "--out with --validate is the patched file's: give --patch "
                                   "too (--csv writes the table)")
    if args.tables and checking:
        return _error("elastodyn", "--tables takes one blade file, without --validate or "
                                   "--patch")
    if args.rpm is not None and not (math.isfinite(args.rpm) and args.rpm >= 0):
        return _error("elastodyn", f"--rpm must be a finite rotor speed >= 0 [rpm], got "
                                   f"{args.rpm!r}")
    if not checking:
        return _elastodyn_fit(args, decks[0])
    rows, summary, status, patched = [], [], 0, {}
    for deck in decks:
        deck_status, verdict = _elastodyn_deck(args, deck, rows, patched, several)
        status = max(status, deck_status)
        summary.append((deck, verdict))
    if several:
        print("summary:")
        for deck, verdict in summary:
            print(f"  {verdict:<12} {deck}")
    if args.csv and rows:
        from .io import results
        from .reports import elastodyn_report

        def write():
            with results.atomic_output(args.csv, args.force) as temporary:
                elastodyn_report.write_validation_csv(rows, temporary)

        status = max(status, _write_outputs("elastodyn", [(args.csv, write)]))
    differs = any(verdict == "differs" for _, verdict in summary)
    return status or (1 if differs else 0)


def _decks(paths) -> list:
    """The decks named: each file as given, a directory standing for the main ElastoDyn files
    in it and below (by content: TipRad, HubRad and a BldFile line), in name order."""
    from .io.elastodyn import looks_like_elastodyn_main

    def is_main(path):
        try:
            with open(path, errors="replace") as handle:
                return looks_like_elastodyn_main(handle.read(200000))
        except OSError:
            return False

    decks = []
    for path in paths:
        if not Path(path).is_dir():
            decks.append(path)
            continue
        found = [str(p) for p in sorted(Path(path).rglob("*.dat")) if is_main(p)]
        if not found:
            raise InputError(f"{path}: no main ElastoDyn file (a .dat with TipRad, HubRad and "
                             "BldFile1) in this directory or below")
        decks += found
    return decks


def _elastodyn_solve(args, blade_path):
    """(the blade file read, its rotor speed [rpm], the fits) of one blade file or deck; the
    speed ``--rpm``, else the file's (a BModes or main ElastoDyn file's), else 0."""
    from .analysis.elastodyn_shapes import elastodyn_fits

    read = _read(args, blade_path)
    rpm = args.rpm if args.rpm is not None else 60.0 * (read.rotor_speed_hz or 0.0)
    return read, rpm, elastodyn_fits(read.blade, rpm / 60.0, args.elements, args.modes)


def _elastodyn_fit(args, blade_path) -> int:
    from .io import results
    from .reports import elastodyn_report

    try:
        _, rpm, fits = _elastodyn_solve(args, blade_path)
    except (ValueError, SymbladeError) as error:
        return _error("elastodyn", error, {"rotor_speed_hz": "--rpm/60"})
    section = elastodyn_report.mode_shapes_section(fits)
    print(f"{blade_path}: {rpm:g} rpm, {args.elements} elements")
    print("\n".join(elastodyn_report.quality_lines(fits)))
    outputs = []
    if args.out:
        def write():
            with results.atomic_output(args.out, args.force) as temporary:
                Path(temporary).write_text(section)

        outputs.append((args.out, write))
    else:
        print(section, end="")
    status = 0
    if args.tables:
        try:
            Path(args.tables).mkdir(parents=True, exist_ok=True)
        except OSError as error:  # the other files are still written
            reason = "not a directory" if isinstance(error, FileExistsError) else \
                error.strerror or str(error)
            print(f"symblade elastodyn: cannot make the --tables directory {args.tables}: "
                  f"{reason}", file=sys.stderr)
            status = 2
        else:
            for name, path in elastodyn_report.shape_table_paths(fits, args.tables).items():
                def write_table(fit=fits[name], path=path):
                    with results.atomic_output(path, args.force) as temporary:
                        elastodyn_report.write_shape_table(fit, temporary)

                outputs.append((path, write_table))
    return max(status, _write_outputs("elastodyn", outputs))


def _elastodyn_deck(args, deck, rows, patched, several) -> tuple:
    """Validate and/or patch one deck: (exit status, verdict or what stopped it)."""
    from .analysis.elastodyn_validation import check_mode_shapes, overall_verdict
    from .io import results
    from .io.elastodyn import mode_shapes_file, patch_mode_shapes, read_mode_shapes
    from .reports import elastodyn_report

    try:
        source = mode_shapes_file(deck)
        deck_coefficients = read_mode_shapes(source) if args.validate else None
        _, rpm, fits = _elastodyn_solve(args, deck)
    except (ValueError, SymbladeError) as error:
        return _error("elastodyn", error, {"rotor_speed_hz": "--rpm/60"}), "error"
    shown = str(deck) if Path(source) == Path(deck) else f"{deck} (mode shapes in {source})"
    print(f"{shown}: {rpm:g} rpm, {args.elements} elements")
    verdict = "patched"
    if args.validate:
        checks = check_mode_shapes(deck_coefficients, fits)
        verdict = overall_verdict(checks)
        print("\n".join(elastodyn_report.validation_lines(checks)))
        print(f"verdict: {verdict} (the RMS of the deck's polynomials against symblade's "
              f"tip-normalised shapes: agrees below {_validation_limits()})")
        rows.extend(elastodyn_report.validation_rows(deck, checks))
    if not args.patch:
        return 0, verdict
    target = Path(args.out) / Path(source).name if several or Path(args.out).is_dir() \
        else Path(args.out)
    if target in patched:  # one deck's file, or two of the same name: never one over the other
        return _error("elastodyn", f"--out {target} is already the patched blade file of "
                                   f"{patched[target]}; patch {deck} on its own"), "error"
    if target.resolve() == Path(source).resolve():
        return _error("elastodyn", f"--out {target} is the blade file {source} itself; the "
                                   "patched file goes elsewhere"), "error"
    patched[target] = deck
    coefficients = {name: fit.coefficients for name, fit in fits.items()}

    def write():
        if several:
            target.parent.mkdir(parents=True, exist_ok=True)
        text = patch_mode_shapes(source, coefficients)
        with results.atomic_output(target, args.force) as temporary:
            Path(temporary).write_bytes(text)

    status = _write_outputs("elastodyn", [(target, write)])
    return status, "error" if status else verdict


def _validation_limits() -> str:
    from .analysis.elastodyn_validation import AGREES_RMS, DIFFERS_RMS

    return f"{AGREES_RMS:g}, differs from {DIFFERS_RMS:g} of the tip deflection"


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
                             "file beside it, or the main ElastoDyn file given as the blade)")
    parser.add_argument("--primary", default=None,
                        help="BeamDyn blade file: its primary input file (the key points of the "
                             "reference axis and the twist; default: one beside it naming it)")
    parser.add_argument("--hub-radius", type=float, default=None,
                        help="ElastoDyn, BeamDyn or WindIO blade: the hub radius [m] (ElastoDyn: "
                             "HubRad; WindIO: default half the hub diameter)")


FILE_SPEED = "a BModes or main ElastoDyn file's speed, else 0"
FILE_HELP = ("blade file: TOML (.toml), BModes (.bmi), HAWC2 model (.htc: blade1 along its "
             "c2_def), HAWC2 st, classic or FPM (.st, .dat; see --set), main ElastoDyn file (its "
             "blade file, TipRad, HubRad, PreCone, RotSpeed), ElastoDyn or BeamDyn blade (.dat; "
             "see --length; BeamDyn along the axis of its primary file, see --primary), BeamDyn "
             "primary file (its blade file along its key points) or WindIO (.yaml, along its "
             "reference axis), the format told from the file")


def _paper(args) -> int:
    try:
        return _paper_files(args)
    except OSError as error:
        print(_output_error("paper", error.filename or args.out, error), file=sys.stderr)
        return 2


def _paper_files(args) -> int:
    from .reports import paper

    if args.fan_steps < 2:
        return _error("paper", f"--fan-steps must be at least 2 (rotor speeds of the fan "
                               f"figures), got {args.fan_steps}")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    rows = paper.seed_tables()
    if args.tables:
        unknown = sorted(set(args.tables) - {r["table"] for r in rows})
        if unknown:
            print(f"symblade paper: no table {unknown[0]} in the paper (1-12)", file=sys.stderr)
            return 2
        rows = [r for r in rows if r["table"] in args.tables]
    rows = paper.reproduce(rows=rows, progress=True)
    paper.write_csv(rows, out / "tables.csv")
    markdown = paper.validation_markdown(rows)
    if args.validation_doc:
        Path(args.validation_doc).write_text(markdown)
        print(f"wrote {args.validation_doc}")
    markdown += "\n" + paper.columns_markdown(rows)
    if not args.no_figures:
        figures = paper.write_figures(out, rows, fan_steps=args.fan_steps, progress=True)
        markdown += "\n" + paper.figures_markdown(figures)
        print(f"wrote {len(figures)} figures to {out}")
    (out / "report.md").write_text(markdown)
    print(f"wrote {out / 'tables.csv'} and {out / 'report.md'}")
    for table in sorted({r["table"] for r in rows if r["gyrblad_64"] is not None}):
        worst = max(abs(r["symblade_64_vs_gyrblad_64_pct"]) for r in rows if r["table"] == table)
        print(f"Table {table}: largest |symblade-64 / GYRBLAD-64 - 1| = {worst:.3f} %")
    return 0


def _stability(args) -> int:
    import os

    import numpy as np

    from .analysis.progress import progress_bar
    from .reports import paper_stability

    unknown = sorted(set(args.cases) - set(paper_stability.CASES))
    if unknown:
        return _error("stability", f"--cases must be among I II III IV, got {unknown[0]!r}")
    checks = [(args.steps >= 2, f"--steps must be at least 2, got {args.steps}"),
              (args.start >= 0, f"--start must be a rotor speed >= 0 [Hz], got {args.start}"),
              (args.to > args.start, f"--to must be above --start ({args.start}), got {args.to}"),
              (args.elements >= 1, f"--elements must be positive, got {args.elements}"),
              (args.modes >= 1, f"--modes must be positive, got {args.modes}"),
              (args.tolerance > 0, f"--tolerance must be positive [Hz], got {args.tolerance}"),
              (args.climb >= 0, f"--climb must be a climb speed >= 0 [m/s], got {args.climb}"),
              (all(math.isfinite(v) for v in args.gravity_offsets),
               f"--gravity-offsets must be finite [chords], got {args.gravity_offsets}")]
    failed = next((message for holds, message in checks if not holds), None)
    if failed is not None:  # (a NaN fails its comparison, and is named)
        return _error("stability", failed)
    from .analysis.flutter import check_sweep_size
    from .fem.blade import PRINCETON, princeton_blade

    try:  # (before the speeds are allocated)
        check_sweep_size(princeton_blade("I"), args.steps,
                         dict(n_elements=args.elements, n_modes=args.modes))
    except SymbladeError as error:
        return _error("stability", error)
    flows = {"hover": 0.0}
    if args.climb:
        flows[f"climb {args.climb:g} m/s"] = -args.climb
    offsets = [v * PRINCETON["chord"] for v in args.gravity_offsets]
    out = Path(args.out)
    bar = progress_bar(len(args.cases) * len(flows) + len(offsets), "symblade stability",
                       enabled=True, unit="sweep")
    try:
        markdown, seconds = paper_stability.write(
            out, cases=tuple(args.cases), flows=flows, gravity_offsets=offsets,
            rotor_speeds_hz=np.linspace(args.start, args.to, args.steps),
            n_elements=args.elements, n_modes=args.modes, unsteady=args.unsteady,
            tolerance=args.tolerance, figures=not args.no_figures, progress=bar)
    except (ValueError, SymbladeError) as error:
        return _error("stability", error)
    except OSError as error:
        print(_output_error("stability", error.filename or args.out, error), file=sys.stderr)
        return 2
    finally:
        bar.close()
    if args.doc:
        doc = Path(args.doc)
        relative = Path(os.path.relpath(out, doc.parent))
        for name in sorted(p.name for p in out.glob("*.png")):
            markdown = markdown.replace(f"]({name})", f"]({(relative / name).as_posix()})")
        try:
            doc.write_text(markdown)
        except OSError as error:
            print(_output_error("stability", doc, error), file=sys.stderr)
            return 2
        print(f"wrote {doc}")
    print(f"wrote {out / 'paper-stability.md'} and the sweeps in {seconds:.0f} s")
    return 0


def _blades(args) -> int:
    from .reports.real_blades import blades_markdown

    from .io.results import atomic_output

    if args.rpm is not None and not (math.isfinite(args.rpm) and args.rpm >= 0):
        return _error("blades", f"--rpm must be a finite rotor speed >= 0 [rpm], got {args.rpm!r}")
    try:
        markdown = blades_markdown(0.0 if args.rpm is None else args.rpm / 60.0)
    except SymbladeError as error:  # e.g. no steady state at an absurd speed
        return _error("blades", error)

    def write():  # a regenerated document: replacing the previous one is the point
        with atomic_output(args.out, overwrite=True) as temporary:
            Path(temporary).write_text(markdown)

    return _write_outputs("blades", [(args.out, write)])


def _report(args) -> int:
    from .files import ResultsFileExists
    from .reports.blade_report import ReportSettings, write_blade_report

    out = Path(args.out) if args.out else Path(f"{Path(args.blade).stem}-report")
    if args.steps < 2 or (args.to is not None and not args.to > 0) or \
            (args.rpm is not None and not args.rpm >= 0):
        return _error("report", f"--steps must be at least 2, --to positive and --rpm zero or "
                                f"positive, got --steps {args.steps} --to {args.to} --rpm "
                                f"{args.rpm}")
    try:
        read = _read(args)
        speed_hz = args.rpm / 60.0 if args.rpm is not None else (read.rotor_speed_hz or 0.0)
        settings = ReportSettings(rotor_speed_hz=speed_hz,
                                  top_speed_hz=None if args.to is None else args.to / 60.0,
                                  steps=args.steps, n_elements=args.elements, n_modes=args.modes,
                                  equilibrium=args.equilibrium,
                                  tower_hz=tuple(parse_frequencies(args.tower, "--tower")),
                                  formats=tuple(dict.fromkeys(args.format)))
        written = write_blade_report(read, Path(args.blade).name, out, settings, args.force)
    except ResultsFileExists as error:
        return _error("report", str(error).replace("; pass overwrite=True", " (use --force") + ")")
    except ValueError as error:
        return _error("report", error)
    except OSError as error:
        print(_output_error("report", error.filename or out, error), file=sys.stderr)
        return 2
    print(f"wrote {len(written)} files to {out}: {', '.join(p.name for p in written)}")
    return 0


def _examples(args) -> int:
    import shutil

    from .io.shipped import data_path, shipped_names

    names = shipped_names()
    if not args.copy:
        print("shipped example files (symblade examples --copy DIR copies them):")
        for name in names:
            print(f"  {name}")
        return 0
    target = Path(args.copy)
    existing = [n for n in names if (target / n).exists()]
    if existing and not args.force:
        print(f"symblade examples: {target / existing[0]} exists (use --force to replace it)",
              file=sys.stderr)
        return 2
    try:
        for name in names:
            (target / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(data_path(name), target / name)
    except OSError as error:
        print(_output_error("examples", error.filename or target, error), file=sys.stderr)
        return 2
    print(f"copied {len(names)} files to {target} (try: symblade modes "
          f"{target / 'blades' / 'Test01_nonunif_blade.bmi'})")
    return 0


def _user_commands(commands) -> None:
    """The commands for a user's own files: ``report`` and ``examples``."""
    from .reports.blade_report import FORMATS

    report = commands.add_parser(
        "report", help="markdown/HTML report with figures and CSV tables for one blade file",
        description="Solve one blade file and write report.md (and with --format, report.html "
                    "and CSV tables) with its figures into a directory: the frequencies, labels "
                    "and energy shares at the operating speed, a Campbell diagram from rest to "
                    "a top speed with its table and crossings, the shape of every mode solved, "
                    "and ElastoDyn's mode-shape coefficients where the blade has the modes they "
                    "need.")
    report.add_argument("blade", help=FILE_HELP)
    _file_options(report)
    _rpm_option(report, report, "FILE ", FILE_SPEED, "operating rotor speed [rpm]")
    report.add_argument("--to", type=float, default=None,
                        help="highest rotor speed of the Campbell diagram [rpm] (default 1.25 x "
                             "the operating speed; at rest: the speed whose 1P meets the lowest "
                             "frequency)")
    report.add_argument("--tower", default=None, metavar="F1,F2",
                        help="tower frequencies [Hz] the Campbell diagram draws as lines, e.g. "
                             "0.2,1.5")
    report.add_argument("--steps", type=int, default=13,
                        help="requested speeds of the Campbell diagram (default 13)")
    report.add_argument("--elements", type=int, default=48, help="number of elements (default 48)")
    report.add_argument("--modes", type=int, default=10,
                        help="modes solved and branches tracked (default 10)")
    _equilibrium_option(report)
    report.add_argument("--format", nargs="+", choices=FORMATS, default=["md"],
                        help="what is written besides the figures: md (report.md, the "
                             "default), html (report.html, the same report as a plain page) "
                             "and/or csv (frequencies.csv, campbell.csv and elastodyn.csv: the "
                             "frequencies, every tracked speed and the ElastoDyn coefficients)")
    report.add_argument("--out", default=None,
                        help="output directory (default: the file's name + '-report')")
    report.add_argument("--force", action="store_true",
                        help="replace existing output files, and remove those of an earlier "
                             "report in --out that this one does not write (its figures of "
                             "more modes, its other formats)")
    report.set_defaults(run=_report)

    examples = commands.add_parser(
        "examples", help="list or copy the shipped example blade files",
        description="List the blade files shipped with symblade (the paper's blades, BModes, "
                    "HAWC2, ElastoDyn, BeamDyn and WindIO files of real blades), or copy them.")
    examples.add_argument("--copy", default=None, metavar="DIR",
                          help="copy every shipped file into DIR (its folders kept)")
    examples.add_argument("--force", action="store_true", help="replace existing files")
    examples.set_defaults(run=_examples)


def _operating(args) -> int:
    from .analysis import operating
    from .analysis.progress import progress_bar
    from .io.hawc2_htc import read_hawc2_htc

    try:
        for name, value in (("--rpm", args.rpm), ("--pitch", args.pitch)):
            if value is not None and not math.isfinite(value):
                raise InputError(f"{name} must be finite, got {value!r}")
        htc = read_hawc2_htc(args.htc)
        blade, aerodynamics = htc.blade(), htc.aerodynamics()
        table = None
        if args.wind is None or args.rpm is None or args.pitch is None:
            try:
                table = htc.operation()
            except SymbladeError:
                if args.wind is None:
                    raise
        winds = table[:, 0] if args.wind is None else operating.parse_wind_speeds(args.wind)
        schedule = operating.operating_schedule(winds, table, args.rpm, args.pitch)
        progress = progress_bar(len(schedule), "symblade operating", enabled=True,
                                unit="wind speed")
        points = operating.operating_sweep(blade, aerodynamics, schedule, args.elements,
                                           args.modes, progress)
    except (ValueError, SymbladeError) as error:
        return _error("operating", error)
    result = operating.operating_table(points)
    print(f"{args.htc}: {len(points)} operating points, {args.elements} elements, the modes "
          f"about each aeroelastic steady state (follower loads, structural damping; no "
          f"aerodynamic damping)")
    print(f"{'wind':>6} {'pitch':>6} {'rpm':>6} {'power [kW]':>11} {'thrust [kN]':>11} "
          f"{'tip flap [m]':>12}  frequencies [Hz] (damping ratio [%])")
    for row in result.itertuples():
        modes = "  ".join(f"{getattr(row, f'f_{k}'):.3f} ({100 * getattr(row, f'zeta_{k}'):.2f})"
                          for k in range(1, args.modes + 1))
        print(f"{row.wind_speed:6.2f} {row.pitch_deg:6.2f} {row.rotor_speed_rpm:6.2f} "
              f"{row.power_w / 1e3:11.0f} {row.thrust_n / 1e3:11.1f} {row.tip_z:12.3f}  {modes}")
    out = Path(args.out if args.out else Path(args.htc).stem + "-operating")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        print(_output_error("operating", out, error), file=sys.stderr)
        return 2
    from .files import atomic_output

    def csv():
        with atomic_output(out / "operating.csv", args.force) as temporary:
            result.to_csv(temporary, index=False)

    def figure(name, plot):
        def write():
            import matplotlib

            matplotlib.use("Agg")
            from .reports.plots import save

            drawn = plot(result, title=f"{Path(args.htc).name}: {name.replace('_', ' ')}")
            with atomic_output(out / f"{name}.png", args.force) as temporary:
                save(drawn, temporary)
        return out / f"{name}.png", write

    from .reports.operating_figures import plot_modes, plot_rotor

    return _write_outputs("operating", [(out / "operating.csv", csv),
                                        figure("modes_against_wind_speed", plot_modes),
                                        figure("rotor_against_wind_speed", plot_rotor)])


def _warm_up(args) -> int:
    from .warm_up import warm_up

    total = warm_up(lambda line: print(line, flush=True))
    print(f"kernels compiled and cached in {total:.1f} s")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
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
    speed = modes.add_mutually_exclusive_group()
    speed.add_argument("--rotor-speed", type=float, default=None,
                       help="rotor speed n [Hz] (default: a BModes or main ElastoDyn "
                            "file's, else 0)")
    _rpm_option(modes, speed, "FILE ", FILE_SPEED,
                "rotor speed n [rpm], instead of --rotor-speed")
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
                    "assignment, steps halved where the MAC drops). Progress on standard "
                    "error: a bar on a terminal, a line per speed in a log.")
    fan.add_argument("blade", help=FILE_HELP)
    _file_options(fan)
    fan.add_argument("--rpm", nargs="?", const=True, default=None, type=_rated_rpm,
                     metavar="RATED",
                     help="rotor speeds (--start, --to, --rated) and the plot's axis in rpm, not "
                          "Hz; with a value, also the rated speed [rpm] (as --rated), the fan "
                          "then running to 1.25 x it: `--rpm 9.6` is `--rpm --rated 9.6 --to 12`")
    fan.add_argument("--per-rev", action="store_true",
                     help="plot frequency per rev f/n against the speed (rotorcraft form)")
    fan.add_argument("--orders", type=int, nargs="+", default=[3, 6],
                     help="excitation orders nP drawn and crossed (default 3 6)")
    fan.add_argument("--rated", type=float, default=None,
                     help="rated rotor speed, drawn as a line (rpm with --rpm, else Hz); the "
                          "plot's legend adds each branch's label there where it differs; the "
                          "default --to is 1.25 x it")
    fan.add_argument("--tower", default=None, metavar="F1,F2",
                     help="tower frequencies [Hz] drawn as horizontal lines, e.g. 0.2,1.5")
    fan.add_argument("--order-labels", choices=("edge", "inline"), default="edge",
                     help="the plot's nP labels outside the axes where each line leaves them "
                          "(edge, the default) or on the lines themselves (inline)")
    fan.add_argument("--crossings", default=None,
                     help="write the crossings of branches and orders to this CSV file")
    fan.add_argument("--refine-crossings", action="store_true",
                     help="solve for each crossing's rotor speed (a few solves each) instead of "
                          "interpolating it between the fan's speeds")
    fan.add_argument("--start", type=float, default=0.0, help="lowest rotor speed [Hz; rpm with --rpm] (default 0)")
    fan.add_argument("--to", type=float, default=None,
                     help="highest rotor speed [Hz; rpm with --rpm] (default: 1.25 x the rated "
                          "speed where one is given, else the blade's lowest frequency at rest, "
                          "where 1P meets it; a divergence below it stops the fan)")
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
        "elastodyn", help="ElastoDyn mode-shape coefficients of a blade; validate or patch decks",
        description="Fit ElastoDyn's BldFl1Sh, BldFl2Sh and BldEdgSh polynomials (x^2..x^6, "
                    "summing to 1) to the blade's first two flap modes and first edge mode. "
                    "With --validate, compare an ElastoDyn deck's own polynomials (main or "
                    "blade file) with that fit: a table of the coefficients, their differences "
                    "and a verdict per shape by the RMS of the deck's polynomial against "
                    "symblade's tip-normalised shape (agrees below 0.01, differs from 0.1; exit "
                    "code 1 when a deck differs). With --patch, write the deck's blade file "
                    "with symblade's coefficients to --out, every other byte unchanged. "
                    "Several decks or a directory of them (a batch) take --validate and/or "
                    "--patch, --out then a directory, --csv one table of them all.")
    elastodyn.add_argument("blade", nargs="+", metavar="blade",
                           help=FILE_HELP + "; with --validate or --patch, one or more ElastoDyn "
                                "decks (main or blade files; a directory: the main ElastoDyn "
                                "files in it and below)")
    _file_options(elastodyn)
    _rpm_option(elastodyn, elastodyn, "FILE ", FILE_SPEED, "rotor speed [rpm]")
    elastodyn.add_argument("--validate", action="store_true",
                           help="compare each deck's mode-shape coefficients with symblade's fit")
    elastodyn.add_argument("--patch", action="store_true",
                           help="write each deck's blade file with symblade's coefficients to "
                                "--out (a file, or a directory for several decks)")
    elastodyn.add_argument("--csv", default=None,
                           help="with --validate: write every deck's coefficients, differences "
                                "and verdicts to this CSV file")
    elastodyn.add_argument("--elements", type=int, default=96, help="number of elements (default 96)")
    elastodyn.add_argument("--modes", type=int, default=10, help="modes solved (default 10)")
    elastodyn.add_argument("--out", default=None,
                           help="write the BLADE MODE SHAPES section here (default: print it); "
                                "with --patch: the patched blade file, or a directory")
    elastodyn.add_argument("--tables", default=None,
                           help="directory for the tip-normalised shape of each mode (CSV)")
    elastodyn.add_argument("--force", action="store_true", help="replace existing output files")
    elastodyn.set_defaults(run=_elastodyn)

    from .reports import paper_stability as stability_report

    stability = commands.add_parser(
        "stability", help="the paper's blade aeroelastically: flutter against rotor speed",
        description="The paper's cases I-IV with a thin-airfoil section (A a quarter chord "
                    "ahead of the mid-chord, lift slope 2 pi, drag coefficient "
                    f"{stability_report.PROFILE_DRAG}) in hover and in an axial climb: the "
                    "aeroelastic Campbell diagram (frequencies and damping ratios against rotor "
                    "speed), the flutter and divergence boundaries, and case I's flutter "
                    "boundary as its centre of gravity moves aft through A (paper-stability.md, "
                    "a CSV per sweep and the figures in --out). Progress on standard error, a "
                    "line per sweep.")
    stability.add_argument("--out", default="stability-out",
                           help="output directory (default stability-out)")
    stability.add_argument("--doc", default=None,
                           help="also write the report to this path, its figures linked in --out "
                                "(the project's docs/validation-stability.md)")
    stability.add_argument("--cases", nargs="+", default=list(stability_report.CASES),
                           help="the paper's cases (default: I II III IV)")
    stability.add_argument("--climb", type=float, default=stability_report.CLIMB_SPEED,
                           help="the axial climb speed of the second flow [m/s] (default "
                                f"{stability_report.CLIMB_SPEED:g}; 0: hover only)")
    stability.add_argument("--start", type=float, default=stability_report.FIRST_SPEED_HZ,
                           help="lowest rotor speed [Hz] (default "
                                f"{stability_report.FIRST_SPEED_HZ:g})")
    stability.add_argument("--to", type=float, default=stability_report.LAST_SPEED_HZ,
                           help="highest rotor speed [Hz] (default "
                                f"{stability_report.LAST_SPEED_HZ:g})")
    stability.add_argument("--steps", type=int, default=stability_report.N_SPEEDS,
                           help="rotor speeds of the coarse sweep (default "
                                f"{stability_report.N_SPEEDS})")
    stability.add_argument("--tolerance", type=float, default=stability_report.TOLERANCE_HZ,
                           help="each crossing refined to this width [Hz] (default "
                                f"{stability_report.TOLERANCE_HZ:g})")
    offsets = list(stability_report.GRAVITY_OFFSETS_CHORD)
    stability.add_argument("--gravity-offsets", type=float, nargs="+", default=offsets,
                           help="case I's centre of gravity ahead of the mid-chord, in chords "
                                f"(A at 0.25; default {' '.join(f'{v:g}' for v in offsets)})")
    stability.add_argument("--elements", type=int, default=stability_report.N_ELEMENTS,
                           help=f"number of elements (default {stability_report.N_ELEMENTS})")
    stability.add_argument("--modes", type=int, default=stability_report.N_MODES,
                           help=f"tracked branches (default {stability_report.N_MODES})")
    stability.add_argument("--unsteady", choices=("finite-state", "quasi-steady"),
                           default="finite-state", help="aerodynamic model (default finite-state)")
    stability.add_argument("--no-figures", action="store_true",
                           help="tables only, no PNG figures")
    stability.set_defaults(run=_stability)

    blades = commands.add_parser("blades", help="solve the shipped real blades next to BModes/HAWCStab2",
                                 description="The BModes sample blade and the DTU 10 MW st file, "
                                             "with the other tools' own frequencies, and the "
                                             "IEA 15 MW blade from its four formats.")
    blades.add_argument("--out", default="validation-blades.md", help="markdown file to write")
    _rpm_option(blades, blades, "", "0, at rest",
                "rotor speed [rpm] of the IEA 15 MW comparison of formats; the BModes and DTU "
                "blades are solved at their references' own speeds (60 rpm; 0 and 10 rpm)")
    blades.set_defaults(run=_blades)

    operating_parser = commands.add_parser(
        "operating", help="steady state and damped modes of a HAWC2 blade over wind speeds",
        description="Per wind speed: the aeroelastic steady state (BEM coupled to the "
                    "geometrically exact statics) and the modes about it with their structural "
                    "damping; a table (operating.csv) and figures (frequencies and damping "
                    "ratios, power, thrust and tip deflection against wind speed) in --out. "
                    "Progress on standard error, a line per wind speed.")
    operating_parser.add_argument("htc", help="HAWC2 htc file (its blade body, aero block and "
                                              "the operation.dat beside it)")
    operating_parser.add_argument(
        "--wind", default=None, help="wind speeds [m/s]: start:stop[:step] (stop included, "
                                     "step 1 by default) or a list 5,8,11 (default: the "
                                     "operation file's points)")
    _rpm_option(operating_parser, operating_parser, "FILE.htc ",
                "the operation file's, linear between its points",
                "rotor speed [rpm] at every point")
    operating_parser.add_argument("--pitch", type=float, default=None,
                                  help="pitch [deg], toward feather positive, at every point "
                                       "(default: the operation file's)")
    operating_parser.add_argument("--elements", type=int, default=64,
                                  help="number of elements (default 64)")
    operating_parser.add_argument("--modes", type=int, default=10,
                                  help="number of modes (default 10)")
    operating_parser.add_argument("--out", default=None,
                                  help="output directory (default: the htc's name + "
                                       "'-operating')")
    operating_parser.add_argument("--force", action="store_true",
                                  help="replace existing output files")
    operating_parser.set_defaults(run=_operating)

    warm = commands.add_parser(
        "warm-up", help="compile and cache every kernel now (else each compiles on first use)",
        description="Compile the Numba kernels of every solver path and keep them in the kernel "
                    "cache ($SYMBLADE_CACHE_DIR, else $XDG_CACHE_HOME/symblade or "
                    "~/.cache/symblade), so that later solves start at once.")
    warm.set_defaults(run=_warm_up)
    _user_commands(commands)
    return parser


@contextlib.contextmanager
def plain_warnings(command):
    """Warnings shown as one plain line each, ``symblade COMMAND: warning: ...``, and each text
    once (a warning raised from two places is one piece of news); the Python source lines the
    default format adds mean nothing to a user of the command line.  Only the display changes:
    filters and recording (``warnings.catch_warnings(record=True)``) are untouched."""
    shown = set()

    def one_line(message, category, filename, lineno, line=None):
        text = " ".join(str(message).split())
        if text in shown:
            return ""
        shown.add(text)
        return f"symblade {command}: warning: {text}\n"

    previous = warnings.formatwarning
    warnings.formatwarning = one_line
    try:
        yield
    finally:
        warnings.formatwarning = previous


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    try:
        with plain_warnings(args.command):
            return args.run(args)
    except MemoryError as error:  # e.g. --steps past what fits; the guards catch most before
        print(f"symblade {args.command}: out of memory ({error or 'MemoryError'}); ask for "
              "fewer elements, modes or speeds", file=sys.stderr)
        return 2
    except BrokenPipeError:  # output piped into `head` and the like: stop quietly
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
