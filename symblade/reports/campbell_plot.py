"""Campbell diagrams (matplotlib): tracked branches against rotor speed in rpm or Hz with the
excitation orders nP, a rated-speed line and the crossings; or per rev (f / n against the speed),
the rotorcraft form, where the orders are horizontal lines.

Every branch has its own colour; the line style tells the kind (flap solid, lag dashed, torsion
dash-dot, elongation dotted).  Branch names ("1. Flap": the label of the branch's mode at the
lowest speed of the fan, symblade.analysis.fan, followed by its label at a second speed, the
highest by default, where the two differ: legend_labels) go in a legend beside the axes, order
labels outside the axes where their line leaves them (the title raised above those on the top
edge) or, on request, on the lines themselves, the rated-speed label in the widest gap between
the branches, so that no text sits on a curve.  Tower frequencies, when given, are horizontal
dotted lines labelled inside the axes.
"""
from __future__ import annotations

import math

import numpy as np

from ..analysis.campbell import WIND_ORDERS, campbell_crossings
from ..analysis.modes import kind_of
from ..errors import InputError

UNITS = ("rpm", "hz", "per-rev")
KIND_STYLES = {"flap": "-", "lag": "--", "torsion": "-.", "elongation": ":"}
# Branch colours: distinct hues (tab10 without its grey, which the n/rev lines have, and six
# more), so that no two branches of a fan diagram look alike; the line style tells the kind.
BRANCH_COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown",
                  "tab:pink", "black", "tab:olive", "tab:cyan", "navy", "gold", "lime",
                  "darkmagenta", "teal")


def branch_styles(labels) -> list:
    """(colour, line style, marker) per branch: a colour of its own (markers added once the
    colours run out), the line style of its kind."""
    markers = (None, "o", "s", "^")
    return [(BRANCH_COLOURS[j % len(BRANCH_COLOURS)], KIND_STYLES[kind_of(label)],
             markers[(j // len(BRANCH_COLOURS)) % len(markers)]) for j, label in enumerate(labels)]


def _speed_text(speed_hz: float, unit) -> str:
    """A rotor speed [Hz] in the axis unit."""
    return f"{speed_hz * 60:.4g} rpm" if unit == "rpm" else f"{speed_hz:.4g} Hz"


def branch_labels_at(fan, speed_hz: float) -> list | None:
    """The label of each branch's mode at the fan's speed nearest ``speed_hz`` [Hz] (the mode of
    that speed's result whose frequency the branch has), or None for a fan without its results."""
    if not fan.results:
        return None
    index = int(np.argmin(np.abs(np.asarray(fan.rotor_speeds_hz) - speed_hz)))
    result = fan.results[index]
    return [result.labels[int(np.argmin(np.abs(result.frequencies_hz - f)))]
            for f in fan.frequencies_hz[index]]


def legend_labels(fan, unit: str = "hz", speed_hz: float | None = None) -> tuple:
    """(legend texts, legend title) of the branches: each branch by its label at the fan's
    lowest speed, followed by "-> label at <speed>" where its mode at ``speed_hz`` [Hz] (default:
    the highest speed of the fan) has another label.  ``unit``: "rpm" writes the speeds in
    rpm, otherwise Hz."""
    speeds = np.asarray(fan.rotor_speeds_hz, dtype=float)
    first = _speed_text(float(speeds[0]), unit)
    speed_hz = float(speeds[-1]) if speed_hz is None else float(speed_hz)
    index = int(np.argmin(np.abs(speeds - speed_hz)))
    later = branch_labels_at(fan, speed_hz) if index > 0 else None
    if later is None or later == list(fan.labels):
        return list(fan.labels), f"branch: its mode\nat {first}"
    second = _speed_text(float(speeds[index]), unit)
    texts = [label if label == other else f"{label} -> {other}"
             for label, other in zip(fan.labels, later)]
    return texts, f"branch: its mode at {first}\n-> its mode at {second}\n(where it differs)"


def order_label(ax, k, x, scale, top, text=None) -> bool:
    """The label (``text``, default "kP") of the order line f = k n (x = n * scale), outside
    the axes where the line leaves them -- beside the right edge, or above the top edge for a
    line that leaves through the top -- so that it covers no branch.  True for a label above the
    top edge (the title must then leave room: TITLE_PAD_ABOVE_LABELS)."""
    x_end = x[-1]
    if k * x_end / scale <= top:
        ax.annotate(text or f"{k}P", (x_end, k * x_end / scale), xytext=(8, 0),
                    textcoords="offset points", fontsize=8, color="0.3", ha="left",
                    va="center", annotation_clip=False, gid=RIGHT_EDGE_LABEL)
        return False
    ax.annotate(text or f"{k}P", (top * scale / k, top), xytext=(0, 2),
                textcoords="offset points", fontsize=8, color="0.3", ha="center",
                va="bottom", annotation_clip=False)
    return True


# The title's distance [points] above the axes when order labels sit on the top edge (their
# 8-point text 2 points above it), so that the two never touch.
TITLE_PAD_ABOVE_LABELS = 16.0
RIGHT_EDGE_LABEL = "order label, right edge"
LABEL_SPACING_POINTS = 9.0  # least distance of two right-edge labels (8-point text)


def spread_edge_labels(ax, gid=RIGHT_EDGE_LABEL) -> None:
    """Move the labels of ``gid`` (default: the order labels beside the right edge; also the
    tower frequencies' labels, TOWER_LABEL) apart, upwards in order of height, until neighbours
    are at least LABEL_SPACING_POINTS apart, so that the labels of lines close together (1P, 2P,
    3P of a slow rotor; two tower modes) do not print over each other.  Call once the axes'
    limits and layout are final."""
    labels = [t for t in ax.texts if t.get_gid() == gid]
    points_per_pixel = 72.0 / ax.figure.dpi
    heights = [(ax.transData.transform(t.xy)[1] * points_per_pixel + t.xyann[1], t)
               for t in labels]
    previous = -np.inf
    for height, label in sorted(heights, key=lambda item: item[0]):
        placed = max(height, previous + LABEL_SPACING_POINTS)
        label.xyann = (label.xyann[0], label.xyann[1] + placed - height)
        previous = placed


ORDER_LABEL_PLACES = ("edge", "inline")
INLINE_LABEL = "order label, on its line"
TOWER_LABEL = "tower frequency label"
# Where along its visible part an order line carries its inline label (0 start, 1 end): near
# the end, where the lines of a fan are furthest apart.
INLINE_LABEL_POSITION = 0.85


def inline_order_label(ax, k, x, scale, top, text=None) -> None:
    """The label ("kP") of the order line f = k n written on the line, at INLINE_LABEL_POSITION
    of its part inside the axes, on a white box so that the line reads through it; its angle is
    set by turn_inline_labels once the layout is final."""
    x_end = min(x[-1], top * scale / k) if k > 0 else x[-1]
    if not x_end > x[0]:  # the line is above the axes from their left edge on
        return
    at = x[0] + INLINE_LABEL_POSITION * (x_end - x[0])
    ax.text(at, k * at / scale, text or f"{k}P", fontsize=8, color="0.25", ha="center",
            va="center", rotation_mode="anchor", zorder=4, gid=INLINE_LABEL,
            bbox={"boxstyle": "round,pad=0.15", "facecolor": "white", "edgecolor": "none"})


def turn_inline_labels(ax) -> None:
    """Turn every inline order label along its line f = k n as the line appears on screen
    (k from the label's position); call once the axes' limits and layout are final."""
    for label in (t for t in ax.texts if t.get_gid() == INLINE_LABEL):
        x, y = label.get_position()
        start, end = ax.transData.transform([(0.0, 0.0), (x, y)])
        label.set_rotation(float(np.degrees(np.arctan2(end[1] - start[1], end[0] - start[0]))))


def _tower_line(ax, x, curve, mode, frequency, top, at) -> None:
    """A tower frequency: a dark dotted line (curve against x), in the legend once as "tower",
    labelled "tower k: f Hz" just above the line at its end ``at`` (0 the left end, -1 the
    right) where that is below ``top``, on a white box over the branches it may cross (the
    labels of close tower modes spread apart by plot_campbell)."""
    ax.plot(x, curve, color="0.2", linestyle=(0, (1, 1.5)), linewidth=1.4, zorder=2,
            label="tower" if mode == 1 else None)
    if curve[at] < top:
        ax.annotate(f"tower {mode}: {frequency:.3g} Hz", (x[at], curve[at]),
                    xytext=(4 if at == 0 else -4, 2), textcoords="offset points", fontsize=8,
                    color="0.2", ha="left" if at == 0 else "right", va="bottom", zorder=4,
                    gid=TOWER_LABEL, bbox={"boxstyle": "round,pad=0.1", "facecolor": "white",
                                           "edgecolor": "none", "alpha": 0.8})


def _rated_label(ax, rated, unit, top, x, curves, name="rated"):
    """The rated-speed label (``name`` and the speed) beside its line, in the widest gap
    between the branches."""
    levels = sorted([0.0, top, *(level for level in (float(np.interp(rated, x, c))
                                                     for c in curves) if level < top)])
    gaps = [(b - a, 0.5 * (a + b)) for a, b in zip(levels, levels[1:])]
    _, middle = max(gaps)
    ax.annotate(f"{name} {rated:g} {'rpm' if unit == 'rpm' else 'Hz'}", (rated, middle),
                xytext=(-4, 0), textcoords="offset points", rotation=90, ha="right",
                va="center", fontsize=8, zorder=6)


def plot_campbell(fan, unit: str = "rpm", orders=WIND_ORDERS, rated=None, crossings=True,
                  title=None, ax=None, max_frequency_hz=None, label_speed_hz=None,
                  rated_name="rated", tower_hz=(), order_labels="edge"):
    """Campbell diagram of a FanDiagram.

    ``unit``: "rpm" or "hz" (the rotor speed axis; frequencies in Hz) or "per-rev" (f / n
    against the rotor speed, n / rated when ``rated`` is given).  ``orders``: the excitation
    orders k of the lines f = k n.  ``rated``: the rated rotor speed in the unit of the axis
    (rpm for "rpm", Hz otherwise), drawn as a vertical line.  ``max_frequency_hz``: the top of
    the frequency axis (default: above every branch); branches wholly above it are left out of
    the drawing and the legend.  ``crossings``: mark the crossings
    of the branches with the orders (analysis.campbell).  ``label_speed_hz`` [Hz]: the second
    speed whose labels the legend adds where they differ (legend_labels; default the highest).
    ``rated_name``: the word the rated line's label starts with (e.g. "operating").
    ``tower_hz``: tower frequencies [Hz], drawn as horizontal dotted lines labelled "tower k:
    f Hz" inside the left edge (per rev: the curves f_t / n, labelled at the right edge), the
    k-th tower mode being the k-th lowest.
    ``order_labels``: "edge" writes each order's "kP" outside the axes where its line leaves
    them; "inline" writes it on the line itself, turned along it, near its end inside the axes
    (per rev the orders are horizontal lines, labelled beside the right edge either way).
    A damped fan (any damping ratio not zero, FanDiagram.damped) drawn on a figure of its own
    gets a second panel below the frequencies, the branches' damping ratios [%] against the same
    speed axis, as HAWCStab2's users plot them (the frequencies are then the damped ones).
    Returns the figure.
    """
    import matplotlib.pyplot as plt

    if unit not in UNITS:
        raise ValueError(f"unit must be one of {', '.join(UNITS)}, got {unit!r}")
    if order_labels not in ORDER_LABEL_PLACES:
        raise InputError(f"order_labels must be one of {', '.join(ORDER_LABEL_PLACES)}, got "
                         f"{order_labels!r}")
    tower_hz = sorted(float(f) for f in tower_hz)
    if any(not (math.isfinite(f) and f > 0.0) for f in tower_hz):
        raise InputError(f"tower_hz must be positive finite frequencies [Hz], got {tower_hz}")
    damping_ax = None
    if ax is None and getattr(fan, "damped", False):
        figure, (ax, damping_ax) = plt.subplots(2, 1, figsize=(9.0, 8.4), sharex=True,
                                                gridspec_kw={"height_ratios": (2.0, 1.0)})
    elif ax is None:
        figure, ax = plt.subplots(figsize=(9.0, 5.6))
    else:
        figure = ax.figure
    speeds = np.asarray(fan.rotor_speeds_hz, dtype=float)
    frequencies = np.asarray(fan.frequencies_hz, dtype=float)
    styles = branch_styles(fan.labels)
    texts, legend_title = legend_labels(fan, unit, label_speed_hz)
    above = False
    if unit == "per-rev":
        _per_rev(ax, texts, speeds, frequencies, styles, orders, rated, tower_hz)
    else:
        scale = 60.0 if unit == "rpm" else 1.0
        x = speeds * scale
        top = max_frequency_hz or float(frequencies.max()) * 1.08
        curves = [frequencies[:, j] for j in range(frequencies.shape[1])]
        for k in orders:
            ax.plot(x, k * speeds, color="0.55", linewidth=0.9, zorder=1)
            if order_labels == "inline":
                inline_order_label(ax, k, x, scale, top)
            else:
                above |= order_label(ax, k, x, scale, top)
        for j, (label, (colour, style, marker)) in enumerate(zip(texts, styles)):
            if frequencies[:, j].min() >= top:  # above the axes throughout: not in the legend
                continue
            ax.plot(x, frequencies[:, j], color=colour, linestyle=style, marker=marker,
                    markevery=max(1, len(x) // 8), markersize=4, linewidth=1.7, label=label,
                    zorder=3)
        for mode, frequency in enumerate(tower_hz, 1):
            _tower_line(ax, x, np.full_like(x, frequency), mode, frequency, top, 0)
        if crossings:
            found = [c for c in campbell_crossings(fan, orders) if c.frequency_hz <= top]
            if found:
                ax.plot([c.rotor_speed_hz * scale for c in found],
                        [c.frequency_hz for c in found], "o", markersize=6, markerfacecolor="none",
                        markeredgecolor="k", markeredgewidth=1.0, zorder=5, label="crossing")
        if rated is not None:
            ax.axvline(rated, color="k", linestyle=(0, (5, 3)), linewidth=1.0, zorder=2)
            _rated_label(ax, rated, unit, top, x, curves, rated_name)
        ax.set_xlim(x[0], x[-1])
        ax.set_ylim(0.0, top)
        ax.set_xlabel(f"rotor speed [{'rpm' if unit == 'rpm' else 'Hz'}]")
        ax.set_ylabel("frequency [Hz]")
    ax.set_title(title or "Campbell diagram", pad=TITLE_PAD_ABOVE_LABELS if above else None)
    ax.grid(True, linewidth=0.3, color="0.85")
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.06, 1.0), title=legend_title,
              title_fontsize=8, frameon=False)
    if damping_ax is not None:
        _damping_panel(damping_ax, fan, speeds, styles, unit, rated)
        ax.set_xlabel("")
    figure.tight_layout()
    spread_edge_labels(ax)
    spread_edge_labels(ax, TOWER_LABEL)
    if order_labels == "inline":
        turn_inline_labels(ax)
    return figure


def _damping_panel(ax, fan, speeds, styles, unit, rated):
    """The branches' damping ratios [%] against the speed axis of the frequency panel."""
    ratios = 100.0 * np.asarray(fan.damping_ratios, dtype=float)
    if unit == "per-rev":
        moving = speeds > 0
        x, ratios = (speeds[moving] / rated if rated else speeds[moving]), ratios[moving]
        ax.set_xlabel("rotor speed / rated" if rated else "rotor speed [Hz]")
    else:
        x = speeds * (60.0 if unit == "rpm" else 1.0)
        ax.set_xlabel(f"rotor speed [{'rpm' if unit == 'rpm' else 'Hz'}]")
    for j, (colour, style, marker) in enumerate(styles):
        ax.plot(x, ratios[:, j], color=colour, linestyle=style, marker=marker,
                markevery=max(1, len(x) // 8), markersize=4, linewidth=1.7)
    ax.set_ylabel("damping ratio [%]")
    ax.set_ylim(bottom=min(0.0, float(ratios.min()) * 1.1))
    ax.grid(True, linewidth=0.3, color="0.85")


def _per_rev(ax, texts, speeds, frequencies, styles, orders, rated, tower_hz=()):
    """f / n against n (or n / rated): the orders are horizontal lines, a tower frequency
    f_t the curve f_t / n."""
    moving = speeds > 0
    x = speeds[moving] / rated if rated else speeds[moving]
    ratio = frequencies[moving] / speeds[moving, None]
    top = max(max(orders, default=0) + 1.0, float(ratio[-1].max()) * 1.1)  # all at top speed
    for k in orders:
        ax.axhline(k, color="0.55", linewidth=0.9, zorder=1)
        if k <= top:  # beside the right edge, where it covers no branch
            ax.annotate(f"{k}P", (x[-1], k), xytext=(3, 0), textcoords="offset points",
                        fontsize=8, color="0.3", ha="left", va="center", annotation_clip=False)
    for j, (label, (colour, style, marker)) in enumerate(zip(texts, styles)):
        ax.plot(x, ratio[:, j], color=colour, linestyle=style, marker=marker,
                markevery=max(1, len(x) // 8), markersize=4, linewidth=1.7, label=label,
                zorder=3)
    for mode, frequency in enumerate(tower_hz, 1):
        _tower_line(ax, x, frequency / speeds[moving], mode, frequency, top, -1)
    if rated:
        ax.axvline(1.0, color="k", linestyle=(0, (5, 3)), linewidth=1.0)
    ax.set_xlim(x[0], x[-1])
    ax.set_ylim(0.0, top)
    ax.set_xlabel("rotor speed / rated speed [-]" if rated else "rotor speed [Hz]")
    ax.set_ylabel("frequency per rev f / n [-]")
