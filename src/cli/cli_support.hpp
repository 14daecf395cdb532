// What every telegrasp command shares: the bad-input exception, loading --robot, parsing actuator and
// joint values, and the guard that turns bad input into one "error:" line and exit status 2.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "commands.hpp"
#include "telegrasp/model/hand_model.hpp"

namespace telegrasp::cli {

/// Bad input: the message goes to stderr as one "error:" line and the command exits 2.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The hand named by --robot / --actuation / --hand-length / --package-path.
HandModel load_hand(const RobotArgs& robot, bool load_meshes = true);
/// Why `text` is not a finite decimal number (empty when it is one, stored in `value`). The rules of
/// every number the command line reads (options, --actuators lists, CSV cells): surrounding spaces and
/// tabs are ignored, one leading '+' is allowed; decimal notation only (no hexadecimal floats, no
/// "nan"/"inf"); every finite double is accepted, subnormals included, and a value below the smallest
/// subnormal rounds to zero; a magnitude above the largest double (1e400) is refused. The problem
/// quotes the text with telegrasp::quoted().
std::string number_problem(std::string_view text, double& value);
/// The same for a decimal integer: digits with an optional sign ('-' not for an unsigned target), no
/// exponent, fraction or base prefix, inside the type's range.
std::string integer_problem(std::string_view text, long long& value);
std::string unsigned_problem(std::string_view text, unsigned long long& value);
/// A finite decimal number (number_problem's rules), or InputError "<what>: <problem>".
double parse_number(const std::string& text, const std::string& what);
std::vector<std::string> split(const std::string& s, char sep);
/// One value per actuator, comma-separated, in the hand's order; inside the limits when check_limits.
Eigen::VectorXd parse_actuators(const HandModel& m, const std::string& text, const std::string& flag, bool check_limits = true);
/// Joint vector from name=value,... (rad or m) inside the joint limits; unnamed joints take
/// HandModel::default_joints().
Eigen::VectorXd parse_joints(const HandModel& m, const std::string& text, const std::string& flag);
/// An error message as the one line stderr gets: control characters and bytes that are not UTF-8
/// written \xHH (a newline in a message cannot start a second line), cut at max_bytes ("..." marks the
/// cut). The backstop under every message; a bad value itself is quoted with telegrasp::quoted().
std::string error_line(std::string_view msg, size_t max_bytes = 1000);
/// Refuses an output onto any file the hand was read from — its actuation file, URDF and meshes, also
/// when --robot named a bundled hand (OutputPathError naming `flag` and the file).
void refuse_output_onto_hand(const std::filesystem::path& output, std::string_view flag, const HandModel& hand);
/// Runs body; bad input of any kind (InputError, ModelError, CSV, calibration, invalid_argument) → one
/// "error:" line (error_line), exit 2; a DriverError (a device fault) or an OutputFileError (a write that
/// failed: a full disk, /dev/full) → one "error:" line, exit 1.
int run_guarded(const std::function<int()>& body);

}  // namespace telegrasp::cli
