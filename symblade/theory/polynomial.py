"""Low-degree parts of polynomials in a set of variables, without expanding the whole (SymPy only).

The linear element's densities are the second-order parts of energies declared in the exact
beam's variables (symblade.theory.beam_energies (B1)), whose full expansion holds every power of
the fields up to the fourth or more; the quadratic forms are the coefficients of the expanded
second-order part.  Both are taken here term by term: ``homogeneous_part`` carries each
subexpression as its parts of degree 0, 1 and 2 (products truncated above the second degree)
and expands only the part asked for; ``quadratic_coefficients`` reads the matrix of a quadratic
form off its monomials.  The results are the same expressions as ``sp.expand`` of the
differentiated energy (the same polynomial, in SymPy's canonical expanded form); where an
expression is not a polynomial in the variables (a variable under a function or a negative
power) they return None, and the caller differentiates instead.
"""
from __future__ import annotations

import sympy as sp

_ZERO = sp.S.Zero
_DEGREES = 3  # the parts of degree 0, 1, 2 are carried


class _NotPolynomial(Exception):
    """A variable under a function, a non-integer or negative power."""


def _product(left: tuple, right: tuple) -> tuple:
    """The parts of degree 0..2 of the product of two expressions given by theirs."""
    parts = []
    for degree in range(_DEGREES):
        terms = [left[i] * right[degree - i] for i in range(degree + 1)
                 if left[i] is not _ZERO and right[degree - i] is not _ZERO]
        parts.append(sp.Add(*terms) if terms else _ZERO)
    return tuple(parts)


def _parts(expr, variables: frozenset, memo: dict) -> tuple:
    """(constant, parts): ``constant`` when ``expr`` holds none of the variables (its parts are
    then (expr, 0, 0)); else its parts of degree 0, 1, 2 in the variables."""
    found = memo.get(expr)
    if found is not None:
        return found
    if expr.is_Atom:
        result = ((False, (_ZERO, expr, _ZERO)) if expr in variables
                  else (True, (expr, _ZERO, _ZERO)))
    else:
        children = [_parts(arg, variables, memo) for arg in expr.args]
        if all(constant for constant, _ in children):
            result = (True, (expr, _ZERO, _ZERO))
        elif expr.is_Add:
            result = (False, tuple(sp.Add(*[p[d] for _, p in children if p[d] is not _ZERO])
                                   for d in range(_DEGREES)))
        elif expr.is_Mul:
            parts = children[0][1]
            for _, other in children[1:]:
                parts = _product(parts, other)
            result = (False, parts)
        elif expr.is_Pow and children[1][0] and expr.exp.is_Integer and expr.exp > 0:
            base = children[0][1]
            parts = base
            for _ in range(int(expr.exp) - 1):
                parts = _product(parts, base)
            result = (False, parts)
        else:
            raise _NotPolynomial(expr)
    memo[expr] = result
    return result


def homogeneous_part(expr, variables, degree: int):
    """The part of ``expr`` of degree ``degree`` (0, 1 or 2) in ``variables``, expanded; None
    where ``expr`` is not a polynomial in them."""
    try:
        _, parts = _parts(sp.sympify(expr), frozenset(variables), {})
    except _NotPolynomial:
        return None
    return sp.expand(parts[degree])


def _split(term, index: dict):
    """(the variables' indices, one per power, and the rest) of a monomial."""
    positions, rest = [], []
    for factor in sp.Mul.make_args(term):
        base, power = factor.as_base_exp()
        if base in index:
            if not (power.is_Integer and power > 0):
                return None, None
            positions += [index[base]] * int(power)
        elif factor.free_symbols & index.keys():
            return None, None
        else:
            rest.append(factor)
    return positions, sp.Mul(*rest)


def quadratic_coefficients(energy, left, right=None):
    """Matrix A with energy = 1/2 left^T A left (right None) or left^T A right, its entries
    expanded, read off the monomials of the expanded energy; None unless every monomial is of
    degree 2 in the variables (and left and right are disjoint)."""
    variables = tuple(left) + (tuple(right) if right is not None else ())
    index = {v: k for k, v in enumerate(variables)}
    if len(index) != len(variables):
        return None
    n_left = len(left)
    n_right = n_left if right is None else len(right)
    entries = {}
    for term in sp.Add.make_args(sp.expand(energy)):
        if term == 0:
            continue
        positions, coefficient = _split(term, index)
        if positions is None or len(positions) != 2:
            return None
        i, j = sorted(positions)
        if right is None:
            if i == j:
                entries.setdefault((i, i), []).append(2 * coefficient)
            else:
                entries.setdefault((i, j), []).append(coefficient)
                entries.setdefault((j, i), []).append(coefficient)
        elif i < n_left <= j:
            entries.setdefault((i, j - n_left), []).append(coefficient)
    return sp.Matrix(n_left, n_right,
                     lambda i, j: sp.expand(sp.Add(*entries[(i, j)])) if (i, j) in entries
                     else _ZERO)
