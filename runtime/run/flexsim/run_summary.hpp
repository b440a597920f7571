// A run's key figures, from its output rows (the one place they are computed): run.json's
// "summary" and the summary line of `flexsim run` (docs/outputs.md).
//
//   peak tip deflection   per unit k: the largest |tip_defl_k| (m) and its time
//   tracking              per controlled coordinate: the error q_d - q_c of its err_ column (deg
//                         for pitch and alpha_k, m for s and length_k) at the last row, its
//                         largest |error|, and the settling time: the time from which every row
//                         to the last is within the band, 2 % of the largest |error| of the run
//                         (for a step of the desired value the initial error: the 2 % of the
//                         gains' settling time, critically_damped_gains).  NaN (null) when the
//                         last row is outside the band or the last row only is inside: a run
//                         that ends as it enters the band has not shown that it stays there.
//   peak control          per input u_ column: the largest |u| (N m or N) and its time
// The band's reference is the largest error so far: a new peak is outside its own band, so it
// restarts the stretch inside the band, and the rows after the last peak are judged against the
// final band.  A continued run (--from) summarises the rows it computed itself (from_t).
#pragma once

#include <string>
#include <vector>

#include "flexsim/json.hpp"

namespace flexsim {

class RunSummary {
 public:
  /// The band of the settling time, as a fraction of the largest |error|.
  static constexpr double kSettlingBand = 0.02;

  /// `columns`: the rows' columns; `controlled`: the controlled coordinates with their u_ and
  /// err_ columns (Controller::column_names: every u_, then every err_).
  RunSummary(const std::vector<std::string>& columns, const std::vector<std::string>& controlled,
             const std::vector<std::string>& control_columns);
  void at_row(const std::vector<double>& row);

  struct Peak {
    std::string name;   ///< unit_k, or the input's column
    int column = 0;
    double value = 0, t = 0;   ///< the largest |x| and its time (NaN before a row)
  };
  struct Tracking {
    std::string coordinate, column;
    int index = 0;
    double final_error = 0, peak_error = 0;
    double inside_since = 0;   ///< the first row of the last stretch inside the band (NaN: outside)
    long inside_rows = 0;   ///< the rows of that stretch
    double settling_time() const;   ///< inside_since when inside_rows >= 2, NaN otherwise
    double band() const { return kSettlingBand * peak_error; }
  };
  const std::vector<Peak>& tip_deflection() const { return tips_; }
  const std::vector<Tracking>& tracking() const { return tracking_; }
  const std::vector<Peak>& control() const { return control_; }
  double from_t() const { return from_t_; }   ///< the first row summarised (NaN: none yet)

  Json json() const;   ///< run.json's "summary"
  /// The summary lines' figures (a line a group: tip deflections, tracking, control; joined by
  /// "\n  "), "" when the run has none (no unit, no controller).
  std::string line() const;

 private:
  std::vector<Peak> tips_, control_;
  std::vector<Tracking> tracking_;
  double from_t_;
};

}   // namespace flexsim
