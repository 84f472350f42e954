#pragma once

#include <linux/can.h>

#include <atomic>
#include <functional>
#include <string>
#include <thread>

#include "tractor_coop_can/CanDriver.hpp"

namespace tractor_coop {
namespace can {

/// Calls a callback for every frame a driver receives, from its own thread (the listener idea
/// of ros_canopen). The driver must be open and must outlive the listener; nothing else may
/// call driver.receive() meanwhile. A driver error stops the thread and is reported once
/// through `on_error`.
class FrameListener {
 public:
  using FrameCallback = std::function<void(const can_frame&)>;
  using ErrorCallback = std::function<void(const std::string&)>;

  FrameListener(CanDriver& driver, FrameCallback on_frame, ErrorCallback on_error = {});
  /// Stops and joins the thread (within one poll period, 50 ms).
  ~FrameListener();
  FrameListener(const FrameListener&) = delete;
  FrameListener& operator=(const FrameListener&) = delete;

  /// Ends the thread and joins it; idempotent.
  void stop();
  /// False once the thread has ended (stopped, or a driver error).
  bool running() const { return running_; }

 private:
  void run();
  CanDriver& driver_;
  FrameCallback on_frame_;
  ErrorCallback on_error_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> running_{true};
  std::thread thread_;
};

}  // namespace can
}  // namespace tractor_coop
