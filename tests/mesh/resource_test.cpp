// mesh/resource.h: saturating sizes against 128-bit arithmetic, byte sizes parsed and printed,
// the memory budget (system and --max-memory override) and the refusals' messages.
#include "mesh/resource.h"

#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <stdexcept>
#include <string>

using namespace subdiv;

// The exact reference: 128-bit integers (a GCC/Clang extension, hence __extension__ under -pedantic).
__extension__ typedef __int128 int128_ref;

TEST(Resource, SaturatingArithmeticEqualsExactArithmeticCapped) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < 100000; ++i) {
    const int sa = static_cast<int>(rng() % 62), sb = static_cast<int>(rng() % 62);
    const std::int64_t a = static_cast<std::int64_t>(rng() >> (64 - sa - 1)),
                       b = static_cast<std::int64_t>(rng() >> (64 - sb - 1));
    const int128_ref cap = kSizeCap;
    const int128_ref p = static_cast<int128_ref>(a) * b, s = static_cast<int128_ref>(a) + b;
    EXPECT_EQ(sat_mul(a, b), static_cast<std::int64_t>(p < cap ? p : cap)) << a << " * " << b;
    EXPECT_EQ(sat_add(a, b), static_cast<std::int64_t>(s < cap ? s : cap)) << a << " + " << b;
  }
  EXPECT_EQ(sat_mul(kSizeCap, 2), kSizeCap);
  EXPECT_EQ(sat_mul(0, kSizeCap), 0);
  EXPECT_EQ(sat_add(kSizeCap, kSizeCap), kSizeCap);
}

TEST(Resource, ByteSizesParseInBinaryUnits) {
  EXPECT_EQ(parse_byte_size("512M"), 512LL << 20);
  EXPECT_EQ(parse_byte_size("2G"), 2LL << 30);
  EXPECT_EQ(parse_byte_size("2GiB"), 2LL << 30);
  EXPECT_EQ(parse_byte_size("1.5g"), 3LL << 29);
  EXPECT_EQ(parse_byte_size("1T"), 1LL << 40);
  EXPECT_EQ(parse_byte_size("1048576"), 1LL << 20);
  for (const char* bad : {"", "G", "5", "1K", "-1G", "2Q", "nanG", "infG", "2000T", "1G2"})
    EXPECT_EQ(parse_byte_size(bad), -1) << bad;
  EXPECT_EQ(format_bytes(3LL << 29), "1.50 GiB");
  EXPECT_EQ(format_bytes(5LL << 20), "5.0 MiB");
  EXPECT_EQ(about_bytes(kSizeCap), "more than 2^60 bytes");
}

TEST(Resource, BudgetComesFromTheSystemUnlessOverridden) {
  // MemAvailable, independently parsed.
  std::ifstream in("/proc/meminfo");
  std::string key, unit;
  long long kib = -1, v;
  while (in >> key >> v >> unit)
    if (key == "MemAvailable:") kib = v;
  ASSERT_GT(kib, 0);
  const std::int64_t avail = available_memory_bytes();
  EXPECT_GT(avail, 0);
  EXPECT_LE(avail, kib * 1024 * 2);  // a moment later it may differ a little, a cgroup limit lowers it
  set_memory_budget(64LL << 20);
  EXPECT_EQ(memory_budget(), 64LL << 20);
  EXPECT_EQ(memory_budget_source(), "--max-memory");
  try {
    check_memory(100LL << 20, "thing");
    ADD_FAILURE() << "no refusal";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "thing needs about 100.0 MiB but only 64.0 MiB is available (--max-memory)");
  }
  EXPECT_NO_THROW(check_memory(10LL << 20, "thing"));
  set_memory_budget(0);
  EXPECT_EQ(memory_budget_source(), "MemAvailable");
}

TEST(Resource, OutputLargerThanTheDiskIsRefused) {
  const std::int64_t free = free_disk_bytes("/tmp/x");
  ASSERT_GT(free, 0);
  EXPECT_NO_THROW(check_output_size(1 << 20, "/tmp/x"));
  EXPECT_THROW(check_output_size(sat_mul(free, 4), "/tmp/x"), std::runtime_error);
  // A folder that does not exist yet is measured at its nearest existing ancestor.
  EXPECT_EQ(free_disk_bytes("/tmp/does/not/exist/x") > 0, true);
}
