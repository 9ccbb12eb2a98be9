"""The kernels' section constants of classic and matrix sections, by name (angles in radians).

The generated kernels take a general section (symblade.theory.parameters.KERNEL): a 6x6
stiffness at the pitch axis, the mass constants, the points N and S the degrees of freedom refer
to, and the pitch.  A classic ``Section`` fills them through the generated mapping of
symblade.theory.classic; a ``MatrixSection`` directly, its N and S being the tension and shear
centres of its stiffness.

Span interpolation (``SectionTable``): a table of classic sections interpolates their fields
linearly and maps them at each point; a table holding matrix sections interpolates linearly the
centred stiffness (the 6x6 in the axial strain of N and the shear strains of S,
symblade.fem.matrix_section.centred_stiffness), N, S, the mass per length, the centre of gravity
and the second moments about it and the pitch, and moves the stiffness back to the pitch axis at
each point.  For a classic section the centred stiffness is diag(EA, GA, GA, GJ, EI, EI), so both
interpolate alike; interpolating the stiffness at the pitch axis instead would mix GA (eta_S^2 +
zeta_S^2), large, into the torsional stiffness between stations.  Both keep the stiffness
positive definite.
"""
from __future__ import annotations

import math

import numpy as np

from . import kernels
from .blade import Section, SectionTable
from .matrix_section import MatrixSection, centred_stiffness, centring
from .span_table import SpanTable
from ..errors import InputError, TheoryError

PRETWIST = ("Ep2", "Ep2_eta", "Ep2_zeta", "Ep4")  # zero for a matrix section (their default)
FOURTH_MOMENTS = ("E4_eeee", "E4_eeez", "E4_eezz", "E4_ezzz", "E4_zzzz")


def shear_flexible(section) -> bool:
    """Whether the section has transverse shear stiffnesses (always for a matrix section)."""
    return isinstance(section, MatrixSection) or section.GA_flap is not None


def blade_shear_flexible(blade) -> bool:
    """One element type per blade: every section flexible in shear, or none."""
    sections = [blade.section] if blade.uniform else list(blade.section.sections)
    flexible = [shear_flexible(s) for s in sections]
    if any(flexible) and not all(flexible):
        first = flexible.index(not flexible[0])
        raise InputError(f"Blade.section: sections[{first}] is "
                         f"{'flexible' if flexible[first] else 'rigid'} in shear but sections[0] "
                         f"is not; give GA_flap and GA_lag to every section or to none")
    return flexible[0]


def classic_fields(section: Section) -> dict:
    """The classic section's components by name (SECTION_PARAMETERS; GA None as 0: rigid in
    shear, its shear degrees of freedom are left out of the element), angles in radians."""
    values = {}
    for constant in kernels.declarations().SECTION_CONSTANTS:
        value = getattr(section, constant["name"])
        if value is None:
            value = 0.0
        components = (value,) if len(constant["components"]) == 1 else value
        values.update(zip(constant["components"], kernels.radians(constant, components)))
    return values


def kernel_values_of_classic(values: dict) -> dict:
    """Kernel constants from classic components by name (arrays of equal length or numbers).

    The pre-twist moments (a term of the theory, U_pretwist) are kept only where the section
    gives fourth stiffness moments: without the k^2 int E p^4 stiffening the extension-twist
    coupling alone can make K indefinite, so a section without them takes the pre-twist through
    its turning axes only.  Between the stations of a table, ``pretwist_given`` (1 at a station
    that gives them, interpolated) keeps them only where both neighbours give them."""
    declarations = kernels.declarations()
    columns = np.broadcast_arrays(*[np.asarray(values[c], dtype=float)
                                    for c in declarations.SECTION_PARAMETERS])
    shape = columns[0].shape
    table = np.ascontiguousarray(np.column_stack([c.ravel() for c in columns]))
    out = np.empty((table.shape[0], len(declarations.KERNEL_PARAMETERS)))
    kernels.classic_module().kernel_constants_batch(table, out)
    result = {name: out[:, k].reshape(shape) for k, name in enumerate(declarations.KERNEL_PARAMETERS)}
    if "pretwist_given" in values:
        given = np.asarray(values["pretwist_given"]) == 1.0
    else:
        given = np.any(np.array([np.asarray(values[name]) != 0.0 for name in FOURTH_MOMENTS]),
                       axis=0)
    for name in PRETWIST:
        result[name] = np.where(given, result[name], 0.0)
    if not shape:
        result = {name: float(value) for name, value in result.items()}
    return result


def matrix_values(section: MatrixSection) -> dict:
    """A matrix section's kernel constants by name (constants the 6x6 matrices do not hold at
    their declared defaults)."""
    stiffness = section.stiffness
    values = {name: float(stiffness[i, j]) for i, row in enumerate(stiffness_names())
              for j, name in enumerate(row) if j >= i}
    (eta_n, zeta_n), (eta_s, zeta_s) = section.tension_center, section.shear_center
    values.update(mass_per_length=section.mass_per_length, eta_M=section.center_of_gravity[0],
                  zeta_M=section.center_of_gravity[1], mass_inertia_flap=section.mass_inertia_flap,
                  mass_inertia_lag=section.mass_inertia_lag,
                  mass_product_of_inertia=section.mass_product_of_inertia, eta_N=eta_n,
                  zeta_N=zeta_n, eta_S=eta_s, zeta_S=zeta_s, pitch=math.radians(section.pitch_deg))
    for constant in matrix_section_defaults():
        values.update(zip(constant["components"], kernels.radians(constant, constant["default"])))
    return values


_MATRIX_SECTION_VALUES = ("mass_per_length", "eta_M", "zeta_M", "mass_inertia_flap",
                          "mass_inertia_lag", "mass_product_of_inertia", "eta_N", "zeta_N",
                          "eta_S", "zeta_S", "pitch")


def matrix_section_defaults() -> tuple:
    """The kernel constants (declarations) that a MatrixSection does not hold and takes at their
    defaults: the pre-twist moments and the classic constants an energy uses directly
    (symblade.theory.classic.passthrough, a foundation say)."""
    held = {*(name for row in stiffness_names() for name in row), *_MATRIX_SECTION_VALUES}
    return tuple(c for c in kernels.declarations().KERNEL_CONSTANTS
                 if c["components"][0] not in held and c["default"] not in (None, (None,)))


def uncarried_constants(section, carried, where: str) -> None:
    """Refuse a classic section whose constant outside ``carried`` (names) differs from its
    declared default: the path ``where`` would drop it silently.  InputError naming it."""
    for constant in kernels.declarations().SECTION_CONSTANTS:
        name, default = constant["name"], constant["default"]
        if name in carried or default is None:
            continue
        value = getattr(section, name)
        expected = None if default == (None,) else default[0] if len(default) == 1 else tuple(default)
        if value != expected:
            raise InputError(f"{where} does not carry the section constant {name} "
                             f"({constant['description']}): got {name}={value!r}, it takes only "
                             f"its default {expected!r}")


def blade_values(precone_deg: float) -> dict:
    (precone,) = kernels.declarations().BLADE_CONSTANTS
    return dict(zip(precone["components"], kernels.radians(precone, (precone_deg,))))


def kernel_values(section, precone_deg: float = 0.0) -> dict:
    """The kernel constants of one section and the blade's precone, by name."""
    if isinstance(section, MatrixSection):
        values = matrix_values(section)
    else:
        values = kernel_values_of_classic(classic_fields(section))
    return {**values, **blade_values(precone_deg)}


def reference_stiffness(values: dict) -> np.ndarray:
    """H (..., 6, 6): the declared strain energy's Hessian in the six strains at the straight
    reference (symblade.theory.energies.strain_hessian, generated/steady_strain.py) of the
    kernel constants and the twist rate ``twist_rate`` [rad/m] by name (numbers or arrays): the
    section stiffness C plus the pre-twisted section's helical fibres' coupling; C itself, bit
    for bit, where the twist rate is zero."""
    module = kernels.steady_strain_module()
    names = module.STRAIN_HESSIAN_PARAMETERS
    missing = [name for name in names if name not in values]
    if missing:
        raise TheoryError(f"no value for the strain Hessian's argument(s) {', '.join(missing)}: "
                          "generated/steady_strain.py expects arguments the blade description "
                          "does not provide (stale kernels? run `symblade generate`)")
    arguments = np.broadcast_arrays(*[np.asarray(values[name], dtype=float) for name in names])
    out = np.empty((*arguments[0].shape, 6, 6))
    module.strain_hessian(*arguments, out)
    return out


def reference_compliance(values: dict) -> np.ndarray:
    """H^-1 (..., 6, 6) of ``reference_stiffness``: the steady strains per unit resultant.  A
    section rigid in shear has no stiffness in its shear strains (their rows and columns of C
    zero, the strains held at zero): the inverse is taken on the other four, the shear strains'
    entries zero, as their steady strains are.  A declaration whose H is singular on the strains
    the section keeps is refused (TheoryError naming the strains): no steady state solves it."""
    stiffness = stiffness_of(values)
    rigid = np.all(stiffness == 0.0, axis=-1)  # (..., 6): strains without stiffness
    hessian = reference_stiffness(values)
    kept = ~rigid
    held = hessian * (kept[..., :, None] & kept[..., None, :]) + np.eye(6) * rigid[..., None, :]
    _refuse_singular(held, kept)
    inverse = np.linalg.inv(held)
    return inverse * (kept[..., :, None] & kept[..., None, :])


# the smallest eigenvalue of H scaled to a unit diagonal, relative, below which H is singular
SINGULAR_HESSIAN = 1e-12


def _refuse_singular(hessian: np.ndarray, kept: np.ndarray) -> None:
    """TheoryError at the first station where ``hessian`` (the strains held at zero on a unit
    diagonal) is singular: its smallest eigenvalue, scaled to a unit diagonal, below
    SINGULAR_HESSIAN; the message names the strains of that eigenvector."""
    diagonal = np.abs(np.diagonal(hessian, axis1=-2, axis2=-1))
    scale = 1.0 / np.sqrt(np.where(diagonal > 0.0, diagonal, 1.0))
    scaled = hessian * scale[..., :, None] * scale[..., None, :]
    eigenvalues, vectors = np.linalg.eigh(scaled.reshape(-1, 6, 6))
    smallest = np.abs(eigenvalues).min(axis=-1)
    zero_diagonal = np.any((diagonal == 0.0) & kept, axis=-1).reshape(-1)
    singular = (smallest < SINGULAR_HESSIAN) | zero_diagonal
    if not np.any(singular):
        return
    station = int(np.flatnonzero(singular)[0])
    vector = vectors[station][:, np.argmin(np.abs(eigenvalues[station]))]
    strains = kernels.declarations().STRAINS
    named = [strains[i] for i in np.flatnonzero(np.abs(vector) > 0.1 * np.abs(vector).max())]
    raise TheoryError(
        "the declared strain energy's Hessian in the strains at the straight reference "
        "(symblade.theory.beam_energies.strain_energy, the stiffness H of the steady strains' "
        f"H e0 = sigma0) is singular at section point {station} in the strain(s) "
        f"{', '.join(named)} (smallest eigenvalue {smallest[station]:.3g} of H scaled to a unit "
        "diagonal): no steady strain carries the steady load there; give the declared energy "
        "a stiffness in these strains")


def steady_strain_values(values: dict, resultants) -> dict:
    """The steady strains per Omega^2 at B, section frame, the solution of ``H e0 = sigma0``
    (symblade.theory.energies.steady_strain_equation; H ``reference_stiffness``, on the four
    strains other than the shears for a section rigid in shear), by kernel argument name
    ``steady_strain_<strain>`` (STRAINS of the declarations), from the kernel constants and the
    twist rate ``values`` (numbers or arrays) and ``resultants`` (..., 6): the cutting force
    (N, Q_y, Q_z) and moment about S per Omega^2 in the blade frame.  sigma0 = (F, M_B) with
    ``M_B = M_S + r_S x F`` (r_S the shear centre turned by the pitch into the blade frame),
    both turned into the section frame by the pitch (radians), as energies.steady_resultants
    states it."""
    resultants = np.asarray(resultants, dtype=float)
    force, moment = resultants[..., :3], resultants[..., 3:]
    pitch = np.asarray(values["pitch"], dtype=float)
    cosine, sine = np.cos(pitch), np.sin(pitch)
    eta, zeta = np.asarray(values["eta_S"], dtype=float), np.asarray(values["zeta_S"], dtype=float)
    shear_center = np.stack(np.broadcast_arrays(np.zeros_like(eta), eta * cosine - zeta * sine,
                                                eta * sine + zeta * cosine), axis=-1)
    moment = moment + np.cross(shear_center, force)

    def in_section_frame(vector):
        y, z = vector[..., 1], vector[..., 2]
        return np.stack(np.broadcast_arrays(vector[..., 0], cosine * y + sine * z,
                                            cosine * z - sine * y), axis=-1)

    sigma = np.concatenate(np.broadcast_arrays(in_section_frame(force), in_section_frame(moment)),
                           axis=-1)
    strains = np.einsum("...ij,...j->...i", reference_compliance(values), sigma)
    return {f"steady_strain_{strain}": strains[..., i]
            for i, strain in enumerate(kernels.declarations().STRAINS)}


def table_values(table: SectionTable, precone_deg: float = 0.0) -> tuple:
    """(stations, SpanTable): the table's values at its stations, by name, to be interpolated
    linearly along the span (``SpanTable.at``) and passed through ``to_kernel`` at each point
    (module docstring).  Built once per table and precone (memoised on the table: its sections
    are immutable), so that no solve maps the sections again."""
    memo = table.__dict__.setdefault(MEMO, {})  # a frozen dataclass: not a field, no setattr
    key = float(precone_deg)
    if key not in memo:
        memo[key] = _span_table(table, key)
    arrays = memo[key]
    return arrays.stations, arrays


# the attribute of a SectionTable holding its SpanTables by precone (not a field: left out of
# its equality and its pickled state)
MEMO = "_span_tables"


def _span_table(table: SectionTable, precone_deg: float) -> SpanTable:
    if all(isinstance(s, Section) for s in table.sections):
        rows = [dict(classic_fields(s), pretwist_given=float(any(s.stiffness_fourth_moments)))
                for s in table.sections]
    else:
        rows = [_centred(matrix_values(s)) for s in table.sections]
    stations = np.asarray(table.stations, dtype=float)
    values = {name: np.array([row[name] for row in rows]) for name in rows[0]}
    values.update({name: np.full(stations.size, value)
                   for name, value in blade_values(precone_deg).items()})
    return SpanTable(stations, values)


def stiffness_names() -> list:
    """names[i][j]: the kernel constant of the stiffness entry (i, j), the upper triangle's for
    both (symblade.theory.parameters.STIFFNESS_MATRIX_ENTRIES)."""
    return [[f"C{min(i, j) + 1}{max(i, j) + 1}" for j in range(6)] for i in range(6)]


def stiffness_of(values: dict) -> np.ndarray:
    """The 6x6 stiffness (..., 6, 6) of kernel constants by name."""
    return np.moveaxis(np.array([[np.asarray(values[n]) for n in row]
                                 for row in stiffness_names()]), (0, 1), (-2, -1))


def _centred(values: dict) -> dict:
    """Kernel values with the stiffness entries replaced by the centred ones (centred_*)."""
    names = stiffness_names()
    centred = centred_stiffness(stiffness_of(values), (values["eta_N"], values["zeta_N"]),
                                (values["eta_S"], values["zeta_S"]))
    out = {k: v for k, v in values.items() if not (k.startswith("C") and k[1:].isdigit())}
    out.update({f"centred_{names[i][j]}": float(centred[i, j])
                for i in range(6) for j in range(i, 6)})
    return out


def _at_pitch_axis(values: dict) -> dict:
    """Interpolated centred values -> kernel values (the stiffness moved back to the pitch axis
    at every point, vectorised over the points)."""
    names = stiffness_names()
    centred = stiffness_of({n: values[f"centred_{n}"] for row in names for n in row})
    s = centring((values["eta_N"], values["zeta_N"]), (values["eta_S"], values["zeta_S"]))
    stiffness = np.swapaxes(s, -1, -2) @ centred @ s  # S^T C_c S per point
    out = {k: v for k, v in values.items() if not k.startswith("centred_")}
    out.update({names[i][j]: stiffness[..., i, j] for i in range(6) for j in range(i, 6)})
    return out


def to_kernel(values: dict) -> dict:
    """Interpolated table values -> kernel constants (classic ones mapped, centred matrix
    stiffnesses moved to the pitch axis)."""
    if "centred_C11" in values:
        return _at_pitch_axis(values)
    mapped = kernel_values_of_classic(values)
    return {**mapped, **{name: values[name] for name in values if name not in mapped and
                         name not in kernels.declarations().SECTION_PARAMETERS}}


# The kind (symblade.fem.dofs.COMPONENTS) of each centred strain (centring: the axial strain of
# N, the lag and flap shear strains of S, the twist rate, the flap and lag curvatures).
CENTRED_STRAIN_KINDS = ("elongation", "lag", "flap", "torsion", "flap", "lag")


def strain_energy_part(centred: np.ndarray, kind: str) -> np.ndarray:
    """D = (E C_c + C_c E) / 2, E the diagonal indicator of the centred strains of ``kind``:
    1/2 e_c^T D e_c is the kind's part of the strain energy 1/2 e_c^T C_c e_c (its diagonal
    block and half of each cross term with another kind).  ``centred``: (..., 6, 6)."""
    indicator = np.array([float(k == kind) for k in CENTRED_STRAIN_KINDS])
    return 0.5 * (indicator[:, None] * centred + centred * indicator)


def kind_stiffness(stiffness: np.ndarray, tension_center, shear_center, kind: str) -> np.ndarray:
    """The kind's part of stiffness matrices at the pitch axis (..., 6, 6): S^T D S, D the
    strain_energy_part of the centred S^-T C S^-1 (S the centring of the tension and shear
    centres, arrays over the points), so that 1/2 e^T (S^T D S) e is the kind's strain energy
    for the strains e of the pitch axis."""
    s = centring(tension_center, shear_center)
    inverse = np.linalg.inv(s)
    centred = np.swapaxes(inverse, -1, -2) @ stiffness @ inverse
    return np.swapaxes(s, -1, -2) @ strain_energy_part(centred, kind) @ s
