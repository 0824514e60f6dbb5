#include "cli/grasp_table.h"

namespace graspga {

namespace {

template <typename Indices>
std::string bracketed(const Indices& indices) {
  std::string text = "[";
  for (const auto index : indices) text += (text.size() > 1 ? " " : "") + std::to_string(index);
  return text + "]";
}

}  // namespace

std::string format_grasp(const Grasp& grasp) { return bracketed(grasp); }

std::string format_grasp(const std::vector<std::int32_t>& indices) { return bracketed(indices); }

void print_grasp_table(std::FILE* out, const std::vector<GraspRecord>& grasps) {
  if (grasps.empty()) return;
  const bool volume = grasps.front().measures.volume.has_value();
  const bool robust = grasps.front().measures.robust_mean.has_value();
  std::fprintf(out, "rank  epsilon      %s%scontacts\n", volume ? "volume       " : "",
               robust ? "robust mean  robust p10   " : "");
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    const GraspRecord& grasp = grasps[i];
    std::fprintf(out, "%4zu  %.6e  ", i + 1, grasp.epsilon);
    if (volume) std::fprintf(out, "%.6e ", grasp.measures.volume.value_or(0.0));
    if (robust) {
      std::fprintf(out, "%.6e %.6e ", grasp.measures.robust_mean.value_or(0.0),
                   grasp.measures.robust_p10.value_or(0.0));
    }
    std::fprintf(out, "%s\n", format_grasp(grasp.indices).c_str());
  }
}

void print_hand_fits(FILE* out, const RunRecord& record) {
  if (!record.hand_fits) return;
  std::fprintf(out, "hand %s: tried on %lld grasps, fitted %lld\n", record.hand_fits->hand.c_str(),
               static_cast<long long>(record.hand_fits->tried),
               static_cast<long long>(record.hand_fits->fitted));
}

}  // namespace graspga
