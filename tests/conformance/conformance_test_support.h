#pragma once
// What the conformance tests share: one kit with the default options (its
// sample plans are generated once per test process) and the built-in
// plugin files of this build.

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "conformance/conformance.h"

namespace ipem::conformance::testing {

inline const Kit& default_kit() {
  static const Kit kit;
  return kit;
}

inline std::vector<std::filesystem::path> builtin_plugin_files() {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(IPEM_BUILD_PLUGIN_DIR))
    if (entry.path().extension() == ".so") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

inline std::string text_of(const Report& report) {
  std::ostringstream out;
  report.print(out);
  return out.str();
}

}  // namespace ipem::conformance::testing
