// Strict YAML reading: values, defaults, and the text of every kind of error.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>

#include "drnsim/core/error.h"
#include "drnsim/core/yaml_reader.h"

namespace drnsim {
namespace {

using ::testing::HasSubstr;

std::string Error(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(YamlMap, ReadsValuesAndDefaults) {
  YamlMap m = YamlMap::LoadString("a: 1.5\nb: 3\nc: true\nd: text\nv: [1, 2, 3]\n", "f.yaml");
  EXPECT_DOUBLE_EQ(m.GetDouble("a"), 1.5);
  EXPECT_EQ(m.GetInt("b"), 3);
  EXPECT_TRUE(m.GetBool("c"));
  EXPECT_EQ(m.GetString("d"), "text");
  auto v = m.GetVector<3>("v");
  EXPECT_EQ(v[2], 3.0);
  EXPECT_DOUBLE_EQ(m.GetDouble("missing", 7.0), 7.0);
  EXPECT_NO_THROW(m.Finish());
}

TEST(YamlMap, UnknownKeyNamesLineKeyAndTheKnownKeys) {
  YamlMap m = YamlMap::LoadString("alpha: 1\nsub:\n  x: 1\n  y: 2\n", "f.yaml");
  m.GetDouble("alpha");
  YamlMap sub = m.GetMap("sub");
  sub.GetDouble("x");
  std::string msg = Error([&] { sub.Finish(); });
  EXPECT_EQ(msg, "f.yaml:4: key 'sub.y': got an unknown key, expected one of: x");
  EXPECT_NO_THROW(m.Finish());
}

TEST(YamlMap, TypeErrors) {
  YamlMap m = YamlMap::LoadString("a: abc\nb: 2.5\nc: maybe\nd: [1, x]\ne: {k: 1}\n", "f.yaml");
  EXPECT_EQ(Error([&] { m.GetDouble("a"); }),
            "f.yaml:1: key 'a': got 'abc', expected a finite number");
  EXPECT_EQ(Error([&] { m.GetInt("b"); }), "f.yaml:2: key 'b': got '2.5', expected an integer");
  EXPECT_EQ(Error([&] { m.GetBool("c"); }),
            "f.yaml:3: key 'c': got 'maybe', expected true or false");
  EXPECT_THAT(Error([&] { m.GetNumberList("d", 2, std::nullopt); }), HasSubstr("item 'x'"));
  EXPECT_EQ(Error([&] { m.GetString("e"); }),
            "f.yaml:5: key 'e': got a mapping, expected a string");
  EXPECT_THAT(Error([&] { m.GetDouble("zzz"); }), HasSubstr("the key is missing"));
}

TEST(YamlMap, DocumentErrors) {
  EXPECT_THAT(Error([] { YamlMap::LoadString("", "e.yaml"); }), HasSubstr("an empty document"));
  EXPECT_THAT(Error([] { YamlMap::LoadString("- 1\n- 2\n", "e.yaml"); }),
              HasSubstr("expected a YAML mapping"));
  EXPECT_THAT(Error([] { YamlMap::LoadString("a: [1,\n", "e.yaml"); }), HasSubstr("invalid YAML"));
  EXPECT_THAT(Error([] { YamlMap::LoadFile("/no/such.yaml"); }), HasSubstr("/no/such.yaml"));
}

TEST(YamlMap, ListsOfMappingsCarryIndexedPaths) {
  YamlMap m = YamlMap::LoadString("items:\n  - {a: 1}\n  - 5\n", "f.yaml");
  EXPECT_EQ(Error([&] { m.GetMapList("items"); }),
            "f.yaml:3: key 'items[1]': got '5', expected a mapping");
}

}  // namespace
}  // namespace drnsim
