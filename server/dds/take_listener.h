#pragma once
/// @file
/// A DataReaderListener that takes every valid sample and hands it to a callback. The callback
/// runs on a Fast DDS thread: it must only queue the sample, never block or create entities.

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
  explicit TakeListener(Callback on_sample) : on_sample_(std::move(on_sample)) {}

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    Sample sample;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) on_sample_(std::move(sample));
    }
  }

 private:
  Callback on_sample_;
};

}  // namespace graspga::dds
