ipem_add_plugin(best_first
  SOURCES best_first_plugin.cc best_first.cc guide_keeper.cc plan_adaptation.cc plan_guide.cc plan_replay.cc
  LIBS ipem_plugins_guides ipem_plugins_heuristics ipem_plugins_common)
