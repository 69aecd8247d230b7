#include "gpcddp/io/temporary_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <mutex>
#include <random>
#include <system_error>

#include "gpcddp/io/publish_file.hpp"
#include "gpcddp/io/signal_cleanup.hpp"

namespace gpcddp::io {
namespace {

// Read once before main, while the process has one thread (umask() sets it to read it).
const mode_t kUmask = [] {
  const mode_t mask = ::umask(077);
  ::umask(mask);
  return mask;
}();

// Six letters and digits from the system's entropy: 62^6 (5.7e10) names per final name.
std::string randomSuffix() {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789";
  std::random_device entropy;
  std::string suffix;
  for (int i = 0; i < 6; ++i) suffix += kAlphabet[entropy() % (sizeof kAlphabet - 1)];
  return suffix;
}

std::filesystem::path uniqueName(const std::filesystem::path& finalPath, const char* tag) {
  std::filesystem::path name = finalPath;
  name += std::string(".") + tag + "-" + randomSuffix();
  return name;
}

std::mutex& publishedMutex() {
  static std::mutex m;
  return m;
}

std::vector<std::filesystem::path>& published() {
  static std::vector<std::filesystem::path> files;
  return files;
}

}  // namespace

TemporaryFile::TemporaryFile(const std::filesystem::path& finalPath) {
  // O_EXCL: never an existing name, a symbolic link included (O_NOFOLLOW says so twice).
  for (int attempt = 0; fd_ < 0; ++attempt) {
    path_ = uniqueName(finalPath, "partial");
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0600);
    if (fd_ < 0 && (errno != EEXIST || attempt == 100))
      throw std::system_error(errno, std::generic_category(),
                              "cannot create a file beside '" + finalPath.string() + "'");
  }
  struct stat st;
  ::fstat(fd_, &st);
  device_ = st.st_dev;
  inode_ = st.st_ino;
  cleanupSlot_ = registerForSignalCleanup(path_.c_str(), device_, inode_);
}

TemporaryFile::~TemporaryFile() {
  if (!released_) {
    unregisterForSignalCleanup(cleanupSlot_);
    if (stillNamed()) ::unlink(path_.c_str());
  }
  ::close(fd_);
}

std::string TemporaryFile::openingName() const {
  const std::string name = "/proc/self/fd/" + std::to_string(fd_);
  struct stat st;
  if (::stat(name.c_str(), &st) == 0 && st.st_dev == device_ && st.st_ino == inode_) return name;
  return path_.string();
}

bool TemporaryFile::stillNamed() const {
  struct stat st;
  return ::lstat(path_.c_str(), &st) == 0 && st.st_dev == device_ && st.st_ino == inode_;
}

bool TemporaryFile::isThisFile(int fd) const {
  struct stat st;
  return ::fstat(fd, &st) == 0 && st.st_dev == device_ && st.st_ino == inode_;
}

void TemporaryFile::write(const std::string& text) const {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd_, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0)
      throw std::system_error(errno, std::generic_category(), "cannot write " + path_.string());
    done += static_cast<std::size_t>(n);
  }
}

bool TemporaryFile::publish(const std::filesystem::path& finalPath, bool replace) {
  if (!stillNamed())
    throw std::filesystem::filesystem_error(
        "the temporary file was replaced by another one", path_, finalPath,
        std::make_error_code(std::errc::operation_not_permitted));
  ::fchmod(fd_, 0666 & ~kUmask);
  if (!publishFile(path_, finalPath, replace)) return false;
  release();
  std::lock_guard<std::mutex> lock(publishedMutex());
  published().push_back(finalPath);
  return true;
}

std::filesystem::path TemporaryFile::keep(const std::filesystem::path& finalPath) {
  ::fchmod(fd_, 0666 & ~kUmask);
  release();  // from here on never removed, whatever happens below
  for (int attempt = 0; attempt < 100; ++attempt) {
    const std::filesystem::path name = uniqueName(finalPath, "kept");
    if (stillNamed()) {
      try {
        if (publishFile(path_, name, false)) return name;
      } catch (const std::filesystem::filesystem_error&) {
        return path_;  // cannot be moved: kept where it is
      }
      continue;  // the name exists: another one
    }
    // Its name was taken away (renamed elsewhere): a new name for the file itself.
    const std::string from = "/proc/self/fd/" + std::to_string(fd_);
    if (::linkat(AT_FDCWD, from.c_str(), AT_FDCWD, name.c_str(), AT_SYMLINK_FOLLOW) == 0)
      return name;
    if (errno != EEXIST) return {};
  }
  return stillNamed() ? path_ : std::filesystem::path();
}

void TemporaryFile::release() {
  if (released_) return;
  unregisterForSignalCleanup(cleanupSlot_);
  released_ = true;
}

void publishOrKeep(TemporaryFile& file, const std::filesystem::path& finalPath, bool replace) {
  const std::string temporary = file.path().string(), target = finalPath.string();
  std::string reason;
  bool appeared = false;
  if (!file.stillNamed()) {
    reason = "'" + temporary + "' was replaced by another file while it was written";
  } else {
    try {
      if (file.publish(finalPath, replace)) return;
      appeared = true;
    } catch (const std::filesystem::filesystem_error& e) {
      reason = "cannot rename '" + temporary + "' to '" + target + "' (" + e.code().message() + ")";
    }
  }
  const std::filesystem::path kept = file.keep(finalPath);
  const std::string where = kept.empty()
                                ? "the finished result could not be kept (its name was taken away)"
                                : "the finished result is kept in '" + kept.string() + "'";
  if (appeared)
    throw OutputAppeared("'" + target +
                             "' appeared while this run was writing and is left as it is "
                             "(no --overwrite): " +
                             where,
                         kept);
  throw OutputKept(reason + ": " + where, kept);
}

std::vector<std::filesystem::path> publishedFiles() {
  std::lock_guard<std::mutex> lock(publishedMutex());
  return published();
}

}  // namespace gpcddp::io
