#include "session_recorder.hpp"

#include <chrono>

namespace telegrasp::runtime_detail {

using json = nlohmann::json;

SessionRecorder::SessionRecorder(HandModelPtr robot, const AllowedCollisions& acm, std::vector<std::string> object_names,
                                 std::vector<std::string> object_grasps)
    : robot_(std::move(robot)),
      object_names_(std::move(object_names)),
      object_grasps_(std::move(object_grasps)),
      clearance_cc_(std::make_unique<CollisionChecker>(robot_, acm)) {}

SessionRecorder::~SessionRecorder() { stop(); }

void SessionRecorder::open(SessionLogWriter&& log, const HeaderRecord& header) {
  writer_ = std::move(log);
  writer_.append(json(header));
}

void SessionRecorder::start() {
  running_ = true;
  thread_ = std::thread([this] { loop(); });
}

void SessionRecorder::stop() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
}

void SessionRecorder::finish(json summary, const std::filesystem::path& summary_path) {
  std::string error;
  try {
    writer_.append(summary);
    writer_.close();
  } catch (const SessionLogError& e) {
    error = e.what();
  }
  SessionLogWriter::write_summary(summary_path, summary);
  if (!error.empty()) throw SessionLogError(error);
}

void SessionRecorder::push_side(SideRecord record) {
  std::lock_guard<std::mutex> lock(side_mutex_);
  side_.push_back(std::move(record));
}

std::string SessionRecorder::error() const {
  std::lock_guard<std::mutex> lock(side_mutex_);
  return error_.empty() ? std::string() : error_ + " (" + std::to_string(failures_) + " failed writes)";
}

// The schema's record for a ring item (the tick's clearance: the last one computed by drain()).
json SessionRecorder::record(const LogItem& item) const {
  return std::visit(
      [&](const auto& r) -> json {
        using T = std::decay_t<decltype(r)>;
        if constexpr (std::is_same_v<T, TickItem>) {
          TickRecord out;
          out.t = r.t;
          out.a.assign(r.a.begin(), r.a.begin() + r.na);
          out.target.assign(r.target.begin(), r.target.begin() + r.na);
          out.measured.assign(r.measured.begin(), r.measured.begin() + r.nm);
          out.mode = r.mode >= 0 ? robot_->modes[static_cast<size_t>(r.mode)].name : std::string(record_value::kNoMode);
          out.state = to_string(r.state);
          out.clearance_m = clearance_last_;
          out.grasping = r.grasping;
          out.area_hat = r.area_hat;
          out.area_rate = r.area_rate;
          out.d_hat = r.d_hat;
          out.work_us = r.work_us;
          out.index = r.index;
          return out;
        } else if constexpr (std::is_same_v<T, SampleItem>) {
          SampleRecord out;
          out.t = r.s.t;
          out.seq = r.seq;
          for (int f = 0; f < kNumOperatorFingers; ++f) {
            if (r.s.has(f)) {
              const auto& p = r.s.p_D[static_cast<size_t>(f)];
              out.tips.push_back(std::array<double, 3>{p.x(), p.y(), p.z()});
            } else {
              out.tips.emplace_back(std::nullopt);
            }
          }
          if (r.s.has_glove) out.glove.assign(r.s.glove_q.begin(), r.s.glove_q.end());
          return out;
        } else if constexpr (std::is_same_v<T, IntentItem>) {
          return IntentRecord{r.t, r.start ? record_value::kGraspStart : record_value::kGraspEnd, to_string(r.mode)};
        } else if constexpr (std::is_same_v<T, HoldItem>) {
          const size_t i = static_cast<size_t>(r.index);
          HoldRecord out;
          out.t = r.t;
          out.object = i < object_names_.size() ? object_names_[i] : "object #" + std::to_string(r.index);
          out.grasp = i < object_grasps_.size() ? object_grasps_[i] : std::string();
          out.active = r.active;
          out.a.assign(r.a.begin(), r.a.begin() + r.na);
          return out;
        } else if constexpr (std::is_same_v<T, FeedbackItem>) {
          return FeedbackRecord{r.t, {r.f.begin(), r.f.end()}, {r.vib.begin(), r.vib.end()}};
        } else {
          return EventRecord{r.t, r.what, r.detail};
        }
      },
      item);
}

void SessionRecorder::drain() {
  LogItem item;
  while (ring_.pop(item)) {
    if (auto* t = std::get_if<TickItem>(&item)) {
      const Eigen::Map<const Eigen::VectorXd> a(t->a.data(), t->na);
      if (clearance_a_.size() != t->na || (a - clearance_a_).cwiseAbs().maxCoeff() > 0.0) {
        clearance_a_ = a;
        clearance_cc_->set_configuration(a);
        clearance_last_ = clearance_cc_->query(0.0).min_distance_m;
      }
      clearance_min_ = std::min(clearance_min_, clearance_last_);
    }
    writer_.append(record(item));
  }
  std::vector<SideRecord> side;
  {
    std::lock_guard<std::mutex> lock(side_mutex_);
    side.swap(side_);
  }
  for (const SideRecord& r : side) writer_.append(std::visit([](const auto& x) { return json(x); }, r));
}

void SessionRecorder::loop() {
  // A failing write (a full disk, say) is recorded and the ring keeps being drained, so the tick never
  // waits on the log; the error ends up in the summary.
  auto guarded = [&](auto&& f) {
    try {
      f();
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(side_mutex_);
      if (error_.empty()) error_ = e.what();
      ++failures_;
    }
  };
  while (running_.load()) {
    guarded([&] { drain(); });
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  guarded([&] { drain(); });
  guarded([&] { writer_.flush(); });
}

}  // namespace telegrasp::runtime_detail
