#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <stdexcept>

#include "mortonplan/core/choice.hpp"
#include "mortonplan/core/error.hpp"
#include "mortonplan/core/params.hpp"
#include "support/expect_throw.hpp"

namespace mortonplan {
namespace {

enum class Colour : std::uint8_t { Red, Green, Blue };
constexpr std::array<Choice<Colour>, 3> kColours{
    {{"red", Colour::Red}, {"green", Colour::Green}, {"blue", Colour::Blue}}};

struct Inner {
  double gain = 0.25;
  bool on = true;
  static const ParamTable<Inner>& table() {
    static const ParamTable<Inner> t =
        ParamTable<Inner>().real("gain", &Inner::gain, 0.0, 1.0, "a gain").boolean("on", &Inner::on, "a switch");
    return t;
  }
};

struct Outer {
  int count = -3;
  std::size_t size = 4096;
  std::uint32_t small = 7;
  Colour colour = Colour::Green;
  Inner inner{0.5, false};  // overrides Inner's own defaults
  static const ParamTable<Outer>& table() {
    static const ParamTable<Outer> t = ParamTable<Outer>()
                                           .integer("count", &Outer::count, -10, 10, "a count")
                                           .integer("size", &Outer::size, 1, 1 << 20, "a size [bytes]")
                                           .integer("small", &Outer::small, 0, 100, "a small one")
                                           .choice("colour", &Outer::colour, kColours, "a colour")
                                           .nested(&Outer::inner, Inner::table());
    return t;
  }
};

TEST(ParamTable, SpecsTakeTheirDefaultsFromTheStruct) {
  const std::vector<ParamSpec> specs = Outer::table().specs();
  ASSERT_EQ(specs.size(), 6u);
  EXPECT_EQ(specs[0].name, "count");
  EXPECT_EQ(specs[0].kind, ParamKind::Integer);
  EXPECT_EQ(specs[0].default_value, "-3");
  EXPECT_EQ(specs[0].min, -10);
  EXPECT_EQ(specs[0].max, 10);
  EXPECT_EQ(specs[0].description, "a count");
  EXPECT_EQ(specs[1].default_value, "4096");
  EXPECT_EQ(specs[3].kind, ParamKind::Choice);
  EXPECT_EQ(specs[3].default_value, "green");
  EXPECT_EQ(specs[3].choices, (std::vector<std::string>{"red", "green", "blue"}));
  EXPECT_EQ(specs[4].name, "gain");
  EXPECT_EQ(specs[4].default_value, "0.5");  // Outer's initialiser of `inner`, not Inner{}'s 0.25
  EXPECT_EQ(specs[5].default_value, "false");
  EXPECT_EQ(Inner::table().specs()[0].default_value, "0.25");
}

TEST(ParamTable, ReadsEveryMemberAndParsesChoicesOnce) {
  ParamSet set(Outer::table().specs());
  const Outer d = Outer::table().read(set);
  EXPECT_EQ(d.count, -3);
  EXPECT_EQ(d.size, 4096u);
  EXPECT_EQ(d.small, 7u);
  EXPECT_EQ(d.colour, Colour::Green);
  EXPECT_EQ(d.inner.gain, 0.5);
  EXPECT_FALSE(d.inner.on);
  set.set("count", "10");
  set.set("size", "1048576");
  set.set("small", "0");
  set.set("colour", "blue");
  set.set("gain", "0.125");
  set.set("on", "true");
  const Outer o = Outer::table().read(set);
  EXPECT_EQ(o.count, 10);
  EXPECT_EQ(o.size, 1048576u);
  EXPECT_EQ(o.small, 0u);
  EXPECT_EQ(o.colour, Colour::Blue);
  EXPECT_EQ(o.inner.gain, 0.125);
  EXPECT_TRUE(o.inner.on);
}

TEST(ParamTable, BadValuesAndUnknownChoicesAreErrors) {
  ParamSet set(Outer::table().specs());
  EXPECT_THROWS_MESSAGE(set.set("colour", "purple"), InputError,
                        testing::StrEq("--colour: expected one of red|green|blue, got 'purple'"));
  EXPECT_THROWS_MESSAGE(set.set("count", "11"), InputError, testing::StartsWith("--count: 11 is out of range"));
  EXPECT_THROWS_MESSAGE(set.set("gain", "nan"), InputError, testing::StartsWith("--gain: "));
  // Numbers beyond what the type holds are out of the flag's range, not "not an integer".
  EXPECT_THROWS_MESSAGE(set.set("count", "99999999999999999999"), InputError,
                        testing::StartsWith("--count: 99999999999999999999 is out of range ["));
  EXPECT_THROWS_MESSAGE(set.set("gain", "1e999"), InputError, testing::StartsWith("--gain: 1e999 is out of range ["));
  EXPECT_THROWS_MESSAGE(set.set("gain", "1e-400"), InputError,
                        testing::StartsWith("--gain: '1e-400' underflows (a nonzero double's magnitude is at least"));
  // A ParamSet that lacks a bound name cannot be read silently with a default.
  const ParamSet partial(Inner::table().specs());
  EXPECT_THROWS_MESSAGE(Outer::table().read(partial), InputError, "--count: unknown parameter");
  EXPECT_THROWS_MESSAGE(parse_choice(kColours, "Red", "--colour"), InputError,
                        testing::StrEq("--colour: expected one of red|green|blue, got 'Red'"));
  EXPECT_EQ(parse_choice(kColours, "red", "x"), Colour::Red);
  EXPECT_EQ(choice_name(kColours, Colour::Blue), "blue");
  EXPECT_EQ(choice_name(kColours, static_cast<Colour>(9)), "unknown");
  EXPECT_EQ(choice_list(kColours, ", "), "red, green, blue");
}

// Found by fuzz_params: a name or value holding a carriage return or line feed was quoted as it
// was, making the message two lines.
TEST(ParamTable, MessagesQuotingControlCharactersStayOneLine) {
  ParamSet set(Outer::table().specs());
  EXPECT_THROWS_MESSAGE(set.set("col\rour", "red"), InputError, testing::StartsWith("--col our: unknown parameter"));
  EXPECT_THROWS_MESSAGE(set.set("colour", "re\nd"), InputError,
                        testing::StrEq("--colour: expected one of red|green|blue, got 're d'"));
  EXPECT_THROWS_MESSAGE(set.set("gain", "1\r5"), InputError, testing::StrEq("--gain: expected a number, got '1 5'"));
  EXPECT_THROWS_MESSAGE(throw InputError("a\r\nb"), InputError, testing::StrEq("a  b"));
}

TEST(ParamTable, DeclarationMistakesAreCaught) {
  struct S {
    int a = 0;
    std::uint8_t b = 0;
  };
  ParamTable<S> t;
  t.integer("a", &S::a, 0, 1, "");
  EXPECT_THROW(t.integer("a", &S::a, 0, 1, ""), std::logic_error);    // the same name twice
  EXPECT_THROW(t.integer("b", &S::b, 0, 300, ""), std::logic_error);  // 300 does not fit a uint8_t
  EXPECT_THROW(t.integer("b", &S::b, -1, 3, ""), std::logic_error);   // nor does -1
  EXPECT_THROW(t.integer("c", &S::a, 5, 1, ""), std::logic_error);    // empty range
  EXPECT_NO_THROW(t.integer("b", &S::b, 0, 255, ""));
}

}  // namespace
}  // namespace mortonplan
