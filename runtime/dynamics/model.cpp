#include "flexsim/model.hpp"

#include <algorithm>
#include <cmath>

#include "flexsim/kernel_provider.hpp"

namespace flexsim {
namespace gen = generated;

namespace {

constexpr double kPi = 3.14159265358979323846;

void check_segment(const Segment& s, const std::string& key, bool need_ea) {
  require_positive(s.m, key + ".mass");
  require_positive(s.L, key + ".length");
  require_positive(s.EI, key + ".EI");
  if (need_ea) require_positive(s.EA, key + ".EA");
  if (s.stiffening != 0 && s.stiffening != 1) model_error(key + ".stiffening", "must be true or false");
}

/// The foreshortening kernels (MODEL.md §2a) of a body one of whose members has stiffening on,
/// or nullptr.  `keys` name the members (slewing, deployable) for the error of a rigid body.
const gen::StiffeningKernel* stiffening_kernel(const gen::BodyKernel& k, const gen::BodyParams& p,
                                               const std::string& key_s, const std::string& key_d) {
  const bool on_s = p.slewing.stiffening != 0, on_d = p.deployable.stiffening != 0;
  if (!on_s && !on_d) return nullptr;
  const std::string key = (on_s ? key_s : key_d) + ".stiffening";
  if (k.s == 0) model_error(key, "needs transverse modes (modes >= 1): a member without bending does not shorten");
  const gen::StiffeningKernel* st = kernels::find_stiffening(k.kind, k.s, k.r, k.telescopic, k.flex_joint);
  if (!st) model_error(key, std::string("no generated foreshortening kernel for ") + k.name);
  return st;
}

void check_modes(int s, int r, const std::string& key) {
  if (s < 0) model_error(key + ".modes", "must be >= 0");
  if (r < 0) model_error(key + ".longitudinal_modes", "must be >= 0");
}

/// A body type's kernels (the catalogue's, or built on demand: kernel_provider.hpp), or an error of
/// the mode count that took it beyond the catalogue (`key`.modes, else .longitudinal_modes).
const gen::BodyKernel* body_kernel(gen::BodyKind kind, int s, int r, bool tele, bool flex, const std::string& key) {
  const gen::BodyKernel* k = nullptr;
  try {
    k = kernels::find_body(kind, s, r, tele, flex);
  } catch (const kernels::KernelError& e) {
    model_error(key + (s > gen::kMaxModes || r <= gen::kMaxLongitudinalModes ? ".modes" : ".longitudinal_modes"),
                e.what());
  }
  if (!k) model_error(key, "no generated kernel for this body type");
  return k;
}

}   // namespace

std::vector<std::string> controllable_coordinates(const SystemDesc& d) {
  std::vector<std::string> names;
  if (d.model == ModelKind::Spatial && d.env.type != EnvType::Ground) {
    names = {"pitch", "roll", "yaw", "s"};   // the spatial platform's attitude, free or in orbit
  } else if (d.env.type == EnvType::Orbit) {
    names = {"pitch", "s"};
  }
  for (std::size_t k = 0; k < d.units.size(); ++k) {
    names.push_back("alpha_" + std::to_string(k + 1));
    if (d.units[k].deployable) names.push_back("length_" + std::to_string(k + 1));
  }
  return names;
}

bool is_angle_coordinate(const std::string& name) {
  return name == "pitch" || name == "roll" || name == "yaw" || name.rfind("alpha_", 0) == 0;
}

namespace {

/// The environment's checks, and the reference circular orbit (r0, n0).
void set_environment(Model& m, const SystemDesc& desc) {
  const Environment& env = desc.env;
  m.env = env.type;
  m.gravity = env.gravity;
  require_positive(env.mu, "environment.mu");
  m.mu = env.mu;
  m.g = env.g;
  if (env.type == EnvType::Orbit) {
    require_positive(env.earth_radius, "environment.earth_radius");
    require_finite(env.altitude, "environment.altitude");
    if (env.altitude <= -env.earth_radius)
      model_error("environment.altitude", "puts the orbit inside the Earth's centre");
    require_finite(env.theta0, "environment.theta0");
    if (env.gravity == GravityModel::Uniform) model_error("environment.gravity", "uniform gravity needs type: ground");
    if (!desc.platform) model_error("platform", "an orbit scene needs a platform");
    m.r0 = env.earth_radius + env.altitude;
    m.n0 = std::sqrt(env.mu / (m.r0 * m.r0 * m.r0));
  } else {
    if (desc.platform)
      model_error("platform", "a ground scene has no platform (its first joint is fixed at the origin)");
    if (desc.units.empty()) model_error("units", "a ground scene needs at least one unit");
    if (env.gravity == GravityModel::Gradient || env.gravity == GravityModel::Exact) {
      model_error("environment.gravity", "a ground scene takes gravity: none or uniform");
    }
    if (env.gravity == GravityModel::Uniform) require_finite(env.g, "environment.g");
  }
  if (env.gravity == GravityModel::Exact) {
    model_error(
        "environment.gravity",
        "exact (quadrature) gravity is not offered: the gradient expansion leaves out at most 2e-7 of the tidal "
        "potential on the paper's scenes (docs/scenes.md); use gradient");
  }
}

/// Appends a body's coordinates to the model's q, after the body itself.
void add_coordinate(Model& m, Coordinate c) {
  c.body = static_cast<int>(m.bodies.size()) - 1;
  c.local = static_cast<int>(m.coords.size()) - m.bodies.back().offset;
  m.coords.push_back(std::move(c));
}

/// Modal coordinates prefix_1 ... prefix_count with their initial values and rates.
void add_modal_coordinates(Model& m, const std::string& prefix, CoordKind kind, int count, int unit,
                           const std::vector<double>& initial, const std::vector<double>& rate) {
  for (Coordinate& c : modal_coordinates(prefix, kind, count, unit, initial, rate)) add_coordinate(m, c);
}

/// The platform body (r, theta, psi_1, delta, eps), orbit scenes.
void add_platform(Model& m, const SystemDesc& desc) {
  const Environment& env = desc.env;
  const PlatformDesc& p = *desc.platform;
  check_segment(p.beam, "platform", p.longitudinal_modes > 0);
  check_modes(p.modes, p.longitudinal_modes, "platform");
  check_vector(p.deflection, p.modes, "platform.deflection.initial");
  check_vector(p.deflection_rate, p.modes, "platform.deflection.rate");
  check_vector(p.longitudinal, p.longitudinal_modes, "platform.longitudinal.initial");
  check_vector(p.longitudinal_rate, p.longitudinal_modes, "platform.longitudinal.rate");
  check_damping(p.modal_damping, p.modes, "platform.modal_damping");
  check_coord(p.pitch, "platform.pitch", -INFINITY, INFINITY, true);
  Body b;
  b.kernel = body_kernel(gen::BodyKind::Platform, p.modes, p.longitudinal_modes, false, false, "platform");
  b.platform = true;
  b.params.slewing = p.beam;
  b.offset = 0;
  b.n = b.kernel->n;
  b.psi_local = 2;
  b.stiffening = stiffening_kernel(*b.kernel, b.params, "platform", "platform");
  b.modal_damping = p.modal_damping;
  b.modal_damping.resize(p.modes, 0.0);
  m.bodies.push_back(b);
  Coordinate r = coord("r", CoordKind::R);
  r.initial = m.r0;
  add_coordinate(m, r);
  Coordinate th = coord("theta", CoordKind::Theta);
  th.initial = env.theta0;
  th.rate = m.n0;
  add_coordinate(m, th);
  // psi_1 = theta + pitch; a specified pitch rides the initial circular orbit (MODEL.md §9)
  Coordinate pitch =
      from_spec("pitch", CoordKind::PlatformPsi, -1, p.pitch, env.theta0 + p.pitch.initial, m.n0 + p.pitch.rate, m.n0);
  pitch.range = {p.pitch.lo, p.pitch.hi};   // of the pitch psi_1 - theta, as the desired pitch is
  add_coordinate(m, pitch);
  add_modal_coordinates(m, "platform_delta_", CoordKind::Delta, p.modes, -1, p.deflection, p.deflection_rate);
  add_modal_coordinates(m, "platform_eps_", CoordKind::Eps, p.longitudinal_modes, -1, p.longitudinal,
                        p.longitudinal_rate);
}

void check_unit(const UnitDesc& u, const std::string& key) {
  const bool tele = u.deployable.has_value();
  check_segment(u.slewing, key + ".slewing", u.longitudinal_modes > 0);
  if (tele) check_segment(*u.deployable, key + ".deployable", u.longitudinal_modes > 0);
  check_modes(u.modes, u.longitudinal_modes, key);
  require_nonnegative(u.joint.mass, key + ".joint.mass");
  require_nonnegative(u.joint.rotor_inertia, key + ".joint.rotor_inertia");
  if (!u.joint.rigid) {
    require_positive(u.joint.stiffness, key + ".joint.stiffness");
    require_nonnegative(u.joint.damping, key + ".joint.damping");
    require_finite(u.beta0, key + ".beta.initial");
    require_finite(u.beta_rate0, key + ".beta.rate");
  } else if (u.joint.damping != 0) {
    model_error(key + ".joint.damping", "a rigid joint has no damper");
  }
  if (u.payload) {
    require_nonnegative(u.payload->mass, key + ".payload.mass");
    require_nonnegative(u.payload->inertia, key + ".payload.inertia");
  }
  check_vector(u.deflection, u.modes, key + ".deflection.initial");
  check_vector(u.deflection_rate, u.modes, key + ".deflection.rate");
  check_vector(u.longitudinal, u.longitudinal_modes, key + ".longitudinal.initial");
  check_vector(u.longitudinal_rate, u.longitudinal_modes, key + ".longitudinal.rate");
  check_damping(u.modal_damping, u.modes, key + ".modal_damping");
  check_coord(u.alpha, key + ".alpha", -INFINITY, INFINITY, true);
  if (tele) check_coord(u.length, key + ".length", length_range(u).lo, length_range(u).hi);
}

/// Unit k's body, bound to its generated kernel, and its coordinates (d_x, d_y, alpha, [psi],
/// delta, eps, [l]).
void add_unit(Model& m, const SystemDesc& desc, std::size_t k) {
  const UnitDesc& u = desc.units[k];
  const std::string key = "units[" + std::to_string(k) + "]";
  const std::string num = std::to_string(k + 1);
  const bool tele = u.deployable.has_value();
  const bool on_platform = (k == 0 && desc.env.type == EnvType::Orbit);
  check_unit(u, key);
  Body b;
  b.kernel = body_kernel(gen::BodyKind::Unit, u.modes, u.longitudinal_modes, tele, !u.joint.rigid, key);
  b.unit = static_cast<int>(k);
  b.params.slewing = u.slewing;
  if (tele) b.params.deployable = *u.deployable;
  b.params.m_J = u.joint.mass + (on_platform ? desc.base.mass : 0.0);
  b.params.J_R = u.joint.rotor_inertia;
  b.params.K = u.joint.rigid ? 0 : u.joint.stiffness;
  if (u.payload) {
    b.params.m_tip = u.payload->mass;
    b.params.J_tip = u.payload->inertia;
    b.payload = b.kernel->payload;   // no payload: no payload terms evaluated
  }
  b.offset = static_cast<int>(m.coords.size());
  b.n = b.kernel->n;
  b.stiffening = stiffening_kernel(*b.kernel, b.params, key + ".slewing", key + ".deployable");
  b.psi_local = u.joint.rigid ? 2 : 3;
  b.joint_damping = u.joint.rigid ? 0 : u.joint.damping;
  b.modal_damping = u.modal_damping;
  b.modal_damping.resize(u.modes, 0.0);
  m.bodies.push_back(b);

  // the root offset d: on the platform d_x is the base position s; elsewhere d is locked at 0
  const int unit = static_cast<int>(k);
  CoordSpec offset;   // locked at 0
  Range offset_range{0, 0};
  if (on_platform) {
    offset_range = base_range(*desc.platform);
    check_coord(desc.base.s, "base.s", offset_range.lo, offset_range.hi);
    offset = desc.base.s;
  }
  Coordinate dx =
      from_spec(on_platform ? "s" : "d_x_" + num, CoordKind::Dx, unit, offset, offset.initial, offset.rate, 0);
  dx.range = offset_range;
  add_coordinate(m, dx);
  Coordinate dy = from_spec("d_y_" + num, CoordKind::Dy, unit, CoordSpec{}, 0, 0, 0);
  dy.range = {0, 0};
  add_coordinate(m, dy);
  Coordinate alpha = from_spec("alpha_" + num, CoordKind::Alpha, unit, u.alpha, u.alpha.initial, u.alpha.rate, 0);
  alpha.range = {u.alpha.lo, u.alpha.hi};
  add_coordinate(m, alpha);
  if (!u.joint.rigid) {
    Coordinate ps = coord("psi_" + num, CoordKind::UnitPsi);   // set from beta(0) by initial_state()
    ps.unit = unit;
    add_coordinate(m, ps);
  }
  add_modal_coordinates(m, "delta_" + num + "_", CoordKind::Delta, u.modes, unit, u.deflection, u.deflection_rate);
  add_modal_coordinates(m, "eps_" + num + "_", CoordKind::Eps, u.longitudinal_modes, unit, u.longitudinal,
                        u.longitudinal_rate);
  if (tele) {
    Coordinate l = from_spec("length_" + num, CoordKind::Length, unit, u.length, u.length.initial, u.length.rate, 0);
    l.range = length_range(u);
    add_coordinate(m, l);
  }
}

/// Attachment kernels: body i is the parent of body i + 1 (the last one's gives its tip, for outputs).
void bind_attachments(Model& m) {
  for (Body& b : m.bodies) {
    const gen::BodyKernel& k = *b.kernel;
    b.attach = kernels::find_attach(k.kind, k.s, k.r, k.telescopic, k.flex_joint);
    if (!b.attach) model_error("units", std::string("no attachment kernel for ") + k.name);
  }
}

/// The specified coordinates q_s (per body and in the model) and the integrated ones.
void sort_coordinates(Model& m) {
  m.n = static_cast<int>(m.coords.size());
  for (int i = 0; i < m.n; ++i) {
    Coordinate& c = m.coords[i];
    if (c.specified()) {
      Body& b = m.bodies[c.body];
      b.spec[b.n_spec++] = c.local;
      if (c.local < 3) ++b.n_spec_joint;
      m.specified.push_back(i);
    } else {
      Body& b = m.bodies[c.body];
      b.free[b.n_free++] = c.local;
      m.integrated.push_back(i);
    }
  }
}

/// What the planar model cannot represent of system.hpp's spatial additions is refused, not
/// ignored (payload J_x and J_y are: a planar payload turns about z only).
void refuse_spatial(const SystemDesc& d) {
  if (d.model == ModelKind::Spatial) {
    model_error("model",
                "a spatial system is built by flexsim::spatial::Model, not by the planar model (docs/spatial.md, "
                "\"What runs\")");
  }
  if (d.env.type == EnvType::Free) model_error("environment.type", "free scenes need model: spatial");
  for (std::size_t k = 0; k < d.units.size(); ++k) {
    const UnitDesc& u = d.units[k];
    const std::string unit = "units[" + std::to_string(k) + "]";
    const auto& a = u.joint.axis;
    if (a[0] != 0 || a[1] != 0 || !(a[2] > 0)) model_error(unit + ".joint.axis", "the planar model turns about z only");
    if (u.modes_w != 0) model_error(unit + ".modes_w", "needs model: spatial");
    if (u.torsion_modes != 0) model_error(unit + ".torsion_modes", "needs model: spatial");
    for (const auto& [w, key] : {std::pair{&u.slewing_w, ".slewing"}, std::pair{&u.deployable_w, ".deployable"}}) {
      if (w->EI_w != 0 || w->GJ != 0 || w->torsional_inertia != 0)
        model_error(unit + key, "EI_w, GJ, torsional_inertia need model: spatial");
    }
    if (!u.deflection_w.empty() || !u.deflection_w_rate.empty())
      model_error(unit + ".deflection_w", "needs model: spatial");
    if (!u.twist.empty() || !u.twist_rate.empty()) model_error(unit + ".twist", "needs model: spatial");
    if (!u.modal_damping_w.empty()) model_error(unit + ".modal_damping_w", "needs model: spatial");
  }
  if (!d.platform) return;
  const PlatformDesc& p = *d.platform;
  if (p.EI_w != 0) model_error("platform.EI_w", "needs model: spatial");
  if (p.modes_w != 0) model_error("platform.modes_w", "needs model: spatial");
  if (!p.deflection_w.empty() || !p.deflection_w_rate.empty())
    model_error("platform.deflection_w", "needs model: spatial");
  if (!p.modal_damping_w.empty()) model_error("platform.modal_damping_w", "needs model: spatial");
  const Hub& h = d.platform->hub;
  if (h.mass != 0 || h.inertia[0] != 0 || h.inertia[1] != 0 || h.inertia[2] != 0)
    model_error("platform.hub", "needs model: spatial");
  for (const auto& [c, key] :
       {std::pair{&d.platform->roll, "platform.roll"}, std::pair{&d.platform->yaw, "platform.yaw"}}) {
    if (c->mode != CoordMode::Locked || c->initial != 0 || c->rate != 0 || !c->ramps.empty())
      model_error(key, "needs model: spatial");
  }
}

}   // namespace

const char* solver_name(Solver s) {
  switch (s) {
    case Solver::Multipliers:
      return "multipliers";
    case Solver::Articulated:
      return "articulated";
    case Solver::Auto:
      return "auto";
  }
  return "auto";
}

Model Model::build(const SystemDesc& desc) {
  Model m;
  m.desc = desc;
  refuse_spatial(desc);
  set_environment(m, desc);
  if (desc.env.type == EnvType::Orbit) add_platform(m, desc);
  require_nonnegative(desc.base.mass, "base.mass");
  for (std::size_t k = 0; k < desc.units.size(); ++k) add_unit(m, desc, k);
  if (m.bodies.empty()) model_error("units", "the system has no bodies");
  bind_attachments(m);
  sort_coordinates(m);
  m.solver = desc.solver == Solver::Auto ? Solver::Articulated : desc.solver;
  for (int b = 0, N = static_cast<int>(m.bodies.size()); b < N;) {   // runs of like bodies
    int e = b + 1;
    while (e < N && m.bodies[e].n == m.bodies[e - 1].n && m.bodies[e].n_spec == m.bodies[e - 1].n_spec) ++e;
    m.runs.emplace_back(b, e);
    b = e;
  }
  return m;
}

}   // namespace flexsim
