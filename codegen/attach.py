"""Velocity-transformation blocks of one parent -> child attachment (MODEL.md §2, §4).

The child's frame origin and joint angle are a function of the parent's
coordinates z_p = (a, [psi], delta, eps, [l]) and of the child's joint
coordinates (d_x, d_y, alpha):

    D_c   = D_p + g,   g = T(psi_p) [x_a + u_p(x_a), v_p(x_a) + d_y]
    theta = psi_p + v_p'(x_a) + alpha          (eta_c, or psi_c for a rigid joint)

with x_a = l_p + d_x on a unit (the paper's l_{i-1} + d_i) and x_a = d_x = s on
the platform (the mobile base).  The blocks are

    B     = d(g, theta)/d(d_x, d_y, alpha)      (the child's R_i, 3x3 part)
    RC    = d(g, theta)/d q~_p                  (the paper's R^C_{i-1}, 3 x n_p)
    gamma = sum_ab d^2(g, theta)/dy_a dy_b y'_a y'_b     ((R^V' q')_c = gamma + RC (R^V' q')_p)

On units the offset d is always specified to zero, so after differentiation
the shape functions are evaluated at the tip x_a = l_p (constants).

With stiffening (MODEL.md §2a) the attachment point moves inward by the parent's foreshortening
C(x_a) (bodies.Derivation.foreshortening at x_a): the additive blocks are those of
g = -T(psi_p) [C(x_a), 0] alone (theta is unchanged), scaled by the flag of the parent's
material at x_a.  They are exact in C: the child's kinetic energy through D_child then also holds
terms of third and fourth order in the parent's modal coordinates, which a velocity
transformation cannot leave out (docs/accuracy.md).
"""
import sympy as sp

from bodies import Derivation, _number
from integrals import Basis, Integrand, antiderivative, evaluate


def _mode_function(mode, order, xi_expr, modes):
    b = Basis('tmp', sp.Symbol('xi_tmp'), modes)
    expr = b.mode_value(mode, order)
    expr = expr.subs({sym: d for sym, d in b.used.items()})
    return expr.subs(sp.Symbol('xi_tmp'), xi_expr)


class AttachDerivation:
    def __init__(self, parent_type, stiffening=False):
        self.pt = parent_type
        self.stiffening = stiffening
        self.d = Derivation(parent_type, stiffening=stiffening)

    def derive(self):
        """The blocks of MODEL.md §2 as SymPy expressions (self.out), in four steps: the
        attachment point, the offset g and angle theta of the child, their derivatives, and the
        values of the foreshortening's placeholders."""
        d = self.d
        dx, dy, alpha = sp.symbols('dx dy alpha', real=True)
        dxt, dyt, alphat = sp.symbols('dx_t dy_t alpha_t', real=True)
        joint, joint_t = [dx, dy, alpha], [dxt, dyt, alphat]
        xa, xi_a = self._attachment_point(dx)
        if self.stiffening:
            G, ploc, theta_rel = self._foreshortening()
        else:
            G = {}
            ploc, theta_rel = self._offset(xa, xi_a, dy, alpha)
        c, s = sp.cos(d.psi), sp.sin(d.psi)
        g = [c * ploc[0] - s * ploc[1], s * ploc[0] + c * ploc[1]]
        f = [g[0], g[1], (0 if self.stiffening else d.psi) + theta_rel]
        B, RC, gamma = self._blocks(f, G, xi_a, joint, joint_t)
        values, local_defs = self._placeholder_values(G, xi_a)

        def fix(e):
            if self.pt.kind == 'unit':
                e = e.subs(dx, 0)
            return e.xreplace(values) if values else e

        self.out = {
            'g': [fix(e) for e in g],
            'ploc': [fix(e) for e in ploc],
            'theta_rel': fix(theta_rel),
            'B': [[fix(e) for e in row] for row in B],
            'RC': [[fix(e) for e in row] for row in RC],
            'gamma': [sp.expand(fix(e)) for e in gamma],
            'joint': joint, 'joint_t': joint_t, 'locals': local_defs,
        }
        return self.out

    def _attachment_point(self, dx):
        """x_a on the parent (s on the platform, l_p + d_x on a unit) and xi_a = x_a / L on the
        shapes' interval."""
        L = self.d.length
        if self.pt.kind == 'platform':
            return dx, dx / L + sp.Rational(1, 2)
        return L + dx, (L + dx) / L

    def _offset(self, xa, xi_a, dy, alpha):
        """g in the parent's frame, [x_a + u_p(x_a), v_p(x_a) + d_y], and theta - psi_p =
        v_p'(x_a) + alpha (kept relative: psi_p may be large)."""
        d = self.d
        u = sum((_mode_function(m, 0, xi_a, d.modes) * e for m, e in zip(d.lmodes, d.eps)), sp.Integer(0))
        v = sum((_mode_function(m, 0, xi_a, d.modes) * q for m, q in zip(d.tmodes, d.delta)), sp.Integer(0))
        slope = sum((_mode_function(m, 1, xi_a, d.modes) * q for m, q in zip(d.tmodes, d.delta)), sp.Integer(0)) / d.length
        return [xa + u, v + dy], slope + alpha

    def _foreshortening(self):
        """The foreshortening's shift alone, g = -T(psi_p) [k C(x_a), 0] with
        C(x_a) = 1/(2L) sum delta_j delta_k (G_jk(xi_a) - G_jk(xi_0)), its G_jk(xi_a) and their
        xi-derivatives as placeholders G[jk][o] (k the flag of the parent's material at x_a)."""
        d, pt = self.d, self.pt
        L = d.length
        x0 = sp.Rational(1, 2) if pt.kind == 'platform' else 0
        G, C = {}, sp.Integer(0)
        for ma in d.tmodes:
            for mb in d.tmodes:
                if ma.index > mb.index:
                    continue
                jk = (ma.index, mb.index)
                G[jk] = [sp.Symbol(f'Ga{o}_{jk[0]}_{jk[1]}') for o in range(4)]
                w = (1 if ma.index == mb.index else 2) * d.delta[ma.index - 1] * d.delta[mb.index - 1] / (2 * L)
                G0 = d.G_constant(jk, x0) if x0 else 0
                C += w * (G[jk][0] - G0)
        flag = d.p['k_d'] if pt.kind == 'unit' and pt.telescopic else d.p['k_s']
        return G, [-flag * C, sp.Integer(0)], sp.Integer(0)

    def _blocks(self, f, G, xi_a, joint, joint_t):
        """B = df/d(joint), RC = df/dq~_p and gamma = sum_ab d^2 f/dy_a dy_b y'_a y'_b."""
        d = self.d
        y = [q for q in d.z] + joint
        yt = [d.vel[q] for q in d.z] + joint_t
        # Total derivatives, through the placeholders G[jk][o] = d^o G_jk/dxi^o at xi_a (its chain
        # rule dG[o]/dy = G[o+1] dxi_a/dy): SymPy differentiates a polynomial in them, not the
        # closed forms of G and of the mode shapes at xi_a, which are put in after (fill) and
        # cost most of the generation time of a large shape set when differentiated as such.
        dxi = {y: sp.diff(xi_a, y) for y in set(d.q) | set(joint)}

        def diff(e, y):
            out = sp.diff(e, y)
            if dxi.get(y, 0) != 0:
                used = e.free_symbols
                for Gj in G.values():
                    if Gj[3] in used:
                        raise AssertionError("a third xi-derivative of G at the attachment point")
                    out += sum((sp.diff(e, Gj[o]) * Gj[o + 1] for o in range(3) if Gj[o] in used),
                               sp.Integer(0)) * dxi[y]
            return out

        B = [[diff(fi, qj) for qj in joint] for fi in f]
        # B = [P 0; b 0 1]: the runtime inverts it blockwise (kinematics.cpp); the foreshortening
        # adds to P only
        if self.stiffening:
            assert all(B[i][j] == 0 for i, j in ((0, 2), (1, 2), (2, 0), (2, 1), (2, 2))), B
        else:
            assert B[0][2] == 0 and B[1][2] == 0 and B[2][1] == 0 and B[2][2] == 1, B
        RC = [[diff(fi, qj) for qj in d.q] for fi in f]
        # g and theta do not depend on D_p = q~_p[0:2]: the O(N) passes take RC[:, 0:2] + [I; 0]
        # (dD_c/dD_p, d theta/dD_p) as known and multiply by the other columns only
        assert all(row[0] == 0 and row[1] == 0 for row in RC), RC
        first = [sum((diff(fi, ya) * ta for ya, ta in zip(y, yt)), sp.Integer(0)) for fi in f]
        gamma = [sum((diff(fo, ya) * ta for ya, ta in zip(y, yt)), sp.Integer(0)) for fo in first]
        return B, RC, gamma

    def _placeholder_values(self, G, xi_a):
        """The placeholders' values: G_jk, phi_j' phi_k' and (phi_j' phi_k')' at xi_a.  On a unit
        (at the tip, xi_a = 1) numbers, put in; on the platform (xi_a = d_x/L + 1/2) the kernel's
        named values, in the bounded basis values at xi_a, each computed once ahead of the outputs."""
        d, pt = self.d, self.pt
        values, local_defs = {}, []
        if G and pt.kind == 'platform':
            xa = sp.Symbol('xa', real=True)
            basis = Basis('ba', xa, d.modes)
            for (a, b), Gj in G.items():
                ma, mb = d.modes[('v', a)], d.modes[('v', b)]
                anti = antiderivative(Integrand(0, [(ma, 1), (mb, 1)]), d.modes)
                p1 = [basis.mode_value(m, 1) for m in (ma, mb)]
                p2 = [basis.mode_value(m, 2) for m in (ma, mb)]
                local_defs += [(Gj[0], basis.realize(anti) - _number(evaluate(anti, d.modes, 0))),
                               (Gj[1], sp.expand(p1[0] * p1[1])),
                               (Gj[2], sp.expand(p2[0] * p1[1] + p1[0] * p2[1]))]
            local_defs = [(xa, xi_a)] + sorted(basis.used.items(), key=lambda kv: kv[0].name) + local_defs
        for (a, b), Gj in G.items():
            if pt.kind == 'unit':
                ma, mb = d.modes[('v', a)], d.modes[('v', b)]
                v1 = [_number(m.value(1, 1)) for m in (ma, mb)]
                v2 = [_number(m.value(1, 2)) for m in (ma, mb)]
                values.update({Gj[0]: d.G_constant((a, b), 1), Gj[1]: v1[0] * v1[1],
                               Gj[2]: v2[0] * v1[1] + v1[0] * v2[1]})
        return values, local_defs
