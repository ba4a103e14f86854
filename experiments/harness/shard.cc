#include "experiments/harness/shard.h"

#include <signal.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <stdexcept>

#include "experiments/harness/atomic_file.h"
#include "experiments/harness/json_integer.h"

namespace ttlab::experiments {

namespace fs = std::filesystem;

namespace {

constexpr int kPlanFormatVersion = 1;
constexpr int kMaxShards = 100000;
// Trajectories or frames of one shard's recording: far above any real one, and small enough that
// the sum over kMaxShards shards stays an int64.
constexpr std::int64_t kMaxRecordedCount = 1'000'000'000'000;

// floor(index * items / count); the product is formed in 128 bits so that no split overflows.
std::int64_t sliceStart(std::int64_t items, int index, int count) {
  const __int128 product = static_cast<__int128>(items) * index;
  return static_cast<std::int64_t>(product / count);
}

double cpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double wallSeconds() {
  using clock = std::chrono::steady_clock;
  return std::chrono::duration<double>(clock::now().time_since_epoch()).count();
}

}  // namespace

std::optional<ShardSpec> parseShardSpec(const std::string& text) {
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 == text.size()) return std::nullopt;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (i != slash && (text[i] < '0' || text[i] > '9')) return std::nullopt;
  }
  if (slash > 6 || text.size() - slash - 1 > 6) return std::nullopt;
  ShardSpec s;
  s.index = std::stoi(text.substr(0, slash));
  s.count = std::stoi(text.substr(slash + 1));
  if (s.count < 1 || s.count > kMaxShards || s.index >= s.count) return std::nullopt;
  return s;
}

std::string shardFolderName(const ShardSpec& shard) {
  return std::to_string(shard.index) + "-of-" + std::to_string(shard.count);
}

std::string shardLabel(const ShardSpec& shard) {
  return std::to_string(shard.index) + "/" + std::to_string(shard.count);
}

std::pair<std::int64_t, std::int64_t> shardSlice(std::int64_t items, const ShardSpec& shard) {
  return {sliceStart(items, shard.index, shard.count),
          sliceStart(items, shard.index + 1, shard.count)};
}

std::vector<WorkPiece> shardPieces(int cells, std::int64_t trials, const ShardSpec& shard) {
  const auto [first, end] = shardSlice(static_cast<std::int64_t>(cells) * trials, shard);
  std::vector<WorkPiece> pieces;
  for (std::int64_t at = first; at < end;) {
    WorkPiece p;
    p.cell = static_cast<int>(at / trials);
    p.first_trial = at % trials;
    p.end_trial = std::min(trials, p.first_trial + (end - at));
    at += p.end_trial - p.first_trial;
    pieces.push_back(p);
  }
  return pieces;
}

nlohmann::json planToJson(const ShardPlan& plan) {
  nlohmann::json j;
  j["format_version"] = kPlanFormatVersion;
  j["kind"] = plan.kind;
  j["config_path"] = plan.config_path;
  j["config_text"] = plan.config_text;
  j["overrides"] = plan.overrides;
  j["seed"] = plan.seed ? nlohmann::json(*plan.seed) : nlohmann::json(nullptr);
  j["shard"] = plan.shard.index;
  j["shards"] = plan.shard.count;
  return j;
}

ShardPlan planFromJson(const nlohmann::json& j, const std::string& source) {
  try {
    jsonInteger(j.at("format_version"), kPlanFormatVersion, kPlanFormatVersion, "format_version");
    ShardPlan plan;
    plan.kind = j.at("kind").get<std::string>();
    plan.config_path = j.at("config_path").get<std::string>();
    plan.config_text = j.at("config_text").get<std::string>();
    plan.overrides = j.at("overrides").get<std::vector<std::string>>();
    if (!j.at("seed").is_null()) plan.seed = jsonUnsigned(j.at("seed"), "seed");
    plan.shard.count = static_cast<int>(jsonInteger(j.at("shards"), 1, kMaxShards, "shards"));
    plan.shard.index =
        static_cast<int>(jsonInteger(j.at("shard"), 0, plan.shard.count - 1, "shard"));
    return plan;
  } catch (const std::exception& e) {
    throw std::runtime_error(source + ": not a shard plan (" + e.what() + ")");
  }
}

bool samePlan(const ShardPlan& a, const ShardPlan& b) {
  return a.kind == b.kind && a.config_path == b.config_path && a.config_text == b.config_text &&
         a.overrides == b.overrides && a.seed == b.seed && a.shard.count == b.shard.count;
}

std::vector<ShardPlan> readShardPlans(const std::string& dir) {
  const fs::path root = fs::path(dir) / "shards";
  std::map<int, std::vector<ShardSpec>> splits;  // count -> shard folders found
  if (fs::is_directory(root)) {
    for (const auto& entry : fs::directory_iterator(root)) {
      const std::string name = entry.path().filename().string();
      const std::size_t of = name.find("-of-");
      if (of == std::string::npos) continue;
      if (auto s = parseShardSpec(name.substr(0, of) + "/" + name.substr(of + 4))) {
        splits[s->count].push_back(*s);
      }
    }
  }
  if (splits.empty()) throw std::runtime_error("no shards in " + root.string());
  if (splits.size() > 1) {
    std::string found;
    for (const auto& [count, shards] : splits) {
      found += (found.empty() ? "" : ", ") + std::to_string(shards.size()) + " of a split into " +
               std::to_string(count);
    }
    throw std::runtime_error(root.string() + " holds shards of different splits (" + found +
                             "); remove the folders of the split you do not want");
  }
  const int count = splits.begin()->first;
  std::vector<ShardPlan> plans(static_cast<std::size_t>(count));
  std::string problems;
  for (int i = 0; i < count; ++i) {
    const ShardSpec spec{i, count};
    const std::string path = (root / shardFolderName(spec) / "plan.json").string();
    try {
      plans[i] = planFromJson(nlohmann::json::parse(readFile(path)), path);
      if (plans[i].shard.index != i || plans[i].shard.count != count) {
        throw std::runtime_error(path + ": the plan is for shard " + shardLabel(plans[i].shard));
      }
      if (!samePlan(plans[i], plans[0])) {
        throw std::runtime_error(path + ": a different run than shard " +
                                 shardLabel(plans[0].shard) + " (config, --set or --seed differ)");
      }
    } catch (const std::exception& e) {
      const bool missing = !fs::exists(path);
      problems += "\n  shard " + shardLabel(spec) + ": " +
                  (missing ? "missing (no " + path + ")" : std::string(e.what()));
    }
  }
  if (!problems.empty()) throw std::runtime_error("cannot merge " + dir + ":" + problems);
  return plans;
}

ShardClock ShardClock::start() {
  ShardClock c;
  char host[256] = {};
  if (::gethostname(host, sizeof(host) - 1) == 0) c.host = host;
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  ::gmtime_r(&now, &utc);
  char buffer[32];
  std::strftime(buffer, sizeof(buffer), "%Y-%m-%dT%H:%M:%SZ", &utc);
  c.started_utc = buffer;
  c.wall_start_ = wallSeconds();
  c.cpu_start_ = cpuSeconds();
  return c;
}

void ShardClock::stop() {
  wall_s = wallSeconds() - wall_start_;
  cpu_s = cpuSeconds() - cpu_start_;
}

nlohmann::json ShardClock::toJson() const {
  return {{"host", host}, {"started_utc", started_utc}, {"wall_s", wall_s}, {"cpu_s", cpu_s}};
}

void writeMergedProvenance(const std::string& dir, int shards) {
  nlohmann::json list = nlohmann::json::array();
  for (int s = 0; s < shards; ++s) {
    const std::string path = dir + "/shards/" + shardFolderName({s, shards}) + "/provenance.json";
    try {
      list.push_back(nlohmann::json::parse(readFile(path)));
    } catch (const std::exception&) {
      list.push_back({{"shard", shardLabel({s, shards})}, {"provenance", "missing"}});
    }
  }
  const ShardClock merged = ShardClock::start();
  nlohmann::json provenance;
  provenance["shards"] = std::move(list);
  provenance["merged"] = {{"host", merged.host}, {"utc", merged.started_utc}};
  writeFileAtomically(dir + "/provenance.json", provenance.dump(2) + "\n");
}

namespace {

// The shards' copies of `file` concatenated under the first one's header line.
std::string concatenateCsv(const std::string& dir, int shards, const std::string& file,
                           std::string* problems) {
  std::string out, header;
  for (int s = 0; s < shards; ++s) {
    const std::string path = dir + "/shards/" + shardFolderName({s, shards}) + "/" + file;
    std::string text;
    try {
      text = readFile(path);
    } catch (const std::exception&) {
      *problems += "\n  shard " + shardLabel({s, shards}) + ": " + path + " is missing";
      continue;
    }
    const std::size_t eol = text.find('\n');
    const std::string first = text.substr(0, eol == std::string::npos ? text.size() : eol + 1);
    if (s == 0 || header.empty()) {
      header = first;
      out = first;
    } else if (first != header) {
      *problems += "\n  shard " + shardLabel({s, shards}) + ": " + path + " has other columns";
      continue;
    }
    if (eol != std::string::npos) out += text.substr(eol + 1);
  }
  return out;
}

nlohmann::json mergedMetadata(const std::string& dir, int shards, std::string* problems) {
  nlohmann::json merged;
  for (int s = 0; s < shards; ++s) {
    const std::string path = dir + "/shards/" + shardFolderName({s, shards}) + "/metadata.json";
    nlohmann::json meta;
    try {
      meta = nlohmann::json::parse(readFile(path));
      for (const char* count : {"trajectories", "frames"}) {
        meta[count] = jsonInteger(meta.at(count), 0, kMaxRecordedCount, count);
      }
    } catch (const std::exception&) {
      *problems += "\n  shard " + shardLabel({s, shards}) + ": " + path + " is missing or damaged";
      continue;
    }
    if (merged.is_null()) {
      merged = meta;
      continue;
    }
    nlohmann::json a = merged, b = meta;
    for (const char* count : {"trajectories", "frames"}) {
      merged[count] = merged[count].get<std::int64_t>() + meta[count].get<std::int64_t>();
      a.erase(count);
      b.erase(count);
    }
    if (a != b) {
      *problems +=
          "\n  shard " + shardLabel({s, shards}) + ": " + path + " describes another recording";
    }
  }
  return merged;
}

}  // namespace

void mergeRecordedDataset(const std::string& dir, const std::vector<ShardPlan>& plans) {
  const int shards = plans.front().shard.count;
  std::string problems;
  const std::string trajectories = concatenateCsv(dir, shards, "trajectories.csv", &problems);
  const std::string launches = concatenateCsv(dir, shards, "launches.csv", &problems);
  const nlohmann::json meta = mergedMetadata(dir, shards, &problems);
  if (!problems.empty()) throw std::runtime_error("cannot merge " + dir + ":" + problems);
  removeStaleTemporaries(dir);
  writeFileAtomically(dir + "/trajectories.csv", trajectories);
  writeFileAtomically(dir + "/launches.csv", launches);
  writeFileAtomically(dir + "/metadata.json", meta.dump(2) + "\n");
  writeMergedProvenance(dir, shards);
}

void removeStaleTemporaries(const std::string& dir) {
  if (!fs::is_directory(dir)) return;
  std::vector<fs::path> stale;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    const std::size_t tmp = name.rfind(".tmp.");
    if (tmp == std::string::npos || !entry.is_regular_file()) continue;
    // A writer that is still alive on this host owns its temporary.
    const std::string pid = name.substr(tmp + 5);
    if (!pid.empty() && pid.find_first_not_of("0123456789") == std::string::npos &&
        pid.size() < 10) {
      const int p = std::stoi(pid);
      if (p != ::getpid() && (::kill(p, 0) == 0 || errno == EPERM)) continue;
    }
    stale.push_back(entry.path());
  }
  for (const fs::path& p : stale) fs::remove(p);
}

}  // namespace ttlab::experiments
