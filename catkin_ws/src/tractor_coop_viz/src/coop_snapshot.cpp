// coop_snapshot: renders an rviz config offscreen with librviz (no rviz window, no desktop grab) and
// writes PNGs of a running job at given sim times and/or at each headland turn. It is no lock-step
// participant: it buffers tf, the tractors' states, the safety status and the markers, and renders each
// picture afterwards from the buffer as of the picture's stamp (rviz's FrameManager synchronised to that
// stamp, the buffered MarkerArray re-published to the display), so the clock is never held and the
// picture shows the scene at its stamp however fast the simulation runs. Each PNG gets a JSON sidecar
// (view, tractor poses and states, safety status at the stamp) so a check can map the map frame to pixels.
#include <OGRE/OgreRenderWindow.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <rviz/config.h>
#include <rviz/display.h>
#include <rviz/display_group.h>
#include <rviz/frame_manager.h>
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
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "tractor_coop_msgs/SafetyStatus.h"
#include "tractor_coop_msgs/TractorState.h"

namespace {

const char* kUsage =
    "usage: coop_snapshot --config FILE.rviz --out-dir DIR [--now] [--at T1,T2,...] [--on-turn]\n"
    "         [--turn-state N] [--turn-tractors \"rt1\"] [--tractors \"rt1 rt2\"] [--markers-topic markers]\n"
    "         [--status-topic safety_status] [--width W] [--height H] [--fit | --keep-view] [--min-span M]\n"
    "         [--timeout S] [--max-shots N] [--settle-frames N] [--buffer S] [--ready-file PATH]\n"
    "  --now         one snapshot of the latest scene once everything has arrived (default without --at/--on-turn)\n"
    "  --at          snapshots of the scene at each ROS time T (sim time under use_sim_time), in s\n"
    "  --on-turn     one snapshot per headland turn of each --turn-tractors tractor (default: all), of the\n"
    "                scene when its T_F first reaches N (default 5, mid-turn of the 9 states)\n"
    "  --fit         centre the top-down view on the tractors (default); --keep-view keeps the config's view\n"
    "  --buffer      s of sim time kept of tf, states and markers (default 300): how late a picture may be rendered\n"
    "  --ready-file  written once subscribed (start the job after it appears to miss nothing)\n"
    "  --timeout     wall seconds before giving up (default 120); exit 1 if a requested snapshot is missing\n"
    "Ends when every requested snapshot is written (--on-turn: when every tractor's route is done) or on\n"
    "shutdown (exit 1 if a requested snapshot is missing or a turn happened before the first state arrived).\n";

struct Options {
  std::string config;
  std::string out_dir;
  bool now = false;
  std::vector<double> at;
  bool on_turn = false;
  int turn_state = 5;
  std::vector<std::string> tractors{"rt1", "rt2"};
  std::vector<std::string> turn_tractors;  // empty: all tractors
  std::string markers_topic = "markers";
  std::string status_topic = "safety_status";
  int width = 1280;
  int height = 1024;
  bool fit = true;
  double min_span = 40.0;  // m shown across the smaller image side at least
  double timeout = 120.0;
  int max_shots = 100;
  int settle_frames = 6;  // rendered frames between the scene set-up and the capture
  double buffer = 300.0;
  std::string ready_file;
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

std::vector<std::string> words(const std::string& text) {
  std::stringstream ss(text);
  std::vector<std::string> out;
  for (std::string t; ss >> t;) out.push_back(t);
  return out;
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
    else if (a == "--fit") o.fit = true;
    else if (a == "--keep-view") o.fit = false;
    else if (a == "--at") {
      std::stringstream ss(value(i));
      for (std::string t; std::getline(ss, t, ',');) o.at.push_back(number("--at", t));
    } else if (a == "--turn-state") o.turn_state = static_cast<int>(number(a, value(i)));
    else if (a == "--tractors") o.tractors = words(value(i));
    else if (a == "--turn-tractors") o.turn_tractors = words(value(i));
    else if (a == "--markers-topic") o.markers_topic = value(i);
    else if (a == "--status-topic") o.status_topic = value(i);
    else if (a == "--width") o.width = static_cast<int>(number(a, value(i)));
    else if (a == "--height") o.height = static_cast<int>(number(a, value(i)));
    else if (a == "--min-span") o.min_span = number(a, value(i));
    else if (a == "--timeout") o.timeout = number(a, value(i));
    else if (a == "--max-shots") o.max_shots = static_cast<int>(number(a, value(i)));
    else if (a == "--settle-frames") o.settle_frames = static_cast<int>(number(a, value(i)));
    else if (a == "--buffer") o.buffer = number(a, value(i));
    else if (a == "--ready-file") o.ready_file = value(i);
    else if (a == "-h" || a == "--help") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    } else usageError("unknown argument " + a);
  }
  if (o.config.empty()) usageError("--config is required");
  if (o.out_dir.empty()) usageError("--out-dir is required");
  if (o.width < 16 || o.height < 16) usageError("--width and --height must be >= 16");
  if (o.tractors.empty()) usageError("--tractors must name at least one tractor");
  if (o.turn_tractors.empty()) o.turn_tractors = o.tractors;
  for (const auto& t : o.turn_tractors) {
    if (std::find(o.tractors.begin(), o.tractors.end(), t) == o.tractors.end()) {
      usageError("--turn-tractors = " + t + ": not one of --tractors");
    }
  }
  if (!(o.min_span > 0.0) || !(o.timeout > 0.0) || !(o.buffer > 0.0) || o.turn_state < 1 || o.turn_state > 9 ||
      o.settle_frames < 1 || o.max_shots < 1) {
    usageError("--min-span, --timeout, --buffer must be > 0, --settle-frames and --max-shots >= 1, --turn-state 1..9");
  }
  if (!o.now && o.at.empty() && !o.on_turn) o.now = true;
  std::error_code made;
  std::filesystem::create_directories(o.out_dir, made);
  if (made) usageError("--out-dir = " + o.out_dir + ": " + made.message());
  std::sort(o.at.begin(), o.at.end());
  return o;
}

struct Pose {
  double x = 0, y = 0, yaw = 0;
};

/// One picture to take: the scene as of `stamp`.
struct Shot {
  std::string name;
  ros::Time stamp;  // zero: the latest scene (--now)
  std::string event;
  std::string turn_tractor;
  int turn = 0;
  bool at_next_markers = false;  // the stamp becomes that of the first markers drawn from states >= it
};

/// Keeps the messages of the last `span` seconds (by header stamp) and finds the last one at or before t.
template <class M>
class History {
 public:
  void add(const M& m, double span) {
    if (!items_.empty() && m.header.stamp < items_.back().header.stamp) items_.clear();  // time jumped back
    items_.push_back(m);
    while (items_.size() > 1 && (items_.back().header.stamp - items_.front().header.stamp).toSec() > span) items_.pop_front();
  }
  const M* at(const ros::Time& t) const {
    const auto after = std::upper_bound(items_.begin(), items_.end(), t,
                                        [](const ros::Time& v, const M& m) { return v < m.header.stamp; });
    return after == items_.begin() ? nullptr : &*std::prev(after);
  }
  /// The first message stamped at or after t.
  const M* from(const ros::Time& t) const {
    const auto it = std::lower_bound(items_.begin(), items_.end(), t,
                                     [](const M& m, const ros::Time& v) { return m.header.stamp < v; });
    return it == items_.end() ? nullptr : &*it;
  }
  const M* latest() const { return items_.empty() ? nullptr : &items_.back(); }
  bool empty() const { return items_.empty(); }

 private:
  std::deque<M> items_;
};

/// A MarkerArray by the stamp of its DELETEALL (coop_markers: the oldest tractor state it drew).
struct StampedMarkers {
  std_msgs::Header header;
  visualization_msgs::MarkerArray::ConstPtr markers;  // shared, not copied: arrays arrive at ~100 Hz wall
};

class Snapshotter : public QObject {
 public:
  // Everything that runs threads on the tf buffer goes before the buffer (rviz's FrameManager holds the
  // listener): exiting while the job still publishes crashed otherwise.
  ~Snapshotter() override {
    spinner_.stop();
    delete manager_;
    delete panel_;
    tf_listener_.reset();
  }

  explicit Snapshotter(Options o)
      : o_(std::move(o)),
        start_(ros::WallTime::now()),
        tf_(std::make_shared<tf2_ros::Buffer>(ros::Duration(o_.buffer))),
        tf_listener_(std::make_shared<tf2_ros::TransformListener>(*tf_)) {
    // Buffered on a thread of their own: rendering blocks the Qt thread for seconds at a time, and a
    // queue overflowing meanwhile would leave gaps in the history.
    buffer_nh_.setCallbackQueue(&buffer_queue_);
    markers_sub_ = buffer_nh_.subscribe<visualization_msgs::MarkerArray>(
        o_.markers_topic, 20, [this](const visualization_msgs::MarkerArray::ConstPtr& m) { onMarkers(m); });
    status_sub_ = buffer_nh_.subscribe<tractor_coop_msgs::SafetyStatus>(
        o_.status_topic, 50, [this](const tractor_coop_msgs::SafetyStatus::ConstPtr& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          status_.add(*m, o_.buffer);
        });
    for (const auto& id : o_.tractors) {
      state_subs_.push_back(buffer_nh_.subscribe<tractor_coop_msgs::TractorState>(
          id + "/state", 100, [this, id](const tractor_coop_msgs::TractorState::ConstPtr& m) { onState(id, *m); }));
    }
    // The display gets the buffered array of each picture's stamp on a topic of its own.
    replay_topic_ = ros::this_node::getName() + "/scene_markers";
    replay_pub_ = nh_.advertise<visualization_msgs::MarkerArray>(replay_topic_, 1, /*latch=*/true);
    spinner_.start();
    if (!o_.ready_file.empty()) std::ofstream(o_.ready_file) << ros::this_node::getName() << "\n";
    for (double t : o_.at) {
      char name[64];
      std::snprintf(name, sizeof name, "t%08.2f", t);
      queued_.push_back({name, ros::Time(t), "at", "", 0});
    }
    connect(&poll_, &QTimer::timeout, this, [this] { poll(); });
    poll_.start(20);
  }

 private:
  void onMarkers(const visualization_msgs::MarkerArray::ConstPtr& m) {
    if (m->markers.empty()) return;
    std::lock_guard<std::mutex> lock(mutex_);
    markers_.add({m->markers.front().header, m}, o_.buffer);
  }

  void onState(const std::string& id, const tractor_coop_msgs::TractorState& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!states_.count(id) && m.segment_index > 1) missed_ = true;  // joined after this tractor's first turn
    states_[id].add(m, o_.buffer);
    const bool turner = std::find(o_.turn_tractors.begin(), o_.turn_tractors.end(), id) != o_.turn_tractors.end();
    if (!o_.on_turn || !turner || m.turn_state < o_.turn_state || m.segment_index < 0) return;
    const int turn = m.pass_index + 1;  // while turning, pass_index is the pass turned away from
    char name[64];
    std::snprintf(name, sizeof name, "turn_%s_%02d", id.c_str(), turn);
    if (turns_seen_.insert(name).second && int(shots_ + queued_.size()) < o_.max_shots) {
      // The markers (T_F texts, zone colours) lag the states a little: the picture is of the first
      // instant the markers show this state.
      queued_.push_back({name, m.header.stamp, "turn", id, turn, true});
    }
  }

  // What a picture at t still needs (empty: ready). t zero = the latest of everything.
  std::string missing(const ros::Time& t) const {
    for (const auto& id : o_.tractors) {
      std::string err;
      if (!tf_->canTransform(id + "/base_link", id + "/implement", ros::Time(0), &err)) {
        return "tf " + id + "/base_link -> " + id + "/implement (robot_state_publisher)";
      }
      if (!tf_->canTransform(fixed_frame_, id + "/base_link", t, &err)) return "tf " + fixed_frame_ + " -> " + id + "/base_link";
      if (!states_.count(id) || !states_.at(id).at(t.isZero() ? ros::TIME_MAX : t)) return id + "/state";
    }
    if (!markers_.at(t.isZero() ? ros::TIME_MAX : t)) return "markers on " + nh_.resolveName(o_.markers_topic);
    return "";
  }

  // The newest stamp every tractor's tf has reached: the stamp of a --now picture.
  ros::Time latestCommon() const {
    ros::Time t = ros::TIME_MAX;
    for (const auto& id : o_.tractors) {
      t = std::min(t, tf_->lookupTransform(fixed_frame_, id + "/base_link", ros::Time(0)).header.stamp);
    }
    return t;
  }

  Pose poseAt(const std::string& id, const ros::Time& t) const {
    const auto tr = tf_->lookupTransform(fixed_frame_, id + "/base_link", t);
    return {tr.transform.translation.x, tr.transform.translation.y, tf2::getYaw(tr.transform.rotation)};
  }

  // librviz is loaded once the tractor models are published (the RobotModel displays read
  // robot_description on load), not at start: the job may be started after this tool.
  bool ensureRviz() {
    if (manager_) return true;
    for (const auto& id : o_.tractors) {
      if (!tf_->canTransform(id + "/base_link", id + "/implement", ros::Time(0))) return false;
    }
    panel_ = new rviz::RenderPanel();
    panel_->resize(o_.width, o_.height);
    panel_->show();
    manager_ = new rviz::VisualizationManager(panel_, nullptr, tf_, tf_listener_);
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
    if (manager_->getFixedFrame().toStdString() != fixed_frame_) {
      ROS_FATAL("coop_snapshot: %s: fixed frame %s, expected %s", o_.config.c_str(),
                manager_->getFixedFrame().toStdString().c_str(), fixed_frame_.c_str());
      std::exit(1);
    }
    int marker_displays = 0;
    rviz::DisplayGroup* root = manager_->getRootDisplayGroup();
    for (int i = 0; i < root->numDisplays(); ++i) {
      rviz::Display* d = root->getDisplayAt(i);
      if (d->getClassId() == "rviz/MarkerArray" && d->subProp("Marker Topic")) {
        d->subProp("Marker Topic")->setValue(QString::fromStdString(replay_topic_));
        ++marker_displays;
      }
    }
    if (marker_displays == 0) ROS_WARN("coop_snapshot: %s has no MarkerArray display", o_.config.c_str());
    // "Latest" tf lookups of the displays (robot models, frame-locked zones, tf axes) resolve to the
    // picture's stamp, set per picture with syncTime().
    manager_->getFrameManager()->setSyncMode(rviz::FrameManager::SyncExact);
    connect(manager_, &rviz::VisualizationManager::preUpdate, this, [this] { ++frames_; });
    ROS_INFO("coop_snapshot: rviz loaded after %.1f s", (ros::WallTime::now() - start_).toSec());
    return true;
  }

  void fitView(const std::map<std::string, Pose>& poses) {
    rviz::ViewController* vc = manager_->getViewManager()->getCurrent();
    if (!vc || !vc->subProp("Scale") || vc->subProp("Scale")->getValue().isNull()) return;
    double min_x = 1e18, max_x = -1e18, min_y = 1e18, max_y = -1e18;
    for (const auto& [id, p] : poses) {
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

  static std::string quoted(const std::string& s) {
    std::string out = "\"";
    for (char c : s) {
      if (c == '"' || c == '\\') out += '\\';
      if (c == '\n') out += "\\n";
      else out += c;
    }
    return out + "\"";
  }

  // Sets the scene of the current shot up: tf synchronised to its stamp, its markers, the view.
  void stage() {
    Shot& s = queued_.front();
    if (s.stamp.isZero()) s.stamp = latestCommon();
    manager_->getFrameManager()->syncTime(s.stamp);
    const StampedMarkers* m = markers_.at(s.stamp);
    replay_pub_.publish(*(m ? m : markers_.latest())->markers);
    scene_.clear();
    for (const auto& id : o_.tractors) scene_[id] = poseAt(id, s.stamp);
    if (o_.fit) fitView(scene_);
    staged_at_ = frames_;
    staging_wall_ = ros::WallTime::now();
    manager_->startUpdate();
  }

  void capture() {
    std::unique_lock<std::mutex> lock(mutex_);
    const Shot s = queued_.front();
    queued_.pop_front();
    lock.unlock();
    const std::string png = o_.out_dir + "/" + s.name + ".png";
    panel_->getRenderWindow()->update();
    panel_->getRenderWindow()->writeContentsToFile(png);
    lock.lock();
    // Written beside and renamed into place: a reader that sees the JSON sees it whole, and the PNG
    // (written before it) complete.
    const std::string json = o_.out_dir + "/" + s.name + ".json";
    std::ofstream js(json + ".tmp");
    js << std::fixed;
    js << "{\n  \"file\": " << quoted(s.name + ".png") << ",\n  \"event\": " << quoted(s.event)
       << ",\n  \"stamp\": " << s.stamp.toSec() << ",\n  \"ros_time_rendered\": " << ros::Time::now().toSec();
    if (s.event == "turn") js << ",\n  \"turn\": " << s.turn << ",\n  \"turn_tractor\": " << quoted(s.turn_tractor);
    js << ",\n  \"fixed_frame\": " << quoted(fixed_frame_) << ",\n  \"view\": " << viewJson();
    if (const StampedMarkers* m = markers_.at(s.stamp)) js << ",\n  \"markers_stamp\": " << m->header.stamp.toSec();
    if (const auto* st = status_.at(s.stamp)) {
      js << ",\n  \"safety\": {\"stamp\": " << st->header.stamp.toSec() << ", \"model\": " << quoted(st->model)
         << ", \"zone_distance\": " << st->zone_distance << ", \"zone_limit\": " << st->zone_limit
         << ", \"antenna_distance\": " << st->antenna_distance << ", \"coop_step\": " << st->coop_step
         << ", \"rt1_wait_reason\": " << quoted(st->rt1_wait_reason) << ", \"rt2_wait_reason\": "
         << quoted(st->rt2_wait_reason) << ", \"link_ok\": " << (st->link_ok ? "true" : "false") << "}";
    }
    js << ",\n  \"tractors\": {";
    bool first = true;
    for (const auto& id : o_.tractors) {
      const Pose& p = scene_.at(id);
      const auto* at = states_.at(id).at(s.stamp);
      const auto& st = at ? *at : *states_.at(id).latest();
      js << (first ? "" : ",") << "\n    " << quoted(id) << ": {\"x\": " << p.x << ", \"y\": " << p.y << ", \"yaw\": " << p.yaw
         << ", \"state_stamp\": " << st.header.stamp.toSec() << ", \"turn_state\": " << int(st.turn_state)
         << ", \"segment_index\": " << st.segment_index << ", \"pass_index\": " << st.pass_index
         << ", \"speed\": " << st.speed << ", \"stopped\": " << (st.stopped ? "true" : "false")
         << ", \"status\": " << quoted(st.status) << "}";
      first = false;
    }
    js << "\n  },\n  \"render_wall_s\": " << (ros::WallTime::now() - staging_wall_).toSec() << "\n}\n";
    js.close();
    if (!js || std::rename((json + ".tmp").c_str(), json.c_str()) != 0)
      ROS_ERROR("coop_snapshot: could not write %s", json.c_str());
    ++shots_;
    ROS_INFO("coop_snapshot: wrote %s (scene at %.2f s, %.1f s of sim time after it)", png.c_str(), s.stamp.toSec(),
             (ros::Time::now() - s.stamp).toSec());
  }

  bool routesDone() const {
    for (const auto& id : o_.tractors) {
      if (!states_.count(id) || !states_.at(id).latest()->route_done) return false;
    }
    return true;
  }

  // The Qt thread's cycle. The buffer thread only waits for the mutex while data is looked up, never
  // while rviz loads or renders.
  void poll() {
    ros::spinOnce();
    const double waited = (ros::WallTime::now() - start_).toSec();
    if (staged_at_ >= 0) {  // rendering the front shot
      if (frames_ - staged_at_ < o_.settle_frames) return;
      capture();
      staged_at_ = -1;
      manager_->stopUpdate();  // no rendering between pictures: the CPU goes to the job
    }
    std::unique_lock<std::mutex> lock(mutex_);
    if (!ros::ok()) return finish(allWritten() ? 0 : 1, allWritten() ? "" : "shut down with snapshots missing");
    if (o_.now && !now_queued_) {
      queued_.push_front({"now", ros::Time(), "now", "", 0});
      now_queued_ = true;
    }
    if (!queued_.empty() && queued_.front().at_next_markers) {
      Shot& s = queued_.front();
      if (const StampedMarkers* m = markers_.from(s.stamp)) {
        s.stamp = m->header.stamp;
        s.at_next_markers = false;
      }
    }
    if (!queued_.empty()) {
      const Shot& s = queued_.front();
      const std::string what = s.at_next_markers ? "markers drawn from states after " + std::to_string(s.stamp.toSec()) : missing(s.stamp);
      if (what.empty()) {
        if (manager_) return stage();
        lock.unlock();
        ensureRviz();
        return;
      }
      if (!what.empty() && waited > o_.timeout) return finish(1, "timed out after " + std::to_string(int(waited)) + " s waiting for " + what + " for " + s.name);
      // A stamp older than everything buffered can never be rendered.
      const auto first = states_.find(o_.tractors[0]);
      if (!s.stamp.isZero() && first != states_.end() && first->second.at(s.stamp) == nullptr &&
          first->second.latest()->header.stamp > s.stamp + ros::Duration(o_.buffer)) {
        ROS_ERROR("coop_snapshot: %s: %.2f s is older than the buffer", s.name.c_str(), s.stamp.toSec());
        failed_ = true;
        queued_.pop_front();
      }
      return;
    }
    if (o_.on_turn ? routesDone() : (now_queued_ || !o_.at.empty())) return finish(allWritten() ? 0 : 1, missed_ ? "a headland turn happened before the first state arrived" : "");
    if (waited > o_.timeout) return finish(o_.on_turn && !turns_seen_.empty() && !failed_ && !missed_ ? 0 : 1, "timed out after " + std::to_string(int(waited)) + " s");
  }

  bool allWritten() const { return queued_.empty() && !failed_ && !missed_; }

  void finish(int code, const std::string& why) {
    if (!why.empty()) ROS_ERROR("coop_snapshot: %s", why.c_str());
    const double wall = (ros::WallTime::now() - start_).toSec();
    ROS_INFO("coop_snapshot: %d snapshot(s) in %s; %ld frames rendered in %.1f s wall", shots_, o_.out_dir.c_str(), frames_, wall);
    poll_.stop();
    QApplication::exit(code);
  }

  Options o_;
  ros::WallTime start_;
  ros::NodeHandle nh_;
  ros::NodeHandle buffer_nh_;
  ros::CallbackQueue buffer_queue_;
  ros::AsyncSpinner spinner_{1, &buffer_queue_};
  std::mutex mutex_;  ///< the histories and the shot queue: written by the buffer thread, read by the Qt thread
  std::string fixed_frame_ = "map";
  std::shared_ptr<tf2_ros::Buffer> tf_;
  std::shared_ptr<tf2_ros::TransformListener> tf_listener_;
  rviz::RenderPanel* panel_ = nullptr;
  rviz::VisualizationManager* manager_ = nullptr;
  ros::Subscriber markers_sub_;
  ros::Subscriber status_sub_;
  std::vector<ros::Subscriber> state_subs_;
  std::string replay_topic_;
  ros::Publisher replay_pub_;
  std::map<std::string, History<tractor_coop_msgs::TractorState>> states_;
  History<tractor_coop_msgs::SafetyStatus> status_;
  History<StampedMarkers> markers_;
  std::map<std::string, Pose> scene_;
  std::set<std::string> turns_seen_;
  std::deque<Shot> queued_;
  QTimer poll_;
  long frames_ = 0;
  long staged_at_ = -1;
  ros::WallTime staging_wall_;
  int shots_ = 0;
  bool now_queued_ = false;
  bool failed_ = false;
  bool missed_ = false;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "coop_snapshot", ros::init_options::AnonymousName);
  const Options o = parse(argc, argv);
  QApplication app(argc, argv);
  int code = 0;
  {
    Snapshotter s(o);
    code = app.exec();
  }
  ros::shutdown();
  return code;
}
