// The spatial model's description: what Model::build refuses (naming the key), its coordinates,
// and what the planar model refuses of the spatial additions to system.hpp.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>

#include "flexsim/model.hpp"
#include "flexsim/spatial/dynamics.hpp"

namespace flexsim::spatial {
namespace {

UnitDesc rod(bool telescopic = false, bool flexible = false) {
  UnitDesc u;
  u.slewing = Segment{200, 7.5, 1e6, 0, 0};
  if (telescopic) {
    u.deployable = Segment{100, 5, 1e6, 0, 0};
    u.length.initial = 10;
  }
  u.joint.rotor_inertia = 1;
  if (flexible) {
    u.joint.rigid = false;
    u.joint.stiffness = 1e3;
  }
  return u;
}

SystemDesc free_scene() {
  SystemDesc d;
  d.model = ModelKind::Spatial;
  d.env.type = EnvType::Free;
  d.env.gravity = GravityModel::None;
  PlatformDesc p;
  p.beam = Segment{1e4, 50, 1e9, 0, 0};
  p.yaw.mode = CoordMode::Free;
  p.hub.inertia = {100, 0, 0};
  d.platform = p;
  d.units = {rod(true, true), rod()};
  return d;
}

/// build throws ModelError (the planar model's) whose message starts with `key: `
void expect_refused(const SystemDesc& d, const std::string& key) {
  try {
    Model::build(d);
    ADD_FAILURE() << "not refused: " << key;
  } catch (const ModelError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(key + ": ", 0), 0u) << e.what();
  }
}

TEST(SpatialModelTest, CoordinatesOfAFreeScene) {
  const Model m = Model::build(free_scene());
  const std::vector<std::string> names = {"x_1", "y_1",     "z_1",    "pitch",    "roll",   "yaw",
                                          "s",   "alpha_1", "beta_1", "length_1", "alpha_2"};
  std::vector<std::string> built;
  for (const Coordinate& c : m.coords) built.push_back(c.name);
  EXPECT_EQ(built, names);
  EXPECT_EQ(m.size(), 11);
  EXPECT_EQ(m.alpha(0), 7);
  EXPECT_EQ(m.beta(0), 8);
  EXPECT_EQ(m.length(0), 9);
  EXPECT_EQ(m.alpha(1), 10);
  EXPECT_EQ(m.beta(1), -1);
  // the CoordSpec default is locked: pitch, roll, s, alpha_1, l_1, alpha_2 specified
  const std::vector<int> specified = {3, 4, 6, 7, 9, 10};
  EXPECT_EQ(m.specified, specified);
}

TEST(SpatialModelTest, AFlexibleUnitsModalCoordinatesFollowItsJoint) {
  SystemDesc d = free_scene();
  UnitDesc& u = d.units[1];
  u.modes = 2;
  u.modes_w = 1;
  u.torsion_modes = 1;
  u.slewing_w = SegmentW{3e5, 2e5, 0.5};
  u.deflection = {0.1, 0.2};
  u.modal_damping_w = {3};
  u.payload = Payload{5, 2, 1, 1};
  const Model m = Model::build(d);
  std::vector<std::string> tail;
  for (std::size_t i = m.coords.size() - 5; i < m.coords.size(); ++i) tail.push_back(m.coords[i].name);
  const std::vector<std::string> names = {"alpha_2", "delta_2_1", "delta_2_2", "delta_w_2_1", "tau_2_1"};
  EXPECT_EQ(tail, names);
  ASSERT_EQ(m.flex.size(), 1u);
  const Flex& f = m.flex[0];
  EXPECT_EQ(m.unit_flex, (std::vector<int>{-1, 0}));
  EXPECT_EQ(f.eta0, m.alpha(1) + 1);
  EXPECT_EQ(f.size(), 4);
  EXPECT_EQ(m.nodes[f.node].flex, 0);
  EXPECT_EQ(m.nodes[f.node].coord, m.alpha(1));
  EXPECT_EQ(f.damping, (std::vector<double>{0, 0, 3, 0}));
  EXPECT_EQ(f.params.m_tip, 5);
  EXPECT_EQ(f.params.EI_w, 3e5);
  EXPECT_EQ(m.coords[f.eta0 + 1].initial, 0.2);
  // the payload's rotary inertia turns with the tip frame: a Fixed node after the body
  ASSERT_EQ(static_cast<int>(m.nodes.size()), f.node + 2);
  EXPECT_EQ(m.nodes.back().type, Node::Fixed);
  EXPECT_EQ(m.nodes.back().I.diagonal(), Vec3(1, 1, 2));   // Payload{m, J_z, J_x, J_y}
}

TEST(SpatialModelTest, RefusesWhatItCannotRepresentNamingTheKey) {
  const std::vector<std::pair<std::string, std::function<void(SystemDesc&)>>> cases = {
      {"units[1].joint.axis",
       [](SystemDesc& d) {
         d.units[1].joint.axis = {0, 0, 0};
       }},
      {"units[0].joint.axis",
       [](SystemDesc& d) {
         d.units[0].joint.axis = {0, NAN, 1};
       }},
      {"units[0].modes", [](SystemDesc& d) { d.units[0].modes = 1; }},   // telescopic: rigid so far
      {"units[0].longitudinal_modes", [](SystemDesc& d) { d.units[0].longitudinal_modes = 1; }},
      {"platform.longitudinal_modes", [](SystemDesc& d) { d.platform->longitudinal_modes = 1; }},
      {"platform.hub.inertia", [](SystemDesc& d) { d.platform->hub.inertia[0] = 0; }},
      {"environment.altitude", [](SystemDesc& d) { d.env.type = EnvType::Orbit, d.env.altitude = -7e6; }},
      {"environment.mu", [](SystemDesc& d) { d.env.type = EnvType::Orbit, d.env.mu = 0; }},
      {"environment.gravity", [](SystemDesc& d) { d.env.gravity = GravityModel::Uniform; }},
      {"platform", [](SystemDesc& d) { d.platform.reset(); }},
      {"units[0].payload.mass",
       [](SystemDesc& d) {
         d.units[0].payload = Payload{-1, 0};
       }},
      {"units[1].slewing.EI_w", [](SystemDesc& d) { d.units[1].modes_w = 1; }},
      {"units[1].modes_w", [](SystemDesc& d) { d.units[1].modes_w = -1; }},
      {"units[1].torsion_modes", [](SystemDesc& d) { d.units[1].torsion_modes = 2; }},
      {"units[1].slewing.GJ", [](SystemDesc& d) { d.units[1].torsion_modes = 1; }},
      {"units[1].slewing.stiffening", [](SystemDesc& d) { d.units[1].slewing.stiffening = 1; }},
      {"units[1].deflection.initial", [](SystemDesc& d) { d.units[1].deflection = {0.1}; }},
      {"units[1].twist.rate", [](SystemDesc& d) { d.units[1].twist_rate = {0.1}; }},
      {"units[0].modal_damping_w", [](SystemDesc& d) { d.units[0].modal_damping_w = {1}; }},
      {"platform.deflection_w.initial", [](SystemDesc& d) { d.platform->deflection_w = {0.1}; }},
  };
  for (const auto& [key, change] : cases) {
    SystemDesc d = free_scene();
    change(d);
    expect_refused(d, key);
  }
  // a yaw that is specified needs no inertia about the platform axis
  SystemDesc d = free_scene();
  d.platform->hub.inertia[0] = 0;
  d.platform->yaw.mode = CoordMode::Locked;
  EXPECT_NO_THROW(Model::build(d));
}

// A shape set past the kernel catalogue is refused by its key, the message naming the counts it holds.
TEST(SpatialModelTest, RefusesAShapeSetPastTheCatalogueNamingItsLargest) {
  SystemDesc d = free_scene();
  d.units[1].modes = generated::kMaxSpatialModes + 1;
  expect_refused(d, "units[1].modes");
  try {
    Model::build(d);
  } catch (const ModelError& e) {
    const std::string held = "modes 0.." + std::to_string(generated::kMaxSpatialModes) + ", modes_w 0.." +
                             std::to_string(generated::kMaxSpatialModesW) + ", torsion_modes 0.." +
                             std::to_string(generated::kMaxSpatialTorsionModes);
    EXPECT_NE(std::string(e.what()).find(held), std::string::npos) << e.what();
  }
}

// The coordinates' machinery is the planar model's (coordinates.hpp): the same checks of a
// coordinate's specification by the same keys, and the profiles, ranges and initial values carried.
TEST(SpatialModelTest, CoordinatesAreCheckedAndCarriedAsThePlanarModelDoes) {
  const std::vector<std::pair<std::string, std::function<void(SystemDesc&)>>> cases = {
      {"units[0].alpha.rate", [](SystemDesc& d) { d.units[0].alpha.rate = 0.1; }},   // locked: at rest
      {"units[1].alpha.ramps[0]",
       [](SystemDesc& d) {
         d.units[1].alpha.mode = CoordMode::Ramps;
         d.units[1].alpha.hi = 1;
         d.units[1].alpha.ramps = {Ramp{0, 2, 5}};   // reaches 5 rad, above the limit 1
       }},
      {"units[0].length.initial", [](SystemDesc& d) { d.units[0].length.initial = 20; }},   // beyond L_s + L_d
      {"base.s.initial", [](SystemDesc& d) { d.base.s.initial = 30; }},   // beyond L_p / 2
      {"platform.roll.ramps",
       [](SystemDesc& d) {
         d.platform->roll.ramps = {Ramp{0, 0.1, 1}};
       }},   // not mode: ramps
  };
  for (const auto& [key, change] : cases) {
    SystemDesc d = free_scene();
    change(d);
    expect_refused(d, key);
  }
  SystemDesc d = free_scene();
  d.units[1].alpha.mode = CoordMode::Ramps;
  d.units[1].alpha.initial = 0.2;
  d.units[1].alpha.ramps = {Ramp{1, 4, 0.5}};
  d.units[0].beta0 = 0.01;
  d.units[0].beta_rate0 = -0.02;
  const Model m = Model::build(d);
  double q = 0, qd = 0, qdd = 0;
  m.coords[m.alpha(1)].profile.eval(10, &q, &qd, &qdd);
  EXPECT_DOUBLE_EQ(q, 0.7);
  EXPECT_EQ(m.coords[m.alpha(1)].kind, CoordKind::Alpha);
  EXPECT_EQ(m.coords[m.beta(0)].initial, 0.01);
  EXPECT_EQ(m.coords[m.beta(0)].rate, -0.02);
  EXPECT_EQ(m.coords[m.length(0)].range.lo, 7.5);
  EXPECT_EQ(m.coords[m.length(0)].range.hi, 12.5);
  EXPECT_EQ(m.find("yaw"), 5);
}

TEST(SpatialModelTest, PlanarModelRefusesTheSpatialAdditions) {
  SystemDesc g;
  g.env.type = EnvType::Ground;
  g.env.gravity = GravityModel::None;
  g.units = {rod()};
  EXPECT_NO_THROW(flexsim::Model::build(g));
  const std::vector<std::pair<std::string, std::function<void(SystemDesc&)>>> cases = {
      {"model", [](SystemDesc& d) { d.model = ModelKind::Spatial; }},
      {"environment.type", [](SystemDesc& d) { d.env.type = EnvType::Free; }},
      {"units[0].joint.axis",
       [](SystemDesc& d) {
         d.units[0].joint.axis = {0, 1, 0};
       }},
      {"units[0].joint.axis",
       [](SystemDesc& d) {
         d.units[0].joint.axis = {0, 0, -1};
       }},
      {"units[0].modes_w", [](SystemDesc& d) { d.units[0].modes_w = 1; }},
      {"units[0].torsion_modes", [](SystemDesc& d) { d.units[0].torsion_modes = 1; }},
      {"units[0].slewing", [](SystemDesc& d) { d.units[0].slewing_w.EI_w = 1e6; }},
      {"units[0].deployable", [](SystemDesc& d) { d.units[0].deployable_w.GJ = 1e3; }},
      {"units[0].deflection_w", [](SystemDesc& d) { d.units[0].deflection_w_rate = {0}; }},
      {"units[0].twist", [](SystemDesc& d) { d.units[0].twist = {0}; }},
      {"units[0].modal_damping_w", [](SystemDesc& d) { d.units[0].modal_damping_w = {0}; }},
  };
  for (const auto& [key, change] : cases) {
    SystemDesc d = g;
    change(d);
    try {
      flexsim::Model::build(d);
      ADD_FAILURE() << "not refused: " << key;
    } catch (const flexsim::ModelError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(key + ": ", 0), 0u) << e.what();
    }
  }
  SystemDesc o = free_scene();   // an orbit scene with a hub, a free roll
  o.model = ModelKind::Planar;
  o.env.type = EnvType::Orbit;
  o.env.gravity = GravityModel::Gradient;
  o.platform->yaw = CoordSpec{};
  o.units = {rod()};
  o.platform->hub = Hub{};
  EXPECT_NO_THROW(flexsim::Model::build(o));
  for (const std::string key : {"platform.hub", "platform.roll", "platform.yaw", "platform.EI_w", "platform.modes_w",
                                "platform.deflection_w", "platform.modal_damping_w"}) {
    SystemDesc d = o;
    if (key == "platform.EI_w") d.platform->EI_w = 1e9;
    if (key == "platform.modes_w") d.platform->modes_w = 1;
    if (key == "platform.deflection_w") d.platform->deflection_w = {0};
    if (key == "platform.modal_damping_w") d.platform->modal_damping_w = {0};
    if (key == "platform.hub") d.platform->hub.mass = 10;
    if (key == "platform.roll") d.platform->roll.mode = CoordMode::Free;
    if (key == "platform.yaw") d.platform->yaw.initial = 0.1;
    try {
      flexsim::Model::build(d);
      ADD_FAILURE() << "not refused: " << key;
    } catch (const flexsim::ModelError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(key + ": ", 0), 0u) << e.what();
    }
  }
}

}   // namespace
}   // namespace flexsim::spatial

namespace flexsim::spatial {
namespace {

// A line mass turning about its own axis has no inertia to move: the recursion says which
// coordinate instead of dividing by D = 0.
TEST(SpatialModelTest, ACoordinateWithoutInertiaIsRefusedByName) {
  SystemDesc d;
  d.model = ModelKind::Spatial;
  d.env.type = EnvType::Ground;
  d.env.gravity = GravityModel::None;
  d.units = {rod(), rod()};
  d.units[1].joint.rotor_inertia = 0;
  d.units[1].joint.axis = {1, 0, 0};
  d.units[0].alpha.mode = d.units[1].alpha.mode = CoordMode::Free;
  const Model m = Model::build(d);
  Workspace ws(m);
  std::vector<double> q(m.n, 0.1), qd(m.n, 0.2), qdd(m.n);
  try {
    forward_dynamics(m, ws, q.data(), qd.data(), nullptr, nullptr, qdd.data(), nullptr);
    ADD_FAILURE() << "not refused";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("alpha_2"), std::string::npos) << e.what();
  }
  d.units[1].payload = Payload{1, 0};   // a payload inertia about x: now it moves
  d.units[1].payload->inertia_x = 2;
  const Model m2 = Model::build(d);
  Workspace ws2(m2);
  EXPECT_NO_THROW(forward_dynamics(m2, ws2, q.data(), qd.data(), nullptr, nullptr, qdd.data(), nullptr));
  EXPECT_TRUE(std::isfinite(qdd[1]));
}

}   // namespace
}   // namespace flexsim::spatial
