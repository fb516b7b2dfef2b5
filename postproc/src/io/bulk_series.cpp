#include "io/bulk_series.hpp"

#include <charconv>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <vector>

#include "io/errors.hpp"
#include "out/atomic_file.hpp"

namespace chutepost {
namespace {

const std::string kTitle = "# chutepost steady bulk series; settings: ";
const std::string kHeader = "step,time,u_surface,u_mean,bvf,ke";

std::vector<std::string> fields_of(const std::string &line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string field;
  while (std::getline(ss, field, ',')) {
    out.push_back(field);
  }
  return out;
}

template <class T>
T parse(const std::string &field, const std::string &path, std::size_t line, const char *what) {
  T v{};
  const auto res = std::from_chars(field.data(), field.data() + field.size(), v);
  if (res.ec != std::errc() || res.ptr != field.data() + field.size()) {
    throw InputError(path, line, false, what, "'" + field + "'");
  }
  return v;
}

} // namespace

BulkSeries read_bulk_series(const std::string &path, const std::string &settings) {
  BulkSeries out;
  if (!std::filesystem::exists(path)) {
    return out;
  }
  std::ifstream in(path);
  if (!in) {
    throw IoError(path + ": cannot open");
  }
  std::string line;
  if (!std::getline(in, line) || line.rfind(kTitle, 0) != 0) {
    throw InputError(path, 1, false, "'" + kTitle + "...'", "'" + line + "'");
  }
  if (line.substr(kTitle.size()) != settings) {
    throw InputError(path, 1, false, "the settings of this run, '" + settings + "'",
                     "'" + line.substr(kTitle.size()) +
                         "' (written for other settings: delete the file to start the "
                         "series from the dumps alone)");
  }
  if (!std::getline(in, line) || line != kHeader) {
    throw InputError(path, 2, false, "the header '" + kHeader + "'", "'" + line + "'");
  }
  std::int64_t previous = std::numeric_limits<std::int64_t>::min();
  for (std::size_t lineno = 3; std::getline(in, line); ++lineno) {
    const auto f = fields_of(line);
    if (f.size() != 6) {
      throw InputError(path, lineno, false, "6 fields", std::to_string(f.size()));
    }
    const auto step = parse<std::int64_t>(f[0], path, lineno, "a whole step");
    if (step <= previous) {
      throw InputError(path, lineno, false, "a step above the previous row's",
                       std::to_string(step));
    }
    previous = step;
    BulkRecord r;
    double *values[5] = {&r.time, &r.u_surface, &r.u_mean, &r.bvf, &r.ke};
    for (std::size_t k = 0; k < 5; ++k) {
      *values[k] = parse<double>(f[k + 1], path, lineno, "a number");
    }
    out.emplace(step, r);
  }
  return out;
}

void write_bulk_series(const std::string &path, const std::string &settings,
                       const BulkSeries &series) {
  AtomicFile f(path);
  auto &os = f.stream();
  os << kTitle << settings << '\n' << kHeader << '\n' << std::setprecision(17);
  for (const auto &[step, r] : series) {
    os << step << ',' << r.time << ',' << r.u_surface << ',' << r.u_mean << ',' << r.bvf << ','
       << r.ke << '\n';
  }
  f.commit();
}

} // namespace chutepost
