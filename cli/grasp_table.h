#pragma once
/// @file
/// The grasp table the command-line tools print (graspga-offline, graspga-request,
/// graspga-optimum): rank, epsilon, the measures the run asked for, contacts.

#include <cstdio>
#include <string>
#include <vector>

#include "core/quality/grasp.h"
#include "core/request/run_record.h"

namespace graspga {

/// "[3 17 42 99]".
std::string format_grasp(const Grasp& grasp);
/// The same of indices as they come off the wire (a feedback's, shown before they are checked).
std::string format_grasp(const std::vector<std::int32_t>& indices);

/// One line per grasp in the given order, under a header; the volume and robust columns appear
/// when the first grasp has them (a run's grasps all have the same measures).
void print_grasp_table(std::FILE* out, const std::vector<GraspRecord>& grasps);

/// "hand allegro4: tried on 90 grasps, fitted 20", when the record has a hand; else nothing.
void print_hand_fits(FILE* out, const RunRecord& record);

}  // namespace graspga
