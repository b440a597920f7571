"""Closed-form integrals of products of shape functions (the paper's MAPLE step).

An integrand is a monomial  xi^p * f_1(xi) * ... * f_k(xi)  where each f is a
mode shape or one of its derivatives (shapes.py).  Expanded into exponentials it
is a sum of terms c * xi^p * exp(z xi), z the sum of the terms' atoms, and

    int xi^p e^{z xi} dxi = e^{z xi} sum_{k=0}^{p} (-1)^k p!/(p-k)! xi^{p-k} / z^{k+1}   (z != 0)
                          = xi^{p+1} / (p+1)                                           (z == 0)

keeps the atoms unchanged, so the antiderivative maps back onto products of the
bounded real basis values of shapes.py.  Constants (antiderivatives at xi = 0 or
1) are evaluated here at 50 digits; values at a length-dependent limit become
SymPy expressions in that limit's basis symbols.
"""
from collections import defaultdict
from math import factorial

import mpmath as mp
import sympy as sp

from shapes import ATOM_FACTOR, chop

_CANCEL = {'+': '-', '-': '+', '+i': '-i', '-i': '+i'}
# Smallest admissible |z| of a non-constant term: below it the closed form
# would divide by a near-zero number (near-resonant mode frequencies).
_MIN_EXPONENT = 1e-2


def _mul_atoms(a, b):
    """Product of two exponentials given as sorted atom tuples, cancelling e^{z} e^{-z}."""
    atoms = list(a)
    for atom in b:
        fam, idx, kind = atom
        partner = (fam, idx, _CANCEL[kind])
        if partner in atoms:
            atoms.remove(partner)
        else:
            atoms.append(atom)
    return tuple(sorted(atoms))


class Integrand:
    """xi^p times a product of (Mode, derivative order) factors."""

    def __init__(self, power, factors):
        self.power = power
        self.factors = tuple(factors)

    def terms(self):
        terms = {((), self.power): mp.mpc(1)}
        for mode, order in self.factors:
            new = defaultdict(lambda: mp.mpc(0))
            for (atoms, p), c in terms.items():
                for coef, kind in mode.derivative_terms(order):
                    key = (_mul_atoms(atoms, ((mode.family, mode.index, kind),)), p)
                    new[key] += c * coef
            terms = new
        return terms


def _exponent(atoms, modes):
    z = mp.mpc(0)
    for fam, idx, kind in atoms:
        z += ATOM_FACTOR[kind] * modes[(fam, idx)].freq
    return z


def antiderivative(integrand, modes):
    """Terms {(atoms, p): coef} of an antiderivative of the integrand."""
    out = defaultdict(lambda: mp.mpc(0))
    for (atoms, p), c in integrand.terms().items():
        if not atoms:
            out[((), p + 1)] += c / (p + 1)
            continue
        z = _exponent(atoms, modes)
        if abs(z) < _MIN_EXPONENT:
            raise ValueError(f"near-resonant mode frequencies (|z| = {mp.nstr(abs(z), 3)}) in {atoms}")
        for k in range(p + 1):
            out[(atoms, p - k)] += c * (-1) ** k * factorial(p) / factorial(p - k) / z ** (k + 1)
    return out


def evaluate(terms, modes, xi):
    """High-precision value of an expansion {(atoms, p): coef} at a constant xi."""
    total = mp.mpc(0)
    for (atoms, p), c in terms.items():
        total += c * mp.mpf(xi) ** p * mp.exp(_exponent(atoms, modes) * xi)
    if abs(total.imag) > mp.mpf(10) ** -30 * max(1, abs(total.real)):
        raise AssertionError("imaginary residue in a real integral")
    return chop(total.real)


class Basis:
    """Real basis symbols of the modes at one length-dependent limit xi_b.

    For mode k of family 'v': ep = exp(lam (xi_b - 1)), em = exp(-lam xi_b),
    c = cos(lam xi_b), s = sin(lam xi_b); family 'u' has only c and s.
    """

    def __init__(self, name, xi_symbol, modes):
        self.name = name
        self.xi = xi_symbol
        self.modes = modes
        self.used = {}

    def symbol(self, fam, idx, which):
        sym = sp.Symbol(f"{self.name}_{which}_{fam}{idx}")
        lam = sp.Float(self.modes[(fam, idx)].freq, 30)
        definition = {'ep': sp.exp(lam * (self.xi - 1)), 'em': sp.exp(-lam * self.xi),
                      'c': sp.cos(lam * self.xi), 's': sp.sin(lam * self.xi)}[which]
        self.used[sym] = definition
        return sym

    def _realize_atom(self, atom):
        fam, idx, kind = atom
        lam = self.modes[(fam, idx)].freq
        if kind == '+':
            return [(mp.exp(lam), self.symbol(fam, idx, 'ep'))]
        if kind == '-':
            return [(mp.mpc(1), self.symbol(fam, idx, 'em'))]
        sign = 1 if kind == '+i' else -1
        return [(mp.mpc(1), self.symbol(fam, idx, 'c')), (mp.mpc(sign * 1j), self.symbol(fam, idx, 's'))]

    def realize(self, terms):
        """SymPy expression of an expansion {(atoms, p): coef} at this limit."""
        acc = defaultdict(lambda: mp.mpc(0))
        for (atoms, p), c in terms.items():
            partial = [(c, sp.Integer(1))]
            for atom in atoms:
                partial = [(c0 * c1, e0 * e1) for c0, e0 in partial for c1, e1 in self._realize_atom(atom)]
            for c0, e0 in partial:
                acc[(p, e0)] += c0
        terms = []
        for (p, e0), c in sorted(acc.items(), key=lambda kv: (kv[0][0], sp.default_sort_key(kv[0][1]))):
            if abs(c.imag) > mp.mpf(10) ** -25 * max(1, abs(c.real)):
                raise AssertionError("imaginary residue in a realized integral")
            if chop(c.real) != 0:
                terms.append(sp.Float(c.real, 30) * self.xi ** p * e0)
        # one Add of all terms: adding them one by one re-sorts the growing sum at every step
        return sp.Add(*terms)

    def mode_value(self, mode, order):
        """Expression of d^order phi/dxi^order at this limit."""
        terms = {(((mode.family, mode.index, kind),), 0): coef for coef, kind in mode.derivative_terms(order)}
        return self.realize(terms)
