// A series of dump files (one file with many frames, or one file per frame) read in
// timestep order, one frame at a time: memory holds one frame, never the series.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "io/atom_dump.hpp"
#include "io/contact_dump.hpp"

namespace chutepost {

// Expands glob patterns (*, ?) in the file part of each argument; plain paths pass.
// Throws UsageError when a pattern matches nothing.
std::vector<std::string> expand_inputs(const std::vector<std::string> &args);

// Orders files by the timestep of their first frame (not by name). Empty files and
// non-dumps are errors naming the file.
std::vector<std::string>
order_by_first_step(const std::vector<std::string> &files,
                    const std::function<std::int64_t(const std::string &)> &first_step);

std::int64_t first_atom_step(const std::string &path, const AtomReadOptions &opt);
std::int64_t first_contact_step(const std::string &path, const ContactLayout &layout);

// Frames of all files in order. A frame that ends early in the last file (a run still
// writing) ends the series with a warning; anywhere else it is an error. Steps must
// increase strictly across the series.
template <class Frame, class Reader> class FrameSeries {
public:
  using Open = std::function<std::unique_ptr<Reader>(const std::string &)>;
  FrameSeries(std::vector<std::string> files, Open open)
      : files_(std::move(files)), open_(std::move(open)) {}

  bool next(Frame &f);
  const std::vector<std::string> &warnings() const { return warnings_; }
  std::uint64_t bytes_done() const {
    return bytes_done_ + (reader_ ? reader_->source().offset() : 0);
  }
  std::size_t files_done() const { return index_; }
  std::size_t files() const { return files_.size(); }

private:
  std::vector<std::string> files_;
  Open open_;
  std::unique_ptr<Reader> reader_;
  std::size_t index_ = 0;
  std::uint64_t bytes_done_ = 0;
  std::int64_t last_step_ = 0;
  bool any_ = false;
  std::vector<std::string> warnings_;
};

// Contact readers share the interface of atom readers.
struct ContactReaderHandle {
  explicit ContactReaderHandle(std::unique_ptr<ContactDumpReader> r) : reader(std::move(r)) {}
  bool next(ContactFrame &f) { return reader->next(f); }
  const ByteSource &source() const { return reader->source(); }
  std::unique_ptr<ContactDumpReader> reader;
};

using AtomSeries = FrameSeries<AtomFrame, AtomDumpReader>;
using ContactSeries = FrameSeries<ContactFrame, ContactReaderHandle>;

AtomSeries atom_series(const std::vector<std::string> &files, const AtomReadOptions &opt);
ContactSeries contact_series(const std::vector<std::string> &files, const ContactLayout &layout);

} // namespace chutepost

#include "io/dump_series_impl.hpp"
