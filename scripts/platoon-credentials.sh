#!/usr/bin/env bash
# Makes a platoon's DDS Security credentials with openssl (docs/platoon-network.md):
#   identity_ca.pem        the identity CA: every member's certificate is its (keep its .key offline)
#   permissions_ca.pem     the permissions CA: it signs the governance and every member's permissions
#   governance.p7s         join access control; discovery, liveliness and data protected (ENCRYPT
#                          by default, or SIGN, or NONE: --protection)
#   <name>.pem, <name>.key each member's identity: an ECDSA P-256 key and its certificate, subject
#                          CN=<name>,O=Cyclops,C=NL (center, LV, FV1, ...)
#   <name>.permissions.p7s what the member may do: the centre writes the platoon's commands and
#                          reads the trucks; a truck writes the trucks' states and events (its
#                          own, which its signature proves) and reads everything
# The .xml beside each .p7s is what was signed. Keys are written 0600; give each machine the two
# CA certificates, the governance, every member's certificate, and its own key and permissions.
#   usage: platoon-credentials.sh OUT_DIR [--followers N (2)] [--days D (365)]
#          [--domains LOW-HIGH (0-230)] [--protection ENCRYPT|SIGN|NONE] [--member NAME]...
#          [--any-topic] [--dds-xml]
#   --member adds a member (a test's stranger, a spare truck) beyond center, LV and FV1..FVN.
#   --any-topic grants every member every topic (a benchmark's ddsperf, not a platoon).
#   --dds-xml also writes <name>.xml: a Cyclone configuration fragment that secures a program
#   that takes no credentials of its own (ddsperf), given as CYCLONEDDS_URI.
set -euo pipefail

usage() { sed -n '2,18p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
out=${1:-}
[ -n "$out" ] && [ "${out#-}" = "$out" ] || usage
shift
followers=2
days=365
domains=0-230
protection=ENCRYPT
extra=()
any_topic=0
dds_xml=0
while [ $# -gt 0 ]; do
  case $1 in
    --followers) followers=$2; shift 2 ;;
    --days) days=$2; shift 2 ;;
    --domains) domains=$2; shift 2 ;;
    --protection) protection=$2; shift 2 ;;
    --member) extra+=("$2"); shift 2 ;;
    --any-topic) any_topic=1; shift ;;
    --dds-xml) dds_xml=1; shift ;;
    *) usage ;;
  esac
done
case $protection in ENCRYPT|SIGN|NONE) ;; *) echo "platoon-credentials: --protection $protection: ENCRYPT, SIGN or NONE" >&2; exit 2 ;; esac
domain_low=${domains%-*}
domain_high=${domains#*-}

mkdir -p "$out"
umask 077
subject() { printf 'CN=%s,O=Cyclops,C=NL' "$1"; }  # no space after a comma: the plugin refuses it

ca() {  # ca <stem> <name>
  openssl ecparam -name prime256v1 -genkey -noout -out "$out/$1.key"
  openssl req -new -x509 -key "$out/$1.key" -subj "/C=NL/O=Cyclops/CN=$2" -days "$days" \
    -sha256 -out "$out/$1.pem"
}
identity() {  # identity <name>
  openssl ecparam -name prime256v1 -genkey -noout -out "$out/$1.key"
  openssl req -new -key "$out/$1.key" -subj "/C=NL/O=Cyclops/CN=$1" -out "$out/$1.csr"
  openssl x509 -req -in "$out/$1.csr" -CA "$out/identity_ca.pem" -CAkey "$out/identity_ca.key" \
    -CAcreateserial -days "$days" -sha256 -out "$out/$1.pem" 2>/dev/null
  rm -f "$out/$1.csr"
}
sign() {  # sign <xml> : <xml without .xml>.p7s, signed by the permissions CA
  openssl smime -sign -in "$out/$1.xml" -text -out "$out/$1.p7s" \
    -signer "$out/permissions_ca.pem" -inkey "$out/permissions_ca.key"
}
validity() {
  printf '<validity><not_before>%s</not_before><not_after>%s</not_after></validity>' \
    "$(date -u +%Y-%m-%dT%H:%M:%S)" "$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)"
}
topics() {  # topics <topic>...
  printf '<topics>'
  for t in "$@"; do printf '<topic>%s</topic>' "$t"; done
  printf '</topics>'
}
permissions() {  # permissions <name> <publish topics> <subscribe topics>
  cat >"$out/$1.permissions.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$1">
      <subject_name>$(subject "$1")</subject_name>
      $(validity)
      <allow_rule>
        <domains><id_range><min>$domain_low</min><max>$domain_high</max></id_range></domains>
        <publish>$2</publish>
        <subscribe>$3</subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  sign "$1.permissions"
}

ca identity_ca "Cyclops platoon identity CA"
ca permissions_ca "Cyclops platoon permissions CA"
cat >"$out/governance.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>$domain_low</min><max>$domain_high</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>$protection</discovery_protection_kind>
      <liveliness_protection_kind>$protection</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>$protection</metadata_protection_kind>
          <data_protection_kind>$protection</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
sign governance

state=rt/cyclops/truck_state
command=rt/cyclops/platoon_command
event=rt/cyclops/platoon_event
# For the centre's viewers only: where the trucks are (the simulator, a motion-capture system)
# and their cameras' lane pictures. A truck writes them and never reads them.
pose=rt/cyclops/truck_pose
preview=rt/cyclops/camera_preview
members=(center LV)
for i in $(seq 1 "$followers"); do members+=("FV$i"); done
members+=("${extra[@]}")
plugins=$(dirname "$(dpkg -L libddsc0debian 2>/dev/null | grep 'libdds_security_auth.so$' | head -n 1)")
cyclone_xml() {  # cyclone_xml <name>: the <Security> section for member <name>
  local d
  d=$(cd "$out" && pwd)
  cat >"$out/$1.xml" <<XML
<CycloneDDS xmlns="https://cdds.io/config"><Domain Id="any"><Security>
  <Authentication>
    <Library path="$plugins/libdds_security_auth.so" initFunction="init_authentication" finalizeFunction="finalize_authentication"/>
    <IdentityCA>file:$d/identity_ca.pem</IdentityCA>
    <IdentityCertificate>file:$d/$1.pem</IdentityCertificate>
    <PrivateKey>file:$d/$1.key</PrivateKey>
  </Authentication>
  <AccessControl>
    <Library path="$plugins/libdds_security_ac.so" initFunction="init_access_control" finalizeFunction="finalize_access_control"/>
    <PermissionsCA>file:$d/permissions_ca.pem</PermissionsCA>
    <Governance>file:$d/governance.p7s</Governance>
    <Permissions>file:$d/$1.permissions.p7s</Permissions>
  </AccessControl>
  <Cryptographic>
    <Library path="$plugins/libdds_security_crypto.so" initFunction="init_crypto" finalizeFunction="finalize_crypto"/>
  </Cryptographic>
</Security></Domain></CycloneDDS>
XML
}
for m in "${members[@]}"; do
  identity "$m"
  [ "$dds_xml" = 1 ] && cyclone_xml "$m"
  if [ "$any_topic" = 1 ]; then
    anything="$(topics '*')<partitions><partition>*</partition></partitions>"
    permissions "$m" "$anything" "$anything"
  elif [ "$m" = center ]; then
    permissions "$m" "$(topics "$command")" \
      "$(topics "$state" "$event" "$command" "$pose" "$preview")"
  else
    permissions "$m" "$(topics "$state" "$event" "$pose" "$preview")" \
      "$(topics "$state" "$event" "$command")"
  fi
done
rm -f "$out/identity_ca.srl"
chmod 0644 "$out"/*.pem "$out"/*.p7s "$out"/*.xml
echo "platoon-credentials: ${members[*]} in $out (keep identity_ca.key and permissions_ca.key offline)"
