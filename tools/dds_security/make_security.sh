#!/usr/bin/env bash
# DDS Security for a split graph: certificate authorities, one identity per host, a governance
# document and a permissions document granting each host exactly the topics it writes and reads
# in the graph (from `dfg security topics`), signed with openssl. See README.md here.
#
#   tools/dds_security/make_security.sh GRAPH OUTDIR [--dfg PATH] [--days N] [--org NAME]
#                                       [--set node.param=value]...
#
# Run it again after changing the graph: the CAs and the host identities already in OUTDIR are
# kept (so hosts keep their certificates), the governance and permissions are made anew.
set -euo pipefail

usage() {
  sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
}

graph="" out="" days=3650 org="dfg" dfg="${DFG:-}"
sets=()
while (($#)); do
  case "$1" in
    --dfg) dfg="$2"; shift 2 ;;
    --days) days="$2"; shift 2 ;;
    --org) org="$2"; shift 2 ;;
    --set) sets+=(--set "$2"); shift 2 ;;
    -h | --help) usage ;;
    -*) echo "make_security.sh: unknown option $1" >&2; usage ;;
    *)
      if [[ -z "$graph" ]]; then graph="$1"
      elif [[ -z "$out" ]]; then out="$1"
      else usage; fi
      shift ;;
  esac
done
[[ -n "$graph" && -n "$out" ]] || usage
[[ -f "$graph" ]] || { echo "make_security.sh: no graph file '$graph'" >&2; exit 1; }
[[ "$days" =~ ^[0-9]+$ && "$days" -gt 0 ]] || { echo "make_security.sh: --days takes a positive number" >&2; exit 1; }
command -v openssl >/dev/null || { echo "make_security.sh: openssl not found (apt-get install openssl)" >&2; exit 1; }
if [[ -z "$dfg" ]]; then
  here="$(cd "$(dirname "$0")/../.." && pwd)"
  for c in "$here"/build/bin/dfg "$here"/build-*/bin/dfg; do
    [[ -x "$c" ]] && { dfg="$c"; break; }
  done
  [[ -n "$dfg" ]] || dfg="$(command -v dfg || true)"
fi
[[ -n "$dfg" && -x "$dfg" ]] || { echo "make_security.sh: no dfg binary found (use --dfg PATH or DFG=...)" >&2; exit 1; }

mkdir -p "$out/ca" "$out/src"
chmod 700 "$out/ca"

# What each host writes and reads over DDS (validated graph, as `dfg run --host` will see it).
"$dfg" security topics "$graph" "${sets[@]}" >"$out/src/topics.txt"
name="$(awk '$1 == "graph" {print $2}' "$out/src/topics.txt")"
mapfile -t hosts < <(awk '$1 == "host" {print $2}' "$out/src/topics.txt")
((${#hosts[@]})) || { echo "make_security.sh: $graph declares no hosts" >&2; exit 1; }

# EC P-256 keys: supported by Cyclone's builtin PKI-DH plugin, and a cheaper handshake than RSA.
newkey=(-newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes)

make_ca() {  # file stem, common name
  if [[ ! -f "$out/$1.pem" ]]; then
    openssl req -x509 "${newkey[@]}" -keyout "$out/ca/$1_key.pem" -out "$out/$1.pem" \
      -days "$days" -subj "/O=$org/CN=$2" -addext "basicConstraints=critical,CA:TRUE" \
      -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature" 2>/dev/null
    chmod 600 "$out/ca/$1_key.pem"
    echo "made $out/$1.pem (its key: $out/ca/$1_key.pem)"
  fi
}
make_ca identity_ca "$name identity CA"
make_ca permissions_ca "$name permissions CA"

cat >"$out/src/identity.ext" <<EXT
basicConstraints=critical,CA:FALSE
keyUsage=critical,digitalSignature,keyAgreement
EXT
for h in "${hosts[@]}"; do
  mkdir -p "$out/$h"
  if [[ ! -f "$out/$h/identity.pem" ]]; then
    openssl req -new "${newkey[@]}" -keyout "$out/$h/identity_key.pem" -out "$out/src/$h.csr" \
      -subj "/O=$org/CN=$name.$h" 2>/dev/null
    chmod 600 "$out/$h/identity_key.pem"
    openssl x509 -req -in "$out/src/$h.csr" -CA "$out/identity_ca.pem" \
      -CAkey "$out/ca/identity_ca_key.pem" -CAcreateserial -CAserial "$out/ca/identity_ca.srl" \
      -days "$days" -extfile "$out/src/identity.ext" -out "$out/$h/identity.pem" 2>/dev/null
    echo "made $out/$h/identity.pem ($(openssl x509 -in "$out/$h/identity.pem" -noout -subject -nameopt RFC2253))"
  fi
  openssl verify -CAfile "$out/identity_ca.pem" "$out/$h/identity.pem" >/dev/null
done

xml_escape() { sed -e 's/&/\&amp;/g' -e 's/</\&lt;/g' -e 's/>/\&gt;/g'; }
domains_xml() {  # the graph's domain ids as <id> elements
  awk '$1 == "host" {print $4}' "$out/src/topics.txt" | sort -un | sed 's|.*|      <id>&</id>|'
}

# Governance: every topic on the graph's domains is access controlled (read and write), its
# payload and submessages encrypted; discovery and liveliness encrypted; no unauthenticated
# participant is let in.
cat >"$out/src/governance.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
$(domains_xml)
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
XML

# Permissions: a grant per host's certificate subject, allowing exactly its topics in its
# partitions on its domain; everything else is denied.
not_before="$(date -u -d '-1 hour' +%Y-%m-%dT%H:%M:%S)"
not_after="$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)"
criteria() {  # kind (publish|subscribe), host, partitions ("-" or a,b)
  local topics
  topics="$(awk -v k="$1" -v h="$2" '$1 == k && $2 == h {print $3}' "$out/src/topics.txt")"
  [[ -n "$topics" ]] || return 0
  echo "        <$1>"
  echo "          <topics>"
  sed 's|.*|            <topic>&</topic>|' <<<"$topics"
  echo "          </topics>"
  if [[ "$3" != "-" ]]; then
    echo "          <partitions>"
    tr ',' '\n' <<<"$3" | xml_escape | sed 's|.*|            <partition>&</partition>|'
    echo "          </partitions>"
  fi
  echo "        </$1>"
}
{
  cat <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
XML
  for h in "${hosts[@]}"; do
    read -r _ _ _ domain _ parts < <(awk -v h="$h" '$1 == "host" && $2 == h' "$out/src/topics.txt")
    subject="$(openssl x509 -in "$out/$h/identity.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')"
    cat <<XML
    <grant name="$(xml_escape <<<"$name.$h")">
      <subject_name>$(xml_escape <<<"$subject")</subject_name>
      <validity>
        <not_before>$not_before</not_before>
        <not_after>$not_after</not_after>
      </validity>
      <allow_rule>
        <domains>
          <id>$domain</id>
        </domains>
$(criteria publish "$h" "$parts")
$(criteria subscribe "$h" "$parts")
      </allow_rule>
      <default>DENY</default>
    </grant>
XML
  done
  echo "  </permissions>"
  echo "</dds>"
} >"$out/src/permissions.xml"

for doc in governance permissions; do
  openssl smime -sign -in "$out/src/$doc.xml" -text -out "$out/$doc.p7s" \
    -signer "$out/permissions_ca.pem" -inkey "$out/ca/permissions_ca_key.pem"
  openssl smime -verify -in "$out/$doc.p7s" -CAfile "$out/permissions_ca.pem" >/dev/null 2>&1 ||
    { echo "make_security.sh: $out/$doc.p7s does not verify" >&2; exit 1; }
done
echo "made $out/governance.p7s and $out/permissions.p7s for graph '$name' (hosts: ${hosts[*]})"

# The settings for the graph file, with paths relative to its folder.
gdir="$(cd "$(dirname "$graph")" && pwd)"
rel() { realpath --relative-to="$gdir" "$1"; }
echo
echo "Add to each host in $graph (the paths are relative to the graph file):"
echo "hosts:"
for h in "${hosts[@]}"; do
  cat <<YAML
  $h:
    security:
      identity_ca: $(rel "$out/identity_ca.pem")
      identity_certificate: $(rel "$out/$h/identity.pem")
      private_key: $(rel "$out/$h/identity_key.pem")
      permissions_ca: $(rel "$out/permissions_ca.pem")
      governance: $(rel "$out/governance.p7s")
      permissions: $(rel "$out/permissions.p7s")
YAML
done
echo
echo "Copy to a host only its own folder ($out/<host>/) and the four shared files;"
echo "$out/ca/ holds the CA keys: keep it off the drone and the ground station."
