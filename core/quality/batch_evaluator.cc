#include "core/quality/batch_evaluator.h"

namespace graspga {

namespace {
constexpr std::size_t kChunk = 8;  // grasps taken at once: amortizes the lock, balances the load
}

BatchEvaluator::BatchEvaluator(GraspEvaluator& evaluator, int threads) : evaluator_(evaluator) {
  for (int i = 1; i < threads; ++i) clones_.push_back(evaluator.clone());
  for (std::size_t i = 0; i < clones_.size(); ++i) workers_.emplace_back([this, i] { work(i); });
}

BatchEvaluator::~BatchEvaluator() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  start_.notify_all();
  for (auto& worker : workers_) worker.join();
}

void BatchEvaluator::run_share(GraspEvaluator& evaluator) {
  while (true) {
    std::size_t begin;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (next_ >= grasps_->size() || error_) return;
      begin = next_;
      next_ += kChunk;
    }
    const std::size_t end = std::min(begin + kChunk, grasps_->size());
    try {
      for (std::size_t i = begin; i < end; ++i) (*epsilon_)[i] = evaluator.epsilon((*grasps_)[i]);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!error_) error_ = std::current_exception();
      return;
    }
  }
}

void BatchEvaluator::work(std::size_t worker) {
  std::uint64_t seen = 0;
  while (true) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_.wait(lock, [&] { return closing_ || batch_ != seen; });
      if (closing_) return;
      seen = batch_;
    }
    run_share(*clones_[worker]);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      --busy_;
    }
    done_.notify_all();
  }
}

void BatchEvaluator::evaluate(const std::vector<Grasp>& grasps, std::vector<double>& epsilon) {
  epsilon.resize(grasps.size());
  if (grasps.empty()) return;
  if (workers_.empty() || grasps.size() <= kChunk) {
    for (std::size_t i = 0; i < grasps.size(); ++i) epsilon[i] = evaluator_.epsilon(grasps[i]);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    grasps_ = &grasps;
    epsilon_ = &epsilon;
    next_ = 0;
    error_ = nullptr;
    busy_ = static_cast<int>(workers_.size());
    ++batch_;
  }
  start_.notify_all();
  run_share(evaluator_);
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [&] { return busy_ == 0; });
  if (error_) std::rethrow_exception(error_);
}

}  // namespace graspga
