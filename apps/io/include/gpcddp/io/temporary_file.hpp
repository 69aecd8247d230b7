#pragma once
// An output file under construction: created beside its final name as
// "<final>.partial-XXXXXX" (six random letters and digits, O_CREAT | O_EXCL | O_NOFOLLOW, mode
// 0600), so that no name can be predicted and nothing planted under one (a symbolic link to
// another file) is ever opened or written through. Written through its descriptor (or
// openingName(), which opens this very file whatever happens to its name), then published under
// the final name in one rename, or kept under "<final>.kept-XXXXXX" when the final name cannot
// be taken; removed on destruction otherwise (and by a stop signal, io/signal_cleanup.hpp).

#include <sys/types.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace gpcddp::io {

/// A finished file that did not get its final name: kept under keptPath() (the message names
/// it), never deleted. keptPath() is empty only when someone else took away its name meanwhile.
class OutputKept : public std::runtime_error {
 public:
  OutputKept(const std::string& message, std::filesystem::path kept)
      : std::runtime_error(message), kept_(std::move(kept)) {}
  const std::filesystem::path& keptPath() const { return kept_; }

 private:
  std::filesystem::path kept_;
};

/// The final name appeared while the file was written (another run's) and was not to be
/// replaced: as if it had existed at the start.
class OutputAppeared : public OutputKept {
 public:
  using OutputKept::OutputKept;
};

class TemporaryFile {
 public:
  /// Throws std::system_error (its code the reason: EACCES, EROFS, ENAMETOOLONG, ...) when no
  /// file can be created beside finalPath.
  explicit TemporaryFile(const std::filesystem::path& finalPath);
  /// Removes the file unless it was published or kept.
  ~TemporaryFile();
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;

  const std::filesystem::path& path() const { return path_; }
  int descriptor() const { return fd_; }
  /// "/proc/self/fd/<n>": a name that opens this file even if path() was replaced meanwhile;
  /// path() where /proc is not mounted.
  std::string openingName() const;
  /// Whether path() still names this file, and whether the open file `fd` is this file.
  bool stillNamed() const;
  bool isThisFile(int fd) const;

  /// Writes all of text at the current offset; std::system_error on a failure (ENOSPC, EFBIG).
  void write(const std::string& text) const;

  /// Gives the file the usual permissions (0666 less the umask) and renames it to finalPath.
  /// replace false: never over an existing name (false then, the file left as it is). Throws
  /// std::filesystem::filesystem_error on another failure, also when path() no longer is this
  /// file (nothing is renamed then).
  bool publish(const std::filesystem::path& finalPath, bool replace);
  /// Moves the file to a new name "<final>.kept-XXXXXX" that replaces nothing and stops
  /// removing it: the new name, path() where it could not be moved, or empty where path() was
  /// taken away (and the file could not be linked back from its descriptor).
  std::filesystem::path keep(const std::filesystem::path& finalPath);

 private:
  void release();
  std::filesystem::path path_;
  int fd_ = -1;
  dev_t device_ = 0;
  ino_t inode_ = 0;
  int cleanupSlot_ = -1;
  bool released_ = false;
};

/// publish(), or keep() where the final name cannot be taken: then throws OutputAppeared (the
/// name appeared, replace false) or OutputKept (any other failure), each naming the kept file.
void publishOrKeep(TemporaryFile& file, const std::filesystem::path& finalPath, bool replace);

/// The files this process published (apps::runGuarded names them when stdout failed after).
std::vector<std::filesystem::path> publishedFiles();

}  // namespace gpcddp::io
