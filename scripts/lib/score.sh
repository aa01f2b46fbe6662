# score_controller BUILD ROBOT CONTROLLER CONFIG OUT: one 40 s episode of the controller on every
# registered engine (evaluate --backend all), with foot anchoring off and then on, the two JSON
# arrays of evaluate's rows joined into one and written to OUT atomically. The scoring of
# scripts/campaign and scripts/ship-walkers:  source scripts/lib/score.sh
# An engine that blows up under the controller is a row of the score (failed = true, and its
# error): evaluate then fails after printing its rows, which are kept; any other failure (no
# rows) ends the script.
score_controller() {
  local off on
  off=$(evaluate_rows "$1" "$2" "$3" "$4" off)
  on=$(evaluate_rows "$1" "$2" "$3" "$4" on)
  jq -n --argjson off "$off" --argjson on "$on" '$off + $on' > "$5.tmp"
  mv "$5.tmp" "$5"
}

# evaluate_rows BUILD ROBOT CONTROLLER CONFIG on|off [BACKEND]: evaluate's JSON rows, one 40 s
# episode on BACKEND (default all: every engine).
evaluate_rows() {
  local rows status=0
  rows=$("$1/apps/evaluate" --robot "$2" --backend "${6:-all}" --anchoring "$5" --seconds 40 \
    --controller "$3" --config "$4" --json) || status=$?
  if ((status != 0)) && ! jq -e 'type == "array"' <<< "$rows" > /dev/null 2>&1; then
    return "$status"
  fi
  printf '%s\n' "$rows"
}
