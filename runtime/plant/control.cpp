#include "flexsim/control.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "flexsim/forward_dynamics.hpp"
#include "flexsim/plant.hpp"
#include "flexsim/spatial/dynamics.hpp"
#include "flexsim/workspace.hpp"

namespace flexsim {

namespace {

constexpr double kRad2Deg = 180 / 3.14159265358979323846;

/// The rigid model of a scene: every modal coordinate left out (the spatial model's w and twist
/// too), every joint rigid.
SystemDesc rigid_system(SystemDesc d) {
  if (d.platform) {
    PlatformDesc& p = *d.platform;
    p.modes = p.longitudinal_modes = p.modes_w = 0;
    for (auto* v : {&p.deflection, &p.deflection_rate, &p.longitudinal, &p.longitudinal_rate, &p.modal_damping,
                    &p.deflection_w, &p.deflection_w_rate, &p.modal_damping_w}) {
      v->clear();
    }
  }
  for (UnitDesc& u : d.units) {
    u.modes = u.longitudinal_modes = u.modes_w = u.torsion_modes = 0;
    u.joint.rigid = true;
    u.joint.stiffness = u.joint.damping = 0;
    u.beta0 = u.beta_rate0 = 0;
    for (auto* v : {&u.deflection, &u.deflection_rate, &u.longitudinal, &u.longitudinal_rate, &u.modal_damping,
                    &u.deflection_w, &u.deflection_w_rate, &u.twist, &u.twist_rate, &u.modal_damping_w}) {
      v->clear();
    }
  }
  return d;
}

/// The shaper of a ControlDesc: its frequency and damping must be given (auto resolved, modes.hpp).
std::vector<Impulse> checked_impulses(const std::optional<ShapingDesc>& s) {
  if (!s) return {};
  const double f = s->frequency_hz.value_or(NAN), zeta = s->damping.value_or(0);
  if (!s->frequency_hz) throw ControlError("control.shaping.mode", "auto: not resolved to a frequency (resolve_shaping)");
  if (!(std::isfinite(f) && f > 0)) throw ControlError("control.shaping.mode", "a frequency must be > 0 (Hz)");
  if (!(zeta >= 0 && zeta < 1)) throw ControlError("control.shaping.damping", "must be in [0, 1)");
  if (!(s->vtol > 0 && s->vtol < 1)) throw ControlError("control.shaping.vtol", "must be in (0, 1)");
  return shaper_impulses(*s);
}

/// The planar rigid model: q'' by the model's solver; d q'' / d Q_i by one more solve from the
/// factors of that evaluation (no bias: the response is linear in Q).
class PlanarRigid final : public RigidModel {
 public:
  explicit PlanarRigid(const SystemDesc& d) : m_(Model::build(rigid_system(d))), ws_(m_), Q_(m_.n, 0.0) {}
  const Coordinates& coordinates() const override { return m_; }
  void accelerations(const double* q, const double* qd, const double* Q, const double* qdd_spec, double* qdd) override {
    forward_dynamics(m_, ws_, q, qd, Q, qdd_spec, qdd, nullptr);
  }
  void input_response(int i, double* qdd) override {
    Q_[i] = 1;
    solve_accelerations(m_, ws_, Q_.data(), false, nullptr, qdd, nullptr);
    Q_[i] = 0;
  }

 private:
  const Model m_;
  Workspace ws_;
  std::vector<double> Q_;
};

/// The spatial rigid model: q'' by the recursion; d q'' / d Q_i by the recursion again on a copy
/// without the field, at rest and with the specified accelerations zero, where q'' = M_ff^-1 Q_f
/// exactly (no difference of two evaluations; the springs are a rigid model's none).
class SpatialRigid final : public RigidModel {
 public:
  explicit SpatialRigid(const SystemDesc& d)
      : m_(spatial::Model::build(rigid_system(d))),
        inertia_(inertia_only(m_)),
        ws_(m_),
        ws_inertia_(inertia_),
        q_(m_.n),
        zero_(m_.n, 0.0),
        Q_(m_.n, 0.0) {}
  const Coordinates& coordinates() const override { return m_; }
  void accelerations(const double* q, const double* qd, const double* Q, const double* qdd_spec, double* qdd) override {
    std::copy(q, q + m_.n, q_.begin());
    spatial::forward_dynamics(m_, ws_, q, qd, Q, qdd_spec, qdd, nullptr);
  }
  void input_response(int i, double* qdd) override {
    Q_[i] = 1;
    spatial::forward_dynamics(inertia_, ws_inertia_, q_.data(), zero_.data(), Q_.data(), nullptr, qdd, nullptr);
    Q_[i] = 0;
  }

 private:
  static spatial::Model inertia_only(spatial::Model m) {
    m.gravity.setZero();
    m.field = GravityModel::None;
    return m;
  }
  const spatial::Model m_, inertia_;
  spatial::Workspace ws_, ws_inertia_;
  std::vector<double> q_, zero_, Q_;
};

std::string list_of(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

std::string column_of(const std::string& coordinate, bool error) {
  if (!error) return "u_" + coordinate;
  if (coordinate == "pitch" || coordinate == "roll" || coordinate == "yaw") return "err_" + coordinate + "_deg";
  if (coordinate.rfind("alpha_", 0) == 0) return "err_alpha_deg_" + coordinate.substr(6);
  return "err_" + coordinate;
}

}   // namespace

void critically_damped_gains(double settling_time, double* kp, double* kv) {
  // e(t) = e0 (1 + omega t) exp(-omega t) falls to 2 % at omega t = 5.8335
  const double omega = 5.8335 / settling_time;
  *kp = omega * omega;
  *kv = 2 * omega;
}

std::unique_ptr<RigidModel> planar_rigid_model(const SystemDesc& plant) { return std::make_unique<PlanarRigid>(plant); }
std::unique_ptr<RigidModel> spatial_rigid_model(const SystemDesc& plant) {
  return std::make_unique<SpatialRigid>(plant);
}

Controller::Controller(const Model& plant, const ControlDesc& desc)
    : Controller(plant, plant.desc, plant.n0, planar_rigid_model(plant.desc), desc) {}

Controller::Controller(const spatial::Model& plant, const ControlDesc& desc)
    : Controller(plant, plant.desc, plant.n0, spatial_rigid_model(plant.desc), desc) {}

std::unique_ptr<Controller> make_controller(const Plant& plant, const ControlDesc& desc, const Plant* own) {
  const Plant& design = own ? *own : plant;   // its model's kind is the plant's (check_controller_model)
  if (design.spatial()) return std::make_unique<Controller>(*design.spatial(), desc);
  return std::make_unique<Controller>(design.model(), desc);
}

Controller::Controller(const Coordinates& plant, const SystemDesc& system, double n0, std::unique_ptr<RigidModel> rigid,
                       const ControlDesc& desc)
    : plant_(plant),
      rigid_model_(std::move(rigid)),
      rigid_(rigid_model_->coordinates()),
      shaping_(desc.shaping),
      impulses_(checked_impulses(desc.shaping)) {
  for (const Coordinate& c : rigid_.coords) {
    const int i = plant.find(c.name);
    if (i < 0) throw ControlError("control", "rigid coordinate " + c.name + " has no counterpart in the plant");
    to_plant_.push_back(i);
  }
  for (std::size_t j = 0; j < desc.targets.size(); ++j) {
    const ControlTarget& t = desc.targets[j];
    const std::string key = "control.coordinates." + t.coordinate;
    const int ip = plant.find(t.coordinate), ir = rigid_.find(t.coordinate);
    const std::vector<std::string> controllable = controllable_coordinates(system);
    if (ip < 0 || ir < 0 || std::find(controllable.begin(), controllable.end(), t.coordinate) == controllable.end()) {
      throw ControlError(key, "not a controllable coordinate of this scene (" + list_of(controllable) + ")");
    }
    if (plant.coords[ip].mode != CoordMode::Actuated) {
      throw ControlError(key, "a controlled coordinate must have mode: actuated");
    }
    for (std::size_t i = 0; i < j; ++i) {
      if (desc.targets[i].coordinate == t.coordinate) throw ControlError(key, "controlled twice");
    }
    double kp = t.kp, kv = t.kv;
    if (kp > 0 || kv > 0) {
      if (!(kp > 0 && kv > 0)) throw ControlError(key, "give both kp and kv (> 0), or a settling time");
    } else {
      const double ts = t.settling_time > 0 ? t.settling_time : desc.settling_time;
      if (!(ts > 0)) throw ControlError(key, "needs a settling_time (> 0) or kp and kv");
      critically_damped_gains(ts, &kp, &kv);
    }
    if (!(t.u_max > 0)) throw ControlError(key + ".u_max", "must be > 0");
    // the rule of a specified coordinate's profile, in the coordinate's range
    const Range range = plant.coords[ip].range;
    const std::string desired_key = key + (is_angle_coordinate(t.coordinate) ? ".desired_deg" : ".desired");
    check_profile(t.desired.initial, t.desired.ramps, desired_key, key + ".ramps", range.lo, range.hi, {}, "",
                  is_angle_coordinate(t.coordinate));   // (an angle's range: its limits, in degrees in messages)
    // the desired pitch rides the reference orbit: psi_d = theta(0) + pitch_d + n0 t (+ ramps)
    Profile p;
    const bool pitch = t.coordinate == "pitch";
    p.q0 = t.desired.initial + (pitch ? system.env.theta0 : 0.0);
    p.v0 = pitch ? n0 : 0.0;
    p.ramps = shaped_ramps(t.desired.ramps, impulses_);   // q_d convolved with the shaper's impulses
    desired_.push_back(p);
    plant_idx_.push_back(ip);
    rigid_idx_.push_back(ir);
    kp_.push_back(kp);
    kv_.push_back(kv);
    omega_.push_back(kv / 2);
    umax_.push_back(t.u_max);
    names_.push_back(t.coordinate);
  }
  if (desc.targets.empty()) throw ControlError("control.coordinates", "no controlled coordinates");
  u_.assign(desc.targets.size(), 0.0);
  sat_count_.assign(desc.targets.size(), 0);
  sat_first_.assign(desc.targets.size(), NAN);
  qr_.resize(rigid_.n);
  qdr_.resize(rigid_.n);
  Qr_.resize(rigid_.n);
  spec_.resize(rigid_.specified.size());
  qdd0_.resize(rigid_.n);
  col_.resize(rigid_.n);
  v_.resize(plant.n);
  const int nc = n_targets();
  Qbar_.resize(nc, nc);
  Qs_.resize(nc, nc);
  rhs_.resize(nc);
  scale_.resize(nc);
  u_lin_.resize(nc);
  // size the solvers' storage (by a first use: assigning a solver copies its unset status)
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(nc, nc);
  eig_.compute(I, Eigen::EigenvaluesOnly);
  lu_.compute(I);
}

void Controller::desired(int j, double t, double* q, double* qd, double* qdd) const { desired_[j].eval(t, q, qd, qdd); }

void Controller::apply(double t, const double* q, const double* qd, double* Q) {
  const int nc = n_targets();
  // the rigid model at the plant's measured rigid coordinates
  for (int i = 0; i < rigid_.n; ++i) {
    qr_[i] = q[to_plant_[i]];
    qdr_[i] = qd[to_plant_[i]];
    Qr_[i] = rigid_.coords[i].mode == CoordMode::Actuated ? rigid_.coords[i].force : 0.0;
  }
  for (int j = 0; j < nc; ++j) Qr_[rigid_idx_[j]] = 0;
  for (std::size_t r = 0; r < rigid_.specified.size(); ++r) {
    rigid_.coords[rigid_.specified[r]].profile.eval(t, nullptr, nullptr, &spec_[r]);
  }
  // F'_rc = -q''_c(u = 0);  Q'_dr,c column j = q''_c for a unit input on target j alone
  rigid_model_->accelerations(qr_.data(), qdr_.data(), Qr_.data(), spec_.data(), qdd0_.data());
  for (int j = 0; j < nc; ++j) {
    rigid_model_->input_response(rigid_idx_[j], col_.data());
    for (int i = 0; i < nc; ++i) Qbar_(i, j) = col_[rigid_idx_[i]];
  }
  for (int j = 0; j < nc; ++j) {
    double qd_d, qdd_d, q_d;
    desired_[j].eval(t, &q_d, &qd_d, &qdd_d);
    const int ip = plant_idx_[j];
    // Eq. (44): the designed accelerations, less the rigid model's own (F'_rc = -q''_c(0))
    rhs_[j] = qdd_d + kv_[j] * (qd_d - qd[ip]) + kp_[j] * (q_d - q[ip]) - qdd0_[rigid_idx_[j]];
  }
  // Q'_dr,c is the controlled block of the constrained inverse mass matrix: symmetric positive
  // definite unless the actuators cannot move their coordinates independently.
  scale_ = Qbar_.diagonal().cwiseAbs().cwiseSqrt().cwiseInverse();
  Qs_.noalias() = scale_.asDiagonal() * Qbar_ * scale_.asDiagonal();
  for (int j = 0; j < nc; ++j) {   // symmetric up to round-off: the solver reads the lower triangle
    for (int i = j + 1; i < nc; ++i) Qs_(i, j) = 0.5 * (Qs_(i, j) + Qs_(j, i));
  }
  // eigenvalues only (the eigenvectors' accumulation allocates); the diagnostic recomputes
  const double lmin = eig_.compute(Qs_, Eigen::EigenvaluesOnly).eigenvalues().minCoeff();
  const double lmax = eig_.eigenvalues().maxCoeff();
  if (!std::isfinite(lmin) || !(lmin > 1e-10 * lmax)) {
    std::ostringstream os;
    os << "Q'_dr,c is singular or ill-conditioned at t = " << t << " s (eigenvalue ratio " << lmin / lmax
       << ") for the coordinates";
    const Eigen::VectorXd v = eig_.compute(Qs_).eigenvectors().col(0);
    for (int j = 0; j < nc; ++j) {
      if (std::fabs(v[j]) > 0.1) os << " " << names_[j];
    }
    throw ControlError("control", os.str());
  }
  u_lin_ = lu_.compute(Qbar_).solve(rhs_);
  if (beside_) {   // the actuator's input is the whole one: u_fl + v, limited as one
    std::fill(v_.begin(), v_.end(), 0.0);
    beside_(t, q, qd, v_.data());
    for (int j = 0; j < nc; ++j) u_lin_[j] += v_[plant_idx_[j]];
  }
  for (int j = 0; j < nc; ++j) {
    u_[j] = std::max(-umax_[j], std::min(umax_[j], u_lin_[j]));
    Q[plant_idx_[j]] += u_[j];
  }
}

std::vector<std::string> Controller::column_names() const {
  std::vector<std::string> out;
  for (const std::string& n : names_) out.push_back(column_of(n, false));
  for (const std::string& n : names_) out.push_back(column_of(n, true));
  return out;
}

std::vector<double> Controller::column_values(double t, const double* q, const double* qd) {
  std::vector<double> scratch(plant_.n, 0.0);
  apply(t, q, qd, scratch.data());   // u at this output state
  std::vector<double> out(u_.begin(), u_.end());
  for (int j = 0; j < n_targets(); ++j) {
    if (std::fabs(u_[j]) >= umax_[j]) {
      if (sat_count_[j]++ == 0) sat_first_[j] = t;
    }
    double q_d;
    desired_[j].eval(t, &q_d, nullptr, nullptr);
    const double err = q_d - q[plant_idx_[j]];
    out.push_back(is_angle_coordinate(names_[j]) ? err * kRad2Deg : err);
  }
  return out;
}

}   // namespace flexsim
