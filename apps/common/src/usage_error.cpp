#include "gpcddp/apps/usage_error.hpp"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <iostream>

#include "gpcddp/io/h5_writer.hpp"

namespace gpcddp::apps {

void requireWritableOutput(const std::string& option, const std::filesystem::path& path) {
  if (path.empty()) throw UsageError(option + " is empty: give an output file name");
  std::error_code error;
  if (std::filesystem::is_directory(path, error))
    throw UsageError(option + " '" + path.string() + "' is a directory: give a file name");
  std::filesystem::path dir = path.parent_path();
  if (dir.empty()) dir = ".";
  if (!std::filesystem::is_directory(dir, error))
    throw UsageError(
        option + " '" + path.string() + "': '" + dir.string() +
        (std::filesystem::exists(dir, error) ? "' is not a directory" : "' does not exist"));
  // Existing non-regular outputs (a FIFO, a device) are never replaced, even with --overwrite.
  if (std::filesystem::exists(path, error) && !std::filesystem::is_regular_file(path, error))
    throw UsageError(option + " '" + path.string() + "' exists and is not a regular file");
  if (::access(dir.c_str(), W_OK) != 0)
    throw UsageError(option + " '" + path.string() + "': directory '" + dir.string() +
                     "' is not writable");
}

bool parseCommandLine(CLI::App& app, int argc, const char* const* argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return false;
  } catch (const CLI::ParseError& e) {
    throw UsageError(e.what());
  }
  return true;
}

int runGuarded(const std::string& program, const std::function<int()>& body) {
  try {
    return body();
  } catch (const UsageError& e) {
    std::cerr << program << ": error: " << e.what() << "\n";
    return kUsageExitCode;
  } catch (const io::H5OutputExists& e) {
    // Another run wrote the output name meanwhile: as if it had existed at the start.
    std::cerr << program << ": error: " << e.what() << "\n";
    return kUsageExitCode;
  } catch (const std::exception& e) {
    std::cerr << program << ": failed: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace gpcddp::apps
