#include "log/ulog_messages.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include "common/errors.hpp"

namespace jaia_aie::log::ulog {

namespace {

constexpr std::size_t kHeaderBytes = 16, kMessageHeaderBytes = 3;
constexpr std::size_t kLargestPayload = 65535;  // a uint16 msg_size
constexpr int kDeepestNesting = 16;             // PX4's topics nest two or three levels
constexpr std::size_t kWarningsKept = 20;
constexpr unsigned char kSyncMagic[8] = {0x2F, 0x73, 0x13, 0x20, 0x25, 0x0C, 0xBB, 0x12};
constexpr std::size_t kReadChunk = 1 << 18;

struct Primitive {
  const char* name;
  Type type;
  std::size_t size;
};
constexpr Primitive kPrimitives[] = {
    {"int8_t", Type::kInt8, 1},     {"uint8_t", Type::kUInt8, 1},   {"int16_t", Type::kInt16, 2},
    {"uint16_t", Type::kUInt16, 2}, {"int32_t", Type::kInt32, 4},   {"uint32_t", Type::kUInt32, 4},
    {"int64_t", Type::kInt64, 8},   {"uint64_t", Type::kUInt64, 8}, {"float", Type::kFloat, 4},
    {"double", Type::kDouble, 8},   {"bool", Type::kBool, 1},       {"char", Type::kChar, 1},
};

const Primitive* primitive(std::string_view name) {
  for (const Primitive& p : kPrimitives)
    if (name == p.name) return &p;
  return nullptr;
}

template <typename T>
T load(const char* at) {
  T value;
  std::memcpy(&value, at, sizeof value);  // ULog is little endian, as every host we build for
  return value;
}

/// One "type name" item of a format: its type's name, array length (1 if none) and name.
struct Declared {
  std::string type, name;
  std::size_t count = 1;
};

/// The fields of a format's text ("type name;type[n] name;..."); false if one does not parse.
bool parse_declarations(std::string_view text, std::vector<Declared>& out) {
  out.clear();
  while (!text.empty()) {
    const std::size_t end = std::min(text.find(';'), text.size());
    const std::string_view item = text.substr(0, end);
    text.remove_prefix(std::min(end + 1, text.size()));
    if (item.empty()) continue;
    const std::size_t space = item.find(' ');
    if (space == std::string_view::npos || space == 0 || space + 1 >= item.size()) return false;
    Declared d;
    std::string_view type = item.substr(0, space);
    d.name = std::string(item.substr(space + 1));
    const std::size_t bracket = type.find('[');
    if (bracket != std::string_view::npos) {
      if (type.back() != ']' || bracket + 2 >= type.size()) return false;
      std::size_t n = 0;
      for (const char c : type.substr(bracket + 1, type.size() - bracket - 2)) {
        if (c < '0' || c > '9' || n > kLargestPayload) return false;
        n = n * 10 + static_cast<std::size_t>(c - '0');
      }
      if (n == 0 || n > kLargestPayload) return false;
      d.count = n;
      type = type.substr(0, bracket);
    }
    d.type = std::string(type);
    out.push_back(std::move(d));
  }
  return true;
}

std::string printable(std::string_view text) {
  std::string out;
  for (const char c : text.substr(0, 80)) out += (c >= 32 && c < 127) ? c : '?';
  return out;
}

}  // namespace

const Field* Subscription::field(std::string_view name) const {
  for (const Field& f : fields)
    if (f.name == name) return &f;
  return nullptr;
}

double value_at(Type type, const char* at) {
  switch (type) {
    case Type::kInt8:
      return load<std::int8_t>(at);
    case Type::kUInt8:
      return load<std::uint8_t>(at);
    case Type::kInt16:
      return load<std::int16_t>(at);
    case Type::kUInt16:
      return load<std::uint16_t>(at);
    case Type::kInt32:
      return load<std::int32_t>(at);
    case Type::kUInt32:
      return load<std::uint32_t>(at);
    case Type::kInt64:
      return static_cast<double>(load<std::int64_t>(at));
    case Type::kUInt64:
      return static_cast<double>(load<std::uint64_t>(at));
    case Type::kFloat:
      return static_cast<double>(load<float>(at));
    case Type::kDouble:
      return load<double>(at);
    case Type::kBool:
      return load<std::uint8_t>(at) != 0 ? 1.0 : 0.0;
    case Type::kChar:
      return static_cast<unsigned char>(*at);
    case Type::kNested:
      break;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

double field_value(const Field& field, std::string_view payload, std::size_t index) {
  if (index >= field.count) return std::numeric_limits<double>::quiet_NaN();
  const std::size_t at = field.offset + index * field.element_size;
  if (at + field.element_size > payload.size()) return std::numeric_limits<double>::quiet_NaN();
  return value_at(field.type, payload.data() + at);
}

std::vector<const Subscription*> Reader::subscriptions() const {
  std::vector<const Subscription*> out;
  for (const auto& [id, s] : subscriptions_) out.push_back(&s);
  return out;
}

void Reader::fail(std::int64_t offset, const std::string& what) const {
  throw InputError(input_.name() + ": byte " + std::to_string(offset) + ": " + what);
}

bool Reader::fill(std::size_t need) {
  while (buffer_.size() - cursor_ < need && !at_end_) {
    if (cursor_ > 0) {  // keep only the unread bytes: the buffer stays below a chunk + a message
      buffer_.erase(0, cursor_);
      cursor_ = 0;
    }
    const std::size_t old = buffer_.size();
    buffer_.resize(old + kReadChunk);
    const std::size_t got = input_.read(buffer_.data() + old, kReadChunk);
    buffer_.resize(old + got);
    if (got == 0) at_end_ = true;
  }
  return buffer_.size() - cursor_ >= need;
}

void Reader::consume(std::size_t count) {
  cursor_ += count;
  position_ += static_cast<std::int64_t>(count);
}

void Reader::read_header() {
  if (!fill(kHeaderBytes)) fail(0, "a ULog file is at least 16 bytes (its header)");
  static const char kMagic[7] = {'U', 'L', 'o', 'g', 0x01, 0x12, 0x35};
  if (std::memcmp(buffer_.data() + cursor_, kMagic, sizeof kMagic) != 0)
    fail(0, "not a ULog header (expected 'ULog' 01 12 35)");
  stats_.version = static_cast<unsigned char>(buffer_[cursor_ + 7]);
  stats_.start_us = load<std::uint64_t>(buffer_.data() + cursor_ + 8);
  consume(kHeaderBytes);
}

void Reader::read(const OnData& on_data) {
  read_header();
  bool first = true;
  while (fill(kMessageHeaderBytes)) {
    const char* head = buffer_.data() + cursor_;
    const std::size_t size = load<std::uint16_t>(head);
    const char type = head[2];
    const std::int64_t offset = position_;
    const std::int64_t end = offset + static_cast<std::int64_t>(kMessageHeaderBytes + size);
    // Appended data starts at its offset, whatever the message before it claimed (the logger
    // may have been cut off mid-message before it appended): as pyulog reads it.
    while (!appended_offsets_.empty() &&
           appended_offsets_.front() <= static_cast<std::uint64_t>(offset))
      appended_offsets_.erase(appended_offsets_.begin());
    if (!appended_offsets_.empty() && static_cast<std::uint64_t>(end) > appended_offsets_.front()) {
      const std::size_t skip =
          static_cast<std::size_t>(appended_offsets_.front()) - static_cast<std::size_t>(offset);
      appended_offsets_.erase(appended_offsets_.begin());
      if (!fill(skip)) break;
      consume(skip);
      continue;
    }
    if (type == 0 || size == 0) {  // no message has either: the stream is corrupt here
      if (!resync()) break;
      continue;
    }
    if (!fill(kMessageHeaderBytes + size)) {
      stats_.truncated = true;
      break;
    }
    const std::string_view payload(buffer_.data() + cursor_ + kMessageHeaderBytes, size);
    if (first && type == 'B') flag_bits(payload, offset);
    first = false;
    handle(type, payload, offset, on_data);
    consume(kMessageHeaderBytes + size);
  }
  if (fill(1)) stats_.truncated = true;  // a partial message header at the end
  stats_.bytes = position_ + static_cast<std::int64_t>(buffer_.size() - cursor_);
}

bool Reader::resync() {
  consume(1);
  ++stats_.corrupt_bytes;
  while (fill(sizeof kSyncMagic)) {
    const char* from = buffer_.data() + cursor_;
    const char* last = buffer_.data() + buffer_.size() - sizeof kSyncMagic;
    for (const char* p = from; p <= last; ++p) {
      if (std::memcmp(p, kSyncMagic, sizeof kSyncMagic) == 0) {
        const std::size_t skipped = static_cast<std::size_t>(p - from) + sizeof kSyncMagic;
        stats_.corrupt_bytes += static_cast<std::int64_t>(skipped);
        consume(skipped);
        return true;
      }
    }
    const std::size_t skipped = static_cast<std::size_t>(last - from) + 1;
    stats_.corrupt_bytes += static_cast<std::int64_t>(skipped);
    consume(skipped);
  }
  stats_.corrupt_bytes += static_cast<std::int64_t>(buffer_.size() - cursor_);
  consume(buffer_.size() - cursor_);
  return false;
}

void Reader::handle(char type, std::string_view payload, std::int64_t offset,
                    const OnData& on_data) {
  switch (type) {
    case 'B':
      return;  // read only as the first message (flag_bits); later ones are ignored
    case 'F':
      return format(payload, offset);
    case 'I':
      return info(payload);
    case 'M':
      ++stats_.multi_info;
      return;
    case 'P':
      return parameter(payload);
    case 'Q':
      ++stats_.default_parameters;
      return;
    case 'A':
      return add_logged(payload, offset);
    case 'R':
      return;  // unsubscribed: its id's later data (if any) is still well defined
    case 'D':
      return data(payload, on_data);
    case 'L':
      return logged_text(payload, false);
    case 'C':
      return logged_text(payload, true);
    case 'S':
      ++stats_.syncs;
      return;
    case 'O':
      ++stats_.dropouts;
      if (payload.size() >= 2) stats_.dropout_ms += load<std::uint16_t>(payload.data());
      return;
    default:
      ++stats_.unknown_messages;
      return;
  }
}

void Reader::flag_bits(std::string_view payload, std::int64_t offset) {
  if (payload.size() < 40)
    fail(offset,
         "flag bits message of " + std::to_string(payload.size()) + " bytes: expected at least 40");
  const auto* incompat = reinterpret_cast<const unsigned char*>(payload.data() + 8);
  // Bit 0 of the first byte: data appended at the offsets given; any other bit is a change of
  // format this reader does not know, so the file cannot be read safely (as pyulog refuses it).
  if ((incompat[0] & ~1u) != 0 ||
      std::any_of(incompat + 1, incompat + 8, [](unsigned char b) { return b != 0; })) {
    char hex[40];
    std::snprintf(hex, sizeof hex, "%02x %02x %02x %02x %02x %02x %02x %02x", incompat[0],
                  incompat[1], incompat[2], incompat[3], incompat[4], incompat[5], incompat[6],
                  incompat[7]);
    fail(offset + 3 + 8, std::string("incompatible flag bits ") + hex +
                             " set: this ULog uses a format extension jaia-aie cannot read");
  }
  if ((incompat[0] & 1u) == 0) return;
  stats_.appended = true;
  for (int i = 0; i < 3; ++i) {
    const auto at = load<std::uint64_t>(payload.data() + 16 + 8 * i);
    if (at != 0) appended_offsets_.push_back(at);
  }
  std::sort(appended_offsets_.begin(), appended_offsets_.end());
}

void Reader::format(std::string_view payload, std::int64_t offset) {
  const std::size_t colon = payload.find(':');
  std::vector<Declared> fields;
  if (colon == std::string_view::npos || colon == 0 ||
      !parse_declarations(payload.substr(colon + 1), fields))
    fail(offset,
         "format message '" + printable(payload) + "': expected 'name:type field;type field;...'");
  ++stats_.formats;
  formats_[std::string(payload.substr(0, colon))] = std::string(payload.substr(colon + 1));
  sizes_.clear();  // a redefinition changes the sizes of the types that nest it
}

std::size_t Reader::type_size(const std::string& name, int depth, std::int64_t offset) {
  if (const Primitive* p = primitive(name)) return p->size;
  if (const auto memo = sizes_.find(name); memo != sizes_.end()) return memo->second;
  const auto found = formats_.find(name);
  if (found == formats_.end()) fail(offset, "type '" + printable(name) + "' has no format message");
  if (depth > kDeepestNesting)
    fail(offset, "type '" + printable(name) + "' nests more than " +
                     std::to_string(kDeepestNesting) + " levels (a cycle?)");
  std::vector<Declared> fields;
  parse_declarations(found->second, fields);  // parsed when its format was read
  std::size_t size = 0;
  for (const Declared& d : fields) {
    size += type_size(d.type, depth + 1, offset) * d.count;
    if (size > kLargestPayload)
      fail(offset, "type '" + printable(name) + "' is larger than a message can be (65535 bytes)");
  }
  sizes_[name] = size;
  return size;
}

void Reader::add_logged(std::string_view payload, std::int64_t offset) {
  if (payload.size() < 4) fail(offset, "subscription message too short: expected 4+ bytes");
  Subscription s;
  s.multi_id = static_cast<unsigned char>(payload[0]);
  s.msg_id = load<std::uint16_t>(payload.data() + 1);
  s.serial = ++subscriptions_added_;
  s.topic = std::string(payload.substr(3));
  const auto found = formats_.find(s.topic);
  if (found == formats_.end())
    fail(offset, "subscription to '" + printable(s.topic) + "', which has no format message");
  std::vector<Declared> declared;
  parse_declarations(found->second, declared);
  std::size_t at = 0, min_size = 0;
  for (const Declared& d : declared) {
    Field f;
    f.name = d.name;
    f.type_name = d.type;
    const Primitive* p = primitive(d.type);
    f.type = p ? p->type : Type::kNested;
    f.element_size = type_size(d.type, 1, offset);
    f.count = d.count;
    f.offset = at;
    at += f.element_size * f.count;
    if (at > kLargestPayload)
      fail(offset, "topic '" + printable(s.topic) + "' is larger than a message can be");
    if (f.name.rfind("_padding", 0) != 0) min_size = at;  // trailing padding may be left out
    if (f.name == "timestamp" && f.type == Type::kUInt64 && f.count == 1) {
      s.has_timestamp = true;
      s.timestamp_offset = f.offset;
    }
    s.fields.push_back(std::move(f));
  }
  s.min_size = min_size;
  s.max_size = at;
  subscriptions_[s.msg_id] = std::move(s);
}

void Reader::data(std::string_view payload, const OnData& on_data) {
  if (payload.size() < 2) {
    ++stats_.bad_data_messages;
    return;
  }
  const auto found = subscriptions_.find(load<std::uint16_t>(payload.data()));
  payload.remove_prefix(2);
  if (found == subscriptions_.end() || payload.size() < found->second.min_size ||
      payload.size() > found->second.max_size || !found->second.has_timestamp) {
    ++stats_.bad_data_messages;
    return;
  }
  Subscription& s = found->second;
  const auto t = load<std::uint64_t>(payload.data() + s.timestamp_offset);
  if (s.messages > 0 && t > s.last_us) s.longest_gap_us = std::max(s.longest_gap_us, t - s.last_us);
  if (s.messages == 0) s.first_us = t;
  s.last_us = std::max(s.last_us, t);
  ++s.messages;
  on_data(s, payload);
}

void Reader::logged_text(std::string_view payload, bool tagged) {
  const std::size_t head = tagged ? 11 : 9;  // level, [tag,] timestamp
  if (payload.size() < head) {
    ++stats_.unknown_messages;
    return;
  }
  ++stats_.logged_texts;
  LoggedText text;
  text.level = payload[0] - '0';
  text.timestamp_us = load<std::uint64_t>(payload.data() + head - 8);
  if (text.level <= 4 && stats_.warnings.size() < kWarningsKept) {  // warning or worse
    text.text = printable(payload.substr(head));
    stats_.warnings.push_back(std::move(text));
  }
}

void Reader::info(std::string_view payload) {
  if (payload.empty()) return;
  const std::size_t key_length = static_cast<unsigned char>(payload[0]);
  if (1 + key_length > payload.size()) return;
  const std::string_view key = payload.substr(1, key_length);
  const std::size_t space = key.find(' ');
  if (space == std::string_view::npos || key.substr(0, 5) != "char[") return;  // text only
  stats_.info[printable(key.substr(space + 1))] = printable(payload.substr(1 + key_length));
}

void Reader::parameter(std::string_view payload) {
  ++stats_.parameters;
  if (payload.empty()) return;
  const std::size_t key_length = static_cast<unsigned char>(payload[0]);
  if (1 + key_length + 4 > payload.size()) return;
  const std::string_view key = payload.substr(1, key_length);
  const char* value = payload.data() + 1 + key_length;
  const bool is_int = key.rfind("int32_t ", 0) == 0, is_float = key.rfind("float ", 0) == 0;
  if (!is_int && !is_float) return;
  const std::string name = printable(key.substr(key.find(' ') + 1));
  stats_.parameter_values.emplace(name, is_int ? load<std::int32_t>(value) : load<float>(value));
}

}  // namespace jaia_aie::log::ulog
