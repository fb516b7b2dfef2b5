#include "synthetic.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include <zlib.h>

namespace test {

TempDir::TempDir() {
  static int counter = 0;
  path = fs::temp_directory_path() /
         ("chutepost-test-" + std::to_string(getpid()) + "-" + std::to_string(counter++));
  fs::create_directories(path);
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path, ec);
}

chutepost::AtomFrame random_frame(std::int64_t step, std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  chutepost::AtomFrame f;
  f.header.step = step;
  f.header.box.lo = {0, 0, -3};
  f.header.box.hi = {6, 4, 40};
  f.header.box.periodic = {true, true, false};
  const std::size_t nbase = 6;
  for (std::size_t i = 0; i < n + nbase; ++i) {
    const bool base = i < nbase;
    f.id.push_back(static_cast<std::int64_t>(i + 1));
    f.type.push_back(base ? 1 : 2);
    f.x.push_back(6 * u(rng));
    f.y.push_back(4 * u(rng));
    f.z.push_back(base ? 3.5 : 4.5 + 10 * u(rng));
    f.vx.push_back(base ? 0 : u(rng) - 0.2);
    f.vy.push_back(base ? 0 : 0.1 * (u(rng) - 0.5));
    f.vz.push_back(base ? 0 : 0.1 * (u(rng) - 0.5));
    f.fx.push_back(base ? 0 : u(rng) - 0.5);
    f.fy.push_back(base ? 0 : u(rng) - 0.5);
    f.fz.push_back(base ? 0 : u(rng) - 0.5);
    f.radius.push_back(0.5);
    f.mass.push_back(1.0);
  }
  f.has_velocity = f.has_force = true;
  return f;
}

std::vector<std::string> default_columns() {
  return TextOptions{}.columns;
}

namespace {
double value(const chutepost::AtomFrame &f, std::size_t i, const std::string &c) {
  if (c == "id")
    return static_cast<double>(f.id[i]);
  if (c == "type")
    return f.type[i];
  if (c == "x")
    return f.x[i];
  if (c == "y")
    return f.y[i];
  if (c == "z")
    return f.z[i];
  if (c == "vx")
    return f.vx[i];
  if (c == "vy")
    return f.vy[i];
  if (c == "vz")
    return f.vz[i];
  if (c == "fx")
    return f.fx[i];
  if (c == "fy")
    return f.fy[i];
  if (c == "fz")
    return f.fz[i];
  if (c == "radius")
    return f.radius[i];
  if (c == "diameter")
    return 2 * f.radius[i];
  if (c == "mass")
    return f.mass[i];
  return 0.0;
}
} // namespace

std::string text_frame(const chutepost::AtomFrame &f, const TextOptions &opt) {
  std::ostringstream o;
  o.precision(17);
  if (opt.extra_items) {
    o << "ITEM: UNITS\nlj\nITEM: TIME\n" << 1e-4 * static_cast<double>(f.header.step) << "\n";
  }
  o << "ITEM: TIMESTEP\n" << f.header.step << "\n";
  if (opt.extra_items) {
    o << "ITEM: LABEL\nsynthetic frame\n";
  }
  o << "ITEM: NUMBER OF ATOMS\n" << f.size() << "\nITEM: BOX BOUNDS pp pp fm\n";
  for (int d = 0; d < 3; ++d) {
    o << f.header.box.lo[d] << ' ' << f.header.box.hi[d] << '\n';
  }
  o << "ITEM: ATOMS";
  for (const auto &c : opt.columns) {
    o << ' ' << c;
  }
  o << " \n";
  for (std::size_t i = 0; i < f.size(); ++i) {
    for (std::size_t k = 0; k < opt.columns.size(); ++k) {
      o << (k ? " " : "") << value(f, i, opt.columns[k]);
    }
    o << " \n"; // LIGGGHTS ends every line with a blank
  }
  return o.str();
}

void write_file(const std::string &path, const std::string &content) {
  std::ofstream(path, std::ios::binary) << content;
}

void write_text(const std::string &path, const std::vector<chutepost::AtomFrame> &frames,
                const TextOptions &opt) {
  std::string all;
  for (const auto &f : frames) {
    all += text_frame(f, opt);
  }
  write_file(path, all);
}

void write_gz(const std::string &path, const std::string &content) {
  gzFile g = gzopen(path.c_str(), "wb");
  gzwrite(g, content.data(), static_cast<unsigned>(content.size()));
  gzclose(g);
}

void write_binary(const std::string &path, const std::vector<chutepost::AtomFrame> &frames) {
  std::ofstream o(path, std::ios::binary);
  auto put = [&](const auto &v) { o.write(reinterpret_cast<const char *>(&v), sizeof v); };
  const auto cols = default_columns();
  for (const auto &f : frames) {
    put(static_cast<std::int64_t>(f.header.step));
    put(static_cast<std::int64_t>(f.size()));
    put(std::int32_t{0});
    for (std::int32_t b : {0, 0, 0, 0, 1, 3}) {
      put(b);
    }
    for (int d = 0; d < 3; ++d) {
      put(f.header.box.lo[d]);
      put(f.header.box.hi[d]);
    }
    put(static_cast<std::int32_t>(cols.size()));
    // two chunks, as from two ranks
    const std::size_t half = f.size() / 2;
    put(std::int32_t{2});
    for (auto [a, b] : {std::pair{std::size_t{0}, half}, std::pair{half, f.size()}}) {
      put(static_cast<std::int32_t>((b - a) * cols.size()));
      for (std::size_t i = a; i < b; ++i) {
        for (const auto &c : cols) {
          put(value(f, i, c));
        }
      }
    }
  }
}

chutepost::AtomFrame column(std::int64_t step, const std::vector<double> &z) {
  chutepost::AtomFrame f;
  f.header.step = step;
  f.header.box.lo = {0, 0, -3};
  f.header.box.hi = {6, 4, 40};
  f.header.box.periodic = {true, true, false};
  for (std::size_t i = 0; i < z.size(); ++i) {
    f.id.push_back(static_cast<std::int64_t>(i + 1));
    f.type.push_back(2);
    f.x.push_back(0.5 + static_cast<double>(i % 5));
    f.y.push_back(1.0);
    f.z.push_back(z[i]);
    for (auto *v : {&f.vx, &f.vy, &f.vz, &f.fx, &f.fy, &f.fz}) {
      v->push_back(0.0);
    }
    f.radius.push_back(0.5);
    f.mass.push_back(1.0);
  }
  f.has_velocity = f.has_force = true;
  return f;
}

} // namespace test
