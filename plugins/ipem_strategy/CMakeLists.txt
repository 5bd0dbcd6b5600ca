ipem_add_plugin(ipem_strategy
  SOURCES ipem_strategy_plugin.cc ipem_strategy.cc
  LIBS ipem_plugins_common)
