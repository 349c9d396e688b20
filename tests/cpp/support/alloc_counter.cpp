#include "support/alloc_counter.hpp"

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

// The __wrap_/__real_ names are dictated by the GNU linker's --wrap option (the one place where the
// reserved-identifier rule cannot hold).
extern "C" {
void* __real_malloc(std::size_t size);
void* __real_calloc(std::size_t count, std::size_t size);
void* __real_realloc(void* pointer, std::size_t size);
void __real_free(void* pointer);
}

namespace {

std::atomic<long> g_allocations{0};
std::atomic<long> g_frees{0};
// A plain thread-local of the executable: static TLS, so reading it never allocates.
thread_local long t_allocations = 0;

void note_allocation() noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  ++t_allocations;
}
void note_free(void* pointer) noexcept {
  if (pointer != nullptr) g_frees.fetch_add(1, std::memory_order_relaxed);
}

// operator new goes straight to __real_malloc so that one new is counted once, not again by the
// malloc wrapper.
void* allocate(std::size_t size) noexcept {
  note_allocation();
  return __real_malloc(size == 0 ? 1 : size);
}

void* allocate_aligned(std::size_t size, std::align_val_t alignment) noexcept {
  note_allocation();
  const auto align = static_cast<std::size_t>(alignment);
  void* pointer = nullptr;
  // posix_memalign is not wrapped, so this is counted once; its memory is released by free().
  if (posix_memalign(&pointer, align < sizeof(void*) ? sizeof(void*) : align,
                     size == 0 ? 1 : size) != 0) {
    return nullptr;
  }
  return pointer;
}

void release(void* pointer) noexcept {
  note_free(pointer);
  __real_free(pointer);
}

}  // namespace

extern "C" {
void* __wrap_malloc(std::size_t size) {
  note_allocation();
  return __real_malloc(size);
}
void* __wrap_calloc(std::size_t count, std::size_t size) {
  note_allocation();
  return __real_calloc(count, size);
}
void* __wrap_realloc(void* pointer, std::size_t size) {
  note_allocation();
  return __real_realloc(pointer, size);
}
void __wrap_free(void* pointer) {
  note_free(pointer);
  __real_free(pointer);
}
}

void* operator new(std::size_t size) {
  void* pointer = allocate(size);
  if (pointer == nullptr) throw std::bad_alloc();
  return pointer;
}
void* operator new[](std::size_t size) {
  void* pointer = allocate(size);
  if (pointer == nullptr) throw std::bad_alloc();
  return pointer;
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return allocate(size); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return allocate(size); }
void* operator new(std::size_t size, std::align_val_t alignment) {
  void* pointer = allocate_aligned(size, alignment);
  if (pointer == nullptr) throw std::bad_alloc();
  return pointer;
}
void* operator new[](std::size_t size, std::align_val_t alignment) {
  void* pointer = allocate_aligned(size, alignment);
  if (pointer == nullptr) throw std::bad_alloc();
  return pointer;
}
void* operator new(std::size_t size, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  return allocate_aligned(size, alignment);
}
void* operator new[](std::size_t size, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  return allocate_aligned(size, alignment);
}

void operator delete(void* pointer) noexcept { release(pointer); }
void operator delete[](void* pointer) noexcept { release(pointer); }
void operator delete(void* pointer, std::size_t) noexcept { release(pointer); }
void operator delete[](void* pointer, std::size_t) noexcept { release(pointer); }
void operator delete(void* pointer, const std::nothrow_t&) noexcept { release(pointer); }
void operator delete[](void* pointer, const std::nothrow_t&) noexcept { release(pointer); }
void operator delete(void* pointer, std::align_val_t) noexcept { release(pointer); }
void operator delete[](void* pointer, std::align_val_t) noexcept { release(pointer); }
void operator delete(void* pointer, std::size_t, std::align_val_t) noexcept { release(pointer); }
void operator delete[](void* pointer, std::size_t, std::align_val_t) noexcept { release(pointer); }
void operator delete(void* pointer, std::align_val_t, const std::nothrow_t&) noexcept {
  release(pointer);
}
void operator delete[](void* pointer, std::align_val_t, const std::nothrow_t&) noexcept {
  release(pointer);
}

namespace mvp::test {

AllocationCounter::AllocationCounter() noexcept
    : start_allocations_(g_allocations.load(std::memory_order_relaxed)),
      start_frees_(g_frees.load(std::memory_order_relaxed)),
      start_this_thread_(t_allocations) {}

long AllocationCounter::count_on_this_thread() const noexcept { return t_allocations - start_this_thread_; }

long AllocationCounter::count() const noexcept {
  return g_allocations.load(std::memory_order_relaxed) - start_allocations_;
}

long AllocationCounter::frees() const noexcept {
  return g_frees.load(std::memory_order_relaxed) - start_frees_;
}

long total_allocations() noexcept { return g_allocations.load(std::memory_order_relaxed); }

}  // namespace mvp::test
