// Result tables in the Markdown docs, generated from committed result files so that no number in
// the docs is typed by hand. `ttlab docs` rewrites every block
//
//   <!-- results:SPEC -->
//   (generated; edits here are overwritten)
//   <!-- /results -->
//
// in README.md and the folders' README.md files (up to two levels down) from files under
// experiments/results/ of the source root:
//
//   results:NAME [columns=a,b,...] [where=key:value,...] [config=configs/x.yaml]
//       the results table of NAME/REPORT.md (a `ttlab run` output folder: our values with their
//       95% intervals, the thesis's beside them), optionally only some columns ("thesis c" follows
//       c) and rows, then a provenance line from NAME/provenance.json (command, seed, commit,
//       machine, date). Without the folder: a placeholder naming the command that records it
//       (config= or configs/NAME.yaml).
//   results:bench/AREA [filter=SUBSTRING]
//       Google Benchmark JSON bench/AREA.json (experiments/bench/record.sh): per benchmark the
//       median real and CPU time over the repetitions, the CPU time's range, and the machine.
//   results:headline
//       the rows that headline.yaml lists: thesis artefact, thesis value, ours with its interval
//       (a `bench:` row: the benchmark's median CPU time in ms and the range of its repetitions),
//       a link to the full result.
//
// Generation reads only files, never the clock, so the same files give the same text: --check
// regenerates and compares. Malformed blocks and specs are ConfigErrors naming file:line:column.
#pragma once

#include <string>
#include <vector>

namespace ttlab::experiments {

struct DocsBlock {
  std::string file;          // relative to the root
  int line = 0;              // 1-based line of the opening marker
  std::string spec;          // "table_3_1 columns=a,b"
  bool placeholder = false;  // its result files do not exist yet
  bool stale = false;        // the file's text differs from the generated text
};

// The generated text between the markers of `spec` (without the markers; ends in '\n').
// `doc_file` is the Markdown file's path relative to `root`, for relative links; `where` names the
// marker in errors ("README.md:12:1").
std::string renderDocsBlock(const std::string& root, const std::string& doc_file,
                            const std::string& spec, const std::string& where,
                            bool* placeholder = nullptr);

// `text` with every block regenerated; appends one DocsBlock per block to `blocks`.
std::string regenerateDocs(const std::string& root, const std::string& doc_file,
                           const std::string& text, std::vector<DocsBlock>* blocks);

// README.md and the README.md files one and two folders below `root` (hidden folders, build*
// and experiments/results skipped), relative to `root`, sorted.
std::vector<std::string> docsFiles(const std::string& root);

struct DocsRun {
  std::vector<DocsBlock> blocks;
  std::vector<std::string> changed_files;  // stale files (rewritten unless check_only)
};

// Regenerates the blocks of every docs file; writes the changed files atomically unless
// `check_only`.
DocsRun updateDocs(const std::string& root, bool check_only);

}  // namespace ttlab::experiments
