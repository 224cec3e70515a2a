#include "rate_limits.hpp"

#include <algorithm>

namespace cdp::server {

double TokenBucket::tokens_at(RateClock::time_point now) const {
  const double elapsed = std::chrono::duration<double>(now - refilled_).count();
  return std::min(burst_, tokens_ + rate_ * std::max(0.0, elapsed));
}

bool TokenBucket::take(RateClock::time_point now) {
  tokens_ = tokens_at(now);
  refilled_ = std::max(refilled_, now);
  if (tokens_ < 1.0) return false;
  tokens_ -= 1.0;
  return true;
}

bool TokenBucket::full(RateClock::time_point now) const { return tokens_at(now) >= burst_; }

AddressBook::AddressBook(AddressLimits limits) : book_(std::make_shared<Book>()) {
  book_->limits = limits;
}

std::optional<AddressBook::Slot> AddressBook::open(const boost::asio::ip::address& address,
                                                   RateClock::time_point now) {
  std::lock_guard lock(book_->mutex);
  // Pruning costs a pass over the book: done once every so many connections, it stays a small
  // share of their cost, and the book holds at most the addresses seen since.
  if (++book_->opens_since_prune >= 256) prune(now);
  auto& entry = book_->entries[address];
  if (!entry) {
    entry = std::make_shared<Entry>(
        Entry{0, TokenBucket(book_->limits.requests_per_second, book_->limits.burst, now)});
  }
  if (entry->connections >= book_->limits.max_connections) return std::nullopt;
  ++entry->connections;
  return Slot(book_, entry);
}

std::size_t AddressBook::addresses(RateClock::time_point now) {
  std::lock_guard lock(book_->mutex);
  prune(now);
  return book_->entries.size();
}

void AddressBook::prune(RateClock::time_point now) {
  book_->opens_since_prune = 0;
  std::erase_if(book_->entries, [&](const auto& kv) {
    return kv.second->connections == 0 && kv.second->bucket.full(now);
  });
}

AddressBook::Slot& AddressBook::Slot::operator=(Slot&& other) noexcept {
  if (this != &other) {
    release();
    book_ = std::move(other.book_);
    entry_ = std::move(other.entry_);
  }
  return *this;
}

bool AddressBook::Slot::take(RateClock::time_point now) {
  if (!book_) return true;
  std::lock_guard lock(book_->mutex);
  return entry_->bucket.take(now);
}

void AddressBook::Slot::release() {
  if (!book_) return;
  {
    std::lock_guard lock(book_->mutex);
    --entry_->connections;
  }
  book_.reset();
  entry_.reset();
}

}  // namespace cdp::server
