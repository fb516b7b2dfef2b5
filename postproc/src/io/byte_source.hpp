// Reading of a plain or gzip-compressed file, as lines (text dumps) or raw bytes
// (binary dumps), through a buffer that grows when a line needs it. Plain files are
// read with read(2), gzip files through zlib.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include <zlib.h>

namespace chutepost {

class ByteSource {
public:
  explicit ByteSource(std::string path, std::size_t buffer_bytes = std::size_t(1) << 22);
  ~ByteSource();
  ByteSource(const ByteSource &) = delete;
  ByteSource &operator=(const ByteSource &) = delete;

  // Next line without its '\n' (a last line without '\n' counts). False at the end.
  bool next_line(std::string_view &line);
  // True when the line last returned had no '\n': the file ends inside it (a run
  // still writing; LAMMPS ends every line).
  bool unterminated() const { return unterminated_; }
  // Line number of the line last returned (1-based).
  std::uint64_t line_number() const { return line_number_; }
  // Exactly n bytes into out; false at a clean end (0 bytes left); throws
  // TruncatedFrame if fewer are left.
  bool read_bytes(void *out, std::size_t n);
  // The next n bytes in place (valid until the next call), consumed; throws
  // TruncatedFrame if fewer are left.
  const char *view(std::size_t n);
  // Skips n bytes; false if the file ends first.
  bool skip(std::uint64_t n);
  // Offset of the next unread byte (decompressed).
  std::uint64_t offset() const { return consumed_ + pos_; }
  bool at_end();
  const std::string &path() const { return path_; }
  // An upper bound of the (decompressed) bytes still to come: exact for plain files;
  // for .gz the whole compressed file times deflate's largest ratio (1032).
  std::uint64_t most_bytes_left() const;
  // Bytes of the file on disk (compressed size for .gz), for progress.
  std::uint64_t file_bytes() const { return file_bytes_; }

private:
  bool refill(); // read more after the unread tail; false at the end
  long read_into(char *out, std::size_t n);
  bool ensure(std::size_t n); // at least n unread bytes buffered, or false at the end

  std::string path_;
  std::uint64_t file_bytes_ = 0;
  const char *data_ = nullptr; // the buffer (uninitialised storage)
  int fd_ = -1;                // plain files
  gzFile gz_ = nullptr;        // gzip files
  std::unique_ptr<char[]> buffer_;
  std::size_t capacity_ = 0;
  std::size_t pos_ = 0, end_ = 0;
  std::uint64_t consumed_ = 0; // bytes dropped from the front of the buffer so far
  std::uint64_t line_number_ = 0;
  bool eof_ = false;
  bool unterminated_ = false;
};

} // namespace chutepost
