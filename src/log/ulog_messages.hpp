#pragma once
// The PX4 ULog message stream (docs/formats.md, "PX4 ULog"): the 16-byte header, then messages
// of a 3-byte header (uint16 size, uint8 type) and their payload, little endian. The formats
// ('F') and subscriptions ('A') are read from the file itself; each data message ('D') is handed
// to the caller with its subscription, whose top-level fields are laid out from those formats.
// Nothing is allocated by a length the file declares beyond what the file holds: a message is at
// most 65535 bytes, and every field is checked to lie inside its message.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "log/log_format.hpp"

namespace jaia_aie::log::ulog {

enum class Type {
  kInt8,
  kUInt8,
  kInt16,
  kUInt16,
  kInt32,
  kUInt32,
  kInt64,
  kUInt64,
  kFloat,
  kDouble,
  kBool,
  kChar,
  kNested
};

/// A top-level field of a topic: a primitive (or an array of it), or a nested type.
struct Field {
  std::string name;
  Type type = Type::kNested;
  std::string type_name;  ///< as written ("float", "vehicle_attitude_s"...)
  std::size_t offset = 0, element_size = 0, count = 1;  ///< count > 1 for an array
};

/// One subscription ('A'): a topic instance and its layout.
struct Subscription {
  std::string topic;
  int multi_id = 0;
  std::uint16_t msg_id = 0;
  std::int64_t serial = 0;  ///< distinct for every 'A' message (an id may be subscribed again)
  std::vector<Field> fields;
  /// A data message's payload (after msg_id) holds min_size..max_size bytes: trailing padding
  /// fields may be left out (as PX4's logger does).
  std::size_t min_size = 0, max_size = 0;
  std::size_t timestamp_offset = 0;
  bool has_timestamp = false;  ///< a top-level uint64_t 'timestamp'
  // What was seen:
  std::int64_t messages = 0;
  std::uint64_t first_us = 0, last_us = 0, longest_gap_us = 0;

  /// The field called `name`, or nullptr.
  const Field* field(std::string_view name) const;
};

/// A logged text message ('L', 'C').
struct LoggedText {
  int level = 0;  ///< '0' (emergency) .. '7' (debug), as syslog
  std::uint64_t timestamp_us = 0;
  std::string text;
};

/// What the stream held besides the data: for `jaia-aie info` and the reader's notes.
struct Stats {
  int version = 0;
  std::uint64_t start_us = 0;  ///< the header's timestamp (µs since boot)
  std::int64_t formats = 0, parameters = 0, default_parameters = 0, syncs = 0;
  std::map<std::string, std::string> info;  ///< 'I' messages of text type: key -> value
  /// 'P' messages (int32_t or float): name -> the first value logged (the definitions section
  /// logs every parameter before the data; a later change is counted, not kept).
  std::map<std::string, double> parameter_values;
  std::int64_t multi_info = 0;
  std::int64_t dropouts = 0, dropout_ms = 0;
  std::int64_t logged_texts = 0;
  std::vector<LoggedText> warnings;    ///< logged texts of level warning or worse (the first 20)
  std::int64_t unknown_messages = 0;   ///< of a type this reader does not know (skipped)
  std::int64_t bad_data_messages = 0;  ///< of no subscription, or of the wrong size (skipped)
  std::int64_t corrupt_bytes = 0;      ///< skipped to find the next sync message
  bool appended = false;               ///< the flag bits declare appended data
  bool truncated = false;              ///< the file ends inside a message
  std::int64_t bytes = 0;
};

/// Reads a ULog stream to its end. Throws InputError "FILE: byte N: what" for what cannot be
/// read (a bad header, incompatible flag bits, a format that does not parse).
class Reader {
 public:
  using OnData = std::function<void(const Subscription&, std::string_view payload)>;
  explicit Reader(LogInput& input) : input_(input) {}

  /// Calls on_data for every data message whose size fits its subscription, in file order.
  void read(const OnData& on_data);

  const Stats& stats() const { return stats_; }
  /// Every subscription seen, in order of msg_id.
  std::vector<const Subscription*> subscriptions() const;

 private:
  [[noreturn]] void fail(std::int64_t offset, const std::string& what) const;
  bool fill(std::size_t need);  ///< at least `need` bytes from the cursor; false at the end
  void consume(std::size_t count);
  void read_header();
  void handle(char type, std::string_view payload, std::int64_t offset, const OnData& on_data);
  void flag_bits(std::string_view payload, std::int64_t offset);
  void format(std::string_view payload, std::int64_t offset);
  void add_logged(std::string_view payload, std::int64_t offset);
  void data(std::string_view payload, const OnData& on_data);
  void logged_text(std::string_view payload, bool tagged);
  void info(std::string_view payload);
  void parameter(std::string_view payload);
  bool resync();  ///< skips to the next sync message after a corrupt header
  std::size_t type_size(const std::string& name, int depth, std::int64_t offset);

  LogInput& input_;
  std::string buffer_;
  std::size_t cursor_ = 0;
  std::int64_t position_ = 0;  ///< file offset of buffer_[cursor_]
  bool at_end_ = false;
  Stats stats_;
  std::vector<std::uint64_t> appended_offsets_;  ///< ascending, still ahead
  /// Formats: name -> "type name;type name;..." (the text after ':').
  std::map<std::string, std::string> formats_;
  std::map<std::string, std::size_t> sizes_;  ///< memo of type_size
  std::map<std::uint16_t, Subscription> subscriptions_;
  std::int64_t subscriptions_added_ = 0;
};

/// A primitive's value as a double (char: its code); NaN for a nested type. `at` must hold
/// element_size bytes.
double value_at(Type type, const char* at);

/// The `index`-th element of `field` in `payload`; NaN if it lies outside the payload.
double field_value(const Field& field, std::string_view payload, std::size_t index = 0);

}  // namespace jaia_aie::log::ulog
