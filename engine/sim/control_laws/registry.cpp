#include "engine/sim/control_laws/registry.hpp"

#include <string>

#include "engine/common/errors.hpp"

namespace scole {

// Each law's factory, defined in its own file of this folder.
std::unique_ptr<ManeuverContribution> make_natural_control(const QuasimodalModel&, const ManeuverSimulationSpec&);
std::unique_ptr<ManeuverContribution> make_pole_placement(const QuasimodalModel&, const ManeuverSimulationSpec&);
std::unique_ptr<ManeuverContribution> make_uniform_damping(const QuasimodalModel&, const ManeuverSimulationSpec&);
std::unique_ptr<ManeuverContribution> make_decentralized_control(const QuasimodalModel&, const ManeuverSimulationSpec&);

const std::vector<ControlLawEntry>& control_laws() {
  static const std::vector<ControlLawEntry> laws = {
      {FeedbackLaw::None, "none", false, nullptr},
      {FeedbackLaw::Natural, "natural", true, make_natural_control},
      {FeedbackLaw::PolePlacement, "pole-placement", false, make_pole_placement},
      {FeedbackLaw::UniformDamping, "uniform-damping", false, make_uniform_damping},
      {FeedbackLaw::Decentralized, "decentralized", false, make_decentralized_control},
  };
  return laws;
}

const ControlLawEntry& control_law(FeedbackLaw law) {
  for (const ControlLawEntry& e : control_laws())
    if (e.law == law) return e;
  throw InputError("control", "no such control law (" + std::to_string(static_cast<int>(law)) + ")");
}

}  // namespace scole
