#!/usr/bin/env bash
# Issue 18's time cell for several candidates, run next to one another: one
# thread, in passes, each pass running every candidate on each set one after
# the other, so that the VM's drift between runs seconds apart falls on all
# of them alike (docs/experiments/hard-sets.md compares ratios within one
# pass only). The cell: SIL-RRT*'s median time to the first solution over
# uniform BiRRT*'s, on problems both solve where BiRRT* needs more than 100
# samples (both planners in the same run, `silrrt evaluate`'s table).
#
#   scripts/experiments/time-pairs.sh ENV OUT_DIR CANDIDATE...
#
# CANDIDATE is NAME=MODEL_DIR, optionally followed by evaluate's flags and
# environment variables for that candidate's runs alone:
# NAME=MODEL_DIR,--flag=VALUE,VAR=VALUE (an item starting with -- is a flag).
# SILRRT=PATH among them runs that candidate with another binary (two builds
# of the same model side by side); SILRRT in the environment sets the default.
# SETS (default "validation validation-hard") are the set names; a set
# ending in -hard runs at a cap of 500 samples. PASSES defaults to 2.
# PLAN_ARGS go to every run. Writes OUT_DIR/NAME-ENV-SET-PASS.log, prints a
# line per run, then each candidate's mean cell per set.
set -euo pipefail
env=${1:?usage: scripts/experiments/time-pairs.sh ENV OUT_DIR NAME=MODEL[,VAR=VALUE...]...}
out=${2:?output folder}
shift 2
[ $# -gt 0 ] || { echo "no candidate given" >&2; exit 2; }
silrrt=${SILRRT:-silrrt}
sets=${SETS:-validation validation-hard}
passes=${PASSES:-2}
export RAYON_NUM_THREADS=1
mkdir -p "$out"
# The last column reads "SIL ms / BiRRT ms"; the cell is their ratio.
cell() {
  grep -A3 'birrt-star > 100' "$1" | grep '^| sil' |
    awk -F'|' '{ split($(NF-1), t, "/"); if (t[2] + 0 > 0) printf "%.3f %.3f %.3f\n", t[1] / t[2], t[1], t[2] }'
}
summary=$(mktemp)
trap 'rm -f "$summary"' EXIT
for pass in $(seq 1 "$passes"); do
  for set in $sets; do
    cap=""
    [ "${set%-hard}" != "$set" ] && cap="--max-samples 500"
    for candidate in "$@"; do
      name=${candidate%%=*}
      spec=${candidate#*=}
      IFS=, read -r -a parts <<< "$spec"
      model=${parts[0]}
      vars=()
      flags=()
      bin=$silrrt
      for part in "${parts[@]:1}"; do
        if [ "${part#--}" != "$part" ]; then
          flags+=("$part")
        elif [ "${part#SILRRT=}" != "$part" ]; then
          bin=${part#SILRRT=}
        else
          vars+=("$part")
        fi
      done
      log="$out/$name-$env-$set-$pass.log"
      # shellcheck disable=SC2086 # cap and PLAN_ARGS are lists of words.
      env "${vars[@]}" "$bin" evaluate --set "data/sets/$env-$set" --model "$model" \
        --trials 3 --backend cpu $cap ${PLAN_ARGS:-} "${flags[@]}" > "$log" 2>&1
      read -r ratio sil birrt <<< "$(cell "$log")" || true
      echo "$(date +%T) $env $set $name pass $pass: ${ratio:-none}× (${sil:-?} / ${birrt:-?} ms) $(grep -o 'decoder [0-9.]* ms per call' "$log" || true)"
      echo "$name $set ${ratio:-}" >> "$summary"
    done
  done
done
echo "mean cell over $passes passes:"
awk '$3 != "" { s[$1" "$2] += $3; n[$1" "$2]++ } END { for (k in s) printf "  %s %.3f\n", k, s[k] / n[k] }' "$summary" | sort
