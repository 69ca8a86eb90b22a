#include "navbench/node/args.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace navbench::node {
namespace {

Args makeArgs() {
  Args args("prog", "summary");
  args.option("speed", "1.5", "speed");
  args.option("names", "", "names");
  args.flag("fast", "fast");
  return args;
}

TEST(Args, DefaultsValuesAndFlags) {
  Args args = makeArgs();
  const char* argv[] = {"prog", "--names", "a,b", "--fast"};
  ASSERT_TRUE(args.parse(4, const_cast<char**>(argv)));
  EXPECT_DOUBLE_EQ(args.num("speed"), 1.5);
  EXPECT_EQ(args.list("names"), (std::vector<std::string>{"a", "b"}));
  EXPECT_TRUE(args.on("fast"));
}

TEST(Args, BadInputNamesTheArgument) {
  Args args = makeArgs();
  const char* argv[] = {"prog", "--speed=fast"};
  ASSERT_TRUE(args.parse(2, const_cast<char**>(argv)));
  try {
    args.num("speed");
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("--speed"), std::string::npos);
  }
  Args other = makeArgs();
  const char* unknown[] = {"prog", "--sped", "1"};
  EXPECT_THROW(other.parse(3, const_cast<char**>(unknown)), std::invalid_argument);
  const char* nan_value[] = {"prog", "--speed", "nan"};
  Args third = makeArgs();
  third.parse(3, const_cast<char**>(nan_value));
  EXPECT_THROW(third.num("speed"), std::invalid_argument);
}

}  // namespace
}  // namespace navbench::node

namespace navbench::node {
namespace {

TEST(Args, RepeatedOptionsKeepEveryValueInOrder) {
  Args args("prog", "summary");
  args.repeated("set", "KEY=VALUE");
  const char* argv[] = {"prog", "--set", "a=1", "--set=b.c=2"};
  ASSERT_TRUE(args.parse(4, const_cast<char**>(argv)));
  EXPECT_EQ(args.values("set"), (std::vector<std::string>{"a=1", "b.c=2"}));
  EXPECT_NE(args.help().find("(repeatable)"), std::string::npos);
}

}  // namespace
}  // namespace navbench::node
