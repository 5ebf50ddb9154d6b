#pragma once
// What kind of log a file is, told by its first bytes rather than its name (docs/formats.md),
// and the opened input that every reader starts from: the bytes read to recognise it are handed
// on, so standard input works as well as a file.
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <string_view>

namespace jaia_aie::log {

enum class LogFormat {
  kCsv,          ///< native, Jaia Data Vision export, or mapped columns (text)
  kHdf5,         ///< goby_log_tool's HDF5 (docs/hdf5.md)
  kNmea,         ///< NMEA 0183 sentences (text)
  kDataFlash,    ///< ArduPilot DataFlash (.bin)
  kULog,         ///< PX4 ULog (.ulg)
  kMavlinkTlog,  ///< a MAVLink telemetry log (.tlog): recognised, not read
  kUnreadable,   ///< some other binary file (compressed, an archive, ...)
};

/// "NMEA 0183", "ArduPilot DataFlash", ...: how messages name a format.
const char* format_name(LogFormat format);

/// How many leading bytes recognise_log_format looks at.
inline constexpr std::size_t kRecogniseBytes = 4096;

struct RecognisedFormat {
  LogFormat format = LogFormat::kCsv;
  /// For kUnreadable and kMavlinkTlog: what the file looks like ("a gzip-compressed file").
  std::string what;
};

/// The format of a log that begins with `head` (at most kRecogniseBytes of it; fewer if the
/// file is shorter). `path` only breaks a tie: a name ending in .h5/.hdf5 whose head is not
/// another known format is read as HDF5 (whose signature may sit after a user block).
RecognisedFormat recognise_log_format(std::string_view head, std::string_view path);

/// An opened log ("-": standard input) with its first bytes already read and recognised.
/// read() hands out those bytes first, then the rest of the stream.
class LogInput {
 public:
  /// Throws InputError "FILE: cannot open the log: REASON" (a directory included).
  explicit LogInput(const std::string& path);
  ~LogInput();
  LogInput(const LogInput&) = delete;
  LogInput& operator=(const LogInput&) = delete;

  const std::string& path() const { return path_; }
  /// As messages name the log: the path, or "<stdin>".
  const std::string& name() const { return name_; }
  bool is_stdin() const { return path_ == "-"; }
  /// The size of a regular file in bytes; -1 for a pipe or standard input.
  std::int64_t size_bytes() const { return size_bytes_; }
  const RecognisedFormat& format() const { return format_; }
  /// The recognised head (what read() returns first).
  std::string_view head() const { return head_; }

  /// Up to `capacity` bytes: the rest of the head first, then the stream. 0 at the end.
  /// Throws InputError "FILE: read error: REASON".
  std::size_t read(char* into, std::size_t capacity);

 private:
  std::string path_, name_;
  std::FILE* file_ = nullptr;
  std::string head_;
  std::size_t head_pos_ = 0;
  std::int64_t size_bytes_ = -1;
  RecognisedFormat format_;
};

}  // namespace jaia_aie::log
