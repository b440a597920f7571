// Validity guards: checks, at a run's output rows, that say when the run leaves what its model
// can do.  Each kind of check has one bound and is one warning when it holds (not one per row nor
// per member): the members or coordinates at which it held, its first time, its worst value, where
// and when, and the time it held (the intervals between its evaluations that end at one where it
// held: resolution output_dt) and that time's share of the run.
//
//   spin               |psi'| / omega_1 > 0.3 for a flexible member without geometric stiffening:
//                      psi' its inertial angular rate, omega_1 its first bending frequency at its
//                      current length (first_bending_frequency).  A member spinning at Omega
//                      stiffens by the centrifugal tension of its outboard material, about
//                      kappa Omega^2 on the first mode (kappa = 1.193, the Southwell coefficient
//                      of the uniform cantilever's first mode), which the paper's model leaves
//                      out: at Omega = 0.3 omega_1 that is 11 % of the bending stiffness
//                      omega_1^2 (5 % of the frequency), and at Omega = omega_1 the model's
//                      linear deflection has no restoring force left (docs/stress.md).
//   slope              |v'| > 0.1 rad where a member's first mode is steepest (a unit's tip, the
//                      platform's ends): the small-slope kinematics drop the foreshortening and
//                      write sin v' as v'; at 0.1 rad the curvature is off by (1 + v'^2)^1.5 - 1
//                      = 1.5 % and the dropped axial shortening of the tip, 0.58 e^2 / l on the
//                      first mode, is 4.2 % of the tip deflection e.
//   deflection         |e| / l > 0.1: a unit's tip deflection against its length (the platform's
//                      end deflection against its half length): the dropped shortening is then
//                      5.8 % of e.
//   control_bandwidth  omega_f / omega_c < 5: omega_c the fastest controlled coordinate's closed-loop
//                      pole, |s| of s^2 + K_v s + K_p = 0 (omega for critically damped
//                      gains), omega_f the lowest flexible mode (dominated by bending, axial or
//                      joint coordinates) of the controlled configuration: the plant with every
//                      controlled and specified coordinate locked at its current value,
//                      undeformed (natural_modes).  The controller is designed on the rigid model;
//                      a flexible mode within a factor 5 of its bandwidth is excited by its
//                      inputs and fed back through its measurements (the rule of thumb of
//                      flexible-structure control: bandwidth at least 5 below the first mode).
//                      Evaluated at the first row, at about 20 rows evenly spread over t_end and at
//                      t_end.
//   saturation         |u demanded| / u_max >= 1 for a controlled coordinate with a limit.
//   contact            members not attached to each other that pass through one another: the
//                      clearance of contact.hpp < 0 (the beams have no thickness; the model lets
//                      them pass).  Only scenes with such a pair are watched (contact.hpp).
//   limits             a free or actuated angle (pitch, alpha_k) beyond the limits_deg its scene
//                      gives it: the degrees by which it is outside [lo, hi] > 0 (a specified
//                      or desired profile that leaves them is refused when the scene loads).
//   error_estimate     added by the error estimate (error_estimate.hpp) when the largest relative
//                      difference exceeds 1 %.
// The checks run at output rows only, on the kinematics the output row has just computed: no cost
// per integrator step.
#pragma once

#include <string>
#include <vector>

#include "flexsim/contact.hpp"
#include "flexsim/control.hpp"
#include "flexsim/json.hpp"
#include "flexsim/plant.hpp"

namespace flexsim {

/// First bending frequency (rad/s) of body `body` with its frame held: a unit clamped at its
/// root at its current length (with its payload), the platform free-free.  From the model's own
/// transverse-mode mass block M_dd and elastic stiffness K (the generated kernels at the
/// workspace's q~, after kinematics()): the smallest omega with K v = omega^2 M_dd v.  0 for a
/// body without transverse modes.
double first_bending_frequency(const Model& m, Workspace& ws, int body);

/// Whether a flexible member carries geometric stiffening (MODEL.md §2a: `stiffening: true` on
/// one of the body's members).  The spin check skips a stiffened member.
bool member_stiffened(const Model& m, int body);

struct Warning {
  std::string
      kind;   ///< spin | slope | deflection | control_bandwidth | saturation | contact | limits | error_estimate
  std::string subject;   ///< where the worst value was: platform, unit_k, a controlled coordinate, a CSV column
  std::vector<std::string> subjects;   ///< every member or coordinate at which the check held
  std::string quantity;   ///< what `worst` and `bound` measure
  double bound = 0;
  bool below = false;   ///< the check holds when the value falls below the bound (control_bandwidth)
  std::string why;
  // the record: over the rows at which the check held (rows > 0: a warning)
  long rows = 0;
  double first_t = 0, worst = 0, worst_t = 0, duration = 0;
  // over every row checked: how close it came
  long checked = 0;
  double extreme = 0, extreme_t = 0;
  std::string extreme_subject;
  double last_t = -1;   ///< the last evaluation (-1: none)

  std::string message(double t_span) const;   ///< one line for stderr (t_span 0: without the time it held)
  Json json(double t_span) const;   ///< run.json's entry (docs/outputs.md)
};

class ValidityGuards {
 public:
  ValidityGuards(const Model& m, const Controller* controller, double t_end, double output_dt);
  ValidityGuards(const ValidityGuards&) = delete;
  ValidityGuards& operator=(const ValidityGuards&) = delete;

  /// At an output row at t, after OutputRows::row() has run the kinematics into the plant's
  /// workspace; `controller` has just evaluated its inputs there (Controller::column_values).
  void at_row(Plant& plant, double t, const Controller* controller);
  /// Every check of the scene, whether or not it held.
  const std::vector<Warning>& checks() const { return checks_; }
  /// The checks that held at some row, in order of first time.
  std::vector<Warning> warnings() const;
  /// run.json's "validity_checks": every check, with its extreme value, as a JSON list.
  /// t_span: the run's span (0 .. t_reached).
  Json checks_json(double t_span) const;

  /// state.txt lines (without their key) to continue the records; restore() reads them back.
  std::vector<std::string> state_lines() const;
  void restore(const std::vector<std::string>& lines, long rows);

 private:
  /// One evaluation of check w at t: value[k] for subject[k]; the extreme one is recorded.
  void record(int check, double t, const std::vector<double>& value, const std::vector<std::string>& subject);
  // the checks of one row (at_row), each recorded at t
  void spin_check(Workspace& ws, double t);
  void slope_check(const Workspace& ws, double t);   // slope and deflection
  void limits_check(const std::vector<double>& q, double t);
  void saturation_check(const Controller& c, double t);
  void control_check(Plant& plant, double t, const Controller& c);

  const Model& m_;
  ContactWatch contact_watch_;
  int contact_ = -1;
  std::vector<Warning> checks_;
  int spin_ = -1, slope_ = -1, deflection_ = -1, bandwidth_ = -1, saturation_ = -1,
      limits_ = -1;   // in checks_, -1: none
  std::vector<int> limit_coord_;   // the coordinates the limits check watches
  std::vector<int> spin_body_, flex_body_;   // the bodies the spin and the slope/deflection checks watch
  std::vector<int> saturation_target_;
  std::vector<double> freq_l_, freq_;   // per body: the length of the cached omega_1
  double t_end_;
  long rows_seen_ = 0, control_stride_ = 1;
};

}   // namespace flexsim
