#include "session_recorder.hpp"

#include <chrono>

namespace telegrasp::runtime_detail {

using json = nlohmann::json;

SessionRecorder::SessionRecorder(const HandModel& robot, const AllowedCollisions& acm, std::vector<std::string> object_names,
                                 std::vector<std::string> object_grasps)
    : robot_(&robot),
      object_names_(std::move(object_names)),
      object_grasps_(std::move(object_grasps)),
      clearance_cc_(std::make_unique<CollisionChecker>(robot, acm)) {}

SessionRecorder::~SessionRecorder() { stop(); }

void SessionRecorder::open(const std::filesystem::path& path, const json& header) {
  writer_.open(path);
  writer_.append(header);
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
  writer_.append(summary);
  writer_.close();
  SessionLogWriter::write_summary(summary_path, summary);
}

void SessionRecorder::push_side(json record) {
  std::lock_guard<std::mutex> lock(side_mutex_);
  side_.push_back(std::move(record));
}

std::string SessionRecorder::error() const {
  std::lock_guard<std::mutex> lock(side_mutex_);
  return error_.empty() ? std::string() : error_ + " (" + std::to_string(failures_) + " failed writes)";
}

json SessionRecorder::to_json(const LogItem& item) const {
  return std::visit(
      [&](const auto& r) -> json {
        using T = std::decay_t<decltype(r)>;
        if constexpr (std::is_same_v<T, TickItem>) {
          json a = json::array(), tg = json::array(), ms = json::array();
          for (int i = 0; i < r.na; ++i) a.push_back(r.a[static_cast<size_t>(i)]), tg.push_back(r.target[static_cast<size_t>(i)]);
          for (int i = 0; i < r.nm; ++i) ms.push_back(r.measured[static_cast<size_t>(i)]);
          return {{"k", "tick"}, {"t", r.t}, {"a", a}, {"target", tg}, {"measured", ms},
                  {"mode", r.mode >= 0 ? robot_->modes[static_cast<size_t>(r.mode)].name : std::string("none")},
                  {"state", to_string(r.state)}, {"clearance_m", clearance_last_}, {"grasping", r.grasping},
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
          return {{"k", "intent"}, {"t", r.t}, {"event", r.start ? "grasp_start" : "grasp_end"},
                  {"mode", to_string(r.mode)}};
        } else if constexpr (std::is_same_v<T, HoldItem>) {
          const size_t i = static_cast<size_t>(r.index);
          json a = json::array();
          for (int k = 0; k < r.na; ++k) a.push_back(r.a[static_cast<size_t>(k)]);
          const std::string name = i < object_names_.size() ? object_names_[i] : "object #" + std::to_string(r.index);
          const std::string grasp = i < object_grasps_.size() ? object_grasps_[i] : std::string();
          return {{"k", "hold"}, {"t", r.t}, {"object", name}, {"grasp", grasp}, {"active", r.active}, {"a", a}};
        } else if constexpr (std::is_same_v<T, FeedbackItem>) {
          return {{"k", "feedback"}, {"t", r.t}, {"forces", r.f}, {"vibration", r.vib}};
        } else {
          return {{"k", "event"}, {"t", r.t}, {"what", r.what}, {"detail", r.detail}};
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
    writer_.append(to_json(item));
  }
  std::vector<json> side;
  {
    std::lock_guard<std::mutex> lock(side_mutex_);
    side.swap(side_);
  }
  for (const json& j : side) writer_.append(j);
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
