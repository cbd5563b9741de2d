// What libsparsebody exports. Everything in these headers is marked; the library's own
// stages are built without it and stay hidden (api/CMakeLists.txt), so a program that links
// libsparsebody sees this API and nothing else.
#pragma once

// The API hands std::string and std::vector across the library's boundary, so a program
// must use the standard library's ABI that libsparsebody was built with: libstdc++'s
// default. Its debug mode and the pre-C++11 string ABI change those types' layout, which
// would corrupt memory silently: refused here instead.
#include <cstddef>
#if defined(_GLIBCXX_DEBUG)
#error \
    "libsparsebody: build without _GLIBCXX_DEBUG (std containers cross the API; their layout differs)"
#endif
#if defined(_GLIBCXX_USE_CXX11_ABI) && _GLIBCXX_USE_CXX11_ABI == 0
#error "libsparsebody: build with _GLIBCXX_USE_CXX11_ABI=1 (std::string crosses the API)"
#endif

#if defined(__GNUC__) || defined(__clang__)
#define SPARSEBODY_API __attribute__((visibility("default")))
#else
#define SPARSEBODY_API
#endif
