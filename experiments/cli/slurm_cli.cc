// `ttlab slurm CONFIG --out DIR --shards N`: a sharded run (experiments/harness/shard.h) on a Slurm
// cluster. Writes DIR/slurm/shard.sbatch (a job array, one task per shard, each `ttlab run
// --shard $SLURM_ARRAY_TASK_ID/N --resume`) and DIR/slurm/merge.sbatch (`ttlab merge DIR`,
// submitted with --dependency=afterok on the array), submits both with sbatch and prints the job
// ids and the squeue/sacct lines to follow them. Slurm is the only scheduler: nothing here queues,
// retries or fans out by itself.
//
// The scripts change to the submitting directory and use CONFIG and DIR as given, so the merged
// files (which name the config) are byte-identical to `ttlab run CONFIG --out X` run there; that
// needs DIR and CONFIG on a filesystem the compute nodes share. --ttlab names the binary as the
// compute nodes see it. --resubmit-failed re-queues only the shards without a finished
// DIR/shards/I-of-N/provenance.json that are not pending or running, then a new merge job.
// With --record, CONFIG is a `ttlab record` config and DIR the dataset.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "experiments/cli/subcommand.h"
#include "experiments/harness/atomic_file.h"
#include "experiments/harness/config_tree.h"
#include "experiments/harness/harness.h"
#include "experiments/harness/json_integer.h"
#include "experiments/harness/shard.h"

namespace ttlab::experiments {
namespace {

namespace fs = std::filesystem;

struct SlurmArgs {
  std::string config;
  std::string out;
  int shards = 0;
  std::string partition;
  std::string time;
  int cpus_per_task = 1;
  std::string mem;
  std::vector<std::string> sbatch_args;
  std::string ttlab;
  std::vector<std::string> overrides;
  std::int64_t seed = -1;
  bool dry_run = false;
  bool resubmit_failed = false;
  bool record = false;
};

// Single-quoted for the shell.
std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string selfPath() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? "ttlab" : p.string();
}

std::string sbatchHeader(const SlurmArgs& a, const std::string& name, const std::string& log,
                         int cpus) {
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# Written by `ttlab slurm`; submit with sbatch (see DIR/slurm/jobs.json for the last "
       "ids).\n"
    << "#SBATCH --job-name=" << name << "\n"
    << "#SBATCH --chdir=" << fs::current_path().string() << "\n"
    << "#SBATCH --output=" << log << "\n"
    << "#SBATCH --cpus-per-task=" << cpus << "\n";
  if (!a.partition.empty()) s << "#SBATCH --partition=" << a.partition << "\n";
  if (!a.time.empty()) s << "#SBATCH --time=" << a.time << "\n";
  if (!a.mem.empty()) s << "#SBATCH --mem=" << a.mem << "\n";
  for (const std::string& extra : a.sbatch_args) s << "#SBATCH " << extra << "\n";
  return s.str();
}

std::string shardScript(const SlurmArgs& a, const std::string& ttlab, const std::string& logs) {
  std::ostringstream s;
  s << sbatchHeader(a, "ttlab-shard", logs + "/shard-%a.out", a.cpus_per_task)
    << "#SBATCH --array=0-" << a.shards - 1
    << "\n"
    // sbatch reads #SBATCH lines only up to the first command.
    << "set -euo pipefail\n"
    << "shard=\"${SLURM_ARRAY_TASK_ID}/" << a.shards << "\"\n";
  if (a.record) {
    s << "exec " << quote(ttlab) << " record " << quote(a.config) << " --out " << quote(a.out)
      << " --shard \"$shard\"\n";
    return s.str();
  }
  s << "exec " << quote(ttlab) << " run " << quote(a.config) << " --out " << quote(a.out)
    << " --shard \"$shard\" --jobs \"${SLURM_CPUS_PER_TASK:-1}\" --resume --quiet";
  for (const std::string& o : a.overrides) s << " --set " << quote(o);
  if (a.seed >= 0) s << " --seed " << a.seed;
  s << "\n";
  return s.str();
}

std::string mergeScript(const SlurmArgs& a, const std::string& ttlab, const std::string& logs) {
  return sbatchHeader(a, "ttlab-merge", logs + "/merge.out", 1) + "set -euo pipefail\nexec " +
         quote(ttlab) + " merge " + quote(a.out) + " --quiet\n";
}

// stdout of `command`, or std::runtime_error with its output if it fails.
std::string runCommand(const std::string& command) {
  std::string out;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) throw std::runtime_error("cannot run " + command);
  char buffer[4096];
  while (std::fgets(buffer, sizeof(buffer), pipe) != nullptr) out += buffer;
  const int status = ::pclose(pipe);
  if (status != 0) throw std::runtime_error(command + " failed:\n" + out);
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out;
}

// The job id from `sbatch --parsable` ("123" or "123;cluster").
std::string submit(const std::string& options, const std::string& script) {
  const std::string out = runCommand("sbatch --parsable " + options + " " + quote(script));
  const std::size_t line = out.rfind('\n');
  const std::string last = line == std::string::npos ? out : out.substr(line + 1);
  return last.substr(0, last.find(';'));
}

// Array tasks of `job` still pending or running, from squeue.
std::set<int> queuedTasks(const std::string& job) {
  std::set<int> tasks;
  std::string out;
  try {
    out = runCommand("squeue -h -r -j " + quote(job) + " -o %K");
  } catch (const std::runtime_error&) {
    return tasks;  // squeue refuses ids it no longer knows: nothing is queued.
  }
  std::istringstream in(out);
  for (std::string id; in >> id;) {
    if (id.find_first_not_of("0123456789") == std::string::npos) tasks.insert(std::stoi(id));
  }
  return tasks;
}

// The shards to (re)submit: all, or those not finished and not queued.
std::vector<int> shardsToSubmit(const SlurmArgs& a) {
  std::vector<int> shards;
  std::set<int> queued;
  const std::string jobs_path = a.out + "/slurm/jobs.json";
  if (a.resubmit_failed && fs::exists(jobs_path)) {
    const nlohmann::json jobs = nlohmann::json::parse(readFile(jobs_path));
    const std::int64_t of = jsonInteger(jobs.at("of"), 1, INT64_MAX, jobs_path + ": of");
    if (of != a.shards) {
      throw ConfigError(Location{"--shards", 0, 0}, "",
                        "the run in " + a.out + " has " + std::to_string(of) + " shards, not " +
                            std::to_string(a.shards));
    }
    queued = queuedTasks(jobs.at("array_job").get<std::string>());
  }
  for (int i = 0; i < a.shards; ++i) {
    const std::string done =
        a.out + "/shards/" + shardFolderName({i, a.shards}) + "/provenance.json";
    if (a.resubmit_failed && (fs::exists(done) || queued.count(i) > 0)) continue;
    shards.push_back(i);
  }
  return shards;
}

std::string arrayList(const std::vector<int>& shards) {
  std::string list;
  for (int s : shards) list += (list.empty() ? "" : ",") + std::to_string(s);
  return list;
}

int submitAll(const SlurmArgs& a, const std::string& dir, const std::vector<int>& shards) {
  std::string array_job, merge_job;
  if (!shards.empty()) {
    array_job = submit("--array=" + arrayList(shards), dir + "/shard.sbatch");
    merge_job = submit("--dependency=afterok:" + array_job + " --kill-on-invalid-dep=yes",
                       dir + "/merge.sbatch");
  } else {
    merge_job = submit("", dir + "/merge.sbatch");
  }
  nlohmann::json jobs = {
      {"array_job", array_job}, {"merge_job", merge_job}, {"shards", shards}, {"of", a.shards}};
  writeFileAtomically(dir + "/jobs.json", jobs.dump(2) + "\n");
  const std::string ids = array_job.empty() ? merge_job : array_job + "," + merge_job;
  if (!array_job.empty()) {
    std::printf("Submitted job array %s (%zu of %d shards) and merge job %s (after all succeed)\n",
                array_job.c_str(), shards.size(), a.shards, merge_job.c_str());
  } else {
    std::printf("Every shard is finished; submitted merge job %s\n", merge_job.c_str());
  }
  std::printf("Follow:   squeue -j %s\n", ids.c_str());
  std::printf("Account:  sacct -j %s --format=JobID,State,Elapsed,TotalCPU,NodeList\n",
              ids.c_str());
  std::printf("Logs:     %s/logs/\n", dir.c_str());
  std::printf("Failures: ttlab slurm ... --resubmit-failed re-queues the unfinished shards\n");
  std::printf("Results:  %s/REPORT.md when the merge job is done\n", a.out.c_str());
  return 0;
}

int runSlurm(const SlurmArgs& a) {
  if (!a.record) {
    RunOptions options;
    options.config_path = a.config;
    options.overrides = a.overrides;
    if (a.seed >= 0) options.seed = static_cast<std::uint64_t>(a.seed);
    resolveConfig(options);  // a config mistake is reported here, not by N failing jobs
  } else if (!fs::exists(a.config)) {
    throw std::runtime_error("cannot read " + a.config);
  }
  // Shards of another split would make the merge refuse the folder after the jobs ran.
  const std::string suffix = "-of-" + std::to_string(a.shards);
  if (fs::is_directory(a.out + "/shards")) {
    for (const auto& entry : fs::directory_iterator(a.out + "/shards")) {
      const std::string name = entry.path().filename().string();
      if (name.size() < suffix.size() || name.substr(name.size() - suffix.size()) != suffix) {
        throw ConfigError(Location{"--shards", 0, 0}, "",
                          a.out + "/shards/" + name + " is of another split than --shards " +
                              std::to_string(a.shards) + "; remove it or choose another --out");
      }
    }
  }
  const std::string ttlab = a.ttlab.empty() ? selfPath() : a.ttlab;
  const std::string dir = a.out + "/slurm";
  const std::string logs = fs::absolute(dir + "/logs").lexically_normal().string();
  const std::string shard = shardScript(a, ttlab, logs);
  const std::string merge = mergeScript(a, ttlab, logs);
  if (a.dry_run) {
    std::printf("# %s/shard.sbatch\n%s\n# %s/merge.sbatch\n%s", dir.c_str(), shard.c_str(),
                dir.c_str(), merge.c_str());
    return 0;
  }
  fs::create_directories(logs);
  writeFileAtomically(dir + "/shard.sbatch", shard);
  writeFileAtomically(dir + "/merge.sbatch", merge);
  return submitAll(a, dir, shardsToSubmit(a));
}

TTLAB_REGISTER_SUBCOMMAND(
    "slurm", "Run a config (or a recording) as N shards on a Slurm cluster, then merge",
    [](CLI::App& app) -> SubcommandAction {
      auto a = std::make_shared<SlurmArgs>();
      app.add_option("config", a->config, "Experiment config (or record config with --record)")
          ->required();
      app.add_option("--out", a->out, "Output folder on a filesystem the nodes share")->required();
      app.add_option("--shards", a->shards, "Number of shards (array tasks)")
          ->required()
          ->check(CLI::Range(1, 100000));
      app.add_option("--partition", a->partition, "sbatch --partition");
      app.add_option("--time", a->time, "sbatch --time, per shard (e.g. 00:30:00)");
      app.add_option("--cpus-per-task", a->cpus_per_task, "CPUs per shard (its --jobs)")
          ->check(CLI::Range(1, 1024));
      app.add_option("--mem", a->mem, "sbatch --mem, per shard (e.g. 4G)");
      app.add_option("--sbatch-arg", a->sbatch_args,
                     "Extra sbatch option, as --sbatch-arg=--qos=long (repeatable)")
          ->type_name("ARG")
          ->allow_extra_args(false);
      app.add_option("--ttlab", a->ttlab,
                     "Path of the ttlab binary on the compute nodes (default: this binary)");
      app.add_option("--set", a->overrides, "Override a config key: key.path=value (repeatable)")
          ->type_name("KEY=VALUE");
      app.add_option("--seed", a->seed, "Override the config's seed")
          ->check(CLI::NonNegativeNumber);
      app.add_flag("--dry-run", a->dry_run, "Print the two scripts; submit nothing");
      app.add_flag("--resubmit-failed", a->resubmit_failed,
                   "Re-queue only the shards that did not finish, and a new merge job");
      app.add_flag("--record", a->record, "CONFIG is a `ttlab record` config, OUT the dataset");
      return [a] {
        if (a->record && (!a->overrides.empty() || a->seed >= 0)) {
          throw ConfigError(Location{"--record", 0, 0}, "",
                            "--set and --seed apply to experiment configs, not to recordings");
        }
        return runSlurm(*a);
      };
    });

}  // namespace
}  // namespace ttlab::experiments
