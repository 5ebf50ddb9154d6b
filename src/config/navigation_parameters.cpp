// The navigation filter's block ("navigation": {"input_source": {...}, ...}): each key declared
// once (config_parameters.hpp), its default NavigationConfig's, its row of docs/configuration.md
// generated from here (`jaia-aie model --config-table navigation`; test config_table_docs).
#include "common/errors.hpp"
#include "config/config_parameters.hpp"
#include "config/config_sections.hpp"

namespace jaia_aie::config_sections {

using json = nlohmann::json;
namespace rule = number_rule;
using config_parameters::Custom;
using config_parameters::nested;
using config_parameters::Parameters;

namespace {

InputSource parse_input_source(const JsonValue& value) {
  const json& v = value.json();
  if (v.is_string())
    if (const auto source = parse_input_source_name(v.get<std::string>())) return *source;
  value.fail_expected(filter_names::input_source_choices('"'));
}

constexpr const char* kSourceValues = "`\"aie\"`, `\"augkf\"`, `\"nominal\"`, `\"none\"`";
const Custom<NavigationConfig> kSurgeSource = {
    [](const JsonValue& v, NavigationConfig& n) { n.input_source.surge = parse_input_source(v); },
    [](const NavigationConfig& n) { return json(input_source_name(n.input_source.surge)); },
    nullptr, kSourceValues};
const Custom<NavigationConfig> kHeadingSource = {
    [](const JsonValue& v, NavigationConfig& n) { n.input_source.heading = parse_input_source(v); },
    [](const NavigationConfig& n) { return json(input_source_name(n.input_source.heading)); },
    nullptr, kSourceValues};

bool boolean_of(const JsonValue& v) {
  if (!v.json().is_boolean()) v.fail_expected("true or false");
  return v.json().get<bool>();
}

/// navigation.fix_quality: {"rtk_fixed": {"use": .., "sd_m": .., "gps_bias": ..}, ...}; an invalid
/// fix (quality 0) is never used, so it has no key.
void parse_fix_quality(const JsonValue& value, NavigationConfig& n) {
  JsonFields qualities;
  for (int q = 1; q < kFixQualities; ++q) {
    FixQualityRule& entry = n.fix_quality[static_cast<std::size_t>(q)];
    qualities.emplace_back(
        kFixQualityNames[q],
        bind_object({
            {"use", [&entry](const JsonValue& v) { entry.use = boolean_of(v); }},
            {"sd_m",
             [&entry](const JsonValue& v) {
               if (v.json().is_null())
                 entry.sd_m.reset();
               else
                 entry.sd_m = v.number(rule::positive());
             }},
            {"gps_bias", [&entry](const JsonValue& v) { entry.gps_bias = boolean_of(v); }},
        }));
  }
  bind_object(std::move(qualities))(value);
}

json fix_quality_json(const NavigationConfig& n) {
  json out = json::object();
  for (int q = 1; q < kFixQualities; ++q) {
    const FixQualityRule& entry = n.fix_quality[static_cast<std::size_t>(q)];
    out[kFixQualityNames[q]] = {{"use", entry.use},
                                {"sd_m", entry.sd_m ? json(*entry.sd_m) : json(nullptr)},
                                {"gps_bias", entry.gps_bias}};
  }
  return out;
}

/// The default rules in words, from default_fix_quality(): the qualities that differ from
/// "used, gps_sd_m's σ, with the GPS-bias state".
std::string fix_quality_defaults(const NavigationConfig&) {
  const auto rules = default_fix_quality();
  std::string rejected, own_sd, no_bias;
  auto add = [](std::string& list, const std::string& item) {
    list += (list.empty() ? "" : ", ") + item;
  };
  for (int q = 1; q < kFixQualities; ++q) {
    const FixQualityRule& r = rules[static_cast<std::size_t>(q)];
    const std::string name = std::string("`") + kFixQualityNames[q] + "`";
    if (!r.use) add(rejected, name);
    if (r.sd_m) add(own_sd, config_parameters::detail::default_cell(*r.sd_m) + " for " + name);
    if (!r.gps_bias) add(no_bias, name);
  }
  return "`use` false for " + rejected + "; `sd_m` " + own_sd + ", `null` otherwise; `gps_bias` " +
         "false for " + no_bias + "; otherwise `use` and `gps_bias` true";
}

const Custom<NavigationConfig> kFixQuality = {
    parse_fix_quality, fix_quality_json, fix_quality_defaults,
    "`{\"<quality>\": {\"use\": …, \"sd_m\": …, \"gps_bias\": …}}`, `<quality>` one of "
    "`autonomous`, "
    "`dgps`, `pps`, `rtk_fixed`, `rtk_float`, `dead_reckoning`, `manual`, `simulation`"};

const NumberRule kNoRule{};  // a flag or a custom value: no number to check

}  // namespace

const Parameters<NavigationConfig>& navigation_config_parameters() {
  static const Parameters<NavigationConfig> parameters = {
      {"input_source.surge", kSurgeSource, kNoRule, "",
       "the input u_s that drives U' = −a_s U + γ_s b_s u_s: the AIE's or the augmented KF's "
       "estimate on the grid (held over each grid step), the known-input KF's input "
       "(`kf.nominal_input`, or with `kf.input` `\"command\"` the logged command through "
       "`kf.command_*`: the vehicle's own commands through an identified model, "
       "[evaluation.md](evaluation.md#navigation-goals-issue-10) says what that gave), or none (a "
       "random walk: the generic kinematic filter). The default is `\"none\"`: with the paper's "
       "AIE settings the AIE-driven filter is worse than the kinematic one and than the raw GPS "
       "([evaluation.md](evaluation.md#navigation-goals-issue-10)); after `jaia-aie tune`, compare "
       "both on your log"},
      {"input_source.heading", kHeadingSource, kNoRule, "",
       "the input u_h of r' = −a_h r + γ_h b_h u_h"},
      {"gps_sd_m", &NavigationConfig::gps_sd_m, rule::positive(), "m",
       "1σ per axis of a fix's error as the filter assumes it. `null`: 1.49 with "
       "`gps_bias.enabled` (the white part: a u-blox M8's CEP of 2.5 m is σ = 2.5 / 1.1774 = 2.12 "
       "m per axis in all, split as the simulator documents it into white √2.23 = 1.49 m and the "
       "correlated part below, which the GPS-bias states carry), 2.12 without them (the white part "
       "must then carry it all)"},
      {"fix_quality", kFixQuality, kNoRule, "",
       "how a fix of one GGA quality (the log's `gps_quality`: `autonomous` 1, `dgps` 2, `pps` 3, "
       "`rtk_fixed` 4, `rtk_float` 5, `dead_reckoning` 6, `manual` 7, `simulation` 8) is taken: "
       "`use` (true, false): whether it is used; a rejected fix is counted in `summary.json` "
       "`input.fixes_rejected_quality`. Quality 0 (`invalid`) is always rejected and has no key. A "
       "fix without a `gps_quality` is `autonomous`. `sd_m` (m, > 0 or `null`): its 1σ per axis; "
       "`null`: `gps_sd_m`'s rule. RTK fixed: a survey receiver's 0.01 m + 1 ppm CEP (u-blox "
       "ZED-F9P data sheet) is σ 0.0085 m per axis at the base, 0.017 m at 10 km; 0.02 m covers "
       "baselines to ~12 km. RTK float: decimetres while the ambiguities converge; 0.5 m is the "
       "upper part of what receivers report (not measured here). DGPS keeps the autonomous budget: "
       "the M8's SBAS CEP (2.0 m) is only 20 % below its autonomous 2.5 m. `gps_bias` (true, "
       "false): whether the GPS-bias states (below) apply to it: off, the fix is position + white "
       "noise of its σ (an RTK fix has no metre-level error drifting over minutes). On the RTK "
       "USV's logs (quality 4, [formats.md](formats.md#nmea-0183)) the smoothed track was "
       "0.07–0.32 m from the fixes (RMS after 30 s; 5.4 m on 202412051751, which diverged) with "
       "the M8 budget for every fix, and is within 0.05 m on all 7 as logged with these defaults "
       "([evaluation.md](evaluation.md#real-logs))"},
      {"fix_sd_from_log", &NavigationConfig::fix_sd_from_log, kNoRule, "",
       "a fix's own σ (the log's `fix_sd_m` column: NMEA GST's √((σ_lat² + σ_lon²) / 2)) replaces "
       "its quality's `sd_m`; its quality still decides `use` and `gps_bias`"},
      {"hdop_reference", &NavigationConfig::hdop_reference, rule::positive(), "1",
       "with a value h₀, a fix's σ (its quality's or `gps_sd_m`, never its own GST σ) is scaled by "
       "max(1, HDOP / h₀); `null`: HDOP is not used (the M8 budget already holds for a typical "
       "HDOP ≈ 1; set h₀ = 1 to widen fixes of a poor geometry)"},
      {"gps_bias.enabled", nested<&NavigationConfig::gps_bias, &GpsBiasConfig::enabled>(), kNoRule,
       "",
       "the GPS-bias states: a fix is position + b_gps + white, b_gps per axis first-order "
       "Gauss–Markov (docs/navigation.md)"},
      {"gps_bias.sd_m", nested<&NavigationConfig::gps_bias, &GpsBiasConfig::sd_m>(),
       rule::positive(), "m",
       "stationary σ of b_gps per axis (the M8's CEP budget less the white part)"},
      {"gps_bias.time_constant_s",
       nested<&NavigationConfig::gps_bias, &GpsBiasConfig::time_constant_s>(), rule::positive(),
       "s", "τ of b_gps (published GPS error models use 60–300 s)"},
      {"compass_bias", &NavigationConfig::compass_bias, kNoRule, "",
       "the compass-bias state (a random walk, docs/navigation.md). Off since 2026-12-23: a real "
       "boat crabs, so COG and the track cannot tell the compass's bias from the crab, and the "
       "state took up course minus heading (the heading 1.2–6× worse than the raw compass on real "
       "runs, docs/navigation.md, \"Real boats\"). On suits a boat known not to crab: on the "
       "simulator's boat it cut the smoothed heading error by up to 2.9× (docs/evaluation.md). "
       "Without COG it is unobservable; the library's default (`default_navigation_settings`) is "
       "off too"},
      {"compass_bias_sd_deg", &NavigationConfig::compass_bias_sd_deg, rule::positive(), "deg",
       "the compass bias's prior σ (its initial variance): the BNO080 data sheet's static heading "
       "error. Until the vehicle turns it decides how much of COG's difference from the compass "
       "the bias takes rather than a cross-track current; 5° (the library's generic value, "
       "replay's before 2026-12-22) put the forward heading of a straight run at 1.22× the raw "
       "compass, 3° at 0.98× (development seeds, docs/navigation.md, \"The compass bias's "
       "prior\"). Set it to your compass's bias budget"},
      {"heading_offset_deg", &NavigationConfig::heading_offset_deg, rule::finite(), "deg",
       "the compass's mounting offset, added to every logged heading as the log is read (before "
       "the grid, the increments' sign and the navigation filter): a compass or dual-antenna "
       "baseline not along the keel. It is the constant part of heading − course; the varying part "
       "(the crab) is the navigation filter's. `tune` estimates it and writes it when it is 10° or "
       "more (docs/tuning.md, \"The heading offset\")"},
      {"velocity_vector", &NavigationConfig::velocity_vector, kNoRule, "",
       "SOG and COG of one row fused as one ground-velocity vector SOG (cos COG, sin COG), σ "
       "`sog_sd_mps` per axis, at any speed, whose reset never touches the heading; false: as two "
       "scalars, COG only above 0.5 m/s (before 2026-12-23). On the real runs it took the smoothed "
       "position from 0.38–0.66× the raw fixes' error to 0.25–0.56× (docs/navigation.md, \"Real "
       "boats\")"},
      {"heading_sd_deg", &NavigationConfig::heading_sd_deg, rule::positive(), "deg",
       "1σ of a compass heading's error as the filter assumes it. `null`: 2.1 (the default, "
       "without `compass_bias`), 1 with `compass_bias` (the white part: a BNO08x-class AHRS's "
       "~2.1° split as the simulator documents it into white 1°, a constant 1.5° and a drift of σ "
       "1° over 600 s, the last two the compass-bias state's), the whole error 2.1 without it "
       "(docs/navigation.md, \"The compass variance\"). Before 2026-12-22 the default was 2 "
       "whatever `compass_bias`"},
      {"sog_sd_mps", &NavigationConfig::sog_sd_mps, rule::positive(), "m/s",
       "1σ of the Doppler speed over ground (u-blox M8), and of each axis of the ground-velocity "
       "vector (`velocity_vector`); for a COG fused alone its σ is this over the speed (not below "
       "the filter's 0.5 m/s minimum course speed)"},
      {"crab_sd_deg", &NavigationConfig::crab_sd_deg, rule::range(0.0, 90.0), "deg",
       "1σ of a crab the filter does not estimate (course = heading + β, β white): the "
       "ground-velocity vector's σ across the heading grows by σ_β U, nothing at a drift. 0: none "
       "(the filter before 2026-12-24). 3°, the few degrees by which a real hull's crab moves with "
       "the waves and the steering: under way on the RTK USV's consumer copies the forward heading "
       "went from 1.22–1.24× to 0.90–1.02× the raw compass's error; on the simulator, whose hull "
       "hardly crabs, the heading and speed improved and the position lost 1–2 % "
       "(docs/navigation.md, \"The heading goals (issue 25), measured\")"},
      {"process_noise.speed",
       nested<&NavigationConfig::process_noise, &ProcessNoiseConfig::speed>(), rule::non_negative(),
       "m²/s³",
       "q_U, the speed's process noise; `null` = the library's default for the input source "
       "(`default_navigation_settings`); `jaia-aie tune` sets it "
       "([tuning.md](tuning.md#the-navigation-filter---channels-nav)). With the speed-noise "
       "schedule on, it is q₀, the noise under a steady throttle"},
      {"process_noise.yaw", nested<&NavigationConfig::process_noise, &ProcessNoiseConfig::yaw>(),
       rule::non_negative(), "rad²/s³",
       "q_r, the yaw rate's; as above. With the yaw-noise schedule on, it is q_r only until the "
       "log's first rudder command"},
      {"process_noise.heading",
       nested<&NavigationConfig::process_noise, &ProcessNoiseConfig::heading>(),
       rule::non_negative(), "rad²/s", "q_ψ, the heading's; as above"},
      {"process_noise.current",
       nested<&NavigationConfig::process_noise, &ProcessNoiseConfig::current>(),
       rule::non_negative(), "m²/s³", "q_c, the current's; as above"},
      {"process_noise.sway", nested<&NavigationConfig::process_noise, &ProcessNoiseConfig::sway>(),
       rule::non_negative(), "m²/s³",
       "q_v, the ground velocity's white acceleration across the heading (sway, leeway, waves), "
       "taken up by the current states (docs/navigation.md, \"Sway noise\"); as above"},
      {"yaw_noise_schedule.enabled",
       nested<&NavigationConfig::yaw_noise_schedule, &YawNoiseScheduleConfig::enabled>(), kNoRule,
       "",
       "the yaw rate's process noise follows the rudder command (`rudder_pct`): q_r(c) = q₀ + (q₁ "
       "− q₀) · min(1, (c / c₁)²) (docs/navigation.md, \"The yaw-rate noise schedule\"). `null`: "
       "on when `input_source.heading` is `\"none\"` (the kinematic yaw rate its values were "
       "measured with), off otherwise. A log without `rudder_pct`, or before its first command, "
       "is scheduled by the compass's innovations (`compass_window_s`)"},
      {"yaw_noise_schedule.quiet_noise",
       nested<&NavigationConfig::yaw_noise_schedule, &YawNoiseScheduleConfig::quiet_noise>(),
       rule::non_negative(), "rad²/s³",
       "q₀, the noise with the rudder centred; `null`: 0.002 (a yaw acceleration of 0.045 rad/s² "
       "over a second that no command explains: a wave, a gust)"},
      {"yaw_noise_schedule.full_noise",
       nested<&NavigationConfig::yaw_noise_schedule, &YawNoiseScheduleConfig::full_noise>(),
       rule::non_negative(), "rad²/s³",
       "q₁, the noise at \\|c\\| ≥ c₁; `null`: 0.24 (full rudder takes r to r_max ≈ 0.96 rad/s "
       "within the yaw time constant I / N_r ≈ 0.43 s: a 3σ change over it is (0.96 / 3)² / 0.43)"},
      {"yaw_noise_schedule.full_command_pct",
       nested<&NavigationConfig::yaw_noise_schedule, &YawNoiseScheduleConfig::full_command_pct>(),
       rule::positive(), "%",
       "c₁, the command of full noise; `null`: 100 (full rudder, where q₁ was derived; the "
       "rudder's share of the yaw acceleration goes as c, its variance as c²)"},
      {"yaw_noise_schedule.compass_window_s",
       nested<&NavigationConfig::yaw_noise_schedule, &YawNoiseScheduleConfig::compass_window_s>(),
       rule::non_negative(), "s",
       "without commands (before the first `rudder_pct`, or none in the log) the compass's "
       "innovations schedule q_r, from `compass_quiet_fraction` of `process_noise.yaw` to all of "
       "it (a turn the kinematic model does not predict is a run of large innovations; "
       "docs/navigation.md, \"The yaw-rate noise schedule\"): the time constant of their running "
       "mean NIS; `null`: 0.5 (about the yaw "
       "time constant, over which a turn's onset builds up); 0: `process_noise.yaw` throughout"},
      {"yaw_noise_schedule.compass_full_nis",
       nested<&NavigationConfig::yaw_noise_schedule, &YawNoiseScheduleConfig::compass_full_nis>(),
       rule::range(1.5, 100.0), "",
       "the running mean NIS at which q_r reaches `process_noise.yaw`; `null`: 4 (innovations of "
       "2σ RMS, which three readings of a fitting model exceed with probability 0.007)"},
      {"yaw_noise_schedule.compass_quiet_fraction",
       nested<&NavigationConfig::yaw_noise_schedule,
              &YawNoiseScheduleConfig::compass_quiet_fraction>(),
       rule::unit_interval_open_closed(), "",
       "q_r as a fraction of `process_noise.yaw` while the running mean NIS is at most 1; "
       "`null`: 0.1 (a decade below the hardest turn: q₀ lagged the simulated hard turns)"},
      {"speed_noise_schedule.enabled",
       nested<&NavigationConfig::speed_noise_schedule, &SpeedNoiseScheduleConfig::enabled>(),
       kNoRule, "",
       "the speed's process noise follows the throttle command (`throttle_pct`): q_U = q₀ + "
       "max(0, q₁ − q₀) · min(1, (d / d₁)²), q₀ = `process_noise.speed`, d the command less its "
       "exponential mean over `window_s` (docs/navigation.md, \"The speed-noise schedule\"). "
       "`null`: on when `input_source.surge` is `\"none\"`, off otherwise. A log without "
       "`throttle_pct` keeps q₀"},
      {"speed_noise_schedule.full_noise",
       nested<&NavigationConfig::speed_noise_schedule, &SpeedNoiseScheduleConfig::full_noise>(),
       rule::non_negative(), "m²/s³",
       "q₁, the noise at \\|d\\| ≥ d₁; `null`: 0.3 (a full throttle step takes the default "
       "vehicle from rest to its top speed, ~2 m/s, within its surge time constant 1/a ≈ 1.5 s: a "
       "3σ change over it is (2 / 3)² / 1.5)"},
      {"speed_noise_schedule.full_change_pct",
       nested<&NavigationConfig::speed_noise_schedule,
              &SpeedNoiseScheduleConfig::full_change_pct>(),
       rule::positive(), "%", "d₁, the departure of full noise; `null`: 100 (a full step)"},
      {"speed_noise_schedule.window_s",
       nested<&NavigationConfig::speed_noise_schedule, &SpeedNoiseScheduleConfig::window_s>(),
       rule::positive(), "s",
       "the time constant of the command's mean; `null`: 1/a of the library's surge preset, "
       "1.51 s, whatever `surge.model` says (after a step the departure decays as the "
       "acceleration does)"},
  };
  return parameters;
}

void parse_navigation(const JsonObject& node, NavigationConfig& n) {
  node.bind(config_parameters::bind_parameters(navigation_config_parameters(), n));
}

json navigation_json(const NavigationConfig& n) {
  return config_parameters::parameters_json(navigation_config_parameters(), n);
}

}  // namespace jaia_aie::config_sections
