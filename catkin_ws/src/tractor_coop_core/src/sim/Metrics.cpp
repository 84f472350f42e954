#include "tractor_coop_core/sim/Metrics.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop {
namespace {

// JSON has no NaN/inf: a missing figure is null. Otherwise the shortest text that reads back as the
// same double, in plain decimal notation where that is not absurdly long (7200, not 7.2e+03).
std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  const double a = std::fabs(v);
  if (v != 0.0 && (a < 1e-6 || a >= 1e15)) return formatValue(v);
  char buf[64];
  for (int decimals = 0; decimals <= 20; ++decimals) {
    std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
    if (std::strtod(buf, nullptr) == v) return buf;
  }
  return formatValue(v);
}

std::string str(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    switch (c) {
      case '"': o += "\\\""; break;
      case '\\': o += "\\\\"; break;
      case '\n': o += "\\n"; break;
      case '\t': o += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof(buf), "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
          o += buf;
        } else {
          o += c;
        }
    }
  }
  return o + "\"";
}

const char* boolean(bool b) { return b ? "true" : "false"; }

template <typename T, typename F>
std::string array(const std::vector<T>& v, F f) {
  std::string o = "[";
  for (std::size_t i = 0; i < v.size(); ++i) o += (i ? ", " : "") + f(v[i]);
  return o + "]";
}

void writeTractor(std::ostream& out, const TractorMetrics& t, const char* indent) {
  out << indent << "{\n";
  const std::string in = std::string(indent) + "  ";
  out << in << "\"id\": " << str(t.id) << ",\n";
  out << in << "\"finish_time\": " << num(t.finish_time) << ",\n";
  out << in << "\"route_done\": " << boolean(t.route_done) << ",\n";
  out << in << "\"total_wait\": " << num(t.total_wait) << ",\n";
  out << in << "\"mean_wait_per_turn\": " << num(t.mean_wait_per_turn) << ",\n";
  out << in << "\"wait_per_turn\": " << array(t.wait_per_turn, num) << ",\n";
  out << in << "\"stops\": " << t.stops << ",\n";
  out << in << "\"lateral_rms_pass\": " << num(t.lateral_rms_pass) << ",\n";
  out << in << "\"lateral_rms_turn\": " << num(t.lateral_rms_turn) << ",\n";
  out << in << "\"max_abs_lateral_pass\": " << num(t.max_abs_lateral_pass) << ",\n";
  out << in << "\"distance_travelled\": " << num(t.distance_travelled) << ",\n";
  out << in << "\"turn_time_mean\": " << num(t.turn_time_mean) << ",\n";
  out << in << "\"turn_drive_time_mean\": " << num(t.turn_drive_time_mean) << ",\n";
  out << in << "\"skipped_turn_steps\": " << t.skipped_turn_steps << "\n";
  out << indent << "}";
}

}  // namespace

void writeMetricsJson(std::ostream& out, const RunMetrics& m) {
  out << "{\n";
  out << "  \"scenario\": " << str(m.scenario) << ",\n";
  out << "  \"mode\": " << str(m.mode) << ",\n";
  out << "  \"safety_model\": " << str(m.safety_model) << ",\n";
  out << "  \"pass_order\": " << str(m.pass_order) << ",\n";
  out << "  \"seed\": " << m.seed << ",\n";
  out << "  \"dt\": " << num(m.dt) << ",\n";
  out << "  \"total_time\": " << num(m.total_time) << ",\n";
  out << "  \"total_time_min\": " << num(m.total_time / 60.0) << ",\n";
  out << "  \"turns\": " << m.turns << ",\n";
  out << "  \"single_total_time\": " << num(m.single_total_time) << ",\n";
  out << "  \"efficiency_improvement\": " << num(m.efficiency_improvement) << ",\n";
  if (m.mode == "formation") {
    out << "  \"efficiency_per_robot\": " << num(m.efficiency_per_robot) << ",\n";
    out << "  \"best_single_plan\": " << str(m.best_single_plan) << ",\n";
    out << "  \"best_single_total_time\": " << num(m.best_single_total_time) << ",\n";
    out << "  \"efficiency_improvement_best\": " << num(m.efficiency_improvement_best) << ",\n";
    out << "  \"efficiency_per_robot_best\": " << num(m.efficiency_per_robot_best) << ",\n";
  }
  out << "  \"min_antenna_distance\": " << num(m.min_antenna_distance) << ",\n";
  out << "  \"min_antenna_distance_time\": " << num(m.min_antenna_distance_time) << ",\n";
  out << "  \"min_base_distance\": " << num(m.min_base_distance) << ",\n";
  out << "  \"min_zone_distance\": " << num(m.min_zone_distance) << ",\n";
  out << "  \"min_zone_distance_time\": " << num(m.min_zone_distance_time) << ",\n";
  out << "  \"min_rect_distance\": " << num(m.min_rect_distance) << ",\n";
  out << "  \"min_rect_distance_time\": " << num(m.min_rect_distance_time) << ",\n";
  out << "  \"min_zone_distance_both_moving\": " << num(m.min_zone_distance_both_moving) << ",\n";
  out << "  \"zone_limit\": " << num(m.zone_limit) << ",\n";
  out << "  \"collision\": " << boolean(m.collision) << ",\n";
  out << "  \"limit_violated_moving\": " << boolean(m.limit_violated_moving) << ",\n";
  out << "  \"deadlock\": " << boolean(m.deadlock) << ",\n";
  out << "  \"failure\": " << str(m.failure) << ",\n";
  out << "  \"coverage_ok\": " << boolean(m.coverage_ok) << ",\n";
  out << "  \"swath_coverage\": " << array(m.swath_coverage, [](int c) { return std::to_string(c); }) << ",\n";
  out << "  \"tractors\": [\n";
  for (std::size_t i = 0; i < m.tractors.size(); ++i) {
    writeTractor(out, m.tractors[i], "    ");
    out << (i + 1 < m.tractors.size() ? ",\n" : "\n");
  }
  out << "  ]\n}\n";
}

std::string metricsToJson(const RunMetrics& m) {
  std::ostringstream os;
  writeMetricsJson(os, m);
  return os.str();
}

void writeTimeSeriesCsv(std::ostream& out, const std::vector<TimeSeriesRow>& rows, int tractors) {
  const int n = tractors >= 2 ? 2 : 1;
  out << "t";
  for (int i = 0; i < n; ++i) {
    const std::string p = "rt" + std::to_string(i + 1) + "_";
    out << ',' << p << "x," << p << "y," << p << "yaw," << p << "v," << p << "v_kmh," << p << "tf," << p
        << "held," << p << "lateral_error";
  }
  if (n == 2) out << ",antenna_distance,zone_distance,rect_distance,spacing,coop_step";
  out << '\n';
  char buf[64];
  auto put = [&](double v) {
    if (std::isfinite(v)) {
      std::snprintf(buf, sizeof(buf), ",%.6g", v);
      out << buf;
    } else {
      out << ",nan";
    }
  };
  for (const TimeSeriesRow& r : rows) {
    std::snprintf(buf, sizeof(buf), "%.3f", r.t);
    out << buf;
    for (int i = 0; i < n; ++i) {
      std::snprintf(buf, sizeof(buf), ",%.4f,%.4f,%.5f", r.x[i], r.y[i], r.yaw[i]);
      out << buf;
      put(r.v[i]);
      put(r.v[i] * 3.6);
      out << ',' << r.turn_state[i] << ',' << r.held[i];
      put(r.lateral_error[i]);
    }
    if (n == 2) {
      put(r.antenna_distance);
      put(r.zone_distance);
      put(r.rect_distance);
      put(r.spacing);
      out << ',' << r.coop_step;
    }
    out << '\n';
  }
}

}  // namespace tractor_coop
