// flexsim command line: one function a command, and one table (kCommands) of the commands,
// their options and their help text, from which `flexsim --help`, `flexsim COMMAND --help`
// and the option parser are made.
//
// The run and its lifecycle (how a run ends, the folder rule, checkpoints, restarts) are the
// simulation library's (flexsim/run.hpp); this file parses arguments, catches SIGINT and
// SIGTERM (the run then stops at a step boundary, status "interrupted") and prints.
// `flexsim sweep ...` and `flexsim animate ...` are not in the table: they run `python3 -m flexsim
// sweep|animate` (exec_python; python/flexsim/sweeps.py, animate.py; docs/sweeps.md, docs/outputs.md).
//
// Exit status (kExitCodes, also in the help and the README):
//   0 the run completed (other commands: success)
//   1 the integrator failed, or any other fault during the run (a file that could not be written); view --follow: the run was killed
//   2 refused before running: usage, scene, output folder, or state to continue (nothing written)
//   3 the controller refused a state during the run
//   130, 143 interrupted by SIGINT, SIGTERM (128 + the signal's number); view --follow: following stopped
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "flexsim/control.hpp"
#include "flexsim/error_estimate.hpp"
#include "flexsim/json.hpp"
#include "flexsim/kernel_provider.hpp"
#include "flexsim/linearize.hpp"
#include "flexsim/modes.hpp"
#include "flexsim/run_folder.hpp"
#include "flexsim/scene.hpp"
#include "flexsim/spatial/dynamics.hpp"
#include "flexsim/work_precision.hpp"
#include "view.hpp"

namespace {

using namespace flexsim;

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// ---- the commands and their options: one table --------------------------------------------

struct OptionSpec {
  const char* flag;
  const char* value;   ///< nullptr: a switch
  std::string help;
};

struct Args;
struct CommandSpec {
  const char* name;
  const char* synopsis;
  const char* summary;
  std::vector<OptionSpec> options;
  int (*run)(const Args&);
};

const char* const kClosedLoopHelp =
    "with the scene's controller acting: the feedback linearization, and the LQR or rate feedback of control.vibration "
    "(docs/control.md, \"The closed-loop linear model\")";

int cmd_run(const Args& a);
int cmd_check(const Args& a);
int cmd_modes(const Args& a);
int cmd_linearize(const Args& a);
int cmd_accel(const Args& a);
int cmd_wp(const Args& a);
int cmd_view(const Args& a);
int cmd_kernels(const Args& a);

/// A default as the help prints it: a power of ten below 0.1 as 1eN (1e-3, not %g's 0.001 or 1e-05), else %g.
std::string help_number(double v) {
  const double e = v > 0 ? std::round(std::log10(v)) : 0;
  if (e <= -2 && v == std::pow(10.0, e)) return "1e" + std::to_string(static_cast<int>(e));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

const std::vector<CommandSpec>& commands() {
  // every default the help states is the code's own (WorkPrecisionOptions, OutputSettings, ...)
  static const OptionSpec kAtOption = {
      "--at", "T",
      "about the state the scene's own run reaches at T s (its maneuver and controller acting) instead of t = 0"};
  static const WorkPrecisionOptions wp;
  static const std::string methods = user_facing_method_names("|"),
                           wp_methods =
                               [] {
                                 std::string s;
                                 for (Method m : wp.methods) s += (s.empty() ? "" : ",") + std::string(method_name(m));
                                 return s;
                               }(),
                           wp_rtols = [] {
                             std::string s;
                             for (double r : wp.rtols) s += (s.empty() ? "" : ",") + help_number(r);
                             return s;
                           }();
  static const std::string integrator_help = "integrator (" + methods + "; default: the scene's)";
  static const std::vector<CommandSpec> table = {
      {"run",
       "SCENE --out DIR | --from DIR",
       "integrate a scene into DIR: timeseries.csv, run.json, state.txt, geometry.bin, geometry.json, vibration.json "
       "(with control.vibration); the summary lists those written",
       {{"--out", "DIR",
         "output folder; refused if it holds another run (see --force); default with --from: that folder"},
        {"--force", nullptr, "replace the run in --out: delete its " + force_deletes()},
        {"--from", "DIR",
         "continue the run in DIR from its state.txt (its t_end, integrator, tolerances and state form unless given)"},
        {"--t-end", "T", "end time in s (default: the scene's; with --from, the run's), beyond the state's time"},
        {"--checkpoint-every", "T", "write state.txt and run.json every T s of simulated time (default: at the end)"},
        {"--integrator", "NAME", integrator_help},
        {"--rtol", "X", "relative tolerance in (0, 0.1] (default: the scene's)"},
        {"--max-step", "H", "largest step in s, > 0 (default: the scene's max_step); exp-adams' fixed step"},
        {"--max-local-error", "E",
         "exp-adams: a step whose local error estimate exceeds E (relative to the state's size, > 0) ends the run "
         "(default: the scene's max_local_error, " +
             help_number(kExpAdamsMaxLocalError) + ")"},
        {"--state", "encke|absolute", "orbit as deviations from the reference orbit (default) or absolute"},
        {"--error-estimate", nullptr,
         "integrate a second time at rtol/100 (exp-adams: at half its step) in lockstep: the largest relative "
         "difference of the outputs"},
        {"--geometry-points", "K",
         "points along each beam in geometry.bin, >= 2, or 0 for none (default: the scene's, " +
             std::to_string(OutputSettings{}.geometry_points) + ")"},
        {"--frame", "lvlh|inertial", "axes of geometry.bin: the orbiting local vertical (default) or inertial"},
        {"--full", nullptr, "add every coordinate and rate to timeseries.csv (q_NAME, qd_NAME)"}},
       cmd_run},
      {"check", "SCENE", "validate a scene (and its controller at t = 0) without running it", {}, cmd_check},
      {"modes",
       "SCENE",
       "every root of the linearization about the initial state (or the state at --at T): rad/s, Hz, period, "
       "damping ratio, real and growing roots, what each mode is, the coordinates that dominate, whether the "
       "state is an equilibrium",
       {{"--json", nullptr, "print the modes as JSON instead of a table"},
        {"--closed-loop", nullptr, kClosedLoopHelp},
        kAtOption},
       cmd_modes},
      {"linearize",
       "SCENE --out DIR",
       "A, B, C, D of the open-loop (or --closed-loop) plant about the initial state (or the state at --at T; linearize.hpp)",
       {{"--out", "DIR", "output folder"}, {"--closed-loop", nullptr, kClosedLoopHelp}, kAtOption},
       cmd_linearize},
      {"accel", "SCENE", "accelerations of the integrated coordinates at t = 0", {}, cmd_accel},
      {"wp",
       "SCENE --out DIR",
       "work-precision study: wp.csv, wp.json in DIR (docs/accuracy.md)",
       {{"--out", "DIR", "output folder"},
        {"--t-end", "T", "end time in s (default: the scene's)"},
        {"--methods", "LIST", "integrators, comma-separated (default: " + wp_methods + ")"},
        {"--rtols", "LIST", "relative tolerances, comma-separated (default: " + wp_rtols + ")"},
        {"--points", "LIST",
         "METHOD:RTOL pairs, comma-separated, instead of the grid of --methods and --rtols (exp-adams:H: its max_step "
         "H in s)"},
        {"--ref-step", "H",
         "the reference's fixed rk8 step in s (default: " + help_number(kReferenceRhoStep) +
             " / the spectral radius, dividing the output interval)"}},
       cmd_wp},
      {"view",
       "DIR",
       "write DIR/view.html: the run's motion in a browser, one self-contained file (docs/outputs.md); "
       "of a run still going or killed, its frames so far, to DIR.view.html beside the folder",
       {{"--every", "N", "embed every N-th frame and row only (default 1: all), for a smaller page"},
        {"--out", "FILE", "write the page to FILE instead"},
        {"--follow", nullptr,
         "of a run going on: rewrite DIR.view.html every 2 s or more, the page reloading itself, "
         "until the run ends (then DIR/view.html, and DIR.view.html leads there), is killed (exit 1) or Ctrl-C"}},
       cmd_view},
      {"kernels",
       "list | build SCENE | clear",
       "the kernels built on demand for scenes beyond the catalogue (docs/scenes.md): "
       "list the cache, build a scene's ahead of its runs, or clear the cache",
       {},
       cmd_kernels},
  };
  return table;
}

struct ExitCode {
  int code;
  const char* meaning;
};
const ExitCode kExitCodes[] = {
    {0, "success (run: completed)"},
    {1,
     "the integrator failed, or another fault during the run, a file that could not be written among them (run.json: "
     "failed); view --follow: the run was killed"},
    {2, "refused before running: usage, scene, output folder or state to continue; nothing written"},
    {3, "the controller refused a state during the run (run.json: refused)"},
    {130, "interrupted by SIGINT (Ctrl-C); 143: by SIGTERM (run.json: interrupted; view --follow: following stopped)"},
};

std::string command_help(const CommandSpec& c) {
  std::string s = "  flexsim " + std::string(c.name) + " " + c.synopsis + "\n      " + c.summary + "\n";
  for (const OptionSpec& o : c.options) {
    std::string left = std::string(o.flag) + (o.value ? std::string(" ") + o.value : "");
    if (left.size() < 26) left.resize(26, ' ');
    s += "      " + left + " " + o.help + "\n";
  }
  return s;
}

std::string usage() {
  std::string s = "usage: flexsim COMMAND SCENE [options]   (flexsim COMMAND --help: that command only)\n";
  for (const CommandSpec& c : commands()) s += command_help(c);
  s += "  flexsim sweep SWEEP.yaml --out DIR [--workers N] [--scheduler ADDRESS] [--case-timeout S]\n"
       "      parameter sweeps and Monte Carlo on Dask (python3 -m flexsim sweep: flexsim sweep --help,\n"
       "      docs/sweeps.md)\n";
  s += "  flexsim animate DIR --out FILE.gif|FILE.mp4 [--magnify M] [--duration S] [--fps N] [--width PX]\n"
       "      an animation of a run folder's geometry for papers and slides (matplotlib, ffmpeg;\n"
       "      python3 -m flexsim animate: flexsim animate --help, docs/outputs.md)\n";
  s += "exit status:\n";
  for (const ExitCode& e : kExitCodes) s += "  " + std::to_string(e.code) + "  " + e.meaning + "\n";
  return s;
}

double parse_number(const std::string& opt, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !std::isfinite(v)) throw UsageError(opt + ": not a number: " + text);
  return v;
}

/// A command's arguments: the scene and the options given (flag -> value, "" for a switch).
struct Args {
  const CommandSpec* command = nullptr;
  std::string scene;
  std::string operand;   ///< kernels build's SCENE (scene holds the action)
  std::map<std::string, std::string> opts;
  bool help = false;

  bool has(const std::string& flag) const { return opts.count(flag) > 0; }
  std::string get(const std::string& flag, const std::string& fallback = "") const {
    const auto it = opts.find(flag);
    return it == opts.end() ? fallback : it->second;
  }
  double number(const std::string& flag) const { return parse_number(flag, get(flag)); }
};

/// " (did you mean `NEAR`?)" when one of `words` is close to `word` (closest(), as for a scene's keys), else "".
std::string did_you_mean(const std::string& word, const std::vector<std::string>& words) {
  const std::string near = closest(word, words);
  return near.empty() ? "" : " (did you mean `" + near + "`?)";
}

/// The method named `name` (a user-facing one), or a UsageError that says `what` and the names.
Method integrator_named(const std::string& what, const std::string& name) {
  Method m;
  if (method_from_name(name, &m)) return m;
  throw UsageError(what + ": unknown integrator `" + name + "`" + did_you_mean(name, user_facing_methods()) +
                   "; one of " + user_facing_method_names());
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string x; std::getline(ss, x, ',');) out.push_back(x);
  return out;
}

Args parse_args(int argc, char** argv) {
  if (argc < 2) throw UsageError("no command");
  Args a;
  std::vector<std::string> names = {"sweep", "animate"};
  for (const CommandSpec& c : commands()) {
    if (argv[1] == std::string(c.name)) a.command = &c;
    names.push_back(c.name);
  }
  if (!a.command) throw UsageError("unknown command `" + std::string(argv[1]) + "`" + did_you_mean(argv[1], names));
  for (int i = 2; i < argc; ++i) {
    const std::string s = argv[i];
    if (s == "--help" || s == "-h") {
      a.help = true;
      return a;
    }
    const OptionSpec* spec = nullptr;
    for (const OptionSpec& o : a.command->options) {
      if (s == o.flag) spec = &o;
    }
    if (spec) {
      if (spec->value && i + 1 >= argc) throw UsageError(s + " needs a value (" + spec->value + ")");
      a.opts[s] = spec->value ? argv[++i] : "";
    } else if (!s.empty() && s[0] == '-') {
      std::vector<std::string> flags;
      for (const OptionSpec& o : a.command->options) flags.push_back(o.flag);
      throw UsageError("unknown option " + s + " for " + a.command->name + did_you_mean(s, flags));
    } else if (a.scene.empty()) {
      a.scene = s;
    } else if (a.command->run == cmd_kernels && a.operand.empty()) {
      a.operand = s;
    } else {
      throw UsageError("unexpected argument " + s);
    }
  }
  if (a.scene.empty() && a.command->run == cmd_kernels) throw UsageError("no action (list, build SCENE or clear)");
  if (a.scene.empty()) throw UsageError(a.command->run == cmd_view ? "no run folder" : "no scene file");
  return a;
}

/// The run options that change a scene's settings, checked before anything is written.
void apply_run_options(const Args& a, SimulationSettings* sim) {
  if (a.has("--integrator")) {
    sim->integrator = a.get("--integrator");
    integrator_named("--integrator", sim->integrator);
  }
  if (a.has("--rtol")) {
    sim->rtol = a.number("--rtol");
    if (!valid_rtol(sim->rtol)) throw UsageError(std::string("--rtol must be in ") + kRtolRange);
  }
  if (a.has("--t-end")) {
    sim->t_end = a.number("--t-end");
    if (!(sim->t_end > 0)) throw UsageError("--t-end must be > 0");
  }
  if (a.has("--max-step")) {
    sim->max_step = a.number("--max-step");
    if (!(sim->max_step > 0)) throw UsageError("--max-step must be > 0 s");
  }
  if (a.has("--max-local-error")) {
    sim->max_local_error = a.number("--max-local-error");
    if (!valid_max_local_error(sim->max_local_error)) throw UsageError("--max-local-error must be > 0");
  }
  // a setting given is one that applies (with --from, to the integrator the run continues with)
  const bool fixed = fixed_step_method(sim->integrator);
  if (fixed && !(sim->max_step > 0)) {
    throw UsageError(sim->integrator + " takes fixed steps: give --max-step H (s) or the scene's max_step");
  }
  if (fixed && a.has("--rtol")) {
    throw UsageError("--rtol: " + sim->integrator + " takes fixed steps of --max-step and has no tolerance");
  }
  if (!fixed && a.has("--max-local-error")) {
    throw UsageError("--max-local-error: the bound of a fixed-step integrator's local error (exp-adams); " +
                     sim->integrator + " controls its steps by --rtol");
  }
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

/// What the spatial model runs so far (flexsim check says it).
const char* const kSpatialRuns =
    "the spatial model runs through `flexsim check`, `accel`, `run`, `modes`, `linearize` and `wp` so far (with "
    "its controller and the validity checks but contact; docs/spatial.md, \"What runs\")";

/// The validity warnings `run` gives at t = 0: the run's own first output row (advance(0)
/// computes it and nothing else; nothing is written).
void preview_warnings(Simulation& run) {
  run.keep_rows(false);
  run.advance(0.0);
  for (const Warning& w : run.warnings()) std::printf("warning at t = 0: %s\n", w.message(0).c_str());
}

/// check of a spatial scene: the scene loaded (every key and spatial::Model::build's checks, its
/// controller built), the controller tried at t = 0 as a run's, its coordinates, and what the
/// spatial model runs.
int check_spatial(const Args& a, const Scene& scene) {
  Simulation run(scene.system, scene.control, scene.simulation);   // applies a controller at t = 0
  const spatial::Model& m = *run.spatial_model();
  std::printf("%s: ok (spatial, %zu units, %d coordinates: %zu integrated, %zu specified); %s\n", a.scene.c_str(),
              scene.system.units.size(), m.n, m.integrated.size(), m.specified.size(), kSpatialRuns);
  preview_warnings(run);
  return 0;
}

/// The open-loop plant of a scene on its own model, planar or spatial (a scene's controller left
/// out), or with --closed-loop the scene's controller acting on it (vibration.hpp's close_loop).
struct OpenLoop {
  std::unique_ptr<const Model> planar;
  std::unique_ptr<const spatial::Model> spatial;
  std::unique_ptr<Plant> plant;
  ClosedLoop loop;
  explicit OpenLoop(const SystemDesc& d) {
    if (d.model == ModelKind::Spatial) {
      spatial = std::make_unique<const spatial::Model>(spatial::Model::build(d));
      plant = std::make_unique<Plant>(*spatial);
    } else {
      planar = std::make_unique<const Model>(Model::build(d));
      plant = std::make_unique<Plant>(*planar);
    }
  }
  OpenLoop(const Args& a, const Scene& scene) : OpenLoop(scene.system) {
    if (!a.has("--closed-loop")) return;
    if (!scene.control) throw UsageError("--closed-loop needs a scene with a control section");
    loop = close_loop(*plant, *scene.control);   // the scene's check has built it once
  }
};

int cmd_check(const Args& a) {
  const Scene scene = load_scene(a.scene);
  if (scene.system.model == ModelKind::Spatial) return check_spatial(a, scene);
  Simulation run(scene.system, scene.control, scene.simulation);   // builds and tries the controller
  const Model& m = run.model();
  const auto count = [](std::size_t k, const char* one, const char* many) {
    return std::to_string(k) + " " + (k == 1 ? one : many);
  };
  std::printf("%s: ok (%s, %s: %zu integrated, %zu specified)\n", a.scene.c_str(),
              count(m.bodies.size(), "body", "bodies").c_str(),
              count(static_cast<std::size_t>(m.n), "coordinate", "coordinates").c_str(), m.integrated.size(),
              m.specified.size());
  preview_warnings(run);
  return 0;
}

/// What a root is (NaturalMode): "pair" (oscillatory), "real", "zero".
const char* root_kind(const NaturalMode& mode, const ModeReport& rep) {
  return mode.oscillatory ? "pair" : mode.omega_n > rep.zero ? "real" : "zero";
}

/// The line that says whether the initial state is an equilibrium (ModeReport).
std::string equilibrium_line(const ModeReport& rep, const std::string& state) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.3g (largest at %s)", rep.residual,
                rep.residual_coordinate.empty() ? "-" : rep.residual_coordinate.c_str());
  if (rep.equilibrium) {
    return "the " + state + " is an equilibrium: acceleration residual " + buf + " <= " + help_number(kEquilibrium);
  }
  return "the " + state + " is NOT an equilibrium: acceleration residual " + buf + " > " + help_number(kEquilibrium) +
         ": these are the modes of the linearization about a moving state";
}

/// flexsim modes --json: the report with every root
Json modes_json(const SystemDesc& system, const ModeReport& rep, const Coordinates& c) {
  constexpr double kTwoPi = 6.283185307179586477;
  Json list = Json::array();
  for (const NaturalMode& mode : rep.modes) {
    Json dominant = Json::array();
    for (const auto& [coord, share] : mode.dominant) {
      dominant.push_back({{"coordinate", coord}, {"role", coordinate_role(c, coord)}, {"share", share}});
    }
    list.push_back({{"root", root_kind(mode, rep)},
                    {"omega_rad_s", mode.omega},
                    {"frequency_hz", mode.omega / kTwoPi},
                    {"period_s", mode.oscillatory ? kTwoPi / mode.omega : NAN},
                    {"real_part_1_s", mode.sigma},
                    {"magnitude_rad_s", mode.omega_n},
                    {"damping_ratio", mode.zeta},
                    {"unstable", mode.unstable},
                    {"label", mode_label(mode, c, system)},
                    {"dominant", dominant}});
  }
  return {{"scene_name", system.name},
          {"equilibrium", rep.equilibrium},
          {"equilibrium_residual", rep.residual},
          {"residual_coordinate", rep.residual_coordinate},
          {"zero_rad_s", rep.zero},
          {"modes", list}};
}

/// The roots of the linearization about the initial state (mode_report), by |lambda|: omega =
/// Im lambda in rad/s, f = omega / 2 pi in Hz and the period 1/f in s (of a pair), the damping
/// ratio, Re lambda, the kind of root, GROWING where Re lambda > 0, what the mode is (mode_label) and its dominant
/// coordinates with what they are (coordinate_role) and their share; then whether the state is
/// an equilibrium.
/// The state `modes` and `linearize` work about, in the open-loop plant's form: t = 0 and the
/// scene's initial state, or with --at T the state that the scene's own run (its maneuver and its
/// controller acting, nothing written) reaches at T: a spinning or slewing state, whose specified
/// coordinates the linear model holds on their profiles at T.
std::pair<double, std::vector<double>> linearization_point(const Args& a, const Scene& scene, Plant& plant) {
  if (!a.has("--at")) return {0.0, plant.initial_state()};
  const double t = a.number("--at");
  if (!(t >= 0) || !std::isfinite(t)) throw UsageError("--at must be a time >= 0 s");
  SimulationSettings settings = scene.simulation;
  settings.t_end = std::max(settings.t_end, t);
  Simulation run(scene.system, scene.control, settings);
  run.keep_rows(false);
  if (run.advance(t) == RunStatus::Failed) {
    throw std::runtime_error(a.scene + ": --at " + help_number(t) + ": the run to that time failed: " + run.failure());
  }
  return {t, plant.state_of(t, run.q().data(), run.qd().data())};
}

int cmd_modes(const Args& a) {
  const Scene scene = load_scene(a.scene);
  const OpenLoop ol(a, scene);
  const Coordinates& c = ol.plant->coordinates();
  const auto [t, y] = linearization_point(a, scene, *ol.plant);
  const ModeReport rep = mode_report(*ol.plant, t, y);
  if (a.has("--json")) {
    std::fputs(json_text(modes_json(scene.system, rep, c)).c_str(), stdout);
    return 0;
  }
  constexpr double kTwoPi = 6.283185307179586477;
  std::printf("%4s  %15s  %13s  %12s  %10s  %12s  %4s  %7s  %-18s  %s\n", "mode", "omega (rad/s)", "f (Hz)",
              "period (s)", "zeta", "Re (1/s)", "root", "growth", "is",
              "dominant coordinates (share of the eigenvector, largest = 1)");
  for (std::size_t k = 0; k < rep.modes.size(); ++k) {
    const NaturalMode& mode = rep.modes[k];
    if (mode.oscillatory) {
      std::printf("%4zu  %15.10g  %13.6g  %12.6g  ", k + 1, mode.omega, mode.omega / kTwoPi, kTwoPi / mode.omega);
    } else {
      std::printf("%4zu  %15.10g  %13s  %12s  ", k + 1, 0.0, "-", "-");
    }
    std::printf("%10.3g  %12.6g  %4s  %7s  %-18s  ", mode.zeta, mode.sigma, root_kind(mode, rep),
                mode.unstable ? "GROWING" : "-", mode_label(mode, c, scene.system).c_str());
    for (std::size_t i = 0; i < mode.dominant.size(); ++i) {
      const auto& [name, share] = mode.dominant[i];
      std::printf("%s%s %s (%.2f)", i ? ", " : "", name.c_str(), coordinate_role(c, name), share);
    }
    std::printf("\n");
  }
  std::printf("%s\n",
              equilibrium_line(rep, a.has("--at") ? "state at t = " + help_number(t) + " s" : "initial state").c_str());
  return 0;
}

int cmd_linearize(const Args& a) {
  const std::string out = a.get("--out");
  if (out.empty()) throw UsageError("linearize needs --out DIR");
  const Scene scene = load_scene(a.scene);
  const OpenLoop ol(a, scene);   // the open-loop plant unless --closed-loop
  const auto [t, y] = linearization_point(a, scene, *ol.plant);
  const LinearModel lm = linearize(*ol.plant, t, y);
  write_linear_model(lm, out);
  std::fprintf(stderr, "%s: %zu states, %zu inputs, %zu outputs -> %s\n", scene.system.name.c_str(), lm.states.size(),
               lm.inputs.size(), lm.outputs.size(), out.c_str());
  return 0;
}

/// accel of a spatial scene: q'' of the integrated coordinates at t = 0, through the plant.
int accel_spatial(const Scene& scene) {
  const spatial::Model m = spatial::Model::build(scene.system);
  Plant plant(m);
  const std::vector<double> y = plant.initial_state();
  std::vector<double> ydot(y.size());
  plant.rhs(0, y.data(), ydot.data());
  const std::vector<double>& qdd = plant.qdd();
  for (int c : m.integrated) {
    const Coordinate& co = m.coords[c];
    const double v =
        co.kind == CoordKind::PlatformPsi && m.orbit ? qdd[c] - qdd[1] : qdd[c];   // pitch'' = psi_1'' - theta''
    const bool angle = co.kind == CoordKind::Theta || co.kind == CoordKind::PlatformPsi || co.kind == CoordKind::Roll ||
                       co.kind == CoordKind::Yaw || co.kind == CoordKind::Alpha || co.kind == CoordKind::Beta;
    std::printf("%s %.12g %s\n", co.name.c_str(), v, angle ? "rad/s^2" : "m/s^2");
  }
  return 0;
}

int cmd_accel(const Args& a) {
  const Scene scene = load_scene(a.scene);
  if (scene.system.model == ModelKind::Spatial) return accel_spatial(scene);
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
    // the angles' accelerations in rad/s^2, the lengths' and the modal amplitudes' (m) in m/s^2
    const bool angle = co.kind == CoordKind::Theta || co.kind == CoordKind::PlatformPsi ||
                       co.kind == CoordKind::Alpha || co.kind == CoordKind::UnitPsi;
    std::printf("%s %.12g %s\n", name.c_str(), v, angle ? "rad/s^2" : "m/s^2");
  }
  return 0;
}

int cmd_wp(const Args& a) {
  const std::string out = a.get("--out");
  if (out.empty()) throw UsageError("wp needs --out DIR");
  const Scene scene = load_scene(a.scene);
  WorkPrecisionOptions opt;
  if (a.has("--t-end")) opt.t_end = a.number("--t-end");
  if (a.has("--methods")) {
    opt.methods.clear();
    for (const std::string& s : split(a.get("--methods"))) opt.methods.push_back(integrator_named("--methods", s));
  }
  if (a.has("--rtols")) {
    opt.rtols.clear();
    for (const std::string& s : split(a.get("--rtols"))) opt.rtols.push_back(parse_number("--rtols", s));
  }
  if (a.has("--points")) {
    for (const std::string& s : split(a.get("--points"))) {
      const std::size_t colon = s.find(':');
      if (colon == std::string::npos) throw UsageError("--points: " + s + " is not METHOD:RTOL");
      const Method mth = integrator_named("--points", s.substr(0, colon));
      opt.points.emplace_back(mth, parse_number("--points", s.substr(colon + 1)));
      if (fixed_step_method(mth) && !(opt.points.back().second > 0)) {
        throw UsageError("--points: " + s + ": the number is " + method_name(mth) + "'s step, > 0 s");
      }
    }
  }
  if (a.has("--ref-step")) {
    opt.ref_step = a.number("--ref-step");
    if (!(opt.ref_step > 0)) throw UsageError("--ref-step must be > 0 s");
  }
  std::filesystem::create_directories(out);
  const WorkPrecisionResult r =
      work_precision({scene.system, scene.control, scene.simulation}, opt, [](const WorkPrecisionPoint& p) {
        char setting[32];
        if (fixed_step_method(p.method)) {
          std::snprintf(setting, sizeof setting, "step %.3g", p.max_step);
        } else {
          std::snprintf(setting, sizeof setting, "rtol %.0e", p.rtol);
        }
        std::fprintf(stderr,
                     "%-10s %-13s %-9s cpu %8.3f s  steps %8ld  rhs %9ld  error %.3g (end %.3g)  residual %.3g J\n",
                     p.method.c_str(), setting, p.status.c_str(), p.cpu_s, p.stats.steps, p.stats.rhs_evals, p.err_traj,
                     p.err_end, p.energy_residual);
      });
  write_work_precision(out, r);
  std::fprintf(stderr, "references rk8 at fixed steps %.3g s / %.3g s differ by %.3g (trajectory), %.3g (end) -> %s\n",
               r.reference_step, 2 * r.reference_step, r.reference_gap_traj, r.reference_gap_end, out.c_str());
  return 0;
}

volatile std::sig_atomic_t g_follow_stop = 0;   // the signal that stops flexsim view --follow
extern "C" void on_follow_signal(int sig) { g_follow_stop = sig; }

/// flexsim view --follow DIR: cli::follow_view, each way it ends said on stdout, and its exit status
int follow_view(const Args& a, int every) {
  struct sigaction sa {};
  sa.sa_handler = on_follow_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  const std::string& dir = a.scene;
  const cli::Followed f =
      cli::follow_view(dir, every, a.get("--out"), g_follow_stop, [&](const cli::View& v, double interval) {
        std::printf(
            "%s: following: %s, %ld frames to t = %.6g s of t_end = %.6g s, rewritten every %.3g s or more and "
            "reloading itself while the run goes on (Ctrl-C stops)\n",
            dir.c_str(), v.path.c_str(), v.frames, v.t_last, v.t_end, interval);
        std::fflush(stdout);
      });
  const cli::View& v = f.page;
  switch (f.end) {
    case cli::Followed::End::Ended:
      std::printf("%s: the run has ended (%s, %ld frames to t = %.6g s): %s%s%s\n", dir.c_str(), v.status.c_str(),
                  v.frames, v.t_last, v.path.c_str(), v.led_here.empty() ? "" : "; ",
                  v.led_here.empty() ? "" : (v.led_here + " leads there").c_str());
      std::fprintf(stderr, "%s\n", v.path.c_str());
      return 0;
    case cli::Followed::End::Killed:
      std::printf(
          "%s: run.json says running, but no process writes the run: it was killed; %s keeps its %ld frames to "
          "t = %.6g s and no longer reloads (continue the run with flexsim run SCENE --from %s)\n",
          dir.c_str(), f.live.c_str(), v.frames, v.t_last, dir.c_str());
      std::fprintf(stderr, "%s\n", f.live.c_str());
      return 1;
    case cli::Followed::End::Stopped:
      if (v.path.empty()) {
        std::printf("%s: following stopped by %s before the run had a whole frame: no page written\n", dir.c_str(),
                    g_follow_stop == SIGTERM ? "SIGTERM" : "SIGINT");
        return 128 + g_follow_stop;
      }
      std::printf("%s: following stopped by %s: %s keeps its %ld frames to t = %.6g s and no longer reloads\n",
                  dir.c_str(), g_follow_stop == SIGTERM ? "SIGTERM" : "SIGINT", f.live.c_str(), v.frames, v.t_last);
      std::fprintf(stderr, "%s\n", f.live.c_str());
      return 128 + g_follow_stop;
  }
  return 1;
}

int cmd_view(const Args& a) {
  int every = 1;
  if (a.has("--every")) {
    const double n = a.number("--every");
    if (!(n >= 1 && n == std::floor(n) && n <= 1e9)) throw UsageError("--every must be an integer >= 1");
    every = static_cast<int>(n);
  }
  if (a.has("--follow")) return follow_view(a, every);
  const cli::View v = cli::write_view(a.scene, every, a.get("--out"));
  if (v.partial) {   // which of the two run.json's "running" means: the run's lock (run_being_written)
    std::printf("%s: partial: run.json says running, and %s: %ld frames to t = %.6g s of t_end = %.6g s\n",
                a.scene.c_str(),
                run_being_written(a.scene)
                    ? "a process is writing it (the run is still going; flexsim view --follow follows it)"
                    : "no process writes it (the run was killed; flexsim run SCENE --from DIR continues it)",
                v.frames, v.t_last, v.t_end);
  }
  if (!v.led_here.empty())
    std::printf("%s: the page of the run while it ran, now leads to %s\n", v.led_here.c_str(), v.path.c_str());
  std::fprintf(stderr, "%s\n", v.path.c_str());
  return 0;
}

// ---- run --------------------------------------------------------------------------------------

Simulation* g_run = nullptr;   // the run SIGINT and SIGTERM stop (request_stop() is async-signal-safe)

extern "C" void on_stop_signal(int sig) {
  if (g_run) g_run->request_stop(sig);
}

void catch_stop_signals(bool on) {
  struct sigaction sa {};
  sa.sa_handler = on ? on_stop_signal : SIG_DFL;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

/// The summary of a completed run, every figure labelled with what it is and its unit.
void print_summary(const Simulation& run, const std::string& out) {
  const IntegratorStats st = run.stats();
  const IntegratorOptions& o = run.integrator_options();
  const OutputRows::EnergyRecord& e = run.output_rows().energy_record();
  std::fprintf(stderr, "%s: completed to t = %.6g s (a row every %g s) in %.3g s wall\n", run.desc().name.c_str(),
               run.t(), run.settings().output_dt, run.wall_time_s());
  if (fixed_step_method(o.method)) {
    std::fprintf(stderr,
                 "  integrator %s, fixed step of at most %.3g s: %ld steps, %ld right-hand sides, %ld Jacobians\n",
                 method_name(o.method), o.max_step, st.steps, st.rhs_evals, st.jac_evals);
    if (st.local_error_in >= 0) {
      std::fprintf(
          stderr, "  local error estimate of a step: at most %.3g of the state's size (%s, t = %.6g s; bound %.3g)\n",
          st.local_error, run.plant().state_name(st.local_error_in).c_str(), st.local_error_t, o.max_local_error);
    }
  } else {
    std::fprintf(stderr, "  integrator %s, rtol %.3g: %ld steps, %ld right-hand sides, %ld Jacobians\n",
                 method_name(o.method), o.rtol, st.steps, st.rhs_evals, st.jac_evals);
  }
  const double ref = e.reference();
  std::fprintf(stderr, "  energy: E_ref = %s = %.6g J; max |E - E0 - W| = %.3g J = %.3g %% of E_ref",
               e.reference_name(), ref, e.max_abs_residual, ref > 0 ? 100 * e.max_abs_residual / ref : 0.0);
  // (E - E0)/E_ref is the paper's measure when E_ref is |E0|; otherwise it is the energy put in
  if (std::string(e.reference_name()) == "|E0|") {
    std::fprintf(stderr, "; max |E - E0| / |E0| = %.3g %%", e.max_abs_var_pct);
  }
  std::fputc('\n', stderr);
  if (const RunSummary* f = run.summary(); f && !f->line().empty()) std::fprintf(stderr, "  %s\n", f->line().c_str());
  std::string files;
  for (const std::string& f : run_folder_files(run)) files += (files.empty() ? "" : ", ") + f;
  std::fprintf(stderr, "  -> %s (%s)\n", out.c_str(), files.c_str());
}

/// What `flexsim run` is asked to do: the scene, the state to continue and the settings with the
/// command line's options applied.
struct RunRequest {
  Scene scene;
  std::string from, out;
  std::optional<PreviousRun> previous;
  SimulationSettings sim;
  StateForm form = StateForm::Encke;
  OutputSettings output;
  double checkpoint_every = 0;   ///< 0: at the end
};

/// The outputs: the scene's `output:` with --geometry-points, --frame and --full.
OutputSettings output_options(const Args& a, OutputSettings output) {
  if (a.has("--geometry-points")) {
    const double k = a.number("--geometry-points");
    if (!(k == 0 || (k >= 2 && k <= 1000 && k == std::floor(k)))) {
      throw UsageError("--geometry-points must be 0 (none) or an integer in 2..1000");
    }
    output.geometry_points = static_cast<int>(k);
  }
  if (a.has("--frame") && !frame_from_name(a.get("--frame"), &output.frame))
    throw UsageError("--frame is lvlh or inertial");
  if (a.has("--full")) output.full = true;
  return output;
}

/// Every check before anything is written: the scene, the state to continue, the options.
RunRequest run_request(const Args& a) {
  RunRequest r;
  r.scene = load_scene(a.scene);
  r.from = a.get("--from");
  r.out = a.get("--out", r.from);
  if (r.out.empty()) throw UsageError("run needs --out DIR (or --from DIR)");
  r.sim = r.scene.simulation;
  if (!r.from.empty()) {
    r.previous = read_previous_run(r.from);
    const RunState& state = r.previous->state;
    r.sim = continued_settings(r.sim, state);
    if (state.t_end > 0) r.sim.t_end = state.t_end;   // the run's own end (older states: the scene's)
    r.form = state.state_form == "absolute" ? StateForm::Absolute : StateForm::Encke;
  }
  apply_run_options(a, &r.sim);
  if (a.has("--state")) {
    const std::string f = a.get("--state");
    if (f != "encke" && f != "absolute") throw UsageError("--state is encke or absolute");
    r.form = f == "absolute" ? StateForm::Absolute : StateForm::Encke;
  }
  r.output = output_options(a, r.scene.output);
  r.checkpoint_every = a.has("--checkpoint-every") ? a.number("--checkpoint-every") : 0;
  if (a.has("--checkpoint-every") && !(r.checkpoint_every > 0)) throw UsageError("--checkpoint-every must be > 0");
  return r;
}

/// What a run that did not complete leaves in its folder, and how to continue it.
std::string what_is_kept(const Simulation& run, const RunFolder& folder, RunStatus status, const std::string& scene,
                         const std::string& out) {
  if (!folder.write_error().empty()) {
    return "the whole rows written in timeseries.csv.partial, the state of the last checkpoint in state.txt and "
           "run.json (status failed) in " +
           out + "; continue with: flexsim run " + scene + " --from " + out;
  }
  char t[128];
  std::snprintf(t, sizeof t, "rows to t = %.17g s, the state at t = %.17g s", run.t_reached(), run.t());
  return t + std::string(" and run.json (status ") + status_name(status) + ") in " + out;
}

int cmd_run(const Args& a) {
  const RunRequest q = run_request(a);
  Simulation run(q.scene.system, q.scene.control, q.sim, q.form);
  run.configure_outputs(q.output);
  if (q.previous) {
    try {
      run.resume(q.previous->state);
    } catch (const std::invalid_argument& e) {
      throw FolderError("--from " + q.from + ": " + e.what());
    }
  }
  if (a.has("--error-estimate")) estimate_error(run);
  if (q.previous) check_geometry_continues(run, *q.previous);   // before anything is written
  RunFolder folder(q.out, run.columns(), a.has("--force"), q.previous ? &*q.previous : nullptr);

  const RunSource source{q.scene.path, q.scene.text, q.from};
  Progress progress(q.sim.t_end);
  g_run = &run;
  catch_stop_signals(true);
  const RunStatus status = run_in_folder(run, folder, source, q.checkpoint_every,
                                         [&](const std::vector<double>& row) { progress.update(row[0]); });
  catch_stop_signals(false);
  g_run = nullptr;
  if (status != RunStatus::Completed) progress.end();
  // one line a triggered validity check (saturation among them) and the error estimate
  for (const Warning& w : run.warnings())
    std::fprintf(stderr, "flexsim: warning: %s\n", w.message(run.t_reached()).c_str());
  if (const RowObserver* e = run.observer()) std::fprintf(stderr, "flexsim: %s\n", e->message().c_str());
  const std::string& out = q.out;
  const std::string kept = what_is_kept(run, folder, status, a.scene, out);
  switch (status) {
    case RunStatus::Completed:
      print_summary(run, out);
      return 0;
    case RunStatus::Interrupted: {
      std::fprintf(stderr,
                   "flexsim: %s: interrupted by %s at t = %.6g s; %s; continue with: flexsim run %s --from %s\n",
                   a.scene.c_str(), run.interrupted_by().c_str(), run.t(), kept.c_str(), a.scene.c_str(), out.c_str());
      const std::string& by = run.interrupted_by();
      return by == "SIGTERM" ? 128 + SIGTERM : 128 + SIGINT;
    }
    case RunStatus::Refused:
      std::fprintf(stderr, "flexsim: %s: %s; %s\n", a.scene.c_str(), run.failure().c_str(), kept.c_str());
      return 3;
    default:
      std::fprintf(stderr, "flexsim: %s: %s; %s\n", a.scene.c_str(), run.failure().c_str(), kept.c_str());
      return 1;
  }
}

/// `flexsim sweep ...` is the Python module's (a study drives Dask), and so is `flexsim animate ...`
/// (matplotlib): replaces this process by `/usr/bin/python3 -m flexsim sweep|animate ...` with the package next to this executable
/// (build/python) or, installed, the one at FLEXSIM_PYTHONDIR_FROM_BIN from it (cmake/install.cmake) first on
/// PYTHONPATH, so its exit status and signals are the sweep's own.
/// argv[0] is the full path: Python takes sys.executable from it, and Dask starts its worker
/// processes with sys.executable.
int exec_python(int argc, char** argv) {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  std::string path = (exe.parent_path() / "python").string() + ":" +
                     (exe.parent_path() / FLEXSIM_PYTHONDIR_FROM_BIN).lexically_normal().string();
  if (const char* old = std::getenv("PYTHONPATH"); old != nullptr && *old != '\0') path += std::string(":") + old;
  setenv("PYTHONPATH", path.c_str(), 1);
  std::vector<char*> args = {const_cast<char*>("/usr/bin/python3"), const_cast<char*>("-m"),
                             const_cast<char*>("flexsim")};
  for (int i = 1; i < argc; ++i) args.push_back(argv[i]);
  args.push_back(nullptr);
  execv("/usr/bin/python3", args.data());
  std::fprintf(stderr, "flexsim %s: cannot run /usr/bin/python3: %s\n", argv[1], std::strerror(errno));
  return 1;
}

/// The cache of the kernels built on demand (flexsim/kernel_provider.hpp): its entries, the kernels
/// of a scene built ahead of its runs (as a run would: Model::build asks for them), or none.
int cmd_kernels(const Args& a) {
  if (a.scene == "build") {
    if (a.operand.empty()) throw UsageError("kernels build needs a scene file");
    const Scene scene = load_scene(a.operand);   // builds the model, and so the kernels it lacks
    for (const Body& b : Model::build(scene.system).bodies) {
      const generated::BodyKernel& k = *b.kernel;
      const bool committed = generated::find_body_kernel(k.kind, k.s, k.r, k.telescopic, k.flex_joint) == &k;
      std::printf("%s: %s\n", k.name, committed ? "in the catalogue" : "built on demand (cached)");
    }
    return 0;
  }
  if (!a.operand.empty()) throw UsageError("unexpected argument " + a.operand);
  if (a.scene == "list") {
    const std::vector<kernels::CacheEntry> entries = kernels::cache_entries();
    const kernels::KernelPaths paths = kernels::kernel_paths();
    std::printf("generator %s, kernels' header in %s\n", paths.codegen.c_str(), paths.include.c_str());
    std::printf("%s: %zu entries\n", paths.cache.c_str(), entries.size());
    for (const kernels::CacheEntry& e : entries) {
      std::printf("  %-22s %8.1f MB  %s  %s\n", e.set.c_str(), e.bytes / 1e6, e.valid ? "valid" : e.problem.c_str(),
                  e.folder.c_str());
    }
    return 0;
  }
  if (a.scene == "clear") {
    const int n = kernels::clear_cache();
    std::printf("%s: %d entries removed\n", kernels::kernel_paths().cache.c_str(), n);
    return 0;
  }
  throw UsageError("unknown action " + a.scene + " for kernels (list, build SCENE or clear)");
}

}   // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && (std::strcmp(argv[1], "sweep") == 0 || std::strcmp(argv[1], "animate") == 0)) {
    return exec_python(argc, argv);
  }
  std::string scene;
  try {
    if (argc >= 2 &&
        (std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0 || std::strcmp(argv[1], "help") == 0)) {
      if (argc >= 3) {
        for (const CommandSpec& c : commands()) {
          if (argv[2] == std::string(c.name)) return std::fputs(("usage:\n" + command_help(c)).c_str(), stdout), 0;
        }
      }
      std::fputs(usage().c_str(), stdout);
      return 0;
    }
    const Args a = parse_args(argc, argv);
    if (a.help) {
      std::fputs(("usage:\n" + command_help(*a.command)).c_str(), stdout);
      return 0;
    }
    scene = a.scene;
    return a.command->run(a);
  } catch (const UsageError& e) {   // one line: the reason and where the help is (the usage only with --help)
    std::string help = "flexsim --help";
    for (const CommandSpec& c : commands()) {
      if (argc >= 2 && argv[1] == std::string(c.name)) help = "flexsim " + std::string(c.name) + " --help";
    }
    std::fprintf(stderr, "flexsim: %s (%s: the usage)\n", e.what(), help.c_str());
    return 2;
  } catch (const SceneError& e) {
    std::fprintf(stderr, "flexsim: %s\n", e.what());
    return 2;
  } catch (const ModelError& e) {
    std::fprintf(stderr, "flexsim: %s\n", e.what());
    return 2;
  } catch (const ControlError& e) {
    std::fprintf(stderr, "flexsim: %s: %s: %s\n", scene.c_str(), e.key.c_str(), e.what());
    return 2;
  } catch (const cli::ViewError& e) {
    std::fprintf(stderr, "flexsim: %s\n", e.what());
    return 2;
  } catch (const FolderError& e) {   // before the run: nothing written; during it: an I/O failure
    std::fprintf(stderr, "flexsim: %s\n", e.what());
    return g_run ? 1 : 2;
  } catch (const std::filesystem::filesystem_error& e) {   // wp's folder, before anything is written
    std::fprintf(stderr, "flexsim: output folder %s: %s\n", e.path1().string().c_str(), e.code().message().c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "flexsim: error: %s\n", e.what());
    return 1;
  }
}
