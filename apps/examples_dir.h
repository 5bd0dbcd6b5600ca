#pragma once
// Where the `ipem` command finds the project's examples (the built-in
// scenario, the conformance kit's sample tasks): share/ipem/examples beside
// an installed binary (P/bin/ipem -> P/share/ipem/examples), else the
// source tree's examples/ it was built from. The binary's own location is
// used, not the configured prefix, so a prefix copied elsewhere still works.

#include <filesystem>
#include <system_error>

namespace ipem::apps {

inline std::filesystem::path examples_dir() {
  std::error_code ignored;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ignored);
  const std::filesystem::path installed = exe.parent_path().parent_path() / "share/ipem/examples";
  if (std::filesystem::is_directory(installed, ignored)) return installed;
  return std::filesystem::path(IPEM_SOURCE_DIR) / "examples";
}

}  // namespace ipem::apps
