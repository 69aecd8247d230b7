#pragma once
// How a fuzz input becomes a command line (shared by fuzz_command_line and the regression
// replay): argv[0] = program, then the bytes split into arguments at NUL and newline.
#include <cstddef>
#include <string>
#include <vector>

namespace gpcddp::fuzz {

inline std::vector<std::string> commandLineFromBytes(const char* data, std::size_t size,
                                                     const std::string& program) {
  std::vector<std::string> args{program};
  std::string current;
  for (std::size_t i = 0; i < size; ++i) {
    if (data[i] == '\0' || data[i] == '\n') {
      args.push_back(current);
      current.clear();
    } else {
      current.push_back(data[i]);
    }
  }
  if (!current.empty()) args.push_back(current);
  return args;
}

}  // namespace gpcddp::fuzz
