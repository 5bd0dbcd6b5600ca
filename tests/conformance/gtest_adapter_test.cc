// The GoogleTest adapter as a plugin's own test suite uses it: a main that
// registers the conformance tests of one plugin file.

#include <gtest/gtest.h>

#include "conformance/gtest.h"

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  const int registered = ipem::conformance::register_tests(IPEM_PLUGIN_FILE);
  if (registered < 10) return 3;  // reduce: one knowledge source, ten checks
  return RUN_ALL_TESTS();
}
