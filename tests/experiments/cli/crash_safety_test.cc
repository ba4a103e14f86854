// Crash safety of `ttlab run` (experiments/harness/harness.h), through the binary: SIGKILL at
// random moments then --resume gives the files of an uninterrupted run and leaves no temporary
// file; a full disk or a read-only --out is an error naming the folder, exit 1, with the earlier
// results intact.
//
// TTLAB_KILL_POINTS (default 2 per config, 4 in all) sets the number of kills per config; the kill
// moments are uniform over the uninterrupted run's wall time from a fixed seed, alternating
// --jobs 1 and 2 between attempts.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <thread>

#include "tests/experiments/test_util.h"

namespace ttlab::experiments {
namespace {

namespace fs = std::filesystem;
using testing::runTtlab;
using testing::slurp;
using testing::TempDir;

const std::string kConfigs = std::string(TTLAB_TEST_SOURCE_DIR) + "/configs/";
// Geometric table 3.1 at 8 cells; table 2.3 (demonstrations and ProMP training in each cell's
// prepare(), whose values the report shows) at 2 cells of 3 trials.
const std::string kTable31 = "run " + kConfigs +
                             "table_3_1.yaml --set trials=400 --set 'sweep.cameras=[4, 8]' "
                             "--set 'sweep.detection_outlier_prob=[0.1, 0.5]'";
// Geometric vision: the harness's resume is under test, and rendering would only add set-up time.
const std::string kTable23 = "run " + kConfigs +
                             "table_2_3.yaml --set trials=3 --set 'sweep.hit_prior=[gaussian]' "
                             "--set params.vision.mode=geometric";

// Starts `ttlab ARGS` (quiet) and returns its pid; the shell execs, so the pid is ttlab's.
pid_t start(const std::string& args) {
  const std::string cmd = std::string("exec ") + TTLAB_BIN + " " + args + " -q >/dev/null 2>&1";
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

// Waits for `pid`; returns true if it exited on its own (before `limit`), false if it was killed.
bool killAfter(pid_t pid, std::chrono::duration<double> limit) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  int status = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    if (::waitpid(pid, &status, WNOHANG) == pid) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &status, 0);
  return false;
}

int killPoints() {
  const char* env = std::getenv("TTLAB_KILL_POINTS");
  return env != nullptr ? std::max(1, std::atoi(env)) : 2;
}

std::vector<std::string> temporaries(const std::string& dir) {
  std::vector<std::string> found;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.path().filename().string().find(".tmp.") != std::string::npos) {
      found.push_back(e.path().string());
    }
  }
  return found;
}

void killAndResume(const std::string& run, std::uint64_t seed) {
  TempDir dir;
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(runTtlab(run + " --out " + (dir / "full") + " --jobs 2 -q").code, 0);
  const std::chrono::duration<double> full = std::chrono::steady_clock::now() - t0;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> moment(0.05, 1.0);
  int kills = 0, attempts = 0, kills_jobs2 = 0;
  while (kills < killPoints() && attempts++ < 4 * killPoints()) {
    const bool two = attempts % 2 == 0;
    const pid_t pid =
        start(run + " --out " + (dir / "killed") + (two ? " --jobs 2" : " --jobs 1") + " --resume");
    // The run resumes finished cells, so the moments shrink with the remaining work.
    if (!killAfter(pid, moment(rng) * full)) {
      ++kills;
      kills_jobs2 += two;
    } else {
      fs::remove(dir / "killed/results.csv");  // it finished: start over to kill again
      fs::remove_all(dir / "killed/cells");
    }
  }
  EXPECT_EQ(kills, killPoints());
  std::printf("%d SIGKILLs (%d with --jobs 2) in %d attempts; full run %.1f s\n", kills,
              kills_jobs2, attempts, full.count());
  const auto r = runTtlab(run + " --out " + (dir / "killed") + " --jobs 2 --resume -q");
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f : {"results.csv", "trials.csv", "summary.json", "REPORT.md"}) {
    EXPECT_EQ(slurp(dir / ("full/" + std::string(f))), slurp(dir / ("killed/" + std::string(f))))
        << f;
  }
  EXPECT_EQ(temporaries(dir / "killed"), std::vector<std::string>());
}

TEST(CrashSafety, KilledGeometricTable31ResumesToTheSameFiles) { killAndResume(kTable31, 31); }

TEST(CrashSafety, KilledTable23ResumesToTheSameFiles) { killAndResume(kTable23, 23); }

// Runs `script` as root in a private mount namespace (so its tmpfs is seen by nobody else);
// skips the test where that is not allowed.
testing::CommandResult inMountNamespace(const std::string& script) {
  if (::geteuid() != 0 || std::system("unshare -m true 2>/dev/null") != 0) return {-2, ""};
  TempDir dir;
  testing::writeText(dir / "script.sh", script);
  const std::string cmd = "unshare -m --propagation private sh -e " + (dir / "script.sh") + " 2>&1";
  std::string output;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  char buffer[4096];
  while (std::fgets(buffer, sizeof(buffer), pipe) != nullptr) output += buffer;
  const int status = ::pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

// First a run into a fresh tmpfs, then `break` (fill it, or remount it read-only), then a run with
// another seed; prints the second run's exit code and whether the first run's files changed.
std::string outOfSpaceScript(const std::string& mount, const std::string& breaking) {
  const std::string run = std::string(TTLAB_BIN) + " " + kTable31 + " --out " + mount + "/out -q";
  return "mount -t tmpfs -o size=8m tmpfs " + mount + "\n" + run + "\n" + "sums() { cat " + mount +
         "/out/results.csv " + mount + "/out/trials.csv " + mount + "/out/summary.json " + mount +
         "/out/cells/* | sha256sum; }\n" + "before=$(sums)\n" + breaking + "\n" + "set +e\n" + run +
         " --seed 99\n" + "echo \"exit=$?\"\n" + "[ \"$before\" = \"$(sums)\" ] && echo intact\n";
}

TEST(CrashSafety, AFullDiskIsAnErrorNamingTheFolderAndKeepsTheEarlierFiles) {
  TempDir dir;
  const auto r = inMountNamespace(outOfSpaceScript(
      dir.str(), "dd if=/dev/zero of=" + (dir / "filler") + " bs=4k 2>/dev/null || true"));
  if (r.code == -2) GTEST_SKIP() << "needs root and unshare -m";
  EXPECT_NE(
      r.output.find("ttlab: error: cannot write to " + (dir / "out") + ": No space left on device"),
      std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("exit=1"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("intact"), std::string::npos) << r.output;
}

TEST(CrashSafety, AReadOnlyOutIsAnErrorNamingTheFolderAndKeepsTheEarlierFiles) {
  TempDir dir;
  const auto r = inMountNamespace(outOfSpaceScript(dir.str(), "mount -o remount,ro " + dir.str()));
  if (r.code == -2) GTEST_SKIP() << "needs root and unshare -m";
  EXPECT_NE(
      r.output.find("ttlab: error: cannot write to " + (dir / "out") + ": Read-only file system"),
      std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("exit=1"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("intact"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace ttlab::experiments
