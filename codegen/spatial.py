"""Kernels of a fixed-length spatial unit's flexible body (SPATIAL.md S3, S4), in its frame F_k, and of
the flexible platform's (SPATIAL.md S2) in F_1 (SpatialPlatform, at the end).

A shape set (nv, nw, nt): bending v = sum_j phi_j(x/L) delta_j along y_k, w = sum_j phi_j(x/L)
delta_w_j along z_k (the clamped-free shapes of shapes.py), twist tau = sum_j psi_j(x/L) tau_j,
psi_j(xi) = sin((2j - 1) pi xi / 2) (shapes.py's clamped-free longitudinal shape).  A material
point is at rho0(xi) = (L xi, v, w) with the line mass m/L on [0, L] and the tip's point mass
m_tip at xi = 1; twist moves no mass and carries the rotary term 1/2 int iota (omega_x + tau')^2 dx.

Integrands are polynomials in xi and placeholder symbols for the shapes' values and derivatives at
xi (and the foreshortening's inner integrals G_ij(xi) = int_0^xi phi_i' phi_j'); line_integral maps
every monomial to its exact integral on [0, 1] (integrals.py, 50 digits).
"""
import time
from functools import lru_cache

import sympy as sp

from emit import KernelSpec, render
from integrals import Basis, Integrand, antiderivative, evaluate
from shapes import chop, longitudinal_mode, transverse_mode

# the catalogue: nv, nw in 0..4 (the planar catalogue's transverse counts), nt in 0..1, but the rigid unit;
# nv + nw + nt <= Workspace::kMaxEta = 2 kMaxModes + 1 (runtime/dynamics/flexsim/spatial/dynamics.hpp)
CATALOGUE = [(nv, nw, nt) for nv in range(5) for nw in range(5) for nt in range(2) if nv + nw + nt]

PARAMS = ('m', 'L', 'EI', 'EI_w', 'GJ', 'iota', 'm_tip')   # SpatialUnitParams' members
# the platform's: nv, nw in 0..4 (the planar platform's counts) but the rigid set
PLATFORM_CATALOGUE = [(nv, nw) for nv in range(5) for nw in range(5) if nv + nw]
PLATFORM_PARAMS = ('m', 'L', 'EI', 'EI_w')   # SpatialPlatformParams' members
XI = sp.Symbol('xi')


def kernel_name(nv, nw, nt):
    return f'spatial_unit_v{nv}_w{nw}_t{nt}'


def platform_kernel_name(nv, nw):
    return f'spatial_platform_v{nv}_w{nw}'


def _number(x):
    """An mpmath value as SymPy: exact when it is an integer (psi_j(1) = +-1), else 30 digits."""
    return sp.Integer(int(x)) if x == int(x) else sp.Float(x, 30)


def _cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def _dot(a, b):
    return sum((x * y for x, y in zip(a, b)), sp.Integer(0))


def _sum(shapes, q):
    """sum_j f_j q_j: a field from its shapes and modal amplitudes."""
    return sum((f * c for f, c in zip(shapes, q)), sp.Integer(0))


def second_rate(e, q, qd):
    """d^2 e/dq^2 (q', q'): e's second-order rate along q' (the tip's rdd)."""
    return sum((sp.diff(e, a, b) * da * db for a, da in zip(q, qd) for b, db in zip(q, qd)), sp.Integer(0))


def mass_matrix(T, u):
    """M = d^2 T/du^2 of the kinetic energy T, a quadratic form in the speeds u."""
    return sp.Matrix(len(u), len(u), lambda i, j: sp.expand(sp.diff(T, u[i], u[j])))


def boltzmann_hamel(M, u, dM):
    """b = (sum_k dM/dq_k q'_k) u + [omega x p_w + v x p_v; omega x p_v; -u^T dM/dq u / 2], p = M u, for
    the speeds u = (omega, v, q') and dM = dM/dq_k of the body's internal coordinates q."""
    n, U = len(u), sp.Matrix(u)
    p = M * U
    b = sum((dMk * qd for dMk, qd in zip(dM, u[6:])), sp.zeros(n, n)) * U
    gyro = [a + c for a, c in zip(_cross(u[0:3], p[0:3]), _cross(u[3:6], p[3:6]))]
    gyro += _cross(u[0:3], p[3:6])
    gyro += [-(U.T * dMk * U)[0] / 2 for dMk in dM]
    return [b[i] + gyro[i] for i in range(n)]


class Shapes:
    """Placeholders of the bending shapes phi_j (orders 0..orders - 1), the twist shapes psi_j (0..1)
    and G_ij at xi, and their exact integrals.  bc: the bending shapes' ends ('cf' a unit's, 'ff' the
    platform's); G_ij(xi) = int_x0^xi phi_i' phi_j' (x0 = 0 on a unit, 1/2 the platform's centre)."""

    def __init__(self, nb, nt, bc='cf', x0=0, orders=3):
        self.bend = [transverse_mode(bc, j) for j in range(1, nb + 1)]
        self.twist = [longitudinal_mode('cf', j) for j in range(1, nt + 1)]
        self.modes = {m.key: m for m in self.bend + self.twist}
        self.x0 = x0
        self.phi = [[sp.Symbol(f'phi{o}_{j}') for j in range(nb)] for o in range(orders)]
        self.psi = [[sp.Symbol(f'psi{o}_{j}') for j in range(nt)] for o in range(2)]
        self.factor = {}
        for o, row in enumerate(self.phi):
            self.factor.update({s: (m, o) for s, m in zip(row, self.bend)})
        for o, row in enumerate(self.psi):
            self.factor.update({s: (m, o) for s, m in zip(row, self.twist)})
        self.G = {(i, j): sp.Symbol(f'G_{i}_{j}') for i in range(nb) for j in range(i, nb)}
        self.G_pair = {s: ij for ij, s in self.G.items()}
        self.gens = [XI] + list(self.factor) + list(self.G_pair)

    def g(self, i, j):
        return self.G[(min(i, j), max(i, j))]

    @lru_cache(maxsize=None)
    def _monomial(self, power, factors):
        """int_0^1 xi^p prod f(xi) dxi (50 digits)."""
        anti = antiderivative(Integrand(power, factors), self.modes)
        return chop(evaluate(anti, self.modes, 1) - evaluate(anti, self.modes, 0))

    def G_origin(self, ij):
        """int_0^x0 phi_i' phi_j' (50 digits), which G_ij leaves out."""
        anti = antiderivative(Integrand(0, ((self.bend[ij[0]], 1), (self.bend[ij[1]], 1))), self.modes)
        return chop(evaluate(anti, self.modes, self.x0) - evaluate(anti, self.modes, 0))

    def _G_integral(self, power, ij):
        """int_0^1 xi^p G_ij by parts: (G_ij(1) - int xi^(p+1) phi_i' phi_j') / (p + 1), G_ij(1) from x0."""
        f = ((self.bend[ij[0]], 1), (self.bend[ij[1]], 1))
        if self.x0:
            return (self._monomial(0, f) - self.G_origin(ij) - self._monomial(power + 1, f)) / (power + 1)
        return (self._monomial(0, f) - self._monomial(power + 1, f)) / (power + 1)

    def terms(self, expr):
        """The monomials of a polynomial in the placeholders: (coefficient, the power of xi, the shape
        factors (mode, order), the G_ij's pair ij or None)."""
        for monom, coeff in sp.Poly(sp.expand(expr), *self.gens).terms():
            power, factors, gs = monom[0], [], []
            for gen, e in zip(self.gens[1:], monom[1:]):
                (gs if gen in self.G_pair else factors).extend([gen] * e)
            if gs:
                assert len(gs) == 1 and not factors, "the foreshortening enters linearly, times xi^p only"
                yield coeff, power, (), self.G_pair[gs[0]]
            else:
                yield coeff, power, tuple(self.factor[s] for s in factors), None

    def g_form(self, pairs, scale):
        """sum over the pairs (q, q2) of amplitudes (v's, w's) of sum_ij G_ij q_i q2_j scale."""
        total = sp.Integer(0)
        for q, q2 in pairs:
            for i in range(len(q)):
                for j in range(len(q)):
                    total += self.g(i, j) * q[i] * (q2[j] * scale)
        return total

    def line_integral(self, expr):
        """int_0^1 expr dxi of a polynomial in the placeholders (at most one G a term)."""
        total = []
        for coeff, power, factors, ij in self.terms(expr):
            value = self._G_integral(power, ij) if ij is not None else self._monomial(power, factors)
            if value != 0:
                total.append(coeff * _number(value))
        return sp.Add(*total)

    def at_tip(self, expr):
        """expr at xi = 1: phi_j(1) = 1, the slopes and G_ij(1) as numbers."""
        values = {XI: 1}
        for s, (m, o) in self.factor.items():
            values[s] = 1 if (m.family == 'v' and o == 0) else _number(m.value(1, o))
        for (i, j), s in self.G.items():
            values[s] = _number(self._monomial(0, ((self.bend[i], 1), (self.bend[j], 1))))
        return sp.expand(expr.xreplace(values))


class SpatialUnit:
    """The derivation of one shape set: T0, T_c, K, the tip and the mass moments."""

    def __init__(self, nv, nw, nt, shapes=None, params=PARAMS):
        self.nv, self.nw, self.nt = nv, nw, nt
        self.n = 6 + nv + nw + nt
        self.sh = shapes or Shapes(max(nv, nw), nt)
        self.p = {name: sp.Symbol(name, positive=True) for name in params}
        self.eta = [sp.Symbol(f'eta{i}') for i in range(self.n - 6)]
        self.etad = [sp.Symbol(f'etad{i}') for i in range(self.n - 6)]
        self.u = [sp.Symbol(f'u{i}') for i in range(self.n)]
        self.k = sp.Symbol('k')
        self.dv, self.dw = self.eta[:nv], self.eta[nv:nv + nw]
        self.tau = self.eta[nv + nw:]

    # ----- the body -------------------------------------------------------------------------
    def rho0(self, etad=False):
        """rho0(xi) = (x(xi), v, w), or (etad) its rate (0, v', w') in the modal rates etad."""
        sh = self.sh
        q = self.u[6:] if etad else self.eta
        v, w = _sum(sh.phi[0], q[:self.nv]), _sum(sh.phi[0], q[self.nv:self.nv + self.nw])
        return [sp.Integer(0) if etad else self.x(), v, w]

    def x(self):
        """The material point's abscissa in the body's frame: L xi on [0, L]."""
        return self.p['L'] * XI

    def c(self, rate=False):
        """c(xi) = 1/(2L) sum delta_i delta_j G_ij (v and w), or (rate) its time derivative."""
        L, nv, nw = self.p['L'], self.nv, self.nw
        if rate:
            return self.sh.g_form(((self.dv, self.u[6:6 + nv]), (self.dw, self.u[6 + nv:6 + nv + nw])), 1 / L)
        return self.sh.g_form(((self.dv, self.dv), (self.dw, self.dw)), 1 / (2 * L))

    def line_and_tip(self, density):
        """int density dm over the line mass plus the tip's point mass (density a polynomial in xi)."""
        return self.p['m'] * self.sh.line_integral(density) + self.p['m_tip'] * self.sh.at_tip(density)

    def kinetic(self):
        """T0 = 1/2 int |v + omega x rho0 + rho0'|^2 dm + 1/2 int iota (omega_x + tau')^2 dx, the
        latter with twist modes only (SPATIAL.md S3: only twisting material has rotary inertia)."""
        om, vel = self.u[0:3], self.u[3:6]
        V = [a + b + c for a, b, c in zip(vel, _cross(om, self.rho0()), self.rho0(etad=True))]
        T = self.line_and_tip(_dot(V, V) / 2)
        if not self.nt:
            return T
        twist = om[0] + _sum(self.sh.psi[0], self.u[6 + self.nv + self.nw:])
        return T + self.p['iota'] * self.p['L'] * self.sh.line_integral(twist ** 2 / 2)

    def foreshortening_kinetic(self):
        """T_c = - int (v + omega x (x e_x)) . (omega x (c e_x) + c' e_x) dm (MODEL.md §2a: c, c'
        times the frame's rigid motion only)."""
        om, vel = self.u[0:3], self.u[3:6]
        ex = [sp.Integer(1), sp.Integer(0), sp.Integer(0)]
        rigid = [a + b for a, b in zip(vel, _cross(om, [self.x(), 0, 0]))]
        shift = [a * self.c() + b * self.c(rate=True) for a, b in zip(_cross(om, ex), ex)]
        return -self.line_and_tip(_dot(rigid, shift))

    def mass_matrix(self, T):
        return mass_matrix(T, self.u)

    def bias(self, M):
        """The Boltzmann-Hamel terms with eta the internal coordinates."""
        return boltzmann_hamel(M, self.u, [M.diff(e) for e in self.eta])

    def stiffness(self):
        """K = diag(EI int phi''^2 / L^3, EI_w int phi''^2 / L^3, GJ int psi'^2 / L)."""
        sh, P = self.sh, self.p
        K = [P['EI'] / P['L'] ** 3 * sh.line_integral(f ** 2) for f in sh.phi[2][:self.nv]]
        K += [P['EI_w'] / P['L'] ** 3 * sh.line_integral(f ** 2) for f in sh.phi[2][:self.nw]]
        return K + [P['GJ'] / P['L'] * sh.line_integral(f ** 2) for f in sh.psi[1]]

    def moments(self, stiffening):
        """h = int rho dm, S = int rho rho^T dm (line and tip) to second order in eta; stiffening: the
        foreshortening's additions alone (h_x -= int c dm, S_xx -= 2 int x c dm)."""
        if stiffening:
            c, x = self.c(), self.x()
            h = [-self.line_and_tip(c), sp.Integer(0), sp.Integer(0)]
            S = sp.zeros(3, 3)
            S[0, 0] = -2 * self.line_and_tip(x * c)
        else:
            rho = self.rho0()
            h = [self.line_and_tip(r) for r in rho]
            S = sp.Matrix(3, 3, lambda i, j: self.line_and_tip(rho[i] * rho[j]))
        return h, S

    def tip(self):
        """r = (L - k c(L), v(L), w(L)), theta = (v'(L), w'(L), tau(L)); J, dtheta their eta-Jacobians,
        rdd = d^2 r/deta^2 (eta', eta')."""
        sh, L = self.sh, self.p['L']
        rho = self.rho0()
        c = sh.at_tip(self.c())
        r = [sh.at_tip(rho[0]) - self.k * c, sh.at_tip(rho[1]), sh.at_tip(rho[2])]
        slope = [sh.at_tip(_sum(sh.phi[1], qs) / L) for qs in (self.dv, self.dw)]
        theta = slope + [sh.at_tip(_sum(sh.psi[0], self.tau))]
        J = [[sp.diff(ri, e) for e in self.eta] for ri in r]
        rdd = [second_rate(ri, self.eta, self.etad) for ri in r]
        dtheta = [[sp.diff(t, e) for e in self.eta] for t in theta]
        return r, J, rdd, theta, dtheta


# ----- the kernels (emit.py's KernelSpec) -------------------------------------------------------
def _bindings(d):
    out = [(s, f'p.{name}') for name, s in d.p.items()]
    out += [(s, f'eta[{i}]') for i, s in enumerate(d.eta)] + [(s, f'etad[{i}]') for i, s in enumerate(d.etad)]
    return out + [(s, f'u[{i}]') for i, s in enumerate(d.u)] + [(d.k, 'k')]


def _moment_outputs(d, h, S):
    m = d.n - 6
    out = [(f'h[{i}]', h[i]) for i in range(3)] + [(f'S[{i + 3 * j}]', S[i, j]) for j in range(3) for i in range(3)]
    out += [(f'dh[{i + 3 * k}]', sp.diff(h[i], d.eta[k])) for k in range(m) for i in range(3)]
    return out + [(f'dS[{i + 3 * j + 9 * k}]', sp.diff(S[i, j], d.eta[k])) for k in range(m)
                  for j in range(3) for i in range(3)]


def tip_outputs(r, J, rdd, theta, dtheta, J_name='J'):
    """The tip kernel's outputs: r, its Jacobian J (column-major, 3 x the coordinates), rdd, theta, dtheta."""
    cols = range(len(J[0]))
    out = [(f'r[{i}]', r[i]) for i in range(3)] + [(f'{J_name}[{i + 3 * k}]', J[i][k]) for k in cols for i in range(3)]
    out += [(f'rdd[{i}]', rdd[i]) for i in range(3)] + [(f'theta[{i}]', theta[i]) for i in range(3)]
    return out + [(f'dtheta[{i + 3 * k}]', dtheta[i][k]) for k in cols for i in range(3)]


def energy_blocks(block_specs, d, name, desc):
    """block_specs (mass, bias, moments) of the body d's kinetic energy and, with bending modes, of its
    foreshortening's, in this order (a telescopic unit registers its J_k as they are met)."""
    specs = block_specs(d, name, desc, d.kinetic(), stiffening=False)
    if d.nv + d.nw:
        specs += block_specs(d, f'{name}_stiffening', f"foreshortening (MODEL.md §2a) of the {desc}",
                             d.foreshortening_kinetic(), stiffening=True)
    return specs


def _block_specs(d, name, what, T, stiffening):
    """mass, bias and moments of the kinetic energy T (T0, or the foreshortening's T_c)."""
    P = [('const SpatialUnitParams&', 'p'), ('const double*', 'eta')]
    M = d.mass_matrix(T)
    mass = KernelSpec(f'{name}_mass', P + [('double*', 'M')],
                      f"{what}: M(eta) = d^2 T/du^2, added (column-major {d.n}x{d.n})", _bindings(d),
                      [(f'M[{i + d.n * j}]', M[i, j]) for j in range(d.n) for i in range(d.n)], accumulate=True)
    bias = KernelSpec(f'{name}_bias', P + [('const double*', 'u'), ('double*', 'b')],
                      f"{what}: the Boltzmann-Hamel velocity terms of M(eta), added", _bindings(d),
                      [(f'b[{i}]', e) for i, e in enumerate(d.bias(M))], accumulate=True)
    h, S = d.moments(stiffening)
    moments = KernelSpec(f'{name}_moments', P + [('double*', 'h'), ('double*', 'S'), ('double*', 'dh'),
                                                 ('double*', 'dS')],
                         f"{what}: the mass moments h, S about D_k and their eta-derivatives, added",
                         _bindings(d), _moment_outputs(d, h, S), accumulate=True)
    return [mass, bias, moments]


def spatial_group(shape):
    """The kernels of one catalogue entry (nv, nw, nt) and its table entry."""
    start = time.process_time()
    nv, nw, nt = shape
    d = SpatialUnit(nv, nw, nt)
    name = kernel_name(nv, nw, nt)
    desc = f"fixed-length spatial unit, {nv} v, {nw} w and {nt} twist modes"
    specs = energy_blocks(_block_specs, d, name, desc)
    K = d.stiffness()
    specs.append(KernelSpec(f'{name}_stiffness', [('const SpatialUnitParams&', 'p'), ('double*', 'K')],
                            f"{desc}: the diagonal of K, written", _bindings(d),
                            [(f'K[{i}]', e) for i, e in enumerate(K)]))
    outputs = tip_outputs(*d.tip())
    specs.append(KernelSpec(
        f'{name}_tip', [('const SpatialUnitParams&', 'p'), ('double', 'k'), ('const double*', 'eta'),
                        ('const double*', 'etad'), ('double*', 'r'), ('double*', 'J'), ('double*', 'rdd'),
                        ('double*', 'theta'), ('double*', 'dtheta')],
        f"{desc}: the tip's position r, its eta-Jacobian J and rdd, the tip frame's angles theta and dtheta, written",
        _bindings(d), outputs))
    derived = time.process_time()
    for spec in specs:
        render(spec)
    return dict(file=f'{name}.cpp', name=name, nv=nv, nw=nw, nt=nt, n=d.n, specs=specs, stiffening=bool(nv + nw),
                derive_seconds=derived - start, seconds=time.process_time() - start)


# ----- the flexible platform (SPATIAL.md S2) ------------------------------------------------------
class SpatialPlatform(SpatialUnit):
    """The platform's flexible body in F_1: the free-free beam on [-L/2, L/2] (x = L (xi - 1/2)),
    v = sum_j phi_j delta_p_j along y_1, w = sum_j phi_j delta_w_p_j along z_1 in the free-free shapes
    normalised to 1 at x = +L/2, the line mass m/L, no tip mass, no twist (the hub is the runtime's
    rigid inertia).  The foreshortening is measured from the centre outward (MODEL.md §2a):
    sgn(x) c(x) = 1/(2L) sum delta_i delta_j (G_ij(xi) - G_ij(1/2)), G_ij here from x0 = 1/2."""

    def __init__(self, nv, nw):
        super().__init__(nv, nw, 0, Shapes(max(nv, nw), 0, bc='ff', x0=sp.Rational(1, 2), orders=4),
                         PLATFORM_PARAMS)
        self.s = sp.Symbol('s')

    def x(self):
        return self.p['L'] * (XI - sp.Rational(1, 2))

    def line_and_tip(self, density):
        return self.p['m'] * self.sh.line_integral(density)

    def d_ds(self, e):
        """d/ds at fixed eta of an expression in s and the placeholders at xi = s/L + 1/2:
        d phi_o/ds = phi_(o+1)/L, d G_ij/ds = phi1_i phi1_j / L."""
        sh, L = self.sh, self.p['L']
        out = sp.diff(e, self.s)
        for o in range(len(sh.phi) - 1):
            out += sum((sp.diff(e, f) * g / L for f, g in zip(sh.phi[o], sh.phi[o + 1])), sp.Integer(0))
        for (i, j), G in sh.G.items():
            out += sp.diff(e, G) * sh.phi[1][i] * sh.phi[1][j] / L
        return sp.expand(out)

    def point(self):
        """The platform's point at the runtime abscissa s: r = (s - k c(s), v(s), w(s)) and the
        attachment frame's angles theta = (v'(s), w'(s), 0) (C_1 R_z(theta_0) R_y(-theta_1), SPATIAL.md
        S3), in the placeholders at xi; their eta- and s-derivatives (the tip's outputs, and what a
        mobile base needs: r_s, r_ss, J_s = dJ/ds, theta_s, theta_ss, dtheta_s = d(dtheta)/ds)."""
        sh, L = self.sh, self.p['L']
        rho = self.rho0()
        r = [self.s - self.k * self.c(), rho[1], rho[2]]
        theta = [_sum(sh.phi[1], qs) / L for qs in (self.dv, self.dw)]
        theta.append(sp.Integer(0))
        m = self.n - 6
        J = [[sp.diff(ri, e) for e in self.eta] for ri in r]
        rdd = [second_rate(ri, self.eta, self.etad) for ri in r]
        dtheta = [[sp.diff(t, e) for e in self.eta] for t in theta]
        r_s = [self.d_ds(ri) for ri in r]
        theta_s = [self.d_ds(t) for t in theta]
        out = {'r': r, 'J': [J[i][k] for k in range(m) for i in range(3)], 'rdd': rdd, 'theta': theta,
               'dtheta': [dtheta[i][k] for k in range(m) for i in range(3)], 'r_s': r_s,
               'r_ss': [self.d_ds(e) for e in r_s],
               'J_s': [self.d_ds(J[i][k]) for k in range(m) for i in range(3)], 'theta_s': theta_s,
               'theta_ss': [self.d_ds(e) for e in theta_s],
               'dtheta_s': [self.d_ds(dtheta[i][k]) for k in range(m) for i in range(3)]}
        return out

    def point_locals(self, outputs):
        """xi = s/L + 1/2 and the placeholders the outputs use, in the bounded basis values at xi
        (integrals.Basis: exp(lam (xi - 1)), exp(-lam xi), cos, sin; G_ij from 1/2)."""
        sh = self.sh
        used = set().union(*(sp.sympify(e).free_symbols for e in outputs))
        xi = sp.Symbol('xi', real=True)
        basis = Basis('bp', xi, sh.modes)
        defs = []
        for o, row in enumerate(sh.phi):
            defs += [(f, basis.mode_value(mode, o)) for f, mode in zip(row, sh.bend) if f in used]
        for (i, j), G in sh.G.items():
            if G in used:
                anti = antiderivative(Integrand(0, ((sh.bend[i], 1), (sh.bend[j], 1))), sh.modes)
                origin = evaluate(anti, sh.modes, sh.x0)
                defs.append((G, basis.realize(anti) - sp.Float(origin, 30)))
        return [(xi, self.s / self.p['L'] + sp.Rational(1, 2))] + sorted(basis.used.items(),
                                                                         key=lambda kv: kv[0].name) + defs


def _platform_bindings(d):
    return _bindings(d) + [(d.s, 's')]


def spatial_platform_group(shape):
    """The kernels of one platform shape set (nv, nw) and its table entry."""
    start = time.process_time()
    nv, nw = shape
    d = SpatialPlatform(nv, nw)
    name = platform_kernel_name(nv, nw)
    desc = f"flexible spatial platform, {nv} v and {nw} w free-free modes"
    P = 'const SpatialPlatformParams&'
    specs = energy_blocks(_block_specs, d, name, desc)   # nv + nw > 0: with the foreshortening's
    specs.append(KernelSpec(f'{name}_stiffness', [(P, 'p'), ('double*', 'K')],
                            f"{desc}: the diagonal of K, written", _bindings(d),
                            [(f'K[{i}]', e) for i, e in enumerate(d.stiffness())]))
    pt = d.point()
    outputs = [(f'{key}[{i}]', e) for key in POINT_OUTPUTS for i, e in enumerate(pt[key])]
    specs.append(KernelSpec(
        f'{name}_point', [(P, 'p'), ('double', 'k'), ('double', 's'), ('const double*', 'eta'),
                          ('const double*', 'etad')] + [('double*', key) for key in POINT_OUTPUTS],
        f"{desc}: the point at x = s, its eta- and s-derivatives, written", _platform_bindings(d), outputs,
        locals=d.point_locals([e for _, e in outputs])))
    for spec in specs:
        spec.params = [(P if t == 'const SpatialUnitParams&' else t, n) for t, n in spec.params]
    derived = time.process_time()
    for spec in specs:
        render(spec)
    return dict(file=f'{name}.cpp', name=name, nv=nv, nw=nw, n=d.n, specs=specs,
                derive_seconds=derived - start, seconds=time.process_time() - start)


# the point kernel's outputs, in its signature's order (SpatialPlatformPointFn)
POINT_OUTPUTS = ('r', 'J', 'rdd', 'theta', 'dtheta', 'r_s', 'r_ss', 'J_s', 'theta_s', 'theta_ss', 'dtheta_s')
