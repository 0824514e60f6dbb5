// Samples a broken or hostile peer can put on graspga's topics: the server drops them and keeps
// serving. Fast DDS hands each sample to the type's deserialize(); the generated one lets Fast
// CDR's exceptions out for anything but a short buffer, which ended the process.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <string>
#include <thread>
#include <vector>

#include "graspgaPubSubTypes.h"
#include "protocol/action_topics.h"
#include "protocol/participant.h"
#include "server_process.h"
#include "tests/common/run_command.h"

namespace graspga {
namespace {

using namespace std::chrono_literals;
using eprosima::fastrtps::types::ReturnCode_t;
using ::testing::HasSubstr;

// A type that claims another type's name and writes whatever bytes it is given.
class RawBytesType : public eprosima::fastdds::dds::TopicDataType {
 public:
  explicit RawBytesType(const std::string& name) {
    setName(name.c_str());
    m_typeSize = 1 << 16;
    m_isGetKeyDefined = false;
  }
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    const auto* bytes = static_cast<std::string*>(data);
    std::memcpy(payload->data, bytes->data(), bytes->size());
    payload->length = static_cast<std::uint32_t>(bytes->size());
    return true;
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t*, void*) override { return false; }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    return [data] { return static_cast<std::uint32_t>(static_cast<std::string*>(data)->size()); };
  }
  void* createData() override { return new std::string(); }
  void deleteData(void* data) override { delete static_cast<std::string*>(data); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};

TEST(HostileSamplesTest, MalformedGoalsAreDroppedAndTheServerKeepsServing) {
  constexpr int kDomain = 143;
  testing::ServerProcess server(kDomain);
  {
    dds::Participant rogue(kDomain, "rogue", dds::ParticipantOptions{});
    const std::string type_name =
        graspga_interfaces::action::dds_::PlanGrasps_SendGoal_Request_PubSubType().getName();
    eprosima::fastdds::dds::TypeSupport type(new RawBytesType(type_name));
    type.register_type(rogue.get());
    auto* topic = rogue.get()->create_topic(dds::action_topics(dds::kDefaultActionName).goal,
                                            type_name, eprosima::fastdds::dds::TOPIC_QOS_DEFAULT);
    ASSERT_NE(topic, nullptr);
    auto* writer = rogue.writer(topic, dds::writer_qos(dds::TopicKind::kRequest));
    const auto matched = [writer] {
      eprosima::fastdds::dds::PublicationMatchedStatus status;
      writer->get_publication_matched_status(status);
      return status.current_count;
    };
    for (int i = 0; i < 100 && matched() == 0; ++i) std::this_thread::sleep_for(50ms);
    ASSERT_EQ(matched(), 1);
    std::vector<std::string> samples = {
        std::string("\x00\xff\x00\x00", 4) + std::string(64, '\0'),  // no such encapsulation
        std::string("\x00\x01\x00\x00\x01", 5),                      // ends inside the goal id
        std::string("\x00\x01\x00\x00", 4) + std::string(16, '\x7f') +
            std::string("\xff\xff\xff\x7f", 4),  // a name of 2 GB in 24 bytes
    };
    for (std::string& bytes : samples) ASSERT_TRUE(writer->write(&bytes));
    ASSERT_EQ(writer->wait_for_acknowledgments({5, 0}), ReturnCode_t::RETCODE_OK);
  }
  std::this_thread::sleep_for(200ms);
  ASSERT_EQ(server.wait(0ms), -1) << "the server ended:\n" << server.log();
  const testing::CommandOutcome goal = testing::run_command(
      std::string(GRASPGA_REQUEST_BIN) + " --domain " + std::to_string(kDomain) +
      " --object torus --points 200 --population 10 --generations 2 --quiet");
  EXPECT_EQ(goal.exit_code, 0) << goal.output << "\nserver log:\n" << server.log();
  EXPECT_THAT(goal.output, HasSubstr("unique force-closure grasps"));
}

}  // namespace
}  // namespace graspga
