// Time of one forward dynamics of a scene at its initial state (what `flexsim accel` prints the
// result of), averaged over N evaluations after one warm-up evaluation.
//
//   build/flexsim_bench_accel SCENE [N]         (default N: 10000)
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <vector>

#include "flexsim/forward_dynamics.hpp"
#include "flexsim/plant.hpp"
#include "flexsim/scene.hpp"

int main(int argc, char** argv) {
  using namespace flexsim;
  if (argc < 2) {
    std::fprintf(stderr, "usage: flexsim_bench_accel SCENE [N]\n");
    return 2;
  }
  const long repeat = argc > 2 ? std::atol(argv[2]) : 10000;
  if (repeat < 1) {
    std::fprintf(stderr, "flexsim_bench_accel: N must be >= 1\n");
    return 2;
  }
  try {
    const Scene scene = load_scene(argv[1]);
    const Model m = Model::build(scene.system);
    Plant plant(m);
    const std::vector<double> y = plant.initial_state();
    std::vector<double> ydot(y.size());
    plant.rhs(0, y.data(), ydot.data());   // the state, and the warm-up
    const std::vector<double>& q = plant.q();
    const std::vector<double>& qd = plant.qd();
    std::vector<double> Q(m.n, 0.0), spec(m.specified.size(), 0.0), out(m.n), lam(m.specified.size());
    for (int c : m.integrated) {
      if (m.coords[c].mode == CoordMode::Actuated) Q[c] = m.coords[c].force;
    }
    Workspace& ws = plant.workspace();
    const auto t0 = std::chrono::steady_clock::now();
    for (long i = 0; i < repeat; ++i) {
      forward_dynamics(m, ws, q.data(), qd.data(), Q.data(), spec.data(), out.data(), lam.data());
    }
    const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
    std::printf("ns_per_evaluation %.1f\n", ns / repeat);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "flexsim_bench_accel: %s\n", e.what());
    return 1;
  }
  return 0;
}
