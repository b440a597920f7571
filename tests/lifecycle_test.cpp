// How a run ends, continues and explains itself (run.hpp's lifecycle, issue 13): the state
// file reads back bit for bit, a run split in two gives one run's rows, and the real
// `flexsim run` process, sent real signals, leaves whole rows, run.json and its state.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "flexsim/run_folder.hpp"
#include "flexsim/scene.hpp"

namespace {

namespace fs = std::filesystem;
using namespace flexsim;
using Rows = std::vector<std::vector<double>>;
using Json = nlohmann::ordered_json;

const std::string kBin = FLEXSIM_BINARY;
const std::string kSrc = FLEXSIM_SOURCE_DIR;

std::string scene_path(const std::string& name) { return kSrc + "/scenes/" + name; }

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("flexsim_lifecycle_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

// ---- the library: state file and restarts ----------------------------------------------------

Scene scene(const char* file, double t_end, const char* integrator) {
  Scene s = load_scene(scene_path(file));
  s.simulation.t_end = t_end;
  s.simulation.integrator = integrator;
  return s;
}

TEST(RunState, StateFileReadsBackBitForBit) {
  const Scene s = scene("fig8.yaml", 2, "bdf");
  Simulation run(s.system, s.control, s.simulation);
  run.advance(1.234);   // between output times
  const RunState a = run.run_state();
  const RunState b = parse_state(state_text(a), "state.txt");
  ASSERT_EQ(a.y.size(), b.y.size());
  for (std::size_t i = 0; i < a.y.size(); ++i) EXPECT_EQ(a.y[i], b.y[i]) << a.names[i];
  EXPECT_EQ(a.names, b.names);
  EXPECT_EQ(a.t, b.t);
  EXPECT_EQ(a.rows, b.rows);
  EXPECT_EQ(a.energy.E0, b.energy.E0);
  EXPECT_EQ(a.energy.E0_rel, b.energy.E0_rel);
  EXPECT_EQ(a.energy.max_abs_W, b.energy.max_abs_W);
  EXPECT_EQ(a.saturated_rows, b.saturated_rows);
  EXPECT_EQ(a.stats.steps, b.stats.steps);
  EXPECT_EQ(state_text(b), state_text(a));
  EXPECT_THROW(parse_state("not a state\n", "x"), std::invalid_argument);
  EXPECT_THROW(parse_state(state_text(a) + "bogus 1\n", "x"), std::invalid_argument);
}

// Every member of RunState through state.txt and back: state_file.cpp's one table of keys both
// writes and reads each (a key dropped from the table, or read into another member, fails here).
TEST(RunState, EveryMemberThroughTheKeyTable) {
  RunState a;
  a.scene_name = "a scene", a.system_digest = "0123456789abcdef", a.state_form = "absolute";
  a.integrator = "exp-adams";
  a.rtol = 1.5e-7, a.atol_factor = 2.5e-3, a.max_step = 0.0125, a.max_local_error = 3.5e-4;
  a.output_dt = 0.1 + 0.2, a.t_end = 123.25, a.t = 45.678901234567891, a.rows = 457, a.t_reached = 45.6;
  a.names = {"r", "theta dot", "W"}, a.y = {7e6, -1.0 / 3, 2.5e-300};
  a.energy.have_E0 = true;
  a.energy.E0 = -1.25e9, a.energy.E0_rel = 3.75, a.energy.max_abs_W = 11, a.energy.max_abs_dE = 13;
  a.energy.max_abs_var_pct = 1.7e-5, a.energy.max_abs_residual = 1.9e-4;
  a.saturated_rows = {3, 0}, a.first_saturation_t = {1.5, NAN};
  IntegratorStats& st = a.stats;
  st.steps = 101, st.rhs_evals = 202, st.jac_evals = 303, st.lin_iters = 404, st.err_test_fails = 505;
  st.nonlin_fails = 606, st.local_error = 7.5e-3, st.local_error_t = 8.25, st.local_error_in = 1;
  a.wall_time_s = 9.875;
  a.validity = {"contact 1 2 3", "stiffening 4"};
  const RunState b = parse_state(state_text(a), "state.txt");
  EXPECT_EQ(b.scene_name, a.scene_name);
  EXPECT_EQ(b.system_digest, a.system_digest);
  EXPECT_EQ(b.state_form, a.state_form);
  EXPECT_EQ(b.integrator, a.integrator);
  EXPECT_EQ(b.rtol, a.rtol);
  EXPECT_EQ(b.atol_factor, a.atol_factor);
  EXPECT_EQ(b.max_step, a.max_step);
  EXPECT_EQ(b.max_local_error, a.max_local_error);
  EXPECT_EQ(b.output_dt, a.output_dt);
  EXPECT_EQ(b.t_end, a.t_end);
  EXPECT_EQ(b.t, a.t);
  EXPECT_EQ(b.rows, a.rows);
  EXPECT_EQ(b.t_reached, a.t_reached);
  EXPECT_EQ(b.names, a.names);
  EXPECT_EQ(b.y, a.y);
  EXPECT_TRUE(b.energy.have_E0);
  EXPECT_EQ(b.energy.E0, a.energy.E0);
  EXPECT_EQ(b.energy.E0_rel, a.energy.E0_rel);
  EXPECT_EQ(b.energy.max_abs_W, a.energy.max_abs_W);
  EXPECT_EQ(b.energy.max_abs_dE, a.energy.max_abs_dE);
  EXPECT_EQ(b.energy.max_abs_var_pct, a.energy.max_abs_var_pct);
  EXPECT_EQ(b.energy.max_abs_residual, a.energy.max_abs_residual);
  EXPECT_EQ(b.saturated_rows, a.saturated_rows);
  ASSERT_EQ(b.first_saturation_t.size(), 2u);
  EXPECT_EQ(b.first_saturation_t[0], 1.5);
  EXPECT_TRUE(std::isnan(b.first_saturation_t[1]));
  EXPECT_EQ(b.stats.steps, st.steps);
  EXPECT_EQ(b.stats.rhs_evals, st.rhs_evals);
  EXPECT_EQ(b.stats.jac_evals, st.jac_evals);
  EXPECT_EQ(b.stats.lin_iters, st.lin_iters);
  EXPECT_EQ(b.stats.err_test_fails, st.err_test_fails);
  EXPECT_EQ(b.stats.nonlin_fails, st.nonlin_fails);
  EXPECT_EQ(b.stats.local_error, st.local_error);
  EXPECT_EQ(b.stats.local_error_t, st.local_error_t);
  EXPECT_EQ(b.stats.local_error_in, st.local_error_in);
  EXPECT_EQ(b.wall_time_s, a.wall_time_s);
  EXPECT_EQ(b.validity, a.validity);
  // each key of the table is written (one line a value), in the table's order
  std::vector<std::string> written;
  std::istringstream lines(state_text(a));
  for (std::string line; std::getline(lines, line);) {
    const std::string key = line.substr(0, line.find(' '));
    if (line[0] != '#' && line.rfind("flexsim-state", 0) != 0 && (written.empty() || written.back() != key)) {
      written.push_back(key);
    }
  }
  EXPECT_EQ(written, state_keys());
}

// A state without a required key, or with a value that does not read, is refused naming the
// file, the line and the key.
TEST(RunState, AMissingKeyOrABadValueIsNamed) {
  RunState a;
  a.state_form = "encke", a.t = 1, a.rows = 2, a.names = {"W"}, a.y = {0};
  const std::string text = state_text(a);
  const auto refusal = [](const std::string& t) {
    try {
      parse_state(t, "dir/state.txt");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  std::string no_t = text;
  no_t.erase(no_t.find("\nt 1\n") + 1, 4);
  const int lines = static_cast<int>(std::count(no_t.begin(), no_t.end(), '\n'));
  EXPECT_EQ(refusal(no_t), "dir/state.txt:" + std::to_string(lines) + ": t: missing: the state is incomplete");
  std::string bad_rows = text;
  bad_rows.replace(bad_rows.find("\nrows 2\n"), 8, "\nrows 2x\n");
  const int at = static_cast<int>(std::count(bad_rows.begin(), bad_rows.begin() + bad_rows.find("rows 2x"), '\n')) + 1;
  EXPECT_EQ(refusal(bad_rows), "dir/state.txt:" + std::to_string(at) + ": rows: not an integer: '2x'");
  EXPECT_EQ(refusal(text + "bogus 1\n"), "dir/state.txt:" + std::to_string(lines + 2) + ": bogus: unknown key");
}

// fig8: a controller (its columns, counters and work W run on), an implicit (CVODE,
// interpolating) and an explicit (ARKODE) method.
class SplitRun : public ::testing::TestWithParam<const char*> {};

TEST_P(SplitRun, TwoHalvesGiveTheRowsOfOneRun) {
  const double t_split = 3, t_end = 6;
  const Scene s = scene("fig8.yaml", t_end, GetParam());
  Simulation whole(s.system, s.control, s.simulation);
  ASSERT_EQ(whole.advance(t_split), RunStatus::Running);
  const std::vector<double> y_split = whole.y();
  ASSERT_EQ(whole.run_to_end(), RunStatus::Completed);

  // the first half as a run of its own, to t_end = t_split
  Scene first = s;
  first.simulation.t_end = t_split;
  Simulation a(first.system, first.control, first.simulation);
  ASSERT_EQ(a.run_to_end(), RunStatus::Completed);
  const RunState state = parse_state(state_text(a.run_state()), "state.txt");
  // exactly the single run's state at the split: the steps depend on the output times only
  ASSERT_EQ(state.y.size(), y_split.size());
  for (std::size_t i = 0; i < y_split.size(); ++i) EXPECT_EQ(state.y[i], y_split[i]) << state.names[i];

  Simulation b(s.system, s.control, continued_settings(s.simulation, state));
  b.resume(state);
  EXPECT_EQ(b.y(), state.y);
  ASSERT_EQ(b.run_to_end(), RunStatus::Completed);
  Rows rows = a.rows();
  rows.insert(rows.end(), b.rows().begin(), b.rows().end());
  const Rows& ref = whole.rows();
  ASSERT_EQ(rows.size(), ref.size());
  // The restart re-initializes the integrator (order 1, a new step sequence): each run is
  // within its global error of the exact solution, the local tolerance rtol |y| + atol summed
  // over the steps.  Measured: bdf 40 rtol, dopri5 0.21 rtol of the column's scale; bounds
  // about ten times those, 500 and 2 rtol.
  const double rtol = s.simulation.rtol, bound = (std::string(GetParam()) == "bdf" ? 500 : 2) * rtol;
  // energy_residual is itself an error (round-off and truncation, ~1e-9 of E): checked below
  // as a whole, not against its own scale.
  double worst = 0;
  for (std::size_t c = 0; c < ref[0].size(); ++c) {
    if (whole.columns()[c] == "energy_residual") continue;
    double scale = 0;
    for (const auto& r : ref) scale = std::max(scale, std::fabs(r[c]));
    for (std::size_t i = 0; i < ref.size(); ++i) {
      const double d = std::fabs(rows[i][c] - ref[i][c]) / std::max(scale, 1e-300);
      if (i < a.rows().size()) ASSERT_EQ(rows[i][c], ref[i][c]);   // the first half: the same steps
      EXPECT_LE(d, bound) << whole.columns()[c] << " at t = " << ref[i][0];
      worst = std::max(worst, d);
    }
  }
  std::printf("%s, split at %g s: largest difference %.3g of the column's scale (rtol %.0e)\n", GetParam(), t_split,
              worst, rtol);
  EXPECT_GT(worst, 0);   // the restart does change the steps
  // the energy balance continues across the split (E0 and W carried over): the residual of the
  // split run stays that of one run (measured: 2.2 times it for bdf, whose restart takes
  // ~100 more steps; bound 5), where a lost E0 or W would add
  // E(t_split) - E0 or W(t_split) (~1e3 J here)
  double res_split = 0, res_whole = 0;
  const int cres = static_cast<int>(std::find(whole.columns().begin(), whole.columns().end(), "energy_residual") -
                                    whole.columns().begin());
  for (std::size_t i = 0; i < ref.size(); ++i) {
    res_split = std::max(res_split, std::fabs(rows[i][cres]));
    res_whole = std::max(res_whole, std::fabs(ref[i][cres]));
  }
  std::printf("  max |E - E0 - W|: %.3g J split, %.3g J in one run; W(t_split) = %.3g J\n", res_split, res_whole,
              state.y.back());
  EXPECT_LE(res_split, 5 * res_whole);
  EXPECT_GT(b.stats().steps, a.stats().steps);   // the counts continue
}

INSTANTIATE_TEST_SUITE_P(Methods, SplitRun, ::testing::Values("bdf", "dopri5"));

// A signal that arrives between two advance() calls (flexsim run writing a checkpoint) stops
// the next one at its first step boundary.
TEST(RunSession, AStopRequestedBetweenAdvanceCallsIsNotLost) {
  const Scene s = scene("cantilever.yaml", 1, "bdf");
  Simulation run(s.system, s.control, s.simulation);
  ASSERT_EQ(run.advance(0.5), RunStatus::Running);
  run.request_stop(SIGTERM);
  const long steps = run.stats().steps;
  EXPECT_EQ(run.advance(1), RunStatus::Interrupted);
  EXPECT_EQ(run.interrupted_by(), "SIGTERM");
  EXPECT_EQ(run.stats().steps, steps);   // at the first step boundary: no step taken
  EXPECT_EQ(run.advance(1), RunStatus::Completed);   // the stop consumed the request
}

// Issue 23: an exception from anything during advance() (here the row callback's, as a row's
// file write would throw) ends the run, failed, with its reason at that row; it does not escape.
TEST(RunSession, AnExceptionDuringAdvanceEndsTheRunFailedWithItsReason) {
  const Scene s = scene("cantilever.yaml", 1, "bdf");
  Simulation run(s.system, s.control, s.simulation);
  int rows = 0;
  run.on_row([&](const std::vector<double>&) {
    if (++rows == 3) throw std::runtime_error("cannot write the third row");
  });
  EXPECT_EQ(run.run_to_end(), RunStatus::Failed);
  EXPECT_NE(run.failure().find("cannot write the third row"), std::string::npos) << run.failure();
  EXPECT_EQ(rows, 3);
  EXPECT_EQ(run.advance(1), RunStatus::Failed);   // a failed run does not advance any more
  EXPECT_EQ(rows, 3);
}

TEST(RunState, ResumeRefusesAStateThatDoesNotFit) {
  const Scene s = scene("fig8.yaml", 2, "bdf");
  Simulation a(s.system, s.control, s.simulation);
  a.advance(1);
  const RunState st = a.run_state();
  {
    Simulation b(s.system, s.control, s.simulation, StateForm::Absolute);
    EXPECT_THROW(b.resume(st), std::invalid_argument);   // the state form
  }
  {
    const Scene c = scene("cantilever.yaml", 2, "bdf");
    Simulation b(c.system, c.control, c.simulation);
    EXPECT_THROW(b.resume(st), std::invalid_argument);   // another scene
  }
  {
    Scene c = s;
    c.simulation.t_end = 0.5;
    Simulation b(c.system, c.control, c.simulation);
    EXPECT_THROW(b.resume(st), std::invalid_argument);   // nothing left to run
  }
  // the same coordinates with another system or maneuver: each refused, naming the digest
  const auto refused = [&](const char* what, const std::function<void(Scene&)>& change) {
    Scene c = s;
    change(c);
    Simulation b(c.system, c.control, c.simulation);
    try {
      b.resume(st);
      ADD_FAILURE() << what << ": resumed";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("another system or maneuver"), std::string::npos)
          << what << ": " << e.what();
    }
  };
  refused("joint stiffness", [](Scene& c) { c.system.units[0].joint.stiffness *= 1.001; });
  refused("platform mass", [](Scene& c) { c.system.platform->beam.m += 1; });
  refused("initial pitch", [](Scene& c) { c.system.platform->pitch.initial += 1e-3; });
  refused("desired length", [](Scene& c) { c.control->targets.back().desired.initial += 0.1; });
  // while the simulation settings may change
  Scene c = s;
  c.simulation.t_end = 3;
  c.simulation.rtol = 1e-6;
  Simulation b(c.system, c.control, c.simulation);
  EXPECT_NO_THROW(b.resume(st));
}

// ---- the command line, as a real process ----------------------------------------------------

struct Proc {
  pid_t pid;
  fs::path err;
};

/// The executable with `args`, its stderr to `err`, its stdout to `out` (default: /dev/null);
/// `in_child` runs in the child before the executable does (a limit on it, a signal ignored).
Proc spawn(const std::vector<std::string>& args, const fs::path& err, const fs::path& out = "/dev/null",
           const std::function<void()>& in_child = {}) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (in_child) in_child();
    const int fd = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 2);
    const int o = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(o, 1);
    std::vector<char*> argv{const_cast<char*>(kBin.c_str())};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(kBin.c_str(), argv.data());
    _exit(127);
  }
  return {pid, err};
}

/// Exit status, or 1000 + the signal that killed it.
int wait_for(const Proc& p) {
  int status = 0;
  waitpid(p.pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1000 + WTERMSIG(status);
}

struct Result {
  int code;
  std::string err, out;
};

Result run_cli(const std::vector<std::string>& args) {
  const fs::path err = fs::temp_directory_path() / ("flexsim_lifecycle_err_" + std::to_string(::getpid()));
  const fs::path out = fs::temp_directory_path() / ("flexsim_lifecycle_out_" + std::to_string(::getpid()));
  const int code = wait_for(spawn(args, err, out));
  Result r{code, read_text(err), read_text(out)};
  fs::remove(err);
  fs::remove(out);
  return r;
}

/// The time of state.txt in DIR (-1 while there is none).
double state_time(const fs::path& dir) {
  std::ifstream in(dir / "state.txt");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("t ", 0) == 0) return std::stod(line.substr(2));
  }
  return -1;
}

void wait_until_state(const fs::path& dir, double t) {
  const auto start = std::chrono::steady_clock::now();
  while (state_time(dir) < t && std::chrono::steady_clock::now() - start < std::chrono::seconds(20)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

/// Every line of a CSV has the header's number of fields; returns the data rows.
std::vector<std::string> whole_rows(const fs::path& csv) {
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  const auto fields = [](const std::string& l) { return std::count(l.begin(), l.end(), ',') + 1; };
  std::vector<std::string> rows;
  for (std::string line; std::getline(in, line);) {
    EXPECT_EQ(fields(line), fields(header)) << csv << " row " << rows.size() << ": " << line;
    rows.push_back(line);
  }
  EXPECT_FALSE(header.empty()) << csv;
  return rows;
}

/// The value of `key` in a JSON object's text, as JSON text ("<none>" if absent)
std::string json_value(const std::string& json, const std::string& key) {
  const Json j = Json::parse(json);
  return j.contains(key) ? j[key].dump() : "<none>";
}

class Interrupt : public ::testing::TestWithParam<int> {};

TEST_P(Interrupt, SignalStopsAtAStepBoundaryWithWholeRowsRunJsonAndState) {
  const int sig = GetParam();
  const fs::path out = fresh_dir("sig" + std::to_string(sig));
  const fs::path err = out.string() + ".err";
  const Proc p = spawn({"run", scene_path("case1.yaml"), "--out", out.string(), "--t-end", "5000"}, err);
  wait_until_state(out, 0);   // the run has started (its first state is written)
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  kill(p.pid, sig);
  EXPECT_EQ(wait_for(p), sig == SIGINT ? 130 : 143);
  const std::string msg = read_text(err);
  EXPECT_NE(msg.find(sig == SIGINT ? "interrupted by SIGINT" : "interrupted by SIGTERM"), std::string::npos) << msg;
  EXPECT_NE(msg.find("--from " + out.string()), std::string::npos) << msg;
  EXPECT_EQ(std::count(msg.begin(), msg.end(), '\n'), 1) << msg;   // one line
  const std::string json = read_text(out / "run.json");
  EXPECT_EQ(json_value(json, "status"), "\"interrupted\"");
  EXPECT_EQ(json_value(json, "interrupted_by"), sig == SIGINT ? "\"SIGINT\"" : "\"SIGTERM\"");
  EXPECT_FALSE(fs::exists(out / "timeseries.csv.partial"));
  const std::vector<std::string> rows = whole_rows(out / "timeseries.csv");
  ASSERT_GT(rows.size(), 2u);
  const double t_last = std::stod(rows.back()), t_state = state_time(out);
  EXPECT_EQ(std::stod(json_value(json, "t_reached")), t_last);
  EXPECT_GE(t_state, t_last);   // the step boundary it stopped at, past the last output time
  EXPECT_LT(t_state, t_last + 2 + 1e-9);   // before the next one (output_dt 2 s)
  EXPECT_LT(t_last, 5000);
  fs::remove_all(out);
  fs::remove(err);
}

INSTANTIATE_TEST_SUITE_P(Signals, Interrupt, ::testing::Values(SIGINT, SIGTERM));

// SIGKILL cannot be caught: what is left is timeseries.csv.partial in whole rows, and run.json
// ("running") and state.txt of the last checkpoint, from which --from continues the run.
TEST(Lifecycle, KilledRunResumesFromItsLastCheckpoint) {
  const fs::path out = fresh_dir("kill"), ref = fresh_dir("kill_ref");
  const std::string t_end = "400";
  const Proc p =
      spawn({"run", scene_path("case1.yaml"), "--out", out.string(), "--t-end", t_end, "--checkpoint-every", "20"},
            out.string() + ".err");
  wait_until_state(out, 100);
  kill(p.pid, SIGKILL);
  EXPECT_EQ(wait_for(p), 1000 + SIGKILL);
  const double t_cp = state_time(out);
  ASSERT_GE(t_cp, 100);
  EXPECT_EQ(std::fmod(t_cp, 20), 0);   // a checkpoint at a multiple of 20 s
  EXPECT_EQ(json_value(read_text(out / "run.json"), "status"), "\"running\"");
  ASSERT_TRUE(fs::exists(out / "timeseries.csv.partial"));
  EXPECT_GE(std::stod(whole_rows(out / "timeseries.csv.partial").back()), t_cp);

  const Result r = run_cli({"run", scene_path("case1.yaml"), "--from", out.string(), "--t-end", t_end});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string json = read_text(out / "run.json");
  EXPECT_EQ(json_value(json, "status"), "\"completed\"");
  EXPECT_EQ(Json::parse(json)["resumed_from"]["folder"], out.string());
  EXPECT_GT(Json::parse(json)["resumed_from"]["t"], 0);
  const std::vector<std::string> rows = whole_rows(out / "timeseries.csv");
  ASSERT_EQ(run_cli({"run", scene_path("case1.yaml"), "--out", ref.string(), "--t-end", t_end}).code, 0);
  const std::vector<std::string> ref_rows = whole_rows(ref / "timeseries.csv");
  ASSERT_EQ(rows.size(), ref_rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {   // rows up to the checkpoint: the text of one run
    if (std::stod(ref_rows[i]) <= t_cp) EXPECT_EQ(rows[i], ref_rows[i]) << i;
  }
  EXPECT_EQ(rows.back().substr(0, 4), "400,");
  fs::remove_all(out);
  fs::remove_all(ref);
  fs::remove(out.string() + ".err");
}

// flexsim view on a killed run (docs/outputs.md): its whole frames so far, in DIR.view.html beside
// the folder (nothing written into it), with the refusals of a finished run's files for the
// partial ones: another scene, another system digest, other times.  tests/viewer_test.py draws it.
TEST(Lifecycle, AKilledRunIsViewedSoFarAndItsPartialFilesAreCheckedAsAFinishedRunsAre) {
  const fs::path out = fresh_dir("killview"), page = out.string() + ".view.html";
  const Proc p =
      spawn({"run", scene_path("case1.yaml"), "--out", out.string(), "--t-end", "100000", "--checkpoint-every", "100"},
            out.string() + ".err");
  wait_until_state(out, 200);
  kill(p.pid, SIGKILL);
  EXPECT_EQ(wait_for(p), 1000 + SIGKILL);
  ASSERT_EQ(json_value(read_text(out / "run.json"), "status"), "\"running\"");
  const Result r = run_cli({"view", out.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(
      r.out.find(out.string() + ": partial: run.json says running, and no process writes it (the run was killed;"),
      std::string::npos)
      << r.out;
  EXPECT_EQ(r.err, page.string() + "\n");
  EXPECT_FALSE(fs::exists(out / "view.html"));
  // as many frames as geometry.bin.partial has whole frames and timeseries.csv.partial rows
  const std::string head = read_text(out / "geometry.json"), html = read_text(page);
  const long frame_bytes = std::stol(json_value(head, "frame_bytes"));
  const long frames = std::min(static_cast<long>(fs::file_size(out / "geometry.bin.partial")) / frame_bytes,
                               static_cast<long>(whole_rows(out / "timeseries.csv.partial").size()));
  EXPECT_GE(frames, 101);
  EXPECT_NE(html.find("\"partial\": true"), std::string::npos);
  EXPECT_NE(html.find("\"frames\": " + std::to_string(frames) + ","), std::string::npos);
  // the partial files of two runs are refused as the finished ones are
  const Json head_json = Json::parse(head);
  const auto refused = [&](const char* key, const Json& value, const std::string& why) {
    Json edited = head_json;
    ASSERT_TRUE(edited.contains(key)) << key;
    edited[key] = value;
    std::ofstream(out / "geometry.json") << edited.dump(2);
    const Result v = run_cli({"view", out.string()});
    EXPECT_EQ(v.code, 2) << key;
    EXPECT_NE(v.err.find(why), std::string::npos) << v.err;
    EXPECT_NE(v.err.find("not of the run beside it"), std::string::npos) << v.err;
  };
  fs::remove(page);
  ASSERT_EQ(head_json["scene_name"], "case1");
  refused("scene_name", "case2", "scene case2, run.json's case1");
  refused("system_digest", "zzzz" + head_json["system_digest"].get<std::string>().substr(4), "system digest zzzz");
  Json times = head_json["times"];
  ASSERT_EQ(times[1], 2);
  times[1] = 2.5;
  refused("times", times, "frame 1 at t = 2.5 s, row 1 of " + (out / "timeseries.csv.partial").string());
  EXPECT_FALSE(fs::exists(page));
  fs::remove_all(out);
  fs::remove(out.string() + ".err");
}

// A run in progress writes its rows and frames at least every second (not only every 64 KiB), and
// flexsim view draws them while it runs; run_being_written() says it is, and not once it is killed.  Case 1 with a row every 20 s: 11 rows a second on this
// machine under load (28 rows after 2.5 s), 64 KiB (225 rows) only after 10-20 s.
TEST(Lifecycle, ARunInProgressIsViewedWithItsRowsOfTheLastSecond) {
  std::string text = read_text(scene_path("case1.yaml"));
  const std::string dt = "output_dt: 2,";
  ASSERT_NE(text.find(dt), std::string::npos);
  text.replace(text.find(dt), dt.size(), "output_dt: 20,");
  const fs::path dir = fresh_dir("live"), out = dir / "out";
  fs::create_directories(dir);
  std::ofstream(dir / "slow_rows.yaml") << text;
  const Proc p =
      spawn({"run", (dir / "slow_rows.yaml").string(), "--out", out.string(), "--t-end", "1e6"}, dir / "run.err");
  wait_until_state(out, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  const Result r = run_cli({"view", out.string()});
  const std::size_t rows = whole_rows(out / "timeseries.csv.partial").size();
  EXPECT_EQ(waitpid(p.pid, nullptr, WNOHANG), 0);   // still running
  EXPECT_TRUE(run_being_written(out.string()));   // its lock on timeseries.csv.partial (view --follow)
  kill(p.pid, SIGKILL);
  EXPECT_EQ(wait_for(p), 1000 + SIGKILL);
  EXPECT_FALSE(run_being_written(out.string()));   // let go by the system: a killed run
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find(": partial: run.json says running, and a process is writing it (the run is still going;"),
            std::string::npos)
      << r.out;
  EXPECT_GT(rows, 1u);   // the first row is written at the start, the others by the second
  EXPECT_LT(rows, 225u);   // before the first 64 KiB
  const std::size_t at = r.out.find("frames to t = ");
  ASSERT_NE(at, std::string::npos) << r.out;
  const long frames = std::stol(r.out.substr(r.out.rfind(' ', at - 2) + 1));
  EXPECT_GT(frames, 1) << r.out;
  EXPECT_LE(static_cast<std::size_t>(frames), rows) << r.out;
  std::printf("a run viewed after 2.5 s: %zu rows, %ld frames drawn\n", rows, frames);
  fs::remove_all(dir);   // the page too: dir/out.view.html
}

// case 1 with a free length: the deployable segment is thrown to its end stop within 25 s and
// the integrator gives up (cli_test.cpp checks the diagnostic)
TEST(Lifecycle, AFailedRunLeavesWholeRowsItsStateAndRunJson) {
  std::string text = read_text(scene_path("case1.yaml"));
  const std::string locked = "length: {initial: 10, mode: locked}";
  ASSERT_NE(text.find(locked), std::string::npos);
  text.replace(text.find(locked), locked.size(), "length: {initial: 10, mode: free}");
  const fs::path dir = fresh_dir("failed"), out = dir / "out";
  fs::create_directories(dir);
  std::ofstream(dir / "free.yaml") << text;
  const Result r = run_cli({"run", (dir / "free.yaml").string(), "--out", out.string(), "--t-end", "100"});
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("(status failed) in " + out.string()), std::string::npos) << r.err;
  const std::string json = read_text(out / "run.json");
  EXPECT_EQ(json_value(json, "status"), "\"failed\"");
  const std::vector<std::string> rows = whole_rows(out / "timeseries.csv");
  ASSERT_GT(rows.size(), 2u);
  EXPECT_GE(state_time(out), std::stod(rows.back()));
  EXPECT_LT(std::stod(rows.back()), 100);
  fs::remove_all(dir);
}

TEST(Lifecycle, AFolderHoldingAnotherRunIsRefusedUnlessForce) {
  const fs::path out = fresh_dir("folder");
  const std::vector<std::string> run = {"run", scene_path("cantilever.yaml"), "--out", out.string(), "--t-end", "0.2"};
  ASSERT_EQ(run_cli(run).code, 0);
  const std::string before = read_text(out / "run.json");
  std::ofstream(out / "tip.png") << "an old figure";
  std::ofstream(out / "notes.txt") << "the user's";
  const Result r = run_cli(run);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("output folder " + out.string() + " holds another run"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;
  EXPECT_EQ(read_text(out / "run.json"), before);   // untouched
  std::vector<std::string> forced = run;
  forced.push_back("--force");
  EXPECT_EQ(run_cli(forced).code, 0);
  EXPECT_FALSE(fs::exists(out / "tip.png"));   // the old run's figures go
  EXPECT_TRUE(fs::exists(out / "notes.txt"));   // other files stay
  fs::remove_all(out);
}

TEST(Lifecycle, FoldersThatCannotBeMadeAreNamedWithTheReason) {
  const fs::path dir = fresh_dir("nofolder");
  fs::create_directories(dir);
  std::ofstream(dir / "file") << "x";
  for (const fs::path& out : {dir / "file", dir / "file" / "sub"}) {
    const Result r = run_cli({"run", scene_path("cantilever.yaml"), "--out", out.string(), "--t-end", "0.1"});
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("output folder " + out.string()), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("filesystem error"), std::string::npos) << r.err;
    EXPECT_TRUE(r.err.find("not a folder") != std::string::npos || r.err.find("Not a directory") != std::string::npos)
        << r.err;
  }
  fs::remove_all(dir);
}

TEST(Lifecycle, ASplitRunOnTheCommandLineContinuesTheFirstHalfsRows) {
  const fs::path a = fresh_dir("half_a"), b = fresh_dir("half_b");
  ASSERT_EQ(run_cli({"run", scene_path("fig8.yaml"), "--out", a.string(), "--t-end", "3"}).code, 0);
  const Result r = run_cli({"run", scene_path("fig8.yaml"), "--from", a.string(), "--out", b.string(), "--t-end", "6"});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<std::string> ra = whole_rows(a / "timeseries.csv"), rb = whole_rows(b / "timeseries.csv");
  ASSERT_GT(rb.size(), ra.size());
  for (std::size_t i = 0; i < ra.size(); ++i) EXPECT_EQ(rb[i], ra[i]);
  EXPECT_EQ(std::stod(rb.back()), 6);
  // a state that is at its end cannot continue
  const Result again = run_cli({"run", scene_path("fig8.yaml"), "--from", b.string(), "--t-end", "6"});
  EXPECT_EQ(again.code, 2);
  EXPECT_NE(again.err.find("not before t_end"), std::string::npos) << again.err;
  fs::remove_all(a);
  fs::remove_all(b);
}

// A controlled arm without a flexible mode has no bandwidth limit: its validity check's extreme is
// inf, which state.txt writes as %.17g does and must read back (operator>> refused it, and with it
// every --from of such a run: "the state's validity check 1 is not control_bandwidth").
TEST(Lifecycle, AControlledRigidArmContinuesFromItsState) {
  const fs::path a = fresh_dir("rigid_a"), b = fresh_dir("rigid_b");
  fs::create_directories(b);
  const fs::path sc = b / "arm.yaml";
  std::ofstream(sc) << "name: rigid_arm\nenvironment: {type: ground, gravity: none}\nunits:\n"
                       "  - joint: {mass: 5}\n    slewing: {mass: 20, length: 2, EI: 1e4}\n    modes: 0\n"
                       "    alpha: {initial_deg: 0, mode: actuated}\ncontrol:\n  settling_time: 2\n  coordinates:\n"
                       "    alpha_1: {desired_deg: 0, ramps: [[0, 3, 30]]}\n"
                       "simulation: {t_end: 1, output_dt: 0.1, integrator: bdf, rtol: 1e-8}\n";
  ASSERT_EQ(run_cli({"run", sc.string(), "--out", a.string()}).code, 0);
  EXPECT_NE(read_text(a / "state.txt").find(" inf "), std::string::npos);   // the case this is about
  const Result r = run_cli({"run", sc.string(), "--from", a.string(), "--out", (b / "run").string(), "--t-end", "2"});
  EXPECT_EQ(r.code, 0) << r.err;
  fs::remove_all(a);
  fs::remove_all(b);
}

// Files of two runs never stand side by side (docs/outputs.md, the folder rule): a new run
// deletes the earlier view.html, --force the earlier geometry, and flexsim view refuses a
// geometry that is not of the run beside it.
TEST(Lifecycle, AFolderNeverMixesTheFilesOfTwoRuns) {
  const fs::path out = fresh_dir("mix"), other = fresh_dir("mix_other");
  const std::vector<std::string> run = {"run", scene_path("cantilever.yaml"), "--out", out.string(), "--t-end", "0.4"};
  ASSERT_EQ(run_cli(run).code, 0);
  ASSERT_EQ(run_cli({"view", out.string()}).code, 0);
  ASSERT_TRUE(fs::exists(out / "view.html"));
  ASSERT_TRUE(fs::exists(out / "geometry.bin"));
  // geometry.json alone marks a run: refused without --force
  fs::remove(out / "run.json"), fs::remove(out / "timeseries.csv"), fs::remove(out / "state.txt");
  Result r = run_cli(run);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("holds another run (geometry."), std::string::npos) << r.err;
  // --force without geometry: the old geometry and page go with the old run
  std::vector<std::string> forced = run;
  forced.insert(forced.end(), {"--force", "--geometry-points", "0"});
  ASSERT_EQ(run_cli(forced).code, 0);
  for (const char* f : {"geometry.bin", "geometry.json", "view.html"}) EXPECT_FALSE(fs::exists(out / f)) << f;
  r = run_cli({"view", out.string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("geometry.json: cannot read"), std::string::npos) << r.err;
  // another run's geometry copied in: another system (digest), or another length (frames)
  forced.resize(forced.size() - 2);
  ASSERT_EQ(run_cli(forced).code, 0);
  ASSERT_EQ(run_cli({"run", scene_path("cantilever.yaml"), "--out", other.string(), "--t-end", "0.2"}).code, 0);
  const std::string own_json = read_text(out / "geometry.json"), own_bin = read_text(out / "geometry.bin");
  fs::copy_file(other / "geometry.json", out / "geometry.json", fs::copy_options::overwrite_existing);
  fs::copy_file(other / "geometry.bin", out / "geometry.bin", fs::copy_options::overwrite_existing);
  r = run_cli({"view", out.string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("frames, " + (out / "timeseries.csv").string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not of the run beside it"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "view.html"));
  std::string edited = own_json;
  const std::size_t at = edited.find("\"system_digest\": \"") + 18;
  edited[at] = edited[at] == '0' ? '1' : '0';
  std::ofstream(out / "geometry.json") << edited;
  std::ofstream(out / "geometry.bin", std::ios::binary) << own_bin;
  r = run_cli({"view", out.string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("system digest"), std::string::npos) << r.err;
  std::ofstream(out / "geometry.json") << own_json;
  ASSERT_EQ(run_cli({"view", out.string()}).code, 0);
  // a run continued in its own folder: the page of the earlier rows goes, the frames continue
  ASSERT_TRUE(fs::exists(out / "view.html"));
  const std::size_t own_rows = whole_rows(out / "timeseries.csv").size();
  r = run_cli({"run", scene_path("cantilever.yaml"), "--from", out.string(), "--t-end", "0.8"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(out / "view.html"));
  const std::string bin = read_text(out / "geometry.bin");
  EXPECT_EQ(bin.substr(0, own_bin.size()), own_bin);   // the earlier frames, byte for byte
  EXPECT_EQ(bin.size(), own_bin.size() / own_rows * whole_rows(out / "timeseries.csv").size());   // a frame a row
  EXPECT_EQ(run_cli({"view", out.string()}).code, 0);   // frames and rows agree
  // continuing with another geometry layout is refused before anything is written
  const std::string csv_before = read_text(out / "timeseries.csv");
  ASSERT_EQ(run_cli({"view", out.string()}).code, 0);
  r = run_cli(
      {"run", scene_path("cantilever.yaml"), "--from", out.string(), "--t-end", "1.2", "--geometry-points", "5"});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("of another layout"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(out / "view.html"));   // untouched
  EXPECT_FALSE(fs::exists(out / "timeseries.csv.partial"));
  EXPECT_EQ(read_text(out / "timeseries.csv"), csv_before);
  fs::remove_all(out);
  fs::remove_all(other);
}

// A platform of negligible inertia under a heavy arm: the controller cannot act at t = 0
// (control_test.cpp).  check and run refuse the scene alike, before anything is written.
TEST(Lifecycle, AControllerThatCannotActAtTheStartRefusesTheScene) {
  const fs::path dir = fresh_dir("refuse");
  fs::create_directories(dir);
  std::string text = read_text(scene_path("fig8.yaml"));
  ASSERT_NE(text.find("name: fig8"), std::string::npos);
  // fig8's platform (mass 120000, length 120) made negligible
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"  mass: 120000\n", "  mass: 0.001\n"},
                                 {"  length: 120\n", "  length: 0.01\n"}}) {
    ASSERT_NE(text.find(from), std::string::npos) << from;
    text.replace(text.find(from), from.size(), to);
  }
  const fs::path sc = dir / "light_platform.yaml", out = dir / "out";
  std::ofstream(sc) << text;
  const Result c = run_cli({"check", sc.string()});
  EXPECT_EQ(c.code, 2) << c.err;
  const Result r = run_cli({"run", sc.string(), "--out", out.string()});
  EXPECT_EQ(r.code, 2) << r.err;
  for (const Result& x : {c, r}) {
    EXPECT_NE(x.err.find(sc.string() + ": control: Q'_dr,c is singular or ill-conditioned at t = 0 s"),
              std::string::npos)
        << x.err;
    EXPECT_EQ(x.err.find("control: control:"), std::string::npos) << x.err;
  }
  EXPECT_FALSE(fs::exists(out)) << "output written for a refused scene";
  fs::remove_all(dir);
}

// A controller that can act at t = 0 and not later (the scene file says why): the run ends with
// status refused, exit 3, whole rows before the refusal, its reason and a state to look at.
TEST(Lifecycle, AControllerThatRefusesDuringTheRunEndsItWithStatusRefused) {
  const fs::path out = fresh_dir("refused_mid_run");
  const std::string sc = kSrc + "/tests/scenes/lifecycle/refused_mid_run.yaml";
  ASSERT_EQ(run_cli({"check", sc}).code, 0);   // fine at t = 0
  const Result r = run_cli({"run", sc, "--out", out.string()});
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("(status refused) in " + out.string()), std::string::npos) << r.err;
  const std::string json = read_text(out / "run.json");
  EXPECT_EQ(json_value(json, "status"), "\"refused\"");
  EXPECT_NE(json.find("\"failure\": \"the controller refused at t = "), std::string::npos) << json;
  EXPECT_NE(json.find("ill-conditioned"), std::string::npos) << json;
  const std::vector<std::string> rows = whole_rows(out / "timeseries.csv");
  ASSERT_GT(rows.size(), 2u);
  const double t_last = std::stod(rows.back());
  EXPECT_GT(t_last, 0);   // it ran ...
  EXPECT_LT(t_last, 25);   // ... and ended before t_end
  EXPECT_GE(state_time(out), t_last);
  fs::remove_all(out);
}

/// The words of `line` (split at spaces).
std::vector<std::string> words(const std::string& line) {
  std::vector<std::string> w;
  std::istringstream in(line);
  for (std::string x; in >> x;) w.push_back(x);
  return w;
}

// Issue 23: --from continues a run to its own t_end (state.txt's), not the scene's, and the
// "continue with" command printed on SIGINT does that as printed (flexsim: this build's).
// case1's scene ends at 5554 s; the run asked for 6000 s at rtol 1e-6, which it keeps too.
TEST(Lifecycle, AnInterruptedRunContinuesToItsOwnTEndByTheCommandItPrinted) {
  const fs::path out = fresh_dir("continue_printed"), err = out.string() + ".err";
  const Proc p =
      spawn({"run", scene_path("case1.yaml"), "--out", out.string(), "--t-end", "6000", "--rtol", "1e-6"}, err);
  wait_until_state(out, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  kill(p.pid, SIGINT);
  ASSERT_EQ(wait_for(p), 130) << read_text(err);
  const std::string msg = read_text(err), mark = "continue with: ";
  ASSERT_NE(msg.find(mark), std::string::npos) << msg;
  std::vector<std::string> cmd = words(msg.substr(msg.find(mark) + mark.size()));
  ASSERT_GT(cmd.size(), 1u);
  ASSERT_EQ(cmd.front(), "flexsim") << msg;
  cmd.erase(cmd.begin());
  const Result r = run_cli(cmd);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string json = read_text(out / "run.json");
  EXPECT_EQ(json_value(json, "status"), "\"completed\"");
  EXPECT_EQ(Json::parse(json)["t_end"], 6000);
  EXPECT_EQ(std::stod(json_value(json, "rtol")), 1e-6);
  EXPECT_EQ(std::stod(whole_rows(out / "timeseries.csv").back()), 6000);
  fs::remove_all(out);
  fs::remove(err);
}

// Issue 23: a simulation or output setting given with --from is honoured (run.json records it) or
// refused before anything is written (exit 2) with a reason that names it; never ignored.
TEST(Lifecycle, EverySettingGivenWithFromIsHonouredOrRefused) {
  const fs::path dir = fresh_dir("from_settings"), a = dir / "a";
  const std::string sc = scene_path("case1.yaml");
  ASSERT_EQ(run_cli({"run", sc, "--out", a.string(), "--t-end", "20", "--rtol", "1e-6"}).code, 0);
  int n = 0;
  const auto from = [&](std::vector<std::string> extra) {
    const fs::path b = dir / ("b" + std::to_string(n++));
    std::vector<std::string> args = {"run", sc, "--from", a.string(), "--out", b.string(), "--t-end", "30"};
    args.insert(args.end(), extra.begin(), extra.end());
    const Result r = run_cli(args);
    return std::make_pair(r, b);
  };
  const std::vector<std::pair<std::vector<std::string>, std::pair<std::string, std::string>>> honoured = {
      {{"--integrator", "adams"}, {"integrator", "\"adams\""}},
      {{"--rtol", "1e-7"}, {"rtol", Json(1e-7).dump()}},
      {{"--max-step", "0.5"}, {"max_step", "0.5"}},
      {{"--integrator", "exp-adams", "--max-step", "0.002", "--max-local-error", "0.5"}, {"max_local_error", "0.5"}},
      {{"--state", "encke"}, {"state", "\"encke\""}},
      {{"--t-end", "40"}, {"t_end", Json(40.0).dump()}},
  };
  for (const auto& [extra, key_value] : honoured) {
    const auto [r, b] = from(extra);
    EXPECT_EQ(r.code, 0) << extra.front() << ": " << r.err;
    const std::string json = read_text(b / "run.json");
    EXPECT_EQ(json_value(json, key_value.first), key_value.second) << extra.front();
  }
  {
    const auto [r, b] = from({"--error-estimate"});
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(json_value(read_text(b / "run.json"), "error_estimate"), "null");
  }
  const std::vector<std::pair<std::vector<std::string>, std::string>> refused = {
      {{"--state", "absolute"}, "(--state)"},
      {{"--full"}, "--full"},
      {{"--geometry-points", "4"}, "--geometry-points"},
      {{"--frame", "inertial"}, "--frame"},
      {{"--max-local-error", "0.5"}, "--max-local-error: "},
      {{"--integrator", "exp-adams", "--max-step", "0.002", "--rtol", "1e-3"}, "--rtol: exp-adams takes fixed steps"},
  };
  for (const auto& [extra, reason] : refused) {
    const auto [r, b] = from(extra);
    EXPECT_EQ(r.code, 2) << extra.front() << ": " << r.err;
    EXPECT_NE(r.err.find(reason), std::string::npos) << extra.front() << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(b / "run.json")) << extra.front();
  }
  fs::remove_all(dir);
}

// Issue 23: any fault during a run, once its folder is open, ends it failed, with run.json and
// its reason, whole rows and frames and state.txt; never as a refused scene (exit 2) with its
// files left as if it were still running.  The fault is a real one, no hook: the file-size limit
// (RLIMIT_FSIZE, with SIGXFSZ ignored) fails the write that takes geometry.bin.partial or
// timeseries.csv.partial past 256 KiB (EFBIG); state.txt and run.json stay far below it.  The
// files are then a killed run's, and --from continues it to the end.
TEST(Lifecycle, AFileThatCannotBeWrittenDuringTheRunEndsItFailedWithWholeRowsStateAndRunJson) {
  const fs::path out = fresh_dir("efbig"), err = out.string() + ".err";
  constexpr rlim_t kLimit = 256 << 10;
  const std::vector<std::string> args = {"run",  scene_path("case1.yaml"), "--out", out.string(), "--rtol",
                                         "1e-6", "--checkpoint-every",     "100"};
  const Proc p = spawn(args, err, "/dev/null", [] {
    const rlimit limit{kLimit, kLimit};
    setrlimit(RLIMIT_FSIZE, &limit);
    signal(SIGXFSZ, SIG_IGN);   // kept across exec: the write fails instead of killing the process
  });
  EXPECT_EQ(wait_for(p), 1);
  const std::string msg = read_text(err);
  EXPECT_NE(msg.find("File too large"), std::string::npos) << msg;
  EXPECT_NE(msg.find("continue with: flexsim run " + scene_path("case1.yaml") + " --from " + out.string()),
            std::string::npos)
      << msg;
  EXPECT_EQ(std::count(msg.begin(), msg.end(), '\n'), 1) << msg;
  const std::string json = read_text(out / "run.json");
  EXPECT_EQ(json_value(json, "status"), "\"failed\"");
  EXPECT_NE(json_value(json, "failure").find(".partial: File too large"), std::string::npos) << json;
  const std::vector<std::string> rows = whole_rows(out / "timeseries.csv.partial");
  const long frame_bytes = std::stol(json_value(read_text(out / "geometry.json"), "frame_bytes"));
  const auto geometry_bytes = static_cast<long>(fs::file_size(out / "geometry.bin.partial"));
  EXPECT_EQ(geometry_bytes % frame_bytes, 0);   // whole frames
  EXPECT_LE(static_cast<rlim_t>(geometry_bytes), kLimit);
  const double t_cp = state_time(out);
  ASSERT_GE(t_cp, 100);   // a checkpoint before the fault
  EXPECT_GE(std::stod(rows.back()), t_cp);   // its rows and frames are in the files
  EXPECT_GE(geometry_bytes / frame_bytes, static_cast<long>(t_cp / 2) + 1);
  const Result r = run_cli({"run", scene_path("case1.yaml"), "--from", out.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json_value(read_text(out / "run.json"), "status"), "\"completed\"");
  const std::vector<std::string> all = whole_rows(out / "timeseries.csv");
  EXPECT_EQ(std::stod(all.back()), 5554);
  for (std::size_t i = 0; i < all.size() && std::stod(all[i]) <= t_cp; ++i) EXPECT_EQ(all[i], rows[i]) << i;
  fs::remove_all(out);
  fs::remove(err);
}

// A ground scene that starts at rest (E0 = 0): no energy variation, the residual against the
// energy that flowed through the run, and run.json says which scale.
TEST(Lifecycle, EnergyFiguresOfASceneStartingAtRest) {
  const fs::path out = fresh_dir("rest");
  const Result r = run_cli({"run", scene_path("stress/fast_slew_3s.yaml"), "--out", out.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string json = read_text(out / "run.json");
  EXPECT_EQ(json_value(json, "energy_reference"), "\"max |E - E0|\"");
  const double ref = std::stod(json_value(json, "energy_reference_J"));
  const double res = std::stod(json_value(json, "max_abs_energy_residual_J"));
  EXPECT_GT(ref, 1e6);   // the slew puts in 5e8 J (0 at rest)
  EXPECT_NEAR(std::stod(json_value(json, "max_abs_energy_residual_pct")), 100 * res / ref, 1e-12 * 100 * res / ref);
  EXPECT_NE(r.err.find("E_ref = max |E - E0|"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("/ |E0|"), std::string::npos) << r.err;   // no (E - E0)/|E0| without E0
  // the column (issue 23: it was the change against the largest change, and read up to 100 %):
  // 0 while nothing has flowed, then nan, as there is no E0 to measure against
  EXPECT_EQ(json_value(json, "max_abs_energy_var_pct"), "null");
  std::ifstream in(out / "timeseries.csv");
  std::string header, line;
  std::getline(in, header);
  int col = 0;
  {
    std::stringstream hs(header);
    std::string h;
    for (int i = 0; std::getline(hs, h, ','); ++i) {
      if (h == "energy_var_pct") col = i;
    }
  }
  ASSERT_GT(col, 0);
  long zeros = 0, nans = 0, rows = 0;
  bool after_nan = false;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::string v;
    for (int i = 0; i <= col; ++i) std::getline(ls, v, ',');
    const double x = std::stod(v);
    ++rows;
    if (std::isnan(x))
      ++nans, after_nan = true;
    else
      EXPECT_TRUE(x == 0 && !after_nan) << line;
    if (x == 0) ++zeros;
  }
  EXPECT_GT(zeros, 0);   // the slew starts at t = 1 s
  EXPECT_GT(nans, rows / 2);
  fs::remove_all(out);
}

// Issue 23: what --force deletes is said once, in the code (force_deletes(), the folder rule's
// own lists): the help is made from it, and README.md's row and docs/outputs.md must say it too.
TEST(Lifecycle, WhatForceDeletesIsTheCodesListInTheHelpTheReadmeAndTheDocs) {
  const std::string list = force_deletes();
  const auto plain = [](std::string text) {   // without markdown's backticks and line breaks
    text.erase(std::remove(text.begin(), text.end(), '`'), text.end());
    std::string out;
    for (std::size_t i = 0; i < text.size(); ++i) {
      if (text[i] != '\n') {
        out += text[i];
        continue;
      }
      out += ' ';
      while (i + 1 < text.size() && text[i + 1] == ' ') ++i;
    }
    return out;
  };
  const Result help = run_cli({"run", "--help"});
  EXPECT_NE(help.out.find("--force"), std::string::npos);
  EXPECT_NE(plain(help.out).find("delete its " + list), std::string::npos) << help.out;
  const std::string readme = read_text(kSrc + "/README.md");
  const std::size_t row = readme.find("| | `--force` |");
  ASSERT_NE(row, std::string::npos);
  EXPECT_NE(plain(readme.substr(row, readme.find('\n', row) - row)).find(list), std::string::npos)
      << "README.md's --force row does not say: " << list;
  const std::string outputs = read_text(kSrc + "/docs/outputs.md");
  const std::size_t item = outputs.find("- `--force` deletes");
  ASSERT_NE(item, std::string::npos);
  EXPECT_NE(plain(outputs.substr(item, outputs.find("\n-", item) - item)).find(list), std::string::npos)
      << "docs/outputs.md's --force item does not say: " << list;
}

TEST(Lifecycle, EveryCommandHasHelpAndEveryOptionIsInTheReadme) {
  const std::string readme = read_text(kSrc + "/README.md");
  for (const std::string cmd : {"run", "check", "modes", "accel", "wp"}) {
    const Result r = run_cli({cmd, "--help"});
    EXPECT_EQ(r.code, 0) << cmd << ": " << r.err;
  }
  // the options of `flexsim --help` (stdout): every "--x" must be in the README too
  const fs::path outp = fs::temp_directory_path() / ("flexsim_lifecycle_help_" + std::to_string(::getpid()));
  const std::string cmd = kBin + " --help >" + outp.string();
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string help = read_text(outp);
  fs::remove(outp);
  int n = 0;
  for (std::size_t i = help.find("--"); i != std::string::npos; i = help.find("--", i + 2)) {
    const std::size_t j = help.find_first_not_of("abcdefghijklmnopqrstuvwxyz-", i + 2);
    const std::string opt = help.substr(i, j - i);
    if (opt == "--help") continue;
    EXPECT_NE(readme.find(opt), std::string::npos) << opt << " is not in README.md";
    ++n;
  }
  EXPECT_GE(n, 12);
  for (const char* code : {"130", "143", "| 3 "}) EXPECT_NE(readme.find(code), std::string::npos) << code;
}

}   // namespace
