// What libsparsebody exports. Everything in these headers is marked; the library's own
// stages are built without it and stay hidden (api/CMakeLists.txt), so a program that links
// libsparsebody sees this API and nothing else.
#pragma once

#if defined(__GNUC__) || defined(__clang__)
#define SPARSEBODY_API __attribute__((visibility("default")))
#else
#define SPARSEBODY_API
#endif
