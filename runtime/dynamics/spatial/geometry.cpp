// The spatial chain's members and their points (flexsim/spatial/geometry.hpp).
#include "flexsim/spatial/geometry.hpp"

#include <stdexcept>
#include <string>

namespace flexsim::spatial {

namespace {
/// The node turning or sliding by coordinate `coord`
int node_of(const Model& m, int coord) {
  for (std::size_t i = 0; i < m.nodes.size(); ++i) {
    if (m.nodes[i].coord == coord) return static_cast<int>(i);
  }
  throw std::logic_error("spatial geometry: no body moves by coordinate " + std::to_string(coord));
}
}   // namespace

std::vector<Member> geometry_members(const Model& m, int k) {
  if (k < 2) throw std::invalid_argument("geometry: a beam needs at least 2 points, not " + std::to_string(k));
  std::vector<Member> out;
  const int n_units = static_cast<int>(m.desc.units.size());
  if (m.free_root) {
    out.push_back({"platform", MemberKind::Platform, -1, -1, k});
    if (n_units > 0) out.push_back({"base", MemberKind::Base, node_of(m, m.find("s")), -1, 1});
  }
  for (int u = 0; u < n_units; ++u) {
    const UnitDesc& d = m.desc.units[u];
    const std::string num = std::to_string(u + 1);
    if (m.unit_flex[u] >= 0) {
      model_error("output.geometry_points",
                  "unit " + num + " is flexible, whose deflected points are not sampled yet; set 0");
    }
    const int slewing = node_of(m, m.beta(u) >= 0 ? m.beta(u) : m.alpha(u));
    out.push_back({"joint_" + num, MemberKind::Joint, node_of(m, m.alpha(u)), u, 1});
    out.push_back({"slewing_" + num, MemberKind::Slewing, slewing, u, k});
    const int tip = m.length(u) >= 0 ? node_of(m, m.length(u)) : slewing;
    if (m.length(u) >= 0) out.push_back({"deployable_" + num, MemberKind::Deployable, tip, u, k});
    const Payload* p = d.payload ? &*d.payload : nullptr;
    if (p && (p->mass > 0 || p->inertia_x > 0 || p->inertia_y > 0 || p->inertia > 0))
      out.push_back({"payload_" + num, MemberKind::Payload, tip, u, 1});
  }
  return out;
}

void body_points(const Model& m, const Member& mb, const double* /*q: a flexible body's eta*/, Vec3* r) {
  // a flexible unit's slewing material (Model::Flex, refused by geometry_members so far) goes
  // here: r(x) = (x, v(x), w(x)) from its eta in q, the rest of the chain at its deflected tip
  const double last = mb.points > 1 ? mb.points - 1 : 1;
  double x0 = 0, length = 0;   // the material x0 .. x0 + length on the body's x axis
  switch (mb.kind) {
    case MemberKind::Platform:
      length = m.desc.platform->beam.L, x0 = -length / 2;
      break;
    case MemberKind::Slewing:
      length = m.desc.units[mb.unit].slewing.L;
      break;
    case MemberKind::Deployable:
      length = m.desc.units[mb.unit].deployable->L, x0 = -length;
      break;
    case MemberKind::Payload:   // at x = L_s of a fixed-length unit's slewing body, else the deployable's origin
      if (m.length(mb.unit) < 0) x0 = m.desc.units[mb.unit].slewing.L;
      break;
    case MemberKind::Base:
    case MemberKind::Joint:
      break;
  }
  for (int j = 0; j < mb.points; ++j) r[j] = Vec3(x0 + length * j / last, 0, 0);
}

void sample_geometry(const Model& m, const std::vector<Member>& members, const double* q, double* xyz) {
  std::vector<Mat3> C;
  std::vector<Vec3> D;
  node_frames(m, q, C, D);
  const Mat3 C1 = m.free_root ? platform_attitude(q) : Mat3::Identity();
  std::vector<Vec3> r;
  for (const Member& mb : members) {
    r.resize(mb.points);
    body_points(m, mb, q, r.data());
    for (const Vec3& p : r) {
      const Vec3 x = mb.body < 0 ? C1 * p : Vec3(C1 * (D[mb.body] + C[mb.body] * p));
      xyz[0] = x[0], xyz[1] = x[1], xyz[2] = x[2];
      xyz += 3;
    }
  }
}

}   // namespace flexsim::spatial
