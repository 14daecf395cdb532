#include "support/alloc_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

// The replacement new/delete pair is malloc/free throughout; GCC 12 cannot see that across the pair.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
thread_local bool t_counting = false;
void note() {
  if (g_counting.load(std::memory_order_relaxed) || t_counting) g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

// malloc, calloc and realloc are interposed too (glibc's own entry points underneath), so Eigen's
// heap storage — which goes through std::malloc, not operator new — is counted as well.
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* malloc(std::size_t n) {
  note();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) {
  note();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) {
  note();
  return __libc_realloc(p, n);
}
}

void* operator new(std::size_t n) {
  note();
  if (void* p = __libc_malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace telegrasp::test {

CountAllocations::CountAllocations(Scope scope) : scope_(scope) {
  g_allocations = 0;
  if (scope == Scope::kProcess) g_counting = true;
  else t_counting = true;
}
CountAllocations::~CountAllocations() {
  if (scope_ == Scope::kProcess) g_counting = false;
  else t_counting = false;
}
long CountAllocations::count() const { return g_allocations.load(); }

}  // namespace telegrasp::test
