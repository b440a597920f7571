#include "flexsim/validity.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <sstream>

#include "flexsim/modes.hpp"

namespace flexsim {

namespace {

constexpr double kSpinFraction = 0.3;   // |psi'| / omega_1 (validity.hpp: why)
constexpr double kSlopeBound = 0.1;   // rad
constexpr double kDeflectionBound = 0.1;   // of the length
constexpr double kTwistBound = 0.1;   // rad, as the slope's
constexpr double kBandwidthFactor = 5;   // omega_f / omega_c
constexpr int kControlChecks = 20;   // evaluations of the controlled configuration's modes over t_end
constexpr double kPi = 3.14159265358979323846;

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

/// The closed loop's fastest pole: |s| of s^2 + kv s + kp = 0.
double loop_bandwidth(double kp, double kv) {
  const double disc = kv * kv - 4 * kp;
  return disc <= 0 ? std::sqrt(kp) : 0.5 * (kv + std::sqrt(disc));
}

std::string member_name(const Model& m, int body) {
  return m.bodies[body].platform ? "platform" : "unit_" + std::to_string(m.bodies[body].unit + 1);
}

}   // namespace

double first_bending_frequency(const Model& m, Workspace& ws, int body) {
  const Body& b = m.bodies[body];
  const int s = b.kernel->s, n = b.n;
  if (s == 0) return 0;
  BodyWork& w = ws.bodies[body];
  w.shape_integrals(b);
  const int d0 = b.psi_local + 1;   // delta_1 in q~ (z = q~[2:])
  std::vector<double> z(w.qt.data() + 2, w.qt.data() + n), zd(n - 2, 0.0), M(n * n), h(n), dVe(n);
  for (int j = 0; j < s; ++j) z[d0 - 2 + j] = 0;
  for (int j = 0; j < b.kernel->r; ++j) z[d0 - 2 + s + j] = 0;   // longitudinal modes
  Eigen::MatrixXd K(s, s), Mdd(s, s);
  b.kernel->dynamics(b.params, w.J.data(), w.dJ.data(), z.data(), w.cs, zd.data(), M.data(), h.data(), dVe.data());
  if (b.payload)
    b.payload->dynamics(b.params, z.data(), w.cs, zd.data(), M.data(), h.data());   // its mass, not its V_e
  std::vector<double> dVe0 = dVe;
  for (int i = 0; i < s; ++i) {
    for (int j = 0; j < s; ++j) Mdd(i, j) = M[(d0 + i) + n * (d0 + j)];
  }
  // V_e is quadratic in delta: the dV_e/d delta of delta = e_j is K's column j
  for (int j = 0; j < s; ++j) {
    z[d0 - 2 + j] = 1;
    b.kernel->dynamics(b.params, w.J.data(), w.dJ.data(), z.data(), w.cs, zd.data(), M.data(), h.data(), dVe.data());
    z[d0 - 2 + j] = 0;
    for (int i = 0; i < s; ++i) K(i, j) = dVe[d0 + i] - dVe0[d0 + i];
  }
  K = 0.5 * (K + K.transpose());
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(K, Mdd, Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, es.eigenvalues().minCoeff()));
}

bool member_stiffened(const Model& m, int body) {
  return m.bodies[body].stiffening != nullptr;   // a member of the body has `stiffening: true`
}

namespace {

/// The planar model's members: its flexible bodies, their inertial angle psi and the attachment
/// blocks at a unit's tip or the platform's ends.
class PlanarMembers final : public ValidityModel {
 public:
  explicit PlanarMembers(const Model& m)
      : ValidityModel(m, m.desc), m_(m), watch_(m), freq_l_(m.bodies.size(), NAN), freq_(m.bodies.size(), 0) {
    for (int i = 0; i < static_cast<int>(m.bodies.size()); ++i) {
      if (m.bodies[i].kernel->s == 0) continue;
      flex_body_.push_back(i);
      flexible.push_back(member_name(m, i));
      if (member_stiffened(m, i)) continue;
      spin_body_.push_back(i);
      spinning.push_back(member_name(m, i));
    }
  }
  void spin(Plant& plant, std::vector<double>* fraction) override;
  void shape(Plant& plant, std::vector<double>* slope, std::vector<double>* deflection,
             std::vector<double>* twist) override;
  ContactWatch* contact() override { return &watch_; }

 private:
  const Model& m_;
  ContactWatch watch_;
  std::vector<int> spin_body_, flex_body_;   // the bodies the spin and the slope/deflection checks watch
  std::vector<double> freq_l_, freq_;   // per body: the length of the cached omega_1
};

void PlanarMembers::spin(Plant& plant, std::vector<double>* fraction) {
  Workspace& ws = plant.workspace();
  for (int i : spin_body_) {
    const Body& b = m_.bodies[i];
    const BodyWork& w = ws.bodies[i];
    const double l = b.kernel->telescopic ? w.qt[b.n - 1] : b.params.slewing.L;
    if (!(l == freq_l_[i])) {   // omega_1 at the current length, once per length
      freq_[i] = first_bending_frequency(m_, ws, i);
      freq_l_[i] = l;
    }
    fraction->push_back(std::fabs(w.qtd[b.psi_local]) / freq_[i]);
  }
}

void PlanarMembers::shape(Plant& plant, std::vector<double>* slopes, std::vector<double>* deflections,
                          std::vector<double>*) {
  const Workspace& ws = plant.workspace();
  for (int i : flex_body_) {
    const Body& b = m_.bodies[i];
    const BodyWork& w = ws.bodies[i];
    double slope = 0, defl = 0;
    generated::Attachment a{};
    const double zero3[3] = {0, 0, 0};
    if (b.platform) {   // the ends: the attachment blocks there (theta_rel = v'(x), ploc[1] = v(x))
      const double L = b.params.slewing.L;
      for (double x : {0.5 * L, -0.5 * L}) {
        const double jq[3] = {x, 0, 0};
        b.attach->attach(b.params, w.qt.data() + 2, w.cs, w.qtd.data() + 2, jq, zero3, &a);
        slope = std::max(slope, std::fabs(a.theta_rel));
        defl = std::max(defl, std::fabs(a.ploc[1]) / (0.5 * L));
      }
    } else {   // the tip: theta_rel = v'(l), and the delta_j sum to v(l)
      b.attach->attach(b.params, w.qt.data() + 2, w.cs, w.qtd.data() + 2, zero3, zero3, &a);
      const double l = b.kernel->telescopic ? w.qt[b.n - 1] : b.params.slewing.L;
      double tip = 0;
      for (int j = 0; j < b.kernel->s; ++j) tip += w.qt[b.psi_local + 1 + j];
      slope = std::fabs(a.theta_rel);
      defl = std::fabs(tip) / l;
    }
    slopes->push_back(slope);
    deflections->push_back(defl);
  }
}

/// The lowest flexible mode of the system d describes, in either model.
double lowest_flexible_frequency(const SystemDesc& d) {
  const auto omega = [](Plant&& p) {
    const std::optional<NaturalMode> flexible = first_flexible_mode(p);
    return flexible ? flexible->omega : INFINITY;
  };
  if (d.model == ModelKind::Spatial) {
    const spatial::Model m = spatial::Model::build(d);
    return omega(Plant(m));
  }
  const Model m = Model::build(d);
  return omega(Plant(m));
}

}   // namespace

std::string Warning::message(double t_span) const {
  std::ostringstream o;
  o << kind << ": " << quantity << (below ? " < " : " > ") << num(bound) << " from t = " << num(first_t) << " s, worst "
    << num(worst) << " (" << subject << ") at t = " << num(worst_t) << " s";
  if (kind != "error_estimate") {
    if (t_span > 0) o << ", for " << num(duration) << " s (" << num(100 * duration / t_span) << " % of the run)";
    if (subjects.size() > 1) {
      o << "; at";
      for (const std::string& s : subjects) o << " " << s;
    }
  }
  o << ": " << why;
  return o.str();
}

Json Warning::json(double t_span) const {
  Json o = {{"kind", kind}, {"quantity", quantity}, {"bound", bound}, {"warns_when", below ? "below" : "above"}};
  if (rows > 0) {
    o["subject"] = subject;
    o["subjects"] = subjects;
    o["first_t"] = first_t;
    o["worst"] = worst;
    o["worst_t"] = worst_t;
    if (kind != "error_estimate") {
      o["duration_s"] = duration;
      o["share"] = t_span > 0 ? duration / t_span : 0;
      o["rows"] = rows;
    }
  }
  if (kind != "error_estimate") {
    o["evaluations"] = checked;
    o["extreme"] = checked ? Json(extreme) : Json();
    o["extreme_subject"] = extreme_subject;
    o["extreme_t"] = checked ? Json(extreme_t) : Json();
  }
  o["why"] = why;
  return o;
}

ValidityGuards::ValidityGuards(const Model& m, const Controller* controller, double t_end, double output_dt)
    : ValidityGuards(std::make_unique<PlanarMembers>(m), controller, t_end, output_dt) {}

ValidityGuards::ValidityGuards(const spatial::Model& m, const Controller* controller, double t_end, double output_dt)
    : ValidityGuards(validity_model(m), controller, t_end, output_dt) {}

ValidityGuards::~ValidityGuards() = default;

ValidityGuards::ValidityGuards(std::unique_ptr<ValidityModel> model, const Controller* controller, double t_end,
                               double output_dt)
    : model_(std::move(model)), c_(model_->coordinates), desc_(model_->desc), t_end_(t_end) {
  const auto add = [this](const char* kind, const std::string& quantity, double bound, bool below,
                          const std::string& why) {
    Warning w;
    w.kind = kind;
    w.quantity = quantity;
    w.bound = bound;
    w.below = below;
    w.why = why;
    checks_.push_back(w);
    return static_cast<int>(checks_.size()) - 1;
  };
  if (!model_->spinning.empty()) {
    spin_ = add("spin", model_->spin_quantity, kSpinFraction, false,
                "a member spins near its first bending frequency without geometric stiffening: the centrifugal "
                "stiffness the model leaves out, 1.19 psi'^2 on a cantilever's first mode, exceeds 11 % of omega_1^2");
  }
  if (!model_->flexible.empty()) {
    slope_ = add("slope", model_->slope_quantity, kSlopeBound, false,
                 "beyond the small-slope range: at 0.1 rad the curvature is off by 1.5 % and the dropped "
                 "foreshortening is 4 % of the tip deflection");
    deflection_ = add("deflection", model_->deflection_quantity, kDeflectionBound, false,
                      "beyond the small-deflection range of the linear kinematics: at 0.1 the dropped foreshortening "
                      "is 6 % of the tip deflection");
  }
  if (!model_->twisting.empty()) {
    twist_ = add("twist", "|tau| (rad) at a unit's tip", kTwistBound, false,
                 "beyond the small-twist range: the twisted section's bending and rotary inertia are the untwisted "
                 "beam's, off by 1 - cos tau = 0.5 % at 0.1 rad and growing as tau^2");
  }
  if (const ContactWatch* watch = model_->contact(); watch && !watch->empty()) {
    contact_ = add("contact", "clearance (m) of members not attached to each other (< 0: through)", -watch->touch(),
                   true,
                   "members pass through one another (the model's beams do not collide): a maneuver drove a "
                   "link through the platform or another link");
  }
  for (int i = 0; i < c_.n; ++i) {   // the angles with limits and the bounded positions the run, not a profile, moves
    const Coordinate& c = c_.coords[i];
    if (c.specified() || !(std::isfinite(c.range.lo) || std::isfinite(c.range.hi))) continue;
    if (c.kind == CoordKind::Alpha || c.kind == CoordKind::PlatformPsi) limit_coord_.push_back(i);
    if (c.kind == CoordKind::Length || c.name == "s") range_coord_.push_back(i);
  }
  if (!limit_coord_.empty()) {
    limits_ = add("limits", "degrees beyond limits_deg", 0, false,
                  "a free or actuated angle left the limits its scene gives it (limits_deg)");
  }
  if (!range_coord_.empty()) {
    range_ = add("range", "metres outside the coordinate's range (s: the platform, length_k: [l_min, l_max])", 0,
                 false,
                 "a free or actuated base left the platform or a length its unit's range: the mode shapes are "
                 "evaluated off their beams");
  }
  if (controller) {
    bandwidth_ = add("control_bandwidth", "omega_f / omega_c", kBandwidthFactor, true,
                     "a flexible mode of the controlled configuration (omega_f) lies within a factor 5 of the "
                     "bandwidth (omega_c) of the controller, which is designed on the rigid model");
    for (int j = 0; j < controller->n_targets(); ++j) {
      if (std::isfinite(controller->u_max(j))) saturation_target_.push_back(j);
    }
    if (!saturation_target_.empty()) {
      saturation_ = add("saturation", "|u demanded| / u_max", 1, false,
                        "the actuator limit clips the input: the errors do not follow the designed "
                        "(1 + omega t) e^(-omega t)");
    }
    control_stride_ = std::max(1L, static_cast<long>(t_end / output_dt / kControlChecks));
  }
}

void ValidityGuards::record(int check, double t, const std::vector<double>& value,
                            const std::vector<std::string>& subject) {
  Warning& w = checks_[check];
  const auto holds = [&w](double v) {
    return w.below ? v < w.bound : w.kind == "saturation" ? v >= w.bound : v > w.bound;
  };
  const auto worse = [&w](double a, double b) { return w.below ? a < b : a > b; };
  std::size_t k = 0;   // the extreme value of this evaluation
  for (std::size_t i = 1; i < value.size(); ++i) {
    if (worse(value[i], value[k])) k = i;
  }
  for (std::size_t i = 0; i < value.size(); ++i) {
    if (holds(value[i]) && std::find(w.subjects.begin(), w.subjects.end(), subject[i]) == w.subjects.end()) {
      w.subjects.push_back(subject[i]);
    }
  }
  const double v = value[k];
  if (w.checked++ == 0 || worse(v, w.extreme)) {
    w.extreme = v;
    w.extreme_t = t;
    w.extreme_subject = subject[k];
  }
  if (holds(v)) {
    if (w.rows++ == 0 || worse(v, w.worst)) {
      if (w.rows == 1) w.first_t = t;
      w.worst = v;
      w.worst_t = t;
      w.subject = subject[k];
    }
    if (w.last_t >= 0) w.duration += t - w.last_t;
  }
  w.last_t = t;
}

void ValidityGuards::at_row(Plant& plant, double t, const Controller* controller) {
  if (spin_ >= 0) {
    std::vector<double> v;
    model_->spin(plant, &v);
    record(spin_, t, v, model_->spinning);
  }
  if (slope_ >= 0) shape_check(plant, t);
  if (contact_ >= 0) {
    std::vector<double> v;
    std::vector<std::string> who;
    model_->contact()->clearances(plant.workspace(), &v, &who);
    record(contact_, t, v, who);
  }
  if (limits_ >= 0) limits_check(plant.q(), t);
  if (range_ >= 0) range_check(plant.q(), t);
  if (controller) {
    if (rows_seen_ % control_stride_ == 0 || t >= t_end_) control_check(plant, t, *controller);
    if (saturation_ >= 0) saturation_check(*controller, t);
  }
  ++rows_seen_;
}

void ValidityGuards::shape_check(Plant& plant, double t) {
  std::vector<double> slopes, deflections, twists;
  model_->shape(plant, &slopes, &deflections, &twists);
  record(slope_, t, slopes, model_->flexible);
  record(deflection_, t, deflections, model_->flexible);
  if (twist_ >= 0) record(twist_, t, twists, model_->twisting);
}

void ValidityGuards::limits_check(const std::vector<double>& q, double t) {
  std::vector<double> v;
  std::vector<std::string> who;
  const int theta = c_.find("theta");   // (free scenes: none, the pitch inertial)
  for (int i : limit_coord_) {
    const Coordinate& c = c_.coords[i];
    const double x = c.kind == CoordKind::PlatformPsi && theta >= 0 ? q[i] - q[theta] : q[i];   // pitch = psi_1 - theta
    v.push_back(std::max(c.range.lo - x, x - c.range.hi) * (180 / kPi));
    who.push_back(c.name);
  }
  record(limits_, t, v, who);
}

void ValidityGuards::range_check(const std::vector<double>& q, double t) {
  std::vector<double> v;
  std::vector<std::string> who;
  for (int i : range_coord_) {
    const Coordinate& c = c_.coords[i];
    v.push_back(std::max(c.range.lo - q[i], q[i] - c.range.hi));
    who.push_back(c.name);
  }
  record(range_, t, v, who);
}

void ValidityGuards::saturation_check(const Controller& controller, double t) {
  std::vector<double> v;
  std::vector<std::string> who;
  for (int j : saturation_target_) {
    v.push_back(std::fabs(controller.demanded(j)) / controller.u_max(j));
    who.push_back(c_.coords[controller.plant_index(j)].name);
  }
  record(saturation_, t, v, who);
}

void ValidityGuards::control_check(Plant& plant, double t, const Controller& c) {
  // the controlled configuration: every controlled and specified coordinate locked where it is now,
  // the free ones there too, at rest and undeformed
  SystemDesc d = desc_;
  const std::vector<double>& q = plant.q();
  const auto value = [&](const std::string& name) { return q[c_.find(name)]; };
  std::vector<std::string> controlled;
  for (int j = 0; j < c.n_targets(); ++j) controlled.push_back(c_.coords[c.plant_index(j)].name);
  const auto place = [&](CoordSpec& spec, const std::string& name, double v) {
    const bool lock = spec.mode == CoordMode::Ramps || spec.mode == CoordMode::Locked ||
                      std::find(controlled.begin(), controlled.end(), name) != controlled.end();
    // a fresh spec, not the old one edited: no ramps of either kind (value or rate) survive
    CoordSpec at;
    at.mode = lock ? CoordMode::Locked : spec.mode;
    at.initial = v;
    at.force = spec.force;
    spec = at;
  };
  if (d.platform) {
    const int theta = c_.find("theta");
    place(d.platform->pitch, "pitch", value("pitch") - (theta >= 0 ? q[theta] : 0));   // pitch = psi_1 - theta
    for (const char* angle : {"roll", "yaw"}) {   // the spatial model's
      if (c_.find(angle) >= 0) place(angle[0] == 'r' ? d.platform->roll : d.platform->yaw, angle, value(angle));
    }
    for (std::vector<double>* v : {&d.platform->deflection, &d.platform->deflection_rate, &d.platform->longitudinal,
                                   &d.platform->longitudinal_rate, &d.platform->deflection_w,
                                   &d.platform->deflection_w_rate}) {
      v->clear();
    }
    if (c_.find("s") >= 0) place(d.base.s, "s", value("s"));
  }
  for (std::size_t k = 0; k < d.units.size(); ++k) {
    UnitDesc& u = d.units[k];
    const std::string num = std::to_string(k + 1);
    place(u.alpha, "alpha_" + num, value("alpha_" + num));
    if (u.deployable) place(u.length, "length_" + num, value("length_" + num));
    for (std::vector<double>* v : {&u.deflection, &u.deflection_rate, &u.longitudinal, &u.longitudinal_rate,
                                   &u.deflection_w, &u.deflection_w_rate, &u.twist, &u.twist_rate}) {
      v->clear();
    }
    u.beta0 = u.beta_rate0 = 0;
  }
  const double omega_f = lowest_flexible_frequency(d);
  int fastest = 0;
  for (int j = 1; j < c.n_targets(); ++j) {
    if (loop_bandwidth(c.kp(j), c.kv(j)) > loop_bandwidth(c.kp(fastest), c.kv(fastest))) fastest = j;
  }
  record(bandwidth_, t, {omega_f / loop_bandwidth(c.kp(fastest), c.kv(fastest))},
         {c_.coords[c.plant_index(fastest)].name});
}

std::vector<Warning> ValidityGuards::warnings() const {
  std::vector<Warning> out;
  for (const Warning& w : checks_) {
    if (w.rows > 0) out.push_back(w);
  }
  std::stable_sort(out.begin(), out.end(), [](const Warning& a, const Warning& b) { return a.first_t < b.first_t; });
  return out;
}

Json ValidityGuards::checks_json(double t_span) const {
  Json list = Json::array();
  for (const Warning& w : checks_) list.push_back(w.json(t_span));
  return list;
}

namespace {
std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : ",") + x;
  return s.empty() ? "-" : s;
}
std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  if (s == "-") return out;
  std::stringstream ss(s);
  for (std::string x; std::getline(ss, x, ',');) out.push_back(x);
  return out;
}
std::string word(const std::string& s) { return s.empty() ? "-" : s; }
std::string unword(const std::string& s) { return s == "-" ? "" : s; }
}   // namespace

std::vector<std::string> ValidityGuards::state_lines() const {
  std::vector<std::string> out;
  char b[256];
  for (const Warning& w : checks_) {
    std::snprintf(b, sizeof b, "%ld %.17g %.17g %.17g %.17g %ld %.17g %.17g %.17g ", w.rows, w.first_t, w.worst,
                  w.worst_t, w.duration, w.checked, w.extreme, w.extreme_t, w.last_t);
    out.push_back(w.kind + " " + b + word(w.subject) + " " + word(w.extreme_subject) + " " + join(w.subjects));
  }
  return out;
}

void ValidityGuards::restore(const std::vector<std::string>& lines, long rows) {
  if (lines.size() != checks_.size())
    throw std::invalid_argument("the state's validity checks do not match this scene's");
  for (std::size_t i = 0; i < lines.size(); ++i) {
    Warning& w = checks_[i];
    std::istringstream in(lines[i]);
    std::string kind, subject, extreme_subject, subjects;
    // the doubles by strtod, which reads back the inf and nan that %.17g writes (operator>> does not:
    // a check whose extreme is inf, the bandwidth of a controller without a flexible mode, failed here)
    const auto real = [&in](double* x) {
      std::string s;
      char* end = nullptr;
      if (in >> s) *x = std::strtod(s.c_str(), &end);
      if (!in || end != s.c_str() + s.size()) in.setstate(std::ios::failbit);
    };
    in >> kind >> w.rows;
    real(&w.first_t), real(&w.worst), real(&w.worst_t), real(&w.duration);
    in >> w.checked;
    real(&w.extreme), real(&w.extreme_t), real(&w.last_t);
    in >> subject >> extreme_subject >> subjects;
    if (!in || kind != w.kind) {
      throw std::invalid_argument("the state's validity check " + std::to_string(i + 1) + " is not " + w.kind);
    }
    w.subject = unword(subject);
    w.extreme_subject = unword(extreme_subject);
    w.subjects = split_list(subjects);
  }
  rows_seen_ = rows;
}

}   // namespace flexsim
