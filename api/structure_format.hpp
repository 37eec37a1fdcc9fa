#pragma once
// The custom structure format (docs/structure-format.md): parsing of a custom model into a
// scole::Structure with every check naming the field, its normalized form and its JSON Schema,
// all from the Range constants of api/structure_format.cpp.
#include <nlohmann/json.hpp>
#include <string>

#include "engine/analysis/floating_system.hpp"
#include "engine/model/structure.hpp"

namespace scole::api {

struct ParsedStructure {
  Structure structure;
  SystemOptions system;        // the explicit "options" (the preload option); defaults otherwise
  nlohmann::json normalized;   // every default written out
};

// `m` is the model object, `path` its spec path ("model"). Throws ApiError naming the field.
// Keys other parsers own (e.g. a rigid body) are passed in `extra_keys` and left alone.
ParsedStructure parse_structure(const nlohmann::json& m, const std::string& path,
                                const std::vector<std::string>& extra_keys = {});

// The checks of the whole structure (gravity held, one piece, no coincident nodes, no mechanism);
// parse_structure runs them unless `m` holds one of `extra_keys`, whose parser then calls this
// once its part (e.g. a rigid body joining pieces) is in. Throws ApiError naming the field.
void check_whole_structure(const Structure& s, const std::string& path);

// The JSON Schema of the custom structure (the "custom" form of model_schema()).
nlohmann::json structure_schema();

}  // namespace scole::api
