#include "experiments/harness/provenance.h"

#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string_view>

#include "experiments/harness/atomic_file.h"
#include "experiments/harness/json_integer.h"
#include "experiments/harness/result_files.h"

namespace ttlab::experiments {

namespace {

// stdout of a shell command, trailing whitespace trimmed; "" if it cannot run.
std::string commandOutput(const std::string& command) {
  std::string out;
  if (FILE* pipe = ::popen(command.c_str(), "r")) {
    char buffer[256];
    while (std::fgets(buffer, sizeof(buffer), pipe) != nullptr) out += buffer;
    ::pclose(pipe);
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out;
}

std::string shellQuote(const std::string& arg) {
  bool plain = !arg.empty();
  for (char c : arg) {
    const bool safe = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      std::string_view("_./=:,+-").find(c) != std::string_view::npos;
    plain = plain && safe;
  }
  if (plain) return arg;
  std::string out = "'";
  for (char c : arg) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

double processCpuSeconds() {
  rusage usage{};
  ::getrusage(RUSAGE_SELF, &usage);
  auto seconds = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * t.tv_usec; };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

std::string utcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  ::gmtime_r(&now, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof(buffer), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

}  // namespace

std::string runCommandLine(const RunOptions& options) {
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on `out += " x" + f()`.
  std::string out = "ttlab run";
  auto arg = [&out](const char* flag, const std::string& value) { out.append(flag).append(value); };
  if (!options.config_text) arg(" ", shellQuote(options.config_path));
  for (const std::string& assignment : options.overrides) arg(" --set ", shellQuote(assignment));
  if (options.seed) arg(" --seed ", std::to_string(*options.seed));
  arg(" --out ", shellQuote(options.out_dir));
  return out;
}

std::string contentHash(const std::string& bytes) {
  std::uint64_t h = 0xCBF29CE484222325ull;
  for (unsigned char c : bytes) h = (h ^ c) * 0x100000001B3ull;
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "fnv1a64:%016llx", static_cast<unsigned long long>(h));
  return buffer;
}

std::string sourceCommit() {
  // The commit summary.json records, marked when the tracked sources differ from it.
  const std::string commit = gitCommit();
  if (commit == "unknown") return commit;
  const std::string changes = commandOutput(std::string("git -C '") + TTLAB_SOURCE_DIR +
                                            "' status --porcelain --untracked-files=no 2>/dev/null");
  return changes.empty() ? commit : commit + "+dirty";
}

std::string hostName() {
  char buffer[256] = {};
  if (::gethostname(buffer, sizeof(buffer) - 1) != 0 || buffer[0] == '\0') return "unknown";
  return buffer;
}

std::string cpuModel() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("model name", 0) != 0) continue;
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos) break;
    const std::size_t start = line.find_first_not_of(' ', colon + 1);
    return start == std::string::npos ? "unknown" : line.substr(start);
  }
  return "unknown";
}

std::string provenanceJson(const Provenance& p) {
  nlohmann::ordered_json j;
  j["command"] = p.command;
  j["config"] = p.config;
  j["config_hash"] = p.config_hash;
  j["experiment"] = p.experiment;
  j["seed"] = p.seed;
  j["trials_per_cell"] = p.trials_per_cell;
  j["git_commit"] = p.git_commit;
  j["host"] = p.host;
  j["cpu_model"] = p.cpu_model;
  j["date_utc"] = p.date_utc;
  j["wall_s"] = p.wall_s;
  j["cpu_s"] = p.cpu_s;
  return j.dump(2) + "\n";
}

Provenance readProvenance(const std::string& path) {
  try {
    const nlohmann::json j = nlohmann::json::parse(readFile(path));
    Provenance p;
    p.command = j.at("command").get<std::string>();
    p.config = j.at("config").get<std::string>();
    p.config_hash = j.at("config_hash").get<std::string>();
    p.experiment = j.at("experiment").get<std::string>();
    p.seed = jsonUnsigned(j.at("seed"), path + ": seed");
    p.trials_per_cell =
        jsonInteger(j.at("trials_per_cell"), 0, INT64_MAX, path + ": trials_per_cell");
    p.git_commit = j.at("git_commit").get<std::string>();
    p.host = j.at("host").get<std::string>();
    p.cpu_model = j.at("cpu_model").get<std::string>();
    p.date_utc = j.at("date_utc").get<std::string>();
    p.wall_s = j.at("wall_s").get<double>();
    p.cpu_s = j.at("cpu_s").get<double>();
    return p;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": not a provenance file: " + e.what());
  }
}

RunSummary runRecordingProvenance(const RunOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  const double cpu_start = processCpuSeconds();
  RunSummary summary = runExperimentConfig(options);
  if (summary.cancelled) return summary;
  Provenance p;
  p.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  p.cpu_s = processCpuSeconds() - cpu_start;
  p.command = runCommandLine(options);
  p.config = options.config_path;
  p.config_hash =
      contentHash(options.config_text ? *options.config_text : readFile(options.config_path));
  // The harness has resolved experiment, seed and trials; summary.json holds them.
  const nlohmann::json run = nlohmann::json::parse(readFile(summary.out_dir + "/summary.json"));
  p.experiment = run.at("experiment").get<std::string>();
  p.seed = jsonUnsigned(run.at("seed"), "summary.json: seed");
  p.trials_per_cell =
      jsonInteger(run.at("trials_per_cell"), 0, INT64_MAX, "summary.json: trials_per_cell");
  p.git_commit = sourceCommit();
  p.host = hostName();
  p.cpu_model = cpuModel();
  p.date_utc = utcNow();
  writeFileAtomically(summary.out_dir + "/provenance.json", provenanceJson(p));
  return summary;
}

}  // namespace ttlab::experiments
