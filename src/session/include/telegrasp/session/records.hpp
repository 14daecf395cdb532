// The session log's record schema (docs/session_log.md), defined once: the format name, every record
// kind, field and enumerated value as a named constant, and one typed struct per record kind with its
// JSON conversion (nlohmann's to_json / from_json, found by ADL). The service's recorder builds these
// structs and writes `nlohmann::json(record)`; the readers (`telegrasp validate`, its report, the tests)
// convert records back with read_record, which names SOURCE:LINE and the field when a record is bad.
//
// Reading checks presence and JSON types, not meaning (limits, hands, ranges are the validator's):
// - every field listed as required must be present (else "KIND.FIELD: missing");
// - every field present must have its type (else "KIND.FIELD: expected …"); a number field written
//   by the service may hold null, which JSON uses for a non-finite value (read back as NaN);
// - unknown fields are ignored (forward compatible), and optional fields default when absent.
// Writing produces exactly the fields and JSON types the service has always written: a log written
// before this schema existed reads back into the same records and writes back byte for byte.
#pragma once

#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "telegrasp/session/session_log.hpp"

namespace telegrasp {

/// The header's "format" value.
extern const char* const kSessionFormat;

/// The record kinds (the "k" field).
namespace record_kind {
extern const char* const kHeader;
extern const char* const kTick;
extern const char* const kSample;
extern const char* const kIntent;
extern const char* const kPlan;
extern const char* const kFeedback;
extern const char* const kHold;
extern const char* const kHoldCheck;
extern const char* const kEvent;
extern const char* const kSummary;
}  // namespace record_kind

/// The field names, shared by the kinds that have them.
namespace record_field {
extern const char* const kKind;  ///< every record
extern const char* const kTime;  ///< every record but header and summary: s since the session started
// header
extern const char* const kFormat;
extern const char* const kHand;
extern const char* const kActuation;
extern const char* const kRateHz;
extern const char* const kMarginM;
extern const char* const kOperator;
extern const char* const kGripper;
extern const char* const kObjects;
extern const char* const kStartedUtc;
extern const char* const kConfig;
// header.objects[i] and its pose
extern const char* const kName;
extern const char* const kShape;
extern const char* const kRadius;
extern const char* const kLength;
extern const char* const kSize;
extern const char* const kMass;
extern const char* const kPoseBO;    ///< "X_BO"
extern const char* const kPosition;  ///< "p"
extern const char* const kRotation;  ///< "R"
// tick
extern const char* const kActuators;  ///< "a" (also hold)
extern const char* const kTarget;
extern const char* const kMeasured;
extern const char* const kMode;  ///< also intent
extern const char* const kState;
extern const char* const kClearanceM;
extern const char* const kGrasping;
extern const char* const kAreaHat;
extern const char* const kAreaRate;
extern const char* const kDHat;
extern const char* const kWorkUs;
// sample
extern const char* const kSeq;
extern const char* const kTickIndex;  ///< "i"
extern const char* const kTips;
extern const char* const kGlove;
// intent
extern const char* const kEvent;
// plan
extern const char* const kFromMode;
extern const char* const kToMode;
extern const char* const kFrom;
extern const char* const kGoal;
extern const char* const kStatus;
extern const char* const kReason;  ///< also hold_check
extern const char* const kWaypoints;
extern const char* const kTimesS;
extern const char* const kMinClearanceM;
extern const char* const kPlanningS;
// feedback
extern const char* const kForces;
extern const char* const kVibration;
// hold, hold_check
extern const char* const kObject;
extern const char* const kGrasp;
extern const char* const kActive;
extern const char* const kHeld;
extern const char* const kSlipM;
extern const char* const kRotationRad;
// event
extern const char* const kWhat;
extern const char* const kDetail;
}  // namespace record_field

/// Enumerated field values.
namespace record_value {
extern const char* const kNoMode;           ///< tick.mode, plan.from_mode/to_mode: no mode ("none")
extern const char* const kStateTransition;  ///< tick.state while a plan streams (the pipeline's name for it)
extern const char* const kPlanSolved;       ///< plan.status
extern const char* const kPlanRefused;
extern const char* const kGraspStart;  ///< intent.event
extern const char* const kGraspEnd;
extern const char* const kShapeCylinder;  ///< header.objects[i].shape
extern const char* const kShapeSphere;
extern const char* const kShapeBox;
extern const char* const kShapeMesh;
}  // namespace record_value

/// A record that does not follow the schema: the message is "KIND.FIELD: why" (read_record adds where).
class SessionRecordError : public SessionLogError {
 public:
  SessionRecordError(const std::string& field, const std::string& why) : SessionLogError(field + ": " + why), field_(field) {}
  const std::string& field() const { return field_; }  ///< "kind.field[index]…"

 private:
  std::string field_;
};

// ---- the records ----
// "req" fields must be present when read; "opt" ones may be absent (the default stands). The writer
// writes every field. Number fields marked "nullable" may hold null (a non-finite value, read as NaN).

/// A pose {"p": [3], "R": [9, row-major]}.
struct RecordPose {
  std::array<double, 3> p{};                           ///< req
  std::array<double, 9> R{1, 0, 0, 0, 1, 0, 0, 0, 1};  ///< req
};

/// One of the header's task objects.
struct SessionObject {
  std::string name;                           ///< req
  std::optional<std::string> shape;           ///< opt: cylinder | sphere | box | mesh; absent for a compound object
  std::optional<double> radius, length;       ///< opt: cylinder (radius, length), sphere (radius)
  std::optional<std::array<double, 3>> size;  ///< opt: box
  double mass = 0.0;                          ///< req, kg
  RecordPose X_BO;                            ///< req: the object in the hand's base frame
};

struct HeaderRecord {
  std::string format = kSessionFormat;   ///< req; must be kSessionFormat
  std::optional<std::string> hand;       ///< a bundled hand name …
  std::optional<std::string> actuation;  ///< … or the path of its actuation file (one of the two is required)
  double rate_hz = 0.0;                  ///< req
  double margin_m = 0.0;                 ///< req
  std::string operator_device;           ///< req ("operator")
  std::optional<std::string> gripper;    ///< opt
  std::vector<SessionObject> objects;    ///< req (may be empty)
  std::string started_utc;               ///< req
  std::optional<std::string> config;     ///< opt: where the configuration came from
};

struct TickRecord {
  double t = 0.0;                 ///< req
  std::vector<double> a;          ///< req, nullable entries: the command
  std::vector<double> target;     ///< req, nullable entries: the mapper's target
  std::vector<double> measured;   ///< req, nullable entries ([] when the hand reported nothing)
  std::string mode;               ///< req: the hand's mode name or record_value::kNoMode
  std::string state;              ///< req: the supervisor's state (tracking, transition, blending, frozen, halted)
  double clearance_m = 0.0;       ///< req, nullable: exact clearance of the command
  bool grasping = false;          ///< req
  double area_hat = 0.0;          ///< req, nullable
  double area_rate = 0.0;         ///< req, nullable
  std::array<double, 4> d_hat{};  ///< req, nullable entries
  double work_us = 0.0;           ///< req, nullable: the previous tick's work
  /// opt: the tick's number, 0 at the first tick and one more each tick; a gap means records were lost
  /// (absent in logs written before it existed).
  std::optional<std::uint64_t> index;
};

struct SampleRecord {
  double t = 0.0;                                          ///< req
  std::uint64_t seq = 0;                                   ///< req
  std::vector<std::optional<std::array<double, 3>>> tips;  ///< req: per operator finger, null when missing
  std::vector<double> glove;                               ///< req, nullable entries ([] without a glove)
};

struct IntentRecord {
  double t = 0.0;     ///< req
  std::string event;  ///< req: record_value::kGraspStart or kGraspEnd
  std::string mode;   ///< req
};

struct PlanRecord {
  double t = 0.0;                              ///< req
  std::string from_mode, to_mode;              ///< req
  std::vector<double> from, goal;              ///< opt, nullable entries
  std::string status;                          ///< req: record_value::kPlanSolved or kPlanRefused
  std::string reason;                          ///< req
  std::vector<std::vector<double>> waypoints;  ///< req when solved, nullable entries
  std::vector<double> times_s;                 ///< req when solved, nullable entries: from t; the last is the duration
  double min_clearance_m = 0.0;                ///< req when solved, nullable (NaN when absent)
  double planning_s = 0.0;                     ///< req when solved, nullable (NaN when absent)
  bool solved() const;
};

struct FeedbackRecord {
  double t = 0.0;                             ///< req
  std::vector<std::array<double, 3>> forces;  ///< req, nullable entries: per operator finger, N
  std::vector<int> vibration;                 ///< req: per operator finger
};

struct HoldRecord {
  double t = 0.0;         ///< req
  std::string object;     ///< req: a header object's name
  std::string grasp;      ///< req
  bool active = false;    ///< req: true starts a hold at t, false ends it
  std::vector<double> a;  ///< req, nullable entries: the command at the start ([] at the end)
};

struct HoldCheckRecord {
  double t = 0.0;             ///< req
  std::string object, grasp;  ///< req
  bool held = false;          ///< req
  double slip_m = 0.0;        ///< req, nullable
  double rotation_rad = 0.0;  ///< req, nullable
  std::string reason;         ///< req
};

struct EventRecord {
  double t = 0.0;      ///< req
  std::string what;    ///< req
  std::string detail;  ///< req
};

/// The run's summary: free-form (the service's own figures, docs/service.md); only "k" is the schema's.
struct SummaryRecord {
  nlohmann::json fields = nlohmann::json::object();  ///< everything but "k"
};

void to_json(nlohmann::json& j, const RecordPose& r);
void to_json(nlohmann::json& j, const SessionObject& r);
void to_json(nlohmann::json& j, const HeaderRecord& r);
void from_json(const nlohmann::json& j, HeaderRecord& r);
void to_json(nlohmann::json& j, const TickRecord& r);
void from_json(const nlohmann::json& j, TickRecord& r);
void to_json(nlohmann::json& j, const SampleRecord& r);
void from_json(const nlohmann::json& j, SampleRecord& r);
void to_json(nlohmann::json& j, const IntentRecord& r);
void from_json(const nlohmann::json& j, IntentRecord& r);
void to_json(nlohmann::json& j, const PlanRecord& r);
void from_json(const nlohmann::json& j, PlanRecord& r);
void to_json(nlohmann::json& j, const FeedbackRecord& r);
void from_json(const nlohmann::json& j, FeedbackRecord& r);
void to_json(nlohmann::json& j, const HoldRecord& r);
void from_json(const nlohmann::json& j, HoldRecord& r);
void to_json(nlohmann::json& j, const HoldCheckRecord& r);
void from_json(const nlohmann::json& j, HoldCheckRecord& r);
void to_json(nlohmann::json& j, const EventRecord& r);
void from_json(const nlohmann::json& j, EventRecord& r);
void to_json(nlohmann::json& j, const SummaryRecord& r);
void from_json(const nlohmann::json& j, SummaryRecord& r);

/// "KIND.FIELD": how errors name a field (FIELD may carry indices and sub-fields: "objects[0].X_BO").
std::string field_path(const std::string& kind, const std::string& field);
/// A record's kind ("k"), or nullptr when it is not an object with a string "k".
const std::string* record_kind_of(const nlohmann::json& record);

/// Converts one record, naming where it is ("FILE:LINE") in the error: SessionLogError
/// "WHERE: KIND.FIELD: why" (or "WHERE: a KIND record expected, got …" for another kind).
template <class Record>
Record read_record(const nlohmann::json& record, const std::string& where) {
  try {
    return record.get<Record>();
  } catch (const SessionRecordError& e) {
    throw SessionLogError(where + ": " + e.what());
  }
}

}  // namespace telegrasp
