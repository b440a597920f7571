// libFuzzer target for the scene parser (`make fuzz`): any text either loads, and then builds
// (parse_scene calls Model::build), or is refused with a SceneError that names the file.  Any
// other exception, a crash, a sanitizer report or a hang is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "flexsim/scene.hpp"

// Mode counts beyond the catalogue are refused (a SceneError), not built on demand: a build takes
// seconds, which libFuzzer's -timeout counts as a hang.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  setenv("FLEXSIM_KERNELS_ON_DEMAND", "0", 1);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    flexsim::parse_scene(text, "fuzz.yaml");
  } catch (const flexsim::SceneError& e) {
    if (std::string(e.what()).rfind("fuzz.yaml", 0) != 0) std::abort();
  }
  return 0;
}
