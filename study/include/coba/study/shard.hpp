// A gap study split into shards (docs/distributed.md): shard K of N runs a
// contiguous share of the instances and is kept as JSON text (a file of
// `coba gap --shard K/N`, or what a Dask task returns); merging shards 1..N
// gives the StudyResult of one run with the same options, row for row (only
// the seconds differ), so the summary, the CSV, the table and the plot are
// those of the single run.
//
// The format ("coba-gap-shard", version 1) is documented in
// docs/distributed.md. Doubles are JSON numbers, except that non-finite ones
// (the +∞ cost of a run without allocation) are the strings "inf", "-inf" and
// "nan"; an absent optional is null. Rows keep every field the CSV, the
// table, the plot and the misbehaviour count use, but no allocation and no
// stats (MethodRun::allocation and ::stats come back empty).
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "coba/model/generate.hpp"
#include "coba/study/method.hpp"
#include "coba/study/study.hpp"

namespace coba::study {

/// Instances [first, last) of shard `index` (1-based) of `of`, for `count`
/// instances: contiguous, balanced (sizes differ by at most one, the larger
/// ones first), covering [0, count) over index = 1..of. Requires
/// 1 <= index <= of.
struct ShardRange {
  std::size_t first = 0, last = 0;
  friend bool operator==(const ShardRange&, const ShardRange&) = default;
};
[[nodiscard]] ShardRange shard_range(std::size_t count, int index, int of);

/// "K/N" (the argument of --shard): K and N, or the reason it is not one.
/// Invariant: error empty ⇒ 1 <= index <= of.
struct ShardArgument {
  int index = 1, of = 1;
  std::string error;
};
[[nodiscard]] ShardArgument parse_shard_argument(const std::string& text);

/// Everything that decides a study's rows, identical across the shards of
/// one study. Invariants: methods as StudyOptions::methods (the exact solver
/// last; a method is kept by name, kind and command); generate set ⇔ files
/// empty; generated: instance k is generate_instance(*generate with seed
/// generate->seed + k), k < count; files: count == files.size(), instance k
/// is files[k] (COBA_SEED seed + k, seed the --seed given).
struct StudySpec {
  std::vector<MethodSpec> methods;
  double time_limit = 0.0;  ///< StudyOptions::time_limit
  ExternalLimits external;  ///< StudyOptions::external
  std::optional<model::GenerateOptions> generate;
  std::uint64_t seed = 1;  ///< the base seed (generated: generate->seed)
  std::size_t count = 0;
  std::vector<std::string> files;
};

/// The same study: every field above equal (methods by name, kind and command).
[[nodiscard]] bool same_spec(const StudySpec& a, const StudySpec& b);

/// One shard. Invariants: 1 <= index <= of; range == shard_range(spec.count,
/// index, of); result holds instances [range.first, range.last) only
/// (result.instances + unreadable.size() == range size; rows ==
/// instances × methods); result.misbehaviours are those its rows show.
struct StudyShard {
  int index = 1, of = 1;
  ShardRange range;
  StudySpec spec;
  StudyResult result;
};

/// Runs shard `index` of `of` of the study of `spec`: run_study over
/// instances [range.first, range.last) of `source`, which is called with the
/// study's own k (so instance k keeps seed + k). `options` gives the methods,
/// limits, jobs and progress (its methods and limits should be the spec's).
[[nodiscard]] StudyShard run_shard(const StudySpec& spec, int index, int of, const InstanceSource& source,
                                   const StudyOptions& options);

/// The shard as a "coba-gap-shard" version 1 document.
[[nodiscard]] nlohmann::json shard_to_json(const StudyShard& shard);

/// Invariant: exactly one of `shard` and `error` is set; error names the
/// source and the JSON pointer ("shard-2.json: at /result/rows/3/outcome:
/// expected one of ...").
struct ShardRead {
  std::optional<StudyShard> shard;
  std::string error;
};
/// Reads a shard strictly: an unknown format or version, a missing or
/// unknown field, a wrong type or value, or a result inconsistent with its
/// range is an error; never throws. Misbehaviours are rebuilt from the rows:
/// their instance carries its key and seed only (the shard that found them
/// shrank them).
[[nodiscard]] ShardRead parse_shard(const std::string& text, const std::string& source);

/// The shard packed for passing between processes (a Dask task's result,
/// docs/distributed.md): the shard's JSON document without its rows, then
/// the rows in a fixed binary layout (src/packed_rows.hpp), which costs a
/// tenth of their JSON to write and read. Not a file format: it may change
/// with any version of coba.
[[nodiscard]] std::string shard_to_packed(const StudyShard& shard);
/// Reads a packed shard as strictly as parse_shard reads a document; never throws.
[[nodiscard]] ShardRead parse_packed_shard(std::string_view bytes, const std::string& source);

/// Invariant: error empty ⇔ spec and result are the merged study's.
struct MergedStudy {
  StudySpec spec;
  StudyResult result;
  std::string error;
};
/// Shards 1..N of one study, each exactly once, in any order
/// (sources[k] names shards[k] in messages). Refuses shards of different
/// studies (another spec or N), a missing or repeated shard and a range
/// other than shard_range's, naming the files. The rows, unreadable
/// messages and misbehaviours come back in single-run order, the exact
/// counts summed.
[[nodiscard]] MergedStudy merge_shards(std::vector<StudyShard> shards, const std::vector<std::string>& sources);

}  // namespace coba::study
