"""The declaration of every section constant (SymPy only).

One entry per constant: its name, the names of its components (one SymPy symbol each), unit,
validation rule, default and description.  Two lists:

* ``SECTION``: the classic section of ``symblade.Section`` (stiffnesses EA, EI, GJ, GA, the
  offsets of M, N and S, pitch): the Section fields and their validation, the blade-file keys,
  the readers' targets and the test fixtures come from it;
* ``KERNEL``: the constants the energies contain (symblade.theory.energies), the arguments of the
  generated kernels: a general 6x6 section stiffness, the mass constants, the points the degrees
  of freedom refer to and the pitch.  A classic section fills them through
  symblade.theory.classic, a ``symblade.MatrixSection`` directly.

Adding a constant is one entry here plus its use in an energy (``symbol("name")``);
``symblade generate`` refuses an energy that contains a symbol declared nowhere.

Rules: ``positive`` (> 0), ``nonnegative`` (>= 0), ``real`` (any finite value).  A constant
without a default is required; a default of ``(None,)`` makes it optional with a meaning of its
own for None (the description says which).  ``degrees``: given in degrees at the interface, in
radians in the kernels.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import sympy as sp

RULES = ("positive", "nonnegative", "real")


@dataclass(frozen=True)
class Constant:
    """One section (or blade) constant: ``components`` name its kernel arguments."""

    name: str
    components: tuple
    unit: str
    rule: str
    description: str
    default: tuple | None = None  # one value per component; None: required
    degrees: bool = False

    def __post_init__(self):
        if self.rule not in RULES:
            raise ValueError(f"Constant {self.name}: rule must be one of {RULES}, got {self.rule!r}")
        if self.default is not None and len(self.default) != len(self.components):
            raise ValueError(f"Constant {self.name}: one default per component")
        if self.optional and not self.scalar:
            raise ValueError(f"Constant {self.name}: only a scalar constant may be None")

    @property
    def optional(self) -> bool:
        """None is a value of its own (a default of (None,))."""
        return self.default == (None,)

    @property
    def symbols(self) -> tuple:
        return tuple(_symbol(c, self.rule) for c in self.components)

    @property
    def scalar(self) -> bool:
        return len(self.components) == 1


@lru_cache(maxsize=None)
def _symbol(name: str, rule: str) -> sp.Symbol:
    return sp.Symbol(name, **{rule: True})


# Per unit span, in the unpitched section frame (eta chordwise, zeta flapwise), offsets from the
# pitch axis B.  The order is that of positional Section arguments for the required ones.
SECTION = (
    Constant("mass_per_length", ("mass_per_length",), "kg/m", "positive", "mass per unit span"),
    Constant("EA", ("EA",), "N", "positive", "axial stiffness"),
    Constant("EI_flap", ("EI_flap",), "N m^2", "positive",
             "flapwise bending stiffness, int E zeta^2 dA about the neutral axis N"),
    Constant("EI_lag", ("EI_lag",), "N m^2", "positive",
             "lagwise (chordwise) bending stiffness, int E eta^2 dA about N"),
    Constant("GJ", ("GJ",), "N m^2", "positive", "torsional stiffness about the shear centre S"),
    Constant("mass_inertia_flap", ("mass_inertia_flap",), "kg m", "nonnegative",
             "section mass moment int rho zeta^2 dA about the centre of gravity M"),
    Constant("mass_inertia_lag", ("mass_inertia_lag",), "kg m", "nonnegative",
             "section mass moment int rho eta^2 dA about M"),
    Constant("center_of_gravity", ("eta_M", "zeta_M"), "m", "real",
             "centre of gravity M (eta, zeta) from the pitch axis", (0.0, 0.0)),
    Constant("neutral_axis", ("eta_N", "zeta_N"), "m", "real",
             "neutral (tension) axis N (eta, zeta) from the pitch axis", (0.0, 0.0)),
    Constant("shear_center", ("eta_S", "zeta_S"), "m", "real",
             "shear centre S (eta, zeta) from the pitch axis", (0.0, 0.0)),
    Constant("pitch_deg", ("pitch",), "deg", "real",
             "pitch angle of the section about the span axis", (0.0,), degrees=True),
    Constant("stiffness_third_moments", ("E3_eee", "E3_eez", "E3_ezz", "E3_zzz"), "N m", "real",
             "int E (eta^3, eta^2 zeta, eta zeta^2, zeta^3) dA about N in the section axes "
             "(pre-twisted blades)", (0.0,) * 4),
    Constant("stiffness_fourth_moments", ("E4_eeee", "E4_eeez", "E4_eezz", "E4_ezzz", "E4_zzzz"),
             "N m^2", "real",
             "int E (eta^4, eta^3 zeta, eta^2 zeta^2, eta zeta^3, zeta^4) dA about N in the "
             "section axes (pre-twisted blades)", (0.0,) * 5),
    Constant("GA_flap", ("GA_flap",), "N", "positive",
             "flapwise (zeta) transverse shear stiffness k G A at S; None: rigid in shear "
             "(Euler-Bernoulli)", (None,)),
    Constant("GA_lag", ("GA_lag",), "N", "positive",
             "chordwise (eta) transverse shear stiffness k G A at S; None: rigid in shear "
             "(Euler-Bernoulli)", (None,)),
)
_CLASSIC = {c.name: c for c in SECTION}

# The order of the strains of a section (symblade.theory.kinematics.section_strains): the rows
# and columns of the 6x6 section stiffness.
STRAINS = ("axial", "shear_eta", "shear_zeta", "twist", "curvature_eta", "curvature_zeta")
STIFFNESS_MATRIX_ENTRIES = tuple(f"C{i + 1}{j + 1}" for i in range(6) for j in range(i, 6))

KERNEL = (
    Constant("stiffness_matrix", STIFFNESS_MATRIX_ENTRIES, "N, N m, N m^2", "real",
             "6x6 section stiffness at the pitch axis in the unpitched section frame, upper "
             "triangle row by row (strains in the order of STRAINS)"),
    Constant("pretwist_moments", ("Ep2", "Ep2_eta", "Ep2_zeta", "Ep4"), "N m^2, N m^3, N m^4",
             "real", "int E |p|^2 dA, int E |p|^2 (eta, zeta) dA and int E |p|^4 dA with p the "
             "fibre's offset from S in the section axes: the helical fibres of a pre-twisted "
             "blade", (0.0,) * 4),
    _CLASSIC["mass_per_length"],
    _CLASSIC["center_of_gravity"],
    _CLASSIC["mass_inertia_flap"],
    _CLASSIC["mass_inertia_lag"],
    Constant("mass_product_of_inertia", ("mass_product_of_inertia",), "kg m", "real",
             "section mass product int rho eta zeta dA about M", (0.0,)),
    _CLASSIC["neutral_axis"],
    _CLASSIC["shear_center"],
    _CLASSIC["pitch_deg"],
)

# Constants of the blade rather than of a section.
BLADE = (
    Constant("precone_deg", ("precone",), "deg", "real",
             "precone: the blade axis tilted out of the rotor plane toward the rotor axis",
             (0.0,), degrees=True),
)


def section_constant(name: str) -> Constant:
    for constant in (*KERNEL, *SECTION, *BLADE):
        if constant.name == name:
            return constant
    raise KeyError(f"no section or blade constant {name!r} is declared in "
                   "symblade/theory/parameters.py")


def symbol(name: str):
    """The SymPy symbol of a declared constant (a tuple for constants with several components)."""
    symbols = section_constant(name).symbols
    return symbols[0] if len(symbols) == 1 else symbols


def declared_symbols() -> dict:
    """{name: SymPy symbol} of every component of every declared constant."""
    return {s.name: s for constant in (*SECTION, *KERNEL, *BLADE) for s in constant.symbols}


def assumptions(symbol: sp.Symbol) -> str:
    """The assumptions a symbol was made with, as words ("real positive"; "" for none)."""
    return " ".join(sorted(k for k, v in getattr(symbol, "_assumptions_orig", {}).items() if v))


def declared_as(expr):
    """``expr`` with every symbol named like a declared constant's component replaced by the
    declared symbol: ``sp.Symbol("name")`` in an energy (no assumptions, or others than the
    declaration's rule) is the declared constant, not a second symbol of the same name."""
    declared = declared_symbols()
    replace = {s: declared[s.name] for s in sp.sympify(expr).free_symbols
               if isinstance(s, sp.Symbol) and s.name in declared and s != declared[s.name]}
    return expr.xreplace(replace) if replace else expr


def section_symbols() -> tuple:
    """Every component symbol of the classic section constants, in declaration order."""
    return tuple(s for constant in SECTION for s in constant.symbols)


def kernel_symbols() -> tuple:
    """Every component symbol of the kernels' section constants, in declaration order."""
    return tuple(s for constant in KERNEL for s in constant.symbols)


def stiffness_matrix() -> sp.Matrix:
    """The symmetric 6x6 section stiffness of the declared entries C11 ... C66."""
    entries = dict(zip(STIFFNESS_MATRIX_ENTRIES, symbol("stiffness_matrix")))
    return sp.Matrix(6, 6, lambda i, j: entries[f"C{min(i, j) + 1}{max(i, j) + 1}"])


def blade_symbols() -> tuple:
    return tuple(s for constant in BLADE for s in constant.symbols)


def as_records() -> dict:
    """The declarations as plain data, written into the generated package for the numeric
    layers (which do not import SymPy)."""
    def record(c: Constant) -> dict:
        return dict(name=c.name, components=c.components, unit=c.unit, rule=c.rule,
                    description=c.description, default=c.default, degrees=c.degrees)
    return {"section": tuple(record(c) for c in SECTION),
            "kernel": tuple(record(c) for c in KERNEL),
            "blade": tuple(record(c) for c in BLADE)}
