#pragma once
// A benchmark program's own size flag (`--window=30`), which Google Benchmark would refuse as
// unknown: taken out of argv before benchmark::Initialize sees it.

#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

namespace sunfleet::test {

/// Removes every `--<name>=<value>` from argv (argc shrinks) and stores the last value in
/// `value`. Returns false, after saying why on stderr, for a value that is not a number in
/// (lo, hi]; the caller exits 2.
inline bool take_flag(int& argc, char** argv, std::string_view name, double lo, double hi, double& value) {
  const std::string prefix = "--" + std::string(name) + "=";
  int kept = 0;
  for (int i = 0; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (i == 0 || a.substr(0, prefix.size()) != prefix) {
      argv[kept++] = argv[i];
      continue;
    }
    const std::string text(a.substr(prefix.size()));
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !(v > lo && v <= hi)) {
      std::fprintf(stderr, "%s: --%s must be a number in (%g, %g], got '%s'\n", argv[0], std::string(name).c_str(), lo,
                   hi, text.c_str());
      return false;
    }
    value = v;
  }
  argc = kept;
  argv[argc] = nullptr;
  return true;
}

}  // namespace sunfleet::test
