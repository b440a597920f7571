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

/// Distance from p to the segment ab.
double point_segment(P p, P a, P b) {
  const P ab = b - a;
  const double L2 = dot(ab, ab), u = L2 > 0 ? std::clamp(dot(p - a, ab) / L2, 0.0, 1.0) : 0.0;
  const P d = p - P{a.x + u * ab.x, a.y + u * ab.y};
  return std::sqrt(dot(d, d));
}

/// The clearance of segments ab and cd: their distance, or, when they cross, minus the least
/// distance from an end of one to the other.
double segment_clearance(P a, P b, P c, P d) {
  const double e = std::min({point_segment(a, c, d), point_segment(b, c, d), point_segment(c, a, b),
                             point_segment(d, a, b)});
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a), d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  const bool cross_each_other = ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0 && d3 != 0 &&
                                d4 != 0;
  return cross_each_other ? -e : e;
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

}  // namespace

ContactWatch::ContactWatch(const Model& m) : m_(m), members_(beams(m, 2)) {
  if (any_apart(members_)) members_ = beams(m, kPoints);
  int n = 0;
  for (const Member& b : members_) first_.push_back(n), n += b.points;
  xy_.assign(2 * n, 0.0);
  box_.assign(4 * members_.size(), 0.0);
  for (std::size_t i = 0; i < members_.size(); ++i) {
    const Member& a = members_[i];
    if (a.kind == MemberKind::Platform) platform_ = static_cast<int>(i);
    if (a.unit == 0) tip_ = first_[i] + a.points - 1;   // the deployable segment's tip, after the slewing one's
    for (std::size_t j = i + 1; j < members_.size(); ++j) {
      if (!apart(a, members_[j])) continue;
      pairs_.emplace_back(static_cast<int>(i), static_cast<int>(j));
      names_.push_back(a.name + "+" + members_[j].name);
    }
  }
  if (platform_ < 0) tip_ = -1;   // a ground arm: unit 1's root is the fixed ground point
  if (tip_ >= 0) names_.push_back("platform+unit_1");
  gap_.assign(pairs_.size(), 0.0);
  order_.resize(pairs_.size());
}

void ContactWatch::clearances(const Workspace& ws, std::vector<double>* value) {
  value->assign(names_.size(), 0.0);
  sample_geometry(m_, ws, members_, xy_.data());
  const auto point = [this](int k) { return P{xy_[2 * k], xy_[2 * k + 1]}; };
  for (std::size_t i = 0; i < members_.size(); ++i) {   // bounding boxes
    double* b = &box_[4 * i];
    b[0] = b[2] = INFINITY;
    b[1] = b[3] = -INFINITY;
    for (int p = first_[i]; p < first_[i] + members_[i].points; ++p) {
      b[0] = std::min(b[0], xy_[2 * p]), b[1] = std::max(b[1], xy_[2 * p]);
      b[2] = std::min(b[2], xy_[2 * p + 1]), b[3] = std::max(b[3], xy_[2 * p + 1]);
    }
  }
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    const double* a = &box_[4 * pairs_[k].first];
    const double* b = &box_[4 * pairs_[k].second];
    const double gx = std::max({0.0, a[0] - b[1], b[0] - a[1]}), gy = std::max({0.0, a[2] - b[3], b[2] - a[3]});
    gap_[k] = std::sqrt(gx * gx + gy * gy);
    order_[k] = static_cast<int>(k);
  }
  std::sort(order_.begin(), order_.end(), [this](int a, int b) { return gap_[a] < gap_[b]; });
  double least = INFINITY;
  for (const int k : order_) {
    if (gap_[k] > 0 && gap_[k] > least) {   // its clearance is at least its boxes' gap: not the least, not through
      (*value)[k] = gap_[k];
      continue;
    }
    const auto [i, j] = pairs_[k];
    double c = INFINITY;
    for (int p = 0; p + 1 < members_[i].points; ++p) {
      for (int q = 0; q + 1 < members_[j].points; ++q) {
        c = std::min(c, segment_clearance(point(first_[i] + p), point(first_[i] + p + 1), point(first_[j] + q),
                                          point(first_[j] + q + 1)));
      }
    }
    (*value)[k] = c;
    least = std::min(least, c);
  }
  if (tip_ >= 0) {
    const P a = point(first_[platform_]), b = point(first_[platform_] + members_[platform_].points - 1), tip = point(tip_);
    const P ab = b - a;
    const double u = dot(tip - a, ab) / dot(ab, ab), d = cross(ab, tip - a) / std::sqrt(dot(ab, ab));
    if (side_ == 0 && d != 0) side_ = d > 0 ? 1 : -1;
    value->back() = u >= 0 && u <= 1 && side_ != 0 ? side_ * d : point_segment(tip, a, b);
  }
}

}  // namespace flexsim
