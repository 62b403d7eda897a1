// Tests for proto/convert/case_resolve.cpp under hostile input: random bytes, mutated case files, extreme
// values of every type in every field, deep nesting and random overrides must never crash ResolveCase or
// ValidateCase, and must always give either problems or a case that resolves again to itself.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "case_convert.h"
#include "mudcrack/scene.h"

namespace mudcrack {
namespace {

using nlohmann::json;

class CaseResolveFuzzTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_FALSE(Presets().empty());
    CaseSpec c;
    ASSERT_TRUE(GetPreset(Presets().front().name, &c).ok());
    c.preset = "";
    valid_json_ = CaseToJson(c);
    valid_ = json::parse(valid_json_);
    CollectPaths(valid_, "", &leaf_paths_);
  }

  static void CollectPaths(const json& j, const std::string& path, std::vector<std::string>* out) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string p = path.empty() ? it.key() : path + "." + it.key();
      if (it->is_object()) CollectPaths(*it, p, out);
      else out->push_back(p);
    }
  }

  // A value a hostile or careless user might write, of any JSON type.
  json Extreme() {
    static const std::vector<json> kValues = {
        json(1e308), json(-1e308), json(5e-324), json(-0.0), json(0), json(-1), json(1),
        json(std::numeric_limits<int64_t>::max()), json(std::numeric_limits<int64_t>::min()),
        json(std::numeric_limits<uint64_t>::max()), json(2147483648.0), json(1.5), json("NaN"), json("Infinity"),
        json("-Infinity"), json(""), json("1e999"), json("18446744073709551616"), json(std::string(3000, 'x')),
        json(true), json(false), json(nullptr), json::array(), json::object(), json::array({1, "a", nullptr}),
        json::array({json::array({1})}), json({{"x", json::array({1, 2})}, {"y", json::array({3})}}),
        json({{"x", json::array({2, 1})}, {"y", json::array({1, 1})}}), json("rectangular"), json("\u00b5m")};
    return kValues[rng_() % kValues.size()];
  }

  std::string RandomBytes(size_t max_len) {
    std::string s(rng_() % max_len, '\0');
    for (char& ch : s) ch = static_cast<char>(rng_() % 256);
    return s;
  }

  // The valid case text with a few random byte edits.
  std::string MutatedText() {
    std::string s = valid_json_;
    const int edits = 1 + static_cast<int>(rng_() % 6);
    static const std::string kAlphabet = "{}[]\",:0123456789.eE+-tfnul \\x";
    for (int k = 0; k < edits && !s.empty(); ++k) {
      const size_t at = rng_() % s.size();
      switch (rng_() % 3) {
        case 0: s[at] = kAlphabet[rng_() % kAlphabet.size()]; break;
        case 1: s.erase(at, 1 + rng_() % 8); break;
        default: s.insert(at, 1, kAlphabet[rng_() % kAlphabet.size()]); break;
      }
    }
    return s;
  }

  // The valid case with random fields replaced by extreme values (sometimes inside a list).
  std::string MutatedFields() {
    json j = valid_;
    const int edits = 1 + static_cast<int>(rng_() % 4);
    for (int k = 0; k < edits; ++k) {
      const std::string& path = leaf_paths_[rng_() % leaf_paths_.size()];
      json* node = &j;
      size_t start = 0;
      while (true) {
        const size_t dot = path.find('.', start);
        node = &(*node)[path.substr(start, dot == std::string::npos ? std::string::npos : dot - start)];
        if (dot == std::string::npos) break;
        start = dot + 1;
      }
      if (node->is_array() && !node->empty() && rng_() % 2) (*node)[rng_() % node->size()] = Extreme();
      else *node = Extreme();
    }
    if (rng_() % 8 == 0) j["unknown_" + std::to_string(rng_() % 100)] = Extreme();
    return j.dump();
  }

  std::string RandomOverride() {
    static const std::vector<std::string> kValues = {"1e308", "-1", "nan", "NaN", "inf", "[1,2", "[]", "{}", "true",
                                                     "\"", "1,2,3", "{\"x\":[1]}", "", "=", "[[[[1]]]]", "0x10"};
    const std::string& path = leaf_paths_[rng_() % leaf_paths_.size()];
    std::string o = path;
    switch (rng_() % 4) {
      case 0: o += "[" + std::to_string(rng_() % 4) + "]"; break;
      case 1: o += ".deeper"; break;
      default: break;
    }
    return o + "=" + kValues[rng_() % kValues.size()];
  }

  // The invariants: problems exactly when the status fails; a resolved case validates without
  // crashing and resolves again to itself from its own JSON.
  void Check(const std::string& text, const std::vector<std::string>& overrides = {}) {
    CaseSpec c;
    std::vector<FieldViolation> problems;
    const Status s = ResolveCase(text, overrides, &c, &problems);
    ASSERT_EQ(s.ok(), problems.empty()) << s.ToString();
    if (!s.ok()) {
      for (const FieldViolation& v : problems) ASSERT_FALSE(v.description.empty());
      ++failed_;
      return;
    }
    ++resolved_;
    if (ValidateCase(c).empty()) ++valid_cases_;
    CaseSpec again;
    const std::string printed = CaseToJson(c);
    const Status s2 = ResolveCase(printed, {}, &again);
    ASSERT_TRUE(s2.ok()) << s2.ToString() << "\n" << printed;
    ASSERT_EQ(CaseToJson(again), printed);
  }

  std::mt19937_64 rng_{20240601};
  std::string valid_json_;
  json valid_;
  std::vector<std::string> leaf_paths_;
  int failed_ = 0, resolved_ = 0, valid_cases_ = 0;
};

TEST_F(CaseResolveFuzzTest, RandomBytesNeverCrash) {
  for (int k = 0; k < 400; ++k) Check(RandomBytes(300));
  EXPECT_EQ(resolved_ + failed_, 400);
  EXPECT_GT(failed_, 390);  // random bytes are almost never a JSON object
}

TEST_F(CaseResolveFuzzTest, MutatedCaseTextNeverCrashes) {
  for (int k = 0; k < 600; ++k) Check(MutatedText());
  EXPECT_GT(failed_, 0);
  EXPECT_GT(resolved_, 0);  // some edits only change a number
}

TEST_F(CaseResolveFuzzTest, ExtremeValuesInAnyFieldNeverCrash) {
  for (int k = 0; k < 1500; ++k) Check(MutatedFields());
  EXPECT_GT(failed_, 0);
  EXPECT_GT(resolved_, 0);
  EXPECT_LT(valid_cases_, resolved_);  // extreme values that do resolve are mostly refused by ValidateCase
}

TEST_F(CaseResolveFuzzTest, RandomOverridesNeverCrash) {
  for (int k = 0; k < 800; ++k) {
    std::vector<std::string> overrides;
    for (int n = static_cast<int>(rng_() % 4); n > 0; --n) overrides.push_back(RandomOverride());
    if (rng_() % 4 == 0) overrides.push_back(RandomBytes(40));
    Check(valid_json_, overrides);
  }
  EXPECT_GT(failed_, 0);
  EXPECT_GT(resolved_, 0);
}

TEST_F(CaseResolveFuzzTest, DeepNestingIsRefusedNotRecursedInto) {
  for (size_t depth : {65u, 1000u, 200000u}) {
    Check(std::string(depth, '['));
    Check(std::string(depth, '[') + std::string(depth, ']'));
    std::string objects;
    for (size_t k = 0; k < depth; ++k) objects += "{\"soil\":";
    Check(objects + "1" + std::string(depth, '}'));
  }
  EXPECT_EQ(resolved_, 0);
}

TEST_F(CaseResolveFuzzTest, HugeTextIsRefused) {
  Check("{\"scene\": \"" + std::string(20u << 20, 'a') + "\"}");
  EXPECT_EQ(failed_, 1);
}

}  // namespace
}  // namespace mudcrack
