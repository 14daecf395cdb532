// telegrasp/util/output_file.hpp: outputs are written whole or not at all, every write checked, never
// renamed over a device, a FIFO or /dev/stdout, never onto one of the command's inputs.
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <csignal>
#include <fstream>
#include <iterator>
#include <thread>

#include "support/test_paths.hpp"
#include "telegrasp/util/output_file.hpp"

namespace telegrasp {
namespace {
namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

bool is_char_device(const fs::path& p) {
  struct stat st {};
  return ::lstat(p.c_str(), &st) == 0 && S_ISCHR(st.st_mode);
}

TEST(OutputFile, IsWrittenWholeAndLeavesNoTemporaryFile) {
  const auto dir = test::temp_dir("output_whole");
  write_output_file(dir / "a.txt", "hello\n");
  EXPECT_EQ(slurp(dir / "a.txt"), "hello\n");
  OutputFile f(dir / "b.csv");
  f.stream() << "t,x\n" << 1.5 << ",2\n";
  EXPECT_FALSE(fs::exists(dir / "b.csv"));  // nothing before commit()
  f.commit();
  EXPECT_EQ(slurp(dir / "b.csv"), "t,x\n1.5,2\n");
  EXPECT_EQ(entries(dir), (std::vector<std::string>{"a.txt", "b.csv"}));
}

TEST(OutputFile, ReplacesAnExistingFileKeepingItsPermissions) {
  const auto dir = test::temp_dir("output_replace");
  std::ofstream(dir / "r.txt") << "old, longer content\n";
  fs::permissions(dir / "r.txt", fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  write_output_file(dir / "r.txt", "new\n");
  EXPECT_EQ(slurp(dir / "r.txt"), "new\n");
  EXPECT_EQ(fs::status(dir / "r.txt").permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  EXPECT_EQ(entries(dir), (std::vector<std::string>{"r.txt"}));
}

// A write that fails half-way (the file-size limit stands in for a full disk): OutputFileError naming
// the file and the OS error; the old file untouched, no temporary left.
TEST(OutputFile, AFailedWriteLeavesNoPartialFileAndNoTemporary) {
  const auto dir = test::temp_dir("output_fail");
  std::ofstream(dir / "keep.txt") << "the previous content\n";
  const std::string big(256 * 1024, 'x');
  rlimit old{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = old;
  small.rlim_cur = 16 * 1024;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string new_error, keep_error;
  try {
    write_output_file(dir / "new.txt", big);
  } catch (const OutputFileError& e) {
    new_error = e.what();
  }
  try {
    write_output_file(dir / "keep.txt", big);
  } catch (const OutputFileError& e) {
    keep_error = e.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_NE(new_error.find((dir / "new.txt").string() + ": cannot write: File too large"), std::string::npos) << new_error;
  EXPECT_NE(keep_error.find("keep.txt: cannot write"), std::string::npos) << keep_error;
  EXPECT_EQ(slurp(dir / "keep.txt"), "the previous content\n");
  EXPECT_EQ(entries(dir), (std::vector<std::string>{"keep.txt"}));
}

TEST(OutputFile, DevFullIsWrittenInPlaceAndItsFailureReported) {
  try {
    write_output_file("/dev/full", "x\n");
    ADD_FAILURE() << "no error writing /dev/full";
  } catch (const OutputFileError& e) {
    EXPECT_EQ(std::string(e.what()), "/dev/full: cannot write: No space left on device");
  }
  EXPECT_TRUE(is_char_device("/dev/full"));
  OutputFile f("/dev/full");
  f.stream() << "y";
  EXPECT_THROW(f.commit(), OutputFileError);
}

TEST(OutputFile, DevNullAndStdoutAreNeverRenamedOver) {
  write_output_file("/dev/null", "discarded\n");
  EXPECT_TRUE(is_char_device("/dev/null"));
  struct stat before {};
  ASSERT_EQ(::lstat("/dev/stdout", &before), 0);
  // /dev/stdout is a symbolic link under /dev: written through, never replaced (an empty write keeps
  // the test's own output clean).
  write_output_file("/dev/stdout", "");
  struct stat after {};
  ASSERT_EQ(::lstat("/dev/stdout", &after), 0);
  EXPECT_TRUE(S_ISLNK(after.st_mode));
  EXPECT_EQ(before.st_ino, after.st_ino);
}

// Only links and devices under /dev are special: a new file in /dev/shm (a tmpfs) is an ordinary file.
TEST(OutputFile, ANewFileUnderDevShmIsAnOrdinaryFile) {
  if (!fs::is_directory("/dev/shm")) GTEST_SKIP() << "no /dev/shm";
  const fs::path p = fs::path("/dev/shm") / ("telegrasp_output_test_" + std::to_string(::getpid()));
  write_output_file(p, "in shared memory\n");
  EXPECT_EQ(slurp(p), "in shared memory\n");
  write_output_file(p, "replaced\n");
  EXPECT_EQ(slurp(p), "replaced\n");
  fs::remove(p);
}

TEST(OutputFile, AFifoIsWrittenInPlace) {
  const auto dir = test::temp_dir("output_fifo");
  const fs::path fifo = dir / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string got;
  std::thread reader([&] { got = slurp(fifo); });
  write_output_file(fifo, "through the pipe\n");
  reader.join();
  EXPECT_EQ(got, "through the pipe\n");
  EXPECT_TRUE(fs::is_fifo(fs::symlink_status(fifo)));
  EXPECT_EQ(entries(dir), (std::vector<std::string>{"pipe"}));
}

TEST(OutputFile, ASymbolicLinkStaysALinkToTheReplacedFile) {
  const auto dir = test::temp_dir("output_link");
  std::ofstream(dir / "real.txt") << "old\n";
  fs::create_symlink("real.txt", dir / "link.txt");
  write_output_file(dir / "link.txt", "new\n");
  EXPECT_TRUE(fs::is_symlink(dir / "link.txt"));
  EXPECT_EQ(slurp(dir / "real.txt"), "new\n");
  EXPECT_EQ(entries(dir), (std::vector<std::string>{"link.txt", "real.txt"}));
}

TEST(OutputFile, ADirectoryOrAMissingDirectoryIsBadInput) {
  const auto dir = test::temp_dir("output_dir");
  EXPECT_THROW(write_output_file(dir, "x"), OutputPathError);
  try {
    check_output_path(dir / "no" / "x.csv", "--output");
    ADD_FAILURE();
  } catch (const OutputPathError& e) {
    EXPECT_NE(std::string(e.what()).find("--output " + (dir / "no" / "x.csv").string() + ": no directory"), std::string::npos) << e.what();
  }
  EXPECT_THROW(write_output_file(dir / "no" / "x.csv", "x"), OutputPathError);
  EXPECT_THROW(check_output_path("", "--report"), OutputPathError);
  EXPECT_TRUE(entries(dir).empty());
}

TEST(OutputFile, NoReplaceKeepsAnExistingFile) {
  const auto dir = test::temp_dir("output_noreplace");
  write_output_file(dir / "s.json", "{\"first\":1}\n", OutputReplace::kNoReplace);
  EXPECT_THROW(write_output_file(dir / "s.json", "{\"second\":2}\n", OutputReplace::kNoReplace), OutputPathError);
  EXPECT_EQ(slurp(dir / "s.json"), "{\"first\":1}\n");
  EXPECT_EQ(entries(dir), (std::vector<std::string>{"s.json"}));
}

// Same file by device and inode, not by name: a hard link, "./", a symbolic link.
TEST(OutputFile, AnOutputOntoAnInputIsRefusedWhateverItsName) {
  const auto dir = test::temp_dir("output_onto_input");
  std::ofstream(dir / "in.csv") << "t\n0\n";
  fs::create_hard_link(dir / "in.csv", dir / "hard.csv");
  fs::create_symlink(dir / "in.csv", dir / "soft.csv");
  for (const fs::path& out : {dir / "in.csv", dir / "." / "in.csv", dir / "hard.csv", dir / "soft.csv"}) {
    try {
      refuse_output_onto_input(out, "--output", dir / "in.csv", "--input");
      ADD_FAILURE() << out;
    } catch (const OutputPathError& e) {
      EXPECT_NE(std::string(e.what()).find("is the --input file"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("--output"), std::string::npos) << e.what();
    }
  }
  EXPECT_NO_THROW(refuse_output_onto_input(dir / "other.csv", "--output", dir / "in.csv", "--input"));
  EXPECT_NO_THROW(refuse_output_onto_input("/dev/null", "--output", "/dev/null", "--input"));  // devices are not files
  EXPECT_THROW(refuse_same_output(dir / "x.csv", "--labels", dir / "." / "x.csv", "--output"), OutputPathError);
  EXPECT_NO_THROW(refuse_same_output("/dev/null", "--labels", "/dev/null", "--output"));
  EXPECT_EQ(slurp(dir / "in.csv"), "t\n0\n");
}

}  // namespace
}  // namespace telegrasp
