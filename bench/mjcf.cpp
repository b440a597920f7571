#include "mjcf.hpp"

#include <algorithm>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <utility>
#include <vector>

namespace flexsim::bench {
namespace {

std::string file_name(int first, int per_file) { return "chain_" + std::to_string(first / per_file) + ".xml"; }

/// Bodies first..last-1 nested, the next file included inside the innermost.
std::string nested(int first, int last, int n, int per_file, const std::function<std::string(int)>& body) {
  std::string x;
  for (int k = first; k < last; ++k) x += body(k) + "\n";
  if (last < n) x += "<include file=\"" + file_name(last, per_file) + "\"/>\n";
  for (int k = first; k < last; ++k) x += "</body>";
  return x + "\n";
}

}   // namespace

mjModel* load_nested_mjcf(const std::string& model_name, int n, const std::function<std::string(int)>& body,
                          int per_file) {
  std::vector<std::pair<std::string, std::string>> files;   // (name, contents); the first is the model
  files.emplace_back(file_name(0, per_file), "<mujoco model=\"" + model_name +
                                                 "\">\n"
                                                 "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
                                                 "  <option gravity=\"0 0 0\" timestep=\"0.001\"/>\n"
                                                 "  <worldbody>\n" +
                                                 nested(0, std::min(n, per_file), n, per_file, body) +
                                                 "  </worldbody>\n</mujoco>\n");
  for (int first = per_file; first < n; first += per_file) {
    files.emplace_back(file_name(first, per_file),
                       "<mujoco>\n" + nested(first, std::min(n, first + per_file), n, per_file, body) + "</mujoco>\n");
  }
  auto vfs = std::make_unique<mjVFS>();   // ~2 MB: not on the stack
  mj_defaultVFS(vfs.get());
  for (const auto& [name, xml] : files) {
    if (mj_makeEmptyFileVFS(vfs.get(), name.c_str(), static_cast<int>(xml.size())) != 0) {
      throw std::runtime_error("mujoco: VFS");
    }
    std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), name.c_str())], xml.data(), xml.size());
  }
  char err[1000] = "";
  mjModel* m = mj_loadXML(files[0].first.c_str(), vfs.get(), err, sizeof err);
  mj_deleteVFS(vfs.get());
  if (!m) throw std::runtime_error(std::string("mujoco: ") + err);
  return m;
}

}   // namespace flexsim::bench
