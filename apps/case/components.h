#pragma once
// The registry of case components (machines and others). Each is a folder of apps/ whose
// CMakeLists.txt calls tuberflow_case_component(NAME ...) and whose sources define
//   std::shared_ptr<CaseComponent> tuberflow::apps::make_NAME();
// apps/CMakeLists.txt adds the folders in order (one add_subdirectory line each) and generates
// make_case_components() from them. See apps/README.md.
#include "case/case_component.h"

#include <memory>
#include <vector>

namespace tuberflow::apps
{
/// Every registered component, freshly made, in registration order.
std::vector<std::shared_ptr<CaseComponent>> make_case_components();
} // namespace tuberflow::apps
