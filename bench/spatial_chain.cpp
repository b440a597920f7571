#include "spatial_chain.hpp"

#include <cmath>

namespace flexsim::bench::spatial {

char joint_axis(int k) { return k % 2 == 1 ? 'z' : 'y'; }

ChainState issue_state(int n) {
  ChainState s;
  for (int k = 1; k <= n; ++k) {
    s.q.push_back(0.1 * std::sin(k));
    s.qd.push_back(0.2 * std::cos(k));
    s.tau.push_back(10 * std::sin(2 * k));
  }
  return s;
}

ChainState other_state(int n) {
  ChainState s = issue_state(n);
  for (int k = 0; k < n; ++k) {
    s.q[k] += 0.05;
    s.qd[k] -= 0.03;
  }
  return s;
}

}   // namespace flexsim::bench::spatial
