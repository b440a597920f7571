// The spatial chain in DART 6.12: a RevoluteJoint and BodyNode pair a rod, the joint frame at the
// parent's tip (mT_ParentBodyToJoint) and at the rod's origin (mT_ChildBodyToJoint the identity),
// the axis z or y in it; Skeleton::computeForwardDynamics after setPositions and setVelocities
// (setForces once).  DART computes nothing again for a position or rate set to the value it
// already has, so the timed calls alternate two states (spatial_chain.hpp).
#include <dart/config.hpp>
#include <dart/dynamics/BodyNode.hpp>
#include <dart/dynamics/RevoluteJoint.hpp>
#include <dart/dynamics/Skeleton.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "spatial_chain.hpp"

namespace flexsim::bench::spatial {
namespace {

class DartChain : public PeerChain {
 public:
  DartChain(int n, double axial) : n_(n), skel_(dart::dynamics::Skeleton::create("spatial_chain")), out_(n, 0.0) {
    using namespace dart::dynamics;
    skel_->setGravity(Eigen::Vector3d::Zero());
    // Inertia(mass, centre of mass, moment of inertia about the centre of mass) in the body frame
    const Inertia rod(kRodMass, Eigen::Vector3d(kRodLength / 2, 0, 0),
                      Eigen::Vector3d(axial, kRodIcm, kRodIcm).asDiagonal());
    BodyNode* parent = nullptr;
    for (int k = 1; k <= n; ++k) {
      RevoluteJoint::Properties joint;
      joint.mName = "j" + std::to_string(k);
      joint.mAxis = joint_axis(k) == 'z' ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitY();
      joint.mT_ParentBodyToJoint = Eigen::Translation3d(k == 1 ? 0.0 : kRodLength, 0, 0);
      joint.mT_ChildBodyToJoint = Eigen::Isometry3d::Identity();
      BodyNode::Properties body;
      body.mName = "rod" + std::to_string(k);
      body.mInertia = rod;
      parent = skel_->createJointAndBodyNodePair<RevoluteJoint>(parent, joint, body).second;
    }
    if (skel_->getNumDofs() != static_cast<std::size_t>(n) || skel_->getNumBodyNodes() != static_cast<std::size_t>(n)) {
      throw std::runtime_error("dart: unexpected sizes");
    }
    for (int k = 0; k < n; ++k) {
      const BodyNode* b = skel_->getBodyNode(k);
      const auto* j = dynamic_cast<const RevoluteJoint*>(b->getParentJoint());
      if (!j || b->getIndexInSkeleton() != static_cast<std::size_t>(k) ||
          j->getIndexInSkeleton(0) != static_cast<std::size_t>(k) || b->getMass() != kRodMass ||
          j->getDampingCoefficient(0) != 0 || j->getSpringStiffness(0) != 0 || j->getCoulombFriction(0) != 0 ||
          j->getActuatorType() != Joint::FORCE) {
        throw std::runtime_error("dart: model differs from the chain at body " + std::to_string(k + 1));
      }
    }
  }

  std::string name() const override { return std::string("DART ") + DART_VERSION; }
  void set_torques(const std::vector<double>& tau) override {
    skel_->setForces(Eigen::Map<const Eigen::VectorXd>(tau.data(), n_));
  }
  void forward(const ChainState& s) override {
    skel_->setPositions(Eigen::Map<const Eigen::VectorXd>(s.q.data(), n_));
    skel_->setVelocities(Eigen::Map<const Eigen::VectorXd>(s.qd.data(), n_));
    skel_->computeForwardDynamics();
  }
  const std::vector<double>& qdd() override {
    Eigen::Map<Eigen::VectorXd>(out_.data(), n_) = skel_->getAccelerations();
    return out_;
  }
  double last_qdd() override { return skel_->getDof(n_ - 1)->getAcceleration(); }
  double residual(const std::vector<double>& a) override {   // no gravity: c = Coriolis and centrifugal
    const Eigen::VectorXd Ma = skel_->getMassMatrix() * Eigen::Map<const Eigen::VectorXd>(a.data(), n_);
    const Eigen::VectorXd& tau = skel_->getForces();
    return (Ma + skel_->getCoriolisForces() - tau).lpNorm<Eigen::Infinity>() /
           std::max(Ma.lpNorm<Eigen::Infinity>(), tau.lpNorm<Eigen::Infinity>());
  }
  double kinetic_energy() override { return skel_->computeKineticEnergy(); }

 private:
  int n_;
  dart::dynamics::SkeletonPtr skel_;
  std::vector<double> out_;
};

}   // namespace

std::unique_ptr<PeerChain> dart_chain(int n, double axial) { return std::make_unique<DartChain>(n, axial); }

}   // namespace flexsim::bench::spatial
