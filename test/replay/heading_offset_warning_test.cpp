// Replay's warning of a heading off the course under way (navigation.heading_offset in
// summary.json, log/heading_offset.hpp): the synthetic log's compass turned by 40° gives the
// offset tune would write, warned about with the value to add; the log as written gives none.
// Without SOG the warning also says what the offset does to the surge increments.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "config/config.hpp"
#include "jaia_aie/angles.hpp"
#include "log_testing.hpp"
#include "replay/replay.hpp"
#include "replay_testing.hpp"
#include "synthetic_log.hpp"

namespace jaia_aie::test {
namespace {

/// The log at `path` with `degrees` added to every heading_deg cell (wrapped into [0, 360)).
std::string with_heading_turned(const std::string& path, const std::string& out_path,
                                double degrees) {
  return rewrite_csv_column(path, out_path, "heading_deg", [&](int, const std::string& cell) {
    if (cell.empty()) return cell;
    std::ostringstream turned;
    turned.precision(17);
    turned << wrap_360(std::stod(cell) + degrees);
    return turned.str();
  });
}

nlohmann::json replay_summary(const std::string& log, const ScratchDir& dir,
                              const std::string& name) {
  ReplayOptions options;
  options.log_path = log;
  options.output_dir = dir.file(name);
  options.warnings = false;
  return run_replay(default_config(), options).summary;
}

/// The warning of a heading off the keel, or "".
std::string off_the_keel(const nlohmann::json& summary) {
  for (const auto& warning : summary.at("warnings"))
    if (warning.get<std::string>().find("off the keel") != std::string::npos) return warning;
  return "";
}

bool warns_off_the_keel(const nlohmann::json& summary) { return !off_the_keel(summary).empty(); }

TEST(HeadingOffsetWarning, ACompassTurnedBy40DegreesIsWarnedAbout) {
  const ScratchDir dir;
  SyntheticLogOptions log;
  log.rows = 2000;  // 200 s, under way throughout
  log.seed = 3;
  const std::string path = write_synthetic_log_file(dir.file("log.csv"), log);
  const nlohmann::json as_written = replay_summary(path, dir, "as_written");
  const nlohmann::json& own = as_written.at("navigation").at("heading_offset");
  EXPECT_FALSE(own.at("written_by_tune").get<bool>());  // the course's own few degrees
  EXPECT_FALSE(warns_off_the_keel(as_written));

  const nlohmann::json turned =
      replay_summary(with_heading_turned(path, dir.file("turned.csv"), 40.0), dir, "turned");
  const nlohmann::json& offset = turned.at("navigation").at("heading_offset");
  EXPECT_TRUE(offset.at("written_by_tune").get<bool>());
  EXPECT_EQ(offset.at("from"), "fixes");  // the synthetic log has no COG
  // The same comparisons less 40° (the headings' cells are printed to 0.01°).
  EXPECT_NEAR(offset.at("course_minus_heading_deg").get<double>(),
              own.at("course_minus_heading_deg").get<double>() - 40.0, 0.05);
  EXPECT_TRUE(warns_off_the_keel(turned));
  EXPECT_EQ(off_the_keel(turned).find("surge increments"), std::string::npos);  // SOG: unmoved

  // Without SOG "auto" takes the fixes' difference along the heading, which the offset scales by
  // its cosine: the warning says by how much.
  log.sog = false;
  const std::string no_sog = write_synthetic_log_file(dir.file("no_sog.csv"), log);
  const nlohmann::json along =
      replay_summary(with_heading_turned(no_sog, dir.file("no_sog_turned.csv"), 40.0), dir, "al");
  EXPECT_EQ(along.at("surge_measurement"), "gps_along_heading");
  const std::string warning = off_the_keel(along);
  const double offset_deg =
      along.at("navigation").at("heading_offset").at("course_minus_heading_deg").get<double>();
  char cosine[16];
  std::snprintf(cosine, sizeof cosine, "= %.2f", std::cos(offset_deg * kRadiansPerDegree));
  EXPECT_NE(warning.find("the surge increments, the fixes' difference along this heading, carry"),
            std::string::npos)
      << warning;
  EXPECT_NE(warning.find(cosine), std::string::npos) << warning;  // cos 40° = 0.77
}

}  // namespace
}  // namespace jaia_aie::test
