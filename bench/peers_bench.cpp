// One forward-dynamics evaluation (state -> joint accelerations) of the same rigid planar chain
// in flexsim, MuJoCo 2.2 and Simbody 3.7: first the accelerations are checked against each
// other, then each engine is timed.
//
//   build-peers/flexsim_bench_peers [--quick]      (make bench-peers)
//
// The chain: N identical uniform rods (line masses) of length 7.5 m and mass 200 kg, the first
// hinged at the origin, rod k hinged at the tip of rod k-1, revolute joints about z, no joint
// mass, rotor, damping, gravity or contact; a generalized torque at every joint.  Joint angles
// are relative (the first from the inertial x axis), as in every engine here.
//
// Timed calls (a changed state is loaded every call, in each engine):
//   flexsim   forward_dynamics(m, ws, q, qd, Q, nullptr, qdd, nullptr): the accelerations only, as
//             the peers compute them (no joint reactions Lambda; the rigid joints' offsets d,
//             specified at 0, have no acceleration: qdd_spec nullptr)
//   MuJoCo    copy qpos, qvel; mj_forward(m, d); read d->qacc     (qfrc_applied set once)
//             and, for reference, the smooth part only: mj_fwdPosition, mj_fwdVelocity,
//             mj_fwdAcceleration; read d->qacc_smooth
//   Simbody   s.updQ() = q; s.updU() = u; system.realize(s, Stage::Acceleration); s.getUDot()
//             (torques stored once in the state by Force::DiscreteForces)
#include <mujoco/mujoco.h>

#include <Simbody.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "flexsim/energy.hpp"
#include "flexsim/forward_dynamics.hpp"
#include "flexsim/model.hpp"
#include "flexsim/workspace.hpp"
#include "chains.hpp"
#include "mjcf.hpp"
#include "timing.hpp"

namespace {

// ---- the chain's data --------------------------------------------------------------------------
constexpr double kMass = flexsim::bench::kRodMass;
constexpr double kLength = flexsim::bench::kRodLength;
constexpr double kIcm = flexsim::bench::kRodIcm;   // about z
constexpr double kIaxial = flexsim::bench::kRodAxialFiller;   // out of the plane
const std::vector<int> kSizes = {1, 2, 5, 10, 20, 50, 100, 200, 500, 1000};

struct ChainState {
  std::vector<double> q, qd, tau;   // joint angles, rates, torques: size N
};

// splitmix64: the same sequence with every compiler and standard library.
struct Rng {
  std::uint64_t s;
  double uniform(double lo, double hi) {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return lo + (hi - lo) * (static_cast<double>(z >> 11) * 0x1.0p-53);
  }
};

ChainState random_state(int n) {
  Rng rng{20240611ull + static_cast<std::uint64_t>(n)};
  ChainState s;
  for (int k = 0; k < n; ++k) {
    s.q.push_back(rng.uniform(-1, 1));
    s.qd.push_back(rng.uniform(-0.5, 0.5));
    s.tau.push_back(rng.uniform(-100, 100));
  }
  return s;
}

// ---- flexsim -----------------------------------------------------------------------------------
struct FlexsimChain {
  flexsim::Model m;
  flexsim::Workspace ws;
  std::vector<int> alpha;   // index in q of each joint angle
  std::vector<double> q, qd, Q, qdd, out;

  static inline flexsim::Solver solver = flexsim::Solver::Auto;   // --solver
  static flexsim::SystemDesc desc(int n) {
    flexsim::SystemDesc d = flexsim::bench::rigid_chain(n, kMass, kLength);
    d.name = "peers_chain";
    d.solver = solver;
    return d;
  }

  explicit FlexsimChain(int n)
      : m(flexsim::Model::build(desc(n))), ws(m), q(m.n, 0.0), qd(m.n, 0.0), Q(m.n, 0.0), qdd(m.n, 0.0), out(n, 0.0) {
    for (int k = 0; k < n; ++k) alpha.push_back(m.index(m.unit_body(k), 2));
    // the model must be what the brief describes: per unit (d_x, d_y, alpha), d specified
    if (m.n != 3 * n || static_cast<int>(m.specified.size()) != 2 * n) {
      throw std::runtime_error("flexsim: unexpected coordinate layout");
    }
    for (int k = 0; k < n; ++k) {
      if (m.coords[alpha[k]].kind != flexsim::CoordKind::Alpha) throw std::runtime_error("flexsim: alpha index");
    }
  }

  void load(const ChainState& s) {
    for (size_t k = 0; k < alpha.size(); ++k) {
      q[alpha[k]] = s.q[k];
      qd[alpha[k]] = s.qd[k];
      Q[alpha[k]] = s.tau[k];
    }
  }
  void eval() { flexsim::forward_dynamics(m, ws, q.data(), qd.data(), Q.data(), nullptr, qdd.data(), nullptr); }
  const std::vector<double>& accel() {
    for (size_t k = 0; k < alpha.size(); ++k) out[k] = qdd[alpha[k]];
    return out;
  }
  double kinetic_energy() { return flexsim::energy(m, ws, q.data(), qd.data()).T; }
  double total_mass() { return flexsim::energy(m, ws, q.data(), qd.data()).mass; }
};

// ---- MuJoCo ------------------------------------------------------------------------------------
/// Body k's opening element: frame at joint k, rod along the body's x axis.
std::string mjcf_body(int k) {
  std::ostringstream x;
  x.precision(17);
  x << "<body name=\"rod" << k << "\" pos=\"" << (k == 0 ? 0.0 : kLength) << " 0 0\">"
    << "<joint name=\"j" << k << "\" type=\"hinge\" axis=\"0 0 1\" pos=\"0 0 0\" damping=\"0\" armature=\"0\"/>"
    << "<inertial pos=\"" << kLength / 2 << " 0 0\" mass=\"" << kMass << "\" diaginertia=\"" << kIaxial << " " << kIcm
    << " " << kIcm << "\"/>";
  return x.str();
}

struct MujocoChain {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  int n;
  std::vector<double> q, qd, out;

  explicit MujocoChain(int n_, int per_file = 50) : n(n_), out(n_, 0.0) {
    m = flexsim::bench::load_nested_mjcf("peers_chain", n, mjcf_body, per_file);
    d = mj_makeData(m);
    if (m->nv != n || m->nq != n || m->nbody != n + 1) throw std::runtime_error("mujoco: unexpected sizes");
    for (int b = 1; b <= n; ++b) {
      const double* I = m->body_inertia + 3 * b;
      const double* ip = m->body_ipos + 3 * b;
      const double* iq = m->body_iquat + 4 * b;
      const bool ok = m->body_mass[b] == kMass && std::fabs(I[0] - kIaxial) < 1e-15 && I[1] == kIcm && I[2] == kIcm &&
                      ip[0] == kLength / 2 && ip[1] == 0 && ip[2] == 0 && iq[0] == 1 && iq[1] == 0 && iq[2] == 0 &&
                      iq[3] == 0 && m->dof_armature[b - 1] == 0 && m->dof_damping[b - 1] == 0 &&
                      m->jnt_type[b - 1] == mjJNT_HINGE;
      if (!ok) throw std::runtime_error("mujoco: compiled mass properties differ from the model");
    }
  }
  ~MujocoChain() {
    mj_deleteData(d);
    mj_deleteModel(m);
  }
  MujocoChain(const MujocoChain&) = delete;
  MujocoChain& operator=(const MujocoChain&) = delete;

  void load(const ChainState& s) {
    q = s.q;
    qd = s.qd;
    mju_copy(d->qfrc_applied, s.tau.data(), n);
  }
  void eval() {   // what a user calls for forward dynamics
    mju_copy(d->qpos, q.data(), n);
    mju_copy(d->qvel, qd.data(), n);
    mj_forward(m, d);
  }
  void eval_smooth() {   // the smooth (constraint-free) part of the pipeline only
    mju_copy(d->qpos, q.data(), n);
    mju_copy(d->qvel, qd.data(), n);
    mj_fwdPosition(m, d);
    mj_fwdVelocity(m, d);
    mj_fwdAcceleration(m, d);
  }
  const std::vector<double>& accel() {
    out.assign(d->qacc, d->qacc + n);
    return out;
  }
  const std::vector<double>& accel_smooth() {
    out.assign(d->qacc_smooth, d->qacc_smooth + n);
    return out;
  }
  double kinetic_energy() {   // after eval(): 1/2 v^T M v from the composite-inertia M
    std::vector<double> Mv(n);
    mj_mulM(m, d, Mv.data(), d->qvel);
    double t = 0;
    for (int k = 0; k < n; ++k) t += 0.5 * d->qvel[k] * Mv[k];
    return t;
  }
  double total_mass() const {
    double s = 0;
    for (int b = 0; b < m->nbody; ++b) s += m->body_mass[b];
    return s;
  }
};

// ---- Simbody -----------------------------------------------------------------------------------
struct SimbodyChain {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter;
  SimTK::GeneralForceSubsystem forces;
  SimTK::Force::DiscreteForces applied;
  std::vector<SimTK::MobilizedBody::Pin> pins;
  SimTK::State s;
  SimTK::Vector q, u;
  int n;
  std::vector<double> out;

  explicit SimbodyChain(int n_) : matter(system), forces(system), applied(forces, matter), n(n_), out(n_, 0.0) {
    using namespace SimTK;
    const Vec3 com(kLength / 2, 0, 0);
    // MassProperties takes the inertia about the body origin (the joint), so shift it there
    const Inertia I_origin = Inertia(kIaxial, kIcm, kIcm).shiftFromMassCenter(com, kMass);
    const Body::Rigid rod(MassProperties(kMass, com, I_origin));
    MobilizedBody parent = matter.Ground();
    for (int k = 0; k < n; ++k) {
      // Pin: rotation about the common z axis of F (on the parent) and M (on the rod)
      MobilizedBody::Pin pin(parent, Transform(Vec3(k == 0 ? 0.0 : kLength, 0, 0)), rod, Transform());
      pins.push_back(pin);
      parent = pin;
    }
    s = system.realizeTopology();
    system.realizeModel(s);
    system.realize(s, Stage::Instance);   // mass properties are instance variables
    if (s.getNQ() != n || s.getNU() != n) throw std::runtime_error("simbody: unexpected sizes");
    for (int k = 0; k < n; ++k) {
      if (pins[k].getFirstQIndex(s) != k || pins[k].getFirstUIndex(s) != k) {
        throw std::runtime_error("simbody: unexpected q/u ordering");
      }
      const MassProperties& mp = pins[k].getBodyMassProperties(s);
      const Inertia Icm = mp.calcCentralInertia();
      if (mp.getMass() != kMass || mp.getMassCenter() != com || std::fabs(Icm.getMoments()[2] - kIcm) > 1e-12 ||
          std::fabs(Icm.getMoments()[1] - kIcm) > 1e-12 || std::fabs(Icm.getMoments()[0] - kIaxial) > 1e-9) {
        throw std::runtime_error("simbody: mass properties differ from the model");
      }
    }
    q.resize(n);
    u.resize(n);
  }

  void load(const ChainState& st) {
    SimTK::Vector f(n);
    for (int k = 0; k < n; ++k) {
      q[k] = st.q[k];
      u[k] = st.qd[k];
      f[k] = st.tau[k];
    }
    applied.setAllMobilityForces(s, f);
  }
  void eval() {
    s.updQ() = q;
    s.updU() = u;
    system.realize(s, SimTK::Stage::Acceleration);
  }
  const std::vector<double>& accel() {
    const SimTK::Vector& ud = s.getUDot();
    for (int k = 0; k < n; ++k) out[k] = ud[k];
    return out;
  }
  double kinetic_energy() { return matter.calcKineticEnergy(s); }
  double total_mass() { return matter.calcSystemMass(s); }
};

// ---- measurement -------------------------------------------------------------------------------
using flexsim::bench::rel_diff;
using flexsim::bench::slope;
using flexsim::bench::Timing;

struct Row {
  int n;
  double t_fx, t_mj, t_mjs, t_sb;
  double e_mj, e_mjs, e_sb;   // acceleration difference against flexsim
  double ke_mj, ke_sb;   // kinetic-energy difference against flexsim (relative)
};

}   // namespace

int main(int argc, char** argv) {
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0) {
      quick = true;
    } else if (std::strcmp(argv[i], "--solver") == 0 && i + 1 < argc &&
               (std::strcmp(argv[i + 1], "multipliers") == 0 || std::strcmp(argv[i + 1], "articulated") == 0)) {
      FlexsimChain::solver =
          std::strcmp(argv[++i], "multipliers") == 0 ? flexsim::Solver::Multipliers : flexsim::Solver::Articulated;
    } else {
      std::fprintf(stderr, "usage: %s [--quick] [--solver multipliers|articulated]\n", argv[0]);
      return 2;
    }
  }
  const double batch_s = quick ? 0.01 : 0.03;
  const int reps = quick ? 3 : 15;
  int sb_major = 0, sb_minor = 0, sb_build = 0;
  SimTK_version_simbody(&sb_major, &sb_minor, &sb_build);
  std::printf(
      "flexsim vs MuJoCo %s vs Simbody %d.%d: rigid planar chain, rods m = %g kg, L = %g m, "
      "I_cm = %g kg m^2\n",
      mj_versionString(), sb_major, sb_minor, kMass, kLength, kIcm);
  std::printf(
      "timing: min over %d interleaved batches of >= %.0f ms; accuracy: max|a - a_flexsim| / max|a_flexsim|\n\n", reps,
      batch_s * 1e3);

  // ---- analytic checks of the convention: one rod, and two rods at rest ----
  {
    // N = 1: (m L^2 / 3) qdd = tau, whatever the rate
    FlexsimChain fx(1);
    ChainState s{{0.3}, {0.4}, {50.0}};
    fx.load(s);
    fx.eval();
    const double expect = 50.0 / (kMass * kLength * kLength / 3);
    const double e = std::fabs(fx.accel()[0] - expect) / std::fabs(expect);
    std::printf("check N=1  flexsim qdd vs tau/(m L^2/3): rel. error %.2e\n", e);
    if (e > 1e-12) {
      std::fprintf(stderr, "FAIL: flexsim single rod\n");
      return 1;
    }
    // N = 2 at rest, relative angle q2: M = [[I1 + I2 + m L^2 + 2 c m L L/2, I2 + c m L L/2], [., I2]]
    // with I1 = I2 = m L^2 / 3 about the joint and c = cos q2; qdd = M^{-1} tau
    FlexsimChain f2(2);
    ChainState s2{{0.7, -0.9}, {0.0, 0.0}, {30.0, -20.0}};
    f2.load(s2);
    f2.eval();
    const double Ij = kMass * kLength * kLength / 3, c = std::cos(-0.9), h = kMass * kLength * kLength / 2 * c;
    const double M11 = 2 * Ij + kMass * kLength * kLength + 2 * h, M12 = Ij + h, M22 = Ij;
    const double det = M11 * M22 - M12 * M12;
    const std::vector<double> a2 = {(M22 * 30.0 - M12 * -20.0) / det, (-M12 * 30.0 + M11 * -20.0) / det};
    const double e2 = rel_diff(f2.accel(), a2);
    std::printf("check N=2  flexsim qdd vs closed-form M^-1 tau at rest: rel. error %.2e\n", e2);
    if (e2 > 1e-12) {
      std::fprintf(stderr, "FAIL: flexsim two rods\n");
      return 1;
    }
  }

  {
    // the split MJCF compiles to the same model as one file
    const ChainState s = random_state(20);
    MujocoChain one(20, 100), split(20, 7);
    one.load(s);
    split.load(s);
    one.eval();
    split.eval();
    const bool same = one.m->nbody == split.m->nbody &&
                      std::memcmp(one.d->qacc, split.d->qacc, 20 * sizeof(double)) == 0 &&
                      std::memcmp(one.m->body_pos, split.m->body_pos, 3 * one.m->nbody * sizeof(double)) == 0 &&
                      std::memcmp(one.m->body_parentid, split.m->body_parentid, one.m->nbody * sizeof(int)) == 0;
    std::printf("check N=20 MuJoCo model from 3 <include>d MJCF files == from one file: %s\n\n", same ? "yes" : "NO");
    if (!same) {
      std::fprintf(stderr, "FAIL: split MJCF\n");
      return 1;
    }
  }

  std::fflush(stdout);
  std::vector<Row> rows;
  bool failed = false;
  for (int n : kSizes) {
    const ChainState st = random_state(n);
    FlexsimChain fx(n);
    MujocoChain mj(n);
    SimbodyChain sb(n);
    fx.load(st);
    mj.load(st);
    sb.load(st);

    Row r{};
    r.n = n;
    fx.eval();
    const std::vector<double> a_fx = fx.accel();
    mj.eval_smooth();
    r.e_mjs = rel_diff(mj.accel_smooth(), a_fx);
    mj.eval();
    r.e_mj = rel_diff(mj.accel(), a_fx);
    sb.eval();
    r.e_sb = rel_diff(sb.accel(), a_fx);

    const double ke_fx = fx.kinetic_energy();
    r.ke_mj = std::fabs(mj.kinetic_energy() - ke_fx) / ke_fx;
    r.ke_sb = std::fabs(sb.kinetic_energy() - ke_fx) / ke_fx;
    const double m_fx = fx.total_mass(), m_mj = mj.total_mass(), m_sb = sb.total_mass();
    if (m_fx != n * kMass || m_mj != n * kMass || std::fabs(m_sb - n * kMass) > 1e-9 * n * kMass) {
      std::fprintf(stderr, "FAIL N=%d: total mass flexsim %.17g MuJoCo %.17g Simbody %.17g\n", n, m_fx, m_mj, m_sb);
      return 1;
    }
    if (n <= 10 && !(r.e_mj <= 1e-9 && r.e_mjs <= 1e-9 && r.e_sb <= 1e-9 && r.ke_mj <= 1e-12 && r.ke_sb <= 1e-12)) {
      std::fprintf(stderr,
                   "FAIL N=%d: accelerations disagree beyond 1e-9: MuJoCo %.3e (smooth %.3e), Simbody %.3e; "
                   "kinetic energy MuJoCo %.3e, Simbody %.3e\n",
                   n, r.e_mj, r.e_mjs, r.e_sb, r.ke_mj, r.ke_sb);
      failed = true;
    }

    std::vector<Timing> t;
    t.emplace_back([&](long) { fx.eval(); }, [&] { return fx.qdd[fx.alpha.back()]; });
    t.emplace_back([&](long) { mj.eval(); }, [&] { return mj.d->qacc[n - 1]; });
    t.emplace_back([&](long) { mj.eval_smooth(); }, [&] { return mj.d->qacc_smooth[n - 1]; });
    t.emplace_back([&](long) { sb.eval(); }, [&] { return sb.s.getUDot()[n - 1]; });
    for (Timing& x : t) x.calibrate(batch_s);
    for (int round = 1; round < reps; ++round) {
      for (Timing& x : t) x.sample();
    }
    r.t_fx = t[0].min_ns();
    r.t_mj = t[1].min_ns();
    r.t_mjs = t[2].min_ns();
    r.t_sb = t[3].min_ns();
    rows.push_back(r);
    std::fprintf(stderr, "  N = %4d done\n", n);
  }

  std::printf("%5s %12s %12s %12s %9s %9s | %9s %9s | %12s\n", "N", "flexsim ns", "MuJoCo ns", "Simbody ns", "MJ/fx",
              "SB/fx", "acc MJ", "acc SB", "MJ smooth ns");
  for (const Row& r : rows) {
    std::printf("%5d %12.0f %12.0f %12.0f %9.2f %9.2f | %9.1e %9.1e | %12.0f\n", r.n, r.t_fx, r.t_mj, r.t_sb,
                r.t_mj / r.t_fx, r.t_sb / r.t_fx, r.e_mj, r.e_sb, r.t_mjs);
  }
  std::printf(
      "\nkinetic energy 1/2 qd^T M qd, max relative difference against flexsim over all N: "
      "MuJoCo %.1e, Simbody %.1e\n",
      std::max_element(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.ke_mj < b.ke_mj; })->ke_mj,
      std::max_element(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.ke_sb < b.ke_sb; })->ke_sb);
  std::printf(
      "MuJoCo smooth pipeline (mj_fwdPosition/Velocity/Acceleration, qacc_smooth) max acc. difference: %.1e\n",
      std::max_element(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.e_mjs < b.e_mjs; })->e_mjs);

  std::vector<double> x, yf, ym, yms, ys;
  for (const Row& r : rows) {
    if (r.n < 100) continue;
    x.push_back(r.n);
    yf.push_back(r.t_fx);
    ym.push_back(r.t_mj);
    yms.push_back(r.t_mjs);
    ys.push_back(r.t_sb);
  }
  std::printf(
      "cost exponent, log-log least-squares slope over N = 100..1000: flexsim %.2f, MuJoCo %.2f "
      "(smooth %.2f), Simbody %.2f\n",
      slope(x, yf), slope(x, ym), slope(x, yms), slope(x, ys));
  if (failed) {
    std::fprintf(stderr, "FAIL: engines disagree for N <= 10 (see above)\n");
    return 1;
  }
  return 0;
}
