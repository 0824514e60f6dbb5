#pragma once
/// @file
/// The one DataReaderListener of graspga: takes every valid sample into a callback and,
/// optionally, reports the count of matched remote writers. Callbacks run on a Fast DDS thread:
/// they must only queue, never block or create entities.

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <functional>
#include <utility>

namespace graspga::dds {

template <typename Sample>
class TakeListener final : public eprosima::fastdds::dds::DataReaderListener {
 public:
  using Callback = std::function<void(Sample&&)>;
  using MatchedCallback = std::function<void(int matched_writers)>;

  explicit TakeListener(Callback on_sample, MatchedCallback on_matched = {})
      : on_sample_(std::move(on_sample)), on_matched_(std::move(on_matched)) {}

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    Sample sample;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) on_sample_(std::move(sample));
    }
  }

  void on_subscription_matched(
      eprosima::fastdds::dds::DataReader*,
      const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override {
    if (on_matched_) on_matched_(status.current_count);
  }

 private:
  Callback on_sample_;
  MatchedCallback on_matched_;
};

}  // namespace graspga::dds
