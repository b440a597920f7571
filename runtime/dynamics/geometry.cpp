#include "flexsim/geometry.hpp"

#include <cmath>
#include <stdexcept>

namespace flexsim {

namespace {
constexpr double kPi = 3.14159265358979323846;

// lambda_j of cos(lambda) cosh(lambda) = -1 (clamped-free) or +1 (free-free), by Newton on
// cos(lambda) -+ sech(lambda) = 0 from (2j - 1) pi / 2, resp. (2j + 1) pi / 2 (j 1-based).
double beam_lambda(bool clamped_free, int j) {
  const double sign = clamped_free ? 1 : -1;
  double lam = (2 * j + (clamped_free ? -1 : 1)) * kPi / 2;
  for (int it = 0; it < 50; ++it) {
    const double sech = 1 / std::cosh(lam);
    const double f = std::cos(lam) + sign * sech;
    const double df = -std::sin(lam) - sign * sech * std::tanh(lam);
    const double step = f / df;
    lam -= step;
    if (std::fabs(step) < 1e-15 * lam) break;
  }
  return lam;
}

// cosh(a) + kc cos(a) - sigma (sinh(a) + ks sin(a)) with cosh - sigma sinh written as
// ((1 - sigma) e^a + (1 + sigma) e^-a) / 2 and 1 - sigma in closed form (no cancellation):
//   cf: kc = ks = -1, sigma = (cosh L + cos L)/(sinh L + sin L)
//   ff: kc = ks = +1, sigma = (cosh L - cos L)/(sinh L - sin L)
struct Shape {
  double lam, sigma, one_minus_sigma, kc, ks, norm = 1;
  double raw(double xi) const {
    const double a = lam * xi;
    return 0.5 * (one_minus_sigma * std::exp(a) + (1 + sigma) * std::exp(-a)) + kc * std::cos(a) -
           sigma * ks * std::sin(a);
  }
  double slope(double xi) const {   // d raw / d xi
    const double a = lam * xi;
    return lam * (0.5 * (one_minus_sigma * std::exp(a) - (1 + sigma) * std::exp(-a)) - kc * std::sin(a) -
                  sigma * ks * std::cos(a));
  }
};

Shape make_shape(bool clamped_free, int j) {
  Shape s;
  s.lam = beam_lambda(clamped_free, j + 1);
  const double L = s.lam, sh = std::sinh(L), ch = std::cosh(L), sn = std::sin(L), cn = std::cos(L);
  if (clamped_free) {
    s.kc = s.ks = -1;
    s.sigma = (ch + cn) / (sh + sn);
    s.one_minus_sigma = (-std::exp(-L) + sn - cn) / (sh + sn);   // sinh - cosh = -e^-L
  } else {
    s.kc = s.ks = 1;
    s.sigma = (ch - cn) / (sh - sn);
    s.one_minus_sigma = (-std::exp(-L) - sn + cn) / (sh - sn);
  }
  s.norm = s.raw(1);
  return s;
}

const Shape& shape(bool clamped_free, int j) {
  static const auto table = [] {
    std::vector<Shape> cf, ff;
    for (int k = 0; k < 32; ++k) cf.push_back(make_shape(true, k)), ff.push_back(make_shape(false, k));
    return std::pair{cf, ff};
  }();
  if (j < 0 || j >= 32) throw std::out_of_range("mode index");
  return clamped_free ? table.first[j] : table.second[j];
}

double unit_length(const Body& b, const BodyWork& w) {
  return b.kernel->telescopic ? w.qt[b.n - 1] : b.params.slewing.L;
}

// R(x) - D_1 of unit body b at axial position x of its frame: D_rel + T(psi) [x + u(x), v(x)]
void unit_point(const Body& b, const BodyWork& w, double x, double* xy) {
  const int s = b.kernel->s, r = b.kernel->r;
  const double l = unit_length(b, w), xi = x / l;
  const double* delta = w.qt.data() + b.psi_local + 1;
  const double* eps = delta + s;
  double v = 0, u = 0;
  for (int j = 0; j < s; ++j) v += clamped_free_mode(j, xi) * delta[j];
  for (int j = 0; j < r; ++j) u += std::sin((2 * j + 1) * kPi * xi / 2) * eps[j];
  const double c = w.cs[0], sn = w.cs[1], px = x + u;
  xy[0] = w.D_rel[0] + c * px - sn * v;
  xy[1] = w.D_rel[1] + sn * px + c * v;
}

// the platform's point at x: its attachment blocks there (the kernels that place the base)
void platform_point(const Body& b, const BodyWork& w, double x, double* xy) {
  generated::Attachment a{};
  const double jq[3] = {x, 0, 0}, zero3[3] = {0, 0, 0};
  b.attach->attach(b.params, w.qt.data() + 2, w.cs, w.qtd.data() + 2, jq, zero3, &a);
  xy[0] = w.D_rel[0] + a.g[0];
  xy[1] = w.D_rel[1] + a.g[1];
}
}   // namespace

double clamped_free_mode(int j, double xi) {
  const Shape& s = shape(true, j);
  return s.raw(xi) / s.norm;
}

double clamped_free_slope(int j, double xi) {
  const Shape& s = shape(true, j);
  return s.slope(xi) / s.norm;
}

double clamped_free_root_curvature(int j) {   // raw'' = lam^2 (cosh + cos - sigma (sinh + sin)): 2 lam^2 at 0
  const Shape& s = shape(true, j);
  return 2 * s.lam * s.lam / s.norm;
}

double free_free_mode(int j, double xi) {
  const Shape& s = shape(false, j);
  return s.raw(xi) / s.norm;
}

const char* member_kind_name(MemberKind k) {
  switch (k) {
    case MemberKind::Platform:
      return "platform";
    case MemberKind::Base:
      return "base";
    case MemberKind::Joint:
      return "joint";
    case MemberKind::Slewing:
      return "slewing";
    case MemberKind::Deployable:
      return "deployable";
    case MemberKind::Payload:
      return "payload";
  }
  return "?";
}

std::vector<Member> geometry_members(const Model& m, int k) {
  if (k < 2) throw std::invalid_argument("geometry: a beam needs at least 2 points, not " + std::to_string(k));
  std::vector<Member> out;
  if (m.env == EnvType::Orbit) {
    out.push_back({"platform", MemberKind::Platform, 0, -1, k});
    if (m.n_units() > 0) out.push_back({"base", MemberKind::Base, 1, -1, 1});
  }
  for (int u = 0; u < m.n_units(); ++u) {
    const int i = m.unit_body(u);
    const Body& b = m.bodies[i];
    const std::string num = std::to_string(u + 1);
    out.push_back({"joint_" + num, MemberKind::Joint, i, u, 1});
    out.push_back({"slewing_" + num, MemberKind::Slewing, i, u, k});
    if (b.kernel->telescopic) out.push_back({"deployable_" + num, MemberKind::Deployable, i, u, k});
    if (b.params.m_tip > 0 || b.params.J_tip > 0) out.push_back({"payload_" + num, MemberKind::Payload, i, u, 1});
  }
  return out;
}

int geometry_points(const std::vector<Member>& members) {
  int n = 0;
  for (const Member& mb : members) n += mb.points;
  return n;
}

void sample_geometry(const Model& m, const Workspace& ws, const std::vector<Member>& members, double* xy) {
  for (const Member& mb : members) {
    const Body& b = m.bodies[mb.body];
    const BodyWork& w = ws.bodies[mb.body];
    const double last = mb.points > 1 ? mb.points - 1 : 1;
    for (int j = 0; j < mb.points; ++j, xy += 2) {
      const double f = j / last;   // 0 .. 1 along the member's material
      switch (mb.kind) {
        case MemberKind::Platform:
          platform_point(b, w, (f - 0.5) * b.params.slewing.L, xy);
          break;
        case MemberKind::Base:   // the attachment point D_2 (d_y = 0: the joint sits on the axis)
        case MemberKind::Joint:
          xy[0] = w.D_rel[0];
          xy[1] = w.D_rel[1];
          break;
        case MemberKind::Slewing:
          unit_point(b, w, f * b.params.slewing.L, xy);
          break;
        case MemberKind::Deployable: {
          const double l = unit_length(b, w), Ld = b.params.deployable.L;
          unit_point(b, w, l - Ld + f * Ld, xy);
          break;
        }
        case MemberKind::Payload:
          unit_point(b, w, unit_length(b, w), xy);
          break;
      }
    }
  }
}

}   // namespace flexsim
