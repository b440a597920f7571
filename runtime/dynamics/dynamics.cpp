// The planar model behind the Dynamics interface: the calls the plant made of it before the
// interface, unchanged (the same bits).
#include "flexsim/dynamics.hpp"

#include "flexsim/body_terms.hpp"
#include "flexsim/forward_dynamics.hpp"
#include "flexsim/kinematics.hpp"
#include "flexsim/model.hpp"
#include "flexsim/workspace.hpp"

namespace flexsim {

namespace {

class PlanarDynamics final : public Dynamics {
 public:
  explicit PlanarDynamics(const Model& m) : m_(m), ws_(m) {}
  const Coordinates& coordinates() const override { return m_; }
  double r0() const override { return m_.r0; }
  double n0() const override { return m_.n0; }
  void accelerations(const double* q, const double* qd, const double* Q, const double* qdd_spec, double* qdd,
                     double* lambda) override {
    forward_dynamics(m_, ws_, q, qd, Q, qdd_spec, qdd, lambda);
  }
  double damper_power(const double*) const override {
    double p = 0;   // the bodies' rates q~' of the last kinematics
    for (std::size_t i = 0; i < m_.bodies.size(); ++i) {
      for_each_damper(m_.bodies[i], ws_.bodies[i].qtd.data(), [&p](const Damper& d) { p += d.power(); });
    }
    return p;
  }
  EnergyTerms energy(const double* q, const double* qd, const OrbitDeviation& dev) override {
    return flexsim::energy(m_, ws_, q, qd, m_.env == EnvType::Orbit ? &dev : nullptr);
  }
  void initial_coordinates(double* q, double* qd) override;
  const Model* planar() const override { return &m_; }
  Workspace* planar_workspace() override { return &ws_; }

 private:
  const Model& m_;
  Workspace ws_;
};

void PlanarDynamics::initial_coordinates(double* q, double* qd) {
  // Flexible joints: psi_k = eta_k + beta_k(0), in chain order (eta_k depends on psi_{k-1}).
  Workspace ws(m_);
  for (const Body& b : m_.bodies) {
    if (b.unit < 0 || b.psi_local != 3) continue;
    kinematics(m_, ws, q, qd);
    const BodyWork& w = ws.bodies[&b - m_.bodies.data()];
    const UnitDesc& u = m_.desc.units[b.unit];
    q[b.offset + 3] = w.qt[2] + u.beta0;
    qd[b.offset + 3] = w.qtd[2] + u.beta_rate0;
  }
}

}   // namespace

std::unique_ptr<Dynamics> planar_dynamics(const Model& m) { return std::make_unique<PlanarDynamics>(m); }

}   // namespace flexsim
