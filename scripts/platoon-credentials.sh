#!/usr/bin/env bash
# Makes a platoon's credentials with openssl: a platoon CA, and for the centre and each truck
# an Ed25519 key with a certificate the CA signed (subject CN "cyclops center", "cyclops LV",
# "cyclops FV1", ...). Trucks and the centre sign what they publish with their key; receivers
# accept a truck's state only under that truck's certificate, and a command only under the
# centre's (docs/platoon-network.md). Keys are written 0600; give each machine only its own.
#   usage: platoon-credentials.sh OUT_DIR [followers (default 2)] [days (default 365)]
set -euo pipefail
out=${1:?usage: platoon-credentials.sh OUT_DIR [followers] [days]}
followers=${2:-2}
days=${3:-365}
mkdir -p "$out"
umask 077

issue() {  # issue <file stem> <common name>
  openssl genpkey -algorithm ed25519 -out "$out/$1.key"
  openssl req -new -key "$out/$1.key" -subj "/O=Cyclops platoon/CN=$2" -out "$out/$1.csr"
  openssl x509 -req -in "$out/$1.csr" -CA "$out/ca.pem" -CAkey "$out/ca.key" -CAcreateserial \
    -days "$days" -out "$out/$1.pem" 2>/dev/null
  rm -f "$out/$1.csr"
}

openssl genpkey -algorithm ed25519 -out "$out/ca.key"
openssl req -new -x509 -key "$out/ca.key" -subj "/O=Cyclops platoon/CN=cyclops platoon CA" \
  -days "$days" -out "$out/ca.pem"
issue center "cyclops center"
issue LV "cyclops LV"
for i in $(seq 1 "$followers"); do
  issue "FV$i" "cyclops FV$i"
done
rm -f "$out/ca.srl"
chmod 0644 "$out"/*.pem
echo "platoon-credentials: CA, center and LV..FV$followers in $out (keep ca.key offline)"
