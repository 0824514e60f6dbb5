#!/usr/bin/env bash
# Makes a DDS-Security test PKI with openssl (docs/security.md):
#
#   scripts/security/make-test-pki.sh OUT_DIR [CA_CERT CA_KEY]
#
# OUT_DIR/ca/ holds a new test CA (ca.pem, ca.key) unless CA_CERT and CA_KEY name an existing
# one; OUT_DIR/server, OUT_DIR/client, OUT_DIR/client2 and OUT_DIR/monitor are security
# directories for `--security DIR`, each with ca.pem, cert.pem, key.pem, governance.p7s and
# permissions.p7s (the role's permissions, scripts/security/permissions/ROLE.xml, granted to its
# certificate; client and client2 are two identities of the client role, two tenants that
# cannot read each other's results).
# Keys are unencrypted files readable by their owner only: for tests and trials, not production.
set -euo pipefail

usage="usage: make-test-pki.sh OUT_DIR [CA_CERT CA_KEY]"
if [[ $# -ne 1 && $# -ne 3 ]]; then
  echo "make-test-pki.sh: $usage" >&2
  exit 2
fi
out="$1"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
command -v openssl > /dev/null || {
  echo "make-test-pki.sh: openssl is not installed (scripts/install-deps.sh installs it)" >&2
  exit 1
}

umask 077
mkdir -p "$out"
if [[ $# -eq 3 ]]; then
  ca_cert="$2"
  ca_key="$3"
  for f in "$ca_cert" "$ca_key"; do
    [[ -r "$f" ]] || { echo "make-test-pki.sh: cannot read '$f'" >&2; exit 1; }
  done
else
  mkdir -p "$out/ca"
  ca_cert="$out/ca/ca.pem"
  ca_key="$out/ca/ca.key"
  openssl req -x509 -nodes -days 3650 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 \
    -subj "/O=graspga test/CN=graspga test CA" -keyout "$ca_key" -out "$ca_cert" 2> /dev/null
fi

not_before="$(date -u -d '-1 day' +%Y-%m-%dT%H:%M:%S)"
not_after="$(date -u -d '+10 years' +%Y-%m-%dT%H:%M:%S)"
for identity in server client client2 monitor; do
  role=${identity%2}
  dir="$out/$identity"
  mkdir -p "$dir"
  cp "$ca_cert" "$dir/ca.pem"
  openssl req -new -nodes -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 \
    -subj "/O=graspga test/CN=$identity" -keyout "$dir/key.pem" -out "$dir/cert.csr" 2> /dev/null
  openssl x509 -req -days 3650 -in "$dir/cert.csr" -CA "$ca_cert" -CAkey "$ca_key" \
    -set_serial "0x$(openssl rand -hex 8)" -out "$dir/cert.pem" 2> /dev/null
  rm "$dir/cert.csr"
  subject="$(openssl x509 -in "$dir/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')"
  partition="$(/usr/bin/python3 "$here/identity-partition.py" "$dir/cert.pem")"
  sed -e "s|@SUBJECT@|$subject|" -e "s|@NOT_BEFORE@|$not_before|" -e "s|@NOT_AFTER@|$not_after|" \
    -e "s|@PARTITION@|$partition|" "$here/permissions/$role.xml" > "$dir/permissions.xml"
  openssl smime -sign -text -in "$dir/permissions.xml" -out "$dir/permissions.p7s" \
    -signer "$ca_cert" -inkey "$ca_key"
  openssl smime -sign -text -in "$here/governance.xml" -out "$dir/governance.p7s" \
    -signer "$ca_cert" -inkey "$ca_key"
  rm "$dir/permissions.xml"
done
echo "make-test-pki.sh: security directories $out/server, $out/client, $out/client2 and $out/monitor"
