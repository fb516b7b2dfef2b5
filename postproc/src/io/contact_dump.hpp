// Contact dumps: `dump local` of LIGGGHTS' compute pair/gran/local (particle pairs) or
// compute wall/gran/local (particle-wall contacts). Their header only numbers the
// columns (c_ID[1] ...), so the layout comes from the compute's keyword list: the
// compute writes its groups in a fixed order whatever order the keywords are given in.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "io/byte_source.hpp"
#include "io/frames.hpp"

namespace chutepost {

// Column offsets of the groups (-1: not dumped).
struct ContactLayout {
  bool wall = false;
  int pos = -1, vel = -1, id = -1, force = -1, force_normal = -1, force_tangential = -1,
      torque = -1, contact_area = -1, delta = -1, contact_point = -1;
  std::size_t ncols = 0;
  std::string keywords; // as given, for messages
};

// The project's decks' layout (decks/lib/monitor.lig).
const std::vector<std::string> &default_pair_keywords();
const std::vector<std::string> &default_wall_keywords();

// Throws UsageError for an unknown keyword or a layout that cannot be read.
ContactLayout contact_layout(const std::vector<std::string> &keywords, bool wall);

class ContactDumpReader {
public:
  ContactDumpReader(const std::string &path, ContactLayout layout);
  // Next frame; false at the end. Throws InputError / TruncatedFrame.
  bool next(ContactFrame &f);
  const ByteSource &source() const { return src_; }

private:
  ByteSource src_;
  ContactLayout layout_;
};

} // namespace chutepost
