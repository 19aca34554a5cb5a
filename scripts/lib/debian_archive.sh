# Sourced by scripts/setup.sh and scripts/jetson_sysroot.sh: where this machine's Debian archive is,
# read from its own apt sources, so that the repository names no host.

# Prints "URI|keyring" of the machine's main Debian archive (the entry serving the release's own
# suite), from deb822 .sources files or one-line sources.list entries.
debian_archive_entry() {
  local codename=$1 f
  for f in /etc/apt/sources.list.d/*.sources; do
    [ -f "$f" ] || continue
    awk -v want="$codename" '
      function flush() {
        if (types ~ /(^| )deb( |$)/ && (" " suites " ") ~ (" " want " ") && uri != "") {
          print uri "|" key; found = 1; exit
        }
        types = ""; suites = ""; uri = ""; key = ""
      }
      /^[[:space:]]*$/ { flush(); next }
      /^Types:/      { sub(/^Types:[[:space:]]*/, ""); types = $0 }
      /^URIs:/       { uri = $2 }
      /^Suites:/     { sub(/^Suites:[[:space:]]*/, ""); suites = $0 }
      /^Signed-By:/  { key = $2 }
      END { if (!found) flush() }
    ' "$f" | head -n 1
  done
  for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
    [ -f "$f" ] || continue
    awk -v want="$codename" '
      $1 == "deb" {
        i = 2; key = ""
        if ($2 ~ /^\[/) { while ($i !~ /\]$/) { if ($i ~ /signed-by=/) { key = $i }; i++ }
                         if ($i ~ /signed-by=/) { key = $i }; i++ }
        sub(/.*signed-by=/, "", key); sub(/\]$/, "", key)
        if ($(i + 1) == want) { print $i "|" key; exit }
      }' "$f"
  done
}
