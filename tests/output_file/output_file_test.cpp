#include "gleanmer/output_file/output_file.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;
using gleanmer::output_file::OutputFile;
using gleanmer::output_file::OutputFileError;
using gleanmer::output_file::outputFileProblem;
using gleanmer::output_file::outputFolderProblem;

// A fresh folder per test.
class OutputFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("gleanmer_output_file_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::size_t entries() const {
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir_), {}));
  }
  static std::string read(const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }

  fs::path dir_;
};

// The message a callable throws as OutputFileError ("" if it throws nothing).
template <typename F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const OutputFileError& e) {
    return e.what();
  }
  return "";
}

TEST_F(OutputFileTest, WritesTheWholeFileAndLeavesNoTemporary) {
  const std::string big(300 * 1024, 'x');  // larger than the write buffer
  OutputFile::writeFile(path("a.txt"), big);
  EXPECT_EQ(read(path("a.txt")), big);
  EXPECT_EQ(entries(), 1u);
}

TEST_F(OutputFileTest, TheTargetAppearsOnlyAtCommit) {
  OutputFile f(path("b.txt"));
  f.write(std::string_view("hello"));
  f.stream() << " world" << std::flush;
  EXPECT_FALSE(fs::exists(path("b.txt")));
  EXPECT_EQ(entries(), 1u);  // the temporary
  EXPECT_FALSE(f.direct());
  f.commit();
  EXPECT_EQ(read(path("b.txt")), "hello world");
  EXPECT_EQ(entries(), 1u);
}

TEST_F(OutputFileTest, AnAbandonedFileLeavesTheOldContentsAndNoTemporary) {
  OutputFile::writeFile(path("c.txt"), std::string_view("old"));
  {
    OutputFile f(path("c.txt"));
    f.write(std::string_view("new, but never committed"));
  }
  EXPECT_EQ(read(path("c.txt")), "old");
  EXPECT_EQ(entries(), 1u);
}

TEST_F(OutputFileTest, AMissingFolderIsAnErrorNamingThePath) {
  const std::string p = path("missing/d.txt");
  const std::string e = errorOf([&] { OutputFile::writeFile(p, std::string_view("x")); });
  EXPECT_NE(e.find(p + ": cannot write: No such file or directory"), std::string::npos) << e;
  EXPECT_EQ(entries(), 0u);
}

TEST_F(OutputFileTest, AFolderIsNotAFile) {
  const std::string e =
      errorOf([&] { OutputFile::writeFile(dir_.string(), std::string_view("x")); });
  EXPECT_NE(e.find(dir_.string() + ": cannot write: is a folder"), std::string::npos) << e;
}

TEST_F(OutputFileTest, DevFullFailsWithThePathInTheMessage) {
  const std::string e = errorOf([] { OutputFile::writeFile("/dev/full", std::string_view("x")); });
  EXPECT_EQ(e, "/dev/full: cannot write: No space left on device");
}

TEST_F(OutputFileTest, AStreamedFailureIsRememberedReportedOnceAndThrownAtCommit) {
  OutputFile f("/dev/full");
  EXPECT_TRUE(f.direct());
  int calls = 0;
  f.onFailure([&] { ++calls; });
  for (int i = 0; i < 100000; ++i)
    f.stream() << "line " << i << '\n';
  EXPECT_TRUE(f.failed());
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(f.error(), "/dev/full: cannot write: No space left on device");
  EXPECT_EQ(errorOf([&] { f.commit(); }), f.error());
}

TEST_F(OutputFileTest, AFailureMidFileRemovesThePartialFile) {
  // A child process with a file size limit: the write fails after 100 KB (EFBIG).
  const std::string p = path("e.bin");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit lim{100 * 1024, 100 * 1024};
    ::setrlimit(RLIMIT_FSIZE, &lim);
    const std::string e = errorOf([&] { OutputFile::writeFile(p, std::string(1024 * 1024, 'y')); });
    ::_exit(e.find(p + ": cannot write: File too large") != std::string::npos ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "the child did not see the error naming the file";
  EXPECT_EQ(entries(), 0u) << "a partial file or temporary was left";
}

TEST_F(OutputFileTest, ASymbolicLinkIsFollowed) {
  OutputFile::writeFile(path("real.txt"), std::string_view("old"));
  fs::create_symlink(path("real.txt"), path("link.txt"));
  OutputFile::writeFile(path("link.txt"), std::string_view("new"));
  EXPECT_TRUE(fs::is_symlink(path("link.txt")));
  EXPECT_EQ(read(path("real.txt")), "new");
  EXPECT_EQ(entries(), 2u);
}

TEST_F(OutputFileTest, PathChecksBeforeARun) {
  EXPECT_EQ(outputFileProblem(""), "the path is empty");
  EXPECT_EQ(outputFolderProblem(""), "the path is empty");
  EXPECT_EQ(outputFileProblem(path("f.txt")), "");
  EXPECT_EQ(outputFileProblem("/dev/null"), "");
  EXPECT_EQ(outputFileProblem(dir_.string()), "is a folder");
  EXPECT_EQ(outputFileProblem(path("no/f.txt")), "the folder " + path("no") + " does not exist");
  EXPECT_EQ(outputFolderProblem(path("new/deeper")), "");  // can be created
  EXPECT_EQ(outputFolderProblem(dir_.string()), "");
  OutputFile::writeFile(path("plain"), std::string_view("x"));
  EXPECT_EQ(outputFolderProblem(path("plain/sub")), path("plain") + " is not a folder");
  EXPECT_EQ(outputFileProblem(path("plain/f.txt")), path("plain") + " is not a folder");
  // A file directly in a folder the caller creates first (a run's --out), not deeper.
  EXPECT_EQ(outputFileProblem(path("new/m.map"), path("new")), "");
  EXPECT_EQ(outputFileProblem(path("new/m.map"), path("new/")), "");
  EXPECT_EQ(outputFileProblem(path("new/sub/m.map"), path("new")),
            "the folder " + path("new/sub") + " does not exist");
  EXPECT_FALSE(fs::exists(path("new")));  // checks create nothing
}

}  // namespace
