// tractor_coop_job: launch-time helper of the simulation. `check FILE` loads and plans a scenario
// exactly as the nodes will (tractor_coop_ros::loadJob) and prints what it found or the error;
// `start-pose FILE ID` prints the tractor's planned start pose as private-parameter arguments for
// the stub ECU (_start_x:=... _start_y:=... _start_yaw:=...); `record FILE SAMPLES.csv OUT_DIR` runs
// the core RunRecorder over samples recorded outside the ROS graph (e.g. merged from two hosts'
// roscores, test/two_host_job_test.sh) and writes OUT_DIR/metrics.json and timeseries.csv.
// Exit 0 ok, 1 a recorded run that collided or ended before every route was done (as
// tractor_coop_batch), 2 bad usage or input.
#include <cstdio>
#include <exception>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/sim/RunRecorder.hpp"
#include "tractor_coop_ros/Job.hpp"

namespace {

// Columns of a `record` samples file: t, then per tractor (rt1, rt2) these 11, then coop_step.
constexpr int kTractorColumns = 11;
constexpr int kSampleColumns = 1 + 2 * kTractorColumns + 1;

/// One data row of a samples file; throws InvalidInput naming the file and line.
tractor_coop::RecorderSample parseSample(const std::string& file, int line_no, const std::string& line) {
  std::vector<double> v;
  std::stringstream ss(line);
  std::string cell;
  const std::string where = file + ":" + std::to_string(line_no);
  while (std::getline(ss, cell, ',')) {
    std::size_t used = 0;
    double x = 0.0;
    try {
      x = std::stod(cell, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != cell.size()) tractor_coop::failInput(where, cell, "is not a number");
    v.push_back(x);
  }
  if (static_cast<int>(v.size()) != kSampleColumns)
    tractor_coop::failInput(where, std::to_string(v.size()) + " columns", "needs " + std::to_string(kSampleColumns));
  tractor_coop::RecorderSample s;
  s.t = v[0];
  for (int i = 0; i < 2; ++i) {
    const double* c = &v[1 + i * kTractorColumns];
    tractor_coop::RecorderTractorSample& x = s.tractors[i];
    x.pose = {c[0], c[1], c[2]};
    x.speed = c[3];
    x.turn_state = static_cast<int>(c[4]);
    x.pass_index = static_cast<int>(c[5]);
    x.segment = c[6] < 0.0 ? 0 : static_cast<std::size_t>(c[6]);
    x.held = c[7] != 0.0;
    x.route_done = c[8] != 0.0;
    x.lateral_error = c[9];
    x.skipped_turn_steps = static_cast<int>(c[10]);
  }
  s.coop_step = static_cast<int>(v[kSampleColumns - 1]);
  return s;
}

/// `record`: the core RunRecorder over a samples file (one header line, then kSampleColumns numbers a
/// row, times strictly increasing), with the job's recorder options, as metrics_recorder would.
int record(const std::string& file, const std::string& samples, const std::string& out_dir) {
  const tractor_coop_ros::Job job = tractor_coop_ros::loadJob("--scenario", file);
  if (job.scenario.mode != tractor_coop::ScenarioOptions::Mode::Formation)
    tractor_coop::failInput(file + ": mode", tractor_coop::toString(job.scenario.mode), "record needs a formation job (two tractors)");
  tractor_coop::RunRecorder recorder(tractor_coop::RunRecorderOptions::fromScenario(job.scenario, job.plan));
  std::ifstream in(samples);
  if (!in) tractor_coop::failInput("samples", samples, "cannot open");
  std::string line;
  int line_no = 0, rows = 0;
  while (std::getline(in, line)) {
    if (++line_no == 1 || line.empty()) continue;  // the header
    recorder.add(parseSample(samples, line_no, line));
    ++rows;
  }
  if (rows == 0) tractor_coop::failInput("samples", samples, "holds no samples");
  const tractor_coop::RunMetrics m = recorder.metrics(recorder.allDone() ? "" : "samples end before every route is done");
  std::ofstream json(out_dir + "/metrics.json");
  tractor_coop::writeMetricsJson(json, m);
  std::ofstream csv(out_dir + "/timeseries.csv");
  tractor_coop::writeTimeSeriesCsv(csv, recorder.series(), 2);
  if (!json || !csv) tractor_coop::failInput("out_dir", out_dir, "cannot write metrics.json / timeseries.csv");
  std::cout << rows << " samples, " << recorder.passesDone() << "/" << recorder.passesTotal() << " passes, collision "
            << (m.collision ? "yes" : "no") << ", coverage " << (m.coverage_ok ? "ok" : "NOT ok") << ", min zone distance "
            << m.min_zone_distance << " m\n";
  return m.collision || !m.failure.empty() ? 1 : 0;
}

int usage(std::ostream& out, int rc) {
  out << "usage: tractor_coop_job check FILE\n"
         "       tractor_coop_job start-pose FILE rt1|rt2\n"
         "       tractor_coop_job record FILE SAMPLES.csv OUT_DIR\n";
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && (std::string(argv[1]) == "-h" || std::string(argv[1]) == "--help")) return usage(std::cout, 0);
  if (argc < 3) return usage(std::cerr, 2);
  const std::string cmd = argv[1];
  const std::string file = argv[2];
  try {
    if (cmd == "check" && argc == 3) {
      const tractor_coop_ros::Job job = tractor_coop_ros::loadJob("--scenario", file);
      std::size_t passes = 0;
      for (const auto& r : job.plan.routes)
        for (const auto& s : r.segments) passes += s.kind == tractor_coop::Segment::Kind::Pass ? 1 : 0;
      std::cout << "scenario " << job.scenario.name << ": " << tractor_coop::toString(job.scenario.mode) << ", "
                << job.plan.routes.size() << " route(s), " << passes << " passes, "
                << job.scenario.field.swaths().size() << " swaths\n";
      return 0;
    }
    if (cmd == "start-pose" && argc == 4) {
      const tractor_coop_ros::Job job = tractor_coop_ros::loadJob("--scenario", file);
      const std::string id = argv[3];
      for (std::size_t i = 0; i < job.plan.routes.size(); ++i) {
        if (job.plan.routes[i].tractor_id != id) continue;
        const tractor_coop::Pose2& p = job.plan.start_poses.at(i);
        std::printf("_start_x:=%.17g _start_y:=%.17g _start_yaw:=%.17g\n", p.x, p.y, p.yaw);
        return 0;
      }
      std::cerr << "tractor_coop_job: " << id << " has no route in " << file << "\n";
      return 2;
    }
    if (cmd == "record" && argc == 5) return record(file, argv[3], argv[4]);
    return usage(std::cerr, 2);
  } catch (const std::exception& e) {
    std::cerr << "tractor_coop_job: " << file << ": " << e.what() << "\n";
    return 2;
  }
}
