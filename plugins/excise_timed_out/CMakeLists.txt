ipem_add_plugin(excise_timed_out
  SOURCES excise_timed_out_plugin.cc excise_timed_out.cc
  LIBS ipem_plugins_common)
