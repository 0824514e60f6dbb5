// The security directory adapter and a secured Participant: every bad input is a SecurityError
// naming the problem; good credentials (made at test time by make-test-pki.sh) give a secured
// participant whose permissions Fast DDS enforces when it creates writers and readers.

#include "protocol/security.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "graspgaPubSubTypes.h"
#include "protocol/action_topics.h"
#include "protocol/participant.h"
#include "tests/common/test_pki.h"

namespace graspga::dds {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

/// A copy of the client's security directory, to break one file at a time.
class SecurityDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("graspga_security_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::copy(testing::security_dir("client"), dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const char* name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

TEST_F(SecurityDirTest, GivesThePluginsAndTheFilesOfTheDirectory) {
  const auto policy = security_properties(dir_.string());
  std::map<std::string, std::string> properties;
  for (const auto& p : policy.properties()) properties[p.name()] = p.value();
  EXPECT_EQ(properties.size(), 9u);
  EXPECT_EQ(properties["dds.sec.auth.plugin"], "builtin.PKI-DH");
  EXPECT_EQ(properties["dds.sec.access.plugin"], "builtin.Access-Permissions");
  EXPECT_EQ(properties["dds.sec.crypto.plugin"], "builtin.AES-GCM-GMAC");
  EXPECT_EQ(properties["dds.sec.auth.builtin.PKI-DH.identity_ca"], "file://" + path("ca.pem"));
  EXPECT_EQ(properties["dds.sec.auth.builtin.PKI-DH.identity_certificate"],
            "file://" + path("cert.pem"));
  EXPECT_EQ(properties["dds.sec.auth.builtin.PKI-DH.private_key"], "file://" + path("key.pem"));
  EXPECT_EQ(properties["dds.sec.access.builtin.Access-Permissions.permissions_ca"],
            "file://" + path("ca.pem"));
  EXPECT_EQ(properties["dds.sec.access.builtin.Access-Permissions.governance"],
            "file://" + path("governance.p7s"));
  EXPECT_EQ(properties["dds.sec.access.builtin.Access-Permissions.permissions"],
            "file://" + path("permissions.p7s"));
}

TEST_F(SecurityDirTest, AMissingDirectoryIsNamed) {
  EXPECT_THAT([] { security_properties("/nonexistent/graspga"); },
              ThrowsMessage<SecurityError>(
                  HasSubstr("security directory '/nonexistent/graspga' does not exist")));
  EXPECT_THAT([] { security_properties(""); },
              ThrowsMessage<SecurityError>(HasSubstr("security directory '' does not exist")));
}

TEST_F(SecurityDirTest, EachMissingFileIsNamedWithWhatItShouldBe) {
  const std::vector<std::pair<const char*, std::string>> files{
      {"ca.pem", "has no ca.pem (a PEM certificate: the CA that signs the others)"},
      {"cert.pem", "has no cert.pem (a PEM certificate: this identity's)"},
      {"key.pem", "has no key.pem (a PEM private key)"},
      {"governance.p7s", "has no governance.p7s (an S/MIME-signed governance document"},
      {"permissions.p7s", "has no permissions.p7s (an S/MIME-signed permissions document"}};
  for (const auto& [name, message] : files) {
    SetUp();
    fs::remove(dir_ / name);
    EXPECT_THAT([&] { security_properties(dir_.string()); },
                ThrowsMessage<SecurityError>(
                    HasSubstr("security directory '" + dir_.string() + "' " + message)))
        << name;
  }
}

TEST_F(SecurityDirTest, AFileOfTheWrongKindIsNamed) {
  fs::copy_file(path("governance.p7s"), path("permissions.p7s"),
                fs::copy_options::overwrite_existing);
  EXPECT_THAT([&] { security_properties(dir_.string()); },
              ThrowsMessage<SecurityError>(
                  HasSubstr("'" + path("permissions.p7s") +
                            "' is not an S/MIME-signed permissions document (<permissions>)")));
  SetUp();
  fs::copy_file(path("cert.pem"), path("key.pem"), fs::copy_options::overwrite_existing);
  EXPECT_THAT([&] { security_properties(dir_.string()); },
              ThrowsMessage<SecurityError>(
                  HasSubstr("'" + path("key.pem") + "' is not a PEM private key")));
  SetUp();
  std::ofstream(path("governance.p7s"), std::ios::trunc)
      << "<dds><domain_access_rules></domain_access_rules></dds>\n";
  EXPECT_THAT([&] { security_properties(dir_.string()); },
              ThrowsMessage<SecurityError>(
                  HasSubstr("'" + path("governance.p7s") +
                            "' is not signed (sign it with openssl smime -sign -text)")));
}

TEST_F(SecurityDirTest, AnUnreadableFileIsNamed) {
  fs::remove(dir_ / "cert.pem");
  fs::create_directory(dir_ / "cert.pem");  // exists, but cannot be read as a file
  EXPECT_THAT([&] { security_properties(dir_.string()); },
              ThrowsMessage<SecurityError>(HasSubstr("cannot read '" + path("cert.pem") + "'")));
}

TEST_F(SecurityDirTest, PermissionsOfAnotherIdentityAreRefusedByFastDds) {
  fs::copy_file(fs::path(testing::security_dir("monitor")) / "permissions.p7s",
                path("permissions.p7s"), fs::copy_options::overwrite_existing);
  EXPECT_THAT(
      [&] {
        Participant(150, "graspga_test", ParticipantOptions{"", dir_.string()});
      },
      ThrowsMessage<SecurityError>(HasSubstr("Fast DDS refused the credentials in security "
                                             "directory '" +
                                             dir_.string() + "' on domain 150")));
}

TEST(SecuredParticipantTest, PermissionsDecideWhichWritersAndReadersItMayCreate) {
  const ActionTopics topics = action_topics(kDefaultActionName);
  Participant monitor(150, "graspga_test_monitor",
                      ParticipantOptions{"", testing::security_dir("monitor")});
  EXPECT_TRUE(monitor.secured());
  using graspga_interfaces::action::dds_::PlanGrasps_FeedbackMessage_PubSubType;
  using graspga_interfaces::action::dds_::PlanGrasps_SendGoal_Request_PubSubType;
  monitor.reader(monitor.topic<PlanGrasps_FeedbackMessage_PubSubType>(topics.feedback),
                 reader_qos(TopicKind::kFeedback), nullptr);
  const std::string permissions = testing::security_dir("monitor") + "/permissions.p7s";
  EXPECT_THAT(
      [&] {
        monitor.writer(monitor.topic<PlanGrasps_SendGoal_Request_PubSubType>(topics.goal),
                       writer_qos(TopicKind::kRequest));
      },
      ThrowsMessage<SecurityError>(HasSubstr(
          "cannot create a DDS writer on rt/graspga/plan_grasps/goal (default partition): the "
          "permissions in '" +
          permissions + "' do not allow this identity to publish it")));
  EXPECT_THAT(
      [&] {
        monitor.reader(monitor.topic<PlanGrasps_SendGoal_Request_PubSubType>(topics.goal),
                       reader_qos(TopicKind::kRequest), nullptr, {"", "graspga.client.*"});
      },
      ThrowsMessage<SecurityError>(
          HasSubstr("cannot create a DDS reader on rt/graspga/plan_grasps/goal (partitions '' "
                    "'graspga.client.*'): the permissions in '" +
                    permissions + "' do not allow this identity to subscribe it")));

  Participant client(150, "graspga_test_client",
                     ParticipantOptions{"", testing::security_dir("client")});
  client.writer(client.topic<PlanGrasps_SendGoal_Request_PubSubType>(topics.goal),
                writer_qos(TopicKind::kRequest));
}

TEST(SecuredParticipantTest, AnUnsecuredParticipantCreatesEverything) {
  Participant plain(150, "graspga_test_plain");
  EXPECT_FALSE(plain.secured());
  using graspga_interfaces::action::dds_::PlanGrasps_SendGoal_Request_PubSubType;
  plain.writer(plain.topic<PlanGrasps_SendGoal_Request_PubSubType>("rt/graspga/plan_grasps/goal"),
               writer_qos(TopicKind::kRequest));
}

}  // namespace
}  // namespace graspga::dds
