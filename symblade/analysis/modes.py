"""Mode participation and labels ("1. Flap", "2. Lag", "1. Tors", "1. Long").

The share of a kind (flap, lag, torsion, elongation) in a mode is its part of the mode's
potential energy ``q^H K(Omega) q`` (equal to omega^2 times its kinetic energy).

On the straight element (``participation``) it is the diagonal block of K(Omega) = Ks + Omega^2
(Kg - Kf) over the kind's degrees of freedom: axial (u at N), lag (v, its rotation dv and shear
strain gamma_y of S), flap (w, dw, gamma_z of S) and torsion (phi about S). These sit at the
section's own centres, so that moving the reference axis across the sections (every offset
shifted) leaves them, and the shares, as they are; for a classic section at rest the blocks
split the strain energy into EA u'^2, lag and flap bending and shear, and GJ phi'^2. The
coupling blocks (the flap-lag product stiffness of a pitched section, the couplings of a general
6x6 section, the offset terms of the pre-stress) are left out, and the shares normalised to sum
to one.

On the geometrically exact element (symblade.analysis.deformed_modes) the degrees of freedom sit
at the reference axis, and along a curved axis its K couples the axial displacement strongly
with bending, so diagonal blocks would count a bending mode's energy as elongation. There the
strain energy is split per strain measure at the section's own centres (``kind_energies``): the
axial strain of the tension centre N (elongation), the flap and lag curvatures with the shear
strains of the shear centre S in the same planes (flap, lag), the twist rate about S (torsion),
the "centred strains" e_c of symblade.fem.matrix_section.centring. The strain energy per unit
length is 1/2 e_c^T C_c e_c with C_c the centred stiffness; a kind's part is 1/2 e_c^T D e_c, D
= (E C_c + C_c E) / 2 with E the indicator of its strains
(symblade.fem.sections.strain_energy_part): its diagonal block and half of every cross term with
another kind. A classic section's C_c is diag(EA, GA_lag, GA_flap, GJ, EI_flap, EI_lag). The
rest of the potential energy (the centrifugal terms and the stress of the steady state on the
second-order strains) is no strain energy: it is the rest of K, K less its material part, and a
kind's part of it is that rest's diagonal block over the kind's components, as on the straight
element (where that rest is K(Omega) - K(0)); a kind's share is the sum of its two parts
(``combined_shares``). At rest there is no such rest. The blocks of the material part itself
would count the bending of a pitched or twisted section, whose flap-lag product stiffness
couples them, in both the flap and the lag block (and, with the sections' offsets and the
shear penalty, in the torsion block); its strain energy is split by kind instead.

Labels "k. Kind": the kind is the dominant share.  The ordinal k is counted from the shape as
engineers count it: one plus the number of zero crossings along the span of the kind's own
displacement -- flap w, lag v, twist phi, axial u -- so the first flap mode, without a crossing,
is "1. Flap", the second, with one, "2. Flap".  This holds where it is unambiguous: the shape
ordinals of all solved modes of one kind must come out distinct and ascending with frequency,
starting at 1 (the kind's lowest mode without a crossing; the solved modes are the lowest ones,
so none of a kind lies below its lowest solved one).  Otherwise (a crossing hidden by strong
coupling, a kind's lowest mode counted under another kind, a mesh too coarse for the shape)
the modes of that kind are numbered in ascending frequency instead.  Both ways count within
the solved modes, so a label can change with their number where modes are strongly coupled.
Which of the two numbered a mode is its label source, "shape" or "order"
(``ModalResult.label_sources``).
"""
from __future__ import annotations

import numpy as np

from ..fem.dofs import COMPONENTS, component_of_dof  # noqa: F401  (part of this interface)
from ..kernel_cache import njit
from ..linalg.banded import BandMatrix, block_energies

LABEL_NAMES = {"flap": "Flap", "lag": "Lag", "torsion": "Tors", "elongation": "Long"}


def quadratic_form(stiffness: BandMatrix, vectors: np.ndarray) -> np.ndarray:
    """Re q^H A q of every mode column of ``vectors`` for the symmetric band matrix A."""
    return block_energies(stiffness.upper, np.zeros(stiffness.upper.shape[0], dtype=np.int64), 1,
                          np.ascontiguousarray(vectors, dtype=complex))[:, 0]


def combined_shares(strain: np.ndarray, rest: np.ndarray) -> np.ndarray:
    """(n_modes, 4) shares of each mode's potential energy (q^H K_T q): per kind its strain
    energy ``strain`` (n_modes, 4, kind_energies) plus its diagonal block of the rest of K_T
    (``rest``, n_modes, 4, diagonal_block_energies of K_T less its material part: the
    centrifugal terms and the steady stress on the second-order strains), a negative sum
    counted as none, normalised; a mode without a positive sum takes its strain energy's
    shares."""
    energies = np.clip(strain + rest, 0.0, None)
    strain = np.clip(strain, 0.0, None)
    empty = ~(energies.sum(axis=1) > 0.0)
    energies[empty] = strain[empty]
    total = energies.sum(axis=1)
    return energies / np.where(total > 0.0, total, 1.0)[:, None]


def diagonal_block_energies(vectors: np.ndarray, stiffness, dof_components: np.ndarray
                            ) -> np.ndarray:
    """(n_modes, 4) Re q^H A q of each mode column of ``vectors`` restricted to the diagonal
    block of each kind (flap, lag, torsion, elongation); ``stiffness`` A and
    ``dof_components``: see participation."""
    band = stiffness if isinstance(stiffness, BandMatrix) else BandMatrix.from_matrix(stiffness,
                                                                                     skew=False)
    return block_energies(band.upper, np.asarray(dof_components, dtype=np.int64),
                          len(COMPONENTS), np.ascontiguousarray(vectors, dtype=complex))


def participation(vectors: np.ndarray, stiffness, dof_components: np.ndarray,
                  kinds=None) -> np.ndarray:
    """(n_modes, 4) energy shares (flap, lag, torsion, elongation) of each mode: its diagonal
    blocks' energies (diagonal_block_energies), the negative ones counted as none, normalised.

    ``stiffness`` is the matrix whose diagonal blocks measure the energy (K(Omega) in solve), a
    symblade.linalg.banded.BandMatrix or any matrix scipy.sparse accepts; ``dof_components`` the index
    into COMPONENTS of every degree of freedom.  ``kinds``: the strain energy's parts by kind
    (BandMatrix, in the order of COMPONENTS; symblade.fem.kind_stiffness): each mode's strain
    energy is then split by them, in the section's own strains, and only the rest of
    ``stiffness`` (the centrifugal terms, the helical fibres') by its diagonal blocks
    (combined_shares), as about the deformed state; the diagonal blocks of the whole count a
    pitched or twisted section's bending in both bending blocks (Princeton blade II at rest:
    its pure first flap mode 0.65 flap, 0.35 lag).
    """
    if kinds is not None:
        band = stiffness if isinstance(stiffness, BandMatrix) else \
            BandMatrix.from_matrix(stiffness, skew=False)
        vectors = np.ascontiguousarray(vectors, dtype=complex)
        strain = np.stack([quadratic_form(part, vectors) for part in kinds], axis=1)
        rest = BandMatrix(band.upper - sum(part.upper for part in kinds))
        return combined_shares(strain, diagonal_block_energies(vectors, rest, dof_components))
    shares = np.clip(diagonal_block_energies(vectors, stiffness, dof_components), 0.0, None)
    return shares / shares.sum(axis=1, keepdims=True)


# Per kind: the column of its displacement and, for bending, of its section rotation in a mode
# shape (symblade.analysis.modal.NODAL_COMPONENTS), the slope where the sections are rigid in
# shear.
DISPLACEMENT_COLUMNS = {"flap": (3, 4), "lag": (1, 2), "torsion": (5, None),
                        "elongation": (0, None)}
# Values below this fraction of the largest are passed over when counting sign changes: the
# clamped root and round-off about a node line are no crossings.
CROSSING_FLOOR = 0.01
# Points per element at which a bending displacement is evaluated between the nodes.
HERMITE_SAMPLES = 8


def _hermite_basis() -> np.ndarray:
    """(HERMITE_SAMPLES, 4): the element's cubic Hermite functions of the inboard value and
    slope (the latter times the element length) and of the outboard ones, at t = 0, 1/S, ..."""
    t = np.linspace(0.0, 1.0, HERMITE_SAMPLES, endpoint=False)
    return np.stack([1 - 3 * t**2 + 2 * t**3, t - 2 * t**2 + t**3, 3 * t**2 - 2 * t**3,
                     t**3 - t**2], axis=1)


HERMITE_BASIS = _hermite_basis()


@njit(cache=True, nogil=True)
def _sign_changes_along_span(values, slopes, lengths, basis, floor, out):
    """out[r]: the sign changes along the span of row r of ``values`` (n_rows, n_nodes,
    complex) -- at the nodes and, with ``slopes`` (the same shape; (0, 0) without), between them
    by the Hermite functions ``basis`` over the element ``lengths`` -- the field turned so that
    its largest value is real, its real part, the values below ``floor`` times its largest
    passed over (see zero_crossings)."""
    n_rows, n_nodes = values.shape
    samples = basis.shape[0]
    interpolated = slopes.shape[0] > 0
    n_points = (n_nodes - 1) * samples + 1 if interpolated else n_nodes
    field = np.empty(n_points, dtype=np.complex128)
    turned = np.empty(n_points)
    for r in range(n_rows):
        if interpolated:
            for e in range(n_nodes - 1):
                h = lengths[e]
                for s in range(samples):
                    field[e * samples + s] = (basis[s, 0] * values[r, e]
                                              + h * basis[s, 1] * slopes[r, e]
                                              + basis[s, 2] * values[r, e + 1]
                                              + h * basis[s, 3] * slopes[r, e + 1])
            field[n_points - 1] = values[r, n_nodes - 1]
        else:
            for i in range(n_nodes):
                field[i] = values[r, i]
        largest, turn = -1.0, 0j
        for i in range(n_points):  # (by the squared magnitude: no square root per point)
            magnitude = field[i].real * field[i].real + field[i].imag * field[i].imag
            if magnitude > largest:
                largest, turn = magnitude, field[i]
        out[r] = 0
        if turn == 0:
            continue
        rotation = abs(turn) / turn
        peak = 0.0
        for i in range(n_points):
            turned[i] = (field[i] * rotation).real
            peak = max(peak, abs(turned[i]))
        previous = 0.0
        for i in range(n_points):
            real = turned[i]
            if abs(real) > floor * peak:
                if previous != 0.0 and (real > 0.0) != (previous > 0.0):
                    out[r] += 1
                previous = real


def _sign_changes(values, slopes=None, positions=None) -> np.ndarray:
    """Sign changes along the span of each row of a (complex) displacement ``values``
    (n_rows, n_nodes) given at the nodes, with ``slopes`` also between them (the element's own
    cubic Hermite interpolation, so that a crossing between two nodes is seen); see
    zero_crossings."""
    values = np.ascontiguousarray(values, dtype=complex)
    if slopes is None:
        slopes, lengths = np.zeros((0, 0), dtype=complex), np.zeros(0)
    else:
        slopes = np.ascontiguousarray(slopes, dtype=complex)
        lengths = np.ascontiguousarray(np.diff(np.asarray(positions, dtype=float)))
    out = np.empty(values.shape[0], dtype=np.int64)
    _sign_changes_along_span(values, slopes, lengths, HERMITE_BASIS, CROSSING_FLOOR, out)
    return out


def zero_crossings(values, positions=None, slopes=None) -> int:
    """Sign changes along the span of a (complex) displacement given at the nodes (with its
    slopes: also between them): turned so that its largest value is real, its real part, values
    below CROSSING_FLOOR of the largest passed over."""
    return int(_sign_changes(np.asarray(values)[None, :],
                             None if slopes is None else np.asarray(slopes)[None, :], positions)[0])


def shape_ordinals(kind: str, shapes: np.ndarray, positions,
                   rotations_are_slopes=True) -> np.ndarray:
    """shape_ordinal of each mode shape of ``shapes`` (n_modes, n_nodes, 6), at once."""
    column, slope = DISPLACEMENT_COLUMNS[kind]
    shapes = np.asarray(shapes, dtype=complex)
    slopes = None if slope is None or not rotations_are_slopes else shapes[:, :, slope]
    return 1 + _sign_changes(shapes[:, :, column], slopes, positions)


def shape_ordinal(kind: str, shape: np.ndarray, positions, rotations_are_slopes=True) -> int:
    """One plus the zero crossings of the kind's own displacement in a mode shape (n_nodes, 6);
    between the nodes too where the rotations are the slopes (rigid in shear: the Hermite
    interpolation), else at the nodes only (the slope then holds the shear strain too)."""
    return int(shape_ordinals(kind, np.asarray(shape)[None], positions, rotations_are_slopes)[0])


def _own_shape_ordinals(kinds, shapes, positions, rotations_are_slopes) -> np.ndarray:
    """shape_ordinal of every mode for its own kind (``kinds[i]`` of mode i): the modes whose
    displacement is interpolated between the nodes (bending, with slopes) in one call, the
    others in another, rather than one call per kind (the counts are the same, row by row)."""
    shapes = np.asarray(shapes, dtype=complex)
    positions = None if positions is None else np.asarray(positions, dtype=float)
    columns = np.array([DISPLACEMENT_COLUMNS[kind][0] for kind in kinds])
    slopes = np.array([-1 if DISPLACEMENT_COLUMNS[kind][1] is None or not rotations_are_slopes
                       else DISPLACEMENT_COLUMNS[kind][1] for kind in kinds])
    ordinals = np.empty(len(kinds), dtype=np.int64)
    for group in (slopes >= 0, slopes < 0):
        modes = np.flatnonzero(group)
        if modes.size:
            values = shapes[modes, :, columns[modes]]  # (modes, n_nodes)
            slope = shapes[modes, :, slopes[modes]] if slopes[modes[0]] >= 0 else None
            ordinals[modes] = 1 + _sign_changes(values, slope, positions)
    return ordinals


def label_modes(shares: np.ndarray, shapes=None, positions=None,
                rotations_are_slopes=True) -> tuple:
    """(labels, sources) of modes in ascending frequency: 'k. Kind' and, per mode, "shape" if
    k is its shape ordinal (zero crossings + 1), "order" if k counts the modes of its kind in
    ascending frequency -- the fallback for a kind whose shape ordinals are not distinct,
    ascending and starting at 1, and for every mode without ``shapes`` (n_modes, n_nodes, 6) at
    ``positions``; ``rotations_are_slopes``: see shape_ordinal."""
    kinds = [COMPONENTS[k] for k in np.argmax(np.asarray(shares), axis=1).tolist()]
    ordinals, sources = [0] * len(kinds), ["order"] * len(kinds)
    own = None if shapes is None else _own_shape_ordinals(kinds, shapes, positions,
                                                          rotations_are_slopes)
    for kind in set(kinds):
        members = [i for i, k in enumerate(kinds) if k == kind]
        counted = list(range(1, len(members) + 1))
        source = "order"
        if own is not None:
            from_shape = own[members].tolist()
            if from_shape[0] == 1 and all(b > a for a, b in zip(from_shape, from_shape[1:])):
                counted, source = from_shape, "shape"
        for i, k in zip(members, counted):
            ordinals[i], sources[i] = k, source
    return ([f"{k}. {LABEL_NAMES[kind]}" for k, kind in zip(ordinals, kinds)], sources)


def kind_of(label: str) -> str:
    """The component (flap, lag, torsion, elongation) a label "k. Kind" names."""
    names = {name: component for component, name in LABEL_NAMES.items()}
    try:
        return names[label.split(". ", 1)[1]]
    except (IndexError, KeyError):
        raise ValueError(f"not a mode label 'k. Kind' (Kind one of "
                         f"{', '.join(LABEL_NAMES.values())}): {label!r}") from None


def labels(shares: np.ndarray) -> list:
    """'k. Kind' for each mode, k counting modes of that kind in the given (ascending) order."""
    return label_modes(shares)[0]
