// coop_snapshot: renders an rviz config offscreen with librviz (no rviz window, no desktop grab) and
// writes PNGs once both tractors and the markers have arrived: now, at given ROS times, and/or at each
// headland turn (the first state of each turn segment with T_F >= --turn-state). Each PNG gets a
// JSON sidecar with the view and the tractor poses so a check can map the map frame to pixels.
#include <OGRE/OgreRenderWindow.h>
#include <ros/ros.h>
#include <rviz/config.h>
#include <rviz/properties/property.h>
#include <rviz/render_panel.h>
#include <rviz/view_controller.h>
#include <rviz/view_manager.h>
#include <rviz/visualization_manager.h>
#include <rviz/yaml_config_reader.h>
#include <tf2/utils.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include <QApplication>
#include <QTimer>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "tractor_coop_msgs/TractorState.h"

namespace {

const char* kUsage =
    "usage: coop_snapshot --config FILE.rviz --out-dir DIR [--now] [--at T1,T2,...] [--on-turn]\n"
    "         [--turn-state N] [--tractors \"rt1 rt2\"] [--markers-topic markers] [--width W] [--height H]\n"
    "         [--fit | --keep-view] [--min-span M] [--timeout S] [--max-shots N] [--settle-frames N]\n"
    "         [--wait-stopped]\n"
    "  --now         one snapshot as soon as everything has arrived (default if no --at/--on-turn)\n"
    "  --at          snapshots when ROS time (sim time under use_sim_time) reaches each T, in s\n"
    "  --on-turn     one snapshot per headland turn of each tractor, when its T_F first reaches N (default 5)\n"
    "  --fit         centre the top-down view on the tractors (default); --keep-view keeps the config's view\n"
    "  --wait-stopped  also wait until every tractor's state says stopped (a held or paused scene)\n"
    "  --timeout     wall seconds before giving up (default 120); exit 1 if a requested snapshot is missing\n";

struct Options {
  std::string config;
  std::string out_dir;
  bool now = false;
  std::vector<double> at;
  bool on_turn = false;
  int turn_state = 5;
  std::vector<std::string> tractors{"rt1", "rt2"};
  std::string markers_topic = "markers";
  int width = 1280;
  int height = 1024;
  bool fit = true;
  double min_span = 40.0;  // m shown across the smaller image side at least
  double timeout = 120.0;
  int max_shots = 100;
  int settle_frames = 15;  // rendered frames between "all data arrived" and the capture
  bool wait_stopped = false;  // also wait until every tractor reports stopped (a held or paused scene)
};

[[noreturn]] void usageError(const std::string& why) {
  std::fprintf(stderr, "coop_snapshot: %s\n%s", why.c_str(), kUsage);
  std::exit(2);
}

double number(const std::string& flag, const std::string& text) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used != text.size() || !std::isfinite(v)) throw std::invalid_argument(text);
    return v;
  } catch (const std::exception&) {
    usageError(flag + " = " + text + ": must be a number");
  }
}

Options parse(int argc, char** argv) {
  Options o;
  auto value = [&](int& i) -> std::string {
    if (i + 1 >= argc) usageError(std::string(argv[i]) + " needs a value");
    return argv[++i];
  };
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--config") o.config = value(i);
    else if (a == "--out-dir") o.out_dir = value(i);
    else if (a == "--now") o.now = true;
    else if (a == "--on-turn") o.on_turn = true;
    else if (a == "--wait-stopped") o.wait_stopped = true;
    else if (a == "--fit") o.fit = true;
    else if (a == "--keep-view") o.fit = false;
    else if (a == "--at") {
      std::stringstream ss(value(i));
      for (std::string t; std::getline(ss, t, ',');) o.at.push_back(number("--at", t));
    } else if (a == "--turn-state") o.turn_state = static_cast<int>(number(a, value(i)));
    else if (a == "--tractors") {
      std::stringstream ss(value(i));
      o.tractors.clear();
      for (std::string t; ss >> t;) o.tractors.push_back(t);
    } else if (a == "--markers-topic") o.markers_topic = value(i);
    else if (a == "--width") o.width = static_cast<int>(number(a, value(i)));
    else if (a == "--height") o.height = static_cast<int>(number(a, value(i)));
    else if (a == "--min-span") o.min_span = number(a, value(i));
    else if (a == "--timeout") o.timeout = number(a, value(i));
    else if (a == "--max-shots") o.max_shots = static_cast<int>(number(a, value(i)));
    else if (a == "--settle-frames") o.settle_frames = static_cast<int>(number(a, value(i)));
    else if (a == "-h" || a == "--help") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    } else usageError("unknown argument " + a);
  }
  if (o.config.empty()) usageError("--config is required");
  if (o.out_dir.empty()) usageError("--out-dir is required");
  if (o.width < 16 || o.height < 16) usageError("--width and --height must be >= 16");
  if (o.tractors.empty()) usageError("--tractors must name at least one tractor");
  if (!(o.min_span > 0.0) || !(o.timeout > 0.0) || o.turn_state < 1 || o.turn_state > 9) {
    usageError("--min-span and --timeout must be > 0, --turn-state 1..9");
  }
  if (!o.now && o.at.empty() && !o.on_turn) o.now = true;
  std::sort(o.at.begin(), o.at.end());
  return o;
}

struct Pose {
  double x = 0, y = 0, yaw = 0;
};

class Snapshotter : public QObject {
 public:
  Snapshotter(Options o) : o_(std::move(o)), start_(ros::WallTime::now()) {
    panel_ = new rviz::RenderPanel();
    panel_->resize(o_.width, o_.height);
    panel_->show();
    manager_ = new rviz::VisualizationManager(panel_);
    panel_->initialize(manager_->getSceneManager(), manager_);
    manager_->initialize();
    rviz::YamlConfigReader reader;
    rviz::Config config;
    reader.readFile(config, QString::fromStdString(o_.config));
    if (reader.error()) {
      ROS_FATAL("coop_snapshot: cannot read %s: %s", o_.config.c_str(), reader.errorMessage().toStdString().c_str());
      std::exit(1);
    }
    manager_->load(config.mapGetChild("Visualization Manager"));
    manager_->startUpdate();
    fixed_frame_ = manager_->getFixedFrame().toStdString();
    // The displays move their objects in this update, from the tf they have now: poses taken here are
    // the ones the next rendered frame shows (software rendering can be slow, so "now" at capture
    // time may be well ahead of the picture).
    connect(manager_, &rviz::VisualizationManager::preUpdate, this, [this] {
      ++frames_;
      for (const auto& id : o_.tractors) {
        if (tf_.canTransform(fixed_frame_, id + "/base_link", ros::Time(0))) scene_poses_[id] = poseOf(id);
        if (states_.count(id)) scene_states_[id] = states_.at(id);
      }
    });

    markers_sub_ = nh_.subscribe<visualization_msgs::MarkerArray>(o_.markers_topic, 5, [this](const auto&) { ++markers_; });
    for (const auto& id : o_.tractors) {
      state_subs_.push_back(nh_.subscribe<tractor_coop_msgs::TractorState>(
          id + "/state", 20, [this, id](const tractor_coop_msgs::TractorState::ConstPtr& m) { onState(id, *m); }));
    }
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(tf_);
    connect(&poll_, &QTimer::timeout, this, [this] { poll(); });
    poll_.start(20);
  }

 private:
  void onState(const std::string& id, const tractor_coop_msgs::TractorState& m) {
    states_[id] = m;
    if (o_.on_turn && m.turn_state >= o_.turn_state && m.segment_index >= 0) {
      const std::string key = id + "_seg" + twoDigits(m.segment_index);
      if (turns_seen_.insert(key).second) pending_.push_back("turn_" + key);
    }
  }

  static std::string twoDigits(int v) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "%02d", v);
    return buf;
  }

  // Everything the picture needs: both tractors placed (map -> base_link and their URDF links),
  // their states, and markers received.
  std::string missing() const {
    for (const auto& id : o_.tractors) {
      std::string err;
      if (!tf_.canTransform(fixed_frame_, id + "/base_link", ros::Time(0), &err)) return "tf " + fixed_frame_ + " -> " + id + "/base_link";
      if (!tf_.canTransform(id + "/base_link", id + "/implement", ros::Time(0), &err)) return "tf " + id + "/base_link -> " + id + "/implement (robot_state_publisher)";
      if (!states_.count(id)) return id + "/state";
      if (o_.wait_stopped && !states_.at(id).stopped) return id + " to stop (--wait-stopped)";
    }
    if (markers_ < 1) return "markers on " + nh_.resolveName(o_.markers_topic);
    return "";
  }

  Pose poseOf(const std::string& id) const {
    const auto t = tf_.lookupTransform(fixed_frame_, id + "/base_link", ros::Time(0));
    return {t.transform.translation.x, t.transform.translation.y, tf2::getYaw(t.transform.rotation)};
  }

  void fitView() {
    rviz::ViewController* vc = manager_->getViewManager()->getCurrent();
    if (!vc || !vc->subProp("Scale") || vc->subProp("Scale")->getValue().isNull()) return;
    double min_x = 1e18, max_x = -1e18, min_y = 1e18, max_y = -1e18;
    for (const auto& id : o_.tractors) {
      const Pose p = poseOf(id);
      min_x = std::min(min_x, p.x);
      max_x = std::max(max_x, p.x);
      min_y = std::min(min_y, p.y);
      max_y = std::max(max_y, p.y);
    }
    const double margin = 12.0;  // m around the tractors: zones, texts, the trajectory ahead
    const double span_x = std::max(max_x - min_x + 2 * margin, o_.min_span * o_.width / std::min(o_.width, o_.height));
    const double span_y = std::max(max_y - min_y + 2 * margin, o_.min_span * o_.height / std::min(o_.width, o_.height));
    const double scale = std::min(o_.width / span_x, o_.height / span_y);  // pixels per m
    vc->subProp("Scale")->setValue(scale);
    vc->subProp("X")->setValue(0.5 * (min_x + max_x));
    vc->subProp("Y")->setValue(0.5 * (min_y + max_y));
    vc->subProp("Angle")->setValue(0.0);
  }

  std::string viewJson() {
    rviz::ViewController* vc = manager_->getViewManager()->getCurrent();
    std::ostringstream js;
    js << "{\"class\": \"" << (vc ? vc->getClassId().toStdString() : "") << "\"";
    for (const char* p : {"Scale", "X", "Y", "Angle"}) {
      if (vc && vc->subProp(p) && !vc->subProp(p)->getValue().isNull()) {
        js << ", \"" << p << "\": " << vc->subProp(p)->getValue().toDouble();
      }
    }
    js << ", \"width\": " << panel_->width() << ", \"height\": " << panel_->height() << "}";
    return js.str();
  }

  void capture(const std::string& name) {
    const std::string png = o_.out_dir + "/" + name + ".png";
    panel_->getRenderWindow()->update();
    panel_->getRenderWindow()->writeContentsToFile(png);
    std::ofstream js(o_.out_dir + "/" + name + ".json");
    js << "{\n  \"file\": \"" << name << ".png\",\n  \"ros_time\": " << std::fixed << ros::Time::now().toSec()
       << ",\n  \"fixed_frame\": \"" << fixed_frame_ << "\",\n  \"view\": " << viewJson() << ",\n  \"tractors\": {";
    bool first = true;
    for (const auto& id : o_.tractors) {
      const Pose p = scene_poses_.count(id) ? scene_poses_.at(id) : poseOf(id);
      const auto& s = scene_states_.count(id) ? scene_states_.at(id) : states_.at(id);
      js << (first ? "" : ",") << "\n    \"" << id << "\": {\"x\": " << p.x << ", \"y\": " << p.y << ", \"yaw\": " << p.yaw
         << ", \"turn_state\": " << int(s.turn_state) << ", \"segment_index\": " << s.segment_index << "}";
      first = false;
    }
    js << "\n  }\n}\n";
    ++shots_;
    ROS_INFO("coop_snapshot: wrote %s", png.c_str());
  }

  void poll() {
    ros::spinOnce();
    const double waited = (ros::WallTime::now() - start_).toSec();
    const std::string what = missing();
    if (!what.empty()) {
      settled_at_ = -1;
      if (waited > o_.timeout) return finish(1, "timed out after " + std::to_string(int(waited)) + " s waiting for " + what);
      return;
    }
    if (settled_at_ < 0) settled_at_ = frames_;
    if (o_.fit) fitView();
    if (frames_ - settled_at_ < o_.settle_frames) return;  // let the displays draw what arrived
    if (o_.now && !now_done_) {
      capture("now");
      now_done_ = true;
    }
    const double t = ros::Time::now().toSec();
    while (next_at_ < o_.at.size() && t >= o_.at[next_at_]) {
      char name[64];
      std::snprintf(name, sizeof name, "t%08.2f", o_.at[next_at_]);
      capture(name);
      ++next_at_;
    }
    while (!pending_.empty() && shots_ < o_.max_shots) {
      capture(pending_.front());
      pending_.pop_front();
    }
    bool all_done = true;
    for (const auto& id : o_.tractors) all_done = all_done && states_.count(id) && states_.at(id).route_done;
    const bool at_done = next_at_ >= o_.at.size();
    if (o_.on_turn && (all_done || shots_ >= o_.max_shots) && at_done) return finish(0, "");
    if (!o_.on_turn && at_done) return finish(0, "");
    if (waited > o_.timeout) {
      if (o_.on_turn && at_done && !turns_seen_.empty()) return finish(0, "");
      return finish(1, "timed out after " + std::to_string(int(waited)) + " s: " + std::to_string(o_.at.size() - next_at_) +
                    " --at snapshots and " + (turns_seen_.empty() && o_.on_turn ? "every" : "no") + " turn snapshot missing");
    }
  }

  void finish(int code, const std::string& why) {
    if (!why.empty()) ROS_ERROR("coop_snapshot: %s", why.c_str());
    const double wall = (ros::WallTime::now() - start_).toSec();
    ROS_INFO("coop_snapshot: %d snapshot(s) in %s; %ld frames rendered in %.1f s wall (%.1f per s)", shots_,
             o_.out_dir.c_str(), frames_, wall, frames_ / std::max(wall, 1e-3));
    poll_.stop();
    QApplication::exit(code);
  }

  Options o_;
  ros::WallTime start_;
  ros::NodeHandle nh_;
  rviz::RenderPanel* panel_ = nullptr;
  rviz::VisualizationManager* manager_ = nullptr;
  std::string fixed_frame_;
  tf2_ros::Buffer tf_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  ros::Subscriber markers_sub_;
  std::vector<ros::Subscriber> state_subs_;
  std::map<std::string, tractor_coop_msgs::TractorState> states_;
  std::map<std::string, Pose> scene_poses_;  ///< as of the last display update
  std::map<std::string, tractor_coop_msgs::TractorState> scene_states_;
  std::set<std::string> turns_seen_;
  std::deque<std::string> pending_;
  QTimer poll_;
  long frames_ = 0;
  long settled_at_ = -1;
  int markers_ = 0;
  int shots_ = 0;
  bool now_done_ = false;
  std::size_t next_at_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "coop_snapshot", ros::init_options::AnonymousName);
  const Options o = parse(argc, argv);
  QApplication app(argc, argv);
  Snapshotter s(o);
  return app.exec();
}
