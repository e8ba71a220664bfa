#include "coba/solver/clearing.hpp"

namespace coba::solver {

const char* to_string(ClearingStatus status) {
  switch (status) {
    case ClearingStatus::Optimal: return "optimal";
    case ClearingStatus::Unallocatable: return "unallocatable";
    case ClearingStatus::Limit: return "limit";
  }
  return "?";
}

const char* to_string(UnallocatableReason reason) {
  switch (reason) {
    case UnallocatableReason::None: return "none";
    case UnallocatableReason::CandidateAbsent: return "candidate-absent";
    case UnallocatableReason::RobotConflict: return "robot-conflict";
    case UnallocatableReason::Temporal: return "temporal";
    case UnallocatableReason::Unclassified: return "unclassified";
  }
  return "?";
}

}  // namespace coba::solver
