// The viewer's input handling without a window: the key map, clicks vs drags, the goal a click
// picks (the screen centre picks the orbit target), time control and group/style selection.
#include <gtest/gtest.h>

#include "app/viewer/view_input.h"

namespace crowdsynth {
namespace {

constexpr float kW = 1280.0f, kH = 720.0f;

Camera ground_camera() {  // looking at (0, 0, 5) on the ground
  Camera c;
  c.position = glm::vec3(-2.0f, 14.0f, -24.0f);
  c.target = glm::vec3(0.0f, 0.0f, 5.0f);
  return c;
}

ViewEvent key(ViewKey k, int digit = 0, bool shift = false) {
  ViewEvent e;
  e.type = ViewEvent::Type::Key;
  e.key = k;
  e.digit = digit;
  e.shift = shift;
  return e;
}

ViewEvent button(MouseButton b, bool pressed, float x, float y) {
  ViewEvent e;
  e.type = ViewEvent::Type::Button;
  e.button = b;
  e.pressed = pressed;
  e.x = x;
  e.y = y;
  return e;
}

ViewEvent move(float x, float y) {
  ViewEvent e;
  e.type = ViewEvent::Type::Move;
  e.x = x;
  e.y = y;
  return e;
}

TEST(ViewInput, KeyMap) {
  int i = -1;
  EXPECT_EQ(key_action(ViewKey::Space, 0, false, i), ViewAction::TogglePause);
  EXPECT_EQ(key_action(ViewKey::Period, 0, false, i), ViewAction::Step);
  EXPECT_EQ(key_action(ViewKey::N, 0, false, i), ViewAction::Step);
  EXPECT_EQ(key_action(ViewKey::Plus, 0, false, i), ViewAction::Faster);
  EXPECT_EQ(key_action(ViewKey::Minus, 0, false, i), ViewAction::Slower);
  EXPECT_EQ(key_action(ViewKey::Tab, 0, false, i), ViewAction::NextGroup);
  EXPECT_EQ(key_action(ViewKey::Tab, 0, true, i), ViewAction::PreviousGroup);
  EXPECT_EQ(key_action(ViewKey::Digit, 3, false, i), ViewAction::SetStyle);
  EXPECT_EQ(i, 2);
  EXPECT_EQ(key_action(ViewKey::Digit, 9, true, i), ViewAction::SelectGroup);
  EXPECT_EQ(i, 8);
  EXPECT_EQ(key_action(ViewKey::Digit, 0, false, i), ViewAction::None);
  EXPECT_EQ(key_action(ViewKey::Escape, 0, false, i), ViewAction::Quit);
  EXPECT_EQ(key_action(ViewKey::Q, 0, false, i), ViewAction::Quit);
  EXPECT_EQ(key_action(ViewKey::Other, 0, false, i), ViewAction::None);
}

TEST(ViewInput, ClickAtTheCentrePicksTheOrbitTarget) {
  ViewControls c(CameraController(ground_camera()), 3, 5);
  c.handle(button(MouseButton::Left, true, kW / 2, kH / 2), kW, kH);
  c.handle(button(MouseButton::Left, false, kW / 2, kH / 2), kW, kH);
  const std::optional<glm::vec2> goal = c.take_goal();
  ASSERT_TRUE(goal.has_value());
  EXPECT_NEAR(goal->x, 0.0f, 1e-3f);
  EXPECT_NEAR(goal->y, 5.0f, 1e-3f);
  EXPECT_FALSE(c.take_goal().has_value());  // taken once
  // The camera did not move.
  EXPECT_EQ(c.camera().target(), ground_camera().target);
  // A click in the sky (a camera 8 degrees above the ground, top edge) picks nothing.
  ViewControls low(CameraController(orbit_camera(glm::vec3(0.0f), 20.0f, 0.0f, 8.0f)), 3, 5);
  low.handle(button(MouseButton::Left, true, kW / 2, 1.0f), kW, kH);
  low.handle(button(MouseButton::Left, false, kW / 2, 1.0f), kW, kH);
  EXPECT_FALSE(low.take_goal().has_value());
  // A minimised window (zero size) picks nothing either.
  c.handle(button(MouseButton::Left, true, 0.0f, 0.0f), 0.0f, 0.0f);
  c.handle(button(MouseButton::Left, false, 0.0f, 0.0f), 0.0f, 0.0f);
  EXPECT_FALSE(c.take_goal().has_value());
}

TEST(ViewInput, SmallJitterIsStillAClickButADragOrbits) {
  ViewControls c(CameraController(ground_camera()), 1, 1);
  const float az = c.camera().azimuth_degrees();
  c.handle(button(MouseButton::Left, true, 600, 400), kW, kH);
  c.handle(move(602, 401), kW, kH);
  c.handle(button(MouseButton::Left, false, 602, 401), kW, kH);
  EXPECT_TRUE(c.take_goal().has_value());
  EXPECT_EQ(c.camera().azimuth_degrees(), az);

  c.handle(button(MouseButton::Left, true, 600, 400), kW, kH);
  c.handle(move(650, 400), kW, kH);
  c.handle(move(700, 400), kW, kH);
  c.handle(button(MouseButton::Left, false, 700, 400), kW, kH);
  EXPECT_FALSE(c.take_goal().has_value());
  EXPECT_NEAR(c.camera().azimuth_degrees(), az + 100.0f * CameraController::kDegreesPerPixel, 1e-3f);
  EXPECT_EQ(c.camera().target(), ground_camera().target);  // orbiting keeps the target
}

TEST(ViewInput, RightDragPansAndWheelZooms) {
  ViewControls c(CameraController(ground_camera()), 1, 1);
  const float d = c.camera().distance();
  c.handle(button(MouseButton::Right, true, 600, 400), kW, kH);
  c.handle(move(700, 450), kW, kH);
  c.handle(button(MouseButton::Right, false, 700, 450), kW, kH);
  EXPECT_FALSE(c.take_goal().has_value());  // only left clicks pick
  EXPECT_GT(glm::length(c.camera().target() - ground_camera().target), 0.5f);
  EXPECT_EQ(c.camera().target().y, 0.0f);
  EXPECT_NEAR(c.camera().distance(), d, 1e-4f);
  ViewEvent wheel;
  wheel.type = ViewEvent::Type::Scroll;
  wheel.scroll = 2.0f;
  const glm::vec3 target = c.camera().target();
  c.handle(wheel, kW, kH);
  EXPECT_NEAR(c.camera().distance(), d * 0.85f * 0.85f, 1e-3f);
  EXPECT_EQ(c.camera().target(), target);  // zoom keeps the target
}

TEST(ViewInput, TimeControl) {
  ViewControls c(CameraController(ground_camera()), 1, 1);
  c.handle(key(ViewKey::Period), kW, kH);
  EXPECT_EQ(c.pending_steps(), 0);  // steps only while paused
  c.handle(key(ViewKey::Space), kW, kH);
  EXPECT_TRUE(c.paused());
  c.handle(key(ViewKey::Period), kW, kH);
  c.handle(key(ViewKey::N), kW, kH);
  EXPECT_EQ(c.pending_steps(), 2);
  c.take_steps();
  EXPECT_EQ(c.pending_steps(), 0);
  c.handle(key(ViewKey::Space), kW, kH);
  EXPECT_FALSE(c.paused());
  c.handle(key(ViewKey::Plus), kW, kH);
  EXPECT_EQ(c.time_scale(), 2.0);
  for (int k = 0; k < 20; ++k) c.handle(key(ViewKey::Plus), kW, kH);
  EXPECT_EQ(c.time_scale(), ViewControls::kMaxTimeScale);
  for (int k = 0; k < 40; ++k) c.handle(key(ViewKey::Minus), kW, kH);
  EXPECT_EQ(c.time_scale(), ViewControls::kMinTimeScale);
  EXPECT_FALSE(c.quit_requested());
  c.handle(key(ViewKey::Escape), kW, kH);
  EXPECT_TRUE(c.quit_requested());
}

TEST(ViewInput, GroupAndStyleSelection) {
  ViewControls c(CameraController(ground_camera()), 3, 4);
  EXPECT_EQ(c.selected_group(), 0);
  c.handle(key(ViewKey::Tab), kW, kH);
  c.handle(key(ViewKey::Tab), kW, kH);
  EXPECT_EQ(c.selected_group(), 2);
  c.handle(key(ViewKey::Tab), kW, kH);
  EXPECT_EQ(c.selected_group(), 0);  // wraps
  c.handle(key(ViewKey::Tab, 0, true), kW, kH);
  EXPECT_EQ(c.selected_group(), 2);
  c.handle(key(ViewKey::Digit, 2, true), kW, kH);
  EXPECT_EQ(c.selected_group(), 1);
  c.handle(key(ViewKey::Digit, 7, true), kW, kH);  // no group 7
  EXPECT_EQ(c.selected_group(), 1);
  c.handle(key(ViewKey::Digit, 3), kW, kH);
  EXPECT_EQ(c.take_style(), std::optional<int>(2));
  EXPECT_FALSE(c.take_style().has_value());
  c.handle(key(ViewKey::Digit, 5), kW, kH);  // the model has 4 styles
  EXPECT_FALSE(c.take_style().has_value());
}

}  // namespace
}  // namespace crowdsynth
