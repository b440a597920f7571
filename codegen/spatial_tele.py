"""Kernels of a telescopic spatial unit's flexible body (SPATIAL.md S3, S4; MODEL.md §1, §2), in its frame F_k.

The unit of length l: a slewing segment (m_s, L_s) on x in [0, L_s] and a deployable one (m_d, L_d)
on [l - L_d, l] sliding with l' along x_k, overlapping, and the payload's point mass m_tip at x = l
(moving with the deployable material).  A shape set (nv, nw, nt) as spatial.py's in the unit's
length: v = sum_j phi_j(x/l) delta_j, w likewise, tau = sum_j psi_j(x/l) tau_j.  l is an internal
coordinate of the body: z = (l, eta), the speeds u = (omega, v, l', eta'), n = 7 + nv + nw + nt.

A material point at xi = x/l is at rho = (l xi, v, w); its rate relative to F_k at a fixed material
point is (chi l', v_t, w_t), v_t = sum phi_j delta_j' + (l'/l)(chi - xi) sum phi_j' delta_j (chi = 1 on
the deployable material, 0 on the slewing), twist's alike (SPATIAL.md S4: the sliding term).

Integrals over a segment have a moving limit (L_s/l, 1 - L_d/l): bodies.py's length-dependent shape
integrals J_k(l), computed once per l by the set's integrals kernel, dJ_k/dl the integrand at the
limit; every block is a polynomial in them, l, 1/l and z.

With stiffening (MODEL.md §2a) the foreshortening c(x) = 1/2 int_0^x (v'^2 + w'^2) dx' from the root, on
slewing and deployable material alike: c = 1/(2l) sum delta_i delta_j G_ij(xi), and at a fixed material
point c' = sum dc/dz z' + dc/dxi (chi - xi) l'/l; the additions T_c = -int (v + omega x x e_x + chi l' e_x) .
(omega x c e_x + c' e_x) dm, h_x -= int c dm, S_xx -= 2 int x c dm, each segment's share times its flag
(k_s, k_d; the payload's k_d).  int xi^p G_ij over a segment by parts, G_ij at the moving limit a J(l).
"""
import time

import sympy as sp

from bodies import Segment, ShapeIntegrals
from emit import KernelSpec, render
from integrals import Basis, Integrand
from spatial import (XI, Shapes, _cross, _dot, _number, _sum, boltzmann_hamel, energy_blocks, mass_matrix,
                     second_rate, tip_outputs)

# nv, nw in 0..2, nt in 0..1, every set but the rigid one (a rigid telescopic unit is the recursion's)
CATALOGUE = [(nv, nw, nt) for nv in range(3) for nw in range(3) for nt in range(2) if nv + nw + nt]

PARAMS = ('m_s', 'L_s', 'EI_s', 'EI_w_s', 'GJ_s', 'iota_s', 'k_s',
          'm_d', 'L_d', 'EI_d', 'EI_w_d', 'GJ_d', 'iota_d', 'k_d', 'm_tip')   # SpatialTelescopicParams' members


def kernel_name(nv, nw, nt):
    return f'spatial_tele_v{nv}_w{nw}_t{nt}'


class TeleShapes(Shapes):
    """spatial.py's placeholders at xi, integrated over the two segments of a unit of length l."""

    def __init__(self, nb, nt, l, L_s, L_d):
        super().__init__(nb, nt)
        xs, xd = sp.Symbol('xs'), sp.Symbol('xd')
        self.limit_defs = {xs: L_s / l, xd: 1 - L_d / l}
        self.seg = {'s': Segment('s', 1, 0, 0, 0, 0, xs, hi_basis=Basis('bs', xs, self.modes), dlim_dl=-L_s / l ** 2),
                    'd': Segment('d', 1, 0, 0, 1, xd, 1, lo_basis=Basis('bd', xd, self.modes), dlim_dl=L_d / l ** 2)}
        self.J = ShapeIntegrals(l)

    def _limits(self, seg):
        return sp.sympify(self.limit_defs.get(seg.lo, seg.lo)), sp.sympify(self.limit_defs.get(seg.hi, seg.hi))

    def _G_integral(self, power, ij, name):
        """int xi^p G_ij over segment `name` by parts: [xi^(p+1) G_ij / (p+1)] - int xi^(p+1) phi_i' phi_j' / (p+1),
        G_ij(L_s/l) = int_0^(L_s/l) phi_i' phi_j' and G_ij(1 - L_d/l) = G_ij(1) - int_(1 - L_d/l)^1 phi_i' phi_j'."""
        seg, (lo, hi) = self.seg[name], self._limits(self.seg[name])
        f = ((self.bend[ij[0]], 1), (self.bend[ij[1]], 1))
        part = self.J.get(seg, Integrand(0, f), self.modes, 1)
        G_hi, G_lo = (part, 0) if name == 's' else (_number(self._monomial(0, f)), _number(self._monomial(0, f)) - part)
        ends = hi ** (power + 1) * G_hi - lo ** (power + 1) * G_lo
        return (ends - self.J.get(seg, Integrand(power + 1, f), self.modes, 1)) / (power + 1)

    def segment_integral(self, expr, name):
        """int expr dxi over segment `name` ('s' or 'd'): numbers, powers of the limits and J_k(l) (at most
        one G a term, times xi^p only)."""
        seg, total = self.seg[name], []
        lo, hi = self._limits(seg)
        for coeff, power, factors, ij in self.terms(expr):
            if ij is not None:
                total.append(coeff * self._G_integral(power, ij, name))
            elif factors:
                total.append(coeff * self.J.get(seg, Integrand(power, factors), self.modes, 1))
            else:
                total.append(coeff * (hi ** (power + 1) - lo ** (power + 1)) / (power + 1))
        return sp.Add(*total)


class SpatialTele:
    """The derivation of one shape set: T, V_e, the tip and the mass moments in z = (l, eta), u."""

    def __init__(self, nv, nw, nt):
        self.nv, self.nw, self.nt = nv, nw, nt
        self.m = nv + nw + nt
        self.n = 7 + self.m
        self.p = {name: sp.Symbol(name, positive=True) for name in PARAMS}
        self.l = sp.Symbol('l', positive=True)
        self.sh = TeleShapes(max(nv, nw), nt, self.l, self.p['L_s'], self.p['L_d'])
        self.eta = [sp.Symbol(f'eta{i}') for i in range(self.m)]
        self.z = [self.l] + self.eta
        self.zd = [sp.Symbol(f'zd{i}') for i in range(self.m + 1)]
        self.u = [sp.Symbol(f'u{i}') for i in range(self.n)]
        self.k = sp.Symbol('k')

    def fields(self, q):
        """(v, w, tau) and their xi-slopes at xi of the modal amplitudes q."""
        sh, nv, nw = self.sh, self.nv, self.nw
        qv, qw, qt = q[:nv], q[nv:nv + nw], q[nv + nw:]
        return ([_sum(sh.phi[0], qv), _sum(sh.phi[0], qw), _sum(sh.psi[0], qt)],
                [_sum(sh.phi[1], qv), _sum(sh.phi[1], qw), _sum(sh.psi[1], qt)])

    def material_rate(self, chi):
        """(v_t, w_t, tau_t) at a fixed material point: the modal rates plus the sliding term."""
        lt, etad = self.u[6], self.u[7:]
        value, _ = self.fields(etad)
        _, slope = self.fields(self.eta)
        return [a + lt / self.l * (chi - XI) * s for a, s in zip(value, slope)]

    def point(self):
        value, _ = self.fields(self.eta)
        return [self.l * XI, value[0], value[1]]

    def velocity(self, chi):
        om, vel = self.u[0:3], self.u[3:6]
        vt, wt, _ = self.material_rate(chi)
        return [a + b + c for a, b, c in zip(vel, _cross(om, self.point()), [chi * self.u[6], vt, wt])]

    def over_material(self, f, flagged=False):
        """int f(chi) dm over both segments and the payload (f a polynomial in xi); flagged: each
        segment's share times its stiffening flag, the payload's times the deployable's."""
        P, l = self.p, self.l
        ks, kd = (P['k_s'], P['k_d']) if flagged else (1, 1)
        total = ks * P['m_s'] / P['L_s'] * l * self.sh.segment_integral(f(0), 's')
        total += kd * P['m_d'] / P['L_d'] * l * self.sh.segment_integral(f(1), 'd')
        return total + kd * P['m_tip'] * self.sh.at_tip(f(1))

    def c(self):
        """c(xi) = 1/(2l) sum delta_i delta_j G_ij(xi) (v and w), and dc/dxi."""
        qv, qw = self.eta[:self.nv], self.eta[self.nv:self.nv + self.nw]
        c, c_xi = self.sh.g_form(((qv, qv), (qw, qw)), 1 / (2 * self.l)), sp.Integer(0)
        for q in (qv, qw):
            for i in range(len(q)):
                for j in range(len(q)):
                    c_xi += self.sh.phi[1][i] * self.sh.phi[1][j] * q[i] * q[j] / (2 * self.l)
        return c, c_xi

    def c_rate(self, chi):
        """c' at a fixed material point: sum dc/dz z' (G_ij at fixed xi) + dc/dxi (chi - xi) l'/l."""
        c, c_xi = self.c()
        lt = self.u[6]
        return sum((sp.diff(c, q) * qd for q, qd in zip(self.z, self.u[6:])), sp.Integer(0)) \
            + c_xi * (chi - XI) * lt / self.l

    def foreshortening_kinetic(self):
        """T_c = - int (v + omega x x e_x + chi l' e_x) . (omega x c e_x + c' e_x) dm (flagged)."""
        om, vel = self.u[0:3], self.u[3:6]
        ex = [sp.Integer(1), sp.Integer(0), sp.Integer(0)]
        c, _ = self.c()

        def density(chi):
            rigid = [a + b + chi * self.u[6] * e for a, b, e in zip(vel, _cross(om, [self.l * XI, 0, 0]), ex)]
            shift = [a * c + e * self.c_rate(chi) for a, e in zip(_cross(om, ex), ex)]
            return _dot(rigid, shift)
        return -self.over_material(density, flagged=True)

    def foreshortening_moments(self):
        """h_x -= int c dm, S_xx -= 2 int x c dm (flagged)."""
        c, _ = self.c()
        h = [-self.over_material(lambda chi: c, flagged=True), sp.Integer(0), sp.Integer(0)]
        S = sp.zeros(3, 3)
        S[0, 0] = -2 * self.over_material(lambda chi: self.l * XI * c, flagged=True)
        return h, S

    def kinetic(self):
        """T = 1/2 int |v + omega x rho + rho'|^2 dm + 1/2 int iota (omega_x + tau_t)^2 dx (twisting
        segments: a shape set with twist modes)."""
        T = self.over_material(lambda chi: _dot(self.velocity(chi), self.velocity(chi)) / 2)
        if not self.nt:
            return T
        P, l = self.p, self.l
        for name, chi in (('s', 0), ('d', 1)):
            rate = self.u[0] + self.material_rate(chi)[2]
            T += P['iota_' + name] * l * self.sh.segment_integral(rate ** 2 / 2, name)
        return T

    def elastic(self):
        """V_e = 1/2 int (EI v''^2 + EI_w w''^2 + GJ tau'^2) dx over the segments (rigidities add)."""
        sh, P, l, nv, nw = self.sh, self.p, self.l, self.nv, self.nw
        curv = [_sum(sh.phi[2], self.eta[:nv]), _sum(sh.phi[2], self.eta[nv:nv + nw])]
        twist = _sum(sh.psi[1], self.eta[nv + nw:])
        V = sp.Integer(0)
        for name in ('s', 'd'):
            density = (P['EI_' + name] * curv[0] ** 2 + P['EI_w_' + name] * curv[1] ** 2) / l ** 4 \
                + P['GJ_' + name] * twist ** 2 / l ** 2
            V += l * sh.segment_integral(density / 2, name)
        return V

    def d(self, expr, q):
        """Total derivative along z's q (J_k(l) depends on l)."""
        return self.sh.J.diff(expr, q)

    def mass_matrix(self, T):
        return mass_matrix(T, self.u)

    def bias(self, M):
        """The Boltzmann-Hamel terms with z = (l, eta) the internal coordinates (J_k(l) moving with l)."""
        return boltzmann_hamel(M, self.u, [M.applyfunc(lambda e, q=q: sp.expand(self.d(e, q))) for q in self.z])

    def moments(self, stiffening=False):
        if stiffening:
            return self.foreshortening_moments()
        rho = self.point()
        h = [self.over_material(lambda chi, r=r: r) for r in rho]
        S = sp.Matrix(3, 3, lambda i, j: self.over_material(lambda chi: rho[i] * rho[j]))
        return h, S

    def tip(self):
        """r = (l - k c(l), v(l), w(l)), theta = (v'(l), w'(l), tau(l)) in z, their z-Jacobians and the
        second-order rates rdd = d^2 r/dz^2 (z', z'), thetadd likewise."""
        sh, l = self.sh, self.l
        value, slope = self.fields(self.eta)
        c, _ = self.c()
        r = [sh.at_tip(e) for e in (l - self.k * c, value[0], value[1])]
        theta = [sh.at_tip(e) for e in (slope[0] / l, slope[1] / l, value[2])]

        def second(e):
            return sp.expand(second_rate(e, self.z, self.zd))
        Jr = [[sp.diff(e, q) for q in self.z] for e in r]
        dtheta = [[sp.diff(e, q) for q in self.z] for e in theta]
        return r, Jr, [second(e) for e in r], theta, dtheta, [second(e) for e in theta]


# ----- the kernels (emit.py's KernelSpec) -------------------------------------------------------
def _bindings(d):
    out = [(s, f'p.{name}') for name, s in d.p.items()] + [(d.k, 'k')]
    out += [(s, f'z[{i}]') for i, s in enumerate(d.z)] + [(s, f'zd[{i}]') for i, s in enumerate(d.zd)]
    out += [(s, f'u[{i}]') for i, s in enumerate(d.u)]
    for k, (sym, _, _, dsym) in enumerate(d.sh.J.items):
        out += [(sym, f'J[{k}]'), (dsym, f'dJ[{k}]')]
    return out


def _integrals_spec(d, name):
    sh = d.sh
    local_defs = sorted(sh.limit_defs.items(), key=lambda kv: kv[0].name)
    for seg in (sh.seg['s'].hi_basis, sh.seg['d'].lo_basis):
        local_defs += sorted(seg.used.items(), key=lambda kv: kv[0].name)
    outputs = []
    for k, (_, value, deriv, _) in enumerate(sh.J.items):
        outputs += [(f'J[{k}]', value), (f'dJ[{k}]', deriv)]
    return KernelSpec(f'{name}_integrals', [('const SpatialTelescopicParams&', 'p'), ('double', 'l'),
                                            ('double*', 'J'), ('double*', 'dJ')],
                      f"the length-dependent shape integrals J_k(l) over the slewing [0, L_s/l] and deployable "
                      f"[1 - L_d/l, 1] segments and dJ_k/dl, written ({len(sh.J.items)})",
                      [(s, f'p.{n}') for n, s in d.p.items()] + [(d.l, 'l')], outputs, locals=local_defs)


def _block_specs(d, name, what, T, stiffening):
    """mass, bias and moments of the kinetic energy T (T, or the foreshortening's T_c)."""
    n, B = d.n, _bindings(d)
    P = [('const SpatialTelescopicParams&', 'p'), ('const double*', 'z'), ('const double*', 'J')]
    M = d.mass_matrix(T)
    h, S = d.moments(stiffening)
    hS = list(h) + [S[i, j] for j in range(3) for i in range(3)]
    moments = [(f'h[{i}]', h[i]) for i in range(3)] + [(f'S[{i}]', hS[3 + i]) for i in range(9)]
    moments += [(f'dh[{i + 3 * k}]', d.d(h[i], q)) for k, q in enumerate(d.z) for i in range(3)]
    moments += [(f'dS[{i + 9 * k}]', d.d(hS[3 + i], q)) for k, q in enumerate(d.z) for i in range(9)]
    return [
        KernelSpec(f'{name}_mass', P + [('double*', 'M')], f"{what}: M(z) = d^2 T/du^2, added (column-major {n}x{n})",
                   B, [(f'M[{i + n * j}]', M[i, j]) for j in range(n) for i in range(n)], accumulate=True),
        KernelSpec(f'{name}_bias', P + [('const double*', 'dJ'), ('const double*', 'u'), ('double*', 'b')],
                   f"{what}: the Boltzmann-Hamel velocity terms of M(z), added", B,
                   [(f'b[{i}]', e) for i, e in enumerate(d.bias(M))], accumulate=True),
        KernelSpec(f'{name}_moments', P + [('const double*', 'dJ'), ('double*', 'h'), ('double*', 'S'),
                                           ('double*', 'dh'), ('double*', 'dS')],
                   f"{what}: the mass moments h, S about D_k and their z-derivatives, added", B, moments,
                   accumulate=True)]


def spatial_tele_group(shape):
    """The kernels of one catalogue entry (nv, nw, nt) and its table entry."""
    start = time.process_time()
    nv, nw, nt = shape
    d = SpatialTele(nv, nw, nt)
    name, m = kernel_name(nv, nw, nt), d.m
    desc = f"telescopic spatial unit, {nv} v, {nw} w and {nt} twist modes"
    specs = energy_blocks(_block_specs, d, name, desc)
    V = d.elastic()
    K = [[sp.expand(sp.diff(V, a, b)) for b in d.eta] for a in d.eta]
    r, Jr, rdd, theta, dtheta, thetadd = d.tip()
    tip = tip_outputs(r, Jr, rdd, theta, dtheta, 'Jr') + [(f'thetadd[{i}]', thetadd[i]) for i in range(3)]
    P, B = [('const SpatialTelescopicParams&', 'p')], _bindings(d)
    specs += [
        KernelSpec(f'{name}_stiffness', P + [('const double*', 'z'), ('const double*', 'J'), ('const double*', 'dJ'),
                                             ('double*', 'K'), ('double*', 'dK')],
                   f"{desc}: K(l) ({m}x{m}) and dK/dl, written", B,
                   [(f'K[{i + m * j}]', K[i][j]) for j in range(m) for i in range(m)]
                   + [(f'dK[{i + m * j}]', d.d(K[i][j], d.l)) for j in range(m) for i in range(m)]),
        KernelSpec(f'{name}_tip', P + [('double', 'k'), ('const double*', 'z'), ('const double*', 'zd'),
                                       ('double*', 'r'), ('double*', 'Jr'), ('double*', 'rdd'), ('double*', 'theta'),
                                       ('double*', 'dtheta'), ('double*', 'thetadd')],
                   f"{desc}: the tip's r, its z-Jacobian Jr and rdd, the tip frame's angles theta, dtheta and "
                   "thetadd, written", B, tip),
    ]
    specs.insert(0, _integrals_spec(d, name))   # after the blocks: their J_k are registered as they are met
    derived = time.process_time()
    for spec in specs:
        render(spec)
    return dict(file=f'{name}.cpp', name=name, nv=nv, nw=nw, nt=nt, n=d.n, n_integrals=len(d.sh.J.items), specs=specs,
                stiffening=bool(nv + nw), derive_seconds=derived - start, seconds=time.process_time() - start)
