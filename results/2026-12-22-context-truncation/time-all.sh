set -e
cd /work/main
for pass in 1 2; do
  ENV=snake KS="5 3 4 5b" PASS=$pass bash results/2026-12-22-context-truncation/time.sh
done
for pass in 1 2; do
  ENV=snake SET=validation-hard MAXS=500 KS="5 3 4 5b" PASS=$pass bash results/2026-12-22-context-truncation/time.sh
done
