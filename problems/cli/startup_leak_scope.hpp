#pragma once
// In AddressSanitizer builds, LeakSanitizer ignores what is allocated while PETSc starts.
// Open MPI (brought up by PetscInitialize) keeps its start-up allocations until exit — component
// tables, argv copies, its event base, the hwloc topology — and frees none of them: about 3300
// objects a process. Suppressed by library name (tools/lsan.supp), they were still matched frame
// by frame at exit, and each frame of an Open MPI plugin (unloaded by MPI_Finalize, so in no
// module any more) sent the sanitizer to re-read the process's memory map: 2.3 s of the 3.5 s of
// a small `delassus solve` in the sanitizer build (1.2 s with this scope), paid by every test
// process and every command a test runs (docs/reliability.md). No code of ours runs inside
// PetscInitialize, and LeakSanitizer still scans the ignored objects for pointers, so a leak of
// ours stays a leak. Other builds compile this to nothing.

#if defined(__SANITIZE_ADDRESS__)  // GCC
#define DELASSUS_LEAK_SANITIZER 1
#elif defined(__has_feature)  // clang
#if __has_feature(address_sanitizer)
#define DELASSUS_LEAK_SANITIZER 1
#endif
#endif
#ifdef DELASSUS_LEAK_SANITIZER
#include <sanitizer/lsan_interface.h>
#endif

namespace delassus {

// While alive, allocations of the calling thread are not reported as leaks.
class ThirdPartyStartupScope {
 public:
  ThirdPartyStartupScope() {
#ifdef DELASSUS_LEAK_SANITIZER
    __lsan_disable();
#endif
  }
  ~ThirdPartyStartupScope() {
#ifdef DELASSUS_LEAK_SANITIZER
    __lsan_enable();
#endif
  }
  ThirdPartyStartupScope(const ThirdPartyStartupScope&) = delete;
  ThirdPartyStartupScope& operator=(const ThirdPartyStartupScope&) = delete;
};

}  // namespace delassus
