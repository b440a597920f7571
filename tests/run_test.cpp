// The run session of flexsim/run.hpp: the rows do not depend on how a caller divides the run
// into advance() calls or where it stops and resumes, the run folder is written atomically, and
// run_json() says how the run ended.
#include "flexsim/run_folder.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <set>
#include <string>
#include <vector>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "flexsim/modes.hpp"
#include "flexsim/scene.hpp"
#include "flexsim/work_precision.hpp"

namespace {

namespace fs = std::filesystem;
using namespace flexsim;
using Rows = std::vector<std::vector<double>>;

Scene scene(const char* file, double t_end, const char* integrator) {
  Scene s = load_scene((fs::path(FLEXSIM_SOURCE_DIR) / "scenes" / file).string());
  s.simulation.t_end = t_end;
  s.simulation.integrator = integrator;
  return s;
}

Rows rows_in_one_call(const Scene& s) {
  Simulation run(s.system, s.control, s.simulation);
  EXPECT_EQ(run.run_to_end(), RunStatus::Completed);
  return run.rows();
}

// Bitwise equality: the steps depend on the output times only (integrator.hpp).
void expect_same_rows(const Rows& a, const Rows& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].size(), b[i].size());
    for (std::size_t c = 0; c < a[i].size(); ++c) ASSERT_EQ(a[i][c], b[i][c]) << "row " << i << " column " << c;
  }
}

// fig8 has a controller (its columns and saturation counters run through the rows too);
// an implicit (CVODE, interpolating) and an explicit (ARKODE, stepping onto the output times) method.
class RunChunks : public ::testing::TestWithParam<const char*> {};

TEST_P(RunChunks, AdvanceInPiecesGivesTheRowsOfOneCall) {
  const Scene s = scene("fig8.yaml", 6, GetParam());
  const Rows whole = rows_in_one_call(s);
  ASSERT_EQ(whole.size(), static_cast<std::size_t>(6 / s.simulation.output_dt + 1.5));
  Simulation run(s.system, s.control, s.simulation);
  // targets on and off the output times, one behind the current time
  for (double t : {0.3, 0.3, 1.0, 1.05, 2.71, 2.0, 4.5, 100.0}) {
    const RunStatus st = run.advance(t);
    EXPECT_DOUBLE_EQ(run.t(), std::max(std::min(t, 6.0), run.t()));
    EXPECT_EQ(st, t >= 6 ? RunStatus::Completed : RunStatus::Running);
  }
  expect_same_rows(run.rows(), whole);
}

TEST_P(RunChunks, StopAtAStepBoundaryAndResume) {
  const Scene s = scene("fig8.yaml", 6, GetParam());
  const Rows whole = rows_in_one_call(s);
  Simulation run(s.system, s.control, s.simulation);
  long polls = 0;
  run.set_stop_check([&] { return ++polls % 40 == 0; });   // every 40th step boundary
  int stops = 0;
  while (run.advance(run.t_end()) == RunStatus::Interrupted) {
    ++stops;
    EXPECT_GT(run.t(), 0);
    EXPECT_LT(run.t(), run.t_end());
    EXPECT_LE(run.rows().back()[0], run.t());   // no row beyond where it stopped
  }
  EXPECT_EQ(run.status(), RunStatus::Completed);
  EXPECT_GT(stops, 2);
  expect_same_rows(run.rows(), whole);
  EXPECT_EQ(run.stats().steps + stops, polls);   // polled once before every step, and at every stop
}

INSTANTIATE_TEST_SUITE_P(Methods, RunChunks, ::testing::Values("bdf", "dopri5"));

TEST(RunSession, RequestStopFromTheRowCallback) {
  const Scene s = scene("cantilever.yaml", 1, "bdf");
  Simulation run(s.system, s.control, s.simulation);
  run.on_row([&](const std::vector<double>& row) {
    if (row[0] == 0.5) run.request_stop();
  });
  EXPECT_EQ(run.advance(1), RunStatus::Interrupted);
  EXPECT_EQ(run.t_reached(), 0.5);
  EXPECT_EQ(run.rows().size(), 51u);
  EXPECT_NE(run.run_json({"p", "y"}).find("\"status\": \"interrupted\""), std::string::npos);
  EXPECT_EQ(run.advance(1), RunStatus::Completed);   // the stop consumed the request
  EXPECT_EQ(run.rows().size(), 101u);
}

TEST(RunSession, StateAtAnyTimeAndReinit) {
  const Scene s = scene("cantilever.yaml", 1, "bdf");
  Simulation run(s.system, s.control, s.simulation);
  const int dd = run.model().find("delta_1_1");
  ASSERT_GE(dd, 0);
  EXPECT_EQ(run.q()[dd], 0.05);   // the scene's initial deflection, before any advance()
  run.advance(0.123);
  // the cantilever's free vibration delta = 0.05 cos(omega t) (scenes/cantilever.yaml), omega =
  // lambda_1^2 sqrt(EI / (m L^3)) of the clamped-free beam, lambda_1 the first root of
  // cos x cosh x = -1; within the integration error at the scene's rtol 1e-10 (measured 5.8e-10
  // and 7.9e-10 of the amplitudes: 6-8 rtol; bound 100 rtol)
  const double lambda1 = 1.87510406871196116645, rtol = s.simulation.rtol;
  const double w = lambda1 * lambda1 * std::sqrt(5.5e5 / (200 / 7.5 * std::pow(7.5, 4))),
               delta = 0.05 * std::cos(w * 0.123);
  EXPECT_NEAR(run.q()[dd], delta, 0.05 * 100 * rtol);
  EXPECT_NEAR(run.qd()[dd], -0.05 * w * std::sin(w * 0.123), 0.05 * w * 100 * rtol);
  // restarting from the same state changes the steps, not the solution (rtol 1e-10)
  const Rows whole = rows_in_one_call(s);
  run.reinit();
  EXPECT_EQ(run.run_to_end(), RunStatus::Completed);
  ASSERT_EQ(run.rows().size(), whole.size());
  const int col = 2;   // tip_defl_1 (t, alpha_deg_1, length_1 before it)
  ASSERT_EQ(run.columns()[3], "tip_defl_1");
  // each run within its global error at rtol 1e-10: measured 7.5e-11 m, 15 rtol of the 0.05 m
  // amplitude; bound 100 rtol of it
  for (std::size_t i = 0; i < whole.size(); ++i) {
    EXPECT_NEAR(run.rows()[i][col + 1], whole[i][col + 1], 0.05 * 100 * rtol) << "t = " << whole[i][0];
  }
  EXPECT_THROW(run.reinit(std::vector<double>(1, 0.0)), std::invalid_argument);
}

TEST(RunSession, FolderHoldsTheRowsAndRunJson) {
  const Scene s = scene("cantilever.yaml", 0.5, "bdf");
  Simulation run(s.system, s.control, s.simulation);
  run.run_to_end();
  const fs::path dir = fs::temp_directory_path() / ("flexsim_run_test_" + std::to_string(::getpid()));
  write_run_folder(dir.string(), run, {s.path, s.text});
  std::ifstream csv(dir / "timeseries.csv"), json(dir / "run.json");
  std::stringstream c, j;
  c << csv.rdbuf();
  j << json.rdbuf();
  const std::string text = c.str();
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1 + 51);   // header and rows t = 0, 0.01, ..., 0.5
  EXPECT_EQ(j.str(), run.run_json({s.path, s.text}));
  EXPECT_NE(j.str().find("\"status\": \"completed\""), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "timeseries.csv.partial"));
  fs::remove_all(dir);
}

// The folder's reader parses its JSON files (nlohmann-json3), not their layout: run.json and
// geometry.json rewritten compact, their keys in reverse order, read as written (the substring
// search it replaced found no "status": , "frames":  or "format": in them).
TEST(RunFiles, TheReaderParsesTheJsonNotItsLayout) {
  const Scene s = scene("cantilever.yaml", 0.5, "bdf");
  Simulation run(s.system, s.control, s.simulation);
  run.configure_outputs(s.output);   // with geometry
  run.run_to_end();
  const fs::path dir = fs::temp_directory_path() / ("flexsim_run_files_" + std::to_string(::getpid()));
  write_run_folder(dir.string(), run, {s.path, s.text});
  const RunFiles a = read_run_files(dir.string());
  ASSERT_EQ(a.frames, 51);
  for (const char* name : {"run.json", "geometry.json"}) {
    std::ifstream in(dir / name);
    const nlohmann::ordered_json j = nlohmann::ordered_json::parse(in);
    std::vector<std::string> keys;
    for (auto it = j.begin(); it != j.end(); ++it) keys.push_back(it.key());
    nlohmann::ordered_json backwards = nlohmann::ordered_json::object();
    for (auto k = keys.rbegin(); k != keys.rend(); ++k) backwards[*k] = j[*k];
    std::ofstream(dir / name) << backwards.dump();
  }
  const RunFiles b = read_run_files(dir.string());
  EXPECT_EQ(b.frames, a.frames);
  EXPECT_EQ(b.frame_bytes, a.frame_bytes);
  EXPECT_EQ(b.rows, a.rows);
  EXPECT_EQ(b.columns, a.columns);
  EXPECT_EQ(b.geometry_bin, a.geometry_bin);
  EXPECT_EQ(b.status, "completed");
  EXPECT_EQ(b.t_end, 0.5);
  EXPECT_FALSE(b.fixed_step);
  EXPECT_FALSE(b.partial);
  fs::remove_all(dir);
}

// A RowObserver is the caller's (the error estimate is one, installed by estimate_error): the run
// tells it a continued run's state and every row it produces, and takes its warning and its
// record into run.json's "error_estimate".
class RowCounter : public RowObserver {
 public:
  void resume(const RunState& state) override { resumed_rows = state.rows; }
  void at_row(const std::vector<double>& row) override { times.push_back(row[0]); }
  std::optional<Warning> warning() const override {
    Warning w;
    w.kind = "error_estimate", w.subject = "rows", w.rows = static_cast<long>(times.size());
    return w;
  }
  nlohmann::ordered_json json() const override { return {{"rows_seen", times.size()}}; }
  std::string message() const override { return std::to_string(times.size()) + " rows seen"; }
  long resumed_rows = -1;
  std::vector<double> times;
};

TEST(RunSession, AnObserverTheCallerInstallsSeesEveryRowAndGoesToRunJson) {
  const Scene s = scene("cantilever.yaml", 0.5, "bdf");
  Simulation first(s.system, s.control, s.simulation);
  auto own = std::make_unique<RowCounter>();
  const RowCounter& seen = *own;
  first.observe(std::move(own));
  ASSERT_EQ(first.advance(0.2), RunStatus::Running);
  std::vector<double> times;
  for (const auto& r : first.rows()) times.push_back(r[0]);
  EXPECT_EQ(seen.times, times);
  EXPECT_EQ(seen.resumed_rows, -1);
  EXPECT_THROW(first.observe(std::make_unique<RowCounter>()), std::logic_error);   // after advance(): too late
  const nlohmann::ordered_json j = nlohmann::ordered_json::parse(first.run_json({s.path, s.text}));
  EXPECT_EQ(j["error_estimate"]["rows_seen"], times.size());
  ASSERT_EQ(first.warnings().size(), 1u);
  EXPECT_EQ(first.warnings().front().subject, "rows");
  // a continued run's observer, installed after resume(), starts from the state
  Simulation rest(s.system, s.control, s.simulation);
  rest.resume(first.run_state());
  auto next = std::make_unique<RowCounter>();
  const RowCounter& later = *next;
  rest.observe(std::move(next));
  ASSERT_EQ(rest.run_to_end(), RunStatus::Completed);
  EXPECT_EQ(later.resumed_rows, static_cast<long>(times.size()));
  EXPECT_EQ(later.times.size(), rest.rows().size());
  EXPECT_EQ(later.times.front(), rest.rows().front()[0]);
}

// The study writes its own files (write_work_precision, not the command line): wp.csv a row a
// point, numbers as %.17g and null where not finite, and wp.json's keys in their order.
TEST(WorkPrecision, TheStudyWritesWpCsvAndWpJson) {
  WorkPrecisionResult r;
  r.scene_name = "case \"1\"";
  r.t_end = 5;
  r.monitored = {"pitch_deg", "tip_defl_1"};
  r.reference_step = 0.0025, r.reference_gap_traj = 1.5e-12, r.reference_gap_end = 2.5e-13, r.reference_cpu_s = 0.75;
  WorkPrecisionPoint p;
  p.method = "dopri5", p.rtol = 1e-6, p.status = "completed", p.cpu_s = 0.125, p.err_traj = 0.1, p.err_end = 3e-7;
  p.stats.steps = 10, p.stats.rhs_evals = 70, p.stats.jac_evals = 0, p.stats.lin_iters = 0, p.energy_residual = 4.5e-9;
  WorkPrecisionPoint f = p;
  f.method = "exp-adams", f.status = "failed", f.err_traj = f.err_end = NAN, f.max_step = 0.01;
  r.points = {p, f};
  const fs::path dir = fs::temp_directory_path() / ("flexsim_wp_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  write_work_precision(dir.string(), r);
  std::ifstream csv(dir / "wp.csv");
  std::stringstream c;
  c << csv.rdbuf();
  EXPECT_EQ(c.str(),
            "method,rtol,status,cpu_s,steps,rhs_evaluations,jacobian_evaluations,linear_iterations,err_traj,err_end,"
            "energy_residual_J,max_step\n"
            "dopri5,9.9999999999999995e-07,completed,0.125,10,70,0,0,0.10000000000000001,2.9999999999999999e-07,"
            "4.4999999999999998e-09,0\n"
            "exp-adams,9.9999999999999995e-07,failed,0.125,10,70,0,0,null,null,4.4999999999999998e-09,0.01\n");
  std::ifstream in(dir / "wp.json");
  const nlohmann::ordered_json j = nlohmann::ordered_json::parse(in);
  std::vector<std::string> keys;
  for (auto it = j.begin(); it != j.end(); ++it) keys.push_back(it.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"scene_name", "t_end", "reference", "reference_step", "second_reference",
                                            "reference_gap_traj", "reference_gap_end", "reference_cpu_s", "monitored",
                                            "error_norm"}));
  EXPECT_EQ(j["scene_name"], r.scene_name);
  EXPECT_EQ(j["t_end"], 5);
  EXPECT_EQ(j["reference_step"], r.reference_step);
  EXPECT_EQ(j["reference_gap_traj"], r.reference_gap_traj);
  EXPECT_EQ(j["reference_gap_end"], r.reference_gap_end);
  EXPECT_EQ(j["reference_cpu_s"], r.reference_cpu_s);
  EXPECT_EQ(j["monitored"], r.monitored);
  fs::remove_all(dir);
}

// The rules of a description hold whoever fills it (the Python module fills SystemDesc and
// ControlDesc itself): here after a scene file has been read.
TEST(RunSession, DescriptionsAreCheckedWithoutTheSceneParser) {
  Scene s = scene("fig8.yaml", 1, "bdf");
  SystemDesc sys = s.system;
  sys.platform->modal_damping = {-50};
  EXPECT_THROW(Simulation(sys, s.control, s.simulation), ModelError);
  ControlDesc ctl = *s.control;
  for (ControlTarget& t : ctl.targets) {
    if (t.coordinate == "length_1") t.desired.initial = 40;   // the unit's range is [7.5, 15] m
  }
  try {
    Simulation sim(s.system, ctl, s.simulation);
    ADD_FAILURE() << "built";
  } catch (const ModelError& e) {
    EXPECT_EQ(std::string(e.what()), "control.coordinates.length_1.desired: desired value 40 outside [7.5, 15]");
  }
}

}   // namespace

// flexsim modes' labels (coordinate_role): every kind of coordinate named for what it is; the
// axial modes eps are not the base position s, which is unit 1's d_x on a platform.
TEST(Modes, EveryCoordinateIsLabelledByItsKind) {
  Scene s = load_scene((fs::path(FLEXSIM_SOURCE_DIR) / "scenes" / "case1.yaml").string());
  s.system.platform->longitudinal_modes = 1;
  s.system.platform->beam.EA = 1e9;
  s.system.units[0].longitudinal_modes = 1;
  s.system.units[0].slewing.EA = s.system.units[0].deployable->EA = 1e8;
  const Model m = Model::build(s.system);
  const std::vector<std::pair<const char*, const char*>> expected = {{"pitch", "libration"},
                                                                     {"platform_delta_1", "platform bending"},
                                                                     {"platform_eps_1", "platform axial"},
                                                                     {"s", "base position"},
                                                                     {"d_y_1", "joint offset"},
                                                                     {"alpha_1", "slew angle"},
                                                                     {"psi_1", "joint"},
                                                                     {"delta_1_1", "link bending"},
                                                                     {"eps_1_1", "link axial"},
                                                                     {"length_1", "deployment"}};
  // the elastic ones, whose modes bound a controller's bandwidth (validity.cpp)
  const std::set<std::string> elastic = {"platform_delta_1", "platform_eps_1", "psi_1", "delta_1_1", "eps_1_1"};
  for (const auto& [name, role] : expected) {
    ASSERT_GE(m.find(name), 0) << name;
    EXPECT_STREQ(coordinate_role(m, name), role) << name;
    EXPECT_EQ(elastic_coordinate(m, name), elastic.count(name) == 1) << name;
  }
  EXPECT_FALSE(elastic_coordinate(m, "no_such_coordinate"));
}
