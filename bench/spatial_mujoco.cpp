// The spatial chain in MuJoCo 2.2: nested bodies with a hinge each; mj_forward after copying
// qpos and qvel (qfrc_applied holds the torques).
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "mjcf.hpp"
#include "spatial_chain.hpp"

namespace flexsim::bench::spatial {
namespace {

/// Body k's (k = 0..n-1) frame at joint k+1, rod along its x axis; at q = 0 the body frame is
/// the parent's tip frame, where the hinge axis is given.
std::string mjcf_body(int k, double axial) {
  std::ostringstream x;
  x.precision(17);
  x << "<body name=\"rod" << k + 1 << "\" pos=\"" << (k == 0 ? 0.0 : kRodLength) << " 0 0\">"
    << "<joint type=\"hinge\" axis=\"" << (joint_axis(k + 1) == 'z' ? "0 0 1" : "0 1 0")
    << "\" pos=\"0 0 0\" damping=\"0\" armature=\"0\"/>"
    << "<inertial pos=\"" << kRodLength / 2 << " 0 0\" mass=\"" << kRodMass << "\" diaginertia=\"" << axial << " "
    << kRodIcm << " " << kRodIcm << "\"/>";
  return x.str();
}

class MujocoChain : public PeerChain {
 public:
  MujocoChain(int n, double axial) : n_(n), out_(n, 0.0) {
    m_ = load_nested_mjcf("spatial_chain", n, [axial](int k) { return mjcf_body(k, axial); });
    d_ = mj_makeData(m_);
    if (m_->nv != n || m_->nq != n || m_->nbody != n + 1) throw std::runtime_error("mujoco: unexpected sizes");
    for (int b = 1; b <= n; ++b) {
      const double* I = m_->body_inertia + 3 * b;
      const double* ip = m_->body_ipos + 3 * b;
      const double* iq = m_->body_iquat + 4 * b;
      const double* ax = m_->jnt_axis + 3 * (b - 1);
      const bool z = joint_axis(b) == 'z';
      const bool ok = m_->body_mass[b] == kRodMass && std::fabs(I[0] - axial) <= 1e-15 && I[1] == kRodIcm &&
                      I[2] == kRodIcm && ip[0] == kRodLength / 2 && ip[1] == 0 && ip[2] == 0 && iq[0] == 1 &&
                      iq[1] == 0 && iq[2] == 0 && iq[3] == 0 && m_->jnt_type[b - 1] == mjJNT_HINGE &&
                      m_->jnt_bodyid[b - 1] == b && m_->dof_armature[b - 1] == 0 && m_->dof_damping[b - 1] == 0 &&
                      ax[0] == 0 && ax[1] == (z ? 0 : 1) && ax[2] == (z ? 1 : 0);
      if (!ok) throw std::runtime_error("mujoco: compiled model differs from the chain at body " + std::to_string(b));
    }
  }
  ~MujocoChain() override {
    mj_deleteData(d_);
    mj_deleteModel(m_);
  }
  MujocoChain(const MujocoChain&) = delete;
  MujocoChain& operator=(const MujocoChain&) = delete;

  std::string name() const override { return std::string("MuJoCo ") + mj_versionString(); }
  void set_torques(const std::vector<double>& tau) override { mju_copy(d_->qfrc_applied, tau.data(), n_); }
  void forward(const ChainState& s) override {
    mju_copy(d_->qpos, s.q.data(), n_);
    mju_copy(d_->qvel, s.qd.data(), n_);
    mj_forward(m_, d_);
  }
  const std::vector<double>& qdd() override {
    out_.assign(d_->qacc, d_->qacc + n_);
    return out_;
  }
  double last_qdd() override { return d_->qacc[n_ - 1]; }
  double residual(const std::vector<double>& a) override {   // qfrc_bias: c at mj_forward's state
    std::vector<double> Ma(n_);
    mj_mulM(m_, d_, Ma.data(), a.data());
    double r = 0, scale = 0;
    for (int k = 0; k < n_; ++k) {
      r = std::max(r, std::fabs(Ma[k] + d_->qfrc_bias[k] - d_->qfrc_applied[k]));
      scale = std::max({scale, std::fabs(Ma[k]), std::fabs(d_->qfrc_applied[k])});
    }
    return r / scale;
  }
  double kinetic_energy() override {   // 1/2 v^T M v from the composite-inertia M
    std::vector<double> Mv(n_);
    mj_mulM(m_, d_, Mv.data(), d_->qvel);
    double t = 0;
    for (int k = 0; k < n_; ++k) t += 0.5 * d_->qvel[k] * Mv[k];
    return t;
  }

 private:
  int n_;
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  std::vector<double> out_;
};

}   // namespace

std::unique_ptr<PeerChain> mujoco_chain(int n, double axial) { return std::make_unique<MujocoChain>(n, axial); }

}   // namespace flexsim::bench::spatial
