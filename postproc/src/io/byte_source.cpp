#include "io/byte_source.hpp"

#include <algorithm>
#include <cstring>
#include <fcntl.h>
#include <unistd.h>

#include "io/errors.hpp"

namespace chutepost {
namespace {

bool is_gzip(int fd) {
  unsigned char magic[2] = {0, 0};
  const bool gz = pread(fd, magic, 2, 0) == 2 && magic[0] == 0x1f && magic[1] == 0x8b;
  return gz;
}

} // namespace

ByteSource::ByteSource(std::string path, std::size_t buffer_bytes) : path_(std::move(path)) {
  const int fd = open(path_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    throw IoError(path_ + ": cannot open: " + std::strerror(errno));
  }
  const off_t size = lseek(fd, 0, SEEK_END);
  file_bytes_ = size > 0 ? static_cast<std::uint64_t>(size) : 0;
  lseek(fd, 0, SEEK_SET);
  if (!is_gzip(fd)) {
    // plain: read(2) into a buffer no larger than the file (+1 for a last line
    // without '\n'); large binary reads go straight to their destination
    fd_ = fd;
    capacity_ = std::max<std::size_t>(std::min<std::uint64_t>(buffer_bytes, file_bytes_ + 1), 4096);
    buffer_.reset(new char[capacity_]);
    data_ = buffer_.get();
    return;
  }
  lseek(fd, 0, SEEK_SET);
  gz_ = gzdopen(fd, "rb"); // owns fd from here
  if (gz_ == nullptr) {
    close(fd);
    throw IoError(path_ + ": cannot open as gzip");
  }
  gzbuffer(gz_, 1 << 20);
  capacity_ = std::max<std::size_t>(buffer_bytes, 1 << 16);
  buffer_.reset(new char[capacity_]);
  data_ = buffer_.get();
}

ByteSource::~ByteSource() {
  if (fd_ >= 0) {
    close(fd_);
  }
  if (gz_ != nullptr) {
    gzclose(gz_);
  }
}

bool ByteSource::refill() {
  if (eof_) {
    return false;
  }
  // keep the unread tail, grow when it fills the buffer
  if (pos_ > 0) {
    std::memmove(buffer_.get(), buffer_.get() + pos_, end_ - pos_);
    consumed_ += pos_;
    end_ -= pos_;
    pos_ = 0;
  }
  if (end_ == capacity_) {
    std::unique_ptr<char[]> wider(new char[2 * capacity_]);
    std::memcpy(wider.get(), buffer_.get(), end_);
    buffer_ = std::move(wider);
    capacity_ *= 2;
  }
  data_ = buffer_.get();
  const long got = read_into(buffer_.get() + end_, capacity_ - end_);
  if (got == 0) {
    eof_ = true;
    return false;
  }
  end_ += static_cast<std::size_t>(got);
  return true;
}

long ByteSource::read_into(char *out, std::size_t n) {
  if (gz_ == nullptr) {
    for (;;) {
      const ssize_t got = ::read(fd_, out, n);
      if (got >= 0) {
        return got;
      }
      if (errno != EINTR) {
        throw IoError(path_ + ": read error at byte " + std::to_string(offset()) + ": " +
                      std::strerror(errno));
      }
    }
  }
  const int got = gzread(gz_, out, static_cast<unsigned>(std::min<std::size_t>(n, 1u << 30)));
  if (got < 0) {
    int code = 0;
    throw IoError(path_ + ": read error at byte " + std::to_string(offset()) + ": " +
                  gzerror(gz_, &code));
  }
  return got;
}

bool ByteSource::ensure(std::size_t n) {
  while (end_ - pos_ < n) {
    if (!refill()) {
      return false;
    }
  }
  return true;
}

bool ByteSource::next_line(std::string_view &line) {
  for (;;) {
    const char *start = data_ + pos_;
    const void *nl = pos_ < end_ ? std::memchr(start, '\n', end_ - pos_) : nullptr;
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
        line = std::string_view(data_ + pos_, end_ - pos_);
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
  std::size_t done = std::min(n, end_ - pos_);
  std::memcpy(dst, data_ + pos_, done);
  pos_ += done;
  while (done < n) {
    if (n - done >= capacity_ / 2 && !eof_) { // large: straight into the destination
      const long got = read_into(dst + done, n - done);
      if (got == 0) {
        eof_ = true;
        break;
      }
      consumed_ += static_cast<std::uint64_t>(got);
      done += static_cast<std::size_t>(got);
      continue;
    }
    if (!ensure(std::min(n - done, capacity_))) {
      if (end_ == pos_) {
        break;
      }
    }
    const std::size_t take = std::min(n - done, end_ - pos_);
    std::memcpy(dst + done, data_ + pos_, take);
    pos_ += take;
    done += take;
  }
  if (done == n) {
    return true;
  }
  if (done == 0) {
    return false;
  }
  throw TruncatedFrame(path_, offset(), true, std::to_string(n) + " bytes",
                       "end of file after " + std::to_string(done));
}

const char *ByteSource::view(std::size_t n) {
  if (!ensure(n)) {
    const std::size_t left = end_ - pos_;
    pos_ = end_;
    throw TruncatedFrame(path_, offset(), true, std::to_string(n) + " more bytes",
                         "end of file after " + std::to_string(left));
  }
  const char *p = data_ + pos_;
  pos_ += n;
  return p;
}

bool ByteSource::skip(std::uint64_t n) {
  if (n <= end_ - pos_) {
    pos_ += static_cast<std::size_t>(n);
    return true;
  }
  // drop the buffer and seek past the rest
  const std::uint64_t target = offset() + n;
  const std::uint64_t rest = n - (end_ - pos_);
  consumed_ += end_;
  pos_ = end_ = 0;
  eof_ = false;
  if (gz_ == nullptr) {
    const off_t at = lseek(fd_, static_cast<off_t>(rest), SEEK_CUR);
    consumed_ = target;
    return at >= 0 && static_cast<std::uint64_t>(at) <= file_bytes_;
  }
  const z_off_t at = gzseek(gz_, static_cast<z_off_t>(rest), SEEK_CUR);
  consumed_ = target;
  return at >= 0 && static_cast<std::uint64_t>(at) == target && !gzeof(gz_);
}

std::uint64_t ByteSource::most_bytes_left() const {
  if (gz_ == nullptr) {
    return file_bytes_ > offset() ? file_bytes_ - offset() : 0;
  }
  // zlib may hold input it has read but not yet inflated: bound by the whole file
  return (end_ - pos_) + 1032 * file_bytes_;
}

} // namespace chutepost
