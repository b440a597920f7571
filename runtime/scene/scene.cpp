// Scene files (docs/scenes.md): YAML text -> SystemDesc, ControlDesc, SimulationSettings.
//
// The parser checks what only the file can tell: YAML syntax, unknown and duplicate keys, the
// type of every value, required keys and keys allowed only with others (torque only with mode
// actuated, beta only on a flexible joint, ...), finite numbers, and the units (degrees in the
// file, radians in SystemDesc).  The physical ranges (masses > 0, l within [max(L_s, L_d),
// L_s + L_d], |s| <= L_p/2, ramps in time order, ...) are Model::build()'s checks; its
// ModelError (and the controller's ControlError) is reported here with the scene's key and line.
#include "flexsim/scene.hpp"

#include <yaml-cpp/anchor.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "flexsim/control.hpp"
#include "flexsim/control_loop.hpp"
#include "flexsim/vibration.hpp"
#include "flexsim/model.hpp"
#include "flexsim/modes.hpp"
#include "flexsim/spatial/dynamics.hpp"

namespace flexsim {

namespace {

namespace gen = generated;

constexpr double kDegree = 3.14159265358979323846 / 180;

/// "FILE:LINE: KEY: REASON", without ":LINE" when the line is unknown and "KEY: " when the
/// error is about the whole file.
std::string error_text(const std::string& file, const std::string& key, int line, const std::string& reason) {
  std::string s = file;
  if (line > 0) s += ":" + std::to_string(line);
  s += ": ";
  if (!key.empty()) s += key + ": ";
  return s + reason;
}

/// Keys that belong to another level, each with what to write instead.
using Hints = std::vector<std::pair<std::string, std::string>>;
const Hints kAngleHints = {{"initial", "an angle takes `initial_deg` (degrees)"},
                           {"rate", "an angle takes `rate_deg` (degrees/s)"}};
const Hints kLengthHints = {{"initial_deg", "a length takes `initial` (m)"},
                            {"rate_deg", "a length takes `rate` (m/s)"}};

/// Optimal string alignment distance: an insertion, a deletion, a substitution or a swap of two
/// neighbouring letters each count 1 (`masss` and `intial_deg` are 1 from the right key).
int edit_distance(const std::string& a, const std::string& b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = static_cast<int>(i);
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] != b[j - 1] ? 1 : 0)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[n][m];
}

}   // namespace

std::string closest(const std::string& word, const std::vector<std::string>& words) {
  std::string best;
  int best_distance = 3;
  for (const std::string& w : words) {
    if (std::abs(static_cast<long>(w.size()) - static_cast<long>(word.size())) >= best_distance) continue;
    const int d = edit_distance(word, w);
    if (d < best_distance) {
      best = w;
      best_distance = d;
    }
  }
  return best;
}

namespace {

std::string join(const std::vector<std::string>& words, const std::string& separator) {
  std::string s;
  for (const std::string& w : words) s += (s.empty() ? "" : separator) + w;
  return s;
}

std::string format_number(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

/// A scalar written as a string: quoted ("5", '5') or tagged !!str.
bool is_string(const YAML::Node& n) { return n.Tag() == "!" || n.Tag() == "tag:yaml.org,2002:str"; }

/// How a value reads in a message: "a map", "a list", "nothing", "`abc`", "the string \"5\"".
std::string describe(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Scalar: {
      std::string s = n.Scalar();
      if (s.size() > 40) s = s.substr(0, 40) + "...";
      return is_string(n) ? "the string \"" + s + "\"" : "`" + s + "`";
    }
    default:
      return "nothing";
  }
}

/// 1-based line of a node, 0 when yaml-cpp does not know it.
int line_of(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.line >= 0 ? m.line + 1 : 0;
}

/// YAML's special floats (.inf, -.inf, .nan and their capitalised spellings).
std::optional<double> yaml_special_float(const std::string& s) {
  const bool sign = !s.empty() && (s[0] == '+' || s[0] == '-');
  const std::string t = sign ? s.substr(1) : s;
  if (t == ".inf" || t == ".Inf" || t == ".INF") {
    return s[0] == '-' ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
  }
  if (s == ".nan" || s == ".NaN" || s == ".NAN") return std::numeric_limits<double>::quiet_NaN();
  return std::nullopt;
}

/// Reads values and reports errors in scene terms: it remembers the line of every key path it
/// has seen, and an error about a key that is not in the file takes the line of the closest
/// enclosing key that is (units[0].slewing for a missing units[0].slewing.EA).
class Parser {
 public:
  explicit Parser(std::string file) : file_(std::move(file)) {}

  const std::string& file() const { return file_; }

  void record(const std::string& key, const YAML::Node& n) { lines_.emplace(key, line_of(n)); }

  /// The line of `key`, or of its longest recorded prefix; 0 when none is recorded.
  int line(std::string key) const {
    while (!key.empty()) {
      const auto it = lines_.find(key);
      if (it != lines_.end()) return it->second;
      const std::size_t cut = key.find_last_of(".[");
      key.resize(cut == std::string::npos ? 0 : cut);
    }
    return 0;
  }

  [[noreturn]] void fail(const std::string& key, const std::string& reason) const {
    throw SceneError(file_, key, line(key), reason);
  }
  [[noreturn]] void fail_at(const std::string& key, int line, const std::string& reason) const {
    throw SceneError(file_, key, line, reason);
  }

  /// A finite number, written as a YAML scalar that is not a string.
  double number(const YAML::Node& n, const std::string& key, const std::string& expected = "a number") const {
    if (!n.IsScalar() || is_string(n)) fail(key, "expected " + expected + ", found " + describe(n));
    const std::string& s = n.Scalar();
    double v = 0;
    if (const std::optional<double> special = yaml_special_float(s)) {
      v = *special;
    } else {
      // std::from_chars takes no leading '+' (YAML does) and ignores the locale
      const bool plus = !s.empty() && s[0] == '+';
      const char* begin = s.data() + (plus ? 1 : 0);
      const char* end = s.data() + s.size();
      const auto [stop, error] = std::from_chars(begin, end, v);
      if (error == std::errc::result_out_of_range) fail(key, "`" + s + "` is out of the range of a double");
      if (error != std::errc() || stop != end || (plus && begin != end && *begin == '-')) {
        fail(key, "expected " + expected + ", found " + describe(n));
      }
    }
    if (!std::isfinite(v)) fail(key, "must be a finite number");
    return v;
  }

  /// A number of modes: an integer in 0..hi (the modes the generated kernels cover).
  /// A mode count.  Whether the generated catalogue holds it is Model::build's check, which names
  /// the command that builds more; here only a bound that keeps the value an int.
  int count(const YAML::Node& n, const std::string& key) const {
    const double v = number(n, key, "an integer");
    if (v != std::floor(v) || v < 0 || v > 1000) fail(key, "must be an integer in 0..1000");
    return static_cast<int>(v);
  }

  /// One of a fixed set of words.
  template <class T>
  T choice(const YAML::Node& n, const std::string& key, const std::vector<std::pair<std::string, T>>& options) const {
    if (!n.IsScalar()) fail(key, "expected a word, found " + describe(n));
    std::vector<std::string> words;
    for (const auto& [word, value] : options) {
      if (word == n.Scalar()) return value;
      words.push_back(word);
    }
    std::string reason = "must be one of " + join(words, " | ") + ", found " + describe(n);
    const std::string near = closest(n.Scalar(), words);
    if (!near.empty()) reason += " (did you mean `" + near + "`?)";
    fail(key, reason);
  }

  /// A list of finite numbers (its length is the model's check: one per mode).
  std::vector<double> numbers(const YAML::Node& n, const std::string& key) {
    if (!n.IsSequence()) fail(key, "expected a list of numbers, found " + describe(n));
    std::vector<double> v;
    for (const YAML::Node& x : n) {
      const std::string k = key + "[" + std::to_string(v.size()) + "]";
      record(k, x);
      v.push_back(number(x, k));
    }
    return v;
  }

 private:
  std::string file_;
  std::map<std::string, int> lines_;   ///< key path -> 1-based line
};

/// A YAML map at a key path, its keys checked: each one known at this level and given once.
class Map {
 public:
  /// `hints` are keys that belong elsewhere, with what to write instead (`initial` on an angle).
  /// With `errors`, a key's error is added there and the key left out, not thrown (the top level,
  /// whose errors are reported in file order with its sections').
  Map(Parser& p, const YAML::Node& node, std::string path, const std::vector<std::string>& known,
      const Hints& hints = {}, std::vector<SceneError>* errors = nullptr)
      : p_(p), path_(std::move(path)) {
    if (!node.IsMap()) p.fail(path_, "expected a map of keys, found " + describe(node));
    for (const auto& entry : node) {
      try {
        add(entry.first, entry.second, known, hints);
      } catch (const SceneError& e) {
        if (!errors) throw;
        errors->push_back(e);
      }
    }
  }

  Parser& parser() const { return p_; }
  std::string key(const std::string& k) const { return path_.empty() ? k : path_ + "." + k; }

  const YAML::Node* find(const std::string& k) const {
    const auto it = entries_.find(k);
    return it == entries_.end() ? nullptr : &it->second;
  }
  bool has(const std::string& k) const { return find(k) != nullptr; }

  const YAML::Node& require(const std::string& k, const std::string& reason = "is required") const {
    if (const YAML::Node* n = find(k)) return *n;
    p_.fail(key(k), reason);
  }

  /// Refuses key `k` where it does not apply.
  void only_if(bool applies, const std::string& k, const std::string& reason) const {
    if (!applies && has(k)) p_.fail(key(k), reason);
  }

  double number(const std::string& k, double fallback) const {
    const YAML::Node* n = find(k);
    return n ? p_.number(*n, key(k)) : fallback;
  }
  double required_number(const std::string& k) const { return p_.number(require(k), key(k)); }

  int count(const std::string& k) const {
    const YAML::Node* n = find(k);
    return n ? p_.count(*n, key(k)) : 0;
  }

  template <class T>
  T choice(const std::string& k, T fallback, const std::vector<std::pair<std::string, T>>& options) const {
    const YAML::Node* n = find(k);
    return n ? p_.choice(*n, key(k), options) : fallback;
  }

 private:
  void add(const YAML::Node& k, const YAML::Node& value, const std::vector<std::string>& known, const Hints& hints) {
    if (!k.IsScalar()) p_.fail_at(path_, line_of(k), "a key must be a plain word, found " + describe(k));
    const std::string name = k.Scalar(), full = key(name);
    // yaml-cpp keeps both entries of a repeated key and would let the first one win quietly
    if (entries_.count(name)) {
      p_.fail_at(full, line_of(k), "duplicate key (first given on line " + std::to_string(p_.line(full)) + ")");
    }
    p_.record(full, k);
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      for (const auto& [wrong, instead] : hints) {
        if (wrong == name) p_.fail(full, "unknown key: " + instead);
      }
      const std::string near = closest(name, known);
      p_.fail(full, near.empty() ? "unknown key (this level takes " + join(known, ", ") + ")"
                                 : "unknown key (did you mean `" + near + "`?)");
    }
    entries_.emplace(name, value);
  }

  Parser& p_;
  std::string path_;
  std::map<std::string, YAML::Node> entries_;
};

/// Keys of the spatial model only (SPATIAL.md), per level: a planar scene refuses them by name.
const std::vector<std::string> kSpatialSegmentKeys = {"EI_w", "GJ", "torsional_inertia"};
const std::vector<std::string> kSpatialPlatformKeys = {"EI_w", "modes_w", "deflection_w", "modal_damping_w",
                                                       "roll", "yaw",     "hub"};
const std::vector<std::string> kSpatialUnitKeys = {"modes_w", "torsion_modes", "deflection_w", "twist",
                                                   "modal_damping_w"};
const std::vector<std::string> kSpatialJointKeys = {"axis"};

std::vector<std::string> plus(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

/// Refuses, in a planar scene, the keys of `m` that only the spatial model has.
void refuse_spatial_keys(const Map& m, bool spatial, const std::vector<std::string>& keys) {
  for (const std::string& k : keys) m.only_if(spatial, k, "only in spatial scenes (model: spatial)");
}

const std::vector<std::string> kSegmentKeys = plus({"mass", "length", "EI", "EA", "stiffening"}, kSpatialSegmentKeys);

/// A beam segment: mass (kg), length (m), EI (N m^2) required; EA (N) required when the body
/// has longitudinal modes; `stiffening: true` puts the foreshortening of MODEL.md §2a on it
/// (false by default).  Their signs are the model's check.
Segment read_segment(const Map& m, bool need_ea, bool spatial) {
  refuse_spatial_keys(m, spatial, kSpatialSegmentKeys);
  Segment s;
  s.m = m.required_number("mass");
  s.L = m.required_number("length");
  s.EI = m.required_number("EI");
  if (need_ea) m.require("EA", "is required when longitudinal_modes > 0");
  s.EA = m.number("EA", 0);
  s.stiffening = m.choice<double>("stiffening", 0, {{"false", 0}, {"true", 1}});
  return s;
}

/// A segment's spatial data (spatial scenes): EI_w (default: the segment's EI); GJ (N m^2) and
/// torsional_inertia (kg m) required when the unit twists.  Their signs are the model's check.
SegmentW read_segment_w(const Map& m, const Segment& s, bool need_twist) {
  SegmentW w;
  w.EI_w = m.number("EI_w", s.EI);
  for (const char* k : {"GJ", "torsional_inertia"}) {
    if (need_twist) m.require(k, "is required when torsion_modes > 0");
  }
  w.GJ = m.number("GJ", 0);
  w.torsional_inertia = m.number("torsional_inertia", 0);
  return w;
}

/// Sine ramps [[t0, duration, delta], ...]; `unit` converts delta (degrees to radians).
std::vector<Ramp> read_ramps(Parser& p, const YAML::Node& n, const std::string& key, double unit,
                             const std::string& delta) {
  const std::string form = "[t0, duration, " + delta + "]";
  if (!n.IsSequence()) p.fail(key, "expected a list of ramps " + form + ", found " + describe(n));
  std::vector<Ramp> ramps;
  for (const YAML::Node& r : n) {
    const std::string k = key + "[" + std::to_string(ramps.size()) + "]";
    p.record(k, r);
    if (!r.IsSequence() || r.size() != 3) {
      p.fail(k, "a ramp is " + form + ", three numbers; found " +
                    (r.IsSequence() ? std::to_string(r.size()) + " entries" : describe(r)));
    }
    ramps.push_back(Ramp{p.number(r[0], k), p.number(r[1], k), unit * p.number(r[2], k)});
  }
  return ramps;
}

enum class Quantity { Angle, Length };

/// A coordinate: mode, initial value and rate, the force or torque of an actuated one, and the
/// sine ramps of a ramped one.  Angles are in degrees in the file, radians in CoordSpec.
/// Rate 0 for locked and ramped coordinates, the order of the ramps and the range of the
/// values are the model's checks.
CoordSpec read_coordinate(const Map& parent, const std::string& name, Quantity quantity, CoordMode fallback,
                          bool initial_required = false) {
  CoordSpec c;
  c.mode = fallback;
  const YAML::Node* node = parent.find(name);
  if (!node) return c;
  Parser& p = parent.parser();
  const bool angle = quantity == Quantity::Angle;
  const std::string initial = angle ? "initial_deg" : "initial", rate = angle ? "rate_deg" : "rate";
  const std::string force = angle ? "torque" : "force";
  Hints hints = angle ? kAngleHints : kLengthHints;
  hints.emplace_back(angle ? "force" : "torque",
                     angle ? "an angle coordinate takes a `torque` (N m)" : "a length coordinate takes a `force` (N)");
  std::vector<std::string> keys = {"mode", initial, rate, force, "ramps", "rate_ramps"};
  if (angle) keys.push_back("limits_deg");
  const Map m(p, *node, parent.key(name), keys, hints);
  c.mode = m.choice<CoordMode>("mode", fallback,
                               {{"free", CoordMode::Free},
                                {"locked", CoordMode::Locked},
                                {"ramps", CoordMode::Ramps},
                                {"actuated", CoordMode::Actuated}});
  const double unit = angle ? kDegree : 1.0;
  if (initial_required) m.require(initial);
  c.initial = unit * m.number(initial, 0);
  c.rate = unit * m.number(rate, 0);
  m.only_if(c.mode == CoordMode::Actuated, force, "only with mode: actuated");
  c.force = m.number(force, 0);
  if (const YAML::Node* r = m.find("ramps")) {
    c.ramps = read_ramps(p, *r, m.key("ramps"), unit, angle ? "delta_deg" : "delta_m");
  }
  if (const YAML::Node* r = m.find("rate_ramps")) {
    c.rate_ramps = read_ramps(p, *r, m.key("rate_ramps"), unit, angle ? "delta_rate_deg_per_s" : "delta_rate_m_per_s");
  }
  if (const YAML::Node* n = m.find("limits_deg")) {   // lo < hi: the model's check
    const std::vector<double> limits = p.numbers(*n, m.key("limits_deg"));
    if (limits.size() != 2) p.fail(m.key("limits_deg"), "expected [lo, hi], two numbers (degrees)");
    c.lo = kDegree * limits[0];
    c.hi = kDegree * limits[1];
  }
  if (c.mode == CoordMode::Ramps && c.ramps.empty() && c.rate_ramps.empty()) {
    p.fail(m.key("ramps"), "mode: ramps needs at least one ramp [t0, duration, delta] (or rate_ramps)");
  }
  return c;
}

/// Modal initial conditions {initial: [...], rate: [...]}, one number per mode.
void read_modal(const Map& parent, const std::string& name, std::vector<double>& initial, std::vector<double>& rate) {
  const YAML::Node* node = parent.find(name);
  if (!node) return;
  Parser& p = parent.parser();
  const Map m(p, *node, parent.key(name), {"initial", "rate"});
  if (const YAML::Node* n = m.find("initial")) initial = p.numbers(*n, m.key("initial"));
  if (const YAML::Node* n = m.find("rate")) rate = p.numbers(*n, m.key("rate"));
}

/// Viscous modal damping, one coefficient (N s/m, >= 0) per transverse mode.
std::vector<double> read_modal_damping(const Map& parent, const std::string& name = "modal_damping") {
  const YAML::Node* node = parent.find(name);
  if (!node) return {};
  return parent.parser().numbers(*node, parent.key(name));   // signs: Model::build's check
}

Environment read_environment(Parser& p, const YAML::Node* node) {
  Environment env;
  if (!node) return env;
  const Map m(p, *node, "environment", {"type", "altitude", "gravity", "g", "true_anomaly_deg", "mu", "earth_radius"});
  // free: which model runs it is the model's check (the planar one refuses it)
  env.type = m.choice<EnvType>("type", EnvType::Orbit,
                               {{"orbit", EnvType::Orbit}, {"ground", EnvType::Ground}, {"free", EnvType::Free}});
  const bool orbit = env.type == EnvType::Orbit;
  for (const char* k : {"altitude", "true_anomaly_deg", "mu", "earth_radius"}) {
    m.only_if(orbit, k, "only in orbit scenes (type: orbit)");
  }
  // which gravity goes with which environment is the model's check
  env.gravity = m.choice<GravityModel>("gravity", orbit ? GravityModel::Gradient : GravityModel::None,
                                       {{"gradient", GravityModel::Gradient},
                                        {"exact", GravityModel::Exact},
                                        {"none", GravityModel::None},
                                        {"uniform", GravityModel::Uniform}});
  m.only_if(env.gravity == GravityModel::Uniform, "g", "only with gravity: uniform");
  // the models read a free scene's Environment default (gradient) as none: only the file tells them apart
  m.only_if(env.type != EnvType::Free || env.gravity == GravityModel::None, "gravity",
            "a free scene has no gravity (none, the default)");
  env.altitude = m.number("altitude", env.altitude);
  env.g = m.number("g", env.g);
  env.mu = m.number("mu", env.mu);
  env.earth_radius = m.number("earth_radius", env.earth_radius);
  env.theta0 = kDegree * m.number("true_anomaly_deg", 0);
  return env;
}

/// Three finite numbers [x, y, z].
std::array<double, 3> read_three(Parser& p, const YAML::Node& n, const std::string& key, const std::string& what) {
  if (!n.IsSequence() || n.size() != 3) p.fail(key, "expected " + what + ", found " + describe(n));
  const std::vector<double> v = p.numbers(n, key);
  return {v[0], v[1], v[2]};
}

/// The hub (spatial scenes): {mass (kg), inertia: [J_x, J_y, J_z] (kg m^2)}, both optional.
Hub read_hub(Parser& p, const YAML::Node& node, const std::string& key) {
  const Map m(p, node, key, {"mass", "inertia"});
  Hub h;
  h.mass = m.number("mass", 0);
  if (const YAML::Node* n = m.find("inertia")) h.inertia = read_three(p, *n, m.key("inertia"), "[J_x, J_y, J_z]");
  return h;
}

PlatformDesc read_platform(Parser& p, const YAML::Node& node, bool spatial) {
  const Map m(p, node, "platform",
              plus({"mass", "length", "EI", "EA", "stiffening", "modes", "longitudinal_modes", "pitch", "deflection",
                    "longitudinal", "modal_damping"},
                   kSpatialPlatformKeys));
  refuse_spatial_keys(m, spatial, kSpatialPlatformKeys);
  PlatformDesc d;
  m.require("modes");
  d.modes = m.count("modes");
  d.longitudinal_modes = m.count("longitudinal_modes");
  d.beam = read_segment(m, d.longitudinal_modes > 0, true);   // the platform's spatial keys are above
  d.pitch = read_coordinate(m, "pitch", Quantity::Angle, CoordMode::Free);
  read_modal(m, "deflection", d.deflection, d.deflection_rate);
  read_modal(m, "longitudinal", d.longitudinal, d.longitudinal_rate);
  d.modal_damping = read_modal_damping(m);
  if (!spatial) return d;   // roll, yaw locked at 0 and no hub: the planar model's SystemDesc
  d.EI_w = m.number("EI_w", d.beam.EI);
  d.modes_w = m.has("modes_w") ? m.count("modes_w") : d.modes;
  d.roll = read_coordinate(m, "roll", Quantity::Angle, CoordMode::Free);
  d.yaw = read_coordinate(m, "yaw", Quantity::Angle, CoordMode::Free);
  if (const YAML::Node* n = m.find("hub")) d.hub = read_hub(p, *n, m.key("hub"));
  read_modal(m, "deflection_w", d.deflection_w, d.deflection_w_rate);
  d.modal_damping_w = read_modal_damping(m, "modal_damping_w");
  return d;
}

BaseDesc read_base(Parser& p, const YAML::Node& node) {
  const Map m(p, node, "base", {"s", "mass"});
  BaseDesc b;
  b.s = read_coordinate(m, "s", Quantity::Length, CoordMode::Locked);
  b.mass = m.number("mass", 0);
  return b;
}

/// A joint axis: `z`, `y`, `x` or three numbers, normalised.  A zero vector is passed on as it
/// is: refusing it is the model's check (spatial::Model::build), one rule.
std::array<double, 3> read_axis(Parser& p, const YAML::Node& n, const std::string& key) {
  if (!n.IsSequence()) {
    return p.choice<std::array<double, 3>>(n, key, {{"z", {0, 0, 1}}, {"y", {0, 1, 0}}, {"x", {1, 0, 0}}});
  }
  std::array<double, 3> a = read_three(p, n, key, "`z`, `y`, `x` or three numbers [a_x, a_y, a_z]");
  const double big = std::max({std::abs(a[0]), std::abs(a[1]), std::abs(a[2])});   // no overflow in the norm
  if (big == 0) return a;
  for (double& x : a) x /= big;
  const double norm = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  for (double& x : a) x /= norm;
  return a;
}

/// A payload: mass (kg, required) and inertia (kg m^2): a number (the planar J_z; in a spatial
/// scene the same about every axis, SPATIAL.md S3) or, in spatial scenes, [J_x, J_y, J_z].
Payload read_payload(Parser& p, const YAML::Node& node, const std::string& key, bool spatial) {
  const Map m(p, node, key, {"mass", "inertia"});
  Payload d;
  d.mass = m.required_number("mass");
  const YAML::Node* n = m.find("inertia");
  if (n && n->IsSequence()) {
    if (!spatial) p.fail(m.key("inertia"), "three inertias [J_x, J_y, J_z] only in spatial scenes (model: spatial)");
    const std::array<double, 3> J = read_three(p, *n, m.key("inertia"), "a number or [J_x, J_y, J_z]");
    d.inertia_x = J[0], d.inertia_y = J[1], d.inertia = J[2];
  } else if (n) {
    d.inertia = p.number(*n, m.key("inertia"), "a number or [J_x, J_y, J_z]");
    if (spatial) d.inertia_x = d.inertia_y = d.inertia;
  }
  return d;
}

/// stiffness: a number (a flexible joint) or `rigid` (the default); damping only when flexible.
JointDesc read_joint(Parser& p, const YAML::Node& node, const std::string& key, bool spatial) {
  const Map m(p, node, key, plus({"mass", "rotor_inertia", "stiffness", "damping"}, kSpatialJointKeys));
  refuse_spatial_keys(m, spatial, kSpatialJointKeys);
  JointDesc j;
  if (const YAML::Node* a = m.find("axis")) j.axis = read_axis(p, *a, m.key("axis"));
  j.mass = m.number("mass", 0);
  j.rotor_inertia = m.number("rotor_inertia", 0);
  const YAML::Node* k = m.find("stiffness");
  if (k && !(k->IsScalar() && k->Scalar() == "rigid")) {
    j.rigid = false;
    j.stiffness = p.number(*k, m.key("stiffness"), "a number or `rigid`");
  }
  m.only_if(!j.rigid, "damping", "only with a finite stiffness (a rigid joint has no damper)");
  j.damping = m.number("damping", 0);
  return j;
}

UnitDesc read_unit(Parser& p, const YAML::Node& node, const std::string& key, bool spatial) {
  const Map m(p, node, key,
              plus({"joint", "slewing", "deployable", "modes", "longitudinal_modes", "payload", "alpha", "length",
                    "deflection", "longitudinal", "beta", "modal_damping"},
                   kSpatialUnitKeys));
  refuse_spatial_keys(m, spatial, kSpatialUnitKeys);
  UnitDesc u;
  u.modes = m.count("modes");
  u.longitudinal_modes = m.count("longitudinal_modes");
  if (spatial) {
    u.modes_w = m.has("modes_w") ? m.count("modes_w") : u.modes;
    u.torsion_modes = m.count("torsion_modes");
    if (u.torsion_modes > kMaxTorsionModes) {
      p.fail(m.key("torsion_modes"), "must be an integer in 0.." + std::to_string(kMaxTorsionModes));
    }
  }
  const bool need_ea = u.longitudinal_modes > 0;
  const Map slewing(p, m.require("slewing"), m.key("slewing"), kSegmentKeys);
  u.slewing = read_segment(slewing, need_ea, spatial);
  if (spatial) u.slewing_w = read_segment_w(slewing, u.slewing, u.torsion_modes > 0);
  if (const YAML::Node* n = m.find("deployable")) {
    const Map deployable(p, *n, m.key("deployable"), kSegmentKeys);
    u.deployable = read_segment(deployable, need_ea, spatial);
    if (spatial) u.deployable_w = read_segment_w(deployable, *u.deployable, u.torsion_modes > 0);
  }
  if (const YAML::Node* n = m.find("joint")) u.joint = read_joint(p, *n, m.key("joint"), spatial);
  if (const YAML::Node* n = m.find("payload")) u.payload = read_payload(p, *n, m.key("payload"), spatial);
  u.alpha = read_coordinate(m, "alpha", Quantity::Angle, CoordMode::Locked);
  // l: a coordinate of telescopic units only, which must say where it starts
  if (u.deployable) {
    m.require("length", "is required for a unit with a deployable segment (at least its `initial`)");
    u.length = read_coordinate(m, "length", Quantity::Length, CoordMode::Locked, true);
  }
  m.only_if(u.deployable.has_value(), "length",
            "only for a unit with a deployable segment (without one the unit's length is L_s)");
  read_modal(m, "deflection", u.deflection, u.deflection_rate);
  read_modal(m, "longitudinal", u.longitudinal, u.longitudinal_rate);
  if (const YAML::Node* n = m.find("beta")) {
    if (u.joint.rigid) p.fail(m.key("beta"), "only for a flexible joint (joint.stiffness a number)");
    const Map b(p, *n, m.key("beta"), {"initial_deg", "rate_deg"}, kAngleHints);
    u.beta0 = kDegree * b.number("initial_deg", 0);
    u.beta_rate0 = kDegree * b.number("rate_deg", 0);
  }
  u.modal_damping = read_modal_damping(m);
  read_modal(m, "deflection_w", u.deflection_w, u.deflection_w_rate);
  read_modal(m, "twist", u.twist, u.twist_rate);
  u.modal_damping_w = read_modal_damping(m, "modal_damping_w");
  return u;
}

std::vector<UnitDesc> read_units(Parser& p, const YAML::Node& node, bool spatial) {
  if (!node.IsSequence()) p.fail("units", "expected a list of units, found " + describe(node));
  std::vector<UnitDesc> units;
  for (const YAML::Node& n : node) {
    const std::string key = "units[" + std::to_string(units.size()) + "]";
    p.record(key, n);
    units.push_back(read_unit(p, n, key, spatial));
  }
  return units;
}

SimulationSettings read_simulation(Parser& p, const YAML::Node* node, SystemDesc& d) {
  SimulationSettings s;
  if (!node) return s;
  const Map m(p, *node, "simulation",
              {"t_end", "output_dt", "integrator", "rtol", "atol_factor", "max_step", "max_local_error", "solver"});
  auto check = [&](bool ok, const char* k, const std::string& reason) {
    if (!ok) p.fail(m.key(k), reason);
  };
  s.t_end = m.number("t_end", s.t_end);
  check(s.t_end > 0, "t_end", "must be > 0");
  s.output_dt = m.number("output_dt", s.output_dt);
  check(s.output_dt > 0, "output_dt", "must be > 0");
  check(s.output_dt <= s.t_end, "output_dt", "must be <= t_end (" + format_number(s.t_end) + " s)");
  std::vector<std::pair<std::string, std::string>> methods;   // the user-facing ones of the one table
  for (const MethodName& mn : kMethodNames) {
    if (mn.user_facing) methods.emplace_back(mn.name, mn.name);
  }
  s.integrator = m.choice<std::string>("integrator", s.integrator, methods);
  s.rtol = m.number("rtol", s.rtol);
  check(valid_rtol(s.rtol), "rtol", std::string("must be in ") + kRtolRange);
  s.atol_factor = m.number("atol_factor", s.atol_factor);
  check(s.atol_factor > 0, "atol_factor", "must be > 0");
  s.max_step = m.number("max_step", s.max_step);
  check(s.max_step >= 0, "max_step", "must be >= 0 (0: no limit)");
  check(s.max_step > 0 || !fixed_step_method(s.integrator), "integrator",
        s.integrator + " takes fixed steps: give max_step > 0 (s), its step");
  s.max_local_error = m.number("max_local_error", s.max_local_error);
  check(valid_max_local_error(s.max_local_error), "max_local_error", "must be > 0");
  // the forward dynamics' solver belongs to the system (Model::build resolves auto)
  std::vector<std::pair<std::string, Solver>> solvers;   // spelled by solver_name, the one place
  for (Solver v : {Solver::Auto, Solver::Multipliers, Solver::Articulated}) solvers.emplace_back(solver_name(v), v);
  d.solver = m.choice<Solver>("solver", d.solver, solvers);
  check(d.model != ModelKind::Spatial || d.solver != Solver::Multipliers, "solver",
        "multipliers only in planar scenes (model: planar): the spatial model runs the articulated recursion");
  return s;
}

/// The `output:` section: what a run writes besides the physical columns (OutputSettings).
OutputSettings read_output(Parser& p, const YAML::Node* node) {
  OutputSettings o;
  if (!node) return o;
  const Map m(p, *node, "output", {"geometry_points", "frame", "full"});
  if (m.has("geometry_points")) {
    o.geometry_points = m.count("geometry_points");
    if (o.geometry_points == 1)
      p.fail(m.key("geometry_points"), "must be 0 (no geometry) or >= 2 (points along each beam)");
  }
  o.frame =
      m.choice<GeometryFrame>("frame", o.frame, {{"lvlh", GeometryFrame::Lvlh}, {"inertial", GeometryFrame::Inertial}});
  o.full = m.choice<bool>("full", o.full, {{"true", true}, {"false", false}});
  return o;
}

/// One controlled coordinate: its desired value (degrees for pitch and alpha_k, metres for s
/// and length_k) with optional sine ramps, and its gains: a settling time, or kp and kv.
ControlTarget read_target(Parser& p, const YAML::Node& node, const std::string& key, const std::string& name,
                          double* rate_max) {
  const bool angle = is_angle_coordinate(name);
  const std::string desired = angle ? "desired_deg" : "desired";
  const Map m(p, node, key, {desired, "ramps", "settling_time", "kp", "kv", "u_max", "rate_max"},
              angle ? Hints{{"desired", "an angle takes `desired_deg` (degrees)"}}
                    : Hints{{"desired_deg", "a length takes `desired` (m)"}});
  ControlTarget t;
  t.coordinate = name;
  const double unit = angle ? kDegree : 1.0;
  t.desired.initial = unit * m.required_number(desired);
  if (const YAML::Node* r = m.find("ramps")) {
    t.desired.ramps = read_ramps(p, *r, m.key("ramps"), unit, angle ? "delta_deg" : "delta_m");
  }   // their times and values: the controller's check_profile(), as a coordinate's
  // a gain of 0 means "not given" to the controller, so a given one must be > 0
  for (const char* k : {"settling_time", "kp", "kv"}) {
    if (m.has(k) && !(m.number(k, 0) > 0)) p.fail(m.key(k), "must be > 0");
  }
  t.settling_time = m.number("settling_time", 0);
  t.kp = m.number("kp", 0);
  t.kv = m.number("kv", 0);
  t.u_max = m.number("u_max", t.u_max);   // > 0: the controller's check
  *rate_max = m.number("rate_max", *rate_max);   // the sampled loop's |u_k - u_k-1| <= rate_max h: check_loop
  return t;
}

/// control.shaping: the shaper's type, `mode: auto` or a frequency (Hz), damping, EI's vtol.  Their
/// ranges are the controller's checks (checked_impulses), auto's mode resolve_shaping's.
ShapingDesc read_shaping(Parser& p, const YAML::Node& node, const std::string& key) {
  const Map m(p, node, key, {"type", "mode", "damping", "vtol"});
  ShapingDesc s;
  s.type = p.choice(m.require("type"), m.key("type"), shaper_types());
  const YAML::Node& mode = m.require("mode");
  if (!(mode.IsScalar() && mode.Scalar() == "auto")) {   // (quoted or not, as a choice's word)
    s.frequency_hz = p.number(mode, m.key("mode"), "`auto` or a frequency in Hz");
  }
  if (m.has("damping")) s.damping = m.number("damping", 0);
  m.only_if(s.type == ShaperType::EI, "vtol", "only with type: ei (the tolerated residual of the EI shaper)");
  s.vtol = m.number("vtol", s.vtol);
  return s;
}

Scene read_sections(Parser& p, const std::string& text, const std::string& name);

/// The steps of a key path, `units[0].payload.mass` -> units, [0], payload, mass (an index as
/// its digits with `[`): the grammar of control.model's keys and of Python's Scene.replace.
std::vector<std::string> key_path_steps(const std::string& path) {
  std::vector<std::string> steps;
  std::size_t i = 0;
  const auto word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
  const auto bad = [] { throw std::invalid_argument("not a key path (write e.g. units[0].payload.mass)"); };
  while (true) {
    const std::size_t start = i;
    if (i == path.size() || std::isdigit(static_cast<unsigned char>(path[i]))) bad();
    while (i < path.size() && word(path[i])) ++i;
    if (i == start) bad();
    steps.push_back(path.substr(start, i - start));
    while (i < path.size() && path[i] == '[') {
      const std::size_t open = i++;
      while (i < path.size() && std::isdigit(static_cast<unsigned char>(path[i]))) ++i;
      if (i == open + 1 || i == path.size() || path[i] != ']') bad();
      steps.push_back(path.substr(open, i - open));
      ++i;
    }
    if (i == path.size()) return steps;
    if (path[i++] != '.') bad();
  }
}

/// Sets the value at a key path of a YAML tree (or removes a map's key, `remove`), making the
/// missing maps on the way (a key the scene does not take is the reading's error); throws
/// std::invalid_argument with the reason.
void set_key_path(YAML::Node root, const std::string& path, const YAML::Node& value, bool remove = false) {
  const std::vector<std::string> steps = key_path_steps(path);
  YAML::Node node = root;
  for (std::size_t s = 0; s < steps.size(); ++s) {
    const std::string& step = steps[s];
    const bool last = s + 1 == steps.size();
    if (step[0] == '[') {
      const std::size_t k = step.size() > 10 ? std::numeric_limits<std::size_t>::max() : std::stoul(step.substr(1));
      if (!node.IsSequence() || k >= node.size()) {
        throw std::invalid_argument("no element " + step + "] (a list of " +
                                    std::to_string(node.IsSequence() ? node.size() : 0) + ")");
      }
      if (last) node[k] = value;
      node.reset(node[k]);
    } else {
      if (!node.IsMap() && !node.IsNull()) throw std::invalid_argument("`" + step + "` is inside a value that is not a mapping");
      if (last && remove) {
        node.remove(step);
        return;
      }
      if (last) node[step] = value;
      if (!node[step].IsDefined() || node[step].IsNull()) {
        node[step] = steps[s + 1][0] == '[' ? YAML::Node(YAML::NodeType::Sequence) : YAML::Node(YAML::NodeType::Map);
      }
      node.reset(node[step]);
    }
  }
}

/// control.model: the scene (without its control) with each KEY_PATH: number changed, read as a
/// scene of its own; its errors are reported at the entry, `control.model.KEY_PATH`.
SystemDesc read_control_model(Parser& p, const YAML::Node& node, const YAML::Node& root) {
  if (!node.IsMap()) p.fail("control.model", "expected a map of KEY_PATH: number, found " + describe(node));
  YAML::Node changed = YAML::Clone(root);
  changed.remove("control");
  for (const auto& entry : node) {
    const std::string path = entry.first.Scalar(), key = "control.model." + path;
    const int line = line_of(entry.first);
    try {
      p.number(entry.second, key);   // a finite number, else its reason at this entry's line
    } catch (const SceneError& e) {
      p.fail_at(key, line, e.reason);
    }
    try {
      set_key_path(changed, path, entry.second);
    } catch (const std::invalid_argument& e) {
      p.fail_at(key, line, e.what());
    }
    YAML::Node one = YAML::Clone(root);   // each change alone, so that an error names its own entry
    one.remove("control");
    set_key_path(one, path, entry.second);
    YAML::Emitter out;
    out << one;
    try {
      Parser q(p.file());
      read_sections(q, out.c_str(), p.file());
    } catch (const SceneError& e) {
      p.fail_at(key, line, (e.key == path ? "" : e.key + ": ") + e.reason);
    }
  }
  YAML::Emitter out;
  out << changed;
  try {
    Parser q(p.file());
    return read_sections(q, out.c_str(), p.file()).system;
  } catch (const SceneError& e) {   // every change alone was read: their combination is not
    p.fail("control.model", "the changes together: " + (e.key.empty() ? "" : e.key + ": ") + e.reason);
  }
}

/// The sampled loop's keys (control_loop.hpp): sample_period, delay (a multiple of it) and noise.
ControlLoopDesc read_loop(Parser& p, const Map& m) {
  ControlLoopDesc l;
  // their rules: check_loop (control_loop.hpp), after the sections; a sample period of 0 means
  // "continuous" to the loop, so a given one must be > 0
  l.sample_period = m.number("sample_period", 0);
  if (m.has("sample_period") && !(l.sample_period > 0)) p.fail(m.key("sample_period"), "must be > 0 (s)");
  l.delay = m.number("delay", 0);
  if (const YAML::Node* n = m.find("noise")) {
    const Map noise(p, *n, m.key("noise"), {"seed", "angle_deg", "rate_deg", "length", "rate_length"});
    const double seed = noise.required_number("seed");
    if (!(seed >= 0 && seed == std::floor(seed) && seed < 9007199254740992.0)) {
      p.fail(noise.key("seed"), "must be a whole number >= 0 (below 2^53)");
    }
    MeasurementNoise w;
    w.seed = static_cast<std::uint64_t>(seed);
    const auto sigma = [&](const char* k, double unit) { return unit * noise.number(k, 0); };
    w.angle = sigma("angle_deg", kDegree);
    w.rate_angle = sigma("rate_deg", kDegree);
    w.length = sigma("length", 1);
    w.rate_length = sigma("rate_length", 1);
    l.noise = w;
  }
  return l;
}

/// control.vibration: {type: lqr, q, q_rate, r}, weights > 0, or {type: rate_feedback, gain},
/// gain >= 0 (flexsim/vibration.hpp).
VibrationDesc read_vibration(Parser& p, const YAML::Node& node, const std::string& key) {
  using Type = VibrationDesc::Type;
  const Map m(p, node, key, {"type", "q", "q_rate", "r", "gain"});
  VibrationDesc v;
  v.type = m.choice<Type>("type", Type::Lqr, {{"lqr", Type::Lqr}, {"rate_feedback", Type::RateFeedback}});
  const bool lqr = v.type == Type::Lqr;
  for (auto [k, w] : {std::pair{"q", &v.q}, {"q_rate", &v.q_rate}, {"r", &v.r}}) {
    m.only_if(lqr, k, "a weight of type lqr (rate_feedback takes gain)");
    *w = m.number(k, *w);
    if (!(*w > 0)) p.fail(m.key(k), "must be > 0");
  }
  m.only_if(!lqr, "gain", "a key of type rate_feedback (lqr takes q, q_rate and r)");
  if (!lqr) {
    v.gain = m.required_number("gain");
    if (!(v.gain >= 0)) p.fail(m.key("gain"), "must be >= 0 (s)");
  }
  return v;
}

/// control: feedback linearization (MODEL.md §5) of actuated coordinates, named as the model
/// names them: pitch and s (orbit scenes), alpha_k, and length_k of telescopic units; and the
/// loop around it (sampling, delay, noise, rate limits, the controller's own model).
ControlDesc read_control(Parser& p, const YAML::Node& node, const SystemDesc& d, const YAML::Node& root) {
  const Map m(p, node, "control", {"settling_time", "coordinates", "shaping", "sample_period", "delay", "noise", "model",
                                            "vibration"});
  ControlDesc c;
  if (const YAML::Node* v = m.find("vibration")) c.vibration = read_vibration(p, *v, m.key("vibration"));
  c.settling_time = m.number("settling_time", 0);
  if (m.has("settling_time") && !(c.settling_time > 0)) p.fail(m.key("settling_time"), "must be > 0");
  c.loop = read_loop(p, m);
  const std::vector<std::string> names = controllable_coordinates(d);
  SystemDesc as_spatial = d;   // the spatial model's own (roll, yaw) named as such in a planar scene
  as_spatial.model = ModelKind::Spatial;
  Hints spatial_only;
  for (const std::string& n : controllable_coordinates(as_spatial)) {
    if (std::find(names.begin(), names.end(), n) == names.end()) {
      spatial_only.push_back({n, "a coordinate of the spatial model only (model: spatial)"});
    }
  }
  const YAML::Node& coordinates = m.require("coordinates");
  const Map targets(p, coordinates, m.key("coordinates"), names, spatial_only);
  for (const auto& entry : coordinates) {
    const std::string name = entry.first.Scalar();
    double rate_max = std::numeric_limits<double>::infinity();
    c.targets.push_back(read_target(p, entry.second, targets.key(name), name, &rate_max));
    c.loop.rate_max.push_back(rate_max);
  }
  if (const YAML::Node* n = m.find("shaping")) {
    c.shaping = read_shaping(p, *n, m.key("shaping"));
    // the shaper convolves the desired profiles' ramps (a step in q_d is the feedback's, not shaped)
    const bool ramps = std::any_of(c.targets.begin(), c.targets.end(), [](auto& t) { return !t.desired.ramps.empty(); });
    if (!ramps) {
      p.fail(m.key("shaping"), c.targets.empty() ? "shapes the controlled coordinates' profiles: control.coordinates "
                                                   "names none"
                                                 : "no controlled coordinate has ramps to shape");
    }
  }
  if (const YAML::Node* n = m.find("model")) c.loop.model = read_control_model(p, *n, root);
  return c;
}

/// The scene's name names its output folder: a plain file name.
std::string read_name(Parser& p, const Map& top) {
  const YAML::Node* n = top.find("name");
  if (!n) return std::filesystem::path(p.file()).stem().string();
  if (!n->IsScalar()) p.fail("name", "expected a word, found " + describe(*n));
  const std::string& name = n->Scalar();
  const bool plain = !name.empty() && name[0] != '.' && std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
           c == '.';
  });
  if (!plain) p.fail("name", "must be a plain file name: letters, digits, `_`, `-`, `.`, not starting with `.`");
  return name;
}

/// Where each document of a YAML stream starts; builds nothing.
class DocumentStarts : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> marks;
  void OnDocumentStart(const YAML::Mark& mark) override { marks.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

/// YAML forbids tabs in indentation (YAML 1.2, section 6.1), where yaml-cpp says "illegal map
/// value" or "illegal tab when looking for indentation".  A tab before a line's first character
/// (a sequence's `- ` counts as indentation) is refused at its line; a comment line may hold one.
void refuse_indenting_tabs(const Parser& p, const std::string& text) {
  int line = 1;
  bool indent = true, tab = false;
  for (std::size_t i = 0; i <= text.size(); ++i) {
    const char c = i < text.size() ? text[i] : '\n';
    const bool dash = c == '-' && i + 1 < text.size() && (text[i + 1] == ' ' || text[i + 1] == '\t');
    if (indent && c == '\t') {
      tab = true;
    } else if (indent && (c == ' ' || c == '\r' || dash)) {
    } else {
      if (indent && tab && c != '#') {
        p.fail_at("", line, "a tab in the indentation: YAML forbids tabs there, indent with spaces");
      }
      indent = c == '\n';
      if (c == '\n') ++line, tab = false;
    }
  }
}

/// The one YAML document of the text; syntax errors carry yaml-cpp's line.
YAML::Node load_document(const Parser& p, const std::string& text) {
  refuse_indenting_tabs(p, text);
  try {
    // Not YAML::LoadAll: yaml-cpp 0.7 loops for ever on a `,` outside any flow collection
    // (yaml-cpp issue #1040: its parser reports an empty document there without consuming the
    // token), and YAML::Load stops quietly at such a `,`.  So a parser of events counts the
    // documents first, asking for two at most.
    std::istringstream in(text);
    YAML::Parser events(in);
    DocumentStarts starts;
    if (!events.HandleNextDocument(starts)) p.fail("", "the scene is empty");
    if (events.HandleNextDocument(starts)) {
      const YAML::Mark at = starts.marks.back();
      const bool inside = at.pos >= 0 && static_cast<std::size_t>(at.pos) < text.size();
      const std::string reason = inside && text.compare(at.pos, 3, "---") == 0
                                     ? "a scene is one YAML document, found a second one"
                                     : "YAML syntax error: unexpected `" + (inside ? text.substr(at.pos, 1) : "") + "`";
      p.fail_at("", at.line >= 0 ? at.line + 1 : 0, reason);
    }
    const YAML::Node root = YAML::Load(text);
    if (root.IsNull()) p.fail("", "the scene is empty");
    return root;
  } catch (const YAML::Exception& e) {
    p.fail_at("", e.mark.line >= 0 ? e.mark.line + 1 : 0, "YAML syntax error: " + e.msg);
  }
}

/// A ModelError as a SceneError.  The model names the keys as SystemDesc holds them: angles
/// without the `_deg` of the file and `force` for a torque; a ramp's key may be followed by a
/// word ("units[0].alpha.ramps[1] duration: must be > 0").
[[noreturn]] void report(const Parser& p, const std::string& message) {
  const std::size_t colon = message.find(": ");
  if (colon == std::string::npos) p.fail("", message);
  std::string key = message.substr(0, colon), reason = message.substr(colon + 2);
  const std::size_t space = key.find(' ');
  if (space != std::string::npos) {
    reason = key.substr(space + 1) + " " + reason;
    key.resize(space);
  }
  const std::size_t dot = key.rfind('.');
  if (dot != std::string::npos) {
    const std::string parent = key.substr(0, dot), leaf = key.substr(dot + 1);
    const std::size_t parent_dot = parent.rfind('.');
    const std::string coordinate = parent.substr(parent_dot == std::string::npos ? 0 : parent_dot + 1);
    if (coordinate == "pitch" || coordinate == "alpha" || coordinate == "beta") {
      if (leaf == "initial") key = parent + ".initial_deg";
      if (leaf == "rate") key = parent + ".rate_deg";
      if (leaf == "force") key = parent + ".torque";
      if (leaf == "limits") key = parent + ".limits_deg";
    }
  }
  p.fail(key, reason);
}

/// Model::build's checks (masses > 0, ranges of l and s, ramps in order, ...) and the
/// controller's (controlled coordinates actuated, gains, u_max), with the scene's keys and lines.
/// A spatial scene: spatial::Model::build's (what the spatial model does not run yet among them).
/// control.model's model, the controller's (M: the planar or the spatial Model, the scene's):
/// it builds, with the scene's coordinates.
template <class M>
std::optional<M> controller_model(const Parser& p, const Scene& scene, const M& m) {
  if (!scene.control || !scene.control->loop.model) return std::nullopt;
  std::optional<M> own;
  try {
    own.emplace(M::build(*scene.control->loop.model));
  } catch (const ModelError& e) {
    p.fail("control.model", std::string("the controller's model: ") + e.what());
  }
  try {
    check_controller_model(m, *own);
  } catch (const ControlError& e) {
    p.fail(e.key, e.what());
  }
  return own;
}

void check_builds(const Parser& p, const Scene& scene) {
  const auto control = [&](const auto& m) {
    try {
      if (scene.control) {
        check_loop(*scene.control);
        Plant plant(m);   // the controller, its shaper's auto and the LQR built as the run builds them
        close_loop(plant, *scene.control);
      }
    } catch (const ControlError& e) {
      p.fail(e.key, e.what());
    }
  };
  try {
    if (scene.system.model == ModelKind::Spatial) {
      const spatial::Model m = spatial::Model::build(scene.system);
      const std::optional<spatial::Model> own = controller_model(p, scene, m);
      control(own ? *own : m);
    } else {
      const Model m = Model::build(scene.system);
      const std::optional<Model> own = controller_model(p, scene, m);
      control(own ? *own : m);
    }
  } catch (const ModelError& e) {
    report(p, e.what());
  }
}

}   // namespace

SceneError::SceneError(std::string f, std::string k, int l, std::string r)
    : std::runtime_error(error_text(f, k, l, r)),
      file(std::move(f)),
      key(std::move(k)),
      reason(std::move(r)),
      line(l) {}

namespace {

/// The scene's sections are read one by one, and of their errors the one on the earliest line
/// is reported: a scene's errors in file order.  A section that needs another is read only when
/// that one was read without error (base and control need the environment, control the
/// platform and the units, every system section the model): its errors could be the other's echo.
Scene read_sections(Parser& p, const std::string& text, const std::string& name) {
  const YAML::Node root = load_document(p, text);
  std::vector<SceneError> errors;
  const Map top(p, root, "",
                {"name", "model", "environment", "platform", "base", "units", "control", "simulation", "output"}, {},
                &errors);
  Scene scene;
  scene.path = name;
  scene.text = text;
  SystemDesc& d = scene.system;
  std::vector<std::string> failed;
  const auto section = [&](const std::string& key, const std::vector<std::string>& needs, auto read) {
    for (const std::string& n : needs) {
      if (std::find(failed.begin(), failed.end(), n) != failed.end()) return;
    }
    try {
      read();
    } catch (const SceneError& e) {
      errors.push_back(e);
      failed.push_back(key);
    }
  };
  section("name", {}, [&] { d.name = read_name(p, top); });
  section("model", {}, [&] {
    d.model = top.choice<ModelKind>("model", ModelKind::Planar,
                                    {{"planar", ModelKind::Planar}, {"spatial", ModelKind::Spatial}});
  });
  const bool spatial = d.model == ModelKind::Spatial;   // the sections' keys depend on it
  section("environment", {"model"}, [&] { d.env = read_environment(p, top.find("environment")); });
  section("platform", {"model"}, [&] {
    if (const YAML::Node* n = top.find("platform")) d.platform = read_platform(p, *n, spatial);
  });
  section("units", {"model"}, [&] {
    if (const YAML::Node* n = top.find("units")) d.units = read_units(p, *n, spatial);
  });
  section("base", {"environment", "units"}, [&] {
    const YAML::Node* n = top.find("base");
    if (!n) return;
    if (d.env.type == EnvType::Ground) {
      p.fail("base", "only in orbit and free scenes (a ground scene's first joint is fixed at the origin)");
    }
    d.base = read_base(p, *n);
    // the base carries unit 1; Model::build ignores a base without units
    if (d.units.empty()) p.fail("base", "needs a unit to carry (units is empty)");
  });
  section("simulation", {"model"}, [&] { scene.simulation = read_simulation(p, top.find("simulation"), d); });
  section("output", {}, [&] { scene.output = read_output(p, top.find("output")); });
  section("control", {"environment", "platform", "units"}, [&] {
    const YAML::Node* n = top.find("control");
    if (n) scene.control = read_control(p, *n, d, root);
  });
  if (!errors.empty()) {   // the earliest line first; an error without a line after those with one
    const auto order = [](const SceneError& e) { return e.line > 0 ? e.line : std::numeric_limits<int>::max(); };
    throw *std::min_element(errors.begin(), errors.end(),
                            [&](const SceneError& a, const SceneError& b) { return order(a) < order(b); });
  }
  return scene;
}

}   // namespace

/// Model::build's and the controller's checks come after, on a scene whose every section was read.
Scene parse_scene(const std::string& text, const std::string& name) {
  Parser p(name);
  Scene scene = read_sections(p, text, name);
  check_builds(p, scene);
  return scene;
}

Scene read_scene(const std::string& text, const std::string& name) {
  Parser p(name);
  return read_sections(p, text, name);
}

std::vector<std::string> spatial_scene_keys() {
  std::vector<std::string> keys;
  const auto add = [&](const std::string& level, const std::vector<std::string>& names) {
    for (const std::string& k : names) keys.push_back(level + k);
  };
  add("platform.", kSpatialPlatformKeys);
  add("units[k].", kSpatialUnitKeys);
  add("units[k].joint.", kSpatialJointKeys);
  add("units[k].slewing.", kSpatialSegmentKeys);
  add("units[k].deployable.", kSpatialSegmentKeys);
  return keys;
}

namespace {
/// A quoted scalar ("5") tagged !!str: yaml-cpp's emitter writes its text plain, a number again.
void keep_strings(YAML::Node n) {
  if (n.IsScalar() && n.Tag() == "!") n.SetTag("tag:yaml.org,2002:str");
  if (n.IsMap()) {
    for (auto kv : n) keep_strings(kv.second);
  } else if (n.IsSequence()) {
    for (auto e : n) keep_strings(e);
  }
}
}   // namespace

std::string set_key_paths(const std::string& text, const std::string& file,
                          const std::vector<std::pair<std::string, std::optional<std::string>>>& changes) {
  Parser p(file);
  YAML::Node root = load_document(p, text);
  for (const auto& [path, value] : changes) {
    try {
      set_key_path(root, path, value ? YAML::Load(*value) : YAML::Node(), !value);
    } catch (const std::invalid_argument& e) {
      throw SceneError(file, path, 0, e.what());
    } catch (const YAML::Exception& e) {
      throw SceneError(file, path, 0, "the value is not YAML: " + e.msg);
    }
  }
  keep_strings(root);
  YAML::Emitter out;
  out << root;
  return std::string(out.c_str()) + "\n";
}

Scene load_scene(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw SceneError(path, "", 0, "is a directory, not a scene file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError(path, "", 0, "cannot open the file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_scene(text.str(), path);
}

}   // namespace flexsim
