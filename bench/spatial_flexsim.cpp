// The spatial chain in flexsim: bench::spatial_rigid_chain (chains.cpp) built by
// spatial::Model::build; spatial::forward_dynamics with the state's q and qd at the units' alpha
// (the accelerations only: no multipliers, nothing specified), and the dense long-double solve
// of the same model.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "chains.hpp"
#include "flexsim/spatial/dynamics.hpp"
#include "spatial_chain.hpp"

namespace flexsim::bench::spatial {
namespace {

namespace fs = flexsim::spatial;

fs::Model build_model(int n) {
  fs::Model m = fs::Model::build(spatial_rigid_chain(n, kRodMass, kRodLength));
  if (m.size() != n || !m.specified.empty()) throw std::runtime_error("flexsim: unexpected coordinates");
  for (int k = 0; k < n; ++k) {
    if (m.beta(k) != -1 || m.length(k) != -1) throw std::runtime_error("flexsim: unit " + std::to_string(k + 1));
  }
  return m;
}

/// What flexsim's recursion and its dense solve share: the model and the state in its coordinates.
class FlexsimCoordinates : public PeerChain {
 public:
  explicit FlexsimCoordinates(int n) : n_(n), m_(build_model(n)), q_(n), qd_(n), Q_(n), out_(n) {}
  void set_torques(const std::vector<double>& tau) override {
    for (int k = 0; k < n_; ++k) Q_[m_.alpha(k)] = tau[k];
  }
  double kinetic_energy() override { return fs::kinetic_energy(m_, q_.data(), qd_.data()); }

 protected:
  void load(const ChainState& s) {
    for (int k = 0; k < n_; ++k) {
      q_[m_.alpha(k)] = s.q[k];
      qd_[m_.alpha(k)] = s.qd[k];
    }
  }
  /// qdd in q's order to the joints' order.
  template <class T>
  const std::vector<double>& joints(const std::vector<T>& qdd) {
    for (int k = 0; k < n_; ++k) out_[k] = static_cast<double>(qdd[m_.alpha(k)]);
    return out_;
  }

  int n_;
  fs::Model m_;
  std::vector<double> q_, qd_, Q_, out_;
};

class FlexsimChain : public FlexsimCoordinates {
 public:
  explicit FlexsimChain(int n) : FlexsimCoordinates(n), ws_(m_), qdd_(n) {}

  std::string name() const override { return "flexsim"; }
  void forward(const ChainState& s) override {
    load(s);
    fs::forward_dynamics(m_, ws_, q_.data(), qd_.data(), Q_.data(), nullptr, qdd_.data(), nullptr);
  }
  const std::vector<double>& qdd() override { return joints(qdd_); }
  double last_qdd() override { return qdd_[m_.alpha(n_ - 1)]; }
  double residual(const std::vector<double>&) override { return NAN; }   // its equations: the dense solve's

 private:
  fs::Workspace ws_;
  std::vector<double> qdd_;
};

/// The dense long-double solve: the same model, M(q) q'' = Q - h(q, q') assembled from kinematics
/// of its own (spatial::dense_forward_dynamics), O(N^3).
class DenseChain : public FlexsimCoordinates {
 public:
  explicit DenseChain(int n) : FlexsimCoordinates(n), qdd_(n), M_(static_cast<size_t>(n) * n) {}

  std::string name() const override { return "flexsim dense"; }
  void forward(const ChainState& s) override {
    load(s);
    fs::dense_forward_dynamics(m_, q_.data(), qd_.data(), Q_.data(), nullptr, qdd_.data(), nullptr, M_.data());
  }
  const std::vector<double>& qdd() override { return joints(qdd_); }
  double last_qdd() override { return static_cast<double>(qdd_[m_.alpha(n_ - 1)]); }
  double residual(const std::vector<double>& a) override {
    // M qdd_dense = Q - h, so M a + h - Q = M (a - qdd_dense)
    long double r = 0, scale = 0;
    for (int i = 0; i < n_; ++i) {
      long double Ma = 0, Md = 0;
      for (int k = 0; k < n_; ++k) {
        const long double Mik = M_[static_cast<size_t>(m_.alpha(k)) * n_ + i];   // column-major
        Ma += Mik * a[k];
        Md += Mik * qdd_[m_.alpha(k)];
      }
      r = std::max(r, std::fabs(Ma - Md));
      scale = std::max({scale, std::fabs(Ma), static_cast<long double>(std::fabs(Q_[i]))});
    }
    return static_cast<double>(r / scale);
  }

 private:
  std::vector<long double> qdd_, M_;
};

}   // namespace

std::unique_ptr<PeerChain> flexsim_chain(int n) { return std::make_unique<FlexsimChain>(n); }

std::unique_ptr<PeerChain> flexsim_dense_chain(int n) { return std::make_unique<DenseChain>(n); }

}   // namespace flexsim::bench::spatial
