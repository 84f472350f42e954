// metrics_recorder: samples the simulated field job through the ROS graph (true poses from the stub
// ECUs, navigator states, the server's safety status), computes the batch simulator's metrics with
// the core RunRecorder, writes metrics.json and timeseries.csv, keeps a one-line progress file,
// and ends the run (it is required="true" in the launch files) when every route is done, or fails
// loudly on the time limit or a stall. A lock-step participant: the sim clock waits for its samples.
#include <geometry_msgs/PoseStamped.h>
#include <ros/ros.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <std_msgs/String.h>

#include "tractor_coop_core/sim/RunRecorder.hpp"
#include "tractor_coop_msgs/CoopCommand.h"
#include "tractor_coop_msgs/SafetyStatus.h"
#include "tractor_coop_msgs/SimAck.h"
#include "tractor_coop_msgs/TractorState.h"
#include "tractor_coop_ros/Conversions.hpp"
#include "tractor_coop_ros/Job.hpp"
#include "tractor_coop_ros/LockstepCycle.hpp"
#include "tractor_coop_ros/Params.hpp"
#include "tractor_coop_ros/SimAcknowledger.hpp"

namespace {

using tractor_coop_ros::optionalParam;
using tractor_coop_ros::requireParam;

/// Validated parameters of the node.
struct RecorderNodeOptions {
  std::string scenario_file;
  std::string out_dir;
  std::string progress_file;      // "" = none
  double sample_period = 0.1;     // s of sim time between samples
  double time_limit = 7200.0;     // s of sim time; still running then = failure
  double stall_timeout = 300.0;   // s of sim time with no tractor moving and routes not done = failure
  double expected_total_time = 0.0;  // s, for the ETA (e.g. the batch simulator's); 0 = from progress
  double progress_period = 0.5;   // wall s between progress-file updates
  std::string run_name;           // shown in the progress line
  bool wait_for_link = false;     // hold the clock until rt1/link_state and rt2/link_state are "healthy"
  std::vector<std::string> admit;  // participants that create their timer only after the first tick
  double admit_period = 0.1;       // s, their timer period
  // Lock step: the sample at t waits for each tractor's ground truth and state of t and (formation)
  // the server's safety status of t (from the server's first cycle, one coop period after the first tick).
  bool lockstep_inputs = false;
  double coop_period = 0.1;
};

/// What the recorder last heard about one tractor.
struct TractorInputs {
  bool have_state = false, have_truth = false;
  tractor_coop_msgs::TractorState state;
  tractor_coop_msgs::TractorState previous_state;  // the one before `state` (a command may answer it)
  tractor_coop::Pose2 truth;
  int skips = 0;
  bool last_skip = false;
};

std::string fmt(const char* f, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, a);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  return tractor_coop_ros::runNode(argc, argv, "metrics_recorder", [](ros::NodeHandle& nh, ros::NodeHandle& pnh) {
    RecorderNodeOptions o;
    o.scenario_file = requireParam<std::string>(pnh, "scenario_file");
    const tractor_coop_ros::Job job = tractor_coop_ros::loadJob(pnh.resolveName("scenario_file"), o.scenario_file);
    o.out_dir = requireParam<std::string>(pnh, "out_dir");
    o.progress_file = optionalParam<std::string>(pnh, "progress_file", "");
    o.sample_period = optionalParam<double>(pnh, "sample_period", job.scenario.sim.nav_period);
    tractor_coop::requireInRange(pnh.resolveName("sample_period"), o.sample_period, 0.01, 1.0);
    o.time_limit = optionalParam<double>(pnh, "time_limit", job.scenario.sim.time_limit);
    tractor_coop::requirePositive(pnh.resolveName("time_limit"), o.time_limit);
    o.stall_timeout = optionalParam<double>(pnh, "stall_timeout", o.stall_timeout);
    tractor_coop::requirePositive(pnh.resolveName("stall_timeout"), o.stall_timeout);
    o.expected_total_time = optionalParam<double>(pnh, "expected_total_time", 0.0);
    tractor_coop::requireNonNegative(pnh.resolveName("expected_total_time"), o.expected_total_time);
    o.progress_period = optionalParam<double>(pnh, "progress_period", o.progress_period);
    tractor_coop::requireInRange(pnh.resolveName("progress_period"), o.progress_period, 0.05, 60.0);
    o.run_name = optionalParam<std::string>(pnh, "run_name", job.scenario.name);
    o.wait_for_link = optionalParam<bool>(pnh, "wait_for_link", false);
    if (pnh.hasParam("admit") && !pnh.getParam("admit", o.admit))
      tractor_coop::failInput(pnh.resolveName("admit"), "<not a list of strings>", "must be a list of node names");
    o.admit_period = optionalParam<double>(pnh, "admit_period", o.admit_period);
    tractor_coop::requireInRange(pnh.resolveName("admit_period"), o.admit_period, 0.001, 10.0);
    o.lockstep_inputs = optionalParam<bool>(pnh, "lockstep_inputs", o.lockstep_inputs);
    o.coop_period = job.scenario.sim.coop_period;
    std::filesystem::create_directories(o.out_dir);
    // Files of an earlier run would look like this run's result to whoever waits for them.
    for (const char* f : {"metrics.json", "timeseries.csv", "run_info.json"}) std::filesystem::remove(o.out_dir + "/" + f);
    if (!o.progress_file.empty()) std::filesystem::remove(o.progress_file);

    const bool formation = job.scenario.mode == tractor_coop::ScenarioOptions::Mode::Formation;
    const std::vector<std::string> ids = formation ? std::vector<std::string>{"rt1", "rt2"} : std::vector<std::string>{"rt1"};
    tractor_coop::RunRecorder recorder(tractor_coop::RunRecorderOptions::fromScenario(job.scenario, job.plan));
    std::map<std::string, TractorInputs> in;
    int coop_step = 0;

    std::function<void(const ros::Time&)> runSample;
    std::optional<ros::Time> first_sample;
    tractor_coop_ros::LockstepCycle cycle(
        nh, o.lockstep_inputs,
        [&](const ros::Time& t) {
          constexpr double kEps = 1e-6;
          std::vector<tractor_coop_ros::LockstepNeed> n;
          for (const std::string& id : ids) {
            n.push_back({id + "/state", t.toSec() - kEps});
            n.push_back({id + "/ground_truth/pose", t.toSec() - kEps});
          }
          if (formation && first_sample && t.toSec() >= first_sample->toSec() + o.coop_period - kEps)
            n.push_back({"safety_status", t.toSec() - kEps});
          return n;
        },
        [&](const ros::Time& t) { runSample(t); });

    std::vector<ros::Subscriber> subs;
    for (const std::string& id : ids) {
      TractorInputs* t = &in[id];
      subs.push_back(nh.subscribe<tractor_coop_msgs::TractorState>(
          id + "/state", 20, [t, id, &cycle](const tractor_coop_msgs::TractorState::ConstPtr& m) {
            t->previous_state = t->state;
            t->state = *m;
            t->have_state = true;
            cycle.received(id + "/state", m->header.stamp);
          }));
      subs.push_back(nh.subscribe<geometry_msgs::PoseStamped>(
          id + "/ground_truth/pose", 20, [t, id, &cycle](const geometry_msgs::PoseStamped::ConstPtr& m) {
            t->truth = {m->pose.position.x, m->pose.position.y, tractor_coop_ros::yawOf(m->pose.orientation)};
            t->have_truth = true;
            cycle.received(id + "/ground_truth/pose", m->header.stamp);
          }));
      // A skip (T_F 7 -> 8) is acted on by the navigator only in its T_F 7: count those rising edges,
      // judged on the state the command answered (the tractor's next state may have come first). The
      // state's T_F is the vehicle's, a dead time behind: the navigator's T_F 7 shows as 7, or as 6 with
      // the reverse speed already intended (as the cooperation judges it).
      subs.push_back(nh.subscribe<tractor_coop_msgs::CoopCommand>(
          id + "/coop/command", 20, [t](const tractor_coop_msgs::CoopCommand::ConstPtr& m) {
            const tractor_coop_msgs::TractorState& answered =
                t->state.header.stamp > m->header.stamp ? t->previous_state : t->state;
            const bool reverse_leg = answered.turn_state == 7 ||
                                     (answered.turn_state == 6 && answered.has_prediction && answered.intended_speed < 0.0);
            if (m->skip_turn_step && !t->last_skip && t->have_state && reverse_leg) ++t->skips;
            t->last_skip = m->skip_turn_step;
          }));
    }
    if (formation)
      subs.push_back(nh.subscribe<tractor_coop_msgs::SafetyStatus>(
          "safety_status", 20, [&coop_step, &cycle](const tractor_coop_msgs::SafetyStatus::ConstPtr& m) {
            coop_step = m->coop_step;
            cycle.received("safety_status", m->header.stamp);
          }));

    // The link needs about a second of wall time to become healthy; meanwhile the tractors are held,
    // which at 50x would be a minute of sim time the batch simulator does not have. So the recorder
    // does not acknowledge the first tick until both ends report a healthy link.
    std::map<std::string, std::string> link_state;
    if (o.wait_for_link)
      for (const std::string& id : ids)
        subs.push_back(nh.subscribe<std_msgs::String>(id + "/link_state", 5, [&link_state, id](const std_msgs::String::ConstPtr& m) {
          link_state[id] = m->data;
        }));
    bool gate_open = !o.wait_for_link;
    bool have_pending = false;
    ros::Time pending;
    const auto linkHealthy = [&]() {
      for (const std::string& id : ids)
        if (link_state[id] != "healthy") return false;
      return true;
    };

    tractor_coop_ros::SimAcknowledger ack(nh, o.sample_period);
    // Startup admission. A participant that waits for a valid sim time before creating its timer
    // (the cooperation server does) creates it at the first tick T0, so nothing of it is due before
    // T0 + its period, yet the clock waits at T0 for its first acknowledgement. Saying exactly that
    // on its behalf, once, lets the clock start; from its first own ack on it paces the clock as usual.
    ros::Publisher admit_pub = nh.advertise<tractor_coop_msgs::SimAck>("/sim/ack", 10);
    bool admitted = o.admit.empty();
    const auto admit = [&](const ros::Time& t0) {
      if (admitted) return;
      admitted = true;
      for (const std::string& name : o.admit) {
        tractor_coop_msgs::SimAck a;
        a.node = ros::names::resolve(name);
        a.stamp = t0;
        a.period = o.admit_period;
        admit_pub.publish(a);
        ROS_INFO("metrics_recorder: admitted %s at %.2f s (first due at %.2f s)", a.node.c_str(), t0.toSec(),
                 t0.toSec() + o.admit_period);
      }
    };
    bool started = false, finished = false, any_sample = false;
    ros::Time t0;
    ros::WallTime wall_t0;
    std::string failure;
    ros::Publisher progress_pub;  // ~progress: the progress line, latched

    const auto writeOutputs = [&](const std::string& why) {
      const tractor_coop::RunMetrics m = recorder.metrics(why);
      std::ofstream csv(o.out_dir + "/timeseries.csv");
      tractor_coop::writeTimeSeriesCsv(csv, recorder.series(), formation ? 2 : 1);
      csv.close();
      // metrics.json last, via a rename: its appearance means the run's files are complete.
      const std::string json_tmp = o.out_dir + "/metrics.json.tmp";
      std::ofstream json(json_tmp);
      tractor_coop::writeMetricsJson(json, m);
      json.close();
      // How fast the graph ran: sim time over wall time since recording began.
      const double wall = started ? (ros::WallTime::now() - wall_t0).toSec() : 0.0;
      std::ofstream info(o.out_dir + "/run_info.json");
      info << "{\"sim_time\": " << tractor_coop::formatValue(recorder.lastTime())
           << ", \"wall_time\": " << tractor_coop::formatValue(wall) << ", \"real_time_factor\": "
           << (wall > 0.0 ? tractor_coop::formatValue(recorder.lastTime() / wall) : std::string("null"))
           << ", \"sample_period\": " << tractor_coop::formatValue(o.sample_period) << "}\n";
      info.close();
      if (!json || !csv || !info) throw std::runtime_error("writing metrics into " + o.out_dir + " failed");
      std::filesystem::rename(json_tmp, o.out_dir + "/metrics.json");
    };

    const auto writeProgress = [&](bool final_line) {
      const double sim_t = recorder.lastTime();
      const double wall = started ? (ros::WallTime::now() - wall_t0).toSec() : 0.0;
      const double speedup = wall > 0.0 ? sim_t / wall : 0.0;
      double remaining = std::nan("");
      if (o.expected_total_time > 0.0) {
        remaining = std::max(0.0, o.expected_total_time - sim_t);
      } else if (recorder.passesDone() > 0) {
        remaining = sim_t * (static_cast<double>(recorder.passesTotal()) / recorder.passesDone() - 1.0);
      }
      std::string eta = "ETA --";
      if (final_line) {
        eta = finished ? "done" : "FAILED";
      } else if (std::isfinite(remaining) && speedup > 0.0) {
        eta = "ETA " + fmt("%.0f s", remaining / speedup);
      }
      std::ostringstream line;
      line << o.run_name << ": passes " << recorder.passesDone() << "/" << recorder.passesTotal() << ", sim "
           << fmt("%.0f s", sim_t) << " (" << fmt("%.1f", sim_t / 60.0) << " min), speed-up " << fmt("%.1fx", speedup)
           << ", " << eta;
      std_msgs::String msg;
      msg.data = line.str();
      if (progress_pub) progress_pub.publish(msg);
      if (o.progress_file.empty()) return;
      const std::string tmp = o.progress_file + ".tmp";
      std::ofstream(tmp) << line.str() << "\n";
      std::rename(tmp.c_str(), o.progress_file.c_str());  // readers never see half a line
    };

    const auto finish = [&](const std::string& why) {
      finished = why.empty();
      writeOutputs(why);
      writeProgress(true);
      if (why.empty()) {
        const tractor_coop::RunMetrics m = recorder.metrics();
        ROS_INFO("metrics_recorder: job done after %.1f s of sim time (%.1f s wall); %s", m.total_time,
                 (ros::WallTime::now() - wall_t0).toSec(), o.out_dir.c_str());
      } else {
        ROS_FATAL("metrics_recorder: run FAILED: %s (metrics so far in %s)", why.c_str(), o.out_dir.c_str());
        failure = why;
      }
      ros::shutdown();
    };

    runSample = [&](const ros::Time& now) {
      if (!first_sample) first_sample = now;
      if (finished || !failure.empty()) return;
      if (!gate_open) {  // acknowledged by the wall timer below once the link is up
        pending = now;
        have_pending = true;
        return;
      }
      admit(now);
      bool ready = true;
      for (const std::string& id : ids) ready = ready && in[id].have_state && in[id].have_truth;
      if (!ready) {
        ack.done(now);
        return;
      }
      if (!started) {
        started = true;
        t0 = now;
        wall_t0 = ros::WallTime::now();
        ROS_INFO("metrics_recorder: every tractor reports; recording from sim time %.2f s", now.toSec());
      }
      tractor_coop::RecorderSample s;
      s.t = (now - t0).toSec();
      for (std::size_t i = 0; i < ids.size(); ++i) {
        const TractorInputs& t = in[ids[i]];
        tractor_coop::RecorderTractorSample& x = s.tractors[i];
        x.pose = t.truth;
        x.speed = t.state.speed;
        x.turn_state = t.state.turn_state;
        x.pass_index = t.state.pass_index;
        x.segment = t.state.segment_index < 0 ? 0 : static_cast<std::size_t>(t.state.segment_index);
        x.route_done = t.state.route_done;
        x.held = t.state.stopped && !t.state.route_done;
        x.lateral_error = t.state.lateral_error;
        x.skipped_turn_steps = t.skips;
      }
      s.coop_step = coop_step;
      // A repeated sim time (the successor of a stale first event) adds no second sample.
      if (!any_sample || s.t > recorder.lastTime()) {
        recorder.add(s);
        any_sample = true;
      }
      if (recorder.allDone()) {
        finish("");
        return;
      }
      if (s.t >= o.time_limit) {
        finish("time limit " + tractor_coop::formatValue(o.time_limit) + " s reached");
        return;
      }
      if (s.t - recorder.lastMotionTime() >= o.stall_timeout) {
        std::string reasons;
        for (const std::string& id : ids)
          if (!in[id].state.status.empty()) reasons += " " + id + ": " + in[id].state.status + ";";
        finish("stalled: no tractor moved for " + tractor_coop::formatValue(o.stall_timeout) + " s of sim time;" + reasons);
        return;
      }
      ack.done(now);
    };
    ros::Timer timer = nh.createTimer(ros::Duration(o.sample_period), [&](const ros::TimerEvent& ev) {
      // Not current_expected: the timer is created before the first /clock, and its first event
      // carries a stale expected time (it would pend, or admit the server at, a time long past).
      cycle.due(tractor_coop_ros::cycleTime(ev, o.sample_period));
    });

    // Advertised after the timer on purpose: the sim clock's launch-prefix waits for this
    // registration, so the timer exists before the clock's first tick (docs/main_job.md).
    progress_pub = pnh.advertise<std_msgs::String>("progress", 1, true);

    ros::WallTimer gate = nh.createWallTimer(ros::WallDuration(0.05), [&](const ros::WallTimerEvent&) {
      if (gate_open || !linkHealthy()) return;
      gate_open = true;
      ROS_INFO("metrics_recorder: link healthy at both ends: the clock may run");
      if (have_pending) {
        admit(pending);
        ack.done(pending);
      }
    });

    ros::WallTimer progress = nh.createWallTimer(ros::WallDuration(o.progress_period), [&](const ros::WallTimerEvent&) {
      if (!finished && failure.empty()) writeProgress(false);
    });

    ROS_INFO("metrics_recorder: %s (%s), %d passes, sampling every %.3f s, out %s", job.scenario.name.c_str(),
             formation ? "formation" : "single", recorder.passesTotal(), o.sample_period, o.out_dir.c_str());
    ros::spin();
    if (!failure.empty()) throw std::runtime_error("run failed: " + failure);
  });
}
