// A profiles CSV written by `chutepost profiles`, read back for the analyses that
// build on it (momentum balance, flow curves, figures).
#pragma once

#include <string>
#include <unordered_map>
#include <vector>

namespace chutepost {

class ProfileTable {
public:
  // Throws InputError naming file and line for a malformed file.
  explicit ProfileTable(const std::string &path);

  int nphase() const { return nphase_; }
  std::size_t nbins() const { return nbins_; }
  double dz() const { return dz_; }
  // Value of column `name` at (phase bin, depth bin); throws UsageError for an unknown
  // column.
  double at(const std::string &name, int phase, std::size_t bin) const;
  bool has(const std::string &name) const { return index_.count(name) > 0; }
  const std::vector<std::string> &columns() const { return names_; }
  const std::string &path() const { return path_; }

private:
  std::string path_;
  std::unordered_map<std::string, std::size_t> index_;
  std::vector<std::string> names_;
  std::vector<std::vector<double>> rows_; // phase-major, bins in order
  int nphase_ = 0;
  std::size_t nbins_ = 0;
  double dz_ = 1.0;
};

} // namespace chutepost
