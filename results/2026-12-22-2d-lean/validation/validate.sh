# the shipped model (then the model of commit 2dd6bc7) and both candidates on the 2D validation sets
for m in shipped:assets/models/2d a:out/2d-a b:out/2d-b; do
  scripts/validate.sh 2d "${m#*:}" "${m%%:*}" /tmp/s/validation
done
