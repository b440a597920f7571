// One forward dynamics of a chain of flexible units, spatial against planar (issue 25's speed
// target for the spatial flexible unit: at most 2.5 times the planar 1-mode unit), ns a body,
// best of the rounds, the four chains' batches interleaved in each round so that load from other
// processes hits them alike.  The chains (ground, no gravity, N units on rigid joints without
// joint mass or rotor, alpha actuated; docs/spatial.md, "Speed"):
//   fixed        spatial, fixed-length units (200 kg, 7.5 m) with nv = nw = 1, EI = EI_w = 5.5e5,
//                joints about z, y, z, ...
//   fixed_planar the planar model's chain of 1-mode fixed-length units (the same rods)
//   tele         spatial, telescopic units (slewing 200 kg on 7.5 m, deployable 100 kg on 5 m,
//                l = 10 m free), nv = nw = 1, the same axes
//   tele_planar  the planar model's chain of 1-mode telescopic units (the same segments)
// The state: alpha_k = 0.1 sin k, alpha_k' = 0.2 cos k, torques 10 sin 2k; the j-th modal
// coordinate of the chain 0.01 sin j, its rate 0.02 cos j; l_k = 10 m, l_k' = 0.02 cos k; the calls
// alternate it with a second state (alpha + 0.05, alpha' - 0.03, l + 0.05, l' - 0.01, modal
// + 0.005, their rates - 0.01).  --calls K runs K
// calls of one chain (--chain) untimed, for `valgrind --tool=callgrind
// --toggle-collect='flexsim::spatial::forward_dynamics*'` (or flexsim::forward_dynamics* for a
// planar chain): instructions a body = the inclusive count / (K N).
//
//   build/flexsim_bench_spatial_flexible [--rounds R] [--chain NAME --calls K] [N ...]   (default: 100 1000)
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "flexsim/forward_dynamics.hpp"
#include "flexsim/spatial/dynamics.hpp"
#include "flexsim/workspace.hpp"

namespace {

using namespace flexsim;

SystemDesc flexible_chain(int n, bool spatial, bool tele) {
  SystemDesc d;
  d.name = "flexible_chain";
  d.model = spatial ? ModelKind::Spatial : ModelKind::Planar;
  d.env.type = EnvType::Ground;
  d.env.gravity = GravityModel::None;
  for (int k = 0; k < n; ++k) {
    UnitDesc u;
    u.slewing = {200, 7.5, 5.5e5, 0};
    u.joint.rigid = true;
    u.joint.mass = 0;
    u.joint.rotor_inertia = 0;
    u.modes = 1;
    u.modes_w = spatial ? 1 : 0;
    if (spatial) u.slewing_w.EI_w = 5.5e5;
    if (spatial) u.joint.axis = k % 2 == 0 ? std::array<double, 3>{0, 0, 1} : std::array<double, 3>{0, 1, 0};
    if (tele) {
      u.deployable = Segment{100, 5, 5.5e5, 0};
      if (spatial) u.deployable_w.EI_w = 5.5e5;
      u.length.mode = CoordMode::Free;
      u.length.initial = 10;
    }
    u.alpha.mode = CoordMode::Actuated;
    d.units.push_back(u);
  }
  return d;
}

/// The chain's two states (the timed calls alternate them: no call repeats the one before) and
/// torques by its coordinates' names (Coordinates, both models).
struct State {
  std::vector<double> q[2], qd[2], Q, qdd, lambda;
  State(const Coordinates& m, std::size_t n_specified) : Q(m.n, 0.0), qdd(m.n), lambda(n_specified) {
    for (int s = 0; s < 2; ++s) {
      q[s].resize(m.n);
      qd[s].resize(m.n);
    }
    int k = 0, j = 0;
    for (int i = 0; i < m.n; ++i) {
      const std::string& name = m.coords[i].name;
      double x, v, dx, dv;   // the first state, the second's change
      if (name.rfind("alpha_", 0) == 0) {
        ++k;
        x = 0.1 * std::sin(k), v = 0.2 * std::cos(k), dx = 0.05, dv = -0.03;
        Q[i] = 10 * std::sin(2 * k);
      } else if (name.rfind("length_", 0) == 0) {
        x = 10, v = 0.02 * std::cos(k), dx = 0.05, dv = -0.01;
      } else {
        ++j;
        x = 0.01 * std::sin(j), v = 0.02 * std::cos(j), dx = 0.005, dv = -0.01;
      }
      q[0][i] = x, qd[0][i] = v, q[1][i] = x + dx, qd[1][i] = v + dv;
    }
  }
};

/// One chain: its model, workspace and state; call() is one forward dynamics.
struct Chain {
  virtual ~Chain() = default;
  virtual void call(long i) = 0;   ///< with the state i % 2
  virtual double last() const = 0;
};

struct SpatialChain : Chain {
  spatial::Model m;
  spatial::Workspace ws;
  State s;
  explicit SpatialChain(const SystemDesc& d) : m(spatial::Model::build(d)), ws(m), s(m, m.specified.size()) {}
  void call(long i) override {
    spatial::forward_dynamics(m, ws, s.q[i & 1].data(), s.qd[i & 1].data(), s.Q.data(), nullptr, s.qdd.data(),
                              s.lambda.data());
  }
  double last() const override { return s.qdd.back(); }
};

struct PlanarChain : Chain {
  Model m;
  Workspace ws;
  State s;
  explicit PlanarChain(const SystemDesc& d) : m(Model::build(d)), ws(m), s(m, m.specified.size()) {}
  void call(long i) override {
    forward_dynamics(m, ws, s.q[i & 1].data(), s.qd[i & 1].data(), s.Q.data(), nullptr, s.qdd.data(), s.lambda.data());
  }
  double last() const override { return s.qdd.back(); }
};

const char* const kNames[4] = {"fixed", "fixed_planar", "tele", "tele_planar"};

std::unique_ptr<Chain> make(int which, int n) {
  const bool spatial = which % 2 == 0, tele = which >= 2;
  const SystemDesc d = flexible_chain(n, spatial, tele);
  if (spatial) return std::make_unique<SpatialChain>(d);
  return std::make_unique<PlanarChain>(d);
}

volatile double g_sink = 0;

double seconds(Chain& c, long calls) {
  const auto t0 = std::chrono::steady_clock::now();
  for (long i = 0; i < calls; ++i) {
    c.call(i);
    g_sink = g_sink + c.last();
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}   // namespace

int main(int argc, char** argv) {
  int rounds = 7;
  long calls = 0;
  std::string only;
  std::vector<int> sizes;
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--rounds") && a + 1 < argc)
      rounds = std::atoi(argv[++a]);
    else if (!std::strcmp(argv[a], "--calls") && a + 1 < argc)
      calls = std::atol(argv[++a]);
    else if (!std::strcmp(argv[a], "--chain") && a + 1 < argc)
      only = argv[++a];
    else if (std::atoi(argv[a]) > 0)
      sizes.push_back(std::atoi(argv[a]));
    else {
      std::fprintf(stderr, "usage: flexsim_bench_spatial_flexible [--rounds R] [--chain NAME --calls K] [N ...]\n");
      return 2;
    }
  }
  if (sizes.empty()) sizes = {100, 1000};
  if (calls > 0) {   // callgrind: one chain, untimed
    for (int w = 0; w < 4; ++w)
      if (only == kNames[w]) {
        const std::unique_ptr<Chain> c = make(w, sizes[0]);
        for (long i = 0; i < calls; ++i) c->call(i);
        std::printf("%s N = %d: %ld calls, last qdd %.17g\n", kNames[w], sizes[0], calls, c->last());
        return 0;
      }
    std::fprintf(stderr, "flexsim_bench_spatial_flexible: --calls needs --chain fixed|fixed_planar|tele|tele_planar\n");
    return 2;
  }
  std::printf("%6s %12s %12s %12s %12s %8s %8s   (ns a body, best of %d)\n", "N", kNames[0], kNames[1], kNames[2],
              kNames[3], "fixed/p", "tele/p", rounds);
  for (int n : sizes) {
    std::unique_ptr<Chain> c[4];
    long iters[4];
    double best[4];
    for (int w = 0; w < 4; ++w) {   // batches of >= 20 ms
      c[w] = make(w, n);
      iters[w] = 1;
      while (seconds(*c[w], iters[w]) < 0.02) iters[w] *= 2;
      best[w] = 1e300;
    }
    for (int r = 0; r < rounds; ++r)
      for (int w = 0; w < 4; ++w) best[w] = std::fmin(best[w], seconds(*c[w], iters[w]) / iters[w] * 1e9 / n);
    std::printf("%6d %12.1f %12.1f %12.1f %12.1f %8.2f %8.2f\n", n, best[0], best[1], best[2], best[3],
                best[0] / best[1], best[2] / best[3]);
  }
  return 0;
}
