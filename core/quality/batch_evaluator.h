#pragma once
/// @file
/// Evaluates a batch of grasps on several threads, each with its own evaluator (clone()), with
/// results identical to one thread: each epsilon depends only on its grasp.

#include <condition_variable>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "core/quality/grasp_evaluator.h"

namespace graspga {

class BatchEvaluator {
 public:
  /// @param evaluator  used by the calling thread; `threads - 1` clones serve the other threads.
  /// @param threads    >= 1; 1 evaluates on the calling thread only.
  BatchEvaluator(GraspEvaluator& evaluator, int threads);
  ~BatchEvaluator();
  BatchEvaluator(const BatchEvaluator&) = delete;
  BatchEvaluator& operator=(const BatchEvaluator&) = delete;

  /// epsilon[i] = epsilon of grasps[i]; `epsilon` is resized. Exceptions of an evaluator (a bad
  /// index) are rethrown on the calling thread.
  void evaluate(const std::vector<Grasp>& grasps, std::vector<double>& epsilon);

  int threads() const { return static_cast<int>(clones_.size()) + 1; }

 private:
  void work(std::size_t worker);
  void run_share(GraspEvaluator& evaluator);

  GraspEvaluator& evaluator_;
  std::vector<std::unique_ptr<GraspEvaluator>> clones_;
  std::vector<std::thread> workers_;

  std::mutex mutex_;
  std::condition_variable start_;
  std::condition_variable done_;
  std::uint64_t batch_ = 0;  // incremented per batch; workers wait for a new value
  int busy_ = 0;             // workers still on the current batch
  bool closing_ = false;
  const std::vector<Grasp>* grasps_ = nullptr;
  std::vector<double>* epsilon_ = nullptr;
  std::size_t next_ = 0;  // next grasp index to take (under mutex_)
  std::exception_ptr error_;
};

}  // namespace graspga
