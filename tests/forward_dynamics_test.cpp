// The O(N) forward dynamics against the dense O(n^3) solve of the same equations, the velocity
// transformation against finite differences of the kinematics, and the power balance
// dE/dt = Q.q' + Lambda.q'_s - dissipation against finite differences of the energy.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>

#include "flexsim/body_terms.hpp"
#include "flexsim/dense_dynamics.hpp"
#include "flexsim/energy.hpp"
#include "flexsim/forward_dynamics.hpp"
#include "flexsim/kinematics.hpp"
#include "random_systems.hpp"

namespace flexsim {
namespace {

using testing::random_state;
using testing::random_system;

// max_j |a_j - b_j| w_j / max_j |b_j| w_j: relative, in mass-normalised units (w = sqrt(M_jj)).
double weighted_error(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const Eigen::VectorXd& w) {
  const double norm = (b.cwiseAbs().cwiseProduct(w)).maxCoeff();
  return ((a - b).cwiseAbs().cwiseProduct(w)).maxCoeff() / (norm > 0 ? norm : 1);
}

struct Solved {
  Eigen::VectorXd qdd, lambda;
};

Solved solve(const Model& m, Workspace& ws, const testing::RandomState& s, bool dense,
             DensePrecision reference = DensePrecision::Extended) {
  Solved out{Eigen::VectorXd(m.n), Eigen::VectorXd(m.specified.size())};
  if (dense) {
    // the assembled system solved in long double: 20-unit random chains reach condition 1e8
    dense_forward_dynamics(m, ws, s.q.data(), s.qd.data(), s.Q.data(), s.qdd_spec.data(), out.qdd.data(),
                           out.lambda.data(), reference);
  } else {
    forward_dynamics(m, ws, s.q.data(), s.qd.data(), s.Q.data(), s.qdd_spec.data(), out.qdd.data(), out.lambda.data());
  }
  return out;
}

Model with_solver(Model m, Solver solver) {
  m.solver = solver;
  return m;
}

// The O(N) solve against the dense one (accelerations and multipliers, in mass-normalised
// units), and the O(N) result in the dense equations themselves: M q'' + F = Q + P Lambda, with
// the profiles met by the solve.  Both solvers, each against the reference and the articulated
// one against the multipliers.
//
// Where the differences come from (docs/accuracy.md, "O(N) against the dense solve"):
//  - the reference solves M, assembled in long double from the same blocks R, R^C, M~, w~, in
//    long double: its error is at most kappa eps_ld, kappa = cond(E M E) of the equilibrated
//    mass matrix (E = diag(M_jj^-1/2); 20-unit random chains reach kappa = 8e7);
//  - the O(N) passes never form M: the multipliers apply the factors of M^-1 = A M~^-1 A^T,
//    whose condition is sqrt(kappa), and their error is a few sqrt(kappa) eps: at most 4.5
//    sqrt(kappa) eps in q'' and 4.3 in Lambda over the 68 chains below, 0.01-0.3 on the 20-unit
//    ones.  The articulated recursion factors the free block body by body (its pivots D_i):
//    its error stays within the same bound: at most 17.1 sqrt(kappa) eps in q'' and 16.9 in
//    Lambda (the multipliers: 4.5 and 8.9) over these chains and StiffenedChainTest's, a 1.75x
//    margin for it.
// Bound: 30 sqrt(kappa) eps + kappa eps_ld, a 6.5x margin over the worst chain (the old
// reference, M rounded to double, was 0.05 kappa eps away: 9.7e-11 at kappa = 7.6e7, above
// this bound's 6.6e-11).  The residual is the normwise backward error in the same units, which a
// backward-stable solve keeps at a small multiple of n eps whatever kappa: at most 0.35 n eps
// (the multipliers; the articulated recursion 0.055) over these chains and StiffenedChainTest's,
// bound 2 n eps.  Not the componentwise backward error, row by row: neither solver bounds that
// (their forward error is normwise, and a row with small entries takes errors of the large ones
// through M): on a stiffened chain in orbit the multipliers reached 9.8 n eps, and 10.8 after
// the cos and sin of the angles changed by an ulp (cos_sin.cpp), the articulated one 2.5.
//
// Where some M~_i is indefinite (the foreshortening's terms, StiffenedChainTest) M is too and
// the multipliers refuse: the reference is then the dense elimination of the specified
// coordinates (DensePrecision::Eliminated), kappa that of its equilibrated M_ff, and only the
// articulated solve is checked.  The error bound of that case is kappa eps, not sqrt(kappa)
// eps: the sqrt rested on the factors of M^-1 being those of a definite M~; the elimination of
// a definite M_ff (the D_i are its pivots) is backward stable, its forward error a modest
// multiple of kappa eps (measured at most 0.064 kappa_ff eps; bound 0.5).
struct Worst {
  double qdd = 0, lambda = 0;   // largest error / (sqrt(kappa) eps) seen, per solver
  double residual = 0;   // largest backward error / (n eps)
};
Worst worst[3];   // multipliers, articulated, articulated with M~ indefinite (in kappa eps)

enum class Checked { Both, Articulated, Refused };   // which solvers solved the state

Checked expect_matches_dense(const Model& m0, const testing::RandomState& s) {
  bool multipliers_solved = true;
  Solved by[2];
  for (Solver solver : {Solver::Multipliers, Solver::Articulated}) {
    SCOPED_TRACE(solver_name(solver));
    const Model m = with_solver(m0, solver);
    Workspace ws(m);
    Solved on;
    try {
      on = solve(m, ws, s, false);
    } catch (const MassBlockError& e) {
      EXPECT_TRUE(e.stiffened) << e.what();
      if (solver == Solver::Multipliers) {
        multipliers_solved = false;
        continue;
      }
      // the articulated recursion refuses exactly where the free block M_ff is not positive definite
      Solved dn;
      EXPECT_THROW(dn = solve(m, ws, s, true, DensePrecision::Eliminated), std::runtime_error) << e.what();
      return Checked::Refused;
    }
    by[solver == Solver::Articulated] = on;
    // the solve's own q'' (the specified ones are overwritten by their profiles at the end):
    // x = R^V q'' with x the workspace's q~'' - R^V' q'
    Eigen::VectorXd x(m.n);
    for (std::size_t i = 0; i < m.bodies.size(); ++i) x.segment(m.bodies[i].offset, m.bodies[i].n) = ws.bodies[i].x;
    DenseSystem sys;
    dense_system(m, ws, s.q.data(), s.qd.data(), sys);
    const Eigen::VectorXd w = sys.M.diagonal().cwiseSqrt();
    const Eigen::MatrixXd Ms = w.cwiseInverse().asDiagonal() * sys.M * w.cwiseInverse().asDiagonal();
    Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Ms, Eigen::EigenvaluesOnly).eigenvalues();
    const bool definite = ev.minCoeff() > 0;
    if (!definite) {   // the free block's condition
      Eigen::MatrixXd Mff(m.integrated.size(), m.integrated.size());
      for (std::size_t c = 0; c < m.integrated.size(); ++c) {
        for (std::size_t r = 0; r < m.integrated.size(); ++r) Mff(r, c) = Ms(m.integrated[r], m.integrated[c]);
      }
      ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Mff, Eigen::EigenvaluesOnly).eigenvalues();
    }
    const double kappa = ev.maxCoeff() / ev.minCoeff();
    const Solved dn = solve(m, ws, s, true, definite ? DensePrecision::Extended : DensePrecision::Eliminated);
    const double eps = std::numeric_limits<double>::epsilon(), eps_ld = std::numeric_limits<long double>::epsilon();
    const double unit = definite ? std::sqrt(kappa) * eps : kappa * eps;
    const double tol = (definite ? 30 : 0.5) * unit + kappa * eps_ld;
    const double e_qdd = weighted_error(on.qdd, dn.qdd, w);
    EXPECT_LT(e_qdd, tol) << "cond " << kappa;
    Worst& wst = worst[definite ? solver == Solver::Articulated : 2];
    wst.qdd = std::max(wst.qdd, e_qdd / unit);
    double e_lam = 0;
    if (!m.specified.empty()) {
      Eigen::VectorXd wl(m.specified.size());
      for (std::size_t r = 0; r < m.specified.size(); ++r) wl[r] = 1 / w[m.specified[r]];
      e_lam = weighted_error(on.lambda, dn.lambda, wl);
      EXPECT_LT(e_lam, tol) << "cond " << kappa;
      wst.lambda = std::max(wst.lambda, e_lam / unit);
    }
    // the specified rows of A x = (R^V)^-1 x, the accelerations the solve itself produced
    const Eigen::VectorXd qdd_solved = sys.RV.lu().solve(x);
    const double qdd_norm = on.qdd.cwiseAbs().cwiseProduct(w).maxCoeff();
    double e_spec = 0;
    for (std::size_t r = 0; r < m.specified.size(); ++r) {
      const int j = m.specified[r];
      e_spec = std::max(e_spec, std::fabs(qdd_solved[j] - s.qdd_spec[r]) * w[j] / qdd_norm);
    }
    EXPECT_LT(e_spec, tol) << "the solve does not meet the profiles' accelerations";
    // and its free rows: x is the solve's own, q'' = A x
    for (int j : m.integrated) {
      EXPECT_LT(std::fabs(qdd_solved[j] - on.qdd[j]) * w[j] / qdd_norm, tol)
          << "x and q'' disagree at " << m.coords[j].name;
    }
    // the residual in long double (its own round-off in double would be up to n eps of the scale)
    using VecLd = Eigen::Matrix<long double, Eigen::Dynamic, 1>;
    const Eigen::Map<const Eigen::VectorXd> Q(s.Q.data(), m.n);
    VecLd res =
        sys.M.cast<long double>() * on.qdd.cast<long double>() + sys.F.cast<long double>() - Q.cast<long double>();
    Eigen::VectorXd rhs = sys.F.cwiseAbs() + Q.cwiseAbs();
    for (std::size_t r = 0; r < m.specified.size(); ++r) {
      res[m.specified[r]] -= on.lambda[r];
      rhs[m.specified[r]] += std::fabs(on.lambda[r]);
    }
    // normwise backward error in the mass-normalised units of the errors above (E = diag(w)^-1):
    // |E res| / (|E |M| E| |E^-1 q''| + |E (|F| + |Q| + |P Lambda|)|), infinity norms
    const Eigen::VectorXd e = w.cwiseInverse();
    const double M_norm = (e.asDiagonal() * sys.M.cwiseAbs() * e.asDiagonal()).rowwise().sum().maxCoeff();
    const double e_res = static_cast<double>((e.cast<long double>().asDiagonal() * res).cwiseAbs().maxCoeff()) /
                         (M_norm * on.qdd.cwiseProduct(w).cwiseAbs().maxCoeff() + e.cwiseProduct(rhs).maxCoeff());
    wst.residual = std::max(wst.residual, e_res / (m.n * eps));
    EXPECT_LT(e_res, 2 * m.n * eps);
    if (solver == Solver::Articulated && multipliers_solved) {   // the two solvers against each other
      EXPECT_LT(weighted_error(on.qdd, by[0].qdd, w), tol) << "articulated against multipliers, cond " << kappa;
      if (!m.specified.empty()) {
        Eigen::VectorXd wl(m.specified.size());
        for (std::size_t r = 0; r < m.specified.size(); ++r) wl[r] = 1 / w[m.specified[r]];
        EXPECT_LT(weighted_error(on.lambda, by[0].lambda, wl), tol) << "articulated against multipliers";
      }
    }
  }
  return multipliers_solved ? Checked::Both : Checked::Articulated;
}

void print_worst() {
  for (int a = 0; a < 3; ++a) {
    std::printf("%s: largest error against the reference %.3g %s in q'', %.3g in Lambda; backward error %.3g n eps\n",
                a == 0   ? "multipliers"
                : a == 1 ? "articulated"
                         : "articulated, M~ indefinite",
                worst[a].qdd, a == 2 ? "kappa_ff eps" : "sqrt(kappa) eps", worst[a].lambda, worst[a].residual);
  }
}

class ChainTest : public ::testing::TestWithParam<int> {};

TEST_P(ChainTest, OrderNMatchesDenseSolve) {
  const int n_units = GetParam();
  for (int orbit = 0; orbit < 2; ++orbit) {
    for (int trial = 0; trial < 4; ++trial) {
      std::mt19937 rng(100 * n_units + 10 * orbit + trial);
      const Model m = Model::build(random_system(rng, n_units, orbit));
      SCOPED_TRACE(std::to_string(n_units) + " units, orbit " + std::to_string(orbit) + " trial " +
                   std::to_string(trial));
      expect_matches_dense(m, random_state(m, rng));
    }
  }
  print_worst();
}

INSTANTIATE_TEST_SUITE_P(Units, ChainTest, ::testing::Values(1, 2, 3, 5, 8, 13, 20));

// The same with the foreshortening (MODEL.md §2a) on random members: its additive kernels enter
// M~, h and the attachment blocks, which both solves take from the same place; the O(N) passes
// must still solve the dense equations they form.  Only systems with a stiffened member count.
// The second-order terms make M~ indefinite where the body's own M~ is nearly singular (a heavy
// payload on several tip-normalised modes) even at small deflections (docs/accuracy.md,
// "Geometric stiffening"): there the multipliers refuse with MassBlockError, and the
// articulated recursion, which needs only the free coordinates' block positive definite, is
// checked against the dense elimination.  Every state must be solved by the articulated one.
class StiffenedChainTest : public ::testing::TestWithParam<int> {};

TEST_P(StiffenedChainTest, OrderNMatchesDenseSolve) {
  const int n_units = GetParam();
  int tested = 0, indefinite = 0, refused = 0;
  for (int seed = 0; tested < 6 && seed < 60; ++seed) {
    std::mt19937 rng(7000 + 100 * n_units + seed);
    const bool orbit = seed % 2 == 1;
    const Model m = Model::build(random_system(rng, n_units, orbit, true));
    if (std::none_of(m.bodies.begin(), m.bodies.end(), [](const Body& b) { return b.stiffening != nullptr; })) continue;
    const auto s = random_state(m, rng);
    SCOPED_TRACE(std::to_string(n_units) + " units, orbit " + std::to_string(orbit) + " seed " + std::to_string(seed));
    const Checked c = expect_matches_dense(m, s);
    indefinite += c == Checked::Articulated;
    refused += c == Checked::Refused;
    tested += c != Checked::Refused;
  }
  std::printf(
      "%d units: %d stiffened chains checked, %d of them with an indefinite M~ (multipliers refused); "
      "%d refused by both (M_ff not positive definite)\n",
      n_units, tested, indefinite, refused);
  print_worst();
  EXPECT_EQ(tested, 6);
  EXPECT_LE(refused, 1);
}

INSTANTIATE_TEST_SUITE_P(Units, StiffenedChainTest, ::testing::Values(1, 3, 8));

// Chains of like units (same block size and specified set as the parent): the O(N) passes take
// every block size at compile time there, the path of long homogeneous chains.  Parameters
// still differ from unit to unit.
TEST(LikeUnitsChain, OrderNMatchesDenseSolve) {
  for (int trial = 0; trial < 12; ++trial) {
    std::mt19937 rng(4000 + trial);
    const bool orbit = trial % 2 == 1;
    SystemDesc d = random_system(rng, 1, orbit);
    const UnitDesc first = d.units[0];
    for (int k = 1; k < 9; ++k) {
      UnitDesc u = random_system(rng, 1, false).units[0];
      // the structure of the first unit, this unit's masses, lengths and stiffnesses
      if (!first.deployable) {
        u.deployable.reset();
      } else if (!u.deployable) {
        u.deployable = first.deployable;
      }
      u.modes = first.modes;
      u.longitudinal_modes = first.longitudinal_modes;
      if (first.joint.rigid != u.joint.rigid) u.joint = first.joint;
      u.payload = first.payload;
      u.alpha = first.alpha;
      u.length = first.length;
      if (u.deployable)
        u.length.initial = 0.5 * (std::max(u.slewing.L, u.deployable->L) + u.slewing.L + u.deployable->L);
      u.modal_damping.assign(u.modes, 0.0);
      d.units.push_back(u);
    }
    const Model m = Model::build(d);
    int like = 0;
    for (std::size_t i = 2; i < m.bodies.size(); ++i) {
      like += m.bodies[i].n == m.bodies[i - 1].n && m.bodies[i].n_spec == m.bodies[i - 1].n_spec;
    }
    ASSERT_GE(like, 7) << "trial " << trial;
    SCOPED_TRACE("trial " + std::to_string(trial));
    expect_matches_dense(m, random_state(m, rng));
  }
}

// The payload's kernels against the kernels of another body: a point payload (J_tip = 0) at the
// tip of unit k is the same point mass as unit k + 1's joint mass m_J, which sits at that tip (the
// offset d is 0) and belongs to unit k + 1's own kernel.  The kinetic energies are the same on
// d = d' = 0, so moving the mass there leaves q'' and the multipliers as they were, but for those
// of the offsets d (specified at 0), which carry m_J in one chain and not in the other: up to the
// round-off of the two O(N) solves, a few sqrt(kappa) eps each (ChainTest): measured at most
// 2.3 sqrt(kappa) eps over these 8 chains, bound 10 sqrt(kappa) eps.  A runtime that
// skips the payload's kernels of a unit that carries one, or a payload kernel that drops a term of
// m_tip, fails here (the J_tip terms are checked against the reference in kernels_test).
TEST(Payload, AtTheTipIsTheNextUnitsJointMass) {
  for (int trial = 0; trial < 8; ++trial) {
    std::mt19937 rng(6000 + trial);
    SystemDesc a = random_system(rng, 3, trial % 2 == 1);
    for (UnitDesc& u : a.units) u.payload.reset();
    const int k = trial % 3 == 2 ? 1 : 0;
    a.units[k].payload = Payload{testing::uni(rng, 20, 300), 0.0};
    SystemDesc b = a;
    b.units[k].payload.reset();
    b.units[k + 1].joint.mass += a.units[k].payload->mass;
    const Model ma = Model::build(a), mb = Model::build(b);
    const testing::RandomState s = random_state(ma, rng);
    Workspace wa(ma), wb(mb);
    const Solved ra = solve(ma, wa, s, false), rb = solve(mb, wb, s, false);
    DenseSystem sys;
    dense_system(ma, wa, s.q.data(), s.qd.data(), sys);
    const Eigen::VectorXd w = sys.M.diagonal().cwiseSqrt();
    const Eigen::MatrixXd Ms = w.cwiseInverse().asDiagonal() * sys.M * w.cwiseInverse().asDiagonal();
    const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Ms, Eigen::EigenvaluesOnly).eigenvalues();
    const double tol = 10 * std::sqrt(ev.maxCoeff() / ev.minCoeff()) * std::numeric_limits<double>::epsilon();
    SCOPED_TRACE("trial " + std::to_string(trial) + ", payload on unit " + std::to_string(k + 1));
    EXPECT_LT(weighted_error(ra.qdd, rb.qdd, w), tol);
    if (!ma.specified.empty()) {
      Eigen::VectorXd wl(ma.specified.size());
      for (std::size_t r = 0; r < ma.specified.size(); ++r) {
        const Coordinate& c = ma.coords[ma.specified[r]];
        const bool offset = (c.kind == CoordKind::Dx && c.name != "s") || c.kind == CoordKind::Dy;
        wl[r] = offset ? 0 : 1 / w[ma.specified[r]];
      }
      EXPECT_LT(weighted_error(ra.lambda, rb.lambda, wl), tol);
    }
  }
}

// A workspace keeps state between evaluations (the shape integrals of the last length): one
// reused across different states gives bit for bit what a fresh one gives.
TEST(ReusedWorkspace, SameResultAsAFreshOne) {
  int telescopic = 0;
  for (int trial = 0; trial < 8; ++trial) {
    std::mt19937 rng(5000 + trial);
    const Model m = Model::build(random_system(rng, 4, trial % 2 == 1));
    for (const Body& b : m.bodies) telescopic += b.kernel->integrals != nullptr;
    Workspace reused(m);
    for (int step = 0; step < 3; ++step) {
      const testing::RandomState s = random_state(m, rng);
      Workspace fresh(m);
      const Solved a = solve(m, reused, s, false);
      const Solved b = solve(m, fresh, s, false);
      for (int j = 0; j < m.n; ++j)
        ASSERT_EQ(a.qdd[j], b.qdd[j]) << "trial " << trial << " step " << step << " q''_" << j;
    }
  }
  EXPECT_GT(telescopic, 4);   // the chains have length-dependent integrals to keep
}

// q~(q) of every body, stacked, with the frame origins of the units relative to the root's
// (D itself is ~7e6 m in orbit: its finite differences would keep 3 digits).
Eigen::VectorXd decoupled(const Model& m, Workspace& ws, const std::vector<double>& q, const std::vector<double>& qd) {
  kinematics(m, ws, q.data(), qd.data());
  Eigen::VectorXd out(m.n);
  for (std::size_t i = 0; i < m.bodies.size(); ++i) {
    out.segment(m.bodies[i].offset, m.bodies[i].n) = ws.bodies[i].qt;
    if (i > 0) out.segment<2>(m.bodies[i].offset) = ws.bodies[i].D_rel;
  }
  return out;
}

// R^V with the units' D rows taken relative to the root's, like decoupled().
Eigen::MatrixXd relative_rows(const Model& m, Eigen::MatrixXd RV) {
  for (std::size_t i = 1; i < m.bodies.size(); ++i) RV.middleRows<2>(m.bodies[i].offset) -= RV.topRows<2>();
  return RV;
}

// With `stiffened`, the foreshortening on random members: its attachment blocks (the child's
// root moves inward by the parent's c) against the kinematics they come from.
void velocity_transformation_matches_finite_differences(bool stiffened) {
  for (int trial = 0; trial < 6; ++trial) {
    std::mt19937 rng(900 + trial + (stiffened ? 50 : 0));
    const Model m = Model::build(random_system(rng, 1 + trial, trial % 2 == 0, stiffened));
    Workspace ws(m);
    const auto s = random_state(m, rng);
    DenseSystem sys;
    dense_system(m, ws, s.q.data(), s.qd.data(), sys);
    const Eigen::MatrixXd RV = relative_rows(m, sys.RV);
    // R^V columns: dq~/dq_j (the offsets d_j are specified at 0, but the derivative is general)
    for (int j = 0; j < m.n; ++j) {
      const Coordinate& c = m.coords[j];
      const bool unit_offset = (c.kind == CoordKind::Dx && c.name != "s");
      if (unit_offset) continue;   // the unit kernels evaluate shapes at d_x = 0 (d_x is always 0)
      const double h = 1e-6 * std::max(1.0, std::fabs(s.q[j]));
      auto qp = s.q, qm = s.q;
      qp[j] += h;
      qm[j] -= h;
      const Eigen::VectorXd col = (decoupled(m, ws, qp, s.qd) - decoupled(m, ws, qm, s.qd)) / (2 * h);
      const double scale = std::max(1.0, col.cwiseAbs().maxCoeff());
      EXPECT_LT((col - RV.col(j)).cwiseAbs().maxCoeff() / scale, 1e-6) << "column " << c.name;
    }
    // c = R^V' q' by central differences of R^V along q'
    const double h = 1e-6;
    auto qp = s.q, qm = s.q;
    for (int j = 0; j < m.n; ++j) {
      qp[j] += h * s.qd[j];
      qm[j] -= h * s.qd[j];
    }
    DenseSystem sp, sm;
    dense_system(m, ws, qp.data(), s.qd.data(), sp);
    dense_system(m, ws, qm.data(), s.qd.data(), sm);
    const Eigen::VectorXd qdv = Eigen::Map<const Eigen::VectorXd>(s.qd.data(), m.n);
    const Eigen::VectorXd c_fd = (sp.RV - sm.RV) / (2 * h) * qdv;
    kinematics(m, ws, s.q.data(), s.qd.data());
    Eigen::VectorXd c(m.n);
    for (std::size_t i = 0; i < m.bodies.size(); ++i) c.segment(m.bodies[i].offset, m.bodies[i].n) = ws.bodies[i].c;
    const double scale = std::max(1e-3, c.cwiseAbs().maxCoeff());
    EXPECT_LT((c - c_fd).cwiseAbs().maxCoeff() / scale, 1e-6) << "trial " << trial;
  }
}

TEST(VelocityTransformation, MatchesFiniteDifferencesOfTheKinematics) {
  velocity_transformation_matches_finite_differences(false);
}

TEST(VelocityTransformation, MatchesFiniteDifferencesOfTheKinematicsWithStiffening) {
  velocity_transformation_matches_finite_differences(true);
}

// dE/dt along (q', q'') from the O(N) solution equals Q.q' + Lambda.q'_s - dissipation:
// this ties the dynamics (M~, h, forces, R^V, multipliers) to the generated energies; with
// `stiffened`, the foreshortening's dynamics kernels to its energy kernels.
void power_balance(bool stiffened) {
  for (int trial = 0; trial < 12; ++trial) {
    std::mt19937 rng(5000 + trial + (stiffened ? 50 : 0));
    const bool orbit = trial % 3 != 0;
    const Model m0 = Model::build(random_system(rng, 1 + trial % 6, orbit, stiffened));
    const auto s = random_state(m0, rng);
    for (Solver solver : {Solver::Multipliers, Solver::Articulated}) {
      const Model m = with_solver(m0, solver);
      Workspace ws(m);
      const Solved on = solve(m, ws, s, false);
      double power = 0;
      for (int i = 0; i < m.n; ++i) power += s.Q[i] * s.qd[i];
      for (std::size_t r = 0; r < m.specified.size(); ++r) power += on.lambda[r] * s.qd[m.specified[r]];
      kinematics(m, ws, s.q.data(), s.qd.data());
      for (std::size_t i = 0; i < m.bodies.size(); ++i) {
        const Body& b = m.bodies[i];
        const BodyWork& w = ws.bodies[i];
        if (b.joint_damping != 0) power -= b.joint_damping * std::pow(w.qtd[3] - w.qtd[2], 2);
        for (std::size_t j = 0; j < b.modal_damping.size(); ++j) {
          power -= b.modal_damping[j] * std::pow(w.qtd[b.psi_local + 1 + j], 2);
        }
      }
      auto E_at = [&](double h) {
        std::vector<double> q(m.n), qd(m.n);
        for (int i = 0; i < m.n; ++i) {
          q[i] = s.q[i] + h * s.qd[i] + 0.5 * h * h * on.qdd[i];
          qd[i] = s.qd[i] + h * on.qdd[i];
        }
        if (!orbit) return energy(m, ws, q.data(), qd.data()).E_rel;
        OrbitDeviation dev;   // r - r0 without the round-off of r itself
        dev.dr = (s.q[0] - m.r0) + h * s.qd[0] + 0.5 * h * h * on.qdd[0];
        dev.dr_t = qd[0];
        dev.dtheta_t = (s.qd[1] - m.n0) + h * on.qdd[1];
        return energy(m, ws, q.data(), qd.data(), &dev).E_rel;
      };
      const double h = 1e-6;   // random stiff modes reach 3000 rad/s: (omega h)^4 ~ 1e-10
      const double dEdt = (8 * (E_at(h) - E_at(-h)) - (E_at(2 * h) - E_at(-2 * h))) / (12 * h);
      // natural scale: the largest power exchanged, |q'_j| |M q'' + F|_j
      DenseSystem sys;
      dense_system(m, ws, s.q.data(), s.qd.data(), sys);
      const Eigen::VectorXd qdv = Eigen::Map<const Eigen::VectorXd>(s.qd.data(), m.n);
      const double scale = (qdv.cwiseAbs().cwiseProduct((sys.M * on.qdd).cwiseAbs() + sys.F.cwiseAbs())).sum();
      // plus the round-off of the energy differences (E_rel ~ 1e8 J in orbit)
      const double noise = 1e-14 * std::fabs(E_at(0)) / h;
      EXPECT_LT(std::fabs(dEdt - power), 1e-7 * scale + noise)
          << solver_name(solver) << " trial " << trial << " dE/dt " << dEdt << " power " << power << " scale " << scale;
    }
  }
}

TEST(PowerBalance, EnergyRateEqualsPowerOfForces) { power_balance(false); }

TEST(PowerBalance, EnergyRateEqualsPowerOfForcesWithStiffening) { power_balance(true); }

// A body whose mass block is not positive definite (negative segment masses, which
// Model::build refuses, forced into the built model's parameters): the forward dynamics must
// refuse with the body, not return accelerations.
TEST(ErrorPaths, MassBlockNotPositiveDefiniteIsRefused) {
  std::mt19937 rng(77);
  Model m = Model::build(random_system(rng, 2, false));
  generated::BodyParams& p = m.bodies[1].params;
  p.slewing.m = -p.slewing.m;
  p.deployable.m = -p.deployable.m;
  p.m_J = p.m_tip = 0;
  Workspace ws(m);
  const auto s = random_state(m, rng);
  std::vector<double> qdd(m.n), lambda(m.specified.size());
  try {
    forward_dynamics(m, ws, s.q.data(), s.qd.data(), s.Q.data(), s.qdd_spec.data(), qdd.data(), lambda.data());
    ADD_FAILURE() << "no error for a negative mass";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("mass block of body 1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not positive definite"), std::string::npos) << e.what();
  }
}

// P^T M^-1 P singular: the specified rows of body 0 emptied (its B zeroed after the body terms,
// a degenerate joint frame, so that B^-1, which factor() forms, has no finite entry):
// multipliers::factor() must refuse with the body rather than return a factorization.
TEST(ErrorPaths, SingularConstraintMatrixIsRefused) {
  std::mt19937 rng(78);
  SystemDesc d = random_system(rng, 2, false);
  d.units[0].alpha.mode = CoordMode::Ramps;   // a specified joint angle: a row of A through B^-1
  const Model m = Model::build(d);
  ASSERT_GT(m.bodies[0].n_spec_joint, 0);
  Workspace ws(m);
  const auto s = random_state(m, rng);
  kinematics(m, ws, s.q.data(), s.qd.data());
  body_terms(m, ws);
  multipliers::factor(m, ws);   // regular: no error
  ws.bodies[0].B.setZero();
  try {
    multipliers::factor(m, ws);
    ADD_FAILURE() << "no error for a singular P^T M^-1 P";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("singular at body 0"), std::string::npos) << e.what();
  }
}

}   // namespace
}   // namespace flexsim
