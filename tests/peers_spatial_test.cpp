// The spatial rigid chain of the peers' benchmark (issue 25; bench/spatial_chain.hpp, built by
// bench::spatial_rigid_chain in chains.cpp) at N = 10: flexsim's O(N) recursion against its dense
// long-double solve to 1e-10 and against MuJoCo, Simbody and DART, each built from its own
// description of the chain, to 1e-9 (max|difference| / max|qdd|).  Built where the peers are
// installed (CMakeLists.txt, the peers' section).
#include <gtest/gtest.h>

#include <vector>

#include "spatial_chain.hpp"
#include "timing.hpp"

namespace {

using namespace flexsim::bench;
using namespace flexsim::bench::spatial;

constexpr int kN = 10;

std::vector<double> qdd_at(PeerChain& chain, const ChainState& s) {
  chain.set_torques(s.tau);
  chain.forward(s);
  return chain.qdd();
}

TEST(PeersSpatial, RecursionMatchesDenseSolve) {
  auto fx = flexsim_chain(kN), dense = flexsim_dense_chain(kN);
  for (const ChainState& s : {issue_state(kN), other_state(kN)}) {
    EXPECT_LE(rel_diff(qdd_at(*fx, s), qdd_at(*dense, s)), 1e-10);
  }
}

TEST(PeersSpatial, RecursionMatchesPeers) {
  auto fx = flexsim_chain(kN);
  for (const ChainState& s : {issue_state(kN), other_state(kN)}) {
    const std::vector<double> ours = qdd_at(*fx, s);
    for (auto make : {mujoco_chain, simbody_chain, dart_chain}) {
      auto peer = make(kN, kRodAxialFiller);
      EXPECT_LE(rel_diff(qdd_at(*peer, s), ours), 1e-9) << peer->name();
    }
  }
}

}   // namespace
