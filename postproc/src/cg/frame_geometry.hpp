// Geometry of a frame shared by the analyses: minimum-image differences across the
// periodic directions, and the index of each atom id in the frame.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "io/frames.hpp"

namespace chutepost {

using Vec3 = std::array<double, 3>;

// Minimum image of a - b across the periodic directions of the box.
inline Vec3 min_image(const Vec3 &a, const Vec3 &b, const Box &box) {
  Vec3 d{a[0] - b[0], a[1] - b[1], a[2] - b[2]};
  for (int k = 0; k < 3; ++k) {
    if (box.periodic[k]) {
      const double L = box.length(k);
      d[k] -= L * std::round(d[k] / L);
    }
  }
  return d;
}

// Index of each atom id in the frame: a dense table when ids are compact.
class IdIndex {
public:
  explicit IdIndex(const std::vector<std::int64_t> &ids) {
    const auto max_id = ids.empty() ? 0 : *std::max_element(ids.begin(), ids.end());
    const auto min_id = ids.empty() ? 0 : *std::min_element(ids.begin(), ids.end());
    dense_ = min_id >= 0 && max_id < static_cast<std::int64_t>(4 * ids.size() + 1024);
    if (dense_) {
      table_.assign(static_cast<std::size_t>(max_id) + 1, -1);
      for (std::size_t i = 0; i < ids.size(); ++i) {
        table_[static_cast<std::size_t>(ids[i])] = static_cast<long>(i);
      }
    } else {
      for (std::size_t i = 0; i < ids.size(); ++i) {
        map_[ids[i]] = static_cast<long>(i);
      }
    }
  }
  long find(std::int64_t id) const {
    if (dense_) {
      return id >= 0 && id < static_cast<std::int64_t>(table_.size())
                 ? table_[static_cast<std::size_t>(id)]
                 : -1;
    }
    const auto it = map_.find(id);
    return it == map_.end() ? -1 : it->second;
  }

private:
  bool dense_ = true;
  std::vector<long> table_;
  std::unordered_map<std::int64_t, long> map_;
};

} // namespace chutepost
