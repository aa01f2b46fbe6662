# score_controller BUILD ROBOT CONTROLLER CONFIG OUT: one 40 s episode of the controller on every
# registered engine (evaluate --backend all), with foot anchoring off and then on, the two JSON
# arrays of evaluate's rows joined into one and written to OUT atomically. The scoring of
# scripts/campaign and scripts/ship-walkers:  source scripts/lib/score.sh
score_controller() {
  local off on
  off=$("$1/apps/evaluate" --robot "$2" --backend all --anchoring off --seconds 40 \
    --controller "$3" --config "$4" --json)
  on=$("$1/apps/evaluate" --robot "$2" --backend all --anchoring on --seconds 40 \
    --controller "$3" --config "$4" --json)
  jq -n --argjson off "$off" --argjson on "$on" '$off + $on' > "$5.tmp"
  mv "$5.tmp" "$5"
}
