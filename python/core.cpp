// flexsim._core: the C++ side of the Python module.  Scenes (the C++ parser, the one place of
// validation), the simulation session, forward dynamics and the linear model.  The pure-Python
// package (python/flexsim/) wraps these in the documented API (docs/python.md).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "flexsim/linearize.hpp"
#include "flexsim/modes.hpp"
#include "flexsim/run_folder.hpp"
#include "flexsim/scene.hpp"
#include "flexsim/vibration.hpp"

namespace py = pybind11;
using namespace flexsim;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

Array to_array(const double* v, std::size_t n) {
  Array a(static_cast<py::ssize_t>(n));
  std::copy(v, v + n, a.mutable_data());
  return a;
}
Array to_array(const std::vector<double>& v) { return to_array(v.data(), v.size()); }
Array to_array(const Eigen::VectorXd& v) { return to_array(v.data(), static_cast<std::size_t>(v.size())); }
Array to_array(const Eigen::MatrixXd& M) {
  Array a({static_cast<py::ssize_t>(M.rows()), static_cast<py::ssize_t>(M.cols())});
  for (int r = 0; r < M.rows(); ++r) {
    for (int c = 0; c < M.cols(); ++c) a.mutable_at(r, c) = M(r, c);
  }
  return a;
}

/// The data of a numpy vector of length n (no copy), or a ValueError naming `what`.
const double* data_of(const Array& a, std::size_t n, const char* what) {
  if (a.ndim() != 1 || static_cast<std::size_t>(a.shape(0)) != n) {
    throw py::value_error(std::string(what) + " must be a vector of length " + std::to_string(n));
  }
  return a.data();
}

/// A folder that Result.save refuses or cannot write: flexsim.FolderError in Python.
struct FolderException : std::runtime_error {
  FolderException(const std::string& why, std::string dir) : std::runtime_error(why), dir(std::move(dir)) {}
  std::string dir;
};

// ---- scenes as Python data -------------------------------------------------------------------

/// A plain YAML scalar as the YAML 1.2 core schema reads it: null, bool, int, float, else str,
/// with the scene parser's numbers (below) and booleans: only `true` and `false`, the words its
/// boolean keys take (scene.cpp, `choice`), so `True` stays the string a scene refuses.  Quoted
/// scalars stay strings.
py::object scalar(const YAML::Node& n) {
  const std::string& s = n.Scalar();
  if (n.Tag() != "?") return py::str(s);
  if (s.empty() || s == "~" || s == "null" || s == "Null" || s == "NULL") return py::none();
  if (s == "true") return py::bool_(true);
  if (s == "false") return py::bool_(false);
  long long i = 0;
  const char* end = s.data() + s.size();
  const char* b = s.data() + (s[0] == '+' ? 1 : 0);
  auto [pi, ei] = std::from_chars(b, end, i);
  if (ei == std::errc() && pi == end && (b == s.data() || *b != '-')) return py::int_(i);
  // a number as the scene parser's Parser::number reads it (scene.cpp): std::from_chars, which
  // takes no hex (0x10 is a string, as a scene refuses it) and no locale; `inf` and `nan` are words
  double d = 0;
  const auto [pd, ed] = std::from_chars(b, end, d);
  if (ed == std::errc() && pd == end && (b == s.data() || *b != '-') && s.find_first_of("nN") == std::string::npos) {
    return py::float_(d);
  }
  if (s == ".inf" || s == ".Inf" || s == "+.inf") return py::float_(INFINITY);
  if (s == "-.inf" || s == "-.Inf") return py::float_(-INFINITY);
  if (s == ".nan" || s == ".NaN") return py::float_(NAN);
  return py::str(s);
}

py::object to_python(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Scalar:
      return scalar(n);
    case YAML::NodeType::Sequence: {
      py::list l;
      for (const YAML::Node& e : n) l.append(to_python(e));
      return std::move(l);
    }
    case YAML::NodeType::Map: {
      py::dict d;
      for (const auto& kv : n) d[py::str(kv.first.Scalar())] = to_python(kv.second);
      return std::move(d);
    }
    default:
      return py::none();
  }
}

/// The documents' starts (a YAML::Parser's events), to count them.
struct DocumentStarts : YAML::EventHandler {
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

/// The 1-based line of every key path below `n` ("grid.units[0].payload.mass", "metrics[1]").
void key_lines(const YAML::Node& n, const std::string& path, py::dict& lines) {
  if (n.IsMap()) {
    for (const auto& kv : n) {
      const std::string key = path.empty() ? kv.first.Scalar() : path + "." + kv.first.Scalar();
      lines[py::str(key)] = kv.first.Mark().line + 1;
      key_lines(kv.second, key, lines);
    }
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string key = path + "[" + std::to_string(i) + "]";
      lines[py::str(key)] = n[i].Mark().line + 1;
      key_lines(n[i], key, lines);
    }
  }
}

/// A YAML file other than a scene (a sweep file) read as a scene is: yaml-cpp, one document, the
/// scalars by scalar() above (YAML 1.2's core schema, as Scene.to_dict gives a scene), syntax
/// errors as SceneError with the line.  Returns (data, {key path: line}).  As scene.cpp's
/// load_document, the documents are counted first: yaml-cpp 0.7's Load stops quietly at a `,`
/// outside a flow collection (its issue #1040), which the second "document" shows.
py::tuple load_yaml(const std::string& text, const std::string& name) {
  try {
    std::istringstream in(text);
    YAML::Parser events(in);
    DocumentStarts starts;
    if (events.HandleNextDocument(starts) && events.HandleNextDocument(starts)) {
      const YAML::Mark at = starts.marks.back();
      throw SceneError(name, "", at.line + 1, "YAML syntax error: a second document or an unexpected `,`");
    }
    const YAML::Node root = YAML::Load(text);
    py::dict lines;
    key_lines(root, "", lines);
    return py::make_tuple(to_python(root), lines);
  } catch (const YAML::Exception& e) {
    throw SceneError(name, "", e.mark.line >= 0 ? e.mark.line + 1 : 0, "YAML syntax error: " + e.msg);
  }
}

/// Block style for mappings, flow style for sequences of scalars ([1.0, 0.5]), as the scenes
/// of scenes/ are written.
void restyle(YAML::Node n) {
  if (n.IsMap()) {
    n.SetStyle(YAML::EmitterStyle::Block);
    for (auto kv : n) restyle(kv.second);
  } else if (n.IsSequence()) {
    bool scalars = true;
    for (auto e : n) scalars = scalars && e.IsScalar();
    n.SetStyle(scalars ? YAML::EmitterStyle::Flow : YAML::EmitterStyle::Block);
    for (auto e : n) restyle(e);
  }
}

std::string block_yaml(const std::string& text) {
  YAML::Node root = YAML::Load(text);
  restyle(root);
  YAML::Emitter out;
  out << root;
  return std::string(out.c_str()) + "\n";
}

// ---- the simulation -------------------------------------------------------------------------

struct Settings {
  std::string integrator;   // "" keeps the scene's
  double rtol = 0;   // 0 keeps the scene's
  double t_end = 0;   // 0 keeps the scene's
  double output_dt = 0;   // 0 keeps the scene's
  std::string state = "encke";
  bool geometry = true;   // false: no geometry frames, as the scene's output.geometry_points: 0
};

/// A run session (flexsim/run.hpp: the command line's run loop) with the caller's inputs, and
/// the open-loop plant for accel() and linearize().
class PySimulation {
 public:
  PySimulation(const Scene& scene, const Settings& s) : scene_(scene), settings_(s), state_(s.state) {
    apply(s, &scene_.simulation);
    if (state_ != "encke" && state_ != "absolute") throw py::value_error("state is 'encke' or 'absolute'");
    if (!s.geometry) scene_.output.geometry_points = 0;
    reset();
  }

  /// The caller's settings over a run's (0 and "" keep the run's), checked as the command line does.
  static void apply(const Settings& s, SimulationSettings* run) {
    SimulationSettings& sim = *run;
    if (!s.integrator.empty()) sim.integrator = s.integrator;
    if (s.rtol != 0) {
      if (!valid_rtol(s.rtol)) throw py::value_error(std::string("rtol must be in ") + kRtolRange);
      sim.rtol = s.rtol;
    }
    if (s.t_end != 0) {
      if (!(s.t_end > 0) || !std::isfinite(s.t_end)) throw py::value_error("t_end must be > 0");
      sim.t_end = s.t_end;
    }
    if (s.output_dt != 0) {
      if (!(s.output_dt > 0) || !std::isfinite(s.output_dt)) throw py::value_error("output_dt must be > 0");
      sim.output_dt = s.output_dt;
    }
    Method m;
    if (!method_from_name(sim.integrator, &m)) {
      throw py::value_error("unknown integrator " + sim.integrator + " (" + user_facing_method_names() + ")");
    }
  }

  /// Continues from a state (state.txt's text), as `flexsim run SCENE --from DIR` does: a new run
  /// of the scene with the state's integrator, tolerances and form (continued_settings), the
  /// caller's settings over them, resumed at the state's time and output row.
  void set_state(const std::string& text, const std::string& name) {
    RunState st;
    try {
      st = parse_state(text, name);
    } catch (const std::invalid_argument& e) {
      throw py::value_error(e.what());
    }
    SimulationSettings sim = continued_settings(scene_.simulation, st);
    apply(settings_, &sim);
    if (st.state_form != "encke" && st.state_form != "absolute")
      throw py::value_error(name + ": state_form is encke or absolute");
    const SimulationSettings kept = scene_.simulation;
    const std::string kept_form = state_;
    scene_.simulation = sim;
    state_ = st.state_form;
    reset();
    try {
      run_->resume(st);
    } catch (const std::invalid_argument& e) {   // another scene's state: back to this run's own start
      scene_.simulation = kept, state_ = kept_form;
      reset();
      throw py::value_error(name + ": " + e.what());
    }
  }

  /// state.txt's text of the run now (Simulation::run_state): what set_state and --from continue.
  std::string state_text() const { return flexsim::state_text(run_->run_state()); }

  /// One line a triggered validity check and the error estimate, as `flexsim run` prints them.
  std::vector<std::pair<std::string, std::string>> warnings() const {
    std::vector<std::pair<std::string, std::string>> v;
    for (const Warning& w : run_->warnings()) v.emplace_back(w.kind, w.message(run_->t_reached()));
    return v;
  }

  /// The coordinates of either model (q's names, modes and order).
  const Coordinates& coords() const { return run_->coordinates(); }
  Plant& plant() { return run_->plant(); }

  /// A new run from t = 0, with the scene's inputs.
  void reset() {
    run_.reset();
    open_loop_.reset();
    const StateForm form = state_ == "absolute" ? StateForm::Absolute : StateForm::Encke;
    run_ = std::make_unique<Simulation>(scene_.system, scene_.control, scene_.simulation, form);
    run_->configure_outputs(scene_.output);   // the geometry and full columns of `flexsim run SCENE`
    const spatial::Model* sm = run_->spatial_model();
    open_loop_ = sm ? std::make_unique<Plant>(*sm, form) : std::make_unique<Plant>(run_->model(), form);
    inputs_changed_ = false;
    actuated_.clear();
    for (int c : coords().integrated) {
      if (coords().coords[c].mode == CoordMode::Actuated) actuated_.push_back(c);
    }
  }

  /// The plant without the scene's controller, with the run's inputs: accel() and linearize()
  /// are the forward dynamics and the linear model of the plant itself, like `flexsim accel`
  /// and `flexsim linearize`.
  Plant& open_loop() {
    for (int c : actuated_) open_loop_->set_input(c, plant().input(c));
    return *open_loop_;
  }

  double t() const { return run_->t(); }
  double t_end() const { return run_->t_end(); }
  double output_dt() const { return run_->settings().output_dt; }
  std::string status() const { return status_name(run_->status()); }
  std::vector<std::string> columns() const { return run_->columns(); }

  py::list coordinates() const {
    static const char* kModes[] = {"free", "locked", "ramps", "actuated"};
    py::list l;
    for (const Coordinate& c : coords().coords) l.append(py::make_tuple(c.name, kModes[static_cast<int>(c.mode)]));
    return l;
  }

  std::vector<std::string> inputs() const {
    std::vector<std::string> v;
    for (int c : actuated()) v.push_back(coords().coords[c].name);
    return v;
  }

  py::tuple state() const { return py::make_tuple(to_array(run_->q()), to_array(run_->qd())); }

  double input(const std::string& name) const { return run_->plant().input(actuated_index(name)); }

  /// The force holds from t() on; the integrator restarts at the next advance (see advance()).
  void set_input(const std::string& name, double value) {
    if (!std::isfinite(value)) throw py::value_error("input " + name + " must be finite");
    const int c = actuated_index(name);
    if (plant().input(c) != value) inputs_changed_ = true;
    plant().set_input(c, value);
  }

  /// Integrates to t (clipped to t_end) with the GIL released.  After an input change the
  /// integrator restarts at (t(), y) first (Simulation::reinit: its history, built on the old
  /// force, would be wrong across the jump).  Every 50 ms the stop check takes the GIL and runs
  /// Python's signal handlers: Ctrl-C stops the run at a step boundary and raises
  /// KeyboardInterrupt here, leaving a session that can advance again.  With wall_limit > 0 (s)
  /// the stop check also stops the run at the first step boundary past that much wall time:
  /// status "interrupted", the session usable (a sweep's case_timeout).
  std::string advance(double t_target, double wall_limit) {
    if (std::isnan(t_target)) throw py::value_error("t must be a number");
    if (inputs_changed_ && run_->status() != RunStatus::Completed && run_->status() != RunStatus::Failed) {
      run_->reinit();
      inputs_changed_ = false;
    }
    bool interrupted = false;
    auto last = std::chrono::steady_clock::now();
    const auto deadline = last + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                     std::chrono::duration<double>(wall_limit > 0 ? wall_limit : 1e9));
    run_->set_stop_check([&interrupted, &last, deadline] {
      const auto now = std::chrono::steady_clock::now();
      if (now >= deadline) return true;
      if (now - last < std::chrono::milliseconds(50)) return false;
      last = now;
      py::gil_scoped_acquire gil;
      if (PyErr_CheckSignals() != 0) interrupted = true;   // the handler's exception stays set
      return interrupted;
    });
    RunStatus st;
    {
      py::gil_scoped_release nogil;
      st = run_->advance(t_target);
    }
    run_->set_stop_check({});
    if (interrupted) throw py::error_already_set();
    return status_name(st);
  }

  std::string failure() const { return run_->failure(); }
  double failure_t() const { return run_->failure_t(); }
  double last_step() const { return run_->stats().last_step; }

  /// The rows so far as a (rows, columns) array.
  Array rows() const {
    const auto& rows = run_->rows();
    const std::size_t nc = run_->columns().size();
    Array a({static_cast<py::ssize_t>(rows.size()), static_cast<py::ssize_t>(nc)});
    double* out = a.mutable_data();
    for (const std::vector<double>& r : rows) out = std::copy(r.begin(), r.end(), out);
    return a;
  }

  /// The geometry frames of the rows so far as a (rows, points, 4) float32 array (x0, y0, dx, dy;
  /// a spatial run's (rows, points, 6): x0, y0, z0, dx, dy, dz), and geometry.json without its
  /// frames and times ("" without geometry): what Result.save writes.
  py::array_t<float> geometry() const {
    const std::vector<float>& g = run_->kept_geometry();
    const py::ssize_t points = geometry_points(run_->output_rows().members());
    const py::ssize_t values = 2 * run_->output_rows().geometry_dims();
    const py::ssize_t rows = points > 0 ? static_cast<py::ssize_t>(g.size()) / (values * points) : 0;
    py::array_t<float> a({rows, points, values});
    std::copy(g.begin(), g.end(), a.mutable_data());
    return a;
  }
  std::string geometry_layout() const { return flexsim::geometry_layout(*run_); }

  std::string run_json() const { return run_->run_json(RunSource{scene_.path, scene_.text}); }

  py::tuple accel(double t, const Array& q_in, const Array& qd_in, const py::object& u) {
    const std::size_t n = static_cast<std::size_t>(coords().n);
    const double* q = data_of(q_in, n, "q");
    const double* qd = data_of(qd_in, n, "qd");
    Plant& p = open_loop();
    if (!u.is_none()) {
      const Array ua = u.cast<Array>();
      const double* uu = data_of(ua, actuated_.size(), "u");
      for (std::size_t j = 0; j < actuated_.size(); ++j) p.set_input(actuated_[j], uu[j]);
    }
    Array qdd(static_cast<py::ssize_t>(n)), lambda(static_cast<py::ssize_t>(coords().specified.size()));
    p.accelerations(t, q, qd, qdd.mutable_data(), lambda.mutable_data());
    return py::make_tuple(qdd, lambda);
  }

  /// closed_loop: the plant with the scene's controller acting, as `flexsim linearize --closed-loop`.
  py::dict linearize(const py::object& t_in, const py::object& q_in, const py::object& qd_in, bool hold_orbit,
                     bool closed_loop) {
    std::unique_ptr<Plant> closed;
    ClosedLoop loop;
    if (closed_loop) {
      if (!scene_.control) throw py::value_error("closed_loop needs a scene with a control section");
      const spatial::Model* sm = run_->spatial_model();
      const StateForm form = state_ == "absolute" ? StateForm::Absolute : StateForm::Encke;
      closed = sm ? std::make_unique<Plant>(*sm, form) : std::make_unique<Plant>(run_->model(), form);
      for (int c : actuated_) closed->set_input(c, plant().input(c));
      loop = close_loop(*closed, *scene_.control);
    }
    Plant& p = closed ? *closed : open_loop();
    double t = 0;
    std::vector<double> y = p.initial_state();
    if (!t_in.is_none()) t = t_in.cast<double>();
    if (!q_in.is_none() || !qd_in.is_none()) {
      if (q_in.is_none() || qd_in.is_none()) throw py::value_error("give both q and qd, or neither");
      const std::size_t n = static_cast<std::size_t>(coords().n);
      const Array qa = q_in.cast<Array>(), qda = qd_in.cast<Array>();
      y = p.state_of(t, data_of(qa, n, "q"), data_of(qda, n, "qd"));
    }
    const LinearModel lm = flexsim::linearize(p, t, y, hold_orbit);
    py::dict d;
    d["t"] = lm.t;
    d["A"] = to_array(lm.A);
    d["B"] = to_array(lm.B);
    d["C"] = to_array(lm.C);
    d["D"] = to_array(lm.D);
    d["x0"] = to_array(lm.x0);
    d["f0"] = to_array(lm.f0);
    d["z0"] = to_array(lm.z0);
    d["states"] = lm.states;
    d["inputs"] = lm.inputs;
    d["outputs"] = lm.outputs;
    return d;
  }

  /// The oscillatory modes (natural_modes): (omega, [(coordinate, share), ...]) by ascending omega.
  py::list modes() {
    py::list l;
    for (const NaturalMode& m : natural_modes(open_loop())) l.append(py::make_tuple(m.omega, m.dominant));
    return l;
  }

  /// Every root about the initial state and whether it is an equilibrium (mode_report), as the
  /// dict of `flexsim modes --json` (its keys, a NaN as None where the JSON has null; test_linearize
  /// and test_spatial compare the two).
  py::dict mode_report() {
    constexpr double kTwoPi = 6.283185307179586477;
    const ModeReport rep = flexsim::mode_report(open_loop());
    const auto number = [](double v) { return std::isnan(v) ? py::object(py::none()) : py::object(py::float_(v)); };
    py::list roots;
    for (const NaturalMode& m : rep.modes) {
      py::list dominant;
      for (const auto& [coord, share] : m.dominant) {
        py::dict d;
        d["coordinate"] = coord, d["role"] = coordinate_role(coords(), coord), d["share"] = share;
        dominant.append(d);
      }
      py::dict r;
      r["root"] = m.oscillatory ? "pair" : m.omega_n > rep.zero ? "real" : "zero";
      r["omega_rad_s"] = m.omega;
      r["frequency_hz"] = m.omega / kTwoPi;
      r["period_s"] = number(m.oscillatory ? kTwoPi / m.omega : NAN);
      r["real_part_1_s"] = m.sigma;
      r["magnitude_rad_s"] = m.omega_n;
      r["damping_ratio"] = number(m.zeta);
      r["unstable"] = m.unstable;
      r["label"] = mode_label(m, coords(), scene_.system);
      r["dominant"] = dominant;
      roots.append(r);
    }
    py::dict d;
    d["scene_name"] = scene_.system.name;
    d["equilibrium"] = rep.equilibrium;
    d["equilibrium_residual"] = rep.residual;
    d["residual_coordinate"] = rep.residual_coordinate;
    d["zero_rad_s"] = rep.zero;
    d["modes"] = roots;
    return d;
  }

 private:
  const std::vector<int>& actuated() const { return actuated_; }
  int actuated_index(const std::string& name) const {
    const int c = coords().find(name);
    if (c < 0 || coords().coords[c].mode != CoordMode::Actuated) {
      std::string known;
      for (const std::string& s : inputs()) known += (known.empty() ? "" : ", ") + s;
      throw py::key_error("no actuated coordinate " + name + " (inputs: " + (known.empty() ? "none" : known) + ")");
    }
    return c;
  }

  Scene scene_;
  Settings settings_;   // the caller's, over a continued state's (set_state)
  std::string state_;
  std::unique_ptr<Simulation> run_;
  std::unique_ptr<Plant> open_loop_;
  bool inputs_changed_ = false;
  std::vector<int> actuated_;   // indices in q of the actuated coordinates (the inputs)
};

/// RunFolder(dir, columns, force), its refusal a flexsim.FolderError whose remedy is Python's:
/// the folder rule's reason is the command line's, its remedy (after "): ") names its flags.
RunFolder open_folder(const std::string& dir, const std::vector<std::string>& columns, bool force) {
  try {
    return RunFolder(dir, columns, force);
  } catch (const FolderError& e) {
    std::string why = e.what();
    const std::size_t remedy = why.find("): give --force");
    if (remedy != std::string::npos) {
      why = why.substr(0, remedy + 1) + ": save(..., force=True) replaces it, or save into another folder";
    }
    throw FolderException(why, dir);
  }
}

/// Writes DIR/timeseries.csv and DIR/run.json from a result's rows, and geometry.bin and
/// geometry.json from its frames (unless `layout` is empty), as `flexsim run` does (RunFolder: the
/// same writer and format, each file appearing only when complete).
void write_run(const std::string& dir, const std::vector<std::string>& columns, const Array& rows,
               const std::string& run_json, const std::string& layout,
               const py::array_t<float, py::array::c_style | py::array::forcecast>& geometry, const std::string& state,
               bool force) {
  if (rows.ndim() != 2 || static_cast<std::size_t>(rows.shape(1)) != columns.size()) {
    throw py::value_error("rows must be a (rows, columns) array");
  }
  const bool frames = !layout.empty();
  if (frames && (geometry.ndim() != 3 || geometry.shape(0) != rows.shape(0) ||
                 (geometry.shape(2) != 4 && geometry.shape(2) != 6))) {
    throw py::value_error("geometry must be a (rows, points, 4) array (a spatial run's: 6), a frame a row");
  }
  RunFolder folder = open_folder(dir, columns, force);
  if (frames) folder.begin_geometry(layout, static_cast<std::size_t>(geometry.shape(1) * geometry.shape(2)));
  std::vector<double> row(columns.size());
  for (py::ssize_t r = 0; r < rows.shape(0); ++r) {
    std::copy(rows.data(r, 0), rows.data(r, 0) + columns.size(), row.begin());
    folder.write_row(row);
    if (frames) folder.write_geometry(geometry.data(r, 0, 0), row[0]);
  }
  folder.finish(state, run_json);
}

}   // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "flexsim's C++ core (use the flexsim package, not this module)";
  m.attr("__version__") = FLEXSIM_VERSION;

  // a handle kept for the life of the process (no destructor running after the interpreter ends)
  static const py::handle scene_error = py::object(py::module_::import("flexsim.errors").attr("SceneError")).release();
  static const py::handle folder_error =
      py::object(py::module_::import("flexsim.errors").attr("FolderError")).release();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const SceneError& e) {
      py::object err = scene_error(e.what(), e.file, e.key, e.line, e.reason);
      PyErr_SetObject(scene_error.ptr(), err.ptr());
    } catch (const FolderException& e) {
      py::object err = folder_error(e.what(), e.dir);
      PyErr_SetObject(folder_error.ptr(), err.ptr());
    } catch (const FolderError& e) {   // a folder that cannot be written (RunFolder's rows, finish)
      py::object err = folder_error(e.what(), "");
      PyErr_SetObject(folder_error.ptr(), err.ptr());
    }
  });

  py::class_<Scene>(m, "Scene")
      .def_static("load", &load_scene, py::arg("path"))
      .def_static("parse", &parse_scene, py::arg("text"), py::arg("name") = "<string>")
      .def_readonly("path", &Scene::path)
      .def_readonly("text", &Scene::text)
      .def_property_readonly("name", [](const Scene& s) { return s.system.name; })
      .def_property_readonly("t_end", [](const Scene& s) { return s.simulation.t_end; })
      .def_property_readonly("output_dt", [](const Scene& s) { return s.simulation.output_dt; })
      .def("tree", [](const Scene& s) { return to_python(YAML::Load(s.text)); })
      .def("yaml", [](const Scene& s) { return block_yaml(s.text); })
      .def("set_key_paths", [](const Scene& s, const std::vector<std::pair<std::string, std::optional<std::string>>>& c,
                               const std::string& name) { return set_key_paths(s.text, name, c); });

  py::class_<Settings>(m, "Settings")
      .def(py::init<>())
      .def_readwrite("integrator", &Settings::integrator)
      .def_readwrite("rtol", &Settings::rtol)
      .def_readwrite("t_end", &Settings::t_end)
      .def_readwrite("output_dt", &Settings::output_dt)
      .def_readwrite("state", &Settings::state)
      .def_readwrite("geometry", &Settings::geometry);

  py::class_<PySimulation>(m, "Simulation")
      .def(py::init<const Scene&, const Settings&>())
      .def("reset", &PySimulation::reset)
      .def_property_readonly("t", &PySimulation::t)
      .def_property_readonly("t_end", &PySimulation::t_end)
      .def_property_readonly("output_dt", &PySimulation::output_dt)
      .def_property_readonly("status", &PySimulation::status)
      .def_property_readonly("failure", &PySimulation::failure)
      .def_property_readonly("last_step", &PySimulation::last_step)
      .def_property_readonly("failure_t", &PySimulation::failure_t)
      .def("state_text", &PySimulation::state_text)
      .def("set_state", &PySimulation::set_state, py::arg("text"), py::arg("name") = "<state>")
      .def("warnings", &PySimulation::warnings)
      .def("columns", &PySimulation::columns)
      .def("coordinates", &PySimulation::coordinates)
      .def("inputs", &PySimulation::inputs)
      .def("state", &PySimulation::state)
      .def("input", &PySimulation::input)
      .def("set_input", &PySimulation::set_input)
      .def("advance", &PySimulation::advance, py::arg("t"), py::arg("wall_limit") = 0.0)
      .def("rows", &PySimulation::rows)
      .def("geometry", &PySimulation::geometry)
      .def("geometry_layout", &PySimulation::geometry_layout)
      .def("run_json", &PySimulation::run_json)
      .def("accel", &PySimulation::accel)
      .def("linearize", &PySimulation::linearize)
      .def("modes", &PySimulation::modes)
      .def("mode_report", &PySimulation::mode_report);

  // the fixed-step rule (integrator.hpp): whether a method's setting is its step, not rtol
  m.def("fixed_step_method", py::overload_cast<const std::string&>(&fixed_step_method), py::arg("integrator"));
  // the unit of an output column (output_rows.hpp), the viewer's and Python's one rule
  m.def("column_unit", &column_unit, py::arg("column"));
  m.def("write_run", &write_run);
  // the user-facing integrator names (integrator.hpp: kMethodNames), for the docstrings and messages
  m.def("integrator_names", &user_facing_methods);
  m.def("load_yaml", &load_yaml, py::arg("text"), py::arg("name") = "<string>");
  // the one check that a folder's geometry is of the run beside it (run.hpp: read_run_files)
  m.def(
      "check_run_files", [](const std::string& dir) { read_run_files(dir); }, py::arg("dir"));
}
