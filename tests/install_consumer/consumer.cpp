// A scene run through the installed libraries (flexsim::scene, flexsim::simulation): what
// `flexsim run SCENE --t-end T` writes to timeseries.csv, printed to stdout in its format (a
// header of column names, rows of %.15g), so that tests/install_tree.py can compare the two.
//   consumer SCENE T_END
#include <cstdio>
#include <exception>
#include <string>

#include "flexsim/run.hpp"
#include "flexsim/scene.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: consumer SCENE T_END\n");
    return 2;
  }
  try {
    flexsim::Scene scene = flexsim::load_scene(argv[1]);
    scene.simulation.t_end = std::stod(argv[2]);
    flexsim::Simulation sim(scene.system, scene.control, scene.simulation);
    sim.configure_outputs(scene.output);
    const flexsim::RunStatus status = sim.run_to_end();
    for (std::size_t i = 0; i < sim.columns().size(); ++i) std::printf("%s%s", i ? "," : "", sim.columns()[i].c_str());
    std::printf("\n");
    for (const std::vector<double>& row : sim.rows()) {
      for (std::size_t i = 0; i < row.size(); ++i) std::printf("%s%.15g", i ? "," : "", row[i]);
      std::printf("\n");
    }
    std::fprintf(stderr, "%s at t = %g s\n", flexsim::status_name(status), sim.t_reached());
    return status == flexsim::RunStatus::Completed ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 2;
  }
}
