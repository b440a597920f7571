// One forward dynamics (state -> joint accelerations) of the spatial rigid chain of issue 25 in
// MuJoCo 2.2, Simbody 3.7 and DART 6.12: first the accelerations are checked against each other,
// then each engine is timed.
//
//   build-peers/flexsim_bench_peers_spatial [--quick]      (make bench-peers)
//
// The chain (bench/spatial_chain.hpp): N uniform rods of 7.5 m and 200 kg, revolute joints
// alternating about z and y of the parent's tip frame (joint 1 about z at the origin), no gravity,
// at q_k = 0.1 sin k, qd_k = 0.2 cos k with torques 10 sin 2k N m.
//
// Timed call, the same in every engine: load q and qd (alternating between two states, so that
// no engine can keep its kinematics from the previous call) and compute qdd; the torques are
// stored once.  Each engine's call is in its own file (spatial_mujoco.cpp, spatial_simbody.cpp,
// spatial_dart.cpp).  The result: the median over interleaved batches of the time per call.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "spatial_chain.hpp"
#include "timing.hpp"

namespace {

using namespace flexsim::bench::spatial;
using flexsim::bench::rel_diff;
using flexsim::bench::slope;
using flexsim::bench::Timing;

using Factory = std::function<std::unique_ptr<PeerChain>(int)>;

/// The engines in the order of the tables; the first is the reference of the agreement table.
std::vector<Factory> engines() {
  return {[](int n) { return simbody_chain(n); }, [](int n) { return mujoco_chain(n); },
          [](int n) { return dart_chain(n); }};
}

/// The line masses' filler: Simbody with no inertia about a rod's axis against kIaxial.
void print_filler_effect(int n) {
  const ChainState s = issue_state(n);
  auto filled = simbody_chain(n, kIaxial), line = simbody_chain(n, 0.0);
  filled->set_torques(s.tau);
  line->set_torques(s.tau);
  filled->forward(s);
  line->forward(s);
  std::printf("filler I_axial = %g kg m^2 at N = %d: %s's qdd differs from the line masses' by %.1e\n", kIaxial, n,
              filled->name().c_str(), rel_diff(filled->qdd(), line->qdd()));
}

struct Row {
  int n = 0;
  std::vector<double> ns;     // median time per call, per engine (NaN: not timed, the engines disagree)
  std::vector<double> diff;   // max|qdd - qdd_ref| / max|qdd_ref| per engine
  std::vector<double> res_ref;   // the reference's qdd in each engine's equations (PeerChain::residual)
  double kinetic = 0;         // the largest relative difference of 1/2 qd^T M qd of any two
};

/// The chains at issue_state(n): each engine's accelerations against the reference's.
Row check(int n, const std::vector<std::unique_ptr<PeerChain>>& chains) {
  Row r;
  r.n = n;
  const ChainState s = issue_state(n);
  std::vector<std::vector<double>> qdd;
  std::vector<double> ke;
  for (const auto& c : chains) {
    c->set_torques(s.tau);
    c->forward(s);
    qdd.push_back(c->qdd());
    ke.push_back(c->kinetic_energy());
  }
  for (size_t i = 0; i < chains.size(); ++i) {
    r.diff.push_back(rel_diff(qdd[i], qdd[0]));
    r.res_ref.push_back(chains[i]->residual(qdd[0]));
    for (size_t j = 0; j < i; ++j) r.kinetic = std::max(r.kinetic, std::fabs(ke[i] - ke[j]) / ke[j]);
  }
  return r;
}

/// An engine agrees with the reference, or its equations of motion hold at the reference's
/// accelerations and the difference is its solve's (MuJoCo factors the chain's dense mass matrix).
bool agrees(const Row& r, const std::vector<std::string>& names) {
  bool ok = true;
  for (size_t i = 0; i < names.size(); ++i) {
    if (!(r.diff[i] <= 1e-9 || r.res_ref[i] <= 1e-9)) {
      std::fprintf(stderr, "FAIL N=%d: %s's qdd differs from %s's by %.3e, and its equations do not hold there (%.3e)\n",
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
  for (const auto& c : chains) {
    PeerChain* p = c.get();
    t.emplace_back([p, &states](long i) { p->forward(states[i & 1]); }, [p] { return p->last_qdd(); });
  }
  for (Timing& x : t) x.calibrate(batch_s);
  for (int b = 1; b < batches; ++b) {
    for (Timing& x : t) x.sample();
  }
  std::vector<double> ns;
  for (const Timing& x : t) ns.push_back(x.median_ns());
  return ns;
}

}  // namespace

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
  const std::vector<int> sizes = quick ? std::vector<int>{1, 10, 100, 1000}
                                       : std::vector<int>{1, 2, 5, 10, 20, 50, 100, 200, 500, 1000};
  const double batch_s = quick ? 0.01 : 0.03;
  const int batches = quick ? 5 : 15;
  const std::vector<Factory> make = engines();
  std::vector<std::string> names;
  for (const Factory& f : make) names.push_back(f(1)->name());

  std::printf("spatial rigid chain: rods m = %g kg, L = %g m, I_cm = %g kg m^2, joints z, y, z, ...\n", kMass, kLength,
              kIcm);
  std::printf("timing: median over %d interleaved batches of >= %.0f ms; accuracy: max|qdd - qdd_%s| / max|qdd_%s|\n",
              batches, batch_s * 1e3, names[0].c_str(), names[0].c_str());
  print_filler_effect(10);
  std::printf("\n");
  std::fflush(stdout);

  std::vector<Row> rows;
  bool failed = false;
  for (int n : sizes) {
    std::vector<std::unique_ptr<PeerChain>> chains;
    for (const Factory& f : make) chains.push_back(f(n));
    rows.push_back(check(n, chains));
    if (agrees(rows.back(), names)) {
      rows.back().ns = time_calls(n, chains, batch_s, batches);
    } else {
      rows.back().ns.assign(names.size(), NAN);   // not timed
      failed = true;
    }
    std::fprintf(stderr, "  N = %4d done\n", n);
  }

  const auto short_name = [](const std::string& s) { return s.substr(0, s.find(' ')); };
  std::printf("time per call, ns (median), and each engine's time over %s's\n%5s", names[0].c_str(), "N");
  for (const std::string& s : names) std::printf(" %12s", short_name(s).c_str());
  for (size_t i = 1; i < names.size(); ++i) std::printf(" %8s", (short_name(names[i]).substr(0, 2) + "/" + short_name(names[0]).substr(0, 2)).c_str());
  std::printf("\n");
  for (const Row& r : rows) {
    std::printf("%5d", r.n);
    for (double ns : r.ns) std::printf(" %12.0f", ns);
    for (size_t i = 1; i < r.ns.size(); ++i) std::printf(" %8.2f", r.ns[i] / r.ns[0]);
    std::printf("\n");
  }
  std::printf("\nagreement: max|qdd - qdd_ref| / max|qdd_ref| (ref: %s), then the residual of qdd_ref in each "
              "engine's equations |M qdd_ref + c - tau| / max(|M qdd_ref|, |tau|), and the largest relative "
              "difference of the kinetic energies\n%5s", names[0].c_str(), "N");
  for (const std::string& s : names) std::printf(" %9s", ("d " + short_name(s).substr(0, 6)).c_str());
  for (const std::string& s : names) std::printf(" %9s", ("r " + short_name(s).substr(0, 6)).c_str());
  std::printf(" %9s\n", "KE");
  for (const Row& r : rows) {
    std::printf("%5d", r.n);
    for (double d : r.diff) std::printf(" %9.1e", d);
    for (double d : r.res_ref) std::printf(" %9.1e", d);
    std::printf(" %9.1e\n", r.kinetic);
  }
  std::vector<double> x;
  std::vector<std::vector<double>> y(names.size());
  for (const Row& r : rows) {
    if (r.n < 100) continue;
    x.push_back(r.n);
    for (size_t i = 0; i < names.size(); ++i) y[i].push_back(r.ns[i]);
  }
  if (x.size() >= 2) {
    std::printf("\ncost exponent, log-log least-squares slope over N = 100..1000:");
    for (size_t i = 0; i < names.size(); ++i) std::printf(" %s %.2f", names[i].c_str(), slope(x, y[i]));
    std::printf("\n");
  }
  if (failed) {
    std::fprintf(stderr, "FAIL: engines disagree (see above)\n");
    return 1;
  }
  return 0;
}
