// Errors of chutepost. Bad input is reported with the file, the line (or byte offset
// for binary files), what was expected and what was found; never a crash or a number.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace chutepost {

// Exit codes: distinct for usage errors and bad data.
enum ExitCode : int { kOk = 0, kUsage = 2, kBadData = 3, kIoError = 4 };

// Bad content of an input file.
class InputError : public std::runtime_error {
public:
  InputError(const std::string &file, std::uint64_t where, bool byte_offset,
             const std::string &expected, const std::string &found)
      : std::runtime_error(file + (byte_offset ? ": byte " : ":") + std::to_string(where) +
                           ": expected " + expected + ", found " + found) {}
  InputError(const std::string &file, const std::string &message)
      : std::runtime_error(file + ": " + message) {}
};

// The last frame of a file ends early (a run still writing): callers may skip it.
class TruncatedFrame : public InputError {
public:
  using InputError::InputError;
};

// A file cannot be opened, read or written.
class IoError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

// Wrong or inconsistent options.
class UsageError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

} // namespace chutepost
