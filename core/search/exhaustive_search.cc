#include "core/search/exhaustive_search.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <limits>
#include <memory>
#include <mutex>
#include <queue>
#include <stdexcept>
#include <string>
#include <thread>

#include "core/quality/contact_model.h"
#include "core/quality/fast_grasp_evaluator.h"

namespace graspga {
namespace {

// Why pruning never drops a grasp that could be among the best (EpsilonBound):
//
// Epsilon is the radius r of the largest ball around the origin inside the grasp wrench space W
// (0 when the origin is not inside). For any unit vector u the point r u lies in that ball, so
// in W, and every point x of W has u . x <= h(u), W's support function. Hence r <= h(u) for
// every unit u, and r <= min over any set of unit vectors of h(u). With u = +-e_k (k < 6):
// - L1, W = conv{w_ij} over the D contacts i and their m edge wrenches j: a linear function's
//   maximum over a hull is at a vertex, so h(+-e_k) = max_i max_j (+-w_ij)_k, the largest of
//   the grasp's contacts' own extremes E_i(k, +-) = max_j (+-w_ij)_k;
// - L-infinity, W = sum_i conv{0, w_i1, ..., w_im} (Minkowski): support functions add, so
//   h(+-e_k) = sum_i max(0, E_i(k, +-)).
// So bound(g) = min over the 12 (k, sign) of that expression is >= epsilon(g) exactly. A grasp
// is skipped only when bound(g) < t - kPruneMargin, where t is the epsilon of the worst grasp of
// a full top_k list of the same worker. Every grasp in that list ranks above g, and the final
// list is the best top_k of all workers' lists under one total order (epsilon, then indices),
// so g, ranking below top_k grasps that are all candidates, is in no final list. The margin
// (1e-9, against evaluators that agree with the exact epsilon to 1e-13) covers rounding in
// the evaluated epsilons.
constexpr double kPruneMargin = 1e-9;

// Grasps done between updates of the shared progress count.
constexpr std::int64_t kProgressBatch = 1 << 16;

// a ranks before b: larger epsilon, then smaller indices.
bool ranks_before(const ArchivedGrasp& a, const ArchivedGrasp& b) {
  if (a.epsilon != b.epsilon) return a.epsilon > b.epsilon;
  return a.indices < b.indices;
}

// The top_k best grasps seen by one worker; top() is the worst of them.
class TopGrasps {
 public:
  explicit TopGrasps(int capacity) : capacity_(static_cast<std::size_t>(capacity)) {}
  bool full() const { return heap_.size() == capacity_; }
  double worst() const { return heap_.top().epsilon; }
  void offer(const ArchivedGrasp& grasp) {
    if (!full()) {
      heap_.push(grasp);
    } else if (ranks_before(grasp, heap_.top())) {
      heap_.pop();
      heap_.push(grasp);
    }
  }
  std::vector<ArchivedGrasp> take() {
    std::vector<ArchivedGrasp> out;
    while (!heap_.empty()) {
      out.push_back(heap_.top());
      heap_.pop();
    }
    return out;
  }

 private:
  struct Order {
    bool operator()(const ArchivedGrasp& a, const ArchivedGrasp& b) const {
      return ranks_before(a, b);
    }
  };
  std::size_t capacity_;
  std::priority_queue<ArchivedGrasp, std::vector<ArchivedGrasp>, Order> heap_;
};

// Calls visit(grasp) for every ascending D-subset of [0, n) whose first index is `first`.
template <typename Visit>
void for_each_grasp_from(int first, int n, int d, Visit&& visit) {
  Grasp grasp = Grasp::zeros(d);
  for (int k = 0; k < d; ++k) grasp[k] = first + k;
  if (grasp[d - 1] >= n) return;
  while (true) {
    visit(grasp);
    int k = d - 1;
    while (k >= 1 && grasp[k] == n - d + k) --k;
    if (k < 1) return;
    ++grasp[k];
    for (int j = k + 1; j < d; ++j) grasp[j] = grasp[j - 1] + 1;
  }
}

struct WorkerResult {
  std::int64_t force_closure = 0;
  std::int64_t evaluated = 0;
  std::vector<ArchivedGrasp> best;
  std::vector<double> epsilons;
};

}  // namespace

std::int64_t binomial(std::int64_t n, int k) {
  if (k < 0 || n < k) return 0;
  k = static_cast<int>(std::min<std::int64_t>(k, n - k));
  std::int64_t result = 1;
  for (int i = 1; i <= k; ++i) {
    // result * (n - k + i) / i is exact at every step (a binomial); check before multiplying.
    const std::int64_t factor = n - k + i;
    if (result > (std::int64_t{1} << 62) / factor) return -1;
    result = result * factor / i;
  }
  return result;
}

double quantile(const std::vector<double>& ascending, double p) {
  if (ascending.empty()) throw std::invalid_argument("quantile of no values");
  if (!(p >= 0.0 && p <= 1.0)) {
    throw std::invalid_argument("quantile p = " + std::to_string(p) + " is outside [0, 1]");
  }
  const double position = p * static_cast<double>(ascending.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, ascending.size() - 1);
  const double fraction = position - static_cast<double>(below);
  return ascending[below] + fraction * (ascending[above] - ascending[below]);
}

EpsilonBound::EpsilonBound(const GraspProblem& problem)
    : extremes_(static_cast<std::size_t>(problem.size()) * 12),
      linf_(problem.model().metric == QualityMetric::kLinf) {
  const int m = problem.model().cone_edges;
  Eigen::Matrix<double, 6, Eigen::Dynamic> wrenches(6, m);
  for (Eigen::Index p = 0; p < problem.size(); ++p) {
    contact_wrenches(problem.points().positions.col(p), problem.points().normals.col(p),
                     problem.frame(), problem.model(), wrenches);
    double* out = &extremes_[static_cast<std::size_t>(p) * 12];
    for (int k = 0; k < 6; ++k) {
      out[2 * k] = wrenches.row(k).maxCoeff();
      out[2 * k + 1] = (-wrenches.row(k)).maxCoeff();
    }
  }
}

double EpsilonBound::operator()(const Grasp& grasp) const {
  double bound = std::numeric_limits<double>::infinity();
  for (int axis = 0; axis < 12; ++axis) {
    double support = linf_ ? 0.0 : -std::numeric_limits<double>::infinity();
    for (const auto index : grasp) {
      const double extreme = extremes_[static_cast<std::size_t>(index) * 12 + axis];
      support = linf_ ? support + std::max(0.0, extreme) : std::max(support, extreme);
    }
    bound = std::min(bound, support);
  }
  return std::max(bound, 0.0);
}

ExhaustiveResult exhaustive_search(const GraspProblem& problem,
                                   const ExhaustiveParameters& parameters,
                                   const ExhaustiveProgress& progress) {
  const int d = parameters.fingers;
  const auto n = static_cast<int>(problem.size());
  if (d < kMinFingers || d > kMaxFingers) {
    throw std::invalid_argument("fingers = " + std::to_string(d) + " is outside [" +
                                std::to_string(kMinFingers) + ", " + std::to_string(kMaxFingers) +
                                "]");
  }
  if (n < d) {
    throw std::invalid_argument("a " + std::to_string(d) + "-finger grasp needs " +
                                std::to_string(d) + " points; the object has " + std::to_string(n));
  }
  if (parameters.threads < 1) throw std::invalid_argument("threads must be at least 1");
  if (parameters.top_k < 1) throw std::invalid_argument("top_k must be at least 1");
  const std::int64_t total = binomial(n, d);
  if (total < 0) {
    throw std::invalid_argument("C(" + std::to_string(n) + ", " + std::to_string(d) +
                                ") grasps is more than 2^62");
  }

  const EpsilonBound bound(problem);
  const std::unique_ptr<GraspEvaluator> prototype = make_evaluator(problem, parameters.evaluator);
  std::atomic<int> next_first{0};
  std::atomic<std::int64_t> done{0};
  std::atomic<int> running{parameters.threads};
  std::mutex mutex;
  std::condition_variable finished;
  std::vector<WorkerResult> results(static_cast<std::size_t>(parameters.threads));
  std::vector<std::exception_ptr> errors(results.size());

  const auto work = [&](std::size_t worker) {
    try {
      WorkerResult& out = results[worker];
      const std::unique_ptr<GraspEvaluator> evaluator = prototype->clone();
      auto* fast = dynamic_cast<FastGraspEvaluator*>(evaluator.get());
      TopGrasps top(parameters.top_k);
      std::int64_t unreported = 0;
      for (int first = next_first++; first < n; first = next_first++) {
        for_each_grasp_from(first, n, d, [&](const Grasp& grasp) {
          if (++unreported == kProgressBatch) {
            done += unreported;
            unreported = 0;
          }
          double epsilon = 0.0;
          if (fast != nullptr) {
            if (!fast->force_closure(grasp)) return;
            ++out.force_closure;
            if (!parameters.distribution && top.full() &&
                bound(grasp) < top.worst() - kPruneMargin) {
              return;
            }
            epsilon = fast->epsilon(grasp);
          } else {
            epsilon = evaluator->epsilon(grasp);
            if (epsilon <= 0.0) return;
            ++out.force_closure;
          }
          ++out.evaluated;
          if (parameters.distribution) out.epsilons.push_back(epsilon);
          top.offer({grasp, epsilon});
        });
      }
      done += unreported;
      out.best = top.take();
    } catch (...) {
      errors[worker] = std::current_exception();
      next_first = n;  // the others stop after their current first index
    }
    {
      std::lock_guard<std::mutex> lock(mutex);
      --running;
    }
    finished.notify_all();
  };

  std::vector<std::thread> workers;
  for (std::size_t w = 1; w < results.size(); ++w) workers.emplace_back(work, w);
  if (progress) {
    // This thread reports; worker 0 runs beside it.
    std::thread first_worker(work, 0);
    std::unique_lock<std::mutex> lock(mutex);
    while (!finished.wait_for(lock, std::chrono::milliseconds(200), [&] { return running == 0; })) {
      lock.unlock();
      progress(done.load(), total);
      lock.lock();
    }
    lock.unlock();
    first_worker.join();
  } else {
    work(0);
  }
  for (auto& worker : workers) worker.join();
  for (const auto& error : errors) {
    if (error) std::rethrow_exception(error);
  }
  if (progress) progress(total, total);

  ExhaustiveResult result;
  result.grasps = total;
  for (auto& worker : results) {
    result.force_closure += worker.force_closure;
    result.evaluated += worker.evaluated;
    result.best.insert(result.best.end(), worker.best.begin(), worker.best.end());
    result.epsilons.insert(result.epsilons.end(), worker.epsilons.begin(), worker.epsilons.end());
    worker = WorkerResult{};
  }
  result.pruned = result.force_closure - result.evaluated;
  std::sort(result.best.begin(), result.best.end(), ranks_before);
  if (result.best.size() > static_cast<std::size_t>(parameters.top_k)) {
    result.best.resize(static_cast<std::size_t>(parameters.top_k));
  }
  std::sort(result.epsilons.begin(), result.epsilons.end());
  return result;
}

}  // namespace graspga
