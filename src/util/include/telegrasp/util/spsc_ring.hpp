// A bounded single-producer single-consumer ring: the real-time thread pushes, one other thread pops.
// Neither side allocates, blocks or throws (T's copy assignment must not); a push onto a full ring is
// refused and counted. The storage (capacity slots, one kept free) is allocated at construction.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace telegrasp {

template <class T>
class SpscRing {
 public:
  /// Holds up to capacity − 1 items (capacity ≥ 2).
  explicit SpscRing(std::size_t capacity) : buf_(capacity < 2 ? 2 : capacity) {}

  /// Producer side. False (and counted in dropped()) when the ring is full.
  bool push(const T& item) noexcept {
    const std::size_t h = head_.load(std::memory_order_relaxed);
    const std::size_t next = (h + 1) % buf_.size();
    if (next == tail_.load(std::memory_order_acquire)) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    buf_[h] = item;
    head_.store(next, std::memory_order_release);
    return true;
  }
  /// Consumer side. False when empty.
  bool pop(T& out) noexcept {
    const std::size_t t = tail_.load(std::memory_order_relaxed);
    if (t == head_.load(std::memory_order_acquire)) return false;
    out = buf_[t];
    tail_.store((t + 1) % buf_.size(), std::memory_order_release);
    return true;
  }
  /// Pushes refused because the ring was full.
  std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }
  std::size_t capacity() const noexcept { return buf_.size() - 1; }

 private:
  std::vector<T> buf_;
  std::atomic<std::size_t> head_{0}, tail_{0};
  std::atomic<std::uint64_t> dropped_{0};
};

}  // namespace telegrasp
