// A progress line on a terminal (files, frames, MB/s, time left); silent otherwise.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace chutepost {

class Progress {
public:
  Progress(std::string label, std::uint64_t total_bytes, std::size_t total_files);
  ~Progress();
  void update(std::uint64_t bytes_done, std::size_t files_done, std::uint64_t frames);
  void finish();

private:
  std::string label_;
  std::uint64_t total_bytes_;
  std::size_t total_files_;
  bool tty_;
  std::chrono::steady_clock::time_point start_, last_;
  bool shown_ = false;
};

} // namespace chutepost
