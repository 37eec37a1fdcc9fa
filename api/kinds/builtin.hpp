#pragma once
#include <vector>

#include "api/job_kind.hpp"

namespace scole::api {
// The list of built-in job kinds. To add a kind, add its factory here.
std::vector<JobKind> builtin_job_kinds();
}  // namespace scole::api
