// Issue 25's planar reduction at run level (SPATIAL.md S7): the paper's scenes (scenes/case1..4.yaml,
// fig8.yaml with its controller) and the stress scenes the spatial model represents, loaded as
// written and run as `model: spatial` beside the planar run: every column both have within 1e-8 of
// its range at rtol 1e-12, every out-of-plane column exactly zero; the orbit scenes'
// accelerations at their initial states to 1e-12; and joint_1e12's along its run against the
// dense solve.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "flexsim/run.hpp"
#include "flexsim/scene.hpp"
#include "run_rows.hpp"
#include "spatial_dense_errors.hpp"

namespace flexsim {
namespace {


/// The scene as `model: spatial`: nothing else changes (a planar scene has no w modes, no twist,
/// every axis z). On a platform roll and yaw are free with a massless hub diag(J, J, 0), J = 1 kg m^2
/// (SPATIAL.md S7): inertia about the platform's axis only, no pitch torque (3 n^2 (J_y - J_x) = 0),
/// but MacCullagh's term mu J / (2 r^3) pushes the platform out by 1.5 J / (m r^2) of its pull,
/// which the planar line platform has not: 3.9e-11 of it with J = m L^2 / 12 = 1.44e8 kg m^2, a
/// constant 3.4e-10 m/s^2 between platform and arm that the tip deflections follow (case4's
/// tip_defl_2 then 2.5e-7 of its range off the planar run's, 1e-8 allowed; 6e-11 with J = 1 or
/// roll and yaw locked). With J = 1 it is 2.7e-19 of the pull.
SystemDesc as_spatial(SystemDesc d) {
  d.model = ModelKind::Spatial;
  if (d.platform) {
    d.platform->hub = Hub{0, {1, 1, 0}};
    d.platform->roll = d.platform->yaw = CoordSpec{};
    d.platform->roll.mode = d.platform->yaw.mode = CoordMode::Free;
  }
  return d;
}


/// A column of the spatial rows that is out of the plane: zero in a planar scene's spatial run.
bool out_of_plane(const std::string& name) {
  for (const char* prefix :
       {"z_e", "joint_z_", "tip_defl_w_", "twist_deg_", "roll_deg", "yaw_deg", "H_x", "H_y", "platform_defl_w",
        "q_delta_w_", "qd_delta_w_", "q_tau_", "qd_tau_", "q_roll", "qd_roll", "q_yaw", "qd_yaw", "q_z_1", "qd_z_1"})
    if (name.rfind(prefix, 0) == 0) return true;
  return false;
}

struct Compared {
  int columns = 0, zero = 0;
  double worst = 0;   // the largest difference in its column's range
  std::string worst_column;
};

/// The scene at `path` over [0, window] at rtol 1e-12 by `integrator`, planar and spatial, its rows
/// compared but for the `unresolved` columns (each must be one). The integrator is rk8 where the
/// scene is not stiff: the scenes' bdf at rtol 1e-12 is itself 5.3e-8 of case4's tip_defl_2 range
/// off its run at 1e-13 (rk8 3.8e-11), and the two models' runs take different steps.
Compared expect_planar_run(const std::string& path, double window, const char* integrator = "rk8",
                           const std::set<std::string>& unresolved = {}) {
  const Scene scene = load_scene(std::string(FLEXSIM_SOURCE_DIR "/scenes/") + path);
  SimulationSettings s = scene.simulation;
  s.t_end = std::min(s.t_end, window);
  s.rtol = 1e-12;
  s.integrator = integrator;
  const auto start = std::chrono::steady_clock::now();
  const Series planar = run_rows(scene.system, scene.control, s);
  const Series spatial = run_rows(as_spatial(scene.system), scene.control, s);
  // An orbit scene's energies are the orbit's total, some -3.5e12 J: its rounding (eps |E|, 8e-4 J)
  // is not 1e-8 of the arm's range (spatial_control_test); on the ground they are compared.
  const bool orbit = scene.system.env.type == EnvType::Orbit;
  Compared c;
  for (const std::string& name : unresolved) EXPECT_TRUE(planar.count(name)) << path << ": no column " << name;
  for (const auto& [name, q] : spatial) {
    if (unresolved.count(name)) continue;
    if (out_of_plane(name)) {
      const auto moved = std::find_if(q.begin(), q.end(), [](double x) { return x != 0; });
      EXPECT_TRUE(moved == q.end()) << path << ": " << name << " is " << *moved << " at row " << moved - q.begin();
      ++c.zero;
      continue;
    }
    // H_z, about the orbit normal, is the only in-plane column the planar rows have not
    if (!planar.count(name)) EXPECT_EQ(name, "H_z") << path << ": a spatial column neither compared nor zero";
    if (!planar.count(name) || (orbit && name.rfind("energy", 0) == 0)) continue;
    const std::vector<double>& p = planar.at(name);
    // E - E0 - W is each run's integration error, of the energy's scale: held to 1e-8 of its range
    const std::vector<double>& of = name == "energy_residual" ? planar.at("energy") : p;
    EXPECT_EQ(p.size(), q.size()) << path << ": " << name;
    double lo = INFINITY, hi = -INFINITY, worst = 0;
    for (double x : of)
      if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
    for (std::size_t i = 0; i < std::min(p.size(), q.size()); ++i) {
      if (std::isnan(p[i]) != std::isnan(q[i])) ADD_FAILURE() << path << ": " << name << " NaN in one model, row " << i;
      if (!std::isnan(p[i])) worst = std::max(worst, std::fabs(q[i] - p[i]));
    }
    EXPECT_LE(worst, 1e-8 * (hi - lo)) << path << ": " << name << ", range " << hi - lo;
    if (hi > lo && worst / (hi - lo) > c.worst) c.worst = worst / (hi - lo), c.worst_column = name;
    ++c.columns;
  }
  EXPECT_GT(planar.at("t").size(), 10u) << path;
  std::printf(
      "%-28s %-6s %5.1f s: %2d columns, worst %.2g of its range (%s); %d out of the plane, zero; %zu not "
      "compared (%.1f s)\n",
      path.c_str(), integrator, s.t_end, c.columns, c.worst, c.worst_column.c_str(), c.zero, unresolved.size(),
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  return c;
}

/// The accelerations of both at the scene's initial state (each model's own from the scene: the
/// same state, the planar psi_k built from beta(0) and the slopes): every coordinate both have (all
/// but the planar psi_k and the spatial beta_k, z_1, roll, yaw) to 1e-12 of the largest
/// acceleration or of the orbit's mu / r^2 (spatial_orbit_test's rule: both are differences of that
/// pull), and the out-of-plane ones exactly zero. Returns the largest difference in that scale.
/// Orbit scenes only: the ground ones start at rest without a force (every acceleration 0). Not
/// heavy_payload.yaml: its 4e5 kg payload on a 200 kg link gives delta_1_1'' 4.1e-11 apart relative
/// (3.2e-12 of the scale), an ill-conditioned mass matrix whose bound is the suite's kappa-based
/// one in mass-normalised units, not computed here (its run agrees to 6.2e-10 of each range).
double expect_planar_accelerations(const std::string& path) {
  const Scene scene = load_scene(std::string(FLEXSIM_SOURCE_DIR "/scenes/") + path);
  Simulation planar(scene.system, scene.control, scene.simulation),
      spatial(as_spatial(scene.system), scene.control, scene.simulation);
  const Coordinates &pc = planar.plant().coordinates(), &sc = spatial.plant().coordinates();
  std::vector<double> pq(pc.n), pqd(pc.n), pqdd(pc.n), plam(pc.specified.size());
  std::vector<double> sq(sc.n), sqd(sc.n), sqdd(sc.n), slam(sc.specified.size());
  planar.plant().full_state(0, planar.plant().initial_state().data(), pq.data(), pqd.data());
  spatial.plant().full_state(0, spatial.plant().initial_state().data(), sq.data(), sqd.data());
  planar.plant().accelerations(0, pq.data(), pqd.data(), pqdd.data(), plam.data());
  spatial.plant().accelerations(0, sq.data(), sqd.data(), sqdd.data(), slam.data());
  double scale = spatial.spatial_model()->mu / (spatial.spatial_model()->r0 * spatial.spatial_model()->r0), worst = 0;
  for (double a : pqdd) scale = std::max(scale, std::fabs(a));
  int compared = 0;
  for (int i = 0; i < pc.n; ++i) {
    const std::string& name = pc.coords[i].name;
    const int j = sc.find(name);
    // psi_k is beta_k's planar twin; d_x_k, d_y_k are the planar units' offsets (locked at 0)
    if (name.rfind("psi_", 0) == 0 || name.rfind("d_x_", 0) == 0 || name.rfind("d_y_", 0) == 0) continue;
    EXPECT_GE(j, 0) << path << ": " << name;
    if (j < 0) continue;
    EXPECT_EQ(sq[j], pq[i]) << path << ": " << name;   // the same state
    EXPECT_NEAR(sqdd[j], pqdd[i], 1e-12 * scale) << path << ": " << name;
    worst = std::max(worst, std::fabs(sqdd[j] - pqdd[i]) / scale);
    ++compared;
  }
  for (int j = 0; j < sc.n; ++j)
    if (out_of_plane("q_" + sc.coords[j].name)) EXPECT_EQ(sqdd[j], 0) << path << ": " << sc.coords[j].name;
  EXPECT_GT(compared, 4) << path;
  std::printf("%-28s at t = 0: %d accelerations, worst %.2g of the scale %.3g\n", path.c_str(), compared, worst, scale);
  return worst;
}

TEST(SpatialPaperRuns, ThePapersScenesGiveThePlanarAccelerationsAtTheirInitialStates) {
  for (const char* path :
       {"case1.yaml", "case2.yaml", "case3.yaml", "case4.yaml", "fig8.yaml", "stress/folded_arm.yaml",
        "stress/joint_1e8.yaml", "stress/joint_1e12.yaml", "stress/length_max.yaml", "stress/length_min.yaml",
        "stress/unstable_attitude.yaml", "stress/ten_orbits.yaml"})
    expect_planar_accelerations(path);
}

TEST(SpatialPaperRuns, CasesOneToFourRunAsThePlanarScenes) {
  for (const char* path : {"case1.yaml", "case2.yaml", "case3.yaml", "case4.yaml"}) expect_planar_run(path, 20);
}

// With its controller (pitch, alpha_1, length_1 to their steps): by the scene's bdf, rk8 failing at
// t = 1.02 s in both models (h = 2.4e-6 s, the closed loop's stiffness).
TEST(SpatialPaperRuns, Fig8WithItsControllerRunsAsThePlanarScene) { expect_planar_run("fig8.yaml", 20, "bdf"); }

// The stress scenes over 20 s (ten_orbits 200 s: it writes every 10 s). Left out:
// unstable_attitude.yaml (its tip_defl_1 moves 2.8e-7 m in 1000 s, y_e 1.5e-7 m: the planar run
// alone at rtol 1e-12 is 6e-7 and 2.4e-8 of those ranges off its run at 1e-13); four_modes.yaml (units[0].modes: 4, the spatial telescopic catalogue holds
// 0..2); joint_1e12.yaml (below); arm_100.yaml
// and arm_1000.yaml (16 s for 1 s of arm_100, in which its tip deflections move 2e-7 m and differ
// by 2e-15 m, the modal coordinates' absolute tolerance, 4.7e-8 of the range).
TEST(SpatialPaperRuns, StressScenesRunAsThePlanarScenes) {
  for (const char* path : {"stress/fast_slew_3s.yaml", "stress/fast_slew_3s_stiffened.yaml", "stress/slew_30s.yaml",
                           "stress/spin_up_15m.yaml", "stress/folded_arm.yaml", "stress/heavy_payload.yaml",
                           "stress/joint_1e8.yaml", "stress/length_max.yaml", "stress/length_min.yaml"})
    expect_planar_run(path, 20);
  expect_planar_run("stress/ten_orbits.yaml", 200);
}

// joint_1e12.yaml (its undamped rotor at 3.98e4 rad/s) by the scene's bdf over 1 s (its planar
// run at rtol 1e-12 takes 2.0e6 steps there, the spatial 7.1e5), every column but beta_deg_1:
// the rotor's phase, 4e4 rad in that second, is not resolved at rtol 1e-12. beta_deg_1 moves
// 5.2e-7 deg (9.1e-9 rad); the spatial run at 1e-12 is 1.2e-4 of that off its own run at 1e-13,
// and the planar run cannot hold it to 1e-8: it integrates psi_1 = 1.43 rad, whose tolerance
// (rtol |psi_1| = 1.4e-12 rad) is 1.6e-4 of beta's range and whose rounding (2.2e-16 rad) 2.4e-8.
TEST(SpatialPaperRuns, Joint1e12RunsAsThePlanarSceneButTheRotorsPhase) {
  expect_planar_run("stress/joint_1e12.yaml", 1, "bdf", {"beta_deg_1"});
}

// joint_1e12's spatial q'' at the rows of its own run (0.5 s by its bdf at rtol 1e-12: the rotor
// ringing, beta to 9e-9 rad) against the dense long-double solve, within the suite's kappa-based
// bound 30 sqrt(kappa) eps + kappa eps_ld (spatial_dense_errors.hpp): the 1e12 N m/rad spring's
// beta and the telescopic link's modes solved through the 6 x 6 blocks lose no more digits than
// the conditioning allows. Nothing acts but the spring: Q = 0, every specified coordinate locked
// (q''_s = 0). Fails with the spring's torque as K (beta + 1.4) - 1.4 K (the planar model's
// K (psi_1 - psi_parent - alpha_1), angles near 1.4 rad: 6e-9 to 3.4e-7 of the largest) and with
// K rounded to float (1.7e-9 and more).
TEST(SpatialPaperRuns, Joint1e12sAccelerationsAlongItsRunMatchTheDenseSolve) {
  const flexsim::Scene scene = load_scene(FLEXSIM_SOURCE_DIR "/scenes/stress/joint_1e12.yaml");
  SimulationSettings settings = scene.simulation;
  settings.t_end = 0.5;
  settings.rtol = 1e-12;
  Simulation run(as_spatial(scene.system), scene.control, settings);
  OutputSettings full;
  full.full = true;
  run.configure_outputs(full);
  run.keep_rows(true);
  ASSERT_EQ(run.run_to_end(), RunStatus::Completed) << run.failure();
  const spatial::Model& m = *run.spatial_model();
  for (int i : m.specified) ASSERT_EQ(m.coords[i].mode, CoordMode::Locked) << m.coords[i].name;
  double worst = 0, worst_kappa = 0;
  for (const std::vector<double>& row : run.rows()) {
    spatial::chains::State st = spatial::chains::zero_state(m);
    for (std::size_t c = 0; c < row.size(); ++c) {
      const std::string& name = run.columns()[c];
      const int i = m.find(name.substr(name.find('_') + 1));
      if (name.rfind("q_", 0) == 0) st.q.at(i) = row[c];
      if (name.rfind("qd_", 0) == 0) st.qd.at(i) = row[c];
    }
    const spatial::chains::DenseErrors e = spatial::chains::dense_errors(m, st);
    EXPECT_LT(e.qdd, spatial::chains::dense_bound(e.kappa)) << "t = " << row[0] << ", kappa " << e.kappa;
    worst = std::max(worst, e.qdd / spatial::chains::kappa_unit(e.kappa)), worst_kappa = std::max(worst_kappa, e.kappa);
  }
  std::printf("joint_1e12's %zu rows: q'' within %.2f sqrt(kappa) eps of the dense solve, kappa up to %.2g\n",
              run.rows().size(), worst, worst_kappa);
}

}   // namespace
}   // namespace flexsim
