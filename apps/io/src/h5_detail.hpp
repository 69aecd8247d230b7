#pragma once
// Internal helpers shared by the HDF5 writer and reader.

#include <H5Cpp.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>

#include "gpcddp/io/h5_writer.hpp"

namespace gpcddp::io::detail {

inline void silenceHdf5() {
  H5::Exception::dontPrint();
}

inline H5::StrType variableString() {
  H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  type.setCset(H5T_CSET_UTF8);
  return type;
}

/// Runs f, turning HDF5 exceptions into an H5Error that names the file and the object, and the
/// system's reason where a write failed for want of room (HDF5's message does not say it).
template <class F>
void guard(const std::filesystem::path& file, const std::string& object, F&& f) {
  errno = 0;
  try {
    f();
  } catch (const H5::Exception& e) {
    const int error = errno;
    const bool room = error == EFBIG || error == ENOSPC || error == EDQUOT;
    throw H5Error("HDF5 error on '" + object + "' in '" + file.string() + "': " + e.getDetailMsg() +
                  (room ? std::string(" (") + std::strerror(error) + ")" : ""));
  }
}

inline bool linkExists(const H5::H5File& file, const std::string& path) {
  if (path.empty() || path == "/") return true;
  std::size_t pos = 0;
  while (true) {
    pos = path.find('/', pos + 1);
    const std::string prefix = path.substr(0, pos);
    if (H5Lexists(file.getId(), prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (pos == std::string::npos) return true;
  }
}

/// Creates every group along path (all components, or all but the last).
inline void ensureGroups(H5::H5File& file, const std::string& path, bool includeLast) {
  std::size_t pos = 0;
  while (true) {
    pos = path.find('/', pos + 1);
    if (pos == std::string::npos && !includeLast) return;
    const std::string prefix = path.substr(0, pos);
    if (!prefix.empty() && prefix != "/" &&
        H5Lexists(file.getId(), prefix.c_str(), H5P_DEFAULT) <= 0)
      file.createGroup(prefix);
    if (pos == std::string::npos) return;
  }
}

/// Calls f(H5::H5Object&) on the group or dataset at path (for attributes).
template <class F>
void withObject(const H5::H5File& file, const std::string& path, F&& f) {
  if (path == "/" || path.empty()) {
    H5::Group root = file.openGroup("/");
    f(static_cast<H5::H5Object&>(root));
  } else if (file.childObjType(path) == H5O_TYPE_DATASET) {
    H5::DataSet ds = file.openDataSet(path);
    f(static_cast<H5::H5Object&>(ds));
  } else {
    H5::Group g = file.openGroup(path);
    f(static_cast<H5::H5Object&>(g));
  }
}

}  // namespace gpcddp::io::detail
