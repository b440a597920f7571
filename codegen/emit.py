"""Kernel descriptions -> C++ text: common-subexpression elimination and printing.

A kernel is described as plain data (KernelSpec: name, C++ signature, input
bindings, outputs); rendering into files is a separate step done by the Jinja2
templates (generate.py).
"""
import re
from dataclasses import dataclass, field

import sympy as sp
from sympy.printing.c import C99CodePrinter


class KernelPrinter(C99CodePrinter):
    """C99 printer with std:: math, exact double literals and cheap integer powers."""

    def _print_Float(self, expr):
        text = repr(float(expr))
        if 'e' not in text and '.' not in text and 'inf' not in text and 'nan' not in text:
            text += '.0'
        return text

    def _print_Pow(self, expr):
        # small integer and half-integer powers as products (with one square root): std::pow
        # costs some hundred instructions, and the gravity kernels take |D|^(-3/2), ^(-5/2),
        # ^(-7/2) of every body
        base, e = expr.base, expr.exp
        b = self.parenthesize(base, 100)
        if e.is_Integer and 1 < abs(int(e)) <= 6 or e.is_Rational and e.q == 2 and abs(e.p) <= 9:
            whole = abs(int(e.p)) // int(e.q)
            factors = [b] * whole + ([f'std::sqrt({self._print(base)})'] if e.q == 2 else [])
            prod = '*'.join(factors)
            if len(factors) > 1:
                prod = '(' + prod + ')'
            return prod if e > 0 else f'(1.0/{prod})'
        if e == -1:
            return f'(1.0/{b})'
        return f'std::pow({self._print(base)}, {self._print(e)})'

    def _print_Rational(self, expr):
        return f'({expr.p}.0/{expr.q}.0)'

    def _print_exp(self, expr):
        return f'std::exp({self._print(expr.args[0])})'

    def _print_cos(self, expr):
        return f'std::cos({self._print(expr.args[0])})'

    def _print_sin(self, expr):
        return f'std::sin({self._print(expr.args[0])})'


_PRINTER = KernelPrinter()


def cxx(expr):
    return _PRINTER.doprint(expr)


@dataclass
class KernelSpec:
    """One generated C++ function.

    params:   [(C++ type, name)] of the function;
    bindings: [(sympy symbol, C++ expression)] inputs the expressions may use
              (a parameter is named in the signature only if a used binding reads it);
    outputs:  [(C++ lvalue, sympy expression)];
    substitutions: {subexpression: symbol} replaced before elimination (e.g. cos(psi) by an
              input that the caller computes once for several kernels);
    locals:   [(symbol, expression)] named values the outputs use, each computed once ahead of
              them in this order (e.g. the basis values exp, cos, sin of the shape integrals);
    accumulate: the kernel adds its outputs to the caller's (a unit's payload, added to the
              blocks of its shape set's kernels).
    """
    name: str
    params: list
    comment: str
    bindings: list
    outputs: list
    epilogue: list = field(default_factory=list)   # extra C++ lines after the outputs
    substitutions: dict = field(default_factory=dict)
    locals: list = field(default_factory=list)
    accumulate: bool = False   # outputs added to (lhs += e), zero ones left out: an additive kernel
    # filled by render():
    signature: str = ''
    body: list = field(default_factory=list)
    ops: int = 0


def render(spec: KernelSpec):
    """Common-subexpression elimination and printing of one kernel."""
    if spec.accumulate:
        spec.outputs = [(lhs, e) for lhs, e in spec.outputs if sp.sympify(e) != 0]
    exprs = [sp.sympify(e).xreplace(spec.substitutions) for _, e in spec.outputs]
    reps, reduced = sp.cse(exprs, symbols=sp.numbered_symbols('t'), order='canonical')
    temps = {s for s, _ in reps}
    used = set()
    for e in [e for _, e in reps] + list(reduced) + [e for _, e in spec.locals]:
        used |= e.free_symbols
    bound = {s for s, _ in spec.bindings}
    missing = used - bound - temps - {s for s, _ in spec.locals}
    if missing:
        raise ValueError(f"{spec.name}: unbound symbols {sorted(map(str, missing))}")
    lines = []
    text_used = []
    for sym, code in spec.bindings:
        if sym in used:
            if code != sym.name:
                lines.append(f"const double {sym.name} = {code};")
            text_used.append(code)
    ops = 0
    for sym, e in spec.locals:
        ops += sp.count_ops(e)
        lines.append(f"const double {sym.name} = {cxx(e)};")
    for sym, e in reps:
        ops += sp.count_ops(e)
        lines.append(f"const double {sym.name} = {cxx(e)};")
    for (lhs, _), e in zip(spec.outputs, reduced):
        ops += sp.count_ops(e)
        lines.append(f"{lhs} {'+=' if spec.accumulate else '='} {cxx(e)};")
        text_used.append(lhs)
    lines.extend(spec.epilogue)
    text_used.extend(spec.epilogue)
    params = []
    for ctype, name in spec.params:
        reads = any(_reads(code, name) for code in text_used)
        params.append(f"{ctype} {name}" if reads else f"{ctype} /*{name}*/")
    spec.signature = ', '.join(params)
    spec.body = lines
    spec.ops = int(ops)
    return spec


def _reads(code, name):
    return re.search(r'(?<![A-Za-z0-9_.])' + re.escape(name) + r'(?![A-Za-z0-9_])', code) is not None
