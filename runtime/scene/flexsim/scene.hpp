// Scene files (YAML): a system, its maneuver and the simulation settings.  The format is
// documented in docs/scenes.md.  Every error names the file, the key path (units[0].slewing.mass),
// the line where the YAML parser gives one, and the reason.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include <optional>

#include "flexsim/control.hpp"
#include "flexsim/integrator.hpp"
#include "flexsim/output_rows.hpp"
#include "flexsim/system.hpp"

namespace flexsim {

/// A scene the parser refused.  what() is "FILE:LINE: KEY: REASON" (":LINE" when known).
class SceneError : public std::runtime_error {
 public:
  SceneError(std::string file, std::string key, int line, std::string reason);
  std::string file, key, reason;
  int line;   ///< 1-based, 0 when unknown
};

struct Scene {
  std::string path;   ///< the file it came from ("<string>" for parse_scene)
  std::string text;   ///< the YAML text itself (echoed into run.json)
  SystemDesc system;
  SimulationSettings simulation;
  OutputSettings output;   ///< the `output:` section (geometry, full columns)
  std::optional<ControlDesc> control;   ///< the `control:` section (feedback linearization)
};

/// Reads and validates a scene file; throws SceneError.  A scene that loads is one that
/// Model::build() accepts (the model's own checks are reported with the scene's key paths).
Scene load_scene(const std::string& path);

/// The same from text (`name` stands for the file in messages).
Scene parse_scene(const std::string& text, const std::string& name = "<string>");

/// The scene as written, without the model's and the controller's checks (parse_scene's last
/// step): every file-level rule holds, but its SystemDesc may be one that no model builds yet (a
/// flexible spatial unit).  For tools that look at what a scene says, and the parser's tests.
Scene read_scene(const std::string& text, const std::string& name = "<string>");

/// The scene's text with values set at key paths: each change a KEY_PATH (`units[0].payload.mass`:
/// keys joined by dots, list indices in brackets; the missing maps on the way are made) and its
/// value as YAML text (JSON is YAML), or none to remove the key.  Python's Scene.replace and the
/// scene's control.model use this one grammar.  Throws SceneError(file, KEY_PATH, 0, reason) for a
/// path that is not one or does not fit the tree (an index beyond a list).
std::string set_key_paths(const std::string& text, const std::string& file,
                          const std::vector<std::pair<std::string, std::optional<std::string>>>& changes);

/// The keys only spatial scenes take (`model: spatial`), as paths with `units[k]` for every unit:
/// a planar scene refuses each by name.  docs/scenes.md's spatial table is checked against it.
std::vector<std::string> spatial_scene_keys();

/// The first of `words` closest to `word` (an insertion, deletion, substitution or swap of two
/// neighbours each count 1), if one is within 2; "" otherwise: the "did you mean" of the scene's
/// keys and words, and of the command line's options and integrator names.
std::string closest(const std::string& word, const std::vector<std::string>& words);

}   // namespace flexsim
