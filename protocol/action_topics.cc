#include "protocol/action_topics.h"

#include <cctype>
#include <cstdlib>
#include <stdexcept>

namespace graspga::dds {

namespace fdds = eprosima::fastdds::dds;

ActionTopics action_topics(const std::string& action_name) {
  const bool bad_edges = action_name.empty() || action_name.front() == '/' ||
                         action_name.back() == '/' ||
                         std::isdigit(static_cast<unsigned char>(action_name.front()));
  bool bad_chars = false;
  for (char c : action_name) {
    bad_chars |= !(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '/');
  }
  if (bad_edges || bad_chars || action_name.find("//") != std::string::npos) {
    throw std::invalid_argument("action name '" + action_name +
                                "' is not a ROS 2 name (letters, digits, '_' and inner '/')");
  }
  const std::string base = "rt/" + action_name;
  return {base + "/goal",        base + "/cancel",           base + "/cancel_reply",
          base + "/goal_event",  base + "/_action/feedback", base + "/_action/status",
          base + "/result",      base + "/servers",          base + "/viz/cloud",
          base + "/viz/markers", base + "/viz/poses",        base + "/viz/fitness"};
}

namespace {

template <typename Qos>
Qos make_qos(TopicKind kind) {
  Qos qos;
  qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  qos.reliability().max_blocking_time = {5, 0};
  switch (kind) {
    case TopicKind::kRequest:
      qos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
      qos.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
      break;
    case TopicKind::kFeedback:
      qos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
      qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
      qos.history().depth = 10;
      break;
    case TopicKind::kStatus:
    case TopicKind::kViz:
      qos.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
      qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
      qos.history().depth = 1;
      break;
    case TopicKind::kEvent:
    case TopicKind::kResult:
      qos.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
      qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
      qos.history().depth = 1;                  // per goal id: these topics are keyed
      qos.resource_limits().max_instances = 0;  // unlimited goals (Fast DDS defaults to 10)
      qos.resource_limits().max_samples_per_instance = 1;
      qos.resource_limits().max_samples = 0;
      break;
  }
  if (kind == TopicKind::kRequest) {
    qos.resource_limits().max_samples = 0;
    qos.resource_limits().max_instances = 0;
    qos.resource_limits().max_samples_per_instance = 0;
  }
  // Samples are variable-sized (object point sets, results): grow buffers as needed.
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_RESERVE_MEMORY_MODE;
  // No shared memory at all, as in the transports (participant.cc): Fast DDS would share the
  // fixed-size samples (cancel requests) through /dev/shm segments, which killed processes leave
  // behind.
  qos.data_sharing().off();
  return qos;
}

}  // namespace

fdds::DataWriterQos writer_qos(TopicKind kind) {
  fdds::DataWriterQos qos = make_qos<fdds::DataWriterQos>(kind);
  qos.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 100000000);
  return qos;
}

fdds::DataReaderQos reader_qos(TopicKind kind) {
  fdds::DataReaderQos qos = make_qos<fdds::DataReaderQos>(kind);
  if (kind == TopicKind::kEvent || kind == TopicKind::kResult) {
    // A remote writer's dispose or unregister arrives with an empty payload (the key travels as
    // a key hash), and Fast DDS 2.9's DYNAMIC_RESERVE payload pool refuses an empty payload
    // (TopicPayloadPool_impl/Dynamic.hpp: `size > 0u && ...`). The reader then drops the change
    // without acknowledging it, and every later sample of that writer waits behind it for
    // ever: a client stopped receiving results once the server expired one of its older
    // results. (A reader in the writer's process is spared: intraprocess delivery hands it the
    // change as it is.) These keyed topics are where instances end (expired results, servers
    // that leave), so their readers preallocate a few payloads of the type's bound instead and
    // grow them when a sample is larger.
    qos.endpoint().history_memory_policy =
        eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
    qos.resource_limits().allocated_samples = 4;
  }
  return qos;
}

int parse_domain_id(const std::string& text) {
  char* end = nullptr;
  const long value = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || value < 0 || value > 232) {
    throw std::invalid_argument("domain id '" + text + "' is not an integer in [0, 232]");
  }
  return static_cast<int>(value);
}

int default_domain_id() {
  const char* env = std::getenv("ROS_DOMAIN_ID");
  if (env == nullptr || *env == '\0') return 0;
  try {
    return parse_domain_id(env);
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument(std::string("ROS_DOMAIN_ID: ") + error.what());
  }
}

}  // namespace graspga::dds
