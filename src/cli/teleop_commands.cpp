// Commands of the intent and mapping core: detect, calibrate, map, simulate-operator, intent-eval.
#include <unistd.h>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <system_error>

#include "cli_support.hpp"
#include "commands.hpp"
#include "telegrasp/intent/intent_detector.hpp"
#include "telegrasp/intent/intent_evaluation.hpp"
#include "telegrasp/mapping/mapper.hpp"
#include "telegrasp/model/loader.hpp"
#include "telegrasp/operator/glove_fk.hpp"
#include "telegrasp/operator/operator_csv.hpp"
#include "telegrasp/operator/simulated_operator.hpp"
#include "telegrasp/pipeline/teleop_pipeline.hpp"
#include "telegrasp/util/excerpt.hpp"
#include "telegrasp/util/output_file.hpp"

namespace telegrasp::cli {
namespace {

using nlohmann::json;

struct Loaded {
  OperatorRecording rec;
  std::optional<OperatorCalibration> calibration;
};

// Reads the CSV (running glove-only input through the human-hand FK) and the calibration.
Loaded load_stream(const StreamArgs& a) {
  Loaded l;
  l.rec = read_operator_csv(a.input);
  if (!l.rec.has_positions) {
    LoadOptions lo;
    lo.hand_length = a.hand_length;
    lo.load_meshes = false;
    const HandModel human = load_robot("human_hand", std::nullopt, lo);
    GloveFk fk(human);
    for (OperatorSample& s : l.rec.samples)
      if (!fk.apply(s)) s.fingers = 0;  // NaN or corrupt glove frame: no fingertips, rejected downstream
  } else if (a.hand_length) {
    throw CsvError(a.input + ": --glove-hand-length applies to glove-only input (this file has fingertip columns)");
  }
  if (a.calibration) l.calibration = load_calibration(*a.calibration);
  return l;
}

OperatorRanges ranges_named(const std::string& name) {
  if (name == "evaluation") return evaluation_ranges();
  if (name == "training") return training_ranges();
  if (name == "stress") return stress_ranges();
  throw std::invalid_argument("--ranges: '" + name + "' is not one of evaluation, training, stress");
}

json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// The line of an operator CSV's header: the first that is neither blank nor a '#' comment.
int csv_header_line(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  int n = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    const std::string t = csv_trim(line);
    if (!t.empty() && t[0] != '#') return n;
  }
  return 1;
}

std::string glove_column_list() {
  std::string names;
  for (const char* j : glove_joint_names()) {
    if (!names.empty()) names += ',';
    names += j;
  }
  return names;
}

}  // namespace

std::string teleop_tour(bool as_json) {
  const HandModel human = load_robot("human_hand", std::nullopt, {});
  const std::vector<ControlMode> script{ControlMode::kBasic, ControlMode::kPinch, ControlMode::kScissor, ControlMode::kRing,
                                        ControlMode::kRing,  ControlMode::kBasic, ControlMode::kScissor, ControlMode::kPinch};
  SimulatedOperator op(human, OperatorProfile::draw(1), script);
  const std::vector<OperatorSample> samples = op.generate();
  json j = {{"samples", samples.size()},
            {"rate_hz", op.profile().rate_hz},
            {"script", json::array()},
            {"detected", json::array()},
            {"mapped", json::object()}};
  for (ControlMode m : script) j["script"].push_back(to_string(m));
  std::ostringstream text;
  text << "== simulated operator: " << script.size() << " gestures, " << samples.size() << " samples at " << std::fixed
       << std::setprecision(0) << op.profile().rate_hz << " Hz (hand " << std::setprecision(3) << op.profile().hand_length_m << " m)\n";
  for (const char* robot : {"robotiq_3f", "schunk_svh"}) {
    LoadOptions lo;
    lo.load_meshes = false;
    // The teleoperation pipeline without the supervisor (as `telegrasp map`): the mapped targets.
    PipelineOptions po;
    po.supervise = false;
    po.watch_hand = false;
    po.stale_input_s = std::numeric_limits<double>::infinity();  // a recording: no live-input watchdog
    TeleopPipeline pipeline(std::make_shared<const HandModel>(load_robot(robot, std::nullopt, lo)), AllowedCollisions{}, po);
    const HandModel& hand = pipeline.robot();
    Eigen::VectorXd a = hand.modes[static_cast<size_t>(pipeline.mapper().hand_mode(ControlMode::kBasic))].ready;
    pipeline.reset(a, samples.front().t);
    Eigen::VectorXd lo_a = Eigen::VectorXd::Constant(a.size(), INFINITY), hi_a = -lo_a;
    std::vector<std::string> detected;
    const auto t0 = std::chrono::steady_clock::now();
    for (const OperatorSample& s : samples) {
      PipelineInput in;
      in.t = s.t;
      in.samples = std::span<const OperatorSample>(&s, 1);
      const PipelineStep& st = pipeline.step(in);
      for (int e = 0; e < st.num_intent_events; ++e)
        if (st.intent_events[static_cast<size_t>(e)].kind == IntentEvent::Kind::kGraspStart)
          detected.emplace_back(to_string(st.intent_events[static_cast<size_t>(e)].mode));
      lo_a = lo_a.cwiseMin(pipeline.target());
      hi_a = hi_a.cwiseMax(pipeline.target());
    }
    const double us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / static_cast<double>(samples.size());
    if (j["detected"].empty())
      for (const auto& d : detected) j["detected"].push_back(d);
    json ranges = json::object();
    for (int i = 0; i < hand.num_actuators(); ++i) ranges[hand.actuators[static_cast<size_t>(i)].name] = {lo_a[i], hi_a[i]};
    j["mapped"][robot] = {{"actuator_ranges", ranges}, {"mean_us_per_sample", us}};
    if (std::string(robot) == "robotiq_3f") {
      int agree = 0;
      for (size_t k = 0; k < std::min(detected.size(), script.size()); ++k) agree += detected[k] == to_string(script[k]);
      text << "   detected " << detected.size() << " grasps, " << agree << " in the scripted mode:";
      for (const auto& d : detected) text << " " << d;
      text << "\n";
    }
    text << "   mapped onto " << robot << " (contact sphere + IK, " << std::setprecision(1) << us
         << " us/sample incl. detection); actuator ranges used:";
    for (int i = 0; i < hand.num_actuators(); ++i)
      text << " " << hand.actuators[static_cast<size_t>(i)].name << "=["
           << std::setprecision(hand.actuators[static_cast<size_t>(i)].unit == "counts" ? 0 : 2) << lo_a[i] << "," << hi_a[i] << "]";
    text << "\n";
  }
  return as_json ? j.dump() : text.str();
}

int cmd_detect(const StreamArgs& a, bool as_json) {
  return run_guarded([&] {
    const Loaded l = load_stream(a);
    IntentDetector det({}, l.calibration);
    struct Grasp {
      double t_start, t_decided, t_end;
      ControlMode mode;
    };
    std::vector<Grasp> grasps;
    int rejected = 0;
    for (const OperatorSample& s : l.rec.samples) {
      const IntentState& st = det.update(s);
      if (st.fault != SampleFault::kNone) ++rejected;
      if (st.event.kind == IntentEvent::Kind::kGraspStart) grasps.push_back({st.event.t, st.event.t_decided, NAN, st.event.mode});
      if (st.event.kind == IntentEvent::Kind::kGraspEnd && !grasps.empty()) grasps.back().t_end = st.event.t;
    }
    if (as_json) {
      for (const Grasp& g : grasps)
        std::cout << json{{"t_start", g.t_start}, {"t_end", number_or_null(g.t_end)}, {"mode", to_string(g.mode)}}.dump() << "\n";
    } else {
      std::cout << grasps.size() << " grasps in " << l.rec.samples.size() << " samples (" << rejected
                << " rejected)\n  t_start    t_end      mode     decided after\n";
      for (const Grasp& g : grasps)
        std::cout << "  " << std::fixed << std::setprecision(3) << std::setw(9) << g.t_start << "  " << std::setw(9) << g.t_end << "  "
                  << std::setw(8) << to_string(g.mode) << " " << std::setprecision(0) << 1000 * (g.t_decided - g.t_start) << " ms\n";
    }
    if (rejected > 0) std::cerr << "warning: " << rejected << " samples rejected (NaN, jumps or time errors) and held\n";
    return 0;
  });
}

int cmd_calibrate(const StreamArgs& a, const std::string& output, const std::string& name, bool as_json) {
  return run_guarded([&] {
    if (a.calibration) throw std::invalid_argument("calibrate: --calibration is an input of detect/map, not of calibrate");
    check_output_path(output, "--output");
    refuse_output_onto_input(output, "--output", a.input, "--input");
    const Loaded l = load_stream(a);
    const OperatorCalibration c = calibration_from_samples(l.rec.samples, name);
    save_calibration(c, output);
    json j = {{"operator", c.operator_name}, {"output", output}};
    const char* names[] = {"d0", "d1", "d2", "d3"};
    for (int k = 0; k < kNumGraspDistances; ++k) j[names[k]] = {c.d[static_cast<size_t>(k)].lo, c.d[static_cast<size_t>(k)].hi};
    if (as_json) std::cout << j.dump() << "\n";
    else std::cout << "wrote " << output << " (" << j.dump() << ")\n";
    return 0;
  });
}

int cmd_map(const StreamArgs& a, const RobotArgs& r, const std::string& mapper_name, const std::optional<std::string>& grasp,
            const std::string& output, bool with_flags, bool as_json) {
  return run_guarded([&] {
    check_output_path(output, "--output");
    refuse_output_onto_input(output, "--output", a.input, "--input");
    if (a.calibration) refuse_output_onto_input(output, "--output", *a.calibration, "--calibration");
    refuse_output_onto_input(output, "--output", r.robot, "--robot");
    if (r.actuation) refuse_output_onto_input(output, "--output", *r.actuation, "--actuation");
    const Loaded l = load_stream(a);
    if (mapper_name == "joint" && !l.rec.has_glove)
      throw CsvError(a.input + ":" + std::to_string(csv_header_line(a.input)) +
                     ": --mapper joint maps glove joint angles to actuators, "
                     "but the CSV has no glove columns (missing: " +
                     glove_column_list() + ": every human_hand joint, rad)");
    const HandModelPtr model = std::make_shared<const HandModel>(load_hand(r, false));
    const HandModel& hand = *model;
    refuse_output_onto_hand(output, "--output", hand);  // also the URDF it names, and a bundled hand's files
    MapperOptions mo;
    if (l.calibration) mo.calibration = *l.calibration;
    if (grasp) mo.grasp = *grasp;
    // The teleoperation pipeline without the supervisor: the mapped target of every sample, unchecked.
    PipelineOptions po;
    po.mapper = mapper_name;
    po.mapping = mo;
    po.calibration = l.calibration;
    po.supervise = false;
    po.watch_hand = false;
    po.stale_input_s = std::numeric_limits<double>::infinity();  // a recording: no live-input watchdog
    TeleopPipeline pipeline(model, AllowedCollisions{}, po);
    const Mapper& mapper = pipeline.mapper();
    OutputFile file(output);  // written whole at the end (a temporary file renamed into place)
    std::ostream& out = file.stream();
    out << "t,mode";
    for (const auto& act_i : hand.actuators) out << ',' << act_i.name;
    if (with_flags) out << ",held,unreachable";
    out << '\n';
    out.precision(10);
    const double t0 = l.rec.samples.empty() ? 0.0 : l.rec.samples.front().t;
    pipeline.reset(hand.modes[static_cast<size_t>(mapper.hand_mode(ControlMode::kBasic))].ready, t0);
    int held = 0, unreachable = 0;
    for (const OperatorSample& s : l.rec.samples) {
      PipelineInput in;
      in.t = s.t;
      in.samples = std::span<const OperatorSample>(&s, 1);
      pipeline.step(in);
      const MapResult& res = pipeline.last_map();
      const Eigen::VectorXd& cmd = pipeline.target();
      held += res.held ? 1 : 0;
      unreachable += res.unreachable ? 1 : 0;
      out << s.t << ',' << to_string(pipeline.intent().mode);
      for (int i = 0; i < cmd.size(); ++i) out << ',' << cmd[i];
      if (with_flags) out << ',' << (res.held ? 1 : 0) << ',' << (res.unreachable ? 1 : 0);
      out << '\n';
    }
    file.commit();
    const json j = {{"samples", l.rec.samples.size()},      {"held", held},    {"unreachable", unreachable}, {"robot", hand.name},
                    {"mapper", std::string(mapper.name())}, {"output", output}};
    if (as_json) std::cout << j.dump() << "\n";
    else
      std::cout << "mapped " << l.rec.samples.size() << " samples onto " << hand.name << " with " << mapper.name() << " -> " << output
                << " (" << held << " held on bad input, " << unreachable << " IK unreachable)\n";
    return 0;
  });
}

namespace {
// simulate-operator's two outputs as a pair (issue 22): either both are in place or neither.

/// True when output_file writes `p` in place (a device, a FIFO, /dev/stdout, anything under /dev or
/// /proc) rather than by rename: such a write cannot be taken back.
bool written_in_place(const std::filesystem::path& p) {
  const std::string s = p.lexically_normal().string();
  if (s.rfind("/dev/", 0) == 0 || s.rfind("/proc/", 0) == 0) return true;
  std::error_code ec;
  const auto st = std::filesystem::status(p, ec);
  return !ec && std::filesystem::exists(st) && !std::filesystem::is_regular_file(st);
}

/// The previous content of a regular output, kept (as a hard link, else a copy, beside it) until the
/// pair is complete: restore() puts it back (or removes a file that did not exist before), the
/// destructor drops the backup.
class PreviousOutput {
 public:
  explicit PreviousOutput(const std::filesystem::path& path) {
    std::error_code ec;
    target_ = std::filesystem::is_symlink(path, ec) ? std::filesystem::canonical(path, ec) : path;
    if (ec || !std::filesystem::is_regular_file(target_, ec)) return;  // a new file: restore() removes it
    const std::filesystem::path dir = target_.has_parent_path() ? target_.parent_path() : std::filesystem::path(".");
    for (int i = 0; i < 100 && backup_.empty(); ++i) {
      std::string name(".");
      name.append(target_.filename().string()).append(".prev-").append(std::to_string(::getpid()));
      name.append("-").append(std::to_string(i));
      const std::filesystem::path b = dir / name;
      std::error_code e;
      std::filesystem::create_hard_link(target_, b, e);
      if (e && e != std::errc::file_exists) std::filesystem::copy_file(target_, b, e);
      if (!e) backup_ = b;
    }
    if (backup_.empty())
      throw OutputFileError(telegrasp::excerpt(target_.string(), 256) + ": cannot keep the previous file while the outputs are written");
  }
  PreviousOutput(const PreviousOutput&) = delete;
  PreviousOutput& operator=(const PreviousOutput&) = delete;
  ~PreviousOutput() {
    std::error_code ec;
    if (!backup_.empty()) std::filesystem::remove(backup_, ec);
  }
  void restore() noexcept {
    std::error_code ec;
    if (backup_.empty()) std::filesystem::remove(target_, ec);
    else if (std::filesystem::rename(backup_, target_, ec); !ec) backup_.clear();
  }

 private:
  std::filesystem::path target_, backup_;
};
}  // namespace

int cmd_simulate_operator(const SimulateArgs& a, bool as_json) {
  return run_guarded([&] {
    check_output_path(a.output, "--output");
    if (a.labels) {
      check_output_path(*a.labels, "--labels");
      refuse_same_output(*a.labels, "--labels", a.output, "--output");
    }
    const OperatorRanges ranges = ranges_named(a.ranges);
    if (a.gestures < 1 || a.gestures > 10000) throw std::invalid_argument("--gestures: expected 1..10000");
    const HandModel human = load_robot("human_hand", std::nullopt, {});
    Rng rng(a.seed);
    const std::vector<ControlMode> script = SimulatedOperator::balanced_script(a.gestures, rng);
    SimulatedOperator op(human, OperatorProfile::draw(a.seed, ranges), script);
    const std::vector<OperatorSample> samples = op.generate();
    if (!a.labels) {
      write_operator_csv(a.output, samples, a.glove);
    } else {
      std::ostringstream labels;
      for (const GestureLabel& g : op.labels())
        labels << json{{"mode", to_string(g.mode)}, {"t_close", g.t_close}, {"t_onset", g.t_onset},
                       {"t_closed", g.t_closed},    {"t_open", g.t_open},   {"t_opened", g.t_opened}}
                      .dump()
               << "\n";
      // Both outputs or neither: a write that cannot be taken back (a device) goes first; a regular
      // --output written before the labels is taken back (its previous content restored, or the new
      // file removed) when the labels fail.
      if (written_in_place(*a.labels)) {
        write_output_file(*a.labels, labels.str());
        write_operator_csv(a.output, samples, a.glove);
      } else if (written_in_place(a.output)) {
        write_operator_csv(a.output, samples, a.glove);
        write_output_file(*a.labels, labels.str());
      } else {
        PreviousOutput previous(a.output);
        write_operator_csv(a.output, samples, a.glove);
        try {
          write_output_file(*a.labels, labels.str());
        } catch (...) {
          previous.restore();
          throw;
        }
      }
    }
    const OperatorProfile& p = op.profile();
    const json j = {{"samples", samples.size()},        {"duration_s", op.duration()}, {"gestures", op.labels().size()},
                    {"hand_length_m", p.hand_length_m}, {"rate_hz", p.rate_hz},        {"output", a.output}};
    if (as_json) std::cout << j.dump() << "\n";
    else
      std::cout << "wrote " << samples.size() << " samples (" << op.labels().size() << " gestures, " << std::fixed << std::setprecision(1)
                << op.duration() << " s, " << std::setprecision(0) << p.rate_hz << " Hz) to " << a.output << "\n";
    return 0;
  });
}

int cmd_intent_eval(int operators, unsigned long long first_seed, const std::string& ranges, bool as_json) {
  return run_guarded([&] {
    if (operators < 1 || operators > 10000) throw std::invalid_argument("--operators: expected 1..10000");
    const HandModel human = load_robot("human_hand", std::nullopt, {});
    IntentEvaluationOptions o;
    o.operators = operators;
    o.first_seed = first_seed;
    o.ranges = ranges_named(ranges);
    const IntentEvaluation ev = evaluate_intent(human, o);
    const char* modes[] = {"basic", "pinch", "scissor", "ring"};
    json conf = json::object();
    for (int i = 0; i < kNumGraspModes; ++i) {
      json row = json::object();
      for (int j = 0; j < kNumGraspModes; ++j) row[modes[j]] = ev.confusion[static_cast<size_t>(i)][static_cast<size_t>(j)];
      conf[modes[i]] = row;
    }
    auto ms = [](const std::vector<double>& v) {
      return json{{"p50", 1000 * quantile(v, 0.5)}, {"p95", 1000 * quantile(v, 0.95)}, {"max", 1000 * quantile(v, 1.0)}};
    };
    const json j = {{"operators", operators},
                    {"first_seed", first_seed},
                    {"ranges", ranges},
                    {"gestures", ev.real},
                    {"missed", ev.missed},
                    {"spurious", ev.spurious},
                    {"accuracy", ev.accuracy()},
                    {"accuracy_of_all", ev.accuracy_of_all()},
                    {"confusion", conf},
                    {"decision_after_start_ms", ms(ev.decision_after_start_s)},
                    {"decision_after_onset_ms", ms(ev.decision_after_onset_s)},
                    {"start_error_ms", ms(ev.start_error_s)},
                    {"end_error_ms", ms(ev.end_error_s)}};
    if (as_json) {
      std::cout << j.dump(2) << "\n";
      return 0;
    }
    std::cout << "Simulated operators " << first_seed << ".." << first_seed + static_cast<unsigned long long>(operators) - 1 << " ("
              << ranges << " ranges): " << ev.real << " gestures, " << ev.missed << " missed, " << ev.spurious
              << " spurious\n\n| true \\ predicted | basic | pinch | scissor | ring |\n|---|---|---|---|---|\n";
    for (int i = 0; i < kNumGraspModes; ++i) {
      int n = 0;
      for (int v : ev.confusion[static_cast<size_t>(i)]) n += v;
      std::cout << "| " << modes[i];
      for (int k = 0; k < kNumGraspModes; ++k)
        std::cout << " | " << std::fixed << std::setprecision(1)
                  << (n ? 100.0 * ev.confusion[static_cast<size_t>(i)][static_cast<size_t>(k)] / n : 0.0);
      std::cout << " |\n";
    }
    std::cout << "\noverall " << std::setprecision(1) << 100 * ev.accuracy() << " % of detected grasps, " << 100 * ev.accuracy_of_all()
              << " % of all gestures (misses as errors); seed 001 Table 2: 94.7 %\n"
              << "mode decided after the detected start: p50 " << std::setprecision(0) << j["decision_after_start_ms"]["p50"].get<double>()
              << " ms, p95 " << j["decision_after_start_ms"]["p95"].get<double>() << " ms; after the kinematic onset: p50 "
              << j["decision_after_onset_ms"]["p50"].get<double>() << " ms, p95 " << j["decision_after_onset_ms"]["p95"].get<double>()
              << " ms\n";
    return 0;
  });
}

}  // namespace telegrasp::cli
