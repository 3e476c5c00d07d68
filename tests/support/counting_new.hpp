// tests/support/counting_new.hpp — the allocation counter behind the runtime's promise
// "no heap allocation after set-up". Link tests/support/counting_new.cpp into a test
// executable (its own executable: it replaces the global operator new and delete for
// the whole program, shared libraries included) and read the count around the code
// under test.
#pragma once

namespace mien::test {

// Calls of any global operator new (plain, array, nothrow) since the program started.
long allocations();

}  // namespace mien::test
