#include "flexsim/plant.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "flexsim/body_terms.hpp"
#include "flexsim/forward_dynamics.hpp"
#include "flexsim/kinematics.hpp"

namespace flexsim {

// ---- Plant ------------------------------------------------------------------------------------

Plant::Plant(const Model& m, StateForm form)
    : m_(m), form_(form), ws_(m), q_(m.n), qd_(m.n), qdd_(m.n), Q_(m.n), qdd_spec_(m.specified.size()),
      lambda_(m.specified.size()), force_(m.n, 0.0) {
  for (int c : m.integrated) {
    if (m.coords[c].mode == CoordMode::Actuated) force_[c] = m.coords[c].force;
  }
  for (int c : m.integrated) {
    const Coordinate& co = m.coords[c];
    double r0 = 0, rate = 0;
    if (form == StateForm::Absolute) {
      // no reference: the state holds r ~ 6.8e6 m itself
    } else if (co.kind == CoordKind::R) {
      r0 = m.r0;
    } else if (co.kind == CoordKind::Theta || co.kind == CoordKind::PlatformPsi) {
      r0 = co.initial;   // theta(0) and psi_1(0): the reference turns at the mean motion
      rate = m.n0;
    }
    ref0_.push_back(r0);
    ref_rate_.push_back(rate);
  }
}

std::vector<double> Plant::initial_state() const {
  std::vector<double> q(m_.n), qd(m_.n);
  for (int i = 0; i < m_.n; ++i) {
    q[i] = m_.coords[i].initial;
    qd[i] = m_.coords[i].rate;
  }
  // Flexible joints: psi_k = eta_k + beta_k(0), in chain order (eta_k depends on psi_{k-1}).
  Workspace ws(m_);
  for (const Body& b : m_.bodies) {
    if (b.unit < 0 || b.psi_local != 3) continue;
    kinematics(m_, ws, q.data(), qd.data());
    const BodyWork& w = ws.bodies[&b - m_.bodies.data()];
    const UnitDesc& u = m_.desc.units[b.unit];
    q[b.offset + 3] = w.qt[2] + u.beta0;
    qd[b.offset + 3] = w.qtd[2] + u.beta_rate0;
  }
  return state_of(0.0, q.data(), qd.data());
}

std::vector<double> Plant::state_of(double t, const double* q, const double* qd) const {
  const int ni = n_integrated();
  std::vector<double> y(size(), 0.0);
  for (int k = 0; k < ni; ++k) {
    const int c = m_.integrated[k];
    y[k] = q[c] - ref0_[k] - ref_rate_[k] * t;
    y[ni + k] = qd[c] - ref_rate_[k];
  }
  return y;
}

void Plant::full_state(double t, const double* y, double* q, double* qd, double* qdd_spec) const {
  const int ni = n_integrated();
  for (int k = 0; k < ni; ++k) {
    const int c = m_.integrated[k];
    q[c] = ref0_[k] + ref_rate_[k] * t + y[k];
    qd[c] = ref_rate_[k] + y[ni + k];
  }
  for (std::size_t r = 0; r < m_.specified.size(); ++r) {
    const int c = m_.specified[r];
    m_.coords[c].profile.eval(t, &q[c], &qd[c], qdd_spec ? &qdd_spec[r] : nullptr);
  }
}

void Plant::generalized_forces(double t) {
  std::fill(Q_.begin(), Q_.end(), 0.0);
  for (int c : m_.integrated) {
    if (m_.coords[c].mode == CoordMode::Actuated) Q_[c] = force_[c];
  }
  if (extra_forces) extra_forces(t, q_.data(), qd_.data(), Q_.data());
}

double Plant::power() const {
  double p = 0;
  for (int i = 0; i < m_.n; ++i) p += Q_[i] * qd_[i];
  for (std::size_t r = 0; r < m_.specified.size(); ++r) p += lambda_[r] * qd_[m_.specified[r]];
  for (std::size_t i = 0; i < m_.bodies.size(); ++i) {
    for_each_damper(m_.bodies[i], ws_.bodies[i].qtd.data(), [&p](const Damper& d) { p += d.power(); });
  }
  return p;
}

void Plant::rhs(double t, const double* y, double* ydot) {
  full_state(t, y, q_.data(), qd_.data(), qdd_spec_.data());
  for (const Body& b : m_.bodies) {
    if (!b.kernel->telescopic) continue;
    const double l = q_[b.offset + b.n - 1];
    const double lo = m_.coords[b.offset + b.n - 1].range.lo, hi = m_.coords[b.offset + b.n - 1].range.hi;
    if (!(l >= lo - 1e-9 && l <= hi + 1e-9)) {
      std::ostringstream os;
      os << "length_" << b.unit + 1 << " = " << l << " m left its range [" << lo << ", " << hi << "]";
      throw RecoverableRhsError(os.str());
    }
  }
  generalized_forces(t);
  try {
    forward_dynamics(m_, ws_, q_.data(), qd_.data(), Q_.data(), qdd_spec_.data(), qdd_.data(), lambda_.data());
  } catch (const MassBlockError& e) {
    if (!e.stiffened) throw;
    throw RecoverableRhsError(e.what());   // a trial state: a shorter step may stay in range
  }
  const int ni = n_integrated();
  for (int k = 0; k < ni; ++k) {
    ydot[k] = y[ni + k];
    ydot[ni + k] = qdd_[m_.integrated[k]];
  }
  ydot[2 * ni] = power();
}

void Plant::accelerations(double t, const double* q, const double* qd, double* qdd, double* lambda) {
  std::copy(q, q + m_.n, q_.begin());
  std::copy(qd, qd + m_.n, qd_.begin());
  double qs, qds;
  for (std::size_t r = 0; r < m_.specified.size(); ++r) {
    m_.coords[m_.specified[r]].profile.eval(t, &qs, &qds, &qdd_spec_[r]);   // q''_s from the profiles
  }
  generalized_forces(t);
  forward_dynamics(m_, ws_, q_.data(), qd_.data(), Q_.data(), qdd_spec_.data(), qdd, lambda);
}

EnergyTerms Plant::energy(double t, const double* y) {
  full_state(t, y, q_.data(), qd_.data());
  OrbitDeviation dev;
  const int ni = n_integrated();
  for (int k = 0; k < ni; ++k) {
    const CoordKind kind = m_.coords[m_.integrated[k]].kind;
    // y holds the deviations themselves (Encke), or r and theta' (absolute form)
    const bool encke = form_ == StateForm::Encke;
    if (kind == CoordKind::R) {
      dev.dr = encke ? y[k] : y[k] - m_.r0;
      dev.dr_t = y[ni + k];
    } else if (kind == CoordKind::Theta) {
      dev.dtheta_t = encke ? y[ni + k] : y[ni + k] - m_.n0;
    }
  }
  return flexsim::energy(m_, ws_, q_.data(), qd_.data(), m_.env == EnvType::Orbit ? &dev : nullptr);
}

std::vector<double> Plant::state_scale() const {
  // Nominal sizes: what a small but significant deviation of each coordinate is.
  const int ni = n_integrated();
  std::vector<double> s(size());
  for (int k = 0; k < ni; ++k) {
    const Coordinate& c = m_.coords[m_.integrated[k]];
    double pos = 1e-2, rate = 1e-2;   // angles (rad), lengths and base (m)
    switch (c.kind) {
      case CoordKind::R: pos = 1.0; rate = 1e-3; break;                 // orbit radius deviation (m)
      case CoordKind::Theta: pos = 1.0 / m_.r0; rate = 1e-3 / m_.r0; break;   // along-track ~ 1 m
      case CoordKind::Delta: case CoordKind::Eps: pos = 1e-3; rate = 1e-3; break;   // modal (m)
      default: break;
    }
    s[k] = pos;
    s[ni + k] = rate;
  }
  s[2 * ni] = 1.0;   // work (J)
  return s;
}

std::string Plant::state_name(int i) const {
  const int ni = n_integrated();
  if (i == 2 * ni) return "W (work)";
  const std::string& name = m_.coords[m_.integrated[i % ni]].name;
  return i < ni ? name : name + "_rate";
}

}  // namespace flexsim
