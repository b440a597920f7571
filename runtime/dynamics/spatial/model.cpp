// The spatial model's chain (SPATIAL.md S2, S3; flexible units of fixed length): the description checked and
// turned into the recursion's bodies.  docs/spatial.md, "The tree".
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "flexsim/spatial/dynamics.hpp"

namespace flexsim::spatial {

namespace {

/// Appends a coordinate to q (the planar model's machinery: coordinates.hpp).
int add_coordinate(Model& m, Coordinate c) {
  const bool spec = c.specified();
  m.slot.push_back(spec ? static_cast<int>(m.specified.size()) : -1);
  (spec ? m.specified : m.integrated).push_back(m.n);
  m.coords.push_back(std::move(c));
  return m.n++;
}

/// A coordinate of the scene's specification `spec` (key), checked within [lo, hi].
int add_coordinate(Model& m, const std::string& name, CoordKind kind, int unit, const CoordSpec& spec,
                   const std::string& key, Range range, bool angle) {
  check_coord(spec, key, range.lo, range.hi, angle);
  Coordinate c = from_spec(name, kind, unit, spec, spec.initial, spec.rate, 0);
  c.range = angle ? Range{spec.lo, spec.hi} : range;
  return add_coordinate(m, std::move(c));
}

/// A line mass m on [x0, x1] of the x axis: first moment and inertia about the origin.
void add_line_mass(Node& b, double m, double x0, double x1) {
  b.mass += m;
  b.lines.push_back({m, x0, x1});
  b.h.x() += m * (x0 + x1) / 2;
  const double second = m * (x0 * x0 + x0 * x1 + x1 * x1) / 3;   // int x^2 dm
  b.I(1, 1) += second;
  b.I(2, 2) += second;
}

/// A point mass at x on the x axis with principal inertia J in the body's axes.
void add_point(Node& b, double m, double x, const Vec3& J) {
  b.mass += m;
  b.points.push_back({m, x});
  b.J_own += J;
  b.J_at = x;
  b.h.x() += m * x;
  b.I += J.asDiagonal();
  b.I(1, 1) += m * x * x;
  b.I(2, 2) += m * x * x;
}

constexpr Range kAll{};

/// Unit k's modal data: bending in two planes and twist on a fixed-length unit (SPATIAL.md S3).
void check_unit_modes(const UnitDesc& u, const std::string& key) {
  const bool flexible = u.modes != 0 || u.modes_w != 0 || u.torsion_modes != 0;
  if (u.modes < 0) model_error(key + ".modes", "must be >= 0");
  if (u.modes_w < 0) model_error(key + ".modes_w", "must be >= 0");
  if (u.torsion_modes < 0 || u.torsion_modes > kMaxTorsionModes)
    model_error(key + ".torsion_modes", "must be 0.." + std::to_string(kMaxTorsionModes));
  if (u.longitudinal_modes != 0)
    model_error(key + ".longitudinal_modes", "the spatial model has no longitudinal modes so far");
  if (flexible && u.deployable)
    model_error(key + ".modes", "a telescopic spatial unit is rigid so far (modes, modes_w, torsion_modes: 0)");
  check_vector(u.deflection, u.modes, key + ".deflection.initial");
  check_vector(u.deflection_rate, u.modes, key + ".deflection.rate");
  check_vector(u.deflection_w, u.modes_w, key + ".deflection_w.initial");
  check_vector(u.deflection_w_rate, u.modes_w, key + ".deflection_w.rate");
  check_vector(u.twist, u.torsion_modes, key + ".twist.initial");
  check_vector(u.twist_rate, u.torsion_modes, key + ".twist.rate");
  check_damping(u.modal_damping, u.modes, key + ".modal_damping");
  check_damping(u.modal_damping_w, u.modes_w, key + ".modal_damping_w");
  if (u.modes > 0) require_positive(u.slewing.EI, key + ".slewing.EI");
  if (u.modes_w > 0) require_positive(u.slewing_w.EI_w, key + ".slewing.EI_w");
  if (u.torsion_modes > 0) {
    require_positive(u.slewing_w.GJ, key + ".slewing.GJ");
    require_positive(u.slewing_w.torsional_inertia, key + ".slewing.torsional_inertia");
  }
  if (u.slewing.stiffening != 0 && u.slewing.stiffening != 1)
    model_error(key + ".slewing.stiffening", "must be true or false");
  if (u.slewing.stiffening != 0 && u.modes + u.modes_w == 0)
    model_error(key + ".slewing.stiffening",
                "needs bending modes (modes or modes_w >= 1): a member without bending does not shorten");
}

void check_unit(const UnitDesc& u, const std::string& key) {
  check_unit_modes(u, key);
  require_positive(u.slewing.L, key + ".slewing.length");
  require_nonnegative(u.slewing.m, key + ".slewing.mass");
  if (u.deployable) {
    require_positive(u.deployable->L, key + ".deployable.length");
    require_nonnegative(u.deployable->m, key + ".deployable.mass");
  }
  require_nonnegative(u.joint.mass, key + ".joint.mass");
  require_nonnegative(u.joint.rotor_inertia, key + ".joint.rotor_inertia");
  if (!u.joint.rigid) {
    require_nonnegative(u.joint.stiffness, key + ".joint.stiffness");
    require_nonnegative(u.joint.damping, key + ".joint.damping");
  }
  const Vec3 a(u.joint.axis[0], u.joint.axis[1], u.joint.axis[2]);
  if (!a.allFinite() || a.norm() == 0) model_error(key + ".joint.axis", "must be a nonzero vector");
  if (u.payload) {
    require_nonnegative(u.payload->mass, key + ".payload.mass");
    require_nonnegative(u.payload->inertia_x, key + ".payload.inertia");
    require_nonnegative(u.payload->inertia_y, key + ".payload.inertia");
    require_nonnegative(u.payload->inertia, key + ".payload.inertia");
  }
}

/// Unit k's modal coordinates, `count` of them from `initial` and `rate` (empty: zero).
void add_modal_coordinates(Model& m, const std::string& prefix, CoordKind kind, int count, int unit,
                           const std::vector<double>& initial, const std::vector<double>& rate) {
  for (Coordinate& c : modal_coordinates(prefix, kind, count, unit, initial, rate)) add_coordinate(m, std::move(c));
}

/// A fixed-length unit with modes: `slew` (its joint and rigid part: m_J, a rigid joint's rotor)
/// becomes the flexible body of Model::Flex, its line mass and the payload's point mass the
/// kernel's, the payload's rotary inertia a Fixed node at the tip; returns the next unit's offset
/// in the tip frame (zero).
Vec3 add_flexible_body(Model& m, const UnitDesc& u, int k, Node& slew, double m_tip, const Vec3& J_tip) {
  const std::string num = std::to_string(k + 1);
  Flex f;
  f.unit = k;
  f.node = static_cast<int>(m.nodes.size());
  f.eta0 = m.n;
  f.nv = u.modes;
  f.nw = u.modes_w;
  f.nt = u.torsion_modes;
  f.stiffening = u.slewing.stiffening != 0;
  f.params.m = u.slewing.m;
  f.params.L = u.slewing.L;
  f.params.EI = u.slewing.EI;
  f.params.EI_w = u.slewing_w.EI_w;
  f.params.GJ = u.slewing_w.GJ;
  f.params.iota = u.slewing_w.torsional_inertia;
  f.params.m_tip = m_tip;
  f.damping = u.modal_damping;
  f.damping.resize(f.nv, 0.0);
  for (int j = 0; j < f.nw; ++j) f.damping.push_back(u.modal_damping_w.empty() ? 0 : u.modal_damping_w[j]);
  f.damping.resize(f.size(), 0.0);
  f.kernel = generated::find_spatial_unit_kernel(f.nv, f.nw, f.nt);
  if (!f.kernel || f.size() > Workspace::kMaxEta)
    model_error("units[" + std::to_string(k) + "].modes",
                "the spatial kernel catalogue has no unit with modes " + std::to_string(f.nv) + ", modes_w " +
                    std::to_string(f.nw) + ", torsion_modes " + std::to_string(f.nt) + " (it holds modes 0.." +
                    std::to_string(generated::kMaxSpatialModes) + ", modes_w 0.." +
                    std::to_string(generated::kMaxSpatialModesW) + ", torsion_modes 0.." +
                    std::to_string(generated::kMaxSpatialTorsionModes) + ")");
  if (m.orbit && m.field == GravityModel::Exact)
    model_error("environment.gravity", "exact is not applied to a flexible spatial unit's modes yet (units[" +
                                           std::to_string(k) + "]): gradient is");
  add_modal_coordinates(m, "delta_" + num + "_", CoordKind::Delta, f.nv, k, u.deflection, u.deflection_rate);
  add_modal_coordinates(m, "delta_w_" + num + "_", CoordKind::Delta, f.nw, k, u.deflection_w, u.deflection_w_rate);
  add_modal_coordinates(m, "tau_" + num + "_", CoordKind::Twist, f.nt, k, u.twist, u.twist_rate);
  slew.flex = static_cast<int>(m.flex.size());
  m.unit_flex.back() = slew.flex;
  m.flex.push_back(std::move(f));
  m.nodes.push_back(slew);
  m.unit_length.push_back(-1);
  if (J_tip != Vec3::Zero()) {   // turning with the tip frame C_k R_z(v'(L)) R_y(-w'(L)) R_x(tau(L))
    Node payload;
    payload.type = Node::Fixed;
    payload.coord = -1;
    payload.I = J_tip.asDiagonal();
    payload.J_own = J_tip;
    m.nodes.push_back(payload);
  }
  return Vec3::Zero();
}

/// Unit k's bodies: [rotor (flexible joint)], the slewing body, [the deployable body], hanging
/// from the previous node at `offset`; returns the offset of the unit's tip in its last node.
Vec3 add_unit(Model& m, const UnitDesc& u, int k, const Vec3& offset) {
  const std::string num = std::to_string(k + 1);
  const Vec3 a = Vec3(u.joint.axis[0], u.joint.axis[1], u.joint.axis[2]).normalized();
  const Mat3 rotor = u.joint.rotor_inertia * a * a.transpose();   // J_R a a^T
  const bool tele = u.deployable.has_value();
  Vec3 J_tip = Vec3::Zero();
  double m_tip = 0;
  if (u.payload) {
    m_tip = u.payload->mass;
    J_tip = Vec3(u.payload->inertia_x, u.payload->inertia_y, u.payload->inertia);
  }
  Node slew;
  slew.axis = a;
  slew.axis_index = -1;
  for (int i = 0; i < 3; ++i)
    if (a == Vec3::Unit(i)) slew.axis_index = i;
  slew.offset = offset;
  const std::string key = "units[" + std::to_string(k) + "]";
  slew.coord = add_coordinate(m, "alpha_" + num, CoordKind::Alpha, k, u.alpha, key + ".alpha", kAll, true);
  m.unit_flex.push_back(-1);
  m.unit_alpha.push_back(slew.coord);
  slew.mass = u.joint.mass;   // m_J at D_k, the origin
  slew.points.push_back({u.joint.mass, 0});
  if (u.joint.rigid) {
    slew.I = rotor;
    m.unit_beta.push_back(-1);
  } else {   // the rotor turns alpha about a, the unit beta further
    Node r = slew;
    r.I = rotor;
    m.nodes.push_back(r);
    const int axis_index = slew.axis_index;
    slew = Node{};
    slew.axis = a;
    slew.axis_index = axis_index;
    Coordinate beta = coord("beta_" + num, CoordKind::Beta);   // free, from the scene's beta(0)
    beta.unit = k;
    beta.initial = u.beta0;
    beta.rate = u.beta_rate0;
    slew.coord = add_coordinate(m, std::move(beta));
    slew.K = u.joint.stiffness;
    slew.c = u.joint.damping;
    m.unit_beta.push_back(slew.coord);
  }
  if (u.modes + u.modes_w + u.torsion_modes > 0) return add_flexible_body(m, u, k, slew, m_tip, J_tip);
  add_line_mass(slew, u.slewing.m, 0, u.slewing.L);
  if (!tele) {
    add_point(slew, m_tip, u.slewing.L, J_tip);
    m.nodes.push_back(slew);
    m.unit_length.push_back(-1);
    return Vec3(u.slewing.L, 0, 0);
  }
  m.nodes.push_back(slew);
  Node dep;   // origin at the tip x = l: the deployable material on [-L_d, 0], the payload at 0
  dep.type = Node::Prismatic;
  dep.axis = Vec3::UnitX();
  dep.axis_index = 0;
  dep.coord =
      add_coordinate(m, "length_" + num, CoordKind::Length, k, u.length, key + ".length", length_range(u), false);
  dep.expanded_by_parent = true;   // about D_k, as the planar unit's
  m.unit_length.push_back(dep.coord);
  add_line_mass(dep, u.deployable->m, -u.deployable->L, 0);
  add_point(dep, m_tip, 0, J_tip);
  m.nodes.push_back(dep);
  return Vec3::Zero();
}

/// Orbit scenes: the field, the reference circular orbit (MODEL.md §9) and the platform's
/// material for it.
void set_orbit(Model& m, const SystemDesc& d) {
  const Environment& env = d.env;
  require_positive(env.mu, "environment.mu");
  require_positive(env.earth_radius, "environment.earth_radius");
  if (!std::isfinite(env.altitude) || env.altitude <= -env.earth_radius) {
    model_error("environment.altitude", "must be finite and put the orbit outside the Earth's centre");
  }
  if (!std::isfinite(env.theta0)) model_error("environment.theta0", "must be a finite number");
  if (env.gravity == GravityModel::Uniform) model_error("environment.gravity", "uniform gravity needs type: ground");
  m.orbit = true;
  m.field = env.gravity;
  m.mu = env.mu;
  m.r0 = env.earth_radius + env.altitude;
  m.n0 = std::sqrt(env.mu / (m.r0 * m.r0 * m.r0));
}

/// The platform's modal data (SPATIAL.md S3: bending along y_1 and z_1, no longitudinal modes).
void check_platform_modes(const PlatformDesc& p) {
  if (p.modes < 0) model_error("platform.modes", "must be >= 0");
  if (p.modes_w < 0) model_error("platform.modes_w", "must be >= 0");
  if (p.longitudinal_modes != 0)
    model_error("platform.longitudinal_modes", "the spatial model has no longitudinal modes so far");
  check_vector(p.deflection, p.modes, "platform.deflection.initial");
  check_vector(p.deflection_rate, p.modes, "platform.deflection.rate");
  check_vector(p.deflection_w, p.modes_w, "platform.deflection_w.initial");
  check_vector(p.deflection_w_rate, p.modes_w, "platform.deflection_w.rate");
  check_damping(p.modal_damping, p.modes, "platform.modal_damping");
  check_damping(p.modal_damping_w, p.modes_w, "platform.modal_damping_w");
  if (p.modes > 0) require_positive(p.beam.EI, "platform.EI");
  if (p.modes_w > 0) require_positive(p.EI_w, "platform.EI_w");
  if (p.beam.stiffening != 0 && p.beam.stiffening != 1) model_error("platform.stiffening", "must be true or false");
  if (p.beam.stiffening != 0 && p.modes + p.modes_w == 0)
    model_error("platform.stiffening",
                "needs bending modes (modes or modes_w >= 1): a member without bending does not shorten");
}

/// A flexible platform (Model::PlatformFlex): its kernel and its modal coordinates, right after the
/// platform's six.
void add_flexible_platform(Model& m, const PlatformDesc& p) {
  PlatformFlex& f = m.platform;
  f.eta0 = m.n;
  f.nv = p.modes;
  f.nw = p.modes_w;
  f.stiffening = p.beam.stiffening != 0;
  f.params.m = p.beam.m;
  f.params.L = p.beam.L;
  f.params.EI = p.beam.EI;
  f.params.EI_w = p.EI_w;
  f.damping = p.modal_damping;
  f.damping.resize(f.nv, 0.0);
  for (int j = 0; j < f.nw; ++j) f.damping.push_back(p.modal_damping_w.empty() ? 0 : p.modal_damping_w[j]);
  f.kernel = generated::find_spatial_platform_kernel(f.nv, f.nw);
  if (!f.kernel)
    model_error("platform.modes", "the spatial kernel catalogue has no platform with modes " + std::to_string(f.nv) +
                                      ", modes_w " + std::to_string(f.nw) + " (it holds modes 0.." +
                                      std::to_string(generated::kMaxSpatialPlatformModes) + ", modes_w 0.." +
                                      std::to_string(generated::kMaxSpatialPlatformModesW) + ")");
  if (m.orbit && m.field == GravityModel::Exact)
    model_error("environment.gravity", "exact is not applied to a flexible spatial platform's modes yet: gradient is");
  add_modal_coordinates(m, "platform_delta_", CoordKind::Delta, f.nv, -1, p.deflection, p.deflection_rate);
  add_modal_coordinates(m, "platform_delta_w_", CoordKind::Delta, f.nw, -1, p.deflection_w, p.deflection_w_rate);
}

/// Free and orbit scenes: the rigid platform (line mass on [-L_p/2, L_p/2] and hub) is the root,
/// 6 dof; the base s a prismatic body along x_1 carrying the base mass and unit 1's joint mass.
void add_platform(Model& m, const SystemDesc& d) {
  if (!d.platform)
    model_error("platform", std::string("a") + (m.orbit ? "n orbit" : " free") + " scene needs a platform");
  const PlatformDesc& p = *d.platform;
  check_platform_modes(p);
  require_positive(p.beam.L, "platform.length");
  require_nonnegative(p.beam.m, "platform.mass");
  require_nonnegative(p.hub.mass, "platform.hub.mass");
  for (double J : p.hub.inertia) require_nonnegative(J, "platform.hub.inertia");
  m.free_root = true;
  if (m.orbit) {   // D_1 = (r cos theta, r sin theta, z_1), psi_1 = theta + pitch, as the planar model's (MODEL.md §9)
    Coordinate r = coord("r", CoordKind::R);
    r.initial = m.r0;
    add_coordinate(m, r);
    Coordinate th = coord("theta", CoordKind::Theta);
    th.initial = d.env.theta0;
    th.rate = m.n0;
    add_coordinate(m, th);
    add_coordinate(m, coord("z_1", CoordKind::Z));
    check_coord(p.pitch, "platform.pitch", kAll.lo, kAll.hi, true);
    // a specified pitch rides the initial circular orbit
    Coordinate pitch = from_spec("pitch", CoordKind::PlatformPsi, -1, p.pitch, d.env.theta0 + p.pitch.initial,
                                 m.n0 + p.pitch.rate, m.n0);
    pitch.range = {p.pitch.lo, p.pitch.hi};   // of the pitch psi_1 - theta
    add_coordinate(m, pitch);
  } else {
    add_coordinate(m, coord("x_1", CoordKind::X));
    add_coordinate(m, coord("y_1", CoordKind::Y));
    add_coordinate(m, coord("z_1", CoordKind::Z));
    add_coordinate(m, "pitch", CoordKind::PlatformPsi, -1, p.pitch, "platform.pitch", kAll, true);
  }
  add_coordinate(m, "roll", CoordKind::Roll, -1, p.roll, "platform.roll", kAll, true);
  const int yaw = add_coordinate(m, "yaw", CoordKind::Yaw, -1, p.yaw, "platform.yaw", kAll, true);
  if (m.slot[yaw] < 0 && !(p.hub.inertia[0] > 0)) {
    model_error("platform.hub.inertia",
                "a free yaw needs J_x > 0 (a line-mass platform has no inertia about its axis)");
  }
  const bool flexible = p.modes + p.modes_w > 0;
  if (flexible) add_flexible_platform(m, p);
  // a flexible platform's beam is its kernel's (PlatformFlex): the root's rigid inertia is the hub's
  const double beam = flexible ? 0 : p.beam.m;
  m.root_mass = beam + p.hub.mass;
  const double across = beam * p.beam.L * p.beam.L / 12;
  m.root_I = Vec3(p.hub.inertia[0], p.hub.inertia[1] + across, p.hub.inertia[2] + across).asDiagonal();
  if (p.beam.m + p.hub.mass <= 0) model_error("platform.mass", "a free platform needs mass");
  if (!flexible) add_line_mass(m.root_gravity, p.beam.m, -p.beam.L / 2, p.beam.L / 2);
  add_point(m.root_gravity, p.hub.mass, 0, Vec3(p.hub.inertia[0], p.hub.inertia[1], p.hub.inertia[2]));
}

}   // namespace

Model Model::build(const SystemDesc& d) {
  Model m;
  m.desc = d;
  if (d.units.empty() && d.env.type == EnvType::Ground) model_error("units", "a ground scene needs at least one unit");
  for (std::size_t k = 0; k < d.units.size(); ++k) check_unit(d.units[k], "units[" + std::to_string(k) + "]");
  if (d.env.type == EnvType::Orbit) set_orbit(m, d);
  if (d.env.type == EnvType::Free || d.env.type == EnvType::Orbit) {
    // no field at all in a free scene; Gradient is only Environment's default (an orbit's), read as none there
    if (d.env.type == EnvType::Free && d.env.gravity != GravityModel::None && d.env.gravity != GravityModel::Gradient) {
      model_error("environment.gravity", "a free scene has no gravity");
    }
    add_platform(m, d);
    require_nonnegative(d.base.mass, "base.mass");
    if (!d.units.empty()) {
      Node base;
      base.type = Node::Prismatic;
      base.axis = Vec3::UnitX();
      base.axis_index = 0;
      base.coord = add_coordinate(m, "s", CoordKind::Dx, 0, d.base.s, "base.s", base_range(*d.platform), false);
      m.nodes.push_back(base);
    } else {   // no units, no s: the base mass sits at the platform's origin (as the reference has it)
      m.root_mass += d.base.mass;
      m.root_gravity.points.push_back({d.base.mass, 0});
    }
  } else {
    if (d.platform) model_error("platform", "a ground scene has no platform (its first joint is fixed at the origin)");
    if (d.env.gravity == GravityModel::Uniform) {
      if (!std::isfinite(d.env.g)) model_error("environment.g", "must be a finite number");
      m.gravity = Vec3(0, -d.env.g, 0);
    } else if (d.env.gravity != GravityModel::None) {
      model_error("environment.gravity", "a ground scene takes gravity: none or uniform");
    }
  }
  Vec3 tip = Vec3::Zero();
  for (std::size_t k = 0; k < d.units.size(); ++k) {
    // the joint mass of unit 1 in a free scene rides on the base body, at the same point
    if (k == 0 && m.free_root) {
      m.nodes.back().mass = d.units[0].joint.mass + d.base.mass;
      m.nodes.back().points.push_back({m.nodes.back().mass, 0});
      UnitDesc u = d.units[0];
      u.joint.mass = 0;
      tip = add_unit(m, u, 0, tip);
    } else {
      tip = add_unit(m, d.units[k], static_cast<int>(k), tip);
    }
  }
  return m;
}

}   // namespace flexsim::spatial
