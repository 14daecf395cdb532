// Counts heap allocations through operator new while a CountAllocations is alive (the replacement
// operator new/delete live in alloc_counter.cpp; link telegrasp_alloc_counter only into the tests that
// count). Eigen's aligned allocations go through malloc and are not counted here.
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
