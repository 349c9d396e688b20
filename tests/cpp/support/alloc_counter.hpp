#pragma once
// Heap-allocation counter for tests that prove a real-time path allocates nothing.
//
//   mvp::test::AllocationCounter counter;   // starts counting at construction
//   solver.solve(problem);                  // code under test
//   EXPECT_EQ(counter.count(), 0);          // allocations made since construction
//
// What is counted: every global operator new / new[] (all variants: plain, nothrow, aligned) and
// every malloc, calloc and realloc of the test executable, the static libraries linked into it
// included (Eigen allocates with std::malloc, not with new). The malloc family is intercepted with
// the GNU linker's symbol wrapping, so the test executable MUST be linked with
//     -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc -Wl,--wrap=free
// (tests/cpp/CMakeLists.txt does this); without those flags the link fails on __real_malloc.
// Calls made from inside shared libraries (libstdc++.so, a shared build of the code under test)
// bypass the wrap; operator new is still caught there because replacing it is global. Link the code
// under test statically (mvp_core is a static library) so that its mallocs are seen too.
//
// count() is process-wide (all threads); count_on_this_thread() counts only the thread that made
// the counter (read it there), for a consumer whose producer thread may allocate. Keep gtest
// assertions, which may allocate, outside the measured scope.

namespace mvp::test {

class AllocationCounter {
 public:
  AllocationCounter() noexcept;
  /// Allocations (new + malloc + calloc + realloc) since construction.
  long count() const noexcept;
  /// Deallocations (delete + free) since construction.
  long frees() const noexcept;
  /// Allocations made by the calling thread since construction; call it on the constructing thread.
  long count_on_this_thread() const noexcept;

 private:
  long start_allocations_;
  long start_frees_;
  long start_this_thread_;
};

/// Total allocations counted since the program started (all threads).
long total_allocations() noexcept;

}  // namespace mvp::test
