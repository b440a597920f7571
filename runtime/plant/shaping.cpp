#include "flexsim/shaping.hpp"

#include <cmath>

namespace flexsim {

namespace {
constexpr double kPi = 3.14159265358979323846;
}   // namespace

const std::vector<std::pair<std::string, ShaperType>>& shaper_types() {
  static const std::vector<std::pair<std::string, ShaperType>> types = {
      {"zv", ShaperType::ZV}, {"zvd", ShaperType::ZVD}, {"ei", ShaperType::EI}};
  return types;
}

const std::string& shaper_name(ShaperType type) {
  for (const auto& [name, t] : shaper_types()) {
    if (t == type) return name;
  }
  return shaper_types().front().first;   // (every type is in the list)
}

std::vector<Impulse> shaper_impulses(const ShapingDesc& s) {
  const double zeta = s.damping.value_or(0), root = std::sqrt(1 - zeta * zeta);
  const double K = std::exp(-zeta * kPi / root);
  const double Td = 1 / (*s.frequency_hz * root);   // the damped period 2 pi / omega_d
  std::vector<double> a;
  switch (s.type) {
    case ShaperType::ZV:
      a = {1, K};
      break;
    case ShaperType::ZVD:
      a = {1, 2 * K, K * K};
      break;
    case ShaperType::EI:
      a = {(1 + s.vtol) / 4, (1 - s.vtol) / 2 * K, (1 + s.vtol) / 4 * K * K};
      break;
  }
  double sum = 0;
  for (double ai : a) sum += ai;
  std::vector<Impulse> out;
  for (std::size_t i = 0; i < a.size(); ++i) out.push_back({0.5 * Td * static_cast<double>(i), a[i] / sum});
  return out;
}

std::vector<Ramp> shaped_ramps(const std::vector<Ramp>& ramps, const std::vector<Impulse>& impulses) {
  if (impulses.empty()) return ramps;
  std::vector<Ramp> out;
  for (const Ramp& r : ramps) {   // q_d * sum A_i delta(t - t_i) = sum A_i q_d(t - t_i)
    for (const Impulse& p : impulses) out.push_back({r.t0 + p.t, r.duration, p.amplitude * r.delta});
  }
  return out;
}

}   // namespace flexsim
