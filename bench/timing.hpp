// What the peers' benchmarks share: interleaved timing batches, the relative difference of two
// acceleration vectors and the cost exponent.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <vector>

namespace flexsim::bench {

/// max_k |a_k - ref_k| / max_k |ref_k|   (infinity-norm relative difference)
inline double rel_diff(const std::vector<double>& a, const std::vector<double>& ref) {
  double num = 0, den = 0;
  for (size_t k = 0; k < ref.size(); ++k) {
    num = std::max(num, std::fabs(a[k] - ref[k]));
    den = std::max(den, std::fabs(ref[k]));
  }
  return num / den;
}

inline volatile double g_sink = 0;

/// One timed call sequence: batches of `iters` calls sized to take >= batch_s, each batch's time
/// per call kept.  The engines' batches are interleaved (one batch of each engine per round) so
/// that load from other processes hits them alike.
struct Timing {
  std::function<double(long)> run;   // seconds for `iters` calls
  long iters = 1;
  std::vector<double> per_call;   // seconds, one a batch

  /// call(i): the i-th call; result(): a value of its output, kept alive.
  template <class F, class R>
  Timing(F call, R result) {
    run = [call, result](long iters) mutable {
      using clock = std::chrono::steady_clock;
      const auto t0 = clock::now();
      for (long i = 0; i < iters; ++i) {
        call(i);
        g_sink = g_sink + result();
      }
      return std::chrono::duration<double>(clock::now() - t0).count();
    };
  }
  void calibrate(double batch_s) {
    run(2);   // warm up
    double t = run(iters);
    while (t < batch_s) {
      iters = std::max(2 * iters, static_cast<long>(iters * 1.2 * batch_s / std::max(t, 1e-9)));
      t = run(iters);
    }
    per_call.push_back(t / iters);
  }
  void sample() { per_call.push_back(run(iters) / iters); }
  double min_ns() const { return *std::min_element(per_call.begin(), per_call.end()) * 1e9; }
  double median_ns() const {
    std::vector<double> s = per_call;
    std::sort(s.begin(), s.end());
    const size_t h = s.size() / 2;
    return (s.size() % 2 ? s[h] : 0.5 * (s[h - 1] + s[h])) * 1e9;
  }
};

/// Least-squares slope of log y against log x.
inline double slope(const std::vector<double>& x, const std::vector<double>& y) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(x.size());
  for (size_t i = 0; i < x.size(); ++i) {
    const double lx = std::log(x[i]), ly = std::log(y[i]);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

}   // namespace flexsim::bench
