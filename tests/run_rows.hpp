// A whole run's output rows by column name, kept in memory (Simulation::keep_rows): the tests that
// compare two runs column by column (spatial_control_test, spatial_paper_runs_test).
#pragma once

#include <gtest/gtest.h>

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "flexsim/run.hpp"

namespace flexsim {

using Series = std::map<std::string, std::vector<double>>;

/// Runs the scene to its end (a failure to complete fails the test) and returns its rows.
inline Series run_rows(const SystemDesc& d, const std::optional<ControlDesc>& c, const SimulationSettings& s) {
  Simulation run(d, c, s);
  run.keep_rows(true);
  EXPECT_EQ(run.run_to_end(), RunStatus::Completed) << run.failure();
  Series out;
  for (const std::vector<double>& row : run.rows()) {
    for (std::size_t i = 0; i < row.size(); ++i) out[run.columns()[i]].push_back(row[i]);
  }
  return out;
}

}   // namespace flexsim
