// Scene files (runtime/scene/scene.cpp, docs/scenes.md): the values a good scene gives, the error of
// every scene of the malformed corpus tests/scenes/bad/, and robustness on damaged text.
#include "flexsim/scene.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "flexsim/control.hpp"
#include "flexsim/kernels.hpp"
#include "flexsim/model.hpp"

namespace fs = std::filesystem;
using namespace flexsim;

namespace {

const fs::path kScenes = fs::path(FLEXSIM_SOURCE_DIR) / "tests" / "scenes";
constexpr double kDeg = 3.14159265358979323846 / 180;

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<fs::path> yaml_files(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() == ".yaml") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

/// The SceneError of parsing `text`; fails the test when it parses.
SceneError error_of(const std::string& text, const std::string& name = "test.yaml") {
  try {
    parse_scene(text, name);
  } catch (const SceneError& e) {
    return e;
  }
  ADD_FAILURE() << "parsed:\n" << text;
  return SceneError(name, "", 0, "(parsed)");
}

/// The 1-based lines where a key path (units[0].alpha.ramps[1]) occurs in YAML text, read
/// independently of the parser; empty when the text is not YAML or the path is not in it.
/// A key given twice yields both lines.
std::vector<int> key_lines(const std::string& text, const std::string& path) {
  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAll(text);
  } catch (const YAML::Exception&) {
    return {};
  }
  if (docs.empty()) return {};
  YAML::Node node = docs[0];
  std::vector<int> lines;
  std::stringstream parts(path);
  std::string part;
  while (std::getline(parts, part, '.')) {
    const std::string name = part.substr(0, part.find('['));
    if (!name.empty()) {
      if (!node.IsMap()) return {};
      lines.clear();
      YAML::Node next;
      for (const auto& kv : node) {
        if (kv.first.IsScalar() && kv.first.Scalar() == name) {
          if (lines.empty()) next = kv.second;
          lines.push_back(kv.first.Mark().line + 1);
        }
      }
      if (lines.empty()) return {};
      node = next;
    }
    for (std::size_t open = part.find('['); open != std::string::npos; open = part.find('[', open + 1)) {
      const std::size_t index = std::stoul(part.substr(open + 1));
      if (!node.IsSequence() || index >= node.size()) return {};
      node = node[index];
      lines = {node.Mark().line + 1};
    }
  }
  return lines;
}

const char* kSmallScene =
    "platform: {mass: 1000, length: 10, EI: 1e6, modes: 0}\n"
    "units:\n"
    "  - slewing: {mass: 20, length: 2, EI: 1e4}\n";

}   // namespace

// ---- good scenes ------------------------------------------------------------------------------

TEST(SceneGood, Case1GivesTheSystemInSIUnitsAndRadians) {
  const Scene s = load_scene((kScenes / "good" / "case1.yaml").string());
  const SystemDesc& d = s.system;
  EXPECT_EQ(d.name, "case1");
  EXPECT_EQ(d.env.type, EnvType::Orbit);
  EXPECT_EQ(d.env.gravity, GravityModel::Gradient);
  EXPECT_DOUBLE_EQ(d.env.altitude, 400e3);
  EXPECT_DOUBLE_EQ(d.env.theta0, 0);
  ASSERT_TRUE(d.platform.has_value());
  const PlatformDesc& p = *d.platform;
  EXPECT_DOUBLE_EQ(p.beam.m, 120000);
  EXPECT_DOUBLE_EQ(p.beam.L, 120);
  EXPECT_DOUBLE_EQ(p.beam.EI, 5.5e8);
  EXPECT_DOUBLE_EQ(p.beam.EA, 0);
  EXPECT_EQ(p.modes, 1);
  EXPECT_EQ(p.longitudinal_modes, 0);
  EXPECT_EQ(p.pitch.mode, CoordMode::Free);
  EXPECT_NEAR(p.pitch.initial, 0.5235987756, 1e-10);
  EXPECT_EQ(p.deflection, std::vector<double>{1.0});
  EXPECT_EQ(p.deflection_rate, std::vector<double>{0.0});
  EXPECT_EQ(d.base.s.mode, CoordMode::Locked);
  EXPECT_DOUBLE_EQ(d.base.s.initial, 60);
  EXPECT_DOUBLE_EQ(d.base.mass, 0);
  ASSERT_EQ(d.units.size(), 1u);
  const UnitDesc& u = d.units[0];
  EXPECT_FALSE(u.joint.rigid);
  EXPECT_DOUBLE_EQ(u.joint.mass, 20);
  EXPECT_DOUBLE_EQ(u.joint.rotor_inertia, 10);
  EXPECT_DOUBLE_EQ(u.joint.stiffness, 1e4);
  EXPECT_DOUBLE_EQ(u.slewing.m, 200);
  EXPECT_DOUBLE_EQ(u.slewing.L, 7.5);
  EXPECT_DOUBLE_EQ(u.slewing.EI, 5.5e5);
  ASSERT_TRUE(u.deployable.has_value());
  EXPECT_DOUBLE_EQ(u.deployable->L, 7.5);
  ASSERT_TRUE(u.payload.has_value());
  EXPECT_DOUBLE_EQ(u.payload->mass, 400);
  EXPECT_DOUBLE_EQ(u.payload->inertia, 0);
  EXPECT_EQ(u.alpha.mode, CoordMode::Locked);
  EXPECT_NEAR(u.alpha.initial, 50 * kDeg, 1e-15);
  EXPECT_EQ(u.length.mode, CoordMode::Locked);
  EXPECT_DOUBLE_EQ(u.length.initial, 10);
  EXPECT_DOUBLE_EQ(u.beta0, 0);
  EXPECT_DOUBLE_EQ(s.simulation.t_end, 600);
  EXPECT_DOUBLE_EQ(s.simulation.output_dt, 0.5);
  EXPECT_EQ(s.simulation.integrator, "bdf");
  EXPECT_DOUBLE_EQ(s.simulation.rtol, 1e-10);
  EXPECT_DOUBLE_EQ(s.simulation.atol_factor, 1);
  EXPECT_DOUBLE_EQ(s.simulation.max_step, 0);
  EXPECT_EQ(s.text, read_text(kScenes / "good" / "case1.yaml"));
  EXPECT_EQ(s.path, (kScenes / "good" / "case1.yaml").string());
}

TEST(SceneGood, GroundSceneTakesTheDefaults) {
  const Scene s = load_scene((kScenes / "good" / "ground_two_units.yaml").string());
  const SystemDesc& d = s.system;
  EXPECT_EQ(d.name, "ground_two_units");   // the file's stem
  EXPECT_EQ(d.env.type, EnvType::Ground);
  EXPECT_EQ(d.env.gravity, GravityModel::Uniform);
  EXPECT_DOUBLE_EQ(d.env.g, 9.81);
  EXPECT_FALSE(d.platform.has_value());
  ASSERT_EQ(d.units.size(), 2u);
  const UnitDesc& a = d.units[0];
  EXPECT_TRUE(a.joint.rigid);
  EXPECT_DOUBLE_EQ(a.joint.mass, 0);
  EXPECT_DOUBLE_EQ(a.joint.rotor_inertia, 0);
  EXPECT_EQ(a.modes, 0);
  EXPECT_FALSE(a.deployable.has_value());
  EXPECT_FALSE(a.payload.has_value());
  EXPECT_EQ(a.alpha.mode, CoordMode::Ramps);
  EXPECT_NEAR(a.alpha.initial, -90 * kDeg, 1e-15);
  ASSERT_EQ(a.alpha.ramps.size(), 2u);
  EXPECT_DOUBLE_EQ(a.alpha.ramps[1].t0, 6);
  EXPECT_DOUBLE_EQ(a.alpha.ramps[1].duration, 4);
  EXPECT_NEAR(a.alpha.ramps[1].delta, -45 * kDeg, 1e-15);
  const UnitDesc& b = d.units[1];
  EXPECT_TRUE(b.joint.rigid);
  EXPECT_DOUBLE_EQ(b.joint.mass, 2);
  EXPECT_EQ(b.modes, 2);
  EXPECT_EQ(b.deflection, (std::vector<double>{0.01, 0.0}));
  EXPECT_TRUE(b.deflection_rate.empty());
  EXPECT_EQ(b.modal_damping, (std::vector<double>{0.5, 0.5}));
  EXPECT_EQ(b.alpha.mode, CoordMode::Locked);
  EXPECT_DOUBLE_EQ(b.alpha.initial, 0);
  EXPECT_DOUBLE_EQ(s.simulation.t_end, 12);
  EXPECT_DOUBLE_EQ(s.simulation.output_dt, 1);
  EXPECT_EQ(s.simulation.integrator, "dopri5");
  EXPECT_DOUBLE_EQ(s.simulation.rtol, 1e-8);
}

TEST(SceneGood, EveryKindOfCoordinate) {
  const Scene s = load_scene((kScenes / "good" / "maneuver.yaml").string());
  const SystemDesc& d = s.system;
  EXPECT_EQ(d.name, "maneuver-1");
  EXPECT_DOUBLE_EQ(d.env.altitude, 500e3);
  EXPECT_NEAR(d.env.theta0, 10 * kDeg, 1e-15);
  const PlatformDesc& p = *d.platform;
  EXPECT_DOUBLE_EQ(p.beam.EA, 1e10);
  EXPECT_EQ(p.longitudinal_modes, 1);
  EXPECT_EQ(p.pitch.mode, CoordMode::Actuated);
  EXPECT_NEAR(p.pitch.initial, -90 * kDeg, 1e-15);
  EXPECT_NEAR(p.pitch.rate, 0.01 * kDeg, 1e-18);
  EXPECT_DOUBLE_EQ(p.pitch.force, 5);
  EXPECT_EQ(p.longitudinal, std::vector<double>{0.001});
  EXPECT_EQ(p.modal_damping, (std::vector<double>{0.0, 0.1}));
  EXPECT_DOUBLE_EQ(d.base.mass, 50);
  EXPECT_EQ(d.base.s.mode, CoordMode::Ramps);
  ASSERT_EQ(d.base.s.ramps.size(), 2u);
  EXPECT_DOUBLE_EQ(d.base.s.ramps[1].delta, -5.5);   // metres: no conversion
  const UnitDesc& u = d.units[0];
  EXPECT_DOUBLE_EQ(u.joint.damping, 2);
  EXPECT_DOUBLE_EQ(u.slewing.EA, 1e8);
  EXPECT_EQ(u.alpha.mode, CoordMode::Free);
  EXPECT_NEAR(u.alpha.rate, kDeg, 1e-15);
  EXPECT_EQ(u.length.mode, CoordMode::Ramps);
  EXPECT_DOUBLE_EQ(u.length.ramps[0].delta, 7.5);
  EXPECT_NEAR(u.beta0, kDeg, 1e-15);
  EXPECT_DOUBLE_EQ(u.payload->inertia, 3);
  EXPECT_EQ(s.simulation.integrator, "rk8");
  EXPECT_DOUBLE_EQ(s.simulation.atol_factor, 10);
  EXPECT_DOUBLE_EQ(s.simulation.max_step, 0.5);
}

TEST(SceneGood, ControlSection) {
  const Scene s = load_scene((kScenes / "good" / "controlled.yaml").string());
  ASSERT_TRUE(s.control.has_value());
  const ControlDesc& c = *s.control;
  EXPECT_DOUBLE_EQ(c.settling_time, 22.22);
  ASSERT_EQ(c.targets.size(), 3u);
  EXPECT_EQ(c.targets[0].coordinate, "pitch");
  EXPECT_NEAR(c.targets[0].desired.initial, -90 * kDeg, 1e-15);
  EXPECT_DOUBLE_EQ(c.targets[0].settling_time, 0);   // the section's
  EXPECT_TRUE(std::isinf(c.targets[0].u_max));
  EXPECT_EQ(c.targets[1].coordinate, "alpha_1");
  ASSERT_EQ(c.targets[1].desired.ramps.size(), 1u);
  EXPECT_NEAR(c.targets[1].desired.ramps[0].delta, 10 * kDeg, 1e-15);
  EXPECT_DOUBLE_EQ(c.targets[1].kp, 0.5);
  EXPECT_DOUBLE_EQ(c.targets[1].kv, 1.4);
  EXPECT_EQ(c.targets[2].coordinate, "length_1");
  EXPECT_DOUBLE_EQ(c.targets[2].desired.initial, 12);
  EXPECT_DOUBLE_EQ(c.targets[2].settling_time, 30);
  EXPECT_DOUBLE_EQ(c.targets[2].u_max, 500);
  EXPECT_FALSE(load_scene((kScenes / "good" / "case1.yaml").string()).control.has_value());
}

// control.shaping as read: the type, auto (no frequency) or a frequency in Hz, the damping when
// given, EI's vtol and its default (docs/scenes.md's table).
TEST(SceneGood, ControlShaping) {
  std::string text = read_text(fs::path(FLEXSIM_SOURCE_DIR) / "tests" / "scenes" / "shaping" / "slew.yaml");
  const auto with = [&](const std::string& shaping) {
    std::string t = text;
    t.replace(t.find("control:\n"), 9, "control:\n  shaping: " + shaping + "\n");
    return *parse_scene(t).control->shaping;
  };
  const ShapingDesc a = with("{type: zvd, mode: auto}");
  EXPECT_EQ(a.type, ShaperType::ZVD);
  EXPECT_FALSE(a.frequency_hz.has_value());
  EXPECT_FALSE(a.damping.has_value());
  const ShapingDesc b = with("{type: ei, mode: 1.25, damping: 0.02, vtol: 0.1}");
  EXPECT_EQ(b.type, ShaperType::EI);
  EXPECT_EQ(*b.frequency_hz, 1.25);
  EXPECT_EQ(*b.damping, 0.02);
  EXPECT_EQ(b.vtol, 0.1);
  EXPECT_EQ(with("{type: ei, mode: 2}").vtol, 0.05);
  EXPECT_EQ(with("{type: zv, mode: 2}").type, ShaperType::ZV);
  EXPECT_FALSE(load_scene((kScenes / "good" / "controlled.yaml").string()).control->shaping.has_value());
}

TEST(SceneGood, EveryGoodSceneBuilds) {
  const std::vector<fs::path> files = yaml_files(kScenes / "good");
  ASSERT_GE(files.size(), 4u);
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.string());
    try {
      const Scene s = load_scene(f.string());
      EXPECT_NO_THROW(Model::build(s.system));
    } catch (const SceneError& e) {
      ADD_FAILURE() << e.what();
    }
  }
}

TEST(SceneGood, NameDefaultsToTheFileStem) {
  EXPECT_EQ(parse_scene(kSmallScene, "some/dir/arm-3.yaml").system.name, "arm-3");
  EXPECT_EQ(parse_scene(kSmallScene).path, "<string>");
}

TEST(SceneGood, OutputSection) {
  const Scene d = parse_scene(kSmallScene);
  EXPECT_EQ(d.output.geometry_points, 16);
  EXPECT_EQ(d.output.frame, GeometryFrame::Lvlh);
  EXPECT_FALSE(d.output.full);
  const Scene s = parse_scene(std::string(kSmallScene) + "output: {geometry_points: 0, frame: inertial, full: true}\n");
  EXPECT_EQ(s.output.geometry_points, 0);
  EXPECT_EQ(s.output.frame, GeometryFrame::Inertial);
  EXPECT_TRUE(s.output.full);
  EXPECT_EQ(error_of(std::string(kSmallScene) + "output: {geometry_points: 1}\n").key, "output.geometry_points");
  EXPECT_EQ(error_of(std::string(kSmallScene) + "output: {geometry_points: 2.5}\n").key, "output.geometry_points");
  EXPECT_EQ(error_of(std::string(kSmallScene) + "output: {frame: lvhl}\n").key, "output.frame");
  EXPECT_EQ(error_of(std::string(kSmallScene) + "output: {points: 3}\n").key, "output.points");
}

// ---- a planar scene's SystemDesc, every field -------------------------------------------------

namespace {

/// Every field of a SystemDesc as of 17ea051 (the spatial ones of that commit among them), one
/// `path = value` a line (%.17g), so that two parses compare field by field.  The fields added
/// since are left to their own test (SpatialFieldsOfAPlanarSceneStayAtTheirDefaults).
class Dump {
 public:
  void add(const std::string& k, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    text += k + " = " + buf + "\n";
  }
  void add(const std::string& k, const std::vector<double>& v) {
    for (std::size_t i = 0; i < v.size(); ++i) add(k + "[" + std::to_string(i) + "]", v[i]);
    add(k + ".size", static_cast<double>(v.size()));
  }
  void segment(const std::string& k, const Segment& s) {
    add(k + ".m", s.m), add(k + ".L", s.L), add(k + ".EI", s.EI), add(k + ".EA", s.EA);
    add(k + ".stiffening", s.stiffening);
  }
  void coordinate(const std::string& k, const CoordSpec& c) {
    add(k + ".mode", static_cast<double>(c.mode)), add(k + ".initial", c.initial), add(k + ".rate", c.rate);
    add(k + ".force", c.force), add(k + ".lo", c.lo), add(k + ".hi", c.hi);
    for (const auto& [name, ramps] : {std::pair{"ramps", &c.ramps}, std::pair{"rate_ramps", &c.rate_ramps}}) {
      for (std::size_t i = 0; i < ramps->size(); ++i) {
        const Ramp& r = (*ramps)[i];
        add(k + "." + name + "[" + std::to_string(i) + "]", {r.t0, r.duration, r.delta});
      }
    }
  }
  std::string text;
};

std::string planar_fields(const SystemDesc& d) {
  Dump o;
  o.text = "name = " + d.name + "\n";
  o.add("model", static_cast<double>(d.model)), o.add("solver", static_cast<double>(d.solver));
  const Environment& e = d.env;
  o.add("env.type", static_cast<double>(e.type)), o.add("env.altitude", e.altitude);
  o.add("env.gravity", static_cast<double>(e.gravity)), o.add("env.g", e.g), o.add("env.mu", e.mu);
  o.add("env.earth_radius", e.earth_radius), o.add("env.theta0", e.theta0);
  if (d.platform) {
    const PlatformDesc& p = *d.platform;
    o.segment("platform.beam", p.beam);
    o.add("platform.modes", p.modes), o.add("platform.longitudinal_modes", p.longitudinal_modes);
    o.coordinate("platform.pitch", p.pitch), o.coordinate("platform.roll", p.roll), o.coordinate("platform.yaw", p.yaw);
    o.add("platform.hub", {p.hub.mass, p.hub.inertia[0], p.hub.inertia[1], p.hub.inertia[2]});
    o.add("platform.deflection", p.deflection), o.add("platform.deflection_rate", p.deflection_rate);
    o.add("platform.longitudinal", p.longitudinal), o.add("platform.longitudinal_rate", p.longitudinal_rate);
    o.add("platform.modal_damping", p.modal_damping);
  }
  o.coordinate("base.s", d.base.s), o.add("base.mass", d.base.mass);
  for (std::size_t k = 0; k < d.units.size(); ++k) {
    const UnitDesc& u = d.units[k];
    const std::string n = "units[" + std::to_string(k) + "]";
    o.add(n + ".joint", {u.joint.mass, u.joint.rotor_inertia, u.joint.rigid ? 1.0 : 0.0, u.joint.stiffness,
                         u.joint.damping, u.joint.axis[0], u.joint.axis[1], u.joint.axis[2]});
    o.segment(n + ".slewing", u.slewing);
    if (u.deployable) o.segment(n + ".deployable", *u.deployable);
    o.add(n + ".modes", u.modes), o.add(n + ".longitudinal_modes", u.longitudinal_modes);
    if (u.payload)
      o.add(n + ".payload", {u.payload->mass, u.payload->inertia, u.payload->inertia_x, u.payload->inertia_y});
    o.coordinate(n + ".alpha", u.alpha), o.coordinate(n + ".length", u.length);
    o.add(n + ".deflection", u.deflection), o.add(n + ".deflection_rate", u.deflection_rate);
    o.add(n + ".longitudinal", u.longitudinal), o.add(n + ".longitudinal_rate", u.longitudinal_rate);
    o.add(n + ".beta", {u.beta0, u.beta_rate0});
    o.add(n + ".modal_damping", u.modal_damping);
  }
  return o.text;
}

/// The planar scenes of the source tree: scenes/ (not scenes/spatial/) and tests/scenes/good/.
std::vector<fs::path> planar_scene_files() {
  std::vector<fs::path> files = yaml_files(kScenes / "good");
  const fs::path top = fs::path(FLEXSIM_SOURCE_DIR) / "scenes";
  for (const fs::path& dir : {top, top / "stress"}) {
    for (const fs::path& f : yaml_files(dir)) {   // (scenes/station_arm.yaml is a spatial scene)
      if (load_scene(f.string()).system.model == ModelKind::Planar) files.push_back(f);
    }
  }
  return files;
}

/// FNV-1a, 64 bits, in hex: a short fingerprint of a dump.
std::string fingerprint(const std::string& text) {
  unsigned long long h = 14695981039346656037ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", h);
  return buf;
}

}   // namespace

// tests/scenes/planar_systems.txt holds the fingerprint of planar_fields() of every planar scene
// as the parser gave it before the spatial keys (written by this test with
// FLEXSIM_WRITE_PLANAR_SYSTEMS=1 at 17ea051, the parser of that commit).
TEST(SceneGood, PlanarScenesGiveTheSystemTheyGaveBeforeTheSpatialKeys) {
  std::string all;
  for (const fs::path& f : planar_scene_files()) {
    const std::string dump = planar_fields(load_scene(f.string()).system);
    all += fs::relative(f, FLEXSIM_SOURCE_DIR).string() + " " + fingerprint(dump) + "\n";
    if (f.filename() == "case1.yaml") all += dump;   // one in full, to read where a field moved
  }
  const fs::path golden = kScenes / "planar_systems.txt";
  if (std::getenv("FLEXSIM_WRITE_PLANAR_SYSTEMS")) std::ofstream(golden, std::ios::binary) << all;
  EXPECT_EQ(all, read_text(golden));
}

// ---- spatial scenes ---------------------------------------------------------------------------

namespace {

/// Every spatial key with a value of its own (read_scene: flexible bodies no model builds yet).
const char* kEverySpatialKey = R"(model: spatial
environment: {type: free}
platform:
  mass: 1000
  length: 10
  EI: 1e6
  EI_w: 2e6
  modes: 2
  modes_w: 1
  deflection_w: {initial: [0.25], rate: [0.5]}
  modal_damping_w: [3]
  roll: {initial_deg: 2, mode: locked}
  yaw: {initial_deg: -3, mode: actuated, torque: 7}
  hub: {mass: 40, inertia: [11, 12, 13]}
base: {s: {initial: 1}}
units:
  - joint: {axis: [0, 3, 4]}
    slewing: {mass: 20, length: 2, EI: 1e4, EI_w: 3e4, GJ: 5e3, torsional_inertia: 0.125}
    deployable: {mass: 10, length: 1.5, EI: 2e4, EI_w: 4e4, GJ: 6e3, torsional_inertia: 0.0625}
    length: {initial: 3}
    modes: 1
    modes_w: 2
    torsion_modes: 1
    deflection_w: {initial: [0.01, 0.02], rate: [0.03, 0.04]}
    twist: {initial: [0.05], rate: [0.06]}
    modal_damping_w: [0.7, 0.8]
    payload: {mass: 4, inertia: [0.5, 0.75, 1.5]}
  - joint: {axis: y}
    slewing: {mass: 20, length: 2, EI: 1e4}
    payload: {mass: 4, inertia: 2.5}
)";

struct Field {
  const char* key;   ///< the scene key
  double expected;   ///< its value in SystemDesc (SI, radians)
  double (*get)(const SystemDesc&);   ///< the field
};

const PlatformDesc& platform(const SystemDesc& d) { return *d.platform; }
const UnitDesc& unit(const SystemDesc& d, int k) { return d.units[k]; }

const Field kSpatialFields[] = {
    {"model", 1, [](const SystemDesc& d) { return double(d.model); }},
    {"environment.type", double(EnvType::Free), [](const SystemDesc& d) { return double(d.env.type); }},
    {"environment.gravity (default)", double(GravityModel::None),
     [](const SystemDesc& d) { return double(d.env.gravity); }},
    {"platform.EI_w", 2e6, [](const SystemDesc& d) { return platform(d).EI_w; }},
    {"platform.modes_w", 1, [](const SystemDesc& d) { return double(platform(d).modes_w); }},
    {"platform.deflection_w.initial", 0.25, [](const SystemDesc& d) { return platform(d).deflection_w.at(0); }},
    {"platform.deflection_w.rate", 0.5, [](const SystemDesc& d) { return platform(d).deflection_w_rate.at(0); }},
    {"platform.modal_damping_w", 3, [](const SystemDesc& d) { return platform(d).modal_damping_w.at(0); }},
    {"platform.roll.initial_deg", 2 * kDeg, [](const SystemDesc& d) { return platform(d).roll.initial; }},
    {"platform.roll.mode", double(CoordMode::Locked),
     [](const SystemDesc& d) { return double(platform(d).roll.mode); }},
    {"platform.yaw.initial_deg", -3 * kDeg, [](const SystemDesc& d) { return platform(d).yaw.initial; }},
    {"platform.yaw.torque", 7, [](const SystemDesc& d) { return platform(d).yaw.force; }},
    {"platform.hub.mass", 40, [](const SystemDesc& d) { return platform(d).hub.mass; }},
    {"platform.hub.inertia[0]", 11, [](const SystemDesc& d) { return platform(d).hub.inertia[0]; }},
    {"platform.hub.inertia[1]", 12, [](const SystemDesc& d) { return platform(d).hub.inertia[1]; }},
    {"platform.hub.inertia[2]", 13, [](const SystemDesc& d) { return platform(d).hub.inertia[2]; }},
    {"units[0].joint.axis[0]", 0, [](const SystemDesc& d) { return unit(d, 0).joint.axis[0]; }},
    {"units[0].joint.axis[1] (normalised)", 0.6, [](const SystemDesc& d) { return unit(d, 0).joint.axis[1]; }},
    {"units[0].joint.axis[2] (normalised)", 0.8, [](const SystemDesc& d) { return unit(d, 0).joint.axis[2]; }},
    {"units[0].slewing.EI_w", 3e4, [](const SystemDesc& d) { return unit(d, 0).slewing_w.EI_w; }},
    {"units[0].slewing.GJ", 5e3, [](const SystemDesc& d) { return unit(d, 0).slewing_w.GJ; }},
    {"units[0].slewing.torsional_inertia", 0.125,
     [](const SystemDesc& d) { return unit(d, 0).slewing_w.torsional_inertia; }},
    {"units[0].deployable.EI_w", 4e4, [](const SystemDesc& d) { return unit(d, 0).deployable_w.EI_w; }},
    {"units[0].deployable.GJ", 6e3, [](const SystemDesc& d) { return unit(d, 0).deployable_w.GJ; }},
    {"units[0].deployable.torsional_inertia", 0.0625,
     [](const SystemDesc& d) { return unit(d, 0).deployable_w.torsional_inertia; }},
    {"units[0].modes_w", 2, [](const SystemDesc& d) { return double(unit(d, 0).modes_w); }},
    {"units[0].torsion_modes", 1, [](const SystemDesc& d) { return double(unit(d, 0).torsion_modes); }},
    {"units[0].deflection_w.initial[1]", 0.02, [](const SystemDesc& d) { return unit(d, 0).deflection_w.at(1); }},
    {"units[0].deflection_w.rate[1]", 0.04, [](const SystemDesc& d) { return unit(d, 0).deflection_w_rate.at(1); }},
    {"units[0].twist.initial", 0.05, [](const SystemDesc& d) { return unit(d, 0).twist.at(0); }},
    {"units[0].twist.rate", 0.06, [](const SystemDesc& d) { return unit(d, 0).twist_rate.at(0); }},
    {"units[0].modal_damping_w[1]", 0.8, [](const SystemDesc& d) { return unit(d, 0).modal_damping_w.at(1); }},
    {"units[0].payload.inertia[0]", 0.5, [](const SystemDesc& d) { return unit(d, 0).payload->inertia_x; }},
    {"units[0].payload.inertia[1]", 0.75, [](const SystemDesc& d) { return unit(d, 0).payload->inertia_y; }},
    {"units[0].payload.inertia[2]", 1.5, [](const SystemDesc& d) { return unit(d, 0).payload->inertia; }},
    // defaults
    {"platform.pitch.mode (default)", double(CoordMode::Free),
     [](const SystemDesc& d) { return double(platform(d).pitch.mode); }},
    {"units[1].joint.axis[1] (y)", 1, [](const SystemDesc& d) { return unit(d, 1).joint.axis[1]; }},
    {"units[1].modes_w (default: modes)", 0, [](const SystemDesc& d) { return double(unit(d, 1).modes_w); }},
    {"units[1].torsion_modes (default)", 0, [](const SystemDesc& d) { return double(unit(d, 1).torsion_modes); }},
    {"units[1].slewing.EI_w (default: EI)", 1e4, [](const SystemDesc& d) { return unit(d, 1).slewing_w.EI_w; }},
    {"units[1].payload.inertia: J_x = the number", 2.5,
     [](const SystemDesc& d) { return unit(d, 1).payload->inertia_x; }},
    {"units[1].payload.inertia: J_y = the number", 2.5,
     [](const SystemDesc& d) { return unit(d, 1).payload->inertia_y; }},
    {"units[1].payload.inertia: J_z = the number", 2.5,
     [](const SystemDesc& d) { return unit(d, 1).payload->inertia; }},
};

/// The scene key path of a spatial_scene_keys() entry for unit 0.
std::string unit0(std::string key) {
  const std::size_t at = key.find("units[k]");
  if (at != std::string::npos) key.replace(at, 8, "units[0]");
  return key;
}

/// A scene whose `key` (a spatial_scene_keys() path, unit 0) holds `value`, the rest planar.
std::string planar_scene_with(const std::string& key, const std::string& value) {
  const std::string leaf = key.substr(key.rfind('.') + 1);
  std::string unit = "  - slewing: {mass: 20, length: 2, EI: 1e4}\n";
  std::string platform = "platform: {mass: 1000, length: 10, EI: 1e6, modes: 0}\n";
  if (key.rfind("platform.", 0) == 0)
    platform = "platform: {mass: 1000, length: 10, EI: 1e6, modes: 0, " + leaf + ": " + value + "}\n";
  if (key == "units[0]." + leaf) unit += "    " + leaf + ": " + value + "\n";
  if (key == "units[0].joint." + leaf) unit += "    joint: {" + leaf + ": " + value + "}\n";
  if (key == "units[0].slewing." + leaf)
    unit = "  - slewing: {mass: 20, length: 2, EI: 1e4, " + leaf + ": " + value + "}\n";
  if (key == "units[0].deployable." + leaf) {
    unit += "    deployable: {mass: 10, length: 1.5, EI: 1e4, " + leaf + ": " + value + "}\n    length: {initial: 3}\n";
  }
  return platform + "units:\n" + unit;
}

}   // namespace

TEST(SceneSpatial, EveryKeyGoesToItsField) {
  const SystemDesc d = read_scene(kEverySpatialKey).system;
  ASSERT_TRUE(d.platform.has_value());
  ASSERT_EQ(d.units.size(), 2u);
  for (const Field& f : kSpatialFields) {
    SCOPED_TRACE(f.key);
    EXPECT_NEAR(f.get(d), f.expected, 1e-15 * std::abs(f.expected));
  }
  // the planar keys beside them, as a planar scene reads them
  EXPECT_DOUBLE_EQ(d.platform->beam.EI, 1e6);
  EXPECT_EQ(d.platform->modes, 2);
  EXPECT_DOUBLE_EQ(d.base.s.initial, 1);
  // and the model's checks build all of it (a flexible platform, a flexible telescopic unit)
  EXPECT_NO_THROW(parse_scene(kEverySpatialKey, "all.yaml"));
}

TEST(SceneSpatial, DefaultsOfASpatialScene) {
  const SystemDesc d = parse_scene(
                           "model: spatial\nenvironment: {type: free}\nplatform: {mass: 1000, length: 10, EI: 1e6, "
                           "modes: 0, hub: {inertia: [1, 0, 0]}}\n"
                           "units:\n  - slewing: {mass: 20, length: 2, EI: 1e4}\n")
                           .system;
  EXPECT_EQ(d.platform->roll.mode, CoordMode::Free);   // roll and yaw free, as pitch
  EXPECT_EQ(d.platform->yaw.mode, CoordMode::Free);
  EXPECT_EQ(d.platform->pitch.mode, CoordMode::Free);
  EXPECT_DOUBLE_EQ(d.platform->EI_w, 1e6);   // EI_w = EI
  EXPECT_DOUBLE_EQ(d.platform->hub.mass, 0);
  EXPECT_EQ(d.base.s.mode, CoordMode::Locked);
  EXPECT_EQ(d.units[0].joint.axis, (std::array<double, 3>{0, 0, 1}));   // z
  EXPECT_DOUBLE_EQ(d.units[0].slewing_w.EI_w, 1e4);
  EXPECT_EQ(d.env.gravity, GravityModel::None);
  const SystemDesc w = read_scene(
                           "model: spatial\nenvironment: {type: ground}\nunits:\n  - slewing: {mass: 20, length: 2, "
                           "EI: 1e4}\n    modes: 3\n")
                           .system;
  EXPECT_EQ(w.units[0].modes_w, 3);   // modes_w = modes
  const SystemDesc x =
      read_scene(
          "model: spatial\nenvironment: {type: ground}\nunits:\n  - slewing: {mass: 20, length: 2, EI: 1e4}\n"
          "    joint: {axis: x}\n  - slewing: {mass: 20, length: 2, EI: 1e4}\n    joint: {axis: [0, 0, -1e300]}\n")
          .system;
  EXPECT_EQ(x.units[0].joint.axis, (std::array<double, 3>{1, 0, 0}));
  EXPECT_EQ(x.units[1].joint.axis, (std::array<double, 3>{0, 0, -1}));   // normalised without overflow
}

// A planar scene's spatial fields stay at SystemDesc's defaults (roll and yaw locked at 0, no
// hub, axis z, nothing of w or twist), so the planar model sees what it saw before them.
TEST(SceneSpatial, SpatialFieldsOfAPlanarSceneStayAtTheirDefaults) {
  const UnitDesc u0{};
  const PlatformDesc p0{};
  for (const fs::path& f : planar_scene_files()) {
    SCOPED_TRACE(f.string());
    const SystemDesc d = load_scene(f.string()).system;
    EXPECT_EQ(d.model, ModelKind::Planar);
    if (d.platform) {
      EXPECT_EQ(d.platform->EI_w, p0.EI_w);
      EXPECT_EQ(d.platform->modes_w, p0.modes_w);
      EXPECT_TRUE(d.platform->deflection_w.empty() && d.platform->deflection_w_rate.empty() &&
                  d.platform->modal_damping_w.empty());
    }
    for (const UnitDesc& u : d.units) {
      EXPECT_EQ(u.modes_w, u0.modes_w);
      EXPECT_EQ(u.torsion_modes, u0.torsion_modes);
      for (const SegmentW* s : {&u.slewing_w, &u.deployable_w}) {
        EXPECT_EQ(s->EI_w, 0);
        EXPECT_EQ(s->GJ, 0);
        EXPECT_EQ(s->torsional_inertia, 0);
      }
      EXPECT_TRUE(u.deflection_w.empty() && u.deflection_w_rate.empty() && u.twist.empty() && u.twist_rate.empty() &&
                  u.modal_damping_w.empty());
    }
  }
}

TEST(SceneSpatial, EverySpatialKeyIsRefusedInAPlanarSceneByName) {
  const std::vector<std::string> keys = spatial_scene_keys();
  EXPECT_EQ(keys.size(), 19u);
  for (const std::string& k : keys) {
    const std::string key = unit0(k);
    SCOPED_TRACE(key);
    const std::string leaf = key.substr(key.rfind('.') + 1);
    const std::string value =
        leaf == "hub" || leaf == "roll" || leaf == "yaw" || leaf == "deflection_w" || leaf == "twist" ? "{}"
        : leaf == "modal_damping_w"                                                                   ? "[]"
        : leaf == "axis"                                                                              ? "z"
        : leaf == "torsion_modes"                                                                     ? "0"
                                                                                                      : "1";
    const std::string text = planar_scene_with(key, value);
    const SceneError e = error_of(text);
    EXPECT_EQ(e.key, key) << e.what() << "\n" << text;
    EXPECT_EQ(e.reason, "only in spatial scenes (model: spatial)");
    EXPECT_NO_THROW(read_scene("model: spatial\n" + text)) << text;   // and read in a spatial one
  }
}

TEST(SceneSpatial, PeersChainIsIssue25sState) {
  const SystemDesc d =
      load_scene((fs::path(FLEXSIM_SOURCE_DIR) / "scenes" / "spatial" / "peers_chain_10.yaml").string()).system;
  ASSERT_EQ(d.units.size(), 10u);
  EXPECT_EQ(d.env.type, EnvType::Ground);
  EXPECT_EQ(d.env.gravity, GravityModel::None);
  for (int k = 1; k <= 10; ++k) {
    SCOPED_TRACE(k);
    const UnitDesc& u = d.units[k - 1];
    EXPECT_EQ(u.joint.axis, (k % 2 ? std::array<double, 3>{0, 0, 1} : std::array<double, 3>{0, 1, 0}));
    EXPECT_EQ(u.slewing.m, 200);
    EXPECT_EQ(u.slewing.L, 7.5);
    EXPECT_FALSE(u.payload.has_value());
    EXPECT_TRUE(u.joint.rigid && u.joint.mass == 0 && u.joint.rotor_inertia == 0);
    EXPECT_EQ(u.alpha.mode, CoordMode::Actuated);
    EXPECT_NEAR(u.alpha.initial, 0.1 * std::sin(k), 1e-16);   // degrees to radians: a few ulp
    EXPECT_NEAR(u.alpha.rate, 0.2 * std::cos(k), 1e-16);
    EXPECT_EQ(u.alpha.force, 10 * std::sin(2 * k));
  }
}

// Every scene file of the source tree loads (scenes/ and its folders: stress/, spatial/).
TEST(SceneFiles, EveryFileUnderScenesLoads) {
  int spatial = 0, n = 0;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(fs::path(FLEXSIM_SOURCE_DIR) / "scenes")) {
    if (e.path().extension() != ".yaml" || e.path().filename() == "arm_1000.yaml") continue;   // arm_100 stands for it
    SCOPED_TRACE(e.path().string());
    try {
      spatial += load_scene(e.path().string()).system.model == ModelKind::Spatial;
      ++n;
    } catch (const SceneError& error) {
      ADD_FAILURE() << error.what();
    }
  }
  EXPECT_GE(n, 26);
  EXPECT_GE(spatial, 4);
}

// docs/scenes.md's table of the spatial keys names exactly spatial_scene_keys().
TEST(SceneSpatial, DocsTableNamesTheParsersSpatialKeys) {
  std::vector<std::string> documented;
  bool in_section = false;
  for (std::istringstream lines(read_text(fs::path(FLEXSIM_SOURCE_DIR) / "docs" / "scenes.md")); !lines.eof();) {
    std::string line;
    std::getline(lines, line);
    if (line.rfind("## ", 0) == 0) in_section = line == "## Spatial scenes";
    if (!in_section || line.rfind("| `", 0) != 0) continue;
    const std::size_t end = line.find('`', 3);
    const std::string key = line.substr(3, end - 3);
    if (key.find('.') != std::string::npos) documented.push_back(key);
  }
  std::vector<std::string> keys = spatial_scene_keys();
  std::sort(keys.begin(), keys.end());
  std::sort(documented.begin(), documented.end());
  EXPECT_EQ(documented, keys);
}

// The spatial examples of README.md ("A scene") and docs/scenes.md ("Spatial scenes") load.
TEST(SceneSpatial, TheDocsExamplesLoad) {
  int n = 0;
  for (const char* doc : {"README.md", "docs/scenes.md"}) {
    const std::string text = read_text(fs::path(FLEXSIM_SOURCE_DIR) / doc);
    for (std::size_t at = text.find("```yaml\n"); at != std::string::npos; at = text.find("```yaml\n", at + 1)) {
      const std::size_t begin = at + 8, end = text.find("```", begin);
      const std::string block = text.substr(begin, end - begin);
      if (block.rfind("model: spatial", 0) != 0) continue;
      SCOPED_TRACE(std::string(doc) + "\n" + block);
      EXPECT_NO_THROW(parse_scene(block, doc));
      ++n;
    }
  }
  EXPECT_EQ(n, 2);
}

// ---- messages ---------------------------------------------------------------------------------

TEST(SceneErrors, MessageIsFileLineKeyReason) {
  const SceneError e = error_of(std::string(kSmallScene) + "simulation: {rtol: 2}\n", "x.yaml");
  EXPECT_STREQ(e.what(), "x.yaml:4: simulation.rtol: must be in (0, 0.1]");
  EXPECT_EQ(e.file, "x.yaml");
  EXPECT_EQ(e.key, "simulation.rtol");
  EXPECT_EQ(e.line, 4);
  EXPECT_EQ(e.reason, "must be in (0, 0.1]");
}

TEST(SceneErrors, LineIsOmittedWhenUnknown) {
  const SceneError e = error_of("units: []\n", "x.yaml");   // orbit scene without a platform
  EXPECT_STREQ(e.what(), "x.yaml: platform: an orbit scene needs a platform");
  EXPECT_EQ(e.line, 0);
}

TEST(SceneErrors, UnknownKeySuggestsTheClosestOne) {
  const SceneError e = error_of(
      "platform: {mass: 1000, length: 10, EI: 1e6, modes: 0}\n"
      "units:\n"
      "  - slewing: {mass: 20, lenght: 2, EI: 1e4}\n");
  EXPECT_EQ(e.key, "units[0].slewing.lenght");
  EXPECT_EQ(e.line, 3);
  EXPECT_NE(e.reason.find("did you mean `length`?"), std::string::npos) << e.reason;
  const SceneError far = error_of(std::string(kSmallScene) + "simulation: {speed: 2}\n");
  EXPECT_NE(far.reason.find("t_end, output_dt, integrator"), std::string::npos) << far.reason;
}

TEST(SceneErrors, AnglesAndLengthsNameTheKeyTheyExpect) {
  const SceneError e = error_of(std::string(kSmallScene) + "    alpha: {initial: 1}\n");
  EXPECT_EQ(e.key, "units[0].alpha.initial");
  EXPECT_NE(e.reason.find("initial_deg"), std::string::npos) << e.reason;
  const SceneError f = error_of(std::string(kSmallScene) + "base: {s: {initial_deg: 1}}\n");
  EXPECT_EQ(f.key, "base.s.initial_deg");
  EXPECT_NE(f.reason.find("`initial` (m)"), std::string::npos) << f.reason;
}

TEST(SceneFile, SolverIsReadAndAutoIsTheArticulatedOne) {
  const std::string base =
      "environment: {type: ground, gravity: none}\nunits:\n  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}\n";
  EXPECT_EQ(parse_scene(base).system.solver, Solver::Auto);
  EXPECT_EQ(Model::build(parse_scene(base).system).solver, Solver::Articulated);
  EXPECT_EQ(Model::build(parse_scene(base + "simulation: {solver: multipliers}\n").system).solver, Solver::Multipliers);
  EXPECT_EQ(Model::build(parse_scene(base + "simulation: {solver: articulated}\n").system).solver, Solver::Articulated);
}

TEST(SceneFile, StiffeningAndRateRampsAreRead) {
  // the spin-up beam: stiffening on the slewing segment, alpha by a rate ramp in deg/s
  const Scene sc = load_scene(std::string(FLEXSIM_SOURCE_DIR) + "/scenes/spinup_beam.yaml");
  const UnitDesc& u = sc.system.units[0];
  EXPECT_EQ(u.slewing.stiffening, 1.0);
  EXPECT_EQ(u.alpha.mode, CoordMode::Ramps);
  EXPECT_TRUE(u.alpha.ramps.empty());
  ASSERT_EQ(u.alpha.rate_ramps.size(), 1u);
  EXPECT_DOUBLE_EQ(u.alpha.rate_ramps[0].t0, 0);
  EXPECT_DOUBLE_EQ(u.alpha.rate_ramps[0].duration, 15);
  EXPECT_NEAR(u.alpha.rate_ramps[0].delta, 6.0, 1e-14);   // 343.774... deg/s = 6 rad/s
  // off unless asked for, on every member
  const Scene p = parse_scene(std::string(kSmallScene));
  EXPECT_EQ(p.system.units[0].slewing.stiffening, 0.0);
  EXPECT_EQ(p.system.platform->beam.stiffening, 0.0);
}

TEST(SceneErrors, DuplicateKeyPointsAtTheSecondOne) {
  const SceneError e = error_of(std::string(kSmallScene) + "simulation:\n  t_end: 5\n  t_end: 6\n");
  EXPECT_EQ(e.key, "simulation.t_end");
  EXPECT_EQ(e.line, 6);
  EXPECT_NE(e.reason.find("line 5"), std::string::npos) << e.reason;
}

// exp-adams takes fixed steps of max_step: without one the scene names the integrator's key
TEST(SceneErrors, AFixedStepIntegratorNeedsMaxStep) {
  const SceneError e = error_of(std::string(kSmallScene) + "simulation:\n  integrator: exp-adams\n");
  EXPECT_EQ(e.key, "simulation.integrator");
  EXPECT_EQ(e.line, 5);
  EXPECT_NE(e.reason.find("max_step"), std::string::npos) << e.reason;
  const Scene ok = parse_scene(std::string(kSmallScene) + "simulation: {integrator: exp-adams, max_step: 0.01}\n");
  EXPECT_EQ(ok.simulation.integrator, "exp-adams");
  EXPECT_DOUBLE_EQ(ok.simulation.max_step, 0.01);
  EXPECT_EQ(ok.simulation.max_local_error, kExpAdamsMaxLocalError);
  // the bound of its local error estimate: > 0
  const Scene bound = parse_scene(std::string(kSmallScene) +
                                  "simulation: {integrator: exp-adams, max_step: 0.01, max_local_error: 1e-6}\n");
  EXPECT_EQ(bound.simulation.max_local_error, 1e-6);
  const SceneError zero = error_of(std::string(kSmallScene) + "simulation: {max_local_error: 0}\n");
  EXPECT_EQ(zero.key, "simulation.max_local_error");
  EXPECT_NE(zero.reason.find("> 0"), std::string::npos) << zero.reason;
}

TEST(SceneErrors, ModelChecksCarryTheSceneKeyAndLine) {
  // Model::build says units[0].alpha.rate; the file says rate_deg
  const SceneError e = error_of(std::string(kSmallScene) + "    alpha:\n      rate_deg: 3\n");
  EXPECT_EQ(e.key, "units[0].alpha.rate_deg");
  EXPECT_EQ(e.line, 5);
  // a key that is not in the file takes the line of its closest enclosing key
  const SceneError f = error_of(
      "platform: {mass: 1000, length: 10, EI: 1e6, modes: 0}\n"
      "units:\n"
      "  - slewing: {mass: 20, length: 2, EI: 1e4}\n"
      "    deployable: {mass: 20, length: 2, EI: 1e4}\n"
      "    length:\n"
      "      initial: 3\n"
      "      mode: ramps\n"
      "      ramps:\n"
      "        - [0, 1, 0.5]\n"
      "        - [2, 0, 0.5]\n");
  EXPECT_EQ(f.key, "units[0].length.ramps[1]");
  EXPECT_EQ(f.line, 10);
  EXPECT_EQ(f.reason, "duration must be > 0");
}

// Mode counts beyond the catalogue are built on demand (kernels_ondemand); a body larger than the
// runtime's buffers (kMaxBodyDofs, from the catalogue) is refused before any build.
TEST(SceneErrors, MoreModesThanTheRuntimesBuffersNamesTheCommandThatBuildsThem) {
  namespace gen = flexsim::generated;
  const std::string modes = std::to_string(gen::kMaxBodyDofs);   // q~ = 3 + modes
  const SceneError e = error_of(std::string(kSmallScene) + "    modes: " + modes + "\n");
  EXPECT_EQ(e.key, "units[0].modes");
  EXPECT_EQ(e.line, 4);
  const std::string command =
      "`make generate MODES=0-" + modes + " LONG=0-" + std::to_string(gen::kMaxLongitudinalModes) + "` then `make`";
  EXPECT_NE(e.reason.find(command), std::string::npos) << e.reason;
  EXPECT_NE(e.reason.find("more than the runtime's buffers hold (" + std::to_string(gen::kMaxBodyDofs)),
            std::string::npos)
      << e.reason;
}

TEST(SceneErrors, SyntaxErrorsCarryYamlCppsLine) {
  const SceneError e = error_of("platform: {mass: 1000\nunits: []\n");
  EXPECT_TRUE(e.key.empty());
  EXPECT_GT(e.line, 0);
  EXPECT_EQ(e.reason.rfind("YAML syntax error: ", 0), 0u) << e.reason;
}

TEST(SceneErrors, StrayCommaIsASyntaxError) {
  // yaml-cpp 0.7's LoadAll loops for ever on these, and Load reads the first as empty
  for (const char* text : {",\n", ",\nplatform: {mass: 1}\n", "[1],\n", "units: []\n---\n,\n"}) {
    SCOPED_TRACE(text);
    const SceneError e = error_of(text);
    EXPECT_TRUE(e.key.empty());
    EXPECT_GT(e.line, 0);
  }
  EXPECT_EQ(error_of(",\n").reason, "YAML syntax error: unexpected `,`");
}

// Issue 23: a tab in the indentation, which YAML forbids, was reported as yaml-cpp's "illegal map
// value" (or "illegal tab when looking for indentation", at a later line for a blank line).
TEST(SceneErrors, ATabInTheIndentationIsNamedAtItsLine) {
  const std::string forbids = "YAML forbids tabs";
  for (const char* text :
       {"platform:\n\tmass: 1000\n", "units:\n  -\tslewing: {mass: 1}\n", "units:\n  - \tslewing: {mass: 1}\n",
        "platform: {mass: 1}\n \t\nunits: []\n", "platform: {mass: 1}\n\t"}) {
    SCOPED_TRACE(text);
    const SceneError e = error_of(text);
    EXPECT_TRUE(e.key.empty()) << e.what();
    EXPECT_EQ(e.line, 2) << e.what();
    EXPECT_NE(e.reason.find(forbids), std::string::npos) << e.what();
  }
  // a tab between a key and its value is YAML's separation, and a comment line may hold one
  const std::string separated = std::string(kSmallScene) + "\t# a comment\nsimulation: {t_end:\t5}\n";
  EXPECT_EQ(parse_scene(separated).simulation.t_end, 5);
}

// Issue 23: a desired value out of its coordinate's range was called an "initial value".
TEST(SceneErrors, ADesiredValueOutOfRangeIsCalledADesiredValue) {
  const SceneError e = error_of(read_text(kScenes / "bad" / "control_desired_out_of_range.yaml"));
  EXPECT_EQ(e.key, "control.coordinates.length_1.desired");
  EXPECT_EQ(e.reason, "desired value 40 outside [7.5, 15]");
  const SceneError i = error_of(read_text(kScenes / "bad" / "length_too_long.yaml"));
  EXPECT_EQ(i.reason.rfind("initial value ", 0), 0u) << i.what();
}

// Issue 23: with several errors the one on the earliest line is reported, whatever the sections'
// order in the file; the parser used to read the sections in its own order (and an unknown top
// key before any section).
TEST(SceneErrors, TheFirstErrorInFileOrderIsReported) {
  const std::string units = "units:\n  - slewing: {mass: -20, length: 2, EI: 1e4}\n";   // the model's check
  const std::string bad_units = "units:\n  - slewing: {mass: x, length: 2, EI: 1e4}\n";
  const std::string platform = "platform: {mass: 1000, length: 10, EI: 1e6, modes: 0}\n";
  struct Case {
    std::string text, key;
    int line;
  };
  const std::vector<Case> cases = {
      {"simulation: {t_end: -1}\n" + platform + bad_units, "simulation.t_end", 1},
      {platform + bad_units + "simulation: {t_end: -1}\n", "units[0].slewing.mass", 3},
      {"output: {frame: lvhl}\n" + platform + bad_units, "output.frame", 1},
      {platform + "simulaton: {t_end: 1}\n" + bad_units, "simulaton", 2},
      {platform + bad_units + "simulaton: {t_end: 1}\n", "units[0].slewing.mass", 3},
      {"name: 'a b'\n" + platform + bad_units, "name", 1},
      {"control: {coordinates: {alpha_1: {desired_deg: 1, kp: -1}}}\n" + platform +
           "units:\n  - slewing: {mass: 20, length: 2, EI: 1e4}\n    alpha: {mode: actuated}\noutput: {frame: x}\n",
       "control.coordinates.alpha_1.kp", 1},
      // control needs the units: a unit that fails is reported, not control's echo of it
      {"control: {coordinates: {alpha_2: {desired_deg: 1}}}\n" + platform +
           "units:\n  - slewing: {mass: 20, length: 2, EI: 1e4}\n  - slewing: {mass: x}\n",
       "units[1].slewing.mass", 5},
      // the model's checks come after every section is read
      {"simulation: {t_end: -1}\n" + platform + units, "simulation.t_end", 1},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    const SceneError e = error_of(c.text);
    EXPECT_EQ(e.key, c.key) << e.what();
    EXPECT_EQ(e.line, c.line) << e.what();
  }
}

// Issue 23: optional limits of an angle, limits_deg: [lo, hi]; a ramp or a desired profile that
// leaves them is refused, in degrees as the file gives them (the model works in radians).
TEST(SceneFile, LimitsOfAnAngleAreReadAndProfilesBeyondThemRefusedInDegrees) {
  const Scene s = parse_scene(std::string(kSmallScene) + "    alpha: {mode: free, limits_deg: [-30, 45]}\n");
  EXPECT_NEAR(s.system.units[0].alpha.lo, -30 * kDeg, 1e-15);
  EXPECT_NEAR(s.system.units[0].alpha.hi, 45 * kDeg, 1e-15);
  EXPECT_TRUE(std::isinf(s.system.platform->pitch.hi));   // none given: none
  const Model m = Model::build(s.system);
  EXPECT_EQ(m.coords[m.find("alpha_1")].range.hi, s.system.units[0].alpha.hi);
  EXPECT_EQ(error_of(read_text(kScenes / "bad" / "limits_ramp_beyond.yaml")).reason, "reaches 100, outside [-90, 90]");
  EXPECT_EQ(error_of(read_text(kScenes / "bad" / "limits_desired_beyond.yaml")).reason,
            "reaches 120, outside [-45, 90]");
  EXPECT_EQ(error_of(read_text(kScenes / "bad" / "limits_initial_beyond.yaml")).reason,
            "initial value 10 outside [-5, 5]");
}

TEST(SceneErrors, EmptyTextAndMissingFile) {
  EXPECT_EQ(error_of("").reason, "the scene is empty");
  EXPECT_EQ(error_of("~\n").reason, "the scene is empty");
  try {
    load_scene("/nonexistent/scene.yaml");
    ADD_FAILURE() << "loaded";
  } catch (const SceneError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/scene.yaml: cannot open the file");
  }
  try {
    load_scene(kScenes.string());
    ADD_FAILURE() << "loaded";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.file, kScenes.string());
  }
}

// ---- the malformed corpus ---------------------------------------------------------------------

// Every file of tests/scenes/bad/ opens with `# expect-key: KEY` (`(none)` for errors about
// the whole file) and `# why: SENTENCE`.  It must be refused with a message that starts with
// its path and names KEY, at the line of KEY when KEY is in the file.
TEST(SceneCorpus, EveryBadSceneIsRefusedAtItsKey) {
  const std::vector<fs::path> files = yaml_files(kScenes / "bad");
  EXPECT_GE(files.size(), 35u);
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.filename().string());
    const std::string text = read_text(f);
    std::istringstream lines(text);
    std::string first, second;
    std::getline(lines, first);
    std::getline(lines, second);
    const std::string tag = "# expect-key: ";
    ASSERT_EQ(first.rfind(tag, 0), 0u) << "first line: " << first;
    ASSERT_EQ(second.rfind("# why: ", 0), 0u) << "second line: " << second;
    ASSERT_GT(second.size(), std::string("# why: ").size() + 10);
    const std::string expected = first.substr(tag.size());
    try {
      load_scene(f.string());
      ADD_FAILURE() << "loaded";
    } catch (const SceneError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(f.string(), 0), 0u) << what;
      if (expected == "(none)") {
        EXPECT_TRUE(e.key.empty()) << what;
        continue;
      }
      EXPECT_EQ(e.key, expected) << what;
      EXPECT_NE(what.find(": " + expected + ": "), std::string::npos) << what;
      const std::vector<int> at = key_lines(text, expected);
      if (!at.empty()) {
        EXPECT_NE(std::find(at.begin(), at.end(), e.line), at.end()) << what << " (key on line " << at[0] << ")";
        EXPECT_NE(what.find(":" + std::to_string(e.line) + ": "), std::string::npos) << what;
      }
    }
  }
}

// control.model's key paths (the grammar of Python's Scene.replace): an index beyond the list,
// one too long for any list, a path through a value that is not a map, and one that is no path,
// each refused at its entry as a SceneError.
TEST(SceneControlModel, BadKeyPathsAreRefusedAtTheirEntry) {
  const std::string head =
      "environment: {type: ground}\n"
      "units:\n"
      "  - slewing: {mass: 20, length: 2, EI: 1e4}\n"
      "    alpha: {initial_deg: 10, mode: actuated}\n"
      "control:\n"
      "  settling_time: 2\n"
      "  model:\n";
  const std::string tail = "  coordinates:\n    alpha_1: {desired_deg: 0}\n";
  for (const char* path : {"units[1].slewing.mass", "units[99999999999999999999].slewing.mass",
                           "units[0].slewing.mass.x", "units.[0]", "3units"}) {
    SCOPED_TRACE(path);
    try {
      parse_scene(head + "    " + path + ": 30\n" + tail, "m.yaml");
      ADD_FAILURE() << "loaded";
    } catch (const SceneError& e) {
      EXPECT_EQ(e.key, std::string("control.model.") + path) << e.what();
      EXPECT_EQ(e.line, 8) << e.what();
    }
  }
}

// ---- robustness -------------------------------------------------------------------------------

namespace {

/// Parses text that may be anything: it either loads or throws SceneError naming the file.
void parse_anything(const std::string& text) {
  try {
    parse_scene(text, "damaged.yaml");
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("damaged.yaml", 0), 0u) << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a SceneError: " << e.what() << "\n--- text ---\n" << text;
  }
}

}   // namespace

TEST(SceneRobustness, TruncationsOfGoodScenes) {
  std::vector<fs::path> files = yaml_files(kScenes / "good");
  ASSERT_GE(files.size(), 4u);   // as EveryGoodSceneBuilds: an empty folder would pass, nothing parsed
  for (const char* spatial : {"free_arm_3.yaml", "ground_arm_gravity.yaml"}) {   // and the spatial model's checks
    files.push_back(fs::path(FLEXSIM_SOURCE_DIR) / "scenes" / "spatial" / spatial);
  }
  for (const fs::path& f : files) {
    const std::string text = read_text(f);
    for (std::size_t n = 0; n <= text.size(); ++n) parse_anything(text.substr(0, n));
  }
}

TEST(SceneRobustness, MutationsAndGarbage) {
  std::mt19937 rng(20240601);
  const std::string alphabet = "{}[]:,-#&*!|>'\"%@`?~. \n\t0123456789eE+-.abcdefghijklmnopqrstuvwxyz_";
  const std::string planar = read_text(kScenes / "good" / "maneuver.yaml");
  const std::string spatial = read_text(fs::path(FLEXSIM_SOURCE_DIR) / "scenes" / "spatial" / "free_arm_3.yaml");
  auto pick = [&](std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng); };
  for (int trial = 0; trial < 4000; ++trial) {
    std::string text = trial % 4 == 3 ? spatial : planar;
    const int edits = 1 + static_cast<int>(pick(8));
    for (int k = 0; k < edits; ++k) {
      const std::size_t at = pick(text.size() + 1);
      switch (pick(3)) {
        case 0:
          text.insert(at, 1, alphabet[pick(alphabet.size())]);
          break;
        case 1:
          if (at < text.size()) text.erase(at, 1 + pick(4));
          break;
        default:
          if (at < text.size()) text[at] = static_cast<char>(pick(256));
      }
    }
    parse_anything(text);
  }
  for (int trial = 0; trial < 1000; ++trial) {
    std::string text(pick(200), ' ');
    for (char& c : text) c = trial % 2 ? static_cast<char>(pick(256)) : alphabet[pick(alphabet.size())];
    parse_anything(text);
  }
}
