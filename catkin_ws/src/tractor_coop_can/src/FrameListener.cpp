#include "tractor_coop_can/FrameListener.hpp"

#include <exception>

namespace tractor_coop {
namespace can {

FrameListener::FrameListener(CanDriver& driver, FrameCallback on_frame, ErrorCallback on_error)
    : driver_(driver), on_frame_(std::move(on_frame)), on_error_(std::move(on_error)) {
  thread_ = std::thread([this] { run(); });
}

FrameListener::~FrameListener() { stop(); }

void FrameListener::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void FrameListener::run() {
  try {
    can_frame frame{};
    while (!stop_) {
      // A bounded wait so stop() is noticed within one period.
      if (driver_.receive(frame, std::chrono::milliseconds(50))) on_frame_(frame);
    }
  } catch (const std::exception& e) {
    if (on_error_) on_error_(driver_.name() + ": " + e.what());
  }
  running_ = false;
}

}  // namespace can
}  // namespace tractor_coop
