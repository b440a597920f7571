// A scene made ready to integrate: its model, plant (with the controller, if the scene has one)
// and output observer.  Not movable: the plant and the controller refer to the model.
#pragma once

#include <memory>
#include <optional>

#include "flexsim/control.hpp"
#include "flexsim/output.hpp"
#include "flexsim/scene.hpp"
#include "flexsim/simulation.hpp"

namespace flexsim {

struct SceneRun {
  explicit SceneRun(const Scene& scene, StateForm form = StateForm::Encke)
      : model(Model::build(scene.system)), plant(model, form), observer(model) {
    if (scene.control) {
      controller.emplace(model, *scene.control);
      Controller* c = &*controller;
      plant.extra_forces = [c](double t, const double* q, const double* qd, double* Q) { c->apply(t, q, qd, Q); };
      observer.add_columns(controller->column_names());
    }
  }
  SceneRun(const SceneRun&) = delete;
  SceneRun& operator=(const SceneRun&) = delete;

  /// The output row at (t, y), controller columns included.
  std::vector<double> row(double t, const double* y) {
    std::vector<double> extra;
    if (controller) {
      std::vector<double> q(model.n), qd(model.n);
      plant.full_state(t, y, q.data(), qd.data());
      extra = controller->column_values(t, q.data(), qd.data());
    }
    return observer.row(plant, t, y, extra);
  }

  Model model;
  Plant plant;
  Observer observer;
  std::optional<Controller> controller;
};

}  // namespace flexsim
