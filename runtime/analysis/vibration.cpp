#include "flexsim/vibration.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>

#include "flexsim/geometry.hpp"
#include "flexsim/kinematics.hpp"
#include "flexsim/riccati.hpp"
#include "flexsim/spatial/dynamics.hpp"
#include "flexsim/workspace.hpp"

namespace flexsim {

namespace {

/// The design point's q*, q'* (vibration.hpp): the initial state, the controlled coordinates at
/// their desired values and rates, the elastic ones at rest at zero, a planar flexible joint's
/// psi_k = eta_k (beta_k = 0, in chain order as Plant::initial_state).
void design_point(Plant& plant, const Controller& ctl, std::vector<double>* q, std::vector<double>* qd) {
  const Coordinates& c = plant.coordinates();
  q->assign(c.n, 0.0);
  qd->assign(c.n, 0.0);
  plant.full_state(0.0, plant.initial_state().data(), q->data(), qd->data());
  for (int j = 0; j < ctl.n_targets(); ++j) {
    ctl.desired(j, 0.0, &(*q)[ctl.plant_index(j)], &(*qd)[ctl.plant_index(j)], nullptr);
  }
  for (int i = 0; i < c.n; ++i) {
    if (elastic_coordinate(c, c.coords[i].name) && c.coords[i].kind != CoordKind::UnitPsi) (*q)[i] = (*qd)[i] = 0;
  }
  if (plant.spatial()) return;
  const Model& m = plant.model();
  Workspace ws(m);
  for (const Body& b : m.bodies) {
    if (b.unit < 0 || b.psi_local != 3) continue;
    kinematics(m, ws, q->data(), qd->data());
    const BodyWork& w = ws.bodies[&b - m.bodies.data()];
    (*q)[b.offset + 3] = w.qt[2];
    (*qd)[b.offset + 3] = w.qtd[2];
  }
}

/// The targets whose desired motion moves coordinate ci's reference: its own; for a planar
/// flexible joint's absolute psi_k, the pitch's and the slew angles' alpha_j, j <= k, of the
/// chain (psi_k = psi_1 + sum alpha_j + elastic terms).
std::vector<int> followed_targets(const Coordinates& c, const Controller& ctl, int ci) {
  std::vector<int> out;
  for (int j = 0; j < ctl.n_targets(); ++j) {
    const Coordinate& t = c.coords[ctl.plant_index(j)];
    const bool drives_psi =
        c.coords[ci].kind == CoordKind::UnitPsi &&
        (t.kind == CoordKind::PlatformPsi || (t.kind == CoordKind::Alpha && t.unit <= c.coords[ci].unit));
    if (ctl.plant_index(j) == ci || drives_psi) out.push_back(j);
  }
  return out;
}

/// A spatial free scene's platform translation (x_1, y_1, z_1 and their rates) out of the design:
/// without a field the dynamics are invariant under translation and Galilean boosts, so A's
/// columns of these states are zero and the rest is a subsystem of its own; their zero roots are
/// neither reachable by the internal torques (the momentum is conserved) nor weighted, and the
/// CARE would have no stabilizing solution.
void drop_free_translation(const Plant& plant, LinearModel* lm) {
  const spatial::Model* sm = plant.spatial();
  if (!sm || sm->desc.env.type != EnvType::Free) return;
  const Coordinates& c = plant.coordinates();
  const int ni = plant.n_integrated(), nx = static_cast<int>(lm->state_index.size());
  std::vector<int> keep;
  for (int r = 0; r < nx; ++r) {
    const int k = lm->state_index[r];
    const Coordinate& q = c.coords[c.integrated[k >= ni ? k - ni : k]];
    const bool translation = q.unit < 0 && (q.kind == CoordKind::X || q.kind == CoordKind::Y || q.kind == CoordKind::Z);
    if (!translation) keep.push_back(r);
  }
  const Eigen::Map<const Eigen::VectorXi> idx(keep.data(), static_cast<int>(keep.size()));
  lm->A = Eigen::MatrixXd(lm->A(idx, idx));
  lm->B = Eigen::MatrixXd(lm->B(idx, Eigen::all));
  lm->C = Eigen::MatrixXd(lm->C(Eigen::all, idx));
  lm->x0 = Eigen::VectorXd(lm->x0(idx));
  lm->f0 = Eigen::VectorXd(lm->f0(idx));
  std::vector<std::string> states;
  std::vector<int> state_index;
  for (int r : keep) states.push_back(lm->states[r]), state_index.push_back(lm->state_index[r]);
  lm->states = states;
  lm->state_index = state_index;
}

/// The spatial model's rate feedback (docs/control.md, "Rate feedback"): the joint's torque about
/// its axis a (unit, in the link's frame at the root: the attachment frame turned about a) is
/// collocated with the root's bending moment about a, M_a = a_z EI v''(0) - a_y EI_w w''(0)
/// (v along y_k bends about z_k; w along z_k about -y_k, as E = R_z(v') R_y(-w') turns the frame),
/// so each plane enters by its axis component: an axis z feeds back the v plane alone (the planar
/// law), an axis y the w plane, an axis x (a twist of the arm) neither.  u_k += -G M_a'.
Eigen::MatrixXd spatial_rate_feedback(const Coordinates& c, const SystemDesc& d, const std::vector<int>& input,
                                      const std::vector<int>& coord, const std::vector<double>& qs, double gain,
                                      bool* any) {
  const int nx = static_cast<int>(coord.size()), ni = nx / 2;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(static_cast<int>(input.size()), nx);
  for (std::size_t j = 0; j < input.size(); ++j) {
    const Coordinate& in = c.coords[input[j]];
    if (in.kind != CoordKind::Alpha) continue;   // the root moment acts on a unit's joint only
    const int k = in.unit;
    const UnitDesc& unit = d.units[k];
    if (unit.modes + unit.modes_w == 0) continue;
    if (!unit.joint.rigid) {
      throw ControlError("control.vibration", "rate_feedback: unit " + std::to_string(k + 1) +
                                                  "'s joint is flexible: not yet (docs/control.md, \"Rate feedback\")");
    }
    const Eigen::Vector3d a = Eigen::Vector3d(unit.joint.axis[0], unit.joint.axis[1], unit.joint.axis[2]).normalized();
    double l = unit.slewing.L;
    for (int i = 0; i < c.n; ++i) {
      if (c.coords[i].kind == CoordKind::Length && c.coords[i].unit == k) l = qs[i];
    }
    const bool overlap = unit.deployable && l <= unit.deployable->L;
    const double EI = unit.slewing.EI + (overlap ? unit.deployable->EI : 0);
    const double EI_w = unit.slewing_w.EI_w + (overlap ? unit.deployable_w.EI_w : 0);
    for (int r = ni; r < nx; ++r) {   // the rates delta_kj', delta_w_kj'
      const Coordinate& q = c.coords[coord[r]];
      if (q.kind != CoordKind::Delta || q.unit != k) continue;
      const bool w = q.name.rfind("delta_w_", 0) == 0;
      int mode = 0;   // j - 1: the plane's modal coordinates of the unit before it in q
      for (int i = 0; i < coord[r]; ++i) {
        const Coordinate& p = c.coords[i];
        mode += p.kind == CoordKind::Delta && p.unit == k && (p.name.rfind("delta_w_", 0) == 0) == w;
      }
      const double weight = w ? -a[1] * EI_w : a[2] * EI;
      K(j, r) = gain * weight / (l * l) * clamped_free_root_curvature(mode);
      *any = *any || weight != 0;
    }
  }
  return K;
}

/// The spatial LQR's weights see every elastic coordinate; a bending plane that no controlled joint
/// turns (a joint about y and the v plane) leaves an undamped mode the inputs cannot reach, and the
/// CARE no stabilizing solution.  By Popov-Belevitch-Hautus: a root lambda of A not decaying whose
/// left eigenvector w has w^H B = 0 (in the nominal sizes, to 1e-9 of |w| |B|).  Refused, naming
/// the mode's largest coordinate.
void check_reachable(const LinearModel& lm, const Coordinates& c, const std::vector<int>& coord,
                     const std::vector<double>& scale, const Eigen::VectorXd& u) {
  const int nx = static_cast<int>(lm.A.rows());
  Eigen::VectorXd sx(nx);
  for (int r = 0; r < nx; ++r) sx[r] = scale[lm.state_index[r]];
  const Eigen::MatrixXd An = sx.cwiseInverse().asDiagonal() * lm.A * sx.asDiagonal();
  const Eigen::MatrixXd Bn = sx.cwiseInverse().asDiagonal() * lm.B * u.asDiagonal();
  const Eigen::EigenSolver<Eigen::MatrixXd> left(An.transpose()), right(An);
  const double size = An.cwiseAbs().maxCoeff();
  for (int i = 0; i < nx; ++i) {
    const std::complex<double> lambda = left.eigenvalues()[i];
    const Eigen::VectorXcd w = left.eigenvectors().col(i);
    if (lambda.real() < -1e-9 * size || (w.transpose() * Bn).norm() > 1e-9 * w.norm() * Bn.norm()) continue;
    int j = 0;   // the right eigenvector of the same root: its largest coordinate
    for (int k = 1; k < nx; ++k) {
      if (std::abs(right.eigenvalues()[k] - lambda) < std::abs(right.eigenvalues()[j] - lambda)) j = k;
    }
    Eigen::Index big = 0;
    right.eigenvectors().col(j).cwiseAbs().maxCoeff(&big);
    if (!elastic_coordinate(c, c.coords[coord[big]].name)) continue;   // not weighted: the CARE's own refusal
    throw ControlError("control.vibration",
                       "no LQR: " + c.coords[coord[big]].name + "'s mode (" + std::to_string(std::abs(lambda)) +
                           " rad/s) is out of the controlled joints' reach and not damped (a bending plane no "
                           "controlled joint turns: give it no modes, modes or modes_w 0)");
  }
}

Json mode_list(const ModeReport& rep) {
  Json out = Json::array();
  for (const NaturalMode& m : rep.modes) {
    out.push_back({{"sigma", m.sigma},
                   {"omega", m.omega},
                   {"omega_n", m.omega_n},
                   {"zeta", std::isnan(m.zeta) ? Json(nullptr) : Json(m.zeta)},
                   {"dominant", m.dominant.empty() ? "" : m.dominant.front().first}});
  }
  return out;
}

Json rows(const Eigen::MatrixXd& M) {
  Json out = Json::array();
  for (int r = 0; r < M.rows(); ++r) {
    Json row = Json::array();
    for (int c = 0; c < M.cols(); ++c) row.push_back(M(r, c));
    out.push_back(row);
  }
  return out;
}

}   // namespace

bool has_elastic_coordinate(const Coordinates& c) {
  for (int i : c.integrated) {
    if (elastic_coordinate(c, c.coords[i].name)) return true;
  }
  return false;
}

VibrationControl::VibrationControl(Plant& plant, const Controller& ctl, const VibrationDesc& desc, bool own_model)
    : ctl_(ctl), coords_(plant.coordinates()), desc_(desc), own_model_(own_model) {
  const Coordinates& c = coords_;
  if (!has_elastic_coordinate(c)) {
    throw ControlError("control.vibration",
                       "the scene has no flexible coordinate to damp (give a platform or a "
                       "unit modes, or a joint a stiffness)");
  }
  std::vector<double> qs, qds;
  design_point(plant, ctl, &qs, &qds);
  lm_ = linearize(plant, 0.0, plant.state_of(0.0, qs.data(), qds.data()), true);
  drop_free_translation(plant, &lm_);
  const int nx = static_cast<int>(lm_.A.rows()), ni = plant.n_integrated();
  const std::vector<double> scale = plant.state_scale();
  // the states' coordinates, design values and weights
  Qw_ = Eigen::MatrixXd::Zero(nx, nx);
  ref_.resize(nx);
  for (int r = 0; r < nx; ++r) {
    const int k = lm_.state_index[r];
    const bool rate = k >= ni;
    const int ci = c.integrated[rate ? k - ni : k];
    coord_.push_back(ci);
    follow_.push_back(followed_targets(c, ctl, ci));
    ref_[r] = rate ? qds[ci] : qs[ci];
    const double w = elastic_coordinate(c, c.coords[ci].name) ? (rate ? desc.q_rate : desc.q) : 0.0;
    Qw_(r, r) = w / (scale[k] * scale[k]);
  }
  // the inputs: the controlled coordinates' columns of B, each in its nominal size u_j
  Eigen::MatrixXd B(nx, ctl.n_targets());
  Eigen::VectorXd u(ctl.n_targets());
  for (int j = 0; j < ctl.n_targets(); ++j) {
    const int ci = ctl.plant_index(j);
    input_.push_back(ci);
    for (std::size_t i = 0; i < lm_.inputs.size(); ++i) {
      if (lm_.inputs[i] == c.coords[ci].name) B.col(j) = lm_.B.col(i);
    }
    for (int r = 0; r < nx; ++r) {
      if (coord_[r] == ci && lm_.state_index[r] >= ni) u[j] = scale[lm_.state_index[r]] / std::fabs(B(r, j));
    }
  }
  lm_.B = B;
  lm_.inputs.clear();
  for (int ci : input_) lm_.inputs.push_back(c.coords[ci].name);
  lm_.D = Eigen::MatrixXd::Zero(lm_.C.rows(), B.cols());
  if (desc.type == VibrationDesc::Type::Lqr) {
    if (plant.spatial()) check_reachable(lm_, c, coord_, scale, u);
    design_lqr(scale, u);
  } else if (plant.spatial()) {
    Qw_.setZero();   // no weights: the law gives K
    bool any = false;
    K_ = spatial_rate_feedback(c, plant.spatial()->desc, input_, coord_, qs, desc.gain, &any);
    if (!any) {
      throw ControlError("control.vibration",
                         "rate_feedback: no controlled joint alpha_k of a unit with modes whose axis makes a bending "
                         "plane's root moment collocated (an axis with a y or z component)");
    }
  } else {
    design_rate_feedback(plant.model(), qs);
  }
  open_ = mode_report(lm_, scale);
  LinearModel closed = lm_;
  closed.A -= B * K_;
  closed_ = mode_report(closed, scale);
  for (const NaturalMode& m : closed_.modes) {
    if (m.unstable)
      throw ControlError("control.vibration", desc.type == VibrationDesc::Type::Lqr
                                                  ? "the LQR's closed loop has a growing root (the CARE's "
                                                    "solution is not accurate enough: other weights)"
                                                  : "the rate feedback's closed loop has a growing root "
                                                    "(a smaller gain)");
  }
  x_.resize(nx);
  v_.resize(ctl.n_targets());
}

void VibrationControl::design_lqr(const std::vector<double>& scale, const Eigen::VectorXd& u) {
  const int nx = static_cast<int>(lm_.A.rows());
  const Eigen::MatrixXd& B = lm_.B;
  Rw_ = (desc_.r * u.array().square().inverse()).matrix().asDiagonal();
  // the CARE in the nominal sizes, x = S x~, v = U v~ (its entries near 1, however the units
  // differ): P = S^-1 P~ S^-1, K = U K~ S^-1
  Eigen::VectorXd sx(nx);
  for (int r = 0; r < nx; ++r) sx[r] = scale[lm_.state_index[r]];
  const Eigen::MatrixXd Sinv = sx.cwiseInverse().asDiagonal();
  try {
    const Eigen::MatrixXd Pn =
        solve_care(Sinv * lm_.A * sx.asDiagonal(), Sinv * B * u.asDiagonal(), sx.asDiagonal() * Qw_ * sx.asDiagonal(),
                   u.asDiagonal() * Rw_ * u.asDiagonal());
    P_ = Sinv * Pn * Sinv;
  } catch (const RiccatiError& e) {
    throw ControlError("control.vibration", std::string("no LQR: ") + e.what());
  }
  K_ = Rw_.llt().solve(B.transpose() * P_);
}

void VibrationControl::design_rate_feedback(const Model& m, const std::vector<double>& qs) {
  const Coordinates& c = coords_;
  const int nx = static_cast<int>(lm_.A.rows()), ni = nx / 2;
  Qw_.setZero();   // no weights: the law gives K
  K_ = Eigen::MatrixXd::Zero(static_cast<int>(input_.size()), nx);
  bool any = false;
  for (std::size_t j = 0; j < input_.size(); ++j) {
    const Coordinate& in = c.coords[input_[j]];
    if (in.kind != CoordKind::Alpha) continue;   // the moment is fed back to a unit's joint only
    const int k = in.unit;
    const UnitDesc& unit = m.desc.units[k];
    if (m.bodies[in.body].psi_local == 3) {   // the rotor's moment: the spring's K_k beta_k
      K_.row(j) = desc_.gain * unit.joint.stiffness * joint_deflection_rate_row(m, in.body, qs);
      any = true;
      continue;   // the link's root moment acts past the spring, on the unit: not collocated
    }
    if (unit.modes == 0) continue;
    // M_k = EI(0) v_k''(0) = EI(0) / l^2 sum_j phi_j''(0) delta_kj at the design's length l
    double l = unit.slewing.L;
    for (int i = 0; i < c.n; ++i) {
      if (c.coords[i].kind == CoordKind::Length && c.coords[i].unit == k) l = qs[i];
    }
    const double EI = unit.slewing.EI + (unit.deployable && l <= unit.deployable->L ? unit.deployable->EI : 0);
    for (int r = ni; r < nx; ++r) {   // the rates delta_kj'
      const Coordinate& d = c.coords[coord_[r]];
      if (d.kind != CoordKind::Delta || d.unit != k) continue;
      int mode = 0;   // j - 1: the unit's modal coordinates before it in q
      for (int i = 0; i < coord_[r]; ++i) mode += c.coords[i].kind == CoordKind::Delta && c.coords[i].unit == k;
      K_(j, r) = desc_.gain * EI / (l * l) * clamped_free_root_curvature(mode);   // v = -K x = -G M_k'
      any = true;
    }
  }
  if (!any) {
    throw ControlError("control.vibration",
                       "rate_feedback: no controlled joint alpha_k of a unit with modes or a flexible joint to "
                       "feed its moment back to");
  }
}

Eigen::RowVectorXd VibrationControl::joint_deflection_rate_row(const Model& m, int body,
                                                               const std::vector<double>& qs) const {
  // beta_k' = psi_k' - eta_k' is linear in q' (q~' = R^V q'): its row over the rate states is
  // the kinematics' beta_k' at q' = e_i, one rate state at a time
  const int nx = static_cast<int>(lm_.A.rows()), ni = nx / 2;
  Workspace ws(m);
  std::vector<double> qd(qs.size(), 0.0);
  Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(nx);
  for (int r = ni; r < nx; ++r) {
    qd[coord_[r]] = 1;
    kinematics(m, ws, qs.data(), qd.data());
    row[r] = ws.bodies[body].qtd[3] - ws.bodies[body].qtd[2];
    qd[coord_[r]] = 0;
  }
  return row;
}

void VibrationControl::apply(double t, const double* q, const double* qd, double* Q) {
  const int nx = static_cast<int>(x_.size()), ni = static_cast<int>(lm_.A.rows()) / 2;
  for (int r = 0; r < nx; ++r) {
    const bool rate = r >= ni;   // linearize's states: positions, then their rates
    const int ci = coord_[r];
    double x = (rate ? qd[ci] : q[ci]) - ref_[r];
    for (int j : follow_[r]) {   // the error from the desired motion: q - q_d(t) - (q* - q_d(0))
      double d0, dd0, d, dd;
      ctl_.desired(j, 0.0, &d0, &dd0, nullptr);
      ctl_.desired(j, t, &d, &dd, nullptr);
      x -= rate ? dd - dd0 : d - d0;
    }
    x_[r] = x;
  }
  v_.noalias() = -K_ * x_;
  for (std::size_t j = 0; j < input_.size(); ++j) Q[input_[j]] += v_[j];
}

Json VibrationControl::json() const {
  const bool lqr = desc_.type == VibrationDesc::Type::Lqr;
  const std::string with = lqr ? "with_lqr" : "with_rate_feedback";
  const auto mode = [](const NaturalMode& m) -> Json {
    Json dominant = Json::object();
    for (const auto& [name, share] : m.dominant) dominant[name] = share;
    return {{"omega", m.omega}, {"sigma", m.sigma}, {"zeta", m.zeta}, {"dominant", dominant}};
  };
  Json light = Json::array();
  for (const auto& [before, after] : lightly_damped()) {
    light.push_back({{"feedback_linearization", mode(*before)}, {with, mode(*after)}});
  }
  Json out = {{"type", lqr ? "lqr" : "rate_feedback"}};
  if (lqr) {
    out["weights"] = {{"q", desc_.q}, {"q_rate", desc_.q_rate}, {"r", desc_.r}};
  } else {
    out["gain"] = desc_.gain;
  }
  out["design_model"] = own_model_ ? "control.model" : "plant";   // the linear model's: the controller's or the scene's
  out["design_t"] = lm_.t;
  out["states"] = lm_.states;
  out["inputs"] = lm_.inputs;
  out["x_star"] = std::vector<double>(ref_.data(), ref_.data() + ref_.size());
  if (lqr) {
    out["Q_diagonal"] = std::vector<double>(Qw_.diagonal().data(), Qw_.diagonal().data() + Qw_.rows());
    out["R_diagonal"] = std::vector<double>(Rw_.diagonal().data(), Rw_.diagonal().data() + Rw_.rows());
  }
  out["K"] = rows(K_);
  out["lightly_damped_elastic_modes"] = light;
  out["modes_feedback_linearization"] = mode_list(open_);
  out["modes_" + with] = mode_list(closed_);
  return out;
}

Json VibrationControl::gist() const {
  const Json v = json();
  Json out = {{"type", v["type"]}};
  for (const char* k : {"weights", "gain", "lightly_damped_elastic_modes"}) {
    if (v.contains(k)) out[k] = v[k];
  }
  return out;
}

std::vector<std::pair<const NaturalMode*, const NaturalMode*>> VibrationControl::lightly_damped() const {
  std::vector<std::pair<const NaturalMode*, const NaturalMode*>> out;
  for (const NaturalMode& m : open_.modes) {
    bool elastic = false;
    for (const auto& [name, share] : m.dominant)
      elastic = elastic || (share >= 0.5 && elastic_coordinate(coords_, name));
    if (!m.oscillatory || !elastic || !(m.zeta < kLightDamping)) continue;
    // its root with the LQR: the nearest in the complex plane of those with its dominant coordinate
    // (the spatial model's two bending planes have modes close in frequency), or of all
    const auto first = [](const NaturalMode& x) {
      return x.dominant.empty() ? std::string() : x.dominant.front().first;
    };
    const NaturalMode* near = nullptr;
    bool same = false;
    for (const NaturalMode& c : closed_.modes) {
      const bool s = first(c) == first(m);
      if (!near || (s && !same) ||
          (s == same &&
           std::hypot(c.sigma - m.sigma, c.omega - m.omega) < std::hypot(near->sigma - m.sigma, near->omega - m.omega)))
        near = &c, same = s;
    }
    out.emplace_back(&m, near);
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.first->omega < b.first->omega; });
  return out;
}

std::unique_ptr<VibrationControl> add_vibration(Plant& plant, Controller& ctl, const VibrationDesc& desc, Plant* own) {
  // control.model: designed on the controller's own model with the same law acting, run on the plant
  if (own) own->extra_forces = plant.extra_forces;
  auto v = std::make_unique<VibrationControl>(own ? *own : plant, ctl, desc, own != nullptr);
  VibrationControl* lqr = v.get();
  // v acts on the controller's actuators: the controller limits u_fl + v at u_max (one place)
  ctl.set_beside([lqr](double t, const double* q, const double* qd, double* Q) { lqr->apply(t, q, qd, Q); });
  return v;
}

ClosedLoop close_loop(Plant& plant, const ControlDesc& scene_control) {
  const ControlDesc control = resolve_shaping(plant, scene_control);   // auto: this plant's, still open
  ClosedLoop loop;
  loop.controller = make_controller(plant, control);
  Controller* c = loop.controller.get();
  plant.extra_forces = [c](double t, const double* q, const double* qd, double* Q) { c->apply(t, q, qd, Q); };
  if (control.vibration) loop.vibration = add_vibration(plant, *c, *control.vibration);
  return loop;
}

}   // namespace flexsim
