// `view --script` files: each command becomes the events a user would make, in frame order;
// Windows line endings, a byte order mark and unordered lines parse as their plain twin; the
// limits are inclusive; malformed lines are one InputError naming file and line, and every file
// of tests/bad_inputs/view_script (EXPECTED.txt: file, line, text, defect) is rejected so.
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "app/viewer/view_script.h"
#include "base/input_error.h"
#include "support/test_data.h"

namespace crowdsynth {
namespace {

TEST(ViewScript, ParsesEveryCommand) {
  const std::vector<ScriptedEvent> s = parse_view_script(
      "# a test script\n"
      "at frame 8 key shift+Tab\n"
      "at frame 5 click 640 360   # centre\n"
      "\n"
      "at frame 8 key 2\n"
      "at frame 9 drag right 10 20 30.5 40\n"
      "at frame 10 scroll -1.5\n"
      "at frame 11 key space\n"
      "at frame 12 resize 480 270\n",
      "demo.txt");
  ASSERT_EQ(s.size(), 10u);
  // Sorted by frame; file order within a frame.
  EXPECT_EQ(s[0].frame, 5);
  EXPECT_EQ(s[0].event.type, ViewEvent::Type::Button);
  EXPECT_TRUE(s[0].event.pressed);
  EXPECT_EQ(s[0].event.x, 640.0f);
  EXPECT_EQ(s[0].event.y, 360.0f);
  EXPECT_FALSE(s[1].event.pressed);
  EXPECT_EQ(s[2].frame, 8);
  EXPECT_EQ(s[2].event.key, ViewKey::Tab);
  EXPECT_TRUE(s[2].event.shift);
  EXPECT_EQ(s[3].event.key, ViewKey::Digit);
  EXPECT_EQ(s[3].event.digit, 2);
  EXPECT_FALSE(s[3].event.shift);
  EXPECT_EQ(s[4].event.button, MouseButton::Right);
  EXPECT_EQ(s[5].event.type, ViewEvent::Type::Move);
  EXPECT_EQ(s[5].event.x, 30.5f);
  EXPECT_EQ(s[6].event.type, ViewEvent::Type::Button);
  EXPECT_FALSE(s[6].event.pressed);
  EXPECT_EQ(s[7].event.type, ViewEvent::Type::Scroll);
  EXPECT_EQ(s[7].event.scroll, -1.5f);
  EXPECT_EQ(s[8].event.key, ViewKey::Space);
  EXPECT_EQ(s[9].event.type, ViewEvent::Type::Resize);
  EXPECT_EQ(s[9].event.x, 480.0f);
  EXPECT_EQ(s[9].event.y, 270.0f);
}

TEST(ViewScript, ScriptedClickSendsTheSelectedGroup) {
  // The script's events through ViewControls: the click at the centre picks the orbit target.
  Camera cam;
  cam.position = glm::vec3(0.0f, 10.0f, -10.0f);
  cam.target = glm::vec3(3.0f, 0.0f, 4.0f);
  ViewControls c(CameraController(cam), 2, 3);
  for (const ScriptedEvent& e : parse_view_script("at frame 0 key tab\nat frame 1 click 320 180\n", "s"))
    c.handle(e.event, 640.0f, 360.0f);
  EXPECT_EQ(c.selected_group(), 1);
  const std::optional<glm::vec2> goal = c.take_goal();
  ASSERT_TRUE(goal.has_value());
  EXPECT_NEAR(goal->x, 3.0f, 1e-3f);
  EXPECT_NEAR(goal->y, 4.0f, 1e-3f);
}

void expect_error(const std::string& text, const std::string& message) {
  try {
    parse_view_script(text, "bad.txt");
    ADD_FAILURE() << "no error for: " << text;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
  }
}

TEST(ViewScript, BadLinesNameFileAndLine) {
  expect_error("at frame 1 click 1 2\nat frame 2 jump\n", "bad.txt:2: unknown command 'jump'");
  expect_error("frame 1 click 1 2\n", "bad.txt:1: a line starts with 'at frame N'");
  expect_error("at 1 click 1 2\n", "bad.txt:1: expected 'frame'");
  expect_error("at frame -1 key space\n", "bad.txt:1: frame number '-1' is out of range (whole numbers 0..1000000000)");
  expect_error("at frame 1.5 key space\n", "bad.txt:1: frame number '1.5' is out of range");
  expect_error("at frame x key space\n", "bad.txt:1: frame number 'x' is not a number");
  expect_error("at frame 1 click 10\n", "bad.txt:1: missing y");
  expect_error("at frame 1 click 10 abc\n", "bad.txt:1: y 'abc' is not a number");
  expect_error("at frame 1 click 10 20 30\n", "bad.txt:1: unexpected '30'");
  expect_error("at frame 1 key f13\n", "bad.txt:1: unknown key 'f13'");
  expect_error("at frame 1 drag sideways 1 2 3 4\n", "bad.txt:1: unknown mouse button 'sideways'");
  expect_error("at frame 1 scroll nan\n", "bad.txt:1: wheel notches 'nan' is not a number");
  expect_error("at frame 1 resize 8 100\n", "bad.txt:1: width '8' is out of range (whole pixels 16..8192)");
  expect_error("at frame 1 resize 100\n", "bad.txt:1: missing height");
}

// Frame, coordinate, wheel and line-length limits are inclusive; one step beyond is an error.
TEST(ViewScript, LimitsAreInclusive) {
  EXPECT_EQ(parse_view_script("at frame 1000000000 key q\n", "s").at(0).frame, 1000000000);
  expect_error("at frame 1000000001 key q\n", "bad.txt:1: frame number '1000000001' is out of range");
  const std::vector<ScriptedEvent> edge = parse_view_script("at frame 0 drag middle -16384 16384 16384 -16384\n", "s");
  ASSERT_EQ(edge.size(), 3u);
  EXPECT_EQ(edge[0].event.x, -16384.0f);
  EXPECT_EQ(edge[2].event.y, -16384.0f);
  expect_error("at frame 0 click 16384.5 0\n", "bad.txt:1: x '16384.5' is out of range (pixels in -16384..16384)");
  EXPECT_EQ(parse_view_script("at frame 0 scroll -100\n", "s").at(0).event.scroll, -100.0f);
  expect_error("at frame 0 scroll 100.5\n", "bad.txt:1: wheel notches '100.5' is out of range (-100..100)");
  EXPECT_EQ(parse_view_script("at frame 0 resize 8192 16\n", "s").at(0).event.x, 8192.0f);
  std::string line = "at frame 0 key q #";
  line.resize(4096, '-');
  EXPECT_EQ(parse_view_script(line + "\n", "s").size(), 1u);
  expect_error(line + "-\n", "bad.txt:1: line is 4097 bytes long (at most 4096)");
}

// --frames N shows frames 0..N-1: a command at frame N or later is an error naming its line;
// frames = 0 (run until closed) has no limit.
TEST(ViewScript, CommandsAfterTheLastFrameAreErrors) {
  const std::string text = "at frame 0 key tab\nat frame 7 key space\n";
  EXPECT_EQ(parse_view_script(text, "s", 8).size(), 2u);
  EXPECT_EQ(parse_view_script(text, "s", 0).size(), 2u);
  try {
    parse_view_script(text, "s.txt", 7);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "s.txt:2: frame 7 is never shown (--frames 7 shows frames 0..6)");
  }
}

// A script saved on Windows (byte order mark, CRLF, tabs), with lines out of frame order and
// upper-case keys, gives the same events as its plain twin; each event keeps its line.
TEST(ViewScript, WindowsEndingsAndUnorderedLinesParseAsThePlainTwin) {
  const std::string plain = "at frame 1 key tab\nat frame 2 click 320 180\nat frame 3 scroll 2\n";
  const std::string windows = "\xEF\xBB\xBF# saved by Notepad\r\nat frame 3\tscroll 2\r\n\r\nat frame 1 key TAB\r\n"
                              "at frame 2 click 320 180 # centre\r\n";
  const std::vector<ScriptedEvent> a = parse_view_script(plain, "a"), b = parse_view_script(windows, "b");
  ASSERT_EQ(a.size(), 4u);
  ASSERT_EQ(b.size(), a.size());
  for (size_t i = 0; i < a.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(a[i].frame, b[i].frame);
    EXPECT_EQ(a[i].event.type, b[i].event.type);
    EXPECT_EQ(a[i].event.key, b[i].event.key);
    EXPECT_EQ(a[i].event.pressed, b[i].event.pressed);
    EXPECT_EQ(a[i].event.x, b[i].event.x);
    EXPECT_EQ(a[i].event.y, b[i].event.y);
    EXPECT_EQ(a[i].event.scroll, b[i].event.scroll);
  }
  EXPECT_EQ(a[0].line, 1);
  EXPECT_EQ(b[0].line, 4);  // the key line, after the comment, the scroll and a blank line
  EXPECT_EQ(b[3].line, 2);
}

TEST(ViewScript, EveryCorpusFileIsRejectedWithFileLineAndReason) {
  const std::filesystem::path dir = test::source_dir() / "tests" / "bad_inputs" / "view_script";
  for (const test::CorpusCase& c : test::corpus_cases(dir, ".txt", 4, 30)) {
    SCOPED_TRACE(c.name);
    const std::filesystem::path& path = c.path;
    const int line = std::stoi(c.fields[1]);
    const std::string& text = c.fields[2];
    try {
      load_view_script(path, 100);  // as the CLI tests run it (--frames 100)
      ADD_FAILURE() << "accepted; defect: " << c.fields[3];
    } catch (const InputError& e) {
      const std::string message = e.what();
      const std::string prefix = path.string() + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": ";
      EXPECT_EQ(message.rfind(prefix, 0), 0u) << message << "\nwanted prefix: " << prefix;
      EXPECT_NE(message.find(text), std::string::npos) << message << "\nwanted: " << text;
      // One short printable line, whatever bytes the file holds.
      EXPECT_LT(message.size(), path.string().size() + 200) << message;
      EXPECT_TRUE(std::all_of(message.begin(), message.end(), [](char c) { return c >= 0x20 && c < 0x7f; })) << message;
    }
  }
}

}  // namespace
}  // namespace crowdsynth
