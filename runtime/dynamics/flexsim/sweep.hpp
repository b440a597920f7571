// The body loops of the O(N) solvers (multipliers.cpp, articulated.cpp) with the block sizes
// fixed at compile time where it pays.
//
// The per-body steps take the body's block size N, its number of specified coordinates K and
// its parent's NP, KP as template arguments (0: known at run time only), so that their small
// loops unroll.  sweep() calls f(i, N, NP, K, KP) for every body, outward or inward, with the
// sizes as std::integral_constant.  A body like its parent (same block size and number of
// specified coordinates: a chain of identical units, where the time goes) continues its
// parent's run (Model::runs), and a whole run goes through one instantiation with every size fixed, without a
// dispatch per body; the first body of a run takes its own block size only.
#pragma once

#include <type_traits>

#include "flexsim/model.hpp"
#include "flexsim/small.hpp"

namespace flexsim::sweeps {

using Runtime = std::integral_constant<int, 0>;

// One instantiation per size combination, each its own function (noinline): inlined into one
// dispatch, the 126 unrolled variants made a single function that took GCC minutes to compile.
template <class F, class NC, class PC>
[[gnu::noinline]] void sweep_first(F& f, int i, NC n, PC p) {
  f(i, n, p, Runtime{}, Runtime{});
}

template <class F, class NC, class KC>
[[gnu::noinline]] void sweep_run(F& f, int b, int e, bool outward, NC n, KC k) {   // b + 1 ... e - 1
  if (outward) {
    for (int i = b + 1; i < e; ++i) f(i, n, n, k, k);
  } else {
    for (int i = e - 1; i > b; --i) f(i, n, n, k, k);
  }
}

template <class F>
void sweep(const Model& m, bool outward, F&& f) {
  auto first = [&](int i) {   // the parent's sizes at run time: few bodies start a run
    small::with_size(m.bodies[i].n, [&](auto n) { sweep_first(f, i, n, Runtime{}); });
  };
  auto rest = [&](int b, int e) {   // bodies b + 1 ... e - 1, all like body b
    if (e - b < 2) return;
    small::with_size(m.bodies[b].n, [&](auto n) {
      small::with_count(m.bodies[b].n_spec, [&](auto k) { sweep_run(f, b, e, outward, n, k); });
    });
  };
  if (outward) {
    for (const auto& [b, e] : m.runs) {
      first(b);
      rest(b, e);
    }
  } else {
    for (auto r = m.runs.rbegin(); r != m.runs.rend(); ++r) {
      rest(r->first, r->second);
      first(r->first);
    }
  }
}

}   // namespace flexsim::sweeps

#define FLEXSIM_SIZES(n, p, k, kp) decltype(n)::value, decltype(p)::value, decltype(k)::value, decltype(kp)::value
