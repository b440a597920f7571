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

#include "flexsim/modes.hpp"
#include "flexsim/scene.hpp"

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
  const double w = lambda1 * lambda1 * std::sqrt(5.5e5 / (200 / 7.5 * std::pow(7.5, 4))), delta = 0.05 * std::cos(w * 0.123);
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

}  // namespace

// flexsim modes' labels (coordinate_role): every kind of coordinate named for what it is; the
// axial modes eps are not the base position s, which is unit 1's d_x on a platform.
TEST(Modes, EveryCoordinateIsLabelledByItsKind) {
  Scene s = load_scene((fs::path(FLEXSIM_SOURCE_DIR) / "scenes" / "case1.yaml").string());
  s.system.platform->longitudinal_modes = 1;
  s.system.platform->beam.EA = 1e9;
  s.system.units[0].longitudinal_modes = 1;
  s.system.units[0].slewing.EA = s.system.units[0].deployable->EA = 1e8;
  const Model m = Model::build(s.system);
  const std::vector<std::pair<const char*, const char*>> expected = {
      {"pitch", "libration"},           {"platform_delta_1", "platform bending"}, {"platform_eps_1", "platform axial"},
      {"s", "base position"},           {"d_y_1", "joint offset"},                {"alpha_1", "slew angle"},
      {"psi_1", "joint"},               {"delta_1_1", "link bending"},            {"eps_1_1", "link axial"},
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
