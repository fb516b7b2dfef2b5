// out/csv_table: the header is the column names, a row is its cells in order, and a row
// of the wrong length is refused with the table's name.
#include <gtest/gtest.h>

#include <sstream>

#include "out/csv_table.hpp"

using chutepost::CsvTable;

TEST(CsvTable, HeaderAndRowsByName) {
  std::ostringstream os;
  CsvTable t(os,
             CsvTable::concat({"phase_bin"}, CsvTable::expand({"ux", "phi"}, chutepost::kWithSe)),
             "test.csv");
  t << 0 << 1.5 << 0.25 << "x" << 2;
  t.end_row();
  EXPECT_EQ(os.str(), "phase_bin,ux,ux_se,phi,phi_se\n0,1.5,0.25,x,2\n");
}

TEST(CsvTable, WrongRowLengthIsRefused) {
  std::ostringstream os;
  CsvTable t(os, {"a", "b"}, "short.csv");
  t << 1.0;
  try {
    t.end_row();
    FAIL() << "a row of 1 cell in a 2-column table was accepted";
  } catch (const std::logic_error &e) {
    EXPECT_STREQ(e.what(), "short.csv: a row of 1 cells, expected 2 (one per column)");
  }
}
