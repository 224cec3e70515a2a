#pragma once
// One open connection, counted against Limits::max_connections for as long as it lives: each
// HTTP session holds one and hands it on to the WebSocket session it upgrades to, so that the
// count goes down whenever a session ends, however it ends. ServerState::open_connection() makes
// them. Move-only.

#include <atomic>
#include <cstddef>
#include <memory>

namespace cdp::server {

class ConnectionSlot {
 public:
  ConnectionSlot(ConnectionSlot&& other) noexcept = default;
  ConnectionSlot& operator=(ConnectionSlot&& other) noexcept {
    if (this != &other) {
      release();
      count_ = std::move(other.count_);
    }
    return *this;
  }
  ConnectionSlot(const ConnectionSlot&) = delete;
  ConnectionSlot& operator=(const ConnectionSlot&) = delete;
  ~ConnectionSlot() { release(); }

 private:
  friend class ServerState;
  explicit ConnectionSlot(std::shared_ptr<std::atomic<std::size_t>> count)
      : count_(std::move(count)) {}
  void release() {
    if (count_) count_->fetch_sub(1);
    count_.reset();
  }
  // Shared with the state, so that a slot may outlive it (a session freed late) without harm.
  std::shared_ptr<std::atomic<std::size_t>> count_;
};

}  // namespace cdp::server
