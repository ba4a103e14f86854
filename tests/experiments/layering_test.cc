// The layering of the source tree, checked on every #include: experiments -> (policies, sim,
// vision) -> core, and the harness sees nothing but core's utilities. core/ is math on Eigen: no
// MuJoCo, OpenCV, file streams or LibTorch (LibTorch only in core/forecast/nn/).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

struct Rule {
  std::string folder;                       // relative to the source root
  std::vector<std::string> allowed_local;   // prefixes allowed in #include "..."
  std::vector<std::string> forbidden_system;  // prefixes refused in #include <...>
};

struct Include {
  std::string file;
  int line;
  bool system;
  std::string path;
};

std::vector<Include> includesUnder(const fs::path& root, const std::string& folder) {
  static const std::regex kInclude(R"(^\s*#\s*include\s*([<"])([^>"]+)[>"])");
  std::vector<Include> out;
  for (const auto& entry : fs::recursive_directory_iterator(root / folder)) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".h" && ext != ".cc") continue;
    std::ifstream in(entry.path());
    std::string text;
    int line = 0;
    while (std::getline(in, text)) {
      ++line;
      std::smatch m;
      if (std::regex_search(text, m, kInclude)) {
        out.push_back({fs::relative(entry.path(), root).string(), line, m[1] == "<", m[2]});
      }
    }
  }
  return out;
}

bool startsWithAny(const std::string& s, const std::vector<std::string>& prefixes) {
  for (const auto& p : prefixes) {
    if (s.rfind(p, 0) == 0) return true;
  }
  return false;
}

// Every violation as "file:line: #include path", so a failure says exactly what to move.
std::vector<std::string> violations(const fs::path& root, const Rule& rule) {
  std::vector<std::string> bad;
  for (const Include& inc : includesUnder(root, rule.folder)) {
    const bool refused = inc.system ? startsWithAny(inc.path, rule.forbidden_system)
                                    : !startsWithAny(inc.path, rule.allowed_local);
    if (refused) bad.push_back(inc.file + ":" + std::to_string(inc.line) + ": #include " + inc.path);
  }
  return bad;
}

const fs::path kRoot = TTLAB_TEST_SOURCE_DIR;
const std::vector<std::string> kSimAndMedia = {"mujoco", "GL/", "opencv", "torch", "ATen", "yaml-cpp",
                                               "nlohmann", "CLI/"};

void expectNone(const Rule& rule) {
  const auto bad = violations(kRoot, rule);
  std::string text;
  for (const auto& b : bad) text += b + "\n";
  EXPECT_TRUE(bad.empty()) << rule.folder << " includes across its layer:\n" << text;
}

TEST(Layering, CoreIncludesOnlyCoreAndNoFilesOrMedia) {
  // core/forecast/nn/ is its own target with LibTorch; the rest of core/ is Eigen alone.
  std::vector<std::string> forbidden = kSimAndMedia;
  forbidden.push_back("fstream");
  for (const auto& inc : includesUnder(kRoot, "core")) {
    if (inc.file.rfind("core/forecast/nn/", 0) == 0) continue;
    const bool refused = inc.system ? startsWithAny(inc.path, forbidden)
                                    : !startsWithAny(inc.path, {"core/"});
    EXPECT_FALSE(refused) << inc.file << ":" << inc.line << ": #include " << inc.path;
  }
  expectNone({"core/forecast/nn", {"core/"}, {"mujoco", "GL/", "opencv", "fstream"}});
}

TEST(Layering, VisionSimAndPoliciesIncludeOnlyCoreAndThemselves) {
  expectNone({"vision", {"core/", "vision/"}, {"mujoco", "GL/", "torch"}});
  expectNone({"sim", {"core/", "sim/"}, {"torch"}});
  expectNone({"policies", {"core/", "policies/"}, {"mujoco", "GL/", "opencv", "torch"}});
}

TEST(Layering, TheHarnessSeesNothingButCoreUtilities) {
  expectNone({"experiments/harness", {"experiments/harness/", "core/"},
              {"mujoco", "GL/", "opencv", "torch", "ATen"}});
}

TEST(Layering, TheCheckFindsAnIncludeAcrossTheLayers) {
  // The checker itself: a folder that includes sim/ from vision/ must be reported.
  const fs::path dir = fs::temp_directory_path() / "ttlab_layering_probe";
  fs::create_directories(dir / "vision");
  std::ofstream(dir / "vision/probe.cc") << "#include \"core/check.h\"\n#include \"sim/world.h\"\n";
  const auto bad = violations(dir, {"vision", {"core/", "vision/"}, {}});
  fs::remove_all(dir);
  ASSERT_EQ(bad.size(), 1u);
  EXPECT_EQ(bad[0], "vision/probe.cc:2: #include sim/world.h");
}

}  // namespace
