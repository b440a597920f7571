#include "flexsim/work_precision.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>

#include "flexsim/scene_run.hpp"

namespace flexsim {

namespace {

struct Trajectory {
  std::vector<std::vector<double>> y;   // per output time, the monitored components
  double cpu_s = 0, energy_residual = 0;
  IntegratorStats stats;
  bool ok = true;
};

std::vector<int> monitored_columns(const std::vector<std::string>& cols, const Model& m, std::vector<std::string>* names) {
  std::vector<int> idx;
  for (std::size_t i = 0; i < cols.size(); ++i) {
    const std::string& c = cols[i];
    bool take = c == "pitch_deg" || c.rfind("beta_deg_", 0) == 0 || c.rfind("tip_defl_", 0) == 0;
    if (m.env == EnvType::Ground && c.rfind("alpha_deg_", 0) == 0) {
      const int k = std::stoi(c.substr(10)) - 1;
      take = m.coords[m.index(m.unit_body(k), 2)].mode != CoordMode::Locked &&
             m.coords[m.index(m.unit_body(k), 2)].mode != CoordMode::Ramps;
    }
    if (take) {
      idx.push_back(static_cast<int>(i));
      names->push_back(c);
    }
  }
  return idx;
}

Trajectory solve(const Scene& scene, Method method, double rtol, double t_end, double dt, std::vector<std::string>* names) {
  SceneRun run(scene);
  std::vector<std::string> local;
  const std::vector<int> idx = monitored_columns(run.observer.columns(), run.model, names ? names : &local);
  IntegratorOptions opt;
  opt.method = method;
  opt.rtol = rtol;
  opt.atol_factor = scene.simulation.atol_factor;
  opt.max_steps = 100000000;
  Trajectory tr;
  const std::clock_t c0 = std::clock();
  try {
    tr.stats = integrate(run.plant, t_end, dt, opt, [&](double t, const double* y) {
      const std::vector<double> row = run.row(t, y);
      std::vector<double> v;
      for (int i : idx) v.push_back(row[i]);
      tr.y.push_back(v);
    });
  } catch (const IntegratorError& e) {
    tr.ok = false;
    tr.stats = e.stats;
  }
  tr.cpu_s = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  tr.energy_residual = run.observer.max_abs_energy_residual();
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

}  // namespace

WorkPrecisionResult work_precision(const Scene& scene, const WorkPrecisionOptions& opt,
                                   const std::function<void(const WorkPrecisionPoint&)>& progress) {
  const double t_end = opt.t_end > 0 ? opt.t_end : scene.simulation.t_end;
  const double dt = opt.output_dt > 0 ? opt.output_dt : scene.simulation.output_dt;
  WorkPrecisionResult out;
  const Trajectory ref = solve(scene, Method::CashKarp5, opt.ref_rtol, t_end, dt, &out.monitored);
  const Trajectory ref2 = solve(scene, Method::Ark548, opt.ref_rtol, t_end, dt, nullptr);
  if (!ref.ok || !ref2.ok) throw std::runtime_error("work-precision: a reference solution failed");
  out.reference_cpu_s = ref.cpu_s;
  compare(ref2, ref, &out.reference_gap_traj, &out.reference_gap_end);
  for (Method m : opt.methods) {
    for (double rtol : opt.rtols) {
      const Trajectory tr = solve(scene, m, rtol, t_end, dt, nullptr);
      WorkPrecisionPoint p;
      p.method = method_name(m);
      p.rtol = rtol;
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
  }
  return out;
}

}  // namespace flexsim
