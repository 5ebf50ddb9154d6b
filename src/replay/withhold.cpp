#include "replay/withhold.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <vector>

#include "common/errors.hpp"
#include "common/geodesy.hpp"
#include "common/json_text.hpp"
#include "common/number_format.hpp"
#include "jaia_aie/nan.hpp"
#include "replay/evaluation.hpp"
#include "replay/forward_pass.hpp"
#include "replay/navigation_track.hpp"

namespace jaia_aie {

namespace {

struct Fix {
  double t, lat, lon;
};

/// A grid step's position estimate and its 2×2 covariance.
struct Position {
  double t = 0.0, north = 0.0, east = 0.0, var_n = 0.0, var_e = 0.0, cov = 0.0;
};

Position position_of(double t, const NavigationPoint& p) {
  return {t,
          p.north_m,
          p.east_m,
          p.sd_north_m * p.sd_north_m,
          p.sd_east_m * p.sd_east_m,
          p.cov_north_east_m2};
}

/// Linear interpolation of the grid's positions (and covariances) at t; nullopt outside.
bool interpolate(const std::vector<Position>& track, double t, Position& out) {
  const auto after = std::lower_bound(track.begin(), track.end(), t,
                                      [](const Position& p, double x) { return p.t < x; });
  if (after == track.end() || after == track.begin()) return false;
  const Position& a = *(after - 1);
  const Position& b = *after;
  const double f = (t - a.t) / (b.t - a.t);
  auto mix = [f](double x, double y) { return x + f * (y - x); };
  out = {t,
         mix(a.north, b.north),
         mix(a.east, b.east),
         mix(a.var_n, b.var_n),
         mix(a.var_e, b.var_e),
         mix(a.cov, b.cov)};
  return true;
}

/// A warning where an input estimate runs against its command beyond what chance gives two
/// unrelated series (CommandCorrelation::lower_quantile); nullopt otherwise.
std::optional<std::string> against_the_command(const CommandCorrelation& c, int filter,
                                               bool surge) {
  const double r = c.pearson(), quantile = c.lower_quantile();
  if (!(r < quantile)) return std::nullopt;
  return std::string(estimator_name(filter)) + (surge ? " surge" : " heading") +
         " input against the " + (surge ? "throttle" : "rudder") + ": correlation " +
         three_digits(r) + " over " + std::to_string(c.count()) + " grid steps, below " +
         three_digits(quantile) +
         ", the 0.1 % quantile for unrelated series as autocorrelated as these (lag 1: " +
         three_digits(c.estimate_lag1()) + ", " + three_digits(c.command_lag1()) +
         "): the estimate runs against its command. Check the command's sign (" +
         (surge ? "a forward throttle is positive"
                : "a positive rudder turns clockwise, the heading rising") +
         "; docs/formats.md), the model's gain (jaia-aie identify log warns of a negative b), "
         "and whether the command drives this motion at all (docs/cli.md, \"evaluate\")";
}

/// The fix `sample` is, if it is one (the one reading of LogSample's fields here).
std::optional<Fix> fix_of(const LogSample& sample) {
  const FixSample* fix = std::get_if<FixSample>(&sample);
  if (fix == nullptr) return std::nullopt;
  return Fix{fix->t_s, fix->latitude_deg, fix->longitude_deg};
}

/// Withhold's view of the forward pass: the fixes in the blocks hidden from the navigation
/// filter and kept to score it by; each step's input estimates against the commands; the
/// forward and smoothed positions on the grid.
class WithheldBlocks : public ForwardPassObserver {
 public:
  WithheldBlocks(double block_s, double period_s, bool from_grid)
      : block_s_(block_s), period_s_(period_s), from_grid_(from_grid) {}

  bool on_sample(const LogSample& sample) override {
    const std::optional<Fix> fix = fix_of(sample);
    if (!fix) return true;
    const bool hide = hidden(fix->t);
    (hide ? withheld : fused).push_back(*fix);
    return !hide;
  }
  bool hides_fix_from_grid(const FixSample& fix) override {
    if (!from_grid_ || !hidden(fix.t_s)) return false;
    withheld.push_back(Fix{fix.t_s, fix.latitude_deg, fix.longitude_deg});
    return true;
  }
  void on_step(std::size_t /*lane*/, const GridStep& g, const StepEstimates& e,
               const ReplayPipeline& pipeline) override {
    // Under "auto" the filters take SOG once the log has chosen it: then the fixes drive nothing
    // but the navigation filter (until then they are hidden from the grid too, to be safe).
    from_grid_ = from_grid_ && pipeline.surge_measurement() != SurgeMeasurement::kSog;
    grid_t.push_back(g.t_s);
    has_throttle = has_throttle || std::isfinite(g.throttle_pct);
    has_rudder = has_rudder || std::isfinite(g.rudder_pct);
    correlation[0].add(e.surge.input[kAie], g.throttle_pct);
    correlation[1].add(e.surge.input[kAugkf], g.throttle_pct);
    correlation[2].add(e.heading.input[kAie], g.rudder_pct);
    correlation[3].add(e.heading.input[kAugkf], g.rudder_pct);
  }
  void on_smoothed(std::size_t /*lane*/, std::int64_t k, const NavigationEstimates& nav) override {
    const double t = grid_t[static_cast<std::size_t>(k)];
    forward.push_back(position_of(t, nav.nav));
    smoothed.push_back(position_of(t, nav.smooth));
  }

  std::vector<Fix> withheld, fused;
  std::vector<Position> forward, smoothed;
  std::vector<double> grid_t;
  /// Per input estimate (surge AIE, surge augmented KF, heading AIE, heading augmented KF).
  std::array<CommandCorrelation, 4> correlation;
  /// Whether the fixes in the blocks are hidden from the increment filters too.
  bool from_grid() const { return from_grid_; }
  bool has_throttle = false, has_rudder = false;

 private:
  /// A fix at t (grid clock) is hidden in [n P − B, n P) for n = 1, 2, ...
  bool hidden(double t) const { return t > 0.0 && std::fmod(t, period_s_) >= period_s_ - block_s_; }

  double block_s_, period_s_;
  bool from_grid_;
};

/// Whether the surge channel's increment filters take the fixes (every surge measurement but
/// SOG) and their input drives the navigation filter: then a fix hidden from the navigation
/// filter alone would still reach it, as the input estimated from that fix's increments.
bool fixes_drive_the_navigation(const Config& config) {
  const InputSource source = config.navigation.input_source.surge;
  return (source == InputSource::kAie || source == InputSource::kAugkf) &&
         config.surge.measurement != SurgeMeasurement::kSog;
}

}  // namespace

WithholdResult run_withheld_evaluation(const Config& config, const WithholdOptions& options) {
  if (!(options.block_s > 0.0 && options.period_s > options.block_s))
    throw InputError("--withhold: expected 0 < BLOCK_S < PERIOD_S");
  ForwardPassOptions pass_options;
  pass_options.tracks = false;
  pass_options.geodetic = false;
  pass_options.warnings = options.warnings;
  pass_options.progress = options.progress;
  ForwardPass pass(config, pass_options);
  WithheldBlocks blocks(options.block_s, options.period_s, fixes_drive_the_navigation(config));
  const LogSummary& summary = pass.run(options.log_path, blocks);
  const bool from_grid = blocks.from_grid();
  const std::vector<Fix>& withheld = blocks.withheld;
  const std::vector<Fix>& fused = blocks.fused;
  const std::vector<Position>& forward = blocks.forward;
  const std::vector<Position>& smoothed = blocks.smoothed;
  const auto& correlation = blocks.correlation;
  if (withheld.empty() || forward.empty())
    throw InputError(summary.file + ": no GPS fix falls in a withheld block (" +
                     shortest(options.block_s) + " s of every " + shortest(options.period_s) +
                     " s): the log is too short for them; try --withhold-blocks with a shorter "
                     "period");

  const LocalPlane plane(summary.origin_lat_deg, summary.origin_lon_deg);
  RmsAccumulator raw, nav, smooth;
  std::int64_t nav_inside = 0, smooth_inside = 0, scored = 0;
  constexpr double kChiSquare2Dof95 = 5.991;
  auto inside = [&](const Position& p, double dn, double de) {
    const double det = p.var_n * p.var_e - p.cov * p.cov;
    if (!(det > 0.0)) return false;
    return (p.var_e * dn * dn - 2.0 * p.cov * dn * de + p.var_n * de * de) / det <=
           kChiSquare2Dof95;
  };
  // A hidden fix is the position plus the fix's error: its white part and, where the filter
  // models it, the correlated GPS error's stationary variance (the estimate's covariance holds
  // only the position's).
  const NavigationConfig& n_config = config.navigation;
  const double fix_variance =
      std::pow(fix_sd_m(n_config), 2) +
      (n_config.gps_bias.enabled ? std::pow(n_config.gps_bias.sd_m, 2) : 0.0);
  for (const Fix& fix : withheld) {
    double north = 0.0, east = 0.0;
    plane.forward(fix.lat, fix.lon, north, east);
    Position f, s;
    if (!interpolate(forward, fix.t, f) || !interpolate(smoothed, fix.t, s)) continue;
    for (Position* p : {&f, &s}) {
      p->var_n += fix_variance;
      p->var_e += fix_variance;
    }
    ++scored;
    nav.add(std::hypot(f.north - north, f.east - east));
    smooth.add(std::hypot(s.north - north, s.east - east));
    nav_inside += inside(f, north - f.north, east - f.east);
    smooth_inside += inside(s, north - s.north, east - s.east);
    // The straight line between the fused fixes on either side of the block.
    const auto after = std::lower_bound(fused.begin(), fused.end(), fix.t,
                                        [](const Fix& a, double t) { return a.t < t; });
    if (after == fused.begin() || after == fused.end()) {
      raw.add(grid::kNaN);
      continue;
    }
    const Fix& a = *(after - 1);
    const Fix& b = *after;
    double na = 0.0, ea = 0.0, nb = 0.0, eb = 0.0;
    plane.forward(a.lat, a.lon, na, ea);
    plane.forward(b.lat, b.lon, nb, eb);
    const double w = (fix.t - a.t) / (b.t - a.t);
    raw.add(std::hypot(na + w * (nb - na) - north, ea + w * (eb - ea) - east));
  }
  const double n = static_cast<double>(std::max<std::int64_t>(scored, 1));
  const nlohmann::json navigation = pass.navigation().summary_json();
  nlohmann::json nis = nlohmann::json::object();
  for (const auto& [sensor, values] : navigation.at("sensors").items())
    nis[sensor] = values.at("mean_nis");
  nlohmann::json commands = nlohmann::json::object();
  if (blocks.has_throttle)
    commands["surge_vs_throttle"] = {
        {estimator_name(kAie), number_or_null(correlation[0].pearson())},
        {estimator_name(kAugkf), number_or_null(correlation[1].pearson())}};
  if (blocks.has_rudder)
    commands["heading_vs_rudder"] = {
        {estimator_name(kAie), number_or_null(correlation[2].pearson())},
        {estimator_name(kAugkf), number_or_null(correlation[3].pearson())}};
  WithholdResult result;
  result.warnings = pass.warnings();
  for (int i = 0; i < 4; ++i) {
    const bool surge = i < 2;
    if (!(surge ? blocks.has_throttle : blocks.has_rudder)) continue;
    if (auto warning = against_the_command(correlation[i], i % 2 == 0 ? kAie : kAugkf, surge))
      result.warnings.push_back(std::move(*warning));
  }
  if (options.warnings) print_warnings(result.warnings);
  result.json = {
      {"withheld",
       {{"block_s", options.block_s},
        {"period_s", options.period_s},
        {"fixes", static_cast<std::int64_t>(withheld.size())},
        {"scored", scored},
        {"hidden_from_increment_filters", from_grid},
        {"position_rmse_m",
         {{"nav", number_or_null(nav.rms())},
          {"smooth", number_or_null(smooth.rms())},
          {"raw_interpolation", number_or_null(raw.rms())}}},
        {"inside_95_ellipse",
         {{"nav", static_cast<double>(nav_inside) / n},
          {"smooth", static_cast<double>(smooth_inside) / n}}}}},
      {"mean_nis", nis},
      // The log-likelihood of the innovations with the hidden fixes out (summary.json's).
      {"log_likelihood", navigation.at("log_likelihood")},
      {"command_correlation", commands},
      {"warnings", result.warnings},
      {"steps", static_cast<std::int64_t>(blocks.grid_t.size())}};
  std::ostringstream table;
  table.precision(3);
  table << "withheld GPS fixes: " << withheld.size() << " (" << options.block_s << " s of every "
        << options.period_s << " s"
        << (from_grid ? "; from the increment filters too, whose surge input drives the "
                        "navigation filter"
                      : "")
        << "), " << scored << " scored\n"
        << "position RMS error against them [m]: nav " << nav.rms() << ", smooth " << smooth.rms()
        << ", raw interpolation " << raw.rms() << "\n"
        << "inside the 95 % ellipse: nav " << static_cast<double>(nav_inside) / n << ", smooth "
        << static_cast<double>(smooth_inside) / n << "\n"
        << "mean NIS:";
  auto text = [](const nlohmann::json& v) {
    if (v.is_null()) return std::string("-");
    std::ostringstream out;
    out.precision(3);
    out << v.get<double>();
    return out.str();
  };
  for (const auto& [sensor, value] : nis.items()) table << ' ' << sensor << ' ' << text(value);
  table << '\n';
  for (const auto& [name, values] : commands.items())
    table << "correlation " << name << ": aie " << text(values.at("aie")) << ", augkf "
          << text(values.at("augkf")) << '\n';
  result.table = table.str();
  return result;
}

}  // namespace jaia_aie
