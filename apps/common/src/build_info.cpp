#include "gpcddp/apps/build_info.hpp"

#include <H5public.h>
#include <oneapi/tbb/version.h>

#include <CLI/Version.hpp>
#include <Eigen/Core>
#include <boost/version.hpp>
#include <nlohmann/json.hpp>

namespace gpcddp::apps {

BuildInfo buildInfo() {
  BuildInfo b;
  b.version = GPCDDP_VERSION;
#if defined(__clang__)
  b.compiler = "Clang " __clang_version__;
#elif defined(__GNUC__)
  b.compiler = "GCC " __VERSION__;
#else
  b.compiler = "unknown";
#endif
  const auto n = [](int v) { return std::to_string(v); };
  b.dependencies = "Eigen " + n(EIGEN_WORLD_VERSION) + "." + n(EIGEN_MAJOR_VERSION) + "." +
                   n(EIGEN_MINOR_VERSION) + ", oneTBB " + TBB_VERSION_STRING + ", Boost " +
                   n(BOOST_VERSION / 100000) + "." + n(BOOST_VERSION / 100 % 1000) + ", HDF5 " +
                   n(H5_VERS_MAJOR) + "." + n(H5_VERS_MINOR) + "." + n(H5_VERS_RELEASE) +
                   ", nlohmann_json " + n(NLOHMANN_JSON_VERSION_MAJOR) + "." +
                   n(NLOHMANN_JSON_VERSION_MINOR) + "." + n(NLOHMANN_JSON_VERSION_PATCH) +
                   ", CLI11 " + CLI11_VERSION;
  return b;
}

void writeBuildAttributes(io::H5Writer& writer, const std::string& program) {
  const BuildInfo b = buildInfo();
  writer.setAttribute("/", "program", program);
  writer.setAttribute("/", "gpcddp_version", b.version);
  writer.setAttribute("/", "compiler", b.compiler);
  writer.setAttribute("/", "dependencies", b.dependencies);
}

}  // namespace gpcddp::apps
