ipem_add_plugin(excise_range
  SOURCES excise_range_plugin.cc excise_range.cc
  LIBS ipem_plugins_common)
