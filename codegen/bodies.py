"""Symbolic derivation of the per-body blocks of MODEL.md §1-3.

A shape set's coordinates are  q~ = (D_x, D_y, psi, delta_1..s, eps_1..r, [l]),
psi the body's inertial angle.  A unit's joint is not part of its shape set: the
rotor (J_R) and, for a flexible joint, the rotor angle eta with the spring K are
added by the joint wrappers of kernels_internal.hpp.jinja, so one derivation
serves the rigid and the flexible joint.  A unit's payload (m_tip, J_tip at the
tip) is always present: a unit without payload has m_tip = J_tip = 0.

A material point at xi in [0, 1] of a segment sits at  R = D + T(psi) rho,
rho = [x + u, v] in the body frame (x = l xi for units, L (xi - 1/2) for the
platform).  Its velocity in the body frame is  T^T D' + v_rel,

    v_rel = psi' P rho + [chi l' + u_t, v_t],
    v_t = sum phi_j delta_j' + (l'/l)(chi - xi) sum phi_j' delta_j      (u_t alike)

with chi = 1 for deployable material (it slides with l') and 0 otherwise.  Then

    T = 1/2 m |D'|^2 + D' . T(psi) P_b + T_int,
    P_b = int v_rel dm  (body-frame momentum relative to F_i),
    T_int = 1/2 int |v_rel|^2 dm + payload (translation and rotation).

Integrals over a segment are sums of  coef(q~, q~') * int xi^p f_1 f_2 dxi, each of
which is a number (constant limits) or a length-dependent shape integral J_k(l)
(integrals.py), whose l-derivative is the integrand at the moving limit.

Velocity terms h = d/dt(dT/dq~') - dT/dq~ at zero accelerations are derived
from T_int by the Lagrange operator; the cross term D'.T P_b contributes only
to the D rows (the time derivative of T(psi) P_b), because P_b is exactly the
rate of the first mass moment, so D' cancels from every other row.  This keeps
h free of the orbital velocity (7.7 km/s) and of its round-off.
"""
from dataclasses import dataclass

import mpmath as mp
import sympy as sp
from sympy.polys.domains import RealField
from sympy.polys.rings import ring

from integrals import Basis, Integrand, antiderivative, evaluate
from shapes import ZERO, chop, longitudinal_mode, transverse_mode

def _number(x):
    """A high-precision constant as a SymPy number: exact 0 and 1 stay exact."""
    x = chop(x)
    if x == 0:
        return sp.Integer(0)
    if abs(x - 1) < ZERO:
        return sp.Integer(1)
    return sp.Float(x, 30)


@dataclass(frozen=True)
class UnitType:
    s: int             # transverse modes
    r: int             # longitudinal modes
    telescopic: bool   # deployable segment and a length coordinate

    @property
    def name(self):
        return f"unit_s{self.s}_r{self.r}_{'tele' if self.telescopic else 'fixed'}"

    kind = 'unit'


@dataclass(frozen=True)
class PlatformType:
    s: int
    r: int

    @property
    def name(self):
        return f"platform_s{self.s}_r{self.r}"

    kind = 'platform'
    telescopic = False


@dataclass
class Segment:
    name: str
    rho: object        # mass per length
    EI: object
    EA: object
    chi: int           # 1 if the material slides with l'
    lo: object         # lower xi limit: number or sympy expression of l
    hi: object
    lo_basis: object = None   # Basis when the lower limit depends on l
    hi_basis: object = None
    dlim_dl: object = 0       # d(moving limit)/dl


class ShapeIntegrals:
    """Registry of the length-dependent integrals J_k(l) of one body."""

    def __init__(self, l_symbol):
        self.l = l_symbol
        self.items = []           # (name, closed form, derivative) in order of creation
        self._index = {}
        self._dsym = {}

    def get(self, seg, integrand, modes, weight):
        """J_k = weight * int xi^p f f' dxi over the segment: the weight (the segment's density, EI or
        EA, constant in l) is folded into the integral, which is computed once per length."""
        key = (seg.name, str(weight), integrand.power, tuple((m.key, o) for m, o in integrand.factors))
        if key in self._index:
            return self._index[key]
        anti = antiderivative(integrand, modes)
        deriv = 0
        if seg.hi_basis is not None:
            upper = seg.hi_basis.realize(anti)
            lower = _number(evaluate(anti, modes, seg.lo))
            deriv = self._integrand_at(integrand, seg.hi_basis) * seg.dlim_dl
        else:
            upper = _number(evaluate(anti, modes, seg.hi))
            lower = seg.lo_basis.realize(anti)
            deriv = -self._integrand_at(integrand, seg.lo_basis) * seg.dlim_dl
        k = len(self.items)
        sym = sp.Symbol(f"J{k}", real=True)
        self.items.append((sym, weight * (upper - lower), weight * deriv, sp.Symbol(f"dJ{k}", real=True)))
        self._index[key] = sym
        self._dsym[sym] = self.items[-1][3]
        return sym

    @staticmethod
    def _integrand_at(integrand, basis):
        val = basis.xi ** integrand.power
        for mode, order in integrand.factors:
            val *= basis.mode_value(mode, order)
        return val

    def diff(self, expr, var):
        """Total derivative: J_k depend on l, with dJ_k/dl = dJ_k."""
        out = sp.diff(expr, var)
        if var == self.l:
            for sym in expr.free_symbols & self._dsym.keys():
                out += sp.diff(expr, sym) * self._dsym[sym]
        return out


def _sym(name):
    return sp.Symbol(name, real=True)


class Derivation:
    def __init__(self, btype, stiffening=False):
        self.bt = btype
        self.stiffening = stiffening
        is_unit = btype.kind == 'unit'
        bc = 'cf' if is_unit else 'ff'
        self.tmodes = [transverse_mode(bc, j) for j in range(1, btype.s + 1)]
        self.lmodes = [longitudinal_mode(bc, j) for j in range(1, btype.r + 1)]
        self.modes = {m.key: m for m in self.tmodes + self.lmodes}

        # coordinates
        self.Dx, self.Dy = _sym('Dx'), _sym('Dy')
        self.psi = _sym('psi')
        self.delta = [_sym(f'd{j}') for j in range(1, btype.s + 1)]
        self.eps = [_sym(f'e{j}') for j in range(1, btype.r + 1)]
        self.l_var = _sym('l') if btype.telescopic else None
        q = [self.Dx, self.Dy, self.psi] + self.delta + self.eps
        if self.l_var is not None:
            q.append(self.l_var)
        self.q = q
        self.qd = [_sym(s.name + '_t') for s in q]
        self.vel = dict(zip(q, self.qd))
        self.z = q[2:]      # kernel input: everything but D

        # parameters (C++ names)
        self.p = {}
        for name in ['m_s', 'L_s', 'EI_s', 'EA_s'] + (['k_s'] if stiffening else []):
            self.p[name] = _sym(name)
        if btype.telescopic:
            for name in ['m_d', 'L_d', 'EI_d', 'EA_d'] + (['k_d'] if stiffening else []):
                self.p[name] = _sym(name)
        if is_unit:
            for name in ['m_J', 'm_tip', 'J_tip']:
                self.p[name] = _sym(name)

        P = self.p
        self.length = self.l_var if btype.telescopic else P['L_s']   # l (units) or L_p
        self.J = ShapeIntegrals(self.l_var if self.l_var is not None else _sym('l_unused'))

        # segments
        if btype.kind == 'platform':
            self.segments = [Segment('p', P['m_s'] / P['L_s'], P['EI_s'], P['EA_s'], 0, 0, 1)]
        elif not btype.telescopic:
            self.segments = [Segment('s', P['m_s'] / P['L_s'], P['EI_s'], P['EA_s'], 0, 0, 1)]
        else:
            l = self.l_var
            xs, xd = _sym('xs'), _sym('xd')
            self.limit_defs = {xs: P['L_s'] / l, xd: 1 - P['L_d'] / l}
            s_seg = Segment('s', P['m_s'] / P['L_s'], P['EI_s'], P['EA_s'], 0, 0, xs,
                            hi_basis=Basis('bs', xs, self.modes), dlim_dl=-P['L_s'] / l ** 2)
            d_seg = Segment('d', P['m_d'] / P['L_d'], P['EI_d'], P['EA_d'], 1, xd, 1,
                            lo_basis=Basis('bd', xd, self.modes), dlim_dl=P['L_d'] / l ** 2)
            self.segments = [s_seg, d_seg]

        # spatial placeholder symbols
        self.X = sp.Symbol('X')
        self.Fs = {(m.key, o): sp.Symbol(f"F{o}_{m.family}{m.index}")
                   for m in self.tmodes + self.lmodes for o in range(3)}
        # G_jk(X) = int_0^X phi_j' phi_k' dxi (j <= k, transverse modes): the foreshortening's
        # inner integral (MODEL.md §2a), integrated over a segment by parts (_integral_G)
        self.Gs = {(a.index, b.index): sp.Symbol(f"G_{a.index}_{b.index}")
                   for a in self.tmodes for b in self.tmodes if a.index <= b.index}
        self.spatial = [self.X] + list(self.Fs.values()) + (list(self.Gs.values()) if stiffening else [])
        self._spatial_lookup = {v: k for k, v in self.Fs.items()}
        self._G_lookup = {v: k for k, v in self.Gs.items()}

    # ----- spatial description of a material point -------------------------------------------
    def f(self, mode, order=0):
        return self.Fs[(mode.key, order)]

    def axial(self):
        if self.bt.kind == 'platform':
            return self.length * (self.X - sp.Rational(1, 2))
        return self.length * self.X

    def rho_local(self):
        x = self.axial() + sum((self.f(m) * e for m, e in zip(self.lmodes, self.eps)), sp.Integer(0))
        v = sum((self.f(m) * d for m, d in zip(self.tmodes, self.delta)), sp.Integer(0))
        return x, v

    def v_rel(self, chi):
        """Body-frame velocity of a material point relative to the moving frame origin."""
        rx, ry = self.rho_local()
        psit = self.vel[self.psi]
        ux = sum((self.f(m) * self.vel[e] for m, e in zip(self.lmodes, self.eps)), sp.Integer(0))
        vy = sum((self.f(m) * self.vel[d] for m, d in zip(self.tmodes, self.delta)), sp.Integer(0))
        if self.l_var is not None:
            lt = self.vel[self.l_var]
            fac = lt / self.l_var * (chi - self.X)
            ux += chi * lt + fac * sum((self.f(m, 1) * e for m, e in zip(self.lmodes, self.eps)), sp.Integer(0))
            vy += fac * sum((self.f(m, 1) * d for m, d in zip(self.tmodes, self.delta)), sp.Integer(0))
        return (-psit * ry + ux, psit * rx + vy)

    # ----- integration over a body -----------------------------------------------------------
    def integrate(self, expr, seg, weight=1):
        """weight * int_seg expr dxi as an expression of coordinates, parameters and J_k(l)."""
        expr = sp.expand(expr)
        if expr == 0:
            return sp.Integer(0)
        poly = sp.Poly(expr, *self.spatial)
        total = sp.Integer(0)
        for exps, coeff in poly.terms():
            power = exps[0]
            factors, inner = [], []
            for sym, e in zip(self.spatial[1:], exps[1:]):
                if sym in self._G_lookup:
                    inner += [self._G_lookup[sym]] * e
                    continue
                key = self._spatial_lookup[sym]
                factors += [(self.modes[key[0]], key[1])] * e
            if inner:
                if len(inner) > 1 or factors:
                    raise AssertionError("foreshortening kept to second order: one G, no other shape factor")
                total += coeff * weight * self._integral_G(seg, power, inner[0])
            else:
                total += coeff * self._integral(seg, power, factors, weight)
        return total

    # ----- foreshortening (MODEL.md §2a) ----------------------------------------------------
    def _G_factors(self, jk):
        a, b = jk
        return [(self.modes[('v', a)], 1), (self.modes[('v', b)], 1)]

    def G_constant(self, jk, xi):
        """G_jk(xi) at a constant xi (50 digits)."""
        anti = antiderivative(Integrand(0, self._G_factors(jk)), self.modes)
        return _number(evaluate(anti, self.modes, xi) - evaluate(anti, self.modes, 0))

    def _G_at_limit(self, seg, which, jk):
        """G_jk at a segment's lower or upper limit: a constant, or a shape integral J(l) for the
        moving limits (G(L_s/l) over the slewing segment, G(1) minus the deployable one)."""
        basis = seg.lo_basis if which == 'lo' else seg.hi_basis
        if basis is None:
            return self.G_constant(jk, seg.lo if which == 'lo' else seg.hi)
        part = self._integral(seg, 0, self._G_factors(jk))
        return part if which == 'hi' else self.G_constant(jk, 1) - part

    def _limit(self, seg, which):
        basis = seg.lo_basis if which == 'lo' else seg.hi_basis
        value = seg.lo if which == 'lo' else seg.hi
        return self.limit_defs[value] if basis is not None else sp.Integer(value)

    def _integral_G(self, seg, power, jk):
        """int_seg xi^p G_jk(xi) dxi by parts: [xi^(p+1) G / (p+1)] - int xi^(p+1) phi_j' phi_k' / (p+1)."""
        lo, hi = self._limit(seg, 'lo'), self._limit(seg, 'hi')
        ends = hi ** (power + 1) * self._G_at_limit(seg, 'hi', jk) - lo ** (power + 1) * self._G_at_limit(seg, 'lo', jk)
        return (ends - self._integral(seg, power + 1, self._G_factors(jk))) / (power + 1)

    def foreshortening(self, chi):
        """C = the inward axial shift of a material point and its material rate C'.

        Units: C = c(x) = 1/2 int_0^x v'^2 = 1/(2 l) sum_jk delta_j delta_k G_jk(xi), the platform
        the same from its centre, sgn(x) c(x) = 1/(2 L) sum delta_j delta_k (G_jk(xi) - G_jk(1/2)).
        C' is its rate at a fixed material point, whose xi moves at (l'/l)(chi - xi)."""
        L = self.length
        x0 = sp.Rational(1, 2) if self.bt.kind == 'platform' else 0
        C = sp.Integer(0)
        C_xi = sp.Integer(0)
        for (a, b), G in self.Gs.items():
            w = (1 if a == b else 2) * self.delta[a - 1] * self.delta[b - 1] / (2 * L)
            C += w * (G - (self.G_constant((a, b), x0) if x0 else 0))
            C_xi += w * self.f(self.modes[('v', a)], 1) * self.f(self.modes[('v', b)], 1)
        Ct = sum((sp.diff(C, q) * self.vel[q] for q in self.z), sp.Integer(0))
        if self.l_var is not None:
            Ct += C_xi * self.vel[self.l_var] / self.l_var * (chi - self.X)
        return C, Ct

    def _integral(self, seg, power, factors, weight=1):
        if seg.lo_basis is None and seg.hi_basis is None:
            if not factors:
                return weight * (sp.Integer(seg.hi) ** (power + 1) - sp.Integer(seg.lo) ** (power + 1)) / (power + 1)
            integ = Integrand(power, factors)
            anti = antiderivative(integ, self.modes)
            return weight * _number(evaluate(anti, self.modes, seg.hi) - evaluate(anti, self.modes, seg.lo))
        if not factors:
            lo = seg.lo if seg.lo_basis is None else self.limit_defs[seg.lo]
            hi = seg.hi if seg.hi_basis is None else self.limit_defs[seg.hi]
            return weight * (hi ** (power + 1) - lo ** (power + 1)) / (power + 1)
        return self.J.get(seg, Integrand(power, factors), self.modes, weight)

    def over_body(self, density_expr_fn):
        """Sum over segments of  rho * length * int f(seg) dxi."""
        total = sp.Integer(0)
        for seg in self.segments:
            total += self.length * self.integrate(density_expr_fn(seg), seg, seg.rho)
        return total

    def at_tip(self, expr):
        """Evaluate a spatial expression at the tip xi = 1 (payload)."""
        subs = {self.X: 1}
        for (key, order), sym in self.Fs.items():
            subs[sym] = _number(self.modes[key].value(1, order))
        for jk, sym in self.Gs.items():
            subs[sym] = self.G_constant(jk, 1)
        # placeholder symbols for numbers: xreplace, one pass (subs matches them one by one)
        return sp.sympify(expr).xreplace(subs)

    def stiffness_expr(self, seg):
        """int over the segment of EI v_xx^2 + EA u_x^2, per unit density normalisation."""
        L = self.length
        vxx = sum((self.f(m, 2) * d for m, d in zip(self.tmodes, self.delta)), sp.Integer(0))
        ux = sum((self.f(m, 1) * e for m, e in zip(self.lmodes, self.eps)), sp.Integer(0))
        return self.integrate(vxx ** 2, seg, seg.EI) / L ** 3 + self.integrate(ux ** 2, seg, seg.EA) / L

    def stiffening_energies(self):
        """The second-order additions of the foreshortening C (MODEL.md §2a) to the body-frame
        momentum P_b, the internal kinetic energy T_int and the moments S_b, J_b.

        A material point moves to rho - (C, 0), its relative velocity by dv = (-C', -psi' C).
        P_b and S_b take dv and -C whole (second order already); T_int = 1/2 int |v_rel|^2 dm
        keeps v0 . dv with the rigid part v0 = (chi l', psi' x) of v_rel, and J_xx = int x^2
        keeps -2 x C: the products of C with u, v and C are of third and fourth order.  Each
        segment's share is scaled by its flag k (0 or 1: `stiffening` of its map), the payload's
        by the flag of the material it rides on."""
        P = self.p
        psit = self.vel[self.psi]
        lt = self.vel[self.l_var] if self.l_var is not None else sp.Integer(0)
        flag = {'p': P['k_s'], 's': P['k_s'], 'd': P.get('k_d')}
        Pb, Tint, Sx, Jxx = [sp.Integer(0), sp.Integer(0)], sp.Integer(0), sp.Integer(0), sp.Integer(0)

        def pieces(chi):
            C, Ct = self.foreshortening(chi)
            dv, v0 = (-Ct, -psit * C), (chi * lt, psit * self.axial())
            return [dv[0], dv[1], v0[0] * dv[0] + v0[1] * dv[1], -C, -2 * self.axial() * C]

        for seg in self.segments:
            w = flag[seg.name] * seg.rho * self.length
            vals = [w * self.integrate(e, seg) for e in pieces(seg.chi)]
            Pb = [Pb[0] + vals[0], Pb[1] + vals[1]]
            Tint, Sx, Jxx = Tint + vals[2], Sx + vals[3], Jxx + vals[4]
        if self.bt.kind == 'unit':
            w = (P['k_d'] if self.bt.telescopic else P['k_s']) * P['m_tip']
            vals = [w * self.at_tip(e) for e in pieces(1 if self.bt.telescopic else 0)]
            Pb = [Pb[0] + vals[0], Pb[1] + vals[1]]
            Tint, Sx, Jxx = Tint + vals[2], Sx + vals[3], Jxx + vals[4]
        zero = sp.Integer(0)
        return Pb, Tint, [Sx, zero], [[Jxx, zero], [zero, zero]]

    # ----- the blocks ---------------------------------------------------------------------------
    def energies(self):
        """The body's energies and moments, and apart from them its payload's (None on the
        platform): each a dict of m, P_b (relative momentum, body frame), T_int, S_b, J_b (first and
        second mass moments) and V_e.  Every block is linear in these, so the payload's blocks are
        a separate kernel added to the body's, called only for a unit that carries one.  With
        `stiffening` they are the foreshortening's additions alone (MODEL.md §2a: no mass, no
        elastic energy; the payload's share inside, scaled by its flag), an additive kernel too."""
        bt, P = self.bt, self.p
        if self.stiffening:
            Pb, Tint, Sb, Jb = self.stiffening_energies()
            return dict(m=sp.Integer(0), Pb=Pb, Tint=Tint, Sb=Sb, Jb=Jb, Ve=sp.Integer(0)), None
        psit = self.vel[self.psi]
        m = sum((seg.rho * self.length * (self.integrate(sp.Integer(1), seg)) for seg in self.segments), sp.Integer(0))
        if bt.kind == 'unit':
            m += P['m_J']
        body = dict(
            m=sp.simplify(m),
            Pb=[self.over_body(lambda seg, i=i: self.v_rel(seg.chi)[i]) for i in range(2)],
            Tint=sp.Rational(1, 2) * self.over_body(lambda seg: self.v_rel(seg.chi)[0] ** 2 + self.v_rel(seg.chi)[1] ** 2),
            Sb=[self.over_body(lambda seg, i=i: self.rho_local()[i]) for i in range(2)],
            Jb=[[self.over_body(lambda seg, i=i, j=j: self.rho_local()[i] * self.rho_local()[j]) for j in range(2)]
                for i in range(2)],
            Ve=sum((self.stiffness_expr(seg) for seg in self.segments), sp.Integer(0)) / 2)
        if bt.kind != 'unit':
            return body, None
        # the payload: a point mass m_tip at the tip and an inertia J_tip turning with its tangent
        chi = 1 if bt.telescopic else 0
        vt = [self.at_tip(e) for e in self.v_rel(chi)]
        rt = [self.at_tip(e) for e in self.rho_local()]
        mt = P['m_tip']
        # tip tangent angle psi + v'(l): its rate psi' + d/dt (sum phi_j'(1) delta_j / l)
        slope = sum((_number(mo.value(1, 1)) * d for mo, d in zip(self.tmodes, self.delta)), sp.Integer(0)) / self.length
        slope_t = sum((sp.diff(slope, qq) * self.vel[qq] for qq in self.z), sp.Integer(0))
        payload = dict(
            m=mt, Pb=[mt * vt[i] for i in range(2)],
            Tint=sp.Rational(1, 2) * mt * (vt[0] ** 2 + vt[1] ** 2) + sp.Rational(1, 2) * P['J_tip'] * (psit + slope_t) ** 2,
            Sb=[mt * rt[i] for i in range(2)], Jb=[[mt * rt[i] * rt[j] for j in range(2)] for i in range(2)],
            Ve=sp.Integer(0))
        return body, payload

    def derive(self):
        """The blocks of the body (self.out) and of its payload (self.payload_out, None on the platform).
        The payload's mass block, velocity terms and energy pieces add to the body's; its gravity is
        that of the unit with the payload, whose moments enter the expansion's few moments (the
        potential is not linear in the kernel's cost: an additive payload term repeats the
        expansion about D, some 150 operations, where the moments' sums cost 20)."""
        body, payload = self.energies()
        self.out = dict(self.blocks(body), **self.gravity(body))
        self.payload_out = None
        if payload is not None:
            loaded = dict(m=body['m'] + payload['m'], Sb=[body['Sb'][i] + payload['Sb'][i] for i in range(2)],
                          Jb=[[body['Jb'][i][j] + payload['Jb'][i][j] for j in range(2)] for i in range(2)])
            self.payload_out = dict(self.blocks(payload), **self.gravity(loaded))
        return self.out

    def blocks(self, en):
        """Mass block, velocity terms, elastic forces and energy pieces of the energies `en` (energies())."""
        bt = self.bt
        psi = self.psi
        c, s = sp.cos(psi), sp.sin(psi)
        m, Tint, Ve, Pb = en['m'], en['Tint'], en['Ve'], en['Pb']

        # The blocks are derivatives of these energies.  SymPy's general expressions make that slow
        # (most of the generation time of the larger shape sets), so they are taken in a ring of
        # sparse polynomials (_Algebra below), exact in their structure, at 110-bit coefficients.
        A = _Algebra(self, [m, Tint, Ve] + Pb)
        m_, Tint_, Ve_ = A.to(m), A.to(Tint), A.to(Ve)
        Pb_ = [A.to(e) for e in Pb]
        c_, s_ = A.cos, A.sin
        Dt = [A.var(self.vel[self.Dx]), A.var(self.vel[self.Dy])]
        # p_rel = T(psi) P_b in the inertial frame
        prel = [c_ * Pb_[0] - s_ * Pb_[1], s_ * Pb_[0] + c_ * Pb_[1]]
        T = m_ * (Dt[0] ** 2 + Dt[1] ** 2) / 2 + Dt[0] * prel[0] + Dt[1] * prel[1] + Tint_

        n = len(self.q)
        qd = [A.var(v) for v in self.qd]
        vel = [A.var(self.vel[qq]) for qq in self.z]
        D = A.diff
        # mass block: Hessian of T in the velocities (T is quadratic in them)
        dT = [A.pdiff(T, v) for v in qd]
        M = [[A.pdiff(dT[i], qd[j]) if j >= i else None for j in range(n)] for i in range(n)]
        # velocity terms
        dTint = [A.pdiff(Tint_, v) for v in qd]
        h = []
        for i in range(n):
            expr = -D(Tint_, self.q[i])
            for qq, v in zip(self.z, vel):
                expr += D(dTint[i], qq) * v
            h.append(expr)
        for i in range(2):
            for qq, v in zip(self.z, vel):
                h[i] += D(prel[i], qq) * v
        for e in h:
            if A.depends(e, [self.vel[self.Dx], self.vel[self.Dy]]):
                raise AssertionError(f"{bt.name}: velocity terms depend on D'")

        # elastic energy
        dVe = [D(Ve_, qq) for qq in self.q]

        x = A.expr
        return {
            'm': sp.simplify(m),
            'M': [[x(M[i][j]) if j >= i else None for j in range(n)] for i in range(n)],
            'h': [x(e) for e in h],
            # the energy pieces as derived (their factored form is the shorter kernel)
            'prel': [c * Pb[0] - s * Pb[1], s * Pb[0] + c * Pb[1]],
            'Tint': Tint,
            'Ve': Ve, 'dVe': [x(e) for e in dVe],
        }

    def gravity(self, en):
        """Gravity-gradient and uniform-field potentials and forces of the moments m, S_b, J_b of `en`."""
        psi = self.psi
        c, s = sp.cos(psi), sp.sin(psi)
        m, Sb, Jb = en['m'], en['Sb'], en['Jb']
        A = _Algebra(self, [m] + Sb + [Jb[0][0], Jb[0][1], Jb[1][1]])
        m_, Sb_ = A.to(m), [A.to(e) for e in Sb]
        Jb_ = [[A.to(Jb[0][0]), A.to(Jb[0][1])], [A.to(Jb[0][1]), A.to(Jb[1][1])]]
        # gravity gradient (MODEL.md §3): expansion of -mu/|D + T rho| to second order about D.  The
        # potential depends on the body's shape through m, S_b and J_b only: it is written in
        # placeholders for them (a short SymPy expression, differentiated as such along D and
        # psi) and its gradient along the shape coordinates by the chain rule through them (their
        # derivatives from the ring): the kernel keeps the size of those few moments and the
        # factored rotation D_b = T(psi)^T D.
        mu, g = _sym('mu'), _sym('g')
        mom = A.moment_syms
        r2 = self.Dx ** 2 + self.Dy ** 2
        rr = sp.sqrt(r2)
        Dbx, Dby = c * self.Dx + s * self.Dy, -s * self.Dx + c * self.Dy
        dip = Dbx * mom['Sx'] + Dby * mom['Sy']
        quad = 3 * (Dbx * (mom['Jxx'] * Dbx + mom['Jxy'] * Dby) + Dby * (mom['Jxy'] * Dbx + mom['Jyy'] * Dby)) \
            - r2 * (mom['Jxx'] + mom['Jyy'])
        Vtidal = -mu * (-dip / rr ** 3 + quad / (2 * rr ** 5))
        Vg = -mu * mom['m'] / rr + Vtidal
        # uniform field g along -y (ground scenes)
        Vu = g * (mom['m'] * self.Dy + s * mom['Sx'] + c * mom['Sy'])
        values = dict(m=m_, Sx=Sb_[0], Sy=Sb_[1], Jxx=Jb_[0][0], Jxy=Jb_[0][1], Jyy=Jb_[1][1])
        dVg = [A.chain(Vg, values, qq) for qq in self.q]
        dVu = [A.chain(Vu, values, qq) for qq in self.q]

        return {
            'Vtidal': A.fill(Vtidal, values), 'dVg': dVg,
            'Vu': A.fill(Vu, values), 'dVu': dVu,
            'mu': mu, 'g': g,
        }

    def integral_definitions(self):
        """Ordered list of (J symbol, value expr, dJ symbol, derivative expr) in l and the bases."""
        defs = []
        for sym, value, deriv, dsym in self.J.items:
            defs.append((sym, value, dsym, deriv))
        return defs

    def basis_definitions(self):
        out = []
        for seg in self.segments:
            for basis in (seg.lo_basis, seg.hi_basis):
                if basis is not None:
                    out.extend(sorted(basis.used.items(), key=lambda kv: kv[0].name))
        return out


class _Algebra:
    """The energies of one body as sparse polynomials (sympy.polys.rings) and their derivatives.

    Generators: every symbol of the energies, the rates of all coordinates, mu and g, and in place
    of the non-polynomial parts cos psi, sin psi, 1/|D| and the inverses 1/x of the symbols that
    occur in denominators (lengths, l).  diff() is the total derivative along a coordinate: the
    chain rule through those (d cos psi/dpsi = -sin psi, d(1/l)/dl = -1/l^2, d|D|^-1/dD_x =
    -D_x |D|^-3) and through the shape integrals J_k(l) (dJ_k/dl = dJ_k).  Coefficients whose
    size is below 1e-28 of the polynomial's largest are dropped: round-off of an exact zero at
    110 bits, 1e-12 below a double's resolution.
    """

    def __init__(self, d, exprs):
        self.d = d
        self.cos_sym, self.sin_sym = sp.symbols('cos_psi sin_psi', real=True)
        self.trig = {sp.cos(d.psi): self.cos_sym, sp.sin(d.psi): self.sin_sym}
        self.inverse = {}            # base symbol -> its inverse's symbol
        self.inv_r_sym = _sym('inv_r')
        self.prepared = {}
        gens = set().union(*(self._prepare(e).free_symbols for e in exprs))
        gens |= set(d.q) | set(d.qd) | {_sym('mu'), _sym('g'), self.cos_sym, self.sin_sym, self.inv_r_sym}
        gens |= set(d.J._dsym.values()) | set(d.J._dsym.keys())
        gens |= set(self.inverse.values())
        moment_syms = {k: _sym('moment_' + k) for k in ('m', 'Sx', 'Sy', 'Jxx', 'Jxy', 'Jyy')}
        gens |= set(moment_syms.values())
        self.gens = sorted(gens, key=lambda g: g.name)
        self.R, *G = ring(self.gens, RealField(prec=110))
        self.G = dict(zip(self.gens, G))
        self.cos, self.sin, self.inv_r = G[self.gens.index(self.cos_sym)], G[self.gens.index(self.sin_sym)], \
            G[self.gens.index(self.inv_r_sym)]
        self.moments = {k: self.G[v] for k, v in moment_syms.items()}
        self.moment_syms = moment_syms
        self.back = {v: 1 / k for k, v in self.inverse.items()}
        self.back[self.inv_r_sym] = 1 / sp.sqrt(d.Dx ** 2 + d.Dy ** 2)

    def _prepare(self, e):
        e = sp.sympify(e)
        if e not in self.prepared:
            self.prepared[e] = self._expand(e)
        return self.prepared[e]

    def _expand(self, e):
        e = sp.expand(e.xreplace(self.trig))

        def inv(x):
            if x.base not in self.inverse:
                self.inverse[x.base] = _sym('inv_' + x.base.name)
            return self.inverse[x.base] ** (-x.exp)
        return e.replace(lambda x: x.is_Pow and x.exp.is_Integer and x.exp < 0 and x.base.is_Symbol, inv)

    def to(self, e):
        return self._chop(self.R.from_expr(self._prepare(e)))

    def var(self, sym):
        return self.G[sym]

    @staticmethod
    def pdiff(p, gen):
        return p.diff(gen)

    def diff(self, p, q):
        G, d = self.G, self.d
        out = p.diff(G[q])
        if q in self.inverse:
            iq = G[self.inverse[q]]
            out -= iq ** 2 * p.diff(iq)
        if q == d.psi:
            out += -self.sin * p.diff(self.cos) + self.cos * p.diff(self.sin)
        if q in (d.Dx, d.Dy):
            out -= G[q] * self.inv_r ** 3 * p.diff(self.inv_r)
        if q == d.l_var:
            for sym, dsym in d.J._dsym.items():
                out += G[dsym] * p.diff(G[sym])
        return self._chop(out)

    def depends(self, p, syms):
        idx = [self.gens.index(s) for s in syms]
        return any(any(mon[i] for i in idx) for mon in p.keys())

    def _chop(self, p):
        if not p:
            return p
        big = max(abs(c) for c in p.values())
        return self.R({mon: c for mon, c in p.items() if abs(c) > big * 1e-28})

    def chain(self, V, values, q):
        """dV/dq of a SymPy V written in the moment placeholders, whose values (ring elements)
        are `values`: V's own derivative plus sum_k dV/dmoment_k dmoment_k/dq."""
        out = sp.diff(V, q)
        for k, value in values.items():
            dv = self.diff(value, q)
            if dv:
                out += sp.diff(V, self.moment_syms[k]) * self.expr(dv)
        return self.fill(out, values)

    def fill(self, e, values):
        """The placeholders of e replaced by their values."""
        return e.xreplace({self.moment_syms[k]: self.expr(v) for k, v in values.items()})

    def expr(self, p):
        """p as a SymPy expression, the inverses' and 1/|D|'s symbols put back (built term by term:
        as_expr() and then xreplace() walk the large polynomials twice)."""
        if not hasattr(self, '_gen_exprs'):
            self._gen_exprs = [self.back.get(g, g) for g in self.gens]
        gens, to_sympy = self._gen_exprs, self.R.domain.to_sympy
        terms = []
        for mon, c in p.items():
            terms.append(sp.Mul(to_sympy(c), *[gens[i] ** e for i, e in enumerate(mon) if e]))
        return sp.Add(*terms)
