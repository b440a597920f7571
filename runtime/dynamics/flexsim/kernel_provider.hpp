// The kernels of a body type: the committed catalogue's (generated/src/registry.cpp), or, for a
// shape set it lacks, one generated, compiled and loaded on demand and kept in a cache.
//
// A miss in the registry runs codegen/generate.py --set NAME (SymPy: derivation, code) into a
// temporary folder, compiles it with the flags of flexsim_generated into one shared object,
// renames the folder into the cache when complete and loads it (dlopen; its ondemand.cpp hands
// over the same tables as the registry's).  An entry is keyed by everything its bytes depend on
// (KeyMaterial); a lock file per entry lets one process build while another waits, and an entry
// whose manifest does not match (a stale key, a damaged object) is rebuilt, never loaded.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "flexsim/kernels.hpp"

namespace flexsim::kernels {
namespace gen = generated;

/// An on-demand kernel that cannot be had: the message says why and what to do.
class KernelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Where the on-demand kernels come from and go, each overridable by an environment variable
/// (the one place that knows them): FLEXSIM_CODEGEN_DIR (the generator, default the source
/// tree's codegen/, or an installed tree's share/flexsim/codegen/), FLEXSIM_KERNEL_INCLUDE (the
/// folder of flexsim/kernels.hpp: generated/include/, or the installed include/), FLEXSIM_PYTHON,
/// FLEXSIM_CXX (default the compiler flexsim was built with), FLEXSIM_KERNEL_CACHE (default
/// $XDG_CACHE_HOME/flexsim/kernels, or ~/.cache/flexsim/kernels).
struct KernelPaths {
  std::string codegen, include, python, cxx, cache;
  std::vector<std::string> flags;   ///< flexsim_generated's optimization flags (CMakeLists.txt)
};
KernelPaths kernel_paths();

/// The shape set of a body type, as codegen/bodies.py names it (platform_s2_r0, unit_s6_r0_fixed),
/// and the size of its q~ with the joint (checked against every catalogue entry in a test).
std::string shape_set_name(gen::BodyKind kind, int s, int r, bool telescopic);
int body_dofs(gen::BodyKind kind, int s, int r, bool telescopic, bool flex_joint);

/// The tables of one loaded shape set (a unit's: both joints).
struct KernelTables {
  gen::Span<gen::BodyKernel> bodies;
  gen::Span<gen::AttachKernel> attachments;
  gen::Span<gen::StiffeningKernel> stiffening;
};

/// The shape set `name` from the cache, built first if it is not there or not valid; loaded once
/// a process.  Progress lines (one a stage, with its time) on stderr.  Throws KernelError.
const KernelTables& load_shape_set(const std::string& name);

/// The registry's kernel, or the on-demand one (load_shape_set) when the catalogue lacks it.
/// Throws KernelError when it cannot be built, exceeds the runtime's buffers (kMaxBodyDofs), or
/// FLEXSIM_KERNELS_ON_DEMAND=0 (fuzzing, a machine without the generator) forbids building.
const gen::BodyKernel* find_body(gen::BodyKind kind, int s, int r, bool telescopic, bool flex_joint);
const gen::AttachKernel* find_attach(gen::BodyKind kind, int s, int r, bool telescopic, bool flex_joint);
const gen::StiffeningKernel* find_stiffening(gen::BodyKind kind, int s, int r, bool telescopic, bool flex_joint);

/// One entry of the cache folder: its shape set, folder, whether it is valid for this build
/// (else why not), and its size in bytes.
struct CacheEntry {
  std::string set, folder, problem;
  bool valid = false;
  long long bytes = 0;
};
std::vector<CacheEntry> cache_entries();
/// Removes every entry, lock and unfinished build of the cache folder; returns how many entries.
int clear_cache();

}   // namespace flexsim::kernels
