# Success of the two annealed snake models with the default draws, then the time pairs
# (scripts/time-pairs.sh: each candidate's run next to the shipped model's, the same binary).
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
S=${SILRRT:-/tmp/silrrt-bench}
O=${O:-/tmp/anneal-free}; mkdir -p "$O"
for s in s1 s2; do
  SILRRT=$S scripts/validate.sh snake out/snake-anneal-$s $s "$O"
  echo "$(date +%T) validated $s"
done
[ -n "${SUCCESS_ONLY:-}" ] && exit 0
SILRRT=$S scripts/time-pairs.sh snake "$O/time" shipped=assets/models/snake \
  ${TIMED:-s1=out/snake-anneal-s1 s2=out/snake-anneal-s2}
echo ALL DONE
