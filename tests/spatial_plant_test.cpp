// The spatial model through the plant (Dynamics, plant.hpp) and an integrator: a free arm
// keeps its angular momentum, and its energy balances the work of its drives (SPATIAL.md S7).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <string>

#include "flexsim/integrator.hpp"
#include "flexsim/output_rows.hpp"
#include "flexsim/run.hpp"
#include "flexsim/stiffness.hpp"
#include "flexsim/spatial/dynamics.hpp"
#include "flexsim/spatial/reference.hpp"

namespace flexsim {
namespace {

UnitDesc rod(std::array<double, 3> axis) {
  UnitDesc u;
  u.slewing = Segment{200, 7.5, 1e6, 0, 0};
  u.joint.axis = axis;
  u.joint.mass = 20;
  u.joint.rotor_inertia = 1;
  return u;
}

/// A free platform pitching, rolling and yawing with three units about z, y and an oblique
/// axis: alpha_1 ramped, alpha_2 driven by a constant torque, alpha_3 free behind a flexible
/// joint (spring, no damper).  Nothing outside acts on it.
SystemDesc free_arm() {
  SystemDesc d;
  d.model = ModelKind::Spatial;
  d.env.type = EnvType::Free;
  d.env.gravity = GravityModel::None;
  PlatformDesc p;
  p.beam = Segment{1e4, 50, 1e9, 0, 0};
  p.hub.inertia = {500, 0, 0};
  for (auto [c, rate] : {std::pair{&p.pitch, 0.01}, std::pair{&p.roll, -0.02}, std::pair{&p.yaw, 0.015}}) {
    c->mode = CoordMode::Free;
    c->rate = rate;
  }
  d.platform = p;
  d.base.s.initial = 10;
  UnitDesc u1 = rod({0, 0, 1});
  u1.alpha.mode = CoordMode::Ramps;
  u1.alpha.initial = 0.3;
  u1.alpha.ramps = {Ramp{10, 30, 0.5}};
  UnitDesc u2 = rod({0, 1, 0});
  u2.alpha.mode = CoordMode::Actuated;
  u2.alpha.force = 2;
  u2.alpha.initial = 0.2;
  UnitDesc u3 = rod({1, 1, 1});
  u3.alpha.mode = CoordMode::Free;
  u3.alpha.rate = 0.05;
  u3.joint.rigid = false;
  u3.joint.stiffness = 1e3;
  u3.beta0 = 0.01;
  d.units = {u1, u2, u3};
  return d;
}

struct Balance {
  double H_rel = 0;   // max |H - H0| / |H0|
  double residual = 0;   // max |E - E0 - W| / E_ref, E_ref = max(|E0|, |W|, |E - E0|)
  double W = 0;   // the drives' work at the end (J)
  IntegratorStats stats;
};

Balance run_free_arm(double rtol) {
  const spatial::Model m = spatial::Model::build(free_arm());
  Plant plant(m);
  IntegratorOptions opt;
  opt.method = Method::Adams;
  opt.rtol = rtol;
  Balance b;
  std::vector<double> q(m.n), qd(m.n);
  std::array<double, 3> H0{};
  double E0 = 0, E_ref = 0, max_dev = 0;
  bool first = true;
  b.stats = integrate(plant, 100, 1.0, opt, [&](double t, const double* y) {
    plant.full_state(t, y, q.data(), qd.data());
    const std::array<double, 3> H = spatial::angular_momentum(m, q.data(), qd.data());
    const double E = plant.energy(t, y).E(), W = y[plant.size() - 1];
    if (first) {
      H0 = H;
      E0 = E;
      first = false;
    }
    b.H_rel = std::max(b.H_rel, std::hypot(H[0] - H0[0], H[1] - H0[1], H[2] - H0[2]) / std::hypot(H0[0], H0[1], H0[2]));
    E_ref = std::max({E_ref, std::fabs(E0), std::fabs(W), std::fabs(E - E0)});
    max_dev = std::max(max_dev, std::fabs(E - E0 - W));
    b.W = W;
  });
  b.residual = max_dev / E_ref;
  return b;
}

// H about the mass centre is conserved: the ramp's motor, the torque and the spring act
// between the bodies.  The energy changes by the drives' work W (the ramp's multiplier and the
// torque): E - E0 - W is the integration error, which falls with rtol as the planar model's
// (physics_test: 1e9 J x rtol on E_rel ~ 7.7e5 J, 1.3e3 x rtol of its energy; here 1e3 x rtol of
// E_ref).  A wrong power term, or H of a wrong velocity term, leaves a floor.
TEST(SpatialPlant, FreeArmKeepsItsAngularMomentumAndBalancesItsEnergy) {
  const Balance r = run_free_arm(1e-12);
  EXPECT_LE(r.H_rel, 1e-10);
  EXPECT_LE(r.residual, 1e3 * 1e-12);
  EXPECT_GT(std::fabs(r.W), 1.0) << "the drives do work";   // the check is not of a system at rest
  const Balance coarse = run_free_arm(1e-9);
  EXPECT_GE(coarse.residual, 20 * r.residual) << "the residual does not fall with rtol";
  std::printf(
      "free 3-unit arm, 100 s, adams rtol 1e-12: max |dH|/|H0| = %.3g, max |E - E0 - W| / E_ref = %.3g "
      "(%.3g at rtol 1e-9), W = %.6g J, %ld steps\n",
      r.H_rel, r.residual, coarse.residual, r.W, r.stats.steps);
}

/// A ground chain of the stress kinds with rigid units: a flexible joint with a rotor under a
/// ramped slew, a telescopic unit deploying by a ramp, a free joint with a payload; gravity.
SystemDesc ground_chain(ModelKind model) {
  SystemDesc d;
  d.model = model;
  d.env.type = EnvType::Ground;
  d.env.gravity = GravityModel::Uniform;
  d.env.g = 9.81;
  UnitDesc u1 = rod({0, 0, 1});
  u1.joint.rigid = false;
  u1.joint.stiffness = 2e4;
  u1.joint.damping = 5;
  u1.joint.rotor_inertia = 3;
  u1.alpha.mode = CoordMode::Ramps;
  u1.alpha.initial = -0.4;
  u1.alpha.ramps = {Ramp{1, 6, 0.8}};
  u1.beta0 = 0.002;
  UnitDesc u2 = rod({0, 0, 1});
  u2.deployable = Segment{100, 5, 1e6, 0, 0};
  u2.length.mode = CoordMode::Ramps;
  u2.length.initial = 8;
  u2.length.ramps = {Ramp{2, 5, 3}};
  u2.alpha.initial = 0.5;
  UnitDesc u3 = rod({0, 0, 1});
  u3.alpha.mode = CoordMode::Free;
  u3.alpha.initial = -0.3;
  u3.payload = Payload{50, 2};
  d.units = {u1, u2, u3};
  return d;
}

/// The rows of a run at every output time, by column (OutputRows of the plant's model).
using Series = std::map<std::string, std::vector<double>>;

Series run_ground(Plant& plant, OutputRows& rows, const std::function<void(const double*, const double*)>& extra = {}) {
  IntegratorOptions opt;
  opt.method = Method::Adams;
  opt.rtol = 1e-12;
  Series out;
  integrate(plant, 20, 0.25, opt, [&](double t, const double* y) {
    const std::vector<double> v = rows.row(plant, t, y);
    for (std::size_t i = 0; i < v.size(); ++i) out[rows.columns()[i]].push_back(v[i]);
    if (extra) extra(plant.q().data(), plant.qd().data());
  });
  return out;
}

// Planar reduction through the plant and the output rows: the ground chain written as spatial
// (every axis z) runs as the planar one, each column both have to 1e-8 of its range over the run
// at rtol 1e-12 (tip_defl_k too: 0 on these rigid units in both), and nothing leaves the plane:
// z_e, joint_z_k, H_x, H_y, tip_defl_w_k, twist_deg_k and every mass element's z and z' exactly 0.
TEST(SpatialPlant, GroundChainAsSpatialRunsAsThePlanarModel) {
  const Model pm = Model::build(ground_chain(ModelKind::Planar));
  const spatial::Model sm = spatial::Model::build(ground_chain(ModelKind::Spatial));
  Plant pp(pm), sp(sm);
  OutputRows prow(pm), srow(sm);
  std::vector<std::string> columns = {"t", "alpha_deg_1", "beta_deg_1"};
  for (const char* k : {"1", "2", "3"}) {
    if (k[0] != '1') columns.push_back(std::string("alpha_deg_") + k);
    for (const char* c : {"length_", "tip_defl_", "tip_defl_w_", "twist_deg_"}) columns.push_back(c + std::string(k));
  }
  columns.insert(columns.end(), {
      "x_e",         "y_e",        "z_e",       "energy",      "energy_var_pct", "energy_residual",
      "joint_x_1", "joint_y_1",   "joint_z_1",  "joint_x_2", "joint_y_2",   "joint_z_2",      "joint_x_3",
      "joint_y_3", "joint_z_3",   "H_x",        "H_y",       "H_z"});
  EXPECT_EQ(srow.columns(), columns);
  const Series planar = run_ground(pp, prow);
  double elements = 0;   // the largest |z|, |z'| of a mass element
  const Series spatial = run_ground(sp, srow, [&](const double* q, const double* qd) {
    for (const spatial::reference::Mass& e : spatial::reference::masses(sm, q, qd, nullptr, false)) {
      elements = std::max({elements, std::fabs(static_cast<double>(e.x.z())), std::fabs(static_cast<double>(e.v.z()))});
    }
  });
  int compared = 0;
  for (const auto& [name, s] : spatial) {
    const bool out_of_plane = name == "z_e" || name.rfind("joint_z_", 0) == 0 || name == "H_x" || name == "H_y" ||
                              name.rfind("tip_defl_w_", 0) == 0 || name.rfind("twist_deg_", 0) == 0;
    if (out_of_plane) {
      for (double x : s) ASSERT_EQ(x, 0) << name;
      continue;
    }
    if (!planar.count(name)) continue;   // H_z: the planar rows have none
    const std::vector<double>& p = planar.at(name);
    ASSERT_EQ(p.size(), s.size()) << name;
    // the range of the values that exist (energy_var_pct is NaN once |E0| is not E_ref, in both);
    // 0: a locked coordinate or a fixed length, the same throughout.  E - E0 - W is each run's
    // integration error, of the energy's scale: it is held to 1e-8 of the energy's range.
    const std::vector<double>& of = name == "energy_residual" ? planar.at("energy") : p;
    double lo = INFINITY, hi = -INFINITY;
    for (double x : of) {
      if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
    }
    const double range = hi - lo;
    double worst = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (std::isnan(p[i]) != std::isnan(s[i])) ADD_FAILURE() << name << " NaN in one model only at row " << i;
      if (!std::isnan(p[i])) worst = std::max(worst, std::fabs(s[i] - p[i]));
    }
    EXPECT_LE(worst, 1e-8 * range) << name;
    ++compared;
    if (range > 0) std::printf("%-16s range %-12.6g worst difference %.3g of it\n", name.c_str(), range, worst / range);
  }
  // all but z_e, joint_z_1..3, H_x, H_y, tip_defl_w_1..3, twist_deg_1..3 (zero) and H_z
  EXPECT_EQ(compared, static_cast<int>(columns.size()) - 13);
  EXPECT_EQ(elements, 0);
}

// Every integrator of the table (auto resolved from the spatial plant's own Jacobian) runs the
// free arm for 5 s and keeps its H; the planar-only parts of the plant and the rows refuse the
// spatial model by name, they never read a planar model that is not there.
TEST(SpatialPlant, EveryIntegratorRunsItAndThePlanarOnlyPartsRefuseIt) {
  const spatial::Model m = spatial::Model::build(free_arm());
  for (const MethodName& name : kMethodNames) {
    Plant plant(m);
    IntegratorOptions opt;
    opt.method = name.method;
    opt.rtol = 1e-9;
    if (name.method == Method::ExponentialAdams) opt.max_step = 1e-3;
    if (name.method == Method::Auto) opt = resolve_method(opt, plant, 1.0, nullptr);
    std::vector<double> q(m.n), qd(m.n);
    std::array<double, 3> H0{};
    double dH = 0;
    integrate(plant, 5, 1.0, opt, [&](double t, const double* y) {
      plant.full_state(t, y, q.data(), qd.data());
      const std::array<double, 3> H = spatial::angular_momentum(m, q.data(), qd.data());
      if (t == 0) H0 = H;
      dH = std::max(dH, std::hypot(H[0] - H0[0], H[1] - H0[1], H[2] - H0[2]) / std::hypot(H0[0], H0[1], H0[2]));
    });
    EXPECT_LE(dH, 1e-6) << name.name;
  }
  Plant plant(m);
  EXPECT_THROW(plant.model(), std::logic_error);
  EXPECT_THROW(plant.workspace(), std::logic_error);
  OutputRows rows(m);
  // its geometry: three coordinates a point, the points of the planar members' rule (platform,
  // base, per unit joint and slewing: 2 + 3 x 17), the frame inertial in a free scene
  rows.configure(OutputSettings{16, GeometryFrame::Lvlh, false});
  EXPECT_EQ(rows.geometry_dims(), 3);
  EXPECT_EQ(geometry_points(rows.members()), 16 + 1 + 3 * 17);
  EXPECT_EQ(rows.geometry().size(), 6u * geometry_points(rows.members()));
  EXPECT_EQ(rows.settings().frame, GeometryFrame::Inertial);
  EXPECT_NO_THROW(rows.configure(OutputSettings{0, GeometryFrame::Inertial, true}));   // --full
  // t, 3 angles, 16 of the units (tip_defl_k, tip_defl_w_k, twist_deg_k 0 on rigid ones, as the
  // planar rows' tip_defl_k), 3 tip, 3 energy, s, 9 joint, 3 H
  EXPECT_EQ(rows.columns().size(), 39u + 2 * m.n);
  EXPECT_TRUE(rows.members().empty());
  // a flexible unit's geometry is sampled (cli_test's SpatialFlexibleRunsTipColumnsAndGeometry), not refused
  SystemDesc flexible = free_arm();
  flexible.units[1].modes = 1;
  const spatial::Model fm = spatial::Model::build(flexible);
  OutputRows frows(fm);
  EXPECT_NO_THROW(frows.configure(OutputSettings{16, GeometryFrame::Inertial, false}));
  EXPECT_EQ(geometry_points(frows.members()), 16 + 1 + 3 * 17);
}

// A Simulation of a spatial scene runs on the spatial model (docs/spatial.md, "What runs"): its
// plant and rows are the spatial model's, the planar-only part says so (model() throws, never
// reads a planar model that is not there), its validity checks are the spatial model's (none on
// this rigid arm), and a controller is refused by its key.
TEST(SpatialPlant, ASimulationOfTheSpatialModelRunsOnIt) {
  SimulationSettings settings;
  settings.t_end = 1;
  settings.output_dt = 0.1;
  settings.rtol = 1e-10;
  Simulation run(free_arm(), std::nullopt, settings, StateForm::Encke);
  ASSERT_NE(run.spatial_model(), nullptr);
  EXPECT_EQ(run.plant().spatial(), run.spatial_model());
  EXPECT_EQ(run.columns(), OutputRows(*run.spatial_model()).columns());
  EXPECT_THROW(run.model(), std::logic_error);
  EXPECT_TRUE(run.validity().checks().empty());
  ASSERT_EQ(run.run_to_end(), RunStatus::Completed) << run.failure();
  EXPECT_EQ(run.rows().size(), 11u);
  EXPECT_TRUE(run.warnings().empty());
  // the controller runs on the spatial model (spatial_control_test); one without targets is refused
  try {
    Simulation controlled(free_arm(), ControlDesc{}, settings, StateForm::Encke);
    ADD_FAILURE() << "a spatial run with an empty controller was started";
  } catch (const ControlError& e) {
    EXPECT_EQ(e.key, "control.coordinates") << e.what();
  }
}

}   // namespace
}   // namespace flexsim
