#pragma once
// How much one client may ask of the server: a token bucket (each WebSocket connection has one
// for its messages, and each address one for all its requests and messages together), and the
// book of addresses, which counts each address's open connections and keeps its bucket while the
// address is in use or its bucket still short, so that a client that reconnects meets the limits
// it left, not fresh ones.

#include <boost/asio/ip/address.hpp>
#include <chrono>
#include <cstddef>
#include <map>
#include <memory>
#include <mutex>
#include <optional>

namespace cdp::server {

using RateClock = std::chrono::steady_clock;

// `rate` tokens a second, at most `burst` held; a request takes one. It starts full.
class TokenBucket {
 public:
  TokenBucket(double rate, double burst, RateClock::time_point now)
      : rate_(rate), burst_(burst), tokens_(burst), refilled_(now) {}
  // Refills for the time since the last call, then takes a token if there is one.
  bool take(RateClock::time_point now);
  // Would it be full now? A full bucket is as good as a new one.
  bool full(RateClock::time_point now) const;

 private:
  double tokens_at(RateClock::time_point now) const;

  double rate_;
  double burst_;
  double tokens_;
  RateClock::time_point refilled_;
};

struct AddressLimits {
  std::size_t max_connections = 64;  // open at once from one address
  double requests_per_second = 200;  // HTTP requests and WebSocket messages together ...
  double burst = 400;                // ... and the bucket's size
};

class AddressBook {
  struct Entry {
    std::size_t connections = 0;
    TokenBucket bucket;
  };
  struct Book {
    AddressLimits limits;
    std::mutex mutex;
    std::map<boost::asio::ip::address, std::shared_ptr<Entry>> entries;
    std::size_t opens_since_prune = 0;
  };

 public:
  // One open connection of an address; move-only. It counts against the address's connections
  // for as long as it lives, and its requests draw on the address's bucket.
  class Slot {
   public:
    Slot() = default;  // none: a connection counted by no book (a test's)
    Slot(Slot&& other) noexcept = default;
    Slot& operator=(Slot&& other) noexcept;
    Slot(const Slot&) = delete;
    Slot& operator=(const Slot&) = delete;
    ~Slot() { release(); }
    // May the connection's address make one more request now? Always, for no slot.
    bool take(RateClock::time_point now = RateClock::now());

   private:
    friend class AddressBook;
    Slot(std::shared_ptr<Book> book, std::shared_ptr<Entry> entry)
        : book_(std::move(book)), entry_(std::move(entry)) {}
    void release();
    // Shared with the book, so that a slot may outlive the server's state without harm.
    std::shared_ptr<Book> book_;
    std::shared_ptr<Entry> entry_;
  };

  explicit AddressBook(AddressLimits limits);
  // A slot for a new connection from `address`, or nullopt when it has limits.max_connections
  // open already.
  std::optional<Slot> open(const boost::asio::ip::address& address,
                           RateClock::time_point now = RateClock::now());
  const AddressLimits& limits() const { return book_->limits; }
  // The addresses the book holds: in use, or with a bucket not yet full again.
  std::size_t addresses(RateClock::time_point now = RateClock::now());

 private:
  // Forgets the addresses with no connection and a full bucket; called with the mutex held.
  void prune(RateClock::time_point now);

  std::shared_ptr<Book> book_;
};

}  // namespace cdp::server
