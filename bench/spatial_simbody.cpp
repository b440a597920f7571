// The spatial chain in Simbody 3.7: a Pin mobilizer a joint (it turns about the common z axis of
// its F and M frames, so a y joint has both frames turned by -90 deg about x, taking z to y);
// realize(Stage::Acceleration) after setting Q and U (the torques are stored once in the state
// by Force::DiscreteForces).  Compiled with NDEBUG undefined (Debian's Simbody is built so, and
// the layout of SimTK::CacheEntryInfo depends on it).
#include <Simbody.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "spatial_chain.hpp"

namespace flexsim::bench::spatial {
namespace {

class SimbodyChain : public PeerChain {
 public:
  SimbodyChain(int n, double axial)
      : matter_(system_), forces_(system_), applied_(forces_, matter_), n_(n), out_(n, 0.0) {
    using namespace SimTK;
    const Vec3 com(kRodLength / 2, 0, 0);
    // MassProperties takes the inertia about the body origin (the joint), so shift it there
    const Body::Rigid rod(
        MassProperties(kRodMass, com, Inertia(axial, kRodIcm, kRodIcm).shiftFromMassCenter(com, kRodMass)));
    MobilizedBody parent = matter_.Ground();
    for (int k = 1; k <= n; ++k) {
      const Rotation z_to_axis(joint_axis(k) == 'z' ? 0.0 : -Pi / 2, XAxis);
      MobilizedBody::Pin pin(parent, Transform(z_to_axis, Vec3(k == 1 ? 0.0 : kRodLength, 0, 0)), rod,
                             Transform(z_to_axis, Vec3(0)));
      pins_.push_back(pin);
      parent = pin;
    }
    s_ = system_.realizeTopology();
    system_.realizeModel(s_);
    system_.realize(s_, Stage::Instance);   // mass properties are instance variables
    if (s_.getNQ() != n || s_.getNU() != n) throw std::runtime_error("simbody: unexpected sizes");
    for (int k = 0; k < n; ++k) {
      const MassProperties& mp = pins_[k].getBodyMassProperties(s_);
      const Vec3 moments = mp.calcCentralInertia().getMoments();
      if (pins_[k].getFirstQIndex(s_) != k || pins_[k].getFirstUIndex(s_) != k || mp.getMass() != kRodMass ||
          mp.getMassCenter() != com || std::fabs(moments[1] - kRodIcm) > 1e-12 ||
          std::fabs(moments[2] - kRodIcm) > 1e-12 || std::fabs(moments[0] - axial) > 1e-9) {
        throw std::runtime_error("simbody: model differs from the chain at body " + std::to_string(k + 1));
      }
    }
    q_.resize(n);
    u_.resize(n);
  }

  std::string name() const override {
    int major = 0, minor = 0, build = 0;
    SimTK_version_simbody(&major, &minor, &build);
    return "Simbody " + std::to_string(major) + "." + std::to_string(minor);
  }
  void set_torques(const std::vector<double>& tau) override {
    SimTK::Vector f(n_);
    for (int k = 0; k < n_; ++k) f[k] = tau[k];
    applied_.setAllMobilityForces(s_, f);
  }
  void forward(const ChainState& st) override {
    for (int k = 0; k < n_; ++k) {
      q_[k] = st.q[k];
      u_[k] = st.qd[k];
    }
    s_.updQ() = q_;
    s_.updU() = u_;
    system_.realize(s_, SimTK::Stage::Acceleration);
  }
  const std::vector<double>& qdd() override {
    const SimTK::Vector& ud = s_.getUDot();
    for (int k = 0; k < n_; ++k) out_[k] = ud[k];
    return out_;
  }
  double last_qdd() override { return s_.getUDot()[n_ - 1]; }
  double residual(const std::vector<double>& a) override {   // r = M a + c - tau (no body forces)
    const SimTK::Vector_<SimTK::SpatialVec> no_body_forces(matter_.getNumBodies(),
                                                           SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0)));
    const SimTK::Vector& tau = applied_.getAllMobilityForces(s_);
    SimTK::Vector udot(n_), r, Ma;
    for (int k = 0; k < n_; ++k) udot[k] = a[k];
    matter_.calcResidualForceIgnoringConstraints(s_, tau, no_body_forces, udot, r);
    matter_.multiplyByM(s_, udot, Ma);
    return r.normInf() / std::max(Ma.normInf(), tau.normInf());
  }
  double kinetic_energy() override { return matter_.calcKineticEnergy(s_); }

 private:
  SimTK::MultibodySystem system_;
  SimTK::SimbodyMatterSubsystem matter_;
  SimTK::GeneralForceSubsystem forces_;
  SimTK::Force::DiscreteForces applied_;
  std::vector<SimTK::MobilizedBody::Pin> pins_;
  SimTK::State s_;
  SimTK::Vector q_, u_;
  int n_;
  std::vector<double> out_;
};

}   // namespace

std::unique_ptr<PeerChain> simbody_chain(int n, double axial) { return std::make_unique<SimbodyChain>(n, axial); }

}   // namespace flexsim::bench::spatial
