// The session log's record schema: the names (the only place they are spelled) and the JSON conversion
// of each record kind, with presence and type checks on reading.
#include "telegrasp/session/records.hpp"

#include <limits>
#include <type_traits>

namespace telegrasp {

using nlohmann::json;

const char* const kSessionFormat = "telegrasp-session/1";

namespace record_kind {
const char* const kHeader = "header";
const char* const kTick = "tick";
const char* const kSample = "sample";
const char* const kIntent = "intent";
const char* const kPlan = "plan";
const char* const kFeedback = "feedback";
const char* const kHold = "hold";
const char* const kHoldCheck = "hold_check";
const char* const kEvent = "event";
const char* const kSummary = "summary";
}  // namespace record_kind

namespace record_field {
const char* const kKind = "k";
const char* const kTime = "t";
const char* const kFormat = "format";
const char* const kHand = "hand";
const char* const kActuation = "actuation";
const char* const kRateHz = "rate_hz";
const char* const kMarginM = "margin_m";
const char* const kOperator = "operator";
const char* const kGripper = "gripper";
const char* const kObjects = "objects";
const char* const kStartedUtc = "started_utc";
const char* const kConfig = "config";
const char* const kName = "name";
const char* const kShape = "shape";
const char* const kRadius = "radius";
const char* const kLength = "length";
const char* const kSize = "size";
const char* const kMass = "mass";
const char* const kPoseBO = "X_BO";
const char* const kPosition = "p";
const char* const kRotation = "R";
const char* const kActuators = "a";
const char* const kTarget = "target";
const char* const kMeasured = "measured";
const char* const kMode = "mode";
const char* const kState = "state";
const char* const kClearanceM = "clearance_m";
const char* const kGrasping = "grasping";
const char* const kAreaHat = "area_hat";
const char* const kAreaRate = "area_rate";
const char* const kDHat = "d_hat";
const char* const kWorkUs = "work_us";
const char* const kSeq = "seq";
const char* const kTickIndex = "i";
const char* const kTips = "tips";
const char* const kGlove = "glove";
const char* const kEvent = "event";
const char* const kFromMode = "from_mode";
const char* const kToMode = "to_mode";
const char* const kFrom = "from";
const char* const kGoal = "goal";
const char* const kStatus = "status";
const char* const kReason = "reason";
const char* const kWaypoints = "waypoints";
const char* const kTimesS = "times_s";
const char* const kMinClearanceM = "min_clearance_m";
const char* const kPlanningS = "planning_s";
const char* const kForces = "forces";
const char* const kVibration = "vibration";
const char* const kObject = "object";
const char* const kGrasp = "grasp";
const char* const kActive = "active";
const char* const kHeld = "held";
const char* const kSlipM = "slip_m";
const char* const kRotationRad = "rotation_rad";
const char* const kWhat = "what";
const char* const kDetail = "detail";
}  // namespace record_field

namespace record_value {
const char* const kNoMode = "none";
const char* const kStateTransition = "transition";
const char* const kPlanSolved = "solved";
const char* const kPlanRefused = "refused";
const char* const kGraspStart = "grasp_start";
const char* const kGraspEnd = "grasp_end";
const char* const kShapeCylinder = "cylinder";
const char* const kShapeSphere = "sphere";
const char* const kShapeBox = "box";
const char* const kShapeMesh = "mesh";
}  // namespace record_value

namespace f = record_field;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string indexed(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

// Value conversions. `path` names the value in errors ("tick.a[2]"): a string, or a callable giving it
// (so that the name is only built for an error: a 60 s log has some 10 million values).
template <class Path>
std::string name_of(const Path& path) {
  if constexpr (std::is_invocable_v<const Path&>) return path();
  else return std::string(path);
}
template <class Path>
double number(const json& v, const Path& path) {
  if (!v.is_number()) throw SessionRecordError(name_of(path), "expected a number");
  return v.get<double>();
}
// A number the writer may have written as null (JSON's spelling of a non-finite double).
template <class Path>
double nullable(const json& v, const Path& path) {
  if (v.is_null()) return kNaN;
  if (!v.is_number()) throw SessionRecordError(name_of(path), "expected a number (or null)");
  return v.get<double>();
}
template <class Path>
std::string text(const json& v, const Path& path) {
  if (!v.is_string()) throw SessionRecordError(name_of(path), "expected a string");
  return v.get<std::string>();
}
template <class Path>
bool boolean(const json& v, const Path& path) {
  if (!v.is_boolean()) throw SessionRecordError(name_of(path), "expected true or false");
  return v.get<bool>();
}
template <class Path>
std::vector<double> nullables(const json& v, const Path& path) {
  if (!v.is_array()) throw SessionRecordError(name_of(path), "expected an array of numbers");
  std::vector<double> out(v.size());
  for (std::size_t k = 0; k < v.size(); ++k) out[k] = nullable(v[k], [&] { return indexed(name_of(path), k); });
  return out;
}
template <std::size_t N, class Path>
std::array<double, N> fixed(const json& v, const Path& path, bool allow_null) {
  if (!v.is_array() || v.size() != N) throw SessionRecordError(name_of(path), "expected " + std::to_string(N) + " numbers");
  std::array<double, N> out{};
  for (std::size_t k = 0; k < N; ++k) {
    auto at = [&] { return indexed(name_of(path), k); };
    out[k] = allow_null ? nullable(v[k], at) : number(v[k], at);
  }
  return out;
}

// The fields of one record of a known kind.
class Fields {
 public:
  Fields(const json& j, const char* kind) : j_(j), kind_(kind) {
    if (!j.is_object()) throw SessionRecordError(kind, "expected a JSON object");
    const std::string* k = record_kind_of(j);
    if (k == nullptr || *k != kind)
      throw SessionRecordError(kind,
                               std::string("expected a \"") + kind + "\" record, got " + (k ? "\"" + *k + "\"" : std::string("no kind")));
  }
  std::string path(const char* field) const { return field_path(kind_, field); }
  const json* find(const char* field) const {
    const auto it = j_.find(field);
    return it == j_.end() ? nullptr : &*it;
  }
  const json& need(const char* field) const {
    if (const json* v = find(field)) return *v;
    throw SessionRecordError(path(field), "missing");
  }
  // The field's path, built when an error needs it.
  auto lazy(const char* field) const {
    return [this, field] { return path(field); };
  }
  double number(const char* field) const { return telegrasp::number(need(field), lazy(field)); }
  double nullable(const char* field) const { return telegrasp::nullable(need(field), lazy(field)); }
  std::string text(const char* field) const { return telegrasp::text(need(field), lazy(field)); }
  bool boolean(const char* field) const { return telegrasp::boolean(need(field), lazy(field)); }
  std::vector<double> nullables(const char* field) const { return telegrasp::nullables(need(field), lazy(field)); }
  template <std::size_t N>
  std::array<double, N> fixed(const char* field, bool allow_null) const {
    return telegrasp::fixed<N>(need(field), lazy(field), allow_null);
  }
  std::optional<std::string> opt_text(const char* field) const {
    const json* v = find(field);
    return v ? std::optional<std::string>(telegrasp::text(*v, lazy(field))) : std::nullopt;
  }
  double time() const { return number(f::kTime); }

 private:
  const json& j_;
  const char* kind_;
};

json pose_json(const RecordPose& X) { return {{f::kPosition, X.p}, {f::kRotation, X.R}}; }

RecordPose read_pose(const json& v, const std::string& path) {
  if (!v.is_object()) throw SessionRecordError(path, "expected {\"p\": [3], \"R\": [9]}");
  RecordPose X;
  const auto p = v.find(f::kPosition);
  if (p == v.end()) throw SessionRecordError(path + "." + f::kPosition, "missing");
  X.p = fixed<3>(*p, path + "." + f::kPosition, false);
  const auto R = v.find(f::kRotation);
  if (R == v.end()) throw SessionRecordError(path + "." + f::kRotation, "missing");
  if (!R->is_array() || R->size() != 9) throw SessionRecordError(path + "." + f::kRotation, "expected 9 numbers (row-major)");
  X.R = fixed<9>(*R, path + "." + f::kRotation, false);
  return X;
}

SessionObject read_object(const json& v, const std::string& path) {
  if (!v.is_object()) throw SessionRecordError(path, "expected an object");
  auto field = [&](const char* name) -> const json* {
    const auto it = v.find(name);
    return it == v.end() ? nullptr : &*it;
  };
  auto at = [&](const char* name) { return path + "." + name; };
  auto need = [&](const char* name) -> const json& {
    if (const json* x = field(name)) return *x;
    throw SessionRecordError(at(name), "missing");
  };
  SessionObject o;
  o.name = text(need(f::kName), at(f::kName));
  if (const json* s = field(f::kShape)) o.shape = text(*s, at(f::kShape));
  if (const json* x = field(f::kRadius)) o.radius = number(*x, at(f::kRadius));
  if (const json* x = field(f::kLength)) o.length = number(*x, at(f::kLength));
  if (const json* x = field(f::kSize)) o.size = fixed<3>(*x, at(f::kSize), false);
  o.mass = number(need(f::kMass), at(f::kMass));
  o.X_BO = read_pose(need(f::kPoseBO), at(f::kPoseBO));
  return o;
}

}  // namespace

std::string field_path(const std::string& kind, const std::string& field) { return kind + "." + field; }

const std::string* record_kind_of(const json& record) {
  if (!record.is_object()) return nullptr;
  const auto k = record.find(f::kKind);
  if (k == record.end() || !k->is_string()) return nullptr;
  return &k->get_ref<const std::string&>();
}

bool PlanRecord::solved() const { return status == record_value::kPlanSolved; }

// ---- pose, objects, header ----

void to_json(json& j, const RecordPose& r) { j = pose_json(r); }

void to_json(json& j, const SessionObject& r) {
  j = {{f::kName, r.name}, {f::kMass, r.mass}, {f::kPoseBO, pose_json(r.X_BO)}};
  if (r.shape) j[f::kShape] = *r.shape;
  if (r.radius) j[f::kRadius] = *r.radius;
  if (r.length) j[f::kLength] = *r.length;
  if (r.size) j[f::kSize] = *r.size;
}

void to_json(json& j, const HeaderRecord& r) {
  json objects = json::array();
  for (const SessionObject& o : r.objects) objects.push_back(o);
  j = {{f::kKind, record_kind::kHeader},  {f::kFormat, r.format}, {f::kRateHz, r.rate_hz},        {f::kMarginM, r.margin_m},
       {f::kOperator, r.operator_device}, {f::kObjects, objects}, {f::kStartedUtc, r.started_utc}};
  if (r.hand) j[f::kHand] = *r.hand;
  if (r.actuation) j[f::kActuation] = *r.actuation;
  if (r.gripper) j[f::kGripper] = *r.gripper;
  if (r.config) j[f::kConfig] = *r.config;
}

void from_json(const json& j, HeaderRecord& r) {
  const Fields in(j, record_kind::kHeader);
  r.format = in.text(f::kFormat);
  if (r.format != kSessionFormat) throw SessionRecordError(in.path(f::kFormat), std::string("expected \"") + kSessionFormat + "\"");
  r.hand = in.opt_text(f::kHand);
  r.actuation = in.opt_text(f::kActuation);
  if (!r.hand && !r.actuation)
    throw SessionRecordError(in.path(f::kHand), std::string("expected a bundled hand name (or \"") + f::kActuation + "\": path)");
  r.rate_hz = in.number(f::kRateHz);
  r.margin_m = in.number(f::kMarginM);
  r.operator_device = in.text(f::kOperator);
  r.gripper = in.opt_text(f::kGripper);
  r.config = in.opt_text(f::kConfig);
  r.started_utc = in.text(f::kStartedUtc);
  const json& objects = in.need(f::kObjects);
  if (!objects.is_array()) throw SessionRecordError(in.path(f::kObjects), "expected an array");
  r.objects.clear();
  for (std::size_t k = 0; k < objects.size(); ++k) r.objects.push_back(read_object(objects[k], indexed(in.path(f::kObjects), k)));
}

// ---- tick, sample, intent ----

void to_json(json& j, const TickRecord& r) {
  j = {{f::kKind, record_kind::kTick}, {f::kTime, r.t},           {f::kActuators, r.a},        {f::kTarget, r.target},
       {f::kMeasured, r.measured},     {f::kMode, r.mode},        {f::kState, r.state},        {f::kClearanceM, r.clearance_m},
       {f::kGrasping, r.grasping},     {f::kAreaHat, r.area_hat}, {f::kAreaRate, r.area_rate}, {f::kDHat, r.d_hat},
       {f::kWorkUs, r.work_us}};
  if (r.index) j[f::kTickIndex] = *r.index;
}

void from_json(const json& j, TickRecord& r) {
  const Fields in(j, record_kind::kTick);
  r.t = in.time();
  r.a = in.nullables(f::kActuators);
  r.target = in.nullables(f::kTarget);
  r.measured = in.nullables(f::kMeasured);
  r.mode = in.text(f::kMode);
  r.state = in.text(f::kState);
  r.clearance_m = in.nullable(f::kClearanceM);
  r.grasping = in.boolean(f::kGrasping);
  r.area_hat = in.nullable(f::kAreaHat);
  r.area_rate = in.nullable(f::kAreaRate);
  r.d_hat = in.fixed<4>(f::kDHat, true);
  r.work_us = in.nullable(f::kWorkUs);
  r.index.reset();
  if (const json* i = in.find(f::kTickIndex)) {
    if (!i->is_number_unsigned() && !(i->is_number_integer() && i->get<std::int64_t>() >= 0))
      throw SessionRecordError(in.path(f::kTickIndex), "expected a non-negative integer");
    r.index = i->get<std::uint64_t>();
  }
}

void to_json(json& j, const SampleRecord& r) {
  json tips = json::array();
  for (const auto& tip : r.tips) tips.push_back(tip ? json(*tip) : json(nullptr));
  j = {{f::kKind, record_kind::kSample}, {f::kTime, r.t}, {f::kSeq, r.seq}, {f::kTips, tips}, {f::kGlove, r.glove}};
}

void from_json(const json& j, SampleRecord& r) {
  const Fields in(j, record_kind::kSample);
  r.t = in.time();
  const json& seq = in.need(f::kSeq);
  if (!seq.is_number_unsigned() && !(seq.is_number_integer() && seq.get<std::int64_t>() >= 0))
    throw SessionRecordError(in.path(f::kSeq), "expected a non-negative integer");
  r.seq = seq.get<std::uint64_t>();
  const json& tips = in.need(f::kTips);
  if (!tips.is_array()) throw SessionRecordError(in.path(f::kTips), "expected an array of [x, y, z] (or null)");
  r.tips.clear();
  for (std::size_t k = 0; k < tips.size(); ++k) {
    if (tips[k].is_null()) r.tips.emplace_back(std::nullopt);
    else
      r.tips.emplace_back(fixed<3>(
          tips[k], [&] { return indexed(in.path(f::kTips), k); }, true));
  }
  r.glove = in.nullables(f::kGlove);
}

void to_json(json& j, const IntentRecord& r) {
  j = {{f::kKind, record_kind::kIntent}, {f::kTime, r.t}, {f::kEvent, r.event}, {f::kMode, r.mode}};
}

void from_json(const json& j, IntentRecord& r) {
  const Fields in(j, record_kind::kIntent);
  r.t = in.time();
  r.event = in.text(f::kEvent);
  r.mode = in.text(f::kMode);
}

// ---- plan, feedback ----

void to_json(json& j, const PlanRecord& r) {
  j = {{f::kKind, record_kind::kPlan},
       {f::kTime, r.t},
       {f::kFromMode, r.from_mode},
       {f::kToMode, r.to_mode},
       {f::kFrom, r.from},
       {f::kGoal, r.goal},
       {f::kStatus, r.status},
       {f::kReason, r.reason},
       {f::kWaypoints, r.waypoints},
       {f::kTimesS, r.times_s},
       {f::kMinClearanceM, r.min_clearance_m},
       {f::kPlanningS, r.planning_s}};
}

void from_json(const json& j, PlanRecord& r) {
  const Fields in(j, record_kind::kPlan);
  r.t = in.time();
  r.from_mode = in.text(f::kFromMode);
  r.to_mode = in.text(f::kToMode);
  r.status = in.text(f::kStatus);
  if (r.status != record_value::kPlanSolved && r.status != record_value::kPlanRefused)
    throw SessionRecordError(in.path(f::kStatus),
                             std::string("expected \"") + record_value::kPlanSolved + "\" or \"" + record_value::kPlanRefused + "\"");
  r.reason = in.text(f::kReason);
  r.from = in.find(f::kFrom) ? in.nullables(f::kFrom) : std::vector<double>{};
  r.goal = in.find(f::kGoal) ? in.nullables(f::kGoal) : std::vector<double>{};
  // A solved plan carries its trajectory; a refused one may leave it out.
  const bool need = r.solved();
  r.waypoints.clear();
  if (need || in.find(f::kWaypoints)) {
    const json& wp = in.need(f::kWaypoints);
    if (!wp.is_array()) throw SessionRecordError(in.path(f::kWaypoints), "expected an array of actuator vectors");
    for (std::size_t k = 0; k < wp.size(); ++k) r.waypoints.push_back(nullables(wp[k], [&] { return indexed(in.path(f::kWaypoints), k); }));
  }
  r.times_s = need || in.find(f::kTimesS) ? in.nullables(f::kTimesS) : std::vector<double>{};
  r.min_clearance_m = need || in.find(f::kMinClearanceM) ? in.nullable(f::kMinClearanceM) : kNaN;
  r.planning_s = need || in.find(f::kPlanningS) ? in.nullable(f::kPlanningS) : kNaN;
}

void to_json(json& j, const FeedbackRecord& r) {
  j = {{f::kKind, record_kind::kFeedback}, {f::kTime, r.t}, {f::kForces, r.forces}, {f::kVibration, r.vibration}};
}

void from_json(const json& j, FeedbackRecord& r) {
  const Fields in(j, record_kind::kFeedback);
  r.t = in.time();
  const json& forces = in.need(f::kForces);
  if (!forces.is_array()) throw SessionRecordError(in.path(f::kForces), "expected an array of [fx, fy, fz]");
  r.forces.clear();
  for (std::size_t k = 0; k < forces.size(); ++k)
    r.forces.push_back(fixed<3>(
        forces[k], [&] { return indexed(in.path(f::kForces), k); }, true));
  const json& vib = in.need(f::kVibration);
  if (!vib.is_array()) throw SessionRecordError(in.path(f::kVibration), "expected an array of integers");
  r.vibration.clear();
  for (std::size_t k = 0; k < vib.size(); ++k) {
    if (!vib[k].is_number_integer()) throw SessionRecordError(indexed(in.path(f::kVibration), k), "expected an integer");
    r.vibration.push_back(vib[k].get<int>());
  }
}

// ---- hold, hold_check, event, summary ----

void to_json(json& j, const HoldRecord& r) {
  j = {{f::kKind, record_kind::kHold}, {f::kTime, r.t},        {f::kObject, r.object},
       {f::kGrasp, r.grasp},           {f::kActive, r.active}, {f::kActuators, r.a}};
}

void from_json(const json& j, HoldRecord& r) {
  const Fields in(j, record_kind::kHold);
  r.t = in.time();
  r.active = in.boolean(f::kActive);
  r.object = in.text(f::kObject);
  r.grasp = in.text(f::kGrasp);
  r.a = in.nullables(f::kActuators);
}

void to_json(json& j, const HoldCheckRecord& r) {
  j = {{f::kKind, record_kind::kHoldCheck},
       {f::kTime, r.t},
       {f::kObject, r.object},
       {f::kGrasp, r.grasp},
       {f::kHeld, r.held},
       {f::kSlipM, r.slip_m},
       {f::kRotationRad, r.rotation_rad},
       {f::kReason, r.reason}};
}

void from_json(const json& j, HoldCheckRecord& r) {
  const Fields in(j, record_kind::kHoldCheck);
  r.t = in.time();
  r.object = in.text(f::kObject);
  r.grasp = in.text(f::kGrasp);
  r.held = in.boolean(f::kHeld);
  r.slip_m = in.nullable(f::kSlipM);
  r.rotation_rad = in.nullable(f::kRotationRad);
  r.reason = in.text(f::kReason);
}

void to_json(json& j, const EventRecord& r) {
  j = {{f::kKind, record_kind::kEvent}, {f::kTime, r.t}, {f::kWhat, r.what}, {f::kDetail, r.detail}};
}

void from_json(const json& j, EventRecord& r) {
  const Fields in(j, record_kind::kEvent);
  r.t = in.time();
  r.what = in.text(f::kWhat);
  r.detail = in.text(f::kDetail);
}

void to_json(json& j, const SummaryRecord& r) {
  j = r.fields.is_object() ? r.fields : json::object();
  j[f::kKind] = record_kind::kSummary;
}

void from_json(const json& j, SummaryRecord& r) {
  const Fields in(j, record_kind::kSummary);
  r.fields = j;
  r.fields.erase(f::kKind);
}

}  // namespace telegrasp
