// flexsim command line.
//
//   flexsim run SCENE --out DIR [--integrator NAME] [--rtol X] [--t-end T] [--state encke|absolute]
//   flexsim modes SCENE         natural frequencies (rad/s) of the linearized free coordinates
//   flexsim check SCENE         validate only
//   flexsim accel SCENE [--repeat N]
//
// Exit status: 0 success, 2 bad scene or usage (nothing written), 1 the simulation failed.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "flexsim/control.hpp"
#include "flexsim/forward_dynamics.hpp"
#include "flexsim/modes.hpp"
#include "flexsim/output.hpp"
#include "flexsim/scene.hpp"
#include "flexsim/scene_run.hpp"
#include "flexsim/simulation.hpp"
#include "flexsim/work_precision.hpp"

namespace {

using namespace flexsim;

constexpr const char* kUsage =
    "usage:\n"
    "  flexsim run SCENE --out DIR [--integrator bdf|bdf-spgmr|adams|dopri5|rk8] [--rtol X] [--t-end T]\n"
    "                              [--state encke|absolute]\n"
    "  flexsim modes SCENE\n"
    "  flexsim check SCENE\n"
    "  flexsim accel SCENE [--repeat N]\n"
    "  flexsim wp SCENE --out DIR [--t-end T] [--methods bdf,adams,...] [--rtols 1e-3,1e-6,...]\n";

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

double parse_number(const std::string& opt, const char* text) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(v)) throw UsageError(opt + ": not a number: " + text);
  return v;
}

struct Args {
  std::string command, scene, out, integrator, state = "encke", methods, rtols;
  double rtol = 0, t_end = 0;
  long repeat = 0;
};

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string x; std::getline(ss, x, ',');) out.push_back(x);
  return out;
}

Args parse_args(int argc, char** argv) {
  if (argc < 2) throw UsageError("no command");
  Args a;
  a.command = argv[1];
  for (int i = 2; i < argc; ++i) {
    const std::string s = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) throw UsageError(s + " needs a value");
      return argv[++i];
    };
    if (s == "--out") {
      a.out = value();
    } else if (s == "--integrator") {
      a.integrator = value();
    } else if (s == "--rtol") {
      a.rtol = parse_number(s, value());
      if (!(a.rtol > 0 && a.rtol <= 0.1)) throw UsageError("--rtol must be in (0, 0.1]");
    } else if (s == "--t-end") {
      a.t_end = parse_number(s, value());
      if (!(a.t_end > 0)) throw UsageError("--t-end must be > 0");
    } else if (s == "--state") {
      a.state = value();
      if (a.state != "encke" && a.state != "absolute") throw UsageError("--state is encke or absolute");
    } else if (s == "--methods") {
      a.methods = value();
    } else if (s == "--rtols") {
      a.rtols = value();
    } else if (s == "--repeat") {
      a.repeat = static_cast<long>(parse_number(s, value()));
      if (a.repeat < 1) throw UsageError("--repeat must be >= 1");
    } else if (!s.empty() && s[0] == '-') {
      throw UsageError("unknown option " + s);
    } else if (a.scene.empty()) {
      a.scene = s;
    } else {
      throw UsageError("unexpected argument " + s);
    }
  }
  if (a.scene.empty()) throw UsageError("no scene file");
  return a;
}

// ---- progress bar (on a terminal only) -------------------------------------------------------

class Progress {
 public:
  explicit Progress(double t_end) : t_end_(t_end), tty_(isatty(STDERR_FILENO)), start_(Clock::now()), last_(start_) {}
  void update(double t) {
    if (!tty_) return;
    const auto now = Clock::now();
    if (t < t_end_ && now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now;
    const double frac = t_end_ > 0 ? t / t_end_ : 1, elapsed = seconds(now - start_);
    const int width = 30, done = static_cast<int>(frac * width);
    const double remaining = frac > 0 ? elapsed * (1 - frac) / frac : 0;
    std::fprintf(stderr, "\r[%.*s%*s] %5.1f%%  t = %.4g / %.4g s  %s remaining ", done,
                 "==============================", width - done, "", 100 * frac, t, t_end_, clock(remaining).c_str());
    if (t >= t_end_) std::fputc('\n', stderr);
    std::fflush(stderr);
  }
  void end() {
    if (tty_) std::fputc('\n', stderr);
  }

 private:
  using Clock = std::chrono::steady_clock;
  static double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }
  static std::string clock(double s) {
    char buf[32];
    const long v = static_cast<long>(s + 0.5);
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", v / 3600, v / 60 % 60, v % 60);
    return buf;
  }
  double t_end_;
  bool tty_;
  Clock::time_point start_, last_;
};

// ---- commands ---------------------------------------------------------------------------------

int cmd_check(const Args& a) {
  const Scene scene = load_scene(a.scene);
  const Model m = Model::build(scene.system);
  std::printf("%s: ok (%zu bodies, %d coordinates: %zu integrated, %zu specified)\n", a.scene.c_str(),
              m.bodies.size(), m.n, m.integrated.size(), m.specified.size());
  return 0;
}

int cmd_modes(const Args& a) {
  const Scene scene = load_scene(a.scene);
  const Model m = Model::build(scene.system);
  Plant plant(m);
  for (double w : natural_frequencies(plant)) std::printf("%.10g\n", w);
  return 0;
}

int cmd_accel(const Args& a) {
  const Scene scene = load_scene(a.scene);
  const Model m = Model::build(scene.system);
  Plant plant(m);
  const std::vector<double> y = plant.initial_state();
  std::vector<double> ydot(y.size());
  plant.rhs(0, y.data(), ydot.data());
  const std::vector<double>& qdd = plant.qdd();
  Workspace& ws = plant.workspace();
  for (int c : m.integrated) {
    const Coordinate& co = m.coords[c];
    std::string name = co.name;
    double v = qdd[c];
    if (co.kind == CoordKind::PlatformPsi) {
      v = qdd[c] - qdd[1];   // pitch'' = psi_1'' - theta''
    } else if (co.kind == CoordKind::UnitPsi) {
      const BodyWork& w = ws.bodies[co.body];
      name = "beta_" + std::to_string(co.unit + 1);
      v = qdd[c] - (w.x[2] + w.c[2]);   // beta'' = psi'' - eta'', eta'' = (q~'')_2 = x_2 + c_2
    }
    std::printf("%s %.12g\n", name.c_str(), v);
  }
  if (a.repeat > 0) {
    const std::vector<double>& q = plant.q();
    const std::vector<double>& qd = plant.qd();
    std::vector<double> Q(m.n, 0.0), spec(m.specified.size(), 0.0), out(m.n), lam(m.specified.size());
    for (int c : m.integrated) {
      if (m.coords[c].mode == CoordMode::Actuated) Q[c] = m.coords[c].force;
    }
    const auto t0 = std::chrono::steady_clock::now();
    for (long i = 0; i < a.repeat; ++i) {
      forward_dynamics(m, ws, q.data(), qd.data(), Q.data(), spec.data(), out.data(), lam.data());
    }
    const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
    std::printf("ns_per_evaluation %.1f\n", ns / a.repeat);
  }
  return 0;
}

std::string run_json(const Scene& scene, const Model& m, const IntegratorOptions& opt, const SimulationSettings& sim,
                     const Args& a, const Observer& obs, const IntegratorStats& st, const std::string& status,
                     const std::string& failure, double t_reached, double wall, const std::string& control_json) {
  std::ostringstream j;
  j << "{\n";
  j << "  \"scene_name\": " << json_string(scene.system.name) << ",\n";
  j << "  \"scene_path\": " << json_string(scene.path) << ",\n";
  j << "  \"status\": " << json_string(status) << ",\n";
  j << "  \"failure\": " << (failure.empty() ? "null" : json_string(failure)) << ",\n";
  j << "  \"t_end\": " << json_number(sim.t_end) << ",\n";
  j << "  \"t_reached\": " << json_number(t_reached) << ",\n";
  j << "  \"output_dt\": " << json_number(sim.output_dt) << ",\n";
  j << "  \"integrator\": " << json_string(method_name(opt.method)) << ",\n";
  j << "  \"rtol\": " << json_number(opt.rtol) << ",\n";
  j << "  \"atol_factor\": " << json_number(opt.atol_factor) << ",\n";
  j << "  \"max_step\": " << json_number(opt.max_step) << ",\n";
  j << "  \"state\": " << json_string(a.state) << ",\n";
  j << "  \"steps\": " << st.steps << ",\n";
  j << "  \"rhs_evaluations\": " << st.rhs_evals << ",\n";
  j << "  \"jacobian_evaluations\": " << st.jac_evals << ",\n";
  j << "  \"linear_iterations\": " << st.lin_iters << ",\n";
  j << "  \"error_test_failures\": " << st.err_test_fails << ",\n";
  j << "  \"last_step\": " << json_number(st.last_step) << ",\n";
  j << "  \"wall_time_s\": " << json_number(wall) << ",\n";
  j << "  \"real_time_factor\": " << json_number(wall > 0 ? t_reached / wall : 0) << ",\n";
  j << "  \"max_abs_energy_var_pct\": " << json_number(obs.max_abs_energy_var_pct()) << ",\n";
  j << "  \"max_abs_energy_residual_J\": " << json_number(obs.max_abs_energy_residual()) << ",\n";
  j << "  \"bodies\": " << m.bodies.size() << ",\n";
  j << "  \"coordinates\": " << m.n << ",\n";
  j << "  \"integrated_coordinates\": " << m.integrated.size() << ",\n";
  j << "  \"specified_coordinates\": " << m.specified.size() << ",\n";
  j << "  \"columns\": [";
  for (std::size_t i = 0; i < obs.columns().size(); ++i) j << (i ? ", " : "") << json_string(obs.columns()[i]);
  j << "],\n";
  j << "  \"control\": " << control_json << ",\n";
  j << "  \"scene_yaml\": " << json_string(scene.text) << "\n";
  j << "}\n";
  return j.str();
}

int cmd_wp(const Args& a) {
  if (a.out.empty()) throw UsageError("wp needs --out DIR");
  const Scene scene = load_scene(a.scene);
  WorkPrecisionOptions opt;
  if (a.t_end > 0) opt.t_end = a.t_end;
  if (!a.methods.empty()) {
    opt.methods.clear();
    for (const std::string& s : split(a.methods)) {
      Method mth;
      if (!method_from_name(s, &mth)) throw UsageError("unknown integrator " + s);
      opt.methods.push_back(mth);
    }
  }
  if (!a.rtols.empty()) {
    opt.rtols.clear();
    for (const std::string& s : split(a.rtols)) opt.rtols.push_back(parse_number("--rtols", s.c_str()));
  }
  std::filesystem::create_directories(a.out);
  const WorkPrecisionResult r = work_precision(scene, opt, [](const WorkPrecisionPoint& p) {
    std::fprintf(stderr, "%-10s rtol %-8.0e %-9s cpu %8.3f s  steps %8ld  error %.3g (end %.3g)  residual %.3g J\n",
                 p.method.c_str(), p.rtol, p.status.c_str(), p.cpu_s, p.stats.steps, p.err_traj, p.err_end,
                 p.energy_residual);
  });
  std::ostringstream csv;
  csv << "method,rtol,status,cpu_s,steps,rhs_evaluations,jacobian_evaluations,linear_iterations,err_traj,err_end,"
         "energy_residual_J\n";
  for (const WorkPrecisionPoint& p : r.points) {
    csv << p.method << "," << json_number(p.rtol) << "," << p.status << "," << json_number(p.cpu_s) << ","
        << p.stats.steps << "," << p.stats.rhs_evals << "," << p.stats.jac_evals << "," << p.stats.lin_iters << ","
        << json_number(p.err_traj) << "," << json_number(p.err_end) << "," << json_number(p.energy_residual) << "\n";
  }
  write_file_atomic((std::filesystem::path(a.out) / "wp.csv").string(), csv.str());
  std::ostringstream j;
  j << "{\n  \"scene_name\": " << json_string(scene.system.name) << ",\n";
  j << "  \"t_end\": " << json_number(opt.t_end > 0 ? opt.t_end : scene.simulation.t_end) << ",\n";
  j << "  \"reference\": \"cashkarp5 at rtol 1e-13\",\n  \"second_reference\": \"ark548 at rtol 1e-13\",\n";
  j << "  \"reference_gap_traj\": " << json_number(r.reference_gap_traj) << ",\n";
  j << "  \"reference_gap_end\": " << json_number(r.reference_gap_end) << ",\n";
  j << "  \"reference_cpu_s\": " << json_number(r.reference_cpu_s) << ",\n";
  j << "  \"monitored\": [";
  for (std::size_t i = 0; i < r.monitored.size(); ++i) j << (i ? ", " : "") << json_string(r.monitored[i]);
  j << "],\n  \"error_norm\": \"max over monitored outputs c and output times t of |y_c - y_ref,c| / max_t |y_ref,c|\"\n}\n";
  write_file_atomic((std::filesystem::path(a.out) / "wp.json").string(), j.str());
  std::fprintf(stderr, "references cashkarp5 / ark548 differ by %.3g (trajectory), %.3g (end) -> %s\n",
               r.reference_gap_traj, r.reference_gap_end, a.out.c_str());
  return 0;
}

int cmd_run(const Args& a) {
  if (a.out.empty()) throw UsageError("run needs --out DIR");
  Scene scene = load_scene(a.scene);   // every check before anything is written
  SimulationSettings& sim = scene.simulation;
  if (!a.integrator.empty()) sim.integrator = a.integrator;
  if (a.rtol > 0) sim.rtol = a.rtol;
  if (a.t_end > 0) sim.t_end = a.t_end;
  IntegratorOptions opt;
  if (!method_from_name(sim.integrator, &opt.method)) throw UsageError("unknown integrator " + sim.integrator);
  opt.rtol = sim.rtol;
  opt.atol_factor = sim.atol_factor;
  opt.max_step = sim.max_step;
  SceneRun run(scene, a.state == "absolute" ? StateForm::Absolute : StateForm::Encke);
  const Model& m = run.model;
  Plant& plant = run.plant;
  const Observer& obs = run.observer;
  std::optional<Controller>& ctl = run.controller;

  std::filesystem::create_directories(a.out);
  const std::string csv_path = (std::filesystem::path(a.out) / "timeseries.csv").string();
  const std::string json_path = (std::filesystem::path(a.out) / "run.json").string();
  std::filesystem::remove(json_path);   // a stale run.json must not describe this run
  AtomicFile csv(csv_path);
  for (std::size_t i = 0; i < obs.columns().size(); ++i) std::fprintf(csv.get(), "%s%s", i ? "," : "", obs.columns()[i].c_str());
  std::fputc('\n', csv.get());

  Progress progress(sim.t_end);
  double t_reached = 0;
  const auto start = std::chrono::steady_clock::now();
  IntegratorStats st;
  std::string status = "completed", failure;
  int code = 0;
  try {
    st = integrate(plant, sim.t_end, sim.output_dt, opt, [&](double t, const double* y) {
      const std::vector<double> row = run.row(t, y);
      for (std::size_t i = 0; i < row.size(); ++i) std::fprintf(csv.get(), "%s%.15g", i ? "," : "", row[i]);
      std::fputc('\n', csv.get());
      t_reached = t;
      progress.update(t);
    });
  } catch (const IntegratorError& e) {
    progress.end();
    st = e.stats;
    status = "failed";
    failure = e.what();
    std::fprintf(stderr, "flexsim: %s: %s\n", a.scene.c_str(), e.what());
    code = 1;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::string control_json = "null";
  if (ctl) {
    std::ostringstream cj;
    cj << "{\"targets\": [";
    for (int j = 0; j < ctl->n_targets(); ++j) {
      const std::string name = m.coords[ctl->plant_index(j)].name;
      cj << (j ? ", " : "") << "{\"coordinate\": " << json_string(name) << ", \"omega\": " << json_number(ctl->omega(j))
         << ", \"saturated_rows\": " << ctl->saturated_count(j)
         << ", \"first_saturation_t\": " << json_number(ctl->first_saturation(j)) << "}";
      if (ctl->saturated_count(j) > 0) {
        std::fprintf(stderr, "flexsim: actuator of %s saturated at %ld output rows (first at t = %.6g s)\n",
                     name.c_str(), ctl->saturated_count(j), ctl->first_saturation(j));
      }
    }
    cj << "]}";
    control_json = cj.str();
  }
  csv.commit();
  write_file_atomic(json_path,
                    run_json(scene, m, opt, sim, a, obs, st, status, failure, t_reached, wall, control_json));
  if (code == 0) {
    std::fprintf(stderr, "%s: %ld steps, %ld right-hand sides, %.3g s wall; max |energy_var_pct| %.3g, "
                 "max |energy_residual| %.3g J -> %s\n", scene.system.name.c_str(), st.steps, st.rhs_evals, wall,
                 obs.max_abs_energy_var_pct(), obs.max_abs_energy_residual(), a.out.c_str());
  }
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc >= 2 && (std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "help") == 0)) {
      std::fputs(kUsage, stdout);
      return 0;
    }
    const Args a = parse_args(argc, argv);
    if (a.command == "run") return cmd_run(a);
    if (a.command == "check") return cmd_check(a);
    if (a.command == "modes") return cmd_modes(a);
    if (a.command == "accel") return cmd_accel(a);
    if (a.command == "wp") return cmd_wp(a);
    throw UsageError("unknown command " + a.command);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "flexsim: %s\n%s", e.what(), kUsage);
    return 2;
  } catch (const SceneError& e) {
    std::fprintf(stderr, "flexsim: %s\n", e.what());
    return 2;
  } catch (const ModelError& e) {
    std::fprintf(stderr, "flexsim: %s\n", e.what());
    return 2;
  } catch (const ControlError& e) {
    std::fprintf(stderr, "flexsim: %s: %s\n", e.key.c_str(), e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "flexsim: error: %s\n", e.what());
    return 1;
  }
}
