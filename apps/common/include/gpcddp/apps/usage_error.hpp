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
/// The output files were published complete, but standard output could not be written (a full
/// disk, /dev/full): the summary is lost, the results are not.
inline constexpr int kStdoutFailedExitCode = 3;

/// The text with every byte that is not valid UTF-8, and every control character (C0, DEL, C1,
/// tab), written as \xNN, and the characters that reorder or break a terminal's line (the
/// bidirectional marks, embeddings, overrides and isolates U+061C, U+200E, U+200F,
/// U+202A..U+202E, U+2066..U+2069, and U+2028, U+2029) as \uNNNN: what the programs print of
/// user input (file names, values).
std::string printable(const std::string& text);

/// At most `limit` bytes of a text the user gave, cut at a character boundary and followed by
/// "... (<size> bytes)" when cut: a value echoed in a message (a 1 MB name is not printed whole).
std::string excerpt(const std::string& text, std::size_t limit = 64);
/// The text in single quotes, cut as excerpt() does at 64 bytes: "'abc...' (1048576 bytes)".
std::string inQuotes(const std::string& text);

/// Its message is printable() of the one it is given (a NUL in a JSON key cannot cut it short).
class UsageError : public std::runtime_error {
 public:
  explicit UsageError(const std::string& message) : std::runtime_error(printable(message)) {}
};

/// Throws UsageError unless the output path's directory exists and is writable, and the path is
/// not itself a directory. `option` names the flag (e.g. "--out").
void requireWritableOutput(const std::string& option, const std::filesystem::path& path);

/// Throws UsageError when the output `path` (of `option`) is the file the program reads as
/// `inputOption` (the same file under any name: a link, another path): with --overwrite it
/// would replace the scenario with its own result.
void requireNotInput(const std::string& option, const std::filesystem::path& path,
                     const std::string& inputOption, const std::filesystem::path& input);

/// A CLI11 check for integer options: "" when text is a plain decimal integer (optional '-')
/// within the 64-bit range, else the reason (hexadecimal, binary, octal prefixes, spaces, empty
/// text, values beyond int64 are refused: CLI11 alone would clamp them).
std::string decimalIntegerCheck(const std::string& text);
/// The same, and within [lo, hi] (the reason names the range).
std::function<std::string(const std::string&)> integerInRange(long long lo, long long hi);

/// Whether anything, a dangling symbolic link included, is at the path.
bool pathExists(const std::filesystem::path& path);

/// Installs the start-up signal handling (installStartupSignals) and runs body(); a UsageError
/// (or an output name that appeared meanwhile, io::OutputAppeared) prints
/// "<program>: error: <message>" to stderr and returns kUsageExitCode; any other exception
/// prints the message and returns 1. Standard output that cannot be written: 1, or
/// kStdoutFailedExitCode where the program had published its output files (named).
int runGuarded(const std::string& program, const std::function<int()>& body);

/// Parses the command line; false when --help was asked for (the help is printed, exit 0).
/// A parse error throws UsageError with CLI11's message (it names the option).
bool parseCommandLine(CLI::App& app, int argc, const char* const* argv);

}  // namespace gpcddp::apps
