// Tests for experiments/harness/atomic_file.h: whole replacement, unique temporaries, two writers
// of one file, a writer killed mid-write, and failures that keep the old file.
#include "experiments/harness/atomic_file.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <filesystem>
#include <set>
#include <thread>

#include "tests/experiments/test_util.h"

namespace ttlab::experiments {
namespace {

using testing::TempDir;

int filesIn(const std::string& folder) {
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    (void)entry;
    ++n;
  }
  return n;
}

TEST(AtomicFileTest, ReplacesWholeAndLeavesNoTemporaries) {
  TempDir dir;
  const std::string path = dir / "sub/out.txt";
  writeFileAtomically(path, "first");
  writeFileAtomically(path, "second, longer");
  EXPECT_EQ(readFile(path), "second, longer");
  EXPECT_EQ(filesIn(dir / "sub"), 1);
}

TEST(AtomicFileTest, TemporaryNamesAreUniqueAndNameHostAndProcess) {
  std::set<std::string> names;
  for (int i = 0; i < 100; ++i) names.insert(uniqueTemporaryPath("/x/out.txt"));
  EXPECT_EQ(names.size(), 100u);
  const std::string one = *names.begin();
  EXPECT_NE(one.find("/x/out.txt.tmp."), std::string::npos) << one;
  EXPECT_NE(one.find("." + std::to_string(::getpid()) + "."), std::string::npos) << one;
}

TEST(AtomicFileTest, WithoutCommitTheOldFileStaysAndTheTemporaryGoes) {
  TempDir dir;
  const std::string path = dir / "out.txt";
  writeFileAtomically(path, "old");
  {
    AtomicFileWriter writer(path);
    writer.write("half of the new");
  }
  EXPECT_EQ(readFile(path), "old");
  EXPECT_EQ(filesIn(dir.str()), 1);
}

// Two threads rewrite one file with contents of different lengths while a third reads it: every
// read is one complete version, both writers always succeed, and no temporary is left.
TEST(AtomicFileTest, TwoConcurrentWritersOfOneFileNeverMixOrFail) {
  TempDir dir;
  const std::string path = dir / "model.txt";
  const std::string a(200000, 'a');
  const std::string b(300000, 'b');
  writeFileAtomically(path, a);
  std::atomic<bool> done{false};
  std::atomic<int> failures{0};
  auto writer = [&](const std::string& content) {
    for (int i = 0; i < 40; ++i) {
      try {
        writeFileAtomically(path, content);
      } catch (const std::exception&) {
        ++failures;
      }
    }
  };
  int torn = 0, reads = 0;
  std::thread reader([&] {
    while (!done) {
      const std::string now = readFile(path);
      ++reads;
      if (now != a && now != b) ++torn;
    }
  });
  std::thread wa(writer, a), wb(writer, b);
  wa.join();
  wb.join();
  done = true;
  reader.join();
  EXPECT_EQ(failures, 0);
  EXPECT_EQ(torn, 0) << "of " << reads << " reads";
  EXPECT_GT(reads, 0);
  EXPECT_EQ(filesIn(dir.str()), 1);
}

// A child process is killed (SIGKILL, no clean-up at all) after writing half of the new content:
// the file under its final name is still the old one, whole.
TEST(AtomicFileTest, AWriterKilledMidWriteLeavesTheOldFileIntact) {
  TempDir dir;
  const std::string path = dir / "rig.yaml";
  const std::string old_content(100000, 'o');
  writeFileAtomically(path, old_content);
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    AtomicFileWriter writer(path);
    writer.write(std::string(50000, 'n'));
    const char byte = 1;
    (void)!::write(ready[1], &byte, 1);
    ::pause();  // killed here, mid-write
    ::_exit(0);
  }
  char byte = 0;
  ASSERT_EQ(::read(ready[0], &byte, 1), 1);
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  ::close(ready[0]);
  ::close(ready[1]);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(readFile(path), old_content);
  // The killed writer's temporary is the only other file, and its name says which process.
  int temporaries = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.str())) {
    const std::string name = entry.path().filename().string();
    if (name == "rig.yaml") continue;
    ++temporaries;
    EXPECT_NE(name.find("." + std::to_string(child) + "."), std::string::npos) << name;
  }
  EXPECT_EQ(temporaries, 1);
}

// A write that fails half-way (here: the file-size limit, which binds root too, standing in for a
// full disk) is an error naming the path; the old file is kept and the temporary removed.
TEST(AtomicFileTest, AFailedWriteKeepsTheOldFileAndNamesThePath) {
  TempDir dir;
  const std::string path = dir / "out.txt";
  writeFileAtomically(path, "old");
  rlimit saved{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
  auto* previous = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = saved;
  small.rlim_cur = 4096;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string message;
  try {
    writeFileAtomically(path, std::string(100000, 'n'));
  } catch (const std::runtime_error& e) {
    message = e.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &saved);
  std::signal(SIGXFSZ, previous);
  EXPECT_NE(message.find("cannot write " + path + ": "), std::string::npos) << message;
  EXPECT_EQ(readFile(path), "old");
  EXPECT_EQ(filesIn(dir.str()), 1) << "the temporary was removed";
}

TEST(AtomicFileTest, ReadingAFolderOrAMissingFileNamesThePath) {
  TempDir dir;
  EXPECT_THROW(readFile(dir.str()), std::runtime_error);
  try {
    readFile(dir / "missing.csv");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.csv"), std::string::npos);
  }
}

}  // namespace
}  // namespace ttlab::experiments
