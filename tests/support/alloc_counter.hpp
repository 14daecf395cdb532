// Counts heap allocations — operator new, and malloc/calloc/realloc (Eigen's storage) — while a
// CountAllocations is alive (the replacements live in alloc_counter.cpp; link telegrasp_alloc_counter
// only into the tests that count).
#pragma once

namespace telegrasp::test {

class CountAllocations {
 public:
  CountAllocations();
  ~CountAllocations();
  CountAllocations(const CountAllocations&) = delete;
  CountAllocations& operator=(const CountAllocations&) = delete;
  long count() const;
};

}  // namespace telegrasp::test
