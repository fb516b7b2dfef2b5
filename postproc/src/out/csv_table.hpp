// A CSV table written by its column names: the header is written from the names, and
// every row must give one cell per column. A row of the wrong length is a programming
// error caught at once (std::logic_error naming the table), not a shifted column in a
// user's file. Cells are written with the stream's own formatting.
#pragma once

#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace chutepost {

class CsvTable {
public:
  CsvTable(std::ostream &os, std::vector<std::string> columns, std::string name);

  template <class T> CsvTable &operator<<(const T &cell) {
    if (cells_ > 0) {
      os_ << ',';
    }
    os_ << cell;
    ++cells_;
    return *this;
  }
  void end_row(); // throws std::logic_error unless the row had one cell per column

  // names followed by the given suffixes: {"ux"}, {"", "_se"} -> ux, ux_se
  static std::vector<std::string> expand(const std::vector<std::string> &names,
                                         const std::vector<std::string> &suffixes);
  // the columns of a followed by those of b
  static std::vector<std::string> concat(std::vector<std::string> a,
                                         const std::vector<std::string> &b);

private:
  std::ostream &os_;
  std::vector<std::string> columns_;
  std::string name_;
  std::size_t cells_ = 0;
};

// The suffixes of a value with its standard error, and with its blocking analysis.
inline const std::vector<std::string> kWithSe{"", "_se"};
inline const std::vector<std::string> kWithBlocking{"", "_se", "_blk", "_nblk", "_plateau"};

} // namespace chutepost
