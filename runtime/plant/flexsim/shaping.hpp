// Input shaping of the controller's desired profiles (Singer & Seering 1990; docs/control.md,
// "Input shaping"): q_d is convolved with a train of impulses A_i delta(t - t_i), sum A_i = 1,
// timed so that the vibration each starts in a mode of natural frequency omega_n and damping
// ratio zeta cancels the others'.  With K = exp(-zeta pi / sqrt(1 - zeta^2)) and the damped
// period T_d = 2 pi / (omega_n sqrt(1 - zeta^2)):
//
//   ZV   A = [1, K] / (1 + K),                     t = [0, T_d/2]
//   ZVD  A = [1, 2K, K^2] / (1 + K)^2,              t = [0, T_d/2, T_d]
//   EI   A = [(1+V)/4, (1-V)/2 K, (1+V)/4 K^2] / S, t = [0, T_d/2, T_d]   (S: their sum)
//
// EI (Singhose, Seering & Singer) tolerates a residual vibration V at omega_n to keep it below V
// over a wider band of frequencies; its closed form is exact for zeta = 0, and for zeta > 0 its
// phasors are weighted by K^i as ZV's and ZVD's are (the residual at omega_n is then K^2 V / S,
// below V: 0.85 V at zeta = 0.05).
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "flexsim/system.hpp"

namespace flexsim {

enum class ShaperType { ZV, ZVD, EI };

/// The shapers by their scene names (zv, zvd, ei): the parser's list and run.json's names.
const std::vector<std::pair<std::string, ShaperType>>& shaper_types();
const std::string& shaper_name(ShaperType type);

/// control.shaping: one shaper for every controlled coordinate's profile.
struct ShapingDesc {
  ShaperType type = ShaperType::ZV;
  /// the mode's natural frequency f_n = omega_n / 2 pi (Hz); none: `auto`, the first flexible
  /// mode of the linear model at t = 0 (resolve_shaping, modes.hpp)
  std::optional<double> frequency_hz;
  std::optional<double> damping;   ///< zeta in [0, 1); none: the auto mode's, or 0
  double vtol = 0.05;   ///< EI: the tolerated residual vibration V, in (0, 1)
};

struct Impulse {
  double t = 0, amplitude = 0;
};

/// The impulses above, of a shaper whose frequency and damping are given (> 0 and [0, 1): the
/// controller's checks).
std::vector<Impulse> shaper_impulses(const ShapingDesc& shaping);

/// The sine ramps of a profile convolved with the impulses: ramp (t0, T, delta) becomes the ramps
/// (t0 + t_i, T, A_i delta).  A profile's initial value and rate are not shaped (sum A_i = 1 keeps
/// the value, and the desired pitch's orbit rate n0 t is no maneuver).  No impulses: the ramps.
std::vector<Ramp> shaped_ramps(const std::vector<Ramp>& ramps, const std::vector<Impulse>& impulses);

}   // namespace flexsim
