// --shard K/N and --shard-file FILE, as `coba gap` and `coba sweep` take them
// (docs/distributed.md).
#pragma once

#include <iostream>
#include <optional>
#include <string>

#include "coba/study/shard.hpp"

namespace coba::apps {

/// The shard to run (1 of 1 without --shard), or nullopt after printing why
/// the options are wrong on stderr as "<command>: ...".
inline std::optional<study::ShardArgument> parse_shard_options(const std::string& shard, const std::string& shard_file,
                                                               const char* command) {
  if (shard.empty()) {
    if (shard_file.empty()) return study::ShardArgument{};
    std::cerr << command << ": --shard-file is written by a shard: give --shard K/N too\n";
    return std::nullopt;
  }
  study::ShardArgument arg = study::parse_shard_argument(shard);
  if (!arg.error.empty()) {
    std::cerr << command << ": --shard: " << arg.error << '\n';
    return std::nullopt;
  }
  if (shard_file.empty()) {
    std::cerr << command << ": --shard needs --shard-file FILE, the shard's result for coba merge\n";
    return std::nullopt;
  }
  return arg;
}

}  // namespace coba::apps
