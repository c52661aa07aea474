#!/usr/bin/env bash
# make-pki.sh: the DDS Security material of an etde system (Cyclone DDS's shipped plugins:
# authentication PKI-DH, access control, AES-GCM crypto), into an output directory:
#
#   OUT/ca.pem, OUT/ca.key          the CA: signs every identity, the governance and permissions
#   OUT/<name>/cert.pem, key.pem    one identity per component and one for the surface station:
#                                   camera pose elbow tee monitor tether surface, and bench
#                                   (etde-dds-bench --security: the etde/bench/* topics only)
#   OUT/governance.xml(.p7s)        what is protected how (signed by the CA, S/MIME)
#   OUT/permissions.xml(.p7s)       who may publish / subscribe what (signed by the CA)
#   OUT/<name>/cyclonedds-security.xml
#                                   the Cyclone <Security> fragment of that identity: append it to
#                                   CYCLONEDDS_URI after the transport profile, e.g.
#                                   CYCLONEDDS_URI=file://deploy/cyclonedds-loopback.xml,file://OUT/pose/cyclonedds-security.xml
#
# Idempotent: an existing CA and existing identities are kept (so certificates already installed
# on boards stay valid); governance, permissions, their signatures and the fragments are written
# again each run (they depend on the options). --force starts over with a new CA.
#
# Usage: deploy/security/make-pki.sh [options] OUTDIR
#   --onboard KIND    protection of the on-board topics (etde/frame, etde/pose, etde/work/*,
#                     etde/estimate/*): open | sign | encrypt (default: open, see
#                     deploy/README.md "DDS Security": measured cost)
#   --tether KIND     protection of the topics for the surface (etde/report, etde/feature,
#                     etde/health, etde/preview): encrypt (default) | sign | open (measurements only)
#   --domains MIN-MAX DDS domain ids the permissions cover (default 0-230)
#   --plugins DIR     where libdds_security_{auth,ac,crypto}.so are (default: found under /usr/lib)
#   --force           discard OUTDIR's CA and identities and make new ones
#   -h, --help        this text
# Exit codes: 0 ok, 1 openssl failed, 2 usage error.
set -euo pipefail

usage() { sed -n '2,/^# Exit codes/p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }
die() { echo "make-pki.sh: $*" >&2; exit 2; }

IDENTITIES=(camera pose elbow tee monitor tether surface bench)
onboard=open
tether=encrypt
domains=0-230
plugins=
force=0
out=
while (($#)); do
  case "$1" in
    --onboard) onboard="${2:-}"; shift ;;
    --tether) tether="${2:-}"; shift ;;
    --domains) domains="${2:-}"; shift ;;
    --plugins) plugins="${2:-}"; shift ;;
    --force) force=1 ;;
    -h | --help) usage; exit 0 ;;
    -*) die "unknown option '$1' (try --help)" ;;
    *) [[ -z "$out" ]] || die "one output directory only (got '$out' and '$1')"; out="$1" ;;
  esac
  shift
done
[[ -n "$out" ]] || die "name the output directory, e.g. make-pki.sh /etc/etde/pki (try --help)"

protection() {  # open|sign|encrypt -> the governance's protection kind
  case "$1" in
    open) echo NONE ;;
    sign) echo SIGN ;;
    encrypt) echo ENCRYPT ;;
    *) die "protection '$1': use open, sign or encrypt" ;;
  esac
}
onboard_kind="$(protection "$onboard")"
tether_kind="$(protection "$tether")"
if [[ "$tether" == open ]]; then
  echo "make-pki.sh: warning: --tether open leaves reports, health and preview readable on the tether (authenticated only): for measurements (etde-dds-bench --security), never for a deployment" >&2
fi
[[ "$domains" =~ ^([0-9]+)-([0-9]+)$ ]] || die "--domains '$domains': use MIN-MAX, e.g. 0-230"
dmin="${BASH_REMATCH[1]}"
dmax="${BASH_REMATCH[2]}"
((dmin <= dmax && dmax <= 232)) || die "--domains '$domains': need MIN <= MAX <= 232"

if [[ -z "$plugins" ]]; then
  auth="$(find /usr/lib /usr/local/lib -name 'libdds_security_auth.so' 2>/dev/null | head -n 1 || true)"
  [[ -n "$auth" ]] || die "no libdds_security_auth.so under /usr/lib: install Cyclone DDS's plugins (Debian: libddsc0debian) or give --plugins DIR"
  plugins="$(dirname "$auth")"
fi
for p in auth ac crypto; do
  [[ -f "$plugins/libdds_security_$p.so" ]] || die "--plugins $plugins: no libdds_security_$p.so there"
done
command -v openssl >/dev/null || { echo "make-pki.sh: openssl not found (Debian: openssl)" >&2; exit 1; }

mkdir -p "$out"
out="$(cd "$out" && pwd)"
if ((force)); then
  rm -f "$out/ca.pem" "$out/ca.key" "$out/ca.srl" "$out"/governance.* "$out"/permissions.*
  for n in "${IDENTITIES[@]}"; do rm -rf "${out:?}/$n"; done
fi

ossl() { openssl "$@" 2>>"$out/openssl.log" || { echo "make-pki.sh: openssl $1 failed, see $out/openssl.log" >&2; exit 1; }; }

# Subject of each certificate; permissions grant by exactly this name.
subject() { echo "/C=NO/O=etde/CN=$1"; }
subject_dn() { echo "CN=$1,O=etde,C=NO"; }

# The CA (ECDSA P-256: Cyclone's PKI-DH takes RSA-2048 or EC prime256v1).
if [[ ! -f "$out/ca.pem" || ! -f "$out/ca.key" ]]; then
  ossl ecparam -name prime256v1 -genkey -noout -out "$out/ca.key"
  ossl req -x509 -new -key "$out/ca.key" -sha256 -days 3650 -subj "/C=NO/O=etde/CN=etde CA" \
    -out "$out/ca.pem"
  chmod 600 "$out/ca.key"
  echo "make-pki.sh: new CA $out/ca.pem" >&2
fi

for n in "${IDENTITIES[@]}"; do
  d="$out/$n"
  mkdir -p "$d"
  if [[ ! -f "$d/cert.pem" || ! -f "$d/key.pem" ]] ||
     ! openssl verify -CAfile "$out/ca.pem" "$d/cert.pem" >/dev/null 2>&1; then
    ossl ecparam -name prime256v1 -genkey -noout -out "$d/key.pem"
    chmod 600 "$d/key.pem"
    ossl req -new -key "$d/key.pem" -subj "$(subject "$n")" -out "$d/cert.csr"
    ossl x509 -req -in "$d/cert.csr" -CA "$out/ca.pem" -CAkey "$out/ca.key" -CAcreateserial \
      -sha256 -days 3650 -out "$d/cert.pem"
    rm -f "$d/cert.csr"
    echo "make-pki.sh: new identity $n ($(subject_dn "$n"))" >&2
  fi
done

# Governance: every participant authenticated (no unauthenticated peer joins), discovery and
# liveliness protected; the tether's topics signed or encrypted, the on-board ones as chosen.
topic_rule() {  # EXPRESSION KIND
  cat <<XML
        <topic_rule>
          <topic_expression>$1</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>false</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>$2</metadata_protection_kind>
          <data_protection_kind>$2</data_protection_kind>
        </topic_rule>
XML
}
{
  cat <<XML
<?xml version="1.0" encoding="UTF-8"?>
<!-- etde governance (made by deploy/security/make-pki.sh --onboard $onboard --tether $tether):
     tether topics $tether_kind, on-board topics $onboard_kind. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>$dmin</min><max>$dmax</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
XML
  for t in etde/report etde/feature etde/health etde/preview; do topic_rule "$t" "$tether_kind"; done
  for t in etde/frame etde/frame/shm etde/pose 'etde/work/*' 'etde/estimate/*'; do topic_rule "$t" "$onboard_kind"; done
  # Anything else (e.g. a benchmark's own topics) as the on-board traffic.
  topic_rule '*' "$onboard_kind"
  cat <<XML
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
XML
} >"$out/governance.xml"

# Permissions: what each identity may publish and subscribe; everything else is denied.
not_before="$(date -u -d '-1 day' +%Y-%m-%dT%H:%M:%S)"
not_after="$(date -u -d '+10 years' +%Y-%m-%dT%H:%M:%S)"
topics_xml() {  # TOPIC...
  local t
  echo "            <topics>"
  for t in "$@"; do echo "              <topic>$t</topic>"; done
  echo "            </topics>"
}
grant() {  # NAME "PUBLISH TOPICS" "SUBSCRIBE TOPICS"
  local -a pub sub
  read -r -a pub <<<"$2"
  read -r -a sub <<<"$3"
  cat <<XML
    <grant name="etde_$1">
      <subject_name>$(subject_dn "$1")</subject_name>
      <validity><not_before>$not_before</not_before><not_after>$not_after</not_after></validity>
      <allow_rule>
        <domains><id_range><min>$dmin</min><max>$dmax</max></id_range></domains>
XML
  if ((${#pub[@]})); then
    echo "        <publish>"
    topics_xml "${pub[@]}"
    echo "        </publish>"
  fi
  if ((${#sub[@]})); then
    echo "        <subscribe>"
    topics_xml "${sub[@]}"
    echo "        </subscribe>"
  fi
  cat <<XML
      </allow_rule>
      <default>DENY</default>
    </grant>
XML
}
{
  cat <<XML
<?xml version="1.0" encoding="UTF-8"?>
<!-- etde permissions (made by deploy/security/make-pki.sh): one grant per identity, default DENY.
     The surface side (monitor, surface) may only subscribe. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
XML
  grant camera "etde/frame etde/frame/shm etde/health" ""
  grant pose "etde/pose etde/work/elbow etde/work/tee etde/report etde/feature etde/preview etde/health" \
    "etde/frame etde/frame/shm etde/estimate/elbow etde/estimate/tee"
  grant elbow "etde/estimate/elbow etde/health" "etde/work/elbow"
  grant tee "etde/estimate/tee etde/health" "etde/work/tee"
  grant monitor "" "etde/report etde/feature etde/health etde/preview"
  grant surface "" "etde/report etde/feature etde/health etde/preview"
  # The tether relay forwards what the surface may see, and nothing else.
  grant tether "etde/report etde/feature etde/health etde/preview" "etde/report etde/feature etde/health etde/preview"
  # etde-dds-bench --security: its own ping/pong topics, nothing of the system's.
  grant bench "etde/bench/*" "etde/bench/*"
  cat <<XML
  </permissions>
</dds>
XML
} >"$out/permissions.xml"

for f in governance permissions; do
  ossl smime -sign -in "$out/$f.xml" -text -out "$out/$f.p7s" -signer "$out/ca.pem" \
    -inkey "$out/ca.key"
done

for n in "${IDENTITIES[@]}"; do
  cat >"$out/$n/cyclonedds-security.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<!-- DDS Security of identity "$n" (deploy/security/make-pki.sh). Append to CYCLONEDDS_URI after
     the transport profile. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <Security>
      <Authentication>
        <Library path="$plugins/libdds_security_auth.so" initFunction="init_authentication" finalizeFunction="finalize_authentication"/>
        <IdentityCA>file:$out/ca.pem</IdentityCA>
        <IdentityCertificate>file:$out/$n/cert.pem</IdentityCertificate>
        <PrivateKey>file:$out/$n/key.pem</PrivateKey>
      </Authentication>
      <AccessControl>
        <Library path="$plugins/libdds_security_ac.so" initFunction="init_access_control" finalizeFunction="finalize_access_control"/>
        <PermissionsCA>file:$out/ca.pem</PermissionsCA>
        <Governance>file:$out/governance.p7s</Governance>
        <Permissions>file:$out/permissions.p7s</Permissions>
      </AccessControl>
      <Cryptographic>
        <Library path="$plugins/libdds_security_crypto.so" initFunction="init_crypto" finalizeFunction="finalize_crypto"/>
      </Cryptographic>
    </Security>
  </Domain>
</CycloneDDS>
XML
done
echo "make-pki.sh: $out (on-board $onboard, tether $tether, domains $dmin-$dmax)" >&2
