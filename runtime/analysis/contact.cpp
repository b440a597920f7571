#include "flexsim/contact.hpp"

#include <algorithm>
#include <cmath>

namespace flexsim {

namespace {

struct P {
  double x, y;
};
P operator-(P a, P b) { return {a.x - b.x, a.y - b.y}; }
double dot(P a, P b) { return a.x * b.x + a.y * b.y; }
double cross(P a, P b) { return a.x * b.y - a.y * b.x; }

/// Squared distance from p to the segment ab.
double point_segment2(P p, P a, P b) {
  const P ab = b - a;
  const double L2 = dot(ab, ab), u = L2 > 0 ? std::clamp(dot(p - a, ab) / L2, 0.0, 1.0) : 0.0;
  const P d = p - P{a.x + u * ab.x, a.y + u * ab.y};
  return dot(d, d);
}
double point_segment(P p, P a, P b) { return std::sqrt(point_segment2(p, a, b)); }

/// The clearance of segments ab and cd: their distance, or, when they cross, minus the least
/// distance from an end of one to the other.
double segment_clearance(P a, P b, P c, P d) {
  const double e2 =
      std::min({point_segment2(a, c, d), point_segment2(b, c, d), point_segment2(c, a, b), point_segment2(d, a, b)});
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a), d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  const bool cross_each_other =
      ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0 && d3 != 0 && d4 != 0;
  return cross_each_other ? -std::sqrt(e2) : std::sqrt(e2);
}

bool beam(const Member& m) {
  return m.kind == MemberKind::Platform || m.kind == MemberKind::Slewing || m.kind == MemberKind::Deployable;
}

/// The beams of a model at k points; a unit's slewing and deployable segments both belong to it.
std::vector<Member> beams(const Model& m, int k) {
  std::vector<Member> out;
  for (const Member& b : geometry_members(m, k)) {
    if (beam(b)) out.push_back(b);
  }
  return out;
}

bool apart(const Member& a, const Member& b) { return std::abs(a.unit - b.unit) >= 2; }   // the platform is unit -1

/// Whether a model has members apart: then its beams are drawn at kPoints, else at their ends.
bool any_apart(const std::vector<Member>& bs) {
  for (const Member& a : bs) {
    for (const Member& b : bs) {
      if (apart(a, b)) return true;
    }
  }
  return false;
}

}   // namespace

ContactWatch::ContactWatch(const Model& m) : m_(m), members_(beams(m, 2)) {
  apart_ = any_apart(members_);
  if (apart_) members_ = beams(m, kPoints);
  int n = 0;
  for (const Member& b : members_) first_.push_back(n), n += b.points;
  xy_.assign(2 * n, 0.0);
  box_.assign(4 * members_.size(), 0.0);
  for (std::size_t i = 0; i < members_.size(); ++i) {
    if (members_[i].kind == MemberKind::Platform) platform_ = static_cast<int>(i);
    // unit 1's tip: the last point of its last beam (the deployable segment follows the slewing one)
    if (members_[i].unit == 0) tip_ = first_[i] + members_[i].points - 1;
    by_x_.push_back(static_cast<int>(i));
  }
  if (platform_ < 0) tip_ = -1;   // a ground arm: unit 1's root is the fixed ground point
  for (const Body& b : m.bodies) {   // the nearness: kNear of the longest beam (segment lengths)
    near_ = std::max({near_, kNear * b.params.slewing.L, b.kernel->telescopic ? kNear * b.params.deployable.L : 0.0});
  }
  // the side unit 1 starts on: its direction (cos alpha_1, sin alpha_1) in the platform's frame
  // against the platform's axis (its points run from -L_p/2 to L_p/2); along the axis, none
  if (tip_ >= 0) {
    const double s = std::sin(m.coords[m.find("alpha_1")].initial);
    side_ = s > 0 ? 1 : s < 0 ? -1 : 0;
  }
}

void ContactWatch::clearances(const Workspace& ws, std::vector<double>* value, std::vector<std::string>* name) {
  value->clear();
  name->clear();
  sample_geometry(m_, ws, members_, xy_.data());
  const auto point = [this](int k) { return P{xy_[2 * k], xy_[2 * k + 1]}; };
  if (apart_) {
    for (std::size_t i = 0; i < members_.size(); ++i) {   // bounding boxes
      double* b = &box_[4 * i];
      b[0] = b[2] = INFINITY;
      b[1] = b[3] = -INFINITY;
      for (int p = first_[i]; p < first_[i] + members_[i].points; ++p) {
        b[0] = std::min(b[0], xy_[2 * p]), b[1] = std::max(b[1], xy_[2 * p]);
        b[2] = std::min(b[2], xy_[2 * p + 1]), b[3] = std::max(b[3], xy_[2 * p + 1]);
      }
    }
    std::sort(by_x_.begin(), by_x_.end(), [this](int a, int b) { return box_[4 * a] < box_[4 * b]; });
    for (std::size_t a = 0; a < by_x_.size(); ++a) {   // sweep: the boxes that start before this one ends
      const int i = by_x_[a];
      for (std::size_t b = a + 1; b < by_x_.size() && box_[4 * by_x_[b]] <= box_[4 * i + 1] + near_; ++b) {
        const int j = by_x_[b];
        const double* bi = &box_[4 * i];
        const double* bj = &box_[4 * j];
        if (!apart(members_[i], members_[j]) || bj[2] > bi[3] + near_ || bi[2] > bj[3] + near_) continue;
        double c = INFINITY;
        for (int p = 0; p + 1 < members_[i].points; ++p) {
          for (int q = 0; q + 1 < members_[j].points; ++q) {
            c = std::min(c, segment_clearance(point(first_[i] + p), point(first_[i] + p + 1), point(first_[j] + q),
                                              point(first_[j] + q + 1)));
          }
        }
        const bool order = i < j;   // named in the members' order: platform first, then by unit
        value->push_back(c);
        name->push_back(members_[order ? i : j].name + "+" + members_[order ? j : i].name);
      }
    }
  }
  if (tip_ >= 0) {
    const P a = point(first_[platform_]), b = point(first_[platform_] + members_[platform_].points - 1);
    const P tip = point(tip_);
    const P ab = b - a;
    const double u = dot(tip - a, ab) / dot(ab, ab), d = cross(ab, tip - a) / std::sqrt(dot(ab, ab));
    value->push_back(u >= 0 && u <= 1 && side_ != 0 ? side_ * d : point_segment(tip, a, b));
    name->push_back("platform+unit_1");
  }
  if (value->empty()) {   // no pair near: the nearness bounds every clearance (finite: state.txt reads it back)
    value->push_back(near_);
    name->push_back("");
  }
}

}   // namespace flexsim
