#include "service/service.hpp"

#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <deque>
#include <mutex>
#include <optional>
#include <thread>
#include <variant>
#include <vector>

#include "driver/robotiq_driver.hpp"
#include "driver/svh_driver.hpp"
#include "feedback/glove_feedback.hpp"
#include "feedback/master_feedback.hpp"
#include "feedback/tactile_estimator.hpp"
#include "intent/intent_detector.hpp"
#include "intent/simulated_operator.hpp"
#include "mapping/mapper.hpp"
#include "model/loader.hpp"
#include "operator/operator_device.hpp"
#include "operator/udp_link.hpp"
#include "planning/async_planner.hpp"
#include "planning/supervisor.hpp"
#include "service/session_log.hpp"
#include "sim/hold.hpp"
#include "sim/sim_driver.hpp"

namespace telegrasp {
namespace {

using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

std::atomic<bool> g_stop{false}, g_estop{false};

constexpr int kMaxActuators = 16;

// ---- Records the tick hands to the logger (fixed size: copying one never allocates) ----
struct TickItem {
  double t = 0.0;
  int na = 0, nm = 0;
  std::array<double, kMaxActuators> a{}, target{}, measured{};
  int mode = -1;
  int state = 0;  // 0 tracking, 1 transition, 2 blending, 3 frozen, 4 halted, 5 waiting for a plan
  double clearance_m = 0.0;
  bool grasping = false;
  double area_hat = 0.0, area_rate = 0.0;
  std::array<double, 4> d_hat{};
  double work_us = 0.0;
};
struct SampleItem {
  std::uint64_t seq = 0;
  OperatorSample s;
};
struct IntentItem {
  double t = 0.0;
  bool start = true;
  ControlMode mode = ControlMode::kBasic;
};
struct FeedbackItem {
  double t = 0.0;
  std::array<std::array<double, 3>, 5> f{};
  std::array<int, 5> vib{};
};
struct EventItem {
  double t = 0.0;
  const char* what = "";    // static text
  const char* detail = "";  // static text
};
struct HoldItem {  // the operator closed on (active) or released (not active) the task object `index`
  double t = 0.0;
  int index = -1;
  bool active = false;
  int na = 0;
  std::array<double, kMaxActuators> a{};
};
using LogItem = std::variant<TickItem, SampleItem, IntentItem, FeedbackItem, EventItem, HoldItem>;

// Single-producer (the tick) single-consumer (the logger) ring of fixed capacity.
class LogRing {
 public:
  explicit LogRing(size_t capacity) : buf_(capacity) {}
  bool push(const LogItem& item) noexcept {
    const size_t h = head_.load(std::memory_order_relaxed);
    const size_t next = (h + 1) % buf_.size();
    if (next == tail_.load(std::memory_order_acquire)) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    buf_[h] = item;
    head_.store(next, std::memory_order_release);
    return true;
  }
  bool pop(LogItem& out) noexcept {
    const size_t t = tail_.load(std::memory_order_relaxed);
    if (t == head_.load(std::memory_order_acquire)) return false;
    out = buf_[t];
    tail_.store((t + 1) % buf_.size(), std::memory_order_release);
    return true;
  }
  std::uint64_t dropped() const { return dropped_.load(); }

 private:
  std::vector<LogItem> buf_;
  std::atomic<size_t> head_{0}, tail_{0};
  std::atomic<std::uint64_t> dropped_{0};
};

// Percentiles from a fixed histogram (0.1 µs bins up to 20 ms; longer values in the last bin).
class Histogram {
 public:
  Histogram() : bins_(200000, 0) {}
  void add(double us) noexcept {
    const double b = std::clamp(us * 10.0, 0.0, static_cast<double>(bins_.size() - 1));
    ++bins_[static_cast<size_t>(b)];
    ++n_;
    max_ = std::max(max_, us);
  }
  double quantile(double q) const {
    if (n_ == 0) return 0.0;
    const std::uint64_t want = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(n_)));
    std::uint64_t seen = 0;
    for (size_t i = 0; i < bins_.size(); ++i) {
      seen += bins_[i];
      if (seen >= std::max<std::uint64_t>(want, 1)) return static_cast<double>(i) / 10.0;
    }
    return max_;
  }
  double max() const { return max_; }
  std::uint64_t count() const { return n_; }

 private:
  std::vector<std::uint32_t> bins_;
  std::uint64_t n_ = 0;
  double max_ = 0.0;
};

const char* state_name(int s) {
  static const char* names[] = {"tracking", "transition", "blending", "frozen", "halted", "waiting_for_plan"};
  return s >= 0 && s < 6 ? names[s] : "tracking";
}

const char* control_mode_name(ControlMode m) {
  switch (m) {
    case ControlMode::kBasic: return "basic";
    case ControlMode::kPinch: return "pinch";
    case ControlMode::kScissor: return "scissor";
    case ControlMode::kRing: return "ring";
    default: return "halt";
  }
}

// The scripted task's object and grasp for each control mode (the seed's objects, as primitives).
struct TaskObject {
  std::string grasp;
  SimObject object;
};
TaskObject task_object(ControlMode m) {
  switch (m) {
    case ControlMode::kPinch: return {"precision_sphere", make_sphere("ball (tennis-ball size)", 0.03, 0.06)};
    case ControlMode::kScissor: return {"adduction_grip", make_cylinder("pen", 0.006, 0.14, 0.02)};
    case ControlMode::kRing: return {"tip_pinch", make_sphere("marble", 0.012, 0.02)};
    default: return {"medium_wrap", make_cylinder("can (soup-can size)", 0.033, 0.10, 0.35)};
  }
}

json pose_json(const Pose& X) {
  json R = json::array();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R.push_back(X.R(r, c));
  return {{"p", {X.p.x(), X.p.y(), X.p.z()}}, {"R", R}};
}

json object_json(const std::string& name, const SimObject& o, const Pose& X_BO) {
  json j = {{"name", name}, {"mass", o.mass_kg}, {"X_BO", pose_json(X_BO)}};
  if (o.pieces.size() == 1) {
    const CollisionShape& s = o.pieces[0];
    switch (s.kind) {
      case CollisionShape::Kind::kSphere: j["shape"] = "sphere", j["radius"] = s.radius; break;
      case CollisionShape::Kind::kCylinder: j["shape"] = "cylinder", j["radius"] = s.radius, j["length"] = s.length; break;
      case CollisionShape::Kind::kBox: j["shape"] = "box", j["size"] = {s.box_size.x(), s.box_size.y(), s.box_size.z()}; break;
      default: j["shape"] = "mesh"; break;
    }
  }
  return j;
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

}  // namespace

void TeleopService::request_stop() noexcept { g_stop.store(true); }
void TeleopService::request_estop() noexcept { g_estop.store(true); }
void TeleopService::clear_requests() noexcept {
  g_stop.store(false);
  g_estop.store(false);
}

struct TeleopService::Impl {
  ServiceConfig config;
  HandModel robot, human, master;
  AllowedCollisions acm;
  std::unique_ptr<TransitionPlanner> planner;
  std::unique_ptr<ModeRoadmap> roadmap;
  std::unique_ptr<AsyncTransitionPlanner> async;
  std::unique_ptr<TransitionSupervisor> supervisor;
  std::unique_ptr<IntentDetector> intent;
  std::unique_ptr<Mapper> mapper;
  std::unique_ptr<TactileEstimator> estimator;
  std::unique_ptr<MasterFeedback> feedback;
  std::unique_ptr<HandDriver> driver;
  SimHandDriver* sim = nullptr;
  RobotiqDriver* robotiq = nullptr;
  SvhDriver* svh = nullptr;
  std::unique_ptr<OperatorDevice> device;
  SimulatedOperatorDevice* simulated = nullptr;
  std::vector<GestureLabel> labels;

  // Session log (and the exact clearance of every command, computed on the logger's thread with its
  // own checker: the supervisor's per-tick figure is only a lower bound).
  std::unique_ptr<CollisionChecker> clearance_cc;
  Eigen::VectorXd clearance_a;
  double clearance_last = 0.0, clearance_min = INFINITY;
  SessionLogWriter writer;
  LogRing ring{1 << 15};
  std::mutex side_mutex;          // guards side_records (plans, holds, events from other threads)
  std::vector<json> side_records;
  std::string log_error;   // guarded by side_mutex
  long log_failures = 0;   // guarded by side_mutex
  std::atomic<bool> tick_failed{false};
  SampleTimeline* timeline = nullptr;  // simulated or CSV operator: its end
  std::atomic<bool> logging{false};
  std::thread logger;

  // Hold validation (worker) and the task's objects (scenario).
  std::atomic<int> hold_job{-1};  // label index posted by the tick
  std::thread hold_worker, scenario;
  std::atomic<bool> workers_running{false};
  std::atomic<int> holds_checked{0}, holds_held{0};
  std::vector<TaskObject> task;   // per label
  std::vector<HoldCase> task_cases;

  // Statistics (written by the tick thread, read after it ends or as relaxed snapshots).
  Histogram work, lateness, work_input, work_supervisor, work_feedback;
  std::atomic<long> overruns{0};
  std::atomic<int> grasps{0}, mode_switches{0}, plan_requests{0}, plans_refused{0}, stale_events{0}, halts{0}, driver_faults_seen{0};
  std::atomic<double> t_now{0.0}, tick_p99{0.0};
  std::atomic<int> hand_mode_now{-1}, state_now{0};
  std::vector<int> operator_finger_of_master;  // per master fingertip: OperatorFinger (thumb, index, middle) or −1
  std::vector<double> vibration_thresholds_n = GloveFeedbackOptions{}.levels_n;
  std::vector<std::pair<double, ControlMode>> detected;  // grasp starts (reserved up front)
  std::atomic<bool> estopped{false};
  std::string end_reason = "duration reached";

  void log_side(json j) {
    std::lock_guard<std::mutex> lock(side_mutex);
    side_records.push_back(std::move(j));
  }

  json to_json(const LogItem& item) const {
    return std::visit(
        [&](const auto& r) -> json {
          using T = std::decay_t<decltype(r)>;
          if constexpr (std::is_same_v<T, TickItem>) {
            json a = json::array(), tg = json::array(), ms = json::array();
            for (int i = 0; i < r.na; ++i) a.push_back(r.a[static_cast<size_t>(i)]), tg.push_back(r.target[static_cast<size_t>(i)]);
            for (int i = 0; i < r.nm; ++i) ms.push_back(r.measured[static_cast<size_t>(i)]);
            return {{"k", "tick"}, {"t", r.t}, {"a", a}, {"target", tg}, {"measured", ms},
                    {"mode", r.mode >= 0 ? robot.modes[static_cast<size_t>(r.mode)].name : std::string("none")},
                    {"state", state_name(r.state)}, {"clearance_m", r.clearance_m}, {"grasping", r.grasping},
                    {"area_hat", r.area_hat}, {"area_rate", r.area_rate}, {"d_hat", r.d_hat}, {"work_us", r.work_us}};
          } else if constexpr (std::is_same_v<T, SampleItem>) {
            json tips = json::array();
            for (int f = 0; f < kNumOperatorFingers; ++f) {
              if (r.s.has(f)) {
                const auto& p = r.s.p_D[static_cast<size_t>(f)];
                tips.push_back({p.x(), p.y(), p.z()});
              } else {
                tips.push_back(nullptr);
              }
            }
            json glove = json::array();
            if (r.s.has_glove)
              for (double q : r.s.glove_q) glove.push_back(q);
            return {{"k", "sample"}, {"t", r.s.t}, {"seq", r.seq}, {"tips", tips}, {"glove", glove}};
          } else if constexpr (std::is_same_v<T, IntentItem>) {
            return {{"k", "intent"}, {"t", r.t}, {"event", r.start ? "grasp_start" : "grasp_end"}, {"mode", control_mode_name(r.mode)}};
          } else if constexpr (std::is_same_v<T, HoldItem>) {
            const size_t i = static_cast<size_t>(r.index);
            json a = json::array();
            for (int k = 0; k < r.na; ++k) a.push_back(r.a[static_cast<size_t>(k)]);
            return {{"k", "hold"}, {"t", r.t}, {"object", task[i].object.name + " #" + std::to_string(r.index)}, {"grasp", task[i].grasp},
                    {"active", r.active}, {"a", a}};
          } else if constexpr (std::is_same_v<T, FeedbackItem>) {
            return {{"k", "feedback"}, {"t", r.t}, {"forces", r.f}, {"vibration", r.vib}};
          } else {
            return {{"k", "event"}, {"t", r.t}, {"what", r.what}, {"detail", r.detail}};
          }
        },
        item);
  }

  void drain() {
    LogItem item;
    while (ring.pop(item)) {
      if (auto* t = std::get_if<TickItem>(&item)) {
        const Eigen::Map<const Eigen::VectorXd> a(t->a.data(), t->na);
        if (clearance_a.size() != t->na || (a - clearance_a).cwiseAbs().maxCoeff() > 0.0) {
          clearance_a = a;
          clearance_cc->set_configuration(a);
          clearance_last = clearance_cc->query(0.0).min_distance_m;
        }
        t->clearance_m = clearance_last;
        clearance_min = std::min(clearance_min, clearance_last);
      }
      writer.append(to_json(item));
    }
    std::vector<json> side;
    {
      std::lock_guard<std::mutex> lock(side_mutex);
      side.swap(side_records);
    }
    for (const json& j : side) writer.append(j);
  }

  void logger_loop() {
    // A failing write (a full disk, say) is recorded and the ring keeps being drained, so the tick never
    // waits on the log; the error ends up in the summary.
    auto guarded = [&](auto&& f) {
      try {
        f();
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(side_mutex);
        if (log_error.empty()) log_error = e.what();
        ++log_failures;
      }
    };
    while (logging.load()) {
      guarded([&] { drain(); });
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    guarded([&] { drain(); });
    guarded([&] { writer.flush(); });
  }

  void hold_loop() {
    HoldOptions o;
    o.phase_s = 0.5;
    o.turn_s = 0.1;
    o.load_test = false;
    while (workers_running.load()) {
      const int job = hold_job.exchange(-1);
      if (job < 0 || job >= static_cast<int>(task_cases.size())) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
        continue;
      }
      try {
        const HoldReport r = evaluate_hold(robot, task_cases[static_cast<size_t>(job)], o);
        ++holds_checked;
        holds_held += r.held;
        log_side({{"k", "hold_check"}, {"t", t_now.load()}, {"object", task[static_cast<size_t>(job)].object.name + " #" + std::to_string(job)},
                  {"grasp", task[static_cast<size_t>(job)].grasp}, {"held", r.held}, {"slip_m", r.slip_m}, {"rotation_rad", r.rotation_rad},
                  {"reason", r.reason}});
      } catch (const std::exception& e) {
        log_side({{"k", "event"}, {"t", t_now.load()}, {"what", "hold_check_error"}, {"detail", e.what()}});
      }
    }
  }

  // Places each gesture's object in the simulated hand shortly before the operator closes on it and
  // removes it once the hand has opened again (static objects: the fingers close on them).
  void scenario_loop(Clock::time_point t0) {
    // Shared with the tasks posted to the simulation thread, which may run after this loop returns.
    auto ids = std::make_shared<std::vector<int>>(labels.size(), -1);
    size_t next_add = 0, next_remove = 0;
    while (workers_running.load() && next_remove < labels.size()) {
      const double t = std::chrono::duration<double>(Clock::now() - t0).count();
      if (next_add < labels.size() && t >= labels[next_add].t_close - 0.4) {
        const size_t i = next_add++;
        SimObject o = task_cases[i].object;
        o.mass_kg = 0.0;
        const Pose X = task_cases[i].X_HO;
        sim->post([ids, i, o, X](SimWorld& w) { (*ids)[i] = w.add_object(o, X); });
      }
      if (next_remove < next_add && t >= labels[next_remove].t_opened + 0.3) {
        const size_t i = next_remove++;
        sim->post([ids, i](SimWorld& w) {
          if ((*ids)[i] >= 0) w.remove_object((*ids)[i]);
        });
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
};

TeleopService::TeleopService(const ServiceConfig& config, const std::filesystem::path& session_path)
    : impl_(std::make_unique<Impl>()), session_path_(session_path) {
  config.validate();
  // An existing log is never overwritten (checked before anything slow is built).
  if (std::filesystem::exists(session_path))
    throw ConfigError(session_path.string() + ": a session log already exists there (nothing is overwritten: choose another --session)");
  if (config.gripper.rfind("schunk_svh://", 0) == 0) {
    const std::string dev = config.gripper.substr(std::string("schunk_svh://").size());
    if (dev.empty() || dev[0] != '/') throw ConfigError(config.where + ": gripper: expected schunk_svh:///dev/DEVICE, got '" + config.gripper + "'");
  }
  Impl& I = *impl_;
  I.config = config;
  I.robot = load_robot(config.hand, std::nullopt);
  I.human = load_hand(bundled_robots_dir() / "human_hand" / "actuation.yaml");
  I.master = load_hand(bundled_robots_dir() / "haptic_3f" / "actuation.yaml");
  const HandModel& m = I.robot;
  if (m.num_actuators() > kMaxActuators) throw ConfigError(config.where + ": hand: at most 16 actuators are supported");

  // Collision checking and planning: the tick's checker (supervisor) and the planning thread's own.
  I.acm = compute_allowed_collisions(m);
  I.clearance_cc = std::make_unique<CollisionChecker>(m, I.acm);
  PlanOptions po;
  po.margin_m = config.margin_m;
  I.planner = std::make_unique<TransitionPlanner>(m, I.acm, po);
  I.roadmap = std::make_unique<ModeRoadmap>(*I.planner);
  I.async = std::make_unique<AsyncTransitionPlanner>(
      m, I.acm, po, RoadmapOptions{}, [this](std::uint64_t, int to, const Eigen::VectorXd& from, const Eigen::VectorXd& goal, const PlanResult& r) {
        Impl& J = *impl_;
        json wp = json::array();
        for (const auto& w : r.trajectory.waypoints) wp.push_back(std::vector<double>(w.data(), w.data() + w.size()));
        const int from_mode = J.hand_mode_now.load();
        auto name = [&](int k) { return k >= 0 && k < static_cast<int>(J.robot.modes.size()) ? J.robot.modes[static_cast<size_t>(k)].name : std::string("none"); };
        J.log_side({{"k", "plan"}, {"t", J.t_now.load()}, {"from_mode", name(from_mode)}, {"to_mode", name(to)},
                    {"from", std::vector<double>(from.data(), from.data() + from.size())},
                    {"goal", std::vector<double>(goal.data(), goal.data() + goal.size())}, {"status", r.status == PlanResult::Status::kSolved ? "solved" : "refused"},
                    {"reason", r.reason}, {"waypoints", wp}, {"times_s", r.trajectory.times_s},
                    {"min_clearance_m", r.trajectory.min_clearance_m}, {"planning_s", r.planning_time_s}});
      });
  SupervisorOptions so;
  so.margin_m = config.margin_m;
  so.slide_bisections = 2;  // at 1 kHz a step is a fraction of a count: a coarse slide costs little motion and bounds the tick
  I.supervisor = std::make_unique<TransitionSupervisor>(*I.roadmap, *I.planner, so);
  I.supervisor->use_async_planner(I.async.get());

  // Intent and mapping.
  I.intent = std::make_unique<IntentDetector>();
  MapperOptions mo;
  mo.ik.max_iterations = config.ik_iterations;
  I.mapper = make_mapper(config.mapper, m, mo);

  // Feedback.
  I.estimator = std::make_unique<TactileEstimator>(m);
  if (config.feedback) I.feedback = std::make_unique<MasterFeedback>(m, I.master);
  for (const Fingertip& tip : I.master.fingertips)
    I.operator_finger_of_master.push_back(tip.name == "thumb" ? kThumb : tip.name == "index" ? kIndex : tip.name == "middle" ? kMiddle : -1);

  // The gripper.
  if (config.gripper == "sim" || config.gripper.rfind("sim://", 0) == 0) {
    SimDriverOptions sdo;
    sdo.real_time_factor = config.sim_real_time_factor;
    auto d = std::make_unique<SimHandDriver>(m, SimOptions{}, sdo);
    I.sim = d.get();
    I.driver = std::move(d);
  } else if (config.gripper.rfind("robotiq_3f_", 0) == 0) {
    if (m.num_actuators() != 4) throw ConfigError(config.where + ": gripper '" + config.gripper + "' is a Robotiq 3F: set hand: robotiq_3f");
    auto d = std::make_unique<RobotiqDriver>(m, parse_robotiq_uri(config.gripper));
    I.robotiq = d.get();
    I.driver = std::move(d);
  } else {
    if (m.num_actuators() != 9) throw ConfigError(config.where + ": gripper '" + config.gripper + "' is a Schunk SVH: set hand: schunk_svh");
    SvhDriverOptions o;
    o.device = config.gripper.substr(std::string("schunk_svh://").size());
    auto d = std::make_unique<SvhDriver>(m, o);
    I.svh = d.get();
    I.driver = std::move(d);
  }

  // The operator.
  if (config.operator_device == "simulated") {
    const OperatorProfile profile = OperatorProfile::draw(config.operator_seed);
    // The scripted task: the modes in turn, enough gestures to fill the run.
    const ControlMode cycle[4] = {ControlMode::kBasic, ControlMode::kPinch, ControlMode::kScissor, ControlMode::kRing};
    std::vector<ControlMode> script;
    for (int n = config.gestures; n <= 1000; n += 2) {
      script.clear();
      for (int i = 0; i < n; ++i) script.push_back(cycle[i % 4]);
      SimulatedOperator probe(I.human, profile, script);
      if (config.duration_s <= 0.0 || probe.duration() >= config.duration_s + 1.0 || n >= 1000) break;
    }
    auto d = std::make_unique<SimulatedOperatorDevice>(I.human, profile, script);
    I.simulated = d.get();
    I.timeline = &d->timeline();
    I.labels = d->labels();
    I.device = std::move(d);
  } else if (config.operator_device == "csv") {
    auto d = std::make_unique<CsvReplayDevice>(config.operator_csv);
    I.timeline = &d->timeline();
    I.device = std::move(d);
  } else {
    UdpLinkOptions uo;
    uo.bind_address = config.udp_bind;
    uo.bind_port = static_cast<std::uint16_t>(config.udp_port);
    uo.peer_address = config.udp_peer;
    uo.peer_port = static_cast<std::uint16_t>(config.udp_peer_port);
    uo.allow_remote = config.udp_allow_remote;
    uo.key = LinkKey::from_file(config.udp_key_file);
    I.device = std::make_unique<UdpOperatorLink>(uo);
  }
  // The task's objects and their hold cases (simulated operator + simulated gripper).
  for (const GestureLabel& l : I.labels) {
    I.task.push_back(task_object(l.mode));
    try {
      I.task_cases.push_back(make_hold_case(m, I.task.back().grasp, I.task.back().object));
    } catch (const std::exception&) {
      // The hand lacks the grasp's mode: fall back to the wrap.
      I.task.back() = task_object(ControlMode::kBasic);
      I.task_cases.push_back(make_hold_case(m, I.task.back().grasp, I.task.back().object));
    }
  }
  I.detected.reserve(4096);

  // The session log: the header first.
  I.writer.open(session_path);
  json objects = json::array();
  if (I.sim && config.task_objects)
    for (size_t i = 0; i < I.task.size(); ++i) objects.push_back(object_json(I.task[i].object.name + " #" + std::to_string(i), I.task[i].object, I.task_cases[i].X_HO));
  json header = {{"k", "header"}, {"format", "telegrasp-session/1"}, {"rate_hz", config.rate_hz}, {"margin_m", config.margin_m},
                 {"operator", config.operator_device}, {"gripper", config.gripper}, {"objects", objects}, {"started_utc", utc_now()},
                 {"config", config.where}};
  if (config.hand.find('/') == std::string::npos && config.hand.find(".yaml") == std::string::npos) header["hand"] = config.hand;
  else header["actuation"] = std::filesystem::absolute(config.hand).string();
  I.writer.append(header);
}

TeleopService::~TeleopService() {
  Impl& I = *impl_;
  if (I.supervisor) I.supervisor->use_async_planner(nullptr);
  I.async.reset();  // first: the planning thread's hook writes into members destroyed before it
  I.workers_running = false;
  if (I.hold_worker.joinable()) I.hold_worker.join();
  if (I.scenario.joinable()) I.scenario.join();
  I.logging = false;
  if (I.logger.joinable()) I.logger.join();
}

json TeleopService::run(const std::function<void(const ServiceProgress&)>& progress, double progress_period_s) {
  Impl& I = *impl_;
  const ServiceConfig& c = I.config;
  const HandModel& m = I.robot;
  const int na = m.num_actuators();

  // Bring the hand up and start the supervisor where the hand is.
  I.driver->start();
  if (I.robotiq) I.robotiq->activate();
  if (I.svh) I.svh->home();
  HandDriverState ds;
  const auto deadline = Clock::now() + std::chrono::seconds(5);
  while (!I.driver->read_state(ds) && Clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  if (ds.seq == 0) throw DriverError(I.driver->name() + ": no state from the gripper within 5 s");
  int hand_mode = I.mapper->hand_mode(ControlMode::kBasic);
  Eigen::VectorXd start = ds.actuators.size() == na ? ds.actuators : m.home_actuators();
  for (int i = 0; i < na; ++i) start[i] = std::clamp(start[i], m.actuators[static_cast<size_t>(i)].min, m.actuators[static_cast<size_t>(i)].max);
  if (!I.supervisor->reset(start, hand_mode, 0.0))
    throw DriverError(I.driver->name() + ": the hand's measured configuration is not collision-free with the margin; move it clear first");
  Eigen::VectorXd target = start;

  I.logging = true;
  I.logger = std::thread([&I] { I.logger_loop(); });
  I.workers_running = true;
  if (c.hold_validation && I.sim && c.task_objects) I.hold_worker = std::thread([&I] { I.hold_loop(); });

  // The tick thread.
  std::atomic<bool> tick_done{false};
  const auto t0 = Clock::now();
  I.device->start();
  if (I.sim && c.task_objects && !I.labels.empty()) I.scenario = std::thread([&I, t0] { I.scenario_loop(t0); });
  std::thread tick([&] {
    if (c.realtime_priority) {
      sched_param sp{};
      sp.sched_priority = 80;
      if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) != 0)
        I.log_side({{"k", "event"}, {"t", 0.0}, {"what", "realtime_priority"}, {"detail", "SCHED_FIFO not permitted: running at normal priority"}});
    }
    const long period_ns = static_cast<long>(std::llround(1e9 / c.rate_hz));
    const double period_us = period_ns / 1e3;
    timespec next{};
    clock_gettime(CLOCK_MONOTONIC, &next);
    const timespec start_ts = next;
    auto to_s = [&](const timespec& ts) { return static_cast<double>(ts.tv_sec - start_ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec - start_ts.tv_nsec); };
    OperatorSample sample;
    std::uint64_t seq = 0;
    double last_sample_t = 0.0;
    bool have_sample = false, frozen = false, halted = false;
    std::uint64_t tactile_seq = 0;
    int last_mode = hand_mode;
    double last_work_us = 0.0;
    long tick_index = 0;
    OperatorFeedback fb;
    Eigen::VectorXd measured = Eigen::VectorXd::Zero(na);
    int held_index = -1, pending_hold = -1;
    try {
    SampleFault last_fault = SampleFault::kNone;
    std::uint64_t last_ds_seq = 0;
    double last_ds_t = 0.0;
    bool driver_bad_logged = false;
    const double driver_stale_s = std::max(0.1, 5.0 / I.driver->rate_hz());
    while (!g_stop.load(std::memory_order_relaxed)) {
      next.tv_nsec += period_ns;
      while (next.tv_nsec >= 1000000000L) next.tv_nsec -= 1000000000L, ++next.tv_sec;
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
      timespec wake{};
      clock_gettime(CLOCK_MONOTONIC, &wake);
      const double late_us = 1e6 * (to_s(wake) - to_s(next));
      I.lateness.add(std::max(0.0, late_us));
      const double t = to_s(next);  // the tick's nominal time
      I.t_now.store(t, std::memory_order_relaxed);
      int state = 0;

      // Operator → intent → mapping.
      if (I.device->poll(sample)) {
        SampleItem si;
        si.seq = ++seq;
        si.s = sample;
        I.ring.push(si);
        const IntentState& st = I.intent->update(sample);
        if (st.fault != last_fault) {
          if (st.fault != SampleFault::kNone) I.ring.push(EventItem{t, "sample_fault", to_string(st.fault)});
          last_fault = st.fault;
        }
        if (st.fault == SampleFault::kNone) {
          // Only accepted samples keep the stale-input watchdog quiet.
          have_sample = true;
          last_sample_t = t;
          I.mapper->map(sample, st, target);
          if (st.event.kind != IntentEvent::Kind::kNone) {
            const bool start_event = st.event.kind == IntentEvent::Kind::kGraspStart;
            I.ring.push(IntentItem{t, start_event, st.event.mode});
            if (start_event) {
              ++I.grasps;
              if (I.detected.size() < I.detected.capacity()) I.detected.emplace_back(t, st.event.mode);
              // Zero the tactile cells immediately before the grasp (the fingers are still off the object).
              if (ds.tactile_raw.size() == m.fingertips.size()) I.estimator->zero(ds.tactile_raw);
              // Validate the hold of the task object the operator is closing on.
              for (size_t i = 0; i < I.labels.size() && I.sim && c.task_objects; ++i)
                if (t >= I.labels[i].t_close - 0.5 && t <= I.labels[i].t_opened) {
                  I.hold_job.store(static_cast<int>(i));
                  pending_hold = static_cast<int>(i);  // held once a pad presses on it (below)
                  break;
                }
            } else {
              pending_hold = -1;
              if (held_index >= 0) {
                HoldItem h;
                h.t = t;
                h.index = held_index;
                h.active = false;
                I.ring.push(h);
                held_index = -1;
                I.supervisor->set_holding(false);
              }
            }
          }
          hand_mode = I.mapper->hand_mode(st.grasp_mode);
        }
      }

      timespec mark{};
      clock_gettime(CLOCK_MONOTONIC, &mark);
      I.work_input.add(1e6 * (to_s(mark) - to_s(wake)));
      // Stale input → frozen → halted; the e-stop halts for good.
      const double age = have_sample ? t - last_sample_t : t;
      if (g_estop.load(std::memory_order_relaxed)) {
        if (!I.estopped.exchange(true)) I.ring.push(EventItem{t, "estop", "e-stop: the hand holds its last command for the rest of the run"});
        state = 4;
      } else if (age > c.stale_input_s + c.halt_after_s) {
        if (!halted) {
          halted = true;
          ++I.halts;
          I.intent->reset();
          I.ring.push(EventItem{t, "halt", "operator input stale: halted until it returns"});
        }
        state = 4;
      } else if (age > c.stale_input_s) {
        if (!frozen) {
          frozen = true;
          ++I.stale_events;
          I.ring.push(EventItem{t, "stale_input", "no operator sample: the hand freezes at the last safe command"});
        }
        state = 3;
      } else {
        if (frozen || halted) I.ring.push(EventItem{t, "input_resumed", "operator input resumed"});
        frozen = halted = false;
      }

      // The gripper's state: a device fault, a lost link or a state that stopped coming halts commanding.
      const bool got = I.driver->read_state(ds);
      if (got && ds.seq != last_ds_seq) last_ds_seq = ds.seq, last_ds_t = t;
      // Not ready (a blocking fault, a lost link, not activated or homed) or no new state: drivers latch
      // historic faults in ds.fault, which alone does not stop a healthy link.
      const bool driver_bad = (got && !ds.ready) || t - last_ds_t > driver_stale_s;
      if (driver_bad) {
        if (!driver_bad_logged) {
          driver_bad_logged = true;
          ++I.driver_faults_seen;
          I.ring.push(EventItem{t, "driver_fault", "the gripper reports a fault, is not ready or its state stopped: commanding halted"});
        }
        state = 4;
      } else if (driver_bad_logged) {
        driver_bad_logged = false;
        I.ring.push(EventItem{t, "driver_ok", "the gripper's state is good again"});
      }

      // Supervisor → driver.
      if (state != 0) I.supervisor->hold_time(t);  // frozen or halted: the next step is one period's worth
      if (state == 0) {
        const SupervisorOutput& out = I.supervisor->tick(t, target, hand_mode);
        if (out.planned) ++I.plan_requests;
        if (out.plan_refused) ++I.plans_refused;
        state = out.awaiting_plan ? 5 : out.state == SupervisorState::kTransition ? 1 : out.state == SupervisorState::kBlending ? 2 : 0;
        if (out.mode != last_mode) {
          ++I.mode_switches;
          last_mode = out.mode;
        }
        I.driver->command(I.supervisor->command());
      }
      timespec mark2{};
      clock_gettime(CLOCK_MONOTONIC, &mark2);
      I.work_supervisor.add(1e6 * (to_s(mark2) - to_s(mark)));
      I.hand_mode_now.store(last_mode, std::memory_order_relaxed);
      I.state_now.store(state, std::memory_order_relaxed);

      // Driver state → tactile → feedback → the operator's device.
      if (got && ds.actuators.size() == na) measured = ds.actuators;
      if (I.feedback && got) {
        if (ds.tactile_seq != tactile_seq && ds.tactile_raw.size() == m.fingertips.size()) {
          tactile_seq = ds.tactile_seq;
          I.estimator->update(ds.tactile_t_s, ds.tactile_seq, ds.tactile_raw);
        }
        I.estimator->tick(ds.t_s);
        // The task object counts as held from the first firm pad contact (> 1 N) of the grasp.
        if (pending_hold >= 0) {
          int pressing = 0;
          for (const FingertipContact& fc : I.estimator->contacts()) pressing += fc.contact && fc.normal_force_n > 1.0;
          if (pressing >= 1) {
            HoldItem h;
            h.t = t;
            h.index = held_index = pending_hold;
            h.active = true;
            h.na = na;
            for (int k = 0; k < na; ++k) h.a[static_cast<size_t>(k)] = I.supervisor->command()[k];
            I.ring.push(h);
            pending_hold = -1;
            I.supervisor->set_holding(true);  // no mode change while the object is held
          }
        }
        I.feedback->update(measured, I.estimator->contacts(), 1.0 / c.rate_hz);
        if (tick_index % 10 == 0) {  // 100 Hz to the operator
          FeedbackItem fi;
          fi.t = t;
          fb = OperatorFeedback{};
          fb.t_s = t;
          const auto& F = I.feedback->forces_M();
          for (size_t mf = 0; mf < I.operator_finger_of_master.size() && mf < F.size(); ++mf) {
            const int f = I.operator_finger_of_master[mf];
            if (f < 0) continue;
            fb.set_force(f, F[mf]);
            const int level = vibration_level(F[mf].norm(), I.vibration_thresholds_n);
            fb.set_vibration(f, level);
            for (int k = 0; k < 3; ++k) fi.f[static_cast<size_t>(f)][static_cast<size_t>(k)] = F[mf][k];
            fi.vib[static_cast<size_t>(f)] = level;
          }
          I.device->send_feedback(fb);
          I.ring.push(fi);
        }
      }

      timespec mark3{};
      clock_gettime(CLOCK_MONOTONIC, &mark3);
      I.work_feedback.add(1e6 * (to_s(mark3) - to_s(mark2)));
      // The tick's record.
      TickItem ti;
      ti.t = t;
      ti.na = na;
      const Eigen::VectorXd& cmd = I.supervisor->command();
      for (int i = 0; i < na; ++i) ti.a[static_cast<size_t>(i)] = cmd[i], ti.target[static_cast<size_t>(i)] = target[i];
      ti.nm = got ? static_cast<int>(std::min<Eigen::Index>(measured.size(), kMaxActuators)) : 0;
      for (int i = 0; i < ti.nm; ++i) ti.measured[static_cast<size_t>(i)] = measured[i];
      ti.mode = last_mode;
      ti.state = state;
      // clearance_m: the exact distance, filled in by the logger's own checker (the supervisor's
      // per-tick figure is a lower bound, mostly 0).
      const IntentState& st = I.intent->state();
      ti.grasping = st.grasping;
      ti.area_hat = st.area_hat;
      ti.area_rate = st.area_rate;
      ti.d_hat = st.d_hat;
      ti.work_us = last_work_us;
      I.ring.push(ti);

      timespec done{};
      clock_gettime(CLOCK_MONOTONIC, &done);
      last_work_us = 1e6 * (to_s(done) - to_s(wake));
      I.work.add(last_work_us);
      if (last_work_us > period_us) {
        ++I.overruns;
        I.ring.push(EventItem{t, "overrun", "a tick's work exceeded its period"});
      }
      ++tick_index;
      if (tick_index % 1000 == 0) I.tick_p99.store(I.work.quantile(0.99), std::memory_order_relaxed);
      // Falling far behind (the machine stalled): resynchronise instead of bursting.
      if (to_s(done) - to_s(next) > 0.05) next = done;
      if (c.duration_s > 0 && t >= c.duration_s) break;
      if (c.duration_s <= 0 && I.timeline && I.timeline->finished() && age > 0.5) break;
    }
    } catch (...) {
      // Nothing on the tick throws by contract; should something, stop commanding and end the run.
      I.tick_failed = true;
    }
    tick_done = true;
  });

  // Progress from this thread.
  auto last_progress = Clock::now();
  while (!tick_done.load()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (progress && Clock::now() - last_progress >= std::chrono::duration<double>(progress_period_s)) {
      last_progress = Clock::now();
      ServiceProgress p;
      p.t_s = I.t_now.load();
      p.grasps = I.grasps.load();
      int scripted = 0;
      for (const auto& l : I.labels) scripted += l.t_close <= p.t_s;
      p.scripted_grasps = scripted;
      const int hm = I.hand_mode_now.load();
      p.mode = hm >= 0 ? m.modes[static_cast<size_t>(hm)].name : "none";
      p.transitions = I.plan_requests.load();
      p.tick_p99_us = I.tick_p99.load();
      p.overruns = I.overruns.load();
      p.state = state_name(I.state_now.load());
      try {
        progress(p);
      } catch (...) {
      }
    }
  }
  tick.join();
  if (g_stop.load()) I.end_reason = "stop requested (signal)";
  if (I.tick_failed) I.end_reason = "internal error on the control tick (commanding stopped)";
  // The planning thread goes first: its hook writes into the log's side queue.
  const std::uint64_t plans = I.async->plans();
  I.supervisor->use_async_planner(nullptr);
  I.async.reset();
  I.device->stop();
  // Let a pending hold check finish, then stop the workers and the driver (the hand keeps its command).
  I.workers_running = false;
  if (I.hold_worker.joinable()) I.hold_worker.join();
  if (I.scenario.joinable()) I.scenario.join();
  const std::vector<std::string> driver_faults = I.driver->faults();
  I.driver->stop();

  // The summary: detections against the script (a detected start within the gesture's closing, in
  // the scripted mode), transitions, holds, clearance, tick timing.
  int matched = 0, wrong_mode = 0;
  std::vector<bool> used(I.detected.size(), false);
  const double t_end = I.t_now.load();
  int scripted = 0;
  for (const GestureLabel& l : I.labels) {
    if (l.t_closed > t_end) continue;
    ++scripted;
    for (size_t k = 0; k < I.detected.size(); ++k) {
      if (used[k] || I.detected[k].first < l.t_close - 0.3 || I.detected[k].first > l.t_open) continue;
      used[k] = true;
      if (I.detected[k].second == l.mode) ++matched;
      else ++wrong_mode;
      break;
    }
  }
  json summary = {
      {"k", "summary"},
      {"hand", m.name},
      {"gripper", c.gripper},
      {"operator", c.operator_device},
      {"duration_s", t_end},
      {"end", I.end_reason},
      {"grasps", {{"scripted", scripted}, {"detected", I.grasps.load()}, {"matched", matched}, {"wrong_mode", wrong_mode}}},
      {"mode_switches", I.mode_switches.load()},
      {"transitions", {{"requested", I.plan_requests.load()}, {"planned", plans}, {"refused", I.plans_refused.load()}}},
      {"holds", {{"validated", I.holds_checked.load()}, {"held", I.holds_held.load()}}},
      {"min_clearance_m", -1.0},
      {"tick", {{"rate_hz", c.rate_hz}, {"ticks", I.work.count()}, {"work_p50_us", I.work.quantile(0.5)}, {"work_p99_us", I.work.quantile(0.99)},
                {"work_max_us", I.work.max()}, {"overruns", I.overruns.load()}, {"wake_late_p50_us", I.lateness.quantile(0.5)},
                {"wake_late_p99_us", I.lateness.quantile(0.99)}, {"wake_late_max_us", I.lateness.max()},
                {"parts_p99_us", {{"input_intent_mapping", I.work_input.quantile(0.99)}, {"supervisor", I.work_supervisor.quantile(0.99)},
                                  {"feedback", I.work_feedback.quantile(0.99)}}},
                {"parts_max_us", {{"input_intent_mapping", I.work_input.max()}, {"supervisor", I.work_supervisor.max()},
                                  {"feedback", I.work_feedback.max()}}}}},
      {"safety", {{"stale_input_events", I.stale_events.load()}, {"halts", I.halts.load()}, {"estop", I.estopped.load()}}},
      {"driver_faults", driver_faults},
      {"driver_fault_events", I.driver_faults_seen.load()},
      {"operator_faults", I.device->faults()},
      {"log_records_dropped", I.ring.dropped()},
      {"session", session_path_.string()}};
  I.logging = false;
  if (I.logger.joinable()) I.logger.join();
  summary["min_clearance_m"] = std::isfinite(I.clearance_min) ? I.clearance_min : -1.0;
  summary["log_records"] = I.writer.records_written() + 1;
  if (!I.log_error.empty()) summary["log_error"] = I.log_error + " (" + std::to_string(I.log_failures) + " failed writes)";
  I.writer.append(summary);
  I.writer.close();
  SessionLogWriter::write_summary(std::filesystem::path(session_path_.string() + ".summary.json"), summary);
  return summary;
}

}  // namespace telegrasp
