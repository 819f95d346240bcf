// In the AddressSanitizer build only (TUBESWARM_SANITIZE, tools/test.sh): the sanitizer's defaults for this
// executable. LeakSanitizer's scan of dynamic TLS (the blocks it learns of by intercepting __tls_get_addr)
// read a bogus range and died in `render --progress-fd` for output paths of 31 characters or more ("Tracer
// caught signal 11" in __lsan::ScanRangeForPointers, "LeakSanitizer has encountered a fatal error"; with
// LSAN_OPTIONS=use_tls=0, or without the interception, it did not): a layout-dependent fault of the
// sanitizer's, not of a leak. Without the interception glibc's TLS blocks are still scanned as the heap
// allocations they are.
#if defined(__SANITIZE_ADDRESS__)
#define TUBESWARM_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define TUBESWARM_ASAN 1
#endif
#endif

#ifdef TUBESWARM_ASAN
extern "C" const char* __asan_default_options() { return "intercept_tls_get_addr=0"; }
#endif
