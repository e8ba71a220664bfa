// The proof checker on hand-written proofs: valid, semantically wrong, and unreadable.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>

#include "coba/proofs/qcn_checker.hpp"

namespace {

using coba::proofs::check_proof_file;
using coba::proofs::check_proof_stream;
using coba::proofs::CheckReport;
using coba::proofs::ProofVerdict;

CheckReport check(const std::string& text) {
  std::istringstream in(text);
  return check_proof_stream(in, "mem");
}

// A readable input holding exactly one proof; returns its verdict.
ProofVerdict one(const std::string& text) {
  const CheckReport r = check(text);
  EXPECT_TRUE(r.readable) << r.error;
  EXPECT_EQ(r.proofs.size(), 1u);
  return r.proofs.empty() ? ProofVerdict{} : r.proofs.front();
}

// An input that must be rejected as unreadable; returns the error.
std::string unreadable(const std::string& text) {
  const CheckReport r = check(text);
  EXPECT_FALSE(r.readable);
  EXPECT_FALSE(r.error.empty());
  EXPECT_FALSE(r.all_valid());
  return r.error;
}

// A readable proof that must be invalid; returns its error.
std::string invalid(const std::string& text) {
  const ProofVerdict v = one(text);
  EXPECT_FALSE(v.valid);
  EXPECT_FALSE(v.error.empty());
  return v.error;
}

bool contains(const std::string& s, std::string_view part) { return s.find(part) != std::string::npos; }

// ---------------------------------------------------------------------------------------
// Valid proofs.

const std::string kMixedSat =
    "qcn-proof 1\n"
    "name mixed sorts\n"
    "vars 4\n"
    "point 2\n"
    "point 3\n"
    "con 0 1 < m\n"
    "con 0 2 di\n"
    "con 2 3 <\n"
    "con 3 1 d s\n"
    "con 1 0 > mi\n"
    "sat\n"
    "x 0 0 2\n"
    "x 1 2 5\n"
    "x 2 1 1\n"
    "x 3 3 3\n"
    "end\n";

// 0 < 1, 1 < 2, 2 < 0 on intervals: one revision empties N_02.
const std::string kCycleHeader =
    "qcn-proof 1\n"
    "name cycle\n"
    "vars 3\n"
    "con 0 1 <\n"
    "con 1 2 <\n"
    "con 2 0 <\n"
    "unsat\n";

// 0 {< >} 1, 1 = 2, 0 = 2: needs nothing but a revision, refuted here by a split.
const std::string kSplitHeader =
    "qcn-proof 1\n"
    "name split\n"
    "vars 3\n"
    "con 0 1 < >\n"
    "con 1 2 =\n"
    "con 0 2 =\n"
    "unsat\n";

TEST(QcnChecker, ValidSatProofMixingIntervalsAndPoints) {
  const ProofVerdict v = one(kMixedSat);
  EXPECT_TRUE(v.valid) << v.error;
  EXPECT_EQ(v.name, "mixed sorts");
  EXPECT_EQ(v.claim, "sat");
  EXPECT_TRUE(v.error.empty());
  EXPECT_EQ(v.line, 1u);
  EXPECT_TRUE(check(kMixedSat).all_valid());
}

TEST(QcnChecker, ValidSatProofWithoutConstraintsAndWithNegativeEndpoints) {
  const ProofVerdict v = one("qcn-proof 1\nname\nvars 2\npoint 1\nsat\nx 1 -7 -7\nx 0 -9223372036854775808 9223372036854775807\nend\n");
  EXPECT_TRUE(v.valid) << v.error;
  EXPECT_EQ(v.name, "");
}

TEST(QcnChecker, ValidSatProofOfAnEmptyNetwork) {
  EXPECT_TRUE(one("qcn-proof 1\nname nothing\nvars 0\nsat\nend\n").valid);
}

TEST(QcnChecker, ValidUnsatCycleRefutedByARevision) {
  const ProofVerdict v = one(kCycleHeader + "r 0 2 1\nempty 0 2\nend\n");
  EXPECT_TRUE(v.valid) << v.error;
  EXPECT_EQ(v.claim, "unsat");
  EXPECT_EQ(v.revisions, 1u);
  EXPECT_EQ(v.splits, 0u);
}

TEST(QcnChecker, ValidUnsatByAChainOfRevisionsOnPoints) {
  // 0 < 1 < 2 < 3 < 0 on points.
  const ProofVerdict v = one(
      "qcn-proof 1\nname chain\nvars 4\npoint 0\npoint 1\npoint 2\npoint 3\n"
      "con 0 1 <\ncon 1 2 <\ncon 2 3 <\ncon 3 0 <\nunsat\n"
      "r 0 2 1 <\n"
      "r 0 3 2\n"
      "empty 3 0\n"
      "end\n");
  EXPECT_TRUE(v.valid) << v.error;
  EXPECT_EQ(v.revisions, 2u);
}

TEST(QcnChecker, ValidUnsatMixingSorts) {
  // p during x, x before y, p after y.
  const ProofVerdict v = one(
      "qcn-proof 1\nname mixed unsat\nvars 3\npoint 0\n"
      "con 0 1 d\ncon 1 2 <\ncon 0 2 >\nunsat\n"
      "r 0 2 1\nempty 2 0\nend\n");
  EXPECT_TRUE(v.valid) << v.error;
}

TEST(QcnChecker, ValidUnsatBySplitWithEveryBranchRefuted) {
  const ProofVerdict v = one(kSplitHeader +
                             "split 0 1\n"
                             "  branch <\n"
                             "    r 0 1 2\n"
                             "    empty 0 1\n"
                             "  branch > m\n"  // pieces may overlap and exceed the label
                             "    r 1 0 2\n"
                             "    empty 1 0\n"
                             "endsplit\n"
                             "end\n");
  EXPECT_TRUE(v.valid) << v.error;
  EXPECT_EQ(v.splits, 1u);
  EXPECT_EQ(v.branches, 2u);
  EXPECT_EQ(v.revisions, 2u);
}

// A lemma: the abandoned tree of a restart, whose open splits give nogoods.
// Here branch < of N_01 is refuted, the split left open: "N_01 avoids <".
const std::string kLemmaRefutingLess =
    "lemma\n"
    "split 0 1\n"
    "  branch <\n"
    "    r 0 1 2\n"
    "    empty 0 1\n"
    "open\n"
    "endlemma\n";

TEST(QcnChecker, ValidUnsatCitingANogoodOfALemma) {
  const ProofVerdict v = one(kSplitHeader + kLemmaRefutingLess +
                             "nogood 0 0\n"  // N_01 <- N_01 minus <: ( > )
                             "r 1 0 2\n"
                             "empty 1 0\n"
                             "end\n");
  EXPECT_TRUE(v.valid) << v.error;
  EXPECT_EQ(v.nogoods, 1u);
  // The lemma's branch and revision are undone at `endlemma`.
  EXPECT_TRUE(contains(invalid(kSplitHeader + kLemmaRefutingLess + "empty 0 1\nend\n"),
                       "`empty 0 1` but N_01 = ( < > )"));
}

// A lemma with an open branch: under N_01 ⊆ ( > ), split N_12 refutes = .
const std::string kLemmaUnderACondition =
    "lemma\n"
    "split 0 1\n"
    "  branch >\n"
    "    split 1 2\n"
    "      branch =\n"
    "        r 1 0 2\n"
    "        empty 1 0\n"
    "    open\n"   // nogood 0 1: N_01 within ( > ) => N_12 avoids =
    "open\n"      // nogood 0 0: nothing refuted at depth 0
    "endlemma\n";

TEST(QcnChecker, NogoodAppliesOnlyWhereItsConditionsHold) {
  const ProofVerdict v = one(kSplitHeader + kLemmaUnderACondition +
                             "split 0 1\n"
                             "  branch >\n"
                             "    nogood 0 1\n"
                             "    empty 1 2\n"
                             "  branch <\n"
                             "    r 0 1 2\n"
                             "    empty 0 1\n"
                             "endsplit\n"
                             "end\n");
  EXPECT_TRUE(v.valid) << v.error;
  // Depth 0 refuted nothing (its only branch was left open): its nogood allows all.
  EXPECT_TRUE(contains(invalid(kSplitHeader + kLemmaUnderACondition + "nogood 0 0\nempty 0 1\nend\n"),
                       "`empty 0 1` but N_01 = ( < > )"));
  // At the top, N_01 = ( < > ) is not within ( > ).
  EXPECT_EQ(invalid(kSplitHeader + kLemmaUnderACondition + "nogood 0 1\nempty 1 2\nend\n"),
            "line 18: nogood 0 1 needs N_01 within ( > ) but N_01 = ( < > )");
}

TEST(QcnCheckerUnreadable, LemmasOutOfPlace) {
  EXPECT_TRUE(contains(unreadable(kSplitHeader + "nogood 0 0\nend\n"), "only 0 lemma(s) completed so far"));
  EXPECT_TRUE(contains(unreadable(kSplitHeader + kLemmaRefutingLess + "nogood 0 3\nend\n"),
                       "lemma 0 leaves no split open at depth 3"));
  EXPECT_TRUE(contains(unreadable(kSplitHeader + "split 0 1\nbranch <\nr 0 1 2\nempty 0 1\nopen\nend\n"),
                       "`open` outside a lemma"));
  EXPECT_TRUE(contains(unreadable(kSplitHeader + "split 0 1\nbranch <\nlemma\n"), "`lemma` inside the split"));
  EXPECT_TRUE(contains(unreadable(kSplitHeader + "lemma\nsplit 0 1\nbranch <\nr 0 1 2\nempty 0 1\nopen\nend\n"),
                       "`end` inside the lemma"));
  EXPECT_TRUE(contains(unreadable(kSplitHeader + "lemma\nendlemma\n"), "ends with an open block"));
  EXPECT_TRUE(contains(unreadable(kSplitHeader + "lemma\nsplit 0 1\nbranch >\nsplit 1 2\nbranch =\nr 1 0 2\n"
                                                 "empty 1 0\nopen\nbranch <\n"),
                       "`branch` after a branch left open"));
  EXPECT_TRUE(contains(unreadable(kSplitHeader + "lemma\nsplit 0 1\nbranch >\nsplit 1 2\nbranch =\nr 1 0 2\n"
                                                 "empty 1 0\nopen\nendsplit\n"),
                       "`endsplit` after a branch left open"));
  EXPECT_TRUE(contains(unreadable(kSplitHeader + "lemma\nlemma\n"), "`lemma` inside the lemma"));
}

TEST(QcnChecker, RevisionErrorNamesTheEntries) {
  // N_02 = ( = ) and N_01 ∘ N_12 = ( < > ): the result is empty, not ( = ).
  const ProofVerdict v = one(kSplitHeader + "r 0 2 1 =\nend\n");
  EXPECT_FALSE(v.valid);
  EXPECT_EQ(v.error, "line 8: revision 0 2 1 claims ( = ) but N_02 ∩ (N_01 ∘ N_12) = ( )");
}

TEST(QcnChecker, ValidNestedSplits) {
  const ProofVerdict nested = one(kSplitHeader +
                                  "split 0 1\n"
                                  "branch <\n"
                                  "  split 1 2\n"
                                  "  branch = <\n"
                                  "    r 0 2 1\n"
                                  "    empty 0 2\n"
                                  "  branch >\n"
                                  "    empty 1 2\n"
                                  "  endsplit\n"
                                  "branch >\n"
                                  "  r 0 1 2\n"
                                  "  empty 0 1\n"
                                  "endsplit\n"
                                  "end\n");
  EXPECT_TRUE(nested.valid) << nested.error;
  EXPECT_EQ(nested.splits, 2u);
  EXPECT_EQ(nested.branches, 4u);
}

TEST(QcnChecker, CommentsBlankLinesTabsAndCrLf) {
  std::string text = "% a comment\n\n   \nqcn-proof   1\r\nname  spaced   name  \r\n\tvars\t3\n"
                     "con 0 1 <\ncon 1 2 <\n  % indented comment\ncon 2 0 <\nunsat\n"
                     "r   0 2 1\r\nempty 0 2\nend\r\n% trailing\n";
  const ProofVerdict v = one(text);
  EXPECT_TRUE(v.valid) << v.error;
  EXPECT_EQ(v.name, "spaced   name");
}

TEST(QcnChecker, SeveralProofsInOneFile) {
  const CheckReport r = check(kMixedSat + "\n" + kCycleHeader + "r 0 2 1\nempty 0 2\nend\n" + kCycleHeader +
                              "end\n");
  ASSERT_TRUE(r.readable) << r.error;
  ASSERT_EQ(r.proofs.size(), 3u);
  EXPECT_TRUE(r.proofs[0].valid);
  EXPECT_TRUE(r.proofs[1].valid);
  EXPECT_FALSE(r.proofs[2].valid);
  EXPECT_EQ(r.proofs[2].line, 28u);
  EXPECT_FALSE(r.all_valid());
}

TEST(QcnChecker, AConstraintListedTwiceIsTheIntersection) {
  // 0 {< m} 1 and 0 {m >} 1: only m remains; a model with 0 < 1 violates the second line.
  const std::string header = "qcn-proof 1\nname twice\nvars 2\ncon 0 1 < m\ncon 1 0 mi <\nsat\n";
  EXPECT_TRUE(one(header + "x 0 0 1\nx 1 1 2\nend\n").valid);
  const std::string err = invalid(header + "x 0 0 1\nx 1 2 3\nend\n");
  EXPECT_TRUE(contains(err, "line 5:")) << err;
}

// ---------------------------------------------------------------------------------------
// Semantically wrong proofs: readable, valid == false.

TEST(QcnCheckerInvalid, RevisionClaimingTheWrongResult) {
  const std::string err = invalid(kCycleHeader + "r 0 2 1 <\nempty 0 2\nend\n");
  EXPECT_EQ(err, "line 8: revision 0 2 1 claims ( < ) but N_02 ∩ (N_01 ∘ N_12) = ( )");
}

TEST(QcnCheckerInvalid, RevisionClaimingTooMuchOnANonEmptyResult) {
  // Points 0 < 1 < 2: N_02 becomes ( < ), not ( < = ).
  const std::string err = invalid("qcn-proof 1\nname p\nvars 3\npoint 0\npoint 1\npoint 2\n"
                                  "con 0 1 <\ncon 1 2 <\nunsat\nr 0 2 1 < =\nend\n");
  EXPECT_EQ(err, "line 10: revision 0 2 1 claims ( < = ) but N_02 ∩ (N_01 ∘ N_12) = ( < )");
}

TEST(QcnCheckerInvalid, RevisionWithRepeatedVariables) {
  EXPECT_TRUE(contains(invalid(kCycleHeader + "r 0 0 1\nend\n"), "three distinct variables"));
}

TEST(QcnCheckerInvalid, EmptyOnANonEmptyRelation) {
  const std::string err = invalid(kCycleHeader + "empty 0 1\nend\n");
  EXPECT_EQ(err, "line 8: `empty 0 1` but N_01 = ( < )");
}

TEST(QcnCheckerInvalid, EmptyAfterRevisionsOfAnotherPair) {
  EXPECT_TRUE(contains(invalid(kCycleHeader + "r 0 2 1\nempty 0 1\nend\n"), "line 9:"));
}

TEST(QcnCheckerInvalid, SplitWhoseBranchesDoNotCoverTheLabel) {
  const std::string err = invalid(kSplitHeader +
                                  "split 0 1\n"
                                  "branch <\n"
                                  "r 0 1 2\n"
                                  "empty 0 1\n"
                                  "endsplit\n"
                                  "end\n");
  EXPECT_EQ(err, "line 12: the branches of the split at line 8 cover ( < ) but N_01 = ( < > )");
}

TEST(QcnCheckerInvalid, EachBranchStartsFromTheStateBeforeTheSplit) {
  // If branch < leaked into branch >, N_01 would be empty there.
  const std::string err = invalid(kSplitHeader +
                                  "split 0 1\n"
                                  "branch <\n"
                                  "r 0 1 2\n"
                                  "empty 0 1\n"
                                  "branch >\n"
                                  "empty 0 1\n"
                                  "endsplit\n"
                                  "end\n");
  EXPECT_EQ(err, "line 13: `empty 0 1` but N_01 = ( > )");
}

TEST(QcnCheckerInvalid, RevisionsInABranchDoNotLeakIntoTheNextBranch) {
  // N_01 emptied in branch < > (around a nested split) is restored for branch <.
  const std::string err = invalid(kSplitHeader +
                                  "split 0 1\n"
                                  "branch < >\n"
                                  "r 0 1 2\n"
                                  "split 0 2\n"
                                  "branch =\n"
                                  "empty 0 1\n"
                                  "endsplit\n"
                                  "branch <\n"
                                  "empty 0 1\n"
                                  "endsplit\n"
                                  "end\n");
  EXPECT_EQ(err, "line 16: `empty 0 1` but N_01 = ( < )");
}

TEST(QcnCheckerInvalid, BodyEndingWithoutRefutation) {
  EXPECT_EQ(invalid(kCycleHeader + "end\n"),
            "line 8: the body of the unsat proof ends without being refuted (no `empty` or `split` closes it)");
  EXPECT_EQ(invalid(kCycleHeader + "r 0 2 1\nend\n"),
            "line 9: the body of the unsat proof ends without being refuted (no `empty` or `split` closes it)");
}

TEST(QcnCheckerInvalid, BranchEndingWithoutRefutation) {
  const std::string first = invalid(kSplitHeader +
                                    "split 0 1\n"
                                    "branch <\n"
                                    "r 0 1 2\n"
                                    "branch >\n"
                                    "r 0 1 2\n"
                                    "empty 0 1\n"
                                    "endsplit\n"
                                    "end\n");
  EXPECT_EQ(first, "line 11: the block of the branch at line 9 ends without being refuted (no `empty` or `split` closes it)");
  const std::string last = invalid(kSplitHeader + "split 0 1\nbranch < >\nendsplit\nend\n");
  EXPECT_TRUE(contains(last, "line 10: the block of the branch at line 9")) << last;
}

TEST(QcnCheckerInvalid, SatModelViolatingAConstraint) {
  const std::string err = invalid("qcn-proof 1\nname v\nvars 3\npoint 2\ncon 0 1 < m\ncon 0 2 di\nsat\n"
                                  "x 0 0 2\nx 1 3 4\nx 2 2 2\nend\n");
  EXPECT_EQ(err, "line 6: the model violates con 0 2 ( di ): x lines 8 and 10 give ( fi )");
}

TEST(QcnCheckerInvalid, SatIntervalWithLoNotBelowHi) {
  EXPECT_EQ(invalid("qcn-proof 1\nname v\nvars 1\nsat\nx 0 3 3\nend\n"), "line 5: interval 0 has lo >= hi (3 3)");
  EXPECT_EQ(invalid("qcn-proof 1\nname v\nvars 1\nsat\nx 0 4 3\nend\n"), "line 5: interval 0 has lo >= hi (4 3)");
}

TEST(QcnCheckerInvalid, SatPointWithDistinctEndpoints) {
  EXPECT_EQ(invalid("qcn-proof 1\nname v\nvars 1\npoint 0\nsat\nx 0 1 2\nend\n"),
            "line 6: point 0 has lo != hi (1 2)");
}

TEST(QcnCheckerInvalid, SatMissingXLine) {
  EXPECT_EQ(invalid("qcn-proof 1\nname v\nvars 2\nsat\nx 1 0 1\nend\n"), "line 6: no x line for variable 0");
}

TEST(QcnCheckerInvalid, SatDuplicateXLine) {
  EXPECT_EQ(invalid("qcn-proof 1\nname v\nvars 1\nsat\nx 0 0 1\nx 0 0 1\nend\n"),
            "line 6: duplicate x line for variable 0 (first at line 5)");
}

TEST(QcnCheckerInvalid, UnsatClaimOnASatisfiableNetwork) {
  // 0 < 1 alone: no revision can empty anything; the claimed empty relation is wrong.
  const std::string err = invalid("qcn-proof 1\nname s\nvars 3\ncon 0 1 <\nunsat\nr 0 1 2\nempty 0 1\nend\n");
  EXPECT_EQ(err, "line 6: revision 0 1 2 claims ( ) but N_01 ∩ (N_02 ∘ N_21) = ( < )");
}

TEST(QcnCheckerInvalid, FirstErrorWinsAndParsingContinues) {
  const CheckReport r = check(kCycleHeader + "r 0 2 1 <\nr 0 1 2 >\nempty 0 1\nend\n" + kMixedSat);
  ASSERT_TRUE(r.readable) << r.error;
  ASSERT_EQ(r.proofs.size(), 2u);
  EXPECT_TRUE(contains(r.proofs[0].error, "line 8:"));
  EXPECT_EQ(r.proofs[0].revisions, 2u);
  EXPECT_TRUE(r.proofs[1].valid);
}

// ---------------------------------------------------------------------------------------
// Unreadable inputs: syntax and I/O errors.

TEST(QcnCheckerUnreadable, BadToken) {
  EXPECT_EQ(unreadable(kCycleHeader + "r 0 two 1\nempty 0 2\nend\n"),
            "mem:8: expected a variable index, found `two`");
  EXPECT_EQ(unreadable("qcn-proof 1\nname v\nvars 1\nsat\nx 0 1.5 3\nend\n"),
            "mem:5: expected a 64-bit integer endpoint, found `1.5`");
  EXPECT_TRUE(contains(unreadable("qcn-proof 1\nname v\nvars 1\nsat\nx 0 0 99999999999999999999\nend\n"),
                       "mem:5: expected a 64-bit integer"));
  EXPECT_TRUE(contains(unreadable("qcn-proof 1\nname v\nvars -3\nsat\nend\n"), "mem:3:"));
  EXPECT_TRUE(contains(unreadable("qcn-proof 1\nname v\nvars 2\nsat\nx 0 - 3\nend\n"), "mem:5:"));
}

TEST(QcnCheckerUnreadable, UnknownKeyword) {
  EXPECT_TRUE(contains(unreadable(kCycleHeader + "revise 0 2 1\nend\n"), "mem:8: expected `r`, `empty`"));
  EXPECT_TRUE(contains(unreadable("qcn-proof 1\nname v\nvars 1\ninterval 0\nsat\nend\n"),
                       "mem:4: expected `point`, `con`, `sat` or `unsat`, found `interval`"));
  EXPECT_TRUE(contains(unreadable("hello\n"), "mem:1: expected `qcn-proof 1`, found `hello`"));
  EXPECT_TRUE(contains(unreadable("qcn-proof 1\nname v\nvars 1\nsat\nr 0 1 2\nend\n"), "mem:5:"));
  EXPECT_TRUE(contains(unreadable("qcn-proof 1\nname v\nvars 1\nmaybe\nend\n"), "mem:4:"));
}

TEST(QcnCheckerUnreadable, UnknownRelationNameForTheSortPair) {
  const std::string pp = unreadable("qcn-proof 1\nname v\nvars 2\npoint 0\npoint 1\ncon 0 1 < d\nsat\nend\n");
  EXPECT_EQ(pp, "mem:6: unknown relation name `d` for the point-point pair (0, 1); expected one of < = >");
  EXPECT_TRUE(contains(unreadable("qcn-proof 1\nname v\nvars 2\npoint 1\ncon 0 1 s\nsat\nend\n"),
                       "interval-point pair (0, 1); expected one of > si di fi <"));
  EXPECT_TRUE(contains(unreadable(kCycleHeader + "r 0 2 1 ( )\nend\n"), "mem:8: unknown relation name `(`"));
  EXPECT_TRUE(contains(unreadable(kSplitHeader + "split 0 1\nbranch bi\n"), "mem:9: unknown relation name `bi`"));
}

TEST(QcnCheckerUnreadable, IndexOutOfRange) {
  EXPECT_EQ(unreadable(kCycleHeader + "r 0 3 1\nend\n"), "mem:8: variable index `3` out of range (vars 3)");
  EXPECT_TRUE(contains(unreadable("qcn-proof 1\nname v\nvars 2\npoint 2\nsat\nend\n"), "mem:4:"));
  EXPECT_TRUE(contains(unreadable("qcn-proof 1\nname v\nvars 2\ncon 0 7 <\nsat\nend\n"), "mem:4:"));
  EXPECT_TRUE(contains(unreadable("qcn-proof 1\nname v\nvars 2\nsat\nx 2 0 1\nend\n"), "mem:5:"));
  EXPECT_TRUE(contains(unreadable("qcn-proof 1\nname v\nvars 2\nsat\nx 99999999999999999999999 0 1\nend\n"),
                       "mem:5: variable index"));
  EXPECT_TRUE(contains(unreadable(kSplitHeader + "split 0 5\n"), "mem:8:"));
}

TEST(QcnCheckerUnreadable, MissingEnd) {
  EXPECT_EQ(unreadable(kCycleHeader + "r 0 2 1\nempty 0 2\n"),
            "mem:10: unexpected end of file: expected `end` (missing `end` of the proof at line 1)");
  EXPECT_TRUE(contains(unreadable("qcn-proof 1\nname v\nvars 1\nsat\nx 0 0 1\n"), "missing `end`"));
  EXPECT_TRUE(contains(unreadable("qcn-proof 1\nname v\nvars 1\n"), "missing `end`"));
  EXPECT_TRUE(contains(unreadable("qcn-proof 1\n"), "expected `name`"));
  EXPECT_TRUE(contains(unreadable(kSplitHeader + "split 0 1\nbranch <\nempty 0 1\n"), "missing `end`"));
}

TEST(QcnCheckerUnreadable, NoProofAtAll) {
  EXPECT_EQ(unreadable(""), "mem:1: no proof in the input (expected `qcn-proof 1`)");
  EXPECT_TRUE(contains(unreadable("% only\n\n% comments\n"), "mem:3: no proof in the input"));
}

TEST(QcnCheckerUnreadable, UnsupportedVersion) {
  EXPECT_TRUE(contains(unreadable("qcn-proof 2\nname v\nvars 0\nsat\nend\n"), "mem:1: unsupported proof version"));
  EXPECT_TRUE(contains(unreadable("qcn-proof\nname v\nvars 0\nsat\nend\n"), "mem:1:"));
  EXPECT_TRUE(contains(unreadable("qcn-proof 1 extra\nname v\nvars 0\nsat\nend\n"), "mem:1:"));
}

TEST(QcnCheckerUnreadable, HugeVars) {
  EXPECT_EQ(unreadable("qcn-proof 1\nname v\nvars 20001\nunsat\nend\n"),
            "mem:3: vars `20001` exceeds the checker's limit of 20000");
  EXPECT_TRUE(contains(unreadable("qcn-proof 1\nname v\nvars 18446744073709551616000\nunsat\nend\n"),
                       "exceeds the checker's limit"));
}

TEST(QcnCheckerUnreadable, MisplacedStructure) {
  // branch / endsplit outside a split, split without branch, r after empty, end inside a split.
  EXPECT_EQ(unreadable(kCycleHeader + "branch <\n"), "mem:8: `branch` outside a split");
  EXPECT_EQ(unreadable(kCycleHeader + "endsplit\n"), "mem:8: `endsplit` outside a split");
  EXPECT_EQ(unreadable(kSplitHeader + "split 0 1\nendsplit\nend\n"),
            "mem:9: a split needs at least one `branch` before `endsplit`");
  EXPECT_TRUE(contains(unreadable(kSplitHeader + "split 0 1\nr 0 1 2\n"), "mem:9: expected `branch` after the `split`"));
  EXPECT_EQ(unreadable(kCycleHeader + "r 0 2 1\nempty 0 2\nr 0 2 1\nend\n"),
            "mem:10: `r` after the block was closed at line 9; expected `end`");
  EXPECT_TRUE(contains(unreadable(kSplitHeader + "split 0 1\nbranch <\nempty 0 1\nempty 0 1\n"),
                       "expected `branch` or `endsplit`"));
  EXPECT_EQ(unreadable(kSplitHeader + "split 0 1\nbranch <\nempty 0 1\nend\n"),
            "mem:11: `end` inside the split at line 8 (missing `endsplit`)");
  EXPECT_TRUE(contains(unreadable("qcn-proof 1\nname v\nvars 2\ncon 0 1 <\npoint 0\nsat\nend\n"),
                       "mem:5: `point` after a `con`"));
  EXPECT_TRUE(contains(unreadable("qcn-proof 1\nname v\nvars 2\ncon 1 1 =\nsat\nend\n"), "mem:4:"));
  EXPECT_TRUE(contains(unreadable("qcn-proof 1\nvars 2\nsat\nend\n"), "mem:2: expected `name`"));
  EXPECT_TRUE(contains(unreadable("qcn-proof 1\nname v\nvars 2\nsat\nx 0 0 1 2\nend\n"), "mem:5: unexpected `2`"));
  EXPECT_TRUE(contains(unreadable("qcn-proof 1\nname v\nvars 2\nsat\nx 0 0\nend\n"), "mem:5:"));
  EXPECT_TRUE(contains(unreadable(kCycleHeader + "empty 0\n"), "mem:8:"));
  EXPECT_TRUE(contains(unreadable(kMixedSat + "garbage\n"), "mem:17:"));
}

TEST(QcnCheckerUnreadable, ProofsBeforeASyntaxErrorAreKept) {
  const CheckReport r = check(kMixedSat + kCycleHeader + "r 0 2 1 q\n");
  EXPECT_FALSE(r.readable);
  ASSERT_EQ(r.proofs.size(), 1u);
  EXPECT_TRUE(r.proofs[0].valid);
  EXPECT_FALSE(r.all_valid());
}

TEST(QcnCheckerUnreadable, BinaryGarbage) {
  std::string junk;
  for (int i = 0; i < 4096; ++i) junk += static_cast<char>((i * 7919 + 13) % 256);
  EXPECT_FALSE(check(junk).readable);
  std::string odd_name = "qcn-proof 1\nname ";
  odd_name += '\0';
  odd_name += '\x01';
  odd_name += static_cast<char>(0xff);
  odd_name += "\nvars 0\nsat\nend\n";
  const CheckReport r = check(odd_name);
  EXPECT_TRUE(r.all_valid()) << r.error;
}

TEST(QcnCheckerUnreadable, MissingFileAndDirectory) {
  const CheckReport r = check_proof_file("/nonexistent/dir/proof.txt");
  EXPECT_FALSE(r.readable);
  EXPECT_EQ(r.error, "/nonexistent/dir/proof.txt: cannot open: No such file or directory");
  const CheckReport d = check_proof_file("/");
  EXPECT_FALSE(d.readable);
  EXPECT_EQ(d.error, "/: is a directory, expected a file");
}

TEST(QcnChecker, ChecksAFileOnDisk) {
  const std::string path = std::string(COBA_BINARY_DIR) + "/test_proofs_tmp.qcnproof";
  {
    std::ofstream out(path);
    out << kMixedSat << kCycleHeader << "r 0 2 1\nempty 0 2\nend\n";
  }
  const CheckReport r = check_proof_file(path);
  std::remove(path.c_str());
  EXPECT_TRUE(r.readable) << r.error;
  EXPECT_EQ(r.proofs.size(), 2u);
  EXPECT_TRUE(r.all_valid());
}

// ---------------------------------------------------------------------------------------
// Limits and robustness.

std::string nested_splits(std::size_t depth) {
  // Each level splits 0 1 into < and >; the > branch is refuted at once, the < branch
  // holds the next level; the innermost < branch is refuted by a revision.
  std::string s = kSplitHeader;
  s.reserve(depth * 40);
  for (std::size_t k = 0; k < depth; ++k) s += "split 0 1\nbranch <\n";
  s += "r 0 1 2\nempty 0 1\n";
  for (std::size_t k = 0; k < depth; ++k) s += "branch >\nr 0 1 2\nempty 0 1\nendsplit\n";
  s += "end\n";
  return s;
}

TEST(QcnCheckerLimits, DeepNestingWithinTheLimitChecks) {
  const ProofVerdict v = one(nested_splits(100000));
  EXPECT_TRUE(v.valid) << v.error;
  EXPECT_EQ(v.splits, 100000u);
}

TEST(QcnCheckerLimits, NestingDeeperThanTheLimitIsRejected) {
  const std::string err = unreadable(nested_splits(100001));
  EXPECT_TRUE(contains(err, "nested deeper than the checker's limit of 100000")) << err;
}

TEST(QcnCheckerLimits, ManyRevisionsOnManyVariablesCheckQuickly) {
  // 1000 points in a chain 0 < 1 < ... < 999 < 0, refuted by deriving 0 < k for every k,
  // padded with 300000 revisions that change nothing.
  const int n = 1000;
  std::string s = "qcn-proof 1\nname big\nvars 1000\n";
  for (int i = 0; i < n; ++i) s += "point " + std::to_string(i) + "\n";
  for (int i = 0; i + 1 < n; ++i) s += "con " + std::to_string(i) + " " + std::to_string(i + 1) + " <\n";
  s += "con 999 0 <\nunsat\n";
  for (int pad = 0; pad < 300000; ++pad) {
    // N_a0 and N_0,a+1 are still universal: the revision re-derives N_a,a+1 = ( < ).
    const int a = 2 + pad % 996;
    s += "r " + std::to_string(a) + " " + std::to_string(a + 1) + " 0 <\n";
  }
  for (int k = 2; k < n - 1; ++k)
    s += "r 0 " + std::to_string(k) + " " + std::to_string(k - 1) + " <\n";
  s += "r 0 999 998\nempty 0 999\nend\n";
  const auto start = std::chrono::steady_clock::now();
  const ProofVerdict v = one(s);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_TRUE(v.valid) << v.error;
  EXPECT_EQ(v.revisions, 300000u + 998u);
  EXPECT_LT(seconds, 20.0);
}

}  // namespace
