// The spatial chain's members and their points (flexsim/spatial/geometry.hpp).
#include "flexsim/spatial/geometry.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "flexible_body.hpp"

namespace flexsim::spatial {

namespace {
/// The node turning or sliding by coordinate `coord`
int node_of(const Model& m, int coord) {
  for (std::size_t i = 0; i < m.nodes.size(); ++i) {
    if (m.nodes[i].coord == coord) return static_cast<int>(i);
  }
  throw std::logic_error("spatial geometry: no body moves by coordinate " + std::to_string(coord));
}

/// The slopes' squares (v'^2 + w'^2) / 2 at x = xi L: the foreshortening's integrand
double half_slope_squared(const Flex& f, double L, const double* q, double xi) {
  double sv = 0, sw = 0;
  for (int j = 0; j < f.nv; ++j) sv += clamped_free_slope(j, xi) * q[f.eta0 + j];
  for (int j = 0; j < f.nw; ++j) sw += clamped_free_slope(j, xi) * q[f.eta0 + f.nv + j];
  return (sv * sv + sw * sw) / (2 * L * L);
}

/// A flexible unit's axis at `points` even xi = xi0 .. xi1 (x = xi L, L the unit's length: L_s, or a
/// telescopic unit's l) of its frame (SPATIAL.md S3):
///   r(x) = (x - c(x), v(x), w(x)),  v = sum_j phi_j(x / L) delta_j, w = sum_j phi_j(x / L) delta_w_j,
/// with stiffening (`shorten`: the flag of the member's material) c(x) = 1/2 int_0^x (v'^2 + w'^2) dx',
/// summed interval by interval by 5-point
/// Gauss-Legendre on parts of at most L / 32: the slopes' squares of modes up to j vary as
/// sin(2 lambda_j xi), 0.3 rad a part for the catalogue's 2 modes (the rule's error (h w)^10 4e-13
/// of the part, round-off), 1.5 rad for 8 (2e-11); twist turns the section about the axis and
/// moves no axis point.
void flexible_axis(const Flex& f, double L, double xi0, double xi1, bool shorten, const double* q, int points,
                   Vec3* r) {
  static const double gx[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831, 0.9061798459386640};
  static const double gw[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
                               0.2369268850561891};
  auto c_over = [&](double a, double width) {   // the integral over [a, a + width] of xi
    const int parts = static_cast<int>(std::ceil(32 * width));
    const double h = width / parts;
    double c = 0;
    for (int p = 0; p < parts; ++p) {
      const double mid = a + (p + 0.5) * h;
      for (int g = 0; g < 5; ++g) c += gw[g] * h / 2 * L * half_slope_squared(f, L, q, mid + gx[g] * h / 2);
    }
    return c;
  };
  const double step = (xi1 - xi0) / (points - 1);
  double c = shorten && xi0 > 0 ? c_over(0, xi0) : 0;   // a deployable member starts at l - L_d
  for (int i = 0; i < points; ++i) {
    const double xi = xi0 + i * step;
    if (shorten && i > 0) c += c_over(xi - step, step);
    double v = 0, w = 0;
    for (int j = 0; j < f.nv; ++j) v += clamped_free_mode(j, xi) * q[f.eta0 + j];
    for (int j = 0; j < f.nw; ++j) w += clamped_free_mode(j, xi) * q[f.eta0 + f.nv + j];
    r[i] = Vec3(xi * L - c, v, w);
  }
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
    const int slewing = node_of(m, m.beta(u) >= 0 ? m.beta(u) : m.alpha(u));
    out.push_back({"joint_" + num, MemberKind::Joint, node_of(m, m.alpha(u)), u, 1});
    out.push_back({"slewing_" + num, MemberKind::Slewing, slewing, u, k});
    // a flexible telescopic unit is one body (its l internal): both members and the payload on it
    const int tip = m.length(u) >= 0 && m.unit_flex[u] < 0 ? node_of(m, m.length(u)) : slewing;
    if (m.length(u) >= 0) out.push_back({"deployable_" + num, MemberKind::Deployable, tip, u, k});
    const Payload* p = d.payload ? &*d.payload : nullptr;
    if (p && (p->mass > 0 || p->inertia_x > 0 || p->inertia_y > 0 || p->inertia > 0))
      out.push_back({"payload_" + num, MemberKind::Payload, tip, u, 1});
  }
  return out;
}

void body_points(const Model& m, const Member& mb, const double* q, Vec3* r) {
  const int flex = mb.unit >= 0 ? m.unit_flex[mb.unit] : -1;
  if (flex >= 0 && (mb.kind == MemberKind::Slewing || mb.kind == MemberKind::Deployable)) {
    const Flex& f = m.flex[flex];
    const UnitDesc& u = m.desc.units[mb.unit];
    if (!f.tele) {
      flexible_axis(f, u.slewing.L, 0, 1, f.stiffening, q, mb.points, r);
    } else if (mb.kind == MemberKind::Slewing) {   // [0, L_s] and [l - L_d, l] in the shapes of x / l
      const double l = q[f.z0];
      flexible_axis(f, l, 0, u.slewing.L / l, f.tele_params.k_s != 0, q, mb.points, r);
    } else {
      const double l = q[f.z0];
      flexible_axis(f, l, 1 - u.deployable->L / l, 1, f.tele_params.k_d != 0, q, mb.points, r);
    }
    return;
  }
  if (flex >= 0 && mb.kind == MemberKind::Payload) {   // at the deflected tip: the kernel's r(eta)
    Mat3 E;
    flex_tip_frame(m.flex[flex], q, r[0], E);
    return;
  }
  const double last = mb.points > 1 ? mb.points - 1 : 1;
  if (mb.kind == MemberKind::Platform && m.platform.kernel) {   // the deflected axis r(x, eta_p), the kernel's point
    const double L = m.desc.platform->beam.L;
    Mat3 E;
    for (int j = 0; j < mb.points; ++j) platform_frame(m, q, -L / 2 + L * j / last, r[j], E);
    return;
  }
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
