#include "flexsim/modes.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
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

ModeReport mode_report(Plant& plant) {
  return mode_report(linearize(plant, 0.0, plant.initial_state(), true), plant.state_scale());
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

bool elastic_coordinate(const Coordinates& m, const std::string& name) {
  const int i = m.find(name);
  if (i < 0) return false;
  const CoordKind k = m.coords[i].kind;
  return k == CoordKind::Delta || k == CoordKind::Eps || k == CoordKind::UnitPsi || k == CoordKind::Beta ||
         k == CoordKind::Twist;
}

}   // namespace flexsim
