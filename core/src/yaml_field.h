// yaml_field.h — (private to pliant::core) a YAML node with the file and key path it came from, for
// strict parsing with one-line errors "FILE:LINE: key.path: problem". Used by the scenario parser and
// the calibration file parser.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cmath>
#include <set>
#include <sstream>
#include <string>

#include "pliant/core/error.h"

namespace pliant::core::detail {

/// A YAML node with the file and key path it came from, for error messages.
struct Field {
  /// 1-based line of the node (0 when unknown).
  int line() const { return node.IsDefined() && node.Mark().line >= 0 ? node.Mark().line + 1 : 0; }

  YAML::Node node;
  std::string file;
  std::string path;

  [[noreturn]] void fail(const std::string& message) const {
    std::string where = file;
    if (node.IsDefined() && node.Mark().line >= 0) where += ":" + std::to_string(node.Mark().line + 1);
    throw Error(format_error(where, path.empty() ? std::string("(top level)") : path, message));
  }
  std::string text() const {
    if (!node.IsDefined() || node.IsNull()) return "null";
    if (node.IsScalar()) return node.Scalar();
    std::ostringstream os;
    os << YAML::Dump(node);
    std::string s = os.str();
    for (char& c : s)
      if (c == '\n') c = ' ';
    return s;
  }
  Field child(const std::string& key) const { return Field{node[key], file, path.empty() ? key : path + "." + key}; }
  Field item(std::size_t i) const { return Field{node[i], file, path + "[" + std::to_string(i) + "]"}; }
  bool has(const std::string& key) const { return node.IsMap() && node[key].IsDefined() && !node[key].IsNull(); }

  void expect_map(const std::set<std::string>& allowed) const {
    if (!node.IsMap()) fail("expected a mapping, got '" + text() + "'");
    std::set<std::string> seen;
    for (const auto& kv : node) {
      const std::string key = kv.first.as<std::string>();
      const Field f{kv.first, file, path.empty() ? key : path + "." + key};
      if (!allowed.count(key)) f.fail("unknown key");
      if (!seen.insert(key).second) f.fail("duplicate key");  // YAML would silently keep the first
    }
  }
  double number(double lo, double hi, bool allow_inf = false) const {
    if (!node.IsDefined() || node.IsNull()) fail("missing value");
    if (!node.IsScalar()) fail("expected a number, got '" + text() + "'");
    double v;
    try {
      v = node.as<double>();
    } catch (const YAML::Exception&) {
      fail("expected a number, got '" + text() + "'");
    }
    if (std::isnan(v)) fail("NaN is not allowed here");
    if (std::isinf(v) && !allow_inf) fail("must be finite, got '" + text() + "'");
    if (v < lo || v > hi) {
      std::ostringstream os;
      os << "out of range [" << lo << ", " << hi << "], got " << text();
      fail(os.str());
    }
    return v;
  }
  long long integer(long long lo, long long hi) const {
    const double v = number(double(lo), double(hi));
    if (v != std::floor(v)) fail("expected an integer, got '" + text() + "'");
    return (long long)v;
  }
  std::string string() const {
    if (!node.IsDefined() || node.IsNull()) fail("missing value");
    if (!node.IsScalar()) fail("expected a string, got '" + text() + "'");
    return node.Scalar();
  }
  Eigen::Vector3d vec3(double lo, double hi) const {
    if (!node.IsSequence() || node.size() != 3) fail("expected a list of 3 numbers, got '" + text() + "'");
    return {item(0).number(lo, hi), item(1).number(lo, hi), item(2).number(lo, hi)};
  }
};

/// The child `key` of `parent`, which must be present (else "required key is missing").
inline Field required(const Field& parent, const std::string& key) {
  Field f = parent.child(key);
  if (!parent.has(key)) {
    Field{parent.node, parent.file, f.path}.fail("required key is missing");
  }
  return f;
}

/// Parse YAML text; a syntax error becomes one "FILE:LINE:COL: malformed YAML: …" Error.
inline YAML::Node load_yaml(const std::string& text, const std::string& path) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw Error(path + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                ": malformed YAML: " + e.msg);
  }
}

}  // namespace pliant::core::detail
