// The coordinates' machinery both models share (docs/architecture.md, "Where the spatial model
// goes"): profiles of the specified coordinates (Eq. 38's sine ramps and MODEL.md §4's rate
// ramps), the one check of a coordinate's values over time, and a coordinate built from its
// scene specification.
#include "flexsim/coordinates.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace flexsim {

[[noreturn]] void model_error(const std::string& key, const std::string& why) { throw ModelError(key + ": " + why); }

void require_finite(double v, const std::string& key) {
  if (!std::isfinite(v)) model_error(key, "must be a finite number");
}

void require_positive(double v, const std::string& key) {
  require_finite(v, key);
  if (!(v > 0)) model_error(key, "must be > 0");
}

void require_nonnegative(double v, const std::string& key) {
  require_finite(v, key);
  if (v < 0) model_error(key, "must be >= 0");
}

void check_vector(const std::vector<double>& v, int size, const std::string& key) {
  if (!v.empty() && static_cast<int>(v.size()) != size) {
    model_error(key, "has " + std::to_string(v.size()) + " entries, expected " + std::to_string(size));
  }
  for (double x : v) require_finite(x, key);
}

void check_damping(const std::vector<double>& c, int modes, const std::string& key) {
  check_vector(c, modes, key);
  for (double x : c) require_nonnegative(x, key);
}

namespace {

constexpr double kPi = 3.14159265358979323846;

/// t0 >= 0, duration > 0, finite, in time order without overlap: the time rules of both kinds of ramp.
void check_ramp_times(const std::vector<Ramp>& ramps, const std::string& key) {
  double t_prev = -INFINITY;
  for (std::size_t i = 0; i < ramps.size(); ++i) {
    const Ramp& r = ramps[i];
    const std::string rk = key + "[" + std::to_string(i) + "]";
    require_finite(r.t0, rk);
    require_finite(r.delta, rk);
    require_positive(r.duration, rk + " duration");
    if (r.t0 < 0) model_error(rk, "starts before t = 0");
    if (r.t0 < t_prev - 1e-12) model_error(rk, "overlaps the previous ramp of this coordinate");
    t_prev = r.t0 + r.duration;
  }
}

/// A value as a message gives it: an angle in degrees (`scale` 180/pi), a length in metres.
std::string shown(double v, double scale) {
  std::ostringstream os;
  os << v * scale;
  return os.str();
}

void check_rate_ramps(double initial, const std::vector<Ramp>& ramps, const std::string& key, double lo, double hi,
                      double scale) {
  check_ramp_times(ramps, key);
  if (std::isinf(lo) && std::isinf(hi)) return;
  Profile p;
  p.q0 = initial;
  p.rate_ramps = ramps;
  double rate = 0;
  for (std::size_t i = 0; i < ramps.size(); ++i) {
    const Ramp& r = ramps[i];
    const std::string rk = key + "[" + std::to_string(i) + "]";
    // the extremes of q in this phase and before it: its start, its end, and where the rate
    // (monotonic in a phase) crosses zero, found by bisection
    std::vector<double> times = {r.t0, r.t0 + r.duration};
    if ((rate < 0) != (rate + r.delta < 0) && rate != 0) {
      double a = r.t0, b = r.t0 + r.duration;
      for (int it = 0; it < 200 && b - a > 1e-12 * r.duration; ++it) {
        double qd = 0;
        const double mid = 0.5 * (a + b);
        p.eval(mid, nullptr, &qd, nullptr);
        ((qd < 0) == (rate < 0) ? a : b) = mid;
      }
      times.push_back(0.5 * (a + b));
    }
    for (double t : times) {
      double q = 0;
      p.eval(t, &q, nullptr, nullptr);
      if (q < lo - 1e-12 || q > hi + 1e-12) {
        std::ostringstream os;
        os << "reaches " << shown(q, scale) << " at t = " << t << " s, outside [" << shown(lo, scale) << ", "
           << shown(hi, scale) << "]";
        model_error(rk, os.str());
      }
    }
    rate += r.delta;
  }
  if (!ramps.empty() && std::abs(rate) > 1e-12 * std::max(1.0, std::abs(ramps.back().delta))) {
    std::ostringstream os;
    os << "ends at the rate " << shown(rate, scale) << ": a bounded coordinate ([" << shown(lo, scale) << ", "
       << shown(hi, scale) << "]) must come to rest (the rate changes add to 0)";
    model_error(key + "[" + std::to_string(ramps.size() - 1) + "]", os.str());
  }
}

}   // namespace

void check_profile(double initial, const std::vector<Ramp>& ramps, const std::string& initial_key,
                   const std::string& ramps_key, double lo, double hi, const std::vector<Ramp>& rate_ramps,
                   const std::string& rate_ramps_key, bool degrees) {
  const double scale = degrees ? 180 / kPi : 1;
  const std::string range = "[" + shown(lo, scale) + ", " + shown(hi, scale) + "]";
  require_finite(initial, initial_key);
  if (initial < lo - 1e-12 || initial > hi + 1e-12) {
    // the value is named by its key's last word: a coordinate's initial value, a controller's desired value
    const std::string leaf = initial_key.substr(initial_key.rfind('.') + 1);
    model_error(initial_key,
                leaf.substr(0, leaf.find("_deg")) + " value " + shown(initial, scale) + " outside " + range);
  }
  if (!ramps.empty() && !rate_ramps.empty()) {
    model_error(rate_ramps_key, "a coordinate takes ramps of its value or of its rate, not both");
  }
  check_rate_ramps(initial, rate_ramps, rate_ramps_key, lo, hi, scale);
  check_ramp_times(ramps, ramps_key);
  double value = initial;
  for (std::size_t i = 0; i < ramps.size(); ++i) {
    const Ramp& r = ramps[i];
    value += r.delta;   // a sine ramp is monotonic: its extremes are its end points
    if (value < lo - 1e-12 || value > hi + 1e-12) {
      model_error(ramps_key + "[" + std::to_string(i) + "]", "reaches " + shown(value, scale) + ", outside " + range);
    }
  }
}

/// Checks a coordinate's specification; `lo`/`hi` bound its values (check_profile), and so do an
/// angle's limits (CoordSpec::lo, hi; `angle`: reported in degrees).
void check_coord(const CoordSpec& c, const std::string& key, double lo, double hi, bool angle) {
  if (!(c.lo < c.hi) || std::isnan(c.lo) || std::isnan(c.hi))
    model_error(key + ".limits", "must be [lo, hi] with lo < hi");
  if (!angle && (std::isfinite(c.lo) || std::isfinite(c.hi)))
    model_error(key + ".limits", "only an angle takes limits");
  lo = std::max(lo, c.lo);
  hi = std::min(hi, c.hi);
  require_finite(c.initial, key + ".initial");
  require_finite(c.rate, key + ".rate");
  require_finite(c.force, key + ".force");
  if (c.mode == CoordMode::Locked || c.mode == CoordMode::Ramps) {
    if (c.rate != 0) model_error(key + ".rate", "a locked or ramped coordinate starts at rest");
  }
  if (c.mode != CoordMode::Ramps && !c.ramps.empty()) model_error(key + ".ramps", "ramps need mode: ramps");
  if (c.mode != CoordMode::Ramps && !c.rate_ramps.empty())
    model_error(key + ".rate_ramps", "rate ramps need mode: ramps");
  check_profile(c.initial, c.ramps, key + ".initial", key + ".ramps", lo, hi, c.rate_ramps, key + ".rate_ramps", angle);
}

Coordinate coord(std::string name, CoordKind kind) {
  Coordinate c;
  c.name = std::move(name);
  c.kind = kind;
  return c;
}

std::vector<Coordinate> modal_coordinates(const std::string& prefix, CoordKind kind, int count, int unit,
                                          const std::vector<double>& initial, const std::vector<double>& rate) {
  std::vector<Coordinate> out;
  for (int j = 0; j < count; ++j) {
    Coordinate c = coord(prefix + std::to_string(j + 1), kind);
    c.unit = unit;
    c.initial = initial.empty() ? 0 : initial[j];
    c.rate = rate.empty() ? 0 : rate[j];
    out.push_back(std::move(c));
  }
  return out;
}

/// A coordinate that follows a scene CoordSpec: its mode, initial value q0 and rate, force, and
/// (when specified) the profile q0 + v0 t + ramps.
Coordinate from_spec(std::string name, CoordKind kind, int unit, const CoordSpec& spec, double q0, double rate,
                     double v0) {
  Coordinate c = coord(std::move(name), kind);
  c.unit = unit;
  c.mode = spec.mode;
  c.initial = q0;
  c.rate = rate;
  c.force = spec.force;
  c.profile.q0 = q0;
  c.profile.v0 = v0;
  c.profile.ramps = spec.ramps;
  c.profile.rate_ramps = spec.rate_ramps;
  return c;
}

void Profile::eval(double t, double* q, double* qd, double* qdd) const {
  double v = q0 + v0 * t, r = v0, a = 0;
  for (const Ramp& ramp : ramps) {
    const double tau = t - ramp.t0;
    if (tau <= 0) continue;
    if (tau >= ramp.duration) {
      v += ramp.delta;
      continue;
    }
    // Eq. (38): q = (dq/dT)(tau - (dT/2pi) sin(2 pi tau/dT))
    const double w = 2 * kPi / ramp.duration, k = ramp.delta / ramp.duration;
    v += k * (tau - std::sin(w * tau) / w);
    r += k * (1 - std::cos(w * tau));
    a += k * w * std::sin(w * tau);
  }
  for (const Ramp& ramp : rate_ramps) {
    const double tau = t - ramp.t0;
    if (tau <= 0) continue;
    if (tau >= ramp.duration) {   // the ramp's rate change from then on, and what it added up to its end
      v += ramp.delta * (tau - 0.5 * ramp.duration);
      r += ramp.delta;
      continue;
    }
    // MODEL.md §4: q' = (dq'/dT)(tau - (dT/2pi) sin(2 pi tau/dT)), q its integral
    const double w = 2 * kPi / ramp.duration, k = ramp.delta / ramp.duration;
    v += k * (0.5 * tau * tau - (1 - std::cos(w * tau)) / (w * w));
    r += k * (tau - std::sin(w * tau) / w);
    a += k * (1 - std::cos(w * tau));
  }
  if (q) *q = v;
  if (qd) *qd = r;
  if (qdd) *qdd = a;
}

Range length_range(const UnitDesc& u) {
  if (!u.deployable) return {u.slewing.L, u.slewing.L};
  return {std::max(u.slewing.L, u.deployable->L), u.slewing.L + u.deployable->L};
}

Range base_range(const PlatformDesc& p) { return {-p.beam.L / 2, p.beam.L / 2}; }

int Coordinates::find(const std::string& name) const {
  for (std::size_t i = 0; i < coords.size(); ++i) {
    if (coords[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

}   // namespace flexsim
