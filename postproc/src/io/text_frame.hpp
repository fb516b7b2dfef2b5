// The shared text header of LAMMPS/LIGGGHTS dumps (custom and local):
//   ITEM: TIMESTEP / NUMBER OF ATOMS|ENTRIES / BOX BOUNDS [xy xz yz] bx by bz /
//   ATOMS|ENTRIES col..., with optional items (TIME, UNITS, LABEL, ...) anywhere before
// the data, and fast field splitting for the data lines.
#pragma once

#include <charconv>
#include <cmath>
#include <string>
#include <string_view>

#include "io/byte_source.hpp"
#include "io/errors.hpp"
#include "io/frames.hpp"

namespace chutepost {

// Reads the header of the next frame. False at a clean end of file. data_item is
// "ATOMS" or "ENTRIES"; count_item "NUMBER OF ATOMS" or "NUMBER OF ENTRIES".
bool read_text_header(ByteSource &src, std::string_view data_item, std::string_view count_item,
                      FrameHeader &header);

// Quote a piece of input for an error message (shortened).
std::string quoted(std::string_view text);

// Splits a data line into fields: at most max_fields views; returns the count (which
// may exceed max_fields: the rest is counted, not stored).
inline std::size_t split_fields(std::string_view line, std::string_view *fields,
                                std::size_t max_fields) {
  std::size_t n = 0;
  const char *p = line.data();
  const char *end = p + line.size();
  while (p < end) {
    while (p < end && (*p == ' ' || *p == '\t' || *p == '\r')) {
      ++p;
    }
    if (p == end) {
      break;
    }
    const char *start = p;
    while (p < end && *p != ' ' && *p != '\t' && *p != '\r') {
      ++p;
    }
    if (n < max_fields) {
      fields[n] = std::string_view(start, static_cast<std::size_t>(p - start));
    }
    ++n;
  }
  return n;
}

// Parses a finite double or throws with file and line.
inline double parse_double(std::string_view field, const ByteSource &src, std::string_view what) {
  double value = 0.0;
  const char *begin = field.data();
  if (!field.empty() && field.front() == '+') {
    ++begin;
  }
  const auto res = std::from_chars(begin, field.data() + field.size(), value);
  if (res.ec != std::errc() || res.ptr != field.data() + field.size()) {
    if (res.ec == std::errc::result_out_of_range) {
      throw InputError(src.path(), src.line_number(), false, std::string(what) + " (finite number)",
                       quoted(field));
    }
    throw InputError(src.path(), src.line_number(), false, std::string(what) + " (number)",
                     quoted(field));
  }
  if (!std::isfinite(value)) {
    throw InputError(src.path(), src.line_number(), false, std::string(what) + " (finite number)",
                     quoted(field));
  }
  return value;
}

// Parses an integer (also written as a whole float, e.g. "12.0" or "1e3") or throws.
inline std::int64_t parse_integer(std::string_view field, const ByteSource &src,
                                  std::string_view what) {
  std::int64_t value = 0;
  const auto res = std::from_chars(field.data(), field.data() + field.size(), value);
  if (res.ec == std::errc() && res.ptr == field.data() + field.size()) {
    return value;
  }
  const double d = parse_double(field, src, what);
  if (d != std::floor(d) || std::fabs(d) > 9.0e15) {
    throw InputError(src.path(), src.line_number(), false, std::string(what) + " (integer)",
                     quoted(field));
  }
  return static_cast<std::int64_t>(d);
}

} // namespace chutepost
