#include "app/viewer/view_input.h"

#include <algorithm>
#include <utility>

namespace crowdsynth {

ViewAction key_action(ViewKey key, int digit, bool shift, int& index) {
  index = 0;
  switch (key) {
    case ViewKey::Space: return ViewAction::TogglePause;
    case ViewKey::Period:
    case ViewKey::N: return ViewAction::Step;
    case ViewKey::Plus: return ViewAction::Faster;
    case ViewKey::Minus: return ViewAction::Slower;
    case ViewKey::Tab: return shift ? ViewAction::PreviousGroup : ViewAction::NextGroup;
    case ViewKey::Digit:
      if (digit < 1 || digit > 9) return ViewAction::None;
      index = digit - 1;
      return shift ? ViewAction::SelectGroup : ViewAction::SetStyle;
    case ViewKey::Escape:
    case ViewKey::Q: return ViewAction::Quit;
    case ViewKey::Other: break;
  }
  return ViewAction::None;
}

ViewControls::ViewControls(const CameraController& camera, int groups, int styles)
    : camera_(camera), groups_(std::max(1, groups)), styles_(styles) {}

void ViewControls::key(const ViewEvent& e) {
  int index = 0;
  switch (key_action(e.key, e.digit, e.shift, index)) {
    case ViewAction::None: break;
    case ViewAction::Quit: quit_ = true; break;
    case ViewAction::TogglePause: paused_ = !paused_; break;
    case ViewAction::Step:
      if (paused_) ++steps_;
      break;
    case ViewAction::Faster: time_scale_ = std::min(kMaxTimeScale, time_scale_ * 2.0); break;
    case ViewAction::Slower: time_scale_ = std::max(kMinTimeScale, time_scale_ * 0.5); break;
    case ViewAction::NextGroup: selected_ = (selected_ + 1) % groups_; break;
    case ViewAction::PreviousGroup: selected_ = (selected_ + groups_ - 1) % groups_; break;
    case ViewAction::SelectGroup:
      if (index < groups_) selected_ = index;
      break;
    case ViewAction::SetStyle:
      if (index < styles_) style_ = index;
      break;
  }
}

void ViewControls::handle(const ViewEvent& e, float width, float height) {
  switch (e.type) {
    case ViewEvent::Type::Key: key(e); break;
    case ViewEvent::Type::Resize: break;  // the window's business
    case ViewEvent::Type::Scroll: camera_.zoom(e.scroll); break;
    case ViewEvent::Type::Button:
      if (e.pressed) {
        if (dragging_) break;  // a second button during a drag is ignored
        dragging_ = true;
        moved_ = false;
        drag_button_ = e.button;
        press_ = last_ = glm::vec2(e.x, e.y);
      } else if (dragging_ && e.button == drag_button_) {
        handle(ViewEvent{ViewEvent::Type::Move, ViewKey::Other, 0, false, e.button, false, e.x, e.y, 0.0f}, width,
               height);
        dragging_ = false;
        if (!moved_ && drag_button_ == MouseButton::Left && width > 0.0f && height > 0.0f)
          goal_ = ground_hit(pick_ray(camera_.camera(), e.x, e.y, width, height));
      }
      break;
    case ViewEvent::Type::Move: {
      if (!dragging_) break;
      const glm::vec2 p(e.x, e.y);
      if (!moved_ && glm::length(p - press_) <= kClickSlop) break;  // still a click
      if (!moved_) last_ = press_;
      moved_ = true;
      const glm::vec2 d = p - last_;
      last_ = p;
      if (drag_button_ == MouseButton::Left)
        camera_.orbit(d.x, d.y);
      else
        camera_.pan(d.x, d.y, height);
      break;
    }
  }
}

}  // namespace crowdsynth
