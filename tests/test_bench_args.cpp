// The benches' option reader (bench/common.hpp ArgReader): every bench command reads its
// options through it, so a bad value gets the same one-line message and exit 2 everywhere.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "bench/common.hpp"

using augur::bench::ArgReader;

TEST(BenchArgs, ReadsEachKindOfValueAndRefusesBadOnes) {
  const std::vector<std::string> args{"--n", "7", "--x", "0.25", "--seeds", "3,4,5", "--law", "elastic", "--flag",
                                      "--list", "none", "--p", "0", "--n", "1,2", "--seeds", "3,,5", "--last"};
  ArgReader r(args, "augur bench test");
  std::int64_t n = 0;
  double x = 0;
  std::vector<std::int64_t> seeds, list{1};
  int law = -1;
  ASSERT_TRUE(r.next() && r.is("--n"));
  EXPECT_TRUE(r.integer(n, 1));
  EXPECT_EQ(n, 7);
  ASSERT_TRUE(r.next() && r.is("--x"));
  EXPECT_TRUE(r.number(x, 0, 1));
  EXPECT_EQ(x, 0.25);
  ASSERT_TRUE(r.next() && r.is("--seeds"));
  EXPECT_TRUE(r.integers(seeds, 1));
  EXPECT_EQ(seeds, (std::vector<std::int64_t>{3, 4, 5}));
  ASSERT_TRUE(r.next() && r.is("--law"));
  EXPECT_TRUE(r.choice(law, {"total", "elastic"}));
  EXPECT_EQ(law, 1);
  ASSERT_TRUE(r.next() && r.is("--flag")) << "a flag takes no value";
  ASSERT_TRUE(r.next() && r.is("--list"));
  EXPECT_TRUE(r.integers(list, 1, "none"));
  EXPECT_TRUE(list.empty());
  // refused: the value stays as it was
  ASSERT_TRUE(r.next() && r.is("--p"));
  EXPECT_FALSE(r.positive(x));
  EXPECT_EQ(x, 0.25);
  ASSERT_TRUE(r.next() && r.is("--n"));
  EXPECT_FALSE(r.integer(n, 1));
  EXPECT_EQ(n, 7);
  ASSERT_TRUE(r.next() && r.is("--seeds"));
  EXPECT_FALSE(r.integers(seeds, 1)) << "an empty item";
  EXPECT_EQ(seeds.size(), 3u);
  ASSERT_TRUE(r.next() && r.is("--last"));
  std::string s;
  EXPECT_FALSE(r.text(s)) << "no value after the last option";
  EXPECT_FALSE(r.next());
  EXPECT_EQ(r.unknown(), 2);
}
