#include "app/viewer/view_window.h"

#include <algorithm>
#include <stdexcept>

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

#include "vk/check.h"

namespace crowdsynth {
namespace {

std::string& last_glfw_error() {
  static std::string text;
  return text;
}

void record_glfw_error(int, const char* description) { last_glfw_error() = description ? description : "unknown"; }

// GLFW key codes follow the US layout's key positions.
ViewEvent key_event(int key, int mods) {
  ViewEvent e;
  e.type = ViewEvent::Type::Key;
  e.shift = (mods & GLFW_MOD_SHIFT) != 0;
  if (key >= GLFW_KEY_1 && key <= GLFW_KEY_9) {
    e.key = ViewKey::Digit;
    e.digit = key - GLFW_KEY_0;
  } else if (key >= GLFW_KEY_KP_1 && key <= GLFW_KEY_KP_9) {
    e.key = ViewKey::Digit;
    e.digit = key - GLFW_KEY_KP_0;
  } else {
    switch (key) {
      case GLFW_KEY_SPACE: e.key = ViewKey::Space; break;
      case GLFW_KEY_PERIOD: e.key = ViewKey::Period; break;
      case GLFW_KEY_N: e.key = ViewKey::N; break;
      case GLFW_KEY_EQUAL:  // '+' is shift+'=' on US keyboards
      case GLFW_KEY_KP_ADD: e.key = ViewKey::Plus; break;
      case GLFW_KEY_MINUS:
      case GLFW_KEY_KP_SUBTRACT: e.key = ViewKey::Minus; break;
      case GLFW_KEY_TAB: e.key = ViewKey::Tab; break;
      case GLFW_KEY_ESCAPE: e.key = ViewKey::Escape; break;
      case GLFW_KEY_Q: e.key = ViewKey::Q; break;
      default: e.key = ViewKey::Other; break;
    }
    if (key == GLFW_KEY_EQUAL) e.shift = false;
  }
  return e;
}

}  // namespace

ViewWindow::ViewWindow(int width, int height, const std::string& title) {
  glfwSetErrorCallback(record_glfw_error);
  if (!glfwInit())
    throw std::runtime_error("cannot open a window: " + last_glfw_error() +
                             " (view needs a display: run it in an X11 session or under xvfb-run)");
  if (!glfwVulkanSupported()) {
    glfwTerminate();
    throw std::runtime_error("cannot open a window: GLFW finds no Vulkan loader for presenting (" + last_glfw_error() + ")");
  }
  glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
  glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
  window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (!window_) {
    glfwTerminate();
    throw std::runtime_error("cannot open a window: " + last_glfw_error());
  }
  glfwSetWindowUserPointer(window_, this);
  glfwSetKeyCallback(window_, on_key);
  glfwSetMouseButtonCallback(window_, on_button);
  glfwSetCursorPosCallback(window_, on_cursor);
  glfwSetScrollCallback(window_, on_scroll);
}

ViewWindow::~ViewWindow() {
  if (window_) glfwDestroyWindow(window_);
  glfwTerminate();
}

std::vector<std::string> ViewWindow::required_instance_extensions() const {
  uint32_t count = 0;
  const char** names = glfwGetRequiredInstanceExtensions(&count);
  if (!names)
    throw std::runtime_error("cannot present to a window: no Vulkan driver offers window surfaces (VK_KHR_surface and "
                             "the X11 surface extension); install mesa-vulkan-drivers (lavapipe) or a GPU driver, or "
                             "check VK_DRIVER_FILES" +
                             (last_glfw_error().empty() ? std::string() : " (" + last_glfw_error() + ")"));
  return std::vector<std::string>(names, names + count);
}

VkSurfaceKHR ViewWindow::create_surface(VkInstance instance) const {
  VkSurfaceKHR surface = VK_NULL_HANDLE;
  VK_CHECK(glfwCreateWindowSurface(instance, window_, nullptr, &surface));
  return surface;
}

VkExtent2D ViewWindow::framebuffer_size() const {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  return VkExtent2D{uint32_t(std::max(0, w)), uint32_t(std::max(0, h))};
}

bool ViewWindow::close_requested() const { return glfwWindowShouldClose(window_) != 0; }

void ViewWindow::poll(std::vector<ViewEvent>& out) {
  sink_ = &out;
  glfwPollEvents();
  sink_ = nullptr;
}

void ViewWindow::set_title(const char* title) { glfwSetWindowTitle(window_, title); }

void ViewWindow::set_size(int width, int height) { glfwSetWindowSize(window_, width, height); }

glm::vec2 ViewWindow::to_pixels(double x, double y) const {
  // Cursor positions are in screen coordinates; the framebuffer may be larger (HiDPI).
  int ww = 0, wh = 0, fw = 0, fh = 0;
  glfwGetWindowSize(window_, &ww, &wh);
  glfwGetFramebufferSize(window_, &fw, &fh);
  const float sx = ww > 0 ? float(fw) / float(ww) : 1.0f, sy = wh > 0 ? float(fh) / float(wh) : 1.0f;
  return glm::vec2(float(x) * sx, float(y) * sy);
}

void ViewWindow::on_key(GLFWwindow* w, int key, int, int action, int mods) {
  auto* self = static_cast<ViewWindow*>(glfwGetWindowUserPointer(w));
  if (!self->sink_ || action == GLFW_RELEASE) return;
  const ViewEvent e = key_event(key, mods);
  if (e.key != ViewKey::Other) self->sink_->push_back(e);
}

void ViewWindow::on_button(GLFWwindow* w, int button, int action, int) {
  auto* self = static_cast<ViewWindow*>(glfwGetWindowUserPointer(w));
  if (!self->sink_) return;
  ViewEvent e;
  e.type = ViewEvent::Type::Button;
  if (button == GLFW_MOUSE_BUTTON_LEFT) e.button = MouseButton::Left;
  else if (button == GLFW_MOUSE_BUTTON_RIGHT) e.button = MouseButton::Right;
  else if (button == GLFW_MOUSE_BUTTON_MIDDLE) e.button = MouseButton::Middle;
  else return;
  e.pressed = action == GLFW_PRESS;
  double x = 0.0, y = 0.0;
  glfwGetCursorPos(w, &x, &y);
  const glm::vec2 p = self->to_pixels(x, y);
  e.x = p.x;
  e.y = p.y;
  self->sink_->push_back(e);
}

void ViewWindow::on_cursor(GLFWwindow* w, double x, double y) {
  auto* self = static_cast<ViewWindow*>(glfwGetWindowUserPointer(w));
  if (!self->sink_) return;
  ViewEvent e;
  e.type = ViewEvent::Type::Move;
  const glm::vec2 p = self->to_pixels(x, y);
  e.x = p.x;
  e.y = p.y;
  self->sink_->push_back(e);
}

void ViewWindow::on_scroll(GLFWwindow* w, double, double dy) {
  auto* self = static_cast<ViewWindow*>(glfwGetWindowUserPointer(w));
  if (!self->sink_) return;
  ViewEvent e;
  e.type = ViewEvent::Type::Scroll;
  e.scroll = float(dy);
  self->sink_->push_back(e);
}

}  // namespace crowdsynth
