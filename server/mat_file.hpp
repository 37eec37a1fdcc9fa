#pragma once
// MATLAB v5 .mat files of results, written by libmatio (the api stays JSON; the engine has no
// file formats). Used by GET /api/jobs/{id}/result.mat and `scole run --mat FILE`.
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace scole::server {

// The kinds whose result has a .mat form.
bool has_mat_form(const std::string& kind);

// A state-space result (api/kinds/state_space.cpp) as the bytes of a MATLAB v5 file with the
// variables A, B, C, D (double), frequencies_hz, damping, mode_numbers (column vectors),
// state_names, input_names, output_names (cell columns of char rows), input_units, output_units
// (cells), and convention, units (char rows). Throws std::runtime_error if libmatio fails or the
// result is not a state-space result.
std::string state_space_mat(const nlohmann::json& result);

}  // namespace scole::server
