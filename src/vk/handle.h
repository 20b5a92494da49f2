#pragma once
// Handle<T>: a move-only owner of one Vulkan handle plus the function that destroys it.
// Destroys on reset() and in the destructor; VK_NULL_HANDLE means empty.
#include <functional>
#include <utility>

namespace crowdsynth::vk {

template <typename T>
class Handle {
 public:
  Handle() = default;
  Handle(T handle, std::function<void(T)> destroy) : handle_(handle), destroy_(std::move(destroy)) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& other) noexcept { *this = std::move(other); }
  Handle& operator=(Handle&& other) noexcept {
    if (this != &other) {
      reset();
      handle_ = std::exchange(other.handle_, T{});
      destroy_ = std::move(other.destroy_);
    }
    return *this;
  }
  ~Handle() { reset(); }

  void reset() {
    if (handle_ && destroy_) destroy_(handle_);
    handle_ = T{};
  }
  T get() const { return handle_; }
  operator T() const { return handle_; }  // NOLINT: handles are passed to vk* calls constantly
  explicit operator bool() const { return handle_ != T{}; }

 private:
  T handle_{};
  std::function<void(T)> destroy_;
};

}  // namespace crowdsynth::vk
