#include "flexsim/modes.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace flexsim {

Eigen::MatrixXd state_jacobian(Plant& plant, double t, const std::vector<double>& y, bool hold_orbit,
                               std::vector<int>* kept_out) {
  const Model& m = plant.model();
  const int ni = plant.n_integrated();
  std::vector<int> kept;
  for (int k = 0; k < ni; ++k) {
    const CoordKind kind = m.coords[m.integrated[k]].kind;
    if (hold_orbit && (kind == CoordKind::R || kind == CoordKind::Theta)) continue;
    kept.push_back(k);
  }
  const int nk = static_cast<int>(kept.size());
  std::vector<int> comps;   // state components: positions then rates
  for (int k : kept) comps.push_back(k);
  for (int k : kept) comps.push_back(ni + k);
  const std::vector<double> scale = plant.state_scale();
  Eigen::MatrixXd Jac(2 * nk, 2 * nk);
  std::vector<double> yp(y), fp(plant.size()), fm(plant.size());
  for (int c = 0; c < 2 * nk; ++c) {
    const int j = comps[c];
    const double h = 1e-5 * std::max(scale[j], std::fabs(y[j]));
    yp[j] = y[j] + h;
    plant.rhs(t, yp.data(), fp.data());
    yp[j] = y[j] - h;
    plant.rhs(t, yp.data(), fm.data());
    yp[j] = y[j];
    for (int r = 0; r < 2 * nk; ++r) Jac(r, c) = (fp[comps[r]] - fm[comps[r]]) / (2 * h);
  }
  if (kept_out) *kept_out = kept;
  return Jac;
}

std::vector<double> natural_frequencies(Plant& plant) {
  const std::vector<double> y0 = plant.initial_state();
  const Eigen::MatrixXd Jac = state_jacobian(plant, 0.0, y0, true);
  std::vector<double> out;
  if (Jac.rows() == 0) return out;
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(Jac, false).eigenvalues();
  for (int i = 0; i < ev.size(); ++i) {
    // one of each conjugate pair; real eigenvalues (divergence, rigid-body drift) have none
    if (ev[i].imag() > 1e-8) out.push_back(ev[i].imag());
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace flexsim
