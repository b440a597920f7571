// The physical outputs of MODEL.md §6, independent of the coordinates chosen: one row of
// timeseries.csv per output time.
#pragma once

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "flexsim/geometry.hpp"
#include "flexsim/plant.hpp"

namespace flexsim {

/// The axes of the geometry: the orbiting local-vertical frame (x radially outward, the local
/// vertical; y along the orbit's direction of motion) or inertial.  Both have their origin at
/// D_1, the platform's frame origin (the ground point on a ground scene, where the frame is
/// inertial: there is no local vertical).
enum class GeometryFrame { Lvlh, Inertial };
/// "lvlh", "inertial"; false for another name.
const char* frame_name(GeometryFrame f);
bool frame_from_name(const std::string& name, GeometryFrame* f);

/// The unit of an output column (docs/outputs.md, "Columns and units"): column_unit("tip_defl_1")
/// == "m", "deg", "J", "N m", ...; "" for a column it does not know (--full's q_NAME, qd_NAME).
/// The one rule: flexsim view's plots and the Python module's column_unit() ask it.
std::string column_unit(const std::string& column);

/// What a run writes besides the physical columns: a scene's `output:` section, or the command line.
struct OutputSettings {
  int geometry_points = 16;   ///< points of every beam in geometry.bin (>= 2), 0: no geometry
  GeometryFrame frame = GeometryFrame::Lvlh;
  bool full = false;   ///< add q_NAME and qd_NAME of every coordinate to the rows
};

/// Computes the rows of timeseries.csv.  Columns, in this order, those that exist in the scene:
///   t, orbits, r, theta, pitch_deg, platform_defl_plus, platform_defl_minus, platform_defl_base,
///   alpha_deg_k, beta_deg_k, length_k, tip_defl_k (k = 1..units), x_e, y_e,
///   energy, energy_var_pct, energy_residual, then s (base position), joint_x_k, joint_y_k (each
///   joint's position in F_1, as x_e, y_e), any extra columns, and last, with OutputSettings::full,
///   q_NAME, qd_NAME of every coordinate (Model::coords).
/// energy_residual = E - E0 - W (J; W: work of actuators, constraint forces and dampers) and
/// energy_var_pct = (E - E0) / |E0| * 100 (the paper's measure), both from the energy relative to
/// the reference orbit.  E_ref, the run's energy scale so far, is the largest of |E0|, |W| and
/// |E - E0| up to the row: |E0| for the orbiting scenes.  For a system that starts at rest
/// (E0 = 0) it is the energy that has flowed in or out, and (E - E0) / |E0| does not exist:
/// energy_var_pct is NaN from the first row at which |E0| is not E_ref (0 while E_ref is 0), and
/// energy_residual against E_ref is the figure of the balance.
class OutputRows {
 public:
  explicit OutputRows(const Model& m);
  /// The spatial model's rows (SPATIAL.md S6): t, [pitch_deg, roll_deg, yaw_deg], {platform_defl_plus,
  /// _minus, [_base], platform_defl_w_plus, _w_minus, [_w_base]} ({...}: a flexible platform), alpha_deg_k,
  /// beta_deg_k (flexible joints), length_k, x_e, y_e, z_e, energy, energy_var_pct,
  /// energy_residual, [s], joint_x_k, joint_y_k, joint_z_k, H_x, H_y, H_z ([...]: free scenes;
  /// positions relative to D_1 in F_1, H about the mass centre, inertial), then the extra and full
  /// columns as above.  Its units are rigid: no deflection columns.  Its geometry has three
  /// coordinates a point (geometry_dims(), flexsim/spatial/geometry.hpp).
  explicit OutputRows(const spatial::Model& m);
  const std::vector<std::string>& columns() const { return names_; }
  /// The full columns and the geometry (OutputSettings); before the first row.
  void configure(const OutputSettings& settings);
  const OutputSettings& settings() const { return settings_; }
  /// Appends extra columns (e.g. a controller's inputs), filled by `extra` at every row.
  void add_columns(const std::vector<std::string>& names);
  /// The row at (t, y); the first call fixes E0.  `extra` holds the extra columns' values.
  std::vector<double> row(Plant& plant, double t, const double* y, const std::vector<double>& extra = {});

  /// What the energy figures have seen so far; a restart restores it (run.hpp).
  struct EnergyRecord {
    bool have_E0 = false;
    double E0 = 0, E0_rel = 0;   ///< E at t = 0 (J), and relative to the reference orbit
    double max_abs_W = 0, max_abs_dE = 0;   ///< the largest |W| and |E - E0| so far (J)
    double max_abs_var_pct = 0, max_abs_residual = 0;
    /// E_ref = max(|E0|, max |W|, max |E - E0|) (J), and which it is: "|E0|", "max |W|", "max |E - E0|".
    double reference() const { return std::max({std::fabs(E0), max_abs_W, max_abs_dE}); }
    /// Whether (E - E0) / |E0| is the energy variation: |E0| is E_ref (on every row so far, as
    /// E_ref only grows).
    bool var_defined() const { return std::fabs(E0) >= std::max(max_abs_W, max_abs_dE); }
    const char* reference_name() const {
      return std::fabs(E0) >= std::max(max_abs_W, max_abs_dE) ? "|E0|"
             : max_abs_W >= max_abs_dE                        ? "max |W|"
                                                              : "max |E - E0|";
    }
  };
  const EnergyRecord& energy_record() const { return rec_; }
  void restore(const EnergyRecord& r) { rec_ = r; }

  /// The geometry of the last row (empty without geometry): for every point of members(), in
  /// the frame of settings(), (x0, y0, dx, dy) in m (the spatial model's: (x0, y0, z0, dx, dy,
  /// dz)): x0, y0 the point with every modal coordinate (delta, eps, tau) set to zero and the
  /// rest as they are, dx, dy the elastic displacement, so x0 + dx, y0 + dy is the point itself
  /// and x0 + M dx a drawing magnified M times.
  const std::vector<float>& geometry() const { return geometry_; }
  /// Coordinates a point of geometry(): 2 (planar), 3 (spatial); 2 geometry_dims() floats a point.
  int geometry_dims() const { return sm_ ? 3 : 2; }
  const std::vector<Member>& members() const { return members_; }

  /// The largest |energy_var_pct|; NaN when it does not exist (EnergyRecord::var_defined).
  double max_abs_energy_var_pct() const { return rec_.var_defined() ? rec_.max_abs_var_pct : NAN; }
  double max_abs_energy_residual() const { return rec_.max_abs_residual; }

 private:
  const Model* m_ = nullptr;   // the planar model, or
  const spatial::Model* sm_ = nullptr;   // the spatial one
  const Coordinates& c_;
  std::vector<std::string> names_;
  int n_extra_ = 0;
  EnergyRecord rec_;
  OutputSettings settings_{0, GeometryFrame::Lvlh, false};   // nothing until configure()
  std::vector<Member> members_;
  std::vector<float> geometry_;
  std::unique_ptr<Workspace> ws0_;   // the kinematics without the modal coordinates (planar)
  std::vector<double> q0_, xy_, xy0_;   // the points (geometry_dims() values each) and their rigid configuration
  void sample(Plant& plant);   // xy_, xy0_ by the model's kinematics, then the frame's turn
  void sample_planar(Plant& plant);
  void sample_spatial(const std::vector<double>& q);
};

}   // namespace flexsim
