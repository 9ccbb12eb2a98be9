"""Global matrices of the clamped blade from the element kernels, in band storage.

Global degrees of freedom, interleaved for a narrow band: for node k = 1..n the six nodal values
(u, v, dv, w, dw, phi: dv, dw the section rotations) after the internal degrees of freedom of
element k: for order p > 1 the 2 (p - 1) bubble amplitudes (u then phi) and, where the sections
are flexible in shear, the element's four shear strains (gamma_y, gamma_z at its two ends).  The
clamped root node is removed; the free values of a root with springs or hinges come first.
``nodal_indices`` maps back.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from functools import cached_property

import numpy as np

from . import deformation, kernels, quadrature, sections
from ..errors import InputError, NotPositiveDefinite
from ..linalg.banded import BandMatrix, scatter_elements
from .blade import Blade
from .dofs import COMPONENTS, component_of_dof

NODE_DOFS = 6
SHEAR_DOFS = 4  # per element: gamma_y and gamma_z at both ends (symblade.theory.interpolation)


@dataclass(frozen=True)
class BladeMatrices:
    """The blade's matrices by name (symblade.theory.equation: Ks, Kf, Kg, Dg, Ms, Mr of
    equation (3)) as symblade.linalg.banded.BandMatrix (``.to_sparse()`` for scipy.sparse), each per
    its power of the rotor speed Omega [rad/s] (Kf, Kg per Omega^2, Dg per Omega); ``terms``
    gives each one's role, power and factor.  ``matrices.Ks`` etc. reach them by name."""

    matrices: dict
    terms: tuple  # records of symblade.generated.parameters.MATRICES
    n_elements: int
    order: int
    node_positions: np.ndarray  # span coordinate of every node, root first [m]
    root_free: tuple  # indices (into the six nodal values) of the root's free values
    # for symblade.fem.deformation, per power p of Omega: the element stiffness clamped at the inboard
    # node (its deformation part) and the nodal parts, element, tip and root, in full
    deformation_stiffness: dict
    nodal_stiffness: dict
    tip_stiffness: dict
    root_stiffness: dict
    shear_flexible: bool = False  # the elements carry transverse shear strains (Timoshenko)
    blade: Blade | None = None  # the blade assembled (None: matrices given by elements)

    def __getattr__(self, name):
        matrices = self.__dict__.get("matrices", {})
        if name in matrices:
            return matrices[name]
        raise AttributeError(f"{type(self).__name__} has no attribute {name!r}")

    def switched(self, **switches) -> "BladeMatrices":
        """The matrices without the terms whose switch (symblade.theory.equation) is False,
        e.g. ``switched(rotary_inertia=False)``; switching off what no term declares is an
        error (a theory without the term leaves nothing to switch on)."""
        declared = {t.get("switch") for t in self.terms} - {None}
        unknown = {name for name, on in switches.items() if on is False} - declared
        if unknown:
            raise InputError(f"no matrix of the theory has the switch {sorted(unknown)[0]!r} "
                             f"(declared: {sorted(declared)})")
        dropped = {t["name"] for t in self.terms if switches.get(t.get("switch"), True) is False}
        if not dropped:
            return self
        return replace(self, matrices={k: v for k, v in self.matrices.items() if k not in dropped},
                       terms=tuple(t for t in self.terms if t["name"] not in dropped))

    def by_power(self, role: str) -> dict:
        """{power p: sum of factor * matrix} over the matrices of a role (upper bands for band
        matrices): the role's matrix at Omega is sum over p of Omega^p of these (equation (3)).
        Summed once per role (the matrices are fixed); the caller must not change the dict or
        its arrays."""
        groups = self._power_groups
        if role not in groups:
            groups[role] = _by_power(self.terms, role, self.matrices)
        return groups[role]

    @cached_property
    def _power_groups(self) -> dict:
        return {}

    def _combined(self, role: str, omega: float):
        """sum of factor Omega^p matrix over the matrices of a role, grouped by power (None if
        the role has none)."""
        return _at_speed(self.by_power(role), omega)

    def stiffness(self, omega: float) -> BandMatrix:
        """K(Omega): every stiffness matrix with its factor and power (Ks - Omega^2 Kf +
        Omega^2 Kg for equation (3))."""
        return BandMatrix(self._combined("stiffness", omega))

    def mass(self) -> BandMatrix:
        """The mass matrix (independent of the speed: one matrix, its factor kept with it)."""
        return self._mass

    @cached_property
    def _mass(self) -> BandMatrix:
        return BandMatrix(self._combined("mass", 0.0))

    def gyroscopic(self, omega: float) -> BandMatrix | None:
        """The skew velocity matrix (2 Omega Dg), None without one."""
        upper = self._combined("gyroscopic", omega)
        return None if upper is None else BandMatrix(upper, skew=True)

    def damping(self, omega: float) -> BandMatrix | None:
        """The symmetric velocity matrix of declared damping terms, None without any."""
        upper = self._combined("damping", omega)
        return None if upper is None else BandMatrix(upper)

    def deformation_factors(self, omega: float) -> tuple:
        """symblade.fem.deformation factors of K(Omega) (solves accurate on any mesh; the
        Cholesky factors with their diagonals inverted, see deformation.factor); raises
        NotPositiveDefinite if K(Omega) is not positive definite."""
        lengths = np.diff(self.node_positions)
        clamped = _at_speed(self.deformation_stiffness, omega)
        cholesky, coupling, root, failed = deformation.factor(
            clamped, _at_speed(self.nodal_stiffness, omega, like=self.nodal_shape),
            _at_speed(self.tip_stiffness, omega, like=(NODE_DOFS, NODE_DOFS)), lengths)
        if failed >= 0:
            raise NotPositiveDefinite(f"stiffness matrix is not positive definite (element "
                                      f"{failed + 1} from the root)")
        free = np.array(self.root_free, dtype=np.int64)
        if not free.size:  # a clamped root: nothing of the root to factorise
            return cholesky, coupling, lengths, free, np.zeros((0, 0))
        root = root + _at_speed(self.root_stiffness, omega, like=(NODE_DOFS, NODE_DOFS))
        root = root[np.ix_(free, free)]
        try:
            root_cholesky = np.linalg.cholesky(root)
        except np.linalg.LinAlgError:
            raise NotPositiveDefinite("stiffness matrix is not positive definite (the root's "
                                      f"free directions {self.root_directions})") from None
        root_cholesky = np.array(root_cholesky)  # its diagonal inverted, as factor stores it
        root_cholesky[np.diag_indices(free.size)] = 1.0 / np.diag(root_cholesky)
        return cholesky, coupling, lengths, free, root_cholesky

    @property
    def nodal_shape(self) -> tuple:
        """Shape of the elements' nodal stiffness: (n_elements, 6 + m, 6 + m)."""
        size = NODE_DOFS + dofs_per_element_block(self.order, self.shear_flexible)
        return (self.n_elements, size, size)

    @property
    def root_directions(self) -> tuple:
        return tuple(root_directions()[i] for i in self.root_free)

    @property
    def n_dofs(self) -> int:
        return next(iter(self.matrices.values())).shape[0]

    @cached_property
    def dof_components(self) -> np.ndarray:
        """Index into symblade.fem.dofs.COMPONENTS of every global DOF."""
        names = element_dof_names(self.order, self.shear_flexible)
        kinds = np.array([COMPONENTS.index(component_of_dof(n)) for n in names])
        result = np.empty(self.n_dofs, dtype=np.int64)
        dof_map = element_dof_map(self.n_elements, self.order, self.root_free,
                                  self.shear_flexible)
        keep = dof_map >= 0
        result[dof_map[keep]] = np.broadcast_to(kinds, dof_map.shape)[keep]
        return result

    @cached_property
    def nodal_indices(self) -> np.ndarray:
        """(n_nodes, 6) global index of each nodal value, -1 where the root is clamped."""
        return nodal_index_table(self.n_elements, self.order, self.root_free, self.shear_flexible)


def _by_power(terms, role: str, arrays: dict) -> dict:
    """{power: sum of factor * arrays[name]} over the terms of a role, in declaration order."""
    groups = {}
    for term in terms:
        if term["role"] != role or term["name"] not in arrays:
            continue
        value = arrays[term["name"]]
        value = value.upper if isinstance(value, BandMatrix) else value
        scaled = value if term["factor"] == 1.0 else term["factor"] * value
        power = term["speed_power"]
        groups[power] = scaled if power not in groups else groups[power] + scaled
    return groups


def _at_speed(parts: dict, omega: float, like=None):
    """sum over p of Omega^p parts[p]; without parts, zeros of shape ``like`` (None if no shape
    is given)."""
    total, owned = None, False
    for power, value in sorted(parts.items()):
        scaled = value if power == 0 else omega**power * value
        if total is None:
            total, owned = scaled, power != 0
        elif owned:
            total += scaled  # (in place: the same sum, one array fewer)
        else:  # (scaled is new: the power-0 part added into it, a + b == b + a exactly)
            scaled += total
            total, owned = scaled, True
    if total is None:
        return None if like is None else np.zeros(like)
    return np.ascontiguousarray(total)


def root_directions() -> tuple:
    """The root node's six values as directions of symblade.Root, in nodal order."""
    by_field = {field: name for name, field in kernels.declarations().ROOT_DIRECTIONS.items()}
    return tuple(by_field[f] for f in ("u", "v", "dv", "w", "dw", "phi"))


def root_free_values(root) -> tuple:
    """Indices (into u, v, dv, w, dw, phi) of the values a Root leaves free."""
    names, free = root_directions(), root.free  # (free once: it walks the Root's fields)
    return tuple(i for i, name in enumerate(names) if name in free)


def element_dof_names(order: int, shear_flexible: bool) -> tuple:
    """The element's degrees of freedom (symblade.theory.interpolation), the shear strains
    left out where the sections are rigid in shear."""
    names = kernels.element_module(order).DOF_NAMES
    return tuple(names) if shear_flexible else tuple(names[:len(names) - SHEAR_DOFS])


def dofs_per_element_block(order: int, shear_flexible: bool = False) -> int:
    """Global degrees of freedom per element: its internal ones and its outboard node's."""
    return len(element_dof_names(order, shear_flexible)) - NODE_DOFS


def nodal_index_table(n_elements: int, order: int, root_free: tuple = (),
                      shear_flexible: bool = False) -> np.ndarray:
    """(n_nodes, 6) global index of every nodal value: the root's free values first, then per
    element its internal values and its outboard node's values; -1 for a clamped root value."""
    block = dofs_per_element_block(order, shear_flexible)
    r = len(root_free)
    table = -np.ones((n_elements + 1, NODE_DOFS), dtype=np.int64)
    table[0, list(root_free)] = np.arange(r)
    bubbles = block - NODE_DOFS
    table[1:] = r + (np.arange(n_elements)[:, None] * block + bubbles + np.arange(NODE_DOFS))
    return table


def element_dof_map(n_elements: int, order: int, root_free: tuple = (),
                    shear_flexible: bool = False) -> np.ndarray:
    """(n_elements, n_element_dofs) global index of each element DOF, -1 where clamped."""
    nodes = nodal_index_table(n_elements, order, root_free, shear_flexible)
    block = dofs_per_element_block(order, shear_flexible)
    e = np.arange(n_elements)
    bubbles = len(root_free) + (e[:, None] * block + np.arange(block - NODE_DOFS)[None, :])
    return np.hstack([nodes[:-1], nodes[1:], bubbles])


def tip_parameters(blade: Blade) -> np.ndarray | None:
    """Kernel arguments of the blade's tip body (None without one)."""
    if blade.tip_mass is None:
        return None
    tip = blade.tip_mass
    values = dict(tip_mass=tip.mass, tip_axial=tip.center[0], tip_eta=tip.center[1],
                  tip_zeta=tip.center[2], tip_radius=blade.hub_radius + blade.length,
                  **dict(zip(("tip_Ixx", "tip_Iyy", "tip_Izz", "tip_Ixy", "tip_Ixz", "tip_Iyz"),
                             tip.inertia)),
                  **sections.kernel_values(blade.tip_section, blade.precone_deg))
    return kernels.table(kernels.declarations().TIP_PARAMETERS, values, 1)[0]


def root_parameters(blade: Blade) -> np.ndarray:
    """Kernel arguments of the root springs (a clamped direction carries none)."""
    root = blade.root
    values = {f"root_spring_{name}": (getattr(root, name) if name in root.free else 0.0)
              for name in kernels.declarations().ROOT_DIRECTIONS}
    return kernels.table(kernels.declarations().ROOT_PARAMETERS, values, 1)[0]


def tip_resultants(blade: Blade) -> np.ndarray:
    """The cutting forces per Omega^2 at the tip: the tip body's centrifugal load (or zero)."""
    parameters = tip_parameters(blade)
    out = np.zeros(6)
    if parameters is not None:
        kernels.tip_module().tip_load(*parameters, out)
    return out


def check_straight(blade: Blade, what: str) -> None:
    """Refuse a blade with a reference axis: ``what`` is straight (its curvature would be lost)."""
    if blade.axis is not None:
        raise InputError(f"{what} is straight and does not carry Blade.axis (a ReferenceAxis): "
                         "solve a blade with a reference axis about its steady state, "
                         "symblade.solve(..., equilibrium='deformed'), and take its cutting "
                         "forces from symblade.static_equilibrium")


def _check_elements(n_elements) -> None:
    if isinstance(n_elements, bool) or not isinstance(n_elements, (int, np.integer)) or \
            n_elements < 1:
        raise InputError(f"n_elements must be a positive integer, got {n_elements!r}")


def element_parameter_table(blade: Blade, n_elements: int, transform=None) -> np.ndarray:
    """Kernel parameters of every element (columns ELEMENT_PARAMETERS), with the outboard
    cutting-force resultants per Omega^2, carried from the tip inwards (a uniform blade has a
    straight shear-centre line: the moment moves without transfer); ``transform``: see
    element_matrices."""
    _check_elements(n_elements)
    if not blade.uniform:
        raise InputError("element_parameter_table is for uniform blades; span-varying blades "
                         "are integrated by Gauss quadrature (assembly.element_matrices)")
    length = blade.length / n_elements
    values = dict(sections.kernel_values(blade.section, blade.precone_deg), length=length,
                  radius_start=blade.hub_radius + length * np.arange(n_elements),
                  **{name: 0.0 for name in OUTBOARD})
    values.update({name: 0.0 for name in steady_strain_columns()})
    columns = kernels.declarations().ELEMENT_PARAMETERS
    table = kernels.table(columns, values, n_elements)
    kernels.fill_outboard_resultants(table, tip_resultants(blade))
    fill_steady_strains(table, values)
    if transform is not None:  # the loads and steady strains stay the section's own
        loaded = [columns.index(name) for name in (*OUTBOARD, *steady_strain_columns())]
        transformed = kernels.table(columns, transform(values), n_elements)
        transformed[:, loaded] = table[:, loaded]
        table = transformed
    return table


def steady_strain_columns() -> tuple:
    """The uniform element's steady strains at its points (symblade.theory.element,
    STEADY_STRAIN_POINTS of the declarations): kernel arguments ``steady_strain_<strain>_<k>``."""
    declarations = kernels.declarations()
    return tuple(f"steady_strain_{strain}_{k}" for k in range(len(declarations.STEADY_STRAIN_POINTS))
                 for strain in declarations.STRAINS)


def fill_steady_strains(table: np.ndarray, values: dict) -> None:
    """Fill the steady-strain columns of a uniform blade's element table (outboard resultants
    filled): the solution of H e0 = sigma0 (sections.steady_strain_values) of the section
    ``values`` and the cutting forces at each element's points; a uniform element has a constant
    pitch, no twist rate (symblade.theory.element.density_matrices)."""
    declarations = kernels.declarations()
    columns = {name: k for k, name in enumerate(declarations.ELEMENT_PARAMETERS)}
    for k, xi in enumerate(declarations.STEADY_STRAIN_POINTS):
        forces = kernels.element_cutting_forces_batch(xi, table)
        for name, strain in sections.steady_strain_values(dict(values, twist_rate=0.0),
                                                          forces).items():
            table[:, columns[f"{name}_{k}"]] = strain


OUTBOARD = ("outboard_N_x", "outboard_Q_y", "outboard_Q_z", "outboard_M_x", "outboard_M_y",
            "outboard_M_z")


def element_matrices(blade: Blade, n_elements: int, order: int, transform=None,
                     outputs: tuple | None = None) -> np.ndarray:
    """(n_elements, outputs, n, n): closed-form kernels for a uniform blade, quadrature
    otherwise (outputs: OUTPUTS of the declarations, or the ``outputs`` named); the shear
    strains left out where the sections are rigid in shear.  ``transform``: a function of the
    kernel constants (by name) returning the ones to take instead (another stiffness,
    symblade.fem.damping_matrix and symblade.fem.kind_stiffness)."""
    _check_elements(n_elements)
    check_straight(blade, "the linear element")
    kernels.element_module(order)  # validates the order
    n = len(element_dof_names(order, sections.blade_shear_flexible(blade)))
    if blade.uniform:
        return kernels.element_matrices(order, element_parameter_table(blade, n_elements,
                                                                       transform), n, outputs)
    stations, values = sections.table_values(blade.section, blade.precone_deg)
    return quadrature.element_matrices(stations, values, blade.hub_radius, blade.length,
                                       n_elements, order, tip_resultants(blade),
                                       transform=transform, size=n, outputs=outputs)


def _stiffness_parts(terms, element, outputs, tip, root) -> tuple:
    """Per power of Omega: the elements' deformation stiffness (clamped at the inboard node) and
    the nodal stiffness of elements, tip and root (symblade.fem.deformation), from STIFFNESS_PARTS."""
    parts = kernels.declarations().STIFFNESS_PARTS
    deformation, nodal = {}, {}
    inner = (slice(None), slice(NODE_DOFS, None), slice(NODE_DOFS, None))
    for name, part in parts.items():
        whole = element[:, outputs.index(name)]
        if part == "nodal":
            nodal[name] = whole
        elif part == "deformation":
            deformation[name] = whole[inner]
        else:
            nodal_part = element[:, outputs.index(f"{name}_nodal")]
            nodal[name] = nodal_part
            deformation[name] = whole[inner] - nodal_part[inner]
    return (_owned(_by_power(terms, "stiffness", deformation)),
            _owned(_by_power(terms, "stiffness", nodal)),
            _by_power(terms, "stiffness", tip), _by_power(terms, "stiffness", root))


def _owned(parts: dict) -> dict:
    """``parts`` with every view (of the element matrices) copied: a view would keep the whole
    mesh's element array alive for as long as the matrices live."""
    return {power: value if value.base is None else value.copy() for power, value in parts.items()}


def assemble(blade: Blade, n_elements: int = 64, order: int = 3) -> BladeMatrices:
    """The blade's matrices on ``n_elements`` elements whose axial and twist fields have
    polynomial degree ``order``."""
    element = element_matrices(blade, n_elements, order)
    points = {}
    tip = tip_parameters(blade)
    if tip is not None:  # the rigid tip body on the tip node's six values
        module = kernels.tip_module()
        nodal = np.zeros((len(module.MATRIX_NAMES), NODE_DOFS, NODE_DOFS))
        module.tip_body_matrices(*tip, nodal)
        points["tip"] = dict(zip(module.MATRIX_NAMES, nodal))
    root_free = root_free_values(blade.root)
    if root_free:  # the root springs on the root's free values
        module = kernels.root_module()
        nodal = np.zeros((len(module.MATRIX_NAMES), NODE_DOFS, NODE_DOFS))
        module.root_matrices(*root_parameters(blade), nodal)
        points["root"] = dict(zip(module.MATRIX_NAMES, nodal))
    matrices = from_elements(element, order, np.linspace(0.0, blade.length, n_elements + 1),
                             root_free, points.get("tip", {}), points.get("root", {}),
                             sections.blade_shear_flexible(blade))
    return replace(matrices, blade=blade)


def from_elements(element: np.ndarray, order: int, node_positions: np.ndarray,
                  root_free: tuple = (), tip: dict | None = None,
                  root: dict | None = None, shear_flexible: bool = False) -> BladeMatrices:
    """BladeMatrices from element matrices (n_elements, outputs, n, n) in the order OUTPUTS of
    the declarations, with point matrices (name -> 6x6) on the tip and the root node.  The
    element matrices may hold the shear strains (the generated kernels' full layout); rigid in
    shear (``shear_flexible`` False) they are left out."""
    declarations = kernels.declarations()
    terms, outputs = declarations.MATRICES, declarations.OUTPUTS
    tip, root = tip or {}, root or {}
    n_elements = element.shape[0]
    n = len(element_dof_names(order, shear_flexible))
    if element.shape[-1] < n:
        raise InputError(f"element matrices of {element.shape[-1]} DOFs, the shear-flexible "
                         f"element of order {order} has {n}")
    element = np.ascontiguousarray(element[..., :n, :n])
    dof_map = element_dof_map(n_elements, order, root_free, shear_flexible)
    n_dofs = len(root_free) + n_elements * dofs_per_element_block(order, shear_flexible)
    width = 1 + max(int(dofs.max() - dofs[dofs >= 0].min()) for dofs in (dof_map[0], dof_map[-1]))
    roles = {t["name"]: t["role"] for t in terms}
    bands = {name: np.zeros((n_dofs, width)) for name in roles}
    for name in roles:
        sign = -1.0 if roles[name] == "gyroscopic" else 1.0
        # (contiguous, as every caller passes it: the scatter compiles for one layout)
        scatter_elements(np.ascontiguousarray(element[:, outputs.index(name)]), dof_map, sign,
                         bands[name])
    nodes = nodal_index_table(n_elements, order, root_free, shear_flexible)
    for matrices, index in ((tip, nodes[-1]), (root, nodes[0])):
        for name, matrix in matrices.items():
            sign = -1.0 if roles[name] == "gyroscopic" else 1.0
            scatter_elements(matrix[None], index[None, :], sign, bands[name])
    deformation, nodal_parts, tip_parts, root_parts = _stiffness_parts(
        terms, element, outputs, tip, root)
    matrices = {name: BandMatrix(band, skew=(roles[name] == "gyroscopic"))
                for name, band in bands.items()}
    return BladeMatrices(matrices, terms, n_elements=n_elements, order=order,
                         node_positions=node_positions, root_free=tuple(root_free),
                         deformation_stiffness=deformation, nodal_stiffness=nodal_parts,
                         tip_stiffness=tip_parts, root_stiffness=root_parts,
                         shear_flexible=shear_flexible)
