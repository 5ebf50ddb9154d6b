// Issue 11: the JSON text parser's bounds (nesting depth, numbers that overflow), the plausible
// range rule of the binder, and the checksum of the replay's file set.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

#include "common/atomic_file.hpp"
#include "common/checksum.hpp"
#include "common/errors.hpp"
#include "common/json_binding.hpp"
#include "common/json_text.hpp"
#include "scratch_dir.hpp"

namespace jaia_aie {
namespace {

std::string parse_error(const std::string& text) {
  try {
    parse_json_text(text, "f.json");
  } catch (const InputError& error) {
    return error.what();
  }
  return "(no error)";
}

TEST(JsonText, NestingIsBoundedWithTheSpotOfTheFirstLevelTooDeep) {
  const std::string ok = std::string(kMaxJsonDepth, '[') + std::string(kMaxJsonDepth, ']');
  EXPECT_EQ(parse_error(ok), "(no error)");
  // 100,000 levels overflowed the stack before; the error names the 65th bracket.
  const std::string deep = "\n  " + std::string(100000, '[') + std::string(100000, ']');
  EXPECT_EQ(parse_error(deep), "f.json:2:" + std::to_string(3 + kMaxJsonDepth) +
                                   ": JSON nested deeper than 64 levels of arrays and objects");
  // Brackets inside strings (escaped quotes included) are text, not nesting.
  const std::string in_string = "{\"a\": \"\\\"" + std::string(1000, '[') + "\"}";
  EXPECT_EQ(parse_error(in_string), "(no error)");
}

TEST(JsonText, NumberBeyondADoubleIsAnInputErrorWithItsPosition) {
  EXPECT_EQ(parse_error("{\"step_s\":\n 1e999}"),
            "f.json:2:2: number 1e999 is too large (expected a finite number, at most about "
            "1.8e308 in magnitude)");
  EXPECT_EQ(parse_error("[-2e308]").rfind("f.json:1:2: number -2e308 is too large", 0), 0u);
  // Underflow is harmless (it reads as 0 or a subnormal) and so is a number in a string.
  EXPECT_EQ(parse_error("[1e-999, \"1e999\"]"), "(no error)");
}

TEST(NumberRule, RangeStatesItsBoundsAsWritten) {
  const NumberRule rule = number_rule::range(1e-4, 0.05);
  EXPECT_EQ(rule.expectation, "a number from 1e-4 to 0.05");
  EXPECT_TRUE(rule.valid(1e-4));
  EXPECT_FALSE(rule.valid(1e-12));
  EXPECT_EQ(number_rule::range(0.0, 1e5).expectation, "a number from 0 to 1e5");
  const NumberRule quantum = number_rule::zero_or_range(1e-9, 1.0);
  EXPECT_TRUE(quantum.valid(0.0));
  EXPECT_FALSE(quantum.valid(5e-324));
}

TEST(AtomicOutputFile, ChecksumsTheBytesAsWrittenInAnyPieces) {
  // Single characters, small writes and writes larger than the stream's 64 kB buffer, mixed:
  // the file holds exactly the bytes, and its checksum is the one-shot hash of them.
  const test::ScratchDir scratch;
  const std::string path = scratch.file("checksum.txt");
  std::string expected;
  {
    AtomicOutputFile file(path);
    for (int round = 0; round < 40; ++round) {
      const std::string piece(static_cast<std::size_t>(round * round * 97 % 150001),
                              static_cast<char>('a' + round % 26));
      file.stream() << round << ',';
      file.stream().write(piece.data(), static_cast<std::streamsize>(piece.size()));
      file.stream().put('\n');
      expected += std::to_string(round) + "," + piece + "\n";
    }
    file.commit();
    EXPECT_EQ(file.bytes(), expected.size());
    EXPECT_EQ(checksum_hex(file.xxh3_64()),
              checksum_hex(xxh3_64(expected.data(), expected.size())));
  }
  std::ifstream in(path, std::ios::binary);
  const std::string written((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(written, expected);
  std::remove(path.c_str());
}

TEST(Checksum, Xxh3MatchesXxhsum) {
  // Values printed by xxhsum 0.8.1 (`xxhsum -H3`, another program) for the same bytes.
  auto of = [](const std::string& text) { return checksum_hex(xxh3_64(text.data(), text.size())); };
  EXPECT_EQ(of(""), "2d06800538d394c2");
  EXPECT_EQ(of("abc"), "78af5f94892f3950");
}

}  // namespace
}  // namespace jaia_aie
