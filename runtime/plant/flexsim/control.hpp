// Feedback-linearization control of the rigid degrees of freedom (the paper's Section V,
// Eqs. 39-47; MODEL.md §5).
//
// The controller is designed on the rigid model — the same scene with every modal coordinate
// left out and every joint rigid: the planar Model from the generated rigid kernels, or the
// spatial recursion's (RigidModel, one class each) — and applied to the full flexible plant.
// On the rigid model, with the specified coordinates' multipliers eliminated (Eq. 40), the
// controlled accelerations are affine in the inputs u (Eq. 43):
//
//   q''_c = -F'_rc + Q'_dr,c u,
//   F'_rc    = -q''_c at u = 0                     (one O(N) forward dynamics)
//   Q'_dr,c  = d q''_c / d u                       (one O(N) solve per controlled coordinate:
//                                                   planar, from that evaluation's factors;
//                                                   spatial, a recursion at rest, no field)
//
// and u = Q'_dr,c^{-1} { F'_rc + q''_d + K_v (q'_d - q'_c) + K_p (q_d - q_c) }  (Eq. 47), from
// the plant's measured rigid coordinates (state feedback).  Critically damped gains for a 2 %
// settling time t_s: omega = 5.8335 / t_s, K_p = omega^2, K_v = 2 omega.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "flexsim/model.hpp"
#include "flexsim/shaping.hpp"

namespace flexsim {

namespace spatial {
struct Model;
}
class Plant;

struct ControlTarget {
  std::string coordinate;   ///< controllable_coordinates(): pitch, [roll, yaw,] s, alpha_k, length_k
  CoordSpec desired;   ///< q_d(t): initial value and sine ramps (radians; pitch: the desired pitch)
  double settling_time = 0;   ///< 2 % settling time (s); 0: use the scene's
  double kp = 0, kv = 0;   ///< explicit gains (both > 0), overriding the settling time
  double u_max = std::numeric_limits<double>::infinity();   ///< actuator limit |u| <= u_max
};

/// Standard deviations of the measurement noise (radians, rad/s, m, m/s), from a seed.
struct MeasurementNoise {
  std::uint64_t seed = 0;
  double angle = 0, rate_angle = 0, length = 0, rate_length = 0;
};

/// The control loop's options (control_loop.hpp, docs/control.md): the scene's
/// control.sample_period, .delay, .noise, .model and the targets' rate_max; the defaults are
/// the continuous loop of the Controller alone.
struct ControlLoopDesc {
  double sample_period = 0;   ///< h (s); 0: continuous feedback
  double delay = 0;   ///< d (s), a multiple of h
  std::optional<MeasurementNoise> noise;
  std::vector<double> rate_max;   ///< per target (ControlDesc::targets order); empty: none
  /// The controller's own model: the scene with control.model's changes (absent: the plant's).
  std::optional<SystemDesc> model;
  bool sampled() const { return sample_period > 0; }
};

/// control.vibration: an LQR on the flexible coordinates, or a rate feedback of each flexible
/// unit's root bending moment on its joint, beside the feedback linearization
/// (flexsim/vibration.hpp; docs/control.md "Vibration suppression", "Rate feedback").  The LQR's
/// weights are of the states and inputs normalized by their nominal sizes (vibration.hpp).
struct VibrationDesc {
  enum class Type { Lqr, RateFeedback };
  Type type = Type::Lqr;
  double q = 100;   ///< LQR: weight of a flexible coordinate's deviation
  double q_rate = 100;   ///< LQR: weight of a flexible coordinate's rate
  double r = 1;   ///< LQR: weight of an input
  double gain = 0;   ///< rate feedback: G (s), u_k += G dM_k/dt
};

struct ControlDesc {
  double settling_time = 0;   ///< 2 % settling time of every target without its own
  std::vector<ControlTarget> targets;
  std::optional<ShapingDesc> shaping;   ///< input shaping of every target's desired profile (shaping.hpp)
  ControlLoopDesc loop;   ///< sampling, delay, noise, rate limits, the controller's model
  std::optional<VibrationDesc> vibration;   ///< none: the feedback linearization alone
};

/// A controller that cannot be built or evaluated (singular Q'_dr,c: what() names the time
/// and the coordinates).  key is the scene key for build errors.
class ControlError : public std::runtime_error {
 public:
  ControlError(std::string key, const std::string& why) : std::runtime_error(why), key(std::move(key)) {}
  std::string key;
};

/// Critically damped gains for a 2 % settling time: (K_p, K_v) = (omega^2, 2 omega), omega = 5.8335/t_s.
void critically_damped_gains(double settling_time, double* kp, double* kv);

/// What the controller asks of its rigid model: its coordinates, q'' with the specified
/// coordinates eliminated (flexsim::forward_dynamics's contract, without the multipliers), and
/// the response of q'' to a unit generalized force on one coordinate at that state,
/// d q'' / d Q_i (the constrained inverse mass matrix's column i).
class RigidModel {
 public:
  virtual ~RigidModel() = default;
  virtual const Coordinates& coordinates() const = 0;
  virtual void accelerations(const double* q, const double* qd, const double* Q, const double* qdd_spec,
                             double* qdd) = 0;
  /// At the configuration of the last accelerations() call.
  virtual void input_response(int i, double* qdd) = 0;
};

/// The rigid model of the plant's description (rigid_system): planar or spatial.
std::unique_ptr<RigidModel> planar_rigid_model(const SystemDesc& plant);
std::unique_ptr<RigidModel> spatial_rigid_model(const SystemDesc& plant);

class Controller {
 public:
  /// The plant's controlled coordinates must be actuated; throws ControlError otherwise.
  Controller(const Model& plant, const ControlDesc& desc);
  /// The same on a spatial plant: designed on the spatial rigid model.
  Controller(const spatial::Model& plant, const ControlDesc& desc);

  /// Adds the inputs of the controlled coordinates to Q (size plant.n) at (t, q, q'): each the
  /// actuator's whole input u = clip_{u_max}(u_fl + v), the feedback linearization's u_fl and
  /// what acts beside it on the same actuator (set_beside), from the same state and time.
  void apply(double t, const double* q, const double* qd, double* Q);

  /// What acts beside the feedback linearization on its actuators (control.vibration's v): adds
  /// v to Q at the controlled coordinates (plant_index), from (t, q, q').  apply() limits the sum.
  using Beside = std::function<void(double t, const double* q, const double* qd, double* Q)>;
  void set_beside(Beside beside) { beside_ = std::move(beside); }

  /// CSV columns: u_<name> for every target, then err_<name> = q_d - q_c (err_pitch_deg,
  /// err_roll_deg, err_yaw_deg and err_alpha_deg_k in degrees), and their values at an output
  /// state (which also counts the saturated outputs).
  std::vector<std::string> column_names() const;
  std::vector<double> column_values(double t, const double* q, const double* qd);

  /// Desired value, rate and acceleration of target j at t.
  void desired(int j, double t, double* q, double* qd, double* qdd) const;
  int n_targets() const { return static_cast<int>(names_.size()); }
  double omega(int j) const { return omega_[j]; }
  double kp(int j) const { return kp_[j]; }
  double kv(int j) const { return kv_[j]; }
  double u_max(int j) const { return umax_[j]; }
  /// The input of target j that the last apply() asked for, u_fl + v, before u_max clipped it.
  double demanded(int j) const { return u_lin_[j]; }
  /// Number of output rows at which target j was saturated, and the first such time.
  long saturated_count(int j) const { return sat_count_[j]; }
  double first_saturation(int j) const { return sat_first_[j]; }
  /// Sets those counters (a restarted run continues them); the controller holds no other state.
  void restore_saturation(int j, long count, double first) {
    sat_count_[j] = count;
    sat_first_[j] = first;
  }
  int plant_index(int j) const { return plant_idx_[j]; }
  /// The shaper's impulses (empty without shaping) and its description, frequency and damping given.
  const std::vector<Impulse>& shaper() const { return impulses_; }
  const std::optional<ShapingDesc>& shaping() const { return shaping_; }

 private:
  /// plant: its coordinates and description; n0 its orbit's mean motion (0 without an orbit).
  Controller(const Coordinates& plant, const SystemDesc& desc, double n0, std::unique_ptr<RigidModel> rigid,
             const ControlDesc& control);

  const Coordinates& plant_;
  std::unique_ptr<RigidModel> rigid_model_;
  const Coordinates& rigid_;   // its coordinates
  std::vector<int> to_plant_;   // rigid coordinate i -> plant coordinate index
  std::vector<int> plant_idx_, rigid_idx_;   // controlled coordinates
  std::vector<Profile> desired_;
  std::optional<ShapingDesc> shaping_;
  std::vector<Impulse> impulses_;
  std::vector<double> kp_, kv_, omega_, umax_, u_;
  std::vector<long> sat_count_;
  std::vector<double> sat_first_;
  std::vector<std::string> names_;
  std::vector<double> qr_, qdr_, Qr_, spec_, qdd0_, col_, v_;
  Beside beside_;
  // apply()'s matrices, sized once: an evaluation of the right-hand side allocates nothing
  Eigen::MatrixXd Qbar_, Qs_;
  Eigen::VectorXd rhs_, scale_, u_lin_;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
};

/// The scene's controller of a plant, planar or spatial (the one place that chooses the
/// Controller's constructor by the model's kind): designed on `own`'s model when given (the plant
/// of control.model's model, planar or spatial as the scene), else on the plant's own model.
/// Throws ControlError as the constructors.
std::unique_ptr<Controller> make_controller(const Plant& plant, const ControlDesc& desc, const Plant* own = nullptr);

}   // namespace flexsim
