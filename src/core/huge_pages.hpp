// SPDX-License-Identifier: MIT
#pragma once
// An allocator for big working planes that asks Linux for transparent huge pages.
//
// A fresh plane's pages are faulted in one 4 KiB page at a time: on the development VM the
// faults of mantiuk06's dozen full-size planes were about a fifth of its CPU time. With
// transparent huge pages set to `madvise` (the VM's default), madvise(MADV_HUGEPAGE) on a
// 2 MiB-aligned block makes one fault per 2 MiB instead. Values are left uninitialised by
// resize, as with detail::DefaultInitAllocator. Small blocks and other systems take the
// ordinary path.

#include <cstddef>
#include <cstdlib>
#include <new>

#include "hdrtone/image.hpp"

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace hdrtone::detail {

inline constexpr std::size_t huge_page_bytes = std::size_t{2} << 20;

template <typename T>
struct HugePageAllocator : DefaultInitAllocator<T> {
    using value_type = T;
    template <typename U>
    struct rebind {
        using other = HugePageAllocator<U>;
    };
    T* allocate(std::size_t n) {
        if (n > static_cast<std::size_t>(-1) / sizeof(T) - huge_page_bytes) throw std::bad_array_new_length();
        const std::size_t bytes = n * sizeof(T);
        if (bytes < 4 * huge_page_bytes) return DefaultInitAllocator<T>::allocate(n);
        const std::size_t rounded = (bytes + huge_page_bytes - 1) / huge_page_bytes * huge_page_bytes;
        void* p = std::aligned_alloc(huge_page_bytes, rounded);
        if (!p) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
        madvise(p, rounded, MADV_HUGEPAGE);  // a hint: failure leaves ordinary pages
#endif
        return static_cast<T*>(p);
    }
    void deallocate(T* p, std::size_t n) noexcept {
        if (n * sizeof(T) < 4 * huge_page_bytes) {
            DefaultInitAllocator<T>::deallocate(p, n);
            return;
        }
        std::free(p);
    }
    HugePageAllocator() = default;
    template <typename U>
    HugePageAllocator(const HugePageAllocator<U>&) noexcept {}
    friend bool operator==(const HugePageAllocator&, const HugePageAllocator&) noexcept { return true; }
};

}  // namespace hdrtone::detail
