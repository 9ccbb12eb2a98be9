"""docs/theory.md and docs/theory-matrices.md, printed from the SymPy objects (written by
`symblade generate`).

The energies are printed in the offsets of the neutral axis N and the centre of gravity M from
the shear centre S (``e_NS = N - S``, ``e_MS = M - S``) and split into terms: every monomial of an
energy density is a product of two fields (or a field rate and a field), and the terms are
grouped by which pair of field families it couples (axial, lag, flap, torsion), by the family of
the section constant it carries (mass, rotary inertia, axial, bending and torsional stiffness,
the stiffness moments of the pre-twisted section, the cutting forces) and by the offsets it
involves.  Nothing is typed by hand but the names of the groups: ``energy_terms`` returns the
groups, and their sum is the energy (``reassembled``; tests/theory/test_document.py).
"""
from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass
from functools import lru_cache

import sympy as sp
from sympy.simplify.fu import TR8

from . import classic, energies, parameters
from . import kinematics as kin
from . import interpolation as interp
from .element import (MATRIX_NAMES, density_matrices, element_cutting_forces, element_theory,
                      outboard_force, outboard_moment, radius_start, steady_strain_at_points)
from .interpolation import element_dof_names

SYMMETRIC_UNPITCHED = {s: 0 for s in (*kin.center_of_gravity, *kin.neutral_axis,
                                      *kin.shear_center, kin.pitch, kin.precone)}

# ---------------------------------------------------------------------------------------------
# Offsets relative to the shear centre: section-frame components and pitched (blade-frame) ones.
eta_M, zeta_M = kin.center_of_gravity
eta_N, zeta_N = kin.neutral_axis
eta_S, zeta_S = kin.shear_center
NS_SECTION = sp.symbols("eta_NS zeta_NS", real=True)  # N - S along the section axes
MS_SECTION = sp.symbols("eta_MS zeta_MS", real=True)  # M - S along the section axes
NS_PITCHED = sp.symbols("y_NS z_NS", real=True)  # N - S along the blade axes y (lag), z (flap)
MS_PITCHED = sp.symbols("y_MS z_MS", real=True)
S_PITCHED = sp.symbols("y_S z_S", real=True)  # S - B along the blade axes
_C, _S = sp.cos(kin.pitch), sp.sin(kin.pitch)

RELATIVE = {eta_N: eta_S + NS_SECTION[0], zeta_N: zeta_S + NS_SECTION[1],
            eta_M: eta_S + MS_SECTION[0], zeta_M: zeta_S + MS_SECTION[1]}


def _section_from_pitched(section, pitched):
    """(eta, zeta) = R_pitch^T (y, z)."""
    return {section[0]: _C * pitched[0] + _S * pitched[1],
            section[1]: -_S * pitched[0] + _C * pitched[1]}


PITCHED = {**_section_from_pitched(NS_SECTION, NS_PITCHED),
           **_section_from_pitched(MS_SECTION, MS_PITCHED),
           **_section_from_pitched(kin.shear_center, S_PITCHED)}


def _pitched_definition(section, pitched, origin=(0, 0)):
    yz = kin.pitch_rotation() * sp.Matrix([section[0] - origin[0], section[1] - origin[1]])
    return {pitched[0]: yz[0], pitched[1]: yz[1]}


# The new symbols in the section constants of symblade.theory.kinematics.
DEFINITIONS = {NS_SECTION[0]: eta_N - eta_S, NS_SECTION[1]: zeta_N - zeta_S,
               MS_SECTION[0]: eta_M - eta_S, MS_SECTION[1]: zeta_M - zeta_S,
               **_pitched_definition(kin.neutral_axis, NS_PITCHED, kin.shear_center),
               **_pitched_definition(kin.center_of_gravity, MS_PITCHED, kin.shear_center),
               **_pitched_definition(kin.shear_center, S_PITCHED)}

OFFSET_GROUPS = {"e_NS": (*NS_SECTION, *NS_PITCHED), "e_MS": (*MS_SECTION, *MS_PITCHED),
                 "r_S": (eta_S, zeta_S, *S_PITCHED), "radius": (energies.radius,)}
OFFSET_SYMBOLS = tuple(s for group in OFFSET_GROUPS.values() for s in group)


def in_offsets(expr, frame: str = "pitched", simplify: bool = True):
    """An expression in the offsets from S: section-frame components (frame "section") or the
    blade-frame components of the pitched offsets (frame "pitched"), reduced modulo
    cos^2 + sin^2 = 1 (then, with simplify, each trigonometric coefficient in its shortest form)."""
    substitution = {s: sp.expand(v.xreplace(PITCHED)) if frame == "pitched" else v
                    for s, v in RELATIVE.items()}
    if frame == "pitched":
        substitution.update({s: v for s, v in PITCHED.items() if s in kin.shear_center})
    expr = sp.sympify(expr).xreplace(substitution).xreplace(_TO_TRIG_SYMBOLS)
    symbols = sorted(expr.free_symbols - set(_FROM_TRIG_SYMBOLS), key=sp.default_sort_key)
    gens = (*_ORDERS[0], *symbols)
    poly = sp.Poly(expr, *gens)
    identities = [sp.Poly(i, *gens) for i in _IDENTITIES]
    remainder = sp.reduced(poly, identities, *gens, order="lex")[1]
    expr = remainder.as_expr().xreplace(_FROM_TRIG_SYMBOLS)
    return _reduce_polynomial(expr) if simplify else expr


# ---------------------------------------------------------------------------------------------
# Trigonometric reduction: cos^2 + sin^2 = 1 for the pitch and the precone angles.
_ANGLES = (kin.pitch, kin.precone)
_TRIG = {a: sp.symbols(f"cos_{a.name} sin_{a.name}") for a in _ANGLES}
_TO_TRIG_SYMBOLS = {f(a): t for a, (c, s) in _TRIG.items() for f, t in ((sp.cos, c), (sp.sin, s))}
_FROM_TRIG_SYMBOLS = {t: f for f, t in _TO_TRIG_SYMBOLS.items()}
_IDENTITIES = [c**2 + s**2 - 1 for c, s in _TRIG.values()]
_ORDERS = [tuple(g for pair in choice for g in pair)
           for choice in ((_TRIG[_ANGLES[0]], _TRIG[_ANGLES[1]]),
                          (_TRIG[_ANGLES[0]][::-1], _TRIG[_ANGLES[1]]),
                          (_TRIG[_ANGLES[0]], _TRIG[_ANGLES[1]][::-1]),
                          (_TRIG[_ANGLES[0]][::-1], _TRIG[_ANGLES[1]][::-1]))]


@lru_cache(maxsize=None)
def _reduce_trig(coefficient: sp.Expr) -> sp.Expr:
    """The shortest of the normal forms of a polynomial in cos and sin of the angles modulo
    cos^2 + sin^2 = 1 (eliminating cos^2 or sin^2 of each angle), or the expression itself."""
    poly = sp.expand(coefficient.xreplace(_TO_TRIG_SYMBOLS))
    if not poly.free_symbols & set(_FROM_TRIG_SYMBOLS):
        return coefficient
    candidates = [coefficient]
    for gens in _ORDERS:
        remainder = sp.reduced(poly, _IDENTITIES, *gens, order="lex")[1]
        remainder = sp.factor_terms(remainder.xreplace(_FROM_TRIG_SYMBOLS))
        candidates += [remainder, sp.factor_terms(TR8(remainder))]
    return _shortest(candidates)


def _shortest(candidates):
    return min(candidates, key=lambda e: (sp.count_ops(e), len(str(e))))


def _split_trig(expr):
    """{non-trigonometric monomial: trigonometric coefficient} of an expanded polynomial."""
    parts = defaultdict(lambda: sp.S.Zero)
    for term in sp.Add.make_args(sp.expand(expr)):
        trig, rest = sp.S.One, sp.S.One
        for factor in sp.Mul.make_args(term):
            base = factor.as_base_exp()[0]
            if isinstance(base, (sp.cos, sp.sin)) or factor.is_number:
                trig *= factor
            else:
                rest *= factor
        parts[rest] += trig
    return parts


def _reduce_polynomial(expr):
    return sp.Add(*[_reduce_trig(trig) * rest for rest, trig in _split_trig(expr).items()])


# ---------------------------------------------------------------------------------------------
# Field families, section-constant families, names.
FAMILIES = {kin.u: "axial", kin.du: "axial", kin.v: "lag", kin.dv: "lag", kin.ddv: "lag",
            kin.w: "flap", kin.dw: "flap", kin.ddw: "flap", kin.phi: "torsion",
            kin.dphi: "torsion", kin.gamma_y: "lag", kin.dgamma_y: "lag", kin.gamma_z: "flap",
            kin.dgamma_z: "flap"}
FAMILIES.update({r: FAMILIES[f] for f, r in zip(kin.FIELDS, kin.FIELD_RATES)})
FAMILY_ORDER = ("axial", "lag", "flap", "torsion")
COUPLING_NAMES = {
    ("axial", "axial"): "axial", ("lag", "lag"): "lag", ("flap", "flap"): "flap",
    ("torsion", "torsion"): "torsion", ("axial", "lag"): "extension-lag (extension-bending)",
    ("axial", "flap"): "extension-flap (extension-bending)",
    ("axial", "torsion"): "extension-torsion", ("lag", "flap"): "flap-lag",
    ("lag", "torsion"): "lag-torsion", ("flap", "torsion"): "flap-torsion",
}

N_x, Q_y, Q_z = energies.cutting_force
M_x, M_y, M_z = energies.cutting_moment
CONSTANT_FAMILIES = {
    "mass": (kin.mass_per_length,),
    "rotary inertia": (kin.mass_inertia_lag, kin.mass_inertia_flap, kin.mass_product_of_inertia),
    "axial stiffness": (classic.EA,),
    "bending stiffness": (classic.EI_lag, classic.EI_flap),
    "torsional stiffness": (classic.GJ,),
    "shear stiffness": (classic.GA_lag, classic.GA_flap),
    "third stiffness moments": classic.stiffness_third_moments,
    "fourth stiffness moments": classic.stiffness_fourth_moments,
    "tension": (N_x,),
    "shear forces": (Q_y, Q_z),
    "torque": (M_x,),
    "bending moments": (M_y, M_z),
}
_FAMILY_OF_CONSTANT = {c: name for name, cs in CONSTANT_FAMILIES.items() for c in cs}
# A monomial whose constants are of more than one family, or of none: printed under this name.
OTHER_TERMS = "other terms"
# What a monomial carries besides its section constants: the offsets, the radius, the twist rate.
# The steady strains (energies.steady_strain_symbols) stand beside the fields like the offsets:
# a trapeze term is collected under its stiffness moment.
_NOT_CONSTANTS = frozenset((*OFFSET_SYMBOLS, kin.twist_rate, *_ANGLES,
                            *energies.steady_strain_symbols))


def declared_families() -> dict:
    """{family: its declaration} of every declared section or blade constant that is in none of
    the named CONSTANT_FAMILIES (a constant added to symblade/theory/parameters.py): each is a
    family of its own, named by the constant, printed after the named families."""
    from . import parameters

    known = {s.name for s in (*_FAMILY_OF_CONSTANT, *_NOT_CONSTANTS, *kin.FIELDS)}
    families = {}
    for constant in (*parameters.SECTION, *parameters.KERNEL, *parameters.BLADE):
        if not {s.name for s in constant.symbols} & known:
            families.setdefault(constant.name, constant)
    return families


def constant_family(symbol) -> str:
    """The family of a section constant's symbol: its named family, else its declaration's
    name (matched by name: a constant written as a plain sp.Symbol is the declared one), else
    (a symbol declared nowhere) OTHER_TERMS."""
    if symbol in _FAMILY_OF_CONSTANT:
        return _FAMILY_OF_CONSTANT[symbol]
    for name, constant in declared_families().items():
        if symbol.name in constant.components:
            return name
    return OTHER_TERMS


def family_order() -> list:
    """The print order of the constant families: the named ones, the declared ones in their
    order of declaration, OTHER_TERMS last."""
    return [*CONSTANT_FAMILIES, *declared_families(), OTHER_TERMS]
OFFSET_NAMES = {"e_NS": "the neutral-axis offset e_NS", "e_MS": "the centre-of-gravity offset e_MS",
                "r_S": "the shear-centre position r_S", "radius": "the radius x"}

def prestress_energy() -> sp.Expr:
    """U_pre / Omega^2 as Kg takes it: the cutting forces' work and the trapeze terms, these
    printed in the steady strains e0 of H e0 = sigma0 as symbols (energies.trapeze_density)."""
    return sp.expand(energies.prestress_energy() + energies.trapeze_density())


# The energy densities, their symbols and the frame of the offsets they are printed in: the
# stiffness moments are section-frame integrals, the inertial terms act along the blade axes.
ENERGIES = {
    "strain": (lambda: classic_strain_energy(), "U_{strain}", "section"),
    "mass": (energies.kinetic_energy_mass, "T_{mass}", "pitched"),
    "rotary": (energies.kinetic_energy_rotary, "T_{rot}", "pitched"),
    "gyroscopic": (energies.kinetic_energy_gyroscopic, "T_{gyro}", "pitched"),
    "centrifugal": (energies.centrifugal_energy, "T_{cf}", "pitched"),
    "prestress": (prestress_energy, "U_{pre}", "pitched"),
}

# Physical names of the terms, by (energy, coupling, constant family, offset class, pre-twist);
# a term without an entry is named by its coupling, constant family and offsets.
A, L, F, T = "axial", "lag", "flap", "torsion"
TERM_NAMES = {
    ("strain", (A, A), "axial stiffness", "", False): "extension",
    ("strain", (A, T), "axial stiffness", "e", True):
        "extension-torsion coupling of the pre-twisted section through the neutral-axis offset",
    ("strain", (A, T), "bending stiffness", "", True):
        "extension-torsion coupling of the pre-twisted section (polar stiffness moment)",
    ("strain", (L, L), "bending stiffness", "", False): "lag bending of the pitched section",
    ("strain", (L, F), "bending stiffness", "", False): "structural flap-lag coupling by the pitch",
    ("strain", (L, T), "bending stiffness", "e", True):
        "lag bending-torsion coupling of the pre-twisted section through the neutral-axis offset",
    ("strain", (L, T), "third stiffness moments", "", True):
        "lag bending-torsion coupling of the pre-twisted section (third moments)",
    ("strain", (F, F), "bending stiffness", "", False): "flap bending of the pitched section",
    ("strain", (F, T), "bending stiffness", "e", True):
        "flap bending-torsion coupling of the pre-twisted section through the neutral-axis offset",
    ("strain", (F, T), "third stiffness moments", "", True):
        "flap bending-torsion coupling of the pre-twisted section (third moments)",
    ("strain", (T, T), "axial stiffness", "e", True):
        "torsional stiffening of the pre-twisted section by EA and the neutral-axis offset",
    ("strain", (T, T), "bending stiffness", "e", True):
        "torsional stiffening of the pre-twisted section by the bending stiffness and the neutral-axis offset",
    ("strain", (T, T), "torsional stiffness", "", False): "St Venant torsion",
    ("strain", (T, T), "third stiffness moments", "e", True):
        "torsional stiffening of the pre-twisted section by the third moments and the neutral-axis offset",
    ("strain", (T, T), "fourth stiffness moments", "", True):
        "torsional stiffening of the pre-twisted section (fourth moments)",
    ("mass", (A, A), "mass", "", False): "axial inertia",
    ("mass", (A, L), "mass", "e", False):
        "inertial extension-lag coupling through the offset of M from N (slope times e_MN)",
    ("mass", (A, F), "mass", "e", False):
        "inertial extension-flap coupling through the offset of M from N (slope times e_MN)",
    ("mass", (L, L), "mass", "", False): "lag inertia",
    ("mass", (L, L), "mass", "e", False): "axial inertia of the lag slope through the offset of M from N",
    ("mass", (L, L), "rotary inertia", "", False): "rotary inertia of the lag slope",
    ("mass", (L, F), "mass", "e", False): "inertial flap-lag coupling of the slopes through the offset of M from N",
    ("mass", (L, F), "rotary inertia", "", False): "rotary-inertia product of the pitched section",
    ("mass", (L, T), "mass", "e", False): "inertial lag-torsion coupling through the centre-of-gravity offset",
    ("mass", (F, F), "mass", "", False): "flap inertia",
    ("mass", (F, F), "mass", "e", False): "axial inertia of the flap slope through the offset of M from N",
    ("mass", (F, F), "rotary inertia", "", False): "rotary inertia of the flap slope",
    ("mass", (F, T), "mass", "e", False): "inertial flap-torsion coupling through the centre-of-gravity offset",
    ("mass", (T, T), "mass", "e", False): "polar inertia of the centre-of-gravity offset (parallel axes)",
    ("mass", (T, T), "rotary inertia", "", False): "polar mass moment of inertia",
    ("gyroscopic", (A, L), "mass", "", False): "Coriolis coupling of extension and lag",
    ("gyroscopic", (A, T), "mass", "e", False): "Coriolis coupling of extension and torsion through the centre-of-gravity offset",
    ("gyroscopic", (L, L), "mass", "e", False): "Coriolis coupling of the lag slope's axial motion with lag (offset of M from N)",
    ("gyroscopic", (L, F), "mass", "", False): "Coriolis flap-lag coupling by the precone",
    ("gyroscopic", (L, F), "mass", "e", False): "Coriolis coupling of the flap slope's axial motion with lag (offset of M from N)",
    ("gyroscopic", (L, T), "mass", "e", False): "Coriolis lag-torsion coupling through the offsets",
    ("gyroscopic", (L, T), "rotary inertia", "", False): "Coriolis lag-torsion coupling of the rotary inertia",
    ("gyroscopic", (F, T), "mass", "e", False): "Coriolis flap-torsion coupling through the offsets",
    ("gyroscopic", (F, T), "rotary inertia", "", False): "gyroscopic coupling of flap slope and twist (rotary inertia)",
    ("centrifugal", (A, A), "mass", "", False): "spin softening, axial",
    ("centrifugal", (A, L), "mass", "e", False): "centrifugal extension-lag coupling through the offset of M from N",
    ("centrifugal", (A, F), "mass", "", False): "centrifugal extension-flap coupling by the precone",
    ("centrifugal", (A, F), "mass", "e", False): "centrifugal extension-flap coupling through the offset of M from N",
    ("centrifugal", (A, T), "mass", "e", False): "centrifugal extension-torsion coupling by the precone",
    ("centrifugal", (L, L), "mass", "", False): "spin softening, lag",
    ("centrifugal", (L, L), "mass", "e", False): "spin softening of the lag slope through the offsets",
    ("centrifugal", (L, L), "mass", "r_S", False): "spin softening of the lag slope through the shear-centre position",
    ("centrifugal", (L, L), "rotary inertia", "", False): "spin softening of the lag slope's rotary inertia (precone)",
    ("centrifugal", (L, F), "mass", "e", False): "centrifugal flap-lag coupling of the slopes through the offsets",
    ("centrifugal", (L, F), "mass", "r_S", False): "centrifugal flap-lag coupling through the shear-centre position",
    ("centrifugal", (L, F), "mass", "radius", False): "centrifugal flap-lag coupling by the precone (x e_MS)",
    ("centrifugal", (L, F), "rotary inertia", "", False): "centrifugal flap-lag coupling of the rotary inertia",
    ("centrifugal", (L, T), "mass", "e", False): "centrifugal lag-torsion coupling through the centre-of-gravity offset",
    ("centrifugal", (L, T), "mass", "r_S", False): "centrifugal lag-torsion coupling through the shear-centre position (precone)",
    ("centrifugal", (L, T), "mass", "radius", False): "centrifugal lag-torsion coupling (x e_MS)",
    ("centrifugal", (L, T), "rotary inertia", "", False): "centrifugal lag-torsion coupling of the rotary inertia (precone)",
    ("centrifugal", (F, F), "mass", "", False): "spin softening, flap (precone)",
    ("centrifugal", (F, F), "mass", "e", False): "spin softening of the flap slope through the offsets",
    ("centrifugal", (F, F), "mass", "r_S", False): "spin softening of the flap slope through the shear-centre position (precone)",
    ("centrifugal", (F, F), "mass", "radius", False): "centrifugal flap-slope term of the precone (x e_MS)",
    ("centrifugal", (F, F), "rotary inertia", "", False): "spin softening of the flap slope's rotary inertia",
    ("centrifugal", (F, T), "mass", "e", False): "centrifugal flap-torsion coupling through the centre-of-gravity offset",
    ("centrifugal", (F, T), "mass", "r_S", False): "centrifugal flap-torsion coupling through the shear-centre position (precone)",
    ("centrifugal", (F, T), "mass", "radius", False): "centrifugal flap-torsion coupling (x e_MS), the tension acting on the offset centre of gravity",
    ("centrifugal", (F, T), "rotary inertia", "", False): "centrifugal flap-torsion coupling of the rotary inertia (precone)",
    ("centrifugal", (T, T), "mass", "e", False): "propeller moment of the centre-of-gravity offset",
    ("centrifugal", (T, T), "mass", "r_S", False): "propeller moment of the offset about the pitch axis",
    ("centrifugal", (T, T), "mass", "radius", False): "propeller moment of the precone (x e_MS)",
    ("centrifugal", (T, T), "rotary inertia", "", False): "propeller moment",
    ("prestress", (A, L), "shear forces", "", False): "work of the lag shear on the axial strain",
    ("prestress", (A, F), "shear forces", "", False): "work of the flap shear on the axial strain",
    ("prestress", (L, L), "tension", "", False): "tension (centrifugal) stiffening of lag",
    ("prestress", (L, L), "shear forces", "e", False): "work of the lag shear through the neutral-axis offset",
    ("prestress", (L, F), "shear forces", "e", False): "work of the shear forces through the neutral-axis offset",
    ("prestress", (L, F), "torque", "", False): "flap-lag coupling by the torque",
    ("prestress", (L, T), "shear forces", "", False): "lag-torsion coupling by the flap shear",
    ("prestress", (L, T), "bending moments", "", False): "lag-torsion coupling by the flap bending moment",
    ("prestress", (F, F), "tension", "", False): "tension (centrifugal) stiffening of flap",
    ("prestress", (F, F), "shear forces", "e", False): "work of the flap shear through the neutral-axis offset",
    ("prestress", (F, T), "shear forces", "", False): "flap-torsion coupling by the lag shear",
    ("prestress", (F, T), "bending moments", "", False): "flap-torsion coupling by the lag bending moment",
    ("prestress", (A, T), "pretwist_moments", "", False):
        "extension-torsion coupling by the steady twist on the fibres it inclines",
    ("prestress", (L, T), "pretwist_moments", "", False):
        "lag-torsion coupling by the steady twist on the fibres it inclines",
    ("prestress", (L, T), "pretwist_moments", "e", False):
        "lag-torsion coupling by the steady twist through the neutral-axis offset",
    ("prestress", (F, T), "pretwist_moments", "", False):
        "flap-torsion coupling by the steady twist on the fibres it inclines",
    ("prestress", (F, T), "pretwist_moments", "e", False):
        "flap-torsion coupling by the steady twist through the neutral-axis offset",
    ("prestress", (T, T), "pretwist_moments", "", False):
        "trapeze term: the steady fibre strain (tension and curvatures) on the fibres a twist rate "
        "inclines, Gamma_x0 Ep2 = N k_A^2 for the tension alone",
    ("prestress", (T, T), "pretwist_moments", "r_S", False):
        "trapeze term of the steady curvatures at the shear-centre position",
    ("prestress", (T, T), "pretwist_moments", "", True):
        "trapeze term of the steady twist on the pre-twisted helix",
}


@dataclass(frozen=True)
class Term:
    energy: str
    coupling: tuple  # pair of field families
    constants: str  # constant family
    offset_class: str  # "", "e" (offsets from S), "r_S" or "radius"
    offsets: tuple  # names of OFFSET_GROUPS involved
    pretwist: bool
    expr: sp.Expr

    @property
    def name(self) -> str:
        key = (self.energy, self.coupling, self.constants, self.offset_class, self.pretwist)
        if key in TERM_NAMES:
            return TERM_NAMES[key]
        declared = declared_families().get(self.constants)
        parts = [f"{COUPLING_NAMES[self.coupling]} coupling" if self.coupling[0] != self.coupling[1]
                 else COUPLING_NAMES[self.coupling],
                 declared.description if declared else self.constants]
        if self.offsets:
            parts.append("through " + " and ".join(OFFSET_NAMES[o] for o in self.offsets))
        if self.pretwist:
            parts.append("pre-twist")
        return ", ".join(parts)


def _field_key(monomial):
    fields = [f for f in monomial.free_symbols if f in FAMILIES]
    powers = sp.Poly(monomial, *fields).monoms()[0] if fields else ()
    factors = [f for f, p in zip(fields, powers) for _ in range(p)]
    if len(factors) != 2:
        raise ValueError(f"energy monomial {monomial} is not quadratic in the fields")
    pair = tuple(sorted((FAMILIES[f] for f in factors), key=FAMILY_ORDER.index))
    return pair, sp.Mul(*factors)


def _term_key(rest):
    """(constant family, offset groups, pre-twist) of a monomial free of fields and trig."""
    symbols = rest.free_symbols
    families = {constant_family(s) for s in symbols - _NOT_CONSTANTS}
    family = families.pop() if len(families) == 1 else OTHER_TERMS
    offsets = tuple(name for name, group in OFFSET_GROUPS.items() if symbols & set(group))
    return family, offsets, kin.twist_rate in symbols


def _offset_class(groups) -> str:
    """The offsets a term is collected under: the radius, the shear-centre position, the
    offsets from S, or none."""
    for name, label in (("radius", "radius"), ("r_S", "r_S"), ("e_NS", "e"), ("e_MS", "e")):
        if name in groups:
            return label
    return ""


def _simplest_coefficient(coefficient):
    reduced = sp.factor_terms(_reduce_polynomial(coefficient))
    return _shortest([reduced, sp.factor(reduced)])


@lru_cache(maxsize=None)
def energy_terms(energy: str) -> tuple:
    """The terms of an energy density in the offsets from S, in print order."""
    expr = in_offsets(_energy(energy), ENERGIES[energy][2], simplify=False)
    collected = defaultdict(lambda: defaultdict(lambda: sp.S.Zero))
    groups = defaultdict(set)
    for term in sp.Add.make_args(expr):
        fields = sp.Mul(*[f for f in sp.Mul.make_args(term) if f.free_symbols & set(FAMILIES)])
        pair, monomial = _field_key(fields)
        coefficient = sp.cancel(term / monomial)
        trigless = sp.Mul(*[f for f in sp.Mul.make_args(coefficient)
                            if not isinstance(f.as_base_exp()[0], (sp.cos, sp.sin))])
        family, offsets, pretwist = _term_key(trigless)
        key = (pair, family, _offset_class(offsets), pretwist)
        collected[key][monomial] += coefficient
        groups[key].update(offsets)
    order = family_order()
    classes = ["", "e", "r_S", "radius"]
    terms = []
    for key in sorted(collected, key=lambda k: (FAMILY_ORDER.index(k[0][0]), FAMILY_ORDER.index(k[0][1]),
                                                order.index(k[1]), classes.index(k[2]), k[3])):
        by_monomial = collected[key]
        monomials = sorted(by_monomial, key=sp.default_sort_key)
        expr = sp.Add(*[_simplest_coefficient(by_monomial[m]) * m for m in monomials])
        expr = _shortest([expr, sp.factor_terms(expr)])
        offsets = tuple(name for name in OFFSET_GROUPS if name in groups[key])
        terms.append(Term(energy, key[0], key[1], key[2], offsets, key[3], expr))
    return tuple(terms)


# ---------------------------------------------------------------------------------------------
# The centrifugal and pre-stress potential integrated by parts: the form of the classical
# rotating-beam equations.  Written out here as the document's claim (not derived); the tests
# integrate it by parts against the energies (tests/theory/test_integrated_potential.py).
ROTARY_PITCHED = sp.symbols("I_v I_vw I_w", real=True)


def pitched_rotary_inertias() -> dict:
    """{I_v, I_vw, I_w: definition}: the rotary inertias of the lag rotation, of the flap-lag
    pair and of the flap rotation of the pitched section, the coefficients of T_rot."""
    inertia_lag, inertia_flap = kin.mass_inertia_lag, kin.mass_inertia_flap
    product, theta = kin.mass_product_of_inertia, kin.pitch
    return {ROTARY_PITCHED[0]: inertia_flap * _S**2 + inertia_lag * _C**2 - product * sp.sin(2 * theta),
            ROTARY_PITCHED[1]: (inertia_lag - inertia_flap) * sp.sin(2 * theta) / 2
            + product * sp.cos(2 * theta),
            ROTARY_PITCHED[2]: inertia_flap * _C**2 + inertia_lag * _S**2 + product * sp.sin(2 * theta)}


# The integrated form's row of the trapeze terms: U_pre's own (they hold no cutting force, so
# integrate as they are), printed there and named here.
TRAPEZE_ROW = "trapeze terms of the steady strains e0 = H^-1 sigma0"


def integrated_potential() -> tuple:
    """((name, density), ...): U_prestress - T_centrifugal of an Euler-Bernoulli blade without
    precone, integrated by parts along the span with the cutting forces in equilibrium, term by
    term as the classical rotating-beam equations carry it (per Omega^2; kin.dv, kin.ddv are v',
    v'' and kin.dw, kin.ddw are w', w''; pitched offsets from S)."""
    u, du, v, dv, ddv = kin.u, kin.du, kin.v, kin.dv, kin.ddv
    w, dw, ddw, phi = kin.w, kin.dw, kin.ddw, kin.phi
    m, x = kin.mass_per_length, energies.radius
    y_NS, z_NS = NS_PITCHED
    y_MS, z_MS = MS_PITCHED
    y_S, _ = S_PITCHED
    inertia_v, inertia_vw, inertia_w = ROTARY_PITCHED
    return (
        ("tension stiffening and spin softening", N_x * (dv**2 + dw**2) / 2 - m * (u**2 + v**2) / 2),
        ("torque of the centrifugal force on the offset centre of gravity",
         m * phi * (x * (y_MS * dw - z_MS * dv) + z_MS * v)),
        ("the steady bending moments on the curvature, turned by the twist", phi * (M_y * ddv + M_z * ddw)),
        ("extension-bending: the axial motion of N, the mass at M and the shears",
         m * u * ((y_MS - y_NS) * dv + (z_MS - z_NS) * dw) - du * (Q_y * dv + Q_z * dw)),
        ("flap-lag coupling by the torque and by the shears through N",
         M_x * (ddv * dw - dv * ddw) / 2 - Q_y * z_NS * dv * ddw - Q_z * y_NS * ddv * dw),
        ("centrifugal terms of the slopes through the offsets",
         m * ((y_MS - y_NS) * (y_NS + y_S) * dv**2 - (z_MS - z_NS)**2 * dw**2) / 2
         + m * (z_MS * (y_MS + y_S) / 2 - (y_MS - y_NS) * (z_MS - z_NS)) * dv * dw),
        ("centrifugal terms of the rotary inertia of the slopes", -(inertia_w * dw**2 + inertia_vw * dv * dw) / 2),
        ("propeller moment", phi**2 * (inertia_v - inertia_w + m * (y_MS * (y_MS + y_S) - z_MS**2)) / 2),
        (TRAPEZE_ROW, energies.trapeze_density()),
    )


_EULER_BERNOULLI_NAMES = {kin.du: "u'", kin.dv: "v'", kin.ddv: "v''", kin.dw: "w'", kin.ddw: "w''"}


def _integrated_section() -> str:
    """The integrated form of the potential and the split of its offset couplings between T_cf
    and U_pre."""
    names = {**_LATEX_NAMES, **_EULER_BERNOULLI_NAMES,
             **{s: f"I_{{{s.name[2:]}}}" for s in ROTARY_PITCHED}}
    def latex(expr):
        return sp.latex(expr, symbol_names=names)
    lines = [
        "### The potential integrated by parts: the classical form\n",
        "T_cf and U_pre are printed above as the derivation gives them: T_cf is the centrifugal "
        "field acting on the displaced section, U_pre the work of the steady cutting forces on "
        "the second-order strains. Neither alone is the form of the classical rotating-beam "
        "equations, whose offset couplings are split between the two. Integrated by parts "
        "along the span, with the cutting forces in equilibrium with the centrifugal load "
        "(F' + f = 0, M' + e_1 x F + m_S = 0, f and m_S below), the potential "
        "Omega^2 (U_pre - T_cf) of an Euler-Bernoulli blade (v' = vartheta_z, w' = vartheta_y) "
        "without precone is Omega^2 times the sum of the terms below, up to boundary terms that "
        "vanish at a clamped root and a free tip without tip body (the tests integrate this "
        "form by parts against the energies):\n",
    ]
    lines += [f"- {name}: $U_{{trapeze}}$, those of U_pre above, as they are" if name == TRAPEZE_ROW
              else f"- {name}: ${latex(expr)}$" for name, expr in integrated_potential()]
    definitions = ", ".join(f"${latex(s)} = {latex(d)}$" for s, d in pitched_rotary_inertias().items())
    lines += [
        "",
        f"with the rotary inertias of the pitched section (the coefficients of T_rot) {definitions}.\n",
        "The split of the centre-of-gravity coupling. The torque "
        "m x (y_MS w' - z_MS v') phi is the classical one: the centrifugal force m Omega^2 x acts "
        "at the offset of M from S, and the slopes tilt the axis it acts about. T_cf carries "
        "half of it (its terms marked x e_MS) and all of m z_MS v phi, the in-plane centrifugal "
        "force of the lag displacement acting at the flap offset. The other half is in U_pre: "
        "the in-plane component of the centrifugal load on the offset mass, f_y = m (y_S + y_MS), "
        "makes the lag shear Q_y and the lag moment M_z, and the moment load m_S,y = m x z_MS, "
        "m_S,z = -m x y_MS makes M_y and M_z vary; the terms "
        "Q_y phi w'/2 - Q_z phi v'/2 + M_y (v'' phi - phi' v')/2 + M_z (w'' phi - phi' w')/2 of "
        "U_pre integrate by parts, with M_y' = Q_z - m_S,y and M_z' = -Q_y - m_S,z, into "
        "phi (M_y v'' + M_z w'') - phi (m_S,y v' + m_S,z w')/2. The classical torque is the sum "
        "of a centrifugal and a pre-stress part: neither energy alone gives it.\n",
        "The neutral and shear-centre offsets. The axial displacement is that of N, so the axial "
        "inertia and the centrifugal force act through the offset of M from N "
        "(y_MS - y_NS, z_MS - z_NS); without precone the bending-torsion couplings carry no "
        "offset of N, and the shear-centre position enters them only through the cutting "
        "forces (f_y, hence Q_y and M_z, hold y_S + y_MS, the lag position of M from the pitch "
        "axis). With a precone, T_cf and U_pre above carry further terms in sin beta; the "
        "kernels derive them with the rest.\n",
    ]
    return "\n".join(lines) + "\n"


def reassembled(energy: str) -> sp.Expr:
    """The sum of the printed terms in the section constants of symblade.theory.kinematics."""
    return sp.expand(sp.Add(*[t.expr for t in energy_terms(energy)]).xreplace(DEFINITIONS))


def trig_zero(expr) -> bool:
    """Whether a polynomial in the sines and cosines of the angles vanishes identically."""
    poly = sp.expand(sp.expand_trig(sp.expand(expr)).xreplace(_TO_TRIG_SYMBOLS))
    return sp.reduced(poly, _IDENTITIES, *_ORDERS[0], order="lex")[1] == 0


# ---------------------------------------------------------------------------------------------
# Printing.
def _latex(expr) -> str:
    return sp.latex(expr, symbol_names=_LATEX_NAMES)


_STEADY_STRAIN_NAMES = (r"\Gamma_{x0}", r"\gamma_{\eta 0}", r"\gamma_{\zeta 0}", r"\kappa_{x0}",
                        r"\kappa_{\eta 0}", r"\kappa_{\zeta 0}")
_LATEX_NAMES = {**dict(zip(energies.steady_strain_symbols, _STEADY_STRAIN_NAMES)),
                **{e: f"{name}^{{({k})}}" for k, point in enumerate(steady_strain_at_points)
                   for e, name in zip(point, _STEADY_STRAIN_NAMES)},
                kin.pitch: r"\theta", kin.precone: r"\beta", kin.twist_rate: "k",
                energies.radius: "x", kin.mass_per_length: "m",
                kin.mass_inertia_lag: r"I_{m,lag}", kin.mass_inertia_flap: r"I_{m,flap}",
                kin.mass_product_of_inertia: r"I_{m,\eta\zeta}",
                classic.EI_lag: r"EI_{lag}", classic.EI_flap: r"EI_{flap}", N_x: "N_x",
                interp.length: "L", radius_start: "x_0", interp.xi: r"\xi",
                **{f: f"{f.name.split('_', 1)[1][0]}_{{b,{f.name.split('_', 2)[2]}}}"
                   for f in (*outboard_force, *outboard_moment)}}
_PRIMES = {kin.u: ("u", 0), kin.du: ("u", 1), kin.v: ("v", 0), kin.dv: (r"\vartheta_z", 0),
           kin.ddv: (r"\vartheta_z", 1), kin.w: ("w", 0), kin.dw: (r"\vartheta_y", 0),
           kin.ddw: (r"\vartheta_y", 1), kin.phi: (r"\phi", 0), kin.dphi: (r"\phi", 1),
           kin.gamma_y: (r"\gamma_y", 0), kin.dgamma_y: (r"\gamma_y", 1),
           kin.gamma_z: (r"\gamma_z", 0), kin.dgamma_z: (r"\gamma_z", 1)}
for _f, _r in zip(kin.FIELDS, kin.FIELD_RATES):
    _base, _n = _PRIMES[_f]
    _LATEX_NAMES[_f] = _base + "'" * _n
    _LATEX_NAMES[_r] = r"\dot{" + _base + "}" + "'" * _n
for _name, _symbols in (("NS", NS_SECTION), ("MS", MS_SECTION)):
    _LATEX_NAMES[_symbols[0]] = rf"\eta_{{{_name}}}"
    _LATEX_NAMES[_symbols[1]] = rf"\zeta_{{{_name}}}"
for _name, _symbols in (("NS", NS_PITCHED), ("MS", MS_PITCHED), ("S", S_PITCHED)):
    _LATEX_NAMES[_symbols[0]] = f"y_{{{_name}}}"
    _LATEX_NAMES[_symbols[1]] = f"z_{{{_name}}}"
for _s, _l in zip(classic.stiffness_third_moments, ("eee", "eez", "ezz", "zzz")):
    _LATEX_NAMES[_s] = rf"E_{{3,{_l}}}"
for _s, _l in zip(classic.stiffness_fourth_moments, ("eeee", "eeez", "eezz", "ezzz", "zzzz")):
    _LATEX_NAMES[_s] = rf"E_{{4,{_l}}}"


def _eq(lhs: str, expr) -> str:
    return f"$$ {lhs} = {_latex(expr)} $$\n"


def _vector(expr_list) -> str:
    return r"\left(" + r",\ ".join(_latex(e) for e in expr_list) + r"\right)"


def _energy_section(energy: str, title: str) -> str:
    _, symbol, frame = ENERGIES[energy]
    offsets = ("section-frame offsets " + r"$\eta, \zeta$" if frame == "section"
               else "pitched offsets $y, z$")
    lines = [f"### {title}\n", f"${symbol}$ as the sum of the terms below ({offsets}).\n"]
    coupling = None
    for term in energy_terms(energy):
        if term.coupling != coupling:
            coupling = term.coupling
            lines.append(f"\n**{COUPLING_NAMES[coupling]}**\n")
        lines.append(f"- {term.name} [{term.constants}]: ${_latex(term.expr)}$")
    return "\n".join(lines) + "\n"


MATRIX_OF_ENERGY = {"strain": "Ks", "centrifugal": "Kf", "prestress": "Kg", "gyroscopic": "Dg",
                    "mass": "Ms", "rotary": "Mr"}


def classic_strain_energy() -> sp.Expr:
    """The strain energy of a classic section: the general one with the 6x6 stiffness and the
    pre-twist moments of symblade.theory.classic."""
    return sp.expand(energies.strain_energy().xreplace(classic.kernel_constants()))


@lru_cache(maxsize=None)
def _energy(energy: str) -> sp.Expr:
    return ENERGIES[energy][0]()


# the pre-twist terms: the twist rate and the E-weighted third and fourth moments
TWIST_CONSTANTS = (kin.twist_rate, *classic.stiffness_third_moments, *classic.stiffness_fourth_moments)


def _constant_table() -> str:
    """Which blocks of each element matrix each element parameter enters.

    A monomial of an energy density that multiplies fields of families A and B fills the (A, B)
    block of the energy's matrix; the station's cutting forces and radius are replaced by the
    element parameters they depend on (element_cutting_forces, radius = radius_start + xi L).
    """
    from .element import ELEMENT_PARAMETERS
    short = {"axial": "u", "lag": "v", "flap": "w", "torsion": r"\phi"}
    station = {energies.radius: {radius_start, interp.length}}
    for symbol, component in zip([*energies.cutting_force, *energies.cutting_moment], element_cutting_forces()):
        station[symbol] = component.free_symbols - {interp.xi}
    entries = defaultdict(lambda: defaultdict(set))
    for energy, name in MATRIX_OF_ENERGY.items():
        for term in sp.Add.make_args(_energy(energy)):
            fields = sp.Mul(*[f for f in sp.Mul.make_args(term) if f.free_symbols & set(FAMILIES)])
            block = _field_key(fields)[0]
            parameters = set()
            if kin.twist_rate in term.free_symbols:
                # pre-twist terms: station kernels only (a uniform element has no twist rate)
                for s in term.free_symbols & set(TWIST_CONSTANTS):
                    entries[s][name].add(block)
                continue
            for s in term.free_symbols - set(FAMILIES):
                parameters |= station.get(s, {s})
            for s in parameters:
                entries[s][name].add(block)
    rows = ["| parameter | " + " | ".join(MATRIX_NAMES) + " |",
            "|---" * (len(MATRIX_NAMES) + 1) + "|"]
    parameters = [p for p in dict.fromkeys((*ELEMENT_PARAMETERS, *TWIST_CONSTANTS)) if p in entries]
    for p in parameters:
        cells = []
        for name in MATRIX_NAMES:
            blocks = sorted(entries[p][name], key=lambda k: (FAMILY_ORDER.index(k[0]), FAMILY_ORDER.index(k[1])))
            cells.append(" ".join(f"${short[a]}{short[b]}$" for a, b in blocks))
        rows.append(f"| ${_latex(p)}$ | " + " | ".join(cells) + " |")
    return "\n".join(rows) + "\n"


def _definitions_table() -> str:
    rows = ["| symbol | definition | meaning |", "|---|---|---|"]
    meanings = {NS_SECTION[0]: "N - S along the section axes", MS_SECTION[0]: "M - S along the section axes",
                NS_PITCHED[0]: "N - S along the blade axes (lag, flap)",
                MS_PITCHED[0]: "M - S along the blade axes", S_PITCHED[0]: "S - B along the blade axes"}
    symbols = list(DEFINITIONS)
    for first, second in zip(symbols[::2], symbols[1::2]):
        rows.append(f"| ${_latex(first)}, {_latex(second)}$ | ${_latex(DEFINITIONS[first])}$, "
                    f"${_latex(DEFINITIONS[second])}$ | {meanings[first]} |")
    return "\n".join(rows) + "\n"


def _vector_eq(lhs: str, components, frame="pitched") -> str:
    return f"$$ {lhs} = {_vector([in_offsets(c, frame) for c in components])} $$\n"


MODELLING_CHOICES = """\
## Modelling choices

What the energies above take as given, and where another model would differ:

- **Rayleigh beam by default.** T_rot, the rotary inertia of the bending rotations (matrix
  Mr), is in; `rotary_inertia=False` leaves it out (the Euler-Bernoulli beams of BModes and
  ElastoDyn), while the rotary inertia's centrifugal and Coriolis terms in T_cf and T_gyro stay.
  Rigid in shear (GA None) the beam is Euler-Bernoulli; with GA_lag, GA_flap the shear strains
  are degrees of freedom (Timoshenko).
- **The tension on a shear-flexible section.** U_pre's tension term N_x vartheta (vartheta/2 +
  gamma) = N_x (v'^2 - gamma^2)/2 (per direction) is the work of the tension on the axial
  strain of the rotated rigid section, Gamma_2. Formulations that put the tension on the slope
  of the axis (N_x v'^2/2) or on the section rotation (N_x vartheta^2/2) differ from it by terms
  in N_x gamma^2, which vanish in the Euler-Bernoulli limit.
- **Helical fibres and the trapeze term.** A fibre at p from S of the pre-twisted section is
  stretched by k phi' |p|^2 + |p|^2 phi'^2/2 (beam_energies (B2), first order in the helix's
  inclination k |p|; the helical shape of offset S and N lines is left out). Its quadratic
  part is U_pretwist, its cubic part about the steady strains e0 the trapeze terms (for the
  tension alone Gamma_x0 Ep2 phi'^2/2 = N k_A^2 phi'^2/2; the steady twist and curvatures
  add theirs): the deformed-state paths take them about their steady state, U_pre about
  the straight reference's steady strains (H e0 = sigma0, H the strain energy's Hessian
  there), first order in the load (B4). Kept: first order in the helix's inclination.
- **Rigid section in its plane, St Venant torsion.** No in-plane deformation of the section,
  no warping stiffness (no E C_w phi''^2/2 term, C_w the warping constant).
- **Linearised about the pre-stressed undeformed blade.** The cutting forces are those of the
  undeformed rotating cantilever (statically determinate), integrated exactly along each
  element rather than held at the element's midpoint value; the modes about the deflected
  blade use the geometrically exact beam (theory-matrices.md; `equilibrium="deformed"`).
- **Interpolation of the linear element.** Hermite cubics for the bending displacements of S
  (the Euler-Bernoulli constraint at S), linear axial displacement of N and twist about S with
  hierarchical bubbles up to the element order, exact integration.
- **The geometrically exact element.** Three nodes, quadratic interpolation of positions and
  Gibbs rotation parameters (total Lagrangian), the strain energy integrated by the reduced
  two-point Gauss rule (no shear locking, no spurious zero-energy mode) and the inertia by the
  three-point rule; not exactly objective for large rotations within an element.
"""

PUBLISHED_FORMULATIONS = """\
## Published formulations: what is and is not checked

Hodges, D. H. and Dowell, E. H., *Nonlinear equations of motion for the elastic bending and
torsion of twisted nonuniform rotor blades*, NASA TN D-7818, 1974, is the classical derivation
of the flap, lag and torsion equations of a rotating blade with tension-axis and mass-centre
offsets from the elastic axis (bibliographic data as in the reference list of
https://mej.aut.ac.ir/article_5387.html, reference 4). No copy of the report's text, and no
reproduction of its equations with their numbers, was found among the searched public
documentation, web pages, code and issue threads, so no term here is claimed to agree with an
equation of the report.

**Not verified against the report** (a reviewer with the report can check these): the
counterparts by physical content of the bending stiffness rotated with the pitch, the St Venant
torsion, the tension stiffening N_x (v'^2 + w'^2)/2, the tension-axis offset couplings (here
the shear and moment terms through e_NS), the propeller moment, the mass-centre offset couplings
(here the torque m x (y_MS w' - z_MS v') phi above) and the Coriolis coupling of extension and
lag; the report's axial variable and its elimination through the tension differ from the
axial displacement of N here, so the extension terms would not correspond one to one.

What is checked instead, against answers derived independently in the tests: the integrated
form above against the energies (tests/theory/test_integrated_potential.py), the tension
stiffening and the propeller moment against closed forms (tests/test_rotational_stiffening.py),
the first-order terms of the potential vanishing with the cutting forces in equilibrium, and
the offset-coupled blades of the paper's tables (docs/validation.md).
"""


def _main_document(theory_hash: str) -> str:
    g = [_latex(f) for f in kin.FIELDS]
    gamma1, gamma2, kappa1, kappa2 = kin.beam_strains()
    parts = [
        "# Theory: the offset-coupled rotating beam element\n",
        f"Printed from the SymPy objects of `symblade/theory` by `symblade generate` "
        f"(theory hash `{theory_hash}`); do not edit by hand.  The full energy-density and element "
        "matrices are in [theory-matrices.md](theory-matrices.md).\n",
        "## Conventions\n",
        "Rotating frame: x radial, y lag (rotor plane), z flap; Omega about +z. With a precone "
        "beta the blade frame's x runs along the coned blade axis and Omega points along "
        "(sin beta, 0, cos beta) in it. Section frame (eta, zeta) = (y, z) at zero pitch; the pitch "
        "theta (radians inside, degrees at the interface) rotates the section: "
        "y = eta cos theta - zeta sin theta, z = eta sin theta + zeta cos theta. The centre of "
        "gravity M, neutral axis N and shear centre S are given from the pitch axis B in the "
        "section frame; the energies are printed in their offsets from S:\n",
        _definitions_table(),
        "Section constants: m mass per length, I_m,lag and I_m,flap the mass moments about M "
        "(int rho eta^2, int rho zeta^2) and I_m,eta zeta = int rho eta zeta their product, "
        "EA, EI_lag = int E eta^2 and EI_flap = int E zeta^2 "
        "about N, GJ; for the pre-twisted section (twist rate k = d theta/dx) the E-weighted "
        "third and fourth moments E_3,.. and E_4,.. about N (e: eta, z: zeta). N_x, Q_y, Q_z are "
        "the steady cutting forces (per Omega^2) and M_x, M_y, M_z the moments about S "
        "(torsion, flap, lag).\n",
        "## Kinematics\n",
        "Fields at a span station (u: axial displacement of N; v, w: lag and flap displacement "
        "of S; vartheta_z, vartheta_y: the section's lag and flap rotations; phi: twist about "
        "S; gamma_y, gamma_z: the transverse shear strains, so that v' = vartheta_z + gamma_y "
        "and w' = vartheta_y + gamma_z; a prime is d/dx, a dot d/dt).  Rigid in shear the "
        "strains vanish and the rotations are the slopes (Euler-Bernoulli):\n",
        f"$$ g = ({', '.join(g)}) $$\n",
        f"Small rotation of the section: "
        f"$\\theta = {_vector(kin.rotation_vector())}$.  A section point r moves by "
        "$d_1 = U_S + \\theta \\times (r - r_S)$ and, to second order, "
        "$d_2 = \\tfrac12 \\theta \\times (\\theta \\times (r - r_S))$, with "
        "$U_S = (u + (\\theta \\times (r_S - r_N))_x, v, w)$.\n",
        "Strains of the rigid section: "
        r"$\Gamma = R^T(e_1 + U_S') - e_1$, $[\kappa\times] = R^T R'$, $R = \exp[\theta\times]$ "
        "to second order:\n",
        _vector_eq(r"\Gamma_1", gamma1), _vector_eq(r"\Gamma_2", gamma2),
        _vector_eq(r"\kappa_1", kappa1), _vector_eq(r"\kappa_2", kappa2),
        "## Energy densities (per unit span)\n",
        "Lagrangian density: T_mass + T_rot + Omega T_gyro + Omega^2 T_cf - U_strain - Omega^2 U_pre, "
        "which gives (Ks - Omega^2 Kf + Omega^2 Kg) q + 2 Omega Dg q' + (Ms + Mr) q'' = 0. Each energy "
        "is listed term by term, grouped by the pair of fields it couples (bold) and, within a "
        "coupling, by the section constant it carries [in brackets] and by the offsets it "
        "involves; the terms sum exactly to the energies of `symblade.theory.energies` "
        "(checked by the tests).\n",
        _general_section(),
        _energy_section("strain", "Strain energy U_strain of a classic section"),
        "The fibre strain is the linear axial strain u' - y dv' - z dw' about N plus, for the "
        "pre-twisted section, k phi' |p|^2 with p the fibre's position from S (the helix "
        "term): without pre-twist the offsets do not enter the strain energy, since u is the "
        "displacement of N.\n",
        _energy_section("mass", "Kinetic energy T_mass (translational and torsional inertia)"),
        _energy_section("rotary", "Kinetic energy T_rot (rotary inertia of the bending "
                        "rotations, the matrix Mr)"),
        _energy_section("gyroscopic", "Coriolis term T_gyro / Omega"),
        _energy_section("centrifugal", "Centrifugal term T_cf / Omega^2"),
        "T_cf = 1/2 int rho (|P d_1|^2 + 2 P X . P d_2) dA, P the projection normal to the rotor "
        "axis and X = x e_1 + r the position of the section point: the second-order part of the "
        "declared centrifugal potential -1/2 Omega^2 int rho |P X|^2 dA (beam_energies (B3)).\n",
        _energy_section("prestress", "Pre-stress work U_pre / Omega^2"),
        "U_pre = F . Gamma_2 + M_S . kappa_2: the work sigma_0 . e_2 of the steady cutting forces "
        "on the second-order part of the declared strains, the cutting forces in equilibrium "
        "with the first variation of the same potential (the load f, m_S); plus the trapeze "
        "terms (B4): the Hessian of the declared strain energy about the steady strains e0, "
        "printed in e0's components Gamma_x0, gamma_eta0, gamma_zeta0, kappa_x0, kappa_eta0, "
        "kappa_zeta0, where H e0 = sigma0 (sigma0 = (F, M_B) at B; H the strain energy's "
        "Hessian at the straight reference, generated/steady_strain.py), so that 1/2 e_1^T H "
        "e_1 + sigma_0 . e_2 + 1/2 e_1^T (d^3U e_0) e_1 is U_strain, this work and the "
        "trapeze terms. The kernels take e0 per station (a uniform element: at xi = k/3, "
        "k = 0 ... 3, e0 being cubic there).\n",
        _integrated_section(),
        "The centrifugal load, the steady cutting forces it gives, the tip body's energies and "
        "the geometrically exact beam (curved axes, deformed states): "
        "[theory-matrices.md](theory-matrices.md).\n",
        "## Element integration\n",
        "Bending (v, w of S): Hermite cubics; axial displacement of N and twist about S: linear "
        "hat functions plus hierarchical Lobatto bubbles up to the element order. With g = B(xi) q "
        "each element matrix is L int_0^1 B^T D(xi) B dxi, integrated exactly: the density "
        "matrices D = d^2(energy)/dg^2 are polynomials in xi through the radius and the cutting "
        "forces (a uniform element has a constant pitch, so the twist-rate terms enter through "
        "the station kernels only). Degrees of freedom of the linear element: "
        + ", ".join(f"`{n}`" for n in element_dof_names(1)) + ". The blocks of the element "
        "matrices that each element parameter enters are tabulated in "
        "[theory-matrices.md](theory-matrices.md).\n",
        _aerodynamics_section(),
        MODELLING_CHOICES,
        PUBLISHED_FORMULATIONS,
    ]
    return "\n".join(parts)


def _geometrically_exact_beam() -> str:
    """The geometrically exact beam of symblade.theory.statics: its strains about an initially
    curved and twisted reference, printed from the SymPy objects, and why it carries curved
    axes and deformed states."""
    from . import statics

    lines = [
        "## The geometrically exact beam: curved axes, deformed states\n",
        "Statics, modes about a deformed state and blades with a curved axis "
        "(`symblade.ReferenceAxis`) use a Simo-Reissner beam (symblade.theory.statics, "
        "deformed_inertia, deformed_tip): position x of B, rotation R(c) (Gibbs vector c) of "
        "the section from its undeformed frame $\\Lambda_0$, strains (S1) with the undeformed "
        "tangent $t_0$:\n",
        "$$ \\Gamma = \\Lambda_0^T (R^T x' - t_0), \\quad \\kappa = \\Lambda_0^T "
        f"\\mathrm{{axial}}(R^T R') = \\Lambda_0^T {_latex(statics.material_curvature())} $$\n",
        "Since $\\mathrm{axial}(\\Lambda^T \\Lambda') = \\Lambda_0^T \\mathrm{axial}(R^T R') + "
        "\\mathrm{axial}(\\Lambda_0^T \\Lambda_0')$ for $\\Lambda = R \\Lambda_0$, the reference "
        "curvature (pre-bend, sweep, twist) drops out exactly: the kernels take $\\Lambda_0$ "
        "and $t_0$ per integration point as constants, and the straight blade is "
        "$\\Lambda_0 = Q_p$, $t_0 = e_1$. Why this rather than straight co-rotational "
        "elements: one potential, derived once, gives the statics' residual and tangent, the "
        "modes about a deformed state and the curved reference; the quadratic element follows "
        "the curve to third order where straight elements kink at every node. The price: "
        "total-Lagrangian rotation parameters are not exactly objective for large rotations "
        "within an element, an error that vanishes with the mesh (Crisfield, M. A. and "
        "Jelenic, G., *Objectivity of strain measures in the geometrically exact "
        "three-dimensional beam theory and its finite-element implementation*, 1999: the usual "
        "interpolations of these strain measures are not invariant to rigid-body rotations; "
        "a copy at https://fdocuments.in/document/objectivity-of-strain-measures-in-the-"
        "geometrically-objectivity-of-strain-measures.html).\n",
        "**One declaration for both beams.** The strain energy $\\tfrac12 e^T C e$ and every term "
        "added to it are written once, as functions of a station of this beam (displacement "
        "$x - x_0$ of B, rotation R, strains e, stiffness C: symblade.theory.beam_energies). "
        "The statics and the modes about a deformed state take them as written; the linear "
        "element takes their second-order part about the straight, pitched reference "
        "($R = \\exp(\\theta\\times)$ to second order; the Gibbs vector is "
        "$c = \\theta + O(\\theta^3)$). The kinetic energy "
        "$\\tfrac12\\int\\rho|X_t+\\Omega n\\times X|^2$ is declared there too: the linear "
        "element's Ms, Mr, Dg, Kf are its second-order parts, the deformed modes' inertia its "
        "rate derivatives. The centrifugal potential (B3) is one declaration: the statics' (S4), "
        "the linear element's T_cf (second order), its load f, m_S (first variation) and, "
        "through the cutting forces, U_pre. The helical fibres' energy is declared there too "
        "(B2): its second-order part is $U_{pretwist}$, its cubic part, the trapeze terms, is in "
        "the deformed-state paths and, about the steady strains of $H e_0 = \\sigma_0$ ($H$ the "
        "declared strain energy's Hessian at the straight reference), in $U_{pre}$ (B4).\n",
    ]
    return "\n".join(lines) + "\n"


def _aerodynamics_section() -> str:
    """The aerodynamic work, the quasi-steady loads and the finite-state wake, the loads printed
    from their declaration (symblade.theory.aerodynamics)."""
    from . import aerodynamics as aero

    chordwise, normal = sp.symbols("W_c W_n", real=True)
    lift, drag, moment = aero.SECTION_POLAR
    t, k = sp.Symbol(r"\mathbf{t}"), sp.Symbol(r"\mathbf{k}")
    rate, mid, pitch_rate, pitch_acceleration = sp.symbols(
        r"\dot{W}_{n\,Q} W_{c\,Q} \dot{\alpha} \ddot{\alpha}", real=True)
    force_c, moment_c = aero.circulatory_loads(chordwise, normal, t, k, lift, drag, moment)
    force_n, moment_n = aero.non_circulatory_loads(rate, mid, pitch_rate, pitch_acceleration, k)
    names = {aero.air_density: r"\rho", aero.chord: "c", lift: "c_l", drag: "c_d", moment: "c_m"}

    def law(lhs, expr):
        return f"$$ {lhs} = {sp.latex(expr, symbol_names=names)} $$\n"

    (a1, b1), (a2, b2) = (map(float, pole) for pole in aero.WAGNER_JONES)
    lines = [
        "## Aerodynamic loads: strip theory and the finite-state wake\n",
        "Each section carries a thin airfoil of chord c, its aerodynamic centre A at "
        "(eta_A, zeta_A) from B; t, k are its chord's (toward the leading edge) and normal's "
        "directions, e_1 the span's. The air's velocity relative to a section point X moving "
        "at X' in the rotating frame (A2), (M1): "
        "$W = (V + w) a + u_t e_t - U e_2 - \\Omega a \\times X - X'$ (a the rotor axis, V "
        "the axial flow, w and u_t the held induced velocities, U a fixed wing's freestream). "
        "Circulatory loads, quasi-steady thin-airfoil theory, from its in-plane components "
        "W_c = W . t, W_n = W . k at the three-quarter chord T (angle of attack "
        "alpha = atan2(W_n, -W_c)): the force at A and the nose-up moment about A (A4), (A5),\n",
        law(r"F_c", force_c), law(r"M_c", moment_c),
        "and the apparent mass of the air (Theodorsen 1935) at the mid-chord Q (A6), (A7), "
        "with alpha' = (Omega a + omega) . e_1 the chord's rate of pitch:\n",
        law(r"F_n", force_n), law(r"M_n", moment_n),
        "Their virtual work on a variation of the fields (A8), "
        "$\\delta W = F_c \\cdot \\delta X(A) + F_n \\cdot \\delta X(Q) + (M_c + M_n)\\, e_1 "
        "\\cdot \\delta\\theta$, gives the generalised forces; their first-order part about the "
        "state, $Q = -(K_a q + D_a \\dot q + M_a \\ddot q)$, holds the aerodynamic stiffness, "
        "damping and apparent mass (not symmetric; circulatory and non-circulatory apart).\n",
        "**One declaration for both paths.** The laws take the general section's kinematics "
        "(position, velocity and acceleration of B, the chord frame, its angular velocity and "
        "acceleration: `section_quantities`). The loads about a deformed steady state are "
        "these expressions as they stand (a generated kernel, differentiated by complex steps); "
        "the undeformed blade's matrices are the same expressions with the undeformed "
        "kinematics substituted ($x_B = x e_1 + d_1 + d_2$ at B, $t = R t_0$, "
        "$\\omega = \\dot\\theta$) and linearised.\n",
        "**The finite-state wake.** Wagner's indicial lift, in Jones' two-pole approximation "
        f"$\\phi(s) = 1 - {a1} e^{{-{b1} s}} - {a2} e^{{-{b2} s}}$ (s = 2 U t / c, half "
        "chords travelled), lags the circulatory lift's change with the angle of attack: by "
        "Duhamel's integral the effective angle is "
        "$\\alpha_e(s) = \\phi(0)\\alpha(s) + \\int_0^s \\phi'(s - \\sigma)\\alpha(\\sigma)\\,"
        "d\\sigma$, and each exponential of $\\phi'$ is a state "
        "$z_k = \\tfrac{c}{2U}\\int_0^s e^{-\\beta_k (s - \\sigma)}\\alpha\\,d\\sigma$, so "
        "(A9), (A10)\n",
        "$$ \\alpha_e = (1 - A_1 - A_2)\\,\\alpha + \\frac{2U}{c}\\sum_k A_k \\beta_k z_k, "
        "\\qquad \\dot z_k = -\\beta_k \\frac{2U}{c} z_k + \\alpha $$\n",
        "per loaded station (U the steady |W| at T). Harmonically, "
        "$\\alpha_e / \\alpha = 1 - \\sum_k A_k\\, i\\kappa / (i\\kappa + \\beta_k)$ "
        "(reduced frequency kappa = omega c / 2U), Jones' approximation of Theodorsen's C. "
        "The states' equations are first order with constant coefficients, so the structure "
        "and the states together obey $\\dot x = A x$: the eigenproblem stays linear in the "
        "eigenvalue, where C(kappa) would make the matrices depend on it (a p-k iteration). "
        "The BEM steady state, the deformed-state path, the sign conventions and the "
        "validation: [aerodynamics.md](aerodynamics.md).\n",
    ]
    return "\n".join(lines) + "\n"


def _general_section() -> str:
    """The 6x6 strain energy, its strains, and the classic section's 6x6 (classic.py)."""
    from . import parameters

    strains = kin.section_strains()
    lines = ["### The general section\n",
             "The strain energy is $U = \\tfrac12 e^T C e + U_{pretwist}$ with C the 6x6 section "
             "stiffness at the pitch axis B in the unpitched section frame (21 constants C11 .. "
             "C66; a `symblade.MatrixSection` gives them) and e the strains of B, rotated into "
             "the section frame (first order, pitched offsets from S):\n"]
    for name, strain in zip(parameters.STRAINS, strains):
        lines.append(f"- {name.replace('_', ' ')}: ${_latex(in_offsets(strain, 'pitched'))}$")
    lines += ["", "A classic section is one way to fill C (symblade.theory.classic: the Hessian "
              "of 1/2 int E eps^2 dA + 1/2 GJ kappa_x^2 + 1/2 GA_lag gamma_eta(S)^2 + 1/2 "
              "GA_flap gamma_zeta(S)^2 in the strains of B, section-frame offsets of N and S "
              "from B).  Its nonzero entries:\n"]
    mapping = classic.kernel_constants()
    for name, symbol in zip(parameters.STIFFNESS_MATRIX_ENTRIES,
                            parameters.symbol("stiffness_matrix")):
        value = mapping[symbol]
        if value != 0:
            lines.append(f"- {name}: ${_latex(sp.factor(value))}$")
    lines += ["", "Rigid in shear (GA None) the shear strains are no degrees of freedom and the "
              "GA entries are not used.  The pre-twist moments Ep2 .. Ep4 of U_pretwist are "
              "the E-weighted integrals of |p|^2 and |p|^4 about S (p the fibre's offset from "
              "S); a matrix section has none.  The classic strain energy below is the general "
              "one with this C.\n"]
    return "\n".join(lines) + "\n"


def _cutting_force_collected(component):
    """A cutting-force component in the offsets from S, collected by the section constants."""
    expr = in_offsets(component, "pitched")
    keys = [kin.mass_per_length, kin.mass_inertia_lag, kin.mass_inertia_flap,
            *outboard_force, *outboard_moment]
    collected = sp.collect(sp.expand(expr), keys, evaluate=False)
    total = sp.S.Zero
    for key in sorted(collected, key=sp.default_sort_key):
        coefficient = collected[key]
        pieces = sp.collect(sp.expand(coefficient), [interp.xi, interp.length, radius_start], evaluate=False)
        simplified = sp.Add(*[_shortest([sp.factor_terms(_reduce_polynomial(v)), sp.factor(_reduce_polynomial(v))]) * k
                              for k, v in pieces.items()])
        total += key * _shortest([simplified, sp.factor_terms(simplified)])
    return total


def _matrices_document(theory_hash: str) -> str:
    g = [_latex(f) for f in kin.FIELDS]
    force, moment = energies.centrifugal_load()
    parts = [
        "# Theory appendix: loads, the geometrically exact beam, energy-density and element "
        "matrices\n",
        f"Printed from the SymPy objects of `symblade/theory` by `symblade generate` "
        f"(theory hash `{theory_hash}`); do not edit by hand. Companion of "
        "[theory.md](theory.md).\n",
        "## Centrifugal load and cutting forces (per Omega^2)\n",
        "Distributed force f = int rho P X dA and moment about S m_S = int rho (r - r_S) x P X dA, "
        "the first variation of the centrifugal potential (beam_energies (B3)) under a rigid "
        "motion of the section at the straight reference:\n",
        _vector_eq("f", force),
        *(f"$$ m_{{S,{axis}}} = {_latex(in_offsets(component, 'pitched'))} $$\n"
          for axis, component in zip("xyz", moment)),
        "Inside an element (xi from 0 to 1, length L, start radius x_0, outboard resultants "
        "F_b, M_b at its end), static equilibrium of the part outboard of xi: "
        "F(xi) = F_b + int_xi^1 f L ds, M(xi) = M_b + (1 - xi) L e_1 x F_b + "
        "int_xi^1 ((s - xi) L e_1 x f + m_S) L ds; the kernels integrate this pre-stress "
        "exactly rather than holding it constant per element. Its components are printed below.\n",
        "## Tip body\n",
        "A rigid tip body (mass, centre of gravity (axial, eta, zeta) from the tip's pitch axis, "
        "inertia tensor about its centre of gravity in the tip section frame) moves with the tip "
        "section: its points move by theory.md's d_1 and d_2 with a three-dimensional r, and its "
        "energies are the section's T_mass, T_gyro and T_cf with the body's mass moments in "
        "place of the section's, rotated with the tip pitch. They add Ms, Dg and Kf blocks on "
        "the tip node's (u, v, v', w, w', phi); the body's centrifugal force and its moment "
        "about the tip shear centre are the outboard cutting forces of the last element.\n",
        "## Cutting forces inside an element (per Omega^2)\n",
        "The steady cutting forces of theory.md's centrifugal load inside an element (xi from 0 "
        "to 1, length L, start radius x_0, outboard resultants F_b, M_b at its end):\n",
    ]
    names = ("N", "Q_y", "Q_z", "M_x", "M_y", "M_z")
    for name, component in zip(names, element_cutting_forces()):
        parts.append(f"$$ {name}(\\xi) = {_latex(_cutting_force_collected(component))} $$\n")
    parts += [
        _geometrically_exact_beam(),
        "## Element parameters and matrix blocks\n",
        "Blocks of the element matrices (u axial, v lag, w flap, phi twist) that each element "
        "parameter enters (a parameter in a block enters at least one entry of it). The rows of "
        "the twist rate k and the stiffness moments E_3, E_4 list the blocks of the pre-twist "
        "terms, which enter through the station kernels of a pre-twisted blade only; there the "
        "pre-twist terms also carry EA, EI and the neutral-axis offset (see U_strain in "
        "theory.md):\n",
        _constant_table(),
        "## Energy-density matrices of the symmetric, unpitched section\n",
    ]
    for name, density in density_matrices().items():
        parts.append(f"### {name}\n")
        parts.append(_nonzero_entries(density.xreplace(SYMMETRIC_UNPITCHED), g, name != "Dg"))
    theory = element_theory(1)
    parts.append("## Element matrices, linear axial/twist element, symmetric unpitched section\n")
    parts.append("Degrees of freedom: " + ", ".join(f"`{n}`" for n in theory.dof_names) + "\n")
    for name in MATRIX_NAMES:
        matrix = theory.matrices[name].xreplace(theory.coefficients).xreplace(SYMMETRIC_UNPITCHED)
        parts.append(f"### {name}\n")
        parts.append(_nonzero_entries(matrix, theory.dof_names, name != "Dg"))
    return "\n".join(parts)


def _nonzero_entries(matrix: sp.Matrix, names, symmetric=True) -> str:
    rows = []
    for a in range(matrix.shape[0]):
        for b in range(a if symmetric else 0, matrix.shape[1]):
            if matrix[a, b] != 0:
                rows.append(f"- $({names[a]}, {names[b]})$: ${_latex(sp.factor_terms(matrix[a, b]))}$")
    return "\n".join(rows) + "\n"


def theory_documents(theory_hash: str) -> dict:
    """{file name in docs/: text} of the theory document and its matrix appendix."""
    return {"theory.md": _main_document(theory_hash),
            "theory-matrices.md": _matrices_document(theory_hash)}


def theory_markdown(theory_hash: str) -> str:
    """The main theory document (docs/theory.md)."""
    return _main_document(theory_hash)
