#!/usr/bin/python3
"""Prints the partition pattern of the goal events and results one DDS-Security identity may
read: graspga.client.<12 hex digits>*, where the hex digits are the first 6 bytes that Fast DDS's
builtin authentication (PKI-DH) gives the GUID prefix of every participant with this
certificate: 0x80 | the first 47 bits of SHA-256 over the certificate subject's DER encoding
(docs/security.md, "Tenants"). A client's partition, graspga.client.<its GUID prefix>, then
matches the pattern of its own identity only.

    identity-partition.py CERT.pem
"""

import base64
import hashlib
import sys


def tlv(data: bytes, at: int) -> tuple[int, int, int]:
    """(tag, start of value, end of value) of the DER element at `at`."""
    tag = data[at]
    length = data[at + 1]
    start = at + 2
    if length & 0x80:
        count = length & 0x7F
        length = int.from_bytes(data[start : start + count], "big")
        start += count
    return tag, start, start + length


def subject_der(pem: str) -> bytes:
    body = "".join(line for line in pem.splitlines() if line and not line.startswith("-----"))
    der = base64.b64decode(body)
    _, cert_start, _ = tlv(der, 0)  # Certificate
    _, tbs_start, tbs_end = tlv(der, cert_start)  # TBSCertificate
    fields = []
    at = tbs_start
    while at < tbs_end:
        tag, start, end = tlv(der, at)
        fields.append((tag, at, end))
        at = end
    if fields and fields[0][0] == 0xA0:  # [0] version
        fields = fields[1:]
    # serialNumber, signature, issuer, validity, subject
    _, subject_at, subject_end = fields[4]
    return der[subject_at:subject_end]


def identity_hex(pem: str) -> str:
    md = hashlib.sha256(subject_der(pem)).digest()
    prefix = [0x80 | (md[0] >> 1)] + [((md[i] << 7) | (md[i + 1] >> 1)) & 0xFF for i in range(5)]
    return bytes(prefix).hex()


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: identity-partition.py CERT.pem")
    try:
        pem = open(sys.argv[1]).read()
        print(f"graspga.client.{identity_hex(pem)}*")
    except (OSError, ValueError, IndexError) as error:
        sys.exit(f"identity-partition.py: cannot read the certificate '{sys.argv[1]}': {error}")
