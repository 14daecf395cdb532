#include "telegrasp/sim/simulated_task.hpp"

#include <memory>

#include "telegrasp/sim/sim_driver.hpp"

namespace telegrasp {
namespace {

struct Scripted {
  const char* grasp;
  SimObject object;
};
Scripted scripted_object(ControlMode m) {
  switch (m) {
    case ControlMode::kPinch: return {"precision_sphere", make_sphere("ball (tennis-ball size)", 0.03, 0.06)};
    case ControlMode::kScissor: return {"adduction_grip", make_cylinder("pen", 0.006, 0.14, 0.02)};
    case ControlMode::kRing: return {"tip_pinch", make_sphere("marble", 0.012, 0.02)};
    default: return {"medium_wrap", make_cylinder("can (soup-can size)", 0.033, 0.10, 0.35)};
  }
}

}  // namespace

SimulatedTask::SimulatedTask(HandModelPtr hand_ptr, std::vector<GestureLabel> labels, const SimulatedTaskOptions& options)
    : hand_(std::move(hand_ptr)), labels_(std::move(labels)), options_(options) {
  const HandModel& hand = *hand_;
  for (size_t i = 0; i < labels_.size(); ++i) {
    Scripted s = scripted_object(labels_[i].mode);
    HoldCase c;
    try {
      c = make_hold_case(hand, s.grasp, s.object);
    } catch (const std::exception&) {
      // The hand lacks the grasp's mode: fall back to the wrap.
      s = scripted_object(ControlMode::kBasic);
      c = make_hold_case(hand, s.grasp, s.object);
    }
    TaskObject o;
    o.name = s.object.name + " #" + std::to_string(i);
    o.grasp = s.grasp;
    o.object = s.object;
    o.X_HO = c.X_HO;
    o.hold = std::move(c);
    objects_.push_back(std::move(o));
  }
}

SimulatedTask::~SimulatedTask() { stop(); }

void SimulatedTask::start(SimHandDriver& hand, std::chrono::steady_clock::time_point t0, std::function<void(const HoldCheck&)> on_check,
                          std::function<double()> now) {
  on_check_ = std::move(on_check);
  now_ = std::move(now);
  running_ = true;
  if (!labels_.empty()) placer_ = std::thread([this, h = &hand, t0] { place_loop(h, t0); });
  if (options_.hold_validation) worker_ = std::thread([this] { hold_loop(); });
}

void SimulatedTask::stop() {
  running_ = false;
  if (worker_.joinable()) worker_.join();
  if (placer_.joinable()) placer_.join();
}

int SimulatedTask::object_at(double t) const noexcept {
  for (size_t i = 0; i < labels_.size(); ++i)
    if (t >= labels_[i].t_close - options_.grasp_window_s && t <= labels_[i].t_opened) return static_cast<int>(i);
  return -1;
}

void SimulatedTask::grasp_started(int object, double) noexcept { job_.store(object); }

void SimulatedTask::hold_loop() {
  HoldOptions o;
  o.phase_s = 0.5;
  o.turn_s = 0.1;
  o.load_test = false;
  while (running_.load()) {
    const int job = job_.exchange(-1);
    if (job < 0 || job >= static_cast<int>(objects_.size())) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      continue;
    }
    HoldCheck r;
    r.object = job;
    try {
      const HoldReport h = evaluate_hold(*hand_, objects_[static_cast<size_t>(job)].hold, o);
      ++checked_;
      held_ += h.held;
      r.held = h.held;
      r.slip_m = h.slip_m;
      r.rotation_rad = h.rotation_rad;
      r.reason = h.reason;
    } catch (const std::exception& e) {
      r.error = e.what();
    }
    if (on_check_) on_check_(r);
  }
}

// Places each gesture's object in the simulated hand shortly before the operator closes on it and
// removes it once the hand has opened again (static objects: the fingers close on them).
void SimulatedTask::place_loop(SimHandDriver* hand, std::chrono::steady_clock::time_point t0) {
  // Shared with the tasks posted to the simulation thread, which may run after this loop returns.
  auto ids = std::make_shared<std::vector<int>>(labels_.size(), -1);
  size_t next_add = 0, next_remove = 0;
  while (running_.load() && next_remove < labels_.size()) {
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (next_add < labels_.size() && t >= labels_[next_add].t_close - options_.place_before_s) {
      const size_t i = next_add++;
      SimObject o = objects_[i].object;
      o.mass_kg = 0.0;
      const Pose X = objects_[i].X_HO;
      hand->post([ids, i, o, X](SimWorld& w) { (*ids)[i] = w.add_object(o, X); });
    }
    if (next_remove < next_add && t >= labels_[next_remove].t_opened + options_.remove_after_s) {
      const size_t i = next_remove++;
      hand->post([ids, i](SimWorld& w) {
        if ((*ids)[i] >= 0) w.remove_object((*ids)[i]);
      });
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

}  // namespace telegrasp
