#include "synthetic_log.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <string>
#include <utility>

#include "common/geodesy.hpp"
#include "common/number_format.hpp"
#include "common/random.hpp"
#include "jaia_aie/angles.hpp"

namespace jaia_aie {

namespace {

/// Surge v' = -d/m v + thrust/m, yaw rate r' = -c/I r + torque/I, integrated by Euler sub-steps.
struct Vehicle {
  double north = 0.0, east = 0.0, heading = 0.3, speed = 0.0, yaw_rate = 0.0;

  void advance(double dt, double thrust, double torque) {
    const double mass = 3.0, drag = 2.0, inertia = 0.2, yaw_damping = 0.4;
    const int substeps = 10;
    const double h = dt / substeps;
    for (int s = 0; s < substeps; ++s) {
      speed += h * (-drag / mass * speed + thrust / mass);
      yaw_rate += h * (-yaw_damping / inertia * yaw_rate + torque / inertia);
      heading += h * yaw_rate;
      north += h * speed * std::cos(heading);
      east += h * speed * std::sin(heading);
    }
  }
};

std::string header_line(const SyntheticLogOptions& o) {
  std::string line = o.time_us ? "time_us" : "time_s";
  line += ",lat_deg,lon_deg,heading_deg";
  if (o.sog) line += ",sog_mps";
  line += ",throttle_pct,rudder_pct";
  if (o.truth)
    line +=
        ",true_lat_deg,true_lon_deg,true_heading_deg,true_speed_mps,true_thrust_n,"
        "true_yaw_torque_nm";
  return line + '\n';
}

void append_time(std::string& line, const SyntheticLogOptions& o, double t) {
  if (o.time_us) {
    char buffer[24];
    const auto us = static_cast<std::int64_t>(std::llround((o.start_time_s + t) * 1e6));
    line.append(buffer, std::to_chars(buffer, buffer + sizeof buffer, us).ptr);
  } else {
    append_fixed(line, o.start_time_s + t, 3);
  }
}

/// ",value" for each (value, decimals).
void append_cells(std::string& line, std::initializer_list<std::pair<double, int>> cells) {
  for (const auto& [value, decimals] : cells) {
    line += ',';
    append_fixed(line, value, decimals);
  }
}

}  // namespace

void write_synthetic_log(std::ostream& out, const SyntheticLogOptions& o) {
  const LocalPlane plane(o.origin_lat_deg, o.origin_lon_deg);
  // One stream per noise source (common/random.hpp).
  RandomStream gps_north_noise(o.seed, 0), gps_east_noise(o.seed, 1), heading_noise(o.seed, 2),
      sog_noise(o.seed, 3);
  out << header_line(o);
  std::string line;
  Vehicle vehicle;
  const double dt = 1.0 / o.rate_hz;
  for (std::int64_t row = 0; row < o.rows; ++row) {
    const double t = static_cast<double>(row) * dt;
    const double throttle = 40.0 + 20.0 * std::sin(2.0 * kPi<double> * t / 45.0);
    const double rudder = 35.0 * std::sin(2.0 * kPi<double> * t / 30.0) + 10.0;
    const double thrust = 0.05 * throttle;
    const double torque = 0.002 * rudder;
    if (row > 0) vehicle.advance(dt, thrust, torque);
    const double heading_deg = wrap_360(vehicle.heading * kDegreesPerRadian);

    append_time(line, o, t);
    const bool in_gap = t >= o.gps_gap_start_s && t < o.gps_gap_start_s + o.gps_gap_length_s;
    const bool fix = row % o.gps_every == 0 && !in_gap;
    const double noise_n = gps_north_noise.normal() * o.gps_noise_m;
    const double noise_e = gps_east_noise.normal() * o.gps_noise_m;
    const double noise_h = heading_noise.normal() * o.heading_noise_deg;
    const double noise_v = sog_noise.normal() * o.sog_noise_mps;
    if (fix) {
      double lat = 0.0, lon = 0.0;
      plane.reverse(vehicle.north + noise_n, vehicle.east + noise_e, lat, lon);
      append_cells(line, {{lat, 8}, {lon, 8}});
    } else {
      line += ",,";
    }
    append_cells(line, {{wrap_360(heading_deg + noise_h), 2}});
    if (o.sog) {
      line += ',';
      if (fix) append_fixed(line, std::fabs(vehicle.speed + noise_v), 3);
    }
    append_cells(line, {{throttle, 1}, {rudder, 1}});
    if (o.truth) {
      double true_lat = 0.0, true_lon = 0.0;
      plane.reverse(vehicle.north, vehicle.east, true_lat, true_lon);
      append_cells(line, {{true_lat, 9},
                          {true_lon, 9},
                          {heading_deg, 4},
                          {vehicle.speed, 4},
                          {thrust, 4},
                          {torque, 5}});
    }
    line += '\n';
    if (line.size() > (1 << 16)) {
      out.write(line.data(), static_cast<std::streamsize>(line.size()));
      line.clear();
    }
  }
  out.write(line.data(), static_cast<std::streamsize>(line.size()));
}

std::string write_synthetic_log_file(const std::string& path, const SyntheticLogOptions& options) {
  std::ofstream out(path);
  write_synthetic_log(out, options);
  return path;
}

}  // namespace jaia_aie
