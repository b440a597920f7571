// Generated kernels against the independent reference (tests/reference_model.hpp): Gauss
// quadrature of the integrals of MODEL.md and exact Taylor-jet derivatives, for every body and
// attachment kernel of the catalogue at random properties and states; and every generated force
// against a finite-difference derivative of the generated energy.  A unit's payload (m_tip, J_tip)
// has kernels of its own, which the runtime adds to the unit's for a unit that carries one: every
// unit entry is tested without a payload and with one (its kernels plus the payload's, as the
// runtime sums them), the payload's kernels also alone (against the reference's difference with
// and without the payload), and a unit's own kernels must not read m_tip, J_tip.  The rigid- and
// flexible-joint entries of a shape set are its one derivation under the two joint wrappers of
// generated/src/kernels_internal.hpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "flexsim/kernel_provider.hpp"
#include "flexsim/kernels.hpp"
#include "reference_model.hpp"

namespace gen = flexsim::generated;
namespace ref = flexsim::reference;
using ref::Jet;
using ref::Real;

namespace {

// The kernels under test: the catalogue's, or (kernels_ondemand_test, which compiles this file a
// second time) those of one shape set built on demand into a fresh cache, the same checks.
#ifdef FLEXSIM_ONDEMAND_SET
const flexsim::kernels::KernelTables& tested() { return flexsim::kernels::load_shape_set(FLEXSIM_ONDEMAND_SET); }
gen::Span<gen::BodyKernel> tested_bodies() { return tested().bodies; }
gen::Span<gen::AttachKernel> tested_attachments() { return tested().attachments; }
gen::Span<gen::StiffeningKernel> tested_stiffening() { return tested().stiffening; }
#else
gen::Span<gen::BodyKernel> tested_bodies() { return gen::body_kernels(); }
gen::Span<gen::AttachKernel> tested_attachments() { return gen::attach_kernels(); }
gen::Span<gen::StiffeningKernel> tested_stiffening() { return gen::stiffening_kernels(); }
#endif

const gen::BodyKernel* tested_body(gen::BodyKind kind, int s, int r, bool telescopic, bool flex_joint) {
  for (const gen::BodyKernel& k : tested_bodies()) {
    if (k.kind == kind && k.s == s && k.r == r &&
        (kind == gen::BodyKind::Platform || (k.telescopic == telescopic && k.flex_joint == flex_joint))) {
      return &k;
    }
  }
  return nullptr;
}

constexpr double kTol = 1e-12;   // generated vs quadrature, relative

struct Case {
  gen::BodyParams p;
  ref::RefBody b;
  std::vector<double> q, qd;   // q~ and q~' (q~[0:2] = D)
};

double uniform(std::mt19937& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

Case random_case(const gen::BodyKernel& k, bool payload, std::mt19937& rng, bool orbit_D, double Dd_scale = 3.0) {
  Case c;
  ref::RefBody& b = c.b;
  b.platform = k.kind == gen::BodyKind::Platform;
  b.telescopic = k.telescopic;
  b.flex = k.flex_joint;
  b.payload = payload;
  b.s = k.s;
  b.r = k.r;
  auto seg = [&](gen::Segment& s, ref::Seg& rs, double Llo, double Lhi) {
    s.m = uniform(rng, 50, 500);
    s.L = uniform(rng, Llo, Lhi);
    s.EI = uniform(rng, 1e4, 1e7);
    s.EA = uniform(rng, 1e6, 1e9);
    rs = {s.m, s.L, s.EI, s.EA};
  };
  if (b.platform) {
    seg(c.p.slewing, b.sl, 20, 150);
    c.p.slewing.m *= 100;
    b.sl.m = c.p.slewing.m;
  } else {
    seg(c.p.slewing, b.sl, 3, 12);
    if (b.telescopic) seg(c.p.deployable, b.dp, 3, 12);
    c.p.m_J = uniform(rng, 0, 50);
    c.p.J_R = uniform(rng, 0, 20);
    c.p.K = b.flex ? uniform(rng, 1e2, 1e6) : 0;
    c.p.m_tip = b.payload ? uniform(rng, 1, 500) : 0;
    c.p.J_tip = b.payload ? uniform(rng, 0, 50) : 0;
    b.m_J = c.p.m_J;
    b.J_R = c.p.J_R;
    b.K = c.p.K;
    b.m_tip = c.p.m_tip;
    b.J_tip = c.p.J_tip;
  }
  const int n = k.n;
  c.q.assign(n, 0);
  c.qd.assign(n, 0);
  if (orbit_D) {
    const double ang = uniform(rng, -3.1, 3.1), rad = uniform(rng, 6.7e6, 7.2e6);
    c.q[0] = rad * std::cos(ang);
    c.q[1] = rad * std::sin(ang);
  } else {
    c.q[0] = uniform(rng, -20, 20);
    c.q[1] = uniform(rng, -20, 20);
  }
  c.qd[0] = uniform(rng, -Dd_scale, Dd_scale);
  c.qd[1] = uniform(rng, -Dd_scale, Dd_scale);
  c.q[2] = uniform(rng, -3.1, 3.1);
  c.qd[2] = uniform(rng, -1, 1);
  if (b.flex) {
    c.q[3] = c.q[2] + uniform(rng, -0.3, 0.3);
    c.qd[3] = uniform(rng, -1, 1);
  }
  for (int j = 0; j < b.s; ++j) {
    c.q[b.delta(j)] = uniform(rng, -0.5, 0.5);
    c.qd[b.delta(j)] = uniform(rng, -1, 1);
  }
  for (int j = 0; j < b.r; ++j) {
    c.q[b.eps(j)] = uniform(rng, -0.05, 0.05);
    c.qd[b.eps(j)] = uniform(rng, -0.1, 0.1);
  }
  if (b.telescopic) {
    const double lo = std::max(b.sl.L, b.dp.L), hi = b.sl.L + b.dp.L;
    c.q[b.lidx()] = uniform(rng, lo, hi);
    c.qd[b.lidx()] = uniform(rng, -1, 1);
  }
  return c;
}

// cs = (cos psi, sin psi), the kernels' input for the body's angle: psi = q~[2], or q~[3] after
// eta with a flexible joint.
std::array<double, 2> trig(bool flex_joint, const std::vector<double>& q) {
  const double psi = q[flex_joint ? 3 : 2];
  return {std::cos(psi), std::sin(psi)};
}

std::vector<Real> to_real(const std::vector<double>& v) { return std::vector<Real>(v.begin(), v.end()); }

// The blocks as the runtime sums them (body_terms.cpp, energy.cpp): a unit's kernels, then its
// payload's if it carries one; the gravity of a unit with a payload is its payload kernel's.
// locked = true: a telescopic unit's kernel at l' = 0 (BodyKernel::locked_dynamics) in place of
// `dynamics`, as body_terms.cpp calls it.
struct Eval {
  std::vector<double> J, dJ, M, h, dVe;
  explicit Eval(const gen::BodyKernel& k, const Case& c, bool locked = false)
      : J(std::max(k.n_integrals, 1)), dJ(std::max(k.n_integrals, 1)), M(k.n * k.n), h(k.n), dVe(k.n) {
    if (k.integrals) k.integrals(c.p, c.q[k.n - 1], J.data(), dJ.data());
    const auto cs = trig(k.flex_joint, c.q);
    (locked ? k.locked_dynamics : k.dynamics)(c.p, J.data(), dJ.data(), c.q.data() + 2, cs.data(), c.qd.data() + 2,
                                              M.data(), h.data(), dVe.data());
    if (c.b.payload) k.payload->dynamics(c.p, c.q.data() + 2, cs.data(), c.qd.data() + 2, M.data(), h.data());
  }
};

void energy(const gen::BodyKernel& k, bool payload, const gen::BodyParams& p, const double* J,
            const std::vector<double>& q, const std::vector<double>& qd, gen::BodyEnergy* e) {
  const auto cs = trig(k.flex_joint, q);
  k.energy(p, J, q.data() + 2, cs.data(), qd.data() + 2, e);
  if (payload) k.payload->energy(p, q.data() + 2, cs.data(), qd.data() + 2, e);
}

void gravity_gradient(const gen::BodyKernel& k, bool payload, const gen::BodyParams& p, double mu, const double* J,
                      const double* dJ, const std::vector<double>& q, double* V, double* dV) {
  const auto cs = trig(k.flex_joint, q);
  (payload ? k.payload->gravity_gradient : k.gravity_gradient)(p, mu, J, dJ, q.data(), q.data() + 2, cs.data(), V, dV);
}

void gravity_uniform(const gen::BodyKernel& k, bool payload, const gen::BodyParams& p, double g, const double* J,
                     const double* dJ, const std::vector<double>& q, double* V, double* dV) {
  const auto cs = trig(k.flex_joint, q);
  (payload ? k.payload->gravity_uniform : k.gravity_uniform)(p, g, J, dJ, q.data(), q.data() + 2, cs.data(), V, dV);
}

// max |a - b| over the components, each scaled by 1/sqrt(M_aa): mass-normalised coordinates make
// forces, torques and modal forces comparable.  Relative to the largest scaled reference
// component, or to `floor` where that is larger (a vector that is zero by symmetry must still
// agree to round-off of its natural size).
double scaled_error(const std::vector<double>& a, const std::vector<Real>& b, const std::vector<double>& M, int n,
                    double* ref_norm = nullptr, double floor = 0) {
  double err = 0, norm = 0;
  for (int i = 0; i < n; ++i) {
    const double s = 1 / std::sqrt(M[i + n * i]);
    err = std::max(err, static_cast<double>(std::fabs(a[i] - b[i])) * s);
    norm = std::max(norm, static_cast<double>(std::fabs(b[i])) * s);
  }
  if (ref_norm) *ref_norm = norm;
  const double scale = std::max(norm, floor);
  return scale > 0 ? err / scale : err;
}

// Natural size of a mass-normalised velocity term: sqrt(m) v^2 / length, v^2 = 2 T / m.
double h_floor(const ref::Kinetic& kin, const Case& c) {
  const double len = c.b.platform ? c.p.slewing.L : c.p.slewing.L + c.p.deployable.L;
  return 2 * static_cast<double>(kin.T_int) / (std::sqrt(static_cast<double>(kin.m)) * len);
}

/// A catalogue entry, with or without a payload.
struct BodyCase {
  int index;
  bool payload;
};

std::vector<BodyCase> body_cases() {
  std::vector<BodyCase> out;
  for (int i = 0; i < static_cast<int>(tested_bodies().size); ++i) {
    out.push_back({i, false});
    if (tested_bodies().data[i].kind == gen::BodyKind::Unit) out.push_back({i, true});
  }
  return out;
}

class BodyKernelTest : public ::testing::TestWithParam<BodyCase> {
 protected:
  const gen::BodyKernel& kernel() const { return tested_bodies().data[GetParam().index]; }
  bool payload() const { return GetParam().payload; }
  /// A random stream of its own for each test and case.
  std::mt19937 stream(int test) const { return std::mt19937(test + 2 * GetParam().index + (payload() ? 1 : 0)); }
  ref::Gauss gauss_{48};
};

// M~ entry by entry against the quadrature reference, each relative to sqrt(M_aa M_bb).
void expect_mass_block_matches(const std::vector<double>& M, const ref::Kinetic& kin, const gen::BodyKernel& k) {
  const int n = k.n;
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) {
      const double scale = std::sqrt(static_cast<double>(kin.M[a][a] * kin.M[b][b]));
      EXPECT_NEAR(M[a + n * b], static_cast<double>(kin.M[a][b]), kTol * scale)
          << k.name << " M(" << a << "," << b << ")";
    }
  }
}

TEST_P(BodyKernelTest, MassBlockAndVelocityTermsMatchQuadrature) {
  const gen::BodyKernel& k = kernel();
  std::mt19937 rng = stream(1000);
  for (int trial = 0; trial < 3; ++trial) {
    const Case c = random_case(k, payload(), rng, false);
    const Eval e(k, c);
    const ref::Kinetic kin = ref::kinetic(c.b, to_real(c.q), to_real(c.qd), gauss_);
    expect_mass_block_matches(e.M, kin, k);
    EXPECT_LT(scaled_error(e.h, kin.h, e.M, k.n, nullptr, h_floor(kin, c)), kTol) << k.name << " velocity terms";
  }
}

TEST_P(BodyKernelTest, VelocityTermsDoNotDependOnTheFrameVelocity) {
  // The reference's h is computed with an orbital frame velocity (7.7 km/s); the kernel never
  // sees D': they must still agree.
  const gen::BodyKernel& k = kernel();
  std::mt19937 rng = stream(2000);
  const Case c = random_case(k, payload(), rng, false, 7700.0);
  const Eval e(k, c);
  const ref::Kinetic kin = ref::kinetic(c.b, to_real(c.q), to_real(c.qd), gauss_);
  EXPECT_LT(scaled_error(e.h, kin.h, e.M, k.n, nullptr, h_floor(kin, c)), kTol) << k.name;
}

TEST_P(BodyKernelTest, EnergyPiecesMatchQuadrature) {
  const gen::BodyKernel& k = kernel();
  std::mt19937 rng = stream(3000);
  for (int trial = 0; trial < 3; ++trial) {
    const Case c = random_case(k, payload(), rng, false);
    const Eval e(k, c);
    gen::BodyEnergy en{};
    energy(k, payload(), c.p, e.J.data(), c.q, c.qd, &en);
    const ref::Kinetic kin = ref::kinetic(c.b, to_real(c.q), to_real(c.qd), gauss_);
    EXPECT_NEAR(en.m, static_cast<double>(kin.m), kTol * static_cast<double>(kin.m)) << k.name;
    const double pscale = std::sqrt(2 * static_cast<double>(kin.m * kin.T_int));   // momentum scale
    EXPECT_NEAR(en.p_rel[0], static_cast<double>(kin.p_rel[0]), kTol * pscale) << k.name;
    EXPECT_NEAR(en.p_rel[1], static_cast<double>(kin.p_rel[1]), kTol * pscale) << k.name;
    EXPECT_NEAR(en.T_int, static_cast<double>(kin.T_int), kTol * static_cast<double>(kin.T)) << k.name;
    const Jet Ve = ref::elastic(c.b, ref::line(to_real(c.q), std::vector<Real>(k.n, 0)), gauss_);
    EXPECT_NEAR(en.V_e, static_cast<double>(Ve.v), kTol * static_cast<double>(Ve.v) + 1e-300) << k.name;
  }
}

// The kernel of a telescopic unit at rest in l (l' = 0: a locked length, or one held between
// ramps), which leaves out the terms of l': against the quadrature reference at l' = 0, like the
// full kernel above, and against the full kernel there (the same terms, but for those that
// vanish: equal to round-off).  Units of fixed length and the platform have none.
TEST_P(BodyKernelTest, LockedLengthKernelMatchesQuadratureAtRest) {
  const gen::BodyKernel& k = kernel();
  if (!k.telescopic) {
    EXPECT_EQ(k.locked_dynamics, nullptr) << k.name;
    return;
  }
  ASSERT_NE(k.locked_dynamics, nullptr) << k.name;
  std::mt19937 rng = stream(1500);
  for (int trial = 0; trial < 3; ++trial) {
    Case c = random_case(k, payload(), rng, false);
    c.qd[c.b.lidx()] = 0;
    const Eval e(k, c, true), full(k, c);
    const ref::Kinetic kin = ref::kinetic(c.b, to_real(c.q), to_real(c.qd), gauss_);
    const int n = k.n;
    expect_mass_block_matches(e.M, kin, k);
    for (int a = 0; a < n; ++a) {
      for (int b = 0; b < n; ++b) {
        const double scale = std::sqrt(static_cast<double>(kin.M[a][a] * kin.M[b][b]));
        // M~ and dVe do not depend on l': the full kernel's, but for the order of the sums that
        // another elimination of common subexpressions gives (measured: an ulp or two of M's entries)
        EXPECT_NEAR(e.M[a + n * b], full.M[a + n * b], 1e-14 * scale) << k.name << " M(" << a << "," << b << ")";
      }
    }
    EXPECT_LT(scaled_error(e.dVe, to_real(full.dVe), e.M, n), 1e-14) << k.name << " elastic forces";
    EXPECT_LT(scaled_error(e.h, kin.h, e.M, n, nullptr, h_floor(kin, c)), kTol) << k.name << " velocity terms";
    // the full kernel at l' = 0: its terms in l' are exact zeros, the rest summed in another order
    // (measured over the catalogue: 3.2e-15 at most, unit_s3_r1_tele; the bound leaves a factor 3)
    EXPECT_LT(scaled_error(e.h, to_real(full.h), e.M, n, nullptr, h_floor(kin, c)), 1e-14) << k.name;
  }
}

TEST_P(BodyKernelTest, ElasticForcesMatchQuadrature) {
  const gen::BodyKernel& k = kernel();
  std::mt19937 rng = stream(4000);
  for (int trial = 0; trial < 3; ++trial) {
    const Case c = random_case(k, payload(), rng, false);
    const Eval e(k, c);
    std::vector<Real> grad(k.n);
    for (int a = 0; a < k.n; ++a) grad[a] = ref::elastic(c.b, ref::line(to_real(c.q), ref::unit(k.n, a)), gauss_).d1;
    double norm = 0;
    const double err = scaled_error(e.dVe, grad, e.M, k.n, &norm);
    if (k.s == 0 && k.r == 0 && !k.flex_joint) {
      // the reference's and the kernel's own elastic force: both exactly zero
      EXPECT_EQ(norm, 0.0) << k.name << ": a rigid body stores no elastic energy";
      EXPECT_EQ(err, 0.0) << k.name << ": the kernel gives a rigid body an elastic force";
    } else {
      EXPECT_LT(err, kTol) << k.name;
    }
  }
}

TEST_P(BodyKernelTest, GravityGradientMatchesQuadrature) {
  const gen::BodyKernel& k = kernel();
  std::mt19937 rng = stream(5000);
  const double mu = 3.986004418e14;
  for (int trial = 0; trial < 3; ++trial) {
    const Case c = random_case(k, payload(), rng, true);
    const Eval e(k, c);
    double V = 0;
    std::vector<double> dV(k.n);
    gravity_gradient(k, payload(), c.p, mu, e.J.data(), e.dJ.data(), c.q, &V, dV.data());
    const auto q0 = ref::line(to_real(c.q), std::vector<Real>(k.n, 0));
    const Jet Vt = ref::gravity_gradient(c.b, q0, gauss_, mu, true);
    EXPECT_NEAR(V, static_cast<double>(Vt.v), kTol * std::fabs(static_cast<double>(Vt.v))) << k.name << " tidal";
    // The tidal gradient along psi, delta, eps, l (the monopole acts on D only; on D the tidal
    // part is 1e-11 of it, below the round-off of the total, which is checked next).
    std::vector<double> tidal = dV;
    tidal[0] = tidal[1] = 0;
    std::vector<Real> g_t(k.n), g_all(k.n);
    for (int a = 0; a < k.n; ++a) {
      const auto qa = ref::line(to_real(c.q), ref::unit(k.n, a));
      g_t[a] = a < 2 ? 0 : ref::gravity_gradient(c.b, qa, gauss_, mu, true).d1;
      g_all[a] = ref::gravity_gradient(c.b, qa, gauss_, mu, false).d1;
    }
    EXPECT_LT(scaled_error(tidal, g_t, e.M, k.n), kTol) << k.name << " tidal gradient";
    EXPECT_LT(scaled_error(dV, g_all, e.M, k.n), kTol) << k.name << " gradient";
  }
}

TEST_P(BodyKernelTest, UniformGravityMatchesQuadrature) {
  const gen::BodyKernel& k = kernel();
  std::mt19937 rng = stream(6000);
  const Case c = random_case(k, payload(), rng, false);
  const Eval e(k, c);
  double V = 0;
  std::vector<double> dV(k.n);
  gravity_uniform(k, payload(), c.p, 9.81, e.J.data(), e.dJ.data(), c.q, &V, dV.data());
  const Jet Vr = ref::gravity_uniform(c.b, ref::line(to_real(c.q), std::vector<Real>(k.n, 0)), gauss_, 9.81);
  EXPECT_NEAR(V, static_cast<double>(Vr.v), kTol * std::fabs(static_cast<double>(Vr.v))) << k.name;
  std::vector<Real> g(k.n);
  for (int a = 0; a < k.n; ++a)
    g[a] = ref::gravity_uniform(c.b, ref::line(to_real(c.q), ref::unit(k.n, a)), gauss_, 9.81).d1;
  EXPECT_LT(scaled_error(dV, g, e.M, k.n), kTol) << k.name;
}

// ---- the payload's kernels alone ---------------------------------------------------------------

// max |a - b| / sqrt(W_aa) over the rows that the payload moves (W_aa > 0; the others, the rotor
// angle eta of a flexible joint, the payload's kernels must leave at exactly 0), relative to the
// largest |b| / sqrt(W_aa) or to `floor` where that is larger.
double payload_error(const std::vector<double>& a, const std::vector<Real>& b, const std::vector<Real>& W, int n,
                     double floor = 0) {
  double err = 0, norm = 0;
  for (int i = 0; i < n; ++i) {
    if (W[i] == 0) {
      EXPECT_EQ(a[i], 0.0) << "row " << i << ", which the payload does not move";
      continue;
    }
    const double s = 1 / std::sqrt(static_cast<double>(W[i]));
    err = std::max(err, static_cast<double>(std::fabs(a[i] - b[i])) * s);
    norm = std::max(norm, static_cast<double>(std::fabs(b[i])) * s);
  }
  const double scale = std::max(norm, floor);
  return scale > 0 ? err / scale : err;
}

// The payload's kernels, each from zero, against the reference's payload: its blocks with the
// payload minus without, in long double (the cancellation is 1e-19 of the body's size: 1e-16 of
// the lightest payload's, far below kTol).  Its gravity is the unit's with the payload, whose part
// is that less the unit's kernel, in double: 1e-16 of the body's size, 1e-13 of the lightest
// payload's.  And the unit's own kernels do not read m_tip, J_tip: the same outputs, bit for bit,
// with them zeroed.  The sums are checked by the tests above.
class PayloadKernelTest : public BodyKernelTest {};

TEST_P(PayloadKernelTest, MatchTheReferencesPayload) {
  const gen::BodyKernel& k = kernel();
  ASSERT_TRUE(payload());
  ASSERT_NE(k.payload, nullptr);
  std::mt19937 rng = stream(9000);
  const double mu = 3.986004418e14;
  const int n = k.n;
  for (int trial = 0; trial < 2; ++trial) {
    for (const bool orbit : {false, true}) {
      const Case c = random_case(k, true, rng, orbit);
      ref::RefBody bare = c.b;
      bare.payload = false;
      const auto cs = trig(k.flex_joint, c.q);
      const auto q0 = ref::line(to_real(c.q), std::vector<Real>(n, 0));
      if (!orbit) {
        const ref::Kinetic kp = ref::kinetic(c.b, to_real(c.q), to_real(c.qd), gauss_);
        const ref::Kinetic k0 = ref::kinetic(bare, to_real(c.q), to_real(c.qd), gauss_);
        std::vector<double> M(n * n, 0.0), h(n, 0.0);
        k.payload->dynamics(c.p, c.q.data() + 2, cs.data(), c.qd.data() + 2, M.data(), h.data());
        std::vector<Real> W(n), dh(n);
        for (int a = 0; a < n; ++a) {
          W[a] = kp.M[a][a] - k0.M[a][a];
          dh[a] = kp.h[a] - k0.h[a];
        }
        for (int a = 0; a < n; ++a) {
          for (int b = 0; b < n; ++b) {
            const double dM = static_cast<double>(kp.M[a][b] - k0.M[a][b]);
            EXPECT_NEAR(M[a + n * b], dM, kTol * std::sqrt(static_cast<double>(W[a] * W[b])))
                << k.name << " payload M(" << a << "," << b << ")";
          }
        }
        const double dT = static_cast<double>(kp.T_int - k0.T_int);
        const double len = c.p.slewing.L + c.p.deployable.L;
        EXPECT_LT(payload_error(h, dh, W, n, 2 * dT / (std::sqrt(c.p.m_tip) * len)), kTol) << k.name << " payload h";
        gen::BodyEnergy e{};
        k.payload->energy(c.p, c.q.data() + 2, cs.data(), c.qd.data() + 2, &e);
        EXPECT_NEAR(e.m, c.p.m_tip, kTol * c.p.m_tip) << k.name;
        const double pscale = std::sqrt(2 * c.p.m_tip * dT);
        EXPECT_NEAR(e.p_rel[0], static_cast<double>(kp.p_rel[0] - k0.p_rel[0]), kTol * pscale) << k.name;
        EXPECT_NEAR(e.p_rel[1], static_cast<double>(kp.p_rel[1] - k0.p_rel[1]), kTol * pscale) << k.name;
        EXPECT_NEAR(e.T_int, dT, kTol * dT) << k.name;
        EXPECT_EQ(e.V_e, 0.0) << k.name << ": the payload stores no elastic energy";
        // the payload's part of the gravity: the unit's with it less the unit's
        const Eval ej(k, c);
        double V = 0, Vb = 0;
        std::vector<double> dV(n, 0.0), dVb(n, 0.0);
        gravity_uniform(k, true, c.p, 9.81, ej.J.data(), ej.dJ.data(), c.q, &V, dV.data());
        gravity_uniform(k, false, c.p, 9.81, ej.J.data(), ej.dJ.data(), c.q, &Vb, dVb.data());
        V -= Vb;
        for (int a = 0; a < n; ++a) dV[a] -= dVb[a];
        const Real Vu = ref::gravity_uniform(c.b, q0, gauss_, 9.81).v - ref::gravity_uniform(bare, q0, gauss_, 9.81).v;
        EXPECT_NEAR(V, static_cast<double>(Vu), kTol * std::fabs(static_cast<double>(Vu))) << k.name << " payload V_g";
        std::vector<Real> g(n);
        for (int a = 0; a < n; ++a) {
          const auto qa = ref::line(to_real(c.q), ref::unit(n, a));
          g[a] = ref::gravity_uniform(c.b, qa, gauss_, 9.81).d1 - ref::gravity_uniform(bare, qa, gauss_, 9.81).d1;
        }
        EXPECT_LT(payload_error(dV, g, W, n), kTol) << k.name << " payload uniform gravity";
        // the unit's kernels without the payload's parameters: bit for bit the same
        gen::BodyParams p0 = c.p;
        p0.m_tip = p0.J_tip = 0;
        Case c0 = c;
        c0.p = p0;
        c0.b.payload = false;
        Case c1 = c;
        c1.b.payload = false;   // the unit's kernels only, with m_tip, J_tip set
        const Eval e0(k, c0), e1(k, c1);
        for (int a = 0; a < n * n; ++a) ASSERT_EQ(e1.M[a], e0.M[a]) << k.name << " reads the payload";
        for (int a = 0; a < n; ++a) ASSERT_EQ(e1.h[a], e0.h[a]) << k.name << " reads the payload";
        gen::BodyEnergy en0{}, en1{};
        energy(k, false, p0, e0.J.data(), c.q, c.qd, &en0);
        energy(k, false, c.p, e0.J.data(), c.q, c.qd, &en1);
        ASSERT_EQ(en1.m, en0.m) << k.name << " reads the payload";
        ASSERT_EQ(en1.T_int, en0.T_int) << k.name << " reads the payload";
      } else {
        const Eval ej(k, c);
        double V = 0, Vb = 0;
        std::vector<double> dV(n, 0.0), dVb(n, 0.0);
        gravity_gradient(k, true, c.p, mu, ej.J.data(), ej.dJ.data(), c.q, &V, dV.data());
        gravity_gradient(k, false, c.p, mu, ej.J.data(), ej.dJ.data(), c.q, &Vb, dVb.data());
        V -= Vb;
        for (int a = 0; a < n; ++a) dV[a] -= dVb[a];
        const Real Vt =
            ref::gravity_gradient(c.b, q0, gauss_, mu, true).v - ref::gravity_gradient(bare, q0, gauss_, mu, true).v;
        EXPECT_NEAR(V, static_cast<double>(Vt), kTol * std::fabs(static_cast<double>(Vt)))
            << k.name << " payload tidal";
        const ref::Kinetic kp = ref::kinetic(c.b, to_real(c.q), to_real(c.qd), gauss_);
        const ref::Kinetic k0 = ref::kinetic(bare, to_real(c.q), to_real(c.qd), gauss_);
        std::vector<Real> W(n), g_t(n), g_all(n);
        for (int a = 0; a < n; ++a) {
          W[a] = kp.M[a][a] - k0.M[a][a];
          const auto qa = ref::line(to_real(c.q), ref::unit(n, a));
          g_t[a] = a < 2 ? 0
                         : ref::gravity_gradient(c.b, qa, gauss_, mu, true).d1 -
                               ref::gravity_gradient(bare, qa, gauss_, mu, true).d1;
          g_all[a] = ref::gravity_gradient(c.b, qa, gauss_, mu, false).d1 -
                     ref::gravity_gradient(bare, qa, gauss_, mu, false).d1;
        }
        // the tidal part along psi, delta, eps, l on its own (on D the monopole is 1e11 times larger)
        std::vector<double> tidal = dV;
        tidal[0] = tidal[1] = 0;
        EXPECT_LT(payload_error(tidal, g_t, W, n), kTol) << k.name << " payload tidal gradient";
        EXPECT_LT(payload_error(dV, g_all, W, n), kTol) << k.name << " payload gravity gradient";
        // the unit's own gravity without the payload's parameters: bit for bit the same
        gen::BodyParams p0 = c.p;
        p0.m_tip = p0.J_tip = 0;
        const Eval e(k, c);
        double V0 = 0, V1 = 0;
        std::vector<double> dV0(n, 0.0), dV1(n, 0.0);
        gravity_gradient(k, false, p0, mu, e.J.data(), e.dJ.data(), c.q, &V0, dV0.data());
        gravity_gradient(k, false, c.p, mu, e.J.data(), e.dJ.data(), c.q, &V1, dV1.data());
        ASSERT_EQ(V1, V0) << k.name << " reads the payload";
        for (int a = 0; a < n; ++a) ASSERT_EQ(dV1[a], dV0[a]) << k.name << " reads the payload";
      }
    }
  }
}

// ---- generated forces against finite differences of the generated energies ------------------

struct Energies {
  const gen::BodyKernel& k;
  gen::BodyParams p;
  bool payload;
  double T(std::vector<double> q, const std::vector<double>& qd) const {
    std::vector<double> J(std::max(k.n_integrals, 1)), dJ(J.size());
    if (k.integrals) k.integrals(p, q[k.n - 1], J.data(), dJ.data());
    gen::BodyEnergy e{};
    energy(k, payload, p, J.data(), q, qd, &e);
    return 0.5 * e.m * (qd[0] * qd[0] + qd[1] * qd[1]) + qd[0] * e.p_rel[0] + qd[1] * e.p_rel[1] + e.T_int;
  }
  double Ve(const std::vector<double>& q) const {
    std::vector<double> J(std::max(k.n_integrals, 1)), dJ(J.size());
    if (k.integrals) k.integrals(p, q[k.n - 1], J.data(), dJ.data());
    gen::BodyEnergy e{};
    std::vector<double> zero(k.n, 0.0);
    energy(k, payload, p, J.data(), q, zero, &e);
    return e.V_e;
  }
  double Vg(const std::vector<double>& q, double mu, bool with_monopole) const {
    std::vector<double> J(std::max(k.n_integrals, 1)), dJ(J.size()), dV(k.n);
    if (k.integrals) k.integrals(p, q[k.n - 1], J.data(), dJ.data());
    double V = 0;
    gravity_gradient(k, payload, p, mu, J.data(), dJ.data(), q, &V, dV.data());
    if (with_monopole) {
      gen::BodyEnergy e{};
      std::vector<double> zero(k.n, 0.0);
      energy(k, payload, p, J.data(), q, zero, &e);
      V -= mu * e.m / std::hypot(q[0], q[1]);
    }
    return V;
  }
};

template <class F>
double central(F&& f, std::vector<double> x, int a, double h) {
  x[a] += h;
  const double fp = f(x);
  x[a] -= 2 * h;
  const double fm = f(x);
  return (fp - fm) / (2 * h);
}

double step_for(const Case& c, int a) { return 1e-5 * std::max(1.0, std::fabs(c.q[a])); }

TEST_P(BodyKernelTest, ForcesAreDerivativesOfTheGeneratedEnergies) {
  const gen::BodyKernel& k = kernel();
  std::mt19937 rng = stream(7000);
  const Case c = random_case(k, payload(), rng, false);
  const Eval e(k, c);
  const Energies en{k, c.p, payload()};
  const int n = k.n;
  const double tol = 1e-6;
  // M~ = d2T/dq'2 by polarisation (exact: T is quadratic in q')
  std::vector<double> zero(n, 0.0);
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) {
      std::vector<double> va(zero), vb(zero), vab(zero);
      va[a] = 1;
      vb[b] = 1;
      vab[a] += 1;
      vab[b] += 1;
      const double Mab = en.T(c.q, vab) - en.T(c.q, va) - en.T(c.q, vb);
      const double scale = std::sqrt(e.M[a + n * a] * e.M[b + n * b]);
      EXPECT_NEAR(e.M[a + n * b], a == b ? en.T(c.q, va) * 2 : Mab, 1e-11 * scale) << k.name;
    }
  }
  // h_a = sum_c d/dq_c (dT/dq'_a) q'_c - dT/dq_a, by central differences
  std::vector<Real> h_fd(n), dVe_fd(n);
  auto p_a = [&](int a, const std::vector<double>& q) {   // dT/dq'_a, exact by polarisation
    std::vector<double> vp = c.qd, vm = c.qd;
    vp[a] += 1;
    vm[a] -= 1;
    return 0.5 * (en.T(q, vp) - en.T(q, vm));
  };
  for (int a = 0; a < n; ++a) {
    double dp = 0;
    const double hstep = 1e-6;
    std::vector<double> qp = c.q, qm = c.q;
    for (int j = 0; j < n; ++j) {
      qp[j] += hstep * c.qd[j];
      qm[j] -= hstep * c.qd[j];
    }
    dp = (p_a(a, qp) - p_a(a, qm)) / (2 * hstep);
    const double dTdq = central([&](const std::vector<double>& q) { return en.T(q, c.qd); }, c.q, a, step_for(c, a));
    h_fd[a] = dp - dTdq;
    dVe_fd[a] = central([&](const std::vector<double>& q) { return en.Ve(q); }, c.q, a, step_for(c, a));
  }
  EXPECT_LT(scaled_error(e.h, h_fd, e.M, n), tol) << k.name << " velocity terms";
  double norm = 0;
  const double err = scaled_error(e.dVe, dVe_fd, e.M, n, &norm);
  if (norm > 0) {
    EXPECT_LT(err, tol) << k.name << " elastic forces";
  } else {   // no elastic energy (a rigid body): err is the kernel's own force, which must be 0
    EXPECT_EQ(err, 0.0) << k.name << " elastic forces of a body without elastic energy";
  }
  // gravity: monopole included for D, tidal part for the rest
  const double mu = 3.986004418e14;
  std::mt19937 rng2 = stream(7500);
  const Case co = random_case(k, payload(), rng2, true);
  const Eval eo(k, co);
  std::vector<double> dV(n);
  double V = 0;
  gravity_gradient(k, payload(), co.p, mu, eo.J.data(), eo.dJ.data(), co.q, &V, dV.data());
  const Energies eno{k, co.p, payload()};
  std::vector<Real> g_fd(n);
  for (int a = 0; a < n; ++a) {
    const bool D = a < 2;
    g_fd[a] =
        central([&](const std::vector<double>& q) { return eno.Vg(q, mu, D); }, co.q, a, D ? 1.0 : step_for(co, a));
  }
  EXPECT_LT(scaled_error(dV, g_fd, eo.M, n), tol) << k.name << " gravity forces";
}

std::string body_name(const ::testing::TestParamInfo<BodyCase>& info) {
  return std::string(tested_bodies().data[info.param.index].name) + (info.param.payload ? "_payload" : "");
}

INSTANTIATE_TEST_SUITE_P(Catalogue, BodyKernelTest, ::testing::ValuesIn(body_cases()), body_name);

std::vector<BodyCase> payload_cases() {
  std::vector<BodyCase> out;
  for (const BodyCase& c : body_cases()) {
    if (c.payload) out.push_back(c);
  }
  return out;
}

INSTANTIATE_TEST_SUITE_P(Catalogue, PayloadKernelTest, ::testing::ValuesIn(payload_cases()), body_name);

// ---- attachment blocks -----------------------------------------------------------------------

class AttachKernelTest : public ::testing::TestWithParam<int> {};

// locked: a telescopic parent's kernel at l' = 0 (AttachKernel::locked_attach), at states with l' = 0.
void check_attachment(const gen::AttachKernel& a, bool locked, int seed) {
  const gen::BodyKernel* bk = tested_body(a.parent_kind, a.s, a.r, a.telescopic, a.flex_joint);
  ASSERT_NE(bk, nullptr);
  std::mt19937 rng(seed);
  for (int trial = 0; trial < 4; ++trial) {
    // the payload (m_tip, J_tip) does not enter the attachment: with one on every other shape set
    Case c = random_case(*bk, a.s % 2 == 1, rng, false);
    if (locked) c.qd[c.b.lidx()] = 0;
    const int n = bk->n;
    std::vector<double> jq(3), jqd(3);
    // on a unit the offset d is specified to zero; on the platform d_x is the base position s
    jq[0] = c.b.platform ? uniform(rng, -0.5, 0.5) * c.p.slewing.L : 0.0;
    jq[1] = 0;
    jq[2] = uniform(rng, -2, 2);
    jqd = {uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1)};
    gen::Attachment out{};
    (locked ? a.locked_attach : a.attach)(c.p, c.q.data() + 2, trig(a.flex_joint, c.q).data(), c.qd.data() + 2,
                                          jq.data(), jqd.data(), &out);
    const auto qr = to_real(c.q), jr = to_real(jq);
    std::vector<Real> zq(n, 0), zj(3, 0);
    const auto f0 = ref::attachment(c.b, ref::line(qr, zq), ref::line(jr, zj));
    EXPECT_NEAR(out.g[0], static_cast<double>(f0[0].v), kTol * 20);
    EXPECT_NEAR(out.g[1], static_cast<double>(f0[1].v), kTol * 20);
    EXPECT_NEAR(out.theta_rel, static_cast<double>(f0[2].v - qr[c.b.psi()]), kTol);
    double theta_rel = 0;   // the same angle from its own kernel, which the kinematics calls ahead of any cs
    a.relative_angle(c.p, c.q.data() + 2, jq.data(), &theta_rel);
    EXPECT_NEAR(theta_rel, static_cast<double>(f0[2].v - qr[c.b.psi()]), kTol) << a.name << " relative_angle";
    const double cth = std::cos(c.q[c.b.psi()]), sth = std::sin(c.q[c.b.psi()]);
    EXPECT_NEAR(out.ploc[0], cth * out.g[0] + sth * out.g[1], 1e-12 * 20);
    EXPECT_NEAR(out.ploc[1], -sth * out.g[0] + cth * out.g[1], 1e-12 * 20);
    for (int j = 0; j < 3; ++j) {
      const auto f = ref::attachment(c.b, ref::line(qr, zq), ref::line(jr, ref::unit(3, j)));
      for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(out.B[i + 3 * j], static_cast<double>(f[i].d1), kTol * 10) << a.name << " B";
    }
    for (int j = 0; j < n; ++j) {
      const auto f = ref::attachment(c.b, ref::line(qr, ref::unit(n, j)), ref::line(jr, zj));
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(out.RC[i + 3 * j], static_cast<double>(f[i].d1), kTol * 20)
            << a.name << " RC(" << i << "," << j << ")";
      }
    }
    const auto fv = ref::attachment(c.b, ref::line(qr, to_real(c.qd)), ref::line(jr, to_real(jqd)));
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(out.gamma[i], static_cast<double>(fv[i].d2),
                  kTol * 20 * (1 + std::fabs(static_cast<double>(fv[i].d2))))
          << a.name << " gamma";
    }
  }
}

TEST_P(AttachKernelTest, BlocksMatchJetDerivativesOfTheKinematics) {
  check_attachment(tested_attachments().data[GetParam()], false, 8000 + GetParam());
}

// The kernel of a telescopic parent at rest in l, which leaves out the terms of l' in gamma:
// against the same jet derivatives at l' = 0.  Other parents have none.
TEST_P(AttachKernelTest, LockedLengthBlocksMatchJetDerivativesAtRest) {
  const gen::AttachKernel& a = tested_attachments().data[GetParam()];
  if (a.parent_kind == gen::BodyKind::Platform || !a.telescopic) {
    EXPECT_EQ(a.locked_attach, nullptr) << a.name;
    return;
  }
  ASSERT_NE(a.locked_attach, nullptr) << a.name;
  check_attachment(a, true, 8500 + GetParam());
}

std::string attach_name(const ::testing::TestParamInfo<int>& info) {
  return tested_attachments().data[info.param].name;
}

INSTANTIATE_TEST_SUITE_P(Catalogue, AttachKernelTest, ::testing::Range(0, static_cast<int>(tested_attachments().size)),
                         attach_name);

// ---- the foreshortening's additive kernels (MODEL.md §2a) -------------------------------------
// Against the reference's nested quadrature of C and its bilinear form (reference_model.hpp),
// against finite differences of the foreshortening's own energy kernels, and the constant-spin
// case against the closed-form centrifugal tension.  Each case runs the flag combinations of its
// members (slewing only, deployable only, both), each with and without a payload.

struct StiffCase {
  int index;
  bool payload;
};

std::vector<StiffCase> stiffening_cases() {
  std::vector<StiffCase> out;
  for (int i = 0; i < static_cast<int>(tested_stiffening().size); ++i) {
    out.push_back({i, false});
    if (tested_stiffening().data[i].kind == gen::BodyKind::Unit) out.push_back({i, true});
  }
  return out;
}

/// The flag pairs (k_s, k_d) a shape set takes: the platform and a fixed unit have one member.
std::vector<std::array<double, 2>> flag_sets(const gen::StiffeningKernel& k) {
  if (!k.telescopic) return {{1, 0}};
  return {{1, 1}, {1, 0}, {0, 1}};
}

struct StiffEval {
  std::vector<double> J, dJ, M, h;
  StiffEval(const gen::StiffeningKernel& k, const Case& c)
      : J(std::max(k.n_integrals, 1)), dJ(J.size()), M(k.n * k.n, 0.0), h(k.n, 0.0) {
    if (k.integrals) k.integrals(c.p, c.q[k.n - 1], J.data(), dJ.data());
    k.dynamics(c.p, J.data(), dJ.data(), c.q.data() + 2, trig(k.flex_joint, c.q).data(), c.qd.data() + 2, M.data(),
               h.data());
  }
};

class StiffeningKernelTest : public ::testing::TestWithParam<StiffCase> {
 protected:
  const gen::StiffeningKernel& kernel() const { return tested_stiffening().data[GetParam().index]; }
  const gen::BodyKernel& body() const {
    const gen::StiffeningKernel& k = kernel();
    return *tested_body(k.kind, k.s, k.r, k.telescopic, k.flex_joint);
  }
  Case make(std::mt19937& rng, const std::array<double, 2>& flags, bool orbit = false) const {
    Case c = random_case(body(), GetParam().payload, rng, orbit);
    c.p.slewing.stiffening = flags[0];
    c.p.deployable.stiffening = flags[1];
    c.b.k_s = flags[0];
    c.b.k_d = flags[1];
    return c;
  }
  std::mt19937 stream(int test) const {
    return std::mt19937(test + 2 * GetParam().index + (GetParam().payload ? 1 : 0));
  }
  ref::Gauss gauss_{40};   // 40 nodes: the quadrature error of the 4th mode's v'^2 is below 1e-18
};

// The largest |a - b| / sqrt(M_aa M_bb) over a matrix, relative to the largest such |b| (the
// size of the addition itself, not of the body's whole mass block).
double matrix_error(const std::vector<double>& a, const std::vector<std::vector<Real>>& b, const std::vector<double>& M,
                    int n) {
  double err = 0, norm = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double s = 1 / std::sqrt(M[i + n * i] * M[j + n * j]);
      err = std::max(err, std::fabs(a[i + n * j] - static_cast<double>(b[i][j])) * s);
      norm = std::max(norm, std::fabs(static_cast<double>(b[i][j])) * s);
    }
  }
  return err / norm;
}

TEST_P(StiffeningKernelTest, MassAndVelocityTermsMatchQuadrature) {
  const gen::StiffeningKernel& k = kernel();
  std::mt19937 rng = stream(11000);
  for (const auto& flags : flag_sets(k)) {
    for (int trial = 0; trial < 1; ++trial) {
      const Case c = make(rng, flags);
      const Eval base(body(), c);   // its M~ scales the coordinates
      const StiffEval e(k, c);
      const ref::Kinetic kin = ref::stiffening_kinetic(c.b, to_real(c.q), to_real(c.qd), gauss_);
      EXPECT_LT(matrix_error(e.M, kin.M, base.M, k.n), kTol) << k.name << " dM, flags " << flags[0] << flags[1];
      EXPECT_LT(scaled_error(e.h, kin.h, base.M, k.n), kTol) << k.name << " dh, flags " << flags[0] << flags[1];
    }
  }
}

TEST_P(StiffeningKernelTest, EnergyPiecesAndGravityMatchQuadrature) {
  const gen::StiffeningKernel& k = kernel();
  std::mt19937 rng = stream(12000);
  const double mu = 3.986004418e14;
  for (const auto& flags : flag_sets(k)) {
    const Case c = make(rng, flags);
    const StiffEval e(k, c);
    gen::BodyEnergy en{};
    k.energy(c.p, e.J.data(), c.q.data() + 2, trig(k.flex_joint, c.q).data(), c.qd.data() + 2, &en);
    const ref::Kinetic kin = ref::stiffening_kinetic(c.b, to_real(c.q), to_real(c.qd), gauss_);
    // relative to the momentum's natural size: on the platform the shifts of the two halves
    // cancel for the symmetric modes (p_rel = 0 exactly in the kernel, 1e-18 in the reference)
    const double pscale = static_cast<double>(kin.p_abs);
    EXPECT_NEAR(en.p_rel[0], static_cast<double>(kin.p_rel[0]), kTol * pscale) << k.name;
    EXPECT_NEAR(en.p_rel[1], static_cast<double>(kin.p_rel[1]), kTol * pscale) << k.name;
    EXPECT_NEAR(en.T_int, static_cast<double>(kin.T_int), kTol * std::fabs(static_cast<double>(kin.T_int))) << k.name;
    EXPECT_EQ(en.m, 0.0) << k.name << ": the foreshortening adds no mass";

    const Case co = make(rng, flags, true);
    const StiffEval eo(k, co);
    const Eval base(body(), co);
    double V = 0;
    std::vector<double> dV(k.n, 0.0);
    k.gravity_gradient(co.p, mu, eo.J.data(), eo.dJ.data(), co.q.data(), co.q.data() + 2,
                       trig(k.flex_joint, co.q).data(), &V, dV.data());
    const Jet Vr =
        ref::stiffening_gravity_gradient(co.b, ref::line(to_real(co.q), std::vector<Real>(k.n, 0)), gauss_, mu);
    EXPECT_NEAR(V, static_cast<double>(Vr.v), kTol * std::fabs(static_cast<double>(Vr.v))) << k.name << " gradient V";
    std::vector<Real> g(k.n);
    for (int a = 0; a < k.n; ++a) {
      g[a] = ref::stiffening_gravity_gradient(co.b, ref::line(to_real(co.q), ref::unit(k.n, a)), gauss_, mu).d1;
    }
    EXPECT_LT(scaled_error(dV, g, base.M, k.n), kTol) << k.name << " gradient dV";

    double Vu = 0;
    std::vector<double> dVu(k.n, 0.0);
    k.gravity_uniform(c.p, 9.81, e.J.data(), e.dJ.data(), c.q.data(), c.q.data() + 2, trig(k.flex_joint, c.q).data(),
                      &Vu, dVu.data());
    const auto q0 = ref::line(to_real(c.q), std::vector<Real>(k.n, 0));
    const Jet Vur = ref::stiffening_gravity_uniform(c.b, q0, gauss_, 9.81);
    const Jet Vabs = ref::stiffening_gravity_uniform(c.b, q0, gauss_, 9.81, true);   // the natural size
    EXPECT_NEAR(Vu, static_cast<double>(Vur.v), kTol * static_cast<double>(Vabs.v)) << k.name << " uniform V";
    std::vector<Real> gu(k.n), gabs(k.n);
    for (int a = 0; a < k.n; ++a) {
      const auto qa = ref::line(to_real(c.q), ref::unit(k.n, a));
      gu[a] = ref::stiffening_gravity_uniform(c.b, qa, gauss_, 9.81).d1;
      gabs[a] = ref::stiffening_gravity_uniform(c.b, qa, gauss_, 9.81, true).d1;
    }
    const Eval bu(body(), c);
    std::vector<double> zero_n(k.n, 0.0);
    double natural = 0;
    scaled_error(zero_n, gabs, bu.M, k.n, &natural);
    EXPECT_LT(scaled_error(dVu, gu, bu.M, k.n, nullptr, natural), kTol) << k.name << " uniform dV";
  }
}

TEST_P(StiffeningKernelTest, ForcesAreDerivativesOfItsEnergies) {
  // the additive dynamics kernel against finite differences of the additive energy kernel
  const gen::StiffeningKernel& k = kernel();
  std::mt19937 rng = stream(13000);
  const int n = k.n;
  for (const auto& flags : flag_sets(k)) {
    const Case c = make(rng, flags);
    const StiffEval e(k, c);
    const Eval base(body(), c);
    auto T = [&](const std::vector<double>& q, const std::vector<double>& qd) {
      std::vector<double> J(std::max(k.n_integrals, 1)), dJ(J.size());
      if (k.integrals) k.integrals(c.p, q[n - 1], J.data(), dJ.data());
      gen::BodyEnergy en{};
      k.energy(c.p, J.data(), q.data() + 2, trig(k.flex_joint, q).data(), qd.data() + 2, &en);
      return qd[0] * en.p_rel[0] + qd[1] * en.p_rel[1] + en.T_int;
    };
    std::vector<double> zero(n, 0.0), Mfd(n * n);
    for (int a = 0; a < n; ++a) {
      for (int b = 0; b < n; ++b) {   // polarisation: exact, T is quadratic in q'
        std::vector<double> va(zero), vb(zero), vab(zero);
        va[a] = 1;
        vb[b] = 1;
        vab[a] += 1;
        vab[b] += 1;
        Mfd[a + n * b] = a == b ? 2 * T(c.q, va) : T(c.q, vab) - T(c.q, va) - T(c.q, vb);
      }
    }
    std::vector<std::vector<Real>> Mr(n, std::vector<Real>(n));
    for (int a = 0; a < n; ++a) {
      for (int b = 0; b < n; ++b) Mr[a][b] = Mfd[a + n * b];
    }
    EXPECT_LT(matrix_error(e.M, Mr, base.M, n), 1e-12) << k.name << " dM";
    std::vector<Real> h_fd(n);
    auto p_a = [&](int a, const std::vector<double>& q) {
      std::vector<double> vp = c.qd, vm = c.qd;
      vp[a] += 1;
      vm[a] -= 1;
      return 0.5 * (T(q, vp) - T(q, vm));
    };
    for (int a = 0; a < n; ++a) {
      const double hs = 1e-6;
      std::vector<double> qp = c.q, qm = c.q;
      for (int j = 0; j < n; ++j) {
        qp[j] += hs * c.qd[j];
        qm[j] -= hs * c.qd[j];
      }
      h_fd[a] = (p_a(a, qp) - p_a(a, qm)) / (2 * hs) -
                central([&](const std::vector<double>& q) { return T(q, c.qd); }, c.q, a, step_for(c, a));
    }
    // central differences at steps 1e-6..1e-5 (their truncation and round-off: measured up to
    // 1.1e-7 of the terms over the catalogue); the bound of the body kernels' same check, 1e-6
    EXPECT_LT(scaled_error(e.h, h_fd, base.M, n), 1e-6) << k.name << " dh";
  }
}

/// N(x) = omega^2 (int_x^l rho(xi) xi dxi + m_tip l) of MODEL.md §2a, for the piecewise-constant
/// density of a unit at length l (slewing on [0, L_s], deployable on [l - L_d, l]).
double centrifugal_tension(const gen::BodyParams& p, bool tele, double l, double x, double omega) {
  auto moment = [](double rho, double a, double b) { return b > a ? rho * (b * b - a * a) / 2 : 0.0; };
  double s = moment(p.slewing.m / p.slewing.L, x, p.slewing.L);
  if (tele) s += moment(p.deployable.m / p.deployable.L, std::max(x, l - p.deployable.L), l);
  return omega * omega * (s + p.m_tip * l);
}

/// The units' cases only (unit_stiffening_cases()): a unit spinning about its root.
class UnitStiffeningKernelTest : public StiffeningKernelTest {};

std::vector<StiffCase> unit_stiffening_cases() {
  std::vector<StiffCase> out;
  for (const StiffCase& c : stiffening_cases()) {
    if (tested_stiffening().data[c.index].kind == gen::BodyKind::Unit) out.push_back(c);
  }
  return out;
}

TEST_P(UnitStiffeningKernelTest, ConstantSpinGivesTheCentrifugalStiffening) {
  // A unit spinning at omega about its fixed root, at rest in its frame: the foreshortening's
  // velocity terms on the modes are the gradient of 1/2 int_0^l N(x) v'(x)^2 dx, i.e.
  // dh_j = sum_k delta_k int_0^l N phi_j' phi_k' / l^2 dx, N in closed form, by quadrature.
  const gen::StiffeningKernel& k = kernel();
  ASSERT_EQ(k.kind, gen::BodyKind::Unit);
  std::mt19937 rng = stream(14000);
  Case c = make(rng, {1, 1});
  std::fill(c.qd.begin(), c.qd.end(), 0.0);
  const double omega = 2.5;
  c.qd[c.b.psi()] = omega;
  const StiffEval e(k, c);
  const Eval base(body(), c);
  const double l = k.telescopic ? c.q[c.b.lidx()] : c.p.slewing.L;
  std::vector<Real> expect(k.n, 0);
  ref::Gauss g(64);
  // quadrature over the pieces of [0, l] where N is smooth
  std::vector<double> cuts = {0, l};
  if (k.telescopic)
    cuts = {0, std::min(c.p.slewing.L, l - c.p.deployable.L), std::max(c.p.slewing.L, l - c.p.deployable.L), l};
  for (int j = 0; j < k.s; ++j) {
    const ref::BeamMode pj(true, j + 1);
    Real sum = 0;
    for (int piece = 0; piece + 1 < static_cast<int>(cuts.size()); ++piece) {
      const double a = cuts[piece], b = cuts[piece + 1];
      for (std::size_t i = 0; i < g.x.size(); ++i) {
        const double x = a + (b - a) * static_cast<double>(g.x[i]);
        Real vp = 0;
        for (int m = 0; m < k.s; ++m) vp += ref::BeamMode(true, m + 1)(Jet(x / l), 1).v * c.q[c.b.delta(m)];
        sum +=
            g.w[i] * (b - a) * centrifugal_tension(c.p, k.telescopic, l, x, omega) * vp * pj(Jet(x / l), 1).v / (l * l);
      }
    }
    expect[c.b.delta(j)] = sum;
  }
  std::vector<double> modal(k.n, 0.0);
  for (int j = 0; j < k.s; ++j) modal[c.b.delta(j)] = e.h[c.b.delta(j)];
  EXPECT_LT(scaled_error(modal, expect, base.M, k.n), kTol) << k.name;
}

TEST_P(StiffeningKernelTest, AttachmentShiftMatchesJetDerivatives) {
  // the additive blocks alone (on a zeroed Attachment) against the jets of -T(psi) (C(x_a), 0)
  const gen::StiffeningKernel& k = kernel();
  std::mt19937 rng = stream(15000);
  const int n = k.n;
  for (const auto& flags : flag_sets(k)) {
    const Case c = make(rng, flags);
    std::vector<double> jq(3, 0.0), jqd(3, 0.0);
    jq[0] = c.b.platform ? uniform(rng, -0.5, 0.5) * c.p.slewing.L : 0.0;
    jq[2] = uniform(rng, -2, 2);
    jqd = {c.b.platform ? uniform(rng, -1, 1) : 0.0, 0.0, uniform(rng, -1, 1)};
    gen::Attachment out{};
    k.attach(c.p, c.q.data() + 2, trig(k.flex_joint, c.q).data(), c.qd.data() + 2, jq.data(), jqd.data(), &out);
    const auto qr = to_real(c.q), jr = to_real(jq);
    std::vector<Real> zq(n, 0), zj(3, 0);
    const auto f0 = ref::stiffening_attachment(c.b, ref::line(qr, zq), ref::line(jr, zj), gauss_);
    // scales: the shift itself, its first and second derivatives' largest entries
    const double s0 = std::hypot(static_cast<double>(f0[0].v), static_cast<double>(f0[1].v));
    EXPECT_NEAR(out.g[0], static_cast<double>(f0[0].v), kTol * s0) << k.name;
    EXPECT_NEAR(out.g[1], static_cast<double>(f0[1].v), kTol * s0) << k.name;
    EXPECT_EQ(out.theta_rel, 0.0) << k.name << ": the foreshortening does not turn the child";
    std::vector<std::array<double, 2>> d1(n + 3);
    double s1 = 0;
    for (int j = 0; j < n + 3; ++j) {
      const auto f =
          j < n ? ref::stiffening_attachment(c.b, ref::line(qr, ref::unit(n, j)), ref::line(jr, zj), gauss_)
                : ref::stiffening_attachment(c.b, ref::line(qr, zq), ref::line(jr, ref::unit(3, j - n)), gauss_);
      d1[j] = {static_cast<double>(f[0].d1), static_cast<double>(f[1].d1)};
      s1 = std::max({s1, std::fabs(d1[j][0]), std::fabs(d1[j][1])});
    }
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < 2; ++i)
        EXPECT_NEAR(out.RC[i + 3 * j], d1[j][i], kTol * s1) << k.name << " RC(" << i << "," << j << ")";
      EXPECT_EQ(out.RC[2 + 3 * j], 0.0) << k.name;
    }
    for (int j = 0; j < 3; ++j) {
      for (int i = 0; i < 2; ++i) EXPECT_NEAR(out.B[i + 3 * j], d1[n + j][i], kTol * s1) << k.name << " B";
    }
    const auto fv = ref::stiffening_attachment(c.b, ref::line(qr, to_real(c.qd)), ref::line(jr, to_real(jqd)), gauss_);
    const double s2 = std::hypot(static_cast<double>(fv[0].d2), static_cast<double>(fv[1].d2));
    for (int i = 0; i < 2; ++i)
      EXPECT_NEAR(out.gamma[i], static_cast<double>(fv[i].d2), kTol * s2) << k.name << " gamma";
  }
}

std::string stiffening_name(const ::testing::TestParamInfo<StiffCase>& info) {
  return std::string(tested_stiffening().data[info.param.index].name) + (info.param.payload ? "_payload" : "");
}

INSTANTIATE_TEST_SUITE_P(Catalogue, StiffeningKernelTest, ::testing::ValuesIn(stiffening_cases()), stiffening_name);
INSTANTIATE_TEST_SUITE_P(Catalogue, UnitStiffeningKernelTest, ::testing::ValuesIn(unit_stiffening_cases()),
                         stiffening_name);

}   // namespace
