// The NMEA 0183 row source: one row per epoch (the sentences of one UTC time, and the untimed
// ones that follow them), read line by line so that memory holds one epoch whatever the log's
// length.
#include "log/nmea_source.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>

#include "common/csv.hpp"
#include "common/errors.hpp"
#include "jaia_aie/angles.hpp"
#include "log/nmea_sentence.hpp"
#include "log/schema.hpp"

namespace jaia_aie::log {

namespace {

using nmea::Id;
using nmea::Sentence;
using nmea::Verdict;

constexpr double kNmeaNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::int64_t kMicrosPerDay = 86400LL * 1000000LL;
constexpr std::int64_t kHalfDayUs = kMicrosPerDay / 2;
/// The key of the declination a magnetic heading (HDM, HDG without variation) needs.
constexpr const char* kDeclinationKey = "hdf5.magnetic_declination_deg";

// The row's columns, in this order.
enum NmeaColumn { kNTime, kNLat, kNLon, kNHeading, kNSog, kNCog, kNHdop, kNQuality, kNFixSd };

/// The untimed headings one epoch holds at most (10 Hz through a GPS drop-out of 1.8 h; 512 kB);
/// more are counted and dropped.
constexpr std::size_t kMaxEpochHeadings = 65536;

/// A speed and course over ground as one sentence gave them, with their rounding.
struct GroundVelocity {
  bool given = false;
  double sog = kNmeaNaN, cog = kNmeaNaN, sog_rounding = 0.0, cog_rounding = 0.0;
};

/// The sentences of one time. Each quantity comes from the best sentence of the epoch that has
/// it (a rank: GGA over GNS over RMC for the fix; for the velocity, NmeaSource::close). Its
/// untimed headings (true, degrees) are spread over the time to the next epoch.
struct Epoch {
  std::int64_t time_us = 0;
  int fix_rank = 0;
  double lat = kNmeaNaN, lon = kNmeaNaN, quality = kNmeaNaN, hdop = kNmeaNaN;
  double fix_sd = kNmeaNaN, sog = kNmeaNaN, cog = kNmeaNaN;
  GroundVelocity rmc, vtg;
  std::vector<double> headings;
};

int fix_rank(Id id) { return id == Id::kGga ? 3 : id == Id::kGns ? 2 : id == Id::kRmc ? 1 : 0; }

/// Whether an untimed VTG can be its epoch's: equal to the epoch's RMC within the two
/// sentences' rounding in what both give (some loggers write each VTG after the RMC of the
/// epoch before its own).
bool same_epoch(const GroundVelocity& rmc, const GroundVelocity& vtg) {
  constexpr double kSlack = 1e-9;  // the decimal fields' binary rounding
  const bool sog_differs =
      std::isfinite(rmc.sog) && std::isfinite(vtg.sog) &&
      std::abs(rmc.sog - vtg.sog) > rmc.sog_rounding + vtg.sog_rounding + kSlack;
  const bool cog_differs = std::isfinite(rmc.cog) && std::isfinite(vtg.cog) &&
                           std::abs(angle_difference_deg(vtg.cog, rmc.cog)) >
                               rmc.cog_rounding + vtg.cog_rounding + kSlack;
  return !sog_differs && !cog_differs;
}

class NmeaSource final : public RowSource {
 public:
  NmeaSource(LogInput& input, const Config& config)
      : name_(input.name()),
        declination_(config.hdf5.magnetic_declination_deg),
        reader_([&input](char* into, std::size_t capacity) { return input.read(into, capacity); }),
        names_{"time_us", "lat_deg", "lon_deg",     "heading_deg", "sog_mps",
               "cog_deg", "hdop",    "gps_quality", "fix_sd_m"},
        origins_{"NMEA UTC time (+ RMC/ZDA date)",
                 "GGA/GNS/RMC",
                 "GGA/GNS/RMC",
                 "HDT/THS/HDG/HDM",
                 "VTG/RMC (RMC when they differ)",
                 "VTG/RMC (RMC when they differ)",
                 "GGA/GNS",
                 "GGA/GNS/RMC",
                 "GST"} {
    find_date(input.head());
  }
  const char* format() const override { return "nmea"; }
  const std::vector<std::string>& column_names() const override { return names_; }
  const std::vector<std::string>& column_origins() const override { return origins_; }
  const std::vector<std::string>& notes() const override { return notes_; }
  std::int64_t bytes() const override { return reader_.bytes(); }
  std::map<std::string, std::int64_t> counts() const override;
  std::vector<std::string> closing_notes() const override;
  bool next(std::vector<double>& cells) override;

 private:
  void find_date(std::string_view head);
  /// The absolute time of a time of day, a day added at each midnight; nullopt if it runs back.
  std::optional<std::int64_t> absolute_time(std::int64_t time_of_day_us);
  void merge(const Sentence& s, Epoch& epoch);
  /// Reads until the open epoch closes (a new time begins) or the log ends.
  void read_to_next_epoch();
  /// The open epoch is done; the next one begins at `next_time_us`.
  void close(std::int64_t next_time_us);
  /// The closed epoch's next row: the epoch with its first heading, then one row per further
  /// heading, the k-th of n at t + k (t_next - t) / n. False when none is left.
  bool emit(std::vector<double>& cells);
  void count_bad(const Sentence& s);
  /// A bad last line is a capture cut short, not a bad sentence: its count moves.
  void forgive_last_line();
  [[noreturn]] void fail(const std::string& what) const {
    throw_input_error(name_, reader_.line_number(), 0, what);
  }
  void check_usable() const;

  std::string name_;
  std::optional<double> declination_;
  csv::LineReader reader_;
  std::vector<std::string> names_, origins_, notes_;
  std::int64_t day_ = 0;  ///< days since 1970-01-01 of the current epoch
  bool have_date_ = false;
  std::optional<Epoch> open_;
  Epoch closed_;
  bool have_closed_ = false;
  std::size_t emit_index_ = 0;
  double closed_step_us_ = 0.0;
  /// The receiver's period: the shortest time between two epochs so far (0: none yet).
  std::int64_t period_us_ = 0;
  std::int64_t last_time_of_day_us_ = -1;
  bool done_ = false;
  // Counts (summary.json's input.format_counts).
  std::int64_t lines_ = 0, decoded_ = 0, epochs_ = 0, fixes_ = 0, headings_ = 0;
  std::int64_t bad_checksum_ = 0, malformed_ = 0, not_sentence_ = 0, unknown_id_ = 0;
  std::int64_t partial_first_line_ = 0, partial_last_line_ = 0, out_of_order_ = 0;
  std::int64_t without_epoch_ = 0;
  std::int64_t* last_line_bad_ = nullptr;  ///< the count the last line went to, if it was bad
  std::int64_t magnetic_skipped_ = 0, headings_spread_ = 0, headings_dropped_ = 0;
  std::int64_t vtg_of_another_epoch_ = 0;
  std::string first_bad_;  ///< "line N: reason" of the first bad line
};

// The date of the first epoch: the first RMC or ZDA date in the head (a day earlier if that
// sentence comes after a midnight the head's first time precedes).
void NmeaSource::find_date(std::string_view head) {
  std::int64_t first_time = -1;
  while (!head.empty()) {
    const std::size_t end = head.find('\n');
    if (end == std::string_view::npos) break;  // a cut line: not decoded
    const Sentence s = nmea::decode(head.substr(0, end));
    head.remove_prefix(end + 1);
    if (s.verdict != Verdict::kDecoded || s.time_of_day_us < 0) continue;
    if (first_time < 0) first_time = s.time_of_day_us;
    if (s.day < 0) continue;
    day_ = s.day - (s.time_of_day_us < first_time - kHalfDayUs ? 1 : 0);
    have_date_ = true;
    return;
  }
  notes_.push_back(
      "no RMC or ZDA date in the first " + std::to_string(kRecogniseBytes) +
      " bytes: time_us counts the UTC time of day from 1970-01-01 (a day added at each midnight)");
}

std::optional<std::int64_t> NmeaSource::absolute_time(std::int64_t time_of_day_us) {
  std::int64_t day = day_;
  if (last_time_of_day_us_ >= 0) {
    if (time_of_day_us < last_time_of_day_us_ - kHalfDayUs)
      ++day;  // past midnight
    else if (time_of_day_us > last_time_of_day_us_ + kHalfDayUs)
      return std::nullopt;
  }
  const std::int64_t t = day * kMicrosPerDay + time_of_day_us;
  if (open_ && t < open_->time_us) return std::nullopt;
  return t;
}

void NmeaSource::merge(const Sentence& s, Epoch& epoch) {
  if (fix_rank(s.id) > epoch.fix_rank && (std::isfinite(s.lat_deg) || std::isfinite(s.quality))) {
    epoch.fix_rank = fix_rank(s.id);
    epoch.lat = s.lat_deg;
    epoch.lon = s.lon_deg;
    epoch.quality = s.quality;
    if (s.id != Id::kRmc) epoch.hdop = s.hdop;
  }
  GroundVelocity* velocity = s.id == Id::kRmc   ? &epoch.rmc
                             : s.id == Id::kVtg ? &epoch.vtg
                                                : nullptr;
  if (velocity != nullptr && !velocity->given &&
      (std::isfinite(s.sog_mps) || std::isfinite(s.cog_deg)))
    *velocity = {true, s.sog_mps, s.cog_deg, s.sog_rounding_mps, s.cog_rounding_deg};
  if (s.id == Id::kGst && std::isfinite(s.fix_sd_m)) epoch.fix_sd = s.fix_sd_m;
  if (!std::isfinite(s.heading_deg)) return;
  double heading = s.heading_deg;
  if (s.heading_magnetic) {  // true = magnetic + variation (east positive)
    const double variation = std::isfinite(s.variation_deg) ? s.variation_deg
                             : declination_                 ? *declination_
                                                            : kNmeaNaN;
    if (!std::isfinite(variation)) {
      ++magnetic_skipped_;
      return;
    }
    heading += variation;
  }
  if (epoch.headings.size() >= kMaxEpochHeadings) {
    ++headings_dropped_;
    return;
  }
  epoch.headings.push_back(wrap_360(heading));
  ++headings_;
}

void NmeaSource::close(std::int64_t next_time_us) {
  closed_ = std::move(*open_);
  open_.reset();
  // The velocity: VTG's (often more decimals) unless it disagrees with the epoch's own RMC, whose
  // time is its own; then the VTG is another epoch's.
  const bool use_vtg =
      closed_.vtg.given && (!closed_.rmc.given || same_epoch(closed_.rmc, closed_.vtg));
  if (closed_.vtg.given && !use_vtg) ++vtg_of_another_epoch_;
  const GroundVelocity& velocity = use_vtg ? closed_.vtg : closed_.rmc;
  closed_.sog = velocity.sog;
  closed_.cog = velocity.cog;
  have_closed_ = true;
  emit_index_ = 0;
  const std::size_t n = closed_.headings.size();
  closed_step_us_ = n > 1 ? static_cast<double>(next_time_us - closed_.time_us) / n : 0.0;
  headings_spread_ += n > 1 ? static_cast<std::int64_t>(n - 1) : 0;
  ++epochs_;
  if (std::isfinite(closed_.lat) && std::isfinite(closed_.lon) && closed_.quality > 0) ++fixes_;
}

bool NmeaSource::emit(std::vector<double>& cells) {
  if (!have_closed_) return false;
  const std::size_t k = emit_index_++;
  const std::size_t n = closed_.headings.size();
  if (emit_index_ >= std::max<std::size_t>(n, 1)) have_closed_ = false;
  cells.assign(names_.size(), kNmeaNaN);
  if (n > 0) cells[kNHeading] = closed_.headings[k];
  if (k > 0) {
    cells[kNTime] =
        static_cast<double>(closed_.time_us) + std::round(static_cast<double>(k) * closed_step_us_);
    return true;
  }
  cells[kNTime] = static_cast<double>(closed_.time_us);
  cells[kNLat] = closed_.lat;
  cells[kNLon] = closed_.lon;
  cells[kNSog] = closed_.sog;
  cells[kNCog] = closed_.cog;
  cells[kNHdop] = closed_.hdop;
  cells[kNQuality] = closed_.quality;
  cells[kNFixSd] = closed_.fix_sd;
  return true;
}

void NmeaSource::forgive_last_line() {
  if (last_line_bad_ == nullptr) return;
  --*last_line_bad_;
  ++partial_last_line_;
  // first_bad_ stays: a log with nothing usable names it in its error.
  last_line_bad_ = nullptr;
}

void NmeaSource::count_bad(const Sentence& s) {
  switch (s.verdict) {
    case Verdict::kNotSentence:
      if (reader_.line_number() == 1) {  // a capture that began mid-sentence
        ++partial_first_line_;
        return;
      }
      ++not_sentence_;
      last_line_bad_ = &not_sentence_;
      break;
    case Verdict::kBadChecksum:
      ++bad_checksum_;
      last_line_bad_ = &bad_checksum_;
      break;
    case Verdict::kMalformed:
      ++malformed_;
      last_line_bad_ = &malformed_;
      break;
    case Verdict::kUnknownId:
      ++unknown_id_;  // well-formed, of no use here: counted, no warning
      return;
    case Verdict::kDecoded:
      return;
  }
  if (first_bad_.empty())
    first_bad_ = "line " + std::to_string(reader_.line_number()) + ": " + s.reason;
}

bool NmeaSource::next(std::vector<double>& cells) {
  for (;;) {
    if (emit(cells)) return true;
    if (done_) return false;
    read_to_next_epoch();
  }
}

void NmeaSource::read_to_next_epoch() {
  std::string_view line;
  while (reader_.next(line)) {
    ++lines_;
    if (line.size() > kMaxLineBytes) fail("line longer than any NMEA sentence (82 characters)");
    const Sentence s = nmea::decode(line);
    last_line_bad_ = nullptr;
    if (s.verdict != Verdict::kDecoded) {
      count_bad(s);
      continue;
    }
    ++decoded_;
    if (s.time_of_day_us < 0) {  // untimed (HDT, HDG, VTG, ...): the epoch before it
      if (open_)
        merge(s, *open_);
      else
        ++without_epoch_;
      continue;
    }
    const std::optional<std::int64_t> t = absolute_time(s.time_of_day_us);
    if (!t) {
      ++out_of_order_;
      continue;
    }
    if (open_ && *t == open_->time_us) {
      merge(s, *open_);
      continue;
    }
    const bool closing = open_.has_value();
    if (closing) {
      const std::int64_t interval = *t - open_->time_us;
      if (period_us_ == 0 || interval < period_us_) period_us_ = interval;
      close(*t);
    }
    if (last_time_of_day_us_ >= 0 && s.time_of_day_us < last_time_of_day_us_ - kHalfDayUs) ++day_;
    last_time_of_day_us_ = s.time_of_day_us;
    open_ = Epoch{};
    open_->time_us = *t;
    merge(s, *open_);
    if (closing) return;
  }
  done_ = true;
  forgive_last_line();
  if (open_) close(open_->time_us + period_us_);  // the last: one receiver period
  check_usable();
}

void NmeaSource::check_usable() const {
  const std::string tally = std::to_string(lines_) + " lines, " + std::to_string(decoded_) +
                            " sentences read, " + std::to_string(epochs_) + " epochs";
  if (fixes_ == 0)
    fail("no usable fix in the NMEA log (" + tally +
         "): expected GGA, GNS or RMC sentences with a position and a valid fix quality" +
         (first_bad_.empty() ? "" : "; the first bad line: " + first_bad_));
  if (headings_ == 0) {
    if (magnetic_skipped_ > 0)
      fail(std::to_string(magnetic_skipped_) +
           " magnetic headings (HDM, or HDG without variation) but no declination to make them "
           "true: set '" +
           kDeclinationKey + "' (degrees, east positive) in the configuration");
    fail("no heading in the NMEA log (" + tally +
         "): expected HDT, THS, HDG or HDM sentences after the timed ones of an epoch");
  }
}

std::map<std::string, std::int64_t> NmeaSource::counts() const {
  return {{"lines", lines_},
          {"sentences_read", decoded_},
          {"epochs", epochs_},
          {"bad_checksum", bad_checksum_},
          {"malformed", malformed_},
          {"not_sentence", not_sentence_},
          {"unknown_id", unknown_id_},
          {"partial_first_line", partial_first_line_},
          {"partial_last_line", partial_last_line_},
          {"out_of_order", out_of_order_},
          {"untimed_before_first_epoch", without_epoch_},
          {"magnetic_without_declination", magnetic_skipped_},
          {"headings", headings_},
          {"headings_spread", headings_spread_},
          {"headings_dropped", headings_dropped_},
          {"vtg_of_another_epoch", vtg_of_another_epoch_}};
}

std::vector<std::string> NmeaSource::closing_notes() const {
  std::vector<std::string> out;
  const std::int64_t bad = bad_checksum_ + malformed_ + not_sentence_;
  if (bad > 0)
    out.push_back(std::to_string(bad) + " bad NMEA line(s) skipped (" +
                  std::to_string(bad_checksum_) + " checksum, " + std::to_string(malformed_) +
                  " malformed, " + std::to_string(not_sentence_) +
                  " not a sentence); the first: " + first_bad_);
  if (out_of_order_ > 0)
    out.push_back(std::to_string(out_of_order_) +
                  " NMEA sentence(s) with a time before their epoch's skipped");
  if (magnetic_skipped_ > 0)
    out.push_back(std::to_string(magnetic_skipped_) +
                  " magnetic heading(s) (HDM, or HDG without variation) skipped: set '" +
                  kDeclinationKey + "' to use them");
  return out;
}

}  // namespace

std::unique_ptr<RowSource> open_nmea_source(LogInput& input, const Config& config) {
  return std::make_unique<NmeaSource>(input, config);
}

}  // namespace jaia_aie::log
