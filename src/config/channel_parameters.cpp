// A channel's blocks other than its model: the noise (<ch>.noise), the AIE (<ch>.aie with its
// health and variable_forgetting), the known-input KF (<ch>.kf) and the augmented KF
// (<ch>.augkf): each key declared once (config_parameters.hpp); defaults the channel presets'
// (jaia_aie/presets.hpp), the tables of docs/configuration.md generated from here (`jaia-aie
// model --config-table kf`). The cross-key rules (a matrix's size and definiteness, short_window
// below long_window) are checked here as each block is parsed.
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "common/json_text.hpp"
#include "config/config_parameters.hpp"
#include "config/config_sections.hpp"
#include "jaia_aie/presets.hpp"

namespace jaia_aie::config_sections {

using json = nlohmann::json;
using config_parameters::Custom;
using config_parameters::integer_rule;
using config_parameters::Parameters;
using config_parameters::parameters_json;
using config_parameters::parse_parameters;
namespace rule = number_rule;

namespace {

/// A square matrix given as a scalar (s I), a list of n numbers (the diagonal) or an n×n list
/// of lists; must be symmetric.
template <class Matrix>
Matrix square_matrix(const JsonValue& value, int n) {
  const json& v = value.json();
  const std::string expectation = "a number, a list of " + std::to_string(n) +
                                  " numbers (a diagonal) or a " + std::to_string(n) + "x" +
                                  std::to_string(n) + " list of lists";
  Matrix m = Matrix::Zero(n, n);
  auto element = [&](const json& e) {
    if (!e.is_number() || !std::isfinite(e.get<double>())) value.fail_expected(expectation);
    return e.get<double>();
  };
  if (v.is_number()) {
    m = Matrix::Identity(n, n) * element(v);
  } else if (v.is_array() && static_cast<int>(v.size()) == n &&
             std::all_of(v.begin(), v.end(), [](const json& e) { return e.is_number(); })) {
    for (int i = 0; i < n; ++i) m(i, i) = element(v[static_cast<std::size_t>(i)]);
  } else if (v.is_array() && static_cast<int>(v.size()) == n) {
    for (int i = 0; i < n; ++i) {
      const json& row = v[static_cast<std::size_t>(i)];
      if (!row.is_array() || static_cast<int>(row.size()) != n) value.fail_expected(expectation);
      for (int j = 0; j < n; ++j) m(i, j) = element(row[static_cast<std::size_t>(j)]);
    }
    if (((m - m.transpose()).cwiseAbs().maxCoeff()) > 1e-12 * m.cwiseAbs().maxCoeff())
      value.fail_expected("a symmetric matrix");
  } else {
    value.fail_expected(expectation);
  }
  return m;
}

/// A multiple of the identity is written as the number, any other matrix as its rows.
json matrix_json(const Eigen::MatrixXd& m) {
  if (m.rows() == m.cols() &&
      m.isApprox(Eigen::MatrixXd::Identity(m.rows(), m.cols()) * m(0, 0), 0.0))
    return m(0, 0);
  json rows = json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    json row = json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(row);
  }
  return rows;
}

/// A default matrix as the docs write it: "0.5 I", "I", "diag(1e-4, 0.01, 0)" or its rows.
std::string matrix_text(const Eigen::MatrixXd& m) {
  auto number = [](double x) { return config_parameters::detail::default_cell(json(x)); };
  if (m.isApprox(Eigen::MatrixXd::Identity(m.rows(), m.cols()) * m(0, 0), 0.0))
    return m(0, 0) == 1.0 ? "I" : number(m(0, 0)) + " I";
  if (m.isDiagonal(0.0)) {
    std::string out = "diag(";
    for (Eigen::Index i = 0; i < m.rows(); ++i) out += (i ? ", " : "") + number(m(i, i));
    return out + ")";
  }
  return dump_json(matrix_json(m));
}

using Noise = NoiseSettings<double>;
using Aie = AieSettings<double>;

const Custom<Noise> kV1 = {
    [](const JsonValue& v, Noise& n) {
      n.V1 = square_matrix<Eigen::Matrix3d>(v, 3);
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(n.V1);
      if (eigen.eigenvalues().minCoeff() < -1e-12 * n.V1.cwiseAbs().maxCoeff())
        v.fail("expected a positive semidefinite matrix");
    },
    [](const Noise& n) { return matrix_json(n.V1); },
    [](const Noise& n) { return matrix_text(n.V1); }, "symmetric positive semidefinite"};
const Custom<Noise> kP0 = {[](const JsonValue& v, Noise& n) {
                             n.P0 = square_matrix<Eigen::Matrix3d>(v, 3);
                             if (n.P0.llt().info() != Eigen::Success)
                               v.fail("expected a positive definite matrix");
                           },
                           [](const Noise& n) { return matrix_json(n.P0); },
                           [](const Noise& n) { return matrix_text(n.P0); },
                           "symmetric positive definite"};
const Custom<Noise> kX0 = {
    [](const JsonValue& x0, Noise& n) {
      const json& v = x0.json();
      if (!v.is_array() || v.size() != 3 ||
          !std::all_of(v.begin(), v.end(), [](const json& e) { return e.is_number(); }))
        x0.fail_expected("a list of 3 numbers [p, v, p_prev]");
      for (int i = 0; i < 3; ++i) n.x0(i) = v[static_cast<std::size_t>(i)].get<double>();
    },
    [](const Noise& n) {
      return json::array({n.x0(0), n.x0(1), n.x0(2)});
    },
    [](const Noise& n) {
      std::string out = "[";
      for (int i = 0; i < 3; ++i)
        out += (i ? ", " : "") + config_parameters::detail::default_cell(json(n.x0(i)));
      return out + "]";
    },
    "a list of 3 numbers"};

/// Rθ at the size ne gives (ne is declared before it, so a file's new ne applies).
const Custom<Aie> kRtheta = {[](const JsonValue& v, Aie& a) {
                               a.Rtheta = square_matrix<Aie::ThetaMatrix>(v, 2 * a.ne + 1);
                               if (Eigen::LLT<Aie::ThetaMatrix>(a.Rtheta).info() != Eigen::Success)
                                 v.fail("expected a positive definite matrix");
                             },
                             [](const Aie& a) { return matrix_json(a.Rtheta); },
                             [](const Aie& a) {
                               const std::string size = std::to_string(2 * a.ne + 1);
                               return matrix_text(a.Rtheta) + " (" + size + " × " + size + ")";
                             },
                             "`lθ × lθ`, symmetric positive definite"};

const Custom<Aie> kForgetting = {
    [](const JsonValue& value, Aie& a) {
      const json& v = value.json();
      if (v == "constant")
        a.forgetting = AieForgetting::kConstant;
      else if (v == "variable")
        a.forgetting = AieForgetting::kVariable;
      else
        value.fail_expected("\"constant\" or \"variable\"");
    },
    [](const Aie& a) {
      return json(a.forgetting == AieForgetting::kVariable ? "variable" : "constant");
    },
    nullptr, "`\"constant\"`, `\"variable\"`"};

/// The default Rθ is a multiple of the identity; a changed ne keeps that multiple.
double default_rtheta_scale(Channel channel) {
  const ChannelPreset<double> preset =
      channel == Channel::kSurge ? surge_preset<double>() : heading_preset<double>();
  return preset.aie.Rtheta(0, 0);
}

KfInput parse_kf_input(const JsonValue& value) {
  const json& v = value.json();
  if (v == "nominal") return KfInput::kNominal;
  if (v == "command") return KfInput::kCommand;
  value.fail_expected("\"nominal\" or \"command\"");
}

const Custom<KfConfig> kKfInput = {
    [](const JsonValue& v, KfConfig& kf) { kf.input = parse_kf_input(v); },
    [](const KfConfig& kf) { return json(kf.input == KfInput::kCommand ? "command" : "nominal"); },
    nullptr, "`\"nominal\"`, `\"command\"`"};

const NumberRule kNotANumber{};  // a custom value: no number to check

const Custom<ChannelConfig> kMeasurement = {
    [](const JsonValue& value, ChannelConfig& c) {
      const json& v = value.json();
      c.measurement_from_log = v == "auto";
      if (v == "gps_difference")
        c.measurement = SurgeMeasurement::kGpsDifference;
      else if (v == "auto" || v == "gps_along_heading")
        c.measurement = SurgeMeasurement::kGpsAlongHeading;
      else if (v == "sog")
        c.measurement = SurgeMeasurement::kSog;
      else
        value.fail_expected("\"auto\", \"gps_difference\", \"gps_along_heading\" or \"sog\"");
    },
    [](const ChannelConfig& c) { return json(configured_surge_measurement_name(c)); }, nullptr,
    "`\"auto\"`, `\"gps_difference\"`, `\"gps_along_heading\"`, `\"sog\"`"};

}  // namespace

const Parameters<ChannelConfig>& surge_parameters() {
  static const Parameters<ChannelConfig> parameters = {
      {"measurement", kMeasurement, kNotANumber, "",
       "the surge increment: the distance between consecutive interpolated fixes, their "
       "difference's part along the heading (signed, unbiased; needs a heading along the keel, "
       "or `navigation.heading_offset_deg`), `step_s` × the mean of two interpolated speeds "
       "over ground (needs `sog_mps`), or `\"auto\"` (the default): `\"sog\"` if the log's "
       "first grid step with a surge increment has one from the speed over ground, else "
       "`\"gps_along_heading\"`, as `tune` chooses"},
  };
  return parameters;
}

const Parameters<KfConfig>& kf_parameters() {
  static const Parameters<KfConfig> parameters = {
      {"nominal_input", &KfConfig::nominal_input, number_rule::finite(), "unit of u",
       "the baseline filter's constant known input (the paper's `u = 1`)"},
      {"input", kKfInput, kNotANumber, "",
       "`\"command\"`: feed the baseline filter the logged command (`throttle_pct` for surge, "
       "`rudder_pct` for heading, held between samples, 0 before the first) as `command_scale · "
       "(c + command_offset)`, 0 inside the dead band; the log must have the column. Meant for a "
       "model from `identify log -o`, which fits b for scale 1 and writes `command_offset`"},
      {"command_scale", &KfConfig::command_scale, number_rule::finite(), "unit of u per %",
       "see `input`"},
      {"command_offset", &KfConfig::command_offset, number_rule::finite(), "%",
       "see `input` (`identify log -o` writes its fitted offset)"},
      {"command_dead_band", &KfConfig::command_dead_band, number_rule::non_negative(), "%",
       "commands with `|c|` ≤ this give u = 0"},
  };
  return parameters;
}

const Parameters<AugmentedKfSettings<double>>& augkf_parameters() {
  using Augkf = AugmentedKfSettings<double>;
  static const Parameters<Augkf> parameters = {
      {"q_u", &Augkf::q_u, number_rule::non_negative(), "u² per step",
       "random-walk variance of the input state (heading torque changes faster)"},
      {"input_variance0", &Augkf::input_variance0, number_rule::positive(), "u²",
       "initial variance of the input state"},
      {"input0", &Augkf::input0, number_rule::finite(), "unit of u", "initial input estimate"},
  };
  return parameters;
}

const Parameters<Noise>& noise_parameters() {
  static const Parameters<Noise> parameters = {
      {"V1", kV1, kNotANumber, "p², v², p² per step",
       "process noise: a small random walk on position and rate. None on `p_prev`, which is a "
       "copy, not a physical state. Yaw rate changes faster than speed."},
      {"V2", &Noise::V2, rule::positive(), "y²",
       "measurement noise variance (surge m², heading rad²); the defaults below"},
      {"P0", kP0, kNotANumber, "p², v²", "covariance of the initial forecast"},
      {"x0", kX0, kNotANumber, "p, v, p", "the initial forecast `[p, v, p_prev]`"},
  };
  return parameters;
}

const Parameters<Aie>& aie_parameters() {
  static const Parameters<Aie> parameters = {
      {"forgetting", kForgetting, kNotANumber, "",
       "the RLS forgetting: the constant `lambda`, or variable-rate forgetting (λ_k from the "
       "recent innovations, Bruce, Goel & Bernstein 2020)"},
      {"ne", &Aie::ne, integer_rule(1, kMaxNe), "",
       "order of the input subsystem; `lθ = 2 ne + 1`"},
      {"nf", &Aie::nf, integer_rule(1, kMaxNf), "steps",
       "filter window (number of Markov parameters)"},
      {"Rz", &Aie::Rz, rule::positive(), "", "weight of the retrospective error"},
      {"Rd", &Aie::Rd, rule::positive(), "",
       "weight of the estimate's size; a large value shrinks `û` towards 0"},
      {"lambda", &Aie::lambda, rule::unit_interval_open_closed(), "", "RLS forgetting factor"},
      {"max_abs_input", &Aie::max_abs_input, rule::positive(), "unit of u",
       "`\\|û\\|` above this raises the `input_runaway` status bit and, with `health.enabled`, "
       "resets "
       "the AIE. Unless given, it follows the model, an identified one included: the input that "
       "would hold 10 m/s (surge) or 2 rad/s (heading), `a · rate / \\|γ b\\|` "
       "(`steady_input_bound`, "
       "`kMaxSteadySpeedMps`, `kMaxSteadyYawRateRadPerS` in `jaia_aie/presets.hpp`: 5× a "
       "Jaiabot's top speed, a turn on the spot); the defaults are the paper's models'. A model "
       "without drag (`a` = 0) holds no steady rate: then 1e4"},
      {"Rtheta", kRtheta, kNotANumber, "",
       "regularisation; `P^θ_0 = Rθ⁻¹` (the paper's 10^−0.01 I₉ for surge, 10^−2 I₇ for heading). "
       "A file that changes `ne` without giving `Rtheta` gets the channel's default multiple of "
       "the identity at the new size"},
  };
  return parameters;
}

const Parameters<AieHealthSettings<double>>& aie_health_parameters() {
  using Health = AieHealthSettings<double>;
  static const Parameters<Health> parameters = {
      {"enabled", &Health::enabled, kNotANumber, "",
       "the divergence monitor ([algorithm.md §4](algorithm.md#divergence-monitor)): on divergence "
       "θ and `P^θ` restart and the step raises `input_reset` (counted per channel in "
       "`summary.json`)"},
      {"window", &Health::window, integer_rule(1, kMaxInnovationWindow), "measured steps",
       "the window of the mean normalised innovation `z²/S`"},
      {"nis_threshold", &Health::nis_threshold, rule::positive(), "",
       "a window mean of `z²/S` above this is divergence"},
      {"covariance_growth", &Health::covariance_growth,
       rule::range(1.0, 1e300).described(" (above 1)"), "",
       "`tr P^θ` above this × `tr P^θ_0` is divergence (possible only with forgetting)"},
  };
  return parameters;
}

const Parameters<VariableForgettingSettings<double>>& variable_forgetting_parameters() {
  using Forgetting = VariableForgettingSettings<double>;
  static const Parameters<Forgetting> parameters = {
      {"eta", &Forgetting::eta, rule::non_negative(), "",
       "the forgetting rate per unit of the innovation statistic `g`"},
      {"short_window", &Forgetting::short_window, integer_rule(1, kMaxInnovationWindow - 1),
       "measured steps", "the short RMS window of `z/√S`; fewer steps than `long_window`"},
      {"long_window", &Forgetting::long_window, integer_rule(2, kMaxInnovationWindow),
       "measured steps", "the long RMS window"},
      {"min_lambda", &Forgetting::min_lambda, rule::unit_interval_open_closed(), "",
       "the lower bound of `λ_k`"},
  };
  return parameters;
}

void parse_noise(const JsonObject& node, ChannelConfig& c) {
  parse_parameters(noise_parameters(), node, c.noise);
  c.V2_given = c.V2_given || node.has("V2");
}

json noise_json(const ChannelConfig& c) { return parameters_json(noise_parameters(), c.noise); }

void parse_aie(const JsonObject& node, ChannelConfig& c) {
  // The blocks first, then the keys in their declared order, as before the declarations (a file
  // with several errors is told the same one first).
  const std::vector<std::string> blocks = {"health", "variable_forgetting"};
  config_parameters::check_keys(aie_parameters(), node, blocks);
  if (node.has("health"))
    parse_parameters(aie_health_parameters(), node.object("health"), c.aie.health);
  if (node.has("variable_forgetting")) {
    const JsonObject f = node.object("variable_forgetting");
    VariableForgettingSettings<double>& vf = c.aie.variable_forgetting;
    parse_parameters(variable_forgetting_parameters(), f, vf);
    if (!(vf.short_window < vf.long_window))
      f.fail("short_window", "expected fewer steps than long_window");
  }
  const int old_size = 2 * c.aie.ne + 1;
  parse_parameters(aie_parameters(), node, c.aie, blocks);
  if (2 * c.aie.ne + 1 != old_size && !node.has("Rtheta"))
    c.aie.Rtheta = Aie::ThetaMatrix::Identity(2 * c.aie.ne + 1, 2 * c.aie.ne + 1) *
                   default_rtheta_scale(c.channel);
  c.max_abs_input_given = c.max_abs_input_given || node.has("max_abs_input");
}

json aie_json(const ChannelConfig& c) {
  json out = parameters_json(aie_parameters(), c.aie);
  out["health"] = parameters_json(aie_health_parameters(), c.aie.health);
  out["variable_forgetting"] =
      parameters_json(variable_forgetting_parameters(), c.aie.variable_forgetting);
  return out;
}

}  // namespace jaia_aie::config_sections
