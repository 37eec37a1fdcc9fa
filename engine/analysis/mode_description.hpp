#pragma once
// Words for a mode, from where its energy and motion are (not from its number).
#include <string>

#include "engine/analysis/floating_system.hpp"
#include "engine/analysis/modal_analysis.hpp"

namespace scole {

std::string describe_mode(const FloatingSystem& system, const LinearSystem& lin, const Eigen::VectorXd& x,
                          double eigenvalue, const std::vector<NodalVector>& shape);

}  // namespace scole
