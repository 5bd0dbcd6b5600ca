ipem_add_plugin(retract_range
  SOURCES retract_range_plugin.cc retract_range.cc
  LIBS ipem_plugins_common)
