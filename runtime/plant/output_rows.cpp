#include "flexsim/output_rows.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <regex>
#include <utility>

#include "flexsim/kinematics.hpp"
#include "flexsim/spatial/dynamics.hpp"
#include "flexsim/spatial/geometry.hpp"

namespace flexsim {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kRad2Deg = 180 / kPi;
}   // namespace

const char* frame_name(GeometryFrame f) { return f == GeometryFrame::Inertial ? "inertial" : "lvlh"; }

bool frame_from_name(const std::string& name, GeometryFrame* f) {
  if (name == "lvlh")
    *f = GeometryFrame::Lvlh;
  else if (name == "inertial")
    *f = GeometryFrame::Inertial;
  else
    return false;
  return true;
}

std::string column_unit(const std::string& column) {
  // name patterns, the first that matches the whole name
  static const std::vector<std::pair<std::regex, std::string>> units = [] {
    std::vector<std::pair<std::regex, std::string>> u;
    for (const auto& [pattern, unit] :
         std::vector<std::pair<const char*, const char*>>{{"t", "s"},
                                                          {"orbits", "orbits"},
                                                          {"theta", "rad"},
                                                          {"(err_)?\\w+_deg(_\\d+)?", "deg"},
                                                          {"energy_var_pct", "%"},
                                                          {"energy|energy_residual", "J"},
                                                          {"r|s|x_e|y_e|z_e|err_s|platform_defl_(w_)?(plus|minus|base)|"
                                                           "(err_)?length_\\d+|tip_defl_(w_)?\\d+|joint_[xyz]_\\d+",
                                                           "m"},
                                                          {"H_[xyz]", "kg m^2/s"},
                                                          {"u_(pitch|roll|yaw|alpha_\\d+)", "N m"},
                                                          {"u_(s|length_\\d+)", "N"}}) {
      u.emplace_back(std::regex(pattern), unit);
    }
    return u;
  }();
  for (const auto& [pattern, unit] : units) {
    if (std::regex_match(column, pattern)) return unit;
  }
  return "";
}

OutputRows::OutputRows(const Model& m) : m_(&m), c_(m), ws0_(std::make_unique<Workspace>(m)) {
  const bool orbit = m.env == EnvType::Orbit;
  const bool units = m.n_units() > 0;
  names_ = {"t"};
  if (orbit) {
    for (const char* c : {"orbits", "r", "theta", "pitch_deg", "platform_defl_plus", "platform_defl_minus"}) {
      names_.push_back(c);
    }
    if (units) names_.push_back("platform_defl_base");
  }
  for (int k = 0; k < m.n_units(); ++k) {
    const std::string num = std::to_string(k + 1);
    names_.push_back("alpha_deg_" + num);
    if (!m.desc.units[k].joint.rigid) names_.push_back("beta_deg_" + num);
    names_.push_back("length_" + num);
    names_.push_back("tip_defl_" + num);
  }
  if (units) {
    names_.push_back("x_e");
    names_.push_back("y_e");
  }
  names_.push_back("energy");
  names_.push_back("energy_var_pct");
  names_.push_back("energy_residual");
  if (orbit && units) names_.push_back("s");
  for (int k = 0; k < m.n_units(); ++k) {
    names_.push_back("joint_x_" + std::to_string(k + 1));
    names_.push_back("joint_y_" + std::to_string(k + 1));
  }
}

OutputRows::OutputRows(const spatial::Model& m) : sm_(&m), c_(m) {
  const int n_units = static_cast<int>(m.desc.units.size());
  names_ = {"t"};
  if (m.free_root) names_.insert(names_.end(), {"pitch_deg", "roll_deg", "yaw_deg"});
  if (m.platform.kernel) {   // a flexible platform: v, then w, at +L/2, -L/2 and (with units) the base's s
    for (const char* family : {"platform_defl_", "platform_defl_w_"}) {
      for (const char* at : {"plus", "minus", "base"}) {
        if (n_units > 0 || at[0] != 'b') names_.push_back(std::string(family) + at);
      }
    }
  }
  for (int k = 0; k < n_units; ++k) {
    const std::string num = std::to_string(k + 1);
    names_.push_back("alpha_deg_" + num);
    if (m.beta(k) >= 0) names_.push_back("beta_deg_" + num);
    for (const char* c : {"length_", "tip_defl_", "tip_defl_w_", "twist_deg_"}) names_.push_back(c + num);
  }
  if (n_units > 0) names_.insert(names_.end(), {"x_e", "y_e", "z_e"});
  names_.insert(names_.end(), {"energy", "energy_var_pct", "energy_residual"});
  if (m.free_root && n_units > 0) names_.push_back("s");
  for (int k = 0; k < n_units; ++k) {
    for (const char* c : {"joint_x_", "joint_y_", "joint_z_"}) names_.push_back(c + std::to_string(k + 1));
  }
  names_.insert(names_.end(), {"H_x", "H_y", "H_z"});
}

void OutputRows::configure(const OutputSettings& settings) {
  // the full columns come last, after any extra ones: the columns before them are those of a run
  // without them (the error estimate's second run compares by index)
  if (settings.full && !settings_.full) {
    for (const Coordinate& c : c_.coords) names_.push_back("q_" + c.name);
    for (const Coordinate& c : c_.coords) names_.push_back("qd_" + c.name);
  } else if (!settings.full && settings_.full) {
    names_.resize(names_.size() - 2 * c_.n);
  }
  settings_ = settings;
  const bool orbit = m_ ? m_->env == EnvType::Orbit : sm_->orbit;
  if (!orbit) settings_.frame = GeometryFrame::Inertial;   // no local vertical
  members_.clear();
  geometry_.clear();
  if (settings_.geometry_points > 0) {
    members_ = m_ ? geometry_members(*m_, settings_.geometry_points)
                  : spatial::geometry_members(*sm_, settings_.geometry_points);
    const int n = geometry_points(members_), dims = geometry_dims();
    xy_.assign(dims * n, 0.0);
    xy0_.assign(dims * n, 0.0);
    geometry_.assign(2 * dims * n, 0.0f);
  }
}

namespace {
/// q0 = q with every modal coordinate (bending, axial, twist) zeroed: the rigid configuration the
/// geometry's deflections are measured from; false if there is none to zero.
bool rigid_configuration(const Coordinates& m, const std::vector<double>& q, std::vector<double>& q0) {
  q0 = q;
  bool modal = false;
  for (std::size_t i = 0; i < m.coords.size(); ++i) {
    const CoordKind k = m.coords[i].kind;
    if (k == CoordKind::Delta || k == CoordKind::Eps || k == CoordKind::Twist) {
      q0[i] = 0;
      modal = true;
    }
  }
  return modal;
}
}   // namespace

void OutputRows::sample_planar(Plant& plant) {
  // the workspace holds the kinematics of (t, y) (plant.energy); the rigid configuration is
  // the same outward pass with the modal coordinates zeroed
  Workspace& ws = plant.workspace();
  sample_geometry(*m_, ws, members_, xy_.data());
  rigid_configuration(*m_, plant.q(), q0_);
  kinematics(*m_, *ws0_, q0_.data(), plant.qd().data());
  sample_geometry(*m_, *ws0_, members_, xy0_.data());
}

void OutputRows::sample_spatial(const std::vector<double>& q) {
  spatial::sample_geometry(*sm_, members_, q.data(), xy_.data());
  // the rigid configuration: the modal coordinates zeroed; a chain of rigid units has none, so
  // its deflection is exactly 0
  if (rigid_configuration(*sm_, q, q0_))
    spatial::sample_geometry(*sm_, members_, q0_.data(), xy0_.data());
  else
    xy0_ = xy_;
}

void OutputRows::sample(Plant& plant) {
  if (sm_)
    sample_spatial(plant.q());
  else
    sample_planar(plant);
  // local vertical frame: the inertial axes turned by -theta about the orbit normal (x along D_1, y along the orbit)
  double c = 1, s = 0;
  if (settings_.frame == GeometryFrame::Lvlh) c = std::cos(plant.q()[1]), s = -std::sin(plant.q()[1]);
  const std::size_t dims = geometry_dims();
  for (std::size_t p = 0; p < xy_.size() / dims; ++p) {   // (x0, y0, [z0,] dx, dy, [dz])
    const double* a = &xy0_[dims * p];
    const double* b = &xy_[dims * p];
    float* g = &geometry_[2 * dims * p];
    const double dx = b[0] - a[0], dy = b[1] - a[1];
    g[0] = static_cast<float>(c * a[0] - s * a[1]);
    g[1] = static_cast<float>(s * a[0] + c * a[1]);
    g[dims] = static_cast<float>(c * dx - s * dy);
    g[dims + 1] = static_cast<float>(s * dx + c * dy);
    if (dims == 3) g[2] = static_cast<float>(a[2]), g[5] = static_cast<float>(b[2] - a[2]);
  }
}

void OutputRows::add_columns(const std::vector<std::string>& names) {
  names_.insert(names_.end() - (settings_.full ? 2 * c_.n : 0), names.begin(), names.end());
  n_extra_ += static_cast<int>(names.size());
}

namespace {

/// orbits, r, theta, pitch_deg, platform_defl_plus, _minus (the platform's attachment blocks
/// evaluated at +L/2 and -L/2) and _base (at x = s)
void orbit_columns(const Model& m, const Workspace& ws, const std::vector<double>& q, double t,
                   std::vector<double>& v) {
  const Body& p = m.bodies[0];
  const BodyWork& pw = ws.bodies[0];
  v.push_back(t * m.n0 / (2 * kPi));
  v.push_back(q[0]);
  v.push_back(q[1]);
  v.push_back((q[2] - q[1]) * kRad2Deg);
  generated::Attachment a{};
  const double zero3[3] = {0, 0, 0};
  for (double x : {0.5, -0.5}) {
    const double jq[3] = {x * p.params.slewing.L, 0, 0};
    p.attach->attach(p.params, pw.qt.data() + 2, pw.cs, pw.qtd.data() + 2, jq, zero3, &a);
    v.push_back(a.ploc[1]);
  }
  if (m.n_units() > 0) v.push_back(ws.bodies[1].ploc[1]);
}

/// alpha_deg_k, beta_deg_k (a flexible joint), length_k, tip_defl_k of every unit
void unit_columns(const Model& m, const Workspace& ws, const std::vector<double>& q, std::vector<double>& v) {
  for (int k = 0; k < m.n_units(); ++k) {
    const int i = m.unit_body(k);
    const Body& b = m.bodies[i];
    const BodyWork& w = ws.bodies[i];
    v.push_back(q[b.offset + 2] * kRad2Deg);
    if (b.psi_local == 3) v.push_back((w.qt[3] - w.qt[2]) * kRad2Deg);
    v.push_back(b.kernel->telescopic ? w.qt[b.n - 1] : b.params.slewing.L);
    double tip = 0;
    for (int j = 0; j < b.kernel->s; ++j) tip += w.qt[b.psi_local + 1 + j];   // phi_j(1) = 1
    v.push_back(tip);
  }
}

/// F_1, the platform frame: its angle's cos and sin are the kinematics' (identity on the ground)
std::pair<double, double> platform_cos_sin(const Model& m, const Workspace& ws) {
  const bool orbit = m.env == EnvType::Orbit;
  return {orbit ? ws.bodies[0].cs[0] : 1.0, orbit ? ws.bodies[0].cs[1] : 0.0};
}

/// x_e, y_e: the last unit's tip, relative to D_1 and in F_1
void end_effector_columns(const Model& m, const Workspace& ws, std::vector<double>& v) {
  const Body& b = m.bodies.back();
  const BodyWork& w = ws.bodies.back();
  generated::Attachment a{};
  const double zero3[3] = {0, 0, 0};
  b.attach->attach(b.params, w.qt.data() + 2, w.cs, w.qtd.data() + 2, zero3, zero3, &a);
  if (b.stiffening) b.stiffening->attach(b.params, w.qt.data() + 2, w.cs, w.qtd.data() + 2, zero3, zero3, &a);
  const double dx = w.D_rel[0] + a.g[0], dy = w.D_rel[1] + a.g[1];
  const auto [c, s] = platform_cos_sin(m, ws);
  v.push_back(c * dx + s * dy);
  v.push_back(-s * dx + c * dy);
}

/// energy, energy_var_pct, energy_residual, and the record of their extremes.
/// (E - E0)/|E0| while |E0| is E_ref = max(|E0|, |W|, |E - E0| so far); NaN once it is not (a
/// system that starts at rest in no field has E0 = 0: against it a change reads as 100 %)
void energy_columns(const EnergyTerms& e, double W, OutputRows::EnergyRecord& r, std::vector<double>& v) {
  r.max_abs_W = std::max(r.max_abs_W, std::fabs(W));
  r.max_abs_dE = std::max(r.max_abs_dE, std::fabs(e.E_rel - r.E0_rel));
  const double scale = r.reference(), dE = e.E_rel - r.E0_rel, res = dE - W;
  const double var = scale == 0 ? 0.0 : r.var_defined() ? dE / std::fabs(r.E0) * 100 : NAN;
  if (r.var_defined()) r.max_abs_var_pct = std::max(r.max_abs_var_pct, std::fabs(var));
  r.max_abs_residual = std::max(r.max_abs_residual, std::fabs(res));
  v.push_back(e.E());
  v.push_back(var);
  v.push_back(res);
}

/// joint_x_k, joint_y_k: each joint's position D_k - D_1 in F_1 (as x_e, y_e)
void joint_columns(const Model& m, const Workspace& ws, std::vector<double>& v) {
  const bool orbit = m.env == EnvType::Orbit;
  const auto [c, s] = platform_cos_sin(m, ws);
  for (int k = 0; k < m.n_units(); ++k) {
    const BodyWork& w = ws.bodies[m.unit_body(k)];
    if (orbit && k == 0) {   // on the platform: its attachment blocks give it in F_1 itself (no round-off of a turn)
      v.push_back(w.ploc[0]);
      v.push_back(w.ploc[1]);
      continue;
    }
    v.push_back(c * w.D_rel[0] + s * w.D_rel[1]);
    v.push_back(-s * w.D_rel[0] + c * w.D_rel[1]);
  }
}

/// tip_defl_k, tip_defl_w_k (the sums of v's and w's modal coordinates: phi_j(1) = 1, as the
/// planar tip_defl_k) and twist_deg_k (tau(L), the kernel's tip angle theta_2) of a flexible
/// unit; 0 for a rigid one, as the planar rows' tip_defl_k
void spatial_tip_columns(const spatial::Model& m, int k, const std::vector<double>& q, std::vector<double>& v) {
  if (m.unit_flex[k] < 0) {
    v.insert(v.end(), 3, 0.0);
    return;
  }
  const spatial::Flex& f = m.flex[m.unit_flex[k]];
  const double* eta = q.data() + f.eta0;
  double defl = 0, defl_w = 0;
  for (int j = 0; j < f.nv; ++j) defl += eta[j];
  for (int j = 0; j < f.nw; ++j) defl_w += eta[f.nv + j];
  spatial::Vec3 r;
  spatial::Mat3 E;
  const spatial::Vec3 theta = spatial::flex_tip_frame(f, q.data(), r, E);
  v.insert(v.end(), {defl, defl_w, theta[2] * kRad2Deg});
}

/// A flexible platform's platform_defl_plus, _minus, [_base] (v at x = +L/2, -L/2, s: the planar
/// columns) and platform_defl_w_plus, _w_minus, [_w_base] (w): the y_1 and z_1 components of its
/// axis point r(x, eta_p) in F_1 (SPATIAL.md S6)
void spatial_platform_columns(const spatial::Model& m, const std::vector<double>& q, std::vector<double>& v) {
  const double L = m.desc.platform->beam.L;
  std::vector<double> at = {L / 2, -L / 2};
  if (!m.desc.units.empty()) at.push_back(q[m.find("s")]);
  std::vector<double> w;
  spatial::Vec3 r;
  spatial::Mat3 E;
  for (double x : at) {
    spatial::platform_frame(m, q.data(), x, r, E);
    v.push_back(r[1]);
    w.push_back(r[2]);
  }
  v.insert(v.end(), w.begin(), w.end());
}

/// The spatial model's [pitch_deg, roll_deg, yaw_deg], [the flexible platform's], alpha_deg_k, [beta_deg_k], length_k,
/// tip_defl_k, tip_defl_w_k, twist_deg_k and x_e, y_e, z_e (the tip relative to D_1, in F_1)
void spatial_unit_columns(const spatial::Model& m, const std::vector<double>& q, const spatial::Vec3& tip,
                          std::vector<double>& v) {
  if (m.free_root) {   // pitch relative to the local vertical, as the planar column: q holds psi_1 = theta + pitch
    v.push_back((q[3] - (m.orbit ? q[1] : 0.0)) * kRad2Deg);
    v.push_back(q[4] * kRad2Deg);   // roll, yaw: relative to the local vertical already
    v.push_back(q[5] * kRad2Deg);
  }
  if (m.platform.kernel) spatial_platform_columns(m, q, v);
  const int n_units = static_cast<int>(m.desc.units.size());
  for (int k = 0; k < n_units; ++k) {
    v.push_back(q[m.alpha(k)] * kRad2Deg);
    if (m.beta(k) >= 0) v.push_back(q[m.beta(k)] * kRad2Deg);
    v.push_back(m.length(k) >= 0 ? q[m.length(k)] : m.desc.units[k].slewing.L);
    spatial_tip_columns(m, k, q, v);
  }
  if (n_units > 0) v.insert(v.end(), tip.data(), tip.data() + 3);
}

/// [s], joint_x_k, joint_y_k, joint_z_k (D_k - D_1 in F_1) and H_x, H_y, H_z (about the mass centre, inertial)
void spatial_joint_columns(const spatial::Model& m, const std::vector<double>& q, const std::vector<double>& qd,
                           const std::vector<spatial::Vec3>& joints, std::vector<double>& v) {
  if (m.free_root && !joints.empty()) v.push_back(q[m.find("s")]);
  for (const spatial::Vec3& D : joints) v.insert(v.end(), D.data(), D.data() + 3);
  const std::array<double, 3> H = spatial::angular_momentum(m, q.data(), qd.data());
  v.insert(v.end(), H.begin(), H.end());
}

}   // namespace

std::vector<double> OutputRows::row(Plant& plant, double t, const double* y, const std::vector<double>& extra) {
  const EnergyTerms e = plant.energy(t, y);   // runs the kinematics into the plant's workspace
  const std::vector<double>& q = plant.q();
  if (!rec_.have_E0) {
    rec_.E0 = e.E();
    rec_.E0_rel = e.E_rel;
    rec_.have_E0 = true;
  }
  std::vector<double> v;
  v.reserve(names_.size());
  v.push_back(t);
  if (sm_) {
    std::vector<spatial::Vec3> joints;
    spatial::Vec3 tip;
    spatial::joint_points(*sm_, q.data(), joints, tip);
    spatial_unit_columns(*sm_, q, tip, v);
    energy_columns(e, y[plant.size() - 1], rec_, v);
    spatial_joint_columns(*sm_, q, plant.qd(), joints, v);
  } else {
    const Workspace& ws = plant.workspace();
    const Model& m = *m_;
    const bool orbit = m.env == EnvType::Orbit;
    const bool units = m.n_units() > 0;
    if (orbit) orbit_columns(m, ws, q, t, v);
    unit_columns(m, ws, q, v);
    if (units) end_effector_columns(m, ws, v);
    energy_columns(e, y[plant.size() - 1], rec_, v);   // the last state component is the work W
    if (orbit && units) v.push_back(q[m.bodies[1].offset]);   // s
    joint_columns(m, ws, v);
  }
  for (int i = 0; i < n_extra_; ++i) v.push_back(i < static_cast<int>(extra.size()) ? extra[i] : NAN);
  if (settings_.full) {
    v.insert(v.end(), q.begin(), q.end());
    v.insert(v.end(), plant.qd().begin(), plant.qd().end());
  }
  if (!members_.empty()) sample(plant);
  return v;
}

}   // namespace flexsim
