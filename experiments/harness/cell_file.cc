#include "experiments/harness/cell_file.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/random.h"
#include "experiments/harness/atomic_file.h"

namespace ttlab::experiments {

namespace {

// 2: files carry the trial range and the prepared values.
constexpr int kCellFormatVersion = 2;

nlohmann::json number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

double numberFrom(const nlohmann::json& v) { return v.is_null() ? std::nan("") : v.get<double>(); }

}  // namespace

std::string pieceFingerprint(const ResolvedConfig& config, const WorkPiece& piece) {
  const SweepCell& cell = config.cells.at(static_cast<std::size_t>(piece.cell));
  std::ostringstream text;
  text << "v" << kCellFormatVersion << "|" << config.experiment << "|" << config.seed << "|"
       << config.trials << "|" << cell.index << "|" << piece.first_trial << "-" << piece.end_trial
       << "|" << cell.params.toYaml();
  const std::string s = text.str();
  std::uint64_t h = 0xCBF29CE484222325ull;  // FNV-1a, then mixed
  for (unsigned char c : s) h = (h ^ c) * 0x100000001B3ull;
  char buffer[17];
  std::snprintf(buffer, sizeof(buffer), "%016llx", static_cast<unsigned long long>(mixSeed(h)));
  return buffer;
}

std::string cellFilePath(const std::string& dir, const WorkPiece& piece, std::int64_t trials) {
  char name[80];
  if (piece.first_trial == 0 && piece.end_trial == trials) {
    std::snprintf(name, sizeof(name), "cell_%05d.json", piece.cell);
  } else {
    std::snprintf(name, sizeof(name), "cell_%05d_t%06lld-%06lld.json", piece.cell,
                  static_cast<long long>(piece.first_trial),
                  static_cast<long long>(piece.end_trial));
  }
  return dir + "/cells/" + name;
}

void saveCellFile(const std::string& path, const CellFile& file) {
  nlohmann::json j;
  j["fingerprint"] = file.fingerprint;
  j["cell"] = file.piece.cell;
  j["first_trial"] = file.piece.first_trial;
  j["end_trial"] = file.piece.end_trial;
  nlohmann::json prepared = nlohmann::json::array();
  for (const auto& [name, value] : file.prepared) prepared.push_back({name, number(value)});
  j["prepared"] = std::move(prepared);
  nlohmann::json trials = nlohmann::json::array();
  for (const TrialRecord& r : file.trials) {
    nlohmann::json row = nlohmann::json::array();
    for (double v : r) row.push_back(number(v));
    trials.push_back(std::move(row));
  }
  j["trials"] = std::move(trials);
  writeFileAtomically(path, j.dump() + "\n");
}

std::optional<CellFile> loadCellFile(const std::string& path, const std::string& fingerprint,
                                     const WorkPiece& piece, std::size_t metrics) {
  if (!std::filesystem::exists(path)) return std::nullopt;
  try {
    const nlohmann::json j = nlohmann::json::parse(readFile(path));
    if (j.at("fingerprint").get<std::string>() != fingerprint) return std::nullopt;
    CellFile file;
    file.fingerprint = fingerprint;
    file.piece = piece;
    for (const auto& entry : j.at("prepared")) {
      file.prepared.emplace_back(entry.at(0).get<std::string>(), numberFrom(entry.at(1)));
    }
    for (const auto& row : j.at("trials")) {
      TrialRecord r;
      for (const auto& v : row) r.push_back(numberFrom(v));
      if (r.size() != metrics) return std::nullopt;
      file.trials.push_back(std::move(r));
    }
    if (static_cast<std::int64_t>(file.trials.size()) != piece.end_trial - piece.first_trial) {
      return std::nullopt;
    }
    return file;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace ttlab::experiments
