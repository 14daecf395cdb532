#include "telegrasp/runtime/service.hpp"

#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <thread>
#include <vector>

#include "session_recorder.hpp"
#include "telegrasp/intent/intent_evaluation.hpp"
#include "telegrasp/model/loader.hpp"
#include "telegrasp/operator/operator_device.hpp"
#include "telegrasp/operator/simulated_operator.hpp"
#include "telegrasp/operator/udp_link.hpp"
#include "telegrasp/pipeline/teleop_pipeline.hpp"
#include "telegrasp/planning/async_planner.hpp"
#include "telegrasp/runtime/driver_factory.hpp"
#include "telegrasp/sim/sim_driver.hpp"
#include "telegrasp/sim/simulated_task.hpp"
#include "telegrasp/util/histogram.hpp"

namespace telegrasp {
namespace {

using json = nlohmann::json;
using Clock = std::chrono::steady_clock;
using namespace runtime_detail;

RecordPose record_pose(const Pose& X) {
  RecordPose out;
  out.p = {X.p.x(), X.p.y(), X.p.z()};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out.R[static_cast<size_t>(3 * r + c)] = X.R(r, c);
  return out;
}

// The header's description of a task object: its shape when it is one primitive (none when compound).
SessionObject session_object(const TaskObject& o) {
  SessionObject j;
  j.name = o.name;
  j.mass = o.object.mass_kg;
  j.X_BO = record_pose(o.X_HO);
  if (o.object.pieces.size() == 1) {
    const CollisionShape& s = o.object.pieces[0];
    switch (s.kind) {
      case CollisionShape::Kind::kSphere: j.shape = record_value::kShapeSphere, j.radius = s.radius; break;
      case CollisionShape::Kind::kCylinder: j.shape = record_value::kShapeCylinder, j.radius = s.radius, j.length = s.length; break;
      case CollisionShape::Kind::kBox: j.shape = record_value::kShapeBox, j.size = {s.box_size.x(), s.box_size.y(), s.box_size.z()}; break;
      default: j.shape = record_value::kShapeMesh; break;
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

// The operator device for the configuration; a simulated operator also yields the scripted labels.
std::unique_ptr<OperatorDevice> make_operator_device(const ServiceConfig& config, const HandModel& human, std::vector<GestureLabel>& labels,
                                                     SampleTimeline*& timeline) {
  if (config.operator_device == "simulated") {
    const OperatorProfile profile = OperatorProfile::draw(config.operator_seed);
    // The scripted task: the modes in turn, enough gestures to fill the run.
    const ControlMode cycle[4] = {ControlMode::kBasic, ControlMode::kPinch, ControlMode::kScissor, ControlMode::kRing};
    std::vector<ControlMode> script;
    for (int n = config.gestures; n <= 1000; n += 2) {
      script.clear();
      for (int i = 0; i < n; ++i) script.push_back(cycle[i % 4]);
      SimulatedOperator probe(human, profile, script);
      if (config.duration_s <= 0.0 || probe.duration() >= config.duration_s + 1.0 || n >= 1000) break;
    }
    auto d = std::make_unique<SimulatedOperatorDevice>(human, profile, script);
    timeline = &d->timeline();
    labels = d->labels();
    return d;
  }
  if (config.operator_device == "csv") {
    auto d = std::make_unique<CsvReplayDevice>(config.operator_csv);
    timeline = &d->timeline();
    return d;
  }
  UdpLinkOptions uo;
  uo.bind_address = config.udp_bind;
  uo.bind_port = static_cast<std::uint16_t>(config.udp_port);
  uo.peer_address = config.udp_peer;
  uo.peer_port = static_cast<std::uint16_t>(config.udp_peer_port);
  uo.allow_remote = config.udp_allow_remote;
  uo.key = LinkKey::from_file(config.udp_key_file);
  return std::make_unique<UdpOperatorLink>(uo);
}

}  // namespace

// Statistics written by the tick thread (read after it ends, or as relaxed snapshots).
struct TickStats {
  Histogram work, lateness, work_input, work_supervisor, work_feedback;
  std::atomic<long> overruns{0};
  std::atomic<int> grasps{0}, mode_switches{0}, plan_requests{0}, plans_refused{0}, stale_events{0}, halts{0}, driver_faults_seen{0};
  std::atomic<double> t_now{0.0}, tick_p99{0.0};
  std::atomic<int> hand_mode_now{-1};
  std::atomic<int> state_now{0};
  std::atomic<bool> estopped{false}, failed{false};
  std::vector<IntentEvent> detected;  // grasp starts (reserved up front)
};

// Members in dependency order, so that destruction (reverse order) is safe by itself: the recorder
// outlives everything that writes into it (the planning thread's hook, the task's hold checks), the
// driver outlives the simulated task that places objects in it.
struct TeleopService::Impl {
  ServiceConfig config;
  std::shared_ptr<const HandModel> robot;
  AllowedCollisions acm;
  SessionLogWriter log;  // the session log, reserved first; handed to the recorder
  std::unique_ptr<SessionRecorder> recorder;
  std::unique_ptr<HandDriver> driver;
  std::unique_ptr<OperatorDevice> device;
  SampleTimeline* timeline = nullptr;  // simulated or CSV operator: its end
  std::vector<GestureLabel> labels;
  std::unique_ptr<TeleopPipeline> pipeline;
  std::unique_ptr<AsyncTransitionPlanner> async;
  std::unique_ptr<SimulatedTask> task;  // the simulated task (simulated operator + simulated gripper)
  SimHandDriver* task_hand = nullptr;   // the simulated gripper the task places its objects in
  HandDriverState hand_state;           // the tick's copy of the hand's state (sized at bring-up)
  TickStats stats;
  std::string end_reason = "duration reached";
  bool finished = false;  // the summary is written (finish() ran)

  void tick_loop(RunControl& control, Clock::time_point t0);
};

TeleopService::TeleopService(const ServiceConfig& config, const std::filesystem::path& session_path, RunControl* control)
    : impl_(std::make_unique<Impl>()), session_path_(session_path), control_(control ? control : &own_control_) {
  config.validate();
  // An existing log or summary is never overwritten: the log is created exclusively (O_EXCL) before
  // anything is built or started; a set-up that fails removes it again.
  impl_->log.open(session_path);
  GripperUri uri;
  try {
    uri = parse_gripper_uri(config.gripper);
  } catch (const GripperUriError& e) {
    throw ConfigError(config.place("gripper") + ": " + e.what());
  }
  // A stop requested during start-up (a signal) skips the set-up steps still to come that a stopped run
  // does not need (planners, the operator's device, the task); the hand, its driver and the session log
  // are always made, so that the log exists and run() closes it with the summary.
  const auto stopping = [this] { return control_->stop.load(); };
  Impl& I = *impl_;
  I.config = config;
  I.robot = std::make_shared<const HandModel>(load_robot(config.hand, std::nullopt));
  const HandModel& m = *I.robot;
  if (m.num_actuators() > kMaxActuators)
    throw ConfigError(config.place("hand") + ": '" + m.name + "' has " + std::to_string(m.num_actuators()) +
                      " actuators (expected at most 16)");

  // The gripper's driver.
  DriverFactoryOptions dfo;
  dfo.sim_real_time_factor = config.sim_real_time_factor;
  try {
    I.driver = make_hand_driver(uri, I.robot, dfo);
  } catch (const GripperUriError& e) {
    throw ConfigError(config.place("gripper") + ": " + e.what());
  }
  I.acm = compute_allowed_collisions(m);
  if (!stopping()) {
    const HandModel human = load_hand(bundled_robots_dir() / "human_hand" / "actuation.yaml");
    // The pipeline (the tick's checker, planner and roadmap) and the planning thread's own.
    PipelineOptions po;
    po.mapper = config.mapper;
    po.mapping.ik.max_iterations = config.ik_iterations;
    po.supervisor.margin_m = config.margin_m;
    po.supervisor.slide_bisections = 2;  // at 1 kHz a step is a fraction of a count: a coarse slide costs little motion and bounds the tick
    if (config.feedback) po.master = std::make_shared<const HandModel>(load_hand(bundled_robots_dir() / "haptic_3f" / "actuation.yaml"));
    po.stale_input_s = config.stale_input_s;
    po.halt_after_s = config.halt_after_s;
    po.tick_period_s = 1.0 / config.rate_hz;
    po.feedback_period_s = 10.0 / config.rate_hz;                // every tenth tick (100 Hz at the default 1 kHz)
    po.hand_stale_s = std::max(0.1, 5.0 / I.driver->rate_hz());  // five of the device's periods, at least 100 ms
    I.pipeline = std::make_unique<TeleopPipeline>(I.robot, I.acm, po);
    if (!stopping()) {
      PlanOptions plan;
      plan.margin_m = config.margin_m;
      I.async = std::make_unique<AsyncTransitionPlanner>(
          I.robot, I.acm, plan, RoadmapOptions{},
          [this](std::uint64_t, int to, const Eigen::VectorXd& from, const Eigen::VectorXd& goal, const PlanResult& r) {
            Impl& J = *impl_;
            const int from_mode = J.stats.hand_mode_now.load();
            auto name = [&](int k) {
              return k >= 0 && k < static_cast<int>(J.robot->modes.size()) ? J.robot->modes[static_cast<size_t>(k)].name
                                                                           : std::string(record_value::kNoMode);
            };
            PlanRecord p;
            p.t = J.stats.t_now.load();
            p.from_mode = name(from_mode);
            p.to_mode = name(to);
            p.from.assign(from.data(), from.data() + from.size());
            p.goal.assign(goal.data(), goal.data() + goal.size());
            p.status = r.status == PlanResult::Status::kSolved ? record_value::kPlanSolved : record_value::kPlanRefused;
            p.reason = r.reason;
            for (const auto& w : r.trajectory.waypoints) p.waypoints.emplace_back(w.data(), w.data() + w.size());
            p.times_s = r.trajectory.times_s;
            p.min_clearance_m = r.trajectory.min_clearance_m;
            p.planning_s = r.planning_time_s;
            J.recorder->push_side(std::move(p));
          });
      I.pipeline->use_async_planner(I.async.get());
    }
    // The operator's device (a recording's or a key file's errors name their file, line and field).
    if (!stopping()) {
      try {
        I.device = make_operator_device(config, human, I.labels, I.timeline);
      } catch (const LinkError& e) {
        // The link's options were validated with the configuration: what is left is the key file.
        throw ConfigError(config.place("operator.udp.key_file") + ": " + e.what());
      }
    }
    // The simulated task: the simulated operator's scripted objects in the simulated gripper.
    I.task_hand = dynamic_cast<SimHandDriver*>(I.driver.get());
    if (!stopping() && I.task_hand && config.task_objects && !I.labels.empty()) {
      SimulatedTaskOptions to;
      to.hold_validation = config.hold_validation;
      I.task = std::make_unique<SimulatedTask>(I.robot, I.labels, to);
      I.pipeline->set_scenario(I.task.get());
    }
  }
  I.stats.detected.reserve(4096);

  // The session log: the header first.
  std::vector<std::string> names, grasps;
  HeaderRecord header;
  if (I.task)
    for (const TaskObject& o : I.task->objects())
      names.push_back(o.name), grasps.push_back(o.grasp), header.objects.push_back(session_object(o));
  I.recorder = std::make_unique<SessionRecorder>(I.robot, I.acm, names, grasps);
  header.rate_hz = config.rate_hz;
  header.margin_m = config.margin_m;
  header.operator_device = config.operator_device;
  header.gripper = config.gripper;
  header.started_utc = utc_now();
  header.config = config.where;
  if (config.hand.find('/') == std::string::npos && config.hand.find(".yaml") == std::string::npos) header.hand = config.hand;
  else header.actuation = std::filesystem::absolute(config.hand).string();
  I.recorder->open(std::move(I.log), header);
}

TeleopService::~TeleopService() {
  Impl& I = *impl_;
  // A log that exists is closed with the summary, even when run() was never called.
  if (I.recorder && !I.finished) {
    I.end_reason = "not run (the service was destroyed before run())";
    try {
      (void)finish();
    } catch (...) {}
  }
  if (I.pipeline) I.pipeline->use_async_planner(nullptr);
  I.async.reset();  // first: the planning thread's hook writes into the recorder
  if (I.task) I.task->stop();
  if (I.recorder) I.recorder->stop();
}

// The control tick: wait for the period, poll the operator, read the hand, one pipeline step, command
// the hand and the operator's device, push the records. Allocation-free; nothing on it throws by contract.
void TeleopService::Impl::tick_loop(RunControl& control, Clock::time_point) {
  const ServiceConfig& c = config;
  const HandModel& m = *robot;
  const int na = m.num_actuators();
  TickStats& S = stats;
  if (c.realtime_priority) {
    sched_param sp{};
    sp.sched_priority = 80;
    if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) != 0)
      recorder->push_side(EventRecord{0.0, "realtime_priority", "SCHED_FIFO not permitted: running at normal priority"});
  }
  const long period_ns = static_cast<long>(std::llround(1e9 / c.rate_hz));
  const double period_us = static_cast<double>(period_ns) / 1e3;
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  const timespec start_ts = next;
  auto to_s = [&](const timespec& ts) {
    return static_cast<double>(ts.tv_sec - start_ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec - start_ts.tv_nsec);
  };
  OperatorSample sample;
  HandDriverState& ds = hand_state;  // sized by the bring-up's read: copying into it allocates nothing
  std::uint64_t seq = 0;
  double last_work_us = 0.0;
  long tick_index = 0;
  while (!control.stop.load(std::memory_order_relaxed)) {
    next.tv_nsec += period_ns;
    while (next.tv_nsec >= 1000000000L) next.tv_nsec -= 1000000000L, ++next.tv_sec;
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
    timespec wake{};
    clock_gettime(CLOCK_MONOTONIC, &wake);
    S.lateness.add(std::max(0.0, 1e6 * (to_s(wake) - to_s(next))));
    const double t = to_s(next);  // the tick's nominal time
    S.t_now.store(t, std::memory_order_relaxed);

    // Inputs.
    const bool got_sample = device->poll(sample);
    if (got_sample) recorder->push(SampleItem{++seq, sample});
    const bool got_state = driver->read_state(ds);
    PipelineInput in;
    in.t = t;
    if (got_sample) in.samples = std::span<const OperatorSample>(&sample, 1);
    in.hand = got_state ? &ds : nullptr;
    in.estop = control.estop.load(std::memory_order_relaxed);
    // The pipeline, its stages timed as the summary's parts: input + intent + mapping; safety +
    // supervisor + the command; tactile + feedback + the operator's device + the records (below).
    pipeline->ingest(in);
    timespec mark{};
    clock_gettime(CLOCK_MONOTONIC, &mark);
    pipeline->control(in);
    const PipelineStep& st = pipeline->last_step();
    if (st.commanding) driver->command(pipeline->command());
    timespec mark2{};
    clock_gettime(CLOCK_MONOTONIC, &mark2);
    S.work_input.add(1e6 * (to_s(mark) - to_s(wake)));
    S.work_supervisor.add(1e6 * (to_s(mark2) - to_s(mark)));
    pipeline->feedback(in);

    // Outputs and records.
    for (int k = 0; k < st.num_intent_events; ++k) {
      const IntentEvent& e = st.intent_events[static_cast<size_t>(k)];
      const bool start = e.kind == IntentEvent::Kind::kGraspStart;
      recorder->push(IntentItem{t, start, e.mode});
      if (start) {
        ++S.grasps;
        if (S.detected.size() < S.detected.capacity()) S.detected.push_back(e);
      }
    }
    for (int k = 0; k < st.num_events; ++k) {
      const PipelineEvent& e = st.events[static_cast<size_t>(k)];
      recorder->push(EventItem{t, e.what, e.detail});
      switch (e.kind) {
        case PipelineEvent::Kind::kStaleInput: ++S.stale_events; break;
        case PipelineEvent::Kind::kHalt: ++S.halts; break;
        case PipelineEvent::Kind::kDriverFault: ++S.driver_faults_seen; break;
        case PipelineEvent::Kind::kEstop: S.estopped = true; break;
        default: break;
      }
    }
    if (st.hold_ended >= 0) {
      HoldItem h;
      h.t = t;
      h.index = st.hold_ended;
      recorder->push(h);
    }
    if (st.hold_started >= 0) {
      HoldItem h;
      h.t = t;
      h.index = st.hold_started;
      h.active = true;
      h.na = na;
      for (int k = 0; k < na; ++k) h.a[static_cast<size_t>(k)] = pipeline->command()[k];
      recorder->push(h);
    }
    S.plan_requests += st.planned;
    S.plans_refused += st.plan_refused;
    S.mode_switches += st.mode_switched;
    if (st.feedback_due) {
      device->send_feedback(st.feedback);
      FeedbackItem fi;
      fi.t = t;
      for (int f = 0; f < kNumOperatorFingers; ++f) {
        if (!st.feedback.has(f)) continue;
        for (int k = 0; k < 3; ++k) fi.f[static_cast<size_t>(f)][static_cast<size_t>(k)] = st.feedback.force_N[static_cast<size_t>(f)][k];
        fi.vib[static_cast<size_t>(f)] = st.feedback.vibration_level[static_cast<size_t>(f)];
      }
      recorder->push(fi);
    }
    S.hand_mode_now.store(st.hand_mode, std::memory_order_relaxed);
    S.state_now.store(static_cast<int>(st.state), std::memory_order_relaxed);
    timespec mark3{};
    clock_gettime(CLOCK_MONOTONIC, &mark3);
    S.work_feedback.add(1e6 * (to_s(mark3) - to_s(mark2)));

    // The tick's record (its clearance is filled in by the recorder's own checker).
    TickItem ti;
    ti.t = t;
    ti.index = static_cast<std::uint64_t>(tick_index);
    ti.na = na;
    const Eigen::VectorXd& cmd = pipeline->command();
    const Eigen::VectorXd& target = pipeline->target();
    for (int i = 0; i < na; ++i) ti.a[static_cast<size_t>(i)] = cmd[i], ti.target[static_cast<size_t>(i)] = target[i];
    const Eigen::VectorXd& measured = pipeline->measured();
    ti.nm = got_state ? static_cast<int>(std::min<Eigen::Index>(measured.size(), kMaxActuators)) : 0;
    for (int i = 0; i < ti.nm; ++i) ti.measured[static_cast<size_t>(i)] = measured[i];
    ti.mode = st.hand_mode;
    ti.state = st.state;
    const IntentState& is = pipeline->intent();
    ti.grasping = is.grasping;
    ti.area_hat = is.area_hat;
    ti.area_rate = is.area_rate;
    ti.d_hat = is.d_hat;
    ti.work_us = last_work_us;
    recorder->push(ti);

    timespec done{};
    clock_gettime(CLOCK_MONOTONIC, &done);
    last_work_us = 1e6 * (to_s(done) - to_s(wake));
    S.work.add(last_work_us);
    if (last_work_us > period_us) {
      ++S.overruns;
      recorder->push(EventItem{t, "overrun", "a tick's work exceeded its period"});
    }
    ++tick_index;
    if (tick_index % 1000 == 0) S.tick_p99.store(S.work.quantile(0.99), std::memory_order_relaxed);
    // Falling far behind (the machine stalled): resynchronise instead of bursting.
    if (to_s(done) - to_s(next) > 0.05) next = done;
    if (c.duration_s > 0 && t >= c.duration_s) break;
    if (c.duration_s <= 0 && timeline && timeline->finished() && pipeline->input_age_s() > 0.5) break;
  }
}

json TeleopService::run(const std::function<void(const ServiceProgress&)>& progress, double progress_period_s) {
  Impl& I = *impl_;
  const HandModel& m = *I.robot;
  RunControl& control = *control_;
  const auto stopping = [&] { return control.stop.load(); };
  // The log exists (the constructor wrote its header): from here every way out closes it with the
  // summary — the run's end, a stop or an e-stop at any moment of start-up, or a fault bringing it up.
  I.recorder->start();
  bool ran = false;
  try {
    // Bring the hand up and start the pipeline where the hand is; a stop skips what is left of this.
    // After an e-stop the hand is not brought up (activation and homing move it) and never commanded.
    const bool built = I.pipeline && I.async && I.device;
    if (built && !stopping()) I.driver->start();
    if (built && !stopping() && !control.estop.load()) I.driver->bring_up();
    HandDriverState& ds = I.hand_state;
    if (built && !stopping()) {
      const auto deadline = Clock::now() + std::chrono::seconds(5);
      while (!I.driver->read_state(ds) && Clock::now() < deadline && !stopping()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
      if (ds.seq == 0 && !stopping()) throw DriverError(I.driver->name() + ": no state from the gripper within 5 s");
    }
    if (built && !stopping()) {
      const Eigen::VectorXd start = ds.actuators.size() == m.num_actuators() ? ds.actuators : m.home_actuators();
      if (!I.pipeline->reset(start, 0.0))
        throw DriverError(I.driver->name() +
                          ": the hand's measured configuration is not collision-free with the margin; move it clear first");
    }
    if (built && !stopping()) {
      ran = true;
      const auto t0 = Clock::now();
      I.device->start();
      if (I.task)
        I.task->start(
            *I.task_hand, t0,
            [&I](const HoldCheck& r) {
              const TaskObject& o = I.task->objects()[static_cast<size_t>(r.object)];
              if (!r.error.empty()) I.recorder->push_side(EventRecord{I.stats.t_now.load(), "hold_check_error", r.error});
              else
                I.recorder->push_side(HoldCheckRecord{I.stats.t_now.load(), o.name, o.grasp, r.held, r.slip_m, r.rotation_rad, r.reason});
            },
            [&I] { return I.stats.t_now.load(); });

      // The tick thread.
      std::atomic<bool> tick_done{false};
      std::thread tick([&] {
        try {
          I.tick_loop(control, t0);
        } catch (...) {
          // Nothing on the tick throws by contract; should something, stop commanding and end the run.
          I.stats.failed = true;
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
          p.t_s = I.stats.t_now.load();
          p.grasps = I.stats.grasps.load();
          int scripted = 0;
          for (const auto& l : I.labels) scripted += l.t_close <= p.t_s;
          p.scripted_grasps = scripted;
          const int hm = I.stats.hand_mode_now.load();
          p.mode = hm >= 0 ? m.modes[static_cast<size_t>(hm)].name : "none";
          p.transitions = I.stats.plan_requests.load();
          p.tick_p99_us = I.stats.tick_p99.load();
          p.overruns = I.stats.overruns.load();
          p.state = to_string(static_cast<PipelineState>(I.stats.state_now.load()));
          try {
            progress(p);
          } catch (...) {}
        }
      }
      tick.join();
    }
  } catch (const std::exception& e) {
    // A fault bringing the hand up: the log still ends with the summary saying so, then the fault goes on.
    I.end_reason = std::string("start-up fault: ") + e.what();
    try {
      (void)finish();
    } catch (...) {}
    throw;
  }
  if (stopping()) I.end_reason = ran ? "stop requested (signal)" : "stop requested (signal) during start-up: the hand was not commanded";
  if (I.stats.failed) I.end_reason = "internal error on the control tick (commanding stopped)";
  return finish();
}

json TeleopService::finish() {
  Impl& I = *impl_;
  I.finished = true;
  const ServiceConfig& c = I.config;
  const HandModel& m = *I.robot;
  RunControl& control = *control_;
  // The planning thread goes first: its hook writes into the log's side queue.
  const std::uint64_t plans = I.async ? I.async->plans() : 0;
  if (I.pipeline) I.pipeline->use_async_planner(nullptr);
  I.async.reset();
  if (I.device) I.device->stop();
  // Let a pending hold check finish, then stop the task and the driver (the hand keeps its command).
  if (I.task) I.task->stop();
  const std::vector<std::string> driver_faults = I.driver->faults();
  I.driver->stop();
  // An e-stop no tick took (during start-up, or after the last tick): latched all the same, and in the log.
  if (control.estop.load() && !I.stats.estopped.load()) {
    I.stats.estopped = true;
    I.recorder->push_side(
        EventRecord{I.stats.t_now.load(), "estop", "e-stop outside the control loop: the hand was not commanded after it"});
  }

  // The summary: detections against the script (score_grasps), transitions, holds, clearance, timing.
  TickStats& S = I.stats;
  const double t_end = S.t_now.load();
  const GraspScore score = score_grasps(S.detected, I.labels, t_end);
  json summary = {
      {record_field::kKind, record_kind::kSummary},
      {"hand", m.name},
      {"gripper", c.gripper},
      {"operator", c.operator_device},
      {"duration_s", t_end},
      {"end", I.end_reason},
      {"grasps",
       {{"scripted", score.scripted}, {"detected", S.grasps.load()}, {"matched", score.correct}, {"wrong_mode", score.wrong_mode()}}},
      {"mode_switches", S.mode_switches.load()},
      {"transitions", {{"requested", S.plan_requests.load()}, {"planned", plans}, {"refused", S.plans_refused.load()}}},
      {"holds", {{"validated", I.task ? I.task->holds_checked() : 0}, {"held", I.task ? I.task->holds_held() : 0}}},
      {"min_clearance_m", -1.0},
      {"tick",
       {{"rate_hz", c.rate_hz},
        {"ticks", S.work.count()},
        {"work_p50_us", S.work.quantile(0.5)},
        {"work_p99_us", S.work.quantile(0.99)},
        {"work_max_us", S.work.max()},
        {"overruns", S.overruns.load()},
        {"wake_late_p50_us", S.lateness.quantile(0.5)},
        {"wake_late_p99_us", S.lateness.quantile(0.99)},
        {"wake_late_max_us", S.lateness.max()},
        {"parts_p99_us",
         {{"input_intent_mapping", S.work_input.quantile(0.99)},
          {"supervisor", S.work_supervisor.quantile(0.99)},
          {"feedback", S.work_feedback.quantile(0.99)}}},
        {"parts_max_us",
         {{"input_intent_mapping", S.work_input.max()}, {"supervisor", S.work_supervisor.max()}, {"feedback", S.work_feedback.max()}}}}},
      {"safety", {{"stale_input_events", S.stale_events.load()}, {"halts", S.halts.load()}, {"estop", S.estopped.load()}}},
      {"driver_faults", driver_faults},
      {"driver_fault_events", S.driver_faults_seen.load()},
      {"operator_faults", I.device ? I.device->faults() : std::vector<std::string>{}},
      {"log_records_dropped", I.recorder->dropped()},
      {"session", session_path_.string()}};
  // A fault that stopped commanding (issue 16's contract: run exits 1 for it): an exception on the
  // control tick, or a device or link fault the pipeline halted on. Overruns, freezes on stale input and
  // signal stops are reported above and are not faults.
  if (I.stats.failed) {
    summary["fault"] = "the control tick failed: commanding stopped";
  } else if (!driver_faults.empty()) {
    // A fault the driver named (a lost link, a device fault). A simulated hand whose state lags on a
    // loaded machine, or goes stale after an e-stop, halts the pipeline too but is not a device fault.
    summary["fault"] = "the hand's driver reported a fault and commanding halted (" + driver_faults.back() + ")";
  }
  I.recorder->stop();
  const double clearance = I.recorder->min_clearance_m();
  summary["min_clearance_m"] = std::isfinite(clearance) ? clearance : -1.0;
  summary["log_records"] = I.recorder->records_written() + 1;
  if (const std::string err = I.recorder->error(); !err.empty()) summary["log_error"] = err;
  I.recorder->finish(summary, session_summary_path(session_path_));
  return summary;
}

}  // namespace telegrasp
