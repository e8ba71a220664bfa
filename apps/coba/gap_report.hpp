// What `coba gap` prints and writes of a study's result, shared by `coba gap`
// (a whole study or one shard of it) and `coba merge` (the shards of one), so
// that a merged study prints and writes exactly what the single run would.
#pragma once

#include <optional>

#include "coba/atomic_file.hpp"
#include "coba/study/shard.hpp"

namespace coba::apps {

/// Where the result comes from: the whole study, or shard `index` of `of`.
struct GapPart {
  int index = 1, of = 1;
  study::ShardRange range;
  [[nodiscard]] bool whole() const { return of == 1; }
};

/// Prints the skipped instances (stderr), the header line and the table
/// (stdout) as `command` ("coba gap", "coba merge"), then writes the CSV and
/// the plot into `csv` and `plot` when not null. False when a file could not
/// be written (the reason printed).
bool report_gap_study(const study::StudySpec& spec, const study::StudyResult& result, const GapPart& part, const char* command,
                      AtomicFile* csv, AtomicFile* plot);

}  // namespace coba::apps
