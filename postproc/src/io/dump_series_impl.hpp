// Template part of dump_series.hpp.
#pragma once

#include "io/errors.hpp"

namespace chutepost {

template <class Frame, class Reader> bool FrameSeries<Frame, Reader>::next(Frame &f) {
  for (;;) {
    if (!reader_) {
      if (index_ >= files_.size()) {
        return false;
      }
      reader_ = open_(files_[index_]);
    }
    bool got = false;
    try {
      got = reader_->next(f);
    } catch (const TruncatedFrame &e) {
      if (index_ + 1 != files_.size()) {
        throw; // only the newest file may still be being written
      }
      warnings_.push_back(std::string("skipped a truncated last frame (a run still writing?): ") +
                          e.what());
      bytes_done_ += reader_->source().file_bytes();
      reader_.reset();
      index_ = files_.size();
      return false;
    }
    if (got) {
      if (any_ && f.header.step <= last_step_) {
        throw InputError(
            f.header.file, f.header.line, false, "a timestep after " + std::to_string(last_step_),
            "timestep " + std::to_string(f.header.step) + " (duplicate or out-of-order frames)");
      }
      any_ = true;
      last_step_ = f.header.step;
      return true;
    }
    if (reader_->source().offset() == 0) {
      throw InputError(files_[index_], "empty file: expected at least one frame");
    }
    bytes_done_ += reader_->source().file_bytes();
    reader_.reset();
    ++index_;
  }
}

} // namespace chutepost
