#pragma once
// Which log column holds which canonical field (log/schema.hpp): the user's `columns` mapping
// first, then the native names, then the Jaia Data Vision suffixes in priority order.
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "log/schema.hpp"

namespace jaia_aie::log {

/// The columns a `commands` mapping reads (config/config.hpp): pulse widths, not canonical fields.
enum CommandSource : int { kThrottlePwm, kRudderPwm, kLeftPwm, kRightPwm, kCommandSourceCount };

struct ColumnMap {
  std::vector<std::string> names;                // the header's names, trimmed
  std::vector<int> field_of_column;              // Field, or -1 for an ignored column
  std::array<int, kFieldCount> column_of_field;  // 0-based column, or -1 when absent
  bool jdv = false;                              // some field matched by a JDV suffix
  /// The column of each command source (-1: none); in field_of_column as kFieldCount + source.
  std::array<int, kCommandSourceCount> column_of_source;
  /// Fields computed from command sources (throttle_pct, rudder_pct), not read from a column.
  std::array<bool, kFieldCount> derived{};
  /// Each field's factor from the log's unit to the canonical one (config `units`).
  std::array<double, kFieldCount> unit_factor;
  bool has(int field) const {
    return column_of_field[static_cast<std::size_t>(field)] >= 0 ||
           derived[static_cast<std::size_t>(field)];
  }
  /// The name a message gives `field`: its column, or "throttle_pct (from config.commands)".
  std::string name_of(int field) const;
};

/// The mapped command sources and units of `config` (`columns` as map_columns' user_mapping).
struct ForeignLayout {
  std::array<std::string, kCommandSourceCount> command_columns;  // "" when not mapped
  std::map<std::string, std::string> units;                      // canonical -> unit
};

/// The command columns and units of a configuration.
ForeignLayout foreign_layout(const Config& config);

/// `value`'s throttle_pct and rudder_pct from the row's pulse widths (`pwm`, by CommandSource;
/// NaN where missing), as `commands` says.
void derive_commands(const CommandMapping& commands,
                     const std::array<double, kCommandSourceCount>& pwm,
                     std::array<double, kFieldCount>& value);

/// Maps the header `names`. Only one clock is used: time_s wins over time_us. Throws InputError
/// at FILE:LINE when the user's mapping names a column the header does not have.
/// `layout`'s command columns must be in the header (else InputError naming the key); its
/// units set unit_factor.
ColumnMap map_columns(std::vector<std::string> names,
                      const std::map<std::string, std::string>& user_mapping,
                      const ForeignLayout& layout, const std::string& file, std::int64_t line);

}  // namespace jaia_aie::log
