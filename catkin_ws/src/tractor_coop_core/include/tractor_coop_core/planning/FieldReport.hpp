#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "tractor_coop_core/planning/FieldArea.hpp"

namespace tractor_coop {

/// Prints a real field's headland, cells, swaths and coverage figures.
void printFieldAreaPlan(const FieldAreaPlan& plan, std::ostream& out);

/// `tractor_coop_plan FIELD_FILE [--swath-width M] [--datum DATUM.yaml] [--ab-line X,Y,BEARING_DEG]`:
/// reads the field file, plans it and prints the figures and the CPU time it took. Returns the
/// exit status (2 with the error on `err` for a bad file or argument; nothing is planned then).
int runFieldPlan(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace tractor_coop
