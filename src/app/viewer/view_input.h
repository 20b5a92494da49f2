#pragma once
// The viewer's input, independent of the window system: the keys and mouse events it reacts to
// (view_window.cpp translates GLFW's; view_script.cpp reads them from a file), the key -> action
// mapping, and ViewControls, which turns events into camera moves, time control and the
// requests the viewer passes on to the crowd simulation (a group's goal, its style).
#include <cstdint>
#include <optional>
#include <utility>

#include <glm/glm.hpp>

#include "render/camera_controller.h"

namespace crowdsynth {

enum class ViewKey : uint8_t { Other, Space, Period, N, Plus, Minus, Tab, Digit, Escape, Q };

enum class MouseButton : uint8_t { Left, Right, Middle };

struct ViewEvent {
  // Resize: a window size request (x, y = width, height), made by scripts; the window applies it.
  enum class Type : uint8_t { Key, Button, Move, Scroll, Resize };
  Type type = Type::Key;
  ViewKey key = ViewKey::Other;
  int digit = 0;          // Digit: 1..9
  bool shift = false;     // Key: shift held
  MouseButton button = MouseButton::Left;
  bool pressed = false;   // Button: pressed (true) or released
  float x = 0.0f, y = 0.0f;  // Button, Move: cursor in framebuffer pixels from the top-left
  float scroll = 0.0f;    // Scroll: wheel notches, positive away from the user (zoom in)
};

enum class ViewAction : uint8_t {
  None, Quit, TogglePause, Step, Faster, Slower, NextGroup, PreviousGroup, SelectGroup, SetStyle
};

// What a key press does; `index` is the 0-based group or style for SelectGroup / SetStyle.
//   Space: pause/resume   . or N: one simulation step (while paused)   + / -: time scale x2 / /2
//   Tab / Shift+Tab: next / previous group   1..9: style 1..9 for the selected group
//   Shift+1..9: select group 1..9   Escape or Q: quit
ViewAction key_action(ViewKey key, int digit, bool shift, int& index);

class ViewControls {
 public:
  // Below this many pixels of movement a press and release is a click (picks the ground), above
  // it a drag (moves the camera): a few pixels of hand jitter, as desktop toolkits allow.
  static constexpr float kClickSlop = 4.0f;
  // Time scale range: 1/16 shows a gait cycle (~1.2 s) over ~20 s; 8 stays within the 0.25 s
  // wall-clock clamp of a frame at 60 simulation steps a second (120 steps a frame at most).
  static constexpr double kMinTimeScale = 1.0 / 16.0, kMaxTimeScale = 8.0;

  ViewControls(const CameraController& camera, int groups, int styles);

  // Applies one event for a viewport of width x height pixels.
  void handle(const ViewEvent& e, float width, float height);

  const CameraController& camera() const { return camera_; }
  bool paused() const { return paused_; }
  double time_scale() const { return time_scale_; }
  int selected_group() const { return selected_; }
  bool quit_requested() const { return quit_; }
  // Simulation steps requested with . or N while paused, not yet taken.
  int pending_steps() const { return steps_; }
  void take_steps() { steps_ = 0; }
  // The ground point a click picked for the selected group (x, z), until taken.
  std::optional<glm::vec2> take_goal() { return std::exchange(goal_, std::nullopt); }
  // The style a digit key chose for the selected group, until taken.
  std::optional<int> take_style() { return std::exchange(style_, std::nullopt); }

 private:
  void key(const ViewEvent& e);

  CameraController camera_;
  int groups_, styles_;
  bool paused_ = false, quit_ = false;
  double time_scale_ = 1.0;
  int selected_ = 0, steps_ = 0;
  std::optional<glm::vec2> goal_;
  std::optional<int> style_;
  // The drag in progress.
  bool dragging_ = false, moved_ = false;
  MouseButton drag_button_ = MouseButton::Left;
  glm::vec2 press_{0.0f}, last_{0.0f};
};

}  // namespace crowdsynth
