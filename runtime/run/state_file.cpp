// state.txt, the state a run continues from (state_file.hpp): one table of keys writes and
// reads it; and system_digest, what a state belongs to.
#include "flexsim/state_file.hpp"

#include "flexsim/spatial/dynamics.hpp"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <type_traits>

namespace flexsim {

// ---- the key table ------------------------------------------------------------------------

namespace {
constexpr const char* kStateMagic = "flexsim-state 1";

std::string num(double v) {   // %.17g reads back bit for bit; nan and inf as strtod reads them
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

double to_double(const std::string& v) {
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0') throw std::invalid_argument("not a number: '" + v + "'");
  return x;
}

long to_long(const std::string& v) {
  char* end = nullptr;
  const long x = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0') throw std::invalid_argument("not an integer: '" + v + "'");
  return x;
}

/// "A B": the value's words before and after its last space (a name may hold spaces)
std::pair<std::string, std::string> two_values(const std::string& v) {
  const std::size_t sp = v.rfind(' ');
  if (sp == std::string::npos) throw std::invalid_argument("needs two values");
  return {v.substr(0, sp), v.substr(sp + 1)};
}

using Values = std::vector<std::string>;   // the values of a key's lines, one a line

/// A key of state.txt: its lines' values from a state, and one line's value into a state.
struct StateKey {
  const char* name;
  bool required;   ///< a state without it is refused (the others: absent from older states)
  std::function<Values(const RunState&)> write;
  std::function<void(RunState&, const std::string&)> read;   ///< throws std::invalid_argument(reason)
};

/// A key of one value, the member `get(state)` (a text, a double or a count).
template <class Get>
StateKey field(const char* name, Get get, bool required = false) {
  using T = std::decay_t<decltype(get(std::declval<RunState&>()))>;
  StateKey k{name, required, nullptr, nullptr};
  if constexpr (std::is_same_v<T, std::string>) {
    k.write = [get](const RunState& s) { return Values{get(s)}; };
    k.read = [get](RunState& s, const std::string& v) { get(s) = v; };
  } else if constexpr (std::is_same_v<T, double>) {
    k.write = [get](const RunState& s) { return Values{num(get(s))}; };
    k.read = [get](RunState& s, const std::string& v) { get(s) = to_double(v); };
  } else {
    static_assert(std::is_same_v<T, long>);
    k.write = [get](const RunState& s) { return Values{std::to_string(get(s))}; };
    k.read = [get](RunState& s, const std::string& v) { get(s) = to_long(v); };
  }
  return k;
}

/// Every key in the order of the file.
const std::vector<StateKey>& state_table() {
  static const std::vector<StateKey> table{
      field(
          "scene_name", [](auto& s) -> auto& { return s.scene_name; }),
      field(
          "system_digest", [](auto& s) -> auto& { return s.system_digest; }),
      field(
          "state_form", [](auto& s) -> auto& { return s.state_form; }, true),
      field(
          "integrator", [](auto& s) -> auto& { return s.integrator; }),
      field(
          "rtol", [](auto& s) -> auto& { return s.rtol; }),
      field(
          "atol_factor", [](auto& s) -> auto& { return s.atol_factor; }),
      field(
          "max_step", [](auto& s) -> auto& { return s.max_step; }),
      field(
          "max_local_error", [](auto& s) -> auto& { return s.max_local_error; }),
      field(
          "output_dt", [](auto& s) -> auto& { return s.output_dt; }),
      field(
          "t_end", [](auto& s) -> auto& { return s.t_end; }),
      field(
          "t", [](auto& s) -> auto& { return s.t; }, true),
      field(
          "rows", [](auto& s) -> auto& { return s.rows; }),
      field(
          "t_reached", [](auto& s) -> auto& { return s.t_reached; }),
      // E0 read says that the record has it (an older state's energy record starts afresh without)
      {"E0", false, [](const RunState& s) { return Values{num(s.energy.E0)}; },
       [](RunState& s, const std::string& v) { s.energy.E0 = to_double(v), s.energy.have_E0 = true; }},
      field(
          "E0_rel", [](auto& s) -> auto& { return s.energy.E0_rel; }),
      field(
          "max_abs_W", [](auto& s) -> auto& { return s.energy.max_abs_W; }),
      field(
          "max_abs_dE", [](auto& s) -> auto& { return s.energy.max_abs_dE; }),
      field(
          "max_abs_energy_var_pct", [](auto& s) -> auto& { return s.energy.max_abs_var_pct; }),
      field(
          "max_abs_energy_residual", [](auto& s) -> auto& { return s.energy.max_abs_residual; }),
      field(
          "steps", [](auto& s) -> auto& { return s.stats.steps; }),
      field(
          "rhs_evaluations", [](auto& s) -> auto& { return s.stats.rhs_evals; }),
      field(
          "jacobian_evaluations", [](auto& s) -> auto& { return s.stats.jac_evals; }),
      field(
          "linear_iterations", [](auto& s) -> auto& { return s.stats.lin_iters; }),
      field(
          "error_test_failures", [](auto& s) -> auto& { return s.stats.err_test_fails; }),
      field(
          "nonlinear_failures", [](auto& s) -> auto& { return s.stats.nonlin_fails; }),
      field(
          "wall_time_s", [](auto& s) -> auto& { return s.wall_time_s; }),
      // exp-adams' largest local error estimate: "VALUE T INDEX", absent before the first
      {"local_error", false,
       [](const RunState& s) {
         const IntegratorStats& st = s.stats;
         if (st.local_error_in < 0) return Values{};
         return Values{num(st.local_error) + " " + num(st.local_error_t) + " " + std::to_string(st.local_error_in)};
       },
       [](RunState& s, const std::string& v) {
         std::istringstream in(v);
         std::string e, t, i;
         if (!(in >> e >> t >> i)) throw std::invalid_argument("needs three values");
         s.stats.local_error = to_double(e), s.stats.local_error_t = to_double(t);
         s.stats.local_error_in = static_cast<int>(to_long(i));
       }},
      // one line a control target: "COUNT FIRST_T"
      {"saturation", false,
       [](const RunState& s) {
         Values v;
         for (std::size_t j = 0; j < s.saturated_rows.size(); ++j) {
           v.push_back(std::to_string(s.saturated_rows[j]) + " " + num(s.first_saturation_t[j]));
         }
         return v;
       },
       [](RunState& s, const std::string& v) {
         const auto [count, t] = two_values(v);
         s.saturated_rows.push_back(to_long(count));
         s.first_saturation_t.push_back(to_double(t));
       }},
      // one line a validity check: its record (ValidityGuards::state_lines)
      {"validity", false, [](const RunState& s) { return s.validity; },
       [](RunState& s, const std::string& v) { s.validity.push_back(v); }},
      // one line a component of y: "NAME VALUE"
      {"y", true,
       [](const RunState& s) {
         Values v;
         for (std::size_t i = 0; i < s.y.size(); ++i) v.push_back(s.names[i] + " " + num(s.y[i]));
         return v;
       },
       [](RunState& s, const std::string& v) {
         const auto [name, value] = two_values(v);
         s.names.push_back(name);
         s.y.push_back(to_double(value));
       }},
  };
  return table;
}

const StateKey* key_named(const std::string& name) {
  for (const StateKey& k : state_table()) {
    if (name == k.name) return &k;
  }
  return nullptr;
}
}   // namespace

std::vector<std::string> state_keys() {
  std::vector<std::string> names;
  for (const StateKey& k : state_table()) names.push_back(k.name);
  return names;
}

std::string state_text(const RunState& s) {
  std::string o = std::string(kStateMagic) + "\n";
  o += "# the state of a flexsim run, to continue it: flexsim run SCENE --from DIR (docs/outputs.md)\n";
  for (const StateKey& k : state_table()) {
    for (const std::string& v : k.write(s)) o += std::string(k.name) + " " + v + "\n";
  }
  return o;
}

RunState parse_state(const std::string& text, const std::string& path) {
  RunState s;
  std::istringstream in(text);
  std::set<std::string> seen;
  int n = 0;
  const auto fail = [&](const std::string& why) {
    throw std::invalid_argument(path + ":" + std::to_string(n) + ": " + why);
  };
  for (std::string line; std::getline(in, line);) {
    if (++n == 1) {
      if (line != kStateMagic) fail("not a flexsim state file (first line '" + std::string(kStateMagic) + "')");
      continue;
    }
    if (line.empty() || line[0] == '#') continue;
    const std::size_t sp = line.find(' ');
    const std::string name = line.substr(0, sp), value = sp == std::string::npos ? "" : line.substr(sp + 1);
    const StateKey* key = key_named(name);
    if (!key) fail(name + ": unknown key");
    try {
      key->read(s, value);
    } catch (const std::invalid_argument& e) {
      fail(name + ": " + e.what());
    }
    seen.insert(name);
  }
  if (n == 0) fail("empty: not a flexsim state file");
  for (const StateKey& k : state_table()) {
    if (k.required && !seen.count(k.name)) fail(std::string(k.name) + ": missing: the state is incomplete");
  }
  return s;
}

SimulationSettings continued_settings(const SimulationSettings& scene, const RunState& state) {
  SimulationSettings s = scene;
  s.integrator = state.integrator;
  s.rtol = state.rtol;
  s.atol_factor = state.atol_factor;
  s.max_step = state.max_step;
  s.max_local_error = state.max_local_error;
  return s;
}

// ---- system_digest ------------------------------------------------------------------------------

namespace {
/// FNV-1a, 64 bits, over the bytes of the values fed to it.
class Digest {
 public:
  void add(double v) { bytes(&v, sizeof v); }
  void add(long v) { bytes(&v, sizeof v); }
  void add(const std::string& v) { add(static_cast<long>(v.size())), bytes(v.data(), v.size()); }
  void add(const Profile& p) {
    add(p.q0), add(p.v0), add(static_cast<long>(p.ramps.size()));
    for (const Ramp& r : p.ramps) add(r.t0), add(r.duration), add(r.delta);
    // the options added later enter only when used, so that the digests of earlier scenes stay
    if (!p.rate_ramps.empty()) add(std::string("rate_ramps")), add(static_cast<long>(p.rate_ramps.size()));
    for (const Ramp& r : p.rate_ramps) add(r.t0), add(r.duration), add(r.delta);
  }
  void add(const Segment& g) {
    add(g.m), add(g.L), add(g.EI), add(g.EA);
    if (g.stiffening != 0) add(std::string("stiffening"));
  }
  std::string hex() const {
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h_));
    return buf;
  }

 private:
  void bytes(const void* p, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) h_ = (h_ ^ static_cast<const unsigned char*>(p)[i]) * 1099511628211ull;
  }
  std::uint64_t h_ = 14695981039346656037ull;
};
}   // namespace

namespace {
void add_coordinates(Digest& d, const Coordinates& m) {
  for (const Coordinate& c : m.coords) {
    d.add(c.name), d.add(static_cast<long>(c.mode)), d.add(c.initial), d.add(c.rate), d.add(c.force);
    d.add(c.profile);
  }
}
void add(Digest& d, const spatial::Vec3& v) { d.add(v.x()), d.add(v.y()), d.add(v.z()); }
void add(Digest& d, const spatial::Node& b) {
  d.add(static_cast<long>(b.type)), d.add(static_cast<long>(b.coord));
  add(d, b.axis), add(d, b.offset), add(d, b.h), add(d, b.J_own);
  d.add(b.mass), d.add(b.K), d.add(b.c), d.add(b.J_at);
  for (int i = 0; i < 9; ++i) d.add(b.I(i));
  for (const spatial::Node::LineMass& l : b.lines) d.add(l.m), d.add(l.x0), d.add(l.x1);
  for (const spatial::Node::PointMass& p : b.points) d.add(p.m), d.add(p.x);
}

/// The controller's targets (none: nothing added, so an open-loop run's digest is the system's).
void add_control(Digest& d, const std::optional<ControlDesc>& control) {
  if (!control) return;
  d.add(control->settling_time);
  for (const ControlTarget& t : control->targets) {
    d.add(t.coordinate), d.add(t.settling_time), d.add(t.kp), d.add(t.kv), d.add(t.u_max);
    d.add(t.desired.initial), d.add(t.desired.rate);
    for (const Ramp& r : t.desired.ramps) d.add(r.t0), d.add(r.duration), d.add(r.delta);
  }
  if (const std::optional<ShapingDesc>& s = control->shaping) {   // (auto: -1, resolved from the system)
    d.add(static_cast<long>(s->type)), d.add(s->frequency_hz.value_or(-1)), d.add(s->damping.value_or(-1));
    d.add(s->vtol);
  }
  // none: nothing added, so a run without it keeps its digest
  if (const std::optional<VibrationDesc>& v = control->vibration) {
    if (v->type == VibrationDesc::Type::Lqr) {
      d.add(std::string("lqr")), d.add(v->q), d.add(v->q_rate), d.add(v->r);
    } else {
      d.add(std::string("rate_feedback")), d.add(v->gain);
    }
  }
}
}   // namespace

std::string system_digest(const spatial::Model& m, const std::optional<ControlDesc>& control) {
  Digest d;
  d.add(std::string("spatial"));
  d.add(static_cast<long>(m.desc.env.type)), d.add(static_cast<long>(m.field)), d.add(m.mu), d.add(m.r0);
  add(d, m.gravity);
  d.add(m.root_mass);
  for (int i = 0; i < 9; ++i) d.add(m.root_I(i));
  add(d, m.root_gravity);
  for (const spatial::Node& b : m.nodes) add(d, b);   // the chain as the recursion sees it
  add_coordinates(d, m);
  add_control(d, control);
  return d.hex();
}

std::string system_digest(const Model& m, const std::optional<ControlDesc>& control) {
  Digest d;
  d.add(static_cast<long>(m.env)), d.add(static_cast<long>(m.gravity)), d.add(m.mu), d.add(m.g), d.add(m.r0);
  for (const Body& b : m.bodies) {
    d.add(b.kernel->name);
    const generated::BodyParams& p = b.params;
    d.add(p.slewing), d.add(p.deployable);
    d.add(p.m_J), d.add(p.J_R), d.add(p.K), d.add(p.m_tip), d.add(p.J_tip), d.add(b.joint_damping);
    for (double c : b.modal_damping) d.add(c);
  }
  add_coordinates(d, m);
  add_control(d, control);
  return d.hex();
}

}   // namespace flexsim
