// Where a run is, to continue it, and its file state.txt (docs/outputs.md): one "key value" a
// line after the first line "flexsim-state 1", doubles as %.17g (they read back bit for bit).
// One table of keys (state_file.cpp) writes and reads it: each key's name, how its value is
// written and read, and whether a state without it is refused.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "flexsim/control.hpp"
#include "flexsim/integrator.hpp"
#include "flexsim/model.hpp"
#include "flexsim/output_rows.hpp"

namespace flexsim {

/// Where a run is, to continue it (Simulation::run_state(), resume(); the file state.txt).
struct RunState {
  std::string scene_name;
  std::string system_digest;   ///< system_digest() of the run's system and controller
  std::string state_form;   ///< "encke" | "absolute": the form of y
  std::string integrator;   ///< the run's method, tolerances and output interval
  double rtol = 0, atol_factor = 0, max_step = 0, output_dt = 0;
  double max_local_error = kExpAdamsMaxLocalError;   ///< (absent from older states: the default)
  double t_end = 0;   ///< the run's end time (0: absent from older states)
  double t = 0;   ///< time of y: a step boundary or an output time
  long rows = 0;   ///< output rows produced: t_0 .. t_{rows-1}
  double t_reached = 0;   ///< the last row's time
  std::vector<std::string> names;   ///< Plant::state_name of each component of y
  std::vector<double> y;   ///< [y_q, y_v, W] at t
  OutputRows::EnergyRecord energy;
  std::vector<long> saturated_rows;   ///< per control target
  std::vector<double> first_saturation_t;
  IntegratorStats stats;   ///< counts so far
  double wall_time_s = 0;
  std::vector<std::string> validity;   ///< the validity checks' records (ValidityGuards::state_lines)
};

/// What a state belongs to, as 16 hex digits (FNV-1a of the values): the system and its maneuver
/// (the environment, every body's parameters and dampers, every coordinate's mode, initial value,
/// rate, profile and force) and the controller's targets.  Not the simulation settings, which a
/// continued run may change (t_end, the integrator).  A state is continued only by a run whose
/// digest is the state's.
std::string system_digest(const Model& model, const std::optional<ControlDesc>& control);
/// The same of a spatial run's model: its chain's bodies, joints and springs, its field, its
/// coordinates and the controller's targets.
std::string system_digest(const spatial::Model& model, const std::optional<ControlDesc>& control);

/// The settings of a run that continues `state`: the scene's, with the state's integrator,
/// tolerances and maximum step (a restart continues the same run).  t_end stays the caller's
/// (flexsim run --from: the state's own t_end, unless --t-end).
SimulationSettings continued_settings(const SimulationSettings& scene, const RunState& state);

/// state.txt's text.
std::string state_text(const RunState& s);
/// Reads state_text(); throws std::invalid_argument "PATH:LINE: KEY: reason" (an unknown key, a
/// value that does not read; a required key missing: at the last line), or "PATH:1: not a
/// flexsim state file".
RunState parse_state(const std::string& text, const std::string& path);
/// The keys of state.txt in the order state_text() writes them (the table's).
std::vector<std::string> state_keys();

}   // namespace flexsim
