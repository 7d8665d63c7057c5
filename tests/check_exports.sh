#!/usr/bin/env bash
# The shared library exports exactly the tvg_ functions of include/tvg.h, and the header compiles
# as C99 -pedantic and as C++.
set -eu
lib=$1
exported=$(nm -D --defined-only "$lib" | awk '$2 ~ /^[TDBRV]$/ {print $3}' | sort)
bad=$(printf '%s\n' "$exported" | grep -v '^tvg_' || true)
if [ -n "$bad" ]; then
    echo "check_exports: symbols without the tvg_ prefix are exported:" >&2
    printf '%s\n' "$bad" >&2
    exit 1
fi
declared=$(grep -o '^TVG_API [^(]*(' include/tvg.h | sed 's/.*[ *]\(tvg_[a-z0-9_]*\)(/\1/' | grep '^tvg_' | sort)
if [ "$exported" != "$declared" ]; then
    echo "check_exports: exported and declared symbols differ:" >&2
    diff <(printf '%s\n' "$declared") <(printf '%s\n' "$exported") >&2 || true
    exit 1
fi
printf '#include <tvg.h>\nint main(void) { return tvg_version_number() == TVG_VERSION_NUMBER ? 0 : 1; }\n' > "${TMPDIR:-/tmp}/tvg_hdr.c"
${CC:-cc} -std=c99 -pedantic -Wall -Wextra -Werror -Iinclude -fsyntax-only "${TMPDIR:-/tmp}/tvg_hdr.c"
${CXX:-c++} -x c++ -std=c++11 -pedantic -Wall -Wextra -Werror -Iinclude -fsyntax-only "${TMPDIR:-/tmp}/tvg_hdr.c"
echo "check_exports: $(printf '%s\n' "$exported" | wc -l) tvg_ symbols exported, all declared; header is C99 and C++ clean"
