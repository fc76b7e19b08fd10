#pragma once
// Not part of basin's API: an oracle for the tests and benchmarks, which may change or go at any time.
#include <string>

#include "basin/io.hpp"

namespace basin::detail {

/// load_mesh with OBJ, OFF and PLY read through OpenMesh's readers instead of basin's own: the path before
/// basin had its own, in float precision and trusting the counts a file declares, so that some damaged files
/// make it loop or allocate gigabytes. For comparisons on valid files only (tests/io_test_helpers.hpp,
/// bench/io_bench).
LoadedMesh load_mesh_with_openmesh(const std::string& path, const LoadOptions& options = {});

}  // namespace basin::detail
