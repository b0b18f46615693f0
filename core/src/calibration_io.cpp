// calibration_io.cpp — calibration.yaml (docs/formats.md): writing, strict parsing, the scenario hash
// a calibration is valid for, and the check made when a calibration is used.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "pliant/core/calibration.h"
#include "pliant/core/error.h"
#include "pliant/core/text.h"
#include "yaml_field.h"

namespace pliant::core {

namespace {

using detail::Field;
using detail::required;

constexpr const char* kFormat = "pliant.calibration";
constexpr int kVersion = 1;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// A number, or null when it is not finite (an undefined statistic).
void emit_number(YAML::Emitter& out, double v) {
  if (std::isfinite(v))
    out << v;
  else
    out << YAML::Null;
}

void emit_scales(YAML::Emitter& out, const std::map<std::string, double>& scales) {
  out << YAML::Flow << YAML::BeginMap;
  for (const auto& [k, v] : scales) {
    out << YAML::Key << k << YAML::Value;
    emit_number(out, v);
  }
  out << YAML::EndMap;
}

void emit_fit(YAML::Emitter& out, const FitStats& f, bool per_material) {
  out << YAML::Flow << YAML::BeginMap;
  out << YAML::Key << "available" << YAML::Value << f.available;
  if (!f.note.empty()) out << YAML::Key << "note" << YAML::Value << f.note;
  if (per_material) {
    out << YAML::Key << "material_scales" << YAML::Value;
    emit_scales(out, f.material_scales);
  } else {
    out << YAML::Key << "scale" << YAML::Value;
    emit_number(out, f.scale);
  }
  out << YAML::Key << "r2" << YAML::Value;
  emit_number(out, f.r2);
  out << YAML::Key << "train" << YAML::Value << f.train;
  if (!per_material) out << YAML::Key << "pairs" << YAML::Value << f.pairs;
  out << YAML::Key << "heldout" << YAML::Value << f.heldout;
  out << YAML::Key << "heldout_zero_measured" << YAML::Value << f.heldout_zero_measured;
  out << YAML::Key << "heldout_mean_rel_error" << YAML::Value;
  emit_number(out, f.heldout_mean_rel_error);
  out << YAML::Key << "heldout_max_rel_error" << YAML::Value;
  emit_number(out, f.heldout_max_rel_error);
  out << YAML::EndMap;
}

void emit_list(YAML::Emitter& out, const std::vector<std::string>& items) {
  out << YAML::Flow << YAML::BeginSeq;
  for (const auto& s : items) out << s;
  out << YAML::EndSeq;
}

/// A statistic: a number in [lo, hi], or null (NaN).
double stat(const Field& f, double lo, double hi) {
  if (!f.node.IsDefined()) Field{f.node, f.file, f.path}.fail("required key is missing");
  if (f.node.IsNull()) return kNaN;
  return f.number(lo, hi);
}

Field present(const Field& parent, const std::string& key) {
  Field f = parent.child(key);
  if (!f.node.IsDefined()) Field{parent.node, parent.file, f.path}.fail("required key is missing");
  return f;
}

std::map<std::string, double> parse_scales(const Field& f) {
  if (!f.node.IsMap()) f.fail("expected a mapping of material: scale");
  std::map<std::string, double> out;
  for (const auto& kv : f.node) {
    const std::string key = kv.first.as<std::string>();
    if (out.count(key)) Field{kv.first, f.file, f.path + "." + key}.fail("duplicate key");
    out[key] = f.child(key).number(0.0, 1e30);
  }
  return out;
}

FitStats parse_fit(const Field& f, bool per_material) {
  if (per_material)
    f.expect_map({"available", "note", "material_scales", "r2", "train", "heldout", "heldout_zero_measured",
                  "heldout_mean_rel_error", "heldout_max_rel_error"});
  else
    f.expect_map({"available", "note", "scale", "r2", "train", "pairs", "heldout", "heldout_zero_measured",
                  "heldout_mean_rel_error", "heldout_max_rel_error"});
  FitStats s;
  const std::string avail = required(f, "available").string();
  if (avail != "true" && avail != "false") f.child("available").fail("expected true or false, got '" + avail + "'");
  s.available = avail == "true";
  if (f.has("note")) s.note = f.child("note").string();
  if (per_material)
    s.material_scales = parse_scales(required(f, "material_scales"));
  else
    s.scale = stat(present(f, "scale"), 0.0, 1e30);
  s.r2 = stat(present(f, "r2"), -1e300, 1.0);
  s.train = std::size_t(required(f, "train").integer(0, 1LL << 40));
  if (!per_material) s.pairs = std::size_t(required(f, "pairs").integer(0, 1LL << 40));
  s.heldout = std::size_t(required(f, "heldout").integer(0, 1LL << 40));
  s.heldout_zero_measured = std::size_t(required(f, "heldout_zero_measured").integer(0, 1LL << 40));
  s.heldout_mean_rel_error = stat(present(f, "heldout_mean_rel_error"), 0.0, 1e300);
  s.heldout_max_rel_error = stat(present(f, "heldout_max_rel_error"), 0.0, 1e300);
  if (s.available && !per_material && std::isnan(s.scale)) f.child("scale").fail("an available fit needs a scale");
  return s;
}

std::vector<std::string> parse_list(const Field& f) {
  if (!f.node.IsSequence()) f.fail("expected a list of sample ids");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < f.node.size(); ++i) out.push_back(f.item(i).string());
  return out;
}

}  // namespace

std::string calibration_to_yaml(const CalibrationFile& file) {
  const CalibrationResult& r = file.result;
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::Comment("pliant calibration (docs/formats.md): planned Eq. 1 cost -> measured volume loss");
  out << YAML::BeginMap;
  out << YAML::Key << "format" << YAML::Value << kFormat;
  out << YAML::Key << "version" << YAML::Value << kVersion;
  out << YAML::Key << "scenario" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << file.scenario_name;
  out << YAML::Key << "variant" << YAML::Value << YAML::DoubleQuoted << file.scenario_variant;
  out << YAML::Key << "sha256" << YAML::Value << file.scenario_sha256;
  out << YAML::EndMap;
  out << YAML::Key << "unit" << YAML::Value << r.unit;
  out << YAML::Key << "method" << YAML::Value << to_string(r.method);
  out << YAML::Key << "scale" << YAML::Value;
  emit_number(out, r.scale);
  out << YAML::Key << "material_scales" << YAML::Value;
  emit_scales(out, r.material_scales);
  out << YAML::Key << "validator_settings" << YAML::Value << YAML::BeginMap;
  for (const auto& [k, v] : file.validator_settings) out << YAML::Key << k << YAML::Value << YAML::DoubleQuoted << v;
  out << YAML::EndMap;
  out << YAML::Key << "holdout_fraction" << YAML::Value << r.holdout_fraction;
  out << YAML::Key << "samples" << YAML::Value << YAML::Flow << YAML::BeginMap;
  out << YAML::Key << "total" << YAML::Value << r.samples;
  out << YAML::Key << "train" << YAML::Value << r.train_ids.size();
  out << YAML::Key << "heldout" << YAML::Value << r.heldout_ids.size();
  out << YAML::Key << "excluded" << YAML::Value << r.excluded.size();
  out << YAML::EndMap;
  out << YAML::Key << "split" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "train" << YAML::Value;
  emit_list(out, r.train_ids);
  out << YAML::Key << "heldout" << YAML::Value;
  emit_list(out, r.heldout_ids);
  out << YAML::EndMap;
  out << YAML::Key << "fits" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << to_string(CalibrationMethod::RatioMean) << YAML::Value;
  emit_fit(out, r.ratio_mean, false);
  out << YAML::Key << to_string(CalibrationMethod::TotalsLeastSquares) << YAML::Value;
  emit_fit(out, r.totals_least_squares, false);
  out << YAML::Key << to_string(CalibrationMethod::PerMaterial) << YAML::Value;
  emit_fit(out, r.per_material, true);
  out << YAML::EndMap;
  out << YAML::Key << "excluded" << YAML::Value << YAML::BeginSeq;
  for (const auto& e : r.excluded)
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "id" << YAML::Value << e.id << YAML::Key << "status"
        << YAML::Value << e.status << YAML::Key << "reason" << YAML::Value << YAML::DoubleQuoted << e.reason
        << YAML::EndMap;
  out << YAML::EndSeq;
  out << YAML::EndMap;
  if (!out.good()) throw Error(std::string("calibration: cannot write YAML: ") + out.GetLastError());
  return std::string(out.c_str()) + "\n";
}

CalibrationFile calibration_from_yaml(const std::string& text, const std::string& path) {
  const YAML::Node root = detail::load_yaml(text, path);
  Field top{root, path, ""};
  if (!root.IsDefined() || root.IsNull()) top.fail("the file is empty");
  top.expect_map({"format", "version", "scenario", "unit", "method", "scale", "material_scales", "validator_settings",
                  "holdout_fraction", "samples", "split", "fits", "excluded"});
  if (required(top, "format").string() != kFormat)
    top.child("format").fail("not a pliant calibration file (expected " + std::string(kFormat) + ")");
  if (required(top, "version").integer(0, 1000) != kVersion)
    top.child("version").fail("unsupported version (expected " + std::to_string(kVersion) + ")");
  CalibrationFile f;
  CalibrationResult& r = f.result;
  {
    Field s = required(top, "scenario");
    s.expect_map({"name", "variant", "sha256"});
    f.scenario_name = required(s, "name").string();
    Field v = present(s, "variant");
    f.scenario_variant = v.node.IsNull() ? std::string() : v.string();
    Field h = required(s, "sha256");
    f.scenario_sha256 = h.string();
    if (f.scenario_sha256.size() != 64 || f.scenario_sha256.find_first_not_of("0123456789abcdef") != std::string::npos)
      h.fail("expected 64 lower-case hex digits");
    f.lines["scenario.sha256"] = h.line();
    f.lines["scenario.variant"] = v.line();
  }
  r.unit = required(top, "unit").string();
  if (r.unit != "m^3") top.child("unit").fail("unknown unit '" + r.unit + "' (expected m^3)");
  {
    Field m = required(top, "method");
    try {
      r.method = calibration_method_from_string(m.string());
    } catch (const Error& e) {
      m.fail(e.what());
    }
  }
  r.scale = required(top, "scale").number(0.0, 1e30);
  r.material_scales = parse_scales(present(top, "material_scales"));
  if (r.method == CalibrationMethod::PerMaterial && r.material_scales.empty())
    top.child("material_scales").fail("method per_material needs at least one material scale");
  {
    Field vs = required(top, "validator_settings");
    if (!vs.node.IsMap()) vs.fail("expected a mapping of setting: value");
    f.lines["validator_settings"] = vs.line();
    for (const auto& kv : vs.node) {
      const std::string key = kv.first.as<std::string>();
      Field v = vs.child(key);
      if (f.validator_settings.count(key)) Field{kv.first, path, v.path}.fail("duplicate key");
      f.validator_settings[key] = v.string();
      f.lines["validator_settings." + key] = v.line();
    }
  }
  r.holdout_fraction = required(top, "holdout_fraction").number(0.0, 0.999999999);
  {
    Field s = required(top, "samples");
    s.expect_map({"total", "train", "heldout", "excluded"});
    r.samples = std::size_t(required(s, "total").integer(0, 1LL << 40));
    const auto train = required(s, "train").integer(0, 1LL << 40);
    const auto held = required(s, "heldout").integer(0, 1LL << 40);
    const auto excl = required(s, "excluded").integer(0, 1LL << 40);
    Field sp = required(top, "split");
    sp.expect_map({"train", "heldout"});
    r.train_ids = parse_list(required(sp, "train"));
    r.heldout_ids = parse_list(present(sp, "heldout"));
    if (std::size_t(train) != r.train_ids.size()) s.child("train").fail("does not match the length of split.train");
    if (std::size_t(held) != r.heldout_ids.size())
      s.child("heldout").fail("does not match the length of split.heldout");
    Field ex = present(top, "excluded");
    if (!ex.node.IsSequence()) ex.fail("expected a list of {id, status, reason}");
    for (std::size_t i = 0; i < ex.node.size(); ++i) {
      Field e = ex.item(i);
      e.expect_map({"id", "status", "reason"});
      ExcludedSample x;
      x.id = required(e, "id").string();
      x.status = required(e, "status").string();
      Field why = present(e, "reason");
      x.reason = why.node.IsNull() ? std::string() : why.string();
      r.excluded.push_back(x);
    }
    if (std::size_t(excl) != r.excluded.size()) s.child("excluded").fail("does not match the length of excluded");
    if (r.train_ids.size() + r.heldout_ids.size() + r.excluded.size() != r.samples)
      s.child("total").fail("is not train + heldout + excluded");
  }
  {
    Field fits = required(top, "fits");
    fits.expect_map({"ratio_mean", "totals_least_squares", "per_material"});
    r.ratio_mean = parse_fit(required(fits, "ratio_mean"), false);
    r.totals_least_squares = parse_fit(required(fits, "totals_least_squares"), false);
    r.per_material = parse_fit(required(fits, "per_material"), true);
    if (!r.fit(r.method).available) top.child("method").fail("the chosen fit is not available");
  }
  return f;
}

CalibrationFile read_calibration(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(path + ": file not found");
  return calibration_from_yaml(read_file(path), path);
}

std::string calibration_scenario_sha256(const ScenarioConfig& config) {
  std::string text = read_file(config.path);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw Error(config.path + ":" + std::to_string(e.mark.line + 1) + ": malformed YAML: " + e.msg);
  }
  if (root.IsMap()) {
    long long begin = -1, end = -1;
    for (const auto& kv : root) {
      const long long pos = kv.first.Mark().pos;
      if (begin >= 0 && end < 0 && pos > begin) end = pos;
      if (kv.first.IsScalar() && kv.first.Scalar() == "calibration") begin = pos;
    }
    if (begin >= 0) text.erase(std::size_t(begin), end < 0 ? std::string::npos : std::size_t(end - begin));
  }
  return scenario_content_sha256(config, text);
}

void check_calibration(const CalibrationFile& file, const std::string& path, const CalibrationTarget& target) {
  const auto where = [&](const std::string& key) {
    auto it = file.lines.find(key);
    return it != file.lines.end() && it->second > 0 ? path + ":" + std::to_string(it->second) : path;
  };
  if (file.scenario_sha256 != target.scenario_sha256)
    throw Error(format_error(where("scenario.sha256"), "scenario.sha256",
                             "calibration is for scenario '" + file.scenario_name + "' with hash " +
                                 file.scenario_sha256 + ", but " + target.scenario_path + " has hash " +
                                 target.scenario_sha256 + " (recalibrate with pliant calibrate)"));
  if (file.scenario_variant != target.variant)
    throw Error(format_error(
        where("scenario.variant"), "scenario.variant",
        "calibration is for variant '" + file.scenario_variant + "', planning uses '" + target.variant + "'"));
  // a differing value first (the likelier cause), then a setting only one side has
  for (const auto& [key, value] : target.validator_settings) {
    auto it = file.validator_settings.find(key);
    if (it != file.validator_settings.end() && it->second != value)
      throw Error(format_error(where("validator_settings." + key), "validator_settings." + key,
                               "calibrated with " + it->second + ", the scenario's validator uses " + value));
  }
  for (const auto& [key, value] : target.validator_settings)
    if (!file.validator_settings.count(key))
      throw Error(format_error(where("validator_settings"), "validator_settings." + key,
                               "missing in the calibration; the scenario's validator uses " + value));
  for (const auto& [key, value] : file.validator_settings)
    if (!target.validator_settings.count(key))
      throw Error(format_error(where("validator_settings." + key), "validator_settings." + key,
                               "calibrated with " + value + ", a setting the validator does not have"));
}

}  // namespace pliant::core
