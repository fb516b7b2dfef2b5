#include "io/bulk_series.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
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

// Settings "k=v k=v ...": equal when the keys are and every value is, numbers to a relative
// 1e-12 (meta.json's dt and amplitude are what LIGGGHTS printed, rewritten after every
// chunk: another build may differ in the last digit).
bool same_settings(const std::string &a, const std::string &b) {
  std::istringstream sa(a), sb(b);
  std::string ta, tb;
  while (true) {
    const bool more_a = static_cast<bool>(sa >> ta), more_b = static_cast<bool>(sb >> tb);
    if (more_a != more_b) {
      return false;
    }
    if (!more_a) {
      return true;
    }
    const auto ea = ta.find('='), eb = tb.find('=');
    if (ta.substr(0, ea) != tb.substr(0, eb)) {
      return false;
    }
    const std::string va = ta.substr(ea + 1), vb = tb.substr(eb + 1);
    double x = 0, y = 0;
    const auto rx = std::from_chars(va.data(), va.data() + va.size(), x);
    const auto ry = std::from_chars(vb.data(), vb.data() + vb.size(), y);
    const bool numbers = rx.ec == std::errc() && rx.ptr == va.data() + va.size() &&
                         ry.ec == std::errc() && ry.ptr == vb.data() + vb.size();
    if (numbers ? std::abs(x - y) > 1e-12 * std::max(std::abs(x), std::abs(y)) : va != vb) {
      return false;
    }
  }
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
  std::string kept = line.substr(kTitle.size());
  if (kept.rfind("bulk=", 0) != 0) {
    kept = "bulk=1 " + kept; // written before the definition's version was recorded: 1
  }
  if (!same_settings(kept, settings)) {
    throw InputError(path, 1, false, "the settings of this run, '" + settings + "'",
                     "'" + line.substr(kTitle.size()) +
                         "' (written for other settings: its values cannot be judged with "
                         "this run's; move it away to judge the dumps alone)");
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
