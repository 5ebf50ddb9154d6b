// The ULog row source: each topic's samples decoded from the file's own layouts
// (log/ulog_messages.hpp), converted to the canonical columns, then merged in time order.
#include "log/ulog_source.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>

#include "common/errors.hpp"
#include "jaia_aie/angles.hpp"
#include "log/schema.hpp"
#include "log/ulog_roles.hpp"

namespace jaia_aie::log {

namespace {

constexpr double kULogNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kULogDegreesPerRadian = 180.0 / 3.14159265358979323846;
/// A time_utc_usec outside 2000..2100 is a receiver that has no time yet (or a corrupt one);
/// a boot time beyond ~3000 years is corrupt too (and would overflow the offset's arithmetic).
constexpr double kULogEarliestUtcUs = 946684800e6, kULogLatestUtcUs = 4102444800e6;
constexpr std::uint64_t kULogLatestBootUs = 100000000000000000ULL;

enum ULogColumn {
  kUlLat,
  kUlLon,
  kUlMode,
  kUlSog,
  kUlCog,
  kUlHdop,
  kUlHeading,
  kUlThrottle,
  kUlRudder,
  kUlColumns
};
constexpr Field kULogField[kUlColumns] = {kLat,  kLon,     kGpsMode,  kSog,   kCog,
                                          kHdop, kHeading, kThrottle, kRudder};

/// The samples of one topic: time since boot and up to kUlColumns values.
struct ULogSeries {
  std::vector<ULogColumn> columns;  // what each value is
  std::vector<std::string> origins;
  std::vector<std::uint64_t> t;
  std::vector<double> values;  // t.size() x columns.size()
  std::size_t cursor = 0;
  std::int64_t clamped = 0;  // command values beyond -100..100 %
  void add(std::uint64_t time, std::initializer_list<double> row) {
    t.push_back(time);
    values.insert(values.end(), row.begin(), row.end());
  }
};

/// How to read one subscription's messages (found once per subscription).
struct ULogDecoder {
  std::int64_t serial = -1;
  enum Kind { kNone, kGps, kAttitude, kLocalHeading, kMotors, kServos, kOutputs } kind = kNone;
  ULogSeries* series = nullptr;
  const ulog::Field *a = nullptr, *b = nullptr, *c = nullptr, *d = nullptr, *e = nullptr,
                    *f = nullptr, *g = nullptr;
  double lat_scale = 1.0;
};

class ULogSourceImpl final : public ULogSource {
 public:
  ULogSourceImpl(LogInput& input, const Config& config);
  const char* format() const override { return "ulog"; }
  const std::vector<std::string>& column_names() const override { return names_; }
  const std::vector<std::string>& column_origins() const override { return origins_; }
  const std::vector<std::string>& notes() const override { return notes_; }
  std::int64_t bytes() const override { return stats_.bytes; }
  bool next(std::vector<double>& cells) override;
  const ulog::Stats& stats() const override { return stats_; }
  const std::vector<ulog::Subscription>& topics() const override { return topics_; }
  std::int64_t utc_offset_us() const override { return utc_offset_us_; }
  const std::string& output_roles() const override { return roles_why_; }

 private:
  void decode(const ulog::Subscription& s, std::string_view payload);
  void prepare(const ulog::Subscription& s, ULogDecoder& decoder);
  void choose();
  void use(ULogSeries& series);
  static double command_pct(double value, double neutral, double span, ULogSeries& series);
  /// The output roles from the parameters logged so far (before the data: all of them).
  ULogRoles roles(bool outputs) const {
    return ulog_output_roles(reader_->stats().parameter_values, settings_, outputs);
  }

  std::string file_;
  ULogConfig settings_;
  ulog::Stats stats_;
  std::vector<ulog::Subscription> topics_;
  std::map<std::string, ULogSeries> series_;  // by topic name
  std::map<std::uint16_t, ULogDecoder> decoders_;
  std::vector<ULogSeries*> used_;
  std::array<int, kUlColumns> cell_of_{};  // column in the row, -1 if absent
  std::vector<std::string> names_, origins_, notes_;
  std::int64_t utc_offset_us_ = 0;
  std::vector<std::int64_t> offsets_;     // UTC - boot time of each GPS message with a time
  const ulog::Reader* reader_ = nullptr;  // while reading: the parameters so far
  ULogRoles motor_roles_, output_roles_;
  std::string roles_why_;
};

ULogSourceImpl::ULogSourceImpl(LogInput& input, const Config& config)
    : file_(input.name()), settings_(config.ulog) {
  ulog::Reader reader(input);
  reader_ = &reader;
  reader.read([this](const ulog::Subscription& s, std::string_view p) { decode(s, p); });
  stats_ = reader.stats();
  reader_ = nullptr;
  for (const ulog::Subscription* s : reader.subscriptions()) {
    topics_.push_back(*s);
    topics_.back().fields.clear();  // the layouts are not needed any more
  }
  choose();
}

void ULogSourceImpl::prepare(const ulog::Subscription& s, ULogDecoder& d) {
  d = ULogDecoder{};
  d.serial = s.serial;
  if (s.multi_id != settings_.instance) return;
  const std::string instance = "[" + std::to_string(s.multi_id) + "].";
  const auto origin = [&](const ulog::Field* f) { return s.topic + instance + f->name; };
  ULogSeries& series = series_[s.topic];
  d.series = &series;
  if (s.topic == "vehicle_gps_position" || s.topic == "sensor_gps") {
    // Newer PX4 (1.14+): latitude_deg/longitude_deg as double degrees; older: lat/lon as
    // int32 1e-7 degrees. Told by the field's name and type, never by a version number.
    d.a = s.field("latitude_deg") ? s.field("latitude_deg") : s.field("lat");
    d.b = s.field("longitude_deg") ? s.field("longitude_deg") : s.field("lon");
    d.c = s.field("fix_type");
    if (!d.a || !d.b || !d.c || d.a->type != d.b->type) return;
    const bool integer = d.a->type == ulog::Type::kInt32 || d.a->type == ulog::Type::kInt64;
    if (!integer && d.a->type != ulog::Type::kDouble && d.a->type != ulog::Type::kFloat) return;
    d.lat_scale = integer ? 1e-7 : 1.0;
    d.d = s.field("vel_m_s");
    d.e = s.field("cog_rad");
    d.f = s.field("hdop");
    d.g = s.field("time_utc_usec");
    d.kind = ULogDecoder::kGps;
    if (series.columns.empty()) {
      series.columns = {kUlLat, kUlLon, kUlMode, kUlSog, kUlCog, kUlHdop};
      const std::string scale = integer ? " (1e-7 deg)" : " (deg)";
      series.origins = {origin(d.a) + scale,
                        origin(d.b) + scale,
                        origin(d.c) + " (PX4 fix_type)",
                        d.d ? origin(d.d) : "",
                        d.e ? origin(d.e) + " (rad)" : "",
                        d.f ? origin(d.f) : ""};
    }
  } else if (s.topic == "vehicle_attitude" && (d.a = s.field("q")) && d.a->count == 4) {
    d.kind = ULogDecoder::kAttitude;
    series.columns = {kUlHeading};
    series.origins = {origin(d.a) + " (yaw of the autopilot's attitude estimate)"};
  } else if (s.topic == "vehicle_local_position" && (d.a = s.field("heading"))) {
    d.b = s.field("heading_good_for_control");
    d.kind = ULogDecoder::kLocalHeading;
    series.columns = {kUlHeading};
    series.origins = {origin(d.a) + " (rad, the autopilot's estimate)"};
  } else if (s.topic == "actuator_motors" && (d.a = s.field("control"))) {
    d.kind = ULogDecoder::kMotors;
    motor_roles_ = roles(false);
    const ULogRoles& r = motor_roles_;
    const std::string at = origin(d.a) + "[";
    series.columns = {kUlThrottle, kUlRudder};
    series.origins = {r.skid ? "mean of " + at + std::to_string(r.left) + "], [" +
                                   std::to_string(r.right) + "] (left, right; -1..1)"
                             : at + std::to_string(r.throttle) + "] (-1..1)",
                      r.skid ? "half the difference of " + at + std::to_string(r.left) + "], [" +
                                   std::to_string(r.right) + "] (left, right; -1..1)"
                             : ""};
  } else if (s.topic == "actuator_servos" && (d.a = s.field("control"))) {
    d.kind = ULogDecoder::kServos;
    motor_roles_ = roles(false);
    series.columns = {kUlRudder};
    series.origins = {origin(d.a) + "[" + std::to_string(motor_roles_.rudder) + "] (-1..1)"};
  } else if (s.topic == "actuator_outputs" && (d.a = s.field("output"))) {
    d.kind = ULogDecoder::kOutputs;
    output_roles_ = roles(true);
    const ULogRoles& r = output_roles_;
    series.columns = {kUlThrottle, kUlRudder};
    char pwm[64];
    std::snprintf(pwm, sizeof pwm, "] (PWM, %g +- %g us)", settings_.pwm_neutral_us,
                  settings_.pwm_span_us);
    const std::string at = origin(d.a) + "[";
    const std::string pair = std::to_string(r.left) + "], [" + std::to_string(r.right) + pwm;
    series.origins = {
        r.skid ? "mean of " + at + pair : at + std::to_string(r.throttle) + pwm,
        r.skid ? "half the difference of " + at + pair : at + std::to_string(r.rudder) + pwm};
  }
  if (d.kind == ULogDecoder::kNone) d.series = nullptr;
}

double ULogSourceImpl::command_pct(double value, double neutral, double span, ULogSeries& series) {
  if (!std::isfinite(value)) return kULogNaN;
  const double pct = 100.0 * (value - neutral) / span;
  if (std::fabs(pct) <= 100.0) return pct;
  ++series.clamped;  // a saturated (or disarmed, e.g. PWM 900) output: its end of the span
  return pct > 0.0 ? 100.0 : -100.0;
}

void ULogSourceImpl::decode(const ulog::Subscription& s, std::string_view p) {
  ULogDecoder& d = decoders_[s.msg_id];
  if (d.serial != s.serial) prepare(s, d);
  if (d.kind == ULogDecoder::kNone) return;
  std::uint64_t t = 0;
  std::memcpy(&t, p.data() + s.timestamp_offset, sizeof t);
  const auto value = [&p](const ulog::Field* f, std::size_t i = 0) {
    return f ? ulog::field_value(*f, p, i) : kULogNaN;
  };
  switch (d.kind) {
    case ULogDecoder::kGps: {
      // fix_type 0-1 none, 2 2D, 3 3D, 4 DGPS, 5 RTK float, 6 RTK fixed, 8 extrapolated (not a
      // measurement): as gpsd's mode 1 (no fix), 2 or 3.
      const double fix = value(d.c);
      const double mode = fix == 2.0 ? 2.0 : (fix >= 3.0 && fix <= 6.0) ? 3.0 : 1.0;
      const double hdop = value(d.f);
      const double cog = value(d.e) * kULogDegreesPerRadian;
      d.series->add(t, {value(d.a) * d.lat_scale, value(d.b) * d.lat_scale, mode, value(d.d),
                        std::isfinite(cog) ? wrap_360(cog) : kULogNaN,
                        hdop >= 0.0 && hdop <= 1000.0 ? hdop : kULogNaN});
      const double utc = value(d.g);
      if (utc >= kULogEarliestUtcUs && utc <= kULogLatestUtcUs && mode >= 2.0 && t > 0 &&
          t < kULogLatestBootUs)
        offsets_.push_back(static_cast<std::int64_t>(utc) - static_cast<std::int64_t>(t));
      return;
    }
    case ULogDecoder::kAttitude: {
      const double w = value(d.a, 0), x = value(d.a, 1), y = value(d.a, 2), z = value(d.a, 3);
      // Yaw of the body (FRD) in the NED frame: the heading, clockwise from true north.
      const double yaw = std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
      const bool ok = std::isfinite(yaw) && w * w + x * x + y * y + z * z > 0.5;
      d.series->add(t, {ok ? wrap_360(yaw * kULogDegreesPerRadian) : kULogNaN});
      return;
    }
    case ULogDecoder::kLocalHeading: {
      const double heading = value(d.a) * kULogDegreesPerRadian;
      const bool good = d.b == nullptr || value(d.b) == 1.0;
      d.series->add(t, {good && std::isfinite(heading) ? wrap_360(heading) : kULogNaN});
      return;
    }
    case ULogDecoder::kMotors:
    case ULogDecoder::kOutputs: {
      const bool pwm = d.kind == ULogDecoder::kOutputs;
      const ULogRoles& r = pwm ? output_roles_ : motor_roles_;
      const auto channel = [&](int c) {
        return command_pct(value(d.a, static_cast<std::size_t>(c)),
                           pwm ? settings_.pwm_neutral_us : 0.0, pwm ? settings_.pwm_span_us : 1.0,
                           *d.series);
      };
      if (r.skid) {  // more thrust on the left turns clockwise: a positive rudder
        const double left = channel(r.left), right = channel(r.right);
        d.series->add(t, {0.5 * (left + right), 0.5 * (left - right)});
      } else {
        d.series->add(t, {channel(r.throttle), pwm ? channel(r.rudder) : kULogNaN});
      }
      return;
    }
    case ULogDecoder::kServos:
      d.series->add(t, {command_pct(value(d.a, static_cast<std::size_t>(motor_roles_.rudder)), 0.0,
                                    1.0, *d.series)});
      return;
    case ULogDecoder::kNone:
      return;
  }
}

void ULogSourceImpl::use(ULogSeries& series) {
  const std::size_t width = series.columns.size();
  // Rows in time order: a topic's messages nearly always are; if not, sorted (stable, so that
  // equal times keep the file's order) into a copy.
  if (!std::is_sorted(series.t.begin(), series.t.end())) {
    std::vector<std::size_t> order(series.t.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&series](std::size_t x, std::size_t y) { return series.t[x] < series.t[y]; });
    std::vector<std::uint64_t> t;
    std::vector<double> values;
    t.reserve(order.size());
    values.reserve(series.values.size());
    for (const std::size_t i : order) {
      t.push_back(series.t[i]);
      values.insert(values.end(), series.values.begin() + static_cast<long>(i * width),
                    series.values.begin() + static_cast<long>((i + 1) * width));
    }
    series.t = std::move(t);
    series.values = std::move(values);
  }
  for (std::size_t c = 0; c < width; ++c) {
    bool any = false;  // a column with no value is no column (an empty SOG is not "has SOG")
    for (std::size_t r = c; r < series.values.size() && !any; r += width)
      any = std::isfinite(series.values[r]);
    if (!any) continue;
    cell_of_[series.columns[c]] = static_cast<int>(names_.size());
    names_.push_back(kColumns[kULogField[series.columns[c]]].name);
    origins_.push_back(series.origins[c]);
  }
  used_.push_back(&series);
}

void ULogSourceImpl::choose() {
  cell_of_.fill(-1);
  names_.push_back(kColumns[kTimeUs].name);
  const auto has = [this](const char* topic) {
    const auto found = series_.find(topic);
    return found != series_.end() && !found->second.t.empty() ? &found->second : nullptr;
  };
  const std::string instance = " of instance (multi_id) " + std::to_string(settings_.instance);
  ULogSeries* gps = has("vehicle_gps_position") ? has("vehicle_gps_position") : has("sensor_gps");
  if (gps) {
    use(*gps);
  } else {
    // Empty position columns, so that the reader's error is "no usable fix" after this note
    // rather than a missing column under other formats' names.
    notes_.push_back("no vehicle_gps_position or sensor_gps" + instance + ": no fixes");
    for (const Field f : {kLat, kLon}) {
      names_.push_back(kColumns[f].name);
      origins_.push_back("(absent: no GPS topic" + instance + ")");
    }
  }
  ULogSeries* heading =
      has("vehicle_attitude") ? has("vehicle_attitude") : has("vehicle_local_position");
  if (heading) use(*heading);
  if (ULogSeries* motors = has("actuator_motors")) {
    use(*motors);
    if (ULogSeries* servos = has("actuator_servos"); servos && !motor_roles_.skid) use(*servos);
    roles_why_ = motor_roles_.why;
  } else if (ULogSeries* outputs = has("actuator_outputs")) {
    use(*outputs);
    roles_why_ = output_roles_.why;
  }
  std::int64_t clamped = 0;
  for (const ULogSeries* used : used_) clamped += used->clamped;
  if (clamped > 0)
    notes_.push_back(std::to_string(clamped) +
                     " command value(s) beyond -100..100 % (saturated or disarmed outputs) read as "
                     "the end of the span");
  // The boot clock to the Unix epoch: the median of the GPS messages' (UTC - timestamp), robust
  // to the receiver's latency jitter and to a few bad times.
  if (!offsets_.empty()) {
    std::nth_element(offsets_.begin(), offsets_.begin() + static_cast<long>(offsets_.size() / 2),
                     offsets_.end());
    utc_offset_us_ = offsets_[offsets_.size() / 2];
    origins_.insert(origins_.begin(), "each topic's timestamp + the GPS's time_utc_usec offset");
  } else {
    origins_.insert(origins_.begin(), "each topic's timestamp (microseconds since boot)");
    if (gps)
      notes_.push_back(
          "the GPS gives no UTC time (time_utc_usec): time_us is the autopilot's "
          "time since boot");
  }
  if (stats_.dropouts > 0)
    notes_.push_back(std::to_string(stats_.dropouts) + " dropout(s): the logger lost " +
                     std::to_string(stats_.dropout_ms) + " ms of messages");
  if (stats_.truncated)
    notes_.push_back("the file ends inside a message (truncated): read up to byte " +
                     std::to_string(stats_.bytes));
  if (stats_.corrupt_bytes > 0 || stats_.bad_data_messages > 0)
    notes_.push_back("corrupt data: " + std::to_string(stats_.corrupt_bytes) +
                     " byte(s) skipped to the next sync message, " +
                     std::to_string(stats_.bad_data_messages) +
                     " data message(s) of no subscription or of the wrong size skipped");
  if (stats_.version > 1)
    notes_.push_back("ULog version " + std::to_string(stats_.version) +
                     " (this reader knows version 1): read as version 1");
}

bool ULogSourceImpl::next(std::vector<double>& cells) {
  std::uint64_t t = std::numeric_limits<std::uint64_t>::max();
  for (const ULogSeries* s : used_)
    if (s->cursor < s->t.size()) t = std::min(t, s->t[s->cursor]);
  if (t == std::numeric_limits<std::uint64_t>::max()) return false;
  cells.assign(names_.size(), kULogNaN);
  // In double: exact to 2^53 µs (285 years), and a corrupt time cannot overflow (the reader
  // refuses it by its range).
  cells[0] = static_cast<double>(t) + static_cast<double>(utc_offset_us_);
  for (ULogSeries* s : used_) {
    if (s->cursor >= s->t.size() || s->t[s->cursor] != t) continue;
    const std::size_t width = s->columns.size();
    for (std::size_t c = 0; c < width; ++c) {
      const int cell = cell_of_[s->columns[c]];
      const double v = s->values[s->cursor * width + c];
      // Only values: a topic's empty column (the motors' rudder) leaves the servos' in place.
      if (cell >= 0 && std::isfinite(v)) cells[static_cast<std::size_t>(cell)] = v;
    }
    ++s->cursor;
  }
  return true;
}

}  // namespace

std::unique_ptr<ULogSource> open_ulog_source(LogInput& input, const Config& config) {
  return std::make_unique<ULogSourceImpl>(input, config);
}

}  // namespace jaia_aie::log
