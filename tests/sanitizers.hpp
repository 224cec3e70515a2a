#pragma once
// CDP_UNDER_SANITIZERS: defined when the test is built with AddressSanitizer (the sanitizer build,
// ASan and UBSan together), for the tests that scale down or cannot run there. GCC says so with
// __SANITIZE_ADDRESS__, clang 14 only through __has_feature.

#if defined(__SANITIZE_ADDRESS__)
#define CDP_UNDER_SANITIZERS 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CDP_UNDER_SANITIZERS 1
#endif
#endif
