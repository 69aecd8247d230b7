#pragma once
// What built a program: the gpcddp version, the compiler and the versions of the libraries it
// was compiled against, written into every output file (root attributes) so that a result can
// be traced to the code that made it.

#include <string>

#include "gpcddp/io/h5_writer.hpp"

namespace gpcddp::apps {

struct BuildInfo {
  std::string version;       ///< gpcddp (the CMake project version)
  std::string compiler;      ///< e.g. "GCC 12.2.0"
  std::string dependencies;  ///< "Eigen 3.4.0, oneTBB 2021.8, Boost 1.74, HDF5 1.10.8, ..."
};

BuildInfo buildInfo();

/// Root attributes program, gpcddp_version, compiler, dependencies.
void writeBuildAttributes(io::H5Writer& writer, const std::string& program);

}  // namespace gpcddp::apps
