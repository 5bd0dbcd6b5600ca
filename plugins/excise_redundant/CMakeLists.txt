ipem_add_plugin(excise_redundant
  SOURCES excise_redundant_plugin.cc excise_redundant.cc
  LIBS ipem_plugins_common)
