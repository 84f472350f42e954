// tractor_coop_vehicle: a tractor config's vehicle figures as JSON, from the core's own model:
// the VehicleParams it loads, and for a given speed the times the VehiclePlant takes to stop (run,
// not re-derived), so tests that bound a stop read the physics from the code that simulates it.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/common/YamlRead.hpp"
#include "tractor_coop_core/vehicle/VehicleParams.hpp"
#include "tractor_coop_core/vehicle/VehiclePlant.hpp"

namespace {

using tractor_coop::VehicleParams;
using tractor_coop::VehiclePlant;

constexpr double kStep = 1e-3;        // s, plant step while stopping (the times' resolution)
constexpr double kSpinUpStep = 1e-2;  // s, plant step while reaching the speed
constexpr double kTimeLimit = 600.0;  // s of plant time for either phase

void usage(std::ostream& out) {
  out << "usage: tractor_coop_vehicle --tractor FILE [--speed V --standstill S]\n"
         "Prints the speed-response parameters of the tractor config FILE (config/tractors/rtN.yaml) as JSON, in SI\n"
         "units. With --speed (m/s, > 0) it also runs the core's VehiclePlant at that steady speed and adds:\n"
         "  stop_time          s from a zero speed command taking effect (after dead_time) until the speed\n"
         "                     is <= S m/s (--standstill, > 0, default 0.01)\n"
         "  ecu_stop_time      s from the ECU's emergency stop (max_decel, no dead time) to standstill\n"
         "  stopping_distance  m the speed response covers once the zero command acts\n"
         "Exit 0, 2 on bad usage or input.\n";
}

double number(const std::string& opt, const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0') throw tractor_coop::InvalidInput(opt + " = " + s + ": not a number");
  return tractor_coop::requireFinite(opt, v);
}

// Steady at `speed` (the lag converged), wheels straight: the plant as a test sees it mid-pass.
VehiclePlant atSpeed(const VehicleParams& p, double speed) {
  VehiclePlant plant(p, tractor_coop::Pose2{});
  plant.command(0.0, speed);
  while (std::abs(plant.speed() - speed) > 1e-9 * speed) {
    if (plant.time() > kTimeLimit) throw tractor_coop::InvalidInput("--speed: plant did not reach it");
    plant.step(kSpinUpStep);
  }
  return plant;
}

// Plant seconds until |speed| <= standstill, stepping kStep.
double secondsToStandstill(VehiclePlant& plant, double standstill) {
  const double t0 = plant.time();
  while (std::abs(plant.speed()) > standstill) {
    if (plant.time() - t0 > kTimeLimit) throw tractor_coop::InvalidInput("--standstill: plant did not reach it");
    plant.step(kStep);
  }
  return plant.time() - t0;
}

// One JSON object of name: number rows.
void printJson(const std::string& type, const std::vector<std::pair<const char*, double>>& rows) {
  std::printf("{\n  \"type\": \"%s\"", type.c_str());
  for (const auto& [name, v] : rows) std::printf(",\n  \"%s\": %.17g", name, v);
  std::printf("\n}\n");
}

}  // namespace

int main(int argc, char** argv) {
  // --option value pairs; the values are checked once the tractor's limits are known.
  std::map<std::string, std::string> opt = {{"--standstill", "0.01"}};
  for (int i = 1; i < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") {
      usage(std::cout);
      return 0;
    }
    if ((a != "--tractor" && a != "--speed" && a != "--standstill") || i + 1 >= argc) {
      std::cerr << "tractor_coop_vehicle: " << (i + 1 >= argc ? a + " needs a value" : "unknown argument " + a) << "\n";
      usage(std::cerr);
      return 2;
    }
    opt[a] = argv[i + 1];
  }
  if (!opt.count("--tractor")) {
    usage(std::cerr);
    return 2;
  }
  try {
    const VehicleParams p = VehicleParams::fromYaml(tractor_coop::YamlReader::fromFile(opt["--tractor"]));
    // The figures a stop depends on (the rest of VehicleParams is geometry).
    std::vector<std::pair<const char*, double>> rows = {
        {"dead_time", p.dead_time}, {"speed_time_constant", p.speed_time_constant}, {"max_accel", p.max_accel},
        {"max_decel", p.max_decel}, {"max_speed", p.max_speed}, {"robot_max_speed", p.robot_max_speed}};
    if (opt.count("--speed")) {
      const double speed = tractor_coop::requireInRange("--speed", number("--speed", opt["--speed"]), 1e-6, p.max_speed);
      const double standstill =
          tractor_coop::requireInRange("--standstill", number("--standstill", opt["--standstill"]), 1e-6, speed);
      VehiclePlant lag = atSpeed(p, speed);
      lag.command(0.0, 0.0);
      lag.step(p.dead_time);  // the zero command takes effect
      const double stop_time = secondsToStandstill(lag, standstill);
      VehiclePlant ecu = atSpeed(p, speed);
      ecu.emergencyStop();
      const double ecu_stop_time = secondsToStandstill(ecu, 0.0);
      rows.insert(rows.end(), {{"speed", speed}, {"standstill", standstill}, {"stop_time", stop_time},
                               {"ecu_stop_time", ecu_stop_time}, {"stopping_distance", p.stoppingDistance(speed)}});
    }
    printJson(p.type, rows);
  } catch (const std::exception& e) {
    std::cerr << "tractor_coop_vehicle: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
