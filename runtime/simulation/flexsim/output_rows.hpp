// The physical outputs of MODEL.md §6, independent of the coordinates chosen: one row of
// timeseries.csv per output time.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "flexsim/plant.hpp"

namespace flexsim {

/// Computes the rows of timeseries.csv.  Columns, in this order, those that exist in the scene:
///   t, orbits, r, theta, pitch_deg, platform_defl_plus, platform_defl_minus, platform_defl_base,
///   alpha_deg_k, beta_deg_k, length_k, tip_defl_k (k = 1..units), x_e, y_e,
///   energy, energy_var_pct, energy_residual, then s (base position) and any extra columns.
/// energy_residual = E - E0 - W (J; W: work of actuators, constraint forces and dampers) and
/// energy_var_pct = (E - E0) / E_ref * 100, both from the energy relative to the reference orbit.
/// E_ref, the run's energy scale so far, is the largest of |E0|, |W| and |E - E0| up to the row:
/// |E0| (the paper's measure) for the orbiting scenes; for a system that starts at rest (E0 = 0),
/// where (E - E0)/|E0| does not exist, the energy that has flowed in or out (|E - E0| <= E_ref:
/// the column stays within +-100 %).
class OutputRows {
 public:
  explicit OutputRows(const Model& m);
  const std::vector<std::string>& columns() const { return names_; }
  /// Appends extra columns (e.g. a controller's inputs), filled by `extra` at every row.
  void add_columns(const std::vector<std::string>& names);
  /// The row at (t, y); the first call fixes E0.  `extra` holds the extra columns' values.
  std::vector<double> row(Plant& plant, double t, const double* y, const std::vector<double>& extra = {});

  /// What the energy figures have seen so far; a restart restores it (run.hpp).
  struct EnergyRecord {
    bool have_E0 = false;
    double E0 = 0, E0_rel = 0;   ///< E at t = 0 (J), and relative to the reference orbit
    double max_abs_W = 0, max_abs_dE = 0;   ///< the largest |W| and |E - E0| so far (J)
    double max_abs_var_pct = 0, max_abs_residual = 0;
    /// E_ref = max(|E0|, max |W|, max |E - E0|) (J), and which it is: "|E0|", "max |W|", "max |E - E0|".
    double reference() const { return std::max({std::fabs(E0), max_abs_W, max_abs_dE}); }
    const char* reference_name() const {
      return std::fabs(E0) >= std::max(max_abs_W, max_abs_dE) ? "|E0|" : max_abs_W >= max_abs_dE ? "max |W|"
                                                                                                   : "max |E - E0|";
    }
  };
  const EnergyRecord& energy_record() const { return rec_; }
  void restore(const EnergyRecord& r) { rec_ = r; }

  double max_abs_energy_var_pct() const { return rec_.max_abs_var_pct; }
  double max_abs_energy_residual() const { return rec_.max_abs_residual; }

 private:
  const Model& m_;
  std::vector<std::string> names_;
  int n_extra_ = 0;
  EnergyRecord rec_;
};

}  // namespace flexsim
