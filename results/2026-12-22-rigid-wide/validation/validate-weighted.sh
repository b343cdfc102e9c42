# Both weighted candidates on the rigid body's validation sets (3 seeds; hard at cap 500).
cd /work/main
export SILRRT=$HOME/.cache/silrrt-target/release/silrrt
scripts/validate.sh rigid out/rigid-weighted weighted /tmp/wide/validation
scripts/validate.sh rigid out/rigid-weighted-2b weighted-2b /tmp/wide/validation
