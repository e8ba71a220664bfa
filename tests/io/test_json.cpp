// io::parse_json: a repeated key is an error at the second key's pointer.
#include <gtest/gtest.h>

#include "coba/io/json.hpp"

namespace {

using coba::io::InputError;
using coba::io::parse_json;

TEST(Json, RepeatedKeyIsRejectedAtTheSecondKey) {
  nlohmann::json doc;
  InputError e;
  EXPECT_FALSE(parse_json(R"({"awards": [{"node": "a"}, {"node": "b", "start": 15, "start": 999}]})", doc, e));
  EXPECT_EQ(e.path, "/awards/1/start");
  EXPECT_EQ(e.message, "malformed JSON: the key \"start\" appears twice in one object (JSON keys must be unique)");
}

TEST(Json, RepeatedKeyPointerEscapesAndFollowsNesting) {
  nlohmann::json doc;
  InputError e;
  EXPECT_FALSE(parse_json(R"([[], {"a/b": {"x": [1, {"~k": 0, "~k": 1}]}}])", doc, e));
  EXPECT_EQ(e.path, "/1/a~1b/x/1/~0k");
  InputError top;
  EXPECT_FALSE(parse_json(R"({"a": 1, "b": {"a": 2}, "a": 3})", doc, top));
  EXPECT_EQ(top.path, "/a");
}

TEST(Json, SameKeyInSiblingObjectsIsFine) {
  nlohmann::json doc;
  InputError e;
  ASSERT_TRUE(parse_json(R"({"a": {"k": 1}, "b": {"k": 2}, "c": [{"k": 3}, {"k": 4}]})", doc, e)) << e.message;
  EXPECT_EQ(doc["c"][1]["k"], 4);
}

TEST(Json, SyntaxErrorNamesTheLine) {
  nlohmann::json doc;
  InputError e;
  EXPECT_FALSE(parse_json("{\n\"a\": 1,\n}", doc, e));
  EXPECT_EQ(e.line, 3);
  EXPECT_EQ(e.message.rfind("malformed JSON: parse error at line 3", 0), 0U) << e.message;
}

}  // namespace
