# What scripts/campaign and scripts/harden-anchors share about the programs they run:
#   source scripts/lib/evolve.sh

# require_programs SCRIPT BUILD TOOL...: exits 1 with one line unless each BUILD/TOOL (e.g.
# apps/evolve) is built.
require_programs() {
  local script=$1 build=$2 tool
  shift 2
  for tool in "$@"; do
    if [[ ! -x "$build/$tool" ]]; then
      echo "$script: $build/$tool not built (cmake --build $build --target ${tool#*/})" >&2
      exit 1
    fi
  done
}

# evolve_resumable BUILD ROBOT BACKEND CONFIG RUN SEED GENERATIONS THREADS: evolve's run RUN,
# started, or resumed from its checkpoint (a finished run only checks it and returns).
evolve_resumable() {
  local resume=()
  [[ -f "$5/checkpoint.bin" ]] && resume=(--resume)
  "$1/apps/evolve" --robot "$2" --backend "$3" --config "$4" --out "$5" --seed "$6" \
    --generations "$7" --threads "$8" "${resume[@]}"
}
