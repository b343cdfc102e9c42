# The free first step as the option's test (the release build of the commit that made it so):
# rigid and snake with the default (to compare with the probe's motion-10 records), 2D and 3D
# with the default against 1 try (whose records are option/).
set -e
cd /work/main
export SILRRT=${SILRRT:-/tmp/silrrt-fs}
O=${O:-/tmp/step}
for env in rigid snake 2d 3d; do
  scripts/validate.sh $env assets/models/$env step-10 $O; echo "$(date +%T) $env step-10 done"
done
echo ALL DONE
