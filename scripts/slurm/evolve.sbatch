#!/bin/bash
# One evolution over a cluster's cores: `mpirun evolve` with one rank per core
# (evolution/README.md, "Many processes and machines: MPI"). Submit it as often as the run
# needs: the first job starts the run (--resume with no checkpoint yet starts it), each later one
# continues from the last whole generation, e.g. three jobs of 12 hours in a row:
#   jid=$(sbatch --parsable scripts/slurm/evolve.sbatch)
#   jid=$(sbatch --parsable --dependency=afterany:$jid scripts/slurm/evolve.sbatch)
#   sbatch --dependency=afterany:$jid scripts/slurm/evolve.sbatch
# GAITLAB (the checkout, built with scripts/setup on the cluster's Open MPI), RUN (the run
# folder) and CONFIG may be set in the environment (sbatch --export=ALL,RUN=...).
#SBATCH --job-name=gaitlab-evolve
#SBATCH --nodes=2
#SBATCH --ntasks-per-node=32    # one rank per core: evolve --threads 1
#SBATCH --cpus-per-task=1
#SBATCH --time=12:00:00
#SBATCH --signal=B:USR1@600     # 10 minutes before the limit: stop after the generation
#SBATCH --output=%x-%j.out
set -euo pipefail

GAITLAB=${GAITLAB:-$HOME/gaitlab}
RUN=${RUN:-$GAITLAB/runs/paper-seed1}
CONFIG=${CONFIG:-$GAITLAB/evolution/configs/paper.toml}

# Rank 0 (on the job's first node) alone reads the inputs and writes $RUN; the other ranks get
# the robot and the config from it and touch no file, so $RUN needs to be on rank 0's node only
# (a shared file system lets any later job resume it). The ranks must have the same build.
# mpirun takes the nodes and the number of ranks from Slurm; -q leaves out its banners.
# --rank-timeout: longer than the slowest generation could take with a rank missing.
mpirun -q --bind-to core "$GAITLAB/build/apps/evolve" \
  --robot "$GAITLAB/robots/models/humanoid.toml" --backend box2d --config "$CONFIG" \
  --out "$RUN" --resume --threads 1 --no-report --rank-timeout 900 &
evolve=$!

# Slurm's USR1 reaches this shell only (B:); mpirun passes it on to every rank, and rank 0 then
# stops the run after the generation going on, checkpoint written (exit code 130). SIGTERM at
# the limit itself drops the generation going on (every rank ends within a control step, the
# folder keeping the generation before).
trap 'kill -USR1 "$evolve"' USR1
while true; do
  status=0
  wait "$evolve" || status=$?
  kill -0 "$evolve" 2> /dev/null || break  # a trapped signal ends the wait early: wait again
done
case $status in
  0) echo "evolve: the run is complete: $RUN" ;;
  130) echo "evolve: stopped before the time limit; submit the script again to continue" ;;
  *) echo "evolve: ended with code $status; the last whole generation is in $RUN (--resume)" ;;
esac
exit "$status"
