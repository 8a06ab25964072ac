#!/usr/bin/env bash
# Instructions per flight (valgrind's callgrind), working tree against an earlier commit.
#
#   benches/instructions.sh <old-commit>
#
# Timing on a shared machine drifts by 10-50 % between minutes; the count of instructions
# executed does not (it is the same on every run of the same binary). This builds the working
# tree and <old-commit> as two small release binaries under target/instructions/ and counts,
# under callgrind, the instructions of each workload at two sizes, so that the set-up cancels
# in the difference: the 0° paper-case Monte Carlo on one thread (2000 minus 500 flights,
# summary only) and the 0° roof-panel single flight at h = 0.05 s, h = 0.005 s and h = 0.05 s
# with recording planes at 20 and 30 m (cloned and run to contact). A count is not a time
# (cache misses, branch mispredictions and port pressure do not show in it): use it beside
# benches/ab_compare.sh, not instead of it. Needs valgrind; not part of CI.
set -euo pipefail
old=${1:?usage: benches/instructions.sh <old-commit>}
command -v valgrind >/dev/null || { echo "valgrind is not installed" >&2; exit 1; }
root=$(git rev-parse --show-toplevel)
work="$root/target/instructions"
git -C "$root" worktree remove --force "$work/old" 2>/dev/null || true
rm -rf "$work/old" "$work/h_old" "$work/h_new"
mkdir -p "$work"
git -C "$root" worktree add --detach --force "$work/old" "$old" >/dev/null
# the paper's scenario under its name in the old commit
if grep -q "kordi_paper_scenario" "$work/old/src/scenario/mod.rs" "$work/old/src/scenario/"*.rs 2>/dev/null; then
    paper_old=kordi_paper_scenario
else
    paper_old=kordi_scenario
fi
for v in old new; do
    crate=$([ "$v" = old ] && echo "$work/old" || echo "$root")
    paper=$([ "$v" = old ] && echo "$paper_old" || echo kordi_paper_scenario)
    mkdir -p "$work/h_$v/src"
    cat > "$work/h_$v/Cargo.toml" <<TOML
[package]
name = "count_$v"
version = "0.0.0"
edition = "2021"
publish = false
[workspace]
[dependencies]
windborne = { path = "$crate" }
[profile.release]
opt-level = 3
TOML
    cat > "$work/h_$v/src/main.rs" <<RS
use std::hint::black_box;
use windborne::montecarlo::MonteCarlo;
use windborne::prelude::*;
use windborne::scenario::{start_state, $paper as paper};
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let n: usize = a[2].parse().unwrap();
    if a[1] == "mc" {
        let mc = MonteCarlo::builder(paper(0.0).unwrap()).flights(n as u64).seed(1).threads(1).build().unwrap();
        black_box(mc.run_summary().unwrap());
        return;
    }
    let h: f64 = a[3].parse().unwrap();
    let mut b = Simulation::builder().initial_state(start_state(0.0)).wind_speed(56.0).time_step(h);
    if a[1] == "planes" {
        b = b.record_planes(&[20.0, 30.0]);
    }
    let sim = b.build().unwrap();
    for _ in 0..n {
        black_box(sim.clone().run_to_contact().unwrap());
    }
}
RS
    (cd "$work/h_$v" && CARGO_TARGET_DIR="$work/t_$v" cargo build --release -q)
done
count() { # binary, args... -> instructions
    valgrind --tool=callgrind --callgrind-out-file=/dev/null "$@" 2>&1 | sed -n 's/.*I *refs: *//p' | tr -d ','
}
printf "%-34s %14s %14s %8s\n" "workload (instructions per flight)" "$old" "working tree" "ratio"
for w in "mc 500 2000" "single 20 40 0.05" "single 4 8 0.005" "planes 20 40 0.05"; do
    set -- $w
    kind=$1 small=$2 large=$3 h=${4:-}
    per=()
    for v in old new; do
        bin="$work/t_$v/release/count_$v"
        lo=$(count "$bin" "$kind" "$small" $h)
        hi=$(count "$bin" "$kind" "$large" $h)
        per+=("$(( (hi - lo) / (large - small) ))")
    done
    name="$kind${h:+ h=$h}"
    printf "%-34s %14d %14d %8.4f\n" "$name" "${per[0]}" "${per[1]}" "$(echo "${per[1]} / ${per[0]}" | bc -l)"
done
git -C "$root" worktree remove --force "$work/old"
