// The free decay of an output column's envelope (vibration_test, spatial_vibration_test): the
// rows' local maxima of |COLUMN| against exp(sigma t).
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "flexsim/run.hpp"

namespace flexsim {

/// The free decay of |COLUMN| in a completed run's rows from t_from on: the least-squares slope
/// of log y through its local maxima (two a period) and the frequency they give; false with
/// fewer than `min_peaks`.
inline bool peak_decay(const Simulation& run, const std::string& column, double t_from, std::size_t min_peaks,
                       double* sigma, double* omega) {
  const std::vector<std::string>& cols = run.columns();
  const int c = static_cast<int>(std::find(cols.begin(), cols.end(), column) - cols.begin());
  std::vector<double> t, y;
  for (const auto& row : run.rows()) t.push_back(row[0]), y.push_back(std::fabs(row[c]));
  std::vector<double> tp, ly;
  for (std::size_t i = 1; i + 1 < y.size(); ++i) {
    if (t[i] >= t_from && y[i] > y[i - 1] && y[i] >= y[i + 1]) tp.push_back(t[i]), ly.push_back(std::log(y[i]));
  }
  if (tp.size() < min_peaks) return false;
  const int n = static_cast<int>(tp.size());
  double st = 0, sl = 0, stt = 0, stl = 0;
  for (int i = 0; i < n; ++i) st += tp[i], sl += ly[i], stt += tp[i] * tp[i], stl += tp[i] * ly[i];
  *sigma = (n * stl - st * sl) / (n * stt - st * st);
  *omega = 3.14159265358979323846 * (n - 1) / (tp.back() - tp.front());
  return true;
}

}   // namespace flexsim
