// graspga-topic-capture: subscribes to one DDS topic by its type name alone and writes each
// sample's serialized bytes (CDR with its encapsulation header), as a reader of another vendor or
// ROS 2 would receive them, so that tests/ros decodes them with types made from ROS 2's own .msg
// files rather than from idl/. The reader's QoS is RViz2's display default: reliable, keep last 5,
// volatile (or transient local with --transient-local).
//
// graspga-topic-capture --domain N --topic rt/T --type pkg::msg::dds_::Name_ --out DIR
//     [--transient-local] [--timeout S] [--idle S] [--count K]
// Prints "matched" when a writer matches, then "samples K writers W" at the end. Stops after
// --count samples, --idle seconds without one (after the first), or --timeout seconds.
#include <chrono>
#include <cstdio>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fstream>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "protocol/action_topics.h"
#include "protocol/participant.h"

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

namespace {

// A type known by its name only: a sample is its payload's bytes.
class RawType : public fdds::TopicDataType {
 public:
  explicit RawType(const std::string& name) {
    setName(name.c_str());
    m_typeSize = 64 * 1024 * 1024;
    m_isGetKeyDefined = false;
    auto_fill_type_object(false);
    auto_fill_type_information(false);
  }
  bool serialize(void*, rtps::SerializedPayload_t*) override { return false; }
  bool deserialize(rtps::SerializedPayload_t* payload, void* data) override {
    auto* bytes = static_cast<std::vector<unsigned char>*>(data);
    bytes->assign(payload->data, payload->data + payload->length);
    return true;
  }
  std::function<uint32_t()> getSerializedSizeProvider(void*) override {
    return [] { return 0u; };
  }
  void* createData() override { return new std::vector<unsigned char>(); }
  void deleteData(void* data) override { delete static_cast<std::vector<unsigned char>*>(data); }
  bool getKey(void*, rtps::InstanceHandle_t*, bool) override { return false; }
};

}  // namespace

int main(int argc, char** argv) {
  int domain = 0;
  std::string topic_name, type_name, out_dir;
  bool transient_local = false;
  double timeout_s = 30.0, idle_s = 2.0;
  long count_limit = -1;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "graspga-topic-capture: " << arg << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (arg == "--domain")
      domain = std::stoi(value());
    else if (arg == "--topic")
      topic_name = value();
    else if (arg == "--type")
      type_name = value();
    else if (arg == "--out")
      out_dir = value();
    else if (arg == "--transient-local")
      transient_local = true;
    else if (arg == "--timeout")
      timeout_s = std::stod(value());
    else if (arg == "--idle")
      idle_s = std::stod(value());
    else if (arg == "--count")
      count_limit = std::stol(value());
    else {
      std::cerr << "graspga-topic-capture: unknown argument " << arg << "\n";
      return 2;
    }
  }
  if (topic_name.empty() || type_name.empty() || out_dir.empty()) {
    std::cerr << "graspga-topic-capture: --topic, --type and --out are required\n";
    return 2;
  }
  graspga::dds::Participant participant(domain, "graspga_topic_capture");
  fdds::TypeSupport type(new RawType(type_name));
  type.register_type(participant.get());
  fdds::Topic* topic =
      participant.get()->create_topic(topic_name, type_name, fdds::TOPIC_QOS_DEFAULT);
  fdds::Subscriber* subscriber = participant.get()->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  fdds::DataReaderQos qos;
  qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  qos.durability().kind =
      transient_local ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = 5;
  qos.endpoint().history_memory_policy = rtps::DYNAMIC_RESERVE_MEMORY_MODE;
  qos.data_sharing().off();
  fdds::DataReader* reader = subscriber->create_datareader(topic, qos);
  if (!topic || !reader) {
    std::cerr << "graspga-topic-capture: cannot create the reader of " << topic_name << "\n";
    return 1;
  }
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto last_sample = start;
  long samples = 0;
  int writers = 0;
  bool said_matched = false;
  std::vector<unsigned char> bytes;
  fdds::SampleInfo info;
  while (true) {
    fdds::SubscriptionMatchedStatus matched;
    reader->get_subscription_matched_status(matched);
    writers = std::max(writers, matched.total_count);
    if (matched.current_count > 0 && !said_matched) {
      said_matched = true;
      std::cout << "matched" << std::endl;
    }
    bool took = false;
    while (reader->take_next_sample(&bytes, &info) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      char name[32];
      std::snprintf(name, sizeof name, "/%05ld.cdr", samples);
      std::ofstream(out_dir + name, std::ios::binary)
          .write(reinterpret_cast<const char*>(bytes.data()),
                 static_cast<std::streamsize>(bytes.size()));
      ++samples;
      took = true;
      last_sample = Clock::now();
      if (count_limit >= 0 && samples >= count_limit) break;
    }
    const auto now = Clock::now();
    if (count_limit >= 0 && samples >= count_limit) break;
    if (std::chrono::duration<double>(now - start).count() > timeout_s) break;
    if (samples > 0 && std::chrono::duration<double>(now - last_sample).count() > idle_s) break;
    if (!took) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::cout << "samples " << samples << " writers " << writers << std::endl;
  subscriber->delete_datareader(reader);
  participant.get()->delete_subscriber(subscriber);
  participant.get()->delete_topic(topic);
  return 0;
}
