#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The tiles commands end to end; see CMakeLists.txt beside this file for what each case shows.
# Usage: tiles_cli.sh CASE BALLMESH WORKDIR ARGS...
set -uo pipefail
case_name=$1 bm=$2 work=$3
shift 3
mkdir -p "$work"
cd "$work" || exit 1

# Builds every tile of plan $1 in a process of its own, two at a time.
build_tiles() {
  local plan=$1 n=$2 k a b
  for ((k = 0; k < n; k += 2)); do
    "$bm" tiles build "$plan" "$k" -q & a=$!
    if ((k + 1 < n)); then "$bm" tiles build "$plan" $((k + 1)) -q & b=$!; else b=; fi
    wait $a || return 1
    if [ -n "$b" ]; then wait $b || return 1; fi
  done
}

# Runs a command, printing "NAME: its output" and then "exit CODE".
try() {
  local name=$1 text code
  shift
  text=$("$@" 2>&1)
  code=$?
  echo "$name: $text"
  echo "exit $code"
}

same_or_differ() { cmp -s "$1" "$2" && echo same || echo DIFFER; }

case $case_name in
same)
  ubq=$1 actin=$2
  rm -rf u7 u64p a5 ./*.ply ./*.obj ./*.glb
  "$bm" tiles plan "$ubq" -o u7 --tiles 7 || exit 1
  build_tiles u7 7 || exit 1
  "$bm" tiles join u7 u7.ply --validate > u7.txt || exit 1
  "$bm" tiles join u7 u7.obj -q && "$bm" tiles join u7 u7.glb --single-mesh -q || exit 1
  # Without --validate, .ply and .obj stream from the tiles to the file (join_tiles_streaming).
  "$bm" tiles join u7 u7s.ply -q && "$bm" tiles join u7 u7a.ply --ascii -q || exit 1
  "$bm" convert "$ubq" c.ply -q && "$bm" convert "$ubq" c.obj -q && "$bm" convert "$ubq" c.glb -q || exit 1
  "$bm" convert "$ubq" ca7.ply --ascii -q || exit 1
  echo "ubiquitin 7 tiles: ply $(same_or_differ u7.ply c.ply), obj $(same_or_differ u7.obj c.obj)," \
       "glb $(same_or_differ u7.glb c.glb), $(grep -o 'validation: passed' u7.txt)," \
       "streamed ply $(same_or_differ u7s.ply c.ply), ascii $(same_or_differ u7a.ply ca7.ply)"
  # Without --single-mesh: a node per tile, whose seams weld into the union's closed mesh.
  "$bm" tiles join u7 u7n.glb -q || exit 1
  nodes=$(grep -ao '"name":"tile [0-9]*"' u7n.glb | sort -u | wc -l)
  "$bm" validate "$ubq" u7n.glb > u7n.txt
  echo "node per tile: $nodes tile nodes, validate exit $?, $(grep -o 'closed manifold' u7n.txt)," \
       "$(grep -o 'result: *passed' u7n.txt | tr -s ' ')"
  "$bm" tiles plan "$ubq" -o u64p --tiles 64 --paper -q || exit 1
  build_tiles u64p 64 || exit 1
  reruns=$("$bm" tiles join u64p u64p.ply --json | sed -n 's/.*"reruns": \([0-9]*\).*/\1/p')
  "$bm" convert "$ubq" cp.ply --paper -q || exit 1
  echo "ubiquitin paper 64 tiles: ply $(same_or_differ u64p.ply cp.ply), reruns $reruns"
  "$bm" tiles plan "$actin" -o a5 --tile-balls 2400 -q || exit 1
  build_tiles a5 5 || exit 1
  "$bm" tiles join a5 a5.ply --validate > a5.txt || exit 1
  "$bm" convert "$actin" ca.ply -q || exit 1
  echo "actin 5 tiles: ply $(same_or_differ a5.ply ca.ply), $(grep -o 'validation: passed' a5.txt)"
  ;;
stream)
  # The .xyzr input streamed from the file (importers::XyzrStream), the same balls as CSV read
  # whole and streamed from memory, and the CSV planned in memory (plan_tiles, as balls that
  # fit in --memory are): the same bytes, with a working memory small enough to take the
  # split's selection through several passes.
  ubq=$1
  rm -rf sx sc sm bad bad.xyzr ubq.csv
  { echo "x,y,z,r"; grep -v '^#' "$ubq" | awk 'NF >= 4 {print $1 "," $2 "," $3 "," $4}'; } > ubq.csv
  "$bm" tiles plan "$ubq" -o sx --tiles 7 --memory 1 --stream -q || exit 1
  "$bm" tiles plan ubq.csv -o sc --tiles 7 --memory 1 --stream -q || exit 1
  "$bm" tiles plan ubq.csv -o sm --tiles 7 -q || exit 1
  echo "streamed plan: tiles.bin $(same_or_differ sx/tiles.bin sm/tiles.bin), input.bin $(same_or_differ sx/input.bin sm/input.bin), files $(ls -A sx | tr '\n' ' ')"
  echo "from memory: tiles.bin $(same_or_differ sc/tiles.bin sm/tiles.bin), input.bin $(same_or_differ sc/input.bin sm/input.bin)"
  { head -n 40 "$ubq"; echo "1.0 2.0 3.0 r"; tail -n +41 "$ubq"; } > bad.xyzr
  try "bad line" "$bm" tiles plan bad.xyzr -o bad --tiles 2 --stream
  echo "bad plan left: $(ls -A bad 2>/dev/null | wc -l) files"
  try "too many streamed" "$bm" tiles plan "$ubq" -o b9s --tiles 5000 --stream
  ;;
tileset)
  ubq=$1 node=$2 npm=$3 client=$4 validator=$5
  rm -rf t7 ts
  "$bm" tiles plan "$ubq" -o t7 --tiles 7 -q && build_tiles t7 7 || exit 1
  "$bm" tiles join t7 ts/tileset.json || exit 1
  triangles=$("$bm" tiles join t7 t7.ply --json | sed -n 's/.*"triangles": \([0-9]*\).*/\1/p')
  "$node" "$client" "$npm/node_modules" ts "$triangles" || exit 1
  ok=0 all=0
  for f in ts/tiles/*.glb; do
    all=$((all + 1))
    $node "$validator" "$npm" "$f" | grep -q "errors 0 warnings 0" && ok=$((ok + 1))
  done
  echo "validator: $ok of $all tiles errors 0"
  [ "$ok" = "$all" ]
  ;;
slurm)
  ubq=$1
  rm -rf s7 s7.ply
  "$bm" tiles plan "$ubq" -o s7 --tiles 7 -q || exit 1
  "$bm" tiles slurm s7 --mesh "$work/s7.ply" --cpus 1 || exit 1
  echo "$(grep -o 'array=[0-9-]*' s7/slurm/tiles.sbatch), mem $(sed -n 's/#SBATCH --mem=//p' s7/slurm/tiles.sbatch)"
  bash -n s7/slurm/tiles.sbatch && bash -n s7/slurm/join.sbatch && bash -n s7/slurm/submit.sh && echo "syntax ok"
  # Without sbatch, each array task as Slurm would start it: its task id in the environment.
  for k in 0 1 2 3 4 5 6; do
    SLURM_ARRAY_TASK_ID=$k SLURM_CPUS_PER_TASK=1 bash s7/slurm/tiles.sbatch > /dev/null || exit 1
  done
  if bash s7/slurm/tiles.sbatch > /dev/null 2>&1; then echo "tiles.sbatch ran without a task id"; exit 1; fi
  SLURM_CPUS_PER_TASK=1 bash s7/slurm/join.sbatch > /dev/null || exit 1
  "$bm" convert "$ubq" c.ply -q || exit 1
  echo "slurm join: ply $(same_or_differ s7.ply c.ply)"
  ;;
slurm-cluster)
  # Inside slurm_cluster.sh: the scripts submitted to a real slurmctld and slurmd.
  ubq=$1
  rm -rf q7 q7.ply
  "$bm" tiles plan "$ubq" -o q7 --tiles 7 -q || exit 1
  "$bm" tiles slurm q7 --mesh "$work/q7.ply" --cpus 1 --time 00:10:00 -q || exit 1
  bash q7/slurm/submit.sh || exit 1
  for _ in $(seq 1 600); do
    [ -z "$(squeue -h -o %i)" ] && break
    sleep 0.2
  done
  [ -z "$(squeue -h -o %i)" ] || { echo "jobs still queued"; squeue; exit 1; }
  ok=0
  for k in 0 1 2 3 4 5 6; do grep -q '"tile": '$k q7/slurm/tile-$k.log && ok=$((ok + 1)); done
  echo "slurm tasks: $ok of 7 tile logs"
  grep -o '"tiles": 7, "reruns": [0-9]*' q7/slurm/join.log || { cat q7/slurm/join.log; exit 1; }
  "$bm" convert "$ubq" c.ply -q || exit 1
  echo "slurm cluster join: ply $(same_or_differ q7.ply c.ply)"
  ;;
bad)
  ubq=$1
  rm -rf b7 b3 nothing b7.ply
  "$bm" tiles plan "$ubq" -o b7 --tiles 7 -q && "$bm" tiles plan "$ubq" -o b3 --tiles 3 -q || exit 1
  for k in 0 1 3 4 6; do "$bm" tiles build b7 $k -q || exit 1; done
  try "missing" "$bm" tiles join b7 b7.ply
  [ -e b7.ply ] || echo "no output"
  try "range" "$bm" tiles build b7 9
  cp b7/tiles.bin b7/tiles.full && head -c 5000 b7/tiles.full > b7/tiles.bin
  try "truncated" "$bm" tiles build b7 2
  mv b7/tiles.full b7/tiles.bin
  "$bm" tiles build b3 0 -q && cp b3/tile-0.bin b7/tile-0.bin
  try "other plan" "$bm" tiles join b7 b7.ply
  try "no plan" "$bm" tiles build nothing 0
  try "too many" "$bm" tiles plan "$ubq" -o b9 --tiles 5000
  try "single mesh" "$bm" tiles join b3 b3.ply --single-mesh
  # A streamed join whose file cannot be created says so before it joins (the folder is a file).
  "$bm" tiles build b3 1 -q && "$bm" tiles build b3 2 -q || exit 1
  : > notdir
  try "unwritable" "$bm" tiles join b3 notdir/b3.ply
  rm -f notdir
  echo "bad cases done"
  ;;
*)
  echo "unknown case $case_name"
  exit 1
  ;;
esac
