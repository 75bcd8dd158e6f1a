#!/usr/bin/env bash
# Benchmark of `drnsim sweep` across MPI ranks (docs/scale-out.md, "benchmark"): the same sweep
# on 1 process and on 2 and 4 ranks (mpirun --oversubscribe, one thread per rank). Reports per
# run the wall time, the CPU time of the whole process tree (mpirun and every rank: bash's
# `time`, user + system), the CPU time the ranks measured themselves (getrusage, timing.json),
# both against the one-process run, and the mean idle time of the workers at the end of the
# sweep as a fraction of its wall time; checks that every run's outputs are identical.
#
#   tools/bench_sweep.sh [--drnsim PATH] [--ranks "1 2 4"] [--mc N] [--out DIR] [--mpirun PATH]
#
# Defaults: build/release/drnsim, ranks "1 2 4", N_MC = 80 per point, out/bench-sweep. The
# sweep: paper-single at the default mission (100 episodes x 150 steps, M = 2, radar noise
# on), IL / CC / DC-BestAbs x xi 0 / 0.3 = 6 points, 480 units of about 0.35 CPU s.
# Exit code 1 when a run's outputs differ from the one-process run's, or when a criterion is
# missed (CPU time of all ranks > 1.05 x one process, end idle >= 5 % of wall time).
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
drnsim=$here/build/release/drnsim
mpirun=mpirun
ranks="1 2 4"
mc=80
out=out/bench-sweep
while (($#)); do
  case $1 in
    --drnsim) drnsim=$2; shift 2 ;;
    --mpirun) mpirun=$2; shift 2 ;;
    --ranks) ranks=$2; shift 2 ;;
    --mc) mc=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    -h | --help) sed -n '2,18p' "$0"; exit 0 ;;
    *) echo "bench_sweep: unknown argument $1" >&2; exit 2 ;;
  esac
done
[[ -x $drnsim ]] || { echo "bench_sweep: no drnsim at $drnsim (--drnsim PATH)" >&2; exit 2; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

mkdir -p "$out"
sweep=$out/bench.yaml
cat >"$sweep" <<EOF
# tools/bench_sweep.sh: 6 points x $mc Monte Carlo runs of the default mission on paper-single.
scene: paper-single
mc_runs: $mc
artifacts: false
grid:
  cooperation: [il, cc, dc_bestabs]
  xi: [0, 0.3]
EOF

echo "bench_sweep: $(nproc) cores, $(uptime | sed 's/.*load/load/'); drnsim $drnsim"
TIMEFORMAT='%R %U %S'
results=$out/results.txt
: >"$results"
for p in $ranks; do
  dir=$out/p$p
  rm -rf "$dir"
  if ((p == 1)); then
    cmd=("$drnsim" sweep "$sweep" --out "$dir" --threads 1 --quiet)
  else
    cmd=("$mpirun" --oversubscribe -n "$p" "$drnsim" sweep "$sweep" --out "$dir" --quiet)
  fi
  echo "bench_sweep: ${cmd[*]}" >&2
  t=$({ time "${cmd[@]}" >/dev/null; } 2>&1 | tail -1)
  echo "$p $t" >>"$results"
done

python3 - "$out" "$results" <<'EOF'
import json, subprocess, sys
out, results = sys.argv[1], sys.argv[2]
rows = []
for line in open(results):
    p, real, user, sys_ = line.split()
    t = json.load(open(f"{out}/p{p}/timing.json"))
    rows.append(dict(p=int(p), real=float(real), tree=float(user) + float(sys_),
                     ranks=t["cpu_s_total"], units=t["cpu_s_units"], wall=t["wall_s"],
                     idle=t["idle_end_fraction"], builds=t["world_builds"],
                     build_s=t["world_build_s"]))
base = next(r for r in rows if r["p"] == 1)
ok = True
print(f"{'ranks':>5} {'wall s':>8} {'CPU tree s':>10} {'ratio':>6} {'CPU ranks s':>11} {'ratio':>6} "
      f"{'CPU units s':>11} {'worlds':>6} {'idle end':>8}  outputs")
for r in rows:
    same = subprocess.run(["diff", "-rq", "-x", "timing.json", f"{out}/p1", f"{out}/p{r['p']}"],
                          capture_output=True).returncode == 0
    rt, rr = r["tree"] / base["tree"], r["ranks"] / base["ranks"]
    good = same and rt <= 1.05 and rr <= 1.05 and r["idle"] < 0.05
    ok &= good
    print(f"{r['p']:>5} {r['real']:>8.1f} {r['tree']:>10.1f} {rt:>6.3f} {r['ranks']:>11.1f} {rr:>6.3f} "
          f"{r['units']:>11.1f} {r['builds']:>6} {100 * r['idle']:>7.2f}%  "
          f"{'identical' if same else 'DIFFER'}{'' if good else '  FAIL'}")
print("criteria: CPU ratio <= 1.05 (tree and ranks), idle at the end < 5 % of wall time; "
      + ("all met" if ok else "NOT MET"))
sys.exit(0 if ok else 1)
EOF
