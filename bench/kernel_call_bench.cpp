// A kernel built on demand against the committed one of the same shape set: the time of one call
// of each body kernel's `dynamics` (M~, h, dV_e/dq~: the largest of its kernels), the two timed
// in alternating rounds in one run so that the machine's load falls on both alike.
//
//   build/flexsim_bench_kernel_call [SET ...]    (default: platform_s4_r0 unit_s4_r1_tele)
//
// The on-demand object is built into FLEXSIM_KERNEL_CACHE (default: a fresh temporary folder) by
// the same kernel_provider.cpp a scene uses.  Prints one BENCHMARK line a body kernel: ns a call of
// each (the fastest of 21 alternating rounds) and their ratio (issue 28's target: the on-demand
// kernel no slower than the committed one).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "flexsim/kernel_provider.hpp"
#include "flexsim/kernels.hpp"

namespace {

namespace gen = flexsim::generated;

/// ns a call of k.dynamics at a fixed state, over `calls` calls.
double ns_per_call(const gen::BodyKernel& k, const gen::BodyParams& p, long calls) {
  std::vector<double> J(gen::kMaxIntegrals), dJ(gen::kMaxIntegrals), z(k.n), cs(2), zd(k.n);
  std::vector<double> M(k.n * k.n), h(k.n), dVe(k.n);
  for (int i = 0; i < k.n; ++i) {
    z[i] = 0.01 * (i + 1);
    zd[i] = 0.02 * (i + 1);
  }
  z[k.n - 1] = 10;   // a telescopic unit's length; any finite state times the same
  cs[0] = std::cos(0.3);
  cs[1] = std::sin(0.3);
  if (k.integrals) k.integrals(p, 10, J.data(), dJ.data());
  const auto t0 = std::chrono::steady_clock::now();
  for (long i = 0; i < calls; ++i) {
    k.dynamics(p, J.data(), dJ.data(), z.data(), cs.data(), zd.data(), M.data(), h.data(), dVe.data());
    asm volatile("" : : "r"(M.data()) : "memory");   // keep every call
  }
  return std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / calls;
}

const gen::BodyKernel* committed(const char* name) {
  for (const gen::BodyKernel& k : gen::body_kernels()) {
    if (std::strcmp(k.name, name) == 0) return &k;
  }
  return nullptr;
}

}   // namespace

int main(int argc, char** argv) {
  std::vector<std::string> sets(argv + 1, argv + argc);
  if (sets.empty()) sets = {"platform_s4_r0", "unit_s4_r1_tele"};
  std::string tmp;
  if (!std::getenv("FLEXSIM_KERNEL_CACHE")) {
    char pattern[] = "/tmp/flexsim_kernel_bench_XXXXXX";
    if (!mkdtemp(pattern)) return 1;
    tmp = pattern;
    setenv("FLEXSIM_KERNEL_CACHE", tmp.c_str(), 1);
  }
  gen::BodyParams p;
  p.slewing = {200, 7.5, 5.5e5, 1e9, 0};
  p.deployable = {200, 7.5, 5.5e5, 1e9, 0};
  p.m_J = 20;
  p.J_R = 10;
  p.K = 1e4;
  p.m_tip = 400;
  p.J_tip = 1;
  int status = 0;
  try {
    for (const std::string& set : sets) {
      const flexsim::kernels::KernelTables& t = flexsim::kernels::load_shape_set(set);
      for (const gen::BodyKernel& k : t.bodies) {
        const gen::BodyKernel* c = committed(k.name);
        if (!c) {
          std::fprintf(stderr, "%s: not in the catalogue, nothing to compare with\n", k.name);
          status = 1;
          continue;
        }
        // rounds of about 5 ms of the committed kernel, alternating; the fastest round of each is
        // its cost with the least interference from the rest of the machine
        const long calls = std::max(1000L, static_cast<long>(5e6 / std::max(1.0, ns_per_call(*c, p, 1000))));
        double a = INFINITY, b = INFINITY;
        for (int round = 0; round < 21; ++round) {
          a = std::min(a, ns_per_call(*c, p, calls));
          b = std::min(b, ns_per_call(k, p, calls));
        }
        std::printf(
            "BENCHMARK kernel_call %-26s committed %8.1f ns, on demand %8.1f ns, ratio %.3f (fastest of 21 rounds)\n",
            k.name, a, b, b / a);
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "flexsim_bench_kernel_call: %s\n", e.what());
    status = 1;
  }
  if (!tmp.empty()) std::filesystem::remove_all(tmp);
  return status;
}
