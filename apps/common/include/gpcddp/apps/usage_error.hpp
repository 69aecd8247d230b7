#pragma once
// Bad input to an application: reported as one line naming the field and its allowed range,
// exit status kUsageExitCode, and no output file.

#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>

namespace CLI {
class App;
}

namespace gpcddp::apps {

inline constexpr int kUsageExitCode = 2;

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Throws UsageError unless the output path's directory exists and is writable, and the path is
/// not itself a directory. `option` names the flag (e.g. "--out").
void requireWritableOutput(const std::string& option, const std::filesystem::path& path);

/// The text with every byte that is not valid UTF-8, and every control character but tab,
/// written as \xNN: what the programs print of user input (file names, values).
std::string printable(const std::string& text);

/// A CLI11 check for integer options: "" when text is a plain decimal integer (optional '-'),
/// else the reason (hexadecimal, binary, octal prefixes, spaces, empty text are refused).
std::string decimalIntegerCheck(const std::string& text);

/// Runs body(); a UsageError prints "<program>: error: <message>" to stderr and returns
/// kUsageExitCode; any other exception prints the message and returns 1.
int runGuarded(const std::string& program, const std::function<int()>& body);

/// Parses the command line; false when --help was asked for (the help is printed, exit 0).
/// A parse error throws UsageError with CLI11's message (it names the option).
bool parseCommandLine(CLI::App& app, int argc, const char* const* argv);

}  // namespace gpcddp::apps
