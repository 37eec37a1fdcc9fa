#pragma once
// docs/figures.md, generated from the engine: one section per paper figure the engine reproduces
// (Figs. 5-16): the paper's claim, our numbers, the verdict, the named scenario (GET /api/presets)
// that produces it and the dashboard's picture of it (docs/img/figures/, scripts/update-figures.sh).
#include <string>
#include <vector>

namespace scole::api {
std::string figures_report_markdown();
// The pictures the report links, relative to docs/ (img/figures/NAME.png), in order.
std::vector<std::string> figures_report_images();
}  // namespace scole::api
