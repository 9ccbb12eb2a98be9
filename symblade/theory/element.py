"""Element matrices of equation (3) (Ks, Kf, Kg, Dg, Ms, Mr), integrated from the energy densities.

The element spans radius ``radius_start .. radius_start + length``; its section is uniform.  The
steady cutting forces inside it follow from the centrifugal load and the resultants of the blade
outboard of its end (``outboard_*``, per Omega^2, moment about S at the element end), so the
kernels integrate the pre-stress exactly rather than holding it constant per element.

The result is two-staged, for readable generated code: ``coefficients`` maps symbols to the
polynomial coefficients (in xi) of the energy-density matrices, and ``matrices`` writes each
element matrix as exact integrals of shape functions weighted by those coefficients.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import sympy as sp

from . import classic, energies, equation, memo, parameters
from . import interpolation as interp
from . import kinematics as kin

radius_start = sp.Symbol("radius_start", positive=True)
outboard_force = sp.Matrix(sp.symbols("outboard_N_x outboard_Q_y outboard_Q_z", real=True))
outboard_moment = sp.Matrix(sp.symbols("outboard_M_x outboard_M_y outboard_M_z", real=True))

# The kernels' section constants and the blade's, in declaration order
# (symblade.theory.parameters.KERNEL and BLADE).
CONSTANTS = (*classic.kernel_constant_symbols(), *parameters.blade_symbols())
# The steady strains inside a uniform element (energies.steady_strain_symbols): e0 = H^-1 sigma0
# (energies.steady_strain_equation) with H constant (C: a uniform element has no twist rate)
# and sigma0 a cubic in xi (the cutting forces of a load linear in the radius,
# their moment moved to B), so its values at the points xi_k = k / 3 give it exactly (Lagrange
# interpolation, ``steady_strain_inside``); computed numerically like the stations' (inputs
# ``steady_strain_<strain>_<k>``).
STEADY_STRAIN_POINTS = tuple(sp.Rational(k, 3) for k in range(4))
steady_strain_at_points = tuple(
    sp.Matrix(sp.symbols(" ".join(f"{name}_{k}" for name in energies.STEADY_STRAINS), real=True))
    for k in range(len(STEADY_STRAIN_POINTS)))
# Kernel arguments, by name: a uniform element (with its steady strains at the points) ...
ELEMENT_PARAMETERS = (interp.length, radius_start, *CONSTANTS, *outboard_force, *outboard_moment,
                      *(e for point in steady_strain_at_points for e in point))
# ... one span station of a span-varying blade (its radius, cutting forces and steady strains
# per Omega^2) ...
STATION_PARAMETERS = (*CONSTANTS, kin.twist_rate, energies.radius, *energies.cutting_force,
                      *energies.cutting_moment, *energies.steady_strain_symbols)
# ... the centrifugal load at a station ...
LOAD_PARAMETERS = (*CONSTANTS, energies.radius)
# ... and the strain energy's Hessian at the straight reference (energies.strain_hessian), the
# stiffness the steady strains solve.
STRAIN_HESSIAN_PARAMETERS = (*CONSTANTS, kin.twist_rate)
MATRIX_NAMES = equation.MATRIX_NAMES


def element_cutting_forces() -> sp.Matrix:
    """(N, Q_y, Q_z, M_x, M_y, M_z) per Omega^2 at local coordinate xi, moments about S.

    Static equilibrium of the part of the blade outboard of xi:
    ``F(xi) = F_b + int_xi^1 f L ds`` and
    ``M(xi) = M_b + (1 - xi) L e1 x F_b + int_xi^1 ((s - xi) L e1 x f + m) L ds``.
    """
    s = sp.Symbol("s", real=True)
    force_density, moment_density = energies.centrifugal_load()
    at_s = {energies.radius: radius_start + s * interp.length}
    xi, length = interp.xi, interp.length
    force = outboard_force + (force_density.xreplace(at_s) * length).integrate((s, xi, 1))
    lever = (s - xi) * length * kin.e1
    moment_integrand = lever.cross(force_density.xreplace(at_s)) + moment_density.xreplace(at_s)
    moment = (outboard_moment + ((1 - xi) * length * kin.e1).cross(outboard_force)
              + (moment_integrand * length).integrate((s, xi, 1)))
    return sp.Matrix([*force, *moment]).applyfunc(sp.expand)


@lru_cache(maxsize=None)
def station_density_matrices() -> dict:
    """The energy-density matrices over the field vector g (kinematics.FIELDS) at one span station, one per
    matrix of symblade.theory.equation.

    Functions of the local section constants, the station's radius (energies.radius) and its
    cutting forces (energies.cutting_force, energies.cutting_moment), so that they serve blades
    whose sections vary along the span.
    """
    return {term.name: term.density() for term in equation.MATRICES}


@lru_cache(maxsize=None)
def strain_fields() -> tuple:
    """The fields that vanish under every rigid motion of an element: g of the transport
    ``v_b = v_a + L v'_a``, ``w_b = w_a + L w'_a`` (u, phi and the slopes carried unchanged), the
    motion that the deformation coordinates of the solver (symblade.fem.deformation) take out."""
    shape = interp.field_interpolation(1)
    names = interp.element_dof_names(1)
    rigid = sp.zeros(len(names), len(interp.NODE_FIELDS))
    for c, field in enumerate(interp.NODE_FIELDS):
        rigid[names.index(f"{field}_a"), c] = 1
        rigid[names.index(f"{field}_b"), c] = 1
    rigid[names.index("v_b"), interp.NODE_FIELDS.index("dv")] = interp.length
    rigid[names.index("w_b"), interp.NODE_FIELDS.index("dw")] = interp.length
    motion = (shape * rigid).applyfunc(sp.expand)
    return tuple(f for i, f in enumerate(kin.FIELDS) if all(e == 0 for e in motion.row(i)))


def split_stiffness(density: sp.Matrix):
    """(deformation, nodal) parts of a stiffness density: the entries between strain fields,
    which no rigid motion of the element loads, and the rest."""
    strains = [kin.FIELDS.index(f) for f in strain_fields()]
    deformation = sp.Matrix(*density.shape, lambda i, j: density[i, j]
                            if i in strains and j in strains else 0)
    return deformation, (density - deformation).applyfunc(sp.expand)


@lru_cache(maxsize=None)
def stiffness_parts() -> dict:
    """How each stiffness matrix reaches the solver: ``deformation`` (it loads no rigid motion:
    solved in deformation coordinates), ``nodal`` (carried in nodal coordinates) or ``split``
    (both; its nodal part is a kernel output of its own, ``<name>_nodal``)."""
    parts = {}
    for term in equation.MATRICES:
        if term.role != "stiffness":
            continue
        deformation, nodal = split_stiffness(station_density_matrices()[term.name])
        has_deformation, has_nodal = deformation != sp.zeros(*deformation.shape), \
            nodal != sp.zeros(*nodal.shape)
        parts[term.name] = ("split" if has_deformation and has_nodal else
                            "nodal" if has_nodal else "deformation")
    return parts


def output_densities() -> dict:
    """Kernel output name -> density over g: the declared matrices, then the nodal parts of the
    split stiffness matrices."""
    densities = dict(station_density_matrices())
    for name, part in stiffness_parts().items():
        if part == "split":
            densities[f"{name}_nodal"] = split_stiffness(densities[name])[1]
    return densities


def output_names() -> tuple:
    return tuple(output_densities())


def density_matrices() -> dict:
    """The output densities inside a uniform element, at local coordinate xi (a uniform element
    has a constant pitch: no twist rate)."""
    station = {energies.radius: radius_start + interp.xi * interp.length, kin.twist_rate: 0}
    cutting = element_cutting_forces()
    station.update(dict(zip([*energies.cutting_force, *energies.cutting_moment], cutting)))
    station.update(dict(zip(energies.steady_strain_symbols, steady_strain_inside())))
    return {name: d.xreplace(station).applyfunc(sp.expand)
            for name, d in output_densities().items()}


def steady_strain_inside() -> sp.Matrix:
    """e0 at local coordinate xi of a uniform element: the Lagrange interpolation of its values
    at ``STEADY_STRAIN_POINTS`` (``steady_strain_at_points``), exact for e0 = H^-1 sigma0 (H constant) whose
    resultants (energies.steady_resultants of ``element_cutting_forces``) are of degree at most
    3 in xi (checked here: a load of higher degree in the radius asks for more points)."""
    cutting = dict(zip([*energies.cutting_force, *energies.cutting_moment],
                       element_cutting_forces()))
    degree = max(sp.Poly(r, interp.xi).degree()
                 for r in energies.steady_resultants().xreplace(cutting) if r != 0)
    if degree >= len(STEADY_STRAIN_POINTS):
        raise ValueError(f"the steady resultants inside an element are of degree {degree} in xi: "
                         f"{len(STEADY_STRAIN_POINTS)} points of the steady strains cannot "
                         "interpolate them (element.STEADY_STRAIN_POINTS)")
    inside = sp.zeros(len(energies.STEADY_STRAINS), 1)
    for k, (point, values) in enumerate(zip(STEADY_STRAIN_POINTS, steady_strain_at_points)):
        others = [p for j, p in enumerate(STEADY_STRAIN_POINTS) if j != k]
        basis = sp.prod([(interp.xi - p) / (point - p) for p in others])
        inside += sp.expand(basis) * values
    return inside


@dataclass(frozen=True)
class ElementTheory:
    order: int  # polynomial degree of the axial and twist fields
    coefficients: dict  # Symbol -> expression in the element parameters
    matrices: dict  # name -> Matrix in coefficient symbols and the element length
    cutting_forces: sp.Matrix  # 6 resultants per Omega^2 at xi

    @property
    def dof_names(self):
        return interp.element_dof_names(self.order)

    def explicit_matrices(self) -> dict:
        """The element matrices with the coefficients substituted (for checks, slow)."""
        return {name: m.xreplace(self.coefficients) for name, m in self.matrices.items()}


def _xi_coefficients(expr):
    poly = sp.Poly(expr, interp.xi)
    return {monomial[0]: c for monomial, c in poly.terms()}


@lru_cache(maxsize=None)
def element_theory(order: int) -> ElementTheory:
    """Integrate ``L int_0^1 B^T D(xi) B dxi`` exactly for every matrix of equation (3)."""
    shape = interp.field_interpolation(order)
    n_fields, n_dofs = shape.shape
    shape_terms = [[_xi_coefficients(shape[a, i]) if shape[a, i] != 0 else {}
                    for i in range(n_dofs)] for a in range(n_fields)]

    @lru_cache(maxsize=None)
    def moment_integral(a, b, i, j, k):
        """int_0^1 B_ai B_bj xi^k dxi (shared by the matrices of the same fields and power)."""
        total = sp.S.Zero
        for n, cn in shape_terms[a][i].items():
            for m, cm in shape_terms[b][j].items():
                total += cn * cm / (n + m + k + 1)
        return total

    # the dofs that each field's shape functions reach: no integral elsewhere
    reached = [[i for i in range(n_dofs) if shape_terms[a][i]] for a in range(n_fields)]

    def integrated(name: str, density: sp.Matrix, symmetric: bool) -> tuple:
        """(its coefficients, the matrix) of one output."""
        source = name.removesuffix("_nodal")  # a nodal part shares its matrix's coefficients
        coefficients, entries = {}, {}  # entries: (i, j) -> the terms of the entry, summed once
        for a in range(n_fields):
            for b in range(a if symmetric else 0, n_fields):
                if density[a, b] == 0:
                    continue
                pairs = {(i, j) for i in reached[a] for j in reached[b]}
                if symmetric and a != b:
                    pairs |= {(i, j) for i in reached[b] for j in reached[a]}
                for k, value in sorted(_xi_coefficients(density[a, b]).items()):
                    c = sp.Symbol(f"{source}_{kin.FIELDS[a]}_{kin.FIELDS[b]}_{k}")
                    coefficients[c] = value
                    for i, j in sorted(pairs):
                        integral = moment_integral(a, b, i, j, k)
                        if symmetric and a != b:
                            integral += moment_integral(b, a, i, j, k)
                        if integral != 0:
                            entries.setdefault((i, j), []).append(c * integral)
        matrix = sp.Matrix(n_dofs, n_dofs, lambda i, j: sp.Add(*entries.get((i, j), ())))
        return coefficients, (interp.length * matrix).applyfunc(sp.expand)

    coefficients, matrices = {}, {}
    for name, density in density_matrices().items():
        symmetric = equation.matrix_term(name.removesuffix("_nodal")).role != "gyroscopic"
        # kept by content (memo): a theory change that leaves this output's density as it was
        # leaves its integrals too
        found, matrices[name] = memo.remembered(
            "element-integrals", (sp.Integer(order), sp.Symbol(name), sp.true if symmetric
                                  else sp.false, density, shape, *kin.FIELDS),
            lambda: integrated(name, density, symmetric))
        coefficients.update(found)
    return ElementTheory(order, coefficients, matrices, element_cutting_forces())
