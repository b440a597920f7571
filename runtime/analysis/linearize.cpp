#include "flexsim/linearize.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "flexsim/forward_dynamics.hpp"
#include "flexsim/files.hpp"
#include "flexsim/json.hpp"
#include "flexsim/output_rows.hpp"

namespace flexsim {

namespace {

/// d g / d y_j at y by central differences at h and h/2 and one Richardson step:
/// (4 D(h/2) - D(h)) / 3, whose truncation error is O(h^4).
template <class G>
Eigen::VectorXd derivative(G&& g, std::vector<double>& y, int j, double h) {
  auto central = [&](double hh) {
    const double yj = y[j];
    y[j] = yj + hh;
    const Eigen::VectorXd gp = g(y);
    y[j] = yj - hh;
    const Eigen::VectorXd gm = g(y);
    y[j] = yj;
    return Eigen::VectorXd((gp - gm) / (2 * hh));
  };
  const Eigen::VectorXd d1 = central(h), d2 = central(h / 2);
  return (4 * d2 - d1) / 3;
}

/// The states x: every integrated coordinate and its rate but r and theta when the orbit is held.
void select_states(const Plant& plant, bool hold_orbit, LinearModel* lm) {
  const Model& m = plant.model();
  const int ni = plant.n_integrated();
  std::vector<int> kept;
  for (int k = 0; k < ni; ++k) {
    const CoordKind kind = m.coords[m.integrated[k]].kind;
    if (hold_orbit && (kind == CoordKind::R || kind == CoordKind::Theta)) continue;
    kept.push_back(k);
  }
  for (int k : kept) lm->state_index.push_back(k);
  for (int k : kept) lm->state_index.push_back(ni + k);
  for (int i : lm->state_index) lm->states.push_back(plant.state_name(i));
}

/// The outputs z: the physical CSV columns, without time, the orbit and the energy figures.
std::vector<int> select_outputs(const OutputRows& obs, LinearModel* lm) {
  const std::set<std::string> left_out = {"t", "orbits", "r", "theta", "energy", "energy_var_pct", "energy_residual"};
  std::vector<int> out_cols;
  for (std::size_t c = 0; c < obs.columns().size(); ++c) {
    if (!left_out.count(obs.columns()[c])) {
      out_cols.push_back(static_cast<int>(c));
      lm->outputs.push_back(obs.columns()[c]);
    }
  }
  return out_cols;
}

/// B: column j is d q''/d Q_j of the actuated coordinate j, from the factors of the last
/// evaluation left in the plant's workspace (rate rows; the position rows are 0).
void input_matrix(Plant& plant, LinearModel* lm) {
  const Model& m = plant.model();
  const int ni = plant.n_integrated();
  const int nx = static_cast<int>(lm->state_index.size());
  std::vector<int> act;
  for (int c : m.integrated) {
    if (m.coords[c].mode == CoordMode::Actuated) {
      act.push_back(c);
      lm->inputs.push_back(m.coords[c].name);
    }
  }
  lm->B = Eigen::MatrixXd::Zero(nx, static_cast<int>(act.size()));
  std::vector<double> Q(m.n, 0.0), qdd(m.n), lambda(m.specified.size());
  for (std::size_t j = 0; j < act.size(); ++j) {
    Q[act[j]] = 1;
    solve_accelerations(m, plant.workspace(), Q.data(), false, nullptr, qdd.data(), lambda.data());
    Q[act[j]] = 0;
    for (int r = 0; r < nx; ++r) {
      const int i = lm->state_index[r];
      if (i >= ni) lm->B(r, j) = qdd[m.integrated[i - ni]];
    }
  }
}

}   // namespace

LinearModel linearize(Plant& plant, double t, const std::vector<double>& y, bool hold_orbit) {
  LinearModel lm;
  lm.t = t;
  select_states(plant, hold_orbit, &lm);
  OutputRows obs(plant.model());   // a fresh one: its energy reference is not used
  const std::vector<int> out_cols = select_outputs(obs, &lm);
  const int nx = static_cast<int>(lm.state_index.size());
  const int nz = static_cast<int>(out_cols.size());

  // x' = f(x) and z = g(x), the integrated state's other components held at y
  std::vector<double> ydot(plant.size());
  auto f = [&](const std::vector<double>& yy) {
    plant.rhs(t, yy.data(), ydot.data());
    Eigen::VectorXd v(nx);
    for (int r = 0; r < nx; ++r) v[r] = ydot[lm.state_index[r]];
    return v;
  };
  auto z = [&](const std::vector<double>& yy) {
    const std::vector<double> row = obs.row(plant, t, yy.data());
    Eigen::VectorXd v(nz);
    for (int r = 0; r < nz; ++r) v[r] = row[out_cols[r]];
    return v;
  };

  // A = df/dx, C = dg/dx
  std::vector<double> yy(y);
  const std::vector<double> scale = plant.state_scale();
  lm.A.resize(nx, nx);
  lm.C.resize(nz, nx);
  lm.x0.resize(nx);
  for (int c = 0; c < nx; ++c) {
    const int j = lm.state_index[c];
    lm.x0[c] = y[j];
    // h: 1e-4 of the component's nominal size (or of its value): truncation O(h^4) and
    // rounding O(eps / h) both stay near 1e-12 relative
    const double h = 1e-4 * std::max(scale[j], std::fabs(y[j]));
    lm.A.col(c) = derivative(f, yy, j, h);
    lm.C.col(c) = derivative(z, yy, j, h);
  }
  lm.f0 = f(yy);
  // B from the factors f(yy) has just left in the workspace, before z, whose energy evaluation
  // reruns the kinematics
  input_matrix(plant, &lm);
  lm.z0 = z(yy);
  lm.D = Eigen::MatrixXd::Zero(nz, static_cast<int>(lm.inputs.size()));
  return lm;
}

}   // namespace flexsim

namespace flexsim {

namespace {

/// %.17g reads back bit for bit (the number rule of timeseries.csv, run_folder.cpp).
std::string matrix_csv(const Eigen::MatrixXd& M) {
  std::string s;
  if (M.cols() == 0) return s;
  char buf[32];
  for (int r = 0; r < M.rows(); ++r) {
    for (int c = 0; c < M.cols(); ++c) {
      std::snprintf(buf, sizeof buf, "%s%.17g", c ? "," : "", M(r, c));
      s += buf;
    }
    s += "\n";
  }
  return s;
}

std::vector<double> values(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

}   // namespace

void write_linear_model(const LinearModel& lm, const std::string& dir) {
  std::filesystem::create_directories(dir);
  const std::filesystem::path d(dir);
  write_file_atomic((d / "A.csv").string(), matrix_csv(lm.A));
  write_file_atomic((d / "B.csv").string(), matrix_csv(lm.B));
  write_file_atomic((d / "C.csv").string(), matrix_csv(lm.C));
  write_file_atomic((d / "D.csv").string(), matrix_csv(lm.D));
  const Json names = {{"t", lm.t},           {"states", lm.states}, {"inputs", lm.inputs}, {"outputs", lm.outputs},
                      {"x0", values(lm.x0)}, {"f0", values(lm.f0)}, {"z0", values(lm.z0)}};
  write_file_atomic((d / "names.json").string(), json_text(names));
}

}   // namespace flexsim
