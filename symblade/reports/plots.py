"""Figures like the paper's: fan diagrams (Figs. 7-10), cutting forces (Figs. 5-6), mode
components (Figs. 14-17) and drawings of deformed modes (Figs. 11-13).  matplotlib."""
from __future__ import annotations

import numpy as np

# The paper's Figs. 7-10 name branches in their own notation; symblade's labels translate so.
PAPER_NOTATION = "paper's notation: 1. Flap = 1.ZZ, 1. Lag = 1.YY, 1. Tors = 1.TT, 1. Long = 1.XX"


def _axes(ax, **subplot):
    import matplotlib.pyplot as plt

    if ax is None:
        figure, ax = plt.subplots(**subplot)
        return figure, ax
    return ax.figure, ax


def plot_fan(fan, ax=None, per_rev=(1, 2, 3, 4, 5, 6), title=None, markers=None,
             paper_notation=False, label_speed_hz=None):
    """Tracked branches over rotor speed, each in its own colour with the line style of its kind
    (flap solid, lag dashed, torsion dash-dot, elongation dotted); the n/rev lines grey, each
    labelled where its line leaves the axes.  Branches are named in a legend beside the axes by
    their mode at the fan's lowest speed (symblade.analysis.fan) and, where it differs, their
    mode at ``label_speed_hz`` [Hz] (default the highest speed; campbell_plot.legend_labels).

    ``markers``: optional {legend text: (matplotlib marker, {rotor_speed_hz: frequencies}[,
    {matplotlib line options}])}, e.g. a second method's results at a few speeds (the paper's
    "x"); black, 6 points, unless the options say otherwise.  ``paper_notation``: the legend
    also translates the labels into the notation of the paper's Figs. 7-10.
    """
    from .campbell_plot import (TITLE_PAD_ABOVE_LABELS, branch_styles, legend_labels, order_label,
                                spread_edge_labels)

    figure, ax = _axes(ax, figsize=(10.0, 6.0))
    speeds = fan.rotor_speeds_hz
    top = fan.frequencies_hz.max() * 1.05
    texts, legend_title = legend_labels(fan, "hz", label_speed_hz)
    above = False
    for j, (label, (colour, style, marker)) in enumerate(zip(texts,
                                                             branch_styles(fan.labels))):
        ax.plot(speeds, fan.frequencies_hz[:, j], color=colour, linestyle=style, linewidth=1.6,
                marker=marker, markevery=max(1, len(speeds) // 8), markersize=4, label=label,
                zorder=3)
    for k in per_rev:
        ax.plot(speeds, k * speeds, color="0.6", linewidth=0.8, zorder=1)
        if k * speeds[-1] > 0.02 * top:
            above |= order_label(ax, k, speeds, 1.0, top, text=f"{k}/rev")
    for text, (marker, points, *options) in (markers or {}).items():
        if not points:
            continue
        speeds_ = np.concatenate([np.full(len(v), n) for n, v in points.items()])
        values = np.concatenate([np.asarray(v, dtype=float) for v in points.values()])
        style = {"color": "k", "markersize": 6, "zorder": 5, **(options[0] if options else {})}
        ax.plot(speeds_, values, marker, linestyle="none", clip_on=False, label=text, **style)
    ax.set_xlim(speeds[0], speeds[-1])
    ax.set_ylim(0, top)
    ax.set_xlabel("rotor speed n [Hz]")
    ax.set_ylabel("eigenfrequency f [Hz]")
    ax.set_title(title or "Fan diagram", pad=TITLE_PAD_ABOVE_LABELS if above else None)
    ax.grid(True, linewidth=0.3)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.07, 1.0), title_fontsize=8,
              title=legend_title
                    + (f"\n({PAPER_NOTATION})".replace(", 1. Lag", ",\n1. Lag")
                       .replace(", 1. Tors", ",\n1. Tors") if paper_notation else ""))
    figure.tight_layout()
    spread_edge_labels(ax)
    return figure


def plot_cutting_forces(forces, title=None):
    """Normal force, lag shear (left axis group) and the three moments along the span."""
    import matplotlib.pyplot as plt

    figure, (top, bottom) = plt.subplots(2, 1, figsize=(7.5, 6.5), sharex=True)
    x = forces.stations
    top.plot(x, forces.normal_force / 1e3, label="normal force N")
    top.plot(x, forces.lag_shear / 1e3, label="lag shear Q_y")
    top.plot(x, forces.flap_shear / 1e3, label="flap shear Q_z")
    top.set_ylabel("force [kN]")
    bottom.plot(x, forces.torsion_moment / 1e3, label="torsion M_x (about S)")
    bottom.plot(x, forces.flap_moment / 1e3, label="flap bending M_y (about N)")
    bottom.plot(x, forces.lag_moment / 1e3, label="lag bending M_z (about N)")
    bottom.set_ylabel("moment [kN m]")
    bottom.set_xlabel("span position x [m]")
    for ax in (top, bottom):
        ax.grid(True, linewidth=0.3)
        ax.legend(fontsize=8)
        ax.axhline(0, color="0.3", linewidth=0.6)
    top.set_title(title or f"Cutting forces, n = {forces.rotor_speed_hz:g} Hz")
    figure.tight_layout()
    return figure


COMPONENT_PANELS = (("flap", 3, "flap w [-]"), ("lag", 1, "lag v [-]"),
                    ("elongation", 0, "elongation u [-]"),
                    ("torsion", 5, "twist phi [rad per m of\nlargest displacement]"))


# How a label's ordinal k was found (symblade.analysis.modes), as the figure titles say it.
LABEL_SOURCE_TEXT = {"shape": "k from its shape: zero crossings + 1",
                     "order": "k = its rank in frequency among the modes of its kind"}


def mode_label_text(result, mode: int, paper_label=None) -> str:
    """The label of a mode with how its ordinal was found and, if given, the paper's label."""
    sources = result.label_sources or ()
    source = LABEL_SOURCE_TEXT.get(sources[mode]) if mode < len(sources) else None
    text = f"{result.labels[mode]}" + (f" ({source})" if source else "")
    return text + (f"; paper: {paper_label}" if paper_label else "")


# The energy shares' names in a title, in the order of ModalResult.participation's columns.
SHARE_NAMES = ("flap", "lag", "tors", "long")


def energy_shares_text(result, mode: int) -> str:
    """The mode's energy shares (symblade.analysis.modes), from which its label's kind is the
    largest: "energy flap 0.12, lag 0.30, tors 0.55, long 0.03"."""
    shares = result.participation[mode]
    return "energy " + ", ".join(f"{name} {share:.2f}" for name, share in zip(SHARE_NAMES, shares))


def _mode_title(result, mode: int, title, paper_label=None) -> str:
    """The caller's title (e.g. the figure's caption with the case) above the mode's own lines:
    its number, label, how the label's ordinal was found, the paper's label if given, its
    frequency, the rotor speed and the energy shares that name its kind."""
    speed = f"n = {result.rotor_speed_hz:g} Hz"
    frequency = f"f = {result.frequencies_hz[mode]:.4g} Hz"
    if not title or speed not in title:
        frequency += f", rotor speed {speed}"
    lines = [f"mode {mode + 1}: {mode_label_text(result, mode, paper_label)}",
             f"{frequency}; {energy_shares_text(result, mode)}"]
    return "\n".join([title, *lines] if title else lines)


def plot_mode_components(result, mode: int, title=None, paper_label=None):
    """Real and imaginary parts of flap, lag, elongation and torsion along the span.

    The displacements are divided by the largest displacement amplitude of the mode, the twist
    by the same number (so it reads in rad per metre of the largest displacement).  The title
    (``title`` above the mode's own lines, _mode_title) says how the label's ordinal was found
    and gives ``paper_label``, another source's label of the mode, if given.
    """
    import matplotlib.pyplot as plt

    shape = result.mode_shapes[mode]
    displacements = shape[:, [0, 1, 3]]
    scale = np.abs(displacements).max()
    largest = np.unravel_index(np.argmax(np.abs(displacements)), displacements.shape)
    shape = shape * (np.abs(displacements[largest]) / displacements[largest]) / scale
    figure, axes = plt.subplots(4, 1, figsize=(8.0, 9.0), sharex=True)
    x = result.node_positions
    for ax, (_, column, ylabel) in zip(axes, COMPONENT_PANELS):
        ax.plot(x, shape[:, column].real, label="real part")
        ax.plot(x, shape[:, column].imag, "--", label="imaginary part")
        ax.set_ylabel(ylabel)
        ax.grid(True, linewidth=0.3)
        ax.axhline(0, color="0.3", linewidth=0.6)
    axes[0].legend(fontsize=8, loc="upper left")
    axes[-1].set_xlabel("span position x [m]")
    axes[0].set_title(_mode_title(result, mode, title, paper_label), fontsize=10)
    figure.tight_layout()
    return figure


# The largest twist a deformed-mode drawing shows: beyond it a rotation reads as a scribble.
MAX_DRAWN_TWIST_DEG = 40.0


def plot_deformed_mode(result, mode: int, amplitude: float = 0.08, title=None,
                       paper_label=None):
    """The deformed blade of a mode (the real part, turned so that its largest displacement is
    real): above, a 3-D line drawing of leading and trailing edges and chord lines, undeformed
    and deformed; below, the displacements w, v, u along the span and, on an axis of its own,
    the twist.

    The displacements are drawn with the largest one ``amplitude`` x length.  The chord is drawn
    widened to a visible size (the factor is stated), which leaves the angles true; the twist is
    drawn at the displacements' scale, unless that would turn a section by more than
    MAX_DRAWN_TWIST_DEG (a torsion mode, whose displacements are small), when it is reduced to
    that largest angle and the legend says so.  ``title``, ``paper_label``: as
    plot_mode_components.
    """
    import matplotlib.pyplot as plt
    from matplotlib.ticker import MaxNLocator

    blade = result.blade
    shape = result.mode_shapes[mode]
    displacements = shape[:, [0, 1, 3]]
    largest = displacements.flat[np.argmax(np.abs(displacements))]
    shape = shape * (abs(largest) / largest)  # the largest displacement real and positive
    scale = amplitude * blade.length / abs(largest)
    q = np.real(shape) * scale
    twist = np.real(shape[:, 5]) * scale
    twist_limit = np.radians(MAX_DRAWN_TWIST_DEG)
    reduced = np.abs(twist).max() > twist_limit
    if reduced:
        twist *= twist_limit / np.abs(twist).max()
    x = result.node_positions
    # the width of a solid rectangle with the section's lag mass inertia (exact for the paper's)
    root = blade.section if blade.uniform else blade.section.sections[0]
    chord = np.sqrt(12.0 * root.mass_inertia_lag / root.mass_per_length)
    widening = max(1.0, 0.1 * blade.length / chord)
    theta = np.radians(root.pitch_deg)
    half = 0.5 * chord * widening

    figure = plt.figure(figsize=(11.0, 8.5))
    grid = figure.add_gridspec(2, 1, height_ratios=(2.0, 1.0), hspace=0.0)
    ax = figure.add_subplot(grid[0], projection="3d")

    def edges(deformed: bool, sign: float):
        angle = theta + (twist if deformed else np.zeros_like(x))
        y = sign * half * np.cos(angle) + (q[:, 1] if deformed else 0.0)
        z = sign * half * np.sin(angle) + (q[:, 3] if deformed else 0.0)
        return x + (q[:, 0] if deformed else 0.0), y, z

    for deformed, colour, width in ((False, "0.65", 0.8), (True, "tab:blue", 1.6)):
        label = ("deformed" if deformed else "undeformed")
        for sign in (-1.0, 1.0):
            ax.plot(*edges(deformed, sign), color=colour, linewidth=width,
                    label=label if sign > 0 else None)
        ends = [edges(deformed, sign) for sign in (-1.0, 1.0)]
        for k in range(0, len(x), max(1, len(x) // 24)):
            ax.plot([ends[0][0][k], ends[1][0][k]], [ends[0][1][k], ends[1][1][k]],
                    [ends[0][2][k], ends[1][2][k]], color=colour, linewidth=0.6)
    note = (f"displacements: largest = {amplitude:g} x length; chord drawn x{widening:.3g}; "
            + (f"twist reduced to at most {MAX_DRAWN_TWIST_DEG:g} deg" if reduced
               else "twist at the displacements' scale"))
    ax.plot([], [], " ", label=note)
    ax.legend(fontsize=8, loc="upper left", frameon=False)
    ax.set_xlabel("span x [m]", labelpad=14)
    ax.set_ylabel("lag y [m]", labelpad=10)
    ax.set_zlabel("flap z [m]", labelpad=10)
    ax.set_box_aspect((4, 1, 1), zoom=1.25)
    ax.view_init(elev=22, azim=-58)
    for axis in (ax.yaxis, ax.zaxis):
        axis.set_major_locator(MaxNLocator(3))
    ax.tick_params(labelsize=8, pad=2)
    ax.set_title(_mode_title(result, mode, title, paper_label), fontsize=11)

    components = figure.add_subplot(grid[1])
    norm = np.real(shape) / abs(largest)
    for column, name, style in ((3, "flap w", "-"), (1, "lag v", "--"), (0, "axial u", ":")):
        components.plot(x, norm[:, column], style, color="tab:blue" if column == 3 else
                        ("tab:red" if column == 1 else "tab:purple"), label=name)
    components.set_ylabel("displacement /\nlargest displacement [-]")
    components.set_xlabel("span position x [m]")
    components.axhline(0, color="0.3", linewidth=0.6)
    components.grid(True, linewidth=0.3)
    angle = components.twinx()
    angle.plot(x, norm[:, 5], "-.", color="tab:green", linewidth=1.6, label="twist phi")
    angle.set_ylabel("twist phi [rad per m of\nlargest displacement]", color="tab:green")
    angle.tick_params(axis="y", colors="tab:green")
    lines = components.get_legend_handles_labels()
    twist_line = angle.get_legend_handles_labels()
    components.legend(lines[0] + twist_line[0], lines[1] + twist_line[1], fontsize=8,
                      loc="upper left", ncol=4, frameon=False)
    limit = np.abs(norm[:, 5]).max() * 1.1 or 1.0
    angle.set_ylim(-limit, limit)
    span = max(np.abs(norm[:, [0, 1, 3]]).max() * 1.1, 1e-12)
    components.set_ylim(-span, span)
    return figure


# The PNG text chunk "Software" of every figure symblade writes: how a later run tells its own
# figures (which it may replace or remove) from files a user put beside them.
WRITTEN_BY = "symblade"


def save(figure, path) -> None:
    """Write ``figure`` to ``path`` (the format from its extension) and close it; a PNG carries
    WRITTEN_BY as its "Software" (written_by_symblade)."""
    import matplotlib
    import matplotlib.pyplot as plt

    png = str(path).lower().endswith(".png")
    metadata = {"Software": f"{WRITTEN_BY} (matplotlib {matplotlib.__version__})"} if png else None
    figure.savefig(path, dpi=130, bbox_inches="tight", metadata=metadata)
    plt.close(figure)


def written_by_symblade(path) -> bool:
    """Whether ``path`` is a PNG file that ``save`` wrote (its "Software" text chunk)."""
    from PIL import Image, UnidentifiedImageError

    try:
        with Image.open(path) as image:
            return image.format == "PNG" and str(image.info.get("Software", "")).startswith(
                WRITTEN_BY + " ")
    except (OSError, UnidentifiedImageError, ValueError):
        return False

