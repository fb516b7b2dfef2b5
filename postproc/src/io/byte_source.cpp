#include "io/byte_source.hpp"

#include <cstring>
#include <filesystem>

#include "io/errors.hpp"

namespace chutepost {

ByteSource::ByteSource(std::string path, std::size_t buffer_bytes)
    : path_(std::move(path)), buffer_(buffer_bytes) {
  std::error_code ec;
  file_bytes_ = std::filesystem::file_size(path_, ec);
  if (ec) {
    throw IoError(path_ + ": cannot open: " + ec.message());
  }
  file_ = gzopen(path_.c_str(), "rb");
  if (file_ == nullptr) {
    throw IoError(path_ + ": cannot open");
  }
  gzbuffer(file_, 1 << 20);
}

ByteSource::~ByteSource() {
  if (file_ != nullptr) {
    gzclose(file_);
  }
}

bool ByteSource::refill() {
  if (eof_) {
    return false;
  }
  // keep the unread tail, grow when a single line fills the buffer
  if (pos_ > 0) {
    std::memmove(buffer_.data(), buffer_.data() + pos_, end_ - pos_);
    consumed_ += pos_;
    end_ -= pos_;
    pos_ = 0;
  }
  if (end_ == buffer_.size()) {
    buffer_.resize(buffer_.size() * 2);
  }
  const int got =
      gzread(file_, buffer_.data() + end_, static_cast<unsigned>(buffer_.size() - end_));
  if (got < 0) {
    int code = 0;
    const char *msg = gzerror(file_, &code);
    throw IoError(path_ + ": read error at byte " + std::to_string(offset()) + ": " + msg);
  }
  if (got == 0) {
    eof_ = true;
    return false;
  }
  end_ += static_cast<std::size_t>(got);
  return true;
}

bool ByteSource::next_line(std::string_view &line) {
  for (;;) {
    const char *start = buffer_.data() + pos_;
    const void *nl = std::memchr(start, '\n', end_ - pos_);
    if (nl != nullptr) {
      const auto len = static_cast<std::size_t>(static_cast<const char *>(nl) - start);
      line = std::string_view(start, len);
      pos_ += len + 1;
      ++line_number_;
      unterminated_ = false;
      return true;
    }
    if (!refill()) {
      if (pos_ < end_) { // last line without '\n'
        line = std::string_view(buffer_.data() + pos_, end_ - pos_);
        pos_ = end_;
        ++line_number_;
        unterminated_ = true;
        return true;
      }
      return false;
    }
  }
}

bool ByteSource::at_end() {
  return pos_ == end_ && !refill();
}

bool ByteSource::read_bytes(void *out, std::size_t n) {
  auto *dst = static_cast<char *>(out);
  std::size_t done = 0;
  while (done < n) {
    if (pos_ == end_ && !refill()) {
      if (done == 0) {
        return false;
      }
      throw TruncatedFrame(path_, offset(), true, std::to_string(n) + " more bytes",
                           "end of file after " + std::to_string(done));
    }
    const std::size_t take = std::min(n - done, end_ - pos_);
    std::memcpy(dst + done, buffer_.data() + pos_, take);
    pos_ += take;
    done += take;
  }
  return true;
}

} // namespace chutepost
