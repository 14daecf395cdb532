#include "telegrasp/util/output_file.hpp"

#include <fstream>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <vector>

#include "telegrasp/util/excerpt.hpp"

namespace telegrasp {
namespace fs = std::filesystem;

namespace {

// A path as a message shows it: printable, and long enough to recognise.
std::string shown(const fs::path& p) { return excerpt(p.string(), 240); }

std::string flagged(std::string_view flag, const fs::path& p) { return flag.empty() ? shown(p) : std::string(flag) + " " + shown(p); }

bool write_all(int fd, std::string_view data) {
  const char* p = data.data();
  std::size_t n = data.size();
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    if (w == 0) {
      errno = EIO;
      return false;
    }
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

// Under /dev or /proc: devices and the process's descriptors, written in place whatever they resolve to.
bool is_special_place(const fs::path& p) {
  std::error_code ec;
  const fs::path abs = fs::absolute(p, ec).lexically_normal();
  if (ec) return false;
  auto it = abs.begin();
  if (it == abs.end() || ++it == abs.end()) return false;  // the root, then the first component
  return *it == "dev" || *it == "proc";
}

// The mode a new file gets: 0666 less the umask. The umask is read from /proc/self/status (setting it
// to read it, as umask(2) forces, would race with any other thread creating a file meanwhile); only
// where /proc has no Umask line is it read that way, once.
mode_t new_file_mode() {
  static const mode_t mask = [] {
    std::ifstream status("/proc/self/status");
    for (std::string line; std::getline(status, line);)
      if (line.rfind("Umask:", 0) == 0) return static_cast<mode_t>(std::stoul(line.substr(6), nullptr, 8));
    const mode_t m = ::umask(0);
    ::umask(m);
    return m;
  }();
  return 0666 & ~mask;
}

// The process's own descriptor a path names (/dev/stdout, /dev/stderr, /dev/fd/N, /proc/self/fd/N),
// or -1. Written through that descriptor, so the output shares its offset with what the program
// prints there (a second open of a redirected stdout would start at offset 0 and overwrite it).
int own_descriptor(const fs::path& path) {
  const std::string p = path.lexically_normal().string();
  if (p == "/dev/stdout") return 1;
  if (p == "/dev/stderr") return 2;
  for (const std::string_view prefix : {std::string_view("/dev/fd/"), std::string_view("/proc/self/fd/")}) {
    if (p.rfind(prefix, 0) != 0) continue;
    const std::string n = p.substr(prefix.size());
    if (n.empty() || n.size() > 6 || n.find_first_not_of("0123456789") != std::string::npos) return -1;
    return std::stoi(n);
  }
  return -1;
}

// The target written in place (a device, a FIFO, /dev/stdout): every write and the close checked.
void write_in_place(const fs::path& path, std::string_view content) {
  if (const int own = own_descriptor(path); own >= 0 && ::fcntl(own, F_GETFD) != -1) {
    std::cout.flush();  // what the program printed before comes first
    std::fflush(stdout);
    if (!write_all(own, content)) throw OutputFileError(shown(path) + ": cannot write: " + std::strerror(errno));
    return;
  }
  const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) {
    const int e = errno;
    if (e == ENOENT || e == ENOTDIR) throw OutputPathError(shown(path) + ": cannot open for writing: " + std::strerror(e));
    throw OutputFileError(shown(path) + ": cannot open for writing: " + std::strerror(e));
  }
  const bool ok = write_all(fd, content);
  const int e = errno;
  const bool closed = ::close(fd) == 0;
  if (!ok) throw OutputFileError(shown(path) + ": cannot write: " + std::strerror(e));
  if (!closed) throw OutputFileError(shown(path) + ": cannot write (close): " + std::strerror(errno));
}

}  // namespace

void check_output_path(const fs::path& path, std::string_view flag) {
  if (path.empty()) throw OutputPathError(std::string(flag.empty() ? "output" : flag) + ": expected a file name, got an empty one");
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) throw OutputPathError(flagged(flag, path) + ": is a directory, expected a file to write");
    return;
  }
  struct stat lst {};
  if (::lstat(path.c_str(), &lst) == 0 && S_ISLNK(lst.st_mode))
    throw OutputPathError(flagged(flag, path) + ": is a symbolic link to nothing (a dangling link), expected a file to write");
  fs::path dir = path.parent_path();
  if (dir.empty()) dir = ".";
  struct stat dst {};
  if (::stat(dir.c_str(), &dst) != 0) throw OutputPathError(flagged(flag, path) + ": no directory " + quoted(dir.string(), 240));
  if (!S_ISDIR(dst.st_mode)) throw OutputPathError(flagged(flag, path) + ": " + quoted(dir.string(), 240) + " is not a directory");
}

bool same_regular_file(const fs::path& a, const fs::path& b) {
  struct stat sa {
  }, sb{};
  if (::stat(a.c_str(), &sa) != 0 || ::stat(b.c_str(), &sb) != 0) return false;
  return S_ISREG(sa.st_mode) && S_ISREG(sb.st_mode) && sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

void refuse_output_onto_input(const fs::path& output, std::string_view output_flag, const fs::path& input, std::string_view input_flag) {
  if (!same_regular_file(output, input)) return;
  throw OutputPathError(std::string(output_flag) + " " + shown(output) + " is the " + std::string(input_flag) + " file (" + shown(input) +
                        "): a command never writes to its own input; choose another " + std::string(output_flag));
}

void refuse_same_output(const fs::path& a, std::string_view a_flag, const fs::path& b, std::string_view b_flag) {
  bool same = same_regular_file(a, b);
  struct stat st {};
  if (!same && ::stat(a.c_str(), &st) != 0) {  // not there yet: the same name, however written
    std::error_code ea, eb;
    const fs::path ca = fs::weakly_canonical(a, ea), cb = fs::weakly_canonical(b, eb);
    same = !ea && !eb && ca == cb;
  }
  if (!same) return;
  throw OutputPathError(std::string(a_flag) + " " + shown(a) + " is the same file as " + std::string(b_flag) + " " + shown(b) +
                        ": the second would replace the first; give each its own file");
}

void write_output_file(const fs::path& path, std::string_view content, OutputReplace replace) {
  check_output_path(path, "");
  struct stat st {};
  const bool exists = ::stat(path.c_str(), &st) == 0;
  // In place: not a regular file, the process's own descriptor, or a link under /dev or /proc (whatever
  // a /dev/stdout-like link resolves to, it is not ours to replace). A new file under /dev/shm is a file.
  struct stat lnk {};
  const bool special_link = is_special_place(path) && ::lstat(path.c_str(), &lnk) == 0 && S_ISLNK(lnk.st_mode);
  if ((exists && !S_ISREG(st.st_mode)) || own_descriptor(path) >= 0 || special_link) return write_in_place(path, content);
  if (exists && replace == OutputReplace::kNoReplace)
    throw OutputPathError(shown(path) + ": already exists (nothing is overwritten: choose another name)");

  // A symbolic link stays one: the file it names is the one replaced.
  fs::path target = path;
  struct stat lst {};
  if (exists && ::lstat(path.c_str(), &lst) == 0 && S_ISLNK(lst.st_mode)) {
    std::error_code ec;
    target = fs::canonical(path, ec);
    if (ec) throw OutputFileError(shown(path) + ": cannot resolve the symbolic link: " + ec.message());
  }
  fs::path dir = target.parent_path();
  if (dir.empty()) dir = ".";
  std::string name = target.filename().string();
  if (name.size() > 200) name.resize(200);  // the temporary name stays within NAME_MAX
  std::string tmpl = (dir / ("." + name + ".tmp-XXXXXX")).string();
  std::vector<char> buf(tmpl.begin(), tmpl.end());
  buf.push_back('\0');
  const int fd = ::mkostemp(buf.data(), O_CLOEXEC);
  if (fd < 0) {
    const int e = errno;
    if (e == ENOENT || e == ENOTDIR) throw OutputPathError(shown(path) + ": no directory " + quoted(dir.string(), 240));
    throw OutputFileError(shown(path) + ": cannot create a temporary file beside it: " + std::strerror(e));
  }
  const std::string tmp(buf.data());
  auto fail = [&](const std::string& what, int e) {
    ::unlink(tmp.c_str());
    throw OutputFileError(shown(path) + ": " + what + ": " + std::strerror(e));
  };
  const mode_t mode = exists ? (st.st_mode & 07777) : new_file_mode();
  if (::fchmod(fd, mode) != 0) {
    const int e = errno;
    ::close(fd);
    fail("cannot set the file's permissions", e);
  }
  if (!write_all(fd, content)) {
    const int e = errno;
    ::close(fd);
    fail("cannot write", e);
  }
  if (::fsync(fd) != 0 && errno != EINVAL && errno != EROFS) {
    const int e = errno;
    ::close(fd);
    fail("cannot write (sync)", e);
  }
  if (::close(fd) != 0) fail("cannot write (close)", errno);

  if (replace == OutputReplace::kReplace) {
    if (::rename(tmp.c_str(), target.c_str()) != 0) fail("cannot rename the written file into place", errno);
    return;
  }
  // No replacing a file that appeared meanwhile: renameat2(RENAME_NOREPLACE), or link + unlink where
  // the file system has no such rename.
  int rc = ::renameat2(AT_FDCWD, tmp.c_str(), AT_FDCWD, target.c_str(), RENAME_NOREPLACE);
  if (rc != 0 && (errno == EINVAL || errno == ENOSYS)) {
    rc = ::link(tmp.c_str(), target.c_str());
    if (rc == 0) ::unlink(tmp.c_str());
  }
  if (rc != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    if (e == EEXIST) throw OutputPathError(shown(path) + ": appeared while it was being written (nothing is overwritten)");
    throw OutputFileError(shown(path) + ": cannot move the written file into place: " + std::strerror(e));
  }
}

void OutputFile::commit() { write_output_file(path_, text_.view(), replace_); }

}  // namespace telegrasp
