#include "replay/estimate_columns.hpp"

#include <charconv>
#include <cmath>
#include <limits>

#include "common/number_format.hpp"

namespace jaia_aie {

namespace {

using Format = EstimateColumn::Format;
using Value = std::function<double(const EstimateRecord&)>;

const char* const kEstimatorMeaning[kEstimatorCount] = {
    "measured (interpolated onto the grid)", "adaptive input estimator (AIE)",
    "Kalman filter with the nominal input (KF)", "random-walk augmented Kalman filter (augKF)"};

void add(std::vector<EstimateColumn>& out, std::string name, std::string unit, std::string meaning,
         Value value) {
  out.push_back({std::move(name), std::move(unit), std::move(meaning), Format::kReal,
                 std::move(value), nullptr});
}

// One estimator's group: increments, inputs (filters that estimate one), heading, track.
void add_estimator(std::vector<EstimateColumn>& out, int est) {
  const std::string e = estimator_name(est);
  const std::string who = kEstimatorMeaning[est];
  const bool has_input = est == kAie || est == kAugkf;
  add(out, "dS_" + e + "_m", "m", "surge increment ΔS_k, " + who,
      [est](const EstimateRecord& r) { return r.e.surge.increment[est]; });
  if (has_input)
    add(out, "u_surge_" + e, "", "estimated surge input û_k (model input units), " + who,
        [est](const EstimateRecord& r) { return r.e.surge.input[est]; });
  add(out, "dtheta_" + e + "_rad", "rad", "heading increment Δθ_k, " + who,
      [est](const EstimateRecord& r) { return r.e.heading.increment[est]; });
  if (has_input)
    add(out, "u_heading_" + e, "", "estimated yaw input û_k (model input units), " + who,
        [est](const EstimateRecord& r) { return r.e.heading.input[est]; });
  add(out, "heading_" + e + "_deg", "deg", "heading in [0, 360), " + who,
      [est](const EstimateRecord& r) { return r.e.heading_deg[est]; });
  add(out, "north_" + e + "_m", "m", "track, metres north of the origin, " + who,
      [est](const EstimateRecord& r) { return r.e.north_m[est]; });
  add(out, "east_" + e + "_m", "m", "track, metres east of the origin, " + who,
      [est](const EstimateRecord& r) { return r.e.east_m[est]; });
  add(out, "lat_" + e + "_deg", "deg", "track latitude (WGS-84), " + who,
      [est](const EstimateRecord& r) { return r.e.lat_deg[est]; });
  add(out, "lon_" + e + "_deg", "deg", "track longitude (WGS-84), " + who,
      [est](const EstimateRecord& r) { return r.e.lon_deg[est]; });
}

void add_status(std::vector<EstimateColumn>& out, int est) {
  const std::string e = estimator_name(est);
  for (const bool surge : {true, false}) {
    EstimateColumn column;
    column.name = std::string("status_") + (surge ? "surge_" : "heading_") + e;
    column.meaning = std::string("status bits (jaia_aie/status.hpp) of the ") +
                     (surge ? "surge " : "heading ") + kEstimatorMeaning[est];
    column.format = Format::kStatus;
    column.status = [est, surge](const EstimateRecord& r) {
      return (surge ? r.e.surge : r.e.heading).status[est];
    };
    out.push_back(std::move(column));
  }
}

// The navigation filter's group ("nav": forward, "smooth": RTS smoother).
void add_navigation(std::vector<EstimateColumn>& out, bool smooth) {
  const std::string e = smooth ? "smooth" : "nav";
  const std::string who =
      smooth ? "navigation RTS smoother" : "navigation filter (forward, event-driven)";
  using Field = double NavigationPoint::*;
  auto column = [&](const std::string& name, const char* unit, const std::string& meaning,
                    Field field) {
    add(out, name, unit, meaning + ", " + who, [smooth, field](const EstimateRecord& r) {
      return (smooth ? r.nav.smooth : r.nav.nav).*field;
    });
  };
  column("north_" + e + "_m", "m", "metres north of the origin", &NavigationPoint::north_m);
  column("east_" + e + "_m", "m", "metres east of the origin", &NavigationPoint::east_m);
  column("lat_" + e + "_deg", "deg", "latitude (WGS-84)", &NavigationPoint::lat_deg);
  column("lon_" + e + "_deg", "deg", "longitude (WGS-84)", &NavigationPoint::lon_deg);
  column("heading_" + e + "_deg", "deg", "heading in [0, 360)", &NavigationPoint::heading_deg);
  column("speed_" + e + "_mps", "m/s", "speed through the water U", &NavigationPoint::speed_mps);
  column("course_" + e + "_deg", "deg", "course over ground in [0, 360) (current included)",
         &NavigationPoint::course_deg);
  column("sd_north_" + e + "_m", "m", "1σ of north", &NavigationPoint::sd_north_m);
  column("sd_east_" + e + "_m", "m", "1σ of east", &NavigationPoint::sd_east_m);
  column("sd_heading_" + e + "_deg", "deg", "1σ of the heading", &NavigationPoint::sd_heading_deg);
  column("sd_speed_" + e + "_mps", "m/s", "1σ of the speed", &NavigationPoint::sd_speed_mps);
}

// The log's ground truth (simulated logs; empty cells otherwise), named as the log's own truth
// columns (log/schema.hpp) so that one name means one quantity.
void add_truth(std::vector<EstimateColumn>& out) {
  using Field = double StepEstimates::Truth::*;
  auto column = [&](const char* name, const char* unit, const char* meaning, Field field) {
    add(out, name, unit, std::string(meaning) + ", ground truth of the log (empty without)",
        [field](const EstimateRecord& r) { return r.e.truth.*field; });
  };
  column("true_north_m", "m", "metres north of the origin", &StepEstimates::Truth::north_m);
  column("true_east_m", "m", "metres east of the origin", &StepEstimates::Truth::east_m);
  column("true_lat_deg", "deg", "latitude (WGS-84)", &StepEstimates::Truth::lat_deg);
  column("true_lon_deg", "deg", "longitude (WGS-84)", &StepEstimates::Truth::lon_deg);
  column("true_heading_deg", "deg", "heading in [0, 360)", &StepEstimates::Truth::heading_deg);
  column("true_speed_mps", "m/s", "surge speed", &StepEstimates::Truth::speed_mps);
}

// navigation_samples.csv's per-update columns of one sensor: innovation(s), their σ, NIS, gate.
void add_updates(std::vector<EstimateColumn>& out, NavigationSensor sensor) {
  struct Sensor {
    const char* unit_suffix;  // in the column names
    const char* unit;
    const char* axes[2];  // "" for a scalar sensor's one axis
  };
  static const Sensor kSensors[kNavigationSensors] = {{"m", "m", {"_north", "_east"}},
                                                      {"deg", "deg", {"", nullptr}},
                                                      {"mps", "m/s", {"", nullptr}},
                                                      {"deg", "deg", {"", nullptr}},
                                                      {"mps", "m/s", {"_north", "_east"}}};
  const Sensor& s = kSensors[sensor];
  const std::string name = kNavigationSensorNames[sensor];
  using Update = NavigationUpdate;
  auto value = [sensor](double (*read)(const Update&)) {
    return [sensor, read](const EstimateRecord& r) {
      return r.updates != nullptr ? read((*r.updates)[sensor])
                                  : std::numeric_limits<double>::quiet_NaN();
    };
  };
  for (int axis = 0; axis < 2 && s.axes[axis] != nullptr; ++axis) {
    const std::string suffix = name + s.axes[axis] + "_" + s.unit_suffix;
    const std::string which =
        s.axes[axis][0] != '\0' ? std::string(" (") + (s.axes[axis] + 1) + ")" : std::string();
    add(out, "innovation_" + suffix, s.unit,
        name + which + " innovation ν = measured − predicted at this update (fused or rejected)",
        axis == 0 ? value([](const Update& u) { return u.innovation[0]; })
                  : value([](const Update& u) { return u.innovation[1]; }));
    add(out, "sd_innovation_" + suffix, s.unit,
        name + which + " innovation's 1σ, √S (S = H P Hᵀ + R)",
        axis == 0 ? value([](const Update& u) { return u.sd[0]; })
                  : value([](const Update& u) { return u.sd[1]; }));
  }
  add(out, "nis_" + name, "", name + " NIS νᵀ S⁻¹ ν of this update",
      value([](const Update& u) { return u.nis; }));
  add(out, "gate_" + name, "", name + " χ² gate the NIS was tested against (rejected above it)",
      value([](const Update& u) { return u.gate; }));
}

// `per_sample`: navigation_samples.csv's rows, one per filter time, instead of grid steps.
void add_navigation_status(std::vector<EstimateColumn>& out, bool per_sample) {
  for (const bool smooth : {false, true}) {
    EstimateColumn column;
    column.name = smooth ? "status_smooth" : "status_nav";
    column.meaning = smooth ? "status bits (jaia_aie/status.hpp) of the smoother's step"
                     : per_sample
                         ? "status bits (jaia_aie/status.hpp) the navigation filter raised at "
                           "this time (its prediction and updates: rejections, resets per sensor)"
                         : "status bits (jaia_aie/status.hpp) the navigation filter raised "
                           "since the previous grid step (rejections, resets per sensor)";
    column.format = Format::kStatus;
    column.status = [smooth](const EstimateRecord& r) {
      return smooth ? r.nav.smooth.status : r.nav.nav.status;
    };
    out.push_back(std::move(column));
  }
}

void append_integer(std::string& out, std::int64_t value) {
  char buffer[24];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, static_cast<std::size_t>(result.ptr - buffer));
}

}  // namespace

std::vector<EstimateColumn> estimate_columns(bool trace, int theta_surge, int theta_heading) {
  std::vector<EstimateColumn> out;
  out.push_back({"k", "", "grid step index", Format::kInteger,
                 [](const EstimateRecord& r) { return static_cast<double>(r.k); }, nullptr});
  add(out, "t_s", "s", "time since the first grid step, k T",
      [](const EstimateRecord& r) { return r.t_s; });
  add(out, "log_time_s", "s",
      "the step's time on the log's own clock: seconds of time_s, or Unix seconds (time_us)",
      [](const EstimateRecord& r) { return r.log_time_s; });
  for (int est = kMeasured; est < kEstimatorCount; ++est) add_estimator(out, est);
  add_navigation(out, false);
  add_navigation(out, true);
  add(out, "dS_smooth_m", "m",
      "surge increment ΔS_k from the smoothed track (negative astern of its heading)",
      [](const EstimateRecord& r) { return r.nav.dS_smooth_m; });
  add(out, "dtheta_smooth_rad", "rad", "heading increment Δθ_k from the smoothed heading",
      [](const EstimateRecord& r) { return r.nav.dtheta_smooth_rad; });
  add_truth(out);
  for (int est = kFirstFilter; est < kEstimatorCount; ++est) add_status(out, est);
  add_navigation_status(out, false);
  if (!trace) return out;
  add(out, "z_surge", "m", "AIE surge innovation z_k = y_k - C x̂_k|k-1",
      [](const EstimateRecord& r) { return r.e.surge.innovation[kAie]; });
  add(out, "z_heading", "rad", "AIE heading innovation",
      [](const EstimateRecord& r) { return r.e.heading.innovation[kAie]; });
  for (int i = 0; i < theta_surge; ++i)
    add(out, "theta_surge_" + std::to_string(i), "", "AIE surge coefficient θ_" + std::to_string(i),
        [i](const EstimateRecord& r) { return r.theta[static_cast<std::size_t>(i)]; });
  for (int i = 0; i < theta_heading; ++i)
    add(out, "theta_heading_" + std::to_string(i), "",
        "AIE heading coefficient θ_" + std::to_string(i),
        [i, theta_surge](const EstimateRecord& r) {
          return r.theta[static_cast<std::size_t>(theta_surge + i)];
        });
  return out;
}

std::vector<EstimateColumn> navigation_sample_columns() {
  std::vector<EstimateColumn> out;
  add(out, "t_s", "s", "the filter time (a sample's or a grid step's), on t_s's clock",
      [](const EstimateRecord& r) { return r.t_s; });
  add(out, "log_time_s", "s",
      "the same time on the log's own clock: seconds of time_s, or Unix seconds (time_us)",
      [](const EstimateRecord& r) { return r.log_time_s; });
  add_navigation(out, false);
  add_navigation(out, true);
  add_navigation_status(out, true);
  for (int sensor = 0; sensor < kNavigationSensors; ++sensor)
    add_updates(out, static_cast<NavigationSensor>(sensor));
  return out;
}

std::string estimates_header(const std::vector<EstimateColumn>& columns) {
  std::string header;
  for (const EstimateColumn& column : columns) header += (header.empty() ? "" : ",") + column.name;
  return header;
}

void append_estimates_row(std::string& out, const std::vector<EstimateColumn>& columns,
                          const EstimateRecord& record, std::vector<NonFiniteCount>* counts) {
  for (std::size_t c = 0; c < columns.size(); ++c) {
    const EstimateColumn& column = columns[c];
    if (c > 0) out += ',';
    switch (column.format) {
      case Format::kInteger:
        append_integer(out, static_cast<std::int64_t>(column.value(record)));
        break;
      case Format::kStatus:
        append_integer(out, static_cast<std::int64_t>(column.status(record).bits));
        break;
      case Format::kReal: {
        const double value = column.value(record);
        if (std::isfinite(value))
          append_shortest(out, value);
        else if (counts != nullptr)
          ++(std::isnan(value) ? (*counts)[c].nan : (*counts)[c].inf);
        break;
      }
    }
  }
  out += '\n';
}

}  // namespace jaia_aie
