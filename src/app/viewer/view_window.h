#pragma once
// The viewer's window (GLFW, no client API: Vulkan presents to it) and its input, translated to
// ViewEvents. GLFW is initialised by the first window and terminated with it; one window at a
// time.
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "app/viewer/view_input.h"

struct GLFWwindow;

namespace crowdsynth {

class ViewWindow {
 public:
  // Opens a width x height window. Throws std::runtime_error with one line naming the cause when
  // there is no display (DISPLAY unset, no X server) or GLFW finds no Vulkan loader.
  ViewWindow(int width, int height, const std::string& title);
  ~ViewWindow();
  ViewWindow(const ViewWindow&) = delete;
  ViewWindow& operator=(const ViewWindow&) = delete;

  // The instance extensions a surface for this window needs (VK_KHR_surface and the platform's).
  std::vector<std::string> required_instance_extensions() const;
  // A surface for the window (the caller owns it; vk::Swapchain takes it over).
  VkSurfaceKHR create_surface(VkInstance instance) const;
  // Framebuffer size in pixels (0 x 0 while minimised).
  VkExtent2D framebuffer_size() const;
  bool close_requested() const;
  // Processes pending window events and appends the input events among them to `out`.
  void poll(std::vector<ViewEvent>& out);
  void set_title(const char* title);
  // Asks the window system for a new size (in screen coordinates); framebuffer_size() follows.
  void set_size(int width, int height);

 private:
  static void on_key(GLFWwindow* w, int key, int scancode, int action, int mods);
  static void on_button(GLFWwindow* w, int button, int action, int mods);
  static void on_cursor(GLFWwindow* w, double x, double y);
  static void on_scroll(GLFWwindow* w, double dx, double dy);
  glm::vec2 to_pixels(double x, double y) const;

  GLFWwindow* window_ = nullptr;
  std::vector<ViewEvent>* sink_ = nullptr;  // during poll()
};

}  // namespace crowdsynth
