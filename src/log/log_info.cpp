// `jaia-aie info`'s format listings: DataFlash message types and output channels, NMEA
// sentences by talker. Tables are bounded (256 message types; kMaxListedKeys sentence
// addresses and instances; kMaxListedTexts texts): a damaged file cannot grow them.
#include "log/log_info.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "common/csv.hpp"
#include "common/errors.hpp"
#include "log/dataflash_decoder.hpp"
#include "log/log_format.hpp"
#include "log/nmea_sentence.hpp"
#include "log/schema.hpp"

namespace jaia_aie::log {

namespace {

using json = nlohmann::json;

constexpr std::size_t kMaxListedKeys = 256;
constexpr std::size_t kMaxListedTexts = 100;
constexpr std::int64_t kInfoDayUs = 86400LL * 1000000LL;

/// A message type's or sentence's count and the times of its first and last.
struct InfoTally {
  std::int64_t count = 0, timed = 0;
  std::int64_t first_us = 0, last_us = 0;
  void add_time(std::int64_t t) {
    if (timed++ == 0) first_us = t;
    last_us = t;
  }
  /// Messages per second between the first and the last timed one (0 with fewer than two).
  double rate_hz() const {
    return timed > 1 && last_us > first_us ? (timed - 1) / ((last_us - first_us) * 1e-6) : 0.0;
  }
  json times() const {
    return timed > 0 ? json{{"first_time_us", first_us}, {"last_time_us", last_us}}
                     : json{{"first_time_us", nullptr}, {"last_time_us", nullptr}};
  }
};

/// One output channel's SERVOn_* parameters as the log holds them (absent: not logged).
struct InfoServo {
  std::map<std::string, double> values;
};

const char* dataflash_heading_source(const DataFlashConfig& config) {
  switch (config.heading) {
    case DataFlashHeading::kAhr2:
      return "AHR2.Yaw (the autopilot's secondary attitude estimate)";
    case DataFlashHeading::kMag:
      return "MAG[0] atan2(-MagY, MagX) + the configured declination (a raw compass)";
    case DataFlashHeading::kAtt:
    default:
      return "ATT.Yaw (the autopilot's attitude estimate, not a raw compass)";
  }
}

/// The channel the reader takes for a role: the configured one, else the first whose
/// SERVOn_FUNCTION has it (as dataflash_source.cpp chooses).
int chosen_channel(int configured, int function,
                   const std::array<InfoServo, dataflash::kRcouChannels + 1>& servos) {
  if (configured > 0) return configured;
  for (int c = 1; c <= dataflash::kRcouChannels; ++c) {
    const auto found = servos[static_cast<std::size_t>(c)].values.find("FUNCTION");
    if (found != servos[static_cast<std::size_t>(c)].values.end() && found->second == function)
      return c;
  }
  return 0;
}

/// What each NMEA sentence id feeds (docs/formats.md, "NMEA 0183").
const char* nmea_feeds(const std::string& id) {
  static const std::map<std::string, const char*> kFeeds = {
      {"GGA", "fix (lat_deg, lon_deg), gps_quality, hdop; the epoch's UTC time"},
      {"GNS", "fix, gps_quality, hdop where an epoch has no GGA; the epoch's UTC time"},
      {"RMC",
       "fix where an epoch has no GGA or GNS; sog_mps, cog_deg where it has no VTG; the date"},
      {"VTG", "sog_mps, cog_deg"},
      {"GST", "fix_sd_m (the fix's standard deviation)"},
      {"HDT", "heading_deg (true)"},
      {"THS", "heading_deg (true)"},
      {"HDG", "heading_deg (magnetic + its variation, else the configured declination)"},
      {"HDM", "heading_deg (magnetic + the configured declination)"},
      {"ZDA", "the date; the epoch's UTC time"}};
  const auto found = kFeeds.find(id);
  return found == kFeeds.end() ? "nothing (a sentence this reader does not use)" : found->second;
}

/// A sentence's talker and id from its address field ("GPGGA" -> "GP", "GGA"; proprietary
/// "PUBX" -> "P", "UBX"); false if the line has no address of 3 to 8 letters and digits.
bool nmea_address(std::string_view line, std::string& talker, std::string& id) {
  const std::size_t start = line.find_first_of("$!");
  if (start == std::string_view::npos) return false;
  std::size_t end = start + 1;
  while (end < line.size() && end - start <= 8 &&
         ((line[end] >= 'A' && line[end] <= 'Z') || (line[end] >= '0' && line[end] <= '9')))
    ++end;
  const std::string_view address = line.substr(start + 1, end - start - 1);
  if (address.size() < 3 || address.size() > 8 ||
      (end < line.size() && line[end] != ',' && line[end] != '*'))
    return false;
  const std::size_t talker_size = address[0] == 'P' ? 1 : 2;
  talker = std::string(address.substr(0, talker_size));
  id = std::string(address.substr(talker_size));
  return true;
}

}  // namespace

json dataflash_listing(const std::string& path, const Config& config) {
  LogInput input(path);
  dataflash::Decoder decoder([&input](char* into, std::size_t n) { return input.read(into, n); });
  std::array<InfoTally, 256> types{};
  std::array<std::map<int, InfoTally>, 256> instances{};
  std::array<InfoServo, dataflash::kRcouChannels + 1> servos{};
  std::int64_t parameters = 0, texts_dropped = 0;
  json texts = json::array();
  while (decoder.next()) {
    const dataflash::Format& format = decoder.format();
    InfoTally& tally = types[decoder.type()];
    ++tally.count;
    std::int64_t t = 0;
    const bool timed = decoder.boot_time_us(t);
    if (timed) tally.add_time(t);
    const int instance_field = format.field("I");
    if (instance_field >= 0) {
      const double instance = decoder.number(instance_field);
      auto& seen = instances[decoder.type()];
      if (instance >= 0 && instance < 256 &&
          (seen.size() < kMaxListedKeys || seen.count(static_cast<int>(instance)))) {
        InfoTally& of_instance = seen[static_cast<int>(instance)];
        ++of_instance.count;
        if (timed) of_instance.add_time(t);
      }
    }
    if (format.name == "PARM") {
      ++parameters;
      const int name = format.field("Name"), value = format.field("Value");
      int channel = 0;
      std::string_view what;
      const bool servo =
          name >= 0 && value >= 0 && dataflash::servo_parameter(decoder.text(name), channel, what);
      if (servo && (what == "FUNCTION" || what == "MIN" || what == "MAX" || what == "TRIM" ||
                    what == "REVERSED"))
        servos[static_cast<std::size_t>(channel)].values[std::string(what)] = decoder.number(value);
    } else if (format.name == "MSG" && format.field("Message") >= 0) {
      if (texts.size() < kMaxListedTexts)
        texts.push_back({{"time_us", timed ? json(t) : json(nullptr)},
                         {"text", decoder.text(format.field("Message"))}});
      else
        ++texts_dropped;
    }
  }
  json messages = json::array();
  for (int type = 0; type < 256; ++type) {
    const InfoTally& tally = types[static_cast<std::size_t>(type)];
    if (tally.count == 0) continue;
    json instance_counts = json::object();
    for (const auto& [instance, of_instance] : instances[static_cast<std::size_t>(type)])
      instance_counts[std::to_string(instance)] = {{"count", of_instance.count},
                                                   {"rate_hz", of_instance.rate_hz()}};
    json entry = {{"type", type},
                  {"name", decoder.format_of(static_cast<std::uint8_t>(type)).name},
                  {"count", tally.count},
                  {"rate_hz", tally.rate_hz()},
                  {"instances", instance_counts}};
    entry.update(tally.times());
    messages.push_back(entry);
  }
  json outputs = json::array();
  const DataFlashConfig& df = config.dataflash;
  // As the reader chooses: a skid-steer pair when both are known, else throttle and steering.
  std::map<int, const char*> roles;
  const int left = chosen_channel(df.channels.throttle_left, dataflash::kServoThrottleLeft, servos);
  const int right =
      chosen_channel(df.channels.throttle_right, dataflash::kServoThrottleRight, servos);
  if (left > 0 && right > 0) {
    roles[left] = "throttle and rudder (skid steer, left)";
    roles[right] = "throttle and rudder (skid steer, right)";
  } else {
    roles[chosen_channel(df.channels.throttle, dataflash::kServoThrottle, servos)] = "throttle";
    roles[chosen_channel(df.channels.steering, dataflash::kServoGroundSteering, servos)] = "rudder";
  }
  roles.erase(0);
  for (int c = 1; c <= dataflash::kRcouChannels; ++c) {
    const InfoServo& servo = servos[static_cast<std::size_t>(c)];
    const auto function = servo.values.find("FUNCTION");
    const auto role = roles.find(c);
    const bool used = role != roles.end();
    if (!used && (function == servo.values.end() || function->second == 0)) continue;
    // A value no parameter holds (NaN, 1e30) is no function rather than an undefined cast.
    const double v = function == servo.values.end() ? 0.0 : function->second;
    const int f = v >= 0 && v <= 1000 ? static_cast<int>(v) : 0;
    json entry = {{"channel", c},
                  {"rcou", "RCOU.C" + std::to_string(c)},
                  {"function", function == servo.values.end() ? json(nullptr) : json(f)},
                  {"function_name", dataflash::servo_function_name(f)},
                  {"read_as", used ? role->second : ""}};
    for (const char* key : {"MIN", "MAX", "TRIM", "REVERSED"}) {
      const auto found = servo.values.find(key);
      if (found != servo.values.end()) entry[key] = found->second;
    }
    outputs.push_back(entry);
  }
  std::sort(messages.begin(), messages.end(),
            [](const json& a, const json& b) { return a["name"] < b["name"]; });
  json gps_instances = json::object();  // GPS's "I": the reader reads instance 0
  for (int type = 0; type < 256; ++type)
    if (types[static_cast<std::size_t>(type)].count > 0 &&
        decoder.format_of(static_cast<std::uint8_t>(type)).name == "GPS")
      for (const auto& [instance, of_instance] : instances[static_cast<std::size_t>(type)])
        gps_instances[std::to_string(instance)] = of_instance.count;
  const dataflash::SkipCounts& s = decoder.skipped();
  return {{"messages", messages},
          {"gps_instances", gps_instances},
          {"parameters", parameters},
          {"outputs", outputs},
          {"heading_source", dataflash_heading_source(df)},
          {"texts", texts},
          {"texts_not_listed", texts_dropped},
          {"skipped",
           {{"lost_sync", s.lost_sync},
            {"bytes_skipped", s.bytes_skipped},
            {"unknown_type", s.unknown_type},
            {"bad_format", s.bad_format},
            {"truncated_bytes", s.truncated_bytes}}}};
}

json nmea_listing(const std::string& path) {
  LogInput input(path);
  csv::LineReader reader([&input](char* into, std::size_t n) { return input.read(into, n); });
  struct SentenceTally {
    InfoTally tally;
    std::int64_t decoded = 0, bad_checksum = 0, malformed = 0;
  };
  std::map<std::pair<std::string, std::string>, SentenceTally> sentences;
  std::int64_t lines = 0, not_sentence = 0, not_listed = 0;
  std::int64_t time_us = -1, last_time_of_day = -1, day = 0;
  std::string_view line;
  std::string talker, id;
  while (reader.next(line)) {
    ++lines;
    if (line.size() > kMaxLineBytes)  // as the reader refuses it (nmea_source.cpp)
      throw_input_error(input.name(), reader.line_number(), 0,
                        "line longer than any NMEA sentence (82 characters)");
    if (!nmea_address(line, talker, id)) {
      ++not_sentence;
      continue;
    }
    const nmea::Sentence s = nmea::decode(line);
    if (s.verdict == nmea::Verdict::kDecoded && s.time_of_day_us >= 0) {
      // The epoch's time, a day added at each midnight (as the reader counts it).
      if (last_time_of_day >= 0 && s.time_of_day_us < last_time_of_day - kInfoDayUs / 2) ++day;
      last_time_of_day = s.time_of_day_us;
      time_us = day * kInfoDayUs + s.time_of_day_us;
    }
    const auto key = std::make_pair(talker, id);
    if (sentences.size() >= kMaxListedKeys && sentences.count(key) == 0) {
      ++not_listed;
      continue;
    }
    SentenceTally& entry = sentences[key];
    ++entry.tally.count;
    if (time_us >= 0) entry.tally.add_time(time_us);
    entry.decoded += s.verdict == nmea::Verdict::kDecoded ? 1 : 0;
    entry.bad_checksum += s.verdict == nmea::Verdict::kBadChecksum ? 1 : 0;
    entry.malformed += s.verdict == nmea::Verdict::kMalformed ? 1 : 0;
  }
  json list = json::array();
  for (const auto& [key, entry] : sentences) {
    json item = {{"talker", key.first},
                 {"sentence", key.second},
                 {"count", entry.tally.count},
                 {"decoded", entry.decoded},
                 {"bad_checksum", entry.bad_checksum},
                 {"malformed", entry.malformed},
                 {"rate_hz", entry.tally.rate_hz()},
                 {"feeds", nmea_feeds(key.second)}};
    list.push_back(item);
  }
  return {{"lines", lines},
          {"sentences", list},
          {"not_sentence_lines", not_sentence},
          {"sentences_not_listed", not_listed}};
}

}  // namespace jaia_aie::log
