// Contact between the members of the planar system: the validity check `contact` (validity.hpp,
// docs/outputs.md).  The beams (platform, slewing and deployable segments, MODEL.md §1) are
// lines without thickness, drawn by the run's own geometry (geometry.hpp): kPoints points a beam
// when members apart are watched, its ends only for unit 1 on the platform alone:
//
//   apart members      (not attached to each other: the platform and unit k >= 2, unit j and
//                      unit k >= j + 2): their polylines' clearance, the least distance between
//                      their segments; two crossing segments give minus the least distance from
//                      an end of one to the other (how far they are through each other).
//   unit 1 on the      its tip's signed distance from the platform's chord, positive on the side
//   platform           the unit starts on (of sin alpha_1(0): a continued run keeps it; a unit
//                      that starts along the platform has none), while its foot on the chord lies within the platform's
//                      ends (else the distance to the chord): a slew that drives the link through
//                      the platform turns it negative.  (Its root is on the platform, so the
//                      polylines always touch there.)
// A unit and the next one share a joint: a link folding back over its parent is the joint angle's
// limit (limits_deg), not watched here.  A scene with no such pair (a ground arm of one or two
// units) watches nothing and pays nothing; pairs whose bounding boxes are apart by more than
// kNear times the longest beam are not measured (their closest approach is not recorded).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "flexsim/geometry.hpp"

namespace flexsim {

class ContactWatch {
 public:
  static constexpr int kPoints = 5;   ///< points per beam of a pair apart: a deflected beam's polyline
  static constexpr double kNear = 0.1;   ///< pairs measured: bounding boxes within kNear of the longest beam
  /// Members within kTouch of the longest beam through each other touch: the check warns below
  /// minus that (beams have no thickness; a paper maneuver, case 4, brings the end effector to the
  /// platform, 1.7 cm through it as the links bend, and starts with unit 2's root on it).
  static constexpr double kTouch = 1e-3;

  explicit ContactWatch(const Model& m);
  bool empty() const { return !apart_ && tip_ < 0; }
  /// kTouch times the longest segment (m): a clearance below minus this is through.
  double touch() const { return kTouch / kNear * near_; }
  /// The clearance (m; < 0: through each other) of every pair apart whose bounding boxes come
  /// within kNear times the longest beam (found by sweeping the boxes along x: no cost per pair
  /// of a long arm), and of unit 1 on the platform, with their names ("platform+slewing_2",
  /// "platform+unit_1"), at the kinematics in `ws`.  No pair near: one value, the nearness (a
  /// lower bound of every clearance), named "".
  void clearances(const Workspace& ws, std::vector<double>* value, std::vector<std::string>* name);

 private:
  const Model& m_;
  std::vector<Member> members_;   // the beams watched
  std::vector<int> first_;   // each member's first point in xy_
  bool apart_ = false;   // some members are apart
  int platform_ = -1, tip_ = -1;   // unit 1 on a platform: the platform's member, unit 1's tip point
  double side_ = 0;   // +-1: the side of the chord unit 1 starts on (sin alpha_1(0)); 0: none
  double near_ = 0;   // kNear times the longest segment (the platform's, L_s, L_d)
  std::vector<double> xy_, box_;   // points; per member x_lo, x_hi, y_lo, y_hi
  std::vector<int> by_x_;   // the members by x_lo
};

}   // namespace flexsim
