#include "log/log_format.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "common/errors.hpp"

namespace jaia_aie::log {

namespace {

bool starts_with(std::string_view s, std::string_view prefix) {
  return s.size() >= prefix.size() && s.compare(0, prefix.size(), prefix) == 0;
}

bool ends_with(std::string_view s, std::string_view tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

bool is_upper_or_digit(char c) { return (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9'); }

// An NMEA sentence: '$' or '!', a talker and sentence id of 4-6 upper-case letters or digits,
// then ',' (IEC 61162-1).
bool is_sentence_start(std::string_view line) {
  std::size_t i = 0;
  while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
  if (i >= line.size() || (line[i] != '$' && line[i] != '!')) return false;
  std::size_t letters = 0;
  for (++i; i < line.size() && is_upper_or_digit(line[i]); ++i) ++letters;
  return letters >= 4 && letters <= 6 && i < line.size() && line[i] == ',';
}

// Most of the head's complete lines are sentences. A serial capture may begin in the middle of
// a sentence, so the first line alone does not decide.
bool looks_like_nmea(std::string_view head) {
  if (starts_with(head, "\xEF\xBB\xBF")) head.remove_prefix(3);
  std::size_t lines = 0, sentences = 0;
  for (std::size_t newline = head.find('\n'); newline != std::string_view::npos;
       newline = head.find('\n')) {
    const std::string_view line = head.substr(0, newline);
    head.remove_prefix(newline + 1);
    if (line.find_first_not_of(" \t\r") == std::string_view::npos) continue;
    ++lines;
    if (is_sentence_start(line)) ++sentences;
  }
  if (lines == 0) return is_sentence_start(head);  // a single line without its end
  return sentences > 0 && sentences * 2 >= lines;
}

// A MAVLink telemetry log: each frame after an 8-byte big-endian time in µs since the epoch;
// the first frame's start byte is 0xFE (MAVLink 1) or 0xFD (MAVLink 2).
bool looks_like_tlog(std::string_view head) {
  if (head.size() < 9) return false;
  const auto start = static_cast<unsigned char>(head[8]);
  if (start != 0xFE && start != 0xFD) return false;
  std::uint64_t us = 0;
  for (int i = 0; i < 8; ++i) us = (us << 8) | static_cast<unsigned char>(head[i]);
  return us > 946684800ULL * 1000000ULL && us < 4102444800ULL * 1000000ULL;  // 2000..2100
}

// Text has no NUL byte and few control characters; Latin-1 or other 8-bit text is still text.
bool looks_binary(std::string_view head) {
  std::size_t control = 0;
  for (const char ch : head) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == 0) return true;
    if (c < 0x20 && c != '\t' && c != '\n' && c != '\r' && c != '\f') ++control;
  }
  return control * 20 > head.size();  // more than 5 % control characters
}

}  // namespace

const char* format_name(LogFormat format) {
  switch (format) {
    case LogFormat::kCsv:
      return "CSV";
    case LogFormat::kHdf5:
      return "HDF5";
    case LogFormat::kNmea:
      return "NMEA 0183";
    case LogFormat::kDataFlash:
      return "ArduPilot DataFlash";
    case LogFormat::kULog:
      return "PX4 ULog";
    case LogFormat::kMavlinkTlog:
      return "MAVLink telemetry log";
    case LogFormat::kUnreadable:
      return "unreadable";
  }
  return "unknown";
}

RecognisedFormat recognise_log_format(std::string_view head, std::string_view path) {
  if (starts_with(head, "\x89HDF\r\n\x1a\n")) return {LogFormat::kHdf5, {}};
  if (starts_with(head, "ULog\x01\x12\x35")) return {LogFormat::kULog, {}};
  // DataFlash: every message begins 0xA3 0x95 and the first one defines the format messages
  // (type 0x80, FMT).
  if (starts_with(head, "\xA3\x95\x80")) return {LogFormat::kDataFlash, {}};
  if (looks_like_tlog(head)) return {LogFormat::kMavlinkTlog, "a MAVLink telemetry log (.tlog)"};
  if (looks_like_nmea(head)) return {LogFormat::kNmea, {}};
  if (ends_with(path, ".h5") || ends_with(path, ".hdf5")) return {LogFormat::kHdf5, {}};
  if (starts_with(head, "\x1f\x8b")) return {LogFormat::kUnreadable, "a gzip-compressed file"};
  if (starts_with(head, "PK\x03\x04")) return {LogFormat::kUnreadable, "a zip archive"};
  if (starts_with(head,
                  "\xFD"
                  "7zXZ"))
    return {LogFormat::kUnreadable, "an xz-compressed file"};
  if (starts_with(head, "BZh")) return {LogFormat::kUnreadable, "a bzip2-compressed file"};
  if (starts_with(head, "\x28\xB5\x2F\xFD"))
    return {LogFormat::kUnreadable, "a zstd-compressed file"};
  if (starts_with(head, "\xA3\x95"))
    return {LogFormat::kUnreadable,
            "a DataFlash-like file whose first message is not a format definition (FMT)"};
  if (looks_binary(head)) return {LogFormat::kUnreadable, "a binary file of no known log format"};
  return {LogFormat::kCsv, {}};
}

LogInput::LogInput(const std::string& path) : path_(path), name_(path == "-" ? "<stdin>" : path) {
  if (is_stdin()) {
    file_ = stdin;
  } else {
    struct stat info {};
    if (::stat(path.c_str(), &info) == 0 && S_ISDIR(info.st_mode))
      throw InputError(name_ + ": cannot open the log: it is a directory");
    file_ = std::fopen(path.c_str(), "rb");
    if (file_ == nullptr)
      throw InputError(name_ + ": cannot open the log: " + std::strerror(errno));
    if (::fstat(::fileno(file_), &info) == 0 && S_ISREG(info.st_mode))
      size_bytes_ = static_cast<std::int64_t>(info.st_size);
  }
  head_.resize(kRecogniseBytes);
  std::size_t got = 0;
  while (got < head_.size()) {
    const std::size_t n = std::fread(head_.data() + got, 1, head_.size() - got, file_);
    if (n == 0) break;
    got += n;
  }
  if (got < head_.size() && std::ferror(file_)) {
    const std::string reason = std::strerror(errno);
    if (file_ != stdin) std::fclose(file_);
    throw InputError(name_ + ": read error: " + reason);
  }
  head_.resize(got);
  format_ = recognise_log_format(head_, path_);
}

LogInput::~LogInput() {
  if (file_ != nullptr && file_ != stdin) std::fclose(file_);
}

std::size_t LogInput::read(char* into, std::size_t capacity) {
  if (head_pos_ < head_.size()) {
    const std::size_t n = std::min(capacity, head_.size() - head_pos_);
    std::memcpy(into, head_.data() + head_pos_, n);
    head_pos_ += n;
    return n;
  }
  const std::size_t got = std::fread(into, 1, capacity, file_);
  if (got == 0 && std::ferror(file_))
    throw InputError(name_ + ": read error: " + std::strerror(errno));
  return got;
}

}  // namespace jaia_aie::log
