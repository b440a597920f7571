// A scene given as text run to its end in memory, its rows by column and its run.json: the
// control tests that compare runs of edited scene texts (control_loop_test, control_model_test).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include "flexsim/json.hpp"
#include "flexsim/run.hpp"
#include "flexsim/scene.hpp"

namespace flexsim {

struct TextRun {
  std::vector<std::vector<double>> rows;
  std::vector<std::string> columns;
  Json json;
  std::vector<double> column(const std::string& name) const {
    const int c = static_cast<int>(std::find(columns.begin(), columns.end(), name) - columns.begin());
    std::vector<double> v;
    for (const std::vector<double>& r : rows) v.push_back(r.at(c));
    return v;
  }
};

/// Runs the scene `text` (named `name` in its errors); a run that does not complete fails the test.
inline TextRun run_text(const std::string& text, const std::string& name) {
  const Scene s = parse_scene(text, name);
  Simulation sim(s.system, s.control, s.simulation);
  EXPECT_EQ(sim.run_to_end(), RunStatus::Completed) << sim.failure();
  return {sim.rows(), sim.columns(), Json::parse(sim.run_json(RunSource{}))};
}

/// The same rows to the bit (a NaN the same NaN: energy_var_pct at E_ref = 0).
inline bool same_bits(const TextRun& a, const TextRun& b) {
  if (a.rows.size() != b.rows.size()) return false;
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    if (a.rows[i].size() != b.rows[i].size() ||
        std::memcmp(a.rows[i].data(), b.rows[i].data(), a.rows[i].size() * sizeof(double)) != 0) {
      return false;
    }
  }
  return true;
}

}   // namespace flexsim
