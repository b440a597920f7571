// The run's key figures (run_summary.hpp): each figure against the rows it summarises, computed
// here by another route; a run's summary in run.json; the energy variation of a scene whose E0
// is 0 (output_rows.hpp).
#include "flexsim/run_summary.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "flexsim/run.hpp"
#include "flexsim/scene.hpp"

namespace {

namespace fs = std::filesystem;
using namespace flexsim;

const std::vector<std::string> kColumns = {"t", "tip_defl_1", "tip_defl_2", "u_alpha_1", "err_alpha_deg_1"};

RunSummary summary_of(const std::vector<std::vector<double>>& rows) {
  RunSummary s(kColumns, {"alpha_1"}, {"u_alpha_1", "err_alpha_deg_1"});
  for (const std::vector<double>& r : rows) s.at_row(r);
  return s;
}

int column(const Simulation& run, const std::string& name) {
  const std::vector<std::string>& c = run.columns();
  return static_cast<int>(std::find(c.begin(), c.end(), name) - c.begin());
}

/// The settling time by its definition, scanning back from the last row: the earliest row from
/// which every row is within 2 % of the largest |error|; NaN when fewer than two rows are.
double settling_time_backwards(const std::vector<std::vector<double>>& rows, int col) {
  double peak = 0;
  for (const auto& r : rows) peak = std::max(peak, std::fabs(r[col]));
  std::size_t first = rows.size();
  while (first > 0 && std::fabs(rows[first - 1][col]) <= 0.02 * peak) --first;
  return rows.size() - first >= 2 ? rows[first][0] : NAN;
}

}   // namespace

TEST(RunSummary, SettlingTimeOfTheCriticallyDampedErrorIsItsTwoPerCentTime) {
  // e(t) = e0 (1 + w t) exp(-w t): within 2 % of e0 from w t = 5.8335 (critically_damped_gains)
  const double w = 5.8335 / 20, e0 = 10, dt = 0.01;
  std::vector<std::vector<double>> rows;
  for (int k = 0; k <= 6000; ++k) {
    const double t = k * dt, e = e0 * (1 + w * t) * std::exp(-w * t);
    rows.push_back({t, 0.1 * std::sin(t), -0.2 * std::sin(t), -3 * e, e});
  }
  const RunSummary s = summary_of(rows);
  ASSERT_EQ(s.tracking().size(), 1u);
  const RunSummary::Tracking& k = s.tracking()[0];
  EXPECT_EQ(k.coordinate, "alpha_1");
  EXPECT_EQ(k.column, "err_alpha_deg_1");
  EXPECT_EQ(k.peak_error, e0);
  double lo = 5, hi = 7;   // x = w t of (1 + x) exp(-x) = 0.02, by bisection
  for (int i = 0; i < 100; ++i) ((1 + 0.5 * (lo + hi)) * std::exp(-0.5 * (lo + hi)) > 0.02 ? lo : hi) = 0.5 * (lo + hi);
  EXPECT_GE(k.settling_time(), hi / w);   // the first row at or after the crossing
  EXPECT_LT(k.settling_time(), hi / w + dt);
  EXPECT_NEAR(hi / w, 20, 0.01);
  EXPECT_EQ(k.settling_time(), settling_time_backwards(rows, 4));
  EXPECT_EQ(k.final_error, rows.back()[4]);
  ASSERT_EQ(s.tip_deflection().size(), 2u);
  EXPECT_EQ(s.tip_deflection()[1].name, "unit_2");
  EXPECT_NEAR(s.tip_deflection()[1].value, 0.2, 1e-8);
  EXPECT_NEAR(std::fmod(s.tip_deflection()[1].t, 2 * M_PI), M_PI / 2, dt);
  ASSERT_EQ(s.control().size(), 1u);
  EXPECT_EQ(s.control()[0].value, 3 * e0);
  EXPECT_EQ(s.control()[0].t, 0);
  EXPECT_EQ(s.from_t(), 0);
}

TEST(RunSummary, AnErrorThatGrowsLaterRestartsTheBandAndAnOscillationNeverSettles) {
  // a ramped desired value: the error is 0 at t = 0, peaks at t = 5, then decays
  std::vector<std::vector<double>> rows;
  for (int k = 0; k <= 2000; ++k) {
    const double t = 0.01 * k, e = t < 5 ? t : 5 * std::exp(-(t - 5));
    rows.push_back({t, 0, 0, 0, e});
  }
  const RunSummary ramp = summary_of(rows);
  EXPECT_EQ(ramp.tracking()[0].peak_error, 5);
  EXPECT_EQ(ramp.tracking()[0].settling_time(), settling_time_backwards(rows, 4));
  EXPECT_NEAR(ramp.tracking()[0].settling_time(), 5 + std::log(50.0), 0.01);
  // a sustained oscillation: never within 2 % of its amplitude for good
  for (auto& r : rows) r[4] = std::cos(r[0]);
  EXPECT_TRUE(std::isnan(summary_of(rows).tracking()[0].settling_time()));
  // the last row only inside the band is not settled; the last two are
  for (auto& r : rows) r[4] = 1;
  rows.back()[4] = 0.01;
  EXPECT_TRUE(std::isnan(summary_of(rows).tracking()[0].settling_time()));
  rows[rows.size() - 2][4] = 0.01;
  EXPECT_EQ(summary_of(rows).tracking()[0].settling_time(), rows[rows.size() - 2][0]);
}

TEST(RunSummary, AControlledRunsSummaryIsItsRowsAndGoesToRunJson) {
  const Scene s = load_scene((fs::path(FLEXSIM_SOURCE_DIR) / "tests" / "scenes" / "good" / "controlled.yaml").string());
  Simulation run(s.system, s.control, s.simulation);
  ASSERT_EQ(run.run_to_end(), RunStatus::Completed);
  const RunSummary* f = run.summary();
  ASSERT_NE(f, nullptr);
  const std::vector<std::string>& c = run.columns();
  const auto col = [&](const std::string& name) {
    return static_cast<int>(std::find(c.begin(), c.end(), name) - c.begin());
  };
  ASSERT_EQ(f->tracking().size(), 3u);
  for (const RunSummary::Tracking& k : f->tracking()) {
    SCOPED_TRACE(k.coordinate);
    const int i = col(k.column);
    ASSERT_LT(i, static_cast<int>(c.size()));
    EXPECT_EQ(k.final_error, run.rows().back()[i]);
    const double ts = k.settling_time(), expected = settling_time_backwards(run.rows(), i);
    EXPECT_TRUE(ts == expected || (std::isnan(ts) && std::isnan(expected))) << ts << " " << expected;
  }
  double tip = 0;
  for (const auto& r : run.rows()) tip = std::max(tip, std::fabs(r[col("tip_defl_1")]));
  ASSERT_EQ(f->tip_deflection().size(), 1u);
  EXPECT_EQ(f->tip_deflection()[0].value, tip);
  EXPECT_EQ(f->control().size(), 3u);
  const nlohmann::ordered_json json = nlohmann::ordered_json::parse(run.run_json(RunSource{"controlled.yaml", ""}));
  EXPECT_EQ(json["summary"].dump(), f->json().dump());   // (a NaN, not settled, is null in both)
  EXPECT_EQ(json["summary"]["tracking"].size(), 3u);
  for (const auto& k : json["summary"]["tracking"]) EXPECT_TRUE(k.contains("settling_time_s")) << k;
}

// A continued run summarises the rows it computes itself, and says from when (from_t).
TEST(RunSummary, AContinuedRunSummarisesItsOwnRowsFromFromT) {
  const Scene s = load_scene((fs::path(FLEXSIM_SOURCE_DIR) / "tests" / "scenes" / "good" / "controlled.yaml").string());
  Simulation first(s.system, s.control, s.simulation);
  ASSERT_EQ(first.advance(30), RunStatus::Running);
  Simulation rest(s.system, s.control, s.simulation);
  rest.resume(first.run_state());
  ASSERT_EQ(rest.run_to_end(), RunStatus::Completed);
  ASSERT_NE(rest.summary(), nullptr);
  EXPECT_EQ(rest.summary()->from_t(), rest.rows().front()[0]);
  EXPECT_GT(rest.summary()->from_t(), 30 - 1e-9);
  EXPECT_EQ(rest.summary()->json()["from_t"].get<double>(), rest.rows().front()[0]);
}

// Issue 23: a scene that starts at rest in no field has E0 = 0, and energy_var_pct, the change
// against the largest change so far, read 100 % as soon as a slew put energy in.
TEST(EnergyVariation, IsNaNWhereE0IsNotTheEnergyScaleAndThePapersMeasureOnAnOrbit) {
  const Scene slew = parse_scene(
      "environment: {type: ground, gravity: none}\nunits:\n"
      "  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}\n    modes: 1\n"
      "    alpha: {mode: ramps, ramps: [[0.1, 1, 30]]}\nsimulation: {t_end: 1, output_dt: 0.05}\n");
  Simulation run(slew.system, slew.control, slew.simulation);
  ASSERT_EQ(run.run_to_end(), RunStatus::Completed);
  const int var = column(run, "energy_var_pct");
  EXPECT_EQ(run.rows()[0][var], 0);
  EXPECT_TRUE(std::isnan(run.rows().back()[var])) << run.rows().back()[var];
  EXPECT_TRUE(std::isnan(run.output_rows().max_abs_energy_var_pct()));
  EXPECT_STRNE(run.output_rows().energy_record().reference_name(), "|E0|");   // the work put in, or E - E0
  EXPECT_NE(run.run_json(RunSource{"s.yaml", ""}).find("\"max_abs_energy_var_pct\": null"), std::string::npos);
  // case 1: |E0| is E_ref, the column (E - E0) / |E0| (the paper's measure, ~1e-12 %)
  Scene case1 = load_scene((fs::path(FLEXSIM_SOURCE_DIR) / "scenes" / "case1.yaml").string());
  case1.simulation.t_end = 2;
  Simulation orbit(case1.system, case1.control, case1.simulation);
  ASSERT_EQ(orbit.run_to_end(), RunStatus::Completed);
  const OutputRows::EnergyRecord& e = orbit.output_rows().energy_record();
  EXPECT_STREQ(e.reference_name(), "|E0|");
  for (const std::vector<double>& r : orbit.rows()) EXPECT_TRUE(std::isfinite(r[column(orbit, "energy_var_pct")]));
  EXPECT_LT(orbit.output_rows().max_abs_energy_var_pct(), 1e-9);
}
