// planner.cpp — ParamSet parsing/validation and the process-wide planner registry.
#include "pliant/core/planner.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <sstream>

#include "pliant/core/error.h"
#include "pliant/core/text.h"

namespace pliant::core {

const char* to_string(PlanStatus s) {
  switch (s) {
    case PlanStatus::Solved:
      return "solved";
    case PlanStatus::Timeout:
      return "timeout";
    case PlanStatus::IterationLimit:
      return "iteration_limit";
    case PlanStatus::NoPath:
      return "no_path";
    case PlanStatus::InvalidStart:
      return "invalid_start";
    case PlanStatus::InvalidGoal:
      return "invalid_goal";
  }
  return "?";
}

PlanStatus plan_status_from_string(const std::string& s) {
  for (PlanStatus v : {PlanStatus::Solved, PlanStatus::Timeout, PlanStatus::IterationLimit, PlanStatus::NoPath,
                       PlanStatus::InvalidStart, PlanStatus::InvalidGoal})
    if (s == to_string(v)) return v;
  throw Error("unknown status '" + s + "'");
}

namespace {
std::string fmt_double(double v) {
  std::ostringstream os;
  os.precision(15);
  os << v;
  return os.str();
}
}  // namespace

void ParamSet::declare_double(const std::string& name, double* target, double def, double lo, double hi,
                              const std::string& description) {
  *target = def;
  info_.push_back({name, "double", fmt_double(def), fmt_double(lo) + ":" + fmt_double(hi), description});
  const std::string owner = owner_;
  entries_[name] = {[=](const std::string& v) {
                      double x = 0;
                      if (!parse_double(v, x))
                        throw Error(format_error(owner, name, "expected a number, got '" + v + "'"));
                      if (!std::isfinite(x)) throw Error(format_error(owner, name, "must be finite, got '" + v + "'"));
                      if (x < lo || x > hi)
                        throw Error(format_error(
                            owner, name, "out of range [" + fmt_double(lo) + ", " + fmt_double(hi) + "], got " + v));
                      *target = x;
                    },
                    [=]() { return fmt_double(*target); }};
}

void ParamSet::declare_int(const std::string& name, long long* target, long long def, long long lo, long long hi,
                           const std::string& description) {
  *target = def;
  info_.push_back({name, "int", std::to_string(def), std::to_string(lo) + ":" + std::to_string(hi), description});
  const std::string owner = owner_;
  entries_[name] = {
      [=](const std::string& v) {
        long long x = 0;
        if (!parse_int(v, x)) throw Error(format_error(owner, name, "expected an integer, got '" + v + "'"));
        if (x < lo || x > hi)
          throw Error(format_error(owner, name,
                                   "out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + v));
        *target = x;
      },
      [=]() { return std::to_string(*target); }};
}

void ParamSet::declare_bool(const std::string& name, bool* target, bool def, const std::string& description) {
  *target = def;
  info_.push_back({name, "bool", def ? "true" : "false", "true|false", description});
  const std::string owner = owner_;
  entries_[name] = {[=](const std::string& v) {
                      if (v == "true" || v == "1" || v == "yes")
                        *target = true;
                      else if (v == "false" || v == "0" || v == "no")
                        *target = false;
                      else
                        throw Error(format_error(owner, name, "expected true or false, got '" + v + "'"));
                    },
                    [=]() { return std::string(*target ? "true" : "false"); }};
}

void ParamSet::declare_choice(const std::string& name, std::string* target, const std::string& def,
                              const std::vector<std::string>& choices, const std::string& description) {
  *target = def;
  std::string range;
  for (const auto& c : choices) range += (range.empty() ? "" : "|") + c;
  info_.push_back({name, "string", def, range, description});
  const std::string owner = owner_;
  entries_[name] = {[=](const std::string& v) {
                      if (std::find(choices.begin(), choices.end(), v) == choices.end())
                        throw Error(format_error(owner, name, "expected one of " + range + ", got '" + v + "'"));
                      *target = v;
                    },
                    [=]() { return *target; }};
}

void ParamSet::set(const std::string& name, const std::string& value) {
  auto it = entries_.find(name);
  if (it == entries_.end()) {
    std::string known;
    for (const auto& i : info_) known += (known.empty() ? "" : ", ") + i.name;
    throw Error(format_error(owner_, name, "unknown parameter (known: " + (known.empty() ? "none" : known) + ")"));
  }
  it->second.set(value);
}

bool ParamSet::has(const std::string& name) const { return entries_.count(name) != 0; }

std::string ParamSet::get(const std::string& name) const {
  auto it = entries_.find(name);
  if (it == entries_.end()) throw Error(format_error(owner_, name, "unknown parameter"));
  return it->second.get();
}

std::vector<std::pair<std::string, std::string>> ParamSet::values() const {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& i : info_) out.emplace_back(i.name, get(i.name));
  return out;
}

namespace {
std::mutex& registry_mutex() {
  static std::mutex m;
  return m;
}
std::map<std::string, PlannerInfo>& registry() {
  static std::map<std::string, PlannerInfo> r;
  return r;
}
}  // namespace

void register_planner(PlannerInfo info) {
  std::lock_guard<std::mutex> lock(registry_mutex());
  registry()[info.name] = std::move(info);
}

std::vector<PlannerInfo> registered_planners() {
  std::lock_guard<std::mutex> lock(registry_mutex());
  std::vector<PlannerInfo> out;
  for (const auto& kv : registry()) out.push_back(kv.second);
  return out;
}

std::unique_ptr<Planner> create_planner(const std::string& name, const std::map<std::string, std::string>& params) {
  PlannerInfo info;
  {
    std::lock_guard<std::mutex> lock(registry_mutex());
    auto it = registry().find(name);
    if (it == registry().end()) {
      std::string known;
      for (const auto& kv : registry()) known += (known.empty() ? "" : ", ") + kv.first;
      throw Error(format_error("planner", name, "unknown planner (known: " + (known.empty() ? "none" : known) + ")"));
    }
    info = it->second;
  }
  std::unique_ptr<Planner> p = info.factory();
  for (const auto& [k, v] : params) p->params().set(k, v);
  return p;
}

}  // namespace pliant::core
