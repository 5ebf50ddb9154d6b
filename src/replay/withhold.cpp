#include "replay/withhold.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "common/errors.hpp"
#include "common/geodesy.hpp"
#include "common/json_text.hpp"
#include "common/number_format.hpp"
#include "jaia_aie/nan.hpp"
#include "replay/evaluation.hpp"
#include "replay/navigation_track.hpp"
#include "replay/pipeline.hpp"
#include "replay/replay.hpp"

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

/// Pearson correlation of the pairs with both finite; NaN with fewer than 3 or no spread.
class Correlation {
 public:
  void add(double x, double y) {
    if (!std::isfinite(x) || !std::isfinite(y)) return;
    ++n_;
    sx_ += x;
    sy_ += y;
    sxx_ += x * x;
    syy_ += y * y;
    sxy_ += x * y;
  }
  double value() const {
    if (n_ < 3) return grid::kNaN;
    const double n = static_cast<double>(n_);
    const double vx = sxx_ - sx_ * sx_ / n, vy = syy_ - sy_ * sy_ / n;
    if (!(vx > 0.0 && vy > 0.0)) return grid::kNaN;
    return (sxy_ - sx_ * sy_ / n) / std::sqrt(vx * vy);
  }

 private:
  std::int64_t n_ = 0;
  double sx_ = 0.0, sy_ = 0.0, sxx_ = 0.0, syy_ = 0.0, sxy_ = 0.0;
};

}  // namespace

WithholdResult run_withheld_evaluation(const Config& config, const WithholdOptions& options) {
  if (!(options.block_s > 0.0 && options.period_s > options.block_s))
    throw InputError("--withhold: expected 0 < BLOCK_S < PERIOD_S");
  // A fix at t_s (grid clock) is hidden in [n P − B, n P) for n = 1, 2, ...
  auto hidden = [&](double t) {
    return t > 0.0 && std::fmod(t, options.period_s) >= options.period_s - options.block_s;
  };
  ReplayPipeline pipeline(config, config.surge.measurement, false);
  NavigationTrack track(config, false);
  std::vector<Fix> withheld, fused;
  std::vector<Position> forward;
  std::vector<double> grid_t;
  // Per input estimate (surge AIE, surge augmented KF, heading AIE, heading augmented KF).
  std::array<Correlation, 4> correlation;
  bool has_throttle = false, has_rudder = false;
  LogReadOptions read_options;
  read_options.warnings = options.warnings;
  read_options.progress = options.progress;
  read_options.on_sample = [&](const LogSample& sample) {
    if (const FixSample* fix = std::get_if<FixSample>(&sample)) {
      if (hidden(fix->t_s)) {
        withheld.push_back({fix->t_s, fix->latitude_deg, fix->longitude_deg});
        return;
      }
      fused.push_back({fix->t_s, fix->latitude_deg, fix->longitude_deg});
    }
    track.add_sample(sample);
  };
  const LogSummary summary = read_log_grid(
      options.log_path, config,
      [&](const GridStep& g) {
        const StepEstimates& e = pipeline.step(g);
        forward.push_back(position_of(g.t_s, track.step(g)));
        track.hold_inputs(track.inputs(e));
        grid_t.push_back(g.t_s);
        has_throttle = has_throttle || std::isfinite(g.throttle_pct);
        has_rudder = has_rudder || std::isfinite(g.rudder_pct);
        correlation[0].add(e.surge.input[kAie], g.throttle_pct);
        correlation[1].add(e.surge.input[kAugkf], g.throttle_pct);
        correlation[2].add(e.heading.input[kAie], g.rudder_pct);
        correlation[3].add(e.heading.input[kAugkf], g.rudder_pct);
      },
      read_options);
  track.smooth();
  std::vector<Position> smoothed;
  for (std::size_t k = 0; k < grid_t.size(); ++k)
    smoothed.push_back(position_of(grid_t[k], track.next_smoothed().smooth));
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
  const double fix_variance = std::pow(fix_sd_m(n_config), 2) +
                              (n_config.gps_bias ? std::pow(n_config.gps_bias_sd_m, 2) : 0.0);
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
  const nlohmann::json navigation = track.summary_json();
  nlohmann::json nis = nlohmann::json::object();
  for (const auto& [sensor, values] : navigation.at("sensors").items())
    nis[sensor] = values.at("mean_nis");
  nlohmann::json commands = nlohmann::json::object();
  if (has_throttle)
    commands["surge_vs_throttle"] = {{"aie", number_or_null(correlation[0].value())},
                                     {"augkf", number_or_null(correlation[1].value())}};
  if (has_rudder)
    commands["heading_vs_rudder"] = {{"aie", number_or_null(correlation[2].value())},
                                     {"augkf", number_or_null(correlation[3].value())}};
  WithholdResult result;
  result.json = {{"withheld",
                  {{"block_s", options.block_s},
                   {"period_s", options.period_s},
                   {"fixes", static_cast<std::int64_t>(withheld.size())},
                   {"scored", scored},
                   {"position_rmse_m",
                    {{"nav", number_or_null(nav.rms())},
                     {"smooth", number_or_null(smooth.rms())},
                     {"raw_interpolation", number_or_null(raw.rms())}}},
                   {"inside_95_ellipse",
                    {{"nav", static_cast<double>(nav_inside) / n},
                     {"smooth", static_cast<double>(smooth_inside) / n}}}}},
                 {"mean_nis", nis},
                 {"command_correlation", commands},
                 {"steps", static_cast<std::int64_t>(grid_t.size())}};
  std::ostringstream table;
  table.precision(3);
  table << "withheld GPS fixes: " << withheld.size() << " (" << options.block_s << " s of every "
        << options.period_s << " s), " << scored << " scored\n"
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
