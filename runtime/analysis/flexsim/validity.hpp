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
//   range              a free or actuated s or length_k outside its coordinate's range (Coordinate::
//                      range: s on the platform, [-L/2, L/2]; l in [max(L_s, L_d), L_s + L_d]): the
//                      metres by which it is outside > 0.  Beyond them the mode shapes are
//                      evaluated off their beams.
//   error_estimate     added by the error estimate (error_estimate.hpp) when the largest relative
//                      difference exceeds 1 %.
// The checks run at output rows only, on the kinematics the output row has just computed: no cost
// per integrator step.  The spatial model's (docs/outputs.md, "Warnings"): spin |omega_perp| / omega_1
// (omega_perp the member's inertial rate across its axis, which loads it centrifugally; omega_1
// the lower of its two planes' first bending frequencies), slope and deflection combined over the
// two planes (sqrt(v'^2 + w'^2), sqrt(v^2 + w^2)), `twist` |tau(l)| > 0.1 rad at a twisting unit's
// tip (the attachment and payload frames' R_x(tau) is exact, but the section's rotary inertia and
// the bending shapes are those of the untwisted beam), limits, range, saturation and
// control_bandwidth as the planar ones; no contact (contact.hpp's clearances are planar).
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "flexsim/contact.hpp"
#include "flexsim/control.hpp"
#include "flexsim/json.hpp"
#include "flexsim/plant.hpp"
#include "flexsim/spatial/dynamics.hpp"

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
      kind;   ///< spin | slope | deflection | twist | control_bandwidth | saturation | contact | limits | range | error_estimate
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

/// What the checks ask of one model: its flexible members and their measures at an output row
/// (the planar model's bodies and the spatial model's units and platform, validity.cpp).
class ValidityModel {
 public:
  ValidityModel(const Coordinates& c, const SystemDesc& d) : coordinates(c), desc(d) {}
  virtual ~ValidityModel() = default;
  const Coordinates& coordinates;
  const SystemDesc& desc;   ///< the model's description (the control check locks it)
  /// The flexible members (platform, unit_k: the slope and deflection checks'), those without
  /// geometric stiffening (the spin check's) and those with twist modes (the twist check's).
  std::vector<std::string> flexible, spinning, twisting;
  /// What the spin, slope and deflection checks measure on this model (run.json's `quantity`).
  std::string spin_quantity = "|psi'| / omega_1", slope_quantity = "|v'| (rad) at a unit's tip or the platform's ends",
              deflection_quantity = "|tip deflection| / length (platform: end deflection / half length)";
  /// Per member of `spinning`: its spin rate over its first bending frequency (validity.hpp's top).
  virtual void spin(Plant& plant, std::vector<double>* fraction) = 0;
  /// Per member of `flexible` its slope and deflection, per member of `twisting` its |tau| (rad).
  virtual void shape(Plant& plant, std::vector<double>* slope, std::vector<double>* deflection,
                     std::vector<double>* twist) = 0;
  /// The members that pass through each other (nullptr: the model has no such check).
  virtual ContactWatch* contact() { return nullptr; }
};

/// The spatial model's members (spatial_validity.cpp).
std::unique_ptr<ValidityModel> validity_model(const spatial::Model& m);

/// First bending frequencies (rad/s) of a spatial flexible body in its two planes (v along y,
/// w along z; 0 for a plane without modes), the frame held: unit m.flex[flex] clamped at its
/// root at the length of q (its payload's mass and rotary inertia with it), flex -1 the platform
/// free-free.  The smallest omega with K v = omega^2 M v on the plane's modes, from the kernel's M
/// at eta = 0 and its K.
std::array<double, 2> first_bending_frequencies(const spatial::Model& m, int flex, const double* q);

class ValidityGuards {
 public:
  ValidityGuards(const Model& m, const Controller* controller, double t_end, double output_dt);
  ValidityGuards(const spatial::Model& m, const Controller* controller, double t_end, double output_dt);
  ~ValidityGuards();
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
  ValidityGuards(std::unique_ptr<ValidityModel> model, const Controller* controller, double t_end,
                 double output_dt);
  /// One evaluation of check w at t: value[k] for subject[k]; the extreme one is recorded.
  void record(int check, double t, const std::vector<double>& value, const std::vector<std::string>& subject);
  // the checks of one row (at_row), each recorded at t
  void shape_check(Plant& plant, double t);   // slope, deflection and twist
  void limits_check(const std::vector<double>& q, double t);
  void range_check(const std::vector<double>& q, double t);
  void saturation_check(const Controller& c, double t);
  void control_check(Plant& plant, double t, const Controller& c);

  std::unique_ptr<ValidityModel> model_;
  const Coordinates& c_;
  const SystemDesc& desc_;
  std::vector<Warning> checks_;
  int spin_ = -1, slope_ = -1, deflection_ = -1, twist_ = -1, bandwidth_ = -1, saturation_ = -1, contact_ = -1,
      limits_ = -1, range_ = -1;   // in checks_, -1: none
  std::vector<int> limit_coord_, range_coord_;   // the coordinates the limits and range checks watch
  std::vector<int> saturation_target_;
  double t_end_;
  long rows_seen_ = 0, control_stride_ = 1;
};

}   // namespace flexsim
