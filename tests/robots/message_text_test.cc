// Text from a file echoed in a message: escaped (an ESC sequence in a robot file must not
// recolour the user's terminal) and cut to a readable length (an unknown key of 1 MB once made
// one line of 1 MB). Numbers in range errors in their shortest round-trip form.
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "physics/world.h"
#include "robots/loader.h"
#include "util/format.h"

namespace gaitlab {
namespace {

std::string load_error(const std::string& text) {
  try {
    world_for(parse_robot(text, "t.toml"));
  } catch (const LoadError& e) {
    return e.what();
  }
  return "(loaded)";
}

const std::string kBody =
    "[robot]\nname = \"r\"\n\n[[body]]\nname = \"b\"\nshape = \"box\"\nsize = [0.2, 0.2]\n"
    "position = [0.0, 0.1]\nmass = 1.0\n";

TEST(QuoteForMessage, EscapesWhatIsNotPrintableAscii) {
  EXPECT_EQ(quote_for_message("knee_l"), "'knee_l'");
  EXPECT_EQ(quote_for_message("\x1b[31mred\x1b[0m"), "'\\x1b[31mred\\x1b[0m'");
  EXPECT_EQ(quote_for_message("a\nb\tc\rd\x7f\xff"), "'a\\nb\\tc\\rd\\x7f\\xff'");
  EXPECT_EQ(quote_for_message("plain", '"'), "\"plain\"");
  EXPECT_EQ(quote_for_message("key", '\0'), "key");
}

TEST(QuoteForMessage, CutsLongTextAndSaysItsLength) {
  const std::string sixty(60, 'x');
  EXPECT_EQ(quote_for_message(sixty), "'" + sixty + "'");
  EXPECT_EQ(quote_for_message(std::string(5000, 'x')), "'" + sixty + "...' (5000 characters)");
  EXPECT_EQ(quote_for_message(std::string(61, 'x'), '\0'), sixty + "... (61 characters)");
}

// Found by fuzz_trajectory: 240 bytes of a path, each escaped to 4 characters, made a line of
// over 1000; escapes count as what they show.
TEST(QuoteForMessage, EscapesCountTowardsTheCut) {
  std::string fifteen;
  for (int i = 0; i < 15; ++i) fifteen += "\\x82";
  EXPECT_EQ(quote_for_message(std::string(100, '\x82')), "'" + fifteen + "...' (100 characters)");
}

TEST(QuoteForMessage, NumbersAreShortestRoundTrip) {
  EXPECT_EQ(format_double(std::numeric_limits<double>::max()), "1.7976931348623157e+308");
}

TEST(SafeMessages, ANameWithAnEscapeSequenceIsEchoedEscaped) {
  std::string text = kBody;
  text.replace(text.find("name = \"b\""), 10, "name = \"\\u001b[31mred\"");
  EXPECT_EQ(load_error(text),
            "t.toml:5:8: body #1: name: name \"\\x1b[31mred\" has a character other than "
            "letters, digits, '_', '-' and '.'; expected a plain name like \"knee_l\"");
}

TEST(SafeMessages, AnUnknownKeyOf5000CharactersIsCut) {
  const std::string key(5000, 'q');
  const std::string message = load_error(kBody + key + " = 1\n");
  EXPECT_EQ(message, "t.toml:10:1: body 'b': " + std::string(60, 'q') +
                         "... (5000 characters): unknown key; expected one of name, shape, size, "
                         "vertices, radius, length, position, angle, angle_deg, mass, segment, "
                         "density, friction, restitution, role, fixed, collision_group");
}

TEST(SafeMessages, AnUnknownWorldKeyIsCutAndEscaped) {
  // A bare key cannot hold ESC: a quoted one can, escaped.
  const std::string key = "\\u001b" + std::string(100, 'w');
  // The position is the value's (settings keep their value's), after the 112-byte key.
  const std::string expected =
      "t.toml:11:112: world: \\x1b" + std::string(56, 'w') + "... (101 characters): unknown key";
  EXPECT_EQ(load_error(kBody + "[world]\n\"" + key + "\" = 1\n").substr(0, expected.size()),
            expected);
}

TEST(SafeMessages, AStringValueIsCut) {
  std::string text = kBody;
  text.replace(text.find("\"box\""), 5, "\"" + std::string(300, 'c') + "\"");
  EXPECT_EQ(load_error(text), "t.toml:6:9: body 'b': shape: unknown shape '" +
                                  std::string(60, 'c') +
                                  "...' (300 characters); expected box, polygon, circle or "
                                  "capsule");
}

// Found by fuzz_robot_loader: toml++'s own description quotes what it saw, raw.
TEST(SafeMessages, ATomlSyntaxErrorIsEchoedEscaped) {
  std::string text = kBody;
  text.replace(text.find("mass = 1.0"), 10, "mass = na\x7fn");
  EXPECT_EQ(load_error(text),
            "t.toml:9:10: TOML syntax error: Error while parsing floating-point: expected 'nan', "
            "saw 'na\\x7f'");
}

// Found by fuzz_robot_loader: a long (plain) joint name echoed whole where a mirror does not
// name it back.
TEST(SafeMessages, AMirrorOfALongNameIsCut) {
  const std::string name(2000, 'h');
  const std::string joint = "[[joint]]\nparent = \"ground\"\nanchor = [0.0, 1.0]\n";
  const std::string text = kBody + joint + "name = \"" + name + "\"\nchild = \"b\"\n" +
                           "mirror = \"other\"\n" +
                           "[[body]]\nname = \"c\"\nshape = \"circle\"\nradius = 0.1\n"
                           "position = [1.0, 1.0]\nmass = 1.0\n" +
                           joint + "name = \"other\"\nchild = \"c\"\n";
  const std::string cut = "'" + std::string(60, 'h') + "...' (2000 characters)";
  const std::string cut_double = "\"" + std::string(60, 'h') + "...\" (2000 characters)";
  EXPECT_EQ(load_error(text), "t.toml:15:10: joint " + cut +
                                  ": mirror: joint 'other' does not name " + cut +
                                  " back; expected mirror = " + cut_double + " in joint 'other'");
}

}  // namespace
}  // namespace gaitlab
