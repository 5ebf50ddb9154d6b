// The DataFlash row source: GPS (instance 0) -> fix, speed, course, HDop, mode; ATT/AHR2 Yaw
// (or MAG) -> heading; RCOU -> throttle and rudder through the log's SERVOn_* parameters.
// Times: TimeUS on the boot clock, moved to UTC by the first GPS week and time of week; rows are
// handed out in time order through a short reorder window (docs/formats.md says why and how).
#include "log/dataflash_source.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <queue>
#include <string>
#include <vector>

#include "common/errors.hpp"
#include "jaia_aie/angles.hpp"
#include "jaia_aie/nan.hpp"
#include "log/dataflash_decoder.hpp"
#include "log/schema.hpp"

namespace jaia_aie::log {

namespace {

using dataflash::kRcouChannels;
using dataflash::servo_parameter;
using grid::kNaN;

/// The columns this reader fills, in this order (time_us first, as RowSource requires).
enum DfColumn {
  kDfTime,
  kDfLat,
  kDfLon,
  kDfHeading,
  kDfSog,
  kDfCog,
  kDfHdop,
  kDfMode,
  kDfThrottle,
  kDfRudder,
  kDfColumns
};
constexpr Field kDfField[kDfColumns] = {kTimeUs, kLat,  kLon,     kHeading,  kSog,
                                        kCog,    kHdop, kGpsMode, kThrottle, kRudder};

constexpr std::int64_t kGpsEpochUnixUs = 315964800LL * 1000000;  // 1980-01-06T00:00:00Z
constexpr std::int64_t kWeekUs = 604800LL * 1000000;
/// Rows are held this long (µs of log time) or this many before they are handed out, so that a
/// message stamped up to this much earlier than one before it still takes its place in order.
constexpr std::int64_t kReorderWindowUs = 1000000;
constexpr std::size_t kMaxPendingRows = 4096;
/// From a pipe (read once) rows wait for the GPS clock up to this many (6 MB), else the log keeps
/// the boot clock.
constexpr std::size_t kMaxRowsBeforeClock = 1 << 16;

/// GPS − UTC in seconds at a GPS time (µs since the GPS epoch): the leap seconds since 1980.
int gps_minus_utc_s(std::int64_t gps_us) {
  // The GPS times (s since the GPS epoch) at which each leap second took effect.
  static const std::int64_t kLeaps[] = {46828800,   78364801,   109900802, 173059203, 252028804,
                                        315187205,  346723206,  393984007, 425520008, 457056009,
                                        504489610,  551750411,  599184012, 820108813, 914803214,
                                        1025136015, 1119744016, 1167264017};
  int count = 0;
  for (const std::int64_t leap : kLeaps) count += gps_us >= leap * 1000000 ? 1 : 0;
  return count;
}

/// One output channel's parameters (ArduPilot's defaults until the log's PARM says otherwise).
struct Servo {
  int function = 0;
  double min = 1100, max = 1900, trim = 1500;
  bool reversed = false;
};

/// A PWM as ArduPilot scales an angle output (steering, throttle): −100..100 % about the trim,
/// each side by its own span; 0 (output off) or a nonsensical span gives NaN.
double pwm_percent(const Servo& servo, double pwm) {
  if (!(pwm > 0)) return kNaN;
  const double span = pwm >= servo.trim ? servo.max - servo.trim : servo.trim - servo.min;
  if (!(span > 0)) return kNaN;
  const double percent = std::clamp(100.0 * (pwm - servo.trim) / span, -100.0, 100.0);
  return servo.reversed ? -percent : percent;
}

struct PendingDataFlashRow {
  std::int64_t time_us;
  std::int64_t sequence;  // file order among rows of equal time
  std::array<double, kDfColumns> cells;
  bool operator>(const PendingDataFlashRow& other) const {
    return time_us != other.time_us ? time_us > other.time_us : sequence > other.sequence;
  }
};

class DataFlashSource final : public RowSource {
 public:
  DataFlashSource(LogInput& input, const Config& config)
      : config_(config.dataflash),
        decoder_([&input](char* into, std::size_t n) { return input.read(into, n); }) {
    // Only a regular file can be read twice (a pipe's bytes are read once, by the pass).
    const bool regular_file = input.size_bytes() >= 0;
    if (regular_file) look_ahead(input.path());
    clock_settled_ = regular_file;
    if (!have_clock_ && regular_file)
      notes_.push_back(
          "no GPS week and time of week in the log: times are the autopilot's "
          "boot clock (TimeUS), not UTC");
    const bool commands = !regular_file || roles_known();
    for (int c = 0; c < kDfColumns; ++c) {
      if (!commands && (c == kDfThrottle || c == kDfRudder)) continue;
      columns_.push_back(c);
      names_.emplace_back(kColumns[kDfField[c]].name);
      origins_.push_back(origin(c));
    }
    if (!commands)
      notes_.push_back(
          "no output channel is throttle (SERVOn_FUNCTION 70), ground steering "
          "(26) or throttle left/right (73/74): no commands read (the "
          "\"dataflash\" \"channels\" configuration can name them)");
  }

  const char* format() const override { return "dataflash"; }
  const std::vector<std::string>& column_names() const override { return names_; }
  const std::vector<std::string>& column_origins() const override { return origins_; }
  const std::vector<std::string>& notes() const override { return notes_; }
  std::int64_t bytes() const override { return decoder_.bytes(); }

  bool next(std::vector<double>& cells) override {
    while (!ready() && read_message()) {
    }
    if (pending_.empty()) return false;
    const PendingDataFlashRow row = pending_.top();
    pending_.pop();
    emitted_time_us_ = row.time_us;
    have_emitted_ = true;
    clock_settled_ = true;  // the clock cannot change once a row is out
    cells.resize(columns_.size());
    for (std::size_t i = 0; i < columns_.size(); ++i) cells[i] = row.cells[columns_[i]];
    // Beyond int64 saturates: the reader's range check then names the time (log/schema.hpp).
    const std::int64_t kMax = std::numeric_limits<std::int64_t>::max();
    cells[0] = static_cast<double>(clock_offset_us_ > 0 && row.time_us > kMax - clock_offset_us_
                                       ? kMax
                                       : row.time_us + clock_offset_us_);
    return true;
  }

  std::map<std::string, std::int64_t> counts() const override {
    const dataflash::SkipCounts& s = decoder_.skipped();
    std::map<std::string, std::int64_t> out;
    const std::pair<const char*, std::int64_t> counts[] = {{"lost_sync", s.lost_sync},
                                                           {"bytes_skipped", s.bytes_skipped},
                                                           {"unknown_type", s.unknown_type},
                                                           {"bad_format", s.bad_format},
                                                           {"truncated_bytes", s.truncated_bytes},
                                                           {"out_of_order", out_of_order_}};
    for (const auto& [reason, count] : counts)
      if (count > 0) out[reason] = count;
    return out;
  }

  std::vector<std::string> closing_notes() const override {
    std::string note = skipped_note();
    if (note.empty()) return {};
    return {note};
  }

  std::string skipped_note() const {
    const dataflash::SkipCounts& s = decoder_.skipped();
    std::string out;
    auto add = [&out](std::int64_t n, const std::string& what) {
      if (n > 0) out += (out.empty() ? "" : "; ") + std::to_string(n) + " " + what;
    };
    add(s.lost_sync, "damaged stretch(es) skipped to the next A3 95 (" +
                         std::to_string(s.bytes_skipped) + " bytes)");
    add(s.unknown_type, "message(s) of a type no FMT declared");
    add(s.bad_format, "FMT message(s) whose length disagrees with their format");
    add(s.truncated_bytes, "byte(s) of a truncated last message");
    add(out_of_order_, "message(s) stamped more than 1 s before one already read");
    if (out.empty()) return out;
    if (s.first_bad_offset >= 0)
      out += " (the first at byte " + std::to_string(s.first_bad_offset) + ")";
    return "DataFlash: " + out + ": skipped";
  }

 private:
  bool roles_known() const {
    return (skid_channels().first > 0) || throttle_channel() > 0 || steering_channel() > 0;
  }
  int channel_of(int configured, int function) const {
    if (configured > 0) return configured;
    for (int c = 1; c <= kRcouChannels; ++c)
      if (servos_[c].function == function) return c;
    return 0;
  }
  int throttle_channel() const {
    return channel_of(config_.channels.throttle, dataflash::kServoThrottle);
  }
  int steering_channel() const {
    return channel_of(config_.channels.steering, dataflash::kServoGroundSteering);
  }
  std::pair<int, int> skid_channels() const {
    const int left = channel_of(config_.channels.throttle_left, dataflash::kServoThrottleLeft);
    const int right = channel_of(config_.channels.throttle_right, dataflash::kServoThrottleRight);
    return left > 0 && right > 0 ? std::make_pair(left, right) : std::make_pair(0, 0);
  }

  std::string origin(int column) const {
    const char* yaw = config_.heading == DataFlashHeading::kMag    ? "MAG atan2(-MagY, MagX)"
                      : config_.heading == DataFlashHeading::kAhr2 ? "AHR2.Yaw"
                                                                   : "ATT.Yaw";
    const auto [left, right] = skid_channels();
    const std::string skid = "RCOU.C" + std::to_string(left) + ", C" + std::to_string(right);
    switch (column) {
      case kDfTime:
        return have_clock_ || !clock_settled_ ? "TimeUS + GPS time (GWk, GMS) - leap seconds"
                                              : "TimeUS";
      case kDfLat:
        return "GPS[0].Lat";
      case kDfLon:
        return "GPS[0].Lng";
      case kDfHeading:
        return yaw;
      case kDfSog:
        return "GPS[0].Spd";
      case kDfCog:
        return "GPS[0].GCrs";
      case kDfHdop:
        return "GPS[0].HDop";
      case kDfMode:
        return "GPS[0].Status";
      case kDfThrottle:
        return left > 0                 ? "mean of " + skid + " (skid steer)"
               : throttle_channel() > 0 ? "RCOU.C" + std::to_string(throttle_channel())
                                        : "RCOU (roles from PARM SERVOn_FUNCTION)";
      default:
        return left > 0                 ? "half the difference of " + skid + " (skid steer)"
               : steering_channel() > 0 ? "RCOU.C" + std::to_string(steering_channel())
                                        : "RCOU (roles from PARM SERVOn_FUNCTION)";
    }
  }

  /// A first pass over the file, up to the first GPS time: the clock, and the parameters
  /// logged before it (ArduPilot logs every parameter when a log starts).
  void look_ahead(const std::string& path) {
    std::FILE* file = std::fopen(path.c_str(), "rb");
    if (file == nullptr) return;  // the main pass reports what is wrong with the file
    dataflash::Decoder ahead(
        [file](char* into, std::size_t n) { return std::fread(into, 1, n, file); });
    while (!have_clock_ && ahead.next()) take_parameter_or_clock(ahead, true);
    std::fclose(file);
  }

  void take_parameter_or_clock(const dataflash::Decoder& d, bool clock) {
    const std::string& type = d.format().name;
    if (type == "PARM") {
      const int name = d.format().field("Name"), value = d.format().field("Value");
      int channel = 0;
      std::string_view what;
      if (name < 0 || value < 0 || !servo_parameter(d.text(name), channel, what)) return;
      const double v = d.number(value);
      Servo& servo = servos_[channel];
      // A value no parameter holds (NaN, 1e30) gives no role rather than an undefined cast.
      if (what == "FUNCTION") servo.function = v >= 0 && v <= 1000 ? static_cast<int>(v) : 0;
      if (what == "MIN") servo.min = v;
      if (what == "MAX") servo.max = v;
      if (what == "TRIM") servo.trim = v;
      if (what == "REVERSED") servo.reversed = v != 0;
    } else if (clock && type == "GPS") {  // as pymavlink: the first GPS message with a week
      const int week = d.format().field("GWk"), ms = d.format().field("GMS");
      std::int64_t boot_us = 0;
      // A week after 1980 and a time of week within a week (of any field type the FMT chose).
      if (week < 0 || ms < 0 || !d.boot_time_us(boot_us) || !(d.number(week) > 0) ||
          !(d.number(week) < 1e5) || !(d.number(ms) >= 0) || !(d.number(ms) < 1e9))
        return;
      const std::int64_t gps_us = static_cast<std::int64_t>(d.number(week)) * kWeekUs +
                                  static_cast<std::int64_t>(d.number(ms)) * 1000;
      clock_offset_us_ = kGpsEpochUnixUs + gps_us - gps_minus_utc_s(gps_us) * 1000000LL - boot_us;
      have_clock_ = true;
    }
  }

  bool ready() const {
    if (pending_.empty() || (!clock_settled_ && pending_.size() < kMaxRowsBeforeClock))
      return false;
    return pending_.size() >= kMaxPendingRows ||
           newest_time_us_ - pending_.top().time_us > kReorderWindowUs;
  }

  /// Decodes messages until one gives a row (queued) or the input ends (false).
  bool read_message() {
    while (decoder_.next()) {
      const dataflash::Format& format = decoder_.format();
      if (format.name == "PARM") {
        take_parameter_or_clock(decoder_, false);
        continue;
      }
      if (!clock_settled_ && format.name == "GPS") {  // a pipe: the clock found on the way
        take_parameter_or_clock(decoder_, true);
        clock_settled_ = have_clock_;
      }
      std::array<double, kDfColumns> cells;
      cells.fill(kNaN);
      if (!fill_row(format, cells)) continue;
      std::int64_t time_us = 0;  // queued on the boot clock; the offset is added when handed out
      if (!decoder_.boot_time_us(time_us)) continue;
      if (have_emitted_ && time_us < emitted_time_us_) {
        ++out_of_order_;
        continue;
      }
      newest_time_us_ = std::max(newest_time_us_, time_us);
      pending_.push({time_us, sequence_++, cells});
      return true;
    }
    return false;
  }

  bool instance_zero(const dataflash::Format& format) const {
    const int instance = format.field("I");
    return instance < 0 || decoder_.number(instance) == 0;
  }
  double field(const dataflash::Format& format, std::string_view label) const {
    const int index = format.field(label);
    return index < 0 ? kNaN : decoder_.number(index);
  }

  bool fill_row(const dataflash::Format& format, std::array<double, kDfColumns>& cells) const {
    const std::string& type = format.name;
    if (type == "GPS") {
      if (!instance_zero(format)) return false;
      const double status = field(format, "Status");
      cells[kDfLat] = field(format, "Lat");
      cells[kDfLon] = field(format, "Lng");
      cells[kDfSog] = field(format, "Spd");
      cells[kDfCog] = field(format, "GCrs");
      cells[kDfHdop] = field(format, "HDop");
      cells[kDfMode] = std::isfinite(status) ? std::clamp(status, 0.0, 3.0) : kNaN;
      return true;
    }
    const bool heading =
        (config_.heading == DataFlashHeading::kAtt && type == "ATT") ||
        (config_.heading == DataFlashHeading::kAhr2 && type == "AHR2") ||
        (config_.heading == DataFlashHeading::kMag && type == "MAG" && instance_zero(format));
    if (heading) {
      if (type == "MAG") {
        const double x = field(format, "MagX"), y = field(format, "MagY");
        cells[kDfHeading] = std::atan2(-y, x) * 180.0 / kPi<double> +
                            config_.magnetic_declination_deg.value_or(kNaN);
      } else {
        cells[kDfHeading] = field(format, "Yaw");
      }
      return std::isfinite(cells[kDfHeading]);
    }
    if (type == "RCOU" && columns_.size() == kDfColumns) return commands(format, cells);
    return false;
  }

  bool commands(const dataflash::Format& format, std::array<double, kDfColumns>& cells) const {
    auto percent = [&](int channel) {
      if (channel <= 0) return kNaN;
      const double pwm = field(format, "C" + std::to_string(channel));
      return pwm_percent(servos_[static_cast<std::size_t>(channel)], pwm);
    };
    const auto [left, right] = skid_channels();
    if (left > 0) {
      const double l = percent(left), r = percent(right);
      cells[kDfThrottle] = 0.5 * (l + r);
      cells[kDfRudder] = 0.5 * (l - r);  // more thrust on the left turns clockwise (positive)
    } else {
      cells[kDfThrottle] = percent(throttle_channel());
      cells[kDfRudder] = percent(steering_channel());
    }
    return std::isfinite(cells[kDfThrottle]) || std::isfinite(cells[kDfRudder]);
  }

  const DataFlashConfig& config_;
  dataflash::Decoder decoder_;
  std::array<Servo, kRcouChannels + 1> servos_{};  // by channel number, [0] unused
  bool have_clock_ = false;
  bool clock_settled_ = false;  ///< the clock is known, or will stay the boot clock
  std::int64_t clock_offset_us_ = 0;
  std::vector<int> columns_;  // DfColumn of each output column
  std::vector<std::string> names_, origins_, notes_;
  std::priority_queue<PendingDataFlashRow, std::vector<PendingDataFlashRow>,
                      std::greater<PendingDataFlashRow>>
      pending_;
  std::int64_t sequence_ = 0, newest_time_us_ = 0, emitted_time_us_ = 0, out_of_order_ = 0;
  bool have_emitted_ = false;
};

}  // namespace

std::unique_ptr<RowSource> open_dataflash_source(LogInput& input, const Config& config) {
  return std::make_unique<DataFlashSource>(input, config);
}

}  // namespace jaia_aie::log
