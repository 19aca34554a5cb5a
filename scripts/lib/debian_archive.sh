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

# Prints the one-line apt source "<type> [signed-by=KEY] URI CODENAME main" of that archive (type
# deb or deb-src), or nothing where /etc/apt has no entry for the release.
debian_archive_line() {
  local type=$1 codename=$2 entry uri key
  entry=$(debian_archive_entry "$codename" | head -n 1)
  [ -n "$entry" ] || return 0
  uri=${entry%%|*}
  key=${entry#*|}
  if [ -n "$key" ]; then
    printf '%s [signed-by=%s] %s %s main\n' "$type" "$key" "$uri" "$codename"
  else
    printf '%s %s %s main\n' "$type" "$uri" "$codename"
  fi
}
