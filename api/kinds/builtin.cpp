#include "api/kinds/builtin.hpp"

namespace scole::api {

JobKind selftest_job_kind();  // kinds/selftest.cpp
JobKind modes_job_kind();     // kinds/modes.cpp
JobKind stability_job_kind();          // kinds/stability.cpp
JobKind joint_placement_job_kind();    // kinds/stability.cpp
JobKind equilibrium_job_kind();        // kinds/equilibrium.cpp
JobKind maneuver_plan_job_kind();      // kinds/maneuver.cpp
JobKind maneuver_job_kind();           // kinds/maneuver.cpp
JobKind state_space_job_kind();        // kinds/state_space.cpp
JobKind study_job_kind();              // kinds/study.cpp

std::vector<JobKind> builtin_job_kinds() {
  std::vector<JobKind> kinds;
  // Each kind lives in its own file under api/kinds/ and is appended here.
  kinds.push_back(modes_job_kind());
  kinds.push_back(stability_job_kind());
  kinds.push_back(joint_placement_job_kind());
  kinds.push_back(equilibrium_job_kind());
  kinds.push_back(maneuver_plan_job_kind());
  kinds.push_back(maneuver_job_kind());
  kinds.push_back(state_space_job_kind());
  kinds.push_back(study_job_kind());
  kinds.push_back(selftest_job_kind());
  return kinds;
}

}  // namespace scole::api
