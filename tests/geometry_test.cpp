// The geometry of the run output (flexsim/geometry.hpp, OutputRows::geometry): the sampled tip
// of the last unit is the end effector of the CSV, every sampled point is MODEL.md §2's
// R(x) = D_i + T(psi_i) [x + u_i(x), v_i(x)] evaluated independently from the coordinates
// (textbook mode shapes in long double, written out below), and the frame option turns the
// points by the orbit's angle theta.
#include "flexsim/geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "flexsim/error_estimate.hpp"
#include "flexsim/kinematics.hpp"
#include "flexsim/run.hpp"
#include "flexsim/scene.hpp"

namespace {

using namespace flexsim;
using LD = long double;

// Two telescopic units with flexible joints, two transverse modes and one longitudinal mode
// each, a payload, the base off the platform's centre, every modal coordinate excited: a run of
// a few seconds leaves every coordinate of R(x) nonzero.
const char* kScene = R"(
name: geometry_chain
environment: {type: orbit, altitude: 400e3, gravity: gradient}
platform:
  mass: 120000
  length: 120
  EI: 5.5e8
  modes: 2
  pitch: {initial_deg: 20, mode: free}
  deflection: {initial: [0.8, -0.3], rate: [0.05, 0.02]}
base: {s: {initial: 25, mode: ramps, ramps: [[0, 4, 5]]}}
units:
  - joint: {mass: 20, rotor_inertia: 10, stiffness: 1e4}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5, EA: 1e7}
    deployable: {mass: 200, length: 7.5, EI: 5.5e5, EA: 1e7}
    modes: 2
    longitudinal_modes: 1
    deflection: {initial: [0.4, 0.05], rate: [0.1, -0.2]}
    longitudinal: {initial: [0.002]}
    beta: {initial_deg: 3}
    alpha: {initial_deg: 60, mode: ramps, ramps: [[0, 5, 20]]}
    length: {initial: 9, mode: ramps, ramps: [[0, 5, 3]]}
  - joint: {mass: 10, rotor_inertia: 5, stiffness: 5e3}
    slewing: {mass: 150, length: 6, EI: 3e5, EA: 1e7}
    deployable: {mass: 150, length: 5, EI: 3e5, EA: 1e7}
    modes: 2
    longitudinal_modes: 1
    deflection: {initial: [-0.3, 0.04]}
    longitudinal: {initial: [-0.001]}
    alpha: {initial_deg: -40, mode: locked}
    length: {initial: 8, mode: locked}
    payload: {mass: 100}
simulation: {t_end: 3, output_dt: 1, integrator: bdf, rtol: 1e-8}
)";

// ---- the independent evaluation -----------------------------------------------------------

// lambda_j (1-based) of cos(l) cosh(l) = sign (-1 clamped-free, +1 free-free), by bisection on
// a bracket of +-0.5 about the zero of cos nearby, (j - 1/2) pi (cf) or (j + 1/2) pi (ff): the
// roots lie within 0.2 of it (1.875 against 1.571 the farthest), the next zero of cos pi away
LD lambda(int sign, int j) {
  const LD pi = 3.141592653589793238462643383279502884L;
  const LD c = sign < 0 ? (j - 0.5L) * pi : (j + 0.5L) * pi;
  LD a = c - 0.5L, b = c + 0.5L;
  const auto f = [&](LD x) { return std::cos(x) * std::cosh(x) - sign; };
  for (int it = 0; it < 200; ++it) {
    const LD m = (a + b) / 2;
    (f(a) < 0) == (f(m) < 0) ? a = m : b = m;
  }
  return (a + b) / 2;
}

// phi (order 0) or dphi/dxi (order 1) of MODEL.md §1, straight from its formula, normalised to 1 at xi = 1
LD beam_mode(bool cf, int j, LD xi, int order) {
  const LD l = lambda(cf ? -1 : 1, j + 1);
  const LD s = cf ? (std::cosh(l) + std::cos(l)) / (std::sinh(l) + std::sin(l))
                  : (std::cosh(l) - std::cos(l)) / (std::sinh(l) - std::sin(l));
  const LD k = cf ? -1 : 1;   // cf: cosh - cos - s (sinh - sin); ff: cosh + cos - s (sinh + sin)
  const auto phi = [&](LD x) {
    return std::cosh(l * x) + k * std::cos(l * x) - s * (std::sinh(l * x) + k * std::sin(l * x));
  };
  const auto dphi = [&](LD x) {
    return l * (std::sinh(l * x) - k * std::sin(l * x) - s * (std::cosh(l * x) + k * std::cos(l * x)));
  };
  return (order == 0 ? phi(xi) : dphi(xi)) / phi(1);
}

struct Pt {
  LD x, y;
};

// R(x) - D_1 of every member point of the chain, from the coordinates q alone
std::vector<Pt> independent_points(const Model& m, const std::vector<double>& q, const std::vector<Member>& members) {
  const LD pi = 3.141592653589793238462643383279502884L;
  const auto Q = [&](const std::string& name) {
    const int i = m.find(name);
    EXPECT_GE(i, 0) << name;
    return static_cast<LD>(q[i]);
  };
  const SystemDesc& d = m.desc;
  const LD Lp = d.platform->beam.L;
  const int sp = d.platform->modes;
  const LD psi1 = Q("pitch");   // the coordinate "pitch" is psi_1 itself (inertial; pitch = psi_1 - theta)
  // the platform: v_p(x) = sum phi^ff_j(x / L + 1/2) delta_j (no longitudinal modes here)
  const auto vp = [&](LD x, int order) {
    LD v = 0;
    for (int j = 0; j < sp; ++j)
      v += beam_mode(false, j, x / Lp + 0.5L, order) * Q("platform_delta_" + std::to_string(j + 1));
    return order ? v / Lp : v;
  };
  const auto T = [](LD psi, LD a, LD b) {
    return Pt{std::cos(psi) * a - std::sin(psi) * b, std::sin(psi) * a + std::cos(psi) * b};
  };
  std::vector<Pt> D(d.units.size() + 1), out;
  std::vector<LD> psi(d.units.size() + 1);
  D[0] = {0, 0};
  psi[0] = psi1;
  // D_2 = T(psi_1) [s + u_p(s), v_p(s)], psi_2 from the flexible joint's own coordinate
  const LD s = Q("s");
  D[1] = T(psi1, s, vp(s, 0));
  std::vector<LD> len(d.units.size());
  for (std::size_t k = 0; k < d.units.size(); ++k) {
    const std::string n = std::to_string(k + 1);
    psi[k + 1] = Q("psi_" + n);   // flexible joints: psi_k is a coordinate
    len[k] = Q("length_" + n);
    if (k + 1 < d.units.size()) {
      LD v = 0, u = 0;
      for (int j = 0; j < d.units[k].modes; ++j) v += Q("delta_" + n + "_" + std::to_string(j + 1));
      for (int j = 0; j < d.units[k].longitudinal_modes; ++j)
        u += std::sin((2 * j + 1) * pi / 2) * Q("eps_" + n + "_" + std::to_string(j + 1));
      const Pt g = T(psi[k + 1], len[k] + u, v);
      D[k + 2] = {D[k + 1].x + g.x, D[k + 1].y + g.y};
    }
  }
  const auto unit_point = [&](int k, LD x) {
    const std::string n = std::to_string(k + 1);
    const LD xi = x / len[k];
    LD v = 0, u = 0;
    for (int j = 0; j < d.units[k].modes; ++j)
      v += beam_mode(true, j, xi, 0) * Q("delta_" + n + "_" + std::to_string(j + 1));
    for (int j = 0; j < d.units[k].longitudinal_modes; ++j) {
      u += std::sin((2 * j + 1) * pi * xi / 2) * Q("eps_" + n + "_" + std::to_string(j + 1));
    }
    const Pt g = T(psi[k + 1], x + u, v);
    return Pt{D[k + 1].x + g.x, D[k + 1].y + g.y};
  };
  for (const Member& mb : members) {
    for (int j = 0; j < mb.points; ++j) {
      const LD f = mb.points > 1 ? LD(j) / (mb.points - 1) : 0;
      const UnitDesc* u = mb.unit >= 0 ? &d.units[mb.unit] : nullptr;
      switch (mb.kind) {
        case MemberKind::Platform: {
          const LD x = (f - 0.5L) * Lp;
          out.push_back(T(psi1, x, vp(x, 0)));
          break;
        }
        case MemberKind::Base:
          out.push_back(D[1]);
          break;
        case MemberKind::Joint:
          out.push_back(D[mb.unit + 1]);
          break;
        case MemberKind::Slewing:
          out.push_back(unit_point(mb.unit, f * u->slewing.L));
          break;
        case MemberKind::Deployable: {
          const LD Ld = u->deployable->L;
          out.push_back(unit_point(mb.unit, len[mb.unit] - Ld + f * Ld));
          break;
        }
        case MemberKind::Payload:
          out.push_back(unit_point(mb.unit, len[mb.unit]));
          break;
      }
    }
  }
  return out;
}

// ---- the tests --------------------------------------------------------------------------------

TEST(Geometry, PointsAreModelRofXFromTheCoordinates) {
  const Scene sc = parse_scene(kScene);
  Simulation run(sc.system, sc.control, sc.simulation);
  ASSERT_EQ(run.run_to_end(), RunStatus::Completed);
  const Model& m = run.model();
  const std::vector<double> q = run.q(), qd = run.qd();
  for (const Coordinate& c : m.coords) {
    if (c.kind == CoordKind::Delta || c.kind == CoordKind::Eps) EXPECT_NE(q[&c - m.coords.data()], 0.0) << c.name;
  }
  Workspace ws(m);
  kinematics(m, ws, q.data(), qd.data());
  const std::vector<Member> members = geometry_members(m, 9);
  // platform, base, and per unit joint, slewing, deployable; the payload on unit 2
  ASSERT_EQ(members.size(), 9u);
  std::vector<double> xy(2 * geometry_points(members));
  sample_geometry(m, ws, members, xy.data());
  const std::vector<Pt> ref = independent_points(m, q, members);
  ASSERT_EQ(ref.size() * 2, xy.size());
  // positions of up to ~80 m, the shapes of both sides in double and long double: a few ulp of
  // 80 m (1.4e-14 m each) and the cosh-sinh cancellation of the textbook form (1e-19 relative
  // in long double, e^lambda ~ 1e3 here); 1e-12 m leaves two orders of margin
  for (std::size_t p = 0; p < ref.size(); ++p) {
    EXPECT_NEAR(xy[2 * p], static_cast<double>(ref[p].x), 1e-12) << "point " << p;
    EXPECT_NEAR(xy[2 * p + 1], static_cast<double>(ref[p].y), 1e-12) << "point " << p;
  }
}

TEST(Geometry, ModeShapesAreTheTextbookOnes) {
  // the stable form of geometry.cpp against the formula of MODEL.md §1, up to the catalogue's
  // 4 modes and past it (8).  The textbook form cancels terms of e^lambda / 2: its own error in
  // long double is about e^lambda * 1.1e-19 (4e-8 at lambda = 26.7, mode 8 free-free), the
  // stable form's in double a few 1e-16; the bound is 1e-14 plus 10 times the reference's error.
  for (int j = 0; j < 8; ++j) {
    for (double xi = 0; xi <= 1.0001; xi += 0.05) {
      for (bool cf : {true, false}) {
        const double tol = 1e-14 + 10 * std::exp(static_cast<double>(lambda(cf ? -1 : 1, j + 1))) * 1.1e-19;
        EXPECT_NEAR(cf ? clamped_free_mode(j, xi) : free_free_mode(j, xi), static_cast<double>(beam_mode(cf, j, xi, 0)),
                    tol)
            << (cf ? "cf " : "ff ") << j << " " << xi;
      }
    }
  }
}

// rows and geometry frames of a run of `sc` with these output settings
struct Output {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  std::vector<std::vector<float>> frames;
  std::vector<Member> members;
};
Output run_with(const Scene& sc, const OutputSettings& o) {
  Simulation run(sc.system, sc.control, sc.simulation);
  run.configure_outputs(o);
  Output out;
  run.on_row([&](const std::vector<double>&) { out.frames.push_back(run.output_rows().geometry()); });
  EXPECT_EQ(run.run_to_end(), RunStatus::Completed);
  out.columns = run.columns();
  out.rows = run.rows();
  out.members = run.output_rows().members();
  return out;
}

int column(const Output& o, const std::string& name) {
  for (std::size_t i = 0; i < o.columns.size(); ++i) {
    if (o.columns[i] == name) return static_cast<int>(i);
  }
  ADD_FAILURE() << "no column " << name;
  return 0;
}

int member_offset(const Output& o, const std::string& name) {
  int off = 0;
  for (const Member& mb : o.members) {
    if (mb.name == name) return off;
    off += mb.points;
  }
  ADD_FAILURE() << "no member " << name;
  return 0;
}

TEST(Geometry, TipIsTheEndEffectorAndJointsTheJointColumns) {
  for (const char* text : {kScene}) {
    Scene sc = parse_scene(text);
    sc.simulation.t_end = 5;
    const Output o = run_with(sc, OutputSettings{});
    ASSERT_EQ(o.frames.size(), o.rows.size());
    const int tip = member_offset(o, "payload_2"), slew_end = member_offset(o, "deployable_2") + 15;
    const int pitch = column(o, "pitch_deg"), xe = column(o, "x_e"), ye = column(o, "y_e");
    for (std::size_t r = 0; r < o.rows.size(); ++r) {
      const std::vector<double>& row = o.rows[r];
      const std::vector<float>& g = o.frames[r];
      // LVLH -> F_1: turned by -pitch.  float32 of positions up to ~80 m: 80 * 6e-8 = 5e-6 m per
      // value, four values summed (x0 + dx, and both axes through the rotation): 2e-5 m bound
      const double a = row[pitch] * M_PI / 180, c = std::cos(a), s = std::sin(a);
      for (int p : {tip, slew_end}) {   // the payload and the deployable segment's last point
        const double x = g[4 * p] + g[4 * p + 2], y = g[4 * p + 1] + g[4 * p + 3];
        EXPECT_NEAR(c * x + s * y, row[xe], 2e-5) << "row " << r;
        EXPECT_NEAR(-s * x + c * y, row[ye], 2e-5) << "row " << r;
      }
      for (int k = 1; k <= 2; ++k) {
        const int p = member_offset(o, "joint_" + std::to_string(k));
        const double x = g[4 * p] + g[4 * p + 2], y = g[4 * p + 1] + g[4 * p + 3];
        EXPECT_NEAR(c * x + s * y, row[column(o, "joint_x_" + std::to_string(k))], 2e-5) << "row " << r;
        EXPECT_NEAR(-s * x + c * y, row[column(o, "joint_y_" + std::to_string(k))], 2e-5) << "row " << r;
      }
    }
  }
}

TEST(Geometry, RigidPartHasNoModalCoordinates) {
  // x0, y0 is the chain with every delta and eps zero: the platform's rigid points lie on its
  // undeformed axis through D_1, and its (dx, dy) is its deflection
  Scene sc = parse_scene(kScene);
  sc.simulation.t_end = 1;
  const Output o = run_with(sc, OutputSettings{});
  // the platform's centre of mass D_1 is the origin; its rigid points lie on a line through it
  const std::vector<float>& g = o.frames.back();
  const int n = o.members[0].points;
  for (int p = 0; p < n; ++p) {
    const double t = (p / double(n - 1) - 0.5) * 120;   // x along the platform
    EXPECT_NEAR(std::hypot(g[4 * p], g[4 * p + 1]), std::fabs(t), 2e-5);
  }
  // the elastic displacement of the platform's ends is the CSV's platform deflection there
  // (no longitudinal modes: (dx, dy) is T(psi_1) (0, v_p))
  EXPECT_NEAR(std::hypot(g[4 * (n - 1) + 2], g[4 * (n - 1) + 3]),
              std::fabs(o.rows.back()[column(o, "platform_defl_plus")]), 2e-6);
  EXPECT_NEAR(std::hypot(g[2], g[3]), std::fabs(o.rows.back()[column(o, "platform_defl_minus")]), 2e-6);
  EXPECT_GT(std::fabs(o.rows.back()[column(o, "platform_defl_plus")]), 0.1);
}

TEST(Geometry, FrameOptionTurnsByTheOrbitAngle) {
  Scene sc = parse_scene(kScene);
  sc.simulation.t_end = 5;
  OutputSettings lv, in;
  in.frame = GeometryFrame::Inertial;
  const Output a = run_with(sc, lv), b = run_with(sc, in);
  ASSERT_EQ(a.frames.size(), b.frames.size());
  const int theta = column(a, "theta");
  // theta grows 1.1e-3 rad/s: at 5 s the turn moves 80 m points by 0.45 m, against float32's 2e-5 m
  EXPECT_GT(a.rows.back()[theta], 5e-3);
  for (std::size_t r = 0; r < a.frames.size(); ++r) {
    const double ct = std::cos(a.rows[r][theta]), st = std::sin(a.rows[r][theta]);
    for (std::size_t p = 0; p < a.frames[r].size() / 2; ++p) {
      const double x = a.frames[r][2 * p], y = a.frames[r][2 * p + 1];   // (x0, y0) and (dx, dy) alike
      EXPECT_NEAR(ct * x - st * y, b.frames[r][2 * p], 2e-5) << r << " " << p;
      EXPECT_NEAR(st * x + ct * y, b.frames[r][2 * p + 1], 2e-5) << r << " " << p;
    }
  }
}

TEST(Geometry, FullColumnsAreTheCoordinates) {
  Scene sc = parse_scene(kScene);
  sc.simulation.t_end = 2;
  OutputSettings o;
  o.full = true;
  o.geometry_points = 0;
  Simulation run(sc.system, sc.control, sc.simulation);
  run.configure_outputs(o);
  ASSERT_EQ(run.run_to_end(), RunStatus::Completed);
  const std::vector<std::string>& cols = run.columns();
  const std::vector<double> q = run.q(), qd = run.qd();
  const Model& m = run.model();
  for (int i = 0; i < m.n; ++i) {
    int iq = -1, iqd = -1;
    for (std::size_t c = 0; c < cols.size(); ++c) {
      if (cols[c] == "q_" + m.coords[i].name) iq = static_cast<int>(c);
      if (cols[c] == "qd_" + m.coords[i].name) iqd = static_cast<int>(c);
    }
    ASSERT_GE(iq, 0) << m.coords[i].name;
    ASSERT_GE(iqd, 0) << m.coords[i].name;
    EXPECT_EQ(run.rows().back()[iq], q[i]) << m.coords[i].name;
    EXPECT_EQ(run.rows().back()[iqd], qd[i]) << m.coords[i].name;
  }
  EXPECT_TRUE(run.output_rows().geometry().empty());
}

TEST(Geometry, FullColumnsComeAfterEveryOtherColumn) {
  // with a controller's columns: the columns of a run without --full keep their places (the error
  // estimate's second run, which has no full columns, compares by index)
  Scene sc = load_scene(std::string(FLEXSIM_SOURCE_DIR) + "/scenes/fig8.yaml");
  sc.simulation.t_end = 0.2;
  Simulation plain(sc.system, sc.control, sc.simulation), full(sc.system, sc.control, sc.simulation);
  OutputSettings o;
  o.full = true;
  full.configure_outputs(o);
  const std::vector<std::string>& a = plain.columns();
  const std::vector<std::string>& b = full.columns();
  ASSERT_EQ(b.size(), a.size() + 2 * full.model().n);
  EXPECT_TRUE(std::equal(a.begin(), a.end(), b.begin()));
  EXPECT_EQ(a.back(), "err_length_1");
  estimate_error(full);
  ASSERT_EQ(full.run_to_end(), RunStatus::Completed);
  ASSERT_EQ(plain.run_to_end(), RunStatus::Completed);
  for (std::size_t c = 0; c < a.size(); ++c) EXPECT_EQ(full.rows().back()[c], plain.rows().back()[c]) << a[c];
}

}   // namespace
