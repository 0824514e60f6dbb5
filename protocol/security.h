#pragma once
/// @file
/// DDS-Security for graspga (docs/security.md): a security directory holds the credentials of
/// one identity under fixed file names, and security_properties() turns it into the Fast DDS
/// properties that enable PKI-DH authentication, access control by signed governance and
/// permissions, and AES-GCM-GMAC encryption. Bad input is reported before Fast DDS sees it, with
/// the directory or file named.

#include <fastdds/rtps/attributes/PropertyPolicy.h>

#include <stdexcept>
#include <string>

namespace graspga::dds {

/// Security credentials that are missing, unreadable or refused, or an entity that the
/// identity's permissions do not allow.
class SecurityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The files of a security directory: one identity's credentials.
inline constexpr const char* kSecurityCaFile = "ca.pem";  ///< The CA that signs all below.
inline constexpr const char* kSecurityCertificateFile = "cert.pem";         ///< This identity.
inline constexpr const char* kSecurityKeyFile = "key.pem";                  ///< Its private key.
inline constexpr const char* kSecurityGovernanceFile = "governance.p7s";    ///< Signed governance.
inline constexpr const char* kSecurityPermissionsFile = "permissions.p7s";  ///< Its permissions.

/// The Fast DDS participant properties of the identity in `directory`: builtin.PKI-DH with
/// ca.pem as identity CA, cert.pem and key.pem; builtin.Access-Permissions with ca.pem as
/// permissions CA, governance.p7s and permissions.p7s; builtin.AES-GCM-GMAC.
/// @throws SecurityError naming the directory if it does not exist, or the file that is
///         missing, unreadable or not of its kind (a PEM certificate or key, an S/MIME-signed
///         governance or permissions document).
eprosima::fastrtps::rtps::PropertyPolicy security_properties(const std::string& directory);

}  // namespace graspga::dds
