// The spatial rigid chain of issue 25 in flexsim and in the peers' engines (MuJoCo 2.2, Simbody
// 3.7, DART 6.12), for bench/peers_spatial_bench.cpp and tests/peers_spatial_test.cpp.
//
// N uniform rods (line masses of length L = 7.5 m and mass m = 200 kg along the body's x axis),
// rod 1 hinged at the origin, rod k hinged at the tip of rod k-1; joint k turns about the axis
// a_k of the parent's tip frame, z for odd k and y for even k (SPATIAL.md S3: C_k = C_{k-1}
// Rot(a_k, q_k), q_k relative); no joint mass, rotor, damping, gravity or contact; a generalized
// torque at every joint.  Each engine sits behind its own translation unit, so that no engine's
// headers (or Simbody's NDEBUG-sensitive layout) reach a caller.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "chains.hpp"

namespace flexsim::bench::spatial {

/// Joint k's axis (k = 1..N) in the parent's tip frame: 'z' for odd k, 'y' for even k.
char joint_axis(int k);

struct ChainState {
  std::vector<double> q, qd, tau;   // joint angles, rates, torques: size N, joint k at k-1
};

/// Issue 25's state: q_k = 0.1 sin k, qd_k = 0.2 cos k, tau_k = 10 sin 2k (k = 1..N).
ChainState issue_state(int n);
/// A second state (q_k + 0.05, qd_k - 0.03, the same torques) that the timed calls alternate
/// with the first: DART skips its kinematics when a joint's position is set to the value it has.
ChainState other_state(int n);

/// One engine's model of the chain: the state loaded, then one forward dynamics.
class PeerChain {
 public:
  virtual ~PeerChain() = default;
  /// The engine and its version, "MuJoCo 2.2.2".
  virtual std::string name() const = 0;
  /// Stores the torques once (each engine keeps them between calls).
  virtual void set_torques(const std::vector<double>& tau) = 0;
  /// Loads q and qd into the engine and computes the accelerations (the timed call).
  virtual void forward(const ChainState& s) = 0;
  /// The joint accelerations of the last forward(), joint k at k-1.
  virtual const std::vector<double>& qdd() = 0;
  /// The last joint's acceleration after forward(), without a copy (what a timed call keeps).
  virtual double last_qdd() = 0;
  /// |M qdd + c - tau| / max(|M qdd|, |tau|) (infinity norms) at the last forward()'s state: how
  /// well the accelerations qdd satisfy this engine's own equations of motion (its inverse
  /// dynamics), relative to the size of their terms.  flexsim's O(N) recursion: NaN (its
  /// equations are those of flexsim_dense_chain).
  virtual double residual(const std::vector<double>& qdd) = 0;
  /// 1/2 qd^T M qd at the last forward()'s state.
  virtual double kinetic_energy() = 0;
};

/// The chain in each engine; throws std::runtime_error if the engine's compiled model is not
/// the chain (sizes, mass properties, joint types and order).  flexsim's rods are line masses
/// (bench::spatial_rigid_chain, chains.cpp); a peer's have the inertia `axial` about their own
/// axis (kRodAxialFiller, or another value to measure its effect).
std::unique_ptr<PeerChain> flexsim_chain(int n);
std::unique_ptr<PeerChain> mujoco_chain(int n, double axial = kRodAxialFiller);
std::unique_ptr<PeerChain> simbody_chain(int n, double axial = kRodAxialFiller);
std::unique_ptr<PeerChain> dart_chain(int n, double axial = kRodAxialFiller);

/// flexsim's dense long-double solve (spatial::dense_forward_dynamics), O(N^3): 0.8 s at N = 200,
/// 150 s at N = 1000.
std::unique_ptr<PeerChain> flexsim_dense_chain(int n);

}   // namespace flexsim::bench::spatial
