# config_with BASE OUT [TABLE.KEY=VALUE | TABLE.KEY= ...]: BASE (an evolution config) with
# each KEY of [TABLE] set to VALUE (TOML, written as given) or, with nothing after '=', taken
# out (a key written on one line), written to OUT atomically. A key is set at the top of its table (the table is added at
# the end when BASE has none). What scripts/campaign's staged variants and
# scripts/harden-anchors derive their configs with:  source scripts/lib/config.sh
config_with() {
  local base=$1 out=$2
  shift 2
  awk -v edits="$(printf '%s\n' "$@")" '
    BEGIN {
      n = split(edits, lines, "\n")
      for (i = 1; i <= n; ++i) {
        if (lines[i] == "") continue
        eq = index(lines[i], "=")
        path = substr(lines[i], 1, eq - 1)
        dot = index(path, ".")
        table = substr(path, 1, dot - 1)
        key = substr(path, dot + 1)
        value[table, key] = substr(lines[i], eq + 1)
        drop[table, key] = 1
        keys[table] = keys[table] " " key
      }
    }
    function has_value(table,   list, j) {
      split(keys[table], list, " ")
      for (j in list) if (value[table, list[j]] != "") return 1
      return 0
    }
    function set_keys(table,   list, k, j) {
      split(keys[table], list, " ")
      for (j in list) {
        k = list[j]
        if (value[table, k] != "") print k " = " value[table, k] "  # set by scripts"
      }
      written[table] = 1
    }
    /^[[:space:]]*\[[^]]+\][[:space:]]*$/ {
      current = $0
      gsub(/^[[:space:]]*\[|\][[:space:]]*$/, "", current)
      print
      if (current in keys) set_keys(current)
      next
    }
    {
      line = $0
      sub(/^[[:space:]]+/, "", line)
      k = line
      sub(/[[:space:]]*=.*$/, "", k)
      if ((current, k) in drop && line ~ /=/) next
      print
    }
    END {
      for (t in keys) {
        if (!(t in written) && has_value(t)) {
          print "\n[" t "]"
          set_keys(t)
        }
      }
    }
  ' "$base" > "$out.tmp"
  mv "$out.tmp" "$out"
}
