// settings_table.h — the rows of the setting table (settings.cpp) for the other parts of the library
// that print settings (the result JSON). Not installed.
#pragma once

#include <string>
#include <variant>
#include <vector>

#include "pliant/sim_validator/replay.h"

namespace pliant::sim_validator::detail {

/// One ReplayConfig field: name, unit, meaning, numeric range (ignored for bool/choice), member.
struct Field {
  const char* name;
  const char* unit;
  const char* doc;
  double lo, hi;
  std::variant<double ReplayConfig::*, int ReplayConfig::*, std::size_t ReplayConfig::*, bool ReplayConfig::*,
               WorldKind ReplayConfig::*>
      member;
};

const std::vector<Field>& fields();
/// "number" | "integer" | "bool" | "choice"
const char* type_of(const Field& f);
/// The field's value as text that parses back to the same value.
std::string text_of(const Field& f, const ReplayConfig& c);
/// Shortest "%g" form of v that reads back as v.
std::string shortest(double v);

}  // namespace pliant::sim_validator::detail
