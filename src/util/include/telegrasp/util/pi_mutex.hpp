// A priority-inheritance mutex (POSIX PTHREAD_PRIO_INHERIT) for the state a driver's I/O thread shares
// with the control tick: when the real-time tick waits for it, the holder (a normal-priority I/O or
// simulation thread) runs at the tick's priority until it unlocks, so the tick waits only for the
// holder's short critical section — not for whatever else the scheduler runs meanwhile (priority
// inversion: a 3 ms stall was measured with a plain std::mutex on a loaded machine). Lockable, so it
// works with std::lock_guard, std::unique_lock and std::condition_variable_any.
#pragma once

#include <pthread.h>

namespace telegrasp {

class PiMutex {
 public:
  PiMutex() {
    pthread_mutexattr_t attr;
    pthread_mutexattr_init(&attr);
    pthread_mutexattr_setprotocol(&attr, PTHREAD_PRIO_INHERIT);
    pthread_mutex_init(&m_, &attr);
    pthread_mutexattr_destroy(&attr);
  }
  ~PiMutex() { pthread_mutex_destroy(&m_); }
  PiMutex(const PiMutex&) = delete;
  PiMutex& operator=(const PiMutex&) = delete;
  void lock() noexcept { pthread_mutex_lock(&m_); }
  void unlock() noexcept { pthread_mutex_unlock(&m_); }
  bool try_lock() noexcept { return pthread_mutex_trylock(&m_) == 0; }

 private:
  pthread_mutex_t m_;
};

}  // namespace telegrasp
