#include "log/columns.hpp"

#include <cmath>

#include "common/errors.hpp"
#include "log/units.hpp"

namespace jaia_aie::log {

namespace {

bool matches_suffix(const std::string& name, const std::string& suffix) {
  if (name == suffix) return true;
  return name.size() > suffix.size() &&
         name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0 &&
         (name[name.size() - suffix.size() - 1] == '/' ||
          // a full type name before it:
          // ".../goby.middleware.protobuf.gpsd.TimePositionVelocity/speed"
          name[name.size() - suffix.size() - 1] == '.');
}

// The configuration key that names each command source.
constexpr const char* kSourceKeys[kCommandSourceCount] = {
    "commands.throttle.pwm", "commands.rudder.pwm", "commands.skid_steer.left",
    "commands.skid_steer.right"};

double percent(double pwm, double neutral_us, double span_us, bool reversed) {
  const double pct = (pwm - neutral_us) / span_us * 100.0;
  return reversed ? -pct : pct;
}

}  // namespace

std::string ColumnMap::name_of(int field) const {
  const int c = column_of_field[static_cast<std::size_t>(field)];
  if (c >= 0) return names[static_cast<std::size_t>(c)];
  return std::string(kColumns[static_cast<std::size_t>(field)].name) + " (from config.commands)";
}

ForeignLayout foreign_layout(const Config& config) {
  ForeignLayout layout;
  const CommandMapping& commands = config.commands;
  if (commands.throttle) layout.command_columns[kThrottlePwm] = commands.throttle->pwm;
  if (commands.rudder) layout.command_columns[kRudderPwm] = commands.rudder->pwm;
  if (commands.skid_steer) {
    layout.command_columns[kLeftPwm] = commands.skid_steer->left;
    layout.command_columns[kRightPwm] = commands.skid_steer->right;
  }
  layout.units = config.units;
  return layout;
}

void derive_commands(const CommandMapping& commands,
                     const std::array<double, kCommandSourceCount>& pwm,
                     std::array<double, kFieldCount>& value) {
  if (const auto& c = commands.throttle)
    value[kThrottle] = percent(pwm[kThrottlePwm], c->neutral_us, c->span_us, c->reversed);
  if (const auto& c = commands.rudder)
    value[kRudder] = percent(pwm[kRudderPwm], c->neutral_us, c->span_us, c->reversed);
  if (const auto& s = commands.skid_steer) {
    const double left = percent(pwm[kLeftPwm], s->neutral_us, s->span_us, s->left_reversed);
    const double right = percent(pwm[kRightPwm], s->neutral_us, s->span_us, s->right_reversed);
    value[kThrottle] = 0.5 * (left + right);  // NaN when either is missing
    value[kRudder] = 0.5 * (s->rudder_reversed ? right - left : left - right);
  }
}

ColumnMap map_columns(std::vector<std::string> names,
                      const std::map<std::string, std::string>& user_mapping,
                      const ForeignLayout& layout, const std::string& file, std::int64_t line) {
  ColumnMap map;
  map.names = std::move(names);
  map.field_of_column.assign(map.names.size(), -1);
  auto& column_of_field = map.column_of_field;
  column_of_field.fill(-1);
  map.column_of_source.fill(-1);
  map.unit_factor.fill(1.0);
  for (const auto& [canonical, unit] : layout.units) {
    const int field = field_of(canonical);
    if (field >= 0) map.unit_factor[static_cast<std::size_t>(field)] = unit_factor(field, unit);
  }
  // 0. The command sources: their columns are not canonical fields, and the fields they feed
  // are not read from any other column.
  for (int source = 0; source < kCommandSourceCount; ++source) {
    const std::string& name = layout.command_columns[static_cast<std::size_t>(source)];
    if (name.empty()) continue;
    int found = -1;
    for (std::size_t c = 0; c < map.names.size() && found < 0; ++c)
      if (map.names[c] == name) found = static_cast<int>(c);
    if (found < 0)
      throw_input_error(file, line, 0,
                        std::string("config.") + kSourceKeys[source] + " names column '" + name +
                            "', which the header does not have");
    map.column_of_source[static_cast<std::size_t>(source)] = found;
    map.field_of_column[static_cast<std::size_t>(found)] = kFieldCount + source;
    map.derived[source == kRudderPwm ? kRudder : kThrottle] = true;
    if (source >= kLeftPwm) map.derived[kRudder] = true;
  }

  // 1. The user's mapping (canonical -> log column) wins.
  for (const auto& [canonical, log_name] : user_mapping) {
    const int field = field_of(canonical);
    if (field < 0) continue;  // the config parser only allows canonical names
    int found = -1;
    for (std::size_t c = 0; c < map.names.size() && found < 0; ++c)
      if (map.names[c] == log_name) found = static_cast<int>(c);
    if (found < 0)
      throw_input_error(file, line, 0,
                        "config.columns maps '" + canonical + "' to column '" + log_name +
                            "', which the header does not have");
    column_of_field[static_cast<std::size_t>(field)] = found;
  }
  auto take = [&](int field, std::size_t c) {
    if (column_of_field[static_cast<std::size_t>(field)] >= 0 || map.field_of_column[c] >= 0 ||
        map.derived[static_cast<std::size_t>(field)])
      return false;
    for (int other = 0; other < kFieldCount; ++other)
      if (column_of_field[static_cast<std::size_t>(other)] == static_cast<int>(c)) return false;
    column_of_field[static_cast<std::size_t>(field)] = static_cast<int>(c);
    return true;
  };
  // 2. Native canonical names.
  for (std::size_t c = 0; c < map.names.size(); ++c) {
    const int field = field_of(map.names[c]);
    if (field >= 0) take(field, c);
  }
  // 3. Jaia Data Vision names, by suffix in priority order.
  for (const auto& [field, suffixes] : jdv_suffixes()) {
    if (column_of_field[static_cast<std::size_t>(field)] >= 0) continue;
    bool matched = false;
    for (const auto& suffix : suffixes) {
      for (std::size_t c = 0; c < map.names.size() && !matched; ++c)
        if (matches_suffix(map.names[c], suffix) && take(field, c)) matched = true;
      if (matched) break;
    }
    if (matched) map.jdv = true;
  }
  // Only one clock: time_s wins over time_us.
  if (column_of_field[kTimeS] >= 0) column_of_field[kTimeUs] = -1;
  for (int field = 0; field < kFieldCount; ++field) {
    const int c = column_of_field[static_cast<std::size_t>(field)];
    if (c >= 0) map.field_of_column[static_cast<std::size_t>(c)] = field;
  }
  return map;
}

}  // namespace jaia_aie::log
