#include "telegrasp/sim/sim_driver.hpp"

#include <chrono>
#include <cmath>

#include "telegrasp/kinematics/kinematics.hpp"

namespace telegrasp {

SimHandDriver::SimHandDriver(HandModelPtr model_ptr, const SimOptions& sim, const SimDriverOptions& options)
    : model_(std::move(model_ptr)), options_(options), world_(std::make_unique<SimWorld>(model_, sim)), tactile_(model_, options.tactile) {
  const HandModel& model = *model_;
  if (!(options.rate_hz > 0 && options.rate_hz <= 10000) ||
      !(options.real_time_factor == 0.0 || (options.real_time_factor >= 0.01 && options.real_time_factor <= 1000)))
    throw ModelError("sim driver options: rate_hz in (0, 10000] and real_time_factor 0 or 0.01 .. 1000 expected");
  const int na = model.num_actuators(), nq = model.num_q(), nf = model.num_fingertips();
  command_ = model.home_actuators();
  for (HandDriverState* s : {&published_, &back_}) {
    s->actuators = Eigen::VectorXd::Zero(na);
    s->q = Eigen::VectorXd::Zero(nq);
    s->tactile_raw.assign(static_cast<size_t>(nf), {0, 0, 0, 0});
  }
  q_scratch_ = Eigen::VectorXd::Zero(nq);
  qd_scratch_ = Eigen::VectorXd::Zero(nq);
}

SimHandDriver::~SimHandDriver() { stop(); }

SimWorld& SimHandDriver::world() {
  if (running_) throw DriverError(name() + ": the world can only be set up before start()");
  return *world_;
}

void SimHandDriver::start() {
  if (running_.exchange(true)) return;
  if (thread_.joinable()) thread_.join();  // a previous run's thread (stopped)
  {
    std::lock_guard<PiMutex> lock(mutex_);
    refused_commands_ = refused_size_ = 0;  // faults are "since start"
  }
  thread_ = std::thread([this] { run(); });
}

void SimHandDriver::stop() noexcept {
  {
    std::lock_guard<PiMutex> lock(mutex_);
    running_ = false;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void SimHandDriver::command(const Eigen::Ref<const Eigen::VectorXd>& a) noexcept {
  std::lock_guard<PiMutex> lock(mutex_);
  if (a.size() != command_.size()) {
    ++refused_commands_;
    refused_size_ = static_cast<long>(a.size());
    return;
  }
  for (int i = 0; i < a.size(); ++i) {
    if (!std::isfinite(a[i])) continue;  // keeps the previous value
    const Actuator& act = model_->actuators[static_cast<size_t>(i)];
    command_[i] = std::clamp(a[i], act.min, act.max);
  }
  has_command_ = true;
}

bool SimHandDriver::read_state(HandDriverState& out) noexcept {
  std::lock_guard<PiMutex> lock(mutex_);
  if (published_.seq == 0) return false;
  copy_state(published_, out);
  out.fault = refused_commands_ > 0;
  return true;
}

std::vector<std::string> SimHandDriver::faults() const {
  long n, size;
  {
    std::lock_guard<PiMutex> lock(mutex_);
    n = refused_commands_, size = refused_size_;
  }
  std::vector<std::string> out;
  {
    std::lock_guard<PiMutex> lock(mutex_);
    if (!task_error_.empty()) out.push_back("simulation task failed: " + task_error_);
  }
  if (n > 0)
    out.push_back("command refused " + std::to_string(n) + " time(s): last one had " + std::to_string(size) +
                  " actuator values, expected " + std::to_string(model_->num_actuators()));
  return out;
}

void SimHandDriver::measure(HandDriverState& s) {
  const HandModel& m = *model_;
  world_->joint_state(q_scratch_, qd_scratch_);
  s.q = q_scratch_;
  // Each actuator: the value whose free-motion joint positions are nearest (least squares) to the
  // measured ones of the joints it drives — a grid of 128 steps, then a ternary refinement.
  for (int ai = 0; ai < m.num_actuators(); ++ai) {
    const Actuator& act = m.actuators[static_cast<size_t>(ai)];
    auto cost = [&](double av) {
      double e = 0.0;
      for (int qi = 0; qi < m.num_q(); ++qi) {
        const Coupling& c = m.couplings[static_cast<size_t>(qi)];
        if (c.actuator != ai) continue;
        const double r =
            evaluate_coupling(c, m.joints[static_cast<size_t>(m.q_joint[static_cast<size_t>(qi)])], av, nullptr) - q_scratch_[qi];
        e += r * r;
      }
      return e;
    };
    double best = act.home, best_e = cost(act.home);
    const int n = 128;
    for (int k = 0; k <= n; ++k) {
      const double av = act.min + (act.max - act.min) * k / n;
      const double e = cost(av);
      if (e < best_e) best_e = e, best = av;
    }
    double lo = std::max(act.min, best - (act.max - act.min) / n), hi = std::min(act.max, best + (act.max - act.min) / n);
    for (int it = 0; it < 40; ++it) {
      const double m1 = lo + (hi - lo) / 3.0, m2 = hi - (hi - lo) / 3.0;
      if (cost(m1) <= cost(m2)) hi = m2;
      else lo = m1;
    }
    s.actuators[ai] = std::clamp(0.5 * (lo + hi), act.min, act.max);
  }
  const TactileFrame& tf = tactile_.frame();
  std::copy(tf.raw.begin(), tf.raw.end(), s.tactile_raw.begin());
  s.tactile_seq = tf.seq;
  s.tactile_t_s = tf.t;
  s.t_s = world_->time_s();
  s.ready = true;
}

void SimHandDriver::post(std::function<void(SimWorld&)> task) {
  if (!running_) {
    task(*world_);
    return;
  }
  std::lock_guard<PiMutex> lock(mutex_);
  tasks_.push_back(std::move(task));
}

void SimHandDriver::run() {
  using clock = std::chrono::steady_clock;
  const double dt = world_->options().time_step_s;
  const double period = 1.0 / options_.rate_hz;
  Eigen::VectorXd a;
  {
    std::lock_guard<PiMutex> lock(mutex_);
    a = command_;
  }
  auto next = clock::now();
  double next_pub = 0.0;
  std::uint64_t seq = 0;
  std::vector<std::function<void(SimWorld&)>> tasks;
  while (running_) {
    {
      std::lock_guard<PiMutex> lock(mutex_);
      if (has_command_) a = command_, has_command_ = false;
      if (!tasks_.empty()) tasks.swap(tasks_);
    }
    for (auto& task : tasks) {
      try {
        task(*world_);
      } catch (const std::exception& e) {
        std::lock_guard<PiMutex> lock(mutex_);
        task_error_ = e.what();
      }
    }
    tasks.clear();
    world_->command(a);
    world_->step();
    tactile_.update(*world_);
    if (world_->time_s() >= next_pub - 1e-9) {
      // On schedule on average (a state can only come at a physics step: 4 ms steps at 100 Hz give
      // 8 and 12 ms intervals).
      next_pub = std::max(next_pub + period, world_->time_s());
      measure(back_);
      back_.seq = ++seq;
      std::lock_guard<PiMutex> lock(mutex_);
      std::swap(published_, back_);
    }
    if (options_.real_time_factor > 0) {
      next += std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(dt / options_.real_time_factor));
      const auto now = clock::now();
      if (now - next > std::chrono::milliseconds(100)) next = now;  // fell behind: do not try to catch up
      std::unique_lock<PiMutex> lock(mutex_);
      wake_.wait_until(lock, next, [this] { return !running_.load(); });
    }
  }
}

}  // namespace telegrasp
