#include "io/run_meta.hpp"

#include <fstream>

#include <nlohmann/json.hpp>

#include "io/errors.hpp"

namespace chutepost {
namespace {

using nlohmann::json;

template <class T> T get(const json &j, const char *key, const std::string &path) {
  if (!j.contains(key)) {
    throw InputError(path, std::string("missing key '") + key + "'");
  }
  try {
    return j.at(key).get<T>();
  } catch (const json::exception &e) {
    throw InputError(path, std::string("key '") + key + "': " + e.what());
  }
}

template <class T> std::optional<T> maybe(const json &j, const char *key, const std::string &path) {
  if (!j.contains(key) || j.at(key).is_null()) {
    return std::nullopt;
  }
  return get<T>(j, key, path);
}

} // namespace

RunMeta read_run_meta(const std::string &path) {
  std::ifstream in(path);
  if (!in) {
    throw IoError(path + ": cannot open");
  }
  json j;
  try {
    j = json::parse(in);
  } catch (const json::parse_error &e) {
    throw InputError(path, std::string("not valid JSON: ") + e.what());
  }
  RunMeta m;
  m.path = path;
  m.stage = get<std::string>(j, "stage", path);
  m.mode = maybe<std::string>(j, "mode", path).value_or("particles");
  m.running = maybe<std::string>(j, "status", path).value_or("done") == "running";
  if (const auto dt = maybe<double>(j, "dt", path)) {
    m.dt = *dt;
  }
  m.theta = maybe<double>(j, "theta", path);
  if (const auto g = maybe<std::vector<double>>(j, "gravity", path); g && g->size() == 3) {
    m.gravity = {(*g)[0], (*g)[1], (*g)[2]};
  }
  m.base_top = maybe<double>(j, "base_top", path).value_or(4.0);
  m.flow_type = maybe<int>(j, "flow_type", path).value_or(2);
  m.base_type = maybe<int>(j, "base_type", path).value_or(1);
  m.density = maybe<double>(j, "density", path).value_or(m.density);
  m.atom_columns =
      maybe<std::vector<std::string>>(j, "atom_columns", path).value_or(m.atom_columns);
  m.contact_keywords =
      maybe<std::vector<std::string>>(j, "contact_keywords", path).value_or(m.contact_keywords);
  m.wall_contact_keywords = maybe<std::vector<std::string>>(j, "wall_contact_keywords", path)
                                .value_or(m.wall_contact_keywords);
  if (j.contains("derived") && j["derived"].is_object() && j["derived"].contains("kn") &&
      j["derived"]["kn"].is_number()) {
    m.kn = j["derived"]["kn"].get<double>();
  }
  if (j.contains("derived") && j["derived"].is_object() && j["derived"].contains("mu") &&
      j["derived"]["mu"].is_number()) {
    m.mu = j["derived"]["mu"].get<double>();
  }
  if (j.contains("scene_info") && j["scene_info"].is_object()) {
    m.base_zmean = maybe<double>(j["scene_info"], "base_zmean", path);
  }
  if (j.contains("vibration") && j["vibration"].is_object()) {
    const json &v = j["vibration"];
    Vibration vib;
    vib.freq = get<double>(v, "freq", path);
    vib.amplitude = get<double>(v, "amplitude", path);
    vib.dt = get<double>(v, "dt", path);
    vib.Gamma = maybe<double>(v, "Gamma", path).value_or(0.0);
    vib.phase_steps = get<std::int64_t>(v, "phase_steps", path);
    vib.period_steps = get<std::int64_t>(v, "period_steps", path);
    vib.nphase = get<int>(v, "nphase", path);
    vib.start_step = maybe<std::int64_t>(v, "start_step", path).value_or(0);
    if (!(vib.freq > 0) || !(vib.dt > 0) || vib.nphase < 1) {
      throw InputError(path, "vibration: freq, dt must be > 0 and nphase >= 1");
    }
    m.vibration = vib;
    m.dt = vib.dt;
  } else if (m.stage == "vibrate") {
    // without its clock a vibrated run would be read as an unvibrated one
    throw InputError(path, m.running ? "stage vibrate without a vibration block yet (stage.py "
                                       "adds it once the deck has defined its dumps; a stage "
                                       "started by an older stage.py gets it when resumed)"
                                     : "stage vibrate without a vibration block");
  }
  return m;
}

} // namespace chutepost
