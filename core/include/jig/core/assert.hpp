#pragma once
// JIG_ASSERT(condition, message): a check for a bug (a broken invariant or a
// caller's violated precondition), never for bad input (that is InputError).
// On when JIG_ASSERTIONS is 1: in Debug builds and in the CI sanitizer build
// (`make asan`, where CGAL's own assertions are on too); off in Release,
// where the condition is not evaluated. A failure prints the condition, the
// message, file and line on stderr and aborts.
#ifndef JIG_ASSERTIONS
#ifdef NDEBUG
#define JIG_ASSERTIONS 0
#else
#define JIG_ASSERTIONS 1
#endif
#endif

namespace jig::detail {
[[noreturn]] void assertion_failed(const char* condition, const char* message, const char* file, int line) noexcept;
}  // namespace jig::detail

#if JIG_ASSERTIONS
#define JIG_ASSERT(condition, message) \
  ((condition) ? static_cast<void>(0) : ::jig::detail::assertion_failed(#condition, message, __FILE__, __LINE__))
#else
#define JIG_ASSERT(condition, message) static_cast<void>(sizeof(static_cast<bool>(condition)))
#endif
