// telegrasp::yaml's key checks (issue 22): each key of a mapping a plain name, given once (the first
// line named), and known; one wording, `FILE:LINE: FIELD: ...`, for every reader of a YAML mapping.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "telegrasp/yaml/keys.hpp"

using telegrasp::yaml::check_keys;
using telegrasp::yaml::key_problem;

namespace {

const std::vector<std::string> kKnown = {"rate_hz", "margin_m", "operator"};

std::string problem(const std::string& text, const std::string& field = "", const std::vector<std::string>& known = kKnown) {
  return key_problem(YAML::Load(text), "cfg.yaml", field, known);
}

}  // namespace

TEST(YamlKeys, KnownScalarKeysGivenOnceAreAccepted) {
  EXPECT_EQ(problem("rate_hz: 1000\nmargin_m: 0.001\n"), "");
  EXPECT_EQ(problem("{}"), "");
  // Without a list of known keys any name is accepted (a mapping of actuator names, say).
  EXPECT_EQ(problem("thumb: 1\nanything: 2\n", "rho_open", {}), "");
  // Not a mapping: no keys to check (the reader says what it expected instead).
  EXPECT_EQ(problem("[1, 2]"), "");
  EXPECT_EQ(problem("just text"), "");
}

TEST(YamlKeys, AKeyGivenTwiceIsRefusedNamingBothLines) {
  EXPECT_EQ(problem("rate_hz: 1000\nmargin_m: 0.001\nrate_hz: 500\n"),
            "cfg.yaml:3: rate_hz: given twice (first at line 1); expected each key once");
  EXPECT_EQ(key_problem(YAML::Load("operator:\n  seed: 1\n  seed: 2\n")["operator"], "cfg.yaml", "operator"),
            "cfg.yaml:3: operator.seed: given twice (first at line 2); expected each key once");
  // The same value twice is still refused: a duplicated key is a mistake, whatever it says.
  EXPECT_EQ(problem("{thumb: 0.05, thumb: 0.05}", "rho_open", {}),
            "cfg.yaml:1: rho_open.thumb: given twice (first at line 1); expected each key once");
}

TEST(YamlKeys, AKeyThatIsAListOrAMappingIsRefusedNamingItsKind) {
  EXPECT_EQ(problem("rate_hz: 1000\n? [a, b]\n: 1\n"),
            "cfg.yaml:2: (top level): a key that is a list; expected a plain name (one of: rate_hz, margin_m, operator)");
  EXPECT_EQ(problem("{x: 1}: 2\n", "", {}), "cfg.yaml:1: (top level): a key that is a mapping; expected a plain name");
  EXPECT_EQ(key_problem(YAML::Load("operator:\n  ? {a: 1}\n  : 2\n")["operator"], "cfg.yaml", "operator"),
            "cfg.yaml:2: operator: a key that is a mapping; expected a plain name");
  EXPECT_EQ(problem("~: 1\n", "", {}), "cfg.yaml:1: (top level): a key that is nothing; expected a plain name");
}

TEST(YamlKeys, AnUnknownKeyIsRefusedListingTheKnownOnes) {
  EXPECT_EQ(problem("ratehz: 1000\n"), "cfg.yaml:1: (top level): unknown key 'ratehz'; expected one of: rate_hz, margin_m, operator");
  EXPECT_EQ(problem("rate_hz: 1\nbogus: 1\n", "operator"),
            "cfg.yaml:2: operator: unknown key 'bogus'; expected one of: rate_hz, margin_m, operator");
}

TEST(YamlKeys, AKeyIsQuotedPrintableAndShort) {
  const std::string long_key(5000, 'k');
  const std::string msg = problem("? \"\\x01\\e" + long_key + "\"\n: 1\n");  // explicit: a plain key is at most 1024
  EXPECT_EQ(msg.find('\x01'), std::string::npos) << msg;
  EXPECT_EQ(msg.find('\x1b'), std::string::npos) << msg;
  EXPECT_NE(msg.find("'\\x01\\x1b"), std::string::npos) << msg;
  EXPECT_LT(msg.size(), 300u) << msg;
  const std::string twice = problem("? " + long_key + "\n: 1\n? " + long_key + "\n: 2\n", "sim", {});
  EXPECT_NE(twice.find("given twice (first at line 1)"), std::string::npos) << twice;
  EXPECT_LT(twice.size(), 300u) << twice;
}

TEST(YamlKeys, CheckKeysThrowsTheReadersOwnError) {
  struct ReaderError : std::runtime_error {
    using std::runtime_error::runtime_error;
  };
  EXPECT_NO_THROW(check_keys<ReaderError>(YAML::Load("rate_hz: 1\n"), "cfg.yaml", "", kKnown));
  try {
    check_keys<ReaderError>(YAML::Load("rate_hz: 1\nrate_hz: 2\n"), "cfg.yaml", "", kKnown);
    FAIL() << "no error";
  } catch (const ReaderError& e) {
    EXPECT_STREQ(e.what(), "cfg.yaml:2: rate_hz: given twice (first at line 1); expected each key once");
  }
}
