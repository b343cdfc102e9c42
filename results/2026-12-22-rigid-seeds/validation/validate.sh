# Both seeds on the rigid body's validation sets (3 planning seeds; hard at cap 500).
cd /work/main
export SILRRT=$HOME/.cache/silrrt-target/release/silrrt
for seed in 1 2; do
  scripts/validate.sh rigid out/rigid-seed-$seed seed-$seed /tmp/seeds/validation
done
