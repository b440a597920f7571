// A chain of nested MJCF bodies compiled by MuJoCo from an in-memory file system.
//
// MuJoCo's XML parser (tinyxml2) refuses elements nested deeper than 100, and a chain is nested
// N deep, so the MJCF is split into files of per_file nested bodies, each <include>-ing the next
// inside its innermost body (every file is parsed on its own; the include is expanded in place,
// so the compiled model is the same as from one file: bench/peers_bench.cpp checks it).
#pragma once

#include <mujoco/mujoco.h>

#include <functional>
#include <string>

namespace flexsim::bench {

/// body(k), k = 0..n-1: body k's opening <body ...> element and its children (joint, inertial),
/// without the closing tag.  No gravity, angles in radians, inertias as given (not from geoms).
/// Throws std::runtime_error with MuJoCo's message if the model does not compile.
mjModel* load_nested_mjcf(const std::string& model_name, int n, const std::function<std::string(int)>& body,
                          int per_file = 50);

}   // namespace flexsim::bench
