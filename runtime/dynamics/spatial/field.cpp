// The Earth's pull on the spatial chain's bodies (SPATIAL.md S4, MODEL.md §3), in each body's own
// coordinates, from the position d of its origin from the Earth's centre (pass 1 carries it).
// A potential V(b) of material fixed in the body, b = d + o its expansion point, gives
//   delta b = C^T delta D + d x delta phi   =>   f = -dV/db,   n = d x dV/db   (about the origin).
// gradient: each unit's material (joint mass, line masses, the payload's point) expanded to second
// order about its origin D_k, the platform's about D_1, with the moments m, h = sum m rho,
// S = sum m rho rho^T:
//   V = -mu (m / R - b.h / R^3 + (3 b^T S b - R^2 tr S) / (2 R^5)),   R = |b|,
// a rigid inertia J (hub, payload) by MacCullagh's formula about its own centre (the same with
// m = 0, h = 0, S = tr(J)/2 - J); rotors none.  A deployable body's material is its unit's,
// expanded about the parent's origin: it moves there by l along x, which adds
//   Q_l = -(M dV/dh_x + 2 (dV/dS h)_x)   (h the moved material's first moment about D_k).
// A flexible body's line and tip mass by its kernel's moments h(eta), S(eta) about D_k (gradient
// only: Model::build refuses exact on it), which adds Q_eta = -(dV/dh . dh/deta + dV/dS : dS/deta);
// a flexible platform's beam the same way by its kernel's moments about D_1, beside the hub.
// exact: -mu dm / |R| of every element, a line mass by 4-point Gauss-Legendre quadrature (its
// error (L / 2R)^8 relative, below 1e-36 for any body under 1000 km of a 6000 km orbit), a rigid
// inertia by MacCullagh's formula as above.
#include <Eigen/Geometry>
#include <cmath>

#include "flexsim/spatial/dynamics.hpp"

namespace flexsim::spatial {

namespace {

struct Moments {
  double m = 0;
  Vec3 h = Vec3::Zero();
  Mat3 S = Mat3::Zero();
};

/// dV/db = c b + db (the monopole's part apart: see add_pull), dV/dh, dV/dS of the gradient
/// potential of moments M about b.
struct Expansion {
  double c;
  Vec3 db, dh;
  Mat3 dS;
};

Expansion expand(double mu, const Vec3& b, const Moments& M) {
  const double R2 = b.squaredNorm(), R = std::sqrt(R2), iR3 = 1 / (R * R2), iR5 = iR3 / R2;
  const double trS = M.S.trace();
  const Vec3 Sb = M.S * b;
  Expansion e;
  e.dh = mu * iR3 * b;
  e.dS = -mu * iR5 / 2 * (3 * b * b.transpose() - R2 * Mat3::Identity());
  e.c = mu * M.m * iR3;
  e.db = -mu * (-iR3 * M.h + 3 * iR5 * b.dot(M.h) * b + iR5 * (3 * Sb - trS * b) -
                2.5 * iR5 / R2 * (3 * b.dot(Sb) - R2 * trS) * b);
  return e;
}

/// The body's line masses and points on its x axis: moments about its origin.
Moments material(const Node& b) {
  Moments M;
  for (const Node::LineMass& l : b.lines) {
    M.m += l.m;
    M.h.x() += l.m * (l.x0 + l.x1) / 2;
    M.S(0, 0) += l.m * (l.x0 * l.x0 + l.x0 * l.x1 + l.x1 * l.x1) / 3;
  }
  for (const Node::PointMass& p : b.points) {
    M.m += p.m;
    M.h.x() += p.m * p.x;
    M.S(0, 0) += p.m * p.x * p.x;
  }
  return M;
}

/// The pull of potential V(b), b = d + o, on the body: f = -dV/db, n = d x dV/db, the monopole's
/// moment d x c b = c d x o (d x c d would round to eps c |d|^2, 1e-8 of the mass in N m at
/// 7000 km, against tidal moments of 1e-6 of the inertia).
void add_pull(Workspace::Field& F, const Expansion& e, const Vec3& o) {
  F.f -= e.c * (F.d + o) + e.db;
  F.n += F.d.cross(e.db) + e.c * F.d.cross(o);
}

/// A rigid inertia J at J_at e_x, about its own centre (MacCullagh).
void add_inertia(double mu, const Node& b, Workspace::Field& F) {
  if (b.J_own.isZero()) return;
  Moments M;
  M.S = (b.J_own.sum() / 2) * Mat3::Identity();
  M.S.diagonal() -= b.J_own;
  const Vec3 o = Vec3::UnitX() * b.J_at;
  add_pull(F, expand(mu, F.d + o, M), o);
}

/// The exact pull of a point mass m at x e_x.
void add_point(double mu, double m, double x, Workspace::Field& F) {
  const Vec3 rho = Vec3::UnitX() * x, R = F.d + rho;
  const Vec3 f = (-mu * m / (R.squaredNorm() * R.norm())) * R;
  F.f += f;
  F.n += rho.cross(f);
}

void exact_pull(double mu, const Node& b, Workspace::Field& F) {
  static constexpr double t[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563, 0.8611363115940526};
  static constexpr double w[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461, 0.3478548451374538};
  for (const Node::LineMass& l : b.lines) {
    for (int i = 0; i < 4; ++i) add_point(mu, l.m * w[i] / 2, (l.x0 + l.x1) / 2 + t[i] * (l.x1 - l.x0) / 2, F);
  }
  for (const Node::PointMass& p : b.points) add_point(mu, p.m, p.x, F);
  add_inertia(mu, b, F);
}

/// A flexible body's line and tip mass at q: the kernel's h(eta), S(eta) about D_k (with the
/// foreshortening's when stiffened) added to M, their derivatives along eta in dh (3 x ne), dS (9 x ne).
void flexible_material(const Flex& f, const double* q, Moments& M, double* dh, double* dS) {
  const double* eta = q + f.eta0;
  M.m += f.params.m + f.params.m_tip;
  f.kernel->moments(f.params, eta, M.h.data(), M.S.data(), dh, dS);
  if (f.stiffening && f.kernel->stiffening_moments)
    f.kernel->stiffening_moments(f.params, eta, M.h.data(), M.S.data(), dh, dS);
}

/// A flexible platform's beam at q: its kernel's h(eta_p), S(eta_p) about D_1, as flexible_material.
void platform_material(const PlatformFlex& f, const double* q, Moments& M, double* dh, double* dS) {
  const double* eta = q + f.eta0;
  M.m += f.params.m;
  f.kernel->moments(f.params, eta, M.h.data(), M.S.data(), dh, dS);
  if (f.stiffening) f.kernel->stiffening_moments(f.params, eta, M.h.data(), M.S.data(), dh, dS);
}

/// Body i's expansion about its origin, with a deployable child's material moved in by r, a
/// flexible body's material by its kernel's moments: Q_eta = -(dV/dh . dh/deta + dV/dS : dS/deta).
void gradient_pull(const Model& m, Workspace& ws, const double* q, int i, const Node& b, Workspace::Field& F) {
  add_inertia(m.mu, b, F);
  if (b.expanded_by_parent) return;
  Moments M = material(b);
  const bool platform = i < 0 && m.platform.kernel;   // the root (i = -1): its beam with the hub
  if (b.flex >= 0 || platform) {
    const int ne = platform ? m.platform.size() : m.flex[b.flex].size();
    double dh[3 * Workspace::kMaxEta] = {}, dS[9 * Workspace::kMaxEta] = {};
    if (platform)
      platform_material(m.platform, q, M, dh, dS);
    else
      flexible_material(m.flex[b.flex], q, M, dh, dS);
    const Expansion e = expand(m.mu, F.d, M);
    add_pull(F, e, Vec3::Zero());
    Workspace::VecE& Qe = platform ? ws.platform.field : ws.flex[b.flex].field;
    for (int j = 0; j < ne; ++j)
      Qe[j] = -(e.dh.dot(Eigen::Map<const Vec3>(dh + 3 * j)) + e.dS.cwiseProduct(Eigen::Map<const Mat3>(dS + 9 * j)).sum());
    return;
  }
  const bool carries = i + 1 < static_cast<int>(m.nodes.size()) && m.nodes[i + 1].expanded_by_parent;
  Moments C;
  if (carries) {   // the child's frame: turned by nothing (prismatic), moved by r = offset + l e_x
    const Moments c = material(m.nodes[i + 1]);
    const Vec3& r = ws.nodes[i + 1].r;
    C.m = c.m;
    C.h = c.m * r + c.h;
    C.S = c.S + r * c.h.transpose() + c.h * r.transpose() + c.m * r * r.transpose();
    M.m += C.m;
    M.h += C.h;
    M.S += C.S;
  }
  const Expansion e = expand(m.mu, F.d, M);
  add_pull(F, e, Vec3::Zero());
  if (carries) ws.field[i + 1].Q = -(C.m * e.dh.x() + 2 * (e.dS * C.h).x());
}

}   // namespace

void earth_field(const Model& m, Workspace& ws, const double* q) {
  auto reset = [](Workspace::Field& F) {
    F.n.setZero();
    F.f.setZero();
    F.Q = 0;
  };
  reset(ws.root_field);
  for (Workspace::Field& F : ws.field) reset(F);
  if (m.field == GravityModel::None) return;
  const bool exact = m.field == GravityModel::Exact;
  if (exact)
    exact_pull(m.mu, m.root_gravity, ws.root_field);
  else
    gradient_pull(m, ws, q, -1, m.root_gravity, ws.root_field);
  for (std::size_t i = 0; i < m.nodes.size(); ++i) {
    if (exact)
      exact_pull(m.mu, m.nodes[i], ws.field[i]);
    else
      gradient_pull(m, ws, q, static_cast<int>(i), m.nodes[i], ws.field[i]);
  }
}

}   // namespace flexsim::spatial
