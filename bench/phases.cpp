// Where one forward dynamics spends its time, per body and phase: kinematics(), body_terms(),
// factor(), solve_accelerations(), each timed with steady_clock, and the whole
// forward_dynamics() for comparison.  Best of 100 batches: the machine is shared, and the
// minimum is the least disturbed.  The chains:
//   rigid    N uniform rods on rigid revolute joints, no gravity, torques applied (the chain of
//            bench/peers_bench.cpp);
//   paper1   orbit + flexible platform + N telescopic units with 1 mode and a flexible joint,
//            alpha actuated, length locked (the chain of `make bench`, bench/rhs_bench.cpp);
//   paper3   the same with 3 modes per body.
// ns per body divides by the bodies (the paper chains' platform included).  --calls K runs K
// evaluations of each phase untimed, for `valgrind --tool=callgrind` (each phase is its own
// function there: inclusive instructions per phase, docs/performance.md).
//
//   build/flexsim_bench_phases [--chain rigid|paper1|paper3] [--solver multipliers|articulated] [--calls K] [N ...]
//   (default: 10 100 1000; the solver: the model's auto)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "chains.hpp"
#include "flexsim/body_terms.hpp"
#include "flexsim/forward_dynamics.hpp"
#include "flexsim/plant.hpp"
#include "flexsim/kinematics.hpp"

namespace {

using namespace flexsim;
using Clock = std::chrono::steady_clock;

double ns(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::nano>(b - a).count(); }

// A chain and the state of its benchmark.
struct Case {
  Model m;
  std::vector<double> q, qd, Q, spec, qdd, lambda;
  explicit Case(SystemDesc d) : m(Model::build(d)), q(m.n), qd(m.n), Q(m.n, 0.0), qdd(m.n) {
    spec.assign(m.specified.size(), 0.0);
    lambda.resize(m.specified.size());
  }
};

Case make_case(const std::string& chain, int N) {
  if (chain == "rigid") {
    Case c(bench::rigid_chain(N));
    std::fill(c.q.begin(), c.q.end(), 0.1);
    std::fill(c.qd.begin(), c.qd.end(), 0.2);
    std::fill(c.Q.begin(), c.Q.end(), 1.0);
    return c;
  }
  Case c(bench::paper_chain(N, chain == "paper1" ? 1 : 3));   // the state of bench/rhs_bench.cpp
  const Plant plant(c.m);
  const std::vector<double> y = plant.initial_state();
  plant.full_state(0, y.data(), c.q.data(), c.qd.data());
  for (int i : c.m.integrated) {
    if (c.m.coords[i].mode == CoordMode::Actuated) c.Q[i] = 10;
  }
  return c;
}

}   // namespace

int main(int argc, char** argv) {
  std::vector<int> sizes;
  std::string chain = "rigid";
  long calls = 0;
  Solver solver = Solver::Auto;
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--chain") && a + 1 < argc) {
      chain = argv[++a];
    } else if (!std::strcmp(argv[a], "--solver") && a + 1 < argc) {
      const std::string v = argv[++a];
      solver = v == "multipliers" ? Solver::Multipliers : v == "articulated" ? Solver::Articulated : Solver::Auto;
      if (solver == Solver::Auto) {
        std::fprintf(stderr, "flexsim_bench_phases: --solver must be multipliers or articulated, not '%s'\n",
                     v.c_str());
        return 2;
      }
    } else if (!std::strcmp(argv[a], "--calls") && a + 1 < argc) {
      calls = std::atol(argv[++a]);
    } else {
      sizes.push_back(std::atoi(argv[a]));
    }
  }
  if (chain != "rigid" && chain != "paper1" && chain != "paper3") {
    std::fprintf(stderr, "flexsim_bench_phases: --chain must be rigid, paper1 or paper3, not '%s'\n", chain.c_str());
    return 2;
  }
  if (sizes.empty()) sizes = {10, 100, 1000};
  if (calls == 0) {
    std::printf("%s chain, ns per body (best of 100 batches)\n", chain.c_str());
    std::printf("%6s %11s %11s %11s %11s %11s | %17s\n", "N", "kinematics", "body_terms", "factor", "solve", "sum",
                "forward_dynamics");
  }
  for (int N : sizes) {
    if (N < 1 || calls < 0) {
      std::fprintf(stderr, "flexsim_bench_phases: N and K must be positive integers\n");
      return 2;
    }
    Case c = make_case(chain, N);
    if (solver != Solver::Auto) c.m.solver = solver;
    const Model& m = c.m;
    if (calls == 0 && N == sizes.front()) std::printf("solver: %s\n", solver_name(m.solver));
    Workspace ws(m);
    auto phases = [&](Clock::time_point* t) {
      if (t) t[0] = Clock::now();
      kinematics(m, ws, c.q.data(), c.qd.data());
      if (t) t[1] = Clock::now();
      body_terms(m, ws);
      if (t) t[2] = Clock::now();
      factor(m, ws);
      if (t) t[3] = Clock::now();
      solve_accelerations(m, ws, c.Q.data(), true, c.spec.data(), c.qdd.data(), c.lambda.data());
      if (t) t[4] = Clock::now();
    };
    if (calls > 0) {   // for callgrind: no clock calls
      for (long r = 0; r < calls; ++r) phases(nullptr);
      std::printf("%s chain, N = %d (%zu bodies): %ld calls of each phase\n", chain.c_str(), N, m.bodies.size(), calls);
      continue;
    }
    const int reps = std::max(1, 20000 / N);
    double best[5] = {1e300, 1e300, 1e300, 1e300, 1e300};
    for (int batch = 0; batch < 100; ++batch) {
      double t[4] = {0, 0, 0, 0};
      for (int r = 0; r < reps; ++r) {
        Clock::time_point s[5];
        phases(s);
        for (int j = 0; j < 4; ++j) t[j] += ns(s[j], s[j + 1]);
      }
      const auto w0 = Clock::now();
      for (int r = 0; r < reps; ++r) {
        forward_dynamics(m, ws, c.q.data(), c.qd.data(), c.Q.data(), c.spec.data(), c.qdd.data(), c.lambda.data());
      }
      const double whole = ns(w0, Clock::now());
      for (int j = 0; j < 4; ++j) best[j] = std::min(best[j], t[j]);
      best[4] = std::min(best[4], whole);
    }
    const double per = 1.0 / (static_cast<double>(reps) * static_cast<double>(m.bodies.size()));
    std::printf("%6d %11.1f %11.1f %11.1f %11.1f %11.1f | %17.1f\n", N, best[0] * per, best[1] * per, best[2] * per,
                best[3] * per, (best[0] + best[1] + best[2] + best[3]) * per, best[4] * per);
  }
  return 0;
}
