#include "protocol/security.h"

#include <filesystem>
#include <fstream>
#include <sstream>

namespace graspga::dds {

namespace {

namespace fs = std::filesystem;

/// One file of the directory: its content, checked to hold `marker` (what every file of its
/// kind holds), else an error saying what it should be.
std::string checked_file(const fs::path& directory, const char* name, const std::string& marker,
                         const std::string& kind) {
  const fs::path path = directory / name;
  if (!fs::exists(path)) {
    throw SecurityError("security directory '" + directory.string() + "' has no " + name + " (" +
                        kind + ")");
  }
  std::ifstream in(path, std::ios::binary);
  std::ostringstream content;
  if (!in || !(content << in.rdbuf())) {
    throw SecurityError("cannot read '" + path.string() + "' (" + kind + ")");
  }
  if (content.str().find(marker) == std::string::npos) {
    throw SecurityError("'" + path.string() + "' is not " + kind);
  }
  return "file://" + fs::absolute(path).lexically_normal().string();
}

}  // namespace

eprosima::fastrtps::rtps::PropertyPolicy security_properties(const std::string& directory) {
  const fs::path dir(directory);
  if (directory.empty() || !fs::is_directory(dir)) {
    throw SecurityError("security directory '" + directory + "' does not exist");
  }
  const std::string pem_certificate = "-----BEGIN CERTIFICATE-----";
  const std::string ca = checked_file(dir, kSecurityCaFile, pem_certificate,
                                      "a PEM certificate: the CA that signs the others");
  const std::string certificate = checked_file(dir, kSecurityCertificateFile, pem_certificate,
                                               "a PEM certificate: this identity's");
  const std::string key =
      checked_file(dir, kSecurityKeyFile, "PRIVATE KEY-----", "a PEM private key");
  // `openssl smime -sign -text` keeps the document readable inside the signed message, so a
  // governance file in the place of the permissions (or the reverse) is told apart here.
  const std::string governance =
      checked_file(dir, kSecurityGovernanceFile, "<domain_access_rules>",
                   "an S/MIME-signed governance document (<domain_access_rules>)");
  const std::string permissions =
      checked_file(dir, kSecurityPermissionsFile, "<permissions>",
                   "an S/MIME-signed permissions document (<permissions>)");
  for (const char* name : {kSecurityGovernanceFile, kSecurityPermissionsFile}) {
    checked_file(dir, name, "pkcs7-signature", "signed (sign it with openssl smime -sign -text)");
  }

  eprosima::fastrtps::rtps::PropertyPolicy policy;
  auto add = [&policy](const std::string& name, const std::string& value) {
    policy.properties().emplace_back(name, value);
  };
  add("dds.sec.auth.plugin", "builtin.PKI-DH");
  add("dds.sec.auth.builtin.PKI-DH.identity_ca", ca);
  add("dds.sec.auth.builtin.PKI-DH.identity_certificate", certificate);
  add("dds.sec.auth.builtin.PKI-DH.private_key", key);
  add("dds.sec.access.plugin", "builtin.Access-Permissions");
  add("dds.sec.access.builtin.Access-Permissions.permissions_ca", ca);
  add("dds.sec.access.builtin.Access-Permissions.governance", governance);
  add("dds.sec.access.builtin.Access-Permissions.permissions", permissions);
  add("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  return policy;
}

}  // namespace graspga::dds
