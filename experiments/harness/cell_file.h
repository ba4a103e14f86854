// The file of finished trials: one whole sweep cell (DIR/cells/cell_00003.json, what --resume
// reuses) or one shard's piece of a cell (DIR/shards/I-of-N/cells/cell_00003_t000100-000200.json).
//
// JSON: {fingerprint, cell, first_trial, end_trial, prepared: [[name, value]], trials: [[...]]},
// one trials entry per trial in order, NaN as null. `prepared` holds the values prepare() computed
// that aggregate() needs (Experiment::preparedValues), so a cell aggregated in another process
// (--resume, a merge) reports what the process that prepared it would have. The fingerprint hashes
// the file format, experiment, seed, trials per cell, cell index, the cell's resolved params and
// the trial range: a file from another config or split is never mistaken for this one.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "experiments/harness/experiment.h"
#include "experiments/harness/harness.h"
#include "experiments/harness/shard.h"

namespace ttlab::experiments {

struct CellFile {
  std::string fingerprint;
  WorkPiece piece;
  PreparedValues prepared;
  std::vector<TrialRecord> trials;  // end_trial - first_trial records
};

std::string pieceFingerprint(const ResolvedConfig& config, const WorkPiece& piece);

// DIR/cells/cell_%05d.json for a whole cell, DIR/cells/cell_%05d_t%06d-%06d.json for a piece.
std::string cellFilePath(const std::string& dir, const WorkPiece& piece, std::int64_t trials);

// Written atomically; throws std::runtime_error naming the path on failure.
void saveCellFile(const std::string& path, const CellFile& file);

// The file if it exists, parses, has `fingerprint` and `metrics` values per trial for the whole
// piece; std::nullopt otherwise (a damaged or stale file is recomputed, or named by a merge).
std::optional<CellFile> loadCellFile(const std::string& path, const std::string& fingerprint,
                                     const WorkPiece& piece, std::size_t metrics);

}  // namespace ttlab::experiments
