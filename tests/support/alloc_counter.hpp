// Counts heap allocations — operator new, and malloc/calloc/realloc (Eigen's storage) — while a
// CountAllocations is alive (the replacements live in alloc_counter.cpp; link telegrasp_alloc_counter
// only into the tests that count).
#pragma once

namespace telegrasp::test {

class CountAllocations {
 public:
  /// kProcess: every thread's allocations; kThisThread: only the constructing thread's (a test whose
  /// peer or emulator threads allocate checks the caller's side only).
  enum class Scope { kProcess, kThisThread };
  explicit CountAllocations(Scope scope = Scope::kProcess);
  ~CountAllocations();
  CountAllocations(const CountAllocations&) = delete;
  CountAllocations& operator=(const CountAllocations&) = delete;
  long count() const;

 private:
  Scope scope_;
};

}  // namespace telegrasp::test
