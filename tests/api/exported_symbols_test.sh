#!/usr/bin/env bash
# What libsparsebody exports: sparsebody::api's names, and the C++ runtime's vague-linkage
# symbols its headers instantiate (typeinfo of std types, inline templates: weak, so the
# dynamic linker merges them with the program's own). No stage's symbol leaks: a program
# that links both libsparsebody and, say, another Eigen-based library can never bind to
# our internals by accident.
#   exported_symbols_test.sh LIBRARY
set -euo pipefail
lib="$1"
symbols="$(nm -DC --defined-only "$lib" | cut -d' ' -f2-)"
api="$(grep -c 'sparsebody::api::' <<< "$symbols" || true)"
[ "$api" -ge 20 ] || { echo "only $api sparsebody::api symbols exported:"; echo "$symbols"; exit 1; }
# Internal: any sparsebody:: name that is not in sparsebody::api.
internal="$(grep -E '(^|[^:])sparsebody::' <<< "$symbols" | grep -v 'sparsebody::api::' || true)"
# Anything else must be a weak (W, V) or unique (u) symbol of the C++ runtime.
other="$(grep -v 'sparsebody::' <<< "$symbols" | grep -Ev '^[WVu] ' || true)"
[ -z "$internal" ] || { echo "internal symbols exported:"; echo "$internal"; exit 1; }
[ -z "$other" ] || { echo "strong symbols outside sparsebody::api exported:"; echo "$other"; exit 1; }
weak="$(grep -v 'sparsebody::' <<< "$symbols" | grep -cv '^$' || true)"
echo "exported symbols: $api in sparsebody::api, $weak weak ones of the C++ runtime, none internal"
