// flexsim command line.
//
//   flexsim run SCENE --out DIR [--integrator NAME] [--rtol X] [--t-end T] [--state encke|absolute]
//   flexsim modes SCENE         natural frequencies (rad/s) of the linearized free coordinates,
//                               each with the coordinates that dominate its eigenvector
//   flexsim linearize SCENE --out DIR   A, B, C, D about the initial state (linearize.hpp)
//   flexsim check SCENE         validate only
//   flexsim accel SCENE         accelerations of the integrated coordinates at t = 0
//   flexsim wp SCENE --out DIR  work-precision study
//
// The run itself is the simulation library's (flexsim/run.hpp); this file parses arguments and
// prints.  SIGINT or SIGTERM stops a run at a step boundary: its files are written, status "stopped".
//
// Exit status: 0 success, 2 bad scene or usage (nothing written), 1 the simulation failed,
// 130 stopped by a signal.
#include <signal.h>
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
#include "flexsim/linearize.hpp"
#include "flexsim/modes.hpp"
#include "flexsim/run.hpp"
#include "flexsim/scene.hpp"
#include "flexsim/work_precision.hpp"

namespace {

using namespace flexsim;

std::string usage() {
  const std::string methods = user_facing_method_names("|");
  return "usage:\n"
         "  flexsim run SCENE --out DIR [--integrator " + methods + "] [--rtol X] [--t-end T]\n"
         "                              [--state encke|absolute]\n"
         "  flexsim modes SCENE\n"
         "  flexsim linearize SCENE --out DIR\n"
         "  flexsim check SCENE\n"
         "  flexsim accel SCENE\n"
         "  flexsim wp SCENE --out DIR [--t-end T] [--methods " + user_facing_method_names(",") +
         "] [--rtols 1e-3,1e-6,...]\n";
}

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
      Method m;
      if (!method_from_name(a.integrator, &m)) {
        throw UsageError("unknown integrator " + a.integrator + " (" + user_facing_method_names() + ")");
      }
    } else if (s == "--rtol") {
      a.rtol = parse_number(s, value());
      if (!valid_rtol(a.rtol)) throw UsageError(std::string("--rtol must be in ") + kRtolRange);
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
  for (const NaturalMode& mode : natural_modes(plant)) {
    std::printf("%.10g ", mode.omega);
    for (std::size_t i = 0; i < mode.dominant.size(); ++i) {
      std::printf("%s %s (%.2f)", i ? "," : "", mode.dominant[i].first.c_str(), mode.dominant[i].second);
    }
    std::printf("\n");
  }
  return 0;
}

int cmd_linearize(const Args& a) {
  if (a.out.empty()) throw UsageError("linearize needs --out DIR");
  const Scene scene = load_scene(a.scene);
  const Model m = Model::build(scene.system);
  Plant plant(m);   // the open-loop plant: a scene's controller is left out
  const LinearModel lm = linearize(plant, 0.0, plant.initial_state());
  write_linear_model(lm, a.out);
  std::fprintf(stderr, "%s: %zu states, %zu inputs, %zu outputs -> %s\n", scene.system.name.c_str(),
               lm.states.size(), lm.inputs.size(), lm.outputs.size(), a.out.c_str());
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
  return 0;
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
      if (!method_from_name(s, &mth)) {
        throw UsageError("unknown integrator " + s + " (" + user_facing_method_names() + ")");
      }
      opt.methods.push_back(mth);
    }
  }
  if (!a.rtols.empty()) {
    opt.rtols.clear();
    for (const std::string& s : split(a.rtols)) opt.rtols.push_back(parse_number("--rtols", s.c_str()));
  }
  std::filesystem::create_directories(a.out);
  const WorkPrecisionResult r = work_precision({scene.system, scene.control, scene.simulation}, opt, [](const WorkPrecisionPoint& p) {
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

volatile sig_atomic_t g_stop_signal = 0;

extern "C" void on_stop_signal(int sig) { g_stop_signal = sig; }

int cmd_run(const Args& a) {
  if (a.out.empty()) throw UsageError("run needs --out DIR");
  Scene scene = load_scene(a.scene);   // every check before anything is written
  SimulationSettings& sim = scene.simulation;
  if (!a.integrator.empty()) sim.integrator = a.integrator;
  if (a.rtol > 0) sim.rtol = a.rtol;
  if (a.t_end > 0) sim.t_end = a.t_end;
  Simulation run(scene.system, scene.control, sim, a.state == "absolute" ? StateForm::Absolute : StateForm::Encke);

  RunFolder folder(a.out, run.columns());
  Progress progress(sim.t_end);
  run.keep_rows(false);
  run.on_row([&](const std::vector<double>& row) {
    folder.write_row(row);
    progress.update(row[0]);
  });
  g_stop_signal = 0;
  signal(SIGINT, on_stop_signal);
  signal(SIGTERM, on_stop_signal);
  run.set_stop_check([] { return g_stop_signal != 0; });
  const RunStatus status = run.run_to_end();
  signal(SIGINT, SIG_DFL);
  signal(SIGTERM, SIG_DFL);
  int code = 0;
  if (status == RunStatus::Failed) {
    progress.end();
    std::fprintf(stderr, "flexsim: %s: %s\n", a.scene.c_str(), run.failure().c_str());
    code = 1;
  } else if (status == RunStatus::Stopped) {
    progress.end();
    std::fprintf(stderr, "flexsim: %s: stopped by signal %d at t = %.6g s\n", a.scene.c_str(),
                 static_cast<int>(g_stop_signal), run.t());
    code = 130;
  }
  if (const Controller* ctl = run.controller()) {
    for (int j = 0; j < ctl->n_targets(); ++j) {
      if (ctl->saturated_count(j) > 0) {
        std::fprintf(stderr, "flexsim: actuator of %s saturated at %ld output rows (first at t = %.6g s)\n",
                     run.model().coords[ctl->plant_index(j)].name.c_str(), ctl->saturated_count(j),
                     ctl->first_saturation(j));
      }
    }
  }
  folder.finish(run.run_json({scene.path, scene.text}));
  if (code == 0) {
    const IntegratorStats st = run.stats();
    std::fprintf(stderr, "%s: %ld steps, %ld right-hand sides, %.3g s wall; max |energy_var_pct| %.3g, "
                 "max |energy_residual| %.3g J -> %s\n", scene.system.name.c_str(), st.steps, st.rhs_evals,
                 run.wall_time_s(), run.output_rows().max_abs_energy_var_pct(),
                 run.output_rows().max_abs_energy_residual(), a.out.c_str());
  }
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc >= 2 && (std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "help") == 0)) {
      std::fputs(usage().c_str(), stdout);
      return 0;
    }
    const Args a = parse_args(argc, argv);
    if (a.command == "run") return cmd_run(a);
    if (a.command == "check") return cmd_check(a);
    if (a.command == "modes") return cmd_modes(a);
    if (a.command == "linearize") return cmd_linearize(a);
    if (a.command == "accel") return cmd_accel(a);
    if (a.command == "wp") return cmd_wp(a);
    throw UsageError("unknown command " + a.command);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "flexsim: %s\n%s", e.what(), usage().c_str());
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
