"""Assumed-mode shape functions of MODEL.md §1, in a numerically stable form.

Every mode is written on the unit interval xi in [0, 1] as a sum of complex
exponentials c * exp(z * xi).  The transverse beam modes contain cosh and sinh
of lambda*xi, whose naive evaluation cancels catastrophically for the higher
modes (cosh(11) ~ 3e4, and products of two of them ~ 1e9).  We therefore write

    cosh(lam xi) - sigma sinh(lam xi) = a exp(lam (xi - 1)) + b exp(-lam xi),
    a = (1 - sigma) e^lam / 2  (an O(1) number),   b = (1 + sigma) / 2,

so that every term stays O(1) on [0, 1].  The exponent of a term is kept as a
multiset of per-mode "atoms" ('+', '-', '+i', '-i': exp(+lam xi), exp(-lam xi),
exp(+i lam xi), exp(-i lam xi)); the integral engine (integrals.py) multiplies
and integrates such terms exactly and maps them back to real basis values

    ep = exp(lam (xi - 1)),  em = exp(-lam xi),  c = cos(lam xi),  s = sin(lam xi)

which are all bounded by 1.  All constants are computed with mpmath at 50 digits.
"""
from dataclasses import dataclass
from functools import lru_cache

import mpmath as mp

mp.mp.dps = 50

# Values below this are round-off of an exact zero (e.g. phi(0) of a clamped mode, the
# first moment of a free-free mode); they are set to 0 so that no 1e-51 reaches the kernels.
ZERO = mp.mpf(10) ** -35


def chop(x):
    return mp.mpf(0) if abs(x) < ZERO else x

# Atom kinds and the sign/imaginary unit each contributes to the exponent.
ATOM_FACTOR = {'+': 1, '-': -1, '+i': 1j, '-i': -1j}


@lru_cache(maxsize=None)
def beam_lambda(bc: str, k: int):
    """k-th (1-based) root of cos(l) cosh(l) = -1 (clamped-free) or +1 (free-free)."""
    target = -1 if bc == 'cf' else 1
    guess = (2 * k - 1) * mp.pi / 2 if bc == 'cf' else (2 * k + 1) * mp.pi / 2
    return mp.findroot(lambda x: mp.cos(x) * mp.cosh(x) - target, guess)


@dataclass(frozen=True)
class Mode:
    """One shape function phi(xi) = sum of coef * exp(z xi), with its atoms.

    family: 'v' (transverse) or 'u' (longitudinal); index: 1-based mode number;
    freq: the real frequency lam (or mu) that the atoms refer to;
    terms: tuple of (coef, atom_kind) for the undifferentiated function.
    """
    family: str
    index: int
    bc: str
    freq: object
    terms: tuple

    @property
    def key(self):
        return (self.family, self.index)

    def derivative_terms(self, order: int):
        """Terms of d^order phi / d xi^order (each atom's exponent brings z)."""
        out = []
        for coef, kind in self.terms:
            z = ATOM_FACTOR[kind] * self.freq
            out.append((coef * mp.mpc(z) ** order, kind))
        return tuple(out)

    def value(self, xi, order: int = 0):
        """High-precision value of the order-th derivative at xi (for constants)."""
        total = mp.mpc(0)
        for coef, kind in self.derivative_terms(order):
            total += coef * mp.exp(ATOM_FACTOR[kind] * self.freq * xi)
        return chop(total.real)


def _transverse(bc: str, k: int) -> Mode:
    lam = beam_lambda(bc, k)
    if bc == 'cf':   # cosh - cos - sigma (sinh - sin)
        sigma = (mp.cosh(lam) + mp.cos(lam)) / (mp.sinh(lam) + mp.sin(lam))
        kc, ks = -1, sigma          # coefficients of cos and sin
    else:            # free-free: cosh + cos - sigma (sinh + sin)
        sigma = (mp.cosh(lam) - mp.cos(lam)) / (mp.sinh(lam) - mp.sin(lam))
        kc, ks = 1, -sigma
    a = (1 - sigma) / 2            # coefficient of exp(+lam xi)
    b = (1 + sigma) / 2            # coefficient of exp(-lam xi)
    # cos = (e^{i} + e^{-i})/2, sin = (e^{i} - e^{-i})/(2i)
    terms = [(mp.mpc(a), '+'), (mp.mpc(b), '-'),
             (mp.mpc(kc) / 2 + mp.mpc(ks) / (2j), '+i'),
             (mp.mpc(kc) / 2 - mp.mpc(ks) / (2j), '-i')]
    raw = Mode('v', k, bc, lam, tuple(terms))
    norm = raw.value(1)
    return Mode('v', k, bc, lam, tuple((c / norm, kind) for c, kind in terms))


def _longitudinal(bc: str, k: int) -> Mode:
    if bc == 'cf':
        # MODEL.md §1: u(x) = sum_j sin((2j-1) pi x / (2 l)) eps_j  (value (-1)^(j+1) at the tip)
        mu = (2 * k - 1) * mp.pi / 2
        terms = [(mp.mpc(1) / (2j), '+i'), (-mp.mpc(1) / (2j), '-i')]
    else:
        # Free-free axial modes cos(j pi xi) of the platform, normalised to 1 at xi = 1
        # (MODEL.md leaves the platform's axial shape open; this is our choice).
        mu = k * mp.pi
        sign = (-1) ** k
        terms = [(mp.mpc(sign) / 2, '+i'), (mp.mpc(sign) / 2, '-i')]
    return Mode('u', k, bc, mu, tuple(terms))


@lru_cache(maxsize=None)
def transverse_mode(bc: str, k: int) -> Mode:
    return _transverse(bc, k)


@lru_cache(maxsize=None)
def longitudinal_mode(bc: str, k: int) -> Mode:
    return _longitudinal(bc, k)
