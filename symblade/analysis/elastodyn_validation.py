"""An ElastoDyn deck's blade mode shapes checked against symblade's fit for its blade.

A deck's BldFl1Sh, BldFl2Sh and BldEdgSh polynomials (symblade.io.elastodyn.read_mode_shapes)
are compared, each, with the mode symblade fits for the blade the deck describes
(symblade.analysis.elastodyn_shapes.elastodyn_fits): the comparison is of shapes, not of
coefficients (the x^2 .. x^6 basis is ill-conditioned: very different coefficients can draw
nearly the same curve).  For each mode

    deck_rms = sqrt(mean_i (phi_deck(x_i) - phi(x_i))^2)

over the nodes x_i (span fractions), with phi the principal-axis shape of symblade's mode
normalised to 1 at the tip (as ElastoDyn's polynomials are); ``fit_rms``, the same for
symblade's own polynomial, is what the polynomial form allows.  The verdict: "agrees" below
AGREES_RMS, "approximate" below DIFFERS_RMS, else "differs" (the thresholds pyBmodes' validate
uses, 0.01 and 0.10 of the tip deflection).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .elastodyn_shapes import polynomial

AGREES_RMS = 0.01
DIFFERS_RMS = 0.10
VERDICTS = ("agrees", "approximate", "differs")  # best first


@dataclass(frozen=True)
class ShapeCheck:
    """One mode shape of a deck against symblade's fit: ``deck`` and ``fitted`` coefficients
    (C2, ..., C6), ``deck_rms`` and ``fit_rms`` (module docstring) and the verdict."""

    name: str
    label: str
    deck: tuple
    fitted: tuple
    deck_rms: float
    fit_rms: float
    verdict: str

    @property
    def differences(self) -> tuple:
        """deck minus fitted, per coefficient."""
        return tuple(d - f for d, f in zip(self.deck, self.fitted))


def verdict_of(deck_rms: float) -> str:
    """"agrees", "approximate" or "differs" for a deck polynomial's RMS deviation."""
    if not math.isfinite(deck_rms) or deck_rms >= DIFFERS_RMS:
        return "differs"
    return "agrees" if deck_rms < AGREES_RMS else "approximate"


def check_mode_shapes(deck_coefficients: dict, fits: dict) -> dict:
    """{name: ShapeCheck} of a deck's {name: (C2, ..., C6)} against symblade's {name: ShapeFit}."""
    checks = {}
    for name, fit in fits.items():
        deck = tuple(float(c) for c in deck_coefficients[name])
        rms = float(np.sqrt(np.mean((polynomial(deck, fit.x) - fit.shape) ** 2)))
        checks[name] = ShapeCheck(name=name, label=fit.label, deck=deck, fitted=fit.coefficients,
                                  deck_rms=rms, fit_rms=fit.rms_residual, verdict=verdict_of(rms))
    return checks


def overall_verdict(checks: dict) -> str:
    """The worst verdict of the checks."""
    return max((c.verdict for c in checks.values()), key=VERDICTS.index)
