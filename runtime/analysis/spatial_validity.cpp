// The validity checks' measures on the spatial model (validity.hpp): its flexible units and platform,
// their spin across their axis against the first bending frequency of each plane, and their combined
// slope, deflection and twist at a unit's tip or the platform's ends.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "flexsim/validity.hpp"

namespace flexsim {

namespace {

using spatial::Vec3;

std::string unit_name(const spatial::Flex& f) { return "unit_" + std::to_string(f.unit + 1); }

/// A unit's length at q: l (length_k) of a telescopic body, L of a fixed one.
double unit_length(const spatial::Flex& f, const double* q) { return f.tele ? q[f.z0] : f.params.L; }

/// The smallest omega^2 with K v = omega^2 M v on the modes [first, first + count) of eta
/// (M's rows and columns offset by `rigid`, K's not); 0 for no modes.
double lowest_omega(const Eigen::MatrixXd& M, const Eigen::MatrixXd& K, int rigid, int first, int count) {
  if (count == 0) return 0;
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(
      K.block(first, first, count, count), M.block(rigid + first, rigid + first, count, count), Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, es.eigenvalues().minCoeff()));
}

/// The payload's rotary inertia I at unit f's tip (the Fixed node after its body; none: zero),
/// which turns with the tip angles theta = dtheta eta: dtheta^T I dtheta on the modes.
Eigen::Matrix3d payload_inertia(const spatial::Model& m, const spatial::Flex& f) {
  const std::size_t next = f.node + 1;
  if (next < m.nodes.size() && m.nodes[next].type == spatial::Node::Fixed && m.nodes[next].coord < 0 &&
      m.nodes[next].mass == 0)
    return m.nodes[next].I;
  return Eigen::Matrix3d::Zero();
}

}   // namespace

std::array<double, 2> first_bending_frequencies(const spatial::Model& m, int flex, const double* q) {
  Eigen::MatrixXd M, K;
  int rigid = 6, nv = 0, nw = 0;   // M's rigid rows before the modes: omega, v (a telescopic body: and l)
  if (flex < 0) {
    const spatial::PlatformFlex& p = m.platform;
    nv = p.nv, nw = p.nw;
    const int n = p.kernel->n;
    std::vector<double> eta(p.size(), 0.0), Kd(p.size());
    M.setZero(n, n);
    p.kernel->mass(p.params, eta.data(), M.data());
    p.kernel->stiffness(p.params, Kd.data());
    K = Eigen::Map<Eigen::VectorXd>(Kd.data(), p.size()).asDiagonal();
  } else {
    const spatial::Flex& f = m.flex[flex];
    nv = f.nv, nw = f.nw;
    const int me = f.size();
    std::vector<double> z(f.nz(), 0.0), dtheta(3 * f.nz()), J, dJ, dK(me * me), zero(f.nz(), 0.0);
    double r[3], rdd[3], theta[3], thetadd[3];
    K.setZero(me, me);
    if (f.tele) {
      rigid = 7;
      z[0] = unit_length(f, q);
      J.resize(f.tele->n_integrals), dJ.resize(f.tele->n_integrals);
      f.tele->integrals(f.tele_params, z[0], J.data(), dJ.data());
      M.setZero(f.tele->n, f.tele->n);
      f.tele->mass(f.tele_params, z.data(), J.data(), M.data());
      f.tele->stiffness(f.tele_params, z.data(), J.data(), dJ.data(), K.data(), dK.data());
      std::vector<double> Jr(3 * f.nz());
      f.tele->tip(f.tele_params, 0, z.data(), zero.data(), r, Jr.data(), rdd, theta, dtheta.data(), thetadd);
      dtheta.erase(dtheta.begin(), dtheta.begin() + 3);   // the l column
    } else {
      std::vector<double> Kd(me), Jr(3 * me);
      M.setZero(f.kernel->n, f.kernel->n);
      f.kernel->mass(f.params, z.data(), M.data());
      f.kernel->stiffness(f.params, Kd.data());
      K = Eigen::Map<Eigen::VectorXd>(Kd.data(), me).asDiagonal();
      f.kernel->tip(f.params, 0, z.data(), zero.data(), r, Jr.data(), rdd, theta, dtheta.data());
    }
    const Eigen::Map<const Eigen::MatrixXd> T(dtheta.data(), 3, me);
    M.bottomRightCorner(me, me) += T.transpose() * payload_inertia(m, f) * T;
  }
  return {lowest_omega(M, K, rigid, 0, nv), lowest_omega(M, K, rigid, nv, nw)};
}

namespace {

/// The spatial model's members: its flexible units (Model::flex) and platform (index -1).
class SpatialMembers final : public ValidityModel {
 public:
  explicit SpatialMembers(const spatial::Model& m) : ValidityModel(m, m.desc), m_(m), ws_(m), qdd_(m.n) {
    spin_quantity = "|omega across the axis| / omega_1 (the lower plane's)";
    slope_quantity = "sqrt(v'^2 + w'^2) (rad) at a unit's tip or the platform's ends";
    deflection_quantity = "sqrt(v^2 + w^2) at the tip / length (platform: at its ends / half length)";
    if (m.platform.kernel) add(-1, "platform", m.platform.stiffening, false);
    for (int i = 0; i < static_cast<int>(m.flex.size()); ++i) {
      const spatial::Flex& f = m.flex[i];
      if (f.nv + f.nw > 0) add(i, unit_name(f), f.stiffening, f.nt > 0);
    }
  }
  void spin(Plant& plant, std::vector<double>* fraction) override;
  void shape(Plant& plant, std::vector<double>* slope, std::vector<double>* deflection,
             std::vector<double>* twist) override;

 private:
  void add(int flex, const std::string& name, bool stiffened, bool twists) {
    flex_.push_back(flex);
    flexible.push_back(name);
    if (!stiffened) {
      spin_flex_.push_back(flex);
      spinning.push_back(name);
    }
    if (twists) twisting.push_back(name);
  }
  const spatial::Model& m_;
  spatial::Workspace ws_;   // the outward pass's body velocities at the row
  std::vector<double> qdd_;
  std::vector<int> flex_, spin_flex_;   // the members (index in Model::flex, -1 the platform)
  std::vector<double> freq_l_, freq_;   // per member of spin_flex_: the length of the cached omega_1
};

void SpatialMembers::spin(Plant& plant, std::vector<double>* fraction) {
  const double* q = plant.q().data();
  spatial::forward_dynamics(m_, ws_, q, plant.qd().data(), nullptr, nullptr, qdd_.data(), nullptr);
  freq_l_.resize(spin_flex_.size(), NAN), freq_.resize(spin_flex_.size(), 0);
  for (std::size_t i = 0; i < spin_flex_.size(); ++i) {
    const int k = spin_flex_[i];
    const double l = k < 0 ? m_.platform.params.L : unit_length(m_.flex[k], q);
    if (!(l == freq_l_[i])) {   // omega_1 at the current length, once per length
      const std::array<double, 2> w = first_bending_frequencies(m_, k, q);
      freq_[i] = w[0] > 0 && w[1] > 0 ? std::min(w[0], w[1]) : std::max(w[0], w[1]);
      freq_l_[i] = l;
    }
    // the inertial rate of the member's frame, own axes (x along the beam): its y and z
    // components load the beam centrifugally (the planar psi' is the z one)
    const Vec3& w = k < 0 ? ws_.root.w : ws_.nodes[m_.flex[k].node].w;
    fraction->push_back(std::hypot(w[1], w[2]) / freq_[i]);
  }
}

void SpatialMembers::shape(Plant& plant, std::vector<double>* slopes, std::vector<double>* deflections,
                           std::vector<double>* twists) {
  const double* q = plant.q().data();
  for (int k : flex_) {
    double slope = 0, defl = 0;
    Vec3 r, theta;
    if (k < 0) {   // the ends: v, w and v', w' of the platform's axis there
      const spatial::PlatformFlex& p = m_.platform;
      constexpr int kMax = generated::kMaxSpatialPlatformModes + generated::kMaxSpatialPlatformModesW;
      double J[3 * kMax], dtheta[3 * kMax], J_s[3 * kMax], dtheta_s[3 * kMax], rate[kMax] = {};
      Vec3 rdd, r_s, r_ss, theta_s, theta_ss;
      const double L = p.params.L;
      for (double x : {0.5 * L, -0.5 * L}) {
        p.kernel->point(p.params, p.stiffening ? 1 : 0, x, q + p.eta0, rate, r.data(), J, rdd.data(), theta.data(),
                        dtheta, r_s.data(), r_ss.data(), J_s, theta_s.data(), theta_ss.data(), dtheta_s);
        slope = std::max(slope, std::hypot(theta[0], theta[1]));
        defl = std::max(defl, std::hypot(r[1], r[2]) / (0.5 * L));
      }
    } else {   // the tip: theta = (v'(l), w'(l), tau(l)), r = (l - c(l), v(l), w(l))
      const spatial::Flex& f = m_.flex[k];
      spatial::Mat3 E;
      theta = spatial::flex_tip_frame(f, q, r, E);
      slope = std::hypot(theta[0], theta[1]);
      defl = std::hypot(r[1], r[2]) / unit_length(f, q);
      if (f.nt > 0) twists->push_back(std::fabs(theta[2]));
    }
    slopes->push_back(slope);
    deflections->push_back(defl);
  }
}

}   // namespace

std::unique_ptr<ValidityModel> validity_model(const spatial::Model& m) { return std::make_unique<SpatialMembers>(m); }

}   // namespace flexsim
