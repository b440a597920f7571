// Work-precision study: error of the physical outputs against CPU time for every integrator and
// a sweep of tolerances, against a reference solution.
//
// Monitored outputs: pitch_deg, every beta_deg_k and every tip_defl_k that the scene has (on
// ground, alpha_deg_k of free units instead of the pitch).  Error of one run, per component c,
// relative to that component's amplitude over the reference run, at the output times t_j:
//   e_c(t_j) = |y_c(t_j) - y_ref,c(t_j)| / max_j |y_ref,c(t_j)|;
// trajectory error = max over c and j; end error = max over c at t_end.
// The reference is ARKODE's Fehlberg 8(7) (rk8) at a fixed step h, h dividing the output
// interval and rho h <= kReferenceRhoStep (rho the spectral radius at t = 0, stiffness.hpp), so
// that no error control decides its accuracy; the same method at 2h is run too, and the study
// reports how far the two are apart.  That gap is the error of the 2h run (the h run's is about
// 2^8 = 256 times smaller, down to round-off, docs/accuracy.md), so it must be well below every
// error the study reports.  An adaptive reference (Cash-Karp 5(4) at rtol 1e-13, the earlier one)
// carries an error set by its tolerance that grows with the span: it and ARK5(4)8L were 2.1e-8
// apart over one orbit of case 1, where the fixed-step pair agrees to 5.9e-11.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "flexsim/control.hpp"
#include "flexsim/integrator.hpp"

namespace flexsim {

struct WorkPrecisionOptions {
  std::vector<Method> methods = {Method::BdfDense,        Method::BdfSpgmr,      Method::Adams,
                                 Method::AdamsFixedPoint, Method::DormandPrince, Method::Fehlberg8};
  std::vector<double> rtols = {1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12};
  double t_end = 0;   ///< 0: the scene's
  double output_dt = 0;   ///< 0: the scene's
  double ref_step = 0;   ///< s, the reference's fixed step; 0: reference_step()
  /// (method, rtol) pairs to run instead of the grid methods x rtols, when not empty; for a
  /// fixed-step method (exp-adams) the number is its max_step in s (the scene's rtol stays)
  std::vector<std::pair<Method, double>> points;
};

/// The reference's step: rho h <= kReferenceRhoStep; 0.05 gives a gap between h and 2h of
/// 8.4e-13 over 100 s of case 1 and 5.9e-11 over its orbit (rho = 19.6 1/s, h = 2.55 ms).
inline constexpr double kReferenceRhoStep = 0.05;

struct WorkPrecisionPoint {
  std::string method;
  double rtol = 0;
  double max_step = 0;   ///< s; 0: none (exp-adams: its step)
  std::string status;   ///< completed | failed
  double cpu_s = 0;
  IntegratorStats stats;
  double err_traj = 0, err_end = 0, energy_residual = 0;
};

struct WorkPrecisionResult {
  std::string scene_name;
  double t_end = 0;   ///< s, the study's span
  std::vector<std::string> monitored;
  double reference_gap_traj = 0, reference_gap_end = 0;   ///< the two references apart
  double reference_cpu_s = 0;
  double reference_step = 0;   ///< s
  std::vector<WorkPrecisionPoint> points;
};

/// What is studied: a scene's descriptions (its settings give t_end, output_dt, atol_factor).
struct WorkPrecisionCase {
  SystemDesc system;
  std::optional<ControlDesc> control;
  SimulationSettings settings;
};

/// The reference's fixed step for a scene and output interval: output_dt / ceil(output_dt rho /
/// kReferenceRhoStep).
double reference_step(const WorkPrecisionCase& scene, double output_dt);

/// Runs the study; `progress` (may be empty) is told each finished point.
WorkPrecisionResult work_precision(const WorkPrecisionCase& scene, const WorkPrecisionOptions& opt,
                                   const std::function<void(const WorkPrecisionPoint&)>& progress);

/// The study's files in DIR (docs/accuracy.md), each appearing complete: wp.csv, a row a point
/// (numbers as %.17g, null where not finite), and wp.json, the scene, the references and the
/// monitored outputs.
void write_work_precision(const std::string& dir, const WorkPrecisionResult& r);

}   // namespace flexsim
