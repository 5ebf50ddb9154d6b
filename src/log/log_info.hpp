#pragma once
// What `jaia-aie info` lists of a DataFlash or NMEA log beyond its canonical streams (docs/cli.md,
// "info"): the file's own message types or sentences, counted as the field's tools list them
// (pymavlink's message counts, a sentence tally by talker), and what each feeds. Each reads the
// file once more, streaming: memory holds a bounded table, whatever the file's length.
#include <nlohmann/json.hpp>
#include <string>

#include "config/config.hpp"

namespace jaia_aie::log {

/// The DataFlash log at `path` (a regular file): every message type (count, rate, boot-clock
/// times, instances), the GPS instances, the output channels' SERVOn_* parameters and roles,
/// the heading source, the logged texts (MSG) and what was skipped.
nlohmann::json dataflash_listing(const std::string& path, const Config& config);

/// The NMEA log at `path` (a regular file): every sentence by talker and id (count, rate, bad
/// checksums, malformed), what each feeds, and the lines that are no sentence.
nlohmann::json nmea_listing(const std::string& path);

}  // namespace jaia_aie::log
