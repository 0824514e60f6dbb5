// Plans a grasp through the installed graspga::client: a sampled torus, a small GA, on the
// server of the given domain. Exit status 0 only when the goal succeeded with grasps.
//
//   graspga-consumer DOMAIN
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "core/common/random.h"
#include "core/geometry/shapes.h"
#include "core/geometry/triangle_mesh.h"
#include "core/request/plan_parameters.h"
#include "graspga_client.h"
#include "protocol/goal_conversion.h"
#include "protocol/status.h"

using namespace std::chrono_literals;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: graspga-consumer DOMAIN\n");
    return 2;
  }
  try {
    const int domain = std::atoi(argv[1]);
    const std::string profile = std::string(GRASPGA_PROFILES_DIR) + "/udp_only.xml";

    graspga::PlanParameters parameters;
    parameters.search.seed = 5;
    parameters.search.population = 20;
    parameters.search.generations = 5;
    parameters.top_k = 10;
    graspga::Random rng(parameters.search.seed);
    const graspga::SurfaceSample torus = graspga::sample_surface(graspga::make_torus(), 200, rng);

    graspga::client::Client client(domain, graspga::dds::kDefaultActionName, profile);
    if (!client.wait_for_server(30s)) {
      std::fprintf(stderr, "graspga-consumer: no server on domain %d within 30 s\n", domain);
      return 1;
    }
    const auto goal = graspga::dds::make_goal("torus", "consumer", torus.points.positions,
                                              torus.points.normals, parameters);
    const auto handle = client.submit(goal);
    if (handle->wait_accepted(30s) != graspga::client::Acceptance::kAccepted) {
      std::fprintf(stderr, "graspga-consumer: goal not accepted: %s\n",
                   handle->rejection_reason().c_str());
      return 1;
    }
    const auto result = handle->wait_result(120s);
    if (!result) {
      std::fprintf(stderr, "graspga-consumer: no result within 120 s\n");
      return 1;
    }
    const auto& grasps = result->result().grasps();
    std::printf("status %d, %zu grasps, best epsilon %.6e: %s\n", result->status(), grasps.size(),
                grasps.empty() ? 0.0 : grasps.front().epsilon(),
                result->result().message().c_str());
    return result->status() == graspga::dds::kStatusSucceeded && !grasps.empty() ? 0 : 1;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "graspga-consumer: %s\n", error.what());
    return 1;
  }
}
