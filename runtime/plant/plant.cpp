#include "flexsim/plant.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "flexsim/body_terms.hpp"   // MassBlockError

namespace flexsim {

// ---- Plant ------------------------------------------------------------------------------------

Plant::Plant(const Model& m, StateForm form) : Plant(planar_dynamics(m), form) {}

Plant::Plant(const spatial::Model& m, StateForm form) : Plant(spatial_dynamics(m), form) {}

Plant::Plant(std::unique_ptr<Dynamics> dyn, StateForm form)
    : dyn_(std::move(dyn)),
      c_(dyn_->coordinates()),
      form_(form),
      q_(c_.n),
      qd_(c_.n),
      qdd_(c_.n),
      Q_(c_.n),
      qdd_spec_(c_.specified.size()),
      lambda_(c_.specified.size()),
      force_(c_.n, 0.0) {
  for (int c : c_.integrated) {
    if (c_.coords[c].mode == CoordMode::Actuated) force_[c] = c_.coords[c].force;
  }
  for (int i = 0; i < c_.n; ++i) {
    if (c_.coords[i].kind == CoordKind::Length) lengths_.push_back(i);
  }
  for (int c : c_.integrated) {
    const Coordinate& co = c_.coords[c];
    double r0 = 0, rate = 0;
    if (form == StateForm::Absolute) {
      // no reference: the state holds r ~ 6.8e6 m itself
    } else if (co.kind == CoordKind::R) {
      r0 = dyn_->r0();
    } else if (co.kind == CoordKind::Theta || co.kind == CoordKind::PlatformPsi) {
      r0 = co.initial;   // theta(0) and psi_1(0): the reference turns at the mean motion
      rate = dyn_->n0();
    }
    ref0_.push_back(r0);
    ref_rate_.push_back(rate);
  }
}

const Model& Plant::model() const {
  if (!dyn_->planar()) throw std::logic_error("the spatial model's plant has no planar Model");
  return *dyn_->planar();
}

Workspace& Plant::workspace() {
  if (!dyn_->planar_workspace()) throw std::logic_error("the spatial model's plant has no planar Workspace");
  return *dyn_->planar_workspace();
}

std::vector<double> Plant::initial_state() const {
  std::vector<double> q(c_.n), qd(c_.n);
  for (int i = 0; i < c_.n; ++i) {
    q[i] = c_.coords[i].initial;
    qd[i] = c_.coords[i].rate;
  }
  dyn_->initial_coordinates(q.data(), qd.data());
  return state_of(0.0, q.data(), qd.data());
}

std::vector<double> Plant::state_of(double t, const double* q, const double* qd) const {
  const int ni = n_integrated();
  std::vector<double> y(size(), 0.0);
  for (int k = 0; k < ni; ++k) {
    const int c = c_.integrated[k];
    y[k] = q[c] - ref0_[k] - ref_rate_[k] * t;
    y[ni + k] = qd[c] - ref_rate_[k];
  }
  return y;
}

void Plant::full_state(double t, const double* y, double* q, double* qd, double* qdd_spec) const {
  const int ni = n_integrated();
  for (int k = 0; k < ni; ++k) {
    const int c = c_.integrated[k];
    q[c] = ref0_[k] + ref_rate_[k] * t + y[k];
    qd[c] = ref_rate_[k] + y[ni + k];
  }
  for (std::size_t r = 0; r < c_.specified.size(); ++r) {
    const int c = c_.specified[r];
    c_.coords[c].profile.eval(t, &q[c], &qd[c], qdd_spec ? &qdd_spec[r] : nullptr);
  }
}

void Plant::generalized_forces(double t) {
  std::fill(Q_.begin(), Q_.end(), 0.0);
  for (int c : c_.integrated) {
    if (c_.coords[c].mode == CoordMode::Actuated) Q_[c] = force_[c];
  }
  if (extra_forces) extra_forces(t, q_.data(), qd_.data(), Q_.data());
}

double Plant::power() const {
  double p = 0;
  for (int i = 0; i < c_.n; ++i) p += Q_[i] * qd_[i];
  for (std::size_t r = 0; r < c_.specified.size(); ++r) p += lambda_[r] * qd_[c_.specified[r]];
  return p + dyn_->damper_power(qd_.data());
}

void Plant::rhs(double t, const double* y, double* ydot) {
  full_state(t, y, q_.data(), qd_.data(), qdd_spec_.data());
  for (int c : lengths_) {
    const double l = q_[c], lo = c_.coords[c].range.lo, hi = c_.coords[c].range.hi;
    if (!(l >= lo - 1e-9 && l <= hi + 1e-9)) {
      std::ostringstream os;
      os << c_.coords[c].name << " = " << l << " m left its range [" << lo << ", " << hi << "]";
      throw RecoverableRhsError(os.str());
    }
  }
  generalized_forces(t);
  try {
    dyn_->accelerations(q_.data(), qd_.data(), Q_.data(), qdd_spec_.data(), qdd_.data(), lambda_.data());
  } catch (const MassBlockError& e) {
    if (!e.stiffened) throw;
    throw RecoverableRhsError(e.what());   // a trial state: a shorter step may stay in range
  }
  const int ni = n_integrated();
  for (int k = 0; k < ni; ++k) {
    ydot[k] = y[ni + k];
    ydot[ni + k] = qdd_[c_.integrated[k]];
  }
  ydot[2 * ni] = power();
}

void Plant::accelerations(double t, const double* q, const double* qd, double* qdd, double* lambda) {
  std::copy(q, q + c_.n, q_.begin());
  std::copy(qd, qd + c_.n, qd_.begin());
  double qs, qds;
  for (std::size_t r = 0; r < c_.specified.size(); ++r) {
    c_.coords[c_.specified[r]].profile.eval(t, &qs, &qds, &qdd_spec_[r]);   // q''_s from the profiles
  }
  generalized_forces(t);
  dyn_->accelerations(q_.data(), qd_.data(), Q_.data(), qdd_spec_.data(), qdd, lambda);
}

EnergyTerms Plant::energy(double t, const double* y) {
  full_state(t, y, q_.data(), qd_.data());
  OrbitDeviation dev;
  const int ni = n_integrated();
  for (int k = 0; k < ni; ++k) {
    const CoordKind kind = c_.coords[c_.integrated[k]].kind;
    // y holds the deviations themselves (Encke), or r and theta' (absolute form)
    const bool encke = form_ == StateForm::Encke;
    if (kind == CoordKind::R) {
      dev.dr = encke ? y[k] : y[k] - dyn_->r0();
      dev.dr_t = y[ni + k];
    } else if (kind == CoordKind::Theta) {
      dev.dtheta_t = encke ? y[ni + k] : y[ni + k] - dyn_->n0();
    }
  }
  return dyn_->energy(q_.data(), qd_.data(), dev);
}

std::vector<double> Plant::state_scale() const {
  // Nominal sizes: what a small but significant deviation of each coordinate is.
  const int ni = n_integrated();
  std::vector<double> s(size());
  for (int k = 0; k < ni; ++k) {
    const Coordinate& c = c_.coords[c_.integrated[k]];
    double pos = 1e-2, rate = 1e-2;   // angles (rad), lengths and base (m)
    switch (c.kind) {
      case CoordKind::R:
        pos = 1.0;
        rate = 1e-3;
        break;   // orbit radius deviation (m)
      case CoordKind::Theta:
        pos = 1.0 / dyn_->r0();
        rate = 1e-3 / dyn_->r0();
        break;   // along-track ~ 1 m
      case CoordKind::Delta:
      case CoordKind::Eps:
        pos = 1e-3;
        rate = 1e-3;
        break;   // modal (m)
      default:
        break;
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
  const std::string& name = c_.coords[c_.integrated[i % ni]].name;
  return i < ni ? name : name + "_rate";
}

}   // namespace flexsim
