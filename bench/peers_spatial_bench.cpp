// One forward dynamics (state -> joint accelerations) of the spatial rigid chain of issue 25 in
// flexsim, MuJoCo 2.2, Simbody 3.7 and DART 6.12: first the accelerations are checked against
// each other and against flexsim's dense long-double solve, then each engine is timed.
//
//   build-peers/flexsim_bench_peers_spatial [--quick]      (make bench-peers)
//
// The chain (bench/spatial_chain.hpp): N uniform rods of 7.5 m and 200 kg, revolute joints
// alternating about z and y of the parent's tip frame (joint 1 about z at the origin), no gravity,
// at q_k = 0.1 sin k, qd_k = 0.2 cos k with torques 10 sin 2k N m.
//
// Timed call, the same in every engine: load q and qd (alternating between two states, so that
// no engine can keep its kinematics from the previous call) and compute qdd; the torques are
// stored once.  Each engine's call is in its own file: spatial_flexsim.cpp
// (spatial::forward_dynamics, no multipliers), spatial_mujoco.cpp (mj_forward), spatial_simbody.cpp
// (realize(Stage::Acceleration)), spatial_dart.cpp (Skeleton::computeForwardDynamics).  The result:
// the median over interleaved batches of the time per call.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "spatial_chain.hpp"
#include "timing.hpp"

namespace {

using namespace flexsim::bench;
using namespace flexsim::bench::spatial;

using Factory = std::function<std::unique_ptr<PeerChain>(int)>;

struct Engine {
  const char* tag;   // in the column heads
  Factory make;
  bool timed;   // the dense solve is not
  int max_n;   // the largest N it is built for
};

/// The engines in the order of the tables.  The first, flexsim's O(N) recursion, is the
/// reference of the agreement table and the others' times are given over its.
constexpr int kAny = std::numeric_limits<int>::max();
const std::vector<Engine> kEngines = {{"fx", [](int n) { return flexsim_chain(n); }, true, kAny},
                                      {"dense", [](int n) { return flexsim_dense_chain(n); }, false, 200},
                                      {"MJ", [](int n) { return mujoco_chain(n); }, true, kAny},
                                      {"SB", [](int n) { return simbody_chain(n); }, true, kAny},
                                      {"DA", [](int n) { return dart_chain(n); }, true, kAny}};

/// The line masses' filler: Simbody (which accepts zero) with no inertia about a rod's axis
/// against kRodAxialFiller, the largest difference over the sizes up to 100.
void print_filler_effect(const std::vector<int>& sizes) {
  double worst = 0;
  int at = 0;
  for (int n : sizes) {
    if (n > 100) continue;
    const ChainState s = issue_state(n);
    auto filled = simbody_chain(n, kRodAxialFiller), line = simbody_chain(n, 0.0);
    filled->set_torques(s.tau);
    line->set_torques(s.tau);
    filled->forward(s);
    line->forward(s);
    const double d = rel_diff(filled->qdd(), line->qdd());
    if (d >= worst) {
      worst = d;
      at = n;
    }
  }
  std::printf(
      "filler I_axial = %g kg m^2: Simbody's qdd differs from the line masses' by %.1e at most (N = %d; "
      "N <= 100)\n",
      kRodAxialFiller, worst, at);
}

struct Row {
  int n = 0;
  std::vector<double> ns;   // median time per call, per engine (NaN: not timed, the engines disagree)
  std::vector<double> diff;   // max|qdd - qdd_ref| / max|qdd_ref| per engine
  std::vector<double> res_ref;   // the reference's qdd in each engine's equations (PeerChain::residual)
  double kinetic = 0;   // the largest relative difference of 1/2 qd^T M qd of any two
};

/// The chains at issue_state(n) (a null chain: not built at this N): each engine's
/// accelerations against the first's, the first's in each engine's equations of motion.
Row check(int n, const std::vector<std::unique_ptr<PeerChain>>& chains) {
  Row r;
  r.n = n;
  const ChainState s = issue_state(n);
  std::vector<double> ref, ke;
  for (const auto& c : chains) {
    if (!c) {
      r.diff.push_back(NAN);
      r.res_ref.push_back(NAN);
      continue;
    }
    c->set_torques(s.tau);
    c->forward(s);
    if (ref.empty()) ref = c->qdd();
    r.diff.push_back(rel_diff(c->qdd(), ref));
    r.res_ref.push_back(c->residual(ref));
    ke.push_back(c->kinetic_energy());
  }
  for (size_t i = 0; i < ke.size(); ++i) {
    for (size_t j = 0; j < i; ++j) r.kinetic = std::max(r.kinetic, std::fabs(ke[i] - ke[j]) / ke[j]);
  }
  return r;
}

/// An engine agrees with the reference, or its equations of motion hold at the reference's
/// accelerations and the difference is its solve's: a dense factorization's error grows with
/// kappa(M), 4e7 at N = 100 and 4e11 at N = 1000 (MuJoCo, and flexsim's dense solve in long double).
bool agrees(const Row& r, const std::vector<std::string>& names) {
  bool ok = true;
  for (size_t i = 1; i < names.size(); ++i) {
    if (!(std::isnan(r.diff[i]) || r.diff[i] <= 1e-9 || r.res_ref[i] <= 1e-9)) {
      std::fprintf(stderr,
                   "FAIL N=%d: %s's qdd differs from %s's by %.3e, and its equations do not hold there "
                   "(%.3e)\n",
                   r.n, names[i].c_str(), names[0].c_str(), r.diff[i], r.res_ref[i]);
      ok = false;
    }
  }
  if (!(r.kinetic <= 1e-12)) {
    std::fprintf(stderr, "FAIL N=%d: the kinetic energies differ by %.3e (gate 1e-12)\n", r.n, r.kinetic);
    ok = false;
  }
  return ok;
}

/// Median time per call of each engine, its batches interleaved with the others'.
std::vector<double> time_calls(int n, const std::vector<std::unique_ptr<PeerChain>>& chains, double batch_s,
                               int batches) {
  const ChainState states[2] = {issue_state(n), other_state(n)};
  std::vector<Timing> t;
  std::vector<size_t> timed;   // indices in chains
  for (size_t i = 0; i < chains.size(); ++i) {
    if (!kEngines[i].timed || !chains[i]) continue;
    PeerChain* p = chains[i].get();
    t.emplace_back([p, &states](long j) { p->forward(states[j & 1]); }, [p] { return p->last_qdd(); });
    timed.push_back(i);
  }
  for (Timing& x : t) x.calibrate(batch_s);
  for (int b = 1; b < batches; ++b) {
    for (Timing& x : t) x.sample();
  }
  std::vector<double> ns(chains.size(), NAN);
  for (size_t k = 0; k < t.size(); ++k) ns[timed[k]] = t[k].median_ns();
  return ns;
}

/// A table entry: NaN (not computed) as "-".
void print_e(double x) {
  if (std::isnan(x)) {
    std::printf(" %8s", "-");
  } else {
    std::printf(" %8.1e", x);
  }
}

}   // namespace

int main(int argc, char** argv) {
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0) {
      quick = true;
    } else {
      std::fprintf(stderr, "usage: %s [--quick]\n", argv[0]);
      return 2;
    }
  }
  const std::vector<int> sizes =
      quick ? std::vector<int>{1, 10, 100, 1000} : std::vector<int>{1, 2, 5, 10, 20, 50, 100, 200, 500, 1000};
  const double batch_s = quick ? 0.01 : 0.03;
  const int batches = quick ? 5 : 15;
  std::vector<std::string> names;
  for (const Engine& e : kEngines) names.push_back(e.make(1)->name() + " (" + e.tag + ")");

  std::printf("spatial rigid chain: rods m = %g kg, L = %g m, I_cm = %g kg m^2, joints z, y, z, ...\n", kRodMass,
              kRodLength, kRodIcm);
  std::printf("engines:");
  for (const std::string& s : names) std::printf(" %s", s.c_str());
  std::printf("\ntiming: median over %d interleaved batches of >= %.0f ms, two states alternated\n", batches,
              batch_s * 1e3);
  print_filler_effect(sizes);
  std::printf("\n");
  std::fflush(stdout);

  std::vector<Row> rows;
  bool failed = false;
  for (int n : sizes) {
    std::vector<std::unique_ptr<PeerChain>> chains;
    for (const Engine& e : kEngines) chains.push_back(n <= e.max_n ? e.make(n) : nullptr);
    rows.push_back(check(n, chains));
    if (agrees(rows.back(), names)) {
      rows.back().ns = time_calls(n, chains, batch_s, batches);
    } else {
      rows.back().ns.assign(names.size(), NAN);   // not timed
      failed = true;
    }
    std::fprintf(stderr, "  N = %4d done\n", n);
  }

  std::vector<size_t> peers;   // the timed engines after flexsim
  for (size_t i = 1; i < kEngines.size(); ++i) {
    if (kEngines[i].timed) peers.push_back(i);
  }
  std::printf("\ntime per call, ns (median), each peer's over flexsim's, and the fastest peer's\n%5s %10s", "N",
              "fx ns");
  for (size_t i : peers) std::printf(" %10s", (std::string(kEngines[i].tag) + " ns").c_str());
  for (size_t i : peers) std::printf(" %7s", (std::string(kEngines[i].tag) + "/fx").c_str());
  std::printf(" %8s\n", "best/fx");
  for (const Row& r : rows) {
    std::printf("%5d %10.0f", r.n, r.ns[0]);
    double best = INFINITY;
    for (size_t i : peers) {
      std::printf(" %10.0f", r.ns[i]);
      best = std::min(best, r.ns[i]);
    }
    for (size_t i : peers) std::printf(" %7.2f", r.ns[i] / r.ns[0]);
    std::printf(" %8.2f\n", best / r.ns[0]);
  }
  std::printf(
      "\nagreement at issue 25's state: d = max|qdd - qdd_fx| / max|qdd_fx|; r = |M qdd_fx + c - tau| / "
      "max(|M qdd_fx|, |tau|) in each engine's own equations of motion (dense: up to N = %d); KE: the largest "
      "relative difference of two engines' 1/2 qd^T M qd\n%5s",
      kEngines[1].max_n, "N");
  for (size_t i = 1; i < kEngines.size(); ++i) std::printf(" %8s", (std::string("d ") + kEngines[i].tag).c_str());
  for (size_t i = 1; i < kEngines.size(); ++i) std::printf(" %8s", (std::string("r ") + kEngines[i].tag).c_str());
  std::printf(" %8s\n", "KE");
  for (const Row& r : rows) {
    std::printf("%5d", r.n);
    for (size_t i = 1; i < kEngines.size(); ++i) print_e(r.diff[i]);
    for (size_t i = 1; i < kEngines.size(); ++i) print_e(r.res_ref[i]);
    std::printf(" %8.1e\n", r.kinetic);
  }
  std::vector<double> x;
  std::vector<std::vector<double>> y(names.size());
  for (const Row& r : rows) {
    if (r.n < 100) continue;
    x.push_back(r.n);
    for (size_t i = 0; i < names.size(); ++i) y[i].push_back(r.ns[i]);
  }
  if (x.size() >= 2) {
    std::printf("\ncost exponent, log-log least-squares slope over N = 100..1000: fx %.2f", slope(x, y[0]));
    for (size_t i : peers) std::printf(" %s %.2f", kEngines[i].tag, slope(x, y[i]));
    std::printf("\n");
  }
  if (failed) {
    std::fprintf(stderr, "FAIL: engines disagree (see above)\n");
    return 1;
  }
  return 0;
}
