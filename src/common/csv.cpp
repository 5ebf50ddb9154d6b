#include "common/csv.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <system_error>
#include <utility>

#include "common/errors.hpp"

namespace jaia_aie::csv {

namespace {

constexpr std::size_t kBufferBytes = 1 << 20;

bool is_blank(char c) { return c == ' ' || c == '\t'; }

}  // namespace

bool parse_number(std::string_view text, double& value) {
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (first != last && *first == '+') ++first;
  if (first == last) return false;
  double parsed = 0.0;
  const auto result = std::from_chars(first, last, parsed);
  if (result.ec != std::errc() || result.ptr != last || !std::isfinite(parsed)) return false;
  value = parsed;
  return true;
}

std::string expected_number_message(std::string_view column_name, std::string_view text) {
  return "column '" + std::string(column_name) +
         "': expected a finite number (or an empty/nan/null/na cell), got '" + std::string(text) +
         "'";
}

std::string field_count_message(std::size_t expected, const std::string& found) {
  return "expected " + std::to_string(expected) + " fields as in the header, found " + found;
}

LineReader::LineReader(std::FILE* file) : file_(file), buffer_(kBufferBytes) {}
LineReader::LineReader(std::istream& stream) : stream_(&stream), buffer_(kBufferBytes) {}
LineReader::LineReader(std::function<std::size_t(char*, std::size_t)> read)
    : read_(std::move(read)), buffer_(kBufferBytes) {}

bool LineReader::next(std::string_view& line) {
  while (next_raw(line)) {
    ++line_number_;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line_number_ == 1 && line.substr(0, 3) == "\xEF\xBB\xBF") line.remove_prefix(3);
    std::size_t first = 0;
    while (first < line.size() && (is_blank(line[first]) || line[first] == '\r')) ++first;
    if (first == line.size() || line[first] == '#') continue;
    return true;
  }
  return false;
}

std::size_t LineReader::refill(char* into, std::size_t capacity) {
  if (read_) return read_(into, capacity);
  if (file_ != nullptr) {
    const std::size_t got = std::fread(into, 1, capacity, file_);
    if (got == 0 && std::ferror(file_))
      throw InputError("read error: " + std::string(std::strerror(errno)));
    return got;
  }
  stream_->read(into, static_cast<std::streamsize>(capacity));
  if (stream_->bad()) throw InputError("read error");
  return static_cast<std::size_t>(stream_->gcount());
}

bool LineReader::next_raw(std::string_view& line) {
  for (;;) {
    const char* begin = buffer_.data() + pos_;
    const char* newline =
        static_cast<const char*>(std::memchr(begin, '\n', static_cast<std::size_t>(size_ - pos_)));
    if (newline != nullptr) {
      line = std::string_view(begin, static_cast<std::size_t>(newline - begin));
      pos_ = static_cast<std::size_t>(newline - buffer_.data()) + 1;
      return true;
    }
    if (eof_) {
      if (pos_ == size_) return false;
      line = std::string_view(begin, size_ - pos_);
      pos_ = size_;
      return true;
    }
    // Move the partial line to the front and refill.
    const std::size_t remaining = size_ - pos_;
    if (remaining > 0 && pos_ > 0) std::memmove(buffer_.data(), begin, remaining);
    size_ = remaining;
    pos_ = 0;
    if (size_ == buffer_.size()) buffer_.resize(buffer_.size() * 2);  // a very long line
    const std::size_t got = refill(buffer_.data() + size_, buffer_.size() - size_);
    bytes_ += static_cast<std::int64_t>(got);
    size_ += got;
    if (got == 0) eof_ = true;
  }
}

}  // namespace jaia_aie::csv
