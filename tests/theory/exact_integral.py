"""The definite integral of a polynomial in one variable, exactly, term by term.

SymPy's ``integrate`` runs its general algorithm on every term of a large expanded polynomial;
the integral of sum_k c_k x^k from a to b is sum_k c_k (b^(k+1) - a^(k+1)) / (k + 1), the same
exact value.  A term that is not a non-negative integer power of x times a factor free of x
is refused (the formula would not be its integral)."""
from collections import defaultdict

import sympy as sp


def polynomial_integral(expr, x, lower, upper):
    """The integral of the polynomial ``expr`` in ``x`` from ``lower`` to ``upper``."""
    by_power = defaultdict(list)
    for term in sp.Add.make_args(sp.expand(expr)):
        coefficient, power = term.as_coeff_exponent(x)
        if not (power.is_Integer and power >= 0) or x in coefficient.free_symbols:
            raise ValueError(f"not a polynomial term in {x}: {term}")
        by_power[int(power)].append(coefficient)
    return sp.Add(*[sp.Add(*coefficients) * (upper**(k + 1) - lower**(k + 1)) / (k + 1)
                    for k, coefficients in by_power.items()])
