#include "flexsim/stiffness.hpp"

#include <cmath>
#include <cstdint>
#include <sstream>

namespace flexsim {

double spectral_radius(Plant& plant, int iterations) {
  const int n = plant.size();
  const std::vector<double> y0 = plant.initial_state(), D = plant.state_scale();
  std::vector<double> f0(n), y(n), f(n), u(n), w(n);
  plant.rhs(0.0, y0.data(), f0.data());
  // J u in the nominal sizes: D^-1 (f(y0 + eps D u) - f(y0)) / eps, a backward difference where
  // the forward one leaves the state's range (a length at its limit)
  const double eps = 1e-6;
  const auto apply = [&](const std::vector<double>& v, std::vector<double>& out) {
    double sign = 1;
    for (int attempt = 0;; ++attempt) {
      for (int i = 0; i < n; ++i) y[i] = y0[i] + sign * eps * D[i] * v[i];
      try {
        plant.rhs(0.0, y.data(), f.data());
        break;
      } catch (const RecoverableRhsError&) {
        if (attempt == 1) throw;
        sign = -1;
      }
    }
    for (int i = 0; i < n; ++i) out[i] = sign * (f[i] - f0[i]) / (eps * D[i]);
  };
  const auto norm = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x * x;
    return std::sqrt(s);
  };
  // a fixed pseudo-random start (no eigenvector of J is orthogonal to it in practice)
  std::uint64_t seed = 0x9E3779B97F4A7C15ull;
  for (int i = 0; i < n; ++i) {
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    u[i] = static_cast<double>(seed >> 11) / 9007199254740992.0 - 0.5;
  }
  double un = norm(u);
  for (double& x : u) x /= un;
  // growth of J^2 per iteration; its geometric mean over the second half estimates rho^2
  double log_sum = 0;
  int counted = 0;
  for (int k = 0; k < iterations; ++k) {
    apply(u, w);
    apply(w, u);
    un = norm(u);
    if (!(un > 0) || !std::isfinite(un)) return 0;   // J^2 u = 0: no dynamics beyond drift
    for (double& x : u) x /= un;
    if (k >= iterations / 2) {
      log_sum += std::log(un);
      ++counted;
    }
  }
  return std::sqrt(std::exp(log_sum / counted));
}

MethodChoice choose_method(Plant& plant, double output_dt) {
  MethodChoice c;
  c.rho = spectral_radius(plant);
  c.rho_output_dt = c.rho * output_dt;
  const bool stiff = c.rho_output_dt > kStiffOutputRatio;
  const bool dense = plant.size() <= kDenseStates;
  c.method = stiff ? (dense ? Method::BdfDense : Method::BdfSpgmr) : (dense ? Method::Adams : Method::AdamsFixedPoint);
  std::ostringstream os;
  os << "rho * output_dt = " << c.rho_output_dt << (stiff ? " > " : " <= ") << kStiffOutputRatio << " ("
     << (stiff ? "stiff" : "non-stiff") << "), " << plant.size() << (dense ? " <= " : " > ") << kDenseStates
     << " states: " << method_name(c.method);
  c.reason = os.str();
  return c;
}

IntegratorOptions resolve_method(const IntegratorOptions& options, Plant& plant, double output_dt,
                                 MethodChoice* choice) {
  IntegratorOptions o = options;
  MethodChoice c;
  c.method = options.method;
  if (options.method == Method::Auto) {
    c = choose_method(plant, output_dt);
    o.method = c.method;
  }
  if (choice) *choice = c;
  return o;
}

}  // namespace flexsim
