"""HAWC2's discretisation of a blade: its properties constant over HAWC2's elements.

With ``node_distribution c2_def`` HAWC2 puts a node at every c2_def section and makes one
Timoshenko element between consecutive ones (``nbodies`` groups the elements into bodies, which
moves no node and leaves a modal analysis about the undeformed blade as it is).  Each element
holds one set of st values.  Which ones, HAWC2's "beam output" of a model says: HAWC2 12.8's
output of the DTU 10 MW model (HAWC2_beam_dtu10mw.dat in the public CASEToolBox test folder,
casestab/tests/DTU10MW; CASEToolBox's casestab/HAWC2_blade_translator.py reads those element
properties back) lists per element M, EMOD, GMOD, IX, IY, IZ, KX, KY, AREA, ri_x, ri_y, ...
Each stiffness column there is, to 0.001 %, the mean over the element of the st file's column
linearly interpolated between its rows, with the element's ends at the st radii

    r_k = r_0 + (r_last - r_0) s_k / s_n,

s_k the distance along the straight lines through the c2_def points (HAWC2's polyline from the
first to node k), s_n its total: HAWC2 stretches the st file's radius range onto the body's
length.  Each column is averaged on its own (HAWC2's E I is mean(E) mean(I), not the mean of
E I; the latter is 1.8 % off), and the mass per length of that output lies within 0.4 % of its
element mean.  Other rules miss: the element-midpoint value by up to 2.8 % (I_y), the mean of
the two ends by 5.4 %, the st radius read as the c2_def z by 0.6 %, as the arc length by 11 %.

``hawc2_discretisation`` builds that blade: symblade's reference axis, hub and cone as
``HAWC2Axis.blade()``, the element's mean st row turned into a section by the st reader
(symblade.io.hawc2), held constant between the element's ends at their arc lengths along
symblade's axis.  Solve it on a fine mesh (the jumps between elements fall inside symblade's
elements): the difference to ``HAWC2Axis.blade()`` is HAWC2's discretisation error.
"""
from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np

from ..fem.blade import Blade, SectionTable
from .hawc2 import HAWC2FileError, _classic_section, _fpm_section, read_st_sets
from .hawc2_htc import HAWC2Axis, HTCFileError, _main_bodies, _parse, _resolve

# the element boundaries as a step between two stations, relative to the blade length
STEP = 1e-9


def _node_distribution(axis: HAWC2Axis) -> str:
    """The body's ``node_distribution`` keyword (HAWC2's default is c2_def)."""
    body = _resolve(_main_bodies(_parse(axis.htc_path)), axis.body, axis.htc_path)
    command = body.first("node_distribution")
    return command[1][0].lower() if command and command[1] else "c2_def"


def element_radii(axis: HAWC2Axis, first_r: float, last_r: float) -> np.ndarray:
    """The st radii [m] of HAWC2's nodes (module docstring: r_k = r_0 + (r_last - r_0) s_k /
    s_n, s_k along the c2_def polyline)."""
    along = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(axis.positions, axis=0),
                                                            axis=1))])
    return first_r + (last_r - first_r) * along / along[-1]


def element_means(radii: np.ndarray, values: np.ndarray, edges: np.ndarray) -> np.ndarray:
    """(n_edges - 1, n_columns) means over [edges[k], edges[k + 1]] of the columns ``values``
    (n_rows, n_columns) linearly interpolated between ``radii`` (exact: the trapezoid rule on
    the element's ends and the rows inside it)."""
    means = np.empty((len(edges) - 1, values.shape[1]))
    for k, (a, b) in enumerate(zip(edges[:-1], edges[1:])):
        x = np.unique(np.concatenate([[a, b], radii[(radii > a) & (radii < b)]]))
        y = np.column_stack([np.interp(x, radii, column) for column in values.T])
        means[k] = np.trapezoid(y, x, axis=0) / (b - a)
    return means


def hawc2_discretisation(axis: HAWC2Axis, st_file=None) -> Blade:
    """The blade of ``axis`` (what ``read_hawc2_htc`` returns) as HAWC2 discretises it: one
    element between consecutive c2_def sections, each with the means of the st set's columns
    over it (module docstring), constant from the element's first to its last node; the axis,
    hub radius and cone as ``axis.blade()``.  ``st_file`` overrides the htc's st file."""
    path = Path(st_file) if st_file is not None else axis.st_file
    if path is None:
        raise HTCFileError(f"{axis.htc_path}: the st file {axis.st_filename!r} of main_body "
                           f"{axis.body} was not found beside the htc file or its parent folder: "
                           "give st_file=")
    distribution = _node_distribution(axis)
    if distribution != "c2_def":
        raise HTCFileError(f"{axis.htc_path}: main_body {axis.body} has node_distribution "
                           f"{distribution!r}; hawc2_discretisation reads 'c2_def' (a node at "
                           "every c2_def section) only")
    sets = read_st_sets(path)
    if axis.st_set not in sets:
        raise HAWC2FileError(f"{path}: no set #{axis.st_set[0]} ${axis.st_set[1]}")
    rows = sets[axis.st_set]
    numbers = [number for number, _ in rows]
    names = [name for name in rows[0][1] if name not in ("layout", "r")]
    radii = np.array([row["r"] for _, row in rows])
    if np.any(np.diff(radii) <= 0.0):
        raise HAWC2FileError(f"{path}: r must increase along set #{axis.st_set[0]} "
                             f"${axis.st_set[1]}")
    values = np.array([[row[name] for name in names] for _, row in rows])
    means = element_means(radii, values, element_radii(axis, radii[0], radii[-1]))
    blade = axis.blade(st_file=path)
    ends = axis.arc_length
    stations, sections = [], []
    for k, mean in enumerate(means):
        row = dict(zip(names, mean.tolist()), layout=rows[0][1]["layout"])
        where = f"the mean of rows {numbers[0]}-{numbers[-1]} over element {k + 1}"
        if row["layout"] == "FPM":
            section = _fpm_section(path, where, row)
        else:
            try:
                section = _classic_section(row)
            except (ValueError, ArithmeticError) as error:
                raise HAWC2FileError(f"{path}: {where}: {error}") from None
        start = ends[k] + (STEP * blade.length if k else 0.0)
        stations += [float(start), float(ends[k + 1])]
        sections += [section, section]
    stations[-1] = blade.length
    return replace(blade, section=SectionTable(tuple(stations), tuple(sections)))
