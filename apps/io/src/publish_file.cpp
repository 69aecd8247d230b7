#include "gpcddp/io/publish_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <system_error>

namespace gpcddp::io {

bool publishFile(const std::filesystem::path& from, const std::filesystem::path& to, bool replace) {
  if (replace) {
    std::filesystem::rename(from, to);
    return true;
  }
  if (::renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), RENAME_NOREPLACE) == 0) return true;
  if (errno == EEXIST) return false;
  if (errno != EINVAL && errno != ENOSYS)
    throw std::filesystem::filesystem_error("cannot rename", from, to,
                                            std::error_code(errno, std::generic_category()));
  // No RENAME_NOREPLACE on this file system: link() refuses an existing name just as well.
  if (::link(from.c_str(), to.c_str()) != 0) {
    if (errno == EEXIST) return false;
    throw std::filesystem::filesystem_error("cannot link", from, to,
                                            std::error_code(errno, std::generic_category()));
  }
  std::filesystem::remove(from);
  return true;
}

}  // namespace gpcddp::io
