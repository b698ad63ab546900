#pragma once
// The test binary's global allocation functions count while allocations_during runs its
// argument (counting_allocator.cpp replaces operator new and delete once for test_sim), so
// that a test can show a step allocates nothing.
#include <functional>

namespace flatflight::testing {

// Heap allocations made by f (on any thread) while it runs.
long allocations_during(const std::function<void()>& f);

}  // namespace flatflight::testing
