// Vibration suppression (control.vibration; docs/control.md "Vibration suppression"): an LQR on
// the flexible coordinates beside the feedback linearization of the rigid ones (control.hpp).
//
// The design: the plant with the feedback linearization acting is linearized (linearize.hpp) at
// t = 0 about the design point y*: the scene's initial state with every controlled coordinate at
// its desired value and rate, every elastic coordinate (elastic_coordinate) and rate at zero but
// a planar flexible joint's psi_k, which takes its undeflected value.  On x = y - y*,
//
//   x' = A_cl x + B v,      v = -K x,      K = R^-1 B^T P,      P from the CARE (riccati.hpp),
//
// v the inputs added to the controller's on its controlled coordinates (B: those columns).  The
// weights are of the states and inputs in their nominal sizes (Plant::state_scale s_i, and an
// input's u_j = s_rate(c_j) / |B_cj,j|, the input that changes its own coordinate's rate by its
// nominal size in a second): Q = diag(q / s_i^2 for an elastic coordinate, q_rate / s_i^2 for its
// rate, 0 for a rigid one), R = diag(r / u_j^2).  The rigid states are not weighted, the
// feedback linearization already places them, but K reads them: x of a controlled coordinate is
// its error from the desired motion, q - q_d(t) - (q* - q_d(0)); a planar flexible joint's
// absolute psi_k follows the desired pitch and slew angles of its chain the same way.
//
// type rate_feedback (docs/control.md "Rate feedback") has the same design point, model and
// v = -K x, with K fixed by the law instead of the CARE: on the input of each controlled
// alpha_k whose unit bends (a rigid joint),
//
//   v_k = G dM_k/dt,      M_k = EI_k(0) v_k''(0) = EI_k(0) / l_k^2 sum_j phi_j''(0) delta_kj,
//
// M_k the moment the unit's root exerts on its joint (J alpha_k'' = u_k + M_k on the hub), the
// output collocated with u_k: the free hub's u_k -> -M_k' is positive real, so G >= 0 damps.
// On a flexible joint u_k drives the rotor, whose only other moment is the spring's: there
// M_k = K_k beta_k (beta_k' = psi_k' - eta_k', linear in q'), the link's root moment left out.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "flexsim/control.hpp"
#include "flexsim/json.hpp"
#include "flexsim/linearize.hpp"
#include "flexsim/modes.hpp"
#include "flexsim/plant.hpp"

namespace flexsim {

/// The damping ratio below which an elastic mode is lightly damped (VibrationControl::lightly_damped).
constexpr double kLightDamping = 0.1;

/// Whether a plant has a coordinate the LQR can weight (elastic_coordinate, integrated).
bool has_elastic_coordinate(const Coordinates& c);

class VibrationControl {
 public:
  /// Designs on `plant`, whose extra_forces apply ctl (and nothing else); throws ControlError
  /// (key control.vibration) without an elastic coordinate, without a stabilizing solution
  /// (LQR), without a controlled joint of a bending unit or on a spatial flexible joint (rate feedback).
  /// own_model: `plant` is the controller's own model (control.model), vibration.json's design_model.
  VibrationControl(Plant& plant, const Controller& ctl, const VibrationDesc& desc, bool own_model = false);

  /// Adds v = -K x to Q at (t, q, q') of all coordinates; allocates nothing.
  void apply(double t, const double* q, const double* qd, double* Q);

  const LinearModel& model() const { return lm_; }   ///< A_cl and B of the design
  const Eigen::MatrixXd& gain() const { return K_; }
  const Eigen::MatrixXd& riccati() const { return P_; }
  const Eigen::MatrixXd& Q() const { return Qw_; }
  const Eigen::MatrixXd& R() const { return Rw_; }
  /// The roots of A_cl (feedback linearization alone) and of A_cl - B K (with the LQR).
  const ModeReport& open_modes() const { return open_; }
  const ModeReport& closed_modes() const { return closed_; }
  /// The elastic modes the LQR is for: the oscillatory roots of A_cl with an elastic coordinate
  /// at half the largest share of the eigenvector or more (NaturalMode::dominant) and a damping
  /// ratio below kLightDamping, by ascending frequency, each with its root of A_cl - B K (the
  /// nearest in the complex plane).  The first is the first flexible mode.
  std::vector<std::pair<const NaturalMode*, const NaturalMode*>> lightly_damped() const;
  /// vibration.json: weights (or the gain), K, the roots before and after with their damping ratios.
  Json json() const;
  /// run.json's control.vibration: the type, its weights or gain, the lightly damped modes.
  Json gist() const;

 private:
  void design_lqr(const std::vector<double>& scale, const Eigen::VectorXd& u);   // K_, P_, Rw_
  void design_rate_feedback(const Model& m, const std::vector<double>& qs);   // K_ at the design's lengths
  /// beta_k' of the flexible joint of `body` as a row over the states (zero on the positions)
  Eigen::RowVectorXd joint_deflection_rate_row(const Model& m, int body, const std::vector<double>& qs) const;
  const Controller& ctl_;
  const Coordinates& coords_;
  VibrationDesc desc_;
  bool own_model_;
  LinearModel lm_;
  Eigen::MatrixXd K_, P_, Qw_, Rw_;
  ModeReport open_, closed_;
  std::vector<int> coord_;   // state r -> plant coordinate
  std::vector<std::vector<int>> follow_;   // state r -> the targets whose desired motion moves its reference
  std::vector<int> input_;   // input j -> plant coordinate
  Eigen::VectorXd ref_, x_, v_;   // q* / q'* of each state, and apply()'s
};

/// Designs the law on the plant as it is first (its extra_forces: the controller's), or on `own`
/// (control.model's plant, the same coordinates) with those extra_forces given to it, and sets it
/// beside the controller (Controller::set_beside: the controller's input is then u_fl + v, limited
/// at u_max).  The returned object must outlive the controller's use.
std::unique_ptr<VibrationControl> add_vibration(Plant& plant, Controller& ctl, const VibrationDesc& desc,
                                                Plant* own = nullptr);

/// A plant's closed loop (`flexsim linearize --closed-loop`, `modes --closed-loop`): the scene's
/// controller on its extra_forces, and the LQR after it when control has a vibration section.
/// Throws ControlError as they do.
struct ClosedLoop {
  std::unique_ptr<Controller> controller;
  std::unique_ptr<VibrationControl> vibration;
};
ClosedLoop close_loop(Plant& plant, const ControlDesc& control);

}   // namespace flexsim
