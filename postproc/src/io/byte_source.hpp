// Buffered reading of a plain or gzip-compressed file (zlib reads plain files
// transparently), as lines (text dumps) or raw bytes (binary dumps).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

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
  // Exactly n bytes into out; false at a clean end (0 bytes left); throws if fewer.
  bool read_bytes(void *out, std::size_t n);
  // Offset of the next unread byte (decompressed).
  std::uint64_t offset() const { return consumed_ + pos_; }
  bool at_end();
  const std::string &path() const { return path_; }
  // Bytes of the file on disk (compressed size for .gz), for progress.
  std::uint64_t file_bytes() const { return file_bytes_; }

private:
  bool refill();

  std::string path_;
  gzFile file_ = nullptr;
  std::vector<char> buffer_;
  std::size_t pos_ = 0, end_ = 0;
  std::uint64_t consumed_ = 0; // bytes dropped from the front of the buffer so far
  std::uint64_t line_number_ = 0;
  std::uint64_t file_bytes_ = 0;
  bool eof_ = false;
  bool unterminated_ = false;
};

} // namespace chutepost
