# What scripts/campaign-background and scripts/recipe-background share: the long campaigns on
# programs of their own, at low priority, resumable.  source scripts/lib/background.sh

# in_background NAME ARGS...: builds the programs into build-campaign/ (apart from build/, so
# that working on the code does not change the programs under a running campaign), then starts
# scripts/NAME --build build-campaign ARGS... detached at low priority, its output appended to
# runs/NAME.log.
in_background() {
  local name=$1
  shift
  GAITLAB_BUILD_DIR=build-campaign scripts/setup -DCMAKE_BUILD_TYPE=Release > /dev/null
  mkdir -p runs
  nohup nice -n 10 "scripts/$name" --build build-campaign "$@" >> "runs/$name.log" 2>&1 &
  echo "$name-background: running as process $!; its output in runs/$name.log"
}
