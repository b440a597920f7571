// Where one forward dynamics spends its time, per body and phase, on the rigid chain of
// bench/peers_bench.cpp (N uniform rods, rigid revolute joints, no gravity, torques applied):
// kinematics(), body_terms(), factor_constraints(), solve_accelerations(), each timed with
// steady_clock, and the whole forward_dynamics() for comparison.  Best of 100 batches: the
// machine is shared, and the minimum is the least disturbed.
//
//   build/flexsim_bench_phases [N ...]          (default: 10 100 1000)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "flexsim/body_terms.hpp"
#include "flexsim/forward_dynamics.hpp"
#include "flexsim/kinematics.hpp"
#include "chains.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double ns(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::nano>(b - a).count(); }

}  // namespace

int main(int argc, char** argv) {
  using namespace flexsim;
  std::vector<int> sizes;
  for (int a = 1; a < argc; ++a) sizes.push_back(std::atoi(argv[a]));
  if (sizes.empty()) sizes = {10, 100, 1000};
  std::printf("rigid chain, ns per body (best of 100 batches)\n");
  std::printf("%6s %11s %11s %11s %11s %11s | %17s\n", "N", "kinematics", "body_terms", "factor", "solve", "sum",
              "forward_dynamics");
  for (int N : sizes) {
    if (N < 1) {
      std::fprintf(stderr, "flexsim_bench_phases: N must be a positive integer\n");
      return 2;
    }
    const Model m = Model::build(bench::rigid_chain(N));
    Workspace ws(m);
    std::vector<double> q(m.n, 0.1), qd(m.n, 0.2), Q(m.n, 1.0), qdd(m.n);
    std::vector<double> spec(m.specified.size(), 0.0), lambda(m.specified.size());
    const int reps = std::max(1, 20000 / N);
    double best[5] = {1e300, 1e300, 1e300, 1e300, 1e300};
    for (int batch = 0; batch < 100; ++batch) {
      double t[4] = {0, 0, 0, 0};
      for (int r = 0; r < reps; ++r) {
        const auto a = Clock::now();
        kinematics(m, ws, q.data(), qd.data());
        const auto b = Clock::now();
        body_terms(m, ws);
        const auto c = Clock::now();
        factor_constraints(m, ws);
        const auto d = Clock::now();
        solve_accelerations(m, ws, Q.data(), true, spec.data(), qdd.data(), lambda.data());
        const auto e = Clock::now();
        t[0] += ns(a, b);
        t[1] += ns(b, c);
        t[2] += ns(c, d);
        t[3] += ns(d, e);
      }
      const auto w0 = Clock::now();
      for (int r = 0; r < reps; ++r) {
        forward_dynamics(m, ws, q.data(), qd.data(), Q.data(), spec.data(), qdd.data(), lambda.data());
      }
      const double whole = ns(w0, Clock::now());
      for (int j = 0; j < 4; ++j) best[j] = std::min(best[j], t[j]);
      best[4] = std::min(best[4], whole);
    }
    const double per = 1.0 / (static_cast<double>(reps) * N);
    std::printf("%6d %11.1f %11.1f %11.1f %11.1f %11.1f | %17.1f\n", N, best[0] * per, best[1] * per, best[2] * per,
                best[3] * per, (best[0] + best[1] + best[2] + best[3]) * per, best[4] * per);
  }
  return 0;
}
