// The one way a command writes an output file (--output, --report, --labels, --junit, golden files,
// calibration YAML, operator CSV, the session summary): never a partial file, never a silent failure,
// never one of the command's own inputs.
//
// A regular file (or a path that does not exist yet) is written to a temporary name beside it
// (".NAME.tmp-XXXXXX" in the same directory), every write, the flush to the disk and the close
// checked, then renamed into place; on any failure the temporary file is removed and the target is left
// as it was. A target that exists and is not a regular file (a character device such as /dev/null or
// /dev/full, a FIFO, a socket), the process's own descriptor (/dev/stdout, /dev/stderr, /dev/fd/N,
// /proc/self/fd/N: written through that descriptor, sharing its offset) or another symbolic link under
// /dev or /proc is never renamed over: it is written directly, every write still checked. Any other
// symbolic link to a regular file keeps being a link: its target is the file replaced.
#pragma once

#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace telegrasp {

/// An output that could not be written (a runtime fault: the command exits 1). The message names the
/// file and the OS error: "out.csv: cannot write: No space left on device".
class OutputFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An output path that cannot be one (bad input: the command exits 2): a directory, a path whose
/// directory does not exist, or one of the command's own inputs. Derives from std::invalid_argument.
class OutputPathError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// How write_output_file treats an existing regular target.
enum class OutputReplace {
  kReplace,    ///< an existing file is replaced (atomically, by rename)
  kNoReplace,  ///< an existing file is an error (OutputPathError), also when it appears while writing
};

/// Checks, before any work is done, that `path` can be an output: not a directory, its directory
/// exists. `flag` names the option in the message ("--output out/x.csv: no directory 'out'").
/// Throws OutputPathError.
void check_output_path(const std::filesystem::path& path, std::string_view flag);

/// True when both paths name the same existing regular file (same device and inode, whatever the
/// names: links, "./", symbolic links).
bool same_regular_file(const std::filesystem::path& a, const std::filesystem::path& b);

/// Refuses an output that is one of the command's inputs (same device and inode): throws
/// OutputPathError naming both options, e.g. "--output rec.csv is the --input file (rec.csv): a command
/// never writes to its own input; choose another --output".
void refuse_output_onto_input(const std::filesystem::path& output, std::string_view output_flag, const std::filesystem::path& input,
                              std::string_view input_flag);

/// Refuses two outputs of one command that are the same file (the same existing regular file, or the
/// same new path however written): the second would replace the first. Devices (/dev/null) may repeat.
void refuse_same_output(const std::filesystem::path& a, std::string_view a_flag, const std::filesystem::path& b, std::string_view b_flag);

/// Writes `content` to `path` as described at the top of this file. Throws OutputFileError (a failed
/// create, write, sync, close or rename; nothing partial left behind) or OutputPathError (see
/// check_output_path; an existing file with OutputReplace::kNoReplace).
void write_output_file(const std::filesystem::path& path, std::string_view content, OutputReplace replace = OutputReplace::kReplace);

/// An output built piecewise: write into stream(), then commit() writes it all with write_output_file.
/// Nothing reaches the file system before commit(); an OutputFile destroyed without commit() writes nothing.
class OutputFile {
 public:
  explicit OutputFile(std::filesystem::path path, OutputReplace replace = OutputReplace::kReplace)
      : path_(std::move(path)), replace_(replace) {}
  std::ostream& stream() { return text_; }
  const std::filesystem::path& path() const { return path_; }
  /// Writes what was streamed. Throws as write_output_file.
  void commit();

 private:
  std::filesystem::path path_;
  OutputReplace replace_;
  std::ostringstream text_;
};

}  // namespace telegrasp
