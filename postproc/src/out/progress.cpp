#include "out/progress.hpp"

#include <cstdio>
#include <unistd.h>

namespace chutepost {

Progress::Progress(std::string label, std::uint64_t total_bytes, std::size_t total_files)
    : label_(std::move(label)), total_bytes_(total_bytes), total_files_(total_files),
      tty_(isatty(fileno(stderr)) != 0), start_(std::chrono::steady_clock::now()), last_(start_) {}

Progress::~Progress() {
  finish();
}

void Progress::update(std::uint64_t bytes_done, std::size_t files_done, std::uint64_t frames) {
  if (!tty_) {
    return;
  }
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::milliseconds(250)) {
    return;
  }
  last_ = now;
  const double secs = std::chrono::duration<double>(now - start_).count();
  const double rate = secs > 0 ? static_cast<double>(bytes_done) / secs : 0.0;
  const double left = rate > 0 && total_bytes_ > bytes_done
                          ? static_cast<double>(total_bytes_ - bytes_done) / rate
                          : 0.0;
  std::fprintf(
      stderr, "\r\033[K[%s] files %zu/%zu  frames %llu  %.0f MB/s  %.0f%%  left %.0fs",
      label_.c_str(), files_done, total_files_, static_cast<unsigned long long>(frames), rate / 1e6,
      total_bytes_ > 0 ? 100.0 * static_cast<double>(bytes_done) / static_cast<double>(total_bytes_)
                       : 0.0,
      left);
  std::fflush(stderr);
  shown_ = true;
}

void Progress::finish() {
  if (shown_) {
    std::fputc('\n', stderr);
    shown_ = false;
  }
}

} // namespace chutepost
