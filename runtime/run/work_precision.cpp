#include "flexsim/work_precision.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>

#include "flexsim/json.hpp"

#include "flexsim/files.hpp"
#include "flexsim/run.hpp"
#include "flexsim/stiffness.hpp"

namespace flexsim {

namespace {

struct Trajectory {
  std::vector<std::vector<double>> y;   // per output time, the monitored components
  double cpu_s = 0, energy_residual = 0;
  IntegratorStats stats;
  bool ok = true;
};

// Either model's: the platform's attitude (pitch, and the spatial roll and yaw), the joints'
// deflections, the tips'; on ground the slew angles that are not specified.
std::vector<int> monitored_columns(const std::vector<std::string>& cols, const Simulation& run,
                                   std::vector<std::string>* names) {
  const Coordinates& m = run.coordinates();
  std::vector<int> idx;
  for (std::size_t i = 0; i < cols.size(); ++i) {
    const std::string& c = cols[i];
    bool take = c == "pitch_deg" || c == "roll_deg" || c == "yaw_deg" || c.rfind("beta_deg_", 0) == 0 ||
                c.rfind("tip_defl_", 0) == 0;
    if (run.desc().env.type == EnvType::Ground && c.rfind("alpha_deg_", 0) == 0) {
      const CoordMode mode = m.coords[m.find("alpha_" + c.substr(10))].mode;
      take = mode != CoordMode::Locked && mode != CoordMode::Ramps;
    }
    if (take) {
      idx.push_back(static_cast<int>(i));
      names->push_back(c);
    }
  }
  return idx;
}

// A run of the scene with its settings but the span, the output interval and the integrator's options.
Trajectory solve(const WorkPrecisionCase& w, IntegratorOptions opt, double t_end, double dt,
                 std::vector<std::string>* names) {
  SimulationSettings settings = w.settings;
  settings.t_end = t_end;
  settings.output_dt = dt;
  opt.max_steps = 100000000;
  Simulation run(w.system, w.control, settings, StateForm::Encke, opt);
  std::vector<std::string> local;
  const std::vector<int> idx = monitored_columns(run.columns(), run, names ? names : &local);
  Trajectory tr;
  run.keep_rows(false);
  run.on_row([&](const std::vector<double>& row) {
    std::vector<double> v;
    for (int i : idx) v.push_back(row[i]);
    tr.y.push_back(v);
  });
  const std::clock_t c0 = std::clock();
  tr.ok = run.run_to_end() == RunStatus::Completed;
  tr.stats = run.stats();
  tr.cpu_s = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  tr.energy_residual = run.output_rows().max_abs_energy_residual();
  return tr;
}

// Trajectory and end errors of `a` against the reference `r`.
void compare(const Trajectory& a, const Trajectory& r, double* traj, double* end) {
  *traj = *end = 0;
  if (r.y.empty()) return;
  const std::size_t nc = r.y[0].size();
  std::vector<double> amp(nc, 0);
  for (const auto& row : r.y) {
    for (std::size_t c = 0; c < nc; ++c) amp[c] = std::max(amp[c], std::fabs(row[c]));
  }
  if (a.y.size() != r.y.size()) {
    *traj = *end = INFINITY;
    return;
  }
  for (std::size_t j = 0; j < r.y.size(); ++j) {
    for (std::size_t c = 0; c < nc; ++c) {
      const double e = std::fabs(a.y[j][c] - r.y[j][c]) / (amp[c] > 0 ? amp[c] : 1);
      *traj = std::max(*traj, e);
      if (j + 1 == r.y.size()) *end = std::max(*end, e);
    }
  }
}

// The reference: rk8 at the fixed step h.  A fixed step has no error control, so the options give
// no tolerance (IntegratorOptions::fixed_step: rtol and atol_factor have no effect).
IntegratorOptions reference_options(double h) {
  IntegratorOptions opt;
  opt.method = Method::Fehlberg8;
  opt.fixed_step = h;
  return opt;
}

// A point of the study: `method` at `rtol` with the scene's atol_factor; a fixed-step method
// (exp-adams) at its step max_step, with the scene's rtol, which it ignores, and max_local_error
// (as `flexsim run --integrator exp-adams --max-step H`, whose run.json has the scene's rtol).
IntegratorOptions point_options(const WorkPrecisionCase& w, Method method, double rtol, double max_step) {
  IntegratorOptions opt;
  opt.method = method;
  opt.rtol = rtol;
  opt.atol_factor = w.settings.atol_factor;
  opt.max_step = max_step;
  opt.max_local_error = w.settings.max_local_error;
  return opt;
}

}   // namespace

double reference_step(const WorkPrecisionCase& scene, double output_dt) {
  IntegratorOptions opt;
  opt.method = Method::Fehlberg8;
  Simulation run(scene.system, scene.control, scene.settings, StateForm::Encke, opt);
  const double rho = spectral_radius(run.plant());
  // the output interval in whole steps of at most kReferenceRhoStep / rho
  const double steps = std::ceil(output_dt * std::max(rho, 1e-300) / kReferenceRhoStep);
  return output_dt / std::max(1.0, steps);
}

WorkPrecisionResult work_precision(const WorkPrecisionCase& scene, const WorkPrecisionOptions& opt,
                                   const std::function<void(const WorkPrecisionPoint&)>& progress) {
  const double t_end = opt.t_end > 0 ? opt.t_end : scene.settings.t_end;
  const double dt = opt.output_dt > 0 ? opt.output_dt : scene.settings.output_dt;
  WorkPrecisionResult out;
  out.scene_name = scene.system.name;
  out.t_end = t_end;
  out.reference_step = opt.ref_step > 0 ? opt.ref_step : reference_step(scene, dt);
  const Trajectory ref = solve(scene, reference_options(out.reference_step), t_end, dt, &out.monitored);
  const Trajectory ref2 = solve(scene, reference_options(2 * out.reference_step), t_end, dt, nullptr);
  if (!ref.ok || !ref2.ok) throw std::runtime_error("work-precision: a reference solution failed");
  out.reference_cpu_s = ref.cpu_s;
  compare(ref2, ref, &out.reference_gap_traj, &out.reference_gap_end);
  std::vector<std::pair<Method, double>> points = opt.points;
  if (points.empty()) {
    for (Method m : opt.methods) {
      for (double rtol : opt.rtols) points.emplace_back(m, rtol);
    }
  }
  for (const auto& [m, value] : points) {
    const bool fixed = fixed_step_method(m);
    const double rtol = fixed ? scene.settings.rtol : value, max_step = fixed ? value : 0;
    const Trajectory tr = solve(scene, point_options(scene, m, rtol, max_step), t_end, dt, nullptr);
    WorkPrecisionPoint p;
    p.method = method_name(m);
    p.rtol = rtol;
    p.max_step = max_step;
    p.status = tr.ok ? "completed" : "failed";
    p.cpu_s = tr.cpu_s;
    p.stats = tr.stats;
    p.energy_residual = tr.energy_residual;
    if (tr.ok) {
      compare(tr, ref, &p.err_traj, &p.err_end);
    } else {
      p.err_traj = p.err_end = NAN;
    }
    out.points.push_back(p);
    if (progress) progress(p);
  }
  return out;
}

namespace {
/// a number of wp.csv: %.17g (the double itself), null where not finite
std::string csv_number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
}   // namespace

void write_work_precision(const std::string& dir, const WorkPrecisionResult& r) {
  std::string csv =
      "method,rtol,status,cpu_s,steps,rhs_evaluations,jacobian_evaluations,linear_iterations,err_traj,err_end,"
      "energy_residual_J,max_step\n";
  for (const WorkPrecisionPoint& p : r.points) {
    const IntegratorStats& st = p.stats;
    csv += p.method + "," + csv_number(p.rtol) + "," + p.status + "," + csv_number(p.cpu_s) + "," +
           std::to_string(st.steps) + "," + std::to_string(st.rhs_evals) + "," + std::to_string(st.jac_evals) + "," +
           std::to_string(st.lin_iters) + "," + csv_number(p.err_traj) + "," + csv_number(p.err_end) + "," +
           csv_number(p.energy_residual) + "," + csv_number(p.max_step) + "\n";
  }
  write_file_atomic((std::filesystem::path(dir) / "wp.csv").string(), csv);
  const Json j = {
      {"scene_name", r.scene_name},
      {"t_end", r.t_end},
      {"reference", "rk8 at a fixed step"},
      {"reference_step", r.reference_step},
      {"second_reference", "rk8 at twice the step"},
      {"reference_gap_traj", r.reference_gap_traj},
      {"reference_gap_end", r.reference_gap_end},
      {"reference_cpu_s", r.reference_cpu_s},
      {"monitored", r.monitored},
      {"error_norm", "max over monitored outputs c and output times t of |y_c - y_ref,c| / max_t |y_ref,c|"}};
  write_file_atomic((std::filesystem::path(dir) / "wp.json").string(), json_text(j));
}

}   // namespace flexsim
