#include "gpcddp/apps/usage_error.hpp"

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <system_error>

#include <CLI/CLI.hpp>
#include <iostream>
#include <vector>

#include "gpcddp/apps/stop_signals.hpp"
#include "gpcddp/io/h5_writer.hpp"
#include "gpcddp/io/temporary_file.hpp"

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
  // Creating a file is the only true test (root passes access(W_OK) on /proc and /sys, and a
  // read-only mount says so only then); it is the writer's temporary file, so that a name too
  // long for the file system is found here too.
  try {
    const io::TemporaryFile probe(path);
  } catch (const std::system_error& e) {
    throw UsageError(option + " '" + path.string() + "': no file can be created there (" +
                     e.code().message() + ")");
  }
}

namespace {

// The code point of a valid UTF-8 sequence of 2 or 3 bytes (0 for longer ones: none reorders).
unsigned decode(const unsigned char* s, std::size_t len) {
  if (len == 2) return ((s[0] & 0x1fu) << 6) | (s[1] & 0x3fu);
  if (len == 3) return ((s[0] & 0x0fu) << 12) | ((s[1] & 0x3fu) << 6) | (s[2] & 0x3fu);
  return 0;
}

// The bidirectional formatting characters (a U+202E in a message shows the rest reversed) and
// the line and paragraph separators.
bool reordersText(unsigned cp) {
  return cp == 0x061c || cp == 0x200e || cp == 0x200f || (cp >= 0x2028 && cp <= 0x202e) ||
         (cp >= 0x2066 && cp <= 0x2069);
}

// The first bytes of the text up to `limit`, not cutting a UTF-8 sequence.
std::string head(const std::string& text, std::size_t limit) {
  std::size_t cut = limit;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xc0) == 0x80) --cut;
  return text.substr(0, cut);
}

}  // namespace

std::string excerpt(const std::string& text, std::size_t limit) {
  if (text.size() <= limit) return text;
  return head(text, limit) + "... (" + std::to_string(text.size()) + " bytes)";
}

std::string inQuotes(const std::string& text) {
  constexpr std::size_t kLimit = 64;
  if (text.size() <= kLimit) return "'" + text + "'";
  return "'" + head(text, kLimit) + "...' (" + std::to_string(text.size()) + " bytes)";
}

void requireNotInput(const std::string& option, const std::filesystem::path& path,
                     const std::string& inputOption, const std::filesystem::path& input) {
  std::error_code error;
  if (std::filesystem::exists(path, error) && std::filesystem::exists(input, error) &&
      std::filesystem::equivalent(path, input, error))
    throw UsageError(option + " '" + path.string() + "' is the file " + inputOption + " '" +
                     input.string() + "' reads: give the output another name");
}

std::string printable(const std::string& text) {
  // Valid UTF-8 passes; any other byte, and control characters but tab, become \xNN.
  std::string out;
  const auto* s = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  auto hex = [&](unsigned char c) {
    static const char* digits = "0123456789abcdef";
    out += "\\x";
    out += digits[c >> 4];
    out += digits[c & 15];
  };
  for (std::size_t i = 0; i < n;) {
    const unsigned char c = s[i];
    std::size_t len = 0;
    if (c < 0x80)
      len = 1;
    else if (c >= 0xc2 && c <= 0xdf)
      len = 2;
    else if (c >= 0xe0 && c <= 0xef)
      len = 3;
    else if (c >= 0xf0 && c <= 0xf4)
      len = 4;
    bool valid = len > 0 && i + len <= n;
    for (std::size_t k = 1; valid && k < len; ++k) valid = (s[i + k] & 0xc0) == 0x80;
    if (valid && len == 3) {
      const unsigned cp = ((c & 0x0fu) << 12) | ((s[i + 1] & 0x3fu) << 6) | (s[i + 2] & 0x3fu);
      valid = cp >= 0x800 && (cp < 0xd800 || cp > 0xdfff);  // no overlong forms, no surrogates
    }
    if (valid && len == 4) {
      const unsigned cp = ((c & 0x07u) << 18) | ((s[i + 1] & 0x3fu) << 12) |
                          ((s[i + 2] & 0x3fu) << 6) | (s[i + 3] & 0x3fu);
      valid = cp >= 0x10000 && cp <= 0x10ffff;
    }
    const bool c1 = valid && len == 2 && c == 0xc2 && s[i + 1] < 0xa0;  // U+0080..U+009F
    if (!valid || c1 || (len == 1 && (c < 0x20 || c == 0x7f))) {
      hex(c);
      ++i;
      continue;
    }
    if (valid && len >= 2 && reordersText(decode(s + i, len))) {
      char code[16];
      std::snprintf(code, sizeof code, "\\u%04x", decode(s + i, len));
      out += code;
      i += len;
      continue;
    }
    out.append(text, i, len);
    i += len;
  }
  return out;
}

std::string decimalIntegerCheck(const std::string& text) {
  // CLI11 would also read 0x10, 0b1 and 0o7; a count or a seed is written in decimal.
  std::size_t i = text.size() > 0 && text[0] == '-' ? 1 : 0;
  if (i == text.size()) return "'" + printable(text) + "' is not a decimal integer";
  for (; i < text.size(); ++i)
    if (text[i] < '0' || text[i] > '9') return "'" + printable(text) + "' is not a decimal integer";
  long long value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size())
    return "'" + text + "' is beyond the 64-bit integer range";
  return "";
}

std::function<std::string(const std::string&)> integerInRange(long long lo, long long hi) {
  return [lo, hi](const std::string& text) -> std::string {
    const std::string reason = decimalIntegerCheck(text);
    if (!reason.empty()) return reason;
    long long value = 0;
    std::from_chars(text.data(), text.data() + text.size(), value);
    if (value < lo || value > hi)
      return text + " is out of range: allowed [" + std::to_string(lo) + ", " + std::to_string(hi) +
             "]";
    return "";
  };
}

bool pathExists(const std::filesystem::path& path) {
  std::error_code error;
  return std::filesystem::exists(std::filesystem::symlink_status(path, error));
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

namespace {

// "" when everything printed reached standard output; else why not.
std::string standardOutputFailure() {
  errno = 0;
  const bool flushed = static_cast<bool>(std::cout.flush()) && std::fflush(stdout) == 0;
  const int error = errno;
  if (flushed && !std::ferror(stdout)) return "";
  return error != 0 ? std::strerror(error) : "an earlier write failed";
}

// "the output file 'a' is complete", or the files (published in this process) listed.
std::string completeFiles(const std::vector<std::filesystem::path>& files) {
  if (files.size() == 1)
    return "the output file '" + printable(files[0].string()) + "' is complete";
  std::string list;
  for (const auto& f : files) list += (list.empty() ? "'" : ", '") + printable(f.string()) + "'";
  return "the output files are complete: " + list;
}

// A result that cannot be reported (stdout on a full disk) is a failure; one whose file was
// published before says so, with its own status.
int afterBody(const std::string& program, int status) {
  const std::string failure = standardOutputFailure();
  if (failure.empty() || status != 0) return status;
  const std::vector<std::filesystem::path> files = io::publishedFiles();
  if (files.empty()) {
    std::cerr << program << ": failed: cannot write to standard output (" << failure << ")\n";
    return 1;
  }
  std::cerr << program << ": error: cannot write to standard output (" << failure << "); "
            << completeFiles(files) << "\n";
  return kStdoutFailedExitCode;
}

int guardedBody(const std::string& program, const std::function<int()>& body) {
  try {
    return afterBody(program, body());
  } catch (const UsageError& e) {
    std::cerr << program << ": error: " << printable(e.what()) << "\n";
    return kUsageExitCode;
  } catch (const io::OutputAppeared& e) {
    // Another run wrote the output name meanwhile: as if it had existed at the start.
    std::cerr << program << ": error: " << printable(e.what()) << "\n";
    return kUsageExitCode;
  } catch (const std::exception& e) {
    std::cerr << program << ": failed: " << printable(e.what()) << "\n";
    return 1;
  }
}

}  // namespace

int runGuarded(const std::string& program, const std::function<int()>& body) {
  installStartupSignals(program);
  const int status = guardedBody(program, body);
  if (io::hdf5CloseFailed()) {
    // HDF5 would crash closing the failed file at exit: end here, output flushed.
    std::cout.flush();
    std::cerr.flush();
    std::_Exit(status);
  }
  return status;
}

}  // namespace gpcddp::apps
