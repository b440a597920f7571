// Systems for the benchmarks: the paper's platform carrying a chain of n identical units.
#pragma once

#include "flexsim/system.hpp"

namespace flexsim::bench {

/// Orbit, flexible platform (1 mode) and n telescopic units with 1 mode and a flexible joint:
/// alpha actuated, length locked (the paper's data, MODEL.md §7).
SystemDesc paper_chain(int n_units, int modes = 1);

}  // namespace flexsim::bench
