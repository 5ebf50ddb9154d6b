// DataFlash framing: find `A3 95`, take FMT messages in, hand out the others (format characters
// and their sizes as ArduPilot's LogStructure.h defines them; docs/formats.md lists them).
#include "log/dataflash_decoder.hpp"

#include <cmath>
#include <cstring>
#include <limits>

namespace jaia_aie::log::dataflash {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__,
              "DataFlash is little-endian; this decoder reads fields with memcpy");

namespace {

constexpr unsigned char kSync1 = 0xA3, kSync2 = 0x95;
constexpr std::uint8_t kFmtType = 128;
/// FMT's own layout: type B, length B, name n, format N, labels Z, after the 3-byte header.
constexpr int kFmtLength = 3 + 1 + 1 + 4 + 16 + 64;
constexpr std::size_t kBufferBytes = 1 << 16;

template <typename T>
T load(const unsigned char* at) {
  T value;
  std::memcpy(&value, at, sizeof value);
  return value;
}

/// IEEE half precision ('g') to double.
double half_to_double(std::uint16_t h) {
  const int exponent = (h >> 10) & 0x1f;
  const double mantissa = h & 0x3ff;
  const double sign = (h & 0x8000) != 0 ? -1.0 : 1.0;
  if (exponent == 0) return sign * std::ldexp(mantissa, -24);
  if (exponent == 31)
    return mantissa == 0 ? sign * std::numeric_limits<double>::infinity()
                         : std::numeric_limits<double>::quiet_NaN();
  return sign * std::ldexp(mantissa + 1024.0, exponent - 25);
}

std::string_view trimmed_text(const unsigned char* at, std::size_t size) {
  const char* text = reinterpret_cast<const char*>(at);
  std::size_t n = 0;
  while (n < size && text[n] != '\0') ++n;
  return {text, n};
}

}  // namespace

int field_size(char type) {
  switch (type) {
    case 'b':
    case 'B':
    case 'M':
      return 1;
    case 'h':
    case 'H':
    case 'c':
    case 'C':
    case 'g':
      return 2;
    case 'i':
    case 'I':
    case 'e':
    case 'E':
    case 'L':
    case 'f':
    case 'n':
      return 4;
    case 'd':
    case 'q':
    case 'Q':
      return 8;
    case 'N':
      return 16;
    case 'Z':
    case 'a':
      return 64;
    default:
      return 0;
  }
}

bool servo_parameter(std::string_view name, int& channel, std::string_view& what) {
  if (name.rfind("SERVO", 0) != 0) return false;
  std::size_t i = 5;
  channel = 0;
  while (i < name.size() && name[i] >= '0' && name[i] <= '9' && channel < 100)
    channel = channel * 10 + (name[i++] - '0');
  if (i == 5 || i >= name.size() || name[i] != '_') return false;
  what = name.substr(i + 1);
  return channel >= 1 && channel <= kRcouChannels;
}

std::string servo_function_name(int function) {
  // ArduPilot's SRV_Channel output functions: motors 1-8 are 33-40, 9-12 are 82-85; RC input n
  // passed through is 50 + n.
  if (function >= 33 && function <= 40) return "motor " + std::to_string(function - 32);
  if (function >= 82 && function <= 85) return "motor " + std::to_string(function - 73);
  if (function >= 51 && function <= 66) return "RC input " + std::to_string(function - 50);
  switch (function) {
    case 1:
      return "RC passthrough";
    case kServoGroundSteering:
      return "ground steering";
    case kServoThrottle:
      return "throttle";
    case kServoThrottleLeft:
      return "throttle left";
    case kServoThrottleRight:
      return "throttle right";
    default:
      return "";
  }
}

int Format::field(std::string_view label) const {
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (labels[i] == label) return static_cast<int>(i);
  return -1;
}

Decoder::Decoder(Read read) : read_(std::move(read)), buffer_(kBufferBytes) {
  time_field_.fill(-1);
}

bool Decoder::fill(std::size_t needed) {
  while (end_ - begin_ < needed) {
    if (at_end_) return false;
    if (begin_ > 0) {  // keep the unread bytes at the front
      std::memmove(buffer_.data(), buffer_.data() + begin_, end_ - begin_);
      consumed_ += static_cast<std::int64_t>(begin_);
      end_ -= begin_;
      begin_ = 0;
    }
    const std::size_t got =
        read_(reinterpret_cast<char*>(buffer_.data() + end_), buffer_.size() - end_);
    if (got == 0) at_end_ = true;
    end_ += got;
  }
  return true;
}

void Decoder::skip_to_sync() {
  note_bad(consumed_ + static_cast<std::int64_t>(begin_));
  ++skipped_.lost_sync;
  ++begin_;
  ++skipped_.bytes_skipped;
  for (;;) {
    while (begin_ + 1 < end_) {
      if (buffer_[begin_] == kSync1 && buffer_[begin_ + 1] == kSync2) return;
      ++begin_;
      ++skipped_.bytes_skipped;
    }
    if (!fill(2)) {
      skipped_.bytes_skipped += static_cast<std::int64_t>(end_ - begin_);
      begin_ = end_;
      return;
    }
  }
}

void Decoder::define(const unsigned char* fmt) {
  const std::uint8_t type = fmt[3];
  const int length = fmt[4];
  Format format;
  format.name = std::string(trimmed_text(fmt + 5, 4));
  format.types = std::string(trimmed_text(fmt + 9, 16));
  const std::string_view labels = trimmed_text(fmt + 25, 64);
  std::size_t start = 0;
  while (start <= labels.size() && !labels.empty()) {
    const std::size_t comma = std::min(labels.find(',', start), labels.size());
    format.labels.emplace_back(labels.substr(start, comma - start));
    start = comma + 1;
  }
  int offset = 3;
  bool ok =
      type != kFmtType && !format.types.empty() && format.labels.size() == format.types.size();
  for (const char c : format.types) {
    const int size = field_size(c);
    ok = ok && size > 0;
    format.offsets.push_back(offset);
    offset += size;
  }
  if (type == kFmtType) return;  // FMT's own layout is fixed
  if (!ok || offset != length) {
    note_bad(consumed_ + static_cast<std::int64_t>(begin_));
    ++skipped_.bad_format;
    formats_[type] = Format{};
    return;
  }
  format.length = length;
  format.defined = true;
  int time = format.field("TimeUS");
  time_in_ms_[type] = time < 0 && format.field("TimeMS") >= 0;
  if (time < 0) time = format.field("TimeMS");
  time_field_[type] = time;
  formats_[type] = std::move(format);
}

bool Decoder::next() {
  for (;;) {
    if (!fill(3)) {
      skipped_.truncated_bytes += static_cast<std::int64_t>(end_ - begin_);
      if (end_ > begin_) note_bad(consumed_ + static_cast<std::int64_t>(begin_));
      begin_ = end_;
      return false;
    }
    if (buffer_[begin_] != kSync1 || buffer_[begin_ + 1] != kSync2) {
      skip_to_sync();
      continue;
    }
    const std::uint8_t type = buffer_[begin_ + 2];
    const std::size_t length =
        type == kFmtType ? kFmtLength : static_cast<std::size_t>(formats_[type].length);
    if (type != kFmtType && !formats_[type].defined) {
      note_bad(consumed_ + static_cast<std::int64_t>(begin_));
      ++skipped_.unknown_type;
      skip_to_sync();
      --skipped_.lost_sync;  // counted as an unknown type, not as lost sync
      continue;
    }
    if (!fill(length)) {
      note_bad(consumed_ + static_cast<std::int64_t>(begin_));
      skipped_.truncated_bytes += static_cast<std::int64_t>(end_ - begin_);
      begin_ = end_;
      return false;
    }
    const unsigned char* message = buffer_.data() + begin_;
    if (type == kFmtType) {
      define(message);
      begin_ += length;
      continue;
    }
    type_ = type;
    message_ = message;
    message_offset_ = consumed_ + static_cast<std::int64_t>(begin_);
    begin_ += length;
    return true;
  }
}

double Decoder::number(int index) const {
  const Format& format = formats_[type_];
  const unsigned char* at = message_ + format.offsets[static_cast<std::size_t>(index)];
  switch (format.types[static_cast<std::size_t>(index)]) {
    case 'b':
      return load<std::int8_t>(at);
    case 'B':
    case 'M':
      return load<std::uint8_t>(at);
    case 'h':
      return load<std::int16_t>(at);
    case 'H':
      return load<std::uint16_t>(at);
    case 'i':
      return load<std::int32_t>(at);
    case 'I':
      return load<std::uint32_t>(at);
    case 'q':
      return static_cast<double>(load<std::int64_t>(at));
    case 'Q':
      return static_cast<double>(load<std::uint64_t>(at));
    case 'f':
      return static_cast<double>(load<float>(at));
    case 'd':
      return load<double>(at);
    case 'g':
      return half_to_double(load<std::uint16_t>(at));
    case 'c':
      return load<std::int16_t>(at) / 100.0;
    case 'C':
      return load<std::uint16_t>(at) / 100.0;
    case 'e':
      return load<std::int32_t>(at) / 100.0;
    case 'E':
      return load<std::uint32_t>(at) / 100.0;
    case 'L':
      return load<std::int32_t>(at) / 1e7;
    default:
      return std::numeric_limits<double>::quiet_NaN();
  }
}

std::string_view Decoder::text(int index) const {
  const Format& format = formats_[type_];
  const char type = format.types[static_cast<std::size_t>(index)];
  if (type != 'n' && type != 'N' && type != 'Z') return {};
  return trimmed_text(message_ + format.offsets[static_cast<std::size_t>(index)],
                      static_cast<std::size_t>(field_size(type)));
}

bool Decoder::boot_time_us(std::int64_t& time_us) const {
  const int index = time_field_[type_];
  if (index < 0) return false;
  const Format& format = formats_[type_];
  const unsigned char* at = message_ + format.offsets[static_cast<std::size_t>(index)];
  switch (format.types[static_cast<std::size_t>(index)]) {
    case 'Q': {  // beyond 2^63 µs is no boot time
      const std::uint64_t raw = load<std::uint64_t>(at);
      if (raw > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) return false;
      time_us = static_cast<std::int64_t>(raw);
      break;
    }
    case 'q':
      time_us = load<std::int64_t>(at);
      break;
    case 'I':
      time_us = load<std::uint32_t>(at);
      break;
    case 'i':
      time_us = load<std::int32_t>(at);
      break;
    default:
      return false;
  }
  if (time_us < 0) return false;
  if (time_in_ms_[type_]) {
    if (time_us > std::numeric_limits<std::int64_t>::max() / 1000) return false;
    time_us *= 1000;
  }
  return true;
}

}  // namespace jaia_aie::log::dataflash
