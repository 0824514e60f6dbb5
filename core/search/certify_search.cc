#include "core/search/certify_search.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <limits>
#include <memory>
#include <mutex>
#include <numeric>
#include <stdexcept>
#include <string>
#include <thread>

#include "core/common/random.h"
#include "core/quality/contact_model.h"
#include "core/quality/fast_grasp_evaluator.h"
#include "core/search/exhaustive_search.h"

namespace graspga {
namespace {

// Why a pruned subset has no completion that could be the best (the bound):
//
// Epsilon is the radius r of the largest ball about the origin inside the grasp wrench space W
// (0 without force closure), so for every unit vector u, r <= h_W(u), W's support function
// (the ball's point r u is in W). With h_p(u) = max over point p's edge wrenches w of u . w:
// - L1, W = conv of every contact's edge wrenches: h_W(u) = max over the grasp's points p of
//   h_p(u). A grasp with epsilon >= t therefore has, for every u of a direction set U, some
//   point p with h_p(u) >= t. Let bits(p) be the set of u in U with h_p(u) >= t - margin: such a
//   grasp's points' bits cover U. A prefix (points chosen so far) whose bits, with the bits of
//   every point that may still complete it (the later points in the order), leave some u
//   uncovered has no completion with epsilon >= t: it is skipped whole.
// - L-infinity, W = sum over contacts of conv{0, edge wrenches}: h_W(u) = sum over the D points
//   of max(0, h_p(u)) <= D max over p, so the same test holds with the threshold (t - margin) / D
//   for bits; a grasp whose bits cover U is then kept only if sum_p max(0, h_p(u)) >= t - margin
//   for every u of U.
// t is always the epsilon of a grasp examined (or the start threshold, a known grasp's), so
// every grasp at least as good as the best one found, the optimum among them, is examined: the
// result is the exhaustive pass's best, whatever the threshold's schedule or the threads. The
// margin (1e-9, against evaluators that agree with the exact epsilon to 1e-13) covers rounding.
//
// The bound on what is left: every grasp of first index >= f (points in the pass's order) uses
// only points q >= f, so its epsilon is at most min over u of max over q >= f of h_q(u) (L1), or
// D times that (L-infinity): upper(f), which does not grow with f. Once upper(f) is below the
// best epsilon, no grasp of first index f or later can beat it and the pass is certified there.
constexpr double kMargin = 1e-9;

// Directions a worker may add to the fixed ones (a multiple of 64).
constexpr int kAdaptiveDirections = 768;

using Words = std::vector<std::uint64_t>;

// a ranks before b: larger epsilon, then smaller indices (the exhaustive pass's order).
bool ranks_before(const ArchivedGrasp& a, const ArchivedGrasp& b) {
  if (a.epsilon != b.epsilon) return a.epsilon > b.epsilon;
  return a.indices < b.indices;
}

// What a worker needs of a threshold: each point's bits and the OR of the bits of every point
// from q on (q = n: none), W words a point: the K fixed directions, then the worker's own ones,
// added as it goes (the nearest facet normals of grasps it examined that fell short), whose
// slots not yet used hold 1 for every point.
struct Coverage {
  double threshold = -1.0;
  Words bits, suffix;
  Eigen::MatrixXd added;          // 6 x A: the worker's own directions
  Eigen::MatrixXd added_support;  // A x n: their support values (L-infinity: floored at 0)
  int added_count = 0;
  int words = 0;                // words in use: the fixed ones and those the added fill
  int oldest = 0;               // once all A are used: the slot a new direction replaces
  std::vector<Wrench> pending;  // directions waiting for a slot to be replaced
};

class Pass {
 public:
  Pass(const GraspProblem& problem, const CertifyParameters& parameters)
      : problem_(problem),
        parameters_(parameters),
        d_(parameters.fingers),
        linf_(problem.model().metric == QualityMetric::kLinf),
        directions_(certify_directions(parameters.directions, parameters.seed)),
        k_(parameters.directions),
        w_((parameters.directions + kAdaptiveDirections) / 64) {
    const std::vector<std::int32_t> allowed =
        allowed_points(parameters.constraints, problem.points());
    n_ = static_cast<int>(allowed.size());
    if (n_ < d_) {
      throw std::invalid_argument("the hand constraints leave " + std::to_string(n_) + " of " +
                                  std::to_string(problem.size()) + " points; a " +
                                  std::to_string(d_) + "-finger grasp needs at least " +
                                  std::to_string(d_));
    }
    const Eigen::MatrixXd all = point_supports(problem, directions_);
    // The order of the pass: points that cover the most directions at the start threshold
    // first, so that what is left covers less and its bound falls early.
    const double t0 = bit_threshold(parameters.start_threshold);
    std::vector<int> coverage(allowed.size());
    for (std::size_t i = 0; i < allowed.size(); ++i)
      coverage[i] = static_cast<int>((all.col(allowed[i]).array() >= t0).count());
    order_.resize(allowed.size());
    std::iota(order_.begin(), order_.end(), 0);
    std::stable_sort(order_.begin(), order_.end(),
                     [&](int a, int b) { return coverage[a] > coverage[b]; });
    for (int& slot : order_) slot = allowed[static_cast<std::size_t>(slot)];
    const int m = problem.model().cone_edges;
    wrenches_.resize(6, static_cast<Eigen::Index>(m) * n_);
    Eigen::Matrix<double, 6, Eigen::Dynamic> edge(6, m);
    for (int q = 0; q < n_; ++q) {
      contact_wrenches(problem.points().positions.col(order_[q]),
                       problem.points().normals.col(order_[q]), problem.frame(), problem.model(),
                       edge);
      wrenches_.middleCols(static_cast<Eigen::Index>(q) * m, m) = edge;
    }
    supports_.resize(k_, n_);
    for (int q = 0; q < n_; ++q) {
      supports_.col(q) = all.col(order_[q]);
      if (linf_) supports_.col(q) = supports_.col(q).cwiseMax(0.0);
    }
    upper_.assign(static_cast<std::size_t>(n_) + 1, 0.0);
    Eigen::VectorXd suffix_max = Eigen::VectorXd::Constant(k_, linf_ ? 0.0 : -1e300);
    for (int q = n_ - 1; q >= 0; --q) {
      suffix_max = suffix_max.cwiseMax(supports_.col(q));
      upper_[q] = std::max(0.0, suffix_max.minCoeff() * (linf_ ? d_ : 1));
    }
    weight_.resize(static_cast<std::size_t>(n_));
    for (int f = 0; f < n_; ++f) weight_[f] = binomial(n_ - 1 - f, d_ - 1);
    total_ = binomial(n_, d_);
    if (total_ < 0) throw std::invalid_argument("more than 2^62 grasps to certify");
    threshold_ = std::max(0.0, parameters.start_threshold);
    finished_.assign(static_cast<std::size_t>(n_), 0);
  }

  CertifyReport run(const CertifyProgress& progress) {
    const int threads = parameters_.threads;
    std::atomic<int> running{threads};
    std::mutex done_mutex;
    std::condition_variable finished;
    std::vector<std::exception_ptr> errors(static_cast<std::size_t>(threads));
    const auto work = [&](int worker) {
      try {
        work_on_first_indices();
      } catch (...) {
        errors[static_cast<std::size_t>(worker)] = std::current_exception();
        stop_ = true;
      }
      {
        std::lock_guard<std::mutex> lock(done_mutex);
        --running;
      }
      finished.notify_all();
    };
    std::vector<std::thread> workers;
    for (int w = 1; w < threads; ++w) workers.emplace_back(work, w);
    if (progress) {
      std::thread first(work, 0);
      std::unique_lock<std::mutex> lock(done_mutex);
      while (
          !finished.wait_for(lock, std::chrono::milliseconds(200), [&] { return running == 0; })) {
        lock.unlock();
        if (!progress(report(false))) stop_ = true;
        lock.lock();
      }
      lock.unlock();
      first.join();
    } else {
      work(0);
    }
    for (auto& worker : workers) worker.join();
    for (const auto& error : errors) {
      if (error) std::rethrow_exception(error);
    }
    CertifyReport out = report(true);
    if (progress) progress(out);
    return out;
  }

 private:
  double bit_threshold(double t) const { return linf_ ? (t - kMargin) / d_ : t - kMargin; }

  void set_bit(Coverage& coverage, int q, int slot, bool value) const {
    std::uint64_t& word = coverage.bits[static_cast<std::size_t>(q) * w_ + slot / 64];
    const std::uint64_t bit = std::uint64_t{1} << (slot % 64);
    word = value ? (word | bit) : (word & ~bit);
  }

  void build(Coverage& coverage, double t) const {
    if (coverage.words == 0) {
      coverage.added.resize(6, kAdaptiveDirections);
      coverage.added_support.resize(kAdaptiveDirections, n_);
      coverage.words = k_ / 64;
    }
    coverage.threshold = t;
    const double tb = bit_threshold(t);
    coverage.bits.assign(static_cast<std::size_t>(n_) * w_, ~std::uint64_t{0});
    coverage.suffix.assign(static_cast<std::size_t>(n_ + 1) * w_, 0);
    for (int q = 0; q < n_; ++q) {
      for (int u = 0; u < k_; ++u) set_bit(coverage, q, u, supports_(u, q) >= tb);
      for (int a = 0; a < coverage.added_count; ++a)
        set_bit(coverage, q, k_ + a, coverage.added_support(a, q) >= tb);
    }
    for (int q = n_ - 1; q >= 0; --q) {
      for (int x = 0; x < w_; ++x)
        coverage.suffix[static_cast<std::size_t>(q) * w_ + x] =
            coverage.suffix[static_cast<std::size_t>(q + 1) * w_ + x] |
            coverage.bits[static_cast<std::size_t>(q) * w_ + x];
    }
  }

  // Adds a unit direction to the worker's own: into a free slot at once (masks made before hold
  // 1 there, which only prunes less); once all are used, it waits in `pending` for
  // replace_directions(), which may only run where no mask but the first index's is in use.
  void add_direction(Coverage& coverage, const Wrench& u) const {
    if (u.squaredNorm() < 0.5) return;
    if (coverage.added_count == kAdaptiveDirections) {
      if (coverage.pending.size() < 64) coverage.pending.push_back(u);
      return;
    }
    set_direction(coverage, coverage.added_count++, u);
  }

  // The pending directions in place of the oldest ones.
  void replace_directions(Coverage& coverage) const {
    for (const Wrench& u : coverage.pending) {
      set_direction(coverage, coverage.oldest, u);
      coverage.oldest = (coverage.oldest + 1) % kAdaptiveDirections;
    }
    coverage.pending.clear();
  }

  // Direction u in the worker's slot a: its support value at every point, its bit at the
  // worker's threshold, the suffix ORs of that bit.
  void set_direction(Coverage& coverage, int a, const Wrench& u) const {
    const int slot = k_ + a;
    coverage.added.col(a) = u;
    const int m = problem_.model().cone_edges;
    const double tb = bit_threshold(coverage.threshold);
    for (int q = 0; q < n_; ++q) {
      double h =
          (u.transpose() * wrenches_.middleCols(static_cast<Eigen::Index>(q) * m, m)).maxCoeff();
      if (linf_) h = std::max(0.0, h);
      coverage.added_support(a, q) = h;
      set_bit(coverage, q, slot, h >= tb);
    }
    const std::uint64_t bit = std::uint64_t{1} << (slot % 64);
    const std::size_t word = static_cast<std::size_t>(slot / 64);
    std::uint64_t below = 0;
    for (int q = n_ - 1; q >= 0; --q) {
      below |= coverage.bits[static_cast<std::size_t>(q) * w_ + word] & bit;
      std::uint64_t& suffix = coverage.suffix[static_cast<std::size_t>(q) * w_ + word];
      suffix = (suffix & ~bit) | below;
    }
    coverage.suffix[static_cast<std::size_t>(n_) * w_ + word] &= ~bit;
    coverage.words = std::max(coverage.words, slot / 64 + 1);
  }

  // mask | other covers every direction in use.
  bool covers(const Coverage& coverage, const std::uint64_t* mask,
              const std::uint64_t* other) const {
    for (int x = 0; x < coverage.words; ++x) {
      if (~(mask[x] | other[x]) != 0) return false;
    }
    return true;
  }

  double current_threshold() {
    std::lock_guard<std::mutex> lock(best_mutex_);
    return threshold_;
  }

  // The best epsilon examined, or -1 before any: what the bound on the rest is held against (a
  // start threshold's grasp may lie in what the bound would close).
  double best_examined() {
    std::lock_guard<std::mutex> lock(best_mutex_);
    return best_known_ ? best_.epsilon : -1.0;
  }

  bool pair_ok(int a, int b) const {
    const HandConstraints& c = parameters_.constraints;
    if (!c.limits_pairs()) return true;
    const double squared =
        (problem_.points().positions.col(order_[a]) - problem_.points().positions.col(order_[b]))
            .squaredNorm();
    if (c.max_span > 0.0 && squared > c.max_span * c.max_span) return false;
    if (c.min_separation > 0.0 && squared < c.min_separation * c.min_separation) return false;
    return true;
  }

  struct Worker {
    Coverage coverage;
    std::unique_ptr<GraspEvaluator> evaluator;
    FastGraspEvaluator* fast = nullptr;
    std::vector<int> chosen;
    std::vector<Words> masks;  // masks[level]: the OR of the bits of chosen[0..level]
    std::int64_t candidates = 0, evaluated = 0;
  };

  void work_on_first_indices() {
    Worker worker;
    worker.evaluator = make_evaluator(problem_, parameters_.evaluator);
    worker.fast = dynamic_cast<FastGraspEvaluator*>(worker.evaluator.get());
    worker.chosen.assign(static_cast<std::size_t>(d_), 0);
    worker.masks.assign(static_cast<std::size_t>(d_), Words(static_cast<std::size_t>(w_), 0));
    for (int f = next_first_++; f <= n_ - d_ && !stop_; f = next_first_++) {
      const double t = current_threshold();
      if (upper_[f] < best_examined() - kMargin) {
        // Nothing from f on can beat the best: closed by the bound.
        std::lock_guard<std::mutex> lock(best_mutex_);
        closed_from_ = std::min(closed_from_, f);
        next_first_ = n_;
        break;
      }
      if (worker.coverage.threshold != t) build(worker.coverage, t);
      worker.chosen[0] = f;
      const auto* bits = worker.coverage.bits.data();
      std::copy(bits + static_cast<std::size_t>(f) * w_,
                bits + static_cast<std::size_t>(f + 1) * w_, worker.masks[0].begin());
      bool complete = true;
      if (covers(worker.coverage, worker.masks[0].data(),
                 worker.coverage.suffix.data() + static_cast<std::size_t>(f + 1) * w_))
        complete = extend(worker, 1, f);
      {
        std::lock_guard<std::mutex> lock(best_mutex_);
        candidates_ += worker.candidates;
        evaluated_ += worker.evaluated;
        worker.candidates = worker.evaluated = 0;
        if (complete) finished_[static_cast<std::size_t>(f)] = 1;
      }
    }
  }

  // Chooses the point of `level` after `previous`; false if stopped before the end.
  bool extend(Worker& worker, int level, int previous) {
    const Coverage& coverage = worker.coverage;
    const std::uint64_t* mask = worker.masks[static_cast<std::size_t>(level - 1)].data();
    const bool last = level == d_ - 1;
    for (int q = previous + 1; q <= n_ - (d_ - level); ++q) {
      if (level == 1) {
        if (stop_) return false;
        // A better grasp found meanwhile: prune at its epsilon from here on; and directions
        // learnt meanwhile replace old ones now, while only the first index's mask is in use.
        const double t = current_threshold();
        const bool replace = !worker.coverage.pending.empty();
        if (replace) replace_directions(worker.coverage);
        const bool rebuilt = t != coverage.threshold;
        if (rebuilt) build(worker.coverage, t);
        if (replace || rebuilt) {
          const auto* bits = worker.coverage.bits.data();
          std::copy(bits + static_cast<std::size_t>(worker.chosen[0]) * w_,
                    bits + static_cast<std::size_t>(worker.chosen[0] + 1) * w_,
                    worker.masks[0].begin());
        }
      }
      bool allowed = true;
      for (int c = 0; c < level && allowed; ++c) allowed = pair_ok(worker.chosen[c], q);
      if (!allowed) continue;
      const std::uint64_t* bits = coverage.bits.data() + static_cast<std::size_t>(q) * w_;
      if (last) {
        if (!covers(coverage, mask, bits)) continue;
        worker.chosen[static_cast<std::size_t>(level)] = q;
        examine(worker);
        continue;
      }
      std::uint64_t* next = worker.masks[static_cast<std::size_t>(level)].data();
      // Every word, the unused slots' too (1 in every point's bits): a slot a later direction
      // takes then reads as covered in masks made before it, which only prunes less.
      for (int x = 0; x < w_; ++x) next[x] = mask[x] | bits[x];
      if (!covers(coverage, next, coverage.suffix.data() + static_cast<std::size_t>(q + 1) * w_))
        continue;
      worker.chosen[static_cast<std::size_t>(level)] = q;
      if (!extend(worker, level + 1, q)) return false;
    }
    return true;
  }

  void examine(Worker& worker) {
    const double t = worker.coverage.threshold;
    if (linf_) {
      const auto& chosen = worker.chosen;
      for (int u = 0; u < k_; ++u) {
        double sum = 0.0;
        for (int c = 0; c < d_; ++c) sum += supports_(u, chosen[static_cast<std::size_t>(c)]);
        if (sum < t - kMargin) return;
      }
      for (int a = 0; a < worker.coverage.added_count; ++a) {
        double sum = 0.0;
        for (int c = 0; c < d_; ++c)
          sum += worker.coverage.added_support(a, chosen[static_cast<std::size_t>(c)]);
        if (sum < t - kMargin) return;
      }
    }
    ++worker.candidates;
    // The points' own indices, ascending (an insertion sort of at most 5).
    Grasp grasp = Grasp::zeros(d_);
    for (int c = 0; c < d_; ++c) {
      const int index =
          order_[static_cast<std::size_t>(worker.chosen[static_cast<std::size_t>(c)])];
      int slot = c;
      for (; slot > 0 && grasp[slot - 1] > index; --slot) grasp[slot] = grasp[slot - 1];
      grasp[slot] = index;
    }
    double epsilon = 0.0;
    if (worker.fast) {
      if (!worker.fast->force_closure(grasp)) return;
      epsilon = worker.fast->epsilon(grasp);
      // It fell short: its nearest facet's normal is a direction where it, and grasps like it,
      // are weak. Later candidates are tested against it too.
      if (epsilon < t - kMargin) add_direction(worker.coverage, worker.fast->last_facet_normal());
    } else {
      epsilon = worker.evaluator->epsilon(grasp);
      if (epsilon <= 0.0) return;
    }
    ++worker.evaluated;
    const ArchivedGrasp found{grasp, epsilon};
    std::lock_guard<std::mutex> lock(best_mutex_);
    if (!best_known_ || ranks_before(found, best_)) {
      best_ = found;
      best_known_ = true;
      threshold_ = std::max(threshold_, epsilon);
    }
  }

  CertifyReport report(bool final) {
    std::lock_guard<std::mutex> lock(best_mutex_);
    CertifyReport out;
    out.best = best_known_ ? best_ : ArchivedGrasp{Grasp::zeros(d_), 0.0};
    out.grasps = total_;
    out.candidates = candidates_;
    out.evaluated = evaluated_;
    std::int64_t closed = 0;
    int open_from = -1;
    for (int f = 0; f < n_; ++f) {
      const bool done = f >= closed_from_ || f > n_ - d_ || finished_[static_cast<std::size_t>(f)];
      if (done) {
        closed += weight_[static_cast<std::size_t>(f)];
      } else if (open_from < 0) {
        open_from = f;
      }
    }
    out.closed_share = total_ > 0 ? static_cast<double>(closed) / static_cast<double>(total_) : 1.0;
    out.upper_bound = open_from < 0 ? (best_known_ ? best_.epsilon : 0.0) : upper_[open_from];
    out.certified = final && open_from < 0;
    if (out.certified && best_known_) out.upper_bound = best_.epsilon;
    return out;
  }

  const GraspProblem& problem_;
  const CertifyParameters& parameters_;
  const int d_;
  const bool linf_;
  const Eigen::MatrixXd directions_;
  const int k_, w_;
  int n_ = 0;
  std::vector<int> order_;                             // the pass's position -> the point's index
  Eigen::Matrix<double, 6, Eigen::Dynamic> wrenches_;  // m edge wrenches a point, pass order
  Eigen::MatrixXd supports_;          // K x n, in the pass's order (L-infinity: floored at 0)
  std::vector<double> upper_;         // upper(f), f in [0, n]
  std::vector<std::int64_t> weight_;  // grasps of first index f
  std::int64_t total_ = 0;
  std::mutex best_mutex_;
  ArchivedGrasp best_;
  bool best_known_ = false;
  double threshold_ = 0.0;
  std::int64_t candidates_ = 0, evaluated_ = 0;
  std::vector<char> finished_;
  int closed_from_ = std::numeric_limits<int>::max();
  std::atomic<int> next_first_{0};
  std::atomic<bool> stop_{false};
};

}  // namespace

Eigen::MatrixXd certify_directions(int count, std::uint64_t seed) {
  Eigen::MatrixXd directions(6, count);
  Random rng(seed);
  for (int u = 0; u < count; ++u) {
    Eigen::Matrix<double, 6, 1> v = Eigen::Matrix<double, 6, 1>::Zero();
    if (u < 12) {
      v(u / 2) = u % 2 == 0 ? 1.0 : -1.0;
    } else {
      do {
        for (int k = 0; k < 6; ++k) {  // Box-Muller: Gaussian coordinates, uniform directions
          const double a = std::max(rng.uniform01(), 1e-300), b = rng.uniform01();
          v(k) = std::sqrt(-2.0 * std::log(a)) * std::cos(2.0 * M_PI * b);
        }
      } while (v.norm() < 1e-6);
      v.normalize();
    }
    directions.col(u) = v;
  }
  return directions;
}

Eigen::MatrixXd point_supports(const GraspProblem& problem, const Eigen::MatrixXd& directions) {
  const int m = problem.model().cone_edges;
  Eigen::Matrix<double, 6, Eigen::Dynamic> wrenches(6, m);
  Eigen::MatrixXd supports(directions.cols(), problem.size());
  for (Eigen::Index p = 0; p < problem.size(); ++p) {
    contact_wrenches(problem.points().positions.col(p), problem.points().normals.col(p),
                     problem.frame(), problem.model(), wrenches);
    supports.col(p) = (directions.transpose() * wrenches).rowwise().maxCoeff();
  }
  return supports;
}

CertifyReport certify_search(const GraspProblem& problem, const CertifyParameters& parameters,
                             const CertifyProgress& progress) {
  const int d = parameters.fingers;
  if (d < kMinFingers || d > kMaxFingers) {
    throw std::invalid_argument("fingers = " + std::to_string(d) + " is outside [" +
                                std::to_string(kMinFingers) + ", " + std::to_string(kMaxFingers) +
                                "]");
  }
  if (parameters.threads < 1) throw std::invalid_argument("threads must be at least 1");
  if (parameters.directions < 64 || parameters.directions % 64 != 0) {
    throw std::invalid_argument("directions = " + std::to_string(parameters.directions) +
                                " is not a positive multiple of 64");
  }
  validate_hand_constraints(parameters.constraints);
  Pass pass(problem, parameters);
  return pass.run(progress);
}

}  // namespace graspga
