#pragma once
/// @file
/// The one DataReaderListener of graspga: takes every valid sample into a callback (given the
/// sample, or the sample and its SampleInfo) and, optionally, reports the count of matched
/// remote writers. Callbacks run on a Fast DDS thread:
/// they must only queue, never block or create entities.

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <functional>
#include <type_traits>
#include <utility>

namespace graspga::dds {

template <typename Sample>
class TakeListener final : public eprosima::fastdds::dds::DataReaderListener {
 public:
  using Callback = std::function<void(Sample&&, const eprosima::fastdds::dds::SampleInfo&)>;
  using MatchedCallback = std::function<void(int matched_writers)>;

  /// `on_sample` takes (Sample&&) or (Sample&&, const SampleInfo&).
  template <typename OnSample>
  explicit TakeListener(OnSample on_sample, MatchedCallback on_matched = {})
      : on_sample_(wrap(std::move(on_sample))), on_matched_(std::move(on_matched)) {}

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    Sample sample;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) on_sample_(std::move(sample), info);
    }
  }

  void on_subscription_matched(
      eprosima::fastdds::dds::DataReader*,
      const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override {
    if (on_matched_) on_matched_(status.current_count);
  }

 private:
  template <typename OnSample>
  static Callback wrap(OnSample on_sample) {
    if constexpr (std::is_invocable_v<OnSample&, Sample&&,
                                      const eprosima::fastdds::dds::SampleInfo&>) {
      return Callback(std::move(on_sample));
    } else {
      return [f = std::move(on_sample)](Sample&& sample,
                                        const eprosima::fastdds::dds::SampleInfo&) mutable {
        f(std::move(sample));
      };
    }
  }

  Callback on_sample_;
  MatchedCallback on_matched_;
};

}  // namespace graspga::dds
