#!/usr/bin/python3
"""flexsim code generator: derives the per-body kernels and writes generated/.

    /usr/bin/python3 codegen/generate.py --out generated [--modes 0-4] [--long 0-1] [--jobs 2]

For every transverse mode count s in --modes and longitudinal count r in --long it
emits one C++ file per shape set (platform; fixed-length unit; telescopic unit),
holding the length-dependent shape integrals, the body blocks of every variant
(rigid or flexible joint, with or without payload) and the attachment blocks of
that body as a parent, plus a registry that the runtime looks kernels up in.
Output is deterministic: same inputs, same bytes.
"""
import argparse
import multiprocessing
import os
import sys

import jinja2
import sympy as sp

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from attach import AttachDerivation          # noqa: E402
from bodies import Derivation, PlatformType, UnitType  # noqa: E402
from emit import KernelSpec, render          # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))

PARAM_CODE = {
    'm_s': 'p.slewing.m', 'L_s': 'p.slewing.L', 'EI_s': 'p.slewing.EI', 'EA_s': 'p.slewing.EA',
    'm_d': 'p.deployable.m', 'L_d': 'p.deployable.L', 'EI_d': 'p.deployable.EI', 'EA_d': 'p.deployable.EA',
    'm_J': 'p.m_J', 'J_R': 'p.J_R', 'K': 'p.K', 'm_tip': 'p.m_tip', 'J_tip': 'p.J_tip',
}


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


def _describe(bt):
    if bt.kind == 'platform':
        return f"free-free platform, {bt.s} transverse and {bt.r} longitudinal modes"
    return (f"{'telescopic' if bt.telescopic else 'fixed-length'} unit, {bt.s} transverse and {bt.r} "
            f"longitudinal modes, {'flexible' if bt.flex_joint else 'rigid'} joint"
            f"{', payload' if bt.payload else ''}")


def _coord_names(d):
    return [str(q) for q in d.q]


def body_kernels(bt):
    d = Derivation(bt)
    out = d.derive()
    n = len(d.q)
    trig, trig_bindings = _trig(d)
    base = _param_bindings(d) + _z_bindings(d) + trig_bindings + _j_bindings(d)
    coords = ', '.join(_coord_names(d))
    desc = _describe(bt)
    specs = []
    outputs = []
    epilogue = []
    for i in range(n):
        for j in range(i, n):
            outputs.append((f'M[{i + n * j}]', out['M'][i][j]))
            if j > i:
                epilogue.append(f'M[{j + n * i}] = M[{i + n * j}];')
    outputs += [(f'h[{i}]', e) for i, e in enumerate(out['h'])]
    outputs += [(f'dVe[{i}]', e) for i, e in enumerate(out['dVe'])]
    specs.append(KernelSpec(
        f'{bt.name}_dynamics',
        [('const BodyParams&', 'p'), ('const double*', 'J'), ('const double*', 'dJ'), ('const double*', 'z'),
         ('const double*', 'cs'), ('const double*', 'zd'), ('double*', 'M'), ('double*', 'h'), ('double*', 'dVe')],
        f"{desc}.\n// q~ = ({coords}); z = q~[2:].  Mass block M~ (column-major {n}x{n}), "
        "velocity terms h = d/dt(dT/dq~') - dT/dq~ at zero accelerations, elastic gradient dVe/dq~.",
        base, outputs, epilogue, substitutions=trig))
    grav = base + [(d.Dx, 'D[0]'), (d.Dy, 'D[1]'), (out['mu'], 'mu')]
    specs.append(KernelSpec(
        f'{bt.name}_gravity_gradient',
        [('const BodyParams&', 'p'), ('double', 'mu'), ('const double*', 'J'), ('const double*', 'dJ'),
         ('const double*', 'D'), ('const double*', 'z'), ('const double*', 'cs'), ('double*', 'V'), ('double*', 'dV')],
        f"{desc}.\n// Gravity-gradient potential about D (second order in the body's extent): "
        "V = tidal part (V_g + mu m/|D|), dV = dV_g/dq~ (monopole included).",
        grav, [('V[0]', out['Vtidal'])] + [(f'dV[{i}]', e) for i, e in enumerate(out['dVg'])], substitutions=trig))
    unif = base + [(d.Dx, 'D[0]'), (d.Dy, 'D[1]'), (out['g'], 'g')]
    specs.append(KernelSpec(
        f'{bt.name}_gravity_uniform',
        [('const BodyParams&', 'p'), ('double', 'g'), ('const double*', 'J'), ('const double*', 'dJ'),
         ('const double*', 'D'), ('const double*', 'z'), ('const double*', 'cs'), ('double*', 'V'), ('double*', 'dV')],
        f"{desc}.\n// Uniform field g along -y: V = g (m D_y + S_y), dV = dV/dq~.",
        unif, [('V[0]', out['Vu'])] + [(f'dV[{i}]', e) for i, e in enumerate(out['dVu'])], substitutions=trig))
    specs.append(KernelSpec(
        f'{bt.name}_energy',
        [('const BodyParams&', 'p'), ('const double*', 'J'), ('const double*', 'z'), ('const double*', 'cs'),
         ('const double*', 'zd'), ('BodyEnergy*', 'e')],
        f"{desc}.\n// T = m |D'|^2 / 2 + D'.p_rel + T_int;  V_e elastic energy.",
        base, [('e->m', out['m']), ('e->p_rel[0]', out['prel'][0]), ('e->p_rel[1]', out['prel'][1]),
               ('e->T_int', out['Tint']), ('e->V_e', out['Ve'])], substitutions=trig))
    meta = dict(name=bt.name, kind='Unit' if bt.kind == 'unit' else 'Platform', s=bt.s, r=bt.r,
                telescopic=bt.telescopic, flex_joint=bt.flex_joint, payload=bt.payload, n=n,
                n_integrals=len(d.integral_definitions()), coords=_coord_names(d))
    keys = [k for k in d.J._index]
    return specs, meta, keys, d


def integrals_kernel(set_name, d):
    defs = d.integral_definitions()
    sub = {}
    for seg in d.segments:
        for basis in (seg.lo_basis, seg.hi_basis):
            if basis is not None:
                sub.update(basis.used)
    lim = dict(d.limit_defs)
    outputs = []
    for k, (sym, value, dsym, deriv) in enumerate(defs):
        outputs.append((f'J[{k}]', value.xreplace(sub).xreplace(lim)))
        outputs.append((f'dJ[{k}]', deriv.xreplace(sub).xreplace(lim)))
    bindings = _param_bindings(d) + [(d.l_var, 'l')]
    return KernelSpec(
        f'{set_name}_integrals',
        [('const BodyParams&', 'p'), ('double', 'l'), ('double*', 'J'), ('double*', 'dJ')],
        f"Length-dependent shape integrals J_k(l) = int xi^p f f' dxi over the slewing [0, L_s/l] and "
        f"deployable [1 - L_d/l, 1] segments,\n// closed form in bounded exponentials; dJ_k = dJ_k/dl "
        f"(integrand at the moving limit). {len(defs)} integrals.",
        bindings, outputs)


def attach_kernel(set_name, parent_type):
    ad = AttachDerivation(parent_type)
    out = ad.derive()
    d = ad.d
    n = len(d.q)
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
            outputs.append((f'a->RC[{i + 3 * j}]', out['RC'][i][j]))
    outputs += [(f'a->gamma[{i}]', e) for i, e in enumerate(out['gamma'])]
    where = 'at s = d_x on the platform axis' if parent_type.kind == 'platform' else 'at the tip (d = 0)'
    return KernelSpec(
        f'{set_name}_attach',
        [('const BodyParams&', 'p'), ('const double*', 'z'), ('const double*', 'cs'), ('const double*', 'zd'),
         ('const double*', 'jq'), ('const double*', 'jqd'), ('Attachment*', 'a')],
        f"Attachment of a child {where} of this body; jq = (d_x, d_y, alpha).\n"
        f"// g = D_child - D_parent, theta_rel = theta - psi_parent, B = d(g, theta)/d(jq), RC = d(g, theta)/dq~_parent "
        f"(column-major 3x{n}),\n// gamma = second-order velocity terms of (g, theta).",
        bindings, outputs, substitutions=trig), n


def build_group(job):
    kind, s, r, tele = job
    if kind == 'platform':
        set_name = f'platform_s{s}_r{r}'
        types = [PlatformType(s, r)]
    else:
        set_name = f"unit_s{s}_r{r}_{'tele' if tele else 'fixed'}"
        types = [UnitType(s, r, tele, flex, payload) for flex in (False, True) for payload in (False, True)]
    specs, metas = [], []
    keys0, d0 = None, None
    for bt in types:
        ks, meta, keys, d = body_kernels(bt)
        if keys0 is None:
            keys0, d0 = keys, d
        elif keys != keys0:
            raise AssertionError(f"{bt.name}: shape integrals differ from its shape set")
        meta['integrals'] = f'{set_name}_integrals' if meta['n_integrals'] else None
        meta['set'] = set_name
        specs.extend(ks)
        metas.append(meta)
    if d0.integral_definitions():
        specs.insert(0, integrals_kernel(set_name, d0))
    attach_metas = []
    for bt in types:
        if bt.payload:
            continue      # a payload adds no coordinates: same attachment as without
        aname = set_name if kind == 'platform' else f"{set_name}_{'flex' if bt.flex_joint else 'rigid'}"
        aspec, n_parent = attach_kernel(aname, bt)
        specs.append(aspec)
        attach_metas.append(dict(name=f'{aname}_attach', kind='Unit' if kind == 'unit' else 'Platform', s=s, r=r,
                                 telescopic=tele, flex_joint=bt.flex_joint, n_parent=n_parent))
    for spec in specs:
        render(spec)
    return dict(file=f'{set_name}.cpp', set=set_name, specs=specs, bodies=metas, attach=attach_metas)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--out', required=True, help='output folder (generated/)')
    ap.add_argument('--modes', default='0-4', help='transverse mode counts, e.g. 0-4 or 1,3')
    ap.add_argument('--long', default='0-1', help='longitudinal mode counts, e.g. 0-1')
    ap.add_argument('--jobs', type=int, default=os.cpu_count() or 1)
    args = ap.parse_args(argv)
    modes, longs = parse_range(args.modes), parse_range(args.long)
    jobs = []
    for s in modes:
        for r in longs:
            jobs.append(('platform', s, r, False))
            jobs.append(('unit', s, r, False))
            jobs.append(('unit', s, r, True))
    if args.jobs > 1:
        with multiprocessing.Pool(args.jobs) as pool:
            groups = pool.map(build_group, jobs, chunksize=1)
    else:
        groups = [build_group(j) for j in jobs]

    command = (f"/usr/bin/python3 codegen/generate.py --out generated --modes {args.modes} --long {args.long}")
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(os.path.join(HERE, 'templates')),
                             undefined=jinja2.StrictUndefined, trim_blocks=True, lstrip_blocks=True,
                             keep_trailing_newline=True)
    max_n = max(m['n'] for g in groups for m in g['bodies'])
    max_j = max([m['n_integrals'] for g in groups for m in g['bodies']] + [1])
    ctx = dict(command=command, groups=groups, max_n=max_n, max_j=max_j, modes=modes, longs=longs)

    files = {}
    for g in groups:
        files[os.path.join('src', g['file'])] = env.get_template('kernels.cpp.jinja').render(
            template='kernels.cpp.jinja', group=g, **ctx)
    files[os.path.join('src', 'kernels_internal.hpp')] = env.get_template('kernels_internal.hpp.jinja').render(
        template='kernels_internal.hpp.jinja', **ctx)
    files[os.path.join('src', 'registry.cpp')] = env.get_template('registry.cpp.jinja').render(
        template='registry.cpp.jinja', **ctx)
    files[os.path.join('include', 'flexsim', 'kernels.hpp')] = env.get_template('kernels.hpp.jinja').render(
        template='kernels.hpp.jinja', **ctx)
    files['sources.cmake'] = env.get_template('sources.cmake.jinja').render(template='sources.cmake.jinja', **ctx)
    files['README.md'] = env.get_template('README.md.jinja').render(template='README.md.jinja', **ctx)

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
    total_ops = sum(s.ops for g in groups for s in g['specs'])
    print(f"flexsim codegen: {len(files)} files, {sum(len(g['bodies']) for g in groups)} body kernels, "
          f"{sum(len(g['attach']) for g in groups)} attachment kernels, {total_ops} operations -> {out}")


if __name__ == '__main__':
    main()
