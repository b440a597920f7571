// The physical outputs of MODEL.md §6, independent of the coordinates chosen: one row of
// timeseries.csv per output time.
#pragma once

#include <string>
#include <vector>

#include "flexsim/plant.hpp"

namespace flexsim {

/// Computes the rows of timeseries.csv.  Columns, in this order, those that exist in the scene:
///   t, orbits, r, theta, pitch_deg, platform_defl_plus, platform_defl_minus, platform_defl_base,
///   alpha_deg_k, beta_deg_k, length_k, tip_defl_k (k = 1..units), x_e, y_e,
///   energy, energy_var_pct, energy_residual, then s (base position) and any extra columns.
/// energy_var_pct = (E - E0)/|E0| * 100 (with max(|E0|, |E|) for a system that starts with
/// E0 = 0) and energy_residual = E - E0 - W (W: work of actuators, constraint forces and
/// dampers), both from the energy relative to the reference orbit.
class OutputRows {
 public:
  explicit OutputRows(const Model& m);
  const std::vector<std::string>& columns() const { return names_; }
  /// Appends extra columns (e.g. a controller's inputs), filled by `extra` at every row.
  void add_columns(const std::vector<std::string>& names);
  /// The row at (t, y); the first call fixes E0.  `extra` holds the extra columns' values.
  std::vector<double> row(Plant& plant, double t, const double* y, const std::vector<double>& extra = {});

  double max_abs_energy_var_pct() const { return max_var_; }
  double max_abs_energy_residual() const { return max_res_; }

 private:
  const Model& m_;
  std::vector<std::string> names_;
  int n_extra_ = 0;
  bool have_E0_ = false;
  double E0_ = 0, E0_rel_ = 0, max_var_ = 0, max_res_ = 0;
};

}  // namespace flexsim
