#pragma once

#include <cstdio>
#include <nlohmann/json.hpp>
#include <set>
#include <tuple>
#include <string>
#include <vector>

namespace ssg::experiment {

/// What identifies a trial record: the object-pose (catalog name), the trial index and
/// the forced configuration ("" when the selector chose, the default experiment; "C2" or
/// "C3" in the configuration-swap experiment of Table 5.1).
struct TrialKey {
  std::string object;
  int trial = 0;
  std::string forced_config;
  bool operator<(const TrialKey& o) const {
    return std::tie(object, trial, forced_config) < std::tie(o.object, o.trial, o.forced_config);
  }
  bool operator==(const TrialKey& o) const {
    return object == o.object && trial == o.trial && forced_config == o.forced_config;
  }
  /// "cbox#3" or "red_box#3@C2".
  std::string ToString() const;
};

/// The key of a record ("object", "trial", "forced_config" or null). Throws
/// ExperimentError naming the missing or mistyped field.
TrialKey KeyOf(const nlohmann::json& record);

/// The records of a trials.jsonl file, in file order, one per key.
struct TrialLog {
  std::vector<nlohmann::json> records;
  std::set<TrialKey> keys;
  /// A last line without its newline or not parseable: a write the interrupted run did
  /// not finish. It is dropped (and cut off the file by TrialLogWriter on resume).
  bool torn_last_line = false;
  /// Byte length of the complete lines (where the next record goes).
  uint64_t complete_bytes = 0;
  /// Records whose key was already in the file (kept: the first one).
  int duplicates_dropped = 0;
};

/// Reads `path` (a missing file is an empty log). Throws ExperimentError naming the file
/// and the line for a malformed line that is not the last one.
TrialLog ReadTrialLog(const std::string& path);

/// Appends records to trials.jsonl, one line each, flushed (and fsync'ed) per line, so a
/// killed run loses at most the line being written. Only one writer per file: the
/// experiment's parent process.
class TrialLogWriter {
 public:
  /// Opens `path` for appending; first cuts it to `keep_bytes` (dropping a torn last
  /// line) when that is shorter than the file. Throws ExperimentError if it cannot.
  TrialLogWriter(const std::string& path, uint64_t keep_bytes);
  ~TrialLogWriter();
  TrialLogWriter(const TrialLogWriter&) = delete;
  TrialLogWriter& operator=(const TrialLogWriter&) = delete;
  /// Throws ExperimentError if the write fails (disk full, ...).
  void Append(const nlohmann::json& record);

 private:
  std::string path_;
  FILE* f_ = nullptr;
};

}  // namespace ssg::experiment
