#!/usr/bin/python3
"""flexsim code generator: derives the per-body kernels and writes generated/.

    /usr/bin/python3 codegen/generate.py --out generated [--modes 0-4] [--long 0-1] [--jobs 2]
    /usr/bin/python3 codegen/generate.py --set unit_s6_r0_fixed --out FOLDER   (one shape set, on demand)

For every transverse mode count s in --modes and longitudinal count r in --long it
emits one C++ file per shape set (platform; fixed-length unit; telescopic unit),
holding the length-dependent shape integrals, the body kernels and the attachment
blocks of that body as a parent, plus a registry that the runtime looks kernels
up in; and the spatial model's fixed-length unit kernels (codegen/spatial.py: one
file per shape set of its catalogue, the flexible platform's spatial_platform_*.cpp and the telescopic
unit's spatial_tele_*.cpp (codegen/spatial_tele.py) likewise, and their registry spatial_registry.cpp).  Each shape set is derived once: a unit without its payload, whose mass block,
velocity terms and energy (m_tip, J_tip at the tip) are separate additive kernels, and
its gravity a kernel of the unit with it, that the runtime calls only for a unit that
carries one; its joint (rigid, or flexible with the rotor angle eta
ahead of psi) is added by the wrappers of kernels_internal.hpp, which call the shape
set's kernels with the coordinates after the joint shifted by
f = 0 or 1.  Output is deterministic: same inputs, same bytes; generated/catalogue.json
records hashes of the inputs (codegen/, arguments) and of every output
(tests/codegen_fresh.py checks them).
"""
import argparse
import hashlib
import json
import multiprocessing
import os
import re
import sys
import time

import jinja2
import mpmath
import sympy as sp

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from attach import AttachDerivation          # noqa: E402
from bodies import Derivation, PlatformType, UnitType  # noqa: E402
from emit import KernelSpec, render          # noqa: E402
from spatial import CATALOGUE as SPATIAL_CATALOGUE, spatial_group  # noqa: E402
from spatial import PLATFORM_CATALOGUE, spatial_platform_group  # noqa: E402
from spatial_tele import CATALOGUE as SPATIAL_TELE_CATALOGUE, spatial_tele_group  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))

PARAM_CODE = {
    'm_s': 'p.slewing.m', 'L_s': 'p.slewing.L', 'EI_s': 'p.slewing.EI', 'EA_s': 'p.slewing.EA',
    'm_d': 'p.deployable.m', 'L_d': 'p.deployable.L', 'EI_d': 'p.deployable.EI', 'EA_d': 'p.deployable.EA',
    'k_s': 'p.slewing.stiffening', 'k_d': 'p.deployable.stiffening',
    'm_J': 'p.m_J', 'J_R': 'p.J_R', 'K': 'p.K', 'm_tip': 'p.m_tip', 'J_tip': 'p.J_tip',
}


# A unit's catalogue entry (a joint, f = 0 rigid or 1 flexible) as functions over its shape set's
# kernels: suffix, C++ parameters, the joint wrapper of kernels_internal.hpp it calls, its arguments.
# Defined in the shape set's file, where the compiler may inline a small kernel into them (its
# indices then constant in f).
ENTRY_FUNCTIONS = [
    ('dynamics', 'const BodyParams& p, const double* J, const double* dJ, const double* z, const double* cs, '
     'const double* zd, double* M, double* h, double* dVe', 'unit_dynamics<{set}_dynamics, {n}, {f}>',
     'p, J, dJ, z, cs, zd, M, h, dVe'),
    ('locked_dynamics', 'const BodyParams& p, const double* J, const double* dJ, const double* z, const double* cs, '
     'const double* zd, double* M, double* h, double* dVe', 'unit_dynamics<{set}_locked_dynamics, {n}, {f}>',
     'p, J, dJ, z, cs, zd, M, h, dVe'),   # telescopic shape sets only
    ('gravity_gradient', 'const BodyParams& p, double field, const double* J, const double* dJ, const double* D, '
     'const double* z, const double* cs, double* V, double* dV', 'unit_gravity<{set}_gravity_gradient, {f}>',
     'p, field, J, dJ, D, z, cs, V, dV'),
    ('gravity_uniform', 'const BodyParams& p, double field, const double* J, const double* dJ, const double* D, '
     'const double* z, const double* cs, double* V, double* dV', 'unit_gravity<{set}_gravity_uniform, {f}>',
     'p, field, J, dJ, D, z, cs, V, dV'),
    ('energy', 'const BodyParams& p, const double* J, const double* z, const double* cs, const double* zd, '
     'BodyEnergy* e', 'unit_energy<{set}_energy, {f}>', 'p, J, z, cs, zd, e'),
    ('attach', 'const BodyParams& p, const double* z, const double* cs, const double* zd, const double* jq, '
     'const double* jqd, Attachment* a', 'unit_attach<{set}_attach, {f}>', 'p, z, cs, zd, jq, jqd, a'),
    ('relative_angle', 'const BodyParams& p, const double* z, const double* jq, double* theta_rel',
     'unit_relative_angle<{set}_relative_angle, {f}>', 'p, z, jq, theta_rel'),
    ('locked_attach', 'const BodyParams& p, const double* z, const double* cs, const double* zd, const double* jq, '
     'const double* jqd, Attachment* a', 'unit_attach<{set}_locked_attach, {f}>', 'p, z, cs, zd, jq, jqd, a'),
    # telescopic shape sets only
    ('payload_dynamics', 'const BodyParams& p, const double* z, const double* cs, const double* zd, double* M, '
     'double* h', 'payload_dynamics<{set}_payload_dynamics, {f}>', 'p, z, cs, zd, M, h'),
    ('with_payload_gravity_gradient', 'const BodyParams& p, double field, const double* J, const double* dJ, '
     'const double* D, const double* z, const double* cs, double* V, double* dV',
     'unit_gravity<{set}_with_payload_gravity_gradient, {f}>', 'p, field, J, dJ, D, z, cs, V, dV'),
    ('with_payload_gravity_uniform', 'const BodyParams& p, double field, const double* J, const double* dJ, '
     'const double* D, const double* z, const double* cs, double* V, double* dV',
     'unit_gravity<{set}_with_payload_gravity_uniform, {f}>', 'p, field, J, dJ, D, z, cs, V, dV'),
    ('payload_energy', 'const BodyParams& p, const double* z, const double* cs, const double* zd, BodyEnergy* e',
     'payload_energy<{set}_payload_energy, {f}>', 'p, z, cs, zd, e'),
]


def parse_range(text):
    if '-' in text:
        lo, hi = text.split('-')
        return list(range(int(lo), int(hi) + 1))
    return [int(v) for v in text.split(',')]


def _param_bindings(d):
    return [(sym, PARAM_CODE[name]) for name, sym in d.p.items()]


def _z_bindings(d, zname='z', zdname='zd'):
    out = []
    for k, q in enumerate(d.z):
        out.append((q, f'{zname}[{k}]'))
        out.append((d.vel[q], f'{zdname}[{k}]'))
    return out


def _trig(d):
    """cos psi and sin psi of the body's angle as inputs cs = (cos psi, sin psi): the runtime
    computes them once per body for its dynamics, gravity and energy kernels and for its
    child's attachment."""
    c, s = sp.symbols('cos_psi sin_psi', real=True)
    return {sp.cos(d.psi): c, sp.sin(d.psi): s}, [(c, 'cs[0]'), (s, 'cs[1]')]


def _j_bindings(d):
    out = []
    for k, (sym, _, dsym, _) in enumerate(d.integral_definitions()):
        out.append((sym, f'J[{k}]'))
        out.append((dsym, f'dJ[{k}]'))
    return out


def _describe(bt, payload=False):
    if bt.kind == 'platform':
        return f"free-free platform, {bt.s} transverse and {bt.r} longitudinal modes"
    return (f"{'telescopic' if bt.telescopic else 'fixed-length'} unit, {bt.s} transverse and {bt.r} "
            "longitudinal modes" + ("" if payload else ", without its payload and the joint's rotor and spring"))


def _coord_names(d):
    return [str(q) for q in d.q]


def _index(d):
    """C++ index in the caller's q~ of this shape set's coordinate k: a unit's kernels take f = 1
    when a flexible joint puts the rotor angle eta at q~[2], ahead of psi."""
    unit = d.bt.kind == 'unit'
    return lambda k: f'{k} + f' if unit and k >= 2 else f'{k}'


def body_kernels(bt):
    d = Derivation(bt)
    d.derive()
    n = len(d.q)
    unit = bt.kind == 'unit'
    trig, trig_bindings = _trig(d)
    base = _param_bindings(d) + _z_bindings(d) + trig_bindings + _j_bindings(d)
    desc = _describe(bt)
    specs = _block_kernels(d, d.out, bt.name, desc, base, trig, payload=False)
    if bt.telescopic:
        specs.insert(1, locked_dynamics_kernel(d, specs[0]))
    if unit:
        specs += _block_kernels(d, d.payload_out, f'{bt.name}_payload',
                                f"payload (m_tip, J_tip at the tip) of the {_describe(bt, payload=True)}, added to the unit's blocks",
                                base, trig, payload=True)
    meta = dict(name=bt.name, kind='Unit' if unit else 'Platform', s=bt.s, r=bt.r,
                telescopic=bt.telescopic, n=n, n_integrals=len(d.integral_definitions()), coords=_coord_names(d))
    return specs, meta, d


def locked_dynamics_kernel(d, dyn):
    """The dynamics kernel `dyn` of a telescopic unit at l' = 0: a locked length, or one held between
    its ramps (most scenes), does no work for the terms of the deployment rate, which are more than
    half of the velocity terms h (the runtime calls it when l' is exactly 0; M~ and dVe do not
    depend on l')."""
    zero = {d.vel[d.l_var]: 0}
    return KernelSpec(f'{d.bt.name}_locked_dynamics', dyn.params,
                      dyn.comment + "\n// At l' = 0 (a locked length, or one held between ramps): the terms in l' left out.",
                      dyn.bindings, [(lhs, sp.sympify(e).xreplace(zero)) for lhs, e in dyn.outputs], dyn.epilogue,
                      substitutions=dyn.substitutions)


def _block_kernels(d, out, name, desc, base, trig, payload):
    """The dynamics, gravity and energy kernels of the blocks `out` (Derivation.derive).  A payload's
    (payload=True) dynamics and energy kernels add to the unit's and take neither the shape integrals
    nor an elastic gradient, which do not depend on it; its gravity kernels are the unit's with the
    payload, called in place of the unit's."""
    bt = d.bt
    n = len(d.q)
    unit = bt.kind == 'unit'
    ix = _index(d)
    ld = f'({n} + f)' if unit else f'{n}'
    fparam = [('int', 'f')] if unit else []
    coords = ', '.join(_coord_names(d))
    shift = ("; f = 1 puts q~[2:] one place further on in M, h, dVe (ahead of it the joint wrapper's eta)"
             if unit else "")
    integrals = [] if payload else [('const double*', 'J'), ('const double*', 'dJ')]
    specs = []
    outputs = []
    epilogue = []
    for i in range(n):
        for j in range(i, n):
            outputs.append((f'M[{ix(i)} + {ld} * ({ix(j)})]', out['M'][i][j]))
            if j > i and not (payload and out['M'][i][j] == 0):
                epilogue.append(f'M[{ix(j)} + {ld} * ({ix(i)})] = M[{ix(i)} + {ld} * ({ix(j)})];')
    outputs += [(f'h[{ix(i)}]', e) for i, e in enumerate(out['h'])]
    if payload:
        what = (f"{desc}.\n// q~ = ({coords}); z = q~[2:].  M~ += the payload's mass block, h += its velocity "
                f"terms (M~ column-major {n}x{n}{shift.replace(', dVe', '')}).")
        dyn_out = [('double*', 'M'), ('double*', 'h')]
    else:
        outputs += [(f'dVe[{ix(i)}]', e) for i, e in enumerate(out['dVe'])]
        what = (f"{desc}.\n// q~ = ({coords}); z = q~[2:].  Mass block M~ (column-major {n}x{n}), "
                f"velocity terms h = d/dt(dT/dq~') - dT/dq~ at zero accelerations, elastic gradient dVe/dq~{shift}.")
        dyn_out = [('double*', 'M'), ('double*', 'h'), ('double*', 'dVe')]
    specs.append(KernelSpec(
        f'{name}_dynamics',
        [('const BodyParams&', 'p')] + integrals + [('const double*', 'z'), ('const double*', 'cs'),
                                                    ('const double*', 'zd')] + fparam + dyn_out,
        what, base, outputs, epilogue, substitutions=trig, accumulate=payload))
    # gravity: a payload's is the unit's gravity with the payload (Derivation.derive), in place of the unit's
    gname = f'{d.bt.name}_with_payload' if payload else name
    gdesc = f"{_describe(bt, payload=True)}, with its payload (m_tip at the tip)" if payload else desc
    grav = base + [(d.Dx, 'D[0]'), (d.Dy, 'D[1]'), (out['mu'], 'mu')]
    gsig = [('const BodyParams&', 'p'), ('double', 'mu'), ('const double*', 'J'), ('const double*', 'dJ'),
            ('const double*', 'D'), ('const double*', 'z'), ('const double*', 'cs')] + fparam + \
        [('double*', 'V'), ('double*', 'dV')]
    specs.append(KernelSpec(
        f'{gname}_gravity_gradient', gsig,
        f"{gdesc}.\n// Gravity-gradient potential about D (second order in the body's extent): "
        "V = tidal part (V_g + mu m/|D|), dV = dV_g/dq~ (monopole included).",
        grav, [('V[0]', out['Vtidal'])] + [(f'dV[{ix(i)}]', e) for i, e in enumerate(out['dVg'])], substitutions=trig))
    unif = base + [(d.Dx, 'D[0]'), (d.Dy, 'D[1]'), (out['g'], 'g')]
    specs.append(KernelSpec(
        f'{gname}_gravity_uniform', [(t, 'g' if v == 'mu' else v) for t, v in gsig],
        f"{gdesc}.\n// Uniform field g along -y: V = g (m D_y + S_y), dV = dV/dq~.",
        unif, [('V[0]', out['Vu'])] + [(f'dV[{ix(i)}]', e) for i, e in enumerate(out['dVu'])], substitutions=trig))
    energy = [('e->m', out['m']), ('e->p_rel[0]', out['prel'][0]), ('e->p_rel[1]', out['prel'][1]),
              ('e->T_int', out['Tint'])] + ([] if payload else [('e->V_e', out['Ve'])])
    add = ' added' if payload else ''
    specs.append(KernelSpec(
        f'{name}_energy',
        [('const BodyParams&', 'p')] + ([] if payload else [('const double*', 'J')]) +
        [('const double*', 'z'), ('const double*', 'cs'), ('const double*', 'zd'), ('BodyEnergy*', 'e')],
        f"{desc}.\n// T = m |D'|^2 / 2 + D'.p_rel + T_int;  V_e elastic energy{add}.",
        base, energy, substitutions=trig, accumulate=payload))
    return specs


def stiffening_kernels(bt):
    """The additive kernels of the foreshortening (MODEL.md §2a) of a shape set with transverse
    modes: their own shape integrals, and M~, h, the gravity gradients and the energy pieces
    added (+=) to those of the body kernels, called for stiffened members only."""
    d = Derivation(bt, stiffening=True)
    out = d.derive()
    n = len(d.q)
    unit = bt.kind == 'unit'
    ix = _index(d)
    ld = f'({n} + f)' if unit else f'{n}'
    fparam = [('int', 'f')] if unit else []
    trig, trig_bindings = _trig(d)
    base = _param_bindings(d) + _z_bindings(d) + trig_bindings + _j_bindings(d)
    name = f'{bt.name}_stiffening'
    desc = f"Foreshortening (geometric stiffening, MODEL.md §2a) of the {_describe(bt)}: added to the body kernels"

    def nonzero(pairs):
        return [(lhs, e) for lhs, e in pairs if sp.sympify(e) != 0]
    outputs, epilogue = [], []
    for i in range(n):
        for j in range(i, n):
            if sp.sympify(out['M'][i][j]) != 0:
                outputs.append((f'M[{ix(i)} + {ld} * ({ix(j)})]', out['M'][i][j]))
                if j > i:
                    epilogue.append(f'M[{ix(j)} + {ld} * ({ix(i)})] = M[{ix(i)} + {ld} * ({ix(j)})];')
    outputs += nonzero([(f'h[{ix(i)}]', e) for i, e in enumerate(out['h'])])
    specs = [KernelSpec(
        f'{name}_dynamics',
        [('const BodyParams&', 'p'), ('const double*', 'J'), ('const double*', 'dJ'), ('const double*', 'z'),
         ('const double*', 'cs'), ('const double*', 'zd')] + fparam + [('double*', 'M'), ('double*', 'h')],
        f"{desc}.\n// M~ += the second-order mass terms, h += their velocity terms (J, dJ: {name}_integrals).",
        base, outputs, epilogue, substitutions=trig, accumulate=True)]
    gsig = [('const BodyParams&', 'p'), ('double', 'mu'), ('const double*', 'J'), ('const double*', 'dJ'),
            ('const double*', 'D'), ('const double*', 'z'), ('const double*', 'cs')] + fparam + \
        [('double*', 'V'), ('double*', 'dV')]
    grav = base + [(d.Dx, 'D[0]'), (d.Dy, 'D[1]'), (out['mu'], 'mu')]
    specs.append(KernelSpec(
        f'{name}_gravity_gradient', gsig, f"{desc}.\n// V += the foreshortening's gravity-gradient potential, dV += its gradient.",
        grav, nonzero([('V[0]', out['Vtidal'])] + [(f'dV[{ix(i)}]', e) for i, e in enumerate(out['dVg'])]),
        substitutions=trig, accumulate=True))
    unif = base + [(d.Dx, 'D[0]'), (d.Dy, 'D[1]'), (out['g'], 'g')]
    specs.append(KernelSpec(
        f'{name}_gravity_uniform', [(t, 'g' if v == 'mu' else v) for t, v in gsig],
        f"{desc}.\n// V += g S_y of the foreshortening, dV += its gradient.",
        unif, nonzero([('V[0]', out['Vu'])] + [(f'dV[{ix(i)}]', e) for i, e in enumerate(out['dVu'])]),
        substitutions=trig, accumulate=True))
    specs.append(KernelSpec(
        f'{name}_energy',
        [('const BodyParams&', 'p'), ('const double*', 'J'), ('const double*', 'z'), ('const double*', 'cs'),
         ('const double*', 'zd'), ('BodyEnergy*', 'e')],
        f"{desc}.\n// p_rel and T_int += the foreshortening's second-order terms.",
        base, nonzero([('e->p_rel[0]', out['prel'][0]), ('e->p_rel[1]', out['prel'][1]), ('e->T_int', out['Tint'])]),
        substitutions=trig, accumulate=True))
    specs.append(attach_kernel(name, bt, stiffening=True)[0])
    if d.integral_definitions():
        specs.insert(0, integrals_kernel(name, d))
    return specs, len(d.integral_definitions())


def integrals_kernel(set_name, d):
    defs = d.integral_definitions()
    # the moving limits xs, xd, then the basis values at them, each computed once
    local_defs = sorted(d.limit_defs.items(), key=lambda kv: kv[0].name)
    for seg in d.segments:
        for basis in (seg.lo_basis, seg.hi_basis):
            if basis is not None:
                local_defs += sorted(basis.used.items(), key=lambda kv: kv[0].name)
    outputs = []
    for k, (sym, value, dsym, deriv) in enumerate(defs):
        outputs.append((f'J[{k}]', value))
        outputs.append((f'dJ[{k}]', deriv))
    bindings = _param_bindings(d) + [(d.l_var, 'l')]
    return KernelSpec(
        f'{set_name}_integrals',
        [('const BodyParams&', 'p'), ('double', 'l'), ('double*', 'J'), ('double*', 'dJ')],
        f"Length-dependent shape integrals J_k(l) = int xi^p f f' dxi over the slewing [0, L_s/l] and "
        f"deployable [1 - L_d/l, 1] segments,\n// closed form in bounded exponentials; dJ_k = dJ_k/dl "
        f"(integrand at the moving limit). {len(defs)} integrals.",
        bindings, outputs, locals=local_defs)


def attach_kernel(set_name, parent_type, stiffening=False):
    ad = AttachDerivation(parent_type, stiffening)
    out = ad.derive()
    d = ad.d
    n = len(d.q)
    unit = parent_type.kind == 'unit'
    ix = _index(d)
    trig, trig_bindings = _trig(d)
    bindings = _param_bindings(d) + _z_bindings(d) + trig_bindings
    for k, (q, qt) in enumerate(zip(out['joint'], out['joint_t'])):
        bindings += [(q, f'jq[{k}]'), (qt, f'jqd[{k}]')]
    outputs = [('a->g[0]', out['g'][0]), ('a->g[1]', out['g'][1]),
               ('a->ploc[0]', out['ploc'][0]), ('a->ploc[1]', out['ploc'][1]),
               ('a->theta_rel', out['theta_rel'])]
    for i in range(3):
        for j in range(3):
            outputs.append((f'a->B[{i + 3 * j}]', out['B'][i][j]))
    for i in range(3):
        for j in range(n):
            outputs.append((f'a->RC[{i} + 3 * ({ix(j)})]', out['RC'][i][j]))
    outputs += [(f'a->gamma[{i}]', e) for i, e in enumerate(out['gamma'])]
    where = 'at s = d_x on the platform axis' if parent_type.kind == 'platform' else 'at the tip (d = 0)'
    # phi''(1) = 0 of a clamped-free mode leaves 1e-31 residues of an exact zero at the tip
    outputs = [(lhs, sp.sympify(e).xreplace({f: 0 for f in sp.sympify(e).atoms(sp.Float) if abs(f) < 1e-25}))
               for lhs, e in outputs]
    if stiffening:
        outputs = [(lhs, e) for lhs, e in outputs if e != 0]
        where += " (the foreshortening's additions, MODEL.md §2a, added to the attachment kernel's)"
    return KernelSpec(
        f'{set_name}_attach',
        [('const BodyParams&', 'p'), ('const double*', 'z'), ('const double*', 'cs'), ('const double*', 'zd'),
         ('const double*', 'jq'), ('const double*', 'jqd')] + ([('int', 'f')] if unit else []) + [('Attachment*', 'a')],
        f"Attachment of a child {where} of this body; jq = (d_x, d_y, alpha).\n"
        f"// g = D_child - D_parent, theta_rel = theta - psi_parent, B = d(g, theta)/d(jq), RC = d(g, theta)/dq~_parent "
        f"(column-major 3x{n}{', columns 2.. shifted by f' if unit else ''}),\n"
        "// gamma = second-order velocity terms of (g, theta).",
        bindings, outputs, substitutions=trig, locals=out['locals'], accumulate=stiffening), n


def relative_angle_kernel(att):
    """theta_rel of the attachment kernel `att` alone.  It reads neither cos psi nor sin psi of the
    parent, so the kinematics takes every body's angle first and their cosines and sines in one
    batch (runtime/dynamics/cos_sin.cpp) before the attachment kernels that need them."""
    (theta_rel,) = [e for lhs, e in att.outputs if lhs == 'a->theta_rel']
    name = att.name[:-len('_attach')] + '_relative_angle'
    return KernelSpec(name, [('const BodyParams&', 'p'), ('const double*', 'z'), ('const double*', 'jq'),
                             ('double*', 'theta_rel')],
                      "theta_rel = theta - psi_parent of the child, as in the attachment kernel " + att.name,
                      att.bindings, [('theta_rel[0]', theta_rel)])


def locked_attach_kernel(d, att):
    """The attachment kernel `att` of a telescopic parent at l' = 0 (as locked_dynamics_kernel): the
    velocity terms gamma without those of the deployment rate."""
    zero = {d.vel[d.l_var]: 0}
    return KernelSpec(f'{d.bt.name}_locked_attach', att.params,
                      att.comment + "\n// At the parent's l' = 0 (a locked length, or one held between ramps): the terms in l' left out.",
                      att.bindings, [(lhs, sp.sympify(e).xreplace(zero)) for lhs, e in att.outputs],
                      substitutions=att.substitutions)


def build_group(job):
    kind, s, r, tele = job
    start = time.process_time()   # CPU seconds: the machine may be shared
    bt = PlatformType(s, r) if kind == 'platform' else UnitType(s, r, tele)
    set_name = bt.name
    specs, meta, d = body_kernels(bt)
    meta['integrals'] = f'{set_name}_integrals' if meta['n_integrals'] else None
    if d.integral_definitions():
        specs.insert(0, integrals_kernel(set_name, d))
    aspec, n_parent = attach_kernel(set_name, bt)
    specs.append(aspec)
    specs.append(relative_angle_kernel(aspec))
    if tele:
        specs.append(locked_attach_kernel(d, aspec))
    stiff = None
    if s > 0:
        sspecs, n_sj = stiffening_kernels(bt)
        specs += sspecs
        stiff = dict(n_integrals=n_sj, integrals=f'{set_name}_stiffening_integrals' if n_sj else None)
    for e in [meta]:
        e['stiffening'] = stiff
    derived = time.process_time()
    for spec in specs:
        render(spec)
    # the catalogue's entries: the platform as it is, a unit with each joint (f = 0 rigid, 1 flexible)
    if kind == 'platform':
        entries = [dict(meta, name=set_name, flex_joint=False, f=0)]
    else:
        entries = [dict(meta, name=f"{set_name}_{'flex' if f else 'rigid'}", flex_joint=bool(f), f=f, n=meta['n'] + f)
                   for f in (0, 1)]
        for e in entries:
            e['functions'] = [dict(name=f"{e['name']}_{suffix}", params=params,
                                   call=call.format(set=set_name, n=meta['n'], f=e['f']), args=args)
                              for suffix, params, call, args in ENTRY_FUNCTIONS
                              if tele or suffix not in ('locked_dynamics', 'locked_attach')]
    # a unit's shape-set kernels are local to its file, but for the integrals and the foreshortening's
    # kernels (the registry's, which wraps the latter for each joint)
    local = set() if kind == 'platform' else {
        spec.name for spec in specs
        if spec.name != f'{set_name}_integrals' and not spec.name.startswith(f'{set_name}_stiffening')}
    return dict(file=f'{set_name}.cpp', set=set_name, kind=meta['kind'], n_core=meta['n'], specs=specs,
                local=sorted(local), entries=entries, seconds=time.process_time() - start,
                derive_seconds=derived - start, code_seconds=time.process_time() - derived)


def _hash_text(text):
    return hashlib.sha256(text.encode('utf-8')).hexdigest()


def fingerprint(command):
    """What the output depends on besides the command: the tools' versions, and a hash of both
    and of codegen/ (every .py and template)."""
    tools = f"sympy {sp.__version__}, mpmath {mpmath.__version__}, jinja2 {jinja2.__version__}"
    h = hashlib.sha256((command + '\n' + tools + '\n').encode('utf-8'))
    for root, dirs, files in os.walk(HERE):
        dirs[:] = sorted(x for x in dirs if x != '__pycache__')
        for name in sorted(files):
            if name.endswith(('.py', '.jinja')):
                path = os.path.join(root, name)
                h.update(os.path.relpath(path, HERE).encode('utf-8') + b'\0')
                with open(path, 'rb') as fh:
                    h.update(fh.read())
                h.update(b'\0')
    return dict(command=command, tools=tools, inputs=h.hexdigest())


def shape_set_job(name):
    """The build_group job of a shape set's name (PlatformType.name or UnitType.name), or ValueError."""
    m = re.fullmatch(r'(platform|unit)_s(\d+)_r(\d+)(_fixed|_tele)?', name)
    job = m and (m[1], int(m[2]), int(m[3]), m[4] == '_tele')
    bt = job and (PlatformType(job[1], job[2]) if job[0] == 'platform' else UnitType(job[1], job[2], job[3]))
    if not bt or bt.name != name:
        raise ValueError(f"{name}: not a shape set's name (platform_sS_rR, unit_sS_rR_fixed or unit_sS_rR_tele)")
    return job


def tool_files():
    """The installed files of the generator's tools (SymPy, mpmath, Jinja2), each with its size and
    time in ns: an entry built on demand is valid only while they are unchanged, which the runtime
    checks without starting Python (kernel_provider.cpp)."""
    lines = []
    for module in (sp, mpmath, jinja2):
        st = os.stat(module.__file__)
        lines.append(f"{os.path.abspath(module.__file__)} {st.st_size} {st.st_mtime_ns}")
    return '\n'.join(lines) + '\n'


def emit_set(name, out):
    """One shape set alone into the folder `out`, for the runtime's on-demand kernels
    (runtime/dynamics/kernel_provider.cpp): its kernels (NAME.cpp), their declarations
    (kernels_internal.hpp) and its tables (ondemand.cpp), compiled against the catalogue's
    include/flexsim/kernels.hpp, and the tools' files (tools.txt).  A progress line a stage on stderr."""
    g = build_group(shape_set_job(name))
    print(f"flexsim kernels: {name}: derivation {g['derive_seconds']:.1f} CPU s", file=sys.stderr, flush=True)
    start = time.process_time()
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(os.path.join(HERE, 'templates')),
                             undefined=jinja2.StrictUndefined, trim_blocks=True, lstrip_blocks=True,
                             keep_trailing_newline=True)
    ctx = dict(command=f"/usr/bin/python3 codegen/generate.py --set {name} --out FOLDER", groups=[g])
    files = {g['file']: 'kernels.cpp.jinja', 'kernels_internal.hpp': 'kernels_internal.hpp.jinja',
             'ondemand.cpp': 'ondemand.cpp.jinja'}
    os.makedirs(out, exist_ok=True)
    texts = {rel: env.get_template(template).render(template=template, group=g, **ctx)
             for rel, template in files.items()}
    texts['tools.txt'] = tool_files()
    for rel, text in texts.items():
        with open(os.path.join(out, rel), 'w', encoding='utf-8') as fh:
            fh.write(text)
    print(f"flexsim kernels: {name}: code {g['code_seconds'] + time.process_time() - start:.1f} CPU s "
          f"({sum(s.ops for s in g['specs'])} operations)", file=sys.stderr, flush=True)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--out', required=True, help='output folder (generated/)')
    ap.add_argument('--modes', default='0-4', help='transverse mode counts, e.g. 0-4 or 1,3')
    ap.add_argument('--long', default='0-1', help='longitudinal mode counts, e.g. 0-1')
    ap.add_argument('--jobs', type=int, default=os.cpu_count() or 1)
    ap.add_argument('--set', help='one shape set alone (e.g. unit_s6_r0_fixed) into --out, for the on-demand kernels')
    args = ap.parse_args(argv)
    if args.set:
        try:
            return emit_set(args.set, args.out)
        except ValueError as e:
            sys.exit(f"generate.py: --set {e}")
    modes, longs = parse_range(args.modes), parse_range(args.long)
    jobs = []
    for s in modes:
        for r in longs:
            jobs.append(('platform', s, r, False))
            jobs.append(('unit', s, r, False))
            jobs.append(('unit', s, r, True))
    # the largest shape sets first, so that the pool's workers finish together
    jobs.sort(key=lambda j: (-j[1], -j[2], -j[3]))
    start = time.time()
    if args.jobs > 1:
        with multiprocessing.Pool(args.jobs) as pool:
            groups = pool.map(build_group, jobs, chunksize=1)
            spatial = pool.map(spatial_group, SPATIAL_CATALOGUE, chunksize=1)
            spatial_platform = pool.map(spatial_platform_group, PLATFORM_CATALOGUE, chunksize=1)
            spatial_tele = pool.map(spatial_tele_group, SPATIAL_TELE_CATALOGUE, chunksize=1)
    else:
        groups = [build_group(j) for j in jobs]
        spatial = [spatial_group(shape) for shape in SPATIAL_CATALOGUE]
        spatial_platform = [spatial_platform_group(shape) for shape in PLATFORM_CATALOGUE]
        spatial_tele = [spatial_tele_group(shape) for shape in SPATIAL_TELE_CATALOGUE]
    groups.sort(key=lambda g: g['set'])

    command = (f"/usr/bin/python3 codegen/generate.py --out generated --modes {args.modes} --long {args.long}")
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(os.path.join(HERE, 'templates')),
                             undefined=jinja2.StrictUndefined, trim_blocks=True, lstrip_blocks=True,
                             keep_trailing_newline=True)
    entries = [e for g in groups for e in g['entries']]
    ctx = dict(command=command, groups=groups, spatial=spatial, spatial_platform=spatial_platform,
               spatial_tele=spatial_tele, modes=modes, longs=longs,
               make_command=f"make generate MODES={min(modes)}-{max(modes)} LONG={min(longs)}-{max(longs)}",
               min_n=min(e['n'] for e in entries), max_n=max(e['n'] for e in entries),
               max_j=max([e['n_integrals'] for e in entries] + [1]),
               max_sj=max([e['stiffening']['n_integrals'] for e in entries if e['stiffening']] + [1]))

    files = {}
    for g in groups:
        files[os.path.join('src', g['file'])] = env.get_template('kernels.cpp.jinja').render(
            template='kernels.cpp.jinja', group=g, **ctx)
    for g in spatial:
        files[os.path.join('src', g['file'])] = env.get_template('spatial_unit.cpp.jinja').render(
            template='spatial_unit.cpp.jinja', group=g, **ctx)
    for g in spatial_platform:
        files[os.path.join('src', g['file'])] = env.get_template('spatial_platform.cpp.jinja').render(
            template='spatial_platform.cpp.jinja', group=g, **ctx)
    for g in spatial_tele:
        files[os.path.join('src', g['file'])] = env.get_template('spatial_tele.cpp.jinja').render(
            template='spatial_tele.cpp.jinja', group=g, **ctx)
    for rel, name in ((os.path.join('src', 'kernels_internal.hpp'), 'kernels_internal.hpp.jinja'),
                      (os.path.join('src', 'spatial_registry.cpp'), 'spatial_registry.cpp.jinja'),
                      (os.path.join('src', 'registry.cpp'), 'registry.cpp.jinja'),
                      (os.path.join('include', 'flexsim', 'kernels.hpp'), 'kernels.hpp.jinja'),
                      (os.path.join('include', 'flexsim', 'spatial_kernels.hpp'), 'spatial_kernels.hpp.jinja'),
                      ('sources.cmake', 'sources.cmake.jinja'), ('README.md', 'README.md.jinja')):
        files[rel] = env.get_template(name).render(template=name, **ctx)
    # what codegen_fresh checks in seconds: the inputs' hash and every output's
    record = dict(fingerprint(command),
                  outputs={rel.replace(os.sep, '/'): _hash_text(text) for rel, text in sorted(files.items())})
    files['catalogue.json'] = json.dumps(record, indent=1, sort_keys=True) + '\n'

    out = os.path.abspath(args.out)
    for sub in ('src', os.path.join('include', 'flexsim')):
        os.makedirs(os.path.join(out, sub), exist_ok=True)
    stale = [os.path.join('src', f) for f in os.listdir(os.path.join(out, 'src'))]
    for rel in stale:
        if rel not in files:
            os.remove(os.path.join(out, rel))
    for rel, text in sorted(files.items()):
        path = os.path.join(out, rel)
        with open(path, 'w', encoding='utf-8') as fh:
            fh.write(text)
    total_ops = sum(s.ops for g in groups + spatial + spatial_platform + spatial_tele for s in g['specs'])
    lines = sum(text.count('\n') for rel, text in files.items() if rel.startswith('src'))
    slowest = max(groups, key=lambda g: g['seconds'])
    cpu = sum(g['seconds'] for g in groups)
    print(f"flexsim codegen: {len(files)} files ({lines} lines of C++ in src/), {len(groups)} shape sets, "
          f"{len(entries)} body kernels, {total_ops} operations -> {out} in {time.time() - start:.0f} s, "
          f"{cpu:.0f} CPU s in the shape sets (slowest {slowest['set']}: {slowest['seconds']:.0f} CPU s); "
          f"{len(spatial)} spatial unit kernels in {sum(g['seconds'] for g in spatial):.0f} CPU s, "
          f"{len(spatial_platform)} spatial platform kernels in {sum(g['seconds'] for g in spatial_platform):.0f} CPU s, "
          f"{len(spatial_tele)} telescopic in {sum(g['seconds'] for g in spatial_tele):.0f} CPU s")


if __name__ == '__main__':
    main()
