// Synthetic frames and dump writers for the unit tests: text (any column order, optional
// extra header items), LIGGGHTS binary, gzip.
#pragma once

#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "io/frames.hpp"

namespace test {

namespace fs = std::filesystem;

// A fresh temporary directory, removed at destruction.
struct TempDir {
  fs::path path;
  TempDir();
  ~TempDir();
  std::string file(const std::string &name) const { return (path / name).string(); }
};

// n flow atoms (type 2) in a 6 x 4 box above a few base atoms (type 1), random
// positions and velocities; masses 1, radii 0.5.
chutepost::AtomFrame random_frame(std::int64_t step, std::size_t n, unsigned seed);

// Flow atoms (type 2, masses 1, radii 0.5, at rest) at the given heights in a 6 x 4 box,
// x spread over 5 columns.
chutepost::AtomFrame column(std::int64_t step, const std::vector<double> &z);

struct TextOptions {
  std::vector<std::string> columns{"id", "type", "x",  "y",  "z",      "vx",  "vy",
                                   "vz", "fx",   "fy", "fz", "radius", "mass"};
  bool extra_items = false; // ITEM: UNITS, ITEM: TIME, ITEM: LABEL before the frame
};

std::string text_frame(const chutepost::AtomFrame &f, const TextOptions &opt = {});
void write_text(const std::string &path, const std::vector<chutepost::AtomFrame> &frames,
                const TextOptions &opt = {});
void write_gz(const std::string &path, const std::string &content);
void write_file(const std::string &path, const std::string &content);
// Binary with the columns of TextOptions' default.
void write_binary(const std::string &path, const std::vector<chutepost::AtomFrame> &frames);
std::vector<std::string> default_columns();

} // namespace test
