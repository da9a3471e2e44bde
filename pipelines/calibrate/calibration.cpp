#include "pipelines/calibrate/calibration.hpp"

#include <dlib/global_optimization.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <initializer_list>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>
#include <sstream>
#include <stdexcept>

#include "pipelines/common/config.hpp"
#include "pipelines/common/output.hpp"
#include "pipelines/compress/analysis.hpp"
#include "pipelines/compress/compress_spec.hpp"
#include "pipelines/compress/plots.hpp"
#include "pipelines/repose/repose_spec.hpp"

namespace pipelines {
namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string full(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
std::string brief(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

/// Where an error about several tables comes from: the --set overrides of the first of
/// `tables` one touched (source_of_table), else the file.
std::string first_override(const Config& cfg, std::initializer_list<const char*> tables) {
  for (const char* t : tables)
    if (cfg.source_of_table(t) != cfg.origin()) return cfg.source_of_table(t);
  return cfg.origin();
}

/// A bound: a plain number (SI) or a string with a unit of any kind ("20 MPa", "4 mm").
double bound(const Config& cfg, const std::string& key) {
  if (!cfg.has(key)) throw ConfigError(cfg.source_of(key) + ": missing key '" + key + "'");
  try {
    return cfg.number(key, Unit::kNone);
  } catch (const ConfigError&) {
  }
  const std::string text = cfg.string(key);
  for (Unit u : {Unit::kPressure, Unit::kLength, Unit::kTime, Unit::kVelocity, Unit::kAcceleration,
                 Unit::kDensity, Unit::kMass, Unit::kForce, Unit::kAngularVelocity, Unit::kAngle}) {
    try {
      return pipelines::parse_quantity(text, u, key);
    } catch (const ConfigError&) {
    }
  }
  cfg.fail(key, "'" + text + "' is not a number or a number with a known unit");
}

/// The --set overrides of one evaluation of a configuration: its fixed ones, then
/// key=value (SI) per parameter.
std::vector<std::string> overrides(std::vector<std::string> set, const CalibrationSpec& spec,
                                   const std::vector<double>& v) {
  for (std::size_t k = 0; k < spec.parameters.size(); ++k)
    set.push_back(spec.parameters[k].key + "=" + full(v[k]));
  return set;
}
/// The same for the compression test configuration.
std::vector<std::string> overrides(const CalibrationSpec& spec, const std::vector<double>& v) {
  return overrides(spec.set, spec, v);
}

/// One run of `gangue SUBCOMMAND CONFIG` into `out` with a seed and overrides.
Task gangue_task(const fs::path& gangue, const char* subcommand, const fs::path& config,
                 const fs::path& out, std::uint64_t seed, int threads,
                 const std::vector<std::string>& set) {
  Task t;
  t.argv = {gangue.string(),
            subcommand,
            fs::absolute(config).string(),
            "--out",
            fs::absolute(out).string(),
            "--force",
            "--quiet",
            "--seed",
            std::to_string(seed),
            "--threads",
            std::to_string(threads)};
  for (const std::string& s : set) t.argv.insert(t.argv.end(), {"--set", s});
  return t;
}

double to_search(const CalibrationParameter& p, double v) {
  return p.scale == ParameterScale::kLog ? std::log10(v) : v;
}
double from_search(const CalibrationParameter& p, double x) {
  return p.scale == ParameterScale::kLog ? std::pow(10.0, x) : x;
}

std::string eval_dir_name(int index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "eval_%04d", index);
  return buf;
}

/// The run folders of one evaluation: the folder itself for one seed, seed_<s>/ for several.
std::vector<fs::path> replicate_dirs(const CalibrationSpec& spec, const fs::path& eval_dir) {
  if (spec.seeds.size() == 1) return {eval_dir};
  std::vector<fs::path> dirs;
  for (std::uint64_t s : spec.seeds) dirs.push_back(eval_dir / ("seed_" + std::to_string(s)));
  return dirs;
}

/// The run folders of angle target t (0-based) of one evaluation: repose_<t+1>/, with
/// seed_<s>/ inside for several seeds.
std::vector<fs::path> repose_dirs(const CalibrationSpec& spec, const fs::path& eval_dir,
                                  std::size_t t) {
  return replicate_dirs(spec, eval_dir / ("repose_" + std::to_string(t + 1)));
}

bool finished(const CalibrationSpec& spec, const fs::path& eval_dir) {
  for (const fs::path& d : replicate_dirs(spec, eval_dir))
    if (!fs::exists(d / "summary.json")) return false;
  for (std::size_t t = 0; t < spec.repose_targets.size(); ++t)
    for (const fs::path& d : repose_dirs(spec, eval_dir, t))
      if (!fs::exists(d / "summary.json")) return false;
  return true;
}

nlohmann::json read_summary(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot open");
  const nlohmann::json s = nlohmann::json::parse(in, nullptr, false);
  if (s.is_discarded()) throw std::runtime_error(file.string() + ": not valid JSON");
  return s;
}

/// The mean angles [rad] of the replicate repose runs of angle target t.
std::vector<double> read_angles(const CalibrationSpec& spec, const fs::path& eval_dir,
                                std::size_t t) {
  std::vector<double> angles;
  for (const fs::path& d : repose_dirs(spec, eval_dir, t)) {
    const nlohmann::json s = read_summary(d / "summary.json");
    const nlohmann::json* mean = nullptr;
    if (s.contains("angle_deg") && s["angle_deg"].contains("mean")) mean = &s["angle_deg"]["mean"];
    if (!mean || !mean->is_number())
      throw std::runtime_error((d / "summary.json").string() +
                               ": no angle_deg.mean (the heap gave no fitted sector)");
    angles.push_back(mean->get<double>() * std::numbers::pi / 180.0);
  }
  return angles;
}

std::vector<std::vector<std::pair<double, double>>> read_curves(const CalibrationSpec& spec,
                                                                const fs::path& eval_dir) {
  std::vector<std::vector<std::pair<double, double>>> sims;
  for (const fs::path& d : replicate_dirs(spec, eval_dir))
    sims.push_back(read_experimental_csv(d / "stress_strain.csv"));
  return sims;
}

/// Target errors and wall time of a finished evaluation folder.
void score_run(const fs::path& dir, const CalibrationSpec& spec, Evaluation& e) {
  const auto sims = read_curves(spec, dir);
  e.errors.clear();
  for (const CurveTarget& t : spec.targets) e.errors.push_back(curve_error(sims, t));
  for (std::size_t t = 0; t < spec.repose_targets.size(); ++t)
    e.errors.push_back(angle_error(read_angles(spec, dir, t), spec.repose_targets[t]));
  e.objective = calibration_objective(e.errors, spec.targets, spec.repose_targets);
  e.status = "ok";
  e.wall_s = 0;
  for (const fs::path& d : replicate_dirs(spec, dir)) {
    std::ifstream in(d / "summary.json");
    const nlohmann::json s = nlohmann::json::parse(in, nullptr, false);
    if (s.is_discarded()) continue;
    if (s.contains("bed")) e.wall_s += s["bed"].value("deposition_wall_s", 0.0);
    if (s.contains("loading")) e.wall_s += s["loading"].value("wall_s", 0.0);
  }
  for (std::size_t t = 0; t < spec.repose_targets.size(); ++t)
    for (const fs::path& d : repose_dirs(spec, dir, t)) {
      std::ifstream in(d / "summary.json");
      const nlohmann::json s = nlohmann::json::parse(in, nullptr, false);
      if (s.is_discarded() || !s.contains("times") || !s["times"].contains("wall_seconds"))
        continue;
      e.wall_s += s["times"]["wall_seconds"].value("total", 0.0);
    }
}

/// The objective a failed run is told as: twice the worst seen (at least 1), so the search
/// moves away without one huge value flattening its Lipschitz model.
double failure_penalty(const std::vector<Evaluation>& evals) {
  double worst = 0.5;
  for (const Evaluation& e : evals)
    if (e.status == "ok" && std::isfinite(e.objective)) worst = std::max(worst, e.objective);
  return 2.0 * worst;
}

std::string identity_text(const CalibrationSpec& spec) {
  std::ostringstream s;
  s << "# what makes two calibrations the same (gangue calibrate compares it on resume)\n";
  s << "config = " << fs::absolute(spec.config).lexically_normal().string() << "\n";
  s << "seeds =";
  for (std::uint64_t seed : spec.seeds) s << " " << seed;
  s << "\noptimizer_seed = " << spec.optimizer_seed << "\n";
  if (spec.shared_bed) s << "shared_bed = true\n";
  for (const CalibrationParameter& p : spec.parameters)
    s << "parameter " << p.key << " [" << full(p.min) << ", " << full(p.max) << "] "
      << (p.scale == ParameterScale::kLog ? "log" : "linear") << "\n";
  for (const CurveTarget& t : spec.targets) {
    s << "target " << t.name << " weight " << full(t.weight) << ":";
    for (const auto& [sig, eps] : t.points) s << " (" << full(sig) << " Pa, " << full(eps) << ")";
    s << "\n";
  }
  for (const ReposeTarget& t : spec.repose_targets)
    s << "repose target " << t.name << " weight " << full(t.weight) << ": " << full(t.angle)
      << " rad\n[resolved repose configuration " << t.name << "]\n"
      << Config::load(t.config, t.set).resolved_toml() << "\n";
  s << "[resolved test configuration]\n"
    << Config::load(spec.config, spec.set).resolved_toml() << "\n";
  return s.str();
}

void write_outputs(const CalibrationSpec& spec, const CalibrationResult& r, const fs::path& out) {
  write_file_atomic(out / "evaluations.csv", evaluations_csv(r.evaluations, spec));
  if (r.best < 0) return;
  const Evaluation& best = r.evaluations[static_cast<std::size_t>(r.best)];
  write_file_atomic(out / "best.toml",
                    "# gangue calibrate: " + spec.config.string() + " with the best parameters (" +
                        eval_dir_name(best.index) + ", objective " + full(best.objective) + ")\n" +
                        Config::load(spec.config, overrides(spec, best.values)).resolved_toml() +
                        "\n");
  nlohmann::json j;
  j["config"] = spec.config.string();
  j["objective"] = best.objective;
  j["evaluations"] = r.evaluations.size();
  j["budget"] = spec.budget;
  j["best_run"] = best.run_dir;
  j["best_config"] = "best.toml";
  int failed = 0;
  double wall = 0;
  for (const Evaluation& e : r.evaluations) {
    failed += e.status != "ok";
    wall += e.wall_s;
  }
  j["failed"] = failed;
  j["mean_wall_s_per_evaluation"] = r.evaluations.empty() ? 0.0 : wall / r.evaluations.size();
  j["optimizer"] = "dlib::global_function_search (MaxLIPO + trust region, as find_min_global)";
  for (std::size_t k = 0; k < spec.parameters.size(); ++k) {
    const CalibrationParameter& p = spec.parameters[k];
    j["best"][p.key] = best.values[k];
    j["parameters"].push_back({{"key", p.key},
                               {"min", p.min},
                               {"max", p.max},
                               {"scale", p.scale == ParameterScale::kLog ? "log" : "linear"},
                               {"best", best.values[k]}});
  }
  const auto sims = read_curves(spec, out / best.run_dir);
  std::vector<PlotSeries> curves;
  for (std::size_t k = 0; k < sims.size(); ++k) {
    PlotSeries c{
        "best (" + eval_dir_name(best.index) + ", seed " + std::to_string(spec.seeds[k]) + ")",
        {},
        {},
        {0, static_cast<int>(60 * (k % 4)), 200},
        false};
    for (const auto& [sig, eps] : sims[k]) c.x.push_back(eps), c.y.push_back(sig * 1e-6);
    curves.push_back(c);
  }
  const std::array<std::array<int, 3>, 4> colours{
      {{200, 0, 0}, {0, 150, 0}, {200, 120, 0}, {120, 0, 160}}};
  for (std::size_t t = 0; t < spec.targets.size(); ++t) {
    const CurveTarget& tg = spec.targets[t];
    nlohmann::json jt{{"name", tg.name}, {"weight", tg.weight}, {"error", best.errors[t]}};
    PlotSeries m{"target " + tg.name, {}, {}, colours[t % colours.size()], true};
    for (const auto& [sig, eps] : tg.points) {
      jt["points"].push_back({{"stress_MPa", sig * 1e-6},
                              {"strain", eps},
                              {"strain_best", mean_strain_at(sims, sig)}});
      m.x.push_back(eps), m.y.push_back(sig * 1e-6);
    }
    j["targets"].push_back(jt);
    curves.push_back(m);
  }
  for (std::size_t t = 0; t < spec.repose_targets.size(); ++t) {
    const ReposeTarget& tg = spec.repose_targets[t];
    const std::vector<double> a = read_angles(spec, out / best.run_dir, t);
    double mean = 0;
    for (double v : a) mean += v / static_cast<double>(a.size());
    j["targets"].push_back({{"name", tg.name},
                            {"type", "repose"},
                            {"weight", tg.weight},
                            {"error", best.errors[spec.targets.size() + t]},
                            {"angle_deg", tg.angle * 180.0 / std::numbers::pi},
                            {"angle_best_deg", mean * 180.0 / std::numbers::pi},
                            {"config", tg.config.string()}});
  }
  write_file_atomic(out / "calibration.json", j.dump(2) + "\n");
  write_line_plot(out / "best_curve.png", "calibration: best run against the targets", "strain [-]",
                  "stress [MPa]", curves);
  PlotSeries all{"evaluation", {}, {}, {120, 120, 120}, true},
      so_far{"best so far", {}, {}, {200, 0, 0}, false};
  double b = std::numeric_limits<double>::infinity();
  for (const Evaluation& e : r.evaluations) {
    if (e.status != "ok") continue;
    all.x.push_back(e.index), all.y.push_back(std::log10(e.objective));
    b = std::min(b, e.objective);
    so_far.x.push_back(e.index), so_far.y.push_back(std::log10(b));
  }
  write_line_plot(out / "convergence.png", "calibration: convergence", "evaluation",
                  "log10 objective", {all, so_far});
}

}  // namespace

double strain_at_stress_or_secant(const std::vector<std::pair<double, double>>& sim,
                                  double stress) {
  if (sim.empty()) throw std::invalid_argument("curve_error: the simulated curve has no rows");
  for (std::size_t i = 0; i < sim.size(); ++i) {
    if (sim[i].first < stress) continue;
    if (i == 0) return sim[0].second;
    const auto& [s0, e0] = sim[i - 1];
    const auto& [s1, e1] = sim[i];
    return e0 + (e1 - e0) * (stress - s0) / (s1 - s0);
  }
  const auto& [sl, el] = sim.back();
  return sl > 0 ? std::max(el, el * stress / sl) : std::max(el, 1.0);
}

double curve_error(const std::vector<std::pair<double, double>>& sim, const CurveTarget& t) {
  return curve_error(std::vector<std::vector<std::pair<double, double>>>{sim}, t);
}

double curve_error(const std::vector<std::vector<std::pair<double, double>>>& sims,
                   const CurveTarget& t) {
  if (sims.empty()) throw std::invalid_argument("curve_error: no simulated curve");
  double sum = 0;
  for (const auto& [sig, eps] : t.points) {
    const double r = (mean_strain_at(sims, sig) - eps) / eps;
    sum += r * r;
  }
  return std::sqrt(sum / static_cast<double>(t.points.size()));
}

double mean_strain_at(const std::vector<std::vector<std::pair<double, double>>>& sims,
                      double stress) {
  double sum = 0;
  for (const auto& sim : sims) sum += strain_at_stress_or_secant(sim, stress);
  return sum / static_cast<double>(sims.size());
}

double calibration_objective(const std::vector<double>& errors,
                             const std::vector<CurveTarget>& targets) {
  return calibration_objective(errors, targets, {});
}

double calibration_objective(const std::vector<double>& errors,
                             const std::vector<CurveTarget>& targets,
                             const std::vector<ReposeTarget>& repose_targets) {
  double num = 0, den = 0;
  auto add = [&](double w, double e) {
    num += w * e * e;
    den += w;
  };
  for (std::size_t t = 0; t < targets.size(); ++t) add(targets[t].weight, errors.at(t));
  for (std::size_t t = 0; t < repose_targets.size(); ++t)
    add(repose_targets[t].weight, errors.at(targets.size() + t));
  return num / den;
}

double angle_error(const std::vector<double>& angles, const ReposeTarget& target) {
  if (angles.empty()) throw std::invalid_argument("angle_error: no simulated angle");
  double mean = 0;
  for (double a : angles) mean += a / static_cast<double>(angles.size());
  return (mean - target.angle) / target.angle;
}

CalibrationSpec read_calibration_spec(const Config& cfg) {
  CalibrationSpec s;
  if (!cfg.has("calibration.config"))
    throw ConfigError(cfg.source_of("calibration.config") +
                      ": missing key 'calibration.config' (the compression test "
                      "configuration to calibrate)");
  s.config = cfg.path("calibration.config");
  if (!fs::exists(s.config)) cfg.fail("calibration.config", "file not found: " + s.config.string());
  if (cfg.has("calibration.set")) s.set = cfg.strings("calibration.set");
  s.budget = static_cast<int>(cfg.integer_or("calibration.budget", s.budget));
  if (s.budget < 1) cfg.fail("calibration.budget", "must be >= 1");
  s.batch = static_cast<int>(cfg.integer_or("calibration.batch", s.batch));
  if (s.batch < 1) cfg.fail("calibration.batch", "must be >= 1");
  if (cfg.has("calibration.seeds")) {
    const std::size_t n = cfg.array_size("calibration.seeds");
    cfg.mark_used("calibration.seeds");
    if (n == 0) cfg.fail("calibration.seeds", "needs at least one seed");
    s.seeds.clear();
    for (std::size_t i = 0; i < n; ++i) {
      const std::string k = "calibration.seeds." + std::to_string(i);
      const long v = cfg.integer(k);
      if (v < 0) cfg.fail(k, "must be >= 0");
      if (std::find(s.seeds.begin(), s.seeds.end(), static_cast<std::uint64_t>(v)) != s.seeds.end())
        cfg.fail(k, "is listed twice");
      s.seeds.push_back(static_cast<std::uint64_t>(v));
    }
  }
  s.shared_bed = cfg.boolean_or("calibration.shared_bed", false);
  const long os = cfg.integer_or("calibration.optimizer_seed", static_cast<long>(s.optimizer_seed));
  if (os < 0) cfg.fail("calibration.optimizer_seed", "must be >= 0");
  s.optimizer_seed = static_cast<std::uint64_t>(os);
  s.relative_noise = cfg.number_or("calibration.relative_noise", Unit::kNone, s.relative_noise);
  if (!(s.relative_noise >= 0)) cfg.fail("calibration.relative_noise", "must be >= 0");
  s.threads = static_cast<int>(cfg.integer_or("calibration.threads", s.threads));
  if (s.threads < 1) cfg.fail("calibration.threads", "must be >= 1");

  ExecutorOptions& x = s.executor;
  x.kind = parse_executor_kind(cfg.string_or("executor.kind", "local"),
                               cfg.source_of("executor.kind") + ": key 'executor.kind'");
  x.jobs = static_cast<int>(cfg.integer_or("executor.jobs", 0));
  if (x.jobs < 0) cfg.fail("executor.jobs", "must be >= 0");
  x.max_attempts = static_cast<int>(cfg.integer_or("executor.max_attempts", x.max_attempts));
  if (x.max_attempts < 1) cfg.fail("executor.max_attempts", "must be >= 1");
  x.cpus_per_task = s.threads;
  x.partition = cfg.string_or("executor.partition", "");
  x.account = cfg.string_or("executor.account", "");
  x.time_limit = cfg.string_or("executor.time", "");
  x.memory = cfg.string_or("executor.memory", "");
  if (cfg.has("executor.sbatch_args")) x.sbatch_args = cfg.strings("executor.sbatch_args");
  x.job_name = "gangue-calibrate";

  const std::size_t np = cfg.array_size("parameters");
  if (np == 0) throw ConfigError(cfg.source_of("parameters") + ": no [[parameters]] to calibrate");
  std::set<std::string> seen;
  for (std::size_t i = 0; i < np; ++i) {
    const std::string k = "parameters." + std::to_string(i);
    CalibrationParameter p;
    p.key = cfg.string(k + ".key");
    if (!seen.insert(p.key).second) cfg.fail(k + ".key", "'" + p.key + "' is listed twice");
    p.min = bound(cfg, k + ".min");
    p.max = bound(cfg, k + ".max");
    const std::string scale = cfg.string_or(k + ".scale", "linear");
    if (scale == "log")
      p.scale = ParameterScale::kLog;
    else if (scale != "linear")
      cfg.fail(k + ".scale", "'" + scale + "' is not 'linear' or 'log'");
    if (!(p.min < p.max)) cfg.fail(k + ".max", "must exceed min = " + brief(p.min));
    if (p.scale == ParameterScale::kLog && !(p.min > 0))
      cfg.fail(k + ".min", "a log-scale bound must be > 0");
    if (s.shared_bed)
      for (const char* sample_key : {"sample.", "grading.", "shapes.", "drum."})
        if (p.key.rfind(sample_key, 0) == 0)
          cfg.fail(k + ".key", "'" + p.key +
                                   "' changes the sample, which calibration.shared_bed = true "
                                   "deposits once for every evaluation; search it without a "
                                   "shared bed");
    s.parameters.push_back(p);
  }

  const std::size_t nt = cfg.array_size("targets");
  if (nt == 0) throw ConfigError(cfg.source_of("targets") + ": no [[targets]] to match");
  for (std::size_t i = 0; i < nt; ++i) {
    const std::string k = "targets." + std::to_string(i);
    const std::string type = cfg.string_or(k + ".type", "curve");
    if (type == "repose") {
      ReposeTarget t;
      t.name = cfg.string_or(k + ".name", "target " + std::to_string(i + 1));
      t.weight = cfg.number_or(k + ".weight", Unit::kNone, 1.0);
      if (!(t.weight > 0)) cfg.fail(k + ".weight", "must be > 0");
      if (!cfg.has(k + ".angle"))
        cfg.fail(k, "an angle-of-repose target needs 'angle' (e.g. \"32 deg\")");
      t.angle = cfg.number(k + ".angle", Unit::kAngle);
      if (!(t.angle > 0 && t.angle < std::numbers::pi / 2))
        cfg.fail(k + ".angle", "must lie between 0 and 90 deg");
      if (!cfg.has(k + ".config"))
        cfg.fail(k, "an angle-of-repose target needs 'config' (a `gangue repose` configuration)");
      t.config = cfg.path(k + ".config");
      if (!fs::exists(t.config)) cfg.fail(k + ".config", "file not found: " + t.config.string());
      if (cfg.has(k + ".set")) t.set = cfg.strings(k + ".set");
      for (const char* key : {"csv", "stress", "strain"})
        if (cfg.has(k + "." + key))
          cfg.fail(k + "." + key, "is a key of curve targets, not of a repose target");
      s.repose_targets.push_back(t);
      continue;
    }
    if (type != "curve") cfg.fail(k + ".type", "'" + type + "' is not 'curve' or 'repose'");
    CurveTarget t;
    t.name = cfg.string_or(k + ".name", "target " + std::to_string(i + 1));
    t.weight = cfg.number_or(k + ".weight", Unit::kNone, 1.0);
    if (!(t.weight > 0)) cfg.fail(k + ".weight", "must be > 0");
    if (cfg.has(k + ".csv")) {
      if (cfg.has(k + ".stress") || cfg.has(k + ".strain"))
        cfg.fail(k + ".csv", "give either csv or stress and strain, not both");
      t.points = read_experimental_csv(cfg.path(k + ".csv"));
    } else {
      const std::vector<double> sig = cfg.numbers(k + ".stress", Unit::kPressure);
      const std::vector<double> eps = cfg.numbers(k + ".strain", Unit::kNone);
      if (sig.size() != eps.size())
        cfg.fail(k + ".strain", std::to_string(eps.size()) + " strains for " +
                                    std::to_string(sig.size()) + " stresses");
      for (std::size_t j = 0; j < sig.size(); ++j) t.points.push_back({sig[j], eps[j]});
    }
    if (t.points.empty()) cfg.fail(k, "has no points");
    for (const auto& [sig, eps] : t.points)
      if (!(sig > 0 && eps > 0))
        cfg.fail(k, "point (" + full(sig) + " Pa, " + full(eps) +
                        ") must have stress > 0 and "
                        "strain > 0");
    s.targets.push_back(t);
  }
  cfg.check_unused();

  // The test must accept both bounds of every parameter and load past every target stress.
  const CompressSpec base = read_compress_spec(Config::load(s.config, s.set));
  if (s.targets.empty())
    throw ConfigError(cfg.origin() +
                      ": no curve target: the compression test is always run, give at least "
                      "one [[targets]] of type 'curve'");
  double top = 0;
  for (const CurveTarget& t : s.targets)
    for (const auto& pt : t.points) top = std::max(top, pt.first);
  if (top > base.loading.target_stress)
    throw ConfigError(first_override(cfg, {"targets", "calibration.config", "calibration.set"}) +
                      ": the targets go up to " + brief(top * 1e-6) + " MPa but " +
                      s.config.string() + " stops at compression.target_stress = " +
                      brief(base.loading.target_stress * 1e-6) + " MPa");
  for (std::size_t k = 0; k < s.parameters.size(); ++k)
    for (double v : {s.parameters[k].min, s.parameters[k].max}) {
      std::vector<double> vals;
      for (const CalibrationParameter& p : s.parameters) vals.push_back(p.min);
      vals[k] = v;
      try {
        const Config c = Config::load(s.config, overrides(s, vals));
        read_compress_spec(c);
        c.check_unused();
      } catch (const std::exception& e) {
        throw ConfigError(cfg.source_of_table("parameters." + std::to_string(k)) + ": parameter '" +
                          s.parameters[k].key + "' = " + brief(v) +
                          " is refused by the test configuration: " + e.what());
      }
      for (const ReposeTarget& t : s.repose_targets) {
        try {
          const Config c = Config::load(t.config, overrides(t.set, s, vals));
          read_repose_spec(c);
          c.check_unused();
        } catch (const std::exception& e) {
          throw ConfigError(
              cfg.origin() + ": parameter '" + s.parameters[k].key + "' = " + brief(v) +
              " is refused by the repose configuration of target '" + t.name + "': " + e.what());
        }
      }
    }
  return s;
}

std::string evaluations_csv(const std::vector<Evaluation>& evals, const CalibrationSpec& spec) {
  std::ostringstream o;
  o << "index";
  for (const CalibrationParameter& p : spec.parameters) o << ',' << p.key;
  o << ",objective";
  for (const CurveTarget& t : spec.targets) o << ",error:" << t.name;
  for (const ReposeTarget& t : spec.repose_targets) o << ",error:" << t.name;
  o << ",status,wall_s,run_dir\n";
  for (const Evaluation& e : evals) {
    o << e.index;
    for (double v : e.values) o << ',' << full(v);
    o << ',' << full(e.objective);
    for (double v : e.errors) o << ',' << full(v);
    o << ',' << e.status << ',' << full(e.wall_s) << ',' << e.run_dir << '\n';
  }
  return o.str();
}

std::vector<Evaluation> read_evaluations_csv(const fs::path& file, const CalibrationSpec& spec) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot open");
  const std::string expected = evaluations_csv({}, spec);
  std::string line;
  std::getline(in, line);
  if (line + "\n" != expected)
    throw std::invalid_argument(file.string() + ": line 1: header '" + line +
                                "' is not that of this calibration ('" +
                                expected.substr(0, expected.size() - 1) + "')");
  std::vector<Evaluation> out;
  const std::size_t np = spec.parameters.size(),
                    nt = spec.targets.size() + spec.repose_targets.size();
  int ln = 1;
  while (std::getline(in, line)) {
    ++ln;
    if (line.empty()) continue;
    std::vector<std::string> c;
    std::stringstream s(line);
    std::string f;
    while (std::getline(s, f, ',')) c.push_back(f);
    if (c.size() != 1 + np + 1 + nt + 3)
      throw std::invalid_argument(file.string() + ": line " + std::to_string(ln) + ": " +
                                  std::to_string(c.size()) + " fields, expected " +
                                  std::to_string(1 + np + 1 + nt + 3));
    try {
      Evaluation e;
      std::size_t k = 0;
      e.index = std::stoi(c[k++]);
      for (std::size_t p = 0; p < np; ++p) e.values.push_back(std::stod(c[k++]));
      e.objective = std::stod(c[k++]);
      for (std::size_t t = 0; t < nt; ++t) e.errors.push_back(std::stod(c[k++]));
      e.status = c[k++];
      e.wall_s = std::stod(c[k++]);
      e.run_dir = c[k++];
      out.push_back(e);
    } catch (const std::exception&) {
      throw std::invalid_argument(file.string() + ": line " + std::to_string(ln) + ": '" + line +
                                  "' is not a row of numbers");
    }
  }
  return out;
}

CalibrationResult calibrate(const CalibrationSpec& spec, const fs::path& out,
                            const fs::path& gangue, bool force, bool quiet) {
  const std::string identity = identity_text(spec);
  const fs::path csv = out / "evaluations.csv";
  CalibrationResult r;
  if (fs::exists(out / "identity.txt")) {
    std::ifstream in(out / "identity.txt");
    std::stringstream old;
    old << in.rdbuf();
    if (old.str() != identity && !force)
      throw std::runtime_error(out.string() +
                               " holds another calibration (identity.txt "
                               "differs: test configuration, parameters, targets or seeds); "
                               "use another --out, or --force to start anew there");
    if (old.str() == identity && fs::exists(csv)) r.evaluations = read_evaluations_csv(csv, spec);
  } else {
    prepare_output_dir(out, force);
  }
  fs::create_directories(out);
  write_file_atomic(out / "identity.txt", identity);

  // A run folder that finished after the last evaluations.csv was written (the calibration
  // was interrupted while it ran) is scored, not rerun; an unfinished one is run again.
  std::set<int> known;
  for (const Evaluation& e : r.evaluations) known.insert(e.index);
  for (int index = 1;; ++index) {
    const fs::path dir = out / eval_dir_name(index);
    if (!fs::exists(dir)) break;
    if (known.count(index)) continue;
    std::ifstream in(dir / "parameters.json");
    const nlohmann::json p = nlohmann::json::parse(in, nullptr, false);
    if (p.is_discarded() || !finished(spec, dir)) break;
    Evaluation e;
    e.index = index;
    e.run_dir = eval_dir_name(index);
    for (const CalibrationParameter& q : spec.parameters)
      e.values.push_back(p.at(q.key).get<double>());
    score_run(dir, spec, e);
    r.evaluations.push_back(e);
    known.insert(index);
    if (!quiet) std::cerr << "gangue calibrate: " << e.run_dir << " finished earlier: scored\n";
  }
  std::sort(r.evaluations.begin(), r.evaluations.end(),
            [](const Evaluation& a, const Evaluation& b) { return a.index < b.index; });
  if (!quiet && !r.evaluations.empty())
    std::cerr << "gangue calibrate: resuming with " << r.evaluations.size()
              << " finished evaluation(s) of " << spec.budget << "\n";

  std::vector<dlib::function_evaluation> initial;
  const long nd = static_cast<long>(spec.parameters.size());
  auto to_x = [&](const std::vector<double>& v) {
    dlib::matrix<double, 0, 1> x(nd);
    for (long k = 0; k < nd; ++k) x(k) = to_search(spec.parameters[k], v[k]);
    return x;
  };
  for (const Evaluation& e : r.evaluations) initial.emplace_back(to_x(e.values), -e.objective);
  dlib::matrix<double, 0, 1> lo(nd), hi(nd);
  for (long k = 0; k < nd; ++k) {
    lo(k) = to_search(spec.parameters[k], spec.parameters[k].min);
    hi(k) = to_search(spec.parameters[k], spec.parameters[k].max);
  }
  // calibration.shared_bed: one bed per seed, deposited once (kept across resumes).
  std::vector<fs::path> beds;
  if (spec.shared_bed) {
    std::vector<Task> bed_tasks;
    std::vector<std::size_t> missing;
    for (std::uint64_t seed : spec.seeds) {
      const fs::path dir = out / "beds" / ("seed_" + std::to_string(seed));
      beds.push_back(dir / "bed.bin");
      if (fs::exists(beds.back())) continue;
      Task t = gangue_task(gangue, "compress", spec.config, dir, seed, spec.threads, spec.set);
      t.argv.push_back("--deposit-only");
      bed_tasks.push_back(std::move(t));
      missing.push_back(beds.size() - 1);
    }
    if (!bed_tasks.empty()) {
      if (!quiet)
        std::cerr << "gangue calibrate: depositing " << bed_tasks.size() << " shared bed(s) in "
                  << (out / "beds").string() << "\n";
      ExecutorOptions xo = spec.executor;
      xo.quiet = quiet;
      const std::vector<TaskResult> res = run_tasks(bed_tasks, xo, out / "exec" / "beds");
      for (std::size_t k = 0; k < res.size(); ++k)
        if (!res[k].ok() || !fs::exists(beds[missing[k]]))
          throw std::runtime_error("gangue calibrate: the shared bed " + beds[missing[k]].string() +
                                   " could not be deposited; see the logs in " +
                                   (out / "exec" / "beds").string());
    }
  }

  dlib::global_function_search search({dlib::function_spec(lo, hi)}, {initial},
                                      spec.relative_noise);
  search.set_seed(static_cast<time_t>(spec.optimizer_seed));

  while (static_cast<int>(r.evaluations.size()) < spec.budget) {
    const int n = std::min(spec.batch, spec.budget - static_cast<int>(r.evaluations.size()));
    std::vector<dlib::function_evaluation_request> requests;
    std::vector<Evaluation> batch;
    std::vector<Task> tasks;
    int next_index = r.evaluations.empty() ? 1 : r.evaluations.back().index + 1;
    for (int b = 0; b < n; ++b) {
      requests.push_back(search.get_next_x());
      Evaluation e;
      e.index = next_index++;
      e.run_dir = eval_dir_name(e.index);
      nlohmann::json pj;
      for (long k = 0; k < nd; ++k) {
        e.values.push_back(from_search(spec.parameters[k], requests.back().x()(k)));
        pj[spec.parameters[k].key] = e.values.back();
      }
      const fs::path dir = out / e.run_dir;
      fs::remove_all(dir);
      fs::create_directories(dir);
      write_file_atomic(dir / "parameters.json", pj.dump(2) + "\n");
      const std::vector<fs::path> runs = replicate_dirs(spec, dir);
      for (std::size_t k = 0; k < runs.size(); ++k) {
        tasks.push_back(gangue_task(gangue, "compress", spec.config, runs[k], spec.seeds[k],
                                    spec.threads, overrides(spec, e.values)));
        if (spec.shared_bed)
          tasks.back().argv.insert(tasks.back().argv.end(),
                                   {"--from-bed", fs::absolute(beds[k]).string()});
      }
      // The angle targets: one `gangue repose` per seed with the same parameters.
      for (std::size_t r_t = 0; r_t < spec.repose_targets.size(); ++r_t) {
        const ReposeTarget& rt = spec.repose_targets[r_t];
        const std::vector<fs::path> rdirs = repose_dirs(spec, dir, r_t);
        for (std::size_t k = 0; k < rdirs.size(); ++k) {
          tasks.push_back(gangue_task(gangue, "repose", rt.config, rdirs[k], spec.seeds[k],
                                      spec.threads, overrides(rt.set, spec, e.values)));
        }
      }
      batch.push_back(e);
    }
    ExecutorOptions xo = spec.executor;
    xo.quiet = quiet;
    const std::vector<TaskResult> res =
        run_tasks(tasks, xo, out / "exec" / ("from_" + eval_dir_name(batch.front().index)));
    for (std::size_t b = 0; b < batch.size(); ++b) {
      Evaluation& e = batch[b];
      // Each evaluation's tasks: its compress runs, then its repose runs (per target, seed).
      const std::size_t per_eval = spec.seeds.size() * (1 + spec.repose_targets.size());
      bool ok = true;
      for (std::size_t k = 0; k < per_eval; ++k) ok = ok && res[b * per_eval + k].ok();
      if (ok) {
        try {
          score_run(out / e.run_dir, spec, e);
        } catch (const std::exception& ex) {
          ok = false;
          if (!quiet) std::cerr << "gangue calibrate: " << e.run_dir << ": " << ex.what() << "\n";
        }
      }
      if (!ok) {
        e.status = "failed";
        e.errors.assign(spec.targets.size() + spec.repose_targets.size(), kNaN);
        e.objective = failure_penalty(r.evaluations);
      }
      requests[b].set(-e.objective);
      r.evaluations.push_back(e);
      ++r.new_runs;
      if (!quiet) {
        std::cerr << "gangue calibrate: " << e.run_dir << " (" << r.evaluations.size() << "/"
                  << spec.budget << "):";
        for (long k = 0; k < nd; ++k)
          std::cerr << " " << spec.parameters[k].key << " = " << e.values[k];
        std::cerr << " -> objective " << e.objective << (ok ? "" : " (run failed)") << "\n";
      }
    }
    write_file_atomic(csv, evaluations_csv(r.evaluations, spec));
  }
  for (std::size_t i = 0; i < r.evaluations.size(); ++i)
    if (r.evaluations[i].status == "ok" &&
        (r.best < 0 || r.evaluations[i].objective < r.evaluations[r.best].objective))
      r.best = static_cast<int>(i);
  if (r.best < 0)
    throw std::runtime_error("gangue calibrate: none of the " +
                             std::to_string(r.evaluations.size()) +
                             " evaluations succeeded; see the logs in " + (out / "exec").string());
  write_outputs(spec, r, out);
  return r;
}

}  // namespace pipelines
