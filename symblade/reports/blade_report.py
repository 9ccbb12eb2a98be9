"""A report on a user's blade (``symblade report FILE``): markdown, HTML and CSV tables, and
its figures.

``write_blade_report`` solves the blade at its operating speed (the frequencies, labels, their
sources and energy shares), tracks its branches from rest to a top speed (a Campbell diagram,
symblade.reports.campbell_plot, with its table and crossings), draws every mode solved
(symblade.reports.plots.plot_mode_components) and fits ElastoDyn's mode-shape polynomials where
the blade has the modes they need (symblade.analysis.elastodyn_shapes,
symblade.reports.elastodyn_report).  The report is written as markdown (report.md), as plain
HTML (report.html, symblade.reports.html) and as CSV tables (frequencies.csv, campbell.csv,
elastodyn.csv), as asked.  Rotor speeds are Hz inside, rpm in the report's text.
"""
from __future__ import annotations

import csv
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..analysis.campbell import campbell_crossings
from ..analysis.fan import check_fan_size, fan_diagram
from ..analysis.modal import DEFAULT_ORDER, resolve_equilibrium, solve
from ..errors import InputError, SymbladeError
from ..files import ResultsFileExists, atomic_output
from ..io.formats import FORMAT_NAMES

# The fan's top speed, without one given: this many times the operating speed, or, for a blade
# without one, the speed at which the 1P line meets the lowest frequency at rest.
TOP_OVER_OPERATING = 1.25
CAMPBELL_MARGIN = 1.15  # the Campbell diagram's frequency axis above the highest order's end
CAMPBELL_BRANCHES = 3  # the lowest branches the Campbell diagram shows whole
LINEARISED_ABOUT = {"undeformed": "the straight, pre-stressed blade",
                    "deformed": "its deformed steady state at that speed"}
ORDERS = (1, 3, 6, 9)  # the excitation orders drawn: 1P and the multiples of 3P
FORMATS = ("md", "html", "csv")  # report.md, report.html, the CSV tables
MODE_FIGURE = re.compile(r"mode\d{2,}\.png")  # mode01.png, ...: a figure per mode solved
FREQUENCY_COLUMNS = ("mode", "frequency_hz", "label", "label_source", "flap", "lag", "torsion",
                     "elongation")
ELASTODYN_COLUMNS = ("shape", "label", "frequency_hz", "power", "coefficient", "rms_residual",
                     "mac")
# The sentence that report.md and report.html open with (_blade_lines, as markdown_html writes it)
REPORT_MARKS = {"report.md": "Written by `symblade report`.",
                "report.html": "Written by <code>symblade report</code>."}
# The report's CSV tables by the start of their header (campbell.csv: FanDiagram.to_csv)
CSV_HEADERS = {"frequencies.csv": FREQUENCY_COLUMNS, "elastodyn.csv": ELASTODYN_COLUMNS,
               "campbell.csv": ("rotor_speed_hz", "branch", "frequency_hz")}


@dataclass(frozen=True)
class ReportSettings:
    """The solves of a report: ``rotor_speed_hz`` the operating speed [Hz]; ``top_speed_hz`` the
    fan's highest speed [Hz] (None: TOP_OVER_OPERATING x the operating speed, or the lowest
    frequency at rest for a blade at rest); ``steps`` requested fan speeds; the mesh and the
    number of modes (and fan branches); ``equilibrium`` as symblade.solve takes it;
    ``tower_hz`` tower frequencies [Hz] the Campbell diagram draws as horizontal lines;
    ``formats`` among FORMATS: what is written besides the figures."""

    rotor_speed_hz: float = 0.0
    top_speed_hz: float | None = None
    steps: int = 13
    n_elements: int = 48
    n_modes: int = 10
    equilibrium: str | None = None
    tower_hz: tuple = ()
    formats: tuple = ("md",)


def top_speed_hz(settings: ReportSettings, operating) -> float:
    """The fan's highest speed [Hz] (ReportSettings); ``operating``: the blade's modes at the
    operating speed (at rest when it is 0)."""
    if settings.top_speed_hz is not None:
        return settings.top_speed_hz
    if settings.rotor_speed_hz > 0:
        return TOP_OVER_OPERATING * settings.rotor_speed_hz
    return float(operating.frequencies_hz[0])


def campbell_top_hz(fan) -> float:
    """The top of the Campbell diagram's frequency axis [Hz]: the region where the orders cross
    the branches (CAMPBELL_MARGIN x the highest order at the top speed), widened to show at
    least the CAMPBELL_BRANCHES lowest branches whole, and never above all of them."""
    frequencies = np.asarray(fan.frequencies_hz)
    orders_top = CAMPBELL_MARGIN * max(ORDERS) * float(fan.rotor_speeds_hz[-1])
    lowest = 1.08 * float(frequencies[:, :CAMPBELL_BRANCHES].max())
    return min(max(orders_top, lowest), 1.08 * float(frequencies.max()))


def _rpm(speed_hz: float) -> str:
    return f"{60.0 * speed_hz:.4g} rpm"


def _blade_lines(name, blade_file) -> list:
    blade = blade_file.blade
    stations = getattr(blade.section, "stations", None)
    shape = ("curved reference axis (pre-bend or sweep; solved about its deformed steady state)"
             if blade.axis is not None else "straight")
    return [f"# {name}: modes, Campbell diagram, mode shapes", "",
            f"Written by `symblade report`. Format: {FORMAT_NAMES[blade_file.format]} file; "
            f"flexible length {blade.length:.6g} m, hub radius {blade.hub_radius:g} m, precone "
            f"{blade.precone_deg:g} deg, "
            + (f"{len(stations)} property stations, " if stations is not None else
               "uniform sections, ") + f"{shape}.", ""]


def _frequency_lines(result) -> list:
    lines = [f"## Frequencies at {_rpm(result.rotor_speed_hz)} "
             f"({result.rotor_speed_hz:.6g} Hz)", "",
             f"{result.n_elements} elements, solver {result.method}, linearised about "
             f"{LINEARISED_ABOUT[result.equilibrium_kind]}. Label 'k. Kind': the kind by the "
             "largest share of the mode's potential energy; k from the mode's shape (zero "
             "crossings + 1, source *shape*) or, where the shapes of that kind do not give "
             "distinct ordinals, its rank in frequency among the modes of that kind (source "
             "*order*).", "",
             "| mode | frequency [Hz] | label | label source | flap | lag | torsion | "
             "elongation |", "|---:|---:|---|---|---:|---:|---:|---:|"]
    sources = result.label_sources or ("",) * len(result.labels)
    for k, (f, label, source, shares) in enumerate(zip(result.frequencies_hz, result.labels,
                                                       sources, result.participation), 1):
        lines.append(f"| {k} | {f:.4f} | {label} | {source} | "
                     + " | ".join(f"{s:.3f}" for s in shares) + " |")
    return lines + [""]


def table_speed_indices(fan, columns: int = 8) -> list:
    """Indices into ``fan.rotor_speeds_hz`` of at most ``columns`` of the requested speeds, the
    first and the last always among them: every s-th, for the smallest s that divides the
    steps evenly into few enough columns (equally spaced speeds stay round numbers), else
    spread as evenly as the indices allow."""
    requested = np.flatnonzero(fan.requested)
    steps = len(requested) - 1
    even = [s for s in range(1, steps + 1) if steps % s == 0 and steps // s + 1 <= columns]
    if even and steps // even[0] + 1 >= min(4, steps + 1):
        picked = range(0, steps + 1, even[0])
    else:
        picked = sorted({int(round(i)) for i in np.linspace(0, steps, min(columns, steps + 1))})
    return [int(requested[i]) for i in picked]


def _speed_count(fan) -> str:
    """'13 speeds', or '13 requested speeds, 2 more inserted where the MAC between steps
    dropped'."""
    requested = int(np.sum(fan.requested))
    inserted = len(fan.rotor_speeds_hz) - requested
    if not inserted:
        return f"{requested} speeds"
    return (f"{requested} requested speeds, {inserted} more inserted where the MAC between steps "
            "dropped")


def _fan_lines(fan, figure_name, settings) -> list:
    speeds = fan.rotor_speeds_hz
    towers = ", ".join(f"{f:.3g}" for f in sorted(settings.tower_hz))
    tower = f"dotted: the tower frequencies {towers} Hz; " if towers else ""
    second = ("at the fan's speed nearest the operating speed" if settings.rotor_speed_hz > 0
              else "at the highest speed")
    shown = table_speed_indices(fan)
    first, last = speeds[0], speeds[-1]
    lines = ["## Campbell diagram", "",
             f"![Campbell diagram]({figure_name})", "",
             f"The lowest {len(fan.labels)} branches tracked from {_rpm(first)} to {_rpm(last)} "
             f"({_speed_count(fan)}, MAC between steps at least {fan.minimum_mac:.3f}); grey: "
             f"the excitation orders {', '.join(f'{k}P' for k in ORDERS)}; circles: the "
             f"crossings of branches and orders; {tower}dashed: the operating speed (if not "
             "at rest). "
             f"Drawn up to {campbell_top_hz(fan):.3g} Hz, where the orders meet the branches "
             "(the table has them all). Each branch is named by its mode at the lowest speed; "
             f"the legend adds, after an arrow, its label {second} where the two differ.", "",
             "| branch | " + " | ".join(f"{60 * speeds[k]:.3g} rpm" for k in shown) + " |",
             "|---|" + "---:|" * len(shown)]
    for j, label in enumerate(fan.labels):
        lines.append(f"| {label} | " + " | ".join(f"{fan.frequencies_hz[k, j]:.4f}"
                                                  for k in shown) + " |")
    crossings = "; ".join(f"{c.branch} x {c.order}P at {_rpm(c.rotor_speed_hz)}, "
                          f"{c.frequency_hz:.4g} Hz" for c in campbell_crossings(fan, ORDERS))
    return lines + ["", f"Crossings: {crossings or 'none'}.", ""]


def _elastodyn_lines(blade, result) -> tuple:
    """(the report's ElastoDyn section, the fits or None where the blade has none)."""
    from ..analysis.elastodyn_shapes import elastodyn_fits
    from . import elastodyn_report

    lines = ["## ElastoDyn mode shapes", ""]
    if blade.axis is not None:
        return lines + ["Not fitted: ElastoDyn's polynomial mode shapes are a straight blade's, "
                        "and this blade has a curved reference axis (`symblade elastodyn` fits "
                        "its straightened blade).", ""], None
    try:
        fits = elastodyn_fits(blade, result=result)
    except (SymbladeError, ValueError) as error:
        return lines + [f"Not fitted: {error}.", ""], None
    return lines + [f"BldFl1Sh, BldFl2Sh, BldEdgSh fitted to the modes at "
                    f"{_rpm(result.rotor_speed_hz)} (x^2 .. x^6, summing to 1), in ElastoDyn's "
                    "layout:", "", "```", elastodyn_report.mode_shapes_section(fits).rstrip(),
                    "```", "", "Fit quality:", "", "```",
                    *elastodyn_report.quality_lines(fits), "```", ""], fits


def write_frequencies_csv(result, path) -> None:
    """The report's frequency table: mode, frequency [Hz], label, its source, the energy shares."""
    sources = result.label_sources or ("",) * len(result.labels)
    with open(path, "w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle)
        writer.writerow(FREQUENCY_COLUMNS)
        for k, (f, label, source, shares) in enumerate(zip(result.frequencies_hz, result.labels,
                                                           sources, result.participation), 1):
            writer.writerow([k, repr(float(f)), label, source, *(repr(float(v)) for v in shares)])


def write_elastodyn_csv(fits, path) -> None:
    """The fitted coefficients: shape, mode label, frequency [Hz], power, coefficient, and the
    fit's RMS residual and MAC."""
    with open(path, "w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle)
        writer.writerow(ELASTODYN_COLUMNS)
        for name, fit in fits.items():
            for power, value in zip(range(2, 7), fit.coefficients):
                writer.writerow([name, fit.label, repr(fit.frequency_hz), power, repr(value),
                                 repr(fit.rms_residual), repr(fit.mac)])


def report_file_names(settings: ReportSettings) -> list:
    """The files write_blade_report writes (elastodyn.csv where the blade has ElastoDyn fits)."""
    unknown = sorted(set(settings.formats) - set(FORMATS))
    if unknown or not settings.formats:
        raise InputError(f"formats must be among {', '.join(FORMATS)}, got "
                         f"{', '.join(settings.formats) or 'none'}")
    names = ["campbell.png", *(f"mode{k:02d}.png" for k in range(1, settings.n_modes + 1))]
    if "csv" in settings.formats:
        names += ["frequencies.csv", "campbell.csv", "elastodyn.csv"]
    return names + [f"report.{kind}" for kind in ("md", "html") if kind in settings.formats]


def earlier_report_file(path) -> bool:
    """Whether ``path``, named as a report's file, is one that a symblade report wrote: a figure
    with symblade's PNG mark (symblade.reports.plots.written_by_symblade), a report.md or
    report.html with the report's opening sentence (REPORT_MARKS), or a CSV table whose header
    is the report's."""
    from .plots import written_by_symblade

    path = Path(path)
    if path.suffix == ".png":
        return written_by_symblade(path)
    try:
        with open(path, encoding="utf-8", errors="replace") as handle:
            head = handle.read(4000)
    except OSError:
        return False
    if path.name in CSV_HEADERS:
        return head.startswith(",".join(CSV_HEADERS[path.name]))
    return REPORT_MARKS.get(path.name, "\0") in head


def _remove_earlier_report(out: Path, written: list) -> None:
    """Remove the files of an earlier report in ``out`` that this one did not write (``written``):
    mode figures beyond its modes, a table or page of a format not asked this time, elastodyn.csv
    where nothing was fitted; only those earlier_report_file recognises, never a user's."""
    fixed = {"campbell.png", *CSV_HEADERS, "report.md", "report.html"}
    for path in out.iterdir():
        if (MODE_FIGURE.fullmatch(path.name) or path.name in fixed) and path not in written \
                and path.is_file() and earlier_report_file(path):
            path.unlink()


def write_blade_report(blade_file, name: str, out, settings: ReportSettings = ReportSettings(),
                       overwrite: bool = False) -> list:
    """Write the report on the blade of ``blade_file`` (a symblade.io.formats.BladeFile) named
    ``name`` into the directory ``out`` (created): its figures (campbell.png, mode01.png, ...,
    one per mode solved) and, by ``settings.formats``, report.md, report.html and the CSV
    tables frequencies.csv, campbell.csv (FanDiagram.to_csv) and elastodyn.csv; returns the
    paths written.  Every file is written atomically; one that exists is replaced only with
    ``overwrite`` (symblade.files.ResultsFileExists), checked before any solve.  With
    ``overwrite``, the files of an earlier report in ``out`` that this one does not write
    (mode11.png ... after a run with more modes, report.html after one with --format html) are
    removed where symblade wrote them (_remove_earlier_report), so that ``out`` holds one
    report."""
    import matplotlib

    matplotlib.use("Agg")
    from .campbell_plot import plot_campbell
    from .html import markdown_html
    from .plots import save

    if settings.steps < 2:
        raise InputError(f"steps must be at least 2, got {settings.steps!r}")
    if not settings.rotor_speed_hz >= 0:
        raise InputError(f"rotor_speed_hz must be zero or positive, got "
                         f"{settings.rotor_speed_hz!r}")
    blade = blade_file.blade
    # (before the speeds are allocated, anything solved or the folder made)
    check_fan_size(blade, settings.steps, settings.n_elements, settings.n_modes, DEFAULT_ORDER,
                   resolve_equilibrium(blade, settings.equilibrium) == "deformed")
    out = Path(out)
    existing = [out / n for n in report_file_names(settings) if (out / n).exists()]
    if existing and not overwrite:
        raise ResultsFileExists(f"{existing[0]} exists; pass overwrite=True to replace it")
    out.mkdir(parents=True, exist_ok=True)
    solves = dict(n_elements=settings.n_elements, n_modes=settings.n_modes,
                  equilibrium=settings.equilibrium)
    result = solve(blade, settings.rotor_speed_hz, **solves)
    top = top_speed_hz(settings, result)
    if not top > 0:
        raise InputError(f"top_speed_hz must be positive, got {top!r}")
    fan = fan_diagram(blade, np.linspace(0.0, top, settings.steps), **solves)
    written = []

    def write(file_name, writer):
        path = out / file_name
        with atomic_output(path, overwrite) as temporary:
            writer(temporary)
        written.append(path)

    def write_figure(figure, file_name):
        write(file_name, lambda temporary: save(figure, temporary))

    rated = 60.0 * settings.rotor_speed_hz if settings.rotor_speed_hz > 0 else None
    write_figure(plot_campbell(fan, "rpm", ORDERS, rated=rated, rated_name="operating",
                               title=f"{name}: Campbell diagram",
                               max_frequency_hz=campbell_top_hz(fan),
                               label_speed_hz=settings.rotor_speed_hz or None,
                               tower_hz=settings.tower_hz), "campbell.png")
    lines = _blade_lines(name, blade_file) + _frequency_lines(result) + \
        _fan_lines(fan, "campbell.png", settings) + ["## Mode shapes", "",
                                           "Real and imaginary parts of flap w, lag v, "
                                           "elongation u (divided by the mode's largest "
                                           "displacement) and twist phi along the span, at "
                                           f"{_rpm(result.rotor_speed_hz)}, for each of the "
                                           f"{len(result.labels)} modes solved.", ""]
    for k in range(len(result.labels)):
        file_name = f"mode{k + 1:02d}.png"
        write_figure(result.plot_mode(k, title=name), file_name)
        lines += [f"![mode {k + 1}: {result.labels[k]}]({file_name})", ""]
    elastodyn_lines, fits = _elastodyn_lines(blade, result)
    lines += elastodyn_lines
    if "csv" in settings.formats:
        write("frequencies.csv", lambda temporary: write_frequencies_csv(result, temporary))
        write("campbell.csv", fan.to_csv)
        if fits is not None:
            write("elastodyn.csv", lambda temporary: write_elastodyn_csv(fits, temporary))
    markdown = "\n".join(lines)
    if "md" in settings.formats:
        write("report.md", lambda temporary: Path(temporary).write_text(markdown, encoding="utf-8"))
    if "html" in settings.formats:
        page = markdown_html(markdown, f"{name}: modes, Campbell diagram, mode shapes")
        write("report.html", lambda temporary: Path(temporary).write_text(page, encoding="utf-8"))
    if overwrite:
        _remove_earlier_report(out, written)
    return written
