#include "flexsim/modes.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "flexsim/linearize.hpp"

namespace flexsim {

std::vector<NaturalMode> natural_modes(Plant& plant) {
  const LinearModel lm = linearize(plant, 0.0, plant.initial_state(), true);
  std::vector<NaturalMode> out;
  if (lm.A.rows() == 0) return out;
  const Eigen::EigenSolver<Eigen::MatrixXd> es(lm.A, true);
  const Eigen::VectorXcd ev = es.eigenvalues();
  const std::vector<double> scale = plant.state_scale();
  const int np = static_cast<int>(lm.A.rows()) / 2;   // position components come first
  for (int i = 0; i < ev.size(); ++i) {
    if (!(ev[i].imag() > 1e-8)) continue;   // one of each conjugate pair
    NaturalMode mode;
    mode.omega = ev[i].imag();
    std::vector<double> share(np);
    for (int r = 0; r < np; ++r) share[r] = std::abs(es.eigenvectors()(r, i)) / scale[lm.state_index[r]];
    const double top = *std::max_element(share.begin(), share.end());
    std::vector<int> order(np);
    for (int r = 0; r < np; ++r) order[r] = r;
    std::sort(order.begin(), order.end(), [&](int a, int b) { return share[a] > share[b]; });
    for (int r : order) {
      if (share[r] >= 0.1 * top) mode.dominant.emplace_back(lm.states[r], share[r] / top);
    }
    out.push_back(mode);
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
