// How far to trust a run: a second integration of the same run at a tighter tolerance (at a fixed
// step: at half the step), in lockstep with it, and the largest relative difference of the
// physical outputs.
//
// The second run has the same method, state form, atol factor and maximum step, and rtol/100
// (at least 1e-14).  For a method whose error follows its tolerance, the second run's own error is
// about 1 % of the first's, so the difference is the first run's error to within a few per cent
// (tests/validity_test.cpp checks it against a Cash-Karp reference at rtol 1e-13).  A fixed-step
// method (exp-adams) has no tolerance to tighten: its second run takes half its step, and for
// its order 12 the second run's error is 2^-12 of the first's (the same test).
//
// Compared columns: every CSV column but t, orbits, r, theta and the energy columns (the energy has
// its own figure, E - E0 - W; r and theta would be measured against the orbit radius and the
// anomaly's growth): pitch_deg, the platform deflections, alpha_deg_k, beta_deg_k, length_k,
// tip_defl_k, x_e, y_e, s and the controller's u_ and err_ columns.  Normalization, per column c,
// as in the work-precision study: d_c = max_t |y_c(t) - y_ref,c(t)| / max_t |y_ref,c(t)| over the
// output rows (a column that is zero throughout in the second run is left out); the estimate is
// max_c d_c, with its column and the time of that column's largest difference.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "flexsim/control.hpp"
#include "flexsim/integrator.hpp"
#include "flexsim/run.hpp"
#include "flexsim/validity.hpp"

namespace flexsim {

inline constexpr double kErrorEstimateRtolFactor = 0.01;
inline constexpr double kErrorEstimateMinRtol = 1e-14;
inline constexpr double kErrorEstimateStepFactor = 0.5;   ///< a fixed-step method's second run: half the step
inline constexpr double kErrorEstimateWarning = 0.01;   ///< a warning above 1 % (a figure's resolution)

/// The second run, a RowObserver of the first (run.hpp): it owns the second Simulation.
class ErrorEstimator : public RowObserver {
 public:
  /// The second run of a run with these descriptions and the first run's integrator options.
  ErrorEstimator(const SystemDesc& system, const std::optional<ControlDesc>& control,
                 const SimulationSettings& settings, StateForm form, const IntegratorOptions& first);
  ~ErrorEstimator() override;
  /// Continues from the first run's state (a continued run compares the rows after it).
  void resume(const RunState& state) override;
  /// At a row of the first run (its columns): advances the second run to the row's time and
  /// compares.  A second run that fails stops the comparison there (status()).
  void at_row(const std::vector<double>& row) override;

  double rtol() const { return rtol_; }   ///< the second run's (a fixed-step method's: the first's)
  double max_step() const { return max_step_; }   ///< the second run's (a fixed-step method's: half the first's)
  const std::string& status() const { return status_; }   ///< "running", "completed", or its failure
  double largest() const;   ///< max_c d_c (0 before any row)
  std::string largest_column() const;
  double largest_t() const;
  /// The warning when largest() > kErrorEstimateWarning.
  std::optional<Warning> warning() const override;
  Json json() const override;   ///< run.json's "error_estimate"
  std::string message() const override;   ///< one line for stderr

 private:
  int largest_index() const;   ///< the column of largest(), -1 if none

  std::unique_ptr<Simulation> second_;
  bool fixed_;   // a fixed-step method: the second run at half the step, not at a tighter rtol
  double rtol_, max_step_;
  std::string method_, status_ = "running";
  std::vector<std::string> names_;
  std::vector<int> cols_;
  std::vector<double> max_diff_, max_ref_, diff_t_;
  std::vector<double> last_;   // the second run's latest row
  long compared_ = 0;
  double t_compared_ = 0;
};

/// Installs run's error estimate: an ErrorEstimator of its descriptions, settings, state form and
/// integrator options, which the run owns (Simulation::observe: before any advance(), after
/// resume() if the run continues one).  Returns it.
ErrorEstimator& estimate_error(Simulation& run);

}   // namespace flexsim
