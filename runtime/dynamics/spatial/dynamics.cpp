// The spatial model behind the Dynamics interface: the O(N) recursion (articulated.cpp) for
// q'' and the multipliers, the joint and modal dampers' power, and the energies of energy.cpp.
#include "flexsim/spatial/dynamics.hpp"

#include "flexsim/dynamics.hpp"

namespace flexsim {

namespace {

class SpatialDynamics final : public Dynamics {
 public:
  explicit SpatialDynamics(const spatial::Model& m) : m_(m), ws_(m) {}
  const Coordinates& coordinates() const override { return m_; }
  double r0() const override { return m_.r0; }   // orbit scenes; 0 otherwise
  double n0() const override { return m_.n0; }
  void accelerations(const double* q, const double* qd, const double* Q, const double* qdd_spec, double* qdd,
                     double* lambda) override {
    spatial::forward_dynamics(m_, ws_, q, qd, Q, qdd_spec, qdd, lambda);
  }
  double damper_power(const double* qd) const override {
    double p = 0;   // -c beta'^2 of every flexible joint's damper, -c_j eta_j'^2 of every modal one
    for (const spatial::Node& b : m_.nodes) {
      if (b.c != 0) p -= b.c * qd[b.coord] * qd[b.coord];
    }
    for (const spatial::Flex& f : m_.flex) {
      for (int j = 0; j < f.size(); ++j) p -= f.damping[j] * qd[f.eta0 + j] * qd[f.eta0 + j];
    }
    return p;
  }
  EnergyTerms energy(const double* q, const double* qd, const OrbitDeviation&) override {
    EnergyTerms e;
    const std::array<double, 2> TV = spatial::energies(m_, q, qd);   // V: the field's and the springs' (energy.cpp)
    e.T = TV[0];
    e.V_g = TV[1];
    e.E_rel = e.T + e.V_g;
    e.mass = m_.root_mass;
    for (const spatial::Node& b : m_.nodes) e.mass += b.mass;
    return e;
  }
  void initial_coordinates(double*, double*) override {}   // beta_k is a coordinate of its own
  const spatial::Model* spatial() const override { return &m_; }

 private:
  const spatial::Model& m_;
  spatial::Workspace ws_;
};

}   // namespace

std::unique_ptr<Dynamics> spatial_dynamics(const spatial::Model& m) { return std::make_unique<SpatialDynamics>(m); }

}   // namespace flexsim
