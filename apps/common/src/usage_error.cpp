#include "gpcddp/apps/usage_error.hpp"

#include <unistd.h>

#include <iostream>

namespace gpcddp::apps {

void requireWritableOutput(const std::string& option, const std::filesystem::path& path) {
  if (path.empty()) throw UsageError(option + " is empty: give an output file name");
  std::error_code error;
  if (std::filesystem::is_directory(path, error))
    throw UsageError(option + " '" + path.string() + "' is a directory: give a file name");
  std::filesystem::path dir = path.parent_path();
  if (dir.empty()) dir = ".";
  if (!std::filesystem::is_directory(dir, error))
    throw UsageError(option + " '" + path.string() + "': directory '" + dir.string() +
                     "' does not exist");
  if (::access(dir.c_str(), W_OK) != 0)
    throw UsageError(option + " '" + path.string() + "': directory '" + dir.string() +
                     "' is not writable");
}

int runGuarded(const std::string& program, int (*body)(int, char**), int argc, char** argv) {
  try {
    return body(argc, argv);
  } catch (const UsageError& e) {
    std::cerr << program << ": error: " << e.what() << "\n";
    return kUsageExitCode;
  } catch (const std::exception& e) {
    std::cerr << program << ": failed: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace gpcddp::apps
