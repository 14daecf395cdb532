#include "telegrasp/operator/operator_device.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "telegrasp/util/excerpt.hpp"

namespace telegrasp {
namespace {

// ---- CSV reading: the tactile reader uses the intent CSV's field helpers ----

/// Reads lines, skipping blank lines and '#' comments, keeping the 1-based line number. The file is
/// named in messages as an excerpt (printable, at most 256 characters).
class CsvLines {
 public:
  explicit CsvLines(const std::filesystem::path& path) : file_(telegrasp::excerpt(path.string(), 256)) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) throw CsvError(file_ + ": is a directory, expected a CSV file");
    errno = 0;
    in_.open(path, std::ios::binary);
    if (!in_) throw CsvError(file_ + ": cannot open" + (errno != 0 ? std::string(": ") + std::strerror(errno) : std::string()));
  }
  bool next(std::vector<std::string>& fields) {
    std::string line;
    while (std::getline(in_, line)) {
      ++line_;
      std::string t = csv_trim(line);
      if (line_ == 1 && t.rfind("\xEF\xBB\xBF", 0) == 0) t = csv_trim(t.substr(3));  // UTF-8 byte order mark
      if (t.empty() || t[0] == '#') continue;
      fields = csv_split_fields(t);
      return true;
    }
    return false;
  }
  int line() const { return line_; }
  const std::string& file() const { return file_; }
  std::string where() const { return file_ + ":" + std::to_string(line_); }
  [[noreturn]] void fail(const std::string& what) const { throw CsvError(where() + ": " + what); }

 private:
  std::string file_;
  std::ifstream in_;
  int line_ = 0;
};

/// Why `t` (trimmed) is not a finite decimal number — empty when it is one, stored in `value`. The
/// command line's rules for numbers: one leading '+', decimal only (no hexadecimal, no nan/inf), every
/// finite double including subnormals, a value below the smallest subnormal rounds to zero, a
/// magnitude above the largest double is refused.
std::string number_problem(const std::string& text, double& value) {
  if (text.empty()) return "empty value; expected a number";
  std::string_view t = text;
  if (t.size() > 1 && t[0] == '+' && t[1] != '-') t.remove_prefix(1);
  double v = 0.0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v, std::chars_format::general);
  const bool whole = r.ptr == t.data() + t.size();
  if (whole && r.ec == std::errc() && !std::isfinite(v)) return telegrasp::quoted(text) + " is not a finite number";
  const size_t d = t[0] == '-' ? 1 : 0;
  const bool decimal_start = d < t.size() && (std::isdigit(static_cast<unsigned char>(t[d])) || t[d] == '.');
  if (!decimal_start) return telegrasp::quoted(text) + " is not a number";
  if (!whole) {
    if (r.ptr < t.data() + t.size() && (*r.ptr == 'x' || *r.ptr == 'X'))
      return telegrasp::quoted(text) + " is not a decimal number (hexadecimal is not accepted)";
    return telegrasp::quoted(text) + " is not a number";
  }
  if (r.ec == std::errc::result_out_of_range) {
    // Too large or below the smallest subnormal: strtod tells them apart (±HUGE_VAL for the first).
    const double s = std::strtod(std::string(t).c_str(), nullptr);
    if (std::isinf(s)) return telegrasp::quoted(text) + " is too large for a number (largest magnitude 1.8e308)";
    v = t[0] == '-' ? -0.0 : 0.0;
  } else if (r.ec != std::errc()) {
    return telegrasp::quoted(text) + " is not a number";
  }
  value = v;
  return {};
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() > suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string describe_options(const ReplayOptions& o, const std::string& what) {
  if (o.clock == ReplayOptions::Clock::kRealTime && !(o.speed >= 0.01 && o.speed <= 100.0)) {
    std::ostringstream m;
    m << what << ": replay speed " << o.speed << " is outside 0.01 … 100 (recording s per wall s)";
    return m.str();
  }
  return {};
}

}  // namespace

// ================================ feedback recorder ================================

void FeedbackRecorder::record(const OperatorFeedback& fb) noexcept {
  std::lock_guard<PiMutex> lock(mutex_);
  last_ = fb;
  ++count_;
}

bool FeedbackRecorder::last(OperatorFeedback& out) const noexcept {
  std::lock_guard<PiMutex> lock(mutex_);
  if (count_ == 0) return false;
  out = last_;
  return true;
}

std::uint64_t FeedbackRecorder::count() const noexcept {
  std::lock_guard<PiMutex> lock(mutex_);
  return count_;
}

// ================================ sample timeline ================================

SampleTimeline::SampleTimeline(std::vector<OperatorSample> samples, const ReplayOptions& options, const std::string& what)
    : samples_(std::move(samples)), options_(options) {
  if (samples_.empty()) throw OperatorDeviceError(what + ": no samples to play");
  for (size_t i = 1; i < samples_.size(); ++i)
    if (!(samples_[i].t > samples_[i - 1].t)) {
      std::ostringstream m;
      m << what << ": sample " << i << " time " << samples_[i].t << " s is not after " << samples_[i - 1].t << " s";
      throw OperatorDeviceError(m.str());
    }
  if (!std::isfinite(samples_.front().t) || !std::isfinite(samples_.back().t))
    throw OperatorDeviceError(what + ": sample times must be finite");
  if (const std::string e = describe_options(options_, what); !e.empty()) throw OperatorDeviceError(e);
  const double d = duration();
  period_ = samples_.size() > 1 ? d + d / static_cast<double>(samples_.size() - 1) : 0.0;
  if (options_.loop && samples_.size() < 2) options_.loop = false;
}

void SampleTimeline::start() noexcept {
  next_ = returned_ = skipped_ = delivered_ = 0;
  stepped_.store(0.0);
  t_start_ = std::chrono::steady_clock::now();
  running_.store(true);
}

void SampleTimeline::stop() noexcept { running_.store(false); }

void SampleTimeline::advance(double dt_s) noexcept {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) return;
  double cur = stepped_.load();
  while (!stepped_.compare_exchange_weak(cur, cur + dt_s)) {}
}

void SampleTimeline::set_time(double elapsed_s) noexcept {
  if (!std::isfinite(elapsed_s)) return;
  double cur = stepped_.load();
  while (elapsed_s > cur && !stepped_.compare_exchange_weak(cur, elapsed_s)) {}
}

double SampleTimeline::time() const noexcept {
  if (options_.clock == ReplayOptions::Clock::kStepped) return stepped_.load();
  if (!running_.load()) return 0.0;
  return options_.speed * std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start_).count();
}

bool SampleTimeline::finished() const noexcept { return !options_.loop && time() >= duration() && next_ >= samples_.size(); }

bool SampleTimeline::poll(OperatorSample& out) noexcept {
  if (!running_.load()) return false;
  const double e = time();
  const std::uint64_t n = samples_.size();
  const double t0 = samples_.front().t;
  auto rel = [&](std::uint64_t k) { return samples_[k % n].t - t0 + static_cast<double>(k / n) * period_; };
  while ((options_.loop || next_ < n) && rel(next_) <= e) ++next_;
  if (next_ == 0 || next_ == returned_) return false;
  const std::uint64_t k = next_ - 1;
  skipped_ += k - returned_;  // passed over between the previous return and this one
  out = samples_[k % n];
  out.t = t0 + rel(k);
  returned_ = next_;
  ++delivered_;
  return true;
}

// ================================ devices ================================

namespace {
// A recording read for replay: its gaps bounded (read_operator_csv has checked the times' order).
OperatorRecording replayable(const std::filesystem::path& csv) {
  OperatorRecording r = read_operator_csv(csv);
  for (size_t i = 1; i < r.samples.size(); ++i) {
    const double gap = r.samples[i].t - r.samples[i - 1].t;
    if (!(gap <= CsvReplayDevice::kMaxSampleGapS)) {
      std::ostringstream m;
      m << csv.string() << ":" << (i < r.lines.size() ? r.lines[i] : 0) << ": column 't': " << r.samples[i].t << " s is " << gap
        << " s after the previous sample (expected at most " << CsvReplayDevice::kMaxSampleGapS << " s between samples)";
      throw CsvError(m.str());
    }
  }
  return r;
}
}  // namespace

CsvReplayDevice::CsvReplayDevice(const std::filesystem::path& csv, const ReplayOptions& options)
    : CsvReplayDevice(replayable(csv), "csv:" + csv.string(), options) {}

CsvReplayDevice::CsvReplayDevice(OperatorRecording recording, std::string name, const ReplayOptions& options)
    : name_(std::move(name)), recording_(std::move(recording)), timeline_(recording_.samples, options, name_) {}

SimulatedOperatorDevice::SimulatedOperatorDevice(const HandModel& human_hand, const OperatorProfile& profile,
                                                 std::span<const ControlMode> script, const ReplayOptions& options)
    : SimulatedOperatorDevice(SimulatedOperator(human_hand, profile, script), options) {}

namespace {
std::vector<OperatorSample> generate_from(SimulatedOperator& op) {
  std::vector<OperatorSample> s = op.generate();
  if (s.empty()) throw OperatorDeviceError("simulated operator: the script produced no samples");
  return s;
}
}  // namespace

SimulatedOperatorDevice::SimulatedOperatorDevice(SimulatedOperator op, const ReplayOptions& options)
    : name_("sim-operator:seed " + std::to_string(op.profile().seed)), labels_(op.labels()), timeline_(generate_from(op), options, name_) {}

// ================================ tactile CSV ================================

TactileCsvSource::TactileCsvSource(const std::filesystem::path& csv, std::span<const std::string> fingertips,
                                   std::span<const std::string> actuators) {
  read(csv, fingertips, actuators, {}, {});
}

TactileCsvSource::TactileCsvSource(const std::filesystem::path& csv, const HandModel& robot, std::span<const std::string> glove_joints) {
  std::vector<std::string> tips, acts;
  std::vector<Limits> limits;
  for (const Fingertip& f : robot.fingertips) tips.push_back(f.name);
  for (const Actuator& a : robot.actuators) acts.push_back(a.name), limits.push_back({a.min, a.max, a.unit});
  read(csv, tips, acts, limits, glove_joints);
}

void TactileCsvSource::read(const std::filesystem::path& csv, std::span<const std::string> fingertips,
                            std::span<const std::string> actuators, const std::vector<Limits>& limits,
                            std::span<const std::string> glove_joints) {
  CsvLines in(csv);
  std::vector<std::string> header;
  if (!in.next(header))
    throw CsvError(in.file() + ":" + std::to_string(std::max(1, in.line())) +
                   ": empty file; expected a header line (t, the actuators, <fingertip>_c0..c3)");
  const int header_line = in.line();
  std::map<std::string, size_t> col;
  for (size_t i = 0; i < header.size(); ++i) {
    if (header[i].empty()) in.fail("column " + std::to_string(i + 1) + ": empty column name");
    if (col.count(header[i])) in.fail("column " + std::to_string(i + 1) + ": duplicate column " + telegrasp::quoted(header[i]));
    col[header[i]] = i;
  }
  // A cell's place: "<column name> (column <n>)".
  auto field = [&](size_t c) { return telegrasp::excerpt(header[c]) + " (column " + std::to_string(c + 1) + ")"; };
  auto need = [&](const std::string& name, const std::string& why) {
    const auto it = col.find(name);
    if (it == col.end())
      throw CsvError(in.file() + ":" + std::to_string(header_line) + ": missing column " + telegrasp::quoted(name) + " (" + why + ")");
    return it->second;
  };
  auto number = [&](const std::vector<std::string>& fields, size_t c) {
    double v = 0.0;
    const std::string problem = number_problem(fields[c], v);
    if (!problem.empty()) in.fail(field(c) + ": " + problem);
    return v;
  };
  const size_t ct = need("t", "time in s");
  std::vector<bool> used(header.size(), false);
  used[ct] = true;
  // The columns are looked for in the command's order: the actuators, the fingertips' cells, the glove.
  std::vector<size_t> ca;
  actuators_.assign(actuators.begin(), actuators.end());
  for (const std::string& a : actuators_) {
    const size_t c = need(a, "actuator");
    ca.push_back(c);
    used[c] = true;
  }
  if (!fingertips.empty()) {
    fingertips_.assign(fingertips.begin(), fingertips.end());
  } else {
    for (const std::string& h : header)
      if (ends_with(h, "_c0")) fingertips_.push_back(h.substr(0, h.size() - 3));
  }
  std::vector<size_t> cc;
  for (const std::string& f : fingertips_)
    for (int k = 0; k < 4; ++k) {
      const size_t c = need(f + "_c" + std::to_string(k), "raw counts of fingertip " + telegrasp::quoted(f) + ", cells c0..c3");
      cc.push_back(c);
      used[c] = true;
    }
  std::vector<size_t> cg;
  glove_joints_.assign(glove_joints.begin(), glove_joints.end());
  for (const std::string& g : glove_joints_) {
    const size_t c = need(g, "the operator's glove joint angle in rad");
    cg.push_back(c);
    used[c] = true;
  }
  if (!actuators.empty()) {
    for (size_t i = 0; i < header.size(); ++i)
      if (!used[i])
        throw CsvError(in.file() + ":" + std::to_string(header_line) + ": column " + std::to_string(i + 1) + ": unknown column " +
                       telegrasp::quoted(header[i]) + " (expected t, the hand's actuators, <fingertip>_c0..c3" +
                       (glove_joints_.empty() ? "" : " and the glove's joint angles") + ")");
  } else {
    for (size_t i = 0; i < header.size(); ++i)
      if (!used[i]) {
        if (ends_with(header[i], "_c1") || ends_with(header[i], "_c2") || ends_with(header[i], "_c3"))
          throw CsvError(in.file() + ":" + std::to_string(header_line) + ": " + field(i) +
                         ": a tactile column without its fingertip's _c0 column (expected all of _c0.._c3)");
        actuators_.push_back(header[i]);
        ca.push_back(i);
      }
  }
  if (fingertips_.empty())
    throw CsvError(in.file() + ":" + std::to_string(header_line) + ": no tactile columns (expected <fingertip>_c0 … _c3)");

  std::vector<std::string> fields;
  double last_t = 0.0;
  while (in.next(fields)) {
    if (fields.size() != header.size())
      in.fail(std::string(fields.size() < header.size() ? "short" : "long") + " row: " + std::to_string(fields.size()) +
              " values, expected " + std::to_string(header.size()) + " (one per header column)");
    TactileCsvFrame fr;
    fr.line = in.line();
    fr.t_s = number(fields, ct);
    if (!frames_.empty() && !(fr.t_s > last_t)) {
      std::ostringstream m;
      m << field(ct) << ": " << telegrasp::quoted(fields[ct]) << " is not after the previous row's " << last_t
        << " s; expected t to increase";
      in.fail(m.str());
    }
    last_t = fr.t_s;
    fr.actuators.reserve(ca.size());
    for (size_t i = 0; i < ca.size(); ++i) {
      const size_t c = ca[i];
      const double v = number(fields, c);
      if (i < limits.size() && !(v >= limits[i].min && v <= limits[i].max)) {
        std::ostringstream m;
        m << field(c) << ": " << telegrasp::quoted(fields[c]) << " is outside " << telegrasp::excerpt(actuators_[i]) << "'s limits ["
          << limits[i].min << ", " << limits[i].max << "] " << limits[i].unit;
        in.fail(m.str());
      }
      fr.actuators.push_back(v);
    }
    fr.raw.resize(fingertips_.size());
    for (size_t f = 0; f < fingertips_.size(); ++f)
      for (size_t k = 0; k < 4; ++k) {
        const size_t c = cc[4 * f + k];
        const double v = number(fields, c);
        if (v != std::floor(v) || v < 0 || v > 1023)
          in.fail(field(c) + ": " + telegrasp::quoted(fields[c]) + " is not a raw count; expected an integer 0..1023");
        fr.raw[f][k] = static_cast<int>(v);
      }
    fr.glove.reserve(cg.size());
    for (const size_t c : cg) fr.glove.push_back(number(fields, c));
    frames_.push_back(std::move(fr));
  }
  if (frames_.empty()) throw CsvError(in.file() + ": no samples after the header line; expected at least one row");
}

long TactileCsvSource::frame_at(double t_s) const noexcept {
  const auto it = std::upper_bound(frames_.begin(), frames_.end(), t_s, [](double t, const TactileCsvFrame& f) { return t < f.t_s; });
  return static_cast<long>(it - frames_.begin()) - 1;
}

}  // namespace telegrasp
