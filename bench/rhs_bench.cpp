// Cost of one forward-dynamics evaluation (state -> accelerations): the O(N) algorithm against
// the dense O(n^3) solve, orbit + platform + n units with 1 and with 3 modes, n = 1 ... 1000.
//
//   build/flexsim_bench_rhs [--dense_max=300] [benchmark flags]
//
// Prints Google Benchmark's table, then per n: ns per call, ns per body, and dense/O(N).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "chains.hpp"
#include "flexsim/dense_dynamics.hpp"
#include "flexsim/forward_dynamics.hpp"
#include "flexsim/integrator.hpp"

namespace {

using namespace flexsim;

const std::vector<int> kSizes = {1, 2, 5, 10, 20, 50, 100, 200, 500, 1000};
int g_dense_max = 300;

struct Setup {
  Model model;
  Plant plant;
  std::vector<double> y, ydot, q, qd, Q, qdd, qdd_spec, lambda;
  Setup(int n, int modes)
      : model(Model::build(bench::paper_chain(n, modes))),
        plant(model),
        y(plant.initial_state()),
        ydot(y.size()),
        q(model.n),
        qd(model.n),
        Q(model.n, 0.0),
        qdd(model.n),
        qdd_spec(model.specified.size(), 0.0),
        lambda(model.specified.size()) {
    plant.full_state(0, y.data(), q.data(), qd.data());
    for (int c : model.integrated) {
      if (model.coords[c].mode == CoordMode::Actuated) Q[c] = 10;
    }
  }
};

// OrderN: the model's solver (auto: articulated); OrderNMultipliers: the paper's multipliers.
void order_n(benchmark::State& state, Solver solver) {
  Setup s(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  if (solver != Solver::Auto) s.model.solver = solver;
  Workspace ws(s.model);
  for (auto _ : state) {
    forward_dynamics(s.model, ws, s.q.data(), s.qd.data(), s.Q.data(), s.qdd_spec.data(), s.qdd.data(),
                     s.lambda.data());
    benchmark::DoNotOptimize(s.qdd.data());
  }
  state.counters["bodies"] = static_cast<double>(s.model.bodies.size());
  state.counters["dofs"] = s.model.n;
}

void BM_OrderN(benchmark::State& state) { order_n(state, Solver::Auto); }
void BM_OrderNMultipliers(benchmark::State& state) { order_n(state, Solver::Multipliers); }

void BM_Dense(benchmark::State& state) {
  Setup s(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  Workspace ws(s.model);
  for (auto _ : state) {
    dense_forward_dynamics(s.model, ws, s.q.data(), s.qd.data(), s.Q.data(), s.qdd_spec.data(), s.qdd.data(),
                           s.lambda.data());
    benchmark::DoNotOptimize(s.qdd.data());
  }
  state.counters["bodies"] = static_cast<double>(s.model.bodies.size());
  state.counters["dofs"] = s.model.n;
}

class Collector : public benchmark::ConsoleReporter {
 public:
  std::map<std::string, std::map<int, double>> ns;   // "family/modes" -> n -> ns per call
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.run_type != Run::RT_Iteration || r.error_occurred) continue;
      const std::string name = r.benchmark_name();   // family/n/modes[/min_time...]
      const auto s1 = name.find('/'), s2 = name.find('/', s1 + 1);
      const int n = std::atoi(name.c_str() + s1 + 1), modes = std::atoi(name.c_str() + s2 + 1);
      ns[name.substr(0, s1) + "/" + std::to_string(modes)][n] = r.GetAdjustedRealTime();   // ns
    }
    ConsoleReporter::ReportRuns(runs);
  }
};

}   // namespace

int main(int argc, char** argv) {
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--dense_max=", 12) == 0) {
      g_dense_max = std::atoi(argv[i] + 12);
    } else {
      args.push_back(argv[i]);
    }
  }
  for (int modes : {1, 3}) {
    for (int n : kSizes) {
      benchmark::RegisterBenchmark("OrderN", BM_OrderN)->Args({n, modes})->Unit(benchmark::kNanosecond);
      benchmark::RegisterBenchmark("OrderNMultipliers", BM_OrderNMultipliers)
          ->Args({n, modes})
          ->Unit(benchmark::kNanosecond);
      if (n <= g_dense_max) {
        benchmark::RegisterBenchmark("Dense", BM_Dense)
            ->Args({n, modes})
            ->Unit(benchmark::kNanosecond)
            ->MinTime(n >= 200 ? 0.01 : 0.2);
      }
    }
  }
  int nargs = static_cast<int>(args.size());
  benchmark::Initialize(&nargs, args.data());
  Collector rep;
  benchmark::RunSpecifiedBenchmarks(&rep);
  for (int modes : {1, 3}) {
    std::printf("\n%d mode%s per body (O(N): articulated; multipliers: the paper's)\n%6s %14s %12s %14s %14s %12s\n",
                modes, modes > 1 ? "s" : "", "units", "O(N) ns/call", "ns/body", "multipliers ns", "dense ns/call",
                "dense/O(N)");
    const auto& on = rep.ns["OrderN/" + std::to_string(modes)];
    const auto& mu = rep.ns["OrderNMultipliers/" + std::to_string(modes)];
    const auto& de = rep.ns["Dense/" + std::to_string(modes)];
    for (int n : kSizes) {
      if (!on.count(n)) continue;
      const double bodies = n + 1;
      std::printf("%6d %14.0f %12.1f %14.0f", n, on.at(n), on.at(n) / bodies, mu.count(n) ? mu.at(n) : 0.0);
      if (de.count(n)) {
        std::printf(" %14.0f %12.1f\n", de.at(n), de.at(n) / on.at(n));
      } else {
        std::printf(" %14s %12s\n", "-", "-");
      }
    }
  }
  benchmark::Shutdown();
  return 0;
}
