#include "flexsim/modes.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>

#include "flexsim/linearize.hpp"

namespace flexsim {

namespace {

/// The coordinates that dominate eigenvector i (NaturalMode::dominant).
std::vector<std::pair<std::string, double>> dominant(const LinearModel& lm, const Eigen::MatrixXcd& v, int i,
                                                     const std::vector<double>& scale) {
  const int np = static_cast<int>(lm.A.rows()) / 2;   // position components come first
  std::vector<double> share(np);
  for (int r = 0; r < np; ++r) share[r] = std::abs(v(r, i)) / scale[lm.state_index[r]];
  const double top = *std::max_element(share.begin(), share.end());
  std::vector<int> order(np);
  for (int r = 0; r < np; ++r) order[r] = r;
  std::sort(order.begin(), order.end(), [&](int a, int b) { return share[a] > share[b]; });
  std::vector<std::pair<std::string, double>> out;
  for (int r : order) {
    if (share[r] >= 0.1 * top) out.emplace_back(lm.states[r], share[r] / top);
  }
  return out;
}

/// rho over the rate rows of x' = f0 + A x (ModeReport), the coordinate of the largest, and zero.
void equilibrium_residual(const LinearModel& lm, const std::vector<double>& scale, ModeReport* rep) {
  const int np = static_cast<int>(lm.A.rows()) / 2;
  double f = 0, a = 0, norm = 0;
  for (int r = 0; r < lm.A.rows(); ++r) {
    const double sr = scale[lm.state_index[r]];
    double row = 0;
    for (int c = 0; c < lm.A.cols(); ++c) row += std::fabs(lm.A(r, c)) * scale[lm.state_index[c]] / sr;
    norm = std::max(norm, row);
    if (r < np) continue;
    a = std::max(a, row);
    if (std::fabs(lm.f0[r]) / sr > f) {
      f = std::fabs(lm.f0[r]) / sr;
      rep->residual_coordinate = lm.states[r - np];
    }
  }
  rep->residual = a > 0 ? f / a : f;
  rep->equilibrium = rep->residual <= kEquilibrium;
  rep->zero = std::sqrt(1e-12 * norm);
}

}   // namespace

ModeReport mode_report(Plant& plant) { return mode_report(plant, 0.0, plant.initial_state()); }

ModeReport mode_report(Plant& plant, double t, const std::vector<double>& y) {
  return mode_report(linearize(plant, t, y, true), plant.state_scale());
}

ModeReport mode_report(const LinearModel& lm, const std::vector<double>& scale) {
  ModeReport rep;
  if (lm.A.rows() == 0) return rep;
  equilibrium_residual(lm, scale, &rep);
  const Eigen::EigenSolver<Eigen::MatrixXd> es(lm.A, true);
  const Eigen::VectorXcd ev = es.eigenvalues();
  for (int i = 0; i < ev.size(); ++i) {
    NaturalMode mode;
    mode.oscillatory = std::fabs(ev[i].imag()) > rep.zero;
    if (mode.oscillatory && ev[i].imag() < 0) continue;   // one of each conjugate pair
    mode.omega = mode.oscillatory ? ev[i].imag() : 0.0;
    mode.sigma = ev[i].real();
    mode.omega_n = std::abs(ev[i]);
    mode.zeta = mode.omega_n > rep.zero ? 0.0 - mode.sigma / mode.omega_n : NAN;   // 0.0 -: no -0
    mode.unstable = mode.sigma > rep.zero;
    mode.dominant = dominant(lm, es.eigenvectors(), i, scale);
    rep.modes.push_back(mode);
  }
  std::sort(rep.modes.begin(), rep.modes.end(),
            [](const NaturalMode& a, const NaturalMode& b) { return a.omega_n < b.omega_n; });
  return rep;
}

std::vector<NaturalMode> natural_modes(Plant& plant) {
  std::vector<NaturalMode> out;
  for (const NaturalMode& m : mode_report(plant).modes) {
    if (m.oscillatory) out.push_back(m);
  }
  std::sort(out.begin(), out.end(), [](const NaturalMode& a, const NaturalMode& b) { return a.omega < b.omega; });
  return out;
}

std::vector<double> natural_frequencies(Plant& plant) {
  std::vector<double> w;
  for (const NaturalMode& m : natural_modes(plant)) w.push_back(m.omega);
  return w;
}

std::optional<NaturalMode> first_flexible_mode(Plant& plant) {
  for (const NaturalMode& m : natural_modes(plant)) {
    if (!m.dominant.empty() && elastic_coordinate(plant.coordinates(), m.dominant.front().first)) return m;
  }
  return std::nullopt;
}

ControlDesc resolve_shaping(Plant& plant, ControlDesc control) {
  if (!control.shaping || control.shaping->frequency_hz) return control;
  const std::optional<NaturalMode> mode = first_flexible_mode(plant);
  if (!mode) {
    throw ControlError("control.shaping.mode",
                       "auto: the scene has no flexible mode (no oscillatory mode of `flexsim modes` is dominated by "
                       "an elastic coordinate): give the frequency in Hz");
  }
  constexpr double kTwoPi = 6.283185307179586477;
  control.shaping->frequency_hz = mode->omega_n / kTwoPi;
  if (!control.shaping->damping) control.shaping->damping = std::isnan(mode->zeta) ? 0.0 : mode->zeta;
  return control;
}

const char* coordinate_role(const Coordinates& m, const std::string& name) {
  const int i = m.find(name);
  if (i < 0) return "";
  const Coordinate& c = m.coords[i];
  switch (c.kind) {
    case CoordKind::R:
      return "orbit radius";
    case CoordKind::Theta:
      return "orbit angle";
    case CoordKind::PlatformPsi:
      return "libration";
    case CoordKind::Delta:
      return c.unit < 0 ? "platform bending" : "link bending";
    case CoordKind::Eps:
      return c.unit < 0 ? "platform axial" : "link axial";
    case CoordKind::Dx:
      return c.name == "s" ? "base position" : "joint offset";   // d_x of unit 1 on a platform is s
    case CoordKind::Dy:
      return "joint offset";
    case CoordKind::Alpha:
      return "slew angle";
    case CoordKind::UnitPsi:
      return "joint";
    case CoordKind::Length:
      return "deployment";
    case CoordKind::X:
    case CoordKind::Y:
    case CoordKind::Z:
      return "platform position";
    case CoordKind::Roll:
    case CoordKind::Yaw:
      return "libration";
    case CoordKind::Beta:
      return "joint";
    case CoordKind::Twist:
      return "link twist";
  }
  return "";
}

namespace {

/// A unit's bending mode along y_k (`along_z` false) or z_k: flap or lag by its joint axis (mode_label).
std::string bending_label(const SystemDesc& system, int unit, bool along_z) {
  const std::array<double, 3>& a = system.units[unit].joint.axis;   // planar: z
  const double in_plane = std::fabs(along_z ? a[1] : a[2]), along_axis = std::fabs(along_z ? a[2] : a[1]);
  const char* kind = in_plane > along_axis   ? "lag "
                     : along_axis > in_plane ? "flap "
                     : along_z               ? "bending z "
                                             : "bending y ";
  return kind + std::to_string(unit + 1);
}

}   // namespace

std::string mode_label(const NaturalMode& mode, const Coordinates& m, const SystemDesc& system) {
  if (mode.dominant.empty()) return "";
  const int i = m.find(mode.dominant.front().first);
  if (i < 0) return "";
  const Coordinate& c = m.coords[i];
  const bool w = c.name.find("_w_") != std::string::npos;   // delta_w_k_j, the platform's w_p
  const std::string k = std::to_string(c.unit + 1);
  switch (c.kind) {
    case CoordKind::R:
    case CoordKind::Theta:
      return "orbit";
    case CoordKind::X:
    case CoordKind::Y:
    case CoordKind::Z:
      return "platform translation";
    case CoordKind::PlatformPsi:
      return "pitch";
    case CoordKind::Roll:
    case CoordKind::Yaw:
      return "roll-yaw";
    case CoordKind::Delta:
      return c.unit < 0 ? (w ? "platform bending z" : "platform bending y") : bending_label(system, c.unit, w);
    case CoordKind::Eps:
      return c.unit < 0 ? "platform axial" : "axial " + k;
    case CoordKind::Dx:
    case CoordKind::Dy:
      return c.name == "s" ? "base" : "joint offset";
    case CoordKind::Alpha:
      return "slew " + k;
    case CoordKind::UnitPsi:
    case CoordKind::Beta:
      return "joint " + k;
    case CoordKind::Length:
      return "deployment " + k;
    case CoordKind::Twist:
      return "twist " + k;
  }
  return "";
}

bool elastic_coordinate(const Coordinates& m, const std::string& name) {
  const int i = m.find(name);
  if (i < 0) return false;
  const CoordKind k = m.coords[i].kind;
  return k == CoordKind::Delta || k == CoordKind::Eps || k == CoordKind::UnitPsi || k == CoordKind::Beta ||
         k == CoordKind::Twist;
}

}   // namespace flexsim
