# How a seed's folder of scripts/recipe is laid out, for the scripts that read one (scripts/recipe
# for its table, scripts/campaign to score a recipe seed as far as it got):
#   source scripts/lib/recipe.sh

# recipe_try K: the suffix of try K's folders of stages 2 and 3 (2-two-engines-tryK; none for
# the first).
recipe_try() { (($1 == 1)) || echo "-try$1"; }

# recipe_latest SEED_DIR: the furthest stage the seed has reached, as two lines: the run folder
# (its config.toml and log.csv), then the controller of it to score. In order: the slip
# stage's walker; the slip stage's best so far; then, latest try first, the best of stage 3's
# last finished anchor stage (stages.csv's last row) and stage 2's best; the best of stage 1's
# last attempt. Nothing when no stage has a best controller yet.
recipe_latest() {
  local dir=$1 stage attempt i k try
  local -a runs=(
    "$dir/4-slip/run" "$dir/4-slip/walker.controller.toml"
    "$dir/4-slip/run" "$dir/4-slip/run/best.controller.toml")
  # (any may be missing: nothing, not an error under set -e)
  k=$(find "$dir" -maxdepth 1 -name '2-two-engines-try*' 2> /dev/null |
    sed 's|.*-try||' | sort -n | tail -n 1) || true
  for ((k = ${k:-1}; k >= 1; --k)); do
    try=$(recipe_try "$k")
    stage=$(tail -n +2 "$dir/3-anchors$try/stages.csv" 2> /dev/null | tail -n 1 | cut -d, -f1) || true
    runs+=("$dir/3-anchors$try/$stage" "$dir/3-anchors$try/$stage/best.controller.toml"
      "$dir/2-two-engines$try" "$dir/2-two-engines$try/best.controller.toml")
  done
  attempt=$(find "$dir/1-robust" -path '*/attempt-*/best.controller.toml' 2> /dev/null |
    sed 's|.*/attempt-\([0-9]*\)/.*|\1|' | sort -n | tail -n 1) || true
  runs+=("$dir/1-robust/attempt-$attempt" "$dir/1-robust/attempt-$attempt/best.controller.toml")
  for ((i = 0; i < ${#runs[@]}; i += 2)); do
    if [[ -f "${runs[i + 1]}" ]]; then
      printf '%s\n' "${runs[@]:i:2}"
      return
    fi
  done
}

# recipe_generations SEED_DIR: the generations the seed's runs have evolved, every stage and
# attempt summed (each log.csv's rows).
recipe_generations() {
  find "$1" -name log.csv -exec tail -q -n +2 {} + | wc -l
}

# recipe_hours SEED_DIR: the hours the seed's runs spent evolving: the last wall_s of every
# log.csv (a run's wall time so far, every sitting summed, the checkpoint carrying it), summed;
# the checks' episodes aside.
recipe_hours() {
  find "$1" -name log.csv -exec awk -F, '
    FNR == 1 { s += last; last = 0; for (i = 1; i <= NF; ++i) if ($i == "wall_s") c = i; next }
    { last = $c } END { printf "%.1f\n", (s + last) / 3600 }' {} +
}
