#pragma once
// JIG_TARGET_CLONES: function multiversioning (GCC target_clones) for the
// ranking kernels: an AVX-512 and an AVX2 clone beside the default one, the
// best picked when the library loads. Under ThreadSanitizer the default clone
// only: TSan instruments the ifunc resolver target_clones makes, and the
// dynamic loader runs that resolver before TSan is initialised (a crash while
// loading the test binaries).
#if defined(__SANITIZE_THREAD__)
#define JIG_TARGET_CLONES
#else
#define JIG_TARGET_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#endif
