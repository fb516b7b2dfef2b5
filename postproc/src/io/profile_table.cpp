#include "io/profile_table.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>

#include "io/errors.hpp"

namespace chutepost {
namespace {

std::vector<std::string> split_csv(const std::string &line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const auto comma = line.find(',', start);
    out.push_back(line.substr(start, comma - start));
    if (comma == std::string::npos) {
      return out;
    }
    start = comma + 1;
  }
}

double parse(const std::string &field, const std::string &path, std::size_t line) {
  if (field == "nan" || field == "-nan") {
    return std::numeric_limits<double>::quiet_NaN();
  }
  double v = 0;
  const auto res = std::from_chars(field.data(), field.data() + field.size(), v);
  if (res.ec != std::errc() || res.ptr != field.data() + field.size()) {
    throw InputError(path, line, false, "a number", "'" + field + "'");
  }
  return v;
}

} // namespace

ProfileTable::ProfileTable(const std::string &path) : path_(path) {
  std::ifstream in(path);
  if (!in) {
    throw IoError(path + ": cannot open");
  }
  std::string line;
  if (!std::getline(in, line)) {
    throw InputError(path, "empty file: expected a profiles CSV header");
  }
  const auto names = split_csv(line);
  names_ = names;
  for (std::size_t k = 0; k < names.size(); ++k) {
    index_[names[k]] = k;
  }
  for (const char *required : {"phase_bin", "z_lo", "z_hi", "phi", "s_zz"}) {
    if (!index_.count(required)) {
      throw InputError(path, 1, false, std::string("a profiles CSV with column '") + required + "'",
                       "a header without it");
    }
  }
  std::size_t lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) {
      continue;
    }
    const auto fields = split_csv(line);
    if (fields.size() != names.size()) {
      throw InputError(path, lineno, false, std::to_string(names.size()) + " fields",
                       std::to_string(fields.size()));
    }
    std::vector<double> row;
    row.reserve(fields.size());
    for (const auto &f : fields) {
      row.push_back(parse(f, path, lineno));
    }
    rows_.push_back(std::move(row));
  }
  if (rows_.empty()) {
    throw InputError(path, "no rows");
  }
  const std::size_t pcol = index_.at("phase_bin");
  nphase_ = static_cast<int>(rows_.back()[pcol]) + 1;
  if (rows_.size() % static_cast<std::size_t>(nphase_) != 0) {
    throw InputError(path, "rows are not a whole number of phases x bins");
  }
  nbins_ = rows_.size() / static_cast<std::size_t>(nphase_);
  dz_ = rows_[0][index_.at("z_hi")] - rows_[0][index_.at("z_lo")];
}

double ProfileTable::at(const std::string &name, int phase, std::size_t bin) const {
  const auto it = index_.find(name);
  if (it == index_.end()) {
    throw UsageError(path_ + ": no column '" + name + "'");
  }
  return rows_.at(static_cast<std::size_t>(phase) * nbins_ + bin)[it->second];
}

} // namespace chutepost
