"""Campbell diagrams (matplotlib): tracked branches against rotor speed in rpm or Hz with the
excitation orders nP, a rated-speed line and the crossings; or per rev (f / n against the speed),
the rotorcraft form, where the orders are horizontal lines.

Every branch has its own colour; the line style tells the kind (flap solid, lag dashed, torsion
dash-dot, elongation dotted).  Branch names ("1. Flap": the label of the branch's mode at the
lowest speed of the fan, symblade.analysis.fan) go in a legend beside the axes, order labels
outside the axes where their line leaves them, the rated-speed label in the widest gap between
the branches, so that no text sits on a curve.
"""
from __future__ import annotations

import numpy as np

from ..analysis.campbell import WIND_ORDERS, campbell_crossings
from ..analysis.modes import kind_of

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


def _speed_text(fan, unit) -> str:
    """The speed at which the branches are labelled (the fan's lowest), in the axis unit."""
    speed = float(np.asarray(fan.rotor_speeds_hz, dtype=float)[0])
    return f"{speed * 60:g} rpm" if unit == "rpm" else f"{speed:g} Hz"


def order_label(ax, k, x, scale, top, text=None):
    """The label (``text``, default "kP") of the order line f = k n (x = n * scale), outside
    the axes where the line leaves them -- beside the right edge, or above the top edge for a
    line that leaves through the top -- so that it covers no branch."""
    x_end = x[-1]
    if k * x_end / scale <= top:
        ax.annotate(text or f"{k}P", (x_end, k * x_end / scale), xytext=(8, 0),
                    textcoords="offset points", fontsize=8, color="0.3", ha="left",
                    va="center", annotation_clip=False)
    else:
        ax.annotate(text or f"{k}P", (top * scale / k, top), xytext=(0, 2),
                    textcoords="offset points", fontsize=8, color="0.3", ha="center",
                    va="bottom", annotation_clip=False)


def _rated_label(ax, rated, unit, top, x, curves):
    """The rated-speed label beside its line, in the widest gap between the branches."""
    levels = sorted([0.0, top, *(float(np.interp(rated, x, c)) for c in curves)])
    gaps = [(b - a, 0.5 * (a + b)) for a, b in zip(levels, levels[1:])]
    _, middle = max(gaps)
    ax.annotate(f"rated {rated:g} {'rpm' if unit == 'rpm' else 'Hz'}", (rated, middle),
                xytext=(-4, 0), textcoords="offset points", rotation=90, ha="right",
                va="center", fontsize=8, zorder=6)


def plot_campbell(fan, unit: str = "rpm", orders=WIND_ORDERS, rated=None, crossings=True,
                  title=None, ax=None, max_frequency_hz=None):
    """Campbell diagram of a FanDiagram.

    ``unit``: "rpm" or "hz" (the rotor speed axis; frequencies in Hz) or "per-rev" (f / n
    against the rotor speed, n / rated when ``rated`` is given).  ``orders``: the excitation
    orders k of the lines f = k n.  ``rated``: the rated rotor speed in the unit of the axis
    (rpm for "rpm", Hz otherwise), drawn as a vertical line.  ``crossings``: mark the crossings
    of the branches with the orders (analysis.campbell).  A damped fan (any damping ratio not
    zero, FanDiagram.damped) drawn on a figure of its own gets a second panel below the
    frequencies, the branches' damping ratios [%] against the same speed axis, as HAWCStab2's
    users plot them (the frequencies are then the damped ones).  Returns the figure.
    """
    import matplotlib.pyplot as plt

    if unit not in UNITS:
        raise ValueError(f"unit must be one of {', '.join(UNITS)}, got {unit!r}")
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
    if unit == "per-rev":
        _per_rev(ax, fan, speeds, frequencies, styles, orders, rated)
    else:
        scale = 60.0 if unit == "rpm" else 1.0
        x = speeds * scale
        top = max_frequency_hz or float(frequencies.max()) * 1.08
        curves = [frequencies[:, j] for j in range(frequencies.shape[1])]
        for k in orders:
            ax.plot(x, k * speeds, color="0.55", linewidth=0.9, zorder=1)
            order_label(ax, k, x, scale, top)
        for j, (label, (colour, style, marker)) in enumerate(zip(fan.labels, styles)):
            ax.plot(x, frequencies[:, j], color=colour, linestyle=style, marker=marker,
                    markevery=max(1, len(x) // 8), markersize=4, linewidth=1.7, label=label,
                    zorder=3)
        if crossings:
            found = [c for c in campbell_crossings(fan, orders) if c.frequency_hz <= top]
            if found:
                ax.plot([c.rotor_speed_hz * scale for c in found],
                        [c.frequency_hz for c in found], "o", markersize=6, markerfacecolor="none",
                        markeredgecolor="k", markeredgewidth=1.0, zorder=5, label="crossing")
        if rated is not None:
            ax.axvline(rated, color="k", linestyle=(0, (5, 3)), linewidth=1.0, zorder=2)
            _rated_label(ax, rated, unit, top, x, curves)
        ax.set_xlim(x[0], x[-1])
        ax.set_ylim(0.0, top)
        ax.set_xlabel(f"rotor speed [{'rpm' if unit == 'rpm' else 'Hz'}]")
        ax.set_ylabel("frequency [Hz]")
    ax.set_title(title or "Campbell diagram")
    ax.grid(True, linewidth=0.3, color="0.85")
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.06, 1.0),
              title=f"branch: its mode\nat {_speed_text(fan, unit)}", title_fontsize=8,
              frameon=False)
    if damping_ax is not None:
        _damping_panel(damping_ax, fan, speeds, styles, unit, rated)
        ax.set_xlabel("")
    figure.tight_layout()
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


def _per_rev(ax, fan, speeds, frequencies, styles, orders, rated):
    """f / n against n (or n / rated): the orders are horizontal lines."""
    moving = speeds > 0
    x = speeds[moving] / rated if rated else speeds[moving]
    ratio = frequencies[moving] / speeds[moving, None]
    top = max(max(orders, default=0) + 1.0, float(ratio[-1].max()) * 1.1)  # all at top speed
    for k in orders:
        ax.axhline(k, color="0.55", linewidth=0.9, zorder=1)
        if k <= top:  # beside the right edge, where it covers no branch
            ax.annotate(f"{k}P", (x[-1], k), xytext=(3, 0), textcoords="offset points",
                        fontsize=8, color="0.3", ha="left", va="center", annotation_clip=False)
    for j, (label, (colour, style, marker)) in enumerate(zip(fan.labels, styles)):
        ax.plot(x, ratio[:, j], color=colour, linestyle=style, marker=marker,
                markevery=max(1, len(x) // 8), markersize=4, linewidth=1.7, label=label,
                zorder=3)
    if rated:
        ax.axvline(1.0, color="k", linestyle=(0, (5, 3)), linewidth=1.0)
    ax.set_xlim(x[0], x[-1])
    ax.set_ylim(0.0, top)
    ax.set_xlabel("rotor speed / rated speed [-]" if rated else "rotor speed [Hz]")
    ax.set_ylabel("frequency per rev f / n [-]")
