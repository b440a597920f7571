// A run's folder (the folder rule, whole CSV rows, checkpoints) and the state file state.txt:
// the lifecycle of run.hpp on disk.
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include "flexsim/run.hpp"

namespace flexsim {

namespace fs = std::filesystem;

// ---- state.txt --------------------------------------------------------------------------------

namespace {
constexpr const char* kStateMagic = "flexsim-state 1";

std::string num(double v) {   // %.17g reads back bit for bit; nan and inf as strtod reads them
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

/// The whole file p into text; false if it cannot be opened or read.
bool read_text(const fs::path& p, std::string& text) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return false;
  std::ostringstream s;
  s << in.rdbuf();
  text = s.str();
  return !in.bad();
}

/// The whole file p, or a FolderError naming it, the system's reason and the remedy.
std::string read_file(const fs::path& p, const std::string& remedy) {
  std::string text;
  if (!read_text(p, text)) throw FolderError(p.string() + ": cannot read (" + std::strerror(errno) + ")" + remedy);
  return text;
}
}  // namespace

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
}  // namespace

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
  for (const Coordinate& c : m.coords) {
    d.add(c.name), d.add(static_cast<long>(c.mode)), d.add(c.initial), d.add(c.rate), d.add(c.force);
    d.add(c.profile);
  }
  if (control) {
    d.add(control->settling_time);
    for (const ControlTarget& t : control->targets) {
      d.add(t.coordinate), d.add(t.settling_time), d.add(t.kp), d.add(t.kv), d.add(t.u_max);
      d.add(t.desired.initial), d.add(t.desired.rate);
      for (const Ramp& r : t.desired.ramps) d.add(r.t0), d.add(r.duration), d.add(r.delta);
    }
  }
  return d.hex();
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

std::string state_text(const RunState& s) {
  std::ostringstream o;
  o << kStateMagic << "\n";
  o << "# the state of a flexsim run, to continue it: flexsim run SCENE --from DIR (docs/outputs.md)\n";
  o << "scene_name " << s.scene_name << "\n";
  o << "system_digest " << s.system_digest << "\n";
  o << "state_form " << s.state_form << "\n";
  o << "integrator " << s.integrator << "\n";
  o << "rtol " << num(s.rtol) << "\natol_factor " << num(s.atol_factor) << "\nmax_step " << num(s.max_step) << "\n";
  o << "max_local_error " << num(s.max_local_error) << "\n";
  o << "output_dt " << num(s.output_dt) << "\nt_end " << num(s.t_end) << "\n";
  o << "t " << num(s.t) << "\nrows " << s.rows << "\nt_reached " << num(s.t_reached) << "\n";
  const OutputRows::EnergyRecord& e = s.energy;
  o << "E0 " << num(e.E0) << "\nE0_rel " << num(e.E0_rel) << "\nmax_abs_W " << num(e.max_abs_W) << "\nmax_abs_dE "
    << num(e.max_abs_dE) << "\n";
  o << "max_abs_energy_var_pct " << num(e.max_abs_var_pct) << "\nmax_abs_energy_residual " << num(e.max_abs_residual)
    << "\n";
  const IntegratorStats& st = s.stats;
  o << "steps " << st.steps << "\nrhs_evaluations " << st.rhs_evals << "\njacobian_evaluations " << st.jac_evals
    << "\nlinear_iterations " << st.lin_iters << "\nerror_test_failures " << st.err_test_fails
    << "\nnonlinear_failures " << st.nonlin_fails << "\nwall_time_s " << num(s.wall_time_s) << "\n";
  if (st.local_error_in >= 0) {
    o << "local_error " << num(st.local_error) << " " << num(st.local_error_t) << " " << st.local_error_in << "\n";
  }
  for (std::size_t j = 0; j < s.saturated_rows.size(); ++j) {
    o << "saturation " << s.saturated_rows[j] << " " << num(s.first_saturation_t[j]) << "\n";
  }
  for (const std::string& v : s.validity) o << "validity " << v << "\n";
  for (std::size_t i = 0; i < s.y.size(); ++i) o << "y " << s.names[i] << " " << num(s.y[i]) << "\n";
  return o.str();
}

RunState parse_state(const std::string& text, const std::string& path) {
  RunState s;
  std::istringstream in(text);
  std::string line;
  int n = 0;
  const auto fail = [&](const std::string& why) {
    throw std::invalid_argument(path + ":" + std::to_string(n) + ": " + why);
  };
  const auto to_double = [&](const std::string& v) {
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0') fail("not a number: '" + v + "'");
    return x;
  };
  const auto to_long = [&](const std::string& v) {
    char* end = nullptr;
    const long x = std::strtol(v.c_str(), &end, 10);
    if (v.empty() || *end != '\0') fail("not an integer: '" + v + "'");
    return x;
  };
  bool magic = false, have_t = false;
  while (std::getline(in, line)) {
    ++n;
    if (n == 1) {
      if (line != kStateMagic) fail("not a flexsim state file (first line '" + std::string(kStateMagic) + "')");
      magic = true;
      continue;
    }
    if (line.empty() || line[0] == '#') continue;
    const std::size_t sp = line.find(' ');
    const std::string key = line.substr(0, sp), value = sp == std::string::npos ? "" : line.substr(sp + 1);
    OutputRows::EnergyRecord& e = s.energy;
    IntegratorStats& st = s.stats;
    if (key == "scene_name") s.scene_name = value;
    else if (key == "system_digest") s.system_digest = value;
    else if (key == "state_form") s.state_form = value;
    else if (key == "integrator") s.integrator = value;
    else if (key == "rtol") s.rtol = to_double(value);
    else if (key == "atol_factor") s.atol_factor = to_double(value);
    else if (key == "max_step") s.max_step = to_double(value);
    else if (key == "max_local_error") s.max_local_error = to_double(value);
    else if (key == "output_dt") s.output_dt = to_double(value);
    else if (key == "t_end") s.t_end = to_double(value);
    else if (key == "t") s.t = to_double(value), have_t = true;
    else if (key == "rows") s.rows = to_long(value);
    else if (key == "t_reached") s.t_reached = to_double(value);
    else if (key == "E0") e.E0 = to_double(value), e.have_E0 = true;
    else if (key == "E0_rel") e.E0_rel = to_double(value);
    else if (key == "max_abs_W") e.max_abs_W = to_double(value);
    else if (key == "max_abs_dE") e.max_abs_dE = to_double(value);
    else if (key == "max_abs_energy_var_pct") e.max_abs_var_pct = to_double(value);
    else if (key == "max_abs_energy_residual") e.max_abs_residual = to_double(value);
    else if (key == "steps") st.steps = to_long(value);
    else if (key == "rhs_evaluations") st.rhs_evals = to_long(value);
    else if (key == "jacobian_evaluations") st.jac_evals = to_long(value);
    else if (key == "linear_iterations") st.lin_iters = to_long(value);
    else if (key == "error_test_failures") st.err_test_fails = to_long(value);
    else if (key == "nonlinear_failures") st.nonlin_fails = to_long(value);
    else if (key == "wall_time_s") s.wall_time_s = to_double(value);
    else if (key == "validity") s.validity.push_back(value);
    else if (key == "local_error") {
      std::istringstream v(value);
      std::string e, t, i;
      if (!(v >> e >> t >> i)) fail("local_error needs three values");
      st.local_error = to_double(e), st.local_error_t = to_double(t), st.local_error_in = static_cast<int>(to_long(i));
    }
    else if (key == "saturation" || key == "y") {
      const std::size_t sp2 = value.rfind(' ');
      if (sp2 == std::string::npos) fail(key + " needs two values");
      const std::string a = value.substr(0, sp2);
      const double b = to_double(value.substr(sp2 + 1));
      if (key == "y") {
        s.names.push_back(a);
        s.y.push_back(b);
      } else {
        s.saturated_rows.push_back(to_long(a));
        s.first_saturation_t.push_back(b);
      }
    } else {
      fail("unknown key '" + key + "'");
    }
  }
  if (!magic) fail("empty: not a flexsim state file");
  if (!have_t || s.y.empty() || s.state_form.empty()) fail("incomplete: no t, state_form or y");
  return s;
}

// ---- the run folder ---------------------------------------------------------------------------

namespace {
const char* const kRunFiles[] = {"run.json", "timeseries.csv", "state.txt", "geometry.json", "geometry.bin"};
const char* const kRunFigures[] = {".png", ".gif", ".mp4"};   // tools/plot.py's figures, flexsim animate's animations
const char* const kViewPage = "view.html";

/// Deletes DIR/NAME and DIR/NAME.partial if they are there.
void remove_output(const std::string& dir, const std::string& name) {
  std::error_code ec;
  for (const std::string& n : {name, name + ".partial"}) {
    const fs::path p = fs::path(dir) / n;
    if (fs::exists(fs::symlink_status(p, ec)) && !fs::remove(p, ec) && ec) {
      throw FolderError("output folder " + dir + ": cannot delete " + p.string() + ": " + ec.message());
    }
  }
}

std::string path_in(const std::string& dir, const std::string& name) { return (fs::path(dir) / name).string(); }

/// The folder rule (run.hpp): DIR made if need be; another run's files refused, or deleted by force.
void prepare_folder(const std::string& dir, bool force, bool continuing_here) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    throw FolderError("output folder " + dir + ": exists and is not a folder");
  }
  fs::create_directories(dir, ec);
  if (ec) throw FolderError("output folder " + dir + ": cannot be made: " + ec.message());
  if (continuing_here) return;
  // a run leaves run.json from its start on (a killed one: "running"); a .partial file alone
  // is an unfinished write that recorded nothing, and is overwritten
  std::vector<fs::path> found, partial;
  for (const char* name : kRunFiles) {
    if (fs::exists(fs::path(dir) / name, ec)) found.push_back(fs::path(dir) / name);
    if (fs::exists(fs::symlink_status(fs::path(dir) / (std::string(name) + ".partial"), ec))) {
      partial.push_back(fs::path(dir) / (std::string(name) + ".partial"));
    }
  }
  if (found.empty()) return;
  if (!force) {
    throw FolderError("output folder " + dir + " holds another run (" + found.front().filename().string() +
                      "): give --force to replace it, another folder, or --from " + dir + " to continue it");
  }
  found.insert(found.end(), partial.begin(), partial.end());
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const fs::path ext = e.path().extension();   // figures and animations of the old run
    for (const char* figure : kRunFigures) {
      if (ext == figure) found.push_back(e.path());
    }
  }
  for (const fs::path& p : found) {
    if (!fs::remove(p, ec) && ec) throw FolderError("output folder " + dir + ": cannot delete " + p.string() + ": " + ec.message());
  }
}

/// Appends n bytes to f with one write; on a failure f is cut back to its `*written` bytes, its
/// whole rows or frames, and the reason is returned ("" when written).
std::string append_whole(std::FILE* f, const std::string& path, const char* data, std::size_t n, long* written) {
  if (std::fwrite(data, 1, n, f) == n) {
    *written += static_cast<long>(n);
    return "";
  }
  const std::string why = "cannot write " + path + ": " + std::strerror(errno);
  if (ftruncate(fileno(f), *written) != 0) return why + " (nor cut it back to its whole rows: " + std::strerror(errno) + ")";
  return why;
}

bool same_folder(const std::string& a, const std::string& b) {
  std::error_code ec;
  return fs::exists(a, ec) && fs::exists(b, ec) && fs::equivalent(a, b, ec);
}
}  // namespace

std::string force_deletes() {
  std::string s;
  for (const char* name : kRunFiles) s += (s.empty() ? "" : ", ") + std::string(name);
  std::string figures;
  for (const char* ext : kRunFigures) figures += (figures.empty() ? "*" : ", *") + std::string(ext);
  return s + " (and their .partial files), " + kViewPage + " and " + figures;
}

RunFolder::RunFolder(const std::string& dir, const std::vector<std::string>& columns, bool force,
                     const PreviousRun* previous)
    : dir_(dir), json_path_(path_in(dir, "run.json")), state_path_(path_in(dir, "state.txt")) {
  std::string header;
  for (std::size_t i = 0; i < columns.size(); ++i) header += (i ? "," : "") + columns[i];
  if (previous && previous->header != header) {
    throw FolderError(path_in(previous->dir, "timeseries.csv") + ": its columns are not this run's: continue with its " +
                      "output settings (--full, the scene's output.full), or is it another scene?");
  }
  prepare_folder(dir, force, previous && same_folder(previous->dir, dir));
  if (previous) previous_dir_ = previous->dir, previous_rows_ = previous->state.rows;
  remove_output(dir, kViewPage);   // a page of the folder's earlier rows (flexsim view DIR draws it again)
  try {
    csv_ = std::make_unique<AtomicFile>(path_in(dir, "timeseries.csv"));
  } catch (const std::runtime_error& e) {
    throw FolderError("output folder " + dir + ": " + e.what());
  }
  std::setvbuf(csv_->get(), nullptr, _IONBF, 0);   // flush_rows() writes whole rows with one write()
  // the sign that this run is being written (run_being_written()): a shared lock on the rows'
  // .partial file, taken before run.json is, and let go when it closes, however the process ends
  flock(fileno(csv_->get()), LOCK_SH);
  buffer_ = header + "\n";
  if (previous) {
    for (const std::string& r : previous->rows) buffer_ += r + "\n";
  }
  flush_rows();
}

void RunFolder::write_row(const std::vector<double>& row) {
  char buf[32];
  for (std::size_t i = 0; i < row.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%s%.15g", i ? "," : "", row[i]);
    buffer_ += buf;
  }
  buffer_ += '\n';
  // every 64 KiB, and at least every second for a reader watching the run (flexsim view)
  if (buffer_.size() >= (1 << 16) || std::chrono::steady_clock::now() - flushed_ >= std::chrono::seconds(1)) flush_rows();
}

void RunFolder::flush_rows() {
  flushed_ = std::chrono::steady_clock::now();
  if (!write_error_.empty()) throw FolderError(write_error_);   // nothing more after a failed write
  if (geo_ && !geo_buffer_.empty()) {   // whole frames, with one write
    const std::string why = append_whole(geo_->get(), path_in(dir_, "geometry.bin.partial"), geo_buffer_.data(),
                                         geo_buffer_.size(), &geo_bytes_);
    if (!why.empty()) broken(why);
    geo_buffer_.clear();
  }
  if (buffer_.empty()) return;
  const std::string why =
      append_whole(csv_->get(), path_in(dir_, "timeseries.csv.partial"), buffer_.data(), buffer_.size(), &csv_bytes_);
  if (!why.empty()) broken(why);
  buffer_.clear();
}

void RunFolder::broken(const std::string& why) {
  write_error_ = why;
  throw FolderError(why);
}

// ---- geometry.bin and geometry.json -------------------------------------------------------------

std::string geometry_layout(const Simulation& run) {
  const OutputRows& rows = run.output_rows();
  const std::vector<Member>& members = rows.members();
  if (members.empty()) return "";
  const int points = geometry_points(members);
  std::ostringstream h;
  h << "{\n  \"format\": \"flexsim-geometry 1\",\n";
  h << "  \"scene_name\": " << json_string(run.model().desc.name) << ",\n";
  h << "  \"system_digest\": " << json_string(run.run_state().system_digest) << ",\n";
  h << "  \"environment\": " << json_string(run.model().env == EnvType::Orbit ? "orbit" : "ground") << ",\n";
  h << "  \"frame\": " << json_string(frame_name(rows.settings().frame)) << ",\n";
  h << "  \"origin\": \"D_1, the platform's frame origin (the ground point on a ground scene)\",\n";
  h << "  \"units\": \"m\",\n  \"dtype\": \"float32 little-endian\",\n";
  h << "  \"values_per_point\": [\"x0\", \"y0\", \"dx\", \"dy\"],\n";
  h << "  \"beam_points\": " << rows.settings().geometry_points << ",\n";
  h << "  \"points\": " << points << ",\n  \"frame_bytes\": " << 16 * points << ",\n";
  h << "  \"output_dt\": " << json_number(run.settings().output_dt) << ",\n";
  h << "  \"members\": [";
  int offset = 0;
  for (std::size_t i = 0; i < members.size(); ++i) {
    const Member& mb = members[i];
    h << (i ? "," : "") << "\n    {\"name\": " << json_string(mb.name) << ", \"kind\": " << json_string(member_kind_name(mb.kind))
      << ", \"unit\": " << (mb.unit + 1) << ", \"offset\": " << offset << ", \"points\": " << mb.points << "}";
    offset += mb.points;
  }
  h << "\n  ],\n";
  return h.str();
}

namespace {
std::string previous_geometry_path(const std::string& dir) {
  const std::string bin = path_in(dir, "geometry.bin.partial");
  return fs::exists(bin) ? bin : path_in(dir, "geometry.bin");
}
}  // namespace

namespace {
/// check_geometry_continues for a geometry of `layout` and `points`
std::string check_layout_continues(const std::string& layout, int points, const PreviousRun& previous) {
  const std::string head_path = path_in(previous.dir, "geometry.json");
  std::string old;
  if (!read_text(head_path, old) || old.compare(0, layout.size(), layout) != 0) {
    throw FolderError(head_path + ": missing or of another layout (members, frame, points): the earlier frames "
                      "cannot be continued; continue with the run's --geometry-points and --frame, or 0 for none");
  }
  const std::string bin = previous_geometry_path(previous.dir);
  std::error_code ec;
  const auto size = fs::file_size(bin, ec);
  const std::size_t need = static_cast<std::size_t>(previous.state.rows) * 16 * points;
  if (ec || size < need) {
    throw FolderError(bin + ": fewer than the " + std::to_string(previous.state.rows) + " frames of the state");
  }
  return old;
}
}  // namespace

std::string check_geometry_continues(const Simulation& run, const PreviousRun& previous) {
  if (run.output_rows().members().empty()) return "";
  return check_layout_continues(geometry_layout(run), geometry_points(run.output_rows().members()), previous);
}

void RunFolder::begin_geometry(const std::string& layout, int points) {
  geo_head_ = layout;
  geo_frame_floats_ = static_cast<std::size_t>(4 * points);
  geo_times_.clear();
  if (!previous_dir_.empty()) {
    // a continued run: the earlier frames first, from a geometry of the same layout
    PreviousRun p;
    p.dir = previous_dir_;
    p.state.rows = previous_rows_;
    const std::string old = check_layout_continues(layout, points, p);
    const std::string head_path = path_in(previous_dir_, "geometry.json");
    const std::string bin = previous_geometry_path(previous_dir_);
    std::ifstream in(bin, std::ios::binary);
    std::vector<char> frames(static_cast<std::size_t>(previous_rows_) * 16 * points);
    if (!in.read(frames.data(), static_cast<std::streamsize>(frames.size()))) {
      throw FolderError(bin + ": fewer than the " + std::to_string(previous_rows_) + " frames of the state");
    }
    in.close();
    geo_buffer_ = std::move(frames);
    // the earlier frames' times are the earlier rows' (t_k = k output_dt up to the state)
    const std::size_t at = old.find("\"times\": [");
    if (at == std::string::npos) throw FolderError(head_path + ": no times");
    std::istringstream ts(old.substr(at + 10));
    for (long k = 0; k < previous_rows_; ++k) {
      double t = 0;
      char sep = 0;
      if (!(ts >> t)) throw FolderError(head_path + ": fewer times than the state's rows");
      geo_times_.push_back(t);
      ts >> sep;
    }
  }
  // opened after the earlier frames are read: a run continued in its own folder replaces its own .partial
  try {
    geo_ = std::make_unique<AtomicFile>(path_in(dir_, "geometry.bin"));
  } catch (const std::runtime_error& e) {
    throw FolderError("output folder " + dir_ + ": " + e.what());
  }
  std::setvbuf(geo_->get(), nullptr, _IONBF, 0);
  write_geometry_header();
}

void RunFolder::write_geometry(const float* frame, double t) {
  const char* p = reinterpret_cast<const char*>(frame);   // float32 little-endian on this machine
  geo_buffer_.insert(geo_buffer_.end(), p, p + geo_frame_floats_ * sizeof(float));
  geo_times_.push_back(t);
  if (geo_buffer_.size() >= (1 << 20)) flush_rows();
}

void RunFolder::write_geometry_header() {
  std::string j = geo_head_ + "  \"frames\": " + std::to_string(geo_times_.size()) + ",\n  \"times\": [";
  for (std::size_t k = 0; k < geo_times_.size(); ++k) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%s%.15g", k ? ", " : "", geo_times_[k]);
    j += buf;
  }
  j += "]\n}\n";
  write_file_atomic(path_in(dir_, "geometry.json"), j);
}

void RunFolder::checkpoint(const std::string& state, const std::string& run_json) {
  flush_rows();
  try {
    if (geo_) write_geometry_header();
    if (!state.empty()) write_file_atomic(state_path_, state);
    write_file_atomic(json_path_, run_json);
  } catch (const std::runtime_error& e) {
    broken(e.what());
  }
}

void RunFolder::finish(const std::string& state, const std::string& run_json) {
  if (!write_error_.empty()) {
    // a write failed: the files stay as a killed run's (whole rows and frames in the .partial
    // files, state.txt of the last checkpoint, which they hold, for --from), run.json says why
    try {
      write_file_atomic(json_path_, run_json);
    } catch (const std::runtime_error& e) {
      throw FolderError(std::string(e.what()) + " (after " + write_error_ + ")");
    }
    return;
  }
  flush_rows();
  try {
    csv_->commit();
    if (geo_) geo_->commit();
  } catch (const std::runtime_error& e) {
    broken(e.what());
  }
  checkpoint(state, run_json);
}

void write_run_folder(const std::string& dir, const Simulation& run, const RunSource& source, bool force) {
  RunFolder folder(dir, run.columns(), force);
  const std::string layout = geometry_layout(run);
  const int points = geometry_points(run.output_rows().members());
  if (!layout.empty()) folder.begin_geometry(layout, points);
  for (std::size_t r = 0; r < run.rows().size(); ++r) {
    folder.write_row(run.rows()[r]);
    if (!layout.empty()) folder.write_geometry(run.kept_geometry().data() + r * 4 * points, run.rows()[r][0]);
  }
  folder.finish(state_text(run.run_state()), run.run_json(source));
}

RunStatus run_in_folder(Simulation& run, RunFolder& folder, const RunSource& source, double checkpoint_every,
                        const Simulation::RowCallback& on_row) {
  run.keep_rows(false);
  const bool geometry = !run.output_rows().members().empty();
  if (geometry) {
    folder.begin_geometry(geometry_layout(run), geometry_points(run.output_rows().members()));
  } else {   // a run continued in its own folder without geometry: the earlier run's would be stale
    remove_output(folder.dir(), "geometry.bin");
    remove_output(folder.dir(), "geometry.json");
  }
  run.on_row([&](const std::vector<double>& row) {   // a write that fails here fails the run (advance())
    folder.write_row(row);
    if (geometry) folder.write_geometry(run.output_rows().geometry().data(), row[0]);
    if (on_row) on_row(row);
  });
  const auto checkpoint = [&] { folder.checkpoint(state_text(run.run_state()), run.run_json(source)); };
  try {
    // the first row (none for a resumed run), then a "running" run.json and state
    if (run.advance(run.t()) == RunStatus::Running) checkpoint();
    const double every = checkpoint_every > 0 ? checkpoint_every : std::numeric_limits<double>::infinity();
    double next = (std::floor(run.t() / every) + 1) * every;
    while (run.status() == RunStatus::Running && run.advance(std::min(next, run.t_end())) == RunStatus::Running) {
      checkpoint();
      while (next <= run.t()) next += every;
    }
    folder.finish(state_text(run.run_state()), run.run_json(source));
  } catch (const std::exception& e) {   // a file that cannot be written ends the run, failed, and run.json says so
    if (run.status() != RunStatus::Failed) run.fail(e.what());
    folder.finish(state_text(run.run_state()), run.run_json(source));
  }
  return run.status();
}

PreviousRun read_previous_run(const std::string& dir) {
  PreviousRun p;
  p.dir = dir;
  const std::string state_path = path_in(dir, "state.txt");
  const std::string state_text = read_file(state_path, ": not a folder of a run to continue");
  try {
    p.state = parse_state(state_text, state_path);
  } catch (const std::invalid_argument& e) {
    throw FolderError(e.what());
  }
  // an unfinished run (killed) leaves its newer rows in the .partial file
  std::string csv = path_in(dir, "timeseries.csv.partial");
  if (!fs::exists(csv)) csv = path_in(dir, "timeseries.csv");
  std::ifstream in(csv);
  if (!in) throw FolderError(csv + ": cannot read (" + std::strerror(errno) + ")");
  std::getline(in, p.header);
  for (std::string line; static_cast<long>(p.rows.size()) < p.state.rows && std::getline(in, line);) {
    p.rows.push_back(line);
  }
  if (static_cast<long>(p.rows.size()) < p.state.rows) {
    throw FolderError(csv + ": " + std::to_string(p.rows.size()) + " rows, the state " + state_path + " follows " +
                      std::to_string(p.state.rows));
  }
  if (!p.rows.empty()) {   // the last row kept is the state's last output time (rows are "%.15g")
    const double t = std::strtod(p.rows.back().c_str(), nullptr);
    if (!(std::fabs(t - p.state.t_reached) <= 1e-12 * std::max(1.0, std::fabs(t)))) {
      throw FolderError(csv + ": row " + std::to_string(p.rows.size()) + " is at t = " + num(t) + " s, the state's at " +
                        num(p.state.t_reached) + " s: the files are of different runs");
    }
  }
  return p;
}


// ---- a run folder read back (flexsim view, flexsim animate) ---------------------------------------

namespace {
// the value of "key": in a JSON text written by flexsim (a number or a string), or "" if absent
std::string json_value(const std::string& text, const std::string& key) {
  const std::string k = "\"" + key + "\": ";
  const std::size_t at = text.find(k);
  if (at == std::string::npos) return "";
  std::size_t b = at + k.size();
  if (text[b] == '"') return text.substr(b + 1, text.find('"', b + 1) - b - 1);
  const std::size_t e = text.find_first_of(",\n}", b);
  return text.substr(b, e - b);
}

}  // namespace

namespace {
/// read_run_files; `retry`: once more if a run ends (renames its .partial files) while being read
RunFiles read_run_files(const std::string& dir, bool partial_ok, bool retry) {
  const fs::path d(dir);
  const std::string no_geometry = ": the run wrote no geometry (run it again with --geometry-points K >= 2)";
  const std::string run = read_file(d / "run.json", "");
  // a run still going or killed: run.json says "running", its rows and frames so far are in the
  // .partial files (or, in the moment between their renaming and run.json's, in the final ones)
  std::error_code ec;
  const bool partial = json_value(run, "status") == "running";
  if (partial && !partial_ok) {
    throw FolderError((d / "run.json").string() + ": status running: the run is still going or was killed, its frames " +
                      "are in geometry.bin.partial (flexsim view " + dir + " draws them so far; continue a killed run " +
                      "with flexsim run SCENE --from " + dir + ")");
  }
  const auto newest = [&](const char* name) {
    const fs::path p = d / (std::string(name) + ".partial");
    return partial && fs::exists(p, ec) ? p : d / name;
  };
  const fs::path gfile = newest("geometry.bin"), cfile = newest("timeseries.csv");
  // the header first: the frames it counts were written before it (RunFolder::checkpoint)
  const std::string head = read_file(d / "geometry.json", no_geometry);
  std::string bin, csv_text;
  if (!read_text(gfile, bin) || !read_text(cfile, csv_text)) {
    if (partial && retry) return read_run_files(dir, partial_ok, false);   // a .partial renamed meanwhile: the run has just ended
    bin = read_file(gfile, no_geometry), csv_text = read_file(cfile, "");   // the error, naming the file
  }
  if (partial) csv_text.erase(csv_text.rfind('\n') + 1);   // whole lines only (npos + 1 = 0: none)
  const long frames = std::atol(json_value(head, "frames").c_str());
  const long frame_bytes = std::atol(json_value(head, "frame_bytes").c_str());
  const std::string gpath = gfile.string(), hpath = (d / "geometry.json").string(), cpath = cfile.string();
  if (json_value(head, "format") != "flexsim-geometry 1" || frame_bytes <= 0) {
    throw FolderError(hpath + ": not a flexsim geometry header (format \"flexsim-geometry 1\")");
  }
  if (!partial && static_cast<long>(bin.size()) != frames * frame_bytes) {
    throw FolderError(gpath + ": " + std::to_string(bin.size()) + " bytes, its header " + hpath + " says " +
                    std::to_string(frames) + " frames of " + std::to_string(frame_bytes));
  }
  const std::string stale = ": the geometry is not of the run beside it (run it again, or with --force into a clean folder)";
  // one run's files: the same scene, the same system (state.txt's digest), the CSV's rows at the geometry's times
  if (json_value(head, "scene_name") != json_value(run, "scene_name")) {
    throw FolderError(hpath + ": scene " + json_value(head, "scene_name") + ", run.json's " + json_value(run, "scene_name") + stale);
  }
  if (fs::exists(d / "state.txt", ec)) {
    const std::string state = read_file(d / "state.txt", "");
    const std::size_t at = state.find("\nsystem_digest ");
    const std::string digest = at == std::string::npos ? "" : state.substr(at + 15, 16);
    if (digest != json_value(head, "system_digest")) {
      throw FolderError(hpath + ": system digest " + json_value(head, "system_digest") + ", state.txt's " + digest + stale);
    }
  }
  // the CSV, column-major float64
  std::istringstream cs(csv_text);
  std::string header, line;
  std::getline(cs, header);
  std::vector<std::string> columns;
  {
    std::stringstream hs(header);
    for (std::string c; std::getline(hs, c, ',');) columns.push_back(c);
  }
  std::vector<std::vector<double>> rows;
  while (std::getline(cs, line)) {
    if (line.empty()) continue;
    std::vector<double> r;
    std::stringstream ls(line);
    for (std::string v; std::getline(ls, v, ',');) {
      char* end = nullptr;
      r.push_back(std::strtod(v.c_str(), &end));
      if (v.empty() || *end != '\0') throw FolderError(cpath + ": not a number: '" + v + "'");
    }
    if (r.size() != columns.size()) throw FolderError(cpath + ": a row of " + std::to_string(r.size()) + " values, " + std::to_string(columns.size()) + " columns");
    rows.push_back(std::move(r));
  }
  // a partial run: as many whole frames as it has whole rows (either file may be ahead of the other)
  long shown = frames;
  if (partial) {
    shown = std::min(static_cast<long>(bin.size()) / frame_bytes, static_cast<long>(rows.size()));
    if (shown == 0) throw FolderError(gpath + ": no whole frame with its row yet (the run has just started?)");
    bin.resize(static_cast<std::size_t>(shown * frame_bytes));
    rows.resize(static_cast<std::size_t>(shown));
  } else if (static_cast<long>(rows.size()) != frames) {
    throw FolderError(hpath + ": " + std::to_string(frames) + " frames, " + cpath + " " + std::to_string(rows.size()) + " rows" + stale);
  }
  {   // the header's times, as far as they go (a partial run's header is of its last checkpoint)
    const std::size_t at = head.find("\"times\": [");
    std::istringstream ts(at == std::string::npos ? "" : head.substr(at + 10));
    for (long k = 0; k < std::min(frames, shown); ++k) {
      double t = NAN;
      char sep = 0;
      ts >> t >> sep;
      if (!(std::fabs(t - rows[k][0]) <= 1e-9 * std::max(1.0, std::fabs(t)))) {
        throw FolderError(hpath + ": frame " + std::to_string(k) + " at t = " + json_number(t) + " s, row " + std::to_string(k) + " of " + cpath + " at " + json_number(rows[k][0]) + " s" + stale);
      }
    }
  }
  RunFiles f;
  f.geometry_json = head;
  f.geometry_bin = std::move(bin);
  f.run_json = run;
  f.columns = std::move(columns);
  f.rows = std::move(rows);
  f.frames = shown;
  f.frame_bytes = frame_bytes;
  f.partial = partial;
  f.status = json_value(run, "status");
  f.t_end = std::strtod(json_value(run, "t_end").c_str(), nullptr);
  f.fixed_step = fixed_step_method(json_value(run, "integrator"));
  return f;
}
}  // namespace

RunFiles read_run_files(const std::string& dir, bool partial_ok) { return read_run_files(dir, partial_ok, true); }

bool run_being_written(const std::string& dir) {
  const int fd = ::open(path_in(dir, "timeseries.csv.partial").c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool held = flock(fd, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK;   // RunFolder's shared lock
  ::close(fd);   // and with it this test's lock, if it got one
  return held;
}

}  // namespace flexsim
