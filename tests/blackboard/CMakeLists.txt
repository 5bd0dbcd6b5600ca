ipem_add_test(symbols_tests SOURCES symbols_test.cc LIBS ipem_blackboard)
ipem_add_test(ordering_tests SOURCES ordering_test.cc LIBS ipem_blackboard)
ipem_add_test(codesignation_tests SOURCES codesignation_test.cc LIBS ipem_blackboard)
ipem_add_test(plan_tests SOURCES plan_test.cc plan_decomposition_test.cc plan_events_test.cc plan_property_test.cc well_formed_test.cc plan_graph_test.cc LIBS ipem_blackboard)
