ipem_add_test(cli_tests SOURCES cli_test.cc LIBS)
add_dependencies(cli_tests ipem)  # the tests run the built `ipem`
