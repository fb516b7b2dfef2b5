#include "out/csv_table.hpp"

namespace chutepost {

CsvTable::CsvTable(std::ostream &os, std::vector<std::string> columns, std::string name)
    : os_(os), columns_(std::move(columns)), name_(std::move(name)) {
  for (std::size_t k = 0; k < columns_.size(); ++k) {
    os_ << (k > 0 ? "," : "") << columns_[k];
  }
  os_ << '\n';
}

void CsvTable::end_row() {
  if (cells_ != columns_.size()) {
    throw std::logic_error(name_ + ": a row of " + std::to_string(cells_) + " cells, expected " +
                           std::to_string(columns_.size()) + " (one per column)");
  }
  os_ << '\n';
  cells_ = 0;
}

std::vector<std::string> CsvTable::expand(const std::vector<std::string> &names,
                                          const std::vector<std::string> &suffixes) {
  std::vector<std::string> out;
  for (const auto &n : names) {
    for (const auto &s : suffixes) {
      out.push_back(n + s);
    }
  }
  return out;
}

std::vector<std::string> CsvTable::concat(std::vector<std::string> a,
                                          const std::vector<std::string> &b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

} // namespace chutepost
