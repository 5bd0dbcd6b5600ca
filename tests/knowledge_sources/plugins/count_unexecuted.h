#pragma once
// A well-behaved test knowledge source, `count-unexecuted`: one flaw per live
// unexecuted primitive step, fixed by marking the step executing or timed
// out. Real enough to exercise detect, fixes and apply on a Plan, and
// shared by the plugins `ipem-test-good` and `ipem-test-clash`.

#include "knowledge_sources/plugin_api.h"

namespace ipem::knowledge_sources::test_plugins {

KnowledgeSourceInfo count_unexecuted_info();
KnowledgeSourceFactory count_unexecuted_factory();

}  // namespace ipem::knowledge_sources::test_plugins
