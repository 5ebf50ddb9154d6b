#pragma once
// ArduPilot DataFlash (.bin) framing and field decoding (docs/formats.md, "ArduPilot
// DataFlash"): messages `A3 95 <type>` followed by a body whose layout the file itself declares
// in FMT messages (type 128). Nothing about a message but FMT's own layout is assumed: field
// types change between firmware versions. Streaming: the buffer holds at most a few messages,
// each at most 255 bytes (FMT's length is one byte).
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace jaia_aie::log::dataflash {

/// One message type as its FMT declares it.
struct Format {
  std::string name;                 ///< "GPS", "ATT", ...
  std::string types;                ///< the format characters ("QBIHBcLLeffffB")
  std::vector<std::string> labels;  ///< the column names, parallel to `types`
  std::vector<int> offsets;         ///< each field's offset in the message (header included)
  int length = 0;                   ///< the whole message, its 3-byte header included
  bool defined = false;

  /// The index of the field labelled `label`; -1 if there is none.
  int field(std::string_view label) const;
};

/// The size in bytes of a format character, or 0 for one that ArduPilot does not define.
int field_size(char type);

/// The RCOU output channels (C1..C14) and the SERVOn_FUNCTION values the reader gives a role
/// (ArduPilot's SRV_Channel output functions).
inline constexpr int kRcouChannels = 14;
enum ServoFunction : int {
  kServoGroundSteering = 26,
  kServoThrottle = 70,
  kServoThrottleLeft = 73,
  kServoThrottleRight = 74,
};

/// "SERVO12_TRIM" -> channel 12 and "TRIM"; false for another parameter or a channel beyond
/// kRcouChannels.
bool servo_parameter(std::string_view name, int& channel, std::string_view& what);
/// A SERVOn_FUNCTION value's name ("throttle", "ground steering", "motor 3", ...); "" for one
/// not named here.
std::string servo_function_name(int function);

/// What the decoder skipped (docs/formats.md; summary.json "skipped").
struct SkipCounts {
  std::int64_t lost_sync = 0;          ///< places where bytes between messages were skipped
  std::int64_t bytes_skipped = 0;      ///< bytes skipped to find the next A3 95
  std::int64_t unknown_type = 0;       ///< headers of a type no FMT had declared
  std::int64_t bad_format = 0;         ///< FMT messages whose length disagrees with their types
  std::int64_t truncated_bytes = 0;    ///< an incomplete last message
  std::int64_t first_bad_offset = -1;  ///< byte offset of the first problem (-1: none)
};

class Decoder {
 public:
  using Read = std::function<std::size_t(char*, std::size_t)>;
  explicit Decoder(Read read);

  /// The next complete message of a declared type other than FMT (FMTs are taken in on the
  /// way); false at the end of the input. The message stays valid until the next call.
  bool next();
  std::uint8_t type() const { return type_; }
  const Format& format() const { return formats_[type_]; }
  const Format& format_of(std::uint8_t type) const { return formats_[type]; }
  /// The byte offset of the current message in the input.
  std::int64_t offset() const { return message_offset_; }
  /// Field `index` of the current message as a number, scaled as its format character says
  /// (c, C, e, E: / 100; L: / 1e7 degrees, divided as pymavlink does: the nearest double to the
  /// decimal value); NaN for a text field.
  double number(int index) const;
  /// Field `index` as text (n, N, Z), without trailing NULs.
  std::string_view text(int index) const;
  /// The message's time in µs on the autopilot's boot clock: its TimeUS, or TimeMS × 1000;
  /// false if it has neither.
  bool boot_time_us(std::int64_t& time_us) const;
  const SkipCounts& skipped() const { return skipped_; }
  std::int64_t bytes() const { return consumed_; }

 private:
  bool fill(std::size_t needed);
  void skip_to_sync();
  void note_bad(std::int64_t offset) {
    if (skipped_.first_bad_offset < 0) skipped_.first_bad_offset = offset;
  }
  void define(const unsigned char* fmt);

  Read read_;
  std::vector<unsigned char> buffer_;
  std::size_t begin_ = 0, end_ = 0;  ///< the unread bytes: buffer_[begin_, end_)
  bool at_end_ = false;
  std::int64_t consumed_ = 0;  ///< bytes before buffer_[begin_]
  std::array<Format, 256> formats_;
  std::array<int, 256> time_field_{};  ///< TimeUS or TimeMS index per type; -1 none
  std::array<bool, 256> time_in_ms_{};
  std::uint8_t type_ = 0;
  const unsigned char* message_ = nullptr;
  std::int64_t message_offset_ = 0;
  SkipCounts skipped_;
};

}  // namespace jaia_aie::log::dataflash
