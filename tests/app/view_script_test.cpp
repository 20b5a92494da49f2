// `view --script` files: each command becomes the events a user would make, in frame order;
// malformed lines are one InputError naming file and line.
#include <gtest/gtest.h>

#include "app/view_script.h"
#include "io/input_error.h"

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
  expect_error("at frame -1 key space\n", "bad.txt:1: frame number must be a whole number >= 0");
  expect_error("at frame 1.5 key space\n", "bad.txt:1: frame number must be a whole number");
  expect_error("at frame x key space\n", "bad.txt:1: frame number 'x' is not a number");
  expect_error("at frame 1 click 10\n", "bad.txt:1: missing y");
  expect_error("at frame 1 click 10 abc\n", "bad.txt:1: y 'abc' is not a number");
  expect_error("at frame 1 click 10 20 30\n", "bad.txt:1: unexpected '30'");
  expect_error("at frame 1 key f13\n", "bad.txt:1: unknown key 'f13'");
  expect_error("at frame 1 drag sideways 1 2 3 4\n", "bad.txt:1: unknown mouse button 'sideways'");
  expect_error("at frame 1 scroll nan\n", "bad.txt:1: wheel notches 'nan' is not a number");
  expect_error("at frame 1 resize 8 100\n", "bad.txt:1: resize needs whole numbers of pixels in 16..8192");
  expect_error("at frame 1 resize 100\n", "bad.txt:1: missing height");
}

}  // namespace
}  // namespace crowdsynth
