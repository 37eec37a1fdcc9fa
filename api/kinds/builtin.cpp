#include "api/kinds/builtin.hpp"

namespace scole::api {

std::vector<JobKind> builtin_job_kinds() {
  std::vector<JobKind> kinds;
  // Each kind lives in its own file under api/kinds/ and is appended here.
  return kinds;
}

}  // namespace scole::api
