#include "flexsim/stiffness.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>

namespace flexsim {

namespace {

// J v in the nominal sizes of the state: D^-1 (f(y0 + eps D v) - f(y0)) / eps, a backward
// difference where the forward one leaves the state's range (a length at its limit).
class ScaledJacobian {
 public:
  explicit ScaledJacobian(Plant& plant)
      : plant_(plant), n_(plant.size()), y0_(plant.initial_state()), D_(plant.state_scale()), f0_(n_), y_(n_), f_(n_) {
    plant_.rhs(0.0, y0_.data(), f0_.data());
  }
  int size() const { return n_; }
  void apply(const double* v, double* out) {
    const double eps = 1e-6;
    double sign = 1;
    for (int attempt = 0;; ++attempt) {
      for (int i = 0; i < n_; ++i) y_[i] = y0_[i] + sign * eps * D_[i] * v[i];
      try {
        plant_.rhs(0.0, y_.data(), f_.data());
        break;
      } catch (const RecoverableRhsError&) {
        if (attempt == 1) throw;
        sign = -1;
      }
    }
    for (int i = 0; i < n_; ++i) out[i] = sign * (f_[i] - f0_[i]) / (eps * D_[i]);
  }

 private:
  Plant& plant_;
  int n_;
  std::vector<double> y0_, D_, f0_, y_, f_;
};

double norm(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return std::sqrt(s);
}

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

// J^2's power iteration from a fixed pseudo-random start (no eigenvector of J is orthogonal to
// it in practice): returns the estimate of rho^2 (its growth's geometric mean over the second
// half) and leaves the last iterate in u.
double power_iteration(ScaledJacobian& J, int iterations, std::vector<double>& u) {
  const int n = J.size();
  std::vector<double> w(n);
  u.assign(n, 0.0);
  std::uint64_t seed = 0x9E3779B97F4A7C15ull;
  for (int i = 0; i < n; ++i) {
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    u[i] = static_cast<double>(seed >> 11) / 9007199254740992.0 - 0.5;
  }
  double un = norm(u);
  for (double& x : u) x /= un;
  double log_sum = 0;
  int counted = 0;
  for (int k = 0; k < iterations; ++k) {
    J.apply(u.data(), w.data());
    J.apply(w.data(), u.data());
    un = norm(u);
    if (!(un > 0) || !std::isfinite(un)) return 0;   // J^2 u = 0: no dynamics beyond drift
    for (double& x : u) x /= un;
    if (k >= iterations / 2) {
      log_sum += std::log(un);
      ++counted;
    }
  }
  return std::exp(log_sum / counted);
}

}   // namespace

double spectral_radius(Plant& plant, int iterations) {
  ScaledJacobian J(plant);
  std::vector<double> u;
  return std::sqrt(power_iteration(J, iterations, u));
}

std::complex<double> dominant_eigenvalue(Plant& plant, int iterations) {
  ScaledJacobian J(plant);
  const int n = J.size();
  std::vector<double> u, w(n), z(n), q2(n), Jq2(n);
  if (!(power_iteration(J, iterations, u) > 0)) return 0;
  // Rayleigh-Ritz on span{u, J u}: q1 = u, q2 = (w - a u) / r with w = J u and a = u.w;
  // H = Q^T J Q with J q2 = (J w - a w) / r.  Once J^2's iteration has converged, u lies in the
  // dominant eigenvector (a real eigenvalue) or the dominant pair's plane (H's pair).  A real
  // eigenvalue leaves in r only the differences' error (1e-6 of |w|) and what the iteration has
  // not removed; dividing by it would make H of noise: below 1e-3 of |w| (J u within 1e-3 rad of
  // u) the eigenvalue is taken as real, a, its imaginary part (if any) below 1e-3 of |lambda|.
  J.apply(u.data(), w.data());
  const double a = dot(u, w);
  for (int i = 0; i < n; ++i) q2[i] = w[i] - a * u[i];
  const double r = norm(q2);
  if (!(r > 1e-3 * norm(w))) return a;
  for (double& x : q2) x /= r;
  J.apply(w.data(), z.data());
  for (int i = 0; i < n; ++i) Jq2[i] = (z[i] - a * w[i]) / r;
  Eigen::Matrix2d H;
  H << a, dot(u, Jq2), dot(q2, w), dot(q2, Jq2);
  const Eigen::Vector2cd ev = H.eigenvalues();
  std::complex<double> lam = std::abs(ev(0)) >= std::abs(ev(1)) ? ev(0) : ev(1);
  return lam.imag() < 0 ? std::conj(lam) : lam;
}

std::vector<std::complex<double>> jacobian_spectrum(Plant& plant) {
  ScaledJacobian J(plant);
  const int n = J.size();
  Eigen::MatrixXd A(n, n);
  std::vector<double> e(n, 0.0), col(n);
  for (int j = 0; j < n; ++j) {
    e[j] = 1;
    J.apply(e.data(), col.data());
    e[j] = 0;
    for (int i = 0; i < n; ++i) A(i, j) = col[i];
  }
  const Eigen::EigenSolver<Eigen::MatrixXd> es(A, false);
  if (es.info() != Eigen::Success)
    throw std::runtime_error("integrator auto: the eigenvalues of the Jacobian at t = 0 did not converge");
  const Eigen::VectorXcd& ev = es.eigenvalues();
  return std::vector<std::complex<double>>(ev.data(), ev.data() + n);
}

namespace {

bool persistent(std::complex<double> lam, double output_dt) { return -lam.real() * output_dt <= kDecayPerRow; }

Stiffness finish(Stiffness s) {
  s.ratio = s.rho / s.omega_resolve;
  s.stiff = s.ratio > kStiffRatio;
  return s;
}

}   // namespace

Stiffness classify_spectrum(const std::vector<std::complex<double>>& eigenvalues, double output_dt) {
  Stiffness s;
  s.omega_resolve = 1 / output_dt;
  for (const std::complex<double>& lam : eigenvalues) {
    if (std::abs(lam) > s.rho) {
      s.rho = std::abs(lam);
      s.fastest = lam;
    }
    if (persistent(lam, output_dt)) s.omega_resolve = std::max(s.omega_resolve, std::abs(lam));
  }
  return finish(s);
}

Stiffness classify_dominant(std::complex<double> dominant, double output_dt) {
  Stiffness s;
  s.rho = std::abs(dominant);
  s.fastest = dominant;
  s.omega_resolve = std::max(1 / output_dt, persistent(dominant, output_dt) ? s.rho : 0.0);
  return finish(s);
}

MethodChoice choose_method(Plant& plant, double output_dt) {
  const int n = plant.size();
  const bool spectrum = n <= kSpectrumStates;
  const Stiffness s = spectrum ? classify_spectrum(jacobian_spectrum(plant), output_dt)
                               : classify_dominant(dominant_eigenvalue(plant), output_dt);
  const bool dense = n <= kDenseStates;
  const double turn = s.omega_resolve * output_dt;   // rad between rows of the fastest persistent motion
  const bool unfollowed = !s.stiff && turn > kUnfollowedTurn;
  MethodChoice c;
  c.rho = s.rho;
  c.ratio = s.ratio;
  if (s.stiff)
    c.method = dense ? Method::BdfDense : Method::BdfSpgmr;
  else if (unfollowed && dense)
    c.method = Method::BdfDense;
  else
    c.method = dense ? Method::Adams : Method::AdamsFixedPoint;
  std::ostringstream os;
  os << "rho / omega_resolve = " << s.rho << " / " << s.omega_resolve << " = " << s.ratio << (s.stiff ? " > " : " <= ")
     << kStiffRatio << " (" << (s.stiff ? "stiff" : "non-stiff") << "; fastest eigenvalue " << s.fastest.real()
     << (s.fastest.imag() < 0 ? " - " : " + ") << std::fabs(s.fastest.imag()) << "i, "
     << (persistent(s.fastest, output_dt) ? "persistent" : "decaying") << "; "
     << (spectrum ? "all eigenvalues of J, " : "power iteration only, ") << n << (spectrum ? " <= " : " > ")
     << kSpectrumStates << " states)";
  if (!s.stiff)
    os << ", omega_resolve * output_dt = " << turn << (unfollowed ? " > " : " <= ") << kUnfollowedTurn << " rad"
       << (unfollowed ? " (its phase not followed)" : "");
  os << ", " << n << (dense ? " <= " : " > ") << kDenseStates << " states: " << method_name(c.method);
  c.reason = os.str();
  return c;
}

IntegratorOptions resolve_method(const IntegratorOptions& options, Plant& plant, double output_dt,
                                 MethodChoice* choice) {
  IntegratorOptions o = options;
  MethodChoice c;
  c.method = options.method;
  if (options.method == Method::Auto) {
    c = choose_method(plant, output_dt);
    o.method = c.method;
  }
  if (choice) *choice = c;
  return o;
}

}   // namespace flexsim
