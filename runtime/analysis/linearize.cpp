#include "flexsim/linearize.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <set>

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

/// The states x: every integrated coordinate and its rate but the orbit's (r and theta, and a
/// spatial orbit's z_1) when the orbit is held.
void select_states(const Plant& plant, bool hold_orbit, LinearModel* lm) {
  const Coordinates& m = plant.coordinates();
  const bool orbit = plant.spatial() && m.find("r") >= 0;   // a spatial orbit's D_1 = (r cos theta, r sin theta, z_1)
  const int ni = plant.n_integrated();
  std::vector<int> kept;
  for (int k = 0; k < ni; ++k) {
    const CoordKind kind = m.coords[m.integrated[k]].kind;
    const bool of_orbit = kind == CoordKind::R || kind == CoordKind::Theta || (orbit && kind == CoordKind::Z);
    if (hold_orbit && of_orbit) continue;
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

/// B: column j is d q''/d Q_j of the actuated coordinate j (rate rows; the position rows are 0).
/// q'' is affine in Q (M q'' = Q - F), so q''(Q + e_j) - q''(Q) is the column itself, exact but
/// for round-off, on either model's forward dynamics at the state (t, y).
void input_matrix(Plant& plant, double t, const std::vector<double>& y, LinearModel* lm) {
  const Coordinates& m = plant.coordinates();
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
  std::vector<double> q(m.n), qd(m.n), qdd0(m.n), qdd(m.n), lambda(m.specified.size());
  plant.full_state(t, y.data(), q.data(), qd.data());
  plant.accelerations(t, q.data(), qd.data(), qdd0.data(), lambda.data());
  for (std::size_t j = 0; j < act.size(); ++j) {
    const double Q0 = plant.input(act[j]);
    plant.set_input(act[j], Q0 + 1);
    plant.accelerations(t, q.data(), qd.data(), qdd.data(), lambda.data());
    plant.set_input(act[j], Q0);
    for (int r = 0; r < nx; ++r) {
      const int i = lm->state_index[r];
      if (i >= ni) lm->B(r, j) = qdd[m.integrated[i - ni]] - qdd0[m.integrated[i - ni]];
    }
  }
}

/// The physical outputs of the plant's model.
std::unique_ptr<OutputRows> output_rows(const Plant& plant) {
  if (plant.spatial()) return std::make_unique<OutputRows>(*plant.spatial());
  return std::make_unique<OutputRows>(plant.model());
}

}   // namespace

LinearModel linearize(Plant& plant, double t, const std::vector<double>& y, bool hold_orbit) {
  LinearModel lm;
  lm.t = t;
  select_states(plant, hold_orbit, &lm);
  const std::unique_ptr<OutputRows> obs = output_rows(plant);   // a fresh one: its energy reference is not used
  const std::vector<int> out_cols = select_outputs(*obs, &lm);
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
    const std::vector<double> row = obs->row(plant, t, yy.data());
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
  input_matrix(plant, t, y, &lm);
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
