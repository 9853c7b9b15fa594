// The sub-commands' option reader (app/args.hpp), and the sub-command example of
// docs/architecture.md compiled and run as it stands there.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "app/args.hpp"

using augur::app::Args;
using augur::app::ArgsError;

namespace {

// docs/architecture.md, "A sub-command" (ExampleIsTheDocsText keeps the two equal)
int cmd_hello(const std::vector<std::string>& args) {
  augur::app::Args a(args, "augur hello");
  if (a.help()) return std::puts("usage: augur hello [--name N]"), 0;
  const std::string name = a.value("--name").value_or("world");
  a.positional(0);  // anything else is an error: exit 2 with its message
  std::printf("hello %s\n", name.c_str());
  return 0;
}

std::string slurp(const std::string& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(Args, OptionsFlagsAndPositionals) {
  Args a({"case.yaml", "--set", "a=1", "--quiet", "--set", "b=2", "--threads", "4", "--out", "x", "--out", "y"}, "augur run");
  EXPECT_FALSE(a.help());
  EXPECT_EQ(a.values("--set"), (std::vector<std::string>{"a=1", "b=2"}));
  EXPECT_TRUE(a.flag("--quiet"));
  EXPECT_FALSE(a.flag("--json"));
  EXPECT_EQ(a.integer("--threads", 0, 1, 1024), 4);
  EXPECT_EQ(a.value("--out"), "y");  // the later wins
  EXPECT_EQ(a.integer("--checkpoint-every", 600, 0, 100), 600);
  EXPECT_EQ(a.positional(1), std::vector<std::string>{"case.yaml"});
}

TEST(Args, EveryMistakeIsOneMessage) {
  auto message = [](std::vector<std::string> v, auto&& f) {
    try {
      Args a(std::move(v), "augur run");
      f(a);
    } catch (const ArgsError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message({"--threads"}, [](Args& a) { a.integer("--threads", 0, 1, 8); }), "--threads needs a value (see augur run --help)");
  EXPECT_EQ(message({"--threads", "x"}, [](Args& a) { a.integer("--threads", 0, 1, 8); }),
            "--threads x: expected an integer in [1, 8]");
  EXPECT_EQ(message({"--threads", "9"}, [](Args& a) { a.integer("--threads", 0, 1, 8); }),
            "--threads 9: expected an integer in [1, 8]");
  EXPECT_EQ(message({"--frobnicate"}, [](Args& a) { a.positional(1); }), "unknown option --frobnicate (see augur run --help)");
  EXPECT_EQ(message({"a.yaml", "b.yaml"}, [](Args& a) { a.positional(1); }), "one scenario file only (got a.yaml and b.yaml)");
  EXPECT_TRUE(Args({"-h"}, "augur run").help());
}

TEST(Args, DocsSubCommandExampleRuns) {
  testing::internal::CaptureStdout();
  EXPECT_EQ(cmd_hello({"--name", "auger"}), 0);
  EXPECT_EQ(testing::internal::GetCapturedStdout(), "hello auger\n");
  EXPECT_THROW(cmd_hello({"--nmae", "auger"}), ArgsError);
}

// the function above is the docs' example, character for character
TEST(Args, ExampleIsTheDocsText) {
  const std::string doc = slurp(std::string(AUGUR_SOURCE_DIR) + "/docs/architecture.md");
  const std::string here = slurp(std::string(AUGUR_SOURCE_DIR) + "/tests/test_args.cpp");
  const std::string start = "int cmd_hello(", end = "\n}\n";
  const auto d0 = doc.find(start), h0 = here.find(start);
  ASSERT_NE(d0, std::string::npos);
  ASSERT_NE(h0, std::string::npos);
  EXPECT_EQ(doc.substr(d0, doc.find(end, d0) + end.size() - d0), here.substr(h0, here.find(end, h0) + end.size() - h0));
}
