"""Labels and figures an engineer trusts: mode titles say how a label's ordinal was found and
give the paper's label; legends name each branch at rest and, where it differs, at a second
speed; order labels on the top edge do not touch the title; the paper's + markers are drawn
over the x markers; every paper figure has a caption; the printed fan table ends at the last
speed."""
from dataclasses import replace

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

import symblade  # noqa: E402
from symblade.analysis.modes import COMPONENTS, kind_of  # noqa: E402
from symblade.cli import main  # noqa: E402
from symblade.reports import paper, plots  # noqa: E402
from symblade.reports.campbell_plot import legend_labels, plot_campbell  # noqa: E402


@pytest.fixture(scope="module")
def test01_fan():
    """The BModes sample blade up to 1.5 Hz, where its first flap and lag branches veer (the
    lower branch's mode is lag-dominated at the top speed)."""
    case = symblade.read_bmodes(symblade.data_path("Test01_nonunif_blade.bmi"))
    return symblade.fan_diagram(case.blade, np.linspace(0.0, 1.5, 4), 16, 4, threads=1)


def test_legend_names_branches_at_a_second_speed(test01_fan):
    fan = test01_fan
    texts, title = legend_labels(fan, "rpm")
    assert "90 rpm" in title and "0 rpm" in title
    # the label after the arrow is of the kind with the branch's largest energy share there
    changed = 0
    for j, (label, text) in enumerate(zip(fan.labels, texts)):
        later = text.split(" -> ")[-1]
        dominant = COMPONENTS[int(np.argmax(fan.participation[-1, j]))]
        assert kind_of(later) == {"flap": "flap", "lag": "lag", "torsion": "torsion",
                                  "elongation": "elongation"}[dominant]
        assert text.startswith(label)
        changed += " -> " in text
    assert changed >= 1  # the veering pair
    at_rest, rest_title = legend_labels(fan, "hz", speed_hz=0.0)
    assert at_rest == list(fan.labels) and "->" not in rest_title
    figure = plot_campbell(fan, "rpm", orders=(3,))
    shown = [t.get_text() for t in figure.axes[0].get_legend().get_texts()]
    assert shown[:len(texts)] == texts
    plt.close(figure)


# a title across the whole width of the axes, above any order label on the top edge
LONG_TITLE = ("a Campbell diagram whose title is long enough to reach across the whole axes, "
              "edge to edge")


def _overlap(a, b) -> bool:
    return a.x0 < b.x1 and b.x0 < a.x1 and a.y0 < b.y1 and b.y0 < a.y1


@pytest.mark.parametrize("draw", ["campbell", "fan"])
def test_order_labels_on_the_top_edge_clear_the_title(test01_fan, draw):
    fan = test01_fan
    if draw == "campbell":  # 9P leaves through the top, near the right edge
        figure = plot_campbell(fan, "rpm", orders=(3, 6, 9), title=LONG_TITLE)
    else:
        figure = plots.plot_fan(fan, per_rev=(1, 2, 3, 4, 5, 6, 8, 10), title=LONG_TITLE)
    figure.canvas.draw()
    renderer = figure.canvas.get_renderer()
    ax = figure.axes[0]
    title = ax.title.get_window_extent(renderer)
    above = [t for t in ax.texts if t.get_va() == "bottom"]
    assert above, "no order label on the top edge: the test does not test"
    for text in above:
        assert not _overlap(text.get_window_extent(renderer), title), text.get_text()
    plt.close(figure)


def test_paper_markers_drawn_over_the_multibody_ones(test01_fan):
    points = {0.0: test01_fan.frequencies_hz[0]}
    markers = {"x marks": ("x", points),
               "+ marks": ("+", points, {"color": "tab:red", "markersize": 13, "zorder": 6})}
    figure = plots.plot_fan(test01_fan, markers=markers)
    lines = {line.get_label(): line for line in figure.axes[0].lines}
    cross, plus = lines["x marks"], lines["+ marks"]
    assert cross.get_markersize() == 6 and cross.get_color() == "k"
    assert plus.get_markersize() > cross.get_markersize() and plus.get_zorder() > cross.get_zorder()
    plt.close(figure)


def test_mode_titles_say_the_label_source():
    case = symblade.read_bmodes(symblade.data_path("Test01_nonunif_blade.bmi"))
    result = symblade.solve(case.blade, case.rotor_speed_hz, 12, 3)
    by_order = replace(result, label_sources=("shape", "order", "shape"))
    figure = plots.plot_mode_components(by_order, 1, title="Fig. X", paper_label="1. Lag")
    title = figure.axes[0].get_title()
    assert title.startswith("Fig. X\nmode 2: ")
    assert "rank in frequency" in title and "paper: 1. Lag" in title
    # the shares that name the kind: the label's kind has the largest
    flap, lag, torsion, elongation = result.participation[1]
    assert (f"energy flap {flap:.2f}, lag {lag:.2f}, tors {torsion:.2f}, long {elongation:.2f}"
            in title)
    assert kind_of(result.labels[1]) == COMPONENTS[int(np.argmax(result.participation[1]))]
    plt.close(figure)
    figure = plots.plot_deformed_mode(by_order, 0)
    assert "zero crossings + 1" in figure.axes[0].get_title()
    plt.close(figure)


def test_every_paper_figure_has_a_caption():
    text = paper.figures_markdown(paper.FIGURES)
    sections = text.split("\n## ")[1:]
    assert len(sections) == len(paper.FIGURES)
    for section in sections:
        caption = section.split("\n\n")[2]
        assert len(caption) > 100 and not caption.startswith("!["), section[:60]
    fans = [s for s in sections if "_fan_" in s]
    assert all(f"n = {paper.ROTATING_TABLE_SPEED_HZ:g} Hz" in s for s in fans)


def test_printed_fan_table_ends_at_the_last_speed(capsys):
    assert main(["fan", str(symblade.data_path("princeton_I.toml")), "--to", "7", "--steps", "71",
                 "--modes", "2", "--elements", "8", "--threads", "1"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[1].split()[1:] == ["0", "1", "2", "3", "4", "5", "6", "7", "[Hz]"]
    # a selection of the speeds says so
    assert lines[4] == ("(8 of the 71 requested speeds shown, the first and the last among "
                        "them; --csv writes every speed)")
    assert main(["fan", str(symblade.data_path("princeton_I.toml")), "--to", "7", "--steps", "3",
                 "--modes", "2", "--elements", "8", "--threads", "1"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[1].split()[1:] == ["0", "3.5", "7", "[Hz]"]
    assert not any("requested speeds shown" in line for line in lines)


def test_right_edge_order_labels_do_not_overlap():
    """A slow rotor: 1P, 2P and 3P end a few points apart on a frequency axis reaching the
    fourth branch; their labels are spread to LABEL_SPACING_POINTS."""
    from symblade.reports.campbell_plot import LABEL_SPACING_POINTS, RIGHT_EDGE_LABEL

    case = symblade.read_bmodes(symblade.data_path("Test01_nonunif_blade.bmi"))
    fan = symblade.fan_diagram(case.blade, np.linspace(0.0, 0.15, 3), 12, 4, threads=1)
    figure = plot_campbell(fan, "rpm", orders=(1, 2, 3))
    figure.canvas.draw()
    renderer = figure.canvas.get_renderer()
    ax = figure.axes[0]
    labels = [t for t in ax.texts if t.get_gid() == RIGHT_EDGE_LABEL]
    assert len(labels) == 3
    ends = sorted(ax.transData.transform(t.xy)[1] * 72 / figure.dpi for t in labels)
    assert min(np.diff(ends)) < LABEL_SPACING_POINTS  # the lines' ends are crowded
    boxes = [t.get_window_extent(renderer) for t in labels]
    assert not any(_overlap(a, b) for i, a in enumerate(boxes) for b in boxes[i + 1:])
    plt.close(figure)


def test_tower_frequencies_are_labelled_horizontal_lines(test01_fan):
    from symblade.reports.campbell_plot import TOWER_LABEL

    figure = plot_campbell(test01_fan, "rpm", orders=(3,), tower_hz=(1.5, 0.3))
    ax = figure.axes[0]
    dotted = [line for line in ax.lines if np.ptp(line.get_ydata()) == 0.0
              and line.get_color() == "0.2"]
    assert sorted(float(line.get_ydata()[0]) for line in dotted) == [0.3, 1.5]
    assert [t.get_text() for t in ax.texts if t.get_gid() == TOWER_LABEL] == \
        ["tower 1: 0.3 Hz", "tower 2: 1.5 Hz"]  # numbered from the lowest
    assert [t.get_text() for t in ax.get_legend().get_texts()].count("tower") == 1
    plt.close(figure)
    per_rev = plot_campbell(test01_fan, "per-rev", orders=(3,), tower_hz=(0.3,))
    curve = next(line for line in per_rev.axes[0].lines if line.get_color() == "0.2")
    moving = test01_fan.rotor_speeds_hz[test01_fan.rotor_speeds_hz > 0]
    assert np.allclose(curve.get_ydata(), 0.3 / moving)  # f_t / n
    plt.close(per_rev)
    with pytest.raises(ValueError, match="tower_hz"):
        plot_campbell(test01_fan, "rpm", tower_hz=(-1.0,))


@pytest.mark.parametrize("unit", ["rpm", "per-rev"])
def test_labels_of_close_tower_frequencies_do_not_overlap(test01_fan, unit):
    """Two tower modes 0.05 Hz apart (a few points on the frequency axis): their labels are
    spread apart, each on a box that reads over the branches."""
    from symblade.reports.campbell_plot import LABEL_SPACING_POINTS, TOWER_LABEL

    figure = plot_campbell(test01_fan, unit, orders=(3,), tower_hz=(1.0, 1.05), rated=None)
    figure.canvas.draw()
    ax = figure.axes[0]
    labels = [t for t in ax.texts if t.get_gid() == TOWER_LABEL]
    assert len(labels) == 2
    lines = sorted(ax.transData.transform(t.xy)[1] * 72 / figure.dpi for t in labels)
    assert np.diff(lines)[0] < LABEL_SPACING_POINTS  # the lines themselves are crowded
    boxes = [t.get_window_extent(figure.canvas.get_renderer()) for t in labels]
    assert not _overlap(*boxes)
    assert all(t.get_bbox_patch() is not None and t.get_zorder() > 3 for t in labels)
    plt.close(figure)


def test_inline_order_labels_sit_on_their_lines_along_them(test01_fan):
    from symblade.reports.campbell_plot import INLINE_LABEL

    figure = plot_campbell(test01_fan, "rpm", orders=(1, 3, 6, 9), order_labels="inline",
                           title=LONG_TITLE)
    figure.canvas.draw()
    renderer = figure.canvas.get_renderer()
    ax = figure.axes[0]
    labels = {t.get_text(): t for t in ax.texts if t.get_gid() == INLINE_LABEL}
    assert sorted(labels) == ["1P", "3P", "6P", "9P"]
    title = ax.title.get_window_extent(renderer)
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    for text, label in labels.items():
        k = int(text[:-1])
        x, y = label.get_position()
        assert y == pytest.approx(k * x / 60.0)  # on f = k n, n in rpm
        assert x0 < x < x1 and y0 < y < y1
        # turned as the line appears: the slope in pixels of f = k n
        dx, dy = np.diff(ax.transData.transform([(0.0, 0.0), (x1, k * x1 / 60.0)]), axis=0)[0]
        assert label.get_rotation() == pytest.approx(np.degrees(np.arctan2(dy, dx)) % 360,
                                                     abs=0.01)
        assert not _overlap(label.get_window_extent(renderer), title)
    assert not [t for t in ax.texts if t.get_gid() == "order label, right edge"]
    plt.close(figure)


@pytest.fixture
def captured_campbell(monkeypatch):
    """The figures `symblade fan --plot` draws, kept open for inspection."""
    from symblade.reports import campbell_plot

    drawn = []

    def plot_and_keep(*args, **kwargs):
        figure = real(*args, **kwargs)
        drawn.append((args[0], [t.get_text() for t in figure.axes[0].get_legend().get_texts()],
                      [t.get_text() for t in figure.axes[0].texts]))
        return figure

    real = campbell_plot.plot_campbell
    monkeypatch.setattr(campbell_plot, "plot_campbell", plot_and_keep)
    return drawn


def test_fan_command_legend_names_branches_at_the_rated_speed(captured_campbell, tmp_path):
    path = symblade.data_path("Test01_nonunif_blade.bmi")
    arguments = ["fan", str(path), "--rpm", "--to", "90", "--steps", "4", "--modes", "4",
                 "--elements", "16", "--threads", "1", "--orders", "3", "--tower", "0.3,1.5"]
    assert main(arguments + ["--rated", "90", "--plot", str(tmp_path / "a.png")]) == 0
    fan, legend, texts = captured_campbell[-1]
    at_rated = fan.results[-1]
    for j, text in enumerate(legend[:len(fan.labels)]):
        mode = int(np.argmin(np.abs(at_rated.frequencies_hz - fan.frequencies_hz[-1, j])))
        assert text.split(" -> ")[-1] == at_rated.labels[mode]
    assert any(" -> " in text for text in legend)  # the veering pair is renamed at 90 rpm
    assert "tower 1: 0.3 Hz" in texts and "tower 2: 1.5 Hz" in texts
    assert main(arguments + ["--rated", "0", "--plot", str(tmp_path / "b.png")]) == 0
    fan, legend, _ = captured_campbell[-1]
    assert legend[:len(fan.labels)] == list(fan.labels)  # at rest: the branches' own names


@pytest.mark.parametrize("tower", ["0.2,x", "0.2,-1", ","])
def test_fan_command_refuses_bad_tower_frequencies(tower, capsys):
    assert main(["fan", str(symblade.data_path("princeton_I.toml")), "--tower", tower]) == 2
    error = capsys.readouterr().err
    assert "--tower" in error and repr(tower) in error


def test_operating_modes_figure_names_each_mode_at_both_ends_of_the_sweep():
    import pandas as pd

    from symblade.reports.operating_figures import plot_modes

    table = pd.DataFrame({"wind_speed": [5.0, 8.0, 11.0],
                          "fn_1": [0.6, 0.6, 0.6], "f_1": [0.6, 0.61, 0.62],
                          "zeta_1": [0.01, 0.02, 0.03], "label_1": ["1. Flap"] * 3,
                          "fn_2": [0.9, 0.9, 0.9], "f_2": [0.9, 0.91, 0.92],
                          "zeta_2": [0.005, 0.004, 0.003],
                          "label_2": ["1. Lag", "1. Lag", "2. Flap"]})
    figure = plot_modes(table, title="sweep")
    upper, lower = figure.axes
    assert [t.get_text() for t in upper.get_legend().get_texts()] == \
        ["1: 1. Flap", "2: 1. Lag -> 2. Flap"]
    assert upper.get_title() == "sweep" and upper.get_ylabel() == "damped frequency [Hz]"
    assert lower.get_xlabel() == "wind speed [m/s]"
    assert np.allclose(lower.lines[0].get_ydata(), [1.0, 2.0, 3.0])  # damping in %
    plt.close(figure)


def test_report_campbell_draws_the_tower_and_names_branches_at_the_operating_speed(
        captured_campbell, tmp_path, capsys):
    out = tmp_path / "report"
    argv = ["report", str(symblade.data_path("Test01_nonunif_blade.bmi")), "--elements", "12",
            "--modes", "4", "--steps", "3", "--out", str(out), "--tower", "0.3,2.5"]
    assert main(argv) == 0
    fan, legend, texts = captured_campbell[-1]
    assert "tower 1: 0.3 Hz" in texts and "tower 2: 2.5 Hz" in texts
    operating = int(np.argmin(np.abs(fan.rotor_speeds_hz - 1.0)))  # the file's 60 rpm
    result = fan.results[operating]
    for j, text in enumerate(legend[:len(fan.labels)]):
        mode = int(np.argmin(np.abs(result.frequencies_hz - fan.frequencies_hz[operating, j])))
        assert text.split(" -> ")[-1] == result.labels[mode]
    text = (out / "report.md").read_text()
    assert "dotted: the tower frequencies 0.3, 2.5 Hz" in text
    assert "its label at the fan's speed nearest the operating speed where the two differ" in text
    assert main([*argv[:-1], "0.3,zero", "--force"]) == 2
    assert "--tower" in capsys.readouterr().err
